//! Acceleration structures: the lecture's answers to "every ray tests every object".
//!
//! One interface, six choices ([`AccelKind`]): none (linear search), a bounding volume
//! hierarchy ([`Bvh`]), a uniform grid, a BSP tree, a kd-tree and a bounding interval
//! hierarchy. Each is a flat array of nodes and an array of primitive indices, borrowed, so
//! a structure can be built on the host, built by the core into buffers the caller provides
//! (no heap), or baked into `static`s for firmware. Traversal uses a fixed-size stack of
//! [`MAX_STACK`] entries; builders never make a tree deeper than that.
//!
//! # Exact, not approximately right
//!
//! A structure only decides which primitives a ray *may* meet; the primitives' own tests
//! decide the hit, and [`nearest`] keeps linear search's answer: the smallest `t`, and of
//! equal `t`s the lowest index (linear search tests in index order and keeps a hit only if
//! it is strictly nearer). Two margins make the culling conservative:
//!
//! - every primitive's box is grown by [`padded`] (a few thousand units of rounding at the
//!   scene's scale plus `4 sqrt(ulp)` of the box's own size), which covers how far a
//!   shape's computed hit can lie outside its exact surface (the square root near grazing
//!   incidence is the largest term);
//! - every ray-box interval is widened by [`RayBox`] by 16 units of rounding of `t`.
//!
//! A node is skipped only if the ray's widened interval misses its padded box, or enters
//! it *after* (strictly) the nearest hit so far: an equal `t` may still hold a lower index.
//! Unbounded primitives (planes, infinite cylinders and cones) have no box; they sit in a
//! short list every ray tests ([`Accel::unbounded`]).

#[cfg(feature = "accel-bih")]
mod bih;
mod bounding;
#[cfg(feature = "accel-bsp")]
mod bsp;
#[cfg(feature = "accel-bvh")]
mod bvh;
#[cfg(feature = "accel-grid")]
mod grid;
#[cfg(feature = "accel-kd")]
mod kd;
mod ray_box;

#[cfg(feature = "accel-bih")]
pub use bih::{Bih, BihNode};
#[cfg(all(feature = "accel-bih", target_has_atomic = "32"))]
pub use bih::{LazyBih, LazyBihNode, LazyBihStats};
pub use bounding::{BoundingKind, BoundingVolume};
#[cfg(feature = "accel-bsp")]
pub use bsp::{Bsp, BspNode, PlaneHint};
#[cfg(feature = "accel-bvh")]
pub use bvh::{Bvh, BvhNode};
#[cfg(feature = "accel-grid")]
pub use grid::{Grid, GridPlan};
#[cfg(feature = "accel-kd")]
pub use kd::{KdCapacity, KdNode, KdTree};
pub use ray_box::{RayBox, padded};

use core::marker::PhantomData;
use core::ops::ControlFlow;

use crate::geom::Aabb;
use crate::{Ray, Real};

/// The deepest any structure's tree goes, and so the entries of every traversal stack.
pub const MAX_STACK: usize = 64;

/// Which structure, as `--accel` and `[render] accel` spell it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AccelKind {
    /// Linear search: every ray tests every primitive.
    None,
    /// A bounding volume hierarchy (binned SAH).
    Bvh,
    /// A uniform grid (3D-DDA).
    Grid,
    /// A binary space partition with arbitrary planes.
    Bsp,
    /// A kd-tree (SAH).
    Kd,
    /// A bounding interval hierarchy (Wächter and Keller 2006).
    Bih,
}

impl AccelKind {
    /// Every kind, `None` first.
    pub const ALL: [Self; 6] = [
        Self::None,
        Self::Bvh,
        Self::Grid,
        Self::Bsp,
        Self::Kd,
        Self::Bih,
    ];

