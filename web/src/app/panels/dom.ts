// A panel's own elements: those marked `data-panel="name"` in index.html (and what they
// contain). A panel finds its elements here and nowhere else.

export class PanelDom {
  readonly roots: HTMLElement[];

  constructor(readonly doc: Document, readonly name: string) {
    this.roots = [...doc.querySelectorAll<HTMLElement>(`[data-panel="${name}"]`)];
    if (!this.roots.length) throw new Error(`index.html has no [data-panel="${name}"]`);
  }

  /** The one element matching `selector` in this panel (its roots included). */
  one<T extends HTMLElement = HTMLElement>(selector: string): T {
    for (const r of this.roots) {
      if (r.matches(selector)) return r as T;
      const el = r.querySelector<T>(selector);
      if (el) return el;
    }
    throw new Error(`panel "${this.name}" has no ${selector}`);
  }

  all<T extends HTMLElement = HTMLElement>(selector: string): T[] {
    return this.roots.flatMap((r) => [...(r.matches(selector) ? [r as T] : []), ...r.querySelectorAll<T>(selector)]);
  }
}
