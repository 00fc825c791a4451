// GIF: one global palette from the photo (a morph: both photos), frames streamed into the
// core's encoder (gif.rs), the whole file or one part of it (several workers side by side).
import { GifEncoder, gifDelay } from '../../core/index.ts';
import { gifLoops } from './layout.js';
import { FileParts } from './parts.ts';
import { onWhite, opaque } from './pixels.ts';
import type { Sink, SinkInput } from './sink.ts';

/** Palettes learnt, by the pixels they were learnt from (the photo at the export's size,
 * kept by the worker while the photo is there): learning one takes 0.2–0.5 s at 1024², so a
 * second export of the same photo, or a second part made by this worker, does not again. */
const palettes = new WeakMap<Uint8Array, Uint8Array>();

export function gifSink(input: SinkInput): Sink {
  const img = input.image;
  const clear = opaque(img.rgba);
  const source = input.palette ?? img.rgba;
  const loops = gifLoops(input.loopMode, input.loopCount);
  // (A transparent photo's palette is learnt from it on white: keyed by the photo too.)
  const known = palettes.get(source);
  const gif = known ? GifEncoder.withPalette(img.width, img.height, known, input.dither, loops) : new GifEncoder(img.width, img.height, clear ? source : onWhite(source), input.dither, loops);
  if (!known) palettes.set(source, gif.palette());
  const { first, last } = input.part ?? { first: true, last: true };
  // A later part: the first part carries the header (the same palette: every part builds it
  // from the same pixels).
  if (!first) gif.dropHeader();
  const delay = gifDelay(input.fps);
  // The file leaves wasm memory frame by frame (a long export would otherwise keep its
  // whole file, and wasm memory never shrinks), into a Blob made in parts.
  const parts = new FileParts();
  return {
    add: async (frame) => {
      // An opaque photo's frames go to the encoder without leaving wasm memory.
      if (clear) frame.addToGif(gif, delay);
      else gif.addFrame(onWhite(frame.rgba()), delay);
      parts.push(gif.takeBytes());
    },
    follow: (frame) => {
      if (clear) frame.followInGif(gif);
      else gif.followFrame(onWhite(frame.rgba()));
    },
    finish: async () => {
      parts.push(last ? gif.finish() : gif.finishPart());
      return [{ name: `${input.name}.gif`, type: 'image/gif', bytes: parts.finish('image/gif') }];
    },
    close: () => gif.free(),
  };
}
