// The editor as a person uses it: real files through the file input, real mouse drags
// and keys, pixels read back from the preview canvas. (Past 400 lines: one test per task a
// person does in the editor's two views, sharing this file's setup; the timeline, export,
// Find face, morph, camera and hardening have files of their own.)
import { readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { canvasSize, changedCount, grey, openApp, waitShown, importSample } from './helpers.ts';

const fixture = (name: string) => new URL(`../fixtures/${name}`, import.meta.url).pathname;

/** Screen centre of a handle. */
async function centre(page: Page, name: string) {
  const handle = page.getByRole('button', { name, exact: true });
  await handle.scrollIntoViewIfNeeded();
  const b = (await handle.boundingBox())!;
  return { x: b.x + b.width / 2, y: b.y + b.height / 2 };
}

/** Image px per screen px in the views. */
async function imagePerScreen(page: Page): Promise<number> {
  const box = (await page.getByRole('img', { name: 'Preview' }).boundingBox())!;
  const { width } = await canvasSize(page);
  return width / box.width;
}

async function drag(page: Page, name: string, dx: number, dy: number) {
  const c = await centre(page, name);
  await page.mouse.move(c.x, c.y);
  await page.mouse.down();
  for (let i = 1; i <= 8; i++) await page.mouse.move(c.x + (dx * i) / 8, c.y + (dy * i) / 8);
  await page.mouse.up();
}

/** Wait until the preview shows a drag's preview. */
async function waitPreview(page: Page) {
  await expect.poll(() => page.evaluate(() => (document.getElementById('preview') as HTMLCanvasElement).dataset.frame?.startsWith('preview@')), { timeout: 10_000 }).toBe(true);
}

async function showPose(page: Page) {
  // Any committed edit shows the edited pose; wait for its full-size render.
  await waitShown(page, 'pose');
}

test.beforeEach(async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
});

test('dragging an anchor warps near it, not far away (RBF, pins), and undo restores it exactly', async ({ page }) => {
  await page.getByLabel('Warp method').selectOption('rbf');
  await showPose(page);
  const before = await grey(page);
  const { width } = await canvasSize(page);
  const k = await imagePerScreen(page);
  // Anchor 21: lower lip centre at (220, 154) + its pose offset.
  const start = await centre(page, 'Anchor 21');
  await drag(page, 'Anchor 21', 0, 12 / k);
  await showPose(page);
  const after = await grey(page);
  const end = await centre(page, 'Anchor 21');
  expect((end.y - start.y) * k).toBeCloseTo(12, 0);
  // RBF couples anchors: the chin and neck anchors (larger sigmas) hold still by pushing
  // back, so sub-pixel shifts ripple out to 150–200 px; beyond that nothing changes.
  let near = 0;
  let far = 0;
  const ax = 220;
  const ay = 158;
  for (let y = 0; y < width; y++) for (let x = 0; x < width; x++) {
    const i = y * width + x;
    if (before[i] === after[i]) continue;
    if (Math.hypot(x - ax, y - ay) < 25) near++;
    if (Math.hypot(x - ax, y - ay) > 200) far++;
  }
  expect(near).toBeGreaterThan(300);
  expect(far).toBe(0);

  await page.getByRole('button', { name: 'Undo' }).click();
  await showPose(page);
  expect(changedCount(before, await grey(page))).toBe(0);
  await page.keyboard.press('Control+Shift+Z');
  await showPose(page);
  expect(changedCount(after, await grey(page))).toBe(0);
});

