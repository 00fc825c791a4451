// The built app served from a folder deep inside another site (not its root), under the
// strict CSP: every file it asks for comes from that folder, and it opens on the sample
// and animates. (Service workers are blocked here: the test serves the folder itself.)
import { existsSync, readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';

const BUILD = 'http://127.0.0.1:4174';
const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self' blob:";
const dist = new URL('../../dist/', import.meta.url);
const TYPES: Record<string, string> = { js: 'text/javascript', mjs: 'text/javascript', wasm: 'application/wasm', png: 'image/png', json: 'application/json', html: 'text/html', css: 'text/css', svg: 'image/svg+xml', webmanifest: 'application/manifest+json', bin: 'application/octet-stream' };

test.use({ serviceWorkers: 'block' });

test('the built app works from a folder deep in a site: every request stays in that folder', async ({ page }) => {
  const requested: string[] = [];
  await page.route(`${BUILD}/**`, (route) => {
    const path = new URL(route.request().url()).pathname;
    requested.push(path);
    if (!path.startsWith('/deep/site/app/')) return route.fulfill({ status: 404, body: 'not this site' });
    const rel = path.slice('/deep/site/app/'.length) || 'index.html';
    const file = new URL(rel, dist);
    if (!existsSync(file)) return route.fulfill({ status: 404, body: 'no such file' });
    return route.fulfill({ status: 200, body: readFileSync(file), headers: { 'content-type': TYPES[rel.split('.').pop()!] ?? 'application/octet-stream', 'content-security-policy': CSP } });
  });
  await page.goto(`${BUILD}/deep/site/app/`);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.locator('#status')).toContainText('astronaut.png: 512×512');
  const frame = () => page.evaluate(() => {
    const c = document.getElementById('preview') as HTMLCanvasElement;
    return Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 997 === 0));
  });
  const a = await frame();
  await expect.poll(async () => (await frame()).some((v, i) => v !== a[i]), { timeout: 10_000 }).toBe(true);
  expect(requested.filter((p) => !p.startsWith('/deep/site/app/'))).toEqual([]);
  expect(requested).toContain('/deep/site/app/samples/astronaut.recipe.json');
  expect(requested.some((p) => /^\/deep\/site\/app\/assets\/.*\.wasm$/.test(p))).toBe(true);
});
