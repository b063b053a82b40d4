//! # 08 Illumination: ambient + diffuse + specular
//!
//! "The total illumination at P is"
//!
//! ```text
//! I(P) = k_A + k_D (N . L) + k_S (R . E)^n      summed over all lights L,
//! R = L - 2 (L . N) N
//! ```
//!
//! `k_A` is the ambient light (a constant glow so nothing is pitch black), `k_D (N . L)`
//! Lambert's diffuse term (brightest where the surface faces the light), and
//! `k_S (R . E)^n` Phong's highlight: `R` mirrors the light direction about the normal,
//! and the highlight is where it lines up with the eye ray `E`; the exponent `n` sets how
//! tight it is. The lecture's loop:
//!
//! ```text
//! for (each light L_i): if (N . L) > 0 [and a ray from P can reach L_i]:
//!     diffuse += k_D (N . L);  specular += k_S (R . E)^n
//! intensity at P = ambient + diffuse + specular
//! ```
//!
//! The panels render one scene four times through the core's renderer, with materials
//! that keep one term each (`whitted::Material`'s `ambient`, `diffuse`, `specular`,
//! `shininess`; read `core/src/whitted/material.rs` and `whitted::Tracer::direct` in
//! `core/src/whitted/tracer.rs`), then all three. The spheres' exponents are `n` = 5, 30 and
//! 300, left to right. The core includes the optional shadow test, so the diffuse panel
//! already shows shadows (example 09). The example checks, pixel by pixel with
//! `whitted::Renderer::radiance`, that the last panel is exactly the sum of the first three.
//!
//! Run: `cargo run --release --example 08-shading`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{Plane, Shape, Sphere};
use cardray::{Vec3, whitted};
use common::{BACKDROP, Res, grid, ms, render_world};

const W: u32 = 256;
const H: u32 = 192;

/// The full materials: three glossy spheres (shininess 5, 30, 300) and a matte floor.
const FULL: [whitted::Material<f64>; 4] = [
    glossy(Vec3::new(0.9, 0.25, 0.2), 5),
    glossy(Vec3::new(0.25, 0.75, 0.3), 30),
    glossy(Vec3::new(0.25, 0.45, 0.95), 300),
    whitted::Material::matte(Vec3::new(0.6, 0.6, 0.62)),
];

const fn glossy(colour: Vec3<f64>, shininess: u32) -> whitted::Material<f64> {
    whitted::Material {
        ambient: 1.0,
        diffuse: 0.75,
        specular: 0.6,
        shininess,
        ..whitted::Material::matte(colour)
    }
}

/// The materials with each term scaled by `a`, `d`, `s` (1 keeps it, 0 removes it).
const fn terms(a: f64, d: f64, s: f64) -> [whitted::Material<f64>; 4] {
    let mut out = FULL;
    let mut i = 0;
    while i < out.len() {
        out[i].ambient *= a;
        out[i].diffuse *= d;
        out[i].specular *= s;
        i += 1;
    }
    out
}

static AMBIENT: [whitted::Material<f64>; 4] = terms(1.0, 0.0, 0.0);
static DIFFUSE: [whitted::Material<f64>; 4] = terms(0.0, 1.0, 0.0);
static SPECULAR: [whitted::Material<f64>; 4] = terms(0.0, 0.0, 1.0);
static ALL: [whitted::Material<f64>; 4] = FULL;

static OBJECTS: [whitted::Object<'static, f64>; 4] = [
    whitted::Object::new(
        Shape::Sphere(Sphere::new(Vec3::new(-2.2, 0.0, 1.0), 1.0)),
        0,
    ),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.4, 1.0), 1.0)), 1),
    whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(2.2, 0.0, 1.0), 1.0)), 2),
    whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        3,
    ),
];
static LIGHTS: [whitted::Light<f64>; 1] = [whitted::Light::Point {
    position: Vec3::new(-3.0, -6.0, 7.0),
    colour: Vec3::new(1.0, 1.0, 1.0),
}];

const fn world(materials: &'static [whitted::Material<f64>]) -> whitted::World<'static, f64> {
    whitted::World::new(
        &OBJECTS,
        materials,
        &LIGHTS,
        whitted::Camera::LookAt(whitted::LookAt::pinhole(
            Vec3::new(0.0, -8.0, 3.2),
            Vec3::new(0.0, 0.0, 0.8),
            Vec3::new(0.0, 0.0, 1.0),
            36.0,
        )),
        Vec3::new(0.25, 0.25, 0.27),
        BACKDROP,
    )
}

static WORLDS: [(whitted::World<'static, f64>, &str); 4] = [
    (world(&AMBIENT), "ambient  k_A"),
    (world(&DIFFUSE), "diffuse  k_D (N·L)"),
    (world(&SPECULAR), "specular  k_S (R·E)^n,  n = 5, 30, 300"),
    (world(&ALL), "I = k_A + k_D (N·L) + k_S (R·E)^n"),
];

fn main() -> Res {
    let settings = whitted::Settings::new(W, H);
    let mut rendered = Vec::new();
    for (world, _) in &WORLDS {
        rendered.push(render_world(world, &settings)?);
    }

    // The sum, checked before the picture is rounded to bytes (and with a black
    // background, which would otherwise be counted three times).
    let black: Vec<whitted::World<'static, f64>> = WORLDS
        .iter()
        .map(|(w, _)| whitted::World {
            background: Vec3::ZERO,
            ..*w
        })
        .collect();
    let renderers = black
        .iter()
        .map(|w| whitted::Renderer::new(w, &settings))
        .collect::<Result<Vec<_>, _>>()?;
    let mut worst = 0.0_f64;
    for y in 0..H {
        for x in 0..W {
            let [a, d, s, all] = [0, 1, 2, 3].map(|i| renderers[i].radiance(x, y).0);
            let diff = all - (a + d + s);
            worst = worst.max(diff.x.abs().max(diff.y.abs()).max(diff.z.abs()));
        }
    }

    let panels: Vec<_> = rendered
        .iter()
        .zip(&WORLDS)
        .map(|(r, (_, label))| (&r.canvas, *label))
        .collect();
    let path = grid(&panels, 2).save("08-shading")?;
    let time: std::time::Duration = rendered.iter().map(|r| r.time).sum();
    println!(
        "wrote {}: 4 renders in {}; |sum panel - (ambient + diffuse + specular)| <= {worst:.1e}",
        path.display(),
        ms(time)
    );
    Ok(())
}
