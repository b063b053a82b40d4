//! minray (spheres only): random scenes of one to four spheres seen from minray's eye (the
//! origin, looking along +y), in both constant sets and both hit strategies, at depths 1 to 8.
//! The picture is 5 x 5, so the centre pixel's ray is exactly `(0, 1, 0)`.

use cardray::{Q16_16, Q32_32, Real, Vec3, minray};
use proptest::prelude::*;

use crate::support::{MILLION, Outcome, QUICK, direction, finite, half_decade, run};

const SIDE: u32 = 5;

/// Where the first sphere is, relative to the centre pixel's ray.
#[derive(Clone, Copy, Debug)]
enum Aim {
    /// Anywhere in front of the eye, or behind it.
    Free,
    /// Its silhouette touches the centre ray (or misses or cuts it by a tiny distance).
    Grazing,
    /// The eye is inside it.
    Inside,
    /// The eye is on its surface (as exactly as `f64` puts it there).
    OnSurface,
}

/// One sphere's numbers other than where it is.
#[derive(Clone, Copy, Debug)]
struct Look {
    colour: [f64; 3],
    /// kd, ks, kt, kl, ir.
    coefficients: [f64; 5],
}

/// One scene and camera.
#[derive(Clone, Debug)]
struct Case {
    aim: Aim,
    /// The first sphere's radius, `10^(k/2)`.
    radius: i32,
    /// The distance along the centre ray of the grazing point, or of the sphere, `10^(k/2)`.
    distance: i32,
    /// Where around the ray (grazing), or in which direction (free, inside).
    around: (f64, f64),
    /// How far outside (+) or inside (-) the silhouette the ray passes, relative to the
    /// radius: `side * 10^-gap`, `side` 0 for an exact tangent.
    side: i32,
    gap: i32,
    first: Look,
    /// The other spheres: direction, distance and radius exponents, look.
    others: Vec<((f64, f64), i32, i32, Look)>,
    /// The angle of view, `10^(k/4)` degrees.
    aov: i32,
    card: bool,
    robust: bool,
    depth: u32,
}

fn look() -> impl Strategy<Value = Look> {
    (
        [0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64],
        (
            0.0..=1.0f64,
            0.0..=1.0f64,
            prop_oneof![Just(0.0), 0.0..=1.0f64],
            prop_oneof![3 => Just(0.0), 1 => 0.0..=1.0f64],
            prop_oneof![Just(1.0), 0.3..3.0f64],
        ),
    )
        .prop_map(|(colour, (kd, ks, kt, kl, ir))| Look {
            colour,
            coefficients: [kd, ks, kt, kl, ir],
        })
}

fn case() -> impl Strategy<Value = Case> {
    let aim = prop_oneof![
        Just(Aim::Free),
        Just(Aim::Grazing),
        Just(Aim::Inside),
        Just(Aim::OnSurface)
    ];
    (
        (aim, -12..=12i32, -6..=12i32, (0.0..1.0f64, 0.0..1.0f64)),
        (-1..=1i32, 1..=30i32, look()),
        prop::collection::vec(
            ((0.0..1.0f64, 0.0..1.0f64), -4..=10i32, -8..=8i32, look()),
            0..=3,
        ),
        (-16..=9i32, any::<bool>(), any::<bool>(), 1..=8u32),
    )
        .prop_map(
            |(
                (aim, radius, distance, around),
                (side, gap, first),
                others,
                (aov, card, robust, depth),
            )| Case {
                aim,
                radius,
                distance,
                around,
                side,
                gap,
                first,
                others,
                aov,
                card,
                robust,
                depth,
            },
        )
}

fn sphere(centre: Vec3<f64>, radius: f64, look: &Look) -> minray::Sphere<f64> {
    let [kd, ks, kt, kl, ir] = look.coefficients;
    let [r, g, b] = look.colour;
    minray::Sphere::new(
        centre,
        Vec3::new(r, g, b),
        radius,
        minray::Material::new(kd, ks, kt, kl, ir),
    )
}

/// The scene in `f64`, as a file would give it.
fn spheres(case: &Case) -> Vec<minray::Sphere<f64>> {
    let r = half_decade(case.radius);
    let d = half_decade(case.distance);
    let (u, v) = case.around;
    let centre = match case.aim {
        Aim::Free => direction(u, v) * d,
        Aim::Grazing => {
            let a = std::f64::consts::TAU * u;
            let reach = r * (1.0 + f64::from(case.side) * 10f64.powi(-case.gap));
            Vec3::new(reach * a.cos(), d, reach * a.sin())
        }
        Aim::Inside => direction(u, v) * (r * v),
        Aim::OnSurface => direction(u, v) * r,
    };
    let mut out = vec![sphere(centre, r, &case.first)];
    for &((u, v), distance, radius, ref look) in &case.others {
        out.push(sphere(
            direction(u, v) * half_decade(distance),
            half_decade(radius),
            look,
        ));
    }
    out
}

fn check<R: Real>(case: Case) -> Result<Outcome, TestCaseError> {
    let spheres64 = spheres(&case);
    let ambient = Vec3::new(0.02, 0.02, 0.02);
    let aov = 10f64.powf(f64::from(case.aov) / 4.0).min(179.9);
    // What `cardray` does: the f64 scene checked for the format's range first.
    let scene64 = minray::Scene::new(&spheres64, ambient, aov);
    if scene64.check_range::<R>().is_err() {
        return Ok(Outcome::Refused);
    }
    let spheres: Vec<minray::Sphere<R>> = spheres64.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(ambient), aov);
    let settings = minray::Settings {
        width: SIDE,
        height: SIDE,
        depth: case.depth,
        variant: if case.card {
            minray::Variant::Card
        } else {
            minray::Variant::Listing
        },
        hit_strategy: if case.robust {
            minray::HitStrategy::Robust
        } else {
            minray::HitStrategy::Original
        },
    };
    let Ok(renderer) = minray::Renderer::new(&scene, &settings) else {
        return Ok(Outcome::Refused);
    };
    for y in 0..SIDE {
        for x in 0..SIDE {
            finite(renderer.radiance(x, y), (x, y))?;
        }
    }
    Ok(Outcome::Traced(u64::from(SIDE * SIDE)))
}

fn sweep<R: Real>(rays: u64) {
    run(
        &format!("minray, {}", R::NAME),
        rays,
        u64::from(SIDE * SIDE),
        case(),
        check::<R>,
    );
}

#[test]
fn minray_f64() {
    sweep::<f64>(QUICK);
}

#[test]
fn minray_f32() {
    sweep::<f32>(QUICK);
}

#[test]
fn minray_q16_16() {
    sweep::<Q16_16>(QUICK);
}

#[test]
fn minray_q32_32() {
    sweep::<Q32_32>(QUICK);
}

#[test]
#[ignore]
fn minray_million() {
    sweep::<f64>(MILLION);
    sweep::<f32>(MILLION);
    sweep::<Q16_16>(MILLION);
    sweep::<Q32_32>(MILLION);
}
