// The editor: opens on the sample (or the autosaved project), lets a person bring in a
// photo, place and drag anchors in two views, and watch the warp live and animated.
// State: an undo history of immutable projects (recipe document + photo); the render
// worker turns the current one into pixels.
import { loadCore, Recipe } from './core/index.ts';
import {
  addAnchor, addKeyframe, deleteAnchors, duplicateKeyframe, emptyDoc, keyframeTimes, moveKeyframe, removeKeyframe, setKeyframe, guessMirrors, METHODS, moveAnchors, pairMirror,
  placeAnchors, positionsOf, scaleDoc, setPose, setSigma, sources, unpairMirror, type Method, type Pair, type RecipeDoc, type Space,
} from './editor/document.ts';
import { landmarksToAnchors } from './face/anchors.ts';
import type { DetectedFace } from './face/detect.ts';
import { EXPRESSIONS, expressionPose, type MixEntry } from './face/presets.ts';
import { History } from './editor/history.ts';
import { hitTest, inBox } from './editor/hit.ts';
import { forgetAll, isQuotaError, loadProject, saveProject, setAside } from './editor/storage.ts';
import { LONG_PRESS_MS, Tool, type Effect } from './editor/tool.ts';
import { loadPhoto, MAX_WORKING_SIZE } from './render/photo.ts';
import { Player } from './render/player.ts';
import { screenPoint, ViewTransform, type ScreenPoint } from './render/view.ts';
import { appWorker, RenderClient } from './worker/client.ts';
import wasmUrl from './core/wasm-url.ts';
import type { ExportKind, FrameResult, MeshInfo, WarpConfig } from './worker/protocol.ts';

const SAMPLE_RECIPE = '/samples/astronaut.recipe.json';

interface Photo {
  name: string;
  width: number;
  height: number;
  data: Uint8ClampedArray<ArrayBuffer>;
  png?: Promise<Blob>;
  animated?: boolean;
  transparent?: boolean;
}

interface Project {
  doc: RecipeDoc;
  photo: Photo;
}

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;
const el = {
  alert: $('alert'),
  notice: $('notice'),
  status: $('status'),
  warning: $('warning'),
  upload: $<HTMLInputElement>('upload'),
  importInput: $<HTMLInputElement>('import'),
  exportBtn: $<HTMLButtonElement>('export'),
  newBtn: $<HTMLButtonElement>('new'),
  forget: $<HTMLButtonElement>('forget'),
  undo: $<HTMLButtonElement>('undo'),
  redo: $<HTMLButtonElement>('redo'),
  play: $<HTMLButtonElement>('play'),
  frame: $<HTMLInputElement>('frame'),
  frameLabel: $<HTMLOutputElement>('frame-label'),
  method: $<HTMLSelectElement>('method'),
  sigma: $<HTMLInputElement>('sigma'),
  addMode: $<HTMLButtonElement>('add-mode'),
  del: $<HTMLButtonElement>('delete'),
  pair: $<HTMLButtonElement>('pair'),
  guess: $<HTMLButtonElement>('guess'),
  showMesh: $<HTMLInputElement>('show-mesh'),
  showRings: $<HTMLInputElement>('show-rings'),
  showDiff: $<HTMLInputElement>('show-diff'),
  showFolds: $<HTMLInputElement>('show-folds'),
  zoomIn: $<HTMLButtonElement>('zoom-in'),
  zoomOut: $<HTMLButtonElement>('zoom-out'),
  fit: $<HTMLButtonElement>('fit'),
  workingSize: $<HTMLSelectElement>('working-size'),
  anchorCount: $('anchor-count'),
  poseName: $('pose-name'),
  source: $<HTMLCanvasElement>('source'),
  preview: $<HTMLCanvasElement>('preview'),
  diff: $<HTMLCanvasElement>('diff'),
  timeLabel: $<HTMLOutputElement>('time-label'),
  strip: $('strip'),
  playhead: $('playhead'),
  kfName: $<HTMLInputElement>('kf-name'),
  kfDuration: $<HTMLInputElement>('kf-duration'),
  kfEasing: $<HTMLSelectElement>('kf-easing'),
  kfBezier: $('kf-bezier'),
  kfHold: $<HTMLInputElement>('kf-hold'),
  kfAdd: $<HTMLButtonElement>('kf-add'),
  kfDup: $<HTMLButtonElement>('kf-dup'),
  kfRemove: $<HTMLButtonElement>('kf-remove'),
  kfEarlier: $<HTMLButtonElement>('kf-earlier'),
  kfLater: $<HTMLButtonElement>('kf-later'),
  frames: $<HTMLInputElement>('frames'),
  fps: $<HTMLInputElement>('fps'),
  loop: $<HTMLSelectElement>('loop'),
  loopCount: $<HTMLInputElement>('loop-count'),
  gifSize: $<HTMLSelectElement>('gif-size'),
  dither: $<HTMLSelectElement>('dither'),
  gif: $<HTMLButtonElement>('gif'),
  webm: $<HTMLButtonElement>('webm'),
  framesZip: $<HTMLButtonElement>('frames-zip'),
  sprite: $<HTMLButtonElement>('sprite'),
  gifProgress: $<HTMLProgressElement>('gif-progress'),
  gifCancel: $<HTMLButtonElement>('gif-cancel'),
  gifEstimate: $('gif-estimate'),
  embed: $<HTMLButtonElement>('embed'),
  embedDialog: $<HTMLDialogElement>('embed-dialog'),
  embedCode: $<HTMLTextAreaElement>('embed-code'),
  embedCopy: $<HTMLButtonElement>('embed-copy'),
  embedFiles: $<HTMLButtonElement>('embed-files'),
  findFace: $<HTMLButtonElement>('find-face'),
  expression: $<HTMLSelectElement>('expression'),
  intensity: $<HTMLInputElement>('intensity'),
  intensityOut: $<HTMLOutputElement>('intensity-out'),
  exprCombine: $<HTMLButtonElement>('expr-combine'),
  exprMix: $('expr-mix'),
  faces: document.querySelector<HTMLElement>('.viewport[data-view="source"] .faces')!,
  faceChoice: $<HTMLDialogElement>('face-choice'),
  confirm: $<HTMLDialogElement>('confirm'),
  confirmText: $('confirm-text'),
  confirmOk: $<HTMLButtonElement>('confirm-ok'),
};

const panes: Record<Space, { vp: HTMLElement; stage: HTMLElement; overlay: HTMLCanvasElement; handles: HTMLElement }> = {
  source: paneOf('source'),
  destination: paneOf('destination'),
};

function paneOf(view: Space) {
  const vp = document.querySelector<HTMLElement>(`.viewport[data-view="${view}"]`)!;
  return {
    vp,
    stage: vp.querySelector<HTMLElement>('.stage')!,
    overlay: vp.querySelector<HTMLCanvasElement>('.overlay')!,
    handles: vp.querySelector<HTMLElement>('.handles')!,
  };
}

// ---------------------------------------------------------------- state

let history: History<Project>;
let live: RecipeDoc | null = null;
let selection = new Set<number>();
let placing: number | null = null;
let addMode = false;
let mesh: MeshInfo | null = null;
let lastFrame: FrameResult | null = null;
let box: { view: Space; from: ScreenPoint; to: ScreenPoint } | null = null;
let showing: 'pose' | 'frame' = 'frame';
let dirty = false;
let saveBroken = false;
let spaceHeld = false;
let appliedConfig = '';
let recipe: Recipe | null = null;
const view = new ViewTransform();
let client = new RenderClient(appWorker(), wasmUrl);

/** Faces offered for picking (several found), in image pixels. */
let facesFound: DetectedFace[] = [];
let faceModelLoaded = false;
/** The expression being shaped: which pose, the positions it started from, the mix, and
 * the positions it produced (hand edits made since are kept as offsets from those). */
let exprSession: { key: number; base: Pair[]; mix: MixEntry[]; applied: Pair[] } | null = null;
/** The keyframe whose pose the preview edits (the first expression pose by default). */
let activeKey = 1;
const poseKey = (d: RecipeDoc) => Math.max(0, Math.min(d.keyframes.length - 1, activeKey));

const project = () => history.current;
const doc = () => live ?? history.current.doc;

const tool = new Tool({
  positions: (v) => (v === 'source' ? sources(doc()) : positionsOf(doc(), poseKey(doc()))),
  selection: () => selection,
  mirrorOf: (id) => doc().anchors[id]?.mirror,
  addMode: () => addMode,
});

/** Bumped on every committed change; the preview says which version it shows (data-frame). */
let version = 0;

const player = new Player(
  (img, k) => {
    showing = 'frame';
    putFrame(img, `${k}@${version}`);
    el.frame.value = String(k);
    el.frameLabel.textContent = `${k + 1} / ${player.frameCount}`;
    showTime(k);
  },
  (playing) => {
    document.body.classList.toggle('playing', playing);
    el.play.textContent = playing ? 'Pause' : 'Play';
    el.play.setAttribute('aria-pressed', String(playing));
  },
  (e) => void recoverFrom(e).then((ok) => { if (!ok) showError(e); }),
);

// ---------------------------------------------------------------- messages

function showError(e: unknown, prefix = ''): void {
  const msg = e instanceof Error ? e.message : String(e);
  const c = (e as { code?: unknown })?.code;
  const code = typeof c === 'string' ? ` (${c})` : '';
  el.alert.textContent = `${prefix}${msg.charAt(0).toUpperCase()}${msg.slice(1)}${code}`;
  el.alert.hidden = false;
}

