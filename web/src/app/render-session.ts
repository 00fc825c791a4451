// The page's side of rendering: follows the Editor and keeps the render workers (the pool,
// render-pool.ts) in step with it (the photo, the recipe, the pose being edited, latest wins
// while dragging), plays the animation through the Player, and starts new workers when one
// dies, from the project the page holds. It draws nothing: frames go out as `frame` events.
import { Recipe } from '../core/index.ts';
import { codeOf } from '../errors.ts';
import { positionsOf, sources, type Pair, type RecipeDoc } from '../editor/document.ts';
import { Player } from '../render/player.ts';
import { RenderClient, newestWins, type EngineSource, type WorkerLike } from '../worker/client.ts';
import type { ExportHandle } from '../worker/pool-export.ts';
import type { ExportJob, FrameResult, MeshInfo, Pose } from '../worker/protocol.ts';

export type { FrameResult, MeshInfo };
import type { Editor, Photo } from './editor.ts';
import { Emitter } from './emitter.ts';
import { RenderPool, type FrameContext } from './render-pool.ts';

export interface SessionEvents {
  /** A frame to show: the edited pose (`pose`, or `preview` while dragging), or an animation
   * frame. A preview's pixels are the listener's only while it runs (they are drawn into
   * again next): show them, keep no reference. */
  frame: { image: ImageData; label: string; kind: 'pose' | 'preview' | 'animation' | 'live'; result?: FrameResult; k?: number };
  /** The engine's mesh and sigmas for the current anchors. */
  mesh: Record<string, never>;
  playing: { playing: boolean };
  /** A new animation (frame count, timing) after a committed change. */
  source: Record<string, never>;
  /** The engine was restarted after it stopped. */
  restarted: Record<string, never>;
  /** Rendering failed (and was not a crash the session recovered from). */
  error: { error: unknown; prefix?: string };
  /** A good frame arrived (render errors shown before can go). */
  rendered: Record<string, never>;
}

const frameImage = (f: FrameResult) => new ImageData(new Uint8ClampedArray(f.pixels), f.width, f.height);

/** The settings that shape the warp (not the poses): a new recipe goes to the worker when
 * these change; poses travel as positions. */
function settingsKey(d: RecipeDoc, photo: Photo | null): string {
  return JSON.stringify([sources(d), d.anchors.map((a) => a.sigma ?? null), d.method ?? null, d.pinning ?? null, d.sigma ?? null, d.smoothing ?? null, d.filter ?? null, photo?.width, photo?.height, d.morph ?? null]);
}

export class RenderSession {
  /** The render workers: worker 0 does everything, the others draw bands of heavy frames
   * and runs of exports (render-pool.ts). */
  readonly pool: RenderPool;
  /** The newest pose wins (`newestWins`): a pose waiting behind the frame being drawn is
   * replaced (its caller gets null). */
  private readonly drawNewest = newestWins((j: { pose: Pose; preview: boolean }) => this.renderFrame(j.pose, j.preview));
  private renderLatest(pose: Pose, preview: boolean): Promise<FrameResult | null> {
    return this.drawNewest({ pose, preview });
  }
  private readonly events = new Emitter<SessionEvents>();
  private appliedKey = '';
  private playerKey = '';
  /** The photo the worker holds (cached frames belong to it), and a morph's second photo. */
  private photoShown: Photo | null = null;
  private photo2Shown: Photo | null = null;
  private recovering: Promise<boolean> | null = null;
  /** The committed document parsed by the core (timing, positions of each frame). */
  recipe: Recipe | null = null;
  mesh: MeshInfo | null = null;
  /** The last full-size frame of the edited pose (folds, the difference overlay). */
  lastFrame: FrameResult | null = null;
  /** Whether the preview shows the edited pose or an animation frame. */
  showing: 'pose' | 'frame' = 'frame';
  readonly player: Player;
  private editor!: Editor;
  /** The latest catch-up with a committed change (what `settled` waits for). */
  private catchingUp: Promise<void> = Promise.resolve();

