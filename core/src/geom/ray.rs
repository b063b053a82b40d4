//! A ray: an origin and a direction, `P(t) = E + t D`.

use crate::{Real, Vec3};

/// The ray `origin + t * dir`. `dir` is unit length for rays from the camera and for
/// secondary rays in world space; a ray carried into an object's local space by its
/// transform keeps the same `t` and so its direction is in general not unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray<R> {
    /// `E`, where the ray starts.
    pub origin: Vec3<R>,
    /// `D`, where it goes.
    pub dir: Vec3<R>,
}

impl<R: Real> Ray<R> {
    /// A ray from its origin and direction.
    pub const fn new(origin: Vec3<R>, dir: Vec3<R>) -> Self {
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: R) -> Vec3<R> {
        self.origin.add_scaled(t, self.dir)
    }
}
