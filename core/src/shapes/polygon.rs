//! Planar polygons: the lecture's plane hit, then a point-in-polygon test (see [`Polygon`]).

use core::cmp::Ordering;

use super::SurfaceHit;
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// How a [`Polygon`] decides which points are inside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FillRule {
    /// The lecture's half-plane test: inside every edge's half-plane. The fastest; the
    /// polygon must be convex ([`Polygon::validate`] checks it).
    Convex,
    /// Inside where the winding number is not zero (a pentagram's centre is inside).
    NonZero,
    /// Inside where a ray from the point crosses the boundary an odd number of times (a
    /// pentagram's centre is outside).
    EvenOdd,
}

/// A planar polygon, convex or not, with borrowed vertices (so a scene can be `static`).
///
/// The edges are `v_i -> v_i+1` and the closing edge `v_n -> v_1`.
///
/// # The plane
///
/// The lecture gives the polygon's normal as `N = (v_n - v_1) x (v_2 - v_1)` and its plane
/// as `N . (p - v_1) = 0`, so a ray `E + t D` meets it at
/// `t = ((N . v_1) - (N . E)) / (N . D)` (computed as `N . (v_1 - E) / N . D`, the same
/// number with one cancellation fewer).
///
/// `N` here is computed by Newell's method, which averages over every vertex (so it does
/// not depend on the first three being well placed, and its length is twice the area) and
/// is the right-hand-rule normal: **for vertices counter-clockwise as seen by a viewer, the
/// normal points towards the viewer**, the same way as [`Triangle`](super::Triangle)'s
/// `(B - A) x (C - A)`. On a convex polygon it is parallel to the lecture's formula but
/// opposite in direction: `(v_n - v_1) x (v_2 - v_1) = -(v_2 - v_1) x (v_n - v_1)`. With
/// this orientation the lecture's half-plane test reads exactly as written (`N x e`
/// points into the polygon); with the lecture's own `N` it would point out.
///
/// Newell's sum is the polygon's signed area, and the lobes of a self-intersecting outline
/// count with opposite signs: a symmetric bow-tie's cancel exactly and leave `N = 0`
/// although it encloses an area of 2 (under either rule). When the sum is exactly zero the
/// plane is found from the vertices instead ([`Polygon::normal`]): the cross product of the
/// two least parallel vectors from `v_1` to the other vertices. Every polygon whose sum is
/// not zero keeps Newell's normal, bit for bit.
///
/// # Inside
///
/// The hit point is tested in 2D, as the lecture suggests, by dropping the coordinate of
/// the normal's largest component (a projection along an axis: crossings and windings are
/// unchanged by it). The two kept axes are ordered so the projection keeps the polygon's
/// orientation, so a counter-clockwise polygon stays counter-clockwise and its winding
/// numbers stay positive. Then, by [`FillRule`]:
///
/// - [`FillRule::Convex`]: the lecture's half-planes. For each edge `e = v_i -> v_i+1`,
///   `e^R` is `e` turned 90° counter-clockwise about `N` (in 2D, `(e_x, e_y) -> (-e_y, e_x)`),
///   and `e^R . (P - v_i) < 0` puts `P` outside.
/// - [`FillRule::NonZero`]: the winding number, by Dan Sunday's "isLeft" formulation
///   (upward crossings of the test line with `P` on the edge's left count +1, downward
///   ones with `P` on its right -1).
/// - [`FillRule::EvenOdd`]: the crossing (ray casting) test of Haines' *Point in Polygon
///   Strategies*: a ray from `P` along +x; an odd number of crossings is inside.
///
/// All three evaluate the same quantity per edge, `e^R . (P - v_i)`, computed as the 2D
/// cross product `(v_i - P) x (v_i+1 - P)`, which is the same number and is exactly negated
/// when the edge is listed the other way round.
///
/// # Vertices and edges
///
/// The crossing and winding tests use the half-open rule of W. Randolph Franklin's code,
/// `(y_i > y) != (y_j > y)`: an edge crosses the test line when one end is strictly above
/// it and the other on or below it. So a test line through a vertex counts the two edges
/// meeting there once between them (or not at all, at a vertex that only touches the line),
/// never twice, and an edge lying along the test line is never counted.
///
/// For a point exactly on the boundary, all three rules give the same answer: the one for
/// the point moved by an infinitesimal `(ε, ε²)` in the projected coordinates (a little
/// along the first kept axis, much less along the second). So a point on an edge or vertex
/// is inside on the polygon's "bottom" and "left" edges (as the projection sees them) and
/// outside on its "top" and "right" ones, and polygons that tile a plane share each edge
/// and vertex between them: a ray through a vertex shared by four squares hits exactly one.
///
/// ```
/// use cardray::shapes::{FillRule, Polygon};
/// use cardray::{Ray, Vec3};
///
/// static L: [Vec3<f64>; 6] = [
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(2.0, 0.0, 0.0),
///     Vec3::new(2.0, 1.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(1.0, 2.0, 0.0),
///     Vec3::new(0.0, 2.0, 0.0),
/// ];
/// static SHAPE: Polygon<'static, f64> = Polygon::new(&L, FillRule::NonZero);
/// assert_eq!(SHAPE.validate(), Ok(()));
/// let down = |x, y| Ray::new(Vec3::new(x, y, 1.0), Vec3::new(0.0, 0.0, -1.0));
/// let hit = SHAPE.intersect(&down(0.5, 1.5), 0.0, f64::INFINITY).unwrap();
/// assert_eq!((hit.t, hit.normal), (1.0, Vec3::new(0.0, 0.0, 1.0)));
/// assert!(!SHAPE.hits(&down(1.5, 1.5), 0.0, f64::INFINITY)); // the notch
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon<'a, R> {
    /// `v_1 ... v_n`, in order around the polygon; at least three, coplanar.
    pub vertices: &'a [Vec3<R>],
    /// Which points are inside.
    pub rule: FillRule,
}

