//! Rendering an RBF backward map exactly: every Gaussian is evaluated at every pixel of its
//! support (separably: one exponential per column and per row of its box, one multiply-add
//! per pixel), so the rendered map is the fitted map to within the tails left out (each
//! below `TAIL_PX`), everywhere, whatever the sigmas. (It replaced a coarse grid with
//! bicubic interpolation whose error check, at probe points between nodes, missed sigmas
//! of 3–5 px: 0.33 px off on Happy, 1 px on a wink, where 0.05 was promised.)
//!
//! Pixels outside every Gaussian's support (with an identity affine part) are copied, not
//! resampled; folds are found per pixel from the map's finite differences.

use crate::image::RgbaImage;
use crate::mesh::Mesh;
use crate::piecewise::Piecewise;
use crate::raster::raster_spans_in;
use crate::rbf::RbfField;
use crate::resample::{sample_row, Filter};
use glam::DVec2;

/// The sigmas of a frame: an anchor that holds still in this pose keeps its Gaussian no
/// wider than the narrowest moving anchor's. It is there to hold its point, not to carry
/// motion: a wide still Gaussian spreads the face's motion into hair, neck and collar
/// (measured on the astronaut's Find-face layout: 12–36 % of the pixels an expression
/// changed lay beyond 3 σ of every moved anchor; 0.3–2.2 % with this cap and sigma by
/// region).
pub fn still_sigmas(src: &[DVec2], dst: &[DVec2], sigma: &[f64]) -> Vec<f64> {
    let cap = (0..src.len()).filter(|&i| src[i] != dst[i]).map(|i| sigma[i]).fold(f64::INFINITY, f64::min);
    (0..src.len()).map(|i| if src[i] == dst[i] { sigma[i].min(cap) } else { sigma[i] }).collect()
}

/// Where an RBF frame folds over (a lid closing onto the lower lid, lips pressed
/// together: anchors converging faster than a Gaussian can follow), the triangles of the
/// piecewise mesh that hold fold pixels are drawn by the piecewise map instead, which
/// collapses the closing region rather than pulling it through itself (the iris is
/// covered by the lid, not repeated in rings), provided the pose folds no triangle of the
/// mesh (an anchor dragged through another folds whatever draws it: the RBF frame and its
/// report stay). Returns the fold pixels left and how many triangles were redrawn.
pub fn redraw_folds_piecewise(mesh: &Mesh, field: &RbfField, src: &[DVec2], dst: &[DVec2], img: &RgbaImage, out: &mut [u8], fold_mask: &mut [u8], filter: Filter, rows: (u32, u32)) -> (u32, u32, Option<(u32, u32, u32, u32)>) {
    let (w, h) = (img.width, img.height);
    // Every fold mark lies in this box: the triangles and the count look nowhere else (a
    // whole-frame scan of the mask per triangle cost 0.7 ms of a 5 ms frame at 1024²).
    let Some(marks) = marked_box(fold_mask, w, rows) else { return (0, 0, None) };
    let count = |m: &[u8]| {
        let (x0, y0, x1, y1) = marks;
        (y0..=y1).map(|y| m[(y * w + x0) as usize..=(y * w + x1) as usize].iter().map(|&v| (v != 0) as u32).sum::<u32>()).sum::<u32>()
    };
    let pw = Piecewise::new(mesh, src, dst, w, h).in_rows(rows.0, rows.1);
    if !pw.folded.is_empty() {
        return (count(fold_mask), 0, None);
    }
    // Triangles with a fold pixel among their pixels (only the marks' rows are rasterised).
    let which: Vec<bool> = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            let mut hit = false;
            raster_spans_in(tri.map(|i| dst[i as usize]), mesh.outer[t], w, (marks.1, marks.3 + 1), |y, x0, x1| {
                let (x0, x1) = (x0.max(marks.0), x1.min(marks.2));
                let row = y as usize * w as usize;
                hit = hit || (x0 <= x1 && fold_mask[row + x0 as usize..=row + x1 as usize].iter().any(|&m| m != 0));
            });
            hit
        })
        .collect();
    let which = grow_past_seams(mesh, dst, field, &pw, which);
    let mut drawn: Option<(u32, u32, u32, u32)> = None;
    for (y, x0, x1) in pw.render_triangles(img, out, filter, &which) {
        let row = y as usize * w as usize;
        fold_mask[row + x0 as usize..=row + x1 as usize].fill(0);
        drawn = Some(drawn.map_or((x0, y, x1, y), |(a, b, c, d)| (a.min(x0), b.min(y), c.max(x1), d.max(y))));
    }
    (count(fold_mask), which.iter().filter(|&&b| b).count() as u32, drawn)
}

