#!/usr/bin/env node
// Installs what a fresh machine lacks, once: the pinned Rust toolchain with its wasm32
// target, the wasm-bindgen CLI at exactly the crate's version, and (with --browser)
// Debian's Chromium for the end-to-end tests. Each step is skipped when already done.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const wantBrowser = process.argv.includes('--browser');

function run(cmd, args, opts = {}) {
  console.log(`[setup] ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...opts });
  if (r.status !== 0) {
    console.error(`[setup] failed: ${cmd} ${args.join(' ')}`);
    process.exit(1);
  }
}

function output(cmd, args) {
  try {
    return execFileSync(cmd, args, { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
  } catch {
    return null;
  }
}

// 1. Rust toolchain (rust-toolchain.toml) and the wasm32 target.
const toolchain = /channel\s*=\s*"([^"]+)"/.exec(readFileSync(join(root, 'rust-toolchain.toml'), 'utf8'))[1];
if (output('rustup', ['--version']) === null) {
  console.error('[setup] rustup is not installed; install Rust from rustup first.');
  process.exit(1);
}
const toolchains = output('rustup', ['toolchain', 'list']) ?? '';
if (!toolchains.split('\n').some((l) => l.startsWith(toolchain))) {
  run('rustup', ['toolchain', 'install', toolchain, '--profile', 'minimal', '--target', 'wasm32-unknown-unknown']);
}
const targets = output('rustup', ['target', 'list', '--installed', '--toolchain', toolchain]) ?? '';
if (!targets.includes('wasm32-unknown-unknown')) {
  run('rustup', ['target', 'add', 'wasm32-unknown-unknown', '--toolchain', toolchain]);
}

// 2. wasm-bindgen CLI at the version pinned with `=` in Cargo.toml.
const cargoToml = readFileSync(join(root, 'wasm-core', 'Cargo.toml'), 'utf8');
const wbVersion = /wasm-bindgen\s*=\s*"=([0-9.]+)"/.exec(cargoToml)[1];
const have = output('wasm-bindgen', ['--version']);
if (!have || !have.includes(wbVersion)) {
  console.log(`[setup] installing wasm-bindgen-cli ${wbVersion} (once; about 9 minutes on 2 cores)`);
  // No --locked: it fails on a yanked dependency of this version. --force: cargo's own
  // record may say "installed" while the binary is gone or another version is on PATH.
  run('cargo', ['install', '--force', 'wasm-bindgen-cli', '--version', wbVersion]);
}

// 3. Chromium for Playwright (npx playwright install cannot download here).
if (wantBrowser && !existsSync('/usr/bin/chromium')) {
  if (process.getuid && process.getuid() === 0) {
    run('apt-get', ['update']);
    run('apt-get', ['install', '-y', 'chromium'], { env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' } });
  } else {
    console.error('[setup] /usr/bin/chromium is missing: run `sudo apt-get install -y chromium` and try again.');
    process.exit(1);
  }
}
console.log('[setup] toolchain ready');
