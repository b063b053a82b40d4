//! # 18 BSP trees
//!
//! "The BSP tree partitions the scene into objects in front of, on, and behind a tree of
//! planes. When you fire a ray into the scene, you test all near-side objects before testing
//! far-side objects." `core/src/accel/bsp.rs` takes planes of any orientation: at each node
//! it tries planes through the quartiles of the objects' centres on each axis and through
//! some objects' own planes (triangles, polygons), and keeps the cheapest by a
//! surface-area cost; an object on both sides goes to both. The lecture's problems show:
//! the choice of planes is not obvious, and each step is a dot product and a division per
//! ray, with a margin for its rounding so that no object is skipped.
//!
//! Every structure gives the same answer as testing every object, to the bit: it only
//! decides which objects a ray *may* meet; each object's own test decides the hit, and ties
//! go to the lower index as in linear search (`core/src/accel/mod.rs` says why the boxes'
//! margins make that exact). The example casts one ray a pixel at 1,800 objects (1,200
//! spheres, 600 triangles and a floor plane, which has no box and is tested by every ray)
//! and draws the primitive tests each ray made: left linear search, middle the structure
//! on the same scale, right the structure on a scale of 16. It prints tests a ray, build
//! time and bytes a primitive, and checks the answers are the same.
//!
//! Run: `cargo run --release --example 18-bsp`

#[path = "common/mod.rs"]
mod common;

use cardray::accel::AccelKind;
use common::Res;

fn main() -> Res {
    common::cost::compare("18-bsp", AccelKind::Bsp)?;
    Ok(())
}
