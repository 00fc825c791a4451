//! Inputs the fuzzer (wasm-core/fuzz, `cargo +nightly fuzz run warp`) once broke, replayed
//! through the fuzz target's own case code, so they stay fixed.
use facewarp_core::{RgbaImage, Warper};
use glam::DVec2;

#[path = "../fuzz/warp_case.rs"]
mod warp_case;
use warp_case::{run, Input};

/// crash-c44af271: no anchors, the polynomial baseline, a probe at -3.6e250 px: the map
/// overflowed to NaN. Probes far outside the image are now refused (BAD_PARAMETER).
#[test]
fn a_probe_far_outside_the_image_is_refused_not_nan() {
    run(&Input {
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
