//! # 14 Bounding volumes: does the ray hit the bunny?
//!
//! "Bounding volumes help to quickly accelerate volumetric tests, such as 'does the ray hit
//! the cow?' Choose fast hit testing over accuracy; 'bboxes' don't have to be tight." The
//! lecture names three: the axis-aligned box ("max and min of x/y/z"), the bounding sphere
//! ("max of radius from some rough center") and the bounding cylinder ("common in early FPS
//! games"). A ray that misses the volume cannot hit what is inside, so one cheap test
//! replaces all of the object's: here the Stanford bunny's 3,674 triangles.
//!
//! `core/src/accel/bounding.rs` builds each volume around the mesh's vertices (the sphere
//! about the box's centre, the cylinder along the box's longest side) and grows it by the
//! margin the acceleration structures use, so it never rejects a ray the triangles would
//! have hit: the answers are checked equal below. The picture shows, for each volume, the
//! rays it lets through (grey) and those that hit the bunny (white); the example prints the
//! triangle tests each one saves.
//!
//! Run: `cargo run --release --example 14-bounding-volumes`

#[path = "common/mod.rs"]
mod common;

use cardray::accel::{BoundingKind, BoundingVolume};
use cardray::geom::Aabb;
use cardray::shapes::Mesh;
use cardray::{Rgb8, Vec3};
use common::{Canvas, Pinhole, Res, grid, repo_root};

const W: u32 = 160;
const H: u32 = 150;

fn main() -> Res {
    let file = cardray_host::obj::load(&repo_root().join("examples/models/bunny.obj"), false)?;
    let mesh = Mesh::new(&file.positions, &[], &file.triangles);
    mesh.validate()?;
    let b = mesh.bounds;
    let centre = (b.min + b.max) * 0.5;
    let size = b.max - b.min;
    let extent = size.x.max(size.y).max(size.z);
    let camera = Pinhole::new(
        centre + Vec3::new(0.0, 0.0, 5.0 * extent),
        centre,
        Vec3::new(0.0, 1.0, 0.0),
        25.0,
        W,
        H,
    );
    // Without a volume: every ray tests every triangle.
    let n = file.triangles.len() as u64;
    let rays: Vec<_> = (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| (x, y, camera.ray(x, y)))
        .collect();
    let hits: Vec<bool> = rays
        .iter()
        .map(|(_, _, r)| mesh.intersect(r, 0.0, f64::INFINITY).is_some())
        .collect();
    let without = rays.len() as u64 * n;
    let hit_count = hits.iter().filter(|&&h| h).count();
    println!(
        "{} rays at the bunny ({n} triangles): {hit_count} hit it; without a bounding volume \
         {without} triangle tests",
        rays.len()
    );
    let scene = Aabb::new(b.min, b.max);
    let mut panels = Vec::new();
    for kind in BoundingKind::ALL {
        let volume = BoundingVolume::around(kind, &file.positions, &scene).ok_or("no vertices")?;
        let mut canvas = Canvas::new(W, H, Rgb8::default());
        let mut through = 0u64;
        for ((x, y, ray), &hit) in rays.iter().zip(&hits) {
            let pass = volume.may_hit(ray, 0.0, f64::INFINITY);
            if hit && !pass {
                return Err(
                    format!("the {} rejects a ray that hits the bunny", kind.name()).into(),
                );
            }
            through += u64::from(pass);
            let shade = if hit {
                255
            } else if pass {
                90
            } else {
                0
            };
            canvas.set(*x, *y, Rgb8::new(shade, shade, shade));
        }
        let with = rays.len() as u64 + through * n;
        println!(
            "  {:<8}: {through} rays pass it ({:.1} %), {with} tests ({} volume + {} triangle): \
             {:.1} % saved",
            kind.name(),
            100.0 * through as f64 / rays.len() as f64,
            rays.len(),
            through * n,
            100.0 * (1.0 - with as f64 / without as f64)
        );
        panels.push((
            canvas,
            format!(
                "{}: {:.0}% pass",
                kind.name(),
                100.0 * through as f64 / rays.len() as f64
            ),
        ));
    }
    let refs: Vec<(&Canvas, &str)> = panels.iter().map(|(c, s)| (c, s.as_str())).collect();
    let path = grid(&refs, 3).save("14-bounding-volumes")?;
    println!("{}", path.display());
    Ok(())
}
