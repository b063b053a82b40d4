//! # 13 Depth of field: a thin lens
//!
//! A pinhole camera (every example so far) sends all rays through one point, so
//! everything is sharp. A real camera has a lens of some size: only points at the *focus
//! distance* `f` are sharp, and a point nearer or farther is spread into a small disc,
//! the *circle of confusion* ("depth-of-field effects" in the lecture's list).
//!
//! The thin-lens camera makes this with the same pinhole ray, `D` through the pixel, plus
//! a random point `O` on the lens (a disc of radius `a`, the aperture, about the eye):
//!
//! ```text
//! F  = E + f D'          (the pinhole ray meets the plane of focus; D' has unit length
//!                         along the view direction)
//! ray: from O towards F  (all lens rays of a pixel meet at F)
//! ```
//!
//! Averaged over many lens points per pixel (jittered sampling, example 12), a point at
//! distance `d` is blurred over a disc of radius about `a |d - f| / d` on the plane of
//! focus, so zero at `d = f`. The example prints that radius, in pixels, for the nearest
//! and the farthest sphere in each panel.
//!
//! Panels: a pinhole (`aperture = 0`), then the lens focused on the nearest sphere, then
//! on the farthest. Read `CameraRays::ray` and `concentric_disc` in `core/src/whitted/camera.rs`
//! beside this (`whitted::LookAt { aperture, focus_distance, .. }`).
//!
//! Run: `cargo run --release --example 13-depth-of-field`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{Plane, Shape, Sphere};
use cardray::{Vec3, whitted};
use common::{BACKDROP, Res, grid, ms, render_world};

const W: u32 = 224;
const H: u32 = 168;
const VFOV: f64 = 34.0;
const APERTURE: f64 = 0.15;

const EYE: Vec3<f64> = Vec3::new(0.0, -4.0, 1.0);
const TARGET: Vec3<f64> = Vec3::new(1.1, 4.0, 0.5);

const fn ball(colour: Vec3<f64>) -> whitted::Material<f64> {
    whitted::Material {
        specular: 0.5,
        shininess: 60,
        ..whitted::Material::matte(colour)
    }
}

static MATERIALS: [whitted::Material<f64>; 6] = [
    whitted::Material::matte(Vec3::new(0.6, 0.6, 0.62)),
    ball(Vec3::new(0.9, 0.25, 0.2)),
    ball(Vec3::new(0.95, 0.65, 0.15)),
    ball(Vec3::new(0.3, 0.75, 0.3)),
    ball(Vec3::new(0.2, 0.5, 0.95)),
    ball(Vec3::new(0.65, 0.3, 0.85)),
];

/// Five spheres in a row running away from the camera, nearest first.
static SPHERES: [(Vec3<f64>, f64); 5] = [
    (Vec3::new(-0.3, -0.7, 0.4), 0.4),
    (Vec3::new(0.3, 1.5, 0.5), 0.5),
    (Vec3::new(1.45, 4.0, 0.55), 0.55),
    (Vec3::new(2.75, 7.5, 0.6), 0.6),
    (Vec3::new(4.4, 12.0, 0.7), 0.7),
];

static LIGHTS: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: Vec3::new(-3.0, -3.0, 6.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];

/// Distance from the eye to `p` along the view direction.
fn depth(p: Vec3<f64>) -> f64 {
    (p - EYE).dot((TARGET - EYE).unit())
}

fn main() -> Res {
    let mut objects = vec![whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        0,
    )];
    objects.extend(
        SPHERES
            .iter()
            .enumerate()
            .map(|(i, &(c, r))| whitted::Object::new(Shape::Sphere(Sphere::new(c, r)), i + 1)),
    );
    let (near, far) = (depth(SPHERES[0].0), depth(SPHERES[4].0));
    let lenses = [
        (0.0, near, "pinhole: all sharp".to_owned()),
        (APERTURE, near, format!("lens, focused at {near:.1}")),
        (APERTURE, far, format!("lens, focused at {far:.1}")),
    ];
    // The size of a pixel on the plane at distance 1.
    let pixel = 2.0 * (VFOV.to_radians() / 2.0).tan() / f64::from(H);
    // The blur radius, in pixels, of a point at distance d.
    let blur = |aperture: f64, f: f64, d: f64| aperture * (d - f).abs() / d / f / pixel;

    let mut panels = Vec::new();
    let mut report = Vec::new();
    for (aperture, focus, label) in lenses {
        let world = whitted::World::new(
            &objects,
            &MATERIALS,
            &LIGHTS,
            whitted::Camera::LookAt(whitted::LookAt {
                aperture,
                focus_distance: focus,
                ..whitted::LookAt::pinhole(EYE, TARGET, Vec3::new(0.0, 0.0, 1.0), VFOV)
            }),
            Vec3::new(0.2, 0.2, 0.22),
            BACKDROP,
        );
        let sampling = if aperture > 0.0 {
            whitted::Sampling::Jittered { n: 6 }
        } else {
            whitted::Sampling::Centre
        };
        let settings = whitted::Settings {
            sampling,
            seed: 7,
            ..whitted::Settings::new(W, H)
        };
        let r = render_world(&world, &settings)?;
        report.push(format!(
            "a = {aperture}, f = {focus:.1}: blur near {:.1} px, far {:.1} px, {} rays/pixel, {}",
            blur(aperture, focus, near),
            blur(aperture, focus, far),
            r.stats.samples / r.stats.pixels,
            ms(r.time)
        ));
        panels.push((r.canvas, label));
    }
    let labelled: Vec<_> = panels.iter().map(|(c, l)| (c, l.as_str())).collect();
    let path = grid(&labelled, 3).save("13-depth-of-field")?;
    println!("wrote {}: {}", path.display(), report.join("; "));
    Ok(())
}
