//! The cylinder `x^2 + y^2 = r^2` about the z axis: the lecture's infinite unit cylinder
//! scaled by `r`, optionally cut at two heights and closed by discs.

use super::quadratic::{
    Nearest, Part, Span, cap_normal, finite_hit, normalised, roots_with_discriminant, slab_span,
};
use super::{Extent, SurfaceHit};
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// A cylinder of radius `radius` about the z axis.
///
/// With [`Extent::Capped`] it is the closed solid `x^2 + y^2 <= r^2`,
/// `z_min <= z <= z_max`: the side between the cuts and two discs (bottom normal `-z`, top
/// normal `+z`).
///
/// ```
/// use cardray::shapes::{Cylinder, Extent};
/// use cardray::{Ray, Vec3};
/// let can = Cylinder::new(2.0_f64, Extent::Capped { z_min: 0.0, z_max: 1.0 });
/// let side = Ray::new(Vec3::new(5.0, 0.0, 0.5), Vec3::new(-1.0, 0.0, 0.0));
/// let hit = can.intersect(&side, 0.0, 100.0).unwrap();
/// assert_eq!((hit.t, hit.normal), (3.0, Vec3::new(1.0, 0.0, 0.0)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder<R> {
    /// The radius `r` (positive).
    pub radius: R,
    /// Infinite, or cut and capped.
    pub extent: Extent<R>,
}

impl<R: Copy> Cylinder<R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "cylinder";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A cylinder from its radius and extent.
    pub const fn new(radius: R, extent: Extent<R>) -> Self {
        Self { radius, extent }
    }
}

impl<R: Real> Cylinder<R> {
    /// The nearest hit with `t_min < t < t_max`.
    ///
    /// The side is the lecture's quadratic, `a = Dx^2 + Dy^2`, `b' = Ex Dx + Ey Dy`,
    /// `c = Ex^2 + Ey^2 - r^2`, with the discriminant in Haines et al.'s form (in the xy
    /// plane): `a (r^2 - |f - (b'/a) d|^2)`, `f = (Ex, Ey)`, `d = (Dx, Dy)`. The ray is
    /// inside the infinite cylinder between the two roots; a capped cylinder intersects
    /// that span with the slab `z_min <= z <= z_max` (the later entry, the earlier exit),
    /// so a cap is hit exactly where the ray crosses its plane inside the side, with no
    /// separate disc test and no crack at the rim.
    ///
    /// - A ray parallel to the axis (`a == 0`) never hits the side; inside the radius
    ///   (boundary included) it can hit the caps.
    /// - A ray tangent to the side (discriminant exactly zero) counts as one hit, normal
    ///   perpendicular to `D`; likewise a ray through the rim.
    /// - From inside, the exit hit is returned (side or cap), normal outward.
    /// - A ray with a non-finite component, or NaN anywhere, gives `None`.
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        if !(ray.origin.is_finite() && ray.dir.is_finite()) {
            return None;
        }
        let (o, d) = (ray.origin, ray.dir);
        let slab = slab_span(&self.extent, o.z, d.z)?;
        let r2 = self.radius * self.radius;
        let a = d.x * d.x + d.y * d.y;
        let c = o.x * o.x + o.y * o.y - r2;
        let side = if a > R::ZERO {
            let half_b = o.x * d.x + o.y * d.y;
            let k = half_b / a;
            let (lx, ly) = (o.x - k * d.x, o.y - k * d.y);
            let disc = a * (r2 - (lx * lx + ly * ly));
            let (t0, t1) = roots_with_discriminant(a, half_b, c, disc)?;
            Span::between(t0, t1)
        } else if c <= R::ZERO {
            // Parallel to the axis, within the radius: inside the side all along.
            Span::ALL
        } else {
            return None;
        };
        let mut nearest = Nearest::new(t_min, t_max);
        side.clip(slab)?.offer_ends(&mut nearest);
        let (t, part) = nearest.into_best()?;
        let normal = match part {
            Part::Side => self.side_normal_at(ray.at(t)),
            cap => cap_normal(cap),
        };
        finite_hit(t, normal)
    }

    /// The outward unit normal of the side at `point`: the lecture's `(x, y, 0)`, divided
    /// by `r` for this radius.
    ///
    /// Computed as `(x, y, 0) / |(x, y)|`, equal to `(x, y, 0) / r` on the surface and unit
    /// length even for a rounded hit point. On the axis itself (no direction) it returns
    /// `+x` rather than NaN.
    pub fn side_normal_at(&self, point: Vec3<R>) -> Vec3<R> {
        normalised(Vec3::new(point.x, point.y, R::ZERO)).unwrap_or(Vec3::new(
            R::ONE,
            R::ZERO,
            R::ZERO,
        ))
    }
    /// The box around a capped cylinder; `None` for an infinite one.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        let Extent::Capped { z_min, z_max } = self.extent else {
            return None;
        };
        let r = self.radius.abs();
        Some(Aabb::new(Vec3::new(-r, -r, z_min), Vec3::new(r, r, z_max)))
    }

    /// Whether the ray hits the shape with `t_min < t < t_max` (shadow rays).
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Checks that the radius is finite and positive and the cuts finite with
    /// `z_min < z_max`.
    pub fn validate(&self) -> Result<(), &'static str> {
        if !(self.radius > R::ZERO && self.radius.is_finite()) {
            return Err("cylinder radius must be positive and finite");
        }
        validate_extent(&self.extent)
    }
}

