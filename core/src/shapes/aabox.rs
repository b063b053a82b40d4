//! The axis-aligned box `min <= X <= max`, by the slab method.

use super::SurfaceHit;
use super::quadratic::finite_hit;
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// An axis-aligned box: the intersection of three slabs `min.i <= X.i <= max.i`.
///
/// ```
/// use cardray::shapes::AaBox;
/// use cardray::{Ray, Vec3};
/// let cube = AaBox::new(Vec3::new(-1.0_f64, -1.0, -1.0), Vec3::new(1.0, 1.0, 1.0));
/// let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
/// let hit = cube.intersect(&ray, 0.0, 100.0).unwrap();
/// assert_eq!((hit.t, hit.normal), (4.0, Vec3::new(0.0, 0.0, 1.0)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AaBox<R> {
    /// The corner with the smallest coordinates.
    pub min: Vec3<R>,
    /// The corner with the largest coordinates.
    pub max: Vec3<R>,
}

/// A face: its axis (0, 1, 2) and whether it is the `max` (`+`) or `min` (`-`) side.
#[derive(Clone, Copy, Debug)]
struct Face {
    axis: usize,
    positive: bool,
}

impl Face {
    fn normal<R: Real>(self) -> Vec3<R> {
        let s = if self.positive { R::ONE } else { -R::ONE };
        match self.axis {
            0 => Vec3::new(s, R::ZERO, R::ZERO),
            1 => Vec3::new(R::ZERO, s, R::ZERO),
            _ => Vec3::new(R::ZERO, R::ZERO, s),
        }
    }
}

impl<R: Copy> AaBox<R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "box";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A box from its two corners.
    pub const fn new(min: Vec3<R>, max: Vec3<R>) -> Self {
        Self { min, max }
    }
}

