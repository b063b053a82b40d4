//! Format (b) for the lecture's renderer: a TOML scene with `model = "phong"` (described in
//! `docs/scene-format.md`, "Lecture scenes").
//!
//! ```toml
//! model = "phong"
//! ambient = [0.1, 0.1, 0.1]
//!
//! [render]
//! size = 256
//! sampling = "jittered"
//! samples = 4                     # per axis: 16 camera rays a pixel
//!
//! [camera]
//! kind = "look-at"
//! eye = [0, -8, 2]
//! target = [0, 0, 1]
//! fov = 40
//!
//! [[material]]
//! name = "chalk"
//! colour = [0.9, 0.9, 0.85]
//!
//! [[light]]
//! kind = "point"
//! position = [4, -6, 8]
//!
//! [[object]]
//! shape = "cylinder"
//! capped = [-1, 1]
//! material = "chalk"
//! transform = [{ scale = [0.5, 0.5, 1] }, { rotate = { axis = [1, 0, 0], degrees = 30 } }]
//! ```
//!
//! The file is read into a [`WorldFile`] of `f64` numbers that remembers the line of every
//! table and key; [`WorldFile::data`] converts it to any number format, and
//! [`WorldData::with_world`] lends out the [`whitted::World`] (whose polygons borrow the vertex
//! arrays). Every table refuses keys it does not know, and keys that do not apply to a
//! shape, light or camera of that kind are errors too.

use std::ops::Range;
use std::path::{Path, PathBuf};

use cardray::shapes::{
    AaBox, Cone, Cylinder, Extent, FillRule, Plane, Polygon, Shape, Sphere, Triangle,
};
use cardray::{Real, SceneError, Vec3, geom, whitted};
use serde::Deserialize;
use serde::de::IgnoredAny;
use toml::Spanned;

use super::toml_format::{Model, key_path, plain_words, probe};
use super::{SceneFileError, line_of};

/// `[render] size` when neither it nor `width`/`height` is given.
pub const DEFAULT_SIZE: u32 = 512;
/// `[render] depth` when not given: camera rays and four bounces.
pub const DEFAULT_DEPTH: u32 = 5;
/// `[render] samples` (per axis) for regular and jittered sampling when not given.
pub const DEFAULT_SAMPLES: u32 = 4;
/// `[render] threshold` for adaptive sampling when not given (about 13 levels of 255).
pub const DEFAULT_THRESHOLD: f64 = 0.05;
/// `[render] max_depth` for adaptive sampling when not given.
pub const DEFAULT_MAX_DEPTH: u32 = 3;
/// `[camera] fov` (vertical, degrees) when not given.
pub const DEFAULT_FOV: f64 = 40.0;
/// `[camera] aov` (horizontal, degrees) of the minray camera when not given.
pub const DEFAULT_AOV: f64 = 25.0;
/// `samples` (per axis) of an area light when not given.
pub const DEFAULT_LIGHT_SAMPLES: u32 = 4;
/// `shininess` of a material when not given.
pub const DEFAULT_SHININESS: u32 = 32;

// ---------------------------------------------------------------------------------------
// What the file holds, converted.

/// A lecture scene read from a file: the world's parts in `f64`, the render settings the
/// file gives, and the line of every table and key, for error messages.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldFile {
    /// The file the scene was read from (as given to the parser).
    pub path: PathBuf,
    /// Picture size, depth, sampling and seed (defaults a command line may override).
    pub settings: whitted::Settings,
    /// The camera.
    pub camera: whitted::Camera<f64>,
    /// The ambient light.
    pub ambient: Vec3<f64>,
    /// What rays that hit nothing see.
    pub background: Vec3<f64>,
    /// The materials, in file order, with their names.
    pub materials: Vec<NamedMaterial>,
    /// The lights, in file order.
    pub lights: Vec<whitted::Light<f64>>,
    /// The objects, in file order.
    pub objects: Vec<ObjectSpec<f64>>,
    /// The vertex arrays polygons refer to ([`ShapeSpec::Polygon`]).
    pub vertex_arrays: Vec<Vec<Vec3<f64>>>,
    lines: WorldLines,
}

/// A material and the name objects call it by.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMaterial {
    /// `name = "..."`.
    pub name: String,
    /// The numbers.
    pub material: whitted::Material<f64>,
}

/// An object as owned data: a [`ShapeSpec`] instead of a [`Shape`], so that polygons can
/// refer to vertex arrays held beside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectSpec<R> {
    /// The geometry, in local coordinates.
    pub shape: ShapeSpec<R>,
    /// Local to world, when the file gives a `transform`.
    pub transform: Option<geom::Transform<R>>,
    /// Index into the materials.
    pub material: usize,
}

/// A shape's numbers; [`ShapeSpec::shape`] makes the core's [`Shape`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeSpec<R> {
    /// `Sphere::new(centre, radius)`.
    Sphere {
        /// Centre.
        centre: Vec3<R>,
        /// Radius.
        radius: R,
    },
    /// `Plane::new(point, normal)`.
    Plane {
        /// A point on the plane.
        point: Vec3<R>,
        /// Its normal.
        normal: Vec3<R>,
    },
    /// `Cylinder::new(radius, extent)`, about the z axis.
    Cylinder {
        /// Radius.
        radius: R,
        /// Infinite, or capped.
        extent: Extent<R>,
    },
    /// `Cone::new(extent)`: `x^2 + y^2 = z^2`.
    Cone {
        /// Infinite (a double cone), or capped.
        extent: Extent<R>,
    },
    /// `AaBox::new(min, max)`.
    Box {
        /// The low corner.
        min: Vec3<R>,
        /// The high corner.
        max: Vec3<R>,
    },
    /// `Triangle::new(vertices, normals)`.
    Triangle {
        /// `A`, `B`, `C`.
        vertices: [Vec3<R>; 3],
        /// Vertex normals, if given.
        normals: Option<[Vec3<R>; 3]>,
    },
    /// `Polygon::new(&vertex_arrays[vertices], rule)`.
    Polygon {
        /// Index of the polygon's vertex array.
        vertices: usize,
        /// Inside test.
        rule: FillRule,
    },
}

impl<R: Real> ShapeSpec<R> {
    /// The shape's name as scene files spell it.
    pub const fn kind(&self) -> &'static str {
        match self {
            Self::Sphere { .. } => "sphere",
            Self::Plane { .. } => "plane",
            Self::Cylinder { .. } => "cylinder",
            Self::Cone { .. } => "cone",
            Self::Box { .. } => "box",
            Self::Triangle { .. } => "triangle",
            Self::Polygon { .. } => "polygon",
        }
    }

    /// The core's shape, polygons borrowing their vertices from `vertex_arrays`.
    ///
    /// # Panics
    /// If a polygon's vertex array index is out of range (a [`WorldData`] is always
    /// consistent).
    pub fn shape<'a>(&self, vertex_arrays: &'a [Vec<Vec3<R>>]) -> Shape<'a, R> {
        match *self {
            Self::Sphere { centre, radius } => Shape::Sphere(Sphere::new(centre, radius)),
            Self::Plane { point, normal } => Shape::Plane(Plane::new(point, normal)),
            Self::Cylinder { radius, extent } => Shape::Cylinder(Cylinder::new(radius, extent)),
            Self::Cone { extent } => Shape::Cone(Cone::new(extent)),
            Self::Box { min, max } => Shape::AaBox(AaBox::new(min, max)),
            Self::Triangle { vertices, normals } => {
                Shape::Triangle(Triangle::new(vertices, normals))
            }
            Self::Polygon { vertices, rule } => {
                Shape::Polygon(Polygon::new(&vertex_arrays[vertices], rule))
            }
        }
    }
}

impl ShapeSpec<f64> {
    /// The same shape in number format `R`, every number rounded once.
    pub fn to_real<R: Real>(&self) -> ShapeSpec<R> {
        let v = Vec3::<R>::from_f64;
        let r = R::from_f64;
        match *self {
            Self::Sphere { centre, radius } => ShapeSpec::Sphere {
                centre: v(centre),
                radius: r(radius),
            },
            Self::Plane { point, normal } => ShapeSpec::Plane {
                point: v(point),
                normal: v(normal),
            },
            Self::Cylinder { radius, extent } => ShapeSpec::Cylinder {
                radius: r(radius),
                extent: extent_to_real(extent),
            },
            Self::Cone { extent } => ShapeSpec::Cone {
                extent: extent_to_real(extent),
            },
            Self::Box { min, max } => ShapeSpec::Box {
                min: v(min),
                max: v(max),
            },
            Self::Triangle { vertices, normals } => ShapeSpec::Triangle {
                vertices: vertices.map(v),
                normals: normals.map(|n| n.map(v)),
            },
            Self::Polygon { vertices, rule } => ShapeSpec::Polygon { vertices, rule },
        }
    }
}

