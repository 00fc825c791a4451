// The Editor: the one owner of the app's state, free of the DOM (tests drive it in Node).
// (About 440 lines, on purpose: it is the one place the app's state changes, and each change
// says what it changed; the document's edits, the tool and the history are files of their own.)
// It holds the undo history of projects (recipe document + photo), the live document
// during a drag, the selection, the active pose, the pointer tool, the view transform, the
// faces offered for picking and the expression being shaped, and says what changed through
// events. Panels listen to it and call its methods (through commands); it never touches
// an element, the worker or storage.
import { addAnchor, deleteAnchors, moveAnchors, positionsOf, setSigma, sources, type Pair, type RecipeDoc, type Space } from '../editor/document.ts';
import { History } from '../editor/history.ts';
import { keepApart } from '../editor/spacing.ts';
import { Tool, type Effect } from '../editor/tool.ts';
import type { DetectedFace } from '../face/detect.ts';
import { shapeExpression, type ExpressionSession } from '../face/shaping.ts';
import { ViewTransform, type ScreenPoint } from '../render/view.ts';
import { Emitter } from './emitter.ts';

export type { ExpressionSession };

export interface Photo {
  name: string;
  width: number;
  height: number;
  data: Uint8ClampedArray<ArrayBuffer>;
  /** The photo as a lossless PNG, made once when first needed (autosave, embed). */
  png?: Promise<Blob>;
  animated?: boolean;
  transparent?: boolean;
  /** The file it was decoded from, while this page has it (another working size re-decodes it). */
  file?: Blob;
}

export interface Project {
  doc: RecipeDoc;
  photo: Photo;
  /** A morph's second photo (the document's `morph` section holds its anchors). */
  photo2?: Photo;
}

/** What the overlays show (the view options a person toggles). */
export interface Overlays {
  mesh: boolean;
  rings: boolean;
  diff: boolean;
  folds: boolean;
  /** The anchors (handles, rings, mesh) drawn at all. */
  anchors: boolean;
  /** The original photo in the preview, while held. */
  compare: boolean;
}

export interface EditorEvents {
  /** A committed change (one undo step, an undo, a redo, a new project). */
  change: { photoChanged: boolean; via: 'start' | 'commit' | 'open' | 'reset' | 'undo' | 'redo' };
  /** The live document changed (a drag, a slider); `doc` is not committed yet. */
  preview: { doc: RecipeDoc };
  /** The live document was dropped (Escape) without a commit. */
  revert: Record<string, never>;
  /** An edit the core's validator refused: nothing changed. */
  refused: { error: unknown };
  selection: Record<string, never>;
  /** Another pose is being edited. */
  pose: Record<string, never>;
  /** Add mode or "click where it should go" changed. */
  mode: Record<string, never>;
  /** Zoom or pan. */
  view: Record<string, never>;
  /** The selection box being dragged. */
  box: Record<string, never>;
  overlays: Record<string, never>;
  faces: Record<string, never>;
  expression: Record<string, never>;
  /** The morph's mix for the still preview changed (`mix`). */
  mix: Record<string, never>;
}

/** Validates a document the way the core does (throws with a code if it would refuse it). */
export type Validate = (doc: RecipeDoc) => void;

export class Editor {
  private history: History<Project>;
  private readonly events = new Emitter<EditorEvents>();
  /** The document during a drag (shown, not committed). */
  live: RecipeDoc | null = null;
  selection: ReadonlySet<number> = new Set();
  /** The keyframe whose pose the preview edits (the first expression pose by default). */
  private activeKey = 1;
  addMode = false;
  /** Space held: a drag pans instead of selecting. */
  panHeld = false;
  placing: number | null = null;
  /** Committed changes since the last New, export or open (what "New" asks about). */
  dirty = false;
  /** Bumped on every committed change; the preview says which version it shows. */
  version = 0;
  readonly view = new ViewTransform();
  readonly overlays: Overlays = { mesh: false, rings: false, diff: false, folds: true, anchors: true, compare: false };
  box: { view: Space; from: ScreenPoint; to: ScreenPoint } | null = null;
  /** Faces offered for picking (several found), in image pixels. */
  faces: DetectedFace[] = [];
  expression: ExpressionSession | null = null;
  /** Effective sigmas of the anchors as the engine last reported them (rings, hit tests). */
  engineSigmas: ArrayLike<number> = [];
  /** The frame's pins as the engine placed them, for the mesh the engine last reported (the
   * mesh overlay; moved anchors keep their distance from them). */
  enginePins: Pair[] = [];
  readonly tool: Tool;

