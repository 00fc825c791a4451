#!/usr/bin/env node
// facewarp command line: the same wasm core as the app, run by Node.
//   facewarp warp --image in.png --from src.json --to dst.json --method piecewise --out out.png
//   facewarp render recipe.json --out frame.png --t 0.5
//   facewarp morph --image a.png --anchors a.json --image2 b.png --anchors2 b.json --t 0.5 --out m.png
import { mkdirSync, readFileSync } from 'node:fs';
import { basename, join } from 'node:path';
import { parseArgs } from 'node:util';
import { loadCoreNode } from '../web/src/core/node.js';
import { CliError } from './errors.js';
import { readImage, writeAtomic, writePng } from './image-io.js';
import { decodeText, LIMITS, photoBesideRecipe, printable, readBounded } from './input.js';
import { frameSource } from '../web/src/worker/source.js';
import { exportOrder, frameFileName, gifLoops, sheetName, spriteGrid, spriteLayout } from '../web/src/worker/export/layout.js';

const usage = (methods, filters) => `usage:
  facewarp --version
  facewarp warp --image IN --from SRC.json --to DST.json [--method M] [--filter F] [--sigma S] [--smoothing L] [--no-pin] --out OUT.png
  facewarp render RECIPE.json [--image IN] [--t T] --out OUT.png       one frame at time T (0…1)
  facewarp render RECIPE.json [--image IN] [--dither none|ordered] --out OUT.gif   the whole animation
  facewarp render RECIPE.json [--image IN] --out DIR/                 every frame as DIR/frame-0000.png …
  facewarp render RECIPE.json [--image IN] --sprite --out SHEET.png   all frames in PNG sheets + SHEET.json layout
  (render: --quiet silences the progress of long renders; --filter F overrides the recipe's; - reads the recipe from stdin;
   a photo of another shape than the recipe's is refused unless --stretch;
   a morph recipe reads its second photo from morph.image.src beside the recipe, or --image2 IN2)
  facewarp morph --image A --anchors A.json --image2 B --anchors2 B.json [--t T] [--method M] [--filter F]
                 [--align scale|face] [--dissolve EASING] [--seconds S] [--recipe-out R.json] --out OUT.png|OUT.gif|DIR/
                 photo A into photo B: one frame at T (default 0.5), or the whole morph (S seconds, default 2)
methods: ${methods}
filters: ${filters}
SRC.json / DST.json: arrays of [x, y] pixel positions (pixel (i, j) has its centre at (i, j))`;

class UsageError extends Error {}

function fail(message, status = 1) {
  process.stderr.write(`facewarp: ${printable(message)}\n`);
  process.exit(status);
}

/** `--quiet` silences progress; errors are always said. */
let quiet = false;

/** "frame 120 of 1000" on stderr, at most once a second (a long render shows it is alive). */
function progress(total) {
  const start = Date.now();
  let last = start;
  const tty = process.stderr.isTTY;
  return {
    step(done) {
      const now = Date.now();
      if (quiet || now - last < 1000) return;
      last = now;
      process.stderr.write(`${tty ? '\r' : ''}facewarp: frame ${done} of ${total} (${((now - start) / 1000).toFixed(0)} s)${tty ? '' : '\n'}`);
    },
    end() {
      if (tty && last !== start && !quiet) process.stderr.write('\n');
    },
  };
}

function readJson(path, what) {
  const text = decodeText(readBounded(path, what, LIMITS.anchors), what, path);
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new CliError('BAD_JSON', `${path} is not valid JSON (${e.message})`);
  }
}

function pointList(value, path) {
  if (!Array.isArray(value)) throw new CliError('BAD_JSON', `${path} must be an array of [x, y] pairs`);
  const flat = new Float64Array(value.length * 2);
  value.forEach((p, i) => {
    if (!Array.isArray(p) || p.length !== 2 || typeof p[0] !== 'number' || typeof p[1] !== 'number') {
      throw new CliError('BAD_JSON', `${path}: entry ${i} must be an [x, y] pair of numbers`);
    }
    flat[2 * i] = p[0];
    flat[2 * i + 1] = p[1];
  });
  return flat;
}

function number(value, name) {
  const x = Number(value);
  if (value === undefined || value === '' || !Number.isFinite(x)) throw new UsageError(`--${name} needs a number, got "${value}"`);
  return x;
}

