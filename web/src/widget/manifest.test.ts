// The widget's custom-elements manifest (web/src/widget/types/custom-elements.json, shipped
// as dist/widget/custom-elements.json, `customElements` in package.json) says what the
// element really has: every observed attribute, every part of its shadow DOM, every CSS
// custom property its styles read, every event it sends. Read from the sources, so the
// manifest cannot drift from the element.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';

const here = (p: string) => readFileSync(new URL(p, import.meta.url), 'utf8');
const manifest = JSON.parse(here('./types/custom-elements.json'));
const el = manifest.modules[0].declarations[0];
const source = here('./face-warp.ts');
const style = here('./style.ts');

describe('the custom-elements manifest', () => {
  it('names the element and every attribute it observes', () => {
    expect(el.tagName).toBe('face-warp');
    const observed = JSON.parse(/observedAttributes = (\[[^\]]*\])/.exec(source)![1].replace(/'/g, '"'));
    expect(el.attributes.map((a: { name: string }) => a.name).sort()).toEqual([...observed].sort());
  });

  it('lists every part, CSS custom property and event', () => {
    const parts = [...new Set([...(source + style).matchAll(/part="([\w-]+)"/g), ...style.matchAll(/\[part=([\w-]+)\]/g)].map((m) => m[1]))];
    expect(el.cssParts.map((p: { name: string }) => p.name).sort()).toEqual(parts.sort());
    const props = [...new Set([...style.matchAll(/var\((--face-warp-[\w-]+)/g)].map((m) => m[1]))];
    expect(el.cssProperties.map((p: { name: string }) => p.name).sort()).toEqual(props.sort());
    const events = [...new Set([...source.matchAll(/emit\((?:playing \? )?'(\w+)'(?: : '(\w+)')?/g)].flatMap((m) => [m[1], m[2]]).filter(Boolean))];
    expect(el.events.map((e: { name: string }) => e.name).sort()).toEqual([...events, 'error'].filter((v, i, a) => a.indexOf(v) === i).sort());
  });
});
