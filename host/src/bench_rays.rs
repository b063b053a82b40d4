//! `cardray bench-rays`: the workload of the Embree anchor (`shared/reference/embree_rays.c`)
//! on the core's [`Mesh`] in `f32`: one camera ray a pixel, one shadow ray a hit, repeated
//! until a second has passed, and one line of figures to set beside Embree's.
//!
//! The C's camera, light and ray formulas are followed in its order of `f32` operations. The
//! mesh is read by the project's OBJ reader ([`crate::obj`]), which skips zero-area
//! triangles; the C keeps them (they can never be hit), so the line gives both counts:
//! `triangles` traced and `skipped`, whose sum is the C's `triangles`.

use std::path::PathBuf;
use std::time::Instant;

use cardray::accel::AccelKind;
use cardray::shapes::Mesh;
use cardray::{MAX_SIDE, Ray, Vec3};
use rayon::prelude::*;

use crate::accel::{Built, Choice};

/// Most triangles `--subdiv` may make (each split quadruples them).
pub const MAX_TRIANGLES: usize = 1 << 26;

/// `cardray bench-rays`'s arguments.
#[derive(Debug, clap::Args)]
pub struct BenchRaysArgs {
    /// The mesh: a Wavefront OBJ file.
    pub mesh: PathBuf,
    /// Picture side: N x N camera rays a repetition.
    #[arg(long, value_name = "N",
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SIDE)))]
    pub size: u32,
    /// The structure over the triangles (`none` tests every triangle: slow).
    #[arg(long, value_name = "X", default_value = "bvh", value_parser = parse_choice)]
    pub accel: Choice,
    /// Threads the rows are shared among (the anchor uses one).
    #[arg(long, value_name = "T", default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: u32,
    /// Split every triangle into four at its edges' midpoints, S times.
    #[arg(long, value_name = "S", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=12))]
    pub subdiv: u32,
}

fn parse_choice(name: &str) -> Result<Choice, String> {
    Choice::from_name(name).ok_or_else(|| {
        format!(
            "unknown acceleration structure `{name}`, expected one of {}",
            Choice::NAMES.join(", ")
        )
    })
}

/// What one run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Figures {
    /// Triangles traced.
    pub triangles: usize,
    /// Triangles left out for zero area (the C traces them: its count is the sum).
    pub skipped: usize,
    /// Building the structure, in milliseconds.
    pub build_ms: f64,
    /// Picture side.
    pub size: u32,
    /// Repetitions of the picture.
    pub reps: u32,
    /// Camera rays that hit the mesh (one repetition).
    pub hits: u64,
    /// Of those, the points the light sees.
    pub lit: u64,
    /// The sum of the hits' distances (one repetition), a checksum.
    pub sum_t: f64,
    /// Million rays (camera and shadow) a second.
    pub mrays_per_s: f64,
    /// Threads used.
    pub threads: u32,
    /// The structure built.
    pub accel: AccelKind,
}

impl std::fmt::Display for Figures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "cardray triangles={} skipped={} build_ms={:.1} size={} reps={} hits={} lit={} \
             sum_t={:.3} Mrays_per_s={:.2} (primary+shadow, {} thread{}, accel {})",
            self.triangles,
            self.skipped,
            self.build_ms,
            self.size,
            self.reps,
            self.hits,
            self.lit,
            self.sum_t,
            self.mrays_per_s,
            self.threads,
            if self.threads == 1 { "" } else { "s" },
            self.accel.name()
        )
    }
}

/// Runs `cardray bench-rays` and prints its line.
pub fn run(args: &BenchRaysArgs) -> Result<(), String> {
    let figures = measure(args)?;
    println!("{figures}");
    Ok(())
}

/// Loads, subdivides, builds and times, as `args` say.
pub fn measure(args: &BenchRaysArgs) -> Result<Figures, String> {
    let file = crate::obj::load(&args.mesh, false).map_err(|e| e.to_string())?;
    let growth = 4_usize.checked_pow(args.subdiv).unwrap_or(usize::MAX);
    let c_triangles = file.file_triangles().saturating_mul(growth);
    if c_triangles > MAX_TRIANGLES {
        return Err(format!(
            "--subdiv {}: {} triangles would become {c_triangles}, more than {MAX_TRIANGLES}",
            args.subdiv,
            file.file_triangles()
        ));
    }
    let mut positions: Vec<Vec3<f32>> =
        file.positions.iter().copied().map(Vec3::from_f64).collect();
    let mut triangles = file.triangles.clone();
    for _ in 0..args.subdiv {
        (positions, triangles) = subdivide(&positions, &triangles);
    }
    // Rounding to f32 or halving edges can leave a triangle of zero area: skipped too.
    triangles.retain(|&[a, b, c]| {
        let p = |i: u32| positions[i as usize];
        (p(b) - p(a)).cross(p(c) - p(a)) != Vec3::ZERO
    });
    if triangles.is_empty() {
        return Err(format!(
            "{}: no triangle of non-zero area in f32",
            args.mesh.display()
        ));
    }

    let started = Instant::now();
    let plain = Mesh::new(&positions, &[], &triangles);
    let mut boxes = vec![None; triangles.len()];
    plain.triangle_boxes(&mut boxes);
    let kind = args.accel.resolve(boxes.iter().flatten().count());
    let built = Built::build(kind, &boxes).map_err(|e| format!("--accel {}: {e}", kind.name()))?;
    let mesh = plain.with_accel(built.accel());
    let build_ms = started.elapsed().as_secs_f64() * 1e3;

    let view = View::framing(&positions);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads as usize)
        .build()
        .map_err(|e| format!("--threads {}: {e}", args.threads))?;
    let size = args.size;
    let (reps, elapsed, (hits, lit, sum_t)) = pool.install(|| {
        let timer = Instant::now();
        let mut reps = 0_u32;
        loop {
            let rows: Vec<(u64, Vec<f32>)> = (0..size)
                .into_par_iter()
                .map(|y| view.row(&mesh, size, y))
                .collect();
            reps += 1;
            let elapsed = timer.elapsed().as_secs_f64();
            if elapsed >= 1.0 {
                // The C's running sum, in pixel order.
                let mut sum = 0.0_f64;
                let mut hits = 0_u64;
                let mut lit = 0_u64;
                for (row_lit, ts) in &rows {
                    lit += row_lit;
                    hits += ts.len() as u64;
                    for &t in ts {
                        sum += f64::from(t);
                    }
                }
                break (reps, elapsed, (hits, lit, sum));
            }
        }
    });
    let pixels = f64::from(size) * f64::from(size);
    let rays = f64::from(reps) * (pixels + hits as f64);
    Ok(Figures {
        triangles: triangles.len(),
        skipped: c_triangles - triangles.len(),
        build_ms,
        size,
        reps,
        hits,
        lit,
        sum_t,
        mrays_per_s: rays / elapsed / 1e6,
        threads: args.threads,
        accel: built.kind(),
    })
}

