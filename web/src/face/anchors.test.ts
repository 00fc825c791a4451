import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { emptyDoc, placeAnchors, type MorphDoc, type Pair } from '../editor/document.ts';
import { landmarksToAnchors, secondPhotoAnchors, transferByFaces } from './anchors.ts';

const LM: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
/** The same face on another photo: scaled by 0.8, turned 10°, moved. */
const turn = (p: Pair): Pair => {
  const [c, s] = [Math.cos(0.17) * 0.8, Math.sin(0.17) * 0.8];
  return [c * p[0] - s * p[1] + 60, s * p[0] + c * p[1] - 20];
};

describe('anchors on a morph second photo', () => {
  it('Find face on both photos: every anchor it placed takes its counterpart, by landmark or by label', () => {
    const doc = placeAnchors(emptyDoc(512, 512), landmarksToAnchors(LM, 512, 512), false);
    const morph: MorphDoc = { image: { width: 512, height: 512 }, anchors: [] };
    const { anchors, matched } = secondPhotoAnchors(doc, morph, LM.map(turn));
    expect(anchors).toHaveLength(doc.anchors.length);
    // Some still points of the turned face fall outside the photo and are guessed instead.
    expect(matched).toBeGreaterThan(doc.anchors.length - 6);
    doc.anchors.forEach((a, i) => {
      const want = turn([a.x, a.y]);
      // Placed on its landmark (rounded to 0.01 px), or guessed from its neighbours if that
      // landmark was left out on the second face.
      if (a.landmark !== undefined) expect(Math.hypot(anchors[i][0] - want[0], anchors[i][1] - want[1])).toBeLessThan(0.5);
    });
  });

  it('points placed by hand follow the faces: a similarity of the face carries them exactly', () => {
    const pts: Pair[] = [[200, 150], [260, 230], [330, 120], [50, 480]];
    const out = transferByFaces(pts, LM, LM.map(turn), 512, 512);
    pts.forEach((p, i) => {
      const want = turn(p);
      expect(Math.hypot(out[i][0] - want[0], out[i][1] - want[1])).toBeLessThan(1e-6);
    });
    // A mouth that is wider on the second face pulls a point beside it along; a far point
    // does not move with it.
    const wide = LM.map((p, j): Pair => (j === 48 ? [p[0] - 12, p[1]] : p));
    const [beside, far] = transferByFaces([[LM[48][0] - 5, LM[48][1]], [20, 20]], LM, wide, 512, 512);
    expect(beside[0]).toBeLessThan(LM[48][0] - 5 - 3);
    expect(Math.abs(far[0] - 20)).toBeLessThan(0.5);
  });
});
