//! A minray scene: spheres in a borrowed array, an ambient colour and an angle of view.

use super::sphere::Sphere;
use crate::error::SceneError;
use crate::{Real, Vec3};

/// A minray scene. It borrows its spheres, so a scene can live in flash:
///
/// ```
/// use cardray::{minray, Vec3};
/// static SPHERES: [minray::Sphere<f32>; 2] = [
///     minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
///     minray::Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
/// ];
/// static SCENE: minray::Scene<'static, f32> = minray::Scene::new(&SPHERES, Vec3::new(0.02, 0.02, 0.02), 25.0);
/// assert_eq!(SCENE.validate(), Ok(()));
/// ```
///
/// Any sphere whose emission (`kl`) is non-zero is also a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene<'a, R> {
    /// The spheres, in file order (minray tests them last to first; ties go to the later one).
    pub spheres: &'a [Sphere<R>],
    /// The ambient colour: what a ray that hits nothing sees, and the light every lit
    /// surface starts from.
    pub ambient: Vec3<R>,
    /// Horizontal angle of view in degrees (minray's `AOV`).
    pub aov_degrees: f64,
}

impl<'a, R> Scene<'a, R> {
    /// A scene from its parts; usable in `static` items.
    pub const fn new(spheres: &'a [Sphere<R>], ambient: Vec3<R>, aov_degrees: f64) -> Self {
        Self {
            spheres,
            ambient,
            aov_degrees,
        }
    }
}

impl<R: Real> Scene<'_, R> {
    /// Checks every number the renderer will use: finite values, non-negative radii and a
    /// positive index of refraction for transparent spheres. The angle of view is checked
    /// with the picture size when a [`super::Renderer`] is made.
    ///
    /// In a bounded format (fixed point) it first checks that the scene fits the format, as
    /// [`Scene::check_range`] does.
    pub fn validate(&self) -> Result<(), SceneError> {
        check_format_range::<R, R>(self.spheres)?;
        if !self.ambient.is_finite() {
            return Err(SceneError::NonFiniteAmbient);
        }
        self.spheres
            .iter()
            .enumerate()
            .try_for_each(|(i, s)| validate_sphere(i, s))?;
        check_light_sum(self)
    }
}

impl<R: Real> Scene<'_, R> {
    /// Whether this scene renders in the number format `T`: [`Scene::validate`], then `T`'s
    /// range. Call it on the `f64` scene before converting it, so an error names the true
    /// figures rather than saturated ones:
    ///
    /// ```
    /// use cardray::{minray, Q16_16, SceneError, Vec3};
    /// let far = [
    ///     minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
    ///     minray::Sphere::from_minray([300., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
    /// ];
    /// let scene = minray::Scene::new(&far, Vec3::new(0.02, 0.02, 0.02), 25.0);
    /// assert_eq!(scene.check_range::<f32>(), Ok(()));
    /// let error = scene.check_range::<Q16_16>().unwrap_err();
    /// assert!(matches!(error, SceneError::FormatRange { sphere: 1, too_small: false, .. }));
    /// assert!(error.to_string().contains("distances up to 181 fit Q16.16"));
    /// ```
    ///
    /// The products the renderer forms are squared distances from a ray's origin (the eye at
    /// the origin, or a point of a sphere that starts secondary rays) to a sphere's centre,
    /// so each of these, plus every radius, must be at most [`Real::MAX_DISTANCE`]; and a
    /// sphere that starts secondary rays needs a radius of at least [`Real::MIN_RADIUS`].
    /// (The listing's "sky" puts hit points 10000 away; they are the constant set's, not
    /// the scene's, and are not counted: see [`crate::Q16_16`].)
    pub fn check_range<T: Real>(&self) -> Result<(), SceneError> {
        self.validate()?;
        check_format_range::<T, R>(self.spheres)
    }
}

