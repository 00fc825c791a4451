//! Anchors a smaller photo brings together, nudged apart (`keep_apart`): the one place a
//! recipe drawn smaller than it was made (`Recipe::scaled_to`, `Recipe::positions_at`, a
//! morph's photo B) keeps its anchors the engine's minimum apart.

use crate::anchors::{margin, MIN_ANCHOR_SPACING};
use glam::DVec2;

/// The gap `keep_apart` leaves between two anchors: a little over the minimum, so that
/// writing a recipe (to 1/1000 px) cannot bring them under it.
pub const NUDGE_GAP: f64 = MIN_ANCHOR_SPACING * 1.02;
/// The farthest `keep_apart` moves an anchor, in pixels of the smaller photo: no more
/// than the minimum spacing itself, under what resampling a pixel blurs.
pub const MAX_NUDGE: f64 = MIN_ANCHOR_SPACING;

/// Anchors a smaller photo brought together, nudged apart: a recipe made on a large photo
/// may keep lids or lips 0.75 px apart, and drawn at a quarter of that size they would be
/// 0.19 px apart, which the engine must refuse. `shrink` (≤ 1) is how much smaller the photo
/// is than the one the positions were made on: a pair (of `points`, or one of them and a
/// `fixed` pin) at least `MIN_ANCHOR_SPACING × shrink` apart was far enough apart there, and
/// is pushed apart to `NUDGE_GAP`. Closer pairs were too close already and are left for the
/// checks to name. Nudged anchors stay where a `width`×`height` photo allows them (its
/// margin). Nothing moves unless every such pair ends up apart with no anchor moved more
/// than `MAX_NUDGE`; then the checks say which two are too close.
pub fn keep_apart(points: &mut [DVec2], fixed: &[DVec2], shrink: f64, width: u32, height: u32) {
    if shrink >= 1.0 {
        return;
    }
    let n = points.len();
    let orig: Vec<DVec2> = points.iter().chain(fixed).copied().collect();
    let mut all = orig.clone();
    let floor = MIN_ANCHOR_SPACING * shrink * (1.0 - 1e-9);
    let made_apart = |i: usize, j: usize| orig[i].distance(orig[j]) >= floor;
    let m = margin(width, height);
    let (lo, hi) = (DVec2::splat(-m), DVec2::new(width as f64 - 1.0 + m, height as f64 - 1.0 + m));
    let inside = |p: DVec2| p.clamp(lo, hi);
    // Push each close pair apart along the line between them (both halfway, or the anchor
    // all the way from a pin); a few sweeps settle anchors pushed into a third.
    // A crowd of more than `CROWD` close pairs per anchor cannot be parted within half a
    // pixel (in a disc that far round an anchor fewer than 50 fit 0.51 px apart): given up
    // at once, its pairs not even all listed (10 000 anchors in one place: 50 million).
    let cap = CROWD * all.len();
    for _ in 0..64 {
        let Some(close) = pairs_below(&all, NUDGE_GAP, cap) else { return };
        let close: Vec<(usize, usize)> = close.into_iter().filter(|&(i, j)| (i < n || j < n) && made_apart(i, j)).collect();
        if close.is_empty() {
            break;
        }
        for (i, j) in close {
            let d = all[j] - all[i];
            let len = d.length();
            let push = NUDGE_GAP * (1.0 + 1e-6) - len;
            if push <= 0.0 {
                continue;
            }
            let dir = if len > 1e-12 { d / len } else { (orig[j] - orig[i]).normalize_or(DVec2::X) };
            match (i < n, j < n) {
                (true, true) => {
                    all[i] = inside(all[i] - dir * (push / 2.0));
                    all[j] = inside(all[j] + dir * (push / 2.0));
                }
                (true, false) => all[i] = inside(all[i] - dir * push),
                _ => all[j] = inside(all[j] + dir * push),
            }
        }
        // Past half a pixel somewhere: it will not do (nothing moves).
        if all[..n].iter().zip(&orig[..n]).any(|(a, o)| a.distance(*o) > MAX_NUDGE) {
            return;
        }
    }
    let Some(left) = pairs_below(&all, MIN_ANCHOR_SPACING * 1.01, cap) else { return };
    let apart = left.into_iter().all(|(i, j)| !made_apart(i, j) || (i >= n && j >= n));
    let near = all[..n].iter().zip(&orig[..n]).all(|(a, o)| a.distance(*o) <= MAX_NUDGE);
    if apart && near {
        points.copy_from_slice(&all[..n]);
    }
}

