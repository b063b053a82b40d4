//! Self-intersection (shadow acne): fixed epsilons against the offset strategy, in
//! shadow rays and in pictures, per format and with distance.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::output::Difference;
use cardray::{Q16_16, Q32_32, Real, Rgb8, Vec3, minray};

use super::common;
use super::helpers::*;

/// Shadow rays that hit their own sphere, of all shadow rays with `N.L > 0`, from points of
/// a sphere of radius 0.9 at `distance` from the eye (the listing's glass sphere at
/// distance 6): eye rays on a 24 x 24 grid over the sphere, 64 lamp directions each.
///
/// `Original` starts the shadow ray at the hit point and relies on the constant set's
/// epsilons (the listing); `Robust` is cardray's default for narrow formats: stable roots
/// and the origin moved off the surface by [`Real::offset_from_surface`].
pub(crate) fn self_hits<R: Real>(
    h: minray::HitStrategy,
    variant: minray::Variant,
    distance: f64,
    radius: f64,
) -> (usize, usize) {
    let centre64 = Vec3::new(0.0, distance, 0.5 * distance / 6.0);
    let sphere = minray_sphere::<R>(centre64, radius);
    let centre = sphere.centre;
    let (u, w) = frame(centre64.unit());
    let lamps = common::fibonacci(64);
    let (mut bad, mut total) = (0, 0);
    let n = 24;
    for i in 0..n {
        for j in 0..n {
            let a = -1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
            let b = -1.0 + 2.0 * (j as f64 + 0.5) / n as f64;
            if a * a + b * b > 0.95 * 0.95 {
                continue;
            }
            let aim = centre64 + u * (a * radius) + w * (b * radius);
            let dir = Vec3::<R>::from_f64(aim).unit();
            let Some(t) = minray_hits(&sphere, Vec3::ZERO, dir, variant, h) else {
                continue;
            };
            // As minray's trace: the point, the normal towards the centre flipped to face
            // the eye, and the shadow ray's origin.
            let point = Vec3::ZERO.add_scaled(t, dir);
            let mut normal = (centre - point).unit();
            if -dir.dot(normal) < R::ZERO {
                normal = normal.negated();
            }
            let origin = match h {
                minray::HitStrategy::Original => point,
                minray::HitStrategy::Robust => offset(point, normal),
            };
            for l in &lamps {
                let lamp = Vec3::<R>::from_f64(centre64 + *l * (radius * 20.0));
                let towards = (lamp - origin).unit();
                if !(normal.dot(towards) > R::ZERO) {
                    continue;
                }
                total += 1;
                // Shadowed by itself: its own root lies before the lamp (the listing's
                // "sky" root 10000 away does not count: the lamp is nearer).
                let to_lamp = (lamp - origin).length();
                bad += usize::from(
                    minray_hits(&sphere, origin, towards, variant, h).is_some_and(|u| u < to_lamp),
                );
            }
        }
    }
    (bad, total)
}

fn minray_picture<R: Real>(
    size: u32,
    variant: minray::Variant,
    h: minray::HitStrategy,
) -> Vec<Rgb8> {
    let spheres: Vec<minray::Sphere<R>> = common::LISTING
        .iter()
        .map(minray::Sphere::from_f64)
        .collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(common::AMBIENT), 25.0);
    let settings = minray::Settings {
        hit_strategy: h,
        ..minray::Settings::square::<R>(size, 3, variant)
    };
    common::pixels(&minray::Renderer::new(&scene, &settings).unwrap())
}

/// Pixels of the listing's scene (`size` x `size`, depth 3) more than 2 off the f64
/// picture (original arithmetic, the byte-identical one).
fn picture_acne<R: Real>(size: u32, variant: minray::Variant, h: minray::HitStrategy) -> u64 {
    let reference = minray_picture::<f64>(size, variant, minray::HitStrategy::Original);
    Difference::of(&minray_picture::<R>(size, variant, h), &reference)
        .unwrap()
        .pixels_off_by_more_than(2)
}

