// Typed events: `Events` maps each event name to its detail. The Editor and the render
// session say what changed through one of these.

type Listener<T> = (detail: T) => void;

export class Emitter<Events extends object> {
  private readonly listeners = new Map<keyof Events, Set<Listener<never>>>();

  /** Listen; the returned function stops listening. */
  on<K extends keyof Events>(type: K, fn: Listener<Events[K]>): () => void {
    let set = this.listeners.get(type);
    if (!set) this.listeners.set(type, (set = new Set()));
    set.add(fn as Listener<never>);
    return () => set.delete(fn as Listener<never>);
  }

  emit<K extends keyof Events>(type: K, detail: Events[K]): void {
    for (const fn of [...(this.listeners.get(type) ?? [])]) (fn as Listener<Events[K]>)(detail);
  }
}
