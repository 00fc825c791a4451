//! The recipe (about 420 lines, on purpose: `from_value` reads and checks every section of
//! the format and `to_value` writes it back, beside each other so the reader and the writer
//! cannot drift apart; the one recipe → warper mapping is `configure.rs`, reading one field
//! `fields.rs`, the recipe at another photo size `resize.rs`, the tests `tests.rs`): a versioned JSON document describing one animation (photo size, anchors,
//! keyframes, method, timing, and a second photo to morph into). The app, the CLI and the widget all read and write it
//! through this module; its JSON Schema is `public/schema/recipe.v1.json`, and the tests
//! check that the two agree.
//!
//! Validation is all-or-nothing and names the bad field by its JSON path
//! (`keyframes[2].positions[5]`). Unknown fields are refused, so a typo is not silently
//! ignored. Coordinates are pixels of `image.width × image.height`.

use crate::anchors::{self, Pinning, MAX_ANCHORS};
use crate::error::Result;
use crate::nudge;
use crate::timeline::{frame_times, Easing, Keyframe, LoopMode, Timeline};
use crate::method::Method;
use crate::morph::{Align, MorphSpec};
use crate::resample::Filter;
use glam::DVec2;
use serde_json::{json, Value};

mod configure;
mod fields;
mod resize;
use fields::{bad, easing, easing_value, integer, join, number, object, point, string};

pub const FORMAT: &str = "facewarp-recipe";
pub const VERSION: u64 = 1;
/// Recipes larger than this are refused before parsing.
pub const MAX_RECIPE_BYTES: usize = 10 * 1024 * 1024;
pub const MAX_KEYFRAMES: usize = 1000;
pub const MAX_FRAMES: u32 = 1000;
/// GIF delays are in centiseconds and browsers slow anything under 2 cs, hence 50 fps.
pub const MAX_FPS: f64 = 50.0;
pub const MAX_SECONDS: f64 = 600.0;
pub const DEFAULT_FPS: f64 = 25.0;
pub const DEFAULT_DURATION: f64 = 1.0;

