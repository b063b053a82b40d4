//! # 04 Planes and polygons
//!
//! A planar polygon is its vertices `P = {v^1, ..., v^n}`. The lecture takes its normal
//! from three of them, `N = (v^n - v^1) x (v^2 - v^1)`, and its plane as
//! `N . (p - v^1) = 0` (ζ). Putting the ray `p = E + tD` into the plane equation:
//!
//! ```text
//! N . (E + tD - v^1) = 0   =>   t = ((N . v^1) - (N . E)) / (N . D)
//! ```
//!
//! (no hit when `N . D = 0`: the ray runs parallel to the plane). Hitting the polygon is
//! hitting its plane and then asking whether the point `E + tD` lies inside the polygon:
//! the subject of example 05.
//!
//! The left panel is that formula evaluated by this example, for a floor `z = 0` (checked
//! by the hit point's `floor(x) + floor(y)`, to show `E + tD` really lands on the plane)
//! and for the planes of two polygons, keeping the points `Polygon::contains` accepts. The
//! right panel is the same scene through the core's renderer: `Plane` (read
//! `core/src/shapes/plane.rs`) and `Polygon` (`core/src/shapes/polygon.rs`), a convex
//! hexagon (`FillRule::Convex`) and a non-convex arrow (`FillRule::NonZero`).
//!
//! The core computes `N` by Newell's method (every vertex, not three) and orients it by
//! the right-hand rule, so for counter-clockwise vertices it is *minus* the lecture's
//! `(v^n - v^1) x (v^2 - v^1)`: same plane, same `t`, opposite direction. The example prints
//! both for the hexagon.
//!
//! Run: `cargo run --release --example 04-planes-and-polygons`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{FillRule, Plane, Polygon, Shape};
use cardray::{Vec3, whitted};
use common::{BACKDROP, Canvas, Pinhole, Res, grid, mix, ms, render_world, rgb};

const W: u32 = 320;
const H: u32 = 240;

/// A point of a vertical plane through `(x0, y0)` turned `(c, s) = (cos a, sin a)` about
/// z: `u` runs along the ground, `v` up.
const fn upright(x0: f64, y0: f64, (c, s): (f64, f64), u: f64, v: f64) -> Vec3<f64> {
    Vec3::new(x0 + u * c, y0 + u * s, v)
}

/// cos and sin of the two polygons' turns (20 degrees to the left, 25 to the right).
const LEFT: (f64, f64) = (0.939_692_620_785_908_4, 0.342_020_143_325_668_7);
const RIGHT: (f64, f64) = (0.906_307_787_036_649_9, -0.422_618_261_740_699_4);

/// A regular hexagon of radius 0.9, counter-clockwise as the camera sees it.
static HEXAGON: [Vec3<f64>; 6] = [
    upright(-1.3, 0.0, LEFT, 0.9, 1.2),
    upright(-1.3, 0.0, LEFT, 0.45, 1.979_422_863_405_994_8),
    upright(-1.3, 0.0, LEFT, -0.45, 1.979_422_863_405_994_8),
    upright(-1.3, 0.0, LEFT, -0.9, 1.2),
    upright(-1.3, 0.0, LEFT, -0.45, 0.420_577_136_594_005_2),
    upright(-1.3, 0.0, LEFT, 0.45, 0.420_577_136_594_005_2),
];

/// An arrow pointing up: not convex (the notches under its head).
static ARROW: [Vec3<f64>; 7] = [
    upright(1.3, 0.2, RIGHT, -0.25, 0.0),
    upright(1.3, 0.2, RIGHT, 0.25, 0.0),
    upright(1.3, 0.2, RIGHT, 0.25, 1.1),
    upright(1.3, 0.2, RIGHT, 0.7, 1.1),
    upright(1.3, 0.2, RIGHT, 0.0, 2.0),
    upright(1.3, 0.2, RIGHT, -0.7, 1.1),
    upright(1.3, 0.2, RIGHT, -0.25, 1.1),
];

static FLOOR: Plane<f64> = Plane::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1.0));
static POLYGONS: [Polygon<'static, f64>; 2] = [
    Polygon::new(&HEXAGON, FillRule::Convex),
    Polygon::new(&ARROW, FillRule::NonZero),
];

