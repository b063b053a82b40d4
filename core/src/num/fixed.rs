//! Fixed-point number formats for parts without a floating-point unit.
//!
//! Two binary fixed-point formats implement [`Real`] with integer arithmetic only (no
//! `f32`/`f64` operation on the per-ray path), so a picture is the same on every target:
//!
//! - [`Q16_16`]: an `i32` counting units of 2^-16. Products go through `i64`.
//! - [`Q32_32`]: an `i64` counting units of 2^-32. Products go through `i128`.
//!
//! One macro generates both. Results beyond the range saturate to a *sticky* `±inf` (so
//! minray's `1e30`/`1e31` sentinels keep their order), every operation rounds to nearest,
//! `sqrt` is correctly rounded, and nothing panics or wraps. `docs/number-formats.md` gives
//! the rules one by one, with the measurements that chose the surface offsets.

use core::fmt;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::{Real, Vec3};

/// `atan(2^-i)` in units of 2^-32, for the CORDIC rotations of [`Real::sin_cos`].
const ATAN_Q32: [i64; 32] = [
    3_373_259_426,
    1_991_351_318,
    1_052_175_346,
    534_100_635,
    268_086_748,
    134_174_063,
    67_103_403,
    33_553_749,
    16_777_131,
    8_388_597,
    4_194_303,
    2_097_152,
    1_048_576,
    524_288,
    262_144,
    131_072,
    65_536,
    32_768,
    16_384,
    8_192,
    4_096,
    2_048,
    1_024,
    512,
    256,
    128,
    64,
    32,
    16,
    8,
    4,
    2,
];
/// The CORDIC gain's reciprocal, `prod 1/sqrt(1 + 2^-2i)` for 32 steps, in units of 2^-32.
const CORDIC_K_Q32: i64 = 2_608_131_496;
/// π, π/2 and 2π in units of 2^-32.
const PI_Q32: i64 = 13_493_037_705;
const HALF_PI_Q32: i64 = 6_746_518_852;
const TWO_PI_Q32: i64 = 26_986_075_409;

/// Sine and cosine of `angle` (units of 2^-32 radians), in units of 2^-32, by `steps`
/// CORDIC rotations (at most 32). Integer-only and deterministic; with 32 steps the error is
/// below 2^-28 (measured in `fixed`'s tests).
pub(crate) fn cordic_sin_cos_q32(angle: i64, steps: usize) -> (i64, i64) {
    // Reduce to (-π, π], then to [-π/2, π/2] with sin(π - a) = sin a, cos(π - a) = -cos a.
    let mut a = angle.rem_euclid(TWO_PI_Q32);
    if a > PI_Q32 {
        a -= TWO_PI_Q32;
    }
    let mut flip = false;
    if a > HALF_PI_Q32 {
        a = PI_Q32 - a;
        flip = true;
    } else if a < -HALF_PI_Q32 {
        a = -PI_Q32 - a;
        flip = true;
    }
    let (mut x, mut y, mut z) = (CORDIC_K_Q32, 0_i64, a);
    for (i, &step) in ATAN_Q32.iter().enumerate().take(steps) {
        let (dx, dy) = (y >> i, x >> i);
        if z >= 0 {
            x -= dx;
            y += dy;
            z -= step;
        } else {
            x += dx;
            y -= dy;
            z += step;
        }
    }
    (y, if flip { -x } else { x })
}

