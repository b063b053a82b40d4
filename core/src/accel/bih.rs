//! The bounding interval hierarchy (Wächter and Keller, "Instant Ray Tracing: The Bounding
//! Interval Hierarchy", EGSR 2006): a kd-tree's cheap axis planes with a BVH's one
//! reference per primitive.
//!
//! # Structure
//!
//! Every interior node has one axis and *two* clip planes: the left child holds primitives
//! whose padded boxes end at or below `clip[0]` on that axis, the right child primitives
//! whose padded boxes start at or above `clip[1]`. The two slabs may overlap (`clip[0] >
//! clip[1]`) or leave an empty gap between them, which a ray then skips. Nodes are a flat
//! array in depth-first order (the left child is the next node, the right child's index is
//! stored); a leaf is a run of the index array. The index array is a permutation of the
//! bounded primitives, partitioned in place: memory is exactly `n` indices plus at most
//! `2n - 1` nodes of two clips and two `u32`s (24 bytes in `f64`, 16 in `f32`), so at most
//! `4 + 2 * 24 = 52` bytes a primitive in `f64`.
//!
//! # Build: the global heuristic
//!
//! As in the paper, a node is split in the middle of its *candidate cell*, not of its
//! primitives' box: the root's cell is the scene's padded box, and each child's cell is the
//! half of its parent's cell on its side (a regular, global subdivision). The axis is the
//! cell's longest; primitives go left when their box centre lies below the middle. If every
//! primitive falls on one side, no node is made: the cell is replaced by that half and
//! halved again (at most 24 halvings an axis; then the node is a leaf). Nodes of at most
//! `LEAF_SIZE` (4) primitives, and nodes at depth [`MAX_STACK`], are leaves. Both children are
//! never empty. Cells are stored as dyadic fractions of the root box (a level and an index
//! an axis), so the build is deterministic and the lazy builder can resume anywhere.
//!
//! # Traversal, and why it is exact
//!
//! A ray carries its interval `[t0, t1]` (the root box's interval from
//! [`RayBox::slabs`], widened by twice [`RayBox::interval`]'s slack). At a node, the left
//! child's interval is `[t0, t1]` cut where the ray crosses `clip[0]`, the cut moved
//! outward by twice the slack, and likewise the right child's at `clip[1]`; a ray moving
//! exactly along the axis plane (`dir` component 0) keeps its whole interval if its origin
//! is on the child's side (inclusive), else none. The child facing the ray's direction is
//! visited first, the other pushed with its interval; a popped entry is skipped only when
//! its interval starts strictly after the cull distance.
//!
//! Exactness: a primitive in the left child has a padded box whose maximum is at most
//! `clip[0]`, and the slab `t` of that maximum is computed as `(max - o) * inv`, exactly as
//! the cut is: rounding is monotone, so the primitive's own slab exit is never beyond the
//! computed cut, and the doubled slack absorbs the few units of rounding the widening itself
//! may add. So a primitive's widened interval lies inside every interval its ancestors are
//! given, and its leaf is reached unless that interval starts after the cull distance.
//!
//! # Lazy construction
//!
//! [`LazyBih`] (targets with 32-bit compare-and-swap, `target_has_atomic = "32"`) builds
//! nothing up front but the root: a node is split the first time a ray reaches it ("can be
//! built dynamically as each ray is fired"), by the same heuristic as [`Bih::build`]. It
//! is shared through `&self` by any number of threads:
//!
//! - each node has an atomic state, *unbuilt*, *building*, *built* or *leaf*. A ray that
//!   finds a node unbuilt claims it with a compare-and-swap and splits it; a ray that finds
//!   it being split by another thread (or a node that could not be split) tests the node's
//!   primitives as one leaf: exact, only slower.
//! - a split never permutes indices other threads may read. A node's index list is written
//!   once, into space taken from an append-only index pool, *before* the node is published
//!   (the parent's state is stored as *built* with `Release`; readers load it with
//!   `Acquire`), and never changes afterwards. Splitting a node of `m` primitives writes its
//!   two children's lists into `m` fresh entries. The pool costs more than the eager
//!   build's `n` indices (`n` for the root plus `m` for every split), and is why the lazy
//!   structure needs no `unsafe` and no locks: a reader only ever sees lists that are
//!   complete.
//! - nodes come from a fixed pool (the caller's buffer), two at a time, taken by an atomic
//!   counter. When the node pool or the index pool is full, the node stays a leaf for good:
//!   every ray still tests all of its primitives, so answers stay exact; only speed
//!   suffers. (A split takes its index entries before its two nodes; if the node pool is
//!   the one that is full, those entries stay unused.) With several threads, which nodes win the last pool entries depends on
//!   timing; the answers do not.
//! - clip planes are stored as the index of the primitive whose padded box gives them; the
//!   padded boxes are computed once, into a caller's buffer, when the structure is made.
//!
//! [`LazyBih::stats`] counts nodes, splits and refused splits, for charts comparing lazy
//! and eager builds.

