// Awkward real-world photo files (tests/fixtures/derived/, made by scripts/make-fixtures.py
// from the astronaut): animation, transparency, CMYK, 16 bits, ICC profiles, 48 megapixels.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { unzipSync } from 'fflate';
import { canvasSize, openApp } from './helpers.ts';

const derived = (name: string) => new URL(`../fixtures/derived/${name}`, import.meta.url).pathname;

async function pixel(page: Page, x: number, y: number, id = 'source'): Promise<number[]> {
  return page.evaluate(([cx, cy, cid]) => {
    const c = document.getElementById(cid as string) as HTMLCanvasElement;
    return Array.from(c.getContext('2d')!.getImageData(cx as number, cy as number, 1, 1).data);
  }, [x, y, id]);
}

async function upload(page: Page, file: string, expectStatus: string): Promise<void> {
  await page.getByLabel('Upload photo').setInputFiles(derived(file));
  await expect(page.locator('#status')).toContainText(expectStatus);
  await expect(page.getByRole('alert')).toBeHidden();
}

test.beforeEach(async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
});

test('an animated GIF or WebP uses its first frame, and says so', async ({ page }) => {
  const first = PNG.sync.read(readFileSync(new URL('../fixtures/astronaut.png', import.meta.url)));
  // The fixture's first frame is the astronaut crop (160, 60) + 128², unflipped.
  const want = (x: number, y: number) => Array.from(first.data.subarray(((60 + y) * 512 + 160 + x) * 4, ((60 + y) * 512 + 160 + x) * 4 + 3));
  for (const f of ['animated.gif', 'animated.webp']) {
    await upload(page, f, `${f}: 128×128`);
    await expect(page.locator('#notice')).toContainText('It is animated: facewarp uses its first frame.');
    // Left and right of the face differ between the frames (the second is flipped).
    for (const [x, y] of [[10, 64], [118, 64]]) {
      const got = await pixel(page, x, y);
      for (let c = 0; c < 3; c++) expect(Math.abs(got[c] - want(x, y)[c])).toBeLessThan(f.endsWith('gif') ? 40 : 3);
    }
  }
  await upload(page, 'cmyk.jpg', 'cmyk.jpg: 64×64');
  await expect(page.locator('#notice')).not.toContainText('animated');
});

test('a transparent PNG keeps its alpha in PNG output and is composited onto white in a GIF', async ({ page }) => {
  await upload(page, 'transparent.png', 'transparent.png: 128×128');
  await expect(page.locator('#notice')).toContainText('transparent areas');
  expect((await pixel(page, 10, 64))[3]).toBe(0);
  expect((await pixel(page, 40, 64))[3]).toBe(128);
  expect((await pixel(page, 100, 64))[3]).toBe(255);
  await page.getByLabel('Export size').selectOption({ index: 0 });
  // PNG frames: alpha as it was.
  let download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download PNG frames' }).click();
  const zip = unzipSync(new Uint8Array(readFileSync((await (await download).path())!)));
  const frame = PNG.sync.read(Buffer.from(zip['frame-0000.png']));
  const a = (x: number, y: number) => frame.data[(y * frame.width + x) * 4 + 3];
  const k = frame.width / 128;
  expect(a(Math.round(10 * k), Math.round(64 * k))).toBe(0);
  expect(Math.abs(a(Math.round(40 * k), Math.round(64 * k)) - 128)).toBeLessThan(3);
  expect(a(Math.round(100 * k), Math.round(64 * k))).toBe(255);
  // GIF: the transparent band is white, the half-transparent one half-way to white.
  download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download GIF' }).click();
  const g = new GifReader(new Uint8Array(readFileSync((await (await download).path())!)));
  const px = new Uint8Array(g.width * g.height * 4);
  g.decodeAndBlitFrameRGBA(0, px);
  const at = (x: number, y: number) => Array.from(px.subarray((Math.round(y * g.height / 128) * g.width + Math.round(x * g.width / 128)) * 4, (Math.round(y * g.height / 128) * g.width + Math.round(x * g.width / 128)) * 4 + 4));
  expect(at(10, 64).slice(0, 3).every((v) => v > 240)).toBe(true);
  expect(at(10, 64)[3]).toBe(255);
  const src = await pixel(page, 40, 64);
  for (let c = 0; c < 3; c++) expect(Math.abs(at(40, 64)[c] - (src[c] + 255) / 2)).toBeLessThan(24);
});

test('CMYK JPEG, 16-bit PNG and an ICC-tagged PNG are shown in sRGB', async ({ page }) => {
  await upload(page, 'cmyk.jpg', 'cmyk.jpg: 64×64');
  const cyan = await pixel(page, 10, 32);
  const magenta = await pixel(page, 54, 32);
  expect(cyan[0]).toBeLessThan(80);
  expect(cyan[1]).toBeGreaterThan(150);
  expect(cyan[2]).toBeGreaterThan(180);
  expect(magenta[0]).toBeGreaterThan(180);
  expect(magenta[1]).toBeLessThan(80);
  expect(magenta[2]).toBeGreaterThan(100);

  await upload(page, 'rgb16.png', 'rgb16.png: 64×64');
  // 0xC040 / 0x4010 / 0x2000 of 65535 → 192 / 64 / 32 of 255; right half 64 / 192 / 255.
  const l = await pixel(page, 10, 10);
  const r = await pixel(page, 54, 10);
  [192, 64, 32].forEach((v, c) => expect(Math.abs(l[c] - v)).toBeLessThanOrEqual(1));
  [64, 192, 255].forEach((v, c) => expect(Math.abs(r[c] - v)).toBeLessThanOrEqual(1));

  await upload(page, 'no-icc.png', 'no-icc.png: 64×64');
  const plain = await pixel(page, 32, 32);
  await upload(page, 'icc-linear.png', 'icc-linear.png: 64×64');
  const tagged = await pixel(page, 32, 32);
  expect(plain[0]).toBe(128);
  // Linear 0.5 is about 188 in sRGB: the profile was honoured.
  expect(tagged[0]).toBeGreaterThan(175);
  expect(tagged[0]).toBeLessThan(200);
});

