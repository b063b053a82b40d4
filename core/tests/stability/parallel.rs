//! Rays parallel to a plane or polygon (`N.D` near 0): never a NaN or infinite hit.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::shapes::{FillRule, Plane, Polygon, Triangle};
use cardray::{Ray, Real, Vec3};
use proptest::prelude::*;

use super::helpers::*;

/// What a plane test returned.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    Miss,
    /// A hit with a finite `t` and a finite point of the plane.
    Hit,
    /// A "hit" whose `t` or point is infinite or NaN.
    Garbage,
}

fn outcome<R: Real>(ray: &Ray<R>, t: Option<R>) -> Outcome {
    match t {
        None => Outcome::Miss,
        Some(t) if t.is_finite() && ray.at(t).is_finite() => Outcome::Hit,
        Some(_) => Outcome::Garbage,
    }
}

/// The textbook plane test: `t = N.(p - E) / N.D`, rejected if behind (`t < eps`).
fn naive_plane<R: Real>(ray: &Ray<R>, point: Vec3<R>, n: Vec3<R>) -> Option<R> {
    let t = n.dot(point - ray.origin) / n.dot(ray.dir);
    if t < R::from_f64(1e-4) { None } else { Some(t) }
}

/// The textbook polygon test for a convex polygon: the plane's `t`, then the lecture's
/// half-plane test (`e^R.(P - v_i) < 0` puts `P` outside), with the normal `(0, 0, 1)`.
fn naive_convex<R: Real>(ray: &Ray<R>, vertices: &[Vec3<R>]) -> Option<R> {
    let n = Vec3::new(R::ZERO, R::ZERO, R::ONE);
    let t = naive_plane(ray, vertices[0], n)?;
    let p = ray.at(t);
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        let (ex, ey) = (b.x - a.x, b.y - a.y);
        // e^R = (-e_y, e_x)
        if -ey * (p.x - a.x) + ex * (p.y - a.y) < R::ZERO {
            return None;
        }
    }
    Some(t)
}

/// Möller and Trumbore's test as first published, without the `|det| < eps` guard, and with
/// inclusive edges (`u >= 0`, `v >= 0`, `u + v <= 1`).
pub(crate) fn naive_triangle<R: Real>(ray: &Ray<R>, [a, b, c]: [Vec3<R>; 3]) -> Option<R> {
    let (e1, e2) = (b - a, c - a);
    let p = ray.dir.cross(e2);
    let inv = R::ONE / e1.dot(p);
    let s = ray.origin - a;
    let u = s.dot(p) * inv;
    if u < R::ZERO || u > R::ONE {
        return None;
    }
    let q = s.cross(e1);
    let w = ray.dir.dot(q) * inv;
    if w < R::ZERO || u + w > R::ONE {
        return None;
    }
    let t = e2.dot(q) * inv;
    if t < R::from_f64(1e-4) { None } else { Some(t) }
}

/// One row of the N.D sweep: the plane `z = 0`, a ray from `(0.3, 0.2, height)` along
/// `(1, 0.5, -nd)`; naive and default outcomes for the plane, a convex polygon (the square
/// `[-10, 10]^2`) and a triangle in it.
fn parallel<R: Real>(height: f64, nd: f64) -> [(Outcome, Outcome); 3] {
    let ray = Ray::new(v::<R>(0.3, 0.2, height), v::<R>(1.0, 0.5, -nd));
    let up = v::<R>(0.0, 0.0, 1.0);
    let far = R::from_f64(f64::INFINITY);
    let plane = Plane::new(Vec3::<R>::ZERO, up);
    let s = 10.0;
    let square = [v::<R>(-s, -s, 0.), v(s, -s, 0.), v(s, s, 0.), v(-s, s, 0.)];
    let polygon = Polygon::new(&square, FillRule::Convex);
    let tri = [v::<R>(-s, -s, 0.), v(s, -s, 0.), v(0., s, 0.)];
    let triangle = Triangle::flat(tri);
    [
        (
            outcome(&ray, naive_plane(&ray, Vec3::ZERO, up)),
            outcome(&ray, plane.intersect(&ray, R::ZERO, far).map(|h| h.t)),
        ),
        (
            outcome(&ray, naive_convex(&ray, &square)),
            outcome(&ray, polygon.intersect(&ray, R::ZERO, far).map(|h| h.t)),
        ),
        (
            outcome(&ray, naive_triangle(&ray, tri)),
            outcome(&ray, triangle.intersect(&ray, R::ZERO, far).map(|h| h.t)),
        ),
    ]
}

