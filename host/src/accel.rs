//! Acceleration structures on the host: the core's builders run into `Vec`s this module
//! owns ([`Built`]), and `--accel auto` chooses one by a cost model ([`Choice`]).
//!
//! The core builds into buffers its caller provides; here the caller is the heap. A
//! [`Built`] lends the core's [`Accel`] (which borrows its arrays) for as long as it lives.

use std::time::{Duration, Instant};

use cardray::Real;
use cardray::Vec3;
use cardray::accel::{self, Accel, AccelKind, BuildError, Structure};
use cardray::geom::Aabb;

/// `--accel` and `[render] accel`: a structure, or `auto`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Choice {
    /// Let [`Choice::resolve`] pick.
    #[default]
    Auto,
    /// This structure.
    Kind(AccelKind),
}

/// Below this many bounded primitives `auto` keeps linear search: the measured crossover
/// (`docs/acceleration.md`) where a structure's traversal costs as much as the tests it
/// saves.
pub const AUTO_MIN_PRIMITIVES: usize = 8;

impl Choice {
    /// Every name `--accel` takes, `auto` first.
    pub const NAMES: [&'static str; 7] = ["auto", "none", "bvh", "grid", "bsp", "kd", "bih"];

    /// The choice a name spells.
    pub fn from_name(name: &str) -> Option<Self> {
        if name == "auto" {
            return Some(Self::Auto);
        }
        AccelKind::from_name(name).map(Self::Kind)
    }

    /// The name, as `--accel` spells it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Kind(k) => k.name(),
        }
    }

    /// The structure to build over `bounded` primitives with boxes (the rest unbounded).
    ///
    /// `auto`'s cost model: with `n` bounded primitives linear search costs `n` tests a
    /// ray, a BVH about `2 log2 n` node visits and a few tests; below
    /// [`AUTO_MIN_PRIMITIVES`] the structure cannot win and `none` is kept (model no more
    /// than a scene needs). Otherwise the BVH: of the six it has the best measured cost
    /// per ray over every scene kind here (docs/acceleration.md), builds in `O(n log n)`
    /// and needs the least memory after BIH.
    pub fn resolve(self, bounded: usize) -> AccelKind {
        match self {
            Self::Kind(k) => k,
            Self::Auto if bounded < AUTO_MIN_PRIMITIVES => AccelKind::None,
            Self::Auto => AccelKind::Bvh,
        }
    }
}

/// A built structure and the arrays it borrows.
#[derive(Debug)]
pub struct Built<R> {
    storage: Storage<R>,
    unbounded: Vec<u32>,
    /// How long the build took.
    pub build_time: Duration,
}

#[derive(Debug)]
enum Storage<R> {
    None,
    Bvh {
        nodes: Vec<accel::BvhNode<R>>,
        indices: Vec<u32>,
    },
    Grid {
        cells: Vec<u32>,
        indices: Vec<u32>,
        bounds: Aabb<R>,
        resolution: [u32; 3],
    },
    Kd {
        nodes: Vec<accel::KdNode<R>>,
        indices: Vec<u32>,
        bounds: Aabb<R>,
    },
    Bsp {
        nodes: Vec<accel::BspNode<R>>,
        indices: Vec<u32>,
        bounds: Aabb<R>,
    },
    Bih {
        nodes: Vec<accel::BihNode<R>>,
        indices: Vec<u32>,
        bounds: Aabb<R>,
    },
}

impl<R: Real> Built<R> {
    /// Linear search: nothing to build.
    pub fn none() -> Self {
        Self {
            storage: Storage::None,
            unbounded: Vec::new(),
            build_time: Duration::ZERO,
        }
    }

