//! The two conservative margins every structure relies on (see the module notes of
//! [`super`]): boxes grown by [`padded`], ray-box intervals widened by [`RayBox`].

use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// A ray prepared for slab tests: origin and the reciprocal of each direction component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayBox<R> {
    /// The ray's origin.
    pub origin: Vec3<R>,
    /// The ray's direction.
    pub dir: Vec3<R>,
    /// `1 / dir`, component by component (infinite for a zero component).
    pub inv: Vec3<R>,
}

impl<R: Real> RayBox<R> {
    /// Prepares `ray`.
    #[inline]
    pub fn new(ray: &Ray<R>) -> Self {
        let d = ray.dir;
        Self {
            origin: ray.origin,
            dir: d,
            inv: Vec3::new(R::ONE / d.x, R::ONE / d.y, R::ONE / d.z),
        }
    }

    /// The widened range of `t` in which the ray is inside `b`, clipped to
    /// `[t_min, t_max]`; `None` if it is empty. NaN (a ray in a face plane, `0 * inf`)
    /// leaves that axis unconstrained.
    #[inline]
    pub fn interval(&self, b: &Aabb<R>, t_min: R, t_max: R) -> Option<(R, R)> {
        let (enter, exit) = self.slabs(b);
        let enter = widen_down(enter);
        let exit = widen_up(exit);
        let enter = if enter > t_min { enter } else { t_min };
        let exit = if exit < t_max { exit } else { t_max };
        (enter <= exit).then_some((enter, exit))
    }

    /// The exact-arithmetic slab interval, not widened, not clipped: `(-inf, inf)` for an
    /// axis the ray does not move along and starts inside of (NaN is skipped).
    #[inline]
    pub fn slabs(&self, b: &Aabb<R>) -> (R, R) {
        let mut enter = R::from_f64(f64::NEG_INFINITY);
        let mut exit = R::from_f64(f64::INFINITY);
        for axis in 0..3 {
            let inv = self.inv.axis(axis);
            let o = self.origin.axis(axis);
            let lo = (b.min.axis(axis) - o) * inv;
            let hi = (b.max.axis(axis) - o) * inv;
            let (near, far) = if inv < R::ZERO { (hi, lo) } else { (lo, hi) };
            if near > enter {
                enter = near;
            }
            if far < exit {
                exit = far;
            }
        }
        (enter, exit)
    }
}

/// How far a computed `t` is moved outward: 16 units of rounding at 1 plus 4 ULPs of `t`.
#[inline]
pub(crate) fn slack<R: Real>(t: R) -> R {
    t.abs() * (R::ONE.ulp() * R::from_i32(16)) + t.ulp() * R::from_i32(4)
}

/// `t` moved down by the slack [`RayBox::interval`] widens an entry by (infinities kept).
#[inline]
pub(super) fn widen_down<R: Real>(t: R) -> R {
    if t.is_finite() { t - slack(t) } else { t }
}

/// `t` moved up by the slack [`RayBox::interval`] widens an exit by (infinities kept).
#[inline]
pub(super) fn widen_up<R: Real>(t: R) -> R {
    if t.is_finite() { t + slack(t) } else { t }
}

/// `b` grown on every side by `4 sqrt(u) |b| + 1024 u |scene| + 4 ulp(b)`, with `u` the
/// format's rounding unit at 1 (`1.ulp()`), `|b|` the box's largest side and `|scene|` the
/// largest coordinate or side of the scene's box: more than any shape's computed hit
/// strays from its exact surface (a grazing square root errs by about `sqrt(u)` of the
/// size; a ray from up to a thousand scene sizes away by `u` times its distance).
pub fn padded<R: Real>(b: Aabb<R>, scene: &Aabb<R>) -> Aabb<R> {
    let u = R::ONE.ulp();
    let largest = |v: Vec3<R>| max3(v.x.abs(), v.y.abs(), v.z.abs());
    let side = largest(b.max - b.min);
    let scene_size = max3(
        largest(scene.min),
        largest(scene.max),
        largest(scene.max - scene.min),
    );
    let own = max3(largest(b.min), largest(b.max), R::ZERO);
    let four = R::from_i32(4);
    let pad = side * (four * u.sqrt()) + scene_size * (R::from_i32(1024) * u) + own.ulp() * four;
    let grow = Vec3::new(pad, pad, pad);
    Aabb::new(b.min - grow, b.max + grow)
}

fn max3<R: Real>(a: R, b: R, c: R) -> R {
    let m = if b > a { b } else { a };
    if c > m { c } else { m }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Aabb<f64> {
        Aabb::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 1.0))
    }

    #[test]
    fn interval_of_a_ray_through_a_box() {
        let r = RayBox::new(&Ray::new(
            Vec3::new(-1.0, 0.5, 0.5),
            Vec3::new(1.0, 0.0, 0.0),
        ));
        let (a, b) = r.interval(&unit(), 0.0, f64::INFINITY).unwrap();
        assert!((0.999_999..=1.0).contains(&a) && (2.0..2.000_001).contains(&b));
        // Culled by t_max, and missed beside the box.
        assert_eq!(r.interval(&unit(), 0.0, 0.5), None);
        let beside = RayBox::new(&Ray::new(
            Vec3::new(-1.0, 2.0, 0.5),
            Vec3::new(1.0, 0.0, 0.0),
        ));
        assert_eq!(beside.interval(&unit(), 0.0, f64::INFINITY), None);
    }

    #[test]
    fn a_ray_in_a_face_plane_is_inside() {
        // 0 * inf is NaN on the face: that axis does not constrain the ray.
        for d in [0.0, -0.0] {
            let r = RayBox::new(&Ray::new(Vec3::new(-1.0, 1.0, 0.5), Vec3::new(1.0, d, 0.0)));
            assert!(r.interval(&unit(), 0.0, f64::INFINITY).is_some());
        }
    }

    #[test]
    fn padding_grows_with_size_and_scene() {
        let p = padded(unit(), &unit());
        assert!(p.min.x < 0.0 && p.max.x > 1.0);
        let f = padded(unit().to_f64(), &unit());
        assert_eq!(p, f);
        let b32 = Aabb::new(Vec3::new(0.0_f32, 0.0, 0.0), Vec3::new(1.0, 1.0, 1.0));
        let p32 = padded(b32, &b32);
        // 4 sqrt(2^-23) + 1024 * 2^-23: about 1.5e-3.
        assert!(p32.max.x > 1.001 && p32.max.x < 1.002, "{:?}", p32);
    }
}
