//! The scalar the whole renderer is generic over.
//!
//! Shapes, shading and the render loop are written once against [`Real`]; `f64` and `f32`
//! implement it here, the fixed-point formats in `super::fixed`. A format provides the four
//! operations and comparisons, conversions, [`Real::sqrt`], [`Real::quantise`] (the
//! picture's `%.0f` rule), [`Real::offset_from_surface`] (a property of the format's
//! spacing, not of the scene), and hooks with defaults that fixed point overrides
//! ([`Real::dot`], [`Real::unit_vector`], [`Real::MAX_DISTANCE`], [`Real::MIN_RADIUS`]).
//!
//! All of it is deterministic: `sqrt` is correctly rounded on every target (`libm`, or the
//! FPU's `VSQRT.F32` on Arm hard-float), nothing uses fused multiply-add, and the compiler
//! does not contract `a * b + c`.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Vec3;

/// A number format the renderer can compute in.
///
/// ```
/// use cardray::Real;
/// assert_eq!(f64::from_f64(0.5) * f64::from_i32(3), 1.5);
/// assert_eq!(f32::from_f64(0.1), 0.1_f32);
/// assert_eq!(0.5_f64.quantise(), 128); // 127.5 rounds half to even
/// ```
pub trait Real:
    Copy
    + PartialEq
    + PartialOrd
    + Debug
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + 'static
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// A short name for reports and errors (`"f64"`, `"f32"`).
    const NAME: &'static str;
    /// Whether the arithmetic is exactly IEEE 754 binary64 with round-to-nearest, C's
    /// `double`: true for `f64` alone. Code written for `double` computes the same bits in
    /// such a format, and nowhere else.
    const IEEE_BINARY64: bool = false;
    /// The longest distance whose square this format holds. The renderer squares the
    /// distance from every ray origin (the eye, a point of a sphere) to every sphere centre,
    /// so [`crate::minray::Scene::validate`] refuses a scene whose spheres lie further apart.
    /// Unbounded (`f64::INFINITY`) for the floating-point formats.
    const MAX_DISTANCE: f64 = f64::INFINITY;
    /// The smallest radius of a sphere that starts secondary rays (`kd`, `ks` or `kt` not
    /// zero) this format renders without self-intersection: below it the rounding of
    /// `|U|^2 - r^2` exceeds what the surface offset moves. [`crate::minray::Scene::validate`]
    /// refuses smaller ones. Zero for the floating-point formats (whose spacing scales).
    const MIN_RADIUS: f64 = 0.0;

    /// The nearest value of this format to `value` (saturating where the format is bounded).
    fn from_f64(value: f64) -> Self;
    /// `value`, exactly (pixel offsets are small integers).
    fn from_i32(value: i32) -> Self;
    /// This value as an `f64` (exact for `f32` and `f64`).
    fn to_f64(self) -> f64;
    /// The correctly rounded square root.
    fn sqrt(self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// The spacing of the format at this magnitude: the distance from `|self|` to the next
    /// larger value (one unit in the last place; one LSB for fixed point). Error bounds are
    /// written in it.
    fn ulp(self) -> Self;
    /// The absolute value.
    #[inline]
    fn abs(self) -> Self {
        if self < Self::ZERO { -self } else { self }
    }
    /// Sine and cosine (radians); used only by sampling (lens and light discs).
    fn sin_cos(self) -> (Self, Self);
    /// A uniform number in `[0, 1)` from 32 random bits (exact: no rounding up to 1).
    fn from_random_bits(bits: u32) -> Self;
    /// A channel of the picture: `255 * self` rounded half to even, clamped to `0..=255`.
    ///
    /// This is what the original's `printf("%.0f", 255 * v)` prints, with the clamp its
    /// binary output needs. NaN becomes 0.
    fn quantise(self) -> u8;
    /// One coordinate of a point moved off a surface along the normal component `normal`
    /// (the normal faces the side the new ray leaves from).
    ///
    /// The step is a few units in the last place of the coordinate, not a fixed distance,
    /// so it is right at every scale (Wächter and Binder, "A Fast and Robust Method for
    /// Avoiding Self-Intersection", Ray Tracing Gems ch. 6, 2019).
    fn offset_from_surface(self, normal: Self) -> Self;
    /// minray's `vdot`: `a.x*b.x + a.y*b.y + a.z*b.z`.
    ///
    /// The default is that expression, summed left to right (so `f64` keeps its bytes). A
    /// fixed-point format overrides it with the exact sum of the exact products, rounded
    /// once: cheaper than three rounded products and more accurate.
    #[inline]
    fn dot(a: Vec3<Self>, b: Vec3<Self>) -> Self {
        a.x * b.x + a.y * b.y + a.z * b.z
    }
    /// minray's `vunit`: `v` scaled to unit length.
    ///
    /// The default is the listing's `vcomb(1/sqrt(v.v), v, black)`, operation for operation
    /// (so `f64` keeps its bytes). A bounded format overrides it where `v.v` would overflow
    /// (a camera ray `(x, focal, y)` in pixels has `v.v` near `10^5` already).
    #[inline]
    fn unit_vector(v: Vec3<Self>) -> Vec3<Self> {
        Vec3::ZERO.add_scaled(Self::ONE / v.dot(v).sqrt(), v)
    }
}