/// Generates a fixed-point format: `$raw` holds the value in units of 2^-`$frac`, `$wide` is
/// twice as wide (products), `$uwide` its unsigned twin (sums of squares).
macro_rules! fixed_format {
    (
        $(#[$meta:meta])*
        $name:ident, $raw:ty, $wide:ty, $uwide:ty, $frac:expr, $label:expr,
        max_distance: $max_distance:expr, min_radius: $min_radius:expr, offset_lsb: $offset:expr, offset_shift: $oshift:expr $(,)?
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
        pub struct $name($raw);

        impl $name {
            /// Fraction bits: the value is the raw integer times 2^-`FRAC_BITS`.
            pub const FRAC_BITS: u32 = $frac;
            /// `+inf`: every result above the range, and sticky (see `docs/number-formats.md`).
            pub const INFINITY: Self = Self(<$raw>::MAX);
            /// `-inf`.
            pub const NEG_INFINITY: Self = Self(-<$raw>::MAX);
            /// The largest finite value.
            pub const MAX: Self = Self(<$raw>::MAX - 1);
            /// The most negative finite value.
            pub const MIN: Self = Self(-(<$raw>::MAX - 1));
            /// The spacing of the format: one unit in the last place (2^-`FRAC_BITS`).
            pub const LSB: Self = Self(1);
            /// The step [`Real::offset_from_surface`] takes along a unit normal, in LSBs.
            pub const OFFSET_LSB: $raw = $offset;
            const ONE_RAW: $raw = 1 << $frac;
            const SCALE: f64 = (1_u64 << $frac) as f64;

            /// The value whose raw integer is `bits` (the most negative integer, which the
            /// format does not use, is read as `-inf`).
            pub const fn from_bits(bits: $raw) -> Self {
                if bits == <$raw>::MIN {
                    Self::NEG_INFINITY
                } else {
                    Self(bits)
                }
            }

            /// The raw integer: the value times 2^`FRAC_BITS`.
            pub const fn to_bits(self) -> $raw {
                self.0
            }

            /// The nearest value to `value`, ties to even; beyond the range `±inf`, NaN 0.
            /// A `const fn`, so scenes can be `static` in this format.
            pub const fn from_f64(value: f64) -> Self {
                if value.is_nan() {
                    return Self(0);
                }
                let scaled = value * Self::SCALE;
                let limit = <$raw>::MAX as f64;
                if scaled >= limit {
                    return Self::INFINITY;
                }
                if scaled <= -limit {
                    return Self::NEG_INFINITY;
                }
                // |scaled| < 2^(bits - 1): truncation fits, and the fraction is exact
                // (Sterbenz: `scaled` and its truncation are within 1 of each other).
                let t = scaled as $wide;
                let frac = scaled - t as f64;
                let r = if frac > 0.5 || (frac == 0.5 && t & 1 == 1) {
                    t + 1
                } else if frac < -0.5 || (frac == -0.5 && t & 1 == 1) {
                    t - 1
                } else {
                    t
                };
                Self::from_wide(r)
            }

            /// Whether this is `+inf` or `-inf`.
            #[inline]
            pub const fn is_infinite(self) -> bool {
                self.0.unsigned_abs() == <$raw>::MAX.unsigned_abs()
            }

            /// `±inf` with the sign of `negative`.
            #[inline]
            const fn signed_infinity(negative: bool) -> Self {
                if negative {
                    Self::NEG_INFINITY
                } else {
                    Self::INFINITY
                }
            }

            /// A wide integer clamped into the format: beyond the finite range is `±inf`.
            #[inline]
            const fn from_wide(v: $wide) -> Self {
                if v >= <$raw>::MAX as $wide {
                    Self::INFINITY
                } else if v <= -(<$raw>::MAX as $wide) {
                    Self::NEG_INFINITY
                } else {
                    // In range: the cast is exact.
                    Self(v as $raw)
                }
            }

            /// `n / 2^shift` rounded to nearest, ties to even (`shift < bits`).
            #[inline]
            const fn round_shift(n: $wide, shift: u32) -> $wide {
                if shift == 0 {
                    return n;
                }
                let q = n >> shift;
                let rem = n & ((1 << shift) - 1);
                let half = 1 << (shift - 1);
                if rem > half || (rem == half && q & 1 == 1) {
                    q + 1
                } else {
                    q
                }
            }

            /// `n / d` rounded to nearest, ties to even; `d != 0` and `n` well inside the
            /// wide range (so neither the quotient nor `2 * rem` can overflow).
            #[inline]
            fn div_round(n: $wide, d: $wide) -> $wide {
                let (Some(q), Some(rem)) = (n.checked_div(d), n.checked_rem(d)) else {
                    return 0; // unreachable: d != 0 and n > MIN
                };
                let twice = rem.unsigned_abs().wrapping_mul(2);
                let den = d.unsigned_abs();
                if twice > den || (twice == den && q & 1 == 1) {
                    // Away from zero, in the quotient's direction.
                    if (n < 0) == (d < 0) { q + 1 } else { q - 1 }
                } else {
                    q
                }
            }

            /// Sum of the components' squares, exactly, in units of 2^-(2 * `FRAC_BITS`).
            /// Each square is below 2^(2 * bits - 2), so three of them fit the unsigned wide
            /// type.
            #[inline]
            fn norm_squared_wide(v: &Vec3<Self>) -> $uwide {
                let sq = |c: Self| {
                    let w = c.0 as $wide;
                    w.wrapping_mul(w) as $uwide
                };
                sq(v.x).wrapping_add(sq(v.y)).wrapping_add(sq(v.z))
            }
        }

        #[cfg(feature = "fast-math")]
        impl $name {
            /// `1/sqrt` of a non-zero sum of squares `s`, as `(y, k)`: with `s << 2k` in
            /// `[2^(B-2), 2^B)` (B the wide type's bits) and `M` its top 32 bits read as a
            /// fraction in `[1/4, 1)`, `y` is `1/sqrt(M)` in units of 2^-30 and `m` is `M` in
            /// units of 2^-32. The start is the float bit trick done on the integer
            /// (log-linear, with the magic constant's bias); then `newton` steps
            /// `y = y (3 - M y^2) / 2`, each squaring the relative error (3.4 %, 0.17 %,
            /// 5e-6, ...).
            #[inline]
            fn inv_sqrt_normalised(s: $uwide, newton: u32) -> (u64, u64, u32) {
                let k = s.leading_zeros() / 2;
                let m = ((s << (2 * k)) >> (<$uwide>::BITS - 32)) as u64; // [2^30, 2^32)
                // log2(M) = log2_linear(m) - 32, so 1/sqrt(M) = 2^((32 - log2_linear(m)) / 2).
                let lz = m.leading_zeros();
                let e = i64::from(63 - lz);
                let frac = (((m << lz) << 1) >> 32) as i64;
                let log2 = (e << 32) | frac;
                // 1.5 * sigma in units of 2^-32 (0x5f37_5a86 = 1.5 * (127 - sigma) * 2^23).
                const BIAS: i64 = 290_210_511;
                let x = (((32_i64 << 32) - log2) >> 1) - BIAS; // in (-0.1, 1]: 2^x in (0.93, 2]
                let x = x.max(0);
                let ip = (x >> 32) as u32; // 0 or 1
                let fp = (x & 0xffff_ffff) as u64;
                // 2^x ~ 2^ip (1 + fp), in units of 2^-30.
                let mut y = (1_u64 << (30 + ip)) + ((fp << ip) >> 2);
                for _ in 0..newton {
                    // M y^2 in units of 2^-30: m y >> 32 is M y in 2^-30, times y >> 30.
                    let my2 = (((m * y) >> 32) * y) >> 30;
                    let three = 3_u64 << 30;
                    y = (y * (three.saturating_sub(my2) >> 1)) >> 30;
                }
                (y, m, k)
            }
        }

        #[cfg(feature = "fast-math")]
        impl super::fast::FastMath for $name {
            const FAST_NAME: &'static str = concat!("fast ", $label);

            fn fast_sqrt(self, newton: u32) -> Self {
                if self.0 <= 0 {
                    return Self(0);
                }
                if self.is_infinite() {
                    return self;
                }
                // sqrt(s) with s = raw << frac (as the exact root): sqrt(s) = sqrt(M) 2^(B/2 - k)
                // and sqrt(M) = M y. m y is sqrt(M) in units of 2^-62.
                let s = (self.0 as $uwide) << $frac;
                let (y, m, k) = Self::inv_sqrt_normalised(s, newton);
                let root = (m as $wide).wrapping_mul(y as $wide); // < 2^63
                let shift = 62 + k as i32 - (<$uwide>::BITS / 2) as i32;
                let r = if shift > 0 { Self::round_shift(root, shift as u32) } else { root << (-shift) as u32 };
                Self::from_wide(r)
            }

            fn fast_unit(v: Vec3<Self>, newton: u32) -> Vec3<Self> {
                if !v.is_finite() {
                    return Vec3::ZERO;
                }
                let s = Self::norm_squared_wide(&v);
                if s == 0 {
                    return Vec3::ZERO;
                }
                // 1/|v| = 1/sqrt(s 2^(-2 frac)) = y 2^(frac + k - B/2 - 30), so the unit
                // component in units of 2^-frac is c y 2^(frac + k - B/2 - 30); |c| y < 2^(B/2
                // - k + 31) fits the wide type.
                let (y, _, k) = Self::inv_sqrt_normalised(s, newton);
                let shift = 30 + (<$uwide>::BITS / 2) as i32 - $frac - k as i32;
                let scale = |c: Self| {
                    let p = (c.0 as $wide).wrapping_mul(y as $wide);
                    let r = if shift > 0 { Self::round_shift(p, shift as u32) } else { p << (-shift) as u32 };
                    Self::from_wide(r)
                };
                Vec3::new(scale(v.x), scale(v.y), scale(v.z))
            }

            fn fast_sin_cos(self) -> (Self, Self) {
                if self.is_infinite() {
                    return (Self(0), Self::ONE);
                }
                let angle = (i128::from(self.0) << (32 - $frac)) as i64;
                let (s, c) = cordic_sin_cos_q32(angle, 16);
                let back = |v: i64| Self::from_wide(Self::round_shift(v as $wide, 32 - $frac));
                (back(s), back(c))
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{}({})", stringify!($name), self.to_f64())
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                fmt::Display::fmt(&self.to_f64(), f)
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline]
            fn add(self, other: Self) -> Self {
                if self.is_infinite() || other.is_infinite() {
                    return if self.is_infinite() && other.is_infinite() && self != other {
                        Self(0) // inf - inf
                    } else if self.is_infinite() {
                        self
                    } else {
                        other
                    };
                }
                // Both finite: the saturated sum is at most one past the finite range.
                Self::from_bits(self.0.saturating_add(other.0))
            }
        }

        impl Sub for $name {
            type Output = Self;
            #[inline]
            fn sub(self, other: Self) -> Self {
                self + (-other)
            }
        }

        impl Neg for $name {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                // The raw value is never the most negative integer, so this is exact.
                Self(self.0.wrapping_neg())
            }
        }

        impl Mul for $name {
            type Output = Self;
            #[inline]
            fn mul(self, other: Self) -> Self {
                if self.is_infinite() || other.is_infinite() {
                    return if self.0 == 0 || other.0 == 0 {
                        Self(0)
                    } else {
                        Self::signed_infinity((self.0 < 0) != (other.0 < 0))
                    };
                }
                // Exact: both factors are below 2^(bits - 1) in magnitude.
                let p = (self.0 as $wide).wrapping_mul(other.0 as $wide);
                Self::from_wide((p + (1 << ($frac - 1))) >> $frac)
            }
        }

        impl Div for $name {
            type Output = Self;
            #[inline]
            fn div(self, other: Self) -> Self {
                if other.0 == 0 {
                    return if self.0 == 0 {
                        Self(0)
                    } else {
                        Self::signed_infinity(self.0 < 0)
                    };
                }
                if self.is_infinite() {
                    return if other.is_infinite() {
                        Self(0)
                    } else {
                        Self::signed_infinity((self.0 < 0) != (other.0 < 0))
                    };
                }
                if other.is_infinite() {
                    return Self(0);
                }
                // |n| < 2^(bits - 1 + frac), far inside the wide type.
                let n = (self.0 as $wide) << $frac;
                Self::from_wide(Self::div_round(n, other.0 as $wide))
            }
        }

        impl Real for $name {
            const ZERO: Self = Self(0);
            const ONE: Self = Self(Self::ONE_RAW);
            const NAME: &'static str = $label;
                    const MAX_DISTANCE: f64 = $max_distance;
            const MIN_RADIUS: f64 = $min_radius;

            #[inline]
            fn from_f64(value: f64) -> Self {
                Self::from_f64(value)
            }
            #[inline]
            fn from_i32(value: i32) -> Self {
                Self::from_wide((value as $wide) << $frac)
            }
            #[inline]
            fn to_f64(self) -> f64 {
                if self == Self::INFINITY {
                    f64::INFINITY
                } else if self == Self::NEG_INFINITY {
                    f64::NEG_INFINITY
                } else {
                    // Exact for Q16.16; for Q32.32 exact below 2^21 in magnitude.
                    self.0 as f64 / Self::SCALE
                }
            }
            #[inline]
            fn sqrt(self) -> Self {
                if self.0 <= 0 {
                    return Self(0); // no NaN: the square root of a negative number is 0
                }
                if self.is_infinite() {
                    return self;
                }
                // sqrt(raw * 2^frac) is the root in units of 2^-frac. `r` is the floor;
                // the root is nearer r + 1 iff n > r^2 + r (a tie would need n = r^2 + r
                // + 1/4).
                let n = (self.0 as $uwide) << $frac;
                let r = n.isqrt();
                let r = if n - r * r > r { r + 1 } else { r };
                Self(r as $raw)
            }
            #[inline]
            fn is_finite(self) -> bool {
                !self.is_infinite()
            }
            #[inline]
            fn ulp(self) -> Self {
                Self(1)
            }
            fn sin_cos(self) -> (Self, Self) {
                if self.is_infinite() {
                    return (Self(0), Self::ONE); // the angle of an infinity is taken as 0
                }
                // In units of 2^-32: |raw| * 2^(32 - frac) < 2^63, so the cast is exact.
                let angle = (i128::from(self.0) << (32 - $frac)) as i64;
                let (s, c) = cordic_sin_cos_q32(angle, 32);
                let back = |v: i64| Self::from_wide(Self::round_shift(v as $wide, 32 - $frac));
                (back(s), back(c))
            }
            #[inline]
            fn from_random_bits(bits: u32) -> Self {
                // The top `frac` bits: at most 1 - 2^-frac.
                Self((u64::from(bits) >> (32 - $frac)) as $raw)
            }
            #[inline]
            fn quantise(self) -> u8 {
                let n = Self::round_shift((self.0 as $wide).wrapping_mul(255), $frac);
                if n <= 0 {
                    0
                } else if n >= 255 {
                    255
                } else {
                    n as u8
                }
            }
            #[inline]
            fn offset_from_surface(self, normal: Self) -> Self {
                // OFFSET_LSB steps along a unit normal, plus a share of |self| (the error of a
                // hit point grows with its distance from where the ray started).
                let lsb = ($offset as $wide) + ((self.0.unsigned_abs() >> $oshift) as $wide);
                let step = Self::round_shift((normal.0 as $wide).wrapping_mul(lsb), $frac);
                self + Self::from_wide(step)
            }
            #[inline]
            fn dot(a: Vec3<Self>, b: Vec3<Self>) -> Self {
                if !(a.is_finite() && b.is_finite()) {
                    return a.x * b.x + a.y * b.y + a.z * b.z; // the sticky infinities' rules
                }
                // Each exact product is below 2^(2 bits - 2); once the sum saturates, one more
                // such term cannot bring it back into range, so saturating adds are exact
                // where it matters.
                let p = |x: Self, y: Self| (x.0 as $wide).wrapping_mul(y.0 as $wide);
                let sum = p(a.x, b.x).saturating_add(p(a.y, b.y)).saturating_add(p(a.z, b.z));
                Self::from_wide(sum.saturating_add(1 << ($frac - 1)) >> $frac)
            }
            fn unit_vector(v: Vec3<Self>) -> Vec3<Self> {
                if !v.is_finite() {
                    return Vec3::ZERO;
                }
                let s = Self::norm_squared_wide(&v);
                if s == 0 {
                    return Vec3::ZERO; // no direction (f64 would give NaN)
                }
                // Normalise by an even shift so the root has a full word of bits, then
                // divide each component by the length: c / |v| = (c << (frac + k)) / root.
                // |c| <= sqrt(s) < 2^(bits - k), so c << (frac + k) stays inside the wide
                // type.
                let shift = s.leading_zeros() & !1;
                let root = (s << shift).isqrt() as $wide;
                let k = shift / 2;
                let unit = |c: Self| {
                    Self::from_wide(Self::div_round((c.0 as $wide) << ($frac + k), root))
                };
                Vec3::new(unit(v.x), unit(v.y), unit(v.z))
            }
        }
    };
}

