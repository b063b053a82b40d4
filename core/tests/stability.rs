//! Where methods fail: the stability suite (issue 5).
//!
//! Ten numerical failure modes of ray tracing. For each, the *naive* method (the textbook
//! formula, written out here in a few lines) is shown failing, and cardray's *default*
//! method (the crate's own code) is shown holding, each with a measured figure that is
//! asserted with a margin. `docs/stability.md` explains every case with its table.
//!
//! All figures were measured on 2026-12-12 (x86_64; f32 and f64 are IEEE and the fixed-point
//! formats integer-only, and nothing here depends on the platform's maths library, so they
//! are the same on every target). The long sweeps behind the tables are `#[ignore]`d:
//!
//! ```text
//! CARGO_TARGET_DIR=target-stability cargo test -p cardray-core --test stability -- --ignored --nocapture
//! ```
//!
//! prints every table of `docs/stability.md` again.

use cardray::shapes::{
    FillRule, Plane, Polygon, Shape, Sphere as ShapeSphere, Triangle, solve_quadratic,
};
use cardray::{
    PixelRenderer, Q16_16, Q32_32, Ray, Real, Rgb8, SceneError, Vec3, geom, minray, whitted,
};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------

fn v<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
    Vec3::from_f64(Vec3::new(x, y, z))
}

fn to64<R: Real>(a: Vec3<R>) -> Vec3<f64> {
    Vec3::new(a.x.to_f64(), a.y.to_f64(), a.z.to_f64())
}

fn norm(a: Vec3<f64>) -> f64 {
    a.dot(a).sqrt()
}

/// A unit vector perpendicular to unit `w`, and a second one completing the frame.
fn frame(w: Vec3<f64>) -> (Vec3<f64>, Vec3<f64>) {
    let helper = if w.z.abs() < 0.9 {
        Vec3::new(0.0, 0.0, 1.0)
    } else {
        Vec3::new(1.0, 0.0, 0.0)
    };
    let u = w.cross(helper).unit();
    (u, w.cross(u))
}

/// A deterministic generator (SplitMix64): the same figures on every run.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// `n` directions spread evenly over the sphere (a Fibonacci lattice).
fn fibonacci(n: usize) -> Vec<Vec3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            Vec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// The project's surface offset, coordinate by coordinate (what `whitted::offset_point`
/// and the classic tracer's robust strategy do): [`Real::offset_from_surface`].
fn offset<R: Real>(p: Vec3<R>, n: Vec3<R>) -> Vec3<R> {
    Vec3::new(
        p.x.offset_from_surface(n.x),
        p.y.offset_from_surface(n.y),
        p.z.offset_from_surface(n.z),
    )
}

/// A minray sphere with a plain diffuse material.
fn minray_sphere<R: Real>(centre: Vec3<f64>, radius: f64) -> minray::Sphere<R> {
    minray::Sphere::from_f64(&minray::Sphere::new(
        centre,
        Vec3::new(1.0, 1.0, 1.0),
        radius,
        minray::Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
    ))
}

/// Whether minray's `intersect` counts sphere `s` as hit (before comparing with others).
fn minray_hits<R: Real>(
    s: &minray::Sphere<R>,
    o: Vec3<R>,
    d: Vec3<R>,
    variant: minray::Variant,
    h: minray::HitStrategy,
) -> Option<R> {
    let rules = variant.root_rules::<R>();
    let u = s.minray_root(o, d, &rules, h);
    (rules.accepts(u) && u < rules.initial_tmin).then_some(u)
}

fn collect<P: PixelRenderer>(renderer: &P) -> Vec<Rgb8> {
    let mut out = Vec::new();
    for y in 0..renderer.height() {
        for x in 0..renderer.width() {
            out.push(renderer.pixel_and_samples(x, y).0);
        }
    }
    out
}

/// Pixels with some channel more than 2 off.
fn pixels_off(a: &[Rgb8], b: &[Rgb8]) -> usize {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .filter(|(p, q)| p.r.abs_diff(q.r) > 2 || p.g.abs_diff(q.g) > 2 || p.b.abs_diff(q.b) > 2)
        .count()
}

fn share(part: usize, whole: usize) -> f64 {
    part as f64 / whole.max(1) as f64
}

// ---------------------------------------------------------------------------------------
// 1. Ray/sphere far away: b^2 - c cancels (Hearn and Baker's form)
// ---------------------------------------------------------------------------------------