/// The light a surface can receive is `ambient + sum of e * colour` over the lights with
/// `e = kl * (N.L)`, `|N.L| <= 1`; twice the bound of that sum must be finite, so the sum
/// is always a finite number (the renderer relies on it: `0 * light` is then `+-0`).
fn check_light_sum<R: Real>(scene: &Scene<'_, R>) -> Result<(), SceneError> {
    let largest = |v: Vec3<R>| {
        let (x, y, z) = (v.x.abs(), v.y.abs(), v.z.abs());
        let xy = if x > y { x } else { y };
        if xy > z { xy } else { z }
    };
    let sum = scene.spheres.iter().fold(largest(scene.ambient), |sum, s| {
        sum + s.material.emission.abs() * largest(s.colour)
    });
    if (sum + sum).is_finite() {
        Ok(())
    } else {
        Err(SceneError::LightTooBright { format: R::NAME })
    }
}

/// Whether a sphere starts secondary rays (shadow, reflected or refracted) from its surface.
fn starts_rays<R: Real>(s: &Sphere<R>) -> bool {
    let m = &s.material;
    m.diffuse != R::ZERO || m.specular != R::ZERO || m.transmission != R::ZERO
}

/// The range check of format `T` on spheres held in format `R`.
fn check_format_range<T: Real, R: Real>(spheres: &[Sphere<R>]) -> Result<(), SceneError> {
    if !T::MAX_DISTANCE.is_finite() && !(T::MIN_RADIUS > 0.0) {
        return Ok(()); // an unbounded format (f64, f32)
    }
    let centre = |s: &Sphere<R>| {
        Vec3::new(
            s.centre.x.to_f64(),
            s.centre.y.to_f64(),
            s.centre.z.to_f64(),
        )
    };
    let distance = |a: Vec3<f64>, b: Vec3<f64>| {
        let d = a - b;
        libm::sqrt(d.dot(d))
    };
    for (index, s) in spheres.iter().enumerate() {
        let radius = s.radius.to_f64();
        if starts_rays(s) && !(radius >= T::MIN_RADIUS) {
            return Err(SceneError::FormatRange {
                format: T::NAME,
                sphere: index,
                limit: T::MIN_RADIUS,
                value: radius,
                too_small: true,
            });
        }
        // The eye (at the origin) and every point of a sphere that starts rays, to this
        // sphere's centre; and the radius itself (r^2).
        let c = centre(s);
        let mut span = distance(c, Vec3::ZERO);
        if radius > span {
            span = radius;
        }
        for origin in spheres.iter().filter(|o| starts_rays(*o)) {
            let d = distance(c, centre(origin)) + origin.radius.to_f64();
            if d > span {
                span = d;
            }
        }
        if !(span <= T::MAX_DISTANCE) {
            return Err(SceneError::FormatRange {
                format: T::NAME,
                sphere: index,
                limit: T::MAX_DISTANCE,
                value: span,
                too_small: false,
            });
        }
    }
    Ok(())
}

fn validate_sphere<R: Real>(index: usize, s: &Sphere<R>) -> Result<(), SceneError> {
    let m = &s.material;
    let numbers = s.to_minray();
    if let Some(field) = numbers.iter().position(|v| !v.is_finite()) {
        return Err(SceneError::NonFinite {
            sphere: index,
            field,
        });
    }
    if s.radius < R::ZERO {
        return Err(SceneError::NegativeRadius {
            sphere: index,
            radius: s.radius.to_f64(),
        });
    }
    // The hit test squares the radius: an overflow would make the sphere vanish unseen.
    if !(s.radius * s.radius).is_finite() {
        return Err(SceneError::RadiusTooLarge {
            format: R::NAME,
            sphere: index,
            radius: s.radius.to_f64(),
        });
    }
    if m.transmission != R::ZERO && m.refractive_index <= R::ZERO {
        return Err(SceneError::RefractiveIndex {
            sphere: index,
            ior: m.refractive_index.to_f64(),
        });
    }
    Ok(())
}

/// A fixed-capacity list of spheres for scenes built at run time without a heap (read from
/// a serial line, an SD card or a parsed file). The capacity `N` is part of the type, so the
/// memory it takes is visible: `N * size_of::<minray::Sphere<R>>()` bytes.
///
/// ```
/// use cardray::{minray, Vec3};
/// let mut spheres = minray::SphereBuffer::<f64, 2>::new();
/// spheres.push(minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]))?;
/// let scene = minray::Scene::new(spheres.as_slice(), Vec3::new(0.02, 0.02, 0.02), 25.0);
/// assert_eq!(scene.spheres.len(), 1);
/// # Ok::<(), cardray::SceneError>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct SphereBuffer<R, const N: usize> {
    spheres: heapless::Vec<Sphere<R>, N>,
}

