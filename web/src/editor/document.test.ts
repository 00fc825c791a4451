import { describe, expect, it } from 'vitest';
import { screenPoint, ViewTransform } from '../render/view.ts';
import { addAnchor, deleteAnchors, emptyDoc, guessMirrors, moveAnchors, placeAnchors, positionsOf, renameAfterPose, setSigma, type RecipeDoc } from './document.ts';
import { hitTest, inBox, nextInDirection } from './hit.ts';
import { History } from './history.ts';

function face(): RecipeDoc {
  let d = emptyDoc(200, 200);
  for (const [x, y] of [[80, 80], [120, 80], [100, 100], [85, 130], [116, 131]]) d = addAnchor(d, x, y);
  return d;
}

describe('document edits', () => {
  it('adds anchors to every pose and deletes them everywhere', () => {
    const d = face();
    expect(d.anchors).toHaveLength(5);
    expect(positionsOf(d, 1)).toHaveLength(5);
    const moved = moveAnchors(d, 'destination', new Map([[2, [100, 110]]]));
    expect(positionsOf(moved, 1)[2]).toEqual([100, 110]);
    expect(moved.anchors[2]).toMatchObject({ x: 100, y: 100 });
    const gone = deleteAnchors(guessMirrors(moved), [0]);
    expect(gone.anchors).toHaveLength(4);
    expect(positionsOf(gone, 1)[1]).toEqual([100, 110]);
    // The pair (3, 4) became (2, 3); anchor 0's partner (1) became unpaired.
    expect(gone.anchors[2].mirror).toBe(3);
    expect(gone.anchors[0].mirror).toBeUndefined();
  });

  it('moving a source leaves the pose where it was', () => {
    const d = moveAnchors(face(), 'source', new Map([[0, [70, 75]]]));
    expect(d.anchors[0]).toMatchObject({ x: 70, y: 75 });
    expect(positionsOf(d, 1)[0]).toEqual([80, 80]);
    expect(positionsOf(d, 0)[0]).toEqual([70, 75]);
  });

  it('guesses mirror pairs about the vertical axis, leaving the centre alone', () => {
    const d = guessMirrors(face());
    expect(d.anchors.map((a) => a.mirror)).toEqual([1, 0, undefined, 4, 3]);
  });

  it('sets and clears sigma', () => {
    const d = setSigma(face(), [1], 7);
    expect(d.anchors[1].sigma).toBe(7);
    expect(setSigma(d, [1], undefined).anchors[1].sigma).toBeUndefined();
  });

  it('history: undo, redo, and a new edit drops redo', () => {
    const h = new History(1);
    h.push(2);
    h.push(3);
    expect(h.undo()).toBe(2);
    expect(h.canRedo).toBe(true);
    h.push(4);
    expect(h.canRedo).toBe(false);
    expect(h.undo()).toBe(2);
    expect(h.undo()).toBe(1);
    expect(h.undo()).toBeUndefined();
  });
});

describe('hit testing and the view', () => {
  it('finds the nearest handle, then rings, in screen px', () => {
    const pts = [screenPoint(10, 10), screenPoint(14, 10), screenPoint(100, 100)];
    expect(hitTest(screenPoint(13, 11), pts)).toEqual({ kind: 'anchor', id: 1 });
    expect(hitTest(screenPoint(130, 100), pts, [0, 0, 30], new Set([2]))).toEqual({ kind: 'ring', id: 2 });
    expect(hitTest(screenPoint(130, 100), pts, [0, 0, 30], new Set())).toEqual({ kind: 'none' });
    expect(inBox(screenPoint(0, 0), screenPoint(12, 12), pts)).toEqual([0]);
  });

  it('arrow keys go to the nearest anchor that way, straight ahead before sideways', () => {
    // A face-like layout: two eyes, a nose, a mouth, and a far point off to the right.
    const pts: [number, number][] = [[40, 40], [80, 40], [60, 60], [60, 85], [200, 45]];
    expect(nextInDirection(pts, 0, 1, 0)).toBe(1); // left eye → right eye, not the nose
    expect(nextInDirection(pts, 1, 1, 0)).toBe(4);
    expect(nextInDirection(pts, 4, 1, 0)).toBeNull(); // nothing further right
    expect(nextInDirection(pts, 0, 0, 1)).toBe(2); // down: the nose (outside the cone, nearest ahead)
    expect(nextInDirection(pts, 2, 0, 1)).toBe(3);
    expect(nextInDirection(pts, 3, 0, -1)).toBe(2);
    expect(nextInDirection(pts, 2, -1, 0)).toBe(0);
    expect(nextInDirection(pts, 9, 1, 0)).toBeNull();
  });

  it('zooms about a point and converts both ways', () => {
    const v = new ViewTransform();
    v.fit(200, 100, 400, 400);
    expect(v.scale).toBe(2);
    const p = { x: 50, y: 25 };
    const s = v.toScreen(p);
    v.zoomAt(3, s);
    const back = v.toImage(s);
    expect(back.x).toBeCloseTo(50, 9);
    expect(back.y).toBeCloseTo(25, 9);
  });
});

describe('names that follow what poses do', () => {
  it('replacing the anchors renames the poses that no longer do what their names say, and a project named after one', () => {
    let d = { ...face(), name: 'astronaut: surprised smile' };
    d = { ...d, keyframes: d.keyframes.map((k, i) => (i === 1 ? { ...k, name: 'surprised smile' } : k)) };
    const replaced = placeAnchors(d, [{ x: 10, y: 10 }, { x: 50, y: 10 }, { x: 30, y: 40 }], false);
    expect(replaced.keyframes.map((k) => k.name)).toEqual(['neutral', 'pose 1']);
    expect(replaced.name).toBe('astronaut: pose 1');
    // Keeping both keeps the poses as they were, names too.
    expect(placeAnchors(d, [{ x: 10, y: 10 }], true).keyframes[1].name).toBe('surprised smile');
    // A project named otherwise keeps its name.
    expect(renameAfterPose({ ...d, name: 'my project' }, ['neutral', 'anger']).name).toBe('my project');
    expect(renameAfterPose(d, ['neutral', 'anger']).name).toBe('astronaut: anger');
  });
});
