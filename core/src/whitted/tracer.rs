//! The lecture's shading model: Phong illumination with shadow rays, recursive reflection
//! and refraction (Whitted, 1980).
//!
//! At the nearest hit `P`, with `N` the shading normal turned to face the ray `D`:
//!
//! ```text
//! I = k_A * ambient * colour
//!   + sum over lights, over visible light samples:
//!         light colour * [k_D (N.L) colour + k_S max(0, R.E)^n],   R = L - 2 (L.N) N,  E = D
//!   + reflection   * trace(D - 2 (D.N) N)
//!   + transmission * trace(refracted D)      (Snell; total internal reflection reflects)
//! ```

use super::camera::concentric_disc;
use super::id_buffer::IdRow;
use super::light::Light;
use super::material::Material;
use super::object::Object;
use super::shadow_cache::Pixel;
use super::world::World;
#[cfg(feature = "simd")]
use crate::accel::BoundingKind;
use crate::accel::{self, Accel, BoundingVolume, Structure};
#[cfg(feature = "simd")]
use crate::geom::Aabb;
use crate::geom::{offset_point, reflect, refract};
use crate::num::powi;
use crate::observe::whitted::{Observer, Phong, Term, Test};
use crate::observe::{RayKind, Silent};
#[cfg(feature = "simd")]
use crate::shapes::Shape;
use crate::shapes::SurfaceHit;
use crate::{Ray, Real, Vec3};

/// Traces rays through a [`World`], telling `observer` what it does ([`Silent`] for
/// renders: [`crate::observe`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tracer<'w, R, O = Silent> {
    objects: &'w [Object<'w, R>],
    accel: Accel<'w, R>,
    bounding: &'w [Option<BoundingVolume<R>>],
    materials: &'w [Material<R>],
    lights: &'w [Light<R>],
    ambient: Vec3<R>,
    background: Vec3<R>,
    /// The largest `t` (infinity, or the format's largest value).
    far: R,
    /// A padded box around each of the first [`CULLED`] objects whose own test costs more
    /// than a box's (not planes, which are unbounded, nor boxes), tested first in linear
    /// search: a ray that misses it misses the object ([`BoundingVolume::may_hit`]), so the
    /// answer is the same. Boxes are padded by the scene's extent, as the acceleration
    /// structures pad theirs ([`accel::padded`]).
    #[cfg(feature = "simd")]
    culls: [Option<BoundingVolume<R>>; CULLED],
    observer: O,
}

/// How many objects [`Tracer`] keeps a culling box for (with feature `simd`).
#[cfg(feature = "simd")]
const CULLED: usize = 16;

impl<'w, R: Real> Tracer<'w, R> {
    pub(crate) fn new(world: &World<'w, R>) -> Self {
        Self {
            objects: world.objects,
            accel: world.accel,
            bounding: world.bounding,
            materials: world.materials,
            lights: world.lights,
            ambient: world.ambient,
            background: world.background,
            far: R::from_f64(f64::INFINITY),
            #[cfg(feature = "simd")]
            culls: culls(world.objects),
            observer: Silent,
        }
    }

    /// The same tracer, telling `observer`.
    pub(crate) fn observed<O: Observer<R>>(&self, observer: O) -> Tracer<'w, R, O> {
        Tracer {
            objects: self.objects,
            accel: self.accel,
            bounding: self.bounding,
            materials: self.materials,
            lights: self.lights,
            ambient: self.ambient,
            background: self.background,
            far: self.far,
            #[cfg(feature = "simd")]
            culls: self.culls,
            observer,
        }
    }
}

impl<'w, R: Real, O: Observer<R>> Tracer<'w, R, O> {
    /// Whether linear search may skip object `i` for the ray with `0 < t < t_max`.
    #[inline(always)]
    fn culled(&self, i: usize, ray: &Ray<R>, t_max: R) -> bool {
        #[cfg(feature = "simd")]
        if let Some(Some(volume)) = self.culls.get(i) {
            return !volume.may_hit(ray, R::ZERO, t_max);
        }
        let _ = (i, ray, t_max);
        false
    }

