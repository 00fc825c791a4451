// A <face-warp> draws its frames at the size it shows at on the screen (in device pixels,
// never above its photo's), keeps the place on the page a photo-sized canvas would take,
// and follows its size when the page resizes it, the animation carrying on; an
// interactive one's points are laid out for the size it shows at. (Past 400 lines: one
// test per size-related thing a host page or a visitor sees, sharing this file's page.)
import { expect, test, type Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { morphFixture, rotatedJpeg, sampleRecipeFor } from './helpers.ts';

const BUILD = 'http://127.0.0.1:4174';
const SAMPLE = 'src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json"';

async function open(page: Page, body: string): Promise<void> {
  await page.route(`${BUILD}/size-test.html`, (route) => route.fulfill({
    contentType: 'text/html',
    body: `<!doctype html><meta charset="utf-8"><title>sizes</title><style>body { margin: 0 }</style><script type="module" src="/widget/face-warp.js"></script>${body}`,
  }));
  await page.addInitScript(() => {
    const w = window as unknown as { events: string[] };
    w.events = [];
    for (const t of ['ready', 'play', 'pause', 'error']) document.addEventListener(t, (e) => { if ((e.target as Element).localName === 'face-warp') w.events.push(`${(e.target as Element).id}:${t}`); }, true);
  });
  await page.goto(`${BUILD}/size-test.html`);
  await expect.poll(() => page.evaluate(() => [...document.querySelectorAll('face-warp')].every((w) => (w as unknown as { frameCount: number }).frameCount > 1)), { timeout: 30_000 }).toBe(true);
}

/** Each widget's box on the page (CSS px) and its frames' size. */
const sizes = (page: Page) => page.evaluate(() => Object.fromEntries([...document.querySelectorAll('face-warp')].map((w) => {
  const r = w.getBoundingClientRect();
  const c = w.shadowRoot!.querySelector('canvas')!;
  return [w.id, { box: [Math.round(r.width), Math.round(r.height)], frames: [c.width, c.height] }];
})));

test('a widget takes the place its photo would, and draws its frames at that size on the screen', async ({ browser }) => {
  const body = `
    <div><face-warp id="auto" ${SAMPLE}></face-warp></div>
    <div><face-warp id="small" ${SAMPLE} style="width:150px"></face-warp></div>
    <div><face-warp id="wide" ${SAMPLE} style="width:800px"></face-warp></div>
    <div style="display:grid;grid-template-columns:300px 1fr"><face-warp id="cell" ${SAMPLE}></face-warp><span>beside</span></div>
    <div style="display:flex"><face-warp id="flex" ${SAMPLE}></face-warp><span>beside</span></div>`;
  for (const scale of [1, 2]) {
    const page = await browser.newPage({ viewport: { width: 1000, height: 800 }, deviceScaleFactor: scale });
    await open(page, body);
    const s = await sizes(page);
    // Its place on the page: the photo's size unless the page gives it another.
    expect([s.auto.box, s.small.box, s.wide.box, s.cell.box, s.flex.box]).toEqual([[512, 512], [150, 150], [800, 800], [300, 300], [512, 512]]);
    // Its frames: as many pixels as the screen shows, at most the photo's (at 2×, 300 px
    // show 600 device pixels: the photo's 512 are drawn).
    const small = 150 * scale;
    expect(s.small.frames).toEqual([small, small]);
    expect([s.auto.frames, s.wide.frames, s.flex.frames]).toEqual([[512, 512], [512, 512], [512, 512]]);
    expect(s.cell.frames).toEqual(scale === 1 ? [300, 300] : [512, 512]);
    await page.close();
  }
});

test('a small widget’s frame is the photo at that size, not a corner of it', async ({ page }) => {
  await open(page, `<face-warp id="w" ${SAMPLE} style="width:150px"></face-warp>`);
  // Frame 0 is the neutral pose (the photo itself), against the photo scaled by the browser.
  await page.evaluate(() => { const w = document.getElementById('w') as unknown as { pause(): void; currentFrame: number }; w.pause(); w.currentFrame = 0; });
  await page.waitForTimeout(500);
  const diff = await page.evaluate(async () => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    const shown = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    const photo = await createImageBitmap(await (await fetch('/samples/astronaut.png')).blob());
    const o = new OffscreenCanvas(c.width, c.height);
    const mean = (want: Uint8ClampedArray) => {
      let s = 0;
      for (let i = 0; i < want.length; i += 4) s += Math.abs(want[i] - shown[i]) + Math.abs(want[i + 1] - shown[i + 1]) + Math.abs(want[i + 2] - shown[i + 2]);
      return s / (3 * (want.length / 4));
    };
    const ctx = o.getContext('2d')!;
    ctx.drawImage(await createImageBitmap(photo, { resizeWidth: c.width, resizeHeight: c.height, resizeQuality: 'high' }), 0, 0);
    const scaled = mean(ctx.getImageData(0, 0, c.width, c.height).data);
    // What a frame of the wrong size would show: the photo's top-left corner.
    ctx.drawImage(photo, 0, 0);
    const corner = mean(ctx.getImageData(0, 0, c.width, c.height).data);
    return { scaled, corner };
  });
  // (The worker's downscaling is a little sharper than the page's: edges differ by a few levels.)
  expect(diff.scaled).toBeLessThan(8);
  expect(diff.corner).toBeGreaterThan(30);
});

