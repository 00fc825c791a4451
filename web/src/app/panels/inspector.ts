// The inspector: the warp method (the core's list), the sigma of the selected anchors, the
// anchor count and the edited pose's name, and the anchor buttons' states.
import { filters, methods } from '../../core/index.ts';
import { setSigma } from '../../editor/document.ts';
import { FacewarpError } from '../../errors.ts';
import type { AppContext } from '../context.ts';
import { PanelDom, setAttr, setText } from './dom.ts';

export function inspectorPanel(app: AppContext): { update(): void } {
  const { editor, messages } = app;
  const dom = new PanelDom(app.doc, 'inspector');
  const method = dom.one<HTMLSelectElement>('#method');
  const sigma = dom.one<HTMLInputElement>('#sigma');
  const addMode = dom.one<HTMLButtonElement>('#add-mode');
  const pair = dom.one<HTMLButtonElement>('#pair');
  const anchorCount = app.doc.getElementById('anchor-count')!;
  const poseName = app.doc.getElementById('pose-name')!;

  // Local methods first; the paper's form and the global baselines under "For comparison".
  const list = methods();
  for (const [label, comparison] of [['For faces', false], ['For comparison', true]] as const) {
    const group = app.doc.createElement('optgroup');
    group.label = label;
    for (const m of list.filter((x) => x.comparison === comparison)) {
      const o = new Option(m.label, m.name);
      // The core's minimum, as a hint: the engine says the same if it is not met.
      o.title = `${m.description}${m.minAnchors > 0 ? ` Needs at least ${m.minAnchors} anchors${m.pinsCount ? ' (the pinned corners count).' : ' of your own.'}` : ''}`;
      group.append(o);
    }
    method.append(group);
  }
  const about = dom.one('#method-about');
  const filter = dom.one<HTMLSelectElement>('#filter');
  const filterList = filters();
  const defaultFilter = filterList.find((f) => f.default)?.name ?? 'bicubic';
  for (const f of filterList) {
    const o = new Option(f.label, f.name);
    o.title = f.description;
    filter.append(o);
  }
  const smoothing = dom.one<HTMLInputElement>('#smoothing');
  const smoothingLabel = dom.one('#smoothing-label');

  /** Set a form control's property only when it differs (dom.ts says why). */
  function put<T extends object, K extends keyof T>(el: T, key: K, value: T[K]): void {
    if (el[key] !== value) el[key] = value;
  }

  function update(): void {
    const d = editor.doc;
    const sel = [...editor.selection];
    setText(anchorCount, String(d.anchors.length));
    const single = sel.length === 1 ? d.anchors[sel[0]] : undefined;
    setText(pair, single?.mirror !== undefined ? 'Unpair mirror' : 'Pair as mirror');
    put(sigma, 'disabled', sel.length === 0);
    const own = sel.map((i) => d.anchors[i]?.sigma);
    put(sigma, 'value', sel.length && own.every((s) => s !== undefined && s === own[0]) ? String(Math.round(own[0]! * 100) / 100) : '');
    put(sigma, 'placeholder', sel.length === 1 && app.session.mesh ? `auto (${(app.session.mesh.sigmas[sel[0]] ?? 0).toFixed(1)})` : 'auto');
    put(method, 'value', d.method ?? 'piecewise');
    put(method, 'disabled', !app.services.ready());
    put(filter, 'value', d.filter ?? defaultFilter);
    put(filter, 'title', filterList.find((f) => f.name === filter.value)?.description ?? '');
    const m = list.find((x) => x.name === method.value);
    setText(about, m?.description ?? '');
    // Smoothing is the RBF's: shown where RBF folds are reported.
    put(smoothingLabel, 'hidden', !method.value.startsWith('rbf'));
    if (app.doc.activeElement !== smoothing) put(smoothing, 'value', d.smoothing ? String(d.smoothing) : '');
    const k = editor.poseKey(d);
    setText(poseName, `· editing “${d.keyframes[k]?.name ?? `pose ${k}`}”`);
    setAttr(addMode, 'aria-pressed', String(editor.addMode));
  }

  method.addEventListener('change', () => {
    const m = method.value;
    if (m !== (editor.doc.method ?? 'piecewise')) editor.commit({ ...editor.committed, method: m as typeof editor.committed.method });
  });
  filter.addEventListener('change', () => {
    if (filter.value !== (editor.doc.filter ?? defaultFilter)) editor.commit({ ...editor.committed, filter: filter.value });
  });
  sigma.addEventListener('change', () => {
    const v = sigma.value.trim() === '' ? undefined : Number(sigma.value);
    const max = Math.max(editor.photo.width, editor.photo.height);
    if (v !== undefined && !(v >= 0.5 && v <= max)) {
      messages.error(new FacewarpError('BAD_INPUT', `sigma must be between 0.5 and ${max} px`));
      update();
      return;
    }
    editor.commit(setSigma(editor.committed, editor.selection, v));
  });
  smoothing.addEventListener('change', () => {
    const v = smoothing.value.trim() === '' ? 0 : Number(smoothing.value);
    if (!(v >= 0 && v <= 1000)) {
      messages.error(new FacewarpError('BAD_INPUT', 'smoothing must be between 0 and 1000'));
      update();
      return;
    }
    editor.commit({ ...editor.committed, smoothing: v });
  });
  editor.on('mode', () => {
    if (editor.placing !== null) messages.status(`Click where anchor ${editor.placing + 1} should go (Esc cancels).`);
    else if (editor.addMode) messages.status('Click on the source photo to add anchors.');
    else messages.status();
  });
  for (const type of ['change', 'preview', 'selection', 'pose', 'revert'] as const) editor.on(type, update);
  app.session.on('mesh', update);
  return { update };
}