    /// The name scene files and the command line use.
    pub const fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Bvh => "bvh",
            Self::Grid => "grid",
            Self::Bsp => "bsp",
            Self::Kd => "kd",
            Self::Bih => "bih",
        }
    }

    /// The kind a name spells (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// A built structure over some primitives, borrowing its arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Structure<'a, R> {
    /// No structure: linear search.
    None,
    /// A bounding volume hierarchy.
    #[cfg(feature = "accel-bvh")]
    Bvh(Bvh<'a, R>),
    /// A binary space partition with arbitrary planes.
    #[cfg(feature = "accel-bsp")]
    Bsp(Bsp<'a, R>),
    /// A bounding interval hierarchy, built eagerly.
    #[cfg(feature = "accel-bih")]
    Bih(Bih<'a, R>),
    /// A bounding interval hierarchy built as rays reach its nodes, shared by threads.
    #[cfg(all(feature = "accel-bih", target_has_atomic = "32"))]
    LazyBih(&'a LazyBih<'a, R>),
    /// A uniform grid.
    #[cfg(feature = "accel-grid")]
    Grid(Grid<'a, R>),
    /// A kd-tree.
    #[cfg(feature = "accel-kd")]
    Kd(KdTree<'a, R>),
    /// Keeps the type parameters when no structure is compiled in; never constructed.
    #[doc(hidden)]
    _Unused(PhantomData<&'a R>, core::convert::Infallible),
}

/// What a structure's traversal asks of the caller for each candidate primitive: test it,
/// then say how far the ray still matters (`Continue(t)`, never more than before) or that
/// the query is answered (`Break`).
pub type Visit<R> = ControlFlow<(), R>;

impl<R: Real> Structure<'_, R> {
    /// The kind of structure.
    pub const fn kind(&self) -> AccelKind {
        match self {
            Self::None => AccelKind::None,
            #[cfg(feature = "accel-bvh")]
            Self::Bvh(_) => AccelKind::Bvh,
            #[cfg(feature = "accel-bsp")]
            Self::Bsp(_) => AccelKind::Bsp,
            #[cfg(feature = "accel-bih")]
            Self::Bih(_) => AccelKind::Bih,
            #[cfg(all(feature = "accel-bih", target_has_atomic = "32"))]
            Self::LazyBih(_) => AccelKind::Bih,
            #[cfg(feature = "accel-grid")]
            Self::Grid(_) => AccelKind::Grid,
            #[cfg(feature = "accel-kd")]
            Self::Kd(_) => AccelKind::Kd,
            Self::_Unused(_, never) => match *never {},
        }
    }

    /// Calls `visit` with every primitive index the ray may meet with `t <= t_max` (some
    /// possibly more than once), culling by the distance each call returns. For
    /// [`Structure::None`] it calls nothing: the caller searches linearly.
    #[inline]
    #[cfg_attr(
        not(any(
            feature = "accel-bvh",
            feature = "accel-grid",
            feature = "accel-bsp",
            feature = "accel-kd",
            feature = "accel-bih"
        )),
        allow(unused_variables)
    )]
    pub fn traverse(
        &self,
        ray: &RayBox<R>,
        t_max: R,
        visit: impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        match self {
            Self::None => ControlFlow::Continue(()),
            #[cfg(feature = "accel-bvh")]
            Self::Bvh(s) => s.traverse(ray, t_max, visit),
            #[cfg(feature = "accel-bsp")]
            Self::Bsp(s) => s.traverse(ray, t_max, visit),
            #[cfg(feature = "accel-bih")]
            Self::Bih(s) => s.traverse(ray, t_max, visit),
            #[cfg(all(feature = "accel-bih", target_has_atomic = "32"))]
            Self::LazyBih(s) => s.traverse(ray, t_max, visit),
            #[cfg(feature = "accel-grid")]
            Self::Grid(s) => s.traverse(ray, t_max, visit),
            #[cfg(feature = "accel-kd")]
            Self::Kd(s) => s.traverse(ray, t_max, visit),
            Self::_Unused(_, never) => match *never {},
        }
    }

    /// Checks that every index is below `count` and the nodes form a tree a traversal
    /// finishes (children after their parent).
    #[cfg_attr(
        not(any(
            feature = "accel-bvh",
            feature = "accel-grid",
            feature = "accel-bsp",
            feature = "accel-kd",
            feature = "accel-bih"
        )),
        allow(unused_variables)
    )]
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        match self {
            Self::None => Ok(()),
            #[cfg(feature = "accel-bvh")]
            Self::Bvh(s) => s.validate(count),
            #[cfg(feature = "accel-bsp")]
            Self::Bsp(s) => s.validate(count),
            #[cfg(feature = "accel-bih")]
            Self::Bih(s) => s.validate(count),
            #[cfg(all(feature = "accel-bih", target_has_atomic = "32"))]
            Self::LazyBih(s) => s.validate(count),
            #[cfg(feature = "accel-grid")]
            Self::Grid(s) => s.validate(count),
            #[cfg(feature = "accel-kd")]
            Self::Kd(s) => s.validate(count),
            Self::_Unused(_, never) => match *never {},
        }
    }

    /// Bytes of nodes and indices.
    pub fn memory(&self) -> usize {
        match self {
            Self::None => 0,
            #[cfg(feature = "accel-bvh")]
            Self::Bvh(s) => s.memory(),
            #[cfg(feature = "accel-bsp")]
            Self::Bsp(s) => s.memory(),
            #[cfg(feature = "accel-bih")]
            Self::Bih(s) => s.memory(),
            #[cfg(all(feature = "accel-bih", target_has_atomic = "32"))]
            Self::LazyBih(s) => s.memory(),
            #[cfg(feature = "accel-grid")]
            Self::Grid(s) => s.memory(),
            #[cfg(feature = "accel-kd")]
            Self::Kd(s) => s.memory(),
            Self::_Unused(_, never) => match *never {},
        }
    }
}

