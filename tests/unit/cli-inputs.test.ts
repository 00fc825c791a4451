// The CLI's inputs checked as the app checks them: special and endless files, sizes before
// reading, where a recipe's photo may come from, byte-order marks and UTF-16, messages in
// the project's words (control characters escaped), and outputs written whole or not at all.
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';

const root = new URL('../../', import.meta.url).pathname;
const fx = (name: string) => join(root, 'tests', 'fixtures', name);
const sample = readFileSync(join(root, 'public', 'samples', 'astronaut.recipe.json'), 'utf8');

function cli(args: string[], input?: string | Buffer) {
  const r = spawnSync(process.execPath, [join(root, 'cli', 'facewarp.js'), ...args], { encoding: 'utf8', timeout: 30_000, input });
  return { status: r.status, stderr: r.stderr, signal: r.signal };
}

/** A folder with the astronaut and its recipe (image.src "astronaut.png"). */
function project(): string {
  const dir = mkdtempSync(join(tmpdir(), 'fw-cli-in-'));
  copyFileSync(fx('astronaut.png'), join(dir, 'astronaut.png'));
  writeFileSync(join(dir, 'r.json'), sample);
  return dir;
}

const oneLine = (r: { stderr: string }) => expect(r.stderr.trim().split('\n')).toHaveLength(1);

