// A Vite plugin for the app's build: the page names its boot script (web/src/app/boot.ts,
// built as an entry of its own, with no imports) first, as an `async` module that runs the
// moment it arrives, before the app's main script and its imports have come and been
// evaluated; and it asks for the engine's WebAssembly at once, beside its scripts (a
// `preload` link), instead of only once a script has run. The boot script asks for the
// sample's files (not by `preload` links: one, consumed by the script, failed once in a
// clean-clone run, and the editor could not start; a request that fails is made again),
// compiles the engine and starts the first render worker. The main script imports the same
// chunk, so it runs once, whichever asks first.
/** @returns {import('vite').Plugin} */
export function preloadEngine() {
  return {
    name: 'facewarp-preload',
    apply: 'build',
    transformIndexHtml: {
      order: 'post',
      handler(html, ctx) {
        if (!ctx.bundle || !ctx.filename.endsWith('index.html')) return html;
        const wasm = Object.keys(ctx.bundle).find((f) => /facewarp_core_bg.*\.wasm$/.test(f));
        // The chunk holding boot.ts's code (its entry chunk may be only a facade importing it).
        const boot = Object.values(ctx.bundle).find((c) => c.type === 'chunk' && c.moduleIds.some((id) => /[\\/]app[\\/]boot\.ts$/.test(id)));
        const tags = [];
        if (boot) tags.push({ tag: 'script', attrs: { type: 'module', async: true, crossorigin: true, src: `./${boot.fileName}` }, injectTo: 'head-prepend' });
        if (wasm) tags.push({ tag: 'link', attrs: { rel: 'preload', href: `./${wasm}`, as: 'fetch', type: 'application/wasm', crossorigin: '' }, injectTo: 'head' });
        return { html, tags };
      },
    },
  };
}
