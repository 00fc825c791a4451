// <face-warp> loaded from another site than the page's (a CDN, a static host): the page on
// one origin, the widget's files on another (both served by the test, from the production
// build). A worker cannot be started from another origin's URL; the widget
// starts it through a blob: URL of the page, and says what to allow where the page's policy
// forbids that.
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { expect, test, type Frame, type Page } from '@playwright/test';

const BUILD = 'http://127.0.0.1:4174';
const TYPES: Record<string, string> = { js: 'text/javascript', wasm: 'application/wasm', png: 'image/png', json: 'application/json' };

/** Two sites on ports of their own (two origins): the host page at `/blog/2026/` under the
 * policy `?csp=` names (with `?wasm=`, its wasm-url attribute; `CDN/` stands for the CDN's
 * folder), answering every other path with that page too, and a CDN serving the widget's files, photo and recipe from the build
 * under `/npm/facewarp@1/dist/widget/` with CORS headers, as CDNs send (under `as-html/`,
 * the same files sent as web pages). (Real servers: a
 * worker's own requests pass by Playwright's routes.) `asked`: the file names the CDN was
 * asked for. */
const cdnPath = '/npm/facewarp@1/dist/widget/';
let site: Server, cdn: Server, SITE: string, CDN: string;
const asked: string[] = [];
const CSPS: Record<string, string> = {
  blob: "default-src 'self'; script-src 'self' CDN 'wasm-unsafe-eval'; img-src CDN; connect-src 'self' CDN; worker-src blob: CDN",
  noblob: "default-src 'self'; script-src 'self' CDN 'wasm-unsafe-eval'; img-src CDN; connect-src CDN; worker-src 'self' CDN",
};

function listen(s: Server): Promise<string> {
  return new Promise((ok) => s.listen(0, '127.0.0.1', () => ok(`http://127.0.0.1:${(s.address() as AddressInfo).port}`)));
}

test.beforeAll(async () => {
  cdn = createServer(async (req, res) => {
    const path = new URL(req.url!, 'http://x').pathname.slice(cdnPath.length);
    // `as-html/…`: the file sent as a web page (a misconfigured host).
    const name = path.replace(/^as-html\//, '');
    asked.push(name);
    const from = await fetch(name.startsWith('astronaut') ? `${BUILD}/samples/${name}` : `${BUILD}/widget/${name}`);
    // (The build's server answers a missing file with its app page.)
    const there = from.ok && !(from.headers.get('content-type') ?? '').startsWith('text/html');
    const type = path !== name ? 'text/html' : TYPES[name.split('.').pop()!] ?? 'text/plain';
    res.writeHead(there ? 200 : 404, { 'content-type': type, 'access-control-allow-origin': '*' });
    res.end(Buffer.from(await from.arrayBuffer()));
  });
  CDN = (await listen(cdn)) + cdnPath;
  const origin = new URL(CDN).origin;
  site = createServer((req, res) => {
    const url = new URL(req.url!, 'http://x');
    const q = url.searchParams;
    // A page framing a sandboxed iframe without allow-same-origin (an opaque origin, as
    // site builders' embed blocks and previews give), and the page inside it: the widget of
    // the build `?build=` names (face-warp.js or face-warp.single.js) from the CDN.
    if (url.pathname.endsWith('/sandboxed.html')) {
      res.writeHead(200, { 'content-type': 'text/html' });
      res.end(`<!doctype html><meta charset="utf-8"><title>an embed block</title><iframe sandbox="allow-scripts" src="frame.html?build=${q.get('build')}" width="400" height="400"></iframe>`);
      return;
    }
    if (url.pathname.endsWith('/frame.html')) {
      res.writeHead(200, { 'content-type': 'text/html' });
      res.end(`<!doctype html><meta charset="utf-8"><script type="module" src="${CDN}${q.get('build')}"></script>
<face-warp id="w" src="${CDN}astronaut.png" recipe="${CDN}astronaut.recipe.json" autoplay loop></face-warp>`);
      return;
    }
    const csp = CSPS[q.get('csp') ?? 'blob'].replaceAll('CDN', origin);
    const wasm = q.get('wasm') ? ` wasm-url="${q.get('wasm')!.replace('CDN/', CDN)}"` : '';
    res.writeHead(200, { 'content-type': 'text/html', 'content-security-policy': csp });
    res.end(`<!doctype html><meta charset="utf-8"><title>a post</title>
<script type="module" src="${CDN}face-warp.js"></script>
<p>A blog post with an animation from a CDN.</p>
<face-warp id="w" src="${CDN}astronaut.png" recipe="${CDN}astronaut.recipe.json"${wasm} autoplay loop></face-warp>`);
  });
  SITE = (await listen(site)) + '/blog/2026/';
});

test.afterAll(() => {
  site?.close();
  cdn?.close();
});

/** The widget `#w` in `where` (the page, or a frame of it) has its frames, draws a canvas
 * that is not blank, and moves. */
async function expectPlaying(where: Page | Frame): Promise<void> {
  await expect.poll(() => where.evaluate(() => (document.getElementById('w') as unknown as { frameCount: number }).frameCount), { timeout: 30_000 }).toBeGreaterThan(1);
  const frame = () => where.evaluate(() => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    return Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 64 === 0));
  });
  const a = await frame();
  // Not a blank canvas, and it moves.
  expect(a.some((v) => v > 0 && v < 255)).toBe(true);
  await expect.poll(async () => (await frame()).some((v, i) => v !== a[i]), { timeout: 10_000 }).toBe(true);
}

