//! Rays of neighbouring pixels traced together (feature `simd`): SIMD lanes are rays.
//!
//! A row is cut into packets of `N` neighbouring pixels (4 in `f64`, 8 in `f32`), and each
//! packet goes down minray's ray tree together: the camera rays, then at every level the
//! reflected rays of the lanes that reflect and the refracted rays of the lanes that
//! refract, each set a packet of its own (origins differ from lane to lane), and the shadow
//! rays of all lanes toward one light. Nearest spheres and shadow tests are computed lane
//! by lane with exactly the operations of [`super::Sphere::minray_root`],
//! [`super::Tracer::intersect`] and [`super::Tracer::sees`] in the same order: IEEE
//! addition, subtraction, multiplication, division and square root round each lane as they
//! round the one value of the scalar code, comparisons select what the scalar branches pick
//! (a square root of a negative is computed and then not selected). What a lane does at its
//! hit (the normal, the light sum, the secondary rays' directions) is the scalar
//! [`super::Tracer::shade`]'s arithmetic, lane by lane, and each lane's colour is summed in
//! the scalar order, so every pixel ends with the scalar path's bits (the tests below
//! compare every pixel).
//!
//! The lanes are [`crate::simd`]'s choice ([`Simd::chosen`]): [`wide`]'s portable vectors
//! `f64x4` and `f32x8` (pairs of SSE2 registers on x86-64 unless the build enables AVX,
//! NEON on AArch64), or on an x86-64 found at run time to have AVX2 one AVX register each,
//! the kernels then compiled a second time for AVX2 ([`Lanes::enter`]). `f64` and `f32` take
//! this path; the other formats, firmware (built without the feature) and [`Simd::Scalar`]
//! take the scalar one. The lane types are picked by [`core::any::Any`] on the format, which
//! costs nothing once compiled.

use core::any::Any;
use core::ops::{Add, BitAnd, Div, Mul, Neg, Sub};

use wide::{CmpGe, CmpGt, CmpLe, CmpLt, f32x8, f64x4};

use super::camera::Camera;
use super::hit_strategy::HitStrategy;
use super::sphere::Sphere;
use super::tracer::Tracer;
use super::variant::RootRules;
use crate::geom::offset_point;
use crate::output::Rgb8;
#[cfg(target_arch = "x86_64")]
use crate::simd::avx::{Avx2, F32x8, F64x4};
use crate::simd::{Runnable, Simd};
use crate::{Real, Vec3};

/// The most lanes of any format (`f32x8`).
const MAX_LANES: usize = 8;

/// Renders row `y` into `row` (exactly the picture width long) with packets of rays in the
/// process's lanes ([`Simd::chosen`]), if the format has lanes; `false` (and `row`
/// untouched) if not.
pub(super) fn render_row<R: Real>(
    tracer: &Tracer<'_, R>,
    camera: &Camera<R>,
    depth: u32,
    y: u32,
    row: &mut [Rgb8],
) -> bool {
    render_row_in(Simd::chosen(), tracer, camera, depth, y, row)
}

/// [`render_row`] in the lanes `simd` (an unsupported choice takes the next one down).
fn render_row_in<R: Real>(
    simd: Simd,
    tracer: &Tracer<'_, R>,
    camera: &Camera<R>,
    depth: u32,
    y: u32,
    row: &mut [Rgb8],
) -> bool {
    match simd.runnable() {
        #[cfg(target_arch = "x86_64")]
        Runnable::Avx2(avx) => avx.run(|| {
            row_in::<R, F64x4>(avx, tracer, camera, depth, y, row)
                || row_in::<R, F32x8>(avx, tracer, camera, depth, y, row)
        }),
        Runnable::Portable => {
            row_in::<R, f64x4>((), tracer, camera, depth, y, row)
                || row_in::<R, f32x8>((), tracer, camera, depth, y, row)
        }
        Runnable::Scalar => false,
    }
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
    sees_with(Simd::chosen(), tracer, origin, targets, dirs, count)
}