/// A structure and the list of unbounded primitives every ray tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accel<'a, R> {
    /// The structure over the bounded primitives.
    pub structure: Structure<'a, R>,
    /// The primitives without a box, tested by every ray.
    pub unbounded: &'a [u32],
}

impl<'a, R> Accel<'a, R> {
    /// No structure: linear search over every primitive.
    pub const NONE: Self = Self {
        structure: Structure::None,
        unbounded: &[],
    };

    /// A structure and the unbounded primitives beside it.
    pub const fn new(structure: Structure<'a, R>, unbounded: &'a [u32]) -> Self {
        Self {
            structure,
            unbounded,
        }
    }
}

impl<R: Real> Accel<'_, R> {
    /// Checks the structure and the unbounded list against `count` primitives.
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        if self.unbounded.iter().any(|&i| i as usize >= count) {
            return Err("an unbounded primitive's index is out of range");
        }
        self.structure.validate(count)
    }
}

/// Writes the indices of the primitives without a box (`None`) into `out`, in order, and
/// returns them; `None` if `out` is too short.
pub fn unbounded_into<'o, R>(boxes: &[Option<Aabb<R>>], out: &'o mut [u32]) -> Option<&'o [u32]> {
    let mut n = 0;
    for (i, b) in boxes.iter().enumerate() {
        if b.is_none() {
            *out.get_mut(n)? = i as u32;
            n += 1;
        }
    }
    Some(&out[..n])
}

/// A box around every bounded box (`None` if there is none): the scene's extent, which
/// [`padded`] scales its margin by.
pub fn scene_bounds<R: Real>(boxes: &[Option<Aabb<R>>]) -> Option<Aabb<R>> {
    boxes
        .iter()
        .flatten()
        .fold(None, |acc: Option<Aabb<R>>, b| {
            Some(acc.map_or(*b, |a| a.union(b)))
        })
}

/// Checks that `len` nodes, each with a second child or none (`second_of`; the first child
/// is the next node), are one tree laid out depth first, at most [`MAX_STACK`] deep: a
/// traversal of such a tree visits each node at most once and never fills its stack. The
/// BSP tree and the BIH are laid out this way.
#[cfg(any(feature = "accel-bsp", feature = "accel-bih"))]
pub(crate) fn check_preorder(
    len: usize,
    second_of: impl Fn(usize) -> Option<usize>,
) -> Result<(), &'static str> {
    if len == 0 {
        return Ok(());
    }
    let mut stack = [(0usize, 1usize); MAX_STACK + 1];
    let mut sp = 1;
    let mut expected = 0;
    while sp > 0 {
        sp -= 1;
        let (k, depth) = stack[sp];
        if k != expected || k >= len {
            return Err("the nodes are not one tree in depth-first order");
        }
        expected += 1;
        if let Some(second) = second_of(k) {
            if depth >= MAX_STACK || sp + 2 > stack.len() {
                return Err("the tree is deeper than the traversal stack (MAX_STACK)");
            }
            stack[sp] = (second, depth + 1);
            stack[sp + 1] = (k + 1, depth + 1);
            sp += 2;
        }
    }
    if expected != len {
        return Err("some nodes are in no tree");
    }
    Ok(())
}

