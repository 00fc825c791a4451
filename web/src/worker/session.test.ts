// The worker's sessions, driven as the page drives them: a frame is drawn into the buffer the
// page hands back (when it is the frame's size), and a band lands in place in a whole frame.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../core/index.ts';
import type { FrameResult } from './protocol.ts';
import { sessionHandlers, warmUp } from './session.ts';

const wasm = readFileSync(new URL('../core/pkg/facewarp_core_bg.wasm', import.meta.url));
const W = 64;
const H = 48;
const photo = () => {
  const px = new Uint8Array(W * H * 4);
  for (let i = 0; i < px.length; i += 4) px.set([(i / 4) % W * 4, Math.floor(i / 4 / W) * 5, 90, 255], i);
  return px;
};
const recipe = JSON.stringify({
  format: 'facewarp-recipe', version: 1, image: { width: W, height: H }, method: 'piecewise', pinning: { corners: true, border: 1 },
  anchors: [{ x: 20, y: 16 }, { x: 40, y: 18 }, { x: 30, y: 32 }],
  keyframes: [{ name: 'neutral' }, { name: 'pose', positions: [[23, 13], [38, 21], [30, 35]], duration: 1 }],
});
const job = {} as never;
const pose = { t: 1 };
const render = (extra: object) => sessionHandlers.render!({ id: 1, type: 'render', session: 9, pose, preview: true, ...extra }, job) as FrameResult;

beforeAll(async () => {
  await loadCore(wasm);
  sessionHandlers.photo!({ id: 1, type: 'photo', session: 9, width: W, height: H, rgba: photo().buffer }, job);
  sessionHandlers.recipe!({ id: 1, type: 'recipe', session: 9, recipe, method: null }, job);
});

describe('render into the page\'s buffer', () => {
  it('draws a frame into a buffer of its size, and the frame is the one drawn without it', () => {
    const fresh = new Uint8Array(render({}).pixels);
    const into = new ArrayBuffer(W * H * 4);
    new Uint8Array(into).fill(7);
    const f = render({ into });
    expect(f.pixels).toBe(into);
    expect(new Uint8Array(f.pixels)).toEqual(fresh);
    // The warp moved something (the test can fail).
    expect(fresh).not.toEqual(photo());
  });

  it('draws into a new buffer when the one handed back is not the frame\'s size', () => {
    const into = new ArrayBuffer(16);
    const f = render({ into });
    expect(f.pixels).not.toBe(into);
    expect(f.pixels.byteLength).toBe(W * H * 4);
  });

  it('puts a band in place in a whole frame\'s buffer, and the bands make the frame', () => {
    const fresh = new Uint8Array(render({}).pixels);
    const top = render({ rows: [0, 20], into: new ArrayBuffer(W * H * 4) });
    const bottom = render({ rows: [20, H] });
    expect(top.rows).toEqual([0, 20]);
    expect(top.pixels.byteLength).toBe(W * H * 4);
    expect(bottom.pixels.byteLength).toBe(W * H * 4);
    const joined = new Uint8Array(top.pixels);
    joined.set(new Uint8Array(bottom.pixels, 20 * W * 4), 20 * W * 4);
    expect(joined).toEqual(fresh);
  });
});

describe('warmUp', () => {
  it('runs the first frame\'s code on its own tiny photo (a recipe the core still accepts) and leaves the sessions as they were', () => {
    const before = new Uint8Array(render({}).pixels);
    expect(() => warmUp()).not.toThrow();
    expect(new Uint8Array(render({}).pixels)).toEqual(before);
  });
});
