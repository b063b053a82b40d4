//! The classic minray shading model: Heckbert's `intersect` and `trace`.
//!
//! At a hit, with `N` the unit normal facing the incoming ray (flipped when the ray is
//! inside, which also inverts `ir`):
//!
//! ```text
//! colour = kd * sphere_colour * (ambient + sum over visible lights of kl_l * light_colour * (N.L))
//!        + ks * reflected + kt * refracted + kl * sphere_colour
//! ```
//!
//! Each term is computed in the listing's own operation order, and the shortcuts the
//! original does not take leave every bit as it is: `docs/renderers.md` argues each one.

use core::borrow::Borrow;

use super::hit_strategy::HitStrategy;
use super::scene::Scene;
use super::sphere::{Material, Sphere};
use super::variant::RootRules;
use crate::geom::offset_point;
use crate::observe::minray::{Observer, SphereTest, Term};
use crate::observe::{RayKind, Silent};
use crate::{Ray, Real, Vec3};

/// Traces rays through a minray scene with one constant set and hit strategy, telling
/// `observer` what it does ([`Silent`] for renders: [`crate::observe`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tracer<'s, R, O = Silent> {
    pub(super) spheres: &'s [Sphere<R>],
    ambient: Vec3<R>,
    pub(super) rules: RootRules<R>,
    pub(super) strategy: HitStrategy,
    observer: O,
}

impl<'s, R: Real> Tracer<'s, R> {
    pub(crate) fn new(scene: &Scene<'s, R>, rules: RootRules<R>, strategy: HitStrategy) -> Self {
        Self {
            spheres: scene.spheres,
            ambient: scene.ambient,
            rules,
            strategy,
            observer: Silent,
        }
    }
}

