import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { cacheBudget, Player, type PlayerSource } from './player.ts';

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

describe('Player memory', () => {
  const MB = 1024 * 1024;
  /** Frames of 1 MB each (as a 512² RGBA frame is). */
  function big(calls: number[], frameCount: number): PlayerSource {
    return {
      frameCount, fps: 25, order: Array.from({ length: frameCount }, (_, k) => k), once: false,
      render: async (k) => {
        calls.push(k);
        return { width: 512, height: 512, data: new Uint8ClampedArray(MB) } as unknown as ImageData;
      },
    };
  }

  it('keeps the cache within its budget however many frames are shown, and renders again what fell out', async () => {
    const p = new Player(() => {}, () => {}, (e) => { throw e; }, () => {}, 10 * MB);
    const calls: number[] = [];
    p.setSource(big(calls, 200));
    let peak = 0;
    for (let k = 0; k < 200; k++) {
      await p.seek(k);
      peak = Math.max(peak, p.cacheBytes);
    }
    expect(peak).toBeLessThanOrEqual(10 * MB);
    expect(p.cacheBytes).toBeGreaterThanOrEqual(9 * MB); // it does cache, up to the budget
    await p.seek(199);
    expect(calls.filter((k) => k === 199)).toHaveLength(1); // shown now: still cached
    await p.seek(0);
    expect(calls.filter((k) => k === 0)).toHaveLength(1); // due next round the loop: kept
    await p.seek(150);
    expect(calls.filter((k) => k === 150)).toHaveLength(2); // due last: fell out, rendered again
  });

  it('an animation longer than the budget renders again only the frames that do not fit, each time round', async () => {
    // 40 frames of 1 MB within 30 MB, played round three times (a ping-pong order too).
    for (const order of [Array.from({ length: 40 }, (_, k) => k), [...Array.from({ length: 40 }, (_, k) => k), ...Array.from({ length: 38 }, (_, k) => 38 - k)]]) {
      const p = new Player(() => {}, () => {}, (e) => { throw e; }, () => {}, 30 * MB);
      const calls: number[] = [];
      p.setSource({ ...big(calls, 40), order });
      let peak = 0;
      for (let round = 0; round < 3; round++) {
        for (const k of order) {
          await p.seek(k);
          peak = Math.max(peak, p.cacheBytes);
        }
      }
      expect(peak).toBeLessThanOrEqual(30 * MB + MB);
      // The least recently shown dropped first, every frame was rendered every time round
      // (3 × the order); now about what does not fit (10 of 40 frames a round, after the first).
      expect(calls.length).toBeLessThan(order.length + 2 * (order.length - 25));
    }
  });

  it('asks a budget given as a function each time (a widget’s share of its page’s)', async () => {
    let budget = 20 * MB;
    const p = new Player(() => {}, () => {}, (e) => { throw e; }, () => {}, () => budget);
    const calls: number[] = [];
    p.setSource(big(calls, 40));
    for (let k = 0; k < 40; k++) await p.seek(k);
    expect(p.cacheBytes).toBeLessThanOrEqual(20 * MB);
    budget = 5 * MB;
    // The next frame rendered keeps within the new budget; so does a trim meanwhile.
    p.trim();
    expect(p.cacheBytes).toBeLessThanOrEqual(5 * MB);
    await p.seek(20);
    expect(p.cacheBytes).toBeLessThanOrEqual(5 * MB);
  });

  it('the budget follows the device memory, between 64 and 256 MB', () => {
    expect(cacheBudget(8)).toBe(256 * MB);
    expect(cacheBudget(4)).toBe(128 * MB);
    expect(cacheBudget(0.5)).toBe(64 * MB);
    expect(cacheBudget(undefined)).toBe(128 * MB);
  });
});

describe('Player suspend', () => {
  // Playing asks for animation frames; none need to come here.
  beforeAll(() => {
    vi.stubGlobal('requestAnimationFrame', () => 0);
    vi.stubGlobal('cancelAnimationFrame', () => {});
  });
  afterAll(() => vi.unstubAllGlobals());
  const player = () => {
    const p = new Player(() => {}, () => {}, (e) => { throw e; });
    p.setSource(source([], 1));
    return p;
  };

  it('pauses, and resume plays again if nothing played, paused, sought or replaced the source since', () => {
    const p = player();
    p.play();
    const resume = p.suspend();
    expect(p.playing).toBe(false);
    resume();
    expect(p.playing).toBe(true);
    p.pause();
  });

  it('leaves playback as the person left it', async () => {
    for (const meanwhile of [(p: Player) => { p.play(); p.pause(); }, (p: Player) => p.seek(2), (p: Player) => p.setSource(source([], 2))]) {
      const p = player();
      p.play();
      const resume = p.suspend();
      await meanwhile(p);
      resume();
      expect(p.playing).toBe(false);
    }
    // Paused before: stays paused.
    const p = player();
    const resume = p.suspend();
    resume();
    expect(p.playing).toBe(false);
  });
});
