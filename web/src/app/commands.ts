// Every command of the app, each written once: its id, label, keys and when it is enabled.
// Buttons are bound from this list (`data-command="id"` in index.html) and one keydown
// dispatcher runs the keys, so a shortcut, a button and its disabled state can never
// disagree. Commands act on the Editor and on the services the panels provide.
import { addKeyframe, duplicateKeyframe, guessMirrors, moveKeyframe, pairMirror, removeKeyframe, unpairMirror, type Space } from '../editor/document.ts';
import { nextInDirection } from '../editor/hit.ts';
import type { ExportKind } from '../worker/protocol.ts';

export type { ExportKind };
import type { Editor } from './editor.ts';

/** What commands may ask of the rest of the app (provided by the panels and the boot). */
export interface Services {
  /** The engine has started and the first project is open. */
  ready(): boolean;
  togglePlay(): void;
  zoomBy(factor: number): void;
  fit(): void;
  newProject(): Promise<void>;
  forget(): Promise<void>;
  exportRecipe(): void;
  embed(): void;
  /** Open the help and bring it into view. */
  help(): void;
  exporting(): boolean;
  runExport(kind: ExportKind): Promise<void>;
  cancelExport(): void;
  findFace(): Promise<void>;
  finding(): boolean;
  /** Cancel a search under way, or the picking of one face of several. */
  cancelFind(): void;
  /** A new photo was opened (a new project): Find face runs if the person wants it to
   * (true if it does). */
  photoOpened(): boolean;
  /** Whether faces are looked for in photos as they open ("Find faces in new photos"). */
  autoFind(): boolean;
  /** Move the keyboard focus to anchor `id`'s handle in one pane. */
  focusAnchor(view: Space, id: number): void;
  combineExpression(): void;
  /** The edited pose, as last rendered, folds the photo over. */
  poseFolds(): boolean;
  /** Scale the edited pose down until it no longer folds (one undo step). */
  fixFolds(): Promise<void>;
  notice(text: string): void;
  /** The Intensity setting (0–1.5), for expressions, the camera and Match a photo. */
  intensity(): number;
  /** Start the camera mode, or end it. */
  useCamera(): Promise<void>;
  cameraOn(): boolean;
  /** The camera drives the photo (the performer's neutral is taken). */
  cameraLive(): boolean;
  recording(): boolean;
  takeNeutral(): void;
  record(): void;
  stopRecording(): Promise<void>;
  /** Ask for a photo whose face's expression becomes a pose. */
  matchPhoto(): void;
}

export interface CommandContext {
  editor: Editor;
  services: Services;
}

/** The key event a command runs for: its target (a focused anchor handle, say) and modifiers. */
export interface Trigger {
  target: EventTarget | null;
  shift: boolean;
  alt: boolean;
}

export interface Command {
  id: string;
  label: string;
  /** "Mod+Z" (Ctrl or ⌘), "Mod+Shift+Z", "Delete", "Space", "ArrowLeft"…; without a Shift
   * part, Shift is free (a command may read it from the trigger). */
  keys?: string[];
  /** Whether the keys also work while typing in a field. */
  inFields?: boolean;
  /** Whether the command can run now (buttons are disabled otherwise). */
  enabled?(ctx: CommandContext, t?: Trigger): boolean;
  run(ctx: CommandContext, t?: Trigger): void | Promise<void>;
  /** Keys held down (Space to pan): `run` on press, `release` on release. */
  release?(ctx: CommandContext): void;
}

/** The anchor handle a key went to, if it went to one. */
export function handleOf(target: EventTarget | null): { id: number; view: Space } | null {
  const el = target as { dataset?: DOMStringMap } | null;
  const id = el?.dataset?.anchor;
  const view = el?.dataset?.view;
  return id !== undefined && (view === 'source' || view === 'destination') ? { id: Number(id), view } : null;
}

const exportable = ({ services: s }: CommandContext) => s.ready() && !s.exporting();

/** The anchors of a pane are one tab stop: an arrow key goes to the next anchor that way;
 * on a selected (picked up) anchor it moves it by 1 px, 10 with Shift. */
function arrow(dx: number, dy: number): Pick<Command, 'keys' | 'enabled' | 'run'> {
  const key = dx < 0 ? 'ArrowLeft' : dx > 0 ? 'ArrowRight' : dy < 0 ? 'ArrowUp' : 'ArrowDown';
  return {
    keys: [key],
    enabled: (_c, t) => !!t && handleOf(t.target) !== null,
    run: ({ editor, services }, t) => {
      const h = handleOf(t?.target ?? null);
      if (!h) return;
      if (editor.selection.has(h.id)) {
        const step = t?.shift ? 10 : 1;
        editor.nudge(h.view, h.id, dx * step, dy * step, !!t?.alt);
        return;
      }
      const next = nextInDirection(editor.positions(h.view), h.id, dx, dy);
      if (next !== null) services.focusAnchor(h.view, next);
    },
  };
}

