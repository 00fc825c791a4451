// A file made in parts, kept as a Blob as it grows: every few megabytes the parts so far
// join the Blob (the browser composes Blobs by reference, and keeps large ones in its blob
// store, on disk where it must), so the worker's own memory holds at most one batch of
// parts, however long the export. The finished Blob goes to the page as it is (a Blob is
// passed by reference, not copied) and is downloaded from there.

const BATCH = 16 * 1024 * 1024;

export class FileParts {
  private blob: Blob = new Blob([]);
  private pending: Uint8Array[] = [];
  private pendingBytes = 0;

  push(part: Uint8Array): void {
    if (part.length === 0) return;
    this.pending.push(part);
    this.pendingBytes += part.length;
    if (this.pendingBytes >= BATCH) this.settle();
  }

  get size(): number {
    return this.blob.size + this.pendingBytes;
  }

  private settle(): void {
    this.blob = new Blob([this.blob, ...(this.pending as BlobPart[])]);
    this.pending = [];
    this.pendingBytes = 0;
  }

  /** The whole file. */
  finish(type: string): Blob {
    this.settle();
    return new Blob([this.blob], { type });
  }
}

/** Bytes from the start of a file kept apart (a muxer writes its index there at the end). */
const HEAD = 1024 * 1024;

/**
 * A file a muxer writes at positions (Mediabunny's StreamTarget): written in order, except
 * that the first megabyte may be written again later (an MP4's index reserved at the start
 * and filled in at the end, a WebM's segment size). That megabyte is kept apart; the rest
 * goes into a `FileParts`, so the file grows as a Blob and not in the worker's memory.
 */
export class PositionedFile {
  private readonly head = new Uint8Array(HEAD);
  /** How far into the head anything was written. */
  private headLength = 0;
  private readonly rest = new FileParts();

  write(data: Uint8Array, position: number): void {
    let at = position;
    let bytes = data;
    if (at < HEAD) {
      const n = Math.min(bytes.length, HEAD - at);
      this.head.set(bytes.subarray(0, n), at);
      this.headLength = Math.max(this.headLength, at + n);
      at += n;
      bytes = bytes.subarray(n);
      if (bytes.length === 0) return;
    }
    // Past the head, only appending.
    if (this.headLength < HEAD || at !== HEAD + this.rest.size) throw new Error(`the file was written out of order (at byte ${at})`);
    this.rest.push(bytes.slice());
  }

  get size(): number {
    return this.rest.size > 0 ? HEAD + this.rest.size : this.headLength;
  }

  finish(type: string): Blob {
    return new Blob([this.head.slice(0, this.headLength) as BlobPart, this.rest.finish(type)], { type });
  }
}
