//! The double cone `x^2 + y^2 = z^2` about the z axis (apex at the origin, half-angle
//! 45 degrees), optionally cut at two heights and closed by discs.

use super::cylinder::validate_extent;
use super::quadratic::{
    Nearest, Part, Span, cap_normal, finite_hit, normalised, roots_with_discriminant, slab_span,
};
use super::{Extent, SurfaceHit};
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// The lecture's infinite double cone, or a capped piece of it.
///
/// The solid is `x^2 + y^2 <= z^2` (the two nappes around the axis); "outward" points away
/// from the axis. With [`Extent::Capped`] it is cut to `z_min <= z <= z_max` and closed by
/// the discs of radius `|z_min|` (normal `-z`) and `|z_max|` (normal `+z`); with
/// `z_min < 0 < z_max` both nappes are kept, joined at the apex.
///
/// The normal is the lecture's `N = X x (X x (0, 0, z))` ([`Cone::lecture_normal`]); on the
/// surface that is `z^2 (x, y, -z)`, so hits use the gradient `(x, y, -z)` normalised
/// ([`Cone::unit_normal_at`]).
///
/// ```
/// use cardray::shapes::{Cone, Extent};
/// use cardray::{Ray, Vec3};
/// let cone = Cone::new(Extent::Infinite);
/// // Level with z = 1 the cone has radius 1.
/// let ray = Ray::new(Vec3::new(5.0_f64, 0.0, 1.0), Vec3::new(-1.0, 0.0, 0.0));
/// let hit = cone.intersect(&ray, 0.0, 100.0).unwrap();
/// assert_eq!(hit.t, 4.0);
/// assert!((hit.normal.x - 0.5_f64.sqrt()).abs() < 1e-15 && hit.normal.z < 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone<R> {
    /// Infinite (both nappes, unbounded), or cut and capped.
    pub extent: Extent<R>,
}

impl<R: Copy> Cone<R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "cone";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A cone from its extent.
    pub const fn new(extent: Extent<R>) -> Self {
        Self { extent }
    }
}

