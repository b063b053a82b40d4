//! `cardray analyze`: what a scene needs, and what firmware for it can leave out.
//!
//! - **The least number format** that meets an error bound (by default at most 0.1 % of
//!   pixels more than 2 levels off), found by test renders in every format and maths
//!   compared with `f64`, exact, and the cheapest on a Cortex-M0 and a Cortex-M4F.
//! - **Capacities**: objects by kind, lights, materials, polygon vertices, depth, rays per
//!   pixel, the row buffer; **the worst-case stack** at the scene's depth, from the
//!   per-level figures of `docs/footprint.md`.
//! - **Features**: which primitives, lights, materials, camera and sampling the scene uses,
//!   and the core's cargo features that compile in only those primitives.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use cardray::accel::AccelKind;
use cardray::output::Difference;
use cardray::shapes::FillRule;
use cardray::{Rgb8, whitted};
use clap::Args;

use crate::accel::{AUTO_MIN_PRIMITIVES, Choice};
use crate::chart::{ChartScene, Config, ImageError, measure};
use crate::formats::{Format, Maths, short_number};
use crate::parallel::{self, Threads};
use crate::qemu;
use crate::scene_file::{self, SceneFile, ShapeSpec, WorldFile};
use crate::shape_kinds::SHAPE_KINDS;

/// `cardray analyze SCENE [--max-error E]`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// The scene: a minray contest header (`.h`) or a TOML scene (`.toml`).
    pub scene: PathBuf,
    /// The error bound: the largest share of pixels (0 to 1) allowed to be more than
    /// `--levels` off the `f64` picture.
    #[arg(long, value_name = "E", default_value_t = 0.001)]
    pub max_error: f64,
    /// Levels of 255 a channel may differ without counting as off.
    #[arg(long, value_name = "L", default_value_t = 2)]
    pub levels: u8,
    /// minray's constant set. Default: the scene's choice, else listing.
    #[arg(long, value_enum)]
    pub minray_variant: Option<crate::chart::VariantChoice>,
    /// Width of the test renders (the height keeps the scene's aspect ratio).
    #[arg(long, value_name = "N", default_value_t = 64,
          value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub size: u32,
    /// Print only the core's `shape-*` cargo features the scene needs, comma-separated (an
    /// empty line for a scene of spheres and planes), and render nothing: what
    /// `examples/firmware/qemu.sh` builds the firmware with.
    #[arg(long)]
    pub features_only: bool,
}

/// What a scene uses and how much of it, independent of rendering.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Requirements {
    /// `minray` or `lecture`.
    pub renderer: &'static str,
    /// `(what, how many)`, in report order.
    pub capacities: Vec<(String, u64)>,
    /// Primitive kinds, as scene files name them.
    pub shapes: BTreeSet<&'static str>,
    /// Features beyond the primitives (lights, materials, camera, sampling), in words.
    pub features: BTreeSet<String>,
    /// Recursion depth.
    pub depth: u32,
    /// Advice about the scene's arithmetic, if any.
    pub notes: Vec<String>,
}

impl Requirements {
    /// The core's shape features this scene needs.
    pub fn cargo_features(&self) -> Vec<&'static str> {
        SHAPE_KINDS
            .iter()
            .filter(|k| self.shapes.contains(k.name))
            .filter_map(|k| k.feature)
            .collect()
    }

    /// `--no-default-features --features shape-box,shape-polygon` for cargo.
    pub fn cargo_flags(&self) -> String {
        let features = self.cargo_features();
        if features.is_empty() {
            "--no-default-features".to_owned()
        } else {
            format!("--no-default-features --features {}", features.join(","))
        }
    }

    fn capacity(&mut self, what: impl Into<String>, n: impl TryInto<u64>) {
        self.capacities
            .push((what.into(), n.try_into().unwrap_or(u64::MAX)));
    }
}

/// From this distance from the eye, minray's original arithmetic (f64's default, kept for
/// byte identity with the C) starts to self-shadow: measured 0.01 % of shadow rays at 600
/// units, 0.07 % at 1,900, 2.4 % at 6,000 (docs/stability.md section 3).
pub const ORIGINAL_ARITHMETIC_ACNE_FROM: f64 = 500.0;

/// How far from the eye the farthest sphere that starts secondary rays (`kd`, `ks` or `kt`
/// not 0) reaches, when that is beyond [`ORIGINAL_ARITHMETIC_ACNE_FROM`]: the scene then
/// wants `--hit-strategy robust` in f64 too.
pub fn original_arithmetic_acne_reach(file: &SceneFile) -> Option<f64> {
    let reach = file
        .spheres
        .iter()
        .filter(|s| {
            let m = &s.material;
            m.diffuse != 0.0 || m.specular != 0.0 || m.transmission != 0.0
        })
        .map(|s| s.centre.x.hypot(s.centre.y).hypot(s.centre.z) + s.radius.abs())
        .fold(0.0_f64, f64::max);
    (reach > ORIGINAL_ARITHMETIC_ACNE_FROM).then_some(reach)
}

