//! "To accelerate the first raycast, don't raycast": an ID buffer for camera rays, one
//! picture row at a time.
//!
//! The lecture rasterises the scene into a z-buffer that holds, per pixel, the primitive
//! seen there, and lets each camera ray start from that candidate. Here the buffer is one
//! row long (a whole frame would not fit a microcontroller), lives in memory the caller
//! gives, and is *conservative*: it never decides a hit, it only says which objects a camera
//! ray through a pixel can possibly meet and which to test first. The objects' own tests
//! then decide, and the answer is exactly [`crate::accel::nearest`]'s over all objects (the
//! same object, the same `t`, the lowest index among equal `t`s), so pictures are the same
//! bytes as with ray casting.
//!
//! # Per frame: footprints ([`Footprint`], one per object)
//!
//! Every bounded object gets its world box grown by [`crate::accel::padded`] (the margin
//! the acceleration structures already rely on: a computed hit lies inside it) and its
//! screen footprint:
//!
//! - **boxes, spheres, cylinders, cones, meshes, transformed objects**: the rectangle around
//!   the projections of the padded box's eight corners (the projection of a convex set in
//!   front of the eye is the convex hull of its corners' projections), widened by a pixel;
//! - **triangles and polygons** additionally by their exact projected coverage, row by row
//!   (the polygon clipped to the row's band), widened by how far a point within the pad
//!   `rho = 2 sqrt(3) pad` of the surface can project away from it: moving `Q` by `d`,
//!   `|d| <= rho`, moves `x/z` by at most `rho sqrt(1 + (x/z)^2) / (z - rho)`, with `x/z`
//!   at most the vertices' largest (the projection of a triangle is the triangle of the
//!   projections) and `z` at least the nearest vertex's depth;
//! - a box reaching behind the eye plane covers the whole screen; one wholly behind it
//!   covers nothing (camera rays go forward); unbounded shapes (planes, infinite
//!   quadrics) cover the whole screen.
//!
//! Every widening also adds a pixel, plus 16 units of rounding of the number format at the
//! largest screen coordinate, for the rounding of the camera's own ray and of the
//! projection (computed in `f64`).
//!
//! # Per row: candidates
//!
//! [`IdBuffer::row`] lists the objects whose footprint meets the row's band (with each
//! one's span of pixels, [`RowEntry`]) and writes for every pixel the covering object with
//! the smallest *far* bound (the farthest distance from the eye to its padded box): the
//! object most likely to hide the others, so tested first.
//!
//! # Per camera ray: exact nearest hit
//!
//! The pixel's candidate is tested first (without a bound). Then every other object of the
//! row whose span covers the pixel is offered, in index order, exactly as
//! [`crate::accel::nearest`] offers the primitives a structure finds: an object whose padded
//! box the ray enters strictly after the nearest hit so far is skipped (the same widened
//! slab test as the structures'), a lower index than the best is tested without the bound
//! (it wins a tie), a higher one with it. Objects outside the row's list cannot be hit by
//! this ray (their footprint misses every sample position of the pixel), and an object
//! that cannot be hit does not change linear search's answer, so the answer is linear
//! search's.
//!
//! Sample positions anywhere in the closed pixel `[x, x + 1] x [y, y + 1]` (supersampling,
//! jitter, the adaptive corners) are covered, since spans are computed for the whole
//! pixel. **Thin-lens cameras** (`aperture > 0`) and bounded number formats (fixed point)
//! fall back to ray casting ([`IdBuffer::is_active`] says which): their rays do not all
//! start at the eye, or their arithmetic saturates.

use super::camera::CameraRays;
use super::object::Object;
use crate::accel::{RayBox, padded};
use crate::error::SceneError;
use crate::geom::Aabb;
#[cfg(any(feature = "shape-triangle", feature = "shape-polygon"))]
use crate::shapes::Shape;
use crate::{Ray, Real, Vec3};

/// How camera rays find their first hit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FirstHit {
    /// Every camera ray tests every object (or the world's acceleration structure).
    #[default]
    RayCast,
    /// Camera rays test the candidates of a per-row ID buffer ([`IdBuffer`]).
    IdBuffer,
}