/// A grazing ray that really hits the unit square at `(0.2, 0.1)`: from 5 units away at a
/// slope of `nd`. Returns the default's hit point error (in the plane) or `None` for a
/// miss, and whether the naive test returned garbage.
fn grazing_polygon<R: Real>(nd: f64) -> (Option<f64>, Outcome) {
    let square = [
        v::<R>(-1., -1., 0.),
        v(1., -1., 0.),
        v(1., 1., 0.),
        v(-1., 1., 0.),
    ];
    let polygon = Polygon::new(&square, FillRule::Convex);
    let ray = Ray::new(v::<R>(-4.8, 0.1, 5.0 * nd), v::<R>(1.0, 0.0, -nd));
    let hit = polygon
        .intersect(&ray, R::ZERO, R::from_f64(f64::INFINITY))
        .map(|h| {
            let p = to64(ray.at(h.t));
            // The exact point for the rounded ray.
            let (o, d) = (to64(ray.origin), to64(ray.dir));
            let exact = o + d * (-o.z / d.z);
            norm(p - exact)
        });
    (hit, outcome(&ray, naive_convex(&ray, &square)))
}

#[test]
fn rays_parallel_to_planes_never_give_nan_or_infinite_hits() {
    // The plane z = 0, the square [-10, 10]^2 and a triangle in it, rays along
    // (1, 0.5, -nd) from heights 1, -1 and 0 (measured 2026-12-12):
    //
    // - naive `t = N.(p - E) / N.D` returns a "hit" with t = +inf from nd < 3e-39 (f32) and
    //   nd < 6e-309 (f64) above the plane, with t = +inf for an exactly parallel ray below
    //   it, and t = NaN (0 / 0) for a ray in the plane; the naive half-plane polygon test
    //   and Moller-Trumbore without its determinant check accept those NaN points as inside.
    // - the default (Plane, Polygon, Triangle) returns a finite hit or a miss for every ray;
    //   the plane is hit for nd down to 1e-38 (f32) and 1e-308 (f64) and missed beyond,
    //   where t would overflow.
    let heights = [1.0, -1.0, 0.0];
    let exponents = [1, 10, 30, 38, 39, 45, 46, 300, 308, 310, 320, 324];
    for &height in &heights {
        for nd in exponents.iter().map(|&k| pow10(-k)).chain([0.0]) {
            for (name, rows) in [
                ("f32", parallel::<f32>(height, nd)),
                ("f64", parallel::<f64>(height, nd)),
            ] {
                for (shape, (_, default)) in ["plane", "polygon", "triangle"].iter().zip(rows) {
                    assert_ne!(
                        default,
                        Outcome::Garbage,
                        "{name} {shape} h {height} nd {nd:e}"
                    );
                }
            }
        }
    }
    let garbage = |rows: [(Outcome, Outcome); 3]| rows.map(|r| r.0 == Outcome::Garbage);
    // Above the plane: fine while 1/nd fits, infinite beyond.
    assert_eq!(parallel::<f32>(1.0, 1e-38)[0], (Outcome::Hit, Outcome::Hit));
    assert_eq!(
        parallel::<f32>(1.0, 1e-39)[0],
        (Outcome::Garbage, Outcome::Miss)
    );
    assert_eq!(
        parallel::<f64>(1.0, 1e-308)[0],
        (Outcome::Hit, Outcome::Hit)
    );
    assert_eq!(
        parallel::<f64>(1.0, pow10(-310))[0],
        (Outcome::Garbage, Outcome::Miss)
    );
    assert_eq!(garbage(parallel::<f32>(1.0, 1e-39)), [true, true, false]);
    // Exactly parallel below the plane: +inf; in the plane: NaN, accepted by all three.
    assert_eq!(garbage(parallel::<f32>(-1.0, 0.0)), [true, true, false]);
    assert_eq!(garbage(parallel::<f64>(-1.0, 0.0)), [true, true, false]);
    assert_eq!(garbage(parallel::<f32>(0.0, 0.0)), [true, true, true]);
    assert_eq!(garbage(parallel::<f64>(0.0, 0.0)), [true, true, true]);
    // A grazing ray that truly hits the unit square: the default finds it, to 2.3e-7 in f32
    // and exactly in f64, down to the smallest slope the format holds (1e-45, 1e-323).
    for k in [1, 5, 10, 20, 30, 37, 38, 39, 40, 44, 45] {
        let (hit, naive) = grazing_polygon::<f32>(pow10(-k));
        assert!(
            hit.is_some_and(|e| e < 5e-7) && naive == Outcome::Hit,
            "f32 1e-{k}"
        );
    }
    for k in [1, 10, 100, 300, 308, 310, 320, 323] {
        let (hit, naive) = grazing_polygon::<f64>(pow10(-k));
        assert!(
            hit.is_some_and(|e| e < 1e-15) && naive == Outcome::Hit,
            "f64 1e-{k}"
        );
    }
    // Below that the slope rounds to 0: the ray lies in the plane. Naive: a NaN hit.
    assert_eq!(grazing_polygon::<f32>(1e-46), (None, Outcome::Garbage));
    assert_eq!(grazing_polygon::<f64>(0.0), (None, Outcome::Garbage));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Nearly parallel rays of every size: the default plane, polygon and triangle tests never
    /// return a non-finite `t`, and their hit points lie on the plane.
    #[test]
    fn nearly_parallel_rays_give_finite_hits_on_the_plane(
        x in -5.0_f64..5.0, y in -5.0_f64..5.0, z in -3.0_f64..3.0,
        k in 0.0_f64..330.0, sign in prop::bool::ANY, dx in -1.0_f64..1.0,
    ) {
        let nd = if sign { 10f64.powf(-k) } else { -10f64.powf(-k) };
        for_both(x, y, z, dx, nd)?;
    }
}

