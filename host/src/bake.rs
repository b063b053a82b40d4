//! `cardray bake`: a scene file as Rust source, for firmware.
//!
//! A microcontroller has no file system to read `minray.h` from, so the scene goes into
//! flash as `static` data. [`bake_scene`] turns a loaded scene of either renderer into a
//! Rust file of constants and statics that `include!` puts into any crate depending on
//! `cardray-core`. A minray scene (`.h`, or TOML without `model = "phong"`) becomes:
//!
//! ```text
//! pub type BakedReal = f32;
//! pub const WIDTH: u32 = 128;
//! pub const HEIGHT: u32 = 128;
//! pub const DEPTH: u32 = 3;
//! pub const VARIANT: cardray::minray::Variant = cardray::minray::Variant::Listing;
//! pub const SETTINGS: cardray::minray::Settings = ...;
//! pub const FOCAL_LENGTH: BakedReal = 288.68533;
//! pub static SPHERES: [cardray::minray::Sphere<BakedReal>; 5] = [
//!     cardray::minray::Sphere::from_minray([0.0, 6.0, 0.5, 1.0, 1.0, 1.0, 0.9, 0.05, 0.2, 0.85, 0.0, 1.7]),
//!     ...
//! ];
//! pub static SCENE: cardray::minray::Scene<'static, BakedReal> = cardray::minray::Scene::new(&SPHERES, ...);
//! pub type BakedRenderer = cardray::minray::Renderer<'static, BakedReal>;
//! pub fn renderer() -> Result<BakedRenderer, cardray::SceneError> { ... }
//! pub const REPORT: [(&str, &str); 4] = [("renderer", "minray"), ("depth", "3"), ...];
//! ```
//!
//! A lecture scene (`model = "phong"`) becomes `MATERIALS`, `LIGHTS`, one `VERTICES_i` array
//! per polygon, `OBJECTS` (transforms as [`cardray::geom::Transform::from_parts`]), `WORLD` and
//! the [`cardray::whitted::Settings`] `SETTINGS` (see [`world`]), with the same `BakedReal`,
//! `WIDTH`, `HEIGHT`, `DEPTH`, `BakedRenderer` (a [`cardray::whitted::Renderer`]), `renderer()`
//! and `REPORT`. Firmware that calls `renderer()` and renders its rows with
//! [`cardray::render_rows`] works for either kind without knowing which it got.
//!
//! **The numbers are the host's.** Every number is first converted to the chosen format
//! exactly as the host renderer converts it ([`Real::from_f64`], transforms inverted in
//! `f64` and then rounded, as `cardray render` does) and then written so that it reads back
//! as exactly that value: floats with `{:?}`, the shortest decimal that round-trips;
//! fixed point as its raw integer, `cardray::Q16_16::from_bits(-32768)`; fast maths
//! wrapped as `cardray::Fast(...)`. So the firmware computes on the very numbers
//! `cardray render --real ... --math ...` computes on, and the two pictures are the same
//! bytes.
//!
//! ```
//! use std::path::Path;
//! use cardray_host::bake::{BakeOptions, BakeReal, bake};
//! use cardray_host::scene_file::parse_minray_header;
//!
//! let text = "#define DEPTH 2\n#define SIZE 64\n#define AOV 25\n#define NSPHERE 1\nAMBIENT = {.1, .1, .1};\n\
//!             SPHERE = { 0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7 };\n";
//! let file = parse_minray_header(Path::new("one.h"), text)?;
//! let options = BakeOptions { real: BakeReal::F32, ..BakeOptions::from_file(&file) };
//! let source = bake(&file, &options)?;
//! assert!(source.contains("pub const WIDTH: u32 = 64;"));
//! assert!(source.contains("from_minray([0.0, 6.0, 0.5, 1.0, 1.0, 1.0, 0.9, 0.05, 0.2, 0.85, 0.0, 1.7])"));
//! // In Q16.16 the same sphere is raw integers: 6.0 is 6 * 65536.
//! let q16 = bake(&file, &BakeOptions { real: BakeReal::Q16_16, ..options })?;
//! assert!(q16.contains("cardray::Q16_16::from_bits(393216)"));
//! # Ok::<(), cardray_host::scene_file::SceneFileError>(())
//! ```

use std::fmt::Write as _;
use std::path::Path;

use cardray::{Fast, Q16_16, Q32_32, Real, Vec3, minray, num};

use crate::scene_file::{AnyScene, SceneFile, SceneFileError};

#[path = "bake_world.rs"]
pub mod world;

pub use world::{SamplingChoice, WorldBakeOptions, bake_world};

