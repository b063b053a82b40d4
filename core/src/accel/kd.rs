//! The kd-tree: space cut in two by axis-aligned planes, again and again, chosen by the
//! surface area heuristic; a primitive straddling a plane goes to both sides.
//!
//! # Build
//!
//! Each node's region (the root's is the union of the [`padded`] boxes) is split by the
//! cheapest plane of [`BINS`]` - 1` candidates per axis, evenly spaced across the region
//! (binned SAH): the cost of a split is `0.3 + (A_left n_left + A_right n_right) / A` in
//! primitive tests (areas of the two sub-regions, `n` the primitives whose padded box
//! reaches each side; a step costs about a third of a test), the tests cut by a fifth when
//! one side is empty; a node stays a leaf when no split is cheaper than
//! testing its `n` primitives, or at depth `8 + 1.3 log2 N` (Pharr and Humphreys), never
//! deeper than [`MAX_STACK`]` - 2`. A primitive goes left if its padded box's `min <=
//! split` and right if its `max >= split` (a box touching the plane goes to both).
//!
//! Binning costs `O(n)` per node, so a level of the tree costs `O(references)` and the
//! whole build `O(N log N)` for a tree of bounded duplication (no sort at all). The lists
//! of the nodes still to build live in a caller's scratch slice as a stack (each node's
//! children are written above it, then moved down over it), which never needs more than
//! [`KdTree::scratch_len`] entries: `(depth + 3) N`, each pending list being at most `N`.
//! References are duplicated, so the output sizes are found by running the build once
//! without output ([`KdTree::plan`]); [`KdTree::build`] into short buffers also reports
//! the exact sizes it needs, in [`BuildError::BufferTooSmall`].
//!
//! Memory: a [`KdNode`] (16 bytes in `f32`, 24 in `f64`) per split and per leaf, plus 4
//! bytes for every leaf a primitive's box reaches; over 300 small random boxes in `f64`
//! (the accel tests' scene) about 110 bytes a primitive, against the BVH's 114.
//!
//! # Traversal and why it is exact
//!
//! The ray's widened interval in the root box is cut at each split plane: the child the
//! ray enters first keeps `[t0, min(t1, t_split + slack)]`, the other
//! `[max(t0, t_split - slack), t1]`, `t_split` computed as [`RayBox::slabs`] computes a
//! slab (the true crossing lies within the slack [`RayBox::interval`] widens by). Each
//! child's range therefore holds every `t` at which the ray is truly in its closed region.
//! A ray parallel to the plane goes to the side holding its origin, to both when it lies in
//! the plane. The nearer child is walked first and the farther one pushed with its range;
//! a popped node is skipped only when its entry lies strictly after the cull distance.
//! A hit at `t` lies in its primitive's padded box and in the closed region of some leaf,
//! which lists the primitive (every plane sends a box to each side it touches), and that
//! leaf's range holds `t`, so it is reached unless the hit lies after the cull distance.

use core::ops::ControlFlow;

use super::ray_box::{RayBox, padded, widen_down, widen_up};
use super::{BuildError, MAX_STACK, Visit, scene_bounds};
use crate::geom::Aabb;
use crate::{Real, Vec3};

/// Candidate planes per axis are the inner boundaries of this many bins.
const BINS: usize = 32;
/// The SAH's cost of one traversal step, in primitive tests.
const TRAVERSAL_COST: f64 = 0.3;
/// How much cheaper a split with one empty side is counted.
const EMPTY_BONUS: f64 = 0.2;
/// `KdNode::axis` of a leaf.
const LEAF: u8 = 3;

/// One node: an interior node splits its region at `split` on `axis` (0, 1, 2), its
/// children at `first` (below the plane) and `first + 1` (above); a leaf (`axis == 3`)
/// lists `count` primitives from `first` in the index array.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdNode<R> {
    /// The split plane's coordinate (interior nodes).
    pub split: R,
    /// The first child (interior) or the first index (leaf).
    pub first: u32,
    /// How many primitives the leaf lists; 0 for an interior node.
    pub count: u32,
    /// The split axis: 0, 1, 2, or 3 for a leaf.
    pub axis: u8,
}

