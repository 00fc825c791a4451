// What the browser keeps: autosave when storage is full, two tabs on one project, the close
// warning, and forgetting the project.
import { expect, test, type Page } from '@playwright/test';
import { openApp } from './helpers.ts';

/** The saved project's first anchor x in the edited pose, read straight from IndexedDB. */
async function savedX(page: Page): Promise<number | null> {
  return page.evaluate(() => new Promise<number | null>((resolve) => {
    const r = indexedDB.open('facewarp', 1);
    r.onupgradeneeded = () => r.result.createObjectStore('projects');
    r.onsuccess = () => {
      const db = r.result;
      const g = db.transaction('projects').objectStore('projects').get('current');
      g.onsuccess = () => {
        db.close();
        const v = g.result as { recipe: string } | undefined;
        resolve(v ? JSON.parse(v.recipe).keyframes[1].positions[0][0] : null);
      };
    };
  }));
}

async function nudge(page: Page, key = 'ArrowRight'): Promise<void> {
  const handle = page.getByRole('button', { name: 'Anchor 1', exact: true });
  await handle.focus();
  // Picked up (selected), the arrow keys move it; otherwise they go to the next anchor.
  if ((await handle.getAttribute('aria-pressed')) !== 'true') await page.keyboard.press('Enter');
  await page.keyboard.press(key);
}

test('with storage full the app keeps working, says so, and offers the recipe as a download', async ({ page }) => {
  await page.addInitScript(() => {
    const put = IDBObjectStore.prototype.put;
    IDBObjectStore.prototype.put = function (this: IDBObjectStore, ...args: Parameters<typeof put>) {
      if ((window as unknown as { __full?: boolean }).__full) {
        const tx = this.transaction;
        Object.defineProperty(tx, 'error', { get: () => new DOMException('The quota has been exceeded.', 'QuotaExceededError') });
        throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
      }
      return put.apply(this, args);
    };
  });
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.evaluate(() => ((window as unknown as { __full?: boolean }).__full = true));
  await nudge(page);
  await expect(page.locator('#notice')).toContainText('storage for this site is full');
  await expect(page.getByRole('alert')).toBeHidden();
  // Editing goes on, and the recipe can be downloaded from the message.
  await nudge(page);
  const download = page.waitForEvent('download');
  await page.locator('#notice').getByRole('button', { name: 'Download recipe' }).click();
  const d = await download;
  expect(d.suggestedFilename()).toBe('astronaut.recipe.json');
  // Once space is back, saving resumes.
  await page.evaluate(() => ((window as unknown as { __full?: boolean }).__full = false));
  await nudge(page);
  await expect(page.locator('#notice')).toContainText('Saving works again');
});

test('two tabs on one project do not silently overwrite each other', async ({ context }) => {
  const a = await context.newPage();
  await openApp(a, { fresh: true });
  await a.getByRole('button', { name: 'Pause' }).click();
  await nudge(a);
  await expect.poll(() => savedX(a)).not.toBeNull();
  const x0 = (await savedX(a))!;

  const b = await context.newPage();
  await b.goto('/');
  await expect(b.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await b.getByRole('button', { name: 'Pause' }).click();
  for (let i = 0; i < 5; i++) await nudge(b);
  await expect.poll(() => savedX(b)).toBeCloseTo(x0 + 5, 6);
  // Tab A hears of it at once, and its next edit does not overwrite tab B's work.
  await expect(a.locator('#notice')).toContainText('changed in another tab');
  await nudge(a, 'ArrowLeft');
  await a.waitForTimeout(800);
  expect(await savedX(a)).toBeCloseTo(x0 + 5, 6);
  // Keeping A's version is a choice, and then B is told.
  await a.locator('#notice').getByRole('button', { name: 'Keep this tab’s version' }).click();
  await expect.poll(() => savedX(a)).toBeCloseTo(x0 - 1, 6);
  await expect(b.locator('#notice')).toContainText('changed in another tab');
  // B takes A's version by reloading.
  await b.locator('#notice').getByRole('button', { name: 'Open the other tab’s version' }).click();
  await expect(b.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(b.locator('#notice')).toBeHidden();
  expect(await savedX(b)).toBeCloseTo(x0 - 1, 6);
});

test('closing warns only while a change is not saved yet', async ({ page }) => {
  // Whether leaving would ask: a cancelable beforeunload, as the browser sends on close.
  // (Headless Chromium shows no dialog for page.close, so the event itself is checked.)
  const wouldAsk = () => page.evaluate(() => {
    const e = new Event('beforeunload', { cancelable: true });
    window.dispatchEvent(e);
    return e.defaultPrevented;
  });
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  expect(await wouldAsk()).toBe(false);
  // Straight after an edit, before the autosave ran (0.3 s later): it asks. The key press
  // and the check run in one go, so a slow machine cannot let the autosave slip between.
  const askedRightAfter = await page.evaluate(() => {
    const handle = [...document.querySelectorAll<HTMLElement>('[data-view="destination"] [data-anchor]')][0];
    handle.focus();
    handle.dispatchEvent(new KeyboardEvent('keydown', { key: 'Enter', bubbles: true, cancelable: true }));
    handle.dispatchEvent(new KeyboardEvent('keydown', { key: 'ArrowRight', bubbles: true, cancelable: true }));
    const e = new Event('beforeunload', { cancelable: true });
    window.dispatchEvent(e);
    return e.defaultPrevented;
  });
  expect(askedRightAfter).toBe(true);
  await expect.poll(() => savedX(page)).not.toBeNull();
  // Saved: it does not.
  await expect.poll(wouldAsk).toBe(false);
  // A reload keeps what was saved.
  const x = await savedX(page);
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  expect(await savedX(page)).toBe(x);
});

test('a save under way when the project is forgotten does not bring the project back', async ({ page }) => {
  // Each save encodes the photo first: make that take 1.5 s, so a save is still under way
  // when Forget is pressed.
  await page.addInitScript(() => {
    const encode = OffscreenCanvas.prototype.convertToBlob;
    OffscreenCanvas.prototype.convertToBlob = async function (this: OffscreenCanvas, ...args: Parameters<typeof encode>) {
      const blob = await encode.apply(this, args);
      await new Promise((r) => setTimeout(r, 1500));
      return blob;
    };
  });
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByRole('button', { name: 'Anchor 1', exact: true }).focus();
  await page.keyboard.press('Delete');
  await expect(page.locator('#anchor-count')).toHaveText('36');
  await page.waitForTimeout(500); // the autosave has started and is encoding the photo
  await page.getByRole('button', { name: 'Forget this project' }).click();
  await page.getByRole('button', { name: 'Forget', exact: true }).click();
  await expect(page.locator('#notice')).toContainText('Forgotten');
  await expect(page.locator('#anchor-count')).toHaveText('37');
  await page.waitForTimeout(2500); // past the end of that save
  expect(await savedX(page)).toBeNull();
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.locator('#anchor-count')).toHaveText('37');
});

test('Forget this project deletes what the browser stored and opens the sample', async ({ page }) => {
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByRole('button', { name: 'Anchor 1', exact: true }).focus();
  await page.keyboard.press('Delete');
  await expect(page.locator('#anchor-count')).toHaveText('36');
  await expect.poll(() => savedX(page)).not.toBeNull();
  await page.getByRole('button', { name: 'Forget this project' }).click();
  await page.getByRole('button', { name: 'Forget', exact: true }).click();
  await expect(page.locator('#notice')).toContainText('Forgotten');
  await expect(page.locator('#anchor-count')).toHaveText('37');
  await page.waitForTimeout(600);
  const stored = await page.evaluate(async () => ({
    dbs: (await indexedDB.databases()).map((d) => d.name),
    local: localStorage.length,
    session: sessionStorage.length,
  }));
  expect(stored).toEqual({ dbs: [], local: 0, session: 0 });
  // After a reload the sample opens (nothing was saved again).
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.locator('#anchor-count')).toHaveText('37');
});