    /// Builds `kind` over primitives with these boxes (`None`: unbounded, tested by every
    /// ray).
    pub fn build(kind: AccelKind, boxes: &[Option<Aabb<R>>]) -> Result<Self, BuildError> {
        let started = Instant::now();
        let mut unbounded = vec![0; boxes.len()];
        let n = accel::unbounded_into(boxes, &mut unbounded)
            .map(<[u32]>::len)
            .unwrap_or(0);
        unbounded.truncate(n);
        let storage = match kind {
            AccelKind::None => return Ok(Self::none()),
            AccelKind::Bvh => {
                let (n_nodes, n_indices) = accel::Bvh::<R>::capacity(boxes.len());
                let mut nodes = vec![accel::BvhNode::new(Aabb::point(Vec3::ZERO), 0, 0); n_nodes];
                let mut indices = vec![0; n_indices];
                let (used_nodes, used_indices) = {
                    let bvh = accel::Bvh::build(boxes, &mut nodes, &mut indices)?;
                    (bvh.nodes.len(), bvh.indices.len())
                };
                nodes.truncate(used_nodes);
                indices.truncate(used_indices);
                Storage::Bvh { nodes, indices }
            }
            AccelKind::Grid => Self::grid_storage(boxes, None)?,
            AccelKind::Kd => {
                let bounded = boxes.iter().flatten().count();
                let mut scratch = vec![0; accel::KdTree::<R>::scratch_len(bounded)];
                let cap = accel::KdTree::<R>::plan(boxes, &mut scratch)?;
                let mut nodes = vec![accel::KdNode::leaf(0, 0); cap.nodes];
                let mut indices = vec![0; cap.indices];
                let (used_nodes, used_indices, bounds) = {
                    let kd = accel::KdTree::build(boxes, &mut nodes, &mut indices, &mut scratch)?;
                    (kd.nodes.len(), kd.indices.len(), kd.bounds)
                };
                nodes.truncate(used_nodes);
                indices.truncate(used_indices);
                Storage::Kd {
                    nodes,
                    indices,
                    bounds,
                }
            }
            AccelKind::Bsp => {
                let (n_nodes, n_indices) = accel::Bsp::<R>::capacity(boxes.len());
                let mut nodes = vec![accel::BspNode::new(Vec3::ZERO, R::ZERO, 0, 0); n_nodes];
                let mut indices = vec![0; n_indices];
                let (used_nodes, used_indices, bounds) = {
                    let bsp = accel::Bsp::build(boxes, &[], &mut nodes, &mut indices)?;
                    (bsp.nodes.len(), bsp.indices.len(), bsp.bounds)
                };
                nodes.truncate(used_nodes);
                // The listed indices come first; the rest was the builder's scratch.
                indices.truncate(used_indices);
                Storage::Bsp {
                    nodes,
                    indices,
                    bounds,
                }
            }
            AccelKind::Bih => {
                let (n_nodes, n_indices) = accel::Bih::<R>::capacity(boxes.len());
                let mut nodes = vec![accel::BihNode::new([R::ZERO; 2], 0, 0); n_nodes];
                let mut indices = vec![0; n_indices];
                let (used_nodes, used_indices, bounds) = {
                    let bih = accel::Bih::build(boxes, &mut nodes, &mut indices)?;
                    (bih.nodes.len(), bih.indices.len(), bih.bounds)
                };
                nodes.truncate(used_nodes);
                indices.truncate(used_indices);
                Storage::Bih {
                    nodes,
                    indices,
                    bounds,
                }
            }
        };
        Ok(Self {
            storage,
            unbounded,
            build_time: started.elapsed(),
        })
    }

    /// A uniform grid with about `density` cells a primitive (the core's default when
    /// `None`): the cell-size trade-off of `docs/acceleration.md`.
    pub fn grid(boxes: &[Option<Aabb<R>>], density: Option<f64>) -> Result<Self, BuildError> {
        let started = Instant::now();
        let mut built = Self::build(AccelKind::None, boxes)?;
        built.storage = Self::grid_storage(boxes, density)?;
        let mut unbounded = vec![0; boxes.len()];
        let n = accel::unbounded_into(boxes, &mut unbounded)
            .map(<[u32]>::len)
            .unwrap_or(0);
        unbounded.truncate(n);
        built.unbounded = unbounded;
        built.build_time = started.elapsed();
        Ok(built)
    }

    fn grid_storage(
        boxes: &[Option<Aabb<R>>],
        density: Option<f64>,
    ) -> Result<Storage<R>, BuildError> {
        let plan = match density {
            Some(d) => accel::Grid::<R>::plan_with_density(boxes, d)?,
            None => accel::Grid::<R>::plan(boxes)?,
        };
        let mut cells = vec![0; plan.cells_len];
        let mut indices = vec![0; plan.indices_len];
        let (bounds, resolution) = {
            let grid = accel::Grid::build(boxes, &plan, &mut cells, &mut indices)?;
            (grid.bounds, grid.resolution)
        };
        Ok(Storage::Grid {
            cells,
            indices,
            bounds,
            resolution,
        })
    }

    /// The core's view of the structure.
    pub fn accel(&self) -> Accel<'_, R> {
        let structure = match &self.storage {
            Storage::None => return Accel::NONE,
            Storage::Bvh { nodes, indices } => Structure::Bvh(accel::Bvh::new(nodes, indices)),
            Storage::Grid {
                cells,
                indices,
                bounds,
                resolution,
            } => Structure::Grid(accel::Grid::new(*bounds, *resolution, cells, indices)),
            Storage::Kd {
                nodes,
                indices,
                bounds,
            } => Structure::Kd(accel::KdTree::new(*bounds, nodes, indices)),
            Storage::Bsp {
                nodes,
                indices,
                bounds,
            } => Structure::Bsp(accel::Bsp::new(nodes, indices, *bounds)),
            Storage::Bih {
                nodes,
                indices,
                bounds,
            } => Structure::Bih(accel::Bih::new(nodes, indices, *bounds)),
        };
        Accel::new(structure, &self.unbounded)
    }

    /// The kind built.
    pub fn kind(&self) -> AccelKind {
        match self.storage {
            Storage::None => AccelKind::None,
            Storage::Bvh { .. } => AccelKind::Bvh,
            Storage::Grid { .. } => AccelKind::Grid,
            Storage::Kd { .. } => AccelKind::Kd,
            Storage::Bsp { .. } => AccelKind::Bsp,
            Storage::Bih { .. } => AccelKind::Bih,
        }
    }

    /// Bytes of nodes and indices (the unbounded list included).
    pub fn memory(&self) -> usize {
        self.accel().structure.memory() + self.unbounded.len() * size_of::<u32>()
    }
}
