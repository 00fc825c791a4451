// Expression chips beside the preview: this face making each named expression (a thumbnail
// rendered in the worker, made again only when the anchors change), one press to apply it
// to the edited pose and play the animation; "More…" opens the full list (action units).
import { sources, type RecipeDoc } from '../../editor/document.ts';
import { EXPRESSIONS, expressionPose } from '../../face/presets.ts';
import type { AppContext } from '../context.ts';
import { PanelDom } from './dom.ts';

const SIZE = 56;

export function chipsPanel(app: AppContext): void {
  const { editor, session, messages } = app;
  const dom = new PanelDom(app.doc, 'chips');
  const bar = dom.one('.chips');
  const named = Object.entries(EXPRESSIONS).filter(([, e]) => e.group === 'expression');
  const chips = named.map(([key, e]) => {
    const b = app.doc.createElement('button');
    b.type = 'button';
    b.className = 'chip';
    b.dataset.expression = key;
    b.setAttribute('aria-pressed', 'false');
    const c = app.doc.createElement('canvas');
    c.width = c.height = SIZE * 2;
    c.setAttribute('aria-hidden', 'true');
    const label = app.doc.createElement('span');
    label.textContent = e.label.replace(/ \(their (left|right) eye\)/, (_, side: string) => ` ${side === 'left' ? 'L' : 'R'}`);
    b.title = `Apply ${e.label} to this pose and play`;
    b.append(c, label);
    b.addEventListener('click', () => void choose(key));
    bar.append(b);
    return { key, b, c };
  });
  const more = app.doc.createElement('button');
  more.type = 'button';
  more.className = 'chip';
  more.textContent = 'More…';
  more.title = 'Every expression and single action unit, with intensity and combinations';
  more.addEventListener('click', () => app.doc.getElementById('expression')?.focus());
  bar.append(more);

  async function choose(key: string): Promise<void> {
    const select = app.doc.getElementById('expression') as HTMLSelectElement | null;
    if (select) select.value = key;
    try {
      editor.applyExpression(key, 1, true);
    } catch (e) {
      messages.error(e, 'The expression was not applied: ');
      return;
    }
    await session.settled();
    session.player.play();
  }

  let thumbsFor = '';
  let timer = 0;
  /** Thumbnails for the anchors as they are now (after the edits settle). */
  function schedule(): void {
    clearTimeout(timer);
    timer = window.setTimeout(() => void thumbnails(editor.committed), 300);
  }

  async function thumbnails(d: RecipeDoc): Promise<void> {
    const faceAnchors = d.anchors.filter((a) => a.landmark !== undefined);
    const key = JSON.stringify([editor.photo.name, editor.photo.width, editor.photo.height, d.anchors.map((a) => [a.x, a.y, a.landmark ?? -1, a.sigma ?? 0]), d.method, d.sigma, d.smoothing]);
    if (key === thumbsFor || !faceAnchors.length) return;
    thumbsFor = key;
    // The face's box, with a margin: what each thumbnail shows.
    const xs = faceAnchors.map((a) => a.x);
    const ys = faceAnchors.map((a) => a.y);
    const side = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys)) * 1.25;
    const cx = (Math.max(...xs) + Math.min(...xs)) / 2;
    const cy = (Math.max(...ys) + Math.min(...ys)) / 2;
    for (const chip of chips) {
      if (thumbsFor !== key) return; // the anchors changed meanwhile
      let img: ImageData;
      try {
        img = await session.renderStill(expressionPose(d.anchors, sources(d), [{ expression: chip.key, intensity: 1 }]));
      } catch {
        continue; // a pose the engine refuses: no thumbnail, the chip still works
      }
      const k = img.width / editor.photo.width;
      const bitmap = await createImageBitmap(img, Math.round((cx - side / 2) * k), Math.round((cy - side / 2) * k), Math.max(1, Math.round(side * k)), Math.max(1, Math.round(side * k)));
      const ctx = chip.c.getContext('2d')!;
      ctx.clearRect(0, 0, chip.c.width, chip.c.height);
      ctx.drawImage(bitmap, 0, 0, chip.c.width, chip.c.height);
      bitmap.close();
    }
  }

  function update(): void {
    const ok = editor.committed.anchors.some((a) => a.landmark !== undefined);
    bar.hidden = !ok;
    const mix = editor.currentExpression()?.mix ?? [];
    for (const { key, b } of chips) b.setAttribute('aria-pressed', String(mix.length === 1 && mix[0].expression === key));
    if (ok) schedule();
  }
  for (const type of ['change', 'pose', 'expression'] as const) editor.on(type, update);
}
