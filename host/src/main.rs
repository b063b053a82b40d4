//! `cardray`: renders minray and lecture scenes from the command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use cardray::{MAX_DEPTH, MAX_SIDE, Real, RenderError, SceneError, minray};
use cardray_host::analyze;
use cardray_host::output::{AtomicPicture, PictureFormat};
use cardray_host::parallel::{self, Threads};
use cardray_host::scene_file::{self, AnyScene, SceneFile};
use clap::{Args, Parser, Subcommand, ValueEnum};

mod render_world;

/// The business-card ray tracer, done properly.
#[derive(Debug, Parser)]
#[command(name = "cardray", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Render a scene file (a minray `ray.h` header or a TOML scene) to PPM or PNG.
    Render(RenderArgs),
    /// Write a scene file as Rust source (static arrays) for firmware to `include!`.
    Bake(BakeArgs),
    /// Chart error against cost for every number format, maths and sampling (PNG and CSV).
    Chart(cardray_host::chart::ChartArgs),
    /// Report what a scene needs: number format, capacities, stack, primitives, features.
    Analyze(cardray_host::analyze::AnalyzeArgs),
}

#[derive(Debug, Args)]
struct BakeArgs {
    /// The scene: a minray contest header (`.h`) or a TOML scene (`.toml`, minray's or the
    /// lecture renderer's).
    scene: PathBuf,
    /// The Rust file to write.
    #[arg(short, long)]
    output: PathBuf,
    /// Number format of the statics.
    #[arg(long, value_enum, default_value_t = RealArg::F32)]
    real: RealArg,
    /// Square roots and trigonometry: `exact` or `fast` (`cardray::Fast<T>`; the firmware
    /// then needs the core's `fast-math` feature).
    #[arg(long, value_enum, default_value_t = MathArg::Exact)]
    math: MathArg,
    /// Square picture of N x N pixels (overrides the scene's size).
    #[arg(long, value_name = "N",
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    size: Option<u32>,
    /// Recursion depth (overrides the scene's depth).
    #[arg(long, value_name = "D",
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_DEPTH)))]
    depth: Option<u32>,
    /// minray scenes: the constant set. Default: the scene's choice, else listing.
    #[arg(long, value_enum)]
    minray_variant: Option<VariantArg>,
    /// Lecture scenes: where a pixel's camera rays go (overrides `[render] sampling`).
    #[arg(long, value_enum)]
    sampling: Option<SamplingArg>,
    /// Lecture scenes: rays per axis for regular and jittered sampling.
    #[arg(long, value_name = "N",
          value_parser = clap::value_parser!(u32).range(1..=i64::from(cardray::whitted::MAX_SAMPLES_PER_AXIS)))]
    samples: Option<u32>,
    /// Lecture scenes: the random seed of jitter, lens and area-light samples.
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
}

#[derive(Debug, Args)]
struct RenderArgs {
    /// The scene: a minray contest header (`.h`) or a TOML scene (`.toml`).
    scene: PathBuf,
    /// The picture to write; `.ppm` (binary P6) or `.png`.
    #[arg(short, long)]
    output: PathBuf,
    /// Square picture of N x N pixels (overrides the scene's SIZE).
    #[arg(long, value_name = "N", conflicts_with_all = ["width", "height"],
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    size: Option<u32>,
    /// Picture width (with --height; overrides the scene's size).
    #[arg(long, value_name = "W", requires = "height",
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    width: Option<u32>,
    /// Picture height (with --width).
    #[arg(long, value_name = "H", requires = "width",
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    height: Option<u32>,
    /// Number format to compute in.
    #[arg(long, value_enum, default_value_t = RealArg::F64)]
    real: RealArg,
    /// Square roots and trigonometry: `exact` (libm, correctly rounded) or `fast`
    /// (micromath's approximations with Newton steps), for any number format.
    #[arg(long, value_enum, default_value_t = MathArg::Exact)]
    math: MathArg,
    /// minray's constant set: `listing` (the lecture notes' program, with its "sky") or
    /// `card` (the 1987 business card). Default: the scene's choice, else listing.
    #[arg(long, value_enum)]
    minray_variant: Option<VariantArg>,
    /// Recursion depth (overrides the scene's DEPTH; 1 = primary rays only).
    #[arg(long, value_name = "D",
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_DEPTH)))]
    depth: Option<u32>,
    /// Hit-test arithmetic. Default: `original` in f64 (byte-identical to minray),
    /// `robust` in f32 (no shadow acne).
    #[arg(long, value_enum)]
    hit_strategy: Option<StrategyArg>,
    /// Lecture scenes: where a pixel's camera rays go (overrides `[render] sampling`).
    #[arg(long, value_enum)]
    sampling: Option<SamplingArg>,
    /// Lecture scenes: rays per axis for regular and jittered sampling (N x N a pixel).
    #[arg(long, value_name = "N",
          value_parser = clap::value_parser!(u32).range(1..=i64::from(cardray::whitted::MAX_SAMPLES_PER_AXIS)))]
    samples: Option<u32>,
    /// Lecture scenes: adaptive sampling's threshold (largest channel difference, 0 to 1,
    /// between corners left undivided).
    #[arg(long, value_name = "T")]
    threshold: Option<f64>,
    /// Lecture scenes: the random seed of jitter, lens and area-light samples.
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Threads to render with (default: one per core); the picture does not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=4096))]
    threads: Option<u32>,
    /// Write plain-text P3 instead of binary P6 (`.ppm` only).
    #[arg(long)]
    ascii: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum RealArg {
    F64,
    F32,
    /// Fixed point, 32 integer and 32 fraction bits (`i64`).
    #[value(name = "q32.32")]
    Q32,
    /// Fixed point, 16 integer and 16 fraction bits (`i32`): for FPU-less parts.
    #[value(name = "q16.16")]
    Q16,
}

