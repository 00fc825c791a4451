//! The fast paths: one pixel without checks (`sample_interior`), linear spans (edge-clamped
//! pixels peeled off both ends; a run that steps one source pixel per pixel at constant
//! fractions goes through the constant-weight pass, whole pixels as a copy), rows at
//! per-pixel positions (`sample_row`, for RBF and the dense maps), and whole frames through
//! a dense map. Each gives the same pixels as `scalar::sample_fixed`.

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
use super::scalar::blend;
use super::scalar::sample_fixed;
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use super::simd;
use super::filter::{self, Filter};
use crate::image::RgbaImage;


/// Sample at fixed-point `(fx, fy)` (1/256 px) known to lie in `[0, (w−1)·256) × [0, (h−1)·256)`,
/// so all four neighbours exist: no clamping and no bounds checks. Same result as `sample_fixed`.
#[inline(always)]
pub(super) fn sample_interior(img: &RgbaImage, fx: i32, fy: i32) -> u32 {
    let stride = img.width as usize;
    let i = (fy >> 8) as usize * stride + (fx >> 8) as usize;
    let (ax, ay) = ((fx & 255) as u32, (fy & 255) as u32);
    debug_assert!(i + stride + 1 < img.packed.len());
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        // SAFETY: the caller guarantees x0 ≤ w − 2 and y0 ≤ h − 2, so i + stride + 1 < w·h.
        unsafe { simd::blend_at(img.packed.as_ptr(), i, stride, ax, ay) }
    }
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    {
        // SAFETY: as above.
        let (p00, p10, p01, p11) = unsafe {
            let px = img.packed.as_ptr();
            (*px.add(i), *px.add(i + 1), *px.add(i + stride), *px.add(i + stride + 1))
        };
        blend(p00, p10, p01, p11, ax, ay)
    }
}

/// Whether `(fx, fy)` can take the unchecked path of [`sample_any`].
#[inline(always)]
fn interior(img: &RgbaImage, fx: i32, fy: i32) -> bool {
    ((fx as u32) < (img.width - 1) * 256) & ((fy as u32) < (img.height - 1) * 256)
}

/// `sample_fixed`, taking the unchecked path when all four neighbours are inside.
#[inline(always)]
pub fn sample_any(img: &RgbaImage, fx: i32, fy: i32) -> u32 {
    if interior(img, fx, fy) {
        sample_interior(img, fx, fy)
    } else {
        sample_fixed(img, fx, fy)
    }
}

/// A span position (1/2²⁴ px) rounded to the resampler's 1/256 px grid, saturated to i32.
#[inline(always)]
pub(super) fn span_fixed(v: i64) -> i32 {
    ((v + 32768) >> 16).clamp(i32::MIN as i64, i32::MAX as i64) as i32
}

/// How many steps `k = 0, 1, …` keep `(a + k·e) >> 16` where it starts.
#[inline(always)]
fn run_len(a: i64, e: i64) -> usize {
    let r = a & 0xffff;
    match e {
        0 => usize::MAX,
        e if e > 0 => ((0xffff - r) / e + 1) as usize,
        e => (r / -e + 1) as usize,
    }
}

/// `n` pixels at `(fx + 256 k, fy)` (1/256 px, all interior): one source pixel per pixel at
/// constant fractions. Whole pixels are a copy; otherwise a constant-weight pass.
#[inline(always)]
fn translate(img: &RgbaImage, dst: *mut u32, n: usize, fx: i32, fy: i32) {
    let (w, i) = (img.width as usize, (fy >> 8) as usize * img.width as usize + (fx >> 8) as usize);
    let (ax, ay) = ((fx & 255) as u32, (fy & 255) as u32);
    debug_assert!(i + n + w <= img.packed.len());
    if ax == 0 && ay == 0 {
        // SAFETY: the blocks i..i+n are inside, so are their top-left pixels; `dst` has room for n.
        unsafe { core::ptr::copy_nonoverlapping(img.packed.as_ptr().add(i), dst, n) };
        return;
    }
    // SAFETY: every block i + k (k < n) is inside; shift4 checks its reads against the length.
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    let mut k = unsafe { simd::shift4(img.packed.as_ptr(), img.packed.len(), w, dst, n, i, ax, ay) };
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    let mut k = 0;
    while k < n {
        // SAFETY: k < n; the caller's `dst` has room for n pixels.
        unsafe { dst.add(k).write_unaligned(sample_interior(img, fx + 256 * k as i32, fy).to_le()) };
        k += 1;
    }
}