  /** The worker starts at once (it loads the engine while the project opens). */
  constructor(
    private readonly makeWorker: () => WorkerLike,
    private readonly wasm: EngineSource,
    /** Render workers in all (1: no pool). */
    poolSize = 1,
    /** The engine time (ms) from which a frame is drawn in bands (render-pool.ts's default
     * when not given). */
    bandFromMs?: number,
  ) {
    this.pool = new RenderPool(() => this.connect(), poolSize, bandFromMs);
    this.player = new Player(
      (image, k) => {
        this.showing = 'frame';
        this.emit('frame', { image, label: `${k}@${this.editor.frameKey}`, kind: 'animation', k });
      },
      (playing) => this.emit('playing', { playing }),
      (e) => void this.recoverFrom(e).then((ok) => { if (!ok) this.emit('error', { error: e }); }),
    );
  }

  /** A new worker, watched: one found dead (closed without a word) is replaced. */
  private connect(): RenderClient {
    return new RenderClient(this.makeWorker(), this.wasm, { onDead: (e) => void this.recoverFrom(e) });
  }

  /** Worker 0. */
  private get client(): RenderClient {
    return this.pool.first;
  }

  /** Start the pool's other workers (once the first frame is up). */
  startPool(): void {
    this.pool.start();
  }

  /** One frame of the committed recipe's warp at `pose`, by the pool. */
  private renderFrame(pose: Pose, preview: boolean, how: { force?: boolean; alone?: boolean } = {}): Promise<FrameResult> {
    return this.pool.render(pose, preview, { ...this.frameContext(), ...how });
  }

  /** What the committed recipe's frames are drawn under (render-pool.ts). */
  private frameContext(): FrameContext {
    const d = this.editor.committed;
    return { method: d.method ?? 'piecewise', morph: !!d.morph };
  }

  /** Follow `editor` from now on: its changes go to the worker and the player. */
  follow(editor: Editor): void {
    this.editor = editor;
    editor.on('change', ({ photoChanged }) => {
      this.catchingUp = this.afterChange(photoChanged);
    });
    editor.on('preview', () => {
      this.player.pause();
      void this.refreshPose(true);
    });
    editor.on('revert', () => void this.refreshPose());
    editor.on('refused', () => void this.refreshPose());
    editor.on('pose', () => {
      this.player.pause();
      void this.refreshPose();
    });
    editor.on('mix', () => {
      this.player.pause();
      void this.refreshPose(true);
    });
  }

  /** Start on the editor's project at once (before the page is built): its photo and recipe
   * to the worker, its pose rendered. The editor's `start` then finds them there. */
  prime(): void {
    const p = this.editor.photo;
    const p2 = this.editor.photo2 ?? null;
    const d = this.editor.doc;
    // Sent one after the other without waiting for each answer: the worker takes them in
    // order while this thread builds the page.
    this.photoShown = p;
    this.photo2Shown = p2;
    this.appliedKey = settingsKey(d, p);
    const sent = Promise.all([this.pool.setPhoto(p), p2 ? this.client.setPhoto2({ width: p2.width, height: p2.height, data: p2.data }) : null]);
    const loaded = this.pool.loadRecipe(JSON.stringify(d));
    const v = this.editor.frameKey;
    const frame = this.renderLatest({ positions: new Float64Array(positionsOf(d, this.editor.poseKey(d)).flat()), t: this.editor.mix }, false);
    this.catchingUp = Promise.all([sent, loaded, frame]).then(([, { mesh }, f]) => {
      this.meshIs(mesh, d.anchors.length);
      if (!f) return;
      this.showing = 'pose';
      this.lastFrame = f;
      this.emit('frame', { image: frameImage(f), label: `pose@${v}`, kind: 'pose', result: f });
      this.emit('rendered', {});
    }, async (e) => {
      // Said again, and shown, by the editor's start (which finds nothing sent).
      this.photoShown = this.photo2Shown = null;
      this.appliedKey = '';
      if (!(await this.recoverFrom(e))) this.emit('error', { error: e });
    });
  }

  /** Resolves when the last committed change has reached the worker and been rendered. */
  settled(): Promise<void> {
    return this.catchingUp;
  }

  on<K extends keyof SessionEvents>(type: K, fn: (d: SessionEvents[K]) => void): () => void {
    return this.events.on(type, fn);
  }

  private emit<K extends keyof SessionEvents>(type: K, d: SessionEvents[K]): void {
    this.events.emit(type, d);
  }

  /** Resolves once the worker has loaded the engine. */
  whenReady(): Promise<unknown> {
    return this.client.whenReady();
  }

  /** The worker, for exports and the benchmark's hooks. */
  get worker(): RenderClient {
    return this.client;
  }