fixed_format!(
    /// Q16.16: a signed 32-bit integer counting 2^-16 (about 1.5e-5), range ±32768.
    ///
    /// The format for a part without an FPU (`docs/number-formats.md` gives the rules). Every
    /// product is one 32 x 32 -> 64-bit multiply (one `SMULL` on Cortex-M3/M4; on Cortex-M0,
    /// which has only a 32-bit `MULS`, a short software routine), every quotient a 64/32
    /// division (software on every Cortex-M).
    ///
    /// **Measured** (2026-12-12, `tests/fixed_point.rs`, against `f64`; integer-only, so the
    /// same on every target):
    ///
    /// | picture | PSNR | mean / max channel error | pixels off by > 2 |
    /// |---|---|---|---|
    /// | minray, card, 128 x 128, depth 3 | 52.0 dB | 0.018 / 68 | 0.09 % |
    /// | minray, listing, 128 x 128, depth 3 | 23.2 dB | 6.5 / 136 | 28 % |
    /// | lecture: sphere on a plane, point light, 96 x 96 | 53.0 dB | 0.15 / 5 | 0.8 % |
    ///
    /// The listing's figure is its sky: a ray that misses "hits" a light 10000 units behind
    /// the eye, and from there `|U|^2` (about 10^8) overflows, so the sky the glass and the
    /// mirror reflect differs. Use the card's constants, or Q32.32, for that picture.
    ///
    /// **Scene scales** (the listing's scene times 2^k): renders for k = -5 ..= 3 (card 36.7
    /// dB at worst, at k = -5), which is what the scene check accepts: distances up to
    /// [`Real::MAX_DISTANCE`] = 181 (the scene at k = 3 spans 178) and radii of spheres that
    /// start rays from [`Real::MIN_RADIUS`] = 1/64 (k = -5: 0.028). Beyond, unchecked, the
    /// pictures were garbage: k = 4 18.7 dB (overflow), k = -6 25 dB, k = -7 21 dB
    /// (self-intersection).
    ///
    /// ```
    /// use cardray::{Q16_16, Real};
    /// let x = Q16_16::from_f64(2.0);
    /// assert_eq!(x.sqrt().to_bits(), 92_682); // sqrt(2) * 65536 = 92681.9, correctly rounded
    /// assert_eq!(Q16_16::from_f64(1e30), Q16_16::INFINITY); // saturates ...
    /// assert_eq!(Q16_16::INFINITY + Q16_16::from_f64(-5.0), Q16_16::INFINITY); // ... stickily
    /// assert_eq!(x / Q16_16::ZERO, Q16_16::INFINITY); // no panic
    /// ```
    Q16_16, i32, i64, u64, 16, "Q16.16",
    max_distance: 181.0,
    min_radius: 1.0 / 64.0,
    offset_lsb: 32,
    offset_shift: 12,
);

