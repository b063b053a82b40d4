//! Singular and nearly singular transforms: refused, or rendered right at tiny scales.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::shapes::{Shape, Sphere as ShapeSphere};
use cardray::{Ray, Real, Vec3, geom, whitted};

use super::helpers::*;

/// The textbook inverse, `adj(M) / det(M)`, with no check of `det`.
fn naive_inverse<R: Real>(m: [[R; 3]; 3]) -> [[R; 3]; 3] {
    let [[a, b, c], [d, e, f], [g, h, i]] = m;
    let (ca, cb, cc) = (e * i - f * h, f * g - d * i, d * h - e * g);
    let s = R::ONE / (a * ca + b * cb + c * cc);
    [
        [ca * s, (c * h - b * i) * s, (b * f - c * e) * s],
        [cb * s, (a * i - c * g) * s, (c * d - a * f) * s],
        [cc * s, (b * g - a * h) * s, (a * e - b * d) * s],
    ]
}

fn apply<R: Real>(m: &[[R; 3]; 3], p: Vec3<R>) -> Vec3<R> {
    let row = |r: [R; 3]| r[0] * p.x + r[1] * p.y + r[2] * p.z;
    Vec3::new(row(m[0]), row(m[1]), row(m[2]))
}

/// The textbook sphere test for any direction length: `a = d.d`, `b = f.d`, `c = f.f - r^2`,
/// `t = (-b - sqrt(b^2 - ac)) / a`; a NaN discriminant is not caught.
fn naive_sphere_general<R: Real>(o: Vec3<R>, d: Vec3<R>) -> Option<R> {
    let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - R::ONE);
    let disc = b * b - a * c;
    if disc < R::ZERO {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    if t < R::ZERO { None } else { Some(t) }
}

/// A unit sphere scaled by `s` (along z only, or uniformly), hit by rays straight down from
/// z = 2 through the points of an 8 x 8 grid over its outline.
#[derive(Debug, Clone, Copy)]
struct TinyScale {
    /// `geom::Transform::<f64>::try_from_rows` accepted it (then converted with `from_f64`).
    accepted: bool,
    /// `geom::Transform::<f32>::try_from_rows` accepted it (computing the inverse in f32).
    accepted_f32_rows: bool,
    rays: usize,
    /// The default's largest hit-point error, relative to `s`, and normal error.
    point_error: f64,
    normal_error: f64,
    /// Rays the default missed (every ray aims inside the outline).
    missed: usize,
    /// Rays of the naive pipeline (unchecked inverse, textbook sphere) that gave NaN.
    naive_nan: usize,
}

fn tiny_scale<R: Real>(s: f64, uniform: bool) -> TinyScale {
    let k = if uniform { s } else { 1.0 };
    let rows = [[k, 0.0, 0.0, 0.0], [0.0, k, 0.0, 0.0], [0.0, 0.0, s, 0.0]];
    let rows32 = rows.map(|r| r.map(|x| x as f32));
    let default =
        geom::Transform::<f64>::try_from_rows(rows).map(|t| geom::Transform::<R>::from_f64(&t));
    let matrix: [[R; 3]; 3] = [
        [R::from_f64(k), R::ZERO, R::ZERO],
        [R::ZERO, R::from_f64(k), R::ZERO],
        [R::ZERO, R::ZERO, R::from_f64(s)],
    ];
    let inverse = naive_inverse(matrix);
    let mut out = TinyScale {
        accepted: default.is_ok(),
        accepted_f32_rows: geom::Transform::<f32>::try_from_rows(rows32).is_ok(),
        rays: 0,
        point_error: 0.0,
        normal_error: 0.0,
        missed: 0,
        naive_nan: 0,
    };
    let object = default.map(|t| {
        whitted::Object::transformed(Shape::Sphere(ShapeSphere::new(Vec3::ZERO, R::ONE)), t, 0)
    });
    for i in 0..8 {
        for j in 0..8 {
            let (x, y) = (-0.7 + 0.2 * f64::from(i), -0.7 + 0.2 * f64::from(j));
            if x * x + y * y > 0.9 {
                continue;
            }
            out.rays += 1;
            let o = v::<R>(x * k, y * k, 2.0);
            let d = v::<R>(0.0, 0.0, -1.0);
            let ray = Ray::new(o, d);
            // The exact answer for this ray, in f64.
            let (ox, oy) = (o.x.to_f64() / k, o.y.to_f64() / k);
            let zl = (1.0 - ox * ox - oy * oy).sqrt();
            let exact = Vec3::new(o.x.to_f64(), o.y.to_f64(), s * zl);
            let normal = Vec3::new(ox / k, oy / k, zl / s).unit();
            if let Ok(object) = &object {
                match object.intersect(&ray, R::ZERO, R::from_f64(f64::INFINITY)) {
                    Some(hit) => {
                        let p = to64(ray.at(hit.t));
                        out.point_error = out.point_error.max(norm(p - exact) / s);
                        out.normal_error = out.normal_error.max(norm(to64(hit.normal) - normal));
                    }
                    None => out.missed += 1,
                }
            }
            // The naive pipeline: carry the ray with the unchecked inverse, hit the unit
            // sphere, take the normal back with the inverse transpose.
            let (lo, ld) = (apply(&inverse, o), apply(&inverse, d));
            if let Some(t) = naive_sphere_general(lo, ld) {
                let nl = lo.add_scaled(t, ld);
                let transpose = [0, 1, 2].map(|r| [0, 1, 2].map(|c| inverse[c][r]));
                let n = apply(&transpose, nl);
                let n = n * (R::ONE / n.dot(n).sqrt());
                out.naive_nan += usize::from(!(t.is_finite() && n.is_finite()));
            } else {
                // A NaN ray never reaches here: `disc < 0` is false for NaN.
            }
        }
    }
    out
}

