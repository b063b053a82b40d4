//! The bounding volume hierarchy: boxes in boxes, built by the binned surface area
//! heuristic, traversed nearer child first.

use core::ops::ControlFlow;

use super::ray_box::{RayBox, padded};
use super::{BuildError, MAX_STACK, Visit, scene_bounds};
use crate::geom::Aabb;
use crate::{Real, Vec3};

/// Primitives a leaf holds before the builder considers splitting it.
const LEAF_SIZE: usize = 4;
/// Bins along the split axis (Wald 2007: 8 to 16 lose almost nothing against a full sweep).
const BINS: usize = 12;
/// The SAH's cost of one traversal step, in primitive tests.
const TRAVERSAL_COST: f64 = 1.0;

/// One node: a leaf lists `count` primitives from `first` in the index array; an interior
/// node (`count == 0`) has its two children at `first` and `first + 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BvhNode<R> {
    /// The padded box around everything below.
    pub bounds: Aabb<R>,
    /// The first child (interior) or the first index (leaf).
    pub first: u32,
    /// How many primitives the leaf lists; 0 for an interior node.
    pub count: u32,
}

impl<R> BvhNode<R> {
    /// A node from its fields; usable in `static` items.
    pub const fn new(bounds: Aabb<R>, first: u32, count: u32) -> Self {
        Self {
            bounds,
            first,
            count,
        }
    }
}

/// A built hierarchy: `nodes[0]` is the root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bvh<'a, R> {
    /// The nodes, each child after its parent.
    pub nodes: &'a [BvhNode<R>],
    /// Primitive indices, each leaf a run of them.
    pub indices: &'a [u32],
}

impl<'a, R> Bvh<'a, R> {
    /// A hierarchy from its arrays; usable in `static` items.
    pub const fn new(nodes: &'a [BvhNode<R>], indices: &'a [u32]) -> Self {
        Self { nodes, indices }
    }
}

/// Node and index entries a build over `bounded` primitives may need (2n - 1 nodes).
const fn capacity(bounded: usize) -> (usize, usize) {
    (if bounded == 0 { 1 } else { 2 * bounded - 1 }, bounded)
}

impl<'a, R: Real> Bvh<'a, R> {
    /// Entries of the node and index buffers a build over `bounded` primitives needs at
    /// most.
    pub const fn capacity(bounded: usize) -> (usize, usize) {
        capacity(bounded)
    }

