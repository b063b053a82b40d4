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
use super::sampling::PixelRng;
use super::world::World;
use crate::accel::{self, Accel, BoundingVolume, Structure};
use crate::geom::{offset_point, reflect, refract};
use crate::num::powi;
use crate::shapes::SurfaceHit;
use crate::{Ray, Real, Vec3};

/// Traces rays through a [`World`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tracer<'w, R> {
    objects: &'w [Object<'w, R>],
    accel: Accel<'w, R>,
    bounding: &'w [Option<BoundingVolume<R>>],
    materials: &'w [Material<R>],
    lights: &'w [Light<R>],
    ambient: Vec3<R>,
    background: Vec3<R>,
    /// The largest `t` (infinity, or the format's largest value).
    far: R,
}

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
        }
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
            for object in self.objects {
                tally.test();
                if let Some(hit) = object.intersect(ray, R::ZERO, t_max) {
                    t_max = hit.t;
                    best = Some((object, hit));
                }
            }
            return best;
        }
        let objects = self.objects;
        accel::nearest(&self.accel, objects.len(), ray, self.far, |i, t_max| {
            if !self.may_hit(i, ray, t_max) {
                return None;
            }
            tally.test();
            let hit = objects.get(i)?.intersect(ray, R::ZERO, t_max)?;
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

    /// The objects.
    pub(crate) fn objects(&self) -> &'w [Object<'w, R>] {
        self.objects
    }

    /// Whether anything lies on the ray with `0 < t < t_max` (the cheap shadow test; the
    /// first blocker ends it).
    fn occluded(&self, ray: &Ray<R>, t_max: R) -> bool {
        if self.searches_linearly() {
            return self.objects.iter().any(|o| o.hits(ray, R::ZERO, t_max));
        }
        let objects = self.objects;
        accel::any(&self.accel, objects.len(), ray, t_max, |i| {
            self.may_hit(i, ray, t_max)
                && objects.get(i).is_some_and(|o| o.hits(ray, R::ZERO, t_max))
        })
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
    pub(crate) fn trace(&self, ray: &Ray<R>, depth: u32, rng: &mut PixelRng) -> Vec3<R> {
        if depth == 0 {
            return Vec3::ZERO;
        }
        self.shade(ray, self.nearest(ray), depth, rng)
    }

    /// The colour seen along `ray` (`depth >= 1` levels left) given its nearest hit.
    #[inline]
    pub(crate) fn shade(
        &self,
        ray: &Ray<R>,
        found: Option<(&'w Object<'w, R>, SurfaceHit<R>)>,
        depth: u32,
        rng: &mut PixelRng,
    ) -> Vec3<R> {
        let Some((object, hit)) = found else {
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

        let mut colour = self.ambient.filtered_by(m.colour) * m.ambient;
        if m.diffuse > R::ZERO || m.specular > R::ZERO {
            for light in self.lights {
                colour = colour + self.direct(light, above, n, d, m, rng);
            }
        }
        if depth > 1 && m.reflection > R::ZERO {
            let reflected = Ray::new(above, reflect(d, n));
            colour = colour.add_scaled(m.reflection, self.trace(&reflected, depth - 1, rng));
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
                None => Ray::new(above, reflect(d, n)),
            };
            colour = colour.add_scaled(m.transmission, self.trace(&bent, depth - 1, rng));
        }
        colour
    }

    /// Light arriving from one light at `p` (already off the surface), Phong-weighted.
    fn direct(
        &self,
        light: &Light<R>,
        p: Vec3<R>,
        n: Vec3<R>,
        d: Vec3<R>,
        m: &Material<R>,
        rng: &mut PixelRng,
    ) -> Vec3<R> {
        let phong = |l: Vec3<R>| -> Vec3<R> {
            let n_dot_l = n.dot(l);
            let r = l.add_scaled(-(n_dot_l + n_dot_l), n);
            let r_dot_e = r.dot(d);
            let highlight = if r_dot_e > R::ZERO && m.specular > R::ZERO {
                m.specular * powi(r_dot_e, m.shininess)
            } else {
                R::ZERO
            };
            (m.colour * (m.diffuse * n_dot_l))
                .add_scaled(highlight, Vec3::new(R::ONE, R::ONE, R::ONE))
        };
        // One visible sample toward `target` (a point) or along `l` to infinity.
        let sample = |to: Vec3<R>, infinite: bool| -> Vec3<R> {
            let (l, dist) = if infinite {
                (to, self.far)
            } else {
                let v = to - p;
                let dist = v.length();
                (v * (R::ONE / dist), dist)
            };
            if !(n.dot(l) > R::ZERO) || self.occluded(&Ray::new(p, l), dist) {
                return Vec3::ZERO;
            }
            phong(l)
        };
        let received = match *light {
            Light::Point { position, .. } => sample(position, false),
            Light::Directional { direction, .. } => sample((-direction).unit(), true),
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
                let mut sum = Vec3::ZERO;
                stratified(samples, rng, |a, b| {
                    let (dx, dy) = concentric_disc(a, b);
                    let q = centre.add_scaled(radius * dx, u).add_scaled(radius * dy, v);
                    sum = sum + sample(q, false);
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
                let mut sum = Vec3::ZERO;
                stratified(samples, rng, |a, b| {
                    let q = corner.add_scaled(a, edge_u).add_scaled(b, edge_v);
                    sum = sum + sample(q, false);
                });
                sum * (R::ONE / R::from_i32((samples * samples) as i32))
            }
        };
        received.filtered_by(light.colour())
    }
}

/// Calls `f(a, b)` for `n x n` jittered points of the unit square.
fn stratified<R: Real>(n: u32, rng: &mut PixelRng, mut f: impl FnMut(R, R)) {
    let inv = R::ONE / R::from_i32(n as i32);
    for j in 0..n {
        for i in 0..n {
            let a = (R::from_i32(i as i32) + rng.next()) * inv;
            let b = (R::from_i32(j as i32) + rng.next()) * inv;
            f(a, b);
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
