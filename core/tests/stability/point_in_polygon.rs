//! Point in polygon through vertices and along edges (the half-open rule); winding
//! number against even-odd on a pentagram.
//!
//! `docs/stability.md` explains the case with its table.

use cardray::shapes::{FillRule, Polygon, Triangle};
use cardray::{Ray, Real, Vec3};

use super::helpers::*;
use super::parallel::naive_triangle;

/// The crossing test without the half-open rule: an edge counts when `y` lies between its
/// ends *inclusive*, and crosses to the right of `p` (Haines, "Point in Polygon
/// Strategies", warns against exactly this).
fn naive_crossing(vertices: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut inside = false;
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        let between = (a.1 <= p.1 && p.1 <= b.1) || (b.1 <= p.1 && p.1 <= a.1);
        if between {
            let x = a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1);
            if x > p.0 {
                inside = !inside;
            }
        }
    }
    inside
}

/// A 4 x 4 mesh of quadrilaterals over `[0, 4]^2` in the plane `z = 0`, its vertices moved
/// by up to `jitter` (0 for unit squares), counter-clockwise.
fn mesh(jitter: f64) -> Vec<[Vec3<f64>; 4]> {
    let mut rng = Rng(5);
    let mut grid = [[(0.0, 0.0); 5]; 5];
    for (i, row) in grid.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            let inner = (1..4).contains(&i) && (1..4).contains(&j);
            let (dx, dy) = if inner {
                (rng.range(-jitter, jitter), rng.range(-jitter, jitter))
            } else {
                (0.0, 0.0)
            };
            *p = (i as f64 + dx, j as f64 + dy);
        }
    }
    let at = |i: usize, j: usize| Vec3::new(grid[i][j].0, grid[i][j].1, 0.0);
    let mut tiles = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            tiles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    tiles
}

/// The test points: every interior vertex, points at 1/4, 1/2 and 3/4 along every edge
/// that is not on the mesh's border, and the tile centres.
fn mesh_points(tiles: &[[Vec3<f64>; 4]]) -> Vec<Vec3<f64>> {
    let mut points = Vec::new();
    let inner = |p: Vec3<f64>| p.x > 0.0 && p.x < 4.0 && p.y > 0.0 && p.y < 4.0;
    for t in tiles {
        for k in 0..4 {
            let (a, b) = (t[k], t[(k + 1) % 4]);
            // Each edge is shared by two tiles; take it from the one that lists it with
            // a before b in the lexicographic order, so it is tested once.
            if (a.x, a.y) < (b.x, b.y) && inner(a + (b - a) * 0.5) {
                for f in [0.25, 0.5, 0.75] {
                    points.push(a + (b - a) * f);
                }
            }
            if inner(a) && !points.contains(&a) {
                points.push(a);
            }
        }
        points.push((t[0] + t[1] + t[2] + t[3]) * 0.25);
    }
    // Points whose test line (to +x) runs exactly through an interior vertex further right.
    for t in tiles {
        let q = t[0];
        if inner(q) {
            for dx in [0.31, 1.17] {
                let p = Vec3::new(q.x - dx, q.y, 0.0);
                if inner(p) {
                    points.push(p);
                }
            }
        }
    }
    points
}

/// Rays through every test point, straight down and obliquely: how many rays do not hit
/// exactly one tile, for each method.
#[derive(Debug, Clone, Copy, Default)]
struct Tiling {
    rays: usize,
    naive_crossing: usize,
    naive_triangles: usize,
    convex: usize,
    nonzero: usize,
    even_odd: usize,
    triangles: usize,
}

