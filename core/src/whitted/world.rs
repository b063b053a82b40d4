//! The lecture's scene: objects of every primitive, materials, lights and a camera.

use super::camera::Camera;
use super::id_buffer::FirstHit;
use super::light::Light;
use super::material::Material;
use super::object::Object;
use super::sampling::Sampling;
use crate::accel::{Accel, BoundingVolume};
use crate::error::SceneError;
use crate::geom::Transform;
use crate::shapes::Shape;
use crate::{Real, Vec3};

/// A scene for the lecture's renderer. Like minray's [`crate::minray::Scene`] it borrows its
/// arrays, so it can be `static`:
///
/// ```
/// use cardray::shapes::{Plane, Shape, Sphere};
/// use cardray::{whitted, Vec3};
///
/// static MATERIALS: [whitted::Material<f32>; 1] = [whitted::Material::matte(Vec3::new(0.8, 0.8, 0.8))];
/// static OBJECTS: [whitted::Object<'static, f32>; 2] = [
///     whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 1.0), 1.0)), 0),
///     whitted::Object::new(Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))), 0),
/// ];
/// static LIGHTS: [whitted::Light<f32>; 1] = [whitted::Light::Point {
///     position: Vec3::new(3.0, -3.0, 6.0),
///     colour: Vec3::new(1.0, 1.0, 1.0),
/// }];
/// static WORLD: whitted::World<'static, f32> = whitted::World::new(
///     &OBJECTS,
///     &MATERIALS,
///     &LIGHTS,
///     whitted::Camera::LookAt(whitted::LookAt::pinhole(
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
    pub materials: &'a [Material<R>],
    /// The lights.
    pub lights: &'a [Light<R>],
    /// The camera.
    pub camera: Camera<R>,
    /// The ambient light (each material returns `k_A` of it).
    pub ambient: Vec3<R>,
    /// What a ray that hits nothing sees.
    pub background: Vec3<R>,
    /// The structure over `objects` ([`Accel::NONE`]: every ray tests every object).
    pub accel: Accel<'a, R>,
    /// A bounding volume per object (`None` for an unbounded one), tested before it;
    /// empty: none at all.
    pub bounding: &'a [Option<BoundingVolume<R>>],
}

impl<'a, R> World<'a, R> {
    /// A world from its parts; usable in `static` items.
    pub const fn new(
        objects: &'a [Object<'a, R>],
        materials: &'a [Material<R>],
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
            accel: Accel::NONE,
            bounding: &[],
        }
    }
}

impl<'a, R: Copy> World<'a, R> {
    /// The same world with a structure over its objects (built from their
    /// [`Object::bounds`]); the pictures are the same bytes, only sooner.
    pub const fn with_accel(self, accel: Accel<'a, R>) -> Self {
        Self { accel, ..self }
    }

    /// The same world with a bounding volume around each object (as many as objects),
    /// tested before the object: the pictures are the same bytes.
    pub const fn with_bounding(self, bounding: &'a [Option<BoundingVolume<R>>]) -> Self {
        Self { bounding, ..self }
    }
}

