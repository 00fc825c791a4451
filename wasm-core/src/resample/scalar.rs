//! The scalar reference: bilinear sampling of RGBA8 in 1/256 px fixed point, edge-clamped,
//! written for exactness rather than speed. Every fast path (`span`, `simd`) is checked
//! against these functions (`selfcheck`).

use crate::image::RgbaImage;

/// Sample `img` at fixed-point `(fx, fy)` (1/256 px, pixel centres at multiples of 256),
/// edge-clamped, as a packed little-endian RGBA `u32`.
///
/// Weights are in 1/256 steps; see [`blend`] for the rounding.
#[inline(always)]
pub fn sample_fixed(img: &RgbaImage, fx: i32, fy: i32) -> u32 {
    let w = img.width as i32;
    let h = img.height as i32;
    let fx = fx.clamp(0, (w - 1) * 256);
    let fy = fy.clamp(0, (h - 1) * 256);
    let x0 = (fx >> 8) as usize;
    let y0 = (fy >> 8) as usize;
    let ax = (fx & 255) as u32;
    let ay = (fy & 255) as u32;
    // At the last column/row the weight of the next pixel is 0: reuse the same pixel.
    let x1 = x0 + (ax != 0) as usize;
    let y1 = y0 + (ay != 0) as usize;
    let stride = img.width as usize;
    let px = &img.packed;
    let get = |i: usize| px.get(i).copied().unwrap_or(0);
    let (p00, p10) = (get(y0 * stride + x0), get(y0 * stride + x1));
    let (p01, p11) = (get(y1 * stride + x0), get(y1 * stride + x1));
    blend(p00, p10, p01, p11, ax, ay)
}

/// Spread two 8-bit channels held in 16-bit lanes (`0x00BB00RR`) to 32-bit lanes of a u64.
#[inline(always)]
fn widen(v: u32) -> u64 {
    (v & 0xffff) as u64 | (((v >> 16) as u64) << 32)
}

/// The bilinear blend of four packed pixels with fractions `ax`, `ay` in 1/256: exactly
/// `Σ p·w / 65536` rounded. The horizontal pass keeps two channels per u32 (16-bit lanes,
/// at most 255·256), the vertical pass two per u64 (32-bit lanes), so no precision is
/// dropped between passes. The SIMD path computes the same integers.
#[inline(always)]
pub(super) fn blend(p00: u32, p10: u32, p01: u32, p11: u32, ax: u32, ay: u32) -> u32 {
    const M: u32 = 0x00ff_00ff;
    let (bx, by) = (256 - ax, 256 - ay);
    let rb_top = (p00 & M) * bx + (p10 & M) * ax;
    let ga_top = ((p00 >> 8) & M) * bx + ((p10 >> 8) & M) * ax;
    let rb_bot = (p01 & M) * bx + (p11 & M) * ax;
    let ga_bot = ((p01 >> 8) & M) * bx + ((p11 >> 8) & M) * ax;
    const ROUND: u64 = 32768 | (32768 << 32);
    let rb = (widen(rb_top) * by as u64 + widen(rb_bot) * ay as u64 + ROUND) >> 16;
    let ga = (widen(ga_top) * by as u64 + widen(ga_bot) * ay as u64 + ROUND) >> 16;
    let r = (rb & 0xff) as u32;
    let b = ((rb >> 32) & 0xff) as u32;
    let g = (ga & 0xff) as u32;
    let a = ((ga >> 32) & 0xff) as u32;
    r | (g << 8) | (b << 16) | (a << 24)
}