test('a widget the page makes wider or narrower draws its frames at the new size and plays on', async ({ page }) => {
  await page.setViewportSize({ width: 1000, height: 800 });
  await open(page, `<face-warp id="w" ${SAMPLE} style="width:150px" autoplay loop></face-warp><face-warp id="p" ${SAMPLE} style="width:150px" autoplay loop></face-warp>`);
  const frames = (id: string) => page.evaluate((i) => document.getElementById(i)!.shadowRoot!.querySelector('canvas')!.width, id);
  const state = (id: string) => page.evaluate((i) => {
    const w = document.getElementById(i) as unknown as { playing: boolean; currentFrame: number };
    return { playing: w.playing, frame: w.currentFrame };
  }, id);
  expect(await frames('w')).toBe(150);
  // One keeps playing; the other is paused by its page.
  await page.evaluate(() => (document.getElementById('p') as unknown as { pause(): void }).pause());
  await page.evaluate(() => { (window as unknown as { events: string[] }).events = []; });
  await page.evaluate(() => { for (const id of ['w', 'p']) document.getElementById(id)!.style.width = '480px'; });
  await expect.poll(() => frames('w'), { timeout: 5000 }).toBe(480);
  await expect.poll(() => frames('p'), { timeout: 5000 }).toBe(480);
  // Playing on (the frame moves), the paused one still paused; no new ready, pause or play.
  const a = await state('w');
  await page.waitForTimeout(400);
  const b = await state('w');
  expect(b.playing).toBe(true);
  expect(b.frame).not.toBe(a.frame);
  expect((await state('p')).playing).toBe(false);
  // The 480 px frame is drawn whole: its bottom-right quarter is not blank.
  const filled = await page.evaluate(() => {
    const c = document.getElementById('p')!.shadowRoot!.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(240, 240, 240, 240).data;
    let opaque = 0;
    for (let i = 3; i < d.length; i += 4) if (d[i] === 255) opaque++;
    return opaque / (d.length / 4);
  });
  expect(filled).toBe(1);
  await page.evaluate(() => { document.getElementById('w')!.style.width = '100px'; });
  await expect.poll(() => frames('w'), { timeout: 5000 }).toBe(100);
  // A change too small to matter changes nothing (100 → 110 px: the frames stay 100).
  await page.evaluate(() => { document.getElementById('w')!.style.width = '110px'; });
  await page.waitForTimeout(800);
  expect(await frames('w')).toBe(100);
  expect(await page.evaluate(() => (window as unknown as { events: string[] }).events)).toEqual([]);
});

