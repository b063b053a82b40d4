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
//! The lanes are [`crate::simd`]'s choice ([`Simd::chosen`]): [`wide`]'s `f64x4` and
//! `f32x8`, or on an x86-64 with AVX2 (found at run time) one AVX register each, the kernels
//! then compiled a second time for AVX2.

use core::any::Any;

use super::object::Object;
use super::tracer::PACKET;
use crate::accel::BoundingVolume;
use crate::geom::{Aabb, Transform};
use crate::shapes::Shape;
#[cfg(target_arch = "x86_64")]
use crate::simd::avx::{F32x8, F64x4};
use crate::simd::{Runnable, Simd};
use crate::{Real, Vec3};

/// `value` as a `T`, when `T` is the type it has.
#[inline(always)]
fn cast<S: Any + Copy, T: Any + Copy>(value: &S) -> Option<T> {
    (value as &dyn Any).downcast_ref::<T>().copied()
}

/// `value` as a `&T`, when `T` is the type it has.
#[inline(always)]
fn cast_ref<S: Any, T: Any>(value: &S) -> Option<&T> {
    (value as &dyn Any).downcast_ref::<T>()
}

/// A packet of shadow rays `origin + t dir[i]`, `0 < t < t_max[i]`, component by component:
/// gathered once, then tested against every object.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rays<R> {
    origin: Vec3<R>,
    dir: [[R; PACKET]; 3],
    t_max: [R; PACKET],
}

impl<R: Real> Rays<R> {
    /// The rays from `origin` along `dirs[i]`, up to `t_max[i]`.
    #[inline]
    pub(crate) fn new(origin: Vec3<R>, dirs: &[Vec3<R>; PACKET], t_max: &[R; PACKET]) -> Self {
        let mut dir = [[R::ZERO; PACKET]; 3];
        for (lane, d) in dirs.iter().enumerate() {
            for (axis, component) in dir.iter_mut().enumerate() {
                if let Some(c) = component.get_mut(lane) {
                    *c = d.axis(axis);
                }
            }
        }
        Self {
            origin,
            dir,
            t_max: *t_max,
        }
    }
}

/// Which of `rays`, for the lanes set in `open`, hit `object`: a bit per ray, or `None` when
/// the object's shape or the format has no lane kernel (the caller then tests ray by ray).
#[inline]
pub(crate) fn hits<R: Real>(object: &Object<'_, R>, rays: &Rays<R>, open: u32) -> Option<u32> {
    hits_with(Simd::chosen(), object, rays, open)
}

/// [`hits`] in the lanes `simd` (an unsupported choice takes the next one down).
#[inline]
fn hits_with<R: Real>(
    simd: Simd,
    object: &Object<'_, R>,
    rays: &Rays<R>,
    open: u32,
) -> Option<u32> {
    match simd.runnable() {
        #[cfg(target_arch = "x86_64")]
        Runnable::Avx2(avx) => avx.run(|| {
            avx2::hits_f64(object, rays, open).or_else(|| avx2::hits_f32(object, rays, open))
        }),
        Runnable::Portable => portable::hits_f64(object, rays, open)
            .or_else(|| portable::hits_f32(object, rays, open)),
        Runnable::Scalar => None,
    }
}

/// Which of the rays `origin + t dirs[i]`, `0 <= t <= t_max[i]`, for the lanes set in `open`,
/// may meet `volume`: a superset of the lanes for which [`BoundingVolume::may_hit`] is true
/// (so a lane left out cannot hit the object inside), or `None` when the volume is not a box
/// or the format has no lanes (the caller then asks ray by ray).
///
/// Each lane computes the slabs of [`crate::accel::RayBox`] with its operations, then widens
/// the interval by at least [`RayBox::interval`]'s slack: `|t| 2^-47 + 64` subnormal steps
/// in `f64` (`|t| 2^-18 + 64` in `f32`) against its `|t| 16 eps + 4 ulp(t)`, and to infinity
/// beyond half the largest value (where `ulp` may overflow). Rounding is monotonic, so a ray
/// the scalar test lets through is let through here; what such a cull leaves in is tested
/// by the object itself, so the answer of a shadow ray does not depend on it.
///
/// [`RayBox::interval`]: crate::accel::RayBox::interval
#[inline]
pub(crate) fn may_hit<R: Real>(
    volume: &BoundingVolume<R>,
    rays: &Rays<R>,
    open: u32,
) -> Option<u32> {
    may_hit_with(Simd::chosen(), volume, rays, open)
}

/// [`may_hit`] in the lanes `simd` (an unsupported choice takes the next one down).
#[inline]
fn may_hit_with<R: Real>(
    simd: Simd,
    volume: &BoundingVolume<R>,
    rays: &Rays<R>,
    open: u32,
) -> Option<u32> {
    let BoundingVolume::Box(b) = volume else {
        return None;
    };
    match simd.runnable() {
        #[cfg(target_arch = "x86_64")]
        Runnable::Avx2(avx) => avx
            .run(|| avx2::may_hit_f64(b, rays, open).or_else(|| avx2::may_hit_f32(b, rays, open))),
        Runnable::Portable => {
            portable::may_hit_f64(b, rays, open).or_else(|| portable::may_hit_f32(b, rays, open))
        }
        Runnable::Scalar => None,
    }
}

