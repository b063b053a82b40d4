//! Refraction near total internal reflection: never a NaN, and a monotone switch.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::shapes::{Shape, Sphere as ShapeSphere};
use cardray::{Real, Vec3, minray, whitted};
use proptest::prelude::*;

use super::helpers::*;

/// The textbook refraction (Heckbert's and Whitted's): `eta d + (eta cos - sqrt(k)) n` with
/// `k = 1 - eta^2 (1 - cos^2)`, no check of `k`.
fn naive_refract<R: Real>(d: Vec3<R>, n: Vec3<R>, eta: R) -> Vec3<R> {
    let cos = -d.dot(n);
    let k = R::ONE - eta * eta * (R::ONE - cos * cos);
    (d * eta).add_scaled(eta * cos - k.sqrt(), n)
}

/// A ray inside glass (index 1.5) meeting the surface at `angle` radians: the naive
/// refracted direction's finiteness.
fn naive_tir<R: Real>(angle: f64) -> bool {
    let d = v::<R>(angle.sin(), angle.cos(), 0.0);
    let n = v::<R>(0.0, -1.0, 0.0); // facing the ray
    naive_refract(d, n, R::from_f64(1.5)).is_finite()
}

/// The lecture's renderer: the eye inside a unit glass sphere (index 1.5) at height `h`,
/// looking along +y, so its ray meets the surface at incidence `asin(h)`; one pixel. Below
/// the critical angle the ray leaves and sees the background, beyond it it is reflected
/// inside until the depth runs out (black).
fn world_tir<R: Real>(h: R) -> Vec3<R> {
    let objects = [whitted::Object::new(
        Shape::Sphere(ShapeSphere::new(Vec3::ZERO, R::ONE)),
        0,
    )];
    let materials = [whitted::Material::glass(R::from_f64(1.5))];
    let eye = Vec3::new(R::ZERO, R::ZERO, h);
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        eye,
        Vec3::new(R::ZERO, R::ONE, h),
        v(0.0, 0.0, 1.0),
        10.0,
    ));
    let world = whitted::World::new(
        &objects,
        &materials,
        &[],
        camera,
        Vec3::ZERO,
        v(0.25, 0.5, 0.75),
    );
    let settings = whitted::Settings {
        depth: 4,
        ..whitted::Settings::new(1, 1)
    };
    whitted::Renderer::new(&world, &settings)
        .unwrap()
        .radiance(0, 0)
        .0
}

/// minray's model, the same experiment: the eye (at the origin) inside a unit glass sphere
/// centred at `(0, 0, -h)`, the pixel of a 2 x 2 picture that looks along +y (a 1 x 1
/// minray picture has focal length 0), card constants, the format's default hit strategy.
/// Below the critical angle the ray leaves and sees the ambient colour.
fn minray_tir<R: Real>(h: R) -> Vec3<R> {
    let glass = minray::Sphere::new(
        Vec3::new(R::ZERO, R::ZERO, -h),
        v(1.0, 1.0, 1.0),
        R::ONE,
        minray::Material::new(R::ZERO, R::ZERO, R::ONE, R::ZERO, R::from_f64(1.5)),
    );
    let spheres = [glass];
    let scene = minray::Scene::new(&spheres, v(0.25, 0.5, 0.75), 10.0);
    let settings = minray::Settings::square::<R>(2, 4, minray::Variant::Card);
    minray::Renderer::new(&scene, &settings)
        .unwrap()
        .radiance(1, 1)
}

/// A sweep of `h` across the critical `2/3`: (results not finite, results that are neither
/// the background nor black, largest `h` seeing the background, smallest `h` seeing black).
#[derive(Debug, Clone, Copy)]
struct Tir {
    samples: usize,
    nan: usize,
    other: usize,
    last_through: f64,
    first_reflected: f64,
}

fn tir_sweep<R: Real>(trace: fn(R) -> Vec3<R>, steps: &[f64]) -> Tir {
    let background = v::<R>(0.25, 0.5, 0.75);
    let mut out = Tir {
        samples: 0,
        nan: 0,
        other: 0,
        last_through: f64::NEG_INFINITY,
        first_reflected: f64::INFINITY,
    };
    for &offset in steps {
        let h = R::from_f64(2.0 / 3.0 + offset);
        let c = trace(h);
        out.samples += 1;
        if !c.is_finite() {
            out.nan += 1;
        } else if c == background {
            out.last_through = out.last_through.max(h.to_f64());
        } else if c == Vec3::ZERO {
            out.first_reflected = out.first_reflected.min(h.to_f64());
        } else {
            out.other += 1;
        }
    }
    out
}

