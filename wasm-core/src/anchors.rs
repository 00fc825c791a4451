//! Anchor validation, border pins and the default sigma.
//!
//! Everything here runs before spade or a solver sees a point: spade silently merges
//! duplicate vertices and panics on NaN in `locate`, and an RBF system with two equal
//! centres is singular. So: finite, inside, not too many, not too close, checked first.

use crate::error::{CoreError, Result};
use glam::DVec2;

/// Two anchors must be at least this far apart (pixels), by source and by destination.
pub const MIN_ANCHOR_SPACING: f64 = 0.5;
/// Most user anchors for piecewise affine and the global baselines.
pub const MAX_ANCHORS: usize = 10_000;
/// Most anchors (pins included) for the RBF methods: the solve is O(n³) and the
/// system grows dense, so the cap is lower.
pub const MAX_RBF_ANCHORS: usize = 1_000;
/// Default sigma = this factor × the mean distance from an anchor to its two nearest
/// neighbours (source positions, pins included). Chosen on the 68-point face layout:
/// see README.md, "Default sigma".
pub const DEFAULT_SIGMA_FACTOR: f64 = 0.8;
/// The smallest and largest sigma accepted, in pixels (the largest also scales with the image).
pub const MIN_SIGMA: f64 = 0.5;

/// How far outside the image an anchor may sit: 5 % of the long side plus one pixel.
pub fn margin(width: u32, height: u32) -> f64 {
    0.05 * width.max(height) as f64 + 1.0
}

/// Largest sigma for an image: its long side.
pub fn max_sigma(width: u32, height: u32) -> f64 {
    width.max(height) as f64
}

/// Which extra anchors hold the frame still. Pins have source = destination.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pinning {
    /// The four image corners (pixel centres (0,0), (w-1,0), (w-1,h-1), (0,h-1)).
    pub corners: bool,
    /// Extra pins per side, evenly spaced between the corners.
    pub border: u32,
}

impl Default for Pinning {
    fn default() -> Self {
        Pinning { corners: true, border: 0 }
    }
}

impl Pinning {
    pub const NONE: Pinning = Pinning { corners: false, border: 0 };
}

/// Check that every point is finite and inside the image (with margin).
pub fn check_points(points: &[DVec2], width: u32, height: u32, what: &'static str) -> Result<()> {
    let m = margin(width, height);
    let (x_max, y_max) = (width as f64 - 1.0 + m, height as f64 - 1.0 + m);
    for (i, p) in points.iter().enumerate() {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Err(CoreError::AnchorNotFinite { index: i, what });
        }
        if p.x < -m || p.y < -m || p.x > x_max || p.y > y_max {
            return Err(CoreError::AnchorOutOfBounds { index: i, x: p.x, y: p.y, what });
        }
    }
    Ok(())
}

/// The closest pair of points if it is closer than `min` (indices ascending).
pub fn closest_pair_below(points: &[DVec2], min: f64) -> Option<(usize, usize, f64)> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    let mut best: Option<(usize, usize, f64)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if points[j].x - points[i].x >= min {
                break;
            }
            let d = points[i].distance(points[j]);
            if d < min && best.is_none_or(|b| d < b.2) {
                best = Some((i.min(j), i.max(j), d));
            }
        }
    }
    best
}

/// Check spacing; `what` names which positions (source or destination).
pub fn check_spacing(points: &[DVec2], what: &'static str) -> Result<()> {
    match closest_pair_below(points, MIN_ANCHOR_SPACING) {
        Some((a, b, distance)) => Err(CoreError::AnchorsTooClose { a, b, distance, what }),
        None => Ok(()),
    }
}

/// The pins for an image, leaving out any that would sit within one pixel of a user anchor.
pub fn pins(width: u32, height: u32, pinning: Pinning, user: &[DVec2]) -> Vec<DVec2> {
    let (w, h) = (width as f64 - 1.0, height as f64 - 1.0);
    let mut out = Vec::new();
    if pinning.corners {
        out.extend([DVec2::new(0.0, 0.0), DVec2::new(w, 0.0), DVec2::new(w, h), DVec2::new(0.0, h)]);
    }
    let n = pinning.border.min(64);
    for k in 1..=n {
        let f = k as f64 / (n + 1) as f64;
        out.extend([
            DVec2::new(f * w, 0.0),
            DVec2::new(w, f * h),
            DVec2::new(f * w, h),
            DVec2::new(0.0, f * h),
        ]);
    }
    // A 1×1 image has four equal corners; drop pins that coincide with each other too.
    let mut kept: Vec<DVec2> = Vec::new();
    for p in out {
        let near_user = user.iter().any(|u| u.distance(p) < 1.0);
        let near_kept = kept.iter().any(|k| k.distance(p) < 1.0);
        if !near_user && !near_kept {
            kept.push(p);
        }
    }
    kept
}

/// Default sigma for every point: `DEFAULT_SIGMA_FACTOR` × mean distance to the two
/// nearest other points, at most `SPARSE_SIGMA_CAP` × the median of those values, and
/// within [MIN_SIGMA, max_sigma]. A lone point gets max/4.
///
/// The cap matters when dense face anchors sit beside sparse "hold still" anchors (hair,
/// neck, border pins): uncapped, a sparse anchor's wide Gaussian overlaps the face, the
/// solve uses it to carry part of the face's motion, and hair and background drift.
pub fn default_sigmas(points: &[DVec2], width: u32, height: u32) -> Vec<f64> {
    let raw = spacing_sigmas(points, width, height);
    if raw.len() < 3 {
        return raw;
    }
    let mut sorted = raw.clone();
    sorted.sort_by(f64::total_cmp);
    let cap = SPARSE_SIGMA_CAP * sorted[sorted.len() / 2];
    raw.into_iter().map(|s| s.min(cap).max(MIN_SIGMA)).collect()
}

