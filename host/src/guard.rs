//! Cost guards: what a render will cost, known before it starts.
//!
//! [`Cost::of`] counts a job's camera rays (pixels times camera rays a pixel), bounds all its
//! rays (each camera ray's tree of reflected and refracted rays to the depth, each hit's
//! shadow rays to every light and area-light sample) and the picture file's bytes. Above
//! [`MAX_RAYS`] rays or [`MAX_OUTPUT_BYTES`] bytes `cardray render` refuses unless given
//! `--yes`, quoting the figures and the time at a rate measured on a short sample of the
//! picture's own pixels ([`Rate::measure`]). `cardray plan` prints the same figures
//! ([`crate::plan`]). docs/scale.md works an example through.

use std::fmt;
use std::time::{Duration, Instant};

use cardray::whitted::{self, Light, Sampling};

use crate::band::BandSpec;
use crate::formats::{Format, Maths};
use crate::output::{PictureFormat, PictureWriter};
use crate::render::Job;

/// Rays above which a render needs `--yes`: about three hours of one core at 10^6 rays a
/// second, a quarter of an hour on a dozen cores at cardray's faster rates.
pub const MAX_RAYS: f64 = 1e10;

/// Output bytes above which a render needs `--yes` (4 GB).
pub const MAX_OUTPUT_BYTES: u64 = 4_000_000_000;

/// What a render costs, counted from the scene and settings before any pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cost {
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Camera rays a pixel: exact for minray and for centre, regular and jittered sampling;
    /// for adaptive sampling the most it may take (every square split to its limit).
    pub camera_rays_per_pixel: f64,
    /// Rays of every kind a camera ray may lead to, at most (1 for a camera ray that hits
    /// nothing shiny and sees no light).
    pub rays_per_camera_ray: f64,
    /// The picture file's bytes, at most ([`PictureFormat::max_bytes`]).
    pub output_bytes: u64,
}

impl Cost {
    /// The cost of rendering `job` to a picture in `picture`.
    pub fn of(job: &Job<'_>, picture: PictureFormat) -> Self {
        let (width, height) = job.size();
        let (camera_rays_per_pixel, rays_per_camera_ray) = match job {
            Job::Minray { file, settings } => {
                let branches = [
                    file.spheres.iter().any(|s| s.material.specular != 0.0),
                    file.spheres.iter().any(|s| s.material.transmission != 0.0),
                ];
                let lights = file
                    .spheres
                    .iter()
                    .filter(|s| s.material.emission != 0.0)
                    .count() as f64;
                (1.0, ray_tree(settings.depth, branches, lights))
            }
            Job::World { file, settings, .. } => {
                let branches = [
                    file.materials.iter().any(|m| m.material.reflection > 0.0),
                    file.materials.iter().any(|m| m.material.transmission > 0.0),
                ];
                let shadow_rays: f64 = file.lights.iter().map(shadow_rays).sum();
                (
                    camera_rays_per_pixel(settings.sampling),
                    ray_tree(settings.depth, branches, shadow_rays),
                )
            }
        };
        Self {
            width,
            height,
            camera_rays_per_pixel,
            rays_per_camera_ray,
            output_bytes: picture.max_bytes(width, height),
        }
    }

    /// The cost of rendering band `band` of `job` into a band file: its rows, written as
    /// raw RGB (the bytes of a binary PPM of those rows).
    pub fn of_band(job: &Job<'_>, band: BandSpec) -> Self {
        let raw = PictureFormat::Ppm { ascii: false };
        let whole = Self::of(job, raw);
        let height = band.rows(whole.height).len() as u32;
        Self {
            height,
            output_bytes: raw.max_bytes(whole.width, height),
            ..whole
        }
    }

