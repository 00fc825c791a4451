//! Gaussian radial basis function warps, fitted as backward maps (destination → source).
//!
//! * `Form::Displacement` (method `rbf`): q(p) = p + Σᵢ wᵢ gᵢ(|p − dstᵢ|), with
//!   gᵢ(r) = exp(−r² / 2σᵢ²). The weights make every anchor land exactly; far from all
//!   anchors the displacement fades to zero, so hair, neck and background stay still.
//! * `Form::Paper` (method `rbf-paper`, Lin & Huang's Equation 5): an affine part fixed by
//!   the first three anchors, plus Gaussians that interpolate every anchor's residual
//!   from it (zero at the first three). The affine part moves the whole frame, which is
//!   what the paper's difference images show.
//!
//! The system Gᵢⱼ = gⱼ(|dstᵢ − dstⱼ|) (+ λ on the diagonal for smoothing) is not symmetric
//! when sigmas differ, so it is solved by LU in f64, and its condition number is
//! estimated and reported; above `MAX_CONDITION` the fit is refused.

use crate::error::{CoreError, Result};
use crate::linalg::{condition, Lu, Mat};
use crate::piecewise::Affine;
use glam::DVec2;

/// Fits whose system is worse conditioned than this are refused (`SINGULAR_SYSTEM`).
pub const MAX_CONDITION: f64 = 1e12;
/// Above this the fit is kept but reported as ill-conditioned (the UI warns).
pub const WARN_CONDITION: f64 = 1e6;
/// Gaussian tails below this many pixels of displacement are not evaluated.
const TAIL_PX: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    Displacement,
    Paper,
}

#[derive(Clone, Debug)]
pub struct RbfField {
    pub centers: Vec<DVec2>,
    pub sigma: Vec<f64>,
    pub wx: Vec<f64>,
    pub wy: Vec<f64>,
    pub affine: Affine,
    pub condition: f64,
}

const IDENTITY: Affine = Affine { m: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0] };

