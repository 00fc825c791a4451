//! GIF export: one global palette for the whole animation, built from the photo (a warp
//! moves colours, it does not add new ones), so nothing flickers; a 15-bit colour lookup
//! table maps pixels to it; optional ordered (Bayer) dithering whose threshold depends only
//! on the pixel position, so a pixel that does not move keeps its index in every frame; and
//! only the rectangle that changed since the previous frame is encoded.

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

impl Palette {
    /// Build from RGBA pixels (alpha ignored).
    pub fn from_rgba(rgba: &[u8], colors: usize) -> Palette {
        let colors = colors.clamp(2, 256);
        let opaque: Vec<u8> = rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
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
        out.clear();
        out.reserve(rgba.len() / 4);
        const BAYER: [[i16; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];
        match dither {
            Dither::None => {
                for p in rgba.chunks_exact(4) {
                    out.push(self.index(p[0], p[1], p[2]));
                }
            }
            Dither::Ordered => {
                // Row by row, so the threshold needs no division per pixel.
                for (y, row) in rgba.chunks(4 * (width as usize).max(1)).enumerate() {
                    // Threshold in [-8, +7] levels, about half a palette step on a photo.
                    let t = BAYER[y & 3].map(|v| v - 8);
                    for (x, p) in row.chunks_exact(4).enumerate() {
                        let f = |v: u8| (v as i16 + t[x & 3]).clamp(0, 255) as u8;
                        out.push(self.index(f(p[0]), f(p[1]), f(p[2])));
                    }
                }
            }
        }
    }
}

/// Streams frames into a GIF held in memory.
pub struct GifWriter {
    width: u32,
    height: u32,
    palette: Palette,
    dither: Dither,
    encoder: Option<gif::Encoder<Vec<u8>>>,
    prev: Vec<u8>,
    cur: Vec<u8>,
    frames: u32,
    /// Whether `prev` holds the frame before the next one (written here, or given by
    /// `follow` to a part that starts mid-file).
    has_prev: bool,
    /// Bytes handed out by `take_bytes` (the file so far is those plus what the encoder holds).
    taken: usize,
}

fn gif_err(e: impl std::fmt::Display) -> CoreError {
    CoreError::BadParameter(format!("GIF encoding failed: {e}"))
}

impl GifWriter {
    /// `loop_count`: 0 = forever, n = play n times.
    pub fn new(width: u32, height: u32, palette: Palette, dither: Dither, loop_count: u16) -> Result<GifWriter> {
        if width == 0 || height == 0 || width > 65535 || height > 65535 {
            return Err(CoreError::BadImage(format!("a GIF cannot be {width}×{height}")));
        }
        let mut encoder = gif::Encoder::new(Vec::new(), width as u16, height as u16, &palette.rgb).map_err(gif_err)?;
        // GIF counts repetitions after the first play; "play n times" is n − 1 repeats.
        let repeat = if loop_count == 0 { gif::Repeat::Infinite } else { gif::Repeat::Finite(loop_count - 1) };
        if loop_count != 1 {
            encoder.set_repeat(repeat).map_err(gif_err)?;
        }
        Ok(GifWriter { width, height, palette, dither, encoder: Some(encoder), prev: Vec::new(), cur: Vec::new(), frames: 0, has_prev: false, taken: 0 })
    }

    pub fn frames(&self) -> u32 {
        self.frames
    }

    /// Bytes written so far (including those already taken).
    pub fn len(&self) -> usize {
        self.taken + self.encoder.as_ref().map_or(0, |e| e.get_ref().len())
    }

