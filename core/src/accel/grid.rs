//! The uniform grid: space cut into equal cells, each listing the primitives whose padded
//! box touches it, walked cell by cell along the ray (a 3D-DDA, Amanatides and Woo 1987).
//!
//! # Build
//!
//! The grid's box is the union of the primitives' [`padded`] boxes. The resolution follows
//! Cleary and Wyvill's density heuristic: cubic cells of side `s` with
//! `s^3 = volume / (density * N)`, so about `density` cells per primitive
//! ([`Grid::DENSITY`] by default, [`Grid::plan_with_density`] for the trade-off),
//! `extent / s` cells on an axis rounded, at least 1, at most [`Grid::MAX_RESOLUTION`]. An
//! axis thinner than one cell (a flat scene, or every object in one point) gets one cell
//! and the side is recomputed over the other axes, so flat scenes get square cells in their
//! plane instead of a cube root of almost nothing.
//!
//! Storage is compressed sparse rows: `cells[c]..cells[c + 1]` is cell `c`'s run in
//! `indices` (cells numbered `x + nx (y + ny z)`), each run in increasing primitive order.
//! [`Grid::plan`] counts the overlaps exactly in a first pass, so the caller allocates
//! `cells_len` and `indices_len` entries; [`Grid::build`] counts again into `cells`, takes
//! the prefix sum and fills `indices` (no scratch memory). Memory: 4 bytes a cell (about
//! `4 density` bytes a primitive) plus 4 bytes for every cell a primitive's box touches;
//! over 300 small random boxes (the accel tests' scene) about 26 bytes a primitive.
//!
//! # Traversal
//!
//! The cell planes are computed by one monotone function of the plane number
//! (`lo + step k`, clamped, the last plane exactly `hi`), shared by the build and the
//! traversal, so the computed cells tile the grid box without gaps. A primitive is listed
//! in every cell whose closed box meets its padded box (a point on a cell plane belongs to
//! both sides).
//!
//! The walk keeps, per axis, the *range* of cells the ray may be in, in ray order: a cell
//! enters the range at its entry plane's crossing `t` moved down twice by the slab slack
//! (the crossing is computed exactly as [`RayBox::slabs`] computes a slab, so the true
//! crossing is within one slack of it; twice keeps the events in plane order across the
//! slack's ULP steps) and leaves it at its exit plane's crossing moved up twice. Events are
//! taken in `t` order, entries before exits at equal `t`; each entry visits the new cells
//! (the entered cell times the other axes' ranges), so every cell is visited once, when it
//! first may hold the ray. Near an edge or corner the ranges hold two cells and the walk
//! visits every cell around it: no rounding of the crossing order can skip one. An axis the
//! ray does not move along keeps the cells whose closed extent holds the origin (both, for
//! a ray exactly in a cell plane). A non-empty cell is tested with [`RayBox::interval`] on
//! its box (spanning the grid on the axes the ray does not move along) before its
//! primitives are offered.
//!
//! # Why it is exact
//!
//! A hit at `t` lies (exactly) in the primitive's padded box and in some cell's closed box;
//! that cell lists the primitive, and each of its axis indices is in the axis's range at
//! time `t`, so the walk has visited it by the time its events reach `t`. The walk stops
//! when the next entry lies strictly after the cull distance (every unvisited cell enters
//! later still: this is the widened *entry* of the next cells, not the exit of the current
//! one, which lies a slack further and could pass over a hit at the cull distance in the
//! next cell), or when an axis's last cell is left (the ray is out of the grid).
//!
//! A primitive in several cells is offered once per cell, except that a mailbox of the last
//! [`Grid::MAILBOX`] offered indices skips repeats. Skipping is safe: the earlier offer was
//! tested with a distance at least as far, and [`super::nearest`] keeps a tie's lower index
//! either way (it skips a repeat of its best itself); a repeat is only a wasted test.

use core::ops::ControlFlow;

use super::ray_box::{RayBox, padded, widen_down, widen_up};
use super::{BuildError, Visit, scene_bounds};
use crate::geom::Aabb;
use crate::{Real, Vec3};

/// Cells per primitive the default resolution aims at (Cleary and Wyvill's density).
const DENSITY: f64 = 4.0;
/// The most cells along one axis.
const MAX_RESOLUTION: u32 = 128;
/// How many recently offered primitives a traversal remembers to skip repeats.
const MAILBOX: usize = 8;

/// What a grid over some boxes needs: its resolution and the exact buffer lengths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridPlan {
    /// Cells along x, y and z (all 0 when nothing is bounded).
    pub resolution: [u32; 3],
    /// Entries of the `cells` buffer: one per cell, plus one.
    pub cells_len: usize,
    /// Entries of the `indices` buffer: one per cell a primitive's padded box touches.
    pub indices_len: usize,
}