function clearError(): void {
  el.alert.hidden = true;
  el.alert.textContent = '';
}

/** A message above the workspace, optionally with buttons that act on it. */
function notice(text: string | null, actions: { label: string; run: () => void }[] = []): void {
  el.notice.hidden = !text;
  el.notice.textContent = text ?? '';
  for (const a of actions) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = a.label;
    b.addEventListener('click', a.run);
    el.notice.append(' ', b);
  }
}

function confirmDiscard(text: string, ok = 'Discard'): Promise<boolean> {
  el.confirmText.textContent = text;
  el.confirmOk.textContent = ok;
  el.confirm.showModal();
  return new Promise((resolve) => {
    el.confirm.addEventListener('close', () => resolve(el.confirm.returnValue === 'ok'), { once: true });
  });
}

// ---------------------------------------------------------------- rendering

function configOf(d: RecipeDoc): WarpConfig {
  return {
    sources: new Float64Array(sources(d).flat()),
    sigmas: new Float64Array(d.anchors.map((a) => a.sigma ?? NaN)),
    method: d.method ?? 'piecewise',
    pinCorners: d.pinning?.corners ?? true,
    pinBorder: d.pinning?.border ?? 0,
    sigma: d.sigma,
    smoothing: d.smoothing ?? 0,
  };
}

async function ensureConfig(d: RecipeDoc): Promise<void> {
  const cfg = configOf(d);
  const key = JSON.stringify({ ...cfg, sources: Array.from(cfg.sources), sigmas: Array.from(cfg.sigmas, (v) => (Number.isNaN(v) ? null : v)) });
  if (key === appliedConfig) return;
  appliedConfig = key;
  try {
    mesh = await client.configure(cfg);
  } catch (e) {
    appliedConfig = '';
    throw e;
  }
}

/** Read by `npm run bench` (first frame time, frames drawn during a scripted drag). */
const stats = { firstFrameMs: 0, framesDrawn: 0, detectMs: 0, injectWorkerCrash: () => client.injectCrash(), workerWasmBytes: () => client.wasmBytes() };
(window as unknown as { __facewarp: typeof stats }).__facewarp = stats;

function putFrame(img: ImageData, label: string): void {
  el.preview.dataset.frame = label;
  stats.framesDrawn++;
  // A half-size drag preview is shown at its own resolution and stretched by CSS: no
  // rescaling on the main thread. The canvas returns to full size with the next full frame.
  if (el.preview.width !== img.width || el.preview.height !== img.height) {
    el.preview.width = img.width;
    el.preview.height = img.height;
  }
  el.preview.getContext('2d')!.putImageData(img, 0, 0);
}

function frameImage(f: FrameResult): ImageData {
  return new ImageData(new Uint8ClampedArray(f.pixels), f.width, f.height);
}

/** Render the pose being edited (latest wins); `preview` = half size, while dragging. */
async function refreshPose(preview = false): Promise<void> {
  const d = doc();
  const v = version;
  try {
    await ensureConfig(d);
    const f = await client.renderLatest(new Float64Array(positionsOf(d, poseKey(d)).flat()), preview);
    if (!f) return;
    showing = 'pose';
    // Label with the version this pose was asked for, so a slower, older render never
    // passes for the current one.
    putFrame(frameImage(f), f.preview ? `preview@${v}` : `pose@${v}`);
    if (!f.preview) {
      lastFrame = f;
      updateDiff(f);
    }
    updateWarning(f);
    clearErrorIfRender();
    scheduleOverlay();
    markReady();
  } catch (e) {
    if (await recoverFrom(e)) return;
    showError(e);
    renderErrorShown = true;
  }
}

let recovering: Promise<boolean> | null = null;

/**
 * If the worker died or its engine trapped, start a new one from the project the page
 * holds (photo and recipe), say what happened, and render again. Nothing is lost: the
 * document never lived only in the worker.
 */
function recoverFrom(e: unknown): Promise<boolean> {
  const code = (e as { code?: string })?.code;
  if (code !== 'ENGINE_CRASHED' && code !== 'WORKER_FAILED') return Promise.resolve(false);
  recovering ??= (async () => {
    client.terminate();
    client = new RenderClient(appWorker(), wasmUrl);
    appliedConfig = '';
    const p = project().photo;
    await client.whenReady();
    await client.setPhoto(p.width, p.height, p.data);
    notice('The render engine stopped and was restarted; your project is intact.');
    newPlayerSource();
    recovering = null;
    void refreshPose();
    return true;
  })().catch((err) => {
    recovering = null;
    showError(err, 'The render engine could not be restarted: ');
    return false;
  });
  return recovering;
}

let renderErrorShown = false;
function clearErrorIfRender(): void {
  if (renderErrorShown) {
    clearError();
    renderErrorShown = false;
  }
}

function updateWarning(f: FrameResult): void {
  const folded = f.foldedTriangles.length;
  let text = '';
  if (folded > 0) text = `${folded} triangle${folded > 1 ? 's fold' : ' folds'} over (red): this pose pulls part of the photo through itself. Move the anchors back, or add anchors between them.`;
  else if (f.foldPixels > 0) text = `The warp folds over at ${f.foldPixels} pixels: lower sigma, add smoothing, or move the anchors apart.`;
  else if (f.condition > 1e6) text = `The RBF system is ill-conditioned (condition ${f.condition.toExponential(1)}): lower sigma or add smoothing.`;
  el.warning.hidden = !text || !el.showFolds.checked;
  el.warning.textContent = text;
}

function updateDiff(f: FrameResult): void {
  el.diff.hidden = !el.showDiff.checked;
  if (!el.showDiff.checked) return;
  const p = project().photo;
  if (f.width !== p.width || f.height !== p.height) return;
  el.diff.width = p.width;
  el.diff.height = p.height;
  const out = new ImageData(p.width, p.height);
  const a = new Uint8Array(f.pixels);
  const b = p.data;
  const o = out.data;
  for (let i = 0; i < a.length; i += 4) {
    const d = Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]);
    if (d === 0) continue;
    // Heat map: dark red (small) → yellow → white (large), like the paper's difference images.
    const v = Math.min(1, d / 120);
    o[i] = 255;
    o[i + 1] = Math.round(255 * Math.min(1, v * 1.6));
    o[i + 2] = Math.round(255 * Math.max(0, v * 2 - 1));
    o[i + 3] = Math.round(120 + 135 * v);
  }
  el.diff.getContext('2d')!.putImageData(out, 0, 0);
}

let playerKey = '';

function newPlayerSource(): void {
  const d = history.current.doc;
  const old = recipe;
  const oldKey = playerKey;
  try {
    recipe = Recipe.parse(JSON.stringify(d));
  } catch (e) {
    recipe = null;
    showError(e);
    return;
  }
  const r = recipe;
  const times = Array.from(r.frameTimes());
  // Frames whose anchor positions did not change, under the same warp settings and photo,
  // keep their cached pixels: an edit to one pose re-renders only the frames around it.
  const cfg = configOf(d);
  playerKey = JSON.stringify([Array.from(cfg.sources), Array.from(cfg.sigmas, (v) => (Number.isNaN(v) ? null : v)), cfg.method, cfg.pinCorners, cfg.pinBorder, cfg.sigma, cfg.smoothing, project().photo.width, project().photo.height]);
  const sameSettings = old !== null && oldKey === playerKey && photoShown === project().photo;
  const oldTimes = old ? Array.from(old.frameTimes()) : [];
  const unchanged = (k: number) => {
    if (!sameSettings || !old || oldTimes.length !== times.length) return false;
    const a = old.positionsAt(oldTimes[k]);
    const b = r.positionsAt(times[k]);
    return a.length === b.length && a.every((v, i) => v === b[i]);
  };
  player.setSource({
    frameCount: r.frameCount,
    fps: r.fps,
    order: Array.from(r.playbackOrder()),
    once: r.loopMode === 'once',
    render: async (k) => {
      // Positions first: `r` is freed when the next edit replaces it.
      const pos = r.positionsAt(times[k] ?? 0);
      await ensureConfig(history.current.doc);
      return frameImage(await client.render(pos));
    },
  }, unchanged);
  old?.free();
  el.frame.max = String(Math.max(0, r.frameCount - 1));
  el.frameLabel.textContent = `${Math.min(player.frame, r.frameCount - 1) + 1} / ${r.frameCount}`;
}

let readyMarked = false;
function markReady(): void {
  if (readyMarked) return;
  readyMarked = true;
  stats.firstFrameMs = performance.now();
  document.body.dataset.ready = 'true';
}

// ---------------------------------------------------------------- view, handles, overlays

function screenPositions(v: Space): ScreenPoint[] {
  const d = doc();
  const pts = v === 'source' ? sources(d) : positionsOf(d, poseKey(d));
  return pts.map(([x, y]) => view.toScreen({ x, y }));
}

function sigmaOf(i: number): number {
  return doc().anchors[i]?.sigma ?? mesh?.sigmas[i] ?? 0;
}

function layoutStage(): void {
  const p = project().photo;
  for (const v of ['source', 'destination'] as Space[]) {
    const { stage } = panes[v];
    stage.style.width = `${p.width}px`;
    stage.style.height = `${p.height}px`;
    stage.style.transform = `translate(${view.panX}px, ${view.panY}px) scale(${view.scale})`;
  }
  layoutHandles();
  scheduleOverlay();
}

