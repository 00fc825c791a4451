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
  /** Take this frame as the one before the next (not written): a part's start. */
  followInGif(gif: GifEncoder): void;
}

export interface Sink {
  /** `index`: position in the export; `k`: the animation frame. */
  add(frame: Frame, index: number, k: number): Promise<void>;
  /** A part that starts mid-file: the frame shown just before its first (not written).
   * Only sinks that can be made in parts (GIF) have it. */
  follow?(frame: Frame): void;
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
  /** The date of every file in a zip (ms since 1970). */
  made: number;
  /** Whether this is the file's first part (with the header) and its last (with the end):
   * both for a whole file. */
  part?: { first: boolean; last: boolean };
}