/// The textbook ray/sphere test (Hearn and Baker; Glassner's *An Introduction to Ray
/// Tracing*): unit `d`, `f = o - c`, `b = f.d`, `c' = f.f - r^2`, roots `-b ± sqrt(b^2 - c')`.
/// Returns the nearest root ahead.
fn naive_sphere<R: Real>(o: Vec3<R>, d: Vec3<R>, centre: Vec3<R>, r: R) -> Option<R> {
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

// ---------------------------------------------------------------------------------------
// 2. The small root cancels in -b ± sqrt(disc)
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// 3. Self-intersection (shadow acne): fixed epsilons against the offset strategy
// ---------------------------------------------------------------------------------------

/// Shadow rays that hit their own sphere, of all shadow rays with `N.L > 0`, from points of
/// a sphere of radius 0.9 at `distance` from the eye (the listing's glass sphere at
/// distance 6): eye rays on a 24 x 24 grid over the sphere, 64 lamp directions each.
///
/// `Original` starts the shadow ray at the hit point and relies on the constant set's
/// epsilons (the listing); `Robust` is cardray's default for narrow formats: stable roots
/// and the origin moved off the surface by [`Real::offset_from_surface`].
fn self_hits<R: Real>(
    h: minray::HitStrategy,
    variant: minray::Variant,
    distance: f64,
    radius: f64,
) -> (usize, usize) {
    let centre64 = Vec3::new(0.0, distance, 0.5 * distance / 6.0);
    let sphere = minray_sphere::<R>(centre64, radius);
    let centre = sphere.centre;
    let (u, w) = frame(centre64.unit());
    let lamps = fibonacci(64);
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

/// The lecture listing's five spheres.
const LISTING: [minray::Sphere<f64>; 5] = [
    minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
    minray::Sphere::from_minray([-1., 8., -0.5, 1., 0.5, 0.2, 1., 0.7, 0.3, 0., 0.05, 1.2]),
    minray::Sphere::from_minray([1., 8., -0.5, 0.1, 0.8, 0.8, 1., 0.3, 0.7, 0., 0., 1.2]),
    minray::Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
    minray::Sphere::from_minray([-3., -3., 12., 0.8, 1., 1., 5., 0., 0., 0., 0.5, 1.5]),
];

fn minray_picture<R: Real>(
    size: u32,
    variant: minray::Variant,
    h: minray::HitStrategy,
) -> Vec<Rgb8> {
    let spheres: Vec<minray::Sphere<R>> = LISTING.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(&spheres, v(0.02, 0.02, 0.02), 25.0);
    let settings = minray::Settings {
        hit_strategy: h,
        ..minray::Settings::square::<R>(size, 3, variant)
    };
    collect(&minray::Renderer::new(&scene, &settings).unwrap())
}

/// Pixels of the listing's scene (`size` x `size`, depth 3) more than 2 off the f64
/// picture (original arithmetic, the byte-identical one).
fn picture_acne<R: Real>(size: u32, variant: minray::Variant, h: minray::HitStrategy) -> usize {
    let reference = minray_picture::<f64>(size, variant, minray::HitStrategy::Original);
    pixels_off(&minray_picture::<R>(size, variant, h), &reference)
}

// ---------------------------------------------------------------------------------------
// 4. Tangent and grazing rays (discriminant near 0)
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// 5. Rays parallel to a plane or polygon (N.D near 0)
// ---------------------------------------------------------------------------------------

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
fn naive_triangle<R: Real>(ray: &Ray<R>, [a, b, c]: [Vec3<R>; 3]) -> Option<R> {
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

// ---------------------------------------------------------------------------------------
// 6. Point in polygon through vertices and along edges; winding against even-odd
// ---------------------------------------------------------------------------------------

/// The crossing test without the half-open rule: an edge counts when `y` lies between its
/// ends *inclusive*, and crosses to the right of `p` (Haines, "Point in Polygon
/// Strategies", warns against exactly this).
fn naive_crossing(vertices: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut inside = false;
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        let between = (a.1 <= p.1 && p.1 <= b.1) || (b.1 <= p.1 && p.1 <= a.1);
        if between {
            let x = a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1);
            if x > p.0 {
                inside = !inside;
            }
        }
    }
    inside
}

/// A 4 x 4 mesh of quadrilaterals over `[0, 4]^2` in the plane `z = 0`, its vertices moved
/// by up to `jitter` (0 for unit squares), counter-clockwise.
fn mesh(jitter: f64) -> Vec<[Vec3<f64>; 4]> {
    let mut rng = Rng(5);
    let mut grid = [[(0.0, 0.0); 5]; 5];
    for (i, row) in grid.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            let inner = (1..4).contains(&i) && (1..4).contains(&j);
            let (dx, dy) = if inner {
                (rng.range(-jitter, jitter), rng.range(-jitter, jitter))
            } else {
                (0.0, 0.0)
            };
            *p = (i as f64 + dx, j as f64 + dy);
        }
    }
    let at = |i: usize, j: usize| Vec3::new(grid[i][j].0, grid[i][j].1, 0.0);
    let mut tiles = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            tiles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    tiles
}

