//! `cardray accel-chart`: what each acceleration structure costs and saves, against the
//! number of primitives.
//!
//! For every structure ([`AccelKind::ALL`]), two primitive kinds ([`Primitive`]: random
//! spheres and small random triangles in the unit cube, `f32`) and `N` from 10 up to
//! `--max-n` in 1-2-5 steps, it builds the structure ([`Built::build`]), traces a fixed
//! batch of random rays (origins in the cube, directions uniform on the sphere) with
//! [`accel::nearest`] and each primitive's own `intersect`, as the renderer does, and
//! records nanoseconds per ray (the fastest of a few passes, one thread), build
//! milliseconds and bytes per primitive. `none` is linear search, the `O(N)` line; it runs
//! only while rays x N stays within [`NONE_BUDGET`] tests. Every other structure's answer
//! for every ray (the primitive's index and the bits of `t`) must equal `none`'s wherever
//! `none` ran: a mismatch ends the run with an error naming the structure and `N`.
//!
//! The PNG has four panels (ns per ray for spheres and for triangles, build time, memory
//! per primitive); the CSV has one row per structure, primitive kind and `N`, a structure
//! that is not built in yet (`BuildError::Unsupported`) or a capped `none` keeping its row
//! with empty figures and a note. Both files are written together
//! ([`crate::output::write_all_atomically`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cardray::accel::{self, AccelKind, BuildError};
use cardray::geom::Aabb;
use cardray::shapes::{Sphere, Triangle};
use cardray::{Ray, Vec3};
use clap::Args;

use super::plot::{compact, register_font};
use crate::accel::Built;
use crate::output::{refuse_output_over_input, write_all_atomically};

/// `cardray accel-chart -o docs/acceleration.png --csv docs/acceleration.csv`.
#[derive(Debug, Args)]
pub struct AccelChartArgs {
    /// The chart to write (`.png`).
    #[arg(short, long)]
    pub output: PathBuf,
    /// The table to write: one row per structure, primitive kind and N.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The largest number of primitives (the sweep goes 10, 20, 50, 100, ... up to it).
    #[arg(long, value_name = "N", default_value_t = 1_000_000,
          value_parser = clap::value_parser!(u64).range(10..=10_000_000))]
    pub max_n: u64,
    /// Stop at N = 10^4 (for CI: seconds, not minutes).
    #[arg(long)]
    pub quick: bool,
    /// Random rays traced per structure and N.
    #[arg(long, value_name = "K", default_value_t = DEFAULT_RAYS,
          value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub rays: u32,
    /// The seed of the primitives and rays.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Print nothing but errors.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Rays a batch, by default.
pub const DEFAULT_RAYS: u32 = 4_000;
/// `--quick`'s largest N.
pub const QUICK_MAX_N: u64 = 10_000;
/// `none` runs only while rays x N is at most this many primitive tests (a few seconds).
pub const NONE_BUDGET: f64 = 2e8;
/// Timing passes stop after this long (the first pass always runs)...
const MIN_TIMING: Duration = Duration::from_millis(40);
/// ... or this many passes.
const MAX_PASSES: u32 = 8;

/// The primitives of a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    /// Random spheres of radius `0.3 / cbrt(N)` (about 11 % of the cube's volume).
    Sphere,
    /// Random triangles, each vertex within `0.5 / cbrt(N)` of its centre on each axis.
    Triangle,
}

impl Primitive {
    /// Both, in panel order.
    pub const ALL: [Self; 2] = [Self::Sphere, Self::Triangle];

    /// The CSV's word.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Triangle => "triangle",
        }
    }
}

/// One structure at one N: a row of the CSV, a point of the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct AccelRow {
    /// The structure.
    pub structure: AccelKind,
    /// The primitives.
    pub primitive: Primitive,
    /// How many.
    pub n: usize,
    /// Rays traced a pass.
    pub rays: usize,
    /// Nanoseconds a ray, the fastest pass (`None`: not measured).
    pub ns_per_ray: Option<f64>,
    /// Build time in milliseconds.
    pub build_ms: Option<f64>,
    /// Bytes of the structure (nodes, indices, cells) per primitive.
    pub bytes_per_primitive: Option<f64>,
    /// Rays that hit something.
    pub hits: Option<usize>,
    /// Whether every ray's answer was compared with `none`'s (and equal).
    pub checked_against_none: bool,
    /// Why figures are missing.
    pub note: String,
}

