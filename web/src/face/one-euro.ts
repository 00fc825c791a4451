// The One Euro filter (Casiez, Roussel and Vogel, CHI 2012) on a vector of values: a
// low-pass filter whose cutoff rises with speed, so a still face stays still (jitter is
// smoothed away) while a quick expression still arrives without lag. Pure, unit-tested.

export interface OneEuroSettings {
  /** Cutoff (Hz) when still: lower is steadier. */
  minCutoff: number;
  /** How fast the cutoff rises with speed (per unit of the values per second). */
  beta: number;
  /** Cutoff (Hz) of the speed estimate. */
  dCutoff?: number;
}

/** The camera's smoothing settings, on landmarks in face units (inter-ocular distance 1). */
export const SMOOTHING: Record<'off' | 'light' | 'medium' | 'strong', OneEuroSettings | null> = {
  off: null,
  light: { minCutoff: 1.5, beta: 6 },
  medium: { minCutoff: 0.5, beta: 5 },
  strong: { minCutoff: 0.2, beta: 3 },
};
export type SmoothingLevel = keyof typeof SMOOTHING;

const alpha = (cutoff: number, dt: number) => {
  const tau = 1 / (2 * Math.PI * cutoff);
  return 1 / (1 + tau / dt);
};

export class OneEuro {
  private x: Float64Array | null = null;
  private dx: Float64Array | null = null;
  private t = 0;

  constructor(private readonly s: OneEuroSettings) {}

  /** Start again from the next value (a face found anew, a new neutral). */
  reset(): void {
    this.x = null;
  }

  /** The filtered values at time `t` (seconds). Returns a new array. */
  filter(values: ArrayLike<number>, t: number): Float64Array {
    const n = values.length;
    if (!this.x || !this.dx || this.x.length !== n) {
      // The first value is taken as it is.
      this.x = Float64Array.from(values);
      this.dx = new Float64Array(n);
      this.t = t;
      return Float64Array.from(this.x);
    }
    // A value out of order (or at the same time) changes nothing.
    if (!(t > this.t)) return Float64Array.from(this.x);
    const dt = t - this.t;
    this.t = t;
    const ad = alpha(this.s.dCutoff ?? 1, dt);
    const out = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      const prev = this.x[i];
      const d = (values[i] - prev) / dt;
      const dHat = this.dx[i] + ad * (d - this.dx[i]);
      this.dx[i] = dHat;
      const a = alpha(this.s.minCutoff + this.s.beta * Math.abs(dHat), dt);
      out[i] = prev + a * (values[i] - prev);
    }
    this.x = out;
    return Float64Array.from(out);
  }
}