test('an anchor dragged onto another, through it, or into a pinned corner stops beside it: no error, the preview keeps up (RBF)', async ({ page }) => {
  await page.getByLabel('Warp method').selectOption('rbf');
  await showPose(page);
  // Everything the alert says from here on.
  await page.evaluate(() => {
    const w = window as unknown as { alerts: string[] };
    w.alerts = [];
    const el = document.getElementById('alert')!;
    new MutationObserver(() => { if (!el.hidden && el.textContent) w.alerts.push(el.textContent); }).observe(el, { childList: true, characterData: true, subtree: true, attributes: true });
  });
  const alerts = () => page.evaluate(() => (window as unknown as { alerts: string[] }).alerts);
  // Onto anchor 21's centre, then on through it.
  const a = await centre(page, 'Anchor 20');
  const b = await centre(page, 'Anchor 21');
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(a.x + ((b.x - a.x) * i) / 10, a.y + ((b.y - a.y) * i) / 10);
  await page.waitForTimeout(300);
  for (let i = 11; i <= 14; i++) await page.mouse.move(a.x + ((b.x - a.x) * i) / 10, a.y + ((b.y - a.y) * i) / 10);
  await page.mouse.move(b.x, b.y);
  await page.mouse.up();
  await showPose(page);
  const k = await imagePerScreen(page);
  const [p, q] = [await centre(page, 'Anchor 20'), await centre(page, 'Anchor 21')];
  const apart = Math.hypot(p.x - q.x, p.y - q.y) * k;
  // The core's 0.5 px (and a little) at the smallest export size, 256 px (editor/spacing.ts).
  const gap = 0.51 * Math.max(1, (await canvasSize(page)).width / 256);
  expect(apart).toBeGreaterThanOrEqual(gap - 0.1);
  expect(apart).toBeLessThan(gap + 0.5);
  // Another anchor into the top-left corner, where a pin holds the frame, and past the
  // photo's edge.
  const box = (await page.getByRole('img', { name: 'Preview' }).boundingBox())!;
  const o = await centre(page, 'Anchor 1');
  await drag(page, 'Anchor 1', box.x - 30 - o.x, box.y - 30 - o.y);
  await showPose(page);
  expect(await alerts()).toEqual([]);
  const c = await centre(page, 'Anchor 1');
  expect(Math.hypot(c.x - box.x, c.y - box.y) * k).toBeLessThan(2);
});

test('the keyboard moves an anchor, one step per key', async ({ page }) => {
  await showPoseAfterMethod(page);
  const before = await grey(page);
  const handle = page.getByRole('button', { name: 'Anchor 15', exact: true });
  const k = await imagePerScreen(page);
  const p0 = await centre(page, 'Anchor 15');
  await handle.focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('Shift+ArrowLeft');
  await page.keyboard.press('ArrowUp');
  await showPose(page);
  const p1 = await centre(page, 'Anchor 15');
  expect((p1.x - p0.x) * k).toBeCloseTo(-10, 0);
  expect((p1.y - p0.y) * k).toBeCloseTo(-1, 0);
  expect(changedCount(before, await grey(page))).toBeGreaterThan(100);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await showPose(page);
  expect(changedCount(before, await grey(page))).toBe(0);
});

test('the anchors of each view are one tab stop: arrow keys go between them, Tab leaves the group', async ({ page }) => {
  for (const view of ['source', 'destination']) {
    expect(await page.locator(`[data-view="${view}"] [data-anchor][tabindex="0"]`).count()).toBe(1);
  }
  const active = () => page.evaluate(() => {
    const el = document.activeElement as HTMLElement | null;
    return el?.dataset.anchor !== undefined ? `${el.dataset.view} ${el.dataset.anchor}` : el?.id || el?.tagName || '';
  });
  await page.getByRole('button', { name: 'Anchor 1', exact: true }).focus();
  const start = await centre(page, 'Anchor 1');
  await page.keyboard.press('ArrowRight');
  const moved = await active();
  expect(moved).toMatch(/^destination \d+$/);
  expect(moved).not.toBe('destination 0');
  // Going between anchors moves none of them.
  await expect(page.getByRole('button', { name: 'Undo' })).toBeDisabled();
  expect(await centre(page, 'Anchor 1')).toEqual(start);
  // The anchor to the right is to the right.
  const to = await centre(page, `Anchor ${Number(moved.split(' ')[1]) + 1}`);
  expect(to.x).toBeGreaterThan(start.x);
  // One Tab leaves the group; Shift+Tab comes back to the anchor last visited.
  await page.keyboard.press('Tab');
  expect(await active()).not.toMatch(/^destination /);
  await page.keyboard.press('Shift+Tab');
  expect(await active()).toBe(moved);
  // Enter picks it up, the arrow moves it, Escape puts it down.
  await page.keyboard.press('Enter');
  await page.keyboard.press('ArrowUp');
  await expect(page.getByRole('button', { name: 'Undo' })).toBeEnabled();
  await page.keyboard.press('Escape');
  await page.keyboard.press('ArrowLeft');
  expect(await active()).not.toBe(moved);
});

async function showPoseAfterMethod(page: Page) {
  await page.getByLabel('Warp method').selectOption('piecewise');
  // Selecting the current method is not an edit: nudge one with a no-op-free action instead.
  await page.getByRole('button', { name: 'Anchor 1', exact: true }).focus();
  await page.keyboard.press('Enter'); // pick it up: arrow keys move it
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowLeft');
  await showPose(page);
}

