//! What minray's tracer tells an observer: [`Observer`].
//!
//! For one camera ray the calls come in this order, each secondary ray nested where it is
//! made:
//!
//! ```text
//! ray(Camera, ...)
//!   tested(sphere, ...) for every sphere, last to first; then nearest(...)
//!   missed(ambient) | glow(...) | hit(...)
//!   term(Glow)
//!   for each light sphere, last to first (when kd != 0): light(...), and when e > 0 its
//!     shadow ray, ray(Shadow) tested... nearest(...), then shadow(...); lights(sum);
//!     term(Diffuse)
//!   out_of_depth() | ray(Reflected, ...) ... ray_end(...) term(Reflected)
//!     then total_internal_reflection(...) or ray(Refracted, ...) ... ray_end(...),
//!     and term(Refracted)
//! ray_end(colour)
//! ```

use super::{RayKind, Silent};
use crate::minray::Roots;
use crate::{Real, Vec3};

/// One sphere tested against a ray: its roots and what the constant set made of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereTest<R> {
    /// Both roots, and whether they are real.
    pub roots: Roots<R>,
    /// Whether the near root was taken (it exceeds the set's `near_root_above`), else the far.
    pub near_taken: bool,
    /// The root taken.
    pub root: R,
    /// Whether the root counts as a hit (the set's epsilon test: `>= 1e-7` or `> 1e-5`).
    pub accepted: bool,
    /// Whether it is accepted and strictly nearer than the best so far: the new nearest.
    pub nearest: bool,
}

/// A term of a minray hit's colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Term {
    /// `kl * colour`: the sphere's own light (`0` for a sphere that is not a light).
    Glow,
    /// `kd * colour * (ambient + the lights' sum)`: the diffusely lit surface.
    Diffuse,
    /// `ks * reflected`: the mirror reflection.
    Reflected,
    /// `kt * refracted`: the transmitted ray.
    Refracted,
}

impl Term {
    /// The term's name, as `explain` prints it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Glow => "glow",
            Self::Diffuse => "diffuse",
            Self::Reflected => "reflected",
            Self::Refracted => "refracted",
        }
    }
}

/// Receives the events of minray's tracer (see the module's order). Every method has an
/// empty default; [`Silent`] implements none and is what renders use.
#[allow(unused_variables)]
pub trait Observer<R: Real> {
    /// Whether the tracer should do the work only an observer needs (both roots of every
    /// test, the shadow ray's full search). `false` only for [`Silent`].
    const ACTIVE: bool = true;

    /// A ray starts at `origin` along the unit `dir`, with `level` levels left, its own
    /// included (the camera ray has the render's depth; shadow rays, which make no rays, 0).
    #[inline(always)]
    fn ray(&self, kind: RayKind, level: u32, origin: Vec3<R>, dir: Vec3<R>) {}

    /// Sphere number `index` was tested against the current ray.
    #[inline(always)]
    fn tested(&self, index: usize, test: &SphereTest<R>) {}

    /// The current ray's nearest accepted hit: sphere and distance, or none.
    #[inline(always)]
    fn nearest(&self, hit: Option<(usize, R)>) {}

    /// The ray hit nothing: its colour is the scene's ambient colour.
    #[inline(always)]
    fn missed(&self, ambient: Vec3<R>) {}

    /// The nearest sphere is a light (`kd = ks = kt = 0`): its colour is its glow.
    #[inline(always)]
    fn glow(&self, index: usize, glow: Vec3<R>) {}

    /// The hit point, the unit normal facing the ray, whether minray's inward normal was
    /// flipped (the ray came from outside), `cos = -D.N` and the ratio of refractive
    /// indices the refracted ray uses.
    #[inline(always)]
    fn hit(&self, point: Vec3<R>, normal: Vec3<R>, flipped: bool, cos: R, eta: R) {}

    /// Light sphere `index`: `e = kl * N.L` toward it; a shadow ray follows only if `e > 0`.
    #[inline(always)]
    fn light(&self, index: usize, e: R) {}

    /// The shadow ray toward light `index` ended: whether the point sees the light (the
    /// light is the ray's nearest hit; otherwise that nearest sphere is the blocker), and
    /// the light's share `e * light colour` it added.
    #[inline(always)]
    fn shadow(&self, index: usize, seen: bool, share: Vec3<R>) {}

    /// The light at the point: the ambient colour plus the visible lights' shares.
    #[inline(always)]
    fn lights(&self, sum: Vec3<R>) {}

    /// A term of the hit's colour: its weight (`kl`, `kd`, `ks`, `kt`) and the colour it
    /// weighs (for `Diffuse`, the light filtered by the sphere's colour).
    #[inline(always)]
    fn term(&self, term: Term, weight: R, value: Vec3<R>) {}

    /// No level is left: no reflected or refracted ray is made (they would be black).
    #[inline(always)]
    fn out_of_depth(&self) {}

    /// Snell's `e = 1 - eta^2 (1 - cos^2)` is not positive: total internal reflection, and
    /// minray adds no refracted light.
    #[inline(always)]
    fn total_internal_reflection(&self, e: R) {}

    /// The ray's colour: the sum of its terms.
    #[inline(always)]
    fn ray_end(&self, colour: Vec3<R>) {}
}

impl<R: Real> Observer<R> for Silent {
    const ACTIVE: bool = false;
}

impl<R: Real, O: Observer<R>> Observer<R> for &O {
    const ACTIVE: bool = O::ACTIVE;

    fn ray(&self, kind: RayKind, level: u32, origin: Vec3<R>, dir: Vec3<R>) {
        (**self).ray(kind, level, origin, dir);
    }
    fn tested(&self, index: usize, test: &SphereTest<R>) {
        (**self).tested(index, test);
    }
    fn nearest(&self, hit: Option<(usize, R)>) {
        (**self).nearest(hit);
    }
    fn missed(&self, ambient: Vec3<R>) {
        (**self).missed(ambient);
    }
    fn glow(&self, index: usize, glow: Vec3<R>) {
        (**self).glow(index, glow);
    }
    fn hit(&self, point: Vec3<R>, normal: Vec3<R>, flipped: bool, cos: R, eta: R) {
        (**self).hit(point, normal, flipped, cos, eta);
    }
    fn light(&self, index: usize, e: R) {
        (**self).light(index, e);
    }
    fn shadow(&self, index: usize, seen: bool, share: Vec3<R>) {
        (**self).shadow(index, seen, share);
    }
    fn lights(&self, sum: Vec3<R>) {
        (**self).lights(sum);
    }
    fn term(&self, term: Term, weight: R, value: Vec3<R>) {
        (**self).term(term, weight, value);
    }
    fn out_of_depth(&self) {
        (**self).out_of_depth();
    }
    fn total_internal_reflection(&self, e: R) {
        (**self).total_internal_reflection(e);
    }
    fn ray_end(&self, colour: Vec3<R>) {
        (**self).ray_end(colour);
    }
}
