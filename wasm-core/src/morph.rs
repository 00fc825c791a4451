//! Two-photo morphing (what WebMorph, FantaMorph and face_morpher are used for): photo A
//! with its anchors, photo B with the same anchors placed on its own face, and frames in
//! between. A frame at t moves both photos' anchors to the in-between shape
//! `pose(t) + s(t)·(B − A)` (s is the morph's easing; `pose(t)` the recipe's own timeline,
//! so an expression can play during the morph), warps each photo there with the recipe's
//! method, and blends them with the dissolve curve d(t): `(1 − d)·A' + d·B'`.
//!
//! Photo B is first brought into A's frame, once: scaled to A's size (`align: "scale"`, the
//! default, exact when both photos have one size), or moved by the similarity that lays its
//! anchors best on A's (`align: "face"`, least squares: for photos framed differently).

use crate::anchors;
use crate::nudge;
use crate::error::{CoreError, Result};
use crate::image::RgbaImage;
use crate::recipe::Recipe;
use crate::resample::{sample_row, to_fixed, Filter};
use crate::scale::Scale;
use crate::timeline::Easing;
use crate::warp::{Report, Warper};
use glam::{DAffine2, DMat2, DVec2};

/// How photo B is brought into photo A's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// Scaled to A's size by the pixel-centre rule (refused if the shapes differ).
    Scale,
    /// Moved by the similarity (scale, rotation, shift) that best lays B's anchors on A's.
    Face,
}

impl Align {
    pub fn from_name(name: &str) -> Option<Align> {
        match name {
            "scale" => Some(Align::Scale),
            "face" => Some(Align::Face),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Align::Scale => "scale",
            Align::Face => "face",
        }
    }
}

/// The recipe's `morph` section.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphSpec {
    pub image_src: Option<String>,
    pub width: u32,
    pub height: u32,
    /// One position per anchor of photo A, in the same order, in pixels of photo B.
    pub anchors: Vec<DVec2>,
    pub align: Align,
    /// s(t): how the shape goes from A's to B's over the animation.
    pub easing: Easing,
    /// d(t): how much of photo B shows.
    pub dissolve: Easing,
}

/// Photos whose width-to-height ratios differ by more than this are not scaled onto each
/// other (the face would be stretched).
const MAX_ASPECT_CHANGE: f64 = 0.02;

fn bad(field: impl Into<String>, message: impl Into<String>) -> CoreError {
    CoreError::BadRecipe { field: field.into(), message: message.into() }
}

/// The similarity `q = M·p + t` (M a scaled rotation) minimising Σ|M·fromᵢ + t − toᵢ|².
pub fn fit_similarity(from: &[DVec2], to: &[DVec2]) -> Option<DAffine2> {
    let n = from.len().min(to.len());
    if n < 2 {
        return None;
    }
    let cf = from[..n].iter().copied().sum::<DVec2>() / n as f64;
    let ct = to[..n].iter().copied().sum::<DVec2>() / n as f64;
    let (mut a, mut b, mut norm) = (0.0, 0.0, 0.0);
    for (p, q) in from[..n].iter().zip(&to[..n]) {
        let (z, w) = (*p - cf, *q - ct);
        a += z.x * w.x + z.y * w.y;
        b += z.x * w.y - z.y * w.x;
        norm += z.length_squared();
    }
    if norm < 1e-9 {
        return None;
    }
    let m = DMat2::from_cols(DVec2::new(a, b), DVec2::new(-b, a)) / norm;
    if m.determinant() < 1e-12 {
        return None;
    }
    Some(DAffine2::from_mat2_translation(m, ct - m * cf))
}

/// The map from photo B's pixels into photo A's frame.
fn alignment(spec: &MorphSpec, b_size: (u32, u32), b_pts: &[DVec2], a_size: (u32, u32), a_pts: &[DVec2]) -> Result<DAffine2> {
    match spec.align {
        Align::Scale => {
            if crate::scale::shape_change(a_size, b_size) > MAX_ASPECT_CHANGE {
                return Err(bad(
                    "morph.align",
                    format!(
                        "photo B is {}×{} and photo A {}×{}: scaling one onto the other would stretch the face; use \"align\": \"face\"",
                        b_size.0, b_size.1, a_size.0, a_size.1
                    ),
                ));
            }
            let s = Scale::between(b_size, a_size);
            let (o, x) = (s.point(DVec2::ZERO), s.point(DVec2::X) - s.point(DVec2::ZERO));
            let y = s.point(DVec2::Y) - s.point(DVec2::ZERO);
            Ok(DAffine2::from_cols(x, y, o))
        }
        Align::Face => fit_similarity(b_pts, a_pts).ok_or_else(|| bad("morph.anchors", "the anchors on photo B are all in one place: they cannot be aligned with photo A's")),
    }
}