impl FirstHit {
    /// Both choices, ray casting first.
    pub const ALL: [Self; 2] = [Self::RayCast, Self::IdBuffer];

    /// The name the command line uses: `ray-cast` or `id-buffer`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::RayCast => "ray-cast",
            Self::IdBuffer => "id-buffer",
        }
    }

    /// The choice a name spells (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// No candidate at a pixel.
const NONE: u32 = u32::MAX;

/// Where on the screen an object can be seen, in continuous pixel coordinates (pixel
/// `(x, y)` is `[x, x + 1] x [y, y + 1]`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Cover {
    /// Nowhere: behind the eye.
    Nowhere,
    /// Within `u0..=u1`, `v0..=v1` (infinite for the whole screen).
    Rect { u0: f64, u1: f64, v0: f64, v1: f64 },
}

const EVERYWHERE: Cover = Cover::Rect {
    u0: f64::NEG_INFINITY,
    u1: f64::INFINITY,
    v0: f64::NEG_INFINITY,
    v1: f64::INFINITY,
};

/// One object's screen footprint and depth bounds for one frame (see the module notes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint<R> {
    /// The padded world box; `None` for unbounded objects.
    bounds: Option<Aabb<R>>,
    cover: Cover,
    /// For triangles and polygons in front of the eye: the widening, in pixels, of their
    /// exact coverage along `u` and `v`.
    exact: Option<(f64, f64)>,
    /// The farthest distance from the eye to the padded box (infinite when unbounded).
    far: f64,
}

impl<R> Footprint<R> {
    /// A placeholder to fill caller arrays with.
    pub const EMPTY: Self = Self {
        bounds: None,
        cover: Cover::Nowhere,
        exact: None,
        far: f64::INFINITY,
    };
}

/// One object of a row's list: its index and the pixels its footprint covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowEntry {
    object: u32,
    x0: u32,
    x1: u32,
}

impl RowEntry {
    /// A placeholder to fill caller arrays with.
    pub const EMPTY: Self = Self {
        object: 0,
        x0: 1,
        x1: 0,
    };
}

/// The camera as a projection: world point to continuous pixel coordinates, in `f64`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Projector {
    eye: Vec3<f64>,
    forward: Vec3<f64>,
    right: Vec3<f64>,
    up: Vec3<f64>,
    /// Pixels per unit of the image plane at distance 1.
    scale: f64,
    cu: f64,
    cv: f64,
    /// The format's rounding unit at 1.
    unit: f64,
}

impl Projector {
    /// `None` for a thin lens (its rays do not start at the eye).
    fn new<R: Real>(camera: &CameraRays<R>) -> Option<Self> {
        match camera {
            CameraRays::Minray(c) => {
                let (hw, hh, focal) = c.projection();
                Some(Self {
                    eye: Vec3::ZERO,
                    forward: Vec3::new(0.0, 1.0, 0.0),
                    right: Vec3::new(1.0, 0.0, 0.0),
                    up: Vec3::new(0.0, 0.0, 1.0),
                    scale: focal.to_f64(),
                    cu: f64::from(hw) + 0.5,
                    cv: f64::from(hh) + 0.5,
                    unit: R::ONE.ulp().to_f64(),
                })
            }
            CameraRays::LookAt {
                eye,
                forward,
                right,
                up,
                pixel,
                half_width,
                half_height,
                aperture,
                ..
            } => (*aperture == R::ZERO).then(|| Self {
                eye: eye.to_f64(),
                forward: forward.to_f64(),
                right: right.to_f64(),
                up: up.to_f64(),
                scale: 1.0 / pixel.to_f64(),
                cu: half_width.to_f64(),
                cv: half_height.to_f64(),
                unit: R::ONE.ulp().to_f64(),
            }),
        }
    }

    /// Depth along the view and the image-plane coordinates `(x/z, y/z)`.
    fn depth_and_plane(&self, p: Vec3<f64>) -> (f64, f64, f64) {
        let v = p - self.eye;
        let z = v.dot(self.forward);
        (z, v.dot(self.right) / z, v.dot(self.up) / z)
    }

    /// Continuous pixel coordinates of image-plane coordinates.
    fn pixel(&self, px: f64, py: f64) -> (f64, f64) {
        (self.cu + self.scale * px, self.cv - self.scale * py)
    }

