//! The triangle, with the lecture's barycentric coordinates (see [`Triangle`]).

use core::cmp::Ordering;

use super::SurfaceHit;
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// A triangle `A, B, C`, with optional vertex normals for smooth shading.
///
/// Its outward (geometric) normal is `(B - A) x (C - A)` normalised: it faces a viewer who
/// sees the vertices counter-clockwise.
///
/// The lecture: "`(t_A, t_B, t_C)` are proportional to the subtriangle areas", and "the area
/// of a triangle is ½ the length of the cross product of two of its sides". Both uses here
/// are that statement:
///
/// - [`Triangle::barycentric`] of a point `P` in the plane divides the signed areas of the
///   sub-triangles `PBC`, `PCA`, `PAB` by the area of `ABC`, each area being half a cross
///   product (signed by the triangle's normal `n = (B - A) x (C - A)`).
/// - [`Triangle::intersect`] measures the same three sub-triangle areas *as seen along the
///   ray*: projected onto the plane perpendicular to `D`, with `P` the point where the ray
///   pierces that plane. A parallel projection keeps ratios of areas, so the ratios are the
///   same barycentric coordinates; twice the projected signed area of `PBC` is the triple
///   product `D . ((B - E) x (C - E))`. Working this way makes the test watertight: the
///   number for an edge depends only on the edge's two vertices and the ray, and the
///   neighbour that shares the edge (listing it the other way round) computes exactly its
///   negation, so no ray slips between two triangles or hits both.
///
/// The distance comes from the lecture's plane equation, `t = n.(A - E) / n.D`.
///
/// # Edges and vertices
///
/// A ray exactly through an edge (a projected area exactly zero) is decided as if the ray
/// were moved by an infinitesimal `δ = ε x + ε² y + ε³ z` (symbolic perturbation): the
/// edge `V_i -> V_j` counts for the triangle when the first non-zero component of
/// `(V_i - V_j) x D` has the sign of `n.D`. That number is exactly antisymmetric in the
/// edge's direction, so of two triangles sharing an edge (consistently oriented, or not)
/// exactly one is hit, and a ray through a vertex shared by a fan of triangles that
/// surrounds it hits exactly one of the fan.
///
/// ```
/// use cardray::shapes::Triangle;
/// use cardray::{Ray, Vec3};
///
/// static T: Triangle<f64> = Triangle::flat([
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(0.0, 1.0, 0.0),
/// ]);
/// let ray = Ray::new(Vec3::new(0.25, 0.25, 2.0), Vec3::new(0.0, 0.0, -1.0));
/// let hit = T.intersect(&ray, 0.0, f64::INFINITY).unwrap();
/// assert_eq!(hit.t, 2.0);
/// assert_eq!(hit.normal, Vec3::new(0.0, 0.0, 1.0));
/// assert_eq!(T.barycentric(ray.at(hit.t)), Some([0.5, 0.25, 0.25]));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle<R> {
    /// `A`, `B`, `C`.
    pub vertices: [Vec3<R>; 3],
    /// Normals at `A`, `B`, `C` (any non-zero length), interpolated for shading; `None`
    /// shades with the geometric normal.
    pub normals: Option<[Vec3<R>; 3]>,
}

impl<R: Copy> Triangle<R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "triangle";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A triangle from its vertices and optional vertex normals.
    pub const fn new(vertices: [Vec3<R>; 3], normals: Option<[Vec3<R>; 3]>) -> Self {
        Self { vertices, normals }
    }

    /// A flat-shaded triangle (no vertex normals).
    pub const fn flat(vertices: [Vec3<R>; 3]) -> Self {
        Self::new(vertices, None)
    }
}

/// Where a ray pierces a triangle: the distance and the barycentric coordinates.
pub(super) struct Pierce<R> {
    pub(super) t: R,
    pub(super) bary: [R; 3],
    /// `(B - A) x (C - A)`, not normalised.
    pub(super) n: Vec3<R>,
}