#[derive(Clone, Debug, PartialEq)]
pub struct RecipeAnchor {
    pub pos: DVec2,
    pub sigma: Option<f64>,
    pub label: Option<String>,
    /// Index of the mirror partner (symmetric editing), if paired.
    pub mirror: Option<usize>,
    /// The iBUG 300-W landmark (0–67) "Find face" placed this anchor on, if any; the
    /// expression presets move anchors by it.
    pub landmark: Option<u8>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Recipe {
    pub name: Option<String>,
    pub image_src: Option<String>,
    pub width: u32,
    pub height: u32,
    pub method: Method,
    pub pinning: Pinning,
    pub sigma: Option<f64>,
    pub smoothing: f64,
    /// How the frames are resampled (bicubic unless the recipe says otherwise).
    pub filter: Filter,
    pub anchors: Vec<RecipeAnchor>,
    pub keyframe_names: Vec<Option<String>>,
    pub timeline: Timeline,
    pub fps: f64,
    pub frames: Option<u32>,
    pub loop_mode: LoopMode,
    pub loop_count: u32,
    /// A second photo to morph into (`morph.rs`), if any.
    pub morph: Option<MorphSpec>,
    /// How much larger or smaller this photo is than the one the recipe was made on (1 as
    /// parsed; `scaled_to` multiplies it). Not written out. Below 1, anchors the smaller
    /// photo brought together are nudged apart (`nudge::keep_apart`).
    pub scaled_by: f64,
}

/// The `morph` section: the second photo's size, its anchors (one per anchor, in its own
/// pixels), how it is aligned, and the two curves.
fn morph_spec(v: &Value, count: usize) -> Result<MorphSpec> {
    let o = object(v, "morph", &["image", "anchors", "align", "easing", "dissolve"])?;
    let img = object(o.get("image").ok_or_else(|| bad("morph.image", "is required (the second photo's width and height)"))?, "morph.image", &["src", "width", "height"])?;
    let image_src = img.get("src").map(|v| string(v, "morph.image.src")).transpose()?;
    let side = |k: &str| {
        let p = format!("morph.image.{k}");
        integer(img.get(k).ok_or_else(|| bad(&p, "is required"))?, &p, 1, crate::image::MAX_SIDE as u64).map(|v| v as u32)
    };
    let (width, height) = (side("width")?, side("height")?);
    let list = o.get("anchors").ok_or_else(|| bad("morph.anchors", "is required (one [x, y] per anchor, on the second photo)"))?;
    let list = list.as_array().ok_or_else(|| bad("morph.anchors", "must be an array of [x, y] pairs"))?;
    if list.len() != count {
        return Err(bad(
            "morph.anchors",
            format!("has {} positions but the first photo has {count} anchors: the second photo needs the same anchors, in the same order", list.len()),
        ));
    }
    let anchors = list.iter().enumerate().map(|(i, q)| point(q, &format!("morph.anchors[{i}]"), width, height)).collect::<Result<Vec<_>>>()?;
    if let Some((a, b, d)) = anchors::closest_pair_below(&anchors, anchors::MIN_ANCHOR_SPACING) {
        return Err(bad(format!("morph.anchors[{b}]"), format!("is {d:.3} px from morph.anchors[{a}]; anchors must be at least 0.5 px apart")));
    }
    let align = match o.get("align") {
        None => Align::Scale,
        Some(a) => {
            let name = string(a, "morph.align")?;
            Align::from_name(&name).ok_or_else(|| bad("morph.align", format!("unknown alignment \"{name}\" (expected scale or face)")))?
        }
    };
    let shape = o.get("easing").map(|e| easing(e, "morph.easing")).transpose()?.unwrap_or(Easing::Linear);
    let dissolve = o.get("dissolve").map(|e| easing(e, "morph.dissolve")).transpose()?.unwrap_or(Easing::Linear);
    Ok(MorphSpec { image_src, width, height, anchors, align, easing: shape, dissolve })
}

impl Recipe {
    pub fn parse(text: &str) -> Result<Recipe> {
        // A byte-order mark (Windows editors write one) is not part of the JSON.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.len() > MAX_RECIPE_BYTES {
            return Err(bad("", format!("the recipe is {} bytes; the limit is {MAX_RECIPE_BYTES}", text.len())));
        }
        let v: Value = serde_json::from_str(text)
            .map_err(|e| bad("", format!("not valid JSON (line {}, column {}): {e}", e.line(), e.column())))?;
        Recipe::from_value(&v)
    }

