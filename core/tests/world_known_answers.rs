//! Known-answer tests of the lecture's renderer: pictures whose right answer is analytic.

mod common;

use cardray::shapes::{Shape, Sphere};
use cardray::{PixelRenderer, Rgb8, Vec3, whitted};

const WHITE: Vec3<f64> = Vec3::new(1.0, 1.0, 1.0);

fn diffuse(colour: Vec3<f64>) -> whitted::Material<f64> {
    whitted::Material {
        ambient: 0.0,
        ..whitted::Material::matte(colour)
    }
}

fn camera() -> whitted::Camera<f64> {
    whitted::Camera::LookAt(whitted::LookAt::pinhole(
        Vec3::new(0.0, -5.0, 0.0),
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, 1.0),
        30.0,
    ))
}

/// A unit sphere at the origin (material 0) seen by [`camera`], no ambient or background.
fn unit_sphere_world<'a>(
    materials: &'a [whitted::Material<f64>],
    lights: &'a [whitted::Light<f64>],
) -> whitted::World<'a, f64> {
    whitted::World::new(
        &UNIT_SPHERE,
        materials,
        lights,
        camera(),
        Vec3::ZERO,
        Vec3::ZERO,
    )
}

const UNIT_SPHERE: [whitted::Object<'static, f64>; 1] = [whitted::Object::new(
    Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0)),
    0,
)];

#[test]
fn furnace_diffuse_sphere_under_uniform_light_is_uniform() {
    // A white Lambertian sphere lit from every direction equally (4000 directional lights
    // of strength s spread evenly over the sphere): the integral of max(0, N.L) over all
    // directions is pi of 4 pi, so every visible point receives 4000 * s / 4 whatever its
    // normal. With s = 1/1000 and kd = 1 that is exactly 1.0 -- the sphere must come out
    // uniformly white (255), and in particular no point may be darkened by its own shadow
    // rays (self-intersection) or by a wrong normal.
    let n = 4000;
    let lights: Vec<whitted::Light<f64>> = common::fibonacci(n)
        .into_iter()
        .map(|d| whitted::Light::Directional {
            direction: d,
            colour: WHITE * (1.0 / 1000.0),
        })
        .collect();
    let materials = [diffuse(WHITE)];
    let world = unit_sphere_world(&materials, &lights);
    let renderer = whitted::Renderer::new(&world, &whitted::Settings::new(24, 24)).unwrap();
    let mut seen = 0;
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for y in 0..24 {
        for x in 0..24 {
            let (c, _) = renderer.radiance(x, y);
            if c == Vec3::ZERO {
                continue; // background
            }
            seen += 1;
            lo = lo.min(c.x);
            hi = hi.max(c.x);
        }
    }
    assert!(seen > 200, "the sphere covers {seen} pixels");
    // Measured 2026-12-12: 0.99994 .. 1.00006 (the lattice's quadrature error). The
    // tolerance, 1 %, is 2.5 picture levels: any self-shadowing or normal error costs far
    // more than that.
    eprintln!("furnace: radiance spans {lo} .. {hi}");
    assert!(lo > 0.99 && hi < 1.01, "radiance spans {lo} .. {hi}");
}

#[test]
fn lambert_sphere_under_one_light_matches_the_analytic_shading() {
    // One directional light; each pixel's colour must be kd * colour * max(0, N.L) with N
    // computed here in closed form from the camera ray and the sphere.
    let light_dir = Vec3::new(-1.0, 1.0, -1.0).unit(); // travelling direction
    let lights = [whitted::Light::Directional {
        direction: light_dir,
        colour: WHITE,
    }];
    let colour = Vec3::new(0.9, 0.6, 0.3);
    let materials = [diffuse(colour)];
    let world = unit_sphere_world(&materials, &lights);
    let (w, h) = (40, 30);
    let renderer = whitted::Renderer::new(&world, &whitted::Settings::new(w, h)).unwrap();
    // The camera's rays, independently: eye (0,-5,0), forward +y, right +x, up +z.
    let tan = (15.0_f64).to_radians().tan();
    let pixel = 2.0 * tan / f64::from(h);
    let mut compared = 0;
    for y in 0..h {
        for x in 0..w {
            let px = (f64::from(x) + 0.5 - f64::from(w) / 2.0) * pixel;
            let py = (f64::from(h) / 2.0 - f64::from(y) - 0.5) * pixel;
            let d = Vec3::new(px, 1.0, py).unit();
            let e = Vec3::new(0.0, -5.0, 0.0);
            // |e + t d|^2 = 1
            let b = e.dot(d);
            let disc = b * b - (e.dot(e) - 1.0);
            let (expected, _) = renderer.pixel_and_samples(x, y);
            if disc <= 1e-9 {
                continue; // skip the silhouette, where a hair's difference flips the pixel
            }
            let t = -b - disc.sqrt();
            let n = e.add_scaled(t, d); // unit sphere at the origin: N = X
            let lambert = n.dot(-light_dir).max(0.0);
            let analytic = Rgb8::new(
                (255.0 * colour.x * lambert).round_ties_even() as u8,
                (255.0 * colour.y * lambert).round_ties_even() as u8,
                (255.0 * colour.z * lambert).round_ties_even() as u8,
            );
            for (a, b) in analytic.to_array().iter().zip(expected.to_array()) {
                assert!(
                    a.abs_diff(b) <= 1,
                    "pixel ({x}, {y}): {analytic:?} vs {expected:?}"
                );
            }
            compared += 1;
        }
    }
    assert!(compared > 300);
}