/// The N of a sweep: 10, 20, 50, 100, ... up to `max_n`, and `max_n` itself.
pub fn sizes(max_n: u64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut decade = 10_u64;
    'outer: loop {
        for m in [1, 2, 5] {
            let n = decade * m;
            if n > max_n {
                break 'outer;
            }
            out.push(n as usize);
        }
        decade *= 10;
    }
    if out.last().is_some_and(|&n| n as u64 != max_n) {
        out.push(max_n as usize);
    }
    out
}

/// SplitMix64: small, seeded, the same on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1_u64 << 24) as f32
    }

    fn point(&mut self) -> Vec3<f32> {
        Vec3::new(self.unit(), self.unit(), self.unit())
    }

    /// Uniform on the unit sphere.
    fn direction(&mut self) -> Vec3<f32> {
        let z = 2.0 * self.unit() - 1.0;
        let phi = std::f32::consts::TAU * self.unit();
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// A primitive as the sweep uses it.
trait Shape {
    fn hit(&self, ray: &Ray<f32>, t_max: f32) -> Option<f32>;
    fn aabb(&self) -> Option<Aabb<f32>>;
}

impl Shape for Sphere<f32> {
    #[inline]
    fn hit(&self, ray: &Ray<f32>, t_max: f32) -> Option<f32> {
        self.intersect(ray, 0.0, t_max).map(|h| h.t)
    }
    fn aabb(&self) -> Option<Aabb<f32>> {
        self.bounds()
    }
}

impl Shape for Triangle<f32> {
    #[inline]
    fn hit(&self, ray: &Ray<f32>, t_max: f32) -> Option<f32> {
        self.intersect(ray, 0.0, t_max).map(|h| h.t)
    }
    fn aabb(&self) -> Option<Aabb<f32>> {
        self.bounds()
    }
}

fn spheres(n: usize, rng: &mut Rng) -> Vec<Sphere<f32>> {
    let r = 0.3 / (n as f32).cbrt();
    (0..n).map(|_| Sphere::new(rng.point(), r)).collect()
}

fn triangles(n: usize, rng: &mut Rng) -> Vec<Triangle<f32>> {
    let s = 0.5 / (n as f32).cbrt();
    (0..n)
        .map(|_| {
            let c = rng.point();
            let mut v = || {
                c + Vec3::new(
                    s * (2.0 * rng.unit() - 1.0),
                    s * (2.0 * rng.unit() - 1.0),
                    s * (2.0 * rng.unit() - 1.0),
                )
            };
            Triangle::flat([v(), v(), v()])
        })
        .collect()
}

/// The batch of rays: origins uniform in the unit cube, directions uniform.
fn rays(count: usize, seed: u64) -> Vec<Ray<f32>> {
    let mut rng = Rng(seed ^ 0x7261_7973);
    (0..count)
        .map(|_| Ray::new(rng.point(), rng.direction()))
        .collect()
}

/// A ray's answer: the primitive's index and the bits of `t`.
type Answer = Option<(u32, u32)>;

/// One structure's figures at one N.
struct Measured {
    answers: Vec<Answer>,
    ns_per_ray: f64,
    build_ms: f64,
    memory: usize,
}

fn measure<S: Shape>(
    shapes: &[S],
    rays: &[Ray<f32>],
    kind: AccelKind,
) -> Result<Measured, BuildError> {
    measure_with(shapes, rays, |boxes| Built::build(kind, boxes))
}

/// [`measure`] with the structure `build` makes from the boxes.
fn measure_with<S: Shape>(
    shapes: &[S],
    rays: &[Ray<f32>],
    build: impl FnOnce(&[Option<Aabb<f32>>]) -> Result<Built<f32>, BuildError>,
) -> Result<Measured, BuildError> {
    let boxes: Vec<Option<Aabb<f32>>> = shapes.iter().map(Shape::aabb).collect();
    let built = build(&boxes)?;
    let build_ms = built.build_time.as_secs_f64() * 1e3;
    let memory = built.memory();
    let accel = built.accel();
    let trace = |ray: &Ray<f32>| -> Answer {
        accel::nearest(&accel, shapes.len(), ray, f32::INFINITY, |i, t_max| {
            shapes.get(i)?.hit(ray, t_max).map(|t| (t, ()))
        })
        .map(|(i, t, ())| (i as u32, t.to_bits()))
    };
    let started = Instant::now();
    let answers: Vec<Answer> = rays.iter().map(trace).collect();
    let mut best = started.elapsed();
    let mut passes = 1;
    let mut total = best;
    while total < MIN_TIMING && passes < MAX_PASSES {
        let started = Instant::now();
        for ray in rays {
            std::hint::black_box(trace(std::hint::black_box(ray)));
        }
        let pass = started.elapsed();
        best = best.min(pass);
        total += pass;
        passes += 1;
    }
    Ok(Measured {
        answers,
        ns_per_ray: best.as_secs_f64() * 1e9 / rays.len() as f64,
        build_ms,
        memory,
    })
}

/// Every structure over `shapes`: the rows, in [`AccelKind::ALL`] order; an error if a
/// structure's answer differs from `none`'s.
fn sweep_one<S: Shape>(
    shapes: &[S],
    primitive: Primitive,
    rays: &[Ray<f32>],
    say: &mut dyn FnMut(&str),
) -> Result<Vec<AccelRow>, String> {
    let n = shapes.len();
    let mut rows = Vec::new();
    let mut reference: Option<Vec<Answer>> = None;
    for kind in AccelKind::ALL {
        let mut row = AccelRow {
            structure: kind,
            primitive,
            n,
            rays: rays.len(),
            ns_per_ray: None,
            build_ms: None,
            bytes_per_primitive: None,
            hits: None,
            checked_against_none: false,
            note: String::new(),
        };
        if kind == AccelKind::None && rays.len() as f64 * n as f64 > NONE_BUDGET {
            row.note = format!(
                "not run: {} rays x {n} > {NONE_BUDGET:.0e} tests; answers not checked",
                rays.len()
            );
            rows.push(row);
            continue;
        }
        match measure(shapes, rays, kind) {
            Ok(m) => {
                if let Some(expected) = &reference {
                    if let Some(j) = (0..rays.len()).find(|&j| m.answers[j] != expected[j]) {
                        return Err(format!(
                            "{} differs from none at N = {n} {}s: ray {j} found {} where none found {}",
                            kind.name(),
                            primitive.name(),
                            describe(m.answers[j]),
                            describe(expected[j])
                        ));
                    }
                    row.checked_against_none = true;
                }
                row.ns_per_ray = Some(m.ns_per_ray);
                row.build_ms = Some(m.build_ms);
                row.bytes_per_primitive = Some(m.memory as f64 / n as f64);
                row.hits = Some(m.answers.iter().flatten().count());
                say(&format!(
                    "{} {n} {}s: {:.0} ns/ray, build {:.2} ms, {:.1} bytes/primitive{}",
                    kind.name(),
                    primitive.name(),
                    m.ns_per_ray,
                    m.build_ms,
                    m.memory as f64 / n as f64,
                    if row.checked_against_none {
                        ", same hits as none"
                    } else {
                        ""
                    }
                ));
                if kind == AccelKind::None {
                    reference = Some(m.answers);
                }
            }
            Err(BuildError::Unsupported { kind: name }) => {
                row.note = format!("not built in: the {name} structure is not merged yet");
            }
            Err(e) => {
                return Err(format!(
                    "{} at N = {n} {}s: {e}",
                    kind.name(),
                    primitive.name()
                ));
            }
        }
        rows.push(row);
    }
    Ok(rows)
}

fn describe(a: Answer) -> String {
    a.map_or_else(
        || "no hit".to_owned(),
        |(i, t)| format!("primitive {i} at t = {}", f32::from_bits(t)),
    )
}

/// Every row of a chart: every primitive kind, N in [`sizes`] and structure.
pub fn sweep(
    max_n: u64,
    ray_count: usize,
    seed: u64,
    say: &mut dyn FnMut(&str),
) -> Result<Vec<AccelRow>, String> {
    let rays = rays(ray_count, seed);
    let mut rows = Vec::new();
    for primitive in Primitive::ALL {
        for n in sizes(max_n) {
            let mut rng = Rng(seed.wrapping_mul(1_000_003) ^ n as u64);
            let more = match primitive {
                Primitive::Sphere => sweep_one(&spheres(n, &mut rng), primitive, &rays, say)?,
                Primitive::Triangle => sweep_one(&triangles(n, &mut rng), primitive, &rays, say)?,
            };
            rows.extend(more);
        }
    }
    // The grid's cell-size trade-off: cells per primitive from 1/8 to 32 over the same
    // spheres (rows `grid` with the density in the note; the default is 4).
    let n = sizes(max_n)
        .into_iter()
        .filter(|&n| n <= 10_000)
        .max()
        .unwrap_or(10);
    let mut rng = Rng(seed.wrapping_mul(1_000_003) ^ n as u64);
    let shapes = spheres(n, &mut rng);
    let linear = measure(&shapes, &rays, AccelKind::None).map_err(|e| e.to_string())?;
    for density in GRID_DENSITIES {
        let m = measure_with(&shapes, &rays, |boxes| Built::grid(boxes, Some(density)))
            .map_err(|e| format!("grid at density {density}: {e}"))?;
        if m.answers != linear.answers {
            return Err(format!(
                "the grid at {density} cells a primitive differs from none at N = {n} spheres"
            ));
        }
        say(&format!(
            "grid {n} spheres at {density} cells a primitive: {:.0} ns/ray, build {:.2} ms, \
             {:.1} bytes/primitive",
            m.ns_per_ray,
            m.build_ms,
            m.memory as f64 / n as f64
        ));
        rows.push(AccelRow {
            structure: AccelKind::Grid,
            primitive: Primitive::Sphere,
            n,
            rays: rays.len(),
            ns_per_ray: Some(m.ns_per_ray),
            build_ms: Some(m.build_ms),
            bytes_per_primitive: Some(m.memory as f64 / n as f64),
            hits: Some(m.answers.iter().flatten().count()),
            checked_against_none: true,
            note: format!("{GRID_DENSITY_NOTE} {density}"),
        });
    }
    Ok(rows)
}

/// Cells per primitive of the grid's trade-off series.
pub const GRID_DENSITIES: [f64; 9] = [0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0];
/// The note that marks a row of the grid's trade-off series (the density follows it).
pub const GRID_DENSITY_NOTE: &str = "grid density";

/// The CSV's columns, in order.
pub const ACCEL_CSV_COLUMNS: [&str; 10] = [
    "structure",
    "primitive",
    "n",
    "rays",
    "ns_per_ray",
    "build_ms",
    "bytes_per_primitive",
    "hits",
    "checked_against_none",
    "note",
];

/// The table: a header of [`ACCEL_CSV_COLUMNS`] and a line per row, missing figures empty.
pub fn accel_csv(rows: &[AccelRow]) -> String {
    let mut out = ACCEL_CSV_COLUMNS.join(",");
    out.push('\n');
    let opt = |v: Option<f64>, d: usize| v.map_or_else(String::new, |v| format!("{v:.d$}"));
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},\"{}\"",
            r.structure.name(),
            r.primitive.name(),
            r.n,
            r.rays,
            opt(r.ns_per_ray, 1),
            opt(r.build_ms, 3),
            opt(r.bytes_per_primitive, 2),
            r.hits.map_or_else(String::new, |h| h.to_string()),
            r.checked_against_none,
            r.note.replace('"', "\"\"")
        );
    }
    out
}

