//! The lecture's three bounding volumes ("choose fast hit testing over accuracy"): an
//! axis-aligned box, a sphere and a cylinder around an object, tested before it.
//!
//! A bounding volume only ever says "may hit" or "cannot hit": it is built with the margin
//! of [`padded`] (so every hit the object's own test can report lies inside it) and its
//! test widens its interval as [`RayBox::interval`] does, so a ray it rejects is one the
//! object would have missed too, and the picture keeps its bytes. Which volume saves most
//! depends on the shape: a box for boxy things, a sphere for round ones, a cylinder for
//! long ones (the lecture's example 14 counts the tests each saves on the bunny).

use super::ray_box::{RayBox, padded, slack};
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// Which volume, as scene files and the command line spell it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BoundingKind {
    /// An axis-aligned box.
    Box,
    /// A sphere.
    Sphere,
    /// A cylinder along the longest side of the object's box.
    Cylinder,
}

impl BoundingKind {
    /// Every kind.
    pub const ALL: [Self; 3] = [Self::Box, Self::Sphere, Self::Cylinder];

    /// The name (`box`, `sphere`, `cylinder`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Box => "box",
            Self::Sphere => "sphere",
            Self::Cylinder => "cylinder",
        }
    }

    /// The kind a name spells.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// A volume around an object, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoundingVolume<R> {
    /// An axis-aligned box.
    Box(Aabb<R>),
    /// A sphere.
    Sphere {
        /// Its centre.
        centre: Vec3<R>,
        /// Its radius.
        radius: R,
    },
    /// A closed cylinder whose axis is parallel to coordinate axis `axis` (0, 1, 2 for
    /// x, y, z) through `centre`, from `low` to `high` along that axis.
    Cylinder {
        /// The axis: 0, 1 or 2.
        axis: u8,
        /// A point of the axis (its coordinate along the axis is ignored).
        centre: Vec3<R>,
        /// Its radius.
        radius: R,
        /// The lower cap's coordinate along the axis.
        low: R,
        /// The upper cap's coordinate along the axis.
        high: R,
    },
}

impl<R: Real> BoundingVolume<R> {
    /// A volume of `kind` around the points (a mesh's vertices, a box's corners), with the
    /// margin [`padded`] gives a box of them in `scene`. `None` for no points.
    pub fn around(kind: BoundingKind, points: &[Vec3<R>], scene: &Aabb<R>) -> Option<Self> {
        let exact = Aabb::from_points(points)?;
        let b = padded(exact, scene);
        // The margin padding added, which the round volumes add to their radius too.
        let pad = exact.min.x - b.min.x;
        let half = R::from_f64(0.5);
        let centre = (exact.min + exact.max) * half;
        Some(match kind {
            BoundingKind::Box => Self::Box(b),
            BoundingKind::Sphere => {
                let far = points.iter().fold(R::ZERO, |m, &p| {
                    let d = (p - centre).length();
                    if d > m { d } else { m }
                });
                Self::Sphere {
                    centre,
                    radius: grown(far) + pad,
                }
            }
            BoundingKind::Cylinder => {
                let size = exact.max - exact.min;
                let axis = if size.x >= size.y && size.x >= size.z {
                    0
                } else if size.y >= size.z {
                    1
                } else {
                    2
                };
                let (i, j) = others(axis);
                let far = points.iter().fold(R::ZERO, |m, &p| {
                    let (di, dj) = (p.axis(i) - centre.axis(i), p.axis(j) - centre.axis(j));
                    let d = (di * di + dj * dj).sqrt();
                    if d > m { d } else { m }
                });
                Self::Cylinder {
                    axis: axis as u8,
                    centre,
                    radius: grown(far) + pad,
                    low: b.min.axis(axis),
                    high: b.max.axis(axis),
                }
            }
        })
    }

    /// A volume of `kind` around a box (its eight corners).
    pub fn around_box(kind: BoundingKind, b: &Aabb<R>, scene: &Aabb<R>) -> Self {
        match Self::around(kind, &b.corners(), scene) {
            Some(v) => v,
            None => Self::Box(*b), // unreachable: eight corners
        }
    }

