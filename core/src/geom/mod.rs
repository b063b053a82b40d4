//! Geometry both renderers share: vectors, rays, transforms, boxes, and what happens at a
//! surface (moving a new ray's origin off it, mirror and Snell directions).

mod aabb;
mod ray;
mod surface;
mod transform;
mod vector;

pub use aabb::Aabb;
pub use ray::Ray;
pub use surface::{offset_point, reflect, refract};
pub use transform::{Affine, Transform, TransformError};
pub use vector::Vec3;

/// Whether the target has SIMD registers for [`wide`]'s vectors (SSE2, NEON, WASM simd128),
/// the one place that is decided. The packets of rays (feature `simd`:
/// `minray::packet`, `whitted::shadow_packet`) are used only then; elsewhere `wide` would
/// fall back to plain arrays, slower than one ray at a time, and every ray goes the scalar way.
#[cfg(feature = "simd")]
pub(crate) const SIMD_LANES: bool = cfg!(any(
    target_feature = "sse2",
    target_feature = "neon",
    target_feature = "simd128"
));