impl<R: Real> Cone<R> {
    /// The nearest hit with `t_min < t < t_max`.
    ///
    /// The side is `a t^2 + 2 b' t + c = 0` with `a = Dx^2 + Dy^2 - Dz^2`,
    /// `b' = Ex Dx + Ey Dy - Ez Dz`, `c = Ex^2 + Ey^2 - Ez^2`. The discriminant
    /// `b'^2 - a c` is computed as `wx^2 + wy^2 - wz^2` with `w = E x D` (the same number,
    /// an identity of this quadratic form), which, like Haines et al.'s sphere form, does
    /// not cancel when the origin is far along the ray. `a` may be negative (a ray steeper
    /// than 45 degrees meets both nappes) or zero. Each root is then refined once from the
    /// point it gives (see `refine` in the source), because `c` itself cancels for an
    /// origin far away near the surface.
    ///
    /// - A ray parallel to the surface (`a == 0`, direction along a generator) meets it at
    ///   most once: the linear equation's root. If the line lies on the cone (through the
    ///   apex as well), there is no isolated hit: `None`.
    /// - A tangent ray (discriminant exactly zero) counts as one hit.
    /// - Every line through the apex stays on one side of the surface there, so the apex
    ///   is only ever touched (a double root). The formula's normal vanishes at the apex;
    ///   the hit then reports `-D / |D|`, the normal facing the ray, so the hit shades like
    ///   a head-on one and never carries NaN.
    /// - From inside the solid, the exit hit is returned (side or cap), normal outward.
    /// - The ray is inside the solid between the roots (`a > 0`: one nappe), or before the
    ///   first and after the second (`a < 0`: one stretch in each nappe). A capped cone
    ///   intersects these spans with the slab `z_min <= z <= z_max`, so a disc is hit
    ///   exactly where the ray crosses its plane inside the cone (no crack at the rim).
    /// - A ray with a non-finite component, or NaN anywhere, gives `None`.
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        if !(ray.origin.is_finite() && ray.dir.is_finite()) {
            return None;
        }
        let (o, d) = (ray.origin, ray.dir);
        let slab = slab_span(&self.extent, o.z, d.z)?;
        let a = d.x * d.x + d.y * d.y - d.z * d.z;
        let half_b = o.x * d.x + o.y * d.y - o.z * d.z;
        let c = o.x * o.x + o.y * o.y - o.z * o.z;
        let w = o.cross(d);
        let disc = w.x * w.x + w.y * w.y - w.z * w.z;
        let roots = roots_with_discriminant(a, half_b, c, disc).map(|(t0, t1)| {
            let (t0, t1) = (refine(o, d, a, t0), refine(o, d, a, t1));
            if t1 < t0 { (t1, t0) } else { (t0, t1) }
        });
        // Where `a t^2 + 2 b' t + c <= 0`: inside the solid.
        let sides: [Option<Span<R>>; 2] = if a > R::ZERO {
            [roots.map(|(t0, t1)| Span::between(t0, t1)), None]
        } else if a < R::ZERO {
            match roots {
                Some((t0, t1)) => [Some(Span::until(t0)), Some(Span::from(t1))],
                // A steep line always has real roots; rounding near the apex can lose
                // them, and then the line is inside throughout.
                None if disc < R::ZERO => [Some(Span::ALL), None],
                None => [None, None],
            }
        } else if a == R::ZERO {
            // Linear, 2 b' t + c: inside before the root if it increases, after it if not.
            match roots {
                Some((t, _)) if half_b > R::ZERO => [Some(Span::until(t)), None],
                Some((t, _)) => [Some(Span::from(t)), None],
                None => [None, None],
            }
        } else {
            [None, None]
        };
        let mut nearest = Nearest::new(t_min, t_max);
        for side in sides.into_iter().flatten() {
            if let Some(span) = side.clip(slab) {
                span.offer_ends(&mut nearest);
            }
        }
        let (t, part) = nearest.into_best()?;
        let normal = match part {
            Part::Side => self.unit_normal_at(ray.at(t)).or_else(|| normalised(-d))?,
            cap => cap_normal(cap),
        };
        finite_hit(t, normal)
    }

    /// The lecture's normal `N = X x (X x (0, 0, z_X))`, not normalised.
    ///
    /// Expanding the double cross product, `X (X.K) - K (X.X)` with `K = (0, 0, z)`, gives
    /// `(x z^2, y z^2, -z (x^2 + y^2))`, which on the surface (`x^2 + y^2 = z^2`) is
    /// `z^2 (x, y, -z)`: the gradient of `x^2 + y^2 - z^2` times a non-negative factor,
    /// so it points outward (away from the axis). It is the zero vector at the apex.
    pub fn lecture_normal(x: Vec3<R>) -> Vec3<R> {
        x.cross(x.cross(Vec3::new(R::ZERO, R::ZERO, x.z)))
    }

    /// The outward unit normal at a point of the side: `(x, y, -z) / |(x, y, -z)|`, the
    /// direction of [`Cone::lecture_normal`] (without its cubic terms, which overflow or
    /// underflow sooner). `None` at the apex, where the surface has no normal.
    pub fn unit_normal_at(&self, point: Vec3<R>) -> Option<Vec3<R>> {
        normalised(Vec3::new(point.x, point.y, -point.z))
    }
    /// The box around a capped cone (its radius at height `z` is `|z|`); `None` for an
    /// infinite one.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        let Extent::Capped { z_min, z_max } = self.extent else {
            return None;
        };
        let (lo, hi) = (z_min.abs(), z_max.abs());
        let r = if hi > lo { hi } else { lo };
        Some(Aabb::new(Vec3::new(-r, -r, z_min), Vec3::new(r, r, z_max)))
    }

    /// Whether the ray hits the shape with `t_min < t < t_max` (shadow rays).
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Checks a capped cone's cuts: finite, `z_min < z_max`.
    pub fn validate(&self) -> Result<(), &'static str> {
        validate_extent(&self.extent)
    }
}