impl<R> KdNode<R> {
    /// An interior node splitting at `split` on `axis`, children at `first`, `first + 1`.
    pub const fn interior(axis: u8, split: R, first: u32) -> Self {
        Self {
            split,
            first,
            count: 0,
            axis,
        }
    }
}

impl<R: Real> KdNode<R> {
    /// A leaf listing `count` indices from `first`.
    pub fn leaf(first: u32, count: u32) -> Self {
        Self {
            split: R::ZERO,
            first,
            count,
            axis: LEAF,
        }
    }

    /// Whether the node is a leaf.
    pub const fn is_leaf(&self) -> bool {
        self.axis == LEAF
    }
}

/// Buffer entries a kd-tree build needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KdCapacity {
    /// Entries of the node buffer.
    pub nodes: usize,
    /// Entries of the index buffer (references, duplicates included).
    pub indices: usize,
    /// Entries of the scratch buffer.
    pub scratch: usize,
}

/// A built kd-tree: `nodes[0]` is the root, whose region is `bounds`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdTree<'a, R> {
    /// The root's region: the union of the padded primitive boxes.
    pub bounds: Aabb<R>,
    /// The nodes, each child after its parent.
    pub nodes: &'a [KdNode<R>],
    /// Primitive indices, each leaf a run of them.
    pub indices: &'a [u32],
}

impl<'a, R> KdTree<'a, R> {
    /// A tree from its parts; usable in `static` items.
    pub const fn new(bounds: Aabb<R>, nodes: &'a [KdNode<R>], indices: &'a [u32]) -> Self {
        Self {
            bounds,
            nodes,
            indices,
        }
    }
}

/// The deepest a node may lie (the root at 0) for `n` bounded primitives.
const fn max_depth(n: usize) -> usize {
    let log = if n <= 1 { 0 } else { n.ilog2() as usize };
    let d = 8 + 13 * log / 10;
    if d > MAX_STACK - 2 { MAX_STACK - 2 } else { d }
}

/// Where the build writes: nowhere (planning), or the caller's buffers until one is full.
struct Out<'o, R> {
    nodes: Option<&'o mut [KdNode<R>]>,
    indices: Option<&'o mut [u32]>,
    fits: bool,
}

impl<R: Real> Out<'_, R> {
    fn node(&mut self, k: usize, node: KdNode<R>) {
        if let Some(nodes) = &mut self.nodes {
            match nodes.get_mut(k) {
                Some(slot) => *slot = node,
                None => self.fits = false,
            }
        }
    }
}