test('an interactive widget shown small: its points sit on the face and a drag moves the face under the finger', async ({ page }) => {
  await page.setViewportSize({ width: 800, height: 600 });
  await open(page, `<face-warp id="w" ${SAMPLE} style="width:200px" interactive></face-warp>`);
  expect((await sizes(page)).w.frames).toEqual([200, 200]);
  const box = (await page.locator('#w').boundingBox())!;
  // The chin: its point where the expression puts it, (220, 182) of 512.
  const at = (x: number, y: number) => [box.x + ((x + 0.5) / 512) * box.width, box.y + ((y + 0.5) / 512) * box.height];
  await page.mouse.move(at(220, 182)[0], at(220, 182)[1]);
  const dots = await page.evaluate(() => [...document.getElementById('w')!.shadowRoot!.querySelector('[part=handles]')!.children].map((d) => [parseFloat((d as HTMLElement).style.left), parseFloat((d as HTMLElement).style.top)]));
  expect(dots.some(([x, y]) => Math.abs(x - (220.5 / 512) * 100) < 0.5 && Math.abs(y - (182.5 / 512) * 100) < 0.5)).toBe(true);
  // Shown this small, only the points with room for their dots are offered: no dot on
  // another (6 px dots: centres 12 px apart or more), so the face shows between them.
  const css = dots.map(([l, t]) => [(l / 100) * box.width, (t / 100) * box.height]);
  for (const a of css) for (const b of css) if (a !== b) expect(Math.hypot(a[0] - b[0], a[1] - b[1])).toBeGreaterThanOrEqual(12 - 0.5);
  expect(dots.length).toBeGreaterThanOrEqual(4);
  const grey = () => page.evaluate(() => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    return Array.from({ length: d.length / 4 }, (_, i) => d[4 * i] + d[4 * i + 1] + d[4 * i + 2]);
  });
  const drag = async (y0: number, dy: number) => {
    const [x, y] = at(220, y0);
    await page.mouse.move(x, y);
    await page.mouse.down();
    await page.mouse.move(x, y + (dy / 512) * box.height, { steps: 6 });
    await page.mouse.up();
    await page.waitForTimeout(500);
  };
  // A first drag shows the dragged pose (the expression, the chin a little lower); a second
  // moves the chin on: what it changes is the chin's, nothing else.
  await drag(182, 6);
  const before = await grey();
  await drag(188, 12);
  const after = await grey();
  // What changed is around the chin (within 40 px of 512 of it), not far from it.
  let near = 0;
  let far = 0;
  for (let i = 0; i < after.length; i++) {
    if (Math.abs(after[i] - before[i]) < 30) continue;
    const [x, y] = [((i % 200) + 0.5) * (512 / 200), (Math.floor(i / 200) + 0.5) * (512 / 200)];
    if (Math.hypot(x - 220, y - 192) < 40) near++;
    else far++;
  }
  expect(near).toBeGreaterThan(10);
  expect(far).toBe(0);
});

