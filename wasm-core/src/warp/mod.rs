//! `Warper`: one photo, one anchor set, any method: its settings and their checks, the
//! derived state (pins, sigmas, mesh) and the one render that dispatches to every method
//! (each method's drawing is a file of its own; an RBF frame's bands and fold repair are
//! `rbf.rs`); what it knows of its last frame is `dirty.rs`, its probes for the benchmark and
//! the tests `probes.rs`. It holds the output
//! buffer, so a piecewise frame allocates nothing new once the buffers exist (RBF and smooth
//! frames allocate their rows and support box per frame).

use crate::anchors::{self, Pinning, MAX_ANCHORS, MAX_RBF_ANCHORS};
use crate::error::{CoreError, Result};
use crate::method::Method;
use crate::global::GlobalMap;
use crate::image::{union_box, RgbaImage};
use crate::mesh::Mesh;
use crate::piecewise::Piecewise;
use crate::resample::Filter;
use crate::rbf::RbfField;
use glam::DVec2;

mod dirty;
mod probes;
mod rbf;
pub use dirty::Dirty;
use dirty::{after, restore_photo, restore_photo_in};

/// What a render found besides the pixels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Piecewise: indices (into `Warper::triangles`) of destination triangles that fold over.
    pub folded_triangles: Vec<u32>,
    /// RBF and global: pixels where the backward map's Jacobian determinant is ≤ 0.
    pub fold_pixels: u32,
    /// RBF: estimated condition number of the solved system (1 otherwise).
    pub condition: f64,
    /// True when the destination equalled the source and the photo was copied unchanged.
    pub identity: bool,
    /// rbf-paper: what its affine part was fitted to (empty otherwise).
    pub affine_from: String,
    /// RBF: triangles of the piecewise mesh drawn by the piecewise map where the RBF map
    /// folded (see `Warper::patch_rbf_folds`).
    pub piecewise_triangles: u32,
    /// A morph: folds in the second photo's warp (triangles for piecewise, pixels otherwise).
    pub second_photo_folds: u32,
    /// A band was set (`Warper::set_rows`) and the render drew every row all the same (an
    /// RBF frame that folds in the band: its repair needs the whole frame's fold pixels).
    pub drew_whole: bool,
}

pub struct Warper {
    image: RgbaImage,
    method: Method,
    pinning: Pinning,
    smoothing: f64,
    filter: Filter,
    sigma_all: Option<f64>,
    user_src: Vec<DVec2>,
    user_sigma: Vec<Option<f64>>,
    // Derived from the above by `prepare`.
    src: Vec<DVec2>,
    sigma: Vec<f64>,
    mesh: Option<Mesh>,
    out: Vec<u8>,
    map: Vec<f64>,
    fold_mask: Vec<u8>,
    /// Whether `fold_mask` holds any marks (so the next render must clear it).
    fold_marks: bool,
    /// The inner lips' anchors, when the mouth's inside is redrawn as it opens (`mouth.rs`).
    mouth: Option<crate::mouth::Mouth>,
    /// The band of rows a render draws (`set_rows`); None: the whole frame.
    rows: Option<(u32, u32)>,
    /// Where `out` may differ from the photo (see `Dirty`).
    dirty: Dirty,
    /// Where the next RBF fit's condition estimate starts: where the last one ended.
    condition_start: std::cell::RefCell<crate::linalg::ConditionStart>,
}

impl Warper {
    pub fn new(image: RgbaImage) -> Warper {
        let n = image.data().len();
        let mut w = Warper {
            out: image.data().to_vec(),
            fold_mask: vec![0; n / 4],
            fold_marks: false,
            mouth: None,
            rows: None,
            dirty: Dirty::Clean,
            condition_start: Default::default(),
            image,
            method: Method::Piecewise,
            pinning: Pinning::default(),
            smoothing: 0.0,
            filter: Filter::default(),
            sigma_all: None,
            user_src: vec![],
            user_sigma: vec![],
            src: vec![],
            sigma: vec![],
            mesh: None,
            map: vec![],
        };
        w.prepare();
        w
    }

