//! # 19 kd-trees
//!
//! "The kd-tree is a simplification of the BSP tree": its planes are axis-aligned, so a
//! ray crosses one with a subtraction and a multiplication, and "kd-trees don't suffer
//! from the mathematical slowdowns of BSPs". `core/src/accel/kd.rs` places each plane by
//! the surface area heuristic (32 bins on each axis), sends an object that straddles a plane
//! to both sides, and walks the leaves front to back, stopping at the first leaf that ends
//! beyond the nearest hit (early exit: the far side of the tree is never touched).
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
//! Run: `cargo run --release --example 19-kd-tree`

#[path = "common/mod.rs"]
mod common;

use cardray::accel::AccelKind;
use common::Res;

fn main() -> Res {
    common::cost::compare("19-kd-tree", AccelKind::Kd)?;
    Ok(())
}
