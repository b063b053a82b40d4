//! The infinite plane `N.(X - p) = 0`.

use super::SurfaceHit;
use super::quadratic::{finite_hit, normalised};
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// An infinite plane through `point` with normal `normal` (any non-zero length).
///
/// The plane is one-sided only in its normal: every hit reports `normal` scaled to unit
/// length, whichever side the ray comes from ("outward" for a plane means along `normal`).
///
/// ```
/// use cardray::shapes::Plane;
/// use cardray::{Ray, Vec3};
/// let floor = Plane::new(Vec3::new(0.0_f64, 0.0, -1.0), Vec3::new(0.0, 0.0, 2.0));
/// let ray = Ray::new(Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.0, 0.0, -1.0));
/// let hit = floor.intersect(&ray, 0.0, 100.0).unwrap();
/// assert_eq!((hit.t, hit.normal), (4.0, Vec3::new(0.0, 0.0, 1.0)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane<R> {
    /// A point of the plane (the lecture's `v^1`).
    pub point: Vec3<R>,
    /// The normal `N`; it need not be unit length, hits report it normalised.
    pub normal: Vec3<R>,
}

impl<R: Copy> Plane<R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "plane";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A plane from a point on it and its normal.
    pub const fn new(point: Vec3<R>, normal: Vec3<R>) -> Self {
        Self { point, normal }
    }
}

impl<R: Real> Plane<R> {
    /// The hit with `t_min < t < t_max`: the lecture's `t = N.(p - E) / N.D`.
    ///
    /// - A ray parallel to the plane (`N.D == 0`, including a ray lying in it) misses, as
    ///   does any ray whose `t` is not finite (a nearly parallel ray overflowing).
    /// - The normal is `N / |N|` from either side: a ray from behind sees `N.D > 0`.
    /// - A zero normal (which [`Plane::validate`] rejects), a ray with a non-finite
    ///   component, or NaN anywhere gives `None`.
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        if !(ray.origin.is_finite() && ray.dir.is_finite()) {
            return None;
        }
        let n = self.normal;
        let denom = n.dot(ray.dir);
        if denom == R::ZERO {
            return None;
        }
        let t = n.dot(self.point - ray.origin) / denom;
        if !(t_min < t && t < t_max) {
            return None;
        }
        finite_hit(t, normalised(n)?)
    }
    /// A plane has no bounds.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        None
    }

    /// Whether the ray hits the shape with `t_min < t < t_max` (shadow rays).
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Checks that the point is finite and the normal finite and not zero.
    pub fn validate(&self) -> Result<(), &'static str> {
        if !self.point.is_finite() {
            return Err("plane point is not finite");
        }
        if !self.normal.is_finite() {
            return Err("plane normal is not finite");
        }
        if normalised(self.normal).is_none() {
            return Err("plane normal is zero");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::test_support::{big, v};

    /// z = 1, normal (0, 0, 2) (deliberately not unit).
    fn floor<R: Real>() -> Plane<R> {
        Plane::new(v(3.0, -2.0, 1.0), v(0.0, 0.0, 2.0))
    }

    fn cases<R: Real>(tol: f64) {
        let p = floor::<R>();
        let r = R::from_f64;
        let up = v::<R>(0.0, 0.0, 1.0);
        // From above: t = 4, unit normal.
        let down = Ray::new(v(0.5, 0.5, 5.0), v(0.0, 0.0, -1.0));
        let h = p.intersect(&down, R::ZERO, big()).unwrap();
        assert_eq!((h.t, h.normal, h.geometric_normal), (r(4.0), up, up));
        // From below: same normal (not turned to the ray), N.D > 0.
        let rising = Ray::new(v(0.5, 0.5, -1.0), v(0.0, 0.0, 1.0));
        let h = p.intersect(&rising, R::ZERO, big()).unwrap();
        assert_eq!((h.t, h.normal), (r(2.0), up));
        // Behind the origin, and t_max / t_min strict.
        let away = Ray::new(v(0.5, 0.5, 5.0), v(0.0, 0.0, 1.0));
        assert_eq!(p.intersect(&away, R::ZERO, big()), None);
        assert_eq!(p.intersect(&down, R::ZERO, r(4.0)), None);
        assert_eq!(p.intersect(&down, r(4.0), big()), None);
        // Parallel: above the plane, and lying in it.
        let level = Ray::new(v(0.0, 0.0, 5.0), v(1.0, 1.0, 0.0));
        assert_eq!(p.intersect(&level, R::ZERO, big()), None);
        let inside = Ray::new(v(0.0, 0.0, 1.0), v(1.0, 0.0, 0.0));
        assert_eq!(p.intersect(&inside, R::ZERO, big()), None);
        // Oblique with a non-unit direction: the same point for D and 3 D.
        let o = v::<R>(0.25, -1.0, 4.0);
        let d = v::<R>(0.3, 0.7, -1.1);
        let h1 = p.intersect(&Ray::new(o, d), R::ZERO, big()).unwrap();
        let h3 = p
            .intersect(&Ray::new(o, d * r(3.0)), R::ZERO, big())
            .unwrap();
        let (x1, x3) = (Ray::new(o, d).at(h1.t), Ray::new(o, d * r(3.0)).at(h3.t));
        for (a, b) in [(x1.x, x3.x), (x1.y, x3.y), (x1.z, x3.z)] {
            assert!((a.to_f64() - b.to_f64()).abs() <= tol, "{x1:?} {x3:?}");
        }
        // On the plane: z = 1 up to rounding.
        assert!((x1.z.to_f64() - 1.0).abs() <= tol);
        // NaN in the ray or the interval: None.
        let nan = R::from_f64(f64::NAN);
        assert_eq!(
            p.intersect(&Ray::new(v(nan.to_f64(), 0.0, 5.0), d), R::ZERO, big()),
            None
        );
        assert_eq!(p.intersect(&down, nan, big()), None);
        // An (invalid) zero normal: None, not NaN.
        let zero = Plane::new(Vec3::<R>::ZERO, Vec3::ZERO);
        assert_eq!(zero.intersect(&down, R::ZERO, big()), None);
        // A normal too short to square still normalises.
        let tiny = Plane::new(Vec3::<R>::ZERO, v(0.0, -1e-30, 0.0));
        let toward = Ray::new(v(0.0, 2.0, 0.0), v(0.0, -1.0, 0.0));
        let h = tiny.intersect(&toward, R::ZERO, big()).unwrap();
        assert_eq!((h.t, h.normal), (r(2.0), v(0.0, -1.0, 0.0)));
    }

    #[test]
    fn hits_misses_parallel_and_non_unit_f64() {
        // Tolerance: a few ULPs of coordinates near 4.
        cases::<f64>(4e-15);
    }

    #[test]
    fn hits_misses_parallel_and_non_unit_f32() {
        cases::<f32>(2e-6);
    }

    #[test]
    fn validate_rejects_bad_numbers() {
        let o = Vec3::<f64>::ZERO;
        assert_eq!(Plane::new(o, Vec3::new(0.0, 1.0, 0.0)).validate(), Ok(()));
        assert!(Plane::new(o, Vec3::ZERO).validate().is_err());
        assert!(
            Plane::new(o, Vec3::new(f64::NAN, 1.0, 0.0))
                .validate()
                .is_err()
        );
        assert!(
            Plane::new(o, Vec3::new(f64::INFINITY, 0.0, 0.0))
                .validate()
                .is_err()
        );
        assert!(
            Plane::new(Vec3::new(0.0, f64::NAN, 0.0), Vec3::new(0.0, 1.0, 0.0))
                .validate()
                .is_err()
        );
    }
}
