//! # 09 Shadows: shadow rays, hard and soft
//!
//! The lecture's illumination loop has an optional line: a light only counts at `P` "if a
//! ray from P to L_i can reach L_i". That ray is a *shadow ray*: from the hit point
//! (nudged off the surface, so it does not hit the surface it starts on) towards the
//! light, stopping at the light. If any object lies on it, `P` is in shadow and that
//! light's diffuse and specular terms are skipped.
//!
//! ```text
//! for (each light L_i):
//!     if (N . L) > 0 and not occluded(P -> L_i):
//!         diffuse += k_D (N . L);  specular += k_S (R . E)^n
//! ```
//!
//! A point light gives *hard* shadows: each point sees it or not. A real light has a size,
//! and a point near a shadow's edge sees part of it: the *penumbra* ("blurred edges" in
//! the lecture's list). The core samples area lights: `whitted::Light::Rectangle` with
//! `samples = k` sends `k x k` shadow rays per shading point to jittered points of the
//! rectangle and scales the light by the fraction that get through. Few samples make a
//! noisy penumbra; more make it smooth, at `k^2` times the shadow rays ("num shadow rays"
//! is one of the factors of the lecture's running time).
//!
//! Read `whitted::Tracer::direct` and `occluded` in `core/src/whitted/tracer.rs`, and
//! `core/src/whitted/light.rs`, beside this. The example prints each panel's render time.
//!
//! Run: `cargo run --release --example 09-shadows`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{AaBox, Cylinder, Extent, Plane, Shape, Sphere};
use cardray::{Vec3, whitted};
use common::{BACKDROP, Res, grid, ms, render_world};

const W: u32 = 256;
const H: u32 = 192;

static MATERIALS: [whitted::Material<f64>; 4] = [
    whitted::Material::matte(Vec3::new(0.75, 0.75, 0.72)),
    whitted::Material {
        specular: 0.4,
        shininess: 40,
        ..whitted::Material::matte(Vec3::new(0.9, 0.3, 0.25))
    },
    whitted::Material::matte(Vec3::new(0.3, 0.5, 0.9)),
    whitted::Material::matte(Vec3::new(0.95, 0.75, 0.25)),
];

static OBJECTS: [whitted::Object<'static, f64>; 4] = [
    whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        0,
    ),
    whitted::Object::new(
        Shape::Sphere(Sphere::new(Vec3::new(-1.1, 0.3, 0.9), 0.9)),
        1,
    ),
    whitted::Object::new(
        Shape::AaBox(AaBox::new(
            Vec3::new(0.6, -0.9, 0.0),
            Vec3::new(1.6, 0.1, 1.0),
        )),
        2,
    ),
    whitted::Object::new(
        Shape::Cylinder(Cylinder::new(
            0.3,
            Extent::Capped {
                z_min: 0.0,
                z_max: 2.2,
            },
        )),
        3,
    ),
];

const WHITE: Vec3<f64> = Vec3::new(1.0, 1.0, 1.0);
/// The light's centre; the area lights are 2 x 2 squares around it.
const CENTRE: Vec3<f64> = Vec3::new(-4.0, -2.5, 4.0);

const fn square_light(samples: u32) -> whitted::Light<f64> {
    whitted::Light::Rectangle {
        corner: Vec3::new(CENTRE.x - 1.0, CENTRE.y - 1.0, CENTRE.z),
        edge_u: Vec3::new(2.0, 0.0, 0.0),
        edge_v: Vec3::new(0.0, 2.0, 0.0),
        colour: WHITE,
        samples,
    }
}

static POINT: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: CENTRE,
    colour: WHITE,
}];
static SQUARE_2: [whitted::Light<f64>; 1] = [square_light(2)];
static SQUARE_8: [whitted::Light<f64>; 1] = [square_light(8)];

const fn world(lights: &'static [whitted::Light<f64>]) -> whitted::World<'static, f64> {
    whitted::World::new(
        &OBJECTS,
        &MATERIALS,
        lights,
        whitted::Camera::LookAt(whitted::LookAt::pinhole(
            Vec3::new(1.5, -7.5, 3.6),
            Vec3::new(0.0, 0.0, 0.6),
            Vec3::new(0.0, 0.0, 1.0),
            38.0,
        )),
        Vec3::new(0.18, 0.18, 0.2),
        BACKDROP,
    )
}

static WORLDS: [(whitted::World<'static, f64>, &str, u32); 3] = [
    (world(&POINT), "point light: hard", 1),
    (world(&SQUARE_2), "area light, 2 × 2 shadow rays", 4),
    (world(&SQUARE_8), "area light, 8 × 8 shadow rays", 64),
];

fn main() -> Res {
    let settings = whitted::Settings::new(W, H);
    let mut rendered = Vec::new();
    let mut report = Vec::new();
    for (world, _, rays) in &WORLDS {
        let r = render_world(world, &settings)?;
        report.push(format!("{rays} shadow ray(s) per hit: {}", ms(r.time)));
        rendered.push(r);
    }
    let panels: Vec<_> = rendered
        .iter()
        .zip(&WORLDS)
        .map(|(r, (_, label, _))| (&r.canvas, *label))
        .collect();
    let path = grid(&panels, 3).save("09-shadows")?;
    println!("wrote {}: {}", path.display(), report.join("; "));
    Ok(())
}
