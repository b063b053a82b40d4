//! # 05 Point in polygon
//!
//! Once a ray has hit a polygon's plane (example 04), is the point `P` inside? The lecture
//! gives three answers, and barycentric coordinates for triangles. Each panel applies one
//! of the core's tests to every pixel's point of the plane `z = 0`:
//!
//! 1. **Half-planes** (convex polygons; "fastest known method"): for each edge
//!    `e = v^i -> v^i+1`, turn it 90° counter-clockwise about `N` by crossing, `e^R = N x e`;
//!    "if `e^R . (P - v^i) < 0` then the point is outside `e`". The shade counts how many
//!    of the half-planes hold `P` (computed here from the formula); inside is all of them,
//!    which `Polygon::contains` with `FillRule::Convex` reports.
//! 2. **Barycentric coordinates** `(t_A, t_B, t_C)`, "proportional to the subtriangle
//!    areas", each area being "½ the length of the cross product of two of its sides":
//!    `Triangle::barycentric`, drawn as red, green, blue. Inside, all three are positive and
//!    sum to 1; outside (dimmed) one is negative.
//! 3. **Winding number** ("the number of times that the curve wraps around the point") of a
//!    self-intersecting star: `Polygon::winding_number`, 1 on the points, 2 in the centre.
//!    `FillRule::NonZero` calls both inside.
//! 4. **Crossings** (ray casting, 1974): "odd number of crossings = inside". The test ray
//!    from a point in the star's centre crosses the boundary twice, so with
//!    `FillRule::EvenOdd` the centre is outside; the example marks the crossings.
//!
//! Read `core/src/shapes/polygon.rs` (all three rules, and what happens on edges and
//! vertices) and `core/src/shapes/triangle.rs` (barycentrics) beside this.
//!
//! Run: `cargo run --release --example 05-point-in-polygon`

#[path = "common/mod.rs"]
mod common;

use cardray::shapes::{FillRule, Polygon, Triangle};
use cardray::{Rgb8, Vec3};
use common::{BACKDROP, Canvas, Res, grid, mix, rgb};

const SIZE: u32 = 256;
/// The panels show the square `-HALF <= x, y <= HALF` of the plane `z = 0`.
const HALF: f64 = 1.25;

/// An irregular convex pentagon, counter-clockwise (seen from +z, where N points).
static CONVEX: [Vec3<f64>; 5] = [
    Vec3::new(-0.75, -0.8, 0.0),
    Vec3::new(0.7, -0.65, 0.0),
    Vec3::new(0.95, 0.3, 0.0),
    Vec3::new(0.05, 0.95, 0.0),
    Vec3::new(-0.9, 0.25, 0.0),
];

static TRIANGLE: Triangle<f64> = Triangle::flat([
    Vec3::new(-0.95, -0.8, 0.0),
    Vec3::new(0.95, -0.7, 0.0),
    Vec3::new(-0.1, 0.95, 0.0),
]);

/// The centre of pixel `(x, y)` as a point of the plane (y up).
fn to_plane(x: u32, y: u32) -> Vec3<f64> {
    let s = 2.0 * HALF / f64::from(SIZE);
    Vec3::new(
        (f64::from(x) + 0.5) * s - HALF,
        HALF - (f64::from(y) + 0.5) * s,
        0.0,
    )
}

/// A point of the plane in pixel coordinates.
fn to_pixel(p: Vec3<f64>) -> (f64, f64) {
    let k = f64::from(SIZE) / (2.0 * HALF);
    ((p.x + HALF) * k, (HALF - p.y) * k)
}

/// Draws the closed outline through `vertices`.
fn outline(canvas: &mut Canvas, vertices: &[Vec3<f64>], colour: Rgb8) {
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        canvas.line(to_pixel(a), to_pixel(b), colour);
    }
}

