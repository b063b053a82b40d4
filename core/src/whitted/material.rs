//! The lecture's material: Phong illumination plus mirror and glass, per object.

use crate::{Real, Vec3};

/// What the lecture's illumination model needs of a surface:
/// `I = k_A + sum over lights [k_D (N.L) + k_S (R.E)^n]`, then reflection and refraction.
///
/// `colour` tints the ambient and diffuse terms (the specular highlight has the light's
/// colour); the reflected ray is weighted by `reflection`, the refracted one by
/// `transmission`.
///
/// ```
/// use cardray::{whitted, Vec3};
/// static CHALK: whitted::Material<f32> = whitted::Material::matte(Vec3::new(0.9, 0.9, 0.85));
/// static GLASS: whitted::Material<f32> = whitted::Material::glass(1.5);
/// assert_eq!(CHALK.transmission, 0.0);
/// assert_eq!(GLASS.refractive_index, 1.5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material<R> {
    /// The surface colour (RGB, 0..1).
    pub colour: Vec3<R>,
    /// `k_A`: how much of the scene's ambient light the surface returns.
    pub ambient: R,
    /// `k_D`: the diffuse (Lambert) weight.
    pub diffuse: R,
    /// `k_S`: the specular (Phong highlight) weight.
    pub specular: R,
    /// `n`: the highlight's exponent (sharper when larger).
    pub shininess: u32,
    /// Weight of the mirror-reflected ray.
    pub reflection: R,
    /// Weight of the refracted ray.
    pub transmission: R,
    /// Index of refraction of the inside (the outside is air, 1).
    pub refractive_index: R,
}

impl<R: Real> Material<R> {
    /// A diffuse surface with a little ambient and no highlight.
    pub const fn matte(colour: Vec3<R>) -> Self {
        Self {
            colour,
            ambient: R::ONE,
            diffuse: R::ONE,
            specular: R::ZERO,
            shininess: 1,
            reflection: R::ZERO,
            transmission: R::ZERO,
            refractive_index: R::ONE,
        }
    }

    /// A perfect mirror.
    pub const fn mirror() -> Self {
        Self {
            colour: Vec3::new(R::ONE, R::ONE, R::ONE),
            ambient: R::ZERO,
            diffuse: R::ZERO,
            specular: R::ZERO,
            shininess: 1,
            reflection: R::ONE,
            transmission: R::ZERO,
            refractive_index: R::ONE,
        }
    }

    /// Clear glass of the given index of refraction.
    pub const fn glass(refractive_index: R) -> Self {
        Self {
            reflection: R::ZERO,
            transmission: R::ONE,
            refractive_index,
            ..Self::mirror()
        }
    }

    /// Checks the numbers; the reason names what is wrong.
    pub fn validate(&self) -> Result<(), &'static str> {
        let numbers = [
            self.ambient,
            self.diffuse,
            self.specular,
            self.reflection,
            self.transmission,
            self.refractive_index,
        ];
        if !self.colour.is_finite() || numbers.iter().any(|v| !v.is_finite()) {
            return Err("a material number is NaN or infinite");
        }
        if numbers[..5].iter().any(|&v| v < R::ZERO) {
            return Err(
                "material weights (ambient, diffuse, specular, reflection, transmission) must not be negative",
            );
        }
        if self.transmission > R::ZERO && self.refractive_index <= R::ZERO {
            return Err("a transparent material needs a positive index of refraction");
        }
        Ok(())
    }
}
