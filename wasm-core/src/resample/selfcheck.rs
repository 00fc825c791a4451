//! The self-check: the build's fast kernels (SIMD in wasm) against the scalar reference on
//! random blocks, spans and rows. The wasm test suite calls it through `kernelSelfTest`, so
//! the code paths are checked in the binary that ships.

use super::filter::{self, sample_filtered, Filter};
use super::scalar::{blend, sample_fixed};
use super::span::{sample_interior, sample_row, sample_span, span_fixed};
use crate::image::RgbaImage;

/// Which resampling kernels this build runs: `"simd128"` or `"scalar"`.
pub const KERNEL: &str = if cfg!(all(target_arch = "wasm32", target_feature = "simd128")) { "simd128" } else { "scalar" };

/// A small deterministic generator (xorshift64) for self-checks and tests.
pub(crate) fn xorshift(mut seed: u64) -> impl FnMut() -> u64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    }
}

/// Compare the build's interior kernel (SIMD in wasm) and the span fast path with the
/// scalar reference `blend`/`sample_fixed` on `n` random 2×2 blocks and spans of a random
/// image; returns how many samples differ (0 expected). The wasm test suite calls it so
/// that both code paths are checked in the binary that ships.
pub fn kernel_mismatches(n: u32) -> u32 {
    let mut rnd = xorshift(0x9e37_79b9_7f4a_7c15);
    let (w, h) = (37u32, 23u32);
    let data: Vec<u8> = (0..w * h * 4).map(|_| rnd() as u8).collect();
    let img = RgbaImage::new(w, h, data).expect("valid size");
    let mut bad = 0;
    for _ in 0..n {
        let fx = (rnd() % ((w as u64 - 1) * 256)) as i32;
        let fy = (rnd() % ((h as u64 - 1) * 256)) as i32;
        let (i, s) = ((fy >> 8) as usize * w as usize + (fx >> 8) as usize, w as usize);
        let p = &img.packed;
        let reference = blend(p[i], p[i + 1], p[i + s], p[i + s + 1], (fx & 255) as u32, (fy & 255) as u32);
        bad += (sample_interior(&img, fx, fy) != reference) as u32;
        bad += (sample_fixed(&img, fx, fy) != reference) as u32;
        // A span that starts here, steps a random affine amount, and may leave the image;
        // one in three steps one pixel right within 1/4096 px (the constant-weight pass), some
        // of them exactly, some on whole pixels (a copy); one in six about one pixel right
        // (blocks that are mostly neighbours).
        let (dx, dy) = match rnd() % 6 {
            0 => ((1 << 24) + (rnd() % 8192) as i64 - 4096, (rnd() % 8192) as i64 - 4096),
            1 => (1 << 24, 0),
            2 => ((1 << 24) + (rnd() % 2_000_000) as i64 - 1_000_000, (rnd() % 2_000_000) as i64 - 1_000_000),
            _ => ((rnd() % 600_000) as i64 - 300_000, (rnd() % 600_000) as i64 - 300_000),
        };
        let fx = if dx == 1 << 24 && rnd() % 2 == 0 { fx & !255 } else { fx };
        let fy = if dx == 1 << 24 && rnd() % 2 == 0 { fy & !255 } else { fy };
        let (ax, ay) = ((fx as i64) << 16, (fy as i64) << 16);
        let len = 1 + (rnd() % 40) as usize;
        let mut out = vec![0u8; len * 4];
        sample_span(&img, &mut out, ax, ay, dx, dy, Filter::Bilinear);
        for k in 0..len {
            let want = sample_fixed(&img, span_fixed(ax + dx * k as i64), span_fixed(ay + dy * k as i64));
            bad += (u32::from_le_bytes([out[4 * k], out[4 * k + 1], out[4 * k + 2], out[4 * k + 3]]) != want) as u32;
        }
        // A row at per-pixel positions: mostly near the pixels, some far outside, some runs
        // of the pixels' own positions (left as the photo's), over a copy of the photo's row.
        let (x0, y) = ((rnd() % w as u64) as u32, (rnd() % h as u64) as u32);
        let len = 1 + (rnd() % 40).min((w - x0) as u64 - 1) as usize;
        let own = rnd() % 3 == 0;
        let pos: Vec<(i32, i32)> = (0..len)
            .map(|k| {
                let (ox, oy) = (((x0 as usize + k) << 8) as i32, (y << 8) as i32);
                match rnd() % 8 {
                    _ if own => (ox, oy),
                    0 => ((rnd() % 40_000) as i32 - 20_000, (rnd() % 40_000) as i32 - 20_000),
                    1 => (ox, oy),
                    _ => (ox + (rnd() % 1500) as i32 - 750, oy + (rnd() % 1500) as i32 - 750),
                }
            })
            .collect();
        let (fxs, fys): (Vec<i32>, Vec<i32>) = pos.iter().copied().unzip();
        let row = (y * w + x0) as usize * 4..(y * w + x0) as usize * 4 + len * 4;
        let mut out = img.data()[row.clone()].to_vec();
        sample_row(&img, &mut out, &fxs, &fys, x0, y, Filter::Bilinear);
        for k in 0..len {
            let want = sample_fixed(&img, fxs[k], fys[k]);
            bad += (u32::from_le_bytes([out[4 * k], out[4 * k + 1], out[4 * k + 2], out[4 * k + 3]]) != want) as u32;
        }
    }
    bad + filtered_mismatches(&img, &mut rnd, n / 4)
}