    /// Pixels in the picture.
    pub fn pixels(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// Camera rays in all (at most, for adaptive sampling).
    pub fn camera_rays(&self) -> f64 {
        self.pixels() as f64 * self.camera_rays_per_pixel
    }

    /// Rays of every kind in all, at most.
    pub fn rays(&self) -> f64 {
        self.camera_rays() * self.rays_per_camera_ray
    }

    /// Whether the render needs `--yes`.
    pub fn is_over_limits(&self) -> bool {
        self.rays() > MAX_RAYS || self.output_bytes > MAX_OUTPUT_BYTES
    }

    /// `4.29e9 camera rays (65535 x 65535 pixels x 1), at most 1.72e10 rays (limit 1e10),
    /// output up to 12.9 GB (limit 4 GB)`.
    pub fn describe(&self) -> String {
        let over = |over: bool, limit: &str| {
            if over {
                format!(" (limit {limit})")
            } else {
                String::new()
            }
        };
        format!(
            "{} camera rays ({} x {} pixels x {}), at most {} rays{}, output up to {}{}",
            count(self.camera_rays()),
            self.width,
            self.height,
            trim(self.camera_rays_per_pixel),
            count(self.rays()),
            over(self.rays() > MAX_RAYS, "1e10"),
            bytes(self.output_bytes),
            over(self.output_bytes > MAX_OUTPUT_BYTES, "4 GB"),
        )
    }
}

/// Camera rays a pixel of `sampling`, at most.
pub fn camera_rays_per_pixel(sampling: Sampling) -> f64 {
    match sampling {
        Sampling::Centre => 1.0,
        Sampling::Regular { n } | Sampling::Jittered { n } => f64::from(n) * f64::from(n),
        // The corners of a grid split `max_depth` times.
        Sampling::Adaptive { max_depth, .. } => (2f64.powi(max_depth as i32) + 1.0).powi(2),
    }
}

/// Shadow rays a hit sends to `light`.
fn shadow_rays(light: &Light<f64>) -> f64 {
    match *light {
        Light::Point { .. } | Light::Directional { .. } => 1.0,
        Light::Sphere { samples, .. } | Light::Rectangle { samples, .. } => {
            f64::from(samples) * f64::from(samples)
        }
    }
}

/// Rays one camera ray may lead to with `depth` levels (1: the camera ray alone): a tree
/// that branches at each hit into a reflected ray and a refracted one where any material
/// reflects or transmits, each traced ray sending `shadow_rays` rays to the lights.
fn ray_tree(depth: u32, [reflects, transmits]: [bool; 2], shadow_rays: f64) -> f64 {
    let branches = f64::from(u8::from(reflects) + u8::from(transmits));
    let traced: f64 = (0..depth).map(|level| branches.powi(level as i32)).sum();
    traced * (1.0 + shadow_rays)
}

/// The time a camera ray takes on one core, measured on a sample of the picture's pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    /// Seconds a camera ray takes on one core, shading and all its secondary rays included.
    pub seconds_per_camera_ray: f64,
    /// Seconds a pixel takes to write in the picture's format.
    pub seconds_per_pixel_written: f64,
    /// Pixels timed (each as often as the time allowed).
    pub pixels: u32,
    /// Camera rays timed.
    pub camera_rays: u64,
    /// Camera rays a pixel in the sample (regular and jittered sampling are timed at most
    /// 4 x 4 a pixel: a camera ray costs the same however many share the pixel).
    pub sample_rays_per_pixel: f64,
    /// How long the sample took: CPU time of the thread that rendered it where the system
    /// tells (unix), so that a loaded machine does not make the scene look slow; else
    /// wall-clock time.
    pub elapsed: Duration,
    /// Whether [`Self::elapsed`] is CPU time.
    pub cpu_time: bool,
}

/// A stopwatch of this thread's CPU time (unix: `CLOCK_THREAD_CPUTIME_ID`), or of
/// wall-clock time where there is none.
#[derive(Clone, Copy, Debug)]
struct Stopwatch {
    wall: Instant,
    cpu: Option<Duration>,
}

impl Stopwatch {
    fn start() -> Self {
        Self {
            wall: Instant::now(),
            cpu: thread_cpu_time(),
        }
    }

    /// CPU time since the start (wall-clock time without a CPU clock).
    fn elapsed(&self) -> Duration {
        match (self.cpu, thread_cpu_time()) {
            (Some(start), Some(now)) => now.saturating_sub(start),
            _ => self.wall.elapsed(),
        }
    }
}

#[cfg(unix)]
fn thread_cpu_time() -> Option<Duration> {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Some(Duration::new(
        u64::try_from(t.tv_sec).ok()?,
        u32::try_from(t.tv_nsec).ok()?,
    ))
}

#[cfg(not(unix))]
fn thread_cpu_time() -> Option<Duration> {
    None
}

/// Sample pixels per axis: 16 x 16 = 256 pixels spread over the picture.
const SAMPLE_AXIS: u32 = 16;
/// Rays per axis at most in the timed sample.
const SAMPLE_MAX_N: u32 = 4;
/// The sample repeats until it has taken this much CPU time (or [`SAMPLE_BUDGET`] has
/// passed).
const SAMPLE_MIN: Duration = Duration::from_millis(100);
/// Longest the sample takes by the wall clock, whatever the scene and the machine's load.
const SAMPLE_BUDGET: Duration = Duration::from_secs(2);