use core::ops::ControlFlow;
#[cfg(target_has_atomic = "32")]
use core::sync::atomic::{AtomicU32, Ordering};

use super::ray_box::{RayBox, padded};
use super::{BuildError, MAX_STACK, Visit, check_preorder, scene_bounds};
use crate::geom::Aabb;
use crate::{Real, Vec3};

/// Primitives a node holds before the builders split it.
const LEAF_SIZE: usize = 4;
/// Halvings of the candidate cell an axis, at most.
const CELL_LEVELS: u32 = 24;
/// `info` of a leaf has these low bits.
const LEAF_TAG: u32 = 3;
/// The largest leaf `info` encodes.
const MAX_LEAF: usize = (u32::MAX >> 2) as usize;

/// One node. An interior node has `info` = its axis (0, 1 or 2), `clip` = the left child's
/// maximum and the right child's minimum on that axis, its left child next in the array
/// and its right child at `first`. A leaf has `info = count << 2 | 3` and lists `count`
/// primitives from `first` in the index array (`clip` unused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BihNode<R> {
    /// The left child's maximum and the right child's minimum along the axis.
    pub clip: [R; 2],
    /// The right child (interior) or the first index (leaf).
    pub first: u32,
    /// The axis (interior), or `count << 2 | 3` (leaf).
    pub info: u32,
}

impl<R> BihNode<R> {
    /// A node from its fields; usable in `static` items.
    pub const fn new(clip: [R; 2], first: u32, info: u32) -> Self {
        Self { clip, first, info }
    }

    /// The `info` of a leaf of `count` primitives.
    pub const fn leaf_info(count: u32) -> u32 {
        (count << 2) | LEAF_TAG
    }

    /// Whether the node is a leaf.
    pub const fn is_leaf(&self) -> bool {
        self.info & 3 == LEAF_TAG
    }
}

/// A built hierarchy: `nodes[0]` is the root (none when nothing is bounded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bih<'a, R> {
    /// The nodes, depth first.
    pub nodes: &'a [BihNode<R>],
    /// Primitive indices, each leaf a run of them.
    pub indices: &'a [u32],
    /// The union of the primitives' padded boxes: the root's extent.
    pub bounds: Aabb<R>,
}

impl<'a, R> Bih<'a, R> {
    /// A hierarchy from its arrays; usable in `static` items.
    pub const fn new(nodes: &'a [BihNode<R>], indices: &'a [u32], bounds: Aabb<R>) -> Self {
        Self {
            nodes,
            indices,
            bounds,
        }
    }
}

impl<'a, R: Real> Bih<'a, R> {
    /// Entries of the node and index buffers a build over `bounded` primitives needs at
    /// most: `2n - 1` nodes (every child holds a primitive) and exactly `n` indices.
    pub const fn capacity(bounded: usize) -> (usize, usize) {
        (if bounded == 0 { 1 } else { 2 * bounded - 1 }, bounded)
    }

