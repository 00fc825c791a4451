// <face-warp>: a live facial-expression animation for other people's pages.
// All widgets on a page share one wasm module (for recipes) and one render worker (a
// session each). Every attribute is untrusted; failures become `error` events and a
// visible message, never an uncaught exception or a blank box; a widget not yet given its
// recipe or photo waits (`inputs.ts`). The engine, fetching, comparing, dragging a point
// (`drag.ts`), the frames' size (`size.ts`), styles and attribute parsing are files of their own.
import { codeOf, messageOf } from '../errors.ts';
import { Player } from '../render/player.ts';
import type { RecipeSummary } from '../worker/protocol.ts';
import { filterAttr, methodAttr } from './attributes.ts';
import { decodeToFit, fetchPhoto, WidgetPhotos, type FittedPhoto } from './fetch.ts';
import { inputsOf, photoUrl, secondPhotoUrl, watchInline, whenParsed } from './inputs.ts';
import { PointDrag } from './drag.ts';
import { currentEngine, engine, frameShare, register, WidgetSession, withEngine } from './engine.ts';
import { holdToCompare } from './compare.ts';
import { shadowParts } from './style.ts';
import { FaceWarpProps } from './props.ts';
import { frameSize, shownWidth, takePlace, watchShownWidth, type Size } from './size.ts';

export class FaceWarpElement extends FaceWarpProps {
  /** Tests only: the page's render worker closes itself without a word. */
  static injectWorkerClose(): void { currentEngine()?.client.injectClose(); }

  static observedAttributes = ['alt', 'src', 'src2', 'recipe', 'method', 'filter', 'autoplay', 'loop', 'controls', 'play-on', 'interactive', 'wasm-url'];

  /** Its shadow root's parts (style.ts). */
  private readonly ui = shadowParts(this.attachShadow({ mode: 'open' }));
  private summary: RecipeSummary | null = null;
  private recipeValue: unknown = undefined;
  private player: Player;
  /** The last frame drawn (drawn again after a compare), and whether the original shows. */
  private shown: ImageData | null = null;
  private comparing: () => boolean;
  private loadToken = 0;
  /** The load that failed (its token): its photo, decoded after the failure, is not shown
   * over the message as a poster. */
  private failedLoad = -1;
  private loadQueued = false;
  private visible = true;
  private wantPlaying = false;
  private userPaused = false;
  private pose: Float64Array | null = null;
  /** The points a visitor may drag (interactive widgets). */
  private drag: PointDrag;
  private observer: IntersectionObserver | null = null;
  /** While on a page: stop watching its size and its inline recipe; stop waiting (inputs.ts). */
  private unwatch: Array<() => void> = [];
  private unwait: () => void = () => {};

  constructor() {
    super();
    this.player = new Player(
      (img, k) => {
        this.shown = img;
        this.posed = false;
        if (!this.comparing()) this.ui.canvas.getContext('2d')!.putImageData(img, 0, 0);
        this.ui.scrubber.value = String(k);
        this.emit('frame', { frame: k });
      },
      (playing) => {
        this.ui.playBtn.textContent = playing ? 'Pause' : 'Play';
        // (Not while the frames change size: the animation carries on.)
        if (!this.refitting) this.emit(playing ? 'play' : 'pause', {});
      },
      (e) => {
        // The worker went away: a new one takes over and the animation carries on.
        if (codeOf(e) !== 'ENGINE_RESTARTED') this.fail(e);
        // The new worker has (or will have) this widget's session: play on.
        else if (this.wantPlaying && !this.userPaused && this.visible) queueMicrotask(() => this.player.play());
      },
      () => this.emit('ended', {}),
      // Each widget caches within its share of the page's budget (engine.ts).
      frameShare,
    );
    this.ui.playBtn.addEventListener('click', () => (this.player.playing ? this.pause() : this.play()));
    this.ui.scrubber.addEventListener('input', () => {
      this.userPaused = true;
      void this.player.seek(Number(this.ui.scrubber.value));
    });
    this.addEventListener('pointerenter', () => { if (this.playOn === 'hover') this.play(); });
    this.addEventListener('pointerleave', () => { if (this.playOn === 'hover' && !this.drag.active) this.pause(); });
    this.ui.canvas.addEventListener('click', () => {
      if (this.playOn === 'click' && !this.interactive) this.player.playing ? this.pause() : this.play();
    });
    this.drag = new PointDrag({
      canvas: this.ui.canvas,
      handles: this.ui.handles,
      interactive: () => this.interactive,
      pose: () => this.pose,
      moving: () => this.summary?.moving ?? [],
      travel: () => this.summary?.travel ?? [],
      label: (i) => this.summary?.labels[i],
      pause: () => this.player.pause(),
      canDraw: () => currentEngine() !== null,
      draw: (positions) => this.drawPose(positions),
    });
    this.comparing = holdToCompare(this, this.ui.canvas, () => this.link.content?.photo ?? null, () => this.shown, () => this.drag.active);
  }

