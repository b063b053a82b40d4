//! The lecture renderer, primitive by primitive: one object, placed by a transform with a
//! random (often degenerate) scale, rotation and translation, in one of five materials
//! (matte, mirror, glass, a sharp highlight, a mix), under point, directional and area
//! lights, at depths 1 to 6, seen through a 3 x 3 picture whose centre pixel's ray is the
//! aimed one.

use cardray::geom::Transform;
use cardray::shapes::{
    AaBox, Cone, Cylinder, Extent, FillRule, Mesh, Plane, Polygon, Shape, Sphere, Triangle,
};
use cardray::{Q16_16, Q32_32, Real, Vec3, whitted};
use glam::{DAffine3, DQuat, DVec3};
use proptest::prelude::*;

use crate::support::{MILLION, Outcome, QUICK, direction, finite, frame, half_decade, run};

const SIDE: u32 = 3;

type V = Vec3<f64>;

/// The lecture renderer's primitives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Primitive {
    Sphere,
    Plane,
    Cylinder,
    Cone,
    Box,
    Triangle,
    Polygon,
    Mesh,
}

/// How the camera's centre ray meets the object.
#[derive(Clone, Copy, Debug)]
enum Aim {
    /// From anywhere (near, far, inside) towards somewhere near the object.
    Free,
    /// Along a tangent of the surface at a point of it, in any tangent direction.
    Grazing,
    /// Along the surface's own straight line there: in a plane or face along an axis,
    /// along a cylinder's side or a cone's generator (a sphere has none: it grazes).
    Parallel,
    /// Through a vertex, along an edge or through a box's corner (quadrics: a cap's rim or
    /// the cone's apex).
    Edge,
}

/// One scene and camera.
#[derive(Clone, Debug)]
struct Case {
    /// Chooses among a primitive's forms (capped or infinite, smooth or flat normals, the
    /// polygon's fill rule and outline).
    form: u8,
    /// Scale exponents per axis, `10^(k/2)`; `uniform` uses the first for all three.
    scale: [i32; 3],
    uniform: bool,
    /// Rotation axis (two numbers for a direction) and angle in turns.
    rotation: (f64, f64, f64),
    /// Translation, `direction * 10^(k/2)`.
    shift: (f64, f64, i32),
    aim: Aim,
    /// Where on the surface (two numbers in [0, 1)).
    at: (f64, f64),
    /// Which tangent direction (a turn).
    heading: f64,
    /// The centre ray's distance from the surface point, along the normal:
    /// `side * 10^-gap` in the object's own units, `side` 0 for exactly on it.
    side: i32,
    gap: i32,
    /// How far the eye is from the aimed point, `10^(k/2)`.
    distance: i32,
    /// For free aims: the eye's direction, and the target's offset from the object.
    eye: (f64, f64),
    target: (f64, f64, f64),
    /// Vertical field of view, `10^(k/4)` degrees (at most 170).
    fov: i32,
    /// Up vector for free aims.
    up: (f64, f64),
    material: usize,
    /// Which lights, one bit each: point, directional, sphere, rectangle.
    lights: u8,
    depth: u32,
    /// Centre, jittered 2 x 2 or adaptive sampling.
    sampling: u8,
}

fn case() -> impl Strategy<Value = Case> {
    let aim = prop_oneof![
        Just(Aim::Free),
        Just(Aim::Grazing),
        Just(Aim::Parallel),
        Just(Aim::Edge)
    ];
    let unit = || 0.0..1.0f64;
    (
        (
            any::<u8>(),
            [-12..=12i32, -12..=12i32, -12..=12i32],
            any::<bool>(),
            (unit(), unit(), unit()),
            (unit(), unit(), -8..=8i32),
        ),
        (aim, (unit(), unit()), unit(), -1..=1i32, 1..=24i32),
        (
            -6..=10i32,
            (unit(), unit()),
            (unit(), unit(), unit()),
            -16..=9i32,
            (unit(), unit()),
        ),
        (0..5usize, 1..16u8, 1..=6u32, 0..6u8),
    )
        .prop_map(
            |(
                (form, scale, uniform, rotation, shift),
                (aim, at, heading, side, gap),
                (distance, eye, target, fov, up),
                (material, lights, depth, sampling),
            )| Case {
                form,
                scale,
                uniform,
                rotation,
                shift,
                aim,
                at,
                heading,
                side,
                gap,
                distance,
                eye,
                target,
                fov,
                up,
                material,
                lights,
                depth,
                sampling,
            },
        )
}