/// The box (inclusive) holding every nonzero byte of the `w`-wide `mask` in `rows`; None if
/// none. Rows are tested eight bytes at a time.
fn marked_box(mask: &[u8], w: u32, rows: (u32, u32)) -> Option<(u32, u32, u32, u32)> {
    let w = w as usize;
    let mut found: Option<(u32, u32, u32, u32)> = None;
    for y in rows.0 as usize..rows.1 as usize {
        let row = &mask[y * w..(y + 1) * w];
        let (words, rest) = row.split_at(w - w % 8);
        let any = words.chunks_exact(8).any(|c| u64::from_ne_bytes(c.try_into().unwrap()) != 0) || rest.iter().any(|&m| m != 0);
        if !any {
            continue;
        }
        let first = row.iter().position(|&m| m != 0).unwrap_or(0) as u32;
        let last = row.iter().rposition(|&m| m != 0).unwrap_or(0) as u32;
        let y = y as u32;
        found = Some(found.map_or((first, y, last, y), |(a, b, c, _)| (a.min(first), b, c.max(last), y)));
    }
    found
}

/// Where the piecewise map and the RBF map differ by more than this (px) along an edge of the
/// redrawn region, a seam would show (a lid's outer corner tore into a white wedge).
const SEAM_PX: f64 = 0.25;
const ROUNDS: usize = 4;

/// The redrawn triangles, grown across every edge along which the two maps disagree by more
/// than `SEAM_PX` (the neighbour is redrawn too), a few rounds at most. Where they agree the
/// region stays as it is, so the RBF frame keeps its locality elsewhere.
fn grow_past_seams(mesh: &Mesh, dst: &[DVec2], field: &RbfField, pw: &Piecewise, mut which: Vec<bool>) -> Vec<bool> {
    let mut by_edge: std::collections::HashMap<(u32, u32), Vec<usize>> = std::collections::HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    for _ in 0..ROUNDS {
        let mut grown = false;
        let mut next = which.clone();
        for (edge, ts) in &by_edge {
            let (inside, outside): (Vec<usize>, Vec<usize>) = ts.iter().partition(|&&t| which[t]);
            if inside.is_empty() || outside.is_empty() {
                continue;
            }
            let (a, b) = (dst[edge.0 as usize], dst[edge.1 as usize]);
            let seam = [0.25, 0.5, 0.75].iter().any(|&s| {
                let p = a + (b - a) * s;
                pw.map_point(p).is_some_and(|q| q.distance(field.map_point(p)) > SEAM_PX)
            });
            if seam {
                for &t in &outside {
                    next[t] = true;
                }
                grown = true;
            }
        }
        which = next;
        if !grown {
            break;
        }
    }
    which
}

/// Gaussian tails below this displacement (px) are left out: the rendered map is within a
/// few of these of the exact one (the tails of the few Gaussians that overlap there).
pub const TAIL_PX: f64 = 1.0 / 512.0;

/// Inclusive pixel box.
type Box = (usize, usize, usize, usize);

/// Where Gaussian `i` displaces by at least `TAIL_PX`, clipped to the frame; None if nowhere.
fn reach(f: &RbfField, i: usize, w: usize, h: usize) -> Option<Box> {
    let wmax = f.wx[i].abs().max(f.wy[i].abs());
    if wmax < TAIL_PX {
        return None;
    }
    // Nothing beyond the taper's end (3σ), and tails under TAIL_PX are left out.
    let r = f.sigma[i] * (2.0 * (wmax / TAIL_PX).ln()).sqrt().min(crate::rbf::TAPER_TO);
    let c = f.centers[i];
    let (x0, x1) = ((c.x - r).floor().max(0.0), (c.x + r).ceil().min(w as f64 - 1.0));
    let (y0, y1) = ((c.y - r).floor().max(0.0), (c.y + r).ceil().min(h as f64 - 1.0));
    (x0 <= x1 && y0 <= y1).then_some((x0 as usize, y0 as usize, x1 as usize, y1 as usize))
}

