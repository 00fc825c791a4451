//! facewarp-core: local image warps for facial expression animation, after Lin & Huang,
//! "Facial Expression Morphing and Animation with Local Warping Methods".
//!
//! Data flows one way: `RgbaImage` + anchors (validated in `anchors`) → a warp
//! (`piecewise`, `rbf`, `global`) giving a backward map → `resample` → an RGBA frame.
//! `timeline` turns keyframes into anchors(t); `recipe` reads and writes the JSON
//! document that the app, the CLI and the widget share. `Warper` (in `warp`) ties it
//! together. Everything here is plain Rust, tested natively; `api` is the only module
//! that knows about JavaScript.

// Private modules; what other crates (the tests, the fuzz targets, the examples) may use
// is listed below, as spade does. `api` is reached only through wasm-bindgen's exports.
mod anchors;
mod api;
mod error;
mod gif;
mod palette;
mod global;
mod image;
mod linalg;
mod mesh;
mod method;
mod morph;
mod mouth;
mod nudge;
mod piecewise;
mod raster;
mod rbf;
mod rbf_render;
mod recipe;
mod resample;
mod scale;
mod smooth;
mod timeline;
mod warp;

pub use anchors::Pinning;
pub use error::{CoreError, Result};
pub use gif::GifWriter;
pub use palette::{Dither, Palette};
pub use global::GlobalKind;
pub use image::RgbaImage;
pub use mesh::Mesh;
pub use piecewise::Piecewise;
pub use resample::Filter;
pub use rbf::{Form as RbfForm, RbfField};
pub use recipe::Recipe;
pub use scale::{scale_document, Scale};
pub use timeline::{Easing, LoopMode};
pub use method::Method;
pub use morph::{Align, Morph, MorphSpec};
pub use warp::{Dirty as WarpDirty, Report, Warper};

/// Internals the behaviour tests and the benchmark example check against (oracles and
/// reference samplers); not part of the API.
#[doc(hidden)]
pub mod internals {
    pub use crate::anchors::margin;
    pub use crate::piecewise::cross;
    pub use crate::resample::{resample_map, sample};
}