    /// Builds over the primitives whose box is `Some` (the others are the caller's
    /// unbounded list), into `nodes` and `indices` (see [`Self::capacity`]).
    pub fn build(
        boxes: &[Option<Aabb<R>>],
        nodes: &'a mut [BihNode<R>],
        indices: &'a mut [u32],
    ) -> Result<Self, BuildError> {
        if u32::try_from(boxes.len()).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        let bounded = boxes.iter().filter(|b| b.is_some()).count();
        if bounded > MAX_LEAF {
            return Err(BuildError::TooManyPrimitives);
        }
        let (need_nodes, need_indices) = Self::capacity(bounded);
        if nodes.len() < need_nodes {
            return Err(BuildError::BufferTooSmall {
                what: "node",
                needed: need_nodes,
            });
        }
        if indices.len() < need_indices {
            return Err(BuildError::BufferTooSmall {
                what: "index",
                needed: need_indices,
            });
        }
        let indices = &mut indices[..bounded];
        let mut k = 0;
        for (i, b) in boxes.iter().enumerate() {
            if b.is_some() {
                indices[k] = i as u32;
                k += 1;
            }
        }
        let Some(scene) = scene_bounds(boxes) else {
            let nodes: &'a [BihNode<R>] = nodes;
            return Ok(Self::new(&nodes[..0], indices, Aabb::point(Vec3::ZERO)));
        };
        let boxed = |i: u32| padded(boxes[i as usize].unwrap_or(scene), &scene);
        let centre = |i: u32| centre_of(&boxes[i as usize].unwrap_or(scene).to_f64());
        let mut bounds = boxed(indices[0]);
        for &i in indices[1..].iter() {
            bounds = bounds.union(&boxed(i));
        }
        let root = bounds.to_f64();
        let mut used = 0usize;
        // Pending nodes: (parent whose right child this is, start, end, cells, depth).
        let mut stack = [(NONE, 0usize, 0usize, [0u32; 3], 0usize); MAX_STACK + 2];
        stack[0] = (NONE, 0, bounded, [0; 3], 1);
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let (parent, start, end, cells, depth) = stack[sp];
            let k = used;
            used += 1;
            if parent != NONE {
                nodes[parent as usize].first = k as u32;
            }
            let items = &mut indices[start..end];
            let n = items.len();
            let plan = if n > LEAF_SIZE && depth < MAX_STACK && sp + 2 <= stack.len() {
                plan(items.iter().copied(), n, &centre, &root, cells)
            } else {
                None
            };
            let Some(p) = plan else {
                nodes[k] = BihNode::new(
                    [R::ZERO; 2],
                    start as u32,
                    BihNode::<R>::leaf_info(n as u32),
                );
                continue;
            };
            // Partition in place (deterministic: the same input gives the same tree).
            let (mut a, mut b) = (0, n);
            while a < b {
                if centre(items[a]).axis(p.axis) < p.mid {
                    a += 1;
                } else {
                    b -= 1;
                    items.swap(a, b);
                }
            }
            let mut clip = [
                boxed(items[0]).max.axis(p.axis),
                boxed(items[a]).min.axis(p.axis),
            ];
            for &i in &items[1..a] {
                let c = boxed(i).max.axis(p.axis);
                if c > clip[0] {
                    clip[0] = c;
                }
            }
            for &i in &items[a + 1..] {
                let c = boxed(i).min.axis(p.axis);
                if c < clip[1] {
                    clip[1] = c;
                }
            }
            nodes[k] = BihNode::new(clip, 0, p.axis as u32);
            stack[sp] = (k as u32, start + a, end, p.cells[1], depth + 1);
            stack[sp + 1] = (NONE, start, start + a, p.cells[0], depth + 1);
            sp += 2;
        }
        let nodes: &'a [BihNode<R>] = nodes;
        Ok(Self::new(&nodes[..used], indices, bounds))
    }

    /// Calls `visit` for the primitives of every leaf the ray reaches, nearer child first,
    /// skipping a node the ray enters after the distance `visit` last returned.
    #[inline]
    pub fn traverse(
        &self,
        ray: &RayBox<R>,
        t_max: R,
        visit: impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        if self.nodes.is_empty() {
            return ControlFlow::Continue(());
        }
        walk(ray, &self.bounds, t_max, visit, |at| {
            let Some(node) = self.nodes.get(at as usize) else {
                return View::Missing;
            };
            if node.is_leaf() {
                let (first, count) = (node.first as usize, (node.info >> 2) as usize);
                let run = self.indices.get(first..).and_then(|s| s.get(..count));
                View::Leaf(run.unwrap_or(&[]))
            } else if node.first > at && node.info < 3 {
                View::Interior {
                    axis: node.info as usize,
                    clip: node.clip,
                    left: at + 1,
                    right: node.first,
                }
            } else {
                View::Missing
            }
        })
    }

    /// Checks indices against `count` primitives, leaf runs against the index array, and
    /// that the nodes form one tree in depth-first order no deeper than [`MAX_STACK`].
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        if self.indices.iter().any(|&i| i as usize >= count) {
            return Err("a BIH primitive index is out of range");
        }
        for (k, n) in self.nodes.iter().enumerate() {
            if n.is_leaf() {
                let (first, len) = (n.first as usize, (n.info >> 2) as usize);
                if first + len > self.indices.len() {
                    return Err("a BIH leaf runs past the index array");
                }
            } else if n.info > 2 {
                return Err("a BIH node's axis is not 0, 1 or 2");
            } else if n.first as usize <= k + 1 || n.first as usize >= self.nodes.len() {
                return Err("a BIH node's children do not follow it");
            }
        }
        check_preorder(self.nodes.len(), |k| {
            let n = self.nodes.get(k)?;
            (!n.is_leaf()).then_some(n.first as usize)
        })
    }

    /// Bytes of nodes and indices.
    pub fn memory(&self) -> usize {
        core::mem::size_of_val(self.nodes) + core::mem::size_of_val(self.indices)
    }
}

