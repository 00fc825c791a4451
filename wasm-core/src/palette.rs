//! The GIF's one palette: NeuQuant on the photo (at most 1024² of its pixels), up to 256
//! colours, a lookup table from 6-6-6-bit RGB to the nearest of them filled bin by bin on
//! first use, and ordered (Bayer) dithering whose threshold depends only on the pixel's
//! place, so a pixel that does not move keeps its index in every frame.

use crate::error::{CoreError, Result};
use color_quant::NeuQuant;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dither {
    None,
    /// 4×4 Bayer matrix, about one lookup-table step of amplitude.
    Ordered,
}

impl Dither {
    pub fn from_name(name: &str) -> Result<Dither> {
        match name {
            "none" => Ok(Dither::None),
            "ordered" => Ok(Dither::Ordered),
            _ => Err(CoreError::BadParameter(format!("unknown dithering \"{name}\" (expected none or ordered)"))),
        }
    }
}

/// Up to 256 colours and a lookup table from 6-6-6-bit RGB to the nearest of them.
#[derive(Clone)]
pub struct Palette {
    pub rgb: Vec<u8>,
    /// The colours as integers, for the nearest-colour search.
    pal: Vec<[i32; 3]>,
    /// 6-6-6-bit RGB bin → palette index, searched the first time a bin is used (`UNSET`
    /// until then): an animation's frames touch a few thousand of the 262 144 bins, so
    /// filling them all up front (67 million distances) was most of an export's time.
    lut: Vec<u16>,
}

const UNSET: u16 = u16::MAX;

/// NeuQuant looks at one pixel in `factor`: enough samples (~25 000) for a good palette,
/// no more than needed (1 for small images, at most 10, its documented balance).
fn sample_factor(pixels: usize) -> i32 {
    (pixels / 25_000).clamp(1, 10) as i32
}

/// The most pixels the palette is learnt from (1024²): a larger photo gives every `k`-th
/// pixel. Measured on the astronaut: at 2048² the palette took 3.4 × as long as at 1024²
/// (0.52 s natively, 1.8 s in an export) for 0.05 dB; 512² pixels would lose 0.9 dB at 1024².
const PALETTE_PIXELS: usize = 1024 * 1024;

impl Palette {
    /// Build from RGBA pixels (alpha ignored).
    pub fn from_rgba(rgba: &[u8], colors: usize) -> Palette {
        let colors = colors.clamp(2, 256);
        let n = rgba.len() / 4;
        let k = n.div_ceil(PALETTE_PIXELS).max(1);
        let opaque: Vec<u8> = rgba.chunks_exact(4).step_by(k).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
        let nq = NeuQuant::new(sample_factor(opaque.len() / 4), colors, &opaque);
        let rgb = nq.color_map_rgb();
        Palette::from_colors(rgb)
    }

    /// A palette of exactly these colours (tests, fixed palettes).
    pub fn from_colors(rgb: Vec<u8>) -> Palette {
        let n = rgb.len() / 3;
        let pal = (0..n).map(|i| [rgb[3 * i] as i32, rgb[3 * i + 1] as i32, rgb[3 * i + 2] as i32]).collect();
        Palette { rgb, pal, lut: vec![UNSET; 1 << 18] }
    }

    /// The palette colour nearest the centre of a 6-bit bin; plain RGB distance (what PSNR
    /// measures), the first of equals.
    fn nearest(&self, key: usize) -> u8 {
        let r = (((key >> 12) & 63) << 2 | 2) as i32;
        let g = (((key >> 6) & 63) << 2 | 2) as i32;
        let b = ((key & 63) << 2 | 2) as i32;
        let mut best = 0;
        let mut best_d = i32::MAX;
        for (i, p) in self.pal.iter().enumerate() {
            let d = (p[0] - r) * (p[0] - r) + (p[1] - g) * (p[1] - g) + (p[2] - b) * (p[2] - b);
            if d < best_d {
                best_d = d;
                best = i;
            }
        }
        best as u8
    }

    #[inline]
    pub fn index(&mut self, r: u8, g: u8, b: u8) -> u8 {
        let key = ((r as usize >> 2) << 12) | ((g as usize >> 2) << 6) | (b as usize >> 2);
        match self.lut[key] {
            UNSET => {
                let i = self.nearest(key);
                self.lut[key] = i as u16;
                i
            }
            i => i as u8,
        }
    }

    /// Map a whole RGBA frame to palette indices.
    pub fn map(&mut self, rgba: &[u8], width: u32, dither: Dither, out: &mut Vec<u8>) {
        let w = (width as usize).max(1);
        out.clear();
        out.resize(rgba.len() / 4, 0);
        for (y, (row, o)) in rgba.chunks(4 * w).zip(out.chunks_mut(w)).enumerate() {
            self.map_row(row, 0, y, dither, o);
        }
    }

    /// Map the pixels `row` (RGBA), which start at column `x0` of row `y`, into `out`.
    /// Ordered dithering's threshold follows the pixel's place in the frame.
    pub(crate) fn map_row(&mut self, row: &[u8], x0: usize, y: usize, dither: Dither, out: &mut [u8]) {
        const BAYER: [[i16; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];
        match dither {
            Dither::None => {
                for (p, o) in row.chunks_exact(4).zip(out.iter_mut()) {
                    *o = self.index(p[0], p[1], p[2]);
                }
            }
            Dither::Ordered => {
                // Threshold in [-8, +7] levels, about half a palette step on a photo.
                let t = BAYER[y & 3].map(|v| v - 8);
                for (x, (p, o)) in row.chunks_exact(4).zip(out.iter_mut()).enumerate() {
                    let t = t[(x0 + x) & 3];
                    let f = |v: u8| (v as i16 + t).clamp(0, 255) as u8;
                    *o = self.index(f(p[0]), f(p[1]), f(p[2]));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_maps_its_own_colours_exactly() {
        let mut p = Palette::from_colors(vec![0, 0, 0, 255, 255, 255, 200, 30, 40]);
        assert_eq!(p.index(3, 2, 1), 0);
        assert_eq!(p.index(250, 250, 250), 1);
        assert_eq!(p.index(200, 30, 40), 2);
    }

    #[test]
    fn neuquant_palette_keeps_a_gradient_close() {
        let mut img = Vec::new();
        for y in 0..64u32 {
            for x in 0..64u32 {
                img.extend_from_slice(&[(x * 4) as u8, (y * 4) as u8, 128, 255]);
            }
        }
        let mut p = Palette::from_rgba(&img, 256);
        let mut idx = Vec::new();
        p.map(&img, 64, Dither::None, &mut idx);
        let err: f64 = img.chunks_exact(4).zip(&idx).map(|(px, &i)| {
            (0..3).map(|c| (px[c] as f64 - p.rgb[3 * i as usize + c] as f64).powi(2)).sum::<f64>()
        }).sum::<f64>() / (64.0 * 64.0 * 3.0);
        let psnr = 10.0 * (255.0f64 * 255.0 / err).log10();
        // A uniform 16×16 grid would reach 36.6 dB here; NeuQuant, trained on 4096 pixels, about 32.
        assert!(psnr > 30.0, "PSNR {psnr:.1} dB");
    }
}
