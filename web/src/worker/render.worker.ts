// The render worker: holds the photo (full size, and half size for previews while
// dragging) inside wasm and renders frames on request. The main thread never warps.
import { GifEncoder, gifDelay, loadCore, Recipe, Warper, wasmMemoryBytes } from '../core/index.ts';
import { strToU8, zipSync } from 'fflate';
import { ArrayBufferTarget, Muxer } from 'webm-muxer';
import type { ExportFile, ExportJob, FrameResult, MeshInfo, Request, Response, WarpConfig } from './protocol.ts';

interface Session {
  recipe: Recipe | null;
  full: Warper | null;
  half: Warper | null;
  /** Whether the half-size warper holds the config (anchors 0.5–1 px apart at full size
   * collide at half size; previews then render at full size). */
  halfOk: boolean;
  config: WarpConfig | null;
  photo: { width: number; height: number; rgba: Uint8Array } | null;
}

const sessions = new Map<number, Session>();
const cancelled = new Set<number>();
let core: Promise<void> | null = null;

function sessionOf(n: number): Session {
  let s = sessions.get(n);
  if (!s) {
    s = { recipe: null, full: null, half: null, halfOk: false, config: null, photo: null };
    sessions.set(n, s);
  }
  return s;
}

/** The photo resized (high-quality, by the browser) so its long side is `size`. */
async function photoAt(photo: Session['photo'], size: number): Promise<{ width: number; height: number; rgba: Uint8Array }> {
  if (!photo) throw Object.assign(new Error('no photo loaded'), { code: 'NO_PHOTO' });
  const k = Math.min(1, size / Math.max(photo.width, photo.height));
  if (k === 1) return photo;
  const width = Math.max(1, Math.round(photo.width * k));
  const height = Math.max(1, Math.round(photo.height * k));
  const bitmap = await createImageBitmap(new ImageData(new Uint8ClampedArray(photo.rgba), photo.width, photo.height), {
    resizeWidth: width, resizeHeight: height, resizeQuality: 'high',
  });
  const c = new OffscreenCanvas(width, height);
  const ctx = c.getContext('2d')!;
  ctx.drawImage(bitmap, 0, 0);
  bitmap.close();
  return { width, height, rgba: new Uint8Array(ctx.getImageData(0, 0, width, height).data.buffer) };
}

/** Let queued messages (a cancel, a preview request) run between export frames. A message
 * to ourselves, not `setTimeout(0)`: nested timers are clamped to 4 ms, which a 300-frame
 * export would spend 1.2 s waiting on. */
const wake = new MessageChannel();
const woken: (() => void)[] = [];
wake.port1.onmessage = () => woken.shift()?.();
const yieldToMessages = () => new Promise<void>((r) => {
  woken.push(r);
  wake.port2.postMessage(0);
});

/** A rendered frame: its pixels copied out on first ask, or read in place by the GIF
 * encoder through the warper. */
interface Frame {
  rgba(): Uint8Array;
  warper: Warper;
}

/** One output format: takes frames in playback order, then produces its files. */
interface Sink {
  add(frame: Frame, index: number, k: number): Promise<void>;
  finish(): Promise<ExportFile[]>;
  close(): void;
}

async function pngOf(rgba: Uint8Array, w: number, h: number): Promise<Uint8Array> {
  const c = new OffscreenCanvas(w, h);
  c.getContext('2d')!.putImageData(new ImageData(new Uint8ClampedArray(rgba), w, h), 0, 0);
  return new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer());
}

/** Whether every pixel is fully opaque. */
function opaque(rgba: Uint8Array): boolean {
  for (let i = 3; i < rgba.length; i += 4) if (rgba[i] !== 255) return false;
  return true;
}

/** GIF and VP9 carry no (partial) alpha: a transparent photo is composited onto white
 * there. PNG frames and sprite sheets keep the alpha as it is. Frames of an opaque photo
 * are opaque (the warp only blends its pixels), so sinks decide once, from the photo. */
