//! Local-to-world transforms: how an object placed in the world sees a ray.
//!
//! The lecture's recipe, for an object with local-to-world transform `T`:
//!
//! 1. carry the ray into local space by the inverse: `T^-1(E) + t T^-1_3x3(D)` (the same
//!    `t` on both sides, so the local direction is not unit length);
//! 2. hit-test the canonical shape there;
//! 3. take the hit point back by `T` (or evaluate the world ray at `t`);
//! 4. take the normal back by the inverse transpose `((T_3x3)^-1)^T` and normalise it.
//!
//! The inverse and the normal matrix are computed once, when the transform is made (a
//! `const fn` for `f64` and `f32`), never per ray. A singular matrix is an error.

use crate::{Ray, Real, Vec3};

/// A 3x3 matrix and a translation: `p -> M p + t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine<R> {
    /// The 3x3 part, by rows.
    pub rows: [Vec3<R>; 3],
    /// The translation.
    pub translation: Vec3<R>,
}

impl<R: Real> Affine<R> {
    /// `M v` (no translation: for directions and normals).
    #[inline]
    pub fn apply_linear(&self, v: Vec3<R>) -> Vec3<R> {
        let [a, b, c] = self.rows;
        Vec3::new(a.dot(v), b.dot(v), c.dot(v))
    }

    /// `M p + t`.
    #[inline]
    pub fn apply_point(&self, p: Vec3<R>) -> Vec3<R> {
        self.apply_linear(p) + self.translation
    }
}

/// Why a matrix cannot be an object's transform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransformError {
    /// A number is NaN or infinite.
    NonFinite,
    /// The 3x3 part has determinant zero, or is so close to singular that its inverse has
    /// an entry above 2^47 (`f32`) or 2^495 (`f64`), where local-space ray arithmetic would
    /// overflow (an object scaled below about 1e-14 in `f32`).
    Singular,
}

impl TransformError {
    /// What is wrong, in words.
    pub const fn reason(self) -> &'static str {
        match self {
            Self::NonFinite => "the transform has a NaN or infinite number",
            Self::Singular => "the transform is singular (it flattens space: a zero scale?)",
        }
    }
}

impl core::fmt::Display for TransformError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.reason())
    }
}

impl core::error::Error for TransformError {}

/// A local-to-world transform with its inverse and normal matrix.
///
/// ```
/// use cardray::{geom, Vec3};
/// // The lecture's example: a cylinder scaled by 5 in x and z and by 2 in y.
/// const SCALE: geom::Transform<f64> = match geom::Transform::<f64>::try_from_rows([
///     [5.0, 0.0, 0.0, 0.0],
///     [0.0, 2.0, 0.0, 0.0],
///     [0.0, 0.0, 5.0, 0.0],
/// ]) {
///     Ok(t) => t,
///     Err(_) => panic!("singular"),
/// };
/// assert_eq!(SCALE.to_local().apply_point(Vec3::new(5.0, 2.0, 5.0)), Vec3::new(1.0, 1.0, 1.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<R> {
    to_world: Affine<R>,
    to_local: Affine<R>,
    /// `((T_3x3)^-1)^T`, by rows.
    normal_rows: [Vec3<R>; 3],
}

impl<R: Real> Transform<R> {
    /// The local-to-world map `T`.
    pub fn to_world(&self) -> &Affine<R> {
        &self.to_world
    }

    /// The world-to-local map `T^-1`.
    pub fn to_local(&self) -> &Affine<R> {
        &self.to_local
    }

    /// The ray in local coordinates, with the same parameter `t`.
    #[inline]
    pub fn ray_to_local(&self, ray: &Ray<R>) -> Ray<R> {
        Ray::new(
            self.to_local.apply_point(ray.origin),
            self.to_local.apply_linear(ray.dir),
        )
    }