async function warpCommand(argv) {
  const { values } = parseArgs({
    args: argv,
    options: {
      image: { type: 'string' }, from: { type: 'string' }, to: { type: 'string' },
      method: { type: 'string', default: 'piecewise' }, filter: { type: 'string' }, sigma: { type: 'string' },
      smoothing: { type: 'string' }, 'no-pin': { type: 'boolean', default: false }, out: { type: 'string' },
    },
  });
  for (const k of ['image', 'from', 'to', 'out']) if (!values[k]) throw new UsageError(`missing --${k}`);
  const img = readImage(values.image);
  const src = pointList(readJson(values.from, '--from file'), values.from);
  const dst = pointList(readJson(values.to, '--to file'), values.to);
  if (src.length !== dst.length) {
    throw new CliError('ANCHOR_COUNT_MISMATCH', `${values.from} has ${src.length / 2} points but ${values.to} has ${dst.length / 2}`);
  }
  const core = await loadCoreNode();
  const warper = new core.Warper(img.width, img.height, img.data);
  warper.setPinning(!values['no-pin'], 0);
  warper.setMethod(values.method);
  if (values.filter !== undefined) warper.setFilter(values.filter);
  if (values.sigma !== undefined) warper.setSigma(number(values.sigma, 'sigma'));
  if (values.smoothing !== undefined) warper.setSmoothing(number(values.smoothing, 'smoothing'));
  warper.setAnchors(src, new Float64Array(0));
  const info = warper.render(dst);
  report(info);
  writePng(values.out, img.width, img.height, warper.output());
}

/** What `--out` asks for: one PNG, a GIF, a folder of frames (or, with --sprite, sheets). */
function outputKind(out) {
  if (/\.(mp4|webm|mov|mkv)$/i.test(out)) {
    throw new UsageError('video is made by the app (it encodes with the browser\'s WebCodecs; Node has no video encoder): the command line writes a .gif, .png frames (DIR/) or a --sprite sheet');
  }
  const kind = /\.gif$/i.test(out) ? 'gif' : /\.png$/i.test(out) ? 'png' : out.endsWith('/') ? 'frames' : null;
  if (!kind) throw new UsageError('--out must end in .png (one frame), .gif (the animation) or / (a folder of PNG frames)');
  return kind;
}

function timeOption(value) {
  const t = number(value, 't');
  if (t < 0 || t > 1) throw new UsageError(`--t must be within [0, 1], got ${t}`);
  return t;
}

async function renderCommand(argv) {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: { out: { type: 'string' }, t: { type: 'string', default: '0' }, image: { type: 'string' }, image2: { type: 'string' }, filter: { type: 'string' }, dither: { type: 'string', default: 'ordered' }, sprite: { type: 'boolean', default: false }, quiet: { type: 'boolean', default: false }, stretch: { type: 'boolean', default: false } },
  });
  quiet = values.quiet;
  if (positionals.length !== 1) throw new UsageError('render needs exactly one recipe file');
  if (!values.out) throw new UsageError('missing --out');
  const t = timeOption(values.t);
  const kind = outputKind(values.out);
  const recipePath = positionals[0];
  const text = decodeText(readBounded(recipePath, 'recipe', LIMITS.recipe), 'recipe', recipePath);
  const core = await loadCoreNode();
  const recipe = core.Recipe.parse(text);
  const imagePath = values.image ?? (recipe.imageSrc ? photoBesideRecipe(recipe.imageSrc, recipePath) : null);
  if (!imagePath) throw new UsageError('the recipe names no image.src: give --image');
  let img2 = null;
  if (recipe.isMorph) {
    const path2 = values.image2 ?? (recipe.morphImageSrc ? photoBesideRecipe(recipe.morphImageSrc, recipePath) : null);
    if (!path2) throw new UsageError('the morph recipe names no morph.image.src: give --image2');
    img2 = readImage(path2);
  } else if (values.image2) throw new UsageError('--image2 is for morph recipes (with a morph section); this recipe has none');
  await writeFrames(core, recipe, readImage(imagePath), img2, { ...values, t, kind });
}