/// Resample a row span whose source positions step linearly: output pixel k samples
/// `((ax + k·dx), (ay + k·dy))` in 1/2²⁴ px (the 1/256 grid with 16 more fraction bits,
/// rounded to it per pixel). No per-pixel matrix work and no float-to-int conversion.
pub fn sample_span(img: &RgbaImage, out: &mut [u8], ax: i64, ay: i64, dx: i64, dy: i64, f: Filter) {
    let n = out.len() / 4;
    if f != Filter::Bilinear {
        let t = filter::table(f);
        let dst = out.as_mut_ptr() as *mut u32;
        let plain = ax.unsigned_abs() < 1 << 60 && ay.unsigned_abs() < 1 << 60 && dx.unsigned_abs() <= 1 << 48 && dy.unsigned_abs() <= 1 << 48 && n < 1 << 14;
        // Positions step monotonically along a span and "all taps inside" bounds each
        // coordinate on both sides, so a span whose ends have all their taps inside has
        // them everywhere: the unchecked path (most spans of a triangle that meets the
        // photo's edge are nowhere near it).
        if plain && n > 0 {
            let last = n as i64 - 1;
            let ends = [(span_fixed(ax), span_fixed(ay)), (span_fixed(ax + dx * last), span_fixed(ay + dy * last))];
            if ends.iter().all(|&(fx, fy)| filter::interior(img, t, fx, fy)) {
                return sample_span_inside(img, out, ax, ay, dx, dy, f);
            }
        }
        let (mut px, mut py) = (ax, ay);
        for k in 0..n {
            let (fx, fy) = if plain {
                (span_fixed(px), span_fixed(py))
            } else {
                let kk = k as i64;
                (span_fixed(ax.saturating_add(dx.saturating_mul(kk))), span_fixed(ay.saturating_add(dy.saturating_mul(kk))))
            };
            // SAFETY: k < n = out.len() / 4; unaligned store into `out`.
            unsafe { dst.add(k).write_unaligned(filter::sample_any_filtered(img, t, fx, fy).to_le()) };
            px = px.wrapping_add(dx);
            py = py.wrapping_add(dy);
        }
        return;
    }
    // Saturating arithmetic costs a 128-bit multiply in wasm, needed only for absurd maps:
    // with |a| < 2⁶⁰, |d| ≤ 2⁴⁸ (16 million px per pixel) and k < 2¹⁴, a + k·d fits in i64.
    let plain = ax.unsigned_abs() < 1 << 60 && ay.unsigned_abs() < 1 << 60 && dx.unsigned_abs() <= 1 << 48 && dy.unsigned_abs() <= 1 << 48 && n < 1 << 14;
    let at = |k: usize| {
        let k = k as i64;
        if plain {
            (span_fixed(ax + dx * k), span_fixed(ay + dy * k))
        } else {
            (span_fixed(ax.saturating_add(dx.saturating_mul(k))), span_fixed(ay.saturating_add(dy.saturating_mul(k))))
        }
    };
    let inside = |k: usize| {
        let (fx, fy) = at(k);
        interior(img, fx, fy)
    };
    // The pixels whose whole 2×2 block is inside form one run (rounded positions are
    // monotone in k and the interior is a box): peel the edge-clamped ones off both ends,
    // usually none or one where a span meets the image border.
    let mut lo = 0;
    while lo < n && !inside(lo) {
        lo += 1;
    }
    let mut hi = n;
    while hi > lo && !inside(hi - 1) {
        hi -= 1;
    }
    let dst = out.as_mut_ptr() as *mut u32;
    for k in (0..lo).chain(hi..n) {
        let (fx, fy) = at(k);
        // SAFETY: k < n = out.len() / 4; unaligned store into `out`.
        unsafe { dst.add(k).write_unaligned(sample_fixed(img, fx, fy).to_le()) };
    }
    if lo == hi {
        return;
    }
    // The run: every position interior, so no per-pixel checks. Exact here (interior
    // positions are far from overflow); the rounding half is added once.
    // SAFETY: `dst + lo` has room for hi − lo pixels, every one of them interior.
    unsafe { interior_run(img, dst.add(lo), hi - lo, ax + dx * lo as i64 + 32768, ay + dy * lo as i64 + 32768, dx, dy) };
}