    /// The widening, in pixels, for rounding at image-plane coordinates up to `p`.
    fn rounding_margin(&self, p: f64) -> f64 {
        1.0 + 16.0 * self.unit * self.scale * (1.0 + p) * (1.0 + p)
    }
}

/// A frame's footprints, ready to build rows from.
#[derive(Debug)]
pub struct IdBuffer<'f, 'w, R> {
    objects: &'w [Object<'w, R>],
    footprints: &'f [Footprint<R>],
    projector: Option<Projector>,
    width: u32,
}

impl<'f, 'w, R: Real> IdBuffer<'f, 'w, R> {
    /// Computes every object's footprint into `footprints` (at least one per object).
    pub(crate) fn new(
        objects: &'w [Object<'w, R>],
        camera: &CameraRays<R>,
        width: u32,
        footprints: &'f mut [Footprint<R>],
    ) -> Result<Self, SceneError> {
        let len = footprints.len();
        let footprints =
            footprints
                .get_mut(..objects.len())
                .ok_or(SceneError::RowBufferTooShort {
                    width: objects.len() as u32,
                    len,
                })?;
        let floats = !R::MAX_DISTANCE.is_finite();
        let projector = Projector::new(camera).filter(|_| floats);
        if let Some(p) = &projector {
            let boxes = objects.iter().map(Object::bounds);
            let scene = boxes
                .clone()
                .flatten()
                .fold(None, |acc: Option<Aabb<R>>, b| {
                    Some(acc.map_or(b, |a| a.union(&b)))
                });
            for (fp, o) in footprints.iter_mut().zip(objects) {
                *fp = footprint(o, scene.as_ref(), p);
            }
        }
        Ok(Self {
            objects,
            footprints,
            projector,
            width,
        })
    }

    /// Whether camera rays use the buffer; `false` for thin-lens cameras and bounded
    /// number formats, which ray-cast.
    pub fn is_active(&self) -> bool {
        self.projector.is_some()
    }

    /// The candidates of row `y`: `entries` needs one entry per object, `best` one per
    /// pixel of the row.
    pub fn row<'m>(
        &'m self,
        y: u32,
        entries: &'m mut [RowEntry],
        best: &'m mut [u32],
    ) -> Result<IdRow<'m, R>, SceneError> {
        let (el, bl) = (entries.len(), best.len());
        let entries =
            entries
                .get_mut(..self.objects.len())
                .ok_or(SceneError::RowBufferTooShort {
                    width: self.objects.len() as u32,
                    len: el,
                })?;
        let best = best
            .get_mut(..self.width as usize)
            .ok_or(SceneError::RowBufferTooShort {
                width: self.width,
                len: bl,
            })?;
        let mut n = 0;
        if let Some(p) = &self.projector {
            best.fill(NONE);
            let (band0, band1) = (f64::from(y), f64::from(y) + 1.0);
            for (i, (o, fp)) in self.objects.iter().zip(self.footprints).enumerate() {
                let Cover::Rect { u0, u1, v0, v1 } = fp.cover else {
                    continue;
                };
                if v1 < band0 || v0 > band1 {
                    continue;
                }
                let (mut a, mut b) = (u0, u1);
                if let Some((mx, my)) = fp.exact {
                    let Some((pa, pb)) = polygon_band(o, p, band0 - my, band1 + my) else {
                        continue;
                    };
                    a = a.max(pa - mx);
                    b = b.min(pb + mx);
                }
                // Pixel x is [x, x + 1]: it meets [a, b] when a - 1 <= x <= b.
                let lo = libm::ceil(a - 1.0).max(0.0);
                let hi = libm::floor(b).min(f64::from(self.width) - 1.0);
                if !(lo <= hi) {
                    continue;
                }
                let (x0, x1) = (lo as u32, hi as u32);
                let k = n as u32;
                entries[n] = RowEntry {
                    object: i as u32,
                    x0,
                    x1,
                };
                n += 1;
                for slot in &mut best[x0 as usize..=x1 as usize] {
                    let nearer = *slot == NONE || {
                        let other = entries[*slot as usize].object as usize;
                        fp.far < self.footprints[other].far
                    };
                    if nearer {
                        *slot = k;
                    }
                }
            }
        }
        Ok(IdRow {
            y,
            footprints: self.footprints,
            entries: &entries[..n],
            best,
            active: self.projector.is_some(),
        })
    }
}

