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
//! - The renderer is generic over the number format ([`Real`]: `f64`, `f32`).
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
#![forbid(unsafe_code)]

mod camera;
mod classic;
mod error;
mod exact_tan;
mod hit_strategy;
mod real;
mod render;
mod scene;
mod sink;
mod sphere;
mod variant;
pub mod vector;

pub use camera::{MAX_SIDE, MinrayCamera};
pub use error::{RenderError, SPHERE_FIELDS, SceneError};
pub use hit_strategy::HitStrategy;
pub use real::Real;
pub use render::{MAX_DEPTH, RenderSettings, Renderer, render};
pub use scene::{Scene, SphereBuffer};
pub use sink::{FnSink, Rgb8, ScanlineSink};
pub use sphere::{Material, Sphere};
pub use variant::{MinrayVariant, RootRules};
pub use vector::Vec3;

/// The README's Rust examples, compiled and run as doc tests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
struct ReadmeDoctests;
