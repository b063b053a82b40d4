//! The lecture's renderer: every primitive of [`crate::shapes`] under transforms, Phong
//! shading with shadow rays, recursive reflection and refraction (Whitted, 1980), point,
//! directional and area lights, supersampling and depth of field.
//!
//! A [`World`] borrows arrays of [`Object`]s, [`Material`]s and [`Light`]s and names a
//! [`Camera`]; every constructor is a `const fn`, so a world can be a `static`.

mod camera;
pub mod id_buffer;
mod light;
mod material;
mod object;
mod renderer;
mod sampling;
mod shadow_cache;
#[cfg(feature = "simd")]
mod shadow_packet;
mod tracer;
mod world;

pub use camera::{Camera, LookAt};
pub use id_buffer::{FirstHit, Footprint, IdBuffer, IdRow, RowEntry};
pub use light::{Light, MAX_LIGHT_SAMPLES};
pub use material::Material;
pub use object::Object;
pub use renderer::Renderer;
pub use sampling::{MAX_ADAPTIVE_DEPTH, MAX_SAMPLES_PER_AXIS, Sampling};
pub use world::{Settings, World};
