//! Camera rays of neighbouring pixels traced together (feature `simd`): SIMD lanes are rays.
//!
//! A row is cut into packets of `LANES` neighbouring pixels. Their camera directions and their
//! nearest spheres are computed lane by lane with exactly the operations of
//! [`super::Camera::ray_direction`] and [`super::Tracer::intersect`], in the same order: IEEE
//! addition, subtraction, multiplication, division and square root round each lane as they
//! round the one value of the scalar code, comparisons select what the scalar branches pick
//! (a square root of a negative is computed and then not selected), so every lane ends with
//! the scalar path's bits. From its hit on, each ray is shaded by the scalar
//! [`super::Tracer::shade`]: reflected, refracted and shadow rays go their own ways.
//!
//! The lanes are [`wide`]'s portable vectors: `f64x4` and `f32x8`, which are AVX registers
//! when the build enables AVX (`-C target-cpu=native`), pairs of SSE2 registers on any other
//! x86-64, NEON on AArch64, and plain arrays elsewhere. `f64` and `f32` take this path; the
//! other formats, and firmware (built without the feature), take the scalar one. The lane
//! types are picked by [`core::any::Any`] on the format, which costs nothing once compiled.

use core::any::Any;

use wide::{CmpGe, CmpGt, CmpLe, CmpLt, f32x8, f64x4};

use super::camera::Camera;
use super::hit_strategy::HitStrategy;
use super::sphere::Sphere;
use super::tracer::Tracer;
use super::variant::RootRules;
use crate::output::Rgb8;
use crate::{Real, Vec3};

/// Renders row `y` into `row` (exactly the picture width long) with packets of camera rays,
/// if the format has lanes; `false` (and `row` untouched) if not.
pub(super) fn render_row<R: Real>(
    tracer: &Tracer<'_, R>,
    camera: &Camera<R>,
    depth: u32,
    y: u32,
    row: &mut [Rgb8],
) -> bool {
    render_row_f64(tracer, camera, depth, y, row) || render_row_f32(tracer, camera, depth, y, row)
}

/// The most lights [`sees`] answers for at once.
pub(super) const LIGHTS: usize = 8;

/// [`Tracer::sees`] for the shadow rays from `origin` along `dirs[i]` toward spheres
/// `targets[i]`, `i < count`: the lights seen, as bits; `None` if the format has no lanes.
pub(super) fn sees<R: Real>(
    tracer: &Tracer<'_, R>,
    origin: Vec3<R>,
    targets: &[usize; LIGHTS],
    dirs: &[Vec3<R>; LIGHTS],
    count: usize,
) -> Option<u32> {
    sees_f64(tracer, origin, targets, dirs, count)
        .or_else(|| sees_f32(tracer, origin, targets, dirs, count))
}

/// `value` as a `T`, when `T` is the type it has.
#[inline(always)]
fn cast<S: Any + Copy, T: Any + Copy>(value: &S) -> Option<T> {
    (value as &dyn Any).downcast_ref::<T>().copied()
}

