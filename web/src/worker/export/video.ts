// Video, MP4 (H.264/AVC) or WebM (VP9), encoded by WebCodecs and muxed by Mediabunny
// (MPL-2.0; the successor of webm-muxer and mp4-muxer, by their author). This module and
// Mediabunny load only when a video export starts. Mediabunny picks the codec string (the
// AVC level) and the bitrate for the frame size, and waits for the encoder between frames.
// The file streams out as it is written (Mediabunny's StreamTarget into a PositionedFile: a
// Blob made in parts, its first megabyte kept apart for the index the muxer writes there at
// the end), so memory stays flat however many frames there are. The MP4 reserves room for
// its index at the start (fast start: it plays while it downloads).
import { FacewarpError } from '../../errors.ts';
import { PositionedFile } from './parts.ts';
import { evenPart, onWhite, opaque } from './pixels.ts';
import type { Sink, SinkInput } from './sink.ts';

export type Container = 'mp4' | 'webm';

const CODEC = { mp4: 'avc', webm: 'vp9' } as const;
const TYPE = { mp4: 'video/mp4', webm: 'video/webm' } as const;
const NAME = { mp4: 'MP4 (H.264)', webm: 'WebM (VP9)' } as const;

/** `rgba` (`w` wide) cut to its first `width` columns and `height` rows. */
function cropped(rgba: Uint8Array, w: number, width: number, height: number): Uint8Array {
  if (width === w && rgba.length === 4 * width * height) return rgba;
  const out = new Uint8Array(4 * width * height);
  for (let y = 0; y < height; y++) out.set(rgba.subarray(4 * y * w, 4 * (y * w + width)), 4 * y * width);
  return out;
}

export async function videoSink(input: SinkInput, container: Container): Promise<Sink> {
  const img = input.image;
  const clear = opaque(img.rgba);
  if (typeof VideoEncoder === 'undefined') throw new FacewarpError('VIDEO_UNSUPPORTED', 'this browser cannot encode video (no WebCodecs)');
  const { width, height } = evenPart(img.width, img.height);
  if (width < 2 || height < 2) throw new FacewarpError('VIDEO_UNSUPPORTED', `a video needs a frame of 2×2 pixels or more; this one is ${img.width}×${img.height}`);
  const mb = await import('mediabunny');
  const codec = CODEC[container];
  const settings = { width, height, quality: mb.QUALITY_HIGH, frameRate: input.fps };
  if (!(await mb.canEncodeVideo(codec, settings))) throw new FacewarpError('VIDEO_UNSUPPORTED', `this browser cannot encode ${NAME[container]} video at ${width}×${height}`);
  const file = new PositionedFile();
  const target = new mb.StreamTarget(new WritableStream({ write: (chunk) => file.write(chunk.data, chunk.position) }));
  const output = new mb.Output({
    format: container === 'mp4' ? new mb.Mp4OutputFormat({ fastStart: 'reserve' }) : new mb.WebMOutputFormat(),
    target,
  });
  let failure: unknown = null;
  const source = new mb.VideoSampleSource({ codec, quality: mb.QUALITY_HIGH, keyFrameInterval: 2 });
  // The MP4's reserved index needs the frame count: the export's (ping-pong comes back down).
  output.addVideoTrack(source, { frameRate: input.fps, maximumPacketCount: input.playbackOrder.length });
  await output.start();
  let done = false;
  return {
    add: async (f, index) => {
      if (failure) throw failure;
      const rgba = cropped(f.rgba(), img.width, width, height);
      const sample = new mb.VideoSample(clear ? rgba : onWhite(rgba), {
        format: 'RGBA', codedWidth: width, codedHeight: height, timestamp: index / input.fps, duration: 1 / input.fps,
      });
      try {
        await source.add(sample);
      } catch (e) {
        failure = e;
        throw e;
      } finally {
        sample.close();
      }
    },
    finish: async () => {
      await output.finalize();
      done = true;
      return [{ name: `${input.name}.${container}`, type: TYPE[container], bytes: file.finish(TYPE[container]) }];
    },
    close: () => {
      if (!done) void output.cancel().catch(() => {});
    },
  };
}
