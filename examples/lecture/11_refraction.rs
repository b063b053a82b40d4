//! # 11 Refraction: Snell's law and total internal reflection
//!
//! A transparent surface sends a second new ray *through* itself, bent by Snell's law:
//!
//! ```text
//! n_1 sin θ_1 = n_2 sin θ_2
//! ```
//!
//! with `n` the index of refraction (air 1, water 1.33, glass 1.5, diamond 2.42). In
//! vector form, with `η = n_1 / n_2`, unit `D` and `N` facing the ray, `cos θ_1 = -D . N`:
//!
//! ```text
//! k = 1 - η^2 (1 - cos^2 θ_1)                 (that is, cos^2 θ_2)
//! D' = η D + (η cos θ_1 - sqrt(k)) N
//! ```
//!
//! (minray's `vcomb(eta, D, vcomb(eta*d - sqrt(e), N, black))`). Going from a dense medium
//! to a thinner one (`η > 1`), `k` is negative beyond the *critical angle*
//! `θ_c = asin(n_2 / n_1)` (41.8° out of glass): Snell's law has no solution and all the
//! light is reflected. That is *total internal reflection*.
//!
//! The first panel is three glass spheres of index 1.1, 1.5 and 2.42 in front of a
//! checkerboard: the larger `n`, the stronger the bending (a sphere of high index
//! turns the world behind it upside down). The second is a glass cube (`n = 1.5`) through
//! the core's renderer. The third follows the same eye rays through the cube with the
//! formulas above (the hits are the core's `whitted::Object::intersect`) and colours each pixel
//! by how many times its ray is totally internally reflected before it gets out: the cube's
//! side faces shine like mirrors from inside. A sphere never does this: a ray that got in
//! meets the surface again at the angle it entered, below the critical angle.
//!
//! Read the `transmission` branch of `whitted::Tracer::trace` in `core/src/whitted/tracer.rs` and
//! `whitted::Material::glass` in `core/src/whitted/material.rs` beside this.
//!
//! Run: `cargo run --release --example 11-refraction`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{AaBox, FillRule, Plane, Polygon, Shape, Sphere};
use cardray::{Ray, Vec3, geom, whitted};
use common::{BACKDROP, Canvas, Pinhole, Res, dark_squares, grid, ms, render_world, rgb};

const W: u32 = 256;
const H: u32 = 192;
const GLASS_INDEX: f64 = 1.5;

/// Clear glass with a highlight.
const fn glass(n: f64) -> whitted::Material<f64> {
    whitted::Material {
        specular: 0.6,
        shininess: 120,
        ..whitted::Material::glass(n)
    }
}

static MATERIALS: [whitted::Material<f64>; 8] = [
    whitted::Material::matte(Vec3::new(0.85, 0.85, 0.82)),
    whitted::Material::matte(Vec3::new(0.2, 0.22, 0.3)),
    whitted::Material::matte(Vec3::new(0.9, 0.3, 0.2)),
    whitted::Material::matte(Vec3::new(0.95, 0.75, 0.2)),
    glass(1.1),
    glass(GLASS_INDEX),
    glass(2.42),
    whitted::Material::matte(Vec3::new(0.25, 0.6, 0.9)),
];

/// What stands behind the glass.
static BACKGROUND: [whitted::Object<'static, f64>; 5] = [
    whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        0,
    ),
    whitted::Object::new(
        Shape::Sphere(Sphere::new(Vec3::new(-2.4, 4.0, 0.8), 0.8)),
        2,
    ),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(2.6, 4.5, 0.8), 0.8)), 7),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 3.2, 0.7), 0.7)), 3),
    whitted::Object::new(
        Shape::AaBox(AaBox::new(
            Vec3::new(-1.0, 6.0, 0.0),
            Vec3::new(1.0, 6.5, 3.0),
        )),
        7,
    ),
];

static SPHERES: [whitted::Object<'static, f64>; 3] = [
    whitted::Object::new(
        Shape::Sphere(Sphere::new(Vec3::new(-2.1, 0.0, 0.9), 0.9)),
        4,
    ),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 0.9), 0.9)), 5),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(2.1, 0.0, 0.9), 0.9)), 6),
];

static LIGHTS: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: Vec3::new(-2.0, 2.5, 9.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];

/// The unit cube turned 35° about z, tilted 25° about x, lifted to stand on one corner's
/// height of 1.6.
fn cube_transform() -> Res<geom::Transform<f64>> {
    let (sz, cz) = 35.0_f64.to_radians().sin_cos();
    let (sx, cx) = 25.0_f64.to_radians().sin_cos();
    let s = 1.1;
    // Rz * Rx, each column scaled by s.
    let m = [
        [cz * s, -sz * cx * s, sz * sx * s, 0.0],
        [sz * s, cz * cx * s, -cz * sx * s, 0.0],
        [0.0, sx * s, cx * s, 1.6],
    ];
    Ok(geom::Transform::<f64>::try_from_rows(m).map_err(geom::TransformError::reason)?)
}