/// The number format a scene is baked for (`--real`, `CARDRAY_REAL`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BakeReal {
    /// `f32`: the format of microcontrollers with a single-precision FPU (and the smaller
    /// flash image on those without one).
    #[default]
    F32,
    /// `f64`: the original program's format, byte-identical to the C.
    F64,
    /// [`cardray::Q16_16`]: 32-bit fixed point, for parts without an FPU (Cortex-M0).
    Q16_16,
    /// [`cardray::Q32_32`]: 64-bit fixed point, the wider range and finer steps.
    Q32_32,
}

impl BakeReal {
    /// Every format, in the order the command line lists them.
    pub const ALL: [Self; 4] = [Self::F32, Self::F64, Self::Q16_16, Self::Q32_32];

    /// The command line's name (`--real f32|f64|q16.16|q32.32`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::F32 => "f32",
            Self::F64 => "f64",
            Self::Q16_16 => "q16.16",
            Self::Q32_32 => "q32.32",
        }
    }
}

impl std::str::FromStr for BakeReal {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|r| r.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!("unknown number format `{s}`: known are f32, f64, q16.16 and q32.32")
            })
    }
}

/// Exact maths (libm, correctly rounded) or fast maths ([`cardray::Fast`], micromath's
/// approximations with three Newton steps) (`--math`, `CARDRAY_MATH`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BakeMath {
    /// The format's own correctly rounded square root and trigonometry.
    #[default]
    Exact,
    /// `cardray::Fast<T>`: the firmware needs the core's `fast-math` feature.
    Fast,
}

impl BakeMath {
    /// `exact` or `fast`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Fast => "fast",
        }
    }
}

impl std::str::FromStr for BakeMath {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "exact" => Ok(Self::Exact),
            "fast" => Ok(Self::Fast),
            _ => Err(format!("unknown maths `{s}`: known are exact and fast")),
        }
    }
}

/// What to bake a minray scene as: the number format, the maths and the render settings
/// the firmware will use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BakeOptions {
    /// The number format of the statics.
    pub real: BakeReal,
    /// Exact or fast maths.
    pub math: BakeMath,
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Recursion depth.
    pub depth: u32,
    /// minray's constant set.
    pub variant: minray::Variant,
}

impl BakeOptions {
    /// The file's own size and depth, its constant set (else `listing`, as `cardray render`
    /// chooses), in `f32` with exact maths.
    pub fn from_file(file: &SceneFile) -> Self {
        Self {
            real: BakeReal::F32,
            math: BakeMath::Exact,
            width: file.width,
            height: file.height,
            depth: file.depth,
            variant: file.variant.unwrap_or_default(),
        }
    }

    /// The file's settings with the command line's overrides (`None` keeps the file's),
    /// exact maths.
    pub fn with_overrides(
        file: &SceneFile,
        real: BakeReal,
        size: Option<u32>,
        depth: Option<u32>,
        variant: Option<minray::Variant>,
    ) -> Self {
        let defaults = Self::from_file(file);
        Self {
            real,
            math: BakeMath::Exact,
            width: size.unwrap_or(defaults.width),
            height: size.unwrap_or(defaults.height),
            depth: depth.unwrap_or(defaults.depth),
            variant: variant.unwrap_or(defaults.variant),
        }
    }
}

/// Everything `cardray bake` and the firmware's build script can choose, for a scene of
/// either renderer; `None` keeps the scene file's own setting.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BakeChoices {
    /// The number format.
    pub real: BakeReal,
    /// Exact or fast maths.
    pub math: BakeMath,
    /// A square picture of N x N pixels (with `height`, N pixels wide).
    pub size: Option<u32>,
    /// The picture's height, overriding the one `size` or the scene gives.
    pub height: Option<u32>,
    /// Recursion depth.
    pub depth: Option<u32>,
    /// minray scenes: the constant set.
    pub variant: Option<minray::Variant>,
    /// Lecture scenes: where a pixel's camera rays go.
    pub sampling: Option<SamplingChoice>,
    /// Lecture scenes: rays per axis for regular and jittered sampling.
    pub samples: Option<u32>,
    /// Lecture scenes: the random seed.
    pub seed: Option<u64>,
}

/// The first line of every baked file; tools recognise generated files by it.
pub const HEADER_LINE: &str = "// generated by cardray bake, do not edit.";

