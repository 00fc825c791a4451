// Hard to break: memory that stays bounded while playing, a render worker that stops
// without a word (the app and the widget notice, start another and carry on), recipes
// the widget cannot read, photos the host page's CSP blocks.
import { expect, test, type Page } from '@playwright/test';
import { changedCount, grey, importSample, openApp, sampleRecipeFor, waitShown } from './helpers.ts';

const BUILD = 'http://127.0.0.1:4174';
const devPage = (name: string) => `http://127.0.0.1:5173/@fs${new URL(`./pages/${name}`, import.meta.url).pathname}`;
const solvay = new URL('../fixtures/solvay1927.png', import.meta.url).pathname;

type Hooks = { __facewarp: { cacheBytes(): number; framesDrawn: number; injectWorkerClose(): void } };

test('playing a long animation of a big photo keeps its frames within the budget, at the recipe’s rate', async ({ page }) => {
  test.setTimeout(90_000);
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  // 1024×698 at the working size: 2.9 MB a frame; 1000 frames would be 2.9 GB.
  await page.getByLabel('Upload photo').setInputFiles(solvay);
  await expect(page.locator('#notice')).toContainText('Loaded "solvay1927.png" (1024×698)');
  await importSample(page);
  await page.locator('#frames').fill('1000');
  await page.locator('#frames').press('Enter');
  await expect(page.locator('#frame-label')).toHaveText(/\/ 1000$/);
  await page.getByLabel('Loop mode').selectOption('loop');
  const shown0 = await page.evaluate(() => (window as unknown as Hooks).__facewarp.framesDrawn);
  await page.getByRole('button', { name: 'Play' }).click();
  let peak = 0;
  for (let i = 0; i < 14; i++) {
    await page.waitForTimeout(1000);
    peak = Math.max(peak, await page.evaluate(() => (window as unknown as Hooks).__facewarp.cacheBytes()));
  }
  const shown = (await page.evaluate(() => (window as unknown as Hooks).__facewarp.framesDrawn)) - shown0;
  await page.getByRole('button', { name: 'Pause' }).click();
  // More frames went by than fit the budget (256 MB at most), so frames were dropped and
  // rendered again, and playback kept going.
  expect(shown * 1024 * 698 * 4).toBeGreaterThan(256 * 2 ** 20);
  expect(peak).toBeLessThanOrEqual(256 * 2 ** 20);
  expect(peak).toBeGreaterThan(32 * 2 ** 20);
  expect(shown / 14).toBeGreaterThan(10);
});

test('a render worker that closes without a word is replaced: the app says so and edits render again', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.evaluate(() => (window as unknown as Hooks).__facewarp.injectWorkerClose());
  // Noticed while idle (a ping goes unanswered), within seconds.
  await expect(page.locator('#notice')).toContainText('The render engine stopped and was restarted', { timeout: 15_000 });
  await page.getByRole('button', { name: 'Keyframe 2: surprised smile' }).click();
  await waitShown(page, 'pose');
  const before = await grey(page);
  const handle = page.getByRole('button', { name: 'Anchor 21', exact: true });
  await handle.focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('Shift+ArrowDown');
  await waitShown(page, 'pose');
  expect(changedCount(before, await grey(page))).toBeGreaterThan(20);
});

test('an export whose worker closes mid-way fails with a message, not a spinner, and the next one works', async ({ page }) => {
  test.setTimeout(90_000);
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.locator('#frames').fill('1000');
  await page.locator('#frames').press('Enter');
  await page.getByLabel('Export size').selectOption('0');
  await page.getByRole('button', { name: 'Download GIF' }).click();
  await expect(page.locator('#gif-progress')).toBeVisible();
  await page.waitForTimeout(500);
  await page.evaluate(() => (window as unknown as Hooks).__facewarp.injectWorkerClose());
  await expect(page.locator('#notice')).toContainText('stopped while making the GIF', { timeout: 30_000 });
  await expect(page.locator('#status')).toHaveText('Export stopped.');
  await expect(page.locator('#gif-progress')).toBeHidden();
  await page.locator('#frames').fill('10');
  await page.locator('#frames').press('Enter');
  const dl = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download GIF' }).click();
  expect((await dl).suggestedFilename()).toBe('astronaut.gif');
});