/// Why a structure could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuildError {
    /// A caller's buffer is shorter than the build needs.
    BufferTooSmall {
        /// Which buffer.
        what: &'static str,
        /// How many entries it needs.
        needed: usize,
    },
    /// More primitives than a `u32` index holds.
    TooManyPrimitives,
    /// This structure is not compiled in (its `accel-*` feature is off).
    Unsupported {
        /// The structure's name.
        kind: &'static str,
    },
}

impl core::error::Error for BuildError {}

impl core::fmt::Display for BuildError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::BufferTooSmall { what, needed } => {
                write!(
                    f,
                    "the {what} buffer is too small: the build needs {needed} entries"
                )
            }
            Self::TooManyPrimitives => f.write_str("more primitives than a u32 index holds"),
            Self::Unsupported { kind } => write!(f, "the {kind} structure is not built in"),
        }
    }
}

/// The nearest hit along `ray` with `t_min < t < far` among `count` primitives, as linear
/// search finds it: smallest `t`, the lowest index among equal `t`s.
///
/// `test(i, t_max)` intersects primitive `i` with `t_min < t < t_max` and returns the
/// hit's `t` and whatever else the caller keeps. With [`Structure::None`] this is linear
/// search itself (in index order, each test's `t_max` the nearest hit so far).
#[inline]
pub fn nearest<R: Real, H>(
    accel: &Accel<'_, R>,
    count: usize,
    ray: &Ray<R>,
    far: R,
    mut test: impl FnMut(usize, R) -> Option<(R, H)>,
) -> Option<(usize, R, H)> {
    if let Structure::None = accel.structure {
        let mut best = None;
        let mut t_max = far;
        for i in 0..count {
            if let Some((t, h)) = test(i, t_max) {
                t_max = t;
                best = Some((i, t, h));
            }
        }
        return best;
    }
    let mut best: Option<(usize, R, H)> = None;
    let mut best_t = far;
    let mut offer = |i: usize, best: &mut Option<(usize, R, H)>, best_t: &mut R| {
        let best_i = best.as_ref().map_or(usize::MAX, |b| b.0);
        if i == best_i {
            return; // a structure may list a primitive in several cells
        }
        // A lower index than the best wins a tie, so it is tested without the bound.
        let limit = if i < best_i { far } else { *best_t };
        if let Some((t, h)) = test(i, limit)
            && (t < *best_t || (t == *best_t && i < best_i))
        {
            *best_t = t;
            *best = Some((i, t, h));
        }
    };
    for &i in accel.unbounded {
        offer(i as usize, &mut best, &mut best_t);
    }
    let boxed = RayBox::new(ray);
    let _ = accel.structure.traverse(&boxed, best_t, |i| {
        offer(i as usize, &mut best, &mut best_t);
        ControlFlow::Continue(best_t)
    });
    best
}

/// Whether any of `count` primitives lies on `ray` with `t < t_max`: `test(i)` answers
/// for primitive `i`. The first blocker found ends the search.
#[inline]
pub fn any<R: Real>(
    accel: &Accel<'_, R>,
    count: usize,
    ray: &Ray<R>,
    t_max: R,
    mut test: impl FnMut(usize) -> bool,
) -> bool {
    if let Structure::None = accel.structure {
        return (0..count).any(test);
    }
    if accel.unbounded.iter().any(|&i| test(i as usize)) {
        return true;
    }
    let boxed = RayBox::new(ray);
    accel
        .structure
        .traverse(&boxed, t_max, |i| {
            if test(i as usize) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(t_max)
            }
        })
        .is_break()
}
