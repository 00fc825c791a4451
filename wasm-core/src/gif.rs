//! GIF export: one global palette for the whole animation (`palette.rs`), built from the
//! photo (a warp moves colours, it does not add new ones), so nothing flickers; only the
//! rectangle that changed since the previous frame is encoded, and it is looked for only
//! where a frame differs from its photo; a file can be written in parts, side by side.
//! (About 490 lines, two thirds of them tests: each of the writer's shortcuts, the
//! rectangles and the parts, is held to the plain writer's file, byte for byte.)

use crate::error::{CoreError, Result};
use crate::palette::{Dither, Palette};

/// A rectangle of pixels, inclusive: (x0, y0, x1, y1).
pub type Rect = (usize, usize, usize, usize);

/// A frame's photo and, when known, where the frame may differ from it (None inside: nowhere).
type Over<'a> = Option<(&'a [u8], Option<Option<Rect>>)>;

/// The smallest rectangle outside which `a` and `b` (RGBA, `w` pixels a row) are equal;
/// None if they are equal everywhere. Whole rows compare as memory; a row that differs is
/// searched from both ends.
fn differing_rect(a: &[u8], b: &[u8], w: usize) -> Option<Rect> {
    let mut r: Option<Rect> = None;
    for (y, (ra, rb)) in a.chunks_exact(4 * w).zip(b.chunks_exact(4 * w)).enumerate() {
        if ra == rb {
            continue;
        }
        let (pa, pb) = (ra.chunks_exact(4), rb.chunks_exact(4));
        let first = pa.clone().zip(pb.clone()).position(|(p, q)| p != q).unwrap_or(0);
        let last = w - 1 - pa.rev().zip(pb.rev()).position(|(p, q)| p != q).unwrap_or(0);
        r = Some(match r {
            None => (first, y, last, y),
            Some((x0, y0, x1, _)) => (x0.min(first), y0, x1.max(last), y),
        });
    }
    r
}