/** Render `recipe` on `img` (and `img2`, a morph's second photo) to what `--out` asks for. */
async function writeFrames(core, parsed, img, img2, values) {
  const { t, kind } = values;
  let recipe = parsed;
  const stated = `${recipe.width}×${recipe.height}`;
  // The core's rule (`Recipe.checkShape`): a photo of another shape, unless --stretch.
  if (!values.stretch) {
    try {
      recipe.checkShape(img.width, img.height);
    } catch (e) {
      if (e?.code !== 'ASPECT_MISMATCH') throw e;
      throw new CliError('ASPECT_MISMATCH', `${e.message}. Give the photo the recipe was made for (turned upright: its EXIF orientation is applied), or --stretch to scale across and down separately`);
    }
  }
  if (img.width !== recipe.width || img.height !== recipe.height) recipe = recipe.scaledTo(img.width, img.height);
  let source;
  try {
    const base = frameSource(recipe, img.data, img2 && { width: img2.width, height: img2.height, rgba: img2.data });
    // A frame at t: photo A's pose at t (and, for a morph, the morph at t).
    source = { ...base, render: (t) => base.render(recipe.positionsAt(t), t) };
  } catch (e) {
    // Say when it was the scaling to this photo that brought two anchors together.
    if (stated !== `${img.width}×${img.height}` && (e?.code === 'ANCHORS_TOO_CLOSE' || e?.code === 'BAD_RECIPE')) {
      throw new CliError(e.code, `${e.message}, after scaling the recipe from ${stated} to the photo's ${img.width}×${img.height}: use a larger photo, or a recipe made for this size`);
    }
    throw e;
  }
  if (values.filter !== undefined) source.setFilter(values.filter);
  const times = recipe.frameTimes();
  if (kind === 'png' && values.sprite) {
    // Sheets of at most MAX_SHEET_SIDE a side (layout.js), each written when it is full.
    const n = times.length;
    const grid = spriteGrid(n, img.width, img.height);
    const base = values.out.replace(/\.png$/i, '');
    let sheet = null;
    let current = -1;
    const flush = () => {
      if (sheet) writePng(sheetName(base, current, grid.sheets), grid.sheetWidth, grid.sheetHeight, sheet);
      sheet = null;
    };
    const bar = progress(n);
    for (const k of exportOrder('sprite', n, recipe.playbackOrder())) {
      bar.step(k);
      source.render(times[k]).free();
      const f = source.output();
      const { sheet: s, x, y } = grid.at(k);
      if (s !== current) {
        flush();
        current = s;
        sheet = new Uint8Array(grid.sheetWidth * grid.sheetHeight * 4);
      }
      for (let row = 0; row < img.height; row++) sheet.set(f.subarray(row * img.width * 4, (row + 1) * img.width * 4), ((y + row) * grid.sheetWidth + x) * 4);
    }
    flush();
    bar.end();
    const layout = spriteLayout({ base: basename(base), frameCount: n, width: img.width, height: img.height, fps: recipe.fps, loop: recipe.loopMode, playbackOrder: recipe.playbackOrder() });
    const jsonPath = `${base}.json`;
    const json = new TextEncoder().encode(`${JSON.stringify(layout, null, 2)}\n`);
    writeAtomic(jsonPath, (write) => write(json));
    const sheets = grid.sheets === 1 ? values.out : `${grid.sheets} sheets ${sheetName(base, 0, grid.sheets)} …`;
    process.stderr.write(`facewarp: wrote ${sheets} (${n} frames, ${grid.columns}×${grid.rows} a sheet) and ${jsonPath}\n`);
    return;
  }
  if (kind === 'png') {
    const info = source.render(t);
    report(info);
    writePng(values.out, img.width, img.height, source.output());
    return;
  }
  if (kind === 'frames') {
    mkdirSync(values.out, { recursive: true });
    const bar = progress(times.length);
    for (const k of exportOrder('frames', times.length, recipe.playbackOrder())) {
      bar.step(k);
      source.render(times[k]).free();
      writePng(join(values.out, frameFileName(k)), img.width, img.height, source.output());
    }
    bar.end();
    process.stderr.write(`facewarp: wrote ${times.length} frames to ${values.out}\n`);
    return;
  }
  // GIF: frames in playback order (ping-pong comes back down), one global palette. Each
  // frame is rendered when it is due (ping-pong renders the way back again) and its bytes go
  // straight to the file, so memory stays flat however many frames there are. Like every
  // output, it is written beside its name and renamed at the end: a failure leaves no half
  // file, and never breaks the one that was there.
  const order = exportOrder('gif', times.length, recipe.playbackOrder());
  const gif = new core.GifEncoder(img.width, img.height, source.paletteSource(), values.dither, gifLoops(recipe.loopMode, recipe.loopCount));
  const delay = core.gifDelay(recipe.fps);
  let size = 0;
  const bar = progress(order.length);
  writeAtomic(values.out, (write) => {
    const put = (bytes) => {
      write(bytes);
      size += bytes.length;
    };
    order.forEach((k, i) => {
      bar.step(i);
      source.render(times[k]).free();
      source.addToGif(gif, delay);
      put(gif.takeBytes());
    });
    put(gif.finish());
  });
  bar.end();
  process.stderr.write(`facewarp: wrote ${values.out}: ${order.length} frames, ${img.width}×${img.height}, ${size} bytes\n`);
}

