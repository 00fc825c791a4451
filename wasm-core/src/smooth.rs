//! `smooth`: a C1 local warp over the same mesh as `piecewise` (about 530 lines, half of
//! them tests: the patch construction, the pixel loop's form of it (stepped along each row
//! by forward differences) and the C1 checks at a sliver belong beside each other, each
//! test checking the others' exactness). The displacement from each
//! destination point back to the source is interpolated by Clough–Tocher cubic patches on
//! the destination triangles (each split at its centroid into three cubic Bézier pieces,
//! joined with continuous first derivatives), so the warp has no creases along triangle
//! edges, where piecewise affine's derivative jumps. The patches follow scipy's
//! `CloughTocher2DInterpolator` (the same control points, and the same affine-invariant
//! cross-edge directions through the neighbours' centroids), given the vertex gradients.
//!
//! Gradients: zero at every anchor that holds still, so a triangle whose three anchors hold
//! still is exactly the photo and motion stays within the ring of triangles around the
//! moved anchors; at a moving anchor, the area-weighted mean of the linear gradients of
//! its triangles (exact for an affine motion).
//!
//! Every anchor lands exactly (the patches interpolate the vertex values). Folded
//! destination triangles are reported as piecewise reports them.

use crate::image::RgbaImage;
use crate::mesh::Mesh;
use crate::piecewise::cross;
use crate::raster::raster_spans_in;
use crate::resample::{sample_row, Filter};
use glam::DVec2;
use std::collections::HashMap;

/// The 19 Bézier control values of one Clough–Tocher patch (one displacement component),
/// in the order of `eval`.
type Patch = [f64; 19];

pub struct Smooth<'m> {
    mesh: &'m Mesh,
    dst_tris: Vec<[DVec2; 3]>,
    /// Per triangle: barycentric coordinates as affine functions of (x, y), and the x and y
    /// displacement patches as the pixel loop evaluates them; None for still or degenerate
    /// triangles (nothing to draw).
    patches: Vec<Option<([f64; 6], Pieces)>>,
    pub folded: Vec<u32>,
}

/// A patch's three cubic pieces (one per sub-triangle at the centroid), each as 10
/// coefficients of the monomials u³, u²v, u²w, uv², uvw, uw², v³, v²w, vw², w³ (the
/// multinomial factors folded in), x and y interleaved: in sub-triangle k the barycentric
/// coordinate k is the smallest, (u, v) are the other two minus it and w is three times it.
type Pieces = [[f64; 20]; 3];

fn pieces(px: &Patch, py: &Patch) -> Pieces {
    // Control-point indices (into `Patch`) per sub-triangle, in monomial order.
    const IDX: [[usize; 10]; 3] = [
        // b1 smallest: u = b2, v = b3
        [9, 10, 11, 12, 13, 14, 15, 16, 17, 18],
        // b2 smallest: u = b1, v = b3
        [0, 2, 3, 6, 7, 8, 15, 16, 17, 18],
        // b3 smallest: u = b1, v = b2
        [0, 1, 3, 4, 5, 8, 9, 11, 14, 18],
    ];
    const MUL: [f64; 10] = [1.0, 3.0, 3.0, 3.0, 6.0, 3.0, 1.0, 3.0, 3.0, 1.0];
    std::array::from_fn(|k| {
        let mut out = [0.0; 20];
        for m in 0..10 {
            out[2 * m] = px[IDX[k][m]] * MUL[m];
            out[2 * m + 1] = py[IDX[k][m]] * MUL[m];
        }
        out
    })
}

/// Both displacement components at barycentric coordinates `b`.
#[inline(always)]
fn eval_pieces(p: &Pieces, b: [f64; 3]) -> (f64, f64) {
    let (k, m) = if b[0] <= b[1] && b[0] <= b[2] { (0, b[0]) } else if b[1] <= b[2] { (1, b[1]) } else { (2, b[2]) };
    let (u, v) = match k {
        0 => (b[1] - m, b[2] - m),
        1 => (b[0] - m, b[2] - m),
        _ => (b[0] - m, b[1] - m),
    };
    let w = 3.0 * m;
    let (uu, vv, ww) = (u * u, v * v, w * w);
    let mono = [uu * u, uu * v, uu * w, u * vv, u * v * w, u * ww, vv * v, vv * w, v * ww, ww * w];
    let c = &p[k];
    let (mut x, mut y) = (0.0, 0.0);
    for i in 0..10 {
        x += mono[i] * c[2 * i];
        y += mono[i] * c[2 * i + 1];
    }
    (x, y)
}

