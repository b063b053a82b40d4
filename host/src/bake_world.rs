//! `cardray bake` for lecture scenes (`model = "phong"`): the [`cardray::whitted::World`] as
//! statics `MATERIALS`, `LIGHTS`, one `VERTICES_i` per polygon, one `MESH_i` per mesh (its
//! positions, normals and triangles, and the nodes of the structure built over them, all in
//! flash), `OBJECTS` (transforms as [`cardray::geom::Transform::from_parts`]) and `WORLD`,
//! with the [`whitted::Settings`].
//! The scene is converted with [`WorldFile::data`], exactly as `cardray render` converts it
//! (transforms inverted in `f64`, then every number rounded once to the format), and
//! checked with [`whitted::Renderer::new`].

use std::fmt::Write as _;

use cardray::accel::{self, AccelKind};
use cardray::shapes::{Extent, FillRule};
use cardray::{MAX_DEPTH, Vec3, geom, whitted};

use super::{
    ALLOW_FLOAT_LITERALS, BakeChoices, BakeJob, Head, Tail, vec_literal, write_head,
    write_static_array, write_tail,
};
use crate::accel::{Built, Choice};
use crate::formats::{Format, HostReal, Maths, with_format};
use crate::scene_file::{
    DEFAULT_MAX_DEPTH, DEFAULT_SAMPLES, DEFAULT_THRESHOLD, MeshArrays, ObjectSpec, SceneFileError,
    ShapeSpec, WorldFile,
};

/// Where a pixel's camera rays go (`--sampling`, `CARDRAY_SAMPLING`); the numbers come from
/// the scene file or `--samples`, as for `cardray render`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SamplingChoice {
    /// One ray through the pixel centre.
    Centre,
    /// N x N rays on a regular grid.
    Regular,
    /// N x N rays, each at a random place in its cell.
    Jittered,
    /// Corners first, subdivided where they differ.
    Adaptive,
}

impl SamplingChoice {
    /// The kind of `sampling`.
    pub const fn of(sampling: whitted::Sampling) -> Self {
        match sampling {
            whitted::Sampling::Centre => Self::Centre,
            whitted::Sampling::Regular { .. } => Self::Regular,
            whitted::Sampling::Jittered { .. } => Self::Jittered,
            whitted::Sampling::Adaptive { .. } => Self::Adaptive,
        }
    }

    /// The command line's name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Centre => "centre",
            Self::Regular => "regular",
            Self::Jittered => "jittered",
            Self::Adaptive => "adaptive",
        }
    }
}

impl std::str::FromStr for SamplingChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        [Self::Centre, Self::Regular, Self::Jittered, Self::Adaptive]
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                format!("unknown sampling `{s}`: known are centre, regular, jittered and adaptive")
            })
    }
}

/// What to bake a lecture scene as.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldBakeOptions {
    /// The number format of the statics.
    pub real: Format,
    /// Exact or fast maths.
    pub math: Maths,
    /// Picture size, depth, sampling and seed.
    pub settings: whitted::Settings,
}

impl WorldBakeOptions {
    /// The file's settings with `choices` applied, by `cardray render`'s rules: `--size`
    /// makes the picture square, `--samples` applies to regular and jittered sampling only
    /// and `--sampling` keeps the file's numbers where they apply.
    pub fn with_overrides(file: &WorldFile, choices: &BakeChoices) -> Result<Self, String> {
        let mut s = file.settings;
        if let Some(n) = choices.size {
            (s.width, s.height) = (n, n);
        }
        if let Some(h) = choices.height {
            s.height = h;
        }
        if let Some(d) = choices.depth {
            s.depth = d;
        }
        if let Some(seed) = choices.seed {
            s.seed = seed;
        }
        s.sampling = sampling(file.settings.sampling, choices.sampling, choices.samples)?;
        Ok(Self {
            real: choices.real,
            math: choices.math,
            settings: s,
        })
    }
}