/// The polygons' outlines in the plane z = 0: a convex hexagon, a concave arrow and a
/// self-intersecting pentagram.
fn outline(form: u8) -> (Vec<V>, FillRule) {
    let ring = |n: usize, step: usize| -> Vec<V> {
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * ((i * step) % n) as f64 / n as f64;
                Vec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect()
    };
    match form % 4 {
        0 => (ring(6, 1), FillRule::Convex),
        1 => (
            [(-1.0, -1.0), (1.0, 0.0), (-1.0, 1.0), (-0.3, 0.0)]
                .iter()
                .map(|&(x, y)| Vec3::new(x, y, 0.0))
                .collect(),
            FillRule::NonZero,
        ),
        2 => (ring(5, 2), FillRule::NonZero),
        _ => (ring(5, 2), FillRule::EvenOdd),
    }
}

/// The tetrahedron the mesh tests use (as fuzz/assets/tiny.obj), with vertex normals.
const TETRA: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
const TETRA_FACES: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

/// Owned arrays the shape borrows.
struct Arrays<R> {
    vertices: Vec<Vec3<R>>,
    normals: Vec<Vec3<R>>,
    faces: Vec<[u32; 3]>,
    rule: FillRule,
}

fn arrays<R: Real>(primitive: Primitive, form: u8) -> Arrays<R> {
    match primitive {
        Primitive::Polygon => {
            let (outline, rule) = outline(form);
            Arrays {
                vertices: outline.into_iter().map(Vec3::from_f64).collect(),
                normals: Vec::new(),
                faces: Vec::new(),
                rule,
            }
        }
        Primitive::Mesh => {
            let vertices: Vec<V> = TETRA.iter().map(|&[x, y, z]| Vec3::new(x, y, z)).collect();
            let centre = Vec3::new(0.25, 0.25, 0.25);
            let normals = if form.is_multiple_of(2) {
                vertices
                    .iter()
                    .map(|&p| (p - centre).unit())
                    .map(Vec3::from_f64)
                    .collect()
            } else {
                Vec::new()
            };
            Arrays {
                vertices: vertices.into_iter().map(Vec3::from_f64).collect(),
                normals,
                faces: TETRA_FACES.to_vec(),
                rule: FillRule::Convex,
            }
        }
        _ => Arrays {
            vertices: Vec::new(),
            normals: Vec::new(),
            faces: Vec::new(),
            rule: FillRule::Convex,
        },
    }
}

fn extent<R: Real>(form: u8) -> Extent<R> {
    if form.is_multiple_of(2) {
        Extent::Capped {
            z_min: -R::ONE,
            z_max: R::ONE,
        }
    } else {
        Extent::Infinite
    }
}

const TRIANGLE: [[f64; 3]; 3] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]];

fn shape<'a, R: Real>(
    primitive: Primitive,
    form: u8,
    a: &'a Arrays<R>,
    mesh: &'a Mesh<'a, R>,
) -> Shape<'a, R> {
    let v = |p: [f64; 3]| Vec3::<R>::from_f64(Vec3::new(p[0], p[1], p[2]));
    match primitive {
        Primitive::Sphere => Shape::Sphere(Sphere::new(Vec3::ZERO, R::ONE)),
        Primitive::Plane => Shape::Plane(Plane::new(Vec3::ZERO, v([0.0, 0.0, 1.0]))),
        Primitive::Cylinder => Shape::Cylinder(Cylinder::new(R::ONE, extent(form))),
        Primitive::Cone => Shape::Cone(Cone::new(extent(form))),
        Primitive::Box => Shape::AaBox(AaBox::new(v([-1.0; 3]), v([1.0; 3]))),
        Primitive::Triangle => {
            let vertices = TRIANGLE.map(v);
            let normals = form.is_multiple_of(2).then(|| {
                [[-0.3, -0.3, 1.0], [0.3, -0.3, 1.0], [0.0, 0.4, 1.0]]
                    .map(|n| Vec3::<R>::from_f64(Vec3::new(n[0], n[1], n[2]).unit()))
            });
            Shape::Triangle(Triangle::new(vertices, normals))
        }
        Primitive::Polygon => Shape::Polygon(Polygon::new(&a.vertices, a.rule)),
        Primitive::Mesh => Shape::Mesh(mesh),
    }
}

