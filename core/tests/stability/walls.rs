//! Huge spheres as walls (smallpt's radius 1e5) against planes.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::output::Difference;
use cardray::shapes::{Plane, Shape, Sphere as ShapeSphere};
use cardray::{Ray, Real, Rgb8, Vec3, whitted};

use super::common;
use super::helpers::*;

/// The floor `z = 0`: the top of a sphere of radius `radius` (smallpt's walls), or the
/// plane (`radius = None`).
fn floor<R: Real>(radius: Option<f64>) -> Shape<'static, R> {
    match radius {
        Some(r) => Shape::Sphere(ShapeSphere::new(v(0.0, 0.0, -r), R::from_f64(r))),
        None => Shape::Plane(Plane::new(Vec3::ZERO, v(0.0, 0.0, 1.0))),
    }
}

/// The floor near the camera: a sphere of radius `radius` whose top is `z = 0` (smallpt's
/// walls), or the plane `z = 0` (`radius = None`). Eye at `(0.1, -0.2, 1)`, rays to a 16 x 16
/// grid of floor points within 5 units; from each hit, 16 shadow rays to lamps 10 units up
/// and around, started off the surface as the lecture's renderer does.
///
/// Returns the largest hit-point error (distance from the exact hit of the same ray, in
/// scene units) and the self-shadowed share of shadow rays.
fn wall<R: Real>(radius: Option<f64>) -> (f64, usize, usize) {
    let shape = floor::<R>(radius);
    let object = whitted::Object::new(shape, 0);
    let eye = Vec3::new(0.1, -0.2, 1.0);
    let lamps: Vec<Vec3<f64>> = common::fibonacci(32)
        .into_iter()
        .filter(|l| l.z > 0.2)
        .collect();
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
    common::ball_on_floor(floor::<R>(radius), 1.0, 48)
}

/// Pixels of `a` with some channel more than 2 off `b`.
fn off(a: &[Rgb8], b: &[Rgb8]) -> u64 {
    Difference::of(a, b).unwrap().pixels_off_by_more_than(2)
}

/// The floor alone under a point light high above, seen from (0, -6, 2) at 48 x 48: nothing
/// can shadow it, so a floor pixel showing only the ambient term is self-shadowed (acne).
/// Returns (floor pixels, self-shadowed floor pixels).
fn floor_acne<R: Real>(radius: Option<f64>) -> (usize, usize) {
    let floor = floor::<R>(radius);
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
        off(&floor_picture::<f32>(None), &floor_picture::<f64>(None)),
        0
    );
    // The hit points themselves stay as imprecise as the sphere's centre is coarse: f32
    // and f64 pictures of a ball on a 1e5 floor still differ; a plane does not.
    let sphere = off(
        &floor_picture::<f32>(Some(1e5)),
        &floor_picture::<f64>(Some(1e5)),
    );
    eprintln!("ball on a 1e5 floor, f32 against f64: {sphere} pixels off by more than 2");
    assert!(sphere > 0, "{sphere}");
}

pub(crate) fn print_table() {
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
            off(&floor_picture::<f32>(r), &floor_picture::<f64>(r)),
            off(&floor_picture::<f32>(r), &plane64),
            off(&floor_picture::<f64>(r), &plane64),
        );
    }
    for r in [None, Some(1e2), Some(1e3), Some(1e4), Some(1e5), Some(1e6)] {
        println!(
            "floor acne {r:?}: f32 {:?} f64 {:?}",
            floor_acne::<f32>(r),
            floor_acne::<f64>(r)
        );
    }
}
