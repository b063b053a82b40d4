//! The lecture renderer's scenes: TOML files with `model = "phong"` (`docs/scene-format.md`,
//! "Lecture scenes"), read into a [`WorldFile`] of `f64` numbers that remembers the line of
//! every table and key; [`WorldFile::data`] converts it to any number format, and
//! [`WorldData::with_world`] lends out the [`whitted::World`] (whose polygons borrow the vertex
//! arrays). Every table refuses keys it does not know, and keys that do not apply to a shape,
//! light or camera of that kind are errors too.
//!
//! [`schema`] holds the TOML tables, [`reader`] reads them, [`transform`] composes transform
//! steps and [`locate`] turns core errors into the file's lines.

mod locate;
#[cfg(test)]
mod mesh_tests;
mod reader;
mod schema;
#[cfg(test)]
mod tests;
mod transform;

use std::path::PathBuf;

use cardray::shapes::{
    AaBox, Cone, Cylinder, Extent, FillRule, Mesh, Plane, Polygon, Shape, Sphere, Triangle,
};
use cardray::{Real, Vec3, geom, whitted};

use crate::accel::{Built, Choice};
pub use crate::obj::MeshFile;
use crate::shape_kinds::SHAPE_KINDS;
use locate::WorldLines;
pub use reader::parse_world_toml;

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

/// A lecture scene read from a file: the world's parts in `f64`, the render settings the
/// file gives, and the line of every table and key, for error messages.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldFile {
    /// The file the scene was read from (as given to the parser).
    pub path: PathBuf,
    /// Picture size, depth, sampling and seed (defaults a command line may override).
    pub settings: whitted::Settings,
    /// `[render] accel` (default `auto`; `--accel` overrides it).
    pub accel: Choice,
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
    /// The meshes objects refer to ([`ShapeSpec::Mesh`]), each OBJ file (and smoothing)
    /// read once however many objects use it.
    pub meshes: Vec<MeshFile>,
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
    /// `Mesh::new(..)` of `meshes[mesh]`, with its own structure.
    Mesh {
        /// Index of the mesh.
        mesh: usize,
    },
}

impl<R: Real> ShapeSpec<R> {
    /// The shape's name as scene files spell it: its row of [`SHAPE_KINDS`].
    pub const fn kind(&self) -> &'static str {
        let row = match self {
            Self::Sphere { .. } => 0,
            Self::Plane { .. } => 1,
            Self::Cylinder { .. } => 2,
            Self::Cone { .. } => 3,
            Self::Box { .. } => 4,
            Self::Triangle { .. } => 5,
            Self::Polygon { .. } => 6,
            Self::Mesh { .. } => 7,
        };
        SHAPE_KINDS[row].name
    }

    /// The core's shape, polygons borrowing their vertices from `vertex_arrays`, meshes
    /// referring to `meshes`.
    ///
    /// # Panics
    /// If a polygon's vertex array or a mesh index is out of range (a [`WorldData`] is
    /// always consistent).
    pub fn shape<'a>(
        &self,
        vertex_arrays: &'a [Vec<Vec3<R>>],
        meshes: &'a [Mesh<'a, R>],
    ) -> Shape<'a, R> {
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
            Self::Mesh { mesh } => Shape::Mesh(&meshes[mesh]),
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
            Self::Mesh { mesh } => ShapeSpec::Mesh { mesh },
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
    /// The meshes' arrays.
    pub meshes: Vec<MeshArrays<R>>,
    /// The objects, in file order.
    pub objects: Vec<ObjectSpec<R>>,
}

/// A mesh's arrays in number format `R` ([`MeshFile`] converted).
#[derive(Clone, Debug, PartialEq)]
pub struct MeshArrays<R> {
    /// The vertices.
    pub positions: Vec<Vec3<R>>,
    /// One normal per vertex, or none (flat shading).
    pub normals: Vec<Vec3<R>>,
    /// The triangles.
    pub triangles: Vec<[u32; 3]>,
}

