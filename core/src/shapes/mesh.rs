//! The triangle mesh ("does the ray hit the cow?"): shared vertices, borrowed arrays, and
//! an acceleration structure of its own over its triangles.

use core::fmt;

use super::SurfaceHit;
use super::triangle::Triangle;
use crate::accel::{self, Accel};
use crate::geom::Aabb;
use crate::{Ray, Real, Vec3};

/// Triangles sharing vertices: `triangles[k]` indexes three `positions` (counter-clockwise
/// seen from outside), and, if `normals` is not empty, the same three entries of `normals`
/// (one per position) shade it smoothly by barycentric interpolation.
///
/// Every triangle is tested exactly as a [`Triangle`] of the same vertices would be (the
/// same watertight test, so no ray passes between two triangles sharing an edge), and the
/// nearest hit is linear search's: the smallest `t`, the lowest triangle index among equal
/// ones, whatever [`Accel`] the mesh carries. All arrays are borrowed, so a mesh (with its
/// structure) can be a `static`:
///
/// ```
/// use cardray::accel::Accel;
/// use cardray::geom::Aabb;
/// use cardray::shapes::Mesh;
/// use cardray::{Ray, Vec3};
///
/// static POSITIONS: [Vec3<f32>; 4] = [
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(0.0, 1.0, 0.0),
/// ];
/// static TRIANGLES: [[u32; 3]; 2] = [[0, 1, 2], [0, 2, 3]];
/// static SQUARE: Mesh<'static, f32> = Mesh::from_parts(
///     &POSITIONS,
///     &[],
///     &TRIANGLES,
///     Accel::NONE,
///     Aabb::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0)),
/// );
/// assert_eq!(SQUARE.validate(), Ok(()));
/// // Through the shared diagonal: exactly one of the two triangles is hit.
/// let ray = Ray::new(Vec3::new(0.5, 0.5, 1.0), Vec3::new(0.0, 0.0, -1.0));
/// assert_eq!(SQUARE.intersect(&ray, 0.0, f32::INFINITY).map(|h| h.t), Some(1.0));
/// ```
#[derive(Clone, Copy, PartialEq)]
pub struct Mesh<'a, R> {
    /// The vertices.
    pub positions: &'a [Vec3<R>],
    /// One normal per vertex (any non-zero length), or none for flat shading.
    pub normals: &'a [Vec3<R>],
    /// Three vertex indices per triangle.
    pub triangles: &'a [[u32; 3]],
    /// The structure over the triangles ([`Accel::NONE`]: linear search).
    pub accel: Accel<'a, R>,
    /// The box of the positions.
    pub bounds: Aabb<R>,
}

impl<R> fmt::Debug for Mesh<'_, R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Mesh")
            .field("positions", &self.positions.len())
            .field("normals", &self.normals.len())
            .field("triangles", &self.triangles.len())
            .finish_non_exhaustive()
    }
}

impl<'a, R: Copy> Mesh<'a, R> {
    /// The shape's name as scene files spell it.
    pub const KIND: &'static str = "mesh";

    /// [`Self::KIND`], for a value.
    pub const fn kind(&self) -> &'static str {
        Self::KIND
    }

    /// A mesh from all its parts, `bounds` the box of `positions`; usable in `static`s.
    pub const fn from_parts(
        positions: &'a [Vec3<R>],
        normals: &'a [Vec3<R>],
        triangles: &'a [[u32; 3]],
        accel: Accel<'a, R>,
        bounds: Aabb<R>,
    ) -> Self {
        Self {
            positions,
            normals,
            triangles,
            accel,
            bounds,
        }
    }
}

impl<'a, R: Real> Mesh<'a, R> {
    /// A mesh searched linearly, its box computed.
    pub fn new(
        positions: &'a [Vec3<R>],
        normals: &'a [Vec3<R>],
        triangles: &'a [[u32; 3]],
    ) -> Self {
        let bounds = Aabb::from_points(positions).unwrap_or(Aabb::point(Vec3::ZERO));
        Self::from_parts(positions, normals, triangles, Accel::NONE, bounds)
    }

