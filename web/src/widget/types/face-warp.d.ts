// Types for the <face-warp> element (the `facewarp/widget` and `facewarp/widget/single`
// entries of the npm package; copied beside the built widget as dist/widget/face-warp.d.ts).
// Kept by hand beside web/src/widget/face-warp.ts; a test compiles a host file against it.

/** When the animation starts by itself: on load, when scrolled into view, on hover or click. */
export type FaceWarpPlayOn = 'load' | 'visible' | 'hover' | 'click';

/** What the element says happened, as `event.detail` (errors also carry it on the event). */
export interface FaceWarpEventDetail {
  /** `width`, `height`: the frames' size in pixels (the photo's, or smaller: the size the
   * widget shows at on the screen, in device pixels). */
  ready: { frames: number; width: number; height: number };
  frame: { frame: number; interactive?: boolean };
  play: Record<string, never>;
  pause: Record<string, never>;
  ended: Record<string, never>;
  /** The page's render worker stopped and a new one took over (the widget plays on). */
  restart: { code: string; message: string };
  /** A stable code (BAD_SRC, BAD_RECIPE, IMAGE_LOAD_FAILED, CORS_BLOCKED, CSP_BLOCKED,
   * BAD_METHOD, BAD_FILTER, NO_SECOND_PHOTO, WASM_LOAD_FAILED, WORKER_FAILED, …) and a message. */
  error: { code: string; message: string };
}

export type FaceWarpEventMap = {
  [K in keyof FaceWarpEventDetail]: CustomEvent<FaceWarpEventDetail[K]> & (K extends 'error' ? FaceWarpEventDetail['error'] : unknown);
};

export declare class FaceWarpElement extends HTMLElement {
  /* Attributes without a property of their own: `alt` (the accessible name; default the
   * recipe's name), `play-on`, `wasm-url`. Styling: the parts frame, canvas, controls,
   * play-button, scrubber, handles, handle, message, and the custom properties
   * --face-warp-button-bg, --face-warp-button-fg, --face-warp-controls-shade,
   * --face-warp-accent. */
  /** The photo (attribute `src`): http(s):, blob: or data:image/… URLs; else the recipe's image.src. */
  src: string;
  /** A morph recipe's second photo (attribute `src2`); else the recipe's morph.image.src. */
  src2: string;
  /** The recipe: an object or JSON text (or the `recipe` attribute: its URL). */
  recipe: unknown;
  /** Overrides the recipe's warp method (a name from the core's method list). */
  method: string | null;
  /** Overrides the recipe's resampling filter: bilinear, bicubic or lanczos3. */
  filter: string | null;
  playOn: FaceWarpPlayOn | null;
  autoplay: boolean;
  loop: boolean;
  controls: boolean;
  /** Visitors may drag the moving anchors. */
  interactive: boolean;
  readonly playing: boolean;
  readonly frameCount: number;
  /** The frame shown (0-based); setting it shows that frame. */
  currentFrame: number;
  play(): void;
  pause(): void;
  addEventListener<K extends keyof FaceWarpEventMap>(type: K, listener: (this: FaceWarpElement, ev: FaceWarpEventMap[K]) => unknown, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof FaceWarpEventMap>(type: K, listener: (this: FaceWarpElement, ev: FaceWarpEventMap[K]) => unknown, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'face-warp': FaceWarpElement;
  }
}
