//! Piecewise affine warp (the paper's "linear piecewise polynomial"); each triangle's map
//! as its spans step it is `span_map.rs`.
//!
//! The source anchors' Delaunay mesh is carried to the destination positions; each
//! destination triangle is rasterised (`raster.rs`, exactly: two triangles that share an
//! edge never both claim a pixel, and never both miss one) and every output pixel is mapped
//! through that triangle's inverse affine map into the source (backward mapping, so no
//! holes). Pixels outside every destination triangle keep the source pixel (identity),
//! which with the default corner pins means none.

use crate::image::RgbaImage;
use crate::mesh::Mesh;
use crate::raster::{raster_spans_in, RowSpans};
use crate::resample::{sample_span, sample_span_inside, Filter};
use glam::DVec2;

mod span_map;
use span_map::SpanMap;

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

/// The warp for one destination pose of a fixed mesh (borrowed: a frame copies none of it).
pub struct Piecewise<'m> {
    mesh: &'m Mesh,
    /// The rows drawn (a band of the frame; all of them unless `in_rows` says otherwise).
    rows: (u32, u32),
    /// Destination → source map per triangle; None where the destination triangle is degenerate.
    affines: Vec<Option<Affine>>,
    dst_tris: Vec<[DVec2; 3]>,
    /// Triangles whose three vertices did not move: their pixels are the photo's.
    still: Vec<bool>,
    /// Triangles whose destination orientation is flipped (or collapsed) relative to the source.
    pub folded: Vec<u32>,
    /// Whether the destination triangles cover the whole frame (see [`covers_frame`]) and
    /// mostly move: then every output pixel is written by a triangle (exactly one without
    /// folds) and no copy of the photo goes underneath.
    covers: bool,
    /// The still triangles' area in pixels (what `render` copies from the photo when it covers).
    still_area: f64,
    /// Per triangle, its map as its spans step it (see `SpanMap`), found once per frame
    /// (a triangle is drawn band by band); None where it is degenerate.
    spans: Vec<Option<SpanMap>>,
}


impl<'m> Piecewise<'m> {
    /// The warp taking `src` to `dst` through `mesh`, for a `w`×`h` frame.
    pub fn new(mesh: &'m Mesh, src: &[DVec2], dst: &[DVec2], w: u32, h: u32) -> Piecewise<'m> {
        let mut affines = Vec::with_capacity(mesh.triangles.len());
        let mut dst_tris = Vec::with_capacity(mesh.triangles.len());
        let mut folded = Vec::new();
        let mut still = Vec::with_capacity(mesh.triangles.len());
        // A destination triangle too thin for an affine map is skipped; covering needs none.
        let mut all_maps = true;
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let s = tri.map(|i| src[i as usize]);
            let d = tri.map(|i| dst[i as usize]);
            still.push(s == d);
            let area_s = cross(s[0], s[1], s[2]);
            let area_d = cross(d[0], d[1], d[2]);
            if area_s * area_d <= 0.0 {
                folded.push(t as u32);
            }
            let affine = Affine::from_triangles(d, s);
            all_maps &= affine.is_some();
            affines.push(affine);
            dst_tris.push(d);
        }
        // Copying the still triangles row span by row span beats one copy of the whole photo
        // only while they are a small part of the frame.
        let still_area: f64 = dst_tris.iter().zip(&still).filter(|(_, &s)| s).map(|(d, _)| cross(d[0], d[1], d[2]).abs() / 2.0).sum();
        let mostly_moving = still_area < 0.25 * w as f64 * h as f64;
        let covers = mostly_moving && all_maps && covers_frame(src, dst, w, h);
        let spans = affines.iter().zip(&dst_tris).map(|(a, d)| a.as_ref().map(|a| SpanMap::new(a, d, w, h))).collect();
        Piecewise { mesh, rows: (0, h), affines, dst_tris, still, folded, covers, still_area, spans }
    }

    /// Draw only the rows `lo..hi` (the rest of `out` is left as it is).
    pub fn in_rows(mut self, lo: u32, hi: u32) -> Self {
        self.rows = (lo.min(hi), hi.min(self.rows.1));
        self
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.mesh.triangles
    }

    /// Whether `render` writes every pixel, with no copy of the photo underneath (the
    /// triangles cover the frame and most of it moves).
    pub fn covers(&self) -> bool {
        self.covers
    }

    /// The still triangles' area in pixels.
    pub fn still_area(&self) -> f64 {
        self.still_area
    }

    /// Render into `out` (RGBA, same size as `img`): the photo where nothing moves, then the
    /// moving triangles in order (where folds overlap, the later one shows). When the
    /// triangles cover the frame, the photo goes only under the still triangles, row span
    /// by row span; otherwise (pins off, anchors on the frame's edge) it is copied whole
    /// first, so pixels outside every triangle keep it, and still triangles cost nothing.
    pub fn render(&self, img: &RgbaImage, out: &mut [u8], filter: Filter) {
        let w = img.width;
        let stride = w as usize * 4;
        if !self.covers {
            let band = self.rows.0 as usize * stride..self.rows.1 as usize * stride;
            out[band.clone()].copy_from_slice(&img.data()[band]);
        } else {
            for ((d, outer), _) in self.dst_tris.iter().zip(&self.mesh.outer).zip(&self.still).filter(|(_, &s)| s) {
                raster_spans_in(*d, *outer, w, self.rows, |y, x0, x1| {
                    let r = y as usize * stride + x0 as usize * 4..y as usize * stride + (x1 as usize + 1) * 4;
                    out[r.clone()].copy_from_slice(&img.data()[r]);
                });
            }
        }
        self.draw_moving(img, out, filter);
    }

