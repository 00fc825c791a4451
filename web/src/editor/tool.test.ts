import { describe, expect, it } from 'vitest';
import { imagePoint, screenPoint } from '../render/view.ts';
import type { Pair } from './document.ts';
import { Tool, type Effect, type ToolContext } from './tool.ts';

function setup(opts: { mirrors?: Record<number, number>; add?: boolean; selected?: number[] } = {}) {
  const pos: Record<string, Pair[]> = {
    source: [[10, 10], [50, 10], [30, 40]],
    destination: [[12, 10], [48, 10], [30, 44]],
  };
  let sel = new Set(opts.selected ?? []);
  const ctx: ToolContext = {
    positions: (v) => pos[v],
    selection: () => sel,
    mirrorOf: (id) => opts.mirrors?.[id],
    addMode: () => opts.add ?? false,
  };
  const tool = new Tool(ctx);
  const run = (effects: Effect[]) => {
    for (const e of effects) if (e.type === 'select' && e.mode === 'replace') sel = new Set(e.ids);
    return effects;
  };
  // Screen = image here (scale 1) to keep the numbers readable.
  const at = (x: number, y: number) => [screenPoint(x, y), imagePoint(x, y)] as const;
  return { tool, run, at, sel: () => sel };
}

describe('Tool', () => {
  it('drags an anchor: one final move with the total offset', () => {
    const { tool, run, at } = setup();
    run(tool.down('destination', ...at(12, 10), { kind: 'anchor', id: 0 }));
    expect(tool.kind).toBe('pressing');
    expect(run(tool.move(...at(13, 11)))).toEqual([]); // below the drag threshold: still a click
    const mid = run(tool.move(...at(16, 13)));
    expect(mid.find((e) => e.type === 'move')).toMatchObject({ final: false });
    const end = run(tool.up(...at(20, 15)));
    expect(end).toHaveLength(1);
    expect(end[0]).toMatchObject({ type: 'move', view: 'destination', final: true });
    expect((end[0] as Extract<Effect, { type: 'move' }>).moves.get(0)).toEqual([20, 15]);
    expect(tool.kind).toBe('idle');
  });

  it('moves the whole selection together', () => {
    const { tool, run, at } = setup({ selected: [0, 2] });
    run(tool.down('source', ...at(10, 10), { kind: 'anchor', id: 0 }));
    run(tool.move(...at(20, 10)));
    const [e] = run(tool.up(...at(20, 13))) as Extract<Effect, { type: 'move' }>[];
    expect([...e.moves.entries()]).toEqual([[0, [20, 13]], [2, [40, 43]]]);
  });

  it('moves a mirror partner mirrored, unless Alt is held', () => {
    const { tool, run, at } = setup({ mirrors: { 0: 1, 1: 0 } });
    run(tool.down('destination', ...at(12, 10), { kind: 'anchor', id: 0 }));
    run(tool.move(...at(8, 12)));
    const [e] = run(tool.up(...at(7, 13))) as Extract<Effect, { type: 'move' }>[];
    expect(e.moves.get(0)).toEqual([7, 13]);
    expect(e.moves.get(1)).toEqual([53, 13]);
    run(tool.down('destination', ...at(12, 10), { kind: 'anchor', id: 0 }, { alt: true }));
    run(tool.move(...at(8, 12)));
    const [alone] = run(tool.up(...at(7, 13))) as Extract<Effect, { type: 'move' }>[];
    expect(alone.moves.has(1)).toBe(false);
  });

  it('a click on an anchor, then a click elsewhere, moves it there (single-pointer alternative)', () => {
    const { tool, run, at } = setup();
    run(tool.down('destination', ...at(30, 44), { kind: 'anchor', id: 2 }));
    const click = run(tool.up(...at(30, 44)));
    expect(click).toContainEqual({ type: 'placing', view: 'destination', id: 2 });
    expect(tool.placingId).toBe(2);
    const place = run(tool.down('destination', ...at(35, 50), { kind: 'none' }));
    const mv = place.find((e) => e.type === 'move') as Extract<Effect, { type: 'move' }>;
    expect(mv.moves.get(2)).toEqual([35, 50]);
    expect(mv.final).toBe(true);
    expect(tool.placingId).toBe(null);
  });

  it('shift-click toggles selection; a box selects what it encloses', () => {
    const { tool, run, at } = setup();
    run(tool.down('source', ...at(50, 10), { kind: 'anchor', id: 1 }, { shift: true }));
    expect(run(tool.up(...at(50, 10)))).toEqual([{ type: 'select', ids: [1], mode: 'toggle' }]);
    run(tool.down('source', ...at(0, 0), { kind: 'none' }));
    expect(run(tool.move(...at(40, 50)))[0]).toMatchObject({ type: 'box' });
    const end = run(tool.up(...at(40, 50), () => [0, 2]));
    expect(end).toContainEqual({ type: 'select', ids: [0, 2], mode: 'replace' });
  });

  it('adds in add mode or by long press on touch, and clears the selection on a plain click', () => {
    const add = setup({ add: true });
    add.run(add.tool.down('source', ...add.at(5, 6), { kind: 'none' }));
    expect(add.run(add.tool.up(...add.at(5, 6)))).toEqual([{ type: 'add', at: imagePoint(5, 6) }]);
    const t = setup();
    t.run(t.tool.down('source', ...t.at(5, 6), { kind: 'none' }, {}, true));
    expect(t.tool.longPressArmed).toBe(true);
    expect(t.run(t.tool.longPress())).toEqual([{ type: 'add', at: imagePoint(5, 6) }]);
    t.run(t.tool.down('destination', ...t.at(5, 6), { kind: 'none' }));
    expect(t.run(t.tool.up(...t.at(5, 6)))).toEqual([{ type: 'select', ids: [], mode: 'replace' }]);
  });

  it('drags a sigma ring to the pointer distance', () => {
    const { tool, run, at } = setup();
    run(tool.down('source', ...at(18, 10), { kind: 'ring', id: 0 }));
    const [e] = run(tool.up(...at(10, 22)));
    expect(e).toMatchObject({ type: 'sigma', id: 0, sigma: 12, final: true });
  });

  it('Escape snaps a drag back and pans with Space', () => {
    const { tool, run, at } = setup();
    run(tool.down('destination', ...at(12, 10), { kind: 'anchor', id: 0 }));
    run(tool.move(...at(30, 30)));
    const [back] = run(tool.cancel()) as Extract<Effect, { type: 'move' }>[];
    expect(back.moves.get(0)).toEqual([12, 10]);
    run(tool.down('destination', ...at(0, 0), { kind: 'anchor', id: 0 }, { pan: true }));
    expect(run(tool.move(...at(5, -3)))).toEqual([{ type: 'pan', dx: 5, dy: -3 }]);
  });
});
