// A sprite sheet: every frame once in a near-square grid (layout.js), one PNG and its JSON.
import { strToU8 } from 'fflate';
import { spriteGrid, spriteLayout } from './layout.js';
import { pngOf } from './pixels.ts';
import type { PngEncoder } from './frames.ts';
import type { Sink, SinkInput } from './sink.ts';

export function spriteSink(input: SinkInput, encode: PngEncoder = pngOf): Sink {
  const { width, height } = input.image;
  const grid = spriteGrid(input.frameCount, width, height);
  const sheet = new Uint8Array(grid.sheetWidth * grid.sheetHeight * 4);
  const seen = new Set<number>();
  const image = `${input.name}-sprites.png`;
  return {
    add: async (frame, _index, k) => {
      if (seen.has(k)) return;
      seen.add(k);
      const f = frame.rgba();
      const { x, y } = grid.at(k);
      for (let row = 0; row < height; row++) sheet.set(f.subarray(row * width * 4, (row + 1) * width * 4), ((y + row) * grid.sheetWidth + x) * 4);
    },
    finish: async () => {
      const png = await encode(sheet, grid.sheetWidth, grid.sheetHeight);
      const layout = spriteLayout({ image, frameCount: input.frameCount, width, height, fps: input.fps, loop: input.loopMode, playbackOrder: input.playbackOrder });
      return [
        { name: image, type: 'image/png', bytes: png.buffer as ArrayBuffer },
        { name: `${input.name}-sprites.json`, type: 'application/json', bytes: strToU8(JSON.stringify(layout, null, 2)).buffer as ArrayBuffer },
      ];
    },
    close: () => {},
  };
}
