//! One case of the `warp` fuzz target, shared with the regression tests
//! (`tests/fuzz_regressions.rs` includes this file), so a crash replays exactly.
//! Image size, anchors, sigmas, pins, smoothing, method, poses and a probe point, NaN, ∞
//! and 1e308 included. Checks: no panic, output of the right size, finite maps, and the
//! first pose rendered again after the others gives the same frame.
use facewarp_core::Pinning;
use facewarp_core::{Method, RgbaImage, Warper};
use glam::DVec2;

#[cfg_attr(fuzzing, derive(arbitrary::Arbitrary))]
#[derive(Debug)]
pub struct Input {
    pub w: u8,
    pub h: u8,
    pub method: u8,
    pub corners: bool,
    pub border: u8,
    pub smoothing: f64,
    pub sigma: Option<f64>,
    pub anchors: Vec<(f64, f64, Option<f64>)>,
    pub poses: Vec<Vec<(f64, f64)>>,
    pub probe: (f64, f64),
}

pub fn run(input: &Input) {
    let (w, h) = (1 + input.w as u32 % 48, 1 + input.h as u32 % 48);
    let data: Vec<u8> = (0..w * h * 4).map(|i| (i * 37 % 251) as u8).collect();
    let mut warper = Warper::new(RgbaImage::new(w, h, data).unwrap());
    warper.set_method(Method::ALL[input.method as usize % Method::ALL.len()]);
    warper.set_pinning(Pinning { corners: input.corners, border: input.border as u32 % 8 });
    let _ = warper.set_smoothing(input.smoothing);
    let _ = warper.set_sigma_all(input.sigma);
    let anchors = &input.anchors[..input.anchors.len().min(40)];
    let src: Vec<DVec2> = anchors.iter().map(|a| DVec2::new(a.0, a.1)).collect();
    let sig: Vec<Option<f64>> = anchors.iter().map(|a| a.2).collect();
    let _ = warper.set_anchors(&src, &sig);
    let mut first: Option<(Vec<DVec2>, Vec<u8>)> = None;
    for pose in input.poses.iter().take(4) {
        // Each pose moves the anchors it lists; the rest stay.
        let dst: Vec<DVec2> = src.iter().enumerate().map(|(i, p)| pose.get(i).map_or(*p, |&(x, y)| DVec2::new(x, y))).collect();
        if let Ok(report) = warper.render(&dst) {
            assert_eq!(warper.output().len(), (w * h * 4) as usize);
            assert!(!report.condition.is_nan());
            if first.is_none() {
                first = Some((dst.clone(), warper.output().to_vec()));
            }
        }
        if let Ok(Some(q)) = warper.map_point(&dst, DVec2::new(input.probe.0, input.probe.1)) {
            assert!(q.x.is_finite() && q.y.is_finite(), "map_point gave {q:?}");
        }
    }
    // A frame does not depend on the frame before it (every pixel is written each time).
    if let Some((dst, frame)) = first {
        warper.render(&dst).expect("rendered before");
        assert!(warper.output() == &frame[..], "the same pose rendered differently after other poses");
    }
}