    pub fn from_value(v: &Value) -> Result<Recipe> {
        let top = object(
            v,
            "",
            &["$schema", "format", "version", "name", "image", "method", "pinning", "sigma", "smoothing", "filter", "anchors", "keyframes", "animation", "morph"],
        )?;
        let req = |k: &str| top.get(k).ok_or_else(|| bad(k, "is required"));
        if req("format")?.as_str() != Some(FORMAT) {
            return Err(bad("format", format!("must be \"{FORMAT}\"")));
        }
        let version = req("version")?;
        if version.as_u64() != Some(VERSION) {
            return Err(bad("version", format!("{version} is not supported (this build reads version {VERSION})")));
        }
        let name = top.get("name").map(|v| string(v, "name")).transpose()?;

        let img = object(req("image")?, "image", &["src", "width", "height"])?;
        let image_src = img.get("src").map(|v| string(v, "image.src")).transpose()?;
        let width = integer(img.get("width").ok_or_else(|| bad("image.width", "is required"))?, "image.width", 1, crate::image::MAX_SIDE as u64)? as u32;
        let height = integer(img.get("height").ok_or_else(|| bad("image.height", "is required"))?, "image.height", 1, crate::image::MAX_SIDE as u64)? as u32;

        let method = match top.get("method") {
            None => Method::Piecewise,
            Some(m) => Method::from_name(&string(m, "method")?).map_err(|e| bad("method", e.to_string()))?,
        };
        let mut pinning = Pinning::default();
        if let Some(p) = top.get("pinning") {
            let o = object(p, "pinning", &["corners", "border"])?;
            if let Some(c) = o.get("corners") {
                pinning.corners = c.as_bool().ok_or_else(|| bad("pinning.corners", "must be true or false"))?;
            }
            if let Some(b) = o.get("border") {
                pinning.border = integer(b, "pinning.border", 0, 64)? as u32;
            }
        }
        let smax = anchors::max_sigma(width, height);
        let sigma = top.get("sigma").map(|s| number(s, "sigma", anchors::MIN_SIGMA, smax)).transpose()?;
        let smoothing = top.get("smoothing").map(|s| number(s, "smoothing", 0.0, 1000.0)).transpose()?.unwrap_or(0.0);
        let filter = match top.get("filter") {
            None => Filter::default(),
            Some(f) => {
                let s = string(f, "filter")?;
                Filter::parse(&s).ok_or_else(|| bad("filter", format!("\"{s}\" is not one of {}", Filter::ALL.map(|f| format!("\"{}\"", f.name())).join(", "))))?
            }
        };

        let list = req("anchors")?.as_array().ok_or_else(|| bad("anchors", "must be an array"))?;
        if list.len() > MAX_ANCHORS {
            return Err(bad("anchors", format!("has {} anchors; the limit is {MAX_ANCHORS}", list.len())));
        }
        let m = anchors::margin(width, height);
        let mut anchor_list = Vec::with_capacity(list.len());
        for (i, a) in list.iter().enumerate() {
            let p = format!("anchors[{i}]");
            let o = object(a, &p, &["x", "y", "sigma", "label", "mirror", "landmark"])?;
            let x = number(o.get("x").ok_or_else(|| bad(join(&p, "x"), "is required"))?, &join(&p, "x"), -m, width as f64 - 1.0 + m)?;
            let y = number(o.get("y").ok_or_else(|| bad(join(&p, "y"), "is required"))?, &join(&p, "y"), -m, height as f64 - 1.0 + m)?;
            let sigma = o.get("sigma").map(|s| number(s, &join(&p, "sigma"), anchors::MIN_SIGMA, smax)).transpose()?;
            let label = o.get("label").map(|s| string(s, &join(&p, "label"))).transpose()?;
            let mirror = o.get("mirror").map(|m| integer(m, &join(&p, "mirror"), 0, list.len().saturating_sub(1) as u64)).transpose()?;
            if mirror == Some(i as u64) {
                return Err(bad(join(&p, "mirror"), "an anchor cannot be its own mirror partner"));
            }
            let landmark = o.get("landmark").map(|m| integer(m, &join(&p, "landmark"), 0, 67)).transpose()?;
            anchor_list.push(RecipeAnchor {
                pos: DVec2::new(x, y),
                sigma,
                label,
                mirror: mirror.map(|m| m as usize),
                landmark: landmark.map(|m| m as u8),
            });
        }
        let src: Vec<DVec2> = anchor_list.iter().map(|a| a.pos).collect();
        if let Some((a, b, d)) = anchors::closest_pair_below(&src, anchors::MIN_ANCHOR_SPACING) {
            return Err(bad(format!("anchors[{b}]"), format!("is {d:.3} px from anchors[{a}]; anchors must be at least 0.5 px apart")));
        }
        // The RBF solve is dense: its limit counts the pins too. A recipe that names rbf with
        // more is refused here, not at its first frame.
        if matches!(method, Method::Rbf(_)) {
            let total = src.len() + anchors::pins(width, height, pinning, &src).len();
            if total > anchors::MAX_RBF_ANCHORS {
                return Err(bad(
                    "anchors",
                    format!("{total} anchors with the pins is more than {} supports ({}); use piecewise, or fewer anchors", method.name(), anchors::MAX_RBF_ANCHORS),
                ));
            }
        }

        let kl = req("keyframes")?.as_array().ok_or_else(|| bad("keyframes", "must be an array"))?;
        if kl.is_empty() || kl.len() > MAX_KEYFRAMES {
            return Err(bad("keyframes", format!("must have 1 to {MAX_KEYFRAMES} keyframes, has {}", kl.len())));
        }
        let mut keyframes = Vec::with_capacity(kl.len());
        let mut keyframe_names = Vec::with_capacity(kl.len());
        for (k, kv) in kl.iter().enumerate() {
            let p = format!("keyframes[{k}]");
            let o = object(kv, &p, &["name", "positions", "duration", "easing", "hold"])?;
            keyframe_names.push(o.get("name").map(|s| string(s, &join(&p, "name"))).transpose()?);
            let positions = match o.get("positions") {
                None => src.clone(),
                Some(pv) => {
                    let pp = join(&p, "positions");
                    let arr = pv.as_array().ok_or_else(|| bad(&pp, "must be an array of [x, y] pairs"))?;
                    if arr.len() != src.len() {
                        return Err(bad(&pp, format!("has {} positions, expected {} (one per anchor)", arr.len(), src.len())));
                    }
                    arr.iter().enumerate().map(|(i, q)| point(q, &format!("{pp}[{i}]"), width, height)).collect::<Result<Vec<_>>>()?
                }
            };
            let duration = o.get("duration").map(|d| number(d, &join(&p, "duration"), 0.0, MAX_SECONDS)).transpose()?.unwrap_or(DEFAULT_DURATION);
            let hold = o.get("hold").map(|d| number(d, &join(&p, "hold"), 0.0, MAX_SECONDS)).transpose()?.unwrap_or(0.0);
            let easing = o.get("easing").map(|e| easing(e, &join(&p, "easing"))).transpose()?.unwrap_or(Easing::Linear);
            keyframes.push(Keyframe { positions, duration, easing, hold });
        }
        let timeline = Timeline::new(keyframes)?;
        if timeline.duration() > MAX_SECONDS {
            return Err(bad("keyframes", format!("the animation lasts {:.1} s; the limit is {MAX_SECONDS} s", timeline.duration())));
        }

        let (mut fps, mut frames, mut loop_mode, mut loop_count) = (DEFAULT_FPS, None, LoopMode::Loop, 0);
        if let Some(a) = top.get("animation") {
            let o = object(a, "animation", &["fps", "frames", "loop", "loopCount"])?;
            if let Some(f) = o.get("fps") {
                fps = number(f, "animation.fps", 0.1, MAX_FPS)?;
            }
            if let Some(f) = o.get("frames") {
                frames = Some(integer(f, "animation.frames", 1, MAX_FRAMES as u64)? as u32);
            }
            if let Some(l) = o.get("loop") {
                let name = string(l, "animation.loop")?;
                loop_mode = LoopMode::from_name(&name)
                    .ok_or_else(|| bad("animation.loop", format!("unknown loop mode \"{name}\" (expected once, loop or ping-pong)")))?;
            }
            if let Some(c) = o.get("loopCount") {
                loop_count = integer(c, "animation.loopCount", 0, 65535)? as u32;
            }
        }
        let morph = top.get("morph").map(|m| morph_spec(m, anchor_list.len())).transpose()?;
        let r = Recipe {
            name,
            image_src,
            width,
            height,
            method,
            pinning,
            sigma,
            smoothing,
            filter,
            anchors: anchor_list,
            keyframe_names,
            timeline,
            fps,
            frames,
            loop_mode,
            loop_count,
            morph,
            scaled_by: 1.0,
        };
        if frames.is_none() && r.frame_count() > MAX_FRAMES {
            return Err(bad("animation.fps", format!("{fps} fps over {:.1} s gives more than {MAX_FRAMES} frames", r.timeline.duration())));
        }
        Ok(r)
    }