/// Lanes `shift .. shift + N` of the rays' directions (by component) and lengths.
#[inline(always)]
fn lanes_at<T: Copy + Default, const N: usize>(
    rays: &Rays<T>,
    shift: usize,
) -> Option<([[T; N]; 3], [T; N])> {
    let part = |a: &[T; PACKET]| -> Option<[T; N]> {
        let mut out = [T::default(); N];
        out.copy_from_slice(a.get(shift..shift + N)?);
        Some(out)
    };
    let [x, y, z] = &rays.dir;
    Some(([part(x)?, part(y)?, part(z)?], part(&rays.t_max)?))
}

/// One format's kernels: `$real` scalars in `$lanes` vectors of `$n` lanes.
macro_rules! shadow_kernel {
    ($hits:ident, $may_hit:ident, $real:ty, $lanes:ty, $n:literal, $scale:expr) => {
        /// [`may_hit`](super::may_hit) in these lanes, if the format is theirs.
        #[inline(always)]
        pub(super) fn $may_hit<R: Real>(b: &Aabb<R>, rays: &Rays<R>, open: u32) -> Option<u32> {
            let b = cast::<Aabb<R>, Aabb<$real>>(b)?;
            let rays = cast_ref::<Rays<R>, Rays<$real>>(rays)?;
            let origin = rays.origin;
            let zero = <$lanes>::splat(0.0);
            let one = <$lanes>::splat(1.0);
            let scale = <$lanes>::splat($scale);
            let tiny = <$lanes>::splat(<$real>::from_bits(64));
            let huge = <$lanes>::splat(<$real>::MAX / 2.0);
            let inf = <$lanes>::splat(<$real>::INFINITY);
            let mut found = 0_u32;
            for shift in (0..PACKET).step_by($n) {
                if (open >> shift) & ((1_u32 << $n) - 1) == 0 {
                    continue;
                }
                let (d, tm) = lanes_at::<$real, $n>(rays, shift)?;
                // `RayBox::slabs`: (lo - o) / d and (hi - o) / d, ordered by the sign of 1/d,
                // a NaN never taken.
                let mut enter = -inf;
                let mut exit = inf;
                for (axis, d) in d.iter().enumerate() {
                    let inv = one / <$lanes>::from(*d);
                    let o = origin.axis(axis);
                    let lo = <$lanes>::splat(b.min.axis(axis) - o) * inv;
                    let hi = <$lanes>::splat(b.max.axis(axis) - o) * inv;
                    let negative = inv.cmp_lt(zero);
                    let near = negative.blend(hi, lo);
                    let far = negative.blend(lo, hi);
                    enter = near.cmp_gt(enter).blend(near, enter);
                    exit = far.cmp_lt(exit).blend(far, exit);
                }
                // Widened by at least the scalar slack, then clipped to [0, t_max].
                let finite = |t: $lanes| (t - t).cmp_eq(zero);
                let slack = |t: $lanes| t.abs() * scale + tiny;
                let far_out = |t: $lanes| t.abs().cmp_gt(huge);
                let enter =
                    finite(enter).blend(far_out(enter).blend(-inf, enter - slack(enter)), enter);
                let exit = finite(exit).blend(far_out(exit).blend(inf, exit + slack(exit)), exit);
                let tm = <$lanes>::from(tm);
                let enter = enter.cmp_gt(zero).blend(enter, zero);
                let exit = exit.cmp_lt(tm).blend(exit, tm);
                found |= ((enter.cmp_le(exit).move_mask() as u32) << shift) & open;
            }
            Some(found)
        }

        /// [`hits`](super::hits) in these lanes, if the format is theirs.
        #[inline(always)]
        pub(super) fn $hits<R: Real>(
            object: &Object<'_, R>,
            rays: &Rays<R>,
            open: u32,
        ) -> Option<u32> {
            let rays = cast_ref::<Rays<R>, Rays<$real>>(rays)?;
            let origin = rays.origin;
            let transform = match &object.transform {
                None => None,
                Some(t) => Some(cast_ref::<Transform<R>, Transform<$real>>(t)?),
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
            for shift in (0..PACKET).step_by($n) {
                if (open >> shift) & ((1_u32 << $n) - 1) == 0 {
                    continue;
                }
                let (d, tm) = lanes_at::<$real, $n>(rays, shift)?;
                let mut dir = [
                    <$lanes>::from(d[0]),
                    <$lanes>::from(d[1]),
                    <$lanes>::from(d[2]),
                ];
                let mut o = origin;
                if let Some(t) = transform {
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

/// The kernels in `wide`'s vectors as compiled.
mod portable {
    use super::*;
    use wide::{CmpEq, CmpGt, CmpLe, CmpLt, f32x8, f64x4};

    // The cull's widening: 32 eps per unit of |t| (2^-47 in f64, 2^-18 in f32).
    shadow_kernel!(hits_f64, may_hit_f64, f64, f64x4, 4, F64_SLACK);
    shadow_kernel!(hits_f32, may_hit_f32, f32, f32x8, 8, F32_SLACK);
}

/// The kernels in AVX registers, inlined into [`Avx2::run`](crate::simd::avx::Avx2::run)'s code compiled for AVX2.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::*;

    shadow_kernel!(hits_f64, may_hit_f64, f64, F64x4, 4, F64_SLACK);
    shadow_kernel!(hits_f32, may_hit_f32, f32, F32x8, 8, F32_SLACK);
}

/// The cull's widening: 32 eps per unit of |t| (2^-47 in `f64`, 2^-18 in `f32`).
const F64_SLACK: f64 = 1.0 / 140_737_488_355_328.0;
/// See [`F64_SLACK`].
const F32_SLACK: f32 = 1.0 / 262_144.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Ray;
    use crate::shapes::{AaBox, Plane};

    /// The lane sets this CPU runs besides the scalar one, which the tests compare them with.
    fn lane_sets() -> impl Iterator<Item = Simd> {
        Simd::ALL
            .into_iter()
            .filter(|&s| s != Simd::Scalar && s.supported())
    }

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
                for simd in lane_sets() {
                    let rays = Rays::new(origin, &dirs, &t_max);
                    let lanes = hits_with(simd, object, &rays, open).unwrap();
                    for (i, (&d, &t)) in dirs.iter().zip(&t_max).enumerate() {
                        let expected =
                            open >> i & 1 == 1 && object.hits(&Ray::new(origin, d), R::ZERO, t);
                        assert_eq!(
                            lanes >> i & 1 == 1,
                            expected,
                            "{simd} {origin:?} {d:?} {t:?}"
                        );
                    }
                }
            }
        }
    }

    /// The lane-wise cull lets through every ray the scalar `BoundingVolume::may_hit` lets
    /// through (it may let through more), for boxes flat and not, rays grazing their faces
    /// and starting on them, in both formats.
    fn cull_keeps_what_the_scalar_cull_keeps<R: Real>() {
        let r = R::from_f64;
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut kept, mut scalar_kept) = (0_u32, 0_u32);
        for round in 0..3000 {
            let lo = [next() - 0.5, next() - 0.5, 1.985 * next()];
            let flat = round % 3 == 0;
            let hi = [
                lo[0] + next(),
                lo[1] + next(),
                if flat { lo[2] } else { lo[2] + next() },
            ];
            let b = Aabb::new(
                Vec3::new(r(lo[0]), r(lo[1]), r(lo[2])),
                Vec3::new(r(hi[0]), r(hi[1]), r(hi[2])),
            );
            let volume = BoundingVolume::Box(b);
            let mut coord = |c: f64| {
                if next() < 0.1 {
                    c
                } else {
                    (next() - 0.5) * 3.0
                }
            };
            let origin = Vec3::new(r(coord(lo[0])), r(coord(hi[1])), r(coord(lo[2])));
            let mut dirs = [Vec3::ZERO; PACKET];
            let mut t_max = [R::ZERO; PACKET];
            for (d, t) in dirs.iter_mut().zip(t_max.iter_mut()) {
                let mut c = || if next() < 0.1 { 0.0 } else { next() - 0.5 };
                *d = Vec3::new(r(c()), r(c()), r(c()));
                *t = r(next() * 4.0);
            }
            let open = (round as u32).wrapping_mul(2_654_435_761) >> 24 | 1;
            let rays = Rays::new(origin, &dirs, &t_max);
            let lanes = may_hit_with(Simd::Portable, &volume, &rays, open).unwrap();
            assert_eq!(lanes & !open, 0);
            for simd in lane_sets() {
                // Every lane set culls alike (the same operations).
                assert_eq!(
                    may_hit_with(simd, &volume, &rays, open),
                    Some(lanes),
                    "{simd}"
                );
            }
            for (i, (&d, &t)) in dirs.iter().zip(&t_max).enumerate() {
                if open >> i & 1 == 1 && volume.may_hit(&Ray::new(origin, d), R::ZERO, t) {
                    scalar_kept += 1;
                    assert_eq!(lanes >> i & 1, 1, "{b:?} {origin:?} {d:?} {t:?}");
                }
            }
            kept += lanes.count_ones();
        }
        // A cull, not a pass-through: it drops about what the scalar one drops.
        assert!(
            kept < scalar_kept + scalar_kept / 50 + 10,
            "{kept} {scalar_kept}"
        );
    }

    #[test]
    fn cull_lanes_keep_the_scalar_cull_f64() {
        cull_keeps_what_the_scalar_cull_keeps::<f64>();
    }

    #[test]
    fn cull_lanes_keep_the_scalar_cull_f32() {
        cull_keeps_what_the_scalar_cull_keeps::<f32>();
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