test('an interactive widget from the keyboard: Tab reaches its points by name, the arrows move one and the face with it, Escape puts it back', async ({ page }) => {
  await page.setViewportSize({ width: 800, height: 600 });
  await open(page, `<button id="before">before</button><face-warp id="w" ${SAMPLE} style="width:400px" interactive></face-warp>`);
  const frame = () => page.evaluate(() => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    return Array.from({ length: d.length / 4 }, (_, i) => d[4 * i] + d[4 * i + 1] + d[4 * i + 2]);
  });
  const focused = () => page.evaluate(() => {
    const a = document.getElementById('w')!.shadowRoot!.activeElement as HTMLElement | null;
    return a?.getAttribute('part') === 'handle' ? { label: a.getAttribute('aria-label')!, left: parseFloat(a.style.left), top: parseFloat(a.style.top) } : null;
  });
  await page.locator('#before').focus();
  // Tab: the canvas, then the points, each named by its recipe label.
  const names: string[] = [];
  for (let k = 0; k < 12 && !names.some((n) => n.startsWith('chin')); k++) {
    await page.keyboard.press('Tab');
    const f = await focused();
    if (f) names.push(f.label);
  }
  expect(names.length).toBeGreaterThan(1);
  expect(names.every((n) => /: the arrow keys move it/.test(n))).toBe(true);
  expect(names.some((n) => n.startsWith('mouth left corner'))).toBe(true);
  // The dots show while one has the focus.
  await expect.poll(() => page.evaluate(() => Number(getComputedStyle(document.getElementById('w')!.shadowRoot!.querySelector('[part=handles]')!).opacity))).toBe(1);
  const chin = (await focused())!;
  expect(chin.label.startsWith('chin')).toBe(true);
  // Let the animation reach its last pose and stop there (the pose the points start from).
  await page.evaluate(() => { const w = document.getElementById('w') as unknown as { pause(): void; currentFrame: number; frameCount: number }; w.pause(); w.currentFrame = w.frameCount - 1; });
  await page.waitForTimeout(400);
  const still = await frame();
  // Shift+ArrowDown three times: 30 screen px at 400 px wide, 38 px of the 512 photo.
  for (let k = 0; k < 3; k++) await page.keyboard.press('Shift+ArrowDown');
  await page.waitForTimeout(500);
  const moved = (await focused())!;
  expect(moved.left).toBeCloseTo(chin.left, 3);
  expect(moved.top - chin.top).toBeCloseTo((30 / 400) * 100, 1);
  const after = await frame();
  let near = 0;
  let far = 0;
  // (The frames' side, in device pixels, square as the photo is.)
  const side = Math.sqrt(after.length);
  for (let i = 0; i < after.length; i++) {
    if (Math.abs(after[i] - still[i]) < 30) continue;
    const [x, y] = [((i % side) + 0.5) * (512 / side), (Math.floor(i / side) + 0.5) * (512 / side)];
    if (Math.hypot(x - 220, y - 200) < 60) near++;
    else far++;
  }
  expect(near).toBeGreaterThan(100);
  expect(far).toBe(0);
  // Escape: the chin where the recipe has it, the frame the recipe's again.
  await page.keyboard.press('Escape');
  await page.waitForTimeout(500);
  expect((await focused())!.top).toBeCloseTo(chin.top, 3);
  const back = await frame();
  expect(back.filter((v, i) => Math.abs(v - still[i]) >= 30).length).toBe(0);
});

test('a pose a visitor dragged to stays on the screen when the page then resizes the widget: drawn again at the new size', async ({ page }) => {
  await page.setViewportSize({ width: 800, height: 600 });
  await open(page, `<face-warp id="w" ${SAMPLE} style="width:200px" interactive></face-warp>`);
  const canvas = (side: number) => page.evaluate((n) => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    if (c.width !== n) return null;
    // Averaged down to 100² (so both sizes compare), grey levels.
    const d = c.getContext('2d')!.getImageData(0, 0, n, n).data;
    const k = n / 100;
    return Array.from({ length: 100 * 100 }, (_, i) => {
      const [x0, y0] = [(i % 100) * k, Math.floor(i / 100) * k];
      let s = 0;
      for (let y = y0; y < y0 + k; y++) for (let x = x0; x < x0 + k; x++) s += d[4 * (y * n + x)] + d[4 * (y * n + x) + 1] + d[4 * (y * n + x) + 2];
      return s / (k * k);
    });
  }, side);
  const dots = () => page.evaluate(() => [...document.getElementById('w')!.shadowRoot!.querySelector('[part=handles]')!.children].map((d) => [parseFloat((d as HTMLElement).style.left), parseFloat((d as HTMLElement).style.top)]));
  const recipeFrame = (await canvas(200))!;
  // Its dots are as small as the face shown small needs (6 px at 200 px wide, where 10 px
  // dots hid the whole face), back to 10 px at 400.
  const dot = () => page.evaluate(() => getComputedStyle(document.getElementById('w')!.shadowRoot!.querySelector('[part=handle]')!).width);
  expect(await dot()).toBe('6px');
  // The chin dragged down by 40 px of 512.
  const box = (await page.locator('#w').boundingBox())!;
  const [x, y] = [box.x + (220.5 / 512) * box.width, box.y + (182.5 / 512) * box.height];
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x, y + (40 / 512) * box.height, { steps: 8 });
  await page.mouse.up();
  await page.waitForTimeout(500);
  const dragged = (await canvas(200))!;
  const draggedDots = await dots();
  await page.evaluate(() => { document.getElementById('w')!.style.width = '400px'; });
  await expect.poll(() => page.evaluate(() => document.getElementById('w')!.shadowRoot!.querySelector('canvas')!.width), { timeout: 5000 }).toBe(400);
  await page.waitForTimeout(500);
  const after = (await canvas(400))!;
  expect(await dot()).toBe('10px');
  // Around the chin (within 30 px of 512 of its new place), the 400 px frame is the
  // dragged pose's, not the recipe's frame the widget showed before the drag.
  const near = (a: number[], b: number[]) => {
    let s = 0;
    let n = 0;
    for (let i = 0; i < a.length; i++) {
      const [px, py] = [((i % 100) + 0.5) * 5.12, (Math.floor(i / 100) + 0.5) * 5.12];
      if (Math.hypot(px - 220, py - 204) > 30) continue;
      s += Math.abs(a[i] - b[i]);
      n++;
    }
    return s / n;
  };
  expect(near(dragged, recipeFrame)).toBeGreaterThan(20);
  expect(near(after, dragged)).toBeLessThan(near(after, recipeFrame) / 3);
  // Its points where the visitor left them, in % of the frame: the dragged chin's among
  // them (at 400 px there is room for more dots than at 200; each shown at 200 still is).
  const nowDots = await dots();
  expect(nowDots.length).toBeGreaterThanOrEqual(draggedDots.length);
  const chin = draggedDots.find(([l, t]) => Math.abs(l - (220.5 / 512) * 100) < 0.5 && Math.abs(t - (222.5 / 512) * 100) < 0.5);
  expect(chin).toBeDefined();
  for (const [l, t] of draggedDots) expect(nowDots.some(([l2, t2]) => Math.abs(l - l2) < 0.3 && Math.abs(t - t2) < 0.3)).toBe(true);
});

