//! A minray scene: spheres in a borrowed array, an ambient colour and an angle of view.

use crate::error::SceneError;
use crate::{Real, Sphere, Vec3};

/// A minray scene. It borrows its spheres, so a scene can live in flash:
///
/// ```
/// use cardray::{Scene, Sphere, Vec3};
/// static SPHERES: [Sphere<f32>; 2] = [
///     Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
///     Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
/// ];
/// static SCENE: Scene<'static, f32> = Scene::new(&SPHERES, Vec3::new(0.02, 0.02, 0.02), 25.0);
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
    /// with the picture size when a [`crate::Renderer`] is made.
    pub fn validate(&self) -> Result<(), SceneError> {
        if !self.ambient.is_finite() {
            return Err(SceneError::NonFiniteAmbient);
        }
        self.spheres
            .iter()
            .enumerate()
            .try_for_each(|(i, s)| validate_sphere(i, s))
    }
}

fn validate_sphere<R: Real>(index: usize, s: &Sphere<R>) -> Result<(), SceneError> {
    let m = &s.material;
    let numbers = [
        s.centre.x,
        s.centre.y,
        s.centre.z,
        s.colour.x,
        s.colour.y,
        s.colour.z,
        s.radius,
        m.diffuse,
        m.specular,
        m.transmission,
        m.emission,
        m.refractive_index,
    ];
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
/// memory it takes is visible: `N * size_of::<Sphere<R>>()` bytes.
///
/// ```
/// use cardray::{Scene, Sphere, SphereBuffer, Vec3};
/// let mut spheres = SphereBuffer::<f64, 2>::new();
/// spheres.push(Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]))?;
/// let scene = Scene::new(spheres.as_slice(), Vec3::new(0.02, 0.02, 0.02), 25.0);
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
    use super::*;
    use crate::Material;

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