/// One format's packet kernel: `$real` scalars in `$lanes` vectors of `$n` lanes.
macro_rules! packet_kernel {
    ($render_row:ident, $sees:ident, $real:ty, $lanes:ty, $n:literal) => {
        fn $render_row<R: Real>(
            tracer: &Tracer<'_, R>,
            camera: &Camera<R>,
            depth: u32,
            y: u32,
            row: &mut [Rgb8],
        ) -> bool {
            let (Some(cam), Some(rules)) = (
                cast::<Camera<R>, Camera<$real>>(camera),
                cast::<RootRules<R>, RootRules<$real>>(&tracer.rules),
            ) else {
                return false;
            };
            let Some(level) = depth.checked_sub(1) else {
                return false; // depth 0: the scalar path's black
            };
            let (half_width, half_height, focal) = cam.projection();
            let mut chunks = row.chunks_exact_mut($n);
            let mut x0 = 0_u32;
            for pixels in &mut chunks {
                // The camera: (x - W/2, f, H/2 - y), then `unit`: 0 + (1/sqrt(v.v)) v.
                let mut dx = [0.0 as $real; $n];
                for (lane, d) in dx.iter_mut().enumerate() {
                    let x = x0.wrapping_add(lane as u32) as i32;
                    *d = <$real>::from_i32(x.wrapping_sub(half_width));
                }
                let vx = <$lanes>::from(dx);
                let vy = <$lanes>::splat(focal);
                let vz = <$lanes>::splat(<$real>::from_i32(half_height.wrapping_sub(y as i32)));
                let len = (vx * vx + vy * vy + vz * vz).sqrt();
                let a = <$lanes>::splat(1.0) / len;
                let zero = <$lanes>::splat(0.0);
                let dir = [zero + a * vx, zero + a * vy, zero + a * vz];
                let (best, tmin) = nearest(&tracer.spheres, dir, &rules, tracer.strategy);
                let (dxs, dys, dzs) = (dir[0].to_array(), dir[1].to_array(), dir[2].to_array());
                let tmins = tmin.to_array();
                for lane in 0..$n {
                    let d = Vec3::new(dxs[lane], dys[lane], dzs[lane]);
                    let (Some(d), Some(t)) = (
                        cast::<Vec3<$real>, Vec3<R>>(&d),
                        cast::<$real, R>(&tmins[lane]),
                    ) else {
                        return false; // unreachable: R is $real
                    };
                    let hit = best[lane].map(|index| (index, t));
                    let c = tracer.shade(level, Vec3::ZERO, d, hit);
                    if let Some(p) = pixels.get_mut(lane) {
                        *p = Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise());
                    }
                }
                x0 = x0.wrapping_add($n);
            }
            // The last pixels of a row whose width is not a multiple of the lanes.
            for (pixel, x) in chunks.into_remainder().iter_mut().zip(x0..) {
                let c = tracer.trace(depth, Vec3::ZERO, camera.ray_direction(x, y));
                *pixel = Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise());
            }
            true
        }

        fn $sees<R: Real>(
            tracer: &Tracer<'_, R>,
            origin: Vec3<R>,
            targets: &[usize; LIGHTS],
            dirs: &[Vec3<R>; LIGHTS],
            count: usize,
        ) -> Option<u32> {
            let rules = cast::<RootRules<R>, RootRules<$real>>(&tracer.rules)?;
            let origin = cast::<Vec3<R>, Vec3<$real>>(&origin)?;
            let strategy = tracer.strategy;
            let mut seen = 0_u32;
            for start in (0..count.min(LIGHTS)).step_by($n) {
                // `Tracer::sees` for each lane: the target's own root first ...
                let mut goal = [<$real>::INFINITY; $n];
                let mut d = [[0.0 as $real; $n]; 3];
                let (mut alive, mut target) = (0_u32, [usize::MAX; $n]);
                for lane in 0..$n.min(count - start) {
                    let (t, dir) = (*targets.get(start + lane)?, dirs.get(start + lane)?);
                    let dir = cast::<Vec3<R>, Vec3<$real>>(dir)?;
                    let sphere = cast::<Sphere<R>, Sphere<$real>>(tracer.spheres.get(t)?)?;
                    let u = sphere.minray_root(origin, dir, &rules, strategy);
                    if rules.accepts(u) && u < rules.initial_tmin {
                        alive |= 1 << lane;
                    }
                    goal[lane] = u;
                    target[lane] = t;
                    d[0][lane] = dir.x;
                    d[1][lane] = dir.y;
                    d[2][lane] = dir.z;
                }
                let dir = [
                    <$lanes>::from(d[0]),
                    <$lanes>::from(d[1]),
                    <$lanes>::from(d[2]),
                ];
                let goal = <$lanes>::from(goal);
                // ... then every other sphere: a later one blocks with a root <= the
                // target's, an earlier one with a root < it (the first blocker decides).
                for (index, sphere) in tracer.spheres.iter().enumerate() {
                    if alive == 0 {
                        break;
                    }
                    let sphere = cast::<Sphere<R>, Sphere<$real>>(sphere)?;
                    let (mut later, mut earlier) = (0_u32, 0_u32);
                    for (lane, &t) in target.iter().enumerate() {
                        later |= u32::from(index > t && t != usize::MAX) << lane;
                        earlier |= u32::from(index < t && t != usize::MAX) << lane;
                    }
                    if (later | earlier) & alive == 0 {
                        continue;
                    }
                    let v = <$lanes>::root(&sphere, origin, dir, &rules, strategy);
                    let from = <$lanes>::splat(rules.accept_from);
                    let counts = if rules.accept_equal {
                        v.cmp_ge(from)
                    } else {
                        v.cmp_gt(from)
                    };
                    let counts = counts.move_mask() as u32;
                    let le = v.cmp_le(goal).move_mask() as u32;
                    let lt = v.cmp_lt(goal).move_mask() as u32;
                    alive &= !(counts & ((later & le) | (earlier & lt)));
                }
                seen |= alive << start;
            }
            Some(seen)
        }

        impl Nearest for $lanes {
            type Real = $real;
            const LANES: usize = $n;

            #[inline(always)]
            fn root(
                sphere: &Sphere<$real>,
                origin: Vec3<$real>,
                dir: [Self; 3],
                rules: &RootRules<$real>,
                strategy: HitStrategy,
            ) -> Self {
                // `Sphere::minray_root` for rays from one origin: `U = c - E`, `U.U` and
                // `r*r` are one value for every lane.
                let u = sphere.centre - origin;
                let uu = u.dot(u);
                let r2 = sphere.radius * sphere.radius;
                let [dx, dy, dz] = dir;
                let b = dx * Self::splat(u.x) + dy * Self::splat(u.y) + dz * Self::splat(u.z);
                let zero = Self::splat(0.0);
                let (near, far) = match strategy {
                    HitStrategy::Original => {
                        let disc = b * b - Self::splat(uu) + Self::splat(r2);
                        let root = disc
                            .cmp_gt(zero)
                            .blend(disc.sqrt(), Self::splat(rules.no_root));
                        (b - root, b + root)
                    }
                    HitStrategy::Robust => {
                        let off = [
                            Self::splat(u.x) - dx * b,
                            Self::splat(u.y) - dy * b,
                            Self::splat(u.z) - dz * b,
                        ];
                        let disc =
                            Self::splat(r2) - (off[0] * off[0] + off[1] * off[1] + off[2] * off[2]);
                        let root = disc.sqrt();
                        let c = Self::splat(uu - r2);
                        let ahead = b.cmp_ge(zero);
                        let q = ahead.blend(b + root, b - root);
                        let hit = disc.cmp_gt(zero);
                        let near = hit.blend(ahead.blend(c / q, q), b - Self::splat(rules.no_root));
                        let far = hit.blend(ahead.blend(q, c / q), b + Self::splat(rules.no_root));
                        (near, far)
                    }
                };
                near.cmp_gt(Self::splat(rules.near_root_above))
                    .blend(near, far)
            }

            #[inline(always)]
            fn accepted(u: Self, tmin: Self, rules: &RootRules<$real>) -> (Self, u32) {
                let from = Self::splat(rules.accept_from);
                let counts = if rules.accept_equal {
                    u.cmp_ge(from)
                } else {
                    u.cmp_gt(from)
                };
                let nearer = counts & u.cmp_lt(tmin);
                (nearer.blend(u, tmin), nearer.move_mask() as u32)
            }

            #[inline(always)]
            fn splat_real(value: $real) -> Self {
                Self::splat(value)
            }
        }
    };
}