/// Source positions (1/256 px) of the pixels `x0…` of row `y` in a triangle with barycentric
/// map `m` and pieces `pc`. Along a row the barycentric coordinates are affine in x, so
/// within each run of one sub-triangle (the smallest coordinate changes at most twice on a
/// row) the displacement is a cubic in x: it is evaluated exactly at the run's first four
/// pixels and stepped by forward differences after that (three additions per component
/// per pixel, instead of twenty multiply-adds).
fn span_positions(m: &[f64; 6], pc: &Pieces, x0: u32, y: u32, fxs: &mut [i32], fys: &mut [i32]) {
    let len = fxs.len();
    let yy = y as f64;
    let b_at = |i: usize| {
        let x = (x0 as usize + i) as f64;
        let (b1, b2) = (m[0] * x + m[1] * yy + m[2], m[3] * x + m[4] * yy + m[5]);
        [1.0 - b1 - b2, b1, b2]
    };
    let smallest = |b: [f64; 3]| if b[0] <= b[1] && b[0] <= b[2] { 0 } else if b[1] <= b[2] { 1 } else { 2 };
    // `as` saturates; below zero it truncates towards 0, where sampling clamps to the edge
    // either way.
    let put = |fxs: &mut [i32], fys: &mut [i32], i: usize, (dx, dy): (f64, f64)| {
        let xx = (x0 as usize + i) as f64;
        fxs[i] = ((xx + dx) * 256.0 + 0.5) as i32;
        fys[i] = ((yy + dy) * 256.0 + 0.5) as i32;
    };
    // Where the smallest coordinate can change: where two of them are equal (b is affine in
    // the pixel index: b(i) = b(0) + i·step).
    let (b0, db) = (b_at(0), [-(m[0] + m[3]), m[0], m[3]]);
    let mut cuts: [usize; 4] = [len; 4];
    let mut nc = 0;
    for (a, c) in [(0, 1), (0, 2), (1, 2)] {
        let d = db[a] - db[c];
        if d != 0.0 {
            let x = (b0[c] - b0[a]) / d;
            if x > 0.0 && x < len as f64 {
                cuts[nc] = x.ceil() as usize;
                nc += 1;
            }
        }
    }
    cuts[..nc].sort_unstable();
    let mut i = 0;
    let mut next = 0;
    while i < len {
        // The run of pixels up to the next place the sub-triangle may change; a pixel that
        // rounding puts on the other side is settled by checking the run's ends.
        while next < nc && cuts[next] <= i {
            next += 1;
        }
        let mut end = if next < nc { cuts[next] } else { len };
        let k = smallest(b_at(i));
        if end > i + 1 && smallest(b_at(end - 1)) != k {
            end = i + 1;
            while end < len && smallest(b_at(end)) == k {
                end += 1;
            }
        }
        if end - i < 5 {
            for j in i..end {
                put(fxs, fys, j, eval_pieces(pc, b_at(j)));
            }
        } else {
            let f: [(f64, f64); 4] = std::array::from_fn(|j| eval_pieces(pc, b_at(i + j)));
            let diff = |c: fn(&(f64, f64)) -> f64| {
                let v = f.map(|p| c(&p));
                [v[0], v[1] - v[0], v[2] - 2.0 * v[1] + v[0], v[3] - 3.0 * v[2] + 3.0 * v[1] - v[0]]
            };
            let (mut ax, mut ay) = (diff(|p| p.0), diff(|p| p.1));
            for j in i..end {
                put(fxs, fys, j, (ax[0], ay[0]));
                for d in [&mut ax, &mut ay] {
                    d[0] += d[1];
                    d[1] += d[2];
                    d[2] += d[3];
                }
            }
        }
        i = end;
    }
}

