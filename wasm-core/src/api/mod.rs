//! The JavaScript boundary: `Warper`, `Recipe` and the lists here; what a render found
//! (`render_info.rs`), the GIF encoder, the morph and the diagnostics are files of their own.
//!
//! Big data lives behind handles (`Warper`, `Recipe`); the photo is copied in once and
//! each frame is rendered into a buffer that wasm owns, read from JS through
//! `outputView()` (valid until the next call into the module) or copied by `output()`.
//! Errors arrive as JS `Error` objects with a stable `code` (and `field` for recipes).
//! The benchmark's and self-test's hooks live apart, in `diagnostics`.

use crate::anchors::Pinning;
use crate::error::CoreError;
use crate::image::RgbaImage;
use crate::recipe;
use crate::timeline::playback_order;
use crate::method::Method;
use crate::resample::Filter;
use crate::warp;
use glam::DVec2;
use wasm_bindgen::prelude::*;

mod diagnostics;
mod gif;
mod morph;
mod render_info;
pub use render_info::RenderInfo;

pub(super) fn js_error(e: CoreError) -> JsValue {
    let err = js_sys::Error::new(&e.to_string());
    let _ = js_sys::Reflect::set(&err, &"code".into(), &e.code().into());
    if let Some(f) = e.field() {
        let _ = js_sys::Reflect::set(&err, &"field".into(), &f.into());
    }
    err.into()
}

pub(super) fn points(flat: &[f64], what: &str) -> Result<Vec<DVec2>, JsValue> {
    if flat.len() % 2 != 0 {
        return Err(js_error(CoreError::BadParameter(format!(
            "{what} must hold x, y pairs: got {} numbers",
            flat.len()
        ))));
    }
    Ok(flat.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect())
}

pub(super) fn unknown_filter(name: &str) -> String {
    format!("filter \"{name}\" is not one of {}", Filter::ALL.map(|f| f.name()).join(", "))
}

pub(super) fn flatten(points: &[DVec2]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y]).collect()
}

/// One photo and one anchor set; renders frames for destination poses.
#[wasm_bindgen]
pub struct Warper {
    pub(super) inner: warp::Warper,
}