impl<R: Real> Triangle<R> {
    /// The nearest hit with `t_min < t < t_max`, if any.
    ///
    /// `normal` is the interpolated vertex normal (normalised) when the triangle has vertex
    /// normals, the geometric one otherwise; `geometric_normal` is always
    /// `(B - A) x (C - A)` normalised. A ray parallel to the plane misses.
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        self.surface(self.pierce(ray, t_min, t_max)?)
    }

    /// The hit's normals from where the ray pierced.
    #[inline]
    pub(super) fn surface(&self, hit: Pierce<R>) -> Option<SurfaceHit<R>> {
        let geometric = hit.n.try_unit()?;
        let normal = self
            .normals
            .and_then(|[na, nb, nc]| {
                let [ta, tb, tc] = hit.bary;
                (na * ta + nb * tb + nc * tc).try_unit()
            })
            .unwrap_or(geometric);
        Some(SurfaceHit {
            t: hit.t,
            normal,
            geometric_normal: geometric,
        })
    }

    /// Whether the ray hits the triangle with `t_min < t < t_max` (no normal is computed).
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.pierce(ray, t_min, t_max).is_some()
    }

    /// The barycentric coordinates `(t_A, t_B, t_C)` of `p`, so that
    /// `p = t_A A + t_B B + t_C C` (for `p` in the plane; a point off it is taken
    /// perpendicularly onto it).
    ///
    /// As the lecture: each coordinate is the area of the sub-triangle opposite its vertex
    /// (`PBC` for `t_A`) over the area of `ABC`, areas being half a cross product. The areas
    /// are signed by the normal `n = (B - A) x (C - A)`, so a point outside has a negative
    /// coordinate; `(C - B) x (P - B)` is parallel to `n` for `P` in the plane, and
    /// `n . ((C - B) x (P - B)) / n . n` is its signed length over `|n|`. The three sum
    /// to 1 up to rounding. `None` for a degenerate triangle or a non-finite result.
    pub fn barycentric(&self, p: Vec3<R>) -> Option<[R; 3]> {
        let [a, b, c] = self.vertices;
        let n = (b - a).cross(c - a);
        let area2 = n.dot(n);
        if !(area2 > R::ZERO && area2.is_finite()) {
            return None;
        }
        let ta = n.dot((c - b).cross(p - b)) / area2;
        let tb = n.dot((a - c).cross(p - c)) / area2;
        let tc = n.dot((b - a).cross(p - a)) / area2;
        (ta.is_finite() && tb.is_finite() && tc.is_finite()).then_some([ta, tb, tc])
    }
    /// The box of the three vertices.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        Aabb::from_points(&self.vertices)
    }

    /// Checks the numbers: finite vertices enclosing a non-zero area, and finite, non-zero
    /// vertex normals.
    pub fn validate(&self) -> Result<(), &'static str> {
        let [a, b, c] = self.vertices;
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            return Err("triangle vertex is not finite");
        }
        let n = (b - a).cross(c - a);
        if n == Vec3::ZERO {
            return Err("triangle is degenerate: its vertices are collinear (zero area)");
        }
        if n.try_unit().is_none() {
            return Err("triangle normal (B - A) x (C - A) overflows or underflows");
        }
        if let Some(normals) = self.normals {
            for v in normals {
                if !v.is_finite() {
                    return Err("triangle vertex normal is not finite");
                }
                if v.try_unit().is_none() {
                    return Err("triangle vertex normal is zero");
                }
            }
        }
        Ok(())
    }

    /// The shared part of [`Self::intersect`] and [`Self::hits`] (and of a mesh's).
    #[inline]
    pub(super) fn pierce(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<Pierce<R>> {
        let [a, b, c] = self.vertices;
        let d = ray.dir;
        let n = (b - a).cross(c - a);
        // Twice the triangle's area as seen along the ray; zero (or NaN) when the ray is
        // parallel to the plane.
        let facing = n.dot(d);
        let positive = if facing > R::ZERO {
            true
        } else if facing < R::ZERO {
            false
        } else {
            return None;
        };
        let (ea, eb, ec) = (a - ray.origin, b - ray.origin, c - ray.origin);
        // Twice the sub-triangle areas PBC, PCA, PAB, as seen along the ray. Each must have
        // the sign of the whole for the ray to pass inside.
        let wa = d.dot(eb.cross(ec));
        let wb = d.dot(ec.cross(ea));
        let wc = d.dot(ea.cross(eb));
        if !(edge_admits(wa, positive, b, c, d)
            && edge_admits(wb, positive, c, a, d)
            && edge_admits(wc, positive, a, b, d))
        {
            return None;
        }
        // The lecture's plane: n . (E + t D - A) = 0.
        let t = n.dot(ea) / facing;
        if !(t > t_min && t < t_max) {
            return None;
        }
        // All three have one sign, so the sum is zero only if all are (a ray through all
        // three edge lines, which rounding alone can produce).
        let whole = wa + wb + wc;
        if !is_nonzero(whole) {
            return None;
        }
        Some(Pierce {
            t,
            bary: [wa / whole, wb / whole, wc / whole],
            n,
        })
    }
}

