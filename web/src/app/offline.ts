// Offline: the production build registers its service worker (web/src/offline/sw.js, made
// into dist/sw.js by the build), so the app opens and works with no network. A new version
// waits until the person chooses to reload to it; the project is saved first, and the page
// reloads only then (not when the first version takes control).
import type { NoticeAction } from './messages.ts';

export function registerOffline(notice: (text: string, actions: NoticeAction[]) => void, saveNow: () => Promise<void> | null): void {
  if (!import.meta.env.PROD || !('serviceWorker' in navigator)) return;
  let chosen = false;
  const offer = (waiting: ServiceWorker) =>
    notice('A new version of facewarp is ready (your project is saved).', [{
      label: 'Reload to use it',
      run: async () => {
        await saveNow();
        chosen = true;
        waiting.postMessage('skip-waiting');
      },
    }]);
  navigator.serviceWorker.addEventListener('controllerchange', () => {
    if (chosen) location.reload();
  });
  navigator.serviceWorker.register(new URL('sw.js', document.baseURI)).then((reg) => {
    if (reg.waiting && navigator.serviceWorker.controller) offer(reg.waiting);
    reg.addEventListener('updatefound', () => {
      const w = reg.installing;
      w?.addEventListener('statechange', () => {
        if (w.state === 'installed' && navigator.serviceWorker.controller) offer(w);
      });
    });
  }, () => {
    // No service worker (a private window, a browser that refuses it): the app works online.
  });
}
