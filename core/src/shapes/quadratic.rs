//! The numerically stable quadratic, and the small helpers the quadric shapes share.
//!
//! The textbook `t = (-b ± sqrt(b^2 - 4ac)) / 2a` cancels for one root whenever
//! `b^2 >> |ac|`. The stable form (Press et al., *Numerical Recipes* 5.6; Haines et al.,
//! *Ray Tracing Gems* ch. 7) only ever adds magnitudes: `q = -(b' + sign(b') sqrt(b'^2 - ac))`,
//! `t0 = q / a`, `t1 = c / q`. The discriminant itself still cancels for near-tangent rays;
//! shapes that compute it better (the sphere's `r^2 - |f - (f.d / d.d) d|^2`, the cone's
//! cross-product form) pass their own to [`roots_with_discriminant`].

use super::{Extent, SurfaceHit};
use crate::{Real, Vec3};

/// The real roots of `a t^2 + 2 half_b t + c = 0`, ordered `t0 <= t1`, computed stably.
///
/// - `a == 0`: the linear equation `2 half_b t + c = 0`; its one root is returned twice.
///   With `half_b == 0` as well there is no (or no unique) root: `None`.
/// - discriminant `half_b^2 - a c` negative: `None`.
/// - discriminant zero: the double root, twice.
/// - any NaN input (or a NaN root, e.g. from `inf / inf`): `None`. Overflow may still give
///   an infinite root; the other root is then usually still accurate (`c / q`).
///
/// ```
/// use cardray::shapes::solve_quadratic;
/// // (t - 2)(t - 3) = t^2 - 5t + 6.
/// assert_eq!(solve_quadratic(1.0_f64, -2.5, 6.0), Some((2.0, 3.0)));
/// // The naive formula gives 1e8 - sqrt(1e16 - 1) = 0 for the small root.
/// let (small, _) = solve_quadratic(1.0_f64, -1e8, 1.0).unwrap();
/// assert_eq!(small, 5e-9);
/// ```
pub fn solve_quadratic<R: Real>(a: R, half_b: R, c: R) -> Option<(R, R)> {
    roots_with_discriminant(a, half_b, c, half_b * half_b - a * c)
}

/// [`solve_quadratic`] with the discriminant `half_b^2 - a c` supplied by the caller (who
/// may know a form of it that does not cancel).
pub(super) fn roots_with_discriminant<R: Real>(a: R, half_b: R, c: R, disc: R) -> Option<(R, R)> {
    if a == R::ZERO {
        if half_b == R::ZERO {
            return None;
        }
        let t = -c / (half_b + half_b);
        return ordered(t, t);
    }
    // False for a NaN discriminant too.
    let has_real_roots = disc >= R::ZERO;
    if !has_real_roots {
        return None;
    }
    let root = disc.sqrt();
    // sign(half_b) with sign(0) = +1; NaN half_b takes the second branch and gives NaN roots.
    let q = if half_b >= R::ZERO {
        -(half_b + root)
    } else {
        root - half_b
    };
    if q == R::ZERO {
        // Only when half_b = 0 and disc = 0: the double root t = -half_b / a = 0.
        return ordered(R::ZERO, R::ZERO);
    }
    ordered(q / a, c / q)
}

/// `(lo, hi)`, or `None` when either is NaN.
fn ordered<R: Real>(t0: R, t1: R) -> Option<(R, R)> {
    if t0 <= t1 {
        Some((t0, t1))
    } else if t1 < t0 {
        Some((t1, t0))
    } else {
        None
    }
}

/// `|x|` with only the operations [`Real`] has.
#[inline]
pub(super) fn abs<R: Real>(x: R) -> R {
    if x < R::ZERO { -x } else { x }
}

/// `v / |v|`, or `None` when `v` is zero or not finite.
///
/// The vector is first divided by its largest component, so the squares can neither
/// overflow nor underflow: a normal is found for any non-zero finite `v`.
pub(super) fn normalised<R: Real>(v: Vec3<R>) -> Option<Vec3<R>> {
    let (x, y, z) = (abs(v.x), abs(v.y), abs(v.z));
    let mut m = x;
    if y > m {
        m = y;
    }
    if z > m {
        m = z;
    }
    if !(m > R::ZERO && m.is_finite()) {
        return None;
    }
    let scaled = Vec3::new(v.x / m, v.y / m, v.z / m);
    let unit = scaled.unit();
    unit.is_finite().then_some(unit)
}

