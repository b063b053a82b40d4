//! `cardray chart`: speed against accuracy for one scene.
//!
//! Renders the scene in every combination of number format (`f64`, `f32`, `Q32.32`,
//! `Q16.16`) x maths (exact, fast: [`cardray::Fast`]) x samples per pixel (lecture scenes:
//! one ray, 2 x 2 and 4 x 4 jittered) or depth (minray scenes: 2, the scene's, 5), compares
//! each picture with a reference (`f64`, exact maths; lecture scenes 8 x 8 jittered, minray
//! scenes at the scene's own depth) and measures what it cost:
//!
//! - **error**: PSNR, mean and largest absolute channel error (levels of 255), and the share
//!   of pixels with a channel more than 2 levels off;
//! - **cost**: host nanoseconds per pixel (median of `--repeats` single-threaded renders),
//!   and with `--qemu` the emulated instructions per pixel of the firmware on a Cortex-M0
//!   (`thumbv6m-none-eabi`) and a Cortex-M4F (`thumbv7em-none-eabihf`), from
//!   `examples/firmware/qemu.sh`, for the formats the firmware can be built for.
//!
//! It writes a PNG (error against cost on log axes, one panel per cost measure, the Pareto
//! front marked, every point labelled) and a CSV with one row per configuration.
//! [`crate::analyze`] reuses the format dispatch ([`with_real`]) and the comparison
//! ([`compare`]).

use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use cardray::{Fast, PixelRenderer, Q16_16, Q32_32, Real, Rgb8, Vec3, minray, whitted};
use clap::Args;

use crate::scene_file::{self, AnyScene, SceneFile, WorldFile};

/// `cardray chart SCENE -o chart.png --csv chart.csv`.
#[derive(Debug, Args)]
pub struct ChartArgs {
    /// The scene: a minray contest header (`.h`) or a TOML scene (`.toml`).
    pub scene: PathBuf,
    /// The chart to write (`.png`).
    #[arg(short, long)]
    pub output: PathBuf,
    /// The table to write: one row per configuration.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Picture width in pixels (the height keeps the scene's aspect ratio).
    #[arg(long, value_name = "N", default_value_t = 64,
          value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub size: u32,
    /// Single-threaded renders per configuration; the cost is their median.
    #[arg(long, value_name = "K", default_value_t = 3,
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeats: u32,
    /// Also count instructions per pixel on the emulated Cortex-M0 and M4F
    /// (`examples/firmware/qemu.sh`, every format and maths it builds; minray and lecture
    /// scenes).
    #[arg(long)]
    pub qemu: bool,
    /// minray's constant set. Default: the scene's choice, else listing.
    #[arg(long, value_enum)]
    pub minray_variant: Option<VariantChoice>,
    /// Print nothing but errors.
    #[arg(short, long)]
    pub quiet: bool,
}

/// minray's constant sets, for the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum VariantChoice {
    /// The 1987 business card's constants.
    Card,
    /// The lecture listing's constants (with its "sky").
    Listing,
}

// ---------------------------------------------------------------------------------------
// Number formats and maths.

/// A number format the chart renders in, cheapest on an FPU-less part first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Format {
    /// 32-bit fixed point, 16 fraction bits.
    Q16_16,
    /// 64-bit fixed point, 32 fraction bits.
    Q32_32,
    /// IEEE single.
    F32,
    /// IEEE double.
    F64,
}

impl Format {
    /// Every format, in the order `cardray analyze` tries them (cheapest first on an M0).
    pub const ALL: [Self; 4] = [Self::Q16_16, Self::Q32_32, Self::F32, Self::F64];

    /// The core's name of the format (`Real::NAME`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Q16_16 => "Q16.16",
            Self::Q32_32 => "Q32.32",
            Self::F32 => "f32",
            Self::F64 => "f64",
        }
    }

    /// A short name for point labels.
    pub const fn short(self) -> &'static str {
        match self {
            Self::Q16_16 => "Q16",
            Self::Q32_32 => "Q32",
            Self::F32 => "f32",
            Self::F64 => "f64",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Exact (libm, correctly rounded) or fast (micromath's approximations with Newton steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Maths {
    /// The format's own correctly rounded functions.
    Exact,
    /// [`cardray::Fast`] with its default three Newton steps.
    Fast,
}

impl Maths {
    /// `exact` or `fast`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Fast => "fast",
        }
    }
}

/// Something to do in a number format chosen at run time: [`with_real`] calls
/// [`InReal::call`] with the matching type.
pub trait InReal {
    /// What the call returns.
    type Output;
    /// Does it in `R`.
    fn call<R: Real + Sync>(self) -> Self::Output;
}

/// Calls `job` with the Rust type of `format` and `maths` (`Fast<Q16_16>` for Q16.16, fast).
pub fn with_real<J: InReal>(format: Format, maths: Maths, job: J) -> J::Output {
    match (format, maths) {
        (Format::F64, Maths::Exact) => job.call::<f64>(),
        (Format::F32, Maths::Exact) => job.call::<f32>(),
        (Format::Q32_32, Maths::Exact) => job.call::<Q32_32>(),
        (Format::Q16_16, Maths::Exact) => job.call::<Q16_16>(),
        (Format::F64, Maths::Fast) => job.call::<Fast<f64>>(),
        (Format::F32, Maths::Fast) => job.call::<Fast<f32>>(),
        (Format::Q32_32, Maths::Fast) => job.call::<Fast<Q32_32>>(),
        (Format::Q16_16, Maths::Fast) => job.call::<Fast<Q16_16>>(),
    }
}

// ---------------------------------------------------------------------------------------
// Rendering a configuration.

/// A scene of either renderer, with the settings every configuration shares.
#[derive(Clone, Copy, Debug)]
pub enum ChartScene<'a> {
    /// A minray scene and the constant set to render it with.
    Minray(&'a SceneFile, minray::Variant),
    /// A lecture scene.
    World(&'a WorldFile),
}

/// One way of rendering the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The number format.
    pub format: Format,
    /// The maths.
    pub maths: Maths,
    /// Recursion depth.
    pub depth: u32,
    /// Camera rays per pixel (minray scenes: always [`whitted::Sampling::Centre`]).
    pub sampling: whitted::Sampling,
    /// Whether this is the reference the others are compared with.
    pub reference: bool,
}

