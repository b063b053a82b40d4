//! Where in a lecture scene a core error is: [`WorldFile::locate`] and the lines it reads.

use cardray::accel::AccelKind;
use cardray::shapes::Extent;
use cardray::{SceneError, Vec3, whitted};

use super::{ObjectSpec, ShapeSpec, WorldFile, light_kind};
use crate::accel::Choice;
use crate::formats::{misfit, short_number};
use crate::scene_file::{SceneFileError, size_line};

impl WorldFile {
    /// Turns a core [`SceneError`] (from [`whitted::World::validate`] or [`whitted::Renderer::new`] on
    /// [`Self::data`], with any settings) into a [`SceneFileError`] for this file, pointing
    /// at the object, material, light or key it is about.
    ///
    /// Picture-size, depth, angle and sampling errors get a line only when the value in
    /// the error is the file's own (a value from the command line has no line).
    ///
    /// An error about a number that the file writes as finite but the render's format
    /// cannot hold (`1e39` in `f32`, `40000` in Q16.16) says so, with the format's range;
    /// the fixed-point range check's error names the object it blames and its line.
    pub fn locate(&self, error: &SceneError) -> SceneFileError {
        // The file was checked in f64 when it was read: an error about its objects, lights,
        // materials or camera comes from a render in another format.
        self.place(error, true)
    }

