// The sample's files (public/samples/, beside the page wherever the app is served from),
// asked for the moment the app's script starts: main.ts imports this module first, so its
// body runs before the rest of the app is evaluated, and it imports nothing that is not
// tiny. Both files are asked for at once (the photo's name is known here; the recipe
// still says which photo it is for, and `open.ts` checks it). Measured: asked for by
// `openSample` after the recipe came, the photo's request started 352 ms after navigation.
import { FacewarpError, messageOf } from '../errors.ts';

export const SAMPLE_RECIPE = 'samples/astronaut.recipe.json';
/** The photo the sample recipe names (its `image.src`), beside it. */
export const SAMPLE_PHOTO = 'astronaut.png';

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

/** The sample's recipe and photo responses, asked for once (at start) and taken once. */
let early: { recipe: Promise<Response>; photo: Promise<Response> } | null = null;

function ask(): { recipe: Promise<Response>; photo: Promise<Response> } {
  const recipeUrl = new URL(SAMPLE_RECIPE, document.baseURI);
  const files = { recipe: fetchAgain(recipeUrl), photo: fetchAgain(new URL(SAMPLE_PHOTO, recipeUrl)) };
  // Whoever takes them hears of a failure.
  files.recipe.catch(() => {});
  files.photo.catch(() => {});
  return files;
}

/** The sample's files: those asked for at start the first time, new requests after that
 * (New opens the sample again). */
export function sampleFiles(): { recipe: Promise<Response>; photo: Promise<Response> } {
  const f = early ?? ask();
  early = null;
  return f;
}

if (typeof document !== 'undefined') early = ask();
