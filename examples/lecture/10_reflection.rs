//! # 10 Reflection: recursive rays
//!
//! At a mirror, the colour at `P` is what a new ray sees, fired from `P` in the mirror
//! direction: `D` reflected about the normal,
//!
//! ```text
//! D' = D - 2 (D . N) N
//! ```
//!
//! (the same reflection as the lecture's specular `R = L - 2(L . N)N`, and minray's
//! `vcomb(2*d, N, D)`). That ray is traced exactly like a ray from the eye, so it may hit
//! another mirror and reflect again: ray tracing is recursive, and the recursion stops at
//! a fixed *depth*. "Ray reflection depth" is one of the lecture's factors of running time.
//!
//! The panels render one scene at depth 1 (eye rays only: mirrors have no colour of their
//! own and are black), 2 (one bounce), 3 and 8: each extra level adds one more
//! reflection of a reflection between the two facing mirror spheres. The floor is a
//! checkerboard of `Polygon`s (example 04) on a `Plane`, and a blue wall behind the
//! camera shows only in the mirrors.
//!
//! Read `whitted::Tracer::trace` and `reflect` in `core/src/whitted/tracer.rs` beside this; the
//! mirror material is `whitted::Material::mirror()` with a little tint and a highlight
//! (`core/src/whitted/material.rs`). The example prints each depth's render time.
//!
//! Run: `cargo run --release --example 10-reflection`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{Cylinder, Extent, FillRule, Plane, Polygon, Shape, Sphere};
use cardray::{Vec3, geom, whitted};
use common::{BACKDROP, Res, dark_squares, grid, ms, render_world};

const W: u32 = 256;
const H: u32 = 192;

static MATERIALS: [whitted::Material<f64>; 6] = [
    whitted::Material::matte(Vec3::new(0.85, 0.85, 0.82)),
    whitted::Material::matte(Vec3::new(0.2, 0.22, 0.28)),
    // A mirror: 85 % reflection, slightly warm, with a highlight.
    whitted::Material {
        colour: Vec3::new(1.0, 0.95, 0.85),
        specular: 0.6,
        shininess: 80,
        reflection: 0.85,
        ..whitted::Material::mirror()
    },
    whitted::Material {
        specular: 0.4,
        shininess: 30,
        ..whitted::Material::matte(Vec3::new(0.9, 0.25, 0.2))
    },
    whitted::Material::matte(Vec3::new(0.95, 0.75, 0.2)),
    // The wall behind the camera: seen only in the mirrors.
    whitted::Material::matte(Vec3::new(0.45, 0.6, 0.85)),
];

/// Moves the cylinder back between the mirrors (a `const`: the inverse is computed at
/// compile time).
const BEHIND: geom::Transform<f64> = match geom::Transform::<f64>::try_from_rows([
    [1.0, 0.0, 0.0, 0.05],
    [0.0, 1.0, 0.0, 2.3],
    [0.0, 0.0, 1.0, 0.0],
]) {
    Ok(t) => t,
    Err(_) => panic!("a translation is invertible"),
};

static OBJECTS: [whitted::Object<'static, f64>; 6] = [
    whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        0,
    ),
    whitted::Object::new(
        Shape::Plane(Plane::new(
            Vec3::new(0.0, -14.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        )),
        5,
    ),
    whitted::Object::new(
        Shape::Sphere(Sphere::new(Vec3::new(-1.3, 0.6, 1.1), 1.1)),
        2,
    ),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(1.4, 0.9, 1.0), 1.0)), 2),
    whitted::Object::new(
        Shape::Sphere(Sphere::new(Vec3::new(0.1, -0.9, 0.45), 0.45)),
        3,
    ),
    whitted::Object::transformed(
        Shape::Cylinder(Cylinder::new(
            0.25,
            Extent::Capped {
                z_min: 0.0,
                z_max: 1.6,
            },
        )),
        BEHIND,
        4,
    ),
];

static LIGHTS: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: Vec3::new(-3.0, -4.0, 6.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];

fn main() -> Res {
    // The floor's dark squares, then the scene's objects.
    let tiles = dark_squares(12, 1.0);
    let mut objects: Vec<whitted::Object<'_, f64>> = tiles
        .iter()
        .map(|square| {
            whitted::Object::new(Shape::Polygon(Polygon::new(square, FillRule::Convex)), 1)
        })
        .collect();
    objects.extend_from_slice(&OBJECTS);
    let world = whitted::World::new(
        &objects,
        &MATERIALS,
        &LIGHTS,
        whitted::Camera::LookAt(whitted::LookAt::pinhole(
            Vec3::new(0.6, -7.0, 2.6),
            Vec3::new(0.0, 0.5, 0.8),
            Vec3::new(0.0, 0.0, 1.0),
            40.0,
        )),
        Vec3::new(0.2, 0.2, 0.22),
        BACKDROP,
    );

    let depths = [1, 2, 3, 8];
    let labels = [
        "depth 1: eye rays only",
        "depth 2: one bounce",
        "depth 3",
        "depth 8",
    ];
    let mut rendered = Vec::new();
    let mut report = Vec::new();
    for depth in depths {
        let settings = whitted::Settings {
            depth,
            ..whitted::Settings::new(W, H)
        };
        let r = render_world(&world, &settings)?;
        report.push(format!("depth {depth} {}", ms(r.time)));
        rendered.push(r);
    }
    let panels: Vec<_> = rendered
        .iter()
        .zip(labels)
        .map(|(r, l)| (&r.canvas, l))
        .collect();
    let path = grid(&panels, 2).save("10-reflection")?;
    println!(
        "wrote {}: {} objects; render times {}",
        path.display(),
        objects.len(),
        report.join(", ")
    );
    Ok(())
}