    /// Whether the ray may meet the volume with `t_min <= t <= t_max` (never `false` where
    /// the object inside could be hit).
    #[inline]
    pub fn may_hit(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        let inside = |enter: R, exit: R| {
            let (enter, exit) = (enter - slack(enter), exit + slack(exit));
            !(enter > t_max) && !(exit < t_min) && !(enter > exit)
        };
        match *self {
            Self::Box(b) => RayBox::new(ray).interval(&b, t_min, t_max).is_some(),
            Self::Sphere { centre, radius } => {
                let f = ray.origin - centre;
                let d = ray.dir;
                let a = d.dot(d);
                if !(a > R::ZERO) {
                    return false;
                }
                let along = -(f.dot(d)) / a;
                let off = f + d * along;
                let p2 = off.dot(off);
                let r2 = radius * radius;
                if p2 > r2 + slack(r2) {
                    return false;
                }
                let h = (positive(r2 - p2) / a).sqrt();
                inside(along - h, along + h)
            }
            Self::Cylinder {
                axis,
                centre,
                radius,
                low,
                high,
            } => {
                let k = usize::from(axis.min(2));
                let (i, j) = others(k);
                // Along the axis: the slab between the caps.
                let (ok, dk) = (ray.origin.axis(k), ray.dir.axis(k));
                let inv = R::ONE / dk;
                let (lo, hi) = ((low - ok) * inv, (high - ok) * inv);
                let (mut enter, mut exit) = if inv < R::ZERO { (hi, lo) } else { (lo, hi) };
                // NaN (a ray in a cap's plane) leaves the slab unconstrained.
                if enter.partial_cmp(&enter).is_none() {
                    enter = R::from_f64(f64::NEG_INFINITY);
                }
                if exit.partial_cmp(&exit).is_none() {
                    exit = R::from_f64(f64::INFINITY);
                }
                // Across it: the disc, a 2D sphere test.
                let (fi, fj) = (
                    ray.origin.axis(i) - centre.axis(i),
                    ray.origin.axis(j) - centre.axis(j),
                );
                let (di, dj) = (ray.dir.axis(i), ray.dir.axis(j));
                let a = di * di + dj * dj;
                let r2 = radius * radius;
                if a > R::ZERO {
                    let along = -(fi * di + fj * dj) / a;
                    let (oi, oj) = (fi + di * along, fj + dj * along);
                    let p2 = oi * oi + oj * oj;
                    if p2 > r2 + slack(r2) {
                        return false;
                    }
                    let h = (positive(r2 - p2) / a).sqrt();
                    let (e, x) = (along - h, along + h);
                    if e > enter {
                        enter = e;
                    }
                    if x < exit {
                        exit = x;
                    }
                } else {
                    // Parallel to the axis: inside the disc or never.
                    let p2 = fi * fi + fj * fj;
                    if p2 > r2 + slack(r2) {
                        return false;
                    }
                }
                inside(enter, exit)
            }
        }
    }

    /// Checks the numbers: finite, radii not negative, caps in order.
    pub fn validate(&self) -> Result<(), &'static str> {
        let ok = match *self {
            Self::Box(b) => {
                b.min.is_finite() && b.max.is_finite() && b.contains(b.min) && b.contains(b.max)
            }
            Self::Sphere { centre, radius } => {
                centre.is_finite() && radius.is_finite() && !(radius < R::ZERO)
            }
            Self::Cylinder {
                axis,
                centre,
                radius,
                low,
                high,
            } => {
                axis < 3
                    && centre.is_finite()
                    && radius.is_finite()
                    && !(radius < R::ZERO)
                    && low.is_finite()
                    && high.is_finite()
                    && low <= high
            }
        };
        if ok {
            Ok(())
        } else {
            Err("a bounding volume has non-finite or inverted numbers")
        }
    }
}

/// The two axes other than `axis`.
fn others(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// A length grown by its rounding (16 units), so a volume measured in the format holds
/// the exact one.
fn grown<R: Real>(x: R) -> R {
    x + slack(x)
}

fn positive<R: Real>(x: R) -> R {
    if x > R::ZERO { x } else { R::ZERO }
}
