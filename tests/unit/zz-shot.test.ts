import { readFileSync, writeFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { it } from 'vitest';
import { loadCoreNode } from '../../web/src/core/node.js';
import { emptyDoc, placeAnchors, type Pair } from '../../web/src/editor/document.ts';
import { landmarksToAnchors } from '../../web/src/face/anchors.ts';
import { expressionPose } from '../../web/src/face/presets.ts';
it('crops', async () => {
  const core = await loadCoreNode();
  const photo = PNG.sync.read(readFileSync('tests/fixtures/astronaut.png'));
  const LM: Pair[] = JSON.parse(readFileSync('tests/fixtures/astronaut-landmarks.json', 'utf8'));
  const exprs = (process.env.EXPRS ?? 'happy,surprise,big-smile,anger,sad').split(',');
  const [x0, y0, w, h] = (process.env.BOX ?? '150,50,150,170').split(',').map(Number);
  const methods = (process.env.METHODS ?? 'piecewise,rbf').split(',');
  const out = new PNG({ width: w * (1 + methods.length), height: h * exprs.length });
  exprs.forEach((e, row) => {
    const doc = placeAnchors(emptyDoc(512, 512, 'a'), landmarksToAnchors(LM, 512, 512), false);
    const pose = expressionPose(doc.anchors, doc.anchors.map((a) => [a.x, a.y] as Pair), [{ expression: e, intensity: 1 }]);
    const imgs = [photo.data, ...methods.map((m) => {
      const r = core.Recipe.parse(JSON.stringify({ ...doc, method: m, keyframes: [{}, { positions: pose }] }));
      const wp = r.createWarper(new Uint8Array(photo.data)); wp.render(r.positionsAt(1)).free();
      return new Uint8Array(wp.output());
    })];
    imgs.forEach((d, col) => {
      for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) for (let c = 0; c < 4; c++)
        out.data[((row * h + y) * out.width + col * w + x) * 4 + c] = d[((y0 + y) * 512 + x0 + x) * 4 + c];
    });
  });
  writeFileSync(process.env.OUT ?? '/tmp/expr-crops.png', PNG.sync.write(out));
});