/// The file's sampling with the sampling kind and samples per axis chosen.
fn sampling(
    file: whitted::Sampling,
    kind: Option<SamplingChoice>,
    samples: Option<u32>,
) -> Result<whitted::Sampling, String> {
    let chosen = kind.unwrap_or(SamplingChoice::of(file));
    let file_n = match file {
        whitted::Sampling::Regular { n } | whitted::Sampling::Jittered { n } => Some(n),
        _ => None,
    };
    let n = samples.or(file_n).unwrap_or(DEFAULT_SAMPLES);
    if samples.is_some() && !matches!(chosen, SamplingChoice::Regular | SamplingChoice::Jittered) {
        let hint = if kind.is_some() {
            ""
        } else {
            " (the scene's; choose another with --sampling)"
        };
        return Err(format!(
            "samples apply to regular and jittered sampling, not to {} sampling{hint}",
            chosen.name()
        ));
    }
    Ok(match chosen {
        SamplingChoice::Centre => whitted::Sampling::Centre,
        SamplingChoice::Regular => whitted::Sampling::Regular { n },
        SamplingChoice::Jittered => whitted::Sampling::Jittered { n },
        SamplingChoice::Adaptive => match file {
            whitted::Sampling::Adaptive { .. } => file,
            _ => whitted::Sampling::Adaptive {
                threshold: DEFAULT_THRESHOLD,
                max_depth: DEFAULT_MAX_DEPTH,
            },
        },
    })
}

/// `jittered 4x4`, for the report and the file's comment.
fn sampling_words(s: whitted::Sampling) -> String {
    match s {
        whitted::Sampling::Centre => "centre".to_owned(),
        whitted::Sampling::Regular { n } => format!("regular {n}x{n}"),
        whitted::Sampling::Jittered { n } => format!("jittered {n}x{n}"),
        whitted::Sampling::Adaptive {
            threshold,
            max_depth,
        } => format!("adaptive threshold {threshold} max_depth {max_depth}"),
    }
}

/// The lecture scene of `file` as Rust source, with the settings of `options`.
///
/// The world converted to `options.real` is checked with these settings as
/// [`whitted::Renderer::new`] checks it (a scene beyond a fixed-point format's range, say, is
/// refused with the object's line), so a baked file always renders.
pub fn bake_world(file: &WorldFile, options: &WorldBakeOptions) -> Result<String, SceneFileError> {
    bake_world_with_accel(file, options, file.accel)
}

/// [`bake_world`] with the structure each mesh is baked with chosen (`--accel`; the scene's
/// `[render] accel` otherwise): linear search or a BVH, the one structure a bake writes.
pub fn bake_world_with_accel(
    file: &WorldFile,
    options: &WorldBakeOptions,
    accel: Choice,
) -> Result<String, SceneFileError> {
    if options.settings.depth > MAX_DEPTH {
        // whitted::Renderer::new refuses it too; this names the limit before any conversion.
        return Err(file.locate(&cardray::SceneError::DepthTooLarge {
            depth: options.settings.depth,
            max: MAX_DEPTH,
        }));
    }
    for (i, object) in file.objects.iter().enumerate() {
        let ShapeSpec::Mesh { mesh } = object.shape else {
            continue;
        };
        let triangles = file.meshes.get(mesh).map_or(0, |m| m.triangles.len());
        let kind = accel.resolve(triangles);
        if !BAKED_STRUCTURES.contains(&kind) {
            return Err(SceneFileError {
                path: file.path.clone(),
                line: file.object_line(i),
                message: format!(
                    "object {} (mesh): a mesh bakes with the bvh structure or none, not {} \
                     (choose one with --accel)",
                    i + 1,
                    kind.name()
                ),
            });
        }
    }
    with_format(
        options.real,
        options.math,
        BakeJob::World(file, options, accel),
    )
}

/// The structures a mesh can be baked with.
const BAKED_STRUCTURES: [AccelKind; 2] = [AccelKind::None, AccelKind::Bvh];

/// Checking a scene needs no structure.
const LINEAR: Choice = Choice::Kind(cardray::accel::AccelKind::None);

