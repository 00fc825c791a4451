// After the widget build: put the .wasm beside dist/widget/face-warp.js, where it looks by
// default, and the element's types beside it (the npm package's `facewarp/widget` types).
import { copyFileSync } from 'node:fs';
copyFileSync(new URL('../web/src/core/pkg/facewarp_core_bg.wasm', import.meta.url), new URL('../dist/widget/facewarp_core_bg.wasm', import.meta.url));
copyFileSync(new URL('../web/src/widget/types/face-warp.d.ts', import.meta.url), new URL('../dist/widget/face-warp.d.ts', import.meta.url));
copyFileSync(new URL('../web/src/widget/types/custom-elements.json', import.meta.url), new URL('../dist/widget/custom-elements.json', import.meta.url));
console.log('dist/widget/facewarp_core_bg.wasm, dist/widget/face-warp.d.ts, dist/widget/custom-elements.json');
