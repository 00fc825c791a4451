import { expect, test, type Page } from '@playwright/test';
import { openApp, waitShown } from './helpers.ts';

/** Grey levels of the preview canvas, as the person sees them. */
async function previewPixels(page: Page): Promise<number[]> {
  return page.evaluate(() => {
    const c = document.getElementById('preview') as HTMLCanvasElement;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const out: number[] = [];
    for (let i = 0; i < d.length; i += 4) out.push(Math.round(0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2]));
    return out;
  });
}

function meanAbsDiff(a: number[], b: number[]): { mean: number; changed: number } {
  let sum = 0;
  let changed = 0;
  for (let i = 0; i < a.length; i++) {
    const d = Math.abs(a[i] - b[i]);
    sum += d;
    if (d > 0) changed++;
  }
  return { mean: sum / a.length, changed };
}

test('the page opens on the sample photo and animates it', async ({ page }) => {
  const requests: string[] = [];
  page.on('request', (r) => requests.push(r.url()));
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await openApp(page, { fresh: true });
  await expect(page.getByRole('alert')).toBeHidden();
  await expect(page.locator('#anchor-count')).toHaveText('37');

  // Frame 0 is the neutral pose: the preview shows the photo itself.
  const frame = page.getByRole('slider', { name: 'Frame' });
  await frame.fill('0');
  await waitShown(page, 0);
  const first = await previewPixels(page);
  const sourcePixels = await page.evaluate(() => {
    const c = document.getElementById('source') as HTMLCanvasElement;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    // The anchor dots are drawn on the source view, so compare a corner region away from the face.
    const out: number[] = [];
    for (let y = 400; y < 512; y++) for (let x = 0; x < 100; x++) {
      const i = (y * c.width + x) * 4;
      out.push(Math.round(0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2]));
    }
    return out;
  });
  const firstCorner: number[] = [];
  for (let y = 400; y < 512; y++) for (let x = 0; x < 100; x++) firstCorner.push(first[y * 512 + x]);
  expect(meanAbsDiff(firstCorner, sourcePixels).changed).toBe(0);

  // The expression frame differs from the neutral one, on the face only.
  const max = Number(await frame.getAttribute('max'));
  await frame.fill(String(max));
  await waitShown(page, max);
  const last = await previewPixels(page);
  const d = meanAbsDiff(first, last);
  expect(d.changed).toBeGreaterThan(2000);
  let faceChanged = 0;
  for (let y = 60; y < 200; y++) for (let x = 170; x < 280; x++) if (first[y * 512 + x] !== last[y * 512 + x]) faceChanged++;
  expect(faceChanged / d.changed).toBeGreaterThan(0.6);

  // While playing, the canvas changes over time.
  await page.getByRole('button', { name: 'Play' }).click();
  await page.waitForTimeout(300);
  const a = await previewPixels(page);
  await page.waitForTimeout(400);
  const b = await previewPixels(page);
  expect(meanAbsDiff(a, b).changed).toBeGreaterThan(0);

  // Nothing left the page's own origin.
  const origin = new URL(page.url()).origin;
  expect(requests.filter((u) => !u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:'))).toEqual([]);
  expect(errors).toEqual([]);
});

test('switching the warp method changes the frame', async ({ page }) => {
  await openApp(page, { fresh: true });
  const frame = page.getByRole('slider', { name: 'Frame' });
  const max = Number(await frame.getAttribute('max'));
  await frame.fill(String(max));
  await waitShown(page, max);
  const piecewise = await previewPixels(page);
  await page.getByLabel('Warp method').selectOption('rbf');
  await frame.fill(String(max));
  await waitShown(page, max);
  const rbf = await previewPixels(page);
  expect(meanAbsDiff(piecewise, rbf).changed).toBeGreaterThan(500);
  await page.getByLabel('Warp method').selectOption('perspective');
  await frame.fill(String(max));
  await waitShown(page, max);
  const global = await previewPixels(page);
  // A global warp moves the whole frame, far more pixels than a local one.
  expect(meanAbsDiff(rbf, global).changed).toBeGreaterThan(50_000);
  await expect(page.getByRole('alert')).toBeHidden();
});