    /// A local normal in world coordinates, unit length.
    #[inline]
    pub fn normal_to_world(&self, n: Vec3<R>) -> Vec3<R> {
        let [a, b, c] = self.normal_rows;
        Vec3::new(a.dot(n), b.dot(n), c.dot(n)).unit()
    }

    /// A transform from an `f64` one, each number rounded to `R` (the inverse was computed
    /// in `f64`, so every number format gets the same, accurately inverted, matrices).
    pub fn from_f64(t: &Transform<f64>) -> Self {
        let affine = |a: &Affine<f64>| Affine {
            rows: a.rows.map(Vec3::from_f64),
            translation: Vec3::from_f64(a.translation),
        };
        Self {
            to_world: affine(&t.to_world),
            to_local: affine(&t.to_local),
            normal_rows: t.normal_rows.map(Vec3::from_f64),
        }
    }
}

impl<R> Transform<R> {
    /// A transform from all three of its parts, as [`Transform::try_from_rows`] or
    /// [`Transform::from_f64`] computed them: the local-to-world map, its inverse and the
    /// normal matrix (the inverse's transpose, by rows). Nothing is checked or computed, so
    /// it is a `const fn` in every number format: `cardray bake` writes a scene's
    /// transforms this way, with the numbers the host renders with, for firmware statics.
    /// Parts that do not belong together give wrong pictures, not errors.
    pub const fn from_parts(
        to_world: Affine<R>,
        to_local: Affine<R>,
        normal_rows: [Vec3<R>; 3],
    ) -> Self {
        Self {
            to_world,
            to_local,
            normal_rows,
        }
    }

    /// The normal matrix `((T_3x3)^-1)^T`, by rows.
    pub const fn normal_rows(&self) -> &[Vec3<R>; 3] {
        &self.normal_rows
    }
}