/// The test points: every interior vertex, points at 1/4, 1/2 and 3/4 along every edge
/// that is not on the mesh's border, and the tile centres.
fn mesh_points(tiles: &[[Vec3<f64>; 4]]) -> Vec<Vec3<f64>> {
    let mut points = Vec::new();
    let inner = |p: Vec3<f64>| p.x > 0.0 && p.x < 4.0 && p.y > 0.0 && p.y < 4.0;
    for t in tiles {
        for k in 0..4 {
            let (a, b) = (t[k], t[(k + 1) % 4]);
            // Each edge is shared by two tiles; take it from the one that lists it with
            // a before b in the lexicographic order, so it is tested once.
            if (a.x, a.y) < (b.x, b.y) && inner(a + (b - a) * 0.5) {
                for f in [0.25, 0.5, 0.75] {
                    points.push(a + (b - a) * f);
                }
            }
            if inner(a) && !points.contains(&a) {
                points.push(a);
            }
        }
        points.push((t[0] + t[1] + t[2] + t[3]) * 0.25);
    }
    // Points whose test line (to +x) runs exactly through an interior vertex further right.
    for t in tiles {
        let q = t[0];
        if inner(q) {
            for dx in [0.31, 1.17] {
                let p = Vec3::new(q.x - dx, q.y, 0.0);
                if inner(p) {
                    points.push(p);
                }
            }
        }
    }
    points
}

/// Rays through every test point, straight down and obliquely: how many rays do not hit
/// exactly one tile, for each method.
#[derive(Debug, Clone, Copy, Default)]
struct Tiling {
    rays: usize,
    naive_crossing: usize,
    naive_triangles: usize,
    convex: usize,
    nonzero: usize,
    even_odd: usize,
    triangles: usize,
}

fn tiling<R: Real>(jitter: f64) -> Tiling {
    let tiles = mesh(jitter);
    let converted: Vec<[Vec3<R>; 4]> = tiles.iter().map(|t| t.map(Vec3::from_f64)).collect();
    let mut out = Tiling::default();
    let far = R::from_f64(f64::INFINITY);
    for p in mesh_points(&tiles) {
        for slope in [(0.0, 0.0), (0.3, -0.2)] {
            out.rays += 1;
            let origin = Vec3::new(p.x + slope.0, p.y + slope.1, 1.0);
            let ray = Ray::new(
                Vec3::<R>::from_f64(origin),
                Vec3::<R>::from_f64(Vec3::new(-slope.0, -slope.1, -1.0)),
            );
            let (mut crossing, mut naive_tri, mut convex, mut nonzero, mut even_odd, mut tri) =
                (0, 0, 0, 0, 0, 0);
            for t in &converted {
                // The naive crossing test on the hit point (z = 0 plane: t = origin.z).
                let hit = to64(ray.at(ray.origin.z / -ray.dir.z));
                let flat: Vec<(f64, f64)> =
                    t.iter().map(|q| (q.x.to_f64(), q.y.to_f64())).collect();
                crossing += usize::from(naive_crossing(&flat, (hit.x, hit.y)));
                for (rule, count) in [
                    (FillRule::Convex, &mut convex),
                    (FillRule::NonZero, &mut nonzero),
                    (FillRule::EvenOdd, &mut even_odd),
                ] {
                    *count += usize::from(Polygon::new(t, rule).hits(&ray, R::ZERO, far));
                }
                for half in [[t[0], t[1], t[2]], [t[0], t[2], t[3]]] {
                    naive_tri += usize::from(naive_triangle(&ray, half).is_some());
                    tri += usize::from(Triangle::flat(half).hits(&ray, R::ZERO, far));
                }
            }
            out.naive_crossing += usize::from(crossing != 1);
            out.naive_triangles += usize::from(naive_tri != 1);
            out.convex += usize::from(convex != 1);
            out.nonzero += usize::from(nonzero != 1);
            out.even_odd += usize::from(even_odd != 1);
            out.triangles += usize::from(tri != 1);
        }
    }
    out
}