/// Photo B resampled into a `w`×`h` frame through `to_a` (B's pixels → A's), edge-clamped.
fn resample_into(b: &RgbaImage, to_a: DAffine2, w: u32, h: u32, filter: Filter) -> Result<RgbaImage> {
    let same = (b.width, b.height) == (w, h);
    if same && to_a.abs_diff_eq(DAffine2::IDENTITY, 1e-9) {
        return Ok(b.clone());
    }
    let back = to_a.inverse();
    let mut out = RgbaImage::filled(w, h, [0, 0, 0, 255])?;
    let (mut fxs, mut fys) = (vec![0i32; w as usize], vec![0i32; w as usize]);
    for y in 0..h {
        let row = &mut out.data_mut()[4 * (y * w) as usize..4 * ((y + 1) * w) as usize];
        for x in 0..w {
            let q = back.transform_point2(DVec2::new(x as f64, y as f64));
            (fxs[x as usize], fys[x as usize]) = (to_fixed(q.x as f32), to_fixed(q.y as f32));
            // A position that is the pixel's own keeps what is there: B's pixel, edge-clamped.
            let p = b.pixel(x.min(b.width - 1), y.min(b.height - 1));
            row[4 * x as usize..4 * x as usize + 4].copy_from_slice(&p);
        }
        sample_row(b, row, &fxs, &fys, 0, y, filter);
    }
    Ok(out)
}

/// Everything a morph needs to render frames: both photos' warpers in photo A's frame.
pub struct Morph {
    a: Warper,
    b: Warper,
    a_src: Vec<DVec2>,
    /// B's anchors in A's frame.
    b_src: Vec<DVec2>,
    easing: Easing,
    dissolve: Easing,
    shape: Vec<DVec2>,
    out: Vec<u8>,
    /// The recipe's `scaled_by`, and both warpers' pins: an in-between shape that a smaller
    /// photo brings together is nudged apart from them, as `Recipe::positions_at` does.
    scaled_by: f64,
    pins: Vec<DVec2>,
}

impl Morph {
    /// Set a morph up from a recipe with a `morph` section, photo A at the recipe's size and
    /// photo B at any size (its anchors are scaled from the size the recipe gives).
    pub fn new(recipe: &Recipe, a: RgbaImage, b: RgbaImage) -> Result<Morph> {
        let spec = recipe.morph.as_ref().ok_or_else(|| CoreError::BadParameter("this recipe has no `morph` section (no second photo)".into()))?;
        let a_src = recipe.sources();
        // B's anchors were placed on a photo of the size the recipe gives: one of another
        // shape is another photo, or stretched.
        crate::scale::check_same_shape((spec.width, spec.height), (b.width, b.height), "second photo")?;
        let sb = Scale::between((spec.width, spec.height), (b.width, b.height));
        let b_pts: Vec<DVec2> = spec.anchors.iter().map(|p| sb.point(*p)).collect();
        let to_a = alignment(spec, (b.width, b.height), &b_pts, (recipe.width, recipe.height), &a_src)?;
        let mut b_src: Vec<DVec2> = b_pts.iter().map(|p| to_a.transform_point2(*p)).collect();
        let (w, h) = (recipe.width, recipe.height);
        let m = anchors::margin(w, h);
        for (i, p) in b_src.iter().enumerate() {
            if !(-m..=w as f64 - 1.0 + m).contains(&p.x) || !(-m..=h as f64 - 1.0 + m).contains(&p.y) {
                return Err(bad(format!("morph.anchors[{i}]"), format!("lands at ({:.1}, {:.1}), outside photo A ({w}×{h}), once photo B is aligned to it", p.x, p.y)));
            }
        }
        // Drawn smaller than it was made, B's anchors too are kept apart (`nudge::keep_apart`).
        nudge::keep_apart(&mut b_src, &[], recipe.scaled_by, w, h);
        let b_img = resample_into(&b, to_a, w, h, recipe.filter)?;
        let mut wa = Warper::new(a);
        recipe.configure(&mut wa)?;
        let mut wb = Warper::new(b_img);
        recipe.configure_at(&mut wb, &b_src).map_err(|e| match e {
            CoreError::BadRecipe { .. } => e,
            other => bad("morph.anchors", format!("on photo B: {other}")),
        })?;
        // Both warpers' pins (each drops those beside its own anchors).
        let pins = [&wa, &wb].iter().flat_map(|w| w.all_sources()[w.user_count()..].to_vec()).collect();
        let out = wa.output().to_vec();
        Ok(Morph { a: wa, b: wb, a_src, b_src, easing: spec.easing, dissolve: spec.dissolve, shape: Vec::new(), out, scaled_by: recipe.scaled_by, pins })
    }

