// The npm package as someone installs it: `npm pack` (its prepack builds the wasm and the
// widget into the tarball), installed into an empty folder, then used with no Rust and no
// repository around: the CLI renders the sample byte for byte as the repository's does,
// `import('facewarp')` loads the core in Node, a page built with Vite imports
// `facewarp/widget`, and a TypeScript host file compiles against the package's types.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';

const root = new URL('../../', import.meta.url).pathname;
const tmp = mkdtempSync(join(tmpdir(), 'fw-pack-'));
const host = join(tmp, 'host');
const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
// Node alone on the path: no cargo, no wasm-bindgen, nothing of the repository.
const env = { ...process.env, PATH: dirname(process.execPath), npm_config_update_notifier: 'false' };
// npm itself: the one running the tests (`npm test`), else the one installed beside node.
const npmCli = process.env.npm_execpath?.endsWith('.js') ? process.env.npm_execpath : join(dirname(process.execPath), '..', 'lib', 'node_modules', 'npm', 'bin', 'npm-cli.js');
const npm = (args: string[], cwd: string) => execFileSync(process.execPath, [npmCli, ...args], { cwd, env: { ...process.env, npm_config_update_notifier: 'false' }, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
let tarball = '';

beforeAll(() => {
  const out = npm(['pack', '--json', '--pack-destination', tmp], root);
  // The prepack scripts print first; npm's JSON report comes last.
  tarball = join(tmp, JSON.parse(out.slice(out.lastIndexOf('[\n  {')))[0].filename);
  execFileSync('mkdir', ['-p', host]);
  writeFileSync(join(host, 'package.json'), JSON.stringify({ name: 'host', private: true, type: 'module' }));
  npm(['install', '--no-audit', '--no-fund', '--ignore-scripts', tarball], host);
}, 600_000);

describe('the npm package', () => {
  it('holds what it needs and none of the repository besides', () => {
    const list = execFileSync('tar', ['-tzf', tarball], { encoding: 'utf8' }).split('\n').filter(Boolean);
    for (const f of ['package/cli/facewarp.js', 'package/web/src/core/pkg/facewarp_core_bg.wasm', 'package/dist/widget/face-warp.js', 'package/dist/widget/face-warp.worker.js', 'package/dist/widget/facewarp_core_bg.wasm', 'package/dist/widget/face-warp.single.js', 'package/dist/widget/face-warp.d.ts', 'package/dist/widget/custom-elements.json', 'package/public/schema/recipe.v1.json']) {
      expect(list, f).toContain(f);
    }
    expect(list.filter((f) => /wasm-core\/|tests\/|\.rs$|fixtures/.test(f))).toEqual([]);
    // The CLI's runtime dependencies only: no face model, no tfjs, no muxer.
    const installed = readdirSync(join(host, 'node_modules')).filter((d) => !d.startsWith('.'));
    expect(installed.sort()).toEqual(['facewarp', 'jpeg-js', 'pngjs']);
  });

  it('npx facewarp renders the sample frame byte for byte as the repository does, with no Rust on the path', () => {
    const sample = join(host, 'node_modules', 'facewarp', 'public', 'samples', 'astronaut.recipe.json');
    const bin = join(host, 'node_modules', '.bin', 'facewarp');
    const v = spawnSync(bin, ['--version'], { env, encoding: 'utf8' });
    expect(v.stdout.trim()).toBe(`facewarp ${pkg.version}`);
    const a = spawnSync(bin, ['render', sample, '--t', '0.5', '--out', join(tmp, 'installed.png')], { env, encoding: 'utf8', cwd: host });
    expect(a.status, a.stderr).toBe(0);
    const b = spawnSync(process.execPath, [join(root, 'cli', 'facewarp.js'), 'render', join(root, 'public', 'samples', 'astronaut.recipe.json'), '--t', '0.5', '--out', join(tmp, 'repo.png')], { encoding: 'utf8' });
    expect(b.status, b.stderr).toBe(0);
    expect(readFileSync(join(tmp, 'installed.png')).equals(readFileSync(join(tmp, 'repo.png')))).toBe(true);
  });

  it("import('facewarp') loads the core in Node", () => {
    writeFileSync(join(host, 'core.mjs'), "const { loadCoreNode } = await import('facewarp');\nconst core = await loadCoreNode();\nconsole.log(JSON.stringify(core.methodList().map((m) => m.name)));\n");
    const r = spawnSync(process.execPath, ['core.mjs'], { cwd: host, env, encoding: 'utf8' });
    expect(r.status, r.stderr).toBe(0);
    expect(JSON.parse(r.stdout)).toContain('piecewise');
  });

  it('a page built with Vite imports facewarp/widget (its worker and .wasm carried along), and a TypeScript host compiles against its types', () => {
    writeFileSync(join(host, 'index.html'), '<!doctype html><meta charset="utf-8"><title>host</title><face-warp src="a.png" recipe="a.json"></face-warp><script type="module" src="./main.ts"></script>\n');
    writeFileSync(join(host, 'main.ts'), [
      "import 'facewarp/widget';",
      "import type { FaceWarpElement } from 'facewarp/widget';",
      "const el: FaceWarpElement = document.querySelector('face-warp')!;",
      "el.addEventListener('ready', (e) => console.log(e.detail.frames, e.detail.width));",
      "el.addEventListener('error', (e) => console.log(e.detail.code.toLowerCase(), e.code));",
      "el.currentFrame = 3;",
      "el.play();",
      '',
    ].join('\n'));
    writeFileSync(join(host, 'tsconfig.json'), JSON.stringify({ compilerOptions: { target: 'ES2022', module: 'ESNext', moduleResolution: 'Bundler', lib: ['ES2022', 'DOM'], strict: true, noEmit: true, skipLibCheck: false }, files: ['main.ts'] }));
    const tsc = spawnSync(process.execPath, [join(root, 'node_modules', 'typescript', 'bin', 'tsc'), '-p', host], { encoding: 'utf8' });
    expect(tsc.status, tsc.stdout + tsc.stderr).toBe(0);
    // A wrong use is caught (the types are real): currentFrame is a number.
    writeFileSync(join(host, 'bad.ts'), "import type { FaceWarpElement } from 'facewarp/widget';\nconst el = document.querySelector('face-warp')!;\nconst f: FaceWarpElement = el;\nf.currentFrame = 'three';\n");
    writeFileSync(join(host, 'tsconfig.bad.json'), JSON.stringify({ extends: './tsconfig.json', files: ['bad.ts'] }));
    expect(spawnSync(process.execPath, [join(root, 'node_modules', 'typescript', 'bin', 'tsc'), '-p', join(host, 'tsconfig.bad.json')], { encoding: 'utf8' }).status).not.toBe(0);
    const vite = spawnSync(process.execPath, [join(root, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--logLevel', 'error', '--outDir', join(host, 'out')], { cwd: host, encoding: 'utf8' });
    expect(vite.status, vite.stderr).toBe(0);
    const js = readdirSync(join(host, 'out', 'assets')).filter((f) => f.endsWith('.js')).map((f) => readFileSync(join(host, 'out', 'assets', f), 'utf8')).join('\n');
    expect(js).toContain('face-warp');
    expect(existsSync(join(host, 'out', 'index.html'))).toBe(true);
    // The host's build carries the widget's worker and .wasm along (the widget names both as
    // literals a bundler sees), and its code points at them: without the .wasm the widget
    // failed on the built page with WASM_LOAD_FAILED.
    const assets = readdirSync(join(host, 'out', 'assets'));
    const wasm = assets.find((f) => /^facewarp_core_bg.*\.wasm$/.test(f));
    const worker = assets.find((f) => /^face-warp\.worker.*\.js$/.test(f));
    expect(wasm, assets.join(', ')).toBeDefined();
    expect(worker, assets.join(', ')).toBeDefined();
    expect(readFileSync(join(host, 'out', 'assets', wasm!)).subarray(0, 4)).toEqual(Buffer.from([0, 0x61, 0x73, 0x6d]));
    expect(js).toContain(wasm!);
    expect(js).toContain(worker!);
  });
});