/// A regular pentagram of radius 1 about the origin, drawn in one stroke.
fn pentagram() -> [Vec3<f64>; 5] {
    let p: Vec<Vec3<f64>> = (0..5)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 + 0.4 * std::f64::consts::PI * f64::from(k);
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    [p[0], p[2], p[4], p[1], p[3]]
}

/// The winding number by summing angles (an independent reference, in f64).
fn winding_by_angles(vertices: &[Vec3<f64>], p: Vec3<f64>) -> i32 {
    let mut sum = 0.0;
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        let (a, b) = (a - p, b - p);
        sum += (a.x * b.y - a.y * b.x).atan2(a.x * b.x + a.y * b.y);
    }
    (sum / std::f64::consts::TAU).round() as i32
}

/// On a grid over the pentagram (plus every point whose `y` is a vertex's, where a test
/// line runs through a vertex): points where each method disagrees with the reference, and
/// how many points have winding number 2 (inside by non-zero, outside by even-odd).
#[derive(Debug, Clone, Copy, Default)]
struct Star {
    points: usize,
    winding_two: usize,
    naive_wrong: usize,
    winding_wrong: usize,
    nonzero_wrong: usize,
    even_odd_wrong: usize,
}

fn star<R: Real>() -> Star {
    let star64 = pentagram();
    let star: Vec<Vec3<R>> = star64.iter().map(|&p| Vec3::from_f64(p)).collect();
    let nonzero = Polygon::new(&star, FillRule::NonZero);
    let even_odd = Polygon::new(&star, FillRule::EvenOdd);
    let flat: Vec<(f64, f64)> = star.iter().map(|q| (q.x.to_f64(), q.y.to_f64())).collect();
    let reference: Vec<Vec3<f64>> = star.iter().map(|&q| to64(q)).collect();
    let mut ys: Vec<f64> = (0..81)
        .map(|j| -1.1 + 2.2 * (f64::from(j) + 0.5) / 81.0)
        .collect();
    ys.extend(reference.iter().map(|q| q.y));
    let mut out = Star::default();
    for &y in &ys {
        for i in 0..81 {
            let x = -1.1 + 2.2 * (f64::from(i) + 0.5) / 81.0;
            let p = Vec3::<R>::from_f64(Vec3::new(x, y, 0.0));
            let p64 = to64(p);
            // Skip points within 1e-6 of an edge or vertex: there the answer is the
            // boundary rule's, which the tiling test checks.
            let near_edge = (0..5).any(|k| {
                let (a, b) = (reference[k], reference[(k + 1) % 5]);
                let e = b - a;
                let s = ((p64 - a).dot(e) / e.dot(e)).clamp(0.0, 1.0);
                norm(p64 - (a + e * s)) < 1e-6
            });
            if near_edge {
                continue;
            }
            out.points += 1;
            let w = winding_by_angles(&reference, p64);
            out.winding_two += usize::from(w == 2);
            out.naive_wrong += usize::from(naive_crossing(&flat, (p64.x, p64.y)) != (w % 2 != 0));
            out.winding_wrong += usize::from(nonzero.winding_number(p) != w);
            out.nonzero_wrong += usize::from(nonzero.contains(p) != (w != 0));
            out.even_odd_wrong += usize::from(even_odd.contains(p) != (w % 2 != 0));
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// 7. Singular and nearly singular transforms
// ---------------------------------------------------------------------------------------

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
    let objects = [whitted::Object::transformed(
        Shape::Sphere(ShapeSphere::new(Vec3::ZERO, R::ONE)),
        geom::Transform::<R>::from_f64(&t),
        0,
    )];
    let materials = [whitted::Material::matte(v::<R>(0.8, 0.8, 0.8))];
    let lights = [whitted::Light::Point {
        position: v::<R>(1.0, 2.0, 5.0),
        colour: v(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        v::<R>(0.0, 0.0, 4.0),
        Vec3::ZERO,
        v(0.0, 1.0, 0.0),
        40.0,
    ));
    let background = v::<R>(0.0, 0.0, 1.0);
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        v(0.1, 0.1, 0.1),
        background,
    );
    let renderer = whitted::Renderer::new(&world, &whitted::Settings::new(32, 32)).ok()?;
    let (mut nan, mut covered) = (0, 0);
    for y in 0..32 {
        for x in 0..32 {
            let (c, _) = renderer.radiance(x, y);
            nan += usize::from(!c.is_finite());
            covered += usize::from(c != background);
        }
    }
    Some((nan, covered))
}

// ---------------------------------------------------------------------------------------
// 8. Fixed-point overflow and underflow
// ---------------------------------------------------------------------------------------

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
    let objects = [whitted::Object::new(
        Shape::Sphere(ShapeSphere::new(v::<R>(0.0, d, 0.0), R::from_f64(d / 10.0))),
        0,
    )];
    let materials = [whitted::Material::matte(v::<R>(0.8, 0.8, 0.8))];
    let lights = [whitted::Light::Point {
        position: v::<R>(0.0, 0.0, d / 10.0 * 3.0),
        colour: v(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        Vec3::ZERO,
        v::<R>(0.0, 1.0, 0.0),
        v(0.0, 0.0, 1.0),
        20.0,
    ));
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        v(0.1, 0.1, 0.1),
        v(0.0, 0.0, 1.0),
    );
    Ok(collect(&whitted::Renderer::new(
        &world,
        &whitted::Settings::new(16, 16),
    )?))
}

// ---------------------------------------------------------------------------------------
// 9. Huge spheres as walls against planes
// ---------------------------------------------------------------------------------------

/// The floor near the camera: a sphere of radius `radius` whose top is `z = 0` (smallpt's
/// walls), or the plane `z = 0` (`radius = None`). Eye at `(0.1, -0.2, 1)`, rays to a 16 x 16
/// grid of floor points within 5 units; from each hit, 16 shadow rays to lamps 10 units up
/// and around, started off the surface as the lecture's renderer does.
///
/// Returns the largest hit-point error (distance from the exact hit of the same ray, in
/// scene units) and the self-shadowed share of shadow rays.
fn wall<R: Real>(radius: Option<f64>) -> (f64, usize, usize) {
    let shape: Shape<'static, R> = match radius {
        Some(r) => Shape::Sphere(ShapeSphere::new(v(0.0, 0.0, -r), R::from_f64(r))),
        None => Shape::Plane(Plane::new(Vec3::ZERO, v(0.0, 0.0, 1.0))),
    };
    let object = whitted::Object::new(shape, 0);
    let eye = Vec3::new(0.1, -0.2, 1.0);
    let lamps: Vec<Vec3<f64>> = fibonacci(32).into_iter().filter(|l| l.z > 0.2).collect();
    let (mut error, mut bad, mut total) = (0.0_f64, 0, 0);
    for i in 0..16 {
        for j in 0..16 {
            let target = Vec3::new(
                -5.0 + 10.0 * f64::from(i) / 15.0,
                -5.0 + 10.0 * f64::from(j) / 15.0,
                0.0,
            );
            let ray = Ray::new(
                Vec3::<R>::from_f64(eye),
                Vec3::<R>::from_f64((target - eye).unit()),
            );
            let Some(hit) = object.intersect(&ray, R::ZERO, R::from_f64(f64::INFINITY)) else {
                continue;
            };
            // The exact hit of this (rounded) ray, in f64 with the stable forms.
            let (o, d) = (to64(ray.origin), to64(ray.dir));
            let exact_t = match radius {
                Some(r) => {
                    let c = Vec3::new(0.0, 0.0, -r);
                    let f = o - c;
                    let b = f.dot(d);
                    let off = f - d * b;
                    let disc = r * r - off.dot(off);
                    let q = -b + disc.sqrt();
                    (f.dot(f) - r * r) / q
                }
                None => -o.z / d.z,
            };
            let p = ray.at(hit.t);
            error = error.max(norm(to64(p) - (o + d * exact_t)));
            let ng = if hit.geometric_normal.dot(ray.dir) < R::ZERO {
                hit.geometric_normal
            } else {
                -hit.geometric_normal
            };
            let above = offset(p, ng);
            for l in &lamps {
                let lamp = Vec3::<R>::from_f64(to64(p) + *l * 10.0);
                let to = lamp - above;
                let dist = to.length();
                let dir = to * (R::ONE / dist);
                if !(ng.dot(dir) > R::ZERO) {
                    continue;
                }
                total += 1;
                bad += usize::from(object.hits(&Ray::new(above, dir), R::ZERO, dist));
            }
        }
    }
    (error, bad, total)
}