impl<'s, R: Real, O: Observer<R>> Tracer<'s, R, O> {
    /// The same tracer, telling `observer`.
    pub(crate) fn observed<P: Observer<R>>(&self, observer: P) -> Tracer<'s, R, P> {
        Tracer {
            spheres: self.spheres,
            ambient: self.ambient,
            rules: self.rules,
            strategy: self.strategy,
            observer,
        }
    }

    /// minray's `intersect`: the nearest accepted hit as (sphere index, distance).
    ///
    /// Spheres are tested last to first and a hit must be strictly nearer than the best so
    /// far, so of two equally near spheres the later one in the file wins, as in the C.
    #[inline]
    pub(crate) fn intersect(&self, origin: Vec3<R>, dir: Vec3<R>) -> Option<(usize, R)> {
        let mut best = None;
        let mut tmin = self.rules.initial_tmin;
        for (index, sphere) in self.spheres.iter().enumerate().rev() {
            let u = sphere.minray_root(origin, dir, &self.rules, self.strategy);
            if O::ACTIVE {
                let roots = sphere.minray_roots(origin, dir, &self.rules, self.strategy);
                let accepted = self.rules.accepts(u);
                let test = SphereTest {
                    roots,
                    near_taken: roots.near_taken(&self.rules),
                    root: u,
                    accepted,
                    nearest: accepted && u < tmin,
                };
                self.observer.tested(index, &test);
            }
            if self.rules.accepts(u) && u < tmin {
                best = Some(index);
                tmin = u;
            }
        }
        let best = best.map(|index| (index, tmin));
        self.observer.nearest(best);
        best
    }

    /// Whether `intersect(origin, dir)` would return sphere `target`: minray's shadow test,
    /// without the search for the nearest sphere.
    ///
    /// `intersect` tests spheres last to first and keeps a hit only when it is strictly
    /// nearer than the best so far (at first `initial_tmin`). So `target`, with accepted root
    /// `u < initial_tmin`, is the answer exactly when no later sphere has an accepted root
    /// `<= u` (it would be kept first, and `u` is not strictly nearer) and no earlier sphere
    /// has an accepted root `< u` (it would replace `target`). Any such sphere decides the
    /// question, so the test stops at the first one: a shadowed point usually costs two
    /// sphere tests instead of all of them. The order the others are tested in changes the
    /// cost, never the answer: the earlier spheres first, then the later ones, which in the
    /// listing's scene meets the usual blocker (the glass, sphere 0) first (Cortex-M4F,
    /// listing: 2,628.6 to 2,538.2 instructions a pixel; card 2,134.9 to 2,051.0; other
    /// orders measured worse: docs/footprint.md). Roots are computed exactly as `intersect`
    /// computes them, so the answer is the same in every number format (NaN roots are
    /// accepted by neither).
    #[inline]
    pub(crate) fn sees(&self, target: usize, origin: Vec3<R>, dir: Vec3<R>) -> bool {
        let (rules, strategy) = (&self.rules, self.strategy);
        let Some(goal) = self.spheres.get(target) else {
            return false;
        };
        let u = goal.minray_root(origin, dir, rules, strategy);
        if !(rules.accepts(u) && u < rules.initial_tmin) {
            return false;
        }
        let root = |s: &Sphere<R>| s.minray_root(origin, dir, rules, strategy);
        let (before, after) = self.spheres.split_at(target);
        let after = after.get(1..).unwrap_or(&[]);
        let blocks_after = |s: &Sphere<R>| {
            let v = root(s);
            rules.accepts(v) && v <= u
        };
        let blocks_before = |s: &Sphere<R>| {
            let v = root(s);
            rules.accepts(v) && v < u
        };
        !(before.iter().any(blocks_before) || after.iter().any(blocks_after))
    }

    /// The light at `point` (already off the surface, normal `normal`): the ambient colour
    /// plus `kl * (N.L)` times the colour of every light that `point` sees, lights last to
    /// first. With feature `simd` the shadow rays of all lights are tested together
    /// ([`super::packet::sees`]), and the sum is made in the same order.
    #[inline]
    fn light_at(&self, point: Vec3<R>, normal: Vec3<R>) -> Vec3<R> {
        let mut light = self.ambient;
        // The packets test shadow rays without telling anyone: only a silent tracer uses them.
        #[cfg(feature = "simd")]
        let silent = self.observed(Silent);
        #[cfg(feature = "simd")]
        if !O::ACTIVE
            && super::packet::sees(
                &silent,
                point,
                &[0; super::packet::LIGHTS],
                &[Vec3::ZERO; super::packet::LIGHTS],
                0,
            )
            .is_some()
        {
            use super::packet::LIGHTS;
            let (mut targets, mut dirs, mut es, mut count) =
                ([0; LIGHTS], [Vec3::ZERO; LIGHTS], [R::ZERO; LIGHTS], 0);
            let flush = |targets: &[usize; LIGHTS],
                         dirs: &[Vec3<R>; LIGHTS],
                         es: &[R; LIGHTS],
                         count: usize,
                         light: &mut Vec3<R>| {
                let seen = super::packet::sees(&silent, point, targets, dirs, count).unwrap_or(0);
                for (i, (&l, &e)) in targets.iter().zip(es).enumerate().take(count) {
                    if let Some(lamp) = self.spheres.get(l)
                        && seen >> i & 1 == 1
                    {
                        *light = light.add_scaled(e, lamp.colour);
                    }
                }
            };
            for (l, lamp) in self.spheres.iter().enumerate().rev() {
                if lamp.material.emission == R::ZERO {
                    continue;
                }
                let towards = (lamp.centre - point).unit();
                let e = lamp.material.emission * normal.dot(towards);
                if !(e > R::ZERO) {
                    continue;
                }
                if let (Some(t), Some(d), Some(k)) = (
                    targets.get_mut(count),
                    dirs.get_mut(count),
                    es.get_mut(count),
                ) {
                    (*t, *d, *k) = (l, towards, e);
                }
                count += 1;
                if count == LIGHTS {
                    flush(&targets, &dirs, &es, count, &mut light);
                    count = 0;
                }
            }
            if count > 0 {
                flush(&targets, &dirs, &es, count, &mut light);
            }
            return light;
        }
        for (l, lamp) in self.spheres.iter().enumerate().rev() {
            if lamp.material.emission == R::ZERO {
                continue;
            }
            let towards = (lamp.centre - point).unit();
            let e = lamp.material.emission * normal.dot(towards);
            if O::ACTIVE {
                self.observer.light(l, e);
                if e > R::ZERO {
                    // The shadow ray's whole search, to show its nearest sphere (the light
                    // or the blocker); `sees` gives the same answer (tested below).
                    self.observer.ray(RayKind::Shadow, 0, point, towards);
                    self.intersect(point, towards);
                }
            }
            if e > R::ZERO && self.sees(l, point, towards) {
                light = light.add_scaled(e, lamp.colour);
                self.observer
                    .shadow(l, true, Vec3::ZERO.add_scaled(e, lamp.colour));
            } else if e > R::ZERO {
                self.observer.shadow(l, false, Vec3::ZERO);
            }
        }
        self.observer.lights(light);
        light
    }

    /// minray's `trace`: the colour seen along `origin + t * dir` with `level` bounces left
    /// (0 gives black, 1 primary rays only).
    ///
    /// Recursion is bounded by `level`, which [`super::Renderer`] checks against
    /// [`crate::MAX_DEPTH`]; each level holds one frame, so the worst-case stack is `level`
    /// frames of this function (and, above the deepest, one of [`Self::arrive`]'s where it is
    /// out of line).
    pub(crate) fn trace(&self, level: u32, origin: Vec3<R>, dir: Vec3<R>) -> Vec3<R> {
        let Some(level) = level.checked_sub(1) else {
            return Vec3::ZERO;
        };
        let surface = self.arrive(level, origin, dir);
        self.bounce(level, dir, &surface)
    }

    /// The ray's nearest hit and its [`Surface`]: all of a ray's work but its secondary
    /// rays. Where `f32` is computed in software (the Cortex-M0 and M3, RV32IMAC), this is
    /// out of line: the sphere tests' and shadow rays' temporaries then take stack once,
    /// above the deepest `trace`, not in every level's frame (docs/footprint-history.md,
    /// "RAM"); with a floating-point unit, inlined into `trace`, it costs fewer instructions.
    // `soft_float` (core/build.rs): the Cortex-M0 and M3, RV32IMAC.
    #[cfg_attr(soft_float, inline(never))]
    #[cfg_attr(not(soft_float), inline)]
    fn arrive(&self, level: u32, origin: Vec3<R>, dir: Vec3<R>) -> Surface<'s, R> {
        let hit = self.intersect(origin, dir);
        self.surface(level, origin, dir, hit)
    }

    /// [`Self::trace`], told to the observer as a ray of `kind` (what every ray but a
    /// shadow ray goes through).
    #[inline(always)]
    pub(crate) fn follow(
        &self,
        kind: RayKind,
        level: u32,
        origin: Vec3<R>,
        dir: Vec3<R>,
    ) -> Vec3<R> {
        self.observer.ray(kind, level, origin, dir);
        let colour = self.trace(level, origin, dir);
        self.observer.ray_end(colour);
        colour
    }

    /// The colour `trace(level + 1, origin, dir)` returns, given the ray's nearest hit
    /// (`intersect`'s answer, found by a packet of rays: [`super::packet`]).
    #[cfg(feature = "simd")]
    #[inline]
    pub(crate) fn shade(
        &self,
        level: u32,
        origin: Vec3<R>,
        dir: Vec3<R>,
        hit: Option<(usize, R)>,
    ) -> Vec3<R> {
        let surface = self.surface(level, origin, dir, hit);
        self.bounce(level, dir, &surface)
    }

    /// What the hit `hit` of the ray `origin + t * dir` gives before its secondary rays are
    /// traced: its own colour (glow and diffuse light) and the rays that leave it.
    #[inline]
    fn surface(
        &self,
        level: u32,
        origin: Vec3<R>,
        dir: Vec3<R>,
        hit: Option<(usize, R)>,
    ) -> Surface<'s, R> {
        let Some((index, tmin)) = hit else {
            self.observer.missed(self.ambient);
            return Surface::Finished(self.ambient);
        };
        let Some(sphere) = self.spheres.get(index) else {
            // unreachable: `intersect` returns indices into `spheres`
            return Surface::Finished(self.ambient);
        };
        let m = &sphere.material;
        let glow = Vec3::ZERO.add_scaled(m.emission, sphere.colour);
        if m.diffuse == R::ZERO && m.specular == R::ZERO && m.transmission == R::ZERO {
            // minray's lights: nothing below depends on the hit point (see `inner`).
            self.observer.glow(index, glow);
            return Surface::Finished(glow);
        }
        let mut eta = m.refractive_index;
        let point = origin.add_scaled(tmin, dir);
        // minray's normal points from the hit point to the centre: inward for a ray from
        // outside, so `cos` is negative there and the flip below turns it outward.
        let mut normal = (sphere.centre - point).unit();
        let mut cos = -dir.dot(normal);
        let flipped = cos < R::ZERO;
        if flipped {
            normal = normal.negated();
            eta = R::ONE / eta;
            cos = -cos;
        }
        self.observer.hit(point, normal, flipped, cos, eta);
        let outside = self.leave(point, normal);

        // A surface with kd = 0 (a pure mirror or glass) adds kd * light = +-0 to a sum that
        // is not -0, which changes nothing: its shadow rays are not traced. (`light` is finite:
        // Scene::validate bounds the sum; see `SceneError::LightTooBright`.)
        self.observer.term(Term::Glow, m.emission, sphere.colour);
        let inner = if m.diffuse == R::ZERO {
            glow
        } else {
            let light = self.light_at(outside, normal);
            let lit = light.filtered_by(sphere.colour);
            self.observer.term(Term::Diffuse, m.diffuse, lit);
            glow.add_scaled(m.diffuse, lit)
        };
        // With no level left, `trace` would return black for both secondary rays, and
        // `x + k * 0` is `x`: they are not made.
        if level == 0 {
            self.observer.out_of_depth();
            return Surface::Finished(inner);
        }
        let hit = Hit {
            point,
            outside,
            normal,
            cos,
            eta,
        };
        Surface::Leaving(Leaving {
            colour: inner,
            material: m,
            rays: Rays::new(self, m, dir, &hit),
        })
    }

    /// Where a secondary ray from `point` starts: the hit point itself (the original) or
    /// the point moved a few ULPs off the surface, to the side `side` it leaves from
    /// (robust).
    #[inline]
    fn leave(&self, point: Vec3<R>, side: Vec3<R>) -> Vec3<R> {
        match self.strategy {
            HitStrategy::Original => point,
            HitStrategy::Robust => offset_point(point, side),
        }
    }

    /// The colour of `surface`: its own plus `ks` times what the reflected ray sees and `kt`
    /// times what the refracted ray sees, each traced with `level` bounces left.
    #[inline]
    fn bounce(&self, level: u32, dir: Vec3<R>, surface: &Surface<'s, R>) -> Vec3<R> {
        let s = match surface {
            Surface::Finished(colour) => return *colour,
            Surface::Leaving(leaving) => leaving,
        };
        let m = s.material;
        let with_reflection = if m.specular == R::ZERO {
            s.colour
        } else {
            let ray = s.rays.reflected(dir);
            let ray: &Ray<R> = Borrow::borrow(&ray);
            let seen = self.follow(RayKind::Reflected, level, ray.origin, ray.dir);
            self.observer.term(Term::Reflected, m.specular, seen);
            s.colour.add_scaled(m.specular, seen)
        };
        if m.transmission == R::ZERO {
            return with_reflection;
        }
        let refracted = match s.rays.refracted(self, dir) {
            Ok(ray) => {
                let ray: &Ray<R> = Borrow::borrow(&ray);
                self.follow(RayKind::Refracted, level, ray.origin, ray.dir)
            }
            Err(e) => {
                self.observer.total_internal_reflection(e);
                Vec3::ZERO
            }
        };
        self.observer
            .term(Term::Refracted, m.transmission, refracted);
        with_reflection.add_scaled(m.transmission, refracted)
    }
}

