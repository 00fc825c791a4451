//! Fast rendering of an RBF backward map: the Gaussian part is evaluated exactly on a
//! coarse grid and interpolated per pixel with separable Catmull-Rom (bicubic) splines.
//! The grid step is chosen per frame by a measured error bound (the largest difference
//! from exact evaluation at probe points between nodes, ≤ `MAX_ERROR_PX`), and pixels
//! outside every Gaussian's support are copied, not resampled.

use crate::image::RgbaImage;
use crate::rbf::RbfField;
use crate::resample::{sample_row, Filter};
use glam::DVec2;

/// Largest allowed difference between the interpolated and the exact map, in pixels.
pub const MAX_ERROR_PX: f64 = 0.05;
/// Gaussian tails below this displacement (px) are treated as zero.
const TAIL_PX: f64 = 1.0 / 512.0;
const STEPS: [usize; 4] = [16, 8, 4, 2];

/// The Gaussian part on grid nodes at x = (i − 1)·step, y = (j − 1)·step (one node of
/// padding on each side, two on the far side, for the cubic).
struct Grid {
    step: usize,
    nx: usize,
    ny: usize,
    dx: Vec<f64>,
    dy: Vec<f64>,
}

/// Support box (inclusive pixel bounds) of the Gaussians that displace anything, or None.
fn support(f: &RbfField, w: usize, h: usize) -> Option<(usize, usize, usize, usize)> {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..f.centers.len() {
        let wmax = f.wx[i].abs().max(f.wy[i].abs());
        if wmax < TAIL_PX {
            continue;
        }
        let r = f.sigma[i] * (2.0 * (wmax / TAIL_PX).ln()).sqrt();
        let c = f.centers[i];
        x0 = x0.min(c.x - r);
        y0 = y0.min(c.y - r);
        x1 = x1.max(c.x + r);
        y1 = y1.max(c.y + r);
    }
    if !x0.is_finite() {
        return None;
    }
    let clamp = |v: f64, hi: usize| v.clamp(0.0, hi as f64 - 1.0);
    let (bx0, by0) = (clamp(x0.floor(), w) as usize, clamp(y0.floor(), h) as usize);
    let (bx1, by1) = (clamp(x1.ceil(), w) as usize, clamp(y1.ceil(), h) as usize);
    (bx0 <= bx1 && by0 <= by1 && x1 >= 0.0 && y1 >= 0.0).then_some((bx0, by0, bx1, by1))
}

fn build_grid(f: &RbfField, w: usize, h: usize, step: usize) -> Grid {
    let nx = (w - 1) / step + 4;
    let ny = (h - 1) / step + 4;
    let (mut dx, mut dy) = (vec![0.0; nx * ny], vec![0.0; nx * ny]);
    let node = |i: usize| (i as f64 - 1.0) * step as f64;
    let mut ex = vec![0.0f64; nx];
    for i in 0..f.centers.len() {
        let (c, s) = (f.centers[i], f.sigma[i]);
        let wmax = f.wx[i].abs().max(f.wy[i].abs());
        if wmax < TAIL_PX * 0.01 {
            continue;
        }
        let r = s * (2.0 * (wmax / (TAIL_PX * 0.01)).ln()).sqrt();
        let k = 0.5 / (s * s);
        let ix0 = (((c.x - r) / step as f64 + 1.0).floor().max(0.0)) as usize;
        let ix1 = (((c.x + r) / step as f64 + 1.0).ceil().min(nx as f64 - 1.0)).max(0.0) as usize;
        let iy0 = (((c.y - r) / step as f64 + 1.0).floor().max(0.0)) as usize;
        let iy1 = (((c.y + r) / step as f64 + 1.0).ceil().min(ny as f64 - 1.0)).max(0.0) as usize;
        if ix0 > ix1 || iy0 > iy1 {
            continue;
        }
        for ix in ix0..=ix1 {
            let d = node(ix) - c.x;
            ex[ix] = (-d * d * k).exp();
        }
        for iy in iy0..=iy1 {
            let d = node(iy) - c.y;
            let ey = (-d * d * k).exp();
            let (ax, ay) = (f.wx[i] * ey, f.wy[i] * ey);
            let row = iy * nx;
            for ix in ix0..=ix1 {
                dx[row + ix] += ax * ex[ix];
                dy[row + ix] += ay * ex[ix];
            }
        }
    }
    Grid { step, nx, ny, dx, dy }
}

