//! Pixel-centre scaling: the one statement of how pixel coordinates and lengths change
//! between two sizes of one photo. Recipes (`Recipe::scaled_to`), an editor's document
//! (`scale_document`, which keeps the document's shape) and half-size previews
//! (`scalePositions` in the API) all scale through here.

use crate::error::{CoreError, Result};
use crate::recipe::Recipe;
use glam::DVec2;
use serde_json::{json, Value};

/// Pixel-centre scaling between two sizes of one photo. Pixel i has its centre at i, so a
/// point maps by `(v + 0.5)·s − 0.5` per axis, and a length (a sigma) by the geometric
/// mean of the two factors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    sx: f64,
    sy: f64,
}

/// How far apart the shapes (width-to-height ratios) of two sizes are, as a fraction.
pub fn shape_change(a: (u32, u32), b: (u32, u32)) -> f64 {
    let [aw, ah, bw, bh] = [a.0, a.1, b.0, b.1].map(|v| v.max(1) as f64);
    ((aw / ah) / (bw / bh) - 1.0).abs()
}

/// Whether a `to`-sized photo is of the shape of a `from`-sized one, so scaling between them
/// keeps a face's points on the face: their width-to-height ratios within 1 %, beyond what
/// rounding either size to whole pixels moves them (half a pixel a side: a photo resized to a
/// small size). Else the CoreError saying so, `what` naming the photo ("photo", "second photo").
pub fn check_same_shape(from: (u32, u32), to: (u32, u32), what: &'static str) -> Result<()> {
    let [rw, rh, w, h] = [from.0, from.1, to.0, to.1].map(|v| v.max(1) as f64);
    let off = shape_change(from, to);
    if off > 0.01 + 0.5 / rw + 0.5 / rh + 0.5 / w + 0.5 / h {
        return Err(CoreError::AspectMismatch { what, recipe: from, photo: to, percent: off * 100.0 });
    }
    Ok(())
}

impl Scale {
    pub fn between(from: (u32, u32), to: (u32, u32)) -> Scale {
        Scale { sx: to.0 as f64 / from.0 as f64, sy: to.1 as f64 / from.1 as f64 }
    }
    pub fn point(self, p: DVec2) -> DVec2 {
        DVec2::new((p.x + 0.5) * self.sx - 0.5, (p.y + 0.5) * self.sy - 0.5)
    }
    /// The larger of the two factors: a distance grows by at most this much.
    pub fn largest_factor(self) -> f64 {
        self.sx.max(self.sy)
    }
    pub fn length(self, v: f64) -> f64 {
        v * (self.sx * self.sy).sqrt()
    }
}

