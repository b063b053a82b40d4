//! The firmware under QEMU: `examples/firmware/qemu.sh` builds the firmware for a scene,
//! number format and maths, runs it on an emulated board and reports the instructions per
//! pixel it took. `cardray chart --qemu` measures with it; `cardray analyze` reports the
//! stack of the same targets.

use std::path::{Path, PathBuf};
use std::process::Command;

use cardray::{minray, whitted};

use crate::formats::{Format, Maths, real_name};

/// The Cortex-M0 target (no FPU).
pub const CORTEX_M0: &str = "thumbv6m-none-eabi";
/// The Cortex-M4F target (single-precision FPU).
pub const CORTEX_M4F: &str = "thumbv7em-none-eabihf";

/// The Cortex-M7's QEMU board: `BOARD=mps2-an500` with the Cortex-M4F's target.
pub const CORTEX_M7_MACHINE: &str = "mps2-an500";

/// A firmware target and the QEMU board it runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Board {
    /// The Rust target.
    pub target: &'static str,
    /// qemu.sh's `BOARD` (`None`: the target's default board).
    pub machine: Option<&'static str>,
    /// The board's name in messages: the target, or the target and its board.
    pub name: &'static str,
}

impl Board {
    /// The Cortex-M0 (micro:bit).
    pub const CORTEX_M0: Self = Self {
        target: CORTEX_M0,
        machine: None,
        name: CORTEX_M0,
    };
    /// The Cortex-M4F (MPS2-AN386).
    pub const CORTEX_M4F: Self = Self {
        target: CORTEX_M4F,
        machine: None,
        name: CORTEX_M4F,
    };
    /// The Cortex-M7 (MPS2-AN500, double precision in hardware).
    pub const CORTEX_M7: Self = Self {
        target: CORTEX_M4F,
        machine: Some(CORTEX_M7_MACHINE),
        name: "thumbv7em-none-eabihf (mps2-an500)",
    };
}

/// The firmware's script, from the repository root.
const QEMU_SCRIPT: &str = "examples/firmware/qemu.sh";

/// What `examples/firmware/qemu.sh` offers, read from its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Firmware {
    /// The script.
    pub script: PathBuf,
    /// The repository root.
    pub root: PathBuf,
    /// The script's own text (which `REAL` values and whether `MATH` it documents).
    text: String,
}

impl Firmware {
    /// The script beside the repository this binary was built from, if it and QEMU exist.
    pub fn find() -> Result<Self, String> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let script = root.join(QEMU_SCRIPT);
        let text = std::fs::read_to_string(&script)
            .map_err(|e| format!("{QEMU_SCRIPT} not found ({e})"))?;
        if which("qemu-system-arm").is_none() {
            return Err("qemu-system-arm is not installed".to_owned());
        }
        Ok(Self { script, root, text })
    }

    /// The `REAL` values (and `MATH=fast`) to ask the script for `format` and `maths`, if it
    /// documents them: the script's usage names the formats it can build.
    fn real_arg(&self, format: Format, maths: Maths) -> Option<(&'static str, bool)> {
        let candidates: &[&'static str] = match format {
            Format::F64 => &["f64"],
            Format::F32 => &["f32"],
            Format::Q32_32 => &["q32.32", "q32_32", "q32"],
            Format::Q16_16 => &["q16.16", "q16_16", "q16"],
        };
        let lower = self.text.to_ascii_lowercase();
        let documented = |word: &str| {
            lower
                .match_indices(word)
                .any(|(i, _)| !lower[i + word.len()..].starts_with(|c: char| c.is_alphanumeric()))
        };
        let fast = maths == Maths::Fast;
        if fast && !self.text.contains("MATH") {
            return None;
        }
        candidates
            .iter()
            .copied()
            .find(|c| documented(c))
            .map(|c| (c, fast))
    }

    /// Whether the script's firmware bakes lecture (`phong`) scenes too.
    pub fn renders_lecture_scenes(&self) -> bool {
        self.text.contains("phong")
    }

    /// Runs the firmware on `board`; the instructions per pixel it reports, or why not.
    pub fn instructions_per_pixel(
        &self,
        board: Board,
        run: &FirmwareRun<'_>,
    ) -> Result<f64, String> {
        let FirmwareRun {
            scene,
            size: (width, height),
            format,
            maths,
            depth,
            sampling,
            variant,
        } = *run;
        let (real, fast) = self
            .real_arg(format, maths)
            .ok_or_else(|| format!("the firmware is not built for {} {}", format, maths.name()))?;
        let mut command = Command::new("bash");
        command
            .arg(&self.script)
            .arg(board.target)
            .arg(scene)
            .arg(width.to_string())
            .current_dir(&self.root)
            .env("REAL", real)
            .env("HEIGHT", height.to_string())
            .env("DEPTH", depth.to_string())
            .env("QUIET", "1");
        if let Some(machine) = board.machine {
            command.env("BOARD", machine);
        }
        match variant {
            Some(v) => {
                command.env("VARIANT", v.name());
            }
            None => {
                let (sampling, samples) = match sampling {
                    whitted::Sampling::Centre => ("centre", None),
                    whitted::Sampling::Regular { n } => ("regular", Some(n)),
                    whitted::Sampling::Jittered { n } => ("jittered", Some(n)),
                    whitted::Sampling::Adaptive { .. } => ("adaptive", None),
                };
                command.env("SAMPLING", sampling);
                if let Some(n) = samples {
                    command.env("SAMPLES", n.to_string());
                }
            }
        }
        if fast {
            command.env("MATH", "fast");
        }
        let out = command
            .output()
            .map_err(|e| format!("{QEMU_SCRIPT}: {e}"))?;
        let stdout = String::from_utf8_lossy(&out.stdout);
        let value = |key: &str| {
            stdout.lines().find_map(|l| {
                l.strip_prefix(key)
                    .and_then(|r| r.strip_prefix(": "))
                    .map(str::trim)
            })
        };
        let want = real_name(format, maths);
        match value("real") {
            Some(name) if name == want => {}
            Some(name) => return Err(format!("the firmware ran {name}, not {want}")),
            None => {
                let err = String::from_utf8_lossy(&out.stderr);
                let last = err.lines().last().unwrap_or("no output");
                return Err(format!("{QEMU_SCRIPT} failed: {last}"));
            }
        }
        value("instructions_per_pixel")
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| format!("{QEMU_SCRIPT} printed no instructions_per_pixel"))
    }
}

/// One firmware run: the scene, the picture size and how to render it.
#[derive(Clone, Copy, Debug)]
pub struct FirmwareRun<'a> {
    /// The scene file.
    pub scene: &'a Path,
    /// Picture width and height.
    pub size: (u32, u32),
    /// The number format.
    pub format: Format,
    /// The maths.
    pub maths: Maths,
    /// Recursion depth.
    pub depth: u32,
    /// Camera rays per pixel (lecture scenes).
    pub sampling: whitted::Sampling,
    /// The constant set, for minray scenes (`None`: a lecture scene).
    pub variant: Option<minray::Variant>,
}

/// The path of `program` on `PATH`, if any.
fn which(program: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|p| p.join(program))
            .find(|p| p.is_file())
    })
}