    /// [`Self::locate`]; `converted` when the error may come from a format other than f64
    /// (every number the file gives is then a suspect for not fitting it).
    fn place(&self, error: &SceneError, converted: bool) -> SceneFileError {
        if converted && let Some((line, message)) = self.misfit(error) {
            return SceneFileError {
                path: self.path.clone(),
                line,
                message,
            };
        }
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
            SceneError::WorldRange {
                format,
                object,
                limit,
                value,
                too_small,
            } => {
                let item = l.objects.get(object);
                let place = self.object_place(object);
                if too_small {
                    (
                        item.map(|i| i.field("radius")),
                        format!(
                            "{place}, radius: {} is below {}, the least {format} renders",
                            short_number(value),
                            short_number(limit)
                        ),
                    )
                } else {
                    let reach = if value.is_finite() {
                        format!(
                            "this object reaches {} from the eye, an object or a light",
                            short_number(value)
                        )
                    } else {
                        "this object's coordinates exceed the format".to_owned()
                    };
                    (
                        item.map(|i| i.line),
                        format!(
                            "{place}: distances up to {} fit {format} (their squares must \
                             fit); {reach}",
                            short_number(limit)
                        ),
                    )
                }
            }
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

    /// For an error a format other than f64 caused by rounding one of the file's finite
    /// numbers to infinity: the line and message naming that number and the formats that
    /// cannot hold it. `None` for any other error.
    fn misfit(&self, error: &SceneError) -> Option<(Option<u32>, String)> {
        let l = &self.lines;
        let (item, place, numbers) = match *error {
            SceneError::Invalid {
                what: "object",
                index,
                ..
            }
            | SceneError::NoSuchMaterial { object: index, .. } => (
                l.objects.get(index),
                self.object_place(index),
                self.objects.get(index).map(|o| self.object_numbers(o))?,
            ),
            SceneError::Invalid {
                what: "light",
                index,
                ..
            } => (
                l.lights.get(index),
                self.light_place(index),
                light_numbers(self.lights.get(index)?),
            ),
            SceneError::Invalid {
                what: "material",
                index,
                ..
            } => {
                let m = &self.materials.get(index)?.material;
                let numbers = vec![
                    ("colour", m.colour.x),
                    ("colour", m.colour.y),
                    ("colour", m.colour.z),
                    ("ambient", m.ambient),
                    ("diffuse", m.diffuse),
                    ("specular", m.specular),
                    ("reflection", m.reflection),
                    ("transmission", m.transmission),
                    ("ior", m.refractive_index),
                ];
                (l.materials.get(index), self.material_place(index), numbers)
            }
            SceneError::Camera(_) | SceneError::AngleOfView(_) => match self.camera {
                whitted::Camera::LookAt(c) => {
                    let mut numbers = Vec::new();
                    for (key, v) in [("eye", c.eye), ("target", c.target), ("up", c.up)] {
                        numbers.extend([(key, v.x), (key, v.y), (key, v.z)]);
                    }
                    numbers.push(("aperture", c.aperture));
                    numbers.push(("focus_distance", c.focus_distance));
                    (l.camera.as_ref(), "camera".to_owned(), numbers)
                }
                whitted::Camera::Minray { .. } => return None,
            },
            SceneError::NonFiniteAmbient => {
                let a = self.ambient;
                let (key, v) = [a.x, a.y, a.z]
                    .into_iter()
                    .find_map(|v| misfit(v).map(|m| ("ambient", m)))?;
                return Some((l.ambient, format!("{key}: {v}")));
            }
            SceneError::Invalid {
                what: "background", ..
            } => {
                let b = self.background;
                let v = [b.x, b.y, b.z].into_iter().find_map(misfit)?;
                return Some((l.background, format!("background: {v}")));
            }
            _ => return None,
        };
        let (key, why) = numbers
            .into_iter()
            .find_map(|(key, v)| misfit(v).map(|m| (key, m)))?;
        let line = item.map(|i| i.field(key));
        Some((line, format!("{place}, {key}: {why}")))
    }

    /// An object's numbers and the keys that give them (its shape's, then its transform's).
    fn object_numbers(&self, o: &ObjectSpec<f64>) -> Vec<(&'static str, f64)> {
        let mut n = Vec::new();
        let point =
            |n: &mut Vec<_>, key, p: Vec3<f64>| n.extend([(key, p.x), (key, p.y), (key, p.z)]);
        let extent = |n: &mut Vec<_>, e: Extent<f64>| {
            if let Extent::Capped { z_min, z_max } = e {
                n.extend([("capped", z_min), ("capped", z_max)]);
            }
        };
        match o.shape {
            ShapeSpec::Sphere { centre, radius } => {
                point(&mut n, "centre", centre);
                n.push(("radius", radius));
            }
            ShapeSpec::Plane { point: p, normal } => {
                point(&mut n, "point", p);
                point(&mut n, "normal", normal);
            }
            ShapeSpec::Cylinder { radius, extent: e } => {
                n.push(("radius", radius));
                extent(&mut n, e);
            }
            ShapeSpec::Cone { extent: e } => extent(&mut n, e),
            ShapeSpec::Box { min, max } => {
                point(&mut n, "min", min);
                point(&mut n, "max", max);
            }
            ShapeSpec::Triangle { vertices, normals } => {
                for v in vertices {
                    point(&mut n, "vertices", v);
                }
                for v in normals.into_iter().flatten() {
                    point(&mut n, "normals", v);
                }
            }
            ShapeSpec::Polygon { vertices, .. } => {
                for &v in self.vertex_arrays.get(vertices).into_iter().flatten() {
                    point(&mut n, "vertices", v);
                }
            }
            ShapeSpec::Mesh { mesh } => {
                for &v in self.meshes.get(mesh).map_or(&[][..], |m| &m.positions[..]) {
                    point(&mut n, "file", v);
                }
            }
        }
        if let Some(t) = &o.transform {
            let w = t.to_world();
            for row in w.rows.iter().chain([&w.translation]) {
                point(&mut n, "transform", *row);
            }
        }
        n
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
            Err(e) => Err(self.place(&e, false)),
        }
    }
}

/// A light's numbers and the keys that give them (`intensity` is folded into `colour`).
fn light_numbers(light: &whitted::Light<f64>) -> Vec<(&'static str, f64)> {
    let mut n = Vec::new();
    let mut point = |key, p: Vec3<f64>| n.extend([(key, p.x), (key, p.y), (key, p.z)]);
    match *light {
        whitted::Light::Point { position, colour } => {
            point("position", position);
            point("colour", colour);
        }
        whitted::Light::Directional { direction, colour } => {
            point("direction", direction);
            point("colour", colour);
        }
        whitted::Light::Sphere {
            centre,
            radius,
            colour,
            ..
        } => {
            point("centre", centre);
            point("colour", colour);
            n.push(("radius", radius));
        }
        whitted::Light::Rectangle {
            corner,
            edge_u,
            edge_v,
            colour,
            ..
        } => {
            point("corner", corner);
            point("edge_u", edge_u);
            point("edge_v", edge_v);
            point("colour", colour);
        }
    }
    n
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
