// Attribute parsing for <face-warp>, treating every value as untrusted.
import { FacewarpError } from '../errors.ts';

export type PlayOn = 'load' | 'hover' | 'click' | 'visible';
export const PLAY_ON: readonly PlayOn[] = ['load', 'hover', 'click', 'visible'];

/**
 * An image URL the widget may load: http(s), blob, or data:image/… only (no javascript:,
 * no data:text/html, no file:). Relative URLs resolve against `base` (the page).
 */
export function safeImageUrl(raw: string | null, base: string): string {
  if (!raw || !raw.trim()) throw new FacewarpError('BAD_SRC', 'no photo: set the src attribute');
  const value = raw.trim();
  if (/^data:/i.test(value)) {
    if (/^data:image\/(png|jpeg|jpg|gif|webp|avif|bmp);/i.test(value)) return value;
    throw new FacewarpError('BAD_SRC', 'only data:image/png, jpeg, gif, webp, avif or bmp URLs are allowed as src');
  }
  let url: URL;
  try {
    url = new URL(value, base);
  } catch {
    throw new FacewarpError('BAD_SRC', `"${value.slice(0, 80)}" is not a valid URL`);
  }
  if (url.protocol === 'http:' || url.protocol === 'https:' || url.protocol === 'blob:') return url.href;
  throw new FacewarpError('BAD_SRC', `the ${url.protocol} scheme is not allowed for src (use http, https, blob or data:image)`);
}

/** A recipe URL: http(s) or blob only. */
export function safeRecipeUrl(raw: string, base: string): string {
  let url: URL;
  try {
    url = new URL(raw.trim(), base);
  } catch {
    throw new FacewarpError('BAD_RECIPE', `"${raw.slice(0, 80)}" is not a valid URL`);
  }
  if (url.protocol === 'http:' || url.protocol === 'https:' || url.protocol === 'blob:') return url.href;
  throw new FacewarpError('BAD_RECIPE', `the ${url.protocol} scheme is not allowed for recipe (use http, https or blob)`);
}

/** Boolean attribute: present (and not "false") means true. */
export function boolAttr(value: string | null): boolean {
  return value !== null && value.trim().toLowerCase() !== 'false';
}

export function playOnAttr(value: string | null, autoplay: boolean): PlayOn | null {
  const v = value?.trim().toLowerCase();
  if (v && (PLAY_ON as readonly string[]).includes(v)) return v as PlayOn;
  return autoplay ? 'load' : null;
}

/**
 * The `method` attribute, normalised. Whether such a method exists is the core's to say
 * (its list is the one list; the worker answers UNKNOWN_METHOD, naming the methods); here a
 * value that cannot be a method's name at all is refused before it travels anywhere.
 */
export function methodAttr(value: string | null): string | null {
  return nameAttr(value, 'BAD_METHOD', 'a warp method', 'piecewise or rbf');
}

/** The `filter` attribute (bilinear, bicubic, lanczos3), normalised the same way. */
export function filterAttr(value: string | null): string | null {
  return nameAttr(value, 'BAD_FILTER', 'a resampling filter', 'bicubic or lanczos3');
}

function nameAttr(value: string | null, code: 'BAD_METHOD' | 'BAD_FILTER', what: string, like: string): string | null {
  const v = value?.trim().toLowerCase();
  if (!v) return null;
  if (/^[a-z][a-z0-9-]{0,39}$/.test(v)) return v;
  throw new FacewarpError(code, `"${v.slice(0, 40)}" is not ${what}'s name (names are like ${like})`);
}
