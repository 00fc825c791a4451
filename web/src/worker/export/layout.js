// Export format rules shared by the app's worker and the CLI (cli/facewarp.js): which
// frames an export holds and in what order, how frame files are named, how a sprite
// sheet is laid out, how often a GIF loops. Plain JavaScript so Node runs it as it is.

/** The file name of frame `k` in a folder or zip of PNG frames. */
export function frameFileName(k) {
  return `frame-${String(k).padStart(4, '0')}.png`;
}

/** The pattern `frameFileName` follows, as the frames' manifest states it. */
export const FRAME_PATTERN = 'frame-NNNN.png';

/**
 * The frame indices an export writes, in order: GIF and video play one cycle (ping-pong
 * comes back down, so the way back is rendered again); frames and sprite sheets hold each
 * frame once.
 * @param {'gif' | 'webm' | 'frames' | 'sprite'} kind
 * @param {number} frameCount
 * @param {ArrayLike<number>} playbackOrder
 * @returns {number[]}
 */
export function exportOrder(kind, frameCount, playbackOrder) {
  return kind === 'gif' || kind === 'webm' ? Array.from(playbackOrder) : Array.from({ length: frameCount }, (_, k) => k);
}

/**
 * How many times a GIF plays: once for a recipe that plays once, else its loop count
 * (0 = forever).
 * @param {string} loopMode
 * @param {number} loopCount
 */
export function gifLoops(loopMode, loopCount) {
  return loopMode === 'once' ? 1 : loopCount;
}

/**
 * Where each frame sits in a sprite sheet: a near-square grid, frame k at column k mod
 * columns, row k div columns.
 * @param {number} frameCount
 * @param {number} width frame width in px
 * @param {number} height frame height in px
 */
export function spriteGrid(frameCount, width, height) {
  const columns = Math.ceil(Math.sqrt(frameCount));
  const rows = Math.ceil(frameCount / columns);
  const at = (/** @type {number} */ k) => ({ x: (k % columns) * width, y: Math.floor(k / columns) * height });
  return { columns, rows, sheetWidth: columns * width, sheetHeight: rows * height, at };
}

/**
 * The JSON that travels beside a sprite sheet.
 * @param {{ image: string, frameCount: number, width: number, height: number, fps: number, loop: string, playbackOrder: ArrayLike<number> }} o
 */
export function spriteLayout(o) {
  const g = spriteGrid(o.frameCount, o.width, o.height);
  return {
    image: o.image,
    frameWidth: o.width,
    frameHeight: o.height,
    columns: g.columns,
    rows: g.rows,
    frames: Array.from({ length: o.frameCount }, (_, k) => ({ ...g.at(k), w: o.width, h: o.height })),
    fps: o.fps,
    loop: o.loop,
    playbackOrder: Array.from(o.playbackOrder),
  };
}

/**
 * The manifest inside a zip of PNG frames.
 * @param {number} frameCount
 * @param {number} width
 * @param {number} height
 */
export function framesManifest(frameCount, width, height) {
  return { frames: frameCount, width, height, pattern: FRAME_PATTERN };
}