/// The advice for a scene [`original_arithmetic_acne_reach`] flags.
pub fn original_arithmetic_advice(reach: f64) -> String {
    format!(
        "spheres that start secondary rays reach {} units from the eye, where f64's \
         default (original) arithmetic self-shadows (0.01 % of shadow rays at 600, 2.4 % at \
         6,000; docs/stability.md section 3): render with --hit-strategy robust",
        short_number(reach)
    )
}

/// What a minray scene needs.
pub fn minray_requirements(file: &SceneFile) -> Requirements {
    let mut r = Requirements {
        renderer: "minray",
        depth: file.depth,
        ..Requirements::default()
    };
    let lights = file
        .spheres
        .iter()
        .filter(|s| s.material.emission != 0.0)
        .count();
    if let Some(reach) = original_arithmetic_acne_reach(file) {
        r.notes.push(original_arithmetic_advice(reach));
    }
    r.capacity("spheres", file.spheres.len());
    r.capacity("lights (spheres with kl != 0)", lights);
    r.capacity("materials (one per sphere)", file.spheres.len());
    r.capacity("depth", file.depth);
    r.capacity("row buffer bytes (3 per pixel)", 3 * u64::from(file.width));
    r.shapes.insert("sphere");
    r.features.insert("minray camera".to_owned());
    let any = |f: fn(&cardray::minray::Material<f64>) -> f64| {
        file.spheres.iter().any(|s| f(&s.material) != 0.0)
    };
    if any(|m| m.specular) {
        r.features.insert("reflection (ks)".to_owned());
    }
    if any(|m| m.transmission) {
        r.features.insert("refraction (kt)".to_owned());
    }
    if any(|m| m.diffuse) {
        r.features
            .insert("diffuse shading and shadow rays (kd)".to_owned());
    }
    r
}

/// What a lecture scene needs.
pub fn world_requirements(file: &WorldFile) -> Requirements {
    let mut r = Requirements {
        renderer: "lecture",
        depth: file.settings.depth,
        ..Requirements::default()
    };
    r.capacity("objects", file.objects.len());
    for kind in &SHAPE_KINDS {
        let n = file
            .objects
            .iter()
            .filter(|o| o.shape.kind() == kind.name)
            .count();
        if n > 0 {
            r.capacity(format!("  {}", kind.plural), n);
            r.shapes.insert(kind.name);
        }
    }
    let polygon_vertices: Vec<usize> = file
        .objects
        .iter()
        .filter_map(|o| match o.shape {
            ShapeSpec::Polygon { vertices, .. } => file.vertex_arrays.get(vertices).map(Vec::len),
            _ => None,
        })
        .collect();
    if !polygon_vertices.is_empty() {
        r.capacity(
            "polygon vertices (all polygons)",
            polygon_vertices.iter().sum::<usize>(),
        );
        r.capacity(
            "polygon vertices (largest polygon)",
            polygon_vertices.iter().copied().max().unwrap_or(0),
        );
    }
    if !file.meshes.is_empty() {
        let sum =
            |f: fn(&crate::scene_file::MeshFile) -> usize| file.meshes.iter().map(f).sum::<usize>();
        r.capacity("mesh triangles (all meshes)", sum(|m| m.triangles.len()));
        r.capacity("mesh vertices (all meshes)", sum(|m| m.positions.len()));
        let skipped = sum(|m| m.skipped);
        if skipped > 0 {
            r.notes.push(format!(
                "{skipped} zero-area mesh triangles were skipped (see the render summary)"
            ));
        }
    }
    r.capacity("lights", file.lights.len());
    let used: BTreeSet<usize> = file.objects.iter().map(|o| o.material).collect();
    r.capacity("materials", file.materials.len());
    r.capacity("materials used", used.len());
    r.capacity("depth", file.settings.depth);
    let camera_rays = match file.settings.sampling {
        whitted::Sampling::Centre => 1,
        whitted::Sampling::Regular { n } | whitted::Sampling::Jittered { n } => {
            u64::from(n) * u64::from(n)
        }
        whitted::Sampling::Adaptive { max_depth, .. } => {
            // Corners, and five more points per split square: at most (2^d + 1)^2.
            let side = (1_u64 << max_depth) + 1;
            side * side
        }
    };
    r.capacity("camera rays per pixel (at most)", camera_rays);
    let shadow_rays: u64 = file
        .lights
        .iter()
        .map(|l| u64::from(l.samples_per_axis()).pow(2))
        .sum();
    r.capacity("shadow rays per shaded point", shadow_rays);
    r.capacity(
        "row buffer bytes (3 per pixel)",
        3 * u64::from(file.settings.width),
    );

    // Features.
    let transformed = file
        .objects
        .iter()
        .filter(|o| o.transform.is_some())
        .count();
    if transformed > 0 {
        r.features
            .insert(format!("transforms ({transformed} objects)"));
    }
    for o in &file.objects {
        match o.shape {
            ShapeSpec::Triangle {
                normals: Some(_), ..
            } => {
                r.features
                    .insert("triangles with vertex normals".to_owned());
            }
            ShapeSpec::Mesh { mesh } => {
                let smooth = file.meshes.get(mesh).is_some_and(|m| m.smooth);
                r.features.insert(
                    if smooth {
                        "meshes shaded smoothly (vertex normals)"
                    } else {
                        "meshes shaded flat"
                    }
                    .to_owned(),
                );
            }
            ShapeSpec::Polygon { rule, .. } => {
                r.features.insert(
                    match rule {
                        FillRule::Convex => "convex polygons (half-planes)",
                        FillRule::NonZero => "polygons by winding number",
                        FillRule::EvenOdd => "polygons by crossings (even-odd)",
                    }
                    .to_owned(),
                );
            }
            _ => {}
        }
    }
    for l in &file.lights {
        r.features.insert(
            match l {
                whitted::Light::Point { .. } => "point lights",
                whitted::Light::Directional { .. } => "directional lights",
                whitted::Light::Sphere { .. } => "sphere area lights (soft shadows)",
                whitted::Light::Rectangle { .. } => "rectangle area lights (soft shadows)",
            }
            .to_owned(),
        );
    }
    for &m in &used {
        let Some(m) = file.materials.get(m).map(|m| &m.material) else {
            continue;
        };
        if m.specular != 0.0 {
            r.features.insert("Phong highlights (specular)".to_owned());
        }
        if m.reflection != 0.0 {
            r.features.insert("reflection".to_owned());
        }
        if m.transmission != 0.0 {
            r.features.insert("refraction".to_owned());
        }
    }
    r.features.insert(
        match file.camera {
            whitted::Camera::Minray { .. } => "minray camera",
            whitted::Camera::LookAt(c) if c.aperture > 0.0 => "thin lens (depth of field)",
            whitted::Camera::LookAt(_) => "look-at pinhole camera",
        }
        .to_owned(),
    );
    r.features.insert(match file.settings.sampling {
        whitted::Sampling::Centre => "one camera ray per pixel".to_owned(),
        whitted::Sampling::Regular { n } => format!("regular {n}x{n} supersampling"),
        whitted::Sampling::Jittered { n } => format!("jittered {n}x{n} supersampling"),
        whitted::Sampling::Adaptive { .. } => "adaptive supersampling".to_owned(),
    });
    r
}