/// The box where the map differs from the affine part (the union of the Gaussians'
/// reach), or the whole frame when the affine part is not the identity; None when
/// nothing moves.
fn support(f: &RbfField, w: usize, h: usize) -> Option<Box> {
    let identity = f.affine.m == [1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    if !identity {
        return Some((0, 0, w - 1, h - 1));
    }
    (0..f.centers.len()).filter_map(|i| reach(f, i, w, h)).reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3)))
}

/// The Gaussian part over box `b`, row-major (x, y displacement per pixel).
fn displacement(f: &RbfField, w: usize, h: usize, b: Box) -> (Vec<f32>, Vec<f32>) {
    let (bw, bh) = (b.2 - b.0 + 1, b.3 - b.1 + 1);
    let (mut dx, mut dy) = (vec![0f32; bw * bh], vec![0f32; bw * bh]);
    let (mut ex, mut qx) = (vec![0f32; bw], vec![0f32; bw]);
    const INNER: f64 = crate::rbf::TAPER_FROM * crate::rbf::TAPER_FROM;
    const OUTER: f64 = crate::rbf::TAPER_TO * crate::rbf::TAPER_TO;
    for i in 0..f.centers.len() {
        let Some((x0, y0, x1, y1)) = reach(f, i, w, h) else { continue };
        let (x0, y0, x1, y1) = (x0.max(b.0), y0.max(b.1), x1.min(b.2), y1.min(b.3));
        if x0 > x1 || y0 > y1 {
            continue;
        }
        let (c, s2) = (f.centers[i], f.sigma[i] * f.sigma[i]);
        let k = 0.5 / s2;
        for x in x0..=x1 {
            let d = x as f64 - c.x;
            ex[x - b.0] = (-d * d * k).exp() as f32;
            qx[x - b.0] = (d * d / s2) as f32;
        }
        // The columns of a row within `q` (in r²/σ²) of the centre, clipped to x0..=x1
        // (empty: lo > hi).
        let within = |q: f64, qy: f64| {
            let half = ((q - qy).max(0.0) * s2).sqrt();
            let (lo, hi) = ((c.x - half).ceil().max(x0 as f64), (c.x + half).floor().min(x1 as f64));
            if qy <= q && lo <= hi { (lo as usize, hi as usize) } else { (x1 + 1, x1) }
        };
        for y in y0..=y1 {
            let d = y as f64 - c.y;
            let qy = d * d / s2;
            // Beyond 3σ the taper is 0: nothing to add.
            let (lo3, hi3) = within(OUTER, qy);
            if lo3 > hi3 {
                continue;
            }
            let ey = (-d * d * k).exp();
            let (ax, ay) = ((f.wx[i] * ey) as f32, (f.wy[i] * ey) as f32);
            let row = (y - b.1) * bw;
            // Within 2σ the Gaussian is untapered: one multiply-add per pixel there; the
            // columns either side (to 3σ) get the taper, branch-free in f32 (vectorised).
            let (lo, hi) = within(INNER, qy);
            let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi3 + 1, hi3) };
            let qyf = qy as f32;
            let mut tapered = |from: usize, to: usize| {
                if from >= to {
                    return;
                }
                let (j0, j1) = (from - b.0, to - b.0);
                let (rx, ry) = (&mut dx[row + j0..row + j1], &mut dy[row + j0..row + j1]);
                for (((px, py), &e), &q) in rx.iter_mut().zip(ry.iter_mut()).zip(&ex[j0..j1]).zip(&qx[j0..j1]) {
                    let e = e * taper_f32(q + qyf);
                    *px += ax * e;
                    *py += ay * e;
                }
            };
            tapered(lo3, lo.min(hi3 + 1));
            tapered((hi + 1).max(lo3), hi3 + 1);
            if lo <= hi {
                let (rx, ry) = (&mut dx[row + lo - b.0..=row + hi - b.0], &mut dy[row + lo - b.0..=row + hi - b.0]);
                for ((px, py), e) in rx.iter_mut().zip(ry.iter_mut()).zip(&ex[lo - b.0..=hi - b.0]) {
                    *px += ax * e;
                    *py += ay * e;
                }
            }
        }
    }
    (dx, dy)
}