/// Scale a recipe document (JSON) to another photo size and keep its shape: only the
/// numbers that are pixels change (image size, sigmas, anchors, the poses that are
/// written out), so an editor's document stays the document it was. Validated first.
pub fn scale_document(text: &str, width: u32, height: u32) -> Result<String> {
    let r = Recipe::parse(text)?;
    let mut v: Value = serde_json::from_str(text).map_err(|e| CoreError::BadRecipe { field: String::new(), message: e.to_string() })?;
    let scale = Scale::between((r.width, r.height), (width, height));
    // The positions as `scaled_to` puts them (anchors a smaller photo brought together
    // nudged apart), written where the document has them.
    let scaled = r.scaled_to(width, height);
    let length = |v: &mut Value| {
        if let Some(x) = v.as_f64() {
            *v = json!(scale.length(x));
        }
    };
    let put = |x: &mut Value, y: &mut Value, q: DVec2| {
        if x.is_number() && y.is_number() {
            (*x, *y) = (json!(q.x), json!(q.y));
        }
    };
    v["image"]["width"] = json!(width);
    v["image"]["height"] = json!(height);
    if let Some(s) = v.get_mut("sigma") {
        length(s);
    }
    for (a, q) in v["anchors"].as_array_mut().into_iter().flatten().zip(&scaled.anchors) {
        let (mut x, mut y) = (a["x"].take(), a["y"].take());
        put(&mut x, &mut y, q.pos);
        (a["x"], a["y"]) = (x, y);
        if let Some(s) = a.get_mut("sigma") {
            length(s);
        }
    }
    for (k, kf) in v["keyframes"].as_array_mut().into_iter().flatten().zip(&scaled.timeline.keyframes) {
        for (p, q) in k.get_mut("positions").and_then(|p| p.as_array_mut()).into_iter().flatten().zip(&kf.positions) {
            if let Some([x, y]) = p.as_array_mut().map(|a| a.as_mut_slice()) {
                put(x, y, *q);
            }
        }
    }
    Ok(v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::{anchors, nudge};
    use crate::error::Result;
    use crate::recipe::tests::MINIMAL;
    use crate::warp::Warper;

    #[test]
    fn scaling_a_document_keeps_its_shape_and_agrees_with_scaled_to() {
        let doc = scale_document(MINIMAL, 200, 160).unwrap();
        let v: Value = serde_json::from_str(&doc).unwrap();
        // The implicit neutral pose stays implicit; pixels follow the pixel-centre rule.
        assert!(v["keyframes"][0].get("positions").is_none());
        assert_eq!(v["anchors"][1]["x"], json!(100.5));
        assert_eq!(Recipe::parse(&doc).unwrap().to_value(), Recipe::parse(MINIMAL).unwrap().scaled_to(200, 160).to_value());
        assert_eq!(scale_document("{}", 2, 2).unwrap_err().code(), "BAD_RECIPE");
    }

    /// A 1024² RBF recipe on a ring of anchors, with `extra` anchors (source, destination).
    fn ring_with(extra: &[([f64; 2], [f64; 2])]) -> String {
        let mut src: Vec<[f64; 2]> = (0..24).map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 24.0;
            [512.0 + 300.0 * a.cos(), 512.0 + 300.0 * a.sin()]
        }).collect();
        let mut dst = src.clone();
        for (s, d) in extra {
            src.push(*s);
            dst.push(*d);
        }
        let anchors: Vec<String> = src.iter().map(|p| format!(r#"{{"x":{},"y":{}}}"#, p[0], p[1])).collect();
        let pos: Vec<String> = dst.iter().map(|p| format!("[{},{}]", p[0], p[1])).collect();
        format!(
            r#"{{"format":"facewarp-recipe","version":1,"image":{{"width":1024,"height":1024}},"method":"rbf","anchors":[{}],"keyframes":[{{}},{{"positions":[{}],"duration":1}}]}}"#,
            anchors.join(","),
            pos.join(",")
        )
    }

    fn renders_at(r: &Recipe, t: &[f64]) -> Result<()> {
        let img = crate::image::RgbaImage::new(r.width, r.height, vec![128; (r.width * r.height * 4) as usize]).unwrap();
        let mut w = Warper::new(img);
        r.configure(&mut w)?;
        for &t in t {
            w.render(&r.positions_at(t))?;
        }
        Ok(())
    }

    #[test]
    fn a_smaller_photo_nudges_apart_the_anchors_it_brings_together() {
        // A lid closed to 0.75 px above the other on a 1024² photo, and two sources 0.6 px
        // apart: a quarter of that size would put them 0.19 and 0.15 px apart.
        let text = ring_with(&[([500.0, 500.0], [500.0, 520.0]), ([500.0, 530.0], [500.0, 520.75]), ([600.0, 600.0], [604.0, 600.0]), ([600.6, 600.0], [604.6, 600.0])]);
        let r = Recipe::parse(&text).unwrap();
        renders_at(&r, &[0.0, 0.5, 1.0]).unwrap();
        for side in [512, 256, 128] {
            let s = r.scaled_to(side, side);
            renders_at(&s, &[0.0, 0.25, 0.5, 0.75, 1.0]).unwrap_or_else(|e| panic!("at {side}: {e}"));
            // By no more than MAX_NUDGE from where plain scaling puts them, and only those.
            let scale = Scale::between((1024, 1024), (side, side));
            let plain: Vec<DVec2> = r.timeline.keyframes[1].positions.iter().map(|p| scale.point(*p)).collect();
            let moved: Vec<f64> = plain.iter().zip(&s.timeline.keyframes[1].positions).map(|(a, b)| a.distance(*b)).collect();
            assert!(moved.iter().all(|&d| d <= nudge::MAX_NUDGE), "at {side}: {moved:?}");
            assert!(moved[..24].iter().all(|&d| d == 0.0), "at {side}: the ring moved: {moved:?}");
            assert!(anchors::closest_pair_below(&s.timeline.keyframes[1].positions, 0.5).is_none());
            assert!(anchors::closest_pair_below(&s.sources(), 0.5).is_none());
            // Written out and read back, the scaled recipe still draws.
            renders_at(&Recipe::parse(&s.to_json()).unwrap(), &[1.0]).unwrap_or_else(|e| panic!("at {side}, written: {e}"));
        }
        // Plain scaling would have refused it (what this test is about).
        let scale = Scale::between((1024, 1024), (256, 256));
        assert!(scale.point(DVec2::new(500.0, 520.0)).distance(scale.point(DVec2::new(500.0, 520.75))) < 0.5);
    }

    #[test]
    fn anchors_that_pass_close_between_two_poses_are_kept_apart_there_too() {
        // Two anchors that trade places, passing 0.6 px apart half way (fine at 1024²,
        // 0.15 px at 256).
        let text = ring_with(&[([500.0, 500.0], [540.0, 500.6]), ([540.0, 500.0], [500.0, 499.4])]);
        let r = Recipe::parse(&text).unwrap();
        renders_at(&r, &[0.5]).unwrap();
        let s = r.scaled_to(256, 256);
        let mid = s.positions_at(0.5);
        assert!(mid[24].distance(mid[25]) >= 0.5, "{:?} {:?}", mid[24], mid[25]);
        renders_at(&s, &[0.0, 0.45, 0.5, 0.55, 1.0]).unwrap();
    }

    #[test]
    fn anchors_a_smaller_photo_crowds_too_far_or_that_were_too_close_still_say_so() {
        // A 5×5 cluster 0.6 px apart: 0.075 px at 128, more than half a pixel from room.
        let cluster: Vec<([f64; 2], [f64; 2])> = (0..25).map(|k| {
            let p = [500.0 + 0.6 * (k % 5) as f64, 500.0 + 0.6 * (k / 5) as f64];
            (p, p)
        }).collect();
        let s = Recipe::parse(&ring_with(&cluster)).unwrap().scaled_to(128, 128);
        assert_eq!(renders_at(&s, &[0.0]).unwrap_err().code(), "ANCHORS_TOO_CLOSE");
        // Destinations 0.3 px apart on the photo the recipe was made for: refused there,
        // and not made acceptable by drawing it smaller.
        let r = Recipe::parse(&ring_with(&[([500.0, 500.0], [500.0, 520.0]), ([500.0, 530.0], [500.0, 520.3])])).unwrap();
        assert_eq!(renders_at(&r, &[1.0]).unwrap_err().code(), "ANCHORS_TOO_CLOSE");
        assert_eq!(renders_at(&r.scaled_to(256, 256), &[1.0]).unwrap_err().code(), "ANCHORS_TOO_CLOSE");
    }
}