/// One format's test render against `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct FormatCheck {
    /// The format.
    pub format: Format,
    /// The maths.
    pub maths: Maths,
    /// Share of pixels off by more than the levels, and the picture error; or why the
    /// format refused the scene.
    pub result: Result<(f64, ImageError), String>,
}

impl FormatCheck {
    /// Whether the render met the bound.
    pub fn meets(&self, max_share: f64) -> bool {
        matches!(self.result, Ok((share, _)) if share <= max_share)
    }
}

/// A board and its configurations (format and maths) from cheapest to dearest, as measured
/// in instructions per pixel on minray's scene at 128², depth 3 (docs/footprint.md; the
/// charts in docs/charts.md order the lecture scene the same way).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoardCosts {
    /// The board's name in the report.
    pub board: &'static str,
    /// Cheapest first.
    pub order: [(Format, Maths); 8],
}

/// Cortex-M0 (no FPU): Q16.16 fast 67,764, exact 75,800; f32 exact 138,894, fast 162,677;
/// f64 exact 264,615; Q32.32 fast 278,169 (64²), f64 fast 399,362 (64²); Q32.32 exact 411,810.
pub const CORTEX_M0: BoardCosts = BoardCosts {
    board: "Cortex-M0 (no FPU)",
    order: [
        (Format::Q16_16, Maths::Fast),
        (Format::Q16_16, Maths::Exact),
        (Format::F32, Maths::Exact),
        (Format::F32, Maths::Fast),
        (Format::F64, Maths::Exact),
        (Format::Q32_32, Maths::Fast),
        (Format::F64, Maths::Fast),
        (Format::Q32_32, Maths::Exact),
    ],
};

/// Cortex-M4F (single-precision FPU): f32 exact 2,776, fast 3,725; Q16.16 fast 30,673,
/// exact 32,970; Q32.32 fast 84,878 (64²); f64 exact 100,550, fast 150,244 (64²); Q32.32
/// exact 168,483.
pub const CORTEX_M4F: BoardCosts = BoardCosts {
    board: "Cortex-M4F (f32 FPU)",
    order: [
        (Format::F32, Maths::Exact),
        (Format::F32, Maths::Fast),
        (Format::Q16_16, Maths::Fast),
        (Format::Q16_16, Maths::Exact),
        (Format::Q32_32, Maths::Fast),
        (Format::F64, Maths::Exact),
        (Format::F64, Maths::Fast),
        (Format::Q32_32, Maths::Exact),
    ],
};

