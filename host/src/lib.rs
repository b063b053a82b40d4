//! The host side of cardray: everything the `no_std` core leaves out, tied together by the
//! `cardray` command (`src/main.rs`).
//!
//! - [`scene_file`] reads minray contest headers (`.h`) and cardray TOML scenes (`.toml`);
//!   [`shape_kinds`] is the one table of the lecture renderer's primitives.
//! - [`formats`] turns `--real` and `--math` into the core's number types.
//! - [`render`] renders a loaded scene of either renderer in any of them; [`parallel`]
//!   renders rows on every core (with a [`progress`] bar on a terminal), [`output`] writes
//!   pictures and other files atomically.
//! - [`band`] renders and reads band files (rows of a picture rendered apart, on other
//!   machines), and [`merge`] puts them back together into the whole render's bytes.
//! - [`guard`] counts what a render costs before it starts; [`plan`] turns that into
//!   core-hours and bands (`cardray plan`).
//! - [`obj`] reads Wavefront OBJ meshes (`shape = "mesh"`, `cardray bench-rays`), and
//!   [`bench_rays`] times camera and shadow rays at one, as the Embree anchor does.
//! - [`accel`] builds acceleration structures into owned arrays and picks one for `auto`.
//! - [`bake`] turns a scene file into Rust source (statics) for firmware.
//! - [`explain`] prints the ray tree of one pixel (`cardray explain`), as text or JSON.
//! - [`analyze`] reports what a scene needs and what firmware can drop (`cardray analyze`).
//! - [`chart`] measures speed against accuracy per number format and maths (`cardray chart`),
//!   on the host and with [`qemu`] on emulated boards.
//! - [`playground`] serves the page that renders minray scenes in a browser (`cardray
//!   playground`, `examples/web/`).
//!
//! Feature `cli` (the default) is everything the command needs. Without it the library is
//! the scene readers ([`scene_file`], with their `file:line` errors), [`formats`], [`accel`],
//! [`obj`] and [`shape_kinds`]: what the playground's WebAssembly module
//! (`examples/web/wasm/`) compiles for `wasm32-unknown-unknown`.

pub mod accel;
#[cfg(feature = "cli")]
pub mod analyze;
#[cfg(feature = "cli")]
pub mod bake;
#[cfg(feature = "cli")]
pub mod band;
#[cfg(feature = "cli")]
pub mod bench_rays;
#[cfg(feature = "cli")]
pub mod chart;
pub mod explain;
pub mod formats;
#[cfg(feature = "cli")]
pub mod guard;
#[cfg(feature = "cli")]
pub mod merge;
pub mod minray_settings;
pub mod obj;
#[cfg(feature = "cli")]
pub mod output;
#[cfg(feature = "cli")]
pub mod parallel;
#[cfg(feature = "cli")]
pub mod plan;
#[cfg(feature = "cli")]
pub mod playground;
#[cfg(feature = "cli")]
pub mod progress;
#[cfg(feature = "cli")]
pub mod qemu;
#[cfg(feature = "cli")]
pub mod render;
pub mod scene_file;
pub mod shape_kinds;
