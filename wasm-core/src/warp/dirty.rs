//! What a `Warper` knows of its last frame: where it may differ from the photo (`Dirty`),
//! and putting the photo back there.

use crate::image::RgbaImage;

/// Put the photo back into `out` where `dirty` says it may differ from it.
pub(super) fn restore_photo(dirty: Dirty, image: &RgbaImage, out: &mut [u8]) {
    restore_photo_in(dirty, image, out, (0, image.height));
}

/// [`restore_photo`] in the rows `rows.0..rows.1` only (a band of the frame drawn over the
/// last one: the other rows are left as the last frame had them).
pub(super) fn restore_photo_in(dirty: Dirty, image: &RgbaImage, out: &mut [u8], rows: (u32, u32)) {
    let w = image.width as usize;
    let (lo, hi) = (rows.0 as usize, rows.1 as usize);
    match dirty {
        Dirty::Clean => {}
        Dirty::Unknown => out[4 * lo * w..4 * hi * w].copy_from_slice(&image.data()[4 * lo * w..4 * hi * w]),
        Dirty::Within(x0, y0, x1, y1) => {
            for y in (y0 as usize).max(lo)..(y1 as usize + 1).min(hi) {
                let r = 4 * (y * w + x0 as usize)..4 * (y * w + x1 as usize + 1);
                out[r.clone()].copy_from_slice(&image.data()[r]);
            }
        }
    }
}

/// Where a frame drawn over the last one (its photo put back by [`restore_photo_in`] in the
/// rows drawn) may differ from the photo: what it drew there (`drawn`, None: nothing), and
/// for a band (`band`), what the last frame changed in the other rows, which it left as
/// they were. None: not known.
pub(super) fn after(dirty: Dirty, band: bool, drawn: Option<(u32, u32, u32, u32)>) -> Option<Option<(u32, u32, u32, u32)>> {
    match (band, dirty) {
        (false, _) | (true, Dirty::Clean) => Some(drawn),
        (true, Dirty::Within(x0, y0, x1, y1)) => Some(crate::image::union_box(Some((x0, y0, x1, y1)), drawn)),
        (true, Dirty::Unknown) => None,
    }
}

/// Where the last frame may differ from the photo. A piecewise frame of the whole photo
/// knows it (its moving triangles and the mouth's inside); the next one then puts the
/// photo back only there and draws the moving triangles, instead of copying the photo's
/// still parts again (most of a face's frame); a GIF compares and maps only there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dirty {
    /// Anywhere (not known: a global method's frame, a band drawn over such a frame, an RBF
    /// frame whose folds were redrawn).
    Unknown,
    /// Nowhere: the frame is the photo.
    Clean,
    /// Only inside this inclusive rectangle (x0, y0, x1, y1).
    Within(u32, u32, u32, u32),
}
