// "Find face" and the expression presets, as a person uses them, on the real photos.
// Every request the page makes is logged and must stay on the page's own origin. (Past 400
// lines: one test per kind of photo a person brings to Find face, sharing this file's
// helpers.)
import { readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { openApp } from './helpers.ts';

const fixture = (name: string) => new URL(`../fixtures/${name}`, import.meta.url).pathname;
type Recipe = { anchors: { x: number; y: number; landmark?: number }[]; keyframes: { name?: string; positions?: [number, number][] }[] };

function logRequests(page: Page): string[] {
  const urls: string[] = [];
  page.on('request', (r) => urls.push(r.url()));
  return urls;
}

function expectSameOrigin(page: Page, urls: string[]): void {
  const origin = new URL(page.url()).origin;
  const away = urls.filter((u) => !u.startsWith(`${origin}/`) && !u.startsWith('data:') && !u.startsWith('blob:'));
  expect(away, `requests that left ${origin}`).toEqual([]);
  // The model really was loaded from here.
  expect(urls.some((u) => u.endsWith('/face/face_landmark_68_model.bin'))).toBe(true);
}

async function exportRecipe(page: Page): Promise<Recipe> {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export recipe' }).click();
  return JSON.parse(readFileSync((await (await download).path())!, 'utf8'));
}

async function findFaceReplacing(page: Page): Promise<void> {
  await page.getByRole('button', { name: 'Find face' }).click();
  // The sample already has hand-placed anchors: the app asks before replacing them.
  await page.getByRole('button', { name: 'Replace anchors' }).click({ timeout: 60_000 });
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 30_000 });
}

const byLandmark = (r: Recipe, k: number) => {
  const pos = r.keyframes[k].positions ?? r.anchors.map((a) => [a.x, a.y] as [number, number]);
  const out = new Map<number, [number, number]>();
  r.anchors.forEach((a, i) => a.landmark !== undefined && out.set(a.landmark, pos[i]));
  return out;
};

test('Find face places 68 landmark anchors on the astronaut; happy and surprise move them as they should', async ({ page }) => {
  const urls = logRequests(page);
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  // Nothing of the face model is loaded until it is asked for.
  expect(urls.filter((u) => new URL(u).pathname.startsWith('/face/') || /face-api|detect\.ts/.test(u))).toEqual([]);
  await findFaceReplacing(page);
  const r = await exportRecipe(page);
  const lm = byLandmark(r, 0);
  expect(lm.size).toBe(68);
  const nose = lm.get(30)!;
  expect(Math.hypot(nose[0] - 223, nose[1] - 128)).toBeLessThan(4);
  // Still anchors hold hair and background: some above the brows, some outside the jaw.
  expect(r.anchors.filter((a) => a.landmark === undefined).length).toBeGreaterThanOrEqual(12);

  await page.getByLabel('Expression').selectOption({ label: 'Happy' });
  await expect(page.locator('#pose-name')).toContainText('happy');
  const happy = await exportRecipe(page);
  const n0 = byLandmark(happy, 0);
  const h = byLandmark(happy, 1);
  // Lip corners 48 (image left) and 54 (image right): up, and outwards.
  expect(h.get(48)![0]).toBeLessThan(n0.get(48)![0] - 2);
  expect(h.get(48)![1]).toBeLessThan(n0.get(48)![1] - 2);
  expect(h.get(54)![0]).toBeGreaterThan(n0.get(54)![0] + 2);
  expect(h.get(54)![1]).toBeLessThan(n0.get(54)![1] - 2);
  // One choice made the animation neutral → happy → neutral (ping-pong over two poses).
  expect(happy.keyframes).toHaveLength(2);

  // Half intensity moves the corners about half as far.
  const slider = page.getByLabel('Intensity');
  await slider.fill('50');
  await expect(page.locator('#intensity-out')).toHaveText('50 %');
  const half = byLandmark(await exportRecipe(page), 1);
  const dy = (m: Map<number, [number, number]>) => n0.get(48)![1] - m.get(48)![1];
  expect(dy(half) / dy(h)).toBeGreaterThan(0.4);
  expect(dy(half) / dy(h)).toBeLessThan(0.6);
  await slider.fill('100');

  await page.getByLabel('Expression').selectOption({ label: 'Surprise' });
  await expect(page.locator('#pose-name')).toContainText('surprise');
  const s = byLandmark(await exportRecipe(page), 1);
  for (const brow of [19, 24]) expect(s.get(brow)![1]).toBeLessThan(n0.get(brow)![1] - 2);
  expect(s.get(8)![1]).toBeGreaterThan(n0.get(8)![1] + 6); // the chin: jaw open
  // Surprise replaced happy (not added to it): the lip corners are back near neutral height.
  expect(Math.abs(s.get(48)![1] - n0.get(48)![1])).toBeLessThan(3);

  // Combined: happy on top of surprise.
  await page.getByRole('button', { name: 'Combine another' }).click();
  await page.getByLabel('Expression').selectOption({ label: 'Happy' });
  await expect(page.locator('#expr-mix')).toContainText('Surprise 100 % + Happy 100 %');
  const both = byLandmark(await exportRecipe(page), 1);
  expect(both.get(8)![1]).toBeGreaterThan(n0.get(8)![1] + 6);
  expect(both.get(54)![0]).toBeGreaterThan(n0.get(54)![0] + 2);

  // Every moved anchor stays editable; undo steps back through the choices.
  await page.getByRole('button', { name: 'Undo' }).click();
  await expect(page.locator('#pose-name')).toContainText('surprise');
  await expect(page.getByRole('alert')).toBeHidden();
  expectSameOrigin(page, urls);
});

