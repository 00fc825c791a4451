// Undo/redo over immutable documents: one entry per drag or per action.

export class History<T> {
  private past: T[] = [];
  private future: T[] = [];

  constructor(public current: T, private readonly limit = 200) {}

  /** Record a new state; clears redo. */
  push(next: T): void {
    if (next === this.current) return;
    this.past.push(this.current);
    if (this.past.length > this.limit) this.past.shift();
    this.current = next;
    this.future = [];
  }

  get canUndo(): boolean {
    return this.past.length > 0;
  }
  get canRedo(): boolean {
    return this.future.length > 0;
  }

  undo(): T | undefined {
    const prev = this.past.pop();
    if (prev === undefined) return undefined;
    this.future.push(this.current);
    this.current = prev;
    return prev;
  }

  redo(): T | undefined {
    const next = this.future.pop();
    if (next === undefined) return undefined;
    this.past.push(this.current);
    this.current = next;
    return next;
  }

  /** Start over from `state` (a new project). */
  reset(state: T): void {
    this.past = [];
    this.future = [];
    this.current = state;
  }
}
