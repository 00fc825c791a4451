// <face-warp> on other people's pages: the example page under a strict CSP, hover and
// click starts, interactive drags, the single-file build, and errors that stay local.
// (Past 400 lines: the element's whole public surface, one test per attribute or
// behaviour a host page relies on, with the helpers that open those pages.)
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { expect, test, type Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { morphFixture } from './helpers.ts';

const BUILD = 'http://127.0.0.1:4174';
const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self' blob:";

/** Grey pixels of a widget's canvas (inside its shadow root). */
async function widgetPixels(page: Page, id: string): Promise<number[]> {
  return page.evaluate((wid) => {
    const c = document.getElementById(wid)!.shadowRoot!.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const out: number[] = [];
    for (let i = 0; i < d.length; i += 16) out.push(d[i] + d[i + 1] + d[i + 2]);
    return out;
  }, id);
}

const differs = (a: number[], b: number[]) => a.some((v, i) => v !== b[i]);

function watchConsole(page: Page): string[] {
  const problems: string[] = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  page.on('pageerror', (e) => problems.push(e.message));
  return problems;
}

test('the example page under the strict CSP: both widgets animate, no console errors', async ({ page }) => {
  const problems = watchConsole(page);
  const res = await page.goto(`${BUILD}/embed.html`);
  expect(res!.headers()['content-security-policy']).toBe(CSP);
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['auto:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['hover:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  // The autoplaying widget changes over time.
  const a = await widgetPixels(page, 'auto');
  await page.waitForTimeout(600);
  const b = await widgetPixels(page, 'auto');
  expect(differs(a, b)).toBe(true);
  // The hover widget is still until hovered, then plays.
  const h0 = await widgetPixels(page, 'hover');
  await page.waitForTimeout(400);
  expect(differs(h0, await widgetPixels(page, 'hover'))).toBe(false);
  await page.locator('#hover').hover();
  await expect.poll(async () => differs(h0, await widgetPixels(page, 'hover')), { timeout: 10_000 }).toBe(true);
  expect(await page.evaluate(() => (document.getElementById('hover') as unknown as { playing: boolean }).playing)).toBe(true);
  await page.mouse.move(5, 5);
  await expect.poll(() => page.evaluate(() => (document.getElementById('hover') as unknown as { playing: boolean }).playing)).toBe(false);
  expect(problems).toEqual([]);
});

test('an interactive widget follows a drag', async ({ page }) => {
  await page.goto(`${BUILD}/embed.html`);
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['hover:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  const box = (await page.locator('#hover').boundingBox())!;
  // Anchor 21, the lower lip, sits near (220, 158) of 512 in the expression pose.
  const x = box.x + ((220 + 0.5) / 512) * box.width;
  const y = box.y + ((158 + 0.5) / 512) * box.height;
  await page.mouse.move(x, y);
  await page.evaluate(() => (document.getElementById('hover') as unknown as { pause(): void }).pause());
  const before = await widgetPixels(page, 'hover');
  await page.mouse.down();
  await page.mouse.move(x, y + 20, { steps: 6 });
  await page.mouse.up();
  await expect.poll(async () => differs(before, await widgetPixels(page, 'hover')), { timeout: 10_000 }).toBe(true);
});

test('the single-file build works on its own under the CSP', async ({ page }) => {
  const problems = watchConsole(page);
  const recipe = readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8');
  await page.route(`${BUILD}/single-test.html`, (route) => route.fulfill({
    contentType: 'text/html',
    headers: { 'Content-Security-Policy': CSP },
    body: `<!doctype html><meta charset="utf-8"><link rel="icon" href="/favicon.svg"><title>single</title>
      <script type="module" src="/widget/face-warp.single.js"></script>
      <script type="module" src="/widget/face-warp.single.js"></script>
      <face-warp id="one" src="/samples/astronaut.png" autoplay loop><script type="application/json">${recipe}</script></face-warp>`,
  }));
  await page.goto(`${BUILD}/single-test.html`);
  await expect.poll(() => page.evaluate(() => (document.getElementById('one') as unknown as { frameCount: number }).frameCount), { timeout: 30_000 }).toBe(39);
  const a = await widgetPixels(page, 'one');
  await page.waitForTimeout(600);
  expect(differs(a, await widgetPixels(page, 'one'))).toBe(true);
  // Loading the module twice was harmless; no request for a separate .wasm or worker file.
  const resources = await page.evaluate(() => performance.getEntriesByType('resource').map((r) => r.name));
  expect(resources.filter((r) => r.endsWith('.wasm'))).toEqual([]);
  expect(problems).toEqual([]);
});

test('a bad recipe, a CORS-blocked photo and an SVG each give an error event and a message; the others play on', async ({ page }) => {
  // A real page from the dev server (a page Playwright made up would count as a public
  // site, which Chromium forbids from reaching loopback addresses at all).
  await page.goto(`http://127.0.0.1:5173/@fs${new URL('./pages/widget-errors.html', import.meta.url).pathname}`);
  await expect.poll(() => page.evaluate(() => (window as unknown as { errors: { id: string; code: string }[] }).errors.map((e) => `${e.id}:${e.code}`).sort()), { timeout: 30_000 })
    .toEqual(['badrecipe:BAD_RECIPE', 'cors:CORS_BLOCKED', 'evil:BAD_SRC', 'svg:UNSUPPORTED_FORMAT']);
  for (const id of ['badrecipe', 'cors', 'evil', 'svg']) {
    const text = await page.evaluate((wid) => document.getElementById(wid)!.shadowRoot!.querySelector('[part=message]')!.textContent, id);
    expect(text).toMatch(/could not be shown/);
  }
  const a = await widgetPixels(page, 'good');
  await page.waitForTimeout(600);
  expect(differs(a, await widgetPixels(page, 'good'))).toBe(true);
});

test('the app’s Embed action shows the snippet and exports what it refers to', async ({ page }) => {
  await page.goto('http://127.0.0.1:5173/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByRole('button', { name: 'Embed' }).click();
  const code = page.getByLabel('Embed snippet');
  await expect(code).toHaveValue(/<face-warp src="astronaut.png" recipe="astronaut.recipe.json" autoplay loop><\/face-warp>/);
  const names: string[] = [];
  const files: Record<string, Buffer> = {};
  page.on('download', async (d) => { names.push(d.suggestedFilename()); files[d.suggestedFilename()] = readFileSync((await d.path())!); });
  await page.getByRole('button', { name: 'Download photo and recipe' }).click();
  await expect.poll(() => Object.keys(files).sort(), { timeout: 20_000 }).toEqual(['astronaut.png', 'astronaut.recipe.json']);
  const recipe = JSON.parse(files['astronaut.recipe.json'].toString());
  expect(recipe.image.src).toBe('astronaut.png');
  expect(files['astronaut.png'].readUInt32BE(0)).toBe(0x89504e47);
});

const devPage = (name: string) => `http://127.0.0.1:5173/@fs${new URL(`./pages/${name}`, import.meta.url).pathname}`;

test('properties set before the element is defined are honoured', async ({ page }) => {
  await page.goto(devPage('widget-props.html'));
  await expect.poll(() => page.evaluate(() => (window as unknown as { events: string[] }).events), { timeout: 30_000 }).toEqual(['ready', 'play']);
  expect(await page.evaluate(() => (document.getElementById('w') as unknown as { loop: boolean; src: string }).loop)).toBe(true);
});

test('with reduced motion nothing starts by itself and a play button is offered', async ({ page }) => {
  await page.emulateMedia({ reducedMotion: 'reduce' });
  await page.goto('http://127.0.0.1:5173/embed.html');
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['auto:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  await page.waitForTimeout(300);
  expect(await page.evaluate(() => (document.getElementById('auto') as unknown as { playing: boolean }).playing)).toBe(false);
  const button = page.locator('#auto').getByRole('button', { name: 'Play' });
  await expect(button).toBeVisible();
  await button.click();
  await expect.poll(() => page.evaluate(() => (document.getElementById('auto') as unknown as { playing: boolean }).playing)).toBe(true);
});

test('a recipe over 10 MB is refused while it is read, with an error event and a message', async ({ page }) => {
  const big = `{"format":"facewarp-recipe","version":1,"name":"${'x'.repeat(12 * 1024 * 1024)}"}`;
  await page.route('**/samples/astronaut.recipe.json', (route) => route.fulfill({ status: 200, contentType: 'application/json', body: big }));
  await page.goto(devPage('widget-props.html'));
  await expect.poll(() => page.evaluate(() => (window as unknown as { events: string[] }).events), { timeout: 30_000 }).toEqual(['error:BAD_RECIPE']);
  const text = await page.evaluate(() => document.getElementById('w')!.shadowRoot!.querySelector('[part=message]')!.textContent);
  expect(text).toContain('larger than 10 MB');
});

test('Embed → Download all: the zip’s files work from a nested folder of another site, under the strict CSP', async ({ page }) => {
  const { unzipSync } = await import('fflate');
  await page.goto(`${BUILD}/`);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByRole('button', { name: 'Embed' }).click();
  await expect(page.locator('#embed-dialog')).toContainText('face-warp.worker.js');
  const dl = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download all (zip)' }).click();
  const zip = unzipSync(new Uint8Array(readFileSync((await (await dl).path())!)));
  expect(Object.keys(zip).sort()).toEqual(['astronaut.png', 'astronaut.recipe.json', 'face-warp.js', 'face-warp.worker.js', 'facewarp_core_bg.wasm', 'index.html']);
  await expect(page.locator('#embed-zip-status')).toContainText('unzip it into any folder');

  // Hosted in /host/a/b/ of a site with the strict policy: every file from that folder.
  const types: Record<string, string> = { js: 'text/javascript', wasm: 'application/wasm', png: 'image/png', json: 'application/json', html: 'text/html' };
  const requested: string[] = [];
  await page.route(`${BUILD}/host/**`, (route) => {
    const path = new URL(route.request().url()).pathname;
    requested.push(path);
    const name = path.replace('/host/a/b/', '');
    const body = zip[name];
    if (!body) return route.fulfill({ status: 404, body: 'not here' });
    return route.fulfill({ status: 200, body: Buffer.from(body), headers: { 'content-type': types[name.split('.').pop()!], 'content-security-policy': CSP } });
  });
  const problems = watchConsole(page);
  await page.goto(`${BUILD}/host/a/b/index.html`);
  await expect.poll(() => page.evaluate(() => (document.querySelector('face-warp') as unknown as { frameCount: number } | null)?.frameCount ?? 0), { timeout: 30_000 }).toBeGreaterThan(1);
  const frame = () => page.evaluate(() => {
    const c = document.querySelector('face-warp')!.shadowRoot!.querySelector('canvas')!;
    return Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 64 === 0));
  });
  const a = await frame();
  await expect.poll(async () => differs(a, await frame()), { timeout: 10_000 }).toBe(true);
  expect(requested.every((p) => p.startsWith('/host/a/b/'))).toBe(true);
  expect(requested).toContain('/host/a/b/face-warp.worker.js');
  expect(problems).toEqual([]);
  // Where the widget runs, the page's fallback inside the element (the photo) does not show.
  await expect(page.locator('face-warp img')).toBeHidden();

  // Opened from disk (file://), where browsers run no module scripts: the still photo, not
  // a blank page.
  const dir = mkdtempSync(join(tmpdir(), 'facewarp-zip-'));
  for (const [name, body] of Object.entries(zip)) writeFileSync(join(dir, name), body);
  await page.goto(pathToFileURL(join(dir, 'index.html')).href);
  await expect(page.locator('face-warp img')).toBeVisible();
  await expect.poll(() => page.locator('face-warp img').evaluate((i: HTMLImageElement) => i.naturalWidth)).toBe(512);
});

test('an interactive widget shows the points a visitor can drag when hovered (none when not)', async ({ page }) => {
  await page.goto(`${BUILD}/embed.html`);
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['hover:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  const shown = () => page.evaluate(() => {
    const h = document.getElementById('hover')!.shadowRoot!.querySelector<HTMLElement>('[part=handles]')!;
    return { opacity: Number(getComputedStyle(h).opacity), dots: [...h.children].map((d) => [parseFloat((d as HTMLElement).style.left), parseFloat((d as HTMLElement).style.top)]) };
  });
  await page.mouse.move(5, 5);
  await expect.poll(async () => (await shown()).opacity).toBe(0);
  await page.locator('#hover').hover();
  await expect.poll(async () => (await shown()).opacity).toBe(1);
  const { dots } = await shown();
  // The sample moves 21 of its 37 anchors: each dot sits on one of them as the recipe's
  // last pose puts it, no dot covers another (at 420 px wide, 10 px dots and their rims:
  // centres 16 px apart or more), and every moving anchor has a dot on it or beside it.
  const recipe = JSON.parse(await page.locator('#hover script[type="application/json"]').textContent() ?? '');
  const pose: Array<[number, number]> = recipe.keyframes[1].positions;
  const moving = pose.map((p, i) => i).filter((i) => Math.hypot(pose[i][0] - recipe.anchors[i].x, pose[i][1] - recipe.anchors[i].y) >= 0.25);
  expect(moving.length).toBe(21);
  const width = await page.locator('#hover').evaluate((w) => w.getBoundingClientRect().width);
  const px = ([l, t]: number[]) => [(l / 100) * width, (t / 100) * width];
  const at = (i: number) => [((pose[i][0] + 0.5) / 512) * width, ((pose[i][1] + 0.5) / 512) * width];
  for (const d of dots) expect(moving.some((i) => Math.hypot(at(i)[0] - px(d)[0], at(i)[1] - px(d)[1]) < 0.5)).toBe(true);
  for (const a of dots) for (const b of dots) if (a !== b) expect(Math.hypot(px(a)[0] - px(b)[0], px(a)[1] - px(b)[1])).toBeGreaterThanOrEqual(16 - 0.5);
  for (const i of moving) expect(dots.some((d) => Math.hypot(at(i)[0] - px(d)[0], at(i)[1] - px(d)[1]) < 16)).toBe(true);
  // The mouth's corners and the lower lip's centre are among them at this size.
  for (const i of [14, 18, 20]) expect(dots.some((d) => Math.hypot(at(i)[0] - px(d)[0], at(i)[1] - px(d)[1]) < 0.5)).toBe(true);
  expect(dots.length).toBeLessThan(21);
  // The auto-playing widget is not interactive: no points.
  expect(await page.evaluate(() => document.getElementById('auto')!.shadowRoot!.querySelector<HTMLElement>('[part=handles]')!.hidden)).toBe(true);
});

test('pressing and holding a widget shows the original photo until released', async ({ page }) => {
  await page.goto(`${BUILD}/embed.html`);
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['auto:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  const photo = await page.evaluate(async () => {
    const bmp = await createImageBitmap(await (await fetch('/samples/astronaut.png')).blob());
    const c = new OffscreenCanvas(bmp.width, bmp.height);
    c.getContext('2d')!.drawImage(bmp, 0, 0);
    return Array.from(c.getContext('2d')!.getImageData(0, 0, bmp.width, bmp.height).data.filter((_, i) => i % 64 === 0));
  });
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById('auto')!.shadowRoot!.querySelector('canvas')!;
    return Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 64 === 0));
  });
  const box = (await page.locator('#auto').boundingBox())!;
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.waitForTimeout(900);
  const held = await pixels();
  expect(held.filter((v, i) => Math.abs(v - photo[i]) > 2).length).toBe(0);
  await expect(page.locator('#auto')).toHaveAttribute('comparing', '');
  await page.mouse.up();
  await expect(page.locator('#auto')).not.toHaveAttribute('comparing', '');
  // Playing again: the frames move on from the photo.
  await expect.poll(async () => differs(held, await pixels()), { timeout: 10_000 }).toBe(true);
});

