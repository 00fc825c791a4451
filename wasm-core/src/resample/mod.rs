//! Resampling of RGBA8 with edge clamping, in fixed point: bilinear (`scalar`, `span`,
//! `simd`) and the sharper bicubic and Lanczos-3 (`filter`).
//!
//! Source positions are rounded to 1/256 px before sampling. That makes a map that is
//! the identity up to float noise reproduce its input bit for bit, and keeps every
//! weight an integer so rounding is the same natively and in wasm.
//!
//! - `scalar`: the reference (`sample_fixed`, `blend`), exact and simple;
//! - `span`: the fast paths the warps call (spans, rows, dense maps);
//! - `simd`: the SIMD128 kernels behind them in wasm builds;
//! - `filter`: bicubic and Lanczos-3 (weight tables, the scalar reference, the interior path);
//! - `selfcheck`: the fast paths against the reference, in the binary that ships.

mod filter;
mod scalar;
mod selfcheck;
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd;
mod span;

#[cfg(test)]
pub(crate) use selfcheck::xorshift;
pub use selfcheck::{kernel_mismatches, KERNEL};
pub use filter::Filter;
pub use span::{resample_map, sample, sample_row, sample_span, sample_span_inside, to_fixed};