/// `D` refracted at a surface with unit normal `n` facing it, for `eta = n_1 / n_2`;
/// `None` for total internal reflection.
fn refract(d: Vec3<f64>, n: Vec3<f64>, eta: f64) -> Option<Vec3<f64>> {
    let cos_i = -d.dot(n);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    (k >= 0.0).then(|| (d * eta).add_scaled(eta * cos_i - k.sqrt(), n).unit())
}

/// `D` mirrored about `n`.
fn reflect(d: Vec3<f64>, n: Vec3<f64>) -> Vec3<f64> {
    d.add_scaled(-2.0 * d.dot(n), n)
}

/// How many total internal reflections the eye ray suffers inside `cube` before leaving
/// (at most 8), or `None` if it misses.
fn internal_reflections(cube: &whitted::Object<'_, f64>, ray: &Ray<f64>) -> Option<u32> {
    let entry = cube.intersect(ray, 0.0, f64::INFINITY)?;
    let mut p = ray.at(entry.t);
    let mut d = refract(ray.dir, entry.normal, 1.0 / GLASS_INDEX)?;
    for bounces in 0..8 {
        // Inside: the next hit is where the ray meets the surface from within.
        let inside = Ray::new(p, d);
        let exit = cube.intersect(&inside, 1e-9, f64::INFINITY)?;
        p = inside.at(exit.t);
        let n = -exit.normal; // facing the ray, which travels outward
        match refract(d, n, GLASS_INDEX) {
            Some(_) => return Some(bounces),
            None => d = reflect(d, n),
        }
    }
    Some(8)
}

fn main() -> Res {
    let tiles = dark_squares(10, 1.0);
    let mut scene: Vec<whitted::Object<'_, f64>> = tiles
        .iter()
        .map(|square| {
            whitted::Object::new(Shape::Polygon(Polygon::new(square, FillRule::Convex)), 1)
        })
        .collect();
    scene.extend_from_slice(&BACKGROUND);
    let (eye, target, up) = (
        Vec3::new(0.0, -7.5, 2.6),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
    );
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(eye, target, up, 36.0));
    let settings = whitted::Settings {
        depth: 6,
        ..whitted::Settings::new(W, H)
    };

    let mut with_spheres = scene.clone();
    with_spheres.extend_from_slice(&SPHERES);
    let world = |objects| {
        whitted::World::new(
            objects,
            &MATERIALS,
            &LIGHTS,
            camera,
            Vec3::new(0.2, 0.2, 0.22),
            BACKDROP,
        )
    };
    let spheres = render_world(&world(&with_spheres), &settings)?;

    let cube = whitted::Object::transformed(
        Shape::AaBox(AaBox::new(
            Vec3::new(-0.5, -0.5, -0.5),
            Vec3::new(0.5, 0.5, 0.5),
        )),
        cube_transform()?,
        5,
    );
    let mut with_cube = scene.clone();
    with_cube.push(cube);
    let glass_cube = render_world(&world(&with_cube), &settings)?;

    // Total internal reflection, followed by hand.
    let colours = [
        Vec3::new(0.25, 0.7, 0.65),
        Vec3::new(0.98, 0.7, 0.25),
        Vec3::new(0.95, 0.35, 0.25),
        Vec3::new(0.75, 0.2, 0.55),
    ];
    let pinhole = Pinhole::new(eye, target, up, 36.0, W, H);
    let (mut inside, mut trapped) = (0u32, 0u32);
    let tir = Canvas::from_fn(W, H, |x, y| {
        let faded = glass_cube.canvas.get(x, y);
        let Some(bounces) = internal_reflections(&cube, &pinhole.ray(x, y)) else {
            let grey = (u16::from(faded.r) + u16::from(faded.g) + u16::from(faded.b)) / 9;
            return rgb(Vec3::new(1.0, 1.0, 1.0) * (f64::from(grey) / 255.0));
        };
        inside += 1;
        if bounces > 0 {
            trapped += 1;
        }
        rgb(colours[bounces.min(3) as usize])
    });

    let path = grid(
        &[
            (&spheres.canvas, "glass spheres, n = 1.1, 1.5, 2.42"),
            (&glass_cube.canvas, "a glass cube, n = 1.5"),
            (&tir, "total internal reflections: 0 1 2 3+"),
        ],
        3,
    )
    .save("11-refraction")?;
    println!(
        "wrote {}: critical angle out of glass {:.1}°; {:.0} % of the eye rays through the cube \
         are totally internally reflected at least once; renders {} + {}",
        path.display(),
        (1.0 / GLASS_INDEX).asin().to_degrees(),
        100.0 * f64::from(trapped) / f64::from(inside.max(1)),
        ms(spheres.time),
        ms(glass_cube.time)
    );
    Ok(())
}