fn tiling<R: Real>(jitter: f64) -> Tiling {
    let tiles = mesh(jitter);
    let converted: Vec<[Vec3<R>; 4]> = tiles.iter().map(|t| t.map(Vec3::from_f64)).collect();
    let mut out = Tiling::default();
    let far = R::from_f64(f64::INFINITY);
    for p in mesh_points(&tiles) {
        for slope in [(0.0, 0.0), (0.3, -0.2)] {
            out.rays += 1;
            let origin = Vec3::new(p.x + slope.0, p.y + slope.1, 1.0);
            let ray = Ray::new(
                Vec3::<R>::from_f64(origin),
                Vec3::<R>::from_f64(Vec3::new(-slope.0, -slope.1, -1.0)),
            );
            let (mut crossing, mut naive_tri, mut convex, mut nonzero, mut even_odd, mut tri) =
                (0, 0, 0, 0, 0, 0);
            for t in &converted {
                // The naive crossing test on the hit point (z = 0 plane: t = origin.z).
                let hit = to64(ray.at(ray.origin.z / -ray.dir.z));
                let flat: Vec<(f64, f64)> =
                    t.iter().map(|q| (q.x.to_f64(), q.y.to_f64())).collect();
                crossing += usize::from(naive_crossing(&flat, (hit.x, hit.y)));
                for (rule, count) in [
                    (FillRule::Convex, &mut convex),
                    (FillRule::NonZero, &mut nonzero),
                    (FillRule::EvenOdd, &mut even_odd),
                ] {
                    *count += usize::from(Polygon::new(t, rule).hits(&ray, R::ZERO, far));
                }
                for half in [[t[0], t[1], t[2]], [t[0], t[2], t[3]]] {
                    naive_tri += usize::from(naive_triangle(&ray, half).is_some());
                    tri += usize::from(Triangle::flat(half).hits(&ray, R::ZERO, far));
                }
            }
            out.naive_crossing += usize::from(crossing != 1);
            out.naive_triangles += usize::from(naive_tri != 1);
            out.convex += usize::from(convex != 1);
            out.nonzero += usize::from(nonzero != 1);
            out.even_odd += usize::from(even_odd != 1);
            out.triangles += usize::from(tri != 1);
        }
    }
    out
}

/// A regular pentagram of radius 1 about the origin, drawn in one stroke.
fn pentagram() -> [Vec3<f64>; 5] {
    let p: Vec<Vec3<f64>> = (0..5)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 + 0.4 * std::f64::consts::PI * f64::from(k);
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    [p[0], p[2], p[4], p[1], p[3]]
}

/// The winding number by summing angles (an independent reference, in f64).
fn winding_by_angles(vertices: &[Vec3<f64>], p: Vec3<f64>) -> i32 {
    let mut sum = 0.0;
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        let (a, b) = (a - p, b - p);
        sum += (a.x * b.y - a.y * b.x).atan2(a.x * b.x + a.y * b.y);
    }
    (sum / std::f64::consts::TAU).round() as i32
}

/// On a grid over the pentagram (plus every point whose `y` is a vertex's, where a test
/// line runs through a vertex): points where each method disagrees with the reference, and
/// how many points have winding number 2 (inside by non-zero, outside by even-odd).
#[derive(Debug, Clone, Copy, Default)]
struct Star {
    points: usize,
    winding_two: usize,
    naive_wrong: usize,
    winding_wrong: usize,
    nonzero_wrong: usize,
    even_odd_wrong: usize,
}

