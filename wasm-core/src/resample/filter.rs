//! Sharper resampling than bilinear: bicubic (Keys, a = −0.5, i.e. Catmull-Rom: 4×4 taps)
//! and Lanczos-3 (6×6 taps), separable, in integer arithmetic that the SIMD path repeats
//! exactly.
//!
//! Positions are on the same 1/256 px grid as the bilinear path, so a map that is the
//! identity up to float noise still reproduces its input bit for bit: at fraction 0 both
//! kernels weigh the centre tap 1 and every other 0. Weights are in 1/4096 (each table row
//! sums to exactly 4096). A row's horizontal sum `Σ p·w` (at most about 1.4·10⁶) is rounded
//! to 1/64 of a level, `(h + 32) >> 6`; the vertical sum of those, `Σ h'·w` (at most about
//! 1.2·10⁸, an i32), is rounded to a level, `(v + 2¹⁷) >> 18`, and clamped to 0…255 (the
//! kernels' negative lobes can overshoot an edge).
//!
//! Off the interior (taps outside the photo) each tap's index is clamped to the edge.

use crate::image::RgbaImage;
use std::sync::OnceLock;

/// How a source position between pixel centres becomes a colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Filter {
    /// 2×2 taps: the fastest, and the softest (a moved face loses 30–50 % of its detail).
    Bilinear,
    /// 4×4 taps, Catmull-Rom: sharp, with little ringing. The default.
    #[default]
    Bicubic,
    /// 6×6 taps, windowed sinc: the sharpest, a little ringing at hard edges.
    Lanczos3,
}

impl Filter {
    pub const ALL: [Filter; 3] = [Filter::Bilinear, Filter::Bicubic, Filter::Lanczos3];

    /// The name in recipes and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Filter::Bilinear => "bilinear",
            Filter::Bicubic => "bicubic",
            Filter::Lanczos3 => "lanczos3",
        }
    }

    pub fn parse(s: &str) -> Option<Filter> {
        Filter::ALL.into_iter().find(|f| f.name() == s)
    }

    /// The name shown to people.
    pub fn label(self) -> &'static str {
        match self {
            Filter::Bilinear => "Bilinear (soft)",
            Filter::Bicubic => "Bicubic (sharp)",
            Filter::Lanczos3 => "Lanczos-3 (sharpest)",
        }
    }

    /// One line on what it does.
    pub fn description(self) -> &'static str {
        match self {
            Filter::Bilinear => "Blends the 4 nearest pixels: fastest, but a moving face loses detail.",
            Filter::Bicubic => "Blends 16 pixels with a sharpening curve: keeps most detail of a moving face.",
            Filter::Lanczos3 => "Blends 36 pixels: the most detail, slower, a faint halo at hard edges.",
        }
    }

    /// Taps per axis.
    /// The taps around a position's pixel, per axis: how many before it (left, above) and
    /// after it (right, below). Bilinear (0, 1), bicubic (1, 2), Lanczos-3 (2, 3).
    pub fn reach(self) -> (usize, usize) {
        tap_reach(self.taps())
    }

    pub fn taps(self) -> usize {
        match self {
            Filter::Bilinear => 2,
            Filter::Bicubic => 4,
            Filter::Lanczos3 => 6,
        }
    }
}

/// A kernel's weights for each of the 256 fractions, for taps at offsets
/// `1 − taps/2 … taps/2` from the pixel at or left of the position.
pub(super) struct Table {
    pub taps: usize,
    /// `w[f][k]`: the weight of tap k at fraction f/256, in 1/4096.
    pub w: Vec<[i16; 6]>,
    #[cfg_attr(not(all(target_arch = "wasm32", target_feature = "simd128")), allow(dead_code))]
    /// The same weights as the SIMD dot products want them: pairs (k, k+1) repeated over
    /// the four channels, `[w0, w1, w0, w1, …]`, `[w2, w3, …]`, `[w4, w5, …]`.
    pub pairs: Vec<[[i16; 8]; 3]>,
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        let p = std::f64::consts::PI * x;
        p.sin() / p
    }
}

fn kernel(f: Filter, x: f64) -> f64 {
    let x = x.abs();
    match f {
        Filter::Bilinear => (1.0 - x).max(0.0),
        Filter::Bicubic => {
            const A: f64 = -0.5;
            if x < 1.0 {
                ((A + 2.0) * x - (A + 3.0)) * x * x + 1.0
            } else if x < 2.0 {
                ((A * x - 5.0 * A) * x + 8.0 * A) * x - 4.0 * A
            } else {
                0.0
            }
        }
        Filter::Lanczos3 => {
            if x < 3.0 {
                sinc(x) * sinc(x / 3.0)
            } else {
                0.0
            }
        }
    }
}

fn build(f: Filter) -> Table {
    let taps = f.taps();
    let first = 1 - (taps as i32) / 2;
    let mut w = Vec::with_capacity(256);
    let mut pairs = Vec::with_capacity(256);
    for frac in 0..256 {
        let t = frac as f64 / 256.0;
        let raw: Vec<f64> = (0..taps).map(|k| kernel(f, t - (first + k as i32) as f64)).collect();
        let sum: f64 = raw.iter().sum();
        let mut q = [0i16; 6];
        for (k, r) in raw.iter().enumerate() {
            q[k] = (r / sum * 4096.0).round() as i16;
        }
        // Exactly 4096: the rounding's remainder goes to the largest tap.
        let err = 4096 - q.iter().map(|&v| v as i32).sum::<i32>();
        let big = (0..taps).max_by(|&a, &b| raw[a].abs().total_cmp(&raw[b].abs())).unwrap_or(0);
        q[big] += err as i16;
        w.push(q);
        let mut p = [[0i16; 8]; 3];
        for (j, pair) in p.iter_mut().enumerate() {
            for c in 0..4 {
                pair[2 * c] = q[2 * j];
                pair[2 * c + 1] = q[2 * j + 1];
            }
        }
        pairs.push(p);
    }
    Table { taps, w, pairs }
}