  /** Send the photo to the worker (cached frames and settings belong to the old one). */
  async showPhoto(): Promise<void> {
    const p = this.editor.photo;
    const p2 = this.editor.photo2 ?? null;
    this.photoShown = p;
    this.appliedKey = '';
    await this.pool.setPhoto(p);
    // The worker keeps the second photo across a new first photo: sent when it changes.
    // (Only worker 0 draws morphs.)
    if (p2 !== this.photo2Shown) {
      this.photo2Shown = p2;
      await this.client.setPhoto2(p2 && { width: p2.width, height: p2.height, data: p2.data });
    }
  }

  /** The engine's mesh and sigmas for the recipe just loaded. */
  private meshIs(mesh: MeshInfo, anchors: number): void {
    this.mesh = mesh;
    this.editor.engineSigmas = mesh.sigmas;
    // The engine lists the pins after the document's anchors.
    const all = mesh.allSources;
    this.editor.enginePins = [];
    for (let i = anchors; i < all.length / 2; i++) this.editor.enginePins.push([all[2 * i], all[2 * i + 1]]);
    this.emit('mesh', {});
  }

  /** The worker's recipe follows `d` when the warp settings changed. */
  private async ensureRecipe(d: RecipeDoc): Promise<void> {
    const key = settingsKey(d, this.photoShown);
    if (key === this.appliedKey) return;
    this.appliedKey = key;
    try {
      const { mesh } = await this.pool.loadRecipe(JSON.stringify(d));
      this.meshIs(mesh, d.anchors.length);
    } catch (e) {
      this.appliedKey = '';
      throw e;
    }
  }

  /** Render the edited pose (latest wins); `preview` = half size, while dragging. */
  async refreshPose(preview = false): Promise<void> {
    const d = this.editor.doc;
    const v = this.editor.frameKey;
    try {
      await this.ensureRecipe(d);
      const f = await this.renderLatest({ positions: new Float64Array(positionsOf(d, this.editor.poseKey(d)).flat()), t: this.editor.mix }, preview);
      if (!f) return;
      this.showing = 'pose';
      if (!f.preview) this.lastFrame = f;
      // Labelled with the version this pose was asked for, so a slower, older render never
      // passes for the current one.
      this.emit('frame', { image: frameImage(f), label: f.preview ? `preview@${v}` : `pose@${v}`, kind: f.preview ? 'preview' : 'pose', result: f });
      // A preview is on the canvas now, and nothing keeps it: the next one is drawn into it.
      if (f.preview) this.pool.recycle(f);
      this.emit('rendered', {});
    } catch (e) {
      if (await this.recoverFrom(e)) return;
      this.emit('error', { error: e });
    }
  }

  /**
   * If the worker died or its engine trapped, start a new one from the project the page
   * holds (photo and recipe), say what happened, and render again. Nothing is lost: the
   * document never lived only in the worker. Resolves to whether it recovered.
   */
  recoverFrom(e: unknown): Promise<boolean> {
    const code = codeOf(e);
    if (code !== 'ENGINE_CRASHED' && code !== 'WORKER_FAILED') return Promise.resolve(false);
    this.recovering ??= (async () => {
      this.pool.restart();
      this.appliedKey = '';
      // A new worker has neither photo.
      this.photo2Shown = null;
      await Promise.all(this.pool.all.map((c) => c.whenReady()));
      await this.showPhoto();
      this.emit('restarted', {});
      this.newPlayerSource();
      this.recovering = null;
      void this.refreshPose();
      return true;
    })().catch((error) => {
      this.recovering = null;
      this.emit('error', { error, prefix: 'The render engine could not be restarted: ' });
      return false;
    });
    return this.recovering;
  }

  /** After a committed change: the photo if it changed, a new animation, the pose. */
  private async afterChange(photoChanged: boolean): Promise<void> {
    // (Already there when `prime` sent it.)
    if (photoChanged && (this.photoShown !== this.editor.photo || this.photo2Shown !== (this.editor.photo2 ?? null))) await this.showPhoto();
    this.newPlayerSource();
    this.player.pause();
    await this.refreshPose();
  }