    /// The nearest object on the ray with `0 < t`: linear search's answer (the lowest
    /// index among equally near objects), through the world's structure if it has one.
    pub(crate) fn nearest(&self, ray: &Ray<R>) -> Option<(&'w Object<'w, R>, SurfaceHit<R>)> {
        self.nearest_counted(ray, &mut ())
    }

    /// [`Self::nearest`], telling `tally` of every object test.
    #[inline]
    pub(crate) fn nearest_counted(
        &self,
        ray: &Ray<R>,
        tally: &mut impl Tally,
    ) -> Option<(&'w Object<'w, R>, SurfaceHit<R>)> {
        if self.searches_linearly() {
            // Linear search as written (what `accel::nearest` does too, in fewer
            // instructions on a microcontroller).
            let mut best: Option<(&'w Object<'w, R>, SurfaceHit<R>)> = None;
            let mut t_max = self.far;
            for (i, object) in self.objects.iter().enumerate() {
                tally.test();
                if self.culled(i, ray, t_max) {
                    self.observer.tested(i, Test::Culled);
                    continue;
                }
                if let Some(hit) = object.intersect(ray, R::ZERO, t_max) {
                    self.observer.tested(i, Test::Hit(hit.t));
                    t_max = hit.t;
                    best = Some((object, hit));
                } else {
                    self.observer.tested(i, Test::Miss);
                }
            }
            return best;
        }
        let objects = self.objects;
        accel::nearest(&self.accel, objects.len(), ray, self.far, |i, t_max| {
            if !self.may_hit(i, ray, t_max) {
                self.observer.tested(i, Test::Culled);
                return None;
            }
            tally.test();
            let hit = objects.get(i)?.intersect(ray, R::ZERO, t_max);
            self.observer
                .tested(i, hit.map_or(Test::Miss, |hit| Test::Hit(hit.t)));
            let hit = hit?;
            Some((hit.t, hit))
        })
        .and_then(|(i, _, hit)| Some((objects.get(i)?, hit)))
    }

    /// The nearest object on a camera ray through pixel `x` of `row`: the same answer as
    /// [`Self::nearest`], from the row's candidates.
    #[inline]
    pub(crate) fn nearest_in_row(
        &self,
        row: &IdRow<'_, R>,
        x: u32,
        ray: &Ray<R>,
        tally: &mut impl Tally,
    ) -> Option<(&'w Object<'w, R>, SurfaceHit<R>)> {
        if !row.is_active() {
            return self.nearest_counted(ray, tally);
        }
        let objects = self.objects;
        row.nearest(x, ray, self.far, |i, t_max| {
            if !self.may_hit(i, ray, t_max) {
                return None;
            }
            tally.test();
            let hit = objects.get(i)?.intersect(ray, R::ZERO, t_max)?;
            Some((hit.t, hit))
        })
        .and_then(|(i, _, hit)| Some((objects.get(i)?, hit)))
    }

    /// The observer.
    pub(crate) fn observer(&self) -> &O {
        &self.observer
    }

