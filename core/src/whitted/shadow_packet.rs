//! Shadow rays of one light from one point tested together (feature `simd`): SIMD lanes are
//! rays.
//!
//! The samples of an area light leave one shading point toward different points of the light.
//! Against a plane or a box (either under a transform) a packet of them is tested lane by lane
//! with exactly the operations of [`Object::hits`] in the same order: the ray carried into
//! local space, then `Plane::intersect`'s or `AaBox::intersect`'s slab arithmetic, IEEE
//! operations rounding each lane as the scalar code rounds its one value, comparisons
//! selecting what its branches pick. What depends only on the common origin (its local image,
//! `N.(P - E)`, `lo - E`) is computed once, in scalar, as the scalar code computes it for each
//! ray. The parts of a hit the shadow test never looks at (the normal) are left out: in a
//! validated world a plane's normal normalises and a box face's normal is a unit axis, so
//! they never turn a hit into a miss. Other shapes and formats are tested ray by ray.
//!
//! The lanes are [`wide`]'s `f64x4` and `f32x8` (see [`crate::minray`]'s packets for the
//! route).

use core::any::Any;

use wide::{CmpEq, CmpGt, CmpLe, CmpLt, f32x8, f64x4};

use super::object::Object;
use super::tracer::PACKET;
use crate::geom::Transform;
use crate::shapes::Shape;
use crate::{Real, Vec3};

/// `value` as a `T`, when `T` is the type it has.
#[inline(always)]
fn cast<S: Any + Copy, T: Any + Copy>(value: &S) -> Option<T> {
    (value as &dyn Any).downcast_ref::<T>().copied()
}

/// Which of the rays `origin + t dirs[i]`, `0 < t < t_max[i]`, for the lanes set in `open`,
/// hit `object`: a bit per ray, or `None` when the object's shape or the format has no lane
/// kernel (the caller then tests ray by ray).
#[inline]
pub(crate) fn hits<R: Real>(
    object: &Object<'_, R>,
    origin: Vec3<R>,
    dirs: &[Vec3<R>; PACKET],
    t_max: &[R; PACKET],
    open: u32,
) -> Option<u32> {
    hits_f64(object, origin, dirs, t_max, open)
        .or_else(|| hits_f32(object, origin, dirs, t_max, open))
}

/// One format's kernels: `$real` scalars in `$lanes` vectors of `$n` lanes.
macro_rules! shadow_kernel {
    ($hits:ident, $real:ty, $lanes:ty, $n:literal) => {
        fn $hits<R: Real>(
            object: &Object<'_, R>,
            origin: Vec3<R>,
            dirs: &[Vec3<R>; PACKET],
            t_max: &[R; PACKET],
            open: u32,
        ) -> Option<u32> {
            let origin = cast::<Vec3<R>, Vec3<$real>>(&origin)?;
            let transform = match &object.transform {
                None => None,
                Some(t) => Some(cast::<Transform<R>, Transform<$real>>(t)?),
            };
            enum Kind {
                Plane(Vec3<$real>, Vec3<$real>),
                #[cfg(feature = "shape-box")]
                Box(Vec3<$real>, Vec3<$real>),
            }
            let kind = match &object.shape {
                Shape::Plane(p) => {
                    let p = cast::<_, crate::shapes::Plane<$real>>(p)?;
                    Kind::Plane(p.point, p.normal)
                }
                #[cfg(feature = "shape-box")]
                Shape::AaBox(b) => {
                    let b = cast::<_, crate::shapes::AaBox<$real>>(b)?;
                    Kind::Box(b.min, b.max)
                }
                _ => return None,
            };
            let mut found = 0_u32;
            for (start, (dirs, t_max)) in dirs
                .chunks_exact($n)
                .zip(t_max.chunks_exact($n))
                .enumerate()
            {
                let shift = start * $n;
                if (open >> shift) & ((1_u32 << $n) - 1) == 0 {
                    continue;
                }
                let mut d = [[0.0 as $real; $n]; 3];
                let mut tm = [0.0 as $real; $n];
                for lane in 0..$n {
                    let dir = cast::<Vec3<R>, Vec3<$real>>(dirs.get(lane)?)?;
                    d[0][lane] = dir.x;
                    d[1][lane] = dir.y;
                    d[2][lane] = dir.z;
                    tm[lane] = cast::<R, $real>(t_max.get(lane)?)?;
                }
                let mut dir = [
                    <$lanes>::from(d[0]),
                    <$lanes>::from(d[1]),
                    <$lanes>::from(d[2]),
                ];
                let mut o = origin;
                if let Some(t) = &transform {
                    // `Transform::ray_to_local`: `M o + t` once, `M d` per lane.
                    let m = t.to_local();
                    o = m.apply_point(origin);
                    let [a, b, c] = m.rows;
                    let row = |r: Vec3<$real>| {
                        <$lanes>::splat(r.x) * dir[0]
                            + <$lanes>::splat(r.y) * dir[1]
                            + <$lanes>::splat(r.z) * dir[2]
                    };
                    dir = [row(a), row(b), row(c)];
                }
                let tm = <$lanes>::from(tm);
                let zero = <$lanes>::splat(0.0);
                // `ray.origin.is_finite() && ray.dir.is_finite()`: x - x is 0 exactly when x
                // is finite.
                let finite = |v: $lanes| (v - v).cmp_eq(zero);
                let alive = finite(dir[0]) & finite(dir[1]) & finite(dir[2]);
                if !o.is_finite() {
                    continue;
                }
                let hit = match kind {
                    Kind::Plane(point, n) => {
                        // `Plane::intersect`: denom = N.D, t = N.(P - E) / denom.
                        let denom = <$lanes>::splat(n.x) * dir[0]
                            + <$lanes>::splat(n.y) * dir[1]
                            + <$lanes>::splat(n.z) * dir[2];
                        let t = <$lanes>::splat(n.dot(point - o)) / denom;
                        alive & !denom.cmp_eq(zero) & zero.cmp_lt(t) & t.cmp_lt(tm)
                    }
                    #[cfg(feature = "shape-box")]
                    Kind::Box(lo, hi) => {
                        // `AaBox::intersect`'s slabs.
                        let mut alive = alive;
                        let mut enter = <$lanes>::splat(<$real>::NEG_INFINITY);
                        let mut exit = <$lanes>::splat(<$real>::INFINITY);
                        let mut some_slab = <$lanes>::splat(0.0).cmp_eq(<$lanes>::splat(1.0));
                        for (axis, d) in dir.iter().enumerate() {
                            let (oa, l, h) = (o.axis(axis), lo.axis(axis), hi.axis(axis));
                            let flat = d.cmp_eq(zero);
                            if !(l <= oa && oa <= h) {
                                // A ray parallel to this slab and outside it misses.
                                alive &= !flat;
                            }
                            let t_lo = <$lanes>::splat(l - oa) / *d;
                            let t_hi = <$lanes>::splat(h - oa) / *d;
                            let positive = d.cmp_gt(zero);
                            let near = positive.blend(t_lo, t_hi);
                            let far = positive.blend(t_hi, t_lo);
                            let slab = !flat;
                            alive &= flat | near.cmp_le(far);
                            enter = (slab & near.cmp_gt(enter)).blend(near, enter);
                            exit = (slab & far.cmp_lt(exit)).blend(far, exit);
                            some_slab |= slab;
                        }
                        let overlap = enter.cmp_le(exit);
                        let in_range = |t: $lanes| zero.cmp_lt(t) & t.cmp_lt(tm);
                        alive & some_slab & overlap & (in_range(enter) | in_range(exit))
                    }
                };
                found |= ((hit.move_mask() as u32) << shift) & open;
            }
            Some(found)
        }
    };
}

