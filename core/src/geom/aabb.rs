//! Axis-aligned bounding boxes: what every bounded shape answers to `bounds()`, and what
//! bounding volumes and acceleration structures are built from.

use super::transform::Affine;
use crate::{Real, Vec3};

/// The box `min <= X <= max`, component by component.
///
/// ```
/// use cardray::Vec3;
/// use cardray::geom::Aabb;
/// let a = Aabb::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 2.0, 3.0));
/// let b = Aabb::point(Vec3::new(-1.0, 5.0, 1.0));
/// assert_eq!(a.union(&b), Aabb::new(Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 5.0, 3.0)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<R> {
    /// The lowest corner.
    pub min: Vec3<R>,
    /// The highest corner.
    pub max: Vec3<R>,
}

impl<R: Copy> Aabb<R> {
    /// The box from `min` to `max` (the caller keeps `min <= max`).
    pub const fn new(min: Vec3<R>, max: Vec3<R>) -> Self {
        Self { min, max }
    }

    /// The box holding one point.
    pub const fn point(p: Vec3<R>) -> Self {
        Self { min: p, max: p }
    }
}

impl<R: Real> Aabb<R> {
    /// The smallest box holding every point of `points` (`None` for none).
    pub fn from_points(points: &[Vec3<R>]) -> Option<Self> {
        let (&first, rest) = points.split_first()?;
        Some(
            rest.iter()
                .fold(Self::point(first), |b, &p| b.union(&Self::point(p))),
        )
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Self) -> Self {
        let lo = |a: R, b: R| if b < a { b } else { a };
        let hi = |a: R, b: R| if b > a { b } else { a };
        Self::new(
            Vec3::new(
                lo(self.min.x, other.min.x),
                lo(self.min.y, other.min.y),
                lo(self.min.z, other.min.z),
            ),
            Vec3::new(
                hi(self.max.x, other.max.x),
                hi(self.max.y, other.max.y),
                hi(self.max.z, other.max.z),
            ),
        )
    }

    /// The eight corners, `min` first and `max` last.
    pub fn corners(&self) -> [Vec3<R>; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }

    /// A box holding the image of this one under `to_world` (the box of its eight
    /// transformed corners: the image of a box under an affine map is the hull of theirs).
    pub fn transformed(&self, to_world: &Affine<R>) -> Self {
        let [first, rest @ ..] = self.corners().map(|c| to_world.apply_point(c));
        rest.iter()
            .fold(Self::point(first), |b, &p| b.union(&Self::point(p)))
    }

    /// Whether `p` lies in the box (faces included).
    pub fn contains(&self, p: Vec3<R>) -> bool {
        (0..3).all(|i| self.min.axis(i) <= p.axis(i) && p.axis(i) <= self.max.axis(i))
    }

    /// The same box in `f64` (each corner converted by [`Real::to_f64`]).
    pub fn to_f64(&self) -> Aabb<f64> {
        Aabb::new(self.min.to_f64(), self.max.to_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_union_and_containment() {
        let pts = [Vec3::new(1.0_f32, -2.0, 3.0), Vec3::new(-1.0, 4.0, 0.5)];
        let b = Aabb::from_points(&pts).unwrap();
        assert_eq!(b.min, Vec3::new(-1.0, -2.0, 0.5));
        assert_eq!(b.max, Vec3::new(1.0, 4.0, 3.0));
        assert!(pts.iter().all(|&p| b.contains(p)));
        assert!(!b.contains(Vec3::new(0.0, 0.0, 3.5)));
        assert_eq!(Aabb::<f32>::from_points(&[]), None);
    }
}
