//! # 20 Bounding interval hierarchies
//!
//! "The Bounding Interval Hierarchy subdivides space around the volumes of objects and
//! shrinks each volume to remove unused space. Think of this as a best-fit kd-tree."
//! Wächter and Keller (2006): each node splits on one axis, but stores *two* planes, the
//! left child's maximum and the right child's minimum, so children may overlap or leave a
//! gap the ray skips. The objects are only partitioned, never copied (exactly one index each).
//! "Can be built dynamically as each ray is fired into the scene": `core/src/accel/bih.rs`
//! also has `LazyBih`, which splits a node the first time a ray reaches it, from a fixed
//! node pool shared by every thread (a node being split, or a full pool, is simply tested
//! as one leaf: slower, never wrong). This example uses the eager build.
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
//! Run: `cargo run --release --example 20-bih`

#[path = "common/mod.rs"]
mod common;

use cardray::accel::AccelKind;
use common::Res;

fn main() -> Res {
    common::cost::compare("20-bih", AccelKind::Bih)?;
    Ok(())
}
