//! `RgbaImage`: the photo as the core sees it (RGBA8, row-major, no padding).

use crate::error::{CoreError, Result};
use glam::DVec2;

/// The smallest box of pixels (inclusive x0, y0, x1, y1) holding these points, clipped to a
/// `w`×`h` frame; None if it is empty there. Where a frame changed: the moving triangles'
/// vertices, the mouth's outline.
pub(crate) fn pixel_box(points: impl IntoIterator<Item = DVec2>, w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in points {
        (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
    }
    let (x0, y0) = (x0.floor().max(0.0), y0.floor().max(0.0));
    let (x1, y1) = (x1.ceil().min(w as f64 - 1.0), y1.ceil().min(h as f64 - 1.0));
    (x0 <= x1 && y0 <= y1).then_some((x0 as u32, y0 as u32, x1 as u32, y1 as u32))
}

/// The box holding both (either may be empty).
pub(crate) fn union_box<T: Ord + Copy>(a: Option<(T, T, T, T)>, b: Option<(T, T, T, T)>) -> Option<(T, T, T, T)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))),
        (a, None) => a,
        (None, b) => b,
    }
}

/// Longest side the core accepts. The app downscales to a working size (1024 by default,
/// 2048 at most) before the core sees a photo; this is the hard ceiling behind it.
pub const MAX_SIDE: u32 = 8192;
/// Largest pixel count the core accepts (64 Mpix = 256 MB of RGBA).
pub const MAX_PIXELS: u64 = 64 * 1024 * 1024;

// The pixels are held once, as `u32`s whose bytes are the RGBA bytes (little-endian), and
// read as bytes through `data`: a big-endian target would need them swapped.
#[cfg(target_endian = "big")]
compile_error!("RgbaImage keeps its pixels as little-endian u32s");

#[derive(Clone, Debug, PartialEq)]
pub struct RgbaImage {
    pub width: u32,
    pub height: u32,
    /// The pixels as little-endian `u32`s (r | g<<8 | b<<16 | a<<24), for the resampler's
    /// packed arithmetic (one load per pixel instead of four); [`RgbaImage::data`] is the
    /// same memory as RGBA bytes. One copy, not two: a worker's photo costs 4 bytes a pixel,
    /// and a frame reads one copy's cache lines, not two.
    pub(crate) packed: Vec<u32>,
}

fn pack(data: &[u8]) -> Vec<u32> {
    data.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
}

impl RgbaImage {
    pub fn new(width: u32, height: u32, data: Vec<u8>) -> Result<Self> {
        check_size(width, height)?;
        let expected = width as usize * height as usize * 4;
        if data.len() != expected {
            return Err(CoreError::BadImage(format!(
                "a {width}×{height} RGBA image needs {expected} bytes, got {}",
                data.len()
            )));
        }
        Ok(RgbaImage { width, height, packed: pack(&data) })
    }

    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Result<Self> {
        check_size(width, height)?;
        let n = width as usize * height as usize;
        Ok(RgbaImage { width, height, packed: vec![u32::from_le_bytes(rgba); n] })
    }

    /// The pixels as RGBA bytes, row-major, no padding.
    #[inline]
    pub fn data(&self) -> &[u8] {
        // SAFETY: u8 has no alignment or validity requirement; the length is the u32s' bytes.
        unsafe { core::slice::from_raw_parts(self.packed.as_ptr() as *const u8, self.packed.len() * 4) }
    }

    /// The pixels as RGBA bytes, to write.
    #[inline]
    pub fn data_mut(&mut self) -> &mut [u8] {
        // SAFETY: as for `data`; every byte pattern is a valid u32.
        unsafe { core::slice::from_raw_parts_mut(self.packed.as_mut_ptr() as *mut u8, self.packed.len() * 4) }
    }

    #[inline]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        let d = self.data();
        [d[i], d[i + 1], d[i + 2], d[i + 3]]
    }
}

pub fn check_size(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(CoreError::BadImage(format!("image size {width}×{height} has a zero side")));
    }
    if width > MAX_SIDE || height > MAX_SIDE || width as u64 * height as u64 > MAX_PIXELS {
        return Err(CoreError::BadImage(format!(
            "image size {width}×{height} is larger than the core's limit ({MAX_SIDE} px per side, {} Mpix)",
            MAX_PIXELS / (1024 * 1024)
        )));
    }
    Ok(())
}