/// The C's 1 -> 4 midpoint split: each triangle's three midpoints appended as new vertices
/// (none shared between neighbours), the corner triangles and the middle one in its order.
fn subdivide(positions: &[Vec3<f32>], triangles: &[[u32; 3]]) -> (Vec<Vec3<f32>>, Vec<[u32; 3]>) {
    let mut v = positions.to_vec();
    v.reserve(3 * triangles.len());
    let mut t = Vec::with_capacity(4 * triangles.len());
    let mid = |p: Vec3<f32>, q: Vec3<f32>| {
        Vec3::new((p.x + q.x) / 2.0, (p.y + q.y) / 2.0, (p.z + q.z) / 2.0)
    };
    for &[a, b, c] in triangles {
        let p = |i: u32| positions[i as usize];
        let n = v.len() as u32;
        let (iab, ibc, ica) = (n, n + 1, n + 2);
        v.push(mid(p(a), p(b)));
        v.push(mid(p(b), p(c)));
        v.push(mid(p(c), p(a)));
        t.extend([[a, iab, ica], [iab, b, ibc], [ica, ibc, c], [iab, ibc, ica]]);
    }
    (v, t)
}

/// The C's camera and light, from the vertices' box.
#[derive(Clone, Copy, Debug)]
struct View {
    centre: Vec3<f32>,
    ext: f32,
    eye: Vec3<f32>,
    light: Vec3<f32>,
}

impl View {
    /// Camera on +z looking at the box centre, 30 degrees vertical, framing the mesh.
    fn framing(positions: &[Vec3<f32>]) -> Self {
        let (mut lo, mut hi) = (positions[0], positions[0]);
        for p in &positions[1..] {
            lo = Vec3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z));
            hi = Vec3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z));
        }
        let centre = Vec3::new(
            (lo.x + hi.x) / 2.0,
            (lo.y + hi.y) / 2.0,
            (lo.z + hi.z) / 2.0,
        );
        let ext = (hi.x - lo.x).max(hi.y - lo.y);
        // tanf(15 * M_PI / 180): the angle in double, rounded to float once.
        let half = (15.0 * std::f64::consts::PI / 180.0) as f32;
        let dist = ext / (2.0 * half.tan()) * 1.2;
        Self {
            centre,
            ext,
            eye: Vec3::new(centre.x, centre.y, hi.z + dist),
            light: Vec3::new(centre.x + ext, centre.y + 2.0 * ext, hi.z + ext),
        }
    }

    /// Row `y`: how many hits the light sees, and each hit's distance in pixel order.
    fn row(&self, mesh: &Mesh<'_, f32>, size: u32, y: u32) -> (u64, Vec<f32>) {
        let (c, eye, ext) = (self.centre, self.eye, self.ext);
        let n = size as f32;
        let py = (0.5 - (y as f32 + 0.5) / n) * ext * 1.2;
        let mut lit = 0;
        let mut ts = Vec::new();
        for x in 0..size {
            let px = ((x as f32 + 0.5) / n - 0.5) * ext * 1.2;
            let d = Vec3::new(c.x + px - eye.x, c.y + py - eye.y, c.z - eye.z);
            let len = (d.x * d.x + d.y * d.y + d.z * d.z).sqrt();
            let d = Vec3::new(d.x / len, d.y / len, d.z / len);
            let Some(hit) = mesh.intersect(&Ray::new(eye, d), 0.0, f32::INFINITY) else {
                continue;
            };
            let t = hit.t;
            ts.push(t);
            let p = Vec3::new(eye.x + d.x * t, eye.y + d.y * t, eye.z + d.z * t);
            let l = Vec3::new(self.light.x - p.x, self.light.y - p.y, self.light.z - p.z);
            if !mesh.hits(&Ray::new(p, l), 1e-4, 1.0) {
                lit += 1;
            }
        }
        (lit, ts)
    }
}
