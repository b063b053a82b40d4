//! What several test files share: the lecture listing's scene (from the core), the lecture
//! renderer's ball on a floor, directions over the sphere, and a picture from any renderer.
//! Each test file that uses it says `mod common;` (the stability suite
//! `#[path = "../common/mod.rs"]`).

// Each test binary uses only part of this module.
#![allow(dead_code)]

use cardray::shapes::{Shape, Sphere};
use cardray::{PixelRenderer, Real, Rgb8, Vec3, whitted};

/// The lecture listing's five spheres and its ambient colour (`cardray::minray::listing`).
#[allow(unused_imports)]
pub(crate) use cardray::minray::listing::{AMBIENT, SPHERES as LISTING};

/// Every pixel of a renderer's picture, row by row.
pub(crate) fn pixels<P: PixelRenderer>(renderer: &P) -> Vec<Rgb8> {
    let mut out = Vec::new();
    for y in 0..renderer.height() {
        for x in 0..renderer.width() {
            out.push(renderer.pixel_and_samples(x, y).0);
        }
    }
    out
}

/// `n` directions spread evenly over the sphere (a Fibonacci lattice).
pub(crate) fn fibonacci(n: usize) -> Vec<Vec3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            Vec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// The lecture renderer's simplest scene in format `R`, `size` x `size`, depth 3: a red
/// ball (diffuse `diffuse`) with a highlight and a little mirror on a grey `floor`, under a
/// point light, seen from above the floor.
pub(crate) fn ball_on_floor<R: Real>(floor: Shape<'_, R>, diffuse: f64, size: u32) -> Vec<Rgb8> {
    let v = |x: f64, y: f64, z: f64| Vec3::from_f64(Vec3::new(x, y, z));
    let r = R::from_f64;
    let materials = [
        whitted::Material {
            ambient: r(0.2),
            ..whitted::Material::matte(v(0.6, 0.6, 0.6))
        },
        whitted::Material {
            ambient: r(0.2),
            diffuse: r(diffuse),
            specular: r(0.5),
            shininess: 20,
            reflection: r(0.2),
            ..whitted::Material::matte(v(0.9, 0.2, 0.1))
        },
    ];
    let objects = [
        whitted::Object::new(floor, 0),
        whitted::Object::new(Shape::Sphere(Sphere::new(v(0.0, 0.0, 1.0), R::ONE)), 1),
    ];
    let lights = [whitted::Light::Point {
        position: v(3.0, -3.0, 6.0),
        colour: v(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        v(0.0, -6.0, 2.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, 1.0),
        40.0,
    ));
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        v(0.2, 0.2, 0.2),
        v(0.1, 0.1, 0.3),
    );
    let settings = whitted::Settings {
        depth: 3,
        ..whitted::Settings::new(size, size)
    };
    pixels(&whitted::Renderer::new(&world, &settings).unwrap())
}