describe('CLI inputs', () => {
  it('refuses devices, folders and pipes before reading a byte, quickly', () => {
    const dir = project();
    const t0 = Date.now();
    for (const [args, what] of [
      [['render', '/dev/zero', '--out', join(dir, 'o.png')], 'recipe'],
      [['render', join(dir, 'r.json'), '--image', '/dev/zero', '--out', join(dir, 'o.png')], 'photo'],
      [['warp', '--image', fx('astronaut.png'), '--from', '/dev/urandom', '--to', fx('astronaut-dst.json'), '--out', join(dir, 'o.png')], '--from file'],
      [['render', dir, '--out', join(dir, 'o.png')], 'recipe'],
    ] as const) {
      const r = cli([...args]);
      expect(r.status, r.stderr).toBe(1);
      expect(r.stderr).toMatch(new RegExp(`the ${what} .*(not a regular file|is a folder).*\\[NOT_A_FILE\\]`));
      oneLine(r);
    }
    const fifo = join(dir, 'pipe.json');
    expect(spawnSync('mkfifo', [fifo]).status).toBe(0);
    const r = cli(['render', fifo, '--out', join(dir, 'o.png')]);
    expect(r.stderr).toMatch(/not a regular file.*NOT_A_FILE/);
    expect(Date.now() - t0).toBeLessThan(15_000);
  });

  it('refuses files over their limit from their size, before reading them', () => {
    const dir = project();
    const big = join(dir, 'big.json');
    writeFileSync(big, Buffer.alloc(11 * 1024 * 1024, 0x20));
    const r = cli(['render', big, '--out', join(dir, 'o.png')]);
    expect(r.stderr).toMatch(/the recipe .*big\.json is 11\.0 MB; the limit is 10\.0 MB \[FILE_TOO_LARGE\]/);
    const anchors = join(dir, 'a.json');
    writeFileSync(anchors, Buffer.alloc(5 * 1024 * 1024, 0x20));
    expect(cli(['warp', '--image', fx('astronaut.png'), '--from', anchors, '--to', anchors, '--out', join(dir, 'o.png')]).stderr).toMatch(/FILE_TOO_LARGE/);
  });

  it('reads a recipe from stdin, bounded', () => {
    const dir = project();
    const r = cli(['render', '-', '--image', join(dir, 'astronaut.png'), '--out', join(dir, 'o.png')], sample);
    expect(r.status, r.stderr).toBe(0);
    expect(existsSync(join(dir, 'o.png'))).toBe(true);
  });

  it('finds the recipe’s photo inside its folder only: not by absolute path, .., a link out, or a URL', () => {
    const dir = project();
    const outside = mkdtempSync(join(tmpdir(), 'fw-cli-out-'));
    copyFileSync(fx('astronaut.png'), join(outside, 'secret.png'));
    mkdirSync(join(dir, 'sub'));
    symlinkSync(join(outside, 'secret.png'), join(dir, 'sub', 'link.png'));
    const withSrc = (src: string) => {
      const r = JSON.parse(sample);
      r.image.src = src;
      writeFileSync(join(dir, 'x.json'), JSON.stringify(r));
      return cli(['render', join(dir, 'x.json'), '--out', join(dir, 'o.png')]);
    };
    for (const [src, why] of [
      [join(outside, 'secret.png'), 'absolute path'],
      ['../' + outside.split('/').pop() + '/secret.png', 'out of the recipe'],
      ['sub/link.png', 'link out'],
      ['file:///etc/passwd', 'URL'],
      ['http://example.com/a.png', 'URL'],
    ]) {
      const r = withSrc(src);
      expect(r.status, src).toBe(1);
      expect(r.stderr).toMatch(new RegExp(`image\\.src .*${why}.*give the photo with --image \\[BAD_IMAGE_SRC\\]`));
      oneLine(r);
    }
    // Inside the folder (also in a subfolder) it is read.
    copyFileSync(fx('astronaut.png'), join(dir, 'sub', 'a.png'));
    expect(withSrc('sub/a.png').status).toBe(0);
  });

  it('accepts a byte-order mark and UTF-16, as the app does; says so when the bytes are not text', () => {
    const dir = project();
    const variants: [string, Buffer][] = [
      ['utf8-bom', Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(sample)])],
      ['utf16le', Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(sample, 'utf16le')])],
      ['utf16be', Buffer.concat([Buffer.from([0xfe, 0xff]), Buffer.from(sample, 'utf16le').swap16()])],
    ];
    for (const [name, bytes] of variants) {
      writeFileSync(join(dir, `${name}.json`), bytes);
      const r = cli(['render', join(dir, `${name}.json`), '--out', join(dir, `${name}.png`)]);
      expect(r.status, `${name}: ${r.stderr}`).toBe(0);
    }
    const anchors = JSON.stringify(JSON.parse(readFileSync(fx('astronaut-src.json'), 'utf8')));
    writeFileSync(join(dir, 'src-bom.json'), Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(anchors)]));
    expect(cli(['warp', '--image', fx('astronaut.png'), '--from', join(dir, 'src-bom.json'), '--to', fx('astronaut-dst.json'), '--out', join(dir, 'w.png')]).status).toBe(0);
    writeFileSync(join(dir, 'nobom16.json'), Buffer.from(sample, 'utf16le'));
    expect(cli(['render', join(dir, 'nobom16.json'), '--out', join(dir, 'o.png')]).stderr).toMatch(/not valid UTF-8 text \(it looks like UTF-16 without a byte-order mark.*\[BAD_TEXT\]/);
  });

  it('checks a photo’s size from its header before decoding it', () => {
    const dir = project();
    // 16384×4096: within 64 Mpix but over 8192 a side. Only the header is real.
    const png = PNG.sync.write(new PNG({ width: 8, height: 8 }));
    png.writeUInt32BE(16384, 16);
    png.writeUInt32BE(4096, 20);
    writeFileSync(join(dir, 'wide.png'), png);
    const t0 = Date.now();
    const r = cli(['render', join(dir, 'r.json'), '--image', join(dir, 'wide.png'), '--out', join(dir, 'o.png')]);
    expect(r.stderr).toMatch(/claims 16384×4096 pixels; the limit is 8192 px a side.*checked before decoding.*\[BAD_IMAGE\]/);
    expect(Date.now() - t0).toBeLessThan(5000);
  });

  it('draws a recipe on a smaller photo with anchors it brings together nudged apart, and says when they are too crowded to part', () => {
    const dir = project();
    const square = (side: number) => {
      const png = new PNG({ width: side, height: side });
      png.data.fill(128);
      writeFileSync(join(dir, `p${side}.png`), PNG.sync.write(png));
      return join(dir, `p${side}.png`);
    };
    // At 24×24 two of the sample's anchors come 0.28 px apart: nudged apart, it draws.
    const ok = cli(['render', join(dir, 'r.json'), '--image', square(24), '--out', join(dir, 'o24.png')]);
    expect(ok.stderr).not.toMatch(/ANCHORS_TOO_CLOSE/);
    expect(ok.status).toBe(0);
    const out = PNG.sync.read(readFileSync(join(dir, 'o24.png')));
    expect([out.width, out.height]).toEqual([24, 24]);
    // At 12×12 they are 0.14 px apart, more than half a pixel from room: it says so.
    const r = cli(['render', join(dir, 'r.json'), '--image', square(12), '--out', join(dir, 'o12.png')]);
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/after scaling the recipe from 512×512 to the photo's 12×12/);
    oneLine(r);
  });

  it('names denormal coordinates in its own words (no library names)', () => {
    const dir = project();
    const pts = JSON.parse(readFileSync(fx('astronaut-src.json'), 'utf8'));
    pts[0] = [1e-320, 5];
    writeFileSync(join(dir, 'd.json'), JSON.stringify(pts));
    const r = cli(['warp', '--image', fx('astronaut.png'), '--from', join(dir, 'd.json'), '--to', join(dir, 'd.json'), '--out', join(dir, 'o.png')]);
    expect(r.stderr).not.toMatch(/TooSmall|spade|triangulation failed/);
    expect(r.status, r.stderr).toBe(0);
  });

  it('escapes terminal control characters that come from a file', () => {
    const dir = project();
    const r = JSON.parse(sample);
    r['\u001b]0;owned\u0007\rx'] = 1;
    writeFileSync(join(dir, 'ctl.json'), JSON.stringify(r));
    const out = cli(['render', join(dir, 'ctl.json'), '--out', join(dir, 'o.png')]);
    expect(out.status).toBe(1);
    expect(out.stderr).not.toMatch(/[\u0000-\u0009\u000b-\u001f\u007f]/);
    expect(out.stderr).toContain('\\x1b]0;owned\\x07\\x0dx');
  });

  it('writes every output whole or not at all: the photo itself as --out survives a failure', () => {
    const dir = project();
    const photoPath = join(dir, 'astronaut.png');
    const before = readFileSync(photoPath);
    // Writing into a folder that cannot take the file (a folder with the output's name).
    mkdirSync(join(dir, 'o.png.partial'));
    const r = cli(['render', join(dir, 'r.json'), '--out', join(dir, 'o.png')]);
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/cannot write .*o\.png.*\[WRITE_FAILED\]/);
    // Written over its own input, the photo is replaced only once the new one is complete.
    const ok = cli(['warp', '--image', photoPath, '--from', fx('astronaut-src.json'), '--to', fx('astronaut-dst.json'), '--out', photoPath]);
    expect(ok.status, ok.stderr).toBe(0);
    expect(PNG.sync.read(readFileSync(photoPath)).width).toBe(512);
    expect(readFileSync(photoPath).equals(before)).toBe(false);
    expect(readdirSync(dir).filter((f) => f.endsWith('.partial') && f !== 'o.png.partial')).toEqual([]);
  });
});