function fitView(): void {
  const p = project().photo;
  const vp = panes.source.vp;
  for (const v of ['source', 'destination'] as Space[]) {
    panes[v].vp.style.height = `${Math.min(window.innerHeight * 0.62, (vp.clientWidth * p.height) / p.width)}px`;
  }
  view.fit(p.width, p.height, vp.clientWidth, vp.clientHeight);
  layoutStage();
}

function layoutHandles(): void {
  const d = doc();
  for (const v of ['source', 'destination'] as Space[]) {
    const layer = panes[v].handles;
    while (layer.children.length > d.anchors.length) layer.lastElementChild!.remove();
    while (layer.children.length < d.anchors.length) {
      const i = layer.children.length;
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'handle';
      b.dataset.anchor = String(i);
      b.dataset.view = v;
      b.addEventListener('keydown', onHandleKey);
      layer.appendChild(b);
    }
    const pts = screenPositions(v);
    [...layer.children].forEach((node, i) => {
      const b = node as HTMLButtonElement;
      const a = d.anchors[i];
      const name = v === 'destination' ? `Anchor ${i + 1}` : `Source point ${i + 1}`;
      if (b.getAttribute('aria-label') !== name) b.setAttribute('aria-label', name);
      b.title = `${name}${a.label ? ` (${a.label})` : ''}${a.mirror !== undefined ? `, mirrors ${a.mirror + 1}` : ''}`;
      b.style.left = `${pts[i].x}px`;
      b.style.top = `${pts[i].y}px`;
      b.classList.toggle('selected', selection.has(i));
      b.classList.toggle('mirrored', a.mirror !== undefined);
      b.classList.toggle('placing', placing === i);
      b.setAttribute('aria-pressed', String(selection.has(i)));
    });
  }
  layoutFaces();
}

let overlayQueued = false;
function scheduleOverlay(): void {
  if (overlayQueued) return;
  overlayQueued = true;
  requestAnimationFrame(() => {
    overlayQueued = false;
    drawOverlay('source');
    drawOverlay('destination');
  });
}

function drawOverlay(v: Space): void {
  const { overlay, vp } = panes[v];
  const dpr = window.devicePixelRatio || 1;
  const w = vp.clientWidth;
  const h = vp.clientHeight;
  if (overlay.width !== Math.round(w * dpr) || overlay.height !== Math.round(h * dpr)) {
    overlay.width = Math.round(w * dpr);
    overlay.height = Math.round(h * dpr);
  }
  const ctx = overlay.getContext('2d')!;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  const d = doc();
  const user = v === 'source' ? sources(d) : positionsOf(d, poseKey(d));
  const n = user.length;
  // All vertices of the mesh: user anchors (in this view) then pins (never move).
  const all: Pair[] = [...user];
  if (mesh && mesh.allSources.length / 2 >= n) {
    for (let i = n; i < mesh.allSources.length / 2; i++) all.push([mesh.allSources[2 * i], mesh.allSources[2 * i + 1]]);
  }
  const S = all.map(([x, y]) => view.toScreen({ x, y }));
  const meshOk = mesh && mesh.allSources.length / 2 === all.length;
  if (meshOk && v === 'destination' && el.showFolds.checked && lastFrame && lastFrame.foldedTriangles.length && showing === 'pose') {
    ctx.fillStyle = 'rgba(220, 38, 38, 0.45)';
    for (const t of lastFrame.foldedTriangles) {
      const [a, b, c] = [mesh!.triangles[3 * t], mesh!.triangles[3 * t + 1], mesh!.triangles[3 * t + 2]];
      ctx.beginPath();
      ctx.moveTo(S[a].x, S[a].y);
      ctx.lineTo(S[b].x, S[b].y);
      ctx.lineTo(S[c].x, S[c].y);
      ctx.closePath();
      ctx.fill();
    }
  }
  if (meshOk && el.showMesh.checked) {
    ctx.strokeStyle = 'rgba(56, 189, 248, 0.85)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    const tr = mesh!.triangles;
    for (let t = 0; t < tr.length; t += 3) {
      const [a, b, c] = [S[tr[t]], S[tr[t + 1]], S[tr[t + 2]]];
      ctx.moveTo(a.x, a.y);
      ctx.lineTo(b.x, b.y);
      ctx.lineTo(c.x, c.y);
      ctx.closePath();
    }
    ctx.stroke();
  }
  // Mirror links.
  ctx.strokeStyle = 'rgba(56, 189, 248, 0.5)';
  ctx.setLineDash([3, 4]);
  ctx.beginPath();
  d.anchors.forEach((a, i) => {
    if (a.mirror !== undefined && a.mirror > i && S[a.mirror]) {
      ctx.moveTo(S[i].x, S[i].y);
      ctx.lineTo(S[a.mirror].x, S[a.mirror].y);
    }
  });
  ctx.stroke();
  ctx.setLineDash([]);
  // Sigma rings: all when the overlay is on, the selected ones always.
  for (let i = 0; i < n; i++) {
    if (!el.showRings.checked && !selection.has(i)) continue;
    const r = sigmaOf(i) * view.scale;
    if (!(r > 0)) continue;
    ctx.strokeStyle = selection.has(i) ? 'rgba(249, 115, 22, 0.95)' : 'rgba(250, 204, 21, 0.7)';
    ctx.lineWidth = selection.has(i) ? 2 : 1;
    ctx.beginPath();
    ctx.arc(S[i].x, S[i].y, r, 0, 2 * Math.PI);
    ctx.stroke();
  }
  if (box && box.view === v) {
    ctx.strokeStyle = '#f97316';
    ctx.fillStyle = 'rgba(249, 115, 22, 0.12)';
    const x = Math.min(box.from.x, box.to.x);
    const y = Math.min(box.from.y, box.to.y);
    ctx.fillRect(x, y, Math.abs(box.to.x - box.from.x), Math.abs(box.to.y - box.from.y));
    ctx.strokeRect(x, y, Math.abs(box.to.x - box.from.x), Math.abs(box.to.y - box.from.y));
  }
}

// ---------------------------------------------------------------- document changes

function setSelection(ids: Iterable<number>): void {
  selection = new Set([...ids].filter((i) => i >= 0 && i < doc().anchors.length));
  updateControls();
  layoutHandles();
  scheduleOverlay();
}

function updateControls(): void {
  const d = doc();
  el.undo.disabled = !history.canUndo;
  el.redo.disabled = !history.canRedo;
  el.anchorCount.textContent = String(d.anchors.length);
  el.del.disabled = selection.size === 0;
  el.pair.disabled = selection.size !== 2;
  el.pair.textContent = selection.size === 1 && d.anchors[[...selection][0]]?.mirror !== undefined ? 'Unpair mirror' : 'Pair as mirror';
  if (selection.size === 1 && d.anchors[[...selection][0]]?.mirror !== undefined) el.pair.disabled = false;
  el.sigma.disabled = selection.size === 0;
  const sel = [...selection];
  const own = sel.map((i) => d.anchors[i]?.sigma);
  el.sigma.value = sel.length && own.every((s) => s !== undefined && s === own[0]) ? String(Math.round(own[0]! * 100) / 100) : '';
  el.sigma.placeholder = sel.length === 1 && mesh ? `auto (${(mesh.sigmas[sel[0]] ?? 0).toFixed(1)})` : 'auto';
  el.method.value = d.method ?? 'piecewise';
  const k = poseKey(d);
  el.poseName.textContent = `· editing “${d.keyframes[k]?.name ?? `pose ${k}`}”`;
  updateTimeline();
  el.fps.value = String(d.animation?.fps ?? 25);
  el.frames.value = d.animation?.frames ? String(d.animation.frames) : '';
  el.loop.value = d.animation?.loop ?? 'loop';
  el.loopCount.value = d.animation?.loopCount ? String(d.animation.loopCount) : '';
  el.loopCount.disabled = el.loop.value === 'once';
  updateEstimate();
  updateExpressionControls();
  if (placing === null && !addMode && recipe) el.status.textContent = statusText();
}

/** Commit a new project state (one undo step) and bring everything up to date. A state
 * the core's recipe validator refuses (e.g. two anchors dropped on one spot) is not
 * committed: the message says why and the project stays as it was. */
function commit(next: Project | RecipeDoc): void {
  const p: Project = 'doc' in next ? next : { doc: next, photo: project().photo };
  try {
    Recipe.parse(JSON.stringify(p.doc)).free();
  } catch (e) {
    live = null;
    showError(e, 'That edit was not applied: ');
    layoutHandles();
    scheduleOverlay();
    void refreshPose();
    return;
  }
  live = null;
  clearError();
  history.push(p);
  dirty = true;
  afterChange();
}

/** Bring everything up to date with the current project; `save` schedules the autosave
 * (at once, so the change counts as unsaved from this moment). */
async function afterChange(photoChanged = false, save = true): Promise<void> {
  if (save) scheduleSave();
  live = null;
  version++;
  document.body.dataset.version = String(version);
  if (photoChanged) await showPhoto();
  setSelection([...selection]);
  newPlayerSource();
  player.pause();
  await refreshPose();
  updateControls();
}

/** The photo the worker holds (cached frames belong to it). */
let photoShown: Photo | null = null;

async function showPhoto(): Promise<void> {
  const p = project().photo;
  photoShown = p;
  for (const c of [el.source, el.preview, el.diff]) {
    c.width = p.width;
    c.height = p.height;
    c.style.width = `${p.width}px`;
    c.style.height = `${p.height}px`;
  }
  el.source.getContext('2d')!.putImageData(new ImageData(p.data, p.width, p.height), 0, 0);
  appliedConfig = '';
  await client.setPhoto(p.width, p.height, p.data);
  fitView();
}

