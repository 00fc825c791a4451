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
 * @param {'gif' | 'mp4' | 'webm' | 'frames' | 'sprite'} kind
 * @param {number} frameCount
 * @param {ArrayLike<number>} playbackOrder
 * @returns {number[]}
 */
export function exportOrder(kind, frameCount, playbackOrder) {
  return kind === 'gif' || kind === 'mp4' || kind === 'webm' ? Array.from(playbackOrder) : Array.from({ length: frameCount }, (_, k) => k);
}

/**
 * The run of an export's `count` frames (export order) that part `index` of `of` writes, as
 * `[from, to)`: equal runs, the longer ones last. Only formats whose file can be written in
 * parts are (GIF, frames: `partsAllowed`).
 * @param {number} count
 * @param {number} index
 * @param {number} of
 * @returns {[number, number]}
 */
export function partRange(count, index, of) {
  return [Math.floor((index * count) / of), Math.floor(((index + 1) * count) / of)];
}

/** Whether an export of this kind can be made in parts side by side (a GIF's frames need
 * only the frame before them; a zip's entries none, its parts' indexes are joined; sprite
 * sheets are files of their own, a part whole sheets: `spritePartRange`); a video's
 * encoder is one stream.
 * @param {'gif' | 'mp4' | 'webm' | 'frames' | 'sprite'} kind */
export function partsAllowed(kind) {
  return kind === 'gif' || kind === 'frames' || kind === 'sprite';
}

/**
 * The frames `[from, to)` that part `index` of `of` of a sprite-sheet export writes: whole
 * sheets (`partRange` over the sheets), so no sheet is split between workers; a part may
 * have none, when there are fewer sheets than parts.
 * @param {number} frameCount
 * @param {number} width frame width in px
 * @param {number} height frame height in px
 * @param {number} index
 * @param {number} of
 * @returns {[number, number]}
 */
export function spritePartRange(frameCount, width, height, index, of) {
  const g = spriteGrid(frameCount, width, height);
  const [a, b] = partRange(g.sheets, index, of);
  return [Math.min(frameCount, a * g.perSheet), Math.min(frameCount, b * g.perSheet)];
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
 * The largest sprite sheet written, per side and in pixels: 4096 × 4096 (16 Mpix, 64 MB
 * of RGBA) is within every browser's canvas limits (Safari's 16.7 Mpix is the smallest),
 * and keeps what an export holds at once bounded. More frames go into further sheets.
 */
export const MAX_SHEET_SIDE = 4096;

/**
 * Where each frame sits: a near-square grid per sheet, as many sheets as needed (each at
 * most MAX_SHEET_SIDE a side; a single frame larger than that gets a sheet of its own).
 * Frame k is on sheet floor(k / perSheet), at column (k mod perSheet) mod columns.
 * @param {number} frameCount
 * @param {number} width frame width in px
 * @param {number} height frame height in px
 */
export function spriteGrid(frameCount, width, height) {
  const maxColumns = Math.max(1, Math.floor(MAX_SHEET_SIDE / width));
  const maxRows = Math.max(1, Math.floor(MAX_SHEET_SIDE / height));
  const onOne = Math.min(frameCount, maxColumns * maxRows);
  let columns = Math.min(maxColumns, Math.ceil(Math.sqrt(onOne)));
  let rows = Math.ceil(onOne / columns);
  if (rows > maxRows) {
    rows = maxRows;
    columns = Math.ceil(onOne / rows);
  }
  const perSheet = columns * rows;
  const sheets = Math.max(1, Math.ceil(frameCount / perSheet));
  const at = (/** @type {number} */ k) => {
    const i = k % perSheet;
    return { sheet: Math.floor(k / perSheet), x: (i % columns) * width, y: Math.floor(i / columns) * height };
  };
  return { columns, rows, perSheet, sheets, sheetWidth: columns * width, sheetHeight: rows * height, at };
}

/**
 * The file name of sheet `i` of `sheets`: `base.png` when there is one, else `base-1.png`, …
 * @param {string} base the name without `.png`
 * @param {number} i
 * @param {number} sheets
 */
export function sheetName(base, i, sheets) {
  return sheets === 1 ? `${base}.png` : `${base}-${i + 1}.png`;
}

/**
 * The JSON that travels beside the sprite sheets: the grid, each sheet's file, and for each
 * frame its sheet and place (`image`, `columns`, `rows` name the first sheet).
 * @param {{ base: string, frameCount: number, width: number, height: number, fps: number, loop: string, playbackOrder: ArrayLike<number> }} o
 */
export function spriteLayout(o) {
  const g = spriteGrid(o.frameCount, o.width, o.height);
  const sheets = Array.from({ length: g.sheets }, (_, i) => sheetName(o.base, i, g.sheets));
  return {
    image: sheets[0],
    sheets,
    frameWidth: o.width,
    frameHeight: o.height,
    columns: g.columns,
    rows: g.rows,
    frames: Array.from({ length: o.frameCount }, (_, k) => {
      const { sheet, x, y } = g.at(k);
      return { sheet, x, y, w: o.width, h: o.height };
    }),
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