test('the filter attribute: bicubic by default, bilinear or lanczos3 on request; a bad one is an error event', async ({ page }) => {
  await page.route(`${BUILD}/filter-test.html`, (route) => route.fulfill({
    contentType: 'text/html',
    headers: { 'Content-Security-Policy': CSP },
    body: `<!doctype html><meta charset="utf-8"><link rel="icon" href="/favicon.svg"><title>filters</title>
      <script type="module" src="/widget/face-warp.js"></script>
      ${['none', 'bicubic', 'bilinear', 'lanczos3', 'soft!'].map((f) => `<face-warp id="${f.replace('!', '')}" src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json"${f === 'none' ? '' : ` filter="${f}"`} style="width:256px"></face-warp>`).join('')}`,
  }));
  // The page's CSP allows no inline script: the listener comes from here, before it loads.
  await page.addInitScript(() => {
    (window as unknown as { errors: Record<string, string> }).errors = {};
    document.addEventListener('error', (e) => {
      const el = e.target as HTMLElement;
      if (el.localName === 'face-warp') (window as unknown as { errors: Record<string, string> }).errors[el.id] = (e as unknown as CustomEvent).detail.code;
    }, true);
  });
  await page.goto(`${BUILD}/filter-test.html`);
  const still = async (id: string) => {
    await expect.poll(() => page.evaluate((i) => (document.getElementById(i) as unknown as { frameCount: number }).frameCount, id), { timeout: 30_000 }).toBe(39);
    await page.evaluate((i) => { (document.getElementById(i) as unknown as { currentFrame: number }).currentFrame = 19; }, id);
    await expect.poll(() => page.evaluate((i) => (document.getElementById(i) as unknown as { currentFrame: number }).currentFrame, id)).toBe(19);
    await page.waitForTimeout(500);
    return widgetPixels(page, id);
  };
  const [none, bicubic, bilinear, lanczos] = [await still('none'), await still('bicubic'), await still('bilinear'), await still('lanczos3')];
  expect(differs(none, bicubic)).toBe(false);
  expect(differs(bicubic, bilinear)).toBe(true);
  expect(differs(bicubic, lanczos)).toBe(true);
  await expect.poll(() => page.evaluate(() => (window as unknown as { errors: Record<string, string> }).errors.soft)).toBe('BAD_FILTER');
  expect(await page.evaluate(() => document.getElementById('soft')!.shadowRoot!.querySelector('[part=message]')!.textContent)).toMatch(/could not be shown/);
});