function endOfGroup(last: boolean): Pick<Command, 'keys' | 'enabled' | 'run'> {
  return {
    keys: [last ? 'End' : 'Home'],
    enabled: (_c, t) => !!t && handleOf(t.target) !== null,
    run: ({ editor, services }, t) => {
      const h = handleOf(t?.target ?? null);
      const n = editor.doc.anchors.length;
      if (h && n) services.focusAnchor(h.view, last ? n - 1 : 0);
    },
  };
}

/** Keyframe actions: each edits the pose being edited and moves the editing to `aim`. */
function keyframeCommand(id: string, label: string, aim: (k: number) => number, edit: (e: Editor, k: number) => ReturnType<typeof addKeyframe>, enabled?: (e: Editor, k: number) => boolean): Command {
  return {
    id,
    label,
    enabled: enabled && (({ editor }) => enabled(editor, editor.poseKey(editor.committed))),
    run: ({ editor }) => {
      const k = editor.poseKey(editor.committed);
      editor.aim(aim(k));
      editor.commit(edit(editor, k));
    },
  };
}

export const COMMANDS: Command[] = [
  { id: 'undo', label: 'Undo', keys: ['Mod+Z'], enabled: ({ editor }) => editor.canUndo, run: ({ editor }) => void editor.undo() },
  { id: 'redo', label: 'Redo', keys: ['Mod+Shift+Z', 'Mod+Y'], enabled: ({ editor }) => editor.canRedo, run: ({ editor }) => void editor.redo() },
  {
    id: 'delete',
    label: 'Delete anchor',
    keys: ['Delete', 'Backspace'],
    enabled: ({ editor }, t) => editor.selection.size > 0 || (!!t && handleOf(t.target) !== null),
    run: ({ editor }, t) => {
      const h = handleOf(t?.target ?? null);
      editor.deleteAnchors(h && !editor.selection.has(h.id) ? [h.id] : [...editor.selection]);
    },
  },
  {
    id: 'escape',
    label: 'Cancel',
    keys: ['Escape'],
    inFields: true,
    run: ({ editor }, t) => {
      editor.cancel();
      // On a picked-up anchor: put it down (arrow keys go between anchors again).
      if (t && handleOf(t.target)) editor.select([]);
    },
  },
  {
    id: 'pan',
    label: 'Pan (hold)',
    keys: ['Space'],
    // On an anchor handle Space selects it (as a button press would); elsewhere it pans.
    enabled: (_c, t) => !t || (t.target as { tagName?: string } | null)?.tagName !== 'BUTTON',
    run: ({ editor }) => {
      editor.panHeld = true;
    },
    release: ({ editor }) => {
      editor.panHeld = false;
    },
  },
  {
    // Picks the anchor up (selects it: arrow keys move it) or puts it down.
    id: 'select-handle',
    label: 'Pick up or put down this anchor',
    keys: ['Enter', 'Space'],
    enabled: (_c, t) => !!t && handleOf(t.target) !== null,
    run: ({ editor }, t) => {
      const h = handleOf(t?.target ?? null);
      if (h) editor.select(editor.selection.has(h.id) && editor.selection.size === 1 ? [] : [h.id]);
    },
  },
  { id: 'arrow-left', label: 'Left', ...arrow(-1, 0) },
  { id: 'arrow-right', label: 'Right', ...arrow(1, 0) },
  { id: 'arrow-up', label: 'Up', ...arrow(0, -1) },
  { id: 'arrow-down', label: 'Down', ...arrow(0, 1) },
  { id: 'first-anchor', label: 'First anchor', ...endOfGroup(false) },
  { id: 'last-anchor', label: 'Last anchor', ...endOfGroup(true) },
  { id: 'new', label: 'New', run: ({ services }) => services.newProject() },
  { id: 'forget', label: 'Forget this project', run: ({ services }) => services.forget() },
  { id: 'export-recipe', label: 'Export recipe', run: ({ services }) => services.exportRecipe() },
  { id: 'embed', label: 'Embed', run: ({ services }) => services.embed() },
  { id: 'help', label: 'Help', keys: ['?'], run: ({ services }) => services.help() },
  { id: 'play', label: 'Play', enabled: ({ services }) => services.ready(), run: ({ services }) => services.togglePlay() },
  { id: 'toggle-anchors', label: 'Anchors', keys: ['A'], run: ({ editor }) => editor.setOverlay('anchors', !editor.overlays.anchors) },
  {
    id: 'compare',
    label: 'Hold to compare',
    keys: ['C'],
    run: ({ editor }) => editor.setOverlay('compare', true),
    release: ({ editor }) => editor.setOverlay('compare', false),
  },
  { id: 'zoom-in', label: 'Zoom in', run: ({ services }) => services.zoomBy(1.25) },
  { id: 'zoom-out', label: 'Zoom out', run: ({ services }) => services.zoomBy(0.8) },
  { id: 'fit', label: 'Fit', run: ({ services }) => services.fit() },
  {
    id: 'add-mode',
    label: 'Add anchors',
    run: ({ editor }) => editor.setAddMode(!editor.addMode),
  },
  {
    id: 'pair',
    label: 'Pair as mirror',
    enabled: ({ editor }) => {
      const sel = [...editor.selection];
      return sel.length === 2 || (sel.length === 1 && editor.doc.anchors[sel[0]]?.mirror !== undefined);
    },
    run: ({ editor }) => {
      const sel = [...editor.selection];
      if (sel.length === 2) editor.commit(pairMirror(editor.committed, sel[0], sel[1]));
      else if (sel.length === 1) editor.commit(unpairMirror(editor.committed, sel));
    },
  },
  {
    id: 'guess-mirrors',
    label: 'Guess mirror pairs',
    run: ({ editor, services }) => {
      const d = guessMirrors(editor.committed);
      const pairs = d.anchors.filter((a) => a.mirror !== undefined).length / 2;
      editor.commit(d);
      services.notice(`Paired ${pairs} anchors as mirror partners (blue). Hold Alt while dragging to move one alone.`);
    },
  },
  keyframeCommand('kf-add', 'Add pose', (k) => k + 1, (e, k) => addKeyframe(e.committed, k)),
  keyframeCommand('kf-dup', 'Duplicate pose', (k) => k + 1, (e, k) => duplicateKeyframe(e.committed, k)),
  keyframeCommand('kf-remove', 'Remove pose', (k) => Math.max(0, k - 1), (e, k) => removeKeyframe(e.committed, k), (e) => e.committed.keyframes.length > 1),
  keyframeCommand('kf-earlier', 'Move earlier', (k) => k - 1, (e, k) => moveKeyframe(e.committed, k, -1), (_e, k) => k > 0),
  keyframeCommand('kf-later', 'Move later', (k) => k + 1, (e, k) => moveKeyframe(e.committed, k, 1), (e, k) => k < e.committed.keyframes.length - 1),
  { id: 'export-gif', label: 'Download GIF', enabled: exportable, run: ({ services }) => services.runExport('gif') },
  { id: 'export-mp4', label: 'Download MP4', enabled: exportable, run: ({ services }) => services.runExport('mp4') },
  { id: 'export-webm', label: 'Download WebM', enabled: exportable, run: ({ services }) => services.runExport('webm') },
  { id: 'export-frames', label: 'Download PNG frames', enabled: exportable, run: ({ services }) => services.runExport('frames') },
  { id: 'export-sprite', label: 'Download sprite sheet', enabled: exportable, run: ({ services }) => services.runExport('sprite') },
  { id: 'export-cancel', label: 'Cancel', run: ({ services }) => services.cancelExport() },
  { id: 'find-face', label: 'Find face', enabled: ({ services }) => !services.finding(), run: ({ services }) => services.findFace() },
  { id: 'find-cancel', label: 'Cancel', enabled: ({ editor, services }) => services.finding() || editor.faces.length > 0, run: ({ services }) => services.cancelFind() },
  { id: 'fix-folds', label: 'Fix folds', enabled: ({ services }) => services.ready() && services.poseFolds(), run: ({ services }) => services.fixFolds() },
  { id: 'use-camera', label: 'Use camera', enabled: ({ services }) => services.ready() && !services.exporting(), run: ({ services }) => services.useCamera() },
  { id: 'take-neutral', label: 'Take neutral', enabled: ({ services }) => services.cameraOn(), run: ({ services }) => services.takeNeutral() },
  { id: 'record', label: 'Record', enabled: ({ services }) => services.cameraLive() && !services.recording(), run: ({ services }) => services.record() },
  { id: 'record-stop', label: 'Stop', enabled: ({ services }) => services.recording(), run: ({ services }) => services.stopRecording() },
  { id: 'match-photo', label: 'Match a photo…', enabled: ({ services }) => services.ready() && !services.finding(), run: ({ services }) => services.matchPhoto() },
  { id: 'combine-expression', label: 'Combine another', enabled: ({ editor }) => !!editor.currentExpression()?.mix.at(-1)?.expression, run: ({ services }) => services.combineExpression() },
];

