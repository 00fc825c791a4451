// Property tests at the TypeScript boundary (fast-check, fixed seeds): the bindings, the
// photo sniffers, and the face preset maths, fed hostile and random input.
import { readFileSync } from 'node:fs';
import fc from 'fast-check';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/core/node.js';
import { headerSize, isAnimated, sniff } from '../../web/src/photo/decode.ts';
import { landmarksToAnchors } from '../../web/src/face/anchors.ts';
import { MIRROR, blend, EXPRESSIONS } from '../../web/src/face/presets.ts';
import type { Pair } from '../../web/src/editor/document.ts';

const SEED = 20261213;
type Core = Awaited<ReturnType<typeof loadCoreNode>>;
let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

const hostile = fc.oneof(
  { weight: 6, arbitrary: fc.double({ min: -5, max: 45, noNaN: true }) },
  { weight: 1, arbitrary: fc.constantFrom(Number.NaN, Infinity, -Infinity, 1e308, -1e308, -0, 1e-9) },
);
const methods = ['piecewise', 'rbf', 'rbf-paper', 'perspective', 'bilinear', 'polynomial'];

/** Either a value, or an Error carrying a string `code` (what the UI shows). */
function outcome(f: () => unknown): { ok: true } | { ok: false; code: string } {
  try {
    f();
    return { ok: true };
  } catch (e) {
    expect(e).toBeInstanceOf(Error);
    const code = (e as { code?: unknown }).code;
    expect(typeof code).toBe('string');
    expect((e as Error).message.length).toBeGreaterThan(0);
    return { ok: false, code: code as string };
  }
}

describe('bindings under random input', () => {
  it('Warper: a frame of the right size or an Error with a code, never anything else', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 1, max: 40 }), fc.integer({ min: 1, max: 40 }),
        fc.array(fc.tuple(hostile, hostile), { maxLength: 12 }),
        fc.array(fc.tuple(hostile, hostile), { maxLength: 12 }),
        fc.constantFrom(...methods), fc.boolean(), fc.integer({ min: 0, max: 3 }),
        (w, h, src, moves, method, corners, border) => {
          const img = new Uint8Array(w * h * 4).map((_, i) => (i * 37) % 251);
          const warper = new core.Warper(w, h, img);
          try {
            warper.setMethod(method);
            warper.setPinning(corners, border);
            const s = new Float64Array(src.flat());
            const set = outcome(() => warper.setAnchors(s, new Float64Array(0)));
            const d = new Float64Array(src.flatMap(([x, y], i) => (moves[i] ? [moves[i][0], moves[i][1]] : [x, y])));
            const r = outcome(() => warper.render(d).free());
            if (r.ok) {
              expect(set.ok).toBe(true);
              expect(warper.output().length).toBe(w * h * 4);
            }
          } finally {
            warper.free();
          }
        },
      ),
      { seed: SEED, numRuns: 300 },
    );
  });

  it('Recipe.parse: any JSON value is parsed or refused as BAD_RECIPE', () => {
    const sample = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
    fc.assert(
      fc.property(fc.oneof(fc.json(), fc.string()), fc.jsonValue(), fc.constantFrom('name', 'image', 'anchors', 'keyframes', 'animation', 'method', 'sigma', 'pinning', 'version'), (text, v, key) => {
        for (const candidate of [text, JSON.stringify({ ...sample, [key]: v })]) {
          const r = outcome(() => core.Recipe.parse(candidate).free());
          if (!r.ok) expect(r.code).toBe('BAD_RECIPE');
        }
      }),
      { seed: SEED, numRuns: 300 },
    );
  });
});

describe('photo sniffing', () => {
  it('never throws on random bytes, and sizes are finite', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 300 }), fc.constantFrom(...[[0x89, 0x50, 0x4e, 0x47], [0xff, 0xd8, 0xff], [0x47, 0x49, 0x46, 0x38, 0x39, 0x61], [0x52, 0x49, 0x46, 0x46, 0, 0, 0, 0, 0x57, 0x45, 0x42, 0x50], []]), (tail, magic) => {
        const b = new Uint8Array([...magic, ...tail]);
        const f = sniff(b);
        const size = headerSize(b, f);
        if (size) {
          expect(Number.isFinite(size.width)).toBe(true);
          expect(Number.isFinite(size.height)).toBe(true);
        }
        expect(typeof isAnimated(b, f)).toBe('boolean');
      }),
      { seed: SEED, numRuns: 2000 },
    );
  });
});

describe('face preset maths', () => {
  const LM: Pair[] = JSON.parse(readFileSync(new URL('../fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
  const names = Object.keys(EXPRESSIONS).filter((e) => !EXPRESSIONS[e].side);

  it('two-sided expressions move mirror partners as mirror images, at any mix of intensities', () => {
    fc.assert(
      fc.property(fc.array(fc.tuple(fc.constantFrom(...names), fc.double({ min: 0, max: 1, noNaN: true })), { maxLength: 4 }), (mix) => {
        const b = blend(mix.map(([expression, intensity]) => ({ expression, intensity })));
        for (const [id, [du, dv]] of b.moves) {
          const m = b.moves.get(MIRROR[id]) ?? [0, 0];
          if (MIRROR[id] === id) continue;
          expect(m[0]).toBeCloseTo(-du, 9);
          expect(m[1]).toBeCloseTo(dv, 9);
        }
      }),
      { seed: SEED, numRuns: 300 },
    );
  });

  it('anchors from landmarks stay inside the photo, apart, and mutually mirrored for any placement of the face', () => {
    fc.assert(
      fc.property(
        fc.double({ min: -40, max: 40, noNaN: true }), fc.double({ min: 0.3, max: 3, noNaN: true }),
        fc.double({ min: -200, max: 200, noNaN: true }), fc.double({ min: -200, max: 200, noNaN: true }),
        fc.integer({ min: 64, max: 900 }), fc.integer({ min: 64, max: 900 }),
        (deg, s, tx, ty, w, h) => {
          const a = (deg * Math.PI) / 180;
          const pts = LM.map(([x, y]) => [w / 2 + s * ((x - 223) * Math.cos(a) - (y - 128) * Math.sin(a)) + tx, h / 2 + s * ((x - 223) * Math.sin(a) + (y - 128) * Math.cos(a)) + ty] as Pair);
          const anchors = landmarksToAnchors(pts, w, h);
          anchors.forEach((p, i) => {
            expect(p.x).toBeGreaterThanOrEqual(1);
            expect(p.y).toBeGreaterThanOrEqual(1);
            expect(p.x).toBeLessThanOrEqual(w - 2);
            expect(p.y).toBeLessThanOrEqual(h - 2);
            if (p.mirror !== undefined) expect(anchors[p.mirror].mirror).toBe(i);
          });
          for (let i = 0; i < anchors.length; i++) for (let j = i + 1; j < anchors.length; j++) {
            expect(Math.hypot(anchors[i].x - anchors[j].x, anchors[i].y - anchors[j].y)).toBeGreaterThanOrEqual(1);
          }
        },
      ),
      { seed: SEED, numRuns: 60 },
    );
  });
});