test('the main job in three clicks after the file is chosen: the face is found by itself, one chip, Download GIF; the mouth moves, the background does not', async ({ page }) => {
  const urls = logRequests(page);
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  let clicks = 0;
  const click = async (what: ReturnType<Page['locator']>, timeout?: number) => {
    clicks++;
    await what.click({ timeout });
  };
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  // Nothing of the sample comes along, and the face is being looked for, on the photo.
  await expect(page.locator('#photo-banner')).toContainText('Finding the face');
  const banner = (await page.locator('#photo-banner').boundingBox())!;
  const source = (await page.locator('.viewport[data-view="source"]').boundingBox())!;
  expect(banner.y).toBeGreaterThanOrEqual(source.y);
  expect(banner.y + banner.height).toBeLessThanOrEqual(source.y + source.height);
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await expect(page.locator('#photo-banner')).toBeHidden();
  const r = await exportRecipe(page);
  expect(r.anchors.every((a) => a.x <= 512 && a.y <= 512)).toBe(true);
  expect(r.anchors.filter((a) => a.landmark !== undefined)).toHaveLength(68);
  await click(page.locator('.chip[data-expression="happy"]'), 30_000);
  // It plays at once.
  await expect(page.getByRole('button', { name: 'Pause' })).toBeVisible();
  await page.getByLabel('Dithering').selectOption('none');
  const download = page.waitForEvent('download', { timeout: 90_000 });
  await click(page.getByRole('button', { name: 'Download GIF' }));
  const bytes = readFileSync((await (await download).path())!);
  expect(clicks).toBeLessThanOrEqual(3);
  const g = new GifReader(new Uint8Array(bytes));
  expect(g.numFrames()).toBeGreaterThan(10);
  const frame = (i: number) => {
    const px = new Uint8Array(g.width * g.height * 4);
    for (let k = 0; k <= i; k++) g.decodeAndBlitFrameRGBA(k, px);
    return px;
  };
  const first = frame(0);
  const mid = frame(Math.floor(g.numFrames() / 2));
  const diffIn = (x0: number, y0: number, x1: number, y1: number) => {
    let n = 0;
    for (let y = y0; y < y1; y++) for (let x = x0; x < x1; x++) {
      const i = (y * g.width + x) * 4;
      if (Math.abs(first[i] - mid[i]) + Math.abs(first[i + 1] - mid[i + 1]) + Math.abs(first[i + 2] - mid[i + 2]) > 24) n++;
    }
    return n;
  };
  expect(diffIn(195, 135, 255, 165)).toBeGreaterThan(100); // mouth
  expect(diffIn(0, 300, 512, 512)).toBe(0); // body and background
  expect(diffIn(0, 0, 512, 30)).toBe(0);
  expectSameOrigin(page, urls);
});

