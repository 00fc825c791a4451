// GIF export as a person does it: click, wait, receive the file, and check what is in it.
import { readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { openApp } from './helpers.ts';

const photo = PNG.sync.read(readFileSync(new URL('../fixtures/astronaut.png', import.meta.url)));

async function downloadGif(page: Page): Promise<Buffer> {
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await page.getByRole('button', { name: 'Download GIF' }).click();
  const d = await download;
  expect(d.suggestedFilename()).toBe('astronaut.gif');
  return readFileSync((await d.path())!);
}

function frames(bytes: Buffer) {
  const r = new GifReader(new Uint8Array(bytes));
  const out: Uint8Array[] = [];
  const canvas = new Uint8Array(r.width * r.height * 4);
  for (let i = 0; i < r.numFrames(); i++) {
    r.decodeAndBlitFrameRGBA(i, canvas);
    out.push(canvas.slice());
  }
  return { r, out };
}

test('Download GIF gives the animation: size, frames, loop, delays, and only the face moves', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Dithering').selectOption('none');
  await expect(page.locator('#gif-estimate')).toContainText('512×512, 76 frames');
  const { r, out } = frames(await downloadGif(page));
  expect([r.width, r.height]).toEqual([512, 512]);
  // 39 frames at 25 fps, ping-pong: 0…38 then 37…1.
  expect(r.numFrames()).toBe(76);
  expect(r.loopCount()).toBe(0);
  for (let i = 0; i < r.numFrames(); i++) expect(r.frameInfo(i).delay).toBe(4);
  await expect(page.locator('#status')).toContainText('Saved astronaut.gif: 76 frames, 512×512');

  // The first frame is the photo (up to the 256-colour palette).
  let se = 0;
  for (let i = 0; i < photo.data.length; i += 4) for (let c = 0; c < 3; c++) se += (out[0][i + c] - photo.data[i + c]) ** 2;
  const psnr = 10 * Math.log10((255 * 255) / (se / ((photo.data.length / 4) * 3)));
  expect(psnr).toBeGreaterThan(32);

  // The middle (expression) frame differs from the first near the face only; pixels that do
  // not move are byte-identical in every frame.
  const mid = out[38];
  let face = 0;
  let outside = 0;
  for (let y = 0; y < 512; y++) for (let x = 0; x < 512; x++) {
    const i = (y * 512 + x) * 4;
    if (mid[i] === out[0][i] && mid[i + 1] === out[0][i + 1] && mid[i + 2] === out[0][i + 2]) continue;
    if (x >= 140 && x < 310 && y >= 15 && y < 245) face++;
    else outside++;
  }
  expect(face).toBeGreaterThan(3000);
  expect(outside).toBe(0);
  const corner = (f: Uint8Array) => Array.from(f.subarray(0, 4 * 100));
  for (const f of out) expect(corner(f)).toEqual(corner(out[0]));
  // Ping-pong: the way back repeats the way there exactly.
  expect(Buffer.compare(Buffer.from(out[37]), Buffer.from(out[39]))).toBe(0);
});

test('an export can be cancelled halfway, and the next one completes', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Export size').selectOption('0');
  // Long enough to be caught halfway (the sample's own 76 frames take well under a second,
  // and the render pool makes 800 in about one).
  await page.locator('#frames').fill('1000');
  await page.locator('#frames').press('Enter');
  await page.getByRole('button', { name: 'Download GIF' }).click();
  const bar = page.getByRole('progressbar');
  await expect(bar).toBeVisible();
  await expect.poll(async () => Number(await bar.getAttribute('value') ?? (await bar.evaluate((b) => (b as HTMLProgressElement).value)))).toBeGreaterThan(0.1);
  await page.getByRole('button', { name: 'Cancel' }).click();
  await expect(page.locator('#status')).toContainText('cancelled');
  await expect(bar).toBeHidden();
  await page.locator('#frames').fill('');
  await page.locator('#frames').press('Enter');
  await page.getByLabel('Export size').selectOption('256');
  const { r } = frames(await downloadGif(page));
  expect([r.width, r.height]).toEqual([256, 256]);
  expect(r.numFrames()).toBe(76);
});

