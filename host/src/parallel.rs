//! Rendering on every core: rows in parallel, delivered in order.
//!
//! The core's renderers compute each pixel from the scene, the settings and the pixel's
//! coordinates alone (the lecture renderer's random numbers are seeded per pixel), so the
//! order pixels are computed in cannot change them. This module renders bands of rows with
//! [rayon], each row on whichever thread is free, then hands the band's rows to the sink top
//! to bottom: the picture is the same bytes for any number of threads, and memory is one
//! band of rows, not the whole picture.

use std::fmt;

use cardray::{PixelRenderer, RenderError, RenderStats, Rgb8, ScanlineSink};
use rayon::prelude::*;

/// How many threads to render with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Threads {
    /// One per core (rayon's default).
    #[default]
    AllCores,
    /// This many (at least 1).
    Count(usize),
}

impl Threads {
    /// The thread count rayon is asked for (0 means rayon's default, all cores).
    fn rayon_count(self) -> usize {
        match self {
            Self::AllCores => 0,
            Self::Count(n) => n.max(1),
        }
    }
}

impl fmt::Display for Threads {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::AllCores => {
                let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                Self::Count(cores).fmt(f)
            }
            Self::Count(1) => f.write_str("1 thread"),
            Self::Count(n) => write!(f, "{n} threads"),
        }
    }
}

/// Renders `source` into `sink`, rows top to bottom, computing them on `threads` threads.
///
/// A sink error stops the render at that row, as [`cardray::render_rows`] does (rows of the
/// band being computed are discarded).
pub fn render<P, S>(
    source: &P,
    threads: Threads,
    sink: &mut S,
) -> Result<RenderStats, RenderError<S::Error>>
where
    P: PixelRenderer + Sync + ?Sized,
    S: ScanlineSink + ?Sized,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.rayon_count())
        .build()
        .expect("a thread pool (threads could not be started)");
    let (width, height) = (source.width(), source.height());
    // Enough rows per band to keep every thread busy while rows differ in cost, few enough
    // that a band of a wide picture stays small.
    let band = u32::try_from(pool.current_num_threads() * 4)
        .unwrap_or(u32::MAX)
        .max(16);
    let mut stats = RenderStats::default();
    let mut start = 0;
    while start < height {
        let end = start.saturating_add(band).min(height);
        let rows: Vec<(Vec<Rgb8>, u64)> = pool.install(|| {
            (start..end)
                .into_par_iter()
                .map(|y| render_row(source, width, y))
                .collect()
        });
        for (y, (row, samples)) in (start..end).zip(rows) {
            stats.pixels += u64::from(width);
            stats.samples += samples;
            sink.write_scanline(y, &row)
                .map_err(|error| RenderError::Sink { row: y, error })?;
        }
        start = end;
    }
    Ok(stats)
}

/// Renders the whole picture into memory: `width * height` pixels, row by row.
///
/// ```
/// use cardray::{Vec3, minray};
/// use cardray_host::parallel::{Threads, render_pixels};
///
/// static SPHERES: [minray::Sphere<f64>; 1] =
///     [minray::Sphere::from_minray([0., 6., 0., 1., 1., 1., 1., 1., 0., 0., 0., 1.])];
/// static SCENE: minray::Scene<'static, f64> =
///     minray::Scene::new(&SPHERES, Vec3::new(0.1, 0.1, 0.1), 25.0);
/// let settings = minray::Settings::square::<f64>(9, 2, minray::Variant::Card);
/// let renderer = minray::Renderer::new(&SCENE, &settings)?;
/// let (one, _) = render_pixels(&renderer, Threads::Count(1));
/// let (three, stats) = render_pixels(&renderer, Threads::Count(3));
/// assert_eq!(one, three);
/// assert_eq!(stats.samples, 81);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn render_pixels<P: PixelRenderer + Sync + ?Sized>(
    source: &P,
    threads: Threads,
) -> (Vec<Rgb8>, RenderStats) {
    let mut pixels = Vec::with_capacity(source.width() as usize * source.height() as usize);
    let mut sink = cardray::FnSink(|_y: u32, row: &[Rgb8]| {
        pixels.extend_from_slice(row);
        Ok::<(), std::convert::Infallible>(())
    });
    let stats = match render(source, threads, &mut sink) {
        Ok(stats) => stats,
        Err(RenderError::Scene(e)) => unreachable!("render makes its own row buffers: {e}"),
        Err(RenderError::Sink { error, .. }) => match error {},
    };
    (pixels, stats)
}

/// Row `y` and the camera rays it took.
fn render_row<P: PixelRenderer + ?Sized>(source: &P, width: u32, y: u32) -> (Vec<Rgb8>, u64) {
    let mut row = vec![Rgb8::default(); width as usize];
    let samples = source.render_row(y, &mut row);
    (row, samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A picture whose pixels encode their coordinates, costing `x` samples each.
    struct Coordinates;

    impl PixelRenderer for Coordinates {
        fn width(&self) -> u32 {
            7
        }
        fn height(&self) -> u32 {
            50
        }
        fn pixel_and_samples(&self, x: u32, y: u32) -> (Rgb8, u32) {
            (Rgb8::new(x as u8, y as u8, 0), x)
        }
    }

    #[test]
    fn rows_arrive_in_order_for_any_thread_count() {
        for threads in [Threads::Count(1), Threads::Count(3), Threads::AllCores] {
            let mut seen = Vec::new();
            let stats = render(
                &Coordinates,
                threads,
                &mut cardray::FnSink(|y: u32, row: &[Rgb8]| {
                    assert_eq!(row.len(), 7);
                    assert!(
                        row.iter()
                            .enumerate()
                            .all(|(x, p)| p.r == x as u8 && p.g == y as u8)
                    );
                    seen.push(y);
                    Ok::<(), ()>(())
                }),
            )
            .unwrap();
            assert_eq!(seen, (0..50).collect::<Vec<_>>());
            assert_eq!(stats.pixels, 350);
            assert_eq!(stats.samples, 50 * (0..7).sum::<u64>());
        }
    }

    #[test]
    fn a_sink_error_stops_at_its_row() {
        let mut rows = 0;
        let err = render(
            &Coordinates,
            Threads::Count(2),
            &mut cardray::FnSink(|y: u32, _: &[Rgb8]| {
                rows += 1;
                if y == 20 { Err("full") } else { Ok(()) }
            }),
        )
        .unwrap_err();
        assert_eq!(
            err,
            RenderError::Sink {
                row: 20,
                error: "full"
            }
        );
        assert_eq!(rows, 21);
    }

    #[test]
    fn thread_counts_display() {
        assert_eq!(Threads::Count(1).to_string(), "1 thread");
        assert_eq!(Threads::Count(4).to_string(), "4 threads");
        assert!(Threads::AllCores.to_string().contains("thread"));
    }
}
