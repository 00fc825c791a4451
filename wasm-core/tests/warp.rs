//! Behaviour of the warps as a user would notice it: anchors land, identity is lossless,
//! the fast rasteriser matches a brute-force reference, RBF stays local, fits recover
//! known maps, random input never panics, and every error code can be reached.

mod common;

use common::*;
use facewarp_core::Pinning;
use facewarp_core::Mesh;
use facewarp_core::{internals::cross, Piecewise};
use facewarp_core::{RbfForm as Form, RbfField};
use facewarp_core::{Filter, Method, RgbaImage, Warper};
use glam::DVec2;

/// A warper with bilinear resampling: the map tests compare with a float bilinear reference
/// (the sharper filters are held to their own reference in the core's self-check).
fn warper(img: &RgbaImage, method: Method, src: &[DVec2]) -> Warper {
    let mut w = Warper::new(img.clone());
    w.set_method(method);
    w.set_filter(Filter::Bilinear);
    w.set_anchors(src, &[]).unwrap();
    w
}

fn moved(rng: &mut Rng, pts: &[DVec2], amount: f64) -> Vec<DVec2> {
    pts.iter().map(|p| *p + DVec2::new(rng.range(-amount, amount), rng.range(-amount, amount))).collect()
}

#[test]
fn every_anchor_lands_on_its_destination() {
    let img = texture(300, 240, 1);
    let mut rng = Rng(7);
    for method in [Method::Piecewise, Method::Rbf(facewarp_core::RbfForm::Displacement), Method::Rbf(facewarp_core::RbfForm::Paper)] {
        for _ in 0..5 {
            let src = random_anchors(&mut rng, 25, 300, 240, 20.0, 15.0);
            let dst = moved(&mut rng, &src, 3.0);
            let mut w = warper(&img, method, &src);
            for (s, d) in src.iter().zip(&dst) {
                let q = w.map_point(&dst, *d).unwrap().expect("anchor inside the mesh");
                assert!(q.distance(*s) < 0.01, "{method:?}: anchor maps to {q:?}, expected {s:?}");
            }
        }
    }
}

#[test]
fn identity_gives_the_photo_back_bit_for_bit() {
    let img = fixture("astronaut.png");
    let mut rng = Rng(3);
    let src = random_anchors(&mut rng, 40, 512, 512, 10.0, 8.0);
    for method in Method::ALL {
        let mut w = warper(&img, method, &src);
        w.render(&src).unwrap();
        assert!(w.output() == img.data(), "{method:?} changed pixels for src == dst");
    }
    // The general paths too, not only the identity shortcut.
    let all: Vec<DVec2> = src.iter().copied().chain([DVec2::ZERO, DVec2::new(511.0, 0.0), DVec2::new(511.0, 511.0), DVec2::new(0.0, 511.0)]).collect();
    let mesh = Mesh::delaunay(&all).unwrap();
    let field = RbfField::fit(Form::Displacement, &all, &all, &vec![6.0; all.len()], 0.0).unwrap();
    let mut map = Vec::new();
    field.fill_map(512, 512, &mut map);
    for f in Filter::ALL {
        let mut out = vec![0u8; img.data().len()];
        Piecewise::new(&mesh, &all, &all, 512, 512).render(&img, &mut out, f);
        assert!(out == img.data(), "piecewise rasteriser is not lossless for the identity ({f:?})");
        facewarp_core::internals::resample_map(&img, &map, &mut out, f);
        assert!(out == img.data(), "RBF resampling is not lossless for the identity ({f:?})");
    }
}

#[test]
fn piecewise_matches_a_brute_force_reference() {
    let img = fixture("astronaut.png");
    let (w, h) = (512u32, 512u32);
    let mut rng = Rng(11);
    for round in 0..3 {
        let src = random_anchors(&mut rng, 30 + 20 * round, w, h, 30.0, 20.0);
        let dst = moved(&mut rng, &src, 4.0);
        let mut warp = warper(&img, Method::Piecewise, &src);
        let report = warp.render(&dst).unwrap();
        let all_src = warp.all_sources().to_vec();
        let all_dst: Vec<DVec2> = dst.iter().copied().chain(all_src[dst.len()..].iter().copied()).collect();
        let tris = warp.triangles().unwrap().to_vec();
        let mut worst = 0.0f64;
        for y in 0..h {
            for x in 0..w {
                let p = DVec2::new(x as f64, y as f64);
                // Per pixel: find a destination triangle by barycentric coordinates.
                let mut q = None;
                for (k, t) in tris.iter().enumerate() {
                    if report.folded_triangles.contains(&(k as u32)) {
                        continue;
                    }
                    let [a, b, c] = t.map(|i| all_dst[i as usize]);
                    let area = cross(a, b, c);
                    let (l0, l1, l2) = (cross(b, c, p) / area, cross(c, a, p) / area, cross(a, b, p) / area);
                    if l0 >= -1e-9 && l1 >= -1e-9 && l2 >= -1e-9 {
                        let [sa, sb, sc] = t.map(|i| all_src[i as usize]);
                        q = Some(sa * l0 + sb * l1 + sc * l2);
                        break;
                    }
                }
                let q = q.unwrap_or(p);
                let want = sample_reference(&img, q.x, q.y);
                let i = ((y * w + x) * 4) as usize;
                for c in 0..4 {
                    worst = worst.max((warp.output()[i + c] as f64 - want[c]).abs());
                }
            }
        }
        assert!(worst <= 1.0, "round {round}: max difference {worst} levels");
    }
}