async function widgetPixels(page: Page, id: string): Promise<number[]> {
  return page.evaluate((wid) => {
    const c = document.getElementById(wid)!.shadowRoot!.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    return Array.from({ length: d.length / 16 }, (_, i) => d[16 * i] + d[16 * i + 1] + d[16 * i + 2]);
  }, id);
}
const events = (page: Page) => page.evaluate(() => (window as unknown as { events: string[] }).events.slice().sort());

test('widgets whose worker closes get a new one, send their sessions again and play on; a widget added later works', async ({ page }) => {
  await page.goto(devPage('widget-recovery.html'));
  await expect.poll(() => events(page), { timeout: 30_000 }).toEqual(['a:ready', 'b:ready']);
  await page.evaluate(() => (customElements.get('face-warp') as unknown as { injectWorkerClose(): void }).injectWorkerClose());
  await expect.poll(() => events(page), { timeout: 20_000 }).toEqual(['a:ready', 'a:restart', 'b:ready', 'b:restart']);
  for (const id of ['a', 'b']) {
    const x = await widgetPixels(page, id);
    await expect.poll(async () => changedCount(x, await widgetPixels(page, id)) > 0, { timeout: 10_000 }).toBe(true);
  }
  await page.evaluate(() => {
    const w = document.createElement('face-warp');
    w.id = 'c';
    w.setAttribute('src', '/samples/astronaut.png');
    w.setAttribute('recipe', '/samples/astronaut.recipe.json');
    document.body.append(w);
  });
  await expect.poll(() => events(page), { timeout: 20_000 }).toContain('c:ready');
});

test('a recipe property that cannot be JSON, and a data: photo the host’s CSP blocks, say so with their codes', async ({ page }) => {
  await page.goto(`${BUILD}/embed.html`);
  const codes = await page.evaluate(async () => {
    const make = (setup: (w: HTMLElement & { recipe: unknown }) => void) => new Promise<{ code: string; message: string }>((resolve) => {
      const w = document.createElement('face-warp') as HTMLElement & { recipe: unknown };
      w.addEventListener('error', (e) => resolve((e as unknown as CustomEvent).detail));
      w.addEventListener('ready', () => resolve({ code: 'ready', message: '' }));
      setup(w);
      document.body.append(w);
    });
    const circular: Record<string, unknown> = { format: 'facewarp-recipe' };
    circular.self = circular;
    const png = 'data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg==';
    return [
      await make((w) => { w.setAttribute('src', '/samples/astronaut.png'); w.recipe = circular; }),
      await make((w) => { w.setAttribute('src', '/samples/astronaut.png'); w.recipe = { toJSON() { throw new Error('no'); } }; }),
      await make((w) => { w.setAttribute('src', png); w.setAttribute('recipe', '/samples/astronaut.recipe.json'); }),
    ];
  });
  expect(codes[0]).toMatchObject({ code: 'BAD_RECIPE', message: expect.stringContaining('refers to itself') });
  expect(codes[1]).toMatchObject({ code: 'BAD_RECIPE', message: expect.stringContaining('toJSON') });
  expect(codes[2]).toMatchObject({ code: 'CSP_BLOCKED', message: expect.stringMatching(/Content-Security-Policy: its connect-src directive must allow data:/) });
});