test('a morph recipe: the second photo beside the recipe (or src2), first frame photo A, last photo B; none is an error', async ({ page }) => {
  const { W, A, a, b: photoB, B, recipe } = morphFixture();
  const files: Record<string, [Buffer | string, string]> = {
    '/site/x/page.html': [`<!doctype html><meta charset="utf-8"><link rel="icon" href="/favicon.svg"><title>morph</title>
      <script type="module" src="/widget/face-warp.js"></script>
      <face-warp id="beside" src="a.png" recipe="recipes/morph.recipe.json" style="width:256px"></face-warp>
      <face-warp id="attr" src="a.png" src2="photos/b.png" recipe="recipes/unnamed.recipe.json" style="width:256px"></face-warp>
      <face-warp id="none" src="a.png" recipe="recipes/unnamed.recipe.json" style="width:256px"></face-warp>`, 'text/html'],
    '/site/x/a.png': [a, 'image/png'],
    '/site/x/photos/b.png': [photoB, 'image/png'],
    '/site/x/recipes/morph.recipe.json': [recipe('../photos/b.png'), 'application/json'],
    '/site/x/recipes/unnamed.recipe.json': [recipe(), 'application/json'],
  };
  await page.route(`${BUILD}/site/**`, (route) => {
    const f = files[new URL(route.request().url()).pathname];
    return f ? route.fulfill({ status: 200, body: f[0], headers: { 'content-type': f[1], 'content-security-policy': CSP } }) : route.fulfill({ status: 404, body: 'not here' });
  });
  await page.addInitScript(() => {
    (window as unknown as { errors: Record<string, string> }).errors = {};
    document.addEventListener('error', (e) => {
      const el = e.target as HTMLElement;
      if (el.localName === 'face-warp') (window as unknown as { errors: Record<string, string> }).errors[el.id] = `${(e as unknown as CustomEvent).detail.code}: ${(e as unknown as CustomEvent).detail.message}`;
    }, true);
  });
  await page.goto(`${BUILD}/site/x/page.html`);
  const greyOf = (img: { data: Uint8Array | Buffer }, i: number) => img.data[4 * i] + img.data[4 * i + 1] + img.data[4 * i + 2];
  const frameDiff = async (id: string, k: number, img: { data: Uint8Array | Buffer }) => {
    await expect.poll(() => page.evaluate((i) => (document.getElementById(i) as unknown as { frameCount: number }).frameCount, id), { timeout: 30_000 }).toBe(5);
    await page.evaluate(([i, f]) => { (document.getElementById(i as string) as unknown as { currentFrame: number }).currentFrame = f as number; }, [id, k]);
    await page.waitForTimeout(400);
    const px = await page.evaluate((i) => {
      const c = document.getElementById(i)!.shadowRoot!.querySelector('canvas')!;
      return Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data);
    }, id);
    let s = 0;
    for (let i = 0; i < W * W; i++) s += Math.abs(px[4 * i] + px[4 * i + 1] + px[4 * i + 2] - greyOf(img, i));
    return s / (W * W);
  };
  for (const id of ['beside', 'attr']) {
    expect(await frameDiff(id, 0, A), `${id} first frame`).toBeLessThan(1);
    expect(await frameDiff(id, 4, B), `${id} last frame`).toBeLessThan(1);
    expect(await frameDiff(id, 2, A), `${id} middle frame`).toBeGreaterThan(20);
  }
  await expect.poll(() => page.evaluate(() => (window as unknown as { errors: Record<string, string> }).errors.none)).toMatch(/^NO_SECOND_PHOTO: .*src2/);
  expect(await page.evaluate(() => Object.keys((window as unknown as { errors: Record<string, string> }).errors))).toEqual(['none']);
});