    pub fn width(&self) -> u32 {
        self.a.image().width
    }
    pub fn height(&self) -> u32 {
        self.a.image().height
    }
    pub fn output(&self) -> &[u8] {
        &self.out
    }
    /// Photo B as brought into A's frame (what the frame at t = 1 shows).
    pub fn photo_b(&self) -> &RgbaImage {
        self.b.image()
    }
    /// Warp both photos with `m` from the next frame on.
    pub fn set_method(&mut self, m: crate::method::Method) {
        self.a.set_method(m);
        self.b.set_method(m);
    }
    /// Resample both photos with `f` from the next frame on.
    pub fn set_filter(&mut self, f: Filter) {
        self.a.set_filter(f);
        self.b.set_filter(f);
    }
    /// Both photos' pixels, A then B in A's frame: what a palette for the morph is built from.
    pub fn palette_source(&self) -> Vec<u8> {
        [self.a.image().data(), self.b.image().data()].concat()
    }
    /// B's anchors in A's frame.
    pub fn b_sources(&self) -> &[DVec2] {
        &self.b_src
    }

    /// The in-between shape at t for a pose of photo A (`dst`, one position per anchor).
    pub fn shape_at(&self, dst: &[DVec2], t: f64) -> Vec<DVec2> {
        let s = self.easing.apply(t);
        dst.iter().zip(self.a_src.iter().zip(&self.b_src)).map(|(p, (a, b))| *p + s * (*b - *a)).collect()
    }

    /// Render the frame at morph time `t` ∈ [0, 1] with photo A's pose `dst`.
    pub fn render(&mut self, dst: &[DVec2], t: f64) -> Result<Report> {
        if dst.len() != self.a_src.len() {
            return Err(CoreError::AnchorCountMismatch { expected: self.a_src.len(), got: dst.len() });
        }
        if !t.is_finite() {
            return Err(CoreError::BadParameter(format!("the morph time must be a number in [0, 1], got {t}")));
        }
        let t = t.clamp(0.0, 1.0);
        self.shape = self.shape_at(dst, t);
        let (w, h) = (self.width(), self.height());
        nudge::keep_apart(&mut self.shape, &self.pins, self.scaled_by, w, h);
        let d = self.dissolve.apply(t).clamp(0.0, 1.0);
        // Weight of B in 1/256: the ends show one photo alone, exactly.
        let wb = (d * 256.0).round() as u32;
        let mut report = Report { condition: 1.0, ..Report::default() };
        if wb < 256 {
            report = self.a.render(&self.shape)?;
        }
        if wb > 0 {
            let rb = self.b.render(&self.shape)?;
            report.second_photo_folds = rb.folded_triangles.len() as u32 + rb.fold_pixels;
            report.condition = report.condition.max(rb.condition);
            report.identity = wb == 256 && rb.identity;
        }
        match wb {
            0 => self.out.copy_from_slice(self.a.output()),
            256 => self.out.copy_from_slice(self.b.output()),
            _ => {
                let wa = 256 - wb;
                for ((o, a), b) in self.out.iter_mut().zip(self.a.output()).zip(self.b.output()) {
                    *o = ((*a as u32 * wa + *b as u32 * wb + 128) >> 8) as u8;
                }
            }
        }
        Ok(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recipe(extra: &str) -> Recipe {
        Recipe::parse(&format!(
            r#"{{"format":"facewarp-recipe","version":1,"image":{{"width":64,"height":48}},
            "anchors":[{{"x":20,"y":15}},{{"x":44,"y":15}},{{"x":32,"y":34}}],
            "keyframes":[{{}},{{"duration":1}}]{extra}}}"#
        ))
        .unwrap()
    }

    fn photo(w: u32, h: u32, seed: u32) -> RgbaImage {
        let data = (0..w * h).flat_map(|i| [(i * 7 + seed) as u8, (i / w * 5) as u8, (i % w * 3 + seed) as u8, 255]).collect();
        RgbaImage::new(w, h, data).unwrap()
    }