/// The lecture scene of `file` in `R`.
pub(super) fn world_as<R: HostReal>(
    file: &WorldFile,
    options: &WorldBakeOptions,
    accel: Choice,
) -> Result<String, SceneFileError> {
    let data = file.data::<R>();
    let settings = options.settings;
    data.with_world(LINEAR, |world, _| {
        whitted::Renderer::new(world, &settings).map(|_| ())
    })
    .map_err(|e| file.locate(&e))?;

    let sampling_args = match settings.sampling {
        whitted::Sampling::Centre => " --sampling centre".to_owned(),
        whitted::Sampling::Regular { n } => format!(" --sampling regular --samples {n}"),
        whitted::Sampling::Jittered { n } => format!(" --sampling jittered --samples {n}"),
        whitted::Sampling::Adaptive { .. } => " --sampling adaptive".to_owned(),
    };
    let mut s = String::new();
    write_head::<R>(
        &mut s,
        &Head {
            path: &file.path,
            title: "Scene",
            renderer: "lecture renderer, phong",
            real: (options.real, options.math),
            size: (settings.width, settings.height, settings.depth),
            depth_doc: "Recursion depth (1 is camera rays only, each more one more bounce).",
            details: format!(
                "{}, seed {}",
                sampling_words(settings.sampling),
                settings.seed
            ),
            arguments: format!("{sampling_args} --seed {}", settings.seed),
        },
    );
    let sampling = match settings.sampling {
        whitted::Sampling::Centre => "cardray::whitted::Sampling::Centre".to_owned(),
        whitted::Sampling::Regular { n } => {
            format!("cardray::whitted::Sampling::Regular {{ n: {n} }}")
        }
        whitted::Sampling::Jittered { n } => {
            format!("cardray::whitted::Sampling::Jittered {{ n: {n} }}")
        }
        whitted::Sampling::Adaptive {
            threshold,
            max_depth,
        } => format!(
            "cardray::whitted::Sampling::Adaptive {{ threshold: {}, max_depth: {max_depth} }}",
            threshold.literal()
        ),
    };
    let _ = writeln!(s, "/// Picture size, depth, sampling and seed.");
    let _ = writeln!(
        s,
        "pub const SETTINGS: cardray::whitted::Settings = cardray::whitted::Settings {{\n    \
         width: WIDTH,\n    height: HEIGHT,\n    depth: DEPTH,\n    sampling: {sampling},\n    \
         seed: {},\n    first_hit: cardray::whitted::FirstHit::{:?},\n}};",
        settings.seed, settings.first_hit
    );

    // Materials, in file order (objects refer to them by index).
    let mut doc = "The materials, in file order.".to_owned();
    for (i, m) in file.materials.iter().enumerate() {
        let _ = write!(doc, "\n- {i}: `{}`", m.name.replace('`', "'"));
    }
    let materials: Vec<String> = data.materials.iter().map(material_literal).collect();
    write_static_array(
        &mut s,
        &doc,
        "MATERIALS",
        "cardray::whitted::Material<BakedReal>",
        &materials,
    );
    let lights: Vec<String> = data.lights.iter().map(light_literal).collect();
    write_static_array(
        &mut s,
        "The lights, in file order.",
        "LIGHTS",
        "cardray::whitted::Light<BakedReal>",
        &lights,
    );
    for (i, vertices) in data.vertex_arrays.iter().enumerate() {
        let vertices: Vec<String> = vertices.iter().map(|&v| vec_literal(v)).collect();
        write_static_array(
            &mut s,
            &format!("The vertices of polygon array {i}."),
            &format!("VERTICES_{i}"),
            "cardray::Vec3<BakedReal>",
            &vertices,
        );
    }
    let mut mesh_structures = Vec::new();
    for (i, mesh) in data.meshes.iter().enumerate() {
        mesh_structures.push(write_mesh(&mut s, i, mesh, accel));
    }
    let objects: Vec<String> = data.objects.iter().map(object_literal).collect();
    write_static_array(
        &mut s,
        "The objects, in file order.",
        "OBJECTS",
        "cardray::whitted::Object<'static, BakedReal>",
        &objects,
    );

    let camera = match data.camera {
        whitted::Camera::Minray { aov_degrees } => format!(
            "cardray::whitted::Camera::Minray {{ aov_degrees: {} }}",
            aov_degrees.literal()
        ),
        whitted::Camera::LookAt(c) => format!(
            "cardray::whitted::Camera::LookAt(cardray::whitted::LookAt {{\n        eye: {},\n        target: {},\n        \
             up: {},\n        vfov_degrees: {},\n        aperture: {},\n        \
             focus_distance: {},\n    }})",
            vec_literal(c.eye),
            vec_literal(c.target),
            vec_literal(c.up),
            c.vfov_degrees.literal(),
            c.aperture.literal(),
            c.focus_distance.literal()
        ),
    };
    write_tail(
        &mut s,
        &Tail {
            doc: "The world: objects, materials, lights, camera, ambient light and background.",
            scene: format!(
                "pub static WORLD: cardray::whitted::World<'static, BakedReal> = \
                 cardray::whitted::World::new(\n    &OBJECTS,\n    &MATERIALS,\n    &LIGHTS,\n    \
                 {camera},\n    {},\n    {},\n);",
                vec_literal(data.ambient),
                vec_literal(data.background)
            ),
            renderer: "cardray::whitted::Renderer",
            constructor: "new(&WORLD, &SETTINGS)",
            report: &[
                ("renderer", "phong".to_owned()),
                ("depth", settings.depth.to_string()),
                ("sampling", sampling_words(settings.sampling)),
                ("seed", settings.seed.to_string()),
                ("objects", data.objects.len().to_string()),
                ("lights", data.lights.len().to_string()),
                ("mesh_structures", mesh_structures.join(", ")),
            ],
        },
    );
    Ok(s)
}

