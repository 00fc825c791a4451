// The app's render worker: the sessions (photo, recipe, poses → frames) and exports, whose
// code loads only when an export starts. The main thread never warps.
import { loadCore, wasmMemoryBytes } from '../core/index.ts';
import { serve } from './serve.ts';
import { sessionHandlers, sessionOf, warmUp } from './session.ts';

serve({
  ...sessionHandlers,
  export: async (req, job) => {
    const s = sessionOf(req.session);
    return (await import('./export/run.ts')).exportAnimation(req.job, s.photo, s.photo2, job);
  },
}, { engine: { load: loadCore, memoryBytes: wasmMemoryBytes }, warmUp });