/// The nearest of several candidate parameters with `t_min < t < t_max`, each with a tag
/// that says which part of the surface it belongs to.
#[derive(Debug)]
pub(super) struct Nearest<R, T> {
    t_min: R,
    t_max: R,
    best: Option<(R, T)>,
}

impl<R: Real, T> Nearest<R, T> {
    /// No candidate yet.
    pub(super) fn new(t_min: R, t_max: R) -> Self {
        Self {
            t_min,
            t_max,
            best: None,
        }
    }

    /// Keeps `t` if it is inside the open interval and nearer than the best so far (NaN
    /// and infinite `t` never are, nor anything when a bound is NaN).
    pub(super) fn offer(&mut self, t: R, tag: T) {
        let nearer = match &self.best {
            Some((best, _)) => t < *best,
            None => true,
        };
        if nearer && self.t_min < t && t < self.t_max && t.is_finite() {
            self.best = Some((t, tag));
        }
    }

    /// The nearest accepted candidate.
    pub(super) fn into_best(self) -> Option<(R, T)> {
        self.best
    }
}

/// Which piece of a (possibly capped) quadric's surface an end of a [`Span`] lies on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Part {
    /// The curved surface.
    Side,
    /// The disc at `z_min` (normal `-z`).
    Bottom,
    /// The disc at `z_max` (normal `+z`).
    Top,
}

/// A stretch `enter <= t <= exit` of a ray inside a convex solid (or a convex piece of
/// one), with the surface part at each end; a `None` end is unbounded.
///
/// Capped quadrics are the quadric's solid intersected with the slab
/// `z_min <= z <= z_max`, and intersecting spans (the later entry, the earlier exit) is
/// what makes them watertight: a hit on a cap needs no separate point-in-disc test, so no
/// rounding can let a ray slip between the side's `z` test and the disc's radius test at
/// the rim.
#[derive(Clone, Copy, Debug)]
pub(super) struct Span<R> {
    /// Where the ray comes in, and through which part.
    pub(super) enter: Option<(R, Part)>,
    /// Where it leaves, and through which part.
    pub(super) exit: Option<(R, Part)>,
}

impl<R: Real> Span<R> {
    /// The whole ray.
    pub(super) const ALL: Self = Self {
        enter: None,
        exit: None,
    };

    /// Inside the side between `t0` and `t1`.
    pub(super) fn between(t0: R, t1: R) -> Self {
        Self {
            enter: Some((t0, Part::Side)),
            exit: Some((t1, Part::Side)),
        }
    }

    /// Inside the side up to `t`.
    pub(super) fn until(t: R) -> Self {
        Self {
            enter: None,
            exit: Some((t, Part::Side)),
        }
    }

    /// Inside the side from `t` on.
    pub(super) fn from(t: R) -> Self {
        Self {
            enter: Some((t, Part::Side)),
            exit: None,
        }
    }

    /// The part of this span that is also in `other`, if it is not empty. On a tie the
    /// end of `self` is kept.
    pub(super) fn clip(self, other: Self) -> Option<Self> {
        let enter = match (self.enter, other.enter) {
            (Some(a), Some(b)) => Some(if b.0 > a.0 { b } else { a }),
            (None, x) | (x, None) => x,
        };
        let exit = match (self.exit, other.exit) {
            (Some(a), Some(b)) => Some(if b.0 < a.0 { b } else { a }),
            (None, x) | (x, None) => x,
        };
        if let (Some((t0, _)), Some((t1, _))) = (enter, exit) {
            // False, so empty, when either end is NaN.
            let non_empty = t0 <= t1;
            if !non_empty {
                return None;
            }
        }
        Some(Self { enter, exit })
    }

    /// Offers both (bounded) ends to `nearest`.
    pub(super) fn offer_ends(&self, nearest: &mut Nearest<R, Part>) {
        for (t, part) in [self.enter, self.exit].into_iter().flatten() {
            nearest.offer(t, part);
        }
    }
}