/// The hit point, seen from the ray that arrives: what its secondary rays are made from.
#[derive(Clone, Copy)]
struct Hit<R> {
    /// The hit point.
    point: Vec3<R>,
    /// Where rays leaving to the normal's side start ([`Tracer::leave`]).
    outside: Vec3<R>,
    /// The unit normal, facing the arriving ray.
    normal: Vec3<R>,
    /// `-D.N`, the cosine of the angle of incidence.
    cos: R,
    /// The ratio of refractive indices, inverted for a ray from inside.
    eta: R,
}

impl<R: Real> Hit<R> {
    /// The reflected ray of the ray along `dir`.
    #[inline]
    fn reflected(&self, dir: Vec3<R>) -> Ray<R> {
        Ray::new(
            self.outside,
            dir.add_scaled(R::from_i32(2) * self.cos, self.normal),
        )
    }

    /// The refracted ray (Snell's law) of the ray along `dir`, or `Err(e)` on total
    /// internal reflection (`e`, cos^2 of the refracted angle, 0 or less).
    #[inline]
    fn refracted<O: Observer<R>>(
        &self,
        tracer: &Tracer<'_, R, O>,
        dir: Vec3<R>,
    ) -> Result<Ray<R>, R> {
        let (normal, cos, eta) = (self.normal, self.cos, self.eta);
        let e = R::ONE - eta * eta * (R::ONE - cos * cos);
        if e > R::ZERO {
            let bend = Vec3::ZERO.add_scaled(eta * cos - e.sqrt(), normal);
            let origin = tracer.leave(self.point, normal.negated());
            Ok(Ray::new(origin, bend.add_scaled(eta, dir)))
        } else {
            Err(e)
        }
    }
}

