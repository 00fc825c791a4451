#![allow(dead_code)]
use facewarp_core::RgbaImage;
use glam::DVec2;

/// Seeded xorshift64*: the same sequence natively and in wasm.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Load a PNG from ../tests/fixtures as RGBA.
pub fn fixture(name: &str) -> RgbaImage {
    let path = format!("{}/../tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).expect("fixture exists")));
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("png frame");
    let (w, h) = (info.width, info.height);
    let px = (w * h) as usize;
    let data = match info.color_type {
        png::ColorType::Rgba => buf[..px * 4].to_vec(),
        png::ColorType::Rgb => buf[..px * 3].chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        other => panic!("unexpected fixture colour type {other:?}"),
    };
    RgbaImage::new(w, h, data).expect("fixture size")
}

/// A textured test card: gradients plus seeded noise, so every pixel differs from its neighbours.
pub fn texture(w: u32, h: u32, seed: u64) -> RgbaImage {
    let mut rng = Rng(seed);
    let mut data = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let n = rng.below(40) as u32;
            data.extend_from_slice(&[
                ((x * 255 / w.max(1)) as u32 / 2 + n) as u8,
                ((y * 255 / h.max(1)) as u32 / 2 + n) as u8,
                (((x ^ y) & 63) * 3 + n) as u8,
                255,
            ]);
        }
    }
    RgbaImage::new(w, h, data).unwrap()
}

/// Random anchors at least `min_gap` apart inside a `w`×`h` image, away from the border by `inset`.
pub fn random_anchors(rng: &mut Rng, n: usize, w: u32, h: u32, inset: f64, min_gap: f64) -> Vec<DVec2> {
    let mut pts: Vec<DVec2> = Vec::new();
    while pts.len() < n {
        let p = DVec2::new(rng.range(inset, w as f64 - 1.0 - inset), rng.range(inset, h as f64 - 1.0 - inset));
        if pts.iter().all(|q| q.distance(p) >= min_gap) {
            pts.push(p);
        }
    }
    pts
}

/// Float bilinear sample, edge-clamped, no fixed point: the reference the fast path is held to.
pub fn sample_reference(img: &RgbaImage, x: f64, y: f64) -> [f64; 4] {
    let x = x.clamp(0.0, img.width as f64 - 1.0);
    let y = y.clamp(0.0, img.height as f64 - 1.0);
    let (x0, y0) = (x.floor() as u32, y.floor() as u32);
    let (x1, y1) = ((x0 + 1).min(img.width - 1), (y0 + 1).min(img.height - 1));
    let (fx, fy) = (x - x0 as f64, y - y0 as f64);
    let mut out = [0.0; 4];
    for c in 0..4 {
        let p = |xx, yy| img.pixel(xx, yy)[c] as f64;
        out[c] = (p(x0, y0) * (1.0 - fx) + p(x1, y0) * fx) * (1.0 - fy) + (p(x0, y1) * (1.0 - fx) + p(x1, y1) * fx) * fy;
    }
    out
}
