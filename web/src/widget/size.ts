// How big a widget draws its frames: as big as its canvas shows on the screen, in device
// pixels, and never bigger than the photo as decoded. A 150 px thumbnail of a 1024² photo
// then warps and caches 150² frames, not 1024² ones scaled down by the browser (which
// also aliases at such ratios). The widget keeps the photo's size on the page whatever
// the frames' size (`keepLayout`), and follows its canvas when it grows or shrinks
// (`watchShownWidth`), with some slack so a small change does not start the frames anew.

export interface Size {
  width: number;
  height: number;
}

/** Frames are drawn smaller than the photo only when the screen needs at most this share
 * of its width (below it, the pixels saved are worth a second resampling). */
export const SHRINK_AT = 0.75;
/** A widget whose canvas grows past this share of the frames' width draws them again at
 * the new size (and shrinks them below `SHRINK_AT` of it). */
export const GROW_AT = 1.2;
/** The narrowest frames drawn (a photo narrower than this is drawn at its own size). */
export const MIN_WIDTH = 48;

/**
 * The size to draw frames at for a photo decoded at `photo`, its canvas `shownWidth` device
 * pixels wide on the screen, frames drawn at `current` now (the photo's size when none yet):
 * null when they should stay as they are. A canvas not laid out (0 wide: hidden, not yet in
 * a page) changes nothing.
 */
export function frameSize(photo: Size, shownWidth: number, current: Size = photo): Size | null {
  if (!(shownWidth > 0) || photo.width < 1 || photo.height < 1) return null;
  const width = Math.min(photo.width, Math.max(MIN_WIDTH, Math.ceil(shownWidth)));
  const now = current.width;
  const smaller = width <= now * SHRINK_AT;
  // Grows by enough, or to the photo's own size (the most it can show).
  const larger = width > now && (width >= now * GROW_AT || width === photo.width);
  if (!smaller && !larger) return null;
  return { width, height: Math.max(1, Math.round((width * photo.height) / photo.width)) };
}

/**
 * A photo's size as decoded at most, from the size its header gave (`shape`, null when it
 * did not say) and a decoding of it (`decoded`, at most that size): the header's when the
 * decoding has its shape, else the header's turned (an EXIF orientation turned it), else,
 * with no header size, the decoding's own.
 */
export function naturalOf(shape: Size | null, decoded: Size): Size {
  if (!shape) return decoded;
  const same = Math.abs(decoded.width / decoded.height - shape.width / shape.height) <= Math.abs(decoded.width / decoded.height - shape.height / shape.width);
  return same ? shape : { width: shape.height, height: shape.width };
}

/** The canvas's width on the page now, in device pixels (0 when it is not laid out): its
 * layout width, times the CSS `zoom` of it and its ancestors (a page zoomed 2× shows it at
 * twice the pixels), times the screen's pixel ratio. A CSS transform scaling it is not
 * counted (it does not change the layout). The one measure of the widget's size: the
 * ResizeObserver of `watchShownWidth` only says when to measure again (its device-pixel box
 * counted zoom where this did not, and missed an emulated pixel ratio, so the two took
 * turns: a widget in a `zoom: 2` container refitted to 400 px, then back to 200). */
export function shownWidth(canvas: HTMLCanvasElement): number {
  const w = parseFloat(getComputedStyle(canvas).width);
  const zoom = (canvas as { currentCSSZoom?: number }).currentCSSZoom ?? 1;
  return (Number.isFinite(w) ? w : 0) * (Number.isFinite(zoom) && zoom > 0 ? zoom : 1) * (globalThis.devicePixelRatio || 1);
}

/**
 * The canvas keeps the place a canvas of the photo's own size would take (the widget's
 * size on the page does not depend on the frames'): as wide as the photo when nothing
 * sets the widget's width, as wide as the widget when something does.
 */
export function keepLayout(canvas: HTMLCanvasElement, photo: Size): void {
  canvas.style.width = `${photo.width}px`;
}

/** `canvas` made `size` pixels, in the place on the page of a photo of `natural` size (decoded
 * at most; before the photo is decoded, its own size), its `host` of the photo's shape. */
export function takePlace(canvas: HTMLCanvasElement, host: HTMLElement, natural: Size, size: Size = natural): void {
  canvas.width = size.width;
  canvas.height = size.height;
  keepLayout(canvas, natural);
  host.style.aspectRatio = `${natural.width} / ${natural.height}`;
}

/**
 * Calls `changed(width)` (device pixels) when the canvas's width on the screen settles on a
 * new value (after `settleMs` without change: a window being dragged wider asks once). While
 * `held()` (a visitor drags a point or holds to compare), the width waits until the pointer
 * or key is released on `host`. Returns a function that stops watching.
 */
export function watchShownWidth(canvas: HTMLCanvasElement, host: HTMLElement, changed: (width: number) => void, held: () => boolean, settleMs = 250): () => void {
  if (typeof ResizeObserver !== 'function') return () => {};
  let timer = 0;
  let last = -1;
  let pending: number | null = null;
  const settle = (width: number) => {
    if (held()) pending = width;
    else changed(width);
  };
  const released = () => setTimeout(() => {
    const w = pending;
    pending = null;
    if (w !== null) settle(w);
  });
  const observer = new ResizeObserver(() => {
    // Observed in device pixels, so a change of zoom or of the pixel ratio is heard too.
    const width = shownWidth(canvas);
    if (width === last) return;
    last = width;
    clearTimeout(timer);
    timer = window.setTimeout(() => settle(width), settleMs);
  });
  try {
    observer.observe(canvas, { box: 'device-pixel-content-box' });
  } catch {
    observer.observe(canvas);
  }
  const types = ['pointerup', 'pointercancel', 'keyup'] as const;
  for (const t of types) host.addEventListener(t, released);
  return () => {
    clearTimeout(timer);
    observer.disconnect();
    for (const t of types) host.removeEventListener(t, released);
  };
}