fixed_format!(
    /// Q32.32: a signed 64-bit integer counting 2^-32 (about 2.3e-10), range ±2^31.
    ///
    /// Products need 64 x 64 -> 128-bit multiplies and quotients 128/64 divisions: software
    /// routines on every 32-bit part, several times the cost of Q16.16 (on x86_64, 1.45 times
    /// Q16.16's instructions per pixel).
    ///
    /// **Measured** (2026-12-12, as for [`Q16_16`]):
    ///
    /// | picture | PSNR | mean / max channel error | pixels off by > 2 |
    /// |---|---|---|---|
    /// | minray, card, 128 x 128, depth 3 | 95.0 dB | 0.00002 / 1 | 0 |
    /// | minray, listing, 128 x 128, depth 3 | 72.0 dB | 0.004 / 2 | 0 |
    /// | lecture: sphere on a plane, point light, 96 x 96 | 58.6 dB | 0.09 / 1 | 0 |
    ///
    /// **Scene scales**: renders for k = -12 ..= 11 (card 46.1 dB at worst, listing 30.5 dB
    /// at k = -2, where `f32` gives 25.5 dB: the sky quirk's knife edge), which is what the
    /// scene check accepts: distances up to 46 340 (the scene at k = 11 spans 45 600) and
    /// radii from 1/8192 (k = -12: 0.00022). Unchecked, k = 12 gave 18.7 dB.
    Q32_32, i64, i128, u128, 32, "Q32.32",
    max_distance: 46_340.0,
    min_radius: 1.0 / 8192.0,
    offset_lsb: 4096,
    offset_shift: 28,
);

