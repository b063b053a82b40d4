//! `cardray chart`: speed against accuracy for one scene.
//!
//! Renders the scene in every number format x maths x samples per pixel (lecture scenes:
//! one ray, 2 x 2 and 4 x 4 jittered) or depth (minray scenes: 2, the scene's, 5), compares
//! each picture with a reference (`f64`, exact maths; lecture scenes 8 x 8 jittered) and
//! measures its cost: host nanoseconds per pixel ([`measure`]) and with `--qemu` the
//! firmware's instructions per pixel on a Cortex-M0, M4F and M7 ([`crate::qemu`]; the M7,
//! whose FPU does `f64` and `f32`, in those two formats). It writes
//! a PNG ([`plot`]: error against cost, the [`pareto`] front marked) and a [`mod@csv`] table.

use std::fmt::Write as _;
use std::path::PathBuf;

use cardray::{Rgb8, minray, whitted};
use clap::Args;

use crate::formats::{Format, Maths};
use crate::output::{refuse_output_over_input, write_all_atomically};
use crate::qemu::{self, Firmware, FirmwareRun};
use crate::render::{Job, MinraySettings};
use crate::scene_file::{self, AnyScene, SceneFile, WorldFile};

pub mod accel;
pub mod csv;
pub mod measure;
pub mod pareto;
pub mod plot;

pub use csv::{CSV_COLUMNS, INSTRUCTION_COLUMNS, csv, read_instructions};
pub use measure::{ImageError, Measured, Picture, median, picture_size, render_config};
pub use pareto::{mark_pareto, pareto_front};
pub use plot::draw_chart;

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
    /// Also count instructions per pixel on the emulated Cortex-M0, M4F and M7
    /// (`examples/firmware/qemu.sh`, every format and maths it builds, on the M7 `f64` and
    /// `f32`; minray and lecture scenes).
    #[arg(long)]
    pub qemu: bool,
    /// Take the instructions per pixel from an earlier `--qemu` run's CSV of the same scene
    /// and size instead of running QEMU again (the counts are exact; the firmware must be
    /// the same): the host timings are measured afresh.
    #[arg(long, value_name = "CSV", conflicts_with = "qemu")]
    pub instructions_from: Option<PathBuf>,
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

/// A scene of either renderer, with the settings every configuration shares.
#[derive(Clone, Copy, Debug)]
pub enum ChartScene<'a> {
    /// A minray scene and the constant set to render it with.
    Minray(&'a SceneFile, minray::Variant),
    /// A lecture scene.
    World(&'a WorldFile),
}

impl<'a> ChartScene<'a> {
    /// The loaded scene with `--minray-variant` (refused for a lecture scene; by default
    /// the scene's choice, else listing).
    pub fn of(scene: &'a AnyScene, variant: Option<VariantChoice>) -> Result<Self, String> {
        match scene {
            AnyScene::Minray(file) => Ok(Self::Minray(
                file,
                match variant {
                    Some(VariantChoice::Card) => minray::Variant::Card,
                    Some(VariantChoice::Listing) => minray::Variant::Listing,
                    None => file.variant.unwrap_or_default(),
                },
            )),
            AnyScene::World(file) => match variant {
                Some(_) => Err("--minray-variant applies to minray scenes only".to_owned()),
                None => Ok(Self::World(file)),
            },
        }
    }

    /// The render of `config` at `(width, height)`.
    pub fn job(&self, config: &Config, (width, height): (u32, u32)) -> Job<'_> {
        match *self {
            Self::Minray(file, variant) => Job::Minray {
                file,
                settings: MinraySettings {
                    width,
                    height,
                    depth: config.depth,
                    variant,
                    hit_strategy: None,
                },
            },
            Self::World(file) => Job::World {
                file,
                settings: whitted::Settings {
                    width,
                    height,
                    depth: config.depth,
                    sampling: config.sampling,
                    seed: file.settings.seed,
                    first_hit: file.settings.first_hit,
                },
                accel: file.accel,
            },
        }
    }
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

/// The four cost measures, one panel each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cost {
    /// Host nanoseconds per pixel.
    HostNs,
    /// Emulated Cortex-M0 instructions per pixel.
    M0,
    /// Emulated Cortex-M4F instructions per pixel.
    M4F,
    /// Emulated Cortex-M7 instructions per pixel (`f64` and `f32`: its FPU's formats).
    M7,
}