function undo(): void {
  const before = project().photo;
  if (!history.undo()) return;
  tool.cancel();
  placing = null;
  void afterChange(project().photo !== before);
}

function redo(): void {
  const before = project().photo;
  if (!history.redo()) return;
  tool.cancel();
  placing = null;
  void afterChange(project().photo !== before);
}

// ---------------------------------------------------------------- effects of the tool

function apply(effects: Effect[]): void {
  for (const e of effects) {
    switch (e.type) {
      case 'select': {
        const next = e.mode === 'replace' ? new Set(e.ids) : new Set(selection);
        if (e.mode === 'toggle') for (const i of e.ids) next.has(i) ? next.delete(i) : next.add(i);
        if (e.mode === 'add') for (const i of e.ids) next.add(i);
        setSelection(next);
        break;
      }
      case 'move': {
        player.pause();
        // Anchors stay on the photo.
        const { width: w, height: h } = project().photo;
        for (const [id, [x, y]] of e.moves) e.moves.set(id, [Math.min(w - 1, Math.max(0, x)), Math.min(h - 1, Math.max(0, y))]);
        const next = moveAnchors(history.current.doc, e.view, e.moves, poseKey(history.current.doc));
        if (e.final) {
          commit(next);
        } else {
          live = next;
          layoutHandles();
          scheduleOverlay();
          void refreshPose(true);
        }
        break;
      }
      case 'sigma': {
        const next = setSigma(history.current.doc, [e.id], Math.round(e.sigma * 10) / 10);
        if (e.final) commit(next);
        else {
          live = next;
          scheduleOverlay();
          void refreshPose(true);
        }
        break;
      }
      case 'add': {
        const d = addAnchor(history.current.doc, e.at.x, e.at.y);
        commit(d);
        setSelection([d.anchors.length - 1]);
        break;
      }
      case 'box':
        box = e.to ? { view: e.view, from: e.from, to: e.to } : null;
        scheduleOverlay();
        break;
      case 'pan':
        view.pan(e.dx, e.dy);
        layoutStage();
        break;
      case 'placing':
        placing = e.id;
        el.status.textContent = e.id === null ? statusText() : `Click where anchor ${e.id + 1} should go (Esc cancels).`;
        layoutHandles();
        break;
    }
  }
}

function statusText(): string {
  const r = recipe;
  const p = project().photo;
  return r
    ? `${p.name}: ${p.width}×${p.height} px, ${doc().anchors.length} anchors, ${r.frameCount} frames at ${r.fps} fps (${r.loopMode}). Everything runs in this tab; the photo never leaves it.`
    : '';
}

// ---------------------------------------------------------------- pointer input

const pointers = new Map<number, ScreenPoint>();
let pinch: { dist: number; mid: ScreenPoint } | null = null;
let longPressTimer = 0;

function local(e: PointerEvent | WheelEvent | MouseEvent, vp: HTMLElement): ScreenPoint {
  const r = vp.getBoundingClientRect();
  return screenPoint(e.clientX - r.left, e.clientY - r.top);
}

function hitAt(v: Space, sp: ScreenPoint, target: EventTarget | null) {
  const h = (target as HTMLElement | null)?.closest?.('[data-anchor]') as HTMLElement | null;
  if (h && h.dataset.view === v) return { kind: 'anchor' as const, id: Number(h.dataset.anchor) };
  const rings = new Set<number>(el.showRings.checked ? doc().anchors.map((_, i) => i) : selection);
  const radii = doc().anchors.map((_, i) => sigmaOf(i) * view.scale);
  return hitTest(sp, screenPositions(v), radii, rings);
}

function pinchState(): { dist: number; mid: ScreenPoint } {
  const [a, b] = [...pointers.values()];
  return { dist: Math.hypot(a.x - b.x, a.y - b.y), mid: screenPoint((a.x + b.x) / 2, (a.y + b.y) / 2) };
}

for (const v of ['source', 'destination'] as Space[]) {
  const { vp } = panes[v];
  vp.addEventListener('pointerdown', (e) => {
    if (e.button === 2) return;
    const sp = local(e, vp);
    pointers.set(e.pointerId, sp);
    try {
      vp.setPointerCapture(e.pointerId);
    } catch {
      // A synthetic pointer (scripted drag) cannot be captured; events still arrive here.
    }
    e.preventDefault();
    if (pointers.size === 2) {
      apply(tool.cancel());
      clearTimeout(longPressTimer);
      pinch = pinchState();
      return;
    }
    if (pointers.size > 2) return;
    const hit = hitAt(v, sp, e.target);
    if (hit.kind === 'anchor') (panes[v].handles.children[hit.id] as HTMLElement | undefined)?.focus({ preventScroll: true });
    apply(tool.down(v, sp, view.toImage(sp), hit, { shift: e.shiftKey, alt: e.altKey, pan: spaceHeld || e.button === 1 }, e.pointerType === 'touch'));
    if (tool.longPressArmed) longPressTimer = window.setTimeout(() => apply(tool.longPress()), LONG_PRESS_MS);
  });
  vp.addEventListener('pointermove', (e) => {
    if (!pointers.has(e.pointerId)) return;
    const sp = local(e, vp);
    pointers.set(e.pointerId, sp);
    if (pinch && pointers.size === 2) {
      const now = pinchState();
      view.zoomAt(now.dist / pinch.dist, now.mid);
      view.pan(now.mid.x - pinch.mid.x, now.mid.y - pinch.mid.y);
      pinch = now;
      layoutStage();
      return;
    }
    apply(tool.move(sp, view.toImage(sp)));
  });
  const end = (e: PointerEvent) => {
    if (!pointers.has(e.pointerId)) return;
    pointers.delete(e.pointerId);
    clearTimeout(longPressTimer);
    if (pinch) {
      if (pointers.size < 2) pinch = null;
      return;
    }
    const sp = local(e, vp);
    if (e.type === 'pointercancel') apply(tool.cancel());
    else apply(tool.up(sp, view.toImage(sp), () => (box ? inBox(box.from, box.to, screenPositions(v)) : [])));
  };
  vp.addEventListener('pointerup', end);
  vp.addEventListener('pointercancel', end);
  vp.addEventListener('dblclick', (e) => {
    if (v !== 'source' || (e.target as HTMLElement).closest('[data-anchor]')) return;
    const ip = view.toImage(local(e, vp));
    apply([{ type: 'add', at: ip }]);
  });
  vp.addEventListener('wheel', (e) => {
    e.preventDefault();
    const sp = local(e, vp);
    const hit = hitAt(v, sp, e.target);
    if (hit.kind === 'anchor' && selection.has(hit.id)) {
      wheelSigma(e.deltaY < 0 ? 1.1 : 1 / 1.1);
      return;
    }
    view.zoomAt(Math.exp(-e.deltaY * 0.0015), sp);
    layoutStage();
  }, { passive: false });
}

let wheelTimer = 0;
function wheelSigma(factor: number): void {
  const base = live ?? history.current.doc;
  let d = base;
  for (const i of selection) d = setSigma(d, [i], Math.max(0.5, Math.round(sigmaOf(i) * factor * 10) / 10));
  live = d;
  scheduleOverlay();
  updateControls();
  void refreshPose(true);
  clearTimeout(wheelTimer);
  wheelTimer = window.setTimeout(() => {
    if (live) commit(live);
  }, 350);
}

// ---------------------------------------------------------------- keyboard

function onHandleKey(e: KeyboardEvent): void {
  const b = e.currentTarget as HTMLElement;
  const id = Number(b.dataset.anchor);
  const v = b.dataset.view as Space;
  const step = e.shiftKey ? 10 : 1;
  const delta: Record<string, [number, number]> = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] };
  if (delta[e.key]) {
    e.preventDefault();
    player.pause();
    const d = history.current.doc;
    const pos = v === 'source' ? sources(d) : positionsOf(d, poseKey(d));
    const [dx, dy] = delta[e.key];
    const moves = new Map<number, Pair>([[id, [pos[id][0] + dx, pos[id][1] + dy]]]);
    const m = d.anchors[id].mirror;
    if (m !== undefined && !e.altKey) moves.set(m, [pos[m][0] - dx, pos[m][1] + dy]);
    commit(moveAnchors(d, v, moves, poseKey(d)));
    (panes[v].handles.children[id] as HTMLElement | undefined)?.focus();
  } else if (e.key === 'Delete' || e.key === 'Backspace') {
    e.preventDefault();
    e.stopPropagation();
    deleteIds(selection.has(id) ? [...selection] : [id]);
  } else if (e.key === 'Enter' || e.key === ' ') {
    e.preventDefault();
    setSelection([id]);
  }
}

function deleteIds(ids: number[]): void {
  if (!ids.length) return;
  commit(deleteAnchors(history.current.doc, ids));
  setSelection([]);
}

const typing = (t: EventTarget | null) => t instanceof HTMLInputElement || t instanceof HTMLSelectElement || t instanceof HTMLTextAreaElement;

document.addEventListener('keydown', (e) => {
  const mod = e.ctrlKey || e.metaKey;
  if (mod && e.key.toLowerCase() === 'z' && !typing(e.target)) {
    e.preventDefault();
    if (e.shiftKey) redo();
    else undo();
  } else if (mod && e.key.toLowerCase() === 'y' && !typing(e.target)) {
    e.preventDefault();
    redo();
  } else if (e.key === 'Escape') {
    apply(tool.cancel());
    placing = null;
    live = null;
    el.status.textContent = statusText();
    layoutHandles();
    void refreshPose();
  } else if ((e.key === 'Delete' || e.key === 'Backspace') && !typing(e.target) && selection.size) {
    e.preventDefault();
    deleteIds([...selection]);
  } else if (e.key === ' ' && !typing(e.target) && !(e.target instanceof HTMLButtonElement)) {
    e.preventDefault();
    spaceHeld = true;
  }
});
document.addEventListener('keyup', (e) => {
  if (e.key === ' ') spaceHeld = false;
});

