// The photo panel: bringing a project in and starting over. A photo by the Upload button,
// by dropping it on the page or by pasting it; a recipe by Import; New (an empty project on
// the same photo) and Forget (delete what this browser stored, open the sample).
import { Recipe } from '../../core/index.ts';
import { MAX_RECIPE_BYTES } from '../../core/limits.ts';
import { emptyDoc, setMorph, type RecipeDoc } from '../../editor/document.ts';
import { codeOf, FacewarpError, messageOf } from '../../errors.ts';
import { decodePhoto } from '../decoder.ts';
import { decodeText } from '../../text.js';
import type { Autosave } from '../autosave.ts';
import type { AppContext } from '../context.ts';
import type { Photo, Project } from '../editor.ts';
import { scaleDoc } from '../open.ts';
import { PanelDom } from './dom.ts';

export function photoPanel(app: AppContext, autosave: Autosave, openSample: () => Promise<Project>): void {
  const { editor, messages } = app;
  const dom = new PanelDom(app.doc, 'photo');
  const upload = dom.one<HTMLInputElement>('#upload');
  const importInput = dom.one<HTMLInputElement>('#import');
  const workingSize = dom.one<HTMLSelectElement>('#working-size');

  async function loadFile(file: File | Blob, name: string): Promise<void> {
    let photo: Photo;
    try {
      photo = { ...(await decodePhoto(file, name, Number(workingSize.value))), file };
    } catch (e) {
      messages.error(e);
      return;
    }
    messages.clearError();
    // A new photo is a new project: the anchors of the last one (the sample's, say) would
    // sit on hair and other heads and hold them still. Undo brings the last project back.
    editor.select([]);
    editor.open({ doc: emptyDoc(photo.width, photo.height, name), photo });
    const extra = [
      photo.animated ? 'It is animated: facewarp uses its first frame.' : '',
      photo.transparent ? 'It has transparent areas: they stay transparent in PNG frames and sprite sheets, and become white in GIF and video.' : '',
    ].filter(Boolean).join(' ');
    const finding = app.services.photoOpened();
    messages.notice(`Loaded "${name}" (${photo.width}×${photo.height}), a new project (Undo brings the last one back).${finding ? '' : ' Double-click the source photo to add anchors, or press Find face.'}${extra ? ` ${extra}` : ''}`);
  }

  // Another working size: the photo in hand is decoded again at it (anchors scaled, one undo
  // step); one this page has only at its working size says the size is for the next photo.
  workingSize.addEventListener('change', async () => {
    const p = editor.photo;
    const want = Number(workingSize.value);
    if (!p.file) {
      messages.notice(`The working size applies to the next photo you open: this one is kept at ${p.width}×${p.height}, all this browser has of it.`);
      return;
    }
    let photo: Photo;
    try {
      photo = { ...(await decodePhoto(p.file, p.name, want)), file: p.file };
    } catch (e) {
      messages.error(e);
      return;
    }
    if (photo.width === p.width && photo.height === p.height) {
      messages.notice(`"${p.name}" stays ${p.width}×${p.height}: that is ${Math.max(p.width, p.height) < want ? 'its full size' : 'this working size already'}.`);
      return;
    }
    let doc: RecipeDoc;
    try {
      doc = scaleDoc(editor.committed, photo.width, photo.height);
      Recipe.parse(JSON.stringify(doc)).free();
    } catch (e) {
      messages.error(e, `The anchors do not fit a ${photo.width}×${photo.height} copy: `);
      return;
    }
    editor.open({ doc, photo });
    messages.notice(`Now working on "${p.name}" at ${photo.width}×${photo.height} (was ${p.width}×${p.height}); the anchors were scaled to it. Undo goes back.`);
  });

  upload.addEventListener('change', () => {
    const f = upload.files?.[0];
    upload.value = '';
    if (f) void loadFile(f, f.name);
  });
  window.addEventListener('dragover', (e) => {
    if (![...(e.dataTransfer?.types ?? [])].includes('Files')) return;
    e.preventDefault();
    app.doc.body.classList.add('drop-target');
  });
  window.addEventListener('dragleave', (e) => {
    if (e.relatedTarget === null) app.doc.body.classList.remove('drop-target');
  });
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    app.doc.body.classList.remove('drop-target');
    const f = e.dataTransfer?.files?.[0];
    if (!f) return;
    if (/\.json$/i.test(f.name) || f.type === 'application/json') {
      messages.error(new FacewarpError('BAD_INPUT', `"${f.name}" is a recipe: use Import recipe to load it`));
      return;
    }
    void loadFile(f, f.name);
  });
  window.addEventListener('paste', (e) => {
    const item = [...(e.clipboardData?.items ?? [])].find((i) => i.kind === 'file');
    const f = item?.getAsFile();
    if (f) {
      e.preventDefault();
      void loadFile(f, f.name || 'pasted image.png');
    }
  });

  importInput.addEventListener('change', async () => {
    const f = importInput.files?.[0];
    importInput.value = '';
    if (!f) return;
    try {
      if (f.size > MAX_RECIPE_BYTES) throw new FacewarpError('FILE_TOO_LARGE', `the file is ${(f.size / 1e6).toFixed(1)} MB; recipes are at most 10 MB`);
      const text = decodeText(new Uint8Array(await f.arrayBuffer()), `"${f.name}"`);
      // A recipe for a photo of another shape (the core's rule): imported, stretched to this
      // photo, and said so, with a way back.
      const parsed = Recipe.parse(text);
      let otherShape: string | null = null;
      try {
        parsed.checkShape(editor.photo.width, editor.photo.height);
      } catch (e) {
        if (codeOf(e) !== 'ASPECT_MISMATCH') throw e;
        otherShape = messageOf(e);
      } finally {
        parsed.free();
      }
      // The document is the file as written (not the core's rounded re-serialisation), so a
      // recipe valid in the CLI is valid here: same numbers, same checks.
      let d = JSON.parse(text) as RecipeDoc;
      const p = editor.photo;
      if (d.image.width !== p.width || d.image.height !== p.height) {
        const from = `${d.image.width}×${d.image.height}`;
        d = scaleDoc(d, p.width, p.height);
        try {
          Recipe.parse(JSON.stringify(d)).free();
        } catch (e) {
          throw new FacewarpError(codeOf(e) ?? 'BAD_RECIPE', `${messageOf(e)}, after scaling the recipe from ${from} to this photo's ${p.width}×${p.height}: use a larger photo, or a recipe made for this size`);
        }
      }
      messages.clearError();
      // A morph recipe needs its second photo: with none open here, the morph waits for one.
      const second = d.morph && !editor.photo2 ? d.morph.image.src ?? 'its second photo' : null;
      if (second) d = setMorph(d, undefined);
      if (!editor.commit(d)) return;
      editor.select([]);
      const morphs = second ? ` It morphs into "${second}", which is not open here: use Morph into another photo… to add it (the anchors are then placed on it again).` : '';
      const stretched = otherShape ? `, stretched to this photo: ${otherShape} (ASPECT_MISMATCH). Open the photo it was made for, or place the anchors again (Find face)` : '';
      // Undone only while it is the last step (after another edit, Undo would undo that).
      const imported = editor.project;
      const undoImport = () => {
        if (editor.project !== imported) return messages.notice('Not undone: the recipe has changed since the import. Undo steps back one change at a time.');
        editor.undo();
        messages.notice(null);
      };
      messages.notice(`Imported "${f.name}": ${d.anchors.length} anchors, ${d.keyframes.length} keyframes${stretched}.${morphs}`, otherShape ? [{ label: 'Undo the import', run: undoImport }] : []);
    } catch (e) {
      messages.error(e, `Could not import "${f.name}": `);
    }
  });

  app.services.help = () => {
    const help = app.doc.getElementById('help-text') as HTMLDetailsElement;
    help.open = true;
    help.scrollIntoView({ block: 'center' });
    help.querySelector('summary')!.focus();
  };

  app.services.newProject = async () => {
    const d = editor.committed;
    if (d.anchors.length && editor.dirty && !(await messages.confirm(`Discard the ${d.anchors.length} anchors and the poses of this project? (Undo brings them back.)`))) return;
    const p = editor.photo;
    if (!editor.commit(emptyDoc(p.width, p.height, p.name))) return;
    editor.select([]);
    editor.dirty = false;
    messages.notice('New project: double-click the source photo to add anchors.');
  };

  app.services.forget = async () => {
    if (!(await messages.confirm('Forget this project? The photo and anchors saved in this browser are deleted (nothing else is stored), and the sample opens. Export the recipe first to keep it.', 'Forget'))) return;
    try {
      await autosave.forget(async () => editor.reset(await openSample()));
    } catch (e) {
      messages.error(e, 'The saved project could not be deleted: ');
      return;
    }
    messages.notice('Forgotten: nothing of that project is stored in this browser any more. This is the sample (it is saved again only when you edit it).');
  };
}
