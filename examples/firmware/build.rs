//! Picks the board's memory map from the target, and bakes the scene into Rust source.
//!
//! The scene and its settings come from `CARDRAY_*` environment variables read at build
//! time (`CARDRAY_SCENE`, `CARDRAY_SIZE`, `CARDRAY_REAL`, ...; `docs/firmware.md` lists them
//! with their defaults). The bake is `cardray_host::bake`, called as a library: the same code
//! as `cardray bake`, and the same scene reader and conversions as `cardray render`. The
//! scene may be a minray scene or a lecture (`model = "phong"`) scene; the baked
//! `renderer()` picks the renderer.

use std::env;
use std::path::{Path, PathBuf};

use cardray::minray;
use cardray_host::accel::Choice;
use cardray_host::bake::{BakeChoices, BakeMath, BakeReal, SamplingChoice, bake_scene_with_accel};
use cardray_host::scene_file::AnyScene;

/// The QEMU board each target runs on by default, and its memory map in `memory/`.
fn board(target: &str) -> Option<&'static str> {
    match target {
        "thumbv6m-none-eabi" => Some("microbit"),
        "thumbv7m-none-eabi" => Some("lm3s6965evb"),
        "thumbv7em-none-eabihf" => Some("mps2-an386"),
        "riscv32imac-unknown-none-elf" => Some("virt"),
        _ => None,
    }
}

/// The other boards a target can run on (`CARDRAY_BOARD`): the Cortex-M7 of the MPS2-AN500,
/// built for with `-C target-cpu=cortex-m7` (FPv5-D16, double precision in hardware).
fn other_boards(target: &str) -> &'static [&'static str] {
    match target {
        "thumbv7em-none-eabihf" => &["mps2-an500"],
        _ => &[],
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

/// The variable `name` parsed, if set.
fn parsed<T: std::str::FromStr>(name: &str) -> Result<Option<T>, String>
where
    T::Err: std::fmt::Display,
{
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
    let default_board = board(&target).ok_or_else(|| {
        format!(
            "no board for target {target}: build with --target thumbv6m-none-eabi, \
             thumbv7m-none-eabi, thumbv7em-none-eabihf or riscv32imac-unknown-none-elf"
        )
    })?;
    let board = match var("CARDRAY_BOARD") {
        None => default_board,
        Some(b) if b == default_board => default_board,
        Some(b) => other_boards(&target)
            .iter()
            .copied()
            .find(|o| *o == b)
            .ok_or_else(|| {
                let mut known = vec![default_board];
                known.extend(other_boards(&target));
                format!("CARDRAY_BOARD={b}: {target} runs on {}", known.join(" or "))
            })?,
    };
    if board == "mps2-an500" {
        // The M7's double-precision FPU is used only when the compiler is told it is there.
        let flags = env::var("CARGO_ENCODED_RUSTFLAGS").unwrap_or_default();
        if !flags
            .split('\x1f')
            .any(|f| f.ends_with("target-cpu=cortex-m7"))
        {
            return Err(
                "CARDRAY_BOARD=mps2-an500 needs RUSTFLAGS=\"-C target-cpu=cortex-m7\" \
                        (FPv5-D16, double precision in hardware), as qemu.sh passes it"
                    .to_owned(),
            );
        }
    }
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
        "cargo::rustc-check-cfg=cfg(board, values(\"microbit\", \"lm3s6965evb\", \"mps2-an386\", \"mps2-an500\", \"virt\"))"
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
    let math = parsed::<BakeMath>("CARDRAY_MATH")?.unwrap_or_default();
    // Cargo sets CARGO_FEATURE_<NAME> for the features this build enables.
    if math == BakeMath::Fast && env::var_os("CARGO_FEATURE_FAST_MATH").is_none() {
        return Err(
            "CARDRAY_MATH=fast needs the firmware's `fast-math` feature (the core's \
                    `Fast<T>`): build with `--features fast-math`, as qemu.sh does for MATH=fast"
                .to_owned(),
        );
    }
    let variant = match var("CARDRAY_VARIANT").as_deref() {
        None => None,
        Some("card") => Some(minray::Variant::Card),
        Some("listing") => Some(minray::Variant::Listing),
        Some(other) => {
            return Err(format!(
                "CARDRAY_VARIANT={other}: known are card and listing"
            ));
        }
    };
    let choices = BakeChoices {
        real: parsed::<BakeReal>("CARDRAY_REAL")?.unwrap_or_default(),
        math,
        size: parsed("CARDRAY_SIZE")?,
        height: parsed("CARDRAY_HEIGHT")?,
        depth: parsed("CARDRAY_DEPTH")?,
        variant,
        sampling: parsed::<SamplingChoice>("CARDRAY_SAMPLING")?,
        samples: parsed("CARDRAY_SAMPLES")?,
        seed: parsed("CARDRAY_SEED")?,
    };
    let accel = match var("CARDRAY_ACCEL") {
        None => None,
        Some(name) => Some(Choice::from_name(&name).ok_or_else(|| {
            format!(
                "CARDRAY_ACCEL={name}: known are {}",
                Choice::NAMES.join(", ")
            )
        })?),
    };
    let file = cardray_host::scene_file::load_any(&scene_path).map_err(|e| e.to_string())?;
    check_shapes(&file, &scene_path)?;
    let source = bake_scene_with_accel(&file, &choices, accel)?;
    if source.contains("cardray::accel::Structure::Bvh(")
        && env::var_os("CARGO_FEATURE_ACCEL_BVH").is_none()
    {
        return Err(format!(
            "{} bakes a mesh with a BVH: build with --features accel-bvh (or \
             CARDRAY_ACCEL=none for linear search)",
            scene_path.display()
        ));
    }
    std::fs::write(out.join("scene.rs"), source).map_err(|e| e.to_string())?;
    let name = scene_path
        .file_name()
        .map_or_else(|| scene.clone(), |n| n.to_string_lossy().into_owned());
    println!("cargo:rustc-env=CARDRAY_SCENE_NAME={name}");
    Ok(())
}

/// The primitives the scene uses must be compiled in (the firmware's `shape-*` features);
/// `qemu.sh` passes exactly these, a plain `cargo build` all of them.
fn check_shapes(file: &AnyScene, path: &Path) -> Result<(), String> {
    let AnyScene::World(world) = file else {
        return Ok(()); // minray's renderer needs none of them
    };
    let needed = cardray_host::analyze::world_requirements(world).cargo_features();
    let missing: Vec<&str> = needed
        .iter()
        .copied()
        .filter(|f| {
            let var = format!("CARGO_FEATURE_{}", f.to_uppercase().replace('-', "_"));
            env::var_os(var).is_none()
        })
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} uses primitives this build leaves out ({}): build with --features {} \
         (or the default features)",
        path.display(),
        missing.join(", "),
        needed.join(",")
    ))
}
