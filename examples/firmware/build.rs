//! Picks the board's memory map from the target, and bakes the scene into Rust source.
//!
//! The scene and its settings come from environment variables, read at build time:
//!
//! | variable | meaning | default |
//! |---|---|---|
//! | `CARDRAY_SCENE` | scene file (`.h` or `.toml`); relative paths are from the repository root | `examples/scenes/minray.h` |
//! | `CARDRAY_SIZE` | picture side N (N x N) | the scene's `SIZE` |
//! | `CARDRAY_DEPTH` | recursion depth | the scene's `DEPTH` |
//! | `CARDRAY_REAL` | `f32` or `f64` | `f32` |
//! | `CARDRAY_VARIANT` | `card` or `listing` | the scene's, else `listing` |
//!
//! The bake is `cardray_host::bake`, called as a library: the same code as `cardray bake`,
//! and the same scene reader and conversions as `cardray render`.

use std::env;
use std::path::{Path, PathBuf};

use cardray::MinrayVariant;
use cardray_host::bake::{BakeOptions, BakeReal, bake};

/// The QEMU board each target runs on, and its memory map in `memory/`.
fn board(target: &str) -> Option<&'static str> {
    match target {
        "thumbv6m-none-eabi" => Some("microbit"),
        "thumbv7m-none-eabi" => Some("lm3s6965evb"),
        "thumbv7em-none-eabihf" => Some("mps2-an386"),
        "riscv32imac-unknown-none-elf" => Some("virt"),
        _ => None,
    }
}

fn main() {
    if let Err(message) = run() {
        eprintln!("cardray-firmware build: {message}");
        std::process::exit(1);
    }
}

fn var(name: &str) -> Option<String> {
    println!("cargo:rerun-if-env-changed={name}");
    env::var(name).ok().filter(|v| !v.is_empty())
}

fn number(name: &str) -> Result<Option<u32>, String> {
    var(name)
        .map(|v| v.parse().map_err(|e| format!("{name}={v}: {e}")))
        .transpose()
}

fn run() -> Result<(), String> {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    let out = PathBuf::from(env::var("OUT_DIR").map_err(|e| e.to_string())?);
    let target = env::var("TARGET").map_err(|e| e.to_string())?;
    println!("cargo:rerun-if-changed=build.rs");

    // The memory map, and the runtime crate's linker script.
    let board = board(&target).ok_or_else(|| {
        format!(
            "no board for target {target}: build with --target thumbv6m-none-eabi, \
             thumbv7m-none-eabi, thumbv7em-none-eabihf or riscv32imac-unknown-none-elf"
        )
    })?;
    let memory = manifest.join("memory").join(format!("{board}.x"));
    std::fs::copy(&memory, out.join("memory.x"))
        .map_err(|e| format!("{}: {e}", memory.display()))?;
    println!("cargo:rerun-if-changed={}", memory.display());
    let device = manifest.join("memory/device.x");
    std::fs::copy(&device, out.join("device.x"))
        .map_err(|e| format!("{}: {e}", device.display()))?;
    println!("cargo:rerun-if-changed={}", device.display());
    println!("cargo:rustc-link-search={}", out.display());
    if target.starts_with("riscv") {
        println!("cargo:rustc-link-arg-bins=-Tmemory.x");
    }
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rustc-env=CARDRAY_BOARD={board}");
    println!(
        "cargo::rustc-check-cfg=cfg(board, values(\"microbit\", \"lm3s6965evb\", \"mps2-an386\", \"virt\"))"
    );
    println!("cargo:rustc-cfg=board=\"{board}\"");
    println!("cargo:rustc-env=CARDRAY_TARGET={target}");

    // The scene.
    let root = manifest.join("../..");
    let scene = var("CARDRAY_SCENE").unwrap_or_else(|| "examples/scenes/minray.h".to_owned());
    let scene_path = if Path::new(&scene).is_absolute() {
        PathBuf::from(&scene)
    } else {
        root.join(&scene)
    };
    println!("cargo:rerun-if-changed={}", scene_path.display());
    let real = match var("CARDRAY_REAL") {
        Some(r) => r
            .parse::<BakeReal>()
            .map_err(|e| format!("CARDRAY_REAL: {e}"))?,
        None => BakeReal::F32,
    };
    let variant = match var("CARDRAY_VARIANT").as_deref() {
        None => None,
        Some("card") => Some(MinrayVariant::Card),
        Some("listing") => Some(MinrayVariant::Listing),
        Some(other) => {
            return Err(format!(
                "CARDRAY_VARIANT={other}: known are card and listing"
            ));
        }
    };
    let file = cardray_host::scene_file::load(&scene_path).map_err(|e| e.to_string())?;
    let options = BakeOptions::with_overrides(
        &file,
        real,
        number("CARDRAY_SIZE")?,
        number("CARDRAY_DEPTH")?,
        variant,
    );
    let source = bake(&file, &options).map_err(|e| e.to_string())?;
    std::fs::write(out.join("scene.rs"), source).map_err(|e| e.to_string())?;
    let name = scene_path
        .file_name()
        .map_or_else(|| scene.clone(), |n| n.to_string_lossy().into_owned());
    println!("cargo:rustc-env=CARDRAY_SCENE_NAME={name}");
    Ok(())
}