    /// The objects.
    pub(crate) fn objects(&self) -> &'w [Object<'w, R>] {
        self.objects
    }

    /// Whether anything lies on the ray with `0 < t < t_max` (the cheap shadow test; the
    /// first blocker ends it). The last blocker of light `light` is tested first, and a new
    /// one is remembered: the answer is the same in any order ([`super::shadow_cache`]).
    fn occluded(&self, ray: &Ray<R>, t_max: R, light: usize, px: &mut Pixel) -> bool {
        let objects = self.objects;
        let blocks = |i: usize| {
            self.may_hit(i, ray, t_max)
                && !(self.searches_linearly() && self.culled(i, ray, t_max))
                && objects.get(i).is_some_and(|o| o.hits(ray, R::ZERO, t_max))
        };
        let last = px.shadows.get(light);
        if let Some(i) = last
            && blocks(i)
        {
            return true;
        }
        let mut blocker = None;
        let found = if self.searches_linearly() {
            (0..objects.len()).any(|i| {
                let hit = Some(i) != last && blocks(i);
                if hit {
                    blocker = Some(i);
                }
                hit
            })
        } else {
            accel::any(&self.accel, objects.len(), ray, t_max, |i| {
                let hit = Some(i) != last && blocks(i);
                if hit {
                    blocker = Some(i);
                }
                hit
            })
        };
        if let Some(i) = blocker {
            px.shadows.set(light, i);
        }
        found
    }

    /// Whether every ray tests every object in order, with no bounding volume first: the
    /// plain loop. Always, when no structure and no bounding volumes are compiled in (as
    /// in firmware), so the rest is not compiled at all.
    #[inline(always)]
    fn searches_linearly(&self) -> bool {
        matches!(self.accel.structure, Structure::None)
            && (cfg!(not(feature = "bounding-volumes")) || self.bounding.is_empty())
    }

    /// Whether object `i`'s bounding volume (if it has one) lets the ray through.
    #[inline]
    fn may_hit(&self, i: usize, ray: &Ray<R>, t_max: R) -> bool {
        if cfg!(not(feature = "bounding-volumes")) {
            return true;
        }
        match self.bounding.get(i) {
            Some(Some(b)) => b.may_hit(ray, R::ZERO, t_max),
            _ => true,
        }
    }

    /// The colour seen along `ray` with `depth` levels of rays left (0 gives black).
    pub(crate) fn trace(&self, ray: &Ray<R>, depth: u32, px: &mut Pixel) -> Vec3<R> {
        if depth == 0 {
            return Vec3::ZERO;
        }
        self.shade(ray, self.nearest(ray), depth, px)
    }

    /// [`Self::trace`], told to the observer as a ray of `kind` (what every ray but a
    /// shadow ray goes through).
    #[inline(always)]
    pub(crate) fn follow(
        &self,
        kind: RayKind,
        ray: &Ray<R>,
        depth: u32,
        px: &mut Pixel,
    ) -> Vec3<R> {
        self.observer.ray(kind, depth, ray);
        let colour = self.trace(ray, depth, px);
        self.observer.ray_end(colour);
        colour
    }

    /// The colour seen along `ray` (`depth >= 1` levels left) given its nearest hit.
    #[inline]
    pub(crate) fn shade(
        &self,
        ray: &Ray<R>,
        found: Option<(&'w Object<'w, R>, SurfaceHit<R>)>,
        depth: u32,
        px: &mut Pixel,
    ) -> Vec3<R> {
        if O::ACTIVE {
            let index = |o| self.objects.iter().position(|p| core::ptr::eq(p, o));
            let nearest = found.and_then(|(o, hit)| Some((index(o)?, hit.t)));
            self.observer.nearest(nearest);
        }
        let Some((object, hit)) = found else {
            self.observer.missed(self.background);
            return self.background;
        };
        let Some(m) = self.materials.get(object.material) else {
            return self.background; // unreachable: World::validate checks the index
        };
        let point = ray.at(hit.t);
        let d = ray.dir;
        let entering = hit.geometric_normal.dot(d) < R::ZERO;
        let (n, ng) = if entering {
            (hit.normal, hit.geometric_normal)
        } else {
            (-hit.normal, -hit.geometric_normal)
        };
        let above = offset_point(point, ng);
        self.observer.hit(point, n, !entering, object.material);

        let mut colour = self.ambient.filtered_by(m.colour) * m.ambient;
        self.observer.ambient(colour);
        if m.diffuse > R::ZERO || m.specular > R::ZERO {
            for (index, light) in self.lights.iter().enumerate() {
                self.observer.light(index);
                colour = colour + self.direct(index, light, above, n, d, m, px);
            }
        }
        if O::ACTIVE && depth <= 1 && (m.reflection > R::ZERO || m.transmission > R::ZERO) {
            self.observer.out_of_depth();
        }
        if depth > 1 && m.reflection > R::ZERO {
            let reflected = Ray::new(above, reflect(d, n));
            let seen = self.follow(RayKind::Reflected, &reflected, depth - 1, px);
            self.observer.term(Term::Reflected, m.reflection, seen);
            colour = colour.add_scaled(m.reflection, seen);
        }
        if depth > 1 && m.transmission > R::ZERO {
            let eta = if entering {
                R::ONE / m.refractive_index
            } else {
                m.refractive_index
            };
            let bent = match refract(d, n, eta) {
                Some(dir) => Ray::new(offset_point(point, -ng), dir.unit()),
                // Total internal reflection: the light that cannot leave is reflected.
                None => {
                    self.observer.total_internal_reflection();
                    Ray::new(above, reflect(d, n))
                }
            };
            let seen = self.follow(RayKind::Refracted, &bent, depth - 1, px);
            self.observer.term(Term::Refracted, m.transmission, seen);
            colour = colour.add_scaled(m.transmission, seen);
        }
        colour
    }

    /// Light arriving from light number `index` at `p` (already off the surface),
    /// Phong-weighted.
    #[allow(clippy::too_many_arguments)]
    fn direct(
        &self,
        index: usize,
        light: &Light<R>,
        p: Vec3<R>,
        n: Vec3<R>,
        d: Vec3<R>,
        m: &Material<R>,
        px: &mut Pixel,
    ) -> Vec3<R> {
        let phong_terms = |l: Vec3<R>| -> Phong<R> {
            let n_dot_l = n.dot(l);
            let r = l.add_scaled(-(n_dot_l + n_dot_l), n);
            // A cosine is at most 1, but unit vectors rounded in fixed point are up to
            // about 1e-3 too long in Q16.16, and a high power of 1.001 overflows.
            let r_dot_e = r.dot(d);
            let highlight = if r_dot_e > R::ZERO && m.specular > R::ZERO {
                let cosine = if r_dot_e > R::ONE { R::ONE } else { r_dot_e };
                m.specular * powi(cosine, m.shininess)
            } else {
                R::ZERO
            };
            let diffuse = m.colour * (m.diffuse * n_dot_l);
            Phong {
                n_dot_l,
                r_dot_e,
                diffuse,
                highlight,
                value: diffuse.add_scaled(highlight, Vec3::new(R::ONE, R::ONE, R::ONE)),
            }
        };
        let phong = |l: Vec3<R>| phong_terms(l).value;
        // The shadow ray toward `to` (a point) or along `to` to infinity: its direction and
        // length, and whether the light is in front of the surface at all.
        let towards = |to: Vec3<R>, infinite: bool| -> (Vec3<R>, R, bool) {
            let (l, dist) = if infinite {
                (to, self.far)
            } else {
                let v = to - p;
                let dist = v.length();
                (v * (R::ONE / dist), dist)
            };
            (l, dist, n.dot(l) > R::ZERO)
        };
        // One visible sample's light, or zero.
        let sample = |(l, dist, facing): (Vec3<R>, R, bool), px: &mut Pixel| -> Vec3<R> {
            self.observer.light_sample(l, dist, facing);
            if !facing {
                return Vec3::ZERO;
            }
            let shadow = Ray::new(p, l);
            self.observer.ray(RayKind::Shadow, 0, &shadow);
            if self.occluded(&shadow, dist, index, px) {
                // The blocker found is now the light's last blocker (`occluded` sets it).
                self.observer.shadow(px.shadows.get(index));
                return Vec3::ZERO;
            }
            self.observer.shadow(None);
            let terms = phong_terms(l);
            self.observer.phong(&terms);
            terms.value
        };
        let received = match *light {
            Light::Point { position, .. } => sample(towards(position, false), px),
            Light::Directional { direction, .. } => sample(towards((-direction).unit(), true), px),
            Light::Sphere {
                centre,
                radius,
                samples,
                ..
            } => {
                // Jittered samples over the disc the sphere shows `p`.
                let w = (centre - p).unit();
                let helper = if w.x.abs() > R::from_f64(0.9) {
                    Vec3::new(R::ZERO, R::ONE, R::ZERO)
                } else {
                    Vec3::new(R::ONE, R::ZERO, R::ZERO)
                };
                let u = w.cross(helper).unit();
                let v = w.cross(u);
                let sum = self.area(samples, p, index, px, &towards, &sample, &phong, |a, b| {
                    let (dx, dy) = concentric_disc(a, b);
                    centre.add_scaled(radius * dx, u).add_scaled(radius * dy, v)
                });
                sum * (R::ONE / R::from_i32((samples * samples) as i32))
            }
            Light::Rectangle {
                corner,
                edge_u,
                edge_v,
                samples,
                ..
            } => {
                let sum = self.area(samples, p, index, px, &towards, &sample, &phong, |a, b| {
                    corner.add_scaled(a, edge_u).add_scaled(b, edge_v)
                });
                sum * (R::ONE / R::from_i32((samples * samples) as i32))
            }
        };
        let received = received.filtered_by(light.colour());
        self.observer.light_end(index, received);
        received
    }

    /// The sum, in sample order, of the light `p` receives from the `n x n` jittered points
    /// `at(a, b)` of area light number `light`: one sample at a time (`sample`), or, with
    /// feature `simd`, [`PACKET`] shadow rays at a time ([`Self::occluded_packet`]) with
    /// `towards` and `phong` making exactly what `sample` makes of each.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn area(
        &self,
        n: u32,
        p: Vec3<R>,
        light: usize,
        px: &mut Pixel,
        towards: &impl Fn(Vec3<R>, bool) -> (Vec3<R>, R, bool),
        sample: &impl Fn((Vec3<R>, R, bool), &mut Pixel) -> Vec3<R>,
        phong: &impl Fn(Vec3<R>) -> Vec3<R>,
        at: impl Fn(R, R) -> Vec3<R>,
    ) -> Vec3<R> {
        let mut sum = Vec3::ZERO;
        // An observer sees each shadow ray on its own: the same sum (`occluded_packet`).
        if !cfg!(feature = "simd") || O::ACTIVE {
            let _ = (light, phong);
            stratified(n, px, |a, b, px| {
                sum = sum + sample(towards(at(a, b), false), px);
            });
            return sum;
        }
        let _ = sample;
        let mut dirs = [Vec3::ZERO; PACKET];
        let mut dists = [R::ZERO; PACKET];
        let mut facing = 0_u32;
        let mut len = 0;
        let flush = |dirs: &[Vec3<R>; PACKET],
                     dists: &[R; PACKET],
                     facing: u32,
                     len: usize,
                     sum: &mut Vec3<R>,
                     px: &mut Pixel| {
            let blocked = self.occluded_packet(p, dirs, dists, facing, light, px);
            for (i, &l) in dirs.iter().enumerate().take(len) {
                let lit = (facing & !blocked) >> i & 1 == 1;
                *sum = *sum + if lit { phong(l) } else { Vec3::ZERO };
            }
        };
        stratified(n, px, |a, b, px| {
            let (l, dist, front) = towards(at(a, b), false);
            if let (Some(d), Some(t)) = (dirs.get_mut(len), dists.get_mut(len)) {
                (*d, *t) = (l, dist);
            }
            facing |= u32::from(front) << len;
            len += 1;
            if len == PACKET {
                flush(&dirs, &dists, facing, len, &mut sum, px);
                (facing, len) = (0, 0);
            }
        });
        if len > 0 {
            flush(&dirs, &dists, facing, len, &mut sum, px);
        }
        sum
    }

    /// [`Self::occluded`] for the rays `p + t dirs[i]`, `0 < t < dists[i]`, of the lanes set
    /// in `open`, toward light number `light`: the blocked ones, as bits. Each object is
    /// tested against all open rays at once ([`super::shadow_packet`] where it has lanes),
    /// the light's last blocker first; a ray is closed by its first blocker.
    fn occluded_packet(
        &self,
        p: Vec3<R>,
        dirs: &[Vec3<R>; PACKET],
        dists: &[R; PACKET],
        open: u32,
        light: usize,
        px: &mut Pixel,
    ) -> u32 {
        let lanes = dirs.iter().zip(dists).enumerate();
        if !self.searches_linearly() {
            let mut blocked = 0;
            for (i, (&l, &dist)) in lanes {
                if open >> i & 1 == 1 && self.occluded(&Ray::new(p, l), dist, light, px) {
                    blocked |= 1 << i;
                }
            }
            return blocked;
        }
        let objects = self.objects;
        let last = px.shadows.get(light);
        let order = last
            .into_iter()
            .chain((0..objects.len()).filter(|&i| Some(i) != last));
        let (mut open, mut blocked) = (open, 0_u32);
        #[cfg(feature = "simd")]
        let rays = super::shadow_packet::Rays::new(p, dirs, dists);
        for i in order {
            if open == 0 {
                break;
            }
            let Some(object) = objects.get(i) else {
                continue;
            };
            #[cfg(feature = "simd")]
            let packet = super::shadow_packet::hits(object, &rays, open);
            #[cfg(not(feature = "simd"))]
            let packet = None;
            // Without `simd` the packet is always `None`: the same code, ray by ray.
            #[cfg_attr(not(feature = "simd"), allow(clippy::unnecessary_literal_unwrap))]
            let hit = packet.unwrap_or_else(|| {
                // Ray by ray, each first against the object's culling box, if it has one
                // (all lanes at once where the box has lanes: `shadow_packet::may_hit`).
                #[cfg(feature = "simd")]
                let lanes = match self.culls.get(i) {
                    Some(Some(volume)) => super::shadow_packet::may_hit(volume, &rays, open),
                    _ => None,
                };
                #[cfg(not(feature = "simd"))]
                let lanes = None;
                let (open, culled) = match lanes {
                    Some(lanes) => (lanes, true),
                    None => (open, false),
                };
                let mut hit = 0;
                for (lane, (&l, &dist)) in dirs.iter().zip(dists).enumerate() {
                    let ray = Ray::new(p, l);
                    if open >> lane & 1 == 1
                        && (culled || !self.culled(i, &ray, dist))
                        && object.hits(&ray, R::ZERO, dist)
                    {
                        hit |= 1 << lane;
                    }
                }
                hit
            });
            if hit != 0 {
                blocked |= hit;
                open &= !hit;
                px.shadows.set(light, i);
            }
        }
        blocked
    }
}

