// The published JSON Schema and the core's validator agree: every recipe the schema
// accepts, the core accepts, and each structural mistake is refused by both, with the
// core naming the same field.
import { readFileSync } from 'node:fs';
import Ajv2020 from 'ajv/dist/2020.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/core/node.js';

const schema = JSON.parse(readFileSync(new URL('../../public/schema/recipe.v1.json', import.meta.url), 'utf8'));
const sample = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
const validate = new Ajv2020({ allErrors: true, strict: false }).compile(schema);
let core: Awaited<ReturnType<typeof loadCoreNode>>;

beforeAll(async () => {
  core = await loadCoreNode();
});

type Mutation = [string, (r: any) => void, string];
const mutations: Mutation[] = [
  ['wrong version', (r) => (r.version = 2), 'version'],
  ['wrong format', (r) => (r.format = 'other'), 'format'],
  ['missing image', (r) => delete r.image, 'image'],
  ['extra top-level field', (r) => (r.colour = 'red'), 'colour'],
  ['extra anchor field', (r) => (r.anchors[3].z = 1), 'anchors[3].z'],
  ['anchor missing y', (r) => delete r.anchors[2].y, 'anchors[2].y'],
  ['anchor x is a string', (r) => (r.anchors[0].x = '12'), 'anchors[0].x'],
  ['unknown method', (r) => (r.method = 'swirl'), 'method'],
  ['unknown filter', (r) => (r.filter = 'nearest'), 'filter'],
  ['negative duration', (r) => (r.keyframes[1].duration = -1), 'keyframes[1].duration'],
  ['unknown easing', (r) => (r.keyframes[1].easing = 'bouncy'), 'keyframes[1].easing'],
  ['position is not a pair', (r) => (r.keyframes[1].positions[4] = [1, 2, 3]), 'keyframes[1].positions[4]'],
  ['no keyframes', (r) => (r.keyframes = []), 'keyframes'],
  ['fps above 50', (r) => (r.animation.fps = 60), 'animation.fps'],
  ['zero frames', (r) => (r.animation.frames = 0), 'animation.frames'],
  ['unknown loop mode', (r) => (r.animation.loop = 'bounce'), 'animation.loop'],
  ['sigma zero', (r) => (r.anchors[1].sigma = 0), 'anchors[1].sigma'],
  ['negative pin count', (r) => (r.pinning.border = -1), 'pinning.border'],
];

describe('recipe schema', () => {
  it('accepts the sample, and so does the core', () => {
    expect(validate(sample), JSON.stringify(validate.errors)).toBe(true);
    expect(() => core.Recipe.parse(JSON.stringify(sample))).not.toThrow();
  });

  it('accepts what the core writes', () => {
    const written = JSON.parse(core.Recipe.parse(JSON.stringify(sample)).toJson());
    expect(validate(written), JSON.stringify(validate.errors)).toBe(true);
  });

  it.each(mutations)('%s: refused by schema and core, naming %s', (_name, mutate, field) => {
    const r = structuredClone(sample);
    mutate(r);
    expect(validate(r)).toBe(false);
    let err: any;
    try {
      core.Recipe.parse(JSON.stringify(r));
    } catch (e) {
      err = e;
    }
    expect(err?.code).toBe('BAD_RECIPE');
    expect(err.field).toBe(field);
  });

  it('names the same filters as the core, with its default', () => {
    const list = core.filterList() as { name: string; default: boolean }[];
    expect(schema.properties.filter.enum).toEqual(list.map((f) => f.name));
    expect(schema.properties.filter.default).toBe(list.find((f) => f.default)!.name);
  });

  it('names the same methods as the core, in its order (the core owns the list)', () => {
    expect(schema.properties.method.enum).toEqual(core.methodList().map((m: { name: string }) => m.name));
  });

  it('a morph section: accepted and written back by both; each mistake refused, naming its field', () => {
    const morph = structuredClone(sample);
    morph.morph = {
      image: { src: 'b.png', width: 400, height: 400 },
      anchors: sample.anchors.map((a: { x: number; y: number }) => [a.x * 0.78 + 3, a.y * 0.78 - 2]),
      align: 'face',
      dissolve: 'ease-in-out',
    };
    expect(validate(morph), JSON.stringify(validate.errors)).toBe(true);
    const r = core.Recipe.parse(JSON.stringify(morph));
    expect(r.isMorph).toBe(true);
    expect(Array.from(r.morphImageSize()!)).toEqual([400, 400]);
    const written = JSON.parse(r.toJson());
    expect(validate(written), JSON.stringify(validate.errors)).toBe(true);
    expect(written.morph.align).toBe('face');
    expect(written.morph.anchors.length).toBe(sample.anchors.length);
    const cases: Mutation[] = [
      ['no anchors', (m) => delete m.morph.anchors, 'morph.anchors'],
      ['unknown alignment', (m) => (m.morph.align = 'warp'), 'morph.align'],
      ['extra field', (m) => (m.morph.blend = 1), 'morph.blend'],
      ['no size', (m) => delete m.morph.image.width, 'morph.image.width'],
      ['bad dissolve', (m) => (m.morph.dissolve = 'fast'), 'morph.dissolve'],
    ];
    for (const [name, mutate, field] of cases) {
      const m = structuredClone(morph);
      mutate(m);
      expect(validate(m), name).toBe(false);
      let err: any;
      try {
        core.Recipe.parse(JSON.stringify(m));
      } catch (e) {
        err = e;
      }
      expect([name, err?.code, err?.field]).toEqual([name, 'BAD_RECIPE', field]);
    }
    // What the schema cannot check: a position outside photo B, and the count (both numbers said).
    const outside = structuredClone(morph);
    outside.morph.anchors[3] = [900, 10];
    expect(validate(outside)).toBe(true);
    expect(() => core.Recipe.parse(JSON.stringify(outside))).toThrow(/morph\.anchors\[3\]\[0\].*outside/);
    const short = structuredClone(morph);
    short.morph.anchors.pop();
    expect(validate(short)).toBe(true);
    expect(() => core.Recipe.parse(JSON.stringify(short))).toThrow(/morph\.anchors.*36 positions.*37 anchors/);
  });

  it('the core also checks what the schema cannot', () => {
    const r = structuredClone(sample);
    r.keyframes[1].positions.pop();
    expect(validate(r)).toBe(true);
    expect(() => core.Recipe.parse(JSON.stringify(r))).toThrow(/keyframes\[1\]\.positions.*expected 37/);
    const close = structuredClone(sample);
    close.anchors[1].x = close.anchors[0].x + 0.1;
    close.anchors[1].y = close.anchors[0].y;
    expect(() => core.Recipe.parse(JSON.stringify(close))).toThrow(/anchors\[1\].*0\.5 px/);
  });
});