#[test]
fn pixels_do_not_depend_on_render_order() {
    // Soft shadows, jittered sampling and a thin lens all draw random numbers; each pixel's
    // come from its own stream, so rendering rows bottom-up gives the same bytes.
    let lights = [whitted::Light::Sphere {
        centre: Vec3::new(2.0, -2.0, 3.0),
        radius: 0.7,
        colour: WHITE,
        samples: 3,
    }];
    let materials = [whitted::Material::matte(Vec3::new(0.8, 0.7, 0.6))];
    let objects = [
        whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0)), 0),
        whitted::Object::new(
            Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, -101.0), 100.0)),
            0,
        ),
    ];
    let mut look = whitted::LookAt::pinhole(
        Vec3::new(0.0, -5.0, 0.5),
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, 1.0),
        40.0,
    );
    look.aperture = 0.1;
    look.focus_distance = 5.0;
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        whitted::Camera::LookAt(look),
        Vec3::new(0.1, 0.1, 0.1),
        Vec3::ZERO,
    );
    let settings = whitted::Settings {
        sampling: whitted::Sampling::Jittered { n: 2 },
        seed: 42,
        ..whitted::Settings::new(16, 12)
    };
    let renderer = whitted::Renderer::new(&world, &settings).unwrap();
    let forward: Vec<Rgb8> = (0..12)
        .flat_map(|y| (0..16).map(move |x| (x, y)))
        .map(|(x, y)| renderer.pixel_and_samples(x, y).0)
        .collect();
    let mut backward = vec![Rgb8::default(); forward.len()];
    for y in (0..12).rev() {
        for x in (0..16).rev() {
            backward[(y * 16 + x) as usize] = renderer.pixel_and_samples(x, y).0;
        }
    }
    assert_eq!(forward, backward);
    // And the seed matters.
    let other = whitted::Renderer::new(
        &world,
        &whitted::Settings {
            seed: 43,
            ..settings
        },
    )
    .unwrap();
    let changed = (0..12)
        .flat_map(|y| (0..16).map(move |x| (x, y)))
        .filter(|&(x, y)| other.pixel_and_samples(x, y).0 != forward[(y * 16 + x) as usize])
        .count();
    assert!(changed > 0);
}

#[test]
fn sample_counts_are_reported() {
    let lights = [whitted::Light::Point {
        position: Vec3::new(2.0, -3.0, 3.0),
        colour: WHITE,
    }];
    let materials = [whitted::Material::matte(WHITE)];
    let world = unit_sphere_world(&materials, &lights);
    let count = |sampling| {
        let r = whitted::Renderer::new(
            &world,
            &whitted::Settings {
                sampling,
                ..whitted::Settings::new(8, 8)
            },
        )
        .unwrap();
        let mut row = [Rgb8::default(); 8];
        r.render(
            &mut row,
            &mut cardray::FnSink(|_, _: &[Rgb8]| Ok::<(), ()>(())),
        )
        .unwrap()
        .samples
    };
    assert_eq!(count(whitted::Sampling::Centre), 64);
    assert_eq!(count(whitted::Sampling::Regular { n: 3 }), 64 * 9);
    assert_eq!(count(whitted::Sampling::Jittered { n: 2 }), 64 * 4);
    // Adaptive: 4 corners per pixel, more where the silhouette passes.
    let adaptive = count(whitted::Sampling::Adaptive {
        threshold: 0.05,
        max_depth: 3,
    });
    assert!(adaptive > 64 * 4 && adaptive < 64 * 4 * 20, "{adaptive}");
}