/// The secondary rays of a hit, made when the hit is shaded: where `f32` is computed in
/// software, in [`Tracer::arrive`] (out of line), so that each level of `trace` holds the
/// two rays and no temporaries of their making (Cortex-M0: 136 bytes a level, 168 with the
/// rays made as they are traced).
#[cfg(soft_float)]
#[derive(Clone, Copy)]
struct Rays<R> {
    /// The reflected ray (the hit's own origin and direction when `ks = 0`).
    reflected: Ray<R>,
    /// The refracted ray, `Err(e)` on total internal reflection (and `Err(0)` when `kt = 0`).
    refracted: Result<Ray<R>, R>,
}

#[cfg(soft_float)]
impl<R: Real> Rays<R> {
    #[inline]
    fn new<O: Observer<R>>(
        tracer: &Tracer<'_, R, O>,
        m: &Material<R>,
        dir: Vec3<R>,
        hit: &Hit<R>,
    ) -> Self {
        Self {
            reflected: if m.specular == R::ZERO {
                Ray::new(hit.outside, dir)
            } else {
                hit.reflected(dir)
            },
            refracted: if m.transmission == R::ZERO {
                Err(R::ZERO)
            } else {
                hit.refracted(tracer, dir)
            },
        }
    }

    #[inline]
    fn reflected(&self, _dir: Vec3<R>) -> &Ray<R> {
        &self.reflected
    }