impl<R, const N: usize> SphereBuffer<R, N> {
    /// An empty buffer.
    pub const fn new() -> Self {
        Self {
            spheres: heapless::Vec::new(),
        }
    }

    /// Appends a sphere, or reports that the buffer is full (the sphere is dropped).
    pub fn push(&mut self, sphere: Sphere<R>) -> Result<(), SceneError> {
        self.spheres
            .push(sphere)
            .map_err(|_| SceneError::TooManySpheres { capacity: N })
    }

    /// The spheres pushed so far.
    pub fn as_slice(&self) -> &[Sphere<R>] {
        &self.spheres
    }

    /// How many spheres are held.
    pub fn len(&self) -> usize {
        self.spheres.len()
    }

    /// Whether no sphere is held.
    pub fn is_empty(&self) -> bool {
        self.spheres.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::super::sphere::Material;
    use super::*;

    const GOOD: Sphere<f64> =
        Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]);

    #[test]
    fn static_scene_compiles_and_validates() {
        static SPHERES: [Sphere<f64>; 1] = [GOOD];
        static SCENE: Scene<'static, f64> = Scene::new(&SPHERES, Vec3::new(0.1, 0.1, 0.1), 25.0);
        assert_eq!(SCENE.validate(), Ok(()));
        assert_eq!(
            SCENE.spheres[0].material,
            Material::new(0.05, 0.2, 0.85, 0.0, 1.7)
        );
    }

    #[test]
    fn bad_numbers_are_named() {
        let mut s = GOOD;
        s.radius = -1.0;
        let spheres = [GOOD, s];
        let scene = Scene::new(&spheres, Vec3::ZERO, 25.0);
        assert_eq!(
            scene.validate(),
            Err(SceneError::NegativeRadius {
                sphere: 1,
                radius: -1.0
            })
        );
        s.radius = 1.0;
        s.material.specular = f64::NAN;
        let spheres = [s];
        assert_eq!(
            Scene::new(&spheres, Vec3::ZERO, 25.0).validate(),
            Err(SceneError::NonFinite {
                sphere: 0,
                field: 8
            })
        );
        s.material.specular = 0.0;
        s.material.refractive_index = 0.0;
        let spheres = [s];
        assert!(matches!(
            Scene::new(&spheres, Vec3::ZERO, 25.0).validate(),
            Err(SceneError::RefractiveIndex { sphere: 0, .. })
        ));
        let none: [Sphere<f64>; 0] = [];
        assert_eq!(
            Scene::new(&none, Vec3::new(f64::INFINITY, 0.0, 0.0), 25.0).validate(),
            Err(SceneError::NonFiniteAmbient)
        );
    }

    #[test]
    fn lights_whose_sum_overflows_the_format_are_refused() {
        // Each light alone is finite in f32, but the light a surface gathers from both is not.
        let mut lamp = GOOD;
        lamp.material.emission = 1e38;
        let spheres = [lamp, lamp];
        let f32s = [
            Sphere::<f32>::from_f64(&lamp),
            Sphere::<f32>::from_f64(&lamp),
        ];
        assert_eq!(Scene::new(&spheres, Vec3::ZERO, 25.0).validate(), Ok(()));
        let scene = Scene::new(&f32s, Vec3::ZERO, 25.0);
        assert_eq!(
            scene.validate(),
            Err(SceneError::LightTooBright { format: "f32" })
        );
    }

    #[test]
    fn buffer_reports_its_capacity() {
        let mut buffer = SphereBuffer::<f64, 1>::new();
        assert!(buffer.is_empty());
        assert_eq!(buffer.push(GOOD), Ok(()));
        assert_eq!(
            buffer.push(GOOD),
            Err(SceneError::TooManySpheres { capacity: 1 })
        );
        assert_eq!(buffer.len(), 1);
    }
}