/** Make IndexedDB refuse its next `n` opens in this page (storage failing at start-up). */
async function failOpens(page: Page, n: number): Promise<void> {
  await page.addInitScript((count) => {
    let left = count;
    const open = indexedDB.open.bind(indexedDB);
    indexedDB.open = ((...args: Parameters<typeof open>) => {
      if (left-- > 0) {
        (window as unknown as { __failedOpens?: number }).__failedOpens = ((window as unknown as { __failedOpens?: number }).__failedOpens ?? 0) + 1;
        throw new DOMException('injected failure', 'UnknownError');
      }
      return open(...args);
    }) as typeof indexedDB.open;
  }, n);
}

test('storage failing for a moment at start-up: the saved project still opens', async ({ browser }) => {
  const context = await browser.newContext();
  const page = await context.newPage();
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await nudge(page);
  await expect.poll(() => savedX(page)).not.toBeNull();
  const handleAt = (p: Page) => p.evaluate(() => document.querySelector<HTMLElement>('[data-view="destination"] [data-anchor="0"]')!.style.transform);
  const edited = await handleAt(page);
  const next = await context.newPage();
  await failOpens(next, 1);
  await page.close();
  await next.goto('/');
  await expect(next.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  expect(await next.evaluate(() => (window as unknown as { __failedOpens?: number }).__failedOpens)).toBe(1);
  // Tried again: the edited project, not the sample, and no word of failure.
  expect(await handleAt(next)).toBe(edited);
  await expect(next.locator('#notice')).toBeHidden();
  await context.close();
});

test('storage failing at every try at start-up: the sample opens and never overwrites the saved project', async ({ browser }) => {
  const context = await browser.newContext();
  const page = await context.newPage();
  await openApp(page, { fresh: true });
  await page.getByRole('button', { name: 'Pause' }).click();
  await nudge(page);
  await nudge(page);
  await expect.poll(() => savedX(page)).not.toBeNull();
  const mine = await savedX(page);
  await page.close();
  const next = await context.newPage();
  await failOpens(next, 3);
  await next.goto('/');
  await expect(next.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(next.locator('#notice')).toContainText('will not save over it');
  // An edit here (on the sample) must not go over the project it could not read, nor be
  // taken for another tab's.
  await next.getByRole('button', { name: 'Pause' }).click();
  await nudge(next, 'ArrowLeft');
  await expect(next.locator('#notice')).toContainText('does not save over it');
  await expect(next.locator('#notice')).not.toContainText('another tab');
  await next.waitForTimeout(800);
  expect(await savedX(next)).toBe(mine);
  // Choosing to keep this tab's work sets the saved project aside (kept), then saves.
  await next.locator('#notice').getByRole('button', { name: /Keep this one/ }).click();
  await expect.poll(() => savedX(next)).not.toBe(mine);
  const aside = await next.evaluate(() => new Promise<number>((resolve) => {
    const r = indexedDB.open('facewarp', 1);
    r.onsuccess = () => {
      const k = r.result.transaction('projects').objectStore('projects').getAllKeys();
      k.onsuccess = () => resolve((k.result as string[]).filter((key) => String(key).startsWith('aside-')).length);
    };
  }));
  expect(aside).toBe(1);
  await context.close();
});