impl Cost {
    /// All four, in panel order.
    pub const ALL: [Self; 4] = [Self::HostNs, Self::M0, Self::M4F, Self::M7];

    /// The axis title.
    pub const fn axis(self) -> &'static str {
        match self {
            Self::HostNs => "host ns per pixel (1 thread, median)",
            Self::M0 => "Cortex-M0 instructions per pixel (QEMU)",
            Self::M4F => "Cortex-M4F instructions per pixel (QEMU)",
            Self::M7 => "Cortex-M7 instructions per pixel (QEMU; f64 and f32)",
        }
    }

    /// The board's name in the chart's notes.
    pub const fn name(self) -> &'static str {
        match self {
            Self::HostNs => "host",
            Self::M0 => "Cortex-M0",
            Self::M4F => "Cortex-M4F",
            Self::M7 => "Cortex-M7",
        }
    }

    /// The firmware board, for the QEMU measures.
    pub const fn board(self) -> Option<qemu::Board> {
        match self {
            Self::HostNs => None,
            Self::M0 => Some(qemu::Board::CORTEX_M0),
            Self::M4F => Some(qemu::Board::CORTEX_M4F),
            Self::M7 => Some(qemu::Board::CORTEX_M7),
        }
    }

    /// Whether this measure is taken for `format`: the M7 only in the formats of its
    /// double-precision FPU (the fixed-point figures would repeat the M4F's integer code).
    pub const fn measures(self, format: Format) -> bool {
        match self {
            Self::M7 => matches!(format, Format::F64 | Format::F32),
            Self::HostNs | Self::M0 | Self::M4F => true,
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
    pub cost: [Option<f64>; Cost::ALL.len()],
    /// Whether the row is on the Pareto front of each cost measure.
    pub pareto: [bool; Cost::ALL.len()],
    /// Why something is missing, or what to know about the figures.
    pub note: String,
}

impl Row {
    /// The error the chart plots: mean absolute channel error.
    pub fn plotted_error(&self) -> Option<f64> {
        self.error.map(|e| e.mean_abs)
    }
}

/// The reference and the configurations of a chart, reference first.
pub fn configurations(scene: ChartScene<'_>) -> Vec<Config> {
    let mut configs = Vec::new();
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
            for format in Format::LISTED {
                for maths in Maths::ALL {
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
            for format in Format::LISTED {
                for maths in Maths::ALL {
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

/// Runs `cardray chart`.
pub fn run(args: &ChartArgs) -> Result<(), String> {
    let mut outputs = vec![args.output.as_path()];
    outputs.extend(args.csv.as_deref());
    refuse_output_over_input(&outputs, &[&args.scene]).map_err(|e| e.to_string())?;
    let any = scene_file::load_any(&args.scene).map_err(|e| e.to_string())?;
    // The meshes the scene reads are inputs too.
    refuse_output_over_input(&outputs, &crate::render::inputs(&args.scene, &any))
        .map_err(|e| e.to_string())?;
    let scene = ChartScene::of(&any, args.minray_variant)?;
    let variant = match scene {
        ChartScene::Minray(_, variant) => Some(variant),
        ChartScene::World(_) => None,
    };
    let size = picture_size(scene, args.size);
    let say = |s: &str| {
        if !args.quiet {
            eprintln!("cardray chart: {s}");
        }
    };
    let name = args.scene.file_name().map_or_else(
        || args.scene.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let earlier = match &args.instructions_from {
        Some(path) => Some((path, read_instructions(path, &name, size)?)),
        None => None,
    };
    let firmware = if args.qemu {
        match (&any, Firmware::find()) {
            (_, Err(why)) => {
                say(&format!("--qemu: {why}; M0, M4F and M7 left empty"));
                Err(why)
            }
            (AnyScene::World(_), Ok(f)) if !f.renders_lecture_scenes() => {
                say("--qemu: the firmware renders minray scenes only; M0, M4F and M7 left empty");
                Err("the firmware renders minray scenes only".to_owned())
            }
            (_, Ok(f)) => Ok(f),
        }
    } else if let Some((path, _)) = &earlier {
        Err(format!("instructions from {}", path.display()))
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
            cost: [None; Cost::ALL.len()],
            pareto: [false; Cost::ALL.len()],
            note: String::new(),
        };
        match render_config(scene, config, size, args.repeats) {
            Ok(m) => {
                let pixels = f64::from(size.0) * f64::from(size.1);
                row.rays_per_pixel = m.picture.camera_rays as f64 / pixels;
                let reference = reference.get_or_insert_with(|| m.picture.pixels.clone());
                row.error = Some(ImageError::of(&m.picture.pixels, reference));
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
        if let (Some(_), Some((path, counts))) = (row.error, &earlier) {
            let label = config.label(variant.is_some());
            match counts.get(&label) {
                Some(counts) => {
                    for (slot, count) in row.cost.iter_mut().skip(1).zip(counts) {
                        *slot = *count;
                    }
                    if counts.iter().any(Option::is_some) {
                        if !row.note.is_empty() {
                            row.note.push_str("; ");
                        }
                        let _ = write!(
                            row.note,
                            "instructions: an earlier --qemu run ({})",
                            path.display()
                        );
                    }
                }
                None => {
                    if !row.note.is_empty() {
                        row.note.push_str("; ");
                    }
                    let _ = write!(row.note, "no instructions in {}", path.display());
                }
            }
        }
        if let (Some(_), Ok(fw)) = (row.error, &firmware) {
            for (slot, cost) in Cost::ALL.into_iter().enumerate() {
                let Some(board) = cost.board() else {
                    continue;
                };
                if !cost.measures(config.format) {
                    continue;
                }
                let target = board.name;
                let run = FirmwareRun {
                    scene: &args.scene,
                    size,
                    format: config.format,
                    maths: config.maths,
                    depth: config.depth,
                    sampling: config.sampling,
                    variant,
                };
                match fw.instructions_per_pixel(board, &run) {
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

    let table = args
        .csv
        .as_ref()
        .map(|_| csv(&name, variant, args.repeats, &rows));
    let qemu_note = match (&firmware, &earlier) {
        (Ok(_), _) | (_, Some(_)) => None,
        (Err(why), None) => Some(why.as_str()),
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
    let png = draw_chart(&title, variant.is_some(), &rows, qemu_note)?;
    let mut files: Vec<(&std::path::Path, &[u8])> = vec![(&args.output, &png)];
    if let (Some(path), Some(table)) = (&args.csv, &table) {
        files.push((path, table.as_bytes()));
    }
    write_all_atomically(&files).map_err(|e| e.to_string())?;
    say(&format!("wrote {}", args.output.display()));
    if let Some(path) = &args.csv {
        say(&format!("wrote {}", path.display()));
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
            ImageError::of(&again.picture.pixels, &reference.picture.pixels)
                .psnr_db
                .is_infinite()
        );
        let q16 = Config {
            format: Format::Q16_16,
            maths: Maths::Fast,
            ..configs[0]
        };
        let m = render_config(scene, &q16, size, 1).unwrap();
        assert!(ImageError::of(&m.picture.pixels, &reference.picture.pixels).psnr_db > 30.0);
    }
}