/// `4 cores, AMD EPYC, 2026-12-17`: what the figures were measured on.
pub fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(0, std::num::NonZero::get);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned());
    format!("{cores} cores, {cpu}, {}", today())
}

/// Today's date in UTC, `YYYY-MM-DD`.
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    // Howard Hinnant's days-to-civil.
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

fn colour(kind: AccelKind) -> plotters::style::RGBColor {
    use plotters::style::RGBColor;
    match kind {
        AccelKind::None => RGBColor(110, 110, 110),
        AccelKind::Bvh => RGBColor(31, 88, 180),
        AccelKind::Grid => RGBColor(30, 150, 60),
        AccelKind::Bsp => RGBColor(230, 130, 0),
        AccelKind::Kd => RGBColor(200, 30, 40),
        AccelKind::Bih => RGBColor(140, 60, 170),
    }
}

/// Panel size in pixels.
const PANEL: (u32, u32) = (800, 560);
/// Height of the title band.
const TITLE: u32 = 130;

/// The four panels' measures.
#[derive(Clone, Copy)]
enum Measure {
    Ns(Primitive),
    BuildMs,
    Bytes,
}

impl Measure {
    const ALL: [Self; 4] = [
        Self::Ns(Primitive::Sphere),
        Self::Ns(Primitive::Triangle),
        Self::BuildMs,
        Self::Bytes,
    ];