/// [`sees`] in the lanes `simd` (an unsupported choice takes the next one down).
fn sees_with<R: Real>(
    simd: Simd,
    tracer: &Tracer<'_, R>,
    origin: Vec3<R>,
    targets: &[usize; LIGHTS],
    dirs: &[Vec3<R>; LIGHTS],
    count: usize,
) -> Option<u32> {
    match simd.runnable() {
        #[cfg(target_arch = "x86_64")]
        Runnable::Avx2(avx) => avx.run(|| {
            sees_in::<R, F64x4>(tracer, origin, targets, dirs, count)
                .or_else(|| sees_in::<R, F32x8>(tracer, origin, targets, dirs, count))
        }),
        Runnable::Portable => sees_in::<R, f64x4>(tracer, origin, targets, dirs, count)
            .or_else(|| sees_in::<R, f32x8>(tracer, origin, targets, dirs, count)),
        Runnable::Scalar => None,
    }
}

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

/// The lane operations the kernels need of a vector type: `wide`'s, by name (which the AVX
/// lanes of [`crate::simd::avx`] share).
trait Lanes:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + BitAnd<Output = Self>
{
    /// The scalar of a lane.
    type Real: Real + 'static;
    /// How many lanes.
    const N: usize;
    fn splat(value: Self::Real) -> Self;
    /// The first `N` values.
    fn load(values: &[Self::Real; MAX_LANES]) -> Self;
    fn store(self) -> [Self::Real; MAX_LANES];
    fn sqrt(self) -> Self;
    fn gt(self, other: Self) -> Self;
    fn ge(self, other: Self) -> Self;
    fn lt(self, other: Self) -> Self;
    fn le(self, other: Self) -> Self;
    /// `t` in the lanes where `self` (a comparison's mask) is set, else `f`.
    fn select(self, t: Self, f: Self) -> Self;
    /// A comparison's mask as bits, lane 0 the lowest.
    fn bits(self) -> u32;
    /// What entering the lanes' code needs: `()`, or the proof that the CPU has AVX2.
    type Token: Copy;
    /// `f()` in code compiled for these lanes: where the recursion of the ray tree re-enters
    /// (a function compiled for AVX2 calls the next level through this).
    fn enter<O>(token: Self::Token, f: impl FnOnce() -> O) -> O;
}

macro_rules! lanes {
    ($lanes:ty, $real:ty, $n:literal, $token:ty, |$t:ident, $f:ident| $enter:expr) => {
        impl Lanes for $lanes {
            type Real = $real;
            const N: usize = $n;
            type Token = $token;
            #[inline(always)]
            fn enter<O>($t: $token, $f: impl FnOnce() -> O) -> O {
                $enter
            }
            #[inline(always)]
            fn splat(value: $real) -> Self {
                <$lanes>::splat(value)
            }
            #[inline(always)]
            fn load(values: &[$real; MAX_LANES]) -> Self {
                let mut lanes = [0.0; $n];
                lanes.copy_from_slice(&values[..$n]);
                <$lanes>::from(lanes)
            }
            #[inline(always)]
            fn store(self) -> [$real; MAX_LANES] {
                let mut values = [0.0; MAX_LANES];
                values[..$n].copy_from_slice(&self.to_array());
                values
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$lanes>::sqrt(self)
            }
            #[inline(always)]
            fn gt(self, other: Self) -> Self {
                self.cmp_gt(other)
            }
            #[inline(always)]
            fn ge(self, other: Self) -> Self {
                self.cmp_ge(other)
            }
            #[inline(always)]
            fn lt(self, other: Self) -> Self {
                self.cmp_lt(other)
            }
            #[inline(always)]
            fn le(self, other: Self) -> Self {
                self.cmp_le(other)
            }
            #[inline(always)]
            fn select(self, t: Self, f: Self) -> Self {
                self.blend(t, f)
            }
            #[inline(always)]
            fn bits(self) -> u32 {
                self.move_mask() as u32
            }
        }
    };
}

lanes!(f64x4, f64, 4, (), |_token, f| f());
lanes!(f32x8, f32, 8, (), |_token, f| f());
#[cfg(target_arch = "x86_64")]
lanes!(F64x4, f64, 4, Avx2, |avx, f| avx.run(f));
#[cfg(target_arch = "x86_64")]
lanes!(F32x8, f32, 8, Avx2, |avx, f| avx.run(f));

/// The set lanes of `bits`, lowest first.
#[inline(always)]
fn each(mut bits: u32) -> impl Iterator<Item = usize> {
    core::iter::from_fn(move || {
        (bits != 0).then(|| {
            let lane = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            lane
        })
    })
}

/// A packet of rays: origins and directions, component by component, lane by lane.
#[derive(Clone, Copy)]
struct Rays<R> {
    origin: [[R; MAX_LANES]; 3],
    dir: [[R; MAX_LANES]; 3],
}