/// Writes mesh `i`'s arrays, the structure `accel` resolves to over its triangles (built as
/// `cardray render` builds it) and `MESH_i`, which borrows them all; the structure's words
/// (`bvh, 1,933 nodes`) for the report.
fn write_mesh<R: HostReal>(
    s: &mut String,
    i: usize,
    mesh: &MeshArrays<R>,
    accel: Choice,
) -> String {
    let core_mesh = mesh.mesh();
    let mut boxes = vec![None; mesh.triangles.len()];
    core_mesh.triangle_boxes(&mut boxes);
    let kind = accel.resolve(boxes.iter().flatten().count());
    // `bake_world` refused the other kinds; a build that fails is linear search, as for
    // `cardray render`.
    let built = Built::build(kind, &boxes).unwrap_or_else(|_| Built::none());
    let vectors = |v: &[Vec3<R>]| v.iter().map(|&v| vec_literal(v)).collect::<Vec<_>>();
    write_static_array(
        s,
        &format!("Mesh {i}: its vertices."),
        &format!("MESH_{i}_POSITIONS"),
        "cardray::Vec3<BakedReal>",
        &vectors(&mesh.positions),
    );
    write_static_array(
        s,
        &format!("Mesh {i}: one normal per vertex (none: flat shading)."),
        &format!("MESH_{i}_NORMALS"),
        "cardray::Vec3<BakedReal>",
        &vectors(&mesh.normals),
    );
    let triangles: Vec<String> = mesh
        .triangles
        .iter()
        .map(|[a, b, c]| format!("[{a}, {b}, {c}]"))
        .collect();
    write_static_array(
        s,
        &format!("Mesh {i}: three vertex indices per triangle."),
        &format!("MESH_{i}_TRIANGLES"),
        "[u32; 3]",
        &triangles,
    );
    let accel_core = built.accel();
    let indices = |v: &[u32]| v.iter().map(u32::to_string).collect::<Vec<_>>();
    write_static_array(
        s,
        &format!("Mesh {i}: the triangles without a box, tested by every ray."),
        &format!("MESH_{i}_UNBOUNDED"),
        "u32",
        &indices(accel_core.unbounded),
    );
    let (structure, words) = match accel_core.structure {
        accel::Structure::Bvh(bvh) => {
            let nodes: Vec<String> = bvh
                .nodes
                .iter()
                .map(|n| {
                    format!(
                        "cardray::accel::BvhNode::new({}, {}, {})",
                        aabb_literal(&n.bounds),
                        n.first,
                        n.count
                    )
                })
                .collect();
            write_static_array(
                s,
                &format!("Mesh {i}: the BVH's nodes, the root first."),
                &format!("MESH_{i}_BVH_NODES"),
                "cardray::accel::BvhNode<BakedReal>",
                &nodes,
            );
            write_static_array(
                s,
                &format!("Mesh {i}: the BVH's triangle indices, each leaf a run of them."),
                &format!("MESH_{i}_BVH_INDICES"),
                "u32",
                &indices(bvh.indices),
            );
            (
                format!(
                    "cardray::accel::Structure::Bvh(cardray::accel::Bvh::new(\
                     &MESH_{i}_BVH_NODES, &MESH_{i}_BVH_INDICES))"
                ),
                format!("bvh, {} nodes", bvh.nodes.len()),
            )
        }
        _ => (
            "cardray::accel::Structure::None".to_owned(),
            "none".to_owned(),
        ),
    };
    let _ = writeln!(
        s,
        "/// Mesh {i}: {} triangles and their structure ({words}).",
        mesh.triangles.len()
    );
    let _ = writeln!(s, "{ALLOW_FLOAT_LITERALS}");
    let _ = writeln!(
        s,
        "pub static MESH_{i}: cardray::shapes::Mesh<'static, BakedReal> = \
         cardray::shapes::Mesh::from_parts(\n    &MESH_{i}_POSITIONS,\n    &MESH_{i}_NORMALS,\n    \
         &MESH_{i}_TRIANGLES,\n    cardray::accel::Accel::new({structure}, &MESH_{i}_UNBOUNDED),\n    \
         {},\n);",
        aabb_literal(&core_mesh.bounds)
    );
    format!("mesh {i}: {words}")
}