// ---------------------------------------------------------------- controls

el.undo.addEventListener('click', undo);
el.redo.addEventListener('click', redo);
el.play.addEventListener('click', () => {
  if (player.playing) player.pause();
  else {
    if (showing === 'pose') void player.seek(player.frame);
    player.play();
  }
});
el.frame.addEventListener('input', () => {
  const k = Number(el.frame.value);
  el.frameLabel.textContent = `${k + 1} / ${player.frameCount}`;
  void player.seek(k);
});
for (const m of METHODS) el.method.add(new Option(m.label, m.value));
el.method.addEventListener('change', () => {
  const method = el.method.value as Method;
  if (method !== (doc().method ?? 'piecewise')) commit({ ...history.current.doc, method });
});
el.sigma.addEventListener('change', () => {
  const v = el.sigma.value.trim() === '' ? undefined : Number(el.sigma.value);
  if (v !== undefined && !(v >= 0.5 && v <= Math.max(project().photo.width, project().photo.height))) {
    showError(new Error(`sigma must be between 0.5 and ${Math.max(project().photo.width, project().photo.height)} px`));
    updateControls();
    return;
  }
  commit(setSigma(history.current.doc, selection, v));
});
el.addMode.addEventListener('click', () => {
  addMode = !addMode;
  el.addMode.setAttribute('aria-pressed', String(addMode));
  el.status.textContent = addMode ? 'Click on the source photo to add anchors.' : statusText();
});
el.del.addEventListener('click', () => deleteIds([...selection]));
el.pair.addEventListener('click', () => {
  const sel = [...selection];
  if (sel.length === 2) commit(pairMirror(history.current.doc, sel[0], sel[1]));
  else if (sel.length === 1) commit(unpairMirror(history.current.doc, sel));
});
// ---------------------------------------------------------------- find face, expressions

for (const [group, label] of [['expression', 'Expressions'], ['unit', 'Action units (FACS)']] as const) {
  const g = document.createElement('optgroup');
  g.label = label;
  for (const [value, e] of Object.entries(EXPRESSIONS)) if (e.group === group) g.append(new Option(e.label, value));
  el.expression.append(g);
}

function layoutFaces(): void {
  const layer = el.faces;
  layer.hidden = facesFound.length === 0;
  while (layer.children.length > facesFound.length) layer.lastElementChild!.remove();
  facesFound.forEach((f, i) => {
    let b = layer.children[i] as HTMLButtonElement | undefined;
    if (!b) {
      b = document.createElement('button');
      b.type = 'button';
      b.className = 'face-box';
      b.append(document.createElement('span'));
      b.addEventListener('click', () => void useFace(facesFound[Number(b!.dataset.face)]));
      b.addEventListener('pointerdown', (e) => e.stopPropagation());
      layer.append(b);
    }
    b.dataset.face = String(i);
    b.setAttribute('aria-label', `Face ${i + 1} of ${facesFound.length}`);
    b.firstElementChild!.textContent = String(i + 1);
    const a = view.toScreen({ x: f.box.x, y: f.box.y });
    const c = view.toScreen({ x: f.box.x + f.box.width, y: f.box.y + f.box.height });
    Object.assign(b.style, { left: `${a.x}px`, top: `${a.y}px`, width: `${c.x - a.x}px`, height: `${c.y - a.y}px` });
  });
}

async function findFace(): Promise<void> {
  el.findFace.disabled = true;
  el.findFace.setAttribute('aria-busy', 'true');
  facesFound = [];
  layoutFaces();
  const photoAtStart = project().photo;
  el.status.textContent = faceModelLoaded ? 'Looking for faces…' : 'Loading the face model (once, from this site; the photo stays on this device)…';
  try {
    const { detectFaces } = await import('./face/detect.ts');
    const t0 = performance.now();
    const found = await detectFaces(el.source, (text) => (el.status.textContent = text));
    stats.detectMs = performance.now() - t0;
    faceModelLoaded = true;
    if (project().photo !== photoAtStart) return; // another photo came in meanwhile
    if (found.length === 0) {
      showError(new Error('no face was found in this photo. Place anchors by hand: double-click on the source photo (or try a larger, frontal, well-lit face).'));
      el.status.textContent = statusText();
      return;
    }
    clearError();
    if (found.length === 1) {
      await useFace(found[0]);
      return;
    }
    facesFound = found;
    layoutFaces();
    el.status.textContent = `Found ${found.length} faces: click the one to animate (Esc cancels).`;
    (el.faces.firstElementChild as HTMLElement | null)?.focus();
  } catch (e) {
    showError(e, 'Find face failed: ');
    el.status.textContent = statusText();
  } finally {
    el.findFace.disabled = false;
    el.findFace.removeAttribute('aria-busy');
  }
}

function askKeepOrReplace(count: number): Promise<'keep' | 'replace' | 'cancel'> {
  el.faceChoice.querySelector('p')!.textContent = `This photo already has ${count} anchor${count === 1 ? '' : 's'}. Replace them with the face's anchors, or keep them and add the face's?`;
  el.faceChoice.showModal();
  return new Promise((resolve) => {
    el.faceChoice.addEventListener('close', () => resolve((el.faceChoice.returnValue || 'cancel') as 'keep' | 'replace' | 'cancel'), { once: true });
  });
}

async function useFace(f: DetectedFace): Promise<void> {
  facesFound = [];
  layoutFaces();
  const { width, height } = project().photo;
  const placed = landmarksToAnchors(f.landmarks, width, height);
  const d = history.current.doc;
  let keep = false;
  if (d.anchors.length > 0) {
    const choice = await askKeepOrReplace(d.anchors.length);
    if (choice === 'cancel') {
      el.status.textContent = statusText();
      return;
    }
    keep = choice === 'keep';
  }
  player.pause();
  exprSession = null;
  const next = placeAnchors(history.current.doc, placed, keep);
  commit(next);
  if (history.current.doc !== next) return;
  if (poseKey(next) === 0 && next.keyframes.length > 1) activeKey = 1;
  setSelection(new Set());
  updateExpressionControls();
  notice(`Placed ${placed.length} anchors on the face (${placed.filter((a) => a.landmark !== undefined).length} on landmarks, the rest hold the hair and background still). Pick an Expression, or drag any anchor.`);
}

function hasLandmarks(d: RecipeDoc): boolean {
  return d.anchors.some((a) => a.landmark !== undefined);
}

const mixText = (mix: MixEntry[]) => mix.filter((m) => m.expression).map((m) => `${EXPRESSIONS[m.expression].label} ${Math.round(m.intensity * 100)} %`).join(' + ');

/** The session for the edited pose, if it still applies (same pose, same anchors). */
function currentSession(d: RecipeDoc): typeof exprSession {
  const s = exprSession;
  return s && s.key === poseKey(d) && s.applied.length === d.anchors.length && d.keyframes.length > s.key ? s : null;
}

function updateExpressionControls(): void {
  const d = doc();
  const ok = hasLandmarks(d);
  el.expression.disabled = !ok;
  el.intensity.disabled = !ok;
  el.expression.title = ok ? '' : 'Use Find face first: expressions move the anchors it places';
  const session = currentSession(history.current.doc);
  if (!session && exprSession) {
    // Another pose (or another anchor set): start over there.
    exprSession = null;
    el.expression.value = '';
  }
  el.exprCombine.disabled = !session || !el.expression.value;
  el.exprMix.textContent = session && session.mix.filter((m) => m.expression).length > 1 ? mixText(session.mix) : '';
}

/** Apply the chosen expression (at the chosen intensity) to the edited pose. From the
 * neutral pose, a new pose is made after it, so "neutral → expression → neutral" is one
 * choice. `final` false previews without an undo step (slider moving). */
function applyExpression(final: boolean): void {
  const chosen = el.expression.value;
  const intensity = Number(el.intensity.value) / 100;
  el.intensityOut.value = `${el.intensity.value} %`;
  let d = history.current.doc;
  if (!hasLandmarks(d)) return;
  let session = currentSession(d);
  let base: Pair[];
  if (session) {
    // Keep hand edits made since the last application, as offsets.
    const now = positionsOf(d, session.key);
    base = session.base.map((p, i) => [p[0] + now[i][0] - session!.applied[i][0], p[1] + now[i][1] - session!.applied[i][1]] as Pair);
  } else {
    if (!chosen) return;
    let k = poseKey(d);
    if (k === 0) {
      d = addKeyframe(d, 0);
      k = 1;
    }
    base = positionsOf(d, k).map((p) => [p[0], p[1]] as Pair);
    session = { key: k, base, mix: [], applied: base };
  }
  const mix = session.mix.length ? [...session.mix] : [{ expression: chosen, intensity }];
  mix[mix.length - 1] = { expression: chosen, intensity };
  let next: RecipeDoc;
  let applied: Pair[];
  try {
    applied = expressionPose(d.anchors, base, mix.filter((m) => m.expression));
    next = setPose(d, session.key, applied);
  } catch (e) {
    showError(e, 'The expression was not applied: ');
    return;
  }
  const kf = next.keyframes[session.key];
  const label = mix.filter((m) => m.expression).map((m) => EXPRESSIONS[m.expression].label.toLowerCase()).join(' + ') || 'neutral';
  const generic = !kf.name || /^(pose \d+|expression|neutral)$/.test(kf.name) || Object.values(EXPRESSIONS).some((e) => kf.name!.startsWith(e.label.toLowerCase()));
  if (generic) next = setKeyframe(next, session.key, { name: label });
  player.pause();
  activeKey = session.key;
  if (!final) {
    live = next;
    layoutHandles();
    scheduleOverlay();
    void refreshPose(true);
    return;
  }
  exprSession = { key: session.key, base, mix, applied };
  commit(next);
  if (history.current.doc !== next) exprSession = null;
  updateExpressionControls();
}

