//! # 07 Finding the normal
//!
//! "We often need to know N, the normal to the surface at the point where a ray hits a
//! primitive": for shading, reflection, refraction and shadow rays. The lecture's table,
//! for a hit point `X = (x_X, y_X, z_X)` on each canonical primitive:
//!
//! ```text
//! unit sphere centred at the origin            N = X
//! infinite unit cylinder centred at the origin N = [x_X, y_X, 0]
//! infinite double cone centred at the origin   N = X x (X x [0, 0, z_X])
//! plane with normal n                          N = n
//! ```
//!
//! Each panel colours every hit by its unit normal, `(N + 1) / 2` as red, green, blue (so
//! +x is red, +y green, +z blue; the camera looks from -y, so surfaces facing it are low in
//! green). The normals drawn are the core's (`SurfaceHit::normal`, from
//! `core/src/shapes/sphere.rs`, `cylinder.rs`, `cone.rs`, `plane.rs`; the table is also at
//! the top of `core/src/shapes/mod.rs`). For every hit the example also evaluates the
//! lecture's formula itself and prints the largest angle between the two.
//!
//! The cone's formula is a double cross product: `X x (X x K) = X (X.K) - K (X.X)` with
//! `K = (0, 0, z)`, which on the cone `x^2 + y^2 = z^2` is `z^2 (x, y, -z)`, the gradient of
//! `x^2 + y^2 - z^2`: it points away from the axis, on both nappes.
//!
//! Run: `cargo run --release --example 07-normals`

#[path = "common/mod.rs"]
mod common;

use cardray::Vec3;
use cardray::shapes::{Cone, Cylinder, Extent, Plane, Shape, Sphere, SurfaceHit};
use common::{BACKDROP, Canvas, Pinhole, Res, grid, normal_rgb, rgb};

const SIZE: u32 = 240;

/// The four primitives of the table (two planes in the last panel, to show that the
/// normal of a plane is the same everywhere on it).
static PANELS: [(&str, &[Shape<'static, f64>]); 4] = [
    (
        "sphere: N = X",
        &[Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 0.0), 1.0))],
    ),
    (
        "cylinder: N = [x, y, 0]",
        &[Shape::Cylinder(Cylinder::new(1.0, Extent::Infinite))],
    ),
    (
        "cone: N = X × (X × [0, 0, z])",
        &[Shape::Cone(Cone::new(Extent::Infinite))],
    ),
    (
        "planes: N = n",
        &[
            Shape::Plane(Plane::new(
                Vec3::new(0.0, 0.0, -0.8),
                Vec3::new(0.0, 0.0, 1.0),
            )),
            Shape::Plane(Plane::new(
                Vec3::new(0.6, 0.0, 0.0),
                Vec3::new(-1.0, -0.25, 0.3),
            )),
        ],
    ),
];

/// The lecture's normal at the hit point `x` of a canonical primitive (not unit length).
fn lecture_normal(shape: &Shape<'_, f64>, x: Vec3<f64>) -> Vec3<f64> {
    match shape {
        Shape::Sphere(_) => x,
        Shape::Cylinder(_) => Vec3::new(x.x, x.y, 0.0),
        Shape::Cone(_) => x.cross(x.cross(Vec3::new(0.0, 0.0, x.z))),
        Shape::Plane(p) => p.normal,
        _ => unreachable!("not in the lecture's table"),
    }
}

/// The angle between two unit vectors, accurate for small angles too.
fn angle(a: Vec3<f64>, b: Vec3<f64>) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

fn main() -> Res {
    let camera = Pinhole::new(
        Vec3::new(3.2, -4.6, 2.4),
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, 1.0),
        32.0,
        SIZE,
        SIZE,
    );
    let backdrop = rgb(BACKDROP);
    let mut panels = Vec::new();
    let mut report = Vec::new();
    for (name, shapes) in &PANELS {
        let (mut worst, mut hits) = (0.0_f64, 0u32);
        let mut panel = Canvas::from_fn(SIZE, SIZE, |x, y| {
            let ray = camera.ray(x, y);
            // The nearest hit over the panel's shapes, and which shape it was.
            let mut nearest = None;
            for shape in *shapes {
                let t_max = nearest.map_or(f64::INFINITY, |(h, _): (SurfaceHit<f64>, _)| h.t);
                if let Some(hit) = shape.intersect(&ray, 0.0, t_max) {
                    nearest = Some((hit, shape));
                }
            }
            let Some((hit, shape)) = nearest else {
                return backdrop;
            };
            hits += 1;
            if let Some(n) = lecture_normal(shape, ray.at(hit.t)).try_unit() {
                worst = worst.max(angle(n, hit.normal));
            }
            normal_rgb(hit.normal)
        });
        if panels.is_empty() {
            panel.caption(0, SIZE - 13, "RGB = (N + 1) / 2");
        }
        let short = name.split(':').next().unwrap_or(name).to_lowercase();
        report.push(format!("{short} {:.0e}", worst.to_degrees()));
        panels.push((panel, *name, hits));
    }
    let labelled: Vec<(&Canvas, &str)> = panels.iter().map(|(c, n, _)| (c, *n)).collect();
    let picture = grid(&labelled, 2);
    let path = picture.save("07-normals")?;
    let hits: u32 = panels.iter().map(|p| p.2).sum();
    println!(
        "wrote {}: {hits} hits; largest angle (degrees) between the lecture's formula and the core's normal: {}",
        path.display(),
        report.join(", ")
    );
    Ok(())
}
