//! The lecture's primitives, one file each, in their own (local) coordinates.
//!
//! Every shape answers the same questions: the nearest hit of a ray with `t` strictly
//! between `t_min` and `t_max` (`intersect`), whether there is one (`hits`, the cheap path
//! for shadow rays), and a box around it (`bounds`, `None` where it is unbounded). Rays may
//! have non-unit directions (a ray carried into local space keeps its `t`), so no test
//! assumes `|D| = 1`. Normals are unit length and point outward. `docs/renderers.md` lists
//! each shape's definition and normal as the lecture gives them.
//!
//! Sphere and plane are always compiled in; each other primitive has a cargo feature
//! (`shape-cylinder`, `shape-cone`, `shape-box`, `shape-triangle`, `shape-polygon`, all on
//! by default), so firmware for one scene carries only the primitives that scene uses.

//! Sphere and plane are always compiled in; each other primitive has a cargo feature
//! (`shape-cylinder`, `shape-cone`, `shape-box`, `shape-triangle`, `shape-polygon`, all on
//! by default), so firmware for one scene carries only the primitives that scene uses
//! (`cardray analyze SCENE` prints the features; `docs/charts.md` measures the flash saved).

#[cfg(feature = "shape-box")]
mod aabox;
#[cfg(feature = "shape-cone")]
mod cone;
// The cone shares the cylinder's check of the caps.
#[cfg(any(feature = "shape-cylinder", feature = "shape-cone"))]
#[cfg_attr(not(feature = "shape-cylinder"), allow(dead_code, unreachable_pub))]
mod cylinder;
#[cfg(feature = "shape-mesh")]
mod mesh;
mod plane;
#[cfg(feature = "shape-polygon")]
mod polygon;
// Parts of it serve only the cylinder and the cone.
#[cfg_attr(
    not(all(feature = "shape-cylinder", feature = "shape-cone")),
    allow(dead_code)
)]
mod quadratic;
mod sphere;
#[cfg(feature = "shape-triangle")]
mod triangle;

/// Small constructors the shapes' unit tests share.
#[cfg(test)]
mod test_support {
    use crate::{Ray, Real, Vec3};

    /// A vector in any format from `f64` components.
    pub(super) fn v<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
        Vec3::from_f64(Vec3::new(x, y, z))
    }

    /// A ray from origin and direction tuples.
    pub(super) fn ray<R: Real>(o: (f64, f64, f64), d: (f64, f64, f64)) -> Ray<R> {
        Ray::new(v(o.0, o.1, o.2), v(d.0, d.1, d.2))
    }

    /// A `t_max` beyond every test scene.
    pub(super) fn big<R: Real>() -> R {
        R::from_f64(1e30)
    }
}

#[cfg(feature = "shape-box")]
pub use aabox::AaBox;
#[cfg(feature = "shape-cone")]
pub use cone::Cone;
#[cfg(feature = "shape-cylinder")]
pub use cylinder::Cylinder;
#[cfg(feature = "shape-mesh")]
pub use mesh::Mesh;
pub use plane::Plane;
#[cfg(feature = "shape-polygon")]
pub use polygon::{FillRule, Polygon};
pub use quadratic::solve_quadratic;
pub use sphere::Sphere;
#[cfg(feature = "shape-triangle")]
pub use triangle::Triangle;

use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// Where a ray meets a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit<R> {
    /// The ray parameter: the hit point is `ray.at(t)`.
    pub t: R,
    /// The unit normal used for shading: outward, and interpolated where the shape has
    /// vertex normals (triangles).
    pub normal: Vec3<R>,
    /// The unit geometric normal: outward, the true surface's. Secondary rays are moved
    /// off the surface along this one.
    pub geometric_normal: Vec3<R>,
}

impl<R: Real> SurfaceHit<R> {
    /// A hit whose shading and geometric normals are the same.
    pub fn new(t: R, normal: Vec3<R>) -> Self {
        Self {
            t,
            normal,
            geometric_normal: normal,
        }
    }
}

/// Whether a possibly open or capped quadric extends along z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Extent<R> {
    /// Infinite along z (the lecture's "infinite unit cylinder" and double cone).
    Infinite,
    /// Cut at `z_min` and `z_max` and closed there by flat discs.
    Capped {
        /// The lower cut.
        z_min: R,
        /// The upper cut.
        z_max: R,
    },
}