impl Config {
    /// `Q16 fast 4x4`, `f64 exact d3`: the point's label in the chart.
    pub fn label(&self, minray: bool) -> String {
        let what = if minray {
            format!("d{}", self.depth)
        } else {
            sampling_name(self.sampling)
        };
        let mut s = format!("{} {} {what}", self.format.short(), self.maths.name());
        if self.reference {
            s.push_str(" (ref)");
        }
        s
    }
}

/// `1`, `2x2j`, `4x4r`, `adaptive`: samples as a short word.
pub fn sampling_name(s: whitted::Sampling) -> String {
    match s {
        whitted::Sampling::Centre => "1".to_owned(),
        whitted::Sampling::Regular { n } => format!("{n}x{n}r"),
        whitted::Sampling::Jittered { n } => format!("{n}x{n}"),
        whitted::Sampling::Adaptive { threshold, .. } => format!("adaptive {threshold}"),
    }
}

/// A rendered picture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row by row.
    pub pixels: Vec<Rgb8>,
    /// Camera rays traced.
    pub camera_rays: u64,
}

/// A picture and what it cost on the host.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The picture (the same for every repeat: rendering is deterministic).
    pub picture: Picture,
    /// Median nanoseconds per pixel over the repeats, one thread.
    pub ns_per_pixel: f64,
}

/// The picture size for `width` pixels across, keeping the scene's aspect ratio.
pub fn picture_size(scene: ChartScene<'_>, width: u32) -> (u32, u32) {
    let (w, h) = match scene {
        ChartScene::Minray(file, _) => (file.width, file.height),
        ChartScene::World(file) => (file.settings.width, file.settings.height),
    };
    let height = (f64::from(width) * f64::from(h) / f64::from(w.max(1))).round();
    (width, (height as u32).max(1))
}

/// Renders `config` of `scene` at `width x height`, `repeats` times on one thread.
/// `Err` is the core's refusal (a format that cannot hold the scene's range, say).
pub fn render_config(
    scene: ChartScene<'_>,
    config: &Config,
    (width, height): (u32, u32),
    repeats: u32,
) -> Result<Measured, String> {
    with_real(
        config.format,
        config.maths,
        RenderJob {
            scene,
            config: *config,
            width,
            height,
            repeats,
        },
    )
}

struct RenderJob<'a> {
    scene: ChartScene<'a>,
    config: Config,
    width: u32,
    height: u32,
    repeats: u32,
}

impl InReal for RenderJob<'_> {
    type Output = Result<Measured, String>;

    fn call<R: Real + Sync>(self) -> Self::Output {
        match self.scene {
            ChartScene::Minray(file, variant) => {
                let spheres: Vec<minray::Sphere<R>> =
                    file.spheres.iter().map(minray::Sphere::from_f64).collect();
                let scene =
                    minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
                let settings = minray::Settings {
                    width: self.width,
                    height: self.height,
                    depth: self.config.depth,
                    variant,
                    hit_strategy: cardray::minray::HitStrategy::default_for::<R>(),
                };
                let renderer =
                    minray::Renderer::new(&scene, &settings).map_err(|e| e.to_string())?;
                Ok(time_renders(&renderer, self.repeats))
            }
            ChartScene::World(file) => {
                let settings = whitted::Settings {
                    width: self.width,
                    height: self.height,
                    depth: self.config.depth,
                    sampling: self.config.sampling,
                    seed: file.settings.seed,
                };
                file.data::<R>().with_world(|world| {
                    let renderer = whitted::Renderer::new(world, &settings)
                        .map_err(|e| file.locate(&e).message)?;
                    Ok(time_renders(&renderer, self.repeats))
                })
            }
        }
    }
}

/// Renders the whole picture `repeats` times, pixel by pixel on this thread, and keeps the
/// first picture and the median time.
fn time_renders<P: PixelRenderer + ?Sized>(renderer: &P, repeats: u32) -> Measured {
    let (width, height) = (renderer.width(), renderer.height());
    let mut times = Vec::new();
    let mut picture = None;
    for _ in 0..repeats.max(1) {
        let mut pixels = Vec::with_capacity(width as usize * height as usize);
        let mut rays = 0_u64;
        let started = Instant::now();
        for y in 0..height {
            for x in 0..width {
                let (p, n) = renderer.pixel_and_samples(x, y);
                pixels.push(p);
                rays += u64::from(n);
            }
        }
        let elapsed = started.elapsed().as_nanos() as f64;
        std::hint::black_box(&pixels);
        times.push(elapsed / (f64::from(width) * f64::from(height)).max(1.0));
        picture.get_or_insert(Picture {
            width,
            height,
            pixels,
            camera_rays: rays,
        });
    }
    Measured {
        picture: picture.expect("at least one repeat"),
        ns_per_pixel: median(&mut times),
    }
}

/// The median (the mean of the middle two for an even count); NaN for none.
pub fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

// ---------------------------------------------------------------------------------------
// Error.

/// How far a picture is from the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    /// Peak signal-to-noise ratio in dB (`f64::INFINITY` for identical pictures).
    pub psnr_db: f64,
    /// Mean absolute channel difference, in levels of 255.
    pub mean_abs: f64,
    /// Largest absolute channel difference.
    pub max_abs: u8,
    /// Share (0 to 1) of pixels with some channel more than 2 levels off.
    pub share_off_by_more_than_2: f64,
}

impl ImageError {
    /// Share (0 to 1) of pixels with some channel more than `levels` off (for `analyze`).
    pub fn share_off_by_more_than(a: &[Rgb8], b: &[Rgb8], levels: u8) -> f64 {
        let off = a
            .iter()
            .zip(b)
            .filter(|(p, q)| channel_diffs(p, q).iter().any(|&d| d > levels))
            .count();
        off as f64 / a.len().max(1) as f64
    }
}

