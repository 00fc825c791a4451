// An export: render every frame of the recipe at the output size and stream it into one
// format's sink, reporting progress, stopping on cancel. Loaded by `import()` when an export
// starts, and each sink only for its own format, so the widget's worker carries none of this.
import { Recipe } from '../../core/index.ts';
import { FacewarpError } from '../../errors.ts';
import type { Job } from '../serve.ts';
import type { SessionPhoto } from '../session.ts';
import { frameSource } from '../source.js';
import type { ExportJob, ExportResult } from '../protocol.ts';
import { exportOrder, partRange, partsAllowed, spritePartRange } from './layout.js';
import type { ExportImage, Frame, Sink, SinkInput } from './sink.ts';
import { evenPart } from './pixels.ts';

/** The last export size of each photo (the same pixels again, so its GIF palette is known). */
const resized = new WeakMap<SessionPhoto, { size: number; image: ExportImage }>();

/** The photo resized (high-quality, by the browser) so its long side is `size`. */
async function photoAt(photo: SessionPhoto, size: number): Promise<ExportImage> {
  const k = Math.min(1, size / Math.max(photo.width, photo.height));
  if (k === 1) return photo;
  const last = resized.get(photo);
  if (last?.size === size) return last.image;
  const image = await resizedTo(photo, k);
  resized.set(photo, { size, image });
  return image;
}

async function resizedTo(photo: SessionPhoto, k: number): Promise<ExportImage> {
  const width = Math.max(1, Math.round(photo.width * k));
  const height = Math.max(1, Math.round(photo.height * k));
  const bitmap = await createImageBitmap(new ImageData(new Uint8ClampedArray(photo.rgba), photo.width, photo.height), {
    resizeWidth: width, resizeHeight: height, resizeQuality: 'high',
  });
  const c = new OffscreenCanvas(width, height);
  const ctx = c.getContext('2d')!;
  ctx.drawImage(bitmap, 0, 0);
  bitmap.close();
  return { width, height, rgba: new Uint8Array(ctx.getImageData(0, 0, width, height).data.buffer) };
}

async function sinkFor(kind: ExportJob['kind'], input: SinkInput): Promise<Sink> {
  switch (kind) {
    case 'gif': return (await import('./gif.ts')).gifSink(input);
    case 'mp4':
    case 'webm': return (await import('./video.ts')).videoSink(input, kind);
    case 'frames': return (await import('./frames.ts')).framesSink(input);
    case 'sprite': return (await import('./sprite.ts')).spriteSink(input);
  }
}

/** Render `job` from the session's photo (and a morph's second photo, at its own size:
 * the core scales and aligns it). Resolves to null if cancelled. */
export async function exportAnimation(job: ExportJob, photo: SessionPhoto | null, photo2: SessionPhoto | null, ctl: Job): Promise<ExportResult | null> {
  if (!photo) throw new FacewarpError('NO_PHOTO', 'no photo loaded');
  // A part (several workers side by side): of a GIF, a zip of frames or sprite sheets, one of `of`.
  const part = job.part;
  if (part && (!partsAllowed(job.kind) || !(Number.isInteger(part.index) && Number.isInteger(part.of) && part.of >= 1 && part.index >= 0 && part.index < part.of))) {
    throw new FacewarpError('BAD_PARAMETER', `a ${job.kind} export cannot be made in parts (part ${part.index} of ${part.of})`);
  }
  // (A video of odd sides loses its last column or row: video.ts `evenPart`.)
  const img = await photoAt(photo, job.size);
  let recipe = Recipe.parse(job.recipe);
  if (recipe.width !== img.width || recipe.height !== img.height) {
    const scaled = recipe.scaledTo(img.width, img.height);
    recipe.free();
    recipe = scaled;
  }
  let source;
  try {
    source = frameSource(recipe, img.rgba, photo2);
  } catch (e) {
    recipe.free();
    throw e;
  }
  const times = recipe.frameTimes();
  const playback = Array.from(recipe.playbackOrder());
  const order = exportOrder(job.kind, times.length, playback);
  // This worker's run of the frames (all of them for a whole file; whole sheets of a sprite
  // export).
  const [from, to] = !part ? [0, order.length] : job.kind === 'sprite' ? spritePartRange(order.length, img.width, img.height, part.index, part.of) : partRange(order.length, part.index, part.of);
  let sink: Sink | null = null;
  // Frames stream into the sink one at a time (nothing is held per frame), so memory stays
  // flat however long the animation; ping-pong renders the way back again.
  try {
    sink = await sinkFor(job.kind, {
      name: job.name, made: job.made ?? Date.now(), dither: job.dither, fps: recipe.fps, loopMode: recipe.loopMode, loopCount: recipe.loopCount,
      frameCount: times.length, playbackOrder: playback, image: img, palette: source.morph ? source.paletteSource() : undefined,
      part: { first: !part || part.index === 0, last: !part || part.index === part.of - 1 },
    });
    const frame = (k: number) => {
      source.render(recipe.positionsAt(times[k]), times[k]).free();
      let copy: Uint8Array | null = null;
      return { rgba: () => (copy ??= source.output()), addToGif: (gif, delay) => source.addToGif(gif, delay), followInGif: (gif) => source.followInGif(gif) } satisfies Frame;
    };
    // A part that starts mid-file starts from the frame before its first, as the whole file
    // would (its first frame is written as what changed since then).
    if (from > 0 && from < to) sink.follow?.(frame(order[from - 1]));
    let reported = -Infinity;
    for (let i = from; i < to; i++) {
      await ctl.yield();
      if (ctl.cancelled()) return null;
      ctl.checkEngine();
      const k = order[i];
      await sink.add(frame(k), i, k);
      // Ten times a second is enough for a progress bar, and the page's thread, which shares
      // the cores with the workers, then spends next to nothing on it.
      const now = performance.now();
      if (now - reported >= 100) {
        reported = now;
        ctl.progress((i + 1 - from) / (to - from + 1));
      }
    }
    const files = await sink.finish();
    const shown = job.kind === 'mp4' || job.kind === 'webm' ? evenPart(img.width, img.height) : img;
    return { files, width: shown.width, height: shown.height, frames: to - from };
  } finally {
    sink?.close();
    source.free();
    recipe.free();
  }
}