/// No parent (the root, or a left child, which is always the node after its parent).
const NONE: u32 = u32::MAX;

fn centre_of(b: &Aabb<f64>) -> Vec3<f64> {
    (b.min + b.max) * 0.5
}

/// The candidate cell's extent on `axis`: level `cell >> 24`, index `cell & 0xff_ffff`.
fn cell_range(root: &Aabb<f64>, axis: usize, cell: u32) -> (f64, f64) {
    let (level, k) = (cell >> 24, cell & 0xff_ffff);
    let lo = root.min.axis(axis);
    let w = root.max.axis(axis) - lo;
    let scale = 1.0 / f64::from(1u32 << level);
    (
        lo + w * (f64::from(k) * scale),
        lo + w * (f64::from(k + 1) * scale),
    )
}

/// A split: primitives whose centre is below `mid` on `axis` go left (`left` of them), and
/// the children's cells.
struct Plan {
    axis: usize,
    mid: f64,
    cells: [[u32; 3]; 2],
}

/// The global heuristic: halve the cell's longest axis; if every primitive falls on one
/// side, continue in that half. `None` when nothing separates the primitives.
fn plan(
    items: impl Iterator<Item = u32> + Clone,
    n: usize,
    centre: &impl Fn(u32) -> Vec3<f64>,
    root: &Aabb<f64>,
    mut cells: [u32; 3],
) -> Option<Plan> {
    loop {
        let mut best: Option<(usize, f64)> = None;
        for (a, &cell) in cells.iter().enumerate() {
            if cell >> 24 >= CELL_LEVELS {
                continue;
            }
            let (lo, hi) = cell_range(root, a, cell);
            let w = hi - lo;
            if best.is_none_or(|(_, bw)| w > bw) {
                best = Some((a, w));
            }
        }
        let (axis, w) = best?;
        if !(w > 0.0) {
            return None;
        }
        let (level, k) = (cells[axis] >> 24, cells[axis] & 0xff_ffff);
        let lower = ((level + 1) << 24) | (2 * k);
        let upper = ((level + 1) << 24) | (2 * k + 1);
        let mid = cell_range(root, axis, lower).1;
        let left = items
            .clone()
            .filter(|&i| centre(i).axis(axis) < mid)
            .count();
        if left > 0 && left < n {
            let (mut l, mut r) = (cells, cells);
            l[axis] = lower;
            r[axis] = upper;
            return Some(Plan {
                axis,
                mid,
                cells: [l, r],
            });
        }
        cells[axis] = if left == n { lower } else { upper };
    }
}

/// Twice [`RayBox::interval`]'s widening: 32 units of rounding of `t` at 1 and 8 ULPs.
#[inline]
fn slack<R: Real>(t: R) -> R {
    t.abs() * (R::ONE.ulp() * R::from_i32(32)) + t.ulp() * R::from_i32(8)
}

#[inline]
fn down<R: Real>(t: R) -> R {
    if t.is_finite() { t - slack(t) } else { t }
}

#[inline]
fn up<R: Real>(t: R) -> R {
    if t.is_finite() { t + slack(t) } else { t }
}

/// The root's interval: `b`'s slabs widened by [`slack`], clipped to `[0, t_max]`.
#[inline]
fn root_interval<R: Real>(ray: &RayBox<R>, b: &Aabb<R>, t_max: R) -> Option<(R, R)> {
    let (enter, exit) = ray.slabs(b);
    let (enter, exit) = (down(enter), up(exit));
    let t0 = if enter > R::ZERO { enter } else { R::ZERO };
    let t1 = if exit < t_max { exit } else { t_max };
    (t0 <= t1).then_some((t0, t1))
}

