// The widget's render worker, emitted beside the widget module by the build.
export function createWorker(): Worker {
  return new Worker(new URL('../worker/widget.worker.ts', import.meta.url), { type: 'module' });
}
