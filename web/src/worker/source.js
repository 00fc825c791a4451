// The frames of a recipe, shared by the app's worker (its sessions and exports) and the CLI
// (cli/facewarp.js): one photo renders through a Warper, a morph recipe (with a `morph`
// section) through a Morph over both photos. Either way `render(positions, t)` renders
// photo A's pose `positions` at time t (a morph also uses t for its own progress), and the
// frame is read with `output()`, `view()` or straight into a GIF. Plain JavaScript so Node
// runs it as it is.

/**
 * @typedef {{ width: number, height: number, rgba: Uint8Array }} Photo
 * @typedef {{ foldedTriangles: Uint32Array, foldPixels: number, condition: number, illConditioned: boolean, secondPhotoFolds: number, piecewiseTriangles?: number, drewWhole?: boolean, free(): void }} Info
 * @typedef {{
 *   morph: boolean,
 *   render(positions: Float64Array, t: number): Info,
 *   output(): Uint8Array,
 *   view(): Uint8Array,
 *   setMethod(name: string): void,
 *   setFilter(name: string): void,
 *   paletteSource(): Uint8Array,
 *   addToGif(gif: any, delay: number): void,
 *   followInGif(gif: any): void,
 *   secondSources(): Float64Array,
 *   free(): void,
 * }} FrameSource
 */

/** An error with the project's code, as the core's errors carry one. */
function coded(code, message) {
  return Object.assign(new Error(message), { code });
}

/**
 * @param {any} recipe a core `Recipe` in pixels of photo A
 * @param {Uint8Array} rgba photo A at the recipe's size
 * @param {Photo | null} second photo B, any size (needed by a morph recipe, else unused)
 * @returns {FrameSource}
 */
export function frameSource(recipe, rgba, second) {
  if (!recipe.isMorph) {
    const warper = recipe.createWarper(rgba);
    return {
      morph: false,
      render: (positions) => warper.render(positions),
      output: () => warper.output(),
      view: () => warper.outputView(),
      setMethod: (m) => warper.setMethod(m),
      setFilter: (f) => warper.setFilter(f),
      paletteSource: () => rgba,
      addToGif: (gif, delay) => gif.addWarperFrame(warper, delay),
      followInGif: (gif) => gif.followWarperFrame(warper),
      secondSources: () => new Float64Array(0),
      free: () => warper.free(),
    };
  }
  if (!second) throw coded('NO_SECOND_PHOTO', 'this recipe morphs into a second photo, and there is none: add the second photo');
  const morph = recipe.createMorph(rgba, second.rgba, second.width, second.height);
  return {
    morph: true,
    render: (positions, t) => morph.render(positions, t),
    output: () => morph.output(),
    view: () => morph.outputView(),
    setMethod: (m) => morph.setMethod(m),
    setFilter: (f) => morph.setFilter(f),
    paletteSource: () => morph.paletteSource(),
    addToGif: (gif, delay) => gif.addMorphFrame(morph, delay),
    followInGif: (gif) => gif.followMorphFrame(morph),
    secondSources: () => morph.secondSources(),
    free: () => morph.free(),
  };
}
