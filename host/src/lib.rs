//! The host side of cardray: everything the `no_std` core leaves out.
//!
//! - [`scene_file`] reads minray contest headers (`.h`) and cardray TOML scenes (`.toml`)
//!   into a scene, with error messages that name the file, line and field.
//!   TOML scenes with `model = "phong"` are the lecture renderer's worlds.
//! - [`output`] writes what the core renders: PPM (streamed) and PNG, atomically.
//! - [`parallel`] renders rows on every core and delivers them in order (same bytes for
//!   any thread count).
//!
//! - [`bake`] turns a scene file into Rust source (statics) for firmware.
//! - [`analyze`] reports what a scene needs and what firmware can drop (`cardray analyze`).
//! - [`chart`] measures speed against accuracy per number format and maths (`cardray chart`).
//!
//! The `cardray` command (`src/main.rs`) ties them together.

pub mod analyze;
pub mod bake;
pub mod chart;
pub mod output;
pub mod parallel;
pub mod scene_file;
pub mod shape_kinds;
