// The app's boot: start the render worker and the engine, open the saved project (or the
// sample), make the Editor, show the first frame in the panes, then build the other panels,
// bind the commands, and play.
// First: the sample's files, the engine's compile and the first render worker, begun by the
// boot script before the rest of the app has come (boot.ts).
import { appWorker, engine } from './boot.ts';
import { loadCore, Recipe } from '../core/index.ts';
import { pngOf } from '../photo/png.ts';
import { forgetAll, isQuotaError, loadProject, saveProject, setAside } from '../storage/idb.ts';
import { afterPaint } from './after-paint.ts';
import { Autosave } from './autosave.ts';
import { Commands, type Services } from './commands.ts';
import type { AppContext, Stats } from './context.ts';
import { Editor, type Project } from './editor.ts';
import { Messages } from './messages.ts';
import { registerOffline } from './offline.ts';
import { openSample, openSaved } from './open.ts';
import { viewportPanel } from './panels/viewport.ts';
import { RenderSession } from './render-session.ts';

/**
 * The render pool's settings: how many workers may draw a frame (each a band of its rows),
 * one per core up to four, and from what engine time a frame is drawn in bands
 * (render-pool.ts has the default and says why). The tests set `facewarp.renderWorkers` and
 * `facewarp.bandFromMs` to try others.
 */
function poolSettings(): [workers: number, bandFromMs: number | undefined] {
  const asked = (key: string): number | null => {
    try {
      const v = localStorage.getItem(key);
      return v !== null && Number.isFinite(Number(v)) ? Number(v) : null;
    } catch {
      return null; // No storage: the defaults.
    }
  };
  const workers = asked('facewarp.renderWorkers') || Math.min(4, navigator.hardwareConcurrency || 1);
  return [Math.round(Math.max(1, Math.min(8, workers))), asked('facewarp.bandFromMs') ?? undefined];
}

