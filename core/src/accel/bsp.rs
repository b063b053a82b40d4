//! The binary space partition with arbitrary planes: every interior node cuts space by a
//! plane `n . x = d` of any orientation, not only an axis.
//!
//! # Structure
//!
//! Nodes are a flat array in depth-first order: an interior node stores its plane, its
//! *front* child (`n . x > d`) is the next node and its *back* child's index is stored; a
//! leaf is a run of the index array. A primitive whose padded box the plane cuts is listed
//! on both sides, so indices repeat; the builder keeps the total at most
//! `DUPLICATION` (2)` * n`, which bounds the buffers ([`Bsp::capacity`]: `4n - 1` nodes and
//! `3n` index entries, of which the structure keeps at most `2n`; the other `n` are the
//! build's scratch). A node is a plane and two `u32`s (40 bytes in `f64`, 24 in `f32`), so
//! the structure costs at most `2 * 4 + (4 - 1/n) * 40`, about 168 bytes a primitive in
//! `f64`; typical scenes use far less (every leaf holds several primitives).
//!
//! # Build
//!
//! Depth first, one node at a time. Each node weighs these candidate planes:
//!
//! - on each axis, the planes through the median and the two quartiles of its primitives'
//!   box centres (nine);
//! - up to `HINTS` (4) planes of the primitives themselves, from the caller's per-primitive
//!   hints (a triangle's or a polygon's own plane; `None` for other shapes), taken from
//!   primitives spread evenly through the node's list. A plane through a primitive's own
//!   surface is the classical autopartition.
//!
//! Each primitive is classified by its padded box against the plane: the box's two corners
//! extreme along `n` (so all eight corners) on the front side by more than the rounding of
//! the evaluation (done in `f64`) puts it in front, on the back side in the back, anything
//! else on both sides. The cost estimate is the surface area heuristic with each side's
//! probability taken as the surface area of the box around the primitives classified to it
//! (the box a ray must meet to reach any of them) over the node's box:
//! `1 + (A_front n_front + A_back n_back) / A_node`, against `n` for a leaf. The cheapest
//! candidate that sends fewer than all primitives to each side, and keeps the node's lists
//! within its budget, splits the node if it is cheaper than a leaf (the root's budget is
//! `DUPLICATION n`; a split shares what its children's lists leave of it between them in
//! proportion to their sizes, so no branch of the depth-first build starves the others). Nodes at
//! depth [`MAX_STACK`] are leaves.
//!
//! Boxes decide sides, so a primitive's own plane wins only where it separates compact
//! groups no axis plane does: the box of an oblique triangle always straddles planes
//! parallel to it nearby, and the area estimate uses axis-aligned boxes. Axis planes win
//! most nodes of ordinary scenes.
//!
//! The scratch space is a stack of lists in the top of the index buffer: a node's list is
//! replaced by its two children's, and a finished leaf's list is moved down to the
//! structure's part of the buffer. No heap, and the same input gives the same tree.
//!
//! # Traversal, and why it is exact
//!
//! A ray carries its interval `[t0, t1]` (the root box's, widened as [`RayBox::interval`]
//! widens). At a node, with `a = n . o - d` and `b = n . D` computed with error bounds
//! `ea` and `eb` (32 units of rounding of the sum of the terms' magnitudes, plus 8 ULPs,
//! many times the true error), the ray may be on a side `s` (sign `+1` front, `-1` back) at
//! `t >= 0` only where `(s a + ea) + t (s b + eb) >= 0`. Solving that gives each side's
//! part of `[t0, t1]`: the whole interval, a cut at `t = (d - n . o) / (n . D)` moved
//! outward by twice [`RayBox::interval`]'s slack, or nothing. A ray starting within the
//! error of the plane, or running along it, gets the whole interval on both sides; a NaN
//! anywhere gives the whole interval too. The side whose part starts first is visited
//! first, the other pushed; a popped entry is skipped only if its part starts strictly
//! after the cull distance, so a leaf holding an equal `t` is still reached.
//!
//! Exactness: a computed hit lies in its primitive's padded box; a primitive listed on one
//! side only has its padded box strictly on that side of the plane, so the hit's `t` is in
//! that side's part of every node on the way (each part is a superset of where the ray can
//! be on that side), and a primitive listed on both sides is reached through whichever
//! part holds the `t`. So every primitive that could be the nearest is visited.

