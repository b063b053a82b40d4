//! Fixed-point overflow and underflow: the range checks stop where the arithmetic fails.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::output::Difference;
use cardray::shapes::{Shape, Sphere as ShapeSphere};
use cardray::{Q16_16, Q32_32, Real, Rgb8, SceneError, Vec3, minray, whitted};

use super::acne::self_hits;
use super::common;
use super::helpers::*;

/// A sphere of radius `r` at distance `d` from the eye along `(0.6, 0.8, 0)`, the eye ray
/// aimed at its centre: whether minray's robust root is `d - r` to within 1 % of `r`.
fn fixed_ray<R: Real>(d: f64, r: f64) -> bool {
    let dir = Vec3::new(0.6, 0.8, 0.0);
    let s = minray_sphere::<R>(dir * d, r);
    minray_hits(
        &s,
        Vec3::ZERO,
        Vec3::from_f64(dir),
        minray::Variant::Card,
        minray::HitStrategy::Robust,
    )
    .is_some_and(|t| (t.to_f64() - (d - r)).abs() < 0.01 * r)
}

/// The largest `2^k` distance (unit sphere) and the smallest `2^-k` radius (at distance 6,
/// with no self-hits) at which format `R` still gets the eye ray right.
fn fixed_limits<R: Real>() -> (f64, f64) {
    let mut far = 0.0;
    for k in 1..40 {
        let d = f64::powi(2.0, k);
        if !fixed_ray::<R>(d, 1.0) {
            break;
        }
        far = d;
    }
    let mut small = f64::NAN;
    for k in 0..30 {
        let r = f64::powi(2.0, -k);
        let (bad, _) = self_hits::<R>(minray::HitStrategy::Robust, minray::Variant::Card, 6.0, r);
        if !fixed_ray::<R>(6.0, r) || bad > 0 {
            break;
        }
        small = r;
    }
    (far, small)
}

/// The lecture's renderer in format `R`: a sphere of radius `d / 10` at distance `d`, lit
/// from above, 16 x 16. `whitted::Renderer::new` is where a range check would refuse it.
fn far_world<R: Real>(d: f64) -> Result<Vec<Rgb8>, SceneError> {
    let sphere = whitted::Object::new(
        Shape::Sphere(ShapeSphere::new(v::<R>(0.0, d, 0.0), R::from_f64(d / 10.0))),
        0,
    );
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        Vec3::ZERO,
        v::<R>(0.0, 1.0, 0.0),
        v(0.0, 0.0, 1.0),
        20.0,
    ));
    grey_object_world(sphere, v(0.0, 0.0, d / 10.0 * 3.0), camera, |world| {
        Ok(common::pixels(&whitted::Renderer::new(
            world,
            &whitted::Settings::new(16, 16),
        )?))
    })
}

#[test]
fn fixed_point_range_check_stops_where_the_arithmetic_fails() {
    // Per ray (measured 2026-12-12): the eye ray aimed at a sphere's centre gets minray's
    // robust root right (to 1 % of r), and with no self-shadowing, for
    //
    // | format | distances up to | (check's MAX_DISTANCE) | radii down to | (check's MIN_RADIUS) |
    // |---|---|---|---|---|
    // | Q16.16 | 2^7 = 128 (2^8 fails) | 181 | 2^-6 (2^-7 fails) | 2^-6 |
    // | Q32.32 | 2^15 = 32768 (2^16 fails) | 46 340 | 2^-16 (2^-17 fails) | 2^-13 |
    //
    // So the scene check refuses scenes before the per-ray arithmetic fails (exactly at the
    // radius for Q16.16, 8x early for Q32.32). minray::Scene scales and picture errors on both sides
    // are measured by tests/fixed_point.rs and tabulated in docs/number-formats.md (the
    // listing's scene renders at 2^-5 .. 2^3 in Q16.16 and 2^-12 .. 2^11 in Q32.32; beyond,
    // unchecked, 18.7 to 25 dB): not repeated here.
    assert_eq!(fixed_limits::<Q16_16>(), (128.0, 1.0 / 64.0));
    assert_eq!(fixed_limits::<Q32_32>(), (32768.0, f64::powi(2.0, -16)));
    let one = |d: f64, r: f64| {
        let s = [minray::Sphere::new(
            Vec3::new(0.6, 0.8, 0.0) * d,
            Vec3::new(1.0, 1.0, 1.0),
            r,
            minray::Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
        )];
        (
            minray::Scene::new(&s, Vec3::ZERO, 25.0)
                .check_range::<Q16_16>()
                .is_ok(),
            minray::Scene::new(&s, Vec3::ZERO, 25.0)
                .check_range::<Q32_32>()
                .is_ok(),
        )
    };
    assert_eq!(one(128.0, 1.0), (true, true));
    assert_eq!(one(256.0, 1.0), (false, true));
    assert_eq!(one(32768.0, 1.0), (false, true));
    assert_eq!(one(65536.0, 1.0), (false, false));
    assert_eq!(one(6.0, 1.0 / 64.0), (true, true));
    assert_eq!(one(6.0, 1.0 / 128.0), (false, true));
    assert_eq!(one(6.0, f64::powi(2.0, -13)), (false, true));
    assert_eq!(one(6.0, f64::powi(2.0, -14)), (false, false));
}

#[test]
fn fixed_point_lecture_scenes_are_range_checked() {
    // Before whitted::World::validate had the range check (measured 2026-12-12), a Q16.16 world whose
    // sphere lay beyond 181 units rendered garbage instead of being refused: a sphere of
    // radius d/10 at distance d, 16 x 16, pixels more than 2 off f64: d = 150: 0; 180: 10;
    // 190 .. 1000: 66 (the whole sphere); 10 000: 254 of 256. Q32.32: 0 up to 40 000, 66 at
    // 50 000. Now the check (eye, lights and object bounds against Real::MAX_DISTANCE)
    // refuses every such world, and what it accepts renders right.
    let off = |d: f64| {
        let reference = far_world::<f64>(d).unwrap();
        far_world::<Q16_16>(d).map(|p| {
            Difference::of(&p, &reference)
                .unwrap()
                .pixels_off_by_more_than(2)
        })
    };
    assert_eq!(off(150.0), Ok(0));
    for d in [180.0, 190.0, 1000.0] {
        assert!(
            matches!(
                off(d),
                Err(SceneError::WorldRange {
                    too_small: false,
                    ..
                })
            ),
            "d = {d}: {:?}",
            off(d)
        );
    }
    assert!(off(10_000.0).is_err());
    assert!(far_world::<Q32_32>(40_000.0).is_ok());
    assert!(matches!(
        far_world::<Q32_32>(50_000.0),
        Err(SceneError::WorldRange { .. })
    ));
}

pub(crate) fn print_table() {
    println!(
        "## 8. fixed limits: q16 {:?} q32 {:?}",
        fixed_limits::<Q16_16>(),
        fixed_limits::<Q32_32>()
    );
    for d in [
        50.0, 100.0, 150.0, 180.0, 190.0, 1000.0, 10000.0, 40000.0, 50000.0,
    ] {
        let reference = far_world::<f64>(d).unwrap();
        println!(
            "far world d {d}: q16 {:?} q32 {:?}",
            far_world::<Q16_16>(d).map(|p| Difference::of(&p, &reference)
                .unwrap()
                .pixels_off_by_more_than(2)),
            far_world::<Q32_32>(d).map(|p| Difference::of(&p, &reference)
                .unwrap()
                .pixels_off_by_more_than(2))
        );
    }
}
