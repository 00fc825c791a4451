// The timeline: play and the frame slider, the keyframe strip (poses placed by time, holds
// as bars), and the edited pose's name, duration, easing and hold.
import { keyframeTimes, setKeyframe, type Easing } from '../../editor/document.ts';
import { FacewarpError } from '../../errors.ts';
import type { AppContext } from '../context.ts';
import { PanelDom } from './dom.ts';

export function timelinePanel(app: AppContext): { update(): void } {
  const { editor, session, messages } = app;
  const player = session.player;
  const dom = new PanelDom(app.doc, 'timeline');
  const play = dom.one<HTMLButtonElement>('#play');
  const frame = dom.one<HTMLInputElement>('#frame');
  const frameLabel = dom.one<HTMLOutputElement>('#frame-label');
  const timeLabel = dom.one<HTMLOutputElement>('#time-label');
  const strip = dom.one('#strip');
  const playhead = dom.one('#playhead');
  const kfName = dom.one<HTMLInputElement>('#kf-name');
  const kfDuration = dom.one<HTMLInputElement>('#kf-duration');
  const kfEasing = dom.one<HTMLSelectElement>('#kf-easing');
  const kfBezier = dom.one('#kf-bezier');
  const kfHold = dom.one<HTMLInputElement>('#kf-hold');
  const bezierInputs = [...kfBezier.querySelectorAll('input')];

  function showTime(k: number): void {
    const { total } = keyframeTimes(editor.committed);
    const n = player.frameCount;
    const t = n > 1 ? (k / (n - 1)) * total : 0;
    timeLabel.textContent = `${t.toFixed(2)} s / ${total.toFixed(2)} s`;
    playhead.style.left = `${total > 0 ? (t / total) * 100 : 0}%`;
  }

  function update(): void {
    const d = editor.committed;
    const { starts, total } = keyframeTimes(d);
    const k = editor.poseKey(d);
    // Keyframe markers, positioned by time; holds drawn as bars.
    for (const old of [...strip.querySelectorAll('.kf, .hold')]) old.remove();
    strip.classList.toggle('dense', d.keyframes.length > 24);
    d.keyframes.forEach((kf, i) => {
      const left = total > 0 ? (starts[i] / total) * 100 : 0;
      if ((kf.hold ?? 0) > 0 && total > 0) {
        const bar = app.doc.createElement('div');
        bar.className = 'hold';
        bar.style.left = `${left}%`;
        bar.style.width = `${((kf.hold ?? 0) / total) * 100}%`;
        strip.appendChild(bar);
      }
      const b = app.doc.createElement('button');
      b.type = 'button';
      b.className = 'kf';
      b.textContent = `${i + 1}`;
      b.setAttribute('aria-label', `Keyframe ${i + 1}: ${kf.name ?? (i === 0 ? 'neutral' : `pose ${i}`)}`);
      b.title = b.getAttribute('aria-label')!;
      b.setAttribute('aria-pressed', String(i === k));
      b.style.left = `${left}%`;
      b.addEventListener('click', () => editor.setActivePose(i));
      strip.appendChild(b);
    });
    const kf = d.keyframes[k];
    kfName.value = kf?.name ?? '';
    kfDuration.value = String(kf?.duration ?? 1);
    kfDuration.disabled = k === 0;
    const easing = kf?.easing ?? 'linear';
    kfEasing.value = typeof easing === 'string' ? easing : 'custom';
    kfEasing.disabled = k === 0;
    kfBezier.hidden = typeof easing === 'string';
    const bez = typeof easing === 'string' ? null : easing.cubicBezier;
    bezierInputs.forEach((inp, i) => (inp.value = bez ? String(bez[i]) : ''));
    kfHold.value = String(kf?.hold ?? 0);
    frame.disabled = !app.services.ready();
    showTime(Number(frame.value));
  }

  /** A number typed into `input`, or null (and a message) when it is outside [lo, hi]. */
  function numberIn(input: HTMLInputElement, lo: number, hi: number, what: string): number | null {
    const v = Number(input.value);
    if (input.value.trim() === '' || !(v >= lo && v <= hi)) {
      messages.error(new FacewarpError('BAD_INPUT', `${what} must be between ${lo} and ${hi}`));
      update();
      return null;
    }
    return v;
  }

  const setPose = (patch: Parameters<typeof setKeyframe>[2]) => editor.commit(setKeyframe(editor.committed, editor.poseKey(editor.committed), patch));

  frame.addEventListener('input', () => {
    const k = Number(frame.value);
    frameLabel.textContent = `${k + 1} / ${player.frameCount}`;
    void player.seek(k);
  });
  kfName.addEventListener('change', () => setPose({ name: kfName.value.trim() || undefined }));
  kfDuration.addEventListener('change', () => {
    const v = numberIn(kfDuration, 0, 600, 'the duration (s)');
    if (v !== null) setPose({ duration: v });
  });
  kfHold.addEventListener('change', () => {
    const v = numberIn(kfHold, 0, 600, 'the hold time (s)');
    if (v !== null) setPose({ hold: v });
  });
  kfEasing.addEventListener('change', () => {
    const v = kfEasing.value;
    const easing: Easing = v === 'custom' ? { cubicBezier: [0.25, 0.1, 0.25, 1] } : (v as Easing);
    setPose({ easing });
  });
  for (const inp of bezierInputs) {
    inp.addEventListener('change', () => {
      const vals = bezierInputs.map((i) => Number(i.value));
      if (vals.some((v) => !Number.isFinite(v)) || vals[0] < 0 || vals[0] > 1 || vals[2] < 0 || vals[2] > 1) {
        messages.error(new FacewarpError('BAD_INPUT', 'a cubic easing needs x1 and x2 between 0 and 1'));
        update();
        return;
      }
      setPose({ easing: { cubicBezier: vals as [number, number, number, number] } });
    });
  }

  session.on('frame', ({ kind, k }) => {
    if (kind !== 'animation' || k === undefined) return;
    frame.value = String(k);
    frameLabel.textContent = `${k + 1} / ${player.frameCount}`;
    showTime(k);
  });
  session.on('playing', ({ playing }) => {
    play.textContent = playing ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(playing));
  });
  session.on('source', () => {
    const n = player.frameCount;
    frame.max = String(Math.max(0, n - 1));
    frameLabel.textContent = `${Math.min(player.frame, n - 1) + 1} / ${n}`;
  });
  for (const type of ['change', 'pose'] as const) editor.on(type, update);
  app.services.togglePlay = () => session.togglePlay();
  return { update };
}