macro_rules! const_constructors {
    ($r:ty, $bits:ty, $mantissa:expr, $bias:expr) => {
        impl Transform<$r> {
            /// The identity.
            pub const IDENTITY: Self = match Self::try_from_rows([
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
            ]) {
                Ok(t) => t,
                Err(_) => panic!("the identity is invertible"),
            };

            /// The transform whose matrix has these three rows (`[m00 m01 m02 tx]`, ...; the
            /// fourth row of a 4x4 affine matrix is `0 0 0 1`). The inverse is computed here,
            /// by cofactors, so a `const` or `static` transform costs nothing at run time.
            pub const fn try_from_rows(m: [[$r; 4]; 3]) -> Result<Self, TransformError> {
                let [[a, b, c, tx], [d, e, f, ty], [g, h, i, tz]] = m;
                let mut k = 0;
                while k < 3 {
                    let mut j = 0;
                    while j < 4 {
                        if !m[k][j].is_finite() {
                            return Err(TransformError::NonFinite);
                        }
                        j += 1;
                    }
                    k += 1;
                }
                // Scale the 3x3 part by a power of two that brings its largest entry into
                // [1, 2): exact, and it changes no bit of the inverse below (the cofactors
                // scale by 4^k, the determinant by 8^k, the inverse by 2^k, all exactly),
                // except that a matrix whose determinant would underflow (a uniform scale of
                // 1e-13 has det 1e-39, below f32's normal range) still inverts.
                let mut largest: $r = 0.0;
                let mut k = 0;
                while k < 9 {
                    let v = m[k / 3][k % 3];
                    let v = if v < 0.0 { -v } else { v };
                    if v > largest {
                        largest = v;
                    }
                    k += 1;
                }
                if largest == 0.0 {
                    return Err(TransformError::Singular);
                }
                // 2^-exponent(largest), the exponent clamped so that the power is normal.
                let exponent = (largest.to_bits() >> $mantissa) as i32 - $bias;
                let exponent = if exponent < 1 - $bias {
                    1 - $bias
                } else if exponent > $bias - 1 {
                    $bias - 1
                } else {
                    exponent
                };
                let down = <$r>::from_bits((($bias - exponent) as $bits) << $mantissa);
                let [a, b, c, d, e, f, g, h, i] = [
                    a * down,
                    b * down,
                    c * down,
                    d * down,
                    e * down,
                    f * down,
                    g * down,
                    h * down,
                    i * down,
                ];
                // Cofactors of the scaled 3x3 part.
                let (ca, cb, cc) = (e * i - f * h, f * g - d * i, d * h - e * g);
                let det = a * ca + b * cb + c * cc;
                if det == 0.0 || !det.is_finite() {
                    return Err(TransformError::Singular);
                }
                // inverse = adjugate / det = transpose of the cofactor matrix / det, and
                // `down` again for the scale taken out above.
                let s = 1.0 / det;
                let inv_scaled = [
                    [ca * s, (c * h - b * i) * s, (b * f - c * e) * s],
                    [cb * s, (a * i - c * g) * s, (c * d - a * f) * s],
                    [cc * s, (b * g - a * h) * s, (a * e - b * d) * s],
                ];
                let mut inv = [[0.0; 3]; 3];
                let mut r = 0;
                while r < 3 {
                    let mut col = 0;
                    while col < 3 {
                        inv[r][col] = inv_scaled[r][col] * down;
                        col += 1;
                    }
                    r += 1;
                }
                // The unscaled entries again, for the local-to-world map below.
                let [[a, b, c, _], [d, e, f, _], [g, h, i, _]] = m;
                // Local-space rays square coordinates up to (inverse entry * world extent):
                // an inverse entry above 2^(bias/2 - 16) (2^47 for f32, 2^495 for f64) would
                // overflow them for scenes 2^15 across, so the object would silently vanish.
                let limit = <$r>::from_bits((($bias + $bias / 2 - 16) as $bits) << $mantissa);
                let mut r = 0;
                while r < 3 {
                    let mut col = 0;
                    while col < 3 {
                        let v = inv[r][col];
                        if !v.is_finite() || v > limit || v < -limit {
                            return Err(TransformError::Singular);
                        }
                        col += 1;
                    }
                    r += 1;
                }
                const fn row(v: [$r; 3]) -> Vec3<$r> {
                    Vec3::new(v[0], v[1], v[2])
                }
                let [i0, i1, i2] = inv;
                // -M^-1 t
                let back = Vec3::new(
                    -(i0[0] * tx + i0[1] * ty + i0[2] * tz),
                    -(i1[0] * tx + i1[1] * ty + i1[2] * tz),
                    -(i2[0] * tx + i2[1] * ty + i2[2] * tz),
                );
                Ok(Self {
                    to_world: Affine {
                        rows: [row([a, b, c]), row([d, e, f]), row([g, h, i])],
                        translation: Vec3::new(tx, ty, tz),
                    },
                    to_local: Affine {
                        rows: [row(i0), row(i1), row(i2)],
                        translation: back,
                    },
                    // The transpose of the inverse: its rows are the inverse's columns.
                    normal_rows: [
                        Vec3::new(i0[0], i1[0], i2[0]),
                        Vec3::new(i0[1], i1[1], i2[1]),
                        Vec3::new(i0[2], i1[2], i2[2]),
                    ],
                })
            }
        }
    };
}

const_constructors!(f64, u64, 52, 1023);
const_constructors!(f32, u32, 23, 127);