    fn title(self) -> &'static str {
        match self {
            Self::Ns(Primitive::Sphere) => "ns per ray (nearest hit), random spheres",
            Self::Ns(Primitive::Triangle) => "ns per ray (nearest hit), random triangles",
            Self::BuildMs => "build ms (circles: spheres, triangles: triangles)",
            Self::Bytes => "bytes per primitive (circles: spheres, triangles: triangles)",
        }
    }

    fn value(self, r: &AccelRow) -> Option<f64> {
        match self {
            Self::Ns(p) if p == r.primitive => r.ns_per_ray,
            Self::Ns(_) => None,
            Self::BuildMs => r.build_ms,
            Self::Bytes => r.bytes_per_primitive,
        }
        .filter(|v| *v > 0.0 && v.is_finite())
    }
}

/// The chart as PNG bytes.
pub fn draw(rows: &[AccelRow], title: &str, notes: &[String]) -> Result<Vec<u8>, String> {
    use plotters::prelude::*;
    register_font();
    let (w, h) = (PANEL.0 * 2, PANEL.1 * 2 + TITLE);
    let mut buffer = vec![255_u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(txt)?;
        let (top, body) = root.split_vertically(TITLE);
        top.draw(&Text::new(
            title.to_owned(),
            (20, 8),
            ("sans-serif", 24).into_font().style(FontStyle::Bold),
        ))
        .map_err(txt)?;
        let mut x = 20;
        for kind in AccelKind::ALL {
            let built = rows
                .iter()
                .any(|r| r.structure == kind && r.ns_per_ray.is_some());
            let word = if built {
                kind.name().to_owned()
            } else {
                format!("{} (not built)", kind.name())
            };
            top.draw(&Text::new(
                word.clone(),
                (x, 42),
                ("sans-serif", 18)
                    .into_font()
                    .style(FontStyle::Bold)
                    .color(&colour(kind)),
            ))
            .map_err(txt)?;
            x += 16 + 10 * word.chars().count() as i32;
        }
        for (line, text) in notes.iter().enumerate() {
            top.draw(&Text::new(
                text.clone(),
                (20, 68 + 19 * line as i32),
                ("sans-serif", 15).into_font(),
            ))
            .map_err(txt)?;
        }
        let panels = body.split_evenly((2, 2));
        for (panel, measure) in panels.iter().zip(Measure::ALL) {
            draw_panel(panel, measure, rows)?;
        }
        root.present().map_err(txt)?;
    }
    let image = image::RgbImage::from_raw(w, h, buffer).ok_or("chart buffer size")?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(png)
}

