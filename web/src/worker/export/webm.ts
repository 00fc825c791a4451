// WebM (VP9) through WebCodecs and webm-muxer; this module (and the muxer) load only when
// a video export starts.
import { ArrayBufferTarget, Muxer } from 'webm-muxer';
import { FacewarpError } from '../../errors.ts';
import { onWhite, opaque } from './pixels.ts';
import type { Sink, SinkInput } from './sink.ts';

export async function webmSink(input: SinkInput): Promise<Sink> {
  const img = input.image;
  const clear = opaque(img.rgba);
  if (typeof VideoEncoder === 'undefined') throw new FacewarpError('VIDEO_UNSUPPORTED', 'this browser cannot encode video (no WebCodecs)');
  const config: VideoEncoderConfig = { codec: 'vp09.00.10.08', width: img.width, height: img.height, bitrate: 4_000_000, framerate: input.fps };
  if (!(await VideoEncoder.isConfigSupported(config)).supported) throw new FacewarpError('VIDEO_UNSUPPORTED', 'this browser cannot encode VP9 video');
  const muxer = new Muxer({ target: new ArrayBufferTarget(), video: { codec: 'V_VP9', width: img.width, height: img.height, frameRate: input.fps } });
  let failure: unknown = null;
  const encoder = new VideoEncoder({ output: (chunk, meta) => muxer.addVideoChunk(chunk, meta), error: (e) => (failure = e) });
  encoder.configure(config);
  const us = 1e6 / input.fps;
  return {
    add: async (f, index) => {
      if (failure) throw failure;
      const frame = new VideoFrame(clear ? f.rgba() : onWhite(f.rgba()), { format: 'RGBA', codedWidth: img.width, codedHeight: img.height, timestamp: Math.round(index * us), duration: Math.round(us) });
      encoder.encode(frame, { keyFrame: index % 50 === 0 });
      frame.close();
      // Keep the encoder's queue short so memory stays flat.
      while (encoder.encodeQueueSize > 4) await new Promise((r) => setTimeout(r, 1));
    },
    finish: async () => {
      await encoder.flush();
      if (failure) throw failure;
      muxer.finalize();
      return [{ name: `${input.name}.webm`, type: 'video/webm', bytes: muxer.target.buffer }];
    },
    close: () => {
      if (encoder.state !== 'closed') encoder.close();
    },
  };
}