test('a JPEG whose frame header comes late is measured before it is decoded: too big is refused at once', async ({ page }) => {
  const jpeg = (await import('jpeg-js')).default;
  const small = jpeg.encode({ data: Buffer.alloc(64 * 48 * 4, 200), width: 64, height: 48 }, 80).data;
  // 400 KB of APP1 segments after SOI, then the frames header says 20000×20000.
  const app: Buffer[] = [];
  for (let left = 400 * 1024; left > 0; left -= 60_000) {
    const n = Math.min(left, 60_000);
    const seg = Buffer.alloc(4 + n, 0x41);
    seg.writeUInt16BE(0xffe1, 0);
    seg.writeUInt16BE(n + 2, 2);
    app.push(seg);
  }
  const body = Buffer.from(small.subarray(2));
  const sof = body.indexOf(Buffer.from([0xff, 0xc0]));
  body.writeUInt16BE(20000, sof + 5);
  body.writeUInt16BE(20000, sof + 7);
  const file = Buffer.concat([Buffer.from([0xff, 0xd8]), ...app, body]);
  await openApp(page, { fresh: true });
  const t0 = Date.now();
  await page.getByLabel('Upload photo').setInputFiles({ name: 'late.jpg', mimeType: 'image/jpeg', buffer: file });
  await expect(page.getByRole('alert')).toContainText('claims 20000×20000 pixels');
  await expect(page.getByRole('alert')).toContainText('IMAGE_TOO_LARGE');
  expect(Date.now() - t0).toBeLessThan(3000);
  await expect(page.locator('#anchor-count')).toHaveText('37');
});

