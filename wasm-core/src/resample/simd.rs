//! The SIMD128 kernels (wasm only): four pixels per group, the vertical pass as a 16-bit
//! lerp and the horizontal one as a dot product; one address when a group's four blocks
//! are neighbours in one row (in runs close to one pixel right, where they nearly always
//! are). They compute the same integers as `scalar::blend`.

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

/// The 16 result bytes of four pixels' lanes whose byte 2 is the channel minus 128: each
/// lane is `(channel − 128)·65536 + r` with `0 ≤ r < 65536`, so its high half is
/// `channel − 128` as a signed 16-bit value; the signed narrowing to bytes cannot
/// saturate, and flipping the top bit adds the 128 back.
#[inline(always)]
fn unbias_bytes(h0: v128, h1: v128, h2: v128, h3: v128) -> v128 {
    let lo = i16x8_shuffle::<1, 3, 5, 7, 9, 11, 13, 15>(h0, h1);
    let hi = i16x8_shuffle::<1, 3, 5, 7, 9, 11, 13, 15>(h2, h3);
    v128_xor(i8x16_narrow_i16x8(lo, hi), u8x16_splat(0x80))
}

/// Four pixels of an interior run: positions `a + j·d` (j = 0..4, 1/2²⁴ px, rounding
/// half added); `fx`, `fy` hold their low 32 bits as lanes (bits 16..24 are the
/// fractions, the same as in the i64 values). Stored to `dst[0..4]`. `NEAR`: the run steps
/// within 1/16 px of one pixel right, so its groups' four blocks are nearly always
/// neighbours in one row, and a group that finds them so takes one address for the four;
/// elsewhere that test is a branch the processor often guesses wrong (the 12×12 wave:
/// 6–11 % slower with it; the face-like frame as fast either way at this threshold, 5 %
/// slower at 1/32), so each block takes its own address.
#[inline(always)]
unsafe fn group<const NEAR: bool>(px: *const u32, stride: usize, dst: *mut u32, ax: i64, ay: i64, dx: i64, dy: i64, fx: v128, fy: v128) {
    let (wx, wy) = (weights(u32x4_shr(fx, 16)), lerp_weights(u32x4_shr(fy, 16)));
    let (x0, y0) = (ax >> 24, ay >> 24);
    // Integer parts move monotonically, one way, so when the last block is three
    // columns on in the same row, the four blocks are neighbours: one address.
    if NEAR && ((ax + 3 * dx) >> 24) - x0 == 3 && (ay + 3 * dy) >> 24 == y0 {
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

/// The interior span loop: four pixels per group, the last group ending at the span's end
/// (a span of one to three pixels through [`tail`]). A span's loop then has one exit and
/// no branch on its length's remainder (eight pixels per iteration, then four if left,
/// then the last one to three, took the 12×12 wave 5 % longer, frames alternated in one
/// engine, the same bytes: its spans are about 40 pixels, and the branches on what was
/// left went wrong as often as not). Positions `a + k·d` are in 1/2²⁴ px with
/// the rounding half already added. Writes all `n` pixels and returns `n`.
///
/// Safety: `px` is an image `stride` pixels wide, every position `a + k·d` (k < n) is
/// interior (its whole 2×2 block inside), and `dst` has room for `n` pixels.
#[inline(always)]
pub unsafe fn span4(px: *const u32, stride: usize, dst: *mut u32, n: usize, ax: i64, ay: i64, dx: i64, dy: i64) -> usize {
    if (dx - (1 << 24)).unsigned_abs() + dy.unsigned_abs() < 1 << 20 {
        run::<true>(px, stride, dst, n, ax, ay, dx, dy)
    } else {
        run::<false>(px, stride, dst, n, ax, ay, dx, dy)
    }
}

/// [`span4`]'s loop, its groups' addresses as [`group`] says for `NEAR`.
#[inline(always)]
unsafe fn run<const NEAR: bool>(px: *const u32, stride: usize, dst: *mut u32, n: usize, mut ax: i64, mut ay: i64, dx: i64, dy: i64) -> usize {
    // The four lanes' low 32 bits as one splat and one multiply-add (the same as building
    // them lane by lane: wrapping arithmetic keeps the low bits).
    let lanes = |a: i64, d: i64| i32x4_add(i32x4_splat(a as i32), i32x4_mul(i32x4_splat(d as i32), i32x4(0, 1, 2, 3)));
    let (mut fx, mut fy) = (lanes(ax, dx), lanes(ay, dy));
    let (dx4, dy4) = (i32x4_splat(dx.wrapping_mul(4) as i32), i32x4_splat(dy.wrapping_mul(4) as i32));
    if n < 4 {
        if n > 0 {
            tail(px, stride, dst, n, ax, ay, dx, dy);
        }
        return n;
    }
    // Every group but the last, then the last one ending at the run's end (when the run is
    // not a multiple of four, its first pixels are the group before's, written twice).
    let mut k = 0;
    while k + 4 < n {
        group::<NEAR>(px, stride, dst.add(k), ax, ay, dx, dy, fx, fy);
        (fx, fy) = (i32x4_add(fx, dx4), i32x4_add(fy, dy4));
        (ax, ay) = (ax + 4 * dx, ay + 4 * dy);
        k += 4;
    }
    let back = (k + 4 - n) as i64;
    let (bx, by) = (back * dx, back * dy);
    group::<NEAR>(px, stride, dst.add(n - 4), ax - bx, ay - by, dx, dy, i32x4_sub(fx, i32x4_splat(bx as i32)), i32x4_sub(fy, i32x4_splat(by as i32)));
    n
}

/// The last one to three pixels of a run (positions as in [`span4`]): one group whose
/// missing lanes repeat the last pixel, so every block read is one the run reads anyway,
/// stored pixel by pixel. A span's tail costs one group instead of up to three single
/// pixels (most of a span's overhead where the triangles are small).
///
/// Safety: as for [`span4`] with `n = rem`, `1 ≤ rem ≤ 3`.
#[inline(always)]
pub unsafe fn tail(px: *const u32, stride: usize, dst: *mut u32, rem: usize, ax: i64, ay: i64, dx: i64, dy: i64) {
    debug_assert!((1..=3).contains(&rem));
    let j = |l: usize| l.min(rem - 1) as i64;
    let (x, y) = (|l: usize| ax.wrapping_add(j(l).wrapping_mul(dx)), |l: usize| ay.wrapping_add(j(l).wrapping_mul(dy)));
    let at = |l: usize| (y(l) >> 24) as usize * stride + (x(l) >> 24) as usize;
    let fx = i32x4(x(0) as i32, x(1) as i32, x(2) as i32, x(3) as i32);
    let fy = i32x4(y(0) as i32, y(1) as i32, y(2) as i32, y(3) as i32);
    let r = blocks(px, stride, [at(0), at(1), at(2), at(3)], weights(u32x4_shr(fx, 16)), lerp_weights(u32x4_shr(fy, 16)));
    if rem >= 2 {
        (dst as *mut u64).write_unaligned(u64x2_extract_lane::<0>(r));
    } else {
        dst.write_unaligned(u32x4_extract_lane::<0>(r));
    }
    if rem == 3 {
        dst.add(2).write_unaligned(u32x4_extract_lane::<2>(r));
    }
}

/// `filter::sample_filtered` for a pixel whose taps are all inside (bicubic or Lanczos-3):
/// each tap row is one 16-byte load (and an 8-byte one for Lanczos' last two taps), its
/// bytes spread to 16-bit lanes with the channels of two pixels side by side, so one
/// `dot_i16x8` per pair of taps gives the four channels' sums; the vertical pass multiplies
/// those by the row's weight. Narrowing saturates to 0…255: the same integers as the
/// scalar reference.
#[inline(always)]
pub unsafe fn filtered_at<const TAPS: usize>(px: *const u32, i: usize, stride: usize, t: &super::filter::Table, fx: usize, fy: usize) -> u32 {
    let pairs = &t.pairs[fx];
    let p0 = v128_load(pairs[0].as_ptr() as *const v128);
    let p1 = v128_load(pairs[1].as_ptr() as *const v128);
    let p2 = v128_load(pairs[2].as_ptr() as *const v128);
    let wy = &t.w[fy];
    let zero = i32x4_splat(0);
    let r32 = i32x4_splat(32);
    let tap_row = |j: usize| {
        let base = px.add(i + j * stride);
        let row = v128_load(base as *const v128);
        let lo = i8x16_shuffle::<0, 16, 4, 16, 1, 16, 5, 16, 2, 16, 6, 16, 3, 16, 7, 16>(row, zero);
        let hi = i8x16_shuffle::<8, 16, 12, 16, 9, 16, 13, 16, 10, 16, 14, 16, 11, 16, 15, 16>(row, zero);
        let mut h = i32x4_add(i32x4_dot_i16x8(lo, p0), i32x4_dot_i16x8(hi, p1));
        if TAPS == 6 {
            let tail = v128_load64_zero(base.add(4) as *const u64);
            let t2 = i8x16_shuffle::<0, 16, 4, 16, 1, 16, 5, 16, 2, 16, 6, 16, 3, 16, 7, 16>(tail, zero);
            h = i32x4_add(h, i32x4_dot_i16x8(t2, p2));
        }
        let h = i32x4_shr(i32x4_add(h, r32), 6);
        i32x4_mul(h, i32x4_splat(wy[j] as i32))
    };
    // The rows unrolled (a loop over them kept a counter and V8's check at its head).
    let mut acc = i32x4_add(i32x4_add(tap_row(0), tap_row(1)), i32x4_add(tap_row(2), tap_row(3)));
    if TAPS == 6 {
        acc = i32x4_add(acc, i32x4_add(tap_row(4), tap_row(5)));
    }
    let v = i32x4_shr(i32x4_add(acc, i32x4_splat(1 << 17)), 18);
    let n16 = i16x8_narrow_i32x4(v, v);
    i32x4_extract_lane::<0>(u8x16_narrow_i16x8(n16, n16)) as u32
}
