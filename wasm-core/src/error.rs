//! The one error type of the core. Every variant has a stable `code` that
//! crosses into JavaScript unchanged (see README.md, "Error codes").

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum CoreError {
    /// An image whose buffer does not match its stated size, or a zero or oversized side.
    BadImage(String),
    /// An anchor coordinate (or sigma) that is NaN or infinite.
    AnchorNotFinite { index: usize, what: &'static str },
    /// An anchor outside the image by more than the allowed margin.
    AnchorOutOfBounds { index: usize, x: f64, y: f64, what: &'static str },
    /// Two anchors closer than `MIN_ANCHOR_SPACING`.
    AnchorsTooClose { a: usize, b: usize, distance: f64, what: &'static str },
    /// More anchors than the method supports.
    TooManyAnchors { count: usize, max: usize, method: &'static str },
    /// Fewer anchors than the method needs.
    TooFewAnchors { count: usize, min: usize, method: &'static str },
    /// Source and destination lists of different lengths.
    AnchorCountMismatch { expected: usize, got: usize },
    /// A sigma or smoothing parameter outside its documented range.
    BadParameter(String),
    /// The linear system of a fit has no (stable) solution.
    SingularSystem(String),
    /// A method name that is not one of the known methods.
    UnknownMethod(String),
    /// A recipe that is not valid JSON or fails validation; `field` is a JSON path.
    BadRecipe { field: String, message: String },
    /// A photo of another shape than the one its recipe was made for
    /// (`scale::check_same_shape`): which photo, the sizes, by how much the shapes differ (%).
    AspectMismatch { what: &'static str, recipe: (u32, u32), photo: (u32, u32), percent: f64 },
}

impl CoreError {
    /// Stable, documented error code.
    pub fn code(&self) -> &'static str {
        match self {
            CoreError::BadImage(_) => "BAD_IMAGE",
            CoreError::AnchorNotFinite { .. } => "ANCHOR_NOT_FINITE",
            CoreError::AnchorOutOfBounds { .. } => "ANCHOR_OUT_OF_BOUNDS",
            CoreError::AnchorsTooClose { .. } => "ANCHORS_TOO_CLOSE",
            CoreError::TooManyAnchors { .. } => "TOO_MANY_ANCHORS",
            CoreError::TooFewAnchors { .. } => "TOO_FEW_ANCHORS",
            CoreError::AnchorCountMismatch { .. } => "ANCHOR_COUNT_MISMATCH",
            CoreError::BadParameter(_) => "BAD_PARAMETER",
            CoreError::SingularSystem(_) => "SINGULAR_SYSTEM",
            CoreError::UnknownMethod(_) => "UNKNOWN_METHOD",
            CoreError::BadRecipe { .. } => "BAD_RECIPE",
            CoreError::AspectMismatch { .. } => "ASPECT_MISMATCH",
        }
    }

    /// The JSON path of the offending recipe field, when there is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            CoreError::BadRecipe { field, .. } => Some(field),
            _ => None,
        }
    }
}

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoreError::BadImage(m) => write!(f, "bad image: {m}"),
            CoreError::AnchorNotFinite { index, what } => {
                write!(f, "anchor {index}: {what} is not a finite number")
            }
            CoreError::AnchorOutOfBounds { index, x, y, what } => write!(
                f,
                "anchor {index}: {what} ({x:.2}, {y:.2}) lies outside the image"
            ),
            CoreError::AnchorsTooClose { a, b, distance, what } => write!(
                f,
                "anchors {a} and {b} are {distance:.3} px apart ({what}); they must be at least 0.5 px apart"
            ),
            CoreError::TooManyAnchors { count, max, method } => {
                write!(f, "{count} anchors is more than {method} supports ({max})")
            }
            CoreError::TooFewAnchors { count, min, method } => {
                write!(f, "{method} needs at least {min} anchors, got {count}")
            }
            CoreError::AnchorCountMismatch { expected, got } => write!(
                f,
                "expected {expected} destination positions (one per anchor), got {got}"
            ),
            CoreError::BadParameter(m) => write!(f, "{m}"),
            CoreError::SingularSystem(m) => write!(f, "the warp cannot be solved: {m}"),
            CoreError::UnknownMethod(m) => write!(
                f,
                "unknown method \"{m}\" (expected piecewise, rbf, rbf-paper, perspective, bilinear or polynomial)"
            ),
            CoreError::BadRecipe { field, message } => write!(f, "recipe field `{field}`: {message}"),
            CoreError::AspectMismatch { what, recipe: (rw, rh), photo: (w, h), percent } => write!(
                f,
                "the recipe is for a {rw}×{rh} {what} and this {what} is {w}×{h}: their shapes differ by {percent:.1} %, so its anchors would not sit on the face"
            ),
        }
    }
}

impl std::error::Error for CoreError {}

pub type Result<T> = std::result::Result<T, CoreError>;
