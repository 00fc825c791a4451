// A Vite plugin for the app's build: writes dist/sw.js (web/src/offline/sw.js with this
// version's file list and a version stamp). The list is every file the build emits for the
// app (the widget has its own builds and no service worker) and the public files the app
// needs offline: the sample, the manifest and its icons. The face model is not listed: the
// worker caches it the first time Find face loads it.
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';

/** Files under `dir`, relative to it, with forward slashes. */
function walk(dir, base = dir) {
  return readdirSync(dir).flatMap((name) => {
    const p = join(dir, name);
    return statSync(p).isDirectory() ? walk(p, base) : [relative(base, p).split('\\').join('/')];
  });
}

/** @param {{ publicDir: string, source: string }} opts */
export function offline(opts) {
  return {
    name: 'facewarp-offline',
    apply: 'build',
    generateBundle(_options, bundle) {
      const emitted = Object.keys(bundle).filter((f) => !f.endsWith('.map'));
      const wanted = (f) => /^(favicon\.svg|manifest\.webmanifest|icons\/|samples\/)/.test(f);
      const files = ['./', ...emitted, ...walk(opts.publicDir).filter(wanted)].sort();
      const version = createHash('sha256').update(files.join('\n')).digest('hex').slice(0, 12);
      const source = readFileSync(opts.source, 'utf8').replace('__VERSION__', version).replace("'__PRECACHE__'", JSON.stringify(JSON.stringify(files)));
      this.emitFile({ type: 'asset', fileName: 'sw.js', source });
    },
  };
}