    pub fn image(&self) -> &RgbaImage {
        &self.image
    }
    pub fn method(&self) -> Method {
        self.method
    }
    pub fn output(&self) -> &[u8] {
        &self.out
    }
    /// Where the last frame may differ from the photo.
    pub fn dirty(&self) -> Dirty {
        self.dirty
    }

    /// Put the photo back where the last frame may differ from it.
    fn restore_photo(&mut self) {
        restore_photo(self.dirty, &self.image, &mut self.out);
        self.dirty = Dirty::Clean;
    }
    /// 1 where the last render folded over (RBF/global: per pixel), else 0.
    pub fn fold_mask(&self) -> &[u8] {
        &self.fold_mask
    }
    /// Source positions used for the warp: user anchors first, then pins.
    pub fn all_sources(&self) -> &[DVec2] {
        &self.src
    }
    pub fn user_count(&self) -> usize {
        self.user_src.len()
    }
    /// Effective sigma per anchor (user anchors, then pins).
    pub fn sigmas(&self) -> &[f64] {
        &self.sigma
    }
    /// The Delaunay triangles of the source anchors (indices into `all_sources`).
    pub fn triangles(&mut self) -> Result<&[[u32; 3]]> {
        self.ensure_mesh()?;
        Ok(self.mesh.as_ref().map(|m| m.triangles.as_slice()).unwrap_or(&[]))
    }

    pub fn set_method(&mut self, method: Method) {
        self.method = method;
    }

    /// How source positions between pixels become colours (bicubic by default).
    /// The inner lips' anchors (user anchor indices), or none: a mouth that opens wider
    /// than it was gets its teeth at their size and a dark gap (local methods).
    pub fn set_mouth(&mut self, mouth: Option<crate::mouth::Mouth>) {
        self.mouth = mouth;
    }

    pub fn set_filter(&mut self, filter: Filter) {
        self.filter = filter;
    }
    pub fn filter(&self) -> Filter {
        self.filter
    }

    pub fn set_pinning(&mut self, pinning: Pinning) {
        self.pinning = pinning;
        self.prepare();
    }

    /// Ridge term λ added to the RBF system's diagonal: 0 interpolates exactly.
    pub fn set_smoothing(&mut self, lambda: f64) -> Result<()> {
        if !lambda.is_finite() || !(0.0..=1e3).contains(&lambda) {
            return Err(CoreError::BadParameter(format!("smoothing {lambda} is outside [0, 1000]")));
        }
        self.smoothing = lambda;
        Ok(())
    }

    /// One sigma for every anchor without its own (None: the spacing-based default).
    pub fn set_sigma_all(&mut self, sigma: Option<f64>) -> Result<()> {
        if let Some(s) = sigma {
            anchors::check_sigma(0, s, self.image.width, self.image.height)
                .map_err(|_| CoreError::BadParameter(format!("sigma {s} is outside [{}, {}] px", anchors::MIN_SIGMA, anchors::max_sigma(self.image.width, self.image.height))))?;
        }
        self.sigma_all = sigma;
        self.prepare();
        Ok(())
    }

    /// Replace the anchors (source positions and optional per-anchor sigma). Validated as a
    /// whole: on error nothing changes.
    pub fn set_anchors(&mut self, src: &[DVec2], sigma: &[Option<f64>]) -> Result<()> {
        let (w, h) = (self.image.width, self.image.height);
        if src.len() > MAX_ANCHORS {
            return Err(CoreError::TooManyAnchors { count: src.len(), max: MAX_ANCHORS, method: "facewarp" });
        }
        if !sigma.is_empty() && sigma.len() != src.len() {
            return Err(CoreError::BadParameter(format!(
                "got {} sigmas for {} anchors (give one per anchor, or none)",
                sigma.len(),
                src.len()
            )));
        }
        anchors::check_points(src, w, h, "source")?;
        anchors::check_spacing(src, "source")?;
        for (i, s) in sigma.iter().enumerate() {
            if let Some(s) = s {
                anchors::check_sigma(i, *s, w, h)?;
            }
        }
        self.user_src = src.to_vec();
        self.user_sigma = if sigma.is_empty() { vec![None; src.len()] } else { sigma.to_vec() };
        self.prepare();
        Ok(())
    }