fn for_both(x: f64, y: f64, z: f64, dx: f64, nd: f64) -> Result<(), TestCaseError> {
    fn one<R: Real>(x: f64, y: f64, z: f64, dx: f64, nd: f64) -> Result<(), TestCaseError> {
        let ray = Ray::new(v::<R>(x, y, z), v::<R>(dx, 1.0, nd));
        let square = [
            v::<R>(-9., -9., 0.),
            v(9., -9., 0.),
            v(9., 9., 0.),
            v(-9., 9., 0.),
        ];
        let far = R::from_f64(f64::INFINITY);
        let hits = [
            Plane::new(Vec3::ZERO, v::<R>(0.0, 0.0, 1.0)).intersect(&ray, R::ZERO, far),
            Polygon::new(&square, FillRule::Convex).intersect(&ray, R::ZERO, far),
            Triangle::flat([square[0], square[1], square[2]]).intersect(&ray, R::ZERO, far),
        ];
        for hit in hits.into_iter().flatten() {
            let p = ray.at(hit.t);
            prop_assert!(hit.t.is_finite() && p.is_finite(), "{:?} {:?}", hit, ray);
            // On the plane: |z| within a few units in the last place of the ray's travel.
            let scale = (hit.t.abs() * R::from_f64(1.5)
                + R::from_f64(x.abs() + y.abs() + z.abs() + 1.0))
            .to_f64();
            let eps = if R::NAME == "f32" { 1e-6 } else { 1e-15 };
            prop_assert!(p.z.to_f64().abs() <= eps * scale, "{:?} {:?}", p, ray);
        }
        Ok(())
    }
    one::<f32>(x, y, z, dx, nd)?;
    one::<f64>(x, y, z, dx, nd)
}

pub(crate) fn print_table() {
    println!("## 5. parallel");
    for height in [1.0, -1.0, 0.0] {
        for k in [1, 10, 30, 38, 39, 45, 46, 300, 308, 310, 320, 323, 324, 400] {
            let nd = pow10(-k);
            println!(
                "h {height:2} nd 1e-{k}: f32 {:?}\n                 f64 {:?}",
                parallel::<f32>(height, nd),
                parallel::<f64>(height, nd)
            );
        }
        println!(
            "h {height:2} nd 0: f32 {:?}\n           f64 {:?}",
            parallel::<f32>(height, 0.0),
            parallel::<f64>(height, 0.0)
        );
    }
    for k in [
        1, 5, 10, 20, 30, 37, 38, 39, 40, 44, 45, 46, 100, 300, 307, 308, 310, 320, 323, 324, 330,
    ] {
        let nd = pow10(-k);
        println!(
            "grazing polygon nd 1e-{k}: f32 {:?} f64 {:?}",
            grazing_polygon::<f32>(nd),
            grazing_polygon::<f64>(nd)
        );
    }
}
