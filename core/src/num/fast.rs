//! Fast maths: any number format with approximate square roots and trigonometry.
//!
//! [`Fast<T, N>`] computes everything exactly as `T` does (arithmetic, comparisons,
//! rounding, conversions) except the functions whose cost dominates on a small part:
//! `sqrt`, `vunit`'s `1/sqrt(v.v)` and `sin_cos`. They start from micromath's
//! approximations and take `N` Newton steps `y = y (3 - x y^2) / 2` on the inverse square
//! root (multiplies only), each squaring the relative error: 3.4 % at `N = 0`, 0.17 % at 1,
//! 5e-6 at 2, and at the default 3 exact to the format's rounding (`Fast<f64>` starts from
//! one `f32` step). Every `Fast<T, N>` uses [`crate::minray::HitStrategy::Robust`].
//! Available with the `fast-math` feature; `docs/number-formats.md` measures the pictures.

use core::fmt;
use core::ops::{Add, Div, Mul, Neg, Sub};

use micromath::F32Ext;

use crate::{Real, Vec3};

/// The approximations a format provides for [`Fast`]. Implemented for `f32`, `f64`,
/// [`crate::Q16_16`] and [`crate::Q32_32`].
pub trait FastMath: Real {
    /// The name of `Fast<Self>` (`"fast f32"`).
    const FAST_NAME: &'static str;
    /// An approximate square root, with `newton` refining steps.
    fn fast_sqrt(self, newton: u32) -> Self;
    /// `v` scaled to about unit length with an approximate `1/sqrt(v.v)`.
    fn fast_unit(v: Vec3<Self>, newton: u32) -> Vec3<Self>;
    /// Approximate sine and cosine.
    fn fast_sin_cos(self) -> (Self, Self);
}

/// micromath's `invsqrt` of `x`, refined by `newton` steps.
#[inline]
fn inv_sqrt_f32(x: f32, newton: u32) -> f32 {
    let mut y = F32Ext::invsqrt(x);
    for _ in 0..newton {
        y = y * (1.5 - 0.5 * x * y * y);
    }
    y
}

impl FastMath for f32 {
    const FAST_NAME: &'static str = "fast f32";
    #[inline]
    fn fast_sqrt(self, newton: u32) -> Self {
        if newton == 0 {
            F32Ext::sqrt(self)
        } else if self > 0.0 {
            self * inv_sqrt_f32(self, newton)
        } else if self == 0.0 {
            0.0
        } else {
            f32::NAN
        }
    }
    #[inline]
    fn fast_unit(v: Vec3<Self>, newton: u32) -> Vec3<Self> {
        Vec3::ZERO.add_scaled(inv_sqrt_f32(v.dot(v), newton), v)
    }
    #[inline]
    fn fast_sin_cos(self) -> (Self, Self) {
        F32Ext::sin_cos(self)
    }
}

/// micromath's `invsqrt` of `x` in `f32`, widened and refined by `newton` steps in `f64`;
/// with `newton > 0` the `f32` start gets one step in `f32` first (the classic fast inverse
/// square root, 0.17 %), so that three `f64` steps reach `f64`'s own precision (3.4 % would
/// stop at 3e-11, a thousand times the `f64` surface offset: shadow acne).
#[inline]
fn inv_sqrt_f64(x: f64, newton: u32) -> f64 {
    let start = if newton == 0 {
        F32Ext::invsqrt(x as f32)
    } else {
        inv_sqrt_f32(x as f32, 1)
    };
    let mut y = f64::from(start);
    for _ in 0..newton {
        y = y * (1.5 - 0.5 * x * y * y);
    }
    y
}

impl FastMath for f64 {
    const FAST_NAME: &'static str = "fast f64";
    #[inline]
    fn fast_sqrt(self, newton: u32) -> Self {
        if newton == 0 {
            f64::from(F32Ext::sqrt(self as f32))
        } else if self > 0.0 {
            self * inv_sqrt_f64(self, newton)
        } else if self == 0.0 {
            0.0
        } else {
            f64::NAN
        }
    }
    #[inline]
    fn fast_unit(v: Vec3<Self>, newton: u32) -> Vec3<Self> {
        Vec3::ZERO.add_scaled(inv_sqrt_f64(v.dot(v), newton), v)
    }
    #[inline]
    fn fast_sin_cos(self) -> (Self, Self) {
        let (s, c) = F32Ext::sin_cos(self as f32);
        (f64::from(s), f64::from(c))
    }
}

