//! Bilinear resampling of RGBA8 with edge clamping, in 8-bit fixed point.
//!
//! Source positions are rounded to 1/256 px before sampling. That makes a map that is
//! the identity up to float noise reproduce its input bit for bit, and keeps every
//! weight an integer so rounding is the same natively and in wasm.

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
fn blend(p00: u32, p10: u32, p01: u32, p11: u32, ax: u32, ay: u32) -> u32 {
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

/// Sample at fixed-point `(fx, fy)` (1/256 px) known to lie in `[0, (w−1)·256) × [0, (h−1)·256)`,
/// so all four neighbours exist: no clamping and no bounds checks. Same result as `sample_fixed`.
#[inline(always)]
fn sample_interior(img: &RgbaImage, fx: i32, fy: i32) -> u32 {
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

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd {
    use core::arch::wasm32::*;

    /// `blend` of the 2×2 block at `px[i]`: [`span_px`] with this pixel's weights, its
    /// channel lanes narrowed to one packed pixel.
    #[inline(always)]
    pub unsafe fn blend_at(px: *const u32, i: usize, stride: usize, ax: u32, ay: u32) -> u32 {
        let (wx, wy) = (u32x4_splat((256 - ax) | (ax << 16)), u32x4_splat((256 - ay) | (ay << 16)));
        let r = span_px::<0>(px, i, stride, wx, wy);
        // Byte 2 of each channel's lane.
        i32x4_extract_lane::<0>(i8x16_shuffle::<2, 6, 10, 14, 2, 6, 10, 14, 2, 6, 10, 14, 2, 6, 10, 14>(r, r)) as u32
    }

    /// One block, for single pixels: lane `J` of the packed weights. The block's two
    /// rows load widened to 16-bit lanes and interleave so each channel's top and bottom
    /// values pair up; the vertical pass is a `dot_i16x8` per column (≤ 255·256 each). Both
    /// columns' sums then share one 32-bit lane as 16-bit halves, biased by −32768 so they
    /// fit signed lanes, and the horizontal pass is one more `dot_i16x8`; the bias is a
    /// constant (`32768 · 256`, the weights sum to 256) added back with the rounding.
    #[inline(always)]
    unsafe fn span_px<const J: usize>(px: *const u32, i: usize, stride: usize, wx: v128, wy: v128) -> v128 {
        let t = u16x8_load_extend_u8x8(px.add(i) as *const u8);
        let b = u16x8_load_extend_u8x8(px.add(i + stride) as *const u8);
        let wy = i32x4_shuffle::<J, J, J, J>(wy, wy);
        let s0 = i32x4_dot_i16x8(i16x8_shuffle::<0, 8, 1, 9, 2, 10, 3, 11>(t, b), wy);
        let s1 = i32x4_dot_i16x8(i16x8_shuffle::<4, 12, 5, 13, 6, 14, 7, 15>(t, b), wy);
        let pair = v128_xor(v128_or(s0, i32x4_shl(s1, 16)), u32x4_splat(0x8000_8000));
        let h = i32x4_dot_i16x8(pair, i32x4_shuffle::<J, J, J, J>(wx, wx));
        i32x4_add(h, u32x4_splat(0x80_0000 + 0x8000))
    }

    /// f | f << 16 per lane, f = the lane's low 8 bits: a vertical lerp weight in every
    /// 16-bit lane of the pixel's splat.
    #[inline(always)]
    fn lerp_weights(f: v128) -> v128 {
        let f = v128_and(f, u32x4_splat(255));
        v128_or(f, i32x4_shl(f, 16))
    }

    /// (256 − f) | f << 16 per lane, f = the lane's low 8 bits: the dot weights of a pair.
    /// (Written with a 16-bit subtraction: as 32-bit arithmetic LLVM turns it into a slower
    /// multiply.)
    #[inline(always)]
    fn weights(f: v128) -> v128 {
        let f = v128_and(f, u32x4_splat(255));
        v128_or(i32x4_shl(f, 16), i16x8_sub(u32x4_splat(256), f))
    }

    /// Four pixels: the blocks at pixel indices `at`, with the pixels' weights as lanes (`wx`
    /// from [`weights`], `wy` from [`lerp_weights`]). Returns their 16 bytes.
    ///
    /// Each block's vertical pass is a lerp in 16-bit lanes over both its columns,
    /// `(t << 8) + (b − t)·wy`: the result is at most 255·256, so wrapping arithmetic is exact
    /// and one multiply does the pixel. The rounding half and a −32768 bias (to fit signed
    /// lanes) are folded in; the horizontal weights sum to 256, so after the horizontal
    /// `dot_i16x8` they stand as the constant `32768 − 2²³`: byte 2 of each lane is the
    /// channel minus 128. Two pixels' columns are regrouped (left columns, right columns,
    /// then interleaved) so each channel's pair sits side by side for that dot product.
    /// Same integers as [`blend`].
    #[inline(always)]
    unsafe fn blocks(px: *const u32, stride: usize, at: [usize; 4], wx: v128, wy: v128) -> v128 {
        let load = |j: usize| u16x8_load_extend_u8x8(px.add(j) as *const u8);
        let column_pair = |a: usize, w: v128| lerp(load(a), load(a + stride), w);
        let v0 = column_pair(at[0], i32x4_shuffle::<0, 0, 0, 0>(wy, wy));
        let v1 = column_pair(at[1], i32x4_shuffle::<1, 1, 1, 1>(wy, wy));
        let v2 = column_pair(at[2], i32x4_shuffle::<2, 2, 2, 2>(wy, wy));
        let v3 = column_pair(at[3], i32x4_shuffle::<3, 3, 3, 3>(wy, wy));
        // Left columns of pixels 0 and 1, right columns; then per pixel its channel pairs.
        let x01 = i64x2_shuffle::<0, 2>(v0, v1);
        let y01 = i64x2_shuffle::<1, 3>(v0, v1);
        let x23 = i64x2_shuffle::<0, 2>(v2, v3);
        let y23 = i64x2_shuffle::<1, 3>(v2, v3);
        let h0 = i32x4_dot_i16x8(i16x8_shuffle::<0, 8, 1, 9, 2, 10, 3, 11>(x01, y01), i32x4_shuffle::<0, 0, 0, 0>(wx, wx));
        let h1 = i32x4_dot_i16x8(i16x8_shuffle::<4, 12, 5, 13, 6, 14, 7, 15>(x01, y01), i32x4_shuffle::<1, 1, 1, 1>(wx, wx));
        let h2 = i32x4_dot_i16x8(i16x8_shuffle::<0, 8, 1, 9, 2, 10, 3, 11>(x23, y23), i32x4_shuffle::<2, 2, 2, 2>(wx, wx));
        let h3 = i32x4_dot_i16x8(i16x8_shuffle::<4, 12, 5, 13, 6, 14, 7, 15>(x23, y23), i32x4_shuffle::<3, 3, 3, 3>(wx, wx));
        unbias_bytes(h0, h1, h2, h3)
    }

    /// The vertical pass of two columns' channels (16-bit lanes `t` over `b`, weight `w` in
    /// every lane), biased as described at [`blocks`].
    #[inline(always)]
    fn lerp(t: v128, b: v128, w: v128) -> v128 {
        i16x8_add(v128_xor(i16x8_shl(t, 8), u16x8_splat(0x8080)), i16x8_mul(i16x8_sub(b, t), w))
    }

    /// The 16 result bytes of four pixels' lanes whose byte 2 is the channel minus 128:
    /// the lanes' high halves, their low bytes, the top bit flipped.
    #[inline(always)]
    fn unbias_bytes(h0: v128, h1: v128, h2: v128, h3: v128) -> v128 {
        let lo = i16x8_shuffle::<1, 3, 5, 7, 9, 11, 13, 15>(h0, h1);
        let hi = i16x8_shuffle::<1, 3, 5, 7, 9, 11, 13, 15>(h2, h3);
        let bytes = i8x16_shuffle::<0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30>(lo, hi);
        v128_xor(bytes, u8x16_splat(0x80))
    }

    /// Four pixels of an interior run: positions `a + j·d` (j = 0..4, 1/2²⁴ px, rounding
    /// half added); `fx`, `fy` hold their low 32 bits as lanes (bits 16..24 are the
    /// fractions, the same as in the i64 values). Stored to `dst[0..4]`.
    #[inline(always)]
    unsafe fn group(px: *const u32, stride: usize, dst: *mut u32, ax: i64, ay: i64, dx: i64, dy: i64, fx: v128, fy: v128) {
        let (wx, wy) = (weights(u32x4_shr(fx, 16)), lerp_weights(u32x4_shr(fy, 16)));
        let (x0, y0) = (ax >> 24, ay >> 24);
        // Integer parts move monotonically, one way, so when the last block is three
        // columns on in the same row, the four blocks are neighbours: one address.
        if ((ax + 3 * dx) >> 24) - x0 == 3 && (ay + 3 * dy) >> 24 == y0 {
            let i = y0 as usize * stride + x0 as usize;
            v128_store(dst as *mut v128, blocks(px, stride, [i, i + 1, i + 2, i + 3], wx, wy));
        } else {
            let at = |j: i64| ((ay + j * dy) >> 24) as usize * stride + ((ax + j * dx) >> 24) as usize;
            v128_store(dst as *mut v128, blocks(px, stride, [at(0), at(1), at(2), at(3)], wx, wy));
        }
    }

    /// Pixels at arbitrary positions (1/256 px), four at a time where all four blocks are
    /// inside; a group whose four positions are the pixels' own (`own_x + j`, `own_y`, in
    /// 1/256 px) is left as it is. Returns how many pixels it covered (a multiple of 4): it
    /// stops at the first group that is not wholly inside, for the caller's checked path.
    ///
    /// Safety: `px` is a `w`×`h` image and `dst` has room for `fxs.len()` pixels; the
    /// blocks read are checked here.
    #[inline(always)]
    pub unsafe fn gather4(px: *const u32, w: u32, h: u32, dst: *mut u32, fxs: &[i32], fys: &[i32], own_x: i32, own_y: i32) -> usize {
        let stride = w as usize;
        let (xlim, ylim) = (u32x4_splat((w - 1) * 256), u32x4_splat((h - 1) * 256));
        let (mut ox, oy) = (i32x4(own_x, own_x + 256, own_x + 512, own_x + 768), i32x4_splat(own_y));
        let n = fxs.len().min(fys.len());
        let mut i = 0;
        while i + 4 <= n {
            let fx = v128_load(fxs.as_ptr().add(i) as *const v128);
            let fy = v128_load(fys.as_ptr().add(i) as *const v128);
            if !i32x4_all_true(v128_and(u32x4_lt(fx, xlim), u32x4_lt(fy, ylim))) {
                break;
            }
            if !i32x4_all_true(v128_and(i32x4_eq(fx, ox), i32x4_eq(fy, oy))) {
                let at = |j: usize| (fys[i + j] >> 8) as usize * stride + (fxs[i + j] >> 8) as usize;
                v128_store(dst.add(i) as *mut v128, blocks(px, stride, [at(0), at(1), at(2), at(3)], weights(fx), lerp_weights(fy)));
            }
            ox = i32x4_add(ox, u32x4_splat(1024));
            i += 4;
        }
        i
    }

    /// Four pixels per iteration of a run that moves exactly one source pixel per pixel at
    /// constant fractions `ax`, `ay`: output `k` is the block at `px[i + k]`. The arithmetic
    /// is that of [`blocks`], but with the weights shared the vertical pass of a column serves
    /// two pixels: the rows are read at `i + k` and one pixel on, so each column's pair sits
    /// beside its right-hand neighbour's, and no addresses or weights are computed per pixel.
    /// Returns how many pixels it wrote (a multiple of 4).
    ///
    /// Safety: `px` holds `len` pixels in rows of `stride`; every block `i + k` (k < n) is
    /// inside. Loads read up to four pixels past the last block's top-left, checked against `len`.
    #[inline(always)]
    pub unsafe fn shift4(px: *const u32, len: usize, stride: usize, dst: *mut u32, n: usize, i: usize, ax: u32, ay: u32) -> usize {
        let wy = u16x8_splat(ay as u16);
        let wx = u32x4_splat((256 - ax) | (ax << 16));
        let lerp = |t: v128, b: v128| lerp(t, b, wy);
        let group = |k: usize| {
            let at = px.add(i + k);
            let load = |j: usize| u16x8_load_extend_u8x8(at.add(j) as *const u8);
            let a01 = lerp(load(0), load(stride));
            let a23 = lerp(load(2), load(stride + 2));
            let b12 = lerp(load(1), load(stride + 1));
            let b34 = lerp(load(3), load(stride + 3));
            let h0 = i32x4_dot_i16x8(i16x8_shuffle::<0, 8, 1, 9, 2, 10, 3, 11>(a01, b12), wx);
            let h1 = i32x4_dot_i16x8(i16x8_shuffle::<4, 12, 5, 13, 6, 14, 7, 15>(a01, b12), wx);
            let h2 = i32x4_dot_i16x8(i16x8_shuffle::<0, 8, 1, 9, 2, 10, 3, 11>(a23, b34), wx);
            let h3 = i32x4_dot_i16x8(i16x8_shuffle::<4, 12, 5, 13, 6, 14, 7, 15>(a23, b34), wx);
            v128_store(dst.add(k) as *mut v128, unbias_bytes(h0, h1, h2, h3));
        };
        // Reads end at pixel i + k + stride + 5 for a group at k.
        let n = n.min(len.saturating_sub(stride + 5).saturating_sub(i) + 1);
        let mut k = 0;
        while k + 8 <= n {
            group(k);
            group(k + 4);
            k += 8;
        }
        if k + 4 <= n {
            group(k);
            k += 4;
        }
        k
    }

    /// The interior span loop, eight pixels per iteration, then four if that many are left.
    /// Positions `a + k·d` are in 1/2²⁴ px with the rounding half already added. Returns how
    /// many pixels it wrote (a multiple of 4); the caller does the rest.
    ///
    /// Safety: `px` is an image `stride` pixels wide, every position `a + k·d` (k < n) is
    /// interior (its whole 2×2 block inside), and `dst` has room for `n` pixels.
    #[inline(always)]
    pub unsafe fn span4(px: *const u32, stride: usize, dst: *mut u32, n: usize, mut ax: i64, mut ay: i64, dx: i64, dy: i64) -> usize {
        let lanes = |a: i64, d: i64| i32x4(a as i32, a.wrapping_add(d) as i32, a.wrapping_add(2 * d) as i32, a.wrapping_add(3 * d) as i32);
        let (mut fx, mut fy) = (lanes(ax, dx), lanes(ay, dy));
        let (dx4, dy4) = (i32x4_splat(dx.wrapping_mul(4) as i32), i32x4_splat(dy.wrapping_mul(4) as i32));
        let mut k = 0;
        while k + 8 <= n {
            group(px, stride, dst.add(k), ax, ay, dx, dy, fx, fy);
            let (fx2, fy2) = (i32x4_add(fx, dx4), i32x4_add(fy, dy4));
            group(px, stride, dst.add(k + 4), ax + 4 * dx, ay + 4 * dy, dx, dy, fx2, fy2);
            (fx, fy) = (i32x4_add(fx2, dx4), i32x4_add(fy2, dy4));
            (ax, ay) = (ax + 8 * dx, ay + 8 * dy);
            k += 8;
        }
        if k + 4 <= n {
            group(px, stride, dst.add(k), ax, ay, dx, dy, fx, fy);
            k += 4;
        }
        k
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
fn span_fixed(v: i64) -> i32 {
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
pub fn sample_span(img: &RgbaImage, out: &mut [u8], ax: i64, ay: i64, dx: i64, dy: i64) {
    let n = out.len() / 4;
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
    let (mut px, mut py) = (ax + dx * lo as i64 + 32768, ay + dy * lo as i64 + 32768);
    let mut k = lo;
    // Close to a translation (within 1/4096 px per pixel of one pixel right, nothing down),
    // the rounded position moves exactly one pixel per pixel at constant fractions for
    // stretches of 16 pixels or more: those go through the constant-weight pass.
    let ex = dx - (1 << 24);
    if ex.unsigned_abs() < 1 << 12 && dy.unsigned_abs() < 1 << 12 {
        while k < hi {
            let l = run_len(px, ex).min(run_len(py, dy)).min(hi - k);
            // SAFETY: k + l ≤ hi ≤ n: `dst + k` has room for l pixels.
            translate(img, unsafe { dst.add(k) }, l, (px >> 16) as i32, (py >> 16) as i32);
            px += dx * l as i64;
            py += dy * l as i64;
            k += l;
        }
        return;
    }
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        // SAFETY: every position of the run is interior, so each block is inside the
        // image; span4 writes at most hi − lo pixels from `dst + lo`.
        let done = unsafe { simd::span4(img.packed.as_ptr(), img.width as usize, dst.add(lo), hi - lo, px, py, dx, dy) };
        px += dx * done as i64;
        py += dy * done as i64;
        k += done;
    }
    while k < hi {
        let (fx, fy) = ((px >> 16) as i32, (py >> 16) as i32);
        // SAFETY: k < hi ≤ n; unaligned store into `out`.
        unsafe { dst.add(k).write_unaligned(sample_interior(img, fx, fy).to_le()) };
        // Wrapping: past a one-pixel run an absurd step may leave i64 (never used).
        px = px.wrapping_add(dx);
        py = py.wrapping_add(dy);
        k += 1;
    }
}

/// Resample the row of pixels (`x0`…, `y`) of `out` (RGBA, holding the photo's pixels)
/// from per-pixel source positions `fxs[i]`, `fys[i]` (1/256 px), edge-clamped: the same
/// pixels as [`sample_any`] one by one, four at a time where their blocks are inside.
/// Pixels whose position is their own keep the photo's value already there.
pub fn sample_row(img: &RgbaImage, out: &mut [u8], fxs: &[i32], fys: &[i32], x0: u32, y: u32) {
    let n = (out.len() / 4).min(fxs.len()).min(fys.len());
    let dst = out.as_mut_ptr() as *mut u32;
    let own = |i: usize| (((x0 as usize + i) << 8) as i32, (y << 8) as i32);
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

/// Sample `img` at `(sx, sy)` (pixel centres at integer coordinates), edge-clamped.
#[inline(always)]
pub fn sample(img: &RgbaImage, sx: f32, sy: f32) -> [u8; 4] {
    sample_fixed(img, to_fixed(sx), to_fixed(sy)).to_le_bytes()
}

/// Resample a whole frame through a dense backward map: `map[2*i], map[2*i+1]` is the
/// source position of output pixel `i`.
pub fn resample_map(src: &RgbaImage, map: &[f64], out: &mut [u8]) {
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
        row.copy_from_slice(&src.data[4 * y * w..4 * (y + 1) * w]);
        sample_row(src, row, &fxs, &fys, 0, y as u32);
    }
}

/// Which bilinear kernel this build runs: `"simd128"` or `"scalar"`.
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
        sample_span(&img, &mut out, ax, ay, dx, dy);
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
        let mut out = img.data[row.clone()].to_vec();
        sample_row(&img, &mut out, &fxs, &fys, x0, y);
        for k in 0..len {
            let want = sample_fixed(&img, fxs[k], fys[k]);
            bad += (u32::from_le_bytes([out[4 * k], out[4 * k + 1], out[4 * k + 2], out[4 * k + 3]]) != want) as u32;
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
