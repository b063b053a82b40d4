//! The scalar the whole renderer is generic over.
//!
//! Shapes, shading and the render loop are written once against [`Real`]; `f64` and `f32`
//! implement it here. Everything a number format must provide is in this one trait, so a
//! fixed-point type (planned: Q16.16 or wider for FPU-less parts) is added by implementing
//! it, without touching shapes or shading:
//!
//! - the four arithmetic operations and comparisons (the operator traits),
//! - exact conversion from small integers (pixel offsets) and rounding conversion from
//!   `f64` (scene constants),
//! - [`Real::sqrt`], the only transcendental function the per-ray code needs,
//! - [`Real::quantise`], the picture's `%.0f` rule,
//! - [`Real::offset_from_surface`], how far a new ray's origin moves off a surface, which is a
//!   property of the number format's spacing, not of the scene.
//!
//! All of it is deterministic: `sqrt` comes from `libm` (correctly rounded on every target),
//! nothing uses fused multiply-add, and the compiler does not contract `a * b + c`.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::hit_strategy::HitStrategy;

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
    /// The hit strategy a scene gets unless it asks for another: `f64` keeps the original
    /// program's arithmetic (and so its bytes), narrower formats need the robust one.
    const DEFAULT_HIT_STRATEGY: HitStrategy;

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
}

/// Wächter and Binder's constants: below `ORIGIN` in magnitude, coordinates are moved by
/// `FLOAT_SCALE * n` (ULP steps are too small near zero); elsewhere by `INT_SCALE * n` ULPs.
const ORIGIN: f64 = 1.0 / 32.0;

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const NAME: &'static str = "f64";
    const DEFAULT_HIT_STRATEGY: HitStrategy = HitStrategy::Original;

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
        libm::sqrt(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn quantise(self) -> u8 {
        let rounded = libm::rint(255.0 * self);
        if rounded < 0.0 {
            0
        } else if rounded > 255.0 {
            255
        } else {
            // In 0..=255 and integral (NaN fails both tests above and `as` maps it to 0).
            rounded as u8
        }
    }
    #[inline]
    fn offset_from_surface(self, normal: Self) -> Self {
        // The paper's constants are for f32; for f64 the integer step stays 256 ULPs and
        // the near-zero step shrinks by the ratio of the two formats' epsilons (2^-29).
        const FLOAT_SCALE: f64 = 1.0 / 65536.0 / 536_870_912.0;
        const INT_SCALE: f64 = 256.0;
        if libm::fabs(self) < ORIGIN {
            return self + FLOAT_SCALE * normal;
        }
        // `as` saturates, so a huge or NaN normal cannot overflow here.
        let steps = (INT_SCALE * normal) as i64;
        let bits = self.to_bits() as i64;
        let moved = if self < 0.0 {
            bits.wrapping_sub(steps)
        } else {
            bits.wrapping_add(steps)
        };
        f64::from_bits(moved as u64)
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const NAME: &'static str = "f32";
    const DEFAULT_HIT_STRATEGY: HitStrategy = HitStrategy::Robust;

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
        libm::sqrtf(self)
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn quantise(self) -> u8 {
        let rounded = libm::rintf(255.0 * self);
        if rounded < 0.0 {
            0
        } else if rounded > 255.0 {
            255
        } else {
            rounded as u8
        }
    }
    #[inline]
    fn offset_from_surface(self, normal: Self) -> Self {
        const FLOAT_SCALE: f32 = 1.0 / 65536.0;
        const INT_SCALE: f32 = 256.0;
        if libm::fabsf(self) < ORIGIN as f32 {
            return self + FLOAT_SCALE * normal;
        }
        let steps = (INT_SCALE * normal) as i32;
        let bits = self.to_bits() as i32;
        let moved = if self < 0.0 {
            bits.wrapping_sub(steps)
        } else {
            bits.wrapping_add(steps)
        };
        f32::from_bits(moved as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }
}
