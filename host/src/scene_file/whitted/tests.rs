//! The lecture scene reader's tests.

use std::path::Path;

use crate::accel::Choice;
use cardray::shapes::{Extent, FillRule};
use cardray::{SceneError, Vec3, whitted};

use super::{NamedMaterial, ShapeSpec, WorldFile, parse_world_toml};
use crate::scene_file::SceneFileError;
use crate::shape_kinds::SHAPE_KINDS;

fn parse(text: &str) -> Result<WorldFile, SceneFileError> {
    parse_world_toml(Path::new("w.toml"), text)
}

fn error(text: &str) -> (Option<u32>, String) {
    let e = parse(text).unwrap_err();
    (e.line, e.message)
}

const HEAD: &str = "model = \"phong\"\n[[material]]\nname = \"m\"\n";

/// One sphere of material `m`, after [`HEAD`].
const SPHERE: &str = "[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n";

#[test]
fn a_world_of_one_sphere_gets_the_defaults() {
    let w = parse(&format!("{HEAD}{SPHERE}")).unwrap();
    assert_eq!(
        (w.settings.width, w.settings.height, w.settings.depth),
        (512, 512, 5)
    );
    assert_eq!(w.settings.sampling, whitted::Sampling::Centre);
    assert_eq!(w.settings.seed, 0);
    assert_eq!(w.camera, whitted::Camera::Minray { aov_degrees: 25.0 });
    assert_eq!(w.ambient, Vec3::new(0.0, 0.0, 0.0));
    assert!(w.lights.is_empty() && w.materials.len() == 1 && w.objects.len() == 1);
}

#[test]
fn a_world_without_objects_is_refused_at_its_end() {
    assert_eq!(
        error("model = \"phong\"\n[render]\nsize = 16\n\n[[material]]\nname = \"m\"\n\n"),
        (
            Some(6),
            "the scene has no [[object]]: it would render as the background alone (is the file \
             cut short?)"
                .to_owned()
        )
    );
    // A setting the file gets wrong is named first.
    assert_eq!(
        error("model = \"phong\"\n[render]\ndepth = 17\n").0,
        Some(3)
    );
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
    // Every kind but the mesh, which needs an OBJ file beside the scene (mesh_tests.rs).
    assert_eq!(kinds, SHAPE_KINDS.map(|k| k.name)[..SHAPE_KINDS.len() - 1]);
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
    assert_eq!(
        data.with_world(Choice::Auto, |world, _| world.validate()),
        Ok(())
    );
    assert_eq!(
        data.with_world(Choice::Auto, |world, _| world.objects.len()),
        7
    );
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
    let empty = format!("{HEAD}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ntransform = []\n");
    assert_eq!(parse(&empty).unwrap().objects[0].transform, None);
}

#[test]
fn unknown_shapes_lights_and_kinds_name_their_line() {
    let (line, message) = error(&format!(
        "{HEAD}[[object]]\nshape = \"torus\"\nmaterial = \"m\"\n"
    ));
    assert_eq!(line, Some(5));
    assert!(
        message.starts_with("object 1, shape: unknown shape `torus`, expected one of \"sphere\""),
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
    let (line, message) =
        error("model = \"phong\"\n[[light]]\nkind = \"point\"\nposition = [0,0,1]\nsamples = 4\n");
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
    let (line, message) = error("model = \"phong\"\n[render]\nsize = 8\nbackground = [0, 0, 0]\n");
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
    let (line, _) = error("model = \"phong\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n");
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
    let (line, message) = error("model = \"phong\"\n[[material]]\nname = \"m\"\nspecular = -1\n");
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
    let (line, message) =
        error("model = \"phong\"\n[camera]\neye = [0, 0, 0]\ntarget = [0, 1, 0]\naperture = -1\n");
    assert_eq!(line, Some(5));
    assert!(message.starts_with("camera, aperture: "), "{message}");
}

#[test]
fn locate_gives_lines_only_for_the_files_own_settings() {
    let text = format!(
        "model = \"phong\"\n[render]\nsize = 16\ndepth = 3\n[[material]]\nname = \"m\"\n{SPHERE}"
    );
    let w = parse(&text).unwrap();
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

#[test]
fn shape_spec_kinds_are_the_tables_and_the_cores() {
    let p = Vec3::new(0.0, 0.0, 0.0);
    let arrays = [vec![p, p, p]];
    let specs = [
        ShapeSpec::Sphere {
            centre: p,
            radius: 1.0,
        },
        ShapeSpec::Plane {
            point: p,
            normal: p,
        },
        ShapeSpec::Cylinder {
            radius: 1.0,
            extent: Extent::Infinite,
        },
        ShapeSpec::Cone {
            extent: Extent::Infinite,
        },
        ShapeSpec::Box { min: p, max: p },
        ShapeSpec::Triangle {
            vertices: [p; 3],
            normals: None,
        },
        ShapeSpec::Polygon {
            vertices: 0,
            rule: FillRule::NonZero,
        },
        ShapeSpec::Mesh { mesh: 0 },
    ];
    let triangles = [[0, 1, 2]];
    let meshes = [cardray::shapes::Mesh::new(&arrays[0], &[], &triangles)];
    assert_eq!(specs.len(), SHAPE_KINDS.len());
    for (spec, row) in specs.iter().zip(&SHAPE_KINDS) {
        assert_eq!(spec.kind(), row.name);
        assert_eq!(spec.shape(&arrays, &meshes).kind(), row.name);
    }
}
