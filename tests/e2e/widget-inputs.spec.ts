// What a <face-warp> is given, and when: a page that makes the widget from script and sets
// its photo and recipe a moment later (or once it has made a blob: URL), a page whose parser
// has not reached the inline recipe when the element is defined (an `async` script, a page
// that streams), a widget given only a recipe (its photo the one the recipe names, beside
// it). Missing is waited for, without an error; given and wrong is an error, with its code.
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { expect, test, type Page } from '@playwright/test';
import { sampleRecipeFor } from './helpers.ts';

const BUILD = 'http://127.0.0.1:4174';
const SCRIPT = '<script type="module" src="/widget/face-warp.js"></script>';

/** Records every widget's ready and error events (`id:type:code`). */
async function recordEvents(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const w = window as unknown as { events: string[] };
    w.events = [];
    for (const t of ['ready', 'error']) document.addEventListener(t, (e) => {
      const el = e.target as Element;
      if (el.localName === 'face-warp') w.events.push(`${el.id}:${t}${t === 'error' ? `:${(e as CustomEvent).detail.code}` : ''}`);
    }, true);
  });
}

async function open(page: Page, path: string, body: string): Promise<void> {
  await page.route(`${BUILD}${path}`, (route) => route.fulfill({ contentType: 'text/html', body: `<!doctype html><meta charset="utf-8"><title>inputs</title>${SCRIPT}${body}` }));
  await recordEvents(page);
  await page.goto(`${BUILD}${path}`);
}

const events = (page: Page) => page.evaluate(() => (window as unknown as { events: string[] }).events);
const frames = (page: Page, id: string) => page.evaluate((i) => (document.getElementById(i) as unknown as { frameCount: number }).frameCount, id);

/** A hash of what widget `id` shows now (its canvas's pixels), and whether any pixel is
 * not transparent. */
const shows = (page: Page, id: string) => page.evaluate((i) => {
  const c = document.getElementById(i)!.shadowRoot!.querySelector('canvas')!;
  const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
  let h = 0;
  let opaque = 0;
  for (let k = 0; k < d.length; k++) {
    h = (h * 31 + d[k]) | 0;
    if (k % 4 === 3 && d[k] > 0) opaque++;
  }
  return { hash: h, opaque, size: [c.width, c.height] };
}, id);

test('a widget made by script, given its photo and recipe a moment later, waits without an error and then plays; so does one whose photo comes as a blob: URL', async ({ page }) => {
  await open(page, '/inputs-later.html', `<div id="place"></div><face-warp id="blob" recipe="/samples/astronaut.recipe.json" autoplay loop style="width:200px"></face-warp>
<script type="module">
  const el = document.createElement('face-warp');
  el.id = 'made';
  el.style.width = '200px';
  document.getElementById('place').append(el);
  setTimeout(() => { el.setAttribute('src', '/samples/astronaut.png'); el.recipe = '/samples/astronaut.recipe.json'; el.autoplay = true; }, 600);
  const file = await (await fetch('/samples/astronaut.png')).blob();
  setTimeout(() => document.getElementById('blob').setAttribute('src', URL.createObjectURL(file)), 600);
</script>`);
  await page.waitForTimeout(400);
  // Waiting: no message, no error.
  expect(await page.locator('#made').evaluate((w) => w.shadowRoot!.querySelector<HTMLElement>('[part=message]')!.hidden)).toBe(true);
  await expect.poll(() => frames(page, 'made'), { timeout: 30_000 }).toBe(39);
  await expect.poll(() => frames(page, 'blob'), { timeout: 30_000 }).toBe(39);
  expect((await events(page)).filter((e) => e.includes(':error'))).toEqual([]);
  expect((await shows(page, 'made')).opaque).toBe(200 * 200);
  await expect(page.locator('#made').locator('[part=message]')).toBeHidden();
});

test('an inline recipe the page adds to a widget later is read then', async ({ page }) => {
  await open(page, '/inputs-inline.html', `<face-warp id="w" src="/samples/astronaut.png" autoplay loop style="width:200px"></face-warp>
<script type="module">
  const text = await (await fetch('/samples/astronaut.recipe.json')).text();
  setTimeout(() => {
    const s = document.createElement('script');
    s.type = 'application/json';
    s.textContent = text;
    document.getElementById('w').append(s);
  }, 500);
</script>`);
  await expect.poll(() => frames(page, 'w'), { timeout: 30_000 }).toBe(39);
  expect(await events(page)).toEqual(['w:ready']);
});