test('Tab through the whole app: no control it reaches is left under the download bar stuck to the window’s bottom (phone and desktop)', async ({ page }) => {
  for (const [width, height] of [[390, 844], [1400, 900]]) {
    await page.setViewportSize({ width, height });
    await openApp(page, { fresh: true });
    await page.getByRole('button', { name: 'Pause' }).click();
    await page.evaluate(() => window.scrollTo(0, 0));
    const under: string[] = [];
    let reached = 0;
    for (let k = 0; k < 160; k++) {
      await page.keyboard.press('Tab');
      const r = await page.evaluate(() => {
        const a = document.activeElement as HTMLElement | null;
        const bar = document.querySelector('.action-bar')!;
        if (!a || a === document.body || bar.contains(a)) return null;
        const [box, b] = [a.getBoundingClientRect(), bar.getBoundingClientRect()];
        return { name: a.id || a.getAttribute('aria-label') || a.textContent!.trim().slice(0, 30), covered: box.bottom > b.top && box.top < b.bottom };
      });
      if (!r) continue;
      reached++;
      if (r.covered) under.push(r.name);
    }
    expect(reached, `${width} px`).toBeGreaterThan(100);
    expect(under, `${width} px`).toEqual([]);
  }
});

test('an uploaded photo is used at working size, as a new project; a corrupt file changes nothing', async ({ page }) => {
  await page.getByLabel('Find faces in new photos').uncheck();
  await page.getByLabel('Upload photo').setInputFiles(fixture('solvay1927.png'));
  await expect(page.locator('#status')).toContainText('solvay1927.png: 1024×698');
  expect(await canvasSize(page, 'source')).toEqual({ width: 1024, height: 698 });
  // Nothing of the sample came along (its anchors would sit on other heads).
  await expect(page.locator('#anchor-count')).toHaveText('0');
  await expect(page.locator('#photo-banner')).toBeHidden();
  await importSample(page);
  await showPose(page);
  await expect(page.getByRole('alert')).toBeHidden();
  await expect(page.locator('#anchor-count')).toHaveText('37');
  const before = await grey(page);

  await page.getByLabel('Upload photo').setInputFiles({ name: 'broken.png', mimeType: 'image/png', buffer: Buffer.from('definitely not a photo, just text') });
  await expect(page.getByRole('alert')).toContainText('not an image');
  const truncated = readFileSync(fixture('astronaut.png')).subarray(0, 3000);
  await page.getByLabel('Upload photo').setInputFiles({ name: 'cut.png', mimeType: 'image/png', buffer: truncated });
  await expect(page.getByRole('alert')).toContainText('could not be decoded');
  expect(await canvasSize(page, 'source')).toEqual({ width: 1024, height: 698 });
  await expect(page.locator('#anchor-count')).toHaveText('37');
  expect(changedCount(before, await grey(page))).toBe(0);
});

test('reloading restores the project', async ({ page }) => {
  await drag(page, 'Anchor 19', 8, -6);
  await showPose(page);
  const edited = await grey(page);
  const pos = await centre(page, 'Anchor 19');
  await page.waitForTimeout(800); // autosave debounce
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await page.getByRole('button', { name: 'Pause' }).click();
  const again = await centre(page, 'Anchor 19');
  expect(Math.abs(again.x - pos.x)).toBeLessThan(0.5);
  expect(Math.abs(again.y - pos.y)).toBeLessThan(0.5);
  // The last frame of the animation is the edited pose.
  const frame = page.getByRole('slider', { name: 'Frame' });
  const max = Number(await frame.getAttribute('max'));
  await frame.fill(String(max));
  await waitShown(page, max);
  expect(changedCount(edited, await grey(page))).toBe(0);
});

