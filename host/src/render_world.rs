//! `cardray render` for lecture scenes (`model = "phong"`): settings from the file and the
//! command line, a [`whitted::Renderer`] in the chosen number format, rows on every core.

use std::time::Instant;

use cardray::whitted;
use cardray_host::accel::Choice;
use cardray_host::bake::SamplingChoice;
use cardray_host::formats;
use cardray_host::render::{Built, Job};
use cardray_host::scene_file::{
    BuildReport, DEFAULT_MAX_DEPTH, DEFAULT_SAMPLES, DEFAULT_THRESHOLD, WorldFile,
};

use super::RenderArgs;

/// Renders a lecture scene as `args` ask.
pub(crate) fn render(args: &RenderArgs, file: &WorldFile) -> Result<(), String> {
    let scene = args.scene.display();
    refuse_minray_options(args)?;
    let format = super::output_format(args)?;
    for line in mesh_warnings(file) {
        eprintln!("cardray: warning: {line}");
    }
    let threads = super::threads(args);
    let settings = settings(args, file)?;
    let accel = args.accel.unwrap_or(file.accel);
    let job = Job::World {
        file,
        settings,
        accel,
    };
    super::guard(args, &job, format, threads)?;
    let started = Instant::now();
    let Some(format) = format else {
        return super::render_band(args, &job);
    };
    let (stats, built) = job.to_file((args.real, args.math), &args.output, format, threads)?;
    let real = formats::describe(args.real, args.math);
    if !args.quiet {
        let per_pixel = stats.samples as f64 / stats.pixels.max(1) as f64;
        eprintln!(
            "cardray: {scene} -> {} ({}x{}, {real}, phong, {}, depth {}, first hit {}, \
             {threads}): {} camera rays, {per_pixel:.2} per pixel, in {:.2} s",
            args.output.display(),
            settings.width,
            settings.height,
            describe_sampling(settings.sampling),
            settings.depth,
            settings.first_hit.name(),
            stats.samples,
            started.elapsed().as_secs_f64()
        );
        if let Built::World(report) = &built {
            eprintln!("cardray: {}", describe_accel(accel, report));
        }
    }
    Ok(())
}

/// `accel bvh (auto) over 12 objects: 1.2 KiB, built in 0.1 ms`, for the summary.
pub(crate) fn describe_accel(choice: Choice, report: &BuildReport) -> String {
    let o = &report.objects;
    let how = if choice == Choice::Auto {
        " (auto)"
    } else {
        ""
    };
    let mut line = format!(
        "accel {}{how} over {} objects: {:.1} KiB, built in {:.1} ms",
        o.kind.name(),
        o.primitives,
        o.memory as f64 / 1024.0,
        o.build_time.as_secs_f64() * 1e3
    );
    for m in &report.meshes {
        line.push_str(&format!(
            "; mesh of {} triangles: {} {:.1} KiB in {:.1} ms",
            m.primitives,
            m.kind.name(),
            m.memory as f64 / 1024.0,
            m.build_time.as_secs_f64() * 1e3
        ));
    }
    line
}

/// `bunny.obj: skipped 2 of 3674 triangles (zero area)`, for each mesh that had any.
pub(crate) fn mesh_warnings(file: &WorldFile) -> Vec<String> {
    file.meshes
        .iter()
        .filter(|m| m.skipped > 0)
        .map(|m| {
            format!(
                "{}: skipped {} of {} triangles (zero area)",
                m.source.display(),
                m.skipped,
                m.file_triangles()
            )
        })
        .collect()
}

/// Refuses the options that only minray scenes take, for a lecture scene.
pub(crate) fn refuse_minray_options(args: &RenderArgs) -> Result<(), String> {
    for (given, option) in [
        (args.minray_variant.is_some(), "--minray-variant"),
        (args.hit_strategy.is_some(), "--hit-strategy"),
    ] {
        if given {
            return Err(format!(
                "{option} applies to minray scenes only; {} is a lecture \
                 (model = \"phong\") scene",
                args.scene.display()
            ));
        }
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
        (args.first_hit.is_some(), "--first-hit"),
    ] {
        if given {
            return Err(format!(
                "{option} applies to lecture (model = \"phong\") scenes only; {} is a minray \
                 scene (one ray through each pixel's centre)",
                args.scene.display()
            ));
        }
    }
    if args
        .accel
        .is_some_and(|a| a != Choice::Kind(cardray::accel::AccelKind::None))
    {
        return Err(format!(
            "--accel applies to lecture (model = \"phong\") scenes only; {} is a minray scene, \
             which is searched linearly: no structure is provably exact for it (the listing's \
             sky counts a missed sphere as hit about 10000 away, which no box can cull, and the \
             original arithmetic accepts rays that pass outside a sphere by more than any fixed \
             margin); use --accel none or leave it out",
            args.scene.display()
        ));
    }
    Ok(())
}

/// The file's settings with the command line's overrides.
pub(crate) fn settings(args: &RenderArgs, file: &WorldFile) -> Result<whitted::Settings, String> {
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
    if let Some(first_hit) = args.first_hit {
        s.first_hit = first_hit;
    }
    s.sampling = sampling(args, file.settings.sampling)?;
    Ok(s)
}

/// The file's sampling with `--sampling`, `--samples` and `--threshold` applied.
fn sampling(args: &RenderArgs, file: whitted::Sampling) -> Result<whitted::Sampling, String> {
    let kind = args.sampling.unwrap_or(SamplingChoice::of(file));
    let name = kind.name();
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
        SamplingChoice::Centre => {
            if args.samples.is_some() {
                return refuse("--samples", "regular and jittered");
            }
            if args.threshold.is_some() {
                return refuse("--threshold", "adaptive");
            }
            whitted::Sampling::Centre
        }
        SamplingChoice::Regular | SamplingChoice::Jittered => {
            if args.threshold.is_some() {
                return refuse("--threshold", "adaptive");
            }
            let n = args.samples.or(file_n).unwrap_or(DEFAULT_SAMPLES);
            if kind == SamplingChoice::Regular {
                whitted::Sampling::Regular { n }
            } else {
                whitted::Sampling::Jittered { n }
            }
        }
        SamplingChoice::Adaptive => {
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
pub(crate) fn describe_sampling(s: whitted::Sampling) -> String {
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
