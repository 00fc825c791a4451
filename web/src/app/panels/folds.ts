// "Fix folds", beside the fold warning under the preview: shown while the edited pose folds
// the photo over; pressed, it pulls back the anchors that moved furthest for their place
// until the pose no longer folds (app/fix-folds.ts, against the engine's own fold count),
// in one undo step.
import { positionsOf, sources, type Pair } from '../../editor/document.ts';
import type { AppContext } from '../context.ts';
import { unfold } from '../fix-folds.ts';
import { PanelDom } from './dom.ts';

export function foldsPanel(app: AppContext): void {
  const { editor, session, messages } = app;
  const dom = new PanelDom(app.doc, 'folds');
  const button = dom.one<HTMLButtonElement>('#fix-folds');
  let folds = false;
  let fixing = false;

  const show = () => {
    button.hidden = !(folds || fixing) || !editor.overlays.folds;
    app.commands.refresh();
  };
  session.on('frame', ({ kind, result }) => {
    if (kind !== 'pose' || !result || result.preview) return;
    folds = editor.poseKey() > 0 && result.foldedTriangles.length + result.foldPixels > 0;
    show();
  });
  editor.on('change', () => {
    folds = false;
    show();
  });
  editor.on('overlays', show);

  app.services.poseFolds = () => folds && !fixing;
  app.services.fixFolds = async () => {
    const d = editor.committed;
    const k = editor.poseKey(d);
    fixing = true;
    button.setAttribute('aria-busy', 'true');
    show();
    messages.status('Fixing folds: looking for the most of this pose that does not fold…');
    try {
      const r = await unfold(sources(d), positionsOf(d, k), (p: Pair[]) => session.foldsAt(p));
      if (editor.committed !== d) {
        messages.status('The project changed meanwhile: nothing was fixed. Press Fix folds again.');
        return;
      }
      if (!r) {
        messages.status('This pose does not fold over: nothing to fix.');
        return;
      }
      // The anchors pulled back, kept apart from the others as a drag keeps them.
      const moves = new Map<number, Pair>(r.pulledBack.map((i) => [i, r.positions[i]]));
      if (!editor.moveTo('destination', moves)) return;
      const n = r.pulledBack.length;
      const names = r.pulledBack.slice(0, 3).map((i) => `${i + 1}`).join(', ') + (n > 3 ? ', …' : '');
      messages.notice(`Pulled back ${n === 1 ? `anchor ${names}, which moved` : `${n} anchors (${names}), which moved`} furthest for ${n === 1 ? 'its' : 'their'} place: "${d.keyframes[k].name ?? 'this pose'}" no longer folds over, and its other anchors are where they were. Undo goes back.`);
      messages.status();
    } catch (e) {
      messages.error(e, 'Fix folds failed: ');
    } finally {
      fixing = false;
      button.removeAttribute('aria-busy');
      show();
    }
  };
}
