// The bindings as JavaScript sees them, loaded in Node exactly as the CLI loads them.
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from './node.js';
import { MAX_KEYFRAMES, MAX_RECIPE_BYTES, MIN_ANCHOR_SPACING } from './limits.ts';

type Core = Awaited<ReturnType<typeof loadCoreNode>>;
let core: Core;

const fixture = (name: string) => new URL(`../../../tests/fixtures/${name}`, import.meta.url);
const photo = PNG.sync.read(readFileSync(fixture('astronaut.png')));
const rgba = new Uint8Array(photo.data.buffer, photo.data.byteOffset, photo.data.length);
const flat = (pts: number[][]) => new Float64Array(pts.flat());
const src = flat(JSON.parse(readFileSync(fixture('astronaut-src.json'), 'utf8')));
const dst = flat(JSON.parse(readFileSync(fixture('astronaut-dst.json'), 'utf8')));

function codeOf(f: () => unknown): string | undefined {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(Error);
    return (e as { code?: string }).code;
  }
  return undefined;
}

beforeAll(async () => {
  core = await loadCoreNode();
});

describe('Warper', () => {
  it('renders every method, and each changes the face', () => {
    expect(core.methodList().map((m: { name: string }) => m.name)).toEqual(['piecewise', 'smooth', 'rbf', 'rbf-paper', 'perspective', 'bilinear', 'polynomial']);
    for (const { name: method } of core.methodList()) {
      const w = new core.Warper(512, 512, rgba);
      w.setMethod(method);
      w.setAnchors(src, new Float64Array(0));
      const info = w.render(dst);
      const out = w.outputView();
      expect(out.length).toBe(512 * 512 * 4);
      // The mouth corner region moves in every method.
      let changed = 0;
      for (let y = 130; y < 160; y++) for (let x = 195; x < 255; x++) {
        const i = (y * 512 + x) * 4;
        if (out[i] !== rgba[i]) changed++;
      }
      expect(changed, method).toBeGreaterThan(300);
      expect(info.condition).toBeGreaterThanOrEqual(1);
      w.free();
    }
  });

  it('lands the anchors and gives the photo back for src == dst', () => {
    const w = new core.Warper(512, 512, rgba);
    w.setAnchors(src, new Float64Array(0));
    for (const method of ['piecewise', 'rbf', 'rbf-paper']) {
      w.setMethod(method);
      for (let i = 0; i < 5; i++) {
        const q = w.mapPoint(dst, dst[2 * i], dst[2 * i + 1])!;
        expect(Math.hypot(q[0] - src[2 * i], q[1] - src[2 * i + 1])).toBeLessThan(0.01);
      }
      const info = w.render(src);
      expect(info.identity).toBe(true);
      expect(Buffer.compare(Buffer.from(w.output()), Buffer.from(rgba))).toBe(0);
    }
    w.free();
  });

  it('reports sigmas and triangles for the UI', () => {
    const w = new core.Warper(512, 512, rgba);
    w.setAnchors(src, new Float64Array(0));
    const n = src.length / 2 + 4; // + the four corner pins
    expect(w.allSources().length).toBe(2 * n);
    const sig = w.sigmas();
    expect(sig.length).toBe(n);
    expect(Math.min(...sig)).toBeGreaterThan(0.5);
    const tris = w.triangles();
    expect(tris.length % 3).toBe(0);
    expect(Math.max(...tris)).toBe(n - 1);
    w.free();
  });

  it('throws Errors with stable codes', () => {
    expect(codeOf(() => new core.Warper(10, 10, new Uint8Array(7)))).toBe('BAD_IMAGE');
    const w = new core.Warper(64, 64, new Uint8Array(64 * 64 * 4));
    expect(codeOf(() => w.setAnchors(new Float64Array([NaN, 3]), new Float64Array(0)))).toBe('ANCHOR_NOT_FINITE');
    expect(codeOf(() => w.setAnchors(new Float64Array([1e308, 3]), new Float64Array(0)))).toBe('ANCHOR_OUT_OF_BOUNDS');
    expect(codeOf(() => w.setAnchors(new Float64Array([5, 5, 5.1, 5]), new Float64Array(0)))).toBe('ANCHORS_TOO_CLOSE');
    expect(codeOf(() => w.setMethod('swirl'))).toBe('UNKNOWN_METHOD');
    w.setAnchors(new Float64Array([10, 10, 40, 40]), new Float64Array(0));
    expect(codeOf(() => w.render(new Float64Array([1, 2])))).toBe('ANCHOR_COUNT_MISMATCH');
    w.setPinning(false, 0);
    w.setMethod('polynomial');
    expect(codeOf(() => w.render(new Float64Array([11, 10, 40, 40])))).toBe('TOO_FEW_ANCHORS');
    // A failed call leaves the warper usable and its anchors as they were.
    w.setPinning(true, 0);
    w.setMethod('piecewise');
    expect(w.render(new Float64Array([12, 10, 40, 40])).identity).toBe(false);
    const e = (() => { try { core.Recipe.parse('{"format":"facewarp-recipe","version":7}'); } catch (err) { return err as Error & { code: string; field: string }; } })()!;
    expect(e.code).toBe('BAD_RECIPE');
    expect(e.field).toBe('version');
    expect(e.message).toContain('version');
    w.free();
  });

  it('does not grow wasm memory over 1000 renders', () => {
    const w = new core.Warper(512, 512, rgba);
    w.setAnchors(src, new Float64Array(0));
    const pose = new Float64Array(dst);
    const bytes = () => core.memory.buffer.byteLength;
    for (let i = 0; i < 20; i++) w.render(pose).free();
    const before = bytes();
    for (let i = 0; i < 1000; i++) {
      pose[0] = dst[0] + (i % 7) * 0.3;
      w.setMethod(i % 2 ? 'piecewise' : 'rbf');
      w.render(pose).free();
    }
    expect(bytes()).toBe(before);
    w.free();
  });
});