  // ------------------------------------------------------------ properties (the attributes' in props.ts)

  /** The recipe as an object or JSON text (overrides the attribute and inline script). */
  get recipe(): unknown { return this.recipeValue ?? this.getAttribute('recipe'); }
  set recipe(v: unknown) {
    if (typeof v === 'string' && !v.trim().startsWith('{')) {
      this.recipeValue = undefined;
      this.setAttribute('recipe', v);
      return;
    }
    this.recipeValue = v;
    this.queueLoad();
  }
  get playing(): boolean { return this.player.playing; }
  get frameCount(): number { return this.player.frameCount; }
  /** The frame shown (0-based); setting it shows that frame (playing or not). */
  get currentFrame(): number { return this.player.frame; }
  set currentFrame(k: number) { if (this.summary) void this.player.seek(Math.max(0, Math.min(this.player.frameCount - 1, Math.round(k) || 0))); }

  play(): void {
    this.userPaused = false;
    this.wantPlaying = true;
    if (this.summary && this.visible) this.player.play();
  }

  pause(): void {
    this.wantPlaying = false;
    this.player.pause();
  }

  // ------------------------------------------------------------ lifecycle

  connectedCallback(): void {
    this.applyEarlyProps();
    this.observer ??= new IntersectionObserver((entries) => {
      this.visible = entries.some((e) => e.isIntersecting);
      if (!this.visible) this.player.pause();
      else if ((this.wantPlaying || this.playOn === 'visible') && !this.userPaused && this.summary) this.play();
    });
    this.observer.observe(this);
    if (!this.unwatch.length) this.unwatch = [watchShownWidth(this.ui.canvas, this, (w) => { this.drag.layout(); void this.refit(w); }, () => this.drag.active || this.comparing()), watchInline(this, () => this.queueLoad())];
    register(this, true);
    this.queueLoad();
  }