#[test]
fn shadow_acne_fixed_epsilons_fail_the_offset_holds_in_every_format() {
    // Shadow rays (N.L > 0) from points of the listing's glass sphere (radius 0.9, 6 away)
    // that find the sphere itself before the lamp (measured 2026-12-12, of 12160):
    //
    // | constants, arithmetic | f64 | f32 | Q16.16 | Q32.32 |
    // |---|---|---|---|---|
    // | listing epsilons (1e-5), original | 0 | 858 (7.1 %) | 5976 (49 %) | 3 (0.02 %) |
    // | card epsilons (1e-7), original | 0 | 6003 (49 %) | 6421 (53 %) | 99 (0.8 %) |
    // | robust (stable roots + offset), either set | 0 | 0 | 0 | 0 |
    type Run = fn(minray::HitStrategy, minray::Variant) -> (usize, usize);
    let formats: [(&str, Run); 4] = [
        ("f64", |h, v| self_hits::<f64>(h, v, 6.0, 0.9)),
        ("f32", |h, v| self_hits::<f32>(h, v, 6.0, 0.9)),
        ("Q16.16", |h, v| self_hits::<Q16_16>(h, v, 6.0, 0.9)),
        ("Q32.32", |h, v| self_hits::<Q32_32>(h, v, 6.0, 0.9)),
    ];
    // Least failure rate of the epsilons, per format: (listing, card).
    let naive_least = [(0.0, 0.0), (0.05, 0.4), (0.4, 0.4), (1e-4, 5e-3)];
    for ((name, run), (listing, card)) in formats.iter().zip(naive_least) {
        for variant in [minray::Variant::Listing, minray::Variant::Card] {
            let (bad, total) = run(minray::HitStrategy::Robust, variant);
            assert!(
                total > 12000 && bad == 0,
                "{name} robust {variant:?}: {bad}/{total}"
            );
            let (bad, total) = run(minray::HitStrategy::Original, variant);
            let least = if variant == minray::Variant::Listing {
                listing
            } else {
                card
            };
            if least == 0.0 {
                assert_eq!(bad, 0, "{name} original {variant:?}");
            } else {
                assert!(
                    share(bad, total) > least,
                    "{name} original {variant:?}: {bad}/{total}"
                );
            }
        }
    }
}

#[test]
fn shadow_acne_in_pictures_per_format() {
    // The listing's scene, 64 x 64, depth 3, card constants: pixels more than 2 off the f64
    // picture of the original arithmetic (measured 2026-12-12, of 4096). At 512 x 512 in f32,
    // tests/golden.rs measures 109 914 (42 %) against 10 (0.004 %).
    //
    // | arithmetic | f64 | f32 | Q16.16 | Q32.32 |
    // |---|---|---|---|---|
    // | original (epsilons) | 0 | 1701 (42 %) | 2003 (49 %) | 1 |
    // | robust | 0 | 0 | 2 | 0 |
    //
    // (In the listing's constants the robust pictures still differ on 178 (f32) and 1144
    // (Q16.16) pixels: its "sky", not acne; see README "Precision" and tests/fixed_point.rs.)
    let card = minray::Variant::Card;
    assert!(picture_acne::<f32>(64, card, minray::HitStrategy::Original) > 1200);
    assert!(picture_acne::<Q16_16>(64, card, minray::HitStrategy::Original) > 1500);
    assert_eq!(
        picture_acne::<f32>(64, card, minray::HitStrategy::Robust),
        0
    );
    assert!(picture_acne::<Q16_16>(64, card, minray::HitStrategy::Robust) <= 8);
    assert!(picture_acne::<Q32_32>(64, card, minray::HitStrategy::Robust) <= 2);
    assert_eq!(
        picture_acne::<f64>(64, card, minray::HitStrategy::Original),
        0
    );
}