/// Offsets from the critical `h = 2/3`: `±10^-k` for `k = 1 ..= digits` in half-decades,
/// and `n` even steps across `±width`.
fn tir_offsets(digits: i32, width: f64, n: i32) -> Vec<f64> {
    let mut steps = vec![0.0];
    for k in 2..=2 * digits {
        let d = 10f64.powf(-f64::from(k) / 2.0);
        steps.push(d);
        steps.push(-d);
    }
    steps.extend((0..=n).map(|i| width * (2.0 * f64::from(i) / f64::from(n) - 1.0)));
    steps
}

#[test]
fn refraction_near_total_internal_reflection_never_gives_nan() {
    // Glass of index 1.5, incidence swept across the critical angle asin(2/3) = 41.8103 deg
    // (measured 2026-12-12):
    //
    // - naive `sqrt(1 - eta^2 (1 - cos^2))`: a NaN direction at every angle beyond critical
    //   (f32 and f64);
    // - the lecture renderer (whitted::Renderer, whitted::Material::glass) and minray's classic
    //   refraction: no NaN at any of the 432 (f32) / 464 (f64) samples, every result either
    //   the background (transmitted) or black (reflected until the depth runs out), and the
    //   switch monotone. minray switches within 1 ULP of sin = 2/3 (-4e-8 / +2e-8 in f32);
    //   the lecture renderer at sin = 2/3 + 2.0e-5 (f32) / + 3.8e-14 (f64): its reflected ray
    //   starts a few ULPs inside the surface, which lowers the next incidence that much.
    let critical = (1.0_f64 / 1.5).asin();
    for i in -20..=20 {
        let a = critical + f64::from(i) * 1e-4;
        if i > 0 {
            assert!(!naive_tir::<f32>(a) && !naive_tir::<f64>(a), "naive at {a}");
        } else if i < 0 {
            assert!(naive_tir::<f32>(a) && naive_tir::<f64>(a), "naive at {a}");
        }
    }
    let world32 = tir_sweep::<f32>(world_tir, &tir_offsets(8, 1e-4, 400));
    let world64 = tir_sweep::<f64>(world_tir, &tir_offsets(16, 1e-13, 400));
    let minray32 = tir_sweep::<f32>(minray_tir, &tir_offsets(8, 1e-4, 400));
    let minray64 = tir_sweep::<f64>(minray_tir, &tir_offsets(16, 1e-13, 400));
    for (t, tolerance) in [
        (world32, 4e-5),
        (world64, 1e-13),
        (minray32, 1e-7),
        (minray64, 1e-15),
    ] {
        assert_eq!((t.nan, t.other), (0, 0), "{t:?}");
        assert!(t.last_through < t.first_reflected, "not monotone: {t:?}");
        assert!(t.last_through - 2.0 / 3.0 < tolerance, "{t:?}");
        assert!(2.0 / 3.0 - t.first_reflected < tolerance, "{t:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Any incidence, either model, either float format: a finite colour.
    #[test]
    fn refraction_at_any_incidence_is_finite(h in 0.0_f64..0.999) {
        prop_assert!(world_tir::<f32>(h as f32).is_finite());
        prop_assert!(world_tir::<f64>(h).is_finite());
        prop_assert!(minray_tir::<f32>(h as f32).is_finite());
        prop_assert!(minray_tir::<f64>(h).is_finite());
    }
}

pub(crate) fn print_table() {
    println!("## 10. tir");
    let crit = (1.0f64 / 1.5).asin();
    let mut first_nan = (f64::NAN, f64::NAN);
    for i in 0..=2000 {
        let a = crit - 0.01 + 0.02 * f64::from(i) / 2000.0;
        if !naive_tir::<f32>(a) && first_nan.0.is_nan() {
            first_nan.0 = a;
        }
        if !naive_tir::<f64>(a) && first_nan.1.is_nan() {
            first_nan.1 = a;
        }
    }
    println!(
        "critical {} deg, naive first NaN f32 {} f64 {}",
        crit.to_degrees(),
        first_nan.0.to_degrees(),
        first_nan.1.to_degrees()
    );
    let show = |t: Tir| {
        format!(
            "{t:?} through {:+.2e} reflected {:+.2e}",
            t.last_through - 2.0 / 3.0,
            t.first_reflected - 2.0 / 3.0
        )
    };
    println!(
        "world f32 {}\nworld f64 {}",
        show(tir_sweep::<f32>(world_tir, &tir_offsets(8, 1e-4, 400))),
        show(tir_sweep::<f64>(world_tir, &tir_offsets(16, 1e-13, 400)))
    );
    println!(
        "minray f32 {}\nminray f64 {}",
        show(tir_sweep::<f32>(minray_tir, &tir_offsets(8, 1e-4, 400))),
        show(tir_sweep::<f64>(minray_tir, &tir_offsets(16, 1e-13, 400)))
    );
}