fn main() -> Res {
    let white = rgb(Vec3::new(0.95, 0.95, 0.92));
    let backdrop = rgb(BACKDROP);

    // 1. Half-planes.
    let convex = Polygon::new(&CONVEX, FillRule::Convex);
    convex.validate()?;
    let n = Vec3::new(0.0, 0.0, 1.0);
    let mut disagreements = 0u32;
    let mut half_planes = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let p = to_plane(x, y);
        let inside_count = (0..CONVEX.len())
            .filter(|&i| {
                let (vi, vj) = (CONVEX[i], CONVEX[(i + 1) % CONVEX.len()]);
                let e_r = n.cross(vj - vi); // e turned 90 degrees counter-clockwise
                e_r.dot(p - vi) >= 0.0
            })
            .count();
        let all = inside_count == CONVEX.len();
        if all != convex.contains(p) {
            disagreements += 1;
        }
        if all {
            rgb(Vec3::new(0.3, 0.8, 0.45))
        } else {
            let s = inside_count as f64 / CONVEX.len() as f64;
            rgb(mix(BACKDROP, Vec3::new(0.3, 0.42, 0.55), s * s))
        }
    });
    // Each edge's line, extended: the boundaries of the half-planes.
    for (i, &a) in CONVEX.iter().enumerate() {
        let b = CONVEX[(i + 1) % CONVEX.len()];
        let (far_a, far_b) = (a + (a - b) * 4.0, b + (b - a) * 4.0);
        half_planes.line(
            to_pixel(far_a),
            to_pixel(far_b),
            rgb(Vec3::new(0.45, 0.5, 0.6)),
        );
    }
    outline(&mut half_planes, &CONVEX, white);

    // 2. Barycentric coordinates.
    let mut bary = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let Some([ta, tb, tc]) = TRIANGLE.barycentric(to_plane(x, y)) else {
            return backdrop;
        };
        let c = Vec3::new(ta.max(0.0), tb.max(0.0), tc.max(0.0));
        if ta >= 0.0 && tb >= 0.0 && tc >= 0.0 {
            rgb(c)
        } else {
            rgb(mix(BACKDROP, c, 0.3))
        }
    });
    outline(&mut bary, &TRIANGLE.vertices, white);
    for (v, name, dx) in [(0, "A", -12.0), (1, "B", 6.0), (2, "C", -3.0)] {
        let (px, py) = to_pixel(TRIANGLE.vertices[v]);
        let dy = if v == 2 { -14.0 } else { 5.0 };
        bary.text((px + dx) as u32, (py + dy) as u32, name, white, 1);
    }

    // 3 and 4. A pentagram: every second vertex of a regular pentagon.
    let star: Vec<Vec3<f64>> = (0..5)
        .map(|k| {
            let a = (90.0 + 144.0 * f64::from(k)).to_radians();
            Vec3::new(1.05 * a.cos(), 1.05 * a.sin() - 0.08, 0.0)
        })
        .collect();
    let nonzero = Polygon::new(&star, FillRule::NonZero);
    let even_odd = Polygon::new(&star, FillRule::EvenOdd);
    nonzero.validate()?;
    even_odd.validate()?;
    let winding_colours = [
        BACKDROP,
        Vec3::new(0.2, 0.65, 0.75),
        Vec3::new(0.98, 0.6, 0.2),
    ];
    let mut max_winding = 0;
    let mut winding = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let w = nonzero.winding_number(to_plane(x, y));
        max_winding = max_winding.max(w);
        rgb(winding_colours[w.unsigned_abs().min(2) as usize])
    });
    outline(&mut winding, &star, white);
    for (label, p) in [
        ("1", Vec3::new(0.0, 0.78, 0.0)),
        ("2", Vec3::new(0.0, -0.05, 0.0)),
    ] {
        let (px, py) = to_pixel(p);
        winding.text(
            px as u32 - 2,
            py as u32 - 3,
            label,
            Rgb8::new(20, 20, 20),
            1,
        );
    }

    let mut crossings = Canvas::from_fn(SIZE, SIZE, |x, y| {
        if even_odd.contains(to_plane(x, y)) {
            rgb(winding_colours[1])
        } else {
            backdrop
        }
    });
    outline(&mut crossings, &star, white);
    // The test ray from a point in the centre along +x, and where it crosses edges.
    let origin = Vec3::new(-0.05, -0.02, 0.0);
    let mut count = 0;
    crossings.line(
        to_pixel(origin),
        to_pixel(Vec3::new(HALF, origin.y, 0.0)),
        rgb(Vec3::new(1.0, 0.85, 0.3)),
    );
    for (i, &a) in star.iter().enumerate() {
        let b = star[(i + 1) % star.len()];
        if (a.y > origin.y) != (b.y > origin.y) {
            let x = a.x + (origin.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if x > origin.x {
                count += 1;
                crossings.dot(
                    to_pixel(Vec3::new(x, origin.y, 0.0)),
                    3.0,
                    rgb(Vec3::new(1.0, 0.3, 0.25)),
                );
            }
        }
    }
    crossings.dot(to_pixel(origin), 3.0, white);

    let crossing_label = format!("even-odd: {count} crossings = outside");
    let picture = grid(
        &[
            (&half_planes, "half-planes: e^R·(P - v_i) ≥ 0"),
            (&bary, "barycentric (t_A, t_B, t_C) as RGB"),
            (&winding, "winding number: 0, 1, 2"),
            (&crossings, crossing_label.as_str()),
        ],
        2,
    );
    let path = picture.save("05-point-in-polygon")?;
    println!(
        "wrote {}: {} points per panel; half-plane count vs Polygon::contains: {disagreements} \
         disagreements; star: max winding number {max_winding}, centre ray crosses {count} edges",
        path.display(),
        SIZE * SIZE
    );
    Ok(())
}
