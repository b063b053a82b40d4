//! Property tests of triangles and polygons: for random shapes and rays, every hit lies on
//! the plane and inside the shape (re-checked with barycentric coordinates), normals are
//! unit, nothing is NaN, and the fill rules agree wherever they must.
//!
//! Tolerances: a hit point lies within `1e-9 * (1 + |P| + |P - E|)` of the plane in `f64`
//! (`1e-3 * (...)` in `f32`), and its barycentric coordinates are at least `-1e-9` (`-1e-3`)
//! and sum to 1 within `1e-12` (`1e-5`). Rays within 0.06° of the plane (`|n.d| < 1e-3`
//! for unit `n`, `d`) are not held to "must hit"/"must miss": there the answer is
//! legitimately decided by rounding.

use cardray::shapes::{FillRule, Polygon, Triangle};
use cardray::{Ray, Vec3};
use proptest::prelude::*;

fn point(range: f64) -> impl Strategy<Value = Vec3<f64>> {
    prop::array::uniform3(-range..range).prop_map(|[x, y, z]| Vec3::new(x, y, z))
}

/// A triangle whose smallest angle is not tiny (so "clearly inside" is well defined).
fn triangle() -> impl Strategy<Value = Triangle<f64>> {
    prop::array::uniform3(point(10.0))
        .prop_filter("well-shaped", |[a, b, c]| {
            let n = (*b - *a).cross(*c - *a).length();
            let longest = (*b - *a)
                .length()
                .max((*c - *b).length())
                .max((*a - *c).length());
            n > 1e-2 * longest * longest
        })
        .prop_map(Triangle::flat)
}

/// A ray through `target`, from anywhere, with a direction of any length.
fn ray_towards(target: Vec3<f64>, origin: Vec3<f64>, scale: f64) -> Ray<f64> {
    Ray::new(origin, (target - origin) * scale)
}

fn close_to_unit(v: Vec3<f64>, tol: f64) -> bool {
    v.is_finite() && (v.length() - 1.0).abs() < tol
}

/// A convex polygon: points of an ellipse at sorted angles, in a random plane, either
/// orientation, plus the plane's unit normal `e1 x e2` and in-plane basis.
#[derive(Clone, Debug)]
struct ConvexCase {
    vertices: Vec<Vec3<f64>>,
    centre: Vec3<f64>,
    e1: Vec3<f64>,
    e2: Vec3<f64>,
    /// 2D vertices in the (e1, e2) basis.
    flat: Vec<(f64, f64)>,
}

fn basis(normal: Vec3<f64>) -> Option<(Vec3<f64>, Vec3<f64>)> {
    let n = normal.try_unit()?;
    let helper = if n.x.abs() < 0.6 {
        Vec3::new(1.0, 0.0, 0.0)
    } else {
        Vec3::new(0.0, 1.0, 0.0)
    };
    let e1 = helper.cross(n).unit();
    Some((e1, n.cross(e1)))
}

fn convex_polygon() -> impl Strategy<Value = ConvexCase> {
    (
        point(10.0),
        point(1.0),
        0.3_f64..5.0,
        0.3_f64..5.0,
        prop::collection::vec(0.0_f64..std::f64::consts::TAU, 3..12),
        any::<bool>(),
    )
        .prop_filter_map(
            "a plane and distinct angles",
            |(centre, normal, a, b, mut angles, reverse)| {
                let (e1, e2) = basis(normal)?;
                angles.sort_by(f64::total_cmp);
                let gaps_ok = angles.windows(2).all(|w| w[1] - w[0] > 0.05)
                    && angles[0] + std::f64::consts::TAU - angles[angles.len() - 1] > 0.05;
                if !gaps_ok {
                    return None;
                }
                let mut flat: Vec<(f64, f64)> =
                    angles.iter().map(|t| (a * t.cos(), b * t.sin())).collect();
                if reverse {
                    flat.reverse();
                }
                let vertices = flat
                    .iter()
                    .map(|&(x, y)| centre + e1 * x + e2 * y)
                    .collect();
                Some(ConvexCase {
                    vertices,
                    centre,
                    e1,
                    e2,
                    flat,
                })
            },
        )
}

impl ConvexCase {
    fn at(&self, x: f64, y: f64) -> Vec3<f64> {
        self.centre + self.e1 * x + self.e2 * y
    }