/// Wächter and Binder's constants: below `ORIGIN` in magnitude, coordinates are moved by
/// `FLOAT_SCALE * n` (ULP steps are too small near zero); elsewhere by `INT_SCALE * n` ULPs.
/// `x^n` by repeated squaring (exact for small `n`, deterministic for all): the Phong
/// highlight's `(R.E)^n`.
pub fn powi<R: Real>(mut x: R, mut n: u32) -> R {
    let mut result = R::ONE;
    while n > 0 {
        if n & 1 == 1 {
            result = result * x;
        }
        x = x * x;
        n >>= 1;
    }
    result
}

const ORIGIN: f64 = 1.0 / 32.0;

/// The methods `f64` and `f32` share, written once: `$bits`/`$ibits` are the format's
/// unsigned and signed integer of the same width, `$round` is 2^(mantissa bits) and
/// `$origin_step` the offset near the origin.
macro_rules! ieee_methods {
    ($t:ty, $bits:ty, $ibits:ty, $fabs:path, $sincos:path, $round:expr, $origin_step:expr) => {
        #[inline]
        fn is_finite(self) -> bool {
            self.is_finite()
        }
        #[inline]
        fn ulp(self) -> Self {
            let a = $fabs(self);
            <$t>::from_bits(a.to_bits() + 1) - a
        }
        #[inline]
        fn sin_cos(self) -> (Self, Self) {
            $sincos(self)
        }
        #[inline]
        fn quantise(self) -> u8 {
            // Round half to even as `rint` does, by adding and removing 2^(mantissa bits):
            // exact for 0 <= x < that in the default rounding mode, and much cheaper than a
            // software `rint` (the M4F's FPU has no rounding instruction). NaN fails both
            // tests: 0.
            const ROUND: $t = $round;
            let x = 255.0 * self;
            if x >= 255.0 {
                255
            } else if x >= 0.0 {
                ((x + ROUND) - ROUND) as u8
            } else {
                0
            }
        }
        // Feature `compact`: one copy, called for each coordinate (on a soft-float part the
        // three inlined copies of its comparisons, products and conversions cost flash).
        #[cfg_attr(not(feature = "compact"), inline)]
        #[cfg_attr(feature = "compact", inline(never))]
        fn offset_from_surface(self, normal: Self) -> Self {
            // Wächter and Binder's constants (Ray Tracing Gems ch. 6) are for f32; for f64
            // the integer step stays 256 ULPs and the near-zero step shrinks by the ratio of
            // the two formats' epsilons (2^-29).
            const FLOAT_SCALE: $t = $origin_step;
            const INT_SCALE: $t = 256.0;
            if $fabs(self) < ORIGIN as $t {
                return self + FLOAT_SCALE * normal;
            }
            // `as` saturates, so a huge or NaN normal cannot overflow here.
            let steps = (INT_SCALE * normal) as $ibits;
            let bits = self.to_bits() as $ibits;
            let moved = if self < 0.0 {
                bits.wrapping_sub(steps)
            } else {
                bits.wrapping_add(steps)
            };
            <$t>::from_bits(moved as $bits)
        }
    };
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const NAME: &'static str = "f64";
    const IEEE_BINARY64: bool = true;

    #[inline]
    fn from_f64(value: f64) -> Self {
        value
    }
    #[inline]
    fn from_i32(value: i32) -> Self {
        Self::from(value)
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        // A double-precision FPU's VSQRT.F64 (feature `vsqrt-f64`, the Cortex-M7) and libm
        // are both correctly rounded: the same bits (see `hw_sqrt`); `libm-sqrt` keeps libm.
        #[cfg(all(
            target_arch = "arm",
            target_abi = "eabihf",
            feature = "vsqrt-f64",
            not(feature = "libm-sqrt")
        ))]
        return super::hw_sqrt::sqrt(self);
        #[cfg(not(all(
            target_arch = "arm",
            target_abi = "eabihf",
            feature = "vsqrt-f64",
            not(feature = "libm-sqrt")
        )))]
        libm::sqrt(self)
    }
    #[inline]
    fn from_random_bits(bits: u32) -> Self {
        f64::from(bits) * (1.0 / 4_294_967_296.0)
    }
    ieee_methods!(
        f64,
        u64,
        i64,
        libm::fabs,
        libm::sincos,
        4_503_599_627_370_496.0,
        1.0 / 65536.0 / 536_870_912.0
    );
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const NAME: &'static str = "f32";

    #[inline]
    fn from_f64(value: f64) -> Self {
        // Round to nearest: Rust's `as` from f64 to f32 rounds correctly and saturates to ±inf.
        value as f32
    }
    #[inline]
    fn from_i32(value: i32) -> Self {
        // Exact for |value| < 2^24, far beyond any picture size the renderer accepts.
        value as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        // Arm hard-float targets have the FPU's VSQRT.F32; elsewhere feature `compact`
        // computes it digit by digit (`digit_sqrt`: less flash than libm's table). All three
        // are correctly rounded, so the choice changes speed and size, not bits.
        #[cfg(all(target_arch = "arm", target_abi = "eabihf", not(feature = "libm-sqrt")))]
        return super::hw_sqrt::sqrtf(self);
        #[cfg(all(
            feature = "compact",
            not(feature = "libm-sqrt"),
            not(all(target_arch = "arm", target_abi = "eabihf"))
        ))]
        return super::digit_sqrt::sqrtf(self);
        #[cfg(not(any(
            all(target_arch = "arm", target_abi = "eabihf", not(feature = "libm-sqrt")),
            all(feature = "compact", not(feature = "libm-sqrt"))
        )))]
        libm::sqrtf(self)
    }
    #[inline]
    fn from_random_bits(bits: u32) -> Self {
        // The top 24 bits: exactly representable, so the result stays below 1.
        (bits >> 8) as f32 * (1.0 / 16_777_216.0)
    }
    ieee_methods!(
        f32,
        u32,
        i32,
        libm::fabsf,
        libm::sincosf,
        8_388_608.0,
        1.0 / 65536.0
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference: the listing's `printf("%.0f", 255 * v)` rounding (libm's `rint`), clamped.
    fn by_rint(x: f64) -> u8 {
        let r = libm::rint(x);
        if r < 0.0 {
            0
        } else if r > 255.0 {
            255
        } else {
            r as u8
        }
    }

    #[test]
    fn quantise_equals_rint_then_clamp() {
        // Every half-way point and its neighbours (the cases rounding can get wrong), then a
        // stride through all f32 values from -1 to 2.
        for k in -2..=520 {
            let half = f64::from(k) * 0.5;
            for x in [half, half.next_down(), half.next_up()] {
                assert_eq!((x / 255.0).quantise(), by_rint(255.0 * (x / 255.0)), "{x}");
                let v = (x / 255.0) as f32;
                assert_eq!(v.quantise(), by_rint(f64::from(255.0 * v)), "{v}");
            }
        }
        for bits in (0..u32::MAX).step_by(4099) {
            let v = f32::from_bits(bits);
            if v.abs() <= 2.0 {
                assert_eq!(v.quantise(), by_rint(f64::from(255.0 * v)), "{v}");
            }
        }
        assert_eq!(f32::NAN.quantise(), 0);
        assert_eq!(f64::NEG_INFINITY.quantise(), 0);
        assert_eq!(f32::INFINITY.quantise(), 255);
    }

    #[test]
    fn quantise_rounds_half_to_even_and_clamps() {
        // 255 * v lands exactly on .5 for these v: 0.5 -> 127.5 -> 128 (even), and
        // 1.5/255 -> 1.5 -> 2, 2.5/255 -> 2.5 -> 2.
        assert_eq!(0.5_f64.quantise(), 128);
        assert_eq!((2.5_f64 / 255.0).quantise(), 2);
        assert_eq!((-0.3_f64).quantise(), 0);
        assert_eq!(7.0_f64.quantise(), 255);
        assert_eq!(f64::NAN.quantise(), 0);
        assert_eq!(0.5_f32.quantise(), 128);
        assert_eq!(f32::NAN.quantise(), 0);
    }

    #[test]
    fn offset_moves_to_the_normal_side_by_ulps() {
        for &p in &[8.0_f32, -8.0, 0.75, -1234.5] {
            let up = p.offset_from_surface(1.0);
            let down = p.offset_from_surface(-1.0);
            assert!(up > p && down < p, "{p}: {down} {up}");
            // 256 representable steps, counted on the float's bits.
            let steps = |q: f32| (q.to_bits() as i64 - p.to_bits() as i64).abs();
            assert_eq!((steps(up), steps(down)), (256, 256));
        }
        // Near zero, a fixed tiny step (ULP steps would vanish there).
        assert_eq!(0.0_f32.offset_from_surface(1.0), 1.0 / 65536.0);
        assert!(0.0_f64.offset_from_surface(-1.0) < 0.0);
        assert!(8.0_f64.offset_from_surface(0.5) > 8.0);
    }

    #[test]
    fn conversions_are_exact_where_promised() {
        assert_eq!(f32::from_i32(-256), -256.0);
        assert_eq!(f64::from_i32(i32::MIN), -2_147_483_648.0);
        assert_eq!(f32::from_f64(1e40), f32::INFINITY);
        assert_eq!(0.1_f32.to_f64(), f64::from(0.1_f32));
        assert_eq!(1.0_f64.ulp(), f64::EPSILON);
        assert_eq!((-1.0_f32).ulp(), f32::EPSILON);
        assert!(f32::from_random_bits(u32::MAX) < 1.0);
        assert!(f64::from_random_bits(u32::MAX) < 1.0);
        assert_eq!(f32::from_random_bits(0), 0.0);
        assert_eq!(f64::from_random_bits(1 << 31), 0.5);
    }
}
