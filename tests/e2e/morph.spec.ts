// Morphing into a second photo, as a person does it: open the second photo, see both, put
// the anchors on its face (Find face, or by dragging), scrub the mix, play, download the GIF,
// undo, reload. The second photo is the astronaut mirrored, shifted and darkened: another
// face layout, with a known place for every landmark.
import { readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { grey, openApp, waitShown } from './helpers.ts';

const fixture = (name: string) => new URL(`../fixtures/${name}`, import.meta.url).pathname;
const W = 512;
const SHIFT = [14, -9];
const A = PNG.sync.read(readFileSync(fixture('astronaut.png')));
const B = new PNG({ width: W, height: W });
for (let y = 0; y < W; y++) for (let x = 0; x < W; x++) {
  const sx = Math.min(W - 1, Math.max(0, W - 1 - x + SHIFT[0]));
  const sy = Math.min(W - 1, Math.max(0, y - SHIFT[1]));
  for (let c = 0; c < 4; c++) B.data[(y * W + x) * 4 + c] = c === 3 ? 255 : Math.round(A.data[(sy * W + sx) * 4 + c] * 0.8 + (c === 2 ? 20 : 0));
}
const second = { name: 'mirrored.png', mimeType: 'image/png', buffer: PNG.sync.write(B) };
const greyOf = (img: PNG | { data: Uint8Array | number[] }, i: number) => Math.round(0.299 * img.data[4 * i] + 0.587 * img.data[4 * i + 1] + 0.114 * img.data[4 * i + 2]);
type Recipe = { anchors: { x: number; y: number; landmark?: number }[]; morph?: { anchors: [number, number][]; image: { width: number; height: number } } };

async function exportRecipe(page: Page): Promise<Recipe> {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export recipe' }).click();
  return JSON.parse(readFileSync((await (await download).path())!, 'utf8'));
}

/** Mean grey difference between the preview and a photo over a box of the photo. */
async function previewDiff(page: Page, img: PNG, box: [number, number, number, number]): Promise<number> {
  const g = await grey(page);
  const [x0, y0, x1, y1] = box;
  let sum = 0, n = 0;
  for (let y = y0; y < y1; y++) for (let x = x0; x < x1; x++, n++) sum += Math.abs(g[y * W + x] - greyOf(img, y * W + x));
  return sum / n;
}

const FACE: [number, number, number, number] = [180, 80, 330, 250];

test('morph into a second photo: both shown, mix, drag an anchor there, play, GIF from one photo to the other, undo, reload', async ({ page }) => {
  await openApp(page, { fresh: true, autoFind: false });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByRole('button', { name: 'Keyframe 2: surprised smile' }).click();
  await waitShown(page, 'pose');
  const before = await grey(page);
  await page.getByLabel('Morph into another photo…').setInputFiles(second);
  await expect(page.locator('#notice')).toContainText('Morphing into "mirrored.png" (512×512)');
  // Both photos in view, side by side at this width, and the preview.
  const pane = page.locator('#second-pane');
  await expect(pane).toBeVisible();
  const [src, sec] = [await page.locator('#source').boundingBox(), await page.locator('#second').boundingBox()];
  expect(sec!.x).toBeGreaterThan(src!.x + src!.width);
  expect(sec!.height).toBeGreaterThan(200);
  // Mix 0 is the first photo's pose as before; mix 100 the second photo (outside the face
  // its pixels, unwarped); halfway is neither.
  const mix = page.getByLabel('Mix');
  await mix.fill('0');
  await waitShown(page, 'pose');
  const g0 = await grey(page);
  expect(g0.filter((v, i) => Math.abs(v - before[i]) > 2).length).toBeLessThan(50);
  await mix.fill('100');
  await waitShown(page, 'pose');
  expect(await previewDiff(page, B, [0, 0, 120, 120])).toBeLessThan(1.5);
  expect(await previewDiff(page, A, FACE)).toBeGreaterThan(15);
  await mix.fill('50');
  await waitShown(page, 'pose');
  expect(await previewDiff(page, A, FACE)).toBeGreaterThan(5);
  expect(await previewDiff(page, B, FACE)).toBeGreaterThan(5);

  // Drag anchor 0 on the second photo 30 screen px to the right: it moves there, one undo step.
  const r0 = await exportRecipe(page);
  const m0 = r0.morph!;
  expect(m0.anchors).toHaveLength(r0.anchors.length);
  const ov = (await page.locator('#second-overlay').boundingBox())!;
  const k = ov.width / m0.image.width;
  const at = { x: ov.x + (m0.anchors[0][0] + 0.5) * k, y: ov.y + (m0.anchors[0][1] + 0.5) * k };
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  await page.mouse.move(at.x + 15, at.y, { steps: 3 });
  await page.mouse.move(at.x + 30, at.y, { steps: 3 });
  await page.mouse.up();
  const r1 = await exportRecipe(page);
  expect(r1.morph!.anchors[0][0] - m0.anchors[0][0]).toBeCloseTo(30 / k, 0);
  expect(r1.morph!.anchors.slice(1)).toEqual(m0.anchors.slice(1));
  // Clicked (no move: nothing changes), the arrow keys move it (Shift: 10 px).
  await page.mouse.click(at.x + 30, at.y);
  await expect(page.locator('#second-overlay')).toBeFocused();
  await page.keyboard.press('Shift+ArrowDown');
  expect((await exportRecipe(page)).morph!.anchors[0][1] - r1.morph!.anchors[0][1]).toBeCloseTo(10, 5);
  await page.getByRole('button', { name: 'Undo' }).click();
  await page.getByRole('button', { name: 'Undo' }).click();
  expect((await exportRecipe(page)).morph!.anchors).toEqual(m0.anchors);

  // The GIF goes from the first photo to the second (ping-pong: and back).
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await page.getByRole('button', { name: 'Download GIF' }).click();
  const gif = new GifReader(readFileSync((await (await download).path())!));
  const n = gif.numFrames();
  const frame = (f: number) => {
    const px = new Uint8Array(gif.width * gif.height * 4);
    gif.decodeAndBlitFrameRGBA(f, px);
    return { data: px };
  };
  const cornerDiff = (f: { data: Uint8Array }, img: PNG) => {
    let s = 0;
    for (let y = 0; y < 100; y++) for (let x = 0; x < 100; x++) s += Math.abs(greyOf(f, y * W + x) - greyOf(img, y * W + x));
    return s / 1e4;
  };
  // Ping-pong: frames 0 … N−1 … 1, so the last frame (t = 1) is at n / 2.
  const half = Math.floor(n / 2);
  // (Within the dithering of one palette for both photos.)
  expect(cornerDiff(frame(0), A)).toBeLessThan(6);
  expect(cornerDiff(frame(0), B)).toBeGreaterThan(10);
  expect(cornerDiff(frame(half), B)).toBeLessThan(6);
  expect(cornerDiff(frame(half), A)).toBeGreaterThan(10);

  // Saved with both photos: a reload opens the morph as it was.
  await page.waitForTimeout(1500);
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(pane).toBeVisible();
  expect((await exportRecipe(page)).morph!.anchors).toEqual(m0.anchors);
  // Remove, and Undo brings it back.
  await page.getByRole('button', { name: 'Remove second photo' }).click();
  await expect(pane).toBeHidden();
  expect((await exportRecipe(page)).morph).toBeUndefined();
  await page.getByRole('button', { name: 'Undo' }).click();
  await expect(pane).toBeVisible();
});

test('Find face on both photos: the second photo gets the same landmarks on its own face', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  await page.getByLabel('Morph into another photo…').setInputFiles(second);
  await expect(page.locator('#notice')).toContainText(/Put \d+ of \d+ anchors on the second photo's face/, { timeout: 60_000 });
  const r = await exportRecipe(page);
  const m = r.morph!;
  expect(m.anchors).toHaveLength(r.anchors.length);
  // Each landmark lands where its mirror partner's landmark is on photo A, mirrored and shifted.
  const MIRROR: Record<number, number> = { 36: 45, 45: 36, 39: 42, 42: 39, 48: 54, 54: 48, 30: 30, 8: 8 };
  for (const [l, partner] of Object.entries(MIRROR)) {
    const i = r.anchors.findIndex((a) => a.landmark === Number(l));
    const j = r.anchors.findIndex((a) => a.landmark === partner);
    const want = [W - 1 - r.anchors[j].x + SHIFT[0], r.anchors[j].y + SHIFT[1]];
    expect(Math.hypot(m.anchors[i][0] - want[0], m.anchors[i][1] - want[1]), `landmark ${l}`).toBeLessThan(8);
  }
  // Halfway, the morph does not fold.
  await expect(page.locator('#warning')).toBeHidden();
});

test('anchors placed by hand are carried to the second photo by the faces found on both', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  const r0 = await exportRecipe(page);
  expect(r0.anchors.some((a) => a.landmark !== undefined)).toBe(false);
  await page.getByLabel('Morph into another photo…').setInputFiles(second);
  await expect(page.locator('#notice')).toContainText(`Carried the ${r0.anchors.length} anchors to the second photo's face`, { timeout: 60_000 });
  const m = (await exportRecipe(page)).morph!;
  // Photo B is A mirrored: a point of A's face lands where its mirror image about the face's
  // axis is, mirrored with the photo: p + (W − 1 − 2·axis + shift, shift).
  const LM: [number, number][] = JSON.parse(readFileSync(fixture('astronaut-landmarks.json'), 'utf8'));
  const axis = [27, 28, 29, 30, 33, 51, 57, 8].reduce((s, i) => s + LM[i][0], 0) / 8;
  const iod = Math.hypot(LM[36][0] - LM[45][0], LM[36][1] - LM[45][1]);
  const near = r0.anchors.map((a, i) => [a, i] as const).filter(([a]) => Math.hypot(a.x - axis, a.y - LM[30][1]) < 1.2 * iod);
  expect(near.length).toBeGreaterThan(10);
  for (const [a, i] of near) {
    const want = [a.x + W - 1 - 2 * axis + SHIFT[0], a.y + SHIFT[1]];
    expect(Math.hypot(m.anchors[i][0] - want[0], m.anchors[i][1] - want[1]), `anchor ${i}`).toBeLessThan(0.12 * iod);
  }
});
