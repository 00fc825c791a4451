//! The one place a recipe becomes warper settings (`configure`, and `configure_at` for a
//! morph's second photo): pinning, method, smoothing, filter, the mouth's inner lips, and
//! sigma by face region made narrower until the system is well conditioned.

use super::Recipe;
use crate::anchors;
use crate::error::{CoreError, Result};
use crate::warp::Warper;
use glam::DVec2;

impl Recipe {
    /// Set `warper` up to render this recipe: pinning, method, smoothing, filter, sigma and the
    /// anchors. The one place a recipe becomes warper settings (the app's worker, the widget
    /// and the CLI all come here). The warper's photo must have the recipe's size.
    pub fn configure(&self, warper: &mut Warper) -> Result<()> {
        self.configure_at(warper, &self.sources())
    }

    /// `configure` with the anchors at `sources` instead of where the recipe puts them (the
    /// second photo of a morph: the same anchors on another face), everything else as the
    /// recipe says.
    pub fn configure_at(&self, warper: &mut Warper, sources: &[DVec2]) -> Result<()> {
        let (w, h) = (warper.image().width, warper.image().height);
        if (w, h) != (self.width, self.height) {
            return Err(CoreError::BadParameter(format!(
                "the recipe is for a {}×{} photo but the photo is {w}×{h}: scale the recipe first",
                self.width, self.height
            )));
        }
        if sources.len() != self.anchors.len() {
            return Err(CoreError::AnchorCountMismatch { expected: self.anchors.len(), got: sources.len() });
        }
        warper.set_pinning(self.pinning);
        warper.set_method(self.method);
        warper.set_smoothing(self.smoothing)?;
        warper.set_filter(self.filter);
        warper.set_sigma_all(self.sigma)?;
        // The inner lips placed by Find face: the mouth's inside is redrawn as it opens (a
        // closed mouth's inner corners are its outer ones).
        let on = |l: u8| self.anchors.iter().position(|a| a.landmark == Some(l));
        let corner = |inner: u8, outer: u8| on(inner).or_else(|| on(outer));
        let mouth = (|| Some(crate::mouth::Mouth { corners: [corner(60, 48)?, corner(64, 54)?], upper: [on(61)?, on(62)?, on(63)?], lower: [on(67)?, on(66)?, on(65)?] }))();
        warper.set_mouth(mouth);
        // Anchors on face landmarks (Find face) without a sigma of their own, and no
        // recipe-wide sigma: sigma by region of the face (`anchors::landmark_sigma`), made
        // narrower together until the system is well conditioned at the neutral pose.
        let on_face: Vec<(u8, DVec2)> = self.anchors.iter().zip(sources).filter_map(|(a, p)| a.landmark.map(|l| (l, *p))).collect();
        let iod = if self.sigma.is_none() { anchors::inter_ocular(&on_face) } else { None };
        let Some(iod) = iod else { return warper.set_anchors(sources, &self.sigmas()) };
        let (lo, hi) = (anchors::MIN_SIGMA, anchors::max_sigma(self.width, self.height));
        let mut scale = 1.0;
        for _ in 0..8 {
            let sig: Vec<Option<f64>> = self
                .anchors
                .iter()
                .map(|a| a.sigma.or_else(|| a.landmark.and_then(anchors::landmark_sigma).map(|f| (f * iod * scale).clamp(lo, hi))))
                .collect();
            warper.set_anchors(sources, &sig)?;
            if warper.neutral_condition().is_ok_and(|c| c <= crate::rbf::WARN_CONDITION) {
                break;
            }
            scale *= 0.85;
        }
        Ok(())
    }
}
