//! `cardray`: renders minray scenes from the command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use cardray::{
    HitStrategy, MAX_DEPTH, MAX_SIDE, MinrayVariant, Real, RenderError, RenderSettings, Renderer,
    Rgb8, Scene, SceneError, Sphere,
};
use cardray_host::output::{AtomicPicture, PictureFormat};
use cardray_host::scene_file::{self, SceneFile};
use clap::{Args, Parser, Subcommand, ValueEnum};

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
    /// Write plain-text P3 instead of binary P6 (`.ppm` only).
    #[arg(long)]
    ascii: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum RealArg {
    F64,
    F32,
}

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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Render(args) => match render_command(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("cardray: {message}");
                ExitCode::FAILURE
            }
        },
    }
}

fn render_command(args: &RenderArgs) -> Result<(), String> {
    let file = scene_file::load(&args.scene).map_err(|e| e.to_string())?;
    let format = PictureFormat::from_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let (width, height) = match (args.size, args.width, args.height) {
        (Some(n), _, _) => (n, n),
        (None, Some(w), Some(h)) => (w, h),
        _ => (file.width, file.height),
    };
    let variant = match args.minray_variant {
        Some(VariantArg::Card) => MinrayVariant::Card,
        Some(VariantArg::Listing) => MinrayVariant::Listing,
        None => file.variant.unwrap_or_default(),
    };
    let strategy = args.hit_strategy.map(|s| match s {
        StrategyArg::Original => HitStrategy::Original,
        StrategyArg::Robust => HitStrategy::Robust,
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
    };
    let strategy = match args.real {
        RealArg::F64 => job.run::<f64>(strategy)?,
        RealArg::F32 => job.run::<f32>(strategy)?,
    };
    if !args.quiet {
        eprintln!(
            "cardray: {} -> {} ({width}x{height}, {}, {} constants, depth {depth}, {} hits) in {:.2} s",
            args.scene.display(),
            args.output.display(),
            match args.real {
                RealArg::F64 => f64::NAME,
                RealArg::F32 => f32::NAME,
            },
            variant.name(),
            strategy.name(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// One render, independent of the number format.
struct Job<'a> {
    file: &'a SceneFile,
    output: &'a Path,
    format: PictureFormat,
    width: u32,
    height: u32,
    depth: u32,
    variant: MinrayVariant,
}

impl Job<'_> {
    fn run<R: Real>(&self, strategy: Option<HitStrategy>) -> Result<HitStrategy, String> {
        let spheres: Vec<Sphere<R>> = self.file.spheres.iter().map(Sphere::from_f64).collect();
        let scene = Scene::new(
            &spheres,
            cardray::Vec3::from_f64(self.file.ambient),
            self.file.aov_degrees,
        );
        let settings = RenderSettings {
            width: self.width,
            height: self.height,
            depth: self.depth,
            variant: self.variant,
            hit_strategy: strategy.unwrap_or(R::DEFAULT_HIT_STRATEGY),
        };
        let renderer = Renderer::new(&scene, &settings).map_err(|e| self.describe(&e))?;
        let mut picture = AtomicPicture::create(self.output, self.format, self.width, self.height)
            .map_err(|e| e.to_string())?;
        let mut row = vec![Rgb8::default(); self.width as usize];
        renderer
            .render(&mut row, picture.sink())
            .map_err(|e| match e {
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