test('a morph shown small: both photos drawn at its size, the last frame the second photo', async ({ page }) => {
  const { a, b, recipe } = morphFixture();
  await page.route(`${BUILD}/m/b.png`, (route) => route.fulfill({ contentType: 'image/png', body: b }));
  await page.route(`${BUILD}/m/a.png`, (route) => route.fulfill({ contentType: 'image/png', body: a }));
  await page.route(`${BUILD}/m/morph.recipe.json`, (route) => route.fulfill({ contentType: 'application/json', body: recipe('b.png') }));
  // Every photo decoding the widget asks its worker for, and at what size.
  await page.addInitScript(() => {
    const w = window as unknown as { decodes: number[] };
    w.decodes = [];
    const post = Worker.prototype.postMessage;
    Worker.prototype.postMessage = function (this: Worker, m: unknown, t?: unknown) {
      const d = m as { type?: string; workingSize?: number } | null;
      if (d?.type === 'decode') w.decodes.push(d.workingSize ?? -1);
      return (post as (m: unknown, t?: unknown) => void).call(this, m, t);
    } as typeof Worker.prototype.postMessage;
  });
  await open(page, `<face-warp id="w" src="/m/a.png" recipe="/m/morph.recipe.json" style="width:128px"></face-warp>`);
  expect((await sizes(page)).w.frames).toEqual([128, 128]);
  // Each photo decoded once, at the widget's size (photo B was decoded whole first, then again).
  expect(await page.evaluate(() => (window as unknown as { decodes: number[] }).decodes)).toEqual([128, 128]);
  await page.evaluate(() => { (document.getElementById('w') as unknown as { currentFrame: number }).currentFrame = 4; });
  await page.waitForTimeout(500);
  // The last frame against each photo scaled to 128 by the browser.
  const diffs = await page.evaluate(async () => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    const shown = c.getContext('2d')!.getImageData(0, 0, 128, 128).data;
    const against = async (url: string) => {
      const bmp = await createImageBitmap(await (await fetch(url)).blob(), { resizeWidth: 128, resizeHeight: 128, resizeQuality: 'high' });
      const o = new OffscreenCanvas(128, 128);
      o.getContext('2d')!.drawImage(bmp, 0, 0);
      const want = o.getContext('2d')!.getImageData(0, 0, 128, 128).data;
      let s = 0;
      for (let i = 0; i < want.length; i += 4) s += Math.abs(want[i] - shown[i]) + Math.abs(want[i + 1] - shown[i + 1]) + Math.abs(want[i + 2] - shown[i + 2]);
      return s / (3 * 128 * 128);
    };
    return { a: await against('/m/a.png'), b: await against('/m/b.png') };
  });
  expect(diffs.b).toBeLessThan(8);
  expect(diffs.a).toBeGreaterThan(20);
});

