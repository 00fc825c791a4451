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

export type Request =
  | { type: 'photo'; id: number; width: number; height: number; rgba: ArrayBuffer }
  | { type: 'config'; id: number; config: WarpConfig }
  | { type: 'render'; id: number; positions: Float64Array; preview: boolean };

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

export type Response =
  | { id: number; ok: true; mesh?: MeshInfo; frame?: FrameResult }
  | { id: number; ok: false; error: WireError };