/// A built uniform grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid<'a, R> {
    /// The grid's box: the union of the padded primitive boxes.
    pub bounds: Aabb<R>,
    /// Cells along x, y and z.
    pub resolution: [u32; 3],
    /// Cell `c`'s primitives are `indices[cells[c]..cells[c + 1]]`.
    pub cells: &'a [u32],
    /// Primitive indices, cell after cell.
    pub indices: &'a [u32],
}

impl<'a, R> Grid<'a, R> {
    /// A grid from its parts; usable in `static` items.
    pub const fn new(
        bounds: Aabb<R>,
        resolution: [u32; 3],
        cells: &'a [u32],
        indices: &'a [u32],
    ) -> Self {
        Self {
            bounds,
            resolution,
            cells,
            indices,
        }
    }
}

/// The cell planes of a grid: one monotone function of the plane number, shared by the
/// build and the traversal.
struct Lattice<R> {
    lo: [R; 3],
    hi: [R; 3],
    step: [R; 3],
    n: [u32; 3],
}

impl<R: Real> Lattice<R> {
    fn new(bounds: &Aabb<R>, n: [u32; 3]) -> Self {
        let lo = [0, 1, 2].map(|a| bounds.min.axis(a));
        let hi = [0, 1, 2].map(|a| bounds.max.axis(a));
        let step = [0, 1, 2].map(|a| (hi[a] - lo[a]) / R::from_i32(n[a].max(1) as i32));
        Self { lo, hi, step, n }
    }

    /// Plane `k` (0 to `n`) on `axis`: non-decreasing in `k`, exactly `lo` and `hi` at the
    /// ends.
    #[inline]
    fn plane(&self, axis: usize, k: u32) -> R {
        if k == 0 {
            return self.lo[axis];
        }
        if k >= self.n[axis] {
            return self.hi[axis];
        }
        let p = self.lo[axis] + self.step[axis] * R::from_i32(k as i32);
        if p > self.hi[axis] {
            self.hi[axis]
        } else if p < self.lo[axis] {
            self.lo[axis]
        } else {
            p
        }
    }

