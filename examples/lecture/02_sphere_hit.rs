//! # 02 Hitting a sphere: the quadratic
//!
//! A ray is `P(t) = E + tD` (the lecture's equation α). The unit sphere at the origin is
//! `x^2 + y^2 + z^2 = 1` (γ). Substituting one in the other gives
//!
//! ```text
//! t^2 (D.D) + t (2 E.D) + (E.E - 1) = 0,   i.e.  a t^2 + b t + c = 0,
//! t = (-b ± sqrt(b^2 - 4ac)) / 2a          "giving us two points of intersection"
//! ```
//!
//! The four panels are that formula, evaluated for every pixel's ray:
//!
//! 1. the discriminant `b^2 - 4ac`: negative (blue) the ray misses, positive (orange) it
//!    hits twice, zero on the silhouette where it grazes;
//! 2. the near root `t-`, the point the eye sees (near is bright);
//! 3. the far root `t+`, where the ray leaves the sphere (the back, seen from inside);
//! 4. the normal at the near hit, `N = X` for the unit sphere (the lecture's normal table),
//!    drawn as `(N + 1) / 2` in red, green, blue.
//!
//! The core solves the same equation in `core/src/shapes/sphere.rs` (read it beside this),
//! in the half-`b` form `a t^2 + 2b't + c` with a discriminant that does not cancel for
//! small, distant spheres, and a stable root formula (`core/src/shapes/quadratic.rs`). The
//! example computes the textbook roots itself and the core's with
//! `shapes::Sphere::intersect`, and prints how far apart they are.
//!
//! Run: `cargo run --release --example 02-sphere-hit`

#[path = "common/mod.rs"]
mod common;

use cardray::Vec3;
use cardray::shapes::Sphere;
use common::{BACKDROP, Canvas, Pinhole, Res, grid, mix, normal_rgb, rgb};

/// The lecture's unit sphere, centred at the origin.
static UNIT_SPHERE: Sphere<f64> = Sphere::new(Vec3::new(0.0, 0.0, 0.0), 1.0);

const W: u32 = 256;
const H: u32 = 192;

/// Near is warm and bright, far is dark: `t` from `near` to `far` mapped to a ramp of
/// four colours (pale yellow, orange, magenta, deep violet).
fn depth_colour(t: f64, near: f64, far: f64) -> Vec3<f64> {
    const STOPS: [Vec3<f64>; 4] = [
        Vec3::new(1.0, 0.96, 0.72),
        Vec3::new(0.98, 0.55, 0.2),
        Vec3::new(0.66, 0.16, 0.45),
        Vec3::new(0.12, 0.04, 0.24),
    ];
    let s = 3.0 * ((t - near) / (far - near)).clamp(0.0, 1.0);
    let i = (s as usize).min(2);
    mix(STOPS[i], STOPS[i + 1], s - i as f64)
}

fn main() -> Res {
    let camera = Pinhole::new(
        Vec3::new(2.0, -4.0, 1.5),
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, 1.0),
        34.0,
        W,
        H,
    );
    let e = camera.eye;
    let (near, far) = (e.length() - 1.0, e.length() + 1.0);
    let backdrop = rgb(BACKDROP);
    let mut panels: [Canvas; 4] = std::array::from_fn(|_| Canvas::new(W, H, backdrop));
    let (mut worst, mut rays_hit, mut disagreements) = (0.0_f64, 0u32, 0u32);

    for y in 0..H {
        for x in 0..W {
            let ray = camera.ray(x, y);
            let d = ray.dir;
            // The lecture's coefficients, exactly as written.
            let a = d.dot(d);
            let b = 2.0 * e.dot(d);
            let c = e.dot(e) - 1.0;
            let disc = b * b - 4.0 * a * c;

            // Panel 1: the discriminant, with faint contour bands to show it is a field.
            let band = 0.85 + 0.15 * (disc * 1.5).cos();
            let shade = if disc >= 0.0 {
                Vec3::new(1.0, 0.55, 0.15) * ((0.35 + disc.sqrt() / 3.0).min(1.0) * band)
            } else {
                Vec3::new(0.2, 0.35, 0.9) * ((0.8 - (-disc).sqrt() / 6.0).max(0.15) * band)
            };
            panels[0].set(x, y, rgb(shade));

            // The core's answer: the nearest hit with t > 0, then the next one beyond it.
            let hit = UNIT_SPHERE.intersect(&ray, 0.0, f64::INFINITY);
            if (disc > 0.0) != hit.is_some() {
                disagreements += 1; // only possible exactly on the silhouette
            }
            let Some(hit) = hit else { continue };
            rays_hit += 1;
            let (t_minus, t_plus) = (
                (-b - disc.sqrt()) / (2.0 * a),
                (-b + disc.sqrt()) / (2.0 * a),
            );
            worst = worst.max((t_minus - hit.t).abs());
            panels[1].set(x, y, rgb(depth_colour(hit.t, near, far)));
            if let Some(back) = UNIT_SPHERE.intersect(&ray, hit.t, f64::INFINITY) {
                worst = worst.max((t_plus - back.t).abs());
                panels[2].set(x, y, rgb(depth_colour(back.t, near, far)));
            }
            panels[3].set(x, y, normal_rgb(hit.normal));
        }
    }

    let picture = grid(
        &[
            (&panels[0], "b^2 - 4ac  (< 0 miss, > 0 hit)"),
            (&panels[1], "near: t = (-b - √(b^2-4ac)) / 2a"),
            (&panels[2], "far:  t = (-b + √(b^2-4ac)) / 2a"),
            (&panels[3], "normal N = X, as RGB"),
        ],
        2,
    );
    let path = picture.save("02-sphere-hit")?;
    println!(
        "wrote {}: {rays_hit} of {} rays hit; textbook roots vs core: max |dt| = {worst:.1e}, \
         hit/miss disagreements = {disagreements}",
        path.display(),
        W * H
    );
    Ok(())
}