impl<R: Real> MeshArrays<R> {
    /// The mesh in `R`, every number rounded once. A triangle that is sound in `f64` may
    /// round to zero area (or a normal too small for the format) in a coarser one: it is
    /// left out, as the file's zero-area ones were. One the format cannot hold at all (a
    /// vertex beyond its range) is kept, and so is one already unsound in `f64`, for the
    /// world's check to refuse with the reason.
    pub fn from_file(m: &MeshFile) -> Self {
        let positions: Vec<Vec3<R>> = m.positions.iter().copied().map(Vec3::from_f64).collect();
        let normals: Vec<Vec3<R>> = m.normals.iter().copied().map(Vec3::from_f64).collect();
        let triangles = m
            .triangles
            .iter()
            .copied()
            .filter(|&[a, b, c]| {
                let p = |i: u32| positions[i as usize];
                let t = Triangle::new([p(a), p(b), p(c)], None);
                let q = |i: u32| m.positions[i as usize];
                let sound_in_f64 = Triangle::new([q(a), q(b), q(c)], None).validate().is_ok();
                let held = t.vertices.iter().all(|v| v.is_finite());
                t.validate().is_ok() || !sound_in_f64 || !held
            })
            .collect();
        Self {
            positions,
            normals,
            triangles,
        }
    }

    /// The core's mesh over these arrays (linear search).
    pub fn mesh(&self) -> Mesh<'_, R> {
        Mesh::new(&self.positions, &self.normals, &self.triangles)
    }
}

impl<R: Real> WorldData<R> {
    /// Builds each mesh's structure over its triangles and the objects (polygons
    /// borrowing [`Self::vertex_arrays`], meshes [`Self::meshes`]), then the structure
    /// `accel` resolves to over the objects, and calls `f` with the world and what was
    /// built.
    pub fn with_world<T>(
        &self,
        accel: Choice,
        f: impl FnOnce(&whitted::World<'_, R>, &BuildReport) -> T,
    ) -> T {
        let mesh_structures: Vec<Built<R>> = self
            .meshes
            .iter()
            .map(|m| {
                let mut boxes = vec![None; m.triangles.len()];
                m.mesh().triangle_boxes(&mut boxes);
                let kind = accel.resolve(boxes.iter().flatten().count());
                Built::build(kind, &boxes).unwrap_or_else(|_| Built::none())
            })
            .collect();
        let meshes: Vec<Mesh<'_, R>> = self
            .meshes
            .iter()
            .zip(&mesh_structures)
            .map(|(m, built)| m.mesh().with_accel(built.accel()))
            .collect();
        let objects: Vec<whitted::Object<'_, R>> = self
            .objects
            .iter()
            .map(|o| whitted::Object {
                shape: o.shape.shape(&self.vertex_arrays, &meshes),
                transform: o.transform,
                material: o.material,
            })
            .collect();
        let boxes: Vec<_> = objects.iter().map(whitted::Object::bounds).collect();
        let bounded = boxes.iter().flatten().count();
        let kind = accel.resolve(bounded);
        // A structure that is not compiled in falls back to linear search: the same bytes.
        let built = Built::build(kind, &boxes).unwrap_or_else(|_| Built::none());
        let report = BuildReport {
            objects: built_report(&built, objects.len()),
            meshes: self
                .meshes
                .iter()
                .zip(&mesh_structures)
                .map(|(m, built)| built_report(built, m.triangles.len()))
                .collect(),
        };
        let world = whitted::World::new(
            &objects,
            &self.materials,
            &self.lights,
            self.camera,
            self.ambient,
            self.background,
        )
        .with_accel(built.accel());
        f(&world, &report)
    }
}

/// What [`WorldData::with_world`] built, for the render summary and `cardray analyze`.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildReport {
    /// The structure over the world's objects.
    pub objects: StructureReport,
    /// The structure inside each mesh, in the order the file first uses them.
    pub meshes: Vec<StructureReport>,
}

/// One built structure: its kind, size, memory and build time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StructureReport {
    /// The structure.
    pub kind: cardray::accel::AccelKind,
    /// Primitives it is over (bounded and unbounded).
    pub primitives: usize,
    /// Bytes of nodes and indices.
    pub memory: usize,
    /// Build time.
    pub build_time: std::time::Duration,
}

fn built_report<R: Real>(built: &Built<R>, primitives: usize) -> StructureReport {
    StructureReport {
        kind: built.kind(),
        primitives,
        memory: built.memory(),
        build_time: built.build_time,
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
            meshes: self.meshes.iter().map(MeshArrays::from_file).collect(),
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