test('loaded from a CDN on another origin, the widget plays: its worker starts through a blob: URL and its files come from the CDN', async ({ page }) => {
  const problems: string[] = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  page.on('pageerror', (e) => problems.push(e.message));
  asked.length = 0;
  await page.goto(`${SITE}index.html?csp=blob`);
  await expectPlaying(page);
  expect(asked).toEqual(expect.arrayContaining(['face-warp.js', 'face-warp.worker.js', 'facewarp_core_bg.wasm', 'astronaut.png', 'astronaut.recipe.json']));
  await expect(page.locator('#w').locator('[part=message]')).toBeHidden();
  expect(problems).toEqual([]);
});

test('loaded from another origin on a page whose policy forbids blob: workers, the widget says so, with its code', async ({ page }) => {
  await page.addInitScript(() => {
    (window as unknown as { codes: string[] }).codes = [];
    addEventListener('error', (e) => { const d = (e as unknown as CustomEvent<{ code: string }>).detail; if (d) (window as unknown as { codes: string[] }).codes.push(d.code); }, true);
  });
  await page.goto(`${SITE}index.html?csp=noblob`);
  await expect.poll(() => page.evaluate(() => (window as unknown as { codes: string[] }).codes), { timeout: 30_000 }).toEqual(['WORKER_FAILED']);
  const message = page.locator('#w').locator('[part=message]');
  await expect(message).toBeVisible();
  await expect(message).toContainText(`worker-src blob: ${new URL(CDN).origin}`);
  await expect(message).toContainText(new URL(CDN).origin);
});

test('a .wasm that is not where it is looked for is said as such, not as the engine’s bytes: a 404, a web page in its place', async ({ page }) => {
  for (const [wasm, said] of [
    ['CDN/gone/facewarp_core_bg.wasm', 'answered HTTP 404: the .wasm is not there'],
    ['/blog/2026/facewarp_core_bg.wasm', 'answered with a web page, not the .wasm'],
    // Bytes that are not WebAssembly, sent as if they were.
    ['CDN/astronaut.png', 'does not start as WebAssembly does'],
  ]) {
    await page.goto(`${SITE}index.html?csp=blob&wasm=${encodeURIComponent(wasm)}`);
    const message = page.locator('#w').locator('[part=message]');
    await expect(message).toBeVisible({ timeout: 30_000 });
    await expect(message).toContainText('the warp engine (WebAssembly) could not be loaded');
    await expect(message).toContainText(said);
    await expect(message).not.toContainText('magic word');
  }
});

test('the .wasm sent as a web page by a misconfigured host still loads: its bytes are WebAssembly\'s', async ({ page }) => {
  await page.goto(`${SITE}index.html?csp=blob&wasm=${encodeURIComponent('CDN/as-html/facewarp_core_bg.wasm')}`);
  await expect.poll(() => page.evaluate(() => (document.getElementById('w') as unknown as { frameCount: number }).frameCount), { timeout: 30_000 }).toBeGreaterThan(1);
  await expect(page.locator('#w').locator('[part=message]')).toBeHidden();
});

// In a frame whose origin is opaque, a module worker cannot start from a blob: URL (nor
// from the CDN's URL): the widget starts a classic one that imports the worker's module.
// Both builds had failed there with WORKER_FAILED and drawn nothing.
for (const build of ['face-warp.js', 'face-warp.single.js']) {
  test(`in a sandboxed iframe without allow-same-origin (an opaque origin), the widget (${build}) from a CDN plays`, async ({ page }) => {
    const problems: string[] = [];
    page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
    page.on('pageerror', (e) => problems.push(e.message));
    await page.goto(`${SITE}sandboxed.html?build=${build}`);
    const frame = page.frameLocator('iframe');
    const inner = page.frames().find((f) => f !== page.mainFrame())!;
    expect(await inner.evaluate(() => self.origin)).toBe('null');
    await expectPlaying(inner);
    await expect(frame.locator('#w').locator('[part=message]')).toBeHidden();
    expect(problems).toEqual([]);
  });
}