  /** Parse the committed document for playback; frames whose anchor positions did not
   * change, under the same warp settings and photo, keep their cached pixels. */
  newPlayerSource(): void {
    const d = this.editor.committed;
    const old = this.recipe;
    const oldKey = this.playerKey;
    let r: Recipe;
    try {
      r = Recipe.parse(JSON.stringify(d));
    } catch (e) {
      this.recipe = null;
      this.emit('error', { error: e });
      return;
    }
    this.recipe = r;
    const times = Array.from(r.frameTimes());
    this.playerKey = settingsKey(d, this.editor.photo);
    const sameSettings = old !== null && oldKey === this.playerKey && this.photoShown === this.editor.photo && this.photo2Shown === (this.editor.photo2 ?? null);
    const oldTimes = old ? Array.from(old.frameTimes()) : [];
    const unchanged = (k: number) => {
      if (!sameSettings || !old || oldTimes.length !== times.length) return false;
      const a = old.positionsAt(oldTimes[k]);
      const b = r.positionsAt(times[k]);
      return a.length === b.length && a.every((v, i) => v === b[i]);
    };
    this.player.setSource({
      frameCount: r.frameCount,
      fps: r.fps,
      order: Array.from(r.playbackOrder()),
      once: r.loopMode === 'once',
      render: async (k) => {
        // Positions first: `r` is freed when the next edit replaces it.
        const positions = r.positionsAt(times[k] ?? 0);
        await this.ensureRecipe(this.editor.committed);
        return frameImage(await this.renderFrame({ positions, t: times[k] ?? 0 }, false));
      },
    }, unchanged);
    old?.free();
    this.emit('source', {});
  }

  /** Show the camera's pose `positions` at working size (the newest wins: an older one still
   * waiting resolves to null). Resolves once the frame is on the preview. */
  async showLive(positions: Pair[]): Promise<FrameResult | null> {
    if (this.player.playing) this.player.pause();
    await this.ensureRecipe(this.editor.committed);
    const f = await this.renderLatest({ positions: new Float64Array(positions.flat()) }, false);
    if (!f) return null;
    this.showing = 'pose';
    this.emit('frame', { image: frameImage(f), label: `live@${this.editor.frameKey}`, kind: 'live', result: f });
    return f;
  }

  /** A frame of anchors at `positions` (half size where it can), outside the latest-wins
   * pose rendering: for thumbnails. The worker's recipe is the committed document's. */
  async renderStill(positions: Pair[]): Promise<ImageData> {
    await this.ensureRecipe(this.editor.committed);
    return frameImage(await this.renderFrame({ positions: new Float64Array(positions.flat()), t: this.editor.mix }, true));
  }

  /** How much the committed recipe folds at `positions` (folded triangles and pixels), in a
   * full render at working size (not shown). */
  async foldsAt(positions: Pair[]): Promise<number> {
    await this.ensureRecipe(this.editor.committed);
    const f = await this.renderFrame({ positions: new Float64Array(positions.flat()), t: this.editor.mix }, false);
    return f.foldedTriangles.length + f.foldPixels + f.secondPhotoFolds;
  }

  /** The benchmark's: `RenderPool.timeFrames` for the edited pose. */
  async timeFrames(n: number, pooled: boolean): Promise<{ ms: number; engineMs: number; banded: number }> {
    const d = this.editor.committed;
    await this.ensureRecipe(d);
    const pose = { positions: new Float64Array(positionsOf(d, this.editor.poseKey(d)).flat()), t: this.editor.mix };
    return this.pool.timeFrames(pose, this.frameContext(), n, pooled);
  }

  /** Export the animation, by the pool (render-pool.ts says which exports it splits).
   * Resolves to null if cancelled. */
  exportAnimation(job: ExportJob, progress: (p: number) => void): ExportHandle {
    // Playback waits while the export runs, and goes on afterwards if nothing else stopped
    // it: the export renders the same frames on every core, and a preview playing beside it
    // (frames past the cache rendered again, drawn on the page) took a third longer on two
    // cores. Play, Pause, a seek or an edit meanwhile is the person's (`Player.suspend`),
    // and so is the pose they are looking at.
    const resume = this.player.suspend();
    const h = this.pool.exportAnimation(job, this.recipe?.frameCount ?? 0, progress);
    const done = h.done.finally(() => {
      if (this.showing === 'frame') resume();
    });
    return { done, cancel: h.cancel };
  }

  /** Play, or pause; from the edited pose, playback starts at the current frame. */
  togglePlay(): void {
    if (this.player.playing) this.player.pause();
    else {
      if (this.showing === 'pose') void this.player.seek(this.player.frame);
      this.player.play();
    }
  }
}
