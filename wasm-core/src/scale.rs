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

    use crate::recipe::tests::MINIMAL;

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
}
