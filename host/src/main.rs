//! `cardray`: renders minray and lecture scenes from the command line.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use cardray::{MAX_DEPTH, MAX_SIDE, minray};
use cardray_host::accel::Choice;
use cardray_host::analyze;
use cardray_host::bake::SamplingChoice;
use cardray_host::formats::{self, Format, Maths};
use cardray_host::guard::{Cost, Rate};
use cardray_host::output::{self, PictureFormat, refuse_output_over_input};
use cardray_host::parallel::Threads;
use cardray_host::plan::Plan;
use cardray_host::render::{self, Built, Job, MinraySettings, Output};
use cardray_host::scene_file::{self, AnyScene, SceneFile};
use clap::{Args, Parser, Subcommand, ValueEnum};

mod render_world;

/// The business-card ray tracer, done properly.
#[derive(Debug, Parser)]
#[command(
    name = "cardray",
    version,
    about,
    long_about = None,
    after_help = "Environment: CARDRAY_SIMD=scalar|portable|avx2 picks the SIMD lanes of the \
                  packets of rays (the same bytes in each; default: the fastest this CPU has)."
)]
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
    /// Chart every acceleration structure's cost per ray, build time and memory against
    /// the number of primitives (PNG and CSV).
    AccelChart(cardray_host::chart::accel::AccelChartArgs),
    /// Report what a scene needs: number format, capacities, stack, primitives, features.
    Analyze(cardray_host::analyze::AnalyzeArgs),
    /// Time camera and shadow rays at an OBJ mesh, as the Embree anchor does (one line).
    BenchRays(cardray_host::bench_rays::BenchRaysArgs),
    /// Put band files (`cardray render --band I/N`) back together into the whole picture.
    Merge(MergeArgs),
    /// Plan a big render: rays, core-hours and bands for a number of cores, from a short
    /// sample of its pixels (takes `render`'s options; writes nothing).
    #[command(mut_arg("output", |a| a
        .required(false)
        .default_value("plan.png")
        .help("The picture the render would write: its format decides the output's size \
               and the time to write it (nothing is written)")))]
    Plan(PlanArgs),
    /// Print the ray tree of one pixel: every ray, every object tested, each term of the
    /// colour and the pixel's bytes (takes `render`'s options; writes nothing).
    #[command(
        mut_arg("output", |a| a.required(false).default_value("explain.ppm").hide(true)),
        mut_arg("threads", |a| a.hide(true)),
        mut_arg("ascii", |a| a.hide(true)),
        mut_arg("quiet", |a| a.hide(true)),
        mut_arg("band", |a| a.hide(true)),
        mut_arg("yes", |a| a.hide(true))
    )]
    Explain(ExplainArgs),
    /// Serve the playground on 127.0.0.1: minray's `ray.h` in an editor, rendered in the
    /// browser as you type (builds its WebAssembly module first).
    Playground(cardray_host::playground::PlaygroundArgs),
}

#[derive(Debug, Args)]
struct ExplainArgs {
    #[command(flatten)]
    render: RenderArgs,
    /// The pixel's column (0 at the left).
    x: u32,
    /// The pixel's row (0 at the top).
    y: u32,
    /// Lecture scenes: the camera sample whose tree to print (0 first), for pixels of
    /// several samples; the pixel's average follows.
    #[arg(long, value_name = "K", default_value_t = 0)]
    sample: u32,
    /// Print the tree as JSON, every number in full.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct PlanArgs {
    /// Cores to plan for (default: this machine's).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    cores: Option<u32>,
    #[command(flatten)]
    render: RenderArgs,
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
    #[arg(long, value_enum, default_value_t = Format::F32)]
    real: Format,
    /// Square roots and trigonometry: `exact` or `fast` (`cardray::Fast<T>`; the firmware
    /// then needs the core's `fast-math` feature).
    #[arg(long, value_enum, default_value_t = Maths::Exact)]
    math: Maths,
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
    sampling: Option<SamplingChoice>,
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
    #[arg(long, value_enum, default_value_t = Format::F64)]
    real: Format,
    /// Square roots and trigonometry: `exact` (libm, correctly rounded) or `fast`
    /// (micromath's approximations with Newton steps), for any number format.
    #[arg(long, value_enum, default_value_t = Maths::Exact)]
    math: Maths,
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
    sampling: Option<SamplingChoice>,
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
    /// Lecture scenes: the acceleration structure over the objects and inside each mesh
    /// (overrides `[render] accel`; default `auto`). Every choice gives the same bytes.
    #[arg(long, value_name = "KIND", value_parser = parse_accel)]
    accel: Option<Choice>,
    /// Lecture scenes: how camera rays find their first hit, `ray-cast` (default) or
    /// `id-buffer` (a per-row buffer of candidates). Both give the same bytes.
    #[arg(long, value_name = "HOW", value_parser = parse_first_hit)]
    first_hit: Option<cardray::whitted::FirstHit>,
    /// Write plain-text P3 instead of binary P6 (`.ppm` only).
    #[arg(long)]
    ascii: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
    /// Render only band I of N, rows I*H/N to (I+1)*H/N of the whole picture, into a band
    /// file (`-o part-I.band`) for `cardray merge`.
    #[arg(long, value_name = "I/N")]
    band: Option<cardray_host::band::BandSpec>,
    /// Render even when over the cost limits (1e10 rays or 4 GB of output); without it such
    /// a render is refused before it starts, with its figures (see `cardray plan`).
    #[arg(long)]
    yes: bool,
}