/// One refinement step for a root `t` of the side's quadratic: `t + dt`, where `dt` is the
/// small root of the same quadratic re-solved from the point `P = E + t D`.
///
/// The form `x^2 + y^2 - z^2` is indefinite, so for an origin far away (in units of the
/// distance to the apex) and near the surface, `c = Q(E)` and `b'` lose digits to
/// cancellation and the root is off by much more than the hit point's rounding; `Q(P)` at
/// the nearby point has no such cancellation. Roots that are not finite, and points where
/// the re-solved quadratic has no real root (a tangent), are left as they are.
fn refine<R: Real>(o: Vec3<R>, d: Vec3<R>, a: R, t: R) -> R {
    if !t.is_finite() {
        return t;
    }
    let p = o.add_scaled(t, d);
    let half_b = p.x * d.x + p.y * d.y - p.z * d.z;
    let c = p.x * p.x + p.y * p.y - p.z * p.z;
    let disc = half_b * half_b - a * c;
    let has_real_root = disc >= R::ZERO;
    if !has_real_root {
        return t;
    }
    let root = disc.sqrt();
    let q = if half_b >= R::ZERO {
        -(half_b + root)
    } else {
        root - half_b
    };
    if q == R::ZERO { t } else { t + c / q }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::test_support::{big, ray, v};

    fn close<R: Real>(a: Vec3<R>, b: Vec3<R>, tol: f64) -> bool {
        let d = a - b;
        d.x.to_f64().abs() <= tol && d.y.to_f64().abs() <= tol && d.z.to_f64().abs() <= tol
    }

    fn capped<R: Real>() -> Cone<R> {
        Cone::new(Extent::Capped {
            z_min: R::from_f64(-1.0),
            z_max: R::from_f64(2.0),
        })
    }

    const H: f64 = core::f64::consts::FRAC_1_SQRT_2;

    fn side_cases<R: Real>(tol: f64) {
        let r = R::from_f64;
        let cone = Cone::<R>::new(Extent::Infinite);
        // Level at z = 1 from outside: enters at x = 1 (t = 4, exact), exits at x = -1.
        let e = ray::<R>((5., 0., 1.), (-1., 0., 0.));
        let h = cone.intersect(&e, R::ZERO, big()).unwrap();
        assert_eq!(h.t, r(4.0));
        assert!(close(h.normal, v(H, 0.0, -H), tol), "{:?}", h.normal);
        let h = cone.intersect(&e, r(4.0), big()).unwrap();
        assert_eq!(h.t, r(6.0));
        assert!(close(h.normal, v(-H, 0.0, -H), tol));
        // t_max strict; behind the origin rejected.
        assert_eq!(cone.intersect(&e, R::ZERO, r(4.0)), None);
        assert_eq!(
            cone.intersect(&ray((5., 0., 1.), (1., 0., 0.)), R::ZERO, big()),
            None
        );
        // Inside the upper nappe: the exit at x = 2, normal outward (N.D > 0).
        let h = cone
            .intersect(&ray((0., 0., 2.), (1., 0., 0.)), R::ZERO, big())
            .unwrap();
        assert_eq!(h.t, r(2.0));
        assert!(close(h.normal, v(H, 0.0, -H), tol));
        // Steep ray from inside the lower nappe: leaves it at t = 5/1.1, then enters the
        // upper nappe at t = 5/0.9.
        let e = ray::<R>((0., 0., -5.), (0.1, 0., 1.));
        let h = cone.intersect(&e, R::ZERO, big()).unwrap();
        assert!((h.t.to_f64() - 5.0 / 1.1).abs() <= tol * 5.0, "{:?}", h.t);
        assert!(close(h.normal, v(H, 0.0, H), tol), "{:?}", h.normal);
        let h = cone.intersect(&e, r(5.0), big()).unwrap();
        assert!((h.t.to_f64() - 5.0 / 0.9).abs() <= tol * 5.0, "{:?}", h.t);
        assert!(close(h.normal, v(H, 0.0, -H), tol));
        assert!(h.normal.dot(e.dir) < R::ZERO);
        // Non-unit direction: D and 4 D (exact scaling) give the same t * |D| and normal.
        let o = v::<R>(3.0, 1.0, 0.5);
        let d = v::<R>(-0.7, -0.2, 0.3);
        let h1 = cone.intersect(&Ray::new(o, d), R::ZERO, big()).unwrap();
        let h4 = cone
            .intersect(&Ray::new(o, d * r(4.0)), R::ZERO, big())
            .unwrap();
        assert_eq!(h1.t, h4.t * r(4.0));
        assert_eq!(h1.normal, h4.normal);
        // ... and 3 D (inexact): the same point within tolerance.
        let h3 = cone
            .intersect(&Ray::new(o, d * r(3.0)), R::ZERO, big())
            .unwrap();
        assert!(close(
            Ray::new(o, d).at(h1.t),
            Ray::new(o, d * r(3.0)).at(h3.t),
            tol
        ));
    }

    fn parallel_and_apex_cases<R: Real>(tol: f64) {
        let r = R::from_f64;
        let cone = Cone::<R>::new(Extent::Infinite);
        // Parallel to a generator (a == 0) from outside: one root, 4 / 4 = 1, at (1, 0, 1).
        let h = cone
            .intersect(&ray((2., 0., 0.), (-1., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!(h.t, r(1.0));
        assert!(close(h.normal, v(H, 0.0, -H), tol));
        // ... from inside the lower nappe: leaves at (0.5, 0, -0.5), t = 0.5.
        let h = cone
            .intersect(&ray((0., 0., -1.), (1., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!(h.t, r(0.5));
        assert!(close(h.normal, v(H, 0.0, H), tol));
        // ... and the root behind the origin is rejected.
        assert_eq!(
            cone.intersect(&ray((0., 0., 1.), (1., 0., 1.)), R::ZERO, big()),
            None
        );
        // A line lying on the cone (a = b' = c = 0): no isolated hit.
        assert_eq!(
            cone.intersect(&ray((1., 0., 1.), (1., 0., 1.)), R::ZERO, big()),
            None
        );
        // Down the axis through the apex: touched at t = 5 (double root); the normal faces
        // the ray (-D / |D|) since the formula's is zero there.
        let h = cone
            .intersect(&ray((0., 0., 5.), (0., 0., -2.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(2.5), v(0.0, 0.0, 1.0)));
        // Level through the apex from outside: tangent there (both roots at t = 3).
        let h = cone
            .intersect(&ray((-3., 0., 0.), (1., 0., 0.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(3.0), v(-1.0, 0.0, 0.0)));
        // Level just above the apex: two nearby hits, the first normal points back.
        let h = cone
            .intersect(&ray((-3., 0., 0.01), (1., 0., 0.)), R::ZERO, big())
            .unwrap();
        assert!((h.t.to_f64() - 2.99).abs() <= tol);
        assert!(h.normal.x < R::ZERO);
    }

    fn capped_cases<R: Real>() {
        let r = R::from_f64;
        let cone = capped::<R>();
        // Down the axis from above: the top disc (radius 2) at z = 2.
        let h = cone
            .intersect(&ray((0., 0., 10.), (0., 0., -1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(8.0), v(0.0, 0.0, 1.0)));
        // Vertical at x = 0.5: top disc, then (past it) the side at z = 0.5 (exit).
        let e = ray::<R>((0.5, 0., 10.), (0., 0., -1.));
        let h = cone.intersect(&e, R::ZERO, big()).unwrap();
        assert_eq!((h.t, h.normal), (r(8.0), v(0.0, 0.0, 1.0)));
        let h = cone.intersect(&e, r(8.0), big()).unwrap();
        assert_eq!(h.t, r(9.5));
        assert!(h.normal.x > R::ZERO && h.normal.z < R::ZERO);
        // ... then the lower nappe at z = -0.5 (entry) and its disc at z = -1 (exit).
        let h = cone.intersect(&e, r(9.5), big()).unwrap();
        assert_eq!(h.t, r(10.5));
        assert!(h.normal.x > R::ZERO && h.normal.z > R::ZERO);
        let h = cone.intersect(&e, r(10.5), big()).unwrap();
        assert_eq!((h.t, h.normal), (r(11.0), v(0.0, 0.0, -1.0)));
        // Vertical outside the top disc's radius: misses everything.
        assert_eq!(
            cone.intersect(&ray((3., 0., 10.), (0., 0., -1.)), R::ZERO, big()),
            None
        );
        // Level above the top cut: the infinite cone would be hit, the capped one is not.
        let above = ray::<R>((5., 0., 3.), (-1., 0., 0.));
        assert_eq!(cone.intersect(&above, R::ZERO, big()), None);
        let inf = Cone::<R>::new(Extent::Infinite);
        assert_eq!(
            inf.intersect(&above, R::ZERO, big()).map(|h| h.t),
            Some(r(2.0))
        );
    }

    #[test]
    fn side_hits_inside_and_both_nappes() {
        // Tolerances: a few ULPs of coordinates up to 5.
        side_cases::<f64>(1e-14);
        side_cases::<f32>(4e-6);
    }

    #[test]
    fn parallel_rays_and_the_apex() {
        parallel_and_apex_cases::<f64>(1e-14);
        parallel_and_apex_cases::<f32>(4e-6);
    }

    #[test]
    fn capped_cone_has_discs() {
        capped_cases::<f64>();
        capped_cases::<f32>();
    }

    #[test]
    fn the_lectures_normal_is_the_outward_gradient() {
        // Points on the cone with exact arithmetic: both nappes, all quadrants.
        let points = [
            (3.0, 4.0, 5.0),
            (3.0, 4.0, -5.0),
            (-1.0, 0.0, 1.0),
            (0.0, -2.0, -2.0),
            (-6.0, 8.0, -10.0),
            (0.5, 0.0, 0.5),
        ];
        for (x, y, z) in points {
            let p = Vec3::new(x, y, z);
            let grad = Vec3::new(x, y, -z);
            let n = Cone::<f64>::lecture_normal(p);
            // Exactly z^2 times the gradient: parallel, same direction.
            assert_eq!(n, grad * (z * z), "{p:?}");
            assert_eq!(n.cross(grad), Vec3::ZERO);
            assert!(n.dot(grad) > 0.0);
            // Outward: moving along it leaves the solid x^2 + y^2 <= z^2.
            let q = p.add_scaled(1e-3, n.unit());
            assert!(q.x * q.x + q.y * q.y > q.z * q.z, "{p:?}");
            // The unit normal hits use has the same direction.
            let u = Cone::new(Extent::Infinite).unit_normal_at(p).unwrap();
            let nu = n.unit();
            assert!((u - nu).length() < 1e-15, "{u:?} {nu:?}");
        }
        // The same in f32.
        let n = Cone::<f32>::lecture_normal(Vec3::new(3.0, 4.0, -5.0));
        assert_eq!(n, Vec3::new(75.0, 100.0, 125.0));
        // The apex: the formula gives zero, the unit normal is undefined.
        assert_eq!(Cone::<f64>::lecture_normal(Vec3::ZERO), Vec3::ZERO);
        assert_eq!(
            Cone::new(Extent::<f64>::Infinite).unit_normal_at(Vec3::ZERO),
            None
        );
    }

    #[test]
    fn far_origin_near_the_surface_keeps_its_digits_in_f32() {
        // Found by the property tests: an origin ~1200 units away, just outside the lower
        // nappe, so c = x^2 + y^2 - z^2 cancels (1.6e6 down to 4.6e3) and, unrefined, the
        // f32 root is off by about 1e-4, a hit point 0.02 away along |D| = 215.
        let o = Vec3::new(-788.411_5_f32, 424.785_9, -893.012_3);
        let d = Vec3::new(132.522_16_f32, -71.261_68, 150.627_3);
        let cone = Cone::new(Extent::Infinite);
        let h = cone.intersect(&Ray::new(o, d), 0.0, 1e6).unwrap();
        let wide = |v: Vec3<f32>| Vec3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z));
        let h64 = Cone::new(Extent::Infinite)
            .intersect(&Ray::new(wide(o), wide(d)), 0.0, 1e6)
            .unwrap();
        let (p, p64) = (
            wide(Ray::new(o, d).at(h.t)),
            Ray::new(wide(o), wide(d)).at(h64.t),
        );
        // About the rounding of E + t D in f32 at |E| ~ 1300 (ULP 6e-5).
        assert!((p - p64).length() < 5e-4, "{p:?} vs {p64:?}");
    }

    #[test]
    fn cross_product_discriminant_equals_the_textbook_one() {
        // Small integers: every product is exact, so the identity must hold exactly.
        let vals = [-3.0, -1.0, 0.0, 2.0, 5.0];
        for &ex in &vals {
            for &ey in &vals {
                for &dz in &vals {
                    let (o, d) = (Vec3::new(ex, ey, 1.0), Vec3::new(2.0, -1.0, dz));
                    let a = d.x * d.x + d.y * d.y - d.z * d.z;
                    let b = o.x * d.x + o.y * d.y - o.z * d.z;
                    let c = o.x * o.x + o.y * o.y - o.z * o.z;
                    let w = o.cross(d);
                    assert_eq!(b * b - a * c, w.x * w.x + w.y * w.y - w.z * w.z);
                }
            }
        }
    }

    #[test]
    fn nan_gives_none() {
        let nan = f64::NAN;
        for cone in [Cone::<f64>::new(Extent::Infinite), capped()] {
            assert_eq!(
                cone.intersect(&ray((nan, 0., 1.), (-1., 0., 0.)), 0.0, 1e30),
                None
            );
            assert_eq!(
                cone.intersect(&ray((5., 0., 1.), (nan, 0., 0.)), 0.0, 1e30),
                None
            );
            assert_eq!(
                cone.intersect(&ray((5., 0., 1.), (0., 0., 0.)), 0.0, 1e30),
                None
            );
            assert_eq!(
                cone.intersect(&ray((5., 0., 1.), (-1., 0., 0.)), nan, 1e30),
                None
            );
        }
        let bad = Cone::new(Extent::Capped {
            z_min: f32::NAN,
            z_max: 1.0,
        });
        assert_eq!(
            bad.intersect(&ray((5., 0., 0.5), (-1., 0., 0.)), 0.0, 1e30),
            None
        );
    }

    #[test]
    fn validate_checks_the_cuts() {
        assert_eq!(Cone::new(Extent::<f64>::Infinite).validate(), Ok(()));
        assert_eq!(capped::<f32>().validate(), Ok(()));
        let upside_down = Extent::Capped {
            z_min: 2.0,
            z_max: -1.0,
        };
        assert!(Cone::new(upside_down).validate().is_err());
        let nan = Extent::Capped {
            z_min: f64::NAN,
            z_max: 1.0,
        };
        assert!(Cone::new(nan).validate().is_err());
    }
}