shadow_kernel!(hits_f64, f64, f64x4, 4);
shadow_kernel!(hits_f32, f32, f32x8, 8);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Ray;
    use crate::shapes::{AaBox, Plane};

    /// Every lane answers what `Object::hits` answers for its ray, for planes and boxes with
    /// and without a transform, in both formats, from random origins and directions (with
    /// components set to exactly zero, the slab code's special case).
    fn lanes_equal_scalar<R: Real>() {
        let r = R::from_f64;
        let v = |x, y, z| Vec3::new(r(x), r(y), r(z));
        let turn = Transform::<f64>::try_from_rows([
            [0.951, -0.309, 0.0, -0.36],
            [0.309, 0.951, 0.0, 0.32],
            [0.0, 0.0, 1.0, 0.0],
        ])
        .unwrap();
        let turn = Transform::<R>::from_f64(&turn);
        let plane = Shape::Plane(Plane::new(v(0.0, 1.0, 0.0), v(0.0, -1.0, 0.5)));
        let cube = Shape::AaBox(AaBox::new(v(-0.3, -0.3, 0.0), v(0.3, 0.3, 1.2)));
        let objects = [
            Object::new(plane, 0),
            Object::transformed(plane, turn, 0),
            Object::new(cube, 0),
            Object::transformed(cube, turn, 0),
        ];
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for round in 0..2000 {
            let mut coord = |scale: f64| {
                let c = next();
                let value = (next() - 0.5) * scale;
                if c < 0.15 { 0.0 } else { value }
            };
            let origin = Vec3::new(r(coord(3.0)), r(coord(3.0)), r(coord(3.0)));
            let mut dirs = [Vec3::ZERO; PACKET];
            let mut t_max = [R::ZERO; PACKET];
            for (d, t) in dirs.iter_mut().zip(t_max.iter_mut()) {
                *d = Vec3::new(r(coord(2.0)), r(coord(2.0)), r(coord(2.0)));
                *t = r(coord(8.0).abs());
            }
            let open = (round as u32).wrapping_mul(2_654_435_761) >> 24 | 1;
            for object in &objects {
                let lanes = hits(object, origin, &dirs, &t_max, open).unwrap();
                for (i, (&d, &t)) in dirs.iter().zip(&t_max).enumerate() {
                    let expected =
                        open >> i & 1 == 1 && object.hits(&Ray::new(origin, d), R::ZERO, t);
                    assert_eq!(lanes >> i & 1 == 1, expected, "{origin:?} {d:?} {t:?}");
                }
            }
        }
    }

    #[test]
    fn packets_equal_the_scalar_test_f64() {
        lanes_equal_scalar::<f64>();
    }

    #[test]
    fn packets_equal_the_scalar_test_f32() {
        lanes_equal_scalar::<f32>();
    }
}