#[derive(Debug, Args)]
struct MergeArgs {
    /// The band files, in any order: every band of one render, once each.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// The picture to write; `.ppm` (binary P6) or `.png`.
    #[arg(short, long)]
    output: PathBuf,
    /// Write plain-text P3 instead of binary P6 (`.ppm` only).
    #[arg(long)]
    ascii: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    quiet: bool,
}

/// `--first-hit HOW`: `ray-cast` or `id-buffer`.
fn parse_first_hit(name: &str) -> Result<cardray::whitted::FirstHit, String> {
    cardray::whitted::FirstHit::from_name(name)
        .ok_or_else(|| format!("unknown first-hit method `{name}`, expected ray-cast or id-buffer"))
}

/// `--accel KIND`: one of [`Choice::NAMES`].
fn parse_accel(name: &str) -> Result<Choice, String> {
    Choice::from_name(name).ok_or_else(|| {
        format!(
            "unknown acceleration structure `{name}`, expected one of: {}",
            Choice::NAMES.join(", ")
        )
    })
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum VariantArg {
    Card,
    Listing,
}

impl VariantArg {
    const fn variant(self) -> minray::Variant {
        match self {
            Self::Card => minray::Variant::Card,
            Self::Listing => minray::Variant::Listing,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum StrategyArg {
    Original,
    Robust,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(message) = choose_simd(std::env::var_os("CARDRAY_SIMD")) {
        eprintln!("cardray: {message}");
        return ExitCode::FAILURE;
    }
    // Ctrl-C, a kill or a closed terminal removes the file being written.
    if let Err(e) = output::remove_unfinished_files_on_signals() {
        eprintln!(
            "cardray: warning: no signal handler ({e}): an interrupted run may leave a .partial file"
        );
    }
    match cli.command {
        Command::Chart(args) => report(cardray_host::chart::run(&args)),
        Command::Analyze(args) => report(analyze::run(&args)),
        Command::AccelChart(args) => report(cardray_host::chart::accel::run(&args)),
        Command::BenchRays(args) => report(cardray_host::bench_rays::run(&args)),
        Command::Render(args) => report(render_command(&args)),
        Command::Bake(args) => report(bake_command(&args)),
        Command::Merge(args) => report(merge_command(&args)),
        Command::Plan(args) => report(plan_command(&args)),
        Command::Explain(args) => report(explain_command(&args)),
        Command::Playground(args) => report(cardray_host::playground::run(&args)),
    }
}

/// `cardray bake`: the command line's choices to the bake.
fn bake_command(args: &BakeArgs) -> Result<(), String> {
    use cardray_host::bake::BakeChoices;
    let choices = BakeChoices {
        real: args.real,
        math: args.math,
        size: args.size,
        height: None,
        depth: args.depth,
        variant: args.minray_variant.map(VariantArg::variant),
        sampling: args.sampling,
        samples: args.samples,
        seed: args.seed,
    };
    // The meshes a scene reads are inputs too (bake_file checks the scene itself).
    if let Ok(any) = scene_file::load_any(&args.scene) {
        refuse_output_over_input(&[&args.output], &render::inputs(&args.scene, &any))
            .map_err(|e| e.to_string())?;
    }
    cardray_host::bake::bake_file(&args.scene, &args.output, &choices)
}

/// `CARDRAY_SIMD=scalar|portable|avx2`: the lanes the packets of rays run in (the same
/// bytes in each; by default the fastest this CPU has, `cardray::Simd::best`).
fn choose_simd(name: Option<std::ffi::OsString>) -> Result<(), String> {
    let Some(name) = name else {
        return Ok(());
    };
    let names = cardray::Simd::ALL.map(cardray::Simd::name).join(", ");
    let simd = name
        .to_str()
        .and_then(cardray::Simd::from_name)
        .ok_or_else(|| format!("CARDRAY_SIMD: unknown lanes {name:?} (one of {names})"))?;
    simd.choose().map_err(|e| {
        format!(
            "CARDRAY_SIMD: {e} (this one can: {})",
            cardray::Simd::best()
        )
    })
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
    cardray_host::progress::show_on_terminal(!args.quiet);
    refuse_output_over_input(&[&args.output], &[&args.scene]).map_err(|e| e.to_string())?;
    let any = scene_file::load_any(&args.scene).map_err(|e| e.to_string())?;
    refuse_output_over_input(&[&args.output], &render::inputs(&args.scene, &any))
        .map_err(|e| e.to_string())?;
    let file = match any {
        AnyScene::Minray(file) => file,
        AnyScene::World(world) => return render_world::render(args, &world),
    };
    render_world::refuse_lecture_options(args)?;
    let format = output_format(args)?;
    let settings = minray_settings(args, &file);
    let MinraySettings {
        width,
        height,
        depth,
        variant,
        hit_strategy: strategy,
    } = settings;
    let job = Job::Minray {
        file: &file,
        settings,
    };
    let threads = threads(args);
    guard(args, &job, format, threads)?;
    let started = Instant::now();
    let Some(format) = format else {
        return render_band(args, &job);
    };
    let (_, chosen) = job.to_file((args.real, args.math), &args.output, format, threads)?;
    let Built::Minray(chosen) = chosen else {
        return Err("internal error: a minray render did not name its hit strategy".to_owned());
    };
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
    if !args.quiet {
        eprintln!(
            "cardray: {} -> {} ({width}x{height}, {}, {} constants, depth {depth}, {} hits) in {:.2} s",
            args.scene.display(),
            args.output.display(),
            formats::describe(args.real, args.math),
            variant.name(),
            chosen.name(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// A minray scene's settings with the command line's overrides.
fn minray_settings(args: &RenderArgs, file: &SceneFile) -> MinraySettings {
    let (width, height) = match (args.size, args.width, args.height) {
        (Some(n), _, _) => (n, n),
        (None, Some(w), Some(h)) => (w, h),
        _ => (file.width, file.height),
    };
    MinraySettings {
        width,
        height,
        depth: args.depth.unwrap_or(file.depth),
        variant: args
            .minray_variant
            .map_or(file.variant.unwrap_or_default(), VariantArg::variant),
        hit_strategy: args.hit_strategy.map(|s| match s {
            StrategyArg::Original => minray::HitStrategy::Original,
            StrategyArg::Robust => minray::HitStrategy::Robust,
        }),
    }
}

/// `cardray explain`: the tree of pixel (X, Y) of the picture `cardray render` with the same
/// options would write.
fn explain_command(args: &ExplainArgs) -> Result<(), String> {
    let r = &args.render;
    if r.band.is_some() {
        return Err("--band applies to cardray render; explain traces one pixel".to_owned());
    }
    let any = scene_file::load_any(&r.scene).map_err(|e| e.to_string())?;
    let job = match &any {
        AnyScene::Minray(file) => {
            render_world::refuse_lecture_options(r)?;
            Job::Minray {
                file,
                settings: minray_settings(r, file),
            }
        }
        AnyScene::World(world) => {
            render_world::refuse_minray_options(r)?;
            Job::World {
                file: world,
                settings: render_world::settings(r, world)?,
                accel: r.accel.unwrap_or(world.accel),
            }
        }
    };
    let explanation =
        cardray_host::explain::job(&job, (r.real, r.math), (args.x, args.y), args.sample)
            .map_err(|e| e.to_string())?;
    if args.json {
        println!("{}", explanation.json());
    } else {
        print!("{}", explanation.text());
    }
    Ok(())
}

/// `cardray plan`: the render's cost, a rate measured on a sample of its pixels, and the
/// bands for `--cores`.
fn plan_command(args: &PlanArgs) -> Result<(), String> {
    let r = &args.render;
    let format = PictureFormat::from_path(&r.output, r.ascii).map_err(|e| e.to_string())?;
    let any = scene_file::load_any(&r.scene).map_err(|e| e.to_string())?;
    if r.band.is_some() {
        return Err(
            "--band applies to cardray render; the plan is of the whole picture and \
                    says how many bands to split it into"
                .to_owned(),
        );
    }
    let (job, what) = match &any {
        AnyScene::Minray(file) => {
            render_world::refuse_lecture_options(r)?;
            let settings = minray_settings(r, file);
            let what = format!(
                "minray, {} constants, depth {}",
                settings.variant.name(),
                settings.depth
            );
            (Job::Minray { file, settings }, what)
        }
        AnyScene::World(world) => {
            let settings = render_world::settings(r, world)?;
            let what = format!(
                "phong, {}, depth {}",
                render_world::describe_sampling(settings.sampling),
                settings.depth
            );
            let accel = r.accel.unwrap_or(world.accel);
            (
                Job::World {
                    file: world,
                    settings,
                    accel,
                },
                what,
            )
        }
    };
    let cores = args.cores.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, |n| u32::try_from(n.get()).unwrap_or(1))
    });
    let cost = Cost::of(&job, format);
    let rate = Rate::measure(&job, (r.real, r.math), format)?;
    let plan = Plan::new(cost, rate, cores);
    let (width, height) = job.size();
    println!(
        "render: {} at {width}x{height} ({what}, {}) to {}",
        r.scene.display(),
        formats::describe(r.real, r.math),
        r.output.display()
    );
    print!("{}", plan.report());
    Ok(())
}

/// The cost guard before a render or a band of it: refused over the limits without
/// `--yes`, a note with the figures with it.
fn guard(
    args: &RenderArgs,
    job: &Job<'_>,
    format: Option<PictureFormat>,
    threads: Threads,
) -> Result<(), String> {
    let output = match (format, args.band) {
        (Some(picture), _) => Output::Picture(picture),
        (None, Some(band)) => Output::Band(band),
        (None, None) => return Err("internal error: neither a picture nor a band".to_owned()),
    };
    if let Some(note) = job.guard((args.real, args.math), output, threads, args.yes)? {
        eprintln!("cardray: note: {note}");
    }
    Ok(())
}

/// `--threads`, or one per core.
fn threads(args: &RenderArgs) -> Threads {
    args.threads
        .map_or(Threads::AllCores, |n| Threads::Count(n as usize))
}

/// The picture format `-o` asks for, or `None` for a band file (`--band`).
fn output_format(args: &RenderArgs) -> Result<Option<PictureFormat>, String> {
    let is_band = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("band"));
    match (args.band, is_band) {
        (Some(_), true) if args.ascii => {
            Err("--ascii applies to .ppm output only, not to band files".to_owned())
        }
        (Some(_), true) => Ok(None),
        (Some(band), false) => Err(format!(
            "{}: --band {band} writes a band file; name it with .band (part-{}.band, say) \
             and put the bands together with cardray merge",
            args.output.display(),
            band.index
        )),
        (None, true) => Err(format!(
            "{}: a .band file is one band of a render; give --band I/N",
            args.output.display()
        )),
        (None, false) => PictureFormat::from_path(&args.output, args.ascii)
            .map(Some)
            .map_err(|e| e.to_string()),
    }
}

/// `cardray render --band I/N`: one band of `job` into a band file.
fn render_band(args: &RenderArgs, job: &Job<'_>) -> Result<(), String> {
    let band = args
        .band
        .ok_or("internal error: a band render without --band")?;
    let started = Instant::now();
    let (stats, _, header) = cardray_host::band::render_to_file(
        job,
        (args.real, args.math),
        &args.scene,
        band,
        &args.output,
        threads(args),
    )?;
    if !args.quiet {
        let rows = header.rows();
        let settings: Vec<String> = header
            .render
            .settings
            .iter()
            .map(|(name, value)| format!("{name} {value}"))
            .collect();
        eprintln!(
            "cardray: {} -> {} (band {band}: rows {}..{} of {}x{}; {}; {}): {} camera rays in \
             {:.2} s",
            args.scene.display(),
            args.output.display(),
            rows.start,
            rows.end,
            header.render.width,
            header.render.height,
            settings.join(", "),
            threads(args),
            stats.samples,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// `cardray merge`: band files into the whole picture.
fn merge_command(args: &MergeArgs) -> Result<(), String> {
    let started = Instant::now();
    let merged = cardray_host::merge::merge(&args.parts, &args.output, args.ascii)?;
    if !args.quiet {
        eprintln!(
            "cardray: merged {} bands -> {} ({}x{}) in {:.2} s",
            merged.bands,
            args.output.display(),
            merged.width,
            merged.height,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
