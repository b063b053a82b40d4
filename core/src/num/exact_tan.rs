//! A correctly rounded `tan` for the camera, in double-double arithmetic.
//!
//! minray's camera needs one transcendental value per picture, `tan(AOV/2)`. The C library's
//! `tan` and the `libm` crate's disagree by one ULP for some angles (64, 76, 78 and 122
//! degrees among them), which moves every camera ray and can flip a pixel; glibc's is
//! correctly rounded at the angles we compare against, so the camera computes the correctly
//! rounded value itself. Method: `sin` and `cos` by their Taylor series in double-double
//! (about 106 bits; no range reduction is needed below π/2), their quotient, one final
//! rounding; products by Dekker's splitting, so targets without FMA get the same bits.

/// An unevaluated sum `hi + lo` with `|lo| <= ulp(hi) / 2`.
#[derive(Clone, Copy, Debug)]
struct DoubleDouble {
    hi: f64,
    lo: f64,
}

/// `a + b` exactly, as a double-double (Knuth's two-sum).
fn two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    let bb = s - a;
    DoubleDouble {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

/// `a + b` exactly when `|a| >= |b|` (Dekker's fast two-sum).
fn fast_two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    DoubleDouble {
        hi: s,
        lo: b - (s - a),
    }
}

/// `a` split into two halves of 26 bits each, so their products are exact.
fn split(a: f64) -> (f64, f64) {
    const SPLITTER: f64 = 134_217_729.0; // 2^27 + 1
    let t = SPLITTER * a;
    let hi = t - (t - a);
    (hi, a - hi)
}

/// `a * b` exactly, as a double-double (Dekker's product).
fn two_product(a: f64, b: f64) -> DoubleDouble {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    DoubleDouble {
        hi: p,
        lo: ((ah * bh - p) + ah * bl + al * bh) + al * bl,
    }
}

impl DoubleDouble {
    const fn from_f64(v: f64) -> Self {
        Self { hi: v, lo: 0.0 }
    }

    fn add(self, other: Self) -> Self {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let s = fast_two_sum(s.hi, s.lo + t.hi);
        fast_two_sum(s.hi, s.lo + t.lo)
    }

    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn mul(self, other: Self) -> Self {
        let p = two_product(self.hi, other.hi);
        fast_two_sum(p.hi, p.lo + (self.hi * other.lo + self.lo * other.hi))
    }

    fn div(self, other: Self) -> Self {
        // Long division: three quotient digits, each correcting the remainder of the last.
        let q1 = self.hi / other.hi;
        let r = self.add(other.mul(Self::from_f64(q1)).neg());
        let q2 = r.hi / other.hi;
        let r = r.add(other.mul(Self::from_f64(q2)).neg());
        let q3 = r.hi / other.hi;
        fast_two_sum(q1, q2).add(Self::from_f64(q3))
    }

    fn div_f64(self, d: f64) -> Self {
        self.div(Self::from_f64(d))
    }
}

/// `tan(x)` rounded correctly to the nearest `f64`, for `0 <= x <= 1.6`.
///
/// Returns `None` outside that range (the camera never needs it: the angle of view is
/// checked to lie strictly between 0 and 180 degrees).
pub(crate) fn tan_correctly_rounded(x: f64) -> Option<f64> {
    if !(0.0..=1.6).contains(&x) {
        return None;
    }
    let x_dd = DoubleDouble::from_f64(x);
    let x2 = x_dd.mul(x_dd);
    // sin x = x - x^3/3! + ...,  cos x = 1 - x^2/2! + ...; at x = 1.6 the terms fall below
    // 2^-110 of the sum by the 40th power, so 24 pairs of terms are ample.
    let mut sin = x_dd;
    let mut cos = DoubleDouble::from_f64(1.0);
    let mut sin_term = x_dd;
    let mut cos_term = DoubleDouble::from_f64(1.0);
    for k in 1..=24_u32 {
        let n = f64::from(2 * k);
        cos_term = cos_term.mul(x2).div_f64((n - 1.0) * n).neg();
        sin_term = sin_term.mul(x2).div_f64(n * (n + 1.0)).neg();
        cos = cos.add(cos_term);
        sin = sin.add(sin_term);
    }
    let tan = sin.div(cos);
    // `fast_two_sum` left `hi` as the nearest double to `hi + lo`.
    Some(tan.hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        assert_eq!(tan_correctly_rounded(0.0), Some(0.0));
        // tan(pi/4) where pi/4 is the double nearest: 0.9999999999999999 (0x3FEFFFFFFFFFFFFF).
        assert_eq!(
            tan_correctly_rounded(core::f64::consts::FRAC_PI_4),
            Some(0.999_999_999_999_999_9)
        );
        assert_eq!(tan_correctly_rounded(-0.1), None);
        assert_eq!(tan_correctly_rounded(2.0), None);
    }

    #[test]
    fn within_one_ulp_of_libm() {
        for i in 1..=1570 {
            let x = f64::from(i) / 1000.0;
            let ours = tan_correctly_rounded(x).unwrap_or(f64::NAN);
            let theirs = libm::tan(x);
            let ulp = f64::from_bits(theirs.to_bits() + 1) - theirs;
            assert!((ours - theirs).abs() <= ulp, "x = {x}: {ours} vs {theirs}");
        }
    }
}
