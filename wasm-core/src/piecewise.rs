//! Piecewise affine warp (the paper's "linear piecewise polynomial").
//!
//! The source anchors' Delaunay mesh is carried to the destination positions; each
//! destination triangle is rasterised and every output pixel is mapped through that
//! triangle's inverse affine map into the source (backward mapping, so no holes).
//!
//! Coverage is decided exactly: vertices are snapped to 1/256 px and edge functions are
//! evaluated in i64, with a tie rule equivalent to nudging each pixel centre by
//! (ε, ε²). Two triangles that share an edge therefore never both claim a pixel, and
//! never both miss one. Pixels outside every destination triangle keep the source
//! pixel (identity), which with the default corner pins means none.

use crate::image::RgbaImage;
use crate::mesh::Mesh;
use crate::resample::sample_span;
use glam::DVec2;

/// `s = (m[0] x + m[1] y + m[2], m[3] x + m[4] y + m[5])`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    pub m: [f64; 6],
}

impl Affine {
    /// The affine map taking `from[i]` to `to[i]`; None if `from` is degenerate.
    pub fn from_triangles(from: [DVec2; 3], to: [DVec2; 3]) -> Option<Affine> {
        let (a, b, c) = (from[0], from[1], from[2]);
        let (u, v) = (b - a, c - a);
        let det = u.x * v.y - u.y * v.x;
        let scale = u.length_squared().max(v.length_squared());
        if det.abs() <= 1e-12 * scale || scale == 0.0 {
            return None;
        }
        // Inverse of [u v] applied to (p - a), then combined with the `to` edges.
        let (tu, tv) = (to[1] - to[0], to[2] - to[0]);
        let inv = [v.y / det, -v.x / det, -u.y / det, u.x / det];
        let m0 = tu.x * inv[0] + tv.x * inv[2];
        let m1 = tu.x * inv[1] + tv.x * inv[3];
        let m3 = tu.y * inv[0] + tv.y * inv[2];
        let m4 = tu.y * inv[1] + tv.y * inv[3];
        let m2 = to[0].x - m0 * a.x - m1 * a.y;
        let m5 = to[0].y - m3 * a.x - m4 * a.y;
        Some(Affine { m: [m0, m1, m2, m3, m4, m5] })
    }

    #[inline]
    pub fn apply(&self, p: DVec2) -> DVec2 {
        let m = &self.m;
        DVec2::new(m[0] * p.x + m[1] * p.y + m[2], m[3] * p.x + m[4] * p.y + m[5])
    }
}

