import { describe, expect, it } from 'vitest';
import { Player, type PlayerSource } from './player.ts';

function source(calls: number[], tag: number): PlayerSource {
  return {
    frameCount: 4,
    fps: 25,
    order: [0, 1, 2, 3],
    once: false,
    render: async (k) => {
      calls.push(k);
      return { width: 1, height: 1, data: new Uint8ClampedArray([tag, k, 0, 255]) } as unknown as ImageData;
    },
  };
}

describe('Player cache', () => {
  it('re-renders only the frames an edit changed', async () => {
    const shown: number[][] = [];
    const p = new Player((img) => shown.push(Array.from(img.data)), () => {}, (e) => { throw e; });
    const calls: number[] = [];
    p.setSource(source(calls, 1));
    for (const k of [0, 1, 2]) await p.seek(k);
    expect(calls).toEqual([0, 1, 2]);
    await p.seek(1);
    expect(calls).toEqual([0, 1, 2]); // cached
    const calls2: number[] = [];
    p.setSource(source(calls2, 2), (k) => k === 0);
    await p.seek(0);
    await p.seek(1);
    expect(calls2).toEqual([1]); // frame 0 kept, frame 1 re-rendered
    expect(shown.at(-2)).toEqual([1, 0, 0, 255]);
    expect(shown.at(-1)).toEqual([2, 1, 0, 255]);
  });
});