/// Catmull-Rom weights for fraction t ∈ [0, 1).
#[inline]
fn cr(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [(-t3 + 2.0 * t2 - t) * 0.5, (3.0 * t3 - 5.0 * t2 + 2.0) * 0.5, (-3.0 * t3 + 4.0 * t2 + t) * 0.5, (t3 - t2) * 0.5]
}

impl Grid {
    /// Interpolated Gaussian part at (x, y).
    fn at(&self, x: f64, y: f64) -> DVec2 {
        let (gx, gy) = (x / self.step as f64 + 1.0, y / self.step as f64 + 1.0);
        let (ix, iy) = ((gx.floor() as usize).min(self.nx - 3).max(1), (gy.floor() as usize).min(self.ny - 3).max(1));
        let (wx, wy) = (cr(gx - ix as f64), cr(gy - iy as f64));
        let mut out = DVec2::ZERO;
        for (j, wyj) in wy.iter().enumerate() {
            let row = (iy + j - 1) * self.nx;
            for (i, wxi) in wx.iter().enumerate() {
                let k = row + ix + i - 1;
                out.x += wyj * wxi * self.dx[k];
                out.y += wyj * wxi * self.dy[k];
            }
        }
        out
    }
}

/// The support box and the coarsest grid within the error bound (the field-evaluation
/// step of a render), or None when nothing moves.
fn field(f: &RbfField, w: usize, h: usize) -> Option<(Grid, (usize, usize, usize, usize))> {
    let a = f.affine.m;
    let identity = a == [1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    // With an identity affine part, nothing outside the Gaussians' support moves.
    let bbox = if identity { support(f, w, h) } else { Some((0, 0, w - 1, h - 1)) };
    let (bx0, by0, bx1, by1) = bbox?;
    // Coarsest grid whose interpolation stays within MAX_ERROR_PX of the exact map, measured
    // at probe points halfway between nodes inside the support (where cubic error peaks).
    // The finest step (2) is used if no coarser one meets the bound; tiny images use 1.
    let mut grid: Option<Grid> = None;
    for &step in STEPS.iter().filter(|&&s| s < w.max(h)) {
        let g = build_grid(f, w, h, step);
        let (xs, ys) = probe_lattice(bx0, by0, bx1, by1, step);
        let exact = gaussians_on_lattice(f, &xs, &ys);
        let ok = ys.iter().enumerate().all(|(j, &y)| {
            xs.iter().enumerate().all(|(i, &x)| (g.at(x, y) - exact[j * xs.len() + i]).abs().max_element() <= MAX_ERROR_PX)
        });
        grid = Some(g);
        if ok {
            break;
        }
    }
    Some((grid.unwrap_or_else(|| build_grid(f, w, h, 1)), (bx0, by0, bx1, by1)))
}

/// Only the field-evaluation step of [`render`] (support box and grid); returns the grid
/// step, 0 when nothing moves. For the benchmark's step-wise timings.
pub fn field_step(f: &RbfField, w: usize, h: usize) -> usize {
    field(f, w, h).map_or(0, |(g, _)| g.step)
}

/// Render `f` into `out`; returns the grid step used and the pixels of cells where the
/// map folds (Jacobian determinant ≤ 0 at a node), which are also marked in `fold_mask`.
pub fn render(f: &RbfField, img: &RgbaImage, out: &mut [u8], fold_mask: &mut [u8], filter: Filter) -> (usize, u32) {
    let (w, h) = (img.width as usize, img.height as usize);
    let a = f.affine.m;
    out.copy_from_slice(&img.data);
    let Some((grid, (bx0, by0, bx1, by1))) = field(f, w, h) else { return (0, 0) };
    let step = grid.step;
    let stride = w * 4;
    let span = bx1 - bx0 + 1;
    let mut col_x = vec![0.0f64; grid.nx];
    let mut col_y = vec![0.0f64; grid.nx];
    // Per pixel column of the support box: its grid cell and Catmull-Rom weights (f32: the
    // displacement is a few pixels, so f32 rounding is far below the 1/256 px sampling grid).
    let cols: Vec<usize> = (bx0..=bx1).map(|x| ((x as f64 / step as f64 + 1.0).floor() as usize).min(grid.nx - 3).max(1)).collect();
    let wts: Vec<[f32; 4]> = (bx0..=bx1)
        .zip(&cols)
        .map(|(x, &ix)| cr(x as f64 / step as f64 + 1.0 - ix as f64).map(|v| v as f32))
        .collect();
    let mut taps_x = vec![[0f32; 4]; span];
    let mut taps_y = vec![[0f32; 4]; span];
    let (mut fxs, mut fys) = (vec![0i32; span], vec![0i32; span]);
    for y in by0..=by1 {
        // Vertical pass once per row for every grid column, then 4 taps per pixel.
        let gy = y as f64 / step as f64 + 1.0;
        let iy = (gy.floor() as usize).min(grid.ny - 3).max(1);
        let wy = cr(gy - iy as f64);
        for ix in 0..grid.nx {
            let (mut sx, mut sy) = (0.0, 0.0);
            for (j, wyj) in wy.iter().enumerate() {
                let k = (iy + j - 1) * grid.nx + ix;
                sx += wyj * grid.dx[k];
                sy += wyj * grid.dy[k];
            }
            col_x[ix] = sx;
            col_y[ix] = sy;
        }
        for i in 0..span {
            let ix = cols[i];
            taps_x[i] = std::array::from_fn(|t| col_x[ix + t - 1] as f32);
            taps_y[i] = std::array::from_fn(|t| col_y[ix + t - 1] as f32);
        }
        // Source positions for the row in the resampler's 1/256 px grid: a branch-free loop
        // the compiler vectorises. The affine part is exact in f64 at the row start.
        let yf = y as f64;
        let (sx0, sy0) = (a[0] * bx0 as f64 + a[1] * yf + a[2], a[3] * bx0 as f64 + a[4] * yf + a[5]);
        let (ax0, ay0) = ((sx0 * 256.0) as f32, (sy0 * 256.0) as f32);
        let (adx, ady) = ((a[0] * 256.0) as f32, (a[3] * 256.0) as f32);
        for i in 0..span {
            let (wx, tx, ty) = (&wts[i], &taps_x[i], &taps_y[i]);
            let dx = wx[0] * tx[0] + wx[1] * tx[1] + wx[2] * tx[2] + wx[3] * tx[3];
            let dy = wx[0] * ty[0] + wx[1] * ty[1] + wx[2] * ty[2] + wx[3] * ty[3];
            let k = i as f32;
            fxs[i] = (ax0 + adx * k + dx * 256.0 + 0.5) as i32;
            fys[i] = (ay0 + ady * k + dy * 256.0 + 0.5) as i32;
        }
        // Pixels that map to themselves (below half a resampling step) keep the copy.
        sample_row(img, &mut out[y * stride + bx0 * 4..y * stride + (bx1 + 1) * 4], &fxs[..span], &fys[..span], bx0 as u32, y as u32, filter);
    }
    // Folds, per grid cell: det(I + ∇d) ≤ 0 at its top-left node (finite differences).
    let mut folds = 0u32;
    for gy in 1..grid.ny - 2 {
        for gx in 1..grid.nx - 2 {
            let k = gy * grid.nx + gx;
            let s = step as f64;
            let j00 = a[0] + (grid.dx[k + 1] - grid.dx[k]) / s;
            let j01 = a[1] + (grid.dx[k + grid.nx] - grid.dx[k]) / s;
            let j10 = a[3] + (grid.dy[k + 1] - grid.dy[k]) / s;
            let j11 = a[4] + (grid.dy[k + grid.nx] - grid.dy[k]) / s;
            if j00 * j11 - j01 * j10 <= 0.0 {
                let (px0, py0) = ((gx - 1) * step, (gy - 1) * step);
                for y in py0..(py0 + step).min(h) {
                    for x in px0..(px0 + step).min(w) {
                        if fold_mask[y * w + x] == 0 {
                            fold_mask[y * w + x] = 1;
                            folds += 1;
                        }
                    }
                }
            }
        }
    }
    (step, folds)
}

/// Probe points halfway between grid nodes inside the box (at most about 600 of them), as
/// the lattice of their x and y coordinates.
fn probe_lattice(x0: usize, y0: usize, x1: usize, y1: usize, step: usize) -> (Vec<f64>, Vec<f64>) {
    let cells = ((x1 - x0) / step + 1) * ((y1 - y0) / step + 1);
    let stride = ((cells as f64 / 600.0).sqrt().ceil() as usize).max(1) * step;
    let half = step as f64 / 2.0;
    let xs = (x0..=x1).step_by(stride).map(|x| x as f64 + half).collect();
    let ys = (y0..=y1).step_by(stride).map(|y| y as f64 + half).collect();
    (xs, ys)
}

/// The Gaussian part of `f` evaluated exactly on a lattice (row-major, `ys` × `xs`). Each
/// Gaussian is separable, so it costs |xs| + |ys| exponentials, not |xs| · |ys|.
fn gaussians_on_lattice(f: &RbfField, xs: &[f64], ys: &[f64]) -> Vec<DVec2> {
    let mut out = vec![DVec2::ZERO; xs.len() * ys.len()];
    let (mut ex, mut ey) = (vec![0.0; xs.len()], vec![0.0; ys.len()]);
    for i in 0..f.centers.len() {
        let (c, k) = (f.centers[i], 0.5 / (f.sigma[i] * f.sigma[i]));
        for (e, &x) in ex.iter_mut().zip(xs) {
            *e = (-(x - c.x) * (x - c.x) * k).exp();
        }
        for (e, &y) in ey.iter_mut().zip(ys) {
            *e = (-(y - c.y) * (y - c.y) * k).exp();
        }
        let w = DVec2::new(f.wx[i], f.wy[i]);
        for (row, &eyj) in out.chunks_exact_mut(xs.len()).zip(&ey) {
            let wy = w * eyj;
            for (o, &exi) in row.iter_mut().zip(&ex) {
                *o += wy * exi;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::{Form, RbfField};

    #[test]
    fn lattice_evaluation_matches_exact_evaluation() {
        let src = [DVec2::new(10.0, 12.0), DVec2::new(40.0, 15.0), DVec2::new(25.0, 40.0), DVec2::new(5.0, 45.0)];
        let dst = [DVec2::new(12.0, 11.0), DVec2::new(38.0, 18.0), DVec2::new(25.0, 36.0), DVec2::new(5.0, 45.0)];
        let f = RbfField::fit(Form::Displacement, &src, &dst, &[6.0, 9.0, 7.5, 12.0], 0.0).unwrap();
        let (xs, ys) = probe_lattice(0, 0, 49, 49, 4);
        let lat = gaussians_on_lattice(&f, &xs, &ys);
        for (j, &y) in ys.iter().enumerate() {
            for (i, &x) in xs.iter().enumerate() {
                let p = DVec2::new(x, y);
                let exact = f.map_point(p) - f.affine.apply(p);
                assert!((lat[j * xs.len() + i] - exact).length() < 1e-12, "at {p:?}");
            }
        }
    }
}
