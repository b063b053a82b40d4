//! # cardray: the business-card ray tracer, done properly
//!
//! A `no_std`, heap-free ray tracer core. This release implements Paul Heckbert's *minray*
//! (1987): spheres, an ambient colour, lights that are spheres, mirror reflection and
//! refraction to a fixed depth. In `f64` with [`HitStrategy::Original`] its pictures equal
//! the original C program's byte for byte, for either of minray's constant sets
//! ([`MinrayVariant`]).
//!
//! - Scenes are plain data: [`Scene`] borrows an array of [`Sphere`]s, and every
//!   constructor is a `const fn`, so a scene can be a `static` in flash.
//! - The renderer is generic over the number format ([`Real`]: `f64`, `f32`, the fixed-point
//!   [`Q16_16`] and [`Q32_32`], and with the `fast-math` feature `Fast<T>`, any of them with
//!   approximate square roots).
//! - Pictures leave one scanline at a time through a [`ScanlineSink`]; the row buffer is
//!   the caller's, so a 512-pixel-wide picture needs 1.5 KB of pixel memory.
//! - Recursion is bounded by [`MAX_DEPTH`]; nothing allocates, and bad scenes, settings and
//!   buffers are [`SceneError`]s, not panics.
//!
//! ```
//! use cardray::{render, FnSink, MinrayVariant, RenderSettings, Rgb8, Scene, Sphere, Vec3};
//!
//! // The lecture listing's scene.
//! static SPHERES: [Sphere<f64>; 5] = [
//!     Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
//!     Sphere::from_minray([-1., 8., -0.5, 1., 0.5, 0.2, 1., 0.7, 0.3, 0., 0.05, 1.2]),
//!     Sphere::from_minray([1., 8., -0.5, 0.1, 0.8, 0.8, 1., 0.3, 0.7, 0., 0., 1.2]),
//!     Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
//!     Sphere::from_minray([-3., -3., 12., 0.8, 1., 1., 5., 0., 0., 0., 0.5, 1.5]),
//! ];
//! static SCENE: Scene<'static, f64> = Scene::new(&SPHERES, Vec3::new(0.02, 0.02, 0.02), 25.0);
//!
//! let settings = RenderSettings::square::<f64>(32, 3, MinrayVariant::Card);
//! let mut row = [Rgb8::default(); 32];
//! let mut top_left = None;
//! render(&SCENE, &settings, &mut row, &mut FnSink(|y: u32, pixels: &[Rgb8]| {
//!     if y == 0 { top_left = Some(pixels[0]); }
//!     Ok::<(), core::convert::Infallible>(())
//! }))?;
//! // The card's background is the ambient grey: 255 * 0.02 = 5.1, printed as 5.
//! assert_eq!(top_left, Some(Rgb8::new(5, 5, 5)));
//! # Ok::<(), cardray::RenderError<core::convert::Infallible>>(())
//! ```
#![no_std]
// `deny`, not `forbid`: the one exception is `hw_sqrt`, the FPU's square root (see there).
#![deny(unsafe_code)]

mod camera;
mod classic;
#[cfg(feature = "embedded-graphics")]
mod draw_target;
mod error;
mod exact_tan;
#[cfg(feature = "fast-math")]
pub mod fast_math;
pub mod fixed;
mod hit_strategy;
#[cfg(all(target_arch = "arm", target_abi = "eabihf", not(feature = "libm-sqrt")))]
mod hw_sqrt;
mod light;
mod look_at;
mod material;
mod object;
mod ray;
mod real;
mod render;
mod sampling;
mod scene;
pub mod shapes;
mod sink;
mod sphere;
mod transform;
mod variant;
pub mod vector;
mod whitted;
mod world;
mod world_render;

pub use camera::{MAX_SIDE, MinrayCamera};
#[cfg(feature = "embedded-graphics")]
pub use draw_target::{Dither, DrawTargetSink, FromRgb8};
pub use error::{RenderError, SPHERE_FIELDS, SceneError};
#[cfg(feature = "fast-math")]
pub use fast_math::{Fast, FastMath};
pub use fixed::{Q16_16, Q32_32};
pub use hit_strategy::HitStrategy;
pub use light::{Light, MAX_LIGHT_SAMPLES};
pub use look_at::{Camera, LookAt};
pub use material::PhongMaterial;
pub use object::Object;
pub use ray::Ray;
pub use real::Real;
pub use render::{
    MAX_DEPTH, PixelRenderer, RenderSettings, RenderStats, Renderer, render, render_rows,
};
pub use sampling::{MAX_ADAPTIVE_DEPTH, MAX_SAMPLES_PER_AXIS, Sampling};
pub use scene::{Scene, SphereBuffer};
pub use sink::{FnSink, Rgb8, ScanlineSink};
pub use sphere::{Material, Sphere};
pub use transform::{Affine, Transform, TransformError};
pub use variant::{MinrayVariant, RootRules};
pub use vector::Vec3;
pub use world::{World, WorldSettings};
pub use world_render::WorldRenderer;

/// The README's Rust examples, compiled and run as doc tests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
struct ReadmeDoctests;