fn channel_diffs(p: &Rgb8, q: &Rgb8) -> [u8; 3] {
    [p.r.abs_diff(q.r), p.g.abs_diff(q.g), p.b.abs_diff(q.b)]
}

/// Compares two pictures of the same size, channel by channel.
///
/// # Panics
/// If they differ in length.
pub fn compare(picture: &[Rgb8], reference: &[Rgb8]) -> ImageError {
    assert_eq!(
        picture.len(),
        reference.len(),
        "pictures of different sizes"
    );
    let (mut sum, mut sum_sq, mut max) = (0_u64, 0_u64, 0_u8);
    for (p, q) in picture.iter().zip(reference) {
        for d in channel_diffs(p, q) {
            sum += u64::from(d);
            sum_sq += u64::from(d) * u64::from(d);
            max = max.max(d);
        }
    }
    let channels = (3 * picture.len()).max(1) as f64;
    let mse = sum_sq as f64 / channels;
    let psnr_db = if sum_sq == 0 {
        f64::INFINITY
    } else {
        10.0 * (255.0 * 255.0 / mse).log10()
    };
    ImageError {
        psnr_db,
        mean_abs: sum as f64 / channels,
        max_abs: max,
        share_off_by_more_than_2: ImageError::share_off_by_more_than(picture, reference, 2),
    }
}

// ---------------------------------------------------------------------------------------
// The table.

/// The three cost measures, one panel each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cost {
    /// Host nanoseconds per pixel.
    HostNs,
    /// Emulated Cortex-M0 instructions per pixel.
    M0,
    /// Emulated Cortex-M4F instructions per pixel.
    M4F,
}

impl Cost {
    /// All three, in panel order.
    pub const ALL: [Self; 3] = [Self::HostNs, Self::M0, Self::M4F];

    /// The axis title.
    pub const fn axis(self) -> &'static str {
        match self {
            Self::HostNs => "host ns per pixel (1 thread, median)",
            Self::M0 => "Cortex-M0 instructions per pixel (QEMU)",
            Self::M4F => "Cortex-M4F instructions per pixel (QEMU)",
        }
    }

    /// The firmware target, for the QEMU measures.
    pub const fn target(self) -> Option<&'static str> {
        match self {
            Self::HostNs => None,
            Self::M0 => Some("thumbv6m-none-eabi"),
            Self::M4F => Some("thumbv7em-none-eabihf"),
        }
    }
}

/// One configuration's figures: a row of the CSV, a point of the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The settings.
    pub config: Config,
    /// Picture size.
    pub width: u32,
    /// Picture size.
    pub height: u32,
    /// Camera rays per pixel (0 when not rendered).
    pub rays_per_pixel: f64,
    /// Error against the reference (`None` when not rendered).
    pub error: Option<ImageError>,
    /// The costs, in [`Cost::ALL`] order (`None` where not measured).
    pub cost: [Option<f64>; 3],
    /// Whether the row is on the Pareto front of each cost measure.
    pub pareto: [bool; 3],
    /// Why something is missing, or what to know about the figures.
    pub note: String,
}

impl Row {
    /// The error the chart plots: mean absolute channel error.
    pub fn plotted_error(&self) -> Option<f64> {
        self.error.map(|e| e.mean_abs)
    }
}

/// For points `(cost, error)`, whether each is on the Pareto front: no other point is at
/// most as costly and at most as wrong, and better in one of the two. Points with a NaN
/// coordinate are never on it (and dominate nothing).
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<bool> {
    let valid = |p: &(f64, f64)| !p.0.is_nan() && !p.1.is_nan();
    points
        .iter()
        .map(|p| {
            valid(p)
                && !points
                    .iter()
                    .any(|q| valid(q) && q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
        })
        .collect()
}

/// Marks each row's Pareto membership for every cost measure.
pub fn mark_pareto(rows: &mut [Row]) {
    for (c, _) in Cost::ALL.iter().enumerate() {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| match (r.cost[c], r.plotted_error()) {
                (Some(cost), Some(e)) => (cost, e),
                _ => (f64::NAN, f64::NAN),
            })
            .collect();
        for (row, on) in rows.iter_mut().zip(pareto_front(&points)) {
            row.pareto[c] = on;
        }
    }
}

/// The CSV's columns, in order.
pub const CSV_COLUMNS: [&str; 22] = [
    "scene",
    "label",
    "reference",
    "real",
    "maths",
    "sampling",
    "rays_per_pixel",
    "depth",
    "variant",
    "width",
    "height",
    "psnr_db",
    "mean_abs_error",
    "max_abs_error",
    "share_off_by_more_than_2",
    "host_ns_per_pixel",
    "m0_instructions_per_pixel",
    "m4f_instructions_per_pixel",
    "pareto_host",
    "pareto_m0",
    "pareto_m4f",
    "note",
];

