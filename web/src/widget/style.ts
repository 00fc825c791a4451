// The widget's look: its shadow root's parts (`shadowParts`), and their styles (a constructed stylesheet: no <style> element,
// so a strict style-src policy is no obstacle). Hosts style it through its parts, and the
// controls' colours through custom properties: --face-warp-button-bg, --face-warp-button-fg,
// --face-warp-controls-shade, --face-warp-accent (the scrubber and the dragged point).
// The canvas is given the photo's width (size.ts `keepLayout`) and kept to the widget's by
// min- and max-width: without a width of its own the widget is as wide as its photo, with
// one the canvas fills it, whatever the size its frames are drawn at.

export const css = `
:host { display: inline-block; position: relative; max-width: 100%; line-height: 0; contain: content; }
:host([hidden]) { display: none; }
[part=frame] { position: relative; width: 100%; }
canvas { display: block; width: 100%; min-width: 100%; max-width: 100%; height: auto; border-radius: inherit; touch-action: pan-x pan-y pinch-zoom; user-select: none; -webkit-user-select: none; -webkit-touch-callout: none; }
:host([interactive]) canvas { cursor: grab; }
[part=message] { line-height: 1.35; font: 13px/1.35 system-ui, sans-serif; color: #7f1d1d; background: #fee2e2; border: 1px solid #fca5a5; padding: 0.6em 0.8em; border-radius: 6px; min-width: 12em; }
[part=controls] { position: absolute; left: 0; right: 0; bottom: 0; display: flex; gap: 6px; align-items: center; padding: 6px; background: linear-gradient(transparent, var(--face-warp-controls-shade, rgb(0 0 0 / 0.45))); line-height: 1; }
[part=play-button] { font: 600 12px system-ui, sans-serif; padding: 4px 10px; border-radius: 999px; border: 0; background: var(--face-warp-button-bg, #fff); color: var(--face-warp-button-fg, #111); cursor: pointer; }
[part=scrubber] { flex: 1; min-width: 0; accent-color: var(--face-warp-accent, auto); }
[part=handles] { position: absolute; inset: 0; pointer-events: none; opacity: 0; transition: opacity 0.15s; }
:host([interactive]:hover) [part=handles], :host([interactive]:focus-within) [part=handles], [part=handles].dragging { opacity: 1; }
/* No hover on a touch screen: an interactive widget shows where a finger may drag. */
@media (hover: none) { :host([interactive]) [part=handles] { opacity: 1; } }
/* A dot is a button (the keyboard's way to a point) taking the presses near it: a finger-sized rim around it. */
[part=handle] { position: absolute; width: var(--handle-size, 10px); height: var(--handle-size, 10px); margin: calc(var(--handle-size, 10px) / -2 - 1.5px) 0 0 calc(var(--handle-size, 10px) / -2 - 1.5px); padding: 0; font: inherit; border-radius: 50%; background: rgb(250 204 21 / 0.9); border: 1.5px solid #111; box-shadow: 0 0 0 1px rgb(255 255 255 / 0.6); pointer-events: auto; touch-action: none; }
[part=handle]::before { content: ''; position: absolute; inset: -9px; border-radius: 50%; }
[part=handle]:focus-visible { outline: 2px solid var(--face-warp-accent, #2563eb); outline-offset: 2px; }
[part=handle].active { background: var(--face-warp-accent, #f97316); }
[hidden] { display: none !important; }
`;

let sheet: CSSStyleSheet | null = null;
/** The widgets' one constructed stylesheet (made on first use). */
export function styles(): CSSStyleSheet {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(css);
  }
  return sheet;
}

/** `root` given the widget's parts and styles: the frame (the canvas, the handles, the
 * controls) and the message; returns them. */
export function shadowParts(root: ShadowRoot) {
  root.adoptedStyleSheets = [styles()];
  root.innerHTML = `<div part="frame"><canvas part="canvas" role="img"></canvas><div part="handles" hidden></div><div part="controls" hidden><button part="play-button" type="button">Play</button><input part="scrubber" type="range" min="0" max="0" value="0" aria-label="Frame"></div></div><div part="message" role="alert" hidden></div>`;
  const part = <T extends HTMLElement>(name: string) => root.querySelector<T>(`[part=${name}]`)!;
  return { frame: part('frame'), canvas: part<HTMLCanvasElement>('canvas'), handles: part('handles'), controls: part('controls'), playBtn: part<HTMLButtonElement>('play-button'), scrubber: part<HTMLInputElement>('scrubber'), message: part('message') };
}