/// The part of `[t0, t1]` in which the ray may be at or below `clip` on `axis` (`low`) or
/// at or above it, the cut moved outward by [`slack`].
#[inline]
fn clip_side<R: Real>(
    ray: &RayBox<R>,
    axis: usize,
    clip: R,
    low: bool,
    (t0, t1): (R, R),
) -> Option<(R, R)> {
    let o = ray.origin.axis(axis);
    let d = ray.dir.axis(axis);
    if d == R::ZERO {
        let inside = if low { o <= clip } else { o >= clip };
        return inside.then_some((t0, t1));
    }
    // Computed as the slab test computes a box face's `t`, so rounding agrees.
    let tc = (clip - o) * ray.inv.axis(axis);
    let (mut a, mut b) = (t0, t1);
    if (d > R::ZERO) == low {
        let e = up(tc);
        if e < b {
            b = e;
        }
    } else {
        let s = down(tc);
        if s > a {
            a = s;
        }
    }
    (a <= b).then_some((a, b))
}

/// What a traversal needs of one node.
enum View<'s, R> {
    /// A leaf's indices.
    Leaf(&'s [u32]),
    /// A lazy leaf's indices.
    #[cfg(target_has_atomic = "32")]
    Shared(&'s [AtomicU32]),
    /// An interior node.
    Interior {
        axis: usize,
        clip: [R; 2],
        left: u32,
        right: u32,
    },
    /// Nothing there (only in a corrupt structure).
    Missing,
}

/// The traversal both hierarchies share: `node(at)` describes node `at`.
#[inline]
fn walk<'s, R: Real>(
    ray: &RayBox<R>,
    bounds: &Aabb<R>,
    t_max: R,
    mut visit: impl FnMut(u32) -> Visit<R>,
    node: impl Fn(u32) -> View<'s, R>,
) -> ControlFlow<()> {
    let Some(mut span) = root_interval(ray, bounds, t_max) else {
        return ControlFlow::Continue(());
    };
    let mut cull = t_max;
    let mut stack = [(0u32, (R::ZERO, R::ZERO)); MAX_STACK];
    let mut sp = 0;
    let mut at = 0u32;
    'walk: loop {
        'node: {
            if span.0 > cull {
                break 'node;
            }
            match node(at) {
                View::Leaf(run) => {
                    for &i in run {
                        cull = visit(i)?;
                    }
                }
                #[cfg(target_has_atomic = "32")]
                View::Shared(run) => {
                    for i in run {
                        cull = visit(i.load(Ordering::Relaxed))?;
                    }
                }
                View::Interior {
                    axis,
                    clip,
                    left,
                    right,
                } => {
                    let l = clip_side(ray, axis, clip[0], true, span);
                    let r = clip_side(ray, axis, clip[1], false, span);
                    let ((near, n), (far, f)) = if ray.dir.axis(axis) < R::ZERO {
                        ((right, r), (left, l))
                    } else {
                        ((left, l), (right, r))
                    };
                    match (n, f) {
                        (Some(n), Some(f)) => {
                            if sp < MAX_STACK {
                                stack[sp] = (far, f);
                                sp += 1;
                            }
                            (at, span) = (near, n);
                            continue 'walk;
                        }
                        (Some(n), None) => {
                            (at, span) = (near, n);
                            continue 'walk;
                        }
                        (None, Some(f)) => {
                            (at, span) = (far, f);
                            continue 'walk;
                        }
                        (None, None) => {}
                    }
                }
                View::Missing => {}
            }
        }
        // Pop the next node the ray still enters in time.
        loop {
            if sp == 0 {
                return ControlFlow::Continue(());
            }
            sp -= 1;
            let (next, s) = stack[sp];
            if !(s.0 > cull) {
                (at, span) = (next, s);
                break;
            }
        }
    }
}

#[cfg(target_has_atomic = "32")]
pub use lazy::{LazyBih, LazyBihNode, LazyBihStats};

#[cfg(target_has_atomic = "32")]
mod lazy {
    use super::*;

    const UNBUILT: u32 = 0;
    const BUILDING: u32 = 1;
    const BUILT: u32 = 2;
    const LEAF: u32 = 3;

    /// One node of a [`LazyBih`]'s pool. Its fields are private; a pool is a slice of
    /// [`LazyBihNode::new`] (any previous contents are overwritten as nodes are taken).
    #[derive(Debug, Default)]
    pub struct LazyBihNode {
        /// Unbuilt, building, built or leaf.
        state: AtomicU32,
        /// Axis (low 2 bits) and depth (the rest).
        axis_depth: AtomicU32,
        /// The primitives whose padded boxes give the left child's maximum and the right
        /// child's minimum.
        clip: [AtomicU32; 2],
        /// The left child (the right one follows it).
        child: AtomicU32,
        /// The node's run of the index pool.
        start: AtomicU32,
        count: AtomicU32,
        /// The candidate cell (see [`cell_range`]).
        cells: [AtomicU32; 3],
    }

