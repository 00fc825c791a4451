//! Gaussian radial basis function warps, fitted as backward maps (destination → source).
//!
//! * `Form::Displacement` (method `rbf`): q(p) = p + Σᵢ wᵢ gᵢ(|p − dstᵢ|), with
//!   gᵢ(r) = exp(−r² / 2σᵢ²) (tapered to zero between 2σᵢ and 3σᵢ: `kernel`). The weights make every anchor land exactly; far from all
//!   anchors the displacement fades to zero, so hair, neck and background stay still.
//! * `Form::Paper` (method `rbf-paper`, Lin & Huang's Equation 5): an affine part plus
//!   Gaussians that interpolate every anchor's residual from it. The affine part is fitted
//!   (least squares) to the anchors that hold still when they are well spread (the pins,
//!   with pinning on, or the person's still anchors): it is then the identity and only the
//!   moving parts of the face change, as the paper's Figure 5 shows. Without such anchors
//!   (pins off, everything moving) it is fitted to all anchors, taking up a whole-head
//!   motion. Nearly collinear anchors are refused, not used. Which one was used is
//!   reported (`RbfField::affine_from`). (The first version took the first three anchors,
//!   whatever they were: after Find face three nearly collinear jaw points, so 99 % of the
//!   frame moved and folded.)
//!
//! The system Gᵢⱼ = gⱼ(|dstᵢ − dstⱼ|) (+ λ on the diagonal for smoothing) is not symmetric
//! when sigmas differ, so it is solved by LU in f64, and its condition number is
//! estimated and reported; above `MAX_CONDITION` the fit is refused.

use crate::error::{CoreError, Result};
use crate::linalg::{condition_from, ConditionStart, Lu, Mat};
use crate::piecewise::Affine;
use glam::DVec2;

/// The Gaussian is brought smoothly to zero between `TAPER_FROM` and `TAPER_TO` sigmas
/// (in r²/σ²: 4 to 9), so an anchor moves nothing beyond 3σ: the locality the paper asks of
/// RBF. An untapered Gaussian still moves pixels 3–4σ away by a few hundredths of a pixel,
/// enough to change them (measured: up to 5 % of the pixels an expression changed lay
/// beyond 3σ of every moved anchor). Inside 2σ the kernel is the Gaussian; between, it
/// differs from it by less than its value there, 0.135 of the peak at most.
pub const TAPER_FROM: f64 = 2.0;
pub const TAPER_TO: f64 = 3.0;

/// The taper at r²/σ² = `q`: 1 up to 2σ, 0 from 3σ, a quintic smoothstep (C2) between.
#[inline]
pub fn taper(q: f64) -> f64 {
    const A: f64 = TAPER_FROM * TAPER_FROM;
    const B: f64 = TAPER_TO * TAPER_TO;
    if q <= A {
        1.0
    } else if q >= B {
        0.0
    } else {
        let s = (q - A) / (B - A);
        1.0 - s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
    }
}

/// The RBF kernel at squared distance `d2` for sigma² `s2`: the tapered Gaussian.
#[inline]
pub fn kernel(d2: f64, s2: f64) -> f64 {
    (-0.5 * d2 / s2).exp() * taper(d2 / s2)
}

/// Fits whose system is worse conditioned than this are refused (`SINGULAR_SYSTEM`).
pub const MAX_CONDITION: f64 = 1e12;
/// Above this the fit is kept but reported as ill-conditioned (the UI warns).
pub const WARN_CONDITION: f64 = 1e6;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    Displacement,
    Paper,
}

/// Where the paper form's affine part came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AffineFrom {
    /// The displacement form: no affine part (the identity).
    None,
    /// Least squares over this many anchors that hold still (pins included).
    Still(usize),
    /// Least squares over every anchor (too few still ones, or not spread out).
    All,
}

