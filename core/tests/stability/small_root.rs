//! The small root cancels in `-b ± sqrt(disc)`; `solve_quadratic`'s stable form does not.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::Real;
use cardray::shapes::solve_quadratic;

use super::helpers::*;

/// The largest relative error of the small root of `a (t - s)(t - l)` with `l / s` within
/// 10 % of `ratio`, over 64 random `a`, `s` (in `[0.5, 2)`), for the textbook
/// `(-b' - sqrt(b'^2 - ac)) / a` and for [`solve_quadratic`], the coefficients rounded to
/// `R`. The error is against the exact roots of the rounded coefficients (computed in f64
/// for f32 and from the exact `s` for f64, whose coefficient rounding alone moves the
/// small root by about 1e-16).
fn small_root<R: Real>(ratio: f64) -> (f64, f64) {
    let (mut naive, mut stable) = (0.0_f64, 0.0_f64);
    let mut rng = Rng(ratio.to_bits());
    for _ in 0..64 {
        let small = rng.range(0.5, 2.0);
        let large = small * ratio * rng.range(0.9, 1.1);
        let scale = rng.range(0.5, 2.0);
        let (a, half_b, c) = (
            R::from_f64(scale),
            R::from_f64(-scale * (small + large) / 2.0),
            R::from_f64(scale * small * large),
        );
        // The small root of the rounded coefficients: exact enough in f64 for f32 inputs.
        let small = if R::NAME == "f32" {
            let (a, b, c) = (a.to_f64(), half_b.to_f64(), c.to_f64());
            c / (-b + (b * b - a * c).sqrt())
        } else {
            small
        };
        let textbook = (-half_b - (half_b * half_b - a * c).sqrt()) / a;
        let rel = |t: R| ((t.to_f64() - small) / small).abs();
        naive = naive.max(rel(textbook));
        let (t0, _) = solve_quadratic(a, half_b, c).expect("two real roots");
        stable = stable.max(rel(t0));
    }
    (naive, stable)
}

#[test]
fn small_root_cancels_in_the_textbook_formula_not_in_the_stable_one() {
    // Largest relative error of the small root over 64 random quadratics per ratio of the
    // roots (measured 2026-12-12):
    //
    // | ratio | 1e2 | 1e4 | 1e5 | 1e6 | 1e8 | 1e9 .. 1e16 | 1e12 | 1e14 | 1e16 |
    // |---|---|---|---|---|---|---|---|---|---|
    // | f32 naive | 4.3e-6 | 3.3e-4 | 4.2e-3 | 3.6e-2 | 3.7 | 1.0 (all digits) | 1.0 | 1.0 | 1.0 |
    // | f32 solve_quadratic | 8e-8 | 1e-7 | 1.2e-7 | 9e-8 | 9e-8 | <= 5.5e-8 | | | |
    // | f64 naive | 7e-15 | 6e-13 | 8e-12 | 8e-11 | 6e-9 | | 6.6e-5 | 8.7e-3 | 0.66 |
    // | f64 solve_quadratic | 3e-16 | 4e-16 | 3e-16 | 3e-16 | 3e-16 | | 3e-16 | 3e-16 | 4.2e-16 |
    //
    // Naive loses more than 1e-3 from ratio 1e5 (f32) and 1e14 (f64); the stable form holds
    // to 1 ULP at every ratio up to 1e16.
    for k in 1..=16 {
        let ratio = pow10(k);
        let (n32, s32) = small_root::<f32>(ratio);
        let (n64, s64) = small_root::<f64>(ratio);
        assert!(
            s32 <= 2.0 * f64::from(f32::EPSILON),
            "f32 stable at 1e{k}: {s32}"
        );
        assert!(s64 <= 4.0 * f64::EPSILON, "f64 stable at 1e{k}: {s64}");
        assert_eq!(n32 > 1e-3, k >= 5, "f32 naive at 1e{k}: {n32}");
        assert_eq!(n64 > 1e-3, k >= 14, "f64 naive at 1e{k}: {n64}");
        if k >= 9 {
            assert!(n32 >= 0.99, "f32 naive at 1e{k} keeps a digit: {n32}");
        }
    }
}

pub(crate) fn print_table() {
    println!("## 2. small root, relative error");
    for k in 1..=16 {
        let ratio = pow10(k);
        let (n32, s32) = small_root::<f32>(ratio);
        let (n64, s64) = small_root::<f64>(ratio);
        println!(
            "ratio 1e{k:2}: f32 naive {n32:9.2e} stable {s32:9.2e}   f64 naive {n64:9.2e} stable {s64:9.2e}"
        );
    }
}