/// Whether the edge `from -> to`, whose projected sub-triangle area is `w`, lets the ray
/// through: `w` has the triangle's sign, or is zero and the symbolic perturbation (see
/// [`Triangle`]) moves the ray to the inside.
#[inline]
fn edge_admits<R: Real>(w: R, positive: bool, from: Vec3<R>, to: Vec3<R>, dir: Vec3<R>) -> bool {
    if w > R::ZERO {
        positive
    } else if w < R::ZERO {
        !positive
    } else if w == R::ZERO {
        // d/dε of w at E + ε x (then ε² y, ε³ z) is the x (then y, z) component of
        // (from - to) x D. Exactly negated for the edge listed the other way round.
        let g = (from - to).cross(dir);
        for k in [g.x, g.y, g.z] {
            if k > R::ZERO {
                return positive;
            }
            if k < R::ZERO {
                return !positive;
            }
        }
        // The edge is parallel to the ray: the ray grazes the plane.
        false
    } else {
        false // NaN
    }
}

/// Whether `x` is a number other than zero (NaN is not).
#[inline]
fn is_nonzero<R: Real>(x: R) -> bool {
    matches!(
        x.partial_cmp(&R::ZERO),
        Some(Ordering::Less | Ordering::Greater)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::test_support::v;

    fn unit_tri<R: Real>() -> Triangle<R> {
        Triangle::flat([v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)])
    }

    fn down<R: Real>(x: f64, y: f64) -> Ray<R> {
        Ray::new(v(x, y, 3.), v(0., 0., -1.))
    }

    fn inf<R: Real>() -> R {
        R::from_f64(f64::INFINITY)
    }

    fn hit_and_miss<R: Real>() {
        let t = unit_tri::<R>();
        let h = t.intersect(&down(0.25, 0.25), R::ZERO, inf()).unwrap();
        assert_eq!(h.t, R::from_f64(3.0));
        assert_eq!(h.normal, v(0., 0., 1.));
        assert_eq!(h.geometric_normal, v(0., 0., 1.));
        assert!(t.hits(&down(0.25, 0.25), R::ZERO, inf()));
        for (x, y) in [(0.6, 0.6), (-0.1, 0.5), (0.5, -0.1), (2.0, 2.0)] {
            assert!(
                t.intersect(&down(x, y), R::ZERO, inf()).is_none(),
                "{x} {y}"
            );
            assert!(!t.hits(&down(x, y), R::ZERO, inf()));
        }
        // From below, through the back face: same outward normal.
        let up = Ray::new(v(0.25, 0.25, -1.), v(0., 0., 1.));
        let h = t.intersect(&up, R::ZERO, inf()).unwrap();
        assert_eq!((h.t, h.normal), (R::ONE, v(0., 0., 1.)));
        // Behind the origin, and beyond t_max / below t_min.
        let away = Ray::new(v(0.25, 0.25, 3.), v(0., 0., 1.));
        assert!(t.intersect(&away, R::ZERO, inf()).is_none());
        assert!(
            t.intersect(&down(0.25, 0.25), R::ZERO, R::from_f64(3.0))
                .is_none()
        );
        assert!(
            t.intersect(&down(0.25, 0.25), R::from_f64(3.0), inf())
                .is_none()
        );
        assert!(t.hits(&down(0.25, 0.25), R::from_f64(2.9), R::from_f64(3.1)));
        // Non-unit direction: t scales.
        let slow = Ray::new(v(0.25, 0.25, 3.), v(0., 0., -0.5));
        assert_eq!(
            t.intersect(&slow, R::ZERO, inf()).unwrap().t,
            R::from_f64(6.0)
        );
        // Parallel to the plane (in it or above it).
        for z in [0.0, 1.0] {
            let flat = Ray::new(v(-1., 0.25, z), v(1., 0., 0.));
            assert!(t.intersect(&flat, R::ZERO, inf()).is_none());
        }
        // NaN anywhere: no hit.
        let nan = R::from_f64(f64::NAN);
        let bad = Ray::new(v(0.25, 0.25, 3.), Vec3::new(R::ZERO, nan, -R::ONE));
        assert!(t.intersect(&bad, R::ZERO, inf()).is_none());
        assert!(t.intersect(&down(0.25, 0.25), nan, inf()).is_none());
        assert!(t.intersect(&down(0.25, 0.25), R::ZERO, nan).is_none());
        let bad = Ray::new(Vec3::new(nan, R::ZERO, R::ONE), v(0., 0., -1.));
        assert!(t.intersect(&bad, R::ZERO, inf()).is_none());
    }

    #[test]
    fn hit_and_miss_f64() {
        hit_and_miss::<f64>();
    }

    #[test]
    fn hit_and_miss_f32() {
        hit_and_miss::<f32>();
    }

    #[test]
    fn oblique_ray_and_clockwise_triangle() {
        // Clockwise seen from +z: the normal is -z.
        let t = Triangle::flat([v(0., 0., 1.), v(0., 2., 1.), v(2., 0., 1.)]);
        let r = Ray::new(v(0., 0., 0.), v(0.5, 0.5, 1.));
        let h = t.intersect(&r, 0.0, f64::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.normal, v(0., 0., -1.));
        assert_eq!(t.barycentric(r.at(h.t)), Some([0.5, 0.25, 0.25]));
    }

    #[test]
    fn barycentric_matches_analytic_values() {
        let t: Triangle<f64> = Triangle::flat([v(1., 1., 1.), v(5., 1., 1.), v(1., 3., 1.)]);
        let [a, b, c] = t.vertices;
        assert_eq!(t.barycentric(a), Some([1., 0., 0.]));
        assert_eq!(t.barycentric(b), Some([0., 1., 0.]));
        assert_eq!(t.barycentric(c), Some([0., 0., 1.]));
        // Centroid, an edge midpoint, and a point outside (negative t_A).
        assert_eq!(
            t.barycentric(v(7. / 3., 5. / 3., 1.))
                .map(|b| b.map(|x| libm::round(x * 3.0))),
            Some([1., 1., 1.])
        );
        assert_eq!(t.barycentric(v(3., 2., 1.)), Some([0., 0.5, 0.5]));
        assert_eq!(t.barycentric(v(5., 3., 1.)), Some([-1., 1., 1.]));
        // A point above the plane is taken straight down onto it.
        assert_eq!(t.barycentric(v(3., 2., 7.)), Some([0., 0.5, 0.5]));
        // A tilted triangle, in f32: coordinates sum to 1.
        let s = Triangle::flat([v(0.1, 0.2, 0.3), v(1.7, -0.4, 0.9), v(-0.5, 1.1, 2.0)]);
        let [a, b, c] = s.vertices;
        let p = a * 0.2_f32 + b * 0.3 + c * 0.5;
        let [x, y, z] = s.barycentric(p).unwrap();
        assert!((x - 0.2).abs() < 1e-5 && (y - 0.3).abs() < 1e-5 && (z - 0.5).abs() < 1e-5);
        assert!((x + y + z - 1.0).abs() < 1e-6);
        // Degenerate: no coordinates.
        let line: Triangle<f64> = Triangle::flat([v(0., 0., 0.), v(1., 1., 1.), v(2., 2., 2.)]);
        assert_eq!(line.barycentric(v(0., 0., 0.)), None);
    }

    #[test]
    fn intersection_barycentrics_agree_with_areas() {
        let t = Triangle::flat([v(0.1, 0.2, 0.3), v(1.7, -0.4, 0.9), v(-0.5, 1.1, 2.0)]);
        let [a, b, c] = t.vertices;
        let target = a * 0.6_f64 + b * 0.3 + c * 0.1;
        let e = v(3.0, 4.0, -5.0);
        let r = Ray::new(e, target - e);
        let p = t.pierce(&r, 0.0, f64::INFINITY).unwrap();
        assert!((p.t - 1.0).abs() < 1e-12);
        let areas = t.barycentric(r.at(p.t)).unwrap();
        for (x, y) in p.bary.iter().zip(areas) {
            assert!((x - y).abs() < 1e-12);
        }
        assert!((p.bary.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn vertex_normals_are_interpolated() {
        let normals = [v(0., 0., 1.), v(1., 0., 1.), v(0., 1., 1.)];
        let t = Triangle::new(unit_tri::<f64>().vertices, Some(normals));
        assert_eq!(t.validate(), Ok(()));
        // At A: A's normal.
        let h = t.intersect(&down(0.0, 0.0), 0.0, f64::INFINITY).unwrap();
        assert_eq!(h.normal, v(0., 0., 1.));
        // At (0.5, 0.25): t = (0.25, 0.5, 0.25), so N = (0.5, 0.25, 1), normalised.
        let h = t.intersect(&down(0.5, 0.25), 0.0, f64::INFINITY).unwrap();
        let expect = v(0.5, 0.25, 1.).unit();
        assert!((h.normal - expect).length() < 1e-15);
        assert!((h.normal.length() - 1.0).abs() < 1e-15);
        assert_eq!(h.geometric_normal, v(0., 0., 1.));
        // Normals that cancel at the hit fall back to the geometric normal.
        let opposed = [v(1., 0., 0.), v(-1., 0., 0.), v(0., 0., 1.)];
        let t = Triangle::new(t.vertices, Some(opposed));
        let h = t.intersect(&down(0.5, 0.0), 0.0, f64::INFINITY).unwrap();
        assert_eq!(h.normal, v(0., 0., 1.));
    }

    /// Number of triangles of `mesh` the ray hits.
    fn count(mesh: &[Triangle<f64>], r: &Ray<f64>) -> usize {
        let n = mesh
            .iter()
            .filter(|t| t.hits(r, 0.0, f64::INFINITY))
            .count();
        let m = mesh
            .iter()
            .filter(|t| t.intersect(r, 0.0, f64::INFINITY).is_some())
            .count();
        assert_eq!(n, m);
        n
    }

    #[test]
    fn shared_edge_is_hit_exactly_once() {
        // A unit square cut along its diagonal, both halves counter-clockwise.
        let (p0, p1, p2, p3) = (v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.));
        let pair = [Triangle::flat([p0, p1, p2]), Triangle::flat([p0, p2, p3])];
        // The second one listed clockwise (inconsistent mesh): still exactly one.
        let mixed = [Triangle::flat([p0, p1, p2]), Triangle::flat([p0, p3, p2])];
        let dirs = [
            v(0., 0., -1.),
            v(0., 0., 1.),
            v(1., 2., -4.),
            v(-3., 1., -2.),
            v(1., -1., -1.),
            v(-1., 1., 2.),
            v(1., 1., -1.),
        ];
        for mesh in [&pair, &mixed] {
            for s in [0.125, 0.25, 0.5, 0.75, 0.875] {
                let on_edge = v(s, s, 0.);
                for d in dirs {
                    let r = Ray::new(on_edge - d * 2.0, d);
                    assert_eq!(count(mesh, &r), 1, "point {s} dir {d:?}");
                }
            }
            // Through the shared vertices (corners of the square): never both.
            for corner in [p0, p2] {
                for d in dirs {
                    let r = Ray::new(corner - d * 2.0, d);
                    assert!(count(mesh, &r) <= 1, "corner {corner:?} dir {d:?}");
                }
            }
        }
    }

    #[test]
    fn shared_vertex_of_a_fan_is_hit_exactly_once() {
        // Eight triangles around the origin; flat, then with the centre raised (a shallow
        // pyramid, still covering the neighbourhood seen from above).
        let rim = [
            (1., 0.),
            (1., 1.),
            (0., 1.),
            (-1., 1.),
            (-1., 0.),
            (-1., -1.),
            (0., -1.),
            (1., -1.),
        ];
        for apex in [0.0, 0.5] {
            let mut fan = [Triangle::flat([Vec3::ZERO; 3]); 8];
            for (i, tri) in fan.iter_mut().enumerate() {
                let (x0, y0) = rim[i];
                let (x1, y1) = rim[(i + 1) % 8];
                *tri = Triangle::flat([v(0., 0., apex), v(x0, y0, 0.), v(x1, y1, 0.)]);
            }
            for d in [
                v(0., 0., -1.),
                v(1., 0., -1.),
                v(0., 1., -2.),
                v(1., 1., -1.),
                v(-1., 2., -3.),
                v(0.5, -0.25, -1.),
            ] {
                let r = Ray::new(v(0., 0., apex) - d * 4.0, d);
                assert_eq!(count(&fan, &r), 1, "apex {apex} dir {d:?}");
                // And through the middle of each spoke (a shared edge).
                for &(x, y) in &rim {
                    let mid = v(x * 0.5, y * 0.5, apex * 0.5);
                    let r = Ray::new(mid - d * 4.0, d);
                    assert_eq!(count(&fan, &r), 1, "spoke {x} {y} dir {d:?}");
                }
            }
        }
    }

    #[test]
    fn validate_names_the_problem() {
        assert_eq!(unit_tri::<f64>().validate(), Ok(()));
        assert_eq!(unit_tri::<f32>().validate(), Ok(()));
        let line: Triangle<f64> = Triangle::flat([v(0., 0., 0.), v(1., 1., 1.), v(2., 2., 2.)]);
        assert!(line.validate().unwrap_err().contains("degenerate"));
        let same: Triangle<f64> = Triangle::flat([v(1., 2., 3.), v(1., 2., 3.), v(0., 0., 0.)]);
        assert!(same.validate().unwrap_err().contains("degenerate"));
        let nan: Triangle<f64> =
            Triangle::flat([v(0., 0., 0.), v(f64::NAN, 0., 0.), v(0., 1., 0.)]);
        assert!(nan.validate().unwrap_err().contains("not finite"));
        let huge: Triangle<f64> =
            Triangle::flat([v(0., 0., 0.), v(1e200, 0., 0.), v(0., 1e200, 0.)]);
        assert!(huge.validate().unwrap_err().contains("overflows"));
        let zero_n = Triangle::new(unit_tri::<f64>().vertices, Some([Vec3::ZERO; 3]));
        assert!(zero_n.validate().unwrap_err().contains("normal is zero"));
        let inf_n = Triangle::new(
            unit_tri::<f64>().vertices,
            Some([v(0., 0., f64::INFINITY); 3]),
        );
        assert!(inf_n.validate().unwrap_err().contains("not finite"));
        // A degenerate triangle is never hit (and does not panic).
        assert!(!line.hits(&down(0.5, 0.5), 0.0, f64::INFINITY));
    }
}