fn txt<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

type Area<'a> =
    plotters::drawing::DrawingArea<plotters::prelude::BitMapBackend<'a>, plotters::coord::Shift>;

fn draw_panel(panel: &Area<'_>, measure: Measure, rows: &[AccelRow]) -> Result<(), String> {
    use plotters::prelude::*;
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((r.n as f64, measure.value(r)?)))
        .collect();
    if points.is_empty() {
        panel
            .draw(&Text::new(
                format!("{}: nothing measured", measure.title()),
                (30, 30),
                ("sans-serif", 18).into_font(),
            ))
            .map_err(txt)?;
        return Ok(());
    }
    let (x_lo, x_hi, y_lo, y_hi) = points.iter().fold(
        (f64::INFINITY, 0.0_f64, f64::INFINITY, 0.0_f64),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    // Bytes per primitive hardly change with N: a wider range shows more labels.
    let spread = if matches!(measure, Measure::Bytes) {
        3.0
    } else {
        1.6
    };
    let mut chart = ChartBuilder::on(panel)
        .margin(16)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .caption(measure.title(), ("sans-serif", 19))
        .build_cartesian_2d(
            ((x_lo / 1.3)..(x_hi * 1.3)).log_scale(),
            ((y_lo / spread)..(y_hi * spread)).log_scale(),
        )
        .map_err(txt)?;
    chart
        .configure_mesh()
        .x_desc("N primitives")
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| compact(*v))
        .y_label_formatter(&|v| compact(*v))
        .light_line_style(RGBColor(238, 238, 238))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(txt)?;
    for kind in AccelKind::ALL {
        for primitive in Primitive::ALL {
            let series: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.structure == kind && r.primitive == primitive)
                .filter(|r| !r.note.starts_with(GRID_DENSITY_NOTE))
                .filter_map(|r| Some((r.n as f64, measure.value(r)?)))
                .collect();
            if series.is_empty() {
                continue;
            }
            let c = colour(kind);
            let width = if primitive == Primitive::Sphere { 2 } else { 1 };
            chart
                .draw_series(LineSeries::new(series.clone(), c.stroke_width(width)))
                .map_err(txt)?;
            match primitive {
                Primitive::Sphere => chart
                    .draw_series(series.iter().map(|&p| Circle::new(p, 4, c.filled())))
                    .map(|_| ()),
                Primitive::Triangle => chart
                    .draw_series(
                        series
                            .iter()
                            .map(|&p| TriangleMarker::new(p, 5, c.filled())),
                    )
                    .map(|_| ()),
            }
            .map_err(txt)?;
        }
    }
    Ok(())
}

