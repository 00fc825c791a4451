//! A piecewise triangle's map as its spans step it: the map in 1/2²⁴ px fixed point, and
//! per filter whether every pixel's taps are inside the photo (then its spans skip the
//! checks), beside the tests that hold it to that promise.

use super::Affine;
use crate::resample::Filter;
use glam::DVec2;

/// A triangle's destination → source map in 1/2²⁴ px, rounded half up (`floor` is one wasm
/// instruction, `round` a call): a span's start is then integer arithmetic, off the exact map
/// by at most (x + y + 1)/2 units, 1/16 000 px at 1024². And, per filter (bilinear,
/// bicubic, Lanczos-3), whether every pixel of the triangle has all its taps inside the
/// photo: its source from the filter's first tap on (a position off by that drift still
/// rounds there) to short of the last by more than the 1/512 px rounding; then no pixel
/// needs clamping, and its spans skip the checks.
#[derive(Clone, Copy)]
pub(super) struct SpanMap {
    pub(super) m: [i64; 6],
    pub(super) inside: [bool; 3],
}

impl SpanMap {
    pub(super) fn new(aff: &Affine, d: &[DVec2; 3], w: u32, h: u32) -> SpanMap {
        const ONE: f64 = 256.0 * 65536.0;
        let fix = |v: f64| (v * ONE + 0.5).floor().clamp(-9e12, 9e12) as i64;
        let s = d.map(|p| aff.apply(p));
        let inside = Filter::ALL.map(|f| {
            let (before, after) = f.reach();
            let (before, after) = (before as f64, after as f64);
            let (sw, sh) = (w as f64 - after - 1.0 / 64.0, h as f64 - after - 1.0 / 64.0);
            s.iter().all(|p| p.x >= before && p.y >= before && p.x < sw && p.y < sh)
        });
        SpanMap { m: aff.m.map(fix), inside }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::raster_spans_in;

    #[test]
    fn a_triangle_inside_for_a_filter_has_every_tap_of_every_pixel_inside() {
        // Random triangles, many near the photo's edges: where `SpanMap` says a filter's taps
        // are inside, every pixel the span path draws (its positions as `draw_in` steps
        // them) has all its taps inside, the promise the unchecked path relies on.
        let (w, h) = (64u32, 48u32);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut trusted = [0usize; 3];
        for _ in 0..6000 {
            let d = [(); 3].map(|_| DVec2::new(rnd() * w as f64, rnd() * h as f64));
            let s = d.map(|p| p + DVec2::new((rnd() - 0.5) * 10.0, (rnd() - 0.5) * 10.0));
            let Some(aff) = Affine::from_triangles(d, s) else { continue };
            let sm = SpanMap::new(&aff, &d, w, h);
            for (i, f) in Filter::ALL.iter().enumerate() {
                if !sm.inside[i] {
                    continue;
                }
                trusted[i] += 1;
                let (before, after) = f.reach();
                let (before, after) = (before as i64, after as i64);
                let m = sm.m;
                raster_spans_in(d, [false; 3], w, (0, h), |y, x0, x1| {
                    let (y, mut px, mut py) = (y as i64, m[0] * x0 as i64 + m[1] * y as i64 + m[2], m[3] * x0 as i64 + m[4] * y as i64 + m[5]);
                    for x in x0..=x1 {
                        let (fx, fy) = ((px + 32768) >> 16, (py + 32768) >> 16);
                        let ok = fx >= 0 && fy >= 0 && fx >> 8 >= before && fy >> 8 >= before && (fx >> 8) + after < w as i64 && (fy >> 8) + after < h as i64;
                        assert!(ok, "{f:?}: pixel ({x}, {y}) samples ({}, {}) of {w}×{h}, triangle {d:?} → {s:?}", fx as f64 / 256.0, fy as f64 / 256.0);
                        px += m[0];
                        py += m[3];
                    }
                });
            }
        }
        assert!(trusted.iter().all(|&n| n > 200), "too few triangles inside: {trusted:?}");
    }

    #[test]
    fn span_maps_are_indexed_by_filter_in_declaration_order() {
        // `SpanMap::inside` is built over `Filter::ALL` and read as `inside[filter as usize]`.
        for (i, f) in Filter::ALL.iter().enumerate() {
            assert_eq!(*f as usize, i, "{f:?}");
        }
    }
}
