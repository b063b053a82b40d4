//! Where methods fail: the stability suite, one module per failure mode.
//!
//! Ten numerical failure modes of ray tracing. For each, the *naive* method (the textbook
//! formula, written out in a few lines) is shown failing, and cardray's *default* method (the
//! crate's own code) is shown holding, each with a measured figure asserted with a margin.
//! `docs/stability.md` explains every case with its table.
//!
//! Figures measured 2026-12-12 (x86_64; f32 and f64 are IEEE, the fixed-point formats
//! integer-only, and nothing depends on the platform's maths library: the same on every
//! target). The long sweeps are `#[ignore]`d; `print_tables` prints every table again:
//! `CARGO_TARGET_DIR=target-stability cargo test -p cardray-core --test stability --
//! --ignored --nocapture`.

#[path = "../common/mod.rs"]
mod common;
mod helpers;

mod acne;
mod far_sphere;
mod fixed_range;
mod grazing;
mod parallel;
mod point_in_polygon;
mod refraction;
mod small_root;
mod transforms;
mod walls;

/// The tables of `docs/stability.md`, in its order.
#[test]
#[ignore]
fn print_tables() {
    far_sphere::print_table();
    small_root::print_table();
    acne::print_table();
    grazing::print_table();
    parallel::print_table();
    point_in_polygon::print_table();
    transforms::print_table();
    fixed_range::print_table();
    walls::print_table();
    refraction::print_table();
}
