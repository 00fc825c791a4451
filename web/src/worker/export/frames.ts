// PNG frames in a zip (fflate), with a manifest; each animation frame once.
import { strToU8, zipSync } from 'fflate';
import { frameFileName, framesManifest } from './layout.js';
import { pngOf } from './pixels.ts';
import type { Sink, SinkInput } from './sink.ts';

export type PngEncoder = (rgba: Uint8Array, width: number, height: number) => Promise<Uint8Array>;

export function framesSink(input: SinkInput, encode: PngEncoder = pngOf): Sink {
  const { width, height } = input.image;
  const files: Record<string, Uint8Array> = {};
  return {
    add: async (frame, _index, k) => {
      const name = frameFileName(k);
      if (!files[name]) files[name] = await encode(frame.rgba(), width, height);
    },
    finish: async () => {
      files['frames.json'] = strToU8(JSON.stringify(framesManifest(input.frameCount, width, height), null, 2));
      // PNGs are compressed already: store them.
      const zip = zipSync(files, { level: 0 });
      return [{ name: `${input.name}-frames.zip`, type: 'application/zip', bytes: zip.buffer as ArrayBuffer }];
    },
    close: () => {},
  };
}
