//! Where in a lecture scene a core error is: [`WorldFile::locate`] and the lines it reads.

use cardray::accel::AccelKind;
use cardray::{SceneError, whitted};

use super::{WorldFile, light_kind};
use crate::accel::Choice;
use crate::scene_file::{SceneFileError, size_line};

impl WorldFile {
    /// Turns a core [`SceneError`] (from [`whitted::World::validate`] or [`whitted::Renderer::new`] on
    /// [`Self::data`], with any settings) into a [`SceneFileError`] for this file, pointing
    /// at the object, material, light or key it is about.
    ///
    /// Picture-size, depth, angle and sampling errors get a line only when the value in
    /// the error is the file's own (a value from the command line has no line).
    pub fn locate(&self, error: &SceneError) -> SceneFileError {
        let l = &self.lines;
        let s = &self.settings;
        let (line, message) = match *error {
            SceneError::EmptyPicture { .. } | SceneError::PictureTooLarge { .. } => {
                let own = (s.width, s.height);
                (
                    size_line(error, own, (l.width, l.height)),
                    error.to_string(),
                )
            }
            SceneError::DepthTooLarge { depth, .. } => {
                (l.depth.filter(|_| depth == s.depth), error.to_string())
            }
            SceneError::AngleOfView(angle) => {
                let own = match self.camera {
                    whitted::Camera::Minray { aov_degrees } => aov_degrees,
                    whitted::Camera::LookAt(c) => c.vfov_degrees,
                };
                let key = if matches!(self.camera, whitted::Camera::Minray { .. }) {
                    "aov"
                } else {
                    "fov"
                };
                let line = l.camera.as_ref().and_then(|c| c.key(key));
                (
                    line.filter(|_| own.to_bits() == angle.to_bits()),
                    format!("camera, {key}: {error}"),
                )
            }
            SceneError::Camera(reason) => {
                let key = match self.camera {
                    _ if !reason.contains("aperture") => None,
                    whitted::Camera::LookAt(c)
                        if !(c.aperture >= 0.0 && c.aperture.is_finite()) =>
                    {
                        Some("aperture")
                    }
                    whitted::Camera::LookAt(c)
                        if !(c.focus_distance > 0.0 && c.focus_distance.is_finite()) =>
                    {
                        Some("focus_distance")
                    }
                    _ => None,
                };
                let camera = l.camera.as_ref();
                let line = match key {
                    Some(k) => camera.map(|c| c.field(k)),
                    None => camera.map(|c| c.line),
                };
                let place = key.map_or_else(|| "camera".to_owned(), |k| format!("camera, {k}"));
                (line, format!("{place}: {reason}"))
            }
            SceneError::NonFiniteAmbient => (l.ambient, error.to_string()),
            SceneError::Invalid {
                what,
                index,
                reason,
            } => self.locate_item(what, index, reason),
            SceneError::NoSuchMaterial { object, .. } => {
                let item = l.objects.get(object);
                (
                    item.map(|i| i.field("material")),
                    format!("{}, material: {error}", self.object_place(object)),
                )
            }
            SceneError::Sampling(reason) => {
                let key = match s.sampling {
                    whitted::Sampling::Regular { .. } | whitted::Sampling::Jittered { .. } => {
                        "samples"
                    }
                    whitted::Sampling::Adaptive { threshold, .. }
                        if !(threshold >= 0.0 && threshold.is_finite()) =>
                    {
                        "threshold"
                    }
                    whitted::Sampling::Adaptive { .. } => "max_depth",
                    whitted::Sampling::Centre => "sampling",
                };
                let line = match key {
                    "samples" => l.samples,
                    "threshold" => l.threshold,
                    "max_depth" => l.max_depth,
                    _ => l.sampling,
                };
                (line, format!("render, {key}: {reason}"))
            }
            _ => (None, error.to_string()),
        };
        SceneFileError {
            path: self.path.clone(),
            line,
            message,
        }
    }

    /// An `Invalid { what, index, reason }` error's line and message.
    fn locate_item(&self, what: &str, index: usize, reason: &str) -> (Option<u32>, String) {
        let l = &self.lines;
        let (item, place, key) = match what {
            "object" => {
                let item = l.objects.get(index);
                (
                    item,
                    self.object_place(index),
                    item.and_then(|i| object_key(i, reason)),
                )
            }
            "material" => {
                let key = self
                    .materials
                    .get(index)
                    .and_then(|m| material_key(&m.material));
                (l.materials.get(index), self.material_place(index), key)
            }
            "light" => {
                let item = l.lights.get(index);
                (
                    item,
                    self.light_place(index),
                    item.and_then(|i| light_key(i, reason)),
                )
            }
            "background" => return (l.background, format!("background: {reason}")),
            _ => return (None, format!("{what} {}: {reason}", index + 1)),
        };
        let line = item.map(|i| key.map_or(i.line, |k| i.field(k)));
        let message = match key {
            Some(k) => format!("{place}, {k}: {reason}"),
            None => format!("{place}: {reason}"),
        };
        (line, message)
    }

