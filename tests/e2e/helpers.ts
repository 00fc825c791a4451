import { expect, type Page, type Response } from '@playwright/test';

/** Open the app (the dev server, or `url`), optionally without a saved project, and
 * optionally with "Find faces in new photos" turned off (for tests about something else:
 * the face model would load on every upload); the first navigation's response is returned
 * (for its headers). */
export async function openApp(page: Page, opts: { fresh?: boolean; url?: string; autoFind?: boolean } = {}): Promise<Response | null> {
  if (opts.autoFind === false) await page.addInitScript(() => localStorage.setItem('facewarp.autoFind', 'off'));
  const res = await page.goto(opts.url ?? '/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  if (opts.fresh) {
    // Start from the sample, not from what an earlier test autosaved.
    await page.evaluate(() => new Promise<void>((resolve) => {
      const r = indexedDB.deleteDatabase('facewarp');
      r.onsuccess = r.onerror = r.onblocked = () => resolve();
    }));
    await page.reload();
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  }
  return res;
}

/** Import the sample's recipe (scaled to the photo in hand, as Import does). */
export async function importSample(page: Page): Promise<void> {
  const { readFileSync } = await import('node:fs');
  const buffer = readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url));
  await page.getByLabel('Import recipe').setInputFiles({ name: 'astronaut.recipe.json', mimeType: 'application/json', buffer });
  await expect(page.locator('#notice')).toContainText('Imported "astronaut.recipe.json"');
}

/** Wait until the preview shows `what` ("pose", or a frame index) for the current document version. */
export async function waitShown(page: Page, what: string | number): Promise<void> {
  await expect.poll(async () => page.evaluate((w) => {
    const v = document.body.dataset.version ?? '0';
    return (document.getElementById('preview') as HTMLCanvasElement).dataset.frame === `${w}@${v}`;
  }, String(what)), { timeout: 15_000 }).toBe(true);
}

/** Grey levels of a canvas, as the person sees them. */
export async function grey(page: Page, id = 'preview'): Promise<number[]> {
  return page.evaluate((cid) => {
    const c = document.getElementById(cid) as HTMLCanvasElement;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const out: number[] = [];
    for (let i = 0; i < d.length; i += 4) out.push(Math.round(0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2]));
    return out;
  }, id);
}

export async function canvasSize(page: Page, id = 'preview'): Promise<{ width: number; height: number }> {
  return page.evaluate((cid) => {
    const c = document.getElementById(cid) as HTMLCanvasElement;
    return { width: c.width, height: c.height };
  }, id);
}

export function changedCount(a: number[], b: number[]): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) n++;
  return n;
}