    /// Builds over the primitives whose box is `Some` (the others are the caller's
    /// unbounded list), into `nodes` and `indices` (see [`Self::capacity`]).
    pub fn build(
        boxes: &[Option<Aabb<R>>],
        nodes: &'a mut [BvhNode<R>],
        indices: &'a mut [u32],
    ) -> Result<Self, BuildError> {
        if u32::try_from(boxes.len()).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        let bounded = boxes.iter().filter(|b| b.is_some()).count();
        let (need_nodes, need_indices) = capacity(bounded);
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
            // Nothing bounded: no nodes, and a traversal visits nothing.
            let nodes: &'a [BvhNode<R>] = nodes;
            return Ok(Self::new(&nodes[..0], indices));
        };
        let boxed = |i: u32| -> Aabb<R> {
            let b = boxes[i as usize].unwrap_or(scene);
            padded(b, &scene)
        };
        let mut used = 1;
        // Pending nodes: (node, start, end, depth).
        let mut stack = [(0usize, 0usize, 0usize, 0usize); MAX_STACK];
        let mut sp = 0;
        stack[sp] = (0, 0, bounded, 1);
        sp += 1;
        while sp > 0 {
            sp -= 1;
            let (node, start, end, depth) = stack[sp];
            let items = &mut indices[start..end];
            let bounds = union_of(items, &boxed);
            let split = if depth < MAX_STACK && sp + 2 <= MAX_STACK {
                choose_split(items, &boxed)
            } else {
                None
            };
            let Some(mid) = split else {
                nodes[node] = BvhNode::new(bounds, start as u32, (end - start) as u32);
                continue;
            };
            let (left, right) = (used, used + 1);
            used += 2;
            nodes[node] = BvhNode::new(bounds, left as u32, 0);
            stack[sp] = (right, start + mid, end, depth + 1);
            stack[sp + 1] = (left, start, start + mid, depth + 1);
            sp += 2;
        }
        let nodes: &'a [BvhNode<R>] = nodes;
        Ok(Self::new(&nodes[..used], indices))
    }

    /// Calls `visit` for the primitives of every leaf the ray reaches, nearer child first,
    /// skipping a node the ray enters after the distance `visit` last returned.
    #[inline]
    pub fn traverse(
        &self,
        ray: &RayBox<R>,
        t_max: R,
        mut visit: impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        let mut cull = t_max;
        let Some(root) = self.nodes.first() else {
            return ControlFlow::Continue(());
        };
        if ray.interval(&root.bounds, R::ZERO, cull).is_none() {
            return ControlFlow::Continue(());
        }
        let mut stack = [(0u32, R::ZERO); MAX_STACK];
        let mut sp = 0;
        let mut at = 0u32;
        loop {
            let Some(node) = self.nodes.get(at as usize) else {
                return ControlFlow::Continue(()); // unreachable for a validated tree
            };
            if node.count > 0 {
                let (first, count) = (node.first as usize, node.count as usize);
                for &i in self.indices.get(first..first + count).unwrap_or(&[]) {
                    cull = visit(i)?;
                }
            } else {
                let (l, r) = (node.first, node.first + 1);
                let hit = |i: u32| {
                    self.nodes
                        .get(i as usize)
                        .and_then(|n| ray.interval(&n.bounds, R::ZERO, cull))
                        .map(|(enter, _)| enter)
                };
                match (hit(l), hit(r)) {
                    (Some(tl), Some(tr)) => {
                        let (near, far, t_far) = if tr < tl { (r, l, tl) } else { (l, r, tr) };
                        if sp < MAX_STACK {
                            stack[sp] = (far, t_far);
                            sp += 1;
                        }
                        at = near;
                        continue;
                    }
                    (Some(_), None) => {
                        at = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        at = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node the ray still enters in time.
            loop {
                if sp == 0 {
                    return ControlFlow::Continue(());
                }
                sp -= 1;
                // (`get`: the bound is not visible to the optimiser in every inlining, and
                // firmware built with `panic-never` must not link a panic.)
                let Some(&(next, enter)) = stack.get(sp) else {
                    return ControlFlow::Continue(());
                };
                if !(enter > cull) {
                    at = next;
                    break;
                }
            }
        }
    }

    /// Checks indices against `count` primitives and that children follow their parent.
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        if self.indices.iter().any(|&i| i as usize >= count) {
            return Err("a BVH primitive index is out of range");
        }
        for (k, n) in self.nodes.iter().enumerate() {
            let (first, count) = (n.first as usize, n.count as usize);
            if n.count == 0 {
                if first <= k || first + 1 >= self.nodes.len() {
                    return Err("a BVH node's children do not follow it");
                }
            } else if first + count > self.indices.len() {
                return Err("a BVH leaf runs past the index array");
            }
        }
        // Children after parents bound the depth only by the node count; the traversal
        // stack holds MAX_STACK far children, and a deeper tree would skip some.
        if depth(self.nodes) > MAX_STACK {
            return Err("the BVH is not a tree, or is deeper than the traversal stack (MAX_STACK)");
        }
        Ok(())
    }

    /// Bytes of nodes and indices.
    pub fn memory(&self) -> usize {
        core::mem::size_of_val(self.nodes) + core::mem::size_of_val(self.indices)
    }
}

/// The depth of the tree rooted at `nodes[0]` (0 for none), without recursion.
/// The depth of the tree rooted at `nodes[0]` (0 for none; `MAX_STACK + 1` for anything
/// deeper than the traversal allows, or not a tree), without recursion.
fn depth<R>(nodes: &[BvhNode<R>]) -> usize {
    // Children follow parents, so one forward pass carries each node's depth down.
    let mut deepest = 0;
    let mut stack = [(0usize, 1usize); MAX_STACK + 1];
    let mut sp = usize::from(!nodes.is_empty());
    // A tree has each node once; a corrupt array whose parents share children would make
    // this walk exponential, so more visits than nodes end it (as too deep: refused).
    let mut visits = 0;
    while sp > 0 {
        sp -= 1;
        visits += 1;
        if visits > nodes.len() {
            return MAX_STACK + 1;
        }
        let Some(&(k, d)) = stack.get(sp) else {
            return MAX_STACK + 1;
        };
        deepest = deepest.max(d);
        let Some(n) = nodes.get(k) else { continue };
        if n.count == 0 {
            if sp + 2 > stack.len() || d > MAX_STACK {
                return MAX_STACK + 1;
            }
            stack[sp] = (n.first as usize, d + 1);
            stack[sp + 1] = (n.first as usize + 1, d + 1);
            sp += 2;
        }
    }
    deepest
}

fn union_of<R: Real>(items: &[u32], boxed: &impl Fn(u32) -> Aabb<R>) -> Aabb<R> {
    let mut b = boxed(items[0]);
    for &i in &items[1..] {
        b = b.union(&boxed(i));
    }
    b
}

/// Half the surface area of a box, in `f64`.
fn half_area(b: &Aabb<f64>) -> f64 {
    let d = b.max - b.min;
    d.x * d.y + d.y * d.z + d.z * d.x
}

/// Partitions `items` for a split by the binned SAH and returns the size of the left part;
/// `None` when a leaf is cheaper (or nothing separates the items).
fn choose_split<R: Real>(items: &mut [u32], boxed: &impl Fn(u32) -> Aabb<R>) -> Option<usize> {
    let n = items.len();
    if n <= 1 {
        return None;
    }
    let centre = |i: u32| {
        let b = boxed(i).to_f64();
        (b.min + b.max) * 0.5
    };
    let mut lo = centre(items[0]);
    let mut hi = lo;
    for &i in &items[1..] {
        let c = centre(i);
        for a in 0..3 {
            lo = set(lo, a, lo.axis(a).min(c.axis(a)));
            hi = set(hi, a, hi.axis(a).max(c.axis(a)));
        }
    }
    let extent = hi - lo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let span = extent.axis(axis);
    if !(span > 0.0) {
        return None; // every centre in one place: nothing to split by
    }
    let bin_of = |i: u32| -> usize {
        let k = ((centre(i).axis(axis) - lo.axis(axis)) / span * BINS as f64) as usize;
        k.min(BINS - 1)
    };
    let mut counts = [0usize; BINS];
    let mut bins: [Option<Aabb<f64>>; BINS] = [None; BINS];
    for &i in items.iter() {
        let k = bin_of(i);
        counts[k] += 1;
        let b = boxed(i).to_f64();
        bins[k] = Some(bins[k].map_or(b, |a| a.union(&b)));
    }
    // Sweep from the right, then from the left, costing each of the BINS - 1 planes.
    let mut right_area = [0.0f64; BINS];
    let mut acc: Option<Aabb<f64>> = None;
    for k in (1..BINS).rev() {
        if let Some(b) = bins[k] {
            acc = Some(acc.map_or(b, |a| a.union(&b)));
        }
        right_area[k] = acc.as_ref().map_or(0.0, half_area);
    }
    let total = union_of(items, boxed).to_f64();
    let area = half_area(&total).max(f64::MIN_POSITIVE);
    let mut best: Option<(f64, usize)> = None;
    let mut left: Option<Aabb<f64>> = None;
    let mut left_count = 0;
    for k in 0..BINS - 1 {
        if let Some(b) = bins[k] {
            left = Some(left.map_or(b, |a| a.union(&b)));
        }
        left_count += counts[k];
        if left_count == 0 || left_count == n {
            continue;
        }
        let la = left.as_ref().map_or(0.0, half_area);
        let cost = TRAVERSAL_COST
            + (la * left_count as f64 + right_area[k + 1] * (n - left_count) as f64) / area;
        if best.is_none_or(|(c, _)| cost < c) {
            best = Some((cost, k));
        }
    }
    let (cost, plane) = best?;
    if n <= LEAF_SIZE && cost >= n as f64 {
        return None;
    }
    // Partition in place (deterministic: the same input gives the same tree).
    let (mut a, mut b) = (0, n);
    while a < b {
        if bin_of(items[a]) <= plane {
            a += 1;
        } else {
            b -= 1;
            items.swap(a, b);
        }
    }
    Some(a)
}

fn set(v: Vec3<f64>, axis: usize, value: f64) -> Vec3<f64> {
    match axis {
        0 => Vec3::new(value, v.y, v.z),
        1 => Vec3::new(v.x, value, v.z),
        _ => Vec3::new(v.x, v.y, value),
    }
}