impl<R: Real> World<'_, R> {
    /// Checks every object, material and light (the camera is checked with the picture
    /// size when a [`super::Renderer`] is made).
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
            if let Shape::Sphere(s) = &o.shape
                && let Err(reason) = sphere_fits(s.centre, s.radius)
            {
                return Err(SceneError::Invalid {
                    what: "object",
                    index,
                    reason,
                });
            }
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
        if !self.bounding.is_empty() && self.bounding.len() != self.objects.len() {
            return Err(SceneError::Invalid {
                what: "bounding volumes",
                index: 0,
                reason: "there must be one per object, or none",
            });
        }
        for (index, b) in self.bounding.iter().enumerate() {
            let Some(b) = b else { continue };
            b.validate().map_err(|reason| SceneError::Invalid {
                what: "bounding volume",
                index,
                reason,
            })?;
        }
        self.accel
            .validate(self.objects.len())
            .map_err(|reason| SceneError::Invalid {
                what: "acceleration structure",
                index: 0,
                reason,
            })?;
        self.check_format_range()
    }

    /// For a bounded format (fixed point): every distance the renderer squares, from a ray
    /// origin (the eye, a point of an object) or a light to an object, must be at most
    /// [`Real::MAX_DISTANCE`], and spheres at least [`Real::MIN_RADIUS`] in radius. Objects
    /// are bounded by spheres ([`reach`]); unbounded shapes count by their anchor point, so
    /// rays that travel far along a plane can still leave the format's range (they then see
    /// saturated, not wrong, values).
    ///
    /// The error names the culprit: an object too far from the eye itself, else of a pair
    /// too far apart (two objects, or an object and a light) the one further from the eye. Pairs are checked only when the two
    /// furthest from the eye could be too far apart (by the triangle inequality), so the
    /// check is linear in the objects for every scene whose reach from the eye is below half
    /// the limit.
    fn check_format_range(&self) -> Result<(), SceneError> {
        if !R::MAX_DISTANCE.is_finite() && !(R::MIN_RADIUS > 0.0) {
            return Ok(()); // f64, f32
        }
        let limit = R::MAX_DISTANCE;
        let eye = match &self.camera {
            Camera::Minray { .. } => Vec3::ZERO,
            Camera::LookAt(c) => c.eye.to_f64(),
        };
        let too_far = |object, value| SceneError::WorldRange {
            format: R::NAME,
            object,
            limit,
            value,
            too_small: false,
        };
        const LIGHT_TOO_FAR: &str = "it lies further from an object than this fixed-point \
                                     format can square (cardray analyze names a format that \
                                     holds the scene)";
        // The two largest reaches from the eye, of objects and lights alike.
        let mut furthest = [0.0_f64; 2];
        let mut note = |reach: f64| {
            if reach > furthest[0] {
                furthest = [reach, furthest[0]];
            } else if reach > furthest[1] {
                furthest[1] = reach;
            }
        };
        for (index, object) in self.objects.iter().enumerate() {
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
            let (centre, radius) = reach(object);
            let from_eye = distance(centre, eye) + radius;
            if !(from_eye <= limit) {
                return Err(too_far(index, from_eye));
            }
            // A ray from one side of the object to the other.
            if !(radius + radius <= limit) {
                return Err(too_far(index, radius + radius));
            }
            note(from_eye);
        }
        // A light is only ever as far as the objects its shadow rays start from.
        for light in self.lights {
            if let Some(p) = light_position(light) {
                note(distance(p.to_f64(), eye));
            }
        }
        // |a - b| <= |a - eye| + |eye - b|, with room for rounding: no pair is too far apart.
        if furthest[0] + furthest[1] <= limit * (1.0 - 1e-9) {
            return Ok(());
        }
        for (i, a) in self.objects.iter().enumerate() {
            let (ca, ra) = reach(a);
            let a_from_eye = distance(ca, eye) + ra;
            for (j, b) in self.objects.iter().enumerate().skip(i + 1) {
                let (cb, rb) = reach(b);
                let span = distance(ca, cb) + ra + rb;
                if !(span <= limit) {
                    let b_from_eye = distance(cb, eye) + rb;
                    return Err(too_far(if b_from_eye > a_from_eye { j } else { i }, span));
                }
            }
            for (index, light) in self.lights.iter().enumerate() {
                let Some(p) = light_position(light) else {
                    continue;
                };
                let p = p.to_f64();
                let span = distance(ca, p) + ra;
                if !(span <= limit) {
                    return Err(if distance(p, eye) > a_from_eye {
                        SceneError::Invalid {
                            what: "light",
                            index,
                            reason: LIGHT_TOO_FAR,
                        }
                    } else {
                        too_far(i, span)
                    });
                }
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

/// Whether a sphere's hit test stays finite in its format: the test squares the radius and
/// the distance from a ray's origin to the centre, and an overflow makes every ray miss, so
/// a sphere of radius 1e308 (in `f64`; 2e19 in `f32`) would vanish without a word. The
/// centre is measured from its own coordinates' origin (the eye, in most scenes). Fixed
/// point saturates instead, and has its own range check.
fn sphere_fits<R: Real>(centre: Vec3<R>, radius: R) -> Result<(), &'static str> {
    if R::MAX_DISTANCE.is_finite() {
        return Ok(());
    }
    if !(radius * radius).is_finite() {
        return Err(
            "sphere radius is too large for this number format: its square \
                    overflows, so every ray would miss the sphere",
        );
    }
    if !centre.dot(centre).is_finite() {
        return Err(
            "sphere centre is too far out for this number format: the square of \
                    its distance from the origin overflows, so every ray would miss the \
                    sphere",
        );
    }
    Ok(())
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

/// A sphere (centre and radius, world coordinates, `f64`) holding the object: a sphere
/// shape's own, carried through the transform (the Frobenius norm bounds how much the
/// matrix stretches its radius), otherwise the sphere around the world box
/// ([`Object::bounds`]). An unbounded object counts by its anchor (a plane's point, the
/// local origin of an infinite cylinder or cone), carried to the world.
fn reach<R: Real>(object: &Object<'_, R>) -> (Vec3<f64>, f64) {
    let place = |p: Vec3<R>| match &object.transform {
        None => p.to_f64(),
        Some(t) => t.to_world().apply_point(p).to_f64(),
    };
    if let Shape::Sphere(s) = &object.shape {
        let stretch = object.transform.as_ref().map_or(1.0, |t| {
            let rows = t.to_world().rows.map(Vec3::to_f64);
            libm::sqrt(rows.iter().map(|r| r.dot(*r)).sum::<f64>())
        });
        return (place(s.centre), s.radius.to_f64() * stretch);
    }
    match object.bounds() {
        Some(b) => {
            let b = b.to_f64();
            ((b.min + b.max) * 0.5, distance(b.min, b.max) * 0.5)
        }
        None => match &object.shape {
            Shape::Plane(p) => (place(p.point), 0.0),
            _ => (place(Vec3::ZERO), 0.0),
        },
    }
}

fn distance(a: Vec3<f64>, b: Vec3<f64>) -> f64 {
    let d = a - b;
    libm::sqrt(d.dot(d))
}

/// How to render a [`World`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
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
    /// How camera rays find their first hit (the bytes are the same either way; the ID
    /// buffer needs the memory of [`super::Renderer::render_id_buffer`], so
    /// [`super::Renderer::render`] always casts).
    pub first_hit: FirstHit,
}

impl Settings {
    /// `width x height`, depth 5, one ray per pixel, seed 0.
    pub const fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            depth: 5,
            sampling: Sampling::Centre,
            seed: 0,
            first_hit: FirstHit::RayCast,
        }
    }

    /// The same settings with camera rays' first hits found by `first_hit`.
    pub const fn with_first_hit(self, first_hit: FirstHit) -> Self {
        Self { first_hit, ..self }
    }
}