  constructor(start: Project, private readonly validate: Validate) {
    this.history = new History(start);
    this.tool = new Tool({
      positions: (v) => (v === 'source' ? sources(this.doc) : positionsOf(this.doc, this.poseKey())),
      selection: () => this.selection,
      mirrorOf: (id) => this.doc.anchors[id]?.mirror,
      addMode: () => this.addMode,
    });
  }

  // ------------------------------------------------------------ events

  on<K extends keyof EditorEvents>(type: K, fn: (detail: EditorEvents[K]) => void): () => void {
    return this.events.on(type, fn);
  }

  private emit<K extends keyof EditorEvents>(type: K, detail: EditorEvents[K]): void {
    this.events.emit(type, detail);
  }

  // ------------------------------------------------------------ reading

  get project(): Project {
    return this.history.current;
  }
  /** The committed document. */
  get committed(): RecipeDoc {
    return this.history.current.doc;
  }
  /** What is shown: the live document during a drag, else the committed one. */
  get doc(): RecipeDoc {
    return this.live ?? this.history.current.doc;
  }
  get photo(): Photo {
    return this.history.current.photo;
  }
  /** A morph's second photo, if there is one. */
  get photo2(): Photo | undefined {
    return this.history.current.photo2;
  }
  get canUndo(): boolean {
    return this.history.canUndo;
  }
  get canRedo(): boolean {
    return this.history.canRedo;
  }

  /** What a frame of the edited pose is drawn from: the document's version and the keyframe
   * being edited (selecting another keyframe edits nothing, yet shows another frame). Frames
   * are labelled with it, so a frame asked for before a change never passes for one after. */
  get frameKey(): string {
    return `${this.version}.${this.poseKey()}`;
  }

  /** The keyframe being edited, within the document's keyframes. */
  poseKey(d: RecipeDoc = this.doc): number {
    return Math.max(0, Math.min(d.keyframes.length - 1, this.activeKey));
  }

  /** Positions of every anchor in one pane: the sources, or the edited pose. */
  positions(view: Space, d: RecipeDoc = this.doc): Pair[] {
    return view === 'source' ? sources(d) : positionsOf(d, this.poseKey(d));
  }

  /** An anchor's sigma: its own, else what the engine uses. */
  sigmaOf(i: number): number {
    return this.doc.anchors[i]?.sigma ?? this.engineSigmas[i] ?? 0;
  }

  // ------------------------------------------------------------ committing

  /** Commit a new state (one undo step). A state the core's validator refuses (two anchors
   * dropped on one spot, say) is not committed: `refused` says why and nothing changes.
   * Returns whether it was committed. */
  commit(next: Project | RecipeDoc): boolean {
    const p: Project = 'doc' in next ? next : { doc: next, photo: this.photo, ...(this.photo2 && next.morph ? { photo2: this.photo2 } : {}) };
    try {
      this.validate(p.doc);
    } catch (error) {
      this.live = null;
      this.emit('refused', { error });
      return false;
    }
    const photoChanged = p.photo !== this.photo || p.photo2 !== this.photo2;
    this.live = null;
    this.history.push(p);
    this.dirty = true;
    this.changed(photoChanged, 'commit');
    return true;
  }

  /** Take a new photo with its document without the validator: the document was made for
   * it (empty, or checked by the caller). One undo step. */
  open(p: Project): void {
    this.live = null;
    this.history.push(p);
    this.dirty = true;
    this.changed(true, 'open');
  }

