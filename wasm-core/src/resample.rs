//! Bilinear resampling of RGBA8 with edge clamping, in 8-bit fixed point.
//!
//! Source positions are rounded to 1/256 px before sampling. That makes a map that is
//! the identity up to float noise reproduce its input bit for bit, and keeps every
//! weight an integer so rounding is the same natively and in wasm.

use crate::image::RgbaImage;

/// Spread two 8-bit channels held in 16-bit lanes (`0x00BB00RR`) to 32-bit lanes of a u64.
#[inline(always)]
fn widen(v: u32) -> u64 {
    (v & 0xffff) as u64 | (((v >> 16) as u64) << 32)
}

/// Sample `img` at fixed-point `(fx, fy)` (1/256 px, pixel centres at multiples of 256),
/// edge-clamped, as a packed little-endian RGBA `u32`.
///
/// Exactly `Σ p·w / 65536` rounded, with w the bilinear weights in 1/256 steps: the
/// horizontal pass keeps two channels per u32 (16-bit lanes, at most 255·256), the
/// vertical pass two per u64 (32-bit lanes), so no precision is dropped between passes.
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

/// Float position → the resampler's 1/256 px grid. `+ 0.5` then truncate rounds to
/// nearest for everything that survives the clamp (negatives clamp to 0 either way),
/// without the libm call `f32::round` costs; NaN becomes 0 (`as` saturates).
#[inline(always)]
pub fn to_fixed(v: f32) -> i32 {
    (v * 256.0 + 0.5) as i32
}

/// Sample `img` at `(sx, sy)` (pixel centres at integer coordinates), edge-clamped.
#[inline(always)]
pub fn sample(img: &RgbaImage, sx: f32, sy: f32) -> [u8; 4] {
    sample_fixed(img, to_fixed(sx), to_fixed(sy)).to_le_bytes()
}

/// Resample a whole frame through a dense backward map: `map[2*i], map[2*i+1]` is the
/// source position of output pixel `i`.
pub fn resample_map(src: &RgbaImage, map: &[f64], out: &mut [u8]) {
    let n = src.width as usize * src.height as usize;
    debug_assert_eq!(map.len(), 2 * n);
    debug_assert_eq!(out.len(), 4 * n);
    for (px, m) in out.chunks_exact_mut(4).zip(map.chunks_exact(2)) {
        px.copy_from_slice(&sample(src, m[0] as f32, m[1] as f32));
    }
}