    /// The same mesh with a structure over its triangles (built from [`Self::triangle_boxes`]).
    pub const fn with_accel(self, accel: Accel<'a, R>) -> Self {
        Self { accel, ..self }
    }

    /// Triangle `k` as a [`Triangle`]; `None` for an index out of range.
    #[inline]
    pub fn triangle(&self, k: usize) -> Option<Triangle<R>> {
        let [a, b, c] = *self.triangles.get(k)?;
        let p = |i: u32| self.positions.get(i as usize).copied();
        let vertices = [p(a)?, p(b)?, p(c)?];
        let normals = if self.normals.is_empty() {
            None
        } else {
            let n = |i: u32| self.normals.get(i as usize).copied();
            Some([n(a)?, n(b)?, n(c)?])
        };
        Some(Triangle::new(vertices, normals))
    }

    /// Writes each triangle's box into `out` (as long as the triangles), for a builder.
    pub fn triangle_boxes(&self, out: &mut [Option<Aabb<R>>]) {
        for (k, slot) in out.iter_mut().enumerate() {
            *slot = self.triangle(k).and_then(|t| t.bounds());
        }
    }

    /// The nearest hit with `t_min < t < t_max`: the nearest triangle, the lowest index
    /// among equally near ones.
    #[inline]
    pub fn intersect(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<SurfaceHit<R>> {
        self.nearest(ray, t_min, t_max)
            .and_then(|(_, triangle, pierce)| triangle.surface(pierce))
    }

    /// The nearest triangle hit: its index, the triangle and where it was pierced.
    #[inline]
    fn nearest(
        &self,
        ray: &Ray<R>,
        t_min: R,
        t_max: R,
    ) -> Option<(usize, Triangle<R>, super::triangle::Pierce<R>)> {
        let found = accel::nearest(&self.accel, self.triangles.len(), ray, t_max, |k, limit| {
            let triangle = self.triangle(k)?;
            let hit = triangle.pierce(ray, t_min, limit)?;
            Some((hit.t, (triangle, hit)))
        })?;
        let (k, _, (triangle, hit)) = found;
        Some((k, triangle, hit))
    }

    /// The index of the nearest triangle the ray hits with `t_min < t < t_max`.
    pub fn nearest_triangle(&self, ray: &Ray<R>, t_min: R, t_max: R) -> Option<usize> {
        self.nearest(ray, t_min, t_max).map(|(k, _, _)| k)
    }

    /// Whether the ray hits any triangle with `t_min < t < t_max`.
    #[inline]
    pub fn hits(&self, ray: &Ray<R>, t_min: R, t_max: R) -> bool {
        accel::any(&self.accel, self.triangles.len(), ray, t_max, |k| {
            self.triangle(k)
                .is_some_and(|t| t.pierce(ray, t_min, t_max).is_some())
        })
    }

    /// The box of the vertices.
    pub fn bounds(&self) -> Option<Aabb<R>> {
        Some(self.bounds)
    }

    /// Checks the numbers: at least one triangle, indices in range, every triangle
    /// non-degenerate with finite vertices, one normal per vertex (or none), the box
    /// holding every vertex, and the structure's indices.
    pub fn validate(&self) -> Result<(), &'static str> {
        if self.triangles.is_empty() {
            return Err("mesh has no triangles");
        }
        if !self.normals.is_empty() && self.normals.len() != self.positions.len() {
            return Err("mesh has normals, but not one per vertex");
        }
        if u32::try_from(self.positions.len()).is_err() {
            return Err("mesh has more vertices than a u32 index holds");
        }
        for k in 0..self.triangles.len() {
            let t = self
                .triangle(k)
                .ok_or("mesh triangle names a vertex that does not exist")?;
            t.validate()?;
        }
        if !self.positions.iter().all(|&p| self.bounds.contains(p)) {
            return Err("mesh bounds do not hold every vertex");
        }
        self.accel.validate(self.triangles.len())
    }
}
