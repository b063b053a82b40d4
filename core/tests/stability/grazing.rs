//! Tangent and grazing rays (the discriminant near 0): hits and misses stay monotone
//! across the silhouette and hit points stay on the surface.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::shapes::Sphere as ShapeSphere;
use cardray::{Ray, Real, Vec3, minray};

use super::far_sphere::naive_sphere;
use super::helpers::*;

/// What a sweep of rays across a sphere's silhouette shows for one method.
#[derive(Debug, Clone, Copy, Default)]
struct Grazing {
    rays: usize,
    /// Hits with a NaN or infinite `t`, point or normal.
    nan: usize,
    /// How far from the silhouette hit/miss answers can be wrong: the larger of the largest
    /// true `distance / r - 1` of a hit and the largest `1 - distance / r` of a miss (0 for
    /// an exact test; hits and misses are monotone in the distance outside this band).
    mixed: f64,
    /// Hits whose true distance exceeds r.
    outside_hits: usize,
    /// Largest `| |P - c| - r | / r` over the hits.
    off_surface: f64,
}

impl Grazing {
    fn add(&mut self, truth: f64, hit: Option<(Vec3<f64>, bool)>, centre: Vec3<f64>) {
        self.rays += 1;
        match hit {
            Some((p, finite)) => {
                if !finite {
                    self.nan += 1;
                    return;
                }
                self.off_surface = self.off_surface.max((norm(p - centre) - 1.0).abs());
                self.outside_hits += usize::from(truth > 0.0);
                self.mixed = self.mixed.max(truth);
            }
            None => {
                self.mixed = self.mixed.max(-truth);
            }
        }
    }
}

/// Rays from `distance` away whose closest approach to a unit sphere is `1 + delta`, for
/// `delta` from -1e-1 to 1e-1 (log spaced down to 1e-9, both signs): the textbook test,
/// [`ShapeSphere::intersect`] and minray's robust root.
fn grazing<R: Real>(distance: f64) -> [Grazing; 3] {
    let c64 = Vec3::new(0.3, 0.2, 0.1);
    let centre = Vec3::<R>::from_f64(c64);
    let c = to64(centre);
    let w = Vec3::new(0.48, 0.8, 0.36);
    let (u, x) = frame(w);
    let shape = ShapeSphere::new(centre, R::ONE);
    let ms = minray_sphere::<R>(c64, 1.0);
    let mut out = [Grazing::default(); 3];
    let mut deltas = vec![0.0];
    for k in 0..=64 {
        let d = 10f64.powf(-9.0 + f64::from(k) * 0.125);
        deltas.push(d);
        deltas.push(-d);
    }
    for (i, &delta) in deltas.iter().enumerate() {
        // Around the silhouette in a few directions, so no single rounding pattern rules.
        let angle = i as f64 * 2.399_963;
        let side = u * angle.cos() + x * angle.sin();
        let o64 = c64 + w * distance;
        let aim = c64 + side * (1.0 + delta);
        let o = Vec3::<R>::from_f64(o64);
        let d = Vec3::<R>::from_f64((aim - o64).unit());
        let (oo, dd) = (to64(o), to64(d));
        let off = (c - oo).cross(dd);
        let truth = (off.dot(off) / dd.dot(dd)).sqrt() - 1.0;
        let finite = |t: R, p: Vec3<R>| t.is_finite() && p.is_finite();
        let naive = naive_sphere(o, d, centre, R::ONE).map(|t| {
            let p = o.add_scaled(t, d);
            (to64(p), finite(t, p))
        });
        out[0].add(truth, naive, c);
        let ray = Ray::new(o, d);
        let hit = shape
            .intersect(&ray, R::ZERO, R::from_f64(f64::INFINITY))
            .map(|h| {
                let p = ray.at(h.t);
                (to64(p), finite(h.t, p) && h.normal.is_finite())
            });
        out[1].add(truth, hit, c);
        let m = minray_hits(
            &ms,
            o,
            d,
            minray::Variant::Card,
            minray::HitStrategy::Robust,
        )
        .map(|t| {
            let p = o.add_scaled(t, d);
            (to64(p), finite(t, p))
        });
        out[2].add(truth, m, c);
    }
    out
}

