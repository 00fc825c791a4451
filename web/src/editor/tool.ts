// The pointer tool as an explicit state machine (idle → pressing → dragging, …), free of
// the DOM so it can be tested without a browser. Inputs are pointer events already
// converted to both coordinate systems; outputs are effects the editor applies.
import type { ImagePoint, ScreenPoint } from '../render/view.ts';
import type { Hit } from './hit.ts';
import type { Pair, Space } from './document.ts';

export type View = Space; // 'source' pane shows sources, 'destination' pane shows the pose

export interface Modifiers {
  shift?: boolean;
  /** Move one anchor alone, ignoring its mirror partner. */
  alt?: boolean;
  /** Pan instead of select (Space held, or the middle button). */
  pan?: boolean;
}

export interface ToolContext {
  positions(view: View): readonly Pair[];
  selection(): ReadonlySet<number>;
  mirrorOf(id: number): number | undefined;
  addMode(): boolean;
}

export type Effect =
  | { type: 'select'; ids: number[]; mode: 'replace' | 'toggle' | 'add' }
  | { type: 'move'; view: View; moves: Map<number, Pair>; final: boolean }
  | { type: 'sigma'; id: number; sigma: number; final: boolean }
  | { type: 'add'; at: ImagePoint }
  | { type: 'box'; view: View; from: ScreenPoint; to: ScreenPoint | null }
  | { type: 'pan'; dx: number; dy: number }
  | { type: 'placing'; view: View; id: number | null };

type State =
  | { kind: 'idle' }
  | { kind: 'pressing'; view: View; id: number; start: ScreenPoint; startImg: ImagePoint; mods: Modifiers }
  | { kind: 'dragging'; view: View; ids: number[]; startImg: ImagePoint; origin: Map<number, Pair>; alone: boolean }
  | { kind: 'ring'; view: View; id: number }
  | { kind: 'empty'; view: View; start: ScreenPoint; startImg: ImagePoint; mods: Modifiers; touch: boolean }
  | { kind: 'boxing'; view: View; start: ScreenPoint; mods: Modifiers }
  | { kind: 'panning'; last: ScreenPoint }
  | { kind: 'placing'; view: View; id: number };

/** Pointer travel (screen px) below which a press is a click. */
export const DRAG_THRESHOLD = 4;
export const LONG_PRESS_MS = 550;

export class Tool {
  private state: State = { kind: 'idle' };
  /** Set by `down`; the editor arms a timer and calls `longPress()` if it fires. */
  longPressArmed = false;

  constructor(private readonly ctx: ToolContext) {}

  get kind(): State['kind'] {
    return this.state.kind;
  }

  /** The anchor awaiting a click on its new place, if any. */
  get placingId(): number | null {
    return this.state.kind === 'placing' ? this.state.id : null;
  }

  down(view: View, screen: ScreenPoint, img: ImagePoint, hit: Hit, mods: Modifiers = {}, touch = false): Effect[] {
    this.longPressArmed = false;
    if (mods.pan) {
      this.state = { kind: 'panning', last: screen };
      return [];
    }
    if (this.state.kind === 'placing') {
      const { id, view: pv } = this.state;
      if (hit.kind === 'anchor' && hit.id !== id) {
        // Another anchor: switch to it as usual.
        this.state = { kind: 'idle' };
      } else if (hit.kind === 'anchor') {
        this.state = { kind: 'idle' };
        return [{ type: 'placing', view: pv, id: null }];
      } else if (pv === view) {
        this.state = { kind: 'idle' };
        return [
          { type: 'move', view, moves: this.withMirrors(view, new Map([[id, [img.x, img.y] as Pair]]), mods.alt ?? false, [id]), final: true },
          { type: 'placing', view, id: null },
        ];
      }
    }
    if (hit.kind === 'anchor') {
      this.state = { kind: 'pressing', view, id: hit.id, start: screen, startImg: img, mods };
      return [];
    }
    if (hit.kind === 'ring') {
      this.state = { kind: 'ring', view, id: hit.id };
      return [];
    }
    this.state = { kind: 'empty', view, start: screen, startImg: img, mods, touch };
    this.longPressArmed = touch && view === 'source';
    return [];
  }

