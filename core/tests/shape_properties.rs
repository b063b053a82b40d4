//! Property tests for the quadric, plane and box shapes: for random shapes and rays, in
//! `f64` and `f32`,
//!
//! - a reported hit has a finite `t` in the open interval and finite unit normals:
//!   `| |N| - 1 | <= 1e-12` in f64 and `1e-6` in f32 (tighter than the 1e-6 / 1e-3 asked
//!   for; about 2 ULPs are observed),
//! - the hit point `ray.at(t)`, computed in the shape's own precision, lies on the surface:
//!   its signed distance is within `SURFACE * S`, where `S = 1 + |E| + 3 |D| + |X| + size`
//!   is the scene's scale; `SURFACE` is 1e-13 for f64 and 1e-5 for f32 (observed maxima
//!   over 160 000 rays per shape: 8e-16 and 3.4e-7, i.e. a few ULPs of the scale),
//! - the normal faces outward: from an origin clearly outside the solid (signed distance
//!   above the margin) the first hit has `N.D < 0`, from clearly inside `N.D > 0`; a
//!   grazing hit may be off by `FACING` in `N.D / |D|` (1e-9 f64, 1e-3 f32),
//! - it is the nearest: asking again with `t_max = t` finds nothing, and wherever the ray,
//!   sampled along its length, is clearly on the other side of the surface from its
//!   origin, a hit was reported no later than that sample (no missed hits),
//! - rays made of special values (0, ±inf, NaN, huge, tiny) never panic and never give a
//!   non-finite hit.
//!
//! The signed distances are exact for the sphere, plane, infinite cylinder and infinite
//! cone, and for capped shapes and boxes the usual `max` of the pieces' distances, which
//! is zero exactly on the surface, has the right sign, and is within a factor `sqrt(3)` of
//! the true distance near it.

use cardray::shapes::{AaBox, Cone, Cylinder, Extent, Plane, Sphere, SurfaceHit};
use cardray::{Ray, Real, Vec3};
use proptest::prelude::*;

type V = Vec3<f64>;

/// Tolerances for one number format.
struct Tol {
    /// Surface residual, relative to the scene scale.
    surface: f64,
    /// `| |N| - 1 |`.
    unit: f64,
    /// How far `N.D / |D|` may be on the wrong side of 0 (grazing hits).
    facing: f64,
}

const F64: Tol = Tol {
    surface: 1e-13,
    unit: 1e-12,
    facing: 1e-9,
};

const F32: Tol = Tol {
    surface: 1e-5,
    unit: 1e-6,
    facing: 1e-3,
};

fn to64<R: Real>(v: Vec3<R>) -> V {
    Vec3::new(v.x.to_f64(), v.y.to_f64(), v.z.to_f64())
}

fn from64<R: Real>(v: V) -> Vec3<R> {
    Vec3::from_f64(v)
}

type Intersect<S, R> = fn(&S, &Ray<R>, R, R) -> Option<SurfaceHit<R>>;

/// Checks one ray against one shape (see the module docs for what is checked).
fn check<R: Real, S>(
    shape: &S,
    intersect: Intersect<S, R>,
    sd: fn(&S, V) -> f64,
    size: f64,
    (origin, dir): (V, V),
    tol: &Tol,
) -> Result<(), TestCaseError> {
    let ray = Ray::new(from64::<R>(origin), from64::<R>(dir));
    // The ray as the shape sees it, exactly, in f64.
    let (e, d) = (to64(ray.origin), to64(ray.dir));
    let t_max = R::from_f64(1e6);
    let hit = intersect(shape, &ray, R::ZERO, t_max);
    let scale = 1.0 + e.length() + 3.0 * d.length() + size;
    let margin = 10.0 * tol.surface * scale;
    let sd_e = sd(shape, e);
    if let Some(h) = hit {
        prop_assert!(h.t.is_finite() && h.normal.is_finite() && h.geometric_normal.is_finite());
        prop_assert!(R::ZERO < h.t && h.t < t_max, "t = {:?}", h.t);
        let p = to64(ray.at(h.t));
        let scale = scale + p.length();
        let residual = sd(shape, p);
        prop_assert!(
            residual.abs() <= tol.surface * scale,
            "point {p:?} is {residual:e} off the surface (scale {scale})"
        );
        let n = to64(h.normal);
        prop_assert!((n.length() - 1.0).abs() <= tol.unit, "|N| = {}", n.length());
        prop_assert!((to64(h.geometric_normal).length() - 1.0).abs() <= tol.unit);
        let cos = n.dot(d) / d.length();
        if sd_e > margin {
            prop_assert!(cos < tol.facing, "from outside, N.D/|D| = {cos:e}");
        } else if sd_e < -margin {
            prop_assert!(cos > -tol.facing, "from inside, N.D/|D| = {cos:e}");
        }
        prop_assert!(
            intersect(shape, &ray, R::ZERO, h.t).is_none(),
            "a nearer hit exists"
        );
    }
    // Completeness: the first sample clearly across the surface bounds the hit.
    if sd_e.abs() > margin {
        for k in 1..=60 {
            let t = f64::from(k) * 0.05;
            let s = sd(shape, e.add_scaled(t, d));
            if s.abs() > margin && (s > 0.0) != (sd_e > 0.0) {
                let found = hit.map(|h| h.t.to_f64());
                prop_assert!(
                    found.is_some_and(|ht| ht <= t * (1.0 + 1e-6)),
                    "crossed the surface by t = {t}, but the hit is {found:?}"
                );
                break;
            }
        }
    }
    Ok(())
}