    /// The bytes written since the last call, handed out so the file does not accumulate
    /// here: long exports stream out and memory stays flat. The file is the concatenation of
    /// every `take_bytes` and then `finish`.
    pub fn take_bytes(&mut self) -> Vec<u8> {
        let bytes = self.encoder.as_mut().map(|e| std::mem::take(e.get_mut())).unwrap_or_default();
        self.taken += bytes.len();
        bytes
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Add one RGBA frame shown for `delay_cs` centiseconds (at least 2: browsers slow
    /// shorter delays down to 10).
    pub fn add_frame(&mut self, rgba: &[u8], delay_cs: u16) -> Result<()> {
        let (w, h) = (self.width as usize, self.height as usize);
        if rgba.len() != w * h * 4 {
            return Err(CoreError::BadImage(format!("a {}×{} frame needs {} bytes, got {}", w, h, w * h * 4, rgba.len())));
        }
        let mut cur = std::mem::take(&mut self.cur);
        self.palette.map(rgba, self.width, self.dither, &mut cur);
        // The rectangle that differs from the previous frame (all of it for the first).
        let (mut x0, mut y0, mut x1, mut y1) = (0usize, 0usize, w - 1, h - 1);
        if self.has_prev {
            let (mut minx, mut miny, mut maxx, mut maxy) = (w, h, 0usize, 0usize);
            for y in 0..h {
                let (a, b) = (&cur[y * w..(y + 1) * w], &self.prev[y * w..(y + 1) * w]);
                if a == b {
                    continue;
                }
                let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
                let last = w - 1 - a.iter().rev().zip(b.iter().rev()).position(|(p, q)| p != q).unwrap_or(0);
                minx = minx.min(first);
                maxx = maxx.max(last);
                miny = miny.min(y);
                maxy = maxy.max(y);
            }
            if minx > maxx {
                // Nothing changed: a 1×1 frame that repeats the pixel keeps the frame count and timing.
                (x0, y0, x1, y1) = (0, 0, 0, 0);
            } else {
                (x0, y0, x1, y1) = (minx, miny, maxx, maxy);
            }
        }
        let (rw, rh) = (x1 - x0 + 1, y1 - y0 + 1);
        let mut buf = Vec::with_capacity(rw * rh);
        for y in y0..=y1 {
            buf.extend_from_slice(&cur[y * w + x0..y * w + x1 + 1]);
        }
        let mut frame = gif::Frame::default();
        frame.left = x0 as u16;
        frame.top = y0 as u16;
        frame.width = rw as u16;
        frame.height = rh as u16;
        frame.delay = delay_cs.max(2);
        frame.dispose = gif::DisposalMethod::Keep;
        frame.buffer = std::borrow::Cow::Owned(buf);
        self.encoder.as_mut().ok_or_else(|| gif_err("already finished"))?.write_frame(&frame).map_err(gif_err)?;
        self.cur = std::mem::replace(&mut self.prev, cur);
        self.frames += 1;
        self.has_prev = true;
        Ok(())
    }

    /// Close the file and return its bytes.
    pub fn finish(&mut self) -> Result<Vec<u8>> {
        let enc = self.encoder.take().ok_or_else(|| gif_err("already finished"))?;
        enc.into_inner().map_err(gif_err)
    }

    // A file in parts, written side by side (one render worker each): the first part writes
    // the header, every later one drops its own and starts from the frame before its first
    // (`follow`), and all but the last end without the trailer (`finish_part`). Put together
    // in order, the parts are byte for byte the file one writer makes, because a frame's
    // bytes depend only on its pixels and the frame before (the changed rectangle).

    /// Drop what is written so far (the header: the size, the palette, the loop count), for a
    /// part that is not the file's first. Only before the first frame.
    pub fn drop_header(&mut self) -> Result<()> {
        if self.frames > 0 || self.has_prev {
            return Err(gif_err("the header can only be left out before the first frame"));
        }
        if let Some(e) = self.encoder.as_mut() {
            e.get_mut().clear();
        }
        Ok(())
    }

    /// Take `rgba` as the frame shown before the next one, without writing it: a part that
    /// starts mid-file then writes its first frame as the changed rectangle, as the whole
    /// file would.
    pub fn follow(&mut self, rgba: &[u8]) -> Result<()> {
        let (w, h) = (self.width as usize, self.height as usize);
        if rgba.len() != w * h * 4 {
            return Err(CoreError::BadImage(format!("a {}×{} frame needs {} bytes, got {}", w, h, w * h * 4, rgba.len())));
        }
        let mut prev = std::mem::take(&mut self.prev);
        self.palette.map(rgba, self.width, self.dither, &mut prev);
        self.prev = prev;
        self.has_prev = true;
        Ok(())
    }

    /// The rest of this part's bytes, without the file's trailer (for every part but the
    /// last, which ends with `finish`).
    pub fn finish_part(&mut self) -> Result<Vec<u8>> {
        let mut enc = self.encoder.take().ok_or_else(|| gif_err("already finished"))?;
        let bytes = std::mem::take(enc.get_mut());
        // Dropped with an empty buffer: the trailer it writes goes nowhere.
        drop(enc);
        Ok(bytes)
    }
}

/// GIF frame delay for a frame rate, in centiseconds, at least 2.
pub fn delay_cs(fps: f64) -> u16 {
    ((100.0 / fps).round() as i64).clamp(2, 65535) as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(bytes: &[u8]) -> (u32, u32, Vec<Vec<u8>>, Vec<u16>) {
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut d = opts.read_info(bytes).unwrap();
        let (w, h) = (d.width() as u32, d.height() as u32);
        let mut canvas = vec![0u8; (w * h * 4) as usize];
        let (mut frames, mut delays) = (vec![], vec![]);
        while let Some(f) = d.read_next_frame().unwrap() {
            for y in 0..f.height as usize {
                for x in 0..f.width as usize {
                    let s = (y * f.width as usize + x) * 4;
                    let t = ((y + f.top as usize) * w as usize + x + f.left as usize) * 4;
                    canvas[t..t + 4].copy_from_slice(&f.buffer[s..s + 4]);
                }
            }
            frames.push(canvas.clone());
            delays.push(f.delay);
        }
        (w, h, frames, delays)
    }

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

    #[test]
    fn a_streamed_file_is_the_same_file() {
        let (w, h) = (24u32, 16u32);
        let frame = |k: u32| -> Vec<u8> { (0..w * h).flat_map(|i| [((i + k * 5) * 7 % 256) as u8, (i * 3 % 256) as u8, 90, 255]).collect() };
        let make = || GifWriter::new(w, h, Palette::from_rgba(&frame(0), 64), Dither::Ordered, 0).unwrap();
        let (mut whole, mut streamed) = (make(), make());
        let mut parts = streamed.take_bytes();
        for k in 0..12 {
            whole.add_frame(&frame(k), 4).unwrap();
            streamed.add_frame(&frame(k), 4).unwrap();
            parts.extend(streamed.take_bytes());
            assert_eq!(streamed.len(), whole.len());
        }
        parts.extend(streamed.finish().unwrap());
        assert_eq!(parts, whole.finish().unwrap());
    }

    #[test]
    fn a_file_written_in_parts_is_the_same_file() {
        let (w, h) = (24u32, 16u32);
        let frame = |k: u32| -> Vec<u8> { (0..w * h).flat_map(|i| [((i + k * 5) * 7 % 256) as u8, (i * 3 % 256) as u8, if k % 4 == 2 { 90 } else { 30 }, 255]).collect() };
        let make = || GifWriter::new(w, h, Palette::from_rgba(&frame(0), 64), Dither::Ordered, 3).unwrap();
        let mut whole = make();
        for k in 0..12 {
            whole.add_frame(&frame(k), 4).unwrap();
        }
        let whole = whole.finish().unwrap();
        // Cut anywhere, into up to four parts (a part of one frame, the last frame alone).
        for cuts in [vec![0, 6, 12], vec![0, 1, 2, 11, 12], vec![0, 5, 9, 12], vec![0, 11, 12]] {
            let mut file = Vec::new();
            for p in 0..cuts.len() - 1 {
                let (from, to) = (cuts[p], cuts[p + 1]);
                let mut g = make();
                if from > 0 {
                    g.drop_header().unwrap();
                    g.follow(&frame(from - 1)).unwrap();
                }
                for k in from..to {
                    g.add_frame(&frame(k), 4).unwrap();
                    file.extend(g.take_bytes());
                }
                file.extend(if to == 12 { g.finish().unwrap() } else { g.finish_part().unwrap() });
            }
            assert_eq!(file, whole, "cut at {cuts:?}");
        }
        let mut g = make();
        g.add_frame(&frame(0), 4).unwrap();
        assert!(g.drop_header().is_err());
        assert!(g.follow(&frame(0)[4..]).is_err());
    }

    #[test]
    fn frames_round_trip_with_changed_rectangles_and_static_pixels_kept() {
        let (w, h) = (40u32, 30u32);
        let base: Vec<u8> = (0..w * h).flat_map(|i| [(i * 7 % 256) as u8, (i * 3 % 256) as u8, 90, 255]).collect();
        let mut moved = base.clone();
        for y in 10..14 {
            for x in 20..25 {
                let i = ((y * w + x) * 4) as usize;
                moved[i..i + 3].copy_from_slice(&[255, 0, 0]);
            }
        }
        let pal = Palette::from_rgba(&base, 64);
        for dither in [Dither::None, Dither::Ordered] {
            let mut g = GifWriter::new(w, h, pal.clone(), dither, 0).unwrap();
            g.add_frame(&base, 4).unwrap();
            g.add_frame(&moved, 4).unwrap();
            g.add_frame(&moved, 1).unwrap();
            g.add_frame(&base, 4).unwrap();
            let bytes = g.finish().unwrap();
            let (dw, dh, frames, delays) = decode(&bytes);
            assert_eq!((dw, dh, frames.len()), (w, h, 4));
            assert_eq!(delays, vec![4, 4, 2, 4]);
            assert_eq!(frames[0], frames[3], "frame 3 returns exactly to frame 0");
            assert_eq!(frames[1], frames[2]);
            // Outside the moved block every pixel is identical in every frame.
            for y in 0..h {
                for x in 0..w {
                    if (20..25).contains(&x) && (10..14).contains(&y) {
                        continue;
                    }
                    let i = ((y * w + x) * 4) as usize;
                    assert_eq!(frames[0][i..i + 4], frames[1][i..i + 4]);
                }
            }
        }
        assert_eq!(delay_cs(25.0), 4);
        assert_eq!(delay_cs(100.0), 2);
    }
}