#[test]
fn a_covering_warp_writes_every_pixel() {
    // With the corners pinned, the rasteriser paints no copy of the photo underneath:
    // every pixel must come from a triangle. Rendering over three different backgrounds
    // must give the same frame. Some anchors hold still, so the still triangles' copy of
    // the photo is covered too; the last rounds fold the mesh.
    let img = fixture("astronaut.png");
    let (w, h) = (512u32, 512u32);
    let mut rng = Rng(5);
    let corners = [DVec2::ZERO, DVec2::new(511.0, 0.0), DVec2::new(511.0, 511.0), DVec2::new(0.0, 511.0)];
    let edge = [DVec2::new(200.0, 0.0), DVec2::new(511.0, 300.0), DVec2::new(90.0, 511.0), DVec2::new(0.0, 128.0)];
    let mut folded_rounds = 0;
    for round in 0..8 {
        // Rounds 4 on move anchors farther than they are apart: folds.
        let (inset, reach) = if round < 4 { (12.0, 4.0) } else { (40.0, 30.0) };
        let src = random_anchors(&mut rng, 20 + 15 * (round % 4), w, h, inset, 20.0);
        let mut dst = moved(&mut rng, &src, reach);
        for d in dst.iter_mut().zip(&src).step_by(3) {
            *d.0 = *d.1;
        }
        let pins: Vec<DVec2> = corners.iter().chain(if round % 2 == 0 { &edge[..] } else { &[] }).copied().collect();
        let all_src: Vec<DVec2> = src.iter().chain(&pins).copied().collect();
        let all_dst: Vec<DVec2> = dst.iter().chain(&pins).copied().collect();
        let mesh = Mesh::delaunay(&all_src).unwrap();
        let pw = Piecewise::new(&mesh, &all_src, &all_dst, w, h);
        assert!(pw.covers(), "round {round}: expected a covering warp");
        folded_rounds += !pw.folded.is_empty() as u32;
        let frames: Vec<Vec<u8>> = [vec![0u8; img.data().len()], vec![255u8; img.data().len()], img.data().to_vec()]
            .into_iter()
            .map(|mut out| {
                pw.render(&img, &mut out, Filter::Bilinear);
                out
            })
            .collect();
        assert!(frames[0] == frames[1] && frames[1] == frames[2], "round {round}: some pixel kept its background");
        assert!(frames[0] != img.data(), "round {round}: nothing moved");
    }
    assert!(folded_rounds >= 2, "only {folded_rounds} rounds folded");
    // Not covering: a corner missing, a vertex on the frame's edge that moves, a vertex
    // outside the frame. Those keep the photo underneath (pixels outside every triangle).
    let inner = [DVec2::new(100.0, 100.0), DVec2::new(300.0, 120.0), DVec2::new(200.0, 350.0)];
    let with = |extra: &[DVec2]| -> Vec<DVec2> { inner.iter().chain(&corners).chain(extra).copied().collect() };
    let check = |src: Vec<DVec2>, dst: Vec<DVec2>, why: &str| {
        let mesh = Mesh::delaunay(&src).unwrap();
        let pw = Piecewise::new(&mesh, &src, &dst, w, h);
        assert!(!pw.covers(), "{why}: reported as covering");
        let mut a = img.data().to_vec();
        pw.render(&img, &mut a, Filter::Bilinear);
        let mut b = vec![0u8; img.data().len()];
        pw.render(&img, &mut b, Filter::Bilinear);
        assert!(a == b, "{why}: the photo underneath was not painted first");
    };
    let s = with(&[]);
    check(s[..6].to_vec(), s[..6].iter().map(|p| *p + DVec2::new(if p.x > 0.0 && p.x < 511.0 { 3.0 } else { 0.0 }, 0.0)).collect(), "a missing corner");
    let s = with(&[DVec2::new(250.0, 0.0)]);
    let mut d = s.clone();
    d[7].y = 6.0;
    check(s, d, "an edge vertex moving inwards");
    let s = with(&[DVec2::new(250.0, -10.0)]);
    check(s.clone(), s, "a vertex outside the frame");
}

