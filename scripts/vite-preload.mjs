// A Vite plugin for the app's build: the page asks for the engine's WebAssembly at once,
// beside its scripts (a `preload` link), instead of only once its script has run: the first
// warped frame comes that much sooner. (The sample is fetched by the script, with a retry:
// a preload it consumed failed once in a clean-clone run, and the editor could not start.)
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
        const tags = [];
        if (wasm) tags.push({ tag: 'link', attrs: { rel: 'preload', href: `./${wasm}`, as: 'fetch', type: 'application/wasm', crossorigin: '' }, injectTo: 'head' });
        return { html, tags };
      },
    },
  };
}