  /** Announce the project the editor opened with, so everyone shows it. */
  start(): void {
    this.changed(true, 'start');
  }

  /** Start over from `p` (after Forget): no undo back past it. */
  reset(p: Project): void {
    this.history.reset(p);
    this.live = null;
    this.dirty = false;
    this.changed(true, 'reset');
  }

  private changed(photoChanged: boolean, via: EditorEvents['change']['via']): void {
    this.version++;
    this.selection = new Set([...this.selection].filter((i) => i < this.doc.anchors.length));
    this.emit('change', { photoChanged, via });
  }

  undo(): boolean {
    const before = [this.photo, this.photo2] as const;
    if (!this.history.undo()) return false;
    this.afterHistoryStep(before, 'undo');
    return true;
  }

  redo(): boolean {
    const before = [this.photo, this.photo2] as const;
    if (!this.history.redo()) return false;
    this.afterHistoryStep(before, 'redo');
    return true;
  }

  private afterHistoryStep(before: readonly [Photo, Photo | undefined], via: 'undo' | 'redo'): void {
    this.tool.cancel();
    this.placing = null;
    this.live = null;
    this.changed(this.photo !== before[0] || this.photo2 !== before[1], via);
  }

  /** The morph's time for the still preview (0: the first photo, 1: the second). */
  mix = 0.5;

  setMix(t: number): void {
    const v = Math.min(1, Math.max(0, t));
    if (v === this.mix) return;
    this.mix = v;
    this.emit('mix', {});
  }

  /** Show `doc` without committing it (a drag in progress). */
  preview(doc: RecipeDoc): void {
    this.live = doc;
    this.emit('preview', { doc });
  }

  /** Drop the live document and any pointer gesture (Escape). */
  cancel(): void {
    this.applyEffects(this.tool.cancel());
    this.placing = null;
    this.live = null;
    if (this.faces.length) this.setFaces([]);
    this.emit('revert', {});
    this.emit('mode', {});
  }

  // ------------------------------------------------------------ selection, modes, pose

  select(ids: Iterable<number>): void {
    const n = this.doc.anchors.length;
    this.selection = new Set([...ids].filter((i) => i >= 0 && i < n));
    this.emit('selection', {});
  }

  setAddMode(on: boolean): void {
    this.addMode = on;
    this.emit('mode', {});
  }

  /** Edit pose `k`. */
  setActivePose(k: number): void {
    this.activeKey = k;
    this.emit('pose', {});
  }

  /** The pose `k` becomes the edited one without an event of its own (a commit follows). */
  aim(k: number): void {
    this.activeKey = k;
  }

  setOverlay(name: keyof Overlays, on: boolean): void {
    this.overlays[name] = on;
    this.emit('overlays', {});
  }

  setFaces(faces: DetectedFace[]): void {
    this.faces = faces;
    this.emit('faces', {});
  }

  viewChanged(): void {
    this.emit('view', {});
  }

  // ------------------------------------------------------------ edits

  deleteAnchors(ids: Iterable<number>): void {
    const list = [...ids];
    if (!list.length) return;
    if (this.commit(deleteAnchors(this.committed, list))) this.select([]);
  }

  /** Nudge anchor `id` by (dx, dy) in one pane; its mirror partner moves mirrored unless `alone`. */
  nudge(view: Space, id: number, dx: number, dy: number, alone: boolean): void {
    const d = this.committed;
    const pos = this.positions(view, d);
    if (!pos[id]) return;
    const moves = new Map<number, Pair>([[id, [pos[id][0] + dx, pos[id][1] + dy]]]);
    const m = d.anchors[id].mirror;
    if (m !== undefined && !alone) moves.set(m, [pos[m][0] - dx, pos[m][1] + dy]);
    this.moveTo(view, moves);
  }

  /** Move anchors of `view` to `moves` in one undo step, kept on the photo and apart (as a
   * drag puts them); false if the engine refused it. */
  moveTo(view: Space, moves: Map<number, Pair>): boolean {
    return this.commit(this.moved(view, moves));
  }

