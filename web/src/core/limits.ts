// Limits the page checks before the core sees a value (so a widget can stop reading a
// recipe at the limit, without wasm on its page). The core enforces the same numbers;
// `core.test.ts` checks that they agree.

/** Recipes larger than this are refused (wasm-core/src/recipe/mod.rs `MAX_RECIPE_BYTES`). */
export const MAX_RECIPE_BYTES = 10 * 1024 * 1024;

/** Keyframes a recipe may hold, the neutral among them (wasm-core/src/recipe/mod.rs
 * `MAX_KEYFRAMES`: one per frame of the longest animation, so a recorded performance fits). */
export const MAX_KEYFRAMES = 1000;

/** Two anchors (pins included) must be at least this far apart, in pixels, by source and by
 * destination (wasm-core/src/anchors.rs `MIN_ANCHOR_SPACING`): the editor keeps a moved
 * anchor this far from the others (editor/spacing.ts). */
export const MIN_ANCHOR_SPACING = 0.5;