/// The lane operations [`nearest`] needs of a vector type.
trait Nearest: Copy {
    /// The scalar of a lane.
    type Real: Real;
    /// How many lanes.
    const LANES: usize;
    /// `Sphere::minray_root` for rays from `origin` along `dir`, lane by lane.
    fn root(
        sphere: &Sphere<Self::Real>,
        origin: Vec3<Self::Real>,
        dir: [Self; 3],
        rules: &RootRules<Self::Real>,
        strategy: HitStrategy,
    ) -> Self;
    /// Which lanes keep root `u` (accepted and strictly nearer than `tmin`): the new `tmin`
    /// and the lanes as bits.
    fn accepted(u: Self, tmin: Self, rules: &RootRules<Self::Real>) -> (Self, u32);
    /// Every lane `value`.
    fn splat_real(value: Self::Real) -> Self;
}

/// [`Tracer::intersect`] for a packet of camera rays: spheres last to first, a root kept
/// when accepted and strictly nearer, so of equally near spheres the later one wins.
#[inline(always)]
fn nearest<R: Real, V: Nearest>(
    spheres: &[Sphere<R>],
    dir: [V; 3],
    rules: &RootRules<V::Real>,
    strategy: HitStrategy,
) -> ([Option<usize>; 8], V) {
    let mut best = [None; 8];
    let mut tmin = V::splat_real(rules.initial_tmin);
    for (index, sphere) in spheres.iter().enumerate().rev() {
        let Some(sphere) = cast::<Sphere<R>, Sphere<V::Real>>(sphere) else {
            continue; // unreachable: the caller checked the format
        };
        let u = V::root(&sphere, Vec3::ZERO, dir, rules, strategy);
        let (kept, mut lanes) = V::accepted(u, tmin, rules);
        tmin = kept;
        while lanes != 0 {
            let lane = lanes.trailing_zeros() as usize;
            if let Some(b) = best.get_mut(lane) {
                *b = Some(index);
            }
            lanes &= lanes - 1;
        }
    }
    debug_assert!(V::LANES <= best.len());
    (best, tmin)
}