/// The bicubic and Lanczos-3 paths (SIMD in wasm: single pixels, spans, rows) against
/// `filter::sample_filtered`, at positions all over the image and beyond its edges.
fn filtered_mismatches(img: &RgbaImage, rnd: &mut impl FnMut() -> u64, n: u32) -> u32 {
    let (w, h) = (img.width, img.height);
    let px = |out: &[u8], k: usize| u32::from_le_bytes([out[4 * k], out[4 * k + 1], out[4 * k + 2], out[4 * k + 3]]);
    let mut bad = 0;
    for f in [Filter::Bicubic, Filter::Lanczos3] {
        let t = filter::table(f);
        for _ in 0..n {
            let fx = (rnd() % ((w as u64 + 8) * 256)) as i32 - 4 * 256;
            let fy = (rnd() % ((h as u64 + 8) * 256)) as i32 - 4 * 256;
            bad += (filter::sample_any_filtered(img, t, fx, fy) != sample_filtered(img, t, fx, fy)) as u32;
            let (dx, dy) = ((rnd() % 600_000) as i64 - 300_000, (rnd() % 600_000) as i64 - 300_000);
            let (ax, ay) = ((fx as i64) << 16, (fy as i64) << 16);
            let len = 1 + (rnd() % 30) as usize;
            let mut out = vec![0u8; len * 4];
            sample_span(img, &mut out, ax, ay, dx, dy, f);
            for k in 0..len {
                bad += (px(&out, k) != sample_filtered(img, t, span_fixed(ax + dx * k as i64), span_fixed(ay + dy * k as i64))) as u32;
            }
            let (x0, y) = ((rnd() % w as u64) as u32, (rnd() % h as u64) as u32);
            let len = 1 + (rnd() % 20).min((w - x0) as u64 - 1) as usize;
            let (fxs, fys): (Vec<i32>, Vec<i32>) = (0..len).map(|k| ((((x0 as usize + k) << 8) as i32) + (rnd() % 1500) as i32 - 750, ((y << 8) as i32) + (rnd() % 1500) as i32 - 750)).unzip();
            let mut out = vec![0u8; len * 4];
            sample_row(img, &mut out, &fxs, &fys, x0, y, f);
            for k in 0..len {
                bad += (px(&out, k) != sample_filtered(img, t, fxs[k], fys[k])) as u32;
            }
        }
    }
    bad
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_agree_with_the_scalar_reference() {
        assert_eq!(kernel_mismatches(20_000), 0);
    }

    #[test]
    fn filters_match_the_convolution_they_stand_for_and_keep_whole_pixels() {
        let mut rnd = xorshift(7);
        let (w, h) = (19u32, 17u32);
        let data: Vec<u8> = (0..w * h * 4).map(|_| rnd() as u8).collect();
        let img = RgbaImage::new(w, h, data.clone()).expect("valid size");
        for f in [Filter::Bicubic, Filter::Lanczos3] {
            let t = filter::table(f);
            // Whole pixels are the pixels, bit for bit.
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    let i = (y as u32 * w + x as u32) as usize;
                    assert_eq!(sample_filtered(&img, t, x * 256, y * 256), img.packed[i]);
                }
            }
            // Between them: the f64 convolution with the same (normalised) kernel, edge
            // clamped, within one level (the 1/4096 weights and the 1/64 rounding).
            let taps = f.taps() as i32;
            for _ in 0..2000 {
                let (fx, fy) = ((rnd() % ((w as u64 - 1) * 256)) as i32, (rnd() % ((h as u64 - 1) * 256)) as i32);
                let got = sample_filtered(&img, t, fx, fy).to_le_bytes();
                let k = |d: f64| -> f64 {
                    let x = d.abs();
                    match f {
                        Filter::Bicubic => if x < 1.0 { (1.5 * x - 2.5) * x * x + 1.0 } else if x < 2.0 { ((-0.5 * x + 2.5) * x - 4.0) * x + 2.0 } else { 0.0 },
                        _ => {
                            let s = |v: f64| if v.abs() < 1e-12 { 1.0 } else { (std::f64::consts::PI * v).sin() / (std::f64::consts::PI * v) };
                            if x < 3.0 { s(x) * s(x / 3.0) } else { 0.0 }
                        }
                    }
                };
                let (tx, ty) = ((fx & 255) as f64 / 256.0, (fy & 255) as f64 / 256.0);
                let first = 1 - taps / 2;
                let wx: Vec<f64> = (0..taps).map(|i| k(tx - (first + i) as f64)).collect();
                let wy: Vec<f64> = (0..taps).map(|j| k(ty - (first + j) as f64)).collect();
                let (sx, sy): (f64, f64) = (wx.iter().sum(), wy.iter().sum());
                for c in 0..4 {
                    let mut v = 0.0;
                    for j in 0..taps {
                        for i in 0..taps {
                            let xx = ((fx >> 8) + first + i).clamp(0, w as i32 - 1) as u32;
                            let yy = ((fy >> 8) + first + j).clamp(0, h as i32 - 1) as u32;
                            v += data[((yy * w + xx) * 4) as usize + c] as f64 * wx[i as usize] / sx * wy[j as usize] / sy;
                        }
                    }
                    let want = v.round().clamp(0.0, 255.0);
                    assert!((got[c] as f64 - want).abs() <= 1.0, "{f:?} channel {c} at ({fx}, {fy}): {} vs {want}", got[c]);
                }
            }
        }
    }

    #[test]
    fn blend_is_exact_rounding_of_the_weighted_sum() {
        let (p00, p10, p01, p11) = (0x10_20_30_40u32, 0xff_00_80_01, 0x00_ff_7f_fe, 0x80_80_80_80);
        for (ax, ay) in [(0u32, 0u32), (1, 255), (128, 128), (255, 3), (77, 190)] {
            let got = blend(p00, p10, p01, p11, ax, ay).to_le_bytes();
            for c in 0..4 {
                let ch = |p: u32| (p.to_le_bytes()[c]) as u32;
                let sum = ch(p00) * (256 - ax) * (256 - ay) + ch(p10) * ax * (256 - ay) + ch(p01) * (256 - ax) * ay + ch(p11) * ax * ay;
                assert_eq!(got[c] as u32, (sum + 32768) >> 16, "channel {c} at ({ax}, {ay})");
            }
        }
    }
}