/// Bakes a scene of either renderer with `choices` applied. Choices that do not apply to
/// the scene's renderer (a constant set for a lecture scene, samples for a minray scene) are
/// refused with the reason, as `cardray render` refuses them.
pub fn bake_scene(scene: &AnyScene, choices: &BakeChoices) -> Result<String, String> {
    match scene {
        AnyScene::Minray(file) => {
            for (given, option) in [
                (choices.sampling.is_some(), "sampling"),
                (choices.samples.is_some(), "samples"),
                (choices.seed.is_some(), "seed"),
            ] {
                if given {
                    return Err(format!(
                        "{option} applies to lecture (model = \"phong\") scenes only; {} is a \
                         minray scene (one ray through each pixel's centre)",
                        file.path.display()
                    ));
                }
            }
            let defaults = BakeOptions::with_overrides(
                file,
                choices.real,
                choices.size,
                choices.depth,
                choices.variant,
            );
            let options = BakeOptions {
                math: choices.math,
                height: choices.height.unwrap_or(defaults.height),
                ..defaults
            };
            bake(file, &options).map_err(|e| e.to_string())
        }
        AnyScene::World(file) => {
            if choices.variant.is_some() {
                return Err(format!(
                    "the minray variant applies to minray scenes only; {} is a lecture \
                     (model = \"phong\") scene",
                    file.path.display()
                ));
            }
            let options = WorldBakeOptions::with_overrides(file, choices)?;
            bake_world(file, &options).map_err(|e| e.to_string())
        }
    }
}

/// The minray scene of `file` as Rust source, with the settings of `options`.
///
/// The scene converted to `options.real` and the settings are checked as
/// [`cardray::minray::Renderer::new`] checks them, so a baked file always renders (a number that is
/// finite in `f64` but overflows `f32`, or a scene beyond Q16.16's range, is refused here
/// with its line).
pub fn bake(file: &SceneFile, options: &BakeOptions) -> Result<String, SceneFileError> {
    with_bake_real(options.real, options.math, MinrayJob { file, options })
}

/// Reads the scene at `scene`, bakes it with `choices`, and writes the source to `output`.
/// This is `cardray bake`.
pub fn bake_file(scene: &Path, output: &Path, choices: &BakeChoices) -> Result<(), String> {
    let file = crate::scene_file::load_any(scene).map_err(|e| e.to_string())?;
    let source = bake_scene(&file, choices)?;
    std::fs::write(output, source).map_err(|e| format!("{}: {e}", output.display()))
}

/// A number format the bake can write literals of.
pub trait BakeLiteral: Real + Sync {
    /// The Rust type, as the generated file names it (`f32`, `cardray::Q16_16`,
    /// `cardray::Fast<f32>`).
    fn rust_type() -> String;
    /// A constant expression that is exactly this value in [`BakeLiteral::rust_type`].
    fn literal(self) -> String;
}

impl BakeLiteral for f32 {
    fn rust_type() -> String {
        "f32".to_owned()
    }
    fn literal(self) -> String {
        float_literal(self, self.is_nan(), self.is_infinite(), "f32")
    }
}

impl BakeLiteral for f64 {
    fn rust_type() -> String {
        "f64".to_owned()
    }
    fn literal(self) -> String {
        float_literal(self, self.is_nan(), self.is_infinite(), "f64")
    }
}

/// `{:?}` prints the shortest decimal that round-trips, always with a `.` or an exponent
/// (`1.0`, `0.05`, `1e30`), so it is a float literal, never an integer one; the
/// non-finite values (which validated scenes do not hold) get their constants' names.
fn float_literal<F: std::fmt::Debug + PartialOrd + Default>(
    value: F,
    nan: bool,
    infinite: bool,
    ty: &str,
) -> String {
    if nan {
        format!("{ty}::NAN")
    } else if infinite && value > F::default() {
        format!("{ty}::INFINITY")
    } else if infinite {
        format!("{ty}::NEG_INFINITY")
    } else {
        format!("{value:?}")
    }
}

impl BakeLiteral for Q16_16 {
    fn rust_type() -> String {
        "cardray::Q16_16".to_owned()
    }
    fn literal(self) -> String {
        format!("cardray::Q16_16::from_bits({})", self.to_bits())
    }
}

impl BakeLiteral for Q32_32 {
    fn rust_type() -> String {
        "cardray::Q32_32".to_owned()
    }
    fn literal(self) -> String {
        format!("cardray::Q32_32::from_bits({})", self.to_bits())
    }
}

impl<T: BakeLiteral + num::FastMath> BakeLiteral for Fast<T> {
    fn rust_type() -> String {
        format!("cardray::Fast<{}>", T::rust_type())
    }
    fn literal(self) -> String {
        format!("cardray::Fast({})", self.0.literal())
    }
}

