#!/usr/bin/env node
// npm run bench [-- --json FILE] [-- --only PARTS]: speed and size figures, measured in one run on this
// machine, printed as tables. Medians of repeated runs after warm-up. Nothing here is a test.
// One file of about 900 lines: every figure comes from the same run and shares its helpers
// (the photo, the anchors, the timing, the page's hooks), and each part says what it measures.
import { execFileSync, spawn } from 'node:child_process';
import { mkdirSync, readFileSync, readdirSync, statSync, writeFileSync, mkdtempSync } from 'node:fs';
import { cpus, tmpdir } from 'node:os';
import { dirname, join, resolve as resolvePath } from 'node:path';
import { gzipSync } from 'node:zlib';
import { PNG } from 'pngjs';
import { chromium } from '@playwright/test';
import { GifReader } from 'omggif';
import { loadCoreNode } from '../web/src/core/node.js';

const root = new URL('..', import.meta.url).pathname;
const jsonOut = process.argv.includes('--json') ? process.argv[process.argv.indexOf('--json') + 1] : null;
const results = { machine: {}, core: [], browser: {}, sizes: {}, scaling: { side: [], anchors: [] } };

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
// Warm-up runs at least `warm` times and for at least `warmMs`: each case starts a fresh
// wasm instance, whose code V8 first runs from its baseline compiler and swaps for the
// optimised code only after a while; timing before that measures the compiler, not the warp.
// The median is then taken over at least `runs` runs and at least `minMs` of them, so a
// short burst of other work on the machine cannot make up half the samples.
function time(fn, { warm = 3, runs = 15, warmMs = 300, minMs = 400 } = {}) {
  const t0 = performance.now();
  for (let i = 0; i < warm || performance.now() - t0 < warmMs; i++) fn();
  const ts = [];
  const t1 = performance.now();
  for (let i = 0; i < runs || performance.now() - t1 < minMs; i++) {
    const t = performance.now();
    fn();
    ts.push(performance.now() - t);
  }
  return median(ts);
}

/**
 * `fn` run with this process (each of its threads) and the processes it starts held to one
 * CPU (`taskset`, where there is one), given that CPU's number (null when not held). On this
 * machine's two virtual CPUs, one can run at half the other's speed for seconds at a time
 * (measured: the general path 2.3–2.5 ms in one stretch, 4.3–5.6 in the next, within one
 * process; JS loops slowed by 1.5–1.8 × at the same moments), and Python's remap and Node's
 * warp, each on its own CPU, then saw different machines: alternated but unpinned, the
 * ratio read 0.95–2.50 over forty pairs; both on one CPU, 1.08–1.74.
 */
async function onOneCpu(fn) {
  let was = null;
  try {
    was = execFileSync('taskset', ['-cp', String(process.pid)], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).split(':').pop().trim();
    execFileSync('taskset', ['-a', '-cp', String(cpus().length - 1), String(process.pid)], { stdio: 'ignore' });
  } catch {
    was = null;
  }
  try {
    return await fn(was === null ? null : cpus().length - 1);
  } finally {
    if (was !== null) execFileSync('taskset', ['-a', '-cp', was, String(process.pid)], { stdio: 'ignore' });
  }
}

/** OpenCV's remap through the identity map, measured on request by a Python process kept
 * running (`scripts/opencv_remap.py --serve`): `measure()` resolves to the median ms of 15
 * runs, taken now. Null when Python with OpenCV is not there. */
async function remapIdentityServer() {
  let py;
  try {
    py = spawn('python3', [join(root, 'scripts/opencv_remap.py'), '1024', '--serve'], { stdio: ['pipe', 'pipe', 'ignore'] });
  } catch {
    return null;
  }
  const lines = [];
  const waiting = [];
  let buf = '';
  py.stdout.setEncoding('utf8');
  py.stdout.on('data', (chunk) => {
    buf += chunk;
    for (let i; (i = buf.indexOf('\n')) >= 0;) {
      const line = buf.slice(0, i);
      buf = buf.slice(i + 1);
      const w = waiting.shift();
      if (w) w(line);
      else lines.push(line);
    }
  });
  const next = () => new Promise((resolve) => {
    if (lines.length) resolve(lines.shift());
    else waiting.push(resolve);
  });
  const ended = new Promise((resolve) => py.on('close', () => resolve(null)));
  py.on('error', () => {});
  const hello = await Promise.race([next(), ended]);
  if (!hello) return null;
  return {
    measure: async () => {
      py.stdin.write('\n');
      return JSON.parse(await next());
    },
    close: () => py.stdin.end(),
  };
}

/** The sample photo scaled (nearest) to side × side. */
function photo(side) {
  const p = PNG.sync.read(readFileSync(join(root, 'tests/fixtures/astronaut.png')));
  const out = new Uint8Array(side * side * 4);
  for (let y = 0; y < side; y++) for (let x = 0; x < side; x++) {
    const sx = Math.floor((x * p.width) / side);
    const sy = Math.floor((y * p.height) / side);
    out.set(p.data.subarray((sy * p.width + sx) * 4, (sy * p.width + sx) * 4 + 4), (y * side + x) * 4);
  }
  return out;
}

/** n face-like anchors (a jittered ellipse grid over the face) and an expression-like move. */
function anchors(n, side) {
  const s = side / 512;
  const src = [];
  const dst = [];
  let seed = 7;
  const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const cols = Math.ceil(Math.sqrt(n * 1.3));
  for (let i = 0; src.length < 2 * n; i++) {
    const gx = (i % cols) / (cols - 1);
    const gy = Math.floor(i / cols) / (cols - 1);
    const x = 170 + 110 * gx + (rnd() - 0.5) * 3;
    const y = 70 + 120 * gy + (rnd() - 0.5) * 3;
    src.push(x * s, y * s);
    const lip = Math.exp(-((y - 145) ** 2) / 200);
    const brow = Math.exp(-((y - 90) ** 2) / 150);
    dst.push((x + (x - 224) * 0.08 * lip) * s, (y - 3 * lip - 5 * brow + 3 * Math.exp(-((y - 170) ** 2) / 200)) * s);
  }
  return { src: new Float64Array(src), dst: new Float64Array(dst) };
}

const freshCore = () => loadCoreNode({ fresh: true });

