//! The exact triangle rasteriser the local warps share (`piecewise`, `smooth`, and RBF's
//! fold repair): vertices snapped to 1/256 px, edge functions in i64 with a tie rule
//! equivalent to nudging each pixel centre by (ε, ε²), so two triangles that share an edge
//! never both claim a pixel and never both miss one; each edge's bound stepped row by row
//! (quotient and remainder) instead of divided per row.

use glam::DVec2;

/// A vertex on the rasteriser's 1/256 px grid. Non-finite or absurd coordinates were
/// rejected by validation, but stay safe.
#[inline]
fn snap(p: DVec2) -> (i64, i64) {
    let lim = 1e9;
    ((p.x * FP as f64).round().clamp(-lim, lim) as i64, (p.y * FP as f64).round().clamp(-lim, lim) as i64)
}

/// Fixed-point unit for vertex snapping: 1/256 px.
const FP: i64 = 256;

#[inline]
fn floor_div(a: i64, b: i64) -> i64 {
    let q = a / b;
    if (a % b != 0) && ((a < 0) != (b < 0)) {
        q - 1
    } else {
        q
    }
}

#[inline]
fn ceil_div(a: i64, b: i64) -> i64 {
    -floor_div(-a, b)
}

/// Call `span(y, x0, x1)` for every pixel row of the triangle `d`, with `x0..=x1` the pixel
/// centres it owns under the exact fill rule, clipped to the `w`×`h` image.
/// `outer[k]` marks edge `d[k]→d[k+1]` as part of the mesh's outer boundary: a pixel
/// centre exactly on such an edge has no other triangle to go to, so it is included.
/// (`rows`: the rows `rows.0..rows.1` only, a band of the frame, one worker's share; the
/// whole frame is `(0, height)`.)
pub fn raster_spans_in(d: [DVec2; 3], outer: [bool; 3], w: u32, rows: (u32, u32), span: impl FnMut(u32, u32, u32)) {
    if let Some(mut r) = RowSpans::new(d, outer, w, rows) {
        r.until(rows.1, span);
    }
}

/// [`raster_spans_in`] as a triangle's rows, handed out band by band: set up once (the
/// snapping and the edges' divisions), then each [`until`](RowSpans::until) goes on from the
/// row the last one stopped at. The same spans as `raster_spans_in` over the same rows. (A
/// frame drawn in bands of 16 rows set every triangle up again per band: a 12×12 wave at
/// 1024² is 5–7 % faster set up once, frames alternated in one engine, the same bytes.)
pub struct RowSpans {
    /// The next row to hand out, and the last one (inclusive).
    y: i64,
    y_hi: i64,
    /// The edges' bounds at row `y`: x ≥ both `lo`s, x ≤ both `hi`s.
    lo0: FloorStep,
    lo1: FloorStep,
    hi0: FloorStep,
    hi1: FloorStep,
    w: i64,
}

impl RowSpans {
    /// The rows of triangle `d` within `rows` (as for [`raster_spans_in`]); None if it has
    /// none there.
    pub fn new(d: [DVec2; 3], outer: [bool; 3], w: u32, rows: (u32, u32)) -> Option<RowSpans> {
        let mut v = d.map(snap);
        let area = (v[1].0 - v[0].0) * (v[2].1 - v[0].1) - (v[1].1 - v[0].1) * (v[2].0 - v[0].0);
        if area == 0 {
            return None;
        }
        let mut incl = outer;
        if area < 0 {
            v.swap(1, 2);
            // Edges are now (0,2), (2,1), (1,0): the original edges 2, 1 and 0.
            incl = [outer[2], outer[1], outer[0]];
        }
        let edges = [(v[0], v[1], incl[0]), (v[1], v[2], incl[1]), (v[2], v[0], incl[2])];
        let min_y = v.iter().map(|p| p.1).min().unwrap_or(0);
        let max_y = v.iter().map(|p| p.1).max().unwrap_or(0);
        let mut y_lo = ceil_div(min_y, FP).max(rows.0 as i64);
        let mut y_hi = floor_div(max_y, FP).min(rows.1 as i64 - 1);
        // A horizontal edge (E = dx (py − a.y)) admits whole rows or none: it narrows the rows.
        for &(a, b, inclusive) in &edges {
            let dx = b.0 - a.0;
            if b.1 == a.1 && dx > 0 {
                // E ≥ 0: the rows at or below the edge.
                y_lo = y_lo.max(ceil_div(a.1, FP));
            } else if b.1 == a.1 {
                // dx < 0: the rows above it, and the row on it if the edge is inclusive.
                y_hi = y_hi.min(if inclusive { floor_div(a.1, FP) } else { ceil_div(a.1, FP) - 1 });
            }
        }
        if y_lo > y_hi {
            return None;
        }
        // Each sloped edge bounds x by floor(N(y) / D) with N linear in y and D > 0, stepped
        // row by row (exactly: quotient and remainder).
        // With py = 256 y and c = dx (py − a.y), E(px) = c − dy (px − a.x) at px = 256 x:
        //   dy > 0 (E falls with x): x ≤ floor((c + dy a.x) / 256 dy), or < it when the pixel
        //     on the edge belongs to the neighbour (not an outer edge): floor((… − 1) / 256 dy);
        //   dy < 0 (E rises with x): x ≥ ceil((−dy a.x − c) / −256 dy).
        // A triangle has one or two edges of each kind; a missing one is a bound that never binds.
        let never = |q: i64| FloorStep { q, r: 0, dq: 0, dr: 0, d: 1 };
        // Held in four variables (not an array indexed at run time) so they stay in registers.
        let (mut lo0, mut lo1, mut hi0, mut hi1) = (never(0), never(0), never(w as i64 - 1), never(w as i64 - 1));
        let (mut any_lo, mut any_hi) = (false, false);
        for &(a, b, inclusive) in &edges {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            if dy > 0 {
                let n = dx * (y_lo * FP - a.1) + dy * a.0 - (!inclusive) as i64;
                let f = FloorStep::new(n, dx * FP, FP * dy);
                if any_hi { hi1 = f } else { hi0 = f }
                any_hi = true;
            } else if dy < 0 {
                let e = -dy;
                let d = FP * e;
                let n = e * a.0 - dx * (y_lo * FP - a.1) + d - 1;
                let f = FloorStep::new(n, -dx * FP, d);
                if any_lo { lo1 = f } else { lo0 = f }
                any_lo = true;
            }
        }
        Some(RowSpans { y: y_lo, y_hi, lo0, lo1, hi0, hi1, w: w as i64 })
    }