/// Square roots and trigonometry: libm's correctly rounded ones, or micromath's
/// approximations refined by Newton steps (`cardray::Fast`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum MathArg {
    Exact,
    Fast,
}

/// Calls `$run::<R>()` with `R` the number format and maths the command line names, and
/// gives `(result, name)`.
macro_rules! with_real {
    ($real:expr, $math:expr, $run:ident ( $($arg:expr),* )) => {
        match ($real, $math) {
            (RealArg::F64, MathArg::Exact) => ($run::<f64>($($arg),*), "f64"),
            (RealArg::F32, MathArg::Exact) => ($run::<f32>($($arg),*), "f32"),
            (RealArg::Q32, MathArg::Exact) => ($run::<cardray::Q32_32>($($arg),*), "Q32.32"),
            (RealArg::Q16, MathArg::Exact) => ($run::<cardray::Q16_16>($($arg),*), "Q16.16"),
            (RealArg::F64, MathArg::Fast) => ($run::<cardray::Fast<f64>>($($arg),*), "f64, fast maths"),
            (RealArg::F32, MathArg::Fast) => ($run::<cardray::Fast<f32>>($($arg),*), "f32, fast maths"),
            (RealArg::Q32, MathArg::Fast) => {
                ($run::<cardray::Fast<cardray::Q32_32>>($($arg),*), "Q32.32, fast maths")
            }
            (RealArg::Q16, MathArg::Fast) => {
                ($run::<cardray::Fast<cardray::Q16_16>>($($arg),*), "Q16.16, fast maths")
            }
        }
    };
}
pub(crate) use with_real;

#[derive(Clone, Copy, Debug, ValueEnum)]
enum VariantArg {
    Card,
    Listing,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum StrategyArg {
    Original,
    Robust,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SamplingArg {
    /// One ray through the pixel centre.
    Centre,
    /// N x N rays on a regular grid.
    Regular,
    /// N x N rays, each at a random place in its cell.
    Jittered,
    /// Corners first, subdivided where they differ.
    Adaptive,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Chart(args) => report(cardray_host::chart::run(&args)),
        Command::Analyze(args) => report(analyze::run(&args)),
        Command::Render(args) => match render_command(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("cardray: {message}");
                ExitCode::FAILURE
            }
        },
        Command::Bake(args) => report(bake_command(&args)),
    }
}

/// `cardray bake`: the command line's choices to the bake.
fn bake_command(args: &BakeArgs) -> Result<(), String> {
    use cardray_host::bake::{BakeChoices, BakeMath, BakeReal, SamplingChoice};
    let choices = BakeChoices {
        real: match args.real {
            RealArg::F64 => BakeReal::F64,
            RealArg::F32 => BakeReal::F32,
            RealArg::Q32 => BakeReal::Q32_32,
            RealArg::Q16 => BakeReal::Q16_16,
        },
        math: match args.math {
            MathArg::Exact => BakeMath::Exact,
            MathArg::Fast => BakeMath::Fast,
        },
        size: args.size,
        height: None,
        depth: args.depth,
        variant: args.minray_variant.map(|v| match v {
            VariantArg::Card => minray::Variant::Card,
            VariantArg::Listing => minray::Variant::Listing,
        }),
        sampling: args.sampling.map(|s| match s {
            SamplingArg::Centre => SamplingChoice::Centre,
            SamplingArg::Regular => SamplingChoice::Regular,
            SamplingArg::Jittered => SamplingChoice::Jittered,
            SamplingArg::Adaptive => SamplingChoice::Adaptive,
        }),
        samples: args.samples,
        seed: args.seed,
    };
    cardray_host::bake::bake_file(&args.scene, &args.output, &choices)
}