    impl LazyBihNode {
        /// An empty pool entry.
        pub const fn new() -> Self {
            Self {
                state: AtomicU32::new(UNBUILT),
                axis_depth: AtomicU32::new(0),
                clip: [AtomicU32::new(0), AtomicU32::new(0)],
                child: AtomicU32::new(0),
                start: AtomicU32::new(0),
                count: AtomicU32::new(0),
                cells: [AtomicU32::new(0), AtomicU32::new(0), AtomicU32::new(0)],
            }
        }

        fn set(&self, start: u32, count: u32, cells: [u32; 3], depth: u32) {
            let r = Ordering::Relaxed;
            self.start.store(start, r);
            self.count.store(count, r);
            for (c, v) in self.cells.iter().zip(cells) {
                c.store(v, r);
            }
            self.axis_depth.store(depth << 2, r);
            self.state.store(UNBUILT, r);
        }
    }

    /// What a lazy hierarchy has built so far.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
    pub struct LazyBihStats {
        /// Nodes taken from the pool (the root and two a split).
        pub nodes: usize,
        /// Index pool entries written (`n` for the root and `m` a split of `m`).
        pub indices: usize,
        /// Nodes split.
        pub splits: usize,
        /// Splits given up because a pool was full (those nodes stay leaves).
        pub refused: usize,
    }

