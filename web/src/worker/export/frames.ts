// PNG frames in a zip (fflate's streaming Zip: each PNG goes into the zip as it is made,
// stored, not compressed again, and the zip into a Blob made in parts), with a manifest;
// each animation frame once, every file dated when the export was asked for. A part (a run
// of the frames, by one worker of several) is a zip of its own, the last with the manifest:
// `zip-join.ts` joins them.
import { strToU8, Zip, ZipPassThrough } from 'fflate';
import { FileParts } from './parts.ts';
import { frameFileName, framesManifest } from './layout.js';
import { pngOf } from './pixels.ts';
import type { Sink, SinkInput } from './sink.ts';

export type PngEncoder = (rgba: Uint8Array, width: number, height: number) => Promise<Uint8Array>;

export function framesSink(input: SinkInput, encode: PngEncoder = pngOf): Sink {
  const { width, height } = input.image;
  const parts = new FileParts();
  let failure: Error | null = null;
  const zip = new Zip((err, chunk) => {
    if (err) failure = err;
    else parts.push(chunk);
  });
  const put = (name: string, bytes: Uint8Array) => {
    const entry = new ZipPassThrough(name);
    entry.mtime = input.made;
    zip.add(entry);
    entry.push(bytes, true);
    if (failure) throw failure;
  };
  const seen = new Set<string>();
  return {
    add: async (frame, _index, k) => {
      const name = frameFileName(k);
      if (seen.has(name)) return;
      seen.add(name);
      put(name, await encode(frame.rgba(), width, height));
    },
    finish: async () => {
      if (input.part?.last !== false) put('frames.json', strToU8(JSON.stringify(framesManifest(input.frameCount, width, height), null, 2)));
      zip.end();
      if (failure) throw failure;
      return [{ name: `${input.name}-frames.zip`, type: 'application/zip', bytes: parts.finish('application/zip') }];
    },
    close: () => {},
  };
}