test('on the group photo the faces are offered on the photo itself; clicking one places anchors on it', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Upload photo').setInputFiles(fixture('solvay1927.png'));
  const banner = page.locator('#photo-banner');
  await expect(banner).toContainText(/Found \d+ faces: click the one/, { timeout: 60_000 });
  const faces = page.getByRole('button', { name: /^Face \d+ of \d+$/ });
  expect(await faces.count()).toBeGreaterThanOrEqual(5);
  // The prompt is over the photo, where the boxes are.
  const vp = page.locator('.viewport[data-view="source"]');
  const v0 = (await vp.boundingBox())!, b0 = (await banner.boundingBox())!;
  expect(b0.y).toBeGreaterThanOrEqual(v0.y);
  expect(b0.y + b0.height).toBeLessThanOrEqual(v0.y + v0.height);
  const third = faces.nth(2);
  // Positions relative to the source view (the page reflows when the notice appears).
  const rel = async (r: { x: number; y: number; width: number; height: number }) => {
    const v = (await vp.boundingBox())!;
    return { x: r.x - v.x, y: r.y - v.y, width: r.width, height: r.height };
  };
  const box = await rel((await third.boundingBox())!);
  await third.click();
  // A new photo has no anchors to keep: nothing is asked.
  await expect(page.locator('#notice')).toContainText('on landmarks');
  await expect(page.locator('#face-choice')).not.toBeVisible();
  await expect(faces).toHaveCount(0);
  await expect(banner).toBeHidden();
  // The nose-tip anchor sits inside the box that was clicked.
  const nose = await rel((await page.locator('[data-view="source"] [data-anchor][title*="landmark 30)"]').boundingBox())!);
  const cx = nose.x + nose.width / 2, cy = nose.y + nose.height / 2;
  expect(cx).toBeGreaterThan(box.x);
  expect(cx).toBeLessThan(box.x + box.width);
  expect(cy).toBeGreaterThan(box.y);
  expect(cy).toBeLessThan(box.y + box.height);
});

test('a photo with no face says so, and Find face on it leaves the anchors placed by hand as they were', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  // A 256×256 smooth gradient: no face anywhere.
  await page.getByLabel('Upload photo').setInputFiles({ name: 'gradient.png', mimeType: 'image/png', buffer: gradientPng() });
  await expect(page.getByRole('alert')).toContainText('No face was found', { timeout: 60_000 });
  await expect(page.locator('#anchor-count')).toHaveText('0');
  await expect(page.locator('#photo-banner')).toBeHidden();
  // One anchor by hand, then Find face again: it stays.
  await page.locator('#source').dblclick({ position: { x: 100, y: 100 } });
  await expect(page.locator('#anchor-count')).toHaveText('1');
  await page.getByRole('button', { name: 'Find face' }).click();
  await expect(page.getByRole('alert')).toContainText('No face was found', { timeout: 60_000 });
  await expect(page.locator('#anchor-count')).toHaveText('1');
  await expect(page.locator('#expression')).toBeDisabled();
});