#[test]
fn rbf_is_local() {
    // One anchor on the nose moved 4 px, pins on. Beyond 3 sigma the displacement is under
    // 1.2 % of the move (< 0.06 px): on average pixels there change by far less than a level
    // (a sharp edge such as an iris can still shift by a few levels). Beyond 4 sigma it is
    // below the resampler's 1/256 px step and the photo is untouched, bit for bit.
    let img = fixture("astronaut.png");
    let src = vec![DVec2::new(224.0, 129.0)];
    let dst = vec![DVec2::new(228.0, 126.0)];
    let sigma = 10.0;
    let mut w = Warper::new(img.clone());
    w.set_method(Method::Rbf(facewarp_core::RbfForm::Displacement));
    w.set_anchors(&src, &[Some(sigma)]).unwrap();
    w.render(&dst).unwrap();
    let mut changed_near = 0;
    let (mut ring_sum, mut ring_n) = (0.0, 0);
    for y in 0..512u32 {
        for x in 0..512u32 {
            let p = DVec2::new(x as f64, y as f64);
            let i = ((y * 512 + x) * 4) as usize;
            let diff = (0..3).map(|c| (w.output()[i + c] as i32 - img.data()[i + c] as i32).abs()).max().unwrap();
            let r = p.distance(dst[0]).min(p.distance(src[0]));
            if r > 4.0 * sigma {
                assert_eq!(diff, 0, "pixel ({x}, {y}) at {r:.1} px changed by {diff}");
            } else if r > 3.0 * sigma {
                ring_sum += diff as f64;
                ring_n += 1;
            } else if diff > 0 {
                changed_near += 1;
            }
        }
    }
    assert!(changed_near > 200, "the moved anchor changed only {changed_near} pixels");
    let ring_mean = ring_sum / ring_n as f64;
    assert!(ring_mean < 0.1, "between 3 and 4 sigma pixels changed by {ring_mean:.3} levels on average");
}

#[test]
fn rbf_field_matches_exact_evaluation() {
    let mut rng = Rng(5);
    let src = random_anchors(&mut rng, 60, 256, 256, 20.0, 10.0);
    let dst = moved(&mut rng, &src, 3.0);
    let sig: Vec<f64> = (0..60).map(|_| rng.range(4.0, 12.0)).collect();
    let f = RbfField::fit(Form::Displacement, &src, &dst, &sig, 0.0).unwrap();
    let mut map = Vec::new();
    f.fill_map(256, 256, &mut map);
    let mut worst = 0.0f64;
    for y in 0..256 {
        for x in 0..256 {
            let q = f.map_point(DVec2::new(x as f64, y as f64));
            let i = 2 * (y * 256 + x);
            worst = worst.max((map[i] - q.x).abs()).max((map[i + 1] - q.y).abs());
        }
    }
    assert!(worst < 0.01, "field differs from exact evaluation by {worst} px");
}

#[test]
fn folds_are_reported() {
    let img = texture(200, 200, 2);
    let src = vec![DVec2::new(80.0, 100.0), DVec2::new(120.0, 100.0), DVec2::new(100.0, 70.0), DVec2::new(100.0, 130.0)];
    // Drag the left anchor far past the right one: triangles flip.
    let mut dst = src.clone();
    dst[0] = DVec2::new(150.0, 100.0);
    let mut w = warper(&img, Method::Piecewise, &src);
    let r = w.render(&dst).unwrap();
    assert!(!r.folded_triangles.is_empty());
    let ok = w.render(&src.iter().map(|p| *p + DVec2::new(1.0, 0.0)).collect::<Vec<_>>()).unwrap();
    assert!(ok.folded_triangles.is_empty());
    w.set_method(Method::Rbf(facewarp_core::RbfForm::Displacement));
    w.set_sigma_all(Some(25.0)).unwrap();
    let r = w.render(&dst).unwrap();
    assert!(r.fold_pixels > 0, "RBF fold not reported");
    assert!(w.fold_mask().iter().any(|&m| m == 1));
}

#[test]
fn random_input_never_panics_or_produces_nan() {
    let mut rng = Rng(99);
    for case in 0..120 {
        let (w, h) = (rng.below(120) as u32 + 1, rng.below(120) as u32 + 1);
        let img = texture(w, h, case);
        let n = rng.below(30);
        let m = facewarp_core::internals::margin(w, h);
        let src: Vec<DVec2> = (0..n).map(|_| DVec2::new(rng.range(-m, w as f64 + m), rng.range(-m, h as f64 + m))).collect();
        let dst: Vec<DVec2> = (0..n).map(|_| DVec2::new(rng.range(-m, w as f64 + m), rng.range(-m, h as f64 + m))).collect();
        let method = Method::ALL[rng.below(6)];
        let mut warp = Warper::new(img.clone());
        warp.set_method(method);
        warp.set_pinning(Pinning { corners: rng.below(4) != 0, border: rng.below(3) as u32 });
        if rng.below(2) == 0 {
            let _ = warp.set_smoothing(rng.range(0.0, 0.1));
        }
        if warp.set_anchors(&src, &[]).is_err() {
            continue;
        }
        match warp.render(&dst) {
            Ok(_) => assert_eq!(warp.output().len(), (w * h * 4) as usize),
            Err(e) => assert!(
                ["SINGULAR_SYSTEM", "TOO_FEW_ANCHORS", "ANCHORS_TOO_CLOSE", "ANCHOR_OUT_OF_BOUNDS"].contains(&e.code()),
                "case {case}: unexpected {e}"
            ),
        }
    }
}