/// The most shadow rays of one light tested together.
pub(super) const PACKET: usize = 8;

/// The culling boxes of [`Tracer::culled`] for `objects`.
#[cfg(feature = "simd")]
fn culls<R: Real>(objects: &[Object<'_, R>]) -> [Option<BoundingVolume<R>>; CULLED] {
    let mut culls = [None; CULLED];
    let scene = objects
        .iter()
        .filter_map(Object::bounds)
        .fold(None, |all: Option<Aabb<R>>, b| {
            Some(all.map_or(b, |a| a.union(&b)))
        });
    let Some(scene) = scene else {
        return culls;
    };
    for (cull, object) in culls.iter_mut().zip(objects) {
        let cheap = match object.shape {
            Shape::Plane(_) => true,
            #[cfg(feature = "shape-box")]
            Shape::AaBox(_) => true,
            _ => false,
        };
        if !cheap && let Some(b) = object.bounds() {
            *cull = Some(BoundingVolume::around_box(BoundingKind::Box, &b, &scene));
        }
    }
    culls
}

/// Calls `f(a, b)` for `n x n` jittered points of the unit square.
fn stratified<R: Real>(n: u32, px: &mut Pixel, mut f: impl FnMut(R, R, &mut Pixel)) {
    let inv = R::ONE / R::from_i32(n as i32);
    for j in 0..n {
        for i in 0..n {
            let a = (R::from_i32(i as i32) + px.rng.next()) * inv;
            let b = (R::from_i32(j as i32) + px.rng.next()) * inv;
            f(a, b, px);
        }
    }
}

/// Counts object tests (of camera rays, for teaching); `()` counts nothing and costs
/// nothing.
pub(crate) trait Tally {
    /// One object was tested.
    fn test(&mut self);
}

impl Tally for () {
    #[inline(always)]
    fn test(&mut self) {}
}

impl Tally for u64 {
    #[inline]
    fn test(&mut self) {
        *self += 1;
    }
}
