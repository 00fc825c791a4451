// Opening a project at start: the one saved in this browser, or the sample. The sample's
// files are beside the page (public/samples/), wherever the app is served from, so nothing is fetched
// from anywhere else.
import { Recipe } from '../core/index.ts';
import { setMorph, type RecipeDoc } from '../editor/document.ts';
import { FacewarpError, messageOf } from '../errors.ts';
import { readFile, SAMPLE_PHOTO, sampleFiles, sampleUrls } from './sample-files.ts';
import { MAX_WORKING_SIZE } from '../photo/decode.ts';
import { decodePhoto } from './decoder.ts';
import { loadProject, setAside } from '../storage/idb.ts';
import type { Autosave } from './autosave.ts';
import type { Photo, Project } from './editor.ts';
import type { Messages } from './messages.ts';

/** A recipe document scaled to a photo size, its shape kept (the core's pixel-centre rule). */
export function scaleDoc(d: RecipeDoc, width: number, height: number): RecipeDoc {
  return JSON.parse(Recipe.scaleDocument(JSON.stringify(d), width, height)) as RecipeDoc;
}

/** The sample. `core` resolves when the engine is loaded: the files are fetched and the
 * photo decoded meanwhile (the start does both at once). */
export async function openSample(core: Promise<unknown> = Promise.resolve()): Promise<Project> {
  const recipeUrl = sampleUrls().recipe;
  const files = sampleFiles();
  const res = await files.recipe;
  if (res.body === null) throw new FacewarpError('SAMPLE_LOAD_FAILED', `could not load the sample recipe (HTTP ${res.status})`);
  const text = res.body;
  let d = JSON.parse(text) as RecipeDoc;
  const name = typeof d.image?.src === 'string' ? d.image.src : 'sample.png';
  // The photo asked for with the recipe, if it is the one the recipe names.
  const img = await (name === SAMPLE_PHOTO ? files.photo : readFile(new URL(name, recipeUrl), (r) => r.blob()));
  if (img.body === null) throw new FacewarpError('SAMPLE_LOAD_FAILED', `could not load the sample photo (HTTP ${img.status})`);
  const file = img.body;
  const photo = await decodePhoto(file, name, MAX_WORKING_SIZE);
  await core;
  Recipe.parse(text).free();
  if (photo.width !== d.image.width || photo.height !== d.image.height) d = scaleDoc(d, photo.width, photo.height);
  return { doc: d, photo: { ...photo, file } };
}

/** The project saved in this browser, or null (none, or unreadable: then set aside, said so). */
export async function openSaved(autosave: Autosave, messages: Messages, core: Promise<unknown> = Promise.resolve()): Promise<Project | null> {
  const unreadable = async () => {
    await setAside().catch(() => {});
    messages.notice('A saved project could not be read; it was kept aside (not overwritten). Opening the sample.');
    return null;
  };
  if (typeof indexedDB === 'undefined') {
    autosave.broken = true;
    messages.notice('Your work is not being saved in this browser (it offers no IndexedDB). Use Export recipe to keep it.');
    return null;
  }
  let saved;
  // Storage can fail for a moment at start (another tab upgrading, a busy disk): try again
  // before giving up, and never save over a project that could not be read.
  for (let attempt = 0; ; attempt++) {
    try {
      saved = await loadProject();
      break;
    } catch (e) {
      if (e instanceof Error && /damaged/.test(e.message)) return unreadable();
      if (attempt < 2) {
        await new Promise((r) => setTimeout(r, 150 * 3 ** attempt));
        continue;
      }
      autosave.unread = true;
      messages.notice(`Your work is not being saved in this browser: what it saved could not be read (${messageOf(e)}), so this tab opened the sample and will not save over it. Use Export recipe to keep what you make here.`);
      return null;
    }
  }
  if (!saved) return null;
  try {
    const photo = await decodePhoto(saved.photo, saved.photoName, MAX_WORKING_SIZE);
    await core;
    Recipe.parse(saved.recipe).free();
    const d = JSON.parse(saved.recipe) as RecipeDoc;
    if (photo.width !== d.image.width || photo.height !== d.image.height) throw new Error('photo and recipe sizes differ');
    // A morph's second photo; a project saved without it keeps its first photo and drops the morph.
    let photo2: Photo | undefined;
    if (d.morph && saved.photo2) {
      const p2 = await decodePhoto(saved.photo2, saved.photo2Name ?? 'second photo', MAX_WORKING_SIZE);
      if (p2.width !== d.morph.image.width || p2.height !== d.morph.image.height) throw new Error('second photo and recipe sizes differ');
      photo2 = { ...p2, png: Promise.resolve(saved.photo2) };
    }
    const doc = d.morph && !photo2 ? setMorph(d, undefined) : d;
    autosave.lastSavedAt = saved.savedAt;
    return { doc, photo: { ...photo, png: Promise.resolve(saved.photo) }, ...(photo2 ? { photo2 } : {}) };
  } catch {
    return unreadable();
  }
}