test('a widget loaded while hidden (a closed tab or accordion) draws at its size once it shows', async ({ page }) => {
  await open(page, `<div id="tab" hidden><face-warp id="w" ${SAMPLE} style="width:150px" autoplay loop></face-warp></div>`);
  // Not laid out: nothing to measure, the photo's size meanwhile.
  expect((await sizes(page)).w.frames).toEqual([512, 512]);
  await page.evaluate(() => { document.getElementById('tab')!.hidden = false; });
  await expect.poll(async () => (await sizes(page)).w.frames, { timeout: 5000 }).toEqual([150, 150]);
  expect((await sizes(page)).w.box).toEqual([150, 150]);
});

test('a widget whose width the page sets decodes its photo once, at that size: its poster is already that size', async ({ page }) => {
  // The engine arrives 2 s late: the poster shows meanwhile.
  await page.route('**/widget/facewarp_core_bg.wasm', async (route) => {
    await new Promise((r) => setTimeout(r, 2000));
    await route.continue();
  });
  await page.route(`${BUILD}/size-test.html`, (route) => route.fulfill({
    contentType: 'text/html',
    body: `<!doctype html><meta charset="utf-8"><title>sizes</title><style>body { margin: 0 }</style><script type="module" src="/widget/face-warp.js"></script><face-warp id="w" ${SAMPLE} style="width:150px"></face-warp>`,
  }));
  await page.goto(`${BUILD}/size-test.html`);
  const poster = () => page.evaluate(() => {
    const w = document.getElementById('w') as unknown as { frameCount: number; shadowRoot: ShadowRoot };
    const c = w.shadowRoot.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    let opaque = 0;
    for (let i = 3; i < d.length; i += 4) if (d[i] === 255) opaque++;
    return { frames: w.frameCount, width: c.width, filled: opaque / (d.length / 4) };
  });
  await expect.poll(async () => (await poster()).filled, { timeout: 1500 }).toBe(1);
  expect(await poster()).toEqual({ frames: 0, width: 150, filled: 1 });
  await expect.poll(async () => (await poster()).frames, { timeout: 30_000 }).toBeGreaterThan(1);
  expect((await poster()).width).toBe(150);
});

test('a phone photo turned by its EXIF orientation, shown small: upright, its shape, drawn at its size', async ({ page }) => {
  // 300×200 as stored, 200×300 upright (orientation 6), the red quarter top-right once turned.
  await page.route(`${BUILD}/turned.jpg`, (route) => route.fulfill({ contentType: 'image/jpeg', body: rotatedJpeg(6) }));
  // The sample's recipe made for a photo of that shape, upright (another shape is an error).
  await page.route(`${BUILD}/turned.recipe.json`, (route) => route.fulfill({ contentType: 'application/json', body: JSON.stringify(sampleRecipeFor(200, 300)) }));
  await open(page, `<face-warp id="w" src="/turned.jpg" recipe="/turned.recipe.json" style="width:100px"></face-warp>`);
  const s = await sizes(page);
  expect(s.w.box).toEqual([100, 150]);
  expect(s.w.frames).toEqual([100, 150]);
  const [tl, tr] = await page.evaluate(() => {
    const w = document.getElementById('w') as unknown as { pause(): void; currentFrame: number; shadowRoot: ShadowRoot };
    w.pause();
    const ctx = w.shadowRoot.querySelector('canvas')!.getContext('2d')!;
    return [Array.from(ctx.getImageData(10, 10, 1, 1).data), Array.from(ctx.getImageData(90, 10, 1, 1).data)];
  });
  expect(tr[0]).toBeGreaterThan(180);
  expect(tl[0]).toBeLessThan(100);
});

