// The example page: logs the widgets' events. Everything comes from this page's own origin.
const log = document.getElementById('log')!;
const counts: Record<string, number> = {};
for (const el of document.querySelectorAll('face-warp')) {
  for (const type of ['ready', 'play', 'pause', 'ended', 'error']) {
    el.addEventListener(type, (e) => {
      counts[`${el.id}:${type}`] = (counts[`${el.id}:${type}`] ?? 0) + 1;
      const d = (e as CustomEvent).detail ?? {};
      log.textContent = `${el.id}: ${type}${d.code ? ` ${d.code}: ${d.message}` : ''}`;
      (window as unknown as { widgetEvents: typeof counts }).widgetEvents = counts;
    });
  }
}