/// The cheapest configuration on `board` whose test render meets `max_share`.
pub fn cheapest_meeting(
    checks: &[FormatCheck],
    max_share: f64,
    board: &BoardCosts,
) -> Option<(Format, Maths)> {
    board.order.into_iter().find(|&(f, m)| {
        checks
            .iter()
            .any(|c| c.format == f && c.maths == m && c.meets(max_share))
    })
}

/// The least precise format (in [`Format::ALL`] order: Q16.16, Q32.32, f32, f64) whose
/// exact maths meets `max_share`: the smallest model of the numbers the scene needs.
pub fn least_format(checks: &[FormatCheck], max_share: f64) -> Option<Format> {
    Format::ALL.into_iter().find(|&f| {
        checks
            .iter()
            .any(|c| c.format == f && c.maths == Maths::Exact && c.meets(max_share))
    })
}

/// Renders the scene in every format and maths at `size` across (with the scene's own
/// sampling and depth) and compares each with `f64`, exact.
pub fn check_formats(scene: ChartScene<'_>, size: u32, levels: u8) -> Vec<FormatCheck> {
    let (depth, sampling) = match scene {
        ChartScene::Minray(file, _) => (file.depth, whitted::Sampling::Centre),
        ChartScene::World(file) => (file.settings.depth, file.settings.sampling),
    };
    let size = crate::chart::picture_size(scene, size);
    let config = |format, maths| Config {
        format,
        maths,
        depth,
        sampling,
        reference: false,
    };
    let render = |format, maths| render_all_cores(scene, &config(format, maths), size);
    let reference = render(Format::F64, Maths::Exact);
    let mut checks = Vec::new();
    for format in Format::ALL {
        for maths in Maths::ALL {
            let result = match (&reference, render(format, maths)) {
                (Err(why), _) => Err(format!("the f64 reference was refused: {why}")),
                (_, Err(why)) => Err(why),
                (Ok(want), Ok(got)) => {
                    let d = Difference::of(&got, want).expect("pictures of the same size");
                    Ok((
                        measure::share_off_by_more_than(&d, levels),
                        ImageError::from_difference(&d),
                    ))
                }
            };
            checks.push(FormatCheck {
                format,
                maths,
                result,
            });
        }
    }
    checks
}

/// A configuration's picture, rendered on every core (the pictures do not depend on it;
/// `chart::render_config` times one thread, here only the pixels matter).
fn render_all_cores(
    scene: ChartScene<'_>,
    config: &Config,
    size: (u32, u32),
) -> Result<Vec<Rgb8>, String> {
    let job = scene.job(config, size);
    job.with_renderer(config.format, config.maths, |renderer, _| {
        parallel::render_pixels(renderer, Threads::AllCores).0
    })
    .map_err(|e| job.reason(&e))
}

/// The stack figures of `docs/footprint.md` for one target: bytes per recursion level, the
/// fixed part, and the peaks measured at given depths.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StackFigures {
    /// The target the figures are for.
    pub target: String,
    /// Bytes of stack each recursion level adds.
    pub per_level: u64,
    /// Bytes of stack at depth 0 (the render loop and its callers), if known.
    pub base: Option<u64>,
    /// `(depth, peak bytes)` as measured.
    pub measured: Vec<(u32, u64)>,
}

/// The targets `cardray analyze` reports the stack for: the Cortex-M4F, then the M0.
pub const STACK_TARGETS: [&str; 2] = [qemu::CORTEX_M4F, qemu::CORTEX_M0];