/// Exit status 0, or the message on standard error and status 1.
fn report(result: Result<(), String>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cardray: {message}");
            ExitCode::FAILURE
        }
    }
}

fn render_command(args: &RenderArgs) -> Result<(), String> {
    let file = match scene_file::load_any(&args.scene).map_err(|e| e.to_string())? {
        AnyScene::Minray(file) => file,
        AnyScene::World(world) => return render_world::render(args, &world),
    };
    render_world::refuse_lecture_options(args)?;
    let format = PictureFormat::from_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let (width, height) = match (args.size, args.width, args.height) {
        (Some(n), _, _) => (n, n),
        (None, Some(w), Some(h)) => (w, h),
        _ => (file.width, file.height),
    };
    let variant = match args.minray_variant {
        Some(VariantArg::Card) => minray::Variant::Card,
        Some(VariantArg::Listing) => minray::Variant::Listing,
        None => file.variant.unwrap_or_default(),
    };
    let strategy = args.hit_strategy.map(|s| match s {
        StrategyArg::Original => minray::HitStrategy::Original,
        StrategyArg::Robust => minray::HitStrategy::Robust,
    });
    let depth = args.depth.unwrap_or(file.depth);
    let started = Instant::now();
    let job = Job {
        file: &file,
        output: &args.output,
        format,
        width,
        height,
        depth,
        variant,
        threads: args
            .threads
            .map_or(Threads::AllCores, |n| Threads::Count(n as usize)),
    };
    let (chosen, real) = with_real!(args.real, args.math, run_minray(&job, strategy));
    let chosen = chosen?;
    // f64's default arithmetic is the original's, for byte identity; far away it acnes.
    let far = (strategy.is_none() && chosen == minray::HitStrategy::Original)
        .then(|| analyze::original_arithmetic_acne_reach(&file))
        .flatten();
    if let Some(reach) = far {
        eprintln!(
            "cardray: note: {}",
            analyze::original_arithmetic_advice(reach)
        );
    }
    let strategy = chosen;
    if !args.quiet {
        eprintln!(
            "cardray: {} -> {} ({width}x{height}, {}, {} constants, depth {depth}, {} hits) in {:.2} s",
            args.scene.display(),
            args.output.display(),
            real,
            variant.name(),
            strategy.name(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn run_minray<R: Real + Sync>(
    job: &Job<'_>,
    strategy: Option<minray::HitStrategy>,
) -> Result<minray::HitStrategy, String> {
    job.run::<R>(strategy)
}

/// One render, independent of the number format.
struct Job<'a> {
    file: &'a SceneFile,
    output: &'a Path,
    format: PictureFormat,
    width: u32,
    height: u32,
    depth: u32,
    variant: minray::Variant,
    threads: Threads,
}

impl Job<'_> {
    fn run<R: Real + Sync>(
        &self,
        strategy: Option<minray::HitStrategy>,
    ) -> Result<minray::HitStrategy, String> {
        let spheres: Vec<minray::Sphere<R>> = self
            .file
            .spheres
            .iter()
            .map(minray::Sphere::from_f64)
            .collect();
        let scene = minray::Scene::new(
            &spheres,
            cardray::Vec3::from_f64(self.file.ambient),
            self.file.aov_degrees,
        );
        let settings = minray::Settings {
            width: self.width,
            height: self.height,
            depth: self.depth,
            variant: self.variant,
            hit_strategy: strategy.unwrap_or(cardray::minray::HitStrategy::default_for::<R>()),
        };
        let renderer = minray::Renderer::new(&scene, &settings).map_err(|e| self.describe(&e))?;
        let mut picture = AtomicPicture::create(self.output, self.format, self.width, self.height)
            .map_err(|e| e.to_string())?;
        parallel::render(&renderer, self.threads, picture.sink()).map_err(|e| match e {
            RenderError::Scene(e) => self.describe(&e),
            RenderError::Sink { row, error } => format!(
                "{}: writing failed at row {row}: {error}",
                self.output.display()
            ),
        })?;
        picture.commit().map_err(|e| e.to_string())?;
        Ok(settings.hit_strategy)
    }

    /// Names the file and line for scene errors; settings errors are the command line's.
    fn describe(&self, error: &SceneError) -> String {
        match error {
            SceneError::EmptyPicture { .. }
            | SceneError::PictureTooLarge { .. }
            | SceneError::DepthTooLarge { .. }
            | SceneError::RowBufferTooShort { .. } => {
                format!("settings: {error}")
            }
            _ => self.file.locate(error).to_string(),
        }
    }
}
