//! Property tests over the core's public entry points, with fixed seeds (reproducible in
//! the normal test run). Inputs include the hostile values the reliability issue lists:
//! NaN, ±∞, 1e308, coincident and near-coincident anchors, zero/negative/huge sigmas.
use facewarp_core::Pinning;
use facewarp_core::Recipe;
use facewarp_core::{Method, RgbaImage, Warper};
use glam::DVec2;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config { cases, rng_seed: RngSeed::Fixed(20261213), failure_persistence: None, ..Config::default() }
}

/// Coordinates: mostly ordinary (inside or near a small image), sometimes hostile.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -5.0f64..45.0,
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308, -1e308, -0.0, 0.0, 1e-9, 39.0, 39.999_999]),
    ]
}

fn sigma() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        4 => Just(None),
        2 => (0.5f64..30.0).prop_map(Some),
        1 => prop::sample::select(vec![0.0, -1.0, 1e9, f64::NAN, f64::INFINITY, 1e-300]).prop_map(Some),
    ]
}

fn method() -> impl Strategy<Value = Method> {
    prop::sample::select(Method::ALL.to_vec())
}

fn image(w: u32, h: u32) -> RgbaImage {
    let data: Vec<u8> = (0..w * h * 4).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
    RgbaImage::new(w, h, data).expect("valid size")
}

/// Anchors spread over the image, at least `gap` px apart (a jittered grid).
fn spread(w: u32, h: u32, n: usize, jitter: &[f64]) -> Vec<DVec2> {
    let cols = (n as f64).sqrt().ceil() as usize;
    (0..n)
        .map(|i| {
            let (cx, cy) = ((i % cols) as f64 + 0.5, (i / cols) as f64 + 0.5);
            let rows = n.div_ceil(cols) as f64;
            let (jx, jy) = (jitter[(2 * i) % jitter.len()], jitter[(2 * i + 1) % jitter.len()]);
            DVec2::new((cx + 0.3 * jx) * (w as f64 - 1.0) / cols as f64, (cy + 0.3 * jy) * (h as f64 - 1.0) / rows)
        })
        .collect()
}

