// The built app with no network: after one visit its service worker has this version's
// files, so a reload offline opens the saved project, edits, plays and exports a GIF; the
// face model, cached the first time Find face loads it, finds a face offline too.
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';

const BUILD = 'http://127.0.0.1:4174';
const fixture = (name: string) => new URL(`../fixtures/${name}`, import.meta.url).pathname;

test('offline after one visit: opens the saved project, edits, plays, exports a GIF, finds a face', async ({ page, context }) => {
  test.setTimeout(120_000);
  const failed: string[] = [];
  page.on('requestfailed', (r) => failed.push(r.url()));
  await page.goto(`${BUILD}/`);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  // The manifest is there, with its icons.
  const manifest = await page.evaluate(async () => {
    const href = document.querySelector<HTMLLinkElement>('link[rel=manifest]')!.href;
    return (await fetch(href)).json();
  });
  expect(manifest.name).toBe('facewarp');
  expect(manifest.icons.map((i: { sizes: string }) => i.sizes)).toEqual(expect.arrayContaining(['192x192', '512x512']));
  // The service worker installs this version and takes control.
  await expect.poll(() => page.evaluate(() => navigator.serviceWorker.controller !== null), { timeout: 30_000 }).toBe(true);
  // One online use of Find face (the model is cached as it loads).
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await page.waitForTimeout(800); // the autosave
  const anchors = await page.locator('#anchor-count').textContent();

  await context.setOffline(true);
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  // The project as it was saved.
  await expect(page.locator('#anchor-count')).toHaveText(anchors!);
  // Edit: an expression chip; it plays.
  await page.locator('.chip[data-expression="happy"]').click({ timeout: 30_000 });
  await expect(page.getByRole('button', { name: 'Pause' })).toBeVisible();
  // Export a GIF (its code loads on demand, from the cache).
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await page.getByRole('button', { name: 'Download GIF' }).click();
  const gif = readFileSync((await (await download).path())!);
  expect(gif.toString('latin1', 0, 6)).toBe('GIF89a');
  // Find face again, offline: the model comes from the cache.
  await page.getByRole('button', { name: 'Find face' }).click();
  await page.getByRole('button', { name: 'Replace anchors' }).click({ timeout: 60_000 });
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await context.setOffline(false);
});