/// Where the previous frame may differ from the photo the frames are warped from.
#[derive(Clone, Copy)]
enum Known {
    /// Not known (a frame given without its photo): compare whole frames.
    Nothing,
    /// Equal to the photo outside this rectangle (None: equal everywhere).
    Within(Option<Rect>),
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
    /// The photo's own indices, for frames given with the photo they are warped from
    /// (`add_frame_over`), and which photo that is (see `photo_key`).
    base: Vec<u8>,
    base_key: Option<(usize, usize, u64)>,
    /// Where `prev`, and `cur` (the frame before it, its buffer reused), may differ from
    /// that photo.
    prev_known: Known,
    cur_known: Known,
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
        Ok(GifWriter { width, height, palette, dither, encoder: Some(encoder), prev: Vec::new(), cur: Vec::new(), frames: 0, has_prev: false, base: Vec::new(), base_key: None, prev_known: Known::Nothing, cur_known: Known::Nothing, taken: 0 })
    }

    pub fn frames(&self) -> u32 {
        self.frames
    }

    /// The global palette's colours (3 bytes each).
    pub fn palette_rgb(&self) -> &[u8] {
        &self.palette.rgb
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
        self.add(rgba, None, delay_cs)
    }

    /// `add_frame` for a frame warped from `photo` (the same photo every time, as a
    /// warper's frames are): where the frame is still the photo, the photo's indices are
    /// used (mapped once), and only where this frame or the last one differs from it is
    /// compared. The same file as `add_frame`, byte for byte, for much less work when only a
    /// face moves.
    /// `changed`: where the frame may differ from the photo, when the caller knows (the
    /// warper does: `Warper::dirty`); else it is found by comparing.
    pub fn add_frame_over(&mut self, rgba: &[u8], photo: &[u8], changed: Option<Option<Rect>>, delay_cs: u16) -> Result<()> {
        self.add(rgba, Some((photo, changed)), delay_cs)
    }

    fn check(&self, rgba: &[u8]) -> Result<()> {
        let (w, h) = (self.width as usize, self.height as usize);
        if rgba.len() != w * h * 4 {
            return Err(CoreError::BadImage(format!("a {}×{} frame needs {} bytes, got {}", w, h, w * h * 4, rgba.len())));
        }
        Ok(())
    }

    /// Which photo this is, cheaply: where it lives, its length, and a few thousand of its
    /// pixels (a warper's photo stays where it is as long as the warper lives).
    fn photo_key(photo: &[u8]) -> (usize, usize, u64) {
        let step = (photo.len() / 4 / 4096).max(1) * 4;
        let sum = photo.chunks_exact(4).step_by(step / 4).fold(0xcbf2_9ce4_8422_2325u64, |h, p| (h ^ u32::from_le_bytes([p[0], p[1], p[2], p[3]]) as u64).wrapping_mul(0x100_0000_01b3));
        (photo.as_ptr() as usize, photo.len(), sum)
    }

    /// The frame's indices into `out`, and where it differs from `photo` when given. `was`:
    /// where `out` already differs from the photo's indices (only there are they put back).
    fn indices(&mut self, rgba: &[u8], over: Over, out: &mut Vec<u8>, was: Known) -> Result<Known> {
        self.check(rgba)?;
        let Some((photo, changed)) = over else {
            self.palette.map(rgba, self.width, self.dither, out);
            return Ok(Known::Nothing);
        };
        self.check(photo)?;
        let key = Self::photo_key(photo);
        let mut was = was;
        if self.base_key != Some(key) {
            was = Known::Nothing;
            let mut base = std::mem::take(&mut self.base);
            self.palette.map(photo, self.width, self.dither, &mut base);
            self.base = base;
            self.base_key = Some(key);
            // The frames before this one were over another photo (or none): compare them
            // whole, and fill their buffers whole.
            self.prev_known = Known::Nothing;
            self.cur_known = Known::Nothing;
        }
        let w = self.width as usize;
        let r = changed.unwrap_or_else(|| differing_rect(rgba, photo, w));
        match was {
            _ if out.len() != self.base.len() => {
                out.clear();
                out.extend_from_slice(&self.base);
            }
            Known::Nothing => out.copy_from_slice(&self.base),
            Known::Within(None) => {}
            Known::Within(Some((x0, y0, x1, y1))) => {
                for y in y0..=y1 {
                    out[y * w + x0..=y * w + x1].copy_from_slice(&self.base[y * w + x0..=y * w + x1]);
                }
            }
        }
        if let Some((x0, y0, x1, y1)) = r {
            for y in y0..=y1 {
                let (a, b) = (y * w + x0, y * w + x1 + 1);
                self.palette.map_row(&rgba[4 * a..4 * b], x0, y, self.dither, &mut out[a..b]);
            }
        }
        Ok(Known::Within(r))
    }

    fn add(&mut self, rgba: &[u8], photo: Over, delay_cs: u16) -> Result<()> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut cur = std::mem::take(&mut self.cur);
        let known = match self.indices(rgba, photo, &mut cur, self.cur_known) {
            Ok(k) => k,
            Err(e) => {
                self.cur = cur;
                return Err(e);
            }
        };
        // The rectangle that differs from the previous frame (all of it for the first): only
        // where either frame may differ from the photo, when both are known that way.
        let (mut x0, mut y0, mut x1, mut y1) = (0usize, 0usize, w - 1, h - 1);
        if self.has_prev {
            let within = match (known, self.prev_known) {
                (Known::Within(a), Known::Within(b)) => crate::image::union_box(a, b),
                _ => Some((0, 0, w - 1, h - 1)),
            };
            let (mut minx, mut miny, mut maxx, mut maxy) = (w, h, 0usize, 0usize);
            if let Some((ux0, uy0, ux1, uy1)) = within {
                for y in uy0..=uy1 {
                    let (a, b) = (&cur[y * w + ux0..y * w + ux1 + 1], &self.prev[y * w + ux0..y * w + ux1 + 1]);
                    if a == b {
                        continue;
                    }
                    let first = ux0 + a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
                    let last = ux1 - a.iter().rev().zip(b.iter().rev()).position(|(p, q)| p != q).unwrap_or(0);
                    minx = minx.min(first);
                    maxx = maxx.max(last);
                    miny = miny.min(y);
                    maxy = maxy.max(y);
                }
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
        self.cur_known = std::mem::replace(&mut self.prev_known, known);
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
    /// file would. `photo`: as for `add_frame_over`.
    pub fn follow(&mut self, rgba: &[u8], photo: Option<(&[u8], Option<Option<Rect>>)>) -> Result<()> {
        let mut prev = std::mem::take(&mut self.prev);
        let known = self.indices(rgba, photo, &mut prev, self.prev_known);
        self.prev = prev;
        self.prev_known = known?;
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

    /// A file written in parts cut at `cuts` (frame indices, 0 first, the frame count last),
    /// each by its own writer from `make`: `follow(g, k)` gives a part the frame before its
    /// first, `add(g, k)` adds frame k. The parts concatenated.
    fn in_parts(cuts: &[usize], make: impl Fn() -> GifWriter, follow: impl Fn(&mut GifWriter, usize), add: impl Fn(&mut GifWriter, usize)) -> Vec<u8> {
        let mut file = Vec::new();
        let last = cuts[cuts.len() - 1];
        for p in 0..cuts.len() - 1 {
            let (from, to) = (cuts[p], cuts[p + 1]);
            let mut g = make();
            if from > 0 {
                g.drop_header().unwrap();
                follow(&mut g, from - 1);
            }
            for k in from..to {
                add(&mut g, k);
                file.extend(g.take_bytes());
            }
            file.extend(if to == last { g.finish().unwrap() } else { g.finish_part().unwrap() });
        }
        file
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
            let file = in_parts(&cuts, make, |g, k| g.follow(&frame(k as u32), None).unwrap(), |g, k| g.add_frame(&frame(k as u32), 4).unwrap());
            assert_eq!(file, whole, "cut at {cuts:?}");
        }
        let mut g = make();
        g.add_frame(&frame(0), 4).unwrap();
        assert!(g.drop_header().is_err());
        assert!(g.follow(&frame(0)[4..], None).is_err());
    }

    #[test]
    fn frames_over_their_photo_make_the_same_file() {
        // Frames that are the photo but for a few rectangles (here and there, at the edges,
        // none at all), with and without dithering, whole and in parts, some given without
        // their photo and one over another photo: every file is the plain one, byte for byte.
        let (w, h) = (37u32, 23u32);
        let mut rnd = crate::resample::xorshift(0x5eed_1234_abcd_0042);
        let photo: Vec<u8> = (0..w * h).flat_map(|i| [(i * 7 % 256) as u8, (i * 3 % 200) as u8, (i * 11 % 256) as u8, 255]).collect();
        let other: Vec<u8> = photo.iter().map(|v| v.wrapping_add(40)).collect();
        let frames: Vec<Vec<u8>> = (0..40)
            .map(|k| {
                let mut f = photo.clone();
                if k % 9 == 4 {
                    return f;
                }
                for _ in 0..(rnd() % 3) {
                    let (x0, y0) = ((rnd() % w as u64) as u32, (rnd() % h as u64) as u32);
                    let (x1, y1) = ((x0 + (rnd() % 12) as u32).min(w - 1), (y0 + (rnd() % 9) as u32).min(h - 1));
                    for y in y0..=y1 {
                        for x in x0..=x1 {
                            let i = ((y * w + x) * 4) as usize;
                            f[i..i + 3].copy_from_slice(&[(rnd() % 256) as u8, 200, (k * 5 % 256) as u8]);
                        }
                    }
                }
                f
            })
            .collect();
        let photo_of = |k: usize| if k == 20 { None } else if k == 30 { Some(&other) } else { Some(&photo) };
        // Where each frame differs from its photo, given for some frames (as a warper gives
        // it: a rectangle a little larger than the change, or the whole frame) and found for the rest.
        let hint = |k: usize| -> Option<Option<Rect>> {
            let found = photo_of(k).map(|ph| differing_rect(&frames[k], ph, w as usize))?;
            match k % 3 {
                0 => None,
                1 => Some(found.map(|(x0, y0, x1, y1)| (x0.saturating_sub(2), y0.saturating_sub(1), (x1 + 3).min(w as usize - 1), (y1 + 1).min(h as usize - 1)))),
                _ => Some(Some((0, 0, w as usize - 1, h as usize - 1))),
            }
        };
        for dither in [Dither::None, Dither::Ordered] {
            let make = || GifWriter::new(w, h, Palette::from_rgba(&photo, 64), dither, 0).unwrap();
            let mut plain = make();
            for f in &frames {
                plain.add_frame(f, 4).unwrap();
            }
            let plain = plain.finish().unwrap();
            for cuts in [vec![0, 40], vec![0, 13, 21, 31, 40]] {
                let file = in_parts(
                    &cuts,
                    make,
                    |g, k| g.follow(&frames[k], photo_of(k).map(|v| (v.as_slice(), hint(k)))).unwrap(),
                    |g, k| match photo_of(k) {
                        Some(ph) => g.add_frame_over(&frames[k], ph, hint(k), 4).unwrap(),
                        None => g.add_frame(&frames[k], 4).unwrap(),
                    },
                );
                assert_eq!(file, plain, "{dither:?}, cut at {cuts:?}");
            }
        }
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
