import { expect, type Page, type Response } from '@playwright/test';
import { readFileSync } from 'node:fs';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';

/** Open the app (the dev server, or `url`), optionally without a saved project, and
 * optionally with "Find faces in new photos" turned off (for tests about something else:
 * the face model would load on every upload); the first navigation's response is returned
 * (for its headers). */
export async function openApp(page: Page, opts: { fresh?: boolean; url?: string; autoFind?: boolean } = {}): Promise<Response | null> {
  if (opts.autoFind === false) await page.addInitScript(() => localStorage.setItem('facewarp.autoFind', 'off'));
  const res = await page.goto(opts.url ?? '/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  if (opts.fresh) {
    // Start from the sample, not from what an earlier test autosaved.
    await page.evaluate(() => new Promise<void>((resolve) => {
      const r = indexedDB.deleteDatabase('facewarp');
      r.onsuccess = r.onerror = r.onblocked = () => resolve();
    }));
    await page.reload();
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  }
  return res;
}

/** Import the sample's recipe (scaled to the photo in hand, as Import does). */
export async function importSample(page: Page): Promise<void> {
  const { readFileSync } = await import('node:fs');
  const buffer = readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url));
  await page.getByLabel('Import recipe').setInputFiles({ name: 'astronaut.recipe.json', mimeType: 'application/json', buffer });
  await expect(page.locator('#notice')).toContainText('Imported "astronaut.recipe.json"');
}

/** The sample's recipe (512×512) made for a `width`×`height` photo: every point scaled
 * across and down apart (for a photo of another shape, where the sample's own is refused). */
export function sampleRecipeFor(width: number, height: number): Record<string, unknown> {
  const doc = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
  const at = ([x, y]: number[]) => [(x * width) / doc.image.width, (y * height) / doc.image.height];
  return {
    ...doc,
    image: { width, height },
    anchors: doc.anchors.map((a: { x: number; y: number }) => { const [x, y] = at([a.x, a.y]); return { ...a, x, y }; }),
    keyframes: doc.keyframes.map((k: { positions?: number[][] }) => (k.positions ? { ...k, positions: k.positions.map(at) } : k)),
  };
}

/** Wait until the preview shows `what` ("pose", or a frame index) for the current document version. */
export async function waitShown(page: Page, what: string | number): Promise<void> {
  await expect.poll(async () => page.evaluate((w) => {
    const v = document.body.dataset.version ?? '0';
    return (document.getElementById('preview') as HTMLCanvasElement).dataset.frame === `${w}@${v}`;
  }, String(what)), { timeout: 15_000 }).toBe(true);
}

/** Grey levels of a canvas, as the person sees them. */
export async function grey(page: Page, id = 'preview'): Promise<number[]> {
  return page.evaluate((cid) => {
    const c = document.getElementById(cid) as HTMLCanvasElement;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const out: number[] = [];
    for (let i = 0; i < d.length; i += 4) out.push(Math.round(0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2]));
    return out;
  }, id);
}

export async function canvasSize(page: Page, id = 'preview'): Promise<{ width: number; height: number }> {
  return page.evaluate((cid) => {
    const c = document.getElementById(cid) as HTMLCanvasElement;
    return { width: c.width, height: c.height };
  }, id);
}

export function changedCount(a: number[], b: number[]): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) n++;
  return n;
}

/** A JPEG of a 300×200 test card with an EXIF APP1 segment saying Orientation = `o` (6: rotate 90° cw). */
export function rotatedJpeg(o = 6): Buffer {
  const w = 300, h = 200;
  const data = Buffer.alloc(w * h * 4);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    const i = (y * w + x) * 4;
    // Red in the top-left quarter, so the rotation is visible too.
    data[i] = x < w / 2 && y < h / 2 ? 230 : 40;
    data[i + 1] = 60;
    data[i + 2] = x >= w / 2 ? 200 : 50;
    data[i + 3] = 255;
  }
  const jpg = jpeg.encode({ width: w, height: h, data }, 90).data;
  const tiff = Buffer.from([0x49, 0x49, 0x2a, 0x00, 0x08, 0x00, 0x00, 0x00, 0x01, 0x00, 0x12, 0x01, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00, o, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00]);
  const payload = Buffer.concat([Buffer.from('Exif\0\0', 'binary'), tiff]);
  const app1 = Buffer.concat([Buffer.from([0xff, 0xe1, (payload.length + 2) >> 8, (payload.length + 2) & 255]), payload]);
  return Buffer.concat([jpg.subarray(0, 2), app1, jpg.subarray(2)]);
}

/** A morph of the sample, 512²: photo A the astronaut (`a`, its file), photo B A mirrored
 * and darkened (`b`), and the recipe from one to the other, its second photo at `src` (none
 * named without it). */
export function morphFixture(): { W: number; A: PNG; B: PNG; a: Buffer; b: Buffer; recipe: (src?: string) => string } {
  const a = readFileSync(new URL('../fixtures/astronaut.png', import.meta.url));
  const A = PNG.sync.read(a);
  const W = 512;
  const B = new PNG({ width: W, height: W });
  for (let i = 0; i < W * W; i++) {
    const x = i % W, y = Math.floor(i / W);
    for (let c = 0; c < 4; c++) B.data[i * 4 + c] = c === 3 ? 255 : Math.round(A.data[(y * W + W - 1 - x) * 4 + c] * 0.7);
  }
  const sample = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
  const anchors = sample.anchors.map((p: { x: number; y: number }) => ({ x: p.x, y: p.y }));
  const recipe = (src?: string) => JSON.stringify({
    format: 'facewarp-recipe', version: 1, image: { width: W, height: W }, anchors, keyframes: [{}, { duration: 0.16 }], animation: { fps: 25, loop: 'once' },
    morph: { image: { ...(src ? { src } : {}), width: W, height: W }, anchors: anchors.map((p: { x: number; y: number }) => [W - 1 - p.x, p.y]) },
  });
  return { W, A, B, a, b: PNG.sync.write(B), recipe };
}