fn max3(a: f64, b: f64, c: f64) -> f64 {
    a.max(b).max(c)
}

fn sd_sphere<R: Real>(s: &Sphere<R>, p: V) -> f64 {
    (p - to64(s.centre)).length() - s.radius.to_f64()
}

fn sd_plane<R: Real>(s: &Plane<R>, p: V) -> f64 {
    let n = to64(s.normal);
    n.dot(p - to64(s.point)) / n.length()
}

fn cuts<R: Real>(extent: &Extent<R>, z: f64) -> f64 {
    match *extent {
        Extent::Infinite => f64::NEG_INFINITY,
        Extent::Capped { z_min, z_max } => (z_min.to_f64() - z).max(z - z_max.to_f64()),
    }
}

fn sd_cylinder<R: Real>(s: &Cylinder<R>, p: V) -> f64 {
    let rho = p.x.hypot(p.y);
    (rho - s.radius.to_f64()).max(cuts(&s.extent, p.z))
}

fn sd_cone<R: Real>(s: &Cone<R>, p: V) -> f64 {
    let rho = p.x.hypot(p.y);
    ((rho - p.z.abs()) * core::f64::consts::FRAC_1_SQRT_2).max(cuts(&s.extent, p.z))
}

fn sd_box<R: Real>(s: &AaBox<R>, p: V) -> f64 {
    let (lo, hi) = (to64(s.min), to64(s.max));
    max3(
        (lo.x - p.x).max(p.x - hi.x),
        (lo.y - p.y).max(p.y - hi.y),
        (lo.z - p.z).max(p.z - hi.z),
    )
}

fn point(r: f64) -> impl Strategy<Value = V> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A ray from anywhere in a cube of half-width `reach`, aimed near the scene's middle (so
/// most rays hit something), its direction scaled by 0.1 to 10 (local-space rays are not
/// unit length).
fn ray_from(reach: f64) -> impl Strategy<Value = (V, V)> {
    (point(reach), point(6.0), point(0.3), -1.0..1.0_f64).prop_filter_map(
        "direction too short",
        |(origin, target, jitter, log_scale)| {
            let dir = (target - origin + jitter) * 10.0_f64.powf(log_scale);
            (dir.length() > 1e-3).then_some((origin, dir))
        },
    )
}

/// Eight rays, a quarter of them from far away (up to 1000 units: the case where the naive
/// discriminant and, for the cone, the constant term lose digits).
fn rays() -> impl Strategy<Value = Vec<(V, V)>> {
    proptest::collection::vec(prop_oneof![3 => ray_from(10.0), 1 => ray_from(1000.0)], 8)
}

fn extent() -> impl Strategy<Value = Extent<f64>> {
    prop_oneof![
        Just(Extent::Infinite),
        (-5.0..5.0_f64, 0.1..10.0_f64).prop_map(|(z_min, h)| Extent::Capped {
            z_min,
            z_max: z_min + h,
        }),
    ]
}

fn extent32(e: Extent<f64>) -> Extent<f32> {
    match e {
        Extent::Infinite => Extent::Infinite,
        Extent::Capped { z_min, z_max } => Extent::Capped {
            z_min: z_min as f32,
            z_max: z_max as f32,
        },
    }
}

/// One of a few awkward values, or an ordinary one.
fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(1.0),
        Just(-1.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e-300),
        Just(1e-30),
        -10.0..10.0_f64,
    ]
}

fn special_ray() -> impl Strategy<Value = (V, V)> {
    (
        special(),
        special(),
        special(),
        special(),
        special(),
        special(),
    )
        .prop_map(|(a, b, c, x, y, z)| (Vec3::new(a, b, c), Vec3::new(x, y, z)))
}