    /// A bounding interval hierarchy built as rays reach its nodes (see the module notes),
    /// shared by threads through `&self`.
    pub struct LazyBih<'a, R> {
        nodes: &'a [LazyBihNode],
        indices: &'a [AtomicU32],
        padded: &'a [Aabb<R>],
        bounds: Aabb<R>,
        root: Aabb<f64>,
        empty: bool,
        nodes_used: AtomicU32,
        indices_used: AtomicU32,
        splits: AtomicU32,
        refused: AtomicU32,
    }

    impl<R> core::fmt::Debug for LazyBih<'_, R> {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.debug_struct("LazyBih")
                .field("pool_nodes", &self.nodes.len())
                .field("pool_indices", &self.indices.len())
                .field("nodes_used", &self.nodes_used)
                .field("indices_used", &self.indices_used)
                .finish_non_exhaustive()
        }
    }

    /// Two lazy hierarchies are equal when they are the same one.
    impl<R> PartialEq for LazyBih<'_, R> {
        fn eq(&self, other: &Self) -> bool {
            core::ptr::eq(self, other)
        }
    }

    impl<'a, R: Real> LazyBih<'a, R> {
        /// Buffer entries for the structure over `bounded` of `count` primitives that
        /// never refuses a split: `(nodes, indices, padded boxes)`. The index pool needs `n`
        /// for the root plus `n` for every level of splits; this allows `n` for each of
        /// [`MAX_STACK`] levels, far more than a scene uses; smaller pools stay exact.
        pub const fn capacity(bounded: usize, count: usize) -> (usize, usize, usize) {
            (
                if bounded == 0 { 1 } else { 2 * bounded - 1 },
                bounded * (MAX_STACK + 1),
                count,
            )
        }

        /// Prepares the root over the primitives whose box is `Some`: pads every box into
        /// `padded` (one entry a primitive), lists the bounded ones in `indices` (the pool
        /// needs `n` entries at least, more to split) and takes the root from `nodes` (at
        /// least one). Nothing is split yet.
        pub fn new(
            boxes: &[Option<Aabb<R>>],
            padded_boxes: &'a mut [Aabb<R>],
            nodes: &'a mut [LazyBihNode],
            indices: &'a mut [AtomicU32],
        ) -> Result<Self, BuildError> {
            if u32::try_from(boxes.len()).is_err() {
                return Err(BuildError::TooManyPrimitives);
            }
            let bounded = boxes.iter().filter(|b| b.is_some()).count();
            let too_small = |what, needed| BuildError::BufferTooSmall { what, needed };
            if padded_boxes.len() < boxes.len() {
                return Err(too_small("padded box", boxes.len()));
            }
            if nodes.is_empty() {
                return Err(too_small("node", 1));
            }
            if indices.len() < bounded {
                return Err(too_small("index", bounded));
            }
            let scene = scene_bounds(boxes);
            let mut bounds = None::<Aabb<R>>;
            let mut k = 0;
            for (i, b) in boxes.iter().enumerate() {
                let p = match (b, &scene) {
                    (Some(b), Some(s)) => padded(*b, s),
                    _ => Aabb::point(Vec3::ZERO),
                };
                padded_boxes[i] = p;
                if b.is_some() {
                    *indices[k].get_mut() = i as u32;
                    k += 1;
                    bounds = Some(bounds.map_or(p, |a| a.union(&p)));
                }
            }
            let bounds = bounds.unwrap_or(Aabb::point(Vec3::ZERO));
            nodes[0].set(0, bounded as u32, [0; 3], 1);
            let (nodes, indices, padded): (&'a [LazyBihNode], &'a [AtomicU32], &'a [Aabb<R>]) =
                (nodes, indices, padded_boxes);
            Ok(Self {
                nodes,
                indices,
                padded,
                bounds,
                root: bounds.to_f64(),
                empty: bounded == 0,
                nodes_used: AtomicU32::new(1),
                indices_used: AtomicU32::new(bounded as u32),
                splits: AtomicU32::new(0),
                refused: AtomicU32::new(0),
            })
        }

        /// What has been built so far.
        pub fn stats(&self) -> LazyBihStats {
            let r = Ordering::Relaxed;
            LazyBihStats {
                nodes: self.nodes_used.load(r) as usize,
                indices: self.indices_used.load(r) as usize,
                splits: self.splits.load(r) as usize,
                refused: self.refused.load(r) as usize,
            }
        }

        /// Nodes built so far (taken from the pool).
        pub fn nodes_built(&self) -> usize {
            self.stats().nodes
        }

        fn centre(&self, i: u32) -> Vec3<f64> {
            self.padded
                .get(i as usize)
                .map_or(Vec3::ZERO, |b| centre_of(&b.to_f64()))
        }

        /// Splits the claimed node `node` (state *building*) and publishes the result.
        fn split(&self, node: &LazyBihNode) {
            let done = self.try_split(node);
            node.state
                .store(if done { BUILT } else { LEAF }, Ordering::Release);
        }

        fn try_split(&self, node: &LazyBihNode) -> bool {
            let r = Ordering::Relaxed;
            let start = node.start.load(r) as usize;
            let count = node.count.load(r) as usize;
            let depth = node.axis_depth.load(r) >> 2;
            if count <= LEAF_SIZE || depth as usize >= MAX_STACK {
                return false;
            }
            let Some(items) = self.indices.get(start..).and_then(|s| s.get(..count)) else {
                return false;
            };
            let ids = items.iter().map(|a| a.load(r));
            let cells = [0, 1, 2].map(|a| node.cells[a].load(r));
            let centre = |i| self.centre(i);
            let Some(p) = plan(ids.clone(), count, &centre, &self.root, cells) else {
                return false;
            };
            let take = |counter: &AtomicU32, pool: usize, k: usize| {
                counter
                    .fetch_update(r, r, |u| (u as usize + k <= pool).then_some(u + k as u32))
                    .ok()
            };
            let Some(out) = take(&self.indices_used, self.indices.len(), count) else {
                self.refused.fetch_add(1, r);
                return false;
            };
            let Some(child) = take(&self.nodes_used, self.nodes.len(), 2) else {
                self.refused.fetch_add(1, r);
                return false;
            };
            let left = ids
                .clone()
                .filter(|&i| centre(i).axis(p.axis) < p.mid)
                .count();
            let (mut l, mut h) = (out as usize, out as usize + left);
            // (primitive, value) of the left maximum and the right minimum.
            let mut clip: [Option<(u32, R)>; 2] = [None, None];
            for i in ids {
                let b = self.padded.get(i as usize).copied().unwrap_or(self.bounds);
                if centre(i).axis(p.axis) < p.mid {
                    self.indices[l].store(i, r);
                    l += 1;
                    let v = b.max.axis(p.axis);
                    if clip[0].is_none_or(|(_, c)| v > c) {
                        clip[0] = Some((i, v));
                    }
                } else {
                    self.indices[h].store(i, r);
                    h += 1;
                    let v = b.min.axis(p.axis);
                    if clip[1].is_none_or(|(_, c)| v < c) {
                        clip[1] = Some((i, v));
                    }
                }
            }
            let (Some((cl, _)), Some((cr, _))) = (clip[0], clip[1]) else {
                return false; // unreachable: plan leaves both sides some
            };
            let (c, d) = (child as usize, depth + 1);
            self.nodes[c].set(out, left as u32, p.cells[0], d);
            self.nodes[c + 1].set(out + left as u32, (count - left) as u32, p.cells[1], d);
            node.clip[0].store(cl, r);
            node.clip[1].store(cr, r);
            node.child.store(child, r);
            node.axis_depth.store((depth << 2) | p.axis as u32, r);
            self.splits.fetch_add(1, r);
            true
        }

        /// Calls `visit` for the primitives of every node the ray reaches, splitting nodes
        /// it is the first to reach (see the module notes): the same contract as
        /// [`Bih::traverse`].
        #[inline]
        pub fn traverse(
            &self,
            ray: &RayBox<R>,
            t_max: R,
            visit: impl FnMut(u32) -> Visit<R>,
        ) -> ControlFlow<()> {
            if self.empty {
                return ControlFlow::Continue(());
            }
            walk(ray, &self.bounds, t_max, visit, |at| {
                let Some(node) = self.nodes.get(at as usize) else {
                    return View::Missing;
                };
                let mut state = node.state.load(Ordering::Acquire);
                if state == UNBUILT {
                    state = match node.state.compare_exchange(
                        UNBUILT,
                        BUILDING,
                        Ordering::Acquire,
                        Ordering::Acquire,
                    ) {
                        Ok(_) => {
                            self.split(node);
                            node.state.load(Ordering::Acquire)
                        }
                        Err(now) => now,
                    };
                }
                let r = Ordering::Relaxed;
                if state == BUILT {
                    let axis = (node.axis_depth.load(r) & 3) as usize;
                    let child = node.child.load(r);
                    let clip = |k: usize, high: bool| {
                        let b = self.padded.get(node.clip[k].load(r) as usize);
                        b.map(|b| {
                            if high {
                                b.max.axis(axis)
                            } else {
                                b.min.axis(axis)
                            }
                        })
                    };
                    if let (Some(lo), Some(hi)) = (clip(0, true), clip(1, false))
                        && child > at
                        && axis < 3
                    {
                        return View::Interior {
                            axis,
                            clip: [lo, hi],
                            left: child,
                            right: child + 1,
                        };
                    }
                    return View::Missing;
                }
                let (start, count) = (node.start.load(r) as usize, node.count.load(r) as usize);
                let run = self.indices.get(start..).and_then(|s| s.get(..count));
                View::Shared(run.unwrap_or(&[]))
            })
        }

        /// Checks what has been built: indices against `count` primitives, runs against
        /// the index pool, children after their parents, depth at most [`MAX_STACK`].
        /// Meant for a quiescent structure (no traversal splitting nodes meanwhile).
        pub fn validate(&self, count: usize) -> Result<(), &'static str> {
            let r = Ordering::Acquire;
            let nodes = (self.nodes_used.load(r) as usize).min(self.nodes.len());
            let indices = (self.indices_used.load(r) as usize).min(self.indices.len());
            if self.indices[..indices]
                .iter()
                .any(|i| i.load(r) as usize >= count)
            {
                return Err("a lazy BIH primitive index is out of range");
            }
            if self.empty {
                return Ok(());
            }
            for (k, n) in self.nodes[..nodes].iter().enumerate() {
                let (start, len) = (n.start.load(r) as usize, n.count.load(r) as usize);
                if start + len > indices {
                    return Err("a lazy BIH node's run is past the index pool");
                }
                if (n.axis_depth.load(r) >> 2) as usize > MAX_STACK {
                    return Err("the lazy BIH is deeper than the traversal stack");
                }
                if n.state.load(r) == BUILT {
                    let child = n.child.load(r) as usize;
                    if child <= k || child + 1 >= nodes {
                        return Err("a lazy BIH node's children do not follow it");
                    }
                    if n.axis_depth.load(r) & 3 > 2
                        || n.clip
                            .iter()
                            .any(|c| c.load(r) as usize >= self.padded.len())
                    {
                        return Err("a lazy BIH node's split is corrupt");
                    }
                }
            }
            Ok(())
        }

        /// Bytes of the nodes and index entries taken so far and the padded boxes.
        pub fn memory(&self) -> usize {
            let s = self.stats();
            s.nodes * core::mem::size_of::<LazyBihNode>()
                + s.indices * core::mem::size_of::<AtomicU32>()
                + core::mem::size_of_val(self.padded)
        }
    }
}