/// `rbf::taper` in f32 without branches (the loop above vectorises): the same quintic,
/// with `s` clamped to 0…1 (so 1 inside 2σ and 0 beyond 3σ).
#[inline(always)]
fn taper_f32(q: f32) -> f32 {
    const A: f32 = (crate::rbf::TAPER_FROM * crate::rbf::TAPER_FROM) as f32;
    const B: f32 = (crate::rbf::TAPER_TO * crate::rbf::TAPER_TO) as f32;
    // Comparisons and selects (wasm's pmin/pmax), not f32::max/min, whose NaN rules cost
    // extra instructions per lane.
    let s = (q - A) * (1.0 / (B - A));
    let s = if s > 0.0 { s } else { 0.0 };
    let s = if s < 1.0 { s } else { 1.0 };
    1.0 - s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// The box's size when the map is rendered exactly (the benchmark's "field" stage): the
/// number of pixels whose displacement is evaluated.
pub fn field_pixels(f: &RbfField, w: usize, h: usize) -> usize {
    support(f, w, h).map_or(0, |b| {
        let _ = displacement(f, w, h, b);
        (b.2 - b.0 + 1) * (b.3 - b.1 + 1)
    })
}

/// The largest distance (px, per axis) between the source positions `render` uses (on the
/// resampler's 1/256 px grid) and the exact fitted map, over every pixel of the support box
/// (outside it every Gaussian is under `TAIL_PX`). A check for tests and the benchmark.
pub fn max_map_error(f: &RbfField, w: usize, h: usize) -> f64 {
    let Some(b) = support(f, w, h) else { return 0.0 };
    let (dx, dy) = displacement(f, w, h, b);
    let (a, bw) = (f.affine.m, b.2 - b.0 + 1);
    let mut worst = 0.0f64;
    for y in b.1..=b.3 {
        let (yf, row) = (y as f64, (y - b.1) * bw);
        let (sx0, sy0) = (a[0] * b.0 as f64 + a[1] * yf + a[2], a[3] * b.0 as f64 + a[4] * yf + a[5]);
        let (ax0, ay0) = ((sx0 * 256.0).floor(), (sy0 * 256.0).floor());
        let (fx0, fy0) = ((sx0 * 256.0 - ax0) as f32 + 0.5, (sy0 * 256.0 - ay0) as f32 + 0.5);
        let (adx, ady) = ((a[0] * 256.0) as f32, (a[3] * 256.0) as f32);
        for i in 0..bw {
            let k = i as f32;
            // As `render` computes them.
            let fx = (ax0 + (fx0 + adx * k + dx[row + i] * 256.0).floor() as f64) / 256.0;
            let fy = (ay0 + (fy0 + ady * k + dy[row + i] * 256.0).floor() as f64) / 256.0;
            let q = f.map_point(glam::DVec2::new((b.0 + i) as f64, yf));
            worst = worst.max((fx - q.x).abs()).max((fy - q.y).abs());
        }
    }
    worst
}

/// The pixels a frame of `f` may change in a `w`×`h` frame (inclusive; None: none): outside
/// them, `render` gives the photo.
pub fn changed_box(f: &RbfField, w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
    support(f, w as usize, h as usize).map(|b| (b.0 as u32, b.1 as u32, b.2 as u32, b.3 as u32))
}

/// Render `f` into `out`; returns the pixels where the map folds (Jacobian determinant ≤ 0
/// by forward differences), which are also marked in `fold_mask`. `over_photo`: `out`
/// already holds the photo in these rows (else they are copied from it first).
///
/// A band of rows gets the pixels and the fold marks the whole frame has there: every
/// pixel's displacement is the same sum whatever the box it is evaluated over, and the fold
/// test's differences reach one row past the band (the support's last row uses the one
/// above it, as in the whole frame), so the row beyond is evaluated too.
pub fn render(f: &RbfField, img: &RgbaImage, out: &mut [u8], fold_mask: &mut [u8], filter: Filter, rows: (u32, u32), over_photo: bool) -> u32 {
    let (w, h) = (img.width as usize, img.height as usize);
    let a = f.affine.m;
    let stride = w * 4;
    let (lo, hi) = (rows.0 as usize, (rows.1 as usize).min(h));
    if !over_photo {
        out[lo * stride..hi * stride].copy_from_slice(&img.data()[lo * stride..hi * stride]);
    }
    let Some(sup) = support(f, w, h) else { return 0 };
    if hi == 0 || lo > sup.3 || hi - 1 < sup.1 {
        return 0;
    }
    // This band's rows of the support (`b`), and the rows its fold test reads (`e`): row y's
    // differences are rows y0 and y0 + 1, y0 = min(y, the support's last row − 1).
    let b = (sup.0, sup.1.max(lo), sup.2, sup.3.min(hi - 1));
    let e = if sup.3 > sup.1 { (sup.0, b.1.min(sup.3 - 1), sup.2, (b.3 + 1).min(sup.3)) } else { b };
    let (dx, dy) = displacement(f, w, h, e);
    let bw = b.2 - b.0 + 1;
    let (mut fxs, mut fys) = (vec![0i32; bw], vec![0i32; bw]);
    for y in b.1..=b.3 {
        // Source positions in the resampler's 1/256 px grid; the affine part exact in f64
        // at the row start, then stepped in f32 (a few 1/256 px units of slack at most).
        let yf = y as f64;
        let row = (y - e.1) * bw;
        let (sx0, sy0) = (a[0] * b.0 as f64 + a[1] * yf + a[2], a[3] * b.0 as f64 + a[4] * yf + a[5]);
        // In 1/256 px, relative to the row start (small numbers, so f32 keeps 1/256 px
        // exactly over any row): a branch-free loop the compiler vectorises. `as i32`
        // saturates; negative positions clamp to the edge either way.
        let (ax0, ay0) = ((sx0 * 256.0).floor(), (sy0 * 256.0).floor());
        let (fx0, fy0) = ((sx0 * 256.0 - ax0) as f32 + 0.5, (sy0 * 256.0 - ay0) as f32 + 0.5);
        let (adx, ady) = ((a[0] * 256.0) as f32, (a[3] * 256.0) as f32);
        let (bx, by) = (ax0.clamp(-1e9, 1e9) as i32, ay0.clamp(-1e9, 1e9) as i32);
        for i in 0..bw {
            let k = i as f32;
            fxs[i] = bx.saturating_add((fx0 + adx * k + dx[row + i] * 256.0).floor() as i32);
            fys[i] = by.saturating_add((fy0 + ady * k + dy[row + i] * 256.0).floor() as i32);
        }
        // Pixels that map to themselves (below half a resampling step) keep the copy.
        sample_row(img, &mut out[y * stride + b.0 * 4..y * stride + (b.2 + 1) * 4], &fxs, &fys, b.0 as u32, y as u32, filter);
    }
    // Folds: det(A + ∇d) ≤ 0, forward differences (the support's last row and column use
    // their neighbour's).
    let mut folds = 0u32;
    if bw >= 2 && sup.3 > sup.1 {
        // Row by row over slices, without branches (the same arithmetic as per pixel: the
        // f32 differences, then the f64 determinant), so the loop carries no bounds checks.
        let det = |j00: f32, j01: f32, j10: f32, j11: f32| {
            let (j00, j01, j10, j11) = (a[0] + j00 as f64, a[1] + j01 as f64, a[3] + j10 as f64, a[4] + j11 as f64);
            j00 * j11 - j01 * j10 <= 0.0
        };
        for y in b.1..=b.3 {
            let y0 = y.min(sup.3 - 1) - e.1;
            let (r0, r1) = (y0 * bw, (y0 + 1) * bw);
            let (x_0, x_1, y_0, y_1) = (&dx[r0..r0 + bw], &dx[r1..r1 + bw], &dy[r0..r0 + bw], &dy[r1..r1 + bw]);
            let at = y * w + b.0;
            let mask = &mut fold_mask[at..at + bw];
            let mut n = 0u32;
            for ((((m, xs), x1), ys), y1) in mask.iter_mut().zip(x_0.windows(2)).zip(x_1).zip(y_0.windows(2)).zip(y_1) {
                let f = det(xs[1] - xs[0], x1 - xs[0], ys[1] - ys[0], y1 - ys[0]);
                *m |= f as u8;
                n += f as u32;
            }
            // The last column uses its neighbour's differences.
            let k = bw - 2;
            let f = det(x_0[k + 1] - x_0[k], x_1[k] - x_0[k], y_0[k + 1] - y_0[k], y_1[k] - y_0[k]);
            mask[bw - 1] |= f as u8;
            folds += n + f as u32;
        }
    }
    folds
}

#[cfg(test)]
mod tests;
