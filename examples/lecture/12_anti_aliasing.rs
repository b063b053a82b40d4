//! # 12 Anti-aliasing: more than one ray per pixel
//!
//! One ray through each pixel's centre (the lecture's first algorithm) samples the
//! picture at points: edges come out as stairs, and detail finer than a pixel (the spokes
//! of a star, stripes far away) turns into noise and false patterns (*aliasing*).
//! A pixel is really a small square, and its colour should be the average of the scene
//! over that square. Ray tracers estimate it with several rays per pixel:
//!
//! ```text
//! colour(pixel) ≈ (1 / k) Σ trace(ray through sample point s_i),   i = 1 .. k
//! ```
//!
//! - *centre*: `k = 1`, at the centre (aliased);
//! - *regular*: an `n x n` grid, `k = n^2` (aliasing pushed to finer detail, still regular);
//! - *jittered*: one random point in each cell of the grid (aliasing becomes fine noise;
//!   the lecture's Cornell box used "317 x 317 jittered samples");
//! - *adaptive* (Whitted; Genetti and Gordon, 1993, in the references): trace the pixel's
//!   corners and subdivide only where they differ by more than a threshold, so rays are
//!   spent on edges and not on flat regions.
//!
//! The scene is flat-coloured (ambient light only, so no shadow rays) to isolate the
//! edges: a star of thin triangles and stripes converging on the horizon. Each panel
//! is rendered at 160 x 120 and shown enlarged 2x so the pixels can be seen; a jittered
//! 3 x 3 spends about what adaptive sampling does, and the last panel shows where
//! adaptive sampling spent its rays (`whitted::Renderer::radiance` returns the count). The example
//! prints the camera rays per pixel each method took (`RenderStats::samples`) and its
//! time. Read `core/src/whitted/sampling.rs` and `whitted::Renderer::radiance` and `adaptive` in
//! `core/src/whitted/renderer.rs` beside this.
//!
//! Run: `cargo run --release --example 12-anti-aliasing`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{FillRule, Plane, Polygon, Shape, Triangle};
use cardray::{Vec3, whitted};
use common::{BACKDROP, Canvas, Res, grid, mix, ms, render_world, rgb};

const W: u32 = 160;
const H: u32 = 120;
const SPOKES: u32 = 18;

/// Flat colours: ambient only (`k_A = 1`, no diffuse, no specular).
const fn flat(r: f64, g: f64, b: f64) -> whitted::Material<f64> {
    whitted::Material {
        diffuse: 0.0,
        ..whitted::Material::matte(Vec3::new(r, g, b))
    }
}

static MATERIALS: [whitted::Material<f64>; 3] = [
    flat(0.92, 0.92, 0.88),
    flat(0.12, 0.14, 0.2),
    flat(0.9, 0.28, 0.2),
];

/// Adaptive sampling's settings: split a square while its corners differ by more than
/// 0.1 in a channel, at most twice (so 4 to 29 rays a pixel).
const ADAPTIVE: whitted::Sampling = whitted::Sampling::Adaptive {
    threshold: 0.1,
    max_depth: 2,
};

static METHODS: [(whitted::Sampling, &str); 5] = [
    (whitted::Sampling::Centre, "centre: 1 ray"),
    (whitted::Sampling::Regular { n: 4 }, "regular 4 × 4"),
    (whitted::Sampling::Jittered { n: 4 }, "jittered 4 × 4"),
    (whitted::Sampling::Jittered { n: 3 }, "jittered 3 × 3"),
    (ADAPTIVE, "adaptive"),
];

fn main() -> Res {
    let mut objects: Vec<whitted::Object<'_, f64>> = vec![whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        0,
    )];
    // Dark stripes running away from the camera: they converge towards the horizon and
    // become finer than a pixel there.
    let stripes: Vec<[Vec3<f64>; 4]> = (-8..8)
        .map(|i| {
            let x = f64::from(i) * 0.8;
            [
                Vec3::new(x, -2.0, 1e-5),
                Vec3::new(x + 0.3, -2.0, 1e-5),
                Vec3::new(x + 0.3, 60.0, 1e-5),
                Vec3::new(x, 60.0, 1e-5),
            ]
        })
        .collect();
    objects.extend(
        stripes
            .iter()
            .map(|q| whitted::Object::new(Shape::Polygon(Polygon::new(q, FillRule::Convex)), 1)),
    );
    // The star: thin triangles from a centre, standing in the plane y = 2.
    let (centre, radius) = (Vec3::new(-0.9, 2.0, 1.45), 1.1);
    let spoke = |a: f64| {
        Vec3::new(
            centre.x + radius * a.cos(),
            centre.y,
            centre.z + radius * a.sin(),
        )
    };
    let step = std::f64::consts::TAU / f64::from(SPOKES);
    for i in 0..SPOKES {
        let a = f64::from(i) * step;
        let tri = Triangle::flat([centre, spoke(a), spoke(a + 0.5 * step)]);
        objects.push(whitted::Object::new(Shape::Triangle(tri), 2));
    }
    let world = whitted::World::new(
        &objects,
        &MATERIALS,
        &[],
        whitted::Camera::LookAt(whitted::LookAt::pinhole(
            Vec3::new(0.0, -3.0, 1.2),
            Vec3::new(0.0, 2.0, 0.9),
            Vec3::new(0.0, 0.0, 1.0),
            45.0,
        )),
        Vec3::new(1.0, 1.0, 1.0),
        BACKDROP,
    );

    let mut panels = Vec::new();
    let mut report = Vec::new();
    for (sampling, name) in &METHODS {
        let settings = whitted::Settings {
            sampling: *sampling,
            seed: 1,
            ..whitted::Settings::new(W, H)
        };
        let r = render_world(&world, &settings)?;
        let per_pixel = r.stats.samples as f64 / r.stats.pixels as f64;
        report.push(format!("{name} {per_pixel:.1} rays/pixel {}", ms(r.time)));
        let label = if matches!(sampling, whitted::Sampling::Adaptive { .. }) {
            format!("adaptive: {per_pixel:.1} rays on average")
        } else {
            (*name).to_owned()
        };
        panels.push((r.canvas.enlarged(2), label));
    }
    // Where adaptive sampling spent its rays: 4 (dark) to 29 (bright) per pixel.
    let renderer = whitted::Renderer::new(
        &world,
        &whitted::Settings {
            sampling: ADAPTIVE,
            ..whitted::Settings::new(W, H)
        },
    )?;
    let heat = Canvas::from_fn(W, H, |x, y| {
        let s = (f64::from(renderer.radiance(x, y).1) - 4.0) / 25.0;
        rgb(mix(
            Vec3::new(0.08, 0.06, 0.2),
            Vec3::new(1.0, 0.85, 0.3),
            s.sqrt(),
        ))
    });
    panels.push((
        heat.enlarged(2),
        "adaptive: rays per pixel, 4 to 29".to_owned(),
    ));

    let labelled: Vec<_> = panels.iter().map(|(c, l)| (c, l.as_str())).collect();
    let path = grid(&labelled, 3).save("12-anti-aliasing")?;
    println!("wrote {}: {}", path.display(), report.join("; "));
    Ok(())
}