#[test]
fn every_error_code_is_reachable() {
    use facewarp_core::Recipe;
    let img = texture(64, 64, 1);
    let code = |r: facewarp_core::Result<_>| r.map(|_: ()| ()).unwrap_err().code();
    assert_eq!(RgbaImage::new(4, 4, vec![0; 10]).unwrap_err().code(), "BAD_IMAGE");
    let mut w = Warper::new(img.clone());
    assert_eq!(code(w.set_anchors(&[DVec2::new(f64::NAN, 1.0)], &[])), "ANCHOR_NOT_FINITE");
    assert_eq!(code(w.set_anchors(&[DVec2::new(1e308, 1.0)], &[])), "ANCHOR_OUT_OF_BOUNDS");
    let close = w.set_anchors(&[DVec2::new(10.0, 10.0), DVec2::new(10.0, 10.0 + 1e-9)], &[]).unwrap_err();
    assert_eq!(close.code(), "ANCHORS_TOO_CLOSE");
    assert!(close.to_string().contains("anchors 0 and 1"));
    let many: Vec<DVec2> = (0..10_001).map(|i| DVec2::new((i % 64) as f64, (i / 64 % 64) as f64)).collect();
    assert_eq!(code(w.set_anchors(&many, &[])), "TOO_MANY_ANCHORS");
    assert_eq!(code(w.set_anchors(&[DVec2::new(5.0, 5.0)], &[Some(0.0)])), "BAD_PARAMETER");
    assert_eq!(code(w.set_smoothing(-1.0)), "BAD_PARAMETER");
    assert_eq!(Method::from_name("swirl").unwrap_err().code(), "UNKNOWN_METHOD");

    w.set_anchors(&[DVec2::new(20.0, 20.0), DVec2::new(40.0, 40.0)], &[]).unwrap();
    assert_eq!(w.render(&[DVec2::ZERO]).unwrap_err().code(), "ANCHOR_COUNT_MISMATCH");
    w.set_pinning(Pinning::NONE);
    assert_eq!(w.render(&[DVec2::new(21.0, 20.0), DVec2::new(40.0, 40.0)]).unwrap_err().code(), "TOO_FEW_ANCHORS");
    w.set_anchors(&[DVec2::new(10.0, 10.0), DVec2::new(20.0, 20.0), DVec2::new(30.0, 30.0)], &[]).unwrap();
    assert_eq!(w.render(&[DVec2::new(11.0, 10.0), DVec2::new(20.0, 20.0), DVec2::new(30.0, 30.0)]).unwrap_err().code(), "SINGULAR_SYSTEM");
    w.set_method(Method::Rbf(facewarp_core::RbfForm::Displacement));
    let e = w.render(&[DVec2::new(20.0, 20.0), DVec2::new(20.0, 20.2), DVec2::new(30.0, 30.0)]).unwrap_err();
    assert_eq!(e.code(), "ANCHORS_TOO_CLOSE");
    assert!(e.to_string().contains("destination"));
    let too_many_rbf: Vec<DVec2> = (0..1001).map(|i| DVec2::new((i % 40) as f64 * 1.5, (i / 40) as f64 * 2.0)).collect();
    w.set_anchors(&too_many_rbf, &[]).unwrap();
    assert_eq!(w.render(&too_many_rbf).unwrap_err().code(), "TOO_MANY_ANCHORS");
    assert_eq!(Recipe::parse("{").unwrap_err().code(), "BAD_RECIPE");
    let r = Recipe::parse(r#"{"format":"facewarp-recipe","version":1,"image":{"width":64,"height":64},"anchors":[],"keyframes":[{}]}"#).unwrap();
    assert_eq!(code(r.check_shape(96, 64)), "ASPECT_MISMATCH");
}

#[test]
fn zero_and_one_anchor() {
    let img = texture(50, 40, 4);
    for method in Method::ALL {
        let mut w = warper(&img, method, &[]);
        w.render(&[]).unwrap();
        assert!(w.output() == img.data(), "{method:?}: zero anchors is not the identity");
    }
    // One anchor with RBF and pins off: a local translation, no NaN, the anchor lands.
    let mut w = Warper::new(img.clone());
    w.set_method(Method::Rbf(facewarp_core::RbfForm::Displacement));
    w.set_pinning(Pinning::NONE);
    w.set_anchors(&[DVec2::new(25.0, 20.0)], &[]).unwrap();
    w.render(&[DVec2::new(27.0, 21.0)]).unwrap();
    let q = w.map_point(&[DVec2::new(27.0, 21.0)], DVec2::new(27.0, 21.0)).unwrap().unwrap();
    assert!(q.distance(DVec2::new(25.0, 20.0)) < 1e-9);
    assert!(w.output() != img.data());
}

#[test]
fn rbf_grid_render_matches_exact_evaluation() {
    // A strong expression on the real photo: every pixel compared with exact RBF evaluation
    // and float (unrounded) bilinear sampling. Rounding to whole levels alone gives about
    // 0.25 levels on average where pixels move; the grid's 0.05 px bound adds at most about
    // a level at the sharpest edges (measured here: mean 0.14, max 1.19).
    let img = fixture("astronaut.png");
    let mut rng = Rng(21);
    let src = random_anchors(&mut rng, 40, 512, 512, 140.0, 14.0);
    let dst = moved(&mut rng, &src, 6.0);
    let mut w = warper(&img, Method::Rbf(facewarp_core::RbfForm::Displacement), &src);
    w.render(&dst).unwrap();
    let out = w.output().to_vec();
    let all_src = w.all_sources().to_vec();
    let all_dst: Vec<DVec2> = dst.iter().copied().chain(all_src[dst.len()..].iter().copied()).collect();
    let field = RbfField::fit(Form::Displacement, &all_src, &all_dst, w.sigmas(), 0.0).unwrap();
    let (mut worst, mut sum) = (0.0f64, 0.0f64);
    let mut at = (0, 0);
    for y in 0..512u32 {
        for x in 0..512u32 {
            let q = field.map_point(DVec2::new(x as f64, y as f64));
            let want = sample_reference(&img, q.x, q.y);
            let i = ((y * 512 + x) * 4) as usize;
            for c in 0..3 {
                let d = (out[i + c] as f64 - want[c]).abs();
                if d > worst {
                    worst = d;
                    at = (x, y);
                }
                sum += d;
            }
        }
    }
    let mean = sum / (512.0 * 512.0 * 3.0);
    eprintln!("grid render vs exact: mean {mean:.4}, max {worst} at {at:?}");
    assert!(mean < 0.3, "mean difference {mean:.4} levels");
    assert!(worst <= 2.0, "max difference {worst} levels");
}

/// Variance of the Laplacian of the grey levels over a box: the sharpness measure.
fn laplacian_variance(rgba: &[u8], w: usize, (x0, y0, x1, y1): (usize, usize, usize, usize)) -> f64 {
    let g = |x: usize, y: usize| {
        let i = (y * w + x) * 4;
        0.299 * rgba[i] as f64 + 0.587 * rgba[i + 1] as f64 + 0.114 * rgba[i + 2] as f64
    };
    let mut v = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            v.push(g(x - 1, y) + g(x + 1, y) + g(x, y - 1) + g(x, y + 1) - 4.0 * g(x, y));
        }
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / v.len() as f64
}

