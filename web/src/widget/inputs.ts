// What a widget is given to show, and where each of its photos is. The recipe: the `.recipe`
// property, else a child `<script type="application/json">`, else the `recipe` attribute's
// URL. The photo: the `src` attribute, else the recipe's `image.src`; a morph's second photo:
// `src2`, else the recipe's `morph.image.src`; a recipe's paths are relative to its file (an
// inline or property recipe's to the page).
//
// A widget missing its recipe, or any photo, is waiting, not in error (as an <img> without
// `src` is): a page that makes it from script and sets its attributes a moment later, that
// sets `src` once it has made a blob: URL, or whose parser has not yet reached the inline
// recipe (the element defined before the page is parsed: an `async` script, a page that
// streams) gives it in a moment. Only what is given and wrong is an error.
import { MAX_RECIPE_BYTES } from '../core/limits.ts';
import { codeOf, FacewarpError } from '../errors.ts';
import { decodeText } from '../text.js';
import { safeImageUrl, safeRecipeUrl } from './attributes.ts';
import { fetchWatched, short } from './fetch.ts';

const INLINE = 'script[type="application/json"]';

/** The inline recipe's text, once it is all there: while the page is still being parsed, the
 * parser may have given part of it, so then only text that reads as JSON counts. Null: none. */
export function inlineRecipe(host: Element): string | null {
  const text = host.querySelector(INLINE)?.textContent;
  if (!text?.trim()) return null;
  if (document.readyState === 'loading') {
    try {
      JSON.parse(text);
    } catch {
      return null;
    }
  }
  return text;
}

/** Where a widget's recipe comes from: its text (being read), and where the recipe's own
 * paths resolve (its file's URL when it came from the `recipe` attribute, else the page). */
interface RecipeSource {
  text: Promise<string>;
  base: string;
}

/** `host`'s recipe: the `.recipe` property (`value`), else the inline one, else the `recipe`
 * attribute's URL; null when it has none (yet). Each looked at once. */
function recipeSource(host: Element, value: unknown): RecipeSource | null {
  if (value !== undefined && value !== null) return { text: propertyText(value), base: document.baseURI };
  const inline = inlineRecipe(host);
  if (inline !== null) return { text: Promise.resolve(inline), base: document.baseURI };
  const attr = host.getAttribute('recipe');
  if (!attr?.trim()) return null;
  const url = safeRecipeUrl(attr, document.baseURI);
  return { text: fetchRecipe(url), base: url };
}

/** The `.recipe` property's value as JSON text. */
async function propertyText(v: unknown): Promise<string> {
  let text: string | undefined;
  try {
    text = typeof v === 'string' ? v : JSON.stringify(v);
  } catch (e) {
    throw new FacewarpError('BAD_RECIPE', `the recipe property cannot be written as JSON (${e instanceof TypeError && /circular/i.test(e.message) ? 'it refers to itself' : 'its toJSON failed'}): give an object of plain values, or JSON text`);
  }
  if (typeof text !== 'string') throw new FacewarpError('BAD_RECIPE', `the recipe property is a ${typeof v}, not a recipe object or JSON text`);
  if (text.length > MAX_RECIPE_BYTES) throw new FacewarpError('BAD_RECIPE', 'the recipe is larger than 10 MB');
  return text;
}

/** The recipe file at `url`, read up to the size limit. */
async function fetchRecipe(url: string): Promise<string> {
  let res: Response;
  try {
    res = await fetchWatched(url, 'recipe');
  } catch (e) {
    if (codeOf(e)) throw e;
    throw new FacewarpError('RECIPE_LOAD_FAILED', `the recipe ${url} could not be fetched (offline, blocked, or not allowed by CORS)`);
  }
  if (!res.ok) throw new FacewarpError('RECIPE_LOAD_FAILED', `the recipe ${url} answered HTTP ${res.status}`);
  const len = Number(res.headers.get('content-length') ?? 0);
  if (len > MAX_RECIPE_BYTES) throw new FacewarpError('BAD_RECIPE', 'the recipe is larger than 10 MB');
  // Without a length (chunked, compressed), count while reading and stop at the limit.
  const reader = res.body?.getReader();
  if (!reader) return decodeText(new Uint8Array(await res.arrayBuffer()), `the recipe ${short(url)}`);
  const parts: Uint8Array[] = [];
  let size = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    size += value.length;
    if (size > MAX_RECIPE_BYTES) {
      await reader.cancel();
      throw new FacewarpError('BAD_RECIPE', 'the recipe is larger than 10 MB');
    }
    parts.push(value);
  }
  return decodeText(new Uint8Array(await new Blob(parts as BlobPart[]).arrayBuffer()), `the recipe ${short(url)}`);
}