  disconnectedCallback(): void {
    register(this, false);
    this.player.pause();
    this.observer?.disconnect();
    this.observer = null;
    for (const stop of [...this.unwatch, this.unwait]) stop();
    this.unwatch = [];
    void currentEngine()?.client.close(this.link.id).catch(() => {});
    this.loadToken++;
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value) return;
    if (name === 'alt') this.label();
    else if (name === 'controls') this.ui.controls.hidden = !this.showControls();
    else if (name === 'interactive' || name === 'play-on' || name === 'autoplay') {
      this.ui.controls.hidden = !this.showControls();
      this.drag.layout();
    }
    else this.queueLoad();
  }

  private showControls(): boolean {
    // Without a way to start (no autoplay, reduced motion), show the play button.
    return this.controls || (this.playOn === null && !this.interactive);
  }

  private queueLoad(): void {
    if (this.loadQueued || !this.isConnected) return;
    this.loadQueued = true;
    queueMicrotask(() => {
      this.loadQueued = false;
      void this.load();
    });
  }

  /** Whether load `token` is the current one and has not failed (its photo may show). */
  private showing(token: number): boolean {
    return token === this.loadToken && this.failedLoad !== token;
  }

  /** `photo` shown, the widget in the place of a photo of `natural` size. */
  private poster(photo: ImageData, natural: Size): void {
    takePlace(this.ui.canvas, this, natural, photo);
    this.ui.canvas.getContext('2d')!.putImageData(photo, 0, 0);
    this.ui.message.hidden = true;
    this.ui.frame.hidden = false;
  }

  /** The accessible name: `alt`, else the recipe's name, else what it is. */
  private label(): void {
    const alt = this.getAttribute('alt');
    const name = this.summary?.name;
    this.ui.canvas.setAttribute('aria-label', alt !== null ? alt : name ? `Animation: ${name}` : 'Facial expression animation');
  }

  private emit(type: string, detail: Record<string, unknown>): void {
    const ev = new CustomEvent(type, { bubbles: true, composed: true, detail });
    if (type === 'error') Object.assign(ev, detail);
    this.dispatchEvent(ev);
  }

  private fail(e: unknown): void {
    const code = codeOf(e) ?? 'ERROR';
    const message = messageOf(e);
    this.failedLoad = this.loadToken;
    this.player.pause();
    this.ui.message.textContent = `This animation could not be shown: ${message}`;
    this.ui.message.hidden = false;
    this.ui.frame.hidden = true;
    this.emit('error', { code, message });
  }

  // ------------------------------------------------------------ loading

  /** Its session in the page's worker: what it sent (sent again after a restart). */
  private link = new WidgetSession(() => this.getAttribute('wasm-url'));
  /** The photos' files, decoded again at the size the widget shows at when that changes. */
  private files: WidgetPhotos | null = null;

  /** Its cached frames within its share of the page's budget again (another widget came). */
  trim(): void { this.player.trim(); }

  /** The page's worker was replaced: send the session again and carry on where it was
   * (frames already shown stay cached; they are the same). Says so with a `restart` event. */
  resume(): void {
    if (!this.link.content) return this.queueLoad();
    const token = this.loadToken;
    const playing = this.wantPlaying && !this.userPaused;
    this.link.send().then(
      () => {
        if (token !== this.loadToken) return;
        this.emit('restart', { code: 'WORKER_FAILED', message: 'the render worker stopped; a new one took over' });
        if (playing && this.visible) this.player.play();
      },
      (e) => { if (token === this.loadToken) this.fail(e); },
    );
  }

  private async load(): Promise<void> {
    const token = ++this.loadToken;
    this.player.pause();
    this.unwait();
    try {
      const eng = engine(this.getAttribute('wasm-url'));
      const given = await inputsOf(this, this.recipeValue);
      if (token !== this.loadToken) return;
      if (!given) return await this.wait(token, eng);
      const { recipe: recipeText, photo: srcUrl, base } = given;
      const method = methodAttr(this.getAttribute('method'));
      const filter = filterAttr(this.getAttribute('filter'));
      // The poster while the engine and the recipe get ready for the first frame.
      const planned = this.planPoster(srcUrl, token, eng);
      const [text, { file, photo: first, natural }] = await Promise.all([recipeText, planned, eng.client.whenReady()]);
      if (token !== this.loadToken) return;
      const url2 = secondPhotoUrl(this, text, base);
      const file2 = url2 ? await fetchPhoto(url2) : null;
      if (token !== this.loadToken) return;
      // Decoded again where the widget's size changed meanwhile (`decodeToFit` fits it to
      // the size it showed at then); a second photo at the first's share.
      const fit = frameSize(natural, shownWidth(this.ui.canvas), first);
      const { files, photos: [photo, photo2] } = await WidgetPhotos.open(file, natural, first, file2, fit?.width ?? first.width, eng.client);
      if (token !== this.loadToken) return;
      this.files = files;
      const r = await this.link.send({ text, photo, photo2, method, filter });
      if (token !== this.loadToken) return;
      this.begin(r);
      this.label();
      await this.player.seek(0);
      // (Resized while it loaded: the size it has now.)
      void this.refit(shownWidth(this.ui.canvas));
      this.emit('ready', { frames: r.frameCount, width: photo.width, height: photo.height });
      if ((this.playOn === 'load' || (this.playOn === 'visible' && this.visible) || this.wantPlaying) && !this.userPaused) this.play();
    } catch (e) {
      if (token === this.loadToken) this.fail(e);
    }
  }

  /** The photo at `url` decoded once, at the widget's size (its place taken first, from the
   * file's header; not by a widget showing a photo: blank meanwhile), the poster for `token`. */
  private planPoster(url: string, token: number, eng: ReturnType<typeof engine>): Promise<FittedPhoto> {
    const replacing = this.summary !== null;
    const kept = this.waited?.url === url ? this.waited.planned : null;
    this.waited = null;
    const planned = kept ?? fetchPhoto(url).then(async (file) => ({ file, ...await decodeToFit(file, this.ui.canvas, (shape) => { if (this.showing(token) && !replacing) takePlace(this.ui.canvas, this, shape); }, eng.client) }));
    planned.then(({ photo, natural }) => { if (this.showing(token)) this.poster(photo, natural); }, () => {});
    return planned;
  }
  /** The photo shown while the widget waited for its recipe, taken up by the next load. */
  private waited: { url: string; planned: Promise<FittedPhoto> } | null = null;

  /** Without a recipe or a photo it waits (inputs.ts): no message (nothing is wrong), a look
   * again once the page is parsed (an inline recipe in parts is whole then), and a photo given
   * without its recipe shown as the poster, its fetch kept for the next load (not if it fails). */
  private async wait(token: number, eng: ReturnType<typeof engine>): Promise<void> {
    this.ui.message.hidden = this.ui.frame.hidden = true;
    this.unwait = whenParsed(() => this.queueLoad());
    const src = photoUrl(this);
    if (!src) return;
    const waited = (this.waited = { url: src, planned: this.planPoster(src, token, eng) });
    await waited.planned.catch((e) => { if (this.waited === waited) this.waited = null; throw e; });
  }

  /** The session's frames from now on (a new recipe, or the same at a new size). The canvas
   * takes the frames' size: the first frame drawn after this fills it. */
  private begin(r: RecipeSummary): void {
    this.summary = r;
    const shown = this.link.content!.photo;
    const { width, height } = shown;
    if (this.ui.canvas.width !== width || this.ui.canvas.height !== height) {
      // Sizing the canvas clears it: the photo at the new size until the frame comes.
      this.ui.canvas.width = width;
      this.ui.canvas.height = height;
      this.ui.canvas.getContext('2d')!.putImageData(shown, 0, 0);
    }
    this.pose = r.pose;
    this.drag.reset();
    this.drag.layout();
    const session = this.link.id;
    this.player.setSource({
      frameCount: r.frameCount,
      fps: r.fps,
      order: r.order,
      once: this.loop ? false : r.loopMode === 'once',
      render: async (k) => {
        // Whichever worker is the page's now, once this widget's session has reached it.
        await this.link.sent.catch(() => {});
        const f = await withEngine(this.getAttribute('wasm-url'), (c) => c.render({ t: r.times[k] ?? 0 }, false, session));
        return new ImageData(new Uint8ClampedArray(f.pixels), f.width, f.height);
      },
    });
    this.ui.scrubber.max = String(r.frameCount - 1);
    this.ui.controls.hidden = !this.showControls();
  }

  /**
   * The canvas now shows `width` device pixels wide: frames drawn at that size from now on,
   * when it differs enough from theirs (`frameSize`), the animation carrying on at the frame
   * it was at (`watchShownWidth` asks; not during a drag or a compare). A photo that cannot
   * be read again keeps the frames as they were.
   */
  private async refit(width: number): Promise<void> {
    const content = this.link.content;
    if (!content || !this.files || !this.summary || this.refitting) return;
    const fit = frameSize(this.files.natural, width, content.photo);
    if (!fit) return;
    const token = this.loadToken;
    this.refitting = true;
    try {
      const photos = await this.files.at(fit.width, engine(this.getAttribute('wasm-url')).client).catch(() => null);
      if (!photos || token !== this.loadToken) return;
      const playing = this.player.playing;
      const frame = this.player.frame;
      // A pose the visitor dragged to, on the screen now: drawn again at the new size.
      const dragged = this.posed ? this.drag.dragged : null;
      const was = { pose: this.pose!, width: this.ui.canvas.width, height: this.ui.canvas.height };
      this.player.pause();
      const r = await this.link.send({ ...content, photo: photos[0], photo2: photos[1] });
      if (token !== this.loadToken) return;
      this.begin(r);
      const pose = dragged && this.drag.carry(dragged, was);
      if (pose) this.drawPose(pose);
      else await this.player.seek(frame);
      // Playing on, unless the visitor paused meanwhile.
      if (playing && this.wantPlaying && !this.userPaused && this.visible) this.player.play();
    } catch (e) {
      if (token === this.loadToken) this.fail(e);
    } finally {
      this.refitting = false;
    }
    // The size it has now (it may have changed again meanwhile).
    if (token === this.loadToken) void this.refit(shownWidth(this.ui.canvas));
  }

  /** Whether the frames are changing size now (`refit`). */
  private refitting = false;

  /** A pose a visitor dragged to, drawn now (the newest wins); `posed` while it shows. */
  private posed = false;
  private drawPose(positions: Float64Array): void {
    void withEngine(this.getAttribute('wasm-url'), (c) => c.renderLatest({ positions, t: 1 }, false, this.link.id)).then((f) => {
      if (!f) return;
      this.shown = new ImageData(new Uint8ClampedArray(f.pixels), f.width, f.height);
      this.posed = true;
      this.ui.canvas.getContext('2d')!.putImageData(this.shown, 0, 0);
      this.emit('frame', { frame: -1, interactive: true });
    }, (err) => {
      if (codeOf(err) !== 'ENGINE_RESTARTED') this.fail(err);
    });
  }
}

/** Define <face-warp> once; loading the module twice is harmless. */
export function defineFaceWarp(): void {
  if (!customElements.get('face-warp')) customElements.define('face-warp', FaceWarpElement);
}