    /// The moving triangles, in order, band of rows by band of rows: a band's rows of the
    /// photo and of the frame stay in the cache while every triangle crossing it draws its
    /// spans there (one triangle at a time down the whole frame reads and writes a new
    /// stretch of memory every row: on a 12×12 grid at 1024² that was most of the time).
    /// Within a band the triangles keep their order, so where folds overlap the later one
    /// still shows: the same pixels. Where no two triangles share a pixel (they cover the
    /// frame and none folds, so each pixel is exactly one's), they go left to right instead,
    /// by their centroids: each then starts beside the one before it, in the rows of the
    /// photo and of the frame the cache holds (a 12×12 wave at 1024², bilinear: 7–15 %
    /// faster than in the mesh's order, frames alternated in one engine; bicubic 4–6 %).
    fn draw_moving(&self, img: &RgbaImage, out: &mut [u8], filter: Filter) {
        const BAND: u32 = 16;
        // Each moving triangle with its rows and its centroid's x (3×).
        let mut spans: Vec<(usize, i64, i64, f64)> = (0..self.dst_tris.len())
            .filter(|&t| !self.still[t] && self.affines[t].is_some())
            .map(|t| {
                let d = &self.dst_tris[t];
                let lo = d.iter().map(|p| p.y).fold(f64::MAX, f64::min).floor() as i64;
                let hi = d.iter().map(|p| p.y).fold(f64::MIN, f64::max).ceil() as i64;
                (t, lo, hi, d.iter().map(|p| p.x).sum::<f64>())
            })
            .collect();
        if self.covers && self.folded.is_empty() {
            spans.sort_by(|a, b| a.3.total_cmp(&b.3));
        }
        // Each triangle's rows, set up once and handed out band by band.
        let w = img.width;
        let mut rows: Vec<Option<RowSpans>> = spans.iter().map(|&(t, ..)| RowSpans::new(self.dst_tris[t], self.mesh.outer[t], w, self.rows)).collect();
        let (first, last) = self.rows;
        let mut y = first;
        while y < last {
            let band = (y, (y + BAND).min(last));
            for (&(t, lo, hi, _), r) in spans.iter().zip(rows.iter_mut()) {
                let Some(r) = r else { continue };
                if hi >= band.0 as i64 && lo < band.1 as i64 {
                    self.draw_rows(t, r, band.1, img, out, filter, |_, _, _| {});
                }
            }
            y = band.1;
        }
    }

    /// Render into `out` that already holds the photo: only the moving triangles, in order
    /// (what `render` draws over the photo's pixels, so the same frame).
    pub fn render_over_photo(&self, img: &RgbaImage, out: &mut [u8], filter: Filter) {
        self.draw_moving(img, out, filter);
    }

    /// The pixels the moving triangles cover, as an inclusive rectangle clipped to the
    /// `w`×`h` frame (None: nothing moves there): outside it, `render` gives the photo.
    pub fn moving_bounds(&self, w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
        crate::image::pixel_box(self.dst_tris.iter().zip(&self.still).filter(|(_, &s)| !s).flat_map(|(d, _)| *d), w, h)
    }

    /// Draw triangle `t` over `out`: through its map when it moves, as the photo when it is
    /// still (nothing when its destination is degenerate); `span` hears every pixel row drawn.
    fn draw(&self, t: usize, img: &RgbaImage, out: &mut [u8], filter: Filter, span: impl FnMut(u32, u32, u32)) {
        self.draw_in(t, self.rows, img, out, filter, span)
    }

    /// `draw`, in the rows `rows` only (within this warp's own).
    fn draw_in(&self, t: usize, rows: (u32, u32), img: &RgbaImage, out: &mut [u8], filter: Filter, span: impl FnMut(u32, u32, u32)) {
        if let Some(mut r) = RowSpans::new(self.dst_tris[t], self.mesh.outer[t], img.width, rows) {
            self.draw_rows(t, &mut r, rows.1, img, out, filter, span);
        }
    }

