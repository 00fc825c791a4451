//! The recipe's own tests: parsing, the fields it names when they are bad, round trips,
//! scaling and `configure`; `MINIMAL` is where other modules' tests start too.

use super::*;
use crate::warp::Warper;

/// A small valid recipe the tests of other modules start from too.
pub(crate) const MINIMAL: &str = r#"{"format":"facewarp-recipe","version":1,"image":{"width":100,"height":80},
    "anchors":[{"x":10,"y":10},{"x":50,"y":40}],
    "keyframes":[{},{"positions":[[12,10],[50,45]],"duration":2,"easing":"ease-in-out"}]}"#;

#[test]
fn parses_and_round_trips() {
    let r = Recipe::parse(MINIMAL).unwrap();
    assert_eq!(r.timeline.keyframes[0].positions, r.sources());
    assert_eq!(r.frame_count(), 51);
    let again = Recipe::parse(&r.to_json()).unwrap();
    assert_eq!(again, r);
}

#[test]
fn names_the_bad_field() {
    let cases = [
        (MINIMAL.replace("\"version\":1", "\"version\":2"), "version"),
        (MINIMAL.replace("[[12,10],[50,45]]", "[[12,10]]"), "keyframes[1].positions"),
        (MINIMAL.replace("[50,45]", "[50,1e308]"), "keyframes[1].positions[1][1]"),
        (MINIMAL.replace("\"ease-in-out\"", "\"bouncy\""), "keyframes[1].easing"),
        (MINIMAL.replace("\"duration\":2", "\"duration\":-1"), "keyframes[1].duration"),
        (MINIMAL.replace("{\"x\":50,\"y\":40}", "{\"x\":10.1,\"y\":10.1}"), "anchors[1]"),
        (MINIMAL.replace("\"version\":1,", "\"version\":1,\"colour\":3,"), "colour"),
        (MINIMAL.replace("\"image\":{\"width\":100,", "\"image\":{"), "image.width"),
        ("[1,2".to_string(), ""),
    ];
    for (text, field) in cases {
        let e = Recipe::parse(&text).unwrap_err();
        assert_eq!(e.code(), "BAD_RECIPE");
        assert_eq!(e.field(), Some(field), "{e}");
    }
}

#[test]
fn refuses_more_anchors_than_rbf_supports_only_for_rbf() {
    let anchors: Vec<String> = (0..1000).map(|i| format!("{{\"x\":{},\"y\":{}}}", 5 + (i % 40) * 12, 5 + (i / 40) * 12)).collect();
    let text = |method: &str| format!(
        r#"{{"format":"facewarp-recipe","version":1,"image":{{"width":512,"height":512}},"method":"{method}","anchors":[{}],"keyframes":[{{}}]}}"#,
        anchors.join(",")
    );
    let e = Recipe::parse(&text("rbf")).unwrap_err();
    assert_eq!(e.field(), Some("anchors"), "{e}");
    assert!(e.to_string().contains("1000"), "{e}");
    assert!(Recipe::parse(&text("piecewise")).is_ok());
}

#[test]
fn scaling_keeps_relative_positions() {
    let r = Recipe::parse(MINIMAL).unwrap().scaled_to(200, 160);
    assert!((r.anchors[1].pos.x - 100.5).abs() < 1e-9);
    assert!((r.timeline.keyframes[1].positions[1].y - 90.5).abs() < 1e-9);
}

#[test]
fn a_photo_of_another_shape_is_not_the_recipe_s() {
    let at = |w: u32, h: u32| {
        let mut r = Recipe::parse(MINIMAL).unwrap();
        (r.width, r.height) = (w, h);
        r
    };
    // The same shape, resized (rounded to whole pixels however small), or within 1 %.
    for ((rw, rh), (w, h)) in [((512, 512), (1024, 1024)), ((1666, 1136), (1024, 698)), ((1666, 1136), (40, 27)), ((1024, 698), (1666, 1136)), ((1000, 800), (1005, 800)), ((512, 512), (1, 1))] {
        assert_eq!(at(rw, rh).check_shape(w, h), Ok(()), "{rw}×{rh} on {w}×{h}");
    }
    // Another shape: a square recipe on a group photo, a landscape one on its portrait, 2 %.
    for ((rw, rh), (w, h), pct) in [((512, 512), (1666, 1136), "31.8"), ((200, 120), (120, 200), "177.8"), ((1000, 800), (1020, 800), "2.0")] {
        let e = at(rw, rh).check_shape(w, h).unwrap_err();
        assert_eq!(e.code(), "ASPECT_MISMATCH");
        let m = e.to_string();
        assert!(m.contains(&format!("{rw}×{rh} photo and this photo is {w}×{h}")) && m.contains(&format!("differ by {pct} %")), "{m}");
    }
}

#[test]
fn a_byte_order_mark_is_not_part_of_the_json() {
    assert_eq!(Recipe::parse(&format!("\u{feff}{MINIMAL}")).unwrap(), Recipe::parse(MINIMAL).unwrap());
}

#[test]
fn configure_sets_the_warper_up_as_the_recipe_says() {
    let text = MINIMAL.replace("\"image\"", "\"method\":\"rbf\",\"sigma\":7,\"smoothing\":0.5,\"pinning\":{\"corners\":false,\"border\":1},\"image\"");
    let r = Recipe::parse(&text).unwrap();
    let img = crate::image::RgbaImage::new(100, 80, vec![128; 100 * 80 * 4]).unwrap();
    let mut w = Warper::new(img.clone());
    r.configure(&mut w).unwrap();
    assert_eq!(w.method().name(), "rbf");
    assert_eq!(w.user_count(), 2);
    // Two user anchors plus one border pin per side (no corners).
    assert_eq!(w.all_sources().len(), 2 + 4);
    assert!(w.sigmas()[..2].iter().all(|&s| s == 7.0));
    // A photo of another size is refused, not silently misread.
    let mut small = Warper::new(crate::image::RgbaImage::new(50, 40, vec![0; 50 * 40 * 4]).unwrap());
    assert_eq!(r.configure(&mut small).unwrap_err().code(), "BAD_PARAMETER");
}