#[wasm_bindgen]
impl Warper {
    /// `rgba` is copied in once (width × height × 4 bytes, row-major).
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32, rgba: &[u8]) -> Result<Warper, JsValue> {
        let img = RgbaImage::new(width, height, rgba.to_vec()).map_err(js_error)?;
        Ok(Warper { inner: warp::Warper::new(img) })
    }

    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.inner.image().width
    }
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.inner.image().height
    }

    /// Source positions as [x0, y0, x1, y1, …]; `sigmas` one per anchor (NaN = default) or empty.
    #[wasm_bindgen(js_name = setAnchors)]
    pub fn set_anchors(&mut self, src: &[f64], sigmas: &[f64]) -> Result<(), JsValue> {
        let pts = points(src, "source positions")?;
        let s: Vec<Option<f64>> = sigmas.iter().map(|&v| if v.is_nan() { None } else { Some(v) }).collect();
        self.inner.set_anchors(&pts, &s).map_err(js_error)
    }

    /// piecewise | rbf | rbf-paper | perspective | bilinear | polynomial
    #[wasm_bindgen(js_name = setMethod)]
    pub fn set_method(&mut self, name: &str) -> Result<(), JsValue> {
        self.inner.set_method(Method::from_name(name).map_err(js_error)?);
        Ok(())
    }

    #[wasm_bindgen(getter)]
    pub fn method(&self) -> String {
        self.inner.method().name().to_string()
    }

    /// bilinear | bicubic (the default) | lanczos3: how source positions between pixels
    /// become colours.
    #[wasm_bindgen(js_name = setFilter)]
    pub fn set_filter(&mut self, name: &str) -> Result<(), JsValue> {
        let f = Filter::parse(name).ok_or_else(|| js_error(CoreError::BadParameter(unknown_filter(name))))?;
        self.inner.set_filter(f);
        Ok(())
    }

    /// Draw only the rows `lo..hi` from now on (one worker's band of the frame; `0, height`:
    /// all of them). Rows outside the band keep whatever the output held.
    #[wasm_bindgen(js_name = setRows)]
    pub fn set_rows(&mut self, lo: u32, hi: u32) -> Result<(), JsValue> {
        self.inner.set_rows(lo, hi).map_err(js_error)
    }

    /// Whether `setRows` narrows what a render draws (the local methods; the global ones
    /// draw whole frames, and an RBF band that folds says so in `RenderInfo.drewWhole`).
    #[wasm_bindgen(getter, js_name = drawsBands)]
    pub fn draws_bands(&self) -> bool {
        self.inner.draws_bands()
    }

    #[wasm_bindgen(getter)]
    pub fn filter(&self) -> String {
        self.inner.filter().name().to_string()
    }

    /// Pin the four corners (default true) and `border` extra points per side (default 0).
    #[wasm_bindgen(js_name = setPinning)]
    pub fn set_pinning(&mut self, corners: bool, border: u32) {
        self.inner.set_pinning(Pinning { corners, border });
    }

    /// RBF ridge λ ≥ 0 (0 = exact interpolation).
    #[wasm_bindgen(js_name = setSmoothing)]
    pub fn set_smoothing(&mut self, lambda: f64) -> Result<(), JsValue> {
        self.inner.set_smoothing(lambda).map_err(js_error)
    }

    /// One sigma for every anchor without its own; `undefined` restores the spacing-based default.
    #[wasm_bindgen(js_name = setSigma)]
    pub fn set_sigma(&mut self, sigma: Option<f64>) -> Result<(), JsValue> {
        self.inner.set_sigma_all(sigma).map_err(js_error)
    }

    /// Effective sigma of every anchor (user anchors, then pins).
    pub fn sigmas(&self) -> Vec<f64> {
        self.inner.sigmas().to_vec()
    }

    /// Source positions of every anchor, pins last, as [x0, y0, …].
    #[wasm_bindgen(js_name = allSources)]
    pub fn all_sources(&self) -> Vec<f64> {
        flatten(self.inner.all_sources())
    }

    /// Delaunay triangles of the source anchors as index triples into `allSources()`.
    pub fn triangles(&mut self) -> Result<Vec<u32>, JsValue> {
        Ok(self.inner.triangles().map_err(js_error)?.iter().flatten().copied().collect())
    }

    /// Render with the user anchors at `dst` ([x0, y0, …]); pins stay put.
    pub fn render(&mut self, dst: &[f64]) -> Result<RenderInfo, JsValue> {
        let pts = points(dst, "destination positions")?;
        let r = self.inner.render(&pts).map_err(js_error)?;
        Ok(r.into())
    }

    /// The last frame as a view into wasm memory: valid until the next call into the module.
    #[wasm_bindgen(js_name = outputView)]
    pub fn output_view(&self) -> js_sys::Uint8Array {
        // SAFETY: the view aliases `out`, which lives as long as the Warper and is not
        // reallocated by rendering; callers are told to copy before the next call.
        unsafe { js_sys::Uint8Array::view(self.inner.output()) }
    }

    /// The last frame, copied.
    pub fn output(&self) -> Vec<u8> {
        self.inner.output().to_vec()
    }

    /// 1 per pixel where the last RBF/global render folded over, as a view (see `outputView`).
    #[wasm_bindgen(js_name = foldMaskView)]
    pub fn fold_mask_view(&self) -> js_sys::Uint8Array {
        // SAFETY: as for `output_view`.
        unsafe { js_sys::Uint8Array::view(self.inner.fold_mask()) }
    }

    /// Where output point (x, y) samples the source for pose `dst`; undefined outside the mesh.
    #[wasm_bindgen(js_name = mapPoint)]
    pub fn map_point(&mut self, dst: &[f64], x: f64, y: f64) -> Result<Option<Vec<f64>>, JsValue> {
        let pts = points(dst, "destination positions")?;
        Ok(self.inner.map_point(&pts, DVec2::new(x, y)).map_err(js_error)?.map(|q| vec![q.x, q.y]))
    }
}

