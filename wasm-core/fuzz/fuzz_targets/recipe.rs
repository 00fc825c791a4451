//! Fuzz the recipe reader and what it feeds: any bytes as recipe text; a recipe that
//! parses is scaled, timed and interpolated, and must give finite positions.
#![no_main]
use facewarp_core::Recipe;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(r) = Recipe::parse(text) else { return };
    let _ = r.to_json();
    let frames = r.frame_count();
    assert!((1..=10_000).contains(&frames));
    for t in r.frame_times().into_iter().take(50).chain([f64::NAN, -1.0, 2.0]) {
        for p in r.timeline.positions_at(t) {
            assert!(p.x.is_finite() && p.y.is_finite());
        }
    }
    let s = r.scaled_to(1 + r.width / 3, 1 + r.height / 3);
    assert!(Recipe::parse(&s.to_json()).is_ok() || s.anchors.len() > 1);
});