/// One row's candidates (see [`IdBuffer::row`]).
#[derive(Debug)]
pub struct IdRow<'m, R> {
    y: u32,
    footprints: &'m [Footprint<R>],
    entries: &'m [RowEntry],
    best: &'m [u32],
    active: bool,
}

impl<R: Real> IdRow<'_, R> {
    /// The row.
    pub fn y(&self) -> u32 {
        self.y
    }

    /// Whether camera rays use this row's candidates (else they ray-cast).
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// The object tested first at pixel `x`, if any covers it.
    pub fn candidate(&self, x: u32) -> Option<usize> {
        let k = *self.best.get(x as usize)?;
        Some(self.entries.get(k as usize)?.object as usize)
    }

    /// How many objects the row lists.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the row lists no object.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The nearest hit along `ray`, a camera ray through pixel `x` of this row, with
    /// `0 < t < far`: [`crate::accel::nearest`]'s answer over all objects. `test(i, t_max)`
    /// is as there. Only for an active row.
    pub(crate) fn nearest<H>(
        &self,
        x: u32,
        ray: &Ray<R>,
        far: R,
        mut test: impl FnMut(usize, R) -> Option<(R, H)>,
    ) -> Option<(usize, R, H)> {
        let mut best: Option<(usize, R, H)> = None;
        let mut best_t = far;
        let first = self.best.get(x as usize).copied().unwrap_or(NONE);
        if let Some(e) = self.entries.get(first as usize) {
            let i = e.object as usize;
            if let Some((t, h)) = test(i, far) {
                best_t = t;
                best = Some((i, t, h));
            }
        }
        let boxed = RayBox::new(ray);
        for (k, e) in self.entries.iter().enumerate() {
            if k as u32 == first || x < e.x0 || x > e.x1 {
                continue;
            }
            let i = e.object as usize;
            if let Some(b) = self.footprints.get(i).and_then(|f| f.bounds.as_ref())
                && boxed.interval(b, R::ZERO, best_t).is_none()
            {
                continue;
            }
            let best_i = best.as_ref().map_or(usize::MAX, |b| b.0);
            // A lower index than the best wins a tie, so it is tested without the bound.
            let limit = if i < best_i { far } else { best_t };
            if let Some((t, h)) = test(i, limit)
                && (t < best_t || (t == best_t && i < best_i))
            {
                best_t = t;
                best = Some((i, t, h));
            }
        }
        best
    }
}

