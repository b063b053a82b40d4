//! The host side of cardray: everything the `no_std` core leaves out.
//!
//! - [`scene_file`] reads minray contest headers (`.h`) and cardray TOML scenes (`.toml`)
//!   into a scene, with error messages that name the file, line and field.
//! - [`output`] writes what the core renders: PPM (streamed) and PNG, atomically.
//!
//! The `cardray` command (`src/main.rs`) ties them together.

pub mod output;
pub mod scene_file;
