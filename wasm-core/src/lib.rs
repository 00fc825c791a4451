//! facewarp-core: local image warps for facial expression animation, after Lin & Huang,
//! "Facial Expression Morphing and Animation with Local Warping Methods".
//!
//! Data flows one way: `RgbaImage` + anchors (validated in `anchors`) → a warp
//! (`piecewise`, `rbf`, `global`) giving a backward map → `resample` → an RGBA frame.
//! `timeline` turns keyframes into anchors(t); `recipe` reads and writes the JSON
//! document that the app, the CLI and the widget share. `Warper` (in `warp`) ties it
//! together. Everything here is plain Rust, tested natively; `api` is the only module
//! that knows about JavaScript.

pub mod anchors;
pub mod api;
pub mod error;
pub mod gif;
pub mod global;
pub mod image;
pub mod linalg;
pub mod mesh;
pub mod piecewise;
pub mod rbf;
pub mod rbf_grid;
pub mod recipe;
pub mod resample;
pub mod timeline;
pub mod warp;

pub use error::{CoreError, Result};
pub use image::RgbaImage;
pub use warp::{Method, Report, Warper};