    /// `draw` of triangle `t`, the rows `r` hands out up to row `end`.
    #[inline(always)]
    fn draw_rows(&self, t: usize, r: &mut RowSpans, end: u32, img: &RgbaImage, out: &mut [u8], filter: Filter, mut span: impl FnMut(u32, u32, u32)) {
        let stride = img.width as usize * 4;
        let Some(SpanMap { m, inside }) = self.spans[t] else { return };
        let inside = inside[filter as usize];
        let still = self.still[t];
        r.until(end, |y, x0, x1| {
            span(y, x0, x1);
            let r = y as usize * stride + x0 as usize * 4..y as usize * stride + (x1 as usize + 1) * 4;
            if still {
                out[r.clone()].copy_from_slice(&img.data()[r]);
            } else {
                let (x, yy) = (x0 as i64, y as i64);
                let (ax, ay) = (m[0] * x + m[1] * yy + m[2], m[3] * x + m[4] * yy + m[5]);
                if inside {
                    sample_span_inside(img, &mut out[r], ax, ay, m[0], m[3], filter);
                } else {
                    sample_span(img, &mut out[r], ax, ay, m[0], m[3], filter);
                }
            }
        });
    }

    /// Render only the triangles marked in `which` (over what `out` holds): the moving ones
    /// through their maps, the still ones as the photo. Returns, per marked triangle, the
    /// pixel rows it covered, as (y, x0, x1) spans, so a caller can tell which pixels it drew.
    pub fn render_triangles(&self, img: &RgbaImage, out: &mut [u8], filter: Filter, which: &[bool]) -> Vec<(u32, u32, u32)> {
        let mut drawn = Vec::new();
        for t in (0..self.dst_tris.len()).filter(|&t| which.get(t).copied().unwrap_or(false)) {
            self.draw(t, img, out, filter, |y, x0, x1| drawn.push((y, x0, x1)));
        }
        drawn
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

/// Whether a piecewise map with these vertices covers the `w`×`h` frame: the four corners
/// are vertices, every vertex on the frame's edge stays where it is, and every other vertex
/// is strictly inside the frame before and after. The mesh then spans the frame and its map
/// leaves the frame's boundary where it is, so it has degree one: every point of the frame
/// is covered by one more destination triangle that keeps its source orientation than by
/// flipped ones, hence by at least one (exactly one without folds). The rasteriser decides
/// pixel centres as if nudged off every edge, and keeps centres on the boundary for its
/// outer edges, so every pixel is drawn, by exactly one triangle when nothing folds.
pub fn covers_frame(src: &[DVec2], dst: &[DVec2], w: u32, h: u32) -> bool {
    if w < 2 || h < 2 || src.len() != dst.len() {
        return false;
    }
    let (xm, ym) = ((w - 1) as f64, (h - 1) as f64);
    let corners = [DVec2::new(0.0, 0.0), DVec2::new(xm, 0.0), DVec2::new(xm, ym), DVec2::new(0.0, ym)];
    let strictly_inside = |p: DVec2| p.x > 0.0 && p.x < xm && p.y > 0.0 && p.y < ym;
    let on_edge = |p: DVec2| (p.x == 0.0 || p.x == xm) && (0.0..=ym).contains(&p.y) || (p.y == 0.0 || p.y == ym) && (0.0..=xm).contains(&p.x);
    corners.iter().all(|c| src.iter().zip(dst).any(|(s, d)| s == c && d == c))
        && src.iter().zip(dst).all(|(&s, &d)| if on_edge(s) { s == d } else { strictly_inside(s) && strictly_inside(d) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangles_drawn_left_to_right_give_the_pixels_of_the_mesh_order() {
        // A covering mesh that does not fold is drawn in the order of its triangles' centroids;
        // each pixel is one triangle's, so the frame is the one drawn triangle by triangle in
        // the mesh's order (`render_triangles`, over the photo), for every filter.
        let (w, h) = (160u32, 120u32);
        let px: Vec<u8> = (0..w * h).flat_map(|i| [(i * 7 % 251) as u8, (i * 13 % 241) as u8, (i / 3 % 256) as u8, 255]).collect();
        let img = RgbaImage::new(w, h, px).unwrap();
        let (xm, ym) = ((w - 1) as f64, (h - 1) as f64);
        let mut src = vec![DVec2::new(0.0, 0.0), DVec2::new(xm, 0.0), DVec2::new(xm, ym), DVec2::new(0.0, ym)];
        let mut dst = src.clone();
        for j in 1..6 {
            for i in 1..8 {
                let p = DVec2::new(i as f64 * xm / 8.0, j as f64 * ym / 6.0);
                src.push(p);
                dst.push(p + DVec2::new(3.0 * (j as f64 + i as f64 * 0.7).sin(), 2.5 * (i as f64 * 1.3 - j as f64).cos()));
            }
        }
        let mesh = Mesh::delaunay(&src).unwrap();
        let pw = Piecewise::new(&mesh, &src, &dst, w, h);
        assert!(pw.covers() && pw.folded.is_empty(), "the pose must cover the frame without folds");
        for f in Filter::ALL {
            let mut sorted = img.data().to_vec();
            pw.render(&img, &mut sorted, f);
            let mut ordered = img.data().to_vec();
            let all = vec![true; pw.triangles().len()];
            pw.render_triangles(&img, &mut ordered, f, &all);
            assert!(sorted == ordered, "{f:?}: {} bytes differ", sorted.iter().zip(&ordered).filter(|(a, b)| a != b).count());
            assert!(sorted != img.data(), "{f:?}: nothing moved");
        }
    }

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
}
