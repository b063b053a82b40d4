//! Paul Heckbert's *minray* (1987), the business-card ray tracer: spheres, an ambient
//! colour, lights that are spheres, mirror reflection and refraction to a fixed depth.
//!
//! In `f64` with [`HitStrategy::Original`] its pictures equal the original C program's byte
//! for byte, in either of the two constant sets ([`Variant`]). A [`Scene`] borrows an array
//! of [`Sphere`]s; every constructor is a `const fn`, so a scene can be a `static`.

mod camera;
mod hit_strategy;
pub mod listing;
#[cfg(all(
    feature = "simd",
    any(
        target_feature = "sse2",
        target_feature = "neon",
        target_feature = "simd128"
    )
))]
mod packet;
mod renderer;
mod scene;
mod sphere;
mod tracer;
mod variant;

pub use camera::Camera;
pub use hit_strategy::HitStrategy;
pub use renderer::{Renderer, Settings, render};
pub use scene::{Scene, SphereBuffer};
pub use sphere::{Material, Roots, SPHERE_FIELDS, Sphere};
pub use variant::{RootRules, Variant};