interface Combo {
  mod: boolean;
  shift?: boolean;
  key: string;
}

function parseCombo(combo: string): Combo {
  const parts = combo.split('+');
  const key = parts.pop()!;
  return { mod: parts.includes('Mod'), shift: parts.includes('Shift') ? true : parts.includes('Mod') ? false : undefined, key: key.toLowerCase() };
}

/** The key's name as combos spell it, lower case ("z", "space", "arrowleft"). */
function keyName(key: string): string {
  return key === ' ' ? 'space' : key.toLowerCase();
}

/** Whether a keyboard event is this combo. */
export function matches(e: { key: string; ctrlKey: boolean; metaKey: boolean; shiftKey: boolean }, combo: string): boolean {
  const c = parseCombo(combo);
  if (keyName(e.key) !== c.key) return false;
  if ((e.ctrlKey || e.metaKey) !== c.mod) return false;
  return c.shift === undefined || c.shift === e.shiftKey;
}

/** Inputs that take no typed text: shortcuts work while one has focus. */
const NOT_TYPED = new Set(['checkbox', 'radio', 'button', 'submit', 'reset', 'file', 'color']);

const typing = (t: EventTarget | null) => {
  const el = t as { tagName?: string; type?: string } | null;
  const tag = el?.tagName;
  return (tag === 'INPUT' && !NOT_TYPED.has(el?.type ?? '')) || tag === 'SELECT' || tag === 'TEXTAREA';
};