/// A number format `T` with fast, approximate maths: micromath's approximations refined by
/// `NEWTON` Newton steps (see `docs/number-formats.md`).
///
/// ```
/// use cardray::{Fast, Real};
/// let x: Fast<f32> = Fast(2.0);
/// assert!((x.sqrt().0 - 1.414_213_5).abs() < 1e-6); // three Newton steps
/// let raw: Fast<f32, 0> = Fast(2.0);
/// assert!((raw.sqrt().0 - 1.414).abs() < 0.1);      // micromath's bit trick as it is
/// assert_eq!((x * x).0, 4.0);                       // arithmetic is f32's own
/// ```
#[derive(Clone, Copy, PartialEq, PartialOrd, Default)]
#[repr(transparent)]
pub struct Fast<T, const NEWTON: u32 = 3>(pub T);

impl<T: fmt::Debug, const N: u32> fmt::Debug for Fast<T, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Fast({:?})", self.0)
    }
}

impl<T: Add<Output = T>, const N: u32> Add for Fast<T, N> {
    type Output = Self;
    #[inline]
    fn add(self, other: Self) -> Self {
        Self(self.0 + other.0)
    }
}

impl<T: Sub<Output = T>, const N: u32> Sub for Fast<T, N> {
    type Output = Self;
    #[inline]
    fn sub(self, other: Self) -> Self {
        Self(self.0 - other.0)
    }
}

impl<T: Mul<Output = T>, const N: u32> Mul for Fast<T, N> {
    type Output = Self;
    #[inline]
    fn mul(self, other: Self) -> Self {
        Self(self.0 * other.0)
    }
}

impl<T: Div<Output = T>, const N: u32> Div for Fast<T, N> {
    type Output = Self;
    #[inline]
    fn div(self, other: Self) -> Self {
        Self(self.0 / other.0)
    }
}

impl<T: Neg<Output = T>, const N: u32> Neg for Fast<T, N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self(-self.0)
    }
}

#[inline]
fn inner<T: Copy, const N: u32>(v: Vec3<Fast<T, N>>) -> Vec3<T> {
    Vec3::new(v.x.0, v.y.0, v.z.0)
}

#[inline]
fn outer<T: Copy, const N: u32>(v: Vec3<T>) -> Vec3<Fast<T, N>> {
    Vec3::new(Fast(v.x), Fast(v.y), Fast(v.z))
}

impl<T: FastMath, const N: u32> Real for Fast<T, N> {
    const ZERO: Self = Self(T::ZERO);
    const ONE: Self = Self(T::ONE);
    const NAME: &'static str = T::FAST_NAME;
    const MAX_DISTANCE: f64 = T::MAX_DISTANCE;
    const MIN_RADIUS: f64 = T::MIN_RADIUS;

