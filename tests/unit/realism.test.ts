// How real the faces look, measured on the photo with the Find-face anchor layout and each
// named expression at 100 %: the paper's RBF form stays local (the moving parts of the face
// change, nothing else).
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/core/node.js';
import { emptyDoc, placeAnchors, type Pair, type RecipeDoc } from '../../web/src/editor/document.ts';
import { landmarksToAnchors } from '../../web/src/face/anchors.ts';
import { EXPRESSIONS, expressionPose } from '../../web/src/face/presets.ts';

const core = await loadCoreNode();
const fixture = (n: string) => new URL(`../fixtures/${n}`, import.meta.url);
const photo = PNG.sync.read(readFileSync(fixture('astronaut.png')));
const LM: Pair[] = JSON.parse(readFileSync(fixture('astronaut-landmarks.json'), 'utf8'));
const NAMED = Object.entries(EXPRESSIONS).filter(([, e]) => e.group === 'expression').map(([k]) => k);

/** The Find-face recipe for the astronaut, posed with one expression. */
function posed(expression: string, method: string): RecipeDoc {
  const doc = placeAnchors(emptyDoc(512, 512, 'astronaut'), landmarksToAnchors(LM, 512, 512), false);
  const neutral = doc.anchors.map((a) => [a.x, a.y] as Pair);
  const pose = expressionPose(doc.anchors, neutral, [{ expression, intensity: 1 }]);
  return { ...doc, method, keyframes: [{ name: 'neutral' }, { name: expression, positions: pose }] };
}

/** The same face at another size and place (a small face of a group photo, say). */
function smallFace(scale: number, at: Pair): Pair[] {
  return LM.map(([x, y]) => [at[0] + (x - 223) * scale, at[1] + (y - 128) * scale]);
}

function render(doc: RecipeDoc) {
  const r = core.Recipe.parse(JSON.stringify(doc));
  const w = r.createWarper(new Uint8Array(photo.data));
  const info = w.render(r.positionsAt(1));
  const out = { pixels: new Uint8Array(w.output()), foldPixels: info.foldPixels, affineFrom: info.affineFrom };
  info.free();
  w.free();
  r.free();
  return out;
}

const changed = (a: Uint8Array) => {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if (a[i] !== photo.data[i] || a[i + 1] !== photo.data[i + 1] || a[i + 2] !== photo.data[i + 2]) n++;
  return n;
};

describe('rbf-paper', () => {
  it.each(NAMED)('%s: its affine part comes from the still anchors, so only the face changes, as with rbf', (expression) => {
    const paper = render(posed(expression, 'rbf-paper'));
    const rbf = render(posed(expression, 'rbf'));
    expect(paper.affineFrom).toMatch(/anchors that hold still/);
    expect(rbf.affineFrom).toBe('');
    // Far under the 99 % of the frame the first version moved.
    expect(changed(paper.pixels) / (512 * 512)).toBeLessThan(0.12);
    let worst = 0;
    for (let i = 0; i < paper.pixels.length; i++) worst = Math.max(worst, Math.abs(paper.pixels[i] - rbf.pixels[i]));
    expect(worst).toBeLessThanOrEqual(1);
    expect(paper.foldPixels).toBe(rbf.foldPixels);
  });
});

describe('rbf renders the map it fitted', () => {
  const cases: [string, Pair[], number][] = [['the astronaut', LM, 512], ['a face of a group photo (inter-ocular ≈ 30 px)', smallFace(0.65, [300, 260]), 512]];
  for (const [face, lm, side] of cases) {
    it.each(NAMED)(`${face}, %s: within 0.05 px of the exact map at every pixel the Gaussians reach`, (expression) => {
      const doc = placeAnchors(emptyDoc(side, side, 'face'), landmarksToAnchors(lm, side, side), false);
      const neutral = doc.anchors.map((a) => [a.x, a.y] as Pair);
      const pose = expressionPose(doc.anchors, neutral, [{ expression, intensity: 1 }]);
      const r = core.Recipe.parse(JSON.stringify({ ...doc, method: 'rbf', keyframes: [{ name: 'neutral' }, { name: expression, positions: pose }] }));
      const w = r.createWarper(new Uint8Array(side * side * 4));
      const err = w.rbfMapError(r.positionsAt(1));
      w.free();
      r.free();
      expect(err).toBeLessThan(0.05);
    });
  }
});
