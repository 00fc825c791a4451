// A page of many <face-warp> widgets (a gallery): they share one budget for their cached
// frames, so the page's memory does not grow with their number, and they all play.
import { chromium, expect, test } from '@playwright/test';

const BUILD = 'http://127.0.0.1:4174';
const MB = 2 ** 20;

test('twenty-four widgets on one page all play, within one frame budget for the page', async () => {
  test.setTimeout(120_000);
  // A browser of its own, whose garbage the test can collect before it reads the heap.
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--js-flags=--expose-gc'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    const methods = ['piecewise', 'smooth', 'rbf'];
    const widgets = Array.from({ length: 24 }, (_, i) => `<face-warp src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" method="${methods[i % 3]}" autoplay loop></face-warp>`).join('');
    await page.route(`${BUILD}/gallery/`, (route) => route.fulfill({
      status: 200,
      headers: { 'content-type': 'text/html' },
      body: `<!doctype html><meta charset="utf-8"><title>gallery</title><style>face-warp { width: 150px; display: inline-block; }</style><script type="module" src="/widget/face-warp.js"></script>${widgets}`,
    }));
    await page.goto(`${BUILD}/gallery/`);
    // Every widget plays (its frame changes), after two cycles of the animation (about 6 s).
    await page.waitForTimeout(7000);
    const changes = await page.evaluate(() => new Promise<number[]>((done) => {
      const ws = [...document.querySelectorAll('face-warp')] as unknown as Array<{ currentFrame: number }>;
      const last = ws.map((w) => w.currentFrame);
      const n = ws.map(() => 0);
      const iv = setInterval(() => ws.forEach((w, i) => { if (w.currentFrame !== last[i]) { n[i]++; last[i] = w.currentFrame; } }), 20);
      setTimeout(() => { clearInterval(iv); done(n); }, 2000);
    }));
    expect(changes).toHaveLength(24);
    // 25 frames a second for 2 s is 50 (on two cores, as measured: 44–50 each).
    for (const c of changes) expect(c).toBeGreaterThan(25);
    // The page's heap once its garbage is collected: the frames cached (one budget for the
    // page, 256 MB at most, plus the few frames each widget has due next) and the rest of
    // the page. With 16–32 MB of frames for each widget it held 798–961 MB.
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
    expect(heap / MB).toBeLessThan(budget + 24 * 4 + 150);
  } finally {
    await browser.close();
  }
});