/// The CSV: a header line of [`CSV_COLUMNS`] and one line per row. Missing figures are
/// empty fields; an infinite PSNR (identical pictures) is `inf`.
pub fn csv(scene: &str, variant: Option<minray::Variant>, repeats: u32, rows: &[Row]) -> String {
    let mut out = CSV_COLUMNS.join(",");
    out.push('\n');
    let opt =
        |v: Option<f64>, digits: usize| v.map_or_else(String::new, |v| format!("{v:.digits$}"));
    for r in rows {
        let c = &r.config;
        let e = r.error;
        let psnr = e.map_or_else(String::new, |e| {
            if e.psnr_db.is_infinite() {
                "inf".to_owned()
            } else {
                format!("{:.2}", e.psnr_db)
            }
        });
        let mut note = r.note.clone();
        if r.cost[0].is_some() {
            if !note.is_empty() {
                note.push_str("; ");
            }
            let _ = write!(note, "host cost: median of {repeats}");
        }
        let fields = [
            quote(scene),
            quote(&c.label(variant.is_some())),
            c.reference.to_string(),
            c.format.name().to_owned(),
            c.maths.name().to_owned(),
            sampling_name(c.sampling),
            if r.rays_per_pixel > 0.0 {
                format!("{:.2}", r.rays_per_pixel)
            } else {
                String::new()
            },
            c.depth.to_string(),
            variant.map_or_else(String::new, |v| v.name().to_owned()),
            r.width.to_string(),
            r.height.to_string(),
            psnr,
            e.map_or_else(String::new, |e| format!("{:.5}", e.mean_abs)),
            e.map_or_else(String::new, |e| e.max_abs.to_string()),
            e.map_or_else(String::new, |e| {
                format!("{:.6}", e.share_off_by_more_than_2)
            }),
            opt(r.cost[0], 1),
            opt(r.cost[1], 1),
            opt(r.cost[2], 1),
            r.pareto[0].to_string(),
            r.pareto[1].to_string(),
            r.pareto[2].to_string(),
            quote(&note),
        ];
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

// ---------------------------------------------------------------------------------------
// The configurations.

/// The reference and the configurations of a chart, reference first.
pub fn configurations(scene: ChartScene<'_>) -> Vec<Config> {
    let mut configs = Vec::new();
    let formats = [Format::F64, Format::F32, Format::Q32_32, Format::Q16_16];
    match scene {
        ChartScene::Minray(file, _) => {
            let mut depths = vec![2, file.depth, 5];
            depths.sort_unstable();
            depths.dedup();
            configs.push(Config {
                format: Format::F64,
                maths: Maths::Exact,
                depth: file.depth,
                sampling: whitted::Sampling::Centre,
                reference: true,
            });
            for &format in &formats {
                for maths in [Maths::Exact, Maths::Fast] {
                    for &depth in &depths {
                        if format == Format::F64 && maths == Maths::Exact && depth == file.depth {
                            continue; // the reference itself
                        }
                        configs.push(Config {
                            format,
                            maths,
                            depth,
                            sampling: whitted::Sampling::Centre,
                            reference: false,
                        });
                    }
                }
            }
        }
        ChartScene::World(file) => {
            let depth = file.settings.depth;
            configs.push(Config {
                format: Format::F64,
                maths: Maths::Exact,
                depth,
                sampling: whitted::Sampling::Jittered {
                    n: REFERENCE_SAMPLES,
                },
                reference: true,
            });
            for &format in &formats {
                for maths in [Maths::Exact, Maths::Fast] {
                    for sampling in [
                        whitted::Sampling::Centre,
                        whitted::Sampling::Jittered { n: 2 },
                        whitted::Sampling::Jittered { n: 4 },
                    ] {
                        configs.push(Config {
                            format,
                            maths,
                            depth,
                            sampling,
                            reference: false,
                        });
                    }
                }
            }
        }
    }
    configs
}

/// Rays per axis of a lecture scene's reference (jittered).
pub const REFERENCE_SAMPLES: u32 = 8;

// ---------------------------------------------------------------------------------------
// QEMU.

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

    /// Runs the firmware for `target`; the instructions per pixel it reports, or why not.
    fn instructions_per_pixel(&self, target: &str, run: &FirmwareRun<'_>) -> Result<f64, String> {
        let FirmwareRun {
            scene,
            size: (width, height),
            config,
            variant,
        } = *run;
        let (format, maths) = (config.format, config.maths);
        let (real, fast) = self
            .real_arg(format, maths)
            .ok_or_else(|| format!("the firmware is not built for {} {}", format, maths.name()))?;
        let mut command = Command::new("bash");
        command
            .arg(&self.script)
            .arg(target)
            .arg(scene)
            .arg(width.to_string())
            .current_dir(&self.root)
            .env("REAL", real)
            .env("HEIGHT", height.to_string())
            .env("DEPTH", config.depth.to_string())
            .env("QUIET", "1");
        match variant {
            Some(v) => {
                command.env("VARIANT", v.name());
            }
            None => {
                let (sampling, samples) = match config.sampling {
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
        let want = with_real(format, maths, NameOf);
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

/// One firmware run: the scene, the picture size and the configuration.
#[derive(Clone, Copy, Debug)]
struct FirmwareRun<'a> {
    scene: &'a Path,
    size: (u32, u32),
    config: &'a Config,
    /// The constant set, for minray scenes (`None`: a lecture scene).
    variant: Option<minray::Variant>,
}

/// Writes `bytes` to a temporary file beside `path` and renames it into place, so a failed
/// run never leaves half a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".cardray-").suffix(".partial");
    // Temporary files are private (0600) by default; a chart is an ordinary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut file = builder.tempfile_in(dir)?;
    file.write_all(bytes)?;
    file.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// `Real::NAME` of a format and maths.
struct NameOf;

impl InReal for NameOf {
    type Output = &'static str;
    fn call<R: Real + Sync>(self) -> &'static str {
        R::NAME
    }
}

/// The path of `program` on `PATH`, if any.
fn which(program: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|p| p.join(program))
            .find(|p| p.is_file())
    })
}

// ---------------------------------------------------------------------------------------
// The command.

/// Runs `cardray chart`.
pub fn run(args: &ChartArgs) -> Result<(), String> {
    let any = scene_file::load_any(&args.scene).map_err(|e| e.to_string())?;
    let (scene, variant) = match &any {
        AnyScene::Minray(file) => {
            let variant = match args.minray_variant {
                Some(VariantChoice::Card) => minray::Variant::Card,
                Some(VariantChoice::Listing) => minray::Variant::Listing,
                None => file.variant.unwrap_or_default(),
            };
            (ChartScene::Minray(file, variant), Some(variant))
        }
        AnyScene::World(file) => {
            if args.minray_variant.is_some() {
                return Err("--minray-variant applies to minray scenes only".to_owned());
            }
            (ChartScene::World(file), None)
        }
    };
    let size = picture_size(scene, args.size);
    let say = |s: &str| {
        if !args.quiet {
            eprintln!("cardray chart: {s}");
        }
    };
    let firmware = if args.qemu {
        match (&any, Firmware::find()) {
            (_, Err(why)) => {
                say(&format!("--qemu: {why}; M0 and M4F left empty"));
                Err(why)
            }
            (AnyScene::World(_), Ok(f)) if !f.renders_lecture_scenes() => {
                say("--qemu: the firmware renders minray scenes only; M0 and M4F left empty");
                Err("the firmware renders minray scenes only".to_owned())
            }
            (_, Ok(f)) => Ok(f),
        }
    } else {
        Err("run with --qemu to measure".to_owned())
    };

    let configs = configurations(scene);
    let mut rows: Vec<Row> = Vec::new();
    let mut reference: Option<Vec<Rgb8>> = None;
    for config in &configs {
        let label = config.label(variant.is_some());
        let mut row = Row {
            config: *config,
            width: size.0,
            height: size.1,
            rays_per_pixel: 0.0,
            error: None,
            cost: [None; 3],
            pareto: [false; 3],
            note: String::new(),
        };
        match render_config(scene, config, size, args.repeats) {
            Ok(m) => {
                let pixels = f64::from(size.0) * f64::from(size.1);
                row.rays_per_pixel = m.picture.camera_rays as f64 / pixels;
                let reference = reference.get_or_insert_with(|| m.picture.pixels.clone());
                row.error = Some(compare(&m.picture.pixels, reference));
                row.cost[0] = Some(m.ns_per_pixel);
                say(&format!(
                    "{label}: {:.0} ns/pixel, {}",
                    m.ns_per_pixel,
                    describe_error(row.error.as_ref())
                ));
            }
            Err(why) => {
                if config.reference {
                    return Err(format!("the reference ({label}) was refused: {why}"));
                }
                say(&format!("{label}: skipped: {why}"));
                row.note = format!("skipped: {why}");
            }
        }
        if let (Some(_), Ok(fw)) = (row.error, &firmware) {
            for (slot, cost) in [(1, Cost::M0), (2, Cost::M4F)] {
                let target = cost.target().expect("a firmware target");
                let run = FirmwareRun {
                    scene: &args.scene,
                    size,
                    config,
                    variant,
                };
                match fw.instructions_per_pixel(target, &run) {
                    Ok(ipp) => {
                        say(&format!("{label}: {target}: {ipp:.1} instructions/pixel"));
                        row.cost[slot] = Some(ipp);
                    }
                    Err(why) => {
                        if !row.note.contains(&why) {
                            if !row.note.is_empty() {
                                row.note.push_str("; ");
                            }
                            let _ = write!(row.note, "{target}: {why}");
                        }
                    }
                }
            }
        }
        rows.push(row);
    }
    mark_pareto(&mut rows);

    let name = args.scene.file_name().map_or_else(
        || args.scene.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    if let Some(path) = &args.csv {
        write_atomically(path, csv(&name, variant, args.repeats, &rows).as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let qemu_note = match &firmware {
        Ok(_) => None,
        Err(why) => Some(why.as_str()),
    };
    let title = match scene {
        ChartScene::Minray(file, v) => format!(
            "{name}: {}x{} px, minray ({} constants), reference f64 exact depth {}",
            size.0,
            size.1,
            v.name(),
            file.depth
        ),
        ChartScene::World(file) => format!(
            "{name}: {}x{} px, depth {}, reference f64 exact {n}x{n} jittered",
            size.0,
            size.1,
            file.settings.depth,
            n = REFERENCE_SAMPLES
        ),
    };
    draw_chart(&args.output, &title, variant.is_some(), &rows, qemu_note)?;
    say(&format!("wrote {}", args.output.display()));
    Ok(())
}

fn describe_error(e: Option<&ImageError>) -> String {
    match e {
        None => "not rendered".to_owned(),
        Some(e) if e.psnr_db.is_infinite() => "identical".to_owned(),
        Some(e) => format!(
            "{:.1} dB, mean {:.3}, max {}, {:.2} % off by > 2",
            e.psnr_db,
            e.mean_abs,
            e.max_abs,
            100.0 * e.share_off_by_more_than_2
        ),
    }
}

// ---------------------------------------------------------------------------------------
// The picture.

/// Registers the embedded font under plotters' default family, once.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        use plotters::style::FontStyle;
        // DejaVu Sans is a valid font; a failure would only leave the text out.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Panel size in pixels.
const PANEL: (u32, u32) = (820, 680);
/// Width of the one panel of a chart without emulated measures.
const SINGLE_PANEL_WIDTH: u32 = 1500;
/// Height of the title band.
const TITLE: u32 = 108;

fn format_colour(format: Format) -> plotters::style::RGBColor {
    use plotters::style::RGBColor;
    match format {
        Format::F64 => RGBColor(31, 88, 180),
        Format::F32 => RGBColor(30, 150, 60),
        Format::Q32_32 => RGBColor(230, 130, 0),
        Format::Q16_16 => RGBColor(200, 30, 40),
    }
}

/// Draws the chart: one panel per cost measure, error against cost on log axes.
pub fn draw_chart(
    path: &Path,
    title: &str,
    minray: bool,
    rows: &[Row],
    qemu_note: Option<&str>,
) -> Result<(), String> {
    use plotters::prelude::*;
    register_font();
    // A panel per cost measure that has figures; the others are named in the title band.
    let measured: Vec<(usize, Cost)> = Cost::ALL
        .into_iter()
        .enumerate()
        .filter(|&(c, cost)| cost == Cost::HostNs || rows.iter().any(|r| r.cost[c].is_some()))
        .collect();
    let panel_width = if measured.len() == 1 {
        SINGLE_PANEL_WIDTH
    } else {
        PANEL.0
    };
    let (w, h) = (panel_width * measured.len() as u32, PANEL.1 + TITLE);
    let mut buffer = vec![255_u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(txt)?;
        let (top, body) = root.split_vertically(TITLE);
        top.draw(&Text::new(
            title.to_owned(),
            (20, 8),
            ("sans-serif", 26).into_font().style(FontStyle::Bold),
        ))
        .map_err(txt)?;
        for (line, text) in [
            "colour: number format (f64 blue, f32 green, Q32.32 orange, Q16.16 red); \
             circle: exact maths, triangle: fast maths",
            "black line and rings: the Pareto front (nothing is both cheaper and more \
             accurate); points on the grey bottom line equal the reference",
        ]
        .into_iter()
        .enumerate()
        {
            top.draw(&Text::new(
                text.to_owned(),
                (20, 40 + 20 * line as i32),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(txt)?;
        }
        let missing: Vec<&str> = Cost::ALL
            .iter()
            .filter(|cost| !measured.iter().any(|(_, m)| m == *cost))
            .map(|cost| match cost {
                Cost::M0 => "Cortex-M0",
                Cost::M4F => "Cortex-M4F",
                Cost::HostNs => "host",
            })
            .collect();
        if !missing.is_empty() {
            top.draw(&Text::new(
                format!(
                    "{} instructions per pixel not measured: {}",
                    missing.join(" and "),
                    qemu_note.unwrap_or("the firmware is not built for these formats")
                ),
                (20, 80),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(txt)?;
        }
        let panels = body.split_evenly((1, measured.len()));
        for (panel, &(c, cost)) in panels.iter().zip(&measured) {
            draw_panel(panel, c, cost, minray, rows, qemu_note)?;
        }
        root.present().map_err(txt)?;
    }
    let image = image::RgbImage::from_raw(w, h, buffer).ok_or("chart buffer size")?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    write_atomically(path, &png).map_err(|e| format!("{}: {e}", path.display()))
}

/// An axis number without needless digits: `0.001`, `2.5`, `300`, `12k`, `3.4M`.
fn compact(v: f64) -> String {
    let a = v.abs();
    if a >= 1e6 {
        format!("{}M", trim(v / 1e6))
    } else if a >= 1e4 {
        format!("{}k", trim(v / 1e3))
    } else {
        trim(v)
    }
}

/// `v` with at most three significant digits, trailing zeros removed.
fn trim(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// A box in pixels: top-left and bottom-right corners.
type LabelBox = ((i32, i32), (i32, i32));

/// Font size of point labels.
const LABEL_SIZE: u32 = 13;

/// The offset from its point (at pixel `centre`) of a label that overlaps nothing in
/// `placed`, trying positions around the point nearest first, and records its box. When
/// every position overlaps, the one overlapping least wins.
fn place_label(
    placed: &mut Vec<LabelBox>,
    centre: (i32, i32),
    label: &str,
    area: LabelBox,
) -> (i32, i32) {
    // DejaVu Sans at 13 px: about 7 px a character, 13 px high.
    let (w, h) = (7 * label.chars().count() as i32, 14);
    let mut candidates = Vec::new();
    for ring in 0..4 {
        let d = 4 + 9 * ring;
        for (dx, dy) in [
            (8 + d, -h / 2 - d),
            (8 + d, -h / 2 + d),
            (-w - 8 - d, -h / 2 - d),
            (-w - 8 - d, -h / 2 + d),
            (-w / 2, -h - 6 - d),
            (-w / 2, 6 + d),
        ] {
            candidates.push((dx, dy));
        }
    }
    let overlap = |a: LabelBox, b: LabelBox| {
        let x = (a.1.0.min(b.1.0) - a.0.0.max(b.0.0)).max(0);
        let y = (a.1.1.min(b.1.1) - a.0.1.max(b.0.1)).max(0);
        x * y
    };
    let rect = |(dx, dy): (i32, i32)| {
        let x = centre.0 + dx;
        let y = centre.1 + dy;
        ((x, y), (x + w, y + h))
    };
    let cost = |offset: (i32, i32)| {
        let r = rect(offset);
        let outside = (area.0.0 - r.0.0).max(0)
            + (r.1.0 - area.1.0).max(0)
            + (area.0.1 - r.0.1).max(0)
            + (r.1.1 - area.1.1).max(0);
        placed.iter().map(|&p| overlap(r, p)).sum::<i32>() + 50 * outside
    };
    let best = candidates
        .iter()
        .copied()
        .find(|&c| cost(c) == 0)
        .unwrap_or_else(|| {
            candidates
                .iter()
                .copied()
                .min_by_key(|&c| cost(c))
                .unwrap_or((8, -h / 2))
        });
    placed.push(rect(best));
    best
}

/// A plotting error as text.
fn txt<E: fmt::Display>(e: E) -> String {
    e.to_string()
}

type Area<'a> =
    plotters::drawing::DrawingArea<plotters::prelude::BitMapBackend<'a>, plotters::coord::Shift>;

fn draw_panel(
    panel: &Area<'_>,
    c: usize,
    cost: Cost,
    minray: bool,
    rows: &[Row],
    qemu_note: Option<&str>,
) -> Result<(), String> {
    use plotters::prelude::*;
    let points: Vec<(&Row, f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((r, r.cost[c]?, r.plotted_error()?)))
        .collect();
    if points.is_empty() {
        let why = match cost {
            Cost::HostNs => "nothing rendered".to_owned(),
            _ => format!(
                "not measured: {}",
                qemu_note.unwrap_or("the firmware supports none of these formats")
            ),
        };
        panel
            .draw(&Text::new(
                cost.axis().to_owned(),
                (30, 30),
                ("sans-serif", 20).into_font(),
            ))
            .map_err(txt)?;
        panel
            .draw(&Text::new(why, (30, 70), ("sans-serif", 16).into_font()))
            .map_err(txt)?;
        return Ok(());
    }
    // Identical pictures (error 0) sit on a floor line below the least non-zero error.
    let least = points
        .iter()
        .map(|p| p.2)
        .filter(|&e| e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if least.is_finite() { least / 4.0 } else { 1e-3 };
    let most = points.iter().map(|p| p.2).fold(floor, f64::max);
    let (lo, hi) = points.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), p| {
        (lo.min(p.1), hi.max(p.1))
    });
    let x_range = (lo / 1.6)..(hi * 2.6);
    let y_range = (floor / 2.0)..(most * 3.0);
    let mut chart = ChartBuilder::on(panel)
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .caption(cost.axis(), ("sans-serif", 20))
        .build_cartesian_2d(x_range.log_scale(), y_range.log_scale())
        .map_err(txt)?;
    chart
        .configure_mesh()
        .x_desc(cost.axis())
        .y_desc("mean abs channel error vs reference (levels of 255)")
        .x_labels(6)
        .y_labels(8)
        .x_label_formatter(&|v| compact(*v))
        .y_label_formatter(&|v| compact(*v))
        .light_line_style(RGBColor(238, 238, 238))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(txt)?;
    let y = |e: f64| if e > 0.0 { e } else { floor };
    chart
        .draw_series(LineSeries::new(
            [(lo / 1.6, floor), (hi * 2.6, floor)],
            RGBColor(170, 170, 170).stroke_width(1),
        ))
        .map_err(txt)?;
    let mut front: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0.pareto[c])
        .map(|p| (p.1, y(p.2)))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    // A staircase: what the cheapest configuration up to each cost achieves.
    let mut steps = Vec::new();
    for (i, &(x, e)) in front.iter().enumerate() {
        if i > 0 {
            steps.push((x, front[i - 1].1));
        }
        steps.push((x, e));
    }
    chart
        .draw_series(LineSeries::new(steps, BLACK.stroke_width(2)))
        .map_err(txt)?;
    for &(x, e) in &front {
        chart
            .draw_series(std::iter::once(Circle::new(
                (x, e),
                10,
                BLACK.stroke_width(2),
            )))
            .map_err(txt)?;
    }
    // Labels are placed one by one where they cover no point and no earlier label.
    let area = chart.plotting_area().get_pixel_range();
    let area = ((area.0.start, area.1.start), (area.0.end, area.1.end));
    let mut placed: Vec<LabelBox> = points
        .iter()
        .map(|&(_, x, e)| {
            let (px, py) = chart.backend_coord(&(x, y(e)));
            ((px - 7, py - 7), (px + 7, py + 7))
        })
        .collect();
    for &(row, x, e) in &points {
        let colour = format_colour(row.config.format);
        let at = (x, y(e));
        match row.config.maths {
            Maths::Exact => {
                chart
                    .draw_series(std::iter::once(Circle::new(at, 6, colour.filled())))
                    .map_err(txt)?;
            }
            Maths::Fast => {
                chart
                    .draw_series(std::iter::once(TriangleMarker::new(at, 8, colour.filled())))
                    .map_err(txt)?;
            }
        }
        let label = row.config.label(minray);
        let centre = chart.backend_coord(&at);
        let offset = place_label(&mut placed, centre, &label, area);
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(at)
                    + Text::new(
                        label,
                        offset,
                        ("sans-serif", LABEL_SIZE).into_font().color(&colour),
                    ),
            ))
            .map_err(txt)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn px(r: u8, g: u8, b: u8) -> Rgb8 {
        Rgb8::new(r, g, b)
    }

    #[test]
    fn identical_pictures_have_infinite_psnr_and_no_error() {
        let a = vec![px(1, 2, 3), px(200, 100, 0)];
        let e = compare(&a, &a);
        assert!(e.psnr_db.is_infinite() && e.psnr_db > 0.0);
        assert_eq!(
            (e.mean_abs, e.max_abs, e.share_off_by_more_than_2),
            (0.0, 0, 0.0)
        );
        // And the CSV says `inf`, not `NaN` or a huge number.
        let row = Row {
            config: Config {
                format: Format::F64,
                maths: Maths::Exact,
                depth: 3,
                sampling: whitted::Sampling::Centre,
                reference: true,
            },
            width: 2,
            height: 1,
            rays_per_pixel: 1.0,
            error: Some(e),
            cost: [Some(10.0), None, None],
            pareto: [true, false, false],
            note: String::new(),
        };
        let text = csv("s.h", Some(minray::Variant::Listing), 3, &[row]);
        let line = text.lines().nth(1).unwrap();
        assert!(line.contains(",inf,"), "{line}");
    }

    #[test]
    fn psnr_mean_max_and_share_of_a_known_difference() {
        let a = vec![px(0, 0, 0); 4];
        let mut b = a.clone();
        b[0] = px(3, 0, 0); // off by 3: counts
        b[1] = px(0, 2, 0); // off by 2: does not
        let e = compare(&b, &a);
        // MSE = (9 + 4) / 12 channels.
        let want = 10.0 * (255.0_f64 * 255.0 / (13.0 / 12.0)).log10();
        assert!((e.psnr_db - want).abs() < 1e-9, "{}", e.psnr_db);
        assert!((e.mean_abs - 5.0 / 12.0).abs() < 1e-12);
        assert_eq!(e.max_abs, 3);
        assert_eq!(e.share_off_by_more_than_2, 0.25);
    }

    #[test]
    fn pareto_front_keeps_only_undominated_points() {
        let points = [
            (1.0, 10.0),     // cheapest: on
            (2.0, 5.0),      // on
            (3.0, 5.0),      // same error, dearer: off
            (2.0, 8.0),      // dominated by (2, 5): off
            (10.0, 0.0),     // most accurate: on
            (10.0, 0.0),     // an equal twin is not dominated: on
            (f64::NAN, 0.0), // not measured: off, and dominates nothing
            (0.5, f64::NAN),
        ];
        assert_eq!(
            pareto_front(&points),
            [true, true, false, false, true, true, false, false]
        );
        assert!(pareto_front(&[]).is_empty());
    }

    #[test]
    fn mark_pareto_is_per_cost_measure() {
        let row = |host: f64, m0: Option<f64>, err: f64| Row {
            config: Config {
                format: Format::F32,
                maths: Maths::Exact,
                depth: 3,
                sampling: whitted::Sampling::Centre,
                reference: false,
            },
            width: 1,
            height: 1,
            rays_per_pixel: 1.0,
            error: Some(ImageError {
                psnr_db: 40.0,
                mean_abs: err,
                max_abs: 1,
                share_off_by_more_than_2: 0.0,
            }),
            cost: [Some(host), m0, None],
            pareto: [false; 3],
            note: String::new(),
        };
        // Cheap on the host but dear on the M0, and the other way round.
        let mut rows = vec![
            row(1.0, Some(100.0), 1.0),
            row(2.0, Some(10.0), 0.5),
            row(3.0, None, 2.0),
        ];
        mark_pareto(&mut rows);
        assert_eq!(
            rows.iter().map(|r| r.pareto).collect::<Vec<_>>(),
            [
                [true, false, false],
                [true, true, false],
                [false, false, false],
            ]
        );
    }

    #[test]
    fn csv_has_the_documented_columns_in_every_line() {
        let text = csv(
            "minray.h",
            Some(minray::Variant::Card),
            5,
            &[Row {
                config: Config {
                    format: Format::Q16_16,
                    maths: Maths::Fast,
                    depth: 2,
                    sampling: whitted::Sampling::Centre,
                    reference: false,
                },
                width: 8,
                height: 8,
                rays_per_pixel: 0.0,
                error: None,
                cost: [None; 3],
                pareto: [false; 3],
                note: "skipped: sphere 4: distances up to 181 fit Q16.16, \"too far\"".to_owned(),
            }],
        );
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), CSV_COLUMNS.join(","));
        let line = lines.next().unwrap();
        assert!(
            line.starts_with("minray.h,Q16 fast d2,false,Q16.16,fast,1,,2,card,8,8,,,,,,,,"),
            "{line}"
        );
        // The note is quoted (it holds a comma and quotes): split respecting quotes.
        let fields = split_csv(line);
        assert_eq!(fields.len(), CSV_COLUMNS.len(), "{fields:?}");
        assert_eq!(
            fields[CSV_COLUMNS.len() - 1],
            "skipped: sphere 4: distances up to 181 fit Q16.16, \"too far\""
        );
        assert!(lines.next().is_none());
    }

    fn split_csv(line: &str) -> Vec<String> {
        let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
        let mut chars = line.chars().peekable();
        while let Some(ch) = chars.next() {
            match ch {
                '"' if quoted && chars.peek() == Some(&'"') => {
                    field.push('"');
                    chars.next();
                }
                '"' => quoted = !quoted,
                ',' if !quoted => fields.push(std::mem::take(&mut field)),
                _ => field.push(ch),
            }
        }
        fields.push(field);
        fields
    }

    fn minray_file() -> SceneFile {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes/minray.h");
        scene_file::load(&path).unwrap()
    }

    #[test]
    fn configurations_cover_formats_maths_and_depths_with_the_reference_first() {
        let file = minray_file();
        let configs = configurations(ChartScene::Minray(&file, minray::Variant::Listing));
        assert!(configs[0].reference && configs[0].format == Format::F64);
        assert_eq!(configs.iter().filter(|c| c.reference).count(), 1);
        // 4 formats x 2 maths x depths {2, 3, 5}, the reference being one of them.
        assert_eq!(configs.len(), 24);
        assert!(
            configs
                .iter()
                .any(|c| c.format == Format::Q16_16 && c.maths == Maths::Fast && c.depth == 5)
        );
    }

    #[test]
    fn a_small_minray_chart_renders_and_its_reference_is_exact() {
        let file = minray_file();
        let scene = ChartScene::Minray(&file, minray::Variant::Card);
        let configs = configurations(scene);
        let size = picture_size(scene, 12);
        assert_eq!(size, (12, 12));
        let reference = render_config(scene, &configs[0], size, 1).unwrap();
        assert_eq!(reference.picture.pixels.len(), 144);
        assert_eq!(reference.picture.camera_rays, 144);
        let again = render_config(scene, &configs[0], size, 2).unwrap();
        assert!(
            compare(&again.picture.pixels, &reference.picture.pixels)
                .psnr_db
                .is_infinite()
        );
        let q16 = Config {
            format: Format::Q16_16,
            maths: Maths::Fast,
            ..configs[0]
        };
        let m = render_config(scene, &q16, size, 1).unwrap();
        assert!(compare(&m.picture.pixels, &reference.picture.pixels).psnr_db > 30.0);
    }

    #[test]
    fn axis_numbers_are_compact() {
        assert_eq!(compact(0.001), "0.001");
        assert_eq!(compact(0.000_123_4), "0.000123");
        assert_eq!(compact(2.5), "2.5");
        assert_eq!(compact(300.0), "300");
        assert_eq!(compact(4000.0), "4000");
        assert_eq!(compact(12_000.0), "12k");
        assert_eq!(compact(3_400_000.0), "3.4M");
    }

    #[test]
    fn chart_png_has_a_panel_per_measured_cost_and_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("chart.png");
        let rows: Vec<Row> = [(Format::F64, 100.0, 0.0), (Format::Q16_16, 50.0, 1.5)]
            .iter()
            .map(|&(format, ns, err)| Row {
                config: Config {
                    format,
                    maths: Maths::Exact,
                    depth: 3,
                    sampling: whitted::Sampling::Centre,
                    reference: format == Format::F64,
                },
                width: 4,
                height: 4,
                rays_per_pixel: 1.0,
                error: Some(ImageError {
                    psnr_db: if err == 0.0 { f64::INFINITY } else { 30.0 },
                    mean_abs: err,
                    max_abs: 3,
                    share_off_by_more_than_2: 0.1,
                }),
                cost: [Some(ns), Some(ns * 10.0), None],
                pareto: [true, true, false],
                note: String::new(),
            })
            .collect();
        draw_chart(&path, "test", true, &rows, Some("not measured")).unwrap();
        let image = image::open(&path).unwrap().to_rgb8();
        // Host and M0 have figures, the M4F none: two panels, the M4F named in the title.
        assert_eq!(image.dimensions(), (PANEL.0 * 2, PANEL.1 + TITLE));
        // Text was drawn: the title band is not blank.
        let dark = (0..600)
            .flat_map(|x| (0..TITLE).map(move |y| (x, y)))
            .filter(|&(x, y)| image.get_pixel(x, y).0[0] < 100)
            .count();
        assert!(dark > 100, "{dark}");
    }
}