    pub fn sources(&self) -> Vec<DVec2> {
        self.anchors.iter().map(|a| a.pos).collect()
    }

    pub fn sigmas(&self) -> Vec<Option<f64>> {
        self.anchors.iter().map(|a| a.sigma).collect()
    }

    /// Frames spanning t = 0…1: `animation.frames` if given, else duration × fps + 1.
    pub fn frame_count(&self) -> u32 {
        self.frames.unwrap_or_else(|| {
            let d = self.timeline.duration();
            if d <= 0.0 {
                1
            } else {
                ((d * self.fps).round() as u32 + 1).max(2)
            }
        })
    }

    pub fn frame_times(&self) -> Vec<f64> {
        frame_times(self.frame_count())
    }

    /// The anchors' destinations at normalised time `t` ∈ [0, 1] (the timeline's, with any
    /// two a smaller photo brought together nudged apart, as in `scaled_to`: two keyframes
    /// kept apart can still pass closer in between).
    pub fn positions_at(&self, t: f64) -> Vec<DVec2> {
        let mut p = self.timeline.positions_at(t);
        if self.scaled_by < 1.0 {
            let pins = anchors::pins(self.width, self.height, self.pinning, &self.sources());
            nudge::keep_apart(&mut p, &pins, self.scaled_by, self.width, self.height);
        }
        p
    }

