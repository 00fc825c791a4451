//! Keyframes, easing and anchors(t).
//!
//! A timeline is a list of poses (destination positions of every anchor). Time runs
//! `hold₀, duration₁, hold₁, duration₂, …`: the pose is held, then eased into the next.
//! `t ∈ [0, 1]` spans the whole timeline; `frames` frames sample it at t = k/(frames−1),
//! and the loop mode only decides the playback order of those frames.

use crate::error::{CoreError, Result};
use glam::DVec2;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Easing {
    Linear,
    /// CSS cubic-bezier(x1, y1, x2, y2) with x1, x2 ∈ [0, 1].
    CubicBezier(f64, f64, f64, f64),
}

impl Easing {
    pub const EASE_IN: Easing = Easing::CubicBezier(0.42, 0.0, 1.0, 1.0);
    pub const EASE_OUT: Easing = Easing::CubicBezier(0.0, 0.0, 0.58, 1.0);
    pub const EASE_IN_OUT: Easing = Easing::CubicBezier(0.42, 0.0, 0.58, 1.0);

    pub fn from_name(name: &str) -> Option<Easing> {
        Some(match name {
            "linear" => Easing::Linear,
            "ease-in" => Easing::EASE_IN,
            "ease-out" => Easing::EASE_OUT,
            "ease-in-out" => Easing::EASE_IN_OUT,
            _ => return None,
        })
    }

