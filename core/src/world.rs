//! The lecture's scene: objects of every primitive, materials, lights and a camera.

use crate::error::SceneError;
use crate::light::Light;
use crate::look_at::Camera;
use crate::material::PhongMaterial;
use crate::object::Object;
use crate::sampling::Sampling;
use crate::shapes::{Extent, Shape};
use crate::{Real, Transform, Vec3};

/// A scene for the lecture's renderer. Like minray's [`crate::Scene`] it borrows its
/// arrays, so it can be `static`:
///
/// ```
/// use cardray::shapes::{Plane, Shape, Sphere};
/// use cardray::{Camera, Light, LookAt, Object, PhongMaterial, Vec3, World};
///
/// static MATERIALS: [PhongMaterial<f32>; 1] = [PhongMaterial::matte(Vec3::new(0.8, 0.8, 0.8))];
/// static OBJECTS: [Object<'static, f32>; 2] = [
///     Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 1.0), 1.0)), 0),
///     Object::new(Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))), 0),
/// ];
/// static LIGHTS: [Light<f32>; 1] = [Light::Point {
///     position: Vec3::new(3.0, -3.0, 6.0),
///     colour: Vec3::new(1.0, 1.0, 1.0),
/// }];
/// static WORLD: World<'static, f32> = World::new(
///     &OBJECTS,
///     &MATERIALS,
///     &LIGHTS,
///     Camera::LookAt(LookAt::pinhole(
///         Vec3::new(0.0, -6.0, 2.0),
///         Vec3::new(0.0, 0.0, 1.0),
///         Vec3::new(0.0, 0.0, 1.0),
///         40.0,
///     )),
///     Vec3::new(0.1, 0.1, 0.1),
///     Vec3::new(0.0, 0.0, 0.0),
/// );
/// assert_eq!(WORLD.validate(), Ok(()));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct World<'a, R> {
    /// Everything a ray can hit.
    pub objects: &'a [Object<'a, R>],
    /// The materials objects refer to by index.
    pub materials: &'a [PhongMaterial<R>],
    /// The lights.
    pub lights: &'a [Light<R>],
    /// The camera.
    pub camera: Camera<R>,
    /// The ambient light (each material returns `k_A` of it).
    pub ambient: Vec3<R>,
    /// What a ray that hits nothing sees.
    pub background: Vec3<R>,
}

impl<'a, R> World<'a, R> {
    /// A world from its parts; usable in `static` items.
    pub const fn new(
        objects: &'a [Object<'a, R>],
        materials: &'a [PhongMaterial<R>],
        lights: &'a [Light<R>],
        camera: Camera<R>,
        ambient: Vec3<R>,
        background: Vec3<R>,
    ) -> Self {
        Self {
            objects,
            materials,
            lights,
            camera,
            ambient,
            background,
        }
    }
}

impl<R: Real> World<'_, R> {
    /// Checks every object, material and light (the camera is checked with the picture
    /// size when a [`crate::WorldRenderer`] is made).
    pub fn validate(&self) -> Result<(), SceneError> {
        if !self.ambient.is_finite() {
            return Err(SceneError::NonFiniteAmbient);
        }
        if !self.background.is_finite() {
            return Err(SceneError::Invalid {
                what: "background",
                index: 0,
                reason: "the colour is NaN or infinite",
            });
        }
        for (index, m) in self.materials.iter().enumerate() {
            m.validate().map_err(|reason| SceneError::Invalid {
                what: "material",
                index,
                reason,
            })?;
        }
        for (index, l) in self.lights.iter().enumerate() {
            l.validate().map_err(|reason| SceneError::Invalid {
                what: "light",
                index,
                reason,
            })?;
        }
        for (index, o) in self.objects.iter().enumerate() {
            o.shape.validate().map_err(|reason| SceneError::Invalid {
                what: "object",
                index,
                reason,
            })?;
            if !o.transform.as_ref().is_none_or(carries_rays) {
                return Err(SceneError::Invalid {
                    what: "object",
                    index,
                    reason: "its transform shrinks it too far for this number format: \
                             local-space rays would overflow (inverse entries above 2^47 \
                             in f32, 2^495 in f64; a scale below about 1e-14 in f32)",
                });
            }
            if o.material >= self.materials.len() {
                return Err(SceneError::NoSuchMaterial {
                    object: index,
                    material: o.material,
                    count: self.materials.len(),
                });
            }
        }
        self.check_format_range()
    }

    /// For a bounded format (fixed point): every distance the renderer squares, from a ray
    /// origin (the eye, a point of an object) or a light to an object, must be at most
    /// [`Real::MAX_DISTANCE`], and spheres at least [`Real::MIN_RADIUS`] in radius. Objects
    /// are bounded by spheres (centre and radius, carried through their transforms);
    /// infinite shapes count by their anchor point, so rays that travel far along a plane
    /// can still leave the format's range (they then see saturated, not wrong, values).
    fn check_format_range(&self) -> Result<(), SceneError> {
        if !R::MAX_DISTANCE.is_finite() && !(R::MIN_RADIUS > 0.0) {
            return Ok(()); // f64, f32
        }
        let f = |v: Vec3<R>| Vec3::new(v.x.to_f64(), v.y.to_f64(), v.z.to_f64());
        let eye = match &self.camera {
            Camera::Minray { .. } => Vec3::ZERO,
            Camera::LookAt(c) => f(c.eye),
        };
        let bound = |o: &Object<'_, R>| bounding_sphere(o);
        for (index, object) in self.objects.iter().enumerate() {
            let (centre, radius) = bound(object);
            if let Shape::Sphere(s) = &object.shape {
                let r = s.radius.to_f64();
                if !(r >= R::MIN_RADIUS) {
                    return Err(SceneError::WorldRange {
                        format: R::NAME,
                        object: index,
                        limit: R::MIN_RADIUS,
                        value: r,
                        too_small: true,
                    });
                }
            }
            let mut span = distance(centre, eye) + radius;
            for other in self.objects {
                let (c, r) = bound(other);
                span = span.max(distance(centre, c) + radius + r);
            }
            for light in self.lights {
                if let Some(p) = light_position(light) {
                    span = span.max(distance(centre, f(p)) + radius);
                }
            }
            if !(span <= R::MAX_DISTANCE) {
                return Err(SceneError::WorldRange {
                    format: R::NAME,
                    object: index,
                    limit: R::MAX_DISTANCE,
                    value: span,
                    too_small: false,
                });
            }
        }
        Ok(())
    }
}