async function main(messages: Messages): Promise<void> {
  // The engine compiled once, on the page (begun by boot.ts), and handed to the render
  // workers as it is (each compiling its own took both cores at start-up, beside the page's).
  const session = new RenderSession(appWorker, engine, ...poolSettings());
  let ready = false;
  // Each panel adds the services it provides (zoom, export, Find face…) before any runs.
  const services = { ready: () => ready, notice: (t: string) => messages.notice(t) } as Services;
  const autosave: Autosave = new Autosave({
    store: { save: saveProject, load: loadProject, setAside, forgetAll, isQuotaError },
    channel: typeof BroadcastChannel === 'function' ? new BroadcastChannel('facewarp-project') : null,
    project: (): Project => editor.project,
    encode: pngOf,
    notice: (text, actions) => messages.notice(text, actions),
    reload: () => location.reload(),
    download: () => services.exportRecipe(),
    persist: async () => navigator.storage?.persist?.(),
  });
  const boot: Record<string, number> = { main: performance.now() };
  const mark = (k: string) => (boot[k] = performance.now());
  // The other panels' code, fetched meanwhile and evaluated when it comes (this thread
  // waits for the engines then), built after the first frame.
  const later = import('./later-panels.ts');
  later.catch(() => {});
  // All at once: the engine compiles (here, once: the worker instantiates the same module)
  // while the project is read and its photo decoded.
  const core = Promise.all([loadCore(engine.compiled).then(() => mark('core')), session.whenReady().then(() => mark('worker'))]);
  core.catch(() => {});
  // The sample is fetched and decoded meanwhile too (it opens unless a saved project does).
  const sample = openSample(core);
  sample.catch(() => {});
  const saved = await openSaved(autosave, messages, core);
  mark('saved');
  const start: Project = saved ?? (await sample);
  await core;
  mark('project');
  const editor: Editor = new Editor(start, (d) => Recipe.parse(JSON.stringify(d)).free());
  // A saved project was saved because it was edited: New asks before discarding it, after a
  // reload as before one.
  editor.dirty = saved !== null;
  session.follow(editor);
  // The photo and recipe go to the worker, and the first pose is rendered, while the page is built.
  session.prime();
  const stats: Stats = {
    firstFrameMs: 0, framesDrawn: 0, detectMs: 0, boot,
    injectWorkerCrash: () => session.worker.injectCrash(),
    injectWorkerClose: () => session.worker.injectClose(),
    workerWasmBytes: () => session.worker.wasmBytes(),
    cacheBytes: () => session.player.cacheBytes,
    timeFrames: (n, pooled) => session.timeFrames(n, pooled),
    poolWasmBytes: () => session.pool.wasmBytes(),
    bandedFrames: () => session.pool.bandedFrames,
    exportInPool: (on) => void (session.pool.exportInPool = on),
    pooledExports: () => session.pool.pooledExports,
  };
  (window as unknown as { __facewarp: Stats }).__facewarp = stats;
  const commands = new Commands({ editor, services });
  const app: AppContext = { doc: document, editor, session, commands, messages, services, stats };

  // The first frame before anything else: the panes, and the pose the worker is drawing
  // (`prime`), shown as soon as it comes; the rest of the page is built after it (measured:
  // built first, the frame waited 60–100 ms behind the build and the page's first layout).
  viewportPanel(app);
  session.on('error', ({ error, prefix }) => (prefix ? messages.error(error, prefix) : messages.renderFailed(error)));
  session.on('restarted', () => messages.notice('The render engine stopped and was restarted; your project is intact.'));
  session.on('frame', ({ kind }) => {
    if (kind === 'animation' || stats.firstFrameMs) return;
    stats.firstFrameMs = performance.now();
    mark('firstFrame');
    // And when it is on the screen.
    afterPaint(() => mark('shown'));
  });
  await session.settled();
  mark('first');
  // On the screen before the rest of the page is built: built straight after it, the
  // frame's paint waited behind the build (measured: drawn at 414 ms, painted at 527).
  await new Promise<void>((painted) => afterPaint(painted));
  const { overlaysPanel, chipsPanel, hintsPanel, foldsPanel, photoPanel, inspectorPanel, timelinePanel, facePanel, exportPanel, morphPanel, cameraPanel } = await later;

  overlaysPanel(app);
  chipsPanel(app);
  hintsPanel(app);
  foldsPanel(app);
  photoPanel(app, autosave, () => openSample());
  const panels = [inspectorPanel(app), timelinePanel(app), facePanel(app), exportPanel(app), morphPanel(app), cameraPanel(app)];

  messages.idle = () => {
    const r = session.recipe;
    const p = editor.photo;
    return r ? `${p.name}: ${p.width}×${p.height} px, ${editor.doc.anchors.length} anchors, ${r.frameCount} frames at ${r.fps} fps (${r.loopMode}). Everything runs in this tab; the photo never leaves it.` : '';
  };
  editor.on('change', ({ via }) => {
    if (via === 'commit' || via === 'open') messages.clearError();
    if (via !== 'reset' && via !== 'start') autosave.schedule();
    if (editor.placing === null && !editor.addMode) messages.status();
  });
  editor.on('refused', ({ error }) => messages.error(error, 'That edit was not applied: '));
  for (const type of ['change', 'selection', 'pose', 'mode', 'expression', 'preview', 'revert', 'faces'] as const) editor.on(type, () => commands.refresh());

  autosave.watch(window, document);

  commands.bindButtons(document);
  commands.bindKeys(document);
  editor.start();
  mark('built');
  // The page below the panes is laid out from now on (app.css: until the first frame was on
  // the screen and the panels were built, it was not).
  document.body.dataset.built = 'true';
  await session.settled();
  ready = true;
  for (const p of panels) p.update();
  commands.refresh();
  messages.status();
  // Open on the animation playing (unless the person prefers less motion).
  await session.player.seek(0);
  // The pool's other workers start, and the offline copy is registered, once the first
  // frame is on the screen (measured here: the frame was painted 85–90 ms after it was drawn
  // with them started first, 50–70 ms with them waiting).
  afterPaint(() => {
    session.startPool();
    registerOffline((text, actions) => messages.notice(text, actions), () => autosave.flush());
    // The page is whole, shows its animation and has all its render workers: ready for a
    // person (and the tests: an export asked for now is made by the whole pool).
    document.body.dataset.ready = 'true';
  });
  if (!matchMedia('(prefers-reduced-motion: reduce)').matches) session.player.play();
}

const messages = new Messages(document);
main(messages).catch((e) => {
  // The whole page, whatever it got to (app.css).
  document.body.dataset.built = 'true';
  messages.status('The editor could not start.');
  messages.error(e);
});
