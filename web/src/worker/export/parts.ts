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
