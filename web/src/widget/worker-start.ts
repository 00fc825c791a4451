// How a widget's worker starts from a blob: URL, one rule for both builds.
//
// A page with an opaque origin (an `<iframe sandbox>` without `allow-same-origin`: `origin`
// is "null") cannot start a module worker from a blob: URL (Chromium reports an error
// event and nothing runs), but it can start a classic one, and a classic worker may
// `import()` a module: there the worker is a classic blob whose one line imports the
// module. Messages that come before the module has run (a classic worker dispatches them
// at once; a module worker holds them until its module has run) are kept and dispatched
// again once it has. A failed import is thrown again outside the promise, so the page
// hears it as the worker's `error` event, as it does for a module worker's failed import.

/** Whether this page's origin is opaque (a sandboxed frame without `allow-same-origin`). */
export const opaqueOrigin = (): boolean => self.origin === 'null';

/** A worker running the module at `href` (an http(s) or blob: URL) from a blob: URL of
 * this page's: a module worker importing it, or where this page's origin is opaque, a
 * classic one `import()`ing it. */
export function blobWorker(href: string): Worker {
  const classic = opaqueOrigin();
  const line = classic
    ? [
        'const early = [], keep = (e) => early.push(e);',
        "addEventListener('message', keep);",
        `import(${JSON.stringify(href)}).then(() => {`,
        "  removeEventListener('message', keep);",
        "  for (const e of early) dispatchEvent(new MessageEvent('message', { data: e.data, ports: [...e.ports] }));",
        '}, (e) => setTimeout(() => { throw e; }));',
        '',
      ].join('\n')
    : `import ${JSON.stringify(href)};\n`;
  // (A line of text, one per worker started: not revoked, as the worker fetches it after
  // the constructor returns.)
  const url = URL.createObjectURL(new Blob([line], { type: 'text/javascript' }));
  return new Worker(url, { type: classic ? 'classic' : 'module' });
}
