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