/** Whether the recipe morphs, and its `image.src` (`morph`: its `morph.image.src`), peeked
 * at: the worker validates the recipe. Null where it is not JSON. */
function pathIn(text: string, morph: boolean): { morphs: boolean; src: unknown } | null {
  try {
    const doc = JSON.parse(text) as { image?: { src?: unknown }; morph?: { image?: { src?: unknown } } } | null;
    return { morphs: !!doc?.morph, src: morph ? doc?.morph?.image?.src : doc?.image?.src };
  } catch {
    return null;
  }
}

/** The photo's URL: the `src` attribute, else the recipe's `image.src` (`text`, the recipe
 * read, its paths relative to `base`). Null: neither says (waiting). */
export function photoUrl(host: Element, text: string | null = null, base = document.baseURI): string | null {
  const attr = host.getAttribute('src');
  if (attr?.trim()) return safeImageUrl(attr, document.baseURI);
  const src = text === null ? undefined : pathIn(text, false)?.src;
  return typeof src === 'string' && src.trim() ? safeImageUrl(src, base) : null;
}

/** What `host` is given now (`value`: its `.recipe` property): its recipe (being read, its
 * paths relative to `base`) and its photo's URL, or null while either is missing (waiting).
 * A `src` given is checked at once; the photo's request need not wait for the recipe then. */
export async function inputsOf(host: Element, value: unknown): Promise<{ recipe: Promise<string>; photo: string; base: string } | null> {
  const src = photoUrl(host);
  const source = recipeSource(host, value);
  if (!source) return null;
  // (Its failure is the caller's to say, when it reads it: not an unhandled rejection if
  // something else failed first.)
  source.text.catch(() => {});
  const photo = src ?? photoUrl(host, await source.text, source.base);
  return photo === null ? null : { recipe: source.text, photo, base: source.base };
}

/**
 * A morph recipe's second photo: the `src2` attribute, else the recipe's `morph.image.src`
 * (relative to `base`, as `inputsOf` gave it). Null for a recipe that does not morph.
 */
export function secondPhotoUrl(host: Element, text: string, base: string): string | null {
  const found = pathIn(text, true);
  if (!found?.morphs) return null;
  const attr = host.getAttribute('src2');
  if (attr) return safeImageUrl(attr, document.baseURI);
  const { src } = found;
  if (typeof src !== 'string' || !src.trim()) throw new FacewarpError('NO_SECOND_PHOTO', 'the recipe morphs into a second photo and names none: set the src2 attribute, or morph.image.src in the recipe');
  return safeImageUrl(src, base);
}

/**
 * Calls `changed` when the inline recipe of `host` has come or changed: a child added,
 * removed or rewritten (by the page's script, or by the parser as it goes), what it reads
 * as now other than before (white space the parser adds after a whole recipe is no change).
 * Returns the function that stops watching.
 */
export function watchInline(host: Element, changed: () => void): () => void {
  const touches = (n: Node | null): boolean => !!n && (n instanceof Element ? n.matches(INLINE) || !!n.querySelector(INLINE) : touches(n.parentNode === host ? null : n.parentNode));
  const now = () => inlineRecipe(host)?.trim() ?? null;
  let last = now();
  const observer = new MutationObserver((records) => {
    if (!records.some((r) => touches(r.target === host ? null : r.target) || [...r.addedNodes, ...r.removedNodes].some(touches))) return;
    const text = now();
    if (text === last) return;
    last = text;
    changed();
  });
  observer.observe(host, { childList: true, subtree: true, characterData: true });
  return () => observer.disconnect();
}

/** Calls `parsed` once the page is parsed, if it is not yet (a waiting widget looks again
 * then: what the parser gave last is all there is). Returns the function that cancels it. */
export function whenParsed(parsed: () => void): () => void {
  if (document.readyState !== 'loading') return () => {};
  document.addEventListener('DOMContentLoaded', parsed, { once: true });
  return () => document.removeEventListener('DOMContentLoaded', parsed);
}