impl Rate {
    /// Times camera rays at 256 pixels spread over the picture on this thread (one core),
    /// in number format `format` with `maths`, and the picture format's writing of pixels.
    /// `Err` is the core's refusal of the scene in that format, described.
    pub fn measure(
        job: &Job<'_>,
        (format, maths): (Format, Maths),
        picture: PictureFormat,
    ) -> Result<Self, String> {
        let sample = sample_job(job);
        let (width, height) = job.size();
        let xs: Vec<u32> = spread(width);
        let ys: Vec<u32> = spread(height);
        let (camera_rays, pixels, elapsed, colours) = sample
            .with_renderer(format, maths, |renderer, _| {
                let started = Instant::now();
                let clock = Stopwatch::start();
                let (mut rays, mut pixels) = (0u64, 0u32);
                let mut colours = Vec::with_capacity(xs.len() * ys.len());
                'passes: loop {
                    for &y in &ys {
                        for &x in &xs {
                            let (colour, n) = renderer.pixel_and_samples(x, y);
                            rays += u64::from(n);
                            pixels += 1;
                            if colours.len() < xs.len() * ys.len() {
                                colours.push(colour);
                            }
                            if started.elapsed() > SAMPLE_BUDGET {
                                break 'passes;
                            }
                        }
                    }
                    if clock.elapsed() >= SAMPLE_MIN {
                        break;
                    }
                }
                (rays, pixels, clock.elapsed(), colours)
            })
            .map_err(|e| job.describe(&e))?;
        Ok(Self {
            seconds_per_camera_ray: elapsed.as_secs_f64() / camera_rays.max(1) as f64,
            seconds_per_pixel_written: time_writing(picture, &colours),
            pixels,
            camera_rays,
            sample_rays_per_pixel: camera_rays as f64 / f64::from(pixels.max(1)),
            elapsed,
            cpu_time: thread_cpu_time().is_some(),
        })
    }

    /// Seconds of one core to render and write a picture of `cost` (rendering spreads over
    /// threads; writing is on one).
    pub fn core_seconds(&self, cost: &Cost) -> f64 {
        self.seconds_per_camera_ray * cost.camera_rays() + self.writing_seconds(cost)
    }

    /// Seconds to write the picture's pixels.
    pub fn writing_seconds(&self, cost: &Cost) -> f64 {
        self.seconds_per_pixel_written * cost.pixels() as f64
    }

    /// Wall-clock seconds on `threads` threads.
    pub fn seconds_on(&self, cost: &Cost, threads: usize) -> f64 {
        self.seconds_per_camera_ray * cost.camera_rays() / threads.max(1) as f64
            + self.writing_seconds(cost)
    }

    /// Rays a second on one core, at most (camera rays and the bound of what they lead to).
    pub fn rays_per_second(&self, cost: &Cost) -> f64 {
        cost.rays_per_camera_ray / self.seconds_per_camera_ray
    }
}

impl fmt::Display for Rate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:.3} us a camera ray on one core ({} pixels timed, {} camera rays a pixel, \
             {:.2} s of {})",
            self.seconds_per_camera_ray * 1e6,
            self.pixels,
            trim(self.sample_rays_per_pixel),
            self.elapsed.as_secs_f64(),
            if self.cpu_time {
                "CPU"
            } else {
                "wall-clock time"
            }
        )
    }
}

/// The job to time: the same scene and settings, regular and jittered sampling capped at
/// [`SAMPLE_MAX_N`] rays per axis (a pixel of 1024 x 1024 rays would take seconds alone).
fn sample_job<'a>(job: &Job<'a>) -> Job<'a> {
    match *job {
        Job::Minray { .. } => *job,
        Job::World {
            file,
            mut settings,
            accel,
        } => {
            settings.sampling = match settings.sampling {
                Sampling::Regular { n } => Sampling::Regular {
                    n: n.min(SAMPLE_MAX_N),
                },
                Sampling::Jittered { n } => Sampling::Jittered {
                    n: n.min(SAMPLE_MAX_N),
                },
                other => other,
            };
            // Camera rays cost the same either way; casting needs no frame-wide buffer.
            settings.first_hit = whitted::FirstHit::RayCast;
            Job::World {
                file,
                settings,
                accel,
            }
        }
    }
}

/// Up to [`SAMPLE_AXIS`] coordinates spread evenly over `0..side` (each cell's middle).
fn spread(side: u32) -> Vec<u32> {
    let n = SAMPLE_AXIS.min(side);
    (0..n)
        .map(|i| ((2 * u64::from(i) + 1) * u64::from(side) / (2 * u64::from(n))) as u32)
        .collect()
}