/// The span of the slab `z_min <= z <= z_max` along the ray `oz + t dz` (the whole ray for
/// an infinite extent); `None` when the ray misses the slab. A ray parallel to the caps is
/// in the slab if `z_min <= oz <= z_max` (boundaries included).
pub(super) fn slab_span<R: Real>(extent: &Extent<R>, oz: R, dz: R) -> Option<Span<R>> {
    match *extent {
        Extent::Infinite => Some(Span::ALL),
        Extent::Capped { z_min, z_max } => {
            if dz == R::ZERO {
                return (z_min <= oz && oz <= z_max).then_some(Span::ALL);
            }
            let (t_bottom, t_top) = ((z_min - oz) / dz, (z_max - oz) / dz);
            let (enter, exit) = if dz > R::ZERO {
                ((t_bottom, Part::Bottom), (t_top, Part::Top))
            } else {
                ((t_top, Part::Top), (t_bottom, Part::Bottom))
            };
            (enter.0 <= exit.0).then_some(Span {
                enter: Some(enter),
                exit: Some(exit),
            })
        }
    }
}

/// The outward normal of a cap part: `-z` for the bottom, `+z` for the top.
pub(super) fn cap_normal<R: Real>(part: Part) -> Vec3<R> {
    let z = if part == Part::Bottom {
        -R::ONE
    } else {
        R::ONE
    };
    Vec3::new(R::ZERO, R::ZERO, z)
}

