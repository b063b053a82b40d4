//! # 03 Hitting a cylinder: the same quadratic, without z
//!
//! The infinite unit cylinder about the z axis is `x^2 + y^2 = 1` (the lecture's δ).
//! Substituting the ray `x(t) = x_E + t x_D, y(t) = y_E + t y_D` gives
//!
//! ```text
//! t^2 (x_D^2 + y_D^2) + t (2 x_E x_D + 2 y_E y_D) + (x_E^2 + y_E^2 - 1) = 0
//! ```
//!
//! solved for `t` as for the sphere. "The cylinder is infinite; there is no z term": the
//! first panel shows the discriminant `b^2 - 4ac` per pixel, and its positive region is an
//! endless band, because nothing in the equation depends on height.
//!
//! A *capped* cylinder (the solid `x^2 + y^2 <= 1, z_min <= z <= z_max`) keeps only the
//! roots with `z_min <= z(t) <= z_max` and adds two discs: the planes `z = z_min` and
//! `z = z_max` hit at `t = (z_cap - z_E) / z_D`, kept where `x^2 + y^2 <= 1`. The nearest
//! of the (up to four) candidates wins.
//!
//! Read `core/src/shapes/cylinder.rs` beside this: `Cylinder::new(radius, Extent)`, with
//! `Extent::Infinite` or `Extent::Capped { z_min, z_max }`. The side normal is the
//! lecture's `N = (x, y, 0)`; the caps' are `∓z`. The last two panels are rendered by the
//! core's renderer (`core/src/whitted/tracer.rs`) with one light and a floor at `z = -1`. The
//! example also solves the textbook quadratic itself and prints how closely the core's
//! hits agree.
//!
//! Run: `cargo run --release --example 03-cylinder`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{Cylinder, Extent, Plane, Shape};
use cardray::{Vec3, whitted};
use common::{Canvas, Pinhole, Res, grid, ms, render_world, rgb};

const SIZE: u32 = 240;

static INFINITE: Cylinder<f64> = Cylinder::new(1.0, Extent::Infinite);
static CAPPED: Cylinder<f64> = Cylinder::new(
    1.0,
    Extent::Capped {
        z_min: -1.0,
        z_max: 1.0,
    },
);

static MATERIALS: [whitted::Material<f64>; 2] = [
    // 0: the cylinder, a glazed orange.
    whitted::Material {
        specular: 0.5,
        shininess: 40,
        ..whitted::Material::matte(Vec3::new(0.95, 0.45, 0.15))
    },
    // 1: the floor.
    whitted::Material::matte(Vec3::new(0.55, 0.57, 0.6)),
];
const FLOOR: whitted::Object<'static, f64> = whitted::Object::new(
    Shape::Plane(Plane::new(
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(0.0, 0.0, 1.0),
    )),
    1,
);
static INFINITE_SCENE: [whitted::Object<'static, f64>; 2] =
    [whitted::Object::new(Shape::Cylinder(INFINITE), 0), FLOOR];
static CAPPED_SCENE: [whitted::Object<'static, f64>; 2] =
    [whitted::Object::new(Shape::Cylinder(CAPPED), 0), FLOOR];
static LIGHTS: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: Vec3::new(2.0, -6.0, 6.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];

const EYE: Vec3<f64> = Vec3::new(4.5, -6.5, 2.5);
const TARGET: Vec3<f64> = Vec3::new(0.0, 0.0, -0.2);
const UP: Vec3<f64> = Vec3::new(0.0, 0.0, 1.0);
const FOV: f64 = 38.0;

fn world(objects: &'static [whitted::Object<'static, f64>]) -> whitted::World<'static, f64> {
    whitted::World::new(
        objects,
        &MATERIALS,
        &LIGHTS,
        whitted::Camera::LookAt(whitted::LookAt::pinhole(EYE, TARGET, UP, FOV)),
        Vec3::new(0.15, 0.15, 0.17),
        Vec3::new(0.09, 0.1, 0.13),
    )
}

fn main() -> Res {
    // Panel 1: the textbook quadratic, per pixel.
    let camera = Pinhole::new(EYE, TARGET, UP, FOV, SIZE, SIZE);
    let (mut worst, mut hits) = (0.0_f64, 0u32);
    let discriminant = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let ray = camera.ray(x, y);
        let (e, d) = (ray.origin, ray.dir);
        let a = d.x * d.x + d.y * d.y;
        let b = 2.0 * e.x * d.x + 2.0 * e.y * d.y;
        let c = e.x * e.x + e.y * e.y - 1.0;
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return rgb(Vec3::new(0.2, 0.35, 0.9) * (0.9 - (-disc).sqrt() / 8.0).max(0.15));
        }
        let t_near = (-b - disc.sqrt()) / (2.0 * a);
        if let Some(hit) = INFINITE.intersect(&ray, 0.0, f64::INFINITY) {
            hits += 1;
            worst = worst.max((hit.t - t_near).abs());
        }
        rgb(Vec3::new(1.0, 0.55, 0.15) * (0.4 + disc.sqrt() / 4.0).min(1.0))
    });

    let settings = whitted::Settings::new(SIZE, SIZE);
    let infinite = render_world(&world(&INFINITE_SCENE), &settings)?;
    let capped = render_world(&world(&CAPPED_SCENE), &settings)?;

    let picture = grid(
        &[
            (&discriminant, "b^2 - 4ac: no z term"),
            (&infinite.canvas, "x^2 + y^2 = 1"),
            (&capped.canvas, "capped: -1 ≤ z ≤ 1"),
        ],
        3,
    );
    let path = picture.save("03-cylinder")?;
    println!(
        "wrote {}: textbook vs core on {hits} hits: max |dt| = {worst:.1e}; renders {} + {}",
        path.display(),
        ms(infinite.time),
        ms(capped.time)
    );
    Ok(())
}
