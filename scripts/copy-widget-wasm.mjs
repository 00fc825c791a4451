// After the widget build: put the .wasm beside dist/widget/face-warp.js, where it looks by default.
import { copyFileSync } from 'node:fs';
copyFileSync(new URL('../web/src/core/pkg/facewarp_core_bg.wasm', import.meta.url), new URL('../dist/widget/facewarp_core_bg.wasm', import.meta.url));
console.log('dist/widget/facewarp_core_bg.wasm');
