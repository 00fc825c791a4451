//! The recipe at another size of its photo: whether a photo is of the shape it was made for
//! (`check_shape`), and the recipe in that photo's pixels (`scaled_to`), through `Scale`, the
//! one pixel-centre scaling.

use super::Recipe;
use crate::anchors;
use crate::error::Result;
use crate::nudge;
use crate::scale::{check_same_shape, Scale};

impl Recipe {
    /// Whether a `width`×`height` photo is of the shape this recipe was made for, so that
    /// [`scaled_to`](Self::scaled_to) puts its anchors where they were, on the same face
    /// (`scale::check_same_shape`). `AspectMismatch` otherwise.
    pub fn check_shape(&self, width: u32, height: u32) -> Result<()> {
        check_same_shape((self.width, self.height), (width, height), "photo")
    }

    /// The same recipe in pixels of a `width`×`height` version of the photo. Anchors a
    /// smaller photo brings closer than the engine allows are nudged apart, by at most
    /// `nudge::MAX_NUDGE` (see `positions_at`), so a project drawn on a large photo also
    /// draws at a small export size.
    pub fn scaled_to(&self, width: u32, height: u32) -> Recipe {
        let scale = Scale::between((self.width, self.height), (width, height));
        let mut r = self.clone();
        r.width = width;
        r.height = height;
        r.scaled_by = self.scaled_by * scale.largest_factor();
        r.sigma = self.sigma.map(|v| scale.length(v));
        for a in &mut r.anchors {
            a.pos = scale.point(a.pos);
            a.sigma = a.sigma.map(|v| scale.length(v));
        }
        let mut sources = r.sources();
        nudge::keep_apart(&mut sources, &[], r.scaled_by, width, height);
        for (a, p) in r.anchors.iter_mut().zip(&sources) {
            a.pos = *p;
        }
        let pins = anchors::pins(width, height, r.pinning, &sources);
        for k in &mut r.timeline.keyframes {
            for p in &mut k.positions {
                *p = scale.point(*p);
            }
            nudge::keep_apart(&mut k.positions, &pins, r.scaled_by, width, height);
        }
        r
    }
}