impl<R: Real> Rays<R> {
    const EMPTY: Self = Self {
        origin: [[R::ZERO; MAX_LANES]; 3],
        dir: [[R::ZERO; MAX_LANES]; 3],
    };

    #[inline(always)]
    fn set(&mut self, lane: usize, origin: Vec3<R>, dir: Vec3<R>) {
        for (axis, (o, d)) in self.origin.iter_mut().zip(&mut self.dir).enumerate() {
            if let (Some(o), Some(d)) = (o.get_mut(lane), d.get_mut(lane)) {
                (*o, *d) = (origin.axis(axis), dir.axis(axis));
            }
        }
    }

    #[inline(always)]
    fn get(&self, lane: usize) -> (Vec3<R>, Vec3<R>) {
        let at = |v: &[[R; MAX_LANES]; 3]| {
            let c = |axis: &[R; MAX_LANES]| axis.get(lane).copied().unwrap_or(R::ZERO);
            Vec3::new(c(&v[0]), c(&v[1]), c(&v[2]))
        };
        (at(&self.origin), at(&self.dir))
    }

    #[inline(always)]
    fn lanes<V: Lanes<Real = R>>(&self) -> ([V; 3], [V; 3]) {
        let v = |a: &[[R; MAX_LANES]; 3]| [V::load(&a[0]), V::load(&a[1]), V::load(&a[2])];
        (v(&self.origin), v(&self.dir))
    }
}

/// What the kernels read of a [`Tracer`], in the lanes' format `R`.
struct Job<'s, T, R> {
    /// The spheres, in the caller's format `T` (which is `R`; each is cast on use).
    spheres: &'s [Sphere<T>],
    ambient: Vec3<R>,
    rules: RootRules<R>,
    strategy: HitStrategy,
}

