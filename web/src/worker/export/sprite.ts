// Sprite sheets: every frame once in a near-square grid (layout.js), as many sheets as the
// size limit needs, and one JSON saying which frame is where. Only the sheet being filled
// is held: a full sheet is encoded and let go before the next begins. A part (whole sheets,
// by one worker of several) writes its sheets, the last part the JSON too.
import { strToU8 } from 'fflate';
import { sheetName, spriteGrid, spriteLayout } from './layout.js';
import { pngOf } from './pixels.ts';
import type { PngEncoder } from './frames.ts';
import type { ExportFile } from '../protocol.ts';
import type { Sink, SinkInput } from './sink.ts';

export function spriteSink(input: SinkInput, encode: PngEncoder = pngOf): Sink {
  const { width, height } = input.image;
  const grid = spriteGrid(input.frameCount, width, height);
  const base = `${input.name}-sprites`;
  const files: ExportFile[] = [];
  let sheet: Uint8Array | null = null;
  let current = -1;
  const seen = new Set<number>();
  const flush = async () => {
    if (!sheet) return;
    const png = await encode(sheet, grid.sheetWidth, grid.sheetHeight);
    files.push({ name: sheetName(base, current, grid.sheets), type: 'image/png', bytes: png.buffer as ArrayBuffer });
    sheet = null;
  };
  return {
    add: async (frame, _index, k) => {
      if (seen.has(k)) return;
      seen.add(k);
      const { sheet: s, x, y } = grid.at(k);
      if (s !== current) {
        await flush();
        current = s;
        sheet = new Uint8Array(grid.sheetWidth * grid.sheetHeight * 4);
      }
      const f = frame.rgba();
      for (let row = 0; row < height; row++) sheet!.set(f.subarray(row * width * 4, (row + 1) * width * 4), ((y + row) * grid.sheetWidth + x) * 4);
    },
    finish: async () => {
      await flush();
      if (input.part?.last === false) return files;
      const layout = spriteLayout({ base, frameCount: input.frameCount, width, height, fps: input.fps, loop: input.loopMode, playbackOrder: input.playbackOrder });
      return [...files, { name: `${base}.json`, type: 'application/json', bytes: strToU8(JSON.stringify(layout, null, 2)).buffer as ArrayBuffer }];
    },
    close: () => {
      sheet = null;
    },
  };
}