function onWhite(rgba: Uint8Array): Uint8Array {
  const out = new Uint8Array(rgba.length);
  for (let i = 0; i < rgba.length; i += 4) {
    const a = rgba[i + 3];
    const w = (255 - a) * 255;
    out[i] = ((rgba[i] * a + w + 127) / 255) | 0;
    out[i + 1] = ((rgba[i + 1] * a + w + 127) / 255) | 0;
    out[i + 2] = ((rgba[i + 2] * a + w + 127) / 255) | 0;
    out[i + 3] = 255;
  }
  return out;
}

function gifSink(job: ExportJob, recipe: Recipe, img: { width: number; height: number; rgba: Uint8Array }): Sink {
  const loops = recipe.loopMode === 'once' ? 1 : recipe.loopCount;
  const clear = opaque(img.rgba);
  const gif = new GifEncoder(img.width, img.height, clear ? img.rgba : onWhite(img.rgba), job.dither, loops);
  const delay = gifDelay(recipe.fps);
  // The file leaves wasm memory frame by frame (a long export would otherwise keep its
  // whole file, and wasm memory never shrinks).
  const parts: Uint8Array[] = [];
  return {
    add: async (frame) => {
      // An opaque photo's frames go to the encoder without leaving wasm memory.
      if (clear) gif.addWarperFrame(frame.warper, delay);
      else gif.addFrame(onWhite(frame.rgba()), delay);
      parts.push(gif.takeBytes());
    },
    finish: async () => {
      parts.push(gif.finish());
      const file = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
      let at = 0;
      for (const p of parts) {
        file.set(p, at);
        at += p.length;
      }
      return [{ name: `${job.name}.gif`, type: 'image/gif', bytes: file.buffer as ArrayBuffer }];
    },
    close: () => gif.free(),
  };
}

async function webmSink(job: ExportJob, recipe: Recipe, img: { width: number; height: number; rgba: Uint8Array }): Promise<Sink> {
  const clear = opaque(img.rgba);
  if (typeof VideoEncoder === 'undefined') throw Object.assign(new Error('this browser cannot encode video (no WebCodecs)'), { code: 'VIDEO_UNSUPPORTED' });
  const config: VideoEncoderConfig = { codec: 'vp09.00.10.08', width: img.width, height: img.height, bitrate: 4_000_000, framerate: recipe.fps };
  if (!(await VideoEncoder.isConfigSupported(config)).supported) throw Object.assign(new Error('this browser cannot encode VP9 video'), { code: 'VIDEO_UNSUPPORTED' });
  const muxer = new Muxer({ target: new ArrayBufferTarget(), video: { codec: 'V_VP9', width: img.width, height: img.height, frameRate: recipe.fps } });
  let failure: unknown = null;
  const encoder = new VideoEncoder({ output: (chunk, meta) => muxer.addVideoChunk(chunk, meta), error: (e) => (failure = e) });
  encoder.configure(config);
  const us = 1e6 / recipe.fps;
  return {
    add: async (f, index) => {
      if (failure) throw failure;
      const frame = new VideoFrame(clear ? f.rgba() : onWhite(f.rgba()), { format: 'RGBA', codedWidth: img.width, codedHeight: img.height, timestamp: Math.round(index * us), duration: Math.round(us) });
      encoder.encode(frame, { keyFrame: index % 50 === 0 });
      frame.close();
      // Keep the encoder's queue short so memory stays flat.
      while (encoder.encodeQueueSize > 4) await new Promise((r) => setTimeout(r, 1));
    },
    finish: async () => {
      await encoder.flush();
      if (failure) throw failure;
      muxer.finalize();
      return [{ name: `${job.name}.webm`, type: 'video/webm', bytes: muxer.target.buffer }];
    },
    close: () => {
      if (encoder.state !== 'closed') encoder.close();
    },
  };
}

function framesSink(job: ExportJob, img: { width: number; height: number }, frameCount: number): Sink {
  const files: Record<string, Uint8Array> = {};
  return {
    add: async (frame, _index, k) => {
      const name = `frame-${String(k).padStart(4, '0')}.png`;
      if (!files[name]) files[name] = await pngOf(frame.rgba(), img.width, img.height);
    },
    finish: async () => {
      files['frames.json'] = strToU8(JSON.stringify({ frames: frameCount, width: img.width, height: img.height, pattern: 'frame-NNNN.png' }, null, 2));
      // PNGs are compressed already: store them.
      const zip = zipSync(files, { level: 0 });
      return [{ name: `${job.name}-frames.zip`, type: 'application/zip', bytes: zip.buffer as ArrayBuffer }];
    },
    close: () => {},
  };
}