/// The flattened sphere (z scale `s`) seen from above at 32 x 32 through the lecture's
/// renderer: pixels whose radiance is not finite, and pixels covered by the object.
fn flattened_picture<R: Real>(s: f64) -> Option<(usize, usize)> {
    let t = geom::Transform::<f64>::try_from_rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, s, 0.0],
    ])
    .ok()?;
    let flattened = whitted::Object::transformed(
        Shape::Sphere(ShapeSphere::new(Vec3::ZERO, R::ONE)),
        geom::Transform::<R>::from_f64(&t),
        0,
    );
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        v::<R>(0.0, 0.0, 4.0),
        Vec3::ZERO,
        v(0.0, 1.0, 0.0),
        40.0,
    ));
    grey_object_world(flattened, v(1.0, 2.0, 5.0), camera, |world| {
        let renderer = whitted::Renderer::new(world, &whitted::Settings::new(32, 32)).ok()?;
        let (mut nan, mut covered) = (0, 0);
        for y in 0..32 {
            for x in 0..32 {
                let (c, _) = renderer.radiance(x, y);
                nan += usize::from(!c.is_finite());
                covered += usize::from(c != world.background);
            }
        }
        Some((nan, covered))
    })
}

#[test]
fn singular_transforms_are_refused_and_tiny_scales_render() {
    // A unit sphere scaled by s along z (a disc in the limit) or uniformly, hit from z = 2
    // (measured 2026-12-12). Error: largest hit-point error relative to s.
    //
    // | s | 0 | 1e-2 | 1e-4 | 1e-5 | 1e-6 | 1e-10 | 1e-12 | 1e-13 | 1e-14 |
    // |---|---|---|---|---|---|---|---|---|---|
    // | try_from_rows | Singular | ok | ok | ok | ok | ok | ok | ok | ok |
    // | f32 error | - | 1.1e-5 | 6.8e-4 | 1.2e-2 | 0.11 | 0.99 | 0.99 | 0.99 | 0.99 |
    // | f64 error | - | 3e-14 | 3e-12 | 3e-11 | 1.8e-10 | 1.3e-6 | 1.9e-4 | 2.6e-3 | 3.1e-2 |
    // | naive (no check), f32 | all NaN | 0 | 0 | 0 | 0 | all NaN | all NaN | all NaN | all NaN |
    // | naive, f64 | all NaN | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |
    //
    // The absolute error stays below 1 ULP of the ray's length (2; measured at most 0.52 ULP
    // in f32 and 0.72 in f64): hit points are right to
    // within 1 % of the object's size down to s = 1e-4 in f32 and 1e-13 in f64. The naive
    // pipeline gives NaN for zero scale (1/det = inf, 0 * inf = NaN), and in f32 from 1e-10,
    // where the local ray's b^2 overflows (inf - inf). The default never gives NaN; but in f32,
    // from s = 1e-19 (camera rays) or 1e-20 (these rays), the inverse's huge entries overflow
    // D.D and the object would silently disappear: the world check refuses such transforms.
    for (row, uniform) in [([1.0, 0.0, 0.0], false), ([0.0, 0.0, 0.0], true)] {
        let k = row[0];
        let zero = [[k, 0.0, 0.0, 0.0], [0.0, k, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]];
        assert_eq!(
            geom::Transform::<f64>::try_from_rows(zero),
            Err(geom::TransformError::Singular)
        );
        let zero32 = zero.map(|r| r.map(|x| x as f32));
        assert_eq!(
            geom::Transform::<f32>::try_from_rows(zero32),
            Err(geom::TransformError::Singular)
        );
        for t in [
            tiny_scale::<f32>(0.0, uniform),
            tiny_scale::<f64>(0.0, uniform),
        ] {
            assert!(!t.accepted && t.naive_nan == t.rays, "{t:?}");
        }
    }
    for k in 1..=12 {
        let s = pow10(-k);
        for uniform in [false, true] {
            let t32 = tiny_scale::<f32>(s, uniform);
            let t64 = tiny_scale::<f64>(s, uniform);
            for t in [t32, t64] {
                assert!(t.accepted && t.missed == 0, "s {s:e}: {t:?}");
            }
            // Absolute error below 1 ULP of 2 (the distance the ray travels).
            assert!(
                t32.point_error * s <= 2.0 * f64::from(f32::EPSILON),
                "s {s:e}: {t32:?}"
            );
            assert!(
                t64.point_error * s <= 2.0 * f64::EPSILON,
                "s {s:e}: {t64:?}"
            );
            if k <= 4 {
                assert!(t32.point_error < 0.01, "{t32:?}");
            }
            assert!(t64.point_error < 0.01, "{t64:?}");
            assert_eq!(t32.naive_nan == t32.rays, k >= 10, "s {s:e}: {t32:?}");
            assert_eq!(t64.naive_nan, 0);
        }
        // The picture from above: no NaN pixel, and the outline (384 of 1024 pixels)
        // unchanged down to 1e-5 in f32 and everywhere here in f64.
        let (nan32, covered32) = flattened_picture::<f32>(s).unwrap();
        let (nan64, covered64) = flattened_picture::<f64>(s).unwrap();
        assert_eq!((nan32, nan64, covered64), (0, 0, 384), "s {s:e}");
        if k <= 5 {
            assert_eq!(covered32, 384, "s {s:e}");
        }
    }
    // f32's own try_from_rows inverts a uniform scale of 1e-13 (det = 1e-39 is below f32's
    // normal range: it once called it singular; the matrix is now scaled by a power of two
    // first), and refuses one whose inverse local-space rays cannot carry (above 2^47).
    for s in [1e-12, 1e-13, 1e-14] {
        assert!(tiny_scale::<f32>(s, true).accepted_f32_rows, "{s:e}");
    }
    assert!(!tiny_scale::<f32>(1e-15, true).accepted_f32_rows);
    // Through f64 and from_f64, a 1e-20 flattening reaches f32 intact, where it would make the
    // object vanish (every ray misses: D.D overflows); the world check refuses it instead.
    assert!(tiny_scale::<f32>(1e-20, false).missed == 60);
    assert_eq!(flattened_picture::<f32>(1e-20), None);
    assert!(flattened_picture::<f32>(1e-14).is_some());
    assert!(flattened_picture::<f64>(1e-20).is_some());
}