/// An aimed point of the shape in its own coordinates: the point, the outward normal there
/// and the direction of the ray.
struct Aimed {
    point: V,
    normal: V,
    along: V,
}

fn v3(p: [f64; 3]) -> V {
    Vec3::new(p[0], p[1], p[2])
}

/// Where the centre ray goes, in the shape's coordinates (`None` for free aims).
fn aimed(primitive: Primitive, case: &Case) -> Option<Aimed> {
    let (u, w) = case.at;
    let turn = std::f64::consts::TAU;
    let z = Vec3::new(0.0, 0.0, 1.0);
    let tangent = |n: V| {
        let (a, b) = frame(n);
        a * (turn * case.heading).cos() + b * (turn * case.heading).sin()
    };
    let flat = |point: V, n: V, axis: V| Aimed {
        point,
        normal: n,
        along: match case.aim {
            Aim::Parallel => axis,
            _ => tangent(n),
        },
    };
    let edge_of = |a: V, b: V, n: V| {
        // On the edge from a to b, along it or across it through the point, in the face's plane.
        let point = a + (b - a) * u;
        let along = if w < 0.5 { (b - a).unit() } else { tangent(n) };
        Aimed {
            point,
            normal: n,
            along,
        }
    };
    Some(match (primitive, case.aim) {
        (_, Aim::Free) => return None,
        (Primitive::Sphere, _) => {
            let n = direction(u, w);
            Aimed {
                point: n,
                normal: n,
                along: tangent(n),
            }
        }
        (Primitive::Plane, Aim::Edge | Aim::Grazing | Aim::Parallel) => flat(
            Vec3::new(20.0 * u - 10.0, 20.0 * w - 10.0, 0.0),
            z,
            Vec3::new(1.0, 0.0, 0.0),
        ),
        (Primitive::Cylinder | Primitive::Cone, Aim::Edge) => {
            let a = turn * u;
            let radial = Vec3::new(a.cos(), a.sin(), 0.0);
            if primitive == Primitive::Cone && w < 0.5 {
                // Through the apex.
                Aimed {
                    point: Vec3::ZERO,
                    normal: radial,
                    along: tangent(radial),
                }
            } else {
                // The rim of the upper cap (or of z = 1 when infinite), along the rim or
                // across it.
                let point = radial + z;
                let normal = (radial + z).unit();
                Aimed {
                    point,
                    normal,
                    along: tangent(normal),
                }
            }
        }
        (Primitive::Cylinder, _) => {
            let a = turn * u;
            let radial = Vec3::new(a.cos(), a.sin(), 0.0);
            flat(radial + z * (2.0 * w - 1.0), radial, z)
        }
        (Primitive::Cone, _) => {
            let a = turn * u;
            let radial = Vec3::new(a.cos(), a.sin(), 0.0);
            let h = 2.0 * w - 1.0;
            let point = radial * h.abs() + z * h;
            let sign = if h < 0.0 { -1.0 } else { 1.0 };
            let normal = (radial - z * sign).unit();
            let generator = (radial * sign + z).unit();
            flat(point, normal, generator)
        }
        (Primitive::Box, Aim::Edge) => {
            // A corner, or a point on an edge.
            let corner = |k: u8| {
                Vec3::new(
                    if k & 1 == 0 { -1.0 } else { 1.0 },
                    if k & 2 == 0 { -1.0 } else { 1.0 },
                    if k & 4 == 0 { -1.0 } else { 1.0 },
                )
            };
            let k = (u * 8.0) as u8 % 8;
            let a = corner(k);
            let b = corner(k ^ (1 << (case.form % 3)));
            let normal = a.unit();
            edge_of(a, b, normal)
        }
        (Primitive::Box, _) => {
            let face = (u * 6.0) as usize % 6;
            let axis = face % 3;
            let sign = if face < 3 { 1.0 } else { -1.0 };
            let mut n = [0.0; 3];
            n[axis] = sign;
            let mut p = [2.0 * w - 1.0, 2.0 * (u * 6.0).fract() - 1.0, 0.0];
            p.rotate_right(axis);
            p[axis] = sign;
            let mut along = [0.0; 3];
            along[(axis + 1) % 3] = 1.0;
            flat(v3(p), v3(n), v3(along))
        }
        (Primitive::Triangle, Aim::Edge) => {
            let k = (u * 3.0) as usize % 3;
            edge_of(v3(TRIANGLE[k]), v3(TRIANGLE[(k + 1) % 3]), z)
        }
        (Primitive::Triangle, _) => {
            let (a, b) = if u + w > 1.0 {
                (1.0 - u, 1.0 - w)
            } else {
                (u, w)
            };
            let [p0, p1, p2] = TRIANGLE.map(v3);
            flat(
                p0 + (p1 - p0) * a + (p2 - p0) * b,
                z,
                Vec3::new(1.0, 0.0, 0.0),
            )
        }
        (Primitive::Polygon, Aim::Edge) => {
            let (outline, _) = outline(case.form);
            let k = (u * outline.len() as f64) as usize % outline.len();
            edge_of(outline[k], outline[(k + 1) % outline.len()], z)
        }
        (Primitive::Polygon, _) => flat(
            Vec3::new(2.4 * u - 1.2, 2.4 * w - 1.2, 0.0),
            z,
            Vec3::new(0.0, 1.0, 0.0),
        ),
        (Primitive::Mesh, aim) => {
            let face = TETRA_FACES[(u * 4.0) as usize % 4].map(|i| v3(TETRA[i as usize]));
            let n = (face[1] - face[0]).cross(face[2] - face[0]).unit();
            if matches!(aim, Aim::Edge) {
                let k = (w * 3.0) as usize % 3;
                edge_of(face[k], face[(k + 1) % 3], n)
            } else {
                let (a, b) = ((u * 4.0).fract(), w);
                let (a, b) = if a + b > 1.0 {
                    (1.0 - a, 1.0 - b)
                } else {
                    (a, b)
                };
                flat(
                    face[0] + (face[1] - face[0]) * a + (face[2] - face[0]) * b,
                    n,
                    (face[1] - face[0]).unit(),
                )
            }
        }
    })
}

