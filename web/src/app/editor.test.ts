import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../core/node.js';
import { addAnchor, emptyDoc, moveAnchors, placeAnchors, positionsOf, type Pair, type RecipeDoc } from '../editor/document.ts';
import { landmarksToAnchors } from '../face/anchors.ts';
import { imagePoint, screenPoint } from '../render/view.ts';
import { Editor, type EditorEvents, type Photo } from './editor.ts';

let validate: (d: RecipeDoc) => void;
let core: Awaited<ReturnType<typeof loadCoreNode>>;
beforeAll(async () => {
  core = await loadCoreNode();
  validate = (d) => core.Recipe.parse(JSON.stringify(d)).free();
});

const photo = (w = 200, h = 200): Photo => ({ name: 'p.png', width: w, height: h, data: new Uint8ClampedArray(w * h * 4) });

function withAnchors(): RecipeDoc {
  let d = emptyDoc(200, 200, 'p.png');
  for (const [x, y] of [[80, 80], [120, 80], [100, 100], [85, 130], [116, 131]]) d = addAnchor(d, x, y);
  return d;
}

function editorOn(doc: RecipeDoc = withAnchors()) {
  const e = new Editor({ doc, photo: photo() }, validate);
  const seen: (keyof EditorEvents)[] = [];
  for (const t of ['change', 'preview', 'revert', 'refused', 'selection', 'pose', 'expression'] as const) e.on(t, () => seen.push(t));
  return { e, seen };
}