/// Barycentric coordinates (b1, b2) of p in triangle t, as b = M·(x, y, 1); b0 = 1 − b1 − b2.
fn barycentric_map(t: [DVec2; 3]) -> Option<[f64; 6]> {
    let (a, b, c) = (t[0], t[1], t[2]);
    let det = cross(a, b, c);
    if det.abs() < 1e-12 {
        return None;
    }
    // b1 = cross(c, a, p) / det, b2 = cross(a, b, p) / det, written as linear functions.
    let lin = |u: DVec2, v: DVec2| {
        // cross(u, v, p) = (v − u) ⊥· (p − u) = (v−u).x (p.y − u.y) − (v−u).y (p.x − u.x)
        let e = v - u;
        [-e.y / det, e.x / det, (e.y * u.x - e.x * u.y) / det]
    };
    let (l1, l2) = (lin(c, a), lin(a, b));
    Some([l1[0], l1[1], l1[2], l2[0], l2[1], l2[2]])
}

/// The Clough–Tocher patch of one triangle: vertex values `f`, vertex gradients `g` (in the
/// destination plane), and `gk` the cross-edge direction parameters (scipy's g[k]).
fn patch(t: [DVec2; 3], f: [f64; 3], g: [DVec2; 3], gk: [f64; 3]) -> Patch {
    let (e12, e23, e31) = (t[1] - t[0], t[2] - t[1], t[0] - t[2]);
    let df12 = g[0].dot(e12);
    let df21 = -g[1].dot(e12);
    let df23 = g[1].dot(e23);
    let df32 = -g[2].dot(e23);
    let df31 = g[2].dot(e31);
    let df13 = -g[0].dot(e31);
    let c3000 = f[0];
    let c2100 = (df12 + 3.0 * c3000) / 3.0;
    let c2010 = (df13 + 3.0 * c3000) / 3.0;
    let c0300 = f[1];
    let c1200 = (df21 + 3.0 * c0300) / 3.0;
    let c0210 = (df23 + 3.0 * c0300) / 3.0;
    let c0030 = f[2];
    let c1020 = (df31 + 3.0 * c0030) / 3.0;
    let c0120 = (df32 + 3.0 * c0030) / 3.0;
    let c2001 = (c2100 + c2010 + c3000) / 3.0;
    let c0201 = (c1200 + c0300 + c0210) / 3.0;
    let c0021 = (c1020 + c0120 + c0030) / 3.0;
    let c0111 = (gk[0] * (-c0300 + 3.0 * c0210 - 3.0 * c0120 + c0030) + (-c0300 + 2.0 * c0210 - c0120 + c0021 + c0201)) / 2.0;
    let c1011 = (gk[1] * (-c0030 + 3.0 * c1020 - 3.0 * c2010 + c3000) + (-c0030 + 2.0 * c1020 - c2010 + c2001 + c0021)) / 2.0;
    let c1101 = (gk[2] * (-c3000 + 3.0 * c2100 - 3.0 * c1200 + c0300) + (-c3000 + 2.0 * c2100 - c1200 + c2001 + c0201)) / 2.0;
    let c1002 = (c1101 + c1011 + c2001) / 3.0;
    let c0102 = (c1101 + c0111 + c0201) / 3.0;
    let c0012 = (c1011 + c0111 + c0021) / 3.0;
    let c0003 = (c1002 + c0102 + c0012) / 3.0;
    [c3000, c2100, c2010, c2001, c1200, c1101, c1020, c1011, c1002, c0300, c0210, c0201, c0120, c0111, c0102, c0030, c0021, c0012, c0003]
}

/// A patch at barycentric coordinates `b` (scipy's extended-coordinate evaluation): the
/// reference `eval_pieces` is checked against.
#[cfg(test)]
fn eval(c: &Patch, b: [f64; 3]) -> f64 {
    let m = b[0].min(b[1]).min(b[2]);
    let (b1, b2, b3, b4) = (b[0] - m, b[1] - m, b[2] - m, 3.0 * m);
    let [c3000, c2100, c2010, c2001, c1200, c1101, c1020, c1011, c1002, c0300, c0210, c0201, c0120, c0111, c0102, c0030, c0021, c0012, c0003] = *c;
    b1 * b1 * b1 * c3000 + 3.0 * b1 * b1 * b2 * c2100 + 3.0 * b1 * b1 * b3 * c2010 + 3.0 * b1 * b1 * b4 * c2001 + 3.0 * b1 * b2 * b2 * c1200
        + 6.0 * b1 * b2 * b4 * c1101 + 3.0 * b1 * b3 * b3 * c1020 + 6.0 * b1 * b3 * b4 * c1011 + 3.0 * b1 * b4 * b4 * c1002 + b2 * b2 * b2 * c0300
        + 3.0 * b2 * b2 * b3 * c0210 + 3.0 * b2 * b2 * b4 * c0201 + 3.0 * b2 * b3 * b3 * c0120 + 6.0 * b2 * b3 * b4 * c0111 + 3.0 * b2 * b4 * b4 * c0102
        + b3 * b3 * b3 * c0030 + 3.0 * b3 * b3 * b4 * c0021 + 3.0 * b3 * b4 * b4 * c0012 + b4 * b4 * b4 * c0003
}

