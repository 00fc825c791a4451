// After the widget build: put the .wasm beside dist/widget/face-warp.js, where it looks by
// default, and the element's types beside it (the npm package's `facewarp/widget` types).
// And check that the module names the .wasm as a literal a host's bundler sees
// (widget/wasm-source.ts says why): a build that no longer folds it fails here.
import { copyFileSync, readFileSync } from 'node:fs';
if (!readFileSync(new URL('../dist/widget/face-warp.js', import.meta.url), 'utf8').includes('new URL("facewarp_core_bg.wasm", import.meta.url)')) {
  console.error('dist/widget/face-warp.js does not name its .wasm as new URL("facewarp_core_bg.wasm", import.meta.url): a host bundling it would leave the .wasm out (see web/src/widget/wasm-source.ts)');
  process.exit(1);
}
copyFileSync(new URL('../web/src/core/pkg/facewarp_core_bg.wasm', import.meta.url), new URL('../dist/widget/facewarp_core_bg.wasm', import.meta.url));
copyFileSync(new URL('../web/src/widget/types/face-warp.d.ts', import.meta.url), new URL('../dist/widget/face-warp.d.ts', import.meta.url));
copyFileSync(new URL('../web/src/widget/types/custom-elements.json', import.meta.url), new URL('../dist/widget/custom-elements.json', import.meta.url));
console.log('dist/widget/facewarp_core_bg.wasm, dist/widget/face-warp.d.ts, dist/widget/custom-elements.json');