el.findFace.addEventListener('click', () => void findFace());
el.expression.addEventListener('change', () => applyExpression(true));
el.intensity.addEventListener('input', () => {
  if (el.expression.value) applyExpression(false);
  else el.intensityOut.value = `${el.intensity.value} %`;
});
el.intensity.addEventListener('change', () => {
  if (el.expression.value) applyExpression(true);
});
el.exprCombine.addEventListener('click', () => {
  // Keep the mix so far and start a new entry: the next choice adds to it.
  const session = currentSession(history.current.doc);
  if (!session) return;
  exprSession = { ...session, mix: [...session.mix, { expression: '', intensity: 1 }] };
  el.expression.value = '';
  el.intensity.value = '100';
  el.intensityOut.value = '100 %';
  updateExpressionControls();
  el.exprMix.textContent = `${mixText(exprSession!.mix)} + …`;
  el.expression.focus();
});
document.addEventListener('keydown', (e) => {
  if (e.key === 'Escape' && facesFound.length) {
    facesFound = [];
    layoutFaces();
    el.status.textContent = statusText();
  }
});

el.guess.addEventListener('click', () => {
  const d = guessMirrors(history.current.doc);
  const pairs = d.anchors.filter((a) => a.mirror !== undefined).length / 2;
  commit(d);
  notice(`Paired ${pairs} anchors as mirror partners (blue). Hold Alt while dragging to move one alone.`);
});
for (const box of [el.showMesh, el.showRings, el.showFolds]) box.addEventListener('change', () => { scheduleOverlay(); if (lastFrame) updateWarning(lastFrame); });
el.showDiff.addEventListener('change', () => {
  el.diff.hidden = !el.showDiff.checked;
  void refreshPose();
});
el.zoomIn.addEventListener('click', () => zoomCentre(1.25));
el.zoomOut.addEventListener('click', () => zoomCentre(0.8));
el.fit.addEventListener('click', fitView);
function zoomCentre(f: number): void {
  const vp = panes.source.vp;
  view.zoomAt(f, { x: vp.clientWidth / 2, y: vp.clientHeight / 2 });
  layoutStage();
}
window.addEventListener('resize', () => fitView());

el.newBtn.addEventListener('click', async () => {
  const d = history.current.doc;
  if (d.anchors.length && dirty && !(await confirmDiscard(`Discard the ${d.anchors.length} anchors and the poses of this project? (Undo brings them back.)`))) return;
  const p = project().photo;
  commit(emptyDoc(p.width, p.height, p.name));
  setSelection([]);
  dirty = false;
  notice('New project: double-click the source photo to add anchors.');
});

el.forget.addEventListener('click', () => void forgetProject());

function exportRecipe(): void {
  const d = { ...history.current.doc, image: { ...history.current.doc.image, src: project().photo.name } };
  const name = `${project().photo.name.replace(/\.[^.]+$/, '') || 'facewarp'}.recipe.json`;
  download(name, 'application/json', new TextEncoder().encode(`${JSON.stringify(d, null, 2)}\n`).buffer as ArrayBuffer);
  dirty = false;
}
el.exportBtn.addEventListener('click', exportRecipe);

el.importInput.addEventListener('change', async () => {
  const f = el.importInput.files?.[0];
  el.importInput.value = '';
  if (!f) return;
  try {
    if (f.size > 10 * 1024 * 1024) throw new Error(`the file is ${(f.size / 1e6).toFixed(1)} MB; recipes are at most 10 MB`);
    const text = await f.text();
    const r = Recipe.parse(text);
    let d = JSON.parse(r.toJson()) as RecipeDoc;
    r.free();
    const p = project().photo;
    if (d.image.width !== p.width || d.image.height !== p.height) d = scaleDoc(d, p.width, p.height);
    clearError();
    commit(d);
    setSelection([]);
    notice(`Imported "${f.name}": ${d.anchors.length} anchors, ${d.keyframes.length} keyframes.`);
  } catch (e) {
    showError(e, `Could not import "${f.name}": `);
  }
});

// ---------------------------------------------------------------- timeline

function showTime(k: number): void {
  const d = history.current.doc;
  const { total } = keyframeTimes(d);
  const n = player.frameCount;
  const t = n > 1 ? (k / (n - 1)) * total : 0;
  el.timeLabel.textContent = `${t.toFixed(2)} s / ${total.toFixed(2)} s`;
  el.playhead.style.left = `${total > 0 ? (t / total) * 100 : 0}%`;
}

function updateTimeline(): void {
  const d = history.current.doc;
  const { starts, total } = keyframeTimes(d);
  const k = poseKey(d);
  // Keyframe markers, positioned by time; holds drawn as bars.
  for (const old of [...el.strip.querySelectorAll('.kf, .hold')]) old.remove();
  d.keyframes.forEach((kf, i) => {
    const left = total > 0 ? (starts[i] / total) * 100 : 0;
    if ((kf.hold ?? 0) > 0 && total > 0) {
      const bar = document.createElement('div');
      bar.className = 'hold';
      bar.style.left = `${left}%`;
      bar.style.width = `${((kf.hold ?? 0) / total) * 100}%`;
      el.strip.appendChild(bar);
    }
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'kf';
    b.textContent = `${i + 1}`;
    b.setAttribute('aria-label', `Keyframe ${i + 1}: ${kf.name ?? (i === 0 ? 'neutral' : `pose ${i}`)}`);
    b.title = b.getAttribute('aria-label')!;
    b.setAttribute('aria-pressed', String(i === k));
    b.style.left = `${left}%`;
    b.addEventListener('click', () => selectKeyframe(i));
    el.strip.appendChild(b);
  });
  const kf = d.keyframes[k];
  el.kfName.value = kf?.name ?? '';
  el.kfDuration.value = String(kf?.duration ?? 1);
  el.kfDuration.disabled = k === 0;
  const easing = kf?.easing ?? 'linear';
  el.kfEasing.value = typeof easing === 'string' ? easing : 'custom';
  el.kfEasing.disabled = k === 0;
  el.kfBezier.hidden = typeof easing === 'string';
  const bez = typeof easing === 'string' ? null : easing.cubicBezier;
  [...el.kfBezier.querySelectorAll('input')].forEach((inp, i) => (inp.value = bez ? String(bez[i]) : ''));
  el.kfHold.value = String(kf?.hold ?? 0);
  el.kfRemove.disabled = d.keyframes.length <= 1;
  el.kfEarlier.disabled = k === 0;
  el.kfLater.disabled = k >= d.keyframes.length - 1;
  showTime(Number(el.frame.value));
}

function selectKeyframe(k: number): void {
  activeKey = k;
  player.pause();
  updateControls();
  layoutHandles();
  scheduleOverlay();
  void refreshPose();
}

function numberIn(input: HTMLInputElement, lo: number, hi: number, what: string): number | null {
  const v = Number(input.value);
  if (input.value.trim() === '' || !(v >= lo && v <= hi)) {
    showError(new Error(`${what} must be between ${lo} and ${hi}`));
    updateControls();
    return null;
  }
  return v;
}

el.kfName.addEventListener('change', () => commit(setKeyframe(history.current.doc, poseKey(history.current.doc), { name: el.kfName.value.trim() || undefined })));
el.kfDuration.addEventListener('change', () => {
  const v = numberIn(el.kfDuration, 0, 600, 'the duration (s)');
  if (v !== null) commit(setKeyframe(history.current.doc, poseKey(history.current.doc), { duration: v }));
});
el.kfHold.addEventListener('change', () => {
  const v = numberIn(el.kfHold, 0, 600, 'the hold time (s)');
  if (v !== null) commit(setKeyframe(history.current.doc, poseKey(history.current.doc), { hold: v }));
});
el.kfEasing.addEventListener('change', () => {
  const v = el.kfEasing.value;
  const easing = v === 'custom' ? { cubicBezier: [0.25, 0.1, 0.25, 1] as [number, number, number, number] } : (v as 'linear');
  commit(setKeyframe(history.current.doc, poseKey(history.current.doc), { easing }));
});
for (const inp of el.kfBezier.querySelectorAll('input')) {
  inp.addEventListener('change', () => {
    const vals = [...el.kfBezier.querySelectorAll('input')].map((i) => Number(i.value));
    if (vals.some((v) => !Number.isFinite(v)) || vals[0] < 0 || vals[0] > 1 || vals[2] < 0 || vals[2] > 1) {
      showError(new Error('a cubic easing needs x1 and x2 between 0 and 1'));
      updateControls();
      return;
    }
    commit(setKeyframe(history.current.doc, poseKey(history.current.doc), { easing: { cubicBezier: vals as [number, number, number, number] } }));
  });
}
el.kfAdd.addEventListener('click', () => {
  const k = poseKey(history.current.doc);
  activeKey = k + 1;
  commit(addKeyframe(history.current.doc, k));
});
el.kfDup.addEventListener('click', () => {
  const k = poseKey(history.current.doc);
  activeKey = k + 1;
  commit(duplicateKeyframe(history.current.doc, k));
});
el.kfRemove.addEventListener('click', () => {
  const k = poseKey(history.current.doc);
  activeKey = Math.max(0, k - 1);
  commit(removeKeyframe(history.current.doc, k));
});
el.kfEarlier.addEventListener('click', () => {
  const k = poseKey(history.current.doc);
  activeKey = k - 1;
  commit(moveKeyframe(history.current.doc, k, -1));
});
el.kfLater.addEventListener('click', () => {
  const k = poseKey(history.current.doc);
  activeKey = k + 1;
  commit(moveKeyframe(history.current.doc, k, 1));
});
el.frames.addEventListener('change', () => {
  if (el.frames.value.trim() === '') {
    const { frames: _f, ...rest } = history.current.doc.animation ?? {};
    commit({ ...history.current.doc, animation: rest });
    return;
  }
  const v = numberIn(el.frames, 1, 1000, 'the frame count');
  if (v !== null) setAnimation({ frames: Math.round(v) });
});

