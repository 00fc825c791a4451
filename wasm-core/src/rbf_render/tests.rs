//! `rbf_render`'s tests: the taper, the map rendered against the fitted one, bands against
//! the whole frame.

use super::*;
use crate::rbf::{Form, RbfField};
use glam::DVec2;

#[test]
fn the_f32_taper_is_the_taper() {
    // 1 inside 2σ and 0 from 3σ exactly (the untapered columns and the skipped ones
    // join it there), the quintic between to f32 precision.
    for k in 0..=1300 {
        let q = k as f64 / 100.0;
        let (exact, fast) = (crate::rbf::taper(q), taper_f32(q as f32) as f64);
        if q <= 4.0 {
            assert_eq!(fast, 1.0, "q = {q}");
        } else if q >= 9.0 {
            assert_eq!(fast, 0.0, "q = {q}");
        } else {
            assert!((fast - exact).abs() < 2e-6, "q = {q}: {fast} against {exact}");
        }
    }
}

#[test]
fn a_band_of_rows_is_the_whole_frame_there_pixels_and_fold_marks() {
    // Two anchors pulled through each other's Gaussians: the map folds over many rows.
    // Every band of 1 to 3 rows, anywhere, gets the whole frame's pixels, fold marks and
    // fold count in its rows (the fold test's differences read the row past the band).
    let (w, h) = (64u32, 56u32);
    let px: Vec<u8> = (0..w * h).flat_map(|i| [(i * 7 % 251) as u8, (i * 13 % 241) as u8, (i / 3 % 256) as u8, 255]).collect();
    let img = RgbaImage::new(w, h, px).unwrap();
    let src = [DVec2::new(30.0, 24.0), DVec2::new(30.0, 32.0), DVec2::new(12.0, 12.0)];
    let dst = [DVec2::new(30.0, 33.0), DVec2::new(30.0, 23.0), DVec2::new(12.0, 12.0)];
    let f = RbfField::fit(Form::Displacement, &src, &dst, &[6.0, 6.0, 4.0], 0.0).unwrap();
    let n = (w * h) as usize;
    let (mut whole, mut whole_mask) = (vec![0u8; 4 * n], vec![0u8; n]);
    let folds = render(&f, &img, &mut whole, &mut whole_mask, Filter::Bicubic, (0, h), false);
    assert!(folds > 50, "the pose folds ({folds} pixels)");
    let row_folds = |y: u32| whole_mask[(y * w) as usize..((y + 1) * w) as usize].iter().filter(|&&m| m != 0).count() as u32;
    for rows in 1..=3 {
        for lo in 0..h - rows + 1 {
            let band = (lo, lo + rows);
            let (mut out, mut mask) = (vec![0u8; 4 * n], vec![0u8; n]);
            let got = render(&f, &img, &mut out, &mut mask, Filter::Bicubic, band, false);
            let (p, m) = ((lo * w * 4) as usize..(band.1 * w * 4) as usize, (lo * w) as usize..(band.1 * w) as usize);
            assert_eq!(out[p.clone()], whole[p], "band {band:?}: pixels");
            assert_eq!(mask[m.clone()], whole_mask[m], "band {band:?}: fold marks");
            assert_eq!(got, (band.0..band.1).map(row_folds).sum::<u32>(), "band {band:?}: fold count");
        }
    }
}

#[test]
fn the_rendered_map_is_the_fitted_map_at_every_pixel() {
    // Small sigmas (3–5 px, where a coarse grid went wrong) and a wide one.
    let src = [DVec2::new(20.0, 22.0), DVec2::new(26.0, 24.0), DVec2::new(23.0, 30.0), DVec2::new(45.0, 45.0), DVec2::new(60.0, 20.0)];
    let dst = [DVec2::new(20.0, 27.0), DVec2::new(26.0, 21.0), DVec2::new(23.0, 31.0), DVec2::new(47.0, 44.0), DVec2::new(60.0, 20.0)];
    let f = RbfField::fit(Form::Displacement, &src, &dst, &[3.3, 3.5, 4.5, 12.0, 5.0], 0.0).unwrap();
    let (w, h) = (80, 70);
    let b = support(&f, w, h).unwrap();
    let (dx, dy) = displacement(&f, w, h, b);
    let bw = b.2 - b.0 + 1;
    let mut worst = 0.0f64;
    for y in 0..h {
        for x in 0..w {
            let p = DVec2::new(x as f64, y as f64);
            let exact = f.map_point(p) - p;
            let got = if x >= b.0 && x <= b.2 && y >= b.1 && y <= b.3 {
                let k = (y - b.1) * bw + x - b.0;
                DVec2::new(dx[k] as f64, dy[k] as f64)
            } else {
                DVec2::ZERO
            };
            worst = worst.max((got - exact).abs().max_element());
        }
    }
    assert!(worst < 0.01, "worst {worst} px");
}

#[test]
fn the_marked_box_holds_every_mark_and_no_more() {
    // 21 wide (two words and five bytes a row), 6 rows; marks in a word, in the tail, alone.
    let (w, h) = (21u32, 6u32);
    let mut mask = vec![0u8; (w * h) as usize];
    assert_eq!(marked_box(&mask, w, (0, h)), None);
    mask[(2 * w + 9) as usize] = 1;
    assert_eq!(marked_box(&mask, w, (0, h)), Some((9, 2, 9, 2)));
    mask[(4 * w + 19) as usize] = 1;
    mask[(3 * w + 3) as usize] = 1;
    assert_eq!(marked_box(&mask, w, (0, h)), Some((3, 2, 19, 4)));
    // Only the rows asked for.
    assert_eq!(marked_box(&mask, w, (3, 4)), Some((3, 3, 3, 3)));
    assert_eq!(marked_box(&mask, w, (5, 6)), None);
}