#[cfg(test)]
mod tests {
    use super::*;

    type Q = Q16_16;

    fn q(v: f64) -> Q {
        Q::from_f64(v)
    }

    #[test]
    fn conversions_round_to_nearest_and_saturate() {
        assert_eq!(q(1.5).to_bits(), 0x1_8000);
        assert_eq!(q(-1.5).to_bits(), -0x1_8000);
        // Ties to even: half an LSB rounds to 0, one and a half to 2.
        assert_eq!(q(0.5 / 65536.0).to_bits(), 0);
        assert_eq!(q(1.5 / 65536.0).to_bits(), 2);
        assert_eq!(q(-1.5 / 65536.0).to_bits(), -2);
        assert_eq!(q(0.1).to_bits(), 6554); // 6553.6
        assert_eq!(q(1e30), Q::INFINITY);
        assert_eq!(q(-1e30), Q::NEG_INFINITY);
        assert_eq!(q(f64::INFINITY), Q::INFINITY);
        assert_eq!(q(f64::NAN), Q::ZERO);
        assert_eq!(q(32767.0).to_f64(), 32767.0);
        assert_eq!(q(32768.0), Q::INFINITY);
        assert_eq!(Q::INFINITY.to_f64(), f64::INFINITY);
        assert_eq!(Q::from_i32(-7).to_f64(), -7.0);
        assert_eq!(Q::from_i32(40_000), Q::INFINITY);
        assert_eq!(Q::from_bits(i32::MIN), Q::NEG_INFINITY);
        assert_eq!(Q32_32::from_f64(0.1).to_bits(), 429_496_730);
        assert_eq!(Q32_32::from_f64(1e10), Q32_32::INFINITY);
        assert_eq!(Q32_32::from_i32(i32::MAX).to_f64(), 2_147_483_647.0);
        assert_eq!(Q32_32::from_i32(i32::MIN), Q32_32::NEG_INFINITY); // -2^31 is the limit
        assert_eq!(Q32_32::from_f64(-2_147_483_648.0), Q32_32::NEG_INFINITY);
        // Scene constants as `static`s.
        static HALF: Q16_16 = Q16_16::from_f64(0.5);
        assert_eq!(HALF.to_bits(), 0x8000);
    }

