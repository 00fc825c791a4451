import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';
import { loadCoreNode } from '../core/node.js';
import { emptyDoc, placeAnchors, type Pair } from '../editor/document.ts';
import { landmarksToAnchors } from './anchors.ts';
import { matchPhoto } from './match.ts';
import { expressionPose } from './presets.ts';
import { expressionDeltas, retargetPose } from './retarget.ts';

const core = await loadCoreNode();
const photo = PNG.sync.read(readFileSync(new URL('../../../tests/fixtures/astronaut.png', import.meta.url)));
const LM: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
const doc = placeAnchors(emptyDoc(512, 512, 'astronaut'), landmarksToAnchors(LM, 512, 512), false);
const sources = doc.anchors.map((a) => [a.x, a.y] as Pair);

let seed = 5;
const noise = (amp: number) => ((seed = (seed * 16807) % 2147483647) / 2147483647 - 0.5) * 2 * amp;

/** The photo warped to `pose` (then, optionally, moved as a whole by `place`: a similarity). */
function warped(pose: Pair[], place?: (p: Pair) => Pair, inverse?: (p: Pair) => Pair) {
  const r = core.Recipe.parse(JSON.stringify({ ...doc, keyframes: [{ name: 'neutral' }, { positions: pose }] }));
  const w = r.createWarper(new Uint8Array(photo.data));
  w.render(r.positionsAt(1)).free();
  let data = new Uint8Array(w.output());
  w.free();
  r.free();
  if (inverse) {
    const out = new Uint8Array(data.length);
    for (let y = 0; y < 512; y++) for (let x = 0; x < 512; x++) {
      const [sx, sy] = inverse([x, y]).map(Math.round);
      if (sx < 0 || sy < 0 || sx > 511 || sy > 511) continue;
      out.set(data.subarray((sy * 512 + sx) * 4, (sy * 512 + sx) * 4 + 4), (y * 512 + x) * 4);
    }
    data = out;
  }
  // Where the landmarks went (the anchors' moves; a landmark without an anchor stays).
  const byLm = new Map(doc.anchors.map((a, i) => [a.landmark, i]));
  const moved = LM.map((p, l) => {
    const i = byLm.get(l);
    const q = i !== undefined ? pose[i] : p;
    return place ? place(q) : q;
  });
  return { width: 512, height: 512, data, moved };
}

/** What the face model would say: half of each move, and a pixel and a half of wander. */
const modelSees = (truth: Pair[]) => truth.map((p, i) => [LM[i][0] + 0.5 * (p[0] - LM[i][0]) + noise(1.5), LM[i][1] + 0.5 * (p[1] - LM[i][1]) + noise(1.5)] as Pair);

const stills = doc.anchors.filter((a) => a.landmark === undefined).map((a) => [a.x, a.y] as Pair);

describe('Match a photo', () => {
  const centres = LM.map((p, l) => {
    const i = doc.anchors.findIndex((a) => a.landmark === l);
    return i >= 0 ? sources[i] : p;
  });

  it.each(['surprise', 'happy', 'sad', 'anger'])('%s: the photo warped to it gives the pose back within a pixel on the landmark anchors', (expression) => {
    const pose = expressionPose(doc.anchors, sources, [{ expression, intensity: 1 }]);
    const b = warped(pose);
    const lmA = LM.map(([x, y]) => [x + noise(1.5), y + noise(1.5)] as Pair);
    const { deltas, found } = matchPhoto(photo, lmA, centres, b, modelSees(b.moved), stills);
    const back = retargetPose(doc.anchors, deltas, 1);
    const errs = doc.anchors.flatMap((a, i) => (a.landmark !== undefined ? [Math.hypot(back[i][0] - pose[i][0], back[i][1] - pose[i][1])] : [])).sort((x, y) => x - y);
    expect(found.filter(Boolean).length).toBeGreaterThanOrEqual(45);
    // Most points within a pixel (the pose moves them up to 10 px); the few whose patch
    // changes too much (a mouth opening) keep the face model's place, within a few pixels.
    expect(errs[errs.length >> 1]).toBeLessThan(1);
    expect(errs[Math.floor(errs.length * 0.9)]).toBeLessThan(3.5);
    // Without the patches (the model's places alone, scaled by what it sees), far worse.
    const rough = retargetPose(doc.anchors, expressionDeltas(modelSees(b.moved), lmA), 1);
    const roughErr = doc.anchors.flatMap((a, i) => (a.landmark !== undefined ? [Math.hypot(rough[i][0] - pose[i][0], rough[i][1] - pose[i][1])] : [])).sort((x, y) => x - y);
    expect(roughErr[roughErr.length >> 1]).toBeGreaterThan(1.5 * errs[errs.length >> 1]);
  });

  it('finds the face wherever the second photo has it (turned, nearer, moved)', () => {
    const pose = expressionPose(doc.anchors, sources, [{ expression: 'surprise', intensity: 1 }]);
    const a = (8 * Math.PI) / 180, s = 1.1, c: Pair = [256, 256], t: Pair = [-14, 9];
    const place = ([x, y]: Pair): Pair => [c[0] + s * ((x - c[0]) * Math.cos(a) - (y - c[1]) * Math.sin(a)) + t[0], c[1] + s * ((x - c[0]) * Math.sin(a) + (y - c[1]) * Math.cos(a)) + t[1]];
    const inverse = ([x, y]: Pair): Pair => {
      const [dx, dy] = [(x - t[0] - c[0]) / s, (y - t[1] - c[1]) / s];
      return [c[0] + dx * Math.cos(a) + dy * Math.sin(a), c[1] - dx * Math.sin(a) + dy * Math.cos(a)];
    };
    const b = warped(pose, place, inverse);
    const seen = modelSees(b.moved.map((p) => inverse(p))).map(place);
    const { deltas } = matchPhoto(photo, LM, centres, b, seen, stills);
    const back = retargetPose(doc.anchors, deltas, 1);
    const errs = doc.anchors.flatMap((an, i) => (an.landmark !== undefined ? [Math.hypot(back[i][0] - pose[i][0], back[i][1] - pose[i][1])] : [])).sort((x, y) => x - y);
    // (The second photo is turned with nearest-neighbour sampling: its skin is a little rougher.)
    expect(errs[errs.length >> 1]).toBeLessThan(1.5);
  });
});
