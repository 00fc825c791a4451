// The morph panel: a second photo to morph the face into. "Morph into another photo…"
// opens it (at the first photo's working size) as a third pane; the anchors go onto its
// face by Find face when the first photo's came from it (the same landmarks, the same still
// points), else where the first photo's suggest, and a person drags them into place there
// (pointer, touch, or the arrow keys on the selected anchor). Mix sets the still preview
// between the photos; playing goes from one to the other. Every change is one undo step.
import { guessOnSecond, moveMorphAnchors, setMorph, sources, type Easing, type MorphDoc, type Pair } from '../../editor/document.ts';
import { FacewarpError } from '../../errors.ts';
import { secondPhotoAnchors, transferByFaces } from '../../face/anchors.ts';
import type { DetectedFace } from '../../face/detect.ts';
import { findFaces } from '../../face/finder.ts';
import { decodePhoto } from '../decoder.ts';
import type { AppContext } from '../context.ts';
import type { Photo } from '../editor.ts';
import { PanelDom } from './dom.ts';

/** Screen px within which a press picks an anchor up. */
const HIT = 14;

export function morphPanel(app: AppContext): { update(): void } {
  const { editor, messages } = app;
  const dom = new PanelDom(app.doc, 'morph');
  const upload = dom.one<HTMLInputElement>('#morph-upload');
  const pane = dom.one('#second-pane');
  const controls = dom.one('#morph-controls');
  const canvas = dom.one<HTMLCanvasElement>('#second');
  const overlay = dom.one<HTMLCanvasElement>('#second-overlay');
  const mix = dom.one<HTMLInputElement>('#mix');
  const mixOut = dom.one<HTMLOutputElement>('#mix-out');
  const dissolve = dom.one<HTMLSelectElement>('#morph-dissolve');
  const align = dom.one<HTMLInputElement>('#morph-align');
  const find = dom.one<HTMLButtonElement>('#morph-find');
  const remove = dom.one<HTMLButtonElement>('#morph-remove');
  let shown: Photo | undefined;
  /** The anchor being dragged and where it is (in the second photo's pixels). */
  let drag: { id: number; at: Pair } | null = null;

  const morphOf = () => editor.doc.morph;

  /** The second photo's pixels → overlay css px. */
  const scale = () => {
    const m = morphOf();
    return m ? overlay.clientWidth / m.image.width : 1;
  };

  function drawPhoto(): void {
    const p = editor.photo2;
    if (p === shown) return;
    shown = p;
    if (!p) return;
    canvas.width = p.width;
    canvas.height = p.height;
    canvas.getContext('2d')!.putImageData(new ImageData(new Uint8ClampedArray(p.data), p.width, p.height), 0, 0);
  }

  function drawAnchors(): void {
    const m = morphOf();
    const dpr = window.devicePixelRatio || 1;
    const w = overlay.clientWidth, h = overlay.clientHeight;
    overlay.width = Math.round(w * dpr);
    overlay.height = Math.round(h * dpr);
    const g = overlay.getContext('2d')!;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    if (!m) return;
    const k = scale();
    m.anchors.forEach((p, i) => {
      const at = drag?.id === i ? drag.at : p;
      const selected = editor.selection.has(i);
      g.beginPath();
      g.arc(at[0] * k + k / 2, at[1] * k + k / 2, selected ? 6 : 4, 0, 2 * Math.PI);
      g.fillStyle = selected ? '#ffcc00' : editor.doc.anchors[i]?.landmark !== undefined ? '#3fa9ff' : '#9be29b';
      g.strokeStyle = '#000a';
      g.lineWidth = 1.5;
      g.fill();
      g.stroke();
    });
  }

  function update(): void {
    const m = morphOf();
    const on = !!m && !!editor.photo2;
    if (pane.hidden !== !on) pane.hidden = !on;
    if (controls.hidden !== !on) controls.hidden = !on;
    if (!on) return;
    drawPhoto();
    mix.value = String(Math.round(editor.mix * 100));
    mixOut.textContent = `${mix.value} %`;
    const d = m!.dissolve;
    dissolve.value = typeof d === 'string' ? d : 'linear';
    align.checked = m!.align === 'face';
    // After the pane's layout (it may just have been shown).
    requestAnimationFrame(drawAnchors);
  }

  function commitMorph(next: MorphDoc): boolean {
    return editor.commit(setMorph(editor.committed, next));
  }

  /** The largest face on `p` (null if cancelled), saying which photo is being searched. */
  async function largestFace(p: Photo, which: string): Promise<{ face: DetectedFace; count: number } | null> {
    messages.status(`Finding the face on the ${which} photo…`);
    const faces = await findFaces(p, (done, total) => messages.status(`Finding the face on the ${which} photo: part ${done} of ${total}…`)).done;
    if (!faces) return null;
    if (faces.length === 0) throw new FacewarpError('NO_FACE', `no face was found on the ${which} photo: drag the anchors on the second photo onto its face by hand`);
    return { face: faces.reduce((a, b) => (b.box.width * b.box.height > a.box.width * a.box.height ? b : a)), count: faces.length };
  }

  /** Put the anchors on the second photo's face (the largest one found): by landmark when
   * Find face placed the first photo's anchors, else carried over by both photos' faces. */
  async function findOnSecond(): Promise<void> {
    const p = editor.photo2;
    const d = editor.committed;
    const m = d.morph;
    if (!p || !m) return;
    find.disabled = true;
    find.setAttribute('aria-busy', 'true');
    try {
      const b = await largestFace(p, 'second');
      if (!b) return;
      const byLandmark = d.anchors.some((a) => a.landmark !== undefined);
      const a = byLandmark ? null : await largestFace(editor.photo, 'first');
      if (!byLandmark && !a) return;
      if (editor.committed !== d) {
        messages.status('The project changed meanwhile: press Find face on second photo again.');
        return;
      }
      const n = d.anchors.length;
      const several = b.count > 1 ? ` It has ${b.count} faces: the largest was used.` : '';
      if (byLandmark) {
        const { anchors, matched } = secondPhotoAnchors(d, m, b.face.landmarks);
        if (!commitMorph({ ...m, anchors })) return;
        messages.notice(`Put ${matched} of ${n} anchors on the second photo's face${matched < n ? `; the other ${n - matched} follow their neighbours` : ''}. Drag any that are off.${several} Undo goes back.`);
      } else {
        const anchors = transferByFaces(sources(d), a!.face.landmarks, b.face.landmarks, m.image.width, m.image.height);
        if (!commitMorph({ ...m, anchors })) return;
        messages.notice(`Carried the ${n} anchors to the second photo's face by the faces found on both photos. Drag any that are off.${several} Undo goes back.`);
      }
      messages.status();
    } catch (e) {
      messages.error(e);
    } finally {
      find.disabled = false;
      find.removeAttribute('aria-busy');
    }
  }

  async function open(file: File): Promise<void> {
    const first = editor.photo;
    let photo: Photo;
    try {
      photo = { ...(await decodePhoto(file, file.name, Math.max(first.width, first.height))), file };
    } catch (e) {
      messages.error(e, 'The second photo could not be opened: ');
      return;
    }
    messages.clearError();
    const d = editor.committed;
    // Photos of another shape are aligned by their faces (scaling would stretch one).
    const sameShape = Math.abs((photo.width / photo.height) / (first.width / first.height) - 1) <= 0.02;
    const base: MorphDoc = { image: { src: photo.name, width: photo.width, height: photo.height }, anchors: [], align: sameShape ? 'scale' : 'face', dissolve: d.morph?.dissolve ?? 'linear' };
    const morph = { ...base, anchors: guessOnSecond({ ...d, anchors: [] }, base, sources(d)) };
    editor.setMix(0.5);
    if (!editor.commit({ doc: setMorph(d, morph), photo: first, photo2: photo })) return;
    const finding = d.anchors.length > 0 && app.services.autoFind();
    messages.notice(`Morphing into "${photo.name}" (${photo.width}×${photo.height}).${finding ? '' : ' Drag each anchor on the second photo onto the same place of its face, or press Find face on second photo.'} Play goes from one photo to the other; Undo goes back.`);
    if (finding) await findOnSecond();
  }

  upload.addEventListener('change', () => {
    const f = upload.files?.[0];
    upload.value = '';
    if (f) void open(f);
  });
  mix.addEventListener('input', () => {
    editor.setMix(Number(mix.value) / 100);
    mixOut.textContent = `${mix.value} %`;
  });
  dissolve.addEventListener('change', () => {
    const m = editor.committed.morph;
    if (m) commitMorph({ ...m, dissolve: dissolve.value as Easing });
  });
  align.addEventListener('change', () => {
    const m = editor.committed.morph;
    if (m && !commitMorph({ ...m, align: align.checked ? 'face' : 'scale' })) align.checked = !align.checked;
  });
  find.addEventListener('click', () => void findOnSecond());
  remove.addEventListener('click', () => {
    const d = editor.committed;
    if (!d.morph) return;
    if (editor.commit({ doc: setMorph(d, undefined), photo: editor.photo })) messages.notice('The second photo was removed; Undo brings it back.');
  });

  // Dragging an anchor on the second photo (mouse, pen or touch): the nearest within reach.
  const imagePoint = (e: PointerEvent): Pair => {
    const r = overlay.getBoundingClientRect();
    const k = scale();
    return [(e.clientX - r.left) / k - 0.5, (e.clientY - r.top) / k - 0.5];
  };
  overlay.addEventListener('pointerdown', (e) => {
    const m = morphOf();
    if (!m) return;
    const p = imagePoint(e);
    const k = scale();
    let best = -1, dist = HIT / k;
    m.anchors.forEach((q, i) => {
      const dd = Math.hypot(q[0] - p[0], q[1] - p[1]);
      if (dd < dist) [best, dist] = [i, dd];
    });
    if (best < 0) return;
    e.preventDefault();
    overlay.focus();
    overlay.setPointerCapture(e.pointerId);
    editor.select([best]);
    drag = { id: best, at: m.anchors[best] };
    drawAnchors();
  });
  overlay.addEventListener('pointermove', (e) => {
    const m = morphOf();
    if (!drag || !m) return;
    const [x, y] = imagePoint(e);
    drag.at = [Math.min(m.image.width - 1, Math.max(0, x)), Math.min(m.image.height - 1, Math.max(0, y))];
    drawAnchors();
  });
  const drop = (keep: boolean) => {
    const d = drag;
    drag = null;
    const was = editor.committed.morph?.anchors[d?.id ?? -1];
    // A press without a move selects the anchor and changes nothing.
    if (d && keep && was && (was[0] !== d.at[0] || was[1] !== d.at[1])) editor.commit(moveMorphAnchors(editor.committed, new Map([[d.id, d.at]])));
    drawAnchors();
  };
  overlay.addEventListener('pointerup', () => drop(true));
  overlay.addEventListener('pointercancel', () => drop(false));
  overlay.addEventListener('keydown', (e) => {
    const m = editor.committed.morph;
    const step = e.shiftKey ? 10 : 1;
    const dir: Record<string, Pair> = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] };
    const v = dir[e.key];
    if (!m || !v || editor.selection.size === 0) return;
    e.preventDefault();
    e.stopPropagation();
    const moves = new Map<number, Pair>([...editor.selection].filter((i) => m.anchors[i]).map((i) => [i, [
      Math.min(m.image.width - 1, Math.max(0, m.anchors[i][0] + v[0])), Math.min(m.image.height - 1, Math.max(0, m.anchors[i][1] + v[1]))] as Pair]));
    editor.commit(moveMorphAnchors(editor.committed, moves));
  });

  for (const type of ['change', 'selection', 'preview', 'revert', 'mix'] as const) editor.on(type, update);
  new ResizeObserver(() => drawAnchors()).observe(overlay);
  return { update };
}