/// Reads the stack figures for `target` from `docs/footprint.md`'s text: the table whose
/// header has `target`, `depth 1`, `2`, ... and `per level` columns (the firmware's
/// "Peak stack against recursion depth"), else a sentence with a number followed by
/// `bytes per level` (and a `base ... N bytes`).
pub fn parse_footprint(text: &str, target: &str) -> Option<StackFigures> {
    let number = |cell: &str| -> Option<u64> {
        let digits: String = cell.chars().filter(char::is_ascii_digit).collect();
        digits.parse().ok()
    };
    let cells = |line: &str| -> Vec<String> {
        line.trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().trim_matches('`').to_ascii_lowercase())
            .collect()
    };
    let mut header: Option<Vec<String>> = None;
    for line in text.lines() {
        if !line.trim_start().starts_with('|') {
            header = None;
            continue;
        }
        let row = cells(line);
        if row.first().is_some_and(|c| c == "target") && row.iter().any(|c| c == "per level") {
            header = Some(row);
            continue;
        }
        let Some(head) = &header else { continue };
        if row.first().map(String::as_str) != Some(target) {
            continue;
        }
        let mut measured = Vec::new();
        let mut per_level = None;
        for (name, value) in head.iter().zip(&row).skip(1) {
            if name == "per level" {
                per_level = number(value);
            } else if let (Some(d), Some(v)) = (number(name), number(value)) {
                measured.push((u32::try_from(d).unwrap_or(u32::MAX), v));
            }
        }
        let per_level = per_level?;
        let base = measured
            .iter()
            .min_by_key(|(d, _)| *d)
            .map(|&(d, v)| v.saturating_sub(u64::from(d) * per_level));
        return Some(StackFigures {
            target: target.to_owned(),
            per_level,
            base,
            measured,
        });
    }
    // Prose: "... 296 bytes per level ...", "base ... 1 208 bytes".
    let number_before = |line: &str, marker: &str| -> Option<u64> {
        let lower = line.to_ascii_lowercase();
        let at = lower.find(marker)?;
        let head = line[..at].trim_end();
        let tail: Vec<char> = head
            .chars()
            .rev()
            .take_while(|c| c.is_ascii_digit() || *c == ',' || *c == ' ' || *c == '\u{202f}')
            .collect();
        let digits: String = tail
            .into_iter()
            .rev()
            .filter(char::is_ascii_digit)
            .collect();
        digits.parse().ok()
    };
    let mut per_level = None;
    let mut base = None;
    for line in text.lines() {
        let lower = line.to_ascii_lowercase();
        if per_level.is_none() {
            per_level = ["bytes per level", "b per level", "bytes/level"]
                .iter()
                .find_map(|m| number_before(line, m));
        }
        if base.is_none() && lower.contains("base") && !lower.contains("per level") {
            base = number_before(line, " bytes");
        }
    }
    per_level.map(|per_level| StackFigures {
        target: target.to_owned(),
        per_level,
        base,
        measured: Vec::new(),
    })
}

/// The worst-case stack at `depth`, in words.
pub fn describe_stack(figures: Option<&StackFigures>, depth: u32) -> String {
    let Some(f) = figures else {
        return "not measured (docs/footprint.md gives no per-level stack figure)".to_owned();
    };
    if let Some(&(_, bytes)) = f.measured.iter().find(|(d, _)| *d == depth) {
        return format!(
            "{bytes} bytes on {} (measured at depth {depth}; {} bytes per level, \
             docs/footprint.md)",
            f.target, f.per_level
        );
    }
    match f.base {
        Some(base) => format!(
            "{} bytes on {}: {base} + {depth} levels x {} (docs/footprint.md)",
            base + u64::from(depth) * f.per_level,
            f.target,
            f.per_level
        ),
        None => format!(
            "{} bytes on {} for {depth} levels x {}, plus the render loop's frame \
             (docs/footprint.md)",
            u64::from(depth) * f.per_level,
            f.target,
            f.per_level
        ),
    }
}

