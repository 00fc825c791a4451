// The panels built after the first frame is on the screen (main.ts imports this module
// then, so their code is neither fetched nor evaluated before that frame): everything but
// the viewport, which shows the frame. (The app's first script 153 → 93 KB: it ran 4–30 ms
// sooner after navigation in alternated visits.)
export { cameraPanel } from './panels/camera.ts';
export { chipsPanel } from './panels/chips.ts';
export { exportPanel } from './panels/export.ts';
export { facePanel } from './panels/face.ts';
export { foldsPanel } from './panels/folds.ts';
export { hintsPanel } from './panels/hints.ts';
export { inspectorPanel } from './panels/inspector.ts';
export { morphPanel } from './panels/morph.ts';
export { overlaysPanel } from './panels/overlays.ts';
export { photoPanel } from './panels/photo.ts';
export { timelinePanel } from './panels/timeline.ts';
