// A page of many <face-warp> widgets (a gallery): they share one budget for their cached
// frames, so the page's memory does not grow with their number, and they all play; and
// each draws its frames at its size on the screen, not its photo's.
import { chromium, expect, test } from '@playwright/test';

const BUILD = 'http://127.0.0.1:4174';
const MB = 2 ** 20;

/** Twenty-four 150 px widgets of the 512² sample on one page, `scale` device pixels a CSS
 * pixel: how often each one's frame changed in 2 s (after two cycles of the animation), the
 * width of each one's frames, and the page's heap once it is paused and collected. */
async function gallery(scale: number): Promise<{ changes: number[]; widths: number[]; heap: number; budget: number }> {
  // A browser of its own, whose garbage the test can collect before it reads the heap.
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--js-flags=--expose-gc'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 960, height: 640 }, deviceScaleFactor: scale });
    const methods = ['piecewise', 'smooth', 'rbf'];
    const widgets = Array.from({ length: 24 }, (_, i) => `<face-warp src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" method="${methods[i % 3]}" autoplay loop></face-warp>`).join('');
    await page.route(`${BUILD}/gallery/`, (route) => route.fulfill({
      status: 200,
      headers: { 'content-type': 'text/html' },
      body: `<!doctype html><meta charset="utf-8"><title>gallery</title><style>body { margin: 0 } face-warp { width: 150px; display: inline-block; }</style><script type="module" src="/widget/face-warp.js"></script>${widgets}`,
    }));
    await page.goto(`${BUILD}/gallery/`);
    await page.waitForTimeout(7000);
    const changes = await page.evaluate(() => new Promise<number[]>((done) => {
      const ws = [...document.querySelectorAll('face-warp')] as unknown as Array<{ currentFrame: number }>;
      const last = ws.map((w) => w.currentFrame);
      const n = ws.map(() => 0);
      const iv = setInterval(() => ws.forEach((w, i) => { if (w.currentFrame !== last[i]) { n[i]++; last[i] = w.currentFrame; } }), 20);
      setTimeout(() => { clearInterval(iv); done(n); }, 2000);
    }));
    const widths = await page.evaluate(() => [...document.querySelectorAll('face-warp')].map((w) => w.shadowRoot!.querySelector('canvas')!.width));
    // Paused first (no frames drawn meanwhile), then collected three times, a moment apart:
    // the engine frees array buffers' memory after a collection, on a thread of its own.
    await page.evaluate(() => document.querySelectorAll('face-warp').forEach((w) => (w as unknown as { pause(): void }).pause()));
    await page.waitForTimeout(500);
    const gc = () => page.evaluate(() => (globalThis as unknown as { gc: () => void }).gc());
    for (let i = 0; i < 3; i++) {
      await gc();
      await page.waitForTimeout(700);
    }
    const heap = await page.evaluate(() => {
      (globalThis as unknown as { gc: () => void }).gc();
      return (performance as unknown as { memory: { usedJSHeapSize: number } }).memory.usedJSHeapSize;
    });
    const budget = await page.evaluate(() => Math.min(256, Math.max(64, (((navigator as unknown as { deviceMemory?: number }).deviceMemory ?? 4) * 1024) / 32)));
    return { changes, widths, heap: heap / MB, budget };
  } finally {
    await browser.close();
  }
}

test('twenty-four widgets on one page all play, within one frame budget for the page', async () => {
  test.setTimeout(120_000);
  // Four device pixels a CSS pixel: the 150 px widgets show 600 px wide, so their frames
  // are the photo's own 512² (39 of them each would be 936 MB in all).
  const { changes, widths, heap, budget } = await gallery(4);
  expect(widths).toEqual(Array(24).fill(512));
  // 25 frames a second for 2 s is 50 (on two cores, as measured: 44–50 each).
  expect(changes).toHaveLength(24);
  for (const c of changes) expect(c).toBeGreaterThan(25);
  // The frames cached (one budget for the page, 256 MB at most, plus the few frames each
  // widget has due next) and the rest of the page. With 16–32 MB of frames for each widget
  // it held 798–961 MB.
  expect(heap).toBeLessThan(budget + 24 * 4 + 150);
});

test('widgets draw their frames at their size on the screen: a gallery of thumbnails holds thumbnails', async () => {
  test.setTimeout(120_000);
  const { changes, widths, heap } = await gallery(1);
  // 150 px on the screen, 150 px frames (the photo is 512²).
  expect(widths).toEqual(Array(24).fill(150));
  for (const c of changes) expect(c).toBeGreaterThan(25);
  // Every frame of every widget cached (24 × 39 frames of 150², 84 MB) and the rest of the
  // page. With the photo's 512² frames, the budget full: 266 MB.
  expect(heap).toBeLessThan((24 * 39 * 150 * 150 * 4) / MB + 60);
});