fn star<R: Real>() -> Star {
    let star64 = pentagram();
    let star: Vec<Vec3<R>> = star64.iter().map(|&p| Vec3::from_f64(p)).collect();
    let nonzero = Polygon::new(&star, FillRule::NonZero);
    let even_odd = Polygon::new(&star, FillRule::EvenOdd);
    let flat: Vec<(f64, f64)> = star.iter().map(|q| (q.x.to_f64(), q.y.to_f64())).collect();
    let reference: Vec<Vec3<f64>> = star.iter().map(|&q| to64(q)).collect();
    let mut ys: Vec<f64> = (0..81)
        .map(|j| -1.1 + 2.2 * (f64::from(j) + 0.5) / 81.0)
        .collect();
    ys.extend(reference.iter().map(|q| q.y));
    let mut out = Star::default();
    for &y in &ys {
        for i in 0..81 {
            let x = -1.1 + 2.2 * (f64::from(i) + 0.5) / 81.0;
            let p = Vec3::<R>::from_f64(Vec3::new(x, y, 0.0));
            let p64 = to64(p);
            // Skip points within 1e-6 of an edge or vertex: there the answer is the
            // boundary rule's, which the tiling test checks.
            let near_edge = (0..5).any(|k| {
                let (a, b) = (reference[k], reference[(k + 1) % 5]);
                let e = b - a;
                let s = ((p64 - a).dot(e) / e.dot(e)).clamp(0.0, 1.0);
                norm(p64 - (a + e * s)) < 1e-6
            });
            if near_edge {
                continue;
            }
            out.points += 1;
            let w = winding_by_angles(&reference, p64);
            out.winding_two += usize::from(w == 2);
            out.naive_wrong += usize::from(naive_crossing(&flat, (p64.x, p64.y)) != (w % 2 != 0));
            out.winding_wrong += usize::from(nonzero.winding_number(p) != w);
            out.nonzero_wrong += usize::from(nonzero.contains(p) != (w != 0));
            out.even_odd_wrong += usize::from(even_odd.contains(p) != (w % 2 != 0));
        }
    }
    out
}

#[test]
fn point_in_polygon_half_open_rule_counts_every_ray_once() {
    // Rays (vertical and oblique) through the vertices, edges and tile centres of a 4 x 4
    // mesh, and through points whose test line runs through a vertex: how many rays do not
    // hit exactly one tile (measured 2026-12-12, of 224):
    //
    // | mesh | naive crossing (inclusive) | naive Moller-Trumbore (inclusive) | Polygon (3 rules) and Triangle |
    // |---|---|---|---|
    // | unit squares, f32 / f64 | 120 / 120 | 148 / 175 | 0 / 0 |
    // | vertices moved by up to 0.2, f32 / f64 | 6 / 18 | 75 / 73 | 0 / 0 |
    let cases = [
        (0.0, tiling::<f32>(0.0), 100, 120),
        (0.0, tiling::<f64>(0.0), 100, 120),
        (0.2, tiling::<f32>(0.2), 1, 50),
        (0.2, tiling::<f64>(0.2), 5, 50),
    ];
    for (jitter, t, crossing, triangles) in cases {
        assert_eq!(t.rays, 224);
        assert_eq!(
            (t.convex, t.nonzero, t.even_odd, t.triangles),
            (0, 0, 0, 0),
            "{jitter}: {t:?}"
        );
        assert!(
            t.naive_crossing >= crossing && t.naive_triangles >= triangles,
            "{jitter}: {t:?}"
        );
    }
}

#[test]
fn winding_and_even_odd_on_a_pentagram() {
    // 6823 points over a pentagram (away from its edges; including every test line through
    // a vertex), against the winding number by summing angles (measured 2026-12-12): 472
    // points (6.9 %, the inner pentagon) have winding number 2, inside by NonZero and outside
    // by EvenOdd; Polygon::winding_number, NonZero and EvenOdd are right on all of them. The
    // naive crossing test is wrong on 5 in f64 (a test line along the star's horizontal
    // edge divides 0 by 0).
    for (name, s) in [("f32", star::<f32>()), ("f64", star::<f64>())] {
        assert_eq!(s.points, 6823, "{name}");
        assert_eq!(s.winding_two, 472, "{name}");
        assert_eq!(
            (s.winding_wrong, s.nonzero_wrong, s.even_odd_wrong),
            (0, 0, 0),
            "{name}"
        );
    }
    assert!(star::<f64>().naive_wrong >= 1);
}

pub(crate) fn print_table() {
    println!("## 6. tiling");
    for jitter in [0.0, 0.2] {
        println!(
            "jitter {jitter}: f32 {:?}\n            f64 {:?}",
            tiling::<f32>(jitter),
            tiling::<f64>(jitter)
        );
    }
    println!("star f32 {:?}\nstar f64 {:?}", star::<f32>(), star::<f64>());
}