/// Seconds a pixel takes to write in `picture`: rows of the sampled colours, tiled,
/// written to nowhere.
fn time_writing(picture: PictureFormat, colours: &[cardray::Rgb8]) -> f64 {
    use cardray::ScanlineSink;
    const WIDTH: u32 = 1024;
    const ROWS: u32 = 64;
    if colours.is_empty() {
        return 0.0;
    }
    let clock = Stopwatch::start();
    let Ok(mut writer) = PictureWriter::new(std::io::sink(), picture, WIDTH, ROWS) else {
        return 0.0;
    };
    let mut row = Vec::with_capacity(WIDTH as usize);
    for y in 0..ROWS {
        row.clear();
        let shift = y as usize * 7;
        row.extend((0..WIDTH as usize).map(|x| colours[(x + shift) % colours.len()]));
        if writer.write_scanline(y, &row).is_err() {
            return 0.0;
        }
    }
    let _ = writer.finish();
    clock.elapsed().as_secs_f64() / f64::from(WIDTH * ROWS)
}

/// Refuses a render over the limits unless `yes`, with the figures and the time at the
/// rate `measure` gives (called only then). `Ok(Some(note))`: over the limits, going ahead.
pub fn check(
    cost: &Cost,
    threads: usize,
    yes: bool,
    measure: impl FnOnce() -> Result<Rate, String>,
) -> Result<Option<String>, String> {
    if !cost.is_over_limits() {
        return Ok(None);
    }
    let time = match measure() {
        Ok(rate) => format!(
            "; at the measured {}, about {} on {threads} {}",
            rate,
            duration(rate.seconds_on(cost, threads)),
            if threads == 1 { "thread" } else { "threads" }
        ),
        Err(why) => return Err(why),
    };
    if yes {
        Ok(Some(format!(
            "a big render (--yes): {}{time}",
            cost.describe()
        )))
    } else {
        Err(format!(
            "this render is over the limits of 1e10 rays or 4 GB of output: {}{time}. Add \
             --yes to render it anyway, or see `cardray plan` to split it into bands",
            cost.describe()
        ))
    }
}

/// `4.21e11`, `123456`.
pub fn count(n: f64) -> String {
    if n < 1e6 {
        format!("{n:.0}")
    } else {
        format!("{n:.3e}")
    }
}

/// `12.9 GB`, `518 kB`, `17 bytes` (decimal units).
pub fn bytes(n: u64) -> String {
    let f = n as f64;
    if f >= 1e9 {
        format!("{:.1} GB", f / 1e9)
    } else if f >= 1e6 {
        format!("{:.1} MB", f / 1e6)
    } else if f >= 1e3 {
        format!("{:.0} kB", f / 1e3)
    } else {
        format!("{n} bytes")
    }
}

/// `3.2 s`, `14 min`, `5.1 h`, `2.1 days`, `1.9 years`.
pub fn duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.1} s")
    } else if seconds < 2.0 * 3600.0 {
        format!("{:.0} min", seconds / 60.0)
    } else if seconds < 2.0 * 86400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else if seconds < 365.25 * 86400.0 {
        format!("{:.1} days", seconds / 86400.0)
    } else {
        format!("{:.1} years", seconds / (365.25 * 86400.0))
    }
}

/// `16`, `2.5`.
fn trim(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ray_tree_counts_levels_branches_and_shadow_rays() {
        // Camera rays only.
        assert_eq!(ray_tree(1, [true, true], 0.0), 1.0);
        // Nothing shiny: one ray a level no matter the depth, plus a shadow ray each.
        assert_eq!(ray_tree(5, [false, false], 1.0), 2.0);
        // Reflection only: a chain of 5; both: 1 + 2 + 4 + 8 + 16.
        assert_eq!(ray_tree(5, [true, false], 0.0), 5.0);
        assert_eq!(ray_tree(5, [true, true], 2.0), 31.0 * 3.0);
        assert_eq!(ray_tree(0, [true, true], 2.0), 0.0);
    }

    #[test]
    fn camera_rays_per_pixel_of_each_sampling() {
        assert_eq!(camera_rays_per_pixel(Sampling::Centre), 1.0);
        assert_eq!(
            camera_rays_per_pixel(Sampling::Jittered { n: 317 }),
            100_489.0
        );
        assert_eq!(
            camera_rays_per_pixel(Sampling::Adaptive {
                threshold: 0.1,
                max_depth: 2
            }),
            25.0
        );
    }

    #[test]
    fn sample_pixels_spread_over_the_picture() {
        assert_eq!(spread(1), vec![0]);
        assert_eq!(spread(4), vec![0, 1, 2, 3]);
        let s = spread(65535);
        assert_eq!(s.len(), 16);
        assert!(s[0] > 0 && s[15] < 65535 && s.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn figures_read_well() {
        assert_eq!(count(123.0), "123");
        assert_eq!(count(4.214e11), "4.214e11");
        assert_eq!(bytes(12_884_508_691), "12.9 GB");
        assert_eq!(bytes(17), "17 bytes");
        assert_eq!(duration(3.21), "3.2 s");
        assert_eq!(duration(2.0 * 365.25 * 86400.0), "2.0 years");
    }
}