impl<'a, R: Copy> Polygon<'a, R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "polygon";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A polygon from its vertices and fill rule.
    pub const fn new(vertices: &'a [Vec3<R>], rule: FillRule) -> Self {
        Self { vertices, rule }
    }
}

/// The 2D view of the polygon's plane: which coordinates are kept, in which order.
#[derive(Clone, Copy)]
struct Projection {
    u: usize,
    v: usize,
}

impl Projection {
    /// Drops the axis of `n`'s largest component; orders the other two so that the
    /// projection keeps orientation (the dropped axis' component of `n` is positive in the
    /// `(u, v, dropped)` frame).
    fn along<R: Real>(n: Vec3<R>) -> Self {
        let abs = |x: R| if x < R::ZERO { -x } else { x };
        let (ax, ay, az) = (abs(n.x), abs(n.y), abs(n.z));
        let k = if ax >= ay && ax >= az {
            0
        } else if ay >= az {
            1
        } else {
            2
        };
        let (u, v) = ((k + 1) % 3, (k + 2) % 3);
        if n.axis(k) < R::ZERO {
            Self { u: v, v: u }
        } else {
            Self { u, v }
        }
    }

    /// `(a - p) x (b - p)` in the projection: positive when `p` is left of `a -> b`.
    /// Equal to `e^R . (p - a)` (for `e = b - a`), and exactly negated when `a` and `b`
    /// swap.
    #[inline]
    fn side<R: Real>(self, a: Vec3<R>, b: Vec3<R>, p: Vec3<R>) -> R {
        let (au, av) = (
            a.axis(self.u) - p.axis(self.u),
            a.axis(self.v) - p.axis(self.v),
        );
        let (bu, bv) = (
            b.axis(self.u) - p.axis(self.u),
            b.axis(self.v) - p.axis(self.v),
        );
        au * bv - av * bu
    }
}