use core::ops::ControlFlow;

use super::ray_box::{RayBox, padded};
use super::{BuildError, MAX_STACK, Visit, check_preorder, scene_bounds};
use crate::geom::Aabb;
use crate::{Real, Vec3};

/// Index entries the structure may list, at most, per bounded primitive.
const DUPLICATION: usize = 2;
/// Primitives' own planes a node weighs, at most.
const HINTS: usize = 4;
/// Axis planes a node weighs: each axis at the lower quartile, the median and the upper
/// quartile of the box centres.
const AXIS_PLANES: usize = 9;
/// The cost estimate's price of one traversal step, in primitive tests.
const TRAVERSAL_COST: f64 = 1.0;
/// The build's stack of pending nodes.
const PENDING: usize = MAX_STACK + 2;
/// No parent (the root, or a front child, which is always the node after its parent).
const NONE: u32 = u32::MAX;

/// A plane `(n, d)`: `n . x = d`.
type Plane<R> = (Vec3<R>, R);

/// A primitive's own plane `(n, d)`, `n . x = d`, if it has one (a triangle, a polygon).
pub type PlaneHint<R> = Option<(Vec3<R>, R)>;

/// One node: an interior node (`count == INTERIOR`) cuts by `normal . x = offset`, its
/// front child next in the array and its back child at `first`; a leaf lists `count`
/// primitives from `first` in the index array.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BspNode<R> {
    /// The plane's normal (any length).
    pub normal: Vec3<R>,
    /// The plane's offset `d` in `normal . x = d`.
    pub offset: R,
    /// The back child (interior) or the first index (leaf).
    pub first: u32,
    /// How many primitives the leaf lists; [`Self::INTERIOR`] for an interior node.
    pub count: u32,
}

impl<R> BspNode<R> {
    /// The `count` of an interior node.
    pub const INTERIOR: u32 = u32::MAX;

    /// A node from its fields; usable in `static` items.
    pub const fn new(normal: Vec3<R>, offset: R, first: u32, count: u32) -> Self {
        Self {
            normal,
            offset,
            first,
            count,
        }
    }
}

/// A built partition: `nodes[0]` is the root (none when nothing is bounded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsp<'a, R> {
    /// The nodes, depth first.
    pub nodes: &'a [BspNode<R>],
    /// Primitive indices, each leaf a run of them (a primitive may be in several).
    pub indices: &'a [u32],
    /// The union of the primitives' padded boxes: where any ray's interval starts.
    pub bounds: Aabb<R>,
}

impl<'a, R> Bsp<'a, R> {
    /// A partition from its arrays; usable in `static` items.
    pub const fn new(nodes: &'a [BspNode<R>], indices: &'a [u32], bounds: Aabb<R>) -> Self {
        Self {
            nodes,
            indices,
            bounds,
        }
    }
}

/// Which side of a plane a padded box is on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Front,
    Back,
    Both,
}

impl<'a, R: Real> Bsp<'a, R> {
    /// Entries of the node and index buffers a build over `bounded` primitives needs:
    /// every leaf holds a primitive and at most `DUPLICATION` (2)` * n` are listed, so
    /// `2 DUPLICATION n - 1` nodes; the index buffer holds the listed ones and `n` more of
    /// scratch.
    pub const fn capacity(bounded: usize) -> (usize, usize) {
        let nodes = if bounded == 0 {
            1
        } else {
            2 * DUPLICATION * bounded - 1
        };
        (nodes, (DUPLICATION + 1) * bounded)
    }

