// A finger on a phone-sized screen: dragging an anchor in the editor moves it with the
// finger (the page does not scroll instead), Undo brings it back; an interactive widget
// follows a finger too, and a finger swiping over a widget elsewhere scrolls the page; two
// fingers pinch the view larger. Touches go through Chromium's
// own touch input (CDP), as a touchscreen sends them, not synthetic pointer events.
import { expect, test, type BrowserContext, type Page } from '@playwright/test';
import { openApp } from './helpers.ts';

test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });

type Point = { x: number; y: number };

/** Fingers put down at `from`, moved to `to` (one point each) in `steps`, and lifted. */
async function touches(context: BrowserContext, page: Page, from: Point[], to: Point[], steps = 10): Promise<void> {
  const cdp = await context.newCDPSession(page);
  const at = (k: number) => from.map((p, i) => ({ x: p.x + ((to[i].x - p.x) * k) / steps, y: p.y + ((to[i].y - p.y) * k) / steps, id: i + 1 }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let k = 1; k <= steps; k++) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(k) });
    await page.waitForTimeout(16);
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

/** One finger put down at (x, y), moved by (dx, dy) in `steps`, and lifted. */
const fingerDrag = (context: BrowserContext, page: Page, x: number, y: number, dx: number, dy: number, steps = 10) =>
  touches(context, page, [{ x, y }], [{ x: x + dx, y: y + dy }], steps);

test('a finger drags an anchor on a phone: it follows, the page stays put, Undo brings it back', async ({ page, context }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  const handle = page.locator('[data-view="destination"] [data-anchor]').nth(30);
  const view = page.locator('.viewport[data-view="destination"]');
  await handle.scrollIntoViewIfNeeded();
  const before = (await handle.boundingBox())!;
  const v0 = (await view.boundingBox())!;
  // Where the handle is in its view (the page may scroll to reach Undo).
  const moved = async () => {
    const [b, v] = [(await handle.boundingBox())!, (await view.boundingBox())!];
    return [Math.round(b.x - v.x - (before.x - v0.x)), Math.round(b.y - v.y - (before.y - v0.y))];
  };
  const scrolled = await page.evaluate(() => scrollY);
  const frame = await page.locator('#preview').getAttribute('data-frame');
  await fingerDrag(context, page, before.x + before.width / 2, before.y + before.height / 2, 24, 18);
  await expect.poll(moved).toEqual([24, 18]);
  expect(await page.evaluate(() => scrollY)).toBe(scrolled);
  // The preview was drawn again for the new pose.
  await expect.poll(() => page.locator('#preview').getAttribute('data-frame')).not.toBe(frame);
  await page.getByRole('button', { name: 'Undo' }).tap();
  await expect.poll(moved).toEqual([0, 0]);
});

test('an interactive widget follows a finger, and the host page does not scroll', async ({ page, context }) => {
  await page.goto('http://127.0.0.1:4174/embed.html');
  await expect.poll(() => page.evaluate(() => (window as unknown as { widgetEvents?: Record<string, number> }).widgetEvents?.['hover:ready'] ?? 0), { timeout: 30_000 }).toBe(1);
  await page.locator('#hover').scrollIntoViewIfNeeded();
  await page.evaluate(() => (document.getElementById('hover') as unknown as { pause(): void }).pause());
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById('hover')!.shadowRoot!.querySelector('canvas')!;
    return Array.from(c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 16 === 0));
  });
  const shown = await pixels();
  const box = (await page.locator('#hover').boundingBox())!;
  const scrolled = await page.evaluate(() => scrollY);
  // Anchor 21, the lower lip, near (220, 158) of 512 in the expression pose.
  await fingerDrag(context, page, box.x + (220.5 / 512) * box.width, box.y + (158.5 / 512) * box.height, 0, 20, 6);
  await expect.poll(async () => (await pixels()).some((v, i) => v !== shown[i]), { timeout: 10_000 }).toBe(true);
  expect(await page.evaluate(() => scrollY)).toBe(scrolled);
});

test('a finger swiping over a widget scrolls the page: a playing widget, and an interactive one away from its points (which it shows without a hover)', async ({ page, context }) => {
  // An article on a phone with two full-width widgets in it (a widget had taken every
  // touch: swiping over its photo did not scroll the page).
  await page.route('http://127.0.0.1:4174/article.html', (route) => route.fulfill({
    contentType: 'text/html',
    body: `<!doctype html><meta charset="utf-8"><meta name="viewport" content="width=device-width"><body style="margin:0">
<script type="module" src="/widget/face-warp.js"></script><p style="height:300px">An article.</p>
<face-warp id="plain" src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" autoplay loop></face-warp><p style="height:300px">More.</p>
<face-warp id="inter" src="/samples/astronaut.png" recipe="/samples/astronaut.recipe.json" interactive></face-warp><p style="height:2000px">The end.</p>`,
  }));
  await page.goto('http://127.0.0.1:4174/article.html');
  await expect.poll(() => page.evaluate(() => [...document.querySelectorAll('face-warp')].every((w) => (w as unknown as { frameCount: number }).frameCount > 1)), { timeout: 30_000 }).toBe(true);
  // No hover on a touch screen: the interactive widget shows its points without one.
  const handles = (id: string) => page.evaluate((id) => { const h = document.getElementById(id)!.shadowRoot!.querySelector<HTMLElement>('[part=handles]')!; return h.hidden ? 'hidden' : getComputedStyle(h).opacity; }, id);
  await expect.poll(() => handles('inter')).toBe('1');
  expect(await handles('plain')).toBe('hidden');
  for (const id of ['plain', 'inter']) {
    await page.evaluate((id) => document.getElementById(id)!.scrollIntoView({ block: 'center' }), id);
    await page.waitForTimeout(200);
    const box = (await page.locator(`#${id}`).boundingBox())!;
    const scrolled = await page.evaluate(() => scrollY);
    // Up over the suit, well away from the face's points.
    await fingerDrag(context, page, box.x + box.width * 0.3, box.y + box.height * 0.85, 0, -200, 20);
    await expect.poll(() => page.evaluate(() => scrollY), { message: id }).toBeGreaterThan(scrolled + 100);
  }
});

test('two fingers pinch the photo larger, anchors and all, and move no anchor', async ({ page, context }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  const view = page.locator('.viewport[data-view="destination"]');
  await view.scrollIntoViewIfNeeded();
  const a = page.locator('[data-view="destination"] [data-anchor]').nth(0);
  const b = page.locator('[data-view="destination"] [data-anchor]').nth(16);
  const apart = async () => {
    const [p, q] = [(await a.boundingBox())!, (await b.boundingBox())!];
    return Math.hypot(p.x - q.x, p.y - q.y);
  };
  const d0 = await apart();
  const v = (await view.boundingBox())!;
  const [cx, cy] = [v.x + v.width / 2, v.y + v.height / 2];
  await touches(context, page, [{ x: cx - 30, y: cy }, { x: cx + 30, y: cy }], [{ x: cx - 60, y: cy }, { x: cx + 60, y: cy }]);
  // The fingers went from 60 to 120 px apart: the photo is drawn twice as large.
  await expect.poll(async () => (await apart()) / d0).toBeGreaterThan(1.8);
  expect((await apart()) / d0).toBeLessThan(2.2);
  // Nothing was moved by the pinch: Undo has nothing to undo.
  await expect(page.getByRole('button', { name: 'Undo' })).toBeDisabled();
});