    #[test]
    fn arithmetic_rounds_and_saturates_without_panics() {
        assert_eq!(q(1.5) + q(2.25), q(3.75));
        assert_eq!(q(1.5) - q(2.25), q(-0.75));
        assert_eq!(q(1.5) * q(-2.5), q(-3.75));
        assert_eq!(q(1.0) / q(3.0), Q::from_bits(21845)); // 21845.33
        assert_eq!(q(2.0) / q(3.0), Q::from_bits(43691)); // 43690.67
        assert_eq!(q(-2.0) / q(3.0), Q::from_bits(-43691));
        // A product of two LSBs is a quarter LSB: 0.
        assert_eq!(Q::LSB * Q::LSB, Q::ZERO);
        assert_eq!(q(200.0) * q(200.0), Q::INFINITY);
        assert_eq!(q(-200.0) * q(200.0), Q::NEG_INFINITY);
        assert_eq!(Q::MAX + Q::LSB, Q::INFINITY);
        assert_eq!(Q::MIN - Q::LSB, Q::NEG_INFINITY);
        assert_eq!(Q::MIN - Q::MAX, Q::NEG_INFINITY);
        assert_eq!(-Q::NEG_INFINITY, Q::INFINITY);
        // Division by zero saturates; the indeterminate forms are 0.
        assert_eq!(q(3.0) / Q::ZERO, Q::INFINITY);
        assert_eq!(q(-3.0) / Q::ZERO, Q::NEG_INFINITY);
        assert_eq!(Q::ZERO / Q::ZERO, Q::ZERO);
        assert_eq!(Q::INFINITY - Q::INFINITY, Q::ZERO);
        assert_eq!(Q::INFINITY * Q::ZERO, Q::ZERO);
        assert_eq!(Q::INFINITY / Q::INFINITY, Q::ZERO);
        assert_eq!(q(5.0) / Q::INFINITY, Q::ZERO);
        assert_eq!(q(1e-3) / q(1e-4), Q::from_bits(617_911)); // 66 / 7 LSBs = 9.4286
        assert!(!Q::INFINITY.is_finite() && !Q::NEG_INFINITY.is_finite() && Q::MAX.is_finite());
        // Extremes of every operation, in debug builds too (overflow checks on).
        let extremes = [
            Q::NEG_INFINITY,
            Q::MIN,
            q(-1.0),
            Q::ZERO,
            Q::LSB,
            q(1.0),
            Q::MAX,
            Q::INFINITY,
        ];
        for &a in &extremes {
            for &b in &extremes {
                let _ = (a + b, a - b, a * b, a / b, -a, a.sqrt(), a.quantise());
                let _ = (
                    a.offset_from_surface(b),
                    a.sin_cos(),
                    Q::unit_vector(Vec3::new(a, b, a)),
                );
            }
        }
        let wide = [
            Q32_32::NEG_INFINITY,
            Q32_32::MIN,
            Q32_32::ZERO,
            Q32_32::MAX,
            Q32_32::INFINITY,
        ];
        for &a in &wide {
            for &b in &wide {
                let _ = (a + b, a - b, a * b, a / b, -a, a.sqrt(), a.quantise());
                let _ = (
                    a.offset_from_surface(b),
                    a.sin_cos(),
                    Q32_32::unit_vector(Vec3::new(a, b, a)),
                );
            }
        }
    }