impl RbfField {
    /// Fit the backward map. `src`, `dst`, `sigma` have one entry per anchor; `smoothing`
    /// is the ridge λ ≥ 0 (0 = exact interpolation).
    pub fn fit(form: Form, src: &[DVec2], dst: &[DVec2], sigma: &[f64], smoothing: f64) -> Result<RbfField> {
        let n = dst.len();
        let affine = match form {
            Form::Displacement => IDENTITY,
            Form::Paper => {
                if n < 3 {
                    return Err(CoreError::TooFewAnchors { count: n, min: 3, method: "rbf-paper" });
                }
                Affine::from_triangles([dst[0], dst[1], dst[2]], [src[0], src[1], src[2]]).ok_or_else(|| {
                    CoreError::SingularSystem(
                        "rbf-paper takes its affine part from the first three anchors, and their destinations are collinear"
                            .into(),
                    )
                })?
            }
        };
        let mut g = Mat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                let k = 0.5 / (sigma[j] * sigma[j]);
                g.set(i, j, (-(dst[i].distance_squared(dst[j])) * k).exp());
            }
            g.set(i, i, 1.0 + smoothing);
        }
        let (rx, ry): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|i| {
                let r = src[i] - affine.apply(dst[i]);
                (r.x, r.y)
            })
            .unzip();
        let lu = Lu::factor(&g).ok_or_else(|| {
            CoreError::SingularSystem("the RBF system is singular: move anchors apart or lower sigma".into())
        })?;
        let cond = condition(&g, &lu);
        if !(cond <= MAX_CONDITION) {
            return Err(CoreError::SingularSystem(format!(
                "the RBF system is too ill-conditioned (condition number {cond:.1e}): lower sigma or add smoothing"
            )));
        }
        let wx = lu.solve(&rx);
        let wy = lu.solve(&ry);
        if wx.iter().chain(&wy).any(|w| !w.is_finite()) {
            return Err(CoreError::SingularSystem("the RBF weights are not finite".into()));
        }
        Ok(RbfField { centers: dst.to_vec(), sigma: sigma.to_vec(), wx, wy, affine, condition: cond })
    }

    /// The backward map at one point, evaluated exactly (all Gaussians).
    pub fn map_point(&self, p: DVec2) -> DVec2 {
        let mut q = self.affine.apply(p);
        for i in 0..self.centers.len() {
            let g = (-(p.distance_squared(self.centers[i])) * 0.5 / (self.sigma[i] * self.sigma[i])).exp();
            q.x += self.wx[i] * g;
            q.y += self.wy[i] * g;
        }
        q
    }

    /// Fill `map` (2 floats per pixel) with the backward map of a `w`×`h` frame.
    /// The Gaussian is separable, so each centre costs one multiply-add per pixel of its
    /// support (the box where its weight times the kernel exceeds `TAIL_PX`).
    pub fn fill_map(&self, w: u32, h: u32, map: &mut Vec<f64>) {
        let (wu, hu) = (w as usize, h as usize);
        map.clear();
        map.resize(2 * wu * hu, 0.0);
        let m = self.affine.m;
        for y in 0..hu {
            for x in 0..wu {
                let i = 2 * (y * wu + x);
                map[i] = m[0] * x as f64 + m[1] * y as f64 + m[2];
                map[i + 1] = m[3] * x as f64 + m[4] * y as f64 + m[5];
            }
        }
        let mut ex = vec![0.0f64; wu];
        for i in 0..self.centers.len() {
            let (c, s) = (self.centers[i], self.sigma[i]);
            let wmax = self.wx[i].abs().max(self.wy[i].abs());
            if wmax < TAIL_PX {
                continue;
            }
            let r = s * (2.0 * (wmax / TAIL_PX).ln()).sqrt();
            let x0 = ((c.x - r).floor().max(0.0)) as usize;
            let x1 = ((c.x + r).ceil().min(wu as f64 - 1.0)).max(-1.0) as isize;
            let y0 = ((c.y - r).floor().max(0.0)) as usize;
            let y1 = ((c.y + r).ceil().min(hu as f64 - 1.0)).max(-1.0) as isize;
            if x1 < x0 as isize || y1 < y0 as isize {
                continue;
            }
            let (x1, y1) = (x1 as usize, y1 as usize);
            let k = 0.5 / (s * s);
            for x in x0..=x1 {
                let d = x as f64 - c.x;
                ex[x] = (-d * d * k).exp();
            }
            for y in y0..=y1 {
                let d = y as f64 - c.y;
                let ey = (-d * d * k).exp();
                let (ax, ay) = (self.wx[i] * ey, self.wy[i] * ey);
                let row = &mut map[2 * (y * wu + x0)..2 * (y * wu + x1 + 1)];
                for (px, e) in row.chunks_exact_mut(2).zip(&ex[x0..=x1]) {
                    px[0] += ax * e;
                    px[1] += ay * e;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchors_land_and_far_points_stay() {
        let src = [DVec2::new(50.0, 50.0), DVec2::new(60.0, 52.0), DVec2::new(55.0, 65.0)];
        let dst = [DVec2::new(53.0, 48.0), DVec2::new(60.0, 55.0), DVec2::new(55.0, 62.0)];
        let f = RbfField::fit(Form::Displacement, &src, &dst, &[6.0; 3], 0.0).unwrap();
        for i in 0..3 {
            assert!(f.map_point(dst[i]).distance(src[i]) < 1e-9);
        }
        let far = DVec2::new(150.0, 150.0);
        assert!(f.map_point(far).distance(far) < 1e-9);
        let mut map = Vec::new();
        f.fill_map(200, 200, &mut map);
        for &(x, y) in &[(53usize, 48usize), (10, 190), (57, 60)] {
            let q = f.map_point(DVec2::new(x as f64, y as f64));
            let i = 2 * (y * 200 + x);
            assert!((map[i] - q.x).abs() < 2e-3 && (map[i + 1] - q.y).abs() < 2e-3);
        }
    }

    #[test]
    fn paper_form_lands_every_anchor() {
        let src = [DVec2::new(10.0, 10.0), DVec2::new(90.0, 10.0), DVec2::new(50.0, 90.0), DVec2::new(50.0, 40.0)];
        let mut dst = src;
        dst[3] = DVec2::new(52.0, 45.0);
        dst[1] = DVec2::new(92.0, 12.0);
        let f = RbfField::fit(Form::Paper, &src, &dst, &[20.0; 4], 0.0).unwrap();
        for i in 0..4 {
            assert!(f.map_point(dst[i]).distance(src[i]) < 1e-9, "anchor {i}");
        }
        let collinear = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(2.0, 2.0), DVec2::new(5.0, 1.0)];
        let e = RbfField::fit(Form::Paper, &collinear, &collinear, &[5.0; 4], 0.0).unwrap_err();
        assert_eq!(e.code(), "SINGULAR_SYSTEM");
    }
}