test.describe('a page still being parsed when the element is defined', () => {
  let server: Server;
  let origin = '';
  test.beforeAll(async () => {
    const recipe = await (await fetch(`${BUILD}/samples/astronaut.recipe.json`)).text();
    server = createServer(async (req, res) => {
      const path = (req.url ?? '/').split('?')[0];
      if (path === '/streamed.html' || path === '/streamed-bad.html') {
        // The widget's script is async (run as soon as it comes, the page not yet parsed);
        // the second widget's inline recipe comes in two parts, 1.5 s apart, after its tag.
        const json = path === '/streamed.html' ? recipe : recipe.slice(0, -20);
        res.writeHead(200, { 'content-type': 'text/html' });
        res.write(`<!doctype html><meta charset="utf-8"><script type="module" async src="/widget/face-warp.js"></script><face-warp id="first" src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" style="width:200px"></face-warp>${' '.repeat(4096)}`);
        await new Promise((r) => setTimeout(r, 1500));
        res.write(`<face-warp id="streamed" src="/samples/astronaut.png" style="width:200px"><script type="application/json">${json.slice(0, 900)}`);
        await new Promise((r) => setTimeout(r, 1500));
        res.write(json.slice(900));
        // White space after the whole recipe, a moment later: no second load.
        await new Promise((r) => setTimeout(r, 700));
        res.end('\n    </script></face-warp>');
        return;
      }
      // Everything else from the build.
      const r = await fetch(`${BUILD}${req.url}`);
      res.writeHead(r.status, { 'content-type': r.headers.get('content-type') ?? 'application/octet-stream' });
      res.end(Buffer.from(await r.arrayBuffer()));
    });
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', r));
    origin = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
  });
  test.afterAll(() => new Promise<void>((r) => server.close(() => r())));

  test('a widget the parser makes before its inline recipe has come reads the recipe once it has', async ({ page }) => {
    await recordEvents(page);
    await page.goto(`${origin}/streamed.html`);
    await expect.poll(() => frames(page, 'streamed'), { timeout: 30_000 }).toBe(39);
    await page.waitForTimeout(1500);
    // It was on the page, the element defined, before its recipe came; it loaded once.
    expect(await frames(page, 'first')).toBe(39);
    expect((await events(page)).sort()).toEqual(['first:ready', 'streamed:ready']);
    // Its first frame is the first widget's: the same photo and recipe.
    expect((await shows(page, 'streamed')).hash).toBe((await shows(page, 'first')).hash);
  });

  test('an inline recipe that is still not JSON once the page is parsed is an error, with its code', async ({ page }) => {
    await recordEvents(page);
    await page.goto(`${origin}/streamed-bad.html`);
    await expect.poll(() => events(page), { timeout: 30_000 }).toContain('streamed:error:BAD_RECIPE');
    await expect(page.locator('#streamed').locator('[part=message]')).toContainText('could not be shown');
  });
});

test('a widget given only a recipe shows the photo the recipe names, beside the recipe, from a page in another folder', async ({ page }) => {
  await open(page, '/a/b/only-recipe.html', `<face-warp id="only" recipe="../../samples/astronaut.recipe.json" style="width:200px"></face-warp>
<face-warp id="both" src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" style="width:200px"></face-warp>`);
  await expect.poll(async () => [await frames(page, 'only'), await frames(page, 'both')], { timeout: 30_000 }).toEqual([39, 39]);
  const [only, both] = [await shows(page, 'only'), await shows(page, 'both')];
  expect(only.size).toEqual([200, 200]);
  expect(only.hash).toBe(both.hash);
  expect((await events(page)).filter((e) => e.includes(':error'))).toEqual([]);
});