test('playback waits while an export runs and goes on after it, unless the person played or paused meanwhile', async ({ page }) => {
  await openApp(page, { fresh: true });
  const play = page.locator('#play');
  const shown = () => page.evaluate(() => (document.getElementById('preview') as HTMLCanvasElement).dataset.frame);
  // The sample opens playing.
  await expect(play).toHaveAttribute('aria-pressed', 'true');
  await page.getByLabel('Export size').selectOption('0');
  await page.locator('#frames').fill('600');
  await page.locator('#frames').press('Enter');
  // (A change pauses playback: played again.)
  await expect(play).toHaveAttribute('aria-pressed', 'false');
  await play.click();
  await expect(play).toHaveAttribute('aria-pressed', 'true');
  const bar = page.getByRole('progressbar');
  let download = page.waitForEvent('download', { timeout: 120_000 });
  await page.getByRole('button', { name: 'Download GIF' }).click();
  await expect(bar).toBeVisible();
  // Paused at the frame it was on: the preview holds still while the export runs.
  await expect(play).toHaveAttribute('aria-pressed', 'false');
  const still = await shown();
  await page.waitForTimeout(400);
  expect(await shown()).toBe(still);
  await download;
  await expect(bar).toBeHidden();
  // Playing again, from where it stopped.
  await expect(play).toHaveAttribute('aria-pressed', 'true');
  await expect.poll(shown).not.toBe(still);

  // The person pauses during the next export (after playing it again): it stays paused.
  download = page.waitForEvent('download', { timeout: 120_000 });
  await page.getByRole('button', { name: 'Download GIF' }).click();
  await expect(bar).toBeVisible();
  await play.click();
  await expect(play).toHaveAttribute('aria-pressed', 'true');
  await play.click();
  await expect(play).toHaveAttribute('aria-pressed', 'false');
  await download;
  await expect(bar).toBeHidden();
  await page.waitForTimeout(300);
  await expect(play).toHaveAttribute('aria-pressed', 'false');
});

test('video, PNG frames and a sprite sheet', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();

  // MP4 (H.264) and WebM (VP9), through WebCodecs and Mediabunny: the right container, and
  // the browser itself plays each back with the right size and length, its first frame the
  // photo (the animation starts on the neutral pose).
  const played: Record<string, { w: number; h: number; duration: number; first: number[] }> = {};
  for (const [label, ext, type] of [['Download MP4', 'mp4', 'video/mp4'], ['Download WebM', 'webm', 'video/webm']] as const) {
    const button = page.getByRole('button', { name: label });
    await expect(button).toBeVisible();
    const vd = page.waitForEvent('download', { timeout: 60_000 });
    await button.click();
    const bytes = readFileSync((await (await vd).path())!);
    expect((await vd).suggestedFilename()).toBe(`astronaut.${ext}`);
    if (ext === 'webm') expect(bytes.readUInt32BE(0)).toBe(0x1a45dfa3);
    else {
      // ISO BMFF: ftyp first, then (fast start) moov before the media data.
      expect(bytes.toString('latin1', 4, 8)).toBe('ftyp');
      const boxes: string[] = [];
      for (let at = 0; at + 8 <= bytes.length && boxes.length < 8;) {
        const size = bytes.readUInt32BE(at);
        boxes.push(bytes.toString('latin1', at + 4, at + 8));
        if (size < 8) break;
        at += size;
      }
      expect(boxes).toContain('moov');
      expect(boxes.indexOf('moov')).toBeLessThan(boxes.indexOf('mdat'));
    }
    played[ext] = await page.evaluate(async ([b64, mime]) => {
      const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const v = document.createElement('video');
      v.muted = true;
      v.src = URL.createObjectURL(new Blob([data], { type: mime }));
      await new Promise((r, j) => { v.onloadeddata = r; v.onerror = () => j(new Error('video did not load')); });
      // The first frame as the player shows it (decoded and presented, not just loaded):
      // presented anew, or sought to (a frame already on show is not presented again, and
      // waiting on that alone once hung the test).
      await new Promise<void>((r) => {
        v.requestVideoFrameCallback(() => r());
        v.addEventListener('seeked', () => requestAnimationFrame(() => r()), { once: true });
        v.currentTime = 0.001;
      });
      const c = document.createElement('canvas');
      [c.width, c.height] = [v.videoWidth, v.videoHeight];
      const g = c.getContext('2d')!;
      g.drawImage(v, 0, 0);
      const px = g.getImageData(0, 0, c.width, c.height).data;
      const first: number[] = [];
      for (let i = 0; i < px.length; i += 4 * 97) first.push(px[i], px[i + 1], px[i + 2]);
      if (!Number.isFinite(v.duration)) {
        // A file whose header has no duration: found by seeking to its end.
        v.currentTime = 1e6;
        for (let k = 0; k < 100 && !Number.isFinite(v.duration); k++) await new Promise((r) => setTimeout(r, 50));
      }
      return { w: v.videoWidth, h: v.videoHeight, duration: v.duration, first };
    }, [bytes.toString('base64'), type] as const);
  }
  for (const [ext, m] of Object.entries(played)) {
    expect([ext, m.w, m.h]).toEqual([ext, 512, 512]);
    expect(m.duration, ext).toBeGreaterThan(2.8); // 76 frames at 25 fps = 3.04 s
    expect(m.duration, ext).toBeLessThan(3.3);
    let diff = 0, n = 0;
    for (let k = 0, i = 0; i < photo.data.length; i += 4 * 97, k += 3) {
      for (let c = 0; c < 3; c++) diff += Math.abs(m.first[k + c] - photo.data[i + c]);
      n += 3;
    }
    // Within the codec's loss of the photo (a frame of the warp would differ in the face only).
    expect(diff / n, ext).toBeLessThan(6);
  }

  // PNG frames in a zip: one file per frame; the first is the photo, bit for bit.
  const zd = page.waitForEvent('download', { timeout: 60_000 });
  await page.getByRole('button', { name: 'Download PNG frames' }).click();
  const { unzipSync } = await import('fflate');
  const files = unzipSync(new Uint8Array(readFileSync((await (await zd).path())!)));
  const pngs = Object.keys(files).filter((n) => n.endsWith('.png')).sort();
  expect(pngs).toHaveLength(39);
  const first = PNG.sync.read(Buffer.from(files['frame-0000.png']));
  expect(Buffer.compare(first.data, photo.data)).toBe(0);
  const last = PNG.sync.read(Buffer.from(files['frame-0038.png']));
  expect(Buffer.compare(last.data, photo.data)).not.toBe(0);

  // Sprite sheet and its layout.
  const names: string[] = [];
  const bodies: Record<string, Buffer> = {};
  page.on('download', async (d) => { names.push(d.suggestedFilename()); bodies[d.suggestedFilename()] = readFileSync((await d.path())!); });
  await page.getByRole('button', { name: 'Download sprite sheet' }).click();
  await expect.poll(() => Object.keys(bodies).length, { timeout: 60_000 }).toBe(2);
  const layout = JSON.parse(bodies['astronaut-sprites.json'].toString());
  expect(layout.frames).toHaveLength(39);
  expect(layout.columns * layout.rows).toBeGreaterThanOrEqual(39);
  const sheet = PNG.sync.read(bodies['astronaut-sprites.png']);
  expect([sheet.width, sheet.height]).toEqual([layout.columns * 512, layout.rows * 512]);
  // Frame 0 of the sheet is the photo.
  for (const [x, y] of [[10, 10], [250, 130], [500, 500]]) {
    const i = (y * sheet.width + x) * 4;
    const j = (y * 512 + x) * 4;
    expect(Array.from(sheet.data.subarray(i, i + 3))).toEqual(Array.from(photo.data.subarray(j, j + 3)));
  }
});