impl<'s, T: Real, R: Real + 'static> Job<'s, T, R> {
    /// The job of `tracer`, if its format is `R`.
    fn new(tracer: &Tracer<'s, T>) -> Option<Self> {
        // A ray that hits nothing sees the ambient colour.
        let ambient = tracer.shade(0, Vec3::ZERO, Vec3::ZERO, None);
        Some(Self {
            spheres: tracer.spheres,
            ambient: cast::<Vec3<T>, Vec3<R>>(&ambient)?,
            rules: cast::<RootRules<T>, RootRules<R>>(&tracer.rules)?,
            strategy: tracer.strategy,
        })
    }

    /// Sphere `index`.
    #[inline(always)]
    fn sphere(&self, index: usize) -> Option<&'s Sphere<R>> {
        cast_ref::<Sphere<T>, Sphere<R>>(self.spheres.get(index)?)
    }

    /// The spheres with their indices.
    #[inline(always)]
    fn all(&self) -> impl DoubleEndedIterator<Item = (usize, &'s Sphere<R>)> + '_ {
        self.spheres
            .iter()
            .enumerate()
            .filter_map(|(i, s)| Some((i, cast_ref::<Sphere<T>, Sphere<R>>(s)?)))
    }

    /// `Sphere::minray_root` for the rays `origin + t dir`, lane by lane.
    #[inline(always)]
    fn root<V: Lanes<Real = R>>(&self, sphere: &Sphere<R>, origin: &[V; 3], dir: &[V; 3]) -> V {
        let rules = &self.rules;
        let c = sphere.centre;
        let u = [
            V::splat(c.x) - origin[0],
            V::splat(c.y) - origin[1],
            V::splat(c.z) - origin[2],
        ];
        let [dx, dy, dz] = *dir;
        let b = dx * u[0] + dy * u[1] + dz * u[2];
        let uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        let r2 = V::splat(sphere.radius * sphere.radius);
        let zero = V::splat(R::ZERO);
        let (near, far) = match self.strategy {
            HitStrategy::Original => {
                let disc = b * b - uu + r2;
                let root = disc.gt(zero).select(disc.sqrt(), V::splat(rules.no_root));
                (b - root, b + root)
            }
            HitStrategy::Robust => {
                let off = [u[0] - dx * b, u[1] - dy * b, u[2] - dz * b];
                let disc = r2 - (off[0] * off[0] + off[1] * off[1] + off[2] * off[2]);
                let root = disc.sqrt();
                let c = uu - r2;
                let ahead = b.ge(zero);
                let q = ahead.select(b + root, b - root);
                let hit = disc.gt(zero);
                let no_root = V::splat(rules.no_root);
                let near = hit.select(ahead.select(c / q, q), b - no_root);
                let far = hit.select(ahead.select(q, c / q), b + no_root);
                (near, far)
            }
        };
        near.gt(V::splat(rules.near_root_above)).select(near, far)
    }

    /// `RootRules::accepts`, lane by lane, as a mask.
    #[inline(always)]
    fn accepts<V: Lanes<Real = R>>(&self, u: V) -> V {
        let from = V::splat(self.rules.accept_from);
        if self.rules.accept_equal {
            u.ge(from)
        } else {
            u.gt(from)
        }
    }

    /// `Tracer::intersect` for each ray: spheres last to first, a root kept when accepted
    /// and strictly nearer, so of equally near spheres the later one wins. The sphere
    /// (`usize::MAX`: none) and its root, per lane.
    #[inline(always)]
    fn nearest<V: Lanes<Real = R>>(
        &self,
        origin: &[V; 3],
        dir: &[V; 3],
    ) -> ([usize; MAX_LANES], [R; MAX_LANES]) {
        let mut best = [usize::MAX; MAX_LANES];
        let mut tmin = V::splat(self.rules.initial_tmin);
        for (index, sphere) in self.all().rev() {
            let u = self.root(sphere, origin, dir);
            let nearer = self.accepts(u) & u.lt(tmin);
            tmin = nearer.select(u, tmin);
            for lane in each(nearer.bits()) {
                if let Some(b) = best.get_mut(lane) {
                    *b = index;
                }
            }
        }
        (best, tmin.store())
    }

    /// `Tracer::sees(target, origin, dir)` for the rays of the lanes set in `open`: the
    /// lanes that see sphere `target`, as bits. The target's own root first, then every
    /// other sphere: a later one blocks with a root `<=` the target's, an earlier one with a
    /// root `<` it; a lane is closed by its first blocker.
    #[inline(always)]
    fn sees<V: Lanes<Real = R>>(
        &self,
        target: usize,
        origin: &[V; 3],
        dir: &[V; 3],
        open: u32,
    ) -> u32 {
        let Some(goal) = self.sphere(target) else {
            return 0;
        };
        let u = self.root(goal, origin, dir);
        let first = self.accepts(u) & u.lt(V::splat(self.rules.initial_tmin));
        let mut alive = open & first.bits();
        for (index, sphere) in self.all() {
            if alive == 0 {
                break;
            }
            if index == target {
                continue;
            }
            let v = self.root(sphere, origin, dir);
            let near = if index > target { v.le(u) } else { v.lt(u) };
            alive &= !(self.accepts(v) & near).bits();
        }
        alive
    }

    /// `Tracer::trace(level, ...)` for the rays of the lanes set in `open`: their colours
    /// (black in the other lanes).
    fn trace<V: Lanes<Real = R>>(
        &self,
        token: V::Token,
        level: u32,
        rays: &Rays<R>,
        open: u32,
    ) -> [Vec3<R>; MAX_LANES] {
        let Some(level) = level.checked_sub(1) else {
            return [Vec3::ZERO; MAX_LANES];
        };
        V::enter(
            token,
            #[inline(always)]
            || {
                let (origin, dir) = rays.lanes::<V>();
                let (best, tmin) = self.nearest(&origin, &dir);
                self.shade::<V>(token, level, rays, &best, &tmin, open)
            },
        )
    }

    /// `Tracer::shade(level, ...)` for the lanes set in `open`, given their nearest hits.
    #[inline(always)]
    fn shade<V: Lanes<Real = R>>(
        &self,
        token: V::Token,
        level: u32,
        rays: &Rays<R>,
        best: &[usize; MAX_LANES],
        tmin: &[R; MAX_LANES],
        open: u32,
    ) -> [Vec3<R>; MAX_LANES] {
        let mut colour = [Vec3::ZERO; MAX_LANES];
        // Per lane: the sphere, the hit point, the normal facing the ray, cos, eta and the
        // point secondary rays leave from on the outside.
        let mut sphere = [None; MAX_LANES];
        let mut point = [Vec3::ZERO; MAX_LANES];
        let mut normal = [Vec3::ZERO; MAX_LANES];
        let mut outside = [Vec3::ZERO; MAX_LANES];
        let mut cos = [R::ZERO; MAX_LANES];
        let mut eta = [R::ZERO; MAX_LANES];
        let (mut live, mut lit) = (0_u32, 0_u32);
        let leave = |point: Vec3<R>, side: Vec3<R>| match self.strategy {
            HitStrategy::Original => point,
            HitStrategy::Robust => offset_point(point, side),
        };
        // Which lanes hit a surface that is more than a light (the rest are done), and the
        // centre of each one's sphere ...
        let mut centres = Rays::EMPTY;
        for lane in each(open) {
            let (Some(c), Some(&index)) = (colour.get_mut(lane), best.get(lane)) else {
                continue;
            };
            let Some(s) = self.sphere(index) else {
                *c = self.ambient;
                continue;
            };
            let m = &s.material;
            *c = Vec3::ZERO.add_scaled(m.emission, s.colour);
            if m.diffuse == R::ZERO && m.specular == R::ZERO && m.transmission == R::ZERO {
                continue;
            }
            if let Some(sp) = sphere.get_mut(lane) {
                *sp = Some(s);
            }
            centres.set(lane, s.centre, Vec3::ZERO);
            live |= 1 << lane;
            if m.diffuse != R::ZERO {
                lit |= 1 << lane;
            }
        }
        if live == 0 {
            return colour;
        }
        // ... then, in lanes, the hit point `o + t d`, the unit normal toward the centre
        // `0 + (1/sqrt(v.v)) v`, `cos = -(d.n)`, and both turned round where `cos < 0`
        // (`n = 0 + (-1) n`, `cos = -cos`).
        {
            let (o, d) = rays.lanes::<V>();
            let (c, _) = centres.lanes::<V>();
            let t = V::load(tmin);
            let zero = V::splat(R::ZERO);
            let p = [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]];
            let v = [c[0] - p[0], c[1] - p[1], c[2] - p[2]];
            let a = V::splat(R::ONE) / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let n = [zero + a * v[0], zero + a * v[1], zero + a * v[2]];
            let k = -(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
            let inside = k.lt(zero);
            let minus = V::splat(-R::ONE);
            let n = n.map(|x| inside.select(zero + minus * x, x));
            let k = inside.select(-k, k);
            let inside = inside.bits();
            let (p, n, k) = (p.map(V::store), n.map(V::store), k.store());
            for lane in each(live) {
                let at = |v: &[[R; MAX_LANES]; 3]| {
                    let c = |axis: &[R; MAX_LANES]| axis.get(lane).copied().unwrap_or(R::ZERO);
                    Vec3::new(c(&v[0]), c(&v[1]), c(&v[2]))
                };
                let (pl, nl) = (at(&p), at(&n));
                if let (
                    Some(Some(s)),
                    Some(pp),
                    Some(np),
                    Some(op),
                    Some(kp),
                    Some(ep),
                    Some(&kl),
                ) = (
                    sphere.get(lane),
                    point.get_mut(lane),
                    normal.get_mut(lane),
                    outside.get_mut(lane),
                    cos.get_mut(lane),
                    eta.get_mut(lane),
                    k.get(lane),
                ) {
                    let ir = s.material.refractive_index;
                    let e = if inside >> lane & 1 == 1 {
                        R::ONE / ir
                    } else {
                        ir
                    };
                    (*pp, *np, *op, *kp, *ep) = (pl, nl, leave(pl, nl), kl, e);
                }
            }
        }
        if lit != 0 {
            let mut at = Rays::EMPTY;
            for lane in each(lit) {
                if let (Some(&o), Some(&n)) = (outside.get(lane), normal.get(lane)) {
                    at.set(lane, o, n);
                }
            }
            let light = self.light_at::<V>(&at, lit);
            for lane in each(lit) {
                if let (Some(c), Some(Some(s)), Some(l)) =
                    (colour.get_mut(lane), sphere.get(lane), light.get(lane))
                {
                    *c = c.add_scaled(s.material.diffuse, l.filtered_by(s.colour));
                }
            }
        }
        if level == 0 {
            return colour;
        }
        // The reflected rays, then the refracted ones, each lane's in the scalar order.
        let mut next = Rays::EMPTY;
        let mut going = 0_u32;
        for lane in each(live) {
            if let (Some(Some(s)), Some(&n), Some(&k), Some(&o)) = (
                sphere.get(lane),
                normal.get(lane),
                cos.get(lane),
                outside.get(lane),
            ) && s.material.specular != R::ZERO
            {
                let (_, d) = rays.get(lane);
                next.set(lane, o, d.add_scaled(R::from_i32(2) * k, n));
                going |= 1 << lane;
            }
        }
        if going != 0 {
            let seen = self.trace::<V>(token, level, &next, going);
            for lane in each(going) {
                if let (Some(c), Some(Some(s)), Some(r)) =
                    (colour.get_mut(lane), sphere.get(lane), seen.get(lane))
                {
                    *c = c.add_scaled(s.material.specular, *r);
                }
            }
        }
        let (mut going, mut glass) = (0_u32, 0_u32);
        for lane in each(live) {
            let (Some(Some(s)), Some(&n), Some(&k), Some(&e), Some(&p)) = (
                sphere.get(lane),
                normal.get(lane),
                cos.get(lane),
                eta.get(lane),
                point.get(lane),
            ) else {
                continue;
            };
            if s.material.transmission == R::ZERO {
                continue;
            }
            glass |= 1 << lane;
            // Snell's law: e is cos^2 of the refracted angle; e <= 0 is total internal
            // reflection.
            let snell = R::ONE - e * e * (R::ONE - k * k);
            if snell > R::ZERO {
                let (_, d) = rays.get(lane);
                let bend = Vec3::ZERO.add_scaled(e * k - snell.sqrt(), n);
                next.set(lane, leave(p, n.negated()), bend.add_scaled(e, d));
                going |= 1 << lane;
            }
        }
        if glass != 0 {
            let seen = if going != 0 {
                self.trace::<V>(token, level, &next, going)
            } else {
                [Vec3::ZERO; MAX_LANES]
            };
            for lane in each(glass) {
                if let (Some(c), Some(Some(s)), Some(r)) =
                    (colour.get_mut(lane), sphere.get(lane), seen.get(lane))
                {
                    let refracted = if going >> lane & 1 == 1 {
                        *r
                    } else {
                        Vec3::ZERO
                    };
                    *c = c.add_scaled(s.material.transmission, refracted);
                }
            }
        }
        colour
    }

    /// `Tracer::light_at` for the lanes set in `open`: the ambient colour plus `kl * (N.L)`
    /// times the colour of every light the lane's point sees, lights last to first, each
    /// light's shadow rays from all lanes tested together. `at` holds each lane's point
    /// (as the origin) and normal (as the direction).
    #[inline(always)]
    fn light_at<V: Lanes<Real = R>>(&self, at: &Rays<R>, open: u32) -> [Vec3<R>; MAX_LANES] {
        let mut light = [self.ambient; MAX_LANES];
        let (p, n) = at.lanes::<V>();
        let zero = V::splat(R::ZERO);
        for (l, lamp) in self.all().rev() {
            if lamp.material.emission == R::ZERO {
                continue;
            }
            // `(lamp.centre - p).unit()`: 0 + (1/sqrt(v.v)) v; then `kl * N.L`.
            let c = lamp.centre;
            let v = [
                V::splat(c.x) - p[0],
                V::splat(c.y) - p[1],
                V::splat(c.z) - p[2],
            ];
            let a = V::splat(R::ONE) / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let towards = [zero + a * v[0], zero + a * v[1], zero + a * v[2]];
            let e = V::splat(lamp.material.emission)
                * (n[0] * towards[0] + n[1] * towards[1] + n[2] * towards[2]);
            let facing = open & e.gt(zero).bits();
            if facing == 0 {
                continue;
            }
            let es = e.store();
            for lane in each(self.sees(l, &p, &towards, facing)) {
                if let (Some(c), Some(&e)) = (light.get_mut(lane), es.get(lane)) {
                    *c = c.add_scaled(e, lamp.colour);
                }
            }
        }
        light
    }
}