    #[test]
    fn sqrt_is_correctly_rounded() {
        // Against f64's correctly rounded root of the exact value, on a spread of raw values
        // (f64 has room for the extra bits: the result needs 24, f64 gives 53).
        let mut raw: i64 = 1;
        while raw < i64::from(i32::MAX - 1) {
            for r in [raw, raw + 1, raw * 3 / 2] {
                let Ok(r) = i32::try_from(r) else { continue };
                let x = Q::from_bits(r);
                let want = libm::rint(libm::sqrt(f64::from(r) / 65536.0) * 65536.0);
                assert_eq!(f64::from(x.sqrt().to_bits()), want, "sqrt of raw {r}");
            }
            raw = raw * 5 / 4 + 1;
        }
        assert_eq!(q(2.0).sqrt().to_bits(), 92682); // 92681.9
        assert_eq!(q(-4.0).sqrt(), Q::ZERO);
        assert_eq!(Q::INFINITY.sqrt(), Q::INFINITY);
        assert_eq!(Q32_32::from_f64(2.0).sqrt().to_bits(), 6_074_001_000); // 6074000999.95
    }

    #[test]
    fn quantise_follows_printf_rounding() {
        // 255 * v on exact halves: 0.5 -> 127.5 -> 128, and 2.5/255 (not exact in Q16.16).
        assert_eq!(q(0.5).quantise(), 128);
        assert_eq!(q(-0.3).quantise(), 0);
        assert_eq!(q(7.0).quantise(), 255);
        assert_eq!(Q::INFINITY.quantise(), 255);
        assert_eq!(Q::NEG_INFINITY.quantise(), 0);
        // Every value from 0 to 1 against f64's rint of the (exact) product.
        for raw in 0..=65536 {
            let v = Q::from_bits(raw);
            let want = libm::rint(255.0 * v.to_f64()).clamp(0.0, 255.0) as u8;
            assert_eq!(v.quantise(), want, "raw {raw}");
        }
    }