#[test]
fn shadow_acne_with_distance_f64_original_fails_far_away_robust_holds() {
    // The same sphere (radius 0.9) moved `d` from the eye, card constants: self-shadowed share
    // of the shadow rays (measured 2026-12-12):
    //
    // | d | 6 | 60 | 600 | 1.9e3 | 6e3 | 1.9e4 | 6e4 |
    // |---|---|---|---|---|---|---|---|
    // | f32 original | 49 % | 46 % | 44 % | 37 % | | | |
    // | f64 original (f64's default) | 0 | 0 | 0.01 % | 0.07 % | 2.4 % | 22 % | 50 % |
    // | robust, f32 and f64 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |
    //
    // f64 keeps minray's arithmetic by default (for the byte-identical pictures): it holds
    // while the eye is within about 200 radii of the sphere.
    for k in 0..=8 {
        let d = 6.0 * 10f64.powf(f64::from(k) / 2.0);
        let robust = minray::HitStrategy::Robust;
        let (bad, total) = self_hits::<f32>(robust, minray::Variant::Card, d, 0.9);
        assert!(
            bad == 0 && total > 11000,
            "f32 robust at {d}: {bad}/{total}"
        );
        let (bad, total) = self_hits::<f64>(robust, minray::Variant::Card, d, 0.9);
        assert!(
            bad == 0 && total > 12000,
            "f64 robust at {d}: {bad}/{total}"
        );
        let (bad, total) =
            self_hits::<f64>(minray::HitStrategy::Original, minray::Variant::Card, d, 0.9);
        let rate = share(bad, total);
        match k {
            0..=3 => assert_eq!(bad, 0, "f64 original at {d}"),
            6 => assert!(rate > 0.01, "f64 original at {d}: {rate}"),
            7.. => assert!(rate > 0.1, "f64 original at {d}: {rate}"),
            _ => {}
        }
    }
}

pub(crate) fn print_table() {
    println!("## 3. self hits at distance 6, radius 0.9");
    for variant in [minray::Variant::Listing, minray::Variant::Card] {
        for h in [minray::HitStrategy::Original, minray::HitStrategy::Robust] {
            let row = |(b, t): (usize, usize)| format!("{b:5}/{t:5} {:6.2} %", 100.0 * share(b, t));
            println!(
                "{variant:?} {h:?}: f64 {}  f32 {}  q16 {}  q32 {}",
                row(self_hits::<f64>(h, variant, 6.0, 0.9)),
                row(self_hits::<f32>(h, variant, 6.0, 0.9)),
                row(self_hits::<Q16_16>(h, variant, 6.0, 0.9)),
                row(self_hits::<Q32_32>(h, variant, 6.0, 0.9)),
            );
        }
    }
    println!("## 3b. self hits vs distance (radius 0.9, card)");
    for k in 0..=10 {
        let d = 6.0 * 10f64.powf(f64::from(k) / 2.0);
        let row = |h| {
            let (b, t) = self_hits::<f32>(h, minray::Variant::Card, d, 0.9);
            let (b64, t64) = self_hits::<f64>(h, minray::Variant::Card, d, 0.9);
            format!(
                "f32 {:6.2} % ({b}/{t}) f64 {:6.2} %",
                100.0 * share(b, t),
                100.0 * share(b64, t64)
            )
        };
        println!(
            "d {d:9.3e}: original {}  robust {}",
            row(minray::HitStrategy::Original),
            row(minray::HitStrategy::Robust)
        );
    }
    println!("## 3c. pictures 64 x 64 depth 3, pixels off by > 2 of 4096");
    for variant in [minray::Variant::Card, minray::Variant::Listing] {
        for h in [minray::HitStrategy::Original, minray::HitStrategy::Robust] {
            println!(
                "{variant:?} {h:?}: f64 {} f32 {} q16 {} q32 {}",
                picture_acne::<f64>(64, variant, h),
                picture_acne::<f32>(64, variant, h),
                picture_acne::<Q16_16>(64, variant, h),
                picture_acne::<Q32_32>(64, variant, h)
            );
        }
    }
}
