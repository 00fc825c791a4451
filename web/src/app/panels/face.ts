// The face panel: Find face (the face model loads on first use, on this device; it runs by
// itself on a new photo unless the person turned that off), the banner on the photo that
// says what it is doing and offers Cancel, the boxes to pick one face of several, the
// keep-or-replace question, and the expression presets with their intensity and combinations.
import { landmarksToAnchors } from '../../face/anchors.ts';
import type { DetectedFace } from '../../face/detect.ts';
import { findFaces, type FindJob } from '../../face/finder.ts';
import { EXPRESSIONS } from '../../face/presets.ts';
import { mixText } from '../../face/shaping.ts';
import { placeAnchors } from '../../editor/document.ts';
import { FacewarpError } from '../../errors.ts';
import type { AppContext } from '../context.ts';
import { PanelDom } from './dom.ts';

export function facePanel(app: AppContext): { update(): void } {
  const { editor, messages, stats } = app;
  const dom = new PanelDom(app.doc, 'face');
  const findButton = dom.one<HTMLButtonElement>('#find-face');
  const banner = dom.one('#photo-banner');
  const bannerText = dom.one('#photo-banner-text');
  const autoFind = dom.one<HTMLInputElement>('#auto-find');
  const expression = dom.one<HTMLSelectElement>('#expression');
  const intensity = dom.one<HTMLInputElement>('#intensity');
  const intensityOut = dom.one<HTMLOutputElement>('#intensity-out');
  const exprMix = dom.one('#expr-mix');
  const facesLayer = dom.one('.faces');
  const choice = dom.one<HTMLDialogElement>('#face-choice');
  let finding = false;
  let modelLoaded = false;

  for (const [group, label] of [['expression', 'Expressions'], ['unit', 'Action units (FACS)']] as const) {
    const g = app.doc.createElement('optgroup');
    g.label = label;
    for (const [value, e] of Object.entries(EXPRESSIONS)) if (e.group === group) g.append(new Option(e.label, value));
    expression.append(g);
  }

  function layoutFaces(): void {
    const faces = editor.faces;
    facesLayer.hidden = faces.length === 0;
    while (facesLayer.children.length > faces.length) facesLayer.lastElementChild!.remove();
    faces.forEach((f, i) => {
      let b = facesLayer.children[i] as HTMLButtonElement | undefined;
      if (!b) {
        const button = app.doc.createElement('button');
        button.type = 'button';
        button.className = 'face-box';
        button.append(app.doc.createElement('span'));
        button.addEventListener('click', () => void useFace(editor.faces[Number(button.dataset.face)]));
        button.addEventListener('pointerdown', (e) => e.stopPropagation());
        facesLayer.append(button);
        b = button;
      }
      b.dataset.face = String(i);
      b.setAttribute('aria-label', `Face ${i + 1} of ${faces.length}`);
      b.firstElementChild!.textContent = String(i + 1);
      const a = editor.view.toScreen({ x: f.box.x, y: f.box.y });
      const c = editor.view.toScreen({ x: f.box.x + f.box.width, y: f.box.y + f.box.height });
      Object.assign(b.style, { left: `${a.x}px`, top: `${a.y}px`, width: `${c.x - a.x}px`, height: `${c.y - a.y}px` });
    });
  }

  let job: FindJob | null = null;
  /** The photo the search under way looks at. */
  let searched: unknown = null;

  // The banner on the photo: what Find face is doing, or the prompt to pick a face, with
  // Cancel. It is where the person is looking (the page's status line may be off screen).
  function say(text: string | null): void {
    banner.hidden = text === null;
    bannerText.textContent = text ?? '';
    banner.dataset.state = finding ? 'finding' : 'picking';
  }

  // Pressing the banner is not a gesture on the photo (no anchor added, no drag).
  for (const type of ['pointerdown', 'dblclick', 'wheel'] as const) banner.addEventListener(type, (e) => e.stopPropagation());

  const AUTO_KEY = 'facewarp.autoFind';
  try {
    autoFind.checked = localStorage.getItem(AUTO_KEY) !== 'off';
  } catch {
    // Storage refused (a private window): the box keeps its default.
  }
  autoFind.addEventListener('change', () => {
    try {
      localStorage.setItem(AUTO_KEY, autoFind.checked ? 'on' : 'off');
    } catch {
      // Not kept past this page; it still applies now.
    }
  });

  // Each search has a number: a newer one (another photo came in) supersedes it.
  let searches = 0;

  async function findFace(): Promise<void> {
    if (finding) {
      if (editor.photo === searched) return;
      job?.cancel();
    }
    const mine = ++searches;
    finding = true;
    findButton.setAttribute('aria-busy', 'true');
    editor.setFaces([]);
    app.commands.refresh();
    const photoAtStart = (searched = editor.photo);
    say(modelLoaded ? 'Finding the face…' : 'Finding the face: loading the face model (once, from this site; the photo stays on this device)…');
    try {
      const t0 = performance.now();
      // In a worker of its own: the page stays responsive, and Cancel ends it.
      job = findFaces(editor.photo, (done, total) => {
        modelLoaded = true;
        say(total > 1 ? `Finding the face: looking for small faces, part ${done} of ${total}…` : 'Finding the face…');
      }, (retry) => say(retry === 'margin' ? 'No face yet: looking again with a margin around the photo…' : retry === 'mirror' ? 'Looking again for a face the photo’s edge cuts through…' : `Looking again with the photo turned a quarter ${retry === 'left' ? 'left' : 'right'}…`));
      const found = await job.done;
      if (mine !== searches) return;
      stats.detectMs = performance.now() - t0;
      job = null;
      finding = false;
      say(null);
      if (found === null) {
        messages.status('Find face cancelled.');
        return;
      }
      modelLoaded = true;
      if (editor.photo !== photoAtStart) return; // another photo came in meanwhile
      if (found.length === 0) {
        messages.error(new FacewarpError('NO_FACE', 'no face was found in this photo, looked at as it is, with a margin around it, and turned a quarter each way. Place anchors by hand: double-click on the source photo (a frontal, well-lit face is found most easily).'));
        return;
      }
      messages.clearError();
      if (found.length === 1) {
        await useFace(found[0]);
        return;
      }
      editor.setFaces(found);
      say(`Found ${found.length} faces: click the one to animate.`);
      (facesLayer.firstElementChild as HTMLElement | null)?.focus();
    } catch (e) {
      if (mine !== searches) return;
      say(null);
      messages.error(e, 'Find face failed: ');
    } finally {
      if (mine === searches) finish();
    }
  }

  function finish(): void {
    job = null;
    finding = false;
    findButton.removeAttribute('aria-busy');
    app.commands.refresh();
  }

  function askKeepOrReplace(count: number): Promise<'keep' | 'replace' | 'cancel'> {
    choice.querySelector('p')!.textContent = `This photo already has ${count} anchor${count === 1 ? '' : 's'}. Replace them with the face's anchors, or keep them and add the face's?`;
    choice.showModal();
    return new Promise((resolve) => {
      choice.addEventListener('close', () => resolve((choice.returnValue || 'cancel') as 'keep' | 'replace' | 'cancel'), { once: true });
    });
  }

  async function useFace(f: DetectedFace): Promise<void> {
    editor.setFaces([]);
    const { width, height } = editor.photo;
    const placed = landmarksToAnchors(f.landmarks, width, height);
    const d = editor.committed;
    let keep = false;
    if (d.anchors.length > 0) {
      const answer = await askKeepOrReplace(d.anchors.length);
      if (answer === 'cancel') {
        messages.status();
        return;
      }
      keep = answer === 'keep';
    }
    editor.dropExpression();
    const next = placeAnchors(editor.committed, placed, keep);
    if (!editor.commit(next)) return;
    if (editor.poseKey(next) === 0 && next.keyframes.length > 1) editor.setActivePose(1);
    editor.select([]);
    update();
    messages.notice(`Placed ${placed.length} anchors on the face (${placed.filter((a) => a.landmark !== undefined).length} on landmarks, the rest hold the hair and background still). Pick an Expression, or drag any anchor.`);
  }

  function update(): void {
    const ok = editor.committed.anchors.some((a) => a.landmark !== undefined);
    expression.disabled = !ok;
    intensity.disabled = !ok;
    expression.title = ok ? '' : 'Use Find face first: expressions move the anchors it places';
    const session = editor.currentExpression();
    if (!session && editor.expression) {
      // Another pose (or another anchor set): start over there.
      editor.dropExpression();
      expression.value = '';
    }
    exprMix.textContent = session && session.mix.filter((m) => m.expression).length > 1 ? mixText(session.mix) : '';
  }

  function apply(final: boolean): void {
    intensityOut.value = `${intensity.value} %`;
    try {
      editor.applyExpression(expression.value, Number(intensity.value) / 100, final);
    } catch (e) {
      messages.error(e, 'The expression was not applied: ');
    }
  }

  expression.addEventListener('change', () => apply(true));
  intensity.addEventListener('input', () => {
    if (expression.value) apply(false);
    else intensityOut.value = `${intensity.value} %`;
  });
  intensity.addEventListener('change', () => {
    if (expression.value) apply(true);
  });

  app.services.findFace = findFace;
  app.services.intensity = () => Number(intensity.value) / 100;
  app.services.finding = () => finding;
  app.services.cancelFind = () => {
    if (job) job.cancel();
    else if (editor.faces.length) {
      editor.setFaces([]);
      messages.status('No face picked: the anchors are as they were.');
    }
  };
  app.services.autoFind = () => autoFind.checked;
  app.services.photoOpened = () => {
    if (!autoFind.checked) return false;
    void findFace();
    return true;
  };
  // Escape cancels a search under way too.
  editor.on('revert', () => job?.cancel());
  app.services.combineExpression = () => {
    if (!editor.combineExpression()) return;
    expression.value = '';
    intensity.value = '100';
    intensityOut.value = '100 %';
    update();
    exprMix.textContent = `${mixText(editor.expression!.mix)} + …`;
    app.commands.refresh();
    expression.focus();
  };
  for (const type of ['change', 'pose', 'expression'] as const) editor.on(type, update);
  editor.on('faces', () => {
    layoutFaces();
    if (!editor.faces.length && !finding) say(null);
  });
  editor.on('view', layoutFaces);
  return { update };
}
