// The render worker: holds the photo (full size, and half size for previews while
// dragging) inside wasm and renders frames on request. The main thread never warps.
import { GifEncoder, gifDelay, loadCore, Recipe, Warper } from '../core/index.ts';
import type { GifJob, MeshInfo, Request, Response, WarpConfig } from './protocol.ts';

let full: Warper | null = null;
let half: Warper | null = null;
let config: WarpConfig | null = null;
let photo: { width: number; height: number; rgba: Uint8Array } | null = null;
const cancelled = new Set<number>();

/** The photo resized (high-quality, by the browser) so its long side is `size`. */
async function photoAt(size: number): Promise<{ width: number; height: number; rgba: Uint8Array }> {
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

const yieldToMessages = () => new Promise<void>((r) => setTimeout(r, 0));

/** Render every frame of the recipe at the GIF's size and encode it, reporting progress. */
async function exportGif(id: number, job: GifJob): Promise<Response> {
  const img = await photoAt(job.size);
  let recipe = Recipe.parse(job.recipe);
  if (recipe.width !== img.width || recipe.height !== img.height) {
    const scaled = recipe.scaledTo(img.width, img.height);
    recipe.free();
    recipe = scaled;
  }
  const warper = recipe.createWarper(img.rgba);
  const times = recipe.frameTimes();
  const order = recipe.playbackOrder();
  const loops = recipe.loopMode === 'once' ? 1 : recipe.loopCount;
  const gif = new GifEncoder(img.width, img.height, img.rgba, job.dither, loops);
  const delay = gifDelay(recipe.fps);
  // Unique frames are rendered once; ping-pong reuses them on the way back.
  const cache = new Map<number, Uint8Array>();
  try {
    for (let i = 0; i < order.length; i++) {
      await yieldToMessages();
      if (cancelled.delete(id)) return { id, ok: true, cancelled: true };
      const k = order[i];
      let frame = cache.get(k);
      if (!frame) {
        warper.render(recipe.positionsAt(times[k])).free();
        frame = warper.output();
        cache.set(k, frame);
      }
      gif.addFrame(frame, delay);
      (self as unknown as Worker).postMessage({ id, progress: (i + 1) / order.length });
    }
    const bytes = gif.finish();
    return { id, ok: true, gif: { bytes: bytes.buffer as ArrayBuffer, width: img.width, height: img.height, frames: order.length } };
  } finally {
    gif.free();
    warper.free();
    recipe.free();
  }
}

function toWire(e: unknown) {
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

function apply(w: Warper, c: WarpConfig, scale: number) {
  w.setPinning(c.pinCorners, c.pinBorder);
  w.setMethod(c.method);
  w.setSmoothing(c.smoothing);
  w.setSigma(c.sigma === undefined ? undefined : c.sigma * scale);
  const src = scale === 1 ? c.sources : c.sources.map((v) => (v + 0.5) * scale - 0.5);
  const sig = scale === 1 ? c.sigmas : c.sigmas.map((v) => v * scale);
  w.setAnchors(src, sig);
}

function meshOf(w: Warper): MeshInfo {
  return { allSources: w.allSources(), triangles: w.triangles(), sigmas: w.sigmas() };
}

async function handle(req: Request): Promise<Response> {
  await loadCore();
  switch (req.type) {
    case 'photo': {
      full?.free();
      half?.free();
      const rgba = new Uint8Array(req.rgba);
      photo = { width: req.width, height: req.height, rgba };
      full = new Warper(req.width, req.height, rgba);
      const small = halve(rgba, req.width, req.height);
      half = new Warper(small.w, small.h, small.data);
      if (config) {
        apply(full, config, 1);
        apply(half, config, small.w / req.width);
      }
      return { id: req.id, ok: true };
    }
    case 'config': {
      if (!full || !half) throw Object.assign(new Error('no photo loaded'), { code: 'NO_PHOTO' });
      // Validate on the full-size warper first; on error put the last good config back.
      try {
        apply(full, req.config, 1);
      } catch (e) {
        if (config) apply(full, config, 1);
        throw e;
      }
      apply(half, req.config, half.width / full.width);
      config = req.config;
      return { id: req.id, ok: true, mesh: meshOf(full) };
    }
    case 'gif':
      return exportGif(req.id, req.job);
    case 'cancel':
      cancelled.add(req.target);
      return { id: req.id, ok: true };
    case 'render': {
      const w = req.preview ? half : full;
      if (!w || !full) throw Object.assign(new Error('no photo loaded'), { code: 'NO_PHOTO' });
      const k = w.width / full.width;
      const pos = k === 1 ? req.positions : req.positions.map((v) => (v + 0.5) * k - 0.5);
      const info = w.render(pos);
      const pixels = w.output().buffer as ArrayBuffer;
      const frame = {
        width: w.width,
        height: w.height,
        pixels,
        foldedTriangles: req.preview ? new Uint32Array(0) : info.foldedTriangles,
        foldPixels: info.foldPixels,
        condition: info.condition,
        preview: req.preview,
      };
      info.free();
      return { id: req.id, ok: true, frame };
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
  const transfer = 'ok' in res && res.ok ? [res.frame?.pixels, res.gif?.bytes].filter((b): b is ArrayBuffer => !!b) : [];
  (self as unknown as Worker).postMessage(res, transfer);
};
