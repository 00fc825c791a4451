// An interactive widget's points: the dots shown where a visitor may drag (the anchors
// that move in the animation), and a drag of one of them, the pose it makes drawn by the
// host (`face-warp.ts`) as it goes.

/** What the drag needs of its widget. */
export interface DragHost {
  readonly canvas: HTMLCanvasElement;
  /** The dots' layer (`[part=handles]`). */
  readonly handles: HTMLElement;
  interactive(): boolean;
  /** The recipe's pose (positions of every anchor, photo pixels), once loaded. */
  pose(): Float64Array | null;
  /** The anchors that move in the animation: the only ones a visitor may drag. */
  moving(): readonly number[];
  /** How far each of `moving()` travels at most (recipe pixels). */
  travel(): readonly number[];
  /** Anchor `i`'s label from the recipe ("" or undefined where it has none). */
  label(i: number): string | undefined;
  /** A drag began: stop playing. */
  pause(): void;
  /** Whether a dragged pose can be drawn now (the page's engine has started). */
  canDraw(): boolean;
  /** Draw `positions` (the dragged pose) now. */
  draw(positions: Float64Array): void;
}

/**
 * The points to show, and to offer to drag, on a frame shown at `scale` screen px per frame
 * px: of `moving`, those that travel furthest first (`travel`, parallel to it), each kept
 * if its centre lies at least `gap` screen px from every point kept before it, so no dot
 * covers another (at 200 px wide, the sample's 21 dots had covered its whole face; a dot
 * under another could not be grabbed). All of them where the face is shown large enough.
 * Positions: `pose` (frame px). Returned in `moving`'s order.
 */
export function spacedPoints(pose: ArrayLike<number>, moving: readonly number[], travel: readonly number[], scale: number, gap: number): number[] {
  const first = moving.map((i, n) => ({ i, far: travel[n] ?? 0 })).sort((a, b) => b.far - a.far || a.i - b.i);
  const kept: number[] = [];
  const at = (i: number) => [pose[2 * i] * scale, pose[2 * i + 1] * scale];
  for (const { i } of first) {
    const [x, y] = at(i);
    if (kept.every((j) => Math.hypot(at(j)[0] - x, at(j)[1] - y) >= gap)) kept.push(i);
  }
  return moving.filter((i) => kept.includes(i));
}

export class PointDrag {
  /** The points shown and offered (`spacedPoints`), for the recipe's pose at the size last
   * laid out: the same through a drag and after it. */
  private shown: number[] = [];
  /** The pose as the visitor left it (null: the recipe's). */
  private dragPose: Float64Array | null = null;
  private dragging: { id: number; startX: number; startY: number; origin: [number, number] } | null = null;

  constructor(private readonly host: DragHost) {
    const c = host.canvas;
    c.addEventListener('pointerdown', (e) => this.start(e));
    c.addEventListener('pointermove', (e) => this.move(e));
    c.addEventListener('pointerup', () => this.end());
    c.addEventListener('pointercancel', () => this.end());
    // The dots take a press too (each with a finger-sized rim): a touch drags a point only
    // there, and scrolls the page anywhere else on the photo (`touch-action`, style.ts).
    // Once pressed, the canvas holds the pointer, so its moves and release come there.
    host.handles.addEventListener('pointerdown', (e) => this.start(e));
    host.handles.addEventListener('keydown', (e) => this.key(e));
  }

  /** Whether a point is being dragged now. */
  get active(): boolean {
    return this.dragging !== null;
  }

  /** A new recipe: its own pose from now on. */
  reset(): void {
    this.dragPose = null;
    this.shown = [];
  }

  /** The pose as the visitor left it (null: not dragged since the recipe came). */
  get dragged(): Float64Array | null {
    return this.dragPose;
  }

  /** The recipe again at another size (`was`: its pose and size before): the visitor's pose
   * `dragged` carried over, each point they moved as far from the recipe's as it was, in the
   * new size's pixels (a displacement scales by the sizes' ratio, whatever the pixel-centre
   * rule); returned to be drawn (null if the recipe's points changed). */
  carry(dragged: Float64Array, was: { pose: Float64Array; width: number; height: number }): Float64Array | null {
    const now = this.host.pose();
    const { width, height } = this.host.canvas;
    if (!now || now.length !== dragged.length || was.pose.length !== dragged.length) return null;
    const scale = [width / was.width, height / was.height];
    this.dragPose = now.map((v, i) => {
      const moved = dragged[i] - was.pose[i];
      return moved === 0 ? v : Math.min((i % 2 ? height : width) - 1, Math.max(0, v + moved * scale[i % 2]));
    });
    this.layout();
    return new Float64Array(this.dragPose);
  }

  private toImage(e: PointerEvent): [number, number] {
    const c = this.host.canvas;
    const r = c.getBoundingClientRect();
    return [((e.clientX - r.left) / r.width) * c.width - 0.5, ((e.clientY - r.top) / r.height) * c.height - 0.5];
  }