/// The highlight exponent of the sharp material. It once made a Q16.16 pixel infinite: a
/// light direction normalised as `v * (1 / |v|)` is up to about 1e-3 longer than 1 at
/// distances near 100, `R.E` then exceeded 1, and its 100,000th power overflowed; the
/// tracer now keeps the cosine at most 1 (`whitted_sharp_highlight`).
const SHARP: u32 = 100_000;

fn material<R: Real>(k: usize, sharp: u32) -> whitted::Material<R> {
    let grey = Vec3::from_f64(Vec3::new(0.7, 0.6, 0.5));
    match k {
        0 => whitted::Material::matte(grey),
        1 => whitted::Material::mirror(),
        2 => whitted::Material::glass(R::from_f64(1.5)),
        3 => whitted::Material {
            specular: R::ONE,
            shininess: sharp,
            ..whitted::Material::matte(grey)
        },
        _ => whitted::Material {
            colour: grey,
            ambient: R::from_f64(0.2),
            diffuse: R::from_f64(0.5),
            specular: R::from_f64(0.5),
            shininess: 20,
            reflection: R::from_f64(0.3),
            transmission: R::from_f64(0.6),
            refractive_index: R::from_f64(1.33),
        },
    }
}

/// What the case's transform, camera and lights are in `f64`.
struct Placed {
    transform: Transform<f64>,
    eye: V,
    target: V,
    up: V,
    fov: f64,
}

