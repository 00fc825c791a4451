//! Hooks for the benchmark and the self-test, kept apart from the product API: none of
//! them is needed to make or play an animation.

use super::{js_error, points, Warper};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Warper {
    /// Benchmark only: run the RBF steps up to `stage` (0 fit, 1 + field, 2 whole frame);
    /// returns the pixels whose displacement is evaluated (the support box).
    #[wasm_bindgen(js_name = rbfStage)]
    pub fn rbf_stage(&mut self, dst: &[f64], stage: u8) -> Result<usize, JsValue> {
        let pts = points(dst, "destination positions")?;
        self.inner.rbf_stage(&pts, stage).map_err(js_error)
    }

    /// Tests: the largest distance (px) between the map an RBF frame is rendered with and
    /// the exact fitted map, over every pixel the Gaussians reach.
    #[wasm_bindgen(js_name = rbfMapError)]
    pub fn rbf_map_error(&mut self, dst: &[f64]) -> Result<f64, JsValue> {
        let pts = points(dst, "destination positions")?;
        self.inner.rbf_map_error(&pts).map_err(js_error)
    }
}

/// Benchmark floor: copies a `bytes`-long buffer inside wasm `reps` times (the memory-copy
/// baseline every frame time is read against). Returns a byte of the result so the copies
/// cannot be optimised away.
#[wasm_bindgen(js_name = copyBaseline)]
pub fn copy_baseline(bytes: usize, reps: u32) -> u8 {
    let src: Vec<u8> = (0..bytes).map(|i| i as u8).collect();
    let mut dst = vec![0u8; bytes];
    for r in 0..reps {
        dst.copy_from_slice(&src);
        dst[r as usize % bytes.max(1)] ^= 1;
    }
    dst[bytes / 2]
}

/// The resampling kernels this build runs (`"simd128"` or `"scalar"`) and how many of `samples`
/// random samples its fast paths get different from the scalar reference (0 expected).
#[wasm_bindgen(js_name = kernelSelfTest)]
pub fn kernel_self_test(samples: u32) -> String {
    format!("{} {}", crate::resample::KERNEL, crate::resample::kernel_mismatches(samples))
}