/// The footprint of `object` (see the module notes).
fn footprint<R: Real>(
    object: &Object<'_, R>,
    scene: Option<&Aabb<R>>,
    p: &Projector,
) -> Footprint<R> {
    let (Some(b), Some(scene)) = (object.bounds(), scene) else {
        return Footprint {
            bounds: None,
            cover: EVERYWHERE,
            exact: None,
            far: f64::INFINITY,
        };
    };
    let pb = padded(b, scene);
    let corners = pb.to_f64().corners();
    let mut far: f64 = 0.0;
    let (mut zmin, mut zmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in corners {
        let (z, _, _) = p.depth_and_plane(c);
        zmin = zmin.min(z);
        zmax = zmax.max(z);
        let d = c - p.eye;
        far = far.max(libm::sqrt(d.dot(d)));
    }
    let mut fp = Footprint {
        bounds: Some(pb),
        cover: EVERYWHERE,
        exact: None,
        far,
    };
    if !(zmax >= 0.0) {
        fp.cover = Cover::Nowhere;
        return fp;
    }
    if zmin > 0.0 {
        let (mut u0, mut u1, mut v0, mut v1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut pmax: f64 = 0.0;
        for c in corners {
            let (_, px, py) = p.depth_and_plane(c);
            pmax = pmax.max(px.abs()).max(py.abs());
            let (u, v) = p.pixel(px, py);
            (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
        }
        let m = p.rounding_margin(pmax);
        if (u0 - m).is_finite() && (u1 + m).is_finite() && (v0 - m).is_finite() {
            fp.cover = Cover::Rect {
                u0: u0 - m,
                u1: u1 + m,
                v0: v0 - m,
                v1: v1 + m,
            };
        }
    }
    // Triangles and polygons: their exact coverage, if every vertex is well in front.
    let pad = (pb.max - b.max).to_f64();
    let rho = 2.0 * libm::sqrt(3.0) * pad.x.max(pad.y).max(pad.z);
    let mut vzmin = f64::INFINITY;
    let (mut qx, mut qy) = (0.0_f64, 0.0_f64);
    let mut any = false;
    each_vertex(object, |v| {
        any = true;
        let (z, px, py) = p.depth_and_plane(v);
        vzmin = vzmin.min(z);
        qx = qx.max(px.abs());
        qy = qy.max(py.abs());
    });
    if any && vzmin > 2.0 * rho && rho.is_finite() && qx.is_finite() && qy.is_finite() {
        let m = p.rounding_margin(qx.max(qy));
        let mx = p.scale * rho * libm::sqrt(1.0 + qx * qx) / (vzmin - rho) + m;
        let my = p.scale * rho * libm::sqrt(1.0 + qy * qy) / (vzmin - rho) + m;
        if mx.is_finite() && my.is_finite() {
            fp.exact = Some((mx, my));
        }
    }
    fp
}

/// Calls `f` with every world vertex of a triangle or polygon (nothing for other shapes).
#[cfg_attr(
    not(any(feature = "shape-triangle", feature = "shape-polygon")),
    allow(unused_mut, unused_variables)
)]
fn each_vertex<R: Real>(object: &Object<'_, R>, mut f: impl FnMut(Vec3<f64>)) {
    let place = |v: Vec3<R>| match &object.transform {
        None => v.to_f64(),
        Some(t) => t.to_world().apply_point(v).to_f64(),
    };
    match &object.shape {
        #[cfg(feature = "shape-triangle")]
        Shape::Triangle(t) => t.vertices.iter().for_each(|&v| f(place(v))),
        #[cfg(feature = "shape-polygon")]
        Shape::Polygon(poly) => poly.vertices.iter().for_each(|&v| f(place(v))),
        _ => {}
    }
}

/// The range of `u` of a triangle's or polygon's projection within the band
/// `lo <= v <= hi`; `None` if it misses the band. Its extremes are at vertices inside the
/// band or where edges cross the band's lines, for any polygon, convex or not.
fn polygon_band<R: Real>(
    object: &Object<'_, R>,
    p: &Projector,
    lo: f64,
    hi: f64,
) -> Option<(f64, f64)> {
    let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut first: Option<(f64, f64)> = None;
    let mut prev: Option<(f64, f64)> = None;
    let mut take = |u: f64| {
        a = a.min(u);
        b = b.max(u);
    };
    let edge = |(ua, va): (f64, f64), (ub, vb): (f64, f64), take: &mut dyn FnMut(f64)| {
        if (lo..=hi).contains(&va) {
            take(ua);
        }
        for line in [lo, hi] {
            if (va - line) * (vb - line) < 0.0 {
                take(ua + (line - va) / (vb - va) * (ub - ua));
            }
        }
    };
    each_vertex(object, |v| {
        let (_, px, py) = p.depth_and_plane(v);
        let q = p.pixel(px, py);
        if let Some(pr) = prev {
            edge(pr, q, &mut take);
        } else {
            first = Some(q);
        }
        prev = Some(q);
    });
    if let (Some(last), Some(f)) = (prev, first) {
        edge(last, f, &mut take);
    }
    (a <= b).then_some((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Transform;
    use crate::shapes::{
        AaBox, Cone, Cylinder, Extent, FillRule, Plane, Polygon, Sphere, Triangle,
    };
    use crate::whitted::camera::{Camera, LookAt};
    use crate::whitted::tracer::Tracer;
    use crate::whitted::{Material, World};

    /// A small deterministic generator (xorshift64*).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
        fn point(&mut self, s: f64) -> Vec3<f64> {
            Vec3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
        }
    }

    fn v<R: Real>(p: Vec3<f64>) -> Vec3<R> {
        Vec3::from_f64(p)
    }

    /// A random rotation-scale-shear-translation, invertible.
    fn transform<R: Real>(rng: &mut Rng) -> Transform<R> {
        loop {
            let mut m = [[0.0; 4]; 3];
            for (i, row) in m.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    *e = if j == 3 {
                        rng.range(-3.0, 3.0)
                    } else if i == j {
                        rng.range(0.4, 1.6)
                    } else {
                        rng.range(-0.6, 0.6)
                    };
                }
            }
            if let Ok(t) = Transform::<f64>::try_from_rows(m) {
                return Transform::from_f64(&t);
            }
        }
    }

    const POLY: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [1.5, 0.2, 0.0],
        [0.6, 0.7, 0.0],
        [1.2, 1.6, 0.0],
        [-0.3, 1.1, 0.0],
    ];

    fn shape<'a, R: Real>(k: u32, rng: &mut Rng, poly: &'a [Vec3<R>]) -> Shape<'a, R> {
        let c = rng.point(3.0);
        match k % 9 {
            0 => Shape::Sphere(Sphere::new(v(c), R::from_f64(rng.range(0.2, 1.5)))),
            1 => Shape::Plane(Plane::new(v(c), v(rng.point(1.0)))),
            2 => Shape::Cylinder(Cylinder::new(
                R::from_f64(rng.range(0.2, 1.0)),
                Extent::Capped {
                    z_min: R::from_f64(-1.0),
                    z_max: R::from_f64(rng.range(0.0, 2.0)),
                },
            )),
            3 => Shape::Cone(Cone::new(Extent::Capped {
                z_min: R::from_f64(rng.range(-1.0, 0.5)),
                z_max: R::from_f64(rng.range(0.6, 1.5)),
            })),
            4 => Shape::AaBox(AaBox::new(v(c), v(c + Vec3::new(0.8, 0.5, 1.1)))),
            5 | 6 => Shape::Triangle(Triangle::new(
                [v(c), v(c + rng.point(1.5)), v(c + rng.point(1.5))],
                None,
            )),
            7 => Shape::Polygon(Polygon::new(poly, FillRule::EvenOdd)),
            _ => Shape::Cylinder(Cylinder::new(
                R::from_f64(rng.range(0.1, 0.5)),
                Extent::Infinite,
            )),
        }
    }

    /// Every camera ray at many sample positions of every pixel finds, through the row's
    /// candidates, exactly linear search's object and `t`.
    fn same_first_hits<R: Real>(seed: u64) -> (u64, u64) {
        let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let poly: [Vec3<R>; 5] = POLY.map(|p| v(Vec3::new(p[0], p[1], p[2])));
        let n = 6 + (seed % 10) as usize;
        let mut objects = [Object::new(Shape::Sphere(Sphere::new(Vec3::ZERO, R::ONE)), 0); 16];
        for (k, o) in objects.iter_mut().take(n).enumerate() {
            let s = shape((k as u32).wrapping_add(seed as u32), &mut rng, &poly);
            *o = if rng.next() < 0.5 || matches!(s, Shape::Cone(_) | Shape::Polygon(_)) {
                Object::transformed(s, transform(&mut rng), 0)
            } else {
                Object::new(s, 0)
            };
        }
        let objects = &objects[..n];
        let materials = [Material::matte(v(Vec3::new(0.5, 0.5, 0.5)))];
        let camera = if seed.is_multiple_of(5) {
            Camera::Minray {
                aov_degrees: rng.range(30.0, 100.0),
            }
        } else {
            let eye = rng.point(2.0) * 3.0;
            Camera::LookAt(LookAt::pinhole(
                v(eye),
                v(rng.point(1.0)),
                v(Vec3::new(0.0, 0.0, 1.0)),
                rng.range(20.0, 110.0),
            ))
        };
        let world = World::new(objects, &materials, &[], camera, Vec3::ZERO, Vec3::ZERO);
        world.validate().unwrap();
        let (w, h) = (24 + (seed % 7) as u32, 16 + (seed % 5) as u32);
        let rays = CameraRays::new(&world.camera, w, h).unwrap();
        let tracer = Tracer::new(&world);
        let mut fps = [Footprint::EMPTY; 16];
        let mut entries = [RowEntry::EMPTY; 16];
        let mut best = [0_u32; 64];
        let frame = IdBuffer::new(objects, &rays, w, &mut fps).unwrap();
        assert!(frame.is_active());
        let (mut cast, mut saved) = (0_u64, 0_u64);
        for y in 0..h {
            let row = frame.row(y, &mut entries, &mut best).unwrap();
            for x in 0..w {
                let mut samples = [
                    (0.5, 0.5),
                    (0.0, 0.0),
                    (1.0, 1.0),
                    (0.0, 1.0),
                    (1.0, 0.0),
                    (0.0, 0.0),
                ];
                samples[5] = (rng.next(), rng.next());
                for (sx, sy) in samples {
                    let ray = rays.ray(x, y, R::from_f64(sx), R::from_f64(sy), R::ZERO, R::ZERO);
                    let mut a = 0_u64;
                    let mut b = 0_u64;
                    let want = tracer.nearest_counted(&ray, &mut a);
                    let got = tracer.nearest_in_row(&row, x, &ray, &mut b);
                    let key = |f: Option<(&Object<'_, R>, crate::shapes::SurfaceHit<R>)>| {
                        f.map(|(o, hit)| (o as *const _ as usize, hit.t.to_f64().to_bits()))
                    };
                    assert_eq!(
                        key(want),
                        key(got),
                        "seed {seed}, {} pixel ({x}, {y}) at ({sx}, {sy})",
                        R::NAME
                    );
                    cast += a;
                    saved += a - b.min(a);
                }
            }
        }
        (cast, saved)
    }

    #[test]
    fn random_scenes_find_linear_searchs_hits_f64() {
        let (mut cast, mut saved) = (0, 0);
        for seed in 0..60 {
            let (c, s) = same_first_hits::<f64>(seed);
            cast += c;
            saved += s;
        }
        // The buffer must save most tests, or it is not doing its job.
        assert!(saved * 3 > cast, "saved {saved} of {cast}");
    }

    #[test]
    fn random_scenes_find_linear_searchs_hits_f32() {
        for seed in 0..60 {
            same_first_hits::<f32>(seed);
        }
    }

    #[test]
    fn a_thin_lens_falls_back_to_ray_casting() {
        let objects = [Object::new(Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0)), 0)];
        let mut c = LookAt::pinhole(
            Vec3::new(0.0, -5.0, 0.0),
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, 1.0),
            40.0,
        );
        c.aperture = 0.1;
        let rays = CameraRays::new(&Camera::LookAt(c), 8, 8).unwrap();
        let mut fps = [Footprint::EMPTY; 1];
        let frame = IdBuffer::new(&objects, &rays, 8, &mut fps).unwrap();
        assert!(!frame.is_active());
        let (mut e, mut b) = ([RowEntry::EMPTY; 1], [0; 8]);
        assert!(!frame.row(0, &mut e, &mut b).unwrap().is_active());
    }

    #[test]
    fn short_buffers_are_errors() {
        let objects = [Object::new(Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0)), 0); 2];
        let c = LookAt::pinhole(
            Vec3::new(0.0, -5.0, 0.0),
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, 1.0),
            40.0,
        );
        let rays = CameraRays::new(&Camera::LookAt(c), 8, 8).unwrap();
        assert!(IdBuffer::new(&objects, &rays, 8, &mut [Footprint::EMPTY; 1]).is_err());
        let mut fps = [Footprint::EMPTY; 2];
        let frame = IdBuffer::new(&objects, &rays, 8, &mut fps).unwrap();
        assert!(
            frame
                .row(0, &mut [RowEntry::EMPTY; 1], &mut [0; 8])
                .is_err()
        );
        assert!(
            frame
                .row(0, &mut [RowEntry::EMPTY; 2], &mut [0; 7])
                .is_err()
        );
        let (mut e, mut b) = ([RowEntry::EMPTY; 2], [0; 8]);
        let row = frame.row(4, &mut e, &mut b).unwrap();
        // Both spheres cover the centre; the first (equal far bound) is the candidate.
        assert_eq!(row.candidate(4), Some(0));
        assert_eq!(row.len(), 2);
    }
}