  /** Dots where the draggable points are (in % of the frame, so they follow its size). */
  layout(): void {
    const { canvas, handles } = this.host;
    const recipePose = this.host.pose();
    const pose = this.dragPose ?? recipePose;
    handles.hidden = !this.host.interactive() || !pose;
    canvas.tabIndex = this.host.interactive() ? 0 : -1;
    if (!pose || !recipePose) return;
    // Dots no larger than the face can take: 10 px from 360 px wide, 5 px at 180 and below,
    // and no two overlapping (a dot is its size, 1.5 px of border each side and 1 px of
    // halo). Not measured during a drag (each move would lay the page out again).
    if (!this.dragging) {
      const shownWidth = canvas.getBoundingClientRect().width;
      const size = Math.round(Math.min(10, Math.max(5, shownWidth / 36)));
      handles.style.setProperty('--handle-size', `${size}px`);
      this.shown = spacedPoints(recipePose, this.host.moving(), this.host.travel(), shownWidth / Math.max(1, canvas.width), size + 6);
    }
    const moving = this.shown;
    while (handles.children.length > moving.length) handles.lastElementChild!.remove();
    while (handles.children.length < moving.length) {
      // A button, so the keyboard reaches each point (`key`); a press on it starts a drag
      // as one on the canvas near it does (`start`).
      const dot = document.createElement('button');
      dot.type = 'button';
      dot.setAttribute('part', 'handle');
      handles.append(dot);
    }
    moving.forEach((i, n) => {
      const dot = handles.children[n] as HTMLElement;
      if (dot.dataset.point !== String(i)) {
        dot.dataset.point = String(i);
        dot.setAttribute('aria-label', `${this.host.label(i) || `point ${i + 1}`}: the arrow keys move it (with Shift, further); Escape puts it back`);
      }
      dot.style.left = `${((pose[2 * i] + 0.5) / canvas.width) * 100}%`;
      dot.style.top = `${((pose[2 * i + 1] + 0.5) / canvas.height) * 100}%`;
      dot.classList.toggle('active', this.dragging?.id === i);
    });
  }

  /** A key on a focused dot: the arrows move its point a screen pixel (Shift: ten), drawn
   * as a drag's moves are; Escape puts it back where the recipe has it. */
  private key(e: KeyboardEvent): void {
    const dot = (e.target as HTMLElement).closest<HTMLElement>('[part=handle]');
    const recipePose = this.host.pose();
    const step = ({ ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] } as Record<string, [number, number]>)[e.key];
    if (!dot || !recipePose || !this.host.interactive() || !this.host.canDraw() || (!step && e.key !== 'Escape')) return;
    const i = Number(dot.dataset.point);
    const pose = this.dragPose ?? new Float64Array(recipePose);
    const { canvas } = this.host;
    if (step) {
      const px = ((e.shiftKey ? 10 : 1) * canvas.width) / Math.max(1, canvas.getBoundingClientRect().width);
      pose[2 * i] = Math.min(canvas.width - 1, Math.max(0, pose[2 * i] + step[0] * px));
      pose[2 * i + 1] = Math.min(canvas.height - 1, Math.max(0, pose[2 * i + 1] + step[1] * px));
    } else if (pose[2 * i] === recipePose[2 * i] && pose[2 * i + 1] === recipePose[2 * i + 1]) {
      return;
    } else {
      pose.set(recipePose.subarray(2 * i, 2 * i + 2), 2 * i);
    }
    e.preventDefault();
    this.host.pause();
    this.dragPose = pose;
    this.layout();
    this.host.draw(new Float64Array(pose));
  }

  private start(e: PointerEvent): void {
    const recipePose = this.host.pose();
    if (!this.host.interactive() || !recipePose) return;
    // A finger on the photo away from the dots is the page's: it scrolls.
    if (e.pointerType === 'touch' && !(e.target as Element).closest?.('[part=handle]')) return;
    const { canvas } = this.host;
    const [x, y] = this.toImage(e);
    const pose = this.dragPose ?? recipePose;
    let best = -1;
    let bestD = (24 * canvas.width) / Math.max(1, canvas.getBoundingClientRect().width);
    // Only the points the dots show can be dragged (those that move in the animation, as
    // many as the size shown has room for).
    for (const i of this.shown) {
      const d = Math.hypot(pose[2 * i] - x, pose[2 * i + 1] - y);
      if (d < bestD) {
        bestD = d;
        best = i;
      }
    }
    if (best < 0) return;
    e.preventDefault();
    try { canvas.setPointerCapture(e.pointerId); } catch { /* synthetic pointer */ }
    this.host.pause();
    this.dragPose = new Float64Array(pose);
    this.dragging = { id: best, startX: x, startY: y, origin: [pose[2 * best], pose[2 * best + 1]] };
    this.host.handles.classList.add('dragging');
    this.layout();
  }

  private move(e: PointerEvent): void {
    if (!this.dragging || !this.dragPose || !this.host.canDraw()) return;
    const { canvas } = this.host;
    const [x, y] = this.toImage(e);
    const { id, startX, startY, origin } = this.dragging;
    this.dragPose[2 * id] = Math.min(canvas.width - 1, Math.max(0, origin[0] + x - startX));
    this.dragPose[2 * id + 1] = Math.min(canvas.height - 1, Math.max(0, origin[1] + y - startY));
    this.layout();
    this.host.draw(new Float64Array(this.dragPose));
  }

  private end(): void {
    this.dragging = null;
    this.host.handles.classList.remove('dragging');
    this.layout();
  }
}