/// A parsed, validated recipe.
#[wasm_bindgen]
pub struct Recipe {
    pub(super) inner: recipe::Recipe,
}

#[wasm_bindgen]
impl Recipe {
    /// Parse and validate; throws `BAD_RECIPE` with `field` naming the bad field.
    pub fn parse(json: &str) -> Result<Recipe, JsValue> {
        Ok(Recipe { inner: recipe::Recipe::parse(json).map_err(js_error)? })
    }

    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// Throws `ASPECT_MISMATCH` when a `width`×`height` photo is of another shape than the
    /// one the recipe was made for (`Recipe::check_shape`).
    #[wasm_bindgen(js_name = checkShape)]
    pub fn check_shape(&self, width: u32, height: u32) -> Result<(), JsValue> {
        self.inner.check_shape(width, height).map_err(js_error)
    }

    /// The same recipe in pixels of a resized photo.
    #[wasm_bindgen(js_name = scaledTo)]
    pub fn scaled_to(&self, width: u32, height: u32) -> Recipe {
        Recipe { inner: self.inner.scaled_to(width, height) }
    }

    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.inner.width
    }
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.inner.height
    }
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> Option<String> {
        self.inner.name.clone()
    }
    #[wasm_bindgen(getter, js_name = imageSrc)]
    pub fn image_src(&self) -> Option<String> {
        self.inner.image_src.clone()
    }
    #[wasm_bindgen(getter)]
    pub fn method(&self) -> String {
        self.inner.method.name().to_string()
    }
    #[wasm_bindgen(getter, js_name = pinCorners)]
    pub fn pin_corners(&self) -> bool {
        self.inner.pinning.corners
    }
    #[wasm_bindgen(getter, js_name = pinBorder)]
    pub fn pin_border(&self) -> u32 {
        self.inner.pinning.border
    }
    #[wasm_bindgen(getter)]
    pub fn smoothing(&self) -> f64 {
        self.inner.smoothing
    }
    #[wasm_bindgen(getter)]
    pub fn sigma(&self) -> Option<f64> {
        self.inner.sigma
    }
    #[wasm_bindgen(getter, js_name = anchorCount)]
    pub fn anchor_count(&self) -> usize {
        self.inner.anchors.len()
    }
    /// Source positions [x0, y0, …].
    pub fn sources(&self) -> Vec<f64> {
        flatten(&self.inner.sources())
    }
    /// Each anchor's label, "" where the recipe gives none (what a widget names its points by).
    pub fn labels(&self) -> Vec<String> {
        self.inner.anchors.iter().map(|a| a.label.clone().unwrap_or_default()).collect()
    }
    /// Per-anchor sigma, NaN where the recipe gives none.
    pub fn sigmas(&self) -> Vec<f64> {
        self.inner.sigmas().iter().map(|s| s.unwrap_or(f64::NAN)).collect()
    }
    #[wasm_bindgen(getter, js_name = keyframeCount)]
    pub fn keyframe_count(&self) -> usize {
        self.inner.timeline.keyframes.len()
    }
    /// Destination positions of keyframe `k`.
    #[wasm_bindgen(js_name = keyframePositions)]
    pub fn keyframe_positions(&self, k: usize) -> Option<Vec<f64>> {
        self.inner.timeline.keyframes.get(k).map(|kf| flatten(&kf.positions))
    }
    /// Anchor destinations at normalised time t ∈ [0, 1].
    #[wasm_bindgen(js_name = positionsAt)]
    pub fn positions_at(&self, t: f64) -> Vec<f64> {
        flatten(&self.inner.positions_at(t))
    }
    /// Seconds from the first pose to the last, holds included.
    #[wasm_bindgen(getter)]
    pub fn duration(&self) -> f64 {
        self.inner.timeline.duration()
    }
    #[wasm_bindgen(getter)]
    pub fn fps(&self) -> f64 {
        self.inner.fps
    }
    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> u32 {
        self.inner.frame_count()
    }
    /// t of each frame.
    #[wasm_bindgen(js_name = frameTimes)]
    pub fn frame_times(&self) -> Vec<f64> {
        self.inner.frame_times()
    }
    #[wasm_bindgen(getter, js_name = loopMode)]
    pub fn loop_mode(&self) -> String {
        self.inner.loop_mode.name().to_string()
    }
    #[wasm_bindgen(getter, js_name = loopCount)]
    pub fn loop_count(&self) -> u32 {
        self.inner.loop_count
    }
    /// Frame indices of one playback cycle (ping-pong goes back down).
    #[wasm_bindgen(js_name = playbackOrder)]
    pub fn playback_order(&self) -> Vec<u32> {
        playback_order(self.inner.frame_count(), self.inner.loop_mode)
    }

    /// A `Warper` set up from this recipe for a photo of the recipe's size.
    #[wasm_bindgen(js_name = createWarper)]
    pub fn create_warper(&self, rgba: &[u8]) -> Result<Warper, JsValue> {
        let img = RgbaImage::new(self.inner.width, self.inner.height, rgba.to_vec()).map_err(js_error)?;
        let mut w = Warper { inner: warp::Warper::new(img) };
        self.configure(&mut w)?;
        Ok(w)
    }

    /// Set an existing `Warper` (a photo of the recipe's size) up to render this recipe.
    pub fn configure(&self, warper: &mut Warper) -> Result<(), JsValue> {
        self.inner.configure(&mut warper.inner).map_err(js_error)
    }

    /// A recipe document (JSON) scaled to another photo size, its shape kept: only the
    /// pixel numbers change (see `Scale`). Throws `BAD_RECIPE` if it is not a valid recipe.
    #[wasm_bindgen(js_name = scaleDocument)]
    pub fn scale_document(json: &str, width: u32, height: u32) -> Result<String, JsValue> {
        crate::scale::scale_document(json, width, height).map_err(js_error)
    }
}

