// First-run hints: which one to show, and when each goes away. Three steps of the main job
// (a photo of one's own, an expression, the download); a step's hint goes away once the
// person has done it or pressed "Got it", and "Hide tips" ends them all. What is done is
// kept (in localStorage, by the panel) so a hint never comes back. DOM-free: the panel
// (panels/hints.ts) shows what `current` says.

export type HintStep = 'photo' | 'expression' | 'download';

export const HINT_STEPS: readonly HintStep[] = ['photo', 'expression', 'download'];

export const HINT_TEXT: Record<HintStep, string> = {
  photo: 'Try it on your own portrait: drop a photo on the page or press Upload photo. The face is found for you, on this device.',
  expression: 'Pick an expression under the preview: it plays at once. Drag any point to adjust it.',
  download: 'Download GIF saves the animation. Hold “Hold to compare” (or C) to see the original photo.',
};

/** What the hints read of the project. */
export interface HintFacts {
  /** The face has its landmark anchors (Find face ran): expressions can be applied. */
  landmarks: boolean;
  /** An expression moves the face. */
  expression: boolean;
}

export class HintPolicy {
  private readonly done: Set<HintStep>;
  private off: boolean;

  constructor(saved: string | null) {
    this.off = saved === 'off';
    this.done = new Set(saved && saved !== 'off' ? saved.split(',').filter((s): s is HintStep => (HINT_STEPS as string[]).includes(s)) : []);
  }

  /** The hint to show now: the furthest step the project has reached that is not done yet
   * (on a photo with its face found, the upload hint is moot). */
  current(f: HintFacts): HintStep | null {
    if (this.off) return null;
    const reached: HintStep = f.expression ? 'download' : f.landmarks ? 'expression' : 'photo';
    return this.done.has(reached) ? null : reached;
  }

  /** The person did `step` (or pressed "Got it" on it): its hint goes away for good. Doing a
   * step also does the ones before it. */
  did(step: HintStep): void {
    for (const s of HINT_STEPS) {
      this.done.add(s);
      if (s === step) break;
    }
  }

  hideAll(): void {
    this.off = true;
  }

  /** What to keep (localStorage). */
  serialise(): string {
    return this.off || this.done.size === HINT_STEPS.length ? 'off' : [...this.done].join(',');
  }
}
