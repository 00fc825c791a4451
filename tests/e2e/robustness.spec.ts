// Photos from the real world and browsers without storage.
import { readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { PNG } from 'pngjs';
import { canvasSize, changedCount, grey, openApp, rotatedJpeg, waitShown } from './helpers.ts';

test('an EXIF-rotated JPEG is shown upright', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByLabel('Upload photo').setInputFiles({ name: 'phone-photo.jpg', mimeType: 'image/jpeg', buffer: rotatedJpeg() });
  await expect(page.locator('#status')).toContainText('phone-photo.jpg: 200×300');
  expect(await canvasSize(page, 'source')).toEqual({ width: 200, height: 300 });
  // Rotated 90° clockwise, the red top-left quarter ends up top-right.
  const [tl, tr] = await page.evaluate(() => {
    const c = document.getElementById('source') as HTMLCanvasElement;
    const ctx = c.getContext('2d')!;
    return [Array.from(ctx.getImageData(20, 20, 1, 1).data), Array.from(ctx.getImageData(180, 20, 1, 1).data)];
  });
  expect(tr[0]).toBeGreaterThan(180);
  expect(tl[0]).toBeLessThan(100);
});

test('EXIF orientations 1–8 are all shown upright', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  // Where the card's red top-left quarter ends up, and the shown size, per orientation.
  const want: Record<number, [string, number, number]> = {
    1: ['tl', 300, 200], 2: ['tr', 300, 200], 3: ['br', 300, 200], 4: ['bl', 300, 200],
    5: ['tl', 200, 300], 6: ['tr', 200, 300], 7: ['br', 200, 300], 8: ['bl', 200, 300],
  };
  for (let o = 1; o <= 8; o++) {
    const [corner, w, h] = want[o];
    await page.getByLabel('Upload photo').setInputFiles({ name: `orientation-${o}.jpg`, mimeType: 'image/jpeg', buffer: rotatedJpeg(o) });
    await expect(page.locator('#status')).toContainText(`orientation-${o}.jpg: ${w}×${h}`);
    const red = await page.evaluate(([cw, ch]) => {
      const ctx = (document.getElementById('source') as HTMLCanvasElement).getContext('2d')!;
      const at = (x: number, y: number) => ctx.getImageData(x, y, 1, 1).data[0];
      return { tl: at(20, 20), tr: at(cw - 20, 20), bl: at(20, ch - 20), br: at(cw - 20, ch - 20) };
    }, [w, h]);
    for (const [k, v] of Object.entries(red)) {
      if (k === corner) expect(v, `orientation ${o}: ${k}`).toBeGreaterThan(180);
      else expect(v, `orientation ${o}: ${k}`).toBeLessThan(100);
    }
  }
});

test('a PNG claiming 50000×50000 is refused before decoding; an SVG is refused', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  const png = readFileSync(new URL('../fixtures/astronaut.png', import.meta.url));
  const huge = Buffer.from(png.subarray(0, 33));
  huge.writeUInt32BE(50000, 16);
  huge.writeUInt32BE(50000, 20);
  await page.getByLabel('Upload photo').setInputFiles({ name: 'huge.png', mimeType: 'image/png', buffer: huge });
  await expect(page.getByRole('alert')).toContainText('50000×50000');
  await page.getByLabel('Upload photo').setInputFiles({ name: 'face.jpg', mimeType: 'image/jpeg', buffer: Buffer.from('<svg xmlns="http://www.w3.org/2000/svg"><script>alert(1)</script></svg>') });
  await expect(page.getByRole('alert')).toContainText('SVG');
  expect(await canvasSize(page, 'source')).toEqual({ width: 512, height: 512 });
});

test('without IndexedDB the editor still works and says work is not saved', async ({ page }) => {
  await page.addInitScript(() => {
    Object.defineProperty(window, 'indexedDB', { value: undefined, configurable: true });
  });
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.locator('#notice')).toContainText('not being saved');
  await expect(page.getByRole('alert')).toBeHidden();
  await expect(page.locator('#anchor-count')).toHaveText('37');
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByRole('button', { name: 'Anchor 3', exact: true }).focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('ArrowUp');
  await expect(page.getByRole('button', { name: 'Undo' })).toBeEnabled();
});

test('if the render engine crashes, a new one takes over and the project is intact', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByRole('button', { name: 'Anchor 3', exact: true }).focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('ArrowUp');
  await waitShown(page, 'pose');
  const before = await grey(page);
  await page.evaluate(() => (window as unknown as { __facewarp: { injectWorkerCrash(): Promise<void> } }).__facewarp.injectWorkerCrash());
  // The next edit meets the dead engine; the app restarts it and renders the edit.
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowUp');
  await expect(page.locator('#notice')).toContainText('restarted; your project is intact');
  await waitShown(page, 'pose');
  expect(changedCount(before, await grey(page))).toBe(0);
  await expect(page.getByRole('button', { name: 'Undo' })).toBeEnabled();
  await expect(page.getByRole('alert')).toBeHidden();
});

