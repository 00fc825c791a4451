// Work that must not hold up the next paint (the first frame's, at start): run once that
// frame is painted. A task queued from an animation frame runs after the frame's paint.

/** `fn` once the next frame is painted. */
export function afterPaint(fn: () => void): void {
  requestAnimationFrame(() => {
    const ch = new MessageChannel();
    ch.port1.onmessage = () => {
      ch.port1.close();
      fn();
    };
    ch.port2.postMessage(null);
  });
}