    pub fn to_value(&self) -> Value {
        let round = |v: f64| (v * 1000.0).round() / 1000.0;
        let anchors: Vec<Value> = self
            .anchors
            .iter()
            .map(|a| {
                let mut o = json!({ "x": round(a.pos.x), "y": round(a.pos.y) });
                if let Some(s) = a.sigma {
                    o["sigma"] = json!(round(s));
                }
                if let Some(l) = &a.label {
                    o["label"] = json!(l);
                }
                if let Some(m) = a.mirror {
                    o["mirror"] = json!(m);
                }
                if let Some(l) = a.landmark {
                    o["landmark"] = json!(l);
                }
                o
            })
            .collect();
        let keyframes: Vec<Value> = self
            .timeline
            .keyframes
            .iter()
            .zip(&self.keyframe_names)
            .map(|(k, name)| {
                let mut o = json!({
                    "positions": k.positions.iter().map(|p| json!([round(p.x), round(p.y)])).collect::<Vec<_>>(),
                    "duration": k.duration,
                    "hold": k.hold,
                });
                o["easing"] = easing_value(k.easing);
                if let Some(n) = name {
                    o["name"] = json!(n);
                }
                o
            })
            .collect();
        let mut image = json!({ "width": self.width, "height": self.height });
        if let Some(src) = &self.image_src {
            image["src"] = json!(src);
        }
        let mut v = json!({
            "format": FORMAT,
            "version": VERSION,
            "image": image,
            "method": self.method.name(),
            "pinning": { "corners": self.pinning.corners, "border": self.pinning.border },
            "smoothing": self.smoothing,
            "filter": self.filter.name(),
            "anchors": anchors,
            "keyframes": keyframes,
            "animation": { "fps": self.fps, "loop": self.loop_mode.name(), "loopCount": self.loop_count },
        });
        if let Some(n) = &self.name {
            v["name"] = json!(n);
        }
        if let Some(s) = self.sigma {
            v["sigma"] = json!(s);
        }
        if let Some(f) = self.frames {
            v["animation"]["frames"] = json!(f);
        }
        if let Some(m) = &self.morph {
            let mut image = json!({ "width": m.width, "height": m.height });
            if let Some(src) = &m.image_src {
                image["src"] = json!(src);
            }
            v["morph"] = json!({
                "image": image,
                "anchors": m.anchors.iter().map(|p| json!([round(p.x), round(p.y)])).collect::<Vec<_>>(),
                "align": m.align.name(),
                "easing": easing_value(m.easing),
                "dissolve": easing_value(m.dissolve),
            });
        }
        v
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_value()).expect("a JSON value always serialises")
    }
}

#[cfg(test)]
pub(crate) mod tests;