    #[inline]
    fn refracted<O: Observer<R>>(
        &self,
        _tracer: &Tracer<'_, R, O>,
        _dir: Vec3<R>,
    ) -> Result<&Ray<R>, R> {
        match &self.refracted {
            Ok(ray) => Ok(ray),
            Err(e) => Err(*e),
        }
    }
}

/// The secondary rays of a hit, made as each is traced: with a floating-point unit the
/// hit's values wait in registers while the reflected ray is traced, which costs fewer
/// instructions than making both rays first (Cortex-M4F: 2,533.5 against 2,559.1 a pixel).
#[cfg(not(soft_float))]
#[derive(Clone, Copy)]
struct Rays<R>(Hit<R>);

#[cfg(not(soft_float))]
impl<R: Real> Rays<R> {
    #[inline]
    fn new<O: Observer<R>>(
        _tracer: &Tracer<'_, R, O>,
        _m: &Material<R>,
        _dir: Vec3<R>,
        hit: &Hit<R>,
    ) -> Self {
        Self(*hit)
    }

    #[inline]
    fn reflected(&self, dir: Vec3<R>) -> Ray<R> {
        self.0.reflected(dir)
    }

    #[inline]
    fn refracted<O: Observer<R>>(
        &self,
        tracer: &Tracer<'_, R, O>,
        dir: Vec3<R>,
    ) -> Result<Ray<R>, R> {
        self.0.refracted(tracer, dir)
    }
}