/// `Vec3::new(x, y, z)` of literals.
pub(crate) fn vec_literal<R: BakeLiteral>(v: Vec3<R>) -> String {
    format!(
        "cardray::Vec3::new({}, {}, {})",
        v.x.literal(),
        v.y.literal(),
        v.z.literal()
    )
}

/// Something to bake in a number format chosen at run time: [`with_bake_real`] calls
/// [`InBakeReal::call`] with the matching type.
pub(crate) trait InBakeReal {
    /// What the call returns.
    type Output;
    /// Does it in `R`.
    fn call<R: BakeLiteral>(self) -> Self::Output;
}

/// Calls `job` with the Rust type of `real` and `math` (`Fast<Q16_16>` for Q16.16, fast):
/// the same types as `cardray render --real ... --math ...`.
pub(crate) fn with_bake_real<J: InBakeReal>(real: BakeReal, math: BakeMath, job: J) -> J::Output {
    match (real, math) {
        (BakeReal::F32, BakeMath::Exact) => job.call::<f32>(),
        (BakeReal::F64, BakeMath::Exact) => job.call::<f64>(),
        (BakeReal::Q16_16, BakeMath::Exact) => job.call::<Q16_16>(),
        (BakeReal::Q32_32, BakeMath::Exact) => job.call::<Q32_32>(),
        (BakeReal::F32, BakeMath::Fast) => job.call::<Fast<f32>>(),
        (BakeReal::F64, BakeMath::Fast) => job.call::<Fast<f64>>(),
        (BakeReal::Q16_16, BakeMath::Fast) => job.call::<Fast<Q16_16>>(),
        (BakeReal::Q32_32, BakeMath::Fast) => job.call::<Fast<Q32_32>>(),
    }
}

/// The `--real ... --math ...` arguments that regenerate a file.
pub(crate) fn format_arguments(real: BakeReal, math: BakeMath) -> String {
    match math {
        BakeMath::Exact => format!("--real {}", real.name()),
        BakeMath::Fast => format!("--real {} --math fast", real.name()),
    }
}

/// The lines every baked file starts with, and the number format's type.
pub(crate) fn write_preamble<R: BakeLiteral>(s: &mut String, what: &str, regenerate: &str) {
    let _ = writeln!(s, "{HEADER_LINE}");
    let _ = writeln!(s, "// {what}");
    let _ = writeln!(s, "// Regenerate: {regenerate}");
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "/// The number format the scene was baked for (`{}`).",
        R::NAME
    );
    let _ = writeln!(s, "pub type BakedReal = {};", R::rust_type());
}

/// Writes `REPORT`: the settings as `key: value` text for the firmware's report.
pub(crate) fn write_report(s: &mut String, pairs: &[(&str, String)]) {
    let _ = writeln!(
        s,
        "/// The settings in words, for the firmware's report (`key: value` lines)."
    );
    let items: Vec<String> = pairs
        .iter()
        .map(|(k, v)| format!("    ({k:?}, {v:?}),"))
        .collect();
    let _ = writeln!(
        s,
        "pub const REPORT: [(&str, &str); {}] = [\n{}\n];",
        pairs.len(),
        items.join("\n")
    );
}

struct MinrayJob<'a> {
    file: &'a SceneFile,
    options: &'a BakeOptions,
}

impl InBakeReal for MinrayJob<'_> {
    type Output = Result<String, SceneFileError>;
    fn call<R: BakeLiteral>(self) -> Self::Output {
        bake_as::<R>(self.file, self.options)
    }
}