/// Signed area ×2 of a triangle (positive = counter-clockwise in y-up terms).
#[inline]
pub fn cross(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// The warp for one destination pose of a fixed mesh.
pub struct Piecewise {
    triangles: Vec<[u32; 3]>,
    /// Destination → source map per triangle; None where the destination triangle is degenerate.
    affines: Vec<Option<Affine>>,
    dst_tris: Vec<[DVec2; 3]>,
    outer: Vec<[bool; 3]>,
    /// Triangles whose three vertices did not move: the output already holds their pixels.
    still: Vec<bool>,
    /// Triangles whose destination orientation is flipped (or collapsed) relative to the source.
    pub folded: Vec<u32>,
}

impl Piecewise {
    pub fn new(mesh: &Mesh, src: &[DVec2], dst: &[DVec2]) -> Piecewise {
        let mut affines = Vec::with_capacity(mesh.triangles.len());
        let mut dst_tris = Vec::with_capacity(mesh.triangles.len());
        let mut folded = Vec::new();
        let outer = outer_edges(&mesh.triangles);
        let mut still = Vec::with_capacity(mesh.triangles.len());
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let s = tri.map(|i| src[i as usize]);
            let d = tri.map(|i| dst[i as usize]);
            still.push(s == d);
            let area_s = cross(s[0], s[1], s[2]);
            let area_d = cross(d[0], d[1], d[2]);
            if area_s * area_d <= 0.0 {
                folded.push(t as u32);
            }
            affines.push(Affine::from_triangles(d, s));
            dst_tris.push(d);
        }
        Piecewise { triangles: mesh.triangles.clone(), affines, dst_tris, outer, still, folded }
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Render into `out` (RGBA, same size as `img`). The photo is copied first, so
    /// triangles that did not move (background between pins and still anchors) cost nothing.
    pub fn render(&self, img: &RgbaImage, out: &mut [u8]) {
        out.copy_from_slice(&img.data);
        let (w, h) = (img.width, img.height);
        let stride = w as usize * 4;
        for (((d, aff), outer), &still) in self.dst_tris.iter().zip(&self.affines).zip(&self.outer).zip(&self.still) {
            let Some(aff) = aff else { continue };
            if still {
                continue;
            }
            let m = aff.m;
            raster_spans(*d, *outer, w, h, |y, x0, x1| {
                let yf = y as f64;
                let row = &mut out[y as usize * stride..(y as usize + 1) * stride];
                let span = &mut row[x0 as usize * 4..(x1 as usize + 1) * 4];
                const ONE: f64 = 256.0 * 65536.0;
                let fix = |v: f64| (v * ONE).round().clamp(-9e15, 9e15) as i64;
                let ax = fix(m[0] * x0 as f64 + m[1] * yf + m[2]);
                let ay = fix(m[3] * x0 as f64 + m[4] * yf + m[5]);
                sample_span(img, span, ax, ay, fix(m[0]), fix(m[3]));
            });
        }
    }

    /// Where destination point `p` samples the source (the first triangle containing it), if any.
    pub fn map_point(&self, p: DVec2) -> Option<DVec2> {
        for (d, aff) in self.dst_tris.iter().zip(&self.affines) {
            let Some(aff) = aff else { continue };
            let area = cross(d[0], d[1], d[2]);
            let tol = -1e-9 * area.abs();
            let b = [cross(d[1], d[2], p), cross(d[2], d[0], p), cross(d[0], d[1], p)];
            if b.iter().all(|v| v * area.signum() >= tol) {
                return Some(aff.apply(p));
            }
        }
        None
    }
}

/// For each triangle, which of its edges (k → k+1) belong to no other triangle.
pub fn outer_edges(triangles: &[[u32; 3]]) -> Vec<[bool; 3]> {
    let key = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    let mut count = std::collections::HashMap::with_capacity(triangles.len() * 3);
    for t in triangles {
        for k in 0..3 {
            *count.entry(key(t[k], t[(k + 1) % 3])).or_insert(0u8) += 1;
        }
    }
    triangles.iter().map(|t| std::array::from_fn(|k| count[&key(t[k], t[(k + 1) % 3])] == 1)).collect()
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
pub fn raster_spans(d: [DVec2; 3], outer: [bool; 3], w: u32, h: u32, mut span: impl FnMut(u32, u32, u32)) {
    // Snap; non-finite or absurd coordinates were rejected by validation, but stay safe.
    let lim = 1e9;
    let mut v = d.map(|p| {
        let x = (p.x * FP as f64).round().clamp(-lim, lim) as i64;
        let y = (p.y * FP as f64).round().clamp(-lim, lim) as i64;
        (x, y)
    });
    let area = (v[1].0 - v[0].0) * (v[2].1 - v[0].1) - (v[1].1 - v[0].1) * (v[2].0 - v[0].0);
    if area == 0 {
        return;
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
    let y_lo = ceil_div(min_y, FP).max(0);
    let y_hi = floor_div(max_y, FP).min(h as i64 - 1);
    for y in y_lo..=y_hi {
        let py = y * FP;
        let mut x_lo = 0i64;
        let mut x_hi = w as i64 - 1;
        for &(a, b, inclusive) in &edges {
            let dx = b.0 - a.0;
            let dy = b.1 - a.1;
            let c = dx * (py - a.1);
            // E(px) = c - dy * (px - a.x), px = 256 x.
            if dy == 0 {
                if !(c > 0 || (c == 0 && (dx > 0 || inclusive))) {
                    x_hi = -1;
                }
            } else if dy > 0 {
                // Decreasing in x; on the edge counts as outside unless the edge is outer.
                let bound = if inclusive { floor_div(c + dy * a.0, FP * dy) } else { ceil_div(c + dy * a.0, FP * dy) - 1 };
                x_hi = x_hi.min(bound);
            } else {
                // Increasing in x; on the edge counts as inside.
                let e = -dy;
                x_lo = x_lo.max(ceil_div(e * a.0 - c, FP * e));
            }
        }
        if x_lo <= x_hi {
            span(y as u32, x_lo as u32, x_hi as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn affine_maps_vertices() {
        let from = [DVec2::new(1.0, 2.0), DVec2::new(30.0, 5.0), DVec2::new(4.0, 40.0)];
        let to = [DVec2::new(3.0, 1.0), DVec2::new(20.0, 9.0), DVec2::new(-2.0, 33.0)];
        let a = Affine::from_triangles(from, to).unwrap();
        for i in 0..3 {
            assert!(a.apply(from[i]).distance(to[i]) < 1e-12);
        }
        assert!(Affine::from_triangles([DVec2::ZERO, DVec2::ONE, DVec2::splat(2.0)], to).is_none());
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
            raster_spans(t, outer, w, h, |y, x0, x1| {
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