impl<R: Real> AaBox<R> {
    /// The nearest hit with `t_min < t < t_max`.
    ///
    /// The slab method (Kay and Kajiya 1986; Williams, Barrus, Morley and Shirley, "An
    /// Efficient and Robust Ray-Box Intersection Algorithm", 2005): per axis the ray is
    /// inside the slab for `t` between `(min - E)/D` and `(max - E)/D`; the box is entered at
    /// the latest entry and left at the earliest exit. Two deliberate differences from the
    /// paper's IEEE trick (dividing by `D = 0` to get `±inf`):
    ///
    /// - An axis with `D.i == 0` is an explicit branch: the ray is inside that slab for all
    ///   `t` if `min.i <= E.i <= max.i` (a ray lying in a face plane counts as inside), and
    ///   misses otherwise. This avoids `0 * inf = NaN` when `E.i` is on the face plane.
    /// - `(min - E) / D` is a division, not a multiplication by `1/D`: one rounding.
    ///
    /// The hit is the entry face if the entry is in the interval, else the exit face (the
    /// origin is inside, or the entry is at or before `t_min`). The normal is the face's
    /// axis with its sign, exactly. A ray touching only an edge or corner (entry equals
    /// exit) counts; where two faces are entered at the same `t`, the lower axis wins. A
    /// ray with a zero or non-finite direction, an inverted or NaN box, or NaN anywhere
    /// gives `None`.
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        if !(ray.origin.is_finite() && ray.dir.is_finite()) {
            return None;
        }
        let mut enter: Option<(R, Face)> = None;
        let mut exit: Option<(R, Face)> = None;
        for axis in 0..3 {
            let (o, d) = (ray.origin.axis(axis), ray.dir.axis(axis));
            let (lo, hi) = (self.min.axis(axis), self.max.axis(axis));
            if d == R::ZERO {
                // Also rejects NaN bounds.
                if !(lo <= o && o <= hi) {
                    return None;
                }
                continue;
            }
            let (t_lo, t_hi) = ((lo - o) / d, (hi - o) / d);
            let positive_dir = d > R::ZERO;
            let (near, far) = if positive_dir {
                (t_lo, t_hi)
            } else {
                (t_hi, t_lo)
            };
            // False for NaN (from a NaN bound) or an inverted box: no slab.
            let slab_exists = near <= far;
            if !slab_exists {
                return None;
            }
            // Going +, the ray enters through the min face and leaves through the max one.
            let near_face = Face {
                axis,
                positive: !positive_dir,
            };
            let far_face = Face {
                axis,
                positive: positive_dir,
            };
            if enter.is_none_or(|(t, _)| near > t) {
                enter = Some((near, near_face));
            }
            if exit.is_none_or(|(t, _)| far < t) {
                exit = Some((far, far_face));
            }
        }
        // `None` here means a zero direction: no slab constrains the ray, nothing is hit.
        let (t_enter, enter_face) = enter?;
        let (t_exit, exit_face) = exit?;
        let slabs_overlap = t_enter <= t_exit;
        if !slabs_overlap {
            return None;
        }
        let (t, face) = if t_min < t_enter && t_enter < t_max {
            (t_enter, enter_face)
        } else if t_min < t_exit && t_exit < t_max {
            (t_exit, exit_face)
        } else {
            return None;
        };
        finite_hit(t, face.normal())
    }
    /// The box itself.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        Some(Aabb::new(self.min, self.max))
    }

    /// Whether the ray hits the shape with `t_min < t < t_max` (shadow rays).
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Checks that both corners are finite and `min <= max` in every component (a flat box
    /// is allowed).
    pub fn validate(&self) -> Result<(), &'static str> {
        if !(self.min.is_finite() && self.max.is_finite()) {
            return Err("box corners must be finite");
        }
        let (a, b) = (self.min, self.max);
        if !(a.x <= b.x && a.y <= b.y && a.z <= b.z) {
            return Err("box needs min <= max in every component");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::test_support::{big, ray, v};

    /// [-1, 1] x [-2, 2] x [-3, 3].
    fn bx<R: Real>() -> AaBox<R> {
        AaBox::new(v(-1.0, -2.0, -3.0), v(1.0, 2.0, 3.0))
    }

    fn cases<R: Real>(tol: f64) {
        let b = bx::<R>();
        let r = R::from_f64;
        let hit = |o, d| {
            b.intersect(&ray(o, d), R::ZERO, big())
                .map(|h| (h.t, h.normal))
        };
        // Each face from outside, head-on (exact t and normal).
        assert_eq!(
            hit((0., 0., 5.), (0., 0., -1.)),
            Some((r(2.0), v(0., 0., 1.)))
        );
        assert_eq!(
            hit((0., 0., -5.), (0., 0., 1.)),
            Some((r(2.0), v(0., 0., -1.)))
        );
        assert_eq!(
            hit((4., 0., 0.), (-1., 0., 0.)),
            Some((r(3.0), v(1., 0., 0.)))
        );
        assert_eq!(
            hit((-4., 0., 0.), (2., 0., 0.)),
            Some((r(1.5), v(-1., 0., 0.)))
        );
        assert_eq!(
            hit((0., 6., 0.), (0., -1., 0.)),
            Some((r(4.0), v(0., 1., 0.)))
        );
        assert_eq!(
            hit((0., -6., 0.), (0., 1., 0.)),
            Some((r(4.0), v(0., -1., 0.)))
        );
        // Inside: the exit face.
        assert_eq!(
            hit((0., 0., 0.), (1., 0., 0.)),
            Some((r(1.0), v(1., 0., 0.)))
        );
        assert_eq!(
            hit((0., 0., 0.), (0., 0., -1.)),
            Some((r(3.0), v(0., 0., -1.)))
        );
        // Behind the origin, and a miss beside the box (D.y = 0, outside the y slab).
        assert_eq!(hit((0., 0., 5.), (0., 0., 1.)), None);
        assert_eq!(hit((0., 5., 5.), (0., 0., -1.)), None);
        // Oblique miss: passes the corner region.
        assert_eq!(hit((3., 0., 5.), (0., 0.1, -1.)), None);
        // In a face plane (E.x = max.x, D.x = 0): inside the slab, hits the top. The IEEE
        // trick would compute (max.x - E.x) * (1 / 0) = 0 * inf = NaN here.
        assert_eq!(
            hit((1., 0., 5.), (0., 0., -1.)),
            Some((r(2.0), v(0., 0., 1.)))
        );
        assert_eq!(
            hit((-1., -2., 5.), (0., 0., -1.)),
            Some((r(2.0), v(0., 0., 1.)))
        );
        // Touching only the edge x = 1, z = 3 (entry == exit): counts, entered via z.
        assert_eq!(
            hit((0., 0., 4.), (1., 0., -1.)),
            Some((r(1.0), v(0., 0., 1.)))
        );
        // Through the corner (1, 2, 3) into the box: entry ties, the lowest axis wins.
        assert_eq!(
            hit((2., 3., 4.), (-1., -1., -1.)),
            Some((r(1.0), v(1., 0., 0.)))
        );
        // The open interval: t_max = entry excludes it, t_min = entry gives the exit.
        let e = ray::<R>((0., 0., 5.), (0., 0., -1.));
        assert_eq!(b.intersect(&e, R::ZERO, r(2.0)), None);
        let h = b.intersect(&e, r(2.0), big()).unwrap();
        assert_eq!((h.t, h.normal), (r(8.0), v(0., 0., -1.)));
        assert_eq!(b.intersect(&e, r(8.0), big()), None);
        // Non-unit direction: same point for D and 3 D.
        let (o, d) = (v::<R>(5.0, 0.3, -0.7), v::<R>(-1.0, 0.1, 0.2));
        let h1 = b.intersect(&Ray::new(o, d), R::ZERO, big()).unwrap();
        let h3 = b
            .intersect(&Ray::new(o, d * r(3.0)), R::ZERO, big())
            .unwrap();
        assert_eq!(h1.normal, v(1., 0., 0.));
        assert_eq!(h1.normal, h3.normal);
        let (p1, p3) = (Ray::new(o, d).at(h1.t), Ray::new(o, d * r(3.0)).at(h3.t));
        assert!((p1 - p3).length().to_f64() <= tol && (p1.x.to_f64() - 1.0).abs() <= tol);
    }

    fn degenerate_cases<R: Real>() {
        let b = bx::<R>();
        let nan = f64::NAN;
        let none = |o, d| b.intersect(&ray(o, d), R::ZERO, big());
        assert_eq!(none((0., 0., 0.), (0., 0., 0.)), None);
        assert_eq!(none((nan, 0., 5.), (0., 0., -1.)), None);
        assert_eq!(none((0., 0., 5.), (0., nan, -1.)), None);
        assert_eq!(none((0., 0., 5.), (0., 0., f64::INFINITY)), None);
        let e = ray::<R>((0., 0., 5.), (0., 0., -1.));
        assert_eq!(b.intersect(&e, R::from_f64(nan), big()), None);
        assert_eq!(b.intersect(&e, R::ZERO, R::from_f64(nan)), None);
        // Inverted or NaN boxes (which `validate` rejects) give None, not garbage.
        let inverted = AaBox::new(v::<R>(1.0, -2.0, -3.0), v(-1.0, 2.0, 3.0));
        assert_eq!(
            inverted.intersect(&ray((4., 0., 0.), (-1., 0., 0.)), R::ZERO, big()),
            None
        );
        let nan_box = AaBox::new(v::<R>(-1.0, nan, -3.0), v(1.0, 2.0, 3.0));
        assert_eq!(nan_box.intersect(&e, R::ZERO, big()), None);
        assert_eq!(
            nan_box.intersect(&ray((0., 0., 5.), (0., 0.5, -1.)), R::ZERO, big()),
            None
        );
        // A flat box (min.z == max.z) is hit from either side.
        let flat = AaBox::new(v::<R>(-1.0, -1.0, 0.0), v(1.0, 1.0, 0.0));
        let h = flat.intersect(&e, R::ZERO, big()).unwrap();
        assert_eq!((h.t, h.normal), (R::from_f64(5.0), v(0., 0., 1.)));
    }

    #[test]
    fn faces_inside_edges_and_intervals_f64() {
        cases::<f64>(1e-14);
    }

    #[test]
    fn faces_inside_edges_and_intervals_f32() {
        // A few ULPs of coordinates near 5.
        cases::<f32>(4e-6);
    }

    #[test]
    fn degenerate_rays_and_boxes_give_none() {
        degenerate_cases::<f64>();
        degenerate_cases::<f32>();
    }

    #[test]
    fn validate_rejects_bad_numbers() {
        assert_eq!(bx::<f64>().validate(), Ok(()));
        let p = Vec3::new(1.0_f64, 1.0, 1.0);
        assert_eq!(AaBox::new(p, p).validate(), Ok(()));
        assert!(AaBox::new(p, Vec3::new(1.0, 0.0, 1.0)).validate().is_err());
        assert!(
            AaBox::new(p, Vec3::new(f64::INFINITY, 2.0, 2.0))
                .validate()
                .is_err()
        );
        assert!(
            AaBox::new(Vec3::new(f64::NAN, 0.0, 0.0), p)
                .validate()
                .is_err()
        );
    }
}
