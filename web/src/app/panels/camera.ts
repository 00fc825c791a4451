// The camera panel: "Use camera" drives the photo with the person's own face, live; "Take
// neutral" takes their resting face again; "Record" and "Stop" make a take into the timeline;
// "Match a photo" takes the expression of a face in another photo. The self-view (mirrored,
// optional) shows the camera with the landmarks found on it. The camera turns off when the
// mode ends, the tab hides or the page closes; nothing of it leaves this page (the frames go
// to the face model's worker, only positions come back, and only positions are recorded).
// (About 300 lines: the mode's lifecycle, its messages and the match flow belong together.)
import { addKeyframe, positionsOf, setKeyframe, setPose } from '../../editor/document.ts';
import { FacewarpError } from '../../errors.ts';
import type { DetectedFace } from '../../face/detect.ts';
import { findFaces } from '../../face/finder.ts';
import type { SmoothingLevel } from '../../face/one-euro.ts';
import { performanceDoc } from '../../face/performance.ts';
import { matchPhoto } from '../../face/match.ts';
import { retargetPose } from '../../face/retarget.ts';
import { LiveTracker, type TrackedFrame } from '../../face/tracker.ts';
import { DEFAULT_WORKING_SIZE } from '../../photo/decode.ts';
import { decodePhoto } from '../decoder.ts';
import { cameraMissing, closeCamera, openCamera } from '../camera.ts';
import type { AppContext } from '../context.ts';
import type { Photo } from '../editor.ts';
import { NEUTRAL_FRAMES, Performer, type CameraStats } from '../performer.ts';
import { PanelDom } from './dom.ts';

const KEEP = 300;
const push = (xs: number[], v: number) => {
  xs.push(v);
  if (xs.length > KEEP) xs.shift();
};