/** Points from an anchors file ([[x, y], …]) as recipe anchors, or positions. */
function readPoints(path, what) {
  const flat = pointList(readJson(path, what), path);
  return Array.from({ length: flat.length / 2 }, (_, i) => [flat[2 * i], flat[2 * i + 1]]);
}

async function morphCommand(argv) {
  const { values } = parseArgs({
    args: argv,
    options: {
      image: { type: 'string' }, anchors: { type: 'string' }, image2: { type: 'string' }, anchors2: { type: 'string' },
      t: { type: 'string', default: '0.5' }, method: { type: 'string' }, filter: { type: 'string' }, align: { type: 'string', default: 'scale' },
      dissolve: { type: 'string', default: 'linear' }, seconds: { type: 'string', default: '2' }, fps: { type: 'string' },
      dither: { type: 'string', default: 'ordered' }, 'recipe-out': { type: 'string' }, out: { type: 'string' }, quiet: { type: 'boolean', default: false },
    },
  });
  quiet = values.quiet;
  for (const k of ['image', 'anchors', 'image2', 'anchors2', 'out']) if (!values[k]) throw new UsageError(`missing --${k}`);
  const t = timeOption(values.t);
  const kind = outputKind(values.out);
  const seconds = number(values.seconds, 'seconds');
  const a = readPoints(values.anchors, '--anchors file');
  const b = readPoints(values.anchors2, '--anchors2 file');
  if (a.length !== b.length) {
    throw new CliError('ANCHOR_COUNT_MISMATCH', `${values.anchors} has ${a.length} points but ${values.anchors2} has ${b.length}: the second photo needs the same anchors, in the same order`);
  }
  const img = readImage(values.image);
  const img2 = readImage(values.image2);
  const core = await loadCoreNode();
  const doc = {
    format: 'facewarp-recipe', version: 1,
    image: { src: basename(values.image), width: img.width, height: img.height },
    ...(values.method ? { method: values.method } : {}),
    anchors: a.map(([x, y]) => ({ x, y })),
    keyframes: [{}, { duration: seconds }],
    ...(values.fps ? { animation: { fps: number(values.fps, 'fps') } } : {}),
    morph: { image: { src: basename(values.image2), width: img2.width, height: img2.height }, anchors: b, align: values.align, dissolve: values.dissolve },
  };
  const recipe = core.Recipe.parse(JSON.stringify(doc));
  if (values['recipe-out']) {
    const bytes = new TextEncoder().encode(`${recipe.toJson()}\n`);
    writeAtomic(values['recipe-out'], (write) => write(bytes));
  }
  await writeFrames(core, recipe, img, img2, { ...values, t, kind, sprite: false });
}

function report(info) {
  const folded = info.foldedTriangles.length;
  if (folded > 0) process.stderr.write(`facewarp: warning: ${folded} triangle(s) fold over\n`);
  if (info.foldPixels > 0) process.stderr.write(`facewarp: warning: the map folds over at ${info.foldPixels} pixel(s)\n`);
  if (info.illConditioned) process.stderr.write(`facewarp: warning: the RBF system is ill-conditioned (condition ${info.condition.toExponential(1)})\n`);
}

// The method list is the core's; without a built core the usage says where to look.
const methodNames = await loadCoreNode().then(
  (core) => core.methodList().map((m, i) => (i === 0 ? `${m.name} (default)` : m.name)).join(', '),
  () => '(build the core to list them: npm run build:wasm)',
);
const filterNames = await loadCoreNode().then(
  (core) => core.filterList().map((f) => (f.default ? `${f.name} (default)` : f.name)).join(', '),
  () => '(build the core to list them: npm run build:wasm)',
);
const USAGE = usage(methodNames, filterNames);

const [command, ...rest] = process.argv.slice(2);
try {
  if (command === 'warp') await warpCommand(rest);
  else if (command === 'render') await renderCommand(rest);
  else if (command === 'morph') await morphCommand(rest);
  else if (command === '--version' || command === '-v') {
    const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8'));
    process.stdout.write(`facewarp ${pkg.version}\n`);
  } else if (command === undefined || command === '--help' || command === '-h') {
    process.stdout.write(`${USAGE}\n`);
    process.exit(command === undefined ? 2 : 0);
  } else throw new UsageError(`unknown command "${command}"`);
} catch (e) {
  if (e instanceof UsageError || e?.code === 'ERR_PARSE_ARGS_UNKNOWN_OPTION' || e?.code === 'ERR_PARSE_ARGS_INVALID_OPTION_VALUE') {
    fail(`${e.message.split('\n')[0]}\n${USAGE}`, 2);
  }
  const code = e?.code ? ` [${e.code}]` : '';
  fail(`error: ${String(e?.message ?? e).split('\n')[0]}${code}`);
}