fn extent_to_real<R: Real>(e: Extent<f64>) -> Extent<R> {
    match e {
        Extent::Infinite => Extent::Infinite,
        Extent::Capped { z_min, z_max } => Extent::Capped {
            z_min: R::from_f64(z_min),
            z_max: R::from_f64(z_max),
        },
    }
}

/// A world's parts in number format `R`, owned; [`WorldData::with_world`] lends the world.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldData<R> {
    /// The camera.
    pub camera: whitted::Camera<R>,
    /// The ambient light.
    pub ambient: Vec3<R>,
    /// The background.
    pub background: Vec3<R>,
    /// The materials, in file order.
    pub materials: Vec<whitted::Material<R>>,
    /// The lights, in file order.
    pub lights: Vec<whitted::Light<R>>,
    /// The polygons' vertex arrays.
    pub vertex_arrays: Vec<Vec<Vec3<R>>>,
    /// The objects, in file order.
    pub objects: Vec<ObjectSpec<R>>,
}

impl<R: Real> WorldData<R> {
    /// Builds the objects (polygons borrowing [`Self::vertex_arrays`]) and calls `f` with
    /// the world.
    pub fn with_world<T>(&self, f: impl FnOnce(&whitted::World<'_, R>) -> T) -> T {
        let objects: Vec<whitted::Object<'_, R>> = self
            .objects
            .iter()
            .map(|o| whitted::Object {
                shape: o.shape.shape(&self.vertex_arrays),
                transform: o.transform,
                material: o.material,
            })
            .collect();
        let world = whitted::World::new(
            &objects,
            &self.materials,
            &self.lights,
            self.camera,
            self.ambient,
            self.background,
        );
        f(&world)
    }
}

impl WorldFile {
    /// The world's parts in number format `R` (for `f64`, the file's numbers exactly).
    pub fn data<R: Real>(&self) -> WorldData<R> {
        let v = Vec3::<R>::from_f64;
        let r = R::from_f64;
        let camera = match self.camera {
            whitted::Camera::Minray { aov_degrees } => whitted::Camera::Minray { aov_degrees },
            whitted::Camera::LookAt(c) => whitted::Camera::LookAt(whitted::LookAt {
                eye: v(c.eye),
                target: v(c.target),
                up: v(c.up),
                vfov_degrees: c.vfov_degrees,
                aperture: r(c.aperture),
                focus_distance: r(c.focus_distance),
            }),
        };
        let materials = self
            .materials
            .iter()
            .map(|m| {
                let m = &m.material;
                whitted::Material {
                    colour: v(m.colour),
                    ambient: r(m.ambient),
                    diffuse: r(m.diffuse),
                    specular: r(m.specular),
                    shininess: m.shininess,
                    reflection: r(m.reflection),
                    transmission: r(m.transmission),
                    refractive_index: r(m.refractive_index),
                }
            })
            .collect();
        let lights = self
            .lights
            .iter()
            .map(|l| match *l {
                whitted::Light::Point { position, colour } => whitted::Light::Point {
                    position: v(position),
                    colour: v(colour),
                },
                whitted::Light::Directional { direction, colour } => whitted::Light::Directional {
                    direction: v(direction),
                    colour: v(colour),
                },
                whitted::Light::Sphere {
                    centre,
                    radius,
                    colour,
                    samples,
                } => whitted::Light::Sphere {
                    centre: v(centre),
                    radius: r(radius),
                    colour: v(colour),
                    samples,
                },
                whitted::Light::Rectangle {
                    corner,
                    edge_u,
                    edge_v,
                    colour,
                    samples,
                } => whitted::Light::Rectangle {
                    corner: v(corner),
                    edge_u: v(edge_u),
                    edge_v: v(edge_v),
                    colour: v(colour),
                    samples,
                },
            })
            .collect();
        WorldData {
            camera,
            ambient: v(self.ambient),
            background: v(self.background),
            materials,
            lights,
            vertex_arrays: self
                .vertex_arrays
                .iter()
                .map(|a| a.iter().copied().map(v).collect())
                .collect(),
            objects: self
                .objects
                .iter()
                .map(|o| ObjectSpec {
                    shape: o.shape.to_real(),
                    transform: o.transform.as_ref().map(geom::Transform::from_f64),
                    material: o.material,
                })
                .collect(),
        }
    }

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
            SceneError::EmptyPicture { width, height }
            | SceneError::PictureTooLarge { width, height, .. } => {
                let bad_width = match *error {
                    SceneError::EmptyPicture { .. } => width == 0,
                    _ => width > cardray::MAX_SIDE,
                };
                let line = if bad_width && width == s.width {
                    l.width
                } else if !bad_width && height == s.height {
                    l.height
                } else {
                    None
                };
                (line, error.to_string())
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
    fn checked(self) -> Result<Self, SceneFileError> {
        let result = self
            .data::<f64>()
            .with_world(|world| whitted::Renderer::new(world, &self.settings).map(|_| ()));
        match result {
            Ok(()) => Ok(self),
            Err(e) => Err(self.locate(&e)),
        }
    }
}

/// A light's kind as scene files spell it.
pub fn light_kind<R>(light: &whitted::Light<R>) -> &'static str {
    match light {
        whitted::Light::Point { .. } => "point",
        whitted::Light::Directional { .. } => "directional",
        whitted::Light::Sphere { .. } => "sphere",
        whitted::Light::Rectangle { .. } => "rectangle",
    }
}

/// The key of an object a core reason is about: the first key the file wrote whose words
/// the reason uses (vertex normals before vertices, before anything else).
fn object_key(item: &Item, reason: &str) -> Option<&'static str> {
    const WORDS: [(&str, &[&str]); 10] = [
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

// ---------------------------------------------------------------------------------------
// Lines.

/// Where a table starts and where each of its keys is.
#[derive(Clone, Debug, Default, PartialEq)]
struct Item {
    line: u32,
    keys: Vec<(&'static str, u32)>,
}

impl Item {
    fn key(&self, key: &str) -> Option<u32> {
        self.keys.iter().find(|(k, _)| *k == key).map(|(_, l)| *l)
    }

    /// The key's line, or the table's when the key was not written.
    fn field(&self, key: &str) -> u32 {
        self.key(key).unwrap_or(self.line)
    }
}

/// The lines of a [`WorldFile`]; `None` where the value is a default.
#[derive(Clone, Debug, Default, PartialEq)]
struct WorldLines {
    width: Option<u32>,
    height: Option<u32>,
    depth: Option<u32>,
    sampling: Option<u32>,
    samples: Option<u32>,
    threshold: Option<u32>,
    max_depth: Option<u32>,
    ambient: Option<u32>,
    background: Option<u32>,
    camera: Option<Item>,
    materials: Vec<Item>,
    lights: Vec<Item>,
    objects: Vec<Item>,
}

// ---------------------------------------------------------------------------------------
// The TOML tables.

type Num = Spanned<f64>;
type Numbers = Spanned<Vec<Num>>;
type NumberRows = Spanned<Vec<Numbers>>;
type Text = Spanned<String>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Document {
    /// Checked by [`probe`].
    #[serde(rename = "format")]
    _format: Option<IgnoredAny>,
    /// Checked by [`probe`].
    #[serde(rename = "model")]
    _model: Option<IgnoredAny>,
    ambient: Option<Numbers>,
    background: Option<Numbers>,
    render: Option<RenderTable>,
    camera: Option<Spanned<CameraTable>>,
    #[serde(default)]
    material: Vec<Spanned<MaterialTable>>,
    #[serde(default)]
    light: Vec<Spanned<LightTable>>,
    #[serde(default)]
    object: Vec<Spanned<ObjectTable>>,
}

/// Only where each array-of-tables entry is, to number the one an error is in.
#[derive(Deserialize)]
struct ArraySpans {
    #[serde(default)]
    material: Vec<Spanned<IgnoredAny>>,
    #[serde(default)]
    light: Vec<Spanned<IgnoredAny>>,
    #[serde(default)]
    object: Vec<Spanned<IgnoredAny>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderTable {
    size: Option<Spanned<u32>>,
    width: Option<Spanned<u32>>,
    height: Option<Spanned<u32>>,
    depth: Option<Spanned<u32>>,
    sampling: Option<Text>,
    samples: Option<Spanned<u32>>,
    threshold: Option<Num>,
    max_depth: Option<Spanned<u32>>,
    seed: Option<Spanned<u64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraTable {
    kind: Option<Text>,
    aov: Option<Num>,
    eye: Option<Numbers>,
    target: Option<Numbers>,
    up: Option<Numbers>,
    fov: Option<Num>,
    aperture: Option<Num>,
    focus_distance: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialTable {
    name: Text,
    #[serde(alias = "color")]
    colour: Option<Numbers>,
    ambient: Option<Num>,
    diffuse: Option<Num>,
    specular: Option<Num>,
    shininess: Option<Spanned<u32>>,
    reflection: Option<Num>,
    transmission: Option<Num>,
    ior: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightTable {
    kind: Text,
    #[serde(alias = "color")]
    colour: Option<Numbers>,
    intensity: Option<Num>,
    position: Option<Numbers>,
    direction: Option<Numbers>,
    #[serde(alias = "center")]
    centre: Option<Numbers>,
    radius: Option<Num>,
    corner: Option<Numbers>,
    edge_u: Option<Numbers>,
    edge_v: Option<Numbers>,
    samples: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectTable {
    shape: Text,
    material: Text,
    transform: Option<Spanned<Vec<Spanned<StepTable>>>>,
    #[serde(alias = "center")]
    centre: Option<Numbers>,
    radius: Option<Num>,
    point: Option<Numbers>,
    normal: Option<Numbers>,
    capped: Option<Numbers>,
    min: Option<Numbers>,
    max: Option<Numbers>,
    vertices: Option<NumberRows>,
    normals: Option<NumberRows>,
    rule: Option<Text>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepTable {
    scale: Option<Spanned<toml::Value>>,
    rotate: Option<Spanned<RotateTable>>,
    translate: Option<Numbers>,
    matrix: Option<NumberRows>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RotateTable {
    axis: Numbers,
    degrees: Num,
}

// ---------------------------------------------------------------------------------------
// Reading.

/// Reads a lecture scene (`model = "phong"`; see `docs/scene-format.md`). `path` is used in
/// messages only.
///
/// The world and the file's settings are checked (as [`whitted::Renderer::new`] checks them, in
/// `f64`) before it is returned; every error the file causes names its line.
pub fn parse_world_toml(path: &Path, text: &str) -> Result<WorldFile, SceneFileError> {
    if probe(path, text)? == Model::Classic {
        return Err(SceneFileError::new(
            path,
            None,
            "not a lecture scene: a lecture scene starts with model = \"phong\"",
        ));
    }
    let doc: Document = toml::from_str(text).map_err(|e| toml_error(path, text, e))?;
    let r = Reader { path, text };
    let mut lines = WorldLines::default();

    let ambient = match &doc.ambient {
        Some(a) => {
            lines.ambient = Some(r.line(a));
            r.colour(a, "ambient")?
        }
        None => Vec3::new(0.0, 0.0, 0.0),
    };
    let background = match &doc.background {
        Some(b) => {
            lines.background = Some(r.line(b));
            r.colour(b, "background")?
        }
        None => Vec3::new(0.0, 0.0, 0.0),
    };
    let settings = r.render(doc.render.as_ref(), &mut lines)?;
    let camera = r.camera(doc.camera.as_ref(), &mut lines)?;

    let mut materials: Vec<NamedMaterial> = Vec::with_capacity(doc.material.len());
    for (i, table) in doc.material.iter().enumerate() {
        let (m, item) = r.material(i, table)?;
        if let Some(first) = materials.iter().position(|o| o.name == m.name) {
            return Err(r.fail(
                item.field("name"),
                format!(
                    "material {}, name: `{}` is already the name of material {} (line {})",
                    i + 1,
                    m.name,
                    first + 1,
                    lines.materials[first].line
                ),
            ));
        }
        materials.push(m);
        lines.materials.push(item);
    }

    let mut lights = Vec::with_capacity(doc.light.len());
    for (i, table) in doc.light.iter().enumerate() {
        let (light, item) = r.light(i, table)?;
        lights.push(light);
        lines.lights.push(item);
    }

    let mut objects = Vec::with_capacity(doc.object.len());
    let mut vertex_arrays = Vec::new();
    for (i, table) in doc.object.iter().enumerate() {
        let (object, item) = r.object(i, table, &materials, &mut vertex_arrays)?;
        objects.push(object);
        lines.objects.push(item);
    }

    WorldFile {
        path: path.to_path_buf(),
        settings,
        camera,
        ambient,
        background,
        materials,
        lights,
        objects,
        vertex_arrays,
        lines,
    }
    .checked()
}

/// The file being read, for lines and messages.
struct Reader<'t> {
    path: &'t Path,
    text: &'t str,
}

/// What each component of a three-number key is called.
const XYZ: [&str; 3] = ["x", "y", "z"];
const RGB: [&str; 3] = ["red", "green", "blue"];

impl Reader<'_> {
    fn line<T>(&self, s: &Spanned<T>) -> u32 {
        self.line_at(s.span())
    }

    fn line_at(&self, span: Range<usize>) -> u32 {
        line_of(self.text, span.start)
    }

    fn fail(&self, line: u32, message: String) -> SceneFileError {
        SceneFileError::new(self.path, Some(line), message)
    }

    /// A finite number.
    fn number(&self, n: &Num, place: &str) -> Result<f64, SceneFileError> {
        let v = *n.get_ref();
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.fail(self.line(n), format!("{place}: {v} is not a finite number")))
        }
    }

    /// Exactly `N` finite numbers.
    fn numbers<const N: usize>(
        &self,
        t: &Numbers,
        place: &str,
        names: [&str; N],
    ) -> Result<[f64; N], SceneFileError> {
        let given = t.get_ref();
        if given.len() != N {
            let n = given.len();
            let s = if n == 1 { "" } else { "s" };
            return Err(self.fail(
                self.line(t),
                format!(
                    "{place}: {n} number{s} given; it takes {N} ({})",
                    names.join(", ")
                ),
            ));
        }
        let mut out = [0.0; N];
        for ((o, n), name) in out.iter_mut().zip(given).zip(names) {
            *o = self.number(n, &format!("{place} {name}"))?;
        }
        Ok(out)
    }

    fn point(&self, t: &Numbers, place: &str) -> Result<Vec3<f64>, SceneFileError> {
        let [x, y, z] = self.numbers(t, place, XYZ)?;
        Ok(Vec3::new(x, y, z))
    }

    fn colour(&self, t: &Numbers, place: &str) -> Result<Vec3<f64>, SceneFileError> {
        let [x, y, z] = self.numbers(t, place, RGB)?;
        Ok(Vec3::new(x, y, z))
    }

    /// A list of points (`[[x, y, z], ...]`).
    fn points(&self, t: &NumberRows, place: &str) -> Result<Vec<Vec3<f64>>, SceneFileError> {
        t.get_ref()
            .iter()
            .enumerate()
            .map(|(i, p)| self.point(p, &format!("{place} {}", i + 1)))
            .collect()
    }

    /// Refuses the first key (in file order) that `kind` does not take.
    fn only(
        &self,
        place: &str,
        what: &str,
        present: &[(&str, Option<u32>)],
        allowed: &[&str],
    ) -> Result<(), SceneFileError> {
        let stray = present
            .iter()
            .filter_map(|(k, l)| l.map(|l| (l, *k)))
            .filter(|(_, k)| !allowed.contains(k))
            .min();
        match stray {
            Some((line, key)) => {
                let takes = if allowed.is_empty() {
                    "no other keys".to_owned()
                } else {
                    allowed.join(", ")
                };
                Err(self.fail(
                    line,
                    format!("{place}, {key}: {what} has no {key} (it takes {takes})"),
                ))
            }
            None => Ok(()),
        }
    }

    fn render(
        &self,
        render: Option<&RenderTable>,
        lines: &mut WorldLines,
    ) -> Result<whitted::Settings, SceneFileError> {
        let mut settings = whitted::Settings::new(DEFAULT_SIZE, DEFAULT_SIZE);
        settings.depth = DEFAULT_DEPTH;
        let Some(t) = render else {
            return Ok(settings);
        };
        match (&t.size, &t.width, &t.height) {
            (None, None, None) => {}
            (Some(size), None, None) => {
                (settings.width, settings.height) = (*size.get_ref(), *size.get_ref());
                lines.width = Some(self.line(size));
                lines.height = lines.width;
            }
            (None, Some(w), Some(h)) => {
                (settings.width, settings.height) = (*w.get_ref(), *h.get_ref());
                lines.width = Some(self.line(w));
                lines.height = Some(self.line(h));
            }
            (Some(_), Some(other), _) | (Some(_), None, Some(other)) => {
                return Err(self.fail(
                    self.line(other),
                    "render: give either size (a square picture) or width and height, not both"
                        .to_owned(),
                ));
            }
            (None, Some(one), None) | (None, None, Some(one)) => {
                let (given, missing) = if t.width.is_some() {
                    ("width", "height")
                } else {
                    ("height", "width")
                };
                return Err(self.fail(
                    self.line(one),
                    format!(
                        "render: {given} is given without {missing} (give both, or size for a \
                         square picture)"
                    ),
                ));
            }
        }
        if let Some(d) = &t.depth {
            settings.depth = *d.get_ref();
            lines.depth = Some(self.line(d));
        }
        if let Some(s) = &t.seed {
            settings.seed = *s.get_ref();
        }
        lines.sampling = t.sampling.as_ref().map(|s| self.line(s));
        lines.samples = t.samples.as_ref().map(|s| self.line(s));
        lines.threshold = t.threshold.as_ref().map(|s| self.line(s));
        lines.max_depth = t.max_depth.as_ref().map(|s| self.line(s));
        let kind = t.sampling.as_ref().map(|s| s.get_ref().as_str());
        let present = [
            ("samples", lines.samples),
            ("threshold", lines.threshold),
            ("max_depth", lines.max_depth),
        ];
        let sampling_only = |kind: &str, allowed: &[&str]| {
            self.only(
                "render",
                &format!("sampling = \"{kind}\""),
                &present,
                allowed,
            )
        };
        settings.sampling = match kind {
            None => {
                if let Some((key, Some(line))) = present.iter().find(|(_, l)| l.is_some()) {
                    return Err(self.fail(
                        *line,
                        format!(
                            "render, {key}: give a sampling (\"regular\", \"jittered\" or \
                             \"adaptive\") for {key} to apply to; without one each pixel gets \
                             one ray through its centre"
                        ),
                    ));
                }
                whitted::Sampling::Centre
            }
            Some("centre" | "center") => {
                sampling_only("centre", &[])?;
                whitted::Sampling::Centre
            }
            Some(k @ ("regular" | "jittered")) => {
                sampling_only(k, &["samples"])?;
                let n = t.samples.as_ref().map_or(DEFAULT_SAMPLES, |s| *s.get_ref());
                if k == "regular" {
                    whitted::Sampling::Regular { n }
                } else {
                    whitted::Sampling::Jittered { n }
                }
            }
            Some("adaptive") => {
                sampling_only("adaptive", &["threshold", "max_depth"])?;
                let threshold = match &t.threshold {
                    Some(th) => self.number(th, "render, threshold")?,
                    None => DEFAULT_THRESHOLD,
                };
                let max_depth = t
                    .max_depth
                    .as_ref()
                    .map_or(DEFAULT_MAX_DEPTH, |d| *d.get_ref());
                whitted::Sampling::Adaptive {
                    threshold,
                    max_depth,
                }
            }
            Some(other) => {
                let line = lines.sampling.unwrap_or(1);
                return Err(self.fail(
                    line,
                    format!(
                        "render, sampling: unknown sampling `{other}`, expected one of \
                         \"centre\", \"regular\", \"jittered\", \"adaptive\""
                    ),
                ));
            }
        };
        Ok(settings)
    }

    fn camera(
        &self,
        table: Option<&Spanned<CameraTable>>,
        lines: &mut WorldLines,
    ) -> Result<whitted::Camera<f64>, SceneFileError> {
        let Some(table) = table else {
            return Ok(whitted::Camera::Minray {
                aov_degrees: DEFAULT_AOV,
            });
        };
        let c = table.get_ref();
        let mut item = Item {
            line: self.line(table),
            keys: Vec::new(),
        };
        let mut key = |name: &'static str, line: Option<u32>| {
            if let Some(l) = line {
                item.keys.push((name, l));
            }
            line
        };
        let present = [
            ("kind", key("kind", c.kind.as_ref().map(|v| self.line(v)))),
            ("aov", key("aov", c.aov.as_ref().map(|v| self.line(v)))),
            ("eye", key("eye", c.eye.as_ref().map(|v| self.line(v)))),
            (
                "target",
                key("target", c.target.as_ref().map(|v| self.line(v))),
            ),
            ("up", key("up", c.up.as_ref().map(|v| self.line(v)))),
            ("fov", key("fov", c.fov.as_ref().map(|v| self.line(v)))),
            (
                "aperture",
                key("aperture", c.aperture.as_ref().map(|v| self.line(v))),
            ),
            (
                "focus_distance",
                key(
                    "focus_distance",
                    c.focus_distance.as_ref().map(|v| self.line(v)),
                ),
            ),
        ];
        let kind = c.kind.as_ref().map_or("look-at", |k| k.get_ref().as_str());
        let camera = match kind {
            "minray" => {
                self.only("camera", "a minray camera", &present, &["kind", "aov"])?;
                let aov_degrees = match &c.aov {
                    Some(a) => self.number(a, "camera, aov")?,
                    None => DEFAULT_AOV,
                };
                whitted::Camera::Minray { aov_degrees }
            }
            "look-at" => {
                self.only(
                    "camera",
                    "a look-at camera",
                    &present,
                    &[
                        "kind",
                        "eye",
                        "target",
                        "up",
                        "fov",
                        "aperture",
                        "focus_distance",
                    ],
                )?;
                let required = |v: &Option<Numbers>, name: &str| match v {
                    Some(v) => self.point(v, &format!("camera, {name}")),
                    None => Err(self.fail(
                        item.line,
                        format!("camera: a look-at camera needs {name} = [x, y, z]"),
                    )),
                };
                let eye = required(&c.eye, "eye")?;
                let target = required(&c.target, "target")?;
                let up = match &c.up {
                    Some(u) => self.point(u, "camera, up")?,
                    None => Vec3::new(0.0, 0.0, 1.0),
                };
                let optional = |v: &Option<Num>, name: &str, default: f64| match v {
                    Some(v) => self.number(v, &format!("camera, {name}")),
                    None => Ok(default),
                };
                let vfov_degrees = optional(&c.fov, "fov", DEFAULT_FOV)?;
                let aperture = optional(&c.aperture, "aperture", 0.0)?;
                let focus_distance =
                    optional(&c.focus_distance, "focus_distance", (target - eye).length())?;
                whitted::Camera::LookAt(whitted::LookAt {
                    eye,
                    target,
                    up,
                    vfov_degrees,
                    aperture,
                    focus_distance,
                })
            }
            other => {
                return Err(self.fail(
                    item.field("kind"),
                    format!(
                        "camera, kind: unknown camera `{other}`, expected \"look-at\" or \
                         \"minray\""
                    ),
                ));
            }
        };
        lines.camera = Some(item);
        Ok(camera)
    }

    fn material(
        &self,
        i: usize,
        table: &Spanned<MaterialTable>,
    ) -> Result<(NamedMaterial, Item), SceneFileError> {
        let m = table.get_ref();
        let name = m.name.get_ref().clone();
        let place = format!("material {} (`{name}`)", i + 1);
        let mut item = Item {
            line: self.line(table),
            keys: vec![("name", self.line(&m.name))],
        };
        if name.is_empty() {
            return Err(self.fail(
                item.field("name"),
                format!("material {}, name: must not be empty", i + 1),
            ));
        }
        let mut weight = |v: &Option<Num>, key: &'static str, default: f64| match v {
            Some(v) => {
                item.keys.push((key, self.line(v)));
                self.number(v, &format!("{place}, {key}"))
            }
            None => Ok(default),
        };
        let ambient = weight(&m.ambient, "ambient", 1.0)?;
        let diffuse = weight(&m.diffuse, "diffuse", 1.0)?;
        let specular = weight(&m.specular, "specular", 0.0)?;
        let reflection = weight(&m.reflection, "reflection", 0.0)?;
        let transmission = weight(&m.transmission, "transmission", 0.0)?;
        let refractive_index = weight(&m.ior, "ior", 1.0)?;
        let colour = match &m.colour {
            Some(c) => {
                item.keys.push(("colour", self.line(c)));
                self.colour(c, &format!("{place}, colour"))?
            }
            None => Vec3::new(1.0, 1.0, 1.0),
        };
        let shininess = match &m.shininess {
            Some(s) => {
                item.keys.push(("shininess", self.line(s)));
                *s.get_ref()
            }
            None => DEFAULT_SHININESS,
        };
        let material = whitted::Material {
            colour,
            ambient,
            diffuse,
            specular,
            shininess,
            reflection,
            transmission,
            refractive_index,
        };
        Ok((NamedMaterial { name, material }, item))
    }

    fn light(
        &self,
        i: usize,
        table: &Spanned<LightTable>,
    ) -> Result<(whitted::Light<f64>, Item), SceneFileError> {
        let t = table.get_ref();
        let kind = t.kind.get_ref().as_str();
        let mut item = Item {
            line: self.line(table),
            keys: vec![("kind", self.line(&t.kind))],
        };
        let known = ["point", "directional", "sphere", "rectangle"];
        if !known.contains(&kind) {
            return Err(self.fail(
                item.field("kind"),
                format!(
                    "light {}, kind: unknown light `{kind}`, expected one of \"point\", \
                     \"directional\", \"sphere\", \"rectangle\"",
                    i + 1
                ),
            ));
        }
        let place = format!("light {} ({kind})", i + 1);
        let numbers = [
            ("colour", &t.colour),
            ("position", &t.position),
            ("direction", &t.direction),
            ("centre", &t.centre),
            ("corner", &t.corner),
            ("edge_u", &t.edge_u),
            ("edge_v", &t.edge_v),
        ];
        for (key, v) in numbers {
            if let Some(v) = v {
                item.keys.push((key, self.line(v)));
            }
        }
        for (key, v) in [("intensity", &t.intensity), ("radius", &t.radius)] {
            if let Some(v) = v {
                item.keys.push((key, self.line(v)));
            }
        }
        if let Some(s) = &t.samples {
            item.keys.push(("samples", self.line(s)));
        }
        let present: Vec<(&str, Option<u32>)> = [
            "colour",
            "intensity",
            "position",
            "direction",
            "centre",
            "radius",
            "corner",
            "edge_u",
            "edge_v",
            "samples",
        ]
        .iter()
        .map(|k| (*k, item.key(k)))
        .collect();
        let allowed: &[&str] = match kind {
            "point" => &["colour", "intensity", "position"],
            "directional" => &["colour", "intensity", "direction"],
            "sphere" => &["colour", "intensity", "centre", "radius", "samples"],
            _ => &[
                "colour",
                "intensity",
                "corner",
                "edge_u",
                "edge_v",
                "samples",
            ],
        };
        self.only(&place, &format!("a {kind} light"), &present, allowed)?;

        let required = |v: &Option<Numbers>, key: &str| match v {
            Some(v) => self.point(v, &format!("{place}, {key}")),
            None => Err(self.fail(
                item.line,
                format!("{place}: a {kind} light needs {key} = [x, y, z]"),
            )),
        };
        let intensity = match &t.intensity {
            Some(v) => self.number(v, &format!("{place}, intensity"))?,
            None => 1.0,
        };
        let colour = match &t.colour {
            Some(c) => self.colour(c, &format!("{place}, colour"))?,
            None => Vec3::new(1.0, 1.0, 1.0),
        } * intensity;
        let samples = t
            .samples
            .as_ref()
            .map_or(DEFAULT_LIGHT_SAMPLES, |s| *s.get_ref());
        let light = match kind {
            "point" => whitted::Light::Point {
                position: required(&t.position, "position")?,
                colour,
            },
            "directional" => whitted::Light::Directional {
                direction: required(&t.direction, "direction")?,
                colour,
            },
            "sphere" => whitted::Light::Sphere {
                centre: required(&t.centre, "centre")?,
                radius: match &t.radius {
                    Some(r) => self.number(r, &format!("{place}, radius"))?,
                    None => {
                        return Err(
                            self.fail(item.line, format!("{place}: a sphere light needs radius"))
                        );
                    }
                },
                colour,
                samples,
            },
            _ => whitted::Light::Rectangle {
                corner: required(&t.corner, "corner")?,
                edge_u: required(&t.edge_u, "edge_u")?,
                edge_v: required(&t.edge_v, "edge_v")?,
                colour,
                samples,
            },
        };
        Ok((light, item))
    }

    fn object(
        &self,
        i: usize,
        table: &Spanned<ObjectTable>,
        materials: &[NamedMaterial],
        vertex_arrays: &mut Vec<Vec<Vec3<f64>>>,
    ) -> Result<(ObjectSpec<f64>, Item), SceneFileError> {
        let t = table.get_ref();
        let kind = t.shape.get_ref().as_str();
        let mut item = Item {
            line: self.line(table),
            keys: vec![
                ("shape", self.line(&t.shape)),
                ("material", self.line(&t.material)),
            ],
        };
        let known = [
            "sphere", "plane", "cylinder", "cone", "box", "triangle", "polygon",
        ];
        if !known.contains(&kind) {
            return Err(self.fail(
                item.field("shape"),
                format!(
                    "object {}, shape: unknown shape `{kind}`, expected one of {}",
                    i + 1,
                    known.map(|k| format!("\"{k}\"")).join(", ")
                ),
            ));
        }
        let place = format!("object {} ({kind})", i + 1);
        let spans: [(&'static str, Option<Range<usize>>); 10] = [
            ("centre", t.centre.as_ref().map(Spanned::span)),
            ("radius", t.radius.as_ref().map(Spanned::span)),
            ("point", t.point.as_ref().map(Spanned::span)),
            ("normal", t.normal.as_ref().map(Spanned::span)),
            ("capped", t.capped.as_ref().map(Spanned::span)),
            ("min", t.min.as_ref().map(Spanned::span)),
            ("max", t.max.as_ref().map(Spanned::span)),
            ("vertices", t.vertices.as_ref().map(Spanned::span)),
            ("normals", t.normals.as_ref().map(Spanned::span)),
            ("rule", t.rule.as_ref().map(Spanned::span)),
        ];
        for (key, span) in &spans {
            if let Some(span) = span {
                item.keys.push((key, self.line_at(span.clone())));
            }
        }
        if let Some(tr) = &t.transform {
            item.keys.push(("transform", self.line(tr)));
        }
        let present: Vec<(&str, Option<u32>)> =
            spans.iter().map(|(k, _)| (*k, item.key(k))).collect();
        let allowed: &[&str] = match kind {
            "sphere" => &["centre", "radius"],
            "plane" => &["point", "normal"],
            "cylinder" => &["radius", "capped"],
            "cone" => &["capped"],
            "box" => &["min", "max"],
            "triangle" => &["vertices", "normals"],
            _ => &["vertices", "rule"],
        };
        self.only(&place, &format!("a {kind}"), &present, allowed)?;

        let material = {
            let name = t.material.get_ref();
            match materials.iter().position(|m| &m.name == name) {
                Some(m) => m,
                None => {
                    let known = if materials.is_empty() {
                        "the file defines no [[material]]".to_owned()
                    } else {
                        format!(
                            "the file's materials are {}",
                            materials
                                .iter()
                                .map(|m| format!("`{}`", m.name))
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    };
                    return Err(self.fail(
                        item.field("material"),
                        format!("{place}, material: no material is named `{name}`; {known}"),
                    ));
                }
            }
        };
        let point = |v: &Option<Numbers>, key: &str, default: Option<Vec3<f64>>| match (v, default)
        {
            (Some(v), _) => self.point(v, &format!("{place}, {key}")),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.fail(
                item.line,
                format!("{place}: a {kind} needs {key} = [x, y, z]"),
            )),
        };
        let radius = match &t.radius {
            Some(r) => self.number(r, &format!("{place}, radius"))?,
            None => 1.0,
        };
        let extent = match &t.capped {
            None => Extent::Infinite,
            Some(c) => {
                let [z_min, z_max] =
                    self.numbers(c, &format!("{place}, capped"), ["z_min", "z_max"])?;
                Extent::Capped { z_min, z_max }
            }
        };
        let origin = Vec3::new(0.0, 0.0, 0.0);
        let shape = match kind {
            "sphere" => ShapeSpec::Sphere {
                centre: point(&t.centre, "centre", Some(origin))?,
                radius,
            },
            "plane" => ShapeSpec::Plane {
                point: point(&t.point, "point", Some(origin))?,
                normal: point(&t.normal, "normal", None)?,
            },
            "cylinder" => ShapeSpec::Cylinder { radius, extent },
            "cone" => ShapeSpec::Cone { extent },
            "box" => ShapeSpec::Box {
                min: point(&t.min, "min", None)?,
                max: point(&t.max, "max", None)?,
            },
            "triangle" => {
                let three = |v: &NumberRows, key: &str| -> Result<[Vec3<f64>; 3], SceneFileError> {
                    let p = self.points(v, &format!("{place}, {key}"))?;
                    <[Vec3<f64>; 3]>::try_from(p).map_err(|p| {
                        self.fail(
                            self.line(v),
                            format!(
                                "{place}, {key}: {} points given; a triangle takes 3",
                                p.len()
                            ),
                        )
                    })
                };
                let vertices = match &t.vertices {
                    Some(v) => three(v, "vertices")?,
                    None => {
                        return Err(self.fail(
                            item.line,
                            format!("{place}: a triangle needs vertices = [[x, y, z], x 3]"),
                        ));
                    }
                };
                let normals = t
                    .normals
                    .as_ref()
                    .map(|n| three(n, "normals"))
                    .transpose()?;
                ShapeSpec::Triangle { vertices, normals }
            }
            _ => {
                let vertices = match &t.vertices {
                    Some(v) => self.points(v, &format!("{place}, vertices"))?,
                    None => {
                        return Err(self.fail(
                            item.line,
                            format!("{place}: a polygon needs vertices = [[x, y, z], ...]"),
                        ));
                    }
                };
                let rule = match t.rule.as_ref().map(|r| r.get_ref().as_str()) {
                    None | Some("nonzero") => FillRule::NonZero,
                    Some("evenodd") => FillRule::EvenOdd,
                    Some("convex") => FillRule::Convex,
                    Some(other) => {
                        return Err(self.fail(
                            item.field("rule"),
                            format!(
                                "{place}, rule: unknown rule `{other}`, expected \"nonzero\" \
                                 (winding number), \"evenodd\" (crossings) or \"convex\" \
                                 (half-planes)"
                            ),
                        ));
                    }
                };
                vertex_arrays.push(vertices);
                ShapeSpec::Polygon {
                    vertices: vertex_arrays.len() - 1,
                    rule,
                }
            }
        };
        let transform = match &t.transform {
            Some(steps) => self.transform(steps, &place)?,
            None => None,
        };
        Ok((
            ObjectSpec {
                shape,
                transform,
                material,
            },
            item,
        ))
    }

    /// The steps composed in order (the first applies to the shape first); `None` for an
    /// empty list.
    fn transform(
        &self,
        steps: &Spanned<Vec<Spanned<StepTable>>>,
        place: &str,
    ) -> Result<Option<geom::Transform<f64>>, SceneFileError> {
        use glam::{DAffine3, DMat3, DVec3};
        if steps.get_ref().is_empty() {
            return Ok(None);
        }
        let dvec = |v: Vec3<f64>| DVec3::new(v.x, v.y, v.z);
        let mut total = DAffine3::IDENTITY;
        for (i, step) in steps.get_ref().iter().enumerate() {
            let s = step.get_ref();
            let line = self.line(step);
            let given: Vec<&str> = [
                ("scale", s.scale.is_some()),
                ("rotate", s.rotate.is_some()),
                ("translate", s.translate.is_some()),
                ("matrix", s.matrix.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(k, _)| *k)
            .collect();
            let step_place = |name: &str| format!("{place}, transform {} ({name})", i + 1);
            let name = match given.as_slice() {
                [one] => *one,
                _ => {
                    return Err(self.fail(
                        line,
                        format!(
                            "{place}, transform {}: each step is one of {{ scale = .. }}, \
                             {{ rotate = .. }}, {{ translate = .. }}, {{ matrix = .. }}; this \
                             one has {}",
                            i + 1,
                            if given.is_empty() {
                                "none".to_owned()
                            } else {
                                given.join(" and ")
                            }
                        ),
                    ));
                }
            };
            let here = step_place(name);
            let affine = if let Some(scale) = &s.scale {
                let line = self.line(scale);
                let bad = || {
                    self.fail(
                        line,
                        format!("{here}: takes a number (uniform) or 3 numbers (x, y, z)"),
                    )
                };
                let as_number = |v: &toml::Value| match v {
                    toml::Value::Integer(i) => Some(*i as f64),
                    toml::Value::Float(f) => Some(*f),
                    _ => None,
                };
                let factors = match scale.get_ref() {
                    toml::Value::Array(a) if a.len() == 3 => {
                        let f: Option<Vec<f64>> = a.iter().map(as_number).collect();
                        let f = f.ok_or_else(bad)?;
                        DVec3::new(f[0], f[1], f[2])
                    }
                    v => DVec3::splat(as_number(v).ok_or_else(bad)?),
                };
                if !factors.is_finite() {
                    return Err(self.fail(line, format!("{here}: the factors must be finite")));
                }
                DAffine3::from_scale(factors)
            } else if let Some(rotate) = &s.rotate {
                let r = rotate.get_ref();
                let axis = self.point(&r.axis, &format!("{here}, axis"))?;
                let degrees = self.number(&r.degrees, &format!("{here}, degrees"))?;
                let Some(axis) = dvec(axis).try_normalize() else {
                    return Err(self.fail(
                        self.line(&r.axis),
                        format!("{here}, axis: must not be zero"),
                    ));
                };
                DAffine3::from_axis_angle(axis, degrees.to_radians())
            } else if let Some(translate) = &s.translate {
                DAffine3::from_translation(dvec(self.point(translate, &here)?))
            } else if let Some(matrix) = &s.matrix {
                let rows = matrix.get_ref();
                if rows.len() != 3 {
                    return Err(self.fail(
                        self.line(matrix),
                        format!(
                            "{here}: {} rows given; it takes 3 rows of 4 numbers ([m00, m01, \
                             m02, tx], ...; the fourth row of the 4x4 matrix is 0 0 0 1)",
                            rows.len()
                        ),
                    ));
                }
                let mut m = [[0.0; 4]; 3];
                for (r, (row, out)) in rows.iter().zip(&mut m).enumerate() {
                    *out = self.numbers(
                        row,
                        &format!("{here}, row {}", r + 1),
                        ["m0", "m1", "m2", "translation"],
                    )?;
                }
                DAffine3::from_mat3_translation(
                    DMat3::from_cols(
                        DVec3::new(m[0][0], m[1][0], m[2][0]),
                        DVec3::new(m[0][1], m[1][1], m[2][1]),
                        DVec3::new(m[0][2], m[1][2], m[2][2]),
                    ),
                    DVec3::new(m[0][3], m[1][3], m[2][3]),
                )
            } else {
                unreachable!("one step kind was checked to be given")
            };
            if let Err(e) = geom::Transform::try_from_glam(affine) {
                return Err(self.fail(line, format!("{here}: {}", e.reason())));
            }
            total = affine * total;
        }
        geom::Transform::try_from_glam(total)
            .map(Some)
            .map_err(|e| {
                self.fail(
                    self.line(steps),
                    format!("{place}, transform: {}", e.reason()),
                )
            })
    }
}

/// A toml error as a [`SceneFileError`]: its line, and its message prefixed with where in
/// the scene it is (`object 2, radius: ...`, `render.depth: ...`).
fn toml_error(path: &Path, text: &str, error: toml::de::Error) -> SceneFileError {
    let span = error.span();
    let line = span.as_ref().map(|s| line_of(text, s.start));
    let mut message = plain_words(error.message().trim_end());
    if let Some(keys) = key_path(error) {
        let mut parts = keys.splitn(2, '.');
        let first = parts.next().unwrap_or_default();
        let rest = parts.next();
        let place = match (first, span) {
            ("material" | "light" | "object", Some(span)) => {
                match (entry_number(text, first, span.start), rest) {
                    (Some(n), Some(rest)) => format!("{first} {n}, {rest}"),
                    (Some(n), None) => format!("{first} {n}"),
                    (None, _) => keys.clone(),
                }
            }
            _ => keys.clone(),
        };
        message = format!("{place}: {message}");
    }
    if ["ambient", "background", "format", "model"]
        .iter()
        .any(|k| message.contains(&format!("unknown field `{k}`")))
    {
        message.push_str(
            " (top-level keys such as model, ambient and background must come before the \
             first [table])",
        );
    }
    SceneFileError::new(path, line, message)
}

/// Which `[[array]]` entry (1-based) byte `offset` is in.
fn entry_number(text: &str, array: &str, offset: usize) -> Option<usize> {
    let spans: ArraySpans = toml::from_str(text).ok()?;
    let entries = match array {
        "material" => &spans.material,
        "light" => &spans.light,
        _ => &spans.object,
    };
    let count = entries
        .iter()
        .take_while(|s| s.span().start <= offset)
        .count();
    (count > 0).then_some(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<WorldFile, SceneFileError> {
        parse_world_toml(Path::new("w.toml"), text)
    }

    fn error(text: &str) -> (Option<u32>, String) {
        let e = parse(text).unwrap_err();
        (e.line, e.message)
    }

    const HEAD: &str = "model = \"phong\"\n[[material]]\nname = \"m\"\n";

    #[test]
    fn an_empty_world_gets_the_defaults() {
        let w = parse("model = \"phong\"\n").unwrap();
        assert_eq!(
            (w.settings.width, w.settings.height, w.settings.depth),
            (512, 512, 5)
        );
        assert_eq!(w.settings.sampling, whitted::Sampling::Centre);
        assert_eq!(w.settings.seed, 0);
        assert_eq!(w.camera, whitted::Camera::Minray { aov_degrees: 25.0 });
        assert_eq!(w.ambient, Vec3::new(0.0, 0.0, 0.0));
        assert!(w.objects.is_empty() && w.lights.is_empty() && w.materials.is_empty());
    }

    #[test]
    fn every_key_is_read() {
        let text = r#"
format = 1
model = "phong"
ambient = [0.1, 0.2, 0.3]
background = [0.4, 0.5, 0.6]

[render]
width = 40
height = 30
depth = 7
sampling = "adaptive"
threshold = 0.1
max_depth = 4
seed = 99

[camera]
kind = "look-at"
eye = [0, -5, 1]
target = [0, 0, 1]
up = [0, 0, 1]
fov = 50
aperture = 0.1
focus_distance = 4

[[material]]
name = "glass"
color = [0.9, 0.95, 1]
ambient = 0.1
diffuse = 0.2
specular = 0.3
shininess = 7
reflection = 0.4
transmission = 0.5
ior = 1.5

[[light]]
kind = "point"
position = [1, 2, 3]
colour = [1, 0.5, 0.5]
intensity = 2

[[light]]
kind = "directional"
direction = [0, 0, -1]

[[light]]
kind = "sphere"
center = [0, 0, 9]
radius = 2
samples = 3

[[light]]
kind = "rectangle"
corner = [0, 0, 5]
edge_u = [1, 0, 0]
edge_v = [0, 1, 0]

[[object]]
shape = "sphere"
material = "glass"

[[object]]
shape = "plane"
normal = [0, 0, 1]
material = "glass"

[[object]]
shape = "cylinder"
radius = 0.5
capped = [0, 2]
material = "glass"
transform = [{ scale = 2 }, { translate = [1, 0, 0] }]

[[object]]
shape = "cone"
material = "glass"

[[object]]
shape = "box"
min = [0, 0, 0]
max = [1, 1, 1]
material = "glass"

[[object]]
shape = "triangle"
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
normals = [[0, 0, 1], [0, 0, 1], [0, 0, 1]]
material = "glass"

[[object]]
shape = "polygon"
vertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
rule = "evenodd"
material = "glass"
"#;
        let w = parse(text).unwrap();
        let s = w.settings;
        assert_eq!((s.width, s.height, s.depth, s.seed), (40, 30, 7, 99));
        assert_eq!(
            s.sampling,
            whitted::Sampling::Adaptive {
                threshold: 0.1,
                max_depth: 4
            }
        );
        assert_eq!(w.ambient, Vec3::new(0.1, 0.2, 0.3));
        assert_eq!(w.background, Vec3::new(0.4, 0.5, 0.6));
        assert_eq!(
            w.camera,
            whitted::Camera::LookAt(whitted::LookAt {
                eye: Vec3::new(0.0, -5.0, 1.0),
                target: Vec3::new(0.0, 0.0, 1.0),
                up: Vec3::new(0.0, 0.0, 1.0),
                vfov_degrees: 50.0,
                aperture: 0.1,
                focus_distance: 4.0,
            })
        );
        assert_eq!(
            w.materials,
            [NamedMaterial {
                name: "glass".to_owned(),
                material: whitted::Material {
                    colour: Vec3::new(0.9, 0.95, 1.0),
                    ambient: 0.1,
                    diffuse: 0.2,
                    specular: 0.3,
                    shininess: 7,
                    reflection: 0.4,
                    transmission: 0.5,
                    refractive_index: 1.5,
                },
            }]
        );
        assert_eq!(
            w.lights[0],
            whitted::Light::Point {
                position: Vec3::new(1.0, 2.0, 3.0),
                colour: Vec3::new(2.0, 1.0, 1.0),
            }
        );
        assert!(matches!(
            w.lights[2],
            whitted::Light::Sphere { samples: 3, .. }
        ));
        assert!(matches!(
            w.lights[3],
            whitted::Light::Rectangle { samples: 4, .. }
        ));
        let kinds: Vec<&str> = w.objects.iter().map(|o| o.shape.kind()).collect();
        assert_eq!(
            kinds,
            [
                "sphere", "plane", "cylinder", "cone", "box", "triangle", "polygon"
            ]
        );
        assert_eq!(
            w.objects[0].shape,
            ShapeSpec::Sphere {
                centre: Vec3::new(0.0, 0.0, 0.0),
                radius: 1.0
            }
        );
        assert_eq!(
            w.objects[2].shape,
            ShapeSpec::Cylinder {
                radius: 0.5,
                extent: Extent::Capped {
                    z_min: 0.0,
                    z_max: 2.0
                }
            }
        );
        // Scale by 2, then move by x + 1: local (1, 0, 0) lands at (3, 0, 0).
        let t = w.objects[2].transform.unwrap();
        assert_eq!(
            t.to_world().apply_point(Vec3::new(1.0, 0.0, 0.0)),
            Vec3::new(3.0, 0.0, 0.0)
        );
        assert_eq!(
            w.objects[3].shape,
            ShapeSpec::Cone {
                extent: Extent::Infinite
            }
        );
        assert_eq!(
            w.objects[6].shape,
            ShapeSpec::Polygon {
                vertices: 0,
                rule: FillRule::EvenOdd
            }
        );
        assert_eq!(w.vertex_arrays[0].len(), 4);
        // f32 data builds a world that validates too.
        let data = w.data::<f32>();
        assert_eq!(data.with_world(|world| world.validate()), Ok(()));
        assert_eq!(data.with_world(|world| world.objects.len()), 7);
    }

    #[test]
    fn transform_steps_apply_in_order() {
        let text = format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = [\n  \
             {{ translate = [1, 0, 0] }},\n  {{ rotate = {{ axis = [0, 0, 1], degrees = 90 }} }},\n  \
             {{ matrix = [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 5]] }},\n]\n"
        );
        let w = parse(&text).unwrap();
        let t = w.objects[0].transform.unwrap();
        // (0,0,0) -> (1,0,0) -> (0,1,0) -> (0,1,5).
        let p = t.to_world().apply_point(Vec3::new(0.0, 0.0, 0.0));
        assert!((p - Vec3::new(0.0, 1.0, 5.0)).length() < 1e-15, "{p:?}");
        let empty =
            format!("{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = []\n");
        assert_eq!(parse(&empty).unwrap().objects[0].transform, None);
    }

    #[test]
    fn unknown_shapes_lights_and_kinds_name_their_line() {
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"torus\"\nmaterial = \"m\"\n"
        ));
        assert_eq!(line, Some(5));
        assert!(
            message
                .starts_with("object 1, shape: unknown shape `torus`, expected one of \"sphere\""),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[[light]]\nkind = \"spot\"\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("light 1, kind: unknown light `spot`"),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[camera]\nkind = \"fisheye\"\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("camera, kind: unknown camera `fisheye`"),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[render]\nsampling = \"stochastic\"\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("render, sampling: unknown sampling"),
            "{message}"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"polygon\"\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\n\
             rule = \"odd\"\nmaterial = \"m\"\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.starts_with("object 1 (polygon), rule: unknown rule `odd`"),
            "{message}"
        );
    }

    #[test]
    fn unknown_and_misplaced_keys_are_errors() {
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\nradiuss = 1\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.starts_with("object 1: unknown field `radiuss`"),
            "{message}"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"box\"\nmin = [0,0,0]\nmax = [1,1,1]\nradius = 2\nmaterial = \"m\"\n"
        ));
        assert_eq!(line, Some(8));
        assert_eq!(
            message,
            "object 1 (box), radius: a box has no radius (it takes min, max)"
        );
        let (line, message) = error(
            "model = \"phong\"\n[[light]]\nkind = \"point\"\nposition = [0,0,1]\nsamples = 4\n",
        );
        assert_eq!(line, Some(5));
        assert!(
            message.starts_with("light 1 (point), samples: a point light has no samples"),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[camera]\nkind = \"minray\"\nfov = 30\n");
        assert_eq!(line, Some(4));
        assert!(
            message.starts_with("camera, fov: a minray camera has no fov"),
            "{message}"
        );
        let (line, message) =
            error("model = \"phong\"\n[render]\nsampling = \"jittered\"\nthreshold = 0.1\n");
        assert_eq!(line, Some(4));
        assert!(
            message.starts_with("render, threshold: sampling = \"jittered\" has no threshold"),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[render]\nsamples = 4\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("render, samples: give a sampling"),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[render]\nvariant = \"card\"\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("render: unknown field `variant`"),
            "{message}"
        );
        let (line, message) =
            error("model = \"phong\"\n[render]\nsize = 8\nbackground = [0, 0, 0]\n");
        assert_eq!(line, Some(4));
        assert!(
            message.contains("must come before the first [table]"),
            "{message}"
        );
    }

    #[test]
    fn missing_keys_name_the_table() {
        let (line, message) = error(&format!("{HEAD}\n[[object]]\nshape = \"sphere\"\n"));
        assert_eq!(
            (line, message.as_str()),
            (Some(5), "object 1: missing field `material`")
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"box\"\nmin = [0,0,0]\nmaterial = \"m\"\n"
        ));
        assert_eq!(line, Some(4));
        assert_eq!(message, "object 1 (box): a box needs max = [x, y, z]");
        let (line, message) = error("model = \"phong\"\n[camera]\neye = [0,0,0]\n");
        assert_eq!(line, Some(2));
        assert_eq!(message, "camera: a look-at camera needs target = [x, y, z]");
        let (line, message) =
            error("model = \"phong\"\n[[light]]\nkind = \"sphere\"\ncentre = [0,0,1]\n");
        assert_eq!(line, Some(2));
        assert_eq!(message, "light 1 (sphere): a sphere light needs radius");
    }

