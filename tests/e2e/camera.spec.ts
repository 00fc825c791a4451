// Live camera puppeteering, end to end in Chromium with its fake camera: the performer is a
// video this test makes (the astronaut's face warped by a known smile, with sensor noise),
// the photo it drives is another face (Marie Curie, cut from the Solvay photo). What a person
// would notice: the recorded take's mouth corners move as the performer's did, a still
// performer keeps the photo still, the camera goes off, and no request leaves the origin.
import { readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, expect, test, type Browser, type Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { loadCoreNode } from '../../web/src/core/node.js';
import { emptyDoc, placeAnchors, type Pair, type RecipeDoc } from '../../web/src/editor/document.ts';
import { landmarksToAnchors } from '../../web/src/face/anchors.ts';
import { expressionPose, faceFrame, toFace } from '../../web/src/face/presets.ts';
import { cropSquare, performerFrames, writeY4m } from '../helpers/performer.js';

const fixture = (name: string) => new URL(`../fixtures/${name}`, import.meta.url).pathname;
const FPS = 25;
/** The performer's frame: the astronaut's face and shoulders, as a webcam frames them. */
const CROP = { x: 96, y: 20, side: 256 };
const SIDE = 320;

const png = (name: string) => PNG.sync.read(readFileSync(fixture(name)));

/** Marie Curie's face from the Solvay photo, ×3 (tests/fixtures/README.md), as a PNG file. */
function curiePng(): Buffer {
  const s = png('solvay1927.png');
  const out = new PNG({ width: 450, height: 450 });
  out.data = Buffer.from(cropSquare(s.data, s.width, s.height, 486 - 75, 258 - 75, 150, 450));
  return PNG.sync.write(out);
}

interface Performer {
  file: string;
  /** The performer's mouth-corner moves at full smile, in their face units (u across, v down). */
  smile: Record<48 | 54, Pair>;
}

/** The performer: `hold` s neutral, then (if `smile`) a second to a full Happy, two held, a second back. */
async function makePerformer(name: string, smile: boolean, hold: number): Promise<Performer> {
  const core = await loadCoreNode();
  const photo = png('astronaut.png');
  const lm: Pair[] = JSON.parse(readFileSync(fixture('astronaut-landmarks.json'), 'utf8'));
  const doc: RecipeDoc = placeAnchors(emptyDoc(512, 512, 'performer'), landmarksToAnchors(lm, 512, 512), false);
  const neutral = doc.anchors.map((a) => [a.x, a.y] as Pair);
  const full = expressionPose(doc.anchors, neutral, [{ expression: 'happy', intensity: 1 }]);
  const at = (k: number) => new Float64Array(neutral.flatMap((p, i) => [p[0] + k * (full[i][0] - p[0]), p[1] + k * (full[i][1] - p[1])]));
  const ks: number[] = [];
  for (let j = 0; j < hold * FPS; j++) ks.push(0);
  if (smile) {
    for (let j = 1; j <= FPS; j++) ks.push(0.5 - 0.5 * Math.cos((Math.PI * j) / FPS));
    for (let j = 0; j < 2 * FPS; j++) ks.push(1);
    for (let j = FPS - 1; j >= 0; j--) ks.push(0.5 - 0.5 * Math.cos((Math.PI * j) / FPS));
  }
  const frames = performerFrames(core, photo, { ...doc, keyframes: [{ name: 'neutral' }] }, ks.map(at), CROP, SIDE, 6);
  const file = join(tmpdir(), `facewarp-performer-${name}.y4m`);
  writeY4m(file, SIDE, SIDE, FPS, frames);
  const f = faceFrame(new Map(lm.map((p, i) => [i, p] as [number, Pair])));
  const move = (lmi: number): Pair => {
    const i = doc.anchors.findIndex((a) => a.landmark === lmi);
    const [a, b] = [toFace(f, neutral[i]), toFace(f, full[i])];
    return [b[0] - a[0], b[1] - a[1]];
  };
  return { file, smile: { 48: move(48), 54: move(54) } };
}

async function launch(file: string): Promise<Browser> {
  return chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${file}`],
  });
}

type Recipe = { anchors: { x: number; y: number; landmark?: number }[]; keyframes: { name?: string; duration?: number; positions?: Pair[] }[] };

/** Curie's photo in a fresh app, Find face done by itself. */
async function openOnCurie(page: Page): Promise<void> {
  await page.goto('http://127.0.0.1:5173/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.evaluate(() => new Promise<void>((resolve) => {
    const r = indexedDB.deleteDatabase('facewarp');
    r.onsuccess = r.onerror = r.onblocked = () => resolve();
  }));
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByLabel('Upload photo').setInputFiles({ name: 'curie.png', mimeType: 'image/png', buffer: curiePng() });
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
}

async function exportRecipe(page: Page): Promise<Recipe> {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export recipe' }).click();
  return JSON.parse(readFileSync((await (await download).path())!, 'utf8'));
}

/** Live, and `seconds` recorded, then Stop. */
async function recordTake(page: Page, seconds: number): Promise<void> {
  await page.getByRole('button', { name: 'Use camera' }).click();
  await expect(page.locator('#camera-status')).toContainText('Live', { timeout: 30_000 });
  await page.getByRole('button', { name: 'Record' }).click();
  for (let j = 0; j < seconds * 4; j++) {
    await page.waitForTimeout(250);
    const e = await page.evaluate(() => (window as unknown as { __facewarp: { camera: { expression: number[][] | null } } }).__facewarp.camera.expression);
    if (e && process.env.DEBUG_CAMERA) console.log(j / 4, e[54].map((v) => v.toFixed(3)).join(','), e[48].map((v) => v.toFixed(3)).join(','), e[36].map((v) => v.toFixed(3)).join(','), e[57].map((v) => v.toFixed(3)).join(','));
  }
  await page.getByRole('button', { name: 'Stop', exact: true }).click();
  await expect(page.locator('#notice')).toContainText('Recorded', { timeout: 10_000 });
}

const liveTracks = (page: Page) => page.evaluate(() => (window as unknown as { __facewarp: { camera?: { liveTracks(): number } } }).__facewarp.camera?.liveTracks() ?? -1);

test.describe.configure({ mode: 'serial' });

test('a performer’s smile, recorded on another face: the mouth corners move the same way and as far (in eye distances), and no request leaves the origin', async () => {
  test.setTimeout(180_000);
  const performer = await makePerformer('smile', true, 5);
  const browser = await launch(performer.file);
  try {
    const page = await browser.newPage();
    const urls: string[] = [];
    page.on('request', (r) => urls.push(r.url()));
    await openOnCurie(page);
    // A whole loop of the performer's video (9 s) and a little more.
    await recordTake(page, 10);
    const r = await exportRecipe(page);
    const f = faceFrame(new Map(r.anchors.flatMap((a) => (a.landmark !== undefined ? [[a.landmark, [a.x, a.y] as Pair] as [number, Pair]] : []))));
    expect(r.keyframes.length).toBeGreaterThan(5);
    for (const corner of [48, 54] as const) {
      const i = r.anchors.findIndex((a) => a.landmark === corner);
      const src = toFace(f, [r.anchors[i].x, r.anchors[i].y]);
      const moves = r.keyframes.slice(1).map((k) => {
        const q = toFace(f, k.positions![i]);
        return [q[0] - src[0], q[1] - src[1]] as Pair;
      });
      // The furthest the corner went (the held smile), against the performer's.
      const far = moves.reduce((a, b) => (Math.hypot(...b) > Math.hypot(...a) ? b : a));
      const want = performer.smile[corner];
      console.log(`corner ${corner}: recorded (${far[0].toFixed(3)}, ${far[1].toFixed(3)}), performer (${want[0].toFixed(3)}, ${want[1].toFixed(3)}) eye distances`);
      // Up, and out to the side it is on.
      expect(far[1]).toBeLessThan(0);
      expect(Math.sign(far[0])).toBe(Math.sign(want[0]));
      expect(Math.abs(Math.hypot(...far) / Math.hypot(...want) - 1)).toBeLessThan(0.3);
    }
    // The camera is off once the take is in (no live track left).
    expect(await liveTracks(page)).toBe(0);
    const origin = 'http://127.0.0.1:5173';
    expect(urls.filter((u) => !u.startsWith(`${origin}/`) && !u.startsWith('data:') && !u.startsWith('blob:'))).toEqual([]);
  } finally {
    await browser.close();
  }
});

test('a still performer keeps the photo still: under half a pixel of jitter after smoothing', async () => {
  test.setTimeout(120_000);
  const performer = await makePerformer('still', false, 3);
  const browser = await launch(performer.file);
  try {
    const page = await browser.newPage();
    await openOnCurie(page);
    await recordTake(page, 4);
    const r = await exportRecipe(page);
    const lm = r.anchors.map((a, i) => [a, i] as const).filter(([a]) => a.landmark !== undefined);
    let worst = 0;
    for (const [a, i] of lm) for (const k of r.keyframes.slice(1)) worst = Math.max(worst, Math.hypot(k.positions![i][0] - a.x, k.positions![i][1] - a.y));
    console.log(`still performer: ${r.keyframes.length - 1} poses, furthest any landmark anchor went ${worst.toFixed(2)} px`);
    expect(worst).toBeLessThan(0.5);
  } finally {
    await browser.close();
  }
});

test('the camera off when the tab hides: its light goes out, and the page says so', async () => {
  test.setTimeout(120_000);
  const browser = await launch(join(tmpdir(), 'facewarp-performer-still.y4m'));
  try {
    const page = await browser.newPage();
    await openOnCurie(page);
    await page.getByRole('button', { name: 'Use camera' }).click();
    await expect(page.locator('#camera-status')).toContainText('Live', { timeout: 30_000 });
    expect(await liveTracks(page)).toBe(1);
    await page.evaluate(() => {
      Object.defineProperty(document, 'visibilityState', { value: 'hidden', configurable: true });
      document.dispatchEvent(new Event('visibilitychange'));
    });
    await expect(page.locator('#camera-status')).toContainText('turned off when this tab was hidden');
    expect(await liveTracks(page)).toBe(0);
    await expect(page.getByRole('button', { name: 'Use camera' })).toHaveAttribute('aria-pressed', 'false');
    await expect(page.locator('#self-view')).toBeHidden();
  } finally {
    await browser.close();
  }
});

test('a refused, missing, busy or absent camera each say so, and the project stays as it was', async ({ page }) => {
  test.setTimeout(120_000);
  await openOnCurie(page);
  const version = await page.locator('body').getAttribute('data-version');
  const before = await exportRecipe(page);
  const alert = page.locator('#alert');
  // This browser has no camera and no one to allow one: the real refusal first.
  await page.getByRole('button', { name: 'Use camera' }).click();
  await expect(alert).toContainText(/\((CAMERA_DENIED|NO_CAMERA)\)/, { timeout: 20_000 });
  for (const [name, code, words] of [['NotAllowedError', 'CAMERA_DENIED', 'allow the camera for this site'], ['NotFoundError', 'NO_CAMERA', 'No camera was found'], ['NotReadableError', 'CAMERA_BUSY', 'another app']] as const) {
    await page.evaluate((n) => {
      navigator.mediaDevices.getUserMedia = () => Promise.reject(new DOMException('refused', n));
    }, name);
    await page.getByRole('button', { name: 'Use camera' }).click();
    await expect(alert).toContainText(words);
    await expect(alert).toContainText(`(${code})`);
    await expect(page.getByRole('button', { name: 'Use camera' })).toHaveAttribute('aria-pressed', 'false');
  }
  expect(await page.locator('body').getAttribute('data-version')).toBe(version);
  expect(await exportRecipe(page)).toEqual(before);
  // Where the browser has no getUserMedia the control says why.
  await page.addInitScript(() => Object.defineProperty(navigator, 'mediaDevices', { value: undefined }));
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.getByRole('button', { name: 'Use camera' })).toHaveAttribute('title', /getUserMedia|secure page/);
  await page.getByRole('button', { name: 'Use camera' }).click();
  await expect(alert).toContainText('(CAMERA_UNSUPPORTED)');
});

test('Match a photo: the photo warped to a known pose gives that pose back on the landmark anchors', async ({ page }) => {
  test.setTimeout(120_000);
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  // The known pose: Surprise at 100 % (brows up, the jaw open).
  await page.getByLabel('Expression').selectOption('surprise');
  const known = await exportRecipe(page);
  const core = await loadCoreNode();
  const photo = png('astronaut.png');
  const r = core.Recipe.parse(JSON.stringify(known));
  const w = r.createWarper(new Uint8Array(photo.data));
  w.render(r.positionsAt(1)).free();
  const warped = new PNG({ width: photo.width, height: photo.height });
  warped.data = Buffer.from(w.output());
  w.free();
  r.free();
  // A new pose from the neutral, matched to the warped photo.
  await page.getByRole('button', { name: 'Keyframe 1: neutral' }).click();
  const chooser = page.waitForEvent('filechooser');
  await page.getByRole('button', { name: 'Match a photo' }).click();
  await (await chooser).setFiles({ name: 'surprised.png', mimeType: 'image/png', buffer: PNG.sync.write(warped) });
  await expect(page.locator('#notice')).toContainText('now has the expression of the face in surprised.png', { timeout: 60_000 });
  const matched = await exportRecipe(page);
  const k = matched.keyframes.findIndex((kf) => kf.name?.startsWith('matched'));
  expect(k).toBeGreaterThan(0);
  const errs: number[] = [];
  let moved = 0;
  known.anchors.forEach((a, i) => {
    if (a.landmark === undefined) return;
    const want = known.keyframes[1].positions![i];
    const got = matched.keyframes[k].positions![i];
    errs.push(Math.hypot(got[0] - want[0], got[1] - want[1]));
    moved = Math.max(moved, Math.hypot(want[0] - a.x, want[1] - a.y));
  });
  errs.sort((a, b) => a - b);
  console.log(`match: the pose moved anchors up to ${moved.toFixed(1)} px; error median ${errs[errs.length >> 1].toFixed(2)} px, 90th ${errs[Math.floor(errs.length * 0.9)].toFixed(2)}, worst ${errs.at(-1)!.toFixed(2)} px`);
  expect(errs[errs.length >> 1]).toBeLessThan(1);
});

test('on the built app (strict CSP): the camera drives the photo, a take records and exports, and every request stays on the origin', async () => {
  test.setTimeout(180_000);
  const browser = await launch(join(tmpdir(), 'facewarp-performer-smile.y4m'));
  try {
    const page = await browser.newPage();
    const urls: string[] = [];
    page.on('request', (r) => urls.push(r.url()));
    const BUILD = 'http://127.0.0.1:4174';
    await page.goto(`${BUILD}/`);
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
    await page.getByLabel('Upload photo').setInputFiles({ name: 'curie.png', mimeType: 'image/png', buffer: curiePng() });
    await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
    await recordTake(page, 3);
    await exportRecipe(page);
    const download = page.waitForEvent('download', { timeout: 90_000 });
    await page.getByRole('button', { name: 'Download GIF' }).click();
    await download;
    expect(urls.filter((u) => !u.startsWith(`${BUILD}/`) && !u.startsWith('data:') && !u.startsWith('blob:'))).toEqual([]);
    expect(urls.some((u) => u.endsWith('/face/face_landmark_68_model.bin'))).toBe(true);
  } finally {
    await browser.close();
  }
});

test('Match a photo with several faces: the person picks one, as with Find face', async ({ page }) => {
  test.setTimeout(120_000);
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByLabel('Upload photo').setInputFiles(fixture('astronaut.png'));
  await expect(page.locator('#notice')).toContainText('on landmarks', { timeout: 60_000 });
  const before = await page.locator('body').getAttribute('data-version');
  const chooser = page.waitForEvent('filechooser');
  await page.getByRole('button', { name: 'Match a photo' }).click();
  await (await chooser).setFiles(fixture('solvay1927.png'));
  const dialog = page.getByRole('dialog', { name: 'several faces' });
  await expect(dialog).toBeVisible({ timeout: 90_000 });
  const faces = dialog.getByRole('button', { name: /^Face \d+ of \d+$/ });
  expect(await faces.count()).toBeGreaterThan(10);
  // Cancel changes nothing; picking a face makes the pose.
  await dialog.getByRole('button', { name: 'Cancel' }).click();
  await expect(page.locator('#camera-status')).toContainText('No face picked');
  expect(await page.locator('body').getAttribute('data-version')).toBe(before);
  const again = page.waitForEvent('filechooser');
  await page.getByRole('button', { name: 'Match a photo' }).click();
  await (await again).setFiles(fixture('solvay1927.png'));
  await expect(dialog).toBeVisible({ timeout: 90_000 });
  await dialog.getByRole('button', { name: 'Face 3 of', exact: false }).click();
  await expect(page.locator('#notice')).toContainText('now has the expression of the face in solvay1927.png', { timeout: 60_000 });
  expect(await page.locator('body').getAttribute('data-version')).not.toBe(before);
});