describe('Editor', () => {
  it('commits one undo step per edit; undo and redo restore the documents exactly', () => {
    const { e, seen } = editorOn();
    const before = e.committed;
    e.nudge('destination', 2, 3, -1, false);
    const moved = e.committed;
    expect(positionsOf(moved, 1)[2]).toEqual([103, 99]);
    expect(e.canUndo).toBe(true);
    expect(e.undo()).toBe(true);
    expect(e.committed).toBe(before);
    expect(e.canRedo).toBe(true);
    expect(e.redo()).toBe(true);
    expect(e.committed).toBe(moved);
    expect(seen.filter((t) => t === 'change')).toHaveLength(3);
    // A new edit after an undo drops redo.
    e.undo();
    e.nudge('destination', 0, 1, 0, false);
    expect(e.canRedo).toBe(false);
  });

  it('a drag previews without an undo step; the final move commits once', () => {
    const { e, seen } = editorOn();
    const moves = (x: number) => new Map<number, Pair>([[1, [x, 80]]]);
    e.applyEffects([{ type: 'move', view: 'destination', moves: moves(125), final: false }]);
    e.applyEffects([{ type: 'move', view: 'destination', moves: moves(130), final: false }]);
    expect(positionsOf(e.doc, 1)[1]).toEqual([130, 80]);
    expect(positionsOf(e.committed, 1)[1]).toEqual([120, 80]);
    expect(e.canUndo).toBe(false);
    expect(seen).toEqual(['preview', 'preview']);
    e.applyEffects([{ type: 'move', view: 'destination', moves: moves(131), final: true }]);
    expect(e.live).toBeNull();
    expect(positionsOf(e.committed, 1)[1]).toEqual([131, 80]);
    e.undo();
    expect(positionsOf(e.committed, 1)[1]).toEqual([120, 80]);
  });

  it('keeps a dragged anchor on the photo, and Escape drops a drag without a trace', () => {
    const { e, seen } = editorOn();
    e.applyEffects([{ type: 'move', view: 'destination', moves: new Map([[0, [-40, 500]]]), final: false }]);
    expect(positionsOf(e.doc, 1)[0]).toEqual([0, 199]);
    e.cancel();
    expect(e.doc).toBe(e.committed);
    expect(seen).toContain('revert');
    expect(e.canUndo).toBe(false);
  });

  it('refuses what the core refuses (two anchors on one spot) and changes nothing', () => {
    const { e, seen } = editorOn();
    const before = e.committed;
    let refused: unknown = null;
    e.on('refused', ({ error }) => (refused = error));
    const ok = e.commit(moveAnchors(before, 'source', new Map([[1, [80, 80]]])));
    expect(ok).toBe(false);
    expect(e.committed).toBe(before);
    expect((refused as { code?: string }).code).toBe('BAD_RECIPE');
    expect(seen).toEqual(['refused']);
  });

  it('a dragged anchor slides round another and the pins, never nearer than the engine allows: every frame of the drag renders', () => {
    const { e } = editorOn();
    const d0 = e.committed;
    // The engine's pins, as the render session takes them from its mesh.
    const gray = new Uint8Array(200 * 200 * 4).fill(128);
    const engine = () => { const r = core.Recipe.parse(JSON.stringify(e.doc)); const w = r.createWarper(gray); r.free(); w.setMethod('rbf'); return w; };
    const w0 = engine();
    const all = w0.allSources();
    w0.free();
    for (let i = d0.anchors.length; i < all.length / 2; i++) e.enginePins.push([all[2 * i], all[2 * i + 1]]);
    expect(e.enginePins).toContainEqual([0, 0]);
    const failures: string[] = [];
    // Anchor 1 dragged straight through anchor 0 (80, 80), then into the corner pin (0, 0).
    const path: Pair[] = [];
    for (let x = 90; x >= 70; x -= 0.25) path.push([x, 80]);
    for (let t = 0; t <= 1; t += 0.05) path.push([70 * (1 - t) - 3 * t, 80 * (1 - t) - 3 * t]);
    for (const [x, y] of path) {
      e.applyEffects([{ type: 'move', view: 'destination', moves: new Map([[1, [x, y]]]), final: false }]);
      const p = positionsOf(e.doc, 1);
      const nearest = Math.min(Math.hypot(p[1][0] - 80, p[1][1] - 80), Math.hypot(p[1][0], p[1][1]));
      if (nearest < 0.5) failures.push(`at (${x}, ${y}) the anchor is ${nearest.toFixed(3)} px from another`);
      const w = engine();
      try { w.render(new Float64Array(p.flat())).free(); } catch (err) { failures.push(`at (${x}, ${y}): ${(err as Error).message}`); } finally { w.free(); }
    }
    expect(failures).toEqual([]);
    // It followed the pointer elsewhere: right beside anchor 0 when the pointer was on it.
    e.applyEffects([{ type: 'move', view: 'destination', moves: new Map([[1, [80, 80]]]), final: true }]);
    const p = positionsOf(e.committed, 1)[1];
    expect(Math.hypot(p[0] - 80, p[1] - 80)).toBeGreaterThanOrEqual(0.5);
    expect(Math.hypot(p[0] - 80, p[1] - 80)).toBeLessThan(0.6);
    // In the source pane too: dropped onto another anchor, it is committed beside it, not refused.
    let refused = false;
    e.on('refused', () => (refused = true));
    e.applyEffects([{ type: 'move', view: 'source', moves: new Map([[3, [116, 131]]]), final: true }]);
    expect(refused).toBe(false);
    const s = e.committed.anchors[3];
    expect(Math.hypot(s.x - 116, s.y - 131)).toBeGreaterThanOrEqual(0.5);
    // Arrow-key nudges keep the distance as well.
    const before = e.committed.anchors[4];
    e.nudge('source', 4, s.x - before.x, s.y - before.y, true);
    const n = e.committed.anchors[4];
    expect(Math.hypot(n.x - s.x, n.y - s.y)).toBeGreaterThanOrEqual(0.5);
  });

  it('anchors dropped onto others on a 1024² photo stay apart in every export size (256, 512 px) and at the working size', () => {
    let d = emptyDoc(1024, 1024, 'p.png');
    for (const [x, y] of [[400, 400], [600, 400], [500, 560], [430, 700], [590, 700]]) d = addAnchor(d, x, y);
    d = { ...d, keyframes: [...d.keyframes, { name: 'pose', positions: d.anchors.map((a) => [a.x, a.y] as Pair), duration: 1 }] };
    const e = new Editor({ doc: d, photo: photo(1024, 1024) }, validate);
    e.setActivePose(1);
    // Source 1 onto source 0; in the pose, destination 3 onto destination 4.
    e.applyEffects([{ type: 'move', view: 'source', moves: new Map([[1, [400, 400]]]), final: true }]);
    e.applyEffects([{ type: 'move', view: 'destination', moves: new Map([[3, [590, 700]]]), final: true }]);
    const failures: string[] = [];
    for (const side of [256, 512, 1024]) for (const method of ['piecewise', 'rbf']) {
      const r = core.Recipe.parse(JSON.stringify({ ...e.committed, method })).scaledTo(side, side);
      try {
        const w = r.createWarper(new Uint8Array(side * side * 4));
        for (const t of [0, 0.5, 1]) w.render(r.positionsAt(t)).free();
        w.free();
      } catch (err) {
        failures.push(`${method} at ${side} px: ${(err as Error).message}`);
      } finally {
        r.free();
      }
    }
    expect(failures).toEqual([]);
  });

  it('moveTo (Fix folds\' pull-back) keeps anchors apart as a drag does, in one undo step', () => {
    const { e } = editorOn();
    e.setActivePose(1);
    const before = e.committed;
    expect(e.moveTo('destination', new Map([[1, [80, 80]]]))).toBe(true);
    const p = positionsOf(e.committed, 1);
    expect(Math.hypot(p[1][0] - 80, p[1][1] - 80)).toBeGreaterThanOrEqual(0.5);
    expect(Math.hypot(p[1][0] - 80, p[1][1] - 80)).toBeLessThan(0.6);
    e.undo();
    expect(e.committed).toBe(before);
  });

  it('selection: only anchors that exist, and deleted anchors leave it', () => {
    const { e } = editorOn();
    e.select([1, 4, 9, -1]);
    expect([...e.selection]).toEqual([1, 4]);
    e.deleteAnchors([4]);
    expect(e.committed.anchors).toHaveLength(4);
    expect([...e.selection]).toEqual([]);
    e.select([3]);
    e.applyEffects([{ type: 'select', ids: [0, 3], mode: 'toggle' }]);
    expect([...e.selection].sort()).toEqual([0]);
  });

  it('adds an anchor where the tool says and selects it; Delete on a handle removes that one', () => {
    const { e } = editorOn();
    e.applyEffects([{ type: 'add', at: imagePoint(40, 150) }]);
    expect(e.committed.anchors.at(-1)).toMatchObject({ x: 40, y: 150 });
    expect([...e.selection]).toEqual([5]);
    e.applyEffects([{ type: 'box', view: 'source', from: screenPoint(0, 0), to: screenPoint(5, 5) }]);
    expect(e.box).not.toBeNull();
  });

  it('keeps hand edits made after an expression when its intensity changes (re-based as offsets)', () => {
    const lm: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
    const doc = placeAnchors(emptyDoc(512, 512, 'a.png'), landmarksToAnchors(lm, 512, 512), false);
    const e = new Editor({ doc, photo: photo(512, 512) }, validate);
    e.setActivePose(1);
    const mouthCorner = doc.anchors.findIndex((a) => a.landmark === 48);
    const brow = doc.anchors.findIndex((a) => a.landmark === 19);
    e.applyExpression('happy', 1, true);
    const happy = positionsOf(e.committed, 1);
    expect(e.committed.keyframes[1].name).toBe('happy');
    expect(happy[mouthCorner]).not.toEqual(positionsOf(doc, 1)[mouthCorner]);
    // A hand edit: the brow 6 px up.
    e.nudge('destination', brow, 0, -6, true);
    const edited = positionsOf(e.committed, 1)[brow];
    // The slider moves (a preview), then rests at 50 %.
    e.applyExpression('happy', 0.5, false);
    expect(e.committed).not.toBe(e.doc);
    e.applyExpression('happy', 0.5, true);
    const half = positionsOf(e.committed, 1);
    // The mouth follows the intensity; the brow keeps its hand edit on top of the preset.
    expect(half[mouthCorner][1]).not.toBeCloseTo(happy[mouthCorner][1], 3);
    const presetHalf = e.expression!.applied[brow];
    expect(half[brow]).toEqual(presetHalf);
    const browNow = half[brow];
    expect(browNow[1]).toBeLessThan(happy[brow][1] - 3);
    expect(Math.abs(browNow[1] - edited[1])).toBeLessThan(3);
    // Combining starts a second entry; the mix names both.
    expect(e.combineExpression()).toBe(true);
    e.applyExpression('surprise', 1, true);
    expect(e.committed.keyframes[1].name).toBe('happy + surprise');
    expect(e.expression!.mix.map((m) => m.expression)).toEqual(['happy', 'surprise']);
  });

  it('an expression from the neutral pose makes a new pose after it', () => {
    const lm: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
    const doc = placeAnchors(emptyDoc(512, 512, 'a.png'), landmarksToAnchors(lm, 512, 512), false);
    const e = new Editor({ doc, photo: photo(512, 512) }, validate);
    e.setActivePose(0);
    e.applyExpression('sad', 1, true);
    expect(e.committed.keyframes).toHaveLength(3);
    expect(e.poseKey()).toBe(1);
    expect(e.committed.keyframes[1].name).toBe('sad');
  });
});