fn place(primitive: Primitive, case: &Case) -> Option<Placed> {
    let s = |k: i32| half_decade(k);
    let scale = if case.uniform {
        DVec3::splat(s(case.scale[0]))
    } else {
        DVec3::new(s(case.scale[0]), s(case.scale[1]), s(case.scale[2]))
    };
    let (au, av, angle) = case.rotation;
    let axis = direction(au, av);
    let rotation = DQuat::from_axis_angle(
        DVec3::new(axis.x, axis.y, axis.z),
        std::f64::consts::TAU * angle,
    );
    let (su, sv, sk) = case.shift;
    let shift = direction(su, sv) * s(sk);
    let affine = DAffine3::from_scale_rotation_translation(
        scale,
        rotation,
        DVec3::new(shift.x, shift.y, shift.z),
    );
    let transform = Transform::try_from_glam(affine).ok()?;
    let world_point = |p: V| transform.to_world().apply_point(p);
    let world_dir = |d: V| transform.to_world().apply_linear(d);
    let distance = s(case.distance);
    let fov = 10f64.powf(f64::from(case.fov) / 4.0).min(170.0);
    match aimed(primitive, case) {
        None => {
            let centre = world_point(Vec3::ZERO);
            let eye = centre + direction(case.eye.0, case.eye.1) * distance;
            let (tu, tv, tr) = case.target;
            let target = world_point(direction(tu, tv) * (2.0 * tr));
            Some(Placed {
                transform,
                eye,
                target,
                up: direction(case.up.0, case.up.1),
                fov,
            })
        }
        Some(aimed) => {
            let gap = f64::from(case.side) * 10f64.powi(-case.gap);
            let target = world_point(aimed.point + aimed.normal * gap);
            let along = world_dir(aimed.along).try_unit()?;
            let normal = transform.normal_to_world(aimed.normal);
            Some(Placed {
                transform,
                eye: target - along * distance,
                target,
                up: normal,
                fov,
            })
        }
    }
}

fn check<R: Real>(primitive: Primitive, sharp: u32, case: Case) -> Result<Outcome, TestCaseError> {
    let Some(placed) = place(primitive, &case) else {
        return Ok(Outcome::Refused);
    };
    let v = Vec3::<R>::from_f64;
    let a = arrays::<R>(primitive, case.form);
    let mesh = Mesh::new(&a.vertices, &a.normals, &a.faces);
    let object = whitted::Object::transformed(
        shape(primitive, case.form, &a, &mesh),
        Transform::from_f64(&placed.transform),
        0,
    );
    let objects = [object];
    let materials = [material::<R>(case.material, sharp)];
    let white = v(Vec3::new(1.0, 1.0, 1.0));
    let all_lights = [
        whitted::Light::Point {
            position: v(placed.eye + placed.up * 3.0),
            colour: white,
        },
        whitted::Light::Directional {
            direction: v(Vec3::new(0.3, -0.4, -1.0)),
            colour: white * R::from_f64(0.5),
        },
        whitted::Light::Sphere {
            centre: v(placed.target + Vec3::new(2.0, 1.0, 4.0)),
            radius: R::ONE,
            colour: white * R::from_f64(0.5),
            samples: 2,
        },
        whitted::Light::Rectangle {
            corner: v(placed.eye + Vec3::new(-1.0, 0.0, 2.0)),
            edge_u: v(Vec3::new(2.0, 0.0, 0.0)),
            edge_v: v(Vec3::new(0.0, 2.0, 0.0)),
            colour: white * R::from_f64(0.5),
            samples: 2,
        },
    ];
    let lights: Vec<whitted::Light<R>> = all_lights
        .iter()
        .enumerate()
        .filter(|(i, _)| case.lights & (1 << i) != 0)
        .map(|(_, l)| *l)
        .collect();
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        v(placed.eye),
        v(placed.target),
        v(placed.up),
        placed.fov,
    ));
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        v(Vec3::new(0.1, 0.1, 0.1)),
        v(Vec3::new(0.2, 0.3, 0.5)),
    );
    let mut settings = whitted::Settings::new(SIDE, SIDE);
    settings.depth = case.depth;
    settings.sampling = match case.sampling {
        4 => whitted::Sampling::Jittered { n: 2 },
        5 => whitted::Sampling::Adaptive {
            threshold: 0.05,
            max_depth: 2,
        },
        _ => whitted::Sampling::Centre,
    };
    let Ok(renderer) = whitted::Renderer::new(&world, &settings) else {
        return Ok(Outcome::Refused);
    };
    let mut rays = 0;
    for y in 0..SIDE {
        for x in 0..SIDE {
            let (colour, samples) = renderer.radiance(x, y);
            finite(colour, (x, y))?;
            rays += u64::from(samples);
        }
    }
    Ok(Outcome::Traced(rays))
}