/// The report for a scene.
pub fn report(
    scene: &Path,
    req: &Requirements,
    checks: &[FormatCheck],
    args: &AnalyzeArgs,
    stack: &[StackFigures],
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "scene: {} ({} renderer)", scene.display(), req.renderer);
    let _ = writeln!(
        s,
        "\nnumber format (test renders {} px across, against f64 exact; bound: at most {:.3} % \
         of pixels more than {} levels off):",
        args.size,
        100.0 * args.max_error,
        args.levels
    );
    for c in checks {
        let verdict = match &c.result {
            Err(why) => format!("refused: {why}"),
            Ok((share, e)) => format!(
                "{:>7.3} % off, {:>6} dB, max {:>3}  {}",
                100.0 * share,
                if e.psnr_db.is_infinite() {
                    "inf".to_owned()
                } else {
                    format!("{:.1}", e.psnr_db)
                },
                e.max_abs,
                if c.meets(args.max_error) {
                    "meets"
                } else {
                    "fails"
                }
            ),
        };
        let _ = writeln!(
            s,
            "  {:<7} {:<5}  {verdict}",
            c.format.name(),
            c.maths.name()
        );
    }
    match least_format(checks, args.max_error) {
        Some(f) => {
            let _ = writeln!(
                s,
                "  least precise format that meets it: {} (exact maths)",
                f.name()
            );
        }
        None => {
            let _ = writeln!(s, "  least format: none meets the bound");
        }
    }
    for board in [CORTEX_M0, CORTEX_M4F] {
        let pick = match cheapest_meeting(checks, args.max_error, &board) {
            Some((f, m)) => format!("{} {} maths", f.name(), m.name()),
            None => "none meets the bound".to_owned(),
        };
        let _ = writeln!(s, "  cheapest on a {}: {pick}", board.board);
    }
    let _ = writeln!(
        s,
        "  (boards' cost orders as measured on minray's scene, docs/footprint.md and \
         docs/charts.md)"
    );
    let _ = writeln!(s, "\ncapacities:");
    for (what, n) in &req.capacities {
        let _ = writeln!(s, "  {what}: {n}");
    }
    let _ = writeln!(s, "\nworst-case stack at depth {}:", req.depth);
    if stack.is_empty() {
        let _ = writeln!(s, "  {}", describe_stack(None, req.depth));
    }
    for f in stack {
        let _ = writeln!(s, "  {}", describe_stack(Some(f), req.depth));
    }
    if req.renderer == "lecture" && !stack.is_empty() {
        let _ = writeln!(
            s,
            "  (measured with minray's renderer; the lecture renderer's frames are not measured)"
        );
    }
    let shapes: Vec<&str> = req.shapes.iter().copied().collect();
    let _ = writeln!(s, "\nprimitives: {}", shapes.join(", "));
    let _ = writeln!(s, "features:");
    for f in &req.features {
        let _ = writeln!(s, "  {f}");
    }
    let unused: Vec<&str> = SHAPE_KINDS
        .iter()
        .filter(|k| k.feature.is_some() && !req.shapes.contains(k.name))
        .map(|k| k.name)
        .collect();
    if req.renderer == "minray" {
        let _ = writeln!(
            s,
            "\nfirmware: minray's renderer uses none of the lecture's primitives; build the core \
             with\n  {}",
            req.cargo_flags()
        );
    } else {
        let _ = writeln!(
            s,
            "\nfirmware can drop: {}; build the core with\n  {}",
            if unused.is_empty() {
                "no primitive (the scene uses them all)".to_owned()
            } else {
                unused.join(", ")
            },
            req.cargo_flags()
        );
    }
    let features = req.cargo_features();
    let _ = writeln!(
        s,
        "  cardray-core = {{ path = \"...\", default-features = false{} }}",
        if features.is_empty() {
            String::new()
        } else {
            format!(
                ", features = [{}]",
                features
                    .iter()
                    .map(|f| format!("\"{f}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    if !req.notes.is_empty() {
        let _ = writeln!(
            s,
            "
notes:"
        );
        for n in &req.notes {
            let _ = writeln!(s, "  {n}");
        }
    }
    s
}

/// Runs `cardray analyze`.
pub fn run(args: &AnalyzeArgs) -> Result<(), String> {
    if !(0.0..=1.0).contains(&args.max_error) {
        return Err(format!(
            "--max-error {} must be a share of pixels from 0 to 1",
            args.max_error
        ));
    }
    let any = scene_file::load_any(&args.scene).map_err(|e| e.to_string())?;
    let scene = ChartScene::of(&any, args.minray_variant)?;
    let req = match scene {
        ChartScene::Minray(file, variant) => {
            let mut req = minray_requirements(file);
            req.features.insert(format!("{} constants", variant.name()));
            req
        }
        ChartScene::World(file) => world_requirements(file),
    };
    if args.features_only {
        println!("{}", req.cargo_features().join(","));
        return Ok(());
    }
    let checks = check_formats(scene, args.size, args.levels);
    let footprint = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/footprint.md");
    let text = std::fs::read_to_string(footprint).unwrap_or_default();
    let stack: Vec<StackFigures> = STACK_TARGETS
        .iter()
        .filter_map(|t| parse_footprint(&text, t))
        .collect();
    print!("{}", report(&args.scene, &req, &checks, args, &stack));
    print!("{}", acceleration(scene));
    Ok(())
}

/// The acceleration section: what `--accel auto` picks for the scene and why, and what
/// each structure would cost to build and hold (in `f64`, on this machine).
pub fn acceleration(scene: ChartScene<'_>) -> String {
    let mut s = String::from(
        "
acceleration:
",
    );
    let ChartScene::World(file) = scene else {
        s.push_str(
            "  none: minray's renderer searches its spheres linearly (the listing's sky \
             counts a missed sphere as hit about 10000 away, which no box can cull)\n",
        );
        return s;
    };
    let data = file.data::<f64>();
    let chosen = data.with_world(file.accel, |_, report| report.clone());
    let o = &chosen.objects;
    let bounded = file
        .data::<f64>()
        .with_world(Choice::Kind(AccelKind::None), |world, _| {
            world
                .objects
                .iter()
                .filter(|o| o.bounds().is_some())
                .count()
        });
    let why = match file.accel {
        Choice::Auto if o.kind == AccelKind::None => format!(
            "auto: {bounded} bounded {}, fewer than {AUTO_MIN_PRIMITIVES}: a structure would \
             cost more than it saves",
            if bounded == 1 { "object" } else { "objects" }
        ),
        Choice::Auto => format!("auto: {bounded} bounded objects, at least {AUTO_MIN_PRIMITIVES}"),
        Choice::Kind(_) => "the scene's [render] accel".to_owned(),
    };
    let _ = writeln!(
        s,
        "  choice: {} ({why}); {} KiB, built in {:.2} ms",
        o.kind.name(),
        kib(o.memory),
        ms(o.build_time)
    );
    for (k, m) in chosen.meshes.iter().enumerate() {
        let _ = writeln!(
            s,
            "  mesh {}: {} triangles, {}: {} KiB, built in {:.2} ms",
            k + 1,
            m.primitives,
            m.kind.name(),
            kib(m.memory),
            ms(m.build_time)
        );
    }
    let _ = writeln!(s, "  every structure (objects, then meshes):");
    for kind in AccelKind::ALL {
        let r = data.with_world(Choice::Kind(kind), |_, report| report.clone());
        let memory: usize = r.objects.memory + r.meshes.iter().map(|m| m.memory).sum::<usize>();
        let time: f64 =
            ms(r.objects.build_time) + r.meshes.iter().map(|m| ms(m.build_time)).sum::<f64>();
        let built = if r.objects.kind == kind {
            ""
        } else {
            " (not built in: linear search)"
        };
        let _ = writeln!(
            s,
            "    {:<5} {:>9} KiB  {:>9.2} ms{built}",
            kind.name(),
            kib(memory),
            time
        );
    }
    s
}

fn kib(bytes: usize) -> String {
    format!("{:.1}", bytes as f64 / 1024.0)
}

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_file::AnyScene;
    use cardray::minray;

    fn scenes() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes")
    }

    fn world(name: &str) -> WorldFile {
        match scene_file::load_any(&scenes().join(name)).unwrap() {
            AnyScene::World(w) => w,
            AnyScene::Minray(_) => panic!("{name} is a lecture scene"),
        }
    }

    #[test]
    fn far_scenes_are_told_to_use_the_robust_arithmetic() {
        let header = |y: &str| {
            format!(
                "#define DEPTH 2\n#define SIZE 16\n#define AOV 25\n#define NSPHERE 2\n\
                 AMBIENT = {{.1, .1, .1}};\nSPHERE = {{ 0., {y}, 0., 1., 1., 1., .9, .5, .2, 0., 0., 1. ,\n\
                 0., -6., 15., 1., 1., 1., 1000., 0., 0., 0., .6, 1. }};\n"
            )
        };
        let near = scene_file::parse_minray_header(Path::new("near.h"), &header("6.")).unwrap();
        assert_eq!(original_arithmetic_acne_reach(&near), None);
        assert!(minray_requirements(&near).notes.is_empty());
        // The big light (radius 1000) starts no rays; the sphere at 2000 does.
        let far = scene_file::parse_minray_header(Path::new("far.h"), &header("2000.")).unwrap();
        assert_eq!(original_arithmetic_acne_reach(&far), Some(2000.9));
        let notes = minray_requirements(&far).notes;
        assert!(notes[0].contains("--hit-strategy robust"), "{notes:?}");
        // Far beyond: the distance in short form, not 151 digits.
        let farther =
            scene_file::parse_minray_header(Path::new("far.h"), &header("1e150")).unwrap();
        let notes = minray_requirements(&farther).notes;
        assert!(
            notes[0].contains("reach 1e150 units from the eye"),
            "{notes:?}"
        );
        assert!(notes[0].len() < 300, "{notes:?}");
    }

    #[test]
    fn minray_scene_needs_spheres_only() {
        let file = scene_file::load(&scenes().join("minray.h")).unwrap();
        let r = minray_requirements(&file);
        assert_eq!(r.shapes.iter().copied().collect::<Vec<_>>(), ["sphere"]);
        assert!(r.capacities.contains(&("spheres".to_owned(), 5)));
        assert!(
            r.capacities
                .contains(&("lights (spheres with kl != 0)".to_owned(), 3))
        );
        assert!(r.features.contains("refraction (kt)"));
        assert_eq!(r.cargo_flags(), "--no-default-features");
        assert_eq!(r.depth, 3);
    }

    #[test]
    fn primitives_scene_needs_every_shape_feature() {
        let r = world_requirements(&world("primitives.toml"));
        assert_eq!(
            r.cargo_features(),
            [
                "shape-cylinder",
                "shape-cone",
                "shape-box",
                "shape-triangle",
                "shape-polygon"
            ]
        );
        assert!(r.features.contains("point lights"));
        assert!(r.features.contains("directional lights"));
        assert!(r.features.contains("triangles with vertex normals"));
    }

    #[test]
    fn cornell_box_needs_boxes_polygons_and_area_lights() {
        let r = world_requirements(&world("cornell.toml"));
        assert_eq!(
            r.shapes.iter().copied().collect::<Vec<_>>(),
            ["box", "plane", "polygon"]
        );
        assert_eq!(
            r.cargo_flags(),
            "--no-default-features --features shape-box,shape-polygon"
        );
        assert!(r.features.contains("rectangle area lights (soft shadows)"));
        assert!(r.features.iter().any(|f| f.starts_with("jittered 4x4")));
        assert!(
            r.capacities
                .iter()
                .any(|(what, n)| what == "polygon vertices (all polygons)" && *n > 0)
        );
    }

    #[test]
    fn thin_lens_is_a_feature() {
        let r = world_requirements(&world("dof.toml"));
        assert!(r.features.contains("thin lens (depth of field)"), "{r:?}");
        assert_eq!(r.cargo_flags(), "--no-default-features");
    }

    #[test]
    fn least_format_is_the_cheapest_exact_one_that_meets_the_bound() {
        let e = ImageError {
            psnr_db: 40.0,
            mean_abs: 0.1,
            max_abs: 9,
            share_off_by_more_than_2: 0.0,
        };
        let check = |format, maths, share: Option<f64>| FormatCheck {
            format,
            maths,
            result: share.map(|s| (s, e)).ok_or_else(|| "refused".to_owned()),
        };
        let checks = [
            check(Format::Q16_16, Maths::Exact, None),
            check(Format::Q16_16, Maths::Fast, Some(0.0)),
            check(Format::Q32_32, Maths::Exact, Some(0.01)),
            check(Format::F32, Maths::Exact, Some(0.0005)),
            check(Format::F64, Maths::Exact, Some(0.0)),
        ];
        assert_eq!(least_format(&checks, 0.001), Some(Format::F32));
        assert_eq!(least_format(&checks, 0.02), Some(Format::Q32_32));
        assert_eq!(least_format(&checks[..3], 0.001), None);
        // On the M0 fast Q16.16 (which meets the bound) is cheapest; on the M4F f32.
        assert_eq!(
            cheapest_meeting(&checks, 0.001, &CORTEX_M0),
            Some((Format::Q16_16, Maths::Fast))
        );
        assert_eq!(
            cheapest_meeting(&checks, 0.001, &CORTEX_M4F),
            Some((Format::F32, Maths::Exact))
        );
        // Without them: the M0 takes f64 before Q32.32 (measured dearer there).
        let rest = [checks[2].clone(), checks[4].clone()];
        assert_eq!(
            cheapest_meeting(&rest, 0.02, &CORTEX_M0),
            Some((Format::F64, Maths::Exact))
        );
        assert_eq!(
            cheapest_meeting(&rest, 0.001, &CORTEX_M4F),
            Some((Format::F64, Maths::Exact))
        );
    }

    #[test]
    fn the_test_renders_find_a_format_for_minray() {
        let file = scene_file::load(&scenes().join("minray.h")).unwrap();
        let scene = ChartScene::Minray(&file, minray::Variant::Card);
        let checks = check_formats(scene, 16, 2);
        assert_eq!(checks.len(), 8);
        // f64 against itself.
        let f64_exact = &checks[6];
        assert_eq!(
            (f64_exact.format, f64_exact.maths),
            (Format::F64, Maths::Exact)
        );
        assert!(f64_exact.meets(0.0));
        assert!(least_format(&checks, 0.001).is_some());
    }

    #[test]
    fn footprint_table_is_read_per_target() {
        let text = "## Peak stack against recursion depth (f32, 128², bytes)\n\n\
                    | target | depth 1 | 2 | 3 | per level |\n|---|---:|---:|---:|---:|\n\
                    | `thumbv6m-none-eabi` | 1,276 | 1,576 | 1,776 | 234 |\n\
                    | `thumbv7em-none-eabihf` | 1,028 | 1,224 | 1,416 | 192 |\n";
        let f = parse_footprint(text, "thumbv7em-none-eabihf").unwrap();
        assert_eq!(f.per_level, 192);
        assert_eq!(f.base, Some(1028 - 192));
        assert_eq!(f.measured, [(1, 1028), (2, 1224), (3, 1416)]);
        // A measured depth is quoted; another is extrapolated from the base.
        assert!(
            describe_stack(Some(&f), 3)
                .starts_with("1416 bytes on thumbv7em-none-eabihf (measured")
        );
        assert!(describe_stack(Some(&f), 5).starts_with(&format!("{} bytes", 836 + 5 * 192)));
        let m0 = parse_footprint(text, "thumbv6m-none-eabi").unwrap();
        assert_eq!(m0.per_level, 234);
        assert_eq!(parse_footprint(text, "riscv32imac-unknown-none-elf"), None);
    }

    #[test]
    fn footprint_prose_is_read_when_there_is_no_table() {
        let text = "The base is 1 208 bytes.\nEach level costs 296 bytes per level.\n";
        let f = parse_footprint(text, "thumbv7em-none-eabihf").unwrap();
        assert_eq!((f.per_level, f.base), (296, Some(1208)));
        assert!(describe_stack(Some(&f), 3).starts_with("2096 bytes"));
        assert_eq!(
            parse_footprint("no figures here", "thumbv7em-none-eabihf"),
            None
        );
        assert!(describe_stack(None, 3).starts_with("not measured"));
    }
}