impl AffineFrom {
    /// For `RenderInfo.affineFrom` and messages.
    pub fn describe(self) -> String {
        match self {
            AffineFrom::None => String::new(),
            AffineFrom::Still(n) => format!("the {n} anchors that hold still"),
            AffineFrom::All => "all anchors (least squares)".into(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct RbfField {
    pub centers: Vec<DVec2>,
    pub sigma: Vec<f64>,
    pub wx: Vec<f64>,
    pub wy: Vec<f64>,
    pub affine: Affine,
    pub affine_from: AffineFrom,
    pub condition: f64,
}

/// Whether points are spread out in two directions: the smaller principal spread at least
/// 5 % of the larger and at least 2 px (three nearly collinear jaw points are not).
fn well_spread(pts: &[DVec2]) -> bool {
    if pts.len() < 3 {
        return false;
    }
    let n = pts.len() as f64;
    let c = pts.iter().fold(DVec2::ZERO, |a, p| a + *p) / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in pts {
        let d = *p - c;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    let (sxx, sxy, syy) = (sxx / n, sxy / n, syy / n);
    let mid = (sxx + syy) / 2.0;
    let rad = (((sxx - syy) / 2.0).powi(2) + sxy * sxy).sqrt();
    let (big, small) = ((mid + rad).max(0.0).sqrt(), (mid - rad).max(0.0).sqrt());
    small >= 2.0 && small >= 0.05 * big
}

/// The least-squares affine map taking `from[i]` to `to[i]` over `idx` (coordinates
/// centred and scaled first, so the normal equations stay well conditioned).
fn fit_affine(from: &[DVec2], to: &[DVec2], idx: &[usize]) -> Option<Affine> {
    let n = idx.len() as f64;
    let c = idx.iter().fold(DVec2::ZERO, |a, &i| a + from[i]) / n;
    let s = (idx.iter().map(|&i| from[i].distance_squared(c)).sum::<f64>() / n).sqrt().max(1e-9);
    let design: Vec<f64> = idx.iter().flat_map(|&i| [(from[i].x - c.x) / s, (from[i].y - c.y) / s, 1.0]).collect();
    let tx: Vec<f64> = idx.iter().map(|&i| to[i].x).collect();
    let ty: Vec<f64> = idx.iter().map(|&i| to[i].y).collect();
    let (a, b) = (crate::linalg::least_squares(&design, &tx, 3)?, crate::linalg::least_squares(&design, &ty, 3)?);
    // x' = a0 (x − cx)/s + a1 (y − cy)/s + a2, and the same for y'.
    let m = [a[0] / s, a[1] / s, a[2] - (a[0] * c.x + a[1] * c.y) / s, b[0] / s, b[1] / s, b[2] - (b[0] * c.x + b[1] * c.y) / s];
    m.iter().all(|v| v.is_finite()).then_some(Affine { m })
}

const IDENTITY: Affine = Affine { m: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0] };

impl RbfField {
    /// Fit the backward map. `src`, `dst`, `sigma` have one entry per anchor; `smoothing`
    /// is the ridge λ ≥ 0 (0 = exact interpolation).
    pub fn fit(form: Form, src: &[DVec2], dst: &[DVec2], sigma: &[f64], smoothing: f64) -> Result<RbfField> {
        Self::fit_from(form, src, dst, sigma, smoothing, &mut ConditionStart::default())
    }

    /// [`fit`](Self::fit), its condition estimate started where the last one ended
    /// (`linalg::ConditionStart`: a warper's frames, one after another).
    pub fn fit_from(form: Form, src: &[DVec2], dst: &[DVec2], sigma: &[f64], smoothing: f64, start: &mut ConditionStart) -> Result<RbfField> {
        let n = dst.len();
        let (affine, affine_from) = match form {
            Form::Displacement => (IDENTITY, AffineFrom::None),
            Form::Paper => {
                if n < 3 {
                    return Err(CoreError::TooFewAnchors { count: n, min: 3, method: "rbf-paper" });
                }
                let still: Vec<usize> = (0..n).filter(|&i| src[i].distance(dst[i]) < 1e-9).collect();
                let still_pts: Vec<DVec2> = still.iter().map(|&i| dst[i]).collect();
                if well_spread(&still_pts) {
                    // They are exactly still, so the fit is the identity up to rounding: made
                    // exactly that, so the map is the displacement form's (and renders only
                    // where the Gaussians reach).
                    let a = fit_affine(dst, src, &still).unwrap_or(IDENTITY);
                    let near = a.m.iter().zip(IDENTITY.m).all(|(u, v)| (u - v).abs() < 1e-9);
                    (if near { IDENTITY } else { a }, AffineFrom::Still(still.len()))
                } else if well_spread(dst) {
                    let all: Vec<usize> = (0..n).collect();
                    let a = fit_affine(dst, src, &all).ok_or_else(|| CoreError::SingularSystem("rbf-paper could not fit its affine part to the anchors".into()))?;
                    (a, AffineFrom::All)
                } else {
                    return Err(CoreError::SingularSystem(
                        "rbf-paper needs anchors spread out in two directions for its affine part; these lie nearly on a line (turn pinning on, or add anchors off the line)".into(),
                    ));
                }
            }
        };
        let mut g = Mat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                g.set(i, j, kernel(dst[i].distance_squared(dst[j]), sigma[j] * sigma[j]));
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
        let cond = condition_from(&g, &lu, start);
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
        Ok(RbfField { centers: dst.to_vec(), sigma: sigma.to_vec(), wx, wy, affine, affine_from, condition: cond })
    }

    /// The backward map at one point, evaluated exactly (all Gaussians).
    pub fn map_point(&self, p: DVec2) -> DVec2 {
        let mut q = self.affine.apply(p);
        for i in 0..self.centers.len() {
            let g = kernel(p.distance_squared(self.centers[i]), self.sigma[i] * self.sigma[i]);
            q.x += self.wx[i] * g;
            q.y += self.wy[i] * g;
        }
        q
    }

    /// Fill `map` (2 floats per pixel) with the backward map of a `w`×`h` frame, pixel by
    /// pixel (a reference for tests; frames render through `rbf_render`).
    pub fn fill_map(&self, w: u32, h: u32, map: &mut Vec<f64>) {
        map.clear();
        for y in 0..h {
            for x in 0..w {
                let q = self.map_point(DVec2::new(x as f64, y as f64));
                map.extend([q.x, q.y]);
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
        // Only two hold still (too few to fix an affine map): it is fitted to all four.
        assert_eq!(f.affine_from, AffineFrom::All);
        let collinear = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(20.0, 20.0), DVec2::new(30.0, 30.3)];
        let e = RbfField::fit(Form::Paper, &collinear, &collinear, &[5.0; 4], 0.0).unwrap_err();
        assert_eq!(e.code(), "SINGULAR_SYSTEM");
        assert!(e.to_string().contains("nearly on a line"), "{e}");
    }

    #[test]
    fn paper_form_with_still_anchors_is_the_displacement_form_and_without_them_takes_up_global_motion() {
        // A face-like set: four still corners, a moving mouth; the first three anchors are
        // nearly collinear jaw points (what Find face puts first), and they move.
        let mut src = vec![DVec2::new(100.0, 200.0), DVec2::new(110.0, 215.0), DVec2::new(121.0, 229.0), DVec2::new(150.0, 150.0), DVec2::new(170.0, 150.0)];
        let mut dst: Vec<DVec2> = src.iter().map(|p| *p + DVec2::new(0.0, 2.0)).collect();
        for c in [DVec2::new(0.0, 0.0), DVec2::new(299.0, 0.0), DVec2::new(299.0, 299.0), DVec2::new(0.0, 299.0)] {
            src.push(c);
            dst.push(c);
        }
        let sig = vec![8.0; src.len()];
        let paper = RbfField::fit(Form::Paper, &src, &dst, &sig, 0.0).unwrap();
        let plain = RbfField::fit(Form::Displacement, &src, &dst, &sig, 0.0).unwrap();
        assert_eq!(paper.affine_from, AffineFrom::Still(4));
        for p in [DVec2::new(10.0, 10.0), DVec2::new(260.0, 40.0), DVec2::new(112.0, 214.0), DVec2::new(160.0, 151.0)] {
            assert!(paper.map_point(p).distance(plain.map_point(p)) < 1e-6, "at {p}");
        }
        // Far from the moving anchors nothing moves.
        assert!(paper.map_point(DVec2::new(250.0, 60.0)).distance(DVec2::new(250.0, 60.0)) < 1e-6);
        // No still anchors (pins off) and everything shifted 5 px: the affine part is that
        // shift, every anchor lands, and a point between them shifts too.
        let src2 = &src[..5];
        let dst2: Vec<DVec2> = src2.iter().map(|p| *p + DVec2::new(5.0, -3.0)).collect();
        let f = RbfField::fit(Form::Paper, src2, &dst2, &sig[..5], 0.0).unwrap();
        assert_eq!(f.affine_from, AffineFrom::All);
        for i in 0..5 {
            assert!(f.map_point(dst2[i]).distance(src2[i]) < 1e-9);
        }
        let q = f.map_point(DVec2::new(40.0, 40.0));
        assert!(q.distance(DVec2::new(35.0, 43.0)) < 1e-6, "{q}");
    }
}