    #[test]
    fn cordic_is_within_2_to_the_minus_28() {
        let mut worst: f64 = 0.0;
        for i in -2000..=2000 {
            let a = f64::from(i) * 0.005; // -10 .. 10 radians
            let (s, c) = cordic_sin_cos_q32((a * 4_294_967_296.0) as i64, 32);
            let (s, c) = (s as f64 / 4_294_967_296.0, c as f64 / 4_294_967_296.0);
            let err = libm::fabs(s - libm::sin(a)).max(libm::fabs(c - libm::cos(a)));
            worst = worst.max(err);
        }
        assert!(worst < 1.0 / 268_435_456.0, "worst {worst}");
        let (s, c) = q(core::f64::consts::FRAC_PI_6).sin_cos();
        assert_eq!((s, c.to_bits()), (q(0.5), 56756)); // cos 30 deg = 0.866025 * 65536
    }

    #[test]
    fn unit_vectors_are_exact_to_an_lsb_and_do_not_overflow() {
        // A camera ray of a 512-pixel picture: v.v is about 1.5e6, beyond Q16.16's range.
        for v in [
            (-256.0, 1154.7, 256.0),
            (3.0, 4.0, 0.0),
            (1e-3, -2e-3, 2e-3),
            (30000.0, -30000.0, 1.0),
        ] {
            let u = Q::unit_vector(Vec3::new(q(v.0), q(v.1), q(v.2)));
            let (x, y, z) = (q(v.0).to_f64(), q(v.1).to_f64(), q(v.2).to_f64());
            let len = libm::sqrt(x * x + y * y + z * z);
            for (got, c) in [(u.x, x), (u.y, y), (u.z, z)] {
                let want = c / len;
                assert!(
                    libm::fabs(got.to_f64() - want) <= 0.51 / 65536.0,
                    "{v:?}: {u:?}"
                );
            }
        }
        assert_eq!(Q::unit_vector(Vec3::ZERO), Vec3::ZERO);
        let u = Q32_32::unit_vector(Vec3::new(
            Q32_32::from_f64(3.0),
            Q32_32::ZERO,
            Q32_32::from_f64(-4.0),
        ));
        assert_eq!(
            (u.x.to_f64(), u.z.to_f64()),
            (0.6000000000931323, -0.8000000000465661)
        );
    }

    #[test]
    fn offset_moves_a_few_lsb_plus_a_share_of_the_coordinate() {
        // 32 LSBs along a unit normal near the origin, plus |p| / 2^12 LSBs further out.
        assert_eq!(Q::ZERO.offset_from_surface(Q::ONE).to_bits(), 32);
        assert_eq!(Q::ZERO.offset_from_surface(-Q::ONE).to_bits(), -32);
        assert_eq!(q(0.5).offset_from_surface(q(0.5)).to_bits(), 0x8000 + 20); // (32 + 8) / 2
        assert_eq!(
            q(-64.0).offset_from_surface(Q::ONE).to_bits(),
            -64 * 65536 + 32 + 1024
        );
        assert_eq!(q(3.0).offset_from_surface(Q::ZERO), q(3.0));
        assert_eq!(Q::INFINITY.offset_from_surface(-Q::ONE), Q::INFINITY);
        assert_eq!(
            Q32_32::ZERO.offset_from_surface(Q32_32::ONE).to_bits(),
            4096
        );
    }

    #[test]
    fn random_bits_stay_below_one() {
        assert_eq!(Q::from_random_bits(u32::MAX).to_bits(), 65535);
        assert_eq!(Q::from_random_bits(1 << 31), q(0.5));
        assert_eq!(Q32_32::from_random_bits(u32::MAX).to_bits(), 4_294_967_295);
    }
}