test('a widget inside a scaled container (a CSS transform) draws at its layout size from the start: no second size after it is ready', async ({ page }) => {
  await page.addInitScript(() => {
    const w = window as unknown as { widths: number[] };
    w.widths = [];
    document.addEventListener('frame', (e) => {
      const c = (e.target as Element).shadowRoot?.querySelector('canvas');
      if (c && w.widths[w.widths.length - 1] !== c.width) w.widths.push(c.width);
    }, true);
  });
  await open(page, `<div style="transform: scale(0.5); transform-origin: 0 0"><face-warp id="w" ${SAMPLE} style="width:300px" autoplay loop></face-warp></div>`);
  await page.waitForTimeout(1500);
  // 300 px laid out (150 on the screen, scaled): its frames 300 wide from the first.
  expect(await page.evaluate(() => (window as unknown as { widths: number[] }).widths)).toEqual([300]);
});

test('a widget in a zoomed container (CSS zoom) draws at the pixels it takes on the screen, one size from the start', async ({ page }) => {
  await page.addInitScript(() => {
    const w = window as unknown as { widths: Record<string, number[]> };
    w.widths = {};
    document.addEventListener('frame', (e) => {
      const el = e.target as Element;
      const c = el.shadowRoot?.querySelector('canvas');
      const seen = (w.widths[el.id] ??= []);
      if (c && seen[seen.length - 1] !== c.width) seen.push(c.width);
    }, true);
  });
  // 150 px zoomed 2× takes 300 px of the screen; 400 px zoomed by a half, 200.
  await open(page, `<div style="zoom: 2"><face-warp id="in" ${SAMPLE} style="width:150px" autoplay loop></face-warp></div><div style="zoom: 0.5"><face-warp id="out" ${SAMPLE} style="width:400px" autoplay loop></face-warp></div>`);
  await page.waitForTimeout(1500);
  expect(await page.evaluate(() => (window as unknown as { widths: Record<string, number[]> }).widths)).toEqual({ in: [300], out: [200] });
  expect((await page.locator('#in').boundingBox())!.width).toBe(300);
});

test('a widget whose photo the page changes keeps showing the last one until the new one is decoded: never blank', async ({ page }) => {
  // A photo that takes a while to decode (noise does not compress: 1024², 4 MB).
  const big = new PNG({ width: 1024, height: 1024 });
  let seed = 9;
  for (let i = 0; i < big.data.length; i++) big.data[i] = i % 4 === 3 ? 255 : (seed = (seed * 1103515245 + 12345) & 0x7fffffff) >> 23;
  const bytes = PNG.sync.write(big);
  await page.route(`${BUILD}/noise.png`, (route) => route.fulfill({ contentType: 'image/png', body: bytes }));
  await open(page, `<face-warp id="w" ${SAMPLE} style="width:300px" autoplay loop></face-warp>`);
  // Each animation frame: whether the canvas shows nothing (every sampled pixel transparent).
  await page.evaluate(() => {
    const w = window as unknown as { blank: number; painted: number; stop: boolean };
    Object.assign(w, { blank: 0, painted: 0, stop: false });
    const tick = () => {
      const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
      const g = c.getContext('2d')!;
      let any = false;
      for (const [fx, fy] of [[0.25, 0.25], [0.5, 0.5], [0.75, 0.75], [0.5, 0.2], [0.2, 0.8]]) any ||= g.getImageData(Math.floor(fx * c.width), Math.floor(fy * c.height), 1, 1).data[3] > 0;
      w.painted++;
      if (!any) w.blank++;
      if (!w.stop) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    document.getElementById('w')!.setAttribute('src', '/noise.png');
  });
  // The new photo on the canvas (noise: neighbouring pixels far apart).
  await expect.poll(() => page.evaluate(() => {
    const c = document.getElementById('w')!.shadowRoot!.querySelector('canvas')!;
    const d = c.getContext('2d')!.getImageData(0, 0, 20, 1).data;
    let jumps = 0;
    for (let i = 4; i < d.length; i += 4) if (Math.abs(d[i] - d[i - 4]) > 60) jumps++;
    return jumps;
  }), { timeout: 10_000 }).toBeGreaterThan(5);
  const seen = await page.evaluate(() => {
    const w = window as unknown as { blank: number; painted: number; stop: boolean };
    w.stop = true;
    return { blank: w.blank, painted: w.painted };
  });
  expect(seen.painted).toBeGreaterThan(1);
  expect(seen.blank).toBe(0);
});