function spriteSink(job: ExportJob, recipe: Recipe, img: { width: number; height: number }, frameCount: number): Sink {
  const columns = Math.ceil(Math.sqrt(frameCount));
  const rows = Math.ceil(frameCount / columns);
  const sheet = new OffscreenCanvas(columns * img.width, rows * img.height);
  const ctx = sheet.getContext('2d')!;
  const seen = new Set<number>();
  return {
    add: async (frame, _index, k) => {
      if (seen.has(k)) return;
      seen.add(k);
      ctx.putImageData(new ImageData(new Uint8ClampedArray(frame.rgba()), img.width, img.height), (k % columns) * img.width, Math.floor(k / columns) * img.height);
    },
    finish: async () => {
      const png = await (await sheet.convertToBlob({ type: 'image/png' })).arrayBuffer();
      const layout = {
        image: `${job.name}-sprites.png`,
        frameWidth: img.width,
        frameHeight: img.height,
        columns,
        rows,
        frames: Array.from({ length: frameCount }, (_, k) => ({ x: (k % columns) * img.width, y: Math.floor(k / columns) * img.height, w: img.width, h: img.height })),
        fps: recipe.fps,
        loop: recipe.loopMode,
        playbackOrder: Array.from(recipe.playbackOrder()),
      };
      return [
        { name: `${job.name}-sprites.png`, type: 'image/png', bytes: png },
        { name: `${job.name}-sprites.json`, type: 'application/json', bytes: strToU8(JSON.stringify(layout, null, 2)).buffer as ArrayBuffer },
      ];
    },
    close: () => {},
  };
}

/** Render every frame of the recipe at the output size into one format, reporting progress. */
async function exportAnimation(id: number, job: ExportJob, session: Session): Promise<Response> {
  let img = await photoAt(session.photo, job.size);
  if (job.kind === 'webm' && (img.width % 2 || img.height % 2)) {
    // VP9 in WebCodecs wants even sides.
    img = await photoAt(session.photo, job.size - 1);
  }
  let recipe = Recipe.parse(job.recipe);
  if (recipe.width !== img.width || recipe.height !== img.height) {
    const scaled = recipe.scaledTo(img.width, img.height);
    recipe.free();
    recipe = scaled;
  }
  const warper = recipe.createWarper(img.rgba);
  const times = recipe.frameTimes();
  // GIF and video play the cycle (ping-pong comes back down); frames and sheets hold each frame once.
  const order = job.kind === 'gif' || job.kind === 'webm' ? Array.from(recipe.playbackOrder()) : Array.from(times, (_, k) => k);
  const sink = job.kind === 'gif' ? gifSink(job, recipe, img)
    : job.kind === 'webm' ? await webmSink(job, recipe, img)
    : job.kind === 'frames' ? framesSink(job, img, times.length)
    : spriteSink(job, recipe, img, times.length);
  // Frames stream into the sink one at a time (nothing is held per frame), so memory stays
  // flat however long the animation; ping-pong renders the way back again.
  try {
    for (let i = 0; i < order.length; i++) {
      await yieldToMessages();
      if (cancelled.delete(id)) return { id, ok: true, cancelled: true };
      if (crashed) throw Object.assign(new Error('the warp engine stopped during the export'), { code: 'ENGINE_CRASHED' });
      const k = order[i];
      warper.render(recipe.positionsAt(times[k])).free();
      let copy: Uint8Array | null = null;
      await sink.add({ rgba: () => (copy ??= warper.output()), warper }, i, k);
      (self as unknown as Worker).postMessage({ id, progress: (i + 1) / (order.length + 1) });
    }
    const files = await sink.finish();
    return { id, ok: true, exported: { files, width: img.width, height: img.height, frames: order.length } };
  } finally {
    sink.close();
    warper.free();
    recipe.free();
  }
}

let crashed = false;

