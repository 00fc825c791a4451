// Messages between the page and the render worker. Pixels travel as transferred ArrayBuffers.

export interface WarpConfig {
  sources: Float64Array;
  /** One per anchor, NaN = the default sigma. */
  sigmas: Float64Array;
  method: string;
  pinCorners: boolean;
  pinBorder: number;
  sigma: number | undefined;
  smoothing: number;
}

export type ExportKind = 'gif' | 'webm' | 'frames' | 'sprite';

export interface ExportJob {
  kind: ExportKind;
  /** The recipe to render, as JSON (in pixels of the working-size photo). */
  recipe: string;
  /** Long side of the output in px (≤ the working size). */
  size: number;
  dither: 'none' | 'ordered';
  /** Base of the output file names. */
  name: string;
}

export interface ExportFile {
  name: string;
  type: string;
  bytes: ArrayBuffer;
}

/**
 * Every request may name a `session`: each holds its own photo and settings, so several
 * widgets on one page share one worker (the app uses session 0).
 */
export type Request = { session?: number } & (
  | { type: 'init'; id: number; wasm: string | ArrayBuffer }
  | { type: 'photo'; id: number; width: number; height: number; rgba: ArrayBuffer }
  | { type: 'config'; id: number; config: WarpConfig }
  | { type: 'render'; id: number; positions: Float64Array; preview: boolean }
  | { type: 'export'; id: number; job: ExportJob }
  | { type: 'cancel'; id: number; target: number }
  | { type: 'close'; id: number }
  | { type: 'recipe'; id: number; recipe: string; method: string | null }
  | { type: 'render-t'; id: number; t: number }
  /** Fault injection for the tests: behave as if the engine had trapped. */
  | { type: 'inject-crash'; id: number }
  /** How much memory the engine holds (for the benchmark). */
  | { type: 'stats'; id: number }
);

/** What a widget needs to play a recipe the worker parsed (the page itself loads no wasm). */
export interface RecipeSummary {
  width: number;
  height: number;
  name: string | null;
  frameCount: number;
  fps: number;
  loopMode: 'once' | 'loop' | 'ping-pong';
  order: number[];
  times: number[];
  /** Destinations of the last keyframe (the pose an interactive visitor starts from). */
  pose: Float64Array;
}

export interface MeshInfo {
  /** Every anchor's source position, pins last. */
  allSources: Float64Array;
  triangles: Uint32Array;
  sigmas: Float64Array;
}

export interface FrameResult {
  width: number;
  height: number;
  pixels: ArrayBuffer;
  foldedTriangles: Uint32Array;
  foldPixels: number;
  condition: number;
  preview: boolean;
}

export interface WireError {
  code: string;
  message: string;
  field?: string;
}

export interface ExportResult {
  files: ExportFile[];
  width: number;
  height: number;
  frames: number;
}

export type Response =
  | { id: number; ok: true; mesh?: MeshInfo; frame?: FrameResult; exported?: ExportResult; cancelled?: boolean; recipe?: RecipeSummary; wasmBytes?: number }
  | { id: number; ok: false; error: WireError }
  | { id: number; progress: number };
