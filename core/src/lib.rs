//! # cardray: the business-card ray tracer, done properly
//!
//! A `no_std`, heap-free ray tracer core with two renderers over one shared vocabulary:
//!
//! - [`minray`]: Paul Heckbert's business-card ray tracer (1987). In `f64` with the original
//!   hit strategy its pictures equal the original C program's byte for byte.
//! - [`whitted`]: the lecture's renderer: every primitive of [`shapes`] under transforms,
//!   Phong shading, shadows, reflection and refraction, area lights, supersampling, depth
//!   of field.
//!
//! Beside them, depending on neither: [`num`] (the number formats, [`Real`]: `f64`, `f32`,
//! the fixed-point [`Q16_16`] and [`Q32_32`], and with the `fast-math` feature `Fast<T>`),
//! [`geom`] (vectors, rays, transforms, boxes, surface offsets), [`shapes`], [`pipeline`]
//! (pixels into rows, the limits every render obeys) and [`output`] (where rows go).
//!
//! Scenes are plain data with `const fn` constructors, so they can be `static`s in flash;
//! pictures leave one scanline at a time through a [`ScanlineSink`] whose row buffer is the
//! caller's; recursion is bounded by [`MAX_DEPTH`]; nothing allocates, and bad scenes,
//! settings and buffers are [`SceneError`]s, not panics. `ARCHITECTURE.md` follows one ray.
//!
//! ```
//! use cardray::minray::{self, Scene, Settings, Variant, render};
//! use cardray::{FnSink, Rgb8};
//!
//! // The lecture listing's scene: five spheres in a `static`.
//! let scene: &Scene<'static, f64> = &minray::listing::SCENE;
//!
//! let settings = Settings::square::<f64>(32, 3, Variant::Card);
//! let mut row = [Rgb8::default(); 32];
//! let mut top_left = None;
//! render(scene, &settings, &mut row, &mut FnSink(|y: u32, pixels: &[Rgb8]| {
//!     if y == 0 { top_left = Some(pixels[0]); }
//!     Ok::<(), core::convert::Infallible>(())
//! }))?;
//! // The card's background is the ambient grey: 255 * 0.02 = 5.1, printed as 5.
//! assert_eq!(top_left, Some(Rgb8::new(5, 5, 5)));
//! # Ok::<(), cardray::RenderError<core::convert::Infallible>>(())
//! ```
#![no_std]
// `deny`, not `forbid`: the exceptions are `num::hw_sqrt`, the FPU's square root, and
// `simd::avx`, the AVX lanes chosen at run time.
#![deny(unsafe_code)]

pub mod accel;
pub mod error;
pub mod geom;
pub mod minray;
pub mod num;
pub mod observe;
pub mod output;
pub mod pipeline;
pub mod shapes;
pub mod simd;
pub mod whitted;

pub use error::{RenderError, SceneError};
pub use geom::{Ray, Vec3};
#[cfg(feature = "fast-math")]
pub use num::Fast;
pub use num::{Q16_16, Q32_32, Real};
pub use output::{FnSink, Rgb8, ScanlineSink};
pub use pipeline::{MAX_DEPTH, MAX_SIDE, PixelRenderer, RenderStats, render_rows};
pub use simd::{Simd, UnsupportedSimd};

/// The README's Rust examples, compiled and run as doc tests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
struct ReadmeDoctests;
