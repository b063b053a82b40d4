//! # 17 Subdivision of space: the uniform grid
//!
//! "Split space into cells and list in each cell every object in the scene that overlaps
//! that cell." `core/src/accel/grid.rs` chooses the cells by a density heuristic (about
//! four cells an object, shaped like the scene's box) and walks the ray through them in
//! order with a 3D-DDA (Amanatides and Woo, 1987): from cell to cell across whichever face
//! comes first. "Pro: the ray can skip empty cells"; an object in several cells is tested
//! once per ray (a small mailbox), and the walk stops only when the next cell starts beyond
//! the nearest hit (a hit found in one cell may lie in a later one). "Con: depending on cell
//! size...": `docs/acceleration.md` charts the trade-off.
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
//! Run: `cargo run --release --example 17-grid`

#[path = "common/mod.rs"]
mod common;

use cardray::accel::AccelKind;
use common::Res;

fn main() -> Res {
    common::cost::compare("17-grid", AccelKind::Grid)?;
    Ok(())
}