    /// Builds over the primitives whose box is `Some` (the others are the caller's
    /// unbounded list), into `nodes` and `indices` (see [`Self::capacity`]). `hints` gives
    /// primitive `i`'s own plane at `hints[i]`; it may be shorter than `boxes` (empty: no
    /// hints), and a hint with a zero or non-finite normal is ignored.
    pub fn build(
        boxes: &[Option<Aabb<R>>],
        hints: &[PlaneHint<R>],
        nodes: &'a mut [BspNode<R>],
        indices: &'a mut [u32],
    ) -> Result<Self, BuildError> {
        if u32::try_from(boxes.len()).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        let n = boxes.iter().filter(|b| b.is_some()).count();
        let (need_nodes, need_indices) = Self::capacity(n);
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
        let Some(scene) = scene_bounds(boxes) else {
            let (nodes, indices): (&'a [BspNode<R>], &'a [u32]) = (nodes, indices);
            return Ok(Self::new(
                &nodes[..0],
                &indices[..0],
                Aabb::point(Vec3::ZERO),
            ));
        };
        let boxed = |i: u32| padded(boxes[i as usize].unwrap_or(scene), &scene);
        let buf = &mut indices[..need_indices];
        let budget = DUPLICATION * n;
        // The pending lists stack down from the end; leaves' lists grow from the start.
        let mut top = need_indices - n;
        let mut k = top;
        for (i, b) in boxes.iter().enumerate() {
            if b.is_some() {
                buf[k] = i as u32;
                k += 1;
            }
        }
        let mut bounds = boxed(buf[top]);
        for &i in &buf[top + 1..] {
            bounds = bounds.union(&boxed(i));
        }
        let mut out = 0;
        let mut used = 0;
        // Every list: finished leaves', pending nodes' and the current one's.
        // Pending nodes: (parent whose back child this is, list length, depth, budget).
        // A node's subtree lists at most its budget; a split shares the budget left over
        // between the children by their sizes, so the whole tree lists at most `budget`.
        let mut stack = [(NONE, 0usize, 0usize, 0usize); PENDING];
        stack[0] = (NONE, n, 1, budget);
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let (parent, m, depth, allowed) = stack[sp];
            let k = used;
            used += 1;
            if parent != NONE {
                nodes[parent as usize].first = k as u32;
            }
            let room = allowed - m;
            let split = if m > 1 && depth < MAX_STACK && sp + 2 <= PENDING {
                choose(&mut buf[top..top + m], boxes, hints, &boxed, room)
            } else {
                None
            };
            let Some((normal, offset, front, back)) = split else {
                buf.copy_within(top..top + m, out);
                nodes[k] = BspNode::new(Vec3::ZERO, R::ZERO, out as u32, m as u32);
                out += m;
                top += m;
                continue;
            };
            // The children's lists go below the parent's, then replace it: front on top.
            let base = top - front - back;
            let (mut f, mut b) = (base, base + front);
            let plane = (normal.to_f64(), offset.to_f64());
            for j in top..top + m {
                let i = buf[j];
                let side = side_of(&boxed(i).to_f64(), plane);
                if side != Side::Back {
                    buf[f] = i;
                    f += 1;
                }
                if side != Side::Front {
                    buf[b] = i;
                    b += 1;
                }
            }
            buf.copy_within(base..top, top + m - front - back);
            top = top + m - front - back;
            let spare = allowed - front - back;
            let front_budget = front + spare * front / (front + back);
            nodes[k] = BspNode::new(normal, offset, 0, BspNode::<R>::INTERIOR);
            stack[sp] = (k as u32, back, depth + 1, allowed - front_budget);
            stack[sp + 1] = (NONE, front, depth + 1, front_budget);
            sp += 2;
        }
        let (nodes, indices): (&'a [BspNode<R>], &'a [u32]) = (nodes, indices);
        Ok(Self::new(&nodes[..used], &indices[..out], bounds))
    }

    /// Calls `visit` for the primitives of every leaf the ray reaches, nearer side first,
    /// skipping a node the ray enters after the distance `visit` last returned.
    #[inline]
    pub fn traverse(
        &self,
        ray: &RayBox<R>,
        t_max: R,
        mut visit: impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        if self.nodes.is_empty() {
            return ControlFlow::Continue(());
        }
        let Some(mut span) = ray.interval(&self.bounds, R::ZERO, t_max) else {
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
                let Some(node) = self.nodes.get(at as usize) else {
                    break 'node; // unreachable for a validated tree
                };
                if node.count != BspNode::<R>::INTERIOR {
                    let (first, count) = (node.first as usize, node.count as usize);
                    let run = self.indices.get(first..).and_then(|s| s.get(..count));
                    for &i in run.unwrap_or(&[]) {
                        cull = visit(i)?;
                    }
                    break 'node;
                }
                if node.first <= at {
                    break 'node; // a corrupt tree: children must follow
                }
                let [f, b] = sides(ray, node.normal, node.offset, span);
                let (front, back) = ((at + 1, f), (node.first, b));
                let ((near, n), (far, fs)) = match (f, b) {
                    (Some(f), Some(b)) if b.0 < f.0 => (back, front),
                    _ => (front, back),
                };
                match (n, fs) {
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

    /// Checks indices against `count` primitives, leaf runs against the index array,
    /// planes (finite, normal not zero), and that the nodes form one tree in depth-first
    /// order no deeper than [`MAX_STACK`].
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        if self.indices.iter().any(|&i| i as usize >= count) {
            return Err("a BSP primitive index is out of range");
        }
        for (k, n) in self.nodes.iter().enumerate() {
            if n.count == BspNode::<R>::INTERIOR {
                if n.first as usize <= k + 1 || n.first as usize >= self.nodes.len() {
                    return Err("a BSP node's children do not follow it");
                }
                if !plane_ok(n.normal, n.offset) {
                    return Err("a BSP node's plane is not finite or has no normal");
                }
            } else if n.first as usize + n.count as usize > self.indices.len() {
                return Err("a BSP leaf runs past the index array");
            }
        }
        check_preorder(self.nodes.len(), |k| {
            let n = self.nodes.get(k)?;
            (n.count == BspNode::<R>::INTERIOR).then_some(n.first as usize)
        })
    }

    /// Bytes of nodes and indices.
    pub fn memory(&self) -> usize {
        core::mem::size_of_val(self.nodes) + core::mem::size_of_val(self.indices)
    }
}

fn plane_ok<R: Real>(n: Vec3<R>, d: R) -> bool {
    n.is_finite() && d.is_finite() && (n.x != R::ZERO || n.y != R::ZERO || n.z != R::ZERO)
}

/// The side of the plane `(n, d)` a box is on: its extreme corners along `n` beyond the
/// evaluation's rounding (`f64`, inputs converted from the format; the bound covers a
/// conversion's rounding too) on one side, or both.
fn side_of(b: &Aabb<f64>, (n, d): (Vec3<f64>, f64)) -> Side {
    let (mut lo, mut hi, mut size) = (-d, -d, d.abs());
    for a in 0..3 {
        let (x0, x1, na) = (b.min.axis(a), b.max.axis(a), n.axis(a));
        let (p, q) = if na >= 0.0 {
            (na * x0, na * x1)
        } else {
            (na * x1, na * x0)
        };
        lo += p;
        hi += q;
        size += na.abs() * x0.abs().max(x1.abs());
    }
    let err = size * (16.0 * f64::EPSILON) + 4.0 * f64::MIN_POSITIVE;
    if lo > err {
        Side::Front
    } else if hi < -err {
        Side::Back
    } else {
        Side::Both
    }
}

fn half_area(b: &Aabb<f64>) -> f64 {
    let d = b.max - b.min;
    d.x * d.y + d.y * d.z + d.z * d.x
}

fn grow(acc: &mut Option<Aabb<f64>>, b: &Aabb<f64>) {
    *acc = Some(acc.map_or(*b, |a| a.union(b)));
}

/// The cheapest candidate plane for `items` and how many primitives go to each side;
/// `None` when a leaf is cheaper. `room` is how many more entries the lists may take.
fn choose<R: Real>(
    items: &mut [u32],
    boxes: &[Option<Aabb<R>>],
    hints: &[PlaneHint<R>],
    boxed: &impl Fn(u32) -> Aabb<R>,
    room: usize,
) -> Option<(Vec3<R>, R, usize, usize)> {
    let m = items.len();
    let centre = |i: u32| {
        let b = boxes[i as usize].map_or(Aabb::point(Vec3::ZERO), |b| b.to_f64());
        (b.min + b.max) * 0.5
    };
    let mut candidates: [Option<(Vec3<R>, R)>; AXIS_PLANES + HINTS] = [None; AXIS_PLANES + HINTS];
    for (k, slot) in candidates.iter_mut().take(AXIS_PLANES).enumerate() {
        let (axis, nth) = (k % 3, (k / 3 + 1) * m / 4);
        items.select_nth_unstable_by(nth, |&a, &b| {
            centre(a)
                .axis(axis)
                .total_cmp(&centre(b).axis(axis))
                .then(a.cmp(&b))
        });
        let unit = [
            Vec3::new(R::ONE, R::ZERO, R::ZERO),
            Vec3::new(R::ZERO, R::ONE, R::ZERO),
            Vec3::new(R::ZERO, R::ZERO, R::ONE),
        ];
        *slot = Some((unit[axis], R::from_f64(centre(items[nth]).axis(axis))));
    }
    // The first usable hint in each of HINTS equal stretches of the list.
    for (h, slot) in candidates.iter_mut().skip(AXIS_PLANES).enumerate() {
        *slot = items[h * m / HINTS..(h + 1) * m / HINTS]
            .iter()
            .find_map(|&i| {
                let hint = hints.get(i as usize).copied().flatten();
                hint.filter(|&(n, d)| plane_ok(n, d))
            });
    }
    let mut node_box = None;
    for &i in items.iter() {
        grow(&mut node_box, &boxed(i).to_f64());
    }
    let area = node_box
        .as_ref()
        .map_or(0.0, half_area)
        .max(f64::MIN_POSITIVE);
    let mut best: Option<(f64, Plane<R>, usize, usize)> = None;
    for (n, d) in candidates.into_iter().flatten() {
        let plane = (n.to_f64(), d.to_f64());
        let (mut front, mut back) = (0, 0);
        let (mut front_box, mut back_box) = (None, None);
        for &i in items.iter() {
            let b = boxed(i).to_f64();
            let side = side_of(&b, plane);
            if side != Side::Back {
                front += 1;
                grow(&mut front_box, &b);
            }
            if side != Side::Front {
                back += 1;
                grow(&mut back_box, &b);
            }
        }
        if front == m || back == m || front + back - m > room {
            continue;
        }
        let fa = front_box.as_ref().map_or(0.0, half_area);
        let ba = back_box.as_ref().map_or(0.0, half_area);
        let cost = TRAVERSAL_COST + (fa * front as f64 + ba * back as f64) / area;
        if best.is_none_or(|(c, ..)| cost < c) {
            best = Some((cost, (n, d), front, back));
        }
    }
    let (cost, (n, d), front, back) = best?;
    (cost < m as f64).then_some((n, d, front, back))
}

/// Error bound of a sum whose terms' magnitudes add to `s`: 32 units of rounding of `s`
/// and 8 ULPs (the computed sum's true error is a few units).
#[inline]
fn bound<R: Real>(s: R) -> R {
    s * (R::ONE.ulp() * R::from_i32(32)) + s.ulp() * R::from_i32(8)
}

/// Twice [`RayBox::interval`]'s widening.
#[inline]
fn slack<R: Real>(t: R) -> R {
    t.abs() * (R::ONE.ulp() * R::from_i32(32)) + t.ulp() * R::from_i32(8)
}

/// The parts of `[t0, t1]` in which the ray may be on the front and on the back side of
/// `n . x = d` (see the module notes).
#[inline]
fn sides<R: Real>(ray: &RayBox<R>, n: Vec3<R>, d: R, span: (R, R)) -> [Option<(R, R)>; 2] {
    let (o, dir) = (ray.origin, ray.dir);
    let a = n.dot(o) - d;
    let b = n.dot(dir);
    let ea = bound((n.x * o.x).abs() + (n.y * o.y).abs() + (n.z * o.z).abs() + d.abs());
    let eb = bound((n.x * dir.x).abs() + (n.y * dir.y).abs() + (n.z * dir.z).abs());
    [side(a, b, ea, eb, span), side(-a, -b, ea, eb, span)]
}

/// Where `(a + ea) + t (b + eb) >= 0` within `span`: a superset of where the exact
/// `a' + t b'`, `|a' - a| <= ea`, `|b' - b| <= eb`, is not negative.
#[inline]
fn side<R: Real>(a: R, b: R, ea: R, eb: R, (t0, t1): (R, R)) -> Option<(R, R)> {
    let (big_a, big_b) = (a + ea, b + eb);
    let (mut s, mut e) = (t0, t1);
    if big_a < R::ZERO {
        if !(big_b > R::ZERO) {
            return None;
        }
        let t = -big_a / big_b;
        let t = if t.is_finite() { t - slack(t) } else { t };
        if t > s {
            s = t;
        }
    } else if big_b < R::ZERO {
        let t = big_a / -big_b;
        let t = if t.is_finite() { t + slack(t) } else { t };
        if t < e {
            e = t;
        }
    }
    (s <= e).then_some((s, e))
}