/// `n` pixels at positions `p + k·d` (1/2²⁴ px, the rounding half already added), every one
/// interior: close to a translation (within 1/4096 px per pixel of one pixel right, nothing
/// down), the rounded position moves exactly one pixel per pixel at constant fractions for
/// stretches of 16 pixels or more, and those go through the constant-weight pass; otherwise
/// the SIMD span loop.
///
/// Safety: `dst` has room for `n` pixels and every position's 2×2 block is inside `img`.
#[inline(always)]
unsafe fn interior_run(img: &RgbaImage, dst: *mut u32, n: usize, mut px: i64, mut py: i64, dx: i64, dy: i64) {
    let mut k = 0;
    let ex = dx - (1 << 24);
    if ex.unsigned_abs() < 1 << 12 && dy.unsigned_abs() < 1 << 12 {
        while k < n {
            let l = run_len(px, ex).min(run_len(py, dy)).min(n - k);
            // SAFETY: k + l ≤ n: `dst + k` has room for l pixels.
            translate(img, unsafe { dst.add(k) }, l, (px >> 16) as i32, (py >> 16) as i32);
            px += dx * l as i64;
            py += dy * l as i64;
            k += l;
        }
        return;
    }
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        // SAFETY: every position is interior, so each block is inside the image; span4
        // writes n pixels from `dst`.
        k = unsafe { simd::span4(img.packed.as_ptr(), img.width as usize, dst, n, px, py, dx, dy) };
    }
    while k < n {
        let (fx, fy) = ((px >> 16) as i32, (py >> 16) as i32);
        // SAFETY: k < n; unaligned store into `dst`.
        unsafe { dst.add(k).write_unaligned(sample_interior(img, fx, fy).to_le()) };
        // Wrapping: past a one-pixel run an absurd step may leave i64 (never used).
        px = px.wrapping_add(dx);
        py = py.wrapping_add(dy);
        k += 1;
    }
}

/// `sample_span` for a span whose every position the caller knows to be interior (all its
/// taps for filter `f` inside the image: a triangle whose source lies well inside), so no
/// position is checked or clamped: the same pixels, without the per-span checks that cost
/// most of a small triangle's span.
pub fn sample_span_inside(img: &RgbaImage, out: &mut [u8], ax: i64, ay: i64, dx: i64, dy: i64, f: Filter) {
    let n = out.len() / 4;
    if n == 0 {
        return;
    }
    if f != Filter::Bilinear {
        // Every pixel's taps inside (the caller's promise, for this filter): no clamping,
        // no checks, the same pixels as `sample_span`.
        let t = filter::table(f);
        let dst = out.as_mut_ptr() as *mut u32;
        let (mut px, mut py) = (ax + 32768, ay + 32768);
        for k in 0..n {
            let (fx, fy) = ((px >> 16) as i32, (py >> 16) as i32);
            debug_assert!(filter::interior(img, t, fx, fy));
            // SAFETY: k < n = out.len() / 4; unaligned store into `out`.
            unsafe { dst.add(k).write_unaligned(filter::sample_filtered_interior(img, t, fx, fy).to_le()) };
            px += dx;
            py += dy;
        }
        return;
    }
    debug_assert!({
        let last = (span_fixed(ax + dx * (n as i64 - 1)), span_fixed(ay + dy * (n as i64 - 1)));
        interior(img, span_fixed(ax), span_fixed(ay)) && interior(img, last.0, last.1)
    });
    // SAFETY: `out` holds n pixels; every position is interior (the caller's promise).
    unsafe { interior_run(img, out.as_mut_ptr() as *mut u32, n, ax + 32768, ay + 32768, dx, dy) };
}