#[test]
fn a_moving_face_stays_sharp_with_the_default_filter() {
    // The mouth region of the astronaut moved by about half a pixel, as in-between frames of
    // an animation are (the worst case: here every kernel is at its softest). Measured:
    // bilinear keeps 0.36 of the Laplacian variance, bicubic (the default) 0.58, Lanczos-3
    // 0.82. Identity stays bit-exact for all
    // three (identity_gives_the_photo_back_bit_for_bit).
    let img = fixture("astronaut.png");
    let mouth = (195, 135, 255, 170);
    let src: Vec<DVec2> = [(180.0, 120.0), (270.0, 120.0), (180.0, 185.0), (270.0, 185.0), (225.0, 150.0), (225.0, 100.0), (225.0, 200.0), (160.0, 150.0), (290.0, 150.0)]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect();
    let dst: Vec<DVec2> = src.iter().map(|p| if p.x > 170.0 && p.x < 280.0 && p.y > 110.0 && p.y < 195.0 { *p + DVec2::new(0.45, 0.55) } else { *p }).collect();
    let before = laplacian_variance(img.data(), 512, mouth);
    let ratio = |f: Filter, m: Method| {
        let mut w = Warper::new(img.clone());
        w.set_method(m);
        w.set_filter(f);
        w.set_anchors(&src, &[]).unwrap();
        w.render(&dst).unwrap();
        laplacian_variance(w.output(), 512, mouth) / before
    };
    for m in [Method::Piecewise, Method::Rbf(facewarp_core::RbfForm::Displacement)] {
        let (bl, bc, lz) = (ratio(Filter::Bilinear, m), ratio(Filter::Bicubic, m), ratio(Filter::Lanczos3, m));
        assert!(bl < 0.7, "{m:?}: bilinear kept {bl:.2} of the sharpness (expected the known loss)");
        assert!(bc > 0.5 && bc > bl + 0.15, "{m:?}: bicubic kept {bc:.2} (bilinear {bl:.2})");
        assert!(lz >= bc - 0.02, "{m:?}: Lanczos-3 kept {lz:.2}, bicubic {bc:.2}");
    }
    assert_eq!(Warper::new(img.clone()).filter(), Filter::Bicubic);
}

