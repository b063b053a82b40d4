//! # 06 Local coordinates, world coordinates
//!
//! A primitive is defined once, simply, in its own *local* coordinates (here the capped
//! unit cylinder `x^2 + y^2 <= 1, -1 <= z <= 1`), and placed in the world by a
//! local-to-world transform `T`. Here `T = R S`: the lecture's scale matrix, "which
//! multiplies x and z by 5, y by 2", then a rotation (25° about x, 35° about z).
//!
//! To hit the transformed object, the ray goes into local space by the inverse:
//!
//! ```text
//! T^-1(P(t)) = T^-1(E) + t (T^-1_3x3 D)       (the same t on both sides)
//! ```
//!
//! the hit test runs on the unit cylinder, the hit point comes back by `T` (or is simply
//! `E + tD` in the world), and the normal comes back by the *inverse transpose*,
//! `N = ((T_3x3)^-1)^T N_L`: rotations are unchanged by it, and a scale `(a, b, c)` becomes
//! `(1/a, 1/b, 1/c)`.
//!
//! Panels: the cylinder "as it sees itself" (local, its own camera); "as the world sees
//! it", normals from the core's `whitted::Object::intersect` (read `core/src/geom/transform.rs` and
//! `core/src/whitted/object.rs` beside this); and the same hits with the normal taken by `T`
//! itself, which is wrong for any non-uniform scale: the highlight and the shading slide
//! round the ellipse (the fourth panel maps the angle between the two). All panels use
//! one shading formula (example 08's Phong terms) and one light.
//!
//! Run: `cargo run --release --example 06-transforms`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{Cylinder, Extent, Shape};
use cardray::{Ray, Vec3, geom, whitted};
use common::{BACKDROP, Canvas, Pinhole, Res, grid, mix, rgb};

const W: u32 = 256;
const H: u32 = 256;

static UNIT_CYLINDER: Shape<'static, f64> = Shape::Cylinder(Cylinder::new(
    1.0,
    Extent::Capped {
        z_min: -1.0,
        z_max: 1.0,
    },
));

/// `T = Rz(35°) Rx(25°) S(5, 2, 5)`, by rows `[m00 m01 m02 tx]`, ...
fn local_to_world() -> [[f64; 4]; 3] {
    let (sx, cx) = 25.0_f64.to_radians().sin_cos();
    let (sz, cz) = 35.0_f64.to_radians().sin_cos();
    let rz = [[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]];
    let scale = [5.0, 2.0, 5.0];
    let mut rows = [[0.0; 4]; 3];
    for (i, row) in rows.iter_mut().enumerate() {
        for j in 0..3 {
            let r: f64 = (0..3).map(|k| rz[i][k] * rx[k][j]).sum();
            row[j] = r * scale[j]; // (R S)_ij = R_ij s_j
        }
    }
    rows
}

/// The lecture's illumination with one directional light: ambient, diffuse `N.L`,
/// specular `(R.E)^n` with `R = L - 2(L.N)N` and `E` the ray direction.
fn shade(n: Vec3<f64>, d: Vec3<f64>, colour: Vec3<f64>) -> Vec3<f64> {
    let l = Vec3::new(-0.4, -1.0, 0.9).unit();
    let n = if n.dot(d) > 0.0 { -n } else { n };
    let n_dot_l = n.dot(l).max(0.0);
    let r = l.add_scaled(-2.0 * l.dot(n), n);
    let spec = if n_dot_l > 0.0 {
        r.dot(d).max(0.0).powi(40)
    } else {
        0.0
    };
    colour * (0.12 + 0.88 * n_dot_l) + Vec3::new(1.0, 1.0, 1.0) * (0.6 * spec)
}

fn main() -> Res {
    let transform = geom::Transform::<f64>::try_from_rows(local_to_world())
        .map_err(geom::TransformError::reason)?;
    let object = whitted::Object::transformed(UNIT_CYLINDER, transform, 0);
    let colour = Vec3::new(0.95, 0.55, 0.2);
    let backdrop = rgb(BACKDROP);

    // As the cylinder sees itself: the unit cylinder, a camera at a matching distance.
    let up = Vec3::new(0.0, 0.0, 1.0);
    let local_camera = Pinhole::new(Vec3::new(3.0, -5.0, 2.5), Vec3::ZERO, up, 34.0, W, H);
    let local = Canvas::from_fn(W, H, |x, y| {
        let ray = local_camera.ray(x, y);
        UNIT_CYLINDER
            .intersect(&ray, 0.0, f64::INFINITY)
            .map_or(backdrop, |hit| rgb(shade(hit.normal, ray.dir, colour)))
    });

    // As the world sees it.
    let camera = Pinhole::new(Vec3::new(14.0, -32.0, 16.0), Vec3::ZERO, up, 30.0, W, H);
    let (mut right, mut wrong) = (Canvas::new(W, H, backdrop), Canvas::new(W, H, backdrop));
    let mut error = Canvas::new(W, H, backdrop);
    let mut worst_angle = 0.0_f64;
    for y in 0..H {
        for x in 0..W {
            let ray = camera.ray(x, y);
            // The core: ray to local space, hit test there, normal back by (T^-1)^T.
            let Some(hit) = object.intersect(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            right.set(x, y, rgb(shade(hit.normal, ray.dir, colour)));
            // The same hit, by hand: the local ray keeps t ...
            let local_ray: Ray<f64> = transform.ray_to_local(&ray);
            let Some(local_hit) = UNIT_CYLINDER.intersect(&local_ray, 0.0, f64::INFINITY) else {
                continue;
            };
            // ... but the normal taken back by T itself (wrong).
            let naive = transform.to_world().apply_linear(local_hit.normal).unit();
            let angle = naive.dot(hit.normal).clamp(-1.0, 1.0).acos().to_degrees();
            worst_angle = worst_angle.max(angle);
            let s = (angle / 50.0).min(1.0);
            error.set(
                x,
                y,
                rgb(mix(Vec3::new(0.2, 0.2, 0.24), Vec3::new(1.0, 0.25, 0.2), s)),
            );
            wrong.set(x, y, rgb(shade(naive, ray.dir, colour)));
        }
    }

    let picture = grid(
        &[
            (&local, "local: the unit cylinder"),
            (&right, "world: N = ((T_3x3)^-1)^T N_L"),
            (&wrong, "wrong: N = T_3x3 N_L"),
            (&error, "angle between them (red = 50°)"),
        ],
        2,
    );
    let path = picture.save("06-transforms")?;
    println!(
        "wrote {}: normals by T instead of its inverse transpose are off by up to {worst_angle:.1} degrees",
        path.display()
    );
    Ok(())
}
