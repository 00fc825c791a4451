import { chromium } from '@playwright/test';
import { mkdirSync } from 'node:fs';
mkdirSync('/tmp/shots', { recursive: true });
const b = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu'] });
for (const [name, viewport] of [['desktop', { width: 1280, height: 860 }], ['phone', { width: 390, height: 844 }]]) {
  const p = await b.newPage({ viewport, deviceScaleFactor: name === 'phone' ? 2 : 1 });
  await p.goto('http://127.0.0.1:5199/');
  await p.waitForSelector('body[data-ready="true"]');
  await p.evaluate(() => new Promise((r) => { const q = indexedDB.deleteDatabase('facewarp'); q.onsuccess = q.onerror = () => r(); }));
  await p.reload(); await p.waitForSelector('body[data-ready="true"]');
  await p.getByRole('button', { name: 'Pause' }).click();
  await p.getByRole('button', { name: 'Find face' }).click();
  await p.getByRole('button', { name: 'Replace anchors' }).click({ timeout: 60000 });
  await p.waitForSelector('#notice:not([hidden])');
  await p.getByLabel('Expression').selectOption(process.argv[2] ?? 'happy');
  await p.waitForTimeout(1500);
  await p.screenshot({ path: `/tmp/shots/face-${name}.png`, fullPage: name === 'phone' });
  if (name === 'desktop') {
    // Source and warped pose side by side at 1:1, cropped to the face.
    for (const e of ['happy', 'surprise', 'sad', 'anger', 'fear', 'disgust', 'wink-left', 'big-smile']) {
      await p.getByLabel('Expression').selectOption(e);
      await p.waitForTimeout(900);
      const png = await p.evaluate(() => {
        const s = document.getElementById('source'), v = document.getElementById('preview');
        const c = document.createElement('canvas'); c.width = 2 * 200 * 2; c.height = 200 * 2;
        const g = c.getContext('2d'); g.imageSmoothingEnabled = false;
        g.drawImage(s, 120, 40, 200, 200, 0, 0, 400, 400); g.drawImage(v, 120, 40, 200, 200, 400, 0, 400, 400);
        return c.toDataURL('image/png');
      });
      (await import('node:fs')).writeFileSync(`/tmp/shots/expr-${e}.png`, Buffer.from(png.split(',')[1], 'base64'));
    }
  }
  await p.close();
}
await b.close();