async function coreBench() {
  const core = await loadCoreNode();
  // The floor: copying one 1024² RGBA frame inside wasm (the copy of 4 MiB source bytes is
  // made once, then copied 20 times).
  {
    const bytes = 1024 * 1024 * 4;
    const one = time(() => core.copyBaseline(bytes, 1), { warm: 2, runs: 7 });
    const many = time(() => core.copyBaseline(bytes, 21), { warm: 2, runs: 7 });
    results.memcpyMs = (many - one) / 20;
  }
  for (const side of [512, 1024]) {
    const img = photo(side);
    for (const n of [20, 68, 150]) {
      const { src, dst } = anchors(n, side);
      for (const method of ['piecewise', 'rbf']) {
        const c = await freshCore();
        const w = new c.Warper(side, side, img);
        w.setMethod(method);
        w.setAnchors(src, new Float64Array(0));
        const ms = time(() => w.render(dst).free());
        const row = { where: 'wasm (Node)', method, side, anchors: n, ms, mpixPerS: (side * side) / ms / 1000, wasmMemoryMB: c.memory.buffer.byteLength / 2 ** 20 };
        if (method === 'rbf') {
          // Step-wise: the fit alone, fit + field (support box, error-bounded grid), the whole frame.
          const fit = time(() => w.rbfStage(dst, 0));
          const field = time(() => w.rbfStage(dst, 1));
          row.steps = { fitMs: fit, fieldMs: Math.max(0, field - fit), resampleMs: Math.max(0, ms - field), supportPx: w.rbfStage(dst, 1) };
        }
        results.core.push(row);
        w.free();
      }
    }
  }
  // The realistic case: the sample recipe at 1024² (only the face moves; hair, neck and
  // border anchors hold still, so their triangles and the background cost nothing).
  const big = photo(1024);
  const r = core.Recipe.parse(readFileSync(join(root, 'public/samples/astronaut.recipe.json'), 'utf8')).scaledTo(1024, 1024);
  for (const method of ['piecewise', 'rbf', 'rbf-paper']) {
    const w = r.createWarper(big);
    w.setMethod(method);
    const dst = r.positionsAt(1);
    const ms = time(() => w.render(dst).free());
    results.core.push({ where: 'wasm (Node)', method: `${method}*`, side: 1024, anchors: r.anchorCount, ms, mpixPerS: (1024 * 1024) / ms / 1000 });
    w.free();
  }
  // The hard case for piecewise: nothing near the identity. A 12×12 grid over the whole
  // frame, every anchor moved by a wave of up to 12 px, so no span steps one pixel per pixel
  // and every pixel takes the general path (per-pixel positions and weights).
  {
    const src = [], dst = [];
    for (let j = 1; j <= 12; j++) for (let i = 1; i <= 12; i++) {
      const x = (i * 1023) / 13, y = (j * 1023) / 13;
      src.push(x, y);
      dst.push(x + 12 * Math.sin(y / 90 + i), y + 12 * Math.cos(x / 70 + j));
    }
    const w = new core.Warper(1024, 1024, big);
    w.setMethod('piecewise');
    // Bilinear, as OpenCV's remap INTER_LINEAR it is compared with (the filters row below
    // has bicubic, the default, against INTER_CUBIC).
    w.setFilter('bilinear');
    w.setAnchors(new Float64Array(src), new Float64Array(0));
    const d = new Float64Array(dst);
    // Alternated with OpenCV's remap through the identity map (the baseline it is held to)
    // when Python with OpenCV is present: five rounds of each, side by side and on one CPU
    // (`onOneCpu`), so a moment of the machine's weighs on both.
    const { rounds, remap, cpu } = await onOneCpu(async (cpu) => {
      const cv = await remapIdentityServer();
      const rounds = [];
      for (let k = 0; k < (cv ? 5 : 1); k++) {
        const ms = time(() => w.render(d).free());
        rounds.push({ ms, remapMs: cv ? await cv.measure() : null });
      }
      cv?.close();
      return { rounds, remap: cv !== null, cpu };
    });
    const ms = median(rounds.map((r) => r.ms));
    results.core.push({ where: 'wasm (Node)', method: 'piecewise†', side: 1024, anchors: 144, ms, mpixPerS: (1024 * 1024) / ms / 1000 });
    if (remap) results.generalPath = { ms, remapIdentityMs: median(rounds.map((r) => r.remapMs)), rounds, cpu };
    w.free();
  }
  // The resampling filters at 1024², 68 face-like anchors moving (bicubic is the default),
  // beside OpenCV's remap (one thread, a map moving every pixel by a fraction) measured in
  // the same run when Python with OpenCV is present.
  results.filters = [];
  // (On one CPU, both sides, as the general path is.)
  await onOneCpu(async () => {
    const { src, dst } = anchors(68, 1024);
    for (const method of ['piecewise', 'smooth', 'rbf']) for (const f of core.filterList()) {
      const w = new core.Warper(1024, 1024, big);
      w.setMethod(method);
      w.setFilter(f.name);
      w.setAnchors(src, new Float64Array(0));
      results.filters.push({ method, filter: f.name, ms: time(() => w.render(dst).free()) });
      w.free();
    }
    try {
      results.opencvRemap = JSON.parse(execFileSync('python3', [join(root, 'scripts/opencv_remap.py'), '1024'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
    } catch (e) {
      results.opencvRemap = null;
    }
  });
  results.kernel = core.kernelSelfTest(10_000);
  // The CLI's PNG encoding (pngjs) of a warped 1024² frame: what a frame folder or a sprite
  // sheet spends per frame besides the warp.
  {
    const r = core.Recipe.parse(readFileSync(join(root, 'public/samples/astronaut.recipe.json'), 'utf8')).scaledTo(1024, 1024);
    const w = r.createWarper(photo(1024));
    w.render(r.positionsAt(1)).free();
    const png = new PNG({ width: 1024, height: 1024 });
    png.data = Buffer.from(w.output());
    results.pngEncodeMs = time(() => PNG.sync.write(png), { warm: 1, runs: 5, warmMs: 0, minMs: 0 });
    results.pngWarpMs = time(() => w.render(r.positionsAt(0.7)).free(), { warm: 2, runs: 9 });
    w.free();
    r.free();
  }
  const mem = core.memory.buffer.byteLength / 2 ** 20;
  results.core.peakWasmMemoryMB = mem;
  // How time grows with the work: image side, anchor count.
  results.scaling = { ...results.scaling, side: [], anchors: [] };
  for (const side of [256, 512, 1024, 2048]) {
    const img = photo(side);
    const { src, dst } = anchors(68, side);
    for (const method of ['piecewise', 'rbf']) {
      const w = new core.Warper(side, side, img);
      w.setMethod(method);
      w.setAnchors(src, new Float64Array(0));
      results.scaling.side.push({ method, x: side, ms: time(() => w.render(dst).free(), { warm: 1, runs: 5 }) });
      w.free();
    }
  }
  // The triangulation alone (setAnchors + triangles) and the RBF solve alone (one fit and a
  // single-point evaluation), for 68 and 500 anchors.
  results.solve = [];
  for (const n of [68, 500]) {
    const { src, dst } = anchors(n, 1024);
    const w = new core.Warper(1024, 1024, photo(1024));
    results.solve.push({ anchors: n, step: 'triangulation', ms: time(() => { w.setAnchors(src, new Float64Array(0)); w.triangles(); }) });
    w.setMethod('rbf');
    results.solve.push({ anchors: n, step: 'rbf solve', ms: time(() => w.mapPoint(dst, 512, 512), { warm: 1, runs: 5 }) });
    w.free();
  }
  const img512 = photo(512);
  for (const n of [10, 50, 100, 200, 500]) {
    const { src, dst } = anchors(n, 512);
    for (const method of ['piecewise', 'rbf']) {
      const w = new core.Warper(512, 512, img512);
      w.setMethod(method);
      try {
        w.setAnchors(src, new Float64Array(0));
        results.scaling.anchors.push({ method, x: n, ms: time(() => w.render(dst).free(), { warm: 1, runs: 5 }) });
      } catch (e) {
        results.scaling.anchors.push({ method, x: n, ms: null, error: e.code });
      }
      w.free();
    }
  }
}

/** 30 frames of a real warp of the sample photo at 512², encoded as one GIF. */
/** How GIF export time and wasm memory grow with the frame count (256², streamed). */
async function framesBench() {
  results.scaling.frames = [];
  for (const n of [10, 30, 100, 300]) {
    // A fresh instance per count, so its memory is this export's own; the file streams out
    // of wasm frame by frame (takeBytes), as the app's worker does.
    const core = await freshCore();
    const img = photo(256);
    const r = core.Recipe.parse(readFileSync(join(root, 'public/samples/astronaut.recipe.json'), 'utf8')).scaledTo(256, 256);
    const w = r.createWarper(img);
    const t = performance.now();
    const g = new core.GifEncoder(256, 256, img, 'none', 0);
    let bytes = 0;
    for (let k = 0; k < n; k++) {
      w.render(r.positionsAt(k / (n - 1))).free();
      g.addFrame(w.output(), 4);
      bytes += g.takeBytes().length;
    }
    bytes += g.finish().length;
    g.free();
    results.scaling.frames.push({ method: 'piecewise', x: n, ms: performance.now() - t, bytes, wasmMemoryMB: core.memory.buffer.byteLength / 2 ** 20 });
  }
}

async function gifBench() {
  const core = await loadCoreNode();
  const img = photo(512);
  const r = core.Recipe.parse(readFileSync(join(root, 'public/samples/astronaut.recipe.json'), 'utf8'));
  const w = r.createWarper(img);
  const frames = [];
  for (let k = 0; k < 30; k++) {
    w.render(r.positionsAt(k / 29)).free();
    frames.push(w.output());
  }
  for (const dither of ['none', 'ordered']) {
    let bytes = 0;
    const ms = time(() => {
      const g = new core.GifEncoder(512, 512, img, dither, 0);
      for (const f of frames) g.addFrame(f, 4);
      bytes = g.finish().length;
      g.free();
    }, { warm: 1, runs: 5 });
    // Quality: PSNR of the decoded GIF against the frames it was made from (RGB).
    const g = new core.GifEncoder(512, 512, img, dither, 0);
    for (const f of frames) g.addFrame(f, 4);
    const file = g.finish();
    g.free();
    const reader = new GifReader(file);
    const px = new Uint8Array(512 * 512 * 4);
    let se = 0, count = 0;
    for (let k = 0; k < 30; k++) {
      reader.decodeAndBlitFrameRGBA(k, px);
      for (let i = 0; i < px.length; i += 4) for (let c = 0; c < 3; c++) { const d = px[i + c] - frames[k][i + c]; se += d * d; count++; }
    }
    const psnr = 10 * Math.log10((255 * 255) / (se / count));
    results.gif = results.gif ?? [];
    results.gif.push({ frames: 30, side: 512, dither, ms, bytes, psnr });
  }
  // The baseline the issue names: Pillow's adaptive palette on the same frames, if present.
  try {
    const dir = mkdtempSync(join(tmpdir(), 'fw-gif-'));
    const rawPath = join(dir, 'frames.rgba');
    writeFileSync(rawPath, Buffer.concat(frames.map((f) => Buffer.from(f))));
    const out = execFileSync('python3', [join(root, 'scripts/pillow_gif.py'), rawPath, '512', '512', '30'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
    results.gifPillow = JSON.parse(out);
  } catch (e) {
    results.gifPillow = null;
    results.gifPillowError = String(e.message ?? e).split('\n')[0];
  }
}

function nativeBench() {
  try {
    const out = execFileSync('cargo', ['run', '--quiet', '--release', '--example', 'timing', '--', '1024'], { cwd: join(root, 'wasm-core'), encoding: 'utf8' });
    for (const line of out.trim().split('\n')) {
      const m = /^(\S+)\s+([\d.]+) ms/.exec(line.trim());
      if (m && m[1] !== 'raw') results.core.push({ where: 'native', method: m[1], side: 1024, anchors: 68, ms: Number(m[2]), mpixPerS: 1024 * 1024 / Number(m[2]) / 1000 });
    }
  } catch (e) {
    console.error('native timing failed:', e.message);
  }
}

function sizes() {
  execFileSync('npm', ['run', '--silent', 'build:web'], { cwd: root, stdio: 'ignore' });
  const file = (p) => readFileSync(join(root, p));
  const widgetJs = file('dist/widget/face-warp.js');
  const widgetWorker = file('dist/widget/face-warp.worker.js');
  const single = file('dist/widget/face-warp.single.js');
  // The app's worker and the export code it loads only when an export starts (the chunks
  // under worker/export/ and the muxer, zip and sinks they import): the widget's worker
  // must carry none of it.
  const assets = readdirSync(join(root, 'dist/assets'));
  const appWorker = assets.filter((f) => f.startsWith('render.worker') && f.endsWith('.js')).map((f) => file(`dist/assets/${f}`));
  const exportChunks = assets.filter((f) => /^(run|gif|webm|frames|sprite|layout|pixels|browser)-.*\.js$/.test(f)).map((f) => file(`dist/assets/${f}`));
  const total = (bufs) => bufs.reduce((n, b) => n + b.length, 0);
  const gz = (bufs) => bufs.reduce((n, b) => n + gzipSync(b, { level: 9 }).length, 0);
  results.widgetSizes = {
    moduleBytes: widgetJs.length + widgetWorker.length, moduleGzip: gzipSync(widgetJs, { level: 9 }).length + gzipSync(widgetWorker, { level: 9 }).length,
    workerBytes: widgetWorker.length, workerGzip: gzipSync(widgetWorker, { level: 9 }).length,
    appWorkerBytes: total(appWorker), exportCodeBytes: total(exportChunks), exportCodeGzip: gz(exportChunks),
    singleFileBytes: single.length, singleFileGzip: gzipSync(single, { level: 9 }).length,
  };
  const dir = join(root, 'dist', 'assets');
  // What the first load fetches (app JS + the core's wasm) against what only "Find face"
  // fetches (the face-api chunk, its tfjs wasm and the weights in dist/face/).
  let js = 0, jsGz = 0, wasm = 0, wasmGz = 0, face = 0, faceGz = 0;
  for (const f of readdirSync(dir)) {
    const b = readFileSync(join(dir, f));
    const gz = gzipSync(b, { level: 9 }).length;
    if (f.startsWith('face-api') || f.startsWith('detect-')) { face += b.length; faceGz += gz; continue; }
    if (f.endsWith('.js')) { js += b.length; jsGz += gz; }
    if (f.endsWith('.wasm')) { wasm += b.length; wasmGz += gz; }
  }
  let model = 0, modelGz = 0;
  for (const f of readdirSync(join(root, 'dist', 'face'))) {
    if (f.includes('threaded') || f === 'tfjs-backend-wasm.wasm' || f.endsWith('.txt')) continue; // not fetched when SIMD is there
    const b = readFileSync(join(root, 'dist', 'face', f));
    model += b.length; modelGz += gzipSync(b, { level: 9 }).length;
  }
  results.faceSizes = { codeBytes: face, codeGzip: faceGz, modelBytes: model, modelGzip: modelGz };
  // What the app's first load really fetches: the scripts index.html names (and preloads),
  // the app's worker and the wasm; exports, Find face and the example page's widget load
  // their own chunks later or elsewhere.
  const html = readFileSync(join(root, 'dist', 'index.html'), 'utf8');
  const first = [...html.matchAll(/(?:src|href)="\/assets\/([^"]+\.js)"/g)].map((m) => m[1]);
  first.push(...readdirSync(dir).filter((f) => f.startsWith('render.worker') && f.endsWith('.js')));
  let firstJs = 0, firstJsGz = 0;
  for (const f of first) {
    const b = readFileSync(join(dir, f));
    firstJs += b.length;
    firstJsGz += gzipSync(b, { level: 9 }).length;
  }
  results.sizes = { appJsBytes: js, appJsGzip: jsGz, wasmBytes: wasm, wasmGzip: wasmGz, firstJsBytes: firstJs, firstJsGzip: firstJsGz };
}

/** Resident memory (MB) of the headless Chromium's renderer processes: the tab and its workers. */
function rendererMB() {
  let kb = 0;
  for (const pid of readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      const cmd = readFileSync(`/proc/${pid}/cmdline`, 'utf8');
      if (!cmd.includes('--type=renderer') || !cmd.includes('playwright')) continue;
      const m = /VmRSS:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
      if (m) kb += Number(m[1]);
    } catch {
      // The process ended meanwhile.
    }
  }
  return kb / 1024;
}

/**
 * A 3-second drag scripted inside the page (one pointermove per animation frame), so the
 * figure measures the app, not the round trips of the test driver: the frames shown per
 * second (animation frames that found a new frame on the preview, two drawn between the same
 * two paints showing as one; from the first shown to the last), how long the first took to
 * come (ms after the first move), the frames drawn and the pointer moves per second, and the
 * sizes the preview was shown at (frames per size).
 */
async function scriptedDrag(page, method) {
  await page.getByLabel('Warp method').selectOption(method);
  await page.waitForTimeout(500);
  const { frames, shownAt, secs, moves, sizes } = await page.evaluate(() => new Promise((resolve) => {
    const handle = [...document.querySelectorAll('[data-view="destination"] [data-anchor]')][20];
    const vp = handle.closest('.viewport');
    const preview = document.getElementById('preview');
    const r = handle.getBoundingClientRect();
    const x0 = r.left + r.width / 2, y0 = r.top + r.height / 2;
    const ev = (type, x, y, target) => target.dispatchEvent(new PointerEvent(type, { bubbles: true, cancelable: true, pointerId: 7, pointerType: 'mouse', isPrimary: true, clientX: x, clientY: y, button: 0, buttons: type === 'pointerup' ? 0 : 1 }));
    ev('pointerdown', x0, y0, handle);
    const start = window.__facewarp.framesDrawn;
    const sizes = {};
    let seen = start;
    const shownAt = [];
    const t0 = performance.now();
    let i = 0;
    const step = () => {
      const t = performance.now() - t0;
      if (window.__facewarp.framesDrawn !== seen) {
        seen = window.__facewarp.framesDrawn;
        shownAt.push(t);
        const k = `${preview.width}×${preview.height}`;
        sizes[k] = (sizes[k] ?? 0) + 1;
      }
      if (t >= 3000) {
        ev('pointerup', x0, y0, vp);
        resolve({ frames: window.__facewarp.framesDrawn - start, shownAt, secs: t / 1000, moves: i, sizes });
        return;
      }
      i++;
      ev('pointermove', x0 + 12 * Math.sin(i / 10), y0 + 8 * Math.cos(i / 13), vp);
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }));
  const span = (shownAt.at(-1) - shownAt[0]) / 1000;
  return { fps: shownAt.length > 1 ? (shownAt.length - 1) / span : 0, firstMs: shownAt[0], drawn: frames / secs, moves: moves / secs, sizes };
}

/**
 * Pause the app on `page` and open a 1024×1024 photo in it (a new project). The automatic
 * Find face is turned off: a synthetic photo has no face, and the search would compete.
 * Returns the folder the photo was written to.
 */
async function open1024(page) {
  const dir = mkdtempSync(join(tmpdir(), 'fw-bench-'));
  const big = new PNG({ width: 1024, height: 1024 });
  big.data = Buffer.from(photo(1024));
  writeFileSync(join(dir, 'face1024.png'), PNG.sync.write(big));
  await page.getByRole('button', { name: 'Pause' }).click();
  await page.getByLabel('Find faces in new photos').uncheck();
  await page.getByLabel('Upload photo').setInputFiles(join(dir, 'face1024.png'));
  await page.waitForFunction(() => document.getElementById('source').width === 1024);
  return dir;
}

async function browserBench() {
  const server = spawn(join(root, 'node_modules', '.bin', 'vite'), ['preview', '--port', '4173', '--strictPort', '--host', '127.0.0.1'], { cwd: root, stdio: 'ignore' });
  try {
    await new Promise((r) => setTimeout(r, 2500));
    const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'] });
    results.machine.chromium = browser.version();
    // One warm visit first (the server's first answers), closed before the measured ones: a
    // tab left playing the sample beside a fresh visit takes the two cores' time from it
    // (measured, eight visits each alternated: the first frame 331 ms alone, 480 ms with the
    // sample playing in another tab), and a person opening the app has no such tab.
    {
      const c = await browser.newContext();
      const p = await c.newPage();
      await p.goto('http://127.0.0.1:4173/');
      await p.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
      await c.close();
    }
    // The first warped frame after navigation, and when each step before it finished: the
    // median of five fresh visits (a new browser profile each: nothing cached but the HTTP
    // cache's own), alternated with five the test driver watches as they boot. Playwright's
    // first wait for a selector or a function puts its own script into the page (a 330 KB
    // evaluation, 30–40 ms of the page's thread in a trace, there just before the render
    // worker was created); a person's browser has none. So the figure is read from visits
    // left alone until they are done (the boot's marks are times on the page's clock, read
    // afterwards), and the watched ones are printed beside it (measured, ten of each
    // alternated: the first frame 372 ms left alone, 384 watched).
    {
      const quiet = [];
      const watched = [];
      for (let k = 0; k < 10; k++) {
        const c = await browser.newContext();
        const p = await c.newPage();
        if (k % 2 === 0) {
          await p.goto('http://127.0.0.1:4173/', { waitUntil: 'commit' });
          await new Promise((r) => setTimeout(r, 3000));
        } else await p.goto('http://127.0.0.1:4173/');
        await p.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
        await p.waitForFunction(() => window.__facewarp.boot.shown !== undefined);
        (k % 2 === 0 ? quiet : watched).push(await p.evaluate(() => window.__facewarp.boot));
        await c.close();
      }
      for (const v of [quiet, watched]) v.sort((a, b) => a.firstFrame - b.firstFrame);
      results.browser.boot = quiet[2];
      results.browser.bootWatched = watched[2];
    }
    results.browser.firstFrameMs = results.browser.boot.firstFrame;
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await ctx.newPage();
    await page.goto('http://127.0.0.1:4173/');
    await page.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
    // A 1024×1024 photo at the default working size, then a 3-second scripted drag.
    const dir = await open1024(page);
    // The sample's recipe on the photo in `p`, then the scripted drag with each method.
    const drags = async (p, prefix) => {
      await p.getByLabel('Import recipe').setInputFiles(join(root, 'public', 'samples', 'astronaut.recipe.json'));
      await p.waitForFunction(() => document.querySelectorAll('[data-view="destination"] [data-anchor]').length > 20);
      for (const method of ['piecewise', 'rbf']) {
        const d = await scriptedDrag(p, method);
        results.browser[`${prefix}Fps_${method}`] = d.fps;
        results.browser[`${prefix}PointerEvents_${method}`] = d.moves;
        results.browser[`${prefix}FirstMs_${method}`] = d.firstMs;
        results.browser[`${prefix}Drawn_${method}`] = d.drawn;
        results.browser[`${prefix}Sizes_${method}`] = d.sizes;
      }
    };
    await drags(page, 'drag');
    // The same drag on a 2048² photo at the 2048 px working size (its previews are 1024²).
    {
      const big2 = new PNG({ width: 2048, height: 2048 });
      big2.data = Buffer.from(photo(2048));
      writeFileSync(join(dir, 'face2048.png'), PNG.sync.write(big2));
      const p3 = await ctx.newPage();
      await p3.goto('http://127.0.0.1:4173/');
      await p3.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
      await p3.getByRole('button', { name: 'Pause' }).click();
      await p3.getByLabel('Find faces in new photos').uncheck();
      await p3.locator('#working-size').selectOption('2048');
      await p3.getByLabel('Upload photo').setInputFiles(join(dir, 'face2048.png'));
      await p3.waitForFunction(() => document.getElementById('source').width === 2048, null, { timeout: 60_000 });
      await drags(p3, 'drag2048');
      await p3.locator('#working-size').selectOption('1024');
      await p3.close();
    }
    // The worker's wasm memory after editing (both drags) at 1024², then after exporting 300
    // frames at the working size (streamed into the encoder, so it should not grow).
    results.browser.editWasmMB = (await page.evaluate(() => window.__facewarp.workerWasmBytes())) / 2 ** 20;
    await page.locator('#frames').fill('300');
    await page.locator('#frames').press('Enter');
    await page.getByLabel('Export size').selectOption('0');
    await page.getByLabel('Dithering').selectOption('none');
    const exportStart = Date.now();
    const dl = page.waitForEvent('download', { timeout: 600_000 });
    await page.getByRole('button', { name: 'Download GIF' }).click();
    await dl;
    results.browser.export300PoolMs = Date.now() - exportStart;
    results.browser.exportWasmMB = (await page.evaluate(() => window.__facewarp.workerWasmBytes())) / 2 ** 20;
    // Playing 1000 frames at 1024²: the tab's memory (its renderer process, the worker
    // included) every 4 s, and the frames shown per second. Frames past the player's budget
    // are rendered again when due, so memory stays flat once the budget is full.
    {
      await page.locator('#frames').fill('1000');
      await page.locator('#frames').press('Enter');
      await page.waitForFunction(() => document.getElementById('frame-label').textContent.endsWith('/ 1000'));
      await page.locator('#loop').selectOption('loop');
      const base = rendererMB();
      const shown0 = await page.evaluate(() => window.__facewarp.framesDrawn);
      const t0 = Date.now();
      await page.getByRole('button', { name: 'Play' }).click();
      const samples = [];
      for (let i = 1; i <= 6; i++) {
        await page.waitForTimeout(4000);
        samples.push({ s: (Date.now() - t0) / 1000, mb: rendererMB(), cacheMB: (await page.evaluate(() => window.__facewarp.cacheBytes())) / 2 ** 20 });
      }
      const shown = (await page.evaluate(() => window.__facewarp.framesDrawn)) - shown0;
      await page.getByRole('button', { name: 'Pause' }).click();
      results.browser.play1000 = { baseMB: base, samples, fps: shown / ((Date.now() - t0) / 1000) };
    }
    // Exporting those 1000 frames at 1024² as a GIF: the tab's memory every 2 s while it
    // runs. The file grows as a Blob made in parts (the worker holds one 16 MB batch), so the
    // tab should not grow with the frame count.
    {
      await page.locator('#loop').selectOption('once');
      await page.waitForTimeout(500);
      const base = rendererMB();
      const samples = [];
      const dl = page.waitForEvent('download', { timeout: 900_000 });
      let done = false;
      void dl.then(() => (done = true), () => (done = true));
      const t0 = Date.now();
      await page.getByRole('button', { name: 'Download GIF' }).click();
      while (!done) {
        await page.waitForTimeout(2000);
        samples.push({ s: (Date.now() - t0) / 1000, mb: rendererMB() });
      }
      const file = await (await dl).path();
      results.browser.export1000 = { baseMB: base, samples, ms: Date.now() - t0, bytes: file ? statSync(file).size : 0 };
    }
    // Face detection on the 512² astronaut (the sample): the first press loads the model,
    // later ones only detect. Medians of 5 detections after that.
    {
      const p2 = await ctx.newPage();
      await p2.goto('http://127.0.0.1:4173/');
      await p2.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
      await p2.evaluate(() => new Promise((r) => { const q = indexedDB.deleteDatabase('facewarp'); q.onsuccess = q.onerror = q.onblocked = () => r(); }));
      await p2.reload();
      await p2.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
      const detect = async () => {
        const t = Date.now();
        await p2.getByRole('button', { name: 'Find face' }).click();
        await p2.getByRole('button', { name: 'Replace anchors' }).click({ timeout: 60_000 });
        await p2.waitForFunction(() => !document.getElementById('notice').hidden && document.getElementById('notice').textContent.includes('on landmarks'));
        const ms = await p2.evaluate(() => window.__facewarp.detectMs);
        await p2.evaluate(() => { document.getElementById('notice').hidden = true; document.getElementById('notice').textContent = ''; });
        return { ms, wall: Date.now() - t };
      };
      const first = await detect();
      const later = [];
      for (let k = 0; k < 5; k++) later.push((await detect()).ms);
      results.browser.faceFirstMs = first.ms;
      results.browser.faceDetectMs = median(later);
      await p2.close();
    }
    await browser.close();
  } finally {
    server.kill();
  }
}

/**
 * The render-worker pool against one worker, on a 1024² photo: a light frame (the sample's
 * recipe scaled: most of the frame still) and a heavy one (68 face-like anchors all moving,
 * bicubic), each method's median time per frame on the page's clock, and the engine's part
 * of it (the slowest band's), in five rounds alternated; and each worker's wasm memory. The page is told to use two
 * workers (`facewarp.renderWorkers`), whatever its default.
 */
async function poolBench() {
  if (!statSync(join(root, 'dist', 'index.html'), { throwIfNoEntry: false })) execFileSync('npm', ['run', 'build:web', '--silent'], { cwd: root, stdio: 'inherit' });
  const server = spawn(join(root, 'node_modules', '.bin', 'vite'), ['preview', '--port', '4173', '--strictPort', '--host', '127.0.0.1'], { cwd: root, stdio: 'ignore' });
  try {
    await new Promise((r) => setTimeout(r, 2500));
    const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking'] });
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    await page.addInitScript(() => localStorage.setItem('facewarp.renderWorkers', '2'));
    await page.goto('http://127.0.0.1:4173/');
    await page.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
    await open1024(page);
    const { src, dst } = anchors(68, 1024);
    const pts = (a) => Array.from({ length: a.length / 2 }, (_, i) => [a[2 * i], a[2 * i + 1]]);
    const heavy = { format: 'facewarp-recipe', version: 1, image: { width: 1024, height: 1024 }, method: 'piecewise', pinning: { corners: true, border: 2 }, anchors: pts(src).map(([x, y]) => ({ x, y })), keyframes: [{ name: 'neutral' }, { name: 'pose', positions: pts(dst), duration: 1 }] };
    results.pool = { workers: 2, rows: [] };
    for (const [label, file] of [['sample recipe (light)', join(root, 'public', 'samples', 'astronaut.recipe.json')], ['68 anchors all moving (heavy)', { name: 'heavy.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(heavy)) }]]) {
      await page.getByLabel('Import recipe').setInputFiles(file);
      await page.waitForTimeout(800);
      for (const method of ['piecewise', 'smooth', 'rbf']) {
        await page.getByLabel('Warp method').selectOption(method);
        await page.waitForTimeout(400);
        // Five rounds, one worker then the pool in each (the pool first in every other), so
        // a moment of the machine's (on two cores shared with other machines, a band drawn
        // beside the other took 1.8 ms in one round and 3.1 in the next, measured in Node)
        // weighs on both: each side's median round, and each round's ratio. (Three rounds
        // read 0.44 / 0.73 / 0.88 for the same heavy frame in one run.)
        const rounds = [];
        for (let k = 0; k < 5; k++) {
          const frames = (pooled) => page.evaluate((on) => window.__facewarp.timeFrames(30, on), pooled);
          const first = await frames(k % 2 === 1);
          const second = await frames(k % 2 === 0);
          rounds.push(k % 2 ? { one: second, pool: first } : { one: first, pool: second });
        }
        const mid = (side) => rounds.map((r) => r[side]).sort((a, b) => a.ms - b.ms)[2];
        results.pool.rows.push({ recipe: label, method, one: mid('one'), pool: mid('pool'), rounds: rounds.map((r) => ({ one: r.one.ms, pool: r.pool.ms })) });
      }
    }
    results.pool.wasmMB = (await page.evaluate(() => window.__facewarp.poolWasmBytes())).map((b) => b / 2 ** 20);
    await page.close();
    // A 300-frame GIF, a zip of 300 PNG frames and their sprite sheets at 1024² (the sample's recipe): worker 0
    // alone, then the whole pool (its default size, one worker per core up to four) side by
    // side, each its runs of the frames; three times each, alternated, the fastest of each.
    // And a WebM of the same frames (one worker: one encoder), against the GIF's time.
    {
      const p = await browser.newPage({ viewport: { width: 1280, height: 900 } });
      await p.goto('http://127.0.0.1:4173/');
      await p.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
      await open1024(p);
      await p.getByLabel('Import recipe').setInputFiles(join(root, 'public', 'samples', 'astronaut.recipe.json'));
      await p.waitForTimeout(800);
      await p.locator('#frames').fill('300');
      await p.locator('#frames').press('Enter');
      await p.getByLabel('Export size').selectOption('0');
      await p.getByLabel('Dithering').selectOption('none');
      // From the click to the export's end (its progress bar gone), and the bytes of every
      // file it downloaded (sprite sheets are several).
      const exportMs = async (button, pooled) => {
        await p.evaluate((on) => window.__facewarp.exportInPool(on), pooled);
        const paths = [];
        // (A download the browser cancels, one of a sprite export's many, is not received.)
        // (And why, when the browser says: a run that received none is reported with it.)
        const failures = [];
        const on = (d) => paths.push(d.path().catch(async () => {
          failures.push(String(await d.failure().catch(() => 'no reason given')));
          return null;
        }));
        p.on('download', on);
        const t0 = Date.now();
        // The export started (its progress shown), then ended (hidden again): its time.
        await p.getByRole('button', { name: button }).click();
        // (An export that ends before the first look has shown and hidden it already.)
        await p.waitForFunction(() => !document.getElementById('gif-progress').hidden, null, { timeout: 5_000 }).catch(() => {});
        await p.waitForFunction(() => document.getElementById('gif-progress').hidden, null, { timeout: 300_000 });
        const ms = Date.now() - t0;
        // Every file's download event (they come a little after the export ends); a run
        // whose download never comes is reported with what the app said, and the bench goes on.
        for (let n = -1, waited = 0; n !== paths.length || (paths.length === 0 && waited < 10);) {
          n = paths.length;
          waited++;
          await new Promise((r) => setTimeout(r, 1000));
        }
        if (paths.length === 0) failures.push(`no download came (the app said: ${await p.locator('#status').textContent()})`);
        p.off('download', on);
        let bytes = 0;
        const got = (await Promise.all(paths)).filter((f) => f !== null);
        for (const f of got) bytes += statSync(f).size;
        return { ms, bytes, files: got.length, failures };
      };
      const workers = (await p.evaluate(() => window.__facewarp.poolWasmBytes())).length;
      for (const [key, button] of [['export300', 'Download GIF'], ['frames300', 'Download PNG frames'], ['sprite300', 'Download sprite sheet']]) {
        const one = [];
        const pooled = [];
        // Three of each, in the order one, pool, pool, one, one, pool (so a drift of the
        // machine's over the minute weighs on both sides alike), the fastest of each: two of
        // each read 1343 and 2147 ms for the same one-worker GIF in one run.
        for (const pooledRun of [false, true, true, false, false, true]) {
          const r = await exportMs(button, pooledRun);
          if (process.env.BENCH_PROGRESS) process.stderr.write(`${button} ${pooledRun ? 'pool' : 'one'} ${r.ms} ms, ${r.files} files ${r.failures.join(' ')}\n`);
          (pooledRun ? pooled : one).push(r);
        }
        results.pool[key] = {
          workers,
          oneMs: Math.min(...one.map((x) => x.ms)),
          poolMs: Math.min(...pooled.map((x) => x.ms)),
          sameSize: one.concat(pooled).every((x) => x.bytes === one[0].bytes),
          bytes: one[0].bytes,
          runs: { one: one.map((x) => x.ms), pool: pooled.map((x) => x.ms), files: one.concat(pooled).map((x) => x.files), bytes: one.concat(pooled).map((x) => x.bytes), failed: one.concat(pooled).flatMap((x) => x.failures) },
        };
      }
      // (The WebM button shows where this browser encodes VP9.)
      results.pool.video300 = (await p.locator('#webm').isVisible()) ? await exportMs('WebM', false) : null;
      await p.close();
    }
    await browser.close();
  } finally {
    server.kill();
  }
}

/**
 * Live camera puppeteering with Chromium's fake camera: a performer (the astronaut's face,
 * its mouth corners smiling and relaxing every two seconds, with sensor
 * noise) drives the sample photo (512²). Printed separately: the face model's time per
 * frame, the engine's time per warped frame, the delay from a camera frame's capture to its
 * warped frame on the preview, and the warped frames shown per second.
 */
async function cameraBench() {
  const { performerFrames, writeY4m } = await import('../tests/helpers/performer.js');
  const core = await loadCoreNode();
  const src = PNG.sync.read(readFileSync(join(root, 'tests/fixtures/astronaut.png')));
  const lm = JSON.parse(readFileSync(join(root, 'tests/fixtures/astronaut-landmarks.json'), 'utf8'));
  const recipe = { format: 'facewarp-recipe', version: 1, image: { width: 512, height: 512 }, method: 'piecewise', pinning: { corners: true, border: 2 }, anchors: lm.map(([x, y]) => ({ x, y })), keyframes: [{}] };
  // 30 frames a second (a webcam's rate), so the shown rate can pass the target's 25.
  const poses = Array.from({ length: 120 }, (_, j) => {
    const k = 0.5 - 0.5 * Math.cos((2 * Math.PI * j) / 60);
    return new Float64Array(lm.flatMap(([x, y], i) => (i === 48 ? [x - 4 * k, y - 4 * k] : i === 54 ? [x + 4 * k, y - 4 * k] : [x, y])));
  });
  const file = join(mkdtempSync(join(tmpdir(), 'fw-cam-')), 'performer.y4m');
  writeY4m(file, 320, 320, 30, performerFrames(core, src, recipe, poses, { x: 96, y: 20, side: 256 }, 320, 5));
  if (!statSync(join(root, 'dist', 'index.html'), { throwIfNoEntry: false })) execFileSync('npm', ['run', 'build:web', '--silent'], { cwd: root, stdio: 'inherit' });
  const server = spawn(join(root, 'node_modules', '.bin', 'vite'), ['preview', '--port', '4173', '--strictPort', '--host', '127.0.0.1'], { cwd: root, stdio: 'ignore' });
  try {
    await new Promise((r) => setTimeout(r, 2500));
    const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${file}`] });
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    await page.goto('http://127.0.0.1:4173/');
    await page.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
    await page.evaluate(() => new Promise((r) => { const q = indexedDB.deleteDatabase('facewarp'); q.onsuccess = q.onerror = q.onblocked = () => r(); }));
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
    await page.getByRole('button', { name: 'Pause' }).click();
    // The sample's anchors are placed by hand: Use camera finds the face first.
    await page.getByRole('button', { name: 'Use camera' }).click();
    await page.getByRole('button', { name: 'Replace anchors' }).click({ timeout: 60_000 });
    await page.waitForFunction(() => document.getElementById('camera-status').textContent.startsWith('Live'), null, { timeout: 60_000 });
    await page.waitForTimeout(2000);
    const secs = 8;
    const t0 = await page.evaluate(() => performance.now());
    await page.waitForTimeout(secs * 1000);
    const s = await page.evaluate((from) => {
      const c = window.__facewarp.camera;
      const n = c.shownAt.filter((t) => t >= from).length;
      return { n, landmarkMs: c.landmarkMs.slice(-n), renderMs: c.renderMs.slice(-n), latencyMs: c.latencyMs.slice(-n), detections: c.detections, span: performance.now() - from };
    }, t0);
    const pct = (xs, q) => [...xs].sort((a, b) => a - b)[Math.min(xs.length - 1, Math.floor(q * xs.length))];
    results.camera = {
      fps: s.n / (s.span / 1000),
      landmarkMs: median(s.landmarkMs), renderMs: median(s.renderMs),
      latencyMs: median(s.latencyMs), latencyP95Ms: pct(s.latencyMs, 0.95),
      detections: s.detections, photo: '512×512 (the sample)', camera: '320×320 at 30 fps (fake)',
    };
    await browser.close();
  } finally {
    server.kill();
  }
}

results.machine = { cores: cpus().length, cpu: cpus()[0]?.model, node: process.version };
// `-- --only gif` (or core, frames, native, sizes, browser, camera, pool; comma-separated) runs a part.
const only = process.argv.includes('--only') ? process.argv[process.argv.indexOf('--only') + 1].split(',') : null;
const want = (part) => !only || only.includes(part);
if (want('core')) await coreBench();
if (want('frames')) await framesBench();
if (want('gif')) await gifBench();
if (want('native')) nativeBench();
if (want('sizes')) sizes();
if (want('browser')) await browserBench();
if (want('camera')) await cameraBench();
if (want('pool')) await poolBench();
if (only) {
  // A part's figures as JSON: into the file `--json` names, else printed.
  if (jsonOut) {
    mkdirSync(dirname(resolvePath(jsonOut)), { recursive: true });
    writeFileSync(jsonOut, JSON.stringify(results, null, 2));
    console.log(`wrote ${jsonOut}`);
  } else console.log(JSON.stringify(results, null, 1));
  process.exit(0);
}

const pad = (s, n) => String(s).padEnd(n);
console.log(`\nfacewarp bench: ${results.machine.cores} cores (${results.machine.cpu}), Node ${results.machine.node}, Chromium ${results.machine.chromium ?? '?'}; one core per measurement\n`);
console.log(`${pad('where', 13)}${pad('method', 11)}${pad('side', 6)}${pad('anchors', 9)}${pad('ms/frame', 10)}${pad('Mpix/s', 8)}${pad('wasm MB', 9)}rbf steps: fit / field / resample ms (support px)`);
const steps = (s) => (s ? `${s.fitMs.toFixed(2)} / ${s.fieldMs.toFixed(2)} / ${s.resampleMs.toFixed(2)} (${s.supportPx} px evaluated)` : '');
for (const r of results.core) console.log(`${pad(r.where, 13)}${pad(r.method, 11)}${pad(r.side, 6)}${pad(r.anchors, 9)}${pad(r.ms.toFixed(2), 10)}${pad(r.mpixPerS.toFixed(0), 8)}${pad(r.wasmMemoryMB?.toFixed(1) ?? '', 9)}${steps(r.steps)}`);
console.log(`resampling kernels in the wasm: ${results.kernel}`);
{
  const cv = results.opencvRemap;
  const row = (m) => results.filters.filter((r) => r.method === m).map((r) => `${r.filter} ${r.ms.toFixed(2)} ms`).join(', ');
  for (const m of ['piecewise', 'smooth', 'rbf']) console.log(`filters at 1024², 68 anchors, ${m}: ${row(m)}`);
  if (cv) {
    const pc = results.filters.find((r) => r.method === 'piecewise' && r.filter === 'bicubic').ms;
    console.log(`OpenCV ${cv.opencv} remap 1024² (one thread, fractional map): linear ${cv.linear.toFixed(2)} ms, cubic ${cv.cubic.toFixed(2)} ms, lanczos4 ${cv.lanczos4.toFixed(2)} ms; piecewise bicubic ÷ remap cubic = ${(pc / cv.cubic).toFixed(2)}`);
    const g = results.generalPath;
    if (g) console.log(`the general path: piecewise† ${g.ms.toFixed(2)} ms against OpenCV remap with the identity map (INTER_LINEAR, one thread) ${g.remapIdentityMs.toFixed(2)} ms, medians of five rounds alternated, ${g.cpu === null ? 'each on whichever CPU it was given (no taskset here)' : `both held to CPU ${g.cpu}`}: ${(g.ms / g.remapIdentityMs).toFixed(2)} × (target ≤ 1; per round ${g.rounds.map((r) => (r.ms / r.remapMs).toFixed(2)).join(' / ')})`);
  } else console.log('OpenCV remap baseline: not run (python3 with OpenCV not found: pip install opencv-python-headless)');
}
console.log(`CLI PNG encoding (pngjs) of a warped 1024² frame: ${results.pngEncodeMs.toFixed(0)} ms (the warp itself ${results.pngWarpMs.toFixed(1)} ms): a 1000-frame folder at 1024² spends about ${(results.pngEncodeMs).toFixed(0)} s encoding`);
for (const g of results.gif ?? []) console.log(`GIF, ${g.frames} frames ${g.side}×${g.side} (sample warp), dither ${g.dither}: ${g.ms.toFixed(0)} ms, ${g.bytes} bytes, PSNR ${g.psnr.toFixed(2)} dB against the frames`);
const pil = results.gifPillow;
console.log(pil ? `Pillow (adaptive palette, per frame) on the same frames: ${pil.ms.toFixed(0)} ms, ${pil.bytes} bytes, PSNR ${pil.psnr.toFixed(2)} dB` : 'Pillow baseline: not run (python3 with Pillow not found)');
console.log('* the sample recipe scaled to 1024² (37 anchors, of which 23 move, + 12 pins); † a wave over a 12×12 grid covering the frame: no region near the identity, every pixel on the general path, bilinear; other rows use the default filter (bicubic); the other rows move every anchor of a face-like grid.');
console.log(`\npeak wasm memory (Node run): ${results.core.peakWasmMemoryMB?.toFixed(1)} MB`);
console.log(`\nshipped: wasm ${results.sizes.wasmBytes} B (${results.sizes.wasmGzip} gzip), all app JS chunks ${results.sizes.appJsBytes} B (${results.sizes.appJsGzip} gzip)`);
const ws = results.widgetSizes;
console.log(`widget: face-warp.js + worker ${ws.moduleBytes} B (${ws.moduleGzip} gzip) + the same wasm; face-warp.single.js ${ws.singleFileBytes} B (${ws.singleFileGzip} gzip)`);
console.log(`  widget worker ${ws.workerBytes} B (${ws.workerGzip} gzip); the app's worker ${ws.appWorkerBytes} B plus export code loaded on export ${ws.exportCodeBytes} B (${ws.exportCodeGzip} gzip), none of it in the widget's`);
const fs2 = results.faceSizes;
console.log(`face model (loaded only by Find face): code ${fs2.codeBytes} B (${fs2.codeGzip} gzip), weights + tfjs wasm ${fs2.modelBytes} B (${fs2.modelGzip} gzip)`);
console.log(`first load, app JS + wasm: ${((results.sizes.firstJsGzip + results.sizes.wasmGzip) / 1024).toFixed(0)} KB gzip (target ≤ 250 KB; the page's scripts, its worker and the wasm: ${results.sizes.firstJsBytes} B of JS)`);
{
  const b = results.browser.boot ?? {};
  const at = (k) => (b[k] === undefined ? '?' : b[k].toFixed(0));
  console.log(`\nheadless Chromium: first warped frame ${results.browser.firstFrameMs?.toFixed(0)} ms after navigation (median of 5 fresh visits left alone while they boot; target ≤ 500). Steps, ms after navigation: the app's script runs ${at('main')}, engine ready on the page ${at('core')}, in the worker ${at('worker')}, project read and its photo decoded ${at('project')}, first frame ${at('firstFrame')}, painted by ${at('shown')}, the rest of the page built after it ${at('built')}. Visits the test driver watched while they booted (its script in the page): first frame ${results.browser.bootWatched?.firstFrame?.toFixed(0)} ms, painted by ${results.browser.bootWatched?.shown?.toFixed(0)}`);
}
const sizesOf = (o) => Object.entries(o ?? {}).map(([k, n]) => `${n} at ${k}`).join(', ');
for (const m of ['piecewise', 'rbf']) console.log(`  drag at 1024×1024: ${m} ${results.browser[`dragFps_${m}`]?.toFixed(1)} frames/s shown (target ≥ 60; the first ${results.browser[`dragFirstMs_${m}`]?.toFixed(0)} ms after the first move; ${results.browser[`dragDrawn_${m}`]?.toFixed(1)} drawn and ${results.browser[`dragPointerEvents_${m}`]?.toFixed(0)} pointer moves/s; previews shown: ${sizesOf(results.browser[`dragSizes_${m}`])})`);
for (const m of ['piecewise', 'rbf']) console.log(`  drag at 2048×2048: ${m} ${results.browser[`drag2048Fps_${m}`]?.toFixed(1)} frames/s shown (target ≥ 30; previews shown: ${sizesOf(results.browser[`drag2048Sizes_${m}`])})`);
{
  const p = results.browser.play1000;
  const e = results.browser.export1000;
  if (e) {
    const peak = Math.max(...e.samples.map((x) => x.mb));
    const at = (f) => e.samples[Math.min(e.samples.length - 1, Math.floor(f * e.samples.length))]?.mb ?? 0;
    console.log(`  exporting 1000 frames at 1024² as a GIF (${(e.ms / 1000).toFixed(0)} s, ${(e.bytes / 2 ** 20).toFixed(0)} MB): tab memory ${e.baseMB.toFixed(0)} MB before, ${at(0.25).toFixed(0)} / ${at(0.5).toFixed(0)} / ${at(0.75).toFixed(0)} MB at a quarter, half and three quarters, peak ${peak.toFixed(0)} MB`);
  }
  if (p) console.log(`  playing 1000 frames at 1024²: tab memory ${p.baseMB.toFixed(0)} MB before, then ${p.samples.map((x) => `${x.s.toFixed(0)} s: ${x.mb.toFixed(0)} MB (cache ${x.cacheMB.toFixed(0)})`).join(', ')}; ${p.fps.toFixed(1)} frames/s shown (the recipe's 25)`);
}
console.log(`  worker wasm memory editing a 1024² photo: ${results.browser.editWasmMB?.toFixed(1)} MB; after a 300-frame GIF export at 1024² (${(results.browser.export300PoolMs / 1000).toFixed(1)} s, the whole pool): ${results.browser.exportWasmMB?.toFixed(1)} MB (target < 64 MB, flat)`);
console.log(`  face detection (tiny detector + 68 landmarks, tfjs wasm), 512² astronaut: ${results.browser.faceDetectMs?.toFixed(0)} ms per detection (first press, model load included: ${results.browser.faceFirstMs?.toFixed(0)} ms)`);
{
  const p = results.pool;
  if (p) {
    console.log(`  render-worker pool (${p.workers} workers, each a band of rows) against one worker, 1024², ms per frame on the page's clock (engine's part, the slowest band's); target pool ≤ 0.6 × one:`);
    // (A frame whose band had to draw it whole, an RBF frame that folds, is not "in bands".)
    for (const r of p.rows) console.log(`    ${r.recipe}, ${r.method}: one ${r.one.ms.toFixed(1)} (${r.one.engineMs.toFixed(1)}), pool ${r.pool.ms.toFixed(1)} (${r.pool.engineMs.toFixed(1)}): ${(r.pool.ms / r.one.ms).toFixed(2)} × (${r.pool.banded ?? '?'} of 30 frames in bands; medians of five rounds alternated, per round ${(r.rounds ?? []).map((x) => (x.pool / x.one).toFixed(2)).join(' / ')})`);
    console.log(`    wasm memory per worker: ${p.wasmMB.map((m) => m.toFixed(1)).join(' / ')} MB (each holds the photo and its own engine)`);
    const e = p.export300;
    if (e) console.log(`  300-frame GIF export at 1024² (the sample's recipe): one worker ${(e.oneMs / 1000).toFixed(2)} s, ${e.workers} workers side by side ${(e.poolMs / 1000).toFixed(2)} s: ${(e.poolMs / e.oneMs).toFixed(2)} × (target ≤ 0.6; the fastest of three each, alternated: one ${e.runs.one.join(' / ')}, pool ${e.runs.pool.join(' / ')} ms; ${e.sameSize ? 'every file the same size' : 'FILES DIFFER'}, ${(e.bytes / 2 ** 20).toFixed(1)} MB${e.runs.failed?.length ? `; downloads the browser failed: ${e.runs.failed.join(', ')}` : ''})`);
    const f = p.frames300;
    if (f) console.log(`  the same 300 frames as a zip of PNGs: one worker ${(f.oneMs / 1000).toFixed(2)} s, ${f.workers} workers side by side ${(f.poolMs / 1000).toFixed(2)} s: ${(f.poolMs / f.oneMs).toFixed(2)} × (${f.sameSize ? 'every file the same size' : 'FILES DIFFER'}, ${(f.bytes / 2 ** 20).toFixed(1)} MB${f.runs.failed?.length ? `; downloads the browser failed: ${f.runs.failed.join(', ')}` : ''})`);
    const sp = p.sprite300;
    // (Headless Chromium hands the bench only some of a run's many downloads: the bytes
    // compared are those received.)
    if (sp) console.log(`  the same 300 frames as sprite sheets (19 of 4096², 16 frames each): one worker ${(sp.oneMs / 1000).toFixed(2)} s, ${sp.workers} workers side by side ${(sp.poolMs / 1000).toFixed(2)} s: ${(sp.poolMs / sp.oneMs).toFixed(2)} × (${sp.runs.files.join(' / ')} files received per run, one worker's three then the pool's, ${sp.sameSize ? 'the same bytes each' : 'bytes differ'}${sp.runs.failed?.length ? `; downloads the browser failed: ${sp.runs.failed.join(', ')}` : ''})`);
    const v = p.video300;
    if (v && e) console.log(`  the same frames as a WebM (VP9; one worker, one encoder): ${(v.ms / 1000).toFixed(2)} s, ${(v.ms / e.oneMs).toFixed(2)} × the one-worker GIF (${(v.bytes / 2 ** 20).toFixed(1)} MB)`);
  }
}
{
  const c = results.camera;
  if (c) console.log(`  live camera, ${c.photo} driven by a ${c.camera} camera: ${c.fps.toFixed(1)} warped frames/s shown (target ≥ 25); face model ${c.landmarkMs.toFixed(1)} ms/frame, engine ${c.renderMs.toFixed(1)} ms/frame, camera frame → warped frame on screen ${c.latencyMs.toFixed(0)} ms median, ${c.latencyP95Ms.toFixed(0)} ms 95th percentile (target ≤ 100); the detector ran on ${c.detections} frame(s) (the face was tracked on the others)`);
}
console.log(`memory copy of a 1024² RGBA frame inside wasm: ${results.memcpyMs.toFixed(2)} ms`);
for (const r of results.solve) console.log(`${r.step} alone, ${r.anchors} anchors (wasm): ${r.ms.toFixed(2)} ms`);
console.log(`GIF export at 256² (render + encode, streamed): ${results.scaling.frames.map((f) => `${f.x} frames ${f.ms.toFixed(0)} ms, wasm memory ${f.wasmMemoryMB.toFixed(1)} MB`).join('; ')}`);
for (const [k, label] of [['side', 'image side (68 anchors)'], ['anchors', 'anchors (512²)']]) {
  for (const m of ['piecewise', 'rbf']) console.log(`scaling with ${label}, ${m}: ${results.scaling[k].filter((r) => r.method === m).map((r) => `${r.x}→${r.ms === null ? r.error : r.ms.toFixed(1) + ' ms'}`).join(', ')}`);
}

/** A small SVG line chart (log-log axes) of one scaling series. */
function chart(rows, title, xlabel) {
  const W = 420, H = 260, L = 50, B = 40, T = 30, R = 90;
  const pts = rows.filter((r) => r.ms);
  const lx = (v) => Math.log10(v), xs = pts.map((r) => lx(r.x)), ys = pts.map((r) => lx(r.ms));
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys) - 0.1, Math.max(...ys) + 0.1];
  const px = (v) => L + ((lx(v) - x0) / (x1 - x0 || 1)) * (W - L - R);
  const py = (v) => H - B - ((lx(v) - y0) / (y1 - y0 || 1)) * (H - B - T);
  const colors = { piecewise: '#c2410c', rbf: '#2563eb' };
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif" font-size="11"><rect width="100%" height="100%" fill="#fff"/><text x="${L}" y="18" font-size="13">${title}</text>`;
  svg += `<line x1="${L}" y1="${H - B}" x2="${W - R}" y2="${H - B}" stroke="#999"/><line x1="${L}" y1="${T}" x2="${L}" y2="${H - B}" stroke="#999"/>`;
  svg += `<text x="${(L + W - R) / 2}" y="${H - 8}" text-anchor="middle">${xlabel} (log)</text><text x="${L + 6}" y="${T + 10}">ms (log)</text>`;
  for (const m of Object.keys(colors)) {
    const mine = pts.filter((r) => r.method === m);
    if (!mine.length) continue;
    svg += `<polyline fill="none" stroke="${colors[m]}" stroke-width="2" points="${mine.map((r) => `${px(r.x).toFixed(1)},${py(r.ms).toFixed(1)}`).join(' ')}"/>`;
    // A value's label goes above its point, or below it where the other series is higher
    // at that x (two labels at one x would otherwise print over each other) and there is
    // room above the axis.
    const below = (r) => py(r.ms) + 15 < H - B - 2 && pts.some((o) => o.x === r.x && o.method !== m && o.ms > r.ms);
    for (const r of mine) svg += `<circle cx="${px(r.x).toFixed(1)}" cy="${py(r.ms).toFixed(1)}" r="3" fill="${colors[m]}"/><text x="${px(r.x).toFixed(1)}" y="${(py(r.ms) + (below(r) ? 15 : -6)).toFixed(1)}" text-anchor="middle" fill="${colors[m]}">${r.ms.toFixed(1)}</text>`;
    const last = mine[mine.length - 1];
    svg += `<text x="${W - R + 8}" y="${(py(last.ms) + (below(last) ? 12 : 0)).toFixed(1)}" fill="${colors[m]}">${m}</text>`;
  }
  for (const r of [...new Set(pts.map((p) => p.x))]) svg += `<text x="${px(r).toFixed(1)}" y="${H - B + 14}" text-anchor="middle">${r}</text>`;
  return `${svg}</svg>\n`;
}

if (jsonOut) {
  mkdirSync(dirname(resolvePath(jsonOut)), { recursive: true });
  writeFileSync(jsonOut, JSON.stringify(results, null, 2));
  const base = jsonOut.replace(/\.json$/i, '');
  writeFileSync(`${base}-side.svg`, chart(results.scaling.side, 'Time per frame vs image side (68 anchors, wasm)', 'image side, px'));
  writeFileSync(`${base}-anchors.svg`, chart(results.scaling.anchors, 'Time per frame vs anchors (512², wasm)', 'anchors'));
  console.log(`wrote ${jsonOut}, ${base}-side.svg, ${base}-anchors.svg`);
}