// ---------------------------------------------------------------- animation settings and GIF export

function setAnimation(patch: NonNullable<RecipeDoc['animation']>): void {
  const d = history.current.doc;
  commit({ ...d, animation: { ...d.animation, ...patch } });
}

el.fps.addEventListener('change', () => {
  const v = Math.round(Number(el.fps.value));
  if (!(v >= 1 && v <= 50)) {
    showError(new Error('the frame rate must be between 1 and 50 frames per second (GIF delays below 2 cs are slowed down by browsers)'));
    updateControls();
    return;
  }
  setAnimation({ fps: v });
});
el.loop.addEventListener('change', () => setAnimation({ loop: el.loop.value as 'once' | 'loop' | 'ping-pong' }));
el.loopCount.addEventListener('change', () => {
  const v = el.loopCount.value.trim() === '' ? 0 : Math.round(Number(el.loopCount.value));
  if (!(v >= 0 && v <= 1000)) {
    showError(new Error('the loop count must be between 0 (forever) and 1000'));
    updateControls();
    return;
  }
  setAnimation({ loopCount: v });
});
el.gifSize.addEventListener('change', updateEstimate);
el.dither.addEventListener('change', updateEstimate);

function gifLongSide(): number {
  const p = project().photo;
  const long = Math.max(p.width, p.height);
  const want = Number(el.gifSize.value);
  return want > 0 ? Math.min(want, long) : long;
}

/** A rough size estimate: a full first frame, then only the area the anchors move. */
function updateEstimate(): void {
  if (!recipe) return;
  const d = history.current.doc;
  const p = project().photo;
  const k = gifLongSide() / Math.max(p.width, p.height);
  const w = Math.round(p.width * k);
  const h = Math.round(p.height * k);
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  d.keyframes.forEach((_, kf) => positionsOf(d, kf).forEach(([x, y], i) => {
    const a = d.anchors[i];
    if (Math.abs(x - a.x) + Math.abs(y - a.y) < 0.01) return;
    for (const [px, py] of [[x, y], [a.x, a.y]]) {
      x0 = Math.min(x0, px); y0 = Math.min(y0, py); x1 = Math.max(x1, px); y1 = Math.max(y1, py);
    }
  }));
  const moving = Number.isFinite(x0) ? Math.min(1, ((x1 - x0) * 1.4 * (y1 - y0) * 1.4) / (p.width * p.height)) : 0;
  const frames = recipe.playbackOrder().length;
  const bytesPerPx = el.dither.value === 'ordered' ? 0.8 : 0.7;
  const est = w * h * bytesPerPx * (1 + moving * (frames - 1));
  el.gifEstimate.textContent = `${w}×${h}, ${frames} frames, about ${est > 1e6 ? `${(est / 1e6).toFixed(1)} MB` : `${Math.round(est / 1e3)} KB`}`;
}

let exporting: { cancel: () => void } | null = null;
const exportButtons = () => [el.gif, el.webm, el.framesZip, el.sprite];

function download(name: string, type: string, bytes: ArrayBuffer): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([bytes], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 5000);
}

const KIND_LABEL: Record<ExportKind, string> = { gif: 'GIF', webm: 'video', frames: 'PNG frames', sprite: 'sprite sheet' };

async function runExport(kind: ExportKind): Promise<void> {
  if (exporting) return;
  const { doc: d, photo } = project();
  const name = photo.name.replace(/\.[^.]+$/, '') || 'facewarp';
  const job = client.exportAnimation({ kind, recipe: JSON.stringify(d), size: gifLongSide(), dither: el.dither.value as 'none' | 'ordered', name }, (v) => {
    el.gifProgress.value = v;
    el.gifProgress.textContent = `${Math.round(v * 100)} %`;
  });
  exporting = job;
  for (const b of exportButtons()) b.disabled = true;
  el.gifProgress.value = 0;
  el.gifProgress.hidden = false;
  el.gifCancel.hidden = false;
  el.status.textContent = `Making the ${KIND_LABEL[kind]}…`;
  try {
    const res = await job.done;
    if (!res) {
      el.status.textContent = 'Export cancelled.';
      return;
    }
    for (const f of res.files) download(f.name, f.type, f.bytes);
    const size = res.files.reduce((n, f) => n + f.bytes.byteLength, 0);
    el.status.textContent = `Saved ${res.files.map((f) => f.name).join(' and ')}: ${res.frames} frames, ${res.width}×${res.height}, ${Math.round(size / 1024)} KB.`;
  } catch (e) {
    if (await recoverFrom(e)) {
      notice(`The render engine stopped while making the ${KIND_LABEL[kind]}; it was restarted and your project is intact. Try the export again.`);
      el.status.textContent = 'Export stopped.';
    } else showError(e, `The ${KIND_LABEL[kind]} could not be made: `);
  } finally {
    exporting = null;
    for (const b of exportButtons()) b.disabled = false;
    el.gifProgress.hidden = true;
    el.gifCancel.hidden = true;
  }
}

el.gif.addEventListener('click', () => void runExport('gif'));
el.webm.addEventListener('click', () => void runExport('webm'));
el.framesZip.addEventListener('click', () => void runExport('frames'));
el.sprite.addEventListener('click', () => void runExport('sprite'));
// Video only where WebCodecs can encode it (feature-detected, hidden otherwise).
if (typeof VideoEncoder !== 'undefined') {
  VideoEncoder.isConfigSupported({ codec: 'vp09.00.10.08', width: 512, height: 512, bitrate: 4e6, framerate: 25 })
    .then((r) => { el.webm.hidden = !r.supported; })
    .catch(() => {});
}
el.gifCancel.addEventListener('click', () => exporting?.cancel());

// ---------------------------------------------------------------- embed

function embedNames(): { photo: string; recipe: string } {
  const base = project().photo.name.replace(/\.[^.]+$/, '').replace(/[^\w.-]+/g, '-') || 'facewarp';
  return { photo: `${base}.png`, recipe: `${base}.recipe.json` };
}

function embedSnippet(): string {
  const n = embedNames();
  const d = history.current.doc;
  const loop = d.animation?.loop === 'once' ? '' : ' loop';
  return `<script type="module" src="face-warp.js"></script>\n<face-warp src="${n.photo}" recipe="${n.recipe}" autoplay${loop}></face-warp>`;
}

el.embed.addEventListener('click', () => {
  el.embedCode.value = embedSnippet();
  el.embedDialog.showModal();
  el.embedCode.select();
});
el.embedCopy.addEventListener('click', async () => {
  try {
    await navigator.clipboard.writeText(el.embedCode.value);
    el.embedCopy.textContent = 'Copied';
  } catch {
    // Clipboard permission refused: leave the text selected for Ctrl+C.
    el.embedCode.select();
    el.embedCopy.textContent = 'Press Ctrl+C to copy';
  }
  setTimeout(() => (el.embedCopy.textContent = 'Copy snippet'), 2000);
});
el.embedFiles.addEventListener('click', async () => {
  const n = embedNames();
  const { doc: d, photo } = project();
  const recipeText = `${JSON.stringify({ ...d, image: { ...d.image, src: n.photo } }, null, 2)}\n`;
  download(n.recipe, 'application/json', new TextEncoder().encode(recipeText).buffer as ArrayBuffer);
  download(n.photo, 'image/png', await (await pngOf(photo)).arrayBuffer());
});

// ---------------------------------------------------------------- photos in

async function loadFile(file: File | Blob, name: string): Promise<void> {
  let photo: Photo;
  try {
    photo = await loadPhoto(file, name, Number(el.workingSize.value));
  } catch (e) {
    showError(e);
    return;
  }
  clearError();
  const d = history.current.doc;
  let keep = d.anchors.length > 0;
  let next = keep ? { ...scaleDoc(d, photo.width, photo.height), name } : emptyDoc(photo.width, photo.height, name);
  if (keep) {
    try {
      Recipe.parse(JSON.stringify(next)).free();
    } catch {
      // On a tiny or very different photo the scaled anchors would collide: start empty.
      keep = false;
      next = emptyDoc(photo.width, photo.height, name);
    }
  }
  live = null;
  history.push({ doc: next, photo });
  dirty = true;
  setSelection([]);
  await afterChange(true);
  const extra = [
    photo.animated ? 'It is animated: facewarp uses its first frame.' : '',
    photo.transparent ? 'It has transparent areas: they stay transparent in PNG frames and sprite sheets, and become white in GIF and video.' : '',
  ].filter(Boolean).join(' ');
  notice(`${keep
    ? `Loaded "${name}" (${photo.width}×${photo.height}). Your ${d.anchors.length} anchors were kept, scaled to it: drag the source points onto the face, press Find face, or press New to start empty. Undo brings the previous photo back.`
    : `Loaded "${name}" (${photo.width}×${photo.height}). Double-click the source photo to add anchors, or press Find face.`}${extra ? ` ${extra}` : ''}`);
}

