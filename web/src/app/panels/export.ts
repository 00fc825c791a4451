// The export panel: the animation's frame rate, loop and frame count; the output size and
// dithering with a size estimate; GIF, video, PNG frames and sprite sheet made in the
// worker with progress and Cancel; the recipe download; and the Embed dialog.
import type { RecipeDoc } from '../../editor/document.ts';
import { FacewarpError } from '../../errors.ts';
import { pngOf } from '../../photo/png.ts';
import { afterPaint } from '../after-paint.ts';
import type { ExportKind } from '../commands.ts';
import type { AppContext } from '../context.ts';
import { baseName, download } from '../download.ts';
import { estimateGif, estimateText } from '../estimate.ts';
import { PanelDom } from './dom.ts';

const KIND_LABEL: Record<ExportKind, string> = { gif: 'GIF', mp4: 'MP4 video', webm: 'WebM video', frames: 'PNG frames', sprite: 'sprite sheet' };

export function exportPanel(app: AppContext): { update(): void } {
  const { editor, session, messages } = app;
  const dom = new PanelDom(app.doc, 'export');
  const fps = dom.one<HTMLInputElement>('#fps');
  const loop = dom.one<HTMLSelectElement>('#loop');
  const loopCount = dom.one<HTMLInputElement>('#loop-count');
  const frames = dom.one<HTMLInputElement>('#frames');
  const gifSize = dom.one<HTMLSelectElement>('#gif-size');
  const dither = dom.one<HTMLSelectElement>('#dither');
  const webm = dom.one<HTMLButtonElement>('#webm');
  const mp4 = dom.one<HTMLButtonElement>('#mp4');
  const progress = dom.one<HTMLProgressElement>('#gif-progress');
  const cancel = dom.one<HTMLButtonElement>('#gif-cancel');
  const estimate = dom.one('#gif-estimate');
  const embedDialog = dom.one<HTMLDialogElement>('#embed-dialog');
  const embedCode = dom.one<HTMLTextAreaElement>('#embed-code');
  const embedCopy = dom.one<HTMLButtonElement>('#embed-copy');
  const embedFiles = dom.one<HTMLButtonElement>('#embed-files');
  const embedZip = dom.one<HTMLButtonElement>('#embed-zip');
  const embedZipStatus = dom.one('#embed-zip-status');
  let exporting: { cancel: () => void } | null = null;
  const share = dom.one<HTMLButtonElement>('#share');
  /** The last export's files, offered to the system's share sheet where there is one (phones). */
  let lastFiles: File[] = [];
  share.addEventListener('click', () => {
    void navigator.share({ files: lastFiles, title: lastFiles[0]?.name }).catch((e: unknown) => {
      if ((e as { name?: string }).name !== 'AbortError') messages.error(e, 'Sharing failed: ');
    });
  });

  // The download bar sticks to the bottom of the window: the page keeps what has the
  // keyboard's focus above it (scroll-padding, app.css), as tall as the bar is now (it wraps
  // on a phone, and a tip may join it). A control scrolled to by Tab had sat under it.
  const bar = app.doc.querySelector<HTMLElement>('.action-bar');
  if (bar && typeof ResizeObserver === 'function') {
    new ResizeObserver(() => app.doc.documentElement.style.setProperty('--action-bar-height', `${bar.offsetHeight}px`)).observe(bar);
  }

  function longSide(): number {
    const long = Math.max(editor.photo.width, editor.photo.height);
    const want = Number(gifSize.value);
    return want > 0 ? Math.min(want, long) : long;
  }

  function updateEstimate(): void {
    const r = session.recipe;
    if (!r) return;
    estimate.textContent = estimateText(estimateGif(editor.committed, editor.photo, longSide(), r.playbackOrder().length, dither.value as 'none' | 'ordered'));
  }

  function update(): void {
    const d = editor.committed;
    fps.value = String(d.animation?.fps ?? 25);
    frames.value = d.animation?.frames ? String(d.animation.frames) : '';
    loop.value = d.animation?.loop ?? 'loop';
    loopCount.value = d.animation?.loopCount ? String(d.animation.loopCount) : '';
    loopCount.disabled = loop.value === 'once';
    updateEstimate();
  }

  const refuse = (message: string) => {
    messages.error(new FacewarpError('BAD_INPUT', message));
    update();
  };
  const setAnimation = (patch: NonNullable<RecipeDoc['animation']>) => {
    const d = editor.committed;
    editor.commit({ ...d, animation: { ...d.animation, ...patch } });
  };

  fps.addEventListener('change', () => {
    const v = Math.round(Number(fps.value));
    if (!(v >= 1 && v <= 50)) refuse('the frame rate must be between 1 and 50 frames per second (GIF delays below 2 cs are slowed down by browsers)');
    else setAnimation({ fps: v });
  });
  loop.addEventListener('change', () => setAnimation({ loop: loop.value as 'once' | 'loop' | 'ping-pong' }));
  loopCount.addEventListener('change', () => {
    const v = loopCount.value.trim() === '' ? 0 : Math.round(Number(loopCount.value));
    if (!(v >= 0 && v <= 1000)) refuse('the loop count must be between 0 (forever) and 1000');
    else setAnimation({ loopCount: v });
  });
  frames.addEventListener('change', () => {
    if (frames.value.trim() === '') {
      const { frames: _f, ...rest } = editor.committed.animation ?? {};
      editor.commit({ ...editor.committed, animation: rest });
      return;
    }
    const v = Number(frames.value);
    if (!(v >= 1 && v <= 1000)) refuse('the frame count must be between 1 and 1000');
    else setAnimation({ frames: Math.round(v) });
  });
  gifSize.addEventListener('change', updateEstimate);
  dither.addEventListener('change', updateEstimate);

  async function runExport(kind: ExportKind): Promise<void> {
    if (exporting) return;
    const { doc: d, photo } = editor.project;
    const job = session.exportAnimation({ kind, recipe: JSON.stringify(d), size: longSide(), dither: dither.value as 'none' | 'ordered', name: baseName(photo.name) }, (v) => {
      progress.value = v;
      progress.textContent = `${Math.round(v * 100)} %`;
    });
    exporting = job;
    app.commands.refresh();
    progress.value = 0;
    progress.hidden = false;
    cancel.hidden = false;
    messages.status(`Making the ${KIND_LABEL[kind]}…`);
    try {
      const res = await job.done;
      if (!res) {
        messages.status('Export cancelled.');
        return;
      }
      for (const f of res.files) download(f.name, f.type, f.bytes);
      lastFiles = res.files.map((f) => new File([f.bytes], f.name, { type: f.type }));
      share.hidden = !(typeof navigator.canShare === 'function' && navigator.canShare({ files: lastFiles }));
      const size = res.files.reduce((n, f) => n + (f.bytes instanceof Blob ? f.bytes.size : f.bytes.byteLength), 0);
      messages.status(`Saved ${res.files.map((f) => f.name).join(' and ')}: ${res.frames} frames, ${res.width}×${res.height}, ${Math.round(size / 1024)} KB.`);
    } catch (e) {
      if (await session.recoverFrom(e)) {
        messages.notice(`The render engine stopped while making the ${KIND_LABEL[kind]}; it was restarted and your project is intact. Try the export again.`);
        messages.status('Export stopped.');
      } else messages.error(e, `The ${KIND_LABEL[kind]} could not be made: `);
    } finally {
      exporting = null;
      app.commands.refresh();
      progress.hidden = true;
      cancel.hidden = true;
    }
  }

  /** The document as a file beside its photos named `photo` (and `photo2`, a morph's). */
  function recipeText(photo: string, photo2: string | undefined): string {
    const d = editor.committed;
    const morph = d.morph && { ...d.morph, image: { ...d.morph.image, ...(photo2 ? { src: photo2 } : {}) } };
    return `${JSON.stringify({ ...d, image: { ...d.image, src: photo }, ...(morph ? { morph } : {}) }, null, 2)}\n`;
  }

  function exportRecipe(): void {
    const { photo, photo2 } = editor.project;
    const text = recipeText(photo.name, photo2?.name);
    download(`${baseName(photo.name)}.recipe.json`, 'application/json', new TextEncoder().encode(text).buffer as ArrayBuffer);
    editor.dirty = false;
  }

  // ------------------------------------------------------------ embed

  function embedNames(): { photo: string; photo2?: string; recipe: string } {
    const base = baseName(editor.photo.name).replace(/[^\w.-]+/g, '-') || 'facewarp';
    const second = editor.committed.morph && editor.photo2 ? { photo2: `${base}-second.png` } : {};
    return { photo: `${base}.png`, ...second, recipe: `${base}.recipe.json` };
  }

  /** The photos and the recipe an embedding needs, by file name. */
  async function embedFilesOf(n: ReturnType<typeof embedNames>): Promise<[string, Uint8Array, string][]> {
    const { photo, photo2 } = editor.project;
    const png = async (p: typeof photo) => new Uint8Array(await (await pngOf(p)).arrayBuffer());
    return [
      [n.recipe, new TextEncoder().encode(recipeText(n.photo, n.photo2)), 'application/json'],
      [n.photo, await png(photo), 'image/png'],
      ...(n.photo2 && photo2 ? [[n.photo2, await png(photo2), 'image/png'] as [string, Uint8Array, string]] : []),
    ];
  }

  function embedSnippet(): string {
    const n = embedNames();
    const loopAttr = editor.committed.animation?.loop === 'once' ? '' : ' loop';
    return `<script type="module" src="face-warp.js"></script>\n<face-warp src="${n.photo}" recipe="${n.recipe}" autoplay${loopAttr}></face-warp>`;
  }

  embedCopy.addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(embedCode.value);
      embedCopy.textContent = 'Copied';
    } catch {
      // Clipboard permission refused: leave the text selected for Ctrl+C.
      embedCode.select();
      embedCopy.textContent = 'Press Ctrl+C to copy';
    }
    setTimeout(() => (embedCopy.textContent = 'Copy snippet'), 2000);
  });
  /** The widget's files, as this site serves them beside the app (dist/widget/). */
  const WIDGET_FILES: [string, string][] = [['face-warp.js', 'javascript'], ['face-warp.worker.js', 'javascript'], ['facewarp_core_bg.wasm', 'wasm']];

  embedZip.addEventListener('click', async () => {
    const n = embedNames();
    embedZip.disabled = true;
    embedZipStatus.textContent = 'Making the zip…';
    try {
      const { strToU8, zipSync } = await import('fflate');
      // What shows inside the element until it runs (its light DOM, not shown once the
      // element is defined): the photo, so a page opened where the widget cannot run (from
      // disk, file://: browsers run no module scripts there) shows the still photo, not
      // nothing. (No text: it would flash on every page until the widget's script came.)
      const fallback = `<img src="${n.photo}" alt="" title="The animation plays when this page is opened from a web server">`;
      const page = `<!doctype html>\n<meta charset="utf-8" />\n<title>${n.photo}</title>\n${embedSnippet().replace('></face-warp>', `>${fallback}</face-warp>`)}\n`;
      const files: Record<string, Uint8Array> = { 'index.html': strToU8(page) };
      for (const [name, bytes] of await embedFilesOf(n)) files[name] = bytes;
      const widget: Record<string, Uint8Array> = {};
      for (const [name, kind] of WIDGET_FILES) {
        const res = await fetch(new URL(`widget/${name}`, document.baseURI)).catch(() => null);
        // A development server answers unknown paths with the app's page: not the file.
        if (!res?.ok || !(res.headers.get('content-type') ?? '').includes(kind)) break;
        widget[name] = new Uint8Array(await res.arrayBuffer());
      }
      const complete = Object.keys(widget).length === WIDGET_FILES.length;
      if (complete) Object.assign(files, widget);
      download(`${n.photo.replace(/\.png$/, '')}-embed.zip`, 'application/zip', zipSync(files, { level: 6 }).buffer as ArrayBuffer);
      embedZipStatus.textContent = complete
        ? 'Saved: unzip it into any folder of your site; index.html shows the widget (opened from disk, not a web server, it shows the still photo: browsers run no module scripts from files).'
        : `Saved the photo${n.photo2 ? 's' : ''}, the recipe and a page. This server does not serve the widget’s files (npm run build makes them, in dist/widget/): add face-warp.js, face-warp.worker.js and facewarp_core_bg.wasm beside them.`;
    } catch (e) {
      embedZipStatus.textContent = '';
      messages.error(e, 'The zip could not be made: ');
    } finally {
      embedZip.disabled = false;
    }
  });

  embedFiles.addEventListener('click', async () => {
    for (const [name, bytes, type] of await embedFilesOf(embedNames())) download(name, type, bytes.buffer as ArrayBuffer);
  });

  // Each video format only where WebCodecs can encode it (feature-detected, hidden
  // otherwise; the export itself checks again at its size).
  // (Asked once the first frame is on the screen: the question takes the page's thread
  // 50–60 ms here, so it waits for the frame's paint.)
  if (typeof VideoEncoder !== 'undefined') {
    const off = session.on('rendered', () => {
      off();
      afterPaint(() => {
        for (const [button, codec] of [[webm, 'vp09.00.10.08'], [mp4, 'avc1.42001f']] as const) {
          VideoEncoder.isConfigSupported({ codec, width: 512, height: 512, bitrate: 4e6, framerate: 25 })
            .then((r) => { button.hidden = !r.supported; })
            .catch(() => {});
        }
      });
    });
  }

  app.services.runExport = runExport;
  app.services.exporting = () => exporting !== null;
  app.services.cancelExport = () => exporting?.cancel();
  app.services.exportRecipe = exportRecipe;
  app.services.embed = () => {
    const n = embedNames();
    dom.one('#embed-photo-name').textContent = n.photo2 ? `${n.photo} and ${n.photo2}` : n.photo;
    dom.one('#embed-recipe-name').textContent = n.recipe;
    embedZipStatus.textContent = '';
    embedCode.value = embedSnippet();
    embedDialog.showModal();
    embedCode.select();
  };
  editor.on('change', update);
  session.on('source', updateEstimate);
  return { update };
}