  /** The committed document with `moves` made in `view`: the anchors kept on the photo and
   * apart (editor/spacing.ts). */
  private moved(view: Space, moves: Map<number, Pair>): RecipeDoc {
    const d = this.committed;
    const { width: w, height: h } = this.photo;
    for (const [id, [x, y]] of moves) moves.set(id, [Math.min(w - 1, Math.max(0, x)), Math.min(h - 1, Math.max(0, y))]);
    return moveAnchors(d, view, keepApart(moves, this.positions(view, d), this.enginePins, w, h), this.poseKey(d));
  }

  /** Change the sigma of the selected anchors by `factor`, live (commit with `commitLive`). */
  scaleSigma(factor: number): void {
    let d = this.live ?? this.committed;
    for (const i of this.selection) d = setSigma(d, [i], Math.max(0.5, Math.round(this.sigmaOf(i) * factor * 10) / 10));
    this.preview(d);
  }

  /** Commit the live document, if there is one. */
  commitLive(): void {
    if (this.live) this.commit(this.live);
  }

  /** Apply what the pointer tool decided. */
  applyEffects(effects: Effect[]): void {
    for (const e of effects) {
      switch (e.type) {
        case 'select': {
          const next = e.mode === 'replace' ? new Set(e.ids) : new Set(this.selection);
          if (e.mode === 'toggle') for (const i of e.ids) next.has(i) ? next.delete(i) : next.add(i);
          if (e.mode === 'add') for (const i of e.ids) next.add(i);
          this.select(next);
          break;
        }
        case 'move': {
          const next = this.moved(e.view, e.moves);
          if (e.final) this.commit(next);
          else this.preview(next);
          break;
        }
        case 'sigma': {
          const next = setSigma(this.committed, [e.id], Math.round(e.sigma * 10) / 10);
          if (e.final) this.commit(next);
          else this.preview(next);
          break;
        }
        case 'add': {
          const d = addAnchor(this.committed, e.at.x, e.at.y);
          if (this.commit(d)) this.select([d.anchors.length - 1]);
          break;
        }
        case 'box':
          this.box = e.to ? { view: e.view, from: e.from, to: e.to } : null;
          this.emit('box', {});
          break;
        case 'pan':
          this.view.pan(e.dx, e.dy);
          this.viewChanged();
          break;
        case 'placing':
          this.placing = e.id;
          this.emit('mode', {});
          break;
      }
    }
  }

  // ------------------------------------------------------------ expressions

  /** The expression session for the edited pose, if it still applies (same pose, same anchors). */
  currentExpression(d: RecipeDoc = this.committed): ExpressionSession | null {
    const s = this.expression;
    return s && s.key === this.poseKey(d) && s.applied.length === d.anchors.length && d.keyframes.length > s.key ? s : null;
  }

  /** Forget the expression session (another pose, or new anchors). */
  dropExpression(): void {
    this.expression = null;
  }

  /**
   * Apply `chosen` at `intensity` (0…1.5) to the edited pose (face/shaping.ts says how).
   * `final` false previews without an undo step (a slider moving). Throws if the presets
   * cannot be applied.
   */
  applyExpression(chosen: string, intensity: number, final: boolean): void {
    const step = shapeExpression(this.committed, this.poseKey(this.committed), this.currentExpression(), chosen, intensity);
    if (!step) return;
    this.activeKey = step.session.key;
    if (!final) {
      this.preview(step.doc);
      return;
    }
    this.expression = step.session;
    if (!this.commit(step.doc)) this.expression = null;
    this.emit('expression', {});
  }

  /** Keep the mix so far and start a new entry: the next choice adds to it. */
  combineExpression(): boolean {
    const s = this.currentExpression();
    if (!s) return false;
    this.expression = { ...s, mix: [...s.mix, { expression: '', intensity: 1 }] };
    this.emit('expression', {});
    return true;
  }
}
