//! The inside of a mouth that opens wider than it was (a jaw drop, Surprise, Fear).
//!
//! A warp stretches what lies between the lips: the teeth go tall and thin. A real mouth
//! does otherwise. The upper teeth stay with the upper lip and the lower teeth go down with
//! the lower lip, and the new gap between them is the dark inside of the mouth. When Find
//! face placed the inner-lip landmarks (60–67) as anchors, this pass redraws the inside
//! of the destination's inner lip contour that way, for every local method. The upper half
//! of the source's opening follows the upper lip, the lower half the lower lip, unstretched,
//! and the rest is the darkest colour found inside the source's mouth. Columns where the
//! mouth opened no wider keep the warp.
//!
//! It works in the mouth's own frame: `s` runs from the inner corner 60 (0) to 64 (1) and
//! `t` across, downwards. The upper contour is 60, 61, 62, 63, 64 and the lower one
//! 60, 67, 66, 65, 64.

use crate::image::RgbaImage;
use crate::resample::{sample, Filter};
use glam::DVec2;

/// Anchor indices of the inner lips: the corners (60, 64), the upper lip (61, 62, 63) and
/// the lower lip (67, 66, 65), each left to right.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mouth {
    pub corners: [usize; 2],
    pub upper: [usize; 3],
    pub lower: [usize; 3],
}

/// The mouth in one pose, in its own frame.
struct Frame {
    origin: DVec2,
    u: DVec2,
    n: DVec2,
    len: f64,
    up: [(f64, f64); 5],
    lo: [(f64, f64); 5],
}

/// Only this much wider than the source (px) counts as opened.
const OPENED_PX: f64 = 0.75;
/// The inside of an open mouth is about this dark (luminance, 0–255).
const DARK_LUMA: f64 = 26.0;

fn lerp(poly: &[(f64, f64); 5], s: f64) -> f64 {
    for k in 0..4 {
        let ((s0, t0), (s1, t1)) = (poly[k], poly[k + 1]);
        if s <= s1 || k == 3 {
            let f = if s1 > s0 { ((s - s0) / (s1 - s0)).clamp(0.0, 1.0) } else { 0.0 };
            return t0 + f * (t1 - t0);
        }
    }
    0.0
}

impl Frame {
    fn of(m: &Mouth, pts: &[DVec2]) -> Option<Frame> {
        let (a, b) = (pts[m.corners[0]], pts[m.corners[1]]);
        let len = a.distance(b);
        if len < 2.0 {
            return None;
        }
        let u = (b - a) / len;
        let n = DVec2::new(-u.y, u.x);
        let st = |p: DVec2| ((p - a).dot(u) / len, (p - a).dot(n));
        let line = |mid: [usize; 3]| {
            let mut l = [st(a), st(pts[mid[0]]), st(pts[mid[1]]), st(pts[mid[2]]), st(b)];
            l.sort_by(|p, q| p.0.total_cmp(&q.0));
            l
        };
        Some(Frame { origin: a, u, n, len, up: line(m.upper), lo: line(m.lower) })
    }
    fn point(&self, s: f64, t: f64) -> DVec2 {
        self.origin + self.u * (s * self.len) + self.n * t
    }
    fn st(&self, p: DVec2) -> (f64, f64) {
        ((p - self.origin).dot(self.u) / self.len, (p - self.origin).dot(self.n))
    }
    /// The pixel box around the contour, clipped to a `w`×`h` frame.
    fn bounds(&self, w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
        crate::image::pixel_box(self.up.iter().chain(&self.lo).map(|&(s, t)| self.point(s, t)), w, h)
    }
}

/// The inside of the mouth's colour: the hue of the darkest sixth of the source's pixels
/// between the inner lips, as dark as the inside of a mouth is (a luminance of at most
/// `DARK_LUMA`; none open: a dark red-brown).
fn dark(img: &RgbaImage, f: &Frame) -> [u8; 4] {
    let mut inside: Vec<(u32, [u8; 4])> = Vec::new();
    if let Some((x0, y0, x1, y1)) = f.bounds(img.width, img.height) {
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (s, t) = f.st(DVec2::new(x as f64, y as f64));
                if (0.0..=1.0).contains(&s) && t > lerp(&f.up, s) && t < lerp(&f.lo, s) {
                    let p = img.pixel(x, y);
                    inside.push((p[0] as u32 * 299 + p[1] as u32 * 587 + p[2] as u32 * 114, p));
                }
            }
        }
    }
    if inside.is_empty() {
        return [28, 12, 12, 255];
    }
    inside.sort_by_key(|&(l, _)| l);
    let k = (inside.len() / 6).max(1);
    let mut sum = [0u32; 3];
    for (_, p) in &inside[..k] {
        for c in 0..3 {
            sum[c] += p[c] as u32;
        }
    }
    let mean = sum.map(|v| v as f64 / k as f64);
    let luma = 0.299 * mean[0] + 0.587 * mean[1] + 0.114 * mean[2];
    let g = if luma > 0.0 { (DARK_LUMA / luma).min(0.8) } else { 0.0 };
    [(mean[0] * g).round() as u8, (mean[1] * g).round() as u8, (mean[2] * g).round() as u8, 255]
}

impl Mouth {
    /// The pixels `paint` may draw for pose `dst` in a `w`×`h` frame (None: none).
    pub fn bounds(&self, dst: &[DVec2], w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
        Frame::of(self, dst)?.bounds(w, h)
    }