/// A red ball on the floor under a point light, seen from (0, -6, 2), at 48 x 48: the
/// floor as a sphere of radius `radius` or as a plane.
fn floor_picture<R: Real>(radius: Option<f64>) -> Vec<Rgb8> {
    let floor = match radius {
        Some(r) => Shape::Sphere(ShapeSphere::new(v(0.0, 0.0, -r), R::from_f64(r))),
        None => Shape::Plane(Plane::new(Vec3::ZERO, v(0.0, 0.0, 1.0))),
    };
    let materials = [
        whitted::Material {
            ambient: R::from_f64(0.2),
            ..whitted::Material::matte(v(0.6, 0.6, 0.6))
        },
        whitted::Material {
            ambient: R::from_f64(0.2),
            specular: R::from_f64(0.5),
            shininess: 20,
            reflection: R::from_f64(0.2),
            ..whitted::Material::matte(v(0.9, 0.2, 0.1))
        },
    ];
    let objects = [
        whitted::Object::new(floor, 0),
        whitted::Object::new(Shape::Sphere(ShapeSphere::new(v(0.0, 0.0, 1.0), R::ONE)), 1),
    ];
    let lights = [whitted::Light::Point {
        position: v(3.0, -3.0, 6.0),
        colour: v(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        v(0.0, -6.0, 2.0),
        v(0.0, 0.0, 1.0),
        v(0.0, 0.0, 1.0),
        40.0,
    ));
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        v(0.2, 0.2, 0.2),
        v(0.1, 0.1, 0.3),
    );
    let settings = whitted::Settings {
        depth: 3,
        ..whitted::Settings::new(48, 48)
    };
    collect(&whitted::Renderer::new(&world, &settings).unwrap())
}