fn sweep<R: Real>(primitive: Primitive, sharp: u32, rays: u64) {
    run(
        &format!("whitted {primitive:?}, {}", R::NAME),
        rays,
        u64::from(SIDE * SIDE),
        case(),
        |c| check::<R>(primitive, sharp, c),
    );
}

/// Every format, `rays` camera rays each.
fn every_format(primitive: Primitive, rays: u64) {
    sweep::<f64>(primitive, SHARP, rays);
    sweep::<f32>(primitive, SHARP, rays);
    sweep::<Q16_16>(primitive, SHARP, rays);
    sweep::<Q32_32>(primitive, SHARP, rays);
}

/// The failure the sweep found (see [`SHARP`]), shrunk: a capped unit cylinder,
/// a ray along its side 0.1 inside it from 100 away, shininess 100,000 under a rectangle
/// light: the Q16.16 centre pixel was infinite (f64 was finite) until the tracer kept
/// `R.E` at most 1.
#[test]
fn whitted_sharp_highlight() {
    let case = Case {
        form: 2,
        scale: [0, 0, 0],
        uniform: false,
        rotation: (0.0, 0.339_258_815_307_274_5, 0.391_126_494_344_878_6),
        shift: (0.0, 0.0, 0),
        aim: Aim::Parallel,
        at: (0.0, 0.0),
        heading: 0.0,
        side: -1,
        gap: 1,
        distance: 4,
        eye: (0.0, 0.0),
        target: (0.0, 0.0, 0.0),
        fov: 0,
        up: (0.0, 0.0),
        material: 3,
        lights: 8,
        depth: 1,
        sampling: 0,
    };
    for sharp in [1000, SHARP] {
        let f64_result = check::<f64>(Primitive::Cylinder, sharp, case.clone());
        assert!(
            matches!(f64_result, Ok(Outcome::Traced(_))),
            "f64, shininess {sharp}"
        );
        let q16_result = check::<Q16_16>(Primitive::Cylinder, sharp, case.clone());
        assert!(
            matches!(q16_result, Ok(Outcome::Traced(_))),
            "Q16.16, shininess {sharp}: {:?}",
            q16_result.err()
        );
    }
}

macro_rules! primitive_tests {
    ($($quick:ident, $million:ident, $primitive:ident;)*) => {
        $(
            #[test]
            fn $quick() {
                every_format(Primitive::$primitive, QUICK);
            }

            #[test]
            #[ignore]
            fn $million() {
                every_format(Primitive::$primitive, MILLION);
            }
        )*
    };
}

primitive_tests! {
    whitted_sphere, whitted_sphere_million, Sphere;
    whitted_plane, whitted_plane_million, Plane;
    whitted_cylinder, whitted_cylinder_million, Cylinder;
    whitted_cone, whitted_cone_million, Cone;
    whitted_box, whitted_box_million, Box;
    whitted_triangle, whitted_triangle_million, Triangle;
    whitted_polygon, whitted_polygon_million, Polygon;
    whitted_mesh, whitted_mesh_million, Mesh;
}