    /// `span(y, x0, x1)` for the triangle's rows from where the last call stopped up to
    /// (not including) row `end`.
    #[inline(always)]
    pub fn until(&mut self, end: u32, mut span: impl FnMut(u32, u32, u32)) {
        let last = self.y_hi.min(end as i64 - 1);
        // Held in locals for the loop (registers), written back after it.
        let (mut lo0, mut lo1, mut hi0, mut hi1) = (self.lo0, self.lo1, self.hi0, self.hi1);
        let w = self.w;
        let mut y = self.y;
        while y <= last {
            let x_lo = lo0.q.max(lo1.q).max(0);
            let x_hi = hi0.q.min(hi1.q).min(w - 1);
            lo0.step();
            lo1.step();
            hi0.step();
            hi1.step();
            if x_lo <= x_hi {
                span(y as u32, x_lo as u32, x_hi as u32);
            }
            y += 1;
        }
        (self.y, self.lo0, self.lo1, self.hi0, self.hi1) = (y, lo0, lo1, hi0, hi1);
    }
}

/// floor(N / D) for N = n₀ + k·b at k = 0, 1, 2, …, with D > 0: quotient and remainder
/// carried from row to row, so a row costs two additions instead of a division.
#[derive(Clone, Copy)]
struct FloorStep {
    q: i64,
    r: i64,
    dq: i64,
    dr: i64,
    d: i64,
}

impl FloorStep {
    fn new(n: i64, b: i64, d: i64) -> FloorStep {
        let (q, dq) = (floor_div(n, d), floor_div(b, d));
        FloorStep { q, r: n - q * d, dq, dr: b - dq * d, d }
    }

