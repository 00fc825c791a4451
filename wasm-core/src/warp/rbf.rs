//! An RBF frame of the `Warper`: the whole frame, or a band of its rows (one worker's share),
//! and where the map folds, the piecewise repair of the triangles holding the folds.

use super::*;

impl Warper {
    /// Draw the RBF frame at `all_dst` (pins included) into `out`, filling `report`'s
    /// condition, fold and band fields. Returns where the frame may differ from the photo, as
    /// `render` keeps it (None: not known).
    pub(super) fn render_rbf(&mut self, form: crate::rbf::Form, all_dst: &[DVec2], report: &mut Report) -> Result<Option<Option<(u32, u32, u32, u32)>>> {
        let (w, h) = (self.image.width, self.image.height);
        let field = self.fit_frame(form, all_dst)?;
        report.condition = field.condition;
        report.affine_from = field.affine_from.describe();
        let mut changed = None;
        // A band first, when one is set: its pixels and fold marks are the whole frame's
        // there. Where it folds, the triangles redrawn piecewise are chosen from the whole
        // frame's fold pixels, so the frame is drawn whole after all (`drew_whole`: the caller
        // takes every row of it).
        let mut folds = 0;
        if let Some(rows) = self.rows {
            // Over the last frame: the photo back in this band's rows where that one changed
            // them, then the band's rows of the support. (Copying all the band's rows from the
            // photo cost the band of a face's frame that holds the neck and the background
            // most of its time outside the engine's support.)
            restore_photo_in(self.dirty, &self.image, &mut self.out, rows);
            folds = crate::rbf_render::render(&field, &self.image, &mut self.out, &mut self.fold_mask, self.filter, rows, true);
            if folds > 0 {
                self.fold_mask.fill(0);
                self.dirty = Dirty::Unknown;
                report.drew_whole = true;
            } else {
                changed = after(self.dirty, true, crate::rbf_render::changed_box(&field, w, h));
            }
        }
        if self.rows.is_none() || report.drew_whole {
            // The whole frame: the photo back where the last frame changed it (not a copy of
            // all of it), then the Gaussians' support redrawn.
            let all = (0, h);
            restore_photo(self.dirty, &self.image, &mut self.out);
            folds = crate::rbf_render::render(&field, &self.image, &mut self.out, &mut self.fold_mask, self.filter, all, true);
            let support = crate::rbf_render::changed_box(&field, w, h);
            changed = Some(support);
            if folds > 0 {
                // (A frame whose redraw could not be done says nothing of where it changed.)
                changed = None;
                self.ensure_mesh()?;
                if let Some(mesh) = self.mesh.as_ref() {
                    let (left, redrawn, drawn) = crate::rbf_render::redraw_folds_piecewise(mesh, &field, &self.src, all_dst, &self.image, &mut self.out, &mut self.fold_mask, self.filter, all);
                    folds = left;
                    report.piecewise_triangles = redrawn;
                    // The triangles redrawn piecewise, beside the support.
                    changed = Some(union_box(support, drawn));
                }
            }
        }
        report.fold_pixels = folds;
        self.fold_marks = folds > 0;
        Ok(changed)
    }
}