    fn prepare(&mut self) {
        let (w, h) = (self.image.width, self.image.height);
        let pins = anchors::pins(w, h, self.pinning, &self.user_src);
        self.src = self.user_src.iter().copied().chain(pins).collect();
        let defaults = anchors::default_sigmas(&self.src, w, h);
        self.sigma = (0..self.src.len())
            .map(|i| self.user_sigma.get(i).copied().flatten().or(self.sigma_all).unwrap_or(defaults[i]))
            .collect();
        self.mesh = None;
    }

    /// Destinations for the user anchors followed by the pins (which stay where they are).
    fn with_pins(&self, dst: &[DVec2]) -> Vec<DVec2> {
        dst.iter().copied().chain(self.src[self.user_src.len()..].iter().copied()).collect()
    }

    fn ensure_mesh(&mut self) -> Result<()> {
        if self.mesh.is_none() {
            self.mesh = Some(Mesh::delaunay(&self.src)?);
        }
        Ok(())
    }

    /// The RBF field of one frame (`all_dst`: every anchor's destination, pins included),
    /// with the still anchors' sigmas narrowed (`still_sigmas`).
    fn fit_frame(&self, form: crate::rbf::Form, all_dst: &[DVec2]) -> Result<RbfField> {
        let sigmas = crate::rbf_render::still_sigmas(&self.src, all_dst, &self.sigma);
        RbfField::fit_from(form, &self.src, all_dst, &sigmas, self.smoothing, &mut self.condition_start.borrow_mut())
    }

    /// The RBF system's condition number at the neutral pose (every anchor where it is):
    /// how well the sigmas suit the spacing, before any pose.
    pub fn neutral_condition(&self) -> Result<f64> {
        Ok(RbfField::fit(crate::rbf::Form::Displacement, &self.src, &self.src, &self.sigma, self.smoothing)?.condition)
    }

    /// Render only the rows `lo..hi` from now on (a band of the frame: one worker's share of
    /// it); the rest of the output is left as it was. The piecewise and smooth methods draw
    /// just the band; the others, and the mouth's inside, draw everything (`draws_bands`).
    pub fn set_rows(&mut self, lo: u32, hi: u32) -> Result<()> {
        let h = self.image.height;
        if !(lo < hi && hi <= h) {
            return Err(CoreError::BadParameter(format!("a band of rows needs 0 ≤ first < end ≤ {h}, got {lo}..{hi}")));
        }
        self.rows = if (lo, hi) == (0, h) { None } else { Some((lo, hi)) };
        Ok(())
    }

    /// Whether `set_rows` narrows what a render draws (`Method::draws_bands`).
    pub fn draws_bands(&self) -> bool {
        self.method.draws_bands()
    }

    /// The rows `render` draws (all of them unless `set_rows` said otherwise).
    pub fn rows(&self) -> (u32, u32) {
        self.rows.unwrap_or((0, self.image.height))
    }