    /// The smallest signed distance of `(x, y)` inside the edges (negative outside),
    /// computed in the polygon's own 2D basis.
    fn inset(&self, x: f64, y: f64) -> f64 {
        let n = self.flat.len();
        let orientation = {
            let mut area = 0.0;
            for i in 0..n {
                let (a, b) = (self.flat[i], self.flat[(i + 1) % n]);
                area += a.0 * b.1 - a.1 * b.0;
            }
            area.signum()
        };
        (0..n)
            .map(|i| {
                let (a, b) = (self.flat[i], self.flat[(i + 1) % n]);
                let (ex, ey) = (b.0 - a.0, b.1 - a.1);
                orientation * (ex * (y - a.1) - ey * (x - a.0)) / ex.hypot(ey)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether `p` lies in one of the fan triangles `(v_0, v_i, v_i+1)`, by their
    /// barycentric coordinates (each at least `-tol`).
    fn in_fan(&self, p: Vec3<f64>, tol: f64) -> bool {
        self.vertices.windows(2).skip(1).any(|w| {
            Triangle::flat([self.vertices[0], w[0], w[1]])
                .barycentric(p)
                .is_some_and(|b| b.iter().all(|&x| x >= -tol))
        })
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn triangle_hits_lie_on_the_plane_and_inside(
        tri in triangle(),
        bary in prop::array::uniform2(-0.3_f64..1.3),
        origin in point(20.0),
        scale in 0.05_f64..20.0,
    ) {
        let [a, b, c] = tri.vertices;
        prop_assert_eq!(tri.validate(), Ok(()));
        let [u, v] = bary;
        let w = 1.0 - u - v;
        let target = a * w + b * u + c * v;
        let ray = ray_towards(target, origin, scale);
        let n = (b - a).cross(c - a).unit();
        let grazing = n.dot(ray.dir.unit()).abs() < 1e-3;
        let hit = tri.intersect(&ray, 0.0, f64::INFINITY);
        prop_assert_eq!(hit.is_some(), tri.hits(&ray, 0.0, f64::INFINITY));
        if let Some(h) = hit {
            prop_assert!(h.t.is_finite() && h.t > 0.0);
            prop_assert!(close_to_unit(h.normal, 1e-12) && close_to_unit(h.geometric_normal, 1e-12));
            prop_assert!((h.geometric_normal - n).length() < 1e-12);
            let p = ray.at(h.t);
            let tol = 1e-9 * (1.0 + p.length() + (p - origin).length());
            prop_assert!(n.dot(p - a).abs() <= tol, "off the plane by {}", n.dot(p - a));
            let coords = tri.barycentric(p).expect("non-degenerate");
            prop_assert!(coords.iter().all(|&x| x >= -1e-9), "{:?}", coords);
            prop_assert!((coords.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            // The ray was aimed at `target`, reached at t = 1 / scale.
            if !grazing {
                prop_assert!((h.t * scale - 1.0).abs() < 1e-6, "t {} scale {}", h.t, scale);
            }
        }
        if !grazing && u.min(v).min(w) > 1e-6 {
            prop_assert!(hit.is_some(), "clearly inside but missed");
        }
        if !grazing && u.min(v).min(w) < -1e-6 {
            prop_assert!(hit.is_none(), "clearly outside but hit");
        }
        // t_max just short of the hit excludes it.
        if let Some(h) = hit {
            prop_assert!(!tri.hits(&ray, 0.0, h.t));
        }
    }

    #[test]
    fn triangle_hits_in_f32_are_sane(
        tri in triangle(),
        bary in prop::array::uniform2(-0.3_f64..1.3),
        origin in point(20.0),
        scale in 0.05_f64..20.0,
    ) {
        let [a, b, c] = tri.vertices;
        let [u, v] = bary;
        let target = a * (1.0 - u - v) + b * u + c * v;
        let ray64 = ray_towards(target, origin, scale);
        let tri32 = Triangle::flat(tri.vertices.map(Vec3::<f32>::from_f64));
        let ray = Ray::new(Vec3::<f32>::from_f64(ray64.origin), Vec3::<f32>::from_f64(ray64.dir));
        prop_assert_eq!(tri32.validate(), Ok(()));
        if let Some(h) = tri32.intersect(&ray, 0.0, f32::INFINITY) {
            prop_assert!(h.t.is_finite() && h.t > 0.0);
            prop_assert!((h.normal.length() - 1.0).abs() < 1e-5);
            let p = ray.at(h.t);
            let [a, b, c] = tri32.vertices;
            let n = (b - a).cross(c - a).unit();
            let tol = 1e-3 * (1.0 + p.length() + (p - ray.origin).length());
            prop_assert!(n.dot(p - a).abs() <= tol);
            let coords = tri32.barycentric(p).expect("non-degenerate");
            prop_assert!(coords.iter().all(|&x| x >= -1e-3), "{:?}", coords);
            prop_assert!((coords.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn convex_polygon_hits_lie_on_the_plane_and_inside(
        case in convex_polygon(),
        xy in prop::array::uniform2(-6.0_f64..6.0),
        origin in point(20.0),
        scale in 0.05_f64..20.0,
    ) {
        let [x, y] = xy;
        let target = case.at(x, y);
        let ray = ray_towards(target, origin, scale);
        let inset = case.inset(x, y);
        let mut hits = [false; 3];
        for (slot, rule) in hits.iter_mut().zip([FillRule::Convex, FillRule::NonZero, FillRule::EvenOdd]) {
            let poly = Polygon::new(&case.vertices, rule);
            prop_assert_eq!(poly.validate(), Ok(()), "{:?}", rule);
            let n = poly.newell_normal().unit();
            prop_assert!((n.cross(case.e1.cross(case.e2))).length() < 1e-9);
            // Parallel to the lecture's normal (and opposite to it).
            let lecture = poly.lecture_normal().unit();
            prop_assert!((n + lecture).length() < 1e-9);
            let grazing = n.dot(ray.dir.unit()).abs() < 1e-3;
            let hit = poly.intersect(&ray, 0.0, f64::INFINITY);
            prop_assert_eq!(hit.is_some(), poly.hits(&ray, 0.0, f64::INFINITY));
            *slot = hit.is_some();
            if let Some(h) = hit {
                prop_assert!(h.t.is_finite() && h.t > 0.0);
                prop_assert!(close_to_unit(h.normal, 1e-12));
                prop_assert_eq!(h.normal, h.geometric_normal);
                prop_assert!((h.normal - n).length() < 1e-12);
                let p = ray.at(h.t);
                let tol = 1e-9 * (1.0 + p.length() + (p - origin).length());
                prop_assert!(n.dot(p - case.vertices[0]).abs() <= tol);
                prop_assert!(poly.contains(p));
                prop_assert!(case.in_fan(p, 1e-9), "hit point in no fan triangle");
                prop_assert!(!poly.hits(&ray, 0.0, h.t));
            }
            if !grazing && inset > 1e-6 {
                prop_assert!(hit.is_some(), "{:?}: clearly inside but missed", rule);
            }
            if !grazing && inset < -1e-6 {
                prop_assert!(hit.is_none(), "{:?}: clearly outside but hit", rule);
            }
        }
        prop_assert!(hits[0] == hits[1] && hits[1] == hits[2], "rules disagree: {:?}", hits);
    }

    #[test]
    fn fill_rules_agree_on_convex_polygons(
        case in convex_polygon(),
        points in prop::collection::vec(prop::array::uniform2(-6.0_f64..6.0), 16),
    ) {
        let convex = Polygon::new(&case.vertices, FillRule::Convex);
        let nonzero = Polygon::new(&case.vertices, FillRule::NonZero);
        let evenodd = Polygon::new(&case.vertices, FillRule::EvenOdd);
        // Random points, and the vertices and edge midpoints (exactly on the boundary).
        let mut probes: Vec<Vec3<f64>> = points.iter().map(|&[x, y]| case.at(x, y)).collect();
        probes.extend(case.vertices.iter().copied());
        probes.extend(
            case.vertices.iter().zip(case.vertices.iter().cycle().skip(1)).map(|(&a, &b)| (a + b) * 0.5),
        );
        for p in probes {
            let inside = convex.contains(p);
            prop_assert_eq!(inside, nonzero.contains(p), "{:?}", p);
            prop_assert_eq!(inside, evenodd.contains(p), "{:?}", p);
            prop_assert_eq!(nonzero.winding_number(p), i32::from(inside));
        }
        for &[x, y] in &points {
            let inset = case.inset(x, y);
            if inset.abs() > 1e-6 {
                prop_assert_eq!(convex.contains(case.at(x, y)), inset > 0.0);
            }
        }
    }

    #[test]
    fn nonzero_and_even_odd_agree_on_simple_star_shaped_polygons(
        centre in point(10.0),
        normal in point(1.0),
        radii in prop::collection::vec(0.2_f64..3.0, 3..16),
        points in prop::collection::vec(prop::array::uniform2(-3.5_f64..3.5), 32),
    ) {
        // Vertices at evenly spaced angles with random radii: simple (star-shaped about
        // the centre), usually not convex.
        let Some((e1, e2)) = basis(normal) else { return Ok(()); };
        let k = radii.len() as f64;
        let vertices: Vec<Vec3<f64>> = radii
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let t = std::f64::consts::TAU * i as f64 / k;
                centre + e1 * (r * t.cos()) + e2 * (r * t.sin())
            })
            .collect();
        let nonzero = Polygon::new(&vertices, FillRule::NonZero);
        let evenodd = Polygon::new(&vertices, FillRule::EvenOdd);
        prop_assert_eq!(nonzero.validate(), Ok(()));
        prop_assert!(nonzero.contains(centre));
        for &[x, y] in &points {
            let p = centre + e1 * x + e2 * y;
            let w = nonzero.winding_number(p);
            prop_assert!(w == 0 || w == 1, "winding {}", w);
            prop_assert_eq!(nonzero.contains(p), evenodd.contains(p));
        }
    }
}