/// Runs `intersect` on a special-value ray: no panic, and any hit is finite.
fn finite_or_none<R: Real, S>(
    shape: &S,
    intersect: Intersect<S, R>,
    (o, d): (V, V),
) -> Result<(), TestCaseError> {
    let ray = Ray::new(from64::<R>(o), from64::<R>(d));
    for (t_min, t_max) in [(0.0, f64::INFINITY), (-1e30, 1e30), (0.0, f64::NAN)] {
        if let Some(h) = intersect(shape, &ray, R::from_f64(t_min), R::from_f64(t_max)) {
            prop_assert!(h.t.is_finite() && h.normal.is_finite(), "{h:?} for {ray:?}");
            prop_assert!(h.geometric_normal.is_finite());
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn sphere(centre in point(4.0), radius in 0.1..5.0_f64, rays in rays()) {
        let s = Sphere::new(centre, radius);
        let s32 = Sphere::new(from64::<f32>(centre), radius as f32);
        let size = centre.length() + radius;
        for r in rays {
            check(&s, Sphere::intersect, sd_sphere, size, r, &F64)?;
            check(&s32, Sphere::intersect, sd_sphere, size, r, &F32)?;
        }
    }

    #[test]
    fn plane(at in point(4.0), normal in point(3.0), rays in rays()) {
        prop_assume!(normal.length() > 0.1);
        let s = Plane::new(at, normal);
        let s32 = Plane::new(from64::<f32>(at), from64::<f32>(normal));
        let size = at.length();
        for r in rays {
            check(&s, Plane::intersect, sd_plane, size, r, &F64)?;
            check(&s32, Plane::intersect, sd_plane, size, r, &F32)?;
        }
    }

    #[test]
    fn cylinder(radius in 0.1..5.0_f64, extent in extent(), rays in rays()) {
        let s = Cylinder::new(radius, extent);
        let s32 = Cylinder::new(radius as f32, extent32(extent));
        let size = radius + 10.0;
        for r in rays {
            check(&s, Cylinder::intersect, sd_cylinder, size, r, &F64)?;
            check(&s32, Cylinder::intersect, sd_cylinder, size, r, &F32)?;
        }
    }

    #[test]
    fn cone(extent in extent(), rays in rays()) {
        let s = Cone::new(extent);
        let s32 = Cone::new(extent32(extent));
        for r in rays {
            check(&s, Cone::intersect, sd_cone, 10.0, r, &F64)?;
            check(&s32, Cone::intersect, sd_cone, 10.0, r, &F32)?;
        }
    }

    #[test]
    fn aabox(min in point(5.0), size in (0.01..8.0_f64, 0.01..8.0_f64, 0.01..8.0_f64),
             rays in rays()) {
        let max = min + Vec3::new(size.0, size.1, size.2);
        let s = AaBox::new(min, max);
        let s32 = AaBox::new(from64::<f32>(min), from64::<f32>(max));
        prop_assert_eq!(s32.validate(), Ok(()));
        let scale = min.length() + max.length();
        for r in rays {
            check(&s, AaBox::intersect, sd_box, scale, r, &F64)?;
            check(&s32, AaBox::intersect, sd_box, scale, r, &F32)?;
        }
    }

    #[test]
    fn special_values_never_give_non_finite_hits(r in special_ray(), extent in extent()) {
        let sphere = Sphere::new(Vec3::new(0.0, 0.0, 1.0), 2.0);
        finite_or_none::<f64, _>(&sphere, Sphere::intersect, r)?;
        finite_or_none::<f32, _>(&Sphere::new(Vec3::new(0.0, 0.0, 1.0), 2.0), Sphere::intersect, r)?;
        let plane = Plane::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 1.0));
        finite_or_none::<f64, _>(&plane, Plane::intersect, r)?;
        let cyl = Cylinder::new(2.0, extent);
        finite_or_none::<f64, _>(&cyl, Cylinder::intersect, r)?;
        finite_or_none::<f32, _>(&Cylinder::new(2.0, extent32(extent)), Cylinder::intersect, r)?;
        finite_or_none::<f64, _>(&Cone::new(extent), Cone::intersect, r)?;
        finite_or_none::<f32, _>(&Cone::new(extent32(extent)), Cone::intersect, r)?;
        let bx = AaBox::new(Vec3::new(-1.0, -2.0, -3.0), Vec3::new(1.0, 2.0, 3.0));
        finite_or_none::<f64, _>(&bx, AaBox::intersect, r)?;
        finite_or_none::<f32, _>(&AaBox::new(from64(bx.min), from64(bx.max)), AaBox::intersect, r)?;
    }
}