function gradientPng(): Buffer {
  const p = new PNG({ width: 256, height: 256 });
  for (let i = 0; i < 256 * 256; i++) {
    p.data[i * 4] = i % 256;
    p.data[i * 4 + 1] = (i >> 8) & 255;
    p.data[i * 4 + 2] = 128;
    p.data[i * 4 + 3] = 255;
  }
  return PNG.sync.write(p);
}

test('the built app finds the face under the strict Content-Security-Policy, from its own origin only', async ({ page }) => {
  const urls = logRequests(page);
  const errors: string[] = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  page.on('pageerror', (e) => errors.push(e.message));
  const res = await openApp(page, { fresh: true, url: 'http://127.0.0.1:4174/' });
  expect(res!.headers()['content-security-policy']).toContain("script-src 'self' 'wasm-unsafe-eval'");
  const violations = page.evaluate(() => new Promise<string[]>((resolve) => {
    const seen: string[] = [];
    document.addEventListener('securitypolicyviolation', (e) => seen.push(`${e.violatedDirective} ${e.blockedURI}`));
    setTimeout(() => resolve(seen), 8000);
  }));
  await findFaceReplacing(page);
  await page.getByLabel('Expression').selectOption('surprise');
  await expect(page.locator('#pose-name')).toContainText('surprise');
  expect(await violations).toEqual([]);
  expect(errors).toEqual([]);
  expectSameOrigin(page, urls);
});

test('Find face runs off the page’s thread: on the group photo no task blocks the page over 100 ms; it says which part it is on', async ({ page }) => {
  test.setTimeout(120_000);
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.evaluate(() => {
    const w = window as unknown as { longTasks: number[] };
    w.longTasks = [];
    new PerformanceObserver((list) => { for (const e of list.getEntries()) w.longTasks.push(e.duration); }).observe({ type: 'longtask' });
  });
  const parts: string[] = [];
  const watch = setInterval(() => void page.locator('#photo-banner').textContent().then((t) => t && /part \d+ of \d+/.test(t) && parts.push(t)).catch(() => {}), 150);
  // Opening the photo starts the search by itself.
  await page.getByLabel('Upload photo').setInputFiles(fixture('solvay1927.png'));
  await expect(page.locator('#photo-banner')).toContainText(/Found \d+ faces/, { timeout: 90_000 });
  clearInterval(watch);
  // The photo's own decoding counts too: the whole way from the file to the faces.
  const longest = await page.evaluate(() => Math.max(0, ...(window as unknown as { longTasks: number[] }).longTasks));
  expect(longest).toBeLessThan(100);
  expect(parts.length).toBeGreaterThan(0);
});

test('Find face can be cancelled while it looks, and picking a face can be cancelled; nothing changes', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Upload photo').setInputFiles(fixture('solvay1927.png'));
  await expect(page.locator('#photo-banner')).toContainText('Finding the face');
  await page.locator('#find-cancel').click();
  await expect(page.locator('#status')).toHaveText('Find face cancelled.');
  await expect(page.locator('#photo-banner')).toBeHidden();
  await expect(page.locator('.faces .face-box')).toHaveCount(0);
  await expect(page.locator('#anchor-count')).toHaveText('0');
  // And it works again afterwards; Escape leaves the picking.
  await page.getByRole('button', { name: 'Find face' }).click();
  await expect(page.locator('#photo-banner')).toContainText(/Found \d+ faces/, { timeout: 90_000 });
  await page.keyboard.press('Escape');
  await expect(page.locator('#photo-banner')).toBeHidden();
  await expect(page.locator('.faces .face-box')).toHaveCount(0);
  await expect(page.locator('#anchor-count')).toHaveText('0');
  // Undo brings back the project before the photo: the sample with its anchors.
  await page.getByRole('button', { name: 'Undo' }).click();
  await expect(page.locator('#anchor-count')).toHaveText('37');
});

