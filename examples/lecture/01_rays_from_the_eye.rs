//! # 01 Rays from the eye: the algorithm
//!
//! The lecture's whole idea in one sentence: "shoot a ray from the eye through the center
//! of every pixel and see what it hits". Its pseudo-code, written out below in Rust:
//!
//! ```text
//! for (every pixel in the screen plane):
//!     find the ray from the eye through the pixel's center
//!     for (each object in the scene):
//!         if (the ray hits the object) and (the intersection is the nearest so far):
//!             record the intersection point and the colour of the object there
//!     set the pixel to the nearest recorded colour
//! ```
//!
//! The eye and the screen are minray's (`core/src/minray/camera.rs`, [`minray::Camera`]): the eye
//! at the origin looking along +y with z up, pixel `(x, y)` looking along
//! `(x - W/2, (W/2) / tan(AOV/2), H/2 - y)`. The objects are the five spheres of the
//! business card, in the card's own twelve numbers (`minray::Sphere::from_minray`, read
//! `core/src/minray/sphere.rs`); the hit test is `core/src/shapes/sphere.rs` (example 02).
//!
//! Three panels: *hit or miss* (did the ray hit anything at all?), *nearest colour* (the
//! lecture's algorithm exactly: the colour of the first thing hit, no lighting), and what
//! minray itself makes of the same rays once shading, shadows, reflection and refraction
//! are added (`core/src/minray/tracer.rs`; the rest of this series builds those up one by one).
//! The two big spheres of the card are its lights; they sit behind the eye, so no ray of
//! this picture meets them.
//!
//! Run: `cargo run --release --example 01-rays-from-the-eye`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes;
use cardray::{Ray, Vec3, minray};
use common::{Canvas, Res, grid, rgb};

/// The business card's scene (`cardray::minray::listing`): five spheres, each `x y z  r g b  radius  kd ks kt kl ir`.
static SCENE: &minray::Scene<'static, f64> = &minray::listing::SCENE;

const WIDTH: u32 = 256;
const HEIGHT: u32 = 256;

fn main() -> Res {
    let camera = minray::Camera::<f64>::new(WIDTH, HEIGHT, SCENE.aov_degrees)?;
    let miss = Vec3::new(0.09, 0.1, 0.13);
    let (mut rays, mut hits) = (0u64, 0u64);
    let mut hit_or_miss = Canvas::new(WIDTH, HEIGHT, rgb(miss));
    let mut nearest_colour = hit_or_miss.clone();

    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            // The ray from the eye through the pixel's centre.
            let ray = Ray::new(Vec3::ZERO, camera.ray_direction(x, y));
            rays += 1;
            // The nearest hit so far: its distance and the object's colour.
            let mut nearest: Option<(f64, Vec3<f64>)> = None;
            for sphere in SCENE.spheres {
                let shape = shapes::Sphere::new(sphere.centre, sphere.radius);
                let t_max = nearest.map_or(f64::INFINITY, |(t, _)| t);
                if let Some(hit) = shape.intersect(&ray, 0.0, t_max) {
                    nearest = Some((hit.t, sphere.colour));
                }
            }
            if let Some((_, colour)) = nearest {
                hits += 1;
                hit_or_miss.set(x, y, rgb(Vec3::new(0.95, 0.95, 0.9)));
                nearest_colour.set(x, y, rgb(colour));
            }
        }
    }

    // minray's own renderer, same camera, same rays, with its shading model.
    let mut settings = minray::Settings::square::<f64>(WIDTH, 3, minray::Variant::Card);
    settings.height = HEIGHT;
    let minray = minray::Renderer::new(SCENE, &settings)?;
    let shaded = Canvas::from_fn(WIDTH, HEIGHT, |x, y| minray.pixel(x, y));

    let picture = grid(
        &[
            (&hit_or_miss, "hit or miss"),
            (&nearest_colour, "colour of the nearest hit"),
            (&shaded, "minray: + lights, mirrors, glass"),
        ],
        3,
    );
    let path = picture.save("01-rays-from-the-eye")?;
    println!(
        "wrote {}: {rays} rays from the eye (one per pixel), {hits} hit a sphere ({:.1} %)",
        path.display(),
        100.0 * hits as f64 / rays as f64
    );
    Ok(())
}