/// Runs the build; returns the nodes and references used and the root region.
fn run<R: Real>(
    boxes: &[Option<Aabb<R>>],
    scratch: &mut [u32],
    out: &mut Out<'_, R>,
) -> Result<(usize, usize, Option<Aabb<R>>), BuildError> {
    if u32::try_from(boxes.len()).is_err() {
        return Err(BuildError::TooManyPrimitives);
    }
    let Some(scene) = scene_bounds(boxes) else {
        return Ok((0, 0, None));
    };
    let n = boxes.iter().flatten().count();
    let too_small = BuildError::BufferTooSmall {
        what: "scratch",
        needed: scratch_len(n),
    };
    if scratch.len() < n {
        return Err(too_small);
    }
    let boxed = |i: u32| -> Aabb<R> { padded(boxes[i as usize].unwrap_or(scene), &scene) };
    let mut k = 0;
    for (i, b) in boxes.iter().enumerate() {
        if b.is_some() {
            scratch[k] = i as u32;
            k += 1;
        }
    }
    let root = scratch[..n]
        .iter()
        .map(|&i| boxed(i))
        .reduce(|a, b| a.union(&b))
        .unwrap_or(scene);
    let deepest = max_depth(n);
    // Pending nodes: (node, list start, list length, region, depth); the top one's list
    // ends where the used part of the scratch ends.
    let mut stack = [(0usize, 0usize, 0usize, root, 0usize); MAX_STACK];
    stack[0] = (0, 0, n, root, 0);
    let mut sp = 1;
    let mut used = 1;
    let mut refs = 0usize;
    while sp > 0 {
        sp -= 1;
        let (node, start, len, region, depth) = stack[sp];
        let split = if depth < deepest && sp + 2 <= MAX_STACK {
            choose_split(&scratch[start..start + len], &region, &boxed)
        } else {
            None
        };
        let Some((axis, plane)) = split else {
            if let Some(indices) = &mut out.indices {
                match indices.get_mut(refs..refs + len) {
                    Some(dst) => dst.copy_from_slice(&scratch[start..start + len]),
                    None => out.fits = false,
                }
            }
            let (first, count) = (u32::try_from(refs), u32::try_from(len));
            let (Ok(first), Ok(count)) = (first, count) else {
                return Err(BuildError::TooManyPrimitives);
            };
            out.node(node, KdNode::leaf(first, count));
            refs += len;
            continue;
        };
        // Children's lists above the parent's: left, then right.
        let top = start + len;
        let mut nl = 0;
        for k in start..start + len {
            let i = scratch[k];
            if sides(&boxed(i), axis, plane).0 {
                *scratch.get_mut(top + nl).ok_or(too_small)? = i;
                nl += 1;
            }
        }
        let mut nr = 0;
        for k in start..start + len {
            let i = scratch[k];
            if sides(&boxed(i), axis, plane).1 {
                *scratch.get_mut(top + nl + nr).ok_or(too_small)? = i;
                nr += 1;
            }
        }
        // Move them down over the parent's: right first (it is built last), then left.
        scratch.copy_within(top + nl..top + nl + nr, start);
        scratch.copy_within(top..top + nl, start + nr);
        let (left, right) = (used, used + 1);
        used += 2;
        let Ok(first) = u32::try_from(left) else {
            return Err(BuildError::TooManyPrimitives);
        };
        out.node(node, KdNode::interior(axis as u8, plane, first));
        let mut below = region;
        below.max = with_axis(below.max, axis, plane);
        let mut above = region;
        above.min = with_axis(above.min, axis, plane);
        stack[sp] = (right, start, nr, above, depth + 1);
        stack[sp + 1] = (left, start + nr, nl, below, depth + 1);
        sp += 2;
    }
    Ok((used, refs, Some(root)))
}

/// Which sides of the plane `axis = plane` a (padded) box reaches: below, above. A box
/// touching the plane reaches both (closed regions).
fn sides<R: Real>(b: &Aabb<R>, axis: usize, plane: R) -> (bool, bool) {
    (b.min.axis(axis) <= plane, b.max.axis(axis) >= plane)
}

/// Scratch entries a build over `bounded` primitives needs at most.
const fn scratch_len(bounded: usize) -> usize {
    (max_depth(bounded) + 3) * bounded
}

impl<'a, R: Real> KdTree<'a, R> {
    /// Entries of the scratch buffer [`Self::plan`] and [`Self::build`] need over
    /// `bounded` primitives: `(max depth + 3) * bounded`.
    pub const fn scratch_len(bounded: usize) -> usize {
        scratch_len(bounded)
    }

    /// The exact buffer sizes of a build over `boxes`: runs the build without output,
    /// with `scratch` of [`Self::scratch_len`] entries.
    pub fn plan(boxes: &[Option<Aabb<R>>], scratch: &mut [u32]) -> Result<KdCapacity, BuildError> {
        let mut out = Out {
            nodes: None,
            indices: None,
            fits: true,
        };
        let (nodes, indices, _) = run(boxes, scratch, &mut out)?;
        Ok(KdCapacity {
            nodes,
            indices,
            scratch: scratch_len(boxes.iter().flatten().count()),
        })
    }