#[test]
fn tangent_and_grazing_rays_stay_consistent() {
    // 131 rays from `d` away passing the unit sphere at 1 + delta, |delta| from 1e-9 to 0.1
    // (measured 2026-12-12). "mixed": how far past the silhouette hits and misses are mixed
    // (relative to r; 0 = monotone); "off": largest distance of a hit point from the
    // surface (relative to r). No method gave a NaN.
    //
    // | d | f32 naive mixed / off | f32 default mixed / off | f64 naive mixed / off | f64 default |
    // |---|---|---|---|---|
    // | 1e1 | 0 / 1.3e-5 | 0 / 7.2e-7 | 0 / 3e-14 | 0 / 1e-15 |
    // | 1e2 | 2.9e-4 / 9.3e-4 | 0 / 7.0e-6 | 0 / 3e-12 | 0 / 1e-14 |
    // | 1e3 | 2.4e-2 / 8.0e-2 | 2.7e-5 / 4.8e-5 | 0 / 2.6e-10 | 0 / 9e-14 |
    // | 1e4 | >= 0.1 / 3.1 | 3.5e-4 / 7.2e-4 | 9.2e-9 / 3.1e-8 | 0 / 8e-13 |
    // | 1e5 | >= 0.1 / 44 | 2.5e-3 / 6.0e-3 | 1.3e-6 / 3.2e-6 | 0 / 1.3e-11 |
    //
    // The default (shapes::Sphere and minray's robust root) is exactly monotone up to
    // d = 100 r in f32 and everywhere measured in f64; beyond, hits and misses mix only
    // within 0.6 d 2^-24 of the silhouette, and hit points stay within 1.2 d 2^-24 of the
    // surface: the spacing of the numbers that hold the ray.
    for d in [10.0, 100.0, 1e3, 1e4, 1e5] {
        let ulp32 = d * f64::from(f32::EPSILON) / 2.0;
        let [naive, shape, minray] = grazing::<f32>(d);
        for g in [naive, shape, minray] {
            assert_eq!(g.nan, 0, "{d}: {g:?}");
        }
        for g in [shape, minray] {
            assert!(g.mixed <= ulp32, "f32 default at {d}: {g:?}");
            assert!(
                g.off_surface <= 2.0 * ulp32 + 2e-6,
                "f32 default at {d}: {g:?}"
            );
            if d <= 100.0 {
                assert!(g.mixed == 0.0 && g.outside_hits == 0, "{d}: {g:?}");
            }
        }
        if d >= 1e3 {
            // (0.1 is the sweep's edge: the naive test is mixed across all of it.)
            assert!(
                naive.mixed > (100.0 * ulp32).min(0.09),
                "f32 naive at {d}: {naive:?}"
            );
            assert!(
                naive.off_surface > 1000.0 * ulp32,
                "f32 naive at {d}: {naive:?}"
            );
        }
        let [naive, shape, minray] = grazing::<f64>(d);
        assert_eq!(naive.nan + shape.nan + minray.nan, 0);
        for g in [shape, minray] {
            assert!(
                g.mixed == 0.0 && g.off_surface < 1e-10,
                "f64 default at {d}: {g:?}"
            );
        }
        if d >= 1e4 {
            assert!(
                naive.mixed > 1e-9 && naive.off_surface > 1e-8,
                "f64 naive at {d}: {naive:?}"
            );
        }
    }
}

pub(crate) fn print_table() {
    println!("## 4. grazing");
    for d in [10.0, 100.0, 1e3, 1e4, 1e5] {
        for (name, g) in [("f32", grazing::<f32>(d)), ("f64", grazing::<f64>(d))] {
            println!(
                "d {d:7.0e} {name}: naive {:?}\n      shape {:?}\n      minray {:?}",
                g[0], g[1], g[2]
            );
        }
    }
}