function toWire(e: unknown) {
  if (e instanceof WebAssembly.RuntimeError) {
    // A trap (out of memory, or a bug) leaves the module in an unknown state: refuse further
    // work so the page starts a fresh worker from its own copy of the project.
    crashed = true;
    return { code: 'ENGINE_CRASHED', message: `the warp engine stopped (${e.message})` };
  }
  const err = e as { code?: string; message?: string; field?: string };
  return { code: err?.code ?? 'WORKER_ERROR', message: err?.message ?? String(e), field: err?.field };
}

/** Box-filter halving, for the drag preview. */
function halve(src: Uint8Array, w: number, h: number): { w: number; h: number; data: Uint8Array } {
  const hw = Math.max(1, w >> 1);
  const hh = Math.max(1, h >> 1);
  const out = new Uint8Array(hw * hh * 4);
  for (let y = 0; y < hh; y++) {
    const y0 = Math.min(h - 1, 2 * y);
    const y1 = Math.min(h - 1, 2 * y + 1);
    for (let x = 0; x < hw; x++) {
      const x0 = Math.min(w - 1, 2 * x);
      const x1 = Math.min(w - 1, 2 * x + 1);
      for (let c = 0; c < 4; c++) {
        out[(y * hw + x) * 4 + c] = (src[(y0 * w + x0) * 4 + c] + src[(y0 * w + x1) * 4 + c] + src[(y1 * w + x0) * 4 + c] + src[(y1 * w + x1) * 4 + c] + 2) >> 2;
      }
    }
  }
  return { w: hw, h: hh, data: out };
}

/** The config on the half-size warper, if it fits there (see `Session.halfOk`). */
function applyHalf(s: Session, c: WarpConfig): void {
  if (!s.half || !s.full) return;
  try {
    apply(s.half, c, s.half.width / s.full.width);
    s.halfOk = true;
  } catch {
    s.halfOk = false;
  }
}

function apply(w: Warper, c: WarpConfig, scale: number) {
  w.setPinning(c.pinCorners, c.pinBorder);
  w.setMethod(c.method);
  w.setSmoothing(c.smoothing);
  w.setSigma(c.sigma === undefined ? undefined : c.sigma * scale);
  const src = scale === 1 ? c.sources : c.sources.map((v) => (v + 0.5) * scale - 0.5);
  const sig = scale === 1 ? c.sigmas : c.sigmas.map((v) => v * scale);
  w.setAnchors(src, sig);
}

/** Render one pose on `w` and package the pixels (transferred) with what the render found. */
function frameOf(w: Warper, positions: Float64Array, preview: boolean): FrameResult {
  const info = w.render(positions);
  const frame = {
    width: w.width,
    height: w.height,
    pixels: w.output().buffer as ArrayBuffer,
    foldedTriangles: preview ? new Uint32Array(0) : info.foldedTriangles,
    foldPixels: info.foldPixels,
    condition: info.condition,
    preview,
  };
  info.free();
  return frame;
}

function meshOf(w: Warper): MeshInfo {
  return { allSources: w.allSources(), triangles: w.triangles(), sigmas: w.sigmas() };
}