pub(crate) fn print_table() {
    println!("## 7. tiny scale");
    for k in 0..=22 {
        let s = if k == 0 { 0.0 } else { pow10(-k) };
        for uniform in [false, true] {
            let show = |t: TinyScale| {
                format!(
                    "ok {} rows32 {} err {:8.1e} normal {:8.1e} missed {:2}/{} naive NaN {:2}",
                    t.accepted,
                    t.accepted_f32_rows,
                    t.point_error,
                    t.normal_error,
                    t.missed,
                    t.rays,
                    t.naive_nan
                )
            };
            println!(
                "s {s:7.0e} uniform {uniform:5}: f32 {}\n                        f64 {}",
                show(tiny_scale::<f32>(s, uniform)),
                show(tiny_scale::<f64>(s, uniform))
            );
        }
        println!(
            "   picture f32 {:?} f64 {:?}",
            flattened_picture::<f32>(s),
            flattened_picture::<f64>(s)
        );
    }
    for k in [30, 38, 39, 40, 45, 100, 150, 160, 300, 310, 320] {
        let s = pow10(-k);
        println!(
            "s 1e-{k}: naive NaN f32 {} f64 {}",
            tiny_scale::<f32>(s, false).naive_nan,
            tiny_scale::<f64>(s, false).naive_nan
        );
    }
}