fn bake_as<R: BakeLiteral>(
    file: &SceneFile,
    options: &BakeOptions,
) -> Result<String, SceneFileError> {
    let spheres: Vec<minray::Sphere<R>> =
        file.spheres.iter().map(minray::Sphere::from_f64).collect();
    let ambient = Vec3::<R>::from_f64(file.ambient);
    let settings = minray::Settings {
        width: options.width,
        height: options.height,
        depth: options.depth,
        variant: options.variant,
        hit_strategy: cardray::minray::HitStrategy::default_for::<R>(),
    };
    minray::Renderer::new(
        &minray::Scene::new(&spheres, ambient, file.aov_degrees),
        &settings,
    )
    .map_err(|e| file.locate(&e))?;
    let focal = minray::Camera::<R>::new(options.width, options.height, file.aov_degrees)
        .map_err(|e| file.locate(&e))?
        .focal_length();

    let name = file.path.file_name().map_or_else(
        || file.path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let variant = match options.variant {
        minray::Variant::Card => "Card",
        minray::Variant::Listing => "Listing",
    };
    let size = if options.width == options.height {
        format!(" --size {}", options.width)
    } else {
        String::new()
    };
    let mut s = String::new();
    // `write!` into a String cannot fail; the results are ignored for brevity.
    write_preamble::<R>(
        &mut s,
        &format!(
            "minray::Scene {name} (minray) in {}, {}x{} pixels, depth {}, {} constants.",
            R::NAME,
            options.width,
            options.height,
            options.depth,
            options.variant.name()
        ),
        &format!(
            "cardray bake {} -o OUT.rs {}{size} --depth {} --minray-variant {}",
            file.path.display(),
            format_arguments(options.real, options.math),
            options.depth,
            options.variant.name()
        ),
    );
    let _ = writeln!(s, "/// Picture width in pixels.");
    let _ = writeln!(s, "pub const WIDTH: u32 = {};", options.width);
    let _ = writeln!(s, "/// Picture height in pixels.");
    let _ = writeln!(s, "pub const HEIGHT: u32 = {};", options.height);
    let _ = writeln!(s, "/// Recursion depth (minray's `DEPTH`).");
    let _ = writeln!(s, "pub const DEPTH: u32 = {};", options.depth);
    let _ = writeln!(s, "/// minray's constant set.");
    let _ = writeln!(
        s,
        "pub const VARIANT: cardray::minray::Variant = cardray::minray::Variant::{variant};"
    );
    let _ = writeln!(
        s,
        "/// The render settings, with the number format's default hit strategy (as \
         `cardray render`)."
    );
    let _ = writeln!(
        s,
        "pub const SETTINGS: cardray::minray::Settings = cardray::minray::Settings {{\n    \
         width: WIDTH,\n    height: HEIGHT,\n    \
         ..cardray::minray::Settings::square::<BakedReal>(WIDTH, DEPTH, VARIANT)\n}};"
    );
    let _ = writeln!(
        s,
        "/// The camera's focal length in pixels, as `cardray::minray::Camera::new` computes it \
         for\n/// this picture; `cardray::minray::Renderer::with_focal_length` takes it, so firmware \
         needs no `tan`."
    );
    let _ = writeln!(
        s,
        "#[allow(clippy::approx_constant, clippy::excessive_precision)]\n\
         pub const FOCAL_LENGTH: BakedReal = {};",
        focal.literal()
    );
    let _ = writeln!(
        s,
        "/// The spheres, in file order: centre x y z, colour r g b, radius, kd ks kt kl ir."
    );
    let _ = writeln!(
        s,
        "#[allow(clippy::approx_constant, clippy::excessive_precision)]"
    );
    let _ = writeln!(
        s,
        "pub static SPHERES: [cardray::minray::Sphere<BakedReal>; {}] = [",
        spheres.len()
    );
    for sphere in &spheres {
        let numbers: Vec<String> = sphere.to_minray().iter().map(|v| v.literal()).collect();
        let _ = writeln!(
            s,
            "    cardray::minray::Sphere::from_minray([{}]),",
            numbers.join(", ")
        );
    }
    let _ = writeln!(s, "];");
    let _ = writeln!(
        s,
        "/// The scene: the spheres, the ambient colour and the angle of view."
    );
    let _ = writeln!(
        s,
        "#[allow(clippy::approx_constant, clippy::excessive_precision)]"
    );
    let _ = writeln!(
        s,
        "pub static SCENE: cardray::minray::Scene<'static, BakedReal> = cardray::minray::Scene::new(\n    \
         &SPHERES,\n    {},\n    {},\n);",
        vec_literal(ambient),
        file.aov_degrees.literal()
    );
    let _ = writeln!(s, "/// The renderer this scene is drawn with.");
    let _ = writeln!(
        s,
        "pub type BakedRenderer = cardray::minray::Renderer<'static, BakedReal>;"
    );
    let _ = writeln!(
        s,
        "/// The scene's renderer, checked (`cardray::minray::Renderer::with_focal_length`)."
    );
    let _ = writeln!(
        s,
        "pub fn renderer() -> Result<BakedRenderer, cardray::SceneError> {{\n    \
         cardray::minray::Renderer::with_focal_length(&SCENE, &SETTINGS, FOCAL_LENGTH)\n}}"
    );
    write_report(
        &mut s,
        &[
            ("renderer", "minray".to_owned()),
            ("depth", options.depth.to_string()),
            ("variant", options.variant.name().to_owned()),
            (
                "hit_strategy",
                cardray::minray::HitStrategy::default_for::<R>()
                    .name()
                    .to_owned(),
            ),
        ],
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_file::parse_minray_header;

    const MINRAY_H: &str = include_str!("../../examples/scenes/minray.h");

    fn minray() -> SceneFile {
        parse_minray_header(Path::new("examples/scenes/minray.h"), MINRAY_H).unwrap()
    }

    /// The numbers of every `from_minray([...])` line, parsed back.
    fn baked_rows(source: &str) -> Vec<Vec<String>> {
        source
            .lines()
            .filter_map(|l| {
                l.trim()
                    .strip_prefix("cardray::minray::Sphere::from_minray([")
            })
            .map(|rest| {
                rest.trim_end_matches("]),")
                    .split(", ")
                    .map(str::to_owned)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn minray_h_bakes_its_exact_sphere_numbers() {
        let file = minray();
        let options = BakeOptions::from_file(&file);
        assert_eq!(
            options,
            BakeOptions {
                real: BakeReal::F32,
                math: BakeMath::Exact,
                width: 512,
                height: 512,
                depth: 3,
                variant: minray::Variant::Listing
            }
        );
        for real in [BakeReal::F32, BakeReal::F64] {
            let source = bake(&file, &BakeOptions { real, ..options }).unwrap();
            assert!(source.starts_with(HEADER_LINE), "{source}");
            for row in [
                "[0.0, 6.0, 0.5, 1.0, 1.0, 1.0, 0.9, 0.05, 0.2, 0.85, 0.0, 1.7]",
                "[-1.0, 8.0, -0.5, 1.0, 0.5, 0.2, 1.0, 0.7, 0.3, 0.0, 0.05, 1.2]",
                "[1.0, 8.0, -0.5, 0.1, 0.8, 0.8, 1.0, 0.3, 0.7, 0.0, 0.0, 1.2]",
                "[3.0, -6.0, 15.0, 1.0, 0.8, 1.0, 7.0, 0.0, 0.0, 0.0, 0.6, 1.5]",
                "[-3.0, -3.0, 12.0, 0.8, 1.0, 1.0, 5.0, 0.0, 0.0, 0.0, 0.5, 1.5]",
            ] {
                let line = format!("    cardray::minray::Sphere::from_minray({row}),\n");
                assert!(source.contains(&line), "{real:?}: no {line} in\n{source}");
            }
            assert!(source.contains(&format!("pub type BakedReal = {};", real.name())));
            assert!(
                source.contains("pub static SPHERES: [cardray::minray::Sphere<BakedReal>; 5] = [")
            );
            assert!(source.contains("cardray::Vec3::new(0.02, 0.02, 0.02),\n    25.0,\n);"));
            assert!(source.contains("pub const DEPTH: u32 = 3;"));
            assert!(source.contains("cardray::minray::Variant::Listing;"));
        }
    }

    #[test]
    fn the_focal_length_is_the_cameras_to_the_bit() {
        let file = minray();
        for size in [1, 31, 128, 512] {
            let options = BakeOptions {
                width: size,
                height: size,
                ..BakeOptions::from_file(&file)
            };
            let f32_source = bake(&file, &options).unwrap();
            let f64_source = bake(
                &file,
                &BakeOptions {
                    real: BakeReal::F64,
                    ..options
                },
            )
            .unwrap();
            let focal = |source: &str| -> String {
                let line = source
                    .lines()
                    .find_map(|l| l.strip_prefix("pub const FOCAL_LENGTH: BakedReal = "))
                    .unwrap();
                line.trim_end_matches(';').to_owned()
            };
            let want32 = minray::Camera::<f32>::new(size, size, 25.0)
                .unwrap()
                .focal_length();
            let want64 = minray::Camera::<f64>::new(size, size, 25.0)
                .unwrap()
                .focal_length();
            assert_eq!(
                focal(&f32_source).parse::<f32>().unwrap().to_bits(),
                want32.to_bits()
            );
            assert_eq!(
                focal(&f64_source).parse::<f64>().unwrap().to_bits(),
                want64.to_bits()
            );
        }
    }

    #[test]
    fn every_literal_reads_back_as_the_renderers_number() {
        // Awkward values: not representable in either format, subnormal in f32, negative
        // zero, huge, and one that rounds differently via f64 than directly to f32.
        let text = "#define DEPTH 2\n#define SIZE 8\n#define AOV 33.3333333333333333\n\
                    #define NSPHERE 1\n\
                    AMBIENT = {0.1, 1e-40, -0.0};\n\
                    SPHERE = { 0.333333333333333333, 1e30, -2.5e-7, 0.7, 0.1, 0.3, \
                    3.14159265358979, 1.00000005960464477539, 0.2, 0.0, 1e-3, 1.7 };\n";
        let file = parse_minray_header(Path::new("odd.h"), text).unwrap();
        let options = BakeOptions::from_file(&file);
        let f32_source = bake(&file, &options).unwrap();
        let f64_source = bake(
            &file,
            &BakeOptions {
                real: BakeReal::F64,
                ..options
            },
        )
        .unwrap();
        let want64 = file.spheres[0].to_minray();
        let want32 = minray::Sphere::<f32>::from_f64(&file.spheres[0]).to_minray();
        let row64 = &baked_rows(&f64_source)[0];
        let row32 = &baked_rows(&f32_source)[0];
        for i in 0..12 {
            let got64: f64 = row64[i].parse().unwrap();
            let got32: f32 = row32[i].parse().unwrap();
            assert_eq!(got64.to_bits(), want64[i].to_bits(), "f64 field {i}");
            assert_eq!(got32.to_bits(), want32[i].to_bits(), "f32 field {i}");
        }
        // The ambient's f32 subnormal and negative zero survive.
        assert!(
            f32_source.contains("cardray::Vec3::new(0.1, 1e-40, -0.0)"),
            "{f32_source}"
        );
        assert!(f64_source.contains("33.333333333333336"), "{f64_source}");
    }

    #[test]
    fn overrides_replace_the_files_settings() {
        let file = minray();
        let options = BakeOptions::with_overrides(
            &file,
            BakeReal::F64,
            Some(32),
            Some(5),
            Some(minray::Variant::Card),
        );
        let source = bake(&file, &options).unwrap();
        assert!(source.contains("pub const WIDTH: u32 = 32;"));
        assert!(source.contains("pub const HEIGHT: u32 = 32;"));
        assert!(source.contains("pub const DEPTH: u32 = 5;"));
        assert!(source.contains("cardray::minray::Variant::Card;"));
        assert!(source.contains("--real f64"));
        assert_eq!(
            BakeOptions::with_overrides(&file, BakeReal::F32, None, None, None),
            BakeOptions::from_file(&file)
        );
    }

    #[test]
    fn what_would_not_render_is_refused() {
        let file = minray();
        let deep = BakeOptions {
            depth: cardray::MAX_DEPTH + 1,
            ..BakeOptions::from_file(&file)
        };
        let e = bake(&file, &deep).unwrap_err();
        assert!(e.message.contains("depth 17"), "{e}");
        // Finite in f64, infinite in f32: refused for f32 with its line, fine in f64.
        let text = "#define DEPTH 2\n#define SIZE 8\n#define AOV 25\n#define NSPHERE 1\n\
                    AMBIENT = {0, 0, 0};\n\
                    SPHERE = {\n 0, 6, 1e39, 1, 1, 1, 1, 1, 0, 0, 0, 1 };\n";
        let file = parse_minray_header(Path::new("big.h"), text).unwrap();
        let e = bake(&file, &BakeOptions::from_file(&file)).unwrap_err();
        assert_eq!(e.line, Some(7), "{e}");
        let f64_options = BakeOptions {
            real: BakeReal::F64,
            ..BakeOptions::from_file(&file)
        };
        assert!(bake(&file, &f64_options).is_ok());
    }

    /// The value of a `cardray::Q.._..::from_bits(N)` literal.
    fn raw_bits(literal: &str) -> i64 {
        let inner = literal
            .trim()
            .trim_start_matches("cardray::Fast(")
            .trim_end_matches(')');
        let (_, n) = inner.split_once("::from_bits(").unwrap();
        n.trim_end_matches(')').parse().unwrap()
    }

    #[test]
    fn fixed_point_literals_are_the_host_conversions_raw_bits() {
        let file = minray();
        for math in [BakeMath::Exact, BakeMath::Fast] {
            for real in [BakeReal::Q16_16, BakeReal::Q32_32] {
                let options = BakeOptions {
                    real,
                    math,
                    width: 128,
                    height: 128,
                    ..BakeOptions::from_file(&file)
                };
                let source = bake(&file, &options).unwrap();
                let rows = baked_rows(&source);
                assert_eq!(rows.len(), 5);
                for (sphere, row) in file.spheres.iter().zip(&rows) {
                    let want: Vec<i64> = match real {
                        BakeReal::Q16_16 => minray::Sphere::<Q16_16>::from_f64(sphere)
                            .to_minray()
                            .iter()
                            .map(|v| i64::from(v.to_bits()))
                            .collect(),
                        _ => minray::Sphere::<Q32_32>::from_f64(sphere)
                            .to_minray()
                            .iter()
                            .map(|v| v.to_bits())
                            .collect(),
                    };
                    let got: Vec<i64> = row.iter().map(|l| raw_bits(l)).collect();
                    assert_eq!(got, want, "{real:?} {math:?}");
                }
                let focal = source
                    .lines()
                    .find_map(|l| l.strip_prefix("pub const FOCAL_LENGTH: BakedReal = "))
                    .unwrap()
                    .trim_end_matches(';');
                let want = match real {
                    BakeReal::Q16_16 => i64::from(
                        minray::Camera::<Q16_16>::new(128, 128, 25.0)
                            .unwrap()
                            .focal_length()
                            .to_bits(),
                    ),
                    _ => minray::Camera::<Q32_32>::new(128, 128, 25.0)
                        .unwrap()
                        .focal_length()
                        .to_bits(),
                };
                assert_eq!(raw_bits(focal), want);
                let ty = match (real, math) {
                    (BakeReal::Q16_16, BakeMath::Exact) => "cardray::Q16_16",
                    (BakeReal::Q32_32, BakeMath::Exact) => "cardray::Q32_32",
                    (BakeReal::Q16_16, BakeMath::Fast) => "cardray::Fast<cardray::Q16_16>",
                    _ => "cardray::Fast<cardray::Q32_32>",
                };
                assert!(
                    source.contains(&format!("pub type BakedReal = {ty};")),
                    "{source}"
                );
                if math == BakeMath::Fast {
                    assert!(source.contains("--math fast"));
                    assert!(source.contains("cardray::Fast(cardray::Q"));
                }
            }
        }
    }

    #[test]
    fn fast_floats_are_wrapped_floats() {
        let file = minray();
        let options = BakeOptions {
            math: BakeMath::Fast,
            ..BakeOptions::from_file(&file)
        };
        let source = bake(&file, &options).unwrap();
        assert!(source.contains("pub type BakedReal = cardray::Fast<f32>;"));
        assert!(source.contains(
            "cardray::minray::Sphere::from_minray([cardray::Fast(0.0), cardray::Fast(6.0), cardray::Fast(0.5),"
        ));
        assert!(
            source.contains("(\"hit_strategy\", \"robust\"),"),
            "{source}"
        );
    }

    #[test]
    fn a_scene_beyond_q16_16s_range_is_refused_with_its_reason() {
        // Spheres 400 units apart: their squared distances overflow Q16.16.
        let text = "#define DEPTH 2\n#define SIZE 8\n#define AOV 25\n#define NSPHERE 2\n\
                    AMBIENT = {0, 0, 0};\n\
                    SPHERE = {\n 0, 6, 0, 1, 1, 1, 1, 1, 0, 0, 0, 1,\n \
                    0, 406, 0, 1, 1, 1, 1, 1, 0, 0, 0, 1 };\n";
        let file = parse_minray_header(Path::new("far.h"), text).unwrap();
        let q16 = BakeOptions {
            real: BakeReal::Q16_16,
            ..BakeOptions::from_file(&file)
        };
        let e = bake(&file, &q16).unwrap_err();
        assert!(e.message.contains("Q16.16"), "{e}");
        let q32 = BakeOptions {
            real: BakeReal::Q32_32,
            ..q16
        };
        assert!(bake(&file, &q32).is_ok());
    }

    #[test]
    fn choices_that_do_not_apply_are_refused() {
        let any = AnyScene::Minray(minray());
        let e = bake_scene(
            &any,
            &BakeChoices {
                samples: Some(2),
                ..BakeChoices::default()
            },
        )
        .unwrap_err();
        assert!(e.contains("lecture"), "{e}");
        let ok = bake_scene(
            &any,
            &BakeChoices {
                real: BakeReal::Q32_32,
                size: Some(16),
                ..BakeChoices::default()
            },
        )
        .unwrap();
        assert!(ok.contains("pub const WIDTH: u32 = 16;"));
        assert!(ok.contains("pub fn renderer()"));
    }

    #[test]
    fn real_names_parse() {
        assert_eq!("f32".parse(), Ok(BakeReal::F32));
        assert_eq!("f64".parse(), Ok(BakeReal::F64));
        assert!("f16".parse::<BakeReal>().is_err());
        assert_eq!("q16.16".parse(), Ok(BakeReal::Q16_16));
        assert_eq!("Q32.32".parse(), Ok(BakeReal::Q32_32));
        assert_eq!("fast".parse(), Ok(BakeMath::Fast));
        assert!("quick".parse::<BakeMath>().is_err());
        assert_eq!(BakeReal::default().name(), "f32");
    }
}