test('a photo whose export size has an odd side gives both videos all the same: its last row or column left out', async ({ page }) => {
  // The sample stretched to 1000×751 and 751×1000: at 512 px they are 512×385 and 385×512
  // (H.264 takes even sides only: “cannot encode MP4 (H.264) video at 511×384” before).
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  for (const [w, h, want] of [[1000, 751, [512, 384]], [751, 1000, [384, 512]]] as const) {
    const img = new PNG({ width: w, height: h });
    for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
      const from = (Math.floor((y * 512) / h) * 512 + Math.floor((x * 512) / w)) * 4;
      photo.data.copy(img.data, (y * w + x) * 4, from, from + 4);
    }
    await page.getByLabel('Upload photo').setInputFiles({ name: 'stretched.png', mimeType: 'image/png', buffer: PNG.sync.write(img) });
    await expect(page.locator('#status')).toContainText(`${w}×${h}`, { timeout: 30_000 });
    await page.getByLabel('Export size').selectOption('512');
    for (const [label, mime] of [['Download MP4', 'video/mp4'], ['Download WebM', 'video/webm']] as const) {
      const vd = page.waitForEvent('download', { timeout: 60_000 });
      await page.getByRole('button', { name: label }).click();
      const bytes = readFileSync((await (await vd).path())!);
      const size = await page.evaluate(async ([b64, type]) => {
        const v = document.createElement('video');
        v.muted = true;
        v.src = URL.createObjectURL(new Blob([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], { type }));
        await new Promise((r, j) => { v.onloadeddata = r; v.onerror = () => j(new Error('video did not load')); });
        return [v.videoWidth, v.videoHeight];
      }, [bytes.toString('base64'), mime]);
      expect(size, `${w}×${h} ${label}`).toEqual(want);
      await expect(page.getByRole('alert')).toBeHidden();
    }
  }
});

test('where the device can share files, the exported GIF or MP4 is offered to its share sheet', async ({ page }) => {
  // A phone's share sheet, stood in for: canShare says yes to files, share records them.
  await page.addInitScript(() => {
    const shared: { name: string; type: string; size: number }[][] = [];
    (window as unknown as { shared: typeof shared }).shared = shared;
    Object.defineProperty(navigator, 'canShare', { value: (d: { files?: File[] }) => !!d.files?.length });
    Object.defineProperty(navigator, 'share', { value: async (d: { files: File[] }) => { shared.push(d.files.map((f) => ({ name: f.name, type: f.type, size: f.size }))); } });
  });
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  const share = page.getByRole('button', { name: 'Share' });
  await expect(share).toBeHidden();
  for (const [label, name, type] of [['Download GIF', 'astronaut.gif', 'image/gif'], ['Download MP4', 'astronaut.mp4', 'video/mp4']] as const) {
    const download = page.waitForEvent('download', { timeout: 60_000 });
    await page.getByRole('button', { name: label }).click();
    await download;
    await expect(share).toBeVisible();
    await share.click();
    await expect.poll(() => page.evaluate(() => (window as unknown as { shared: { name: string; type: string; size: number }[][] }).shared.at(-1))).toEqual([{ name, type, size: expect.any(Number) }]);
  }
});
