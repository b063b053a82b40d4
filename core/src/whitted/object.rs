//! A scene object: a shape, where it is, and what it is made of.

use crate::geom::{Aabb, Transform};
use crate::shapes::{Shape, SurfaceHit};
use crate::{Ray, Real};

/// A shape placed in the world with a material.
///
/// Without a transform the shape's own coordinates are world coordinates (the cheap case:
/// no matrix per ray). With one, rays are carried into the shape's local space and the
/// hit's normals back, as the lecture describes (see [`Transform`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Object<'a, R> {
    /// The geometry, in local coordinates.
    pub shape: Shape<'a, R>,
    /// Local to world, if the shape is not already placed in world coordinates.
    pub transform: Option<Transform<R>>,
    /// Index into the world's materials.
    pub material: usize,
}

impl<'a, R> Object<'a, R> {
    /// An object whose shape is given in world coordinates.
    pub const fn new(shape: Shape<'a, R>, material: usize) -> Self {
        Self {
            shape,
            transform: None,
            material,
        }
    }

    /// An object placed by a local-to-world transform.
    pub const fn transformed(
        shape: Shape<'a, R>,
        transform: Transform<R>,
        material: usize,
    ) -> Self {
        Self {
            shape,
            transform: Some(transform),
            material,
        }
    }
}

impl<R: Real> Object<'_, R> {
    /// The nearest hit with `t_min < t < t_max`, normals in world coordinates.
    #[inline]
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        match &self.transform {
            None => self.shape.intersect(ray, t_min, t_max),
            Some(t) => {
                let hit = self.shape.intersect(&t.ray_to_local(ray), t_min, t_max)?;
                Some(SurfaceHit {
                    t: hit.t,
                    normal: t.normal_to_world(hit.normal),
                    geometric_normal: t.normal_to_world(hit.geometric_normal),
                })
            }
        }
    }

    /// A box around the object in world coordinates: the shape's box carried through the
    /// transform (the box of its eight transformed corners); `None` for unbounded shapes.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        let local = self.shape.bounds()?;
        Some(match &self.transform {
            None => local,
            Some(t) => local.transformed(t.to_world()),
        })
    }

    /// Whether anything of the object lies on the ray with `t_min < t < t_max`.
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        match &self.transform {
            None => self.shape.hits(ray, t_min, t_max),
            Some(t) => self.shape.hits(&t.ray_to_local(ray), t_min, t_max),
        }
    }
}