impl<R: Real> Polygon<'_, R> {
    /// The polygon's planarity tolerance, relative to its size: every vertex must lie
    /// within `PLANARITY_TOLERANCE * size` of the plane through `v_1` with the Newell
    /// normal, where `size` is the largest distance from `v_1` to another vertex. For
    /// [`FillRule::Convex`] it is also how far (in the same units, measured in the 2D
    /// projection) a vertex may stray outside an edge's line and still count as convex.
    pub const PLANARITY_TOLERANCE: f64 = 1e-4;

    /// The edges `(v_i, v_i+1)`, the last one closing the polygon.
    fn edges(&self) -> impl Iterator<Item = (Vec3<R>, Vec3<R>)> + '_ {
        self.vertices
            .iter()
            .copied()
            .zip(self.vertices.iter().copied().cycle().skip(1))
    }

    /// The Newell normal, not normalised: its length is twice the polygon's area (for a
    /// planar, simple polygon), it points towards a viewer who sees the vertices
    /// counter-clockwise, and it is zero for fewer than three vertices.
    ///
    /// Newell's sums `N_x = Σ (y_i - y_j)(z_i + z_j)` (and cyclically) are taken over the
    /// vertices relative to `v_1`, which leaves them unchanged but keeps them accurate far
    /// from the origin.
    pub fn newell_normal(&self) -> Vec3<R> {
        let Some(&origin) = self.vertices.first() else {
            return Vec3::ZERO;
        };
        let mut n = Vec3::ZERO;
        for (a, b) in self.edges() {
            let (a, b) = (a - origin, b - origin);
            n = n + Vec3::new(
                (a.y - b.y) * (a.z + b.z),
                (a.z - b.z) * (a.x + b.x),
                (a.x - b.x) * (a.y + b.y),
            );
        }
        n
    }

    /// The polygon's normal, not normalised: [`Self::newell_normal`], unless its sum cancels
    /// to exactly zero (a self-intersecting outline whose lobes have equal and opposite
    /// areas, such as a symmetric bow-tie); then [`Self::spanning_normal`]. Zero only for
    /// vertices on one line (or fewer than three). Every ray test uses this normal.
    pub fn normal(&self) -> Vec3<R> {
        let n = self.newell_normal();
        if n == Vec3::ZERO {
            self.spanning_normal()
        } else {
            n
        }
    }

    /// A normal of the plane through the vertices that needs no area: `a x b`, where `a` is
    /// the longest vector from `v_1` to another vertex and `b` the one of those vectors
    /// least parallel to `a` (the largest `|a x b|`; the first on ties). Zero when every
    /// vertex lies on one line. Its length is not an area, and its direction is fixed by
    /// the vertex order only as far as `a` and `b` are.
    pub fn spanning_normal(&self) -> Vec3<R> {
        let Some(&origin) = self.vertices.first() else {
            return Vec3::ZERO;
        };
        let mut a = Vec3::ZERO;
        let mut longest = R::ZERO;
        for &v in self.vertices {
            let d = v - origin;
            let length = d.dot(d);
            if length > longest {
                (a, longest) = (d, length);
            }
        }
        let mut n = Vec3::ZERO;
        let mut largest = R::ZERO;
        for &v in self.vertices {
            let c = a.cross(v - origin);
            let size = c.dot(c);
            if size > largest {
                (n, largest) = (c, size);
            }
        }
        n
    }

    /// The lecture's normal `(v_n - v_1) x (v_2 - v_1)`, not normalised (zero for fewer than
    /// three vertices). For a convex polygon it is anti-parallel to
    /// [`Self::newell_normal`]; kept for teaching and tests.
    pub fn lecture_normal(&self) -> Vec3<R> {
        match (
            self.vertices.first(),
            self.vertices.get(1),
            self.vertices.last(),
        ) {
            (Some(&v1), Some(&v2), Some(&vn)) if self.vertices.len() >= 3 => {
                (vn - v1).cross(v2 - v1)
            }
            _ => Vec3::ZERO,
        }
    }

    /// The nearest hit with `t_min < t < t_max`, if any; the normal is the unit
    /// [`Self::normal`] (both `normal` and `geometric_normal`). A ray parallel to the plane
    /// misses.
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        let n = self.normal();
        let t = self.pierce(n, ray, t_min, t_max)?;
        Some(SurfaceHit::new(t, n.try_unit()?))
    }

    /// Whether the ray hits the polygon with `t_min < t < t_max` (no normal is computed).
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.pierce(self.normal(), ray, t_min, t_max).is_some()
    }

    /// Whether `p`, a point assumed to lie in the polygon's plane, is inside by the
    /// polygon's [`FillRule`]. A point off the plane is judged by its projection along the
    /// dropped axis (see [`Polygon`], also for points on the boundary).
    pub fn contains(&self, p: Vec3<R>) -> bool {
        self.contains_in(Projection::along(self.normal()), p)
    }

    /// The winding number of the polygon around `p` (assumed in the plane): how many times
    /// the boundary turns counter-clockwise around `p`, seen from the side the normal
    /// points to. 1 inside a simple polygon, 0 outside, 2 in a pentagram's centre. Points
    /// on the boundary follow the rule described on [`Polygon`].
    pub fn winding_number(&self, p: Vec3<R>) -> i32 {
        self.winding_in(Projection::along(self.normal()), p)
    }
    /// The box of the vertices.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        Aabb::from_points(self.vertices)
    }

    /// Checks the numbers; the reason names the problem.
    ///
    /// At least three finite vertices, no two consecutive ones equal, not all on one line,
    /// every vertex within [`Self::PLANARITY_TOLERANCE`] of the plane of [`Self::normal`]
    /// (relative to the polygon's size), an area inside by the fill rule (when Newell's sum
    /// cancels, some point beside an edge must be inside), and for [`FillRule::Convex`]:
    /// convex, i.e. every vertex on the inner side of every edge (within the same
    /// tolerance) and the boundary going round once.
    pub fn validate(&self) -> Result<(), &'static str> {
        let Some(&first) = self.vertices.first() else {
            return Err("polygon needs at least 3 vertices");
        };
        if self.vertices.len() < 3 {
            return Err("polygon needs at least 3 vertices");
        }
        if !self.vertices.iter().all(|v| v.is_finite()) {
            return Err("polygon vertex is not finite");
        }
        if self.edges().any(|(a, b)| a == b) {
            return Err("polygon has two equal consecutive vertices (a zero-length edge)");
        }
        let n = self.normal();
        if n == Vec3::ZERO {
            return Err(
                "polygon is degenerate: its vertices lie on one line (it encloses no area)",
            );
        }
        let Some(unit) = n.try_unit() else {
            return Err("polygon normal overflows or underflows");
        };
        let mut size = R::ZERO;
        for &v in self.vertices {
            let d = (v - first).length();
            if d > size {
                size = d;
            }
        }
        let tolerance = R::from_f64(Self::PLANARITY_TOLERANCE) * size;
        if !tolerance.is_finite() {
            return Err("polygon is too large: its size overflows");
        }
        if !self.within(unit, tolerance) {
            // A tilted outline whose lobes cancel leaves rounding noise in Newell's sum,
            // pointing anywhere: say so rather than call the polygon bent.
            let cancelled = self.newell_is_noise()
                && self
                    .spanning_normal()
                    .try_unit()
                    .is_some_and(|u| self.within(u, tolerance));
            return Err(if cancelled {
                "polygon's signed areas cancel to rounding noise (a self-intersecting outline \
                 whose lobes have equal and opposite areas), so its plane is uncertain: give \
                 its vertices in an axis plane (z = 0, say) and tilt it with a transform"
            } else {
                "polygon is not planar: a vertex is off its plane by more than 1e-4 of its size"
            });
        }
        // (A convex polygon's sum never cancels: the convexity check below refuses it.)
        if self.rule != FillRule::Convex
            && self.newell_normal() == Vec3::ZERO
            && !self.encloses_area(unit, size)
        {
            return Err(
                "polygon is degenerate: it encloses no area (its outline runs back over itself)",
            );
        }
        if self.rule == FillRule::Convex {
            let proj = Projection::along(n);
            for (a, b) in self.edges() {
                let (eu, ev) = (
                    b.axis(proj.u) - a.axis(proj.u),
                    b.axis(proj.v) - a.axis(proj.v),
                );
                let slack = (eu * eu + ev * ev).sqrt() * tolerance;
                for &w in self.vertices {
                    // |e| times w's distance from the edge's line, negative outside.
                    if proj.side(a, b, w) < -slack {
                        return Err("convex polygon is not convex: a vertex lies outside an edge");
                    }
                }
            }
            // Every vertex inside every edge still allows going round twice (a square
            // listed twice); the vertex average of a convex polygon is inside it.
            let count = R::from_f64(self.vertices.len() as f64);
            let mut sum = Vec3::ZERO;
            for &v in self.vertices {
                sum = sum + (v - first);
            }
            let average = first.add_scaled(R::ONE / count, sum);
            if self.winding_in(proj, average) != 1 {
                return Err("convex polygon winds round its interior more than once");
            }
        }
        Ok(())
    }

    /// Whether every vertex is within `tolerance` of the plane through `v_1` with unit
    /// normal `unit`.
    fn within(&self, unit: Vec3<R>, tolerance: R) -> bool {
        let Some(&first) = self.vertices.first() else {
            return false;
        };
        self.vertices.iter().all(|&v| {
            let off = unit.dot(v - first);
            off <= tolerance && -off <= tolerance
        })
    }

    /// Whether every component of Newell's sum is within its rounding error: a few units
    /// in the last place of the sum of its terms' magnitudes, per term.
    fn newell_is_noise(&self) -> bool {
        let Some(&origin) = self.vertices.first() else {
            return true;
        };
        let (mut n, mut size) = (Vec3::ZERO, Vec3::ZERO);
        for (a, b) in self.edges() {
            let (a, b) = (a - origin, b - origin);
            let terms = Vec3::new(
                (a.y - b.y) * (a.z + b.z),
                (a.z - b.z) * (a.x + b.x),
                (a.x - b.x) * (a.y + b.y),
            );
            n = n + terms;
            size = size + Vec3::new(terms.x.abs(), terms.y.abs(), terms.z.abs());
        }
        let steps = R::from_f64(4.0 * (self.vertices.len() as f64 + 2.0));
        [(n.x, size.x), (n.y, size.y), (n.z, size.z)]
            .iter()
            .all(|&(sum, size)| sum.abs() <= steps * size.ulp())
    }

    /// Whether some point beside an edge is inside by the fill rule: a point a 1/1024 of
    /// the polygon's `size` to either side of an edge's midpoint, for up to 64 edges spread
    /// over the outline (so the check stays linear in the vertices). Only a polygon whose
    /// Newell sum cancels needs it: a bow-tie has points inside beside its crossing edges,
    /// an outline that runs back over itself none.
    fn encloses_area(&self, unit: Vec3<R>, size: R) -> bool {
        const PROBES: usize = 64;
        let proj = Projection::along(unit);
        let step = self.vertices.len().div_ceil(PROBES).max(1);
        let offset = size * R::from_f64(1.0 / 1024.0);
        let half = R::from_f64(0.5);
        self.edges().step_by(step).any(|(a, b)| {
            let Some(across) = unit.cross(b - a).try_unit() else {
                return false;
            };
            let middle = a.add_scaled(half, b - a);
            [offset, -offset]
                .iter()
                .any(|&d| self.contains_in(proj, middle.add_scaled(d, across)))
        })
    }

    /// The plane hit `t` if the point is inside.
    #[inline]
    fn pierce(&self, n: Vec3<R>, ray: &Ray<R>, t_min: R, t_max: R) -> Option<R> {
        let &v1 = self.vertices.first()?;
        let facing = n.dot(ray.dir);
        if !is_nonzero(facing) {
            return None; // parallel (or NaN)
        }
        let t = n.dot(v1 - ray.origin) / facing;
        if !(t > t_min && t < t_max) {
            return None;
        }
        self.contains_in(Projection::along(n), ray.at(t))
            .then_some(t)
    }

    fn contains_in(&self, proj: Projection, p: Vec3<R>) -> bool {
        if self.vertices.len() < 3 {
            return false;
        }
        match self.rule {
            FillRule::Convex => self.edges().all(|(a, b)| {
                let s = proj.side(a, b, p);
                if s > R::ZERO {
                    true
                } else if s == R::ZERO {
                    // On the edge's line: inside if (p + (ε, ε²)) is left of the edge,
                    // i.e. the edge goes down, or along +u.
                    let (eu, ev) = (
                        b.axis(proj.u) - a.axis(proj.u),
                        b.axis(proj.v) - a.axis(proj.v),
                    );
                    ev < R::ZERO || (ev == R::ZERO && eu > R::ZERO)
                } else {
                    false // outside, or NaN
                }
            }),
            FillRule::NonZero => self.winding_in(proj, p) != 0,
            FillRule::EvenOdd => {
                let y = p.axis(proj.v);
                let mut inside = false;
                for (a, b) in self.edges() {
                    let (a_above, b_above) = (a.axis(proj.v) > y, b.axis(proj.v) > y);
                    if a_above != b_above {
                        // The edge crosses the test line; it does so right of p when p is
                        // left of an upward edge or right of a downward one (Franklin's
                        // `x < x_crossing`, without the division).
                        let s = proj.side(a, b, p);
                        if (b_above && s > R::ZERO) || (a_above && s < R::ZERO) {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }

    fn winding_in(&self, proj: Projection, p: Vec3<R>) -> i32 {
        let y = p.axis(proj.v);
        let mut winding: i32 = 0;
        for (a, b) in self.edges() {
            if a.axis(proj.v) <= y {
                if b.axis(proj.v) > y && proj.side(a, b, p) > R::ZERO {
                    winding = winding.saturating_add(1); // upward, p on its left
                }
            } else if b.axis(proj.v) <= y && proj.side(a, b, p) < R::ZERO {
                winding = winding.saturating_sub(1); // downward, p on its right
            }
        }
        winding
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

    fn down<R: Real>(x: f64, y: f64) -> Ray<R> {
        Ray::new(v(x, y, 2.), v(0., 0., -1.))
    }

    fn inf<R: Real>() -> R {
        R::from_f64(f64::INFINITY)
    }

    const RULES: [FillRule; 3] = [FillRule::Convex, FillRule::NonZero, FillRule::EvenOdd];

    fn square<R: Real>() -> [Vec3<R>; 4] {
        [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)]
    }

    fn l_shape() -> [Vec3<f64>; 6] {
        [
            v(0., 0., 0.),
            v(2., 0., 0.),
            v(2., 1., 0.),
            v(1., 1., 0.),
            v(1., 2., 0.),
            v(0., 2., 0.),
        ]
    }

    /// A regular pentagon of radius 1 about the origin in z = 0, counter-clockwise from +y.
    fn pentagon() -> [Vec3<f64>; 5] {
        let mut p = [Vec3::ZERO; 5];
        for (k, q) in p.iter_mut().enumerate() {
            let a = core::f64::consts::FRAC_PI_2 + 0.4 * core::f64::consts::PI * k as f64;
            *q = Vec3::new(libm::cos(a), libm::sin(a), 0.0);
        }
        p
    }

    fn pentagram() -> [Vec3<f64>; 5] {
        let p = pentagon();
        [p[0], p[2], p[4], p[1], p[3]]
    }

    fn square_hit_and_miss<R: Real>() {
        let sq = square::<R>();
        for rule in RULES {
            let poly = Polygon::new(&sq, rule);
            assert_eq!(poly.validate(), Ok(()));
            let h = poly.intersect(&down(0.5, 0.25), R::ZERO, inf()).unwrap();
            assert_eq!(h.t, R::from_f64(2.0));
            assert_eq!(h.normal, v(0., 0., 1.));
            assert_eq!(h.geometric_normal, v(0., 0., 1.));
            assert!(poly.hits(&down(0.5, 0.25), R::ZERO, inf()));
            for (x, y) in [(1.5, 0.5), (-0.5, 0.5), (0.5, 1.5), (0.5, -0.5), (3.0, 3.0)] {
                assert!(poly.intersect(&down(x, y), R::ZERO, inf()).is_none());
                assert!(!poly.hits(&down(x, y), R::ZERO, inf()));
            }
            // From below: the same (outward) normal; t scales with a non-unit direction.
            let up = Ray::new(v(0.5, 0.5, -1.), v(0., 0., 4.));
            let h = poly.intersect(&up, R::ZERO, inf()).unwrap();
            assert_eq!((h.t, h.normal), (R::from_f64(0.25), v(0., 0., 1.)));
            // Behind the origin; t limits (strict).
            let away = Ray::new(v(0.5, 0.5, 2.), v(0., 0., 1.));
            assert!(poly.intersect(&away, R::ZERO, inf()).is_none());
            assert!(!poly.hits(&down(0.5, 0.5), R::ZERO, R::from_f64(2.0)));
            assert!(!poly.hits(&down(0.5, 0.5), R::from_f64(2.0), inf()));
            assert!(poly.hits(&down(0.5, 0.5), R::from_f64(1.9), R::from_f64(2.1)));
            // Parallel: in the plane, and above it.
            for z in [0.0, 1.0] {
                let flat = Ray::new(v(-1., 0.5, z), v(1., 0., 0.));
                assert!(poly.intersect(&flat, R::ZERO, inf()).is_none());
            }
            // NaN: no hit.
            let nan = R::from_f64(f64::NAN);
            let bad = Ray::new(v(0.5, 0.5, 2.), Vec3::new(nan, R::ZERO, -R::ONE));
            assert!(poly.intersect(&bad, R::ZERO, inf()).is_none());
            assert!(!poly.hits(&down(0.5, 0.5), nan, inf()));
            assert!(!poly.contains(Vec3::new(nan, R::ZERO, R::ZERO)));
        }
    }

    #[test]
    fn square_hit_and_miss_f64() {
        square_hit_and_miss::<f64>();
    }

    #[test]
    fn square_hit_and_miss_f32() {
        square_hit_and_miss::<f32>();
    }

    #[test]
    fn tilted_polygon_and_orientation() {
        // A hexagon in the plane x + y + z = 3, counter-clockwise seen from (1, 1, 1)*far.
        let c = v::<f64>(1., 1., 1.);
        let (e1, e2) = (v(1., -1., 0.).unit(), v(1., 1., -2.).unit());
        let mut hex = [Vec3::ZERO; 6];
        for (k, q) in hex.iter_mut().enumerate() {
            let a = core::f64::consts::PI / 3.0 * k as f64;
            *q = c + e1 * libm::cos(a) + e2 * libm::sin(a);
        }
        let n = e1.cross(e2); // the right-hand normal
        for rule in RULES {
            let poly = Polygon::new(&hex, rule);
            assert_eq!(poly.validate(), Ok(()));
            let r = Ray::new(v(5., 4., 3.), c - v(5., 4., 3.));
            let h = poly.intersect(&r, 0.0, f64::INFINITY).unwrap();
            assert!((h.t - 1.0).abs() < 1e-12);
            assert!((h.normal - n).length() < 1e-12);
            assert!((h.normal.length() - 1.0).abs() < 1e-15);
            // Newell is anti-parallel to the lecture's (v_n - v_1) x (v_2 - v_1).
            let (newell, lecture) = (poly.newell_normal(), poly.lecture_normal());
            assert!(newell.cross(lecture).length() < 1e-12 * newell.length() * lecture.length());
            assert!(newell.dot(lecture) < 0.0);
            // The half-plane test as the lecture writes it, in 3D, agrees.
            for p in [
                c,
                c + e1 * 0.8,
                c + e1 * 1.2,
                c + e2 * 0.9,
                c - e1 * 0.5 + e2 * 0.7,
            ] {
                let lecture_inside = poly.edges().all(|(a, b)| n.cross(b - a).dot(p - a) >= 0.0);
                assert_eq!(poly.contains(p), lecture_inside, "{rule:?} {p:?}");
            }
            assert_eq!(poly.winding_number(c), 1);
        }
        // Listed the other way round: the normal flips, the winding number too.
        let mut rev = hex;
        rev.reverse();
        let poly = Polygon::new(&rev, FillRule::NonZero);
        assert!((poly.newell_normal().unit() + n).length() < 1e-12);
        assert_eq!(poly.winding_number(c), 1); // seen from its own normal's side
    }

    #[test]
    fn newell_is_parallel_to_the_lecture_on_convex_polygons() {
        let sq = square::<f64>();
        let poly = Polygon::new(&sq, FillRule::Convex);
        assert_eq!(poly.newell_normal(), v(0., 0., 2.)); // twice the area
        assert_eq!(poly.lecture_normal(), v(0., 0., -1.));
        let pent = pentagon();
        let poly = Polygon::new(&pent, FillRule::Convex);
        let (a, b) = (poly.newell_normal(), poly.lecture_normal());
        assert!(a.cross(b).length() < 1e-15 && a.dot(b) < 0.0 && a.z > 0.0);
        let short: [Vec3<f64>; 2] = [v(0., 0., 0.), v(1., 0., 0.)];
        let poly = Polygon::new(&short, FillRule::EvenOdd);
        assert_eq!(poly.lecture_normal(), Vec3::ZERO);
        assert!(!poly.contains(v(0.5, 0., 0.)));
        assert!(!poly.hits(&down(0.5, 0.0), 0.0, f64::INFINITY));
        let empty: [Vec3<f64>; 0] = [];
        let poly = Polygon::new(&empty, FillRule::Convex);
        assert_eq!(poly.newell_normal(), Vec3::ZERO);
        assert!(!poly.contains(Vec3::ZERO));
        assert!(
            poly.intersect(&down(0.0, 0.0), 0.0, f64::INFINITY)
                .is_none()
        );
    }

    #[test]
    fn pentagram_nonzero_versus_even_odd() {
        let star = pentagram();
        let nonzero = Polygon::new(&star, FillRule::NonZero);
        let evenodd = Polygon::new(&star, FillRule::EvenOdd);
        assert_eq!(nonzero.validate(), Ok(()));
        assert_eq!(evenodd.validate(), Ok(()));
        let convex = Polygon::new(&star, FillRule::Convex);
        assert!(convex.validate().unwrap_err().contains("not convex"));
        // The centre: winding 2.
        let centre = Vec3::ZERO;
        assert_eq!(nonzero.winding_number(centre), 2);
        assert!(nonzero.contains(centre));
        assert!(!evenodd.contains(centre));
        assert!(nonzero.hits(&down(0.0, 0.0), 0.0, f64::INFINITY));
        assert!(!evenodd.hits(&down(0.0, 0.0), 0.0, f64::INFINITY));
        // Near the centre, off any axis of symmetry.
        let p = v(0.05, -0.03, 0.);
        assert!(nonzero.contains(p) && !evenodd.contains(p));
        // In each arm (towards each tip, past the inner pentagon): inside under both.
        for tip in pentagon() {
            let arm = tip * 0.7;
            assert_eq!(nonzero.winding_number(arm), 1);
            assert!(nonzero.contains(arm) && evenodd.contains(arm), "{arm:?}");
            let r = Ray::new(arm + v(0., 0., 1.), v(0., 0., -1.));
            assert!(nonzero.hits(&r, 0.0, f64::INFINITY));
            assert!(evenodd.intersect(&r, 0.0, f64::INFINITY).is_some());
            // Between two arms, outside under both.
            let gap = tip * -0.6; // opposite a tip: between two arms
            assert_eq!(nonzero.winding_number(gap), 0);
            assert!(!nonzero.contains(gap) && !evenodd.contains(gap));
        }
        // The star's normal is the pentagon's (+z): it winds counter-clockwise.
        assert!(nonzero.newell_normal().z > 0.0);
    }

    #[test]
    fn concave_l() {
        let l = l_shape();
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let poly = Polygon::new(&l, rule);
            assert_eq!(poly.validate(), Ok(()));
            for (x, y, inside) in [
                (0.5, 0.5, true),
                (1.5, 0.5, true),
                (0.5, 1.5, true),
                (1.5, 1.5, false), // the notch
                (2.5, 0.5, false),
                (0.5, 2.5, false),
                (-0.5, 1.0, false),
                // Test lines through the reflex vertex (1, 1) and along the edge (2,1)-(1,1).
                (0.5, 1.0, true),
                (0.25, 1.0, true),
                (2.5, 1.0, false),
                // On the boundary: the notch's bottom edge (going -x) is a "top" edge.
                (1.5, 1.0, false),
                (1.0, 1.5, false), // on the notch's left edge (going up): a "right" edge
                (0.0, 1.0, true),  // on the outer left edge (going down)
                (1.0, 0.0, true),  // on the bottom edge (going +x)
            ] {
                assert_eq!(poly.contains(v(x, y, 0.)), inside, "{rule:?} ({x}, {y})");
                assert_eq!(poly.hits(&down(x, y), 0.0, f64::INFINITY), inside);
            }
        }
        let poly = Polygon::new(&l, FillRule::Convex);
        assert!(poly.validate().unwrap_err().contains("not convex"));
    }

    #[test]
    fn test_line_through_vertices_counts_once() {
        // A diamond: the test line y = 0 passes through its left and right vertices.
        let diamond: [Vec3<f64>; 4] =
            [v(1., 0., 0.), v(0., 1., 0.), v(-1., 0., 0.), v(0., -1., 0.)];
        for rule in RULES {
            let poly = Polygon::new(&diamond, rule);
            assert!(poly.contains(Vec3::ZERO), "{rule:?}");
            assert!(poly.contains(v(0.9, 0., 0.)));
            assert!(poly.contains(v(-0.9, 0., 0.)));
            assert!(!poly.contains(v(-2., 0., 0.)));
            assert!(!poly.contains(v(2., 0., 0.)));
            assert!(!poly.contains(v(0., 2., 0.)));
            assert!(!poly.contains(v(0., -1.5, 0.)));
        }
        let poly = Polygon::new(&diamond, FillRule::NonZero);
        assert_eq!(poly.winding_number(Vec3::ZERO), 1);
        assert_eq!(poly.winding_number(v(-2., 0., 0.)), 0);
        // A vertex touching the test line from below, and one from above.
        let tri: [Vec3<f64>; 3] = [v(0., 0., 0.), v(2., 1., 0.), v(0., 2., 0.)];
        for rule in RULES {
            let poly = Polygon::new(&tri, rule);
            assert!(!poly.contains(v(-1., 1., 0.)), "{rule:?}");
            assert!(poly.contains(v(0.5, 1., 0.)));
            assert!(!poly.contains(v(1., 2., 0.)));
            assert!(!poly.contains(v(-1., 0., 0.)));
        }
    }

    #[test]
    fn boundary_points_and_shared_vertices() {
        let sq = square::<f64>();
        for rule in RULES {
            let poly = Polygon::new(&sq, rule);
            // Bottom and left edges inside, top and right outside; of the corners only (0, 0).
            for (x, y, inside) in [
                (0.5, 0.0, true),
                (0.0, 0.5, true),
                (0.5, 1.0, false),
                (1.0, 0.5, false),
                (0.0, 0.0, true),
                (1.0, 0.0, false),
                (1.0, 1.0, false),
                (0.0, 1.0, false),
            ] {
                assert_eq!(poly.contains(v(x, y, 0.)), inside, "{rule:?} ({x}, {y})");
                assert_eq!(poly.hits(&down(x, y), 0.0, f64::INFINITY), inside);
            }
        }
        // Four squares around (1, 1), one listed from another corner; a ray
        // through the shared vertex (and through each shared edge) hits exactly one.
        let tiles: [[Vec3<f64>; 4]; 4] = [
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)],
            [v(1., 0., 0.), v(2., 0., 0.), v(2., 1., 0.), v(1., 1., 0.)],
            [v(2., 2., 0.), v(1., 2., 0.), v(1., 1., 0.), v(2., 1., 0.)],
            [v(0., 1., 0.), v(1., 1., 0.), v(1., 2., 0.), v(0., 2., 0.)],
        ];
        for rule in RULES {
            let polys = tiles.each_ref().map(|t| Polygon::new(t, rule));
            for d in [
                v(0., 0., -1.),
                v(0.5, 0.25, -1.),
                v(-1., 1., -2.),
                v(0., 0., 1.),
            ] {
                for target in [
                    v(1., 1., 0.),
                    v(1., 0.5, 0.),
                    v(0.5, 1., 0.),
                    v(1., 1.5, 0.),
                    v(1.5, 1., 0.),
                ] {
                    let r = Ray::new(target - d * 2.0, d);
                    let n = polys.iter().filter(|p| p.hits(&r, 0.0, 10.0)).count();
                    assert_eq!(n, 1, "{rule:?} {target:?} {d:?}");
                }
            }
        }
    }

    #[test]
    fn vertical_polygons_use_another_projection() {
        // In the plane y = 0, counter-clockwise seen from -y: normal -y.
        let sq: [Vec3<f64>; 4] = [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)];
        for rule in RULES {
            let poly = Polygon::new(&sq, rule);
            assert_eq!(poly.validate(), Ok(()));
            let r = Ray::new(v(0.5, -3., 0.5), v(0., 1., 0.));
            let h = poly.intersect(&r, 0.0, f64::INFINITY).unwrap();
            assert_eq!((h.t, h.normal), (3.0, v(0., -1., 0.)));
            assert!(!poly.hits(&Ray::new(v(1.5, -3., 0.5), v(0., 1., 0.)), 0.0, 9.0));
            assert_eq!(poly.winding_number(v(0.5, 0., 0.5)), 1);
        }
    }

    /// The issue's bow-tie in the plane y = 0: corners `(x, z)` = (-1, -1), (1, 1), (1, -1),
    /// (-1, 1); two triangular lobes, right (`x > |z|`) and left (`x < -|z|`), area 2.
    fn bowtie<R: Real>(nudge: f64) -> [Vec3<R>; 4] {
        [
            v(-1., 0., -1.),
            v(1., 0., 1.),
            v(1., 0., -1.),
            v(-1., 0., 1. + nudge),
        ]
    }

    fn bowtie_hits<R: Real>() {
        let vs = bowtie::<R>(0.0);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let poly = Polygon::new(&vs, rule);
            assert_eq!(poly.newell_normal(), Vec3::ZERO, "the lobes cancel");
            assert_eq!(poly.validate(), Ok(()), "{rule:?} in {}", R::NAME);
            let n = poly.normal();
            assert!(n.x == R::ZERO && n.z == R::ZERO && n.y != R::ZERO, "{n:?}");
            // Rays along +y from y = -3: inside the lobes they hit at t = 3 with normal
            // +-y; above and below the crossing they miss.
            for (x, z, inside) in [
                (0.5, 0.0, true),
                (-0.5, 0.0, true),
                (0.9, 0.8, true),
                (-0.9, -0.8, true),
                (0.0, 0.5, false),
                (0.0, -0.5, false),
                (0.5, 0.7, false),
                (1.5, 0.0, false),
            ] {
                let ray = Ray::new(v(x, -3., z), v(0., 1., 0.));
                let hit = poly.intersect(&ray, R::ZERO, inf());
                assert_eq!(hit.is_some(), inside, "{rule:?} ({x}, {z})");
                assert_eq!(poly.hits(&ray, R::ZERO, inf()), inside);
                if let Some(hit) = hit {
                    assert_eq!(hit.t, R::from_f64(3.0));
                    assert_eq!(hit.normal.y.abs(), R::ONE);
                }
            }
        }
    }

    #[test]
    fn the_bowtie_whose_lobes_cancel_is_found_and_hit() {
        bowtie_hits::<f64>();
        bowtie_hits::<f32>();
        bowtie_hits::<crate::Q16_16>();
        bowtie_hits::<crate::Q32_32>();
    }

    #[test]
    fn the_bowtie_is_hit_where_a_nudged_one_is() {
        // One vertex moved by 1e-9 in the plane: Newell's sum no longer cancels (a tiny
        // normal along +-y), and every ray of a grid hits the two alike.
        let (exact, nudged) = (bowtie::<f64>(0.0), bowtie::<f64>(1e-9));
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let (a, b) = (Polygon::new(&exact, rule), Polygon::new(&nudged, rule));
            assert_ne!(b.newell_normal(), Vec3::ZERO);
            assert_eq!(b.validate(), Ok(()));
            for i in 0..41 {
                for k in 0..41 {
                    let (x, z) = (
                        -1.2 + 0.06 * f64::from(i) + 1e-3,
                        -1.2 + 0.06 * f64::from(k),
                    );
                    let ray = Ray::new(v(x, -3., z), v(0.01, 1., -0.02));
                    let (ha, hb) = (a.intersect(&ray, 0.0, 9.0), b.intersect(&ray, 0.0, 9.0));
                    assert_eq!(ha.is_some(), hb.is_some(), "{rule:?} ({x}, {z})");
                    if let (Some(ha), Some(hb)) = (ha, hb) {
                        assert!((ha.t - hb.t).abs() < 1e-8, "{} {}", ha.t, hb.t);
                        assert!((ha.normal.dot(hb.normal).abs() - 1.0).abs() < 1e-12);
                    }
                }
            }
        }
    }

    #[test]
    fn a_tilted_bowtie_is_found_or_told_apart_from_a_bent_polygon() {
        // The bow-tie turned out of the axis planes: its lobes cancel to exactly zero or to
        // rounding noise; either it is accepted on the spanning plane, or refused saying
        // why (never "not planar").
        let (c, s) = (0.8, 0.6);
        let turn = |p: Vec3<f64>| -> Vec3<f64> { v(c * p.x - s * p.y, s * p.x + c * p.y, p.z) };
        let tilt = |p: Vec3<f64>| -> Vec3<f64> { v(p.x, c * p.y - s * p.z, s * p.y + c * p.z) };
        let shift: Vec3<f64> = v(0.3, 0.7, 0.1);
        let vs = bowtie::<f64>(0.0).map(|p| turn(tilt(p)) + shift);
        match Polygon::new(&vs, FillRule::NonZero).validate() {
            Ok(()) => assert_eq!(
                Polygon::new(&vs, FillRule::NonZero).newell_normal(),
                Vec3::ZERO
            ),
            Err(e) => assert!(e.contains("cancel to rounding noise"), "{e}"),
        }
        // A truly bent one is still called bent.
        let mut bent = vs;
        bent[3] = bent[3] + Vec3::new(0.0, 0.0, 0.1);
        let e = Polygon::new(&bent, FillRule::NonZero)
            .validate()
            .unwrap_err();
        assert!(e.contains("not planar"), "{e}");
    }

    #[test]
    fn polygons_whose_sum_does_not_cancel_keep_newells_normal() {
        for vs in [
            &square::<f64>()[..],
            &l_shape()[..],
            &pentagon()[..],
            &pentagram()[..],
        ] {
            let poly = Polygon::new(vs, FillRule::NonZero);
            assert_eq!(poly.normal(), poly.newell_normal());
        }
    }

    #[test]
    fn validate_names_the_problem() {
        let err = |vs: &[Vec3<f64>], rule| Polygon::new(vs, rule).validate().unwrap_err();
        assert!(err(&[v(0., 0., 0.), v(1., 0., 0.)], FillRule::EvenOdd).contains("at least 3"));
        assert!(err(&[], FillRule::NonZero).contains("at least 3"));
        let nan = [v(0., 0., 0.), v(1., f64::NAN, 0.), v(0., 1., 0.)];
        assert!(err(&nan, FillRule::Convex).contains("not finite"));
        let line = [v(0., 0., 0.), v(1., 1., 0.), v(3., 3., 0.)];
        assert!(err(&line, FillRule::NonZero).contains("degenerate"));
        let repeated = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 0., 0.)];
        assert!(err(&repeated, FillRule::EvenOdd).contains("zero-length edge"));
        // A figure eight: its two lobes cancel in Newell's sum, but it encloses an area.
        let bowtie = [v(0., 0., 0.), v(1., 1., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        assert_eq!(Polygon::new(&bowtie, FillRule::NonZero).validate(), Ok(()));
        assert!(err(&bowtie, FillRule::Convex).contains("not convex"));
        // An outline that runs back over itself cancels too, and encloses nothing.
        let back = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(1., 0., 0.)];
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            assert!(err(&back, rule).contains("encloses no area"), "{rule:?}");
        }
        assert!(err(&line, FillRule::EvenOdd).contains("on one line"));
        let bent = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.01)];
        assert!(err(&bent, FillRule::NonZero).contains("not planar"));
        // Within the tolerance: 1e-5 of a unit square is accepted.
        let nearly: [Vec3<f64>; 4] = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 1e-5)];
        assert_eq!(Polygon::new(&nearly, FillRule::Convex).validate(), Ok(()));
        let s = square::<f64>();
        let twice = [s[0], s[1], s[2], s[3], s[0], s[1], s[2], s[3]];
        assert!(err(&twice, FillRule::Convex).contains("more than once"));
        assert_eq!(Polygon::new(&twice, FillRule::EvenOdd).validate(), Ok(()));
        let huge = [v(0., 0., 0.), v(1e200, 0., 0.), v(0., 1e200, 0.)];
        assert!(err(&huge, FillRule::Convex).contains("overflows"));
        // A straight vertex (on an edge's line) is still convex.
        let straight: [Vec3<f64>; 4] =
            [v(0., 0., 0.), v(0.5, 0., 0.), v(1., 0., 0.), v(1., 1., 0.)];
        let poly = Polygon::new(&straight, FillRule::Convex);
        assert_eq!(poly.validate(), Ok(()));
        assert!(poly.contains(v(0.5, 0., 0.)) && poly.contains(v(0.75, 0.5, 0.)));
        // Convex in f32, and far from the origin.
        let far: [Vec3<f32>; 4] = [
            v(1000.1, 2000.3, 5.0),
            v(1001.1, 2000.3, 5.1),
            v(1001.1, 2001.3, 5.1),
            v(1000.1, 2001.3, 5.0),
        ];
        assert_eq!(Polygon::new(&far, FillRule::Convex).validate(), Ok(()));
    }
}
