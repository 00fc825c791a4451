// The minimal page: opens on the sample photo and its recipe, plays the animation,
// switches warp methods. (The full editor is built on the same pieces.)
import { isCoreError, loadCore, Recipe } from './core/index.ts';
import { decodeUrl } from './render/decode.ts';
import { Player } from './render/player.ts';

const SAMPLE_RECIPE = '/samples/astronaut.recipe.json';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const alertBox = $<HTMLDivElement>('alert');
const status = $<HTMLParagraphElement>('status');
const playBtn = $<HTMLButtonElement>('play');
const methodSel = $<HTMLSelectElement>('method');
const frameInput = $<HTMLInputElement>('frame');
const frameLabel = $<HTMLOutputElement>('frame-label');
const warning = $<HTMLElement>('warning');

function showError(e: unknown): void {
  const msg = e instanceof Error ? e.message : String(e);
  alertBox.textContent = isCoreError(e) ? `${msg} (${e.code})` : msg;
  alertBox.hidden = false;
}

function drawSource(ctx: CanvasRenderingContext2D, image: ImageData, anchors: Float64Array): void {
  ctx.putImageData(image, 0, 0);
  const r = Math.max(2, image.width / 200);
  ctx.lineWidth = Math.max(1, r / 2);
  for (let i = 0; i < anchors.length; i += 2) {
    ctx.beginPath();
    ctx.arc(anchors[i], anchors[i + 1], r, 0, 2 * Math.PI);
    ctx.fillStyle = 'rgba(250, 204, 21, 0.9)';
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.8)';
    ctx.fill();
    ctx.stroke();
  }
}

async function main(): Promise<void> {
  await loadCore();
  const res = await fetch(SAMPLE_RECIPE);
  if (!res.ok) throw new Error(`could not load the sample recipe (HTTP ${res.status})`);
  let recipe = Recipe.parse(await res.text());
  const photoUrl = new URL(recipe.imageSrc ?? '', new URL(SAMPLE_RECIPE, location.href)).href;
  const photo = await decodeUrl(photoUrl);
  if (photo.width !== recipe.width || photo.height !== recipe.height) recipe = recipe.scaledTo(photo.width, photo.height);

  const source = $<HTMLCanvasElement>('source');
  const preview = $<HTMLCanvasElement>('preview');
  for (const c of [source, preview]) {
    c.width = photo.width;
    c.height = photo.height;
  }
  const sctx = source.getContext('2d')!;
  const pctx = preview.getContext('2d')!;
  drawSource(sctx, new ImageData(photo.data, photo.width, photo.height), recipe.sources());
  $('anchor-count').textContent = String(recipe.anchorCount);

  const warper = recipe.createWarper(new Uint8Array(photo.data.buffer, photo.data.byteOffset, photo.data.length));
  const player = new Player(pctx, warper, recipe, {
    onFrame: (k, info) => {
      frameInput.value = String(k);
      frameLabel.textContent = `${k + 1} / ${recipe.frameCount}`;
      const folds = info.foldedTriangles + info.foldPixels;
      warning.hidden = folds === 0;
      warning.textContent = folds ? 'Warning: part of the warp folds over itself.' : '';
    },
    onError: showError,
  });
  frameInput.max = String(recipe.frameCount - 1);
  methodSel.value = recipe.method;

  const setPlaying = (on: boolean) => {
    if (on) player.play();
    else player.pause();
    playBtn.textContent = on ? 'Pause' : 'Play';
    playBtn.setAttribute('aria-pressed', String(on));
  };
  playBtn.addEventListener('click', () => setPlaying(!player.playing));
  methodSel.addEventListener('change', () => {
    const previous = warper.method;
    try {
      warper.setMethod(methodSel.value);
      alertBox.hidden = true;
      player.invalidate();
    } catch (e) {
      showError(e);
      warper.setMethod(previous);
      methodSel.value = previous;
    }
  });
  frameInput.addEventListener('input', () => {
    setPlaying(false);
    player.seek(Number(frameInput.value));
    frameLabel.textContent = `${Number(frameInput.value) + 1} / ${recipe.frameCount}`;
  });

  for (const el of [playBtn, methodSel, frameInput]) el.disabled = false;
  player.show(0);
  const prefersReduced = matchMedia('(prefers-reduced-motion: reduce)').matches;
  setPlaying(!prefersReduced);
  status.textContent = `${recipe.frameCount} frames at ${recipe.fps} fps, ${recipe.loopMode}. Everything runs in this tab; the photo never leaves it.`;
  document.body.dataset.ready = 'true';
}

main().catch((e) => {
  status.textContent = 'The animation could not start.';
  showError(e);
});