test('a face that fills the frame, its chin and hair cut by the edges, is found (looked at again with a margin)', async ({ page }) => {
  // The astronaut cropped tight around her landmarks.
  const lm: [number, number][] = JSON.parse(readFileSync(fixture('astronaut-landmarks.json'), 'utf8'));
  const src = PNG.sync.read(readFileSync(fixture('astronaut.png')));
  const x0 = Math.round(Math.min(...lm.map((p) => p[0]))) + 4, x1 = Math.round(Math.max(...lm.map((p) => p[0]))) - 4;
  const y0 = Math.round(Math.min(...lm.map((p) => p[1]))) - 2, y1 = Math.round(Math.max(...lm.map((p) => p[1]))) - 6;
  const crop = new PNG({ width: x1 - x0, height: y1 - y0 });
  for (let y = 0; y < crop.height; y++) src.data.copy(crop.data, y * crop.width * 4, ((y + y0) * 512 + x0) * 4, ((y + y0) * 512 + x1) * 4);
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  // Seen as it is, the detector misses it; the retry with a margin is what finds it.
  const said: string[] = [];
  await page.exposeFunction('sayBanner', (t: string) => said.push(t));
  await page.evaluate(() => new MutationObserver(() => (window as unknown as { sayBanner(t: string): void }).sayBanner(document.getElementById('photo-banner')!.textContent ?? '')).observe(document.getElementById('photo-banner')!, { childList: true, characterData: true, subtree: true }));
  await page.getByLabel('Upload photo').setInputFiles({ name: 'tight.png', mimeType: 'image/png', buffer: PNG.sync.write(crop) });
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await expect(page.getByRole('alert')).toBeHidden();
  expect(said.some((t) => t.includes('with a margin around the photo'))).toBe(true);
});

test('a face the photo’s edge cuts through (its top through the eyes, its side through the nose): its anchors sit on it, and the expressions apply', async ({ page }) => {
  // The sample cropped two ways. Before, the first crop's every expression failed (“landmark
  // 36 is missing”: the face was measured by its eyes only) and the second one's anchors all
  // landed on its one eye (the detector's box there was not a face; the landmark net's fit
  // collapsed into a quarter of it).
  const lm: [number, number][] = JSON.parse(readFileSync(fixture('astronaut-landmarks.json'), 'utf8'));
  const iod = Math.hypot(lm[42][0] - lm[39][0], lm[42][1] - lm[39][1]) * 1.6;
  const src = PNG.sync.read(readFileSync(fixture('astronaut.png')));
  const cropOf = (x0: number, y0: number, w: number, h: number) => {
    const crop = new PNG({ width: w, height: h });
    for (let y = 0; y < h; y++) src.data.copy(crop.data, y * w * 4, ((y + y0) * 512 + x0) * 4, ((y + y0) * 512 + x0 + w) * 4);
    return PNG.sync.write(crop);
  };
  for (const [name, x0, y0] of [['through-the-eyes.png', 130, 100], ['through-the-nose.png', 222, 40]] as const) {
    await openApp(page, { fresh: true });
    await page.getByRole('button', { name: 'Pause' }).click();
    await page.getByLabel('Upload photo').setInputFiles({ name, mimeType: 'image/png', buffer: cropOf(x0, y0, 290, 290) });
    await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
    const r = await exportRecipe(page);
    const placed = byLandmark(r, 0);
    // Most of the face is still there, and each anchor on a landmark sits where Find face
    // puts that landmark on the whole photo (a fifth of the eye distance or less).
    expect(placed.size, name).toBeGreaterThan(20);
    for (const [k, [x, y]] of placed) expect(Math.hypot(x + x0 - lm[k][0], y + y0 - lm[k][1]) / iod, `${name}: landmark ${k}`).toBeLessThan(0.2);
    // Happy applies: no error, the chip's thumbnail is this face, the mouth corners rise.
    const chip = page.locator('.chip[data-expression="happy"]');
    await expect.poll(() => chip.locator('canvas').evaluate((c: HTMLCanvasElement) => Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data).some((v, i) => i % 4 === 0 && v > 0)), { timeout: 15_000 }).toBe(true);
    await chip.click();
    await expect(page.getByRole('button', { name: 'Keyframe 2: happy' })).toBeVisible();
    await expect(page.getByRole('alert')).toBeHidden();
    const happy = byLandmark(await exportRecipe(page), 1);
    const corners = [48, 54].filter((k) => placed.has(k));
    expect(corners.length, name).toBeGreaterThan(0);
    for (const k of corners) expect(happy.get(k)![1], `${name}: corner ${k}`).toBeLessThan(placed.get(k)![1] - 1);
  }
});

