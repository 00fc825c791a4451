import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { cameraError, cameraMissing } from './camera.ts';
import type { Pair } from '../editor/document.ts';
import { landmarksToAnchors } from '../face/anchors.ts';
import { faceFrame, fromFace, toFace } from '../face/presets.ts';
import { MODEL_SEES } from '../face/retarget.ts';
import { MAX_TAKE_SECONDS, NEUTRAL_FRAMES, Performer } from './performer.ts';

const LM: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
const CURIE: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/solvay-curie-landmarks.json', import.meta.url), 'utf8'));
const f = faceFrame(new Map(LM.map((p, i) => [i, p] as [number, Pair])));

/** The performer with the left mouth corner (54) up by `k` face units, the head shifted and turned. */
function frame(k: number, deg = 0, shift: Pair = [0, 0]): Pair[] {
  const a = (deg * Math.PI) / 180;
  return LM.map((p, i) => {
    const q = i === 54 ? fromFace(f, [toFace(f, p)[0], toFace(f, p)[1] - k]) : p;
    const [dx, dy] = [q[0] - 220, q[1] - 130];
    return [220 + dx * Math.cos(a) - dy * Math.sin(a) + shift[0], 130 + dx * Math.sin(a) + dy * Math.cos(a) + shift[1]];
  });
}

describe('the performer', () => {
  const anchors = landmarksToAnchors(CURIE, 450, 450);
  const corner = anchors.findIndex((a) => a.landmark === 54);
  const fc = faceFrame(new Map(anchors.flatMap((a) => (a.landmark !== undefined ? [[a.landmark, [a.x, a.y] as Pair] as [number, Pair]] : []))));

  it('takes a neutral from the first frames, then moves the photo’s corner as the performer’s moves (head motion aside)', () => {
    const p = new Performer(anchors, 1, 'off');
    for (let j = 0; j < NEUTRAL_FRAMES - 1; j++) expect(p.frame(frame(0), j / 25)).toBeNull();
    expect(p.state).toBe('neutral');
    const still = p.frame(frame(0), 0.5)!;
    expect(p.state).toBe('live');
    anchors.forEach((a, i) => expect(Math.hypot(still[i][0] - a.x, still[i][1] - a.y)).toBeLessThan(1e-6));
    // Up by 0.05 eye distances, with the head turned 15° and moved: the photo's corner goes up
    // by 0.05 of ITS eye distance, over what the model sees of it.
    const pose = p.frame(frame(0.05, 15, [30, -12]), 0.6)!;
    const up = toFace(fc, [anchors[corner].x, anchors[corner].y])[1] - toFace(fc, pose[corner])[1];
    expect(up).toBeCloseTo(0.05 / MODEL_SEES[54], 3);
  });

  it('applies the Intensity, and keeps the last pose while the face is out of view', () => {
    const p = new Performer(anchors, 0.5, 'off');
    for (let j = 0; j < NEUTRAL_FRAMES; j++) p.frame(frame(0), j / 25);
    const half = p.frame(frame(0.05), 1)!;
    const up = toFace(fc, [anchors[corner].x, anchors[corner].y])[1] - toFace(fc, half[corner])[1];
    expect(up).toBeCloseTo((0.5 * 0.05) / MODEL_SEES[54], 3);
    expect(p.frame(null, 1.1)).toEqual(half);
    expect(p.inView).toBe(false);
  });

  it('with smoothing, the photo starts at rest when the neutral is taken, and one jittery frame barely moves it', () => {
    // A performer whose landmarks shake by up to 0.3 px (the eyes are ~90 px apart) from frame to frame.
    let seed = 7;
    const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 2 - 1;
    const jitter = () => frame(0).map((p) => [p[0] + rand() * 0.3, p[1] + rand() * 0.3] as Pair);
    const smooth = new Performer(anchors, 1, 'medium');
    const raw = new Performer(anchors, 1, 'off');
    const frames = Array.from({ length: NEUTRAL_FRAMES + 6 }, jitter);
    const furthest = (pose: Pair[] | null) => Math.max(...anchors.map((a, i) => Math.hypot(pose![i][0] - a.x, pose![i][1] - a.y)));
    let worstSmooth = 0;
    let worstRaw = 0;
    frames.forEach((lm, j) => {
      const s = smooth.frame(lm, j / 25);
      const r = raw.frame(lm, j / 25);
      if (j === NEUTRAL_FRAMES - 1) expect(furthest(s)).toBeLessThan(1e-6);
      if (j >= NEUTRAL_FRAMES - 1) {
        worstSmooth = Math.max(worstSmooth, furthest(s));
        worstRaw = Math.max(worstRaw, furthest(r));
      }
    });
    expect(worstRaw).toBeGreaterThan(1);
    expect(worstSmooth).toBeLessThan(worstRaw / 3);
  });

  it('takes the neutral again on request', () => {
    const p = new Performer(anchors, 1, 'off');
    for (let j = 0; j < NEUTRAL_FRAMES; j++) p.frame(frame(0), j / 25);
    p.takeNeutral();
    // The new neutral is the smiling face: it now reads as no expression.
    for (let j = 0; j < NEUTRAL_FRAMES; j++) p.frame(frame(0.05), 1 + j / 25);
    const pose = p.frame(frame(0.05), 2)!;
    anchors.forEach((a, i) => expect(Math.hypot(pose[i][0] - a.x, pose[i][1] - a.y)).toBeLessThan(1e-6));
  });

  it('records the poses shown, with their times, and stops at the longest take', () => {
    const p = new Performer(anchors, 1, 'medium');
    for (let j = 0; j < NEUTRAL_FRAMES; j++) p.frame(frame(0), j / 25);
    p.record(10);
    const pose = p.frame(frame(0.03), 10.04)!;
    expect(p.shown(pose, 10.04)).toBe(true);
    expect(p.shown(pose, 10.04)).toBe(true); // the same time twice: kept once
    expect(p.shown(pose, 10 + MAX_TAKE_SECONDS + 0.1)).toBe(false);
    const take = p.stop();
    expect(take.map((t) => Math.round(t.t * 100) / 100)).toEqual([0.04]);
    expect(p.recording).toBe(false);
  });
});

describe('the camera’s messages', () => {
  it('names each refusal in the project’s words, with its code', () => {
    const err = (name: string) => Object.assign(new Error('x'), { name });
    expect(cameraError(err('NotAllowedError'))).toMatchObject({ code: 'CAMERA_DENIED', message: expect.stringContaining('allow the camera for this site') });
    expect(cameraError(err('NotFoundError'))).toMatchObject({ code: 'NO_CAMERA' });
    expect(cameraError(err('NotReadableError'))).toMatchObject({ code: 'CAMERA_BUSY', message: expect.stringContaining('another app') });
    expect(cameraError(err('Weird'))).toMatchObject({ code: 'CAMERA_FAILED' });
    expect(cameraMissing({}, false)).toContain('secure page');
    expect(cameraMissing({}, true)).toContain('no getUserMedia');
    expect(cameraMissing({ mediaDevices: { getUserMedia: async () => ({}) as MediaStream } })).toBeNull();
  });
});
