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

// Writes that touch the page only when the value changes. A drag updates the panels on
// every pointer move; writing the same text or attribute again still makes the browser
// restyle and lay the page out (measured: the page's own native work took 2.1 s of a
// 3-second RBF drag, and left it 0.35 s idle).

export function setText(el: Node, text: string): void {
  if (el.textContent !== text) el.textContent = text;
}

export function setAttr(el: Element, name: string, value: string): void {
  if (el.getAttribute(name) !== value) el.setAttribute(name, value);
}

export function setStyle(el: HTMLElement, prop: 'width' | 'height' | 'transform', value: string): void {
  if (el.style[prop] !== value) el.style[prop] = value;
}