    /// Render one frame with the user anchors at `dst` (pins stay put).
    pub fn render(&mut self, dst: &[DVec2]) -> Result<Report> {
        let (w, h) = (self.image.width, self.image.height);
        let rows = self.rows();
        let n_user = self.user_src.len();
        if dst.len() != n_user {
            return Err(CoreError::AnchorCountMismatch { expected: n_user, got: dst.len() });
        }
        anchors::check_points(dst, w, h, "destination")?;
        let all_dst = self.with_pins(dst);
        let n = all_dst.len();
        let method = self.method;
        if self.fold_marks {
            self.fold_mask.fill(0);
            self.fold_marks = false;
        }
        if n_user == 0 {
            // No anchors: nothing moves, whatever the method needs otherwise.
            self.restore_photo();
            return Ok(Report { condition: 1.0, identity: true, ..Default::default() });
        }
        // Method requirements are checked even for the identity, so errors do not depend on the pose.
        let (min, counts_pins) = method.min_anchors();
        let counted = if counts_pins { n } else { n_user };
        if counted < min {
            return Err(CoreError::TooFewAnchors { count: counted, min, method: method.name() });
        }
        if matches!(method, Method::Rbf(_)) && n > MAX_RBF_ANCHORS {
            return Err(CoreError::TooManyAnchors { count: n, max: MAX_RBF_ANCHORS, method: method.name() });
        }
        if matches!(method, Method::Rbf(_)) {
            // The RBF map is centred on destinations: two anchors there cannot map to two places.
            anchors::check_spacing(&all_dst, "destination")?;
        }
        if matches!(method, Method::Piecewise | Method::Smooth) {
            self.ensure_mesh()?;
            if self.mesh.as_ref().is_some_and(|m| m.triangles.is_empty()) {
                return Err(CoreError::SingularSystem("the anchors are collinear: no triangle can be formed".into()));
            }
        }
        if all_dst == self.src {
            self.restore_photo();
            return Ok(Report { condition: 1.0, identity: true, ..Default::default() });
        }
        let mut report = Report { condition: 1.0, ..Default::default() };
        // Where this frame may differ from the photo, when known (a whole piecewise frame).
        let mut changed: Option<Option<(u32, u32, u32, u32)>> = None;
        match method {
            Method::Piecewise => {
                let Some(mesh) = self.mesh.as_ref() else { return Err(CoreError::SingularSystem("no mesh".into())) };
                let pw = Piecewise::new(mesh, &self.src, &all_dst, w, h).in_rows(rows.0, rows.1);
                // The frame (or a band of its rows) over the last one: the photo back where the
                // last frame changed it, then the moving triangles (the same frame as
                // `render`). Whichever copies less of the photo: its still triangles (when the
                // triangles cover the frame), or where the last frame changed it. Either way
                // the frame is the photo outside the moving triangles. (A band that copied the
                // photo's still triangles, and so said nothing of where it changed, left the
                // next frame a copy of the whole photo.)
                let restore = match self.dirty {
                    Dirty::Clean => 0.0,
                    Dirty::Unknown => w as f64 * h as f64,
                    Dirty::Within(x0, y0, x1, y1) => (x1 - x0 + 1) as f64 * (y1 - y0 + 1) as f64,
                };
                if pw.covers() && pw.still_area() < restore {
                    pw.render(&self.image, &mut self.out, self.filter);
                } else {
                    restore_photo_in(self.dirty, &self.image, &mut self.out, rows);
                    pw.render_over_photo(&self.image, &mut self.out, self.filter);
                }
                // (A band's other rows keep what they held: the last frame's changes too.)
                changed = after(self.dirty, self.rows.is_some(), pw.moving_bounds(w, h));
                report.folded_triangles = pw.folded;
            }
            Method::Smooth => {
                let Some(mesh) = self.mesh.as_ref() else { return Err(CoreError::SingularSystem("no mesh".into())) };
                let sm = crate::smooth::Smooth::new(mesh, &self.src, &all_dst);
                // The frame (or a band of its rows) over the last one, as piecewise.
                restore_photo_in(self.dirty, &self.image, &mut self.out, rows);
                changed = after(self.dirty, self.rows.is_some(), sm.changed_bounds(w, h));
                sm.render(&self.image, &mut self.out, self.filter, rows);
                report.folded_triangles = sm.folded;
            }
            Method::Rbf(form) => changed = self.render_rbf(form, &all_dst, &mut report)?,
            Method::Global(kind) => {
                let g = GlobalMap::fit(kind, &self.src, &all_dst)?;
                g.fill_map(w, h, &mut self.map);
                report.fold_pixels = crate::global::draw_map(&mut self.map, &self.image, &mut self.out, &mut self.fold_mask, self.filter);
                self.fold_marks = report.fold_pixels > 0;
            }
        }
        if let Some(m) = self.mouth.filter(|m| method.is_local() && m.corners.iter().chain(&m.upper).chain(&m.lower).all(|&i| i < n_user)) {
            m.paint(&self.image, &self.user_src, dst, &mut self.out, self.filter);
            changed = changed.map(|c| union_box(c, m.bounds(dst, w, h)));
        }
        self.dirty = match changed {
            None => Dirty::Unknown,
            Some(None) => Dirty::Clean,
            Some(Some((x0, y0, x1, y1))) => Dirty::Within(x0, y0, x1, y1),
        };
        Ok(report)
    }
}
