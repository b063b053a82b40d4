//! How a ray/sphere test computes its roots and where secondary rays start.

use crate::Real;

/// The arithmetic of hit tests and secondary-ray origins.
///
/// minray's own arithmetic is exact enough in `f64` and is kept there so the picture equals
/// the original's byte for byte. In `f32` the same formulas fail (see the README's precision
/// section): the near root of a ray leaving a surface cancels to noise and the fixed
/// epsilons cannot tell it from a real hit, giving "shadow acne".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HitStrategy {
    /// minray as written: `disc = b*b - U.U + r*r`, roots `b ± sqrt(disc)`, and secondary rays
    /// starting exactly at the hit point; the constant set's epsilons reject self-hits.
    Original,
    /// The numerically stable forms from Haines, Günther and Akenine-Möller, "Precision
    /// Improvements for Ray/Sphere Intersection" (Ray Tracing Gems ch. 7, 2019):
    /// `disc = r*r - |U - (U.D)D|^2` (no `b*b - c` cancellation for small far spheres) and
    /// `q = b + sign(b) sqrt(disc)`, roots `q` and `c/q` (no cancellation in the near root),
    /// plus secondary-ray origins moved off the surface by a few ULPs along the normal
    /// (Wächter and Binder, Ray Tracing Gems ch. 6). The constant set's sentinels and
    /// epsilons are kept, so the listing's "sky" looks the same.
    Robust,
}

impl HitStrategy {
    /// The strategy a scene gets unless it asks for another: the original arithmetic where
    /// the format is C's `double` ([`Real::IEEE_BINARY64`], so the bytes are the original
    /// program's), the robust one in every other format.
    pub const fn default_for<R: Real>() -> Self {
        if R::IEEE_BINARY64 {
            Self::Original
        } else {
            Self::Robust
        }
    }

    /// The strategy's name as the command line spells it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Original => "original",
            Self::Robust => "robust",
        }
    }
}