/// Whether local-space rays through `t` stay finite in a float format: every entry of the
/// inverse times 2^16 (a scene extent of 2^15, with room) must square to a finite number.
/// The same bound as [`Transform::try_from_rows`] applies in the format's own arithmetic, so
/// a transform computed in `f64` and converted to `f32` is held to `f32`'s limit. Fixed point
/// is bounded by its own range check instead (its numbers saturate rather than overflow).
fn carries_rays<R: Real>(t: &Transform<R>) -> bool {
    if R::MAX_DISTANCE.is_finite() {
        return true;
    }
    let room = R::from_f64(65536.0);
    t.to_local().rows.iter().all(|row| {
        [row.x, row.y, row.z].iter().all(|&v| {
            let k = v * room;
            (k * k).is_finite()
        })
    })
}

fn distance(a: Vec3<f64>, b: Vec3<f64>) -> f64 {
    let d = a - b;
    libm::sqrt(d.dot(d))
}

/// Where a light's samples come from (directional lights have no position).
fn light_position<R: Real>(light: &Light<R>) -> Option<Vec3<R>> {
    match *light {
        Light::Point { position, .. } => Some(position),
        Light::Directional { .. } => None,
        Light::Sphere { centre, .. } => Some(centre),
        Light::Rectangle { corner, .. } => Some(corner),
    }
}

/// A sphere (in world coordinates, f64) that holds the object's finite part.
fn bounding_sphere<R: Real>(object: &Object<'_, R>) -> (Vec3<f64>, f64) {
    let f = |v: Vec3<R>| Vec3::new(v.x.to_f64(), v.y.to_f64(), v.z.to_f64());
    // Unused when triangles and polygons are compiled out (core features).
    #[allow(unused_variables)]
    let of_points = |points: &[Vec3<R>]| {
        let n = points.len().max(1) as f64;
        let sum = points.iter().fold(Vec3::ZERO, |acc, &p| acc + f(p));
        let centre = sum * (1.0 / n);
        let radius = points
            .iter()
            .fold(0.0_f64, |m, &p| m.max(distance(f(p), centre)));
        (centre, radius)
    };
    #[allow(unused_variables)]
    let capped = |extent: &Extent<R>, radius_at: &dyn Fn(f64) -> f64| match *extent {
        Extent::Infinite => (Vec3::ZERO, 0.0),
        Extent::Capped { z_min, z_max } => {
            let (lo, hi) = (z_min.to_f64(), z_max.to_f64());
            let mid = 0.5 * (lo + hi);
            let half = 0.5 * (hi - lo).abs();
            let r = radius_at(lo).max(radius_at(hi));
            (Vec3::new(0.0, 0.0, mid), libm::sqrt(half * half + r * r))
        }
    };
    let (centre, radius) = match &object.shape {
        Shape::Sphere(s) => (f(s.centre), s.radius.to_f64()),
        Shape::Plane(p) => (f(p.point), 0.0),
        #[cfg(feature = "shape-cylinder")]
        Shape::Cylinder(c) => {
            let r = c.radius.to_f64();
            capped(&c.extent, &|_| r)
        }
        #[cfg(feature = "shape-cone")]
        Shape::Cone(c) => capped(&c.extent, &|z: f64| z.abs()),
        #[cfg(feature = "shape-box")]
        Shape::AaBox(b) => {
            let (lo, hi) = (f(b.min), f(b.max));
            ((lo + hi) * 0.5, distance(lo, hi) * 0.5)
        }
        #[cfg(feature = "shape-triangle")]
        Shape::Triangle(t) => of_points(&t.vertices),
        #[cfg(feature = "shape-polygon")]
        Shape::Polygon(p) => of_points(p.vertices),
        #[cfg(not(feature = "shape-polygon"))]
        Shape::_Borrowed(_, never) => match *never {},
    };
    match &object.transform {
        None => (centre, radius),
        Some(t) => {
            let to_world = t.to_world();
            let rows = to_world.rows.map(f);
            // The Frobenius norm bounds how much the matrix stretches any vector.
            let stretch = libm::sqrt(rows.iter().map(|r| r.dot(*r)).sum::<f64>());
            let c = Vec3::new(
                rows[0].dot(centre),
                rows[1].dot(centre),
                rows[2].dot(centre),
            ) + f(to_world.translation);
            (c, radius * stretch)
        }
    }
}

/// How to render a [`World`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldSettings {
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Recursion depth: 1 is camera rays only, each more one more bounce.
    pub depth: u32,
    /// Camera rays per pixel.
    pub sampling: Sampling,
    /// The random seed (jitter, lens and light samples).
    pub seed: u64,
}

impl WorldSettings {
    /// `width x height`, depth 5, one ray per pixel, seed 0.
    pub const fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            depth: 5,
            sampling: Sampling::Centre,
            seed: 0,
        }
    }
}