/// The frame put together from `bands`, each drawn by a warper of its own (`make`, as the
/// page's worker pool draws it) at `dst`: each band's rows, or the whole output of a band
/// that says it drew the whole frame (an RBF band that folds). Also: which bands drew whole,
/// the fold pixels they found, and their fold marks put together the same way.
fn frame_from_bands(make: impl Fn() -> Warper, dst: &[DVec2], bands: &[(u32, u32)]) -> (Vec<u8>, Vec<bool>, u32, Vec<u8>) {
    let (mut got, mut marks, mut whole, mut folds) = (Vec::new(), Vec::new(), Vec::new(), 0);
    let mut full: Option<(Vec<u8>, Vec<u8>, u32)> = None;
    for &(lo, hi) in bands {
        let mut band = make();
        band.set_rows(lo, hi).unwrap();
        let report = band.render(dst).unwrap();
        let w = band.image().width as usize;
        if got.is_empty() {
            (got, marks) = (vec![0u8; band.output().len()], vec![0u8; band.fold_mask().len()]);
        }
        whole.push(report.drew_whole);
        if report.drew_whole {
            full = Some((band.output().to_vec(), band.fold_mask().to_vec(), report.fold_pixels));
        }
        let r = lo as usize * w * 4..hi as usize * w * 4;
        got[r.clone()].copy_from_slice(&band.output()[r]);
        let m = lo as usize * w..hi as usize * w;
        marks[m.clone()].copy_from_slice(&band.fold_mask()[m]);
        folds += report.fold_pixels;
    }
    match full {
        Some((frame, mask, n)) => (frame, whole, n, mask),
        None => (got, whole, folds, marks),
    }
}