proptest! {
    #![proptest_config(config(400))]

    /// Whatever comes in, the core answers with a frame of the right size or an error with
    /// a code and a message; it never panics, and a mapped point is finite.
    #[test]
    fn any_input_gives_a_frame_or_an_error(
        w in 1u32..40, h in 1u32..40,
        src in prop::collection::vec((coord(), coord()), 0..14),
        moves in prop::collection::vec((coord(), coord()), 0..14),
        sigmas in prop::collection::vec(sigma(), 0..14),
        m in method(), corners in any::<bool>(), border in 0u32..4,
        smoothing in prop_oneof![Just(0.0), 0.0f64..10.0, Just(f64::NAN), Just(-1.0), Just(1e6)],
        global_sigma in sigma(),
    ) {
        let mut warper = Warper::new(image(w, h));
        warper.set_method(m);
        warper.set_pinning(Pinning { corners, border });
        let _ = warper.set_smoothing(smoothing);
        let _ = warper.set_sigma_all(global_sigma);
        let src: Vec<DVec2> = src.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let sig: Vec<Option<f64>> = (0..src.len()).map(|i| sigmas.get(i).copied().flatten()).collect();
        let set = warper.set_anchors(&src, &sig);
        // Destinations: the sources nudged, or hostile values where the move list says so.
        let dst: Vec<DVec2> = src.iter().enumerate().map(|(i, p)| match moves.get(i) {
            Some(&(dx, dy)) if dx.is_finite() && dy.is_finite() && dx.abs() < 50.0 => *p + DVec2::new(dx / 8.0, dy / 8.0),
            Some(&(dx, dy)) => DVec2::new(dx, dy),
            None => *p,
        }).collect();
        match warper.render(&dst) {
            Ok(report) => {
                prop_assert!(set.is_ok(), "render succeeded after set_anchors failed");
                prop_assert_eq!(warper.output().len(), (w * h * 4) as usize);
                prop_assert!(!report.condition.is_nan());
            }
            Err(e) => {
                prop_assert!(!e.code().is_empty());
                prop_assert!(!e.to_string().is_empty());
            }
        }
        if let Ok(Some(q)) = warper.map_point(&dst, DVec2::new(w as f64 / 2.0, h as f64 / 2.0)) {
            prop_assert!(q.x.is_finite() && q.y.is_finite(), "map_point gave {q:?}");
        }
    }

    /// Destinations equal to the sources give the photo back bit for bit, for every method.
    #[test]
    fn the_identity_pose_is_exact(w in 8u32..48, h in 8u32..48, n in 3usize..20,
                                  jitter in prop::collection::vec(-1.0f64..1.0, 8), m in method()) {
        let img = image(w, h);
        let mut warper = Warper::new(img.clone());
        warper.set_method(m);
        let src = spread(w, h, n, &jitter);
        if warper.set_anchors(&src, &vec![None; n]).is_ok() {
            if warper.render(&src).is_ok() {
                prop_assert!(warper.output() == img.data(), "{} changed the photo for the identity pose", m.name());
            }
        }
    }

    /// The local warps carry each destination anchor back to its source (they interpolate).
    #[test]
    fn local_warps_land_every_anchor(n in 3usize..16, jitter in prop::collection::vec(-1.0f64..1.0, 8),
                                     shift in prop::collection::vec((-2.0f64..2.0, -2.0f64..2.0), 16),
                                     m in prop::sample::select(vec![Method::Piecewise, Method::Rbf(facewarp_core::RbfForm::Displacement)])) {
        let (w, h) = (64, 64);
        let mut warper = Warper::new(image(w, h));
        warper.set_method(m);
        let src = spread(w, h, n, &jitter);
        warper.set_anchors(&src, &vec![None; n]).unwrap();
        let dst: Vec<DVec2> = src.iter().zip(&shift).map(|(p, &(dx, dy))| *p + DVec2::new(dx, dy)).collect();
        for (i, d) in dst.iter().enumerate() {
            if let Ok(Some(q)) = warper.map_point(&dst, *d) {
                prop_assert!(q.distance(src[i]) < 1e-6, "{}: anchor {i} lands at {q:?}, not {:?}", m.name(), src[i]);
            }
        }
    }

    /// Recipe text from anywhere: parsed, or refused with a named field; never a panic.
    #[test]
    fn any_recipe_text_parses_or_names_the_problem(junk in "\\PC{0,200}") {
        if let Err(e) = Recipe::parse(&junk) {
            prop_assert_eq!(e.code(), "BAD_RECIPE");
        }
    }

    /// The sample recipe with one number replaced by a hostile value: parsed (and then every
    /// time gives finite positions) or refused as a whole.
    #[test]
    fn a_sample_recipe_with_one_bad_number(which in 0usize..400, value in prop::sample::select(vec![
        "NaN", "1e308", "-1e308", "-1", "0", "1e9", "null", "\"x\"", "[]", "{}", "0.5", "10000", "-0.0", "1e-9",
    ]), t in prop_oneof![0.0f64..1.0, Just(f64::NAN), Just(-5.0), Just(1e300)]) {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../public/samples/astronaut.recipe.json")).unwrap();
        // Replace the which-th number in the text.
        let mut out = String::new();
        let mut count = 0;
        let mut chars = text.char_indices().peekable();
        let bytes = text.as_bytes();
        while let Some((i, c)) = chars.next() {
            let starts = (c.is_ascii_digit() || c == '-') && (i == 0 || !(bytes[i - 1] as char).is_ascii_alphanumeric() && bytes[i - 1] != b'.');
            if starts {
                let mut j = i + 1;
                while j < bytes.len() && (bytes[j].is_ascii_digit() || b".eE+-".contains(&bytes[j])) { j += 1; }
                if count == which { out.push_str(value); } else { out.push_str(&text[i..j]); }
                count += 1;
                while chars.peek().is_some_and(|&(k, _)| k < j) { chars.next(); }
            } else {
                out.push(c);
            }
        }
        match Recipe::parse(&out) {
            Ok(r) => {
                for p in r.timeline.positions_at(t) {
                    prop_assert!(p.x.is_finite() && p.y.is_finite());
                }
                let frames = r.frame_count();
                prop_assert!(frames >= 1 && frames <= 10_000, "frame count {frames}");
            }
            Err(e) => prop_assert_eq!(e.code(), "BAD_RECIPE"),
        }
    }
}