test('the photo shows as the poster before the first frame; alt names it; the controls take the host page’s colours', async ({ page }) => {
  await page.route(`${BUILD}/poster-test.html`, (route) => route.fulfill({
    contentType: 'text/html',
    headers: { 'Content-Security-Policy': CSP },
    body: `<!doctype html><meta charset="utf-8"><link rel="icon" href="/favicon.svg"><title>poster</title><link rel="stylesheet" href="/poster-test.css">
      <script type="module" src="/widget/face-warp.js"></script>
      <face-warp id="named" alt="Eileen smiling" controls src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" style="width:256px"></face-warp>
      <face-warp id="plain" src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" style="width:256px"></face-warp>`,
  }));
  await page.route(`${BUILD}/poster-test.css`, (route) => route.fulfill({ contentType: 'text/css', body: 'face-warp { --face-warp-button-bg: rgb(200, 30, 40); --face-warp-button-fg: rgb(255, 255, 255); }' }));
  // The engine takes 2 s to arrive: the photo is there meanwhile.
  await page.route('**/widget/facewarp_core_bg.wasm', async (route) => {
    await new Promise((r) => setTimeout(r, 2000));
    await route.continue();
  });
  await page.goto(`${BUILD}/poster-test.html`);
  const sample = PNG.sync.read(readFileSync(new URL('../../public/samples/astronaut.png', import.meta.url)));
  const want = Array.from(sample.data.filter((_, i) => i % 4000 === 0));
  // Within 1.5 s the canvas holds the photo at its size (it takes the photo's place first,
  // blank for the moment the photo decodes), and still no frame from the engine.
  const state = () => page.evaluate(() => {
    const el = document.getElementById('plain') as unknown as { frameCount: number; shadowRoot: ShadowRoot };
    const c = el.shadowRoot.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    return { frames: el.frameCount, width: c.width, px: Array.from(d.filter((_, i) => i % 4000 === 0)) };
  });
  await expect.poll(async () => { const s = await state(); return s.width === sample.width && s.px.every((v, i) => v === want[i]); }, { timeout: 1500 }).toBe(true);
  expect((await state()).frames).toBe(0);
  // Once ready: the accessible names.
  await expect.poll(() => page.evaluate(() => (document.getElementById('plain') as unknown as { frameCount: number }).frameCount), { timeout: 30_000 }).toBeGreaterThan(1);
  const label = (id: string) => page.evaluate((i) => document.getElementById(i)!.shadowRoot!.querySelector('canvas')!.getAttribute('aria-label'), id);
  expect(await label('named')).toBe('Eileen smiling');
  const recipeName = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8')).name;
  expect(await label('plain')).toBe(`Animation: ${recipeName}`);
  await page.evaluate(() => document.getElementById('named')!.setAttribute('alt', 'Eileen, surprised'));
  expect(await label('named')).toBe('Eileen, surprised');
  // The controls' colours from the host page's custom properties.
  const colours = await page.evaluate(() => {
    const b = document.getElementById('named')!.shadowRoot!.querySelector('[part=play-button]')!;
    const s = getComputedStyle(b);
    return [s.backgroundColor, s.color];
  });
  expect(colours).toEqual(['rgb(200, 30, 40)', 'rgb(255, 255, 255)']);
});