/// [`render_row`] in the lanes `V`, if the format is theirs (called in their code).
#[inline(always)]
fn row_in<R: Real, V: Lanes>(
    token: V::Token,
    tracer: &Tracer<'_, R>,
    camera: &Camera<R>,
    depth: u32,
    y: u32,
    row: &mut [Rgb8],
) -> bool {
    let (Some(job), Some(cam)) = (
        Job::<R, V::Real>::new(tracer),
        cast::<Camera<R>, Camera<V::Real>>(camera),
    ) else {
        return false;
    };
    let (half_width, half_height, focal) = cam.projection();
    let one = <V::Real>::ONE;
    let dz = V::splat(<V::Real>::from_i32(half_height.wrapping_sub(y as i32)));
    let dy = V::splat(focal);
    let mut chunks = row.chunks_exact_mut(V::N);
    let mut x0 = 0_u32;
    for pixels in &mut chunks {
        // The camera: (x - W/2, f, H/2 - y), then `unit`: 0 + (1/sqrt(v.v)) v.
        let mut xs = [<V::Real>::ZERO; MAX_LANES];
        for (lane, d) in xs.iter_mut().enumerate().take(V::N) {
            let x = x0.wrapping_add(lane as u32) as i32;
            *d = <V::Real>::from_i32(x.wrapping_sub(half_width));
        }
        let dx = V::load(&xs);
        let a = V::splat(one) / (dx * dx + dy * dy + dz * dz).sqrt();
        let zero = V::splat(<V::Real>::ZERO);
        let rays = Rays {
            origin: [[<V::Real>::ZERO; MAX_LANES]; 3],
            dir: [
                (zero + a * dx).store(),
                (zero + a * dy).store(),
                (zero + a * dz).store(),
            ],
        };
        let colours = job.trace::<V>(token, depth, &rays, (1 << V::N) - 1);
        for (p, c) in pixels.iter_mut().zip(&colours) {
            *p = Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise());
        }
        x0 = x0.wrapping_add(V::N as u32);
    }
    // The last pixels of a row whose width is not a multiple of the lanes.
    for (pixel, x) in chunks.into_remainder().iter_mut().zip(x0..) {
        let c = tracer.trace(depth, Vec3::ZERO, camera.ray_direction(x, y));
        *pixel = Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise());
    }
    true
}

