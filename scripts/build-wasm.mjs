#!/usr/bin/env node
// cargo build (wasm32, release) → wasm-bindgen --target web → wasm-opt (npm binaryen).
// Output: web/src/core/pkg/. Skipped when no input changed since the last build.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const crate = join(root, 'wasm-core');
const out = join(root, 'web', 'src', 'core', 'pkg');
const stamp = join(out, '.inputs-sha256');

function files(dir) {
  return readdirSync(dir).flatMap((name) => {
    const p = join(dir, name);
    return statSync(p).isDirectory() ? files(p) : [p];
  });
}

const inputs = [
  ...files(join(crate, 'src')),
  join(crate, 'Cargo.toml'),
  join(crate, 'Cargo.lock'),
  join(crate, '.cargo', 'config.toml'),
  join(root, 'rust-toolchain.toml'),
  fileURLToPath(import.meta.url),
].filter(existsSync).sort();
const hash = createHash('sha256');
for (const f of inputs) hash.update(relative(root, f)).update(readFileSync(f));
const digest = hash.digest('hex');

if (!process.argv.includes('--force') && existsSync(stamp) && readFileSync(stamp, 'utf8') === digest
    && existsSync(join(out, 'facewarp_core_bg.wasm'))) {
  console.log('[build:wasm] up to date');
  process.exit(0);
}

function run(cmd, args, cwd = root) {
  console.log(`[build:wasm] ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd });
  if (r.status !== 0) process.exit(r.status ?? 1);
}

run('cargo', ['build', '--release', '--target', 'wasm32-unknown-unknown', '--lib'], crate);
mkdirSync(out, { recursive: true });
run('wasm-bindgen', [
  // No default URL in the glue: every caller says where the .wasm is (the app by its
  // build's asset URL, the widget beside itself or inline, Node by reading the file).
  '--target', 'web', '--omit-default-module-path', '--out-dir', out, '--out-name', 'facewarp_core',
  join(crate, 'target', 'wasm32-unknown-unknown', 'release', 'facewarp_core.wasm'),
]);
const wasm = join(out, 'facewarp_core_bg.wasm');
const before = statSync(wasm).size;
run(join(root, 'node_modules', '.bin', 'wasm-opt'), [
  '-O2', '--enable-bulk-memory', '--enable-nontrapping-float-to-int', '--enable-sign-ext',
  '--enable-mutable-globals', '--enable-reference-types', '--enable-multivalue', '--enable-simd',
  wasm, '-o', wasm,
]);
console.log(`[build:wasm] ${wasm}: ${before} → ${statSync(wasm).size} bytes`);
// The single-file widget carries the module as base64 (decoded without fetching a data: URL).
writeFileSync(join(out, 'wasm-inline.js'), `export default ${JSON.stringify(readFileSync(wasm).toString('base64'))};\n`);
writeFileSync(stamp, digest);