static MATERIALS: [whitted::Material<f64>; 3] = [
    whitted::Material::matte(Vec3::new(0.6, 0.62, 0.66)),
    whitted::Material {
        specular: 0.3,
        shininess: 30,
        ..whitted::Material::matte(Vec3::new(0.2, 0.6, 0.95))
    },
    whitted::Material {
        specular: 0.3,
        shininess: 30,
        ..whitted::Material::matte(Vec3::new(0.95, 0.35, 0.3))
    },
];
static OBJECTS: [whitted::Object<'static, f64>; 3] = [
    whitted::Object::new(Shape::Plane(FLOOR), 0),
    whitted::Object::new(Shape::Polygon(POLYGONS[0]), 1),
    whitted::Object::new(Shape::Polygon(POLYGONS[1]), 2),
];
static LIGHTS: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: Vec3::new(3.0, -5.0, 6.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];

const EYE: Vec3<f64> = Vec3::new(0.0, -7.0, 3.0);
const TARGET: Vec3<f64> = Vec3::new(0.0, 0.0, 0.8);
const UP: Vec3<f64> = Vec3::new(0.0, 0.0, 1.0);
const FOV: f64 = 36.0;

static WORLD: whitted::World<'static, f64> = whitted::World::new(
    &OBJECTS,
    &MATERIALS,
    &LIGHTS,
    whitted::Camera::LookAt(whitted::LookAt::pinhole(EYE, TARGET, UP, FOV)),
    Vec3::new(0.15, 0.15, 0.17),
    BACKDROP,
);

/// The lecture's `t = ((N . v1) - (N . E)) / (N . D)`, or `None` for a parallel ray.
fn lecture_t(n: Vec3<f64>, v1: Vec3<f64>, e: Vec3<f64>, d: Vec3<f64>) -> Option<f64> {
    let n_dot_d = n.dot(d);
    (n_dot_d != 0.0).then(|| (n.dot(v1) - n.dot(e)) / n_dot_d)
}

fn main() -> Res {
    let camera = Pinhole::new(EYE, TARGET, UP, FOV, W, H);
    let colours = [Vec3::new(0.2, 0.6, 0.95), Vec3::new(0.95, 0.35, 0.3)];
    let mut worst = 0.0_f64;
    let by_formula = Canvas::from_fn(W, H, |x, y| {
        let ray = camera.ray(x, y);
        let (e, d) = (ray.origin, ray.dir);
        let mut best: Option<(f64, Vec3<f64>)> = None;
        // The floor: N = (0, 0, 1), v1 = the origin.
        if let Some(t) = lecture_t(FLOOR.normal, FLOOR.point, e, d).filter(|&t| t > 0.0) {
            let p = ray.at(t);
            let check = (p.x.floor() + p.y.floor()).rem_euclid(2.0);
            let fade = (-t / 25.0).exp();
            best = Some((
                t,
                mix(
                    BACKDROP,
                    Vec3::new(0.35, 0.37, 0.42) + Vec3::new(0.3, 0.3, 0.3) * check,
                    fade,
                ),
            ));
            if let Some(hit) = FLOOR.intersect(&ray, 0.0, f64::INFINITY) {
                worst = worst.max((hit.t - t).abs() / t);
            }
        }
        // Each polygon: its plane by the lecture's N, then the point-in-polygon test.
        for (polygon, colour) in POLYGONS.iter().zip(colours) {
            let n = polygon.lecture_normal();
            let Some(t) = lecture_t(n, polygon.vertices[0], e, d) else {
                continue;
            };
            if t > 0.0 && best.is_none_or(|(b, _)| t < b) && polygon.contains(ray.at(t)) {
                best = Some((t, colour));
            }
        }
        rgb(best.map_or(BACKDROP, |(_, c)| c))
    });

    let rendered = render_world(&WORLD, &whitted::Settings::new(W, H))?;
    let picture = grid(
        &[
            (&by_formula, "t = (N·v1 - N·E) / N·D, then inside?"),
            (&rendered.canvas, "the core: plane + 2 polygons, lit"),
        ],
        2,
    );
    let path = picture.save("04-planes-and-polygons")?;
    // A vector as text, three decimals, with -0.000 shown as 0.000.
    let show = |v: Vec3<f64>| {
        let c = |x: f64| if x.abs() < 5e-4 { 0.0 } else { x };
        format!("({:.3}, {:.3}, {:.3})", c(v.x), c(v.y), c(v.z))
    };
    println!(
        "wrote {}: floor t, lecture vs core: max relative difference {worst:.1e}; hexagon's \
         unit N: lecture's (vn-v1)x(v2-v1) {}, core's (Newell) {}; render {}",
        path.display(),
        show(POLYGONS[0].lecture_normal().unit()),
        show(POLYGONS[0].newell_normal().unit()),
        ms(rendered.time)
    );
    Ok(())
}