    #[test]
    fn materials_are_named_once_and_must_exist() {
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"gold\"\n"
        ));
        assert_eq!(line, Some(6));
        assert_eq!(
            message,
            "object 1 (sphere), material: no material is named `gold`; the file's materials \
             are `m`"
        );
        let (line, message) = error(&format!("{HEAD}\n[[material]]\nname = \"m\"\n"));
        assert_eq!(line, Some(6));
        assert_eq!(
            message,
            "material 2, name: `m` is already the name of material 1 (line 2)"
        );
        let (line, _) =
            error("model = \"phong\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n");
        assert_eq!(line, Some(4));
    }

    #[test]
    fn singular_transforms_name_the_step() {
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"cylinder\"\nmaterial = \"m\"\ntransform = [\n  \
             {{ rotate = {{ axis = [1, 0, 0], degrees = 30 }} }},\n  {{ scale = [5, 0, 5] }},\n]\n"
        ));
        assert_eq!(line, Some(9));
        assert_eq!(
            message,
            "object 1 (cylinder), transform 2 (scale): the transform is singular (it flattens \
             space: a zero scale?)"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = [{{ matrix = \
             [[1, 2, 3, 0], [2, 4, 6, 0], [0, 0, 1, 0]] }}]\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.contains("transform 1 (matrix): the transform is singular"),
            "{message}"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = [{{ scale = 2, translate = [1, 0, 0] }}]\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.contains("this one has scale and translate"),
            "{message}"
        );
        let (_, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = [{{ scale = [1, 2] }}]\n"
        ));
        assert!(
            message.contains("takes a number (uniform) or 3 numbers"),
            "{message}"
        );
        let (_, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = [{{ matrix = [[1, 0, 0, 0]] }}]\n"
        ));
        assert!(
            message.contains("1 rows given; it takes 3 rows of 4 numbers"),
            "{message}"
        );
    }

    #[test]
    fn core_validation_points_at_the_key() {
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"sphere\"\n\nradius = -1\nmaterial = \"m\"\n"
        ));
        assert_eq!(line, Some(7));
        assert_eq!(
            message,
            "object 1 (sphere), radius: sphere radius must be positive and finite"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"box\"\nmaterial = \"m\"\nmin = [0, 0, 0]\nmax = [1, -1, 1]\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.starts_with("object 1 (box), min: box needs min <= max"),
            "{message}"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"cone\"\nmaterial = \"m\"\ncapped = [1, -1]\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.starts_with("object 1 (cone), capped: "),
            "{message}"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"triangle\"\nmaterial = \"m\"\n\
             vertices = [[0, 0, 0], [1, 1, 1], [2, 2, 2]]\n"
        ));
        assert_eq!(line, Some(7));
        assert!(
            message.starts_with("object 1 (triangle), vertices: "),
            "{message}"
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"polygon\"\nmaterial = \"m\"\nrule = \"convex\"\n\
             vertices = [[0, 0, 0], [2, 0, 0], [1, 0.2, 0], [1, 2, 0]]\n"
        ));
        assert_eq!(line, Some(8));
        assert!(
            message.starts_with("object 1 (polygon), vertices: convex polygon is not convex"),
            "{message}"
        );
        let (line, message) =
            error("model = \"phong\"\n[[material]]\nname = \"m\"\nspecular = -1\n");
        assert_eq!(line, Some(4));
        assert!(
            message.starts_with("material 1 (`m`), specular: material weights"),
            "{message}"
        );
        let (line, message) =
            error("model = \"phong\"\n[[material]]\nname = \"m\"\ntransmission = 1\nior = 0\n");
        assert_eq!(line, Some(5));
        assert!(message.starts_with("material 1 (`m`), ior: "), "{message}");
        let (line, message) = error(
            "model = \"phong\"\n[[light]]\nkind = \"rectangle\"\ncorner = [0, 0, 0]\n\
             edge_u = [1, 0, 0]\nedge_v = [2, 0, 0]\n",
        );
        assert_eq!(line, Some(5));
        assert!(
            message.starts_with("light 1 (rectangle), edge_u: "),
            "{message}"
        );
        let (line, message) = error(
            "model = \"phong\"\n[[light]]\nkind = \"sphere\"\ncentre = [0, 0, 0]\nradius = 1\nsamples = 65\n",
        );
        assert_eq!(line, Some(6));
        assert!(
            message.starts_with("light 1 (sphere), samples: "),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\nambient = [0.1, nan, 0.1]\n");
        assert_eq!(
            (line, message.as_str()),
            (Some(2), "ambient green: NaN is not a finite number")
        );
        let (line, message) = error(&format!(
            "{HEAD}[[object]]\nshape = \"plane\"\nmaterial = \"m\"\nnormal = [0, 0, inf]\n"
        ));
        assert_eq!(line, Some(7));
        assert_eq!(
            message,
            "object 1 (plane), normal z: inf is not a finite number"
        );
    }

    #[test]
    fn settings_and_camera_errors_point_at_their_key() {
        assert_eq!(error("model = \"phong\"\n[render]\nsize = 0\n").0, Some(3));
        let (line, message) = error("model = \"phong\"\n[render]\ndepth = 17\n");
        assert_eq!(
            (line, message.as_str()),
            (Some(3), "depth 17: the recursion depth is limited to 16")
        );
        let (line, message) =
            error("model = \"phong\"\n[render]\nsampling = \"regular\"\nsamples = 2000\n");
        assert_eq!(line, Some(4));
        assert!(
            message.starts_with("render, samples: samples per axis"),
            "{message}"
        );
        let (line, message) =
            error("model = \"phong\"\n[render]\nsampling = \"adaptive\"\nmax_depth = 9\n");
        assert_eq!(line, Some(4));
        assert!(message.starts_with("render, max_depth: "), "{message}");
        let (line, message) =
            error("model = \"phong\"\n[camera]\neye = [0, 0, 0]\ntarget = [0, 1, 0]\nfov = 180\n");
        assert_eq!(line, Some(5));
        assert!(
            message.starts_with("camera, fov: angle of view 180"),
            "{message}"
        );
        let (line, message) = error("model = \"phong\"\n[camera]\nkind = \"minray\"\naov = 0\n");
        assert_eq!(line, Some(4));
        assert!(message.starts_with("camera, aov: "), "{message}");
        let (line, message) =
            error("model = \"phong\"\n[camera]\neye = [0, 0, 0]\ntarget = [0, 0, 0]\n");
        assert_eq!(line, Some(2));
        assert!(
            message.starts_with("camera: eye, target and up"),
            "{message}"
        );
        let (line, message) = error(
            "model = \"phong\"\n[camera]\neye = [0, 0, 0]\ntarget = [0, 1, 0]\naperture = -1\n",
        );
        assert_eq!(line, Some(5));
        assert!(message.starts_with("camera, aperture: "), "{message}");
    }

    #[test]
    fn locate_gives_lines_only_for_the_files_own_settings() {
        let w = parse("model = \"phong\"\n[render]\nsize = 16\ndepth = 3\n").unwrap();
        let e = SceneError::DepthTooLarge { depth: 3, max: 16 };
        assert_eq!(w.locate(&e).line, Some(4));
        let e = SceneError::DepthTooLarge { depth: 30, max: 16 };
        assert_eq!(w.locate(&e).line, None);
        let e = SceneError::EmptyPicture {
            width: 0,
            height: 0,
        };
        assert_eq!(w.locate(&e).line, None);
        assert_eq!(
            w.locate(&e).to_string(),
            "w.toml: picture size 0x0: both sides must be at least 1"
        );
    }

    #[test]
    fn a_classic_file_is_not_a_world() {
        let e = parse("ambient = [0, 0, 0]\n").unwrap_err();
        assert_eq!(e.line, None);
        assert!(e.message.contains("model = \"phong\""), "{e}");
    }
}