    /// Builds over the primitives whose box is `Some` into `nodes` and `indices` (sizes
    /// from [`Self::plan`]), with `scratch` of [`Self::scratch_len`] entries. Buffers too
    /// short are reported with the exact entries needed.
    pub fn build(
        boxes: &[Option<Aabb<R>>],
        nodes: &'a mut [KdNode<R>],
        indices: &'a mut [u32],
        scratch: &mut [u32],
    ) -> Result<Self, BuildError> {
        let mut out = Out {
            nodes: Some(&mut *nodes),
            indices: Some(&mut *indices),
            fits: true,
        };
        let (used, refs, root) = run(boxes, scratch, &mut out)?;
        if !out.fits {
            return Err(if nodes.len() < used {
                BuildError::BufferTooSmall {
                    what: "node",
                    needed: used,
                }
            } else {
                BuildError::BufferTooSmall {
                    what: "index",
                    needed: refs,
                }
            });
        }
        let nodes: &'a [KdNode<R>] = nodes;
        let indices: &'a [u32] = indices;
        let bounds = root.unwrap_or(Aabb::point(Vec3::ZERO));
        Ok(Self::new(bounds, &nodes[..used], &indices[..refs]))
    }

    /// Calls `visit` for the primitives of every leaf the ray may pass through, nearer
    /// side first, skipping a subtree the ray enters after the distance `visit` last
    /// returned.
    #[inline]
    pub fn traverse(
        &self,
        ray: &RayBox<R>,
        t_max: R,
        mut visit: impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        let mut cull = t_max;
        if self.nodes.is_empty() {
            return ControlFlow::Continue(());
        }
        let Some((mut t0, mut t1)) = ray.interval(&self.bounds, R::ZERO, cull) else {
            return ControlFlow::Continue(());
        };
        let mut stack = [(0u32, R::ZERO, R::ZERO); MAX_STACK];
        let mut sp = 0;
        let mut at = 0u32;
        loop {
            let Some(node) = self.nodes.get(at as usize) else {
                return ControlFlow::Continue(()); // unreachable for a validated tree
            };
            if node.is_leaf() {
                let (first, count) = (node.first as usize, node.count as usize);
                for &i in self.indices.get(first..first + count).unwrap_or(&[]) {
                    cull = visit(i)?;
                }
            } else {
                let a = (node.axis as usize).min(2);
                let (below, above) = (node.first, node.first.wrapping_add(1));
                let inv = ray.inv.axis(a);
                let o = ray.origin.axis(a);
                let (first, second) = if inv.is_finite() {
                    let t = (node.split - o) * inv;
                    let (lo, hi) = (widen_down(t), widen_up(t));
                    let near = (t0, if hi < t1 { hi } else { t1 });
                    let far = (if lo > t0 { lo } else { t0 }, t1);
                    let (n, f) = if inv > R::ZERO {
                        (below, above)
                    } else {
                        (above, below)
                    };
                    (
                        (near.0 <= near.1).then_some((n, near)),
                        (far.0 <= far.1).then_some((f, far)),
                    )
                } else {
                    // Parallel to the plane: the side of the origin, both in the plane.
                    (
                        (o <= node.split).then_some((below, (t0, t1))),
                        (o >= node.split).then_some((above, (t0, t1))),
                    )
                };
                match (first, second) {
                    (Some((n, near)), Some(far)) => {
                        if sp < MAX_STACK {
                            stack[sp] = (far.0, far.1.0, far.1.1);
                            sp += 1;
                        }
                        (at, t0, t1) = (n, near.0, near.1);
                        continue;
                    }
                    (Some((n, range)), None) | (None, Some((n, range))) => {
                        (at, t0, t1) = (n, range.0, range.1);
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next subtree the ray still enters in time.
            loop {
                if sp == 0 {
                    return ControlFlow::Continue(());
                }
                sp -= 1;
                let (next, enter, exit) = stack[sp];
                if !(enter > cull) {
                    (at, t0, t1) = (next, enter, if exit < cull { exit } else { cull });
                    break;
                }
            }
        }
    }

    /// Checks indices against `count` primitives, that children follow their parent, and
    /// that the tree is no deeper than the traversal stack.
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        if self.indices.iter().any(|&i| i as usize >= count) {
            return Err("a kd-tree primitive index is out of range");
        }
        for (k, n) in self.nodes.iter().enumerate() {
            let first = n.first as usize;
            if n.axis > LEAF {
                return Err("a kd-tree node's axis is not 0, 1, 2 or a leaf");
            }
            if n.is_leaf() {
                if first + n.count as usize > self.indices.len() {
                    return Err("a kd-tree leaf runs past the index array");
                }
            } else if first <= k || first + 1 >= self.nodes.len() {
                return Err("a kd-tree node's children do not follow it");
            }
        }
        if depth(self.nodes) > MAX_STACK {
            return Err("the kd-tree is deeper than the traversal stack (MAX_STACK)");
        }
        Ok(())
    }

    /// Bytes of nodes and indices.
    pub fn memory(&self) -> usize {
        core::mem::size_of_val(self.nodes) + core::mem::size_of_val(self.indices)
    }
}

/// The depth of the tree rooted at `nodes[0]` (0 for none; `MAX_STACK + 1` for anything
/// deeper than the traversal allows), without recursion.
fn depth<R: Real>(nodes: &[KdNode<R>]) -> usize {
    let mut deepest = 0;
    let mut stack = [(0usize, 1usize); MAX_STACK + 1];
    let mut sp = usize::from(!nodes.is_empty());
    while sp > 0 {
        sp -= 1;
        let (k, d) = stack[sp];
        deepest = deepest.max(d);
        let Some(n) = nodes.get(k) else { continue };
        if !n.is_leaf() {
            if sp + 2 > stack.len() || d >= MAX_STACK {
                return MAX_STACK + 1;
            }
            stack[sp] = (n.first as usize, d + 1);
            stack[sp + 1] = (n.first as usize + 1, d + 1);
            sp += 2;
        }
    }
    deepest
}

fn with_axis<R: Copy>(v: Vec3<R>, axis: usize, value: R) -> Vec3<R> {
    match axis {
        0 => Vec3::new(value, v.y, v.z),
        1 => Vec3::new(v.x, value, v.z),
        _ => Vec3::new(v.x, v.y, value),
    }
}

/// Half the surface area of a box, in `f64`.
fn half_area(b: &Aabb<f64>) -> f64 {
    let d = b.max - b.min;
    d.x * d.y + d.y * d.z + d.z * d.x
}

/// The cheapest split of `items` in `region` by the binned SAH: `(axis, plane)`, or
/// `None` when a leaf is cheaper.
fn choose_split<R: Real>(
    items: &[u32],
    region: &Aabb<R>,
    boxed: &impl Fn(u32) -> Aabb<R>,
) -> Option<(usize, R)> {
    let m = items.len();
    if m <= 1 {
        return None;
    }
    let reg = region.to_f64();
    let area = half_area(&reg);
    if !(area > 0.0) {
        return None;
    }
    let bin = |x: f64, axis: usize| -> usize {
        let (lo, extent) = (reg.min.axis(axis), reg.max.axis(axis) - reg.min.axis(axis));
        let k = (x - lo) / extent * BINS as f64;
        if k >= 0.0 {
            (k as usize).min(BINS - 1)
        } else {
            0
        }
    };
    // One pass over the items bins all three axes (each padded box computed once).
    let mut starts = [[0usize; BINS]; 3];
    let mut ends = [[0usize; BINS]; 3];
    for &i in items {
        let b = boxed(i).to_f64();
        for axis in 0..3 {
            starts[axis][bin(b.min.axis(axis), axis)] += 1;
            ends[axis][bin(b.max.axis(axis), axis)] += 1;
        }
    }
    let mut best: Option<(f64, usize, R)> = None;
    for axis in 0..3 {
        let (lo, hi) = (reg.min.axis(axis), reg.max.axis(axis));
        let extent = hi - lo;
        if !(extent > 0.0) {
            continue;
        }
        let (starts, ends) = (&starts[axis], &ends[axis]);
        let (mut left, mut ended) = (0usize, 0usize);
        for k in 1..BINS {
            left += starts[k - 1];
            ended += ends[k - 1];
            let right = m - ended;
            let p = lo + extent * (k as f64 / BINS as f64);
            let plane = R::from_f64(p);
            if !(plane > region.min.axis(axis) && plane < region.max.axis(axis)) {
                continue;
            }
            let mut below = reg;
            below.max = with_axis(below.max, axis, p);
            let mut above = reg;
            above.min = with_axis(above.min, axis, p);
            let tests = (half_area(&below) * left as f64 + half_area(&above) * right as f64) / area;
            let bonus = if left == 0 || right == 0 {
                1.0 - EMPTY_BONUS
            } else {
                1.0
            };
            let cost = TRAVERSAL_COST + bonus * tests;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, plane));
            }
        }
    }
    let (cost, axis, plane) = best?;
    (cost < m as f64).then_some((axis, plane))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(c: Vec3<f64>, s: f64) -> Option<Aabb<f64>> {
        Some(Aabb::new(c, c + Vec3::new(s, s, s)))
    }

    fn boxes<const N: usize>() -> [Option<Aabb<f64>>; N] {
        core::array::from_fn(|k| {
            let f = k as f64;
            cube(
                Vec3::new((f * 7.3) % 10.0, (f * 3.1) % 10.0, (f * 1.7) % 10.0),
                0.4,
            )
        })
    }

    /// Scratch entries for the largest test scene (2000 boxes).
    const SCRATCH: usize = scratch_len(2000);

    /// The fronts of `nodes` and `indices` cut to `cap`'s exact sizes; a plan larger than
    /// the buffers fails the test instead of building something smaller.
    fn fit<'a>(
        cap: &KdCapacity,
        nodes: &'a mut [KdNode<f64>],
        indices: &'a mut [u32],
    ) -> (&'a mut [KdNode<f64>], &'a mut [u32]) {
        assert!(
            cap.nodes <= nodes.len() && cap.indices <= indices.len() && cap.scratch <= SCRATCH,
            "{cap:?} needs more than {} nodes, {} indices and {SCRATCH} scratch",
            nodes.len(),
            indices.len()
        );
        (&mut nodes[..cap.nodes], &mut indices[..cap.indices])
    }

    fn built<'a>(
        boxes: &[Option<Aabb<f64>>],
        nodes: &'a mut [KdNode<f64>],
        indices: &'a mut [u32],
    ) -> (KdCapacity, KdTree<'a, f64>) {
        let n = boxes.iter().flatten().count();
        let mut scratch = [0u32; SCRATCH];
        let scratch = &mut scratch[..KdTree::<f64>::scratch_len(n)];
        let cap = KdTree::plan(boxes, scratch).unwrap();
        let (nodes, indices) = fit(&cap, nodes, indices);
        let tree = KdTree::build(boxes, nodes, indices, scratch).unwrap();
        (cap, tree)
    }

    #[test]
    fn plan_sizes_are_exact() {
        let b = boxes::<300>();
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 2304], [0u32; 384]);
        let (cap, tree) = built(&b, &mut nodes, &mut indices);
        assert_eq!(tree.nodes.len(), cap.nodes);
        assert_eq!(tree.indices.len(), cap.indices);
        assert!(cap.nodes > 1 && cap.indices >= 300, "{cap:?}");
        tree.validate(300).unwrap();
        // Short buffers are refused with the sizes the build needs.
        let mut scratch = [0u32; SCRATCH];
        let scratch = &mut scratch[..cap.scratch];
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 2304], [0u32; 384]);
        let (nodes, indices) = fit(&cap, &mut nodes, &mut indices);
        let short = indices.len() - 1;
        assert_eq!(
            KdTree::build(&b, nodes, &mut indices[..short], scratch),
            Err(BuildError::BufferTooSmall {
                what: "index",
                needed: cap.indices
            })
        );
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 2304], [0u32; 384]);
        let (nodes, indices) = fit(&cap, &mut nodes, &mut indices);
        let short = nodes.len() - 1;
        assert_eq!(
            KdTree::build(&b, &mut nodes[..short], indices, scratch),
            Err(BuildError::BufferTooSmall {
                what: "node",
                needed: cap.nodes
            })
        );
        let mut short = [0u32; 10];
        assert!(matches!(
            KdTree::plan(&b, &mut short),
            Err(BuildError::BufferTooSmall {
                what: "scratch",
                ..
            })
        ));
    }

    #[test]
    fn a_box_touching_a_plane_goes_to_both_sides() {
        let b = Aabb::new(v::<f64>(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0));
        assert_eq!(sides(&b, 0, 1.0), (true, true));
        assert_eq!(sides(&b, 1, 0.0), (true, true));
        assert_eq!(sides(&b, 2, 0.5), (true, true));
        assert_eq!(sides(&b, 0, 1.5), (true, false));
        assert_eq!(sides(&b, 0, -0.5), (false, true));
        let flat = Aabb::point(v::<f32>(2.0, 2.0, 2.0));
        assert_eq!(sides(&flat, 1, 2.0), (true, true));
    }

    #[test]
    fn small_and_empty_trees() {
        let none: [Option<Aabb<f64>>; 3] = [None, None, None];
        let (mut nodes, mut indices): ([KdNode<f64>; 0], [u32; 0]) = ([], []);
        let (cap, tree) = built(&none, &mut nodes, &mut indices);
        assert_eq!((cap.nodes, cap.indices), (0, 0));
        tree.validate(3).unwrap();
        let one = [None, cube(Vec3::ZERO, 1.0)];
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 1], [0u32; 1]);
        let (cap, tree) = built(&one, &mut nodes, &mut indices);
        assert_eq!((cap.nodes, cap.indices), (1, 1));
        assert_eq!(tree.indices, &[1]);
        // Every box in one point: nothing to split.
        let same = [cube(Vec3::ZERO, 0.0); 40];
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 64], [0u32; 64]);
        let (_, tree) = built(&same, &mut nodes, &mut indices);
        tree.validate(40).unwrap();
        assert!(
            tree.nodes.len() <= 2 * max_depth(40) + 1,
            "{}",
            tree.nodes.len()
        );
    }

    #[test]
    fn depth_stays_within_bounds() {
        let b = boxes::<2000>();
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 2304], [0u32; 2304]);
        let (_, tree) = built(&b, &mut nodes, &mut indices);
        assert!(depth(tree.nodes) <= max_depth(2000) + 1);
        let (mut nodes2, mut indices2) = ([KdNode::leaf(0, 0); 2304], [0u32; 2304]);
        assert_eq!(
            built(&b, &mut nodes2, &mut indices2).1,
            tree,
            "deterministic"
        );
    }

    #[test]
    fn validate_refuses_corrupt_trees() {
        let b = boxes::<100>();
        let (mut nodes, mut indices) = ([KdNode::leaf(0, 0); 384], [0u32; 128]);
        let (_, tree) = built(&b, &mut nodes, &mut indices);
        tree.validate(100).unwrap();
        assert!(tree.validate(99).is_err());
        let interior = tree.nodes.iter().position(|n| !n.is_leaf()).unwrap();
        let leaf = tree.nodes.iter().position(|n| n.is_leaf()).unwrap();
        let corrupt = |f: &dyn Fn(&mut [KdNode<f64>])| {
            let mut copy = [KdNode::leaf(0, 0); 384];
            let nodes = &mut copy[..tree.nodes.len()];
            nodes.copy_from_slice(tree.nodes);
            f(nodes);
            KdTree::new(tree.bounds, nodes, tree.indices).validate(100)
        };
        assert!(
            corrupt(&|n| n[interior].first = interior as u32).is_err(),
            "a cycle"
        );
        assert!(
            corrupt(&|n| n[interior].first = u32::MAX - 1).is_err(),
            "past the end"
        );
        assert!(
            corrupt(&|n| n[leaf].count = 1_000_000).is_err(),
            "a long leaf"
        );
        assert!(corrupt(&|n| n[interior].axis = 7).is_err(), "a bad axis");
        // A chain deeper than the stack: interior nodes `k` (each with a leaf after it)
        // for k in 0..MAX_STACK + 2, then two leaves.
        let chain: [KdNode<f64>; 2 * (MAX_STACK + 2) + 2] = core::array::from_fn(|i| {
            let k = i / 2;
            if i % 2 == 0 && k < MAX_STACK + 2 {
                KdNode::interior(0, 0.0, 2 * k as u32 + 1)
            } else {
                KdNode::leaf(0, 0)
            }
        });
        let deep = KdTree::new(tree.bounds, &chain, &[]);
        assert!(deep.validate(1).is_err());
    }

    fn v<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
        Vec3::new(R::from_f64(x), R::from_f64(y), R::from_f64(z))
    }

    /// The box `[0, 2]^3` split at x = 1: primitive 0 below, 1 above, in `nodes`.
    fn hand_built<R: Real>(nodes: &mut [KdNode<R>; 3]) -> KdTree<'_, R> {
        *nodes = [
            KdNode::interior(0, R::ONE, 1),
            KdNode::leaf(0, 1),
            KdNode::leaf(1, 1),
        ];
        KdTree::new(
            Aabb::new(v(0.0, 0.0, 0.0), v(2.0, 2.0, 2.0)),
            nodes,
            &[0, 1],
        )
    }

    /// The primitives a traversal offers, repeats kept, in order. The hand-built tree holds
    /// two, one per leaf: a traversal offering more than four fails.
    fn offered<R: Real>(
        tree: &KdTree<'_, R>,
        ray: &crate::Ray<R>,
        mut cull: impl FnMut(u32) -> R,
    ) -> heapless::Vec<u32, 4> {
        let mut seen = heapless::Vec::new();
        let _ = tree.traverse(&RayBox::new(ray), R::from_f64(1e9), |i| {
            seen.push(i).expect("more offers than the test expects");
            ControlFlow::Continue(cull(i))
        });
        seen.sort_unstable();
        seen
    }

    #[test]
    fn rays_in_split_planes_visit_both_sides() {
        fn check<R: Real>() {
            let mut nodes = [KdNode::leaf(0, 0); 3];
            let tree = hand_built::<R>(&mut nodes);
            let never = |_| R::from_f64(1e9);
            for (o, d) in [
                (v(1.0, -1.0, 0.5), v(0.0, 1.0, 0.0)),
                (v(1.0, 0.5, 0.5), v(0.0, -1.0, 0.0)),
                (v(1.0, 3.0, 3.0), v(0.0, -1.0, -1.0)),
                (v(1.0, 1.0, 1.0), v(0.0, 0.0, 1.0)),
            ] {
                assert_eq!(offered(&tree, &crate::Ray::new(o, d), never), [0, 1]);
            }
            // Off the plane and parallel to it: one side only.
            let r = crate::Ray::new(v(0.5, -1.0, 0.5), v(0.0, 1.0, 0.0));
            assert_eq!(offered(&tree, &r, never), [0]);
            // Crossing it, either way; starting on it.
            let r = crate::Ray::new(v(-1.0, 1.0, 1.0), v(1.0, 0.1, 0.0));
            assert_eq!(offered(&tree, &r, never), [0, 1]);
            let r = crate::Ray::new(v(1.0, 1.0, 1.0), v(-1.0, 0.1, 0.0));
            assert_eq!(offered(&tree, &r, never), [0, 1]);
        }
        check::<f64>();
        check::<f32>();
        check::<crate::num::Q16_16>();
    }

    #[test]
    fn a_cull_at_the_true_crossing_still_reaches_the_far_side() {
        // The computed crossing of x = 1 may round up past the exact one; culling to the
        // exact one (rounded down) must not skip the far child.
        let mut nodes = [KdNode::leaf(0, 0); 3];
        let tree = hand_built::<f32>(&mut nodes);
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let o = v::<f32>(-3.0 * next(), 2.0 * next(), 2.0 * next());
            let d = v::<f32>(0.1 + next(), next() - 0.5, next() - 0.5);
            let exact = (1.0 - o.x as f64) / d.x as f64;
            let mut down = exact as f32;
            if down as f64 > exact {
                down = f32::from_bits(down.to_bits() - 1);
            }
            let ray = crate::Ray::new(o, d);
            let seen = offered(&tree, &ray, |_| down);
            let y = o.y as f64 + exact * d.y as f64;
            let z = o.z as f64 + exact * d.z as f64;
            if (0.0..=2.0).contains(&y) && (0.0..=2.0).contains(&z) {
                assert_eq!(seen, [0, 1], "{ray:?}");
            }
        }
    }
}
