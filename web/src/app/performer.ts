// The camera's performance, free of the DOM (driven by unit tests in Node): tracked landmarks
// in, the photo's pose out. It takes the performer's neutral (the mean of the first frames
// after the face is found, or again on "Take neutral"), reads each frame's expression against
// it (face/retarget.ts), smooths it (One Euro, face units), applies the Intensity, and keeps
// the poses shown while recording, with their times.
import type { AnchorDoc, Pair } from '../editor/document.ts';
import { OneEuro, SMOOTHING, type SmoothingLevel } from '../face/one-euro.ts';
import type { TrackPose } from '../face/performance.ts';
import { expressionDeltas, meanLandmarks, photoFace, retargetPose, type PhotoFace } from '../face/retarget.ts';

/** Frames averaged into the neutral (about half a second of a webcam). */
export const NEUTRAL_FRAMES = 12;
/** The longest take (s): the longest animation a recipe plays (1000 frames at 25 fps). */
export const MAX_TAKE_SECONDS = 39;

/** Figures for the benchmark and the tests (the last 300 frames). */
export interface CameraStats {
  /** The face model's time per frame (ms). */
  landmarkMs: number[];
  /** The engine's time per warped frame (ms). */
  renderMs: number[];
  /** From the camera frame's capture to its warped frame on the preview (ms). */
  latencyMs: number[];
  /** performance.now() of each warped frame shown. */
  shownAt: number[];
  /** Frames on which the detector ran (tracking lost, or not started). */
  detections: number;
  /** The last pose shown (anchor positions). */
  pose: Pair[] | null;
  /** The performer's expression in the last frame (68 moves, face units, smoothed). */
  expression: Pair[] | null;
  /** Camera tracks still live (0 once the camera is off). */
  liveTracks(): number;
}

export type PerformerState = 'looking' | 'neutral' | 'live';

export class Performer {
  private neutral: Pair[] | null = null;
  private collecting: Pair[][] = [];
  private filter: OneEuro | null;
  private face: PhotoFace;
  private take: TrackPose[] | null = null;
  private takeStart = 0;
  /** Whether the face is in view (the last frame had one). */
  inView = false;
  /** The last pose made (the photo keeps it while the face is out of view). */
  pose: Pair[] | null = null;
  /** The last expression read (68 moves, face units, smoothed). */
  expression: Pair[] | null = null;

  constructor(
    private anchors: AnchorDoc[],
    public intensity = 1,
    smoothing: SmoothingLevel = 'medium',
  ) {
    this.face = photoFace(anchors);
    this.filter = SMOOTHING[smoothing] ? new OneEuro(SMOOTHING[smoothing]!) : null;
  }

  get state(): PerformerState {
    return this.neutral ? 'live' : this.inView ? 'neutral' : 'looking';
  }
  /** Frames of the neutral taken so far (of NEUTRAL_FRAMES). */
  get neutralProgress(): number {
    return this.neutral ? NEUTRAL_FRAMES : this.collecting.length;
  }
  get recording(): boolean {
    return this.take !== null;
  }

  /** New anchors on the photo (another project): the performer's neutral still holds. */
  setAnchors(anchors: AnchorDoc[]): void {
    this.anchors = anchors;
    this.face = photoFace(anchors);
    this.pose = null;
  }

  setSmoothing(level: SmoothingLevel): void {
    this.filter = SMOOTHING[level] ? new OneEuro(SMOOTHING[level]!) : null;
  }

  /** Take the neutral again from the next frames ("Hold still"). */
  takeNeutral(): void {
    this.neutral = null;
    this.collecting = [];
    this.filter?.reset();
  }

  /**
   * A camera frame's landmarks (null: no face in view) at time `t` (s). Returns the photo's
   * pose, or null while there is none yet (looking for the face, taking the neutral).
   */
  frame(landmarks: Pair[] | null, t: number): Pair[] | null {
    this.inView = landmarks !== null;
    if (!landmarks) return this.pose;
    if (!this.neutral) {
      this.collecting.push(landmarks);
      if (this.collecting.length < NEUTRAL_FRAMES) return null;
      this.neutral = meanLandmarks(this.collecting);
      this.collecting = [];
      // The smoothing starts from the neutral (no expression), the mean of those frames, not
      // from this one frame's noise: taken as it is, one frame's jitter (made larger by what
      // the model does not see) would hold the photo off its rest for a second.
      this.filter?.reset();
      this.filter?.filter(new Float64Array(2 * landmarks.length), t);
    }
    const d = expressionDeltas(landmarks, this.neutral);
    const flat = this.filter ? this.filter.filter(d.flat(), t) : d.flat();
    const deltas = d.map((_, i) => [flat[2 * i], flat[2 * i + 1]] as Pair);
    this.expression = deltas;
    this.pose = retargetPose(this.anchors, deltas, this.intensity, undefined, this.face);
    return this.pose;
  }

  /** Start a take at time `t` (s). */
  record(t: number): void {
    this.take = [];
    this.takeStart = t;
  }

  /** A pose was shown at time `t` (s): into the take, if one is under way. Returns false when
   * the take has reached its longest. */
  shown(pose: Pair[], t: number): boolean {
    if (!this.take) return true;
    const at = t - this.takeStart;
    if (at > MAX_TAKE_SECONDS) return false;
    const last = this.take.at(-1);
    if (!last || at > last.t) this.take.push({ t: at, positions: pose });
    return true;
  }

  /** End the take: its poses (only anchor positions, never a camera pixel). */
  stop(): TrackPose[] {
    const take = this.take ?? [];
    this.take = null;
    return take;
  }
}
