// Plays an animation in real time from frames rendered elsewhere (the worker): caches
// them, prefetches the next ones, and drops the cache when the document changes.

export interface PlayerSource {
  frameCount: number;
  fps: number;
  /** Frame indices of one cycle (ping-pong goes back down). */
  order: number[];
  once: boolean;
  /** Render frame k (t = k / (frameCount − 1)). */
  render(k: number): Promise<ImageData>;
}

export class Player {
  private cache = new Map<number, ImageData>();
  private inflight = new Map<number, Promise<ImageData>>();
  private source: PlayerSource | null = null;
  private generation = 0;
  private step = 0;
  private raf = 0;
  private last = 0;
  playing = false;
  frame = 0;

  constructor(
    private readonly draw: (img: ImageData, frame: number) => void,
    private readonly onState: (playing: boolean) => void,
    private readonly onError: (e: unknown) => void,
    private readonly onEnded: () => void = () => {},
  ) {}

  /**
   * New frames (after an edit). `unchanged(k)` says which cached frames the edit did not
   * touch: those are kept, the rest re-rendered when needed.
   */
  setSource(src: PlayerSource, unchanged: (k: number) => boolean = () => false): void {
    this.source = src;
    this.generation++;
    for (const k of [...this.cache.keys()]) if (k >= src.frameCount || !unchanged(k)) this.cache.delete(k);
    this.inflight.clear();
    if (this.frame >= src.frameCount) this.frame = 0;
    this.step = Math.max(0, src.order.indexOf(this.frame));
  }

  get frameCount(): number {
    return this.source?.frameCount ?? 0;
  }

  private get(k: number): Promise<ImageData> {
    const hit = this.cache.get(k);
    if (hit) return Promise.resolve(hit);
    let p = this.inflight.get(k);
    if (!p && this.source) {
      const gen = this.generation;
      p = this.source.render(k).then((img) => {
        if (gen === this.generation) this.cache.set(k, img);
        this.inflight.delete(k);
        return img;
      });
      this.inflight.set(k, p);
    }
    return p ?? Promise.reject(new Error('nothing to play'));
  }

  /** Show frame k (pauses). */
  async seek(k: number): Promise<void> {
    this.pause();
    if (!this.source) return;
    this.frame = k;
    this.step = Math.max(0, this.source.order.indexOf(k));
    const gen = this.generation;
    try {
      const img = await this.get(k);
      if (gen === this.generation && this.frame === k) this.draw(img, k);
    } catch (e) {
      this.onError(e);
    }
  }

  play(): void {
    if (this.playing || !this.source) return;
    this.playing = true;
    this.onState(true);
    this.last = performance.now();
    const tick = (now: number) => {
      if (!this.playing || !this.source) return;
      const src = this.source;
      const period = 1000 / src.fps;
      const next = src.order[(this.step + 1) % src.order.length];
      const ready = this.cache.get(next);
      if (!ready) {
        this.get(next).catch((e) => {
          this.pause();
          this.onError(e);
        });
        this.last = now;
      } else if (now - this.last >= period) {
        this.last = now - ((now - this.last) % period);
        this.step = (this.step + 1) % src.order.length;
        if (src.once && this.step === 0) {
          this.pause();
          this.onEnded();
          return;
        }
        this.frame = next;
        this.draw(ready, next);
        // Prefetch a few ahead so playback stays real-time.
        for (let i = 1; i <= 3; i++) this.get(src.order[(this.step + i) % src.order.length]).catch(() => {});
      }
      this.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
  }

  pause(): void {
    if (!this.playing) return;
    this.playing = false;
    cancelAnimationFrame(this.raf);
    this.onState(false);
  }
}
