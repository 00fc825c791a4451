// The overlay toggles: the mesh, the sigma rings, the difference heat map, the folds. What
// they show is drawn by the viewport; here the person chooses.
import type { AppContext } from '../context.ts';
import type { Overlays } from '../editor.ts';
import { PanelDom } from './dom.ts';

const TOGGLES: [string, keyof Overlays][] = [['#show-mesh', 'mesh'], ['#show-rings', 'rings'], ['#show-diff', 'diff'], ['#show-folds', 'folds'], ['#show-anchors', 'anchors']];

export function overlaysPanel(app: AppContext): void {
  const dom = new PanelDom(app.doc, 'overlays');
  for (const [selector, name] of TOGGLES) {
    const box = dom.one<HTMLInputElement>(selector);
    app.editor.overlays[name] = box.checked;
    box.addEventListener('change', () => {
      app.editor.setOverlay(name, box.checked);
      // The difference is drawn from a full frame of the pose: render one.
      if (name === 'diff') void app.session.refreshPose();
    });
    // The same toggles from their keys (commands): the boxes follow.
    app.editor.on('overlays', () => {
      box.checked = app.editor.overlays[name];
    });
  }
}
