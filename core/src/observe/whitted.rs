//! What the lecture's tracer tells an observer: [`Observer`].
//!
//! For one camera sample the calls come in this order, each secondary ray nested where it
//! is made:
//!
//! ```text
//! sample(k)
//! ray(Camera, ...)
//!   tested(object, ...) for every object the search tests; then nearest(...)
//!   missed(background) | hit(...)
//!   ambient(...)
//!   for each light: light(index), then for each of its samples
//!     light_sample(...), and when the surface faces it ray(Shadow) shadow(...) (shadow
//!     rays stop at the first blocker and tell only it), and when the sample is lit phong(...)
//!     light_end(index, received)
//!   out_of_depth() | ray(Reflected) ... term(Reflected)
//!   [total_internal_reflection()] ray(Refracted) ... term(Refracted)
//! ray_end(colour)
//! ```

use super::{RayKind, Silent};
use crate::{Ray, Real, Vec3};

/// What testing one object against a ray found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Test<R> {
    /// Skipped: the ray misses the object's bounding box, so it misses the object.
    Culled,
    /// No hit nearer than the nearest so far.
    Miss,
    /// A hit at `t`, the new nearest.
    Hit(R),
}

/// The Phong terms of one light sample: `k_D (N.L) colour + k_S max(0, R.E)^n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong<R> {
    /// `N.L`.
    pub n_dot_l: R,
    /// `R.E`, with `R = L - 2 (L.N) N` and `E` the ray's direction.
    pub r_dot_e: R,
    /// `k_D (N.L) colour`.
    pub diffuse: Vec3<R>,
    /// `k_S max(0, R.E)^n` (`R.E` at most 1), the same in every channel.
    pub highlight: R,
    /// Their sum, before the light's colour.
    pub value: Vec3<R>,
}

/// A term of a hit's colour made by a secondary ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Term {
    /// `reflection * reflected`.
    Reflected,
    /// `transmission * refracted` (the reflected direction under total internal reflection).
    Refracted,
}

impl Term {
    /// The term's name, as `explain` prints it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Reflected => "reflected",
            Self::Refracted => "refracted",
        }
    }
}

/// Receives the events of the lecture's tracer (see the module's order). Every method has
/// an empty default; [`Silent`] implements none and is what renders use.
#[allow(unused_variables)]
pub trait Observer<R: Real> {
    /// Whether the tracer should do the work only an observer needs (an area light's shadow
    /// rays one by one rather than in SIMD packets). `false` only for [`Silent`].
    const ACTIVE: bool = true;

    /// Camera sample number `k` of the pixel starts (0 for a pixel of one sample).
    #[inline(always)]
    fn sample(&self, k: u32) {}

    /// A ray starts, with `depth` levels left, its own included (the camera ray has the
    /// render's depth; shadow rays, which make no rays, 0).
    #[inline(always)]
    fn ray(&self, kind: RayKind, depth: u32, ray: &Ray<R>) {}

    /// Object number `index` was tested against the current ray.
    #[inline(always)]
    fn tested(&self, index: usize, test: Test<R>) {}

    /// The current ray's nearest hit: object, `t`; or none.
    #[inline(always)]
    fn nearest(&self, hit: Option<(usize, R)>) {}

    /// The ray hit nothing: its colour is the world's background.
    #[inline(always)]
    fn missed(&self, background: Vec3<R>) {}

    /// The hit point, the shading normal turned to face the ray, whether it was turned (the
    /// ray is inside the object), and the material's index.
    #[inline(always)]
    fn hit(&self, point: Vec3<R>, normal: Vec3<R>, flipped: bool, material: usize) {}

    /// `k_A * ambient * colour`, the colour's first term.
    #[inline(always)]
    fn ambient(&self, term: Vec3<R>) {}

    /// Light number `index`'s samples follow.
    #[inline(always)]
    fn light(&self, index: usize) {}

    /// A light sample toward `dir` at distance `dist` (infinite for a directional light):
    /// whether the surface faces it; a shadow ray follows only if it does.
    #[inline(always)]
    fn light_sample(&self, dir: Vec3<R>, dist: R, facing: bool) {}

    /// The shadow ray ended: the object in the way, or none (the sample is lit). Its
    /// object tests are not told: the search stops at the first blocker, trying the light's
    /// last blocker first, and it is kept as renders run it.
    #[inline(always)]
    fn shadow(&self, blocker: Option<usize>) {}

    /// A lit sample's Phong terms.
    #[inline(always)]
    fn phong(&self, terms: &Phong<R>) {}

    /// Light `index` adds `received`: its samples' average, times its colour.
    #[inline(always)]
    fn light_end(&self, index: usize, received: Vec3<R>) {}

    /// A secondary ray's term: its weight (`reflection`, `transmission`) and colour.
    #[inline(always)]
    fn term(&self, term: Term, weight: R, value: Vec3<R>) {}

    /// No level is left for the material's reflected or refracted ray.
    #[inline(always)]
    fn out_of_depth(&self) {}

    /// The refracted ray cannot leave (total internal reflection): it is reflected instead.
    #[inline(always)]
    fn total_internal_reflection(&self) {}

    /// The ray's colour: the sum of its terms.
    #[inline(always)]
    fn ray_end(&self, colour: Vec3<R>) {}
}

impl<R: Real> Observer<R> for Silent {
    const ACTIVE: bool = false;
}

impl<R: Real, O: Observer<R>> Observer<R> for &O {
    const ACTIVE: bool = O::ACTIVE;

    fn sample(&self, k: u32) {
        (**self).sample(k);
    }
    fn ray(&self, kind: RayKind, depth: u32, ray: &Ray<R>) {
        (**self).ray(kind, depth, ray);
    }
    fn tested(&self, index: usize, test: Test<R>) {
        (**self).tested(index, test);
    }
    fn nearest(&self, hit: Option<(usize, R)>) {
        (**self).nearest(hit);
    }
    fn missed(&self, background: Vec3<R>) {
        (**self).missed(background);
    }
    fn hit(&self, point: Vec3<R>, normal: Vec3<R>, flipped: bool, material: usize) {
        (**self).hit(point, normal, flipped, material);
    }
    fn ambient(&self, term: Vec3<R>) {
        (**self).ambient(term);
    }
    fn light(&self, index: usize) {
        (**self).light(index);
    }
    fn light_sample(&self, dir: Vec3<R>, dist: R, facing: bool) {
        (**self).light_sample(dir, dist, facing);
    }
    fn shadow(&self, blocker: Option<usize>) {
        (**self).shadow(blocker);
    }
    fn phong(&self, terms: &Phong<R>) {
        (**self).phong(terms);
    }
    fn light_end(&self, index: usize, received: Vec3<R>) {
        (**self).light_end(index, received);
    }
    fn term(&self, term: Term, weight: R, value: Vec3<R>) {
        (**self).term(term, weight, value);
    }
    fn out_of_depth(&self) {
        (**self).out_of_depth();
    }
    fn total_internal_reflection(&self) {
        (**self).total_internal_reflection();
    }
    fn ray_end(&self, colour: Vec3<R>) {
        (**self).ray_end(colour);
    }
}