/// Close pairs per anchor past which `keep_apart` gives up (see there).
const CROWD: usize = 25;

/// Every pair of points closer than `min` (indices ascending), by a sweep in x; None as
/// soon as there are more than `cap` of them, or the sweep has compared more than `cap`
/// pairs beyond them (points stacked in one column), so the time and memory stay bounded.
fn pairs_below(points: &[DVec2], min: f64, cap: usize) -> Option<Vec<(usize, usize)>> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    let mut out = Vec::new();
    let mut compared = 0usize;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if points[j].x - points[i].x >= min {
                break;
            }
            compared += 1;
            if compared > 2 * cap {
                return None;
            }
            if points[i].distance(points[j]) < min {
                if out.len() == cap {
                    return None;
                }
                out.push((i.min(j), i.max(j)));
            }
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anchors::{check_points, closest_pair_below};

    #[test]
    fn anchors_nudged_apart_stay_within_the_photos_margin() {
        // Two anchors side by side at the leftmost place the margin allows, 0.2 px apart on a
        // photo a quarter of the size they were made on: the outer one cannot go further out,
        // so the inner one goes in.
        let (w, h) = (64, 64);
        let m = margin(w, h);
        let mut pts = [DVec2::new(-m, 30.0), DVec2::new(-m + 0.2, 30.0)];
        keep_apart(&mut pts, &[], 0.25, w, h);
        assert!(check_points(&pts, w, h, "source").is_ok(), "{pts:?}");
        assert!(closest_pair_below(&pts, MIN_ANCHOR_SPACING).is_none(), "{pts:?}");
        assert_eq!(pts[0], DVec2::new(-m, 30.0));
        // A crowd in the margin's corner with no room within half a pixel: left where they
        // are, for the checks to name.
        let mut crowd: Vec<DVec2> = (0..9).map(|k| DVec2::new(-m + 0.05 * (k % 3) as f64, -m + 0.05 * (k / 3) as f64)).collect();
        let before = crowd.clone();
        keep_apart(&mut crowd, &[], 0.05, w, h);
        assert_eq!(crowd, before);
        // Ten thousand anchors 0.075 px apart (0.6 px on a photo eight times the size): left
        // as they are, and at once (no 64 sweeps of 700 000 pairs).
        let mut dense: Vec<DVec2> = (0..10_000).map(|k| DVec2::new(20.0 + 0.075 * (k % 100) as f64, 20.0 + 0.075 * (k / 100) as f64)).collect();
        let before = dense.clone();
        keep_apart(&mut dense, &[], 0.125, w, h);
        assert_eq!(dense, before);
        // And ten thousand in one place (a piecewise pose may collapse a region): 50 million
        // pairs, not listed.
        let mut one = vec![DVec2::new(30.0, 30.0); 10_000];
        keep_apart(&mut one, &[], 0.125, w, h);
        assert!(one.iter().all(|p| *p == DVec2::new(30.0, 30.0)));
        // Ten thousand in one column 0.005 px apart (0.01 on a photo twice the size, too close
        // there already): left as they are, the sweep giving up early (the 50 million pairs
        // it would compare all lie in one strip).
        let mut column: Vec<DVec2> = (0..10_000).map(|k| DVec2::new(30.0, 0.005 * k as f64)).collect();
        let before = column.clone();
        keep_apart(&mut column, &[], 0.5, w, h);
        assert_eq!(column, before);
    }
}
