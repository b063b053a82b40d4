//! # 16 Bounding volumes in hierarchy: the BVH
//!
//! "Hierarchies of bounding volumes allow early discarding of rays that won't hit large
//! parts of the scene." A bounding volume hierarchy puts boxes in boxes: the root holds
//! everything, each node two children, each leaf a few objects. A ray that misses a box
//! skips all of it. `core/src/accel/bvh.rs` builds it top down by the *surface area
//! heuristic* (binned into 12 buckets along the longest axis: the split that minimises
//! "area of each side times the objects in it", the chance a random ray meets a side times
//! what it then costs), and answers the lecture's "con" (without ordering you still test
//! every object in a volume you hit) with ordered traversal: the nearer child first, and a
//! child the ray enters only beyond the nearest hit found so far is skipped.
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
//! Run: `cargo run --release --example 16-bvh`

#[path = "common/mod.rs"]
mod common;

use cardray::accel::AccelKind;
use common::Res;

fn main() -> Res {
    common::cost::compare("16-bvh", AccelKind::Bvh)?;
    Ok(())
}
