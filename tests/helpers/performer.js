// A performer for the camera's tests and the benchmark: frames of a face (a fixture photo
// warped by the core, pose by pose), cut to a webcam-like square, with sensor noise, written
// as a Y4M file for Chromium's fake camera (--use-file-for-fake-video-capture). Plain
// JavaScript, so `scripts/bench.mjs` and the TypeScript tests share it.
import { closeSync, openSync, writeSync } from 'node:fs';

/** RGBA → planar YUV 4:2:0 (BT.601, full range, as Y4M's C420jpeg says). */
export function rgbaToI420(rgba, w, h) {
  const out = new Uint8Array(w * h * 1.5);
  const u0 = w * h;
  const v0 = u0 + (w / 2) * (h / 2);
  for (let i = 0, p = 0; p < w * h; i += 4, p++) out[p] = Math.round(0.299 * rgba[i] + 0.587 * rgba[i + 1] + 0.114 * rgba[i + 2]);
  for (let y = 0; y < h; y += 2) for (let x = 0; x < w; x += 2) {
    let r = 0, g = 0, b = 0;
    for (const [dx, dy] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
      const i = ((y + dy) * w + x + dx) * 4;
      r += rgba[i] / 4;
      g += rgba[i + 1] / 4;
      b += rgba[i + 2] / 4;
    }
    const c = (y / 2) * (w / 2) + x / 2;
    out[u0 + c] = Math.max(0, Math.min(255, Math.round(128 - 0.168736 * r - 0.331264 * g + 0.5 * b)));
    out[v0 + c] = Math.max(0, Math.min(255, Math.round(128 + 0.5 * r - 0.418688 * g - 0.081312 * b)));
  }
  return out;
}

/** Write `frames` (RGBA, w×h each) as a Y4M video at `fps`. */
export function writeY4m(path, w, h, fps, frames) {
  const fd = openSync(path, 'w');
  try {
    writeSync(fd, `YUV4MPEG2 W${w} H${h} F${fps}:1 Ip A1:1 C420jpeg\n`);
    for (const f of frames) {
      writeSync(fd, 'FRAME\n');
      writeSync(fd, rgbaToI420(f, w, h));
    }
  } finally {
    closeSync(fd);
  }
}

/** The square (x0, y0, side) of an RGBA image (W wide), resampled (bilinear) to out×out. */
export function cropSquare(rgba, W, H, x0, y0, side, out) {
  const o = new Uint8Array(out * out * 4);
  const s = side / out;
  const at = (x, y, c) => rgba[(Math.min(H - 1, Math.max(0, y)) * W + Math.min(W - 1, Math.max(0, x))) * 4 + c];
  for (let y = 0; y < out; y++) for (let x = 0; x < out; x++) {
    const sx = x0 + (x + 0.5) * s - 0.5, sy = y0 + (y + 0.5) * s - 0.5;
    const ix = Math.floor(sx), iy = Math.floor(sy), fx = sx - ix, fy = sy - iy;
    for (let c = 0; c < 4; c++) o[(y * out + x) * 4 + c] = Math.round((at(ix, iy, c) * (1 - fx) + at(ix + 1, iy, c) * fx) * (1 - fy) + (at(ix, iy + 1, c) * (1 - fx) + at(ix + 1, iy + 1, c) * fx) * fy);
  }
  return o;
}

/** A copy of `rgba` with uniform noise of ±amp levels (a camera's sensor), seeded. */
export function withNoise(rgba, amp, seed) {
  let s = seed >>> 0 || 1;
  const o = new Uint8Array(rgba);
  for (let i = 0; i < o.length; i += 4) for (let c = 0; c < 3; c++) {
    s = (s * 1664525 + 1013904223) >>> 0;
    o[i + c] = Math.max(0, Math.min(255, o[i + c] + Math.round(((s / 2 ** 32) * 2 - 1) * amp)));
  }
  return o;
}

/**
 * The performer's frames: `photo` ({ width, height, data }) warped by `recipe` (a recipe
 * object, its anchors on the face) to each pose of `poses` (flat positions), then cut to the
 * square `crop` ({ x, y, side }) at `out` px, with ±`noise` levels of noise.
 */
export function performerFrames(core, photo, recipe, poses, crop, out, noise = 0) {
  const r = core.Recipe.parse(JSON.stringify(recipe));
  const w = r.createWarper(new Uint8Array(photo.data));
  try {
    return poses.map((p, j) => {
      w.render(p).free();
      const frame = cropSquare(w.output(), photo.width, photo.height, crop.x, crop.y, crop.side, out);
      return noise ? withNoise(frame, noise, 7 + j) : frame;
    });
  } finally {
    w.free();
    r.free();
  }
}
