// Privacy: every flow, end to end on the built app (under its strict CSP), with every
// request logged; none may leave the page's origin. Then what the browser stores.
import { expect, test } from '@playwright/test';

const BUILD = 'http://127.0.0.1:4174';
const fixture = (name: string) => new URL(`../fixtures/${name}`, import.meta.url).pathname;

test('upload, edit, Find face, expressions, every export and the widget: no request leaves the origin', async ({ page }) => {
  const urls: string[] = [];
  page.on('request', (r) => urls.push(r.url()));
  await page.goto(`${BUILD}/`);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByRole('button', { name: 'Pause' }).click();
  // A new photo: Find face runs by itself.
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  await expect(page.locator('#status')).toContainText('astronaut.png');
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await page.getByLabel('Expression').selectOption('happy');
  // Edit by keyboard.
  await page.getByRole('button', { name: 'Anchor 1', exact: true }).focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('ArrowUp');
  await page.getByLabel('Export size').selectOption({ index: 0 });
  for (const name of ['Download GIF', 'Download PNG frames', 'Download sprite sheet', 'Export recipe']) {
    const download = page.waitForEvent('download', { timeout: 90_000 });
    await page.getByRole('button', { name }).click();
    await download;
  }
  await page.getByRole('button', { name: 'Embed' }).click();
  await expect(page.getByRole('dialog')).toBeVisible();
  await page.getByRole('button', { name: 'Close' }).click();
  // The widget on the example page.
  await page.goto(`${BUILD}/embed.html`);
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['auto:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  const away = urls.filter((u) => !u.startsWith(`${BUILD}/`) && !u.startsWith('data:') && !u.startsWith('blob:'));
  expect(away).toEqual([]);
  expect(urls.length).toBeGreaterThan(10);
});