    #[test]
    fn the_ends_are_the_two_photos_and_the_middle_blends_the_warps() {
        let r = recipe(r#","morph":{"image":{"width":64,"height":48},"anchors":[[22,16],[42,14],[32,37]]}"#);
        let (a, b) = (photo(64, 48, 0), photo(64, 48, 90));
        let mut m = Morph::new(&r, a.clone(), b.clone()).unwrap();
        let src = r.sources();
        m.render(&src, 0.0).unwrap();
        assert_eq!(m.output(), a.data());
        m.render(&src, 1.0).unwrap();
        assert_eq!(m.output(), b.data());
        // Halfway: each photo warped to the mean shape, blended half and half.
        m.render(&src, 0.5).unwrap();
        let mean: Vec<DVec2> = src.iter().zip(m.b_sources()).map(|(p, q)| 0.5 * (*p + *q)).collect();
        let (mut wa, mut wb) = (Warper::new(a), Warper::new(b));
        r.configure(&mut wa).unwrap();
        r.configure_at(&mut wb, &r.morph.as_ref().unwrap().anchors).unwrap();
        wa.render(&mean).unwrap();
        wb.render(&mean).unwrap();
        for ((o, x), y) in m.output().iter().zip(wa.output()).zip(wb.output()) {
            assert!((*o as i32 - (*x as i32 + *y as i32) / 2).abs() <= 1);
        }
    }

    #[test]
    fn a_morph_drawn_smaller_keeps_both_photos_anchors_apart() {
        // On photo B two anchors sit 0.8 px apart; in photo A's pose two others close to 0.75
        // px. Drawn at a quarter of the size (0.2 and 0.19 px apart), both still draw, with RBF
        // (which needs its destinations apart) all the way from A to B.
        let text = r#"{"format":"facewarp-recipe","version":1,"image":{"width":256,"height":192},"method":"rbf",
            "anchors":[{"x":60,"y":50},{"x":190,"y":50},{"x":128,"y":140},{"x":100,"y":90},{"x":100,"y":110}],
            "keyframes":[{},{"positions":[[60,50],[190,50],[128,140],[100,99.6],[100,100.35]],"duration":1}],
            "morph":{"image":{"width":256,"height":192},"anchors":[[60,50],[190,50],[128,140],[150,90],[150.8,90]]}}"#;
        let r = Recipe::parse(text).unwrap();
        let small = r.scaled_to(64, 48);
        let mut m = Morph::new(&small, photo(64, 48, 0), photo(64, 48, 90)).unwrap();
        assert!(anchors::closest_pair_below(m.b_sources(), anchors::MIN_ANCHOR_SPACING).is_none());
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            m.render(&small.positions_at(t), t).unwrap_or_else(|e| panic!("at t = {t}: {e}"));
        }
        // Without the nudge the smaller photo's B anchors would be 0.2 px apart.
        let s = crate::scale::Scale::between((256, 192), (64, 48));
        assert!(s.point(DVec2::new(150.0, 90.0)).distance(s.point(DVec2::new(150.8, 90.0))) < 0.5);
    }

    #[test]
    fn face_alignment_undoes_a_similarity_and_scale_refuses_another_shape() {
        let t = DAffine2::from_scale_angle_translation(DVec2::splat(1.7), 0.3, DVec2::new(5.0, -8.0));
        let a = [DVec2::new(1.0, 2.0), DVec2::new(30.0, 4.0), DVec2::new(12.0, 40.0)];
        let b: Vec<DVec2> = a.iter().map(|p| t.transform_point2(*p)).collect();
        let back = fit_similarity(&b, &a).unwrap();
        for (p, q) in a.iter().zip(&b) {
            assert!(back.transform_point2(*q).distance(*p) < 1e-9);
        }
        assert!(fit_similarity(&[DVec2::ONE; 3], &a).is_none());
        let r = recipe(r#","morph":{"image":{"width":100,"height":48},"anchors":[[22,16],[42,14],[32,37]]}"#);
        let e = Morph::new(&r, photo(64, 48, 0), photo(100, 48, 0)).err().unwrap();
        assert_eq!(e.code(), "BAD_RECIPE");
        assert!(e.to_string().contains("morph.align") && e.to_string().contains("100×48"), "{e}");
        let r = recipe(r#","morph":{"image":{"width":100,"height":48},"anchors":[[22,16],[42,14],[32,37]],"align":"face"}"#);
        assert!(Morph::new(&r, photo(64, 48, 0), photo(100, 48, 0)).is_ok());
        // B's anchors are in pixels of a 100×48 photo: the same photo at half size is fine,
        // one of another shape is not the photo they were placed on.
        assert!(Morph::new(&r, photo(64, 48, 0), photo(50, 24, 0)).is_ok());
        let e = Morph::new(&r, photo(64, 48, 0), photo(64, 48, 0)).err().unwrap();
        assert_eq!(e.code(), "ASPECT_MISMATCH");
        assert!(e.to_string().contains("100×48 second photo and this second photo is 64×48"), "{e}");
    }
}