el.upload.addEventListener('change', () => {
  const f = el.upload.files?.[0];
  el.upload.value = '';
  if (f) void loadFile(f, f.name);
});
window.addEventListener('dragover', (e) => {
  if (![...(e.dataTransfer?.types ?? [])].includes('Files')) return;
  e.preventDefault();
  document.body.classList.add('drop-target');
});
window.addEventListener('dragleave', (e) => {
  if (e.relatedTarget === null) document.body.classList.remove('drop-target');
});
window.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('drop-target');
  const f = e.dataTransfer?.files?.[0];
  if (!f) return;
  if (/\.json$/i.test(f.name) || f.type === 'application/json') {
    showError(new Error(`"${f.name}" is a recipe: use Import recipe to load it`));
    return;
  }
  void loadFile(f, f.name);
});
window.addEventListener('paste', (e) => {
  const item = [...(e.clipboardData?.items ?? [])].find((i) => i.kind === 'file');
  const f = item?.getAsFile();
  if (f) {
    e.preventDefault();
    void loadFile(f, f.name || 'pasted image.png');
  }
});

// ---------------------------------------------------------------- autosave

let saveTimer = 0;
function scheduleSave(): void {
  unsaved = true;
  clearTimeout(saveTimer);
  saveTimer = window.setTimeout(save, 300);
}

function pngOf(p: Photo): Promise<Blob> {
  p.png ??= (async () => {
    const c = new OffscreenCanvas(p.width, p.height);
    c.getContext('2d')!.putImageData(new ImageData(p.data, p.width, p.height), 0, 0);
    return c.convertToBlob({ type: 'image/png' });
  })();
  return p.png;
}

/** This page load's id in saved records, and the `savedAt` of the record it last read or wrote. */
const TAB = Math.random().toString(36).slice(2) + Date.now().toString(36);
let lastSavedAt: number | null = null;
/** Another tab saved this project: autosave stops until the person chooses. */
let conflict = false;
/** A committed change not yet in IndexedDB (what the close warning is about). */
let unsaved = false;
/** Set while the project is being forgotten: nothing of it may be saved until the sample is open. */
let forgetting = false;
/** Counts "Forget"s: a save that began before one must not write the forgotten project back. */
let forgotten = 0;
const channel = typeof BroadcastChannel === 'function' ? new BroadcastChannel('facewarp-project') : null;

function showConflict(): void {
  conflict = true;
  notice('This project was changed in another tab. Saving here is paused so neither tab overwrites the other.', [
    { label: 'Open the other tab’s version', run: () => location.reload() },
    { label: 'Keep this tab’s version', run: () => void save(true) },
  ]);
}

channel?.addEventListener('message', (e: MessageEvent) => {
  const m = e.data as { type?: string; tab?: string; savedAt?: number };
  if (m?.type === 'saved' && m.tab !== TAB && typeof m.savedAt === 'number' && m.savedAt > (lastSavedAt ?? -1)) showConflict();
  if (m?.type === 'forgotten' && m.tab !== TAB) {
    conflict = true;
    notice('This project was forgotten in another tab; this tab no longer saves it.', [{ label: 'Save it here again', run: () => void save(true) }]);
  }
});

async function save(force = false): Promise<void> {
  if ((conflict && !force) || forgetting) return;
  const { doc: d, photo } = project();
  const savedAt = Math.max(Date.now(), (lastSavedAt ?? 0) + 1);
  const generation = forgotten;
  try {
    const png = await pngOf(photo);
    // Encoding the photo takes a while; the project may have been forgotten meanwhile.
    if (generation !== forgotten) return;
    const outcome = await saveProject(
      { recipe: JSON.stringify({ ...d, image: { ...d.image, src: photo.name } }), photo: png, photoName: photo.name, savedAt, tab: TAB },
      lastSavedAt,
      force,
    );
    if (outcome === 'conflict') {
      showConflict();
      return;
    }
    lastSavedAt = savedAt;
    channel?.postMessage({ type: 'saved', tab: TAB, savedAt });
    if (project().doc === d) unsaved = false;
    if (saveBroken || conflict) notice(conflict ? 'Saved this tab’s version.' : 'Saving works again.');
    saveBroken = false;
    conflict = false;
  } catch (e) {
    if (!saveBroken) {
      const why = isQuotaError(e)
        ? 'the browser’s storage for this site is full'
        : e instanceof Error ? e.message : String(e);
      notice(`Your work is not being saved in this browser (${why}). Download the recipe to keep it.`, [{ label: 'Download recipe', run: exportRecipe }]);
    }
    saveBroken = true;
  }
}

// Warn on close only while something committed is not yet saved.
window.addEventListener('beforeunload', (e) => {
  if (!unsaved) return;
  e.preventDefault();
  e.returnValue = ''; // older browsers need both
});
// Save at once when the tab is hidden (closing, switching away on a phone) or the page
// goes; closing a tab fires both, and the second finds the first's save under way.
let flushing: Promise<void> | null = null;
function flushSave(): void {
  if (!unsaved || flushing) return;
  clearTimeout(saveTimer);
  flushing = save().finally(() => (flushing = null));
}
window.addEventListener('pagehide', flushSave);
document.addEventListener('visibilitychange', () => {
  if (document.visibilityState === 'hidden') flushSave();
});

async function forgetProject(): Promise<void> {
  if (!(await confirmDiscard('Forget this project? The photo and anchors saved in this browser are deleted (nothing else is stored), and the sample opens. Export the recipe first to keep it.', 'Forget'))) return;
  clearTimeout(saveTimer);
  forgetting = true; // no save of the old state while it is deleted
  forgotten += 1; // nor by a save already encoding its photo
  try {
    await forgetAll();
  } catch (e) {
    forgetting = false;
    showError(e, 'The saved project could not be deleted: ');
    if (unsaved) scheduleSave(); // a save this dropped is still owed
    return;
  }
  channel?.postMessage({ type: 'forgotten', tab: TAB });
  try {
    history.reset(await openSample());
  } finally {
    forgetting = false;
  }
  lastSavedAt = null;
  unsaved = false;
  dirty = false;
  await afterChange(true, false);
  notice('Forgotten: nothing of that project is stored in this browser any more. This is the sample (it is saved again only when you edit it).');
}

// ---------------------------------------------------------------- start

async function openSample(): Promise<Project> {
  const res = await fetch(SAMPLE_RECIPE);
  if (!res.ok) throw new Error(`could not load the sample recipe (HTTP ${res.status})`);
  const text = await res.text();
  Recipe.parse(text).free();
  let d = JSON.parse(text) as RecipeDoc;
  const name = d.image.src ?? 'sample.png';
  const img = await fetch(new URL(name, new URL(SAMPLE_RECIPE, location.href)));
  if (!img.ok) throw new Error(`could not load the sample photo (HTTP ${img.status})`);
  const photo = await loadPhoto(await img.blob(), name, MAX_WORKING_SIZE);
  if (photo.width !== d.image.width || photo.height !== d.image.height) d = scaleDoc(d, photo.width, photo.height);
  return { doc: d, photo };
}

async function openSaved(): Promise<Project | null> {
  let saved;
  try {
    saved = await loadProject();
  } catch (e) {
    const broken = e instanceof Error && /damaged/.test(e.message);
    if (broken) {
      await setAside().catch(() => {});
      notice('A saved project could not be read; it was kept aside (not overwritten). Opening the sample.');
    } else {
      saveBroken = true;
      notice(`Your work is not being saved in this browser (${e instanceof Error ? e.message : String(e)}). Use Export recipe to keep it.`);
    }
    return null;
  }
  if (!saved) return null;
  try {
    Recipe.parse(saved.recipe).free();
    const d = JSON.parse(saved.recipe) as RecipeDoc;
    const photo = await loadPhoto(saved.photo, saved.photoName, MAX_WORKING_SIZE);
    if (photo.width !== d.image.width || photo.height !== d.image.height) throw new Error('photo and recipe sizes differ');
    lastSavedAt = saved.savedAt;
    return { doc: d, photo: { ...photo, png: Promise.resolve(saved.photo) } };
  } catch {
    await setAside().catch(() => {});
    notice('A saved project could not be read; it was kept aside (not overwritten). Opening the sample.');
    return null;
  }
}

async function main(): Promise<void> {
  await Promise.all([loadCore(wasmUrl), client.whenReady()]);
  const start = (await openSaved()) ?? (await openSample());
  history = new History(start);
  await showPhoto();
  newPlayerSource();
  updateControls();
  for (const c of [el.play, el.frame, el.method, ...exportButtons()]) c.disabled = false;
  el.status.textContent = statusText();
  // Open on the animation playing (unless the person prefers less motion).
  await player.seek(0);
  markReady();
  if (!matchMedia('(prefers-reduced-motion: reduce)').matches) player.play();
}

main().catch((e) => {
  el.status.textContent = 'The editor could not start.';
  showError(e);
});
