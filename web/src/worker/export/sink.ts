// What every export format is: it takes frames in export order, then produces its files.
import type { GifEncoder } from '../../core/index.ts';
import type { ExportFile } from '../protocol.ts';

export interface ExportImage {
  width: number;
  height: number;
  rgba: Uint8Array;
}

/** A rendered frame: its pixels copied out on first ask, or read in place by the GIF
 * encoder (from the Warper or Morph that rendered it). */
export interface Frame {
  rgba(): Uint8Array;
  addToGif(gif: GifEncoder, delayCs: number): void;
}

export interface Sink {
  /** `index`: position in the export; `k`: the animation frame. */
  add(frame: Frame, index: number, k: number): Promise<void>;
  finish(): Promise<ExportFile[]>;
  close(): void;
}

/** What a sink is made from: the job's names, the recipe's timing, the first image. */
export interface SinkInput {
  name: string;
  dither: 'none' | 'ordered';
  fps: number;
  loopMode: string;
  loopCount: number;
  frameCount: number;
  playbackOrder: number[];
  /** The photo at the export size (whether the frames are opaque; the palette source
   * unless `palette` is given). */
  image: ExportImage;
  /** Pixels to build the GIF palette from (a morph's two photos), if not the photo's. */
  palette?: Uint8Array;
}
