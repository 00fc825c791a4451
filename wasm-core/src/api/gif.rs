//! The GIF encoder's handle: frames stream in (from JS pixels or straight from a `Warper`),
//! the file comes out in parts as it is written.

use super::{js_error, Warper};
use wasm_bindgen::prelude::*;

/// Streams frames into a GIF with one global palette (see `gif.rs`).
#[wasm_bindgen]
pub struct GifEncoder {
    pub(super) inner: crate::gif::GifWriter,
}

#[wasm_bindgen]
impl GifEncoder {
    /// `paletteSource`: RGBA pixels the palette is built from (the photo at the GIF's size);
    /// `dither`: "none" | "ordered"; `loopCount`: 0 = forever.
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32, palette_source: &[u8], dither: &str, loop_count: u16) -> Result<GifEncoder, JsValue> {
        let dither = crate::Dither::from_name(dither).map_err(js_error)?;
        let palette = crate::Palette::from_rgba(palette_source, 256);
        Ok(GifEncoder { inner: crate::gif::GifWriter::new(width, height, palette, dither, loop_count).map_err(js_error)? })
    }

    /// An encoder with this palette (`rgb`: 3 bytes a colour, up to 256 colours; one an
    /// earlier encoder made, `palette`), which then need not be learnt again.
    #[wasm_bindgen(js_name = withPalette)]
    pub fn with_palette(width: u32, height: u32, rgb: &[u8], dither: &str, loop_count: u16) -> Result<GifEncoder, JsValue> {
        if rgb.is_empty() || rgb.len() % 3 != 0 || rgb.len() > 768 {
            return Err(js_error(crate::CoreError::BadParameter(format!("a GIF palette is 3 bytes a colour, up to 256 colours, not {} bytes", rgb.len()))));
        }
        let dither = crate::Dither::from_name(dither).map_err(js_error)?;
        let palette = crate::Palette::from_colors(rgb.to_vec());
        Ok(GifEncoder { inner: crate::gif::GifWriter::new(width, height, palette, dither, loop_count).map_err(js_error)? })
    }

    /// The palette's colours, 3 bytes each (for `withPalette`).
    pub fn palette(&self) -> Vec<u8> {
        self.inner.palette_rgb().to_vec()
    }

    /// Add one RGBA frame shown for `delayCs` centiseconds (raised to at least 2).
    #[wasm_bindgen(js_name = addFrame)]
    pub fn add_frame(&mut self, rgba: &[u8], delay_cs: u16) -> Result<(), JsValue> {
        self.inner.add_frame(rgba, delay_cs).map_err(js_error)
    }

    /// Add the last frame `warper` rendered, straight from wasm memory (no copy out to JS
    /// and back in), and only where it differs from the warper's photo mapped and compared;
    /// the same file as `addFrame(warper.output(), delayCs)`. Alpha is
    /// ignored, as in `addFrame`: composite a transparent photo first and use `addFrame`.
    #[wasm_bindgen(js_name = addWarperFrame)]
    pub fn add_warper_frame(&mut self, warper: &Warper, delay_cs: u16) -> Result<(), JsValue> {
        self.inner.add_frame_over(warper.inner.output(), warper.inner.image().data(), changed(warper), delay_cs).map_err(js_error)
    }

    /// The bytes written since the last call (the file is every `takeBytes()` and then
    /// `finish()`, concatenated): call it after each frame so long exports do not
    /// accumulate in wasm memory.
    #[wasm_bindgen(js_name = takeBytes)]
    pub fn take_bytes(&mut self) -> Vec<u8> {
        self.inner.take_bytes()
    }

    /// Bytes written so far.
    #[wasm_bindgen(getter, js_name = byteLength)]
    pub fn byte_length(&self) -> usize {
        self.inner.len()
    }

    #[wasm_bindgen(getter, js_name = frameCount)]
    pub fn frame_count(&self) -> u32 {
        self.inner.frames()
    }

    /// A part of a file written by several encoders side by side, not its first: drop the
    /// header written so far (before the first frame only). Parts put together in order
    /// are the file one encoder writes.
    #[wasm_bindgen(js_name = dropHeader)]
    pub fn drop_header(&mut self) -> Result<(), JsValue> {
        self.inner.drop_header().map_err(js_error)
    }

    /// Take these RGBA pixels as the frame before the next one, without writing it (a part
    /// that starts mid-file).
    #[wasm_bindgen(js_name = followFrame)]
    pub fn follow_frame(&mut self, rgba: &[u8]) -> Result<(), JsValue> {
        self.inner.follow(rgba, None).map_err(js_error)
    }

    /// `followFrame` with the last frame `warper` rendered, straight from wasm memory.
    #[wasm_bindgen(js_name = followWarperFrame)]
    pub fn follow_warper_frame(&mut self, warper: &Warper) -> Result<(), JsValue> {
        self.inner.follow(warper.inner.output(), Some((warper.inner.image().data(), changed(warper)))).map_err(js_error)
    }

    /// End a part that is not the file's last: its remaining bytes, without the trailer.
    #[wasm_bindgen(js_name = finishPart)]
    pub fn finish_part(&mut self) -> Result<Vec<u8>, JsValue> {
        self.inner.finish_part().map_err(js_error)
    }

    /// Close the file and return its bytes.
    pub fn finish(&mut self) -> Result<Vec<u8>, JsValue> {
        self.inner.finish().map_err(js_error)
    }
}

/// Where the warper's last frame may differ from its photo, when it knows.
fn changed(warper: &Warper) -> Option<Option<crate::gif::Rect>> {
    match warper.inner.dirty() {
        crate::WarpDirty::Unknown => None,
        crate::WarpDirty::Clean => Some(None),
        crate::WarpDirty::Within(x0, y0, x1, y1) => Some(Some((x0 as usize, y0 as usize, x1 as usize, y1 as usize))),
    }
}

/// GIF frame delay (centiseconds, at least 2) for a frame rate.
#[wasm_bindgen(js_name = gifDelay)]
pub fn gif_delay(fps: f64) -> u16 {
    crate::gif::delay_cs(fps)
}
