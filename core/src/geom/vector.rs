//! Three-component vectors over any [`Real`], with minray's three operations.
//!
//! minray has exactly three vector functions, and their operation order decides the bytes
//! of the picture, so they are reproduced as written:
//!
//! | minray | here | computes, per component |
//! |---|---|---|
//! | `vdot(A, B)` | [`Vec3::dot`] | `A.x*B.x + A.y*B.y + A.z*B.z`, left to right |
//! | `vcomb(a, A, B)` | [`Vec3::add_scaled`] on `B` | `B.x + a*A.x` |
//! | `vunit(A)` | [`Vec3::unit`] | `0 + (1/sqrt(A.A)) * A.x` (a reciprocal, then products) |
//!
//! The type is the renderer's own (not glam's) because it is generic over the scalar.

use core::ops::{Add, Mul, Neg, Sub};

use crate::Real;

/// A point, direction or RGB colour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3<R> {
    /// x (red, for a colour).
    pub x: R,
    /// y (green, for a colour).
    pub y: R,
    /// z (blue, for a colour).
    pub z: R,
}

impl<R> Vec3<R> {
    /// A vector from its components; usable in `static` scenes.
    ///
    /// ```
    /// use cardray::Vec3;
    /// static UP: Vec3<f32> = Vec3::new(0.0, 0.0, 1.0);
    /// assert_eq!(UP.z, 1.0);
    /// ```
    pub const fn new(x: R, y: R, z: R) -> Self {
        Self { x, y, z }
    }
}

impl<R: Real> Vec3<R> {
    /// The zero vector (minray's `black`).
    pub const ZERO: Self = Self::new(R::ZERO, R::ZERO, R::ZERO);

    /// Converts each component from `f64` with [`Real::from_f64`].
    pub fn from_f64(v: Vec3<f64>) -> Self {
        Self::new(R::from_f64(v.x), R::from_f64(v.y), R::from_f64(v.z))
    }

    /// Converts each component to `f64` with [`Real::to_f64`].
    pub fn to_f64(self) -> Vec3<f64> {
        Vec3::new(self.x.to_f64(), self.y.to_f64(), self.z.to_f64())
    }

    /// minray's `vdot`: `x*x' + y*y' + z*z'`, summed left to right ([`Real::dot`]: the
    /// fixed-point formats round the exact sum once).
    #[inline]
    pub fn dot(self, other: Self) -> R {
        R::dot(self, other)
    }

    /// minray's `vcomb(a, v, self)`: `self + a * v`, per component.
    #[inline]
    #[must_use]
    pub fn add_scaled(self, a: R, v: Self) -> Self {
        Self::new(self.x + a * v.x, self.y + a * v.y, self.z + a * v.z)
    }

    /// minray's `vunit`: the vector times the reciprocal of its length, computed as
    /// `vcomb(1/sqrt(v.v), v, black)` ([`Real::unit_vector`]; fixed-point formats compute
    /// it without overflowing `v.v`).
    #[inline]
    #[must_use]
    pub fn unit(self) -> Self {
        R::unit_vector(self)
    }

    /// `-self`, computed as minray's `vcomb(-1, v, black)`.
    #[inline]
    #[must_use]
    pub fn negated(self) -> Self {
        Self::ZERO.add_scaled(-R::ONE, self)
    }

    /// The component-wise product (minray's colour filter `color.x *= U.x; ...`).
    #[inline]
    #[must_use]
    pub fn filtered_by(self, filter: Self) -> Self {
        Self::new(self.x * filter.x, self.y * filter.y, self.z * filter.z)
    }

    /// The cross product `self x other`.
    #[inline]
    #[must_use]
    pub fn cross(self, other: Self) -> Self {
        Self::new(
            self.y * other.z - self.z * other.y,
            self.z * other.x - self.x * other.z,
            self.x * other.y - self.y * other.x,
        )
    }

    /// The Euclidean length.
    #[inline]
    pub fn length(self) -> R {
        self.dot(self).sqrt()
    }

    /// The vector scaled to unit length, or `None` when its length is zero or not finite.
    #[inline]
    pub fn try_unit(self) -> Option<Self> {
        let len2 = self.dot(self);
        (len2 > R::ZERO && len2.is_finite()).then(|| self.unit())
    }

    /// The component with index `axis` (0 = x, 1 = y, anything else = z).
    #[inline]
    pub fn axis(self, axis: usize) -> R {
        match axis {
            0 => self.x,
            1 => self.y,
            _ => self.z,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

/// `a - b`, which equals minray's `vcomb(-1, b, a)` exactly (`a + (-1)*b` is `a - b` in IEEE
/// arithmetic).
impl<R: Real> Sub for Vec3<R> {
    type Output = Self;
    #[inline]
    fn sub(self, other: Self) -> Self {
        Self::new(self.x - other.x, self.y - other.y, self.z - other.z)
    }
}

/// `a + b`, per component.
impl<R: Real> Add for Vec3<R> {
    type Output = Self;
    #[inline]
    fn add(self, other: Self) -> Self {
        Self::new(self.x + other.x, self.y + other.y, self.z + other.z)
    }
}

/// `-v`, per component.
impl<R: Real> Neg for Vec3<R> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

/// `self * s`, per component.
impl<R: Real> Mul<R> for Vec3<R> {
    type Output = Self;
    #[inline]
    fn mul(self, s: R) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl From<glam::DVec3> for Vec3<f64> {
    fn from(v: glam::DVec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl From<Vec3<f64>> for glam::DVec3 {
    fn from(v: Vec3<f64>) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl From<glam::Vec3> for Vec3<f32> {
    fn from(v: glam::Vec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl From<Vec3<f32>> for glam::Vec3 {
    fn from(v: Vec3<f32>) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_follow_minray() {
        let a = Vec3::new(1.0_f64, 2.0, 3.0);
        let b = Vec3::new(4.0, -5.0, 6.0);
        assert_eq!(a.dot(b), 12.0);
        assert_eq!(b.add_scaled(2.0, a), Vec3::new(6.0, -1.0, 12.0));
        assert_eq!(b - a, a.negated().add_scaled(1.0, b));
        let u = Vec3::new(3.0_f64, 0.0, 4.0).unit();
        assert_eq!(u, Vec3::new(3.0 * 0.2, 0.0, 4.0 * 0.2));
        assert_eq!(a.filtered_by(b), Vec3::new(4.0, -10.0, 18.0));
        assert_eq!(
            Vec3::new(1.0, 0.0, 0.0).cross(Vec3::new(0.0, 1.0, 0.0)),
            Vec3::new(0.0, 0.0, 1.0)
        );
        assert_eq!(Vec3::new(3.0_f64, 4.0, 0.0).length(), 5.0);
        assert_eq!(Vec3::<f64>::ZERO.try_unit(), None);
        assert_eq!(a + b, Vec3::new(5.0, -3.0, 9.0));
        assert_eq!(-a, Vec3::new(-1.0, -2.0, -3.0));
    }

    #[test]
    fn glam_round_trip() {
        let v = Vec3::new(1.5_f32, -2.0, 0.25);
        assert_eq!(Vec3::from(glam::Vec3::from(v)), v);
        let d = Vec3::new(1.5_f64, -2.0, 0.25);
        assert_eq!(Vec3::from(glam::DVec3::from(d)), d);
    }
}