describe('resampling kernel', () => {
  it('runs the SIMD kernel in the shipped wasm, and it agrees with the scalar reference sample for sample', () => {
    const [kernel, mismatches] = core.kernelSelfTest(50_000).split(' ');
    expect(kernel).toBe('simd128');
    expect(Number(mismatches)).toBe(0);
  });
});

describe('GifEncoder', () => {
  it('takes a frame straight from a Warper: the same file as passing its pixels', () => {
    const w = new core.Warper(photo.width, photo.height, rgba);
    w.setAnchors(src, new Float64Array(0));
    const direct = new core.GifEncoder(photo.width, photo.height, rgba, 'ordered', 0);
    const copied = new core.GifEncoder(photo.width, photo.height, rgba, 'ordered', 0);
    const parts: Uint8Array[][] = [[], []];
    for (const t of [0, 0.5, 1]) {
      w.render(src.map((v, i) => v + t * (dst[i] - v))).free();
      direct.addWarperFrame(w, 4);
      copied.addFrame(w.output(), 4);
      parts[0].push(direct.takeBytes());
      parts[1].push(copied.takeBytes());
    }
    parts[0].push(direct.finish());
    parts[1].push(copied.finish());
    const [a, b] = parts.map((p) => Buffer.concat(p));
    expect(a.length).toBeGreaterThan(1000);
    expect(Buffer.compare(a, b)).toBe(0);
    for (const o of [w, direct, copied]) o.free();
  });
});

