//! Ray/sphere far away: `b^2 - c` cancels in Hearn and Baker's form; the stable
//! discriminant of `shapes::Sphere` and minray's robust root holds in f32.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::shapes::Sphere as ShapeSphere;
use cardray::{Ray, Real, Vec3, minray};

use super::helpers::*;

/// The textbook ray/sphere test (Hearn and Baker; Glassner's *An Introduction to Ray
/// Tracing*): unit `d`, `f = o - c`, `b = f.d`, `c' = f.f - r^2`, roots `-b ± sqrt(b^2 - c')`.
/// Returns the nearest root ahead.
pub(crate) fn naive_sphere<R: Real>(o: Vec3<R>, d: Vec3<R>, centre: Vec3<R>, r: R) -> Option<R> {
    let f = o - centre;
    let b = f.dot(d);
    let c = f.dot(f) - r * r;
    let disc = b * b - c;
    if disc < R::ZERO {
        return None;
    }
    let s = disc.sqrt();
    let (t0, t1) = (-b - s, -b + s);
    if t0 > R::ZERO {
        Some(t0)
    } else if t1 > R::ZERO {
        Some(t1)
    } else {
        None
    }
}

/// Wrong hit/miss answers for a unit sphere `distance` away in f32, aiming `n x n` rays
/// from the origin at a square of side 3 around it (rays within `band` of the silhouette,
/// relative to the radius, are not counted: there the f32 ray itself decides).
#[derive(Debug, Clone, Copy)]
struct FarSphere {
    counted: usize,
    naive: usize,
    original: usize,
    shape: usize,
    minray_robust: usize,
    /// The largest `|distance / r - 1|` of a ray the defaults got wrong.
    default_worst: f64,
}

fn far_sphere(distance: f64, n: usize, band: f64) -> FarSphere {
    let w = Vec3::new(0.48, 0.8, 0.36);
    let (u, x) = frame(w);
    let centre64 = w * distance;
    let centre = Vec3::<f32>::from_f64(centre64);
    let c = to64(centre);
    let shape = ShapeSphere::new(centre, 1.0_f32);
    let ms = minray_sphere::<f32>(centre64, 1.0);
    let mut out = FarSphere {
        counted: 0,
        naive: 0,
        original: 0,
        shape: 0,
        minray_robust: 0,
        default_worst: 0.0,
    };
    for i in 0..n {
        for j in 0..n {
            let a = -1.5 + 3.0 * (i as f64 + 0.5) / n as f64;
            let b = -1.5 + 3.0 * (j as f64 + 0.5) / n as f64;
            let aim = centre64 + u * a + x * b;
            let d = Vec3::<f32>::from_f64(aim.unit());
            // The truth for this f32 ray, in f64: its distance from the centre.
            let d64 = to64(d);
            let off = c.cross(d64);
            let dist = (off.dot(off) / d64.dot(d64)).sqrt();
            if (dist - 1.0).abs() < band {
                continue;
            }
            let truth = dist < 1.0;
            out.counted += 1;
            let o = Vec3::<f32>::ZERO;
            out.naive += usize::from(naive_sphere(o, d, centre, 1.0).is_some() != truth);
            out.original += usize::from(
                minray_hits(
                    &ms,
                    o,
                    d,
                    minray::Variant::Card,
                    minray::HitStrategy::Original,
                )
                .is_some()
                    != truth,
            );
            let shape_wrong = shape
                .intersect(&Ray::new(o, d), 0.0, f32::INFINITY)
                .is_some()
                != truth;
            let minray_wrong = minray_hits(
                &ms,
                o,
                d,
                minray::Variant::Card,
                minray::HitStrategy::Robust,
            )
            .is_some()
                != truth;
            out.shape += usize::from(shape_wrong);
            out.minray_robust += usize::from(minray_wrong);
            if shape_wrong || minray_wrong {
                out.default_worst = out.default_worst.max((dist - 1.0).abs());
            }
        }
    }
    out
}

#[test]
fn far_sphere_hearn_baker_fails_stable_discriminant_holds_in_f32() {
    // A unit sphere `d` away, 61 x 61 rays over a 3 x 3 square around it, rays within 1e-3
    // of the silhouette not counted. Wrong hit/miss answers (measured 2026-12-12):
    //
    // | d | 1e2 | 3.2e2 | 1e3 | 3.2e3 | 1e4 | 3.2e4 | 1e5 | 3.2e5 | 1e6 |
    // |---|---|---|---|---|---|---|---|---|---|
    // | naive b^2 - c | 0 | 0.11 % | 2.0 % | 18.7 % | 59.5 % | 47.2 % | 61.1 % | 52.6 % | 61.8 % |
    // | shapes::Sphere | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0.11 % | 0.62 % |
    // | minray robust | 0 | 0 | 0 | 0 | 0 | 0 | 0.03 % | 0.11 % | 0.54 % |
    //
    // The defaults' few errors from 1e5 on lie within 0.32 d 2^-24 of the silhouette (the
    // spacing of f32 numbers near d, where the sphere's own centre is rounded).
    let mut first_naive_failure = None;
    for d in half_decades(2, 6) {
        let f = far_sphere(d, 61, 1e-3);
        let naive = share(f.naive, f.counted);
        if naive > 0.01 && first_naive_failure.is_none() {
            first_naive_failure = Some(d);
        }
        if d >= 1e4 {
            assert!(naive > 0.4, "naive at {d}: {f:?}");
            assert!(
                share(f.original, f.counted) > 0.4,
                "minray original at {d}: {f:?}"
            );
        }
        if d <= 3.2e4 {
            assert_eq!((f.shape, f.minray_robust), (0, 0), "default at {d}: {f:?}");
        }
        assert!(share(f.shape, f.counted) < 0.01 && share(f.minray_robust, f.counted) < 0.01);
        assert!(
            f.default_worst <= 0.5 * d * f64::from(f32::EPSILON) / 2.0,
            "{d}: {f:?}"
        );
    }
    // Naive fails (more than 1 % wrong) from d = 1e3.
    assert_eq!(first_naive_failure, Some(1e3));
}

pub(crate) fn print_table() {
    println!("## 1. far sphere, f32, 61 x 61 rays, band 1e-3");
    for k in 4..=14 {
        let d = 10f64.powf(f64::from(k) / 2.0);
        let f = far_sphere(d, 61, 1e-3);
        println!(
            "d {d:9.3e}: counted {:5} naive {:6.2} % original {:6.2} % shape {:6.2} % minray robust {:6.2} % worst {:.1e}",
            f.counted,
            100.0 * share(f.naive, f.counted),
            100.0 * share(f.original, f.counted),
            100.0 * share(f.shape, f.counted),
            100.0 * share(f.minray_robust, f.counted),
            f.default_worst,
        );
    }
}
