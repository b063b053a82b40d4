//! The sphere `|X - c| = r`: the lecture's unit sphere `x^2 + y^2 + z^2 = 1`, moved and
//! scaled.

use super::SurfaceHit;
use super::quadratic::{Nearest, finite_hit, normalised, roots_with_discriminant};
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// A sphere (a shape only; minray's [`crate::minray::Sphere`] carries a material as well).
///
/// ```
/// use cardray::shapes::Sphere;
/// use cardray::{Ray, Vec3};
/// let s = Sphere::new(Vec3::new(0.0_f64, 0.0, 5.0), 1.0);
/// let hit = s.intersect(&Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)), 0.0, 100.0);
/// assert_eq!(hit.map(|h| (h.t, h.normal)), Some((4.0, Vec3::new(0.0, 0.0, -1.0))));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere<R> {
    /// The centre `c`.
    pub centre: Vec3<R>,
    /// The radius `r` (positive).
    pub radius: R,
}

impl<R: Copy> Sphere<R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "sphere";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A sphere from its centre and radius.
    pub const fn new(centre: Vec3<R>, radius: R) -> Self {
        Self { centre, radius }
    }
}

impl<R: Real> Sphere<R> {
    /// The nearest hit with `t_min < t < t_max`.
    ///
    /// With `f = E - c`, the ray gives `a t^2 + 2 b' t + c' = 0` with `a = D.D`,
    /// `b' = f.D`, `c' = f.f - r^2`. The discriminant is *not* `b'^2 - a c'` (which cancels
    /// for a small sphere far away), but Haines et al.'s
    ///
    /// ```text
    /// b'^2 - a c' = a (r^2 - |f - (b'/a) D|^2)
    /// ```
    ///
    /// where `f - (b'/a) D` is the vector from the centre to the nearest point of the ray's
    /// line (the `b'/a` makes it right for non-unit `D`). The roots then come from the
    /// stable quadratic ([`crate::shapes::solve_quadratic`]).
    ///
    /// - A tangent ray (discriminant exactly zero) counts: one hit, normal perpendicular
    ///   to `D`.
    /// - From inside, the near root is behind the origin and the exit hit is returned
    ///   (normal along `D`, still outward).
    /// - An origin on the surface (within a few ULPs of `f.f`) never hits the surface at
    ///   `t ~ 0`: leaving, nothing; entering, the far side. This keeps huge spheres (walls
    ///   of radius 1e5) from shadowing themselves, which no origin offset can prevent once
    ///   the offset is below the spacing of the centre's coordinates.
    /// - A zero direction, a ray with a non-finite component, or NaN anywhere gives `None`
    ///   (so does a direction whose `D.D` overflows).
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        if !(ray.origin.is_finite() && ray.dir.is_finite()) {
            return None;
        }
        let d = ray.dir;
        let f = ray.origin - self.centre;
        let a = d.dot(d);
        // False for a zero direction and for NaN.
        let moving = a > R::ZERO;
        if !moving {
            return None;
        }
        let half_b = f.dot(d);
        let r2 = self.radius * self.radius;
        let off_line = f - d * (half_b / a);
        let disc = a * (r2 - off_line.dot(off_line));
        let f2 = f.dot(f);
        let c = f2 - r2;
        // An origin on the surface, to within the rounding of `f.f` (a few ULPs of it:
        // for a big sphere that is more than any offset of the origin can move, because
        // `f = E - c` rounds at the scale of the centre): it cannot hit the surface it
        // stands on. Leaving, it hits nothing more; entering, only the far side, at
        // t = -2 b' / a.
        let rounding = R::from_i32(4) * (f2 + r2).ulp();
        if c.abs() <= rounding {
            if !(half_b < R::ZERO) {
                return None;
            }
            let t = -(half_b + half_b) / a;
            if !(t > t_min && t < t_max) {
                return None;
            }
            return finite_hit(t, self.unit_normal_at(ray.at(t)));
        }
        let (t0, t1) = roots_with_discriminant(a, half_b, c, disc)?;
        let mut nearest = Nearest::new(t_min, t_max);
        nearest.offer(t0, ());
        nearest.offer(t1, ());
        let (t, ()) = nearest.into_best()?;
        finite_hit(t, self.unit_normal_at(ray.at(t)))
    }

    /// The outward unit normal at a point of the surface: `(X - c) / r`, which is `N = X`
    /// for the lecture's unit sphere at the origin.
    ///
    /// It is computed as `(X - c) / |X - c|`, which equals `(X - c) / r` on the surface and
    /// stays unit length when `X` is a rounded hit point slightly off it. At the centre
    /// itself (no direction) it returns `+z`, so it never yields NaN.
    pub fn unit_normal_at(&self, point: Vec3<R>) -> Vec3<R> {
        normalised(point - self.centre).unwrap_or(Vec3::new(R::ZERO, R::ZERO, R::ONE))
    }
    /// The box from `centre - r` to `centre + r`.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        let r = self.radius.abs();
        let r = Vec3::new(r, r, r);
        Some(Aabb::new(self.centre - r, self.centre + r))
    }

    /// Whether the ray hits the shape with `t_min < t < t_max` (shadow rays).
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Checks that the centre is finite and the radius finite and positive.
    pub fn validate(&self) -> Result<(), &'static str> {
        if !self.centre.is_finite() {
            return Err("sphere centre is not finite");
        }
        if !(self.radius > R::ZERO && self.radius.is_finite()) {
            return Err("sphere radius must be positive and finite");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::test_support::{big, ray, v};

    #[test]
    fn a_huge_sphere_does_not_shadow_itself() {
        // smallpt's floor: radius 1e5, centre 1e5 below the plane z = 0. In f32 the centre's
        // spacing is 2^-7, so points on the floor are only known to that; shadow rays from
        // them (leaving the surface) must still not hit the floor again.
        let floor = Sphere::new(Vec3::new(0.0_f32, 0.0, -1.0e5), 1.0e5);
        let mut hits = 0;
        for i in 0..200 {
            let x = -3.0 + 0.03 * i as f32;
            let down = Ray::new(Vec3::new(x, 0.7, 5.0), Vec3::new(0.01, 0.02, -1.0).unit());
            let Some(h) = floor.intersect(&down, 0.0, f32::MAX) else {
                continue;
            };
            let p = down.at(h.t);
            let up = Ray::new(p, Vec3::new(0.3, -0.2, 1.0).unit());
            hits += usize::from(floor.intersect(&up, 0.0, f32::MAX).is_some());
        }
        assert_eq!(hits, 0);
        // A ray from the surface going in still finds the far side.
        let s = Sphere::new(Vec3::new(0.0_f64, 0.0, 5.0), 1.0);
        let h = s.intersect(
            &Ray::new(Vec3::new(0.0, 0.0, 4.0), Vec3::new(0.0, 0.0, 1.0)),
            0.0,
            100.0,
        );
        assert_eq!(h.map(|h| h.t), Some(2.0));
    }

    fn close<R: Real>(a: Vec3<R>, b: Vec3<R>, tol: f64) -> bool {
        let d = a - b;
        d.x.to_f64().abs() <= tol && d.y.to_f64().abs() <= tol && d.z.to_f64().abs() <= tol
    }

    /// A unit sphere centred at (0, 0, 5).
    fn unit_at_5<R: Real>() -> Sphere<R> {
        Sphere::new(v(0.0, 0.0, 5.0), R::ONE)
    }

    fn hit_miss_inside_tangent<R: Real>() {
        let s = unit_at_5::<R>();
        let r = R::from_f64;
        // Head-on: enters at z = 4 (exact), normal -z.
        let h = s
            .intersect(&ray((0., 0., 0.), (0., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(4.0), v(0.0, 0.0, -1.0)));
        assert_eq!(h.geometric_normal, h.normal);
        // Miss: aimed beside it.
        assert_eq!(
            s.intersect(&ray((2., 0., 0.), (0., 0., 1.)), R::ZERO, big()),
            None
        );
        // Behind the origin: rejected.
        assert_eq!(
            s.intersect(&ray((0., 0., 0.), (0., 0., -1.)), R::ZERO, big()),
            None
        );
        // Inside (at the centre): the exit hit, normal along D (outward).
        let h = s
            .intersect(&ray((0., 0., 5.), (0., 1., 0.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(1.0), v(0.0, 1.0, 0.0)));
        // Tangent: discriminant exactly 0, counts as one hit at (0, 1, 5), N.D = 0.
        let h = s
            .intersect(&ray((0., 1., 0.), (0., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(5.0), v(0.0, 1.0, 0.0)));
        // Just outside the tangent: a miss.
        assert_eq!(
            s.intersect(&ray((0., 1.0001, 0.), (0., 0., 1.)), R::ZERO, big()),
            None
        );
    }

    fn interval_is_open<R: Real>() {
        let s = unit_at_5::<R>();
        let r = R::from_f64;
        let e = ray((0., 0., 0.), (0., 0., 1.));
        // t_max respected, strictly.
        assert_eq!(s.intersect(&e, R::ZERO, r(3.5)), None);
        assert_eq!(s.intersect(&e, R::ZERO, r(4.0)), None);
        // t_min strictly: at t_min = 4 the far root (exit, normal +z) is the answer.
        let h = s.intersect(&e, r(4.0), big()).unwrap();
        assert_eq!((h.t, h.normal), (r(6.0), v(0.0, 0.0, 1.0)));
        assert_eq!(s.intersect(&e, r(6.0), big()), None);
    }

    fn off_axis_and_non_unit<R: Real>(tol: f64) {
        let s = unit_at_5::<R>();
        // Ray along z at x = 0.6: enters at z = 5 - 0.8, normal (0.6, 0, -0.8).
        let h = s
            .intersect(&ray((0.6, 0., 0.), (0., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert!((h.t.to_f64() - 4.2).abs() <= tol, "{:?}", h.t);
        assert!(close(h.normal, v(0.6, 0.0, -0.8), tol), "{:?}", h.normal);
        // The same ray with D scaled by 3 (not a power of two): same point, t / 3.
        let e = ray((0.6, 0., 0.), (0., 0., 1.));
        let scaled = Ray::new(e.origin, e.dir * R::from_f64(3.0));
        let h3 = s.intersect(&scaled, R::ZERO, big()).unwrap();
        assert!(close(scaled.at(h3.t), e.at(h.t), tol));
        assert!(close(h3.normal, h.normal, tol));
        // An oblique direction scaled by 0.25 (exact): t exactly 4 times larger.
        let d = v::<R>(-0.02, -0.05, 1.0);
        let o = v::<R>(0.1, 0.3, -1.0);
        let h1 = s.intersect(&Ray::new(o, d), R::ZERO, big()).unwrap();
        let hq = s
            .intersect(&Ray::new(o, d * R::from_f64(0.25)), R::ZERO, big())
            .unwrap();
        assert_eq!(hq.t, h1.t * R::from_f64(4.0));
        assert_eq!(hq.normal, h1.normal);
    }

    fn lecture_normal_table<R: Real>(tol: f64) {
        // N = X for the unit sphere at the origin.
        let unit = Sphere::new(Vec3::<R>::ZERO, R::ONE);
        for p in [v(1.0, 0.0, 0.0), v(0.0, -1.0, 0.0), v(0.0, 0.0, 1.0)] {
            assert_eq!(unit.unit_normal_at(p), p);
        }
        let p = v::<R>(0.6, 0.0, 0.8);
        assert!(close(unit.unit_normal_at(p), p, tol));
        // (X - c) / r elsewhere.
        let s = Sphere::new(v::<R>(1.0, 2.0, 3.0), R::from_f64(2.0));
        assert_eq!(s.unit_normal_at(v(1.0, 2.0, 1.0)), v(0.0, 0.0, -1.0));
        assert!(close(
            s.unit_normal_at(v(2.2, 2.0, 4.6)),
            v(0.6, 0.0, 0.8),
            tol
        ));
        // The centre has no direction: +z rather than NaN.
        assert_eq!(s.unit_normal_at(s.centre), v(0.0, 0.0, 1.0));
    }

    fn nan_and_degenerate<R: Real>() {
        let s = unit_at_5::<R>();
        let nan = f64::NAN;
        assert_eq!(
            s.intersect(&ray((nan, 0., 0.), (0., 0., 1.)), R::ZERO, big()),
            None
        );
        assert_eq!(
            s.intersect(&ray((0., 0., 0.), (0., nan, 1.)), R::ZERO, big()),
            None
        );
        assert_eq!(
            s.intersect(&ray((0., 0., 0.), (0., 0., 0.)), R::ZERO, big()),
            None
        );
        let e = ray((0., 0., 0.), (0., 0., 1.));
        assert_eq!(s.intersect(&e, R::from_f64(nan), big()), None);
        assert_eq!(s.intersect(&e, R::ZERO, R::from_f64(nan)), None);
        let bad = Sphere::new(v::<R>(0.0, 0.0, 5.0), R::from_f64(nan));
        assert_eq!(bad.intersect(&e, R::ZERO, big()), None);
    }

    #[test]
    fn hit_miss_inside_tangent_f64_f32() {
        hit_miss_inside_tangent::<f64>();
        hit_miss_inside_tangent::<f32>();
    }

    #[test]
    fn interval_is_open_f64_f32() {
        interval_is_open::<f64>();
        interval_is_open::<f32>();
    }

    #[test]
    fn off_axis_and_non_unit_direction() {
        // Tolerances: a few ULPs of the coordinates (about 5).
        off_axis_and_non_unit::<f64>(1e-14);
        off_axis_and_non_unit::<f32>(2e-6);
    }

    #[test]
    fn normal_is_the_lectures() {
        lecture_normal_table::<f64>(1e-15);
        lecture_normal_table::<f32>(1e-6);
    }

    #[test]
    fn nan_and_degenerate_rays_give_none() {
        nan_and_degenerate::<f64>();
        nan_and_degenerate::<f32>();
    }

    #[test]
    fn small_far_sphere_in_f32_keeps_hit_and_miss_right() {
        // Haines et al.'s case: a unit sphere 1e4 away, aimed at points across its disc,
        // unit directions. The naive b'^2 - c loses about log2(1e8) bits and calls many
        // rays wrongly; the stable form calls every ray whose aim is clearly (2 % of r)
        // inside or outside right.
        let s = Sphere::<f32>::new(Vec3::new(0.0, 1.0e4, 0.0), 1.0);
        let (mut naive_wrong, mut stable_wrong) = (0, 0);
        for i in -40..=40 {
            let x = i as f32 * 0.05; // aim offsets from -2 to 2
            if (x.abs() - 1.0).abs() < 0.02 {
                continue;
            }
            let d = Vec3::new(x, 1.0e4, 0.0).unit();
            let truth = x.abs() < 1.0;
            let f = Vec3::ZERO - s.centre;
            let b = f.dot(d);
            let naive = b * b - (f.dot(f) - 1.0) >= 0.0;
            naive_wrong += usize::from(naive != truth);
            let hit = s.intersect(&Ray::new(Vec3::ZERO, d), 0.0, 1e30).is_some();
            stable_wrong += usize::from(hit != truth);
        }
        assert_eq!(stable_wrong, 0);
        assert!(naive_wrong > 10, "naive wrong {naive_wrong} times");
    }

    #[test]
    fn validate_rejects_bad_numbers() {
        assert_eq!(Sphere::new(Vec3::<f64>::ZERO, 1.0).validate(), Ok(()));
        assert!(Sphere::new(Vec3::<f64>::ZERO, 0.0).validate().is_err());
        assert!(Sphere::new(Vec3::<f64>::ZERO, -1.0).validate().is_err());
        assert!(Sphere::new(Vec3::<f64>::ZERO, f64::NAN).validate().is_err());
        assert!(
            Sphere::new(Vec3::<f32>::ZERO, f32::INFINITY)
                .validate()
                .is_err()
        );
        assert!(
            Sphere::new(Vec3::new(f64::NAN, 0.0, 0.0), 1.0)
                .validate()
                .is_err()
        );
    }
}