/// The default sigma of an anchor on iBUG 300-W landmark `lm`, in units of the face's
/// inter-ocular distance (between the eye centres), where the spacing-based default does
/// not suit: wider at the mouth corners, as the paper says (a narrow Gaussian there puts a
/// dimple in a smile: Jacobian determinant −0.45 on a big smile, 0.4 with this), and along
/// the jaw and brows, which move as wholes. The lips, eyes and nose keep the spacing-based
/// default: wide Gaussians on lips a few pixels apart pull them through each other when
/// they press together (Anger), and a lid moves a few pixels next to an eye that must not.
pub fn landmark_sigma(lm: u8) -> Option<f64> {
    match lm {
        0..=16 => Some(0.16),  // jaw line
        17..=26 => Some(0.13), // brows
        48 | 54 => Some(0.20), // mouth corners
        _ => None,
    }
}

/// The inter-ocular distance of a face from its landmark anchors (the mean of 36–41 and of
/// 42–47), if both eyes are there.
pub fn inter_ocular(landmarks: &[(u8, DVec2)]) -> Option<f64> {
    let eye = |r: std::ops::RangeInclusive<u8>| {
        let pts: Vec<DVec2> = landmarks.iter().filter(|(l, _)| r.contains(l)).map(|(_, p)| *p).collect();
        (pts.len() >= 2).then(|| pts.iter().fold(DVec2::ZERO, |a, p| a + *p) / pts.len() as f64)
    };
    let d = eye(36..=41)?.distance(eye(42..=47)?);
    (d > 1.0).then_some(d)
}

/// How many times the median default sigma any default sigma may be.
pub const SPARSE_SIGMA_CAP: f64 = 2.0;

fn spacing_sigmas(points: &[DVec2], width: u32, height: u32) -> Vec<f64> {
    let hi = max_sigma(width, height);
    let lone = hi / 4.0;
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    let mut rank = vec![0usize; points.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            // Two smallest distances, scanning outwards in x order until |dx| exceeds the second.
            let (mut d1, mut d2) = (f64::INFINITY, f64::INFINITY);
            let r = rank[i];
            let mut lo = r;
            let mut up = r + 1;
            loop {
                let left = lo.checked_sub(1).map(|k| (k, (p.x - points[order[k]].x).abs()));
                let right = (up < order.len()).then(|| (up, (points[order[up]].x - p.x).abs()));
                let next = match (left, right) {
                    (Some(l), Some(rt)) => Some(if l.1 <= rt.1 { (l, true) } else { (rt, false) }),
                    (Some(l), None) => Some((l, true)),
                    (None, Some(rt)) => Some((rt, false)),
                    (None, None) => None,
                };
                let Some(((k, dx), is_left)) = next else { break };
                if dx > d2 {
                    break;
                }
                let d = p.distance(points[order[k]]);
                if d < d1 {
                    d2 = d1;
                    d1 = d;
                } else if d < d2 {
                    d2 = d;
                }
                if is_left {
                    lo = k;
                } else {
                    up = k + 1;
                }
            }
            let spacing = match (d1.is_finite(), d2.is_finite()) {
                (true, true) => 0.5 * (d1 + d2),
                (true, false) => d1,
                _ => return lone.clamp(MIN_SIGMA, hi),
            };
            (DEFAULT_SIGMA_FACTOR * spacing).clamp(MIN_SIGMA, hi)
        })
        .collect()
}

/// Check user-given sigmas: finite and within [MIN_SIGMA, max_sigma].
pub fn check_sigma(index: usize, sigma: f64, width: u32, height: u32) -> Result<()> {
    if !sigma.is_finite() {
        return Err(CoreError::AnchorNotFinite { index, what: "sigma" });
    }
    let hi = max_sigma(width, height);
    if !(MIN_SIGMA..=hi).contains(&sigma) {
        return Err(CoreError::BadParameter(format!(
            "anchor {index}: sigma {sigma} is outside [{MIN_SIGMA}, {hi}] px for a {width}×{height} image"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_pair_reports_the_pair() {
        let pts = [DVec2::new(10.0, 10.0), DVec2::new(50.0, 5.0), DVec2::new(10.3, 10.1)];
        let (a, b, d) = closest_pair_below(&pts, 0.5).unwrap();
        assert_eq!((a, b), (0, 2));
        assert!((d - 0.316).abs() < 1e-3);
        assert!(closest_pair_below(&pts[..2], 0.5).is_none());
    }

    #[test]
    fn default_sigma_matches_brute_force() {
        let mut s = 12345u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 10_000) as f64 / 10.0
        };
        let pts: Vec<DVec2> = (0..300).map(|_| DVec2::new(rnd(), rnd())).collect();
        let fast = spacing_sigmas(&pts, 1000, 1000);
        for (i, p) in pts.iter().enumerate() {
            let mut d: Vec<f64> =
                pts.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, q)| p.distance(*q)).collect();
            d.sort_by(f64::total_cmp);
            let want = (DEFAULT_SIGMA_FACTOR * 0.5 * (d[0] + d[1])).clamp(MIN_SIGMA, 1000.0);
            assert!((fast[i] - want).abs() < 1e-9, "point {i}: {} vs {want}", fast[i]);
        }
    }

    #[test]
    fn pins_skip_user_anchors_on_corners() {
        let p = pins(100, 50, Pinning { corners: true, border: 1 }, &[DVec2::new(0.2, 0.1)]);
        assert_eq!(p.len(), 7);
        assert!(!p.contains(&DVec2::new(0.0, 0.0)));
        assert!(p.contains(&DVec2::new(49.5, 0.0)));
        assert_eq!(pins(1, 1, Pinning::default(), &[]).len(), 1);
    }
}
