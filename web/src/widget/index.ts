// The widget's entry: `<script type="module" src=".../face-warp.js">` defines <face-warp>.
import { defineFaceWarp, FaceWarpElement } from './face-warp.ts';

defineFaceWarp();

export { defineFaceWarp, FaceWarpElement };