  move(screen: ScreenPoint, img: ImagePoint): Effect[] {
    const s = this.state;
    switch (s.kind) {
      case 'panning': {
        const dx = screen.x - s.last.x;
        const dy = screen.y - s.last.y;
        s.last = screen;
        return [{ type: 'pan', dx, dy }];
      }
      case 'pressing': {
        if (dist(screen, s.start) < DRAG_THRESHOLD) return [];
        const sel = this.ctx.selection();
        const ids = sel.has(s.id) ? [...sel] : [s.id];
        const pos = this.ctx.positions(s.view);
        const origin = new Map<number, Pair>();
        const alone = s.mods.alt ?? false;
        const all = new Set(ids);
        if (!alone) for (const id of ids) { const m = this.ctx.mirrorOf(id); if (m !== undefined) all.add(m); }
        for (const id of all) origin.set(id, [pos[id][0], pos[id][1]]);
        this.state = { kind: 'dragging', view: s.view, ids, startImg: s.startImg, origin, alone };
        const effects: Effect[] = sel.has(s.id) ? [] : [{ type: 'select', ids: [s.id], mode: 'replace' }];
        return [...effects, ...this.move(screen, img)];
      }
      case 'dragging':
        return [{ type: 'move', view: s.view, moves: this.dragMoves(s, img), final: false }];
      case 'ring':
        return [{ type: 'sigma', id: s.id, sigma: this.sigmaAt(s.view, s.id, img), final: false }];
      case 'empty':
        if (dist(screen, s.start) < DRAG_THRESHOLD) return [];
        this.longPressArmed = false;
        this.state = { kind: 'boxing', view: s.view, start: s.start, mods: s.mods };
        return [{ type: 'box', view: s.view, from: s.start, to: screen }];
      case 'boxing':
        return [{ type: 'box', view: s.view, from: s.start, to: screen }];
      default:
        return [];
    }
  }

  /** `boxIds` lists anchors inside the box (the editor's hit test) when a box ends. */
  up(screen: ScreenPoint, img: ImagePoint, boxIds: () => number[] = () => []): Effect[] {
    const s = this.state;
    this.longPressArmed = false;
    this.state = { kind: 'idle' };
    switch (s.kind) {
      case 'pressing':
        if (s.mods.shift) return [{ type: 'select', ids: [s.id], mode: 'toggle' }];
        // A click on an anchor selects it and waits for a click on its new place.
        this.state = { kind: 'placing', view: s.view, id: s.id };
        return [{ type: 'select', ids: [s.id], mode: 'replace' }, { type: 'placing', view: s.view, id: s.id }];
      case 'dragging':
        return [{ type: 'move', view: s.view, moves: this.dragMoves(s, img), final: true }];
      case 'ring':
        return [{ type: 'sigma', id: s.id, sigma: this.sigmaAt(s.view, s.id, img), final: true }];
      case 'boxing':
        return [
          { type: 'box', view: s.view, from: s.start, to: null },
          { type: 'select', ids: boxIds(), mode: s.mods.shift ? 'add' : 'replace' },
        ];
      case 'empty':
        if (s.view === 'source' && this.ctx.addMode()) return [{ type: 'add', at: s.startImg }];
        return s.mods.shift ? [] : [{ type: 'select', ids: [], mode: 'replace' }];
      default:
        return [];
    }
  }

  /** The long-press timer fired: on touch, a still press on the source adds an anchor. */
  longPress(): Effect[] {
    const s = this.state;
    if (!this.longPressArmed || s.kind !== 'empty') return [];
    this.longPressArmed = false;
    this.state = { kind: 'idle' };
    return [{ type: 'add', at: s.startImg }];
  }

  /** Escape: abandon what is in progress; a drag snaps back. */
  cancel(): Effect[] {
    const s = this.state;
    this.state = { kind: 'idle' };
    this.longPressArmed = false;
    if (s.kind === 'dragging') return [{ type: 'move', view: s.view, moves: s.origin, final: false }];
    if (s.kind === 'boxing') return [{ type: 'box', view: s.view, from: s.start, to: null }];
    if (s.kind === 'placing') return [{ type: 'placing', view: s.view, id: null }];
    return [];
  }

  private dragMoves(s: Extract<State, { kind: 'dragging' }>, img: ImagePoint): Map<number, Pair> {
    const dx = img.x - s.startImg.x;
    const dy = img.y - s.startImg.y;
    const moves = new Map<number, Pair>();
    for (const id of s.ids) {
      const o = s.origin.get(id)!;
      moves.set(id, [o[0] + dx, o[1] + dy]);
    }
    if (!s.alone) {
      for (const id of s.ids) {
        const m = this.ctx.mirrorOf(id);
        if (m === undefined || moves.has(m)) continue;
        const o = s.origin.get(m)!;
        moves.set(m, [o[0] - dx, o[1] + dy]);
      }
    }
    return moves;
  }

  private withMirrors(view: View, moves: Map<number, Pair>, alone: boolean, ids: number[]): Map<number, Pair> {
    if (alone) return moves;
    const pos = this.ctx.positions(view);
    for (const id of ids) {
      const m = this.ctx.mirrorOf(id);
      if (m === undefined || moves.has(m)) continue;
      const [nx, ny] = moves.get(id)!;
      const dx = nx - pos[id][0];
      const dy = ny - pos[id][1];
      moves.set(m, [pos[m][0] - dx, pos[m][1] + dy]);
    }
    return moves;
  }

  private sigmaAt(view: View, id: number, img: ImagePoint): number {
    const p = this.ctx.positions(view)[id];
    return Math.max(0.5, Math.hypot(img.x - p[0], img.y - p[1]));
  }
}

function dist(a: { x: number; y: number }, b: { x: number; y: number }): number {
  return Math.hypot(a.x - b.x, a.y - b.y);
}