fn bytes_differing(a: &[u8], b: &[u8]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

/// A frame drawn band by band (each band by a warper of its own, as the page's worker pool
/// draws it) is the frame drawn whole, byte for byte, for every local method and filter,
/// with folds and without, wherever the cuts fall (thin bands, a row alone at the cut);
/// RBF's fold pixels and marks too (a band's fold test reads the row past its last).
#[test]
fn a_frame_drawn_in_bands_is_the_frame_drawn_whole() {
    let img = fixture("astronaut.png");
    let (w, h) = (img.width, img.height);
    let mut rng = Rng(11);
    let src = random_anchors(&mut rng, 40, w, h, 40.0, 30.0);
    let mut rbf_folded = 0;
    let cuts: [&[(u32, u32)]; 3] = [&[(0, 97), (97, 300), (300, h)], &[(0, 150), (150, 151), (151, 153), (153, h)], &[(0, 1), (1, h - 1), (h - 1, h)]];
    for amount in [4.0, 25.0] {
        let dst = moved(&mut rng, &src, amount);
        for method in [Method::Piecewise, Method::Smooth, Method::Rbf(facewarp_core::RbfForm::Displacement), Method::Rbf(facewarp_core::RbfForm::Paper)] {
            for filter in [Filter::Bilinear, Filter::Bicubic] {
                let mut whole = Warper::new(img.clone());
                whole.set_method(method);
                whole.set_filter(filter);
                whole.set_anchors(&src, &[]).unwrap();
                let report = whole.render(&dst).unwrap();
                let make = || {
                    let mut band = Warper::new(img.clone());
                    band.set_method(method);
                    band.set_filter(filter);
                    band.set_anchors(&src, &[]).unwrap();
                    band
                };
                assert!(make().draws_bands());
                for bands in cuts {
                    let (frame, drew_whole, folds, marks) = frame_from_bands(make, &dst, bands);
                    let differ = bytes_differing(whole.output(), &frame);
                    assert_eq!(differ, 0, "{method:?} {filter:?}, moves up to {amount} px, bands {bands:?}: {differ} bytes differ");
                    if matches!(method, Method::Rbf(_)) {
                        assert_eq!(folds, report.fold_pixels, "{method:?}, {amount} px, bands {bands:?}: fold pixels");
                        assert_eq!(bytes_differing(whole.fold_mask(), &marks), 0, "{method:?}, {amount} px, bands {bands:?}: fold marks");
                        // Only a band that folds draws the whole frame.
                        let folded = report.fold_pixels > 0 || report.piecewise_triangles > 0;
                        assert_eq!(drew_whole.iter().any(|&d| d), folded, "{method:?}, {amount} px, bands {bands:?}: drew whole {drew_whole:?}");
                        rbf_folded += folded as usize;
                    } else {
                        assert!(drew_whole.iter().all(|&d| !d));
                    }
                }
            }
        }
    }
    eprintln!("RBF frames that folded: {rbf_folded}");
    let mut bad = Warper::new(img.clone());
    assert!(bad.set_rows(10, 10).is_err());
    assert!(bad.set_rows(0, h + 1).is_err());
    bad.set_method(Method::Global(facewarp_core::GlobalKind::Perspective));
    assert!(!bad.draws_bands());
}

/// A recipe of the astronaut's 68 face landmarks (`tests/fixtures`), each anchor tagged with
/// its landmark (so the mouth's inside is painted as it opens), on a `w`×`h` photo.
fn landmark_recipe(w: u32, h: u32) -> facewarp_core::Recipe {
    let lm: Vec<[f64; 2]> = serde_json::from_str(&std::fs::read_to_string(format!("{}/../tests/fixtures/astronaut-landmarks.json", env!("CARGO_MANIFEST_DIR"))).unwrap()).unwrap();
    let anchors: Vec<String> = lm.iter().enumerate().map(|(i, p)| format!(r#"{{"x":{},"y":{},"landmark":{i}}}"#, p[0], p[1])).collect();
    let text = format!(r#"{{"format":"facewarp-recipe","version":1,"image":{{"width":{w},"height":{h}}},"method":"piecewise","anchors":[{}],"keyframes":[{{}}]}}"#, anchors.join(","));
    facewarp_core::Recipe::parse(&text).unwrap()
}

/// A warper on `img` set up as `recipe` says, drawing with `method`.
fn configured(img: &facewarp_core::RgbaImage, recipe: &facewarp_core::Recipe, method: Method) -> Warper {
    let mut wp = Warper::new(img.clone());
    recipe.configure(&mut wp).unwrap();
    wp.set_method(method);
    wp
}

/// The landmarks `src` with the lower lip and jaw (56–59, 65–67) `by` px down: the mouth opens.
fn mouth_open(src: &[DVec2], by: f64) -> Vec<DVec2> {
    src.iter().enumerate().map(|(i, p)| if (56..=59).contains(&i) || (65..=67).contains(&i) { *p + DVec2::new(0.0, by) } else { *p }).collect()
}

/// The mouth's inside, painted where a pose opens the mouth, is the whole frame's in every
/// band too (it blends over the warped pixel beneath, row by row), for every local method.
#[test]
fn a_frame_with_the_mouth_open_drawn_in_bands_is_the_frame_drawn_whole() {
    let img = fixture("astronaut.png");
    let (w, h) = (img.width, img.height);
    let recipe = landmark_recipe(w, h);
    let src = recipe.sources();
    let dst = mouth_open(&src, 9.0);
    for method in [Method::Piecewise, Method::Smooth, Method::Rbf(facewarp_core::RbfForm::Displacement)] {
        let make = || configured(&img, &recipe, method);
        let mut whole = make();
        whole.render(&dst).unwrap();
        // Cuts through the mouth (rows 140–160 of the 512² sample) and away from it.
        for bands in [[(0, 148), (148, h)], [(0, 151), (151, h)], [(0, 300), (300, h)]] {
            let (frame, _, _, _) = frame_from_bands(make, &dst, &bands);
            let differ = bytes_differing(whole.output(), &frame);
            assert_eq!(differ, 0, "{method:?}, bands {bands:?}: {differ} bytes differ");
        }
    }
}

/// An RBF frame drawn in bands where it folds: the triangles redrawn piecewise are chosen
/// from the whole frame's fold pixels, which a band does not see, so the band that finds a
/// fold draws the whole frame and says so. The pose: the sample's smile with anchor 21 (the
/// lower lip) dragged 15 px down, whose folds lie above row 200 in triangles reaching below
/// it (each band's own rows put together, the lower band draws those triangles' lower parts
/// by the RBF map: a seam).
#[test]
fn an_rbf_band_that_folds_draws_the_whole_frame() {
    use facewarp_core::Recipe;
    let img = fixture("astronaut.png");
    let h = img.height;
    let recipe = Recipe::parse(&std::fs::read_to_string(format!("{}/../public/samples/astronaut.recipe.json", env!("CARGO_MANIFEST_DIR"))).unwrap()).unwrap();
    let mut dst = recipe.timeline.positions_at(recipe.timeline.duration());
    dst[20] += DVec2::new(2.0, 15.0);
    let make = || configured(&img, &recipe, Method::Rbf(facewarp_core::RbfForm::Displacement));
    let mut whole = make();
    let report = whole.render(&dst).unwrap();
    assert!(report.piecewise_triangles > 0, "the pose folds, and its folds are redrawn piecewise");
    assert!(!report.drew_whole, "no band was asked for");
    let bands = [(0, 200), (200, h)];
    let (frame, drew_whole, folds, _) = frame_from_bands(make, &dst, &bands);
    assert_eq!(drew_whole, [true, false], "the upper band holds the folds");
    assert_eq!(folds, report.fold_pixels);
    let differ = bytes_differing(whole.output(), &frame);
    assert_eq!(differ, 0, "{differ} bytes differ");
    // Each band's own rows, whatever it says: the seam this guards against.
    let mut naive = vec![0u8; frame.len()];
    let w = img.width as usize;
    for (lo, hi) in bands {
        let mut b = make();
        b.set_rows(lo, hi).unwrap();
        b.render(&dst).unwrap();
        let r = lo as usize * w * 4..hi as usize * w * 4;
        naive[r.clone()].copy_from_slice(&b.output()[r]);
    }
    assert!(bytes_differing(whole.output(), &naive) > 1000, "the lower band alone does not redraw the triangles crossing the cut");
}

/// A whole piecewise, smooth or RBF frame is drawn over the last one (the photo put back only
/// where that one changed it, then the moving triangles or the Gaussians' support): every frame
/// of a sequence is the frame a fresh warper draws, byte for byte, through small moves,
/// folds, the mouth opening (its inside redrawn), the identity, a band, and the methods in
/// turn; and outside the rectangle the warper reports, the frame is the photo.
#[test]
fn a_frame_drawn_over_the_last_one_is_the_frame_drawn_fresh() {
    use facewarp_core::WarpDirty;
    let img = fixture("astronaut.png");
    let (w, h) = (img.width, img.height);
    let recipe = landmark_recipe(w, h);
    let src = recipe.sources();
    let make = || configured(&img, &recipe, Method::Piecewise);
    let mut rng = Rng(5);
    // The lower lip and jaw down (the mouth opens), the corners up, the brows: then bigger,
    // a fold, back to the photo, a move elsewhere.
    let pose = |k: usize, rng: &mut Rng| -> Vec<DVec2> {
        src.iter().enumerate().map(|(i, p)| match k {
            0 => *p,
            1 if (56..=59).contains(&i) || (65..=67).contains(&i) => *p + DVec2::new(0.0, 9.0),
            1 if i == 48 || i == 54 => *p + DVec2::new(0.0, -3.0),
            2 if (17..=26).contains(&i) => *p + DVec2::new(0.0, -6.0),
            3 if (5..=11).contains(&i) || (55..=59).contains(&i) || (65..=67).contains(&i) => *p + DVec2::new(0.0, 18.0),
            4 if i == 30 => *p + DVec2::new(25.0, 12.0),
            5 => *p + DVec2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)),
            _ => *p,
        }).collect()
    };
    let mut over = make();
    let mut rbf_known = 0;
    // (RBF bands of rows, cut in two places: a band is drawn over the last frame too.)
    let steps: [(usize, &str); 40] = [(1, "whole"), (2, "whole"), (3, "whole"), (0, "whole"), (4, "whole"), (1, "band"), (2, "whole"), (5, "rbf"), (3, "whole"), (5, "whole"), (1, "whole"), (0, "whole"), (1, "rbf"), (2, "rbf"), (4, "rbf"), (0, "rbf"), (3, "whole"), (1, "smooth"), (2, "smooth"), (5, "smooth"), (1, "band"), (3, "smooth"), (0, "smooth"), (2, "whole"), (1, "rbf band"), (2, "rbf band 2"), (5, "rbf band"), (4, "rbf"), (0, "rbf band 2"), (1, "rbf band 2"), (3, "rbf band"), (2, "rbf band"), (1, "whole"), (1, "band 2"), (2, "band"), (4, "smooth band"), (1, "smooth band 2"), (0, "band 2"), (5, "smooth band"), (2, "whole")];
    let band_of = |how: &str| match how {
        "band" | "rbf band" | "smooth band" => Some((100, 300)),
        "band 2" | "rbf band 2" | "smooth band 2" => Some((250, h)),
        _ => None,
    };
    for (n, &(k, how)) in steps.iter().enumerate() {
        let dst = pose(k, &mut rng);
        over.set_method(match how {
            "rbf" | "rbf band" | "rbf band 2" => Method::Rbf(facewarp_core::RbfForm::Displacement),
            "smooth" | "smooth band" | "smooth band 2" => Method::Smooth,
            _ => Method::Piecewise,
        });
        let band = band_of(how);
        let (lo, hi) = band.unwrap_or((0, h));
        over.set_rows(lo, hi).unwrap();
        over.render(&dst).unwrap();
        let mut fresh = make();
        fresh.set_method(over.method());
        if band.is_some() {
            fresh.set_rows(lo, hi).unwrap();
        }
        fresh.render(&dst).unwrap();
        let rows = lo as usize * w as usize * 4..hi as usize * w as usize * 4;
        let differ = over.output()[rows.clone()].iter().zip(&fresh.output()[rows]).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "step {n} (pose {k}, {how}): {differ} bytes differ from a fresh warper's frame");
        let inside = |x: u32, y: u32| match over.dirty() {
            WarpDirty::Unknown => true,
            WarpDirty::Clean => false,
            WarpDirty::Within(x0, y0, x1, y1) => x >= x0 && x <= x1 && y >= y0 && y <= y1,
        };
        if how == "whole" || how == "smooth" {
            assert_ne!(over.dirty(), WarpDirty::Unknown, "step {n}: a whole piecewise or smooth frame knows where it changed");
        }
        if how.starts_with("rbf") && matches!(over.dirty(), WarpDirty::Within(..)) {
            rbf_known += 1;
        }
        for y in 0..h {
            for x in 0..w {
                let i = 4 * (y * w + x) as usize;
                if !inside(x, y) {
                    assert_eq!(over.output()[i..i + 4], img.data()[i..i + 4], "step {n}: ({x}, {y}) outside the reported rectangle is not the photo");
                }
            }
        }
        if k == 0 && how == "whole" {
            assert_eq!(over.dirty(), WarpDirty::Clean);
        }
    }
    // RBF frames that do not fold know where they changed too (a fold's piecewise redraw
    // does not say).
    assert!(rbf_known >= 2, "{rbf_known} RBF frames knew where they changed");
}
