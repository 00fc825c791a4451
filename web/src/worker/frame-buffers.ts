// Frame buffers the page hands back to the render workers to draw into. A new 4 MB buffer
// per 1024² frame costs more than drawing it: measured in Chromium, allocating and filling
// one took 3.7–4.7 ms, filling one used before 0.2 ms (the engine's whole piecewise frame:
// 1.5 ms). So a frame the page is done with (a drag preview once on the canvas, a band once
// copied into its frame) comes back here, and the next render request takes it along
// (transferred, never shared). Bounded: a few buffers of the newest sizes only.

/** Buffers kept per size, and sizes kept. */
const PER_SIZE = 3;
const SIZES = 2;

export class FrameBuffers {
  /** Free buffers by byte length, the newest size last. */
  private free = new Map<number, ArrayBuffer[]>();

  /** A free buffer of exactly `bytes` bytes, if one is here. */
  take(bytes: number): ArrayBuffer | undefined {
    return this.free.get(bytes)?.pop();
  }

  /** `buf` is free again (nothing on the page reads it from now on). */
  give(buf: ArrayBuffer | undefined): void {
    if (!buf || buf.byteLength === 0) return;
    const n = buf.byteLength;
    const list = this.free.get(n) ?? [];
    // The newest size last, so the oldest is dropped first.
    this.free.delete(n);
    this.free.set(n, list);
    if (list.length < PER_SIZE) list.push(buf);
    while (this.free.size > SIZES) this.free.delete(this.free.keys().next().value!);
  }

  /** Bytes held (the tests'). */
  get bytes(): number {
    let s = 0;
    for (const [n, list] of this.free) s += n * list.length;
    return s;
  }
}
