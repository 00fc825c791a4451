// The first-run hints on the page: one at a time, placed where its step happens (the
// source photo, the expression chips, the download bar), with "Got it" and "Hide tips".
// Which hint shows and when it goes is app/hints.ts; what is done is kept in localStorage.
import { HINT_TEXT, HintPolicy, type HintStep } from '../hints.ts';
import type { AppContext } from '../context.ts';
import { PanelDom } from './dom.ts';

const KEY = 'facewarp.hints';

export function hintsPanel(app: AppContext): void {
  const { editor } = app;
  const dom = new PanelDom(app.doc, 'hints');
  const box = dom.one('#hint');
  const text = dom.one('#hint-text');
  const where: Record<HintStep, { el: Element | null; how: 'before' | 'append' }> = {
    photo: { el: app.doc.querySelector('.viewport[data-view="source"]'), how: 'before' },
    expression: { el: app.doc.querySelector('.chips'), how: 'before' },
    download: { el: app.doc.querySelector('.action-bar'), how: 'append' },
  };
  let saved: string | null = null;
  try {
    saved = localStorage.getItem(KEY);
  } catch {
    // Storage refused: the hints show, and are not remembered past this page.
  }
  const policy = new HintPolicy(saved);
  let showing: HintStep | null = null;

  const keep = () => {
    try {
      localStorage.setItem(KEY, policy.serialise());
    } catch {
      // As above.
    }
  };

  function facts() {
    const d = editor.committed;
    const landmarks = d.anchors.some((a) => a.landmark !== undefined);
    const moves = d.keyframes.some((k) => k.positions?.some((p, i) => p[0] !== d.anchors[i].x || p[1] !== d.anchors[i].y));
    return { landmarks, expression: landmarks && (editor.expression !== null || moves) };
  }

  function update(): void {
    const step = policy.current(facts());
    box.hidden = step === null;
    if (step === null || step === showing) {
      showing = step;
      return;
    }
    showing = step;
    text.textContent = HINT_TEXT[step];
    box.dataset.step = step;
    const { el, how } = where[step];
    if (el) {
      if (how === 'before') el.before(box);
      else el.append(box);
    }
  }

  function did(step: HintStep): void {
    policy.did(step);
    keep();
    update();
  }

  dom.one('#hint-ok').addEventListener('click', () => showing && did(showing));
  dom.one('#hint-off').addEventListener('click', () => {
    policy.hideAll();
    keep();
    update();
  });
  editor.on('change', ({ via }) => {
    if (via === 'open') did('photo');
    else update();
  });
  editor.on('expression', () => {
    if (editor.expression) did('expression');
  });
  // Any download from the bar does the last step.
  where.download.el?.addEventListener('click', (e) => {
    if ((e.target as HTMLElement).closest('[data-command^="export-"]')) did('download');
  });
  update();
}
