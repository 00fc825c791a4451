// The command line as a person uses it: real files in, PNG out, one-line errors.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import jpeg from 'jpeg-js';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';

const root = new URL('../../', import.meta.url).pathname;
const fx = (name: string) => join(root, 'tests', 'fixtures', name);
const tmp = mkdtempSync(join(tmpdir(), 'facewarp-cli-'));
const photo = PNG.sync.read(readFileSync(fx('astronaut.png')));

function cli(...args: string[]) {
  const r = spawnSync(process.execPath, [join(root, 'cli', 'facewarp.js'), ...args], { encoding: 'utf8' });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

function warpArgs(out: string, ...extra: string[]) {
  return ['warp', '--image', fx('astronaut.png'), '--from', fx('astronaut-src.json'), '--to', fx('astronaut-dst.json'), '--out', out, ...extra];
}

/** Pixels that differ from the source photo, overall and inside the face box. */
function changed(file: string) {
  const png = PNG.sync.read(readFileSync(file));
  expect([png.width, png.height]).toEqual([photo.width, photo.height]);
  let all = 0;
  let face = 0;
  for (let y = 0; y < png.height; y++) for (let x = 0; x < png.width; x++) {
    const i = (y * png.width + x) * 4;
    if (png.data[i] !== photo.data[i] || png.data[i + 1] !== photo.data[i + 1] || png.data[i + 2] !== photo.data[i + 2]) {
      all++;
      if (x >= 170 && x < 280 && y >= 60 && y < 200) face++;
    }
  }
  return { all, face, png };
}

describe('facewarp warp', () => {
  it.each(['piecewise', 'smooth', 'rbf', 'rbf-paper'])('%s changes the face and little else', (method) => {
    const out = join(tmp, `${method}.png`);
    const r = cli(...warpArgs(out, '--method', method));
    expect(r.status, r.stderr).toBe(0);
    const c = changed(out);
    expect(c.face).toBeGreaterThan(3000);
    // rbf-paper too: its affine part comes from the pins and still anchors (the identity).
    expect(c.face / c.all).toBeGreaterThan(0.6);
  });

  it.each(['perspective', 'bilinear', 'polynomial'])('%s (global) moves far more of the frame', (method) => {
    const out = join(tmp, `${method}.png`);
    expect(cli(...warpArgs(out, '--method', method)).status).toBe(0);
    expect(changed(out).all).toBeGreaterThan(100_000);
  });

  it('honours --sigma, --smoothing and --no-pin', () => {
    const base = join(tmp, 'rbf-base.png');
    const wide = join(tmp, 'rbf-sigma.png');
    const smooth = join(tmp, 'rbf-smooth.png');
    const nopin = join(tmp, 'pw-nopin.png');
    expect(cli(...warpArgs(base, '--method', 'rbf', '--sigma', '6')).status).toBe(0);
    expect(cli(...warpArgs(wide, '--method', 'rbf', '--sigma', '9')).status).toBe(0);
    expect(cli(...warpArgs(smooth, '--method', 'rbf', '--sigma', '6', '--smoothing', '0.5')).status).toBe(0);
    expect(cli(...warpArgs(nopin, '--no-pin')).status).toBe(0);
    const b = readFileSync(base);
    expect(b.equals(readFileSync(wide))).toBe(false);
    expect(b.equals(readFileSync(smooth))).toBe(false);
    // Without pins only the anchors' hull is warped: the top-left corner stays the photo.
    const np = PNG.sync.read(readFileSync(nopin));
    expect(np.data.subarray(0, 4 * 100)).toEqual(photo.data.subarray(0, 4 * 100));
  });

  it('--filter: bicubic (the default) keeps the moved face sharper than bilinear; the recipe\'s filter can be overridden', () => {
    const lap = (file: string) => {
      const p = PNG.sync.read(readFileSync(file));
      const g = (x: number, y: number) => { const i = (y * p.width + x) * 4; return 0.299 * p.data[i] + 0.587 * p.data[i + 1] + 0.114 * p.data[i + 2]; };
      const v: number[] = [];
      for (let y = 130; y < 175; y++) for (let x = 190; x < 260; x++) v.push(g(x - 1, y) + g(x + 1, y) + g(x, y - 1) + g(x, y + 1) - 4 * g(x, y));
      const m = v.reduce((a, b) => a + b, 0) / v.length;
      return v.reduce((a, b) => a + (b - m) ** 2, 0) / v.length;
    };
    const files = Object.fromEntries(['default', 'bilinear', 'bicubic', 'lanczos3'].map((f) => [f, join(tmp, `filter-${f}.png`)]));
    expect(cli(...warpArgs(files.default)).status).toBe(0);
    for (const f of ['bilinear', 'bicubic', 'lanczos3']) expect(cli(...warpArgs(files[f], '--filter', f)).status).toBe(0);
    expect(readFileSync(files.default).equals(readFileSync(files.bicubic))).toBe(true);
    expect(lap(files.bicubic)).toBeGreaterThan(lap(files.bilinear) * 1.2);
    expect(lap(files.lanczos3)).toBeGreaterThan(lap(files.bicubic));
    const r = cli(...warpArgs(join(tmp, 'x.png'), '--filter', 'nearest'));
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/filter "nearest" is not one of bilinear, bicubic, lanczos3 \[BAD_PARAMETER\]/);
    // render: the recipe says bilinear; --filter lanczos3 wins.
    const recipe = JSON.parse(readFileSync(join(root, 'public', 'samples', 'astronaut.recipe.json'), 'utf8'));
    recipe.filter = 'bilinear';
    recipe.image.src = fx('astronaut.png');
    const rp = join(tmp, 'bilinear.recipe.json');
    writeFileSync(rp, JSON.stringify(recipe));
    const [a, b] = [join(tmp, 'r-bilinear.png'), join(tmp, 'r-lanczos.png')];
    expect(cli('render', rp, '--image', fx('astronaut.png'), '--t', '0.5', '--out', a).status).toBe(0);
    expect(cli('render', rp, '--image', fx('astronaut.png'), '--t', '0.5', '--filter', 'lanczos3', '--out', b).status).toBe(0);
    expect(readFileSync(a).equals(readFileSync(b))).toBe(false);
  });

  it('reads JPEG by its bytes, whatever the name', () => {
    const jpg = jpeg.encode({ width: photo.width, height: photo.height, data: photo.data }, 92).data;
    const misnamed = join(tmp, 'photo.png');
    writeFileSync(misnamed, jpg);
    const out = join(tmp, 'from-jpeg.png');
    const r = cli('warp', '--image', misnamed, '--from', fx('astronaut-src.json'), '--to', fx('astronaut-dst.json'), '--out', out);
    expect(r.status, r.stderr).toBe(0);
    expect(PNG.sync.read(readFileSync(out)).width).toBe(512);
  });

  it('fails with one line naming the problem, never a stack trace', () => {
    const bad = join(tmp, 'noise.jpg');
    writeFileSync(bad, Buffer.from([1, 2, 3, 4, 5, 6, 7, 8, 9, 10]));
    const far = join(tmp, 'far.json');
    const src = JSON.parse(readFileSync(fx('astronaut-src.json'), 'utf8'));
    writeFileSync(far, JSON.stringify(src.map((p: number[], i: number) => (i === 3 ? [5000, 10] : p))));
    const short = join(tmp, 'short.json');
    writeFileSync(short, JSON.stringify(src.slice(1)));
    const broken = join(tmp, 'broken.json');
    writeFileSync(broken, '[[1, 2], [3');
    const cases: [string[], RegExp][] = [
      [['warp', '--image', join(tmp, 'missing.png'), '--from', fx('astronaut-src.json'), '--to', fx('astronaut-dst.json'), '--out', join(tmp, 'x.png')], /no such file.*FILE_NOT_FOUND/],
      [['warp', '--image', bad, '--from', fx('astronaut-src.json'), '--to', fx('astronaut-dst.json'), '--out', join(tmp, 'x.png')], /neither PNG nor JPEG.*BAD_IMAGE/],
      [warpArgs(join(tmp, 'x.png'), '--method', 'swirl'), /unknown method "swirl".*UNKNOWN_METHOD/],
      [['warp', '--image', fx('astronaut.png'), '--from', fx('astronaut-src.json'), '--to', far, '--out', join(tmp, 'x.png')], /anchor 3.*outside the image.*ANCHOR_OUT_OF_BOUNDS/],
      [['warp', '--image', fx('astronaut.png'), '--from', fx('astronaut-src.json'), '--to', short, '--out', join(tmp, 'x.png')], /37 points.*36.*ANCHOR_COUNT_MISMATCH/],
      [['warp', '--image', fx('astronaut.png'), '--from', broken, '--to', fx('astronaut-dst.json'), '--out', join(tmp, 'x.png')], /not valid JSON/],
      [warpArgs(join(tmp, 'x.png'), '--method', 'rbf', '--sigma=-3'), /sigma -3.*BAD_PARAMETER/],
    ];
    for (const [args, pattern] of cases) {
      const r = cli(...args);
      expect(r.status, args.join(' ')).toBe(1);
      expect(r.stderr).toMatch(pattern);
      expect(r.stderr.trim().split('\n')).toHaveLength(1);
      expect(r.stderr).not.toMatch(/\n\s+at /);
    }
    const usage = cli('warp', '--image', fx('astronaut.png'));
    expect(usage.status).toBe(2);
    expect(usage.stderr).toMatch(/missing --from/);
  });
});