/// The weight table of `f` (bicubic or Lanczos-3), built once.
pub(super) fn table(f: Filter) -> &'static Table {
    static CUBIC: OnceLock<Table> = OnceLock::new();
    static LANCZOS: OnceLock<Table> = OnceLock::new();
    match f {
        Filter::Lanczos3 => LANCZOS.get_or_init(|| build(Filter::Lanczos3)),
        _ => CUBIC.get_or_init(|| build(Filter::Bicubic)),
    }
}

/// The scalar reference: `img` at fixed-point `(fx, fy)` (1/256 px), the position clamped
/// to the photo as the bilinear path does, each tap's index clamped to the edge.
pub fn sample_filtered(img: &RgbaImage, t: &Table, fx: i32, fy: i32) -> u32 {
    let (w, h) = (img.width as i32, img.height as i32);
    let fx = fx.clamp(0, (w - 1) * 256);
    let fy = fy.clamp(0, (h - 1) * 256);
    let first = 1 - (t.taps as i32) / 2;
    let (x0, y0) = ((fx >> 8) + first, (fy >> 8) + first);
    let (wx, wy) = (&t.w[(fx & 255) as usize], &t.w[(fy & 255) as usize]);
    let mut acc = [0i32; 4];
    for j in 0..t.taps {
        let row = (y0 + j as i32).clamp(0, h - 1) as usize * w as usize;
        let mut hsum = [0i32; 4];
        for k in 0..t.taps {
            let p = img.packed[row + (x0 + k as i32).clamp(0, w - 1) as usize];
            for (c, s) in hsum.iter_mut().enumerate() {
                *s += ((p >> (8 * c)) & 255) as i32 * wx[k] as i32;
            }
        }
        for c in 0..4 {
            acc[c] += ((hsum[c] + 32) >> 6) * wy[j] as i32;
        }
    }
    pack(acc)
}

/// The vertical sums (in 1/2¹⁸ of a level) rounded to levels, clamped to 0…255, packed.
#[inline(always)]
fn pack(acc: [i32; 4]) -> u32 {
    let mut out = 0u32;
    for (c, a) in acc.iter().enumerate() {
        out |= (((a + (1 << 17)) >> 18).clamp(0, 255) as u32) << (8 * c);
    }
    out
}

/// [`Filter::reach`] of a filter with `taps` taps per axis.
#[inline(always)]
const fn tap_reach(taps: usize) -> (usize, usize) {
    (taps / 2 - 1, taps / 2)
}

/// Whether every tap of `(fx, fy)` lies inside the photo (the unchecked path).
#[inline(always)]
pub(super) fn interior(img: &RgbaImage, t: &Table, fx: i32, fy: i32) -> bool {
    let (before, after) = tap_reach(t.taps);
    let (before, after) = (before as i32, after as i32);
    let (x, y) = (fx >> 8, fy >> 8);
    fx >= 0 && fy >= 0 && x >= before && y >= before && x + after < img.width as i32 && y + after < img.height as i32
}

/// [`sample_filtered`] for a position whose taps are all inside: no clamping, SIMD in wasm.
#[inline(always)]
pub(super) fn sample_filtered_interior(img: &RgbaImage, t: &Table, fx: i32, fy: i32) -> u32 {
    debug_assert!(interior(img, t, fx, fy));
    let stride = img.width as usize;
    let first = (t.taps / 2 - 1) as usize;
    let i = ((fy >> 8) as usize - first) * stride + (fx >> 8) as usize - first;
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        let (px, ax, ay) = (img.packed.as_ptr(), (fx & 255) as usize, (fy & 255) as usize);
        // SAFETY: all taps² pixels from `i` (rows of `stride`) are inside the photo.
        unsafe {
            if t.taps == 4 {
                super::simd::filtered_at::<4>(px, i, stride, t, ax, ay)
            } else {
                super::simd::filtered_at::<6>(px, i, stride, t, ax, ay)
            }
        }
    }
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    {
        let (wx, wy) = (&t.w[(fx & 255) as usize], &t.w[(fy & 255) as usize]);
        let px = &img.packed;
        let mut acc = [0i32; 4];
        for j in 0..t.taps {
            let row = &px[i + j * stride..i + j * stride + t.taps];
            let mut hsum = [0i32; 4];
            for (k, &p) in row.iter().enumerate() {
                let wk = wx[k] as i32;
                hsum[0] += (p & 255) as i32 * wk;
                hsum[1] += ((p >> 8) & 255) as i32 * wk;
                hsum[2] += ((p >> 16) & 255) as i32 * wk;
                hsum[3] += (p >> 24) as i32 * wk;
            }
            let wj = wy[j] as i32;
            for c in 0..4 {
                acc[c] += ((hsum[c] + 32) >> 6) * wj;
            }
        }
        pack(acc)
    }
}

/// One pixel by `t`, the unchecked way where it can.
#[inline(always)]
pub(super) fn sample_any_filtered(img: &RgbaImage, t: &Table, fx: i32, fy: i32) -> u32 {
    if interior(img, t, fx, fy) {
        sample_filtered_interior(img, t, fx, fy)
    } else {
        sample_filtered(img, t, fx, fy)
    }
}
