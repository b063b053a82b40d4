//! The lecture listing's scene (Paul Heckbert's `minray.h`, also `examples/scenes/minray.h`):
//! a glass sphere in front of a red and a cyan sphere, lit by two big spheres behind the
//! camera. Tests, benchmarks, examples and firmware demos start from it.

use super::scene::Scene;
use super::sphere::Sphere;
use crate::Vec3;

/// The five spheres, in minray's twelve numbers each: `x y z  r g b  radius  kd ks kt kl ir`.
pub const SPHERES: [Sphere<f64>; 5] = [
    Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
    Sphere::from_minray([-1., 8., -0.5, 1., 0.5, 0.2, 1., 0.7, 0.3, 0., 0.05, 1.2]),
    Sphere::from_minray([1., 8., -0.5, 0.1, 0.8, 0.8, 1., 0.3, 0.7, 0., 0., 1.2]),
    Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
    Sphere::from_minray([-3., -3., 12., 0.8, 1., 1., 5., 0., 0., 0., 0.5, 1.5]),
];

/// The ambient light, `AMBIENT = {.02, .02, .02}`.
pub const AMBIENT: Vec3<f64> = Vec3::new(0.02, 0.02, 0.02);

/// The angle of view in degrees, `AOV 25`.
pub const AOV_DEGREES: f64 = 25.0;

/// The listing's `DEPTH 3`.
pub const DEPTH: u32 = 3;

/// The scene itself, as a `static`.
pub static SCENE: Scene<'static, f64> = Scene::new(&SPHERES, AMBIENT, AOV_DEGREES);