    /// The name if this is one of the named curves.
    pub fn name(&self) -> Option<&'static str> {
        match *self {
            Easing::Linear => Some("linear"),
            e if e == Easing::EASE_IN => Some("ease-in"),
            e if e == Easing::EASE_OUT => Some("ease-out"),
            e if e == Easing::EASE_IN_OUT => Some("ease-in-out"),
            _ => None,
        }
    }

    /// Progress in [0, 1] (y may overshoot for custom curves) at time fraction `u` ∈ [0, 1].
    pub fn apply(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match *self {
            Easing::Linear => u,
            Easing::CubicBezier(x1, y1, x2, y2) => {
                let bez = |a: f64, b: f64, s: f64| {
                    let m = 1.0 - s;
                    3.0 * m * m * s * a + 3.0 * m * s * s * b + s * s * s
                };
                // x(s) is monotone for x1, x2 in [0, 1]: bisection is exact enough and never diverges.
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..50 {
                    let mid = 0.5 * (lo + hi);
                    if bez(x1, x2, mid) < u {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                bez(y1, y2, 0.5 * (lo + hi))
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopMode {
    Once,
    Loop,
    PingPong,
}

impl LoopMode {
    pub fn from_name(name: &str) -> Option<LoopMode> {
        Some(match name {
            "once" => LoopMode::Once,
            "loop" => LoopMode::Loop,
            "ping-pong" => LoopMode::PingPong,
            _ => return None,
        })
    }
    pub fn name(self) -> &'static str {
        match self {
            LoopMode::Once => "once",
            LoopMode::Loop => "loop",
            LoopMode::PingPong => "ping-pong",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    /// Destination position of every anchor in this pose.
    pub positions: Vec<DVec2>,
    /// Seconds of the transition from the previous pose into this one (ignored for the first).
    pub duration: f64,
    /// Easing of that transition.
    pub easing: Easing,
    /// Seconds this pose is held.
    pub hold: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    pub keyframes: Vec<Keyframe>,
}

impl Timeline {
    pub fn new(keyframes: Vec<Keyframe>) -> Result<Timeline> {
        let Some(first) = keyframes.first() else {
            return Err(CoreError::BadRecipe { field: "keyframes".into(), message: "needs at least one keyframe".into() });
        };
        let n = first.positions.len();
        for (k, kf) in keyframes.iter().enumerate() {
            if kf.positions.len() != n {
                return Err(CoreError::BadRecipe {
                    field: format!("keyframes[{k}].positions"),
                    message: format!("has {} positions, expected {n} (one per anchor)", kf.positions.len()),
                });
            }
        }
        Ok(Timeline { keyframes })
    }

    /// Total seconds: all holds plus all transitions.
    pub fn duration(&self) -> f64 {
        self.keyframes.iter().enumerate().map(|(k, kf)| kf.hold + if k > 0 { kf.duration } else { 0.0 }).sum()
    }

    /// Anchor positions at normalised time `t` ∈ [0, 1] (clamped).
    pub fn positions_at(&self, t: f64) -> Vec<DVec2> {
        let kfs = &self.keyframes;
        let total = self.duration();
        let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
        if kfs.len() == 1 || total <= 0.0 {
            let k = if t >= 1.0 { kfs.len() - 1 } else { 0 };
            return kfs[k].positions.clone();
        }
        let mut rest = t * total;
        for k in 0..kfs.len() {
            if k > 0 {
                let d = kfs[k].duration;
                if rest < d {
                    let e = kfs[k].easing.apply(rest / d);
                    return kfs[k - 1]
                        .positions
                        .iter()
                        .zip(&kfs[k].positions)
                        .map(|(a, b)| *a + (*b - *a) * e)
                        .collect();
                }
                rest -= d;
            }
            if rest < kfs[k].hold {
                return kfs[k].positions.clone();
            }
            rest -= kfs[k].hold;
        }
        kfs[kfs.len() - 1].positions.clone()
    }
}

/// The times at which `frames` frames sample the timeline.
pub fn frame_times(frames: u32) -> Vec<f64> {
    match frames {
        0 => vec![],
        1 => vec![0.0],
        n => (0..n).map(|k| k as f64 / (n - 1) as f64).collect(),
    }
}

/// Frame indices in playback order for one cycle of the loop mode.
pub fn playback_order(frames: u32, mode: LoopMode) -> Vec<u32> {
    let fwd = 0..frames;
    match mode {
        LoopMode::Once | LoopMode::Loop => fwd.collect(),
        LoopMode::PingPong => fwd.clone().chain((1..frames.saturating_sub(1)).rev()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kf(x: f64, duration: f64, hold: f64) -> Keyframe {
        Keyframe { positions: vec![DVec2::new(x, 0.0)], duration, easing: Easing::Linear, hold }
    }

    #[test]
    fn linear_interpolation_with_holds() {
        // hold 1 s at 0, 2 s to 10, hold 1 s: total 4 s.
        let tl = Timeline::new(vec![kf(0.0, 0.0, 1.0), kf(10.0, 2.0, 1.0)]).unwrap();
        assert_eq!(tl.duration(), 4.0);
        assert_eq!(tl.positions_at(0.1)[0].x, 0.0);
        assert!((tl.positions_at(0.5)[0].x - 5.0).abs() < 1e-12);
        assert_eq!(tl.positions_at(0.9)[0].x, 10.0);
        assert_eq!(tl.positions_at(1.0)[0].x, 10.0);
    }

    #[test]
    fn easing_curves() {
        assert!((Easing::EASE_IN_OUT.apply(0.5) - 0.5).abs() < 1e-9);
        assert!(Easing::EASE_IN.apply(0.25) < 0.25);
        assert!(Easing::EASE_OUT.apply(0.25) > 0.25);
        assert_eq!(Easing::EASE_OUT.apply(1.0), 1.0);
    }

    #[test]
    fn playback_orders() {
        assert_eq!(playback_order(4, LoopMode::PingPong), vec![0, 1, 2, 3, 2, 1]);
        assert_eq!(playback_order(3, LoopMode::Loop), vec![0, 1, 2]);
        assert_eq!(frame_times(3), vec![0.0, 0.5, 1.0]);
    }

    #[test]
    fn mismatched_keyframes_are_refused() {
        let mut b = kf(1.0, 1.0, 0.0);
        b.positions.push(DVec2::ONE);
        let e = Timeline::new(vec![kf(0.0, 0.0, 0.0), b]).unwrap_err();
        assert_eq!(e.field(), Some("keyframes[1].positions"));
    }
}
