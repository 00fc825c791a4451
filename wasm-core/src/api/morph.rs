//! The two-photo morph across the boundary: `Recipe.morph*` getters say what the recipe's
//! `morph` section holds, `Recipe.createMorph` sets a `Morph` up, and `Morph.render(pose, t)`
//! renders a frame into a buffer wasm owns (read as `Warper`'s output is).

use super::gif::GifEncoder;
use super::{flatten, js_error, points, Recipe, RenderInfo};
use crate::error::CoreError;
use crate::image::RgbaImage;
use crate::resample::Filter;
use crate::morph;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Recipe {
    /// Whether the recipe morphs into a second photo (has a `morph` section).
    #[wasm_bindgen(getter, js_name = isMorph)]
    pub fn is_morph(&self) -> bool {
        self.inner.morph.is_some()
    }
    /// The second photo's `src`, if the recipe names one.
    #[wasm_bindgen(getter, js_name = morphImageSrc)]
    pub fn morph_image_src(&self) -> Option<String> {
        self.inner.morph.as_ref().and_then(|m| m.image_src.clone())
    }
    /// The second photo's size as the recipe gives it: [width, height].
    #[wasm_bindgen(js_name = morphImageSize)]
    pub fn morph_image_size(&self) -> Option<Vec<u32>> {
        self.inner.morph.as_ref().map(|m| vec![m.width, m.height])
    }
    /// The anchors on the second photo [x0, y0, …], in its pixels.
    #[wasm_bindgen(js_name = morphAnchors)]
    pub fn morph_anchors(&self) -> Option<Vec<f64>> {
        self.inner.morph.as_ref().map(|m| flatten(&m.anchors))
    }
    /// A `Morph` for photo A (the recipe's size) and photo B (`width`×`height`, any size).
    #[wasm_bindgen(js_name = createMorph)]
    pub fn create_morph(&self, rgba: &[u8], rgba_b: &[u8], width_b: u32, height_b: u32) -> Result<Morph, JsValue> {
        let a = RgbaImage::new(self.inner.width, self.inner.height, rgba.to_vec()).map_err(js_error)?;
        let b = RgbaImage::new(width_b, height_b, rgba_b.to_vec()).map_err(js_error)?;
        Ok(Morph { inner: morph::Morph::new(&self.inner, a, b).map_err(js_error)? })
    }
}

/// Two photos, one in-between shape per frame, warped and blended (see `morph.rs`).
#[wasm_bindgen]
pub struct Morph {
    inner: morph::Morph,
}

#[wasm_bindgen]
impl Morph {
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.inner.width()
    }
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.inner.height()
    }
    /// Render the frame at morph time `t` ∈ [0, 1] with photo A's anchors at `dst`.
    pub fn render(&mut self, dst: &[f64], t: f64) -> Result<RenderInfo, JsValue> {
        let pts = points(dst, "destination positions")?;
        Ok(self.inner.render(&pts, t).map_err(js_error)?.into())
    }
    /// The in-between shape at `t` for photo A's pose `dst`: where both photos' anchors go.
    #[wasm_bindgen(js_name = shapeAt)]
    pub fn shape_at(&self, dst: &[f64], t: f64) -> Result<Vec<f64>, JsValue> {
        Ok(flatten(&self.inner.shape_at(&points(dst, "destination positions")?, t)))
    }
    /// The second photo's anchors in the first photo's frame (after alignment).
    #[wasm_bindgen(js_name = secondSources)]
    pub fn second_sources(&self) -> Vec<f64> {
        flatten(self.inner.b_sources())
    }
    /// The last frame as a view into wasm memory: valid until the next call into the module.
    #[wasm_bindgen(js_name = outputView)]
    pub fn output_view(&self) -> js_sys::Uint8Array {
        // SAFETY: as for `Warper::output_view`: `out` is not reallocated by rendering.
        unsafe { js_sys::Uint8Array::view(self.inner.output()) }
    }
    /// The last frame, copied.
    pub fn output(&self) -> Vec<u8> {
        self.inner.output().to_vec()
    }
    /// Warp both photos with method `name` (see `methodList()`) from the next frame on.
    #[wasm_bindgen(js_name = setMethod)]
    pub fn set_method(&mut self, name: &str) -> Result<(), JsValue> {
        self.inner.set_method(crate::method::Method::from_name(name).map_err(js_error)?);
        Ok(())
    }
    /// Resample with filter `name` (see `filterList()`) from the next frame on.
    #[wasm_bindgen(js_name = setFilter)]
    pub fn set_filter(&mut self, name: &str) -> Result<(), JsValue> {
        let f = Filter::parse(name).ok_or_else(|| js_error(CoreError::BadParameter(super::unknown_filter(name))))?;
        self.inner.set_filter(f);
        Ok(())
    }
    /// Both photos' pixels (A, then B in A's frame): the palette source for a morph's GIF.
    #[wasm_bindgen(js_name = paletteSource)]
    pub fn palette_source(&self) -> Vec<u8> {
        self.inner.palette_source()
    }
}

#[wasm_bindgen]
impl GifEncoder {
    /// Add the last frame `morph` rendered, straight from wasm memory (as `addWarperFrame`).
    #[wasm_bindgen(js_name = addMorphFrame)]
    pub fn add_morph_frame(&mut self, morph: &Morph, delay_cs: u16) -> Result<(), JsValue> {
        self.inner.add_frame(morph.inner.output(), delay_cs).map_err(js_error)
    }

    /// `followFrame` with the last frame `morph` rendered (as `followWarperFrame`).
    #[wasm_bindgen(js_name = followMorphFrame)]
    pub fn follow_morph_frame(&mut self, morph: &Morph) -> Result<(), JsValue> {
        self.inner.follow(morph.inner.output(), None).map_err(js_error)
    }
}
