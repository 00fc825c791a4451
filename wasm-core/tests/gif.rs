//! GIF palette quality on a real photo, against the figure Pillow's adaptive palette gets.

mod common;

use facewarp_core::{Dither, Palette};

#[test]
fn photo_palette_is_at_least_as_good_as_pillows_adaptive_one() {
    let img = common::fixture("astronaut.png");
    let t = std::time::Instant::now();
    let mut p = Palette::from_rgba(img.data(), 256);
    let built = t.elapsed();
    let mut idx = Vec::new();
    p.map(img.data(), img.width, Dither::None, &mut idx);
    let mut se = 0.0f64;
    for (px, &i) in img.data().chunks_exact(4).zip(&idx) {
        for c in 0..3 {
            let d = px[c] as f64 - p.rgb[3 * i as usize + c] as f64;
            se += d * d;
        }
    }
    let psnr = 10.0 * (255.0f64.powi(2) / (se / (idx.len() as f64 * 3.0))).log10();
    eprintln!("palette PSNR on astronaut.png: {psnr:.2} dB (built in {built:?})");
    // Pillow 11's convert('P', palette=ADAPTIVE, colors=256) on the same photo: 34.83 dB.
    assert!(psnr >= 34.83, "PSNR {psnr:.2} dB");
}