    /// Redraw the inside of the mouth where pose `dst` opens it wider than `src` (the user
    /// anchors' sources). Returns the pixels drawn.
    pub fn paint(&self, img: &RgbaImage, src: &[DVec2], dst: &[DVec2], out: &mut [u8], filter: Filter) -> u32 {
        let (Some(fs), Some(fd)) = (Frame::of(self, src), Frame::of(self, dst)) else { return 0 };
        let Some((x0, y0, x1, y1)) = fd.bounds(img.width, img.height) else { return 0 };
        let mut colour: Option<[u8; 4]> = None;
        let mut drawn = 0;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (s, t) = fd.st(DVec2::new(x as f64, y as f64));
                if !(0.0..=1.0).contains(&s) {
                    continue;
                }
                let (tu, tl) = (lerp(&fd.up, s), lerp(&fd.lo, s));
                let (su, sl) = (lerp(&fs.up, s), lerp(&fs.lo, s));
                let hs = (sl - su).max(0.0);
                if t <= tu || t >= tl || tl - tu <= hs + OPENED_PX {
                    continue;
                }
                // Depth below the upper lip and above the lower one; each lip carries half of
                // the source's opening with it (its teeth), at their own size.
                let (a, b, half) = (t - tu, tl - t, hs / 2.0);
                let teeth = if a <= b { fs.point(s, su + a.min(half)) } else { fs.point(s, sl - b.min(half)) };
                let into_gap = a.min(b) - half;
                let alpha = ((into_gap + 0.5) / 1.5).clamp(0.0, 1.0);
                let p = sample(img, teeth.x as f32, teeth.y as f32, filter);
                let d = *colour.get_or_insert_with(|| dark(img, &fs));
                // Pixels the lips' contour crosses keep part of the warp (no jagged edge).
                let cover = a.min(b).min(1.0);
                let i = 4 * (y * img.width + x) as usize;
                for c in 0..4 {
                    let ours = p[c] as f64 * (1.0 - alpha) + d[c] as f64 * alpha;
                    out[i + c] = (out[i + c] as f64 * (1.0 - cover) + ours * cover).round() as u8;
                }
                drawn += 1;
            }
        }
        drawn
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mouth 40 px wide, 6 px open, on a photo whose rows are bands: lips above and
    /// below, "teeth" (light) just inside each lip, dark in the very middle.
    fn setup() -> (RgbaImage, Mouth, Vec<DVec2>) {
        let (w, h) = (80u32, 60u32);
        let data = (0..w * h)
            .flat_map(|i| {
                let y = (i / w) as i32;
                let v = match y {
                    ..=26 => 150,
                    27..=28 => 240,
                    29..=30 => 20,
                    31..=32 => 230,
                    _ => 150,
                };
                [v, v / 2, v / 2, 255]
            })
            .collect();
        let img = RgbaImage::new(w, h, data).unwrap();
        // 0: corner 60, 1–3: upper 61–63, 4: corner 64, 5–7: lower 67, 66, 65.
        let src = vec![
            DVec2::new(20.0, 30.0),
            DVec2::new(30.0, 27.0),
            DVec2::new(40.0, 27.0),
            DVec2::new(50.0, 27.0),
            DVec2::new(60.0, 30.0),
            DVec2::new(30.0, 33.0),
            DVec2::new(40.0, 33.0),
            DVec2::new(50.0, 33.0),
        ];
        (img, Mouth { corners: [0, 4], upper: [1, 2, 3], lower: [5, 6, 7] }, src)
    }

    #[test]
    fn an_opening_mouth_gets_a_dark_gap_and_teeth_at_their_own_size() {
        let (img, m, src) = setup();
        // The lower lip drops 10 px.
        let dst: Vec<DVec2> = src.iter().enumerate().map(|(i, p)| if i >= 5 { *p + DVec2::new(0.0, 10.0) } else { *p }).collect();
        let mut out = img.data().to_vec();
        assert!(m.paint(&img, &src, &dst, &mut out, Filter::Bicubic) > 100);
        let at = |y: u32| out[4 * (y * 80 + 40) as usize];
        // Just under the upper lip: the upper "teeth", still light, 2 px tall, not 5.
        assert!(at(28) > 200, "{}", at(28));
        // The middle of the new gap: dark, darker than anything the photo had there.
        for y in 32..=38 {
            assert!(at(y) <= 20, "row {y}: {}", at(y));
        }
        // Just above the dropped lower lip: the lower teeth, light again.
        assert!(at(42) > 180, "{}", at(42));
        // Nothing outside the opening is touched.
        for (i, (a, b)) in out.iter().zip(img.data()).enumerate() {
            let y = (i / 4) as u32 / 80;
            if !(27..=43).contains(&y) {
                assert_eq!(a, b, "pixel {}", i / 4);
            }
        }
    }

    #[test]
    fn a_mouth_that_does_not_open_wider_keeps_the_warp() {
        let (img, m, src) = setup();
        let mut out = img.data().to_vec();
        assert_eq!(m.paint(&img, &src, &src, &mut out, Filter::Bicubic), 0);
        // Closing (the lower lip up 2 px) draws nothing either.
        let dst: Vec<DVec2> = src.iter().enumerate().map(|(i, p)| if i >= 5 { *p - DVec2::new(0.0, 2.0) } else { *p }).collect();
        assert_eq!(m.paint(&img, &src, &dst, &mut out, Filter::Bicubic), 0);
        assert_eq!(out, img.data());
    }
}