type KeyEvent = { key: string; ctrlKey: boolean; metaKey: boolean; shiftKey: boolean; altKey: boolean; target: EventTarget | null; preventDefault(): void };

/** The registry: commands by id, buttons bound to them, and the key dispatcher. */
export class Commands {
  private readonly byId = new Map<string, Command>();
  private readonly bound: { el: HTMLButtonElement; cmd: Command }[] = [];
  private readonly held = new Map<string, Command>();

  constructor(readonly ctx: CommandContext, list: Command[] = COMMANDS) {
    for (const c of list) this.byId.set(c.id, c);
  }

  get(id: string): Command {
    const c = this.byId.get(id);
    if (!c) throw new Error(`no command "${id}"`);
    return c;
  }

  isEnabled(id: string, t?: Trigger): boolean {
    const c = this.get(id);
    return c.enabled ? c.enabled(this.ctx, t) : true;
  }

  /** Run a command if it is enabled; resolves when it is done. */
  async run(id: string, t?: Trigger): Promise<boolean> {
    if (!this.isEnabled(id, t)) return false;
    await this.get(id).run(this.ctx, t);
    return true;
  }

  /** The command a key event runs, if any: the first enabled one whose keys match. */
  commandFor(e: KeyEvent): Command | null {
    const t: Trigger = { target: e.target, shift: e.shiftKey, alt: e.altKey };
    for (const c of this.byId.values()) {
      if (!c.keys?.some((k) => matches(e, k))) continue;
      if (typing(e.target) && !c.inFields) continue;
      if (c.enabled && !c.enabled(this.ctx, t)) continue;
      return c;
    }
    return null;
  }

  /** The one keydown handler: runs the matching command and keeps the key from doing more. */
  keydown(e: KeyEvent): boolean {
    const c = this.commandFor(e);
    if (!c) return false;
    e.preventDefault();
    if (c.release) this.held.set(keyName(e.key), c);
    void Promise.resolve(c.run(this.ctx, { target: e.target, shift: e.shiftKey, alt: e.altKey })).finally(() => this.refresh());
    return true;
  }

  keyup(e: { key: string }): void {
    const c = this.held.get(keyName(e.key));
    if (!c) return;
    this.held.delete(keyName(e.key));
    c.release?.(this.ctx);
  }

  /** Bind every `[data-command]` button under `root` to its command. */
  bindButtons(root: ParentNode): void {
    for (const el of root.querySelectorAll<HTMLButtonElement>('button[data-command]')) {
      const cmd = this.get(el.dataset.command!);
      this.bound.push({ el, cmd });
      // The shortcut, for assistive technology, from the same list the dispatcher reads.
      if (cmd.keys && !el.hasAttribute('aria-keyshortcuts')) el.setAttribute('aria-keyshortcuts', cmd.keys.map((k) => k.replace('Mod', 'Control')).join(' '));
      el.addEventListener('click', () => void this.run(cmd.id).finally(() => this.refresh()));
    }
    this.refresh();
  }

  /** Listen for keys on `target` (the document). */
  bindKeys(target: { addEventListener(type: 'keydown' | 'keyup', fn: (e: KeyboardEvent) => void): void }): void {
    target.addEventListener('keydown', (e) => this.keydown(e));
    target.addEventListener('keyup', (e) => this.keyup(e));
  }

  /** Bring every bound button's disabled state up to date. */
  refresh(): void {
    // Only what changed (a drag refreshes on every move; see panels/dom.ts).
    for (const { el, cmd } of this.bound) {
      const off = cmd.enabled ? !cmd.enabled(this.ctx) : false;
      if (el.disabled !== off) el.disabled = off;
    }
  }
}
