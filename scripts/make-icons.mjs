#!/usr/bin/env node
// The app's icons for its web manifest (public/icons/icon-192.png, icon-512.png): the
// favicon's design (an orange disc, two eyes, a smile) drawn at each size, antialiased by
// 4×4 supersampling. Run once; the PNGs are committed.
import { writeFileSync } from 'node:fs';
import { PNG } from 'pngjs';

const inside = (x, y) => {
  // In the favicon's 32-unit box.
  const disc = (cx, cy, r) => (x - cx) ** 2 + (y - cy) ** 2 <= r * r;
  if (!disc(16, 16, 15)) return null;
  if (disc(11, 13, 2.2) || disc(21, 13, 2.2)) return 'white';
  // The smile: a band around the quadratic curve from (9, 19) through (16, 22.5) to (23, 19).
  if (x >= 8.3 && x <= 23.7) {
    const t = (x - 9) / 14;
    const cy = 19 + 7 * t * (1 - t);
    if (Math.abs(y - cy) <= 1.3) return 'white';
  }
  return 'orange';
};
const COLOUR = { orange: [0xc2, 0x41, 0x0c], white: [255, 255, 255] };
for (const size of [192, 512]) {
  const png = new PNG({ width: size, height: size });
  for (let py = 0; py < size; py++) for (let px = 0; px < size; px++) {
    const acc = [0, 0, 0, 0];
    for (let sy = 0; sy < 4; sy++) for (let sx = 0; sx < 4; sx++) {
      const k = inside(((px + (sx + 0.5) / 4) / size) * 32, ((py + (sy + 0.5) / 4) / size) * 32);
      if (!k) continue;
      for (let c = 0; c < 3; c++) acc[c] += COLOUR[k][c];
      acc[3] += 255;
    }
    const n = acc[3] / 255;
    const i = (py * size + px) * 4;
    for (let c = 0; c < 3; c++) png.data[i + c] = n ? Math.round(acc[c] / n) : 0;
    png.data[i + 3] = Math.round(acc[3] / 16);
  }
  writeFileSync(new URL(`../public/icons/icon-${size}.png`, import.meta.url), PNG.sync.write(png));
}
console.log('public/icons/icon-192.png, icon-512.png');
