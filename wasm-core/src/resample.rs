//! Bilinear resampling of RGBA8 with edge clamping, in 8-bit fixed point.
//!
//! Source positions are rounded to 1/256 px before sampling. That makes a map that is
//! the identity up to float noise reproduce its input bit for bit, and keeps every
//! weight an integer so rounding is the same natively and in wasm.

use crate::image::RgbaImage;

/// Sample `img` at `(sx, sy)` (pixel centres at integer coordinates), edge-clamped.
/// NaN maps to the top-left pixel rather than to garbage (`as i32` saturates).
#[inline(always)]
pub fn sample(img: &RgbaImage, sx: f32, sy: f32) -> [u8; 4] {
    let w = img.width as i32;
    let h = img.height as i32;
    // `+ 0.5` then truncate: rounds to nearest for every value that survives the clamp
    // (negatives clamp to 0 either way), without the libm call that `f32::round` costs.
    let fx = ((sx * 256.0 + 0.5) as i32).clamp(0, (w - 1) * 256);
    let fy = ((sy * 256.0 + 0.5) as i32).clamp(0, (h - 1) * 256);
    let x0 = (fx >> 8) as usize;
    let y0 = (fy >> 8) as usize;
    let ax = (fx & 255) as u32;
    let ay = (fy & 255) as u32;
    // At the last column/row the weight of the next pixel is 0, so reuse the same pixel.
    let x1 = if ax == 0 { x0 } else { x0 + 1 };
    let y1 = if ay == 0 { y0 } else { y0 + 1 };
    let stride = w as usize * 4;
    let d = &img.data;
    let (r0, r1) = (&d[y0 * stride..y0 * stride + stride], &d[y1 * stride..y1 * stride + stride]);
    let p00: &[u8; 4] = r0[x0 * 4..x0 * 4 + 4].try_into().unwrap_or(&[0; 4]);
    let p10: &[u8; 4] = r0[x1 * 4..x1 * 4 + 4].try_into().unwrap_or(&[0; 4]);
    let p01: &[u8; 4] = r1[x0 * 4..x0 * 4 + 4].try_into().unwrap_or(&[0; 4]);
    let p11: &[u8; 4] = r1[x1 * 4..x1 * 4 + 4].try_into().unwrap_or(&[0; 4]);
    let w00 = (256 - ax) * (256 - ay);
    let w10 = ax * (256 - ay);
    let w01 = (256 - ax) * ay;
    let w11 = ax * ay;
    let mut out = [0u8; 4];
    for c in 0..4 {
        let v = p00[c] as u32 * w00 + p10[c] as u32 * w10 + p01[c] as u32 * w01 + p11[c] as u32 * w11;
        out[c] = ((v + 32768) >> 16) as u8;
    }
    out
}

/// Resample a whole frame through a dense backward map: `map[2*i], map[2*i+1]` is the
/// source position of output pixel `i`.
pub fn resample_map(src: &RgbaImage, map: &[f64], out: &mut [u8]) {
    let n = src.width as usize * src.height as usize;
    debug_assert_eq!(map.len(), 2 * n);
    debug_assert_eq!(out.len(), 4 * n);
    for (i, px) in out.chunks_exact_mut(4).enumerate() {
        let s = sample(src, map[2 * i] as f32, map[2 * i + 1] as f32);
        px.copy_from_slice(&s);
    }
}
