// Hold to compare, in the widget: holding C while the widget has focus, or pressing and
// holding on it (half a second, without moving), shows the original photo until released.

const HOLD_MS = 500;

export function holdToCompare(host: HTMLElement, canvas: HTMLCanvasElement, original: () => ImageData | null, shown: () => ImageData | null, busy: () => boolean): () => boolean {
  let comparing = false;
  let timer = 0;
  let start: { x: number; y: number } | null = null;
  const set = (on: boolean) => {
    const img = on ? original() : shown();
    if (on === comparing || !img) return;
    comparing = on;
    canvas.getContext('2d')!.putImageData(img, 0, 0);
    host.toggleAttribute('comparing', on);
  };
  host.addEventListener('keydown', (e) => { if (e.key === 'c' || e.key === 'C') set(true); });
  host.addEventListener('keyup', (e) => { if (e.key === 'c' || e.key === 'C') set(false); });
  canvas.addEventListener('pointerdown', (e) => {
    start = { x: e.clientX, y: e.clientY };
    // Not while a point is being dragged (an interactive widget's press on a point).
    timer = window.setTimeout(() => { if (!busy()) set(true); }, HOLD_MS);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (start && Math.hypot(e.clientX - start.x, e.clientY - start.y) > 4) clearTimeout(timer);
  });
  for (const type of ['pointerup', 'pointercancel', 'pointerleave'] as const) {
    canvas.addEventListener(type, () => {
      clearTimeout(timer);
      start = null;
      set(false);
    });
  }
  // Whether the original is showing (frames that arrive meanwhile wait).
  return () => comparing;
}