test('what is missing is waited for, without a word; what is given and wrong is an error with its code', async ({ page }) => {
  const badPhoto = JSON.stringify({ format: 'facewarp-recipe', version: 1, image: { src: 'javascript:alert(1)', width: 4, height: 4 }, anchors: [], keyframes: [{ name: 'neutral' }] });
  // The recipe names no photo: waiting too.
  await page.route(`${BUILD}/samples/no-photo-named.recipe.json`, async (route) => {
    const doc = await (await fetch(`${BUILD}/samples/astronaut.recipe.json`)).json();
    delete doc.image.src;
    await route.fulfill({ contentType: 'application/json', body: JSON.stringify(doc) });
  });
  await page.route(`${BUILD}/samples/no-such-photo.png`, (route) => route.fulfill({ status: 404, contentType: 'text/plain', body: 'not found' }));
  await open(page, '/inputs-missing.html', `<face-warp id="nothing"></face-warp><face-warp id="photo" src="/samples/astronaut.png"></face-warp>
<face-warp id="recipe" recipe="/samples/no-photo-named.recipe.json"></face-warp>
<face-warp id="evil" src="javascript:alert(1)"></face-warp><face-warp id="gone" src="/samples/no-such-photo.png"></face-warp>
<face-warp id="named"><script type="application/json">${badPhoto}</script></face-warp>`);
  const wrong = ['evil:error:BAD_SRC', 'gone:error:IMAGE_LOAD_FAILED', 'named:error:BAD_SRC'];
  await expect.poll(() => events(page), { timeout: 10_000 }).toEqual(expect.arrayContaining(wrong));
  await page.waitForTimeout(1500);
  expect((await events(page)).sort()).toEqual(wrong);
  for (const id of ['nothing', 'photo', 'recipe']) await expect(page.locator(`#${id}`).locator('[part=message]')).toBeHidden();
  // Nothing shown, no empty box in the page; a photo without its recipe shows as the poster.
  for (const id of ['nothing', 'recipe']) expect((await page.locator(`#${id}`).boundingBox())?.height).toBe(0);
  const poster = await shows(page, 'photo');
  expect(poster.size).toEqual([512, 512]);
  expect(poster.opaque).toBe(512 * 512);
  await expect(page.locator('#evil').locator('[part=message]')).toContainText('javascript: scheme is not allowed');
  // Given what it waited for, each plays.
  await page.evaluate(() => {
    document.getElementById('nothing')!.setAttribute('src', '/samples/astronaut.png');
    document.getElementById('nothing')!.setAttribute('recipe', '/samples/astronaut.recipe.json');
    document.getElementById('photo')!.setAttribute('recipe', '/samples/astronaut.recipe.json');
    document.getElementById('recipe')!.setAttribute('src', '/samples/astronaut.png');
  });
  await expect.poll(async () => [await frames(page, 'nothing'), await frames(page, 'photo'), await frames(page, 'recipe')], { timeout: 30_000 }).toEqual([39, 39, 39]);
});

test('a photo of another shape than its recipe’s is an error with its code (the anchors would not sit on the face); the same shape at any size plays', async ({ page }) => {
  const { PNG } = await import('pngjs');
  const wide = new PNG({ width: 300, height: 200 });
  for (let i = 0; i < wide.data.length; i += 4) wide.data.set([(i / 4) % 300, 120, 200 - ((i / 4 / 300) | 0), 255], i);
  await page.route(`${BUILD}/samples/wide.png`, (route) => route.fulfill({ contentType: 'image/png', body: PNG.sync.write(wide) }));
  // The sample's recipe made for a 600×400 photo: the same shape as the 300×200 one.
  const same = sampleRecipeFor(600, 400);
  await page.route(`${BUILD}/samples/wide.recipe.json`, (route) => route.fulfill({ contentType: 'application/json', body: JSON.stringify(same) }));
  await open(page, '/inputs-shape.html', `<face-warp id="square" src="/samples/wide.png" recipe="/samples/astronaut.recipe.json" style="width:150px"></face-warp>
<face-warp id="same" src="/samples/wide.png" recipe="/samples/wide.recipe.json" style="width:45px"></face-warp>`);
  await expect.poll(() => events(page), { timeout: 30_000 }).toEqual(expect.arrayContaining(['square:error:ASPECT_MISMATCH', 'same:ready']));
  await expect(page.locator('#square').locator('[part=message]')).toContainText('the recipe is for a 512×512 photo and this photo is');
  expect(await frames(page, 'same')).toBeGreaterThan(1);
});
