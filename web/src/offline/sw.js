// The app's service worker: it makes facewarp open and work with no network. The build
// (scripts/vite-offline.mjs) writes it to dist/sw.js with the list of every file of this
// version (the page, its scripts and styles, the engine's wasm, the export chunks, the
// sample) in place of PRECACHE, and a version from their names in place of VERSION.
// - install: this version's files are cached, all or nothing.
// - fetch: this version's files come from its cache (so the page, its scripts and the
//   chunks loaded later always belong together); the face model (face/) is cached the first
//   time Find face loads it, in a cache of its own that outlives versions.
// - a new version waits until the page says so ('skip-waiting', after the person chose to
//   reload, with the project saved); then it takes over and drops the old version's cache.
// Nothing here ever contacts another origin.
const VERSION = '__VERSION__';
const PRECACHE = /** @type {string[]} */ (JSON.parse('__PRECACHE__'));
const CACHE = `facewarp-app-${VERSION}`;
const LISTED = new Set(PRECACHE.filter((f) => f !== './'));
const MODEL = 'facewarp-face-model';

self.addEventListener('install', (event) => {
  event.waitUntil(caches.open(CACHE).then((c) => c.addAll(PRECACHE)));
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) if (key.startsWith('facewarp-app-') && key !== CACHE) await caches.delete(key);
    await self.clients.claim();
  })());
});

self.addEventListener('message', (event) => {
  if (event.data === 'skip-waiting') self.skipWaiting();
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  const scope = new URL(self.registration.scope);
  if (url.origin !== scope.origin || !url.pathname.startsWith(scope.pathname)) return;
  const path = url.pathname.slice(scope.pathname.length);
  if (path.startsWith('face/')) {
    event.respondWith((async () => {
      const cache = await caches.open(MODEL);
      const hit = await cache.match(req);
      if (hit) return hit;
      const res = await fetch(req);
      if (res.ok) await cache.put(req, res.clone());
      return res;
    })());
    return;
  }
  // Only this version's own files; anything else on the site (another page, a widget's
  // files in some folder) is none of this worker's business and goes to the network as if
  // it were not here.
  const own = req.mode === 'navigate' ? path === '' || path === 'index.html' : LISTED.has(path);
  if (!own) return;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    const hit = await cache.match(req.mode === 'navigate' ? './' : req, { ignoreSearch: req.mode === 'navigate' });
    return hit ?? fetch(req);
  })());
});
