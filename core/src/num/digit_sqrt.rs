//! `f32`'s square root digit by digit, in integers: the compact software square root
//! (part of feature `compact`) for parts without an FPU, where flash is short.
//!
//! libm's `sqrtf` starts from a 256-byte table and refines with 64-bit products (a runtime
//! routine on a 32-bit core without them); this is the classic restoring method (fdlibm's
//! `e_sqrtf.c`): one bit of the root per step, 25 steps, then the rounding bit from the
//! remainder. Both are correctly rounded (round to nearest, ties to even), so the results
//! are the same bits, special values included; the tests compare the two.

/// The correctly rounded square root of `x`, as libm's `sqrtf` returns it: `±0` and `+inf`
/// as they are, `NaN` (`f32::NAN`) for a NaN or a negative number.
#[inline(never)]
pub(crate) fn sqrtf(x: f32) -> f32 {
    const EXPONENT: u32 = 0x7f80_0000;
    const IMPLICIT: u32 = 0x0080_0000;
    let bits = x.to_bits();
    if bits << 1 == 0 || bits == EXPONENT {
        return x; // +-0 and +inf
    }
    if bits > EXPONENT {
        return f32::NAN; // NaN, or a negative number (its sign bit makes it larger)
    }
    // x = m * 2^(e - 23) with m in [2^23, 2^24).
    let (mut m, mut e) = match bits >> 23 {
        0 => {
            // Subnormal: shift the leading one up to the implicit bit.
            let shift = bits.leading_zeros() - 8;
            (bits << shift, 1 - shift as i32 - 127)
        }
        biased => ((bits & (IMPLICIT - 1)) | IMPLICIT, biased as i32 - 127),
    };
    // An even exponent, so that its half is exact: m in [2^23, 2^25).
    if e & 1 != 0 {
        m <<= 1;
    }
    e >>= 1;
    // One bit of the root a step, from 2^24 down: q is 2 sqrt(m / 2^23) * 2^23, s = 2q,
    // and m the remainder, doubled each step.
    // (`black_box` hides the step count, so the loop is not unrolled 25 times: a compact
    // routine is the point.)
    m <<= 1;
    let (mut q, mut s, mut bit) = (0u32, 0u32, core::hint::black_box(0x0100_0000u32));
    while bit != 0 {
        let t = s + bit;
        if t <= m {
            s = t + bit;
            m -= t;
            q += bit;
        }
        m <<= 1;
        bit >>= 1;
    }
    // The last bit of q is the first one below the root's; a non-zero remainder means the
    // root lies above q's halfway point only if that bit is set: round to nearest, even.
    if m != 0 {
        q += q & 1;
    }
    f32::from_bits(((q >> 1) + 0x3f00_0000).wrapping_add((e as u32) << 23))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same bits, or both NaN: libm's portable code returns `f32::NAN` for a NaN or a
    /// negative input, as `sqrtf` does, but on the host libm may use the CPU's instruction,
    /// whose NaNs keep the input's payload or sign.
    fn same(x: f32) {
        let (ours, libm) = (sqrtf(x), libm::sqrtf(x));
        let same = ours.to_bits() == libm.to_bits() || ours.is_nan() && libm.is_nan();
        assert!(
            same,
            "sqrt({x:e}) bits {:#x}: {ours:e} against libm's {libm:e}",
            x.to_bits()
        );
    }

    #[test]
    fn nan_is_the_portable_libms() {
        for x in [
            f32::NAN,
            -f32::NAN,
            f32::from_bits(0x7f80_0001),
            -1.0,
            f32::NEG_INFINITY,
        ] {
            assert_eq!(sqrtf(x).to_bits(), f32::NAN.to_bits());
        }
    }

    #[test]
    fn special_values_are_libms() {
        for x in [
            0.0,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -f32::NAN,
            f32::from_bits(0x7f80_0001), // a signalling NaN
            -1.0,
            -f32::MIN_POSITIVE,
            -f32::from_bits(1),
            f32::from_bits(1),
            f32::from_bits(0x007f_ffff),
            f32::MIN_POSITIVE,
            f32::MAX,
            1.0,
            2.0,
            4.0,
        ] {
            same(x);
        }
    }

    #[test]
    fn a_sample_of_every_binade_is_libms() {
        // Every 509th bit pattern of the whole range (8.4 million inputs: both signs, NaNs,
        // subnormals, every exponent), and every input of one binade near 1 that rounds
        // both ways.
        let mut bits = 0u32;
        while let Some(next) = bits.checked_add(509) {
            same(f32::from_bits(bits));
            bits = next;
        }
        for bits in 0x3f80_0000u32..0x3f80_0000 + (1 << 16) {
            same(f32::from_bits(bits));
        }
    }

    /// Every `f32` (minutes in release): `cargo test -p cardray-core --release --lib --
    /// --ignored every_f32`.
    #[test]
    #[ignore]
    fn every_f32_is_libms() {
        for bits in 0..=u32::MAX {
            same(f32::from_bits(bits));
        }
    }
}