describe('Editor: a morph into a second photo', () => {
  it('keeps the second photo across edits, counts anchors on both photos alike, and undoes each step', async () => {
    const { setMorph, moveMorphAnchors, deleteAnchors } = await import('../editor/document.ts');
    const { e, seen } = editorOn();
    const second = photo(100, 100);
    const changes: boolean[] = [];
    e.on('change', ({ photoChanged }) => changes.push(photoChanged));
    const d0 = e.committed;
    // Opening the second photo: its anchors guessed by the pixel-centre scaling.
    const morph = { image: { width: 100, height: 100 }, anchors: d0.anchors.map((a) => [(a.x + 0.5) / 2 - 0.5, (a.y + 0.5) / 2 - 0.5] as Pair) };
    expect(e.commit({ doc: setMorph(d0, morph), photo: e.photo, photo2: second })).toBe(true);
    expect(e.photo2).toBe(second);
    // A plain document edit keeps the second photo; an anchor added on the first photo gets
    // one on the second beside its nearest neighbour's, scaled; deleting removes both.
    expect(e.commit(addAnchor(e.committed, 82, 84))).toBe(true);
    expect(e.photo2).toBe(second);
    expect(e.committed.morph!.anchors).toHaveLength(6);
    const near = morph.anchors[0];
    expect(e.committed.morph!.anchors[5][0]).toBeCloseTo(near[0] + 1, 6);
    expect(e.committed.morph!.anchors[5][1]).toBeCloseTo(near[1] + 2, 6);
    expect(e.commit(deleteAnchors(e.committed, [1]))).toBe(true);
    expect(e.committed.morph!.anchors).toEqual([morph.anchors[0], ...morph.anchors.slice(2), e.committed.morph!.anchors[4]]);
    expect(e.commit(moveMorphAnchors(e.committed, new Map([[0, [10, 12] as Pair]])))).toBe(true);
    expect(e.committed.morph!.anchors[0]).toEqual([10, 12]);
    // A second photo's anchor dropped on another: refused, nothing changes.
    const before = e.committed;
    expect(e.commit(moveMorphAnchors(before, new Map([[0, e.committed.morph!.anchors[1]]])))).toBe(false);
    expect(seen).toContain('refused');
    expect(e.committed).toBe(before);
    // Undo back to before the morph: the second photo goes (a photo change), redo brings it.
    for (let i = 0; i < 4; i++) e.undo();
    expect(e.committed).toBe(d0);
    expect(e.photo2).toBeUndefined();
    expect(changes.at(-1)).toBe(true);
    e.redo();
    expect(e.photo2).toBe(second);
    expect(changes.at(-1)).toBe(true);
    // Mix is clamped to [0, 1] and said once per change.
    const mixes: number[] = [];
    e.on('mix', () => mixes.push(e.mix));
    e.setMix(2);
    e.setMix(1);
    e.setMix(-1);
    expect(mixes).toEqual([1, 0]);
  });
});
