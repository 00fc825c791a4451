// Frames drawn by a pool of render workers, each its band of rows, put together on the page:
// what a person sees is the frame one worker draws, pixel for pixel, for every local method.
import { expect, test, type Page } from '@playwright/test';
import { grey, openApp, waitShown } from './helpers.ts';

async function framesOf(page: Page, workers: number): Promise<Record<string, number[]>> {
  // Every frame in bands (the sample's are light: by default one worker draws those).
  await page.addInitScript((n) => {
    localStorage.setItem('facewarp.renderWorkers', String(n));
    localStorage.setItem('facewarp.bandFromMs', '0');
  }, workers);
  await openApp(page, { fresh: true });
  expect((await page.evaluate(() => (window as unknown as { __facewarp: { poolWasmBytes(): Promise<number[]> } }).__facewarp.poolWasmBytes())).length).toBe(workers);
  await page.getByRole('button', { name: 'Pause' }).click();
  const out: Record<string, number[]> = {};
  for (const method of ['rbf', 'smooth', 'piecewise']) {
    await page.getByLabel('Warp method').selectOption(method);
    await waitShown(page, 'pose');
    out[method] = await grey(page);
  }
  const banded = await page.evaluate(() => (window as unknown as { __facewarp: { bandedFrames(): number } }).__facewarp.bandedFrames());
  if (workers > 1) expect(banded).toBeGreaterThan(3);
  else expect(banded).toBe(0);
  return out;
}

test('a pool of two render workers shows the frame one worker draws, pixel for pixel', async ({ browser }) => {
  const one = await framesOf(await browser.newPage(), 1);
  const two = await framesOf(await browser.newPage(), 2);
  for (const method of Object.keys(one)) {
    let differ = 0;
    one[method].forEach((v, i) => (differ += v !== two[method][i] ? 1 : 0));
    expect(differ, method).toBe(0);
    // Not a blank frame: the warp changed the photo somewhere.
    expect(new Set(two[method]).size).toBeGreaterThan(50);
  }
});