test('a 48-megapixel photo is downscaled while it is decoded, and the tab survives', async ({ page }) => {
  const w = 8000, h = 6000;
  const png = new PNG({ width: w, height: h, colorType: 2, inputColorType: 2, inputHasAlpha: false } as never);
  const data = Buffer.alloc(w * h * 3);
  for (let y = 0; y < h; y++) {
    const row = y * w * 3;
    for (let x = 0; x < w; x++) {
      data[row + x * 3] = x < w / 2 ? 220 : 30;
      data[row + x * 3 + 1] = y < h / 2 ? 200 : 40;
      data[row + x * 3 + 2] = 90;
    }
  }
  png.data = data;
  const bytes = PNG.sync.write(png, { colorType: 2, inputColorType: 2, inputHasAlpha: false, deflateLevel: 1, filterType: 0 } as never);
  await page.getByLabel('Upload photo').setInputFiles({ name: 'big.png', mimeType: 'image/png', buffer: bytes });
  await expect(page.locator('#status')).toContainText('big.png: 1024×768', { timeout: 60_000 });
  expect(await canvasSize(page, 'source')).toEqual({ width: 1024, height: 768 });
  const tl = await pixel(page, 100, 100);
  const br = await pixel(page, 900, 700);
  expect(tl.slice(0, 3)).toEqual([220, 200, 90]);
  expect(br.slice(0, 3)).toEqual([30, 40, 90]);
  await expect(page.getByRole('alert')).toBeHidden();
});

test('photos of every size open without holding up the page: no task over 100 ms, small or big (10 Mpix)', async ({ page }) => {
  // Noise is the worst case for a decoder; the big one is the group photo scaled up to
  // 3900×2600 (10 Mpix). 600² is decoded on the page, 1024² and the big one in the decode
  // worker: either way the page goes on answering.
  await page.evaluate(() => {
    const w = window as unknown as { longTasks: number[] };
    w.longTasks = [];
    new PerformanceObserver((list) => { for (const e of list.getEntries()) w.longTasks.push(e.duration); }).observe({ type: 'longtask' });
  });
  const group = PNG.sync.read(readFileSync(new URL('../fixtures/solvay1927.png', import.meta.url)));
  for (const [w, h] of [[600, 600], [1024, 1024], [3900, 2600]]) {
    const png = new PNG({ width: w, height: h });
    if (w < 2000) for (let i = 0; i < png.data.length; i++) png.data[i] = (i % 4 === 3) ? 255 : (Math.imul(i, 2654435761) >>> 24);
    else {
      for (let y = 0; y < h; y++) {
        const row = Math.floor((y * group.height) / h) * group.width;
        for (let x = 0; x < w; x++) {
          const from = (row + Math.floor((x * group.width) / w)) * 4;
          group.data.copy(png.data, (y * w + x) * 4, from, from + 4);
        }
      }
    }
    // From a file on disk: a buffer would be handed to the page in base64 by the test
    // harness itself, a long task of its own.
    const file = join(mkdtempSync(join(tmpdir(), 'fw-noise-')), `noise-${w}.png`);
    writeFileSync(file, PNG.sync.write(png));
    await page.getByLabel('Upload photo').setInputFiles(file);
    await expect(page.locator('#status')).toContainText(`noise-${w}.png`, { timeout: 30_000 });
    // At the default working size (1024 px on the long side).
    const k = Math.min(1, 1024 / Math.max(w, h));
    await expect.poll(() => canvasSize(page, 'source')).toEqual({ width: Math.round(w * k), height: Math.round(h * k) });
  }
  const longest = await page.evaluate(() => Math.max(0, ...(window as unknown as { longTasks: number[] }).longTasks));
  expect(longest).toBeLessThan(100);
});

test('where the decode worker cannot start, a big photo is decoded on the page and opens all the same', async ({ page }) => {
  // The worker's script refused (as a policy or a broken install would): the page decodes.
  await page.route('**/*decode.worker*', (route) => route.fulfill({ status: 404, body: '' }));
  const png = new PNG({ width: 900, height: 800 });
  for (let i = 0; i < png.data.length; i++) png.data[i] = (i % 4 === 3) ? 255 : (i % 4 === 0 ? 200 : 60);
  const file = join(mkdtempSync(join(tmpdir(), 'fw-noworker-')), 'big-red.png');
  writeFileSync(file, PNG.sync.write(png));
  const refused = page.waitForRequest('**/*decode.worker*');
  await page.getByLabel('Upload photo').setInputFiles(file);
  await refused;
  await expect(page.locator('#status')).toContainText('big-red.png', { timeout: 30_000 });
  expect(await canvasSize(page, 'source')).toEqual({ width: 900, height: 800 });
  expect((await pixel(page, 450, 400)).slice(0, 3)).toEqual([200, 60, 60]);
  await expect(page.getByRole('alert')).toBeHidden();
});