async function handle(req: Request): Promise<Response> {
  if (crashed) throw Object.assign(new Error('the warp engine stopped earlier; start a new worker'), { code: 'ENGINE_CRASHED' });
  if (req.type === 'inject-crash') throw new WebAssembly.RuntimeError('injected fault');
  if (req.type === 'stats') return { id: req.id, ok: true, wasmBytes: wasmMemoryBytes() };
  if (req.type === 'init') {
    core ??= loadCore(req.wasm);
    await core;
    return { id: req.id, ok: true };
  }
  if (!core) throw Object.assign(new Error('the worker was not initialised'), { code: 'NOT_INITIALISED' });
  await core;
  const s = sessionOf(req.session ?? 0);
  switch (req.type) {
    case 'photo': {
      const sameSize = s.photo?.width === req.width && s.photo?.height === req.height;
      s.full?.free();
      s.half?.free();
      // Anchors placed for another size are not this photo's: the page sends the new config.
      if (!sameSize) s.config = null;
      const rgba = new Uint8Array(req.rgba);
      s.photo = { width: req.width, height: req.height, rgba };
      s.full = new Warper(req.width, req.height, rgba);
      const small = halve(rgba, req.width, req.height);
      s.half = new Warper(small.w, small.h, small.data);
      s.halfOk = false;
      if (s.config) {
        apply(s.full, s.config, 1);
        applyHalf(s, s.config);
      }
      return { id: req.id, ok: true };
    }
    case 'config': {
      if (!s.full || !s.half) throw Object.assign(new Error('no photo loaded'), { code: 'NO_PHOTO' });
      // Validate on the full-size warper first; on error put the last good config back.
      try {
        apply(s.full, req.config, 1);
      } catch (e) {
        if (s.config) apply(s.full, s.config, 1);
        throw e;
      }
      applyHalf(s, req.config);
      s.config = req.config;
      return { id: req.id, ok: true, mesh: meshOf(s.full) };
    }
    case 'export':
      return exportAnimation(req.id, req.job, s);
    case 'cancel':
      cancelled.add(req.target);
      return { id: req.id, ok: true };
    case 'recipe': {
      // Parse in the worker (the widget's page needs no wasm of its own), scale to the photo.
      if (!s.full || !s.half || !s.photo) throw Object.assign(new Error('no photo loaded'), { code: 'NO_PHOTO' });
      let r = Recipe.parse(req.recipe);
      if (r.width !== s.photo.width || r.height !== s.photo.height) {
        const scaled = r.scaledTo(s.photo.width, s.photo.height);
        r.free();
        r = scaled;
      }
      const cfg: WarpConfig = {
        sources: r.sources(), sigmas: r.sigmas(), method: req.method ?? r.method,
        pinCorners: r.pinCorners, pinBorder: r.pinBorder, sigma: r.sigma, smoothing: r.smoothing,
      };
      try {
        apply(s.full, cfg, 1);
        applyHalf(s, cfg);
      } catch (e) {
        r.free();
        throw e;
      }
      s.config = cfg;
      s.recipe?.free();
      s.recipe = r;
      const doc = JSON.parse(r.toJson()) as { name?: string };
      return {
        id: req.id, ok: true,
        recipe: {
          width: r.width, height: r.height, name: doc.name ?? null, frameCount: r.frameCount, fps: r.fps,
          loopMode: r.loopMode as 'once' | 'loop' | 'ping-pong', order: Array.from(r.playbackOrder()),
          times: Array.from(r.frameTimes()), pose: r.positionsAt(1),
        },
      };
    }
    case 'render-t': {
      if (!s.full || !s.recipe) throw Object.assign(new Error('no recipe loaded'), { code: 'NO_RECIPE' });
      return { id: req.id, ok: true, frame: frameOf(s.full, s.recipe.positionsAt(req.t), false) };
    }
    case 'close':
      s.recipe?.free();
      s.full?.free();
      s.half?.free();
      sessions.delete(req.session ?? 0);
      return { id: req.id, ok: true };
    case 'render': {
      if (!s.full) throw Object.assign(new Error('no photo loaded'), { code: 'NO_PHOTO' });
      if (req.preview && s.half && s.halfOk) {
        const k = s.half.width / s.full.width;
        try {
          return { id: req.id, ok: true, frame: frameOf(s.half, req.positions.map((v) => (v + 0.5) * k - 0.5), true) };
        } catch (e) {
          // A pose that only fails at half size (two destinations within 1 px): full size.
          if (e instanceof WebAssembly.RuntimeError) throw e;
        }
      }
      return { id: req.id, ok: true, frame: frameOf(s.full, req.positions, req.preview) };
    }
  }
}

self.onmessage = async (ev: MessageEvent<Request>) => {
  let res: Response;
  try {
    res = await handle(ev.data);
  } catch (e) {
    res = { id: ev.data.id, ok: false, error: toWire(e) };
  }
  const transfer = 'ok' in res && res.ok ? [res.frame?.pixels, ...(res.exported?.files.map((f) => f.bytes) ?? [])].filter((b): b is ArrayBuffer => !!b) : [];
  (self as unknown as Worker).postMessage(res, transfer);
};
