// The viewport panel: the two panes (source photo, warped preview) with their anchor
// handles and overlays, pointer and touch input through the editor's tool, wheel and
// pinch zoom, the frames the render session sends, and the zoom services.
import { screenPoint, type ScreenPoint } from '../../render/view.ts';
import { hitTest, inBox } from '../../editor/hit.ts';
import { LONG_PRESS_MS } from '../../editor/tool.ts';
import type { Space } from '../../editor/document.ts';
import type { AppContext } from '../context.ts';
import { PanelDom, setAttr, setStyle, setText } from './dom.ts';
import { drawDiff, drawOverlay, warningText } from './overlay-draw.ts';

const VIEWS: Space[] = ['source', 'destination'];

interface Pane {
  vp: HTMLElement;
  stage: HTMLElement;
  overlay: HTMLCanvasElement;
  handles: HTMLElement;
}

export function viewportPanel(app: AppContext): void {
  const { editor, session, messages, stats } = app;
  const dom = new PanelDom(app.doc, 'viewport');
  const source = dom.one<HTMLCanvasElement>('#source');
  const preview = dom.one<HTMLCanvasElement>('#preview');
  const diff = dom.one<HTMLCanvasElement>('#diff');
  const original = dom.one<HTMLCanvasElement>('#original');
  const compare = dom.one<HTMLButtonElement>('#compare');
  const warning = dom.one('#warning');
  const pane = (v: Space): Pane => {
    const vp = dom.one(`.viewport[data-view="${v}"]`);
    return { vp, stage: vp.querySelector('.stage')!, overlay: vp.querySelector('.overlay')!, handles: vp.querySelector('.handles')! };
  };
  const panes: Record<Space, Pane> = { source: pane('source'), destination: pane('destination') };
  const view = editor.view;

  // ------------------------------------------------------------ layout

  const screenPositions = (v: Space): ScreenPoint[] => editor.positions(v).map(([x, y]) => view.toScreen({ x, y }));

  function layoutStage(): void {
    const p = editor.photo;
    for (const v of VIEWS) {
      const { stage } = panes[v];
      stage.style.width = `${p.width}px`;
      stage.style.height = `${p.height}px`;
      stage.style.transform = `translate(${view.panX}px, ${view.panY}px) scale(${view.scale})`;
    }
    layoutHandles();
    scheduleOverlay();
  }

  function fit(): void {
    fitQueued = false;
    const p = editor.photo;
    const vp = panes.source.vp;
    for (const v of VIEWS) panes[v].vp.style.height = `${Math.min(window.innerHeight * 0.62, (vp.clientWidth * p.height) / p.width)}px`;
    view.fit(p.width, p.height, vp.clientWidth, vp.clientHeight);
    editor.viewChanged();
  }

  /** Fit in the next animation frame, before it is painted: a new photo's page is laid out
   * once there, not once more here while the rest of the page is still changing (at start,
   * a forced layout of the whole page: 34–53 ms). */
  let fitQueued = false;
  function scheduleFit(): void {
    if (fitQueued) return;
    fitQueued = true;
    requestAnimationFrame(fit);
  }

  /** The original photo, drawn into its canvas when first shown (hold to compare) after a
   * new photo, not before. */
  let originalDrawn = false;
  function drawOriginal(): void {
    if (originalDrawn || original.hidden) return;
    originalDrawn = true;
    const p = editor.photo;
    original.getContext('2d')!.putImageData(new ImageData(p.data, p.width, p.height), 0, 0);
  }

  function zoomBy(f: number): void {
    const vp = panes.source.vp;
    view.zoomAt(f, { x: vp.clientWidth / 2, y: vp.clientHeight / 2 });
    editor.viewChanged();
  }

  // The anchors of a pane are one tab stop (a roving tabindex): the handle last focused, or
  // the first; arrow keys go from one to the next (commands.ts), Tab leaves the group.
  const roving: Record<Space, number> = { source: 0, destination: 0 };

  function focusAnchor(v: Space, id: number): void {
    roving[v] = id;
    layoutHandles();
    (panes[v].handles.children[id] as HTMLElement | undefined)?.focus({ preventScroll: false });
  }

  /** What each handle was last given, per pane: its number and the anchor's label and
   * mirror (its names follow from them), where it was put, and its states. A drag then
   * builds strings and reads the page only for the handle that moved (measured: laying out
   * the 74 handles of the sample made 2.8 of the page's 12 MB of garbage in a 3-second RBF
   * drag at 1024², each handle's names and transform built and the page's copies read back
   * to compare, 60 times a second). */
  type Given = { label: string | undefined; mirror: number | undefined; x: number; y: number; states: number };
  const given: Record<Space, (Given | undefined)[]> = { source: [], destination: [] };

  function layoutHandles(): void {
    const d = editor.doc;
    for (const v of VIEWS) {
      const layer = panes[v].handles;
      const was = given[v];
      if (roving[v] >= d.anchors.length) roving[v] = 0;
      while (layer.children.length > d.anchors.length) layer.lastElementChild!.remove();
      while (layer.children.length < d.anchors.length) {
        const b = app.doc.createElement('button');
        b.type = 'button';
        b.className = 'handle';
        b.dataset.anchor = String(layer.children.length);
        b.dataset.view = v;
        was[layer.children.length] = undefined;
        layer.appendChild(b);
      }
      was.length = d.anchors.length;
      const pts = screenPositions(v);
      // Only what changed is written (a drag moves one handle per pointer move; panels/dom.ts
      // says why).
      const nodes = layer.children;
      for (let i = 0; i < nodes.length; i++) {
        const b = nodes[i] as HTMLButtonElement;
        const a = d.anchors[i];
        const g = (was[i] ??= { label: undefined, mirror: undefined, x: NaN, y: NaN, states: -1 });
        if (g.states === -1 || g.label !== a.label || g.mirror !== a.mirror) {
          const name = v === 'destination' ? `Anchor ${i + 1}` : `Source point ${i + 1}`;
          setAttr(b, 'aria-label', name);
          setAttr(b, 'title', `${name}${a.label ? ` (${a.label})` : ''}${a.mirror !== undefined ? `, mirrors ${a.mirror + 1}` : ''}`);
          g.label = a.label;
          g.mirror = a.mirror;
        }
        // A transform, not left/top: a handle on its own layer (app.css) moves without
        // layout or paint (moved by left/top, the 148 handles cost the page 2.6 ms a frame
        // of a drag: ~35 % of its main thread).
        const { x, y } = pts[i];
        if (g.x !== x || g.y !== y) {
          setStyle(b, 'transform', `translate(${x}px, ${y}px)`);
          g.x = x;
          g.y = y;
        }
        const selected = editor.selection.has(i);
        const mirrored = a.mirror !== undefined;
        const placing = editor.placing === i;
        const states = (selected ? 1 : 0) | (mirrored ? 2 : 0) | (placing ? 4 : 0) | (i === roving[v] ? 8 : 0);
        if (g.states !== states) {
          b.classList.toggle('selected', selected);
          b.classList.toggle('mirrored', mirrored);
          b.classList.toggle('placing', placing);
          setAttr(b, 'aria-pressed', String(selected));
          setAttr(b, 'tabindex', i === roving[v] ? '0' : '-1');
          g.states = states;
        }
      }
    }
  }

  let overlayQueued = false;
  /** What each pane's overlay was last drawn from: drawn again only when it changes (a drag
   * in one pane leaves the other's as it was). */
  const overlayDrawn: Record<Space, unknown[]> = { source: [], destination: [] };
  function scheduleOverlay(): void {
    if (overlayQueued) return;
    overlayQueued = true;
    requestAnimationFrame(() => {
      overlayQueued = false;
      const poseFrame = session.showing === 'pose' ? session.lastFrame : null;
      for (const v of VIEWS) {
        const { overlay, vp } = panes[v];
        const w = vp.clientWidth;
        const h = vp.clientHeight;
        const d = editor.doc;
        // Everything drawOverlay reads (the destination's poses and folds for its pane only).
        const dest = v === 'destination';
        const inputs = [w, h, window.devicePixelRatio, view.scale, view.panX, view.panY, d.anchors, d.sigma, editor.engineSigmas, session.mesh, dest && d.keyframes, dest && editor.poseKey(d), dest && poseFrame, editor.box, [...editor.selection].join(), JSON.stringify(editor.overlays)];
        if (inputs.length === overlayDrawn[v].length && inputs.every((x, i) => x === overlayDrawn[v][i])) continue;
        overlayDrawn[v] = inputs;
        drawOverlay(overlay, w, h, { editor, view: v, mesh: session.mesh, poseFrame });
      }
    });
  }

  /** The warning under the preview, for frame `f` (the last full one by default). */
  function showWarning(f = session.lastFrame): void {
    const text = f ? warningText(f) : '';
    if (warning.hidden !== (!text || !editor.overlays.folds)) warning.hidden = !text || !editor.overlays.folds;
    setText(warning, text);
  }

  // ------------------------------------------------------------ what the editor and the renderer say

  /** The editor's photo in the panes: the canvases at its size, the source drawn, the view
   * fitted (in the next animation frame). */
  function showPhoto(): void {
    const p = editor.photo;
    for (const c of [source, preview, diff, original]) {
      // (Setting a canvas's size clears it, even to the size it has: the frame on the
      // preview stays when the photo's size does.)
      if (c.width !== p.width || c.height !== p.height) {
        c.width = p.width;
        c.height = p.height;
      }
      setStyle(c, 'width', `${p.width}px`);
      setStyle(c, 'height', `${p.height}px`);
    }
    source.getContext('2d')!.putImageData(new ImageData(p.data, p.width, p.height), 0, 0);
    originalDrawn = false;
    drawOriginal();
    scheduleFit();
  }

  // What the frames shown are labelled with (`Editor.frameKey`): the tests wait on it.
  app.doc.body.dataset.version = editor.frameKey;
  editor.on('change', ({ photoChanged }) => {
    if (photoChanged) showPhoto();
    app.doc.body.dataset.version = editor.frameKey;
    layoutHandles();
    scheduleOverlay();
  });
  for (const type of ['preview', 'revert', 'refused', 'selection', 'mode', 'pose'] as const) {
    editor.on(type, () => {
      if (type === 'pose') app.doc.body.dataset.version = editor.frameKey;
      layoutHandles();
      scheduleOverlay();
    });
  }
  editor.on('view', layoutStage);
  editor.on('box', scheduleOverlay);
  editor.on('overlays', () => {
    diff.hidden = !editor.overlays.diff || editor.overlays.compare;
    original.hidden = !editor.overlays.compare;
    drawOriginal();
    compare.setAttribute('aria-pressed', String(editor.overlays.compare));
    app.doc.body.classList.toggle('anchors-hidden', !editor.overlays.anchors || editor.overlays.compare);
    scheduleOverlay();
    showWarning();
  });
  session.on('mesh', scheduleOverlay);
  session.on('playing', ({ playing }) => app.doc.body.classList.toggle('playing', playing));
  session.on('frame', ({ image, label, kind, result }) => {
    setAttr(preview, 'data-frame', label);
    stats.framesDrawn++;
    // A half-size drag preview is shown at its own resolution and stretched by CSS: no
    // rescaling on the main thread. The canvas returns to full size with the next full frame.
    if (preview.width !== image.width || preview.height !== image.height) {
      preview.width = image.width;
      preview.height = image.height;
    }
    preview.getContext('2d')!.putImageData(image, 0, 0);
    if (kind === 'animation' || !result) return;
    if (kind === 'pose') {
      diff.hidden = !editor.overlays.diff;
      if (editor.overlays.diff) drawDiff(diff, result, editor.photo);
    }
    showWarning(result);
    scheduleOverlay();
    messages.rendered();
  });
  window.addEventListener('resize', fit);
  // Press and hold (mouse, touch or pen) to see the original photo in the preview.
  const hold = (on: boolean) => (e: Event) => {
    e.preventDefault();
    if (editor.overlays.compare !== on) editor.setOverlay('compare', on);
  };
  compare.addEventListener('pointerdown', hold(true));
  for (const type of ['pointerup', 'pointerleave', 'pointercancel'] as const) compare.addEventListener(type, hold(false));
  compare.addEventListener('keydown', (e) => { if (e.key === ' ' || e.key === 'Enter') hold(true)(e); });
  compare.addEventListener('keyup', (e) => { if (e.key === ' ' || e.key === 'Enter') hold(false)(e); });

  app.services.focusAnchor = focusAnchor;
  for (const v of VIEWS) {
    panes[v].handles.addEventListener('focusin', (e) => {
      const h = (e.target as HTMLElement).dataset.anchor;
      if (h !== undefined && Number(h) !== roving[v]) {
        roving[v] = Number(h);
        layoutHandles();
      }
    });
  }
  app.services.zoomBy = zoomBy;
  app.services.fit = fit;
  // The photo at once: the first frame is drawn before the rest of the page is built (main.ts).
  showPhoto();

  // ------------------------------------------------------------ pointer input

  const pointers = new Map<number, ScreenPoint>();
  let pinch: { dist: number; mid: ScreenPoint } | null = null;
  let longPressTimer = 0;
  let wheelTimer = 0;

  const local = (e: PointerEvent | WheelEvent | MouseEvent, vp: HTMLElement): ScreenPoint => {
    const r = vp.getBoundingClientRect();
    return screenPoint(e.clientX - r.left, e.clientY - r.top);
  };

  function hitAt(v: Space, sp: ScreenPoint, target: EventTarget | null) {
    const h = (target as HTMLElement | null)?.closest?.('[data-anchor]') as HTMLElement | null;
    if (h && h.dataset.view === v) return { kind: 'anchor' as const, id: Number(h.dataset.anchor) };
    const n = editor.doc.anchors.length;
    const rings = new Set<number>(editor.overlays.rings ? Array.from({ length: n }, (_, i) => i) : editor.selection);
    const radii = Array.from({ length: n }, (_, i) => editor.sigmaOf(i) * view.scale);
    return hitTest(sp, screenPositions(v), radii, rings);
  }

  function pinchState(): { dist: number; mid: ScreenPoint } {
    const [a, b] = [...pointers.values()];
    return { dist: Math.hypot(a.x - b.x, a.y - b.y), mid: screenPoint((a.x + b.x) / 2, (a.y + b.y) / 2) };
  }

  for (const v of VIEWS) {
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
        editor.applyEffects(editor.tool.cancel());
        clearTimeout(longPressTimer);
        pinch = pinchState();
        return;
      }
      if (pointers.size > 2) return;
      const hit = hitAt(v, sp, e.target);
      if (hit.kind === 'anchor') (panes[v].handles.children[hit.id] as HTMLElement | undefined)?.focus({ preventScroll: true });
      editor.applyEffects(editor.tool.down(v, sp, view.toImage(sp), hit, { shift: e.shiftKey, alt: e.altKey, pan: editor.panHeld || e.button === 1 }, e.pointerType === 'touch'));
      if (editor.tool.longPressArmed) longPressTimer = window.setTimeout(() => editor.applyEffects(editor.tool.longPress()), LONG_PRESS_MS);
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
        editor.viewChanged();
        return;
      }
      editor.applyEffects(editor.tool.move(sp, view.toImage(sp)));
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
      if (e.type === 'pointercancel') editor.applyEffects(editor.tool.cancel());
      else editor.applyEffects(editor.tool.up(sp, view.toImage(sp), () => (editor.box ? inBox(editor.box.from, editor.box.to, screenPositions(v)) : [])));
    };
    vp.addEventListener('pointerup', end);
    vp.addEventListener('pointercancel', end);
    vp.addEventListener('dblclick', (e) => {
      if (v !== 'source' || (e.target as HTMLElement).closest('[data-anchor]')) return;
      editor.applyEffects([{ type: 'add', at: view.toImage(local(e, vp)) }]);
    });
    vp.addEventListener('wheel', (e) => {
      e.preventDefault();
      const sp = local(e, vp);
      const hit = hitAt(v, sp, e.target);
      if (hit.kind === 'anchor' && editor.selection.has(hit.id)) {
        // The wheel over a selected anchor changes its sigma; one undo step when it rests.
        editor.scaleSigma(e.deltaY < 0 ? 1.1 : 1 / 1.1);
        clearTimeout(wheelTimer);
        wheelTimer = window.setTimeout(() => editor.commitLive(), 350);
        return;
      }
      view.zoomAt(Math.exp(-e.deltaY * 0.0015), sp);
      editor.viewChanged();
    }, { passive: false });
  }
}