/// Checks a capped extent's cuts: finite, `z_min < z_max`.
pub(super) fn validate_extent<R: Real>(extent: &Extent<R>) -> Result<(), &'static str> {
    match *extent {
        Extent::Infinite => Ok(()),
        Extent::Capped { z_min, z_max } => {
            if !(z_min.is_finite() && z_max.is_finite()) {
                Err("extent cuts must be finite")
            } else if z_min < z_max {
                Ok(())
            } else {
                Err("extent needs z_min < z_max")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::test_support::{big, ray, v};

    fn close<R: Real>(a: Vec3<R>, b: Vec3<R>, tol: f64) -> bool {
        let d = a - b;
        d.x.to_f64().abs() <= tol && d.y.to_f64().abs() <= tol && d.z.to_f64().abs() <= tol
    }

    fn infinite<R: Real>() -> Cylinder<R> {
        Cylinder::new(R::from_f64(2.0), Extent::Infinite)
    }

    fn capped<R: Real>() -> Cylinder<R> {
        Cylinder::new(
            R::from_f64(2.0),
            Extent::Capped {
                z_min: R::from_f64(-1.0),
                z_max: R::from_f64(3.0),
            },
        )
    }

    fn side_cases<R: Real>(tol: f64) {
        let r = R::from_f64;
        for c in [infinite::<R>(), capped()] {
            // From outside, head-on: x = 2 at t = 3 (exact), normal +x.
            let h = c
                .intersect(&ray((5., 0., 0.), (-1., 0., 0.)), R::ZERO, big())
                .unwrap();
            assert_eq!((h.t, h.normal), (r(3.0), v(1.0, 0.0, 0.0)));
            // Behind: rejected. t_max strict; past the near root, the exit (normal -x).
            let e = ray::<R>((5., 0., 0.), (-1., 0., 0.));
            assert_eq!(
                c.intersect(&ray((5., 0., 0.), (1., 0., 0.)), R::ZERO, big()),
                None
            );
            assert_eq!(c.intersect(&e, R::ZERO, r(3.0)), None);
            let h = c.intersect(&e, r(3.0), big()).unwrap();
            assert_eq!((h.t, h.normal), (r(7.0), v(-1.0, 0.0, 0.0)));
            // Inside: the exit.
            let h = c
                .intersect(&ray((0., 0., 0.), (0., 1., 0.)), R::ZERO, big())
                .unwrap();
            assert_eq!((h.t, h.normal), (r(2.0), v(0.0, 1.0, 0.0)));
            // Tangent (discriminant exactly 0): one hit at (2, 0, 0), N.D = 0.
            let h = c
                .intersect(&ray((2., -5., 0.), (0., 1., 0.)), R::ZERO, big())
                .unwrap();
            assert_eq!((h.t, h.normal), (r(5.0), v(1.0, 0.0, 0.0)));
            assert_eq!(
                c.intersect(&ray((2.001, -5., 0.), (0., 1., 0.)), R::ZERO, big()),
                None
            );
            // Off-centre chord at x = 1.2: enters at y = -1.6, normal (0.6, -0.8, 0).
            let e = ray::<R>((1.2, -5., 0.5), (0., 1., 0.));
            let h = c.intersect(&e, R::ZERO, big()).unwrap();
            assert!((h.t.to_f64() - 3.4).abs() <= tol, "{:?}", h.t);
            assert!(close(h.normal, v(0.6, -0.8, 0.0), tol), "{:?}", h.normal);
            // The same ray with D scaled by 3 and tilted in z: same point.
            let d3 = v::<R>(0.0, 3.0, 0.3);
            let e1 = Ray::new(e.origin, d3 * r(1.0 / 3.0));
            let (h1, h3) = (
                c.intersect(&e1, R::ZERO, big()).unwrap(),
                c.intersect(&Ray::new(e.origin, d3), R::ZERO, big())
                    .unwrap(),
            );
            assert!(close(e1.at(h1.t), Ray::new(e.origin, d3).at(h3.t), tol));
            // Parallel to the axis, from outside: nothing.
            assert_eq!(
                c.intersect(&ray((3., 0., -5.), (0., 0., 1.)), R::ZERO, big()),
                None
            );
        }
    }

    fn axis_and_cap_cases<R: Real>() {
        let r = R::from_f64;
        let (inf, cap) = (infinite::<R>(), capped::<R>());
        // Parallel to the axis inside the radius: the infinite one is never hit ...
        let up = ray::<R>((0.5, 0., 0.), (0., 0., 1.));
        assert_eq!(inf.intersect(&up, R::ZERO, big()), None);
        // ... the capped one is left through a disc.
        let h = cap.intersect(&up, R::ZERO, big()).unwrap();
        assert_eq!((h.t, h.normal), (r(3.0), v(0.0, 0.0, 1.0)));
        let h = cap
            .intersect(&ray((0.5, 0., 0.), (0., 0., -2.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(0.5), v(0.0, 0.0, -1.0)));
        // From below, outside: enters the bottom disc, N.D < 0.
        let h = cap
            .intersect(&ray((0.5, 0., -5.), (0., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(4.0), v(0.0, 0.0, -1.0)));
        // On the side's surface, parallel: only the rim of the discs (inclusive).
        let h = cap
            .intersect(&ray((2., 0., -5.), (0., 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(4.0), v(0.0, 0.0, -1.0)));
        // Horizontal above the top: misses the capped one, hits the infinite one.
        let above = ray::<R>((5., 0., 4.), (-1., 0., 0.));
        assert_eq!(cap.intersect(&above, R::ZERO, big()), None);
        assert_eq!(
            inf.intersect(&above, R::ZERO, big()).map(|h| h.t),
            Some(r(3.0))
        );
        // Oblique from above onto the top disc: z = 3 at t = 7, x = 0.7.
        let h = cap
            .intersect(&ray((0., 0., 10.), (0.1, 0., -1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(7.0), v(0.0, 0.0, 1.0)));
        // Inside, leaving through the top disc rather than the side.
        let h = cap
            .intersect(&ray((0., 0., 0.), (0.25, 0., 1.)), R::ZERO, big())
            .unwrap();
        assert_eq!((h.t, h.normal), (r(3.0), v(0.0, 0.0, 1.0)));
    }

    fn nan_cases<R: Real>() {
        let nan = f64::NAN;
        for c in [infinite::<R>(), capped()] {
            assert_eq!(
                c.intersect(&ray((nan, 0., 0.), (-1., 0., 0.)), R::ZERO, big()),
                None
            );
            assert_eq!(
                c.intersect(&ray((5., 0., 0.), (-1., 0., nan)), R::ZERO, big()),
                None
            );
            assert_eq!(
                c.intersect(&ray((5., 0., 0.), (0., 0., 0.)), R::ZERO, big()),
                None
            );
            let e = ray::<R>((5., 0., 0.), (-1., 0., 0.));
            assert_eq!(c.intersect(&e, R::from_f64(nan), big()), None);
        }
        let bad = Cylinder::new(R::from_f64(nan), Extent::Infinite);
        assert_eq!(
            bad.intersect(&ray((5., 0., 0.), (-1., 0., 0.)), R::ZERO, big()),
            None
        );
    }

    #[test]
    fn side_hits_misses_tangent_inside_f64_f32() {
        // Tolerances: a few ULPs at coordinates near 5.
        side_cases::<f64>(1e-14);
        side_cases::<f32>(4e-6);
    }

    #[test]
    fn axis_parallel_rays_and_caps_f64_f32() {
        axis_and_cap_cases::<f64>();
        axis_and_cap_cases::<f32>();
    }

    #[test]
    fn nan_gives_none_f64_f32() {
        nan_cases::<f64>();
        nan_cases::<f32>();
    }

    #[test]
    fn a_far_ray_entering_at_the_rim_is_not_lost_in_f32() {
        // Found by the property tests before caps were clipped spans: from 1260 units away
        // the side's z test and the top disc's radius test both rejected the entry at the
        // rim, and the exit (bottom disc, N.D > 0) came back as the first hit.
        fn case<R: Real>() -> (Cylinder<R>, Ray<R>) {
            let r = R::from_f64;
            let cut = Extent::Capped {
                z_min: r(3.539132065251343),
                z_max: r(3.639132065251343),
            };
            let o = v(777.2709339493985, 99.98690782108386, 988.6026698698491);
            let d = v(-777.7683967189352, -97.12213694546782, -990.3631160298266);
            (Cylinder::new(r(4.988368513105099), cut), Ray::new(o, d))
        }
        let (c, e) = case::<f32>();
        let h = c.intersect(&e, 0.0, 1e6).unwrap();
        assert!(h.normal.dot(e.dir) < 0.0, "{h:?}");
        // f64 agrees on the place (it enters through the side just below the rim).
        let (c64, e64) = case::<f64>();
        let h64 = c64.intersect(&e64, 0.0, 1e6).unwrap();
        assert!(h64.normal.dot(e64.dir) < 0.0);
        assert!((f64::from(h.t) - h64.t).abs() < 1e-6, "{} {}", h.t, h64.t);
    }

    #[test]
    fn side_normal_is_the_lectures() {
        let c = Cylinder::new(2.0_f64, Extent::Infinite);
        // (x, y, 0) / r, whatever the height.
        assert_eq!(
            c.side_normal_at(Vec3::new(0.0, -2.0, 7.0)),
            Vec3::new(0.0, -1.0, 0.0)
        );
        let n = c.side_normal_at(Vec3::new(1.2, 1.6, -3.0));
        assert!((n.x - 0.6).abs() < 1e-15 && (n.y - 0.8).abs() < 1e-15 && n.z == 0.0);
        // The unit cylinder: N = (x, y, 0) exactly for axis points.
        let unit = Cylinder::new(1.0_f32, Extent::Infinite);
        assert_eq!(
            unit.side_normal_at(Vec3::new(-1.0, 0.0, 0.5)),
            Vec3::new(-1.0, 0.0, 0.0)
        );
        // On the axis: +x, not NaN.
        assert_eq!(
            c.side_normal_at(Vec3::new(0.0, 0.0, 1.0)),
            Vec3::new(1.0, 0.0, 0.0)
        );
    }

    #[test]
    fn validate_rejects_bad_numbers() {
        assert_eq!(capped::<f64>().validate(), Ok(()));
        assert_eq!(infinite::<f32>().validate(), Ok(()));
        assert!(Cylinder::new(0.0_f64, Extent::Infinite).validate().is_err());
        assert!(
            Cylinder::new(f64::NAN, Extent::Infinite)
                .validate()
                .is_err()
        );
        let flat = Extent::Capped {
            z_min: 1.0,
            z_max: 1.0,
        };
        assert!(Cylinder::new(1.0_f64, flat).validate().is_err());
        let open = Extent::Capped {
            z_min: 0.0,
            z_max: f64::INFINITY,
        };
        assert!(Cylinder::new(1.0_f64, open).validate().is_err());
    }
}