    #[inline(always)]
    fn step(&mut self) {
        // Branch-free: the carry is data-dependent and badly predicted.
        self.r += self.dr;
        let carry = (self.r >= self.d) as i64;
        self.q += self.dq + carry;
        self.r -= carry * self.d;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The per-row division form the stepped rasteriser replaced: the spans must agree.
    fn reference_spans(d: [DVec2; 3], outer: [bool; 3], w: u32, h: u32) -> Vec<(u32, u32, u32)> {
        let mut v = d.map(|p| ((p.x * FP as f64).round() as i64, (p.y * FP as f64).round() as i64));
        let area = (v[1].0 - v[0].0) * (v[2].1 - v[0].1) - (v[1].1 - v[0].1) * (v[2].0 - v[0].0);
        let mut out = Vec::new();
        if area == 0 {
            return out;
        }
        let mut incl = outer;
        if area < 0 {
            v.swap(1, 2);
            incl = [outer[2], outer[1], outer[0]];
        }
        let edges = [(v[0], v[1], incl[0]), (v[1], v[2], incl[1]), (v[2], v[0], incl[2])];
        let y_lo = ceil_div(v.iter().map(|p| p.1).min().unwrap(), FP).max(0);
        let y_hi = floor_div(v.iter().map(|p| p.1).max().unwrap(), FP).min(h as i64 - 1);
        for y in y_lo..=y_hi {
            let py = y * FP;
            let (mut x_lo, mut x_hi) = (0i64, w as i64 - 1);
            for &(a, b, inclusive) in &edges {
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let c = dx * (py - a.1);
                if dy == 0 {
                    if !(c > 0 || (c == 0 && (dx > 0 || inclusive))) {
                        x_hi = -1;
                    }
                } else if dy > 0 {
                    let bound = if inclusive { floor_div(c + dy * a.0, FP * dy) } else { ceil_div(c + dy * a.0, FP * dy) - 1 };
                    x_hi = x_hi.min(bound);
                } else {
                    x_lo = x_lo.max(ceil_div(-dy * a.0 - c, FP * -dy));
                }
            }
            if x_lo <= x_hi {
                out.push((y as u32, x_lo as u32, x_hi as u32));
            }
        }
        out
    }

    #[test]
    fn stepped_edges_match_per_row_division() {
        let mut rnd = crate::resample::xorshift(0x2545_f491_4f6c_dd1d);
        let (w, h) = (97u32, 61u32);
        for i in 0..5000 {
            // Vertices off and on the 1/256 grid and on pixel centres, some outside the image,
            // thin and tiny triangles included.
            let coord = |r: u64, span: f64| {
                let v = (r % 100_000) as f64 / 100_000.0 * span - 0.2 * span;
                if r % 7 == 0 { v.round() } else { v }
            };
            let mut d = [DVec2::ZERO; 3];
            for p in &mut d {
                *p = DVec2::new(coord(rnd(), 1.4 * w as f64), coord(rnd(), 1.4 * h as f64));
            }
            if i % 5 == 0 {
                d[2] = d[0] + (d[1] - d[0]) * 0.5 + DVec2::new(0.01, -0.02);
            }
            if i % 11 == 0 {
                d[1].y = d[0].y;
            }
            let outer = [rnd() % 2 == 0, rnd() % 2 == 0, rnd() % 2 == 0];
            let mut got = Vec::new();
            raster_spans_in(d, outer, w, (0, h), |y, x0, x1| got.push((y, x0, x1)));
            let want = reference_spans(d, outer, w, h);
            assert_eq!(got, want, "triangle {d:?}, outer {outer:?}");
            // Handed out in bands of uneven heights (one row, a few, past the end), within a
            // band of the frame (a worker's rows): the same spans, in those rows.
            let band = ((rnd() % 20) as u32, 20 + (rnd() % 42) as u32);
            let mut banded = Vec::new();
            if let Some(mut r) = RowSpans::new(d, outer, w, band) {
                let mut end = band.0;
                while end < band.1 + 3 {
                    end += 1 + (rnd() % 7) as u32;
                    r.until(end.min(band.1), |y, x0, x1| banded.push((y, x0, x1)));
                }
            }
            let within: Vec<_> = want.into_iter().filter(|&(y, ..)| y >= band.0 && y < band.1).collect();
            assert_eq!(banded, within, "triangle {d:?}, outer {outer:?}, rows {band:?}");
        }
    }

    #[test]
    fn shared_edges_paint_each_pixel_once() {
        // A fan of triangles around an off-grid centre, with vertices on pixel centres
        // and off them: every pixel of the square is painted exactly once.
        let (w, h) = (40u32, 40u32);
        let c = DVec2::new(17.0, 21.5);
        let ring = [
            DVec2::new(0.0, 0.0),
            DVec2::new(13.25, 0.0),
            DVec2::new(39.0, 0.0),
            DVec2::new(39.0, 17.0),
            DVec2::new(39.0, 39.0),
            DVec2::new(20.0, 39.0),
            DVec2::new(0.0, 39.0),
            DVec2::new(0.0, 10.5),
        ];
        let mut count = vec![0u8; (w * h) as usize];
        for k in 0..ring.len() {
            // Alternate the winding so both orientations are exercised.
            let t = if k % 2 == 0 { [c, ring[k], ring[(k + 1) % ring.len()]] } else { [ring[(k + 1) % ring.len()], ring[k], c] };
            let outer = if k % 2 == 0 { [false, true, false] } else { [true, false, false] };
            raster_spans_in(t, outer, w, (0, h), |y, x0, x1| {
                for x in x0..=x1 {
                    count[(y * w + x) as usize] += 1;
                }
            });
        }
        // Exactly once everywhere; the outer vertices that sit on pixel centres may be
        // claimed by both outer edges that meet there (same value: both maps are exact there).
        let on_vertex = |x: u32, y: u32| ring.iter().any(|p| p.x == x as f64 && p.y == y as f64);
        for y in 0..h {
            for x in 0..w {
                let n = count[(y * w + x) as usize];
                assert!(n == 1 || (n == 2 && on_vertex(x, y)), "pixel ({x}, {y}) painted {n} times");
            }
        }
    }
}