/// Positions [x0, y0, …] in pixels of a `fromWidth`×`fromHeight` photo, in pixels of a
/// `toWidth`×`toHeight` version of it (pixel-centre scaling, as recipes scale).
#[wasm_bindgen(js_name = scalePositions)]
pub fn scale_positions(flat: &[f64], from_width: u32, from_height: u32, to_width: u32, to_height: u32) -> Result<Vec<f64>, JsValue> {
    let s = crate::scale::Scale::between((from_width, from_height), (to_width, to_height));
    Ok(flatten(&points(flat, "positions")?.into_iter().map(|p| s.point(p)).collect::<Vec<_>>()))
}

/// Every warp method, in menu order: `{ name, label, local, minAnchors, pinsCount,
/// description, comparison }`, where
/// `pinsCount` says whether the pinned corners count towards `minAnchors`. The app's menu,
/// the widget's `method` attribute and the CLI all read this list.
/// The resampling filters, in order: `{ name, label, description, default }`. The app's
/// menu, the widget's `filter` attribute, the CLI's `--filter` and the schema test read it.
#[wasm_bindgen(js_name = filterList)]
pub fn filter_list() -> js_sys::Array {
    Filter::ALL
        .iter()
        .map(|f| {
            let o = js_sys::Object::new();
            let set = |k: &str, v: JsValue| {
                let _ = js_sys::Reflect::set(&o, &k.into(), &v);
            };
            set("name", f.name().into());
            set("label", f.label().into());
            set("description", f.description().into());
            set("default", (*f == Filter::default()).into());
            JsValue::from(o)
        })
        .collect()
}

#[wasm_bindgen(js_name = methodList)]
pub fn method_list() -> js_sys::Array {
    Method::ALL
        .iter()
        .map(|m| {
            let o = js_sys::Object::new();
            let (min, pins) = m.min_anchors();
            let set = |k: &str, v: JsValue| {
                let _ = js_sys::Reflect::set(&o, &k.into(), &v);
            };
            set("name", m.name().into());
            set("label", m.label().into());
            set("local", m.is_local().into());
            set("bands", m.draws_bands().into());
            set("minAnchors", (min as u32).into());
            set("pinsCount", pins.into());
            set("description", m.description().into());
            set("comparison", m.for_comparison().into());
            JsValue::from(o)
        })
        .collect()
}