describe('facewarp render', () => {
  const recipe = join(root, 'public', 'samples', 'astronaut.recipe.json');

  it('renders t = 0 as the photo itself and t = 1 as the expression', () => {
    const first = join(tmp, 'r0.png');
    const last = join(tmp, 'r1.png');
    const mid = join(tmp, 'r05.png');
    expect(cli('render', recipe, '--out', first, '--t', '0').status).toBe(0);
    expect(cli('render', recipe, '--out', last, '--t', '1').status).toBe(0);
    expect(cli('render', recipe, '--out', mid, '--t', '0.5').status).toBe(0);
    expect(changed(first).all).toBe(0);
    const end = changed(last);
    const half = changed(mid);
    expect(end.face).toBeGreaterThan(3000);
    expect(half.face).toBeGreaterThan(1000);
    expect(Buffer.compare(end.png.data, half.png.data)).not.toBe(0);
  });

  it('renders the whole animation as a GIF, as PNG frames and as a sprite sheet', () => {
    const gif = join(tmp, 'anim.gif');
    const r = cli('render', recipe, '--out', gif, '--dither', 'none');
    expect(r.status, r.stderr).toBe(0);
    const g = new GifReader(new Uint8Array(readFileSync(gif)));
    expect([g.width, g.height, g.numFrames(), g.loopCount()]).toEqual([512, 512, 76, 0]);
    // Streamed through a file beside the output, renamed at the end: nothing else is left.
    expect(existsSync(`${gif}.partial`)).toBe(false);
    expect(g.frameInfo(10).delay).toBe(4);
    const first = new Uint8Array(512 * 512 * 4);
    g.decodeAndBlitFrameRGBA(0, first);
    let se = 0;
    for (let i = 0; i < first.length; i += 4) for (let c = 0; c < 3; c++) se += (first[i + c] - photo.data[i + c]) ** 2;
    expect(10 * Math.log10((255 * 255) / (se / (512 * 512 * 3)))).toBeGreaterThan(34);

    const dir = join(tmp, 'frames') + '/';
    expect(cli('render', recipe, '--out', dir).status).toBe(0);
    expect(changed(join(dir, 'frame-0000.png')).all).toBe(0);
    expect(changed(join(dir, 'frame-0038.png')).face).toBeGreaterThan(3000);

    const sheet = join(tmp, 'sheet.png');
    expect(cli('render', recipe, '--sprite', '--out', sheet).status).toBe(0);
    const layout = JSON.parse(readFileSync(join(tmp, 'sheet.json'), 'utf8'));
    const png = PNG.sync.read(readFileSync(sheet));
    expect(layout.frames).toHaveLength(39);
    expect([png.width, png.height]).toEqual([layout.columns * 512, layout.rows * 512]);
    expect(cli('render', recipe, '--out', join(tmp, 'anim.webp')).status).toBe(2);
  });

  it('refuses a bad recipe naming the field', () => {
    const bad = join(tmp, 'bad.recipe.json');
    const r = JSON.parse(readFileSync(recipe, 'utf8'));
    r.keyframes[1].easing = 'wobble';
    r.image.src = join(root, 'public', 'samples', 'astronaut.png');
    writeFileSync(bad, JSON.stringify(r));
    const res = cli('render', bad, '--out', join(tmp, 'x.png'));
    expect(res.status).toBe(1);
    expect(res.stderr).toMatch(/recipe field `keyframes\[1\]\.easing`.*wobble.*BAD_RECIPE/);
    const out = cli('render', recipe, '--out', join(tmp, 'x.png'), '--t', '2');
    expect(out.status).toBe(2);
  });

  it('says which GIF it cannot write, and leaves nothing half-written', () => {
    const dir = mkdtempSync(join(tmpdir(), 'fw-cli-gif-'));
    const r = cli('render', recipe, '--out', join(dir, 'no-such-folder', 'anim.gif'));
    expect(r.status).toBe(1);
    expect(r.stderr.trim()).toMatch(/^facewarp: error: cannot write .*no-such-folder\/anim\.gif: no such folder \[WRITE_FAILED\]$/);
    // A finished export leaves just the GIF (it is written as anim.gif.partial, then renamed).
    const bad = join(dir, 'copy.recipe.json');
    const rec = JSON.parse(readFileSync(recipe, 'utf8'));
    writeFileSync(bad, JSON.stringify(rec));
    const ok = cli('render', bad, '--image', join(root, 'public', 'samples', 'astronaut.png'), '--out', join(dir, 'anim.gif'));
    expect(ok.status, ok.stderr).toBe(0);
    expect(readdirSync(dir).sort()).toEqual(['anim.gif', 'copy.recipe.json']);
  });
});