packet_kernel!(render_row_f64, sees_f64, f64, f64x4, 4);
packet_kernel!(render_row_f32, sees_f32, f32, f32x8, 8);

#[cfg(test)]
mod tests {
    use super::super::{Renderer, Scene, Settings, Sphere, Variant, listing};
    use super::*;

    /// Packets give every pixel the bytes of `Renderer::pixel`, in both formats, both
    /// strategies and both constant sets, for widths that leave a remainder.
    fn rows_equal_pixels<R: Real>() {
        let spheres = listing::SPHERES.map(|s| Sphere::<R>::from_f64(&s));
        let scene = Scene::new(&spheres, Vec3::from_f64(listing::AMBIENT), 25.0);
        for (width, height) in [(37, 11), (64, 16), (3, 5)] {
            for variant in [Variant::Listing, Variant::Card] {
                for hit_strategy in [HitStrategy::Original, HitStrategy::Robust] {
                    let settings = Settings {
                        width,
                        height,
                        depth: 3,
                        variant,
                        hit_strategy,
                    };
                    let r = Renderer::new(&scene, &settings).unwrap();
                    let mut row = [Rgb8::default(); 64];
                    let row = &mut row[..width as usize];
                    for y in 0..height {
                        assert!(render_row(&r.tracer, &r.camera, r.depth, y, row));
                        for (x, p) in row.iter().enumerate() {
                            assert_eq!(*p, r.pixel(x as u32, y), "{width}x{height} {x},{y}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn packets_equal_the_scalar_path_f64() {
        rows_equal_pixels::<f64>();
    }

    #[test]
    fn packets_equal_the_scalar_path_f32() {
        rows_equal_pixels::<f32>();
    }

    /// The lanes of `sees` answer `Tracer::sees` for every target, ties included
    /// (duplicated spheres), from random points in every strategy and constant set.
    fn shadow_lanes_equal_sees<R: Real>() {
        let spheres: [Sphere<R>; 6] = [
            [0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0.3, 1.7],
            [0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0.3, 1.7],
            [-1., 8., -0.5, 1., 0.5, 0.2, 1., 0.7, 0.3, 0., 0.05, 1.2],
            [3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5],
            [0., 0., 0., 1., 1., 1., 30., 0.5, 0., 0., 0.1, 1.],
            [3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5],
        ]
        .map(|n| Sphere::from_f64(&Sphere::from_minray(n)));
        let scene = Scene::new(&spheres, Vec3::ZERO, 25.0);
        let mut state = 0x853c_49e6_748f_ea9b_u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            R::from_f64((state >> 11) as f64 / (1u64 << 53) as f64 * 24.0 - 12.0)
        };
        for variant in [Variant::Card, Variant::Listing] {
            for strategy in [HitStrategy::Original, HitStrategy::Robust] {
                let t = Tracer::new(&scene, variant.root_rules(), strategy);
                for round in 0..1500 {
                    let origin = if round % 3 == 0 {
                        spheres[3].centre
                    } else {
                        Vec3::new(next(), next(), next())
                    };
                    let mut targets = [0; LIGHTS];
                    let mut dirs = [Vec3::ZERO; LIGHTS];
                    for (i, (target, dir)) in targets.iter_mut().zip(&mut dirs).enumerate() {
                        *target = (i + round) % spheres.len();
                        *dir = Vec3::new(next(), next(), next()).unit();
                    }
                    let count = 1 + round % LIGHTS;
                    let seen = sees(&t, origin, &targets, &dirs, count).unwrap();
                    for i in 0..LIGHTS {
                        let expected = i < count && t.sees(targets[i], origin, dirs[i]);
                        assert_eq!(seen >> i & 1 == 1, expected, "{origin:?} {:?}", dirs[i]);
                    }
                }
            }
        }
    }

    #[test]
    fn shadow_packets_equal_sees_f64() {
        shadow_lanes_equal_sees::<f64>();
    }

    #[test]
    fn shadow_packets_equal_sees_f32() {
        shadow_lanes_equal_sees::<f32>();
    }

    #[test]
    fn other_formats_take_the_scalar_path() {
        let spheres = listing::SPHERES.map(|s| Sphere::<crate::Q16_16>::from_f64(&s));
        let scene = Scene::new(&spheres, Vec3::from_f64(listing::AMBIENT), 25.0);
        let settings = Settings::square::<crate::Q16_16>(8, 3, Variant::Listing);
        let r = Renderer::new(&scene, &settings).unwrap();
        let mut row = [Rgb8::default(); 8];
        assert!(!render_row(&r.tracer, &r.camera, r.depth, 0, &mut row));
    }
}
