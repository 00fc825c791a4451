// The sample's files (public/samples/, beside the page wherever the app is served from):
// asked for and read by the boot script (boot.ts) the moment it runs, taken here, and asked
// for again, with a coded message if that fails too, when its request did not come through.
// Both files are asked for at once (the photo's name is known; the recipe still says which
// photo it is for, and `open.ts` checks it). Measured: asked for by `openSample` after the
// recipe came, the photo's request started 352 ms after navigation.
import { FacewarpError, messageOf } from '../errors.ts';
import { earlySample, readOnce, SAMPLE_PHOTO, sampleUrls, type FileRead } from './boot.ts';

export { SAMPLE_PHOTO, sampleUrls };

/** A file of this site, asked for again (twice, a moment apart) when the request itself
 * fails (the local server busy at start): then a coded message. */
export async function fetchAgain(url: URL): Promise<Response> {
  for (let attempt = 0; ; attempt++) {
    try {
      return await fetch(url);
    } catch (e) {
      if (attempt >= 2) throw new FacewarpError('SAMPLE_LOAD_FAILED', `could not load the sample (${url.pathname.split('/').pop()}: ${messageOf(e)})`);
      await new Promise((r) => setTimeout(r, 200 * (attempt + 1)));
    }
  }
}

/** `url` fetched (`fetchAgain`) and its body read by `as`: a Blob, or text. */
export function readFile<T>(url: URL, as: (r: Response) => Promise<T>): Promise<FileRead<T>> {
  return readOnce(url, as, fetchAgain);
}

type Sample = { recipe: Promise<FileRead<string>>; photo: Promise<FileRead<Blob>> };
/** The files the boot script asked for, until taken. */
let early: Sample | null = earlySample;

/** The sample's files: those the boot script asked for the first time (asked for again if
 * its request failed: the local server busy at start), new requests after that (New opens
 * the sample again). */
export function sampleFiles(): Sample {
  const urls = sampleUrls();
  // Asked for only when needed (never twice at once).
  const recipe = () => readFile(urls.recipe, (r) => r.text());
  const photo = () => readFile(urls.photo, (r) => r.blob());
  const f = early;
  early = null;
  return f ? { recipe: f.recipe.catch(recipe), photo: f.photo.catch(photo) } : { recipe: recipe(), photo: photo() };
}
