//! Reading one field of a recipe's JSON, checked: its kind, its range, and the JSON path
//! a refusal names (`keyframes[2].positions[5]`); and writing an easing back.

use crate::anchors;
use crate::error::{CoreError, Result};
use crate::timeline::Easing;
use glam::DVec2;
use serde_json::{json, Map, Value};

pub(super) fn bad(field: impl Into<String>, message: impl Into<String>) -> CoreError {
    CoreError::BadRecipe { field: field.into(), message: message.into() }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

pub(super) fn object<'a>(v: &'a Value, path: &str, allowed: &[&str]) -> Result<&'a Map<String, Value>> {
    let o = v.as_object().ok_or_else(|| bad(path, format!("must be an object, got {}", kind(v))))?;
    if let Some(k) = o.keys().find(|k| !allowed.contains(&k.as_str())) {
        let at = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
        return Err(bad(at, format!("is not a known field (expected one of: {})", allowed.join(", "))));
    }
    Ok(o)
}

pub(super) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

pub(super) fn number(v: &Value, path: &str, lo: f64, hi: f64) -> Result<f64> {
    let x = v.as_f64().ok_or_else(|| bad(path, format!("must be a number, got {}", kind(v))))?;
    if !(lo..=hi).contains(&x) {
        return Err(bad(path, format!("{x} is outside [{lo}, {hi}]")));
    }
    Ok(x)
}

pub(super) fn integer(v: &Value, path: &str, lo: u64, hi: u64) -> Result<u64> {
    let x = v.as_u64().ok_or_else(|| bad(path, format!("must be a non-negative integer, got {v}")))?;
    if !(lo..=hi).contains(&x) {
        return Err(bad(path, format!("{x} is outside [{lo}, {hi}]")));
    }
    Ok(x)
}

pub(super) fn string(v: &Value, path: &str) -> Result<String> {
    v.as_str().map(str::to_string).ok_or_else(|| bad(path, format!("must be a string, got {}", kind(v))))
}

pub(super) fn point(v: &Value, path: &str, w: u32, h: u32) -> Result<DVec2> {
    let a = v.as_array().filter(|a| a.len() == 2).ok_or_else(|| bad(path, "must be an [x, y] pair"))?;
    let m = anchors::margin(w, h);
    let x = number(&a[0], &format!("{path}[0]"), -m, w as f64 - 1.0 + m)?;
    let y = number(&a[1], &format!("{path}[1]"), -m, h as f64 - 1.0 + m)?;
    Ok(DVec2::new(x, y))
}

pub(super) fn easing(v: &Value, path: &str) -> Result<Easing> {
    if let Some(name) = v.as_str() {
        return Easing::from_name(name).ok_or_else(|| {
            bad(path, format!("unknown easing \"{name}\" (expected linear, ease-in, ease-out, ease-in-out or {{\"cubicBezier\": [x1, y1, x2, y2]}})"))
        });
    }
    let o = object(v, path, &["cubicBezier"])?;
    let p = join(path, "cubicBezier");
    let a = o.get("cubicBezier").and_then(Value::as_array).filter(|a| a.len() == 4).ok_or_else(|| bad(&p, "must be [x1, y1, x2, y2]"))?;
    let x1 = number(&a[0], &format!("{p}[0]"), 0.0, 1.0)?;
    let y1 = number(&a[1], &format!("{p}[1]"), -2.0, 3.0)?;
    let x2 = number(&a[2], &format!("{p}[2]"), 0.0, 1.0)?;
    let y2 = number(&a[3], &format!("{p}[3]"), -2.0, 3.0)?;
    Ok(Easing::CubicBezier(x1, y1, x2, y2))
}

pub(super) fn easing_value(e: Easing) -> Value {
    match e {
        e if e.name().is_some() => json!(e.name()),
        Easing::CubicBezier(a, b, c, d) => json!({ "cubicBezier": [a, b, c, d] }),
        Easing::Linear => json!("linear"),
    }
}