/// A hit ready for its secondary rays ([`Tracer::surface`]): only what the rays need, so
/// that little is held across the recursion.
#[derive(Clone, Copy)]
enum Surface<'s, R> {
    /// No ray leaves (a miss, a light, no level left): the colour is final.
    Finished(Vec3<R>),
    /// Secondary rays leave the hit.
    Leaving(Leaving<'s, R>),
}

/// A hit's colour so far and its secondary rays.
#[derive(Clone, Copy)]
struct Leaving<'s, R> {
    /// The surface's own colour: its glow plus the diffuse light (`inner`).
    colour: Vec3<R>,
    /// The hit's material (`ks` and `kt` weigh the rays).
    material: &'s Material<R>,
    /// The rays, or what they are made from.
    rays: Rays<R>,
}

#[cfg(test)]
mod tests {
    use super::super::variant::Variant;
    use super::*;

    const WHITE: Vec3<f64> = Vec3::new(1.0, 1.0, 1.0);

    fn tracer<'s>(scene: &Scene<'s, f64>) -> Tracer<'s, f64> {
        Tracer::new(scene, Variant::Card.root_rules(), HitStrategy::Original)
    }

    /// `sees(l, ...)` must answer exactly "does `intersect` return `l`?", ties included.
    fn sees_agrees_with_intersect<R: Real>() {
        // Duplicated spheres make exact ties between roots; one sphere contains the origin.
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
                for _ in 0..3000 {
                    let origin = Vec3::new(next(), next(), next());
                    let dir = Vec3::new(next(), next(), next()).unit();
                    let nearest = t.intersect(origin, dir).map(|hit| hit.0);
                    for l in 0..spheres.len() + 1 {
                        assert_eq!(
                            t.sees(l, origin, dir),
                            nearest == Some(l),
                            "{origin:?} {dir:?}"
                        );
                    }
                    // Rays from the centre of a duplicated light: its two copies tie.
                    let lamp = spheres[3].centre;
                    let nearest = t.intersect(lamp, dir).map(|hit| hit.0);
                    for l in 0..spheres.len() {
                        assert_eq!(t.sees(l, lamp, dir), nearest == Some(l));
                    }
                }
            }
        }
    }

    #[test]
    fn shadow_test_equals_nearest_hit_in_every_format() {
        sees_agrees_with_intersect::<f64>();
        sees_agrees_with_intersect::<f32>();
        sees_agrees_with_intersect::<crate::Q32_32>();
        sees_agrees_with_intersect::<crate::Q16_16>();
    }

    #[test]
    fn miss_sees_ambient_and_depth_zero_is_black() {
        let none: [Sphere<f64>; 0] = [];
        let scene = Scene::new(&none, Vec3::new(0.1, 0.2, 0.3), 25.0);
        let t = tracer(&scene);
        let d = Vec3::new(0.0, 1.0, 0.0);
        assert_eq!(t.trace(1, Vec3::ZERO, d), scene.ambient);
        assert_eq!(t.trace(0, Vec3::ZERO, d), Vec3::ZERO);
    }

    #[test]
    fn lambert_term_under_one_light_is_analytic() {
        // A white diffuse sphere at y = 5 lit by a small light straight above it: its top
        // sees N.L = 1, so colour = kd * (ambient + kl * light colour).
        let spheres = [
            Sphere::new(
                Vec3::new(0.0, 5.0, 0.0),
                WHITE,
                1.0,
                Material::new(0.5, 0.0, 0.0, 0.0, 1.0),
            ),
            Sphere::new(
                Vec3::new(0.0, 5.0, 10.0),
                WHITE,
                0.1,
                Material::new(0.0, 0.0, 0.0, 0.8, 1.0),
            ),
        ];
        let scene = Scene::new(&spheres, Vec3::new(0.1, 0.1, 0.1), 25.0);
        let t = tracer(&scene);
        // A ray straight down onto the top of the sphere, from below the light.
        let c = t.trace(1, Vec3::new(0.0, 5.0, 3.0), Vec3::new(0.0, 0.0, -1.0));
        assert!((c.x - 0.5 * (0.1 + 0.8)).abs() < 1e-12, "{c:?}");
        // The point facing the eye has the light behind its horizon (N.L < 0): ambient only.
        let front = t.trace(1, Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0));
        assert!((front.x - 0.5 * 0.1).abs() < 1e-12, "{front:?}");
    }

    #[test]
    fn occluder_casts_a_shadow() {
        let big = Sphere::new(
            Vec3::new(0.0, 5.0, 0.0),
            WHITE,
            1.0,
            Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
        );
        let small = Sphere::new(
            Vec3::new(0.0, 5.0, 2.5),
            WHITE,
            0.8,
            Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
        );
        let lamp = Sphere::new(
            Vec3::new(0.0, 5.0, 10.0),
            WHITE,
            0.1,
            Material::new(0.0, 0.0, 0.0, 1.0, 1.0),
        );
        // The ray meets the big sphere at (0, 4.4, 0.8), below the small one; the line from
        // there to the lamp passes 0.49 from the small sphere's centre, inside its radius.
        let (origin, dir) = (Vec3::new(0.0, 3.0, 0.8), Vec3::new(0.0, 1.0, 0.0));
        let lit = [big, lamp];
        let lit_scene = Scene::new(&lit, Vec3::ZERO, 25.0);
        assert!(tracer(&lit_scene).trace(1, origin, dir).x > 0.7);
        let shadowed = [big, small, lamp];
        let scene = Scene::new(&shadowed, Vec3::ZERO, 25.0);
        assert_eq!(tracer(&scene).trace(1, origin, dir), Vec3::ZERO);
    }

    #[test]
    fn mirror_reflects_what_is_behind_the_eye() {
        // A perfect mirror (ks = 1) facing the eye reflects the ray straight back; behind the
        // eye there is a red emitter.
        let spheres = [
            Sphere::new(
                Vec3::new(0.0, 5.0, 0.0),
                WHITE,
                1.0,
                Material::new(0.0, 1.0, 0.0, 0.0, 1.0),
            ),
            Sphere::new(
                Vec3::new(0.0, -5.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                1.0,
                Material::new(0.0, 0.0, 0.0, 1.0, 1.0),
            ),
        ];
        let scene = Scene::new(&spheres, Vec3::ZERO, 25.0);
        let t = tracer(&scene);
        assert_eq!(t.trace(1, Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0)), Vec3::ZERO);
        assert_eq!(
            t.trace(2, Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0)),
            Vec3::new(1.0, 0.0, 0.0)
        );
    }

    #[test]
    fn glass_passes_the_ray_straight_through_at_normal_incidence() {
        // kt = 1 glass sphere on the axis, red emitter behind it: at normal incidence the ray
        // is not bent (Snell), so two refractions later it reaches the emitter.
        let spheres = [
            Sphere::new(
                Vec3::new(0.0, 20.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                1.0,
                Material::new(0.0, 0.0, 0.0, 1.0, 1.0),
            ),
            Sphere::new(
                Vec3::new(0.0, 5.0, 0.0),
                WHITE,
                1.0,
                Material::new(0.0, 0.0, 1.0, 0.0, 1.5),
            ),
        ];
        let scene = Scene::new(&spheres, Vec3::ZERO, 25.0);
        let t = tracer(&scene);
        let c = t.trace(3, Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0));
        assert!((c.x - 1.0).abs() < 1e-12 && c.y == 0.0, "{c:?}");
    }
}
