// Quick native timing of each method on a synthetic 512² frame (cargo run --release --example timing).
use facewarp_core::{Filter, Method, RgbaImage, Warper};
use glam::DVec2;
use std::time::Instant;

fn main() {
    let side = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(512u32);
    let data: Vec<u8> = (0..side * side * 4).map(|i| (i * 7 % 251) as u8).collect();
    let img = RgbaImage::new(side, side, data).unwrap();
    let c = side as f64 / 2.0;
    let src: Vec<DVec2> = (0..68).map(|i| {
        let a = i as f64 * 0.37;
        DVec2::new(c + (a.cos() * (20.0 + i as f64 * 1.5)), c + (a.sin() * (20.0 + i as f64 * 1.5)))
    }).collect();
    let dst: Vec<DVec2> = src.iter().enumerate().map(|(i, p)| *p + DVec2::new((i % 5) as f64 - 2.0, (i % 3) as f64 - 1.0)).collect();
    println!("raw sample loop {:.2} ms", raw_sample_loop(&img));
    for f in Filter::ALL {
        for m in Method::ALL {
            let mut w = Warper::new(img.clone());
            w.set_method(m);
            w.set_filter(f);
            w.set_anchors(&src, &[]).unwrap();
            w.render(&dst).unwrap();
            let n = 20;
            let t = Instant::now();
            for _ in 0..n {
                w.render(&dst).unwrap();
            }
            println!("{:9} {:12} {:7.2} ms", f.name(), m.name(), t.elapsed().as_secs_f64() * 1000.0 / n as f64);
        }
    }
}

#[allow(dead_code)]
fn raw_sample_loop(img: &RgbaImage) -> f64 {
    let mut out = vec![0u8; img.data().len()];
    let t = Instant::now();
    for _ in 0..20 {
        for y in 0..img.height {
            for x in 0..img.width {
                let p = facewarp_core::internals::sample(img, x as f32 + 0.3, y as f32 + 0.6, Filter::Bilinear);
                let i = ((y * img.width + x) * 4) as usize;
                out[i..i + 4].copy_from_slice(&p);
            }
        }
    }
    std::hint::black_box(&out);
    t.elapsed().as_secs_f64() * 1000.0 / 20.0
}