export function cameraPanel(app: AppContext): { update(): void } {
  const { editor, session, messages } = app;
  const dom = new PanelDom(app.doc, 'camera');
  const useButton = dom.one<HTMLButtonElement>('#use-camera');
  const status = dom.one('#camera-status');
  const smoothing = dom.one<HTMLSelectElement>('#camera-smoothing');
  const selfBox = dom.one<HTMLInputElement>('#camera-self');
  const selfView = dom.one('#self-view');
  const video = dom.one<HTMLVideoElement>('#camera-video');
  const marks = dom.one<HTMLCanvasElement>('#camera-marks');
  const caption = dom.one('#camera-caption');
  const matchInput = dom.one<HTMLInputElement>('#match-upload');
  /** The last stream opened (to tell whether its tracks really stopped). */
  let opened: MediaStream | null = null;
  const stats: CameraStats = { landmarkMs: [], renderMs: [], latencyMs: [], shownAt: [], detections: 0, pose: null, expression: null, liveTracks: () => opened?.getTracks().filter((t) => t.readyState === 'live').length ?? 0 };
  app.stats.camera = stats;

  let stream: MediaStream | null = null;
  let performer: Performer | null = null;
  let tracker: LiveTracker | null = null;
  let starting = false;
  /** What the Anchors overlay was before the camera hid the anchors. */
  let anchorsWere = true;
  let lastCapture = 0;

  const missing = cameraMissing();
  if (missing) {
    useButton.title = missing;
    useButton.setAttribute('aria-description', missing);
  }

  /** What the mode is doing: in full beside its buttons, in a word or two on the self-view. */
  function say(text: string, short = text): void {
    status.textContent = text;
    caption.textContent = short;
  }

  const intensity = () => app.services.intensity();

  /** Each new camera frame (as the video shows it) is offered to the tracker: the newest wins. */
  function watchFrames(): void {
    type Meta = { captureTime?: number };
    type WithCallback = HTMLVideoElement & { requestVideoFrameCallback?: (cb: (now: number, meta: Meta) => void) => number };
    const v = video as WithCallback;
    const grab = () => (video.readyState >= 2 && video.videoWidth ? { frame: createImageBitmap(video), capturedAt: lastCapture || performance.now() } : null);
    const onFrame = (now: number, meta: Meta) => {
      if (!stream) return;
      // The capture time where the browser gives it (a camera's frames), else when shown.
      lastCapture = meta.captureTime && meta.captureTime > 0 && meta.captureTime <= performance.now() ? meta.captureTime : now;
      tracker?.offer(grab);
      v.requestVideoFrameCallback!(onFrame);
    };
    if (v.requestVideoFrameCallback) v.requestVideoFrameCallback(onFrame);
    else {
      const tick = () => {
        if (!stream) return;
        lastCapture = performance.now();
        tracker?.offer(grab);
        requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    }
  }

  function drawMarks(f: TrackedFrame): void {
    if (selfView.hidden) return;
    if (marks.width !== f.width || marks.height !== f.height) [marks.width, marks.height] = [f.width, f.height];
    const g = marks.getContext('2d')!;
    g.clearRect(0, 0, marks.width, marks.height);
    if (!f.landmarks) return;
    g.fillStyle = performer?.state === 'live' ? '#22c55e' : '#facc15';
    const r = Math.max(1.5, f.width / 240);
    for (const [x, y] of f.landmarks) {
      g.beginPath();
      g.arc(x, y, r, 0, 2 * Math.PI);
      g.fill();
    }
  }

  function onTracked(f: TrackedFrame): void {
    const p = performer;
    if (!p) return;
    push(stats.landmarkMs, f.ms);
    if (f.detected) stats.detections++;
    p.intensity = intensity();
    const pose = p.frame(f.landmarks, f.capturedAt / 1000);
    stats.expression = p.expression;
    drawMarks(f);
    if (!f.landmarks) say(p.state === 'live' ? 'No face in view: the photo keeps its last expression. Come back into the frame.' : 'Looking for your face: face the camera, in good light.', 'No face in view');
    else if (p.state === 'neutral') say(`Hold still with a relaxed face: taking your neutral (${p.neutralProgress} of ${NEUTRAL_FRAMES})…`, 'Hold still: neutral…');
    else if (!p.recording) say('Live: your expression drives the photo. Record makes a take into the timeline.', 'Live');
    if (!pose || !f.landmarks) {
      app.commands.refresh();
      return;
    }
    void session.showLive(pose).then((res) => {
      if (!res || performer !== p) return;
      const now = performance.now();
      push(stats.renderMs, res.renderMs ?? 0);
      push(stats.latencyMs, now - f.capturedAt);
      push(stats.shownAt, now);
      stats.pose = pose;
      if (!p.shown(pose, f.capturedAt / 1000)) void stopRecording('The take reached the longest animation a recipe holds (39 s) and was stopped.');
      else if (p.recording) {
        const secs = (f.capturedAt / 1000 - recordStart).toFixed(1);
        say(`Recording… ${secs} s. Stop puts the take into the timeline.`, `● Recording ${secs} s`);
      }
      app.commands.refresh();
    }, (e) => {
      messages.error(e, 'The live preview failed: ');
    });
  }

  let recordStart = 0;

  async function useCamera(): Promise<void> {
    if (stream || starting) {
      await stopCamera();
      return;
    }
    if (missing) {
      messages.error(new FacewarpError('CAMERA_UNSUPPORTED', missing));
      return;
    }
    starting = true;
    useButton.setAttribute('aria-busy', 'true');
    try {
      // The camera moves the anchors Find face places: find them first if there are none.
      if (!editor.committed.anchors.some((a) => a.landmark !== undefined)) {
        say('Finding the face on the photo first…');
        await app.services.findFace();
        if (!editor.committed.anchors.some((a) => a.landmark !== undefined)) {
          throw new FacewarpError('NO_FACE', 'the camera moves the anchors that Find face places on the photo’s face, and there are none: use Find face (or pick one of the faces it found), then press Use camera again');
        }
      }
      say('Opening the camera (it stays on this device)…');
      const s = await openCamera();
      if (!starting) {
        closeCamera(s);
        return;
      }
      stream = opened = s;
      video.srcObject = s;
      await video.play().catch(() => {});
      performer = new Performer(editor.committed.anchors, intensity(), smoothing.value as SmoothingLevel);
      tracker = new LiveTracker(onTracked, (e) => messages.error(e, 'The camera’s face tracking stopped: '));
      anchorsWere = editor.overlays.anchors;
      if (anchorsWere) editor.setOverlay('anchors', false);
      session.player.pause();
      useButton.setAttribute('aria-pressed', 'true');
      useButton.textContent = 'Use camera (on)';
      selfView.hidden = !selfBox.checked;
      app.doc.body.classList.add('camera-on');
      messages.clearError();
      say('Looking for your face: face the camera, in good light.', 'Looking for your face…');
      // On a phone the preview is above the controls: bring it into view.
      if (window.matchMedia?.('(max-width: 760px)').matches) selfView.closest('.pane')?.scrollIntoView({ block: 'start', behavior: 'smooth' });
      watchFrames();
    } catch (e) {
      say('');
      messages.error(e, 'The camera did not start: ');
    } finally {
      starting = false;
      useButton.removeAttribute('aria-busy');
      app.commands.refresh();
    }
  }

  /** End the mode: the take (if one is under way) goes into the timeline, the camera turns off. */
  async function stopCamera(why?: string): Promise<void> {
    starting = false;
    if (performer?.recording) await stopRecording();
    closeCamera(stream);
    stream = null;
    video.srcObject = null;
    tracker?.stop();
    tracker = null;
    const wasOn = performer !== null;
    performer = null;
    selfView.hidden = true;
    app.doc.body.classList.remove('camera-on');
    useButton.setAttribute('aria-pressed', 'false');
    useButton.textContent = 'Use camera';
    if (wasOn) {
      if (anchorsWere && !editor.overlays.anchors) editor.setOverlay('anchors', true);
      say(why ?? 'The camera is off.');
      void session.refreshPose();
    }
    app.commands.refresh();
  }

  function record(): void {
    if (!performer || performer.state !== 'live') return;
    recordStart = lastCapture / 1000;
    performer.record(recordStart);
    say('Recording… Stop puts the take into the timeline.', '● Recording');
    app.commands.refresh();
  }

  /** The take into the timeline (one undo step), then the camera off and the take playing. */
  async function stopRecording(why?: string): Promise<void> {
    const p = performer;
    if (!p?.recording) return;
    const take = p.stop();
    app.commands.refresh();
    if (take.length < 2) {
      say('Nothing was recorded: the take was too short.');
      return;
    }
    try {
      const { doc, kept, tolerance } = performanceDoc(editor.committed, take, 'take');
      if (!editor.commit(doc)) return;
      editor.setActivePose(1);
      const secs = take.at(-1)!.t - take[0].t;
      messages.notice(`${why ? `${why} ` : ''}Recorded ${secs.toFixed(1)} s: ${take.length} frames became ${kept} poses (each dropped one within ${tolerance} px of the in-between). The take replaced the timeline’s poses (Undo brings them back); it plays, edits and exports like any animation.`);
      await stopCamera('The camera is off: the take is in the timeline.');
      await session.settled();
      if (!session.player.playing) session.togglePlay();
    } catch (e) {
      messages.error(e, 'The take could not be kept: ');
    }
  }

  // The camera's light goes off whenever the page is not in front of the person.
  app.doc.addEventListener('visibilitychange', () => {
    if (app.doc.visibilityState === 'hidden' && (stream || starting)) void stopCamera('The camera was turned off when this tab was hidden. Press Use camera to go on.');
  });
  window.addEventListener('pagehide', () => {
    closeCamera(stream);
    stream = null;
  });

  smoothing.addEventListener('change', () => performer?.setSmoothing(smoothing.value as SmoothingLevel));
  selfBox.addEventListener('change', () => {
    selfView.hidden = !selfBox.checked || !stream;
  });
  // New anchors (Find face again, an undo) while live: the photo's face is measured again.
  editor.on('change', () => {
    if (!performer) return;
    try {
      performer.setAnchors(editor.committed.anchors);
    } catch (e) {
      void stopCamera();
      messages.error(e, 'The camera stopped: ');
    }
  });

  // ------------------------------------------------------------ Match a photo

  /** The faces found on `p`, by the same model Find face uses (null if cancelled). */
  async function facesOn(p: { width: number; height: number; data: Uint8ClampedArray }, which: string): Promise<DetectedFace[] | null> {
    say(`Finding the face on ${which}…`);
    return findFaces(p, (done, total) => say(`Finding the face on ${which}: part ${done} of ${total}…`)).done;
  }

  /** This photo's own face as the model sees it (for the expression's differences), kept per photo. */
  const own = new WeakMap<Photo, DetectedFace>();

  async function pickFace(faces: DetectedFace[], photo: { width: number; height: number; data: Uint8ClampedArray }): Promise<DetectedFace | null> {
    if (faces.length === 1) return faces[0];
    const dialog = dom.one<HTMLDialogElement>('#match-choice');
    const list = dom.one('#match-faces');
    list.replaceChildren();
    const img = new ImageData(new Uint8ClampedArray(photo.data), photo.width, photo.height);
    const whole = new OffscreenCanvas(photo.width, photo.height);
    whole.getContext('2d')!.putImageData(img, 0, 0);
    faces.forEach((f, i) => {
      const b = app.doc.createElement('button');
      b.type = 'button';
      b.value = String(i);
      b.setAttribute('aria-label', `Face ${i + 1} of ${faces.length}`);
      const c = app.doc.createElement('canvas');
      [c.width, c.height] = [96, 96];
      const m = 0.25 * Math.max(f.box.width, f.box.height);
      c.getContext('2d')!.drawImage(whole, f.box.x - m, f.box.y - m, f.box.width + 2 * m, f.box.height + 2 * m, 0, 0, 96, 96);
      b.append(c);
      b.addEventListener('click', () => dialog.close(String(i)));
      list.append(b);
    });
    dialog.returnValue = '';
    dialog.showModal();
    return new Promise((resolve) => dialog.addEventListener('close', () => resolve(dialog.returnValue === '' || dialog.returnValue === 'cancel' ? null : faces[Number(dialog.returnValue)] ?? null), { once: true }));
  }

  async function matchFile(file: File): Promise<void> {
    const d = editor.committed;
    const photo = editor.photo;
    try {
      if (!d.anchors.some((a) => a.landmark !== undefined)) throw new FacewarpError('NO_FACE', 'Match a photo moves the anchors Find face places: use Find face on this photo first');
      // At least the working size a new photo gets: the small faces of a group photo stay findable.
      const other = await decodePhoto(file, file.name, Math.max(DEFAULT_WORKING_SIZE, photo.width, photo.height));
      const theirs = await facesOn(other, 'the photo to match');
      if (!theirs) return void say('Match a photo cancelled.');
      if (!theirs.length) throw new FacewarpError('NO_FACE', `no face was found on ${file.name}: a frontal, well-lit face is found most easily`);
      const target = await pickFace(theirs, other);
      if (!target) return void say('No face picked: nothing changed.');
      let mine = own.get(photo);
      if (!mine) {
        const found = await facesOn(photo, 'this photo');
        if (!found) return void say('Match a photo cancelled.');
        // The face under the anchors (the nearest to their landmarks' centre).
        const lm = d.anchors.filter((a) => a.landmark !== undefined);
        const [cx, cy] = [lm.reduce((s, a) => s + a.x, 0) / lm.length, lm.reduce((s, a) => s + a.y, 0) / lm.length];
        mine = found.sort((a, b) => Math.hypot(a.box.x + a.box.width / 2 - cx, a.box.y + a.box.height / 2 - cy) - Math.hypot(b.box.x + b.box.width / 2 - cx, b.box.y + b.box.height / 2 - cy))[0];
        if (!mine) throw new FacewarpError('NO_FACE', 'the face model found no face on this photo to compare with');
        own.set(photo, mine);
      }
      if (editor.committed !== d) return void say('The project changed meanwhile: press Match a photo again.');
      // Each landmark's patch is looked for around where the model put it (the anchors'
      // own places on this photo; the model's where a landmark has no anchor).
      const centres = mine.landmarks.map((p, l) => {
        const a = d.anchors.find((x) => x.landmark === l);
        return a ? ([a.x, a.y] as [number, number]) : p;
      });
      const stills = d.anchors.filter((a) => a.landmark === undefined).map((a) => [a.x, a.y] as [number, number]);
      const { deltas, found } = matchPhoto(photo, mine.landmarks, centres, other, target.landmarks, stills);
      let next = d;
      let k = editor.poseKey(d);
      if (k === 0) {
        next = addKeyframe(next, 0);
        k = 1;
      }
      const pose = retargetPose(next.anchors, deltas, intensity(), next.anchors.map((a) => [a.x, a.y]));
      next = setKeyframe(setPose(next, k, pose), k, { name: `matched: ${file.name}`.slice(0, 60) });
      editor.dropExpression();
      editor.aim(k);
      if (!editor.commit(next)) return;
      const moved = pose.reduce((m, p, i) => Math.max(m, Math.hypot(p[0] - positionsOf(d, 0)[i][0], p[1] - positionsOf(d, 0)[i][1])), 0);
      say('');
      messages.notice(`Pose ${k + 1} now has the expression of the face in ${file.name} (at ${Math.round(intensity() * 100)} % Intensity; anchors moved up to ${moved.toFixed(1)} px; ${found.filter(Boolean).length} of 68 points found by their own patch of skin, the rest where the face model put them). Undo goes back.`);
    } catch (e) {
      say('');
      messages.error(e, 'Match a photo: ');
    }
  }

  matchInput.addEventListener('change', () => {
    const f = matchInput.files?.[0];
    matchInput.value = '';
    if (f) void matchFile(f);
  });

  app.services.useCamera = useCamera;
  app.services.cameraOn = () => stream !== null;
  app.services.cameraLive = () => performer?.state === 'live';
  app.services.recording = () => performer?.recording ?? false;
  app.services.takeNeutral = () => {
    performer?.takeNeutral();
    say(`Hold still with a relaxed face: taking your neutral (0 of ${NEUTRAL_FRAMES})…`, 'Hold still: neutral…');
    app.commands.refresh();
  };
  app.services.record = record;
  app.services.stopRecording = () => stopRecording();
  app.services.matchPhoto = () => matchInput.click();
  return { update: () => undefined };
}