test('a widget with a big photo decodes it off the host page’s thread: no task over 100 ms there', async ({ page }) => {
  // The group photo scaled up to 3900² (15 Mpix, a square: the sample's recipe is scaled to
  // it). Decoded on the host page it made a task of 116 ms there; in the worker, none.
  const group = PNG.sync.read(readFileSync(new URL('../fixtures/solvay1927.png', import.meta.url)));
  const side = 3900;
  const png = new PNG({ width: side, height: side });
  for (let y = 0; y < side; y++) {
    const sy = Math.floor((y * group.height) / side);
    for (let x = 0; x < side; x++) group.data.copy(png.data, (y * side + x) * 4, (sy * group.width + Math.floor((x * group.width) / side)) * 4, (sy * group.width + Math.floor((x * group.width) / side)) * 4 + 4);
  }
  const big = PNG.sync.write(png);
  await page.route(`${BUILD}/big-photo.png`, (route) => route.fulfill({ contentType: 'image/png', body: big }));
  await page.route(`${BUILD}/big-test.html`, (route) => route.fulfill({
    contentType: 'text/html',
    headers: { 'Content-Security-Policy': CSP },
    body: `<!doctype html><meta charset="utf-8"><link rel="icon" href="/favicon.svg"><title>big photo</title>
      <script type="module" src="/widget/face-warp.js"></script>
      <face-warp id="big" src="/big-photo.png" recipe="/samples/astronaut.recipe.json" style="width:256px"></face-warp>`,
  }));
  await page.addInitScript(() => {
    const w = window as unknown as { longTasks: number[] };
    w.longTasks = [];
    new PerformanceObserver((list) => { for (const e of list.getEntries()) w.longTasks.push(e.duration); }).observe({ type: 'longtask', buffered: true });
  });
  await page.goto(`${BUILD}/big-test.html`);
  await expect.poll(() => page.evaluate(() => (document.getElementById('big') as unknown as { frameCount: number }).frameCount), { timeout: 30_000 }).toBe(39);
  // Decoded to the widget's 1024 px.
  expect(await page.evaluate(() => document.getElementById('big')!.shadowRoot!.querySelector('canvas')!.width)).toBe(1024);
  await page.waitForTimeout(300);
  const longest = await page.evaluate(() => Math.max(0, ...(window as unknown as { longTasks: number[] }).longTasks));
  expect(longest).toBeLessThan(100);
});