/// One of the lecture's primitives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape<'a, R> {
    /// A sphere.
    Sphere(Sphere<R>),
    /// An infinite plane.
    Plane(Plane<R>),
    /// A cylinder about the z axis.
    #[cfg(feature = "shape-cylinder")]
    Cylinder(Cylinder<R>),
    /// A double cone about the z axis.
    #[cfg(feature = "shape-cone")]
    Cone(Cone<R>),
    /// An axis-aligned box.
    #[cfg(feature = "shape-box")]
    AaBox(AaBox<R>),
    /// A triangle.
    #[cfg(feature = "shape-triangle")]
    Triangle(Triangle<R>),
    /// A planar polygon, convex or not.
    #[cfg(feature = "shape-polygon")]
    Polygon(Polygon<'a, R>),
    /// A triangle mesh (borrowed: one object per mesh, however many triangles).
    #[cfg(feature = "shape-mesh")]
    Mesh(&'a Mesh<'a, R>),
    /// Keeps the lifetime when polygons and meshes are compiled out; never constructed.
    #[cfg(not(any(feature = "shape-polygon", feature = "shape-mesh")))]
    #[doc(hidden)]
    _Borrowed(core::marker::PhantomData<&'a ()>, core::convert::Infallible),
}

/// A `match` over every compiled-in variant of [`Shape`], binding the primitive to `$s`:
/// adding a primitive is one variant and one line here.
macro_rules! each_shape {
    ($value:expr, $s:ident => $body:expr) => {
        match $value {
            Shape::Sphere($s) => $body,
            Shape::Plane($s) => $body,
            #[cfg(feature = "shape-cylinder")]
            Shape::Cylinder($s) => $body,
            #[cfg(feature = "shape-cone")]
            Shape::Cone($s) => $body,
            #[cfg(feature = "shape-box")]
            Shape::AaBox($s) => $body,
            #[cfg(feature = "shape-triangle")]
            Shape::Triangle($s) => $body,
            #[cfg(feature = "shape-polygon")]
            Shape::Polygon($s) => $body,
            #[cfg(feature = "shape-mesh")]
            Shape::Mesh($s) => $body,
            #[cfg(not(any(feature = "shape-polygon", feature = "shape-mesh")))]
            Shape::_Borrowed(_, never) => match *never {},
        }
    };
}

impl<R: Real> Shape<'_, R> {
    /// The nearest hit with `t_min < t < t_max`, if any.
    #[inline]
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        each_shape!(self, s => s.intersect(ray, t_min, t_max))
    }

    /// Whether the ray hits the shape with `t_min < t < t_max` (the cheap path for shadow
    /// rays: no normal is computed where a shape can avoid it). Only triangles, polygons and meshes
    /// have a cheaper test than their `intersect`; the others share [`Self::intersect`]'s
    /// one match, which keeps firmware smaller and faster than a match of their own `hits`
    /// (measured: 200 bytes and 5 instructions a pixel on the M4F, `primitives.toml`).
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        match self {
            #[cfg(feature = "shape-triangle")]
            Self::Triangle(s) => s.hits(ray, t_min, t_max),
            #[cfg(feature = "shape-polygon")]
            Self::Polygon(s) => s.hits(ray, t_min, t_max),
            #[cfg(feature = "shape-mesh")]
            Self::Mesh(s) => s.hits(ray, t_min, t_max),
            _ => self.intersect(ray, t_min, t_max).is_some(),
        }
    }

    /// A box around the shape in its own coordinates; `None` for the unbounded ones
    /// (planes, infinite cylinders and cones).
    pub fn bounds(&self) -> Option<Aabb<R>> {
        each_shape!(self, s => s.bounds())
    }

    /// Checks the shape's numbers; the reason names what is wrong.
    pub fn validate(&self) -> Result<(), &'static str> {
        each_shape!(self, s => s.validate())
    }
}

impl<R: Copy> Shape<'_, R> {
    /// The shape's name as scene files spell it.
    pub const fn kind(&self) -> &'static str {
        each_shape!(self, s => s.kind())
    }
}