test('after Replace, names follow the expressions: no stale "surprised smile" pose or project name', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await findFaceReplacing(page);
  await expect(page.getByRole('button', { name: 'Keyframe 2: pose 1' })).toBeVisible();
  await page.getByLabel('Expression').selectOption('anger');
  await expect(page.getByRole('button', { name: 'Keyframe 2: anger' })).toBeVisible();
  const r = await exportRecipe(page) as Recipe & { name?: string };
  expect(r.name).toBe('astronaut: anger');
  expect(r.keyframes[1].name).toBe('anger');
});

test('expression chips: this face making each expression; one press applies it and plays', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  // No chips before the face has its landmark anchors.
  await expect(page.locator('.chips')).toBeHidden();
  await findFaceReplacing(page);
  await expect(page.locator('.chips')).toBeVisible();
  const chip = (key: string) => page.locator(`.chip[data-expression="${key}"]`);
  await expect(page.locator('.chip[data-expression]')).toHaveCount(9);
  // The thumbnails are this face, and differ from one expression to another.
  const thumb = (key: string) => chip(key).locator('canvas').evaluate((c: HTMLCanvasElement) => Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 4 === 0)));
  await expect.poll(async () => (await thumb('disgust')).some((v) => v > 0), { timeout: 15_000 }).toBe(true);
  const [happy, surprise] = [await thumb('happy'), await thumb('surprise')];
  expect(happy.some((v) => v > 0)).toBe(true);
  expect(happy.filter((v, i) => Math.abs(v - surprise[i]) > 8).length).toBeGreaterThan(100);
  await chip('happy').click();
  await expect(page.getByRole('button', { name: 'Keyframe 2: happy' })).toBeVisible();
  await expect(chip('happy')).toHaveAttribute('aria-pressed', 'true');
  await expect(page.getByRole('button', { name: 'Pause' })).toBeVisible();
});

test('first-run tips: one at a time beside its step, gone once done or dismissed, and not back after a reload', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  const tip = page.getByRole('complementary', { name: 'Tip' });
  await expect(tip).toContainText('your own portrait');
  // In the source pane, above the photo.
  expect(await tip.evaluate((el) => !!el.closest('.pane') && el.nextElementSibling?.matches('.viewport[data-view="source"]'))).toBe(true);
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await expect(tip).toContainText('Pick an expression');
  expect(await tip.evaluate((el) => el.nextElementSibling?.classList.contains('chips'))).toBe(true);
  await page.locator('.chip[data-expression="happy"]').click();
  await expect(tip).toContainText('Download GIF saves the animation');
  expect(await tip.evaluate((el) => !!el.closest('.action-bar'))).toBe(true);
  await tip.getByRole('button', { name: 'Got it' }).click();
  await expect(tip).toBeHidden();
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(tip).toBeHidden();
});

test('"Hide tips" ends the tips for good', async ({ page }) => {
  await openApp(page, { fresh: true });
  const tip = page.getByRole('complementary', { name: 'Tip' });
  await tip.getByRole('button', { name: 'Hide tips' }).click();
  await expect(tip).toBeHidden();
  await page.getByRole('button', { name: 'Find face' }).click();
  await page.getByRole('button', { name: 'Replace anchors' }).click({ timeout: 60_000 });
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 30_000 });
  await expect(tip).toBeHidden();
});