fn aabb_literal<R: HostReal>(b: &geom::Aabb<R>) -> String {
    format!(
        "cardray::geom::Aabb::new({}, {})",
        vec_literal(b.min),
        vec_literal(b.max)
    )
}

fn material_literal<R: HostReal>(m: &whitted::Material<R>) -> String {
    format!(
        "cardray::whitted::Material {{\n        colour: {},\n        ambient: {},\n        \
         diffuse: {},\n        specular: {},\n        shininess: {},\n        \
         reflection: {},\n        transmission: {},\n        refractive_index: {},\n    }}",
        vec_literal(m.colour),
        m.ambient.literal(),
        m.diffuse.literal(),
        m.specular.literal(),
        m.shininess,
        m.reflection.literal(),
        m.transmission.literal(),
        m.refractive_index.literal()
    )
}

fn object_literal<R: HostReal>(o: &ObjectSpec<R>) -> String {
    let transform = match &o.transform {
        None => "None".to_owned(),
        Some(t) => format!("Some({})", transform_literal(t)),
    };
    format!(
        "cardray::whitted::Object {{\n        shape: {},\n        transform: {transform},\n        \
         material: {},\n    }}",
        shape_literal(&o.shape),
        o.material
    )
}

fn light_literal<R: HostReal>(l: &whitted::Light<R>) -> String {
    match *l {
        whitted::Light::Point { position, colour } => format!(
            "cardray::whitted::Light::Point {{ position: {}, colour: {} }}",
            vec_literal(position),
            vec_literal(colour)
        ),
        whitted::Light::Directional { direction, colour } => format!(
            "cardray::whitted::Light::Directional {{ direction: {}, colour: {} }}",
            vec_literal(direction),
            vec_literal(colour)
        ),
        whitted::Light::Sphere {
            centre,
            radius,
            colour,
            samples,
        } => format!(
            "cardray::whitted::Light::Sphere {{ centre: {}, radius: {}, colour: {}, samples: {samples} }}",
            vec_literal(centre),
            radius.literal(),
            vec_literal(colour)
        ),
        whitted::Light::Rectangle {
            corner,
            edge_u,
            edge_v,
            colour,
            samples,
        } => format!(
            "cardray::whitted::Light::Rectangle {{ corner: {}, edge_u: {}, edge_v: {}, colour: {}, \
             samples: {samples} }}",
            vec_literal(corner),
            vec_literal(edge_u),
            vec_literal(edge_v),
            vec_literal(colour)
        ),
    }
}