impl Transform<f64> {
    /// From a glam affine transform (the host builds scale, rotation and translation with
    /// glam and converts once).
    pub fn try_from_glam(a: glam::DAffine3) -> Result<Self, TransformError> {
        let m = a.matrix3;
        let t = a.translation;
        Self::try_from_rows([
            [m.x_axis.x, m.y_axis.x, m.z_axis.x, t.x],
            [m.x_axis.y, m.y_axis.y, m.z_axis.y, t.y],
            [m.x_axis.z, m.y_axis.z, m.z_axis.z, t.z],
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3<f64>, b: Vec3<f64>) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn scale_rotate_translate_round_trip() {
        let a = glam::DAffine3::from_scale_rotation_translation(
            glam::DVec3::new(5.0, 2.0, 5.0),
            glam::DQuat::from_rotation_x(0.7) * glam::DQuat::from_rotation_z(-0.3),
            glam::DVec3::new(1.0, -2.0, 3.0),
        );
        let t = Transform::try_from_glam(a).unwrap();
        let p = Vec3::new(0.3, -0.4, 2.0);
        let world = t.to_world().apply_point(p);
        let expected = a.transform_point3(glam::DVec3::new(0.3, -0.4, 2.0));
        assert!(close(world, Vec3::from(expected)));
        assert!(close(t.to_local().apply_point(world), p));
    }

    #[test]
    fn normals_use_the_inverse_transpose() {
        // Scale x by 2: the plane x + y = 1 becomes x/2 + y = 1, whose normal is (1, 2, 0)/sqrt5
        // (the inverse transpose), not the scaled (2, 1, 0).
        let t = Transform::<f64>::try_from_rows([
            [2.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ])
        .unwrap();
        let n = t.normal_to_world(Vec3::new(1.0, 1.0, 0.0));
        assert!(close(n, Vec3::new(1.0, 2.0, 0.0).unit()));
    }

    #[test]
    fn ray_keeps_its_parameter() {
        let t = Transform::<f64>::try_from_rows([
            [3.0, 0.0, 0.0, 1.0],
            [0.0, 3.0, 0.0, 0.0],
            [0.0, 0.0, 3.0, 0.0],
        ])
        .unwrap();
        let ray = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        let local = t.ray_to_local(&ray);
        for s in [0.0, 1.5, 4.0] {
            assert!(close(t.to_world().apply_point(local.at(s)), ray.at(s)));
        }
    }

    #[test]
    fn singular_and_non_finite_are_errors() {
        let zero_scale = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        assert_eq!(
            Transform::<f64>::try_from_rows(zero_scale),
            Err(TransformError::Singular)
        );
        let mut nan = zero_scale;
        nan[1][1] = f64::NAN;
        assert_eq!(
            Transform::<f64>::try_from_rows(nan),
            Err(TransformError::NonFinite)
        );
        // So small that local-space rays would overflow (inverse 1e200 > 2^495).
        let tiny = [
            [1e-200, 0.0, 0.0, 0.0],
            [0.0, 1e-200, 0.0, 0.0],
            [0.0, 0.0, 1e-200, 0.0],
        ];
        assert_eq!(
            Transform::<f64>::try_from_rows(tiny),
            Err(TransformError::Singular)
        );
        assert_eq!(
            Transform::<f32>::IDENTITY
                .to_local()
                .apply_point(Vec3::new(1.0, 2.0, 3.0)),
            Vec3::new(1.0, 2.0, 3.0)
        );
    }

    #[test]
    fn f32_from_f64_keeps_the_map() {
        let t64 = Transform::<f64>::try_from_rows([
            [0.0, -2.0, 0.0, 1.0],
            [2.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 2.0, 0.5],
        ])
        .unwrap();
        let t32 = Transform::<f32>::from_f64(&t64);
        let p = t32.to_local().apply_point(Vec3::new(1.0, 2.0, 0.5));
        assert_eq!(p, Vec3::new(1.0, 0.0, 0.0));
    }

    #[test]
    fn from_parts_rebuilds_a_transform_from_its_accessors() {
        let t = Transform::<f32>::from_f64(
            &Transform::<f64>::try_from_rows([
                [0.0, -2.0, 0.0, 1.0],
                [2.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, 2.0, 0.5],
            ])
            .unwrap(),
        );
        let again = Transform::from_parts(*t.to_world(), *t.to_local(), *t.normal_rows());
        assert_eq!(again, t);
    }
}