/// Resample the row of pixels (`x0`…, `y`) of `out` (RGBA, holding the photo's pixels)
/// from per-pixel source positions `fxs[i]`, `fys[i]` (1/256 px), edge-clamped: the same
/// pixels as [`sample_any`] one by one, four at a time where their blocks are inside.
/// Pixels whose position is their own keep the photo's value already there.
pub fn sample_row(img: &RgbaImage, out: &mut [u8], fxs: &[i32], fys: &[i32], x0: u32, y: u32, f: Filter) {
    let n = (out.len() / 4).min(fxs.len()).min(fys.len());
    let dst = out.as_mut_ptr() as *mut u32;
    let own = |i: usize| (((x0 as usize + i) << 8) as i32, (y << 8) as i32);
    if f != Filter::Bilinear {
        let t = filter::table(f);
        let (fxs, fys) = (&fxs[..n], &fys[..n]);
        // A row whose positions all have their taps inside (checked at its extremes: the
        // test bounds each coordinate) skips the per-pixel checks.
        let extreme = |v: &[i32]| v.iter().fold((i32::MAX, i32::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        let ((x_lo, x_hi), (y_lo, y_hi)) = (extreme(fxs), extreme(fys));
        // Every pixel not at its own position, through `sample` (one loop per sampler).
        let each = |sample: fn(&RgbaImage, &filter::Table, i32, i32) -> u32| {
            for i in 0..n {
                if (fxs[i], fys[i]) != own(i) {
                    // SAFETY: i < n ≤ out.len() / 4; unaligned store into `out`.
                    unsafe { dst.add(i).write_unaligned(sample(img, t, fxs[i], fys[i]).to_le()) };
                }
            }
        };
        if n > 0 && filter::interior(img, t, x_lo, y_lo) && filter::interior(img, t, x_hi, y_hi) {
            each(filter::sample_filtered_interior);
        } else {
            each(filter::sample_any_filtered);
        }
        return;
    }
    let mut i = 0;
    while i < n {
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        {
            // SAFETY: gather4 writes only groups whose four blocks are all inside the
            // image, and at most n pixels of `out` (groups of 4 within n).
            let (ox, oy) = own(i);
            i += unsafe { simd::gather4(img.packed.as_ptr(), img.width, img.height, dst.add(i), &fxs[i..n], &fys[i..n], ox, oy) };
            if i >= n {
                break;
            }
        }
        // One pixel the checked way (a group with an edge-clamped block, or the tail).
        if (fxs[i], fys[i]) != own(i) {
            // SAFETY: i < n ≤ out.len() / 4; unaligned store into `out`.
            unsafe { dst.add(i).write_unaligned(sample_any(img, fxs[i], fys[i]).to_le()) };
        }
        i += 1;
    }
}

/// Float position → the resampler's 1/256 px grid. `+ 0.5` then truncate rounds to
/// nearest for everything that survives the clamp (negatives clamp to 0 either way),
/// without the libm call `f32::round` costs; NaN becomes 0 (`as` saturates).
#[inline(always)]
pub fn to_fixed(v: f32) -> i32 {
    (v * 256.0 + 0.5) as i32
}

/// Sample `img` at `(sx, sy)` (pixel centres at integer coordinates) with filter `f`,
/// edge-clamped.
#[inline(always)]
pub fn sample(img: &RgbaImage, sx: f32, sy: f32, f: Filter) -> [u8; 4] {
    let (fx, fy) = (to_fixed(sx), to_fixed(sy));
    match f {
        Filter::Bilinear => sample_fixed(img, fx, fy),
        _ => filter::sample_filtered(img, filter::table(f), fx, fy),
    }
    .to_le_bytes()
}

/// Resample a whole frame through a dense backward map: `map[2*i], map[2*i+1]` is the
/// source position of output pixel `i`.
pub fn resample_map(src: &RgbaImage, map: &[f64], out: &mut [u8], f: Filter) {
    let (w, h) = (src.width as usize, src.height as usize);
    debug_assert_eq!(map.len(), 2 * w * h);
    debug_assert_eq!(out.len(), 4 * w * h);
    let (mut fxs, mut fys) = (vec![0i32; w], vec![0i32; w]);
    for y in 0..h {
        for (x, m) in map[2 * y * w..2 * (y + 1) * w].chunks_exact(2).enumerate() {
            (fxs[x], fys[x]) = (to_fixed(m[0] as f32), to_fixed(m[1] as f32));
        }
        // The photo's row first: pixels that map to themselves keep it (as `sample` gives).
        let row = &mut out[4 * y * w..4 * (y + 1) * w];
        row.copy_from_slice(&src.data()[4 * y * w..4 * (y + 1) * w]);
        sample_row(src, row, &fxs, &fys, 0, y as u32, f);
    }
}
