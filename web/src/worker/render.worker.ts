// The render worker: holds the photo (full size, and half size for previews while
// dragging) inside wasm and renders frames on request. The main thread never warps.
import { loadCore, Warper } from '../core/index.ts';
import type { MeshInfo, Request, Response, WarpConfig } from './protocol.ts';

let full: Warper | null = null;
let half: Warper | null = null;
let config: WarpConfig | null = null;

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
  const transfer = res.ok && res.frame ? [res.frame.pixels] : [];
  (self as unknown as Worker).postMessage(res, transfer);
};
