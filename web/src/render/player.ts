// Plays a recipe: renders frames on demand through the core, caches them as ImageData,
// and shows them in real time on a canvas. Re-renders only what a settings change
// invalidated (here: everything, when the method changes).
import type { Recipe, Warper } from '../core/index.ts';

export interface PlayerEvents {
  onFrame?: (frame: number, info: { foldedTriangles: number; foldPixels: number }) => void;
  onError?: (e: unknown) => void;
}

export class Player {
  private cache: (ImageData | null)[];
  private order: Uint32Array;
  private step = 0;
  private raf = 0;
  private last = 0;
  playing = false;
  frame = 0;

  constructor(
    private readonly ctx: CanvasRenderingContext2D,
    private readonly warper: Warper,
    private readonly recipe: Recipe,
    private readonly events: PlayerEvents = {},
  ) {
    this.cache = new Array(recipe.frameCount).fill(null);
    this.order = recipe.playbackOrder();
  }

  get frameCount(): number {
    return this.cache.length;
  }

  /** Drop cached frames (after a change that affects every frame). */
  invalidate(): void {
    this.cache.fill(null);
    this.show(this.frame);
  }

  /** Render (or fetch from cache) frame `k` and draw it. Returns false if the core refused. */
  show(k: number): boolean {
    this.frame = k;
    let img = this.cache[k];
    if (!img) {
      const t = this.recipe.frameTimes()[k] ?? 0;
      try {
        const info = this.warper.render(this.recipe.positionsAt(t));
        const w = this.warper.width;
        const h = this.warper.height;
        // Copy out of wasm memory: the view is only valid until the next call.
        img = new ImageData(new Uint8ClampedArray(this.warper.outputView()), w, h);
        this.events.onFrame?.(k, { foldedTriangles: info.foldedTriangles.length, foldPixels: info.foldPixels });
        info.free();
      } catch (e) {
        this.pause();
        this.events.onError?.(e);
        return false;
      }
      this.cache[k] = img;
    }
    this.ctx.putImageData(img, 0, 0);
    return true;
  }

  play(): void {
    if (this.playing) return;
    this.playing = true;
    this.last = performance.now();
    const tick = (now: number) => {
      if (!this.playing) return;
      const period = 1000 / this.recipe.fps;
      if (now - this.last >= period) {
        this.last += period * Math.floor((now - this.last) / period);
        this.step = (this.step + 1) % this.order.length;
        if (this.recipe.loopMode === 'once' && this.step === 0) {
          this.pause();
          return;
        }
        if (!this.show(this.order[this.step])) return;
      }
      this.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
  }

  pause(): void {
    this.playing = false;
    cancelAnimationFrame(this.raf);
  }

  /** Jump to frame `k` (pauses). */
  seek(k: number): void {
    this.pause();
    const i = this.order.indexOf(k);
    this.step = i >= 0 ? i : 0;
    this.show(k);
  }
}