    #[inline]
    fn from_f64(value: f64) -> Self {
        Self(T::from_f64(value))
    }
    #[inline]
    fn from_i32(value: i32) -> Self {
        Self(T::from_i32(value))
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self.0.to_f64()
    }
    #[inline]
    fn sqrt(self) -> Self {
        Self(self.0.fast_sqrt(N))
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
    #[inline]
    fn ulp(self) -> Self {
        Self(self.0.ulp())
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.0.fast_sin_cos();
        (Self(s), Self(c))
    }
    #[inline]
    fn from_random_bits(bits: u32) -> Self {
        Self(T::from_random_bits(bits))
    }
    #[inline]
    fn quantise(self) -> u8 {
        self.0.quantise()
    }
    #[inline]
    fn offset_from_surface(self, normal: Self) -> Self {
        Self(self.0.offset_from_surface(normal.0))
    }
    #[inline]
    fn unit_vector(v: Vec3<Self>) -> Vec3<Self> {
        outer(T::fast_unit(inner(v), N))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Q16_16, Q32_32};

    /// The worst relative error of `sqrt` and of `|unit(v)| - 1`, and the worst absolute
    /// error of `sin_cos`, over a spread of arguments.
    fn errors<T: FastMath, const N: u32>() -> (f64, f64, f64) {
        let (mut sqrt, mut unit, mut trig) = (0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..400 {
            let x = libm::pow(10.0, -2.0 + f64::from(i) * 0.01); // 0.01 .. 100
            let got = Fast::<T, N>::from_f64(x).sqrt().to_f64();
            let want = libm::sqrt(T::from_f64(x).to_f64());
            sqrt = sqrt.max(libm::fabs(got - want) / want);
            let c = Fast::<T, N>::from_f64;
            let u = Vec3::new(c(x), c(1.0), c(-0.5 * x)).unit();
            let len = libm::sqrt(
                u.x.to_f64() * u.x.to_f64()
                    + u.y.to_f64() * u.y.to_f64()
                    + u.z.to_f64() * u.z.to_f64(),
            );
            unit = unit.max(libm::fabs(len - 1.0));
            let a = -4.0 + f64::from(i) * 0.02;
            let (s, co) = Fast::<T, N>::from_f64(a).sin_cos();
            trig = trig.max(libm::fabs(s.to_f64() - libm::sin(a)));
            trig = trig.max(libm::fabs(co.to_f64() - libm::cos(a)));
        }
        (sqrt, unit, trig)
    }

    #[test]
    fn newton_steps_square_the_error() {
        // Measured 2026-12-12 (worst over the arguments above; sqrt relative, unit as
        // |len - 1|, trig absolute): f32 N=0 sqrt 6.0 %, unit 3.4 %; N=1 0.175 %, 0.175 %;
        // N=2 4.7e-6, 4.6e-6; f64 N=2 4.6e-6 (N=3 3.2e-11). Q16.16 N=0 3.4 %, 3.4 % (the
        // biased start); N=1 0.18 %; N=2 6.2e-5 (its LSB at 0.1), 1.2e-5. Q32.32 N=2
        // 4.6e-6 (N=3 1.3e-9). sin_cos: micromath 0.0011, 16 CORDIC rotations 3.7e-5.
        let (s, u, t) = errors::<f32, 0>();
        assert!(s < 0.061 && u < 0.036 && t < 0.002, "{s} {u} {t}");
        let (s, u, _) = errors::<f32, 1>();
        assert!(s < 0.002 && u < 0.002, "{s} {u}");
        let (s, u, _) = errors::<f32, 2>();
        assert!(s < 1e-5 && u < 1e-5, "{s} {u}");
        let (s, u, _) = errors::<f64, 2>();
        assert!(s < 1e-5 && u < 1e-5, "{s} {u}");
        let (s, u, t) = errors::<Q16_16, 0>();
        assert!(s < 0.04 && u < 0.04 && t < 1e-4, "{s} {u} {t}");
        let (s, u, t) = errors::<Q16_16, 2>();
        assert!(s < 2e-3 && u < 1e-4 && t < 1e-4, "{s} {u} {t}");
        let (s, u, _) = errors::<Q32_32, 2>();
        assert!(s < 1e-5 && u < 1e-5, "{s} {u}");
        assert_eq!(Fast::<f32>(2.0) * Fast(3.0), Fast(6.0));
        assert_eq!(<Fast<Q16_16> as Real>::NAME, "fast Q16.16");
    }

    #[test]
    fn long_vectors_do_not_overflow_in_fixed_point() {
        // A camera ray of a 512-pixel picture: v.v is about 1.5e6, beyond Q16.16.
        let q = Q16_16::from_f64;
        let u = Q16_16::fast_unit(Vec3::new(q(-256.0), q(1154.0), q(256.0)), 2);
        assert!((u.y.to_f64() - 0.954_19).abs() < 1e-4, "{u:?}");
        let w = Q32_32::from_f64;
        let u = Q32_32::fast_unit(Vec3::new(w(-3e4), w(1e-9), w(4e4)), 2);
        assert!((u.z.to_f64() - 0.8).abs() < 1e-5, "{u:?}");
    }
}