/// Runs `cardray accel-chart`.
pub fn run(args: &AccelChartArgs) -> Result<(), String> {
    let mut outputs = vec![args.output.as_path()];
    outputs.extend(args.csv.as_deref());
    refuse_output_over_input(&outputs, &[]).map_err(|e| e.to_string())?;
    if args.csv.as_deref() == Some(args.output.as_path()) {
        return Err("--csv and -o name the same file".to_owned());
    }
    let max_n = if args.quick {
        args.max_n.min(QUICK_MAX_N)
    } else {
        args.max_n
    };
    let quiet = args.quiet;
    let mut say = |s: &str| {
        if !quiet {
            eprintln!("cardray accel-chart: {s}");
        }
    };
    let rows = sweep(max_n, args.rays as usize, args.seed, &mut say)?;
    let missing: Vec<&str> = AccelKind::ALL
        .into_iter()
        .filter(|&k| {
            !rows
                .iter()
                .any(|r| r.structure == k && r.ns_per_ray.is_some())
        })
        .map(AccelKind::name)
        .collect();
    if !missing.is_empty() {
        say(&format!("not built in, skipped: {}", missing.join(", ")));
    }
    let none_max = rows
        .iter()
        .filter(|r| r.structure == AccelKind::None && r.ns_per_ray.is_some())
        .map(|r| r.n)
        .max()
        .unwrap_or(0);
    let title = format!(
        "Acceleration structures: {} random rays a batch, f32, 1 thread, N = 10 .. {}",
        args.rays,
        compact(max_n as f64)
    );
    let notes = vec![
        format!(
            "thick line, circles: spheres (radius 0.3/cbrt N in the unit cube); thin line, \
             triangles: small random triangles; rays start in the cube, directions uniform"
        ),
        format!(
            "none (linear search) runs while rays x N <= {NONE_BUDGET:.0e} tests (here N <= {}); \
             every structure's nearest hit equals none's for every ray there; none has no build \
             and no memory",
            compact(none_max as f64)
        ),
        format!(
            "measured on {}; ns per ray is the fastest of up to {MAX_PASSES} passes; figures \
             depend on the machine and its load",
            machine()
        ),
    ];
    let png = draw(&rows, &title, &notes)?;
    let csv = accel_csv(&rows);
    let mut files: Vec<(&Path, &[u8])> = vec![(args.output.as_path(), png.as_slice())];
    if let Some(path) = &args.csv {
        files.push((path.as_path(), csv.as_bytes()));
    }
    write_all_atomically(&files).map_err(|e| e.to_string())?;
    say(&format!("wrote {}", args.output.display()));
    if let Some(path) = &args.csv {
        say(&format!("wrote {}", path.display()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_step_1_2_5_and_end_at_max() {
        assert_eq!(sizes(100), [10, 20, 50, 100]);
        assert_eq!(sizes(300), [10, 20, 50, 100, 200, 300]);
        assert_eq!(sizes(10), [10]);
        assert_eq!(sizes(1_000_000).len(), 16);
    }

    #[test]
    fn today_is_a_date() {
        let d = today();
        assert_eq!(d.len(), 10);
        assert!(d.starts_with("20"), "{d}");
    }

    #[test]
    fn a_tiny_chart_writes_both_files_with_a_row_per_structure_kind_and_n() {
        let dir = tempfile::tempdir().unwrap();
        let args = AccelChartArgs {
            output: dir.path().join("acceleration.png"),
            csv: Some(dir.path().join("acceleration.csv")),
            max_n: 100,
            quick: false,
            rays: 200,
            seed: 7,
            quiet: true,
        };
        run(&args).unwrap();
        let image = image::open(&args.output).unwrap().to_rgb8();
        assert_eq!(image.dimensions(), (PANEL.0 * 2, PANEL.1 * 2 + TITLE));
        let csv = std::fs::read_to_string(args.csv.as_ref().unwrap()).unwrap();
        let all: Vec<&str> = csv.lines().collect();
        assert_eq!(all[0], ACCEL_CSV_COLUMNS.join(","));
        let (density, lines): (Vec<&str>, Vec<&str>) =
            all.iter().partition(|l| l.contains(GRID_DENSITY_NOTE));
        // The grid's trade-off: one row a density, at the largest N.
        assert_eq!(density.len(), GRID_DENSITIES.len());
        assert!(density.iter().all(|l| l.starts_with("grid,sphere,100,")));
        // 6 structures x 2 primitive kinds x N in {10, 20, 50, 100}.
        assert_eq!(lines.len() - 1, AccelKind::ALL.len() * 2 * 4);
        for kind in AccelKind::ALL {
            for n in [10, 20, 50, 100] {
                for p in Primitive::ALL {
                    let prefix = format!("{},{},{n},", kind.name(), p.name());
                    assert_eq!(
                        lines.iter().filter(|l| l.starts_with(&prefix)).count(),
                        1,
                        "{prefix}"
                    );
                }
            }
        }
        // none and the BVH always run at this size, and agree (else `run` fails).
        for prefix in ["none,sphere,100,", "bvh,triangle,100,"] {
            let line = lines.iter().find(|l| l.starts_with(prefix)).unwrap();
            let fields: Vec<&str> = line.split(',').collect();
            assert!(fields[4].parse::<f64>().unwrap() > 0.0, "{line}");
        }
        let bvh = lines
            .iter()
            .find(|l| l.starts_with("bvh,sphere,100,"))
            .unwrap();
        assert!(bvh.contains(",true,"), "{bvh}");
    }

    #[test]
    fn every_structure_finds_linear_searchs_hits() {
        let mut say = |_: &str| {};
        let rows = sweep(50, 300, 3, &mut say).unwrap();
        assert!(rows.iter().any(|r| r.hits.unwrap_or(0) > 0));
        for r in rows.iter().filter(|r| r.structure != AccelKind::None) {
            assert!(r.ns_per_ray.is_none() || r.checked_against_none, "{r:?}");
        }
    }
}