    /// The cells on `axis` whose closed extent meets `[a, b]` (`first > last` for none).
    fn cells_meeting(&self, axis: usize, a: R, b: R) -> (u32, u32) {
        let n = self.n[axis];
        // First cell whose upper plane is >= a.
        let (mut lo, mut hi) = (0u32, n);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.plane(axis, mid + 1) >= a {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        let first = lo;
        // Last cell whose lower plane is <= b: count the cells with plane(j) <= b.
        let (mut lo, mut hi) = (0u32, n);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.plane(axis, mid) <= b {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        if lo == 0 {
            return (1, 0);
        }
        (first, lo - 1)
    }

    fn cell_box(&self, c: [u32; 3]) -> Aabb<R> {
        let min = Vec3::new(
            self.plane(0, c[0]),
            self.plane(1, c[1]),
            self.plane(2, c[2]),
        );
        let max = Vec3::new(
            self.plane(0, c[0] + 1),
            self.plane(1, c[1] + 1),
            self.plane(2, c[2] + 1),
        );
        Aabb::new(min, max)
    }

    fn cell_index(&self, c: [u32; 3]) -> usize {
        c[0] as usize + self.n[0] as usize * (c[1] as usize + self.n[1] as usize * c[2] as usize)
    }
}

/// Cells along each axis for boxes spanning `extent` with `count` primitives.
fn resolution(extent: [f64; 3], count: usize, density: f64) -> [u32; 3] {
    let density = if density > 1e-6 { density } else { 1e-6 };
    let target = (density * count as f64).max(1.0);
    let mut active = extent.map(|e| e > 0.0 && e.is_finite());
    let mut side = 0.0;
    for _ in 0..3 {
        let d = active.iter().filter(|&&a| a).count();
        if d == 0 {
            return [1; 3];
        }
        let volume: f64 = (0..3).filter(|&a| active[a]).map(|a| extent[a]).product();
        side = libm::pow(volume / target, 1.0 / d as f64);
        let mut changed = false;
        for a in 0..3 {
            if active[a] && extent[a] < side {
                active[a] = false;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    [0, 1, 2].map(|a| {
        if !active[a] || !(side > 0.0) {
            return 1;
        }
        let k = libm::round(extent[a] / side);
        if k >= MAX_RESOLUTION as f64 {
            MAX_RESOLUTION
        } else if k >= 1.0 {
            k as u32
        } else {
            1
        }
    })
}

/// The grid box and the padded boxes' source: `None` if nothing is bounded.
fn grid_bounds<R: Real>(boxes: &[Option<Aabb<R>>]) -> Option<(Aabb<R>, Aabb<R>)> {
    let scene = scene_bounds(boxes)?;
    let bounds = boxes
        .iter()
        .flatten()
        .map(|b| padded(*b, &scene))
        .reduce(|a, b| a.union(&b))?;
    Some((bounds, scene))
}

/// Calls `f` with the cell range on each axis of every bounded primitive's padded box.
fn for_each_range<R: Real>(
    boxes: &[Option<Aabb<R>>],
    scene: &Aabb<R>,
    lattice: &Lattice<R>,
    mut f: impl FnMut(u32, [(u32, u32); 3]),
) {
    for (i, b) in boxes.iter().enumerate() {
        let Some(b) = b else { continue };
        let p = padded(*b, scene);
        let r = [0, 1, 2].map(|a| lattice.cells_meeting(a, p.min.axis(a), p.max.axis(a)));
        f(i as u32, r);
    }
}

fn cells_of(r: &[(u32, u32); 3]) -> usize {
    r.iter()
        .map(|&(a, b)| if b >= a { (b - a + 1) as usize } else { 0 })
        .product()
}

impl<'a, R: Real> Grid<'a, R> {
    /// Cells per primitive the default resolution aims at (Cleary and Wyvill's density).
    pub const DENSITY: f64 = DENSITY;
    /// The most cells along one axis.
    pub const MAX_RESOLUTION: u32 = MAX_RESOLUTION;
    /// How many recently offered primitives a traversal remembers, to skip repeats.
    pub const MAILBOX: usize = MAILBOX;

    /// The resolution and exact buffer sizes for a grid over `boxes` at the default
    /// [`Self::DENSITY`].
    pub fn plan(boxes: &[Option<Aabb<R>>]) -> Result<GridPlan, BuildError> {
        Self::plan_with_density(boxes, DENSITY)
    }

    /// The resolution and exact buffer sizes for a grid over `boxes` with about `density`
    /// cells per bounded primitive (more cells: fewer tests a ray, more memory and steps).
    pub fn plan_with_density(
        boxes: &[Option<Aabb<R>>],
        density: f64,
    ) -> Result<GridPlan, BuildError> {
        if u32::try_from(boxes.len()).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        let Some((bounds, scene)) = grid_bounds(boxes) else {
            return Ok(GridPlan {
                resolution: [0; 3],
                cells_len: 1,
                indices_len: 0,
            });
        };
        let b = bounds.to_f64();
        let extent = [0, 1, 2].map(|a| b.max.axis(a) - b.min.axis(a));
        let count = boxes.iter().flatten().count();
        let n = resolution(extent, count, density);
        let lattice = Lattice::new(&bounds, n);
        let mut total = 0usize;
        for_each_range(boxes, &scene, &lattice, |_, r| total += cells_of(&r));
        if u32::try_from(total).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        Ok(GridPlan {
            resolution: n,
            cells_len: n.iter().map(|&k| k as usize).product::<usize>() + 1,
            indices_len: total,
        })
    }

    /// Plans with `density` ([`Self::plan_with_density`]) and builds into the buffers.
    pub fn build_with_density(
        boxes: &[Option<Aabb<R>>],
        density: f64,
        cells: &'a mut [u32],
        indices: &'a mut [u32],
    ) -> Result<Self, BuildError> {
        let plan = Self::plan_with_density(boxes, density)?;
        Self::build(boxes, &plan, cells, indices)
    }

    /// Builds over the primitives whose box is `Some` at `plan`'s resolution (see
    /// [`Self::plan`] for the buffer sizes): a counting pass into `cells`, a prefix sum,
    /// a filling pass into `indices`.
    pub fn build(
        boxes: &[Option<Aabb<R>>],
        plan: &GridPlan,
        cells: &'a mut [u32],
        indices: &'a mut [u32],
    ) -> Result<Self, BuildError> {
        if u32::try_from(boxes.len()).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        let Some((bounds, scene)) = grid_bounds(boxes) else {
            let Some(first) = cells.first_mut() else {
                return Err(BuildError::BufferTooSmall {
                    what: "cell",
                    needed: 1,
                });
            };
            *first = 0;
            let cells: &'a [u32] = cells;
            let indices: &'a [u32] = indices;
            return Ok(Self::new(
                Aabb::point(Vec3::ZERO),
                [0; 3],
                &cells[..1],
                &indices[..0],
            ));
        };
        let n = plan.resolution.map(|k| k.clamp(1, MAX_RESOLUTION));
        let lattice = Lattice::new(&bounds, n);
        let count = n.iter().map(|&k| k as usize).product::<usize>();
        if cells.len() < count + 1 {
            return Err(BuildError::BufferTooSmall {
                what: "cell",
                needed: count + 1,
            });
        }
        let cells = &mut cells[..count + 1];
        cells.fill(0);
        let mut total = 0usize;
        for_each_range(boxes, &scene, &lattice, |_, r| {
            total += cells_of(&r);
            each_cell(&r, |c| {
                let k = lattice.cell_index(c) + 1;
                cells[k] = cells[k].saturating_add(1);
            });
        });
        if u32::try_from(total).is_err() {
            return Err(BuildError::TooManyPrimitives);
        }
        if indices.len() < total {
            return Err(BuildError::BufferTooSmall {
                what: "index",
                needed: total,
            });
        }
        for c in 1..=count {
            cells[c] += cells[c - 1];
        }
        let indices = &mut indices[..total];
        for_each_range(boxes, &scene, &lattice, |i, r| {
            each_cell(&r, |c| {
                let k = lattice.cell_index(c);
                indices[cells[k] as usize] = i;
                cells[k] += 1;
            });
        });
        // Each cursor now holds the next cell's start: shift them back.
        for c in (1..count).rev() {
            cells[c] = cells[c - 1];
        }
        cells[0] = 0;
        let cells: &'a [u32] = cells;
        let indices: &'a [u32] = indices;
        Ok(Self::new(bounds, n, cells, indices))
    }

    /// Calls `visit` for the primitives of every cell the ray may pass through, front to
    /// back, until the next cell lies after the distance `visit` last returned.
    #[inline]
    pub fn traverse(
        &self,
        ray: &RayBox<R>,
        t_max: R,
        mut visit: impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        let n = self.resolution;
        if n.contains(&0) {
            return ControlFlow::Continue(());
        }
        let mut cull = t_max;
        let Some((t0, _)) = ray.interval(&self.bounds, R::ZERO, cull) else {
            return ControlFlow::Continue(());
        };
        let lattice = Lattice::new(&self.bounds, n);
        let mut walk = Walk {
            grid: self,
            lattice: &lattice,
            ray,
            mailbox: [u32::MAX; MAILBOX],
            next_mail: 0,
        };
        let mut axes = [0, 1, 2].map(|a| AxisWalk::start(&lattice, ray, a, t0));
        // The cells the ray may be in at its entry.
        let (xs, ys, zs) = (
            axes[0].cells(n[0]),
            axes[1].cells(n[1]),
            axes[2].cells(n[2]),
        );
        for z in zs.0..=zs.1 {
            for y in ys.0..=ys.1 {
                for x in xs.0..=xs.1 {
                    walk.cell([x, y, z], &mut cull, &mut visit)?;
                }
            }
        }
        loop {
            // The earliest event, entries before exits at equal t.
            let mut next: Option<(R, usize, bool)> = None;
            let sooner = |t: R, enters: bool, next: &Option<(R, usize, bool)>| {
                next.is_none_or(|(u, _, e)| t < u || (t == u && enters && !e))
            };
            for (a, w) in axes.iter().enumerate() {
                if !w.moving {
                    continue;
                }
                if let Some(g) = w.gain
                    && sooner(g, true, &next)
                {
                    next = Some((g, a, true));
                }
                if sooner(w.loss, false, &next) {
                    next = Some((w.loss, a, false));
                }
            }
            let Some((t, a, enters)) = next else {
                return ControlFlow::Continue(());
            };
            if t > cull {
                return ControlFlow::Continue(());
            }
            if enters {
                let w = &mut axes[a];
                w.last += 1;
                w.gain = w.gain_of(&lattice, ray, a, w.last + 1);
                let j = w.cell_of(w.last, n[a]);
                let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                let (rb, rc) = (axes[b].cells(n[b]), axes[c].cells(n[c]));
                for kc in rc.0..=rc.1 {
                    for kb in rb.0..=rb.1 {
                        let mut cell = [0; 3];
                        cell[a] = j;
                        cell[b] = kb;
                        cell[c] = kc;
                        walk.cell(cell, &mut cull, &mut visit)?;
                    }
                }
            } else {
                let w = &mut axes[a];
                if w.first >= w.last {
                    return ControlFlow::Continue(()); // out of the grid on this axis
                }
                w.first += 1;
                w.loss = w.loss_of(&lattice, ray, a, w.first);
            }
        }
    }

    /// Checks the resolution against the cell array, the runs against the index array and
    /// every index against `count` primitives.
    pub fn validate(&self, count: usize) -> Result<(), &'static str> {
        if self.resolution.iter().any(|&k| k > MAX_RESOLUTION) {
            return Err("a grid's resolution exceeds MAX_RESOLUTION");
        }
        let cells: usize = self.resolution.iter().map(|&k| k as usize).product();
        if self.cells.len() != cells + 1 {
            return Err("a grid's cell array does not match its resolution");
        }
        if self.cells.windows(2).any(|w| w[0] > w[1])
            || self
                .cells
                .last()
                .is_some_and(|&e| e as usize > self.indices.len())
        {
            return Err("a grid's cell runs are out of order or past the index array");
        }
        if self.indices.iter().any(|&i| i as usize >= count) {
            return Err("a grid primitive index is out of range");
        }
        let (lo, hi) = (self.bounds.min, self.bounds.max);
        if cells > 0 && !(0..3).all(|a| lo.axis(a) <= hi.axis(a)) {
            return Err("a grid's box is empty or not a number");
        }
        Ok(())
    }

    /// Bytes of cells and indices.
    pub fn memory(&self) -> usize {
        core::mem::size_of_val(self.cells) + core::mem::size_of_val(self.indices)
    }
}

fn with_axis<R: Copy>(v: Vec3<R>, axis: usize, value: R) -> Vec3<R> {
    match axis {
        0 => Vec3::new(value, v.y, v.z),
        1 => Vec3::new(v.x, value, v.z),
        _ => Vec3::new(v.x, v.y, value),
    }
}

fn each_cell(r: &[(u32, u32); 3], mut f: impl FnMut([u32; 3])) {
    for z in r[2].0..=r[2].1 {
        for y in r[1].0..=r[1].1 {
            for x in r[0].0..=r[0].1 {
                f([x, y, z]);
            }
        }
    }
}

/// One axis of the walk: the range `first..=last` of cells (in ray order) the ray may be
/// in, and when the next cell enters and the first leaves.
struct AxisWalk<R> {
    moving: bool,
    forward: bool,
    first: u32,
    last: u32,
    gain: Option<R>,
    loss: R,
}

impl<R: Real> AxisWalk<R> {
    fn start(lattice: &Lattice<R>, ray: &RayBox<R>, a: usize, t0: R) -> Self {
        let n = lattice.n[a];
        let inv = ray.inv.axis(a);
        if !inv.is_finite() {
            // Not moving: the cells whose closed extent holds the origin.
            let o = ray.origin.axis(a);
            let (first, last) = lattice.cells_meeting(a, o, o);
            let (first, last) = if first > last {
                let k = first.min(n - 1);
                (k, k)
            } else {
                (first, last)
            };
            return Self {
                moving: false,
                forward: true,
                first,
                last,
                gain: None,
                loss: t0,
            };
        }
        let mut w = Self {
            moving: true,
            forward: inv > R::ZERO,
            first: 0,
            last: 0,
            gain: None,
            loss: t0,
        };
        // The first cell (in ray order) not yet left at t0; then the cells entered by t0.
        let (mut lo, mut hi) = (0u32, n);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if w.loss_of(lattice, ray, a, mid) < t0 {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let mut first = lo.min(n - 1);
        while first > 0 && !(w.loss_of(lattice, ray, a, first - 1) < t0) {
            first -= 1;
        }
        let mut last = first;
        while last + 1 < n
            && w.gain_of(lattice, ray, a, last + 1)
                .is_some_and(|g| g <= t0)
        {
            last += 1;
        }
        w.first = first;
        w.last = last;
        w.gain = w.gain_of(lattice, ray, a, last + 1);
        w.loss = w.loss_of(lattice, ray, a, first);
        w
    }

    /// The cell of ray-order position `r`.
    fn cell_of(&self, r: u32, n: u32) -> u32 {
        if self.forward { r } else { n - 1 - r }
    }

    /// The range of cell numbers.
    fn cells(&self, n: u32) -> (u32, u32) {
        if !self.moving || self.forward {
            (self.first, self.last)
        } else {
            (n - 1 - self.last, n - 1 - self.first)
        }
    }

    /// Where the ray crosses plane `k`, computed as the slab test computes it.
    fn crossing(lattice: &Lattice<R>, ray: &RayBox<R>, a: usize, k: u32) -> R {
        (lattice.plane(a, k) - ray.origin.axis(a)) * ray.inv.axis(a)
    }

    /// The plane between ray-order positions `r - 1` and `r`.
    fn plane_before(&self, n: u32, r: u32) -> u32 {
        if self.forward { r } else { n - r }
    }

    /// When ray-order cell `r` enters the range (`None` past the last cell).
    fn gain_of(&self, lattice: &Lattice<R>, ray: &RayBox<R>, a: usize, r: u32) -> Option<R> {
        let n = lattice.n[a];
        (r < n).then(|| {
            let t = Self::crossing(lattice, ray, a, self.plane_before(n, r));
            widen_down(widen_down(t))
        })
    }

    /// When ray-order cell `r` leaves the range.
    fn loss_of(&self, lattice: &Lattice<R>, ray: &RayBox<R>, a: usize, r: u32) -> R {
        let n = lattice.n[a];
        let t = Self::crossing(lattice, ray, a, self.plane_before(n, r + 1));
        widen_up(widen_up(t))
    }
}

/// What visiting a cell needs.
struct Walk<'g, 'a, R> {
    grid: &'g Grid<'a, R>,
    lattice: &'g Lattice<R>,
    ray: &'g RayBox<R>,
    mailbox: [u32; MAILBOX],
    next_mail: usize,
}

impl<R: Real> Walk<'_, '_, R> {
    /// Offers the primitives of `cell` if the ray's widened interval meets its box before
    /// `cull`.
    #[inline]
    fn cell(
        &mut self,
        cell: [u32; 3],
        cull: &mut R,
        visit: &mut impl FnMut(u32) -> Visit<R>,
    ) -> ControlFlow<()> {
        let c = self.lattice.cell_index(cell);
        let (Some(&start), Some(&end)) = (self.grid.cells.get(c), self.grid.cells.get(c + 1))
        else {
            return ControlFlow::Continue(());
        };
        if start >= end {
            return ControlFlow::Continue(());
        }
        // The axes the ray does not move along were settled by the walk's ranges: the
        // cell's box spans the grid on them (a fixed-point `0 * inf` is 0, not NaN, and
        // would refuse a ray lying in the cell's upper face plane).
        let mut b = self.lattice.cell_box(cell);
        for a in 0..3 {
            if !self.ray.inv.axis(a).is_finite() {
                b.min = with_axis(b.min, a, self.grid.bounds.min.axis(a));
                b.max = with_axis(b.max, a, self.grid.bounds.max.axis(a));
            }
        }
        if self.ray.interval(&b, R::ZERO, *cull).is_none() {
            return ControlFlow::Continue(());
        }
        let run = self
            .grid
            .indices
            .get(start as usize..end as usize)
            .unwrap_or(&[]);
        for &i in run {
            if self.mailbox.contains(&i) {
                continue;
            }
            self.mailbox[self.next_mail] = i;
            self.next_mail = (self.next_mail + 1) % MAILBOX;
            *cull = visit(i)?;
        }
        ControlFlow::Continue(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(c: f64, s: f64) -> Option<Aabb<f64>> {
        Some(Aabb::new(
            Vec3::new(c, c, c),
            Vec3::new(c + s, c + s, c + s),
        ))
    }

    /// The fronts of `cells` and `indices` cut to `plan`'s exact lengths; a plan larger
    /// than the buffers fails the test instead of building something smaller.
    fn fit<'a>(
        plan: &GridPlan,
        cells: &'a mut [u32],
        indices: &'a mut [u32],
    ) -> (&'a mut [u32], &'a mut [u32]) {
        assert!(
            plan.cells_len <= cells.len() && plan.indices_len <= indices.len(),
            "{plan:?} needs more than {} cells and {} indices",
            cells.len(),
            indices.len()
        );
        (
            &mut cells[..plan.cells_len],
            &mut indices[..plan.indices_len],
        )
    }

    fn built<'a>(
        boxes: &[Option<Aabb<f64>>],
        cells: &'a mut [u32],
        indices: &'a mut [u32],
    ) -> (GridPlan, Grid<'a, f64>) {
        let plan = Grid::plan(boxes).unwrap();
        let (cells, indices) = fit(&plan, cells, indices);
        (plan, Grid::build(boxes, &plan, cells, indices).unwrap())
    }

    #[test]
    fn plan_sizes_are_exact() {
        let boxes: [_; 50] = core::array::from_fn(|k| unit(k as f64 * 0.3, 0.5));
        let (mut cells, mut indices) = ([0u32; 256], [0u32; 128]);
        let (plan, grid) = built(&boxes, &mut cells, &mut indices);
        assert_eq!(grid.cells.len(), plan.cells_len);
        assert_eq!(grid.indices.len(), plan.indices_len);
        assert_eq!(*grid.cells.last().unwrap() as usize, plan.indices_len);
        assert!(plan.indices_len >= 50);
        grid.validate(50).unwrap();
        // One buffer short is refused with the size needed.
        let (mut cells, mut indices) = ([0u32; 256], [0u32; 128]);
        let (cells, indices) = fit(&plan, &mut cells, &mut indices);
        let short = indices.len() - 1;
        assert_eq!(
            Grid::build(&boxes, &plan, cells, &mut indices[..short]),
            Err(BuildError::BufferTooSmall {
                what: "index",
                needed: plan.indices_len
            })
        );
    }

    #[test]
    fn resolution_follows_density_and_flatness() {
        let cube = resolution([1.0, 1.0, 1.0], 1000, 4.0);
        assert_eq!(cube, [16, 16, 16]);
        let flat = resolution([1.0, 1.0, 1e-12], 100, 4.0);
        assert_eq!(flat, [20, 20, 1]);
        assert_eq!(resolution([0.0, 0.0, 0.0], 10, 4.0), [1, 1, 1]);
        assert_eq!(
            resolution([1e9, 1.0, 1.0], 1_000_000, 1e6)[0],
            MAX_RESOLUTION
        );
        let denser = resolution([1.0, 1.0, 1.0], 1000, 32.0);
        assert!(denser[0] > cube[0]);
    }

    #[test]
    fn nothing_bounded_is_an_empty_grid() {
        let boxes: [Option<Aabb<f64>>; 2] = [None, None];
        let (mut cells, mut indices) = ([0u32; 1], [0u32; 0]);
        let (plan, grid) = built(&boxes, &mut cells, &mut indices);
        assert_eq!((plan.cells_len, plan.indices_len), (1, 0));
        grid.validate(2).unwrap();
        assert_eq!(grid.memory(), 4);
    }

    #[test]
    fn validate_refuses_corrupt_grids() {
        let boxes: [_; 20] = core::array::from_fn(|k| unit(k as f64, 1.5));
        let (mut cells, mut indices) = ([0u32; 128], [0u32; 128]);
        let (_, grid) = built(&boxes, &mut cells, &mut indices);
        grid.validate(20).unwrap();
        assert!(grid.validate(19).is_err(), "an index out of range");
        let mut g = grid;
        g.resolution[0] += 1;
        assert!(g.validate(20).is_err(), "resolution and cells disagree");
        let mut g = grid;
        g.cells = &grid.cells[..grid.cells.len() - 1];
        assert!(g.validate(20).is_err(), "a short cell array");
        let mut g = grid;
        g.indices = &grid.indices[..grid.indices.len() - 1];
        assert!(g.validate(20).is_err(), "a run past the indices");
        let mut copy = [0u32; 128];
        let cells = &mut copy[..grid.cells.len()];
        cells.copy_from_slice(grid.cells);
        let last = cells.len() - 2;
        cells.swap(1, last);
        let mut g = grid;
        g.cells = cells;
        assert!(g.validate(20).is_err(), "runs out of order");
        let mut g = grid;
        g.resolution = [MAX_RESOLUTION + 1, 1, 1];
        assert!(g.validate(20).is_err(), "too many cells");
        let mut g = grid;
        g.bounds.min.x = f64::NAN;
        assert!(g.validate(20).is_err(), "a NaN box");
    }

    #[test]
    fn density_trades_cells_for_references() {
        let boxes: [_; 200] = core::array::from_fn(|k| unit((k * 37 % 101) as f64 * 0.1, 0.3));
        let mut last = (0, 0);
        for density in [0.25, 1.0, 4.0, 16.0, 64.0] {
            let plan = Grid::plan_with_density(&boxes, density).unwrap();
            let (mut cells, mut indices) = ([0u32; 12_288], [0u32; 1152]);
            let (cells, indices) = fit(&plan, &mut cells, &mut indices);
            let grid = Grid::build_with_density(&boxes, density, cells, indices).unwrap();
            grid.validate(boxes.len()).unwrap();
            assert_eq!(grid.resolution, plan.resolution);
            assert!(
                plan.cells_len > last.0 && plan.indices_len >= last.1,
                "{plan:?}"
            );
            last = (plan.cells_len, plan.indices_len);
        }
    }

    #[test]
    fn builds_are_deterministic() {
        let boxes: [_; 30] = core::array::from_fn(|k| unit((k * 7 % 11) as f64, 0.7));
        let (mut cells, mut indices) = ([0u32; 128], [0u32; 128]);
        let (mut cells2, mut indices2) = ([0u32; 128], [0u32; 128]);
        assert_eq!(
            built(&boxes, &mut cells, &mut indices).1,
            built(&boxes, &mut cells2, &mut indices2).1
        );
    }

    /// The primitives a traversal offers (each once, in order), culling to `cull(i)` after
    /// each. The hand-built grids below hold at most four.
    fn offered<R: Real>(
        grid: &Grid<'_, R>,
        ray: &crate::Ray<R>,
        mut cull: impl FnMut(u32) -> R,
    ) -> heapless::Vec<u32, 4> {
        let mut seen = heapless::Vec::new();
        let _ = grid.traverse(&RayBox::new(ray), R::from_f64(1e9), |i| {
            if !seen.contains(&i) {
                seen.push(i).expect("more primitives than the grid holds");
            }
            ControlFlow::Continue(cull(i))
        });
        seen.sort_unstable();
        seen
    }

    fn v<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
        Vec3::new(R::from_f64(x), R::from_f64(y), R::from_f64(z))
    }

    /// Cells `[0, 1]` and `[1, 2]` along x (and y for `ny == 2`), cell `k` listing `k`.
    fn hand_built<R: Real>(ny: u32) -> Grid<'static, R> {
        static CELLS: [u32; 5] = [0, 1, 2, 3, 4];
        static INDICES: [u32; 4] = [0, 1, 2, 3];
        let count = 2 * ny as usize;
        Grid::new(
            Aabb::new(v(0.0, 0.0, 0.0), v(2.0, ny as f64, 1.0)),
            [2, ny, 1],
            &CELLS[..=count],
            &INDICES[..count],
        )
    }

    #[test]
    fn a_box_on_a_cell_plane_is_in_both_cells() {
        let lattice = Lattice::new(
            &Aabb::new(v::<f64>(0.0, 0.0, 0.0), v(4.0, 4.0, 4.0)),
            [4; 3],
        );
        assert_eq!(lattice.cells_meeting(0, 2.0, 2.0), (1, 2));
        assert_eq!(lattice.cells_meeting(0, 0.0, 0.0), (0, 0));
        assert_eq!(lattice.cells_meeting(0, 4.0, 4.0), (3, 3));
        assert_eq!(lattice.cells_meeting(0, 1.5, 3.0), (1, 3));
        assert_eq!(lattice.cells_meeting(0, 5.0, 6.0), (4, 3), "none");
    }

    #[test]
    fn rays_in_cell_planes_visit_both_sides() {
        fn check<R: Real>() {
            let grid = hand_built::<R>(1);
            let never = |_| R::from_f64(1e9);
            // In the plane x = 1, along y, from outside and from inside.
            for o in [v(1.0, -1.0, 0.5), v(1.0, 0.5, 0.5)] {
                assert_eq!(
                    offered(&grid, &crate::Ray::new(o, v(0.0, 1.0, 0.0)), never),
                    [0, 1]
                );
            }
            // Along the grid's faces z = 0 and z = 1, and along x in the plane y = 0. (In
            // fixed point `0 * inf` is 0, so the slab test puts a ray in a box's upper face
            // plane outside it: padded boxes never end at a real hit.)
            for z in [0.0, 1.0] {
                if z == 1.0 && R::NAME.starts_with('Q') {
                    continue;
                }
                let r = crate::Ray::new(v(-1.0, 0.5, z), v(1.0, 0.0, 0.0));
                assert_eq!(offered(&grid, &r, never), [0, 1], "z = {z}");
            }
            let r = crate::Ray::new(v(3.0, 0.0, 0.5), v(-1.0, 0.0, 0.0));
            assert_eq!(offered(&grid, &r, never), [0, 1]);
            // Through the corner shared by four cells, both diagonals and both ways.
            let grid = hand_built::<R>(2);
            for (o, d) in [
                (v(-1.0, -1.0, 0.5), v(1.0, 1.0, 0.0)),
                (v(3.0, 3.0, 0.5), v(-1.0, -1.0, 0.0)),
                (v(-1.0, 3.0, 0.5), v(1.0, -1.0, 0.0)),
                (v(1.0, 1.0, 0.5), v(1.0, 1.0, 0.0)),
            ] {
                let seen = offered(&grid, &crate::Ray::new(o, d), never);
                assert_eq!(seen, [0, 1, 2, 3], "{o:?} {d:?}");
            }
        }
        check::<f64>();
        check::<f32>();
        check::<crate::num::Q16_16>();
    }

    #[test]
    fn a_cull_at_the_true_crossing_still_reaches_the_next_cell() {
        // The computed crossing of x = 1 may round up past the exact one; culling to the
        // exact one (rounded down) must not stop the walk before cell 1.
        let grid = hand_built::<f32>(1);
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let o = v::<f32>(-3.0 * next(), next(), next());
            let d = v::<f32>(0.1 + next(), next() - 0.5, next() - 0.5);
            let exact = (1.0 - o.x as f64) / d.x as f64;
            let mut down = exact as f32;
            if down as f64 > exact {
                down = f32::from_bits(down.to_bits() - 1);
            }
            let ray = crate::Ray::new(o, d);
            let seen = offered(&grid, &ray, |_| down);
            let y = o.y as f64 + exact * d.y as f64;
            let z = o.z as f64 + exact * d.z as f64;
            if (0.0..=1.0).contains(&y) && (0.0..=1.0).contains(&z) {
                assert_eq!(seen, [0, 1], "{ray:?}");
            }
        }
    }
}