/// [`sees`] in the lanes `V`, if the format is theirs: `V::N` targets at a time (called in
/// their code).
#[inline(always)]
fn sees_in<R: Real, V: Lanes>(
    tracer: &Tracer<'_, R>,
    origin: Vec3<R>,
    targets: &[usize; LIGHTS],
    dirs: &[Vec3<R>; LIGHTS],
    count: usize,
) -> Option<u32> {
    let job = Job::<R, V::Real>::new(tracer)?;
    let origin = cast::<Vec3<R>, Vec3<V::Real>>(&origin)?;
    let o = [V::splat(origin.x), V::splat(origin.y), V::splat(origin.z)];
    let mut seen = 0_u32;
    for start in (0..count.min(LIGHTS)).step_by(V::N) {
        // `Tracer::sees` for each lane: the target's own root first ...
        let mut goal = [<V::Real>::ZERO; MAX_LANES];
        let mut rays = Rays::EMPTY;
        let (mut alive, mut target) = (0_u32, [usize::MAX; MAX_LANES]);
        for lane in 0..V::N.min(count - start) {
            let (t, dir) = (*targets.get(start + lane)?, dirs.get(start + lane)?);
            let dir = cast::<Vec3<R>, Vec3<V::Real>>(dir)?;
            let sphere = job.sphere(t)?;
            let u = sphere.minray_root(origin, dir, &job.rules, job.strategy);
            if job.rules.accepts(u) && u < job.rules.initial_tmin {
                alive |= 1 << lane;
            }
            *goal.get_mut(lane)? = u;
            *target.get_mut(lane)? = t;
            rays.set(lane, origin, dir);
        }
        let (_, dir) = rays.lanes::<V>();
        let goal = V::load(&goal);
        // ... then every other sphere: a later one blocks with a root <= the target's, an
        // earlier one with a root < it (the first blocker decides).
        for (index, sphere) in job.all() {
            if alive == 0 {
                break;
            }
            let (mut later, mut earlier) = (0_u32, 0_u32);
            for (lane, &t) in target.iter().enumerate().take(V::N) {
                later |= u32::from(index > t && t != usize::MAX) << lane;
                earlier |= u32::from(index < t && t != usize::MAX) << lane;
            }
            if (later | earlier) & alive == 0 {
                continue;
            }
            let v = job.root(sphere, &o, &dir);
            let counts = job.accepts(v).bits();
            let le = v.le(goal).bits();
            let lt = v.lt(goal).bits();
            alive &= !(counts & ((later & le) | (earlier & lt)));
        }
        seen |= alive << start;
    }
    Some(seen)
}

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
                    for simd in lane_sets() {
                        for y in 0..height {
                            assert!(render_row_in(simd, &r.tracer, &r.camera, r.depth, y, row));
                            for (x, p) in row.iter().enumerate() {
                                let at = (width, height, x, y);
                                assert_eq!(*p, r.pixel(x as u32, y), "{simd} {at:?}");
                            }
                        }
                    }
                }
            }
        }
    }

    /// Random scenes (spheres in front of and around the eye, some duplicated so roots tie,
    /// mirrors, glass, lights, zero coefficients) give every pixel the bytes of
    /// `Renderer::pixel` at depth 4: lanes whose trees part at every level.
    fn random_scenes_equal_pixels<R: Real>() {
        let mut state = 0x4d59_5df4_d0f3_3173_u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut rendered = 0;
        for round in 0..12 {
            let mut rows = [[0.0; 12]; 7];
            for n in rows.iter_mut() {
                let pick = |x: f64, p: f64| if x < p { 0.0 } else { x };
                *n = [
                    (next() - 0.5) * 6.0,
                    next() * 12.0 - 2.0,
                    (next() - 0.5) * 6.0,
                    next(),
                    next(),
                    next(),
                    0.3 + next() * 2.0,
                    pick(next(), 0.3),
                    pick(next(), 0.4),
                    pick(next(), 0.5),
                    pick(next(), 0.6),
                    1.0 + next(),
                ];
            }
            rows[6] = rows[round % 6];
            let spheres = rows.map(|n| Sphere::<R>::from_f64(&Sphere::from_minray(n)));
            let scene = Scene::new(&spheres, Vec3::from_f64(Vec3::new(0.02, 0.05, 0.1)), 60.0);
            for variant in [Variant::Listing, Variant::Card] {
                for hit_strategy in [HitStrategy::Original, HitStrategy::Robust] {
                    let settings = Settings {
                        width: 29,
                        height: 13,
                        depth: 4,
                        variant,
                        hit_strategy,
                    };
                    let Ok(r) = Renderer::new(&scene, &settings) else {
                        continue; // a scene the checks refuse (too bright, say)
                    };
                    rendered += 1;
                    let mut row = [Rgb8::default(); 29];
                    for simd in lane_sets() {
                        for y in 0..13 {
                            let (t, c) = (&r.tracer, &r.camera);
                            assert!(render_row_in(simd, t, c, r.depth, y, &mut row));
                            for (x, p) in row.iter().enumerate() {
                                let at = (round, x, y);
                                assert_eq!(*p, r.pixel(x as u32, y), "{simd} {at:?}");
                            }
                        }
                    }
                }
            }
        }
        assert!(rendered >= 24, "{rendered} scenes rendered");
    }

    #[test]
    fn packets_equal_the_scalar_path_in_random_scenes() {
        random_scenes_equal_pixels::<f64>();
        random_scenes_equal_pixels::<f32>();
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
                    for simd in lane_sets() {
                        let seen = sees_with(simd, &t, origin, &targets, &dirs, count).unwrap();
                        for i in 0..LIGHTS {
                            let expected = i < count && t.sees(targets[i], origin, dirs[i]);
                            let ray = (origin, dirs[i]);
                            assert_eq!(seen >> i & 1 == 1, expected, "{simd} {ray:?}");
                        }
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
        for simd in Simd::ALL {
            assert!(!render_row_in(
                simd, &r.tracer, &r.camera, r.depth, 0, &mut row
            ));
        }
    }

    #[test]
    fn the_scalar_lane_set_takes_the_scalar_path() {
        let scene = &listing::SCENE;
        let settings = Settings::square::<f64>(8, 3, Variant::Listing);
        let r = Renderer::new(scene, &settings).unwrap();
        let mut row = [Rgb8::default(); 8];
        assert!(!render_row_in(
            Simd::Scalar,
            &r.tracer,
            &r.camera,
            r.depth,
            0,
            &mut row
        ));
        let t = &r.tracer;
        let none = sees_with(
            Simd::Scalar,
            t,
            Vec3::ZERO,
            &[0; LIGHTS],
            &[Vec3::ZERO; LIGHTS],
            1,
        );
        assert_eq!(none, None);
    }

    /// The lane sets this CPU runs besides the scalar one, which the tests compare them with.
    fn lane_sets() -> impl Iterator<Item = Simd> {
        Simd::ALL
            .into_iter()
            .filter(|&s| s != Simd::Scalar && s.supported())
    }
}