test('if the engine crashes mid-export, the export stops with a message and a new engine carries on', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Export size').selectOption('512');
  await page.getByRole('button', { name: 'Download GIF' }).click();
  await expect(page.locator('#gif-progress')).toBeVisible();
  await page.evaluate(() => (window as unknown as { __facewarp: { injectWorkerCrash(): Promise<void> } }).__facewarp.injectWorkerCrash().catch(() => {}));
  await expect(page.locator('#notice')).toContainText('stopped while making the GIF', { timeout: 30_000 });
  await expect(page.locator('#status')).toContainText('Export stopped');
  await expect(page.locator('#anchor-count')).toHaveText('37');
  // The new engine exports.
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await page.getByRole('button', { name: 'Download GIF' }).click();
  expect((await download).suggestedFilename()).toBe('astronaut.gif');
});

test('the sample opens when its first requests at start fail (the server busy): they are made again', async ({ page }) => {
  // The built page, whose boot script asks for the sample before the rest of the app has come.
  const failed: string[] = [];
  for (const file of ['astronaut.png', 'astronaut.recipe.json']) {
    let first = true;
    await page.route(`**/samples/${file}`, (route) => {
      if (!first) return route.continue();
      first = false;
      failed.push(file);
      return route.abort('connectionreset');
    });
  }
  await page.goto('http://127.0.0.1:4174/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  expect(failed.sort()).toEqual(['astronaut.png', 'astronaut.recipe.json']);
  await expect(page.getByRole('alert')).toBeHidden();
  await expect(page.locator('#anchor-count')).toHaveText('37');
  // The photo itself, not a blank canvas.
  const colours = await page.evaluate(() => {
    const c = document.getElementById('source') as HTMLCanvasElement;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set<number>();
    for (let i = 0; i < d.length; i += 4 * 97) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  });
  expect(colours).toBeGreaterThan(100);
});

test('a .wasm that fails to load gives a clear message, not a blank page', async ({ page }) => {
  await page.route(/\.wasm$/, (route) => route.fulfill({ status: 404, body: 'not found' }));
  await page.goto('/');
  await expect(page.getByRole('alert')).toContainText('could not be loaded', { timeout: 20_000 });
  await expect(page.getByRole('heading', { name: 'facewarp' })).toBeVisible();
  await expect(page.locator('#status')).toContainText('could not start');
  // The whole page, not only the part laid out before the first frame (app.css).
  await expect(page.getByLabel('Warp method')).toBeVisible();
  await expect(page.getByRole('button', { name: 'Download GIF' })).toBeVisible();
});

test('a .wasm served with the wrong MIME type still loads; one that is not wasm gives the message', async ({ page }) => {
  // Wrong type, right bytes: the loader falls back from streaming compilation.
  await page.route(/facewarp_core[^/]*\.wasm$/, async (route) => {
    const res = await route.fetch();
    await route.fulfill({ status: 200, body: await res.body(), headers: { 'content-type': 'text/plain' } });
  });
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.getByRole('alert')).toBeHidden();
  // Workers started after the first frame (the render pool) may still be fetching the module
  // through the handler above: let those finish before the page reloads under them.
  await page.unrouteAll({ behavior: 'wait' });
  // Right type, wrong bytes (an HTML error page where the module should be).
  await page.route(/facewarp_core[^/]*\.wasm$/, (route) => route.fulfill({ status: 200, body: '<!doctype html><p>Sorry', headers: { 'content-type': 'application/wasm' } }));
  await page.reload();
  await expect(page.getByRole('alert')).toContainText('could not be loaded', { timeout: 20_000 });
  await expect(page.locator('#status')).toContainText('could not start');
});

function pngOf(w: number, h: number): Buffer {
  const png = new PNG({ width: w, height: h });
  for (let i = 0; i < w * h; i++) png.data.set([(i * 37) % 256, (i * 91) % 256, 120, 255], i * 4);
  return PNG.sync.write(png);
}

test('tiny and extreme photos: 1×1, 2×2, 20000×10; an empty file and an undecodable HEIC', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  const upload = page.getByLabel('Upload photo');
  for (const [w, h, want] of [[1, 1, '1×1'], [2, 2, '2×2'], [20000, 10, '1024×1']] as const) {
    await upload.setInputFiles({ name: `tiny-${w}x${h}.png`, mimeType: 'image/png', buffer: pngOf(w, h) });
    await expect(page.locator('#status')).toContainText(`tiny-${w}x${h}.png: ${want}`);
    await expect(page.getByRole('alert')).toBeHidden();
  }
  // The anchors did not fit these photos: the project started empty, and works.
  await expect(page.locator('#anchor-count')).toHaveText('0');
  await upload.setInputFiles({ name: 'empty.jpg', mimeType: 'image/jpeg', buffer: Buffer.alloc(0) });
  await expect(page.getByRole('alert')).toContainText('is empty');
  const heic = Buffer.concat([Buffer.from([0, 0, 0, 0x18]), Buffer.from('ftypheic'), Buffer.alloc(64)]);
  await upload.setInputFiles({ name: 'IMG_0001.HEIC', mimeType: 'image/heic', buffer: heic });
  await expect(page.getByRole('alert')).toContainText('HEIC');
  await expect(page.locator('#status')).toContainText('tiny-20000x10.png: 1024×1');
});