impl<'m> Smooth<'m> {
    pub fn new(mesh: &'m Mesh, src: &[DVec2], dst: &[DVec2]) -> Smooth<'m> {
        let n = dst.len();
        let tris = &mesh.triangles;
        let dst_tris: Vec<[DVec2; 3]> = tris.iter().map(|t| t.map(|i| dst[i as usize])).collect();
        let disp: Vec<DVec2> = (0..n).map(|i| src[i] - dst[i]).collect();
        let moving: Vec<bool> = (0..n).map(|i| src[i] != dst[i]).collect();
        // Vertex gradients of the displacement (x and y components), area-weighted over the
        // vertex's triangles; zero where the anchor holds still.
        let (mut gx, mut gy, mut wsum) = (vec![DVec2::ZERO; n], vec![DVec2::ZERO; n], vec![0.0f64; n]);
        for (t, d) in tris.iter().zip(&dst_tris) {
            let area = cross(d[0], d[1], d[2]);
            if area.abs() < 1e-12 {
                continue;
            }
            // Gradient of the linear interpolant of values v over the triangle.
            let grad = |v: [f64; 3]| {
                let (e1, e2) = (d[1] - d[0], d[2] - d[0]);
                let (dv1, dv2) = (v[1] - v[0], v[2] - v[0]);
                DVec2::new(dv1 * e2.y - dv2 * e1.y, dv2 * e1.x - dv1 * e2.x) / area
            };
            let vx = t.map(|i| disp[i as usize].x);
            let vy = t.map(|i| disp[i as usize].y);
            let (ggx, ggy) = (grad(vx), grad(vy));
            for &i in t {
                let i = i as usize;
                gx[i] += ggx * area.abs();
                gy[i] += ggy * area.abs();
                wsum[i] += area.abs();
            }
        }
        for i in 0..n {
            if moving[i] && wsum[i] > 0.0 {
                gx[i] /= wsum[i];
                gy[i] /= wsum[i];
            } else {
                gx[i] = DVec2::ZERO;
                gy[i] = DVec2::ZERO;
            }
        }
        // Neighbour across each edge: edge k is the one opposite vertex k.
        let mut by_edge: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
        for (ti, t) in tris.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
                by_edge.entry((a.min(b), a.max(b))).or_default().push(ti);
            }
        }
        let mut patches = Vec::with_capacity(tris.len());
        let mut folded = Vec::new();
        for (ti, t) in tris.iter().enumerate() {
            let d = dst_tris[ti];
            let s = t.map(|i| src[i as usize]);
            if cross(s[0], s[1], s[2]) * cross(d[0], d[1], d[2]) <= 0.0 {
                folded.push(ti as u32);
            }
            let still = t.iter().all(|&i| !moving[i as usize]);
            let Some(bary) = barycentric_map(d).filter(|_| !still) else {
                patches.push(None);
                continue;
            };
            let gk: [f64; 3] = std::array::from_fn(|k| {
                let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
                let other = by_edge.get(&(a.min(b), a.max(b))).and_then(|v| v.iter().copied().find(|&o| o != ti));
                let Some(o) = other else { return -0.5 };
                let c2 = (dst_tris[o][0] + dst_tris[o][1] + dst_tris[o][2]) / 3.0;
                // The neighbour's centroid in this triangle's barycentric coordinates.
                let b1 = bary[0] * c2.x + bary[1] * c2.y + bary[2];
                let b2 = bary[3] * c2.x + bary[4] * c2.y + bary[5];
                let c = [1.0 - b1 - b2, b1, b2];
                let (num, den) = match k {
                    0 => (2.0 * c[2] + c[1] - 1.0, 2.0 - 3.0 * c[2] - 3.0 * c[1]),
                    1 => (2.0 * c[0] + c[2] - 1.0, 2.0 - 3.0 * c[0] - 3.0 * c[2]),
                    _ => (2.0 * c[1] + c[0] - 1.0, 2.0 - 3.0 * c[1] - 3.0 * c[0]),
                };
                if den.abs() < 1e-12 { -0.5 } else { num / den }
            });
            let fx = t.map(|i| disp[i as usize].x);
            let fy = t.map(|i| disp[i as usize].y);
            let g3x = t.map(|i| gx[i as usize]);
            let g3y = t.map(|i| gy[i as usize]);
            patches.push(Some((bary, pieces(&patch(d, fx, g3x, gk), &patch(d, fy, g3y, gk)))));
        }
        Smooth { mesh, dst_tris, patches, folded }
    }

    /// The backward map at destination point `p` (the first triangle containing it), if any.
    pub fn map_point(&self, p: DVec2) -> Option<DVec2> {
        for (ti, d) in self.dst_tris.iter().enumerate() {
            let area = cross(d[0], d[1], d[2]);
            if area.abs() < 1e-12 {
                continue;
            }
            let tol = -1e-9 * area.abs();
            let b = [cross(d[1], d[2], p), cross(d[2], d[0], p), cross(d[0], d[1], p)];
            if b.iter().all(|v| v * area.signum() >= tol) {
                return Some(match &self.patches[ti] {
                    None => p,
                    Some((_, pc)) => {
                        let (dx, dy) = eval_pieces(pc, [b[0] / area, b[1] / area, b[2] / area]);
                        p + DVec2::new(dx, dy)
                    }
                });
            }
        }
        None
    }

    /// Render into `out` (holding a copy of the photo): every moving triangle's pixels
    /// resampled through the patches (where folds overlap, the later one shows).
    /// Render the rows `rows.0..rows.1` (the whole frame: `(0, height)`).
    /// The pixels `render` draws (its triangles that move), as an inclusive rectangle in a
    /// `w`×`h` frame (None: none): outside it, the frame is the photo.
    pub fn changed_bounds(&self, w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
        crate::image::pixel_box(self.dst_tris.iter().zip(&self.patches).filter(|(_, p)| p.is_some()).flat_map(|(d, _)| *d), w, h)
    }

    pub fn render(&self, img: &RgbaImage, out: &mut [u8], filter: Filter, rows: (u32, u32)) {
        let w = img.width;
        let stride = w as usize * 4;
        let (mut fxs, mut fys) = (vec![0i32; w as usize], vec![0i32; w as usize]);
        for (ti, d) in self.dst_tris.iter().enumerate() {
            let Some((m, pc)) = &self.patches[ti] else { continue };
            raster_spans_in(*d, self.mesh.outer[ti], w, rows, |y, x0, x1| {
                let len = (x1 - x0 + 1) as usize;
                span_positions(m, pc, x0, y, &mut fxs[..len], &mut fys[..len]);
                let span = &mut out[y as usize * stride + x0 as usize * 4..y as usize * stride + (x1 as usize + 1) * 4];
                // The photo's own pixels where the position is the pixel's own.
                span.copy_from_slice(&img.data()[y as usize * stride + x0 as usize * 4..y as usize * stride + (x1 as usize + 1) * 4]);
                sample_row(img, span, &fxs[..len], &fys[..len], x0, y, filter);
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_mesh() -> (Vec<DVec2>, Mesh) {
        let mut pts = vec![];
        for j in 0..5 {
            for i in 0..5 {
                pts.push(DVec2::new(10.0 + 20.0 * i as f64 + (j % 2) as f64 * 3.0, 10.0 + 20.0 * j as f64));
            }
        }
        let m = Mesh::delaunay(&pts).unwrap();
        (pts, m)
    }

    #[test]
    fn anchors_land_still_triangles_stay_and_the_map_is_c1_across_edges() {
        let (src, mesh) = grid_mesh();
        let mut dst = src.clone();
        dst[12] += DVec2::new(4.0, -3.0); // the centre anchor
        let s = Smooth::new(&mesh, &src, &dst);
        for i in 0..src.len() {
            if let Some(q) = s.map_point(dst[i]) {
                assert!(q.distance(src[i]) < 1e-9, "anchor {i}: {q}");
            }
        }
        // Triangles without the centre anchor are the photo.
        for (ti, t) in mesh.triangles.iter().enumerate() {
            if !t.contains(&12) {
                assert!(s.patches[ti].is_none(), "triangle {ti} moves");
            }
        }
        // Along a line crossing triangle edges near the moved anchor, the derivative changes
        // smoothly: second differences shrink with the step (a crease would keep a jump of
        // the slopes' difference, as piecewise affine does on the same line).
        let y = 47.0;
        let hstep = 0.01;
        let worst = |f: &dyn Fn(f64) -> f64| {
            let mut worst: f64 = 0.0;
            let mut x = 32.0;
            while x < 68.0 {
                worst = worst.max(((f(x + hstep) - f(x)) - (f(x) - f(x - hstep))).abs() / hstep);
                x += hstep;
            }
            worst
        };
        let smooth = worst(&|x| s.map_point(DVec2::new(x, y)).unwrap().x);
        let pw = crate::piecewise::Piecewise::new(&mesh, &src, &dst, 200, 200);
        let crease = worst(&|x| pw.map_point(DVec2::new(x, y)).unwrap().x);
        assert!(smooth < 0.005, "smooth: the slope jumps by {smooth}");
        assert!(crease > 0.05, "piecewise: {crease} (the line should cross creases)");
    }

    #[test]
    fn the_pixel_loops_pieces_are_the_patch() {
        let t = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 1.0), DVec2::new(3.0, 9.0)];
        let g = [DVec2::new(0.3, -0.2), DVec2::new(-0.7, 0.4), DVec2::new(0.1, 0.9)];
        let px = patch(t, [1.0, -2.0, 0.5], g, [0.2, -0.4, 0.1]);
        let py = patch(t, [0.3, 0.7, -1.5], [g[2], g[0], g[1]], [0.2, -0.4, 0.1]);
        let pc = pieces(&px, &py);
        let mut rnd = crate::resample::xorshift(5);
        for _ in 0..1000 {
            let (a, b) = ((rnd() % 1000) as f64 / 1000.0, (rnd() % 1000) as f64 / 1000.0);
            let bb = if a + b <= 1.0 { [1.0 - a - b, a, b] } else { [a + b - 1.0, 1.0 - b, 1.0 - a] };
            let (x, y) = eval_pieces(&pc, bb);
            assert!((x - eval(&px, bb)).abs() < 1e-12 && (y - eval(&py, bb)).abs() < 1e-12, "at {bb:?}");
        }
    }

    #[test]
    fn rows_stepped_by_forward_differences_are_the_patches_pixel_by_pixel() {
        let (src, mesh) = grid_mesh();
        let mut rnd = crate::resample::xorshift(11);
        let dst: Vec<DVec2> = src.iter().map(|p| *p + DVec2::new((rnd() % 700) as f64 / 100.0 - 3.5, (rnd() % 700) as f64 / 100.0 - 3.5)).collect();
        let s = Smooth::new(&mesh, &src, &dst);
        let mut checked = 0;
        for (m, pc) in s.patches.iter().flatten() {
            for y in [3u32, 17, 40, 66, 90] {
                let (mut fx, mut fy) = (vec![0i32; 120], vec![0i32; 120]);
                span_positions(m, pc, 0, y, &mut fx, &mut fy);
                for x in 0..120usize {
                    let (b1, b2) = (m[0] * x as f64 + m[1] * y as f64 + m[2], m[3] * x as f64 + m[4] * y as f64 + m[5]);
                    let (dx, dy) = eval_pieces(pc, [1.0 - b1 - b2, b1, b2]);
                    let (ex, ey) = (((x as f64 + dx) * 256.0 + 0.5) as i32, ((y as f64 + dy) * 256.0 + 0.5) as i32);
                    assert!((fx[x] - ex).abs() <= 1 && (fy[x] - ey).abs() <= 1, "row {y}, x {x}: {} {} against {ex} {ey}", fx[x], fy[x]);
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000);
    }

    #[test]
    fn an_affine_motion_is_reproduced_exactly() {
        let (src, mesh) = grid_mesh();
        // Every anchor moves (none still): a shear and a shift, reproduced exactly.
        let dst: Vec<DVec2> = src.iter().map(|p| DVec2::new(p.x * 1.05 + 0.1 * p.y + 2.0, p.y * 0.97 - 1.0)).collect();
        let s = Smooth::new(&mesh, &src, &dst);
        for p in [DVec2::new(40.0, 40.0), DVec2::new(63.3, 71.7), DVec2::new(25.0, 55.0)] {
            let q = s.map_point(p).unwrap();
            // Inverse of the forward map.
            let y = (p.y + 1.0) / 0.97;
            let x = (p.x - 0.1 * y - 2.0) / 1.05;
            assert!(q.distance(DVec2::new(x, y)) < 1e-9, "at {p}: {q}");
        }
    }
}

#[cfg(test)]
mod c1_check {
    use super::*;

    #[test]
    fn two_patches_meet_with_one_slope_for_any_gradients() {
        // T0 = (a, b, c) and T1 = (d, c, b) share the edge b–c (opposite a in T0, d in T1).
        // The astronaut's mouth corner after Find face: a sliver (inner-lip corner, lower
        // lip, outer corner) beside a large triangle; with curvature that strong inside
        // the sliver the slopes are compared very close to the edge.
        let (a, b, c, d) = (DVec2::new(199.31425833333333, 138.152875), DVec2::new(207.4283, 148.63701666666668), DVec2::new(197.37016666666665, 137.06756666666666), DVec2::new(189.21296, 157.13364));
        let f = [1.0, -2.0, 0.5, 3.0]; // at a, b, c, d
        let g = [DVec2::new(0.3, -0.2), DVec2::new(-0.7, 0.4), DVec2::new(0.1, 0.9), DVec2::new(-0.5, -0.3)];
        let t0 = [a, b, c];
        let t1 = [d, c, b];
        let bm0 = barycentric_map(t0).unwrap();
        let bm1 = barycentric_map(t1).unwrap();
        let cen = |t: [DVec2; 3]| (t[0] + t[1] + t[2]) / 3.0;
        let gk_of = |bm: [f64; 6], other: DVec2, k: usize| {
            let b1 = bm[0] * other.x + bm[1] * other.y + bm[2];
            let b2 = bm[3] * other.x + bm[4] * other.y + bm[5];
            let c = [1.0 - b1 - b2, b1, b2];
            match k {
                0 => (2.0 * c[2] + c[1] - 1.0) / (2.0 - 3.0 * c[2] - 3.0 * c[1]),
                1 => (2.0 * c[0] + c[2] - 1.0) / (2.0 - 3.0 * c[0] - 3.0 * c[2]),
                _ => (2.0 * c[1] + c[0] - 1.0) / (2.0 - 3.0 * c[1] - 3.0 * c[0]),
            }
        };
        let p0 = patch(t0, [f[0], f[1], f[2]], [g[0], g[1], g[2]], [gk_of(bm0, cen(t1), 0), -0.5, -0.5]);
        let p1 = patch(t1, [f[3], f[2], f[1]], [g[3], g[2], g[1]], [gk_of(bm1, cen(t0), 0), -0.5, -0.5]);
        let at = |p: &Patch, bm: [f64; 6], q: DVec2| {
            let b1 = bm[0] * q.x + bm[1] * q.y + bm[2];
            let b2 = bm[3] * q.x + bm[4] * q.y + bm[5];
            eval(p, [1.0 - b1 - b2, b1, b2])
        };
        let n = (c - b).perp().normalize(); // points away from a? check sign below
        let side = if (a - b).dot(n) < 0.0 { 1.0 } else { -1.0 }; // +n goes into T1
        for s in [0.2, 0.5, 0.8] {
            let m = b + (c - b) * s;
            let h = 1e-6;
            let v0 = at(&p0, bm0, m);
            let v1 = at(&p1, bm1, m);
            assert!((v0 - v1).abs() < 1e-9, "values differ at {s}: {v0} {v1}");
            let slope0 = (v0 - at(&p0, bm0, m - n * side * h)) / h;
            let slope1 = (at(&p1, bm1, m + n * side * h) - v1) / h;
            assert!((slope0 - slope1).abs() < 1e-3, "slopes differ at {s}: {slope0} {slope1}");
        }
    }
}