test('anchors are added by double-click and removed with Delete; recipes export and import', async ({ page }) => {
  const src = page.getByRole('img', { name: 'Source photo' });
  const box = (await src.boundingBox())!;
  await page.mouse.dblclick(box.x + box.width * 0.1, box.y + box.height * 0.9);
  await expect(page.locator('#anchor-count')).toHaveText('38');
  await expect(page.getByRole('button', { name: 'Anchor 38', exact: true })).toBeVisible();
  await page.keyboard.press('Delete');
  await expect(page.locator('#anchor-count')).toHaveText('37');

  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export recipe' }).click();
  const file = await (await download).path();
  const recipe = JSON.parse(readFileSync(file!, 'utf8'));
  expect(recipe.format).toBe('facewarp-recipe');
  expect(recipe.anchors).toHaveLength(37);

  await page.getByLabel('Import recipe').setInputFiles({ name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"format":"facewarp-recipe","version":1,"image":{"width":10}}') });
  await expect(page.getByRole('alert')).toContainText('image.height');
  await expect(page.locator('#anchor-count')).toHaveText('37');

  recipe.anchors = recipe.anchors.slice(0, 5);
  recipe.keyframes = recipe.keyframes.map((k: { positions?: number[][] }) => (k.positions ? { ...k, positions: k.positions.slice(0, 5) } : k));
  await page.getByLabel('Import recipe').setInputFiles({ name: 'five.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(recipe)) });
  await expect(page.locator('#anchor-count')).toHaveText('5');
  await expect(page.getByRole('alert')).toBeHidden();
});

test('mirror partners move together, mirrored', async ({ page }) => {
  await page.getByRole('button', { name: 'Guess mirror pairs' }).click();
  await expect(page.locator('#notice')).toContainText('Paired');
  // Anchors 15 and 19 are the mouth corners.
  const a0 = await centre(page, 'Anchor 15');
  const b0 = await centre(page, 'Anchor 19');
  await drag(page, 'Anchor 15', -10, -6);
  await showPose(page);
  const a1 = await centre(page, 'Anchor 15');
  const b1 = await centre(page, 'Anchor 19');
  expect(a1.x - a0.x).toBeCloseTo(-10, 0);
  expect(b1.x - b0.x).toBeCloseTo(10, 0);
  expect(b1.y - b0.y).toBeCloseTo(a1.y - a0.y, 0);
});

test('on a phone nothing sticks out sideways: no horizontal scrolling, every control on screen', async ({ page }) => {
  for (const width of [390, 320]) {
    await page.setViewportSize({ width, height: 800 });
    await openApp(page);
    const { scroll, outside } = await page.evaluate(() => {
      const w = document.documentElement.clientWidth;
      const outside = [...document.querySelectorAll('button, select, input, label, output')]
        .filter((el) => (el as HTMLElement).offsetParent !== null && !el.closest('dialog, .handles, .visually-hidden'))
        .map((el) => ({ el, r: el.getBoundingClientRect() }))
        .filter(({ r }) => r.width > 0 && (r.right > w + 0.5 || r.left < -0.5))
        .map(({ el, r }) => `${el.tagName.toLowerCase()}#${el.id || (el.textContent ?? '').trim().slice(0, 20)} ${Math.round(r.left)}–${Math.round(r.right)}`);
      return { scroll: document.documentElement.scrollWidth - w, outside };
    });
    expect(outside, `controls past the edge at ${width} px`).toEqual([]);
    expect(scroll, `horizontal overflow at ${width} px`).toBeLessThanOrEqual(0);
  }
});

test('seeing the result: anchors hide (A, or the box) and while playing; holding C or the button shows the original', async ({ page }) => {
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  const handles = page.locator('[data-view="destination"] .handles');
  // Playing: out of the way.
  await expect(handles).toBeHidden();
  await page.getByRole('button', { name: 'Pause' }).click();
  await expect(handles).toBeVisible();
  await page.keyboard.press('a');
  await expect(handles).toBeHidden();
  await expect(page.locator('#show-anchors')).not.toBeChecked();
  await page.locator('#show-anchors').check();
  await expect(handles).toBeVisible();
  const original = page.locator('#original');
  await expect(original).toBeHidden();
  await page.keyboard.down('c');
  await expect(original).toBeVisible();
  await expect(handles).toBeHidden();
  await page.keyboard.up('c');
  await expect(original).toBeHidden();
  const button = page.getByRole('button', { name: 'Hold to compare' });
  await button.hover();
  await page.mouse.down();
  await expect(original).toBeVisible();
  // What shows is the photo itself.
  const same = await page.evaluate(() => {
    const o = document.getElementById('original') as HTMLCanvasElement;
    const s = document.getElementById('source') as HTMLCanvasElement;
    const a = o.getContext('2d')!.getImageData(0, 0, o.width, o.height).data;
    const b = s.getContext('2d')!.getImageData(0, 0, s.width, s.height).data;
    return a.length === b.length && a.every((v, i) => v === b[i]);
  });
  expect(same).toBe(true);
  await page.mouse.up();
  await expect(original).toBeHidden();
});

test('methods a person can trust: the local ones first, the rest for comparison, each said in a line; smoothing for RBF', async ({ page }) => {
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  const groups = await page.locator('#method optgroup').evaluateAll((gs) => gs.map((g) => [(g as HTMLOptGroupElement).label, [...g.querySelectorAll('option')].map((o) => o.value)]));
  expect(groups).toEqual([['For faces', ['piecewise', 'smooth', 'rbf']], ['For comparison', ['rbf-paper', 'perspective', 'bilinear', 'polynomial']]]);
  await expect(page.locator('#method-about')).toContainText('Triangles between the anchors');
  await expect(page.getByLabel('Smoothing')).toBeHidden();
  await page.getByLabel('Warp method').selectOption('rbf');
  await expect(page.locator('#method-about')).toContainText('Gaussian');
  await page.getByLabel('Smoothing').fill('0.5');
  await page.getByLabel('Smoothing').press('Enter');
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export recipe' }).click();
  const { readFileSync } = await import('node:fs');
  const r = JSON.parse(readFileSync((await (await download).path())!, 'utf8'));
  expect([r.method, r.smoothing]).toEqual(['rbf', 0.5]);
});

for (const [name, viewport] of [['desktop', { width: 1400, height: 900 }], ['phone', { width: 390, height: 844 }]] as const) {
  test(`the downloads are in view without scrolling (${name}); Help opens from the top or with ?`, async ({ page }) => {
    await page.setViewportSize(viewport);
    await page.goto('/');
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
    for (const y of [0, 300, 10_000]) {
      await page.evaluate((to) => window.scrollTo(0, to), y);
      const box = (await page.getByRole('button', { name: 'Download GIF' }).boundingBox())!;
      expect(box.y).toBeGreaterThanOrEqual(0);
      expect(box.y + box.height).toBeLessThanOrEqual(viewport.height);
    }
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.keyboard.press('?');
    await expect(page.locator('#help-text')).toHaveAttribute('open', '');
    await expect(page.locator('#help-text summary')).toBeFocused();
  });
}

test('a pose that folds the photo over offers Fix folds: the anchor pulled too far comes back, the rest of the pose stays, one undo step', async ({ page }) => {
  const sample = JSON.parse(readFileSync(new URL('../../public/samples/astronaut.recipe.json', import.meta.url), 'utf8'));
  for (const method of ['piecewise', 'rbf']) {
    // Anchor 21 pulled 80 px right, through its neighbours.
    const folding = structuredClone(sample);
    folding.method = method;
    folding.keyframes[1].positions[20] = [folding.keyframes[1].positions[20][0] + 80, folding.keyframes[1].positions[20][1]];
    await page.getByLabel('Import recipe').setInputFiles({ name: `folding-${method}.recipe.json`, mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(folding)) });
    await page.getByRole('button', { name: 'Keyframe 2: surprised smile' }).click();
    await showPose(page);
    await expect(page.locator('#warning')).toContainText('fold');
    const folded = await grey(page);
    const fix = page.getByRole('button', { name: 'Fix folds' });
    await expect(fix).toBeVisible();
    await fix.click();
    await expect(page.locator('#notice')).toContainText(/Pulled back anchor 21, which moved furthest .* no longer folds over/);
    await showPose(page);
    await expect(page.locator('#warning')).toBeHidden();
    await expect(fix).toBeHidden();
    expect(changedCount(folded, await grey(page))).toBeGreaterThan(100);
    // Anchor 21 still moves right, less far; every other anchor is exactly where it was.
    const download = page.waitForEvent('download');
    await page.getByRole('button', { name: 'Export recipe' }).click();
    const fixed = JSON.parse(readFileSync((await (await download).path())!, 'utf8'));
    const dx = (r: typeof sample, i: number) => r.keyframes[1].positions[i][0] - r.anchors[i].x;
    expect(dx(fixed, 20)).toBeGreaterThan(1);
    expect(dx(fixed, 20)).toBeLessThan(dx(folding, 20));
    for (let i = 0; i < sample.anchors.length; i++) if (i !== 20) expect(fixed.keyframes[1].positions[i], `anchor ${i + 1}`).toEqual(folding.keyframes[1].positions[i]);
    await page.getByRole('button', { name: 'Undo' }).click();
    await showPose(page);
    await expect(page.locator('#warning')).toContainText('fold');
  }
});

test('Resampling: bicubic by default, the choice changes the preview and is saved in the recipe', async ({ page }) => {
  await expect(page.getByLabel('Resampling')).toHaveValue('bicubic');
  await page.getByRole('button', { name: 'Keyframe 2: surprised smile' }).click();
  await showPose(page);
  const bicubic = await grey(page);
  await page.getByLabel('Resampling').selectOption('bilinear');
  await showPose(page);
  const bilinear = await grey(page);
  expect(changedCount(bicubic, bilinear)).toBeGreaterThan(1000);
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Export recipe' }).click();
  expect(JSON.parse(readFileSync((await (await download).path())!, 'utf8')).filter).toBe('bilinear');
  await page.getByRole('button', { name: 'Undo' }).click();
  await expect(page.getByLabel('Resampling')).toHaveValue('bicubic');
});

test('while dragging, the preview is the photo at full size (up to 1024²), not a half-size stand-in', async ({ page }) => {
  const c = await centre(page, 'Anchor 21');
  await page.mouse.move(c.x, c.y);
  await page.mouse.down();
  for (let i = 1; i <= 6; i++) await page.mouse.move(c.x, c.y + i * 2);
  // Still held: the frames shown are the drag's previews, at the photo's own size.
  await expect.poll(() => page.evaluate(() => (document.getElementById('preview') as HTMLCanvasElement).dataset.frame?.startsWith('preview@')), { timeout: 10_000 }).toBe(true);
  expect(await canvasSize(page)).toEqual({ width: 512, height: 512 });
  await page.mouse.up();
  await showPose(page);
  expect(await canvasSize(page)).toEqual({ width: 512, height: 512 });
});

test('a drag changes only the dragged handle on the page, not the other anchors or the panels', async ({ page }) => {
  const c = await centre(page, 'Anchor 21');
  await page.mouse.move(c.x, c.y);
  await page.mouse.down();
  for (let i = 1; i <= 4; i++) await page.mouse.move(c.x, c.y + 2 * i);
  await waitPreview(page);
  const drawn = () => page.evaluate(() => (window as unknown as { __facewarp: { framesDrawn: number } }).__facewarp.framesDrawn);
  const before = await drawn();
  // From now on: what each further move writes into the page.
  await page.evaluate(() => {
    const w = window as unknown as { __writes: string[] };
    w.__writes = [];
    new MutationObserver((list) => {
      for (const m of list) {
        const el = (m.target.nodeType === 1 ? m.target : m.target.parentElement) as HTMLElement;
        w.__writes.push(el.getAttribute('aria-label') ?? el.id ?? el.tagName);
      }
    }).observe(document.body, { subtree: true, attributes: true, characterData: true, childList: true });
  });
  for (let i = 5; i <= 10; i++) await page.mouse.move(c.x + i, c.y + 2 * i);
  await expect.poll(drawn).toBeGreaterThan(before + 2);
  const writes = await page.evaluate(() => (window as unknown as { __writes: string[] }).__writes);
  await page.mouse.up();
  // The handle moved, and new previews were shown; nothing else was rewritten.
  expect(writes).toContain('Anchor 21');
  expect([...new Set(writes)].filter((w) => w !== 'Anchor 21' && w !== 'preview')).toEqual([]);
});

test('a handle says whom its anchor mirrors, and no longer once that is undone', async ({ page }) => {
  const handle = page.getByRole('button', { name: 'Anchor 15', exact: true });
  await expect(handle).not.toHaveAttribute('title', /mirrors/);
  await page.getByRole('button', { name: 'Guess mirror pairs' }).click();
  await expect(page.locator('#notice')).toContainText('Paired');
  // Anchors 15 and 19 are the mouth corners.
  await expect(handle).toHaveAttribute('title', 'Anchor 15 (mouth right corner), mirrors 19');
  await expect(handle).toHaveClass(/mirrored/);
  await page.getByRole('button', { name: 'Undo' }).click();
  await expect(handle).toHaveAttribute('title', 'Anchor 15 (mouth right corner)');
  await expect(handle).not.toHaveClass(/mirrored/);
  // And a click selects it (pressed), the next click elsewhere does not leave it so.
  await handle.click();
  await expect(handle).toHaveAttribute('aria-pressed', 'true');
  await page.getByRole('button', { name: 'Anchor 19', exact: true }).click();
  await expect(handle).toHaveAttribute('aria-pressed', 'false');
});