/// The floor alone under a point light high above, seen from (0, -6, 2) at 48 x 48: nothing
/// can shadow it, so a floor pixel showing only the ambient term is self-shadowed (acne).
/// Returns (floor pixels, self-shadowed floor pixels).
fn floor_acne<R: Real>(radius: Option<f64>) -> (usize, usize) {
    let floor = match radius {
        Some(r) => Shape::Sphere(ShapeSphere::new(v(0.0, 0.0, -r), R::from_f64(r))),
        None => Shape::Plane(Plane::new(Vec3::ZERO, v(0.0, 0.0, 1.0))),
    };
    let colour = v::<R>(0.6, 0.6, 0.6);
    let ambient = v::<R>(0.2, 0.2, 0.2);
    let material = whitted::Material {
        ambient: R::from_f64(0.2),
        ..whitted::Material::matte(colour)
    };
    let materials = [material];
    let objects = [whitted::Object::new(floor, 0)];
    let lights = [whitted::Light::Point {
        position: v(3.0, -3.0, 30.0),
        colour: v(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        v(0.0, -6.0, 2.0),
        v(0.0, 0.0, 0.0),
        v(0.0, 0.0, 1.0),
        60.0,
    ));
    let background = v::<R>(0.1, 0.1, 0.3);
    let world = whitted::World::new(&objects, &materials, &lights, camera, ambient, background);
    let renderer = whitted::Renderer::new(&world, &whitted::Settings::new(48, 48)).unwrap();
    // What the tracer computes for a pixel in shadow: the ambient term only.
    let shadowed = ambient.filtered_by(colour) * material.ambient;
    let (mut floor_pixels, mut dark) = (0, 0);
    for y in 0..48 {
        for x in 0..48 {
            let (c, _) = renderer.radiance(x, y);
            if c != background {
                floor_pixels += 1;
                dark += usize::from(c == shadowed);
            }
        }
    }
    (floor_pixels, dark)
}

// ---------------------------------------------------------------------------------------
// 10. Refraction near total internal reflection
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// The tables of docs/stability.md (long sweeps; run with --ignored --nocapture)
// ---------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------
// The tests: naive fails, default holds (figures measured 2026-12-12)
// ---------------------------------------------------------------------------------------

/// The half-decade distances 1e2 ..= 1e6.
fn half_decades(from: i32, to: i32) -> impl Iterator<Item = f64> {
    (2 * from..=2 * to).map(|k| 10f64.powf(f64::from(k) / 2.0))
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

#[test]
fn point_in_polygon_half_open_rule_counts_every_ray_once() {
    // Rays (vertical and oblique) through the vertices, edges and tile centres of a 4 x 4
    // mesh, and through points whose test line runs through a vertex: how many rays do not
    // hit exactly one tile (measured 2026-12-12, of 224):
    //
    // | mesh | naive crossing (inclusive) | naive Moller-Trumbore (inclusive) | Polygon (3 rules) and Triangle |
    // |---|---|---|---|
    // | unit squares, f32 / f64 | 120 / 120 | 148 / 175 | 0 / 0 |
    // | vertices moved by up to 0.2, f32 / f64 | 6 / 18 | 75 / 73 | 0 / 0 |
    let cases = [
        (0.0, tiling::<f32>(0.0), 100, 120),
        (0.0, tiling::<f64>(0.0), 100, 120),
        (0.2, tiling::<f32>(0.2), 1, 50),
        (0.2, tiling::<f64>(0.2), 5, 50),
    ];
    for (jitter, t, crossing, triangles) in cases {
        assert_eq!(t.rays, 224);
        assert_eq!(
            (t.convex, t.nonzero, t.even_odd, t.triangles),
            (0, 0, 0, 0),
            "{jitter}: {t:?}"
        );
        assert!(
            t.naive_crossing >= crossing && t.naive_triangles >= triangles,
            "{jitter}: {t:?}"
        );
    }
}

#[test]
fn winding_and_even_odd_on_a_pentagram() {
    // 6823 points over a pentagram (away from its edges; including every test line through
    // a vertex), against the winding number by summing angles (measured 2026-12-12): 472
    // points (6.9 %, the inner pentagon) have winding number 2, inside by NonZero and outside
    // by EvenOdd; Polygon::winding_number, NonZero and EvenOdd are right on all of them. The
    // naive crossing test is wrong on 5 in f64 (a test line along the star's horizontal
    // edge divides 0 by 0).
    for (name, s) in [("f32", star::<f32>()), ("f64", star::<f64>())] {
        assert_eq!(s.points, 6823, "{name}");
        assert_eq!(s.winding_two, 472, "{name}");
        assert_eq!(
            (s.winding_wrong, s.nonzero_wrong, s.even_odd_wrong),
            (0, 0, 0),
            "{name}"
        );
    }
    assert!(star::<f64>().naive_wrong >= 1);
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
        far_world::<Q16_16>(d).map(|p| pixels_off(&p, &reference))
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

#[test]
fn huge_spheres_as_walls_fail_planes_hold() {
    // The floor near the camera in f32: a sphere of radius R with its top at z = 0 (smallpt's
    // walls) against the plane z = 0 (measured 2026-12-12). 256 eye rays to floor points
    // within 5 units, 13 shadow rays each, started off the surface by the default offset.
    //
    // | floor | plane | R = 1e2 | 1e3 | 1e4 | 1e5 | 1e6 |
    // |---|---|---|---|---|---|---|
    // | f32 hit-point error | 6.1e-7 | 4.0e-4 | 5.2e-5 | 3.9e-4 | 1.2e-2 | 0.12 |
    // | self-shadowed rays, f32 | 0 | 0.8 % | 16 % | 11 % | 0 | 0 |
    // | self-shadowed rays, f64 | 0 | 0.8 % | 17 % | 21 % | 3.9 % | 34 % |
    // | floor pixels in false shadow (floor alone, 48 x 48), f32 | 0 | 5.1 % | 8.9 % | 0.2 % | 7.9 % | 2.6 % |
    // | the same, f64 | 0 | 4.3 % | 7.3 % | 33 % | 19 % | 22 % |
    // | ball on the floor, f32 against f64 (pixels off by > 2, of 2304) | 0 | 30 | 201 | 378 | 332 | 352 |
    //
    // The offset (a few ULPs of the hit point, whose coordinates are small near the camera)
    // is far below the rounding of |E - C|^2 - R^2 for a sphere of radius R: the default
    // offset does not protect huge spheres, in f64 either. Use planes (or boxes) for walls.
    let (error, bad, total) = wall::<f32>(None);
    assert!(
        error < 1e-6 && bad == 0 && total > 3000,
        "{error} {bad}/{total}"
    );
    assert_eq!(wall::<f64>(None).1, 0);
    let (error, _, _) = wall::<f32>(Some(1e5));
    assert!(error > 5e-3, "{error}");
    // Self-shadowing was the failure the offset could not prevent; the sphere test now
    // refuses a root at an origin that lies on the surface to within the rounding of
    // |E - C|^2 (core/src/shapes/sphere.rs), so no radius shadows itself any more.
    for r in [1e2, 1e3, 1e4, 1e5, 1e6] {
        let (_, bad32, total32) = wall::<f32>(Some(r));
        let (_, bad64, total64) = wall::<f64>(Some(r));
        eprintln!("R = {r}: self-shadowed f32 {bad32}/{total32}, f64 {bad64}/{total64}");
        assert!(
            bad32 == 0 && bad64 == 0,
            "R = {r}: {bad32}/{total32}, {bad64}/{total64}"
        );
        let (floor32, dark32) = floor_acne::<f32>(Some(r));
        let (floor64, dark64) = floor_acne::<f64>(Some(r));
        eprintln!("R = {r}: false shadow f32 {dark32}/{floor32}, f64 {dark64}/{floor64}");
        assert!(
            dark32 == 0 && dark64 == 0,
            "R = {r}: {dark32}/{floor32}, {dark64}/{floor64}"
        );
    }
    for (floor, dark) in [floor_acne::<f32>(None), floor_acne::<f64>(None)] {
        assert!(floor > 1500 && dark == 0, "plane: {dark}/{floor}");
    }
    assert_eq!(
        pixels_off(&floor_picture::<f32>(None), &floor_picture::<f64>(None)),
        0
    );
    // The hit points themselves stay as imprecise as the sphere's centre is coarse: f32
    // and f64 pictures of a ball on a 1e5 floor still differ; a plane does not.
    let sphere = pixels_off(
        &floor_picture::<f32>(Some(1e5)),
        &floor_picture::<f64>(Some(1e5)),
    );
    eprintln!("ball on a 1e5 floor, f32 against f64: {sphere} pixels off by more than 2");
    assert!(sphere > 0, "{sphere}");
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

/// `10^k`, exactly as the literal `1ek` reads (`powi` underflows to 0 below 1e-308).
fn pow10(k: i32) -> f64 {
    format!("1e{k}").parse().unwrap()
}

#[test]
#[ignore]
fn print_tables() {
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
    println!("## 2. small root, relative error");
    for k in 1..=16 {
        let ratio = pow10(k);
        let (n32, s32) = small_root::<f32>(ratio);
        let (n64, s64) = small_root::<f64>(ratio);
        println!(
            "ratio 1e{k:2}: f32 naive {n32:9.2e} stable {s32:9.2e}   f64 naive {n64:9.2e} stable {s64:9.2e}"
        );
    }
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
    println!("## 4. grazing");
    for d in [10.0, 100.0, 1e3, 1e4, 1e5] {
        for (name, g) in [("f32", grazing::<f32>(d)), ("f64", grazing::<f64>(d))] {
            println!(
                "d {d:7.0e} {name}: naive {:?}\n      shape {:?}\n      minray {:?}",
                g[0], g[1], g[2]
            );
        }
    }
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
    println!("## 6. tiling");
    for jitter in [0.0, 0.2] {
        println!(
            "jitter {jitter}: f32 {:?}\n            f64 {:?}",
            tiling::<f32>(jitter),
            tiling::<f64>(jitter)
        );
    }
    println!("star f32 {:?}\nstar f64 {:?}", star::<f32>(), star::<f64>());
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
            far_world::<Q16_16>(d).map(|p| pixels_off(&p, &reference)),
            far_world::<Q32_32>(d).map(|p| pixels_off(&p, &reference))
        );
    }
    println!("## 9. walls");
    for r in [
        None,
        Some(1e1),
        Some(1e2),
        Some(1e3),
        Some(1e4),
        Some(1e5),
        Some(1e6),
    ] {
        let (e, b, t) = wall::<f32>(r);
        let (_, b64, t64) = wall::<f64>(r);
        println!("radius {r:?}: f32 error {e:9.2e} self {b}/{t}  f64 self {b64}/{t64}");
    }
    let plane64 = floor_picture::<f64>(None);
    for r in [None, Some(1e2), Some(1e3), Some(1e4), Some(1e5), Some(1e6)] {
        println!(
            "picture {r:?}: f32 vs f64 same model {}, f32 vs f64 plane {}, f64 vs f64 plane {} of 2304",
            pixels_off(&floor_picture::<f32>(r), &floor_picture::<f64>(r)),
            pixels_off(&floor_picture::<f32>(r), &plane64),
            pixels_off(&floor_picture::<f64>(r), &plane64),
        );
    }
    for r in [None, Some(1e2), Some(1e3), Some(1e4), Some(1e5), Some(1e6)] {
        println!(
            "floor acne {r:?}: f32 {:?} f64 {:?}",
            floor_acne::<f32>(r),
            floor_acne::<f64>(r)
        );
    }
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