fn extent_literal<R: HostReal>(e: &Extent<R>) -> String {
    match *e {
        Extent::Infinite => "cardray::shapes::Extent::Infinite".to_owned(),
        Extent::Capped { z_min, z_max } => format!(
            "cardray::shapes::Extent::Capped {{ z_min: {}, z_max: {} }}",
            z_min.literal(),
            z_max.literal()
        ),
    }
}

fn shape_literal<R: HostReal>(shape: &ShapeSpec<R>) -> String {
    let p = "cardray::shapes";
    match *shape {
        ShapeSpec::Sphere { centre, radius } => format!(
            "{p}::Shape::Sphere({p}::Sphere::new({}, {}))",
            vec_literal(centre),
            radius.literal()
        ),
        ShapeSpec::Plane { point, normal } => format!(
            "{p}::Shape::Plane({p}::Plane::new({}, {}))",
            vec_literal(point),
            vec_literal(normal)
        ),
        ShapeSpec::Cylinder { radius, extent } => format!(
            "{p}::Shape::Cylinder({p}::Cylinder::new({}, {}))",
            radius.literal(),
            extent_literal(&extent)
        ),
        ShapeSpec::Cone { extent } => format!(
            "{p}::Shape::Cone({p}::Cone::new({}))",
            extent_literal(&extent)
        ),
        ShapeSpec::Box { min, max } => format!(
            "{p}::Shape::AaBox({p}::AaBox::new({}, {}))",
            vec_literal(min),
            vec_literal(max)
        ),
        ShapeSpec::Triangle { vertices, normals } => {
            let three = |v: [Vec3<R>; 3]| {
                format!(
                    "[{}, {}, {}]",
                    vec_literal(v[0]),
                    vec_literal(v[1]),
                    vec_literal(v[2])
                )
            };
            let normals =
                normals.map_or_else(|| "None".to_owned(), |n| format!("Some({})", three(n)));
            format!(
                "{p}::Shape::Triangle({p}::Triangle::new({}, {normals}))",
                three(vertices)
            )
        }
        ShapeSpec::Mesh { mesh } => format!("{p}::Shape::Mesh(&MESH_{mesh})"),
        ShapeSpec::Polygon { vertices, rule } => {
            let rule = match rule {
                FillRule::Convex => "Convex",
                FillRule::NonZero => "NonZero",
                FillRule::EvenOdd => "EvenOdd",
            };
            format!(
                "{p}::Shape::Polygon({p}::Polygon::new(&VERTICES_{vertices}, {p}::FillRule::{rule}))"
            )
        }
    }
}

fn affine_literal<R: HostReal>(a: &geom::Affine<R>) -> String {
    format!(
        "cardray::geom::Affine {{ rows: [{}, {}, {}], translation: {} }}",
        vec_literal(a.rows[0]),
        vec_literal(a.rows[1]),
        vec_literal(a.rows[2]),
        vec_literal(a.translation)
    )
}

fn transform_literal<R: HostReal>(t: &geom::Transform<R>) -> String {
    let n = t.normal_rows();
    format!(
        "cardray::geom::Transform::from_parts(\n            {},\n            {},\n            [{}, {}, {}],\n        )",
        affine_literal(t.to_world()),
        affine_literal(t.to_local()),
        vec_literal(n[0]),
        vec_literal(n[1]),
        vec_literal(n[2])
    )
}