test('importing: a recipe valid in the CLI is valid here to the last digit; one that collides once scaled says so, once', async ({ page }) => {
  const { readFileSync } = await import('node:fs');
  const sample = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  // Two anchors 0.5003 px apart: over the 0.5 px minimum, and under it once each coordinate
  // is rounded to 1/1000 px (as the core writes recipes).
  const near = structuredClone(sample);
  near.anchors[1] = { x: near.anchors[0].x + 0.2904, y: near.anchors[0].y + 0.4074 };
  near.keyframes[1].positions[1] = [near.keyframes[1].positions[0][0] + 0.6, near.keyframes[1].positions[0][1] + 3];
  await page.getByLabel('Import recipe').setInputFiles({ name: 'near.recipe.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(near)) });
  await expect(page.locator('#notice')).toContainText('Imported "near.recipe.json": 37 anchors');
  await expect(page.getByRole('alert')).toBeHidden();

  // On a 12×12 photo the sample's anchors collide past what a nudge can part: the import
  // says why, and nothing else.
  const { PNG } = await import('pngjs');
  const tiny = new PNG({ width: 12, height: 12 });
  tiny.data.fill(128);
  await page.getByLabel('Upload photo').setInputFiles({ name: 'tiny.png', mimeType: 'image/png', buffer: PNG.sync.write(tiny) });
  await expect(page.locator('#notice')).toContainText('Loaded "tiny.png" (12×12)');
  await page.getByLabel('Import recipe').setInputFiles({ name: 'sample.recipe.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sample)) });
  const alert = page.getByRole('alert');
  await expect(alert).toContainText('Could not import "sample.recipe.json"');
  await expect(alert).toContainText("after scaling the recipe from 512×512 to this photo's 12×12");
  await expect(alert).not.toContainText('That edit was not applied');
  await expect(page.locator('#notice')).not.toContainText('Imported');
  await expect(page.locator('#anchor-count')).toHaveText('0');
});

test('importing a recipe made for a photo of another shape: imported stretched, said so with its code, and undone in one press', async ({ page }) => {
  const { readFileSync } = await import('node:fs');
  const { PNG } = await import('pngjs');
  const sample = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  const wide = new PNG({ width: 300, height: 200 });
  wide.data.fill(150);
  await page.getByLabel('Upload photo').setInputFiles({ name: 'wide.png', mimeType: 'image/png', buffer: PNG.sync.write(wide) });
  await expect(page.locator('#notice')).toContainText('Loaded "wide.png" (300×200)');
  await expect(page.locator('#anchor-count')).toHaveText('0');
  await page.getByLabel('Import recipe').setInputFiles({ name: 'square.recipe.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sample)) });
  const notice = page.locator('#notice');
  await expect(notice).toContainText('Imported "square.recipe.json": 37 anchors');
  await expect(notice).toContainText('the recipe is for a 512×512 photo and this photo is 300×200: their shapes differ by 33.3 %');
  await expect(notice).toContainText('(ASPECT_MISMATCH)');
  await expect(page.locator('#anchor-count')).toHaveText('37');
  await notice.getByRole('button', { name: 'Undo the import' }).click();
  await expect(page.locator('#anchor-count')).toHaveText('0');
  await expect(notice).toBeHidden();
  // After another edit the button undoes nothing it should not.
  await page.getByLabel('Import recipe').setInputFiles({ name: 'square.recipe.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sample)) });
  await expect(notice).toContainText('(ASPECT_MISMATCH)');
  await page.locator('#fps').fill('10');
  await page.locator('#fps').press('Enter');
  await notice.getByRole('button', { name: 'Undo the import' }).click();
  await expect(notice).toContainText('Not undone: the recipe has changed since the import');
  await expect(page.locator('#anchor-count')).toHaveText('37');
  await expect(page.locator('#fps')).toHaveValue('10');
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await expect(page.locator('#anchor-count')).toHaveText('0');
  // A recipe for the same shape, at another size: imported without a word about it.
  const same = sampleRecipeFor(600, 400);
  await page.getByLabel('Import recipe').setInputFiles({ name: 'same.recipe.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(same)) });
  await expect(notice).toContainText('Imported "same.recipe.json": 37 anchors');
  await expect(notice).not.toContainText('ASPECT_MISMATCH');
  await expect(page.getByRole('alert')).toBeHidden();
});

test('a new working size applies to the photo in hand (anchors scaled, undoable), or says it is for the next one', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  // The sample is 512×512: no working size makes it larger.
  await page.locator('#working-size').selectOption('2048');
  await expect(page.locator('#notice')).toContainText('stays 512×512: that is its full size');
  await page.locator('#working-size').selectOption('1024');
  await page.getByLabel('Upload photo').setInputFiles(solvay);
  await expect(page.locator('#notice')).toContainText('(1024×698)');
  await importSample(page);
  const before = await page.evaluate(() => document.querySelector<HTMLElement>('[data-view="source"] [data-anchor="0"]')!.title);
  await page.locator('#working-size').selectOption('512');
  await expect(page.locator('#notice')).toContainText('at 512×349 (was 1024×698); the anchors were scaled');
  expect(await page.evaluate(() => (document.getElementById('source') as HTMLCanvasElement).width)).toBe(512);
  await expect(page.locator('#anchor-count')).toHaveText('37');
  await page.getByRole('button', { name: 'Undo' }).click();
  await expect.poll(() => page.evaluate(() => (document.getElementById('source') as HTMLCanvasElement).width)).toBe(1024);
  expect(await page.evaluate(() => document.querySelector<HTMLElement>('[data-view="source"] [data-anchor="0"]')!.title)).toBe(before);
});

test('after a reload, New asks before discarding the saved project, as it does before one', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByRole('button', { name: 'Anchor 1', exact: true }).focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('ArrowRight');
  // Saved: the record is in IndexedDB.
  await expect.poll(() => page.evaluate(() => new Promise<boolean>((resolve) => {
    const r = indexedDB.open('facewarp', 1);
    r.onupgradeneeded = () => r.result.createObjectStore('projects');
    r.onsuccess = () => {
      const g = r.result.transaction('projects').objectStore('projects').get('current');
      g.onsuccess = () => { r.result.close(); resolve(g.result !== undefined); };
    };
  })), { timeout: 10_000 }).toBe(true);
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByRole('button', { name: 'New' }).click();
  await expect(page.locator('#confirm')).toBeVisible();
  await expect(page.locator('#confirm-text')).toContainText('Discard the 37 anchors');
  await page.locator('#confirm').getByRole('button', { name: 'Cancel' }).click();
  await expect(page.locator('#anchor-count')).toHaveText('37');
});