    /// The line object `index` (0-based) starts on.
    pub fn object_line(&self, index: usize) -> Option<u32> {
        self.lines.objects.get(index).map(|i| i.line)
    }

    fn object_place(&self, index: usize) -> String {
        match self.objects.get(index) {
            Some(o) => format!("object {} ({})", index + 1, o.shape.kind()),
            None => format!("object {}", index + 1),
        }
    }

    fn material_place(&self, index: usize) -> String {
        match self.materials.get(index) {
            Some(m) => format!("material {} (`{}`)", index + 1, m.name),
            None => format!("material {}", index + 1),
        }
    }

    fn light_place(&self, index: usize) -> String {
        match self.lights.get(index) {
            Some(l) => format!("light {} ({})", index + 1, light_kind(l)),
            None => format!("light {}", index + 1),
        }
    }

    /// Checks the world and the file's own settings as [`whitted::Renderer::new`] will; the
    /// parser ends with this.
    pub(super) fn checked(self) -> Result<Self, SceneFileError> {
        let result = self
            .data::<f64>()
            .with_world(Choice::Kind(AccelKind::None), |world, _| {
                whitted::Renderer::new(world, &self.settings).map(|_| ())
            });
        match result {
            Ok(()) => Ok(self),
            Err(e) => Err(self.locate(&e)),
        }
    }
}

/// The key of an object a core reason is about: the first key the file wrote whose words
/// the reason uses (vertex normals before vertices, before anything else).
fn object_key(item: &Item, reason: &str) -> Option<&'static str> {
    const WORDS: [(&str, &[&str]); 11] = [
        ("normals", &["vertex normal"]),
        (
            "vertices",
            &[
                "vert",
                "collinear",
                "degenerate",
                "planar",
                "area",
                "(B - A)",
            ],
        ),
        ("centre", &["centre", "center"]),
        ("radius", &["radius"]),
        ("point", &["point"]),
        ("normal", &["normal"]),
        ("capped", &["cap", "z_min", "z_max", "extent", "height"]),
        ("min", &["min"]),
        ("max", &["max"]),
        ("rule", &["rule", "convex"]),
        ("file", &["mesh", "triangle"]),
    ];
    keyword_key(item, reason, &WORDS)
}

fn light_key(item: &Item, reason: &str) -> Option<&'static str> {
    const WORDS: [(&str, &[&str]); 7] = [
        ("samples", &["samples"]),
        ("colour", &["colour"]),
        ("position", &["position"]),
        ("direction", &["direction"]),
        ("radius", &["radius"]),
        ("centre", &["centre"]),
        ("edge_u", &["edges"]),
    ];
    keyword_key(item, reason, &WORDS)
}

fn keyword_key(
    item: &Item,
    reason: &str,
    words: &[(&'static str, &[&str])],
) -> Option<&'static str> {
    words
        .iter()
        .find(|(key, words)| item.key(key).is_some() && words.iter().any(|w| reason.contains(w)))
        .map(|(key, _)| *key)
}

/// The key of a material that [`whitted::Material::validate`] refuses.
fn material_key(m: &whitted::Material<f64>) -> Option<&'static str> {
    let weights = [
        ("ambient", m.ambient),
        ("diffuse", m.diffuse),
        ("specular", m.specular),
        ("reflection", m.reflection),
        ("transmission", m.transmission),
    ];
    if let Some((key, _)) = weights.iter().find(|(_, v)| !(*v >= 0.0)) {
        return Some(key);
    }
    (m.transmission > 0.0 && !(m.refractive_index > 0.0)).then_some("ior")
}

/// Where a table starts and where each of its keys is.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Item {
    pub(super) line: u32,
    pub(super) keys: Vec<(&'static str, u32)>,
}

impl Item {
    pub(super) fn key(&self, key: &str) -> Option<u32> {
        self.keys.iter().find(|(k, _)| *k == key).map(|(_, l)| *l)
    }

    /// The key's line, or the table's when the key was not written.
    pub(super) fn field(&self, key: &str) -> u32 {
        self.key(key).unwrap_or(self.line)
    }
}

/// The lines of a [`WorldFile`]; `None` where the value is a default.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct WorldLines {
    pub(super) width: Option<u32>,
    pub(super) height: Option<u32>,
    pub(super) depth: Option<u32>,
    pub(super) sampling: Option<u32>,
    pub(super) samples: Option<u32>,
    pub(super) threshold: Option<u32>,
    pub(super) max_depth: Option<u32>,
    pub(super) ambient: Option<u32>,
    pub(super) background: Option<u32>,
    pub(super) camera: Option<Item>,
    pub(super) materials: Vec<Item>,
    pub(super) lights: Vec<Item>,
    pub(super) objects: Vec<Item>,
}
