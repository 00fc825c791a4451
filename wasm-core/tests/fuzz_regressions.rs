//! Inputs the fuzzer (wasm-core/fuzz, `cargo +nightly fuzz run warp`) once broke, replayed
//! through the same steps as the fuzz target, so they stay fixed.
use facewarp_core::anchors::Pinning;
use facewarp_core::{Method, RgbaImage, Warper};
use glam::DVec2;

struct Input {
    w: u8,
    h: u8,
    method: u8,
    corners: bool,
    border: u8,
    smoothing: f64,
    sigma: Option<f64>,
    anchors: Vec<(f64, f64, Option<f64>)>,
    poses: Vec<Vec<(f64, f64)>>,
    probe: (f64, f64),
}

/// The fuzz target's body (fuzz/fuzz_targets/warp.rs).
fn replay(input: Input) {
    let (w, h) = (1 + input.w as u32 % 48, 1 + input.h as u32 % 48);
    let data: Vec<u8> = (0..w * h * 4).map(|i| (i * 37 % 251) as u8).collect();
    let mut warper = Warper::new(RgbaImage::new(w, h, data).unwrap());
    warper.set_method(Method::ALL[input.method as usize % Method::ALL.len()]);
    warper.set_pinning(Pinning { corners: input.corners, border: input.border as u32 % 8 });
    let _ = warper.set_smoothing(input.smoothing);
    let _ = warper.set_sigma_all(input.sigma);
    let src: Vec<DVec2> = input.anchors.iter().map(|a| DVec2::new(a.0, a.1)).collect();
    let sig: Vec<Option<f64>> = input.anchors.iter().map(|a| a.2).collect();
    let _ = warper.set_anchors(&src, &sig);
    for pose in &input.poses {
        let dst: Vec<DVec2> = src.iter().enumerate().map(|(i, p)| pose.get(i).map_or(*p, |&(x, y)| DVec2::new(x, y))).collect();
        if let Ok(report) = warper.render(&dst) {
            assert_eq!(warper.output().len(), (w * h * 4) as usize);
            assert!(!report.condition.is_nan());
        }
        if let Ok(Some(q)) = warper.map_point(&dst, DVec2::new(input.probe.0, input.probe.1)) {
            assert!(q.x.is_finite() && q.y.is_finite(), "map_point gave {q:?}");
        }
    }
}

/// crash-c44af271: no anchors, the polynomial baseline, a probe at -3.6e250 px: the map
/// overflowed to NaN. Probes far outside the image are now refused (BAD_PARAMETER).
#[test]
fn a_probe_far_outside_the_image_is_refused_not_nan() {
    replay(Input {
        w: 255,
        h: 81,
        method: 113,
        corners: true,
        border: 81,
        smoothing: -7.906325487264787e-84,
        sigma: None,
        anchors: vec![],
        poses: vec![vec![]],
        probe: (-3.571216377619616e250, 2.1137067454e-314),
    });
    let mut w = Warper::new(RgbaImage::new(8, 8, vec![0; 256]).unwrap());
    let err = w.map_point(&[], DVec2::new(-3.6e250, 0.0)).unwrap_err();
    assert_eq!(err.code(), "BAD_PARAMETER");
}