/// A hit, unless `t` or the normal is not finite (the last line of defence against NaN).
pub(super) fn finite_hit<R: Real>(t: R, normal: Vec3<R>) -> Option<SurfaceHit<R>> {
    (t.is_finite() && normal.is_finite()).then(|| SurfaceHit::new(t, normal))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn both<R: Real>() {
        let r = R::from_f64;
        // (t - 2)(t - 3), and the same with a < 0.
        assert_eq!(
            solve_quadratic(r(1.0), r(-2.5), r(6.0)),
            Some((r(2.0), r(3.0)))
        );
        assert_eq!(
            solve_quadratic(r(-1.0), r(2.5), r(-6.0)),
            Some((r(2.0), r(3.0)))
        );
        // Both roots negative, and roots of opposite signs.
        assert_eq!(
            solve_quadratic(r(1.0), r(2.5), r(6.0)),
            Some((r(-3.0), r(-2.0)))
        );
        assert_eq!(
            solve_quadratic(r(1.0), r(0.5), r(-6.0)),
            Some((r(-3.0), r(2.0)))
        );
        // half_b = 0: t^2 - 4 and t^2.
        assert_eq!(
            solve_quadratic(r(1.0), r(0.0), r(-4.0)),
            Some((r(-2.0), r(2.0)))
        );
        assert_eq!(
            solve_quadratic(r(1.0), r(0.0), r(0.0)),
            Some((r(0.0), r(0.0)))
        );
        // Double root (t - 1)^2, no real root t^2 + 1.
        assert_eq!(
            solve_quadratic(r(1.0), r(-1.0), r(1.0)),
            Some((r(1.0), r(1.0)))
        );
        assert_eq!(solve_quadratic(r(1.0), r(0.0), r(1.0)), None);
        // Linear: 2t - 4 = 0; and the degenerate 0 = c.
        assert_eq!(
            solve_quadratic(r(0.0), r(1.0), r(-4.0)),
            Some((r(2.0), r(2.0)))
        );
        assert_eq!(solve_quadratic(r(0.0), r(0.0), r(1.0)), None);
        assert_eq!(solve_quadratic(r(0.0), r(0.0), r(0.0)), None);
        // NaN anywhere: None.
        let nan = r(f64::NAN);
        assert_eq!(solve_quadratic(nan, r(1.0), r(1.0)), None);
        assert_eq!(solve_quadratic(r(1.0), nan, r(-1.0)), None);
        assert_eq!(solve_quadratic(r(1.0), r(-3.0), nan), None);
        assert_eq!(solve_quadratic(r(0.0), r(1.0), nan), None);
    }

    #[test]
    fn exact_cases_f64() {
        both::<f64>();
    }

    #[test]
    fn exact_cases_f32() {
        both::<f32>();
    }

    #[test]
    fn the_naive_formula_loses_every_digit_and_this_one_none_f64() {
        // t^2 - 2e8 t + 1: roots 1e8 ± sqrt(1e16 - 1), i.e. 2e8 and 5e-9 (to 1e-25).
        let (a, half_b, c) = (1.0_f64, -1.0e8_f64, 1.0_f64);
        let disc = half_b * half_b - a * c; // 1e16 - 1 rounds to 1e16
        let naive_small = (-half_b - libm::sqrt(disc)) / a;
        assert_eq!(naive_small, 0.0, "every digit cancels");
        let (small, large) = solve_quadratic(a, half_b, c).unwrap();
        // 1 / 2e8 is the correctly rounded 5e-9.
        assert_eq!(small, 5e-9);
        assert_eq!(large, 2e8);
    }

    #[test]
    fn the_naive_formula_loses_every_digit_and_this_one_none_f32() {
        // t^2 - 2e4 t + 1: small root 5e-5 (1e4 - sqrt(1e8 - 1) = 0 in f32).
        let (a, half_b, c) = (1.0_f32, -1.0e4_f32, 1.0_f32);
        let naive_small = (-half_b - libm::sqrtf(half_b * half_b - a * c)) / a;
        assert_eq!(naive_small, 0.0);
        let (small, large) = solve_quadratic(a, half_b, c).unwrap();
        assert_eq!(small, 5e-5);
        assert_eq!(large, 2e4);
    }

    #[test]
    fn normalised_survives_tiny_and_huge_vectors() {
        assert_eq!(
            normalised(Vec3::new(0.0_f64, -1e-300, 0.0)),
            Some(Vec3::new(0.0, -1.0, 0.0))
        );
        assert_eq!(
            normalised(Vec3::new(3e300_f64, 0.0, 4e300)).map(|v| v.x),
            Some(0.6000000000000001)
        );
        assert_eq!(
            normalised(Vec3::new(1e30_f32, 0.0, 0.0)),
            Some(Vec3::new(1.0, 0.0, 0.0))
        );
        assert_eq!(normalised(Vec3::<f64>::ZERO), None);
        assert_eq!(normalised(Vec3::new(f64::NAN, 1.0, 0.0)), None);
        assert_eq!(normalised(Vec3::new(f32::INFINITY, 1.0, 0.0)), None);
    }

    #[test]
    fn spans_clip_to_the_later_entry_and_the_earlier_exit() {
        let slab = slab_span(
            &Extent::Capped {
                z_min: -1.0_f64,
                z_max: 3.0,
            },
            5.0,
            -2.0,
        )
        .unwrap();
        // Going down from z = 5: the top at t = 1, the bottom at t = 3.
        assert_eq!(slab.enter, Some((1.0, Part::Top)));
        assert_eq!(slab.exit, Some((3.0, Part::Bottom)));
        let clipped = Span::between(2.0, 4.0).clip(slab).unwrap();
        assert_eq!(clipped.enter, Some((2.0, Part::Side)));
        assert_eq!(clipped.exit, Some((3.0, Part::Bottom)));
        let half = Span::until(0.5_f64);
        assert!(half.clip(slab).is_none());
        let open = Span::from(2.5).clip(Span::ALL).unwrap();
        assert_eq!(
            (open.enter, open.exit.is_none()),
            (Some((2.5, Part::Side)), true)
        );
        assert!(Span::between(f64::NAN, 1.0).clip(slab).is_none());
        // Parallel to the caps: inside or outside the slab as a whole.
        let cut = Extent::Capped {
            z_min: 0.0_f32,
            z_max: 1.0,
        };
        assert!(slab_span(&cut, 1.0, 0.0).is_some_and(|s| s.enter.is_none()));
        assert!(slab_span(&cut, 1.5, 0.0).is_none());
        assert!(slab_span(&cut, f32::NAN, 0.0).is_none());
        assert_eq!(cap_normal::<f32>(Part::Bottom), Vec3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn nearest_keeps_the_smallest_inside_the_open_interval() {
        let mut n = Nearest::new(1.0_f64, 10.0);
        for (t, tag) in [
            (10.0, 'a'),
            (1.0, 'b'),
            (f64::NAN, 'c'),
            (7.0, 'd'),
            (3.0, 'e'),
        ] {
            n.offer(t, tag);
        }
        n.offer(5.0, 'f');
        assert_eq!(n.into_best(), Some((3.0, 'e')));
        let mut inf = Nearest::new(0.0_f64, f64::INFINITY);
        inf.offer(f64::INFINITY, ());
        assert_eq!(inf.into_best(), None);
    }
}
