// Plays an animation in real time from frames rendered elsewhere (the worker): caches
// them within a memory budget (past it, the frames due furthest ahead in the playing order
// go first, and are rendered again when due), prefetches the next ones, and drops the cache
// when the document changes.

const MB = 1024 * 1024;

/**
 * The frame cache's budget: 1/32 of the device's memory as the browser reports it
 * (`navigator.deviceMemory`, in GB, 4 where unknown), between 64 and 256 MB. A 1000-frame
 * animation at 1024² would need 4 GB; past the budget, frames are rendered again when due
 * (a few ms each in the worker), so the frame rate holds and memory stays flat.
 */
export function cacheBudget(deviceMemoryGb = (globalThis.navigator as { deviceMemory?: number } | undefined)?.deviceMemory): number {
  const gb = typeof deviceMemoryGb === 'number' && deviceMemoryGb > 0 ? deviceMemoryGb : 4;
  return Math.round(Math.min(256 * MB, Math.max(64 * MB, (gb * 1024 * MB) / 32)));
}

/** How many frames ahead playback prefetches (kept in the cache whatever the budget). */
const AHEAD = 3;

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
  /** Frames by index. */
  private cache = new Map<number, ImageData>();
  private bytes = 0;
  private inflight = new Map<number, Promise<ImageData>>();
  private source: PlayerSource | null = null;
  private generation = 0;
  private step = 0;
  private raf = 0;
  private last = 0;
  playing = false;
  frame = 0;
  /** Plays, pauses, seeks and new sources so far (`suspend` resumes only if none came since). */
  private touches = 0;

  constructor(
    private readonly draw: (img: ImageData, frame: number) => void,
    private readonly onState: (playing: boolean) => void,
    private readonly onError: (e: unknown) => void,
    private readonly onEnded: () => void = () => {},
    /** Bytes the cache may hold: a number, or asked each time (a widget's share of its
     * page's budget, which changes as widgets come and go). */
    private readonly budget: number | (() => number) = cacheBudget(),
  ) {}

  /** The cache's budget now (bytes). */
  get budgetBytes(): number {
    return typeof this.budget === 'function' ? this.budget() : this.budget;
  }

  /** Bytes of the frames cached now (at most the budget, but for the frames due next). */
  get cacheBytes(): number {
    return this.bytes;
  }

  private forget(k: number): void {
    const img = this.cache.get(k);
    if (!img) return;
    this.bytes -= img.data.byteLength;
    this.cache.delete(k);
  }

  /** Cache frame k, then, past the budget, drop the frames due furthest ahead in the
   * playing order from here; the frames due next (and k) stay. (Dropping the least recently
   * shown instead, an animation longer than the budget missed every frame: played in order,
   * the frame dropped was always the next one due. Now the frames that fit stay, and only
   * the rest are rendered again each time round.) */
  private keep(k: number, img: ImageData): void {
    this.forget(k);
    this.cache.set(k, img);
    this.bytes += img.data.byteLength;
    this.trim(k);
  }

  /** Drop frames past the budget (as `keep` does; after the budget shrank: a widget joined
   * its page), all but the frames due next and `k`. */
  trim(k = this.frame): void {
    const budget = this.budgetBytes;
    if (this.bytes <= budget) return;
    const order = this.source?.order ?? [];
    // Steps until each frame is due again (frames of another order: furthest of all).
    const dueIn = new Map<number, number>();
    for (let i = 1; i <= order.length; i++) {
      const f = order[(this.step + i) % order.length];
      if (!dueIn.has(f)) dueIn.set(f, i);
    }
    const keepAnyway = (f: number) => f === k || (dueIn.get(f) ?? Infinity) <= AHEAD;
    const furthest = [...this.cache.keys()].filter((f) => !keepAnyway(f)).sort((a, b) => (dueIn.get(b) ?? Infinity) - (dueIn.get(a) ?? Infinity));
    for (const f of furthest) {
      if (this.bytes <= budget) break;
      this.forget(f);
    }
  }

  /**
   * New frames (after an edit). `unchanged(k)` says which cached frames the edit did not
   * touch: those are kept, the rest re-rendered when needed.
   */
  setSource(src: PlayerSource, unchanged: (k: number) => boolean = () => false): void {
    this.source = src;
    this.touches++;
    this.generation++;
    for (const k of [...this.cache.keys()]) if (k >= src.frameCount || !unchanged(k)) this.forget(k);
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
      p = this.source.render(k).then(
        (img) => {
          if (gen === this.generation) this.keep(k, img);
          this.inflight.delete(k);
          return img;
        },
        (e: unknown) => {
          // A failed frame is asked for again next time, not failed forever.
          if (gen === this.generation) this.inflight.delete(k);
          throw e;
        },
      );
      this.inflight.set(k, p);
    }
    return p ?? Promise.reject(new Error('nothing to play'));
  }

  /** Show frame k (pauses). */
  async seek(k: number): Promise<void> {
    this.pause();
    this.touches++;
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
    this.touches++;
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
    this.touches++;
    cancelAnimationFrame(this.raf);
    this.onState(false);
  }

  /** Pause for a while (an export): the returned `resume` plays again if it was playing and
   * nothing has played, paused, sought or replaced the source since. */
  suspend(): () => void {
    if (!this.playing) return () => {};
    this.pause();
    const at = this.touches;
    return () => {
      if (this.touches === at) this.play();
    };
  }
}
