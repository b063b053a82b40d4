//! `cardray render` for lecture scenes (`model = "phong"`): settings from the file and the
//! command line, a [`whitted::Renderer`] in the chosen number format, rows on every core.

use std::path::Path;
use std::time::Instant;

use cardray::{Real, RenderError, RenderStats, SceneError, whitted};
use cardray_host::output::{AtomicPicture, PictureFormat};
use cardray_host::parallel::{self, Threads};
use cardray_host::scene_file::{DEFAULT_MAX_DEPTH, DEFAULT_SAMPLES, DEFAULT_THRESHOLD, WorldFile};

use super::{MathArg, RealArg, RenderArgs, SamplingArg, with_real};

/// Renders a lecture scene as `args` ask.
pub(crate) fn render(args: &RenderArgs, file: &WorldFile) -> Result<(), String> {
    let scene = args.scene.display();
    for (given, option) in [
        (args.minray_variant.is_some(), "--minray-variant"),
        (args.hit_strategy.is_some(), "--hit-strategy"),
    ] {
        if given {
            return Err(format!(
                "{option} applies to minray scenes only; {scene} is a lecture \
                 (model = \"phong\") scene"
            ));
        }
    }
    let format = PictureFormat::from_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let settings = settings(args, file)?;
    let threads = args
        .threads
        .map_or(Threads::AllCores, |n| Threads::Count(n as usize));
    let job = Job {
        file,
        output: &args.output,
        format,
        settings,
        threads,
    };
    let started = Instant::now();
    let (stats, real) = with_real!(args.real, args.math, run_world(&job));
    let stats = stats?;
    if !args.quiet {
        let per_pixel = stats.samples as f64 / stats.pixels.max(1) as f64;
        eprintln!(
            "cardray: {scene} -> {} ({}x{}, {real}, phong, {}, depth {}, {threads}): {} camera \
             rays, {per_pixel:.2} per pixel, in {:.2} s",
            args.output.display(),
            settings.width,
            settings.height,
            describe_sampling(settings.sampling),
            settings.depth,
            stats.samples,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Refuses the options that only lecture scenes take, for a minray scene.
pub(crate) fn refuse_lecture_options(args: &RenderArgs) -> Result<(), String> {
    for (given, option) in [
        (args.sampling.is_some(), "--sampling"),
        (args.samples.is_some(), "--samples"),
        (args.threshold.is_some(), "--threshold"),
        (args.seed.is_some(), "--seed"),
    ] {
        if given {
            return Err(format!(
                "{option} applies to lecture (model = \"phong\") scenes only; {} is a minray \
                 scene (one ray through each pixel's centre)",
                args.scene.display()
            ));
        }
    }
    Ok(())
}

/// The file's settings with the command line's overrides.
fn settings(args: &RenderArgs, file: &WorldFile) -> Result<whitted::Settings, String> {
    let mut s = file.settings;
    match (args.size, args.width, args.height) {
        (Some(n), _, _) => (s.width, s.height) = (n, n),
        (None, Some(w), Some(h)) => (s.width, s.height) = (w, h),
        _ => {}
    }
    if let Some(d) = args.depth {
        s.depth = d;
    }
    if let Some(seed) = args.seed {
        s.seed = seed;
    }
    s.sampling = sampling(args, file.settings.sampling)?;
    Ok(s)
}

/// The file's sampling with `--sampling`, `--samples` and `--threshold` applied.
fn sampling(args: &RenderArgs, file: whitted::Sampling) -> Result<whitted::Sampling, String> {
    let kind = args.sampling.unwrap_or(match file {
        whitted::Sampling::Centre => SamplingArg::Centre,
        whitted::Sampling::Regular { .. } => SamplingArg::Regular,
        whitted::Sampling::Jittered { .. } => SamplingArg::Jittered,
        whitted::Sampling::Adaptive { .. } => SamplingArg::Adaptive,
    });
    let name = match kind {
        SamplingArg::Centre => "centre",
        SamplingArg::Regular => "regular",
        SamplingArg::Jittered => "jittered",
        SamplingArg::Adaptive => "adaptive",
    };
    let hint = if args.sampling.is_some() {
        String::new()
    } else {
        " (the scene's; choose another with --sampling)".to_owned()
    };
    let refuse = |option: &str, takes: &str| {
        Err(format!(
            "{option} applies to {takes} sampling, not to {name} sampling{hint}"
        ))
    };
    let file_n = match file {
        whitted::Sampling::Regular { n } | whitted::Sampling::Jittered { n } => Some(n),
        _ => None,
    };
    Ok(match kind {
        SamplingArg::Centre => {
            if args.samples.is_some() {
                return refuse("--samples", "regular and jittered");
            }
            if args.threshold.is_some() {
                return refuse("--threshold", "adaptive");
            }
            whitted::Sampling::Centre
        }
        SamplingArg::Regular | SamplingArg::Jittered => {
            if args.threshold.is_some() {
                return refuse("--threshold", "adaptive");
            }
            let n = args.samples.or(file_n).unwrap_or(DEFAULT_SAMPLES);
            if kind == SamplingArg::Regular {
                whitted::Sampling::Regular { n }
            } else {
                whitted::Sampling::Jittered { n }
            }
        }
        SamplingArg::Adaptive => {
            if args.samples.is_some() {
                return refuse("--samples", "regular and jittered");
            }
            let (threshold, max_depth) = match file {
                whitted::Sampling::Adaptive {
                    threshold,
                    max_depth,
                } => (threshold, max_depth),
                _ => (DEFAULT_THRESHOLD, DEFAULT_MAX_DEPTH),
            };
            whitted::Sampling::Adaptive {
                threshold: args.threshold.unwrap_or(threshold),
                max_depth,
            }
        }
    })
}

/// `jittered 4x4`, for the summary line.
fn describe_sampling(s: whitted::Sampling) -> String {
    match s {
        whitted::Sampling::Centre => "centre sampling".to_owned(),
        whitted::Sampling::Regular { n } => format!("regular {n}x{n}"),
        whitted::Sampling::Jittered { n } => format!("jittered {n}x{n}"),
        whitted::Sampling::Adaptive {
            threshold,
            max_depth,
        } => format!("adaptive, threshold {threshold}, at most {max_depth} splits"),
    }
}

/// One render of a lecture scene, independent of the number format.
struct Job<'a> {
    file: &'a WorldFile,
    output: &'a Path,
    format: PictureFormat,
    settings: whitted::Settings,
    threads: Threads,
}

fn run_world<R: Real + Sync>(job: &Job<'_>) -> Result<RenderStats, String> {
    job.run::<R>()
}

impl Job<'_> {
    fn run<R: Real + Sync>(&self) -> Result<RenderStats, String> {
        let data = self.file.data::<R>();
        data.with_world(|world| {
            let renderer =
                whitted::Renderer::new(world, &self.settings).map_err(|e| self.describe(&e))?;
            let s = &self.settings;
            let mut picture = AtomicPicture::create(self.output, self.format, s.width, s.height)
                .map_err(|e| e.to_string())?;
            let stats =
                parallel::render(&renderer, self.threads, picture.sink()).map_err(|e| match e {
                    RenderError::Scene(e) => self.describe(&e),
                    RenderError::Sink { row, error } => format!(
                        "{}: writing failed at row {row}: {error}",
                        self.output.display()
                    ),
                })?;
            picture.commit().map_err(|e| e.to_string())?;
            Ok(stats)
        })
    }

    /// Names the file and line for scene errors. The file was checked with its own
    /// settings when it was read, so size, depth and sampling errors are the command line's.
    fn describe(&self, error: &SceneError) -> String {
        match error {
            SceneError::EmptyPicture { .. }
            | SceneError::PictureTooLarge { .. }
            | SceneError::DepthTooLarge { .. }
            | SceneError::Sampling(_)
            | SceneError::RowBufferTooShort { .. } => format!("settings: {error}"),
            _ => self.file.locate(error).to_string(),
        }
    }
}