describe('Recipe', () => {
  const sample = readFileSync(new URL('../../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8');

  it('refuses recipes past the limit the page checks first (core/limits.ts)', () => {
    const justOver = `${' '.repeat(MAX_RECIPE_BYTES - sample.length + 1)}${sample}`;
    expect(() => core.Recipe.parse(justOver)).toThrow(expect.objectContaining({ code: 'BAD_RECIPE', message: expect.stringContaining(`limit is ${MAX_RECIPE_BYTES}`) }));
    const atLimit = `${' '.repeat(MAX_RECIPE_BYTES - sample.length)}${sample}`;
    expect(() => core.Recipe.parse(atLimit).free()).not.toThrow();
  });

  it('holds as many keyframes as the page says (core/limits.ts), and refuses one more', () => {
    const doc = JSON.parse(sample);
    const pose = doc.keyframes[1];
    const withPoses = (n: number) => JSON.stringify({ ...doc, keyframes: [doc.keyframes[0], ...Array.from({ length: n - 1 }, () => ({ ...pose, duration: 0.01, hold: 0 }))] });
    expect(() => core.Recipe.parse(withPoses(MAX_KEYFRAMES)).free()).not.toThrow();
    expect(() => core.Recipe.parse(withPoses(MAX_KEYFRAMES + 1))).toThrow(expect.objectContaining({ code: 'BAD_RECIPE', message: expect.stringContaining(`1 to ${MAX_KEYFRAMES} keyframes`) }));
  });

  it('keeps anchors as far apart as the page says (core/limits.ts): at the distance drawn, a little under it refused', () => {
    const doc = (gap: number) => JSON.stringify({ format: 'facewarp-recipe', version: 1, image: { width: 64, height: 64 }, anchors: [{ x: 20, y: 20 }, { x: 20 + gap, y: 20 }, { x: 30, y: 40 }], keyframes: [{ name: 'neutral' }] });
    expect(() => core.Recipe.parse(doc(MIN_ANCHOR_SPACING)).free()).not.toThrow();
    expect(() => core.Recipe.parse(doc(MIN_ANCHOR_SPACING * 0.98))).toThrow(expect.objectContaining({ code: 'BAD_RECIPE', message: expect.stringContaining(`at least ${MIN_ANCHOR_SPACING} px apart`) }));
  });

  it('reads the sample and interpolates between keyframes', () => {
    const r = core.Recipe.parse(sample);
    expect(r.width).toBe(512);
    expect(r.anchorCount).toBe(src.length / 2);
    expect(r.keyframeCount).toBe(2);
    expect(Array.from(r.positionsAt(0))).toEqual(Array.from(src));
    expect(Array.from(r.positionsAt(1))).toEqual(Array.from(dst));
    const mid = r.positionsAt(0.5);
    expect(mid[1]).toBeLessThan(src[1]);
    expect(mid[1]).toBeGreaterThan(dst[1]);
    expect(r.frameCount).toBe(Math.round(r.duration * r.fps) + 1);
    const order = Array.from(r.playbackOrder());
    expect(order.slice(0, 3)).toEqual([0, 1, 2]);
    expect(order.length).toBe(2 * r.frameCount - 2); // ping-pong
    // Round trip through toJson.
    const again = core.Recipe.parse(r.toJson());
    expect(Array.from(again.positionsAt(0.37))).toEqual(Array.from(r.positionsAt(0.37)));
  });

  it('scales with the photo', () => {
    const r = core.Recipe.parse(sample).scaledTo(1024, 1024);
    expect(r.sources()[0]).toBeCloseTo((src[0] + 0.5) * 2 - 0.5, 9);
  });
});

describe('recipe text (web/src/text.js, shared by the app, the widget and the CLI)', () => {
  it('reads UTF-8 with or without a mark and UTF-16 with one; refuses UTF-16 without one, naming it', async () => {
    const { decodeText } = await import('../text.js');
    const text = '{"a":"é"}';
    const utf16le = new Uint8Array([0xff, 0xfe, ...new Uint8Array(new Uint16Array([...text].map((c) => c.charCodeAt(0))).buffer)]);
    const be = new Uint8Array(utf16le.length);
    be.set([0xfe, 0xff]);
    for (let i = 2; i < utf16le.length; i += 2) [be[i], be[i + 1]] = [utf16le[i + 1], utf16le[i]];
    for (const bytes of [new TextEncoder().encode(text), new Uint8Array([0xef, 0xbb, 0xbf, ...new TextEncoder().encode(text)]), utf16le, be]) {
      expect(decodeText(bytes, 'the recipe')).toBe(text);
    }
    expect(() => decodeText(utf16le.subarray(2), 'the recipe r.json')).toThrow(expect.objectContaining({ code: 'BAD_TEXT', message: expect.stringContaining('UTF-16 without a byte-order mark') }));
    expect(() => decodeText(new Uint8Array([0x7b, 0xc3, 0x28]), 'the recipe')).toThrow(/not valid UTF-8 text/);
  });
});
