// <face-warp>'s properties that mirror its attributes (the element's public surface a host
// sets from script), and the re-applying of properties a page set before the element was
// defined. The element itself (face-warp.ts) extends this.
import { boolAttr, playOnAttr, type PlayOn } from './attributes.ts';

const BOOLEAN_PROPS = ['autoplay', 'loop', 'controls', 'interactive'] as const;
/** Properties a page may set before the script defines the element. */
const EARLY_PROPS = ['src', 'src2', 'recipe', 'method', 'filter', 'playOn', ...BOOLEAN_PROPS] as const;

export class FaceWarpProps extends HTMLElement {
  get src(): string { return this.getAttribute('src') ?? ''; }
  set src(v: string) { this.setAttribute('src', v); }
  /** A morph recipe's second photo (else its `morph.image.src`, beside the recipe). */
  get src2(): string { return this.getAttribute('src2') ?? ''; }
  set src2(v: string) { this.setAttribute('src2', v); }
  get method(): string | null { return this.getAttribute('method'); }
  set method(v: string | null) { v === null ? this.removeAttribute('method') : this.setAttribute('method', v); }
  /** bilinear | bicubic | lanczos3: overrides the recipe's resampling filter. */
  get filter(): string | null { return this.getAttribute('filter'); }
  set filter(v: string | null) { v === null ? this.removeAttribute('filter') : this.setAttribute('filter', v); }
  get playOn(): PlayOn | null {
    const reduced = typeof matchMedia === 'function' && matchMedia('(prefers-reduced-motion: reduce)').matches;
    const p = playOnAttr(this.getAttribute('play-on'), boolAttr(this.getAttribute('autoplay')));
    // Less motion wanted: nothing starts by itself; the play button is there instead.
    return reduced && (p === 'load' || p === 'visible') ? null : p;
  }
  set playOn(v: PlayOn | null) { v === null ? this.removeAttribute('play-on') : this.setAttribute('play-on', v); }
  get autoplay(): boolean { return boolAttr(this.getAttribute('autoplay')); }
  set autoplay(v: boolean) { this.toggleAttribute('autoplay', !!v); }
  get loop(): boolean { return boolAttr(this.getAttribute('loop')); }
  set loop(v: boolean) { this.toggleAttribute('loop', !!v); }
  get controls(): boolean { return boolAttr(this.getAttribute('controls')); }
  set controls(v: boolean) { this.toggleAttribute('controls', !!v); }
  get interactive(): boolean { return boolAttr(this.getAttribute('interactive')); }
  set interactive(v: boolean) { this.toggleAttribute('interactive', !!v); }

  /** Properties set before the element was defined shadow the accessors: re-apply them. */
  protected applyEarlyProps(): void {
    for (const p of EARLY_PROPS) {
      if (Object.prototype.hasOwnProperty.call(this, p)) {
        const v = (this as unknown as Record<string, unknown>)[p];
        delete (this as unknown as Record<string, unknown>)[p];
        (this as unknown as Record<string, unknown>)[p] = v;
      }
    }
  }
}
