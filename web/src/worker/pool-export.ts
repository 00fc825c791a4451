// An export made by the render pool side by side (the page's side): each worker renders and
// encodes its run of the frames (a GIF's part: the core writes the header into the first
// and the end into the last, and starts each later part from the frame before it), and the
// parts are put together here in order, as one Blob (by reference, nothing copied). The
// file is byte for byte the one a single worker makes. Progress is the frames done of all;
// Cancel, or a part that fails, stops every part.
import type { RenderClient } from './client.ts';
import type { ExportJob, ExportResult } from './protocol.ts';

export interface ExportHandle {
  done: Promise<ExportResult | null>;
  cancel: () => void;
}

/** `job` made by `clients` (one part each, the first client the first part). */
export function exportInParts(clients: RenderClient[], job: ExportJob, progress: (p: number) => void): ExportHandle {
  const of = clients.length;
  const shares = new Array<number>(of).fill(0);
  const report = () => progress(shares.reduce((a, b) => a + b, 0) / of);
  const handles = clients.map((c, index) => c.exportAnimation({ ...job, part: { index, of } }, (p) => {
    shares[index] = p;
    report();
  }));
  const cancel = () => handles.forEach((h) => h.cancel());
  const done = (async () => {
    // The first failure stops the others (their answers are then waited for, so no worker
    // is still exporting once this settles).
    const settled = await Promise.allSettled(handles.map((h) => h.done.catch((e) => {
      cancel();
      throw e;
    })));
    const failed = settled.find((s): s is PromiseRejectedResult => s.status === 'rejected');
    if (failed) throw failed.reason;
    const parts = settled.map((s) => (s as PromiseFulfilledResult<ExportResult | null>).value);
    if (parts.some((p) => p === null)) return null;
    const results = parts as ExportResult[];
    const first = results[0];
    const files = first.files.map((f, i) => ({
      name: f.name,
      type: f.type,
      bytes: new Blob(results.map((r) => r.files[i].bytes), { type: f.type }),
    }));
    return { files, width: first.width, height: first.height, frames: results.reduce((n, r) => n + r.frames, 0) };
  })();
  return { done, cancel };
}
