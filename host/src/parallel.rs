//! Rendering on every core: rows in parallel, delivered in order.
//!
//! The core's renderers compute each pixel from the scene, the settings and the pixel's
//! coordinates alone (the lecture renderer's random numbers are seeded per pixel), so the
//! order pixels are computed in cannot change them. Worker threads take the next row to do
//! from a shared counter and render it into one of a ring of row buffers; the calling
//! thread hands the rows to the sink top to bottom as they complete. The picture is the same
//! bytes for any number of threads, a thread never waits for a slow row of another unless
//! it is a whole ring ahead, and memory is the ring (a few rows a thread), allocated once.
//!
//! Whole rows rather than tiles: a row is what renderers trace together
//! ([`PixelRenderer::render_row`]) and what the sink takes. The measurements so far
//! (`benches/distribution.rs`, `docs/scale.md`) were taken under heavy load and disagree.

use std::fmt;
use std::ops::Range;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Condvar, Mutex, PoisonError};

use cardray::{PixelRenderer, RenderError, RenderStats, Rgb8, ScanlineSink};

use crate::progress::Progress;

/// How many threads to render with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Threads {
    /// One per core.
    #[default]
    AllCores,
    /// This many (at least 1).
    Count(usize),
}

impl Threads {
    /// The number of threads.
    pub fn count(self) -> usize {
        match self {
            Self::AllCores => std::thread::available_parallelism().map_or(1, |n| n.get()),
            Self::Count(n) => n.max(1),
        }
    }
}

impl fmt::Display for Threads {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.count() {
            1 => f.write_str("1 thread"),
            n => write!(f, "{n} threads"),
        }
    }
}

/// Row buffers in the ring, per thread.
const RING_ROWS_PER_THREAD: usize = 4;

/// Renders `source` into `sink`, rows top to bottom, computing them on `threads` threads.
///
/// A sink error stops the render at that row, as [`cardray::render_rows`] does (rows
/// computed ahead of it are discarded).
pub fn render<P, S>(
    source: &P,
    threads: Threads,
    sink: &mut S,
) -> Result<RenderStats, RenderError<S::Error>>
where
    P: PixelRenderer + Sync + ?Sized,
    S: ScanlineSink + ?Sized,
{
    render_rows(source, 0..source.height(), threads, sink)
}

/// Renders rows `rows` of `source`'s picture (a band: the row numbers are the whole
/// picture's, so the pixels are the whole render's) into `sink`, top to bottom.
pub fn render_rows<P, S>(
    source: &P,
    rows: Range<u32>,
    threads: Threads,
    sink: &mut S,
) -> Result<RenderStats, RenderError<S::Error>>
where
    P: PixelRenderer + Sync + ?Sized,
    S: ScanlineSink + ?Sized,
{
    let rows = rows.start.min(source.height())..rows.end.min(source.height());
    let width = source.width();
    let count = rows.end.saturating_sub(rows.start);
    let mut progress = Progress::new(count);
    let mut stats = RenderStats::default();
    let workers = threads.count().min(count as usize).max(1);
    if workers == 1 {
        let mut row = vec![Rgb8::default(); width as usize];
        for y in rows {
            let samples = source.render_row(y, &mut row);
            deliver(sink, y, &row, samples, &mut stats, &mut progress)?;
        }
        return Ok(stats);
    }
    let ring = Ring::new(workers * RING_ROWS_PER_THREAD, width as usize);
    let next = AtomicU32::new(rows.start);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| ring.work(source, &next, rows.clone()));
        }
        let result = deliver_in_order(&ring, rows.clone(), sink, &mut stats, &mut progress);
        ring.stop();
        result.map(|()| stats)
    })
}

/// The delivering thread: rows to the sink in order, as the workers complete them.
fn deliver_in_order<S: ScanlineSink + ?Sized>(
    ring: &Ring,
    rows: Range<u32>,
    sink: &mut S,
    stats: &mut RenderStats,
    progress: &mut Progress,
) -> Result<(), RenderError<S::Error>> {
    for y in rows.clone() {
        // None: a worker panicked; the scope passes its panic on.
        let Some(slot) = ring.wait_for(y - rows.start) else {
            break;
        };
        let guard = ring.slots[slot]
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        let (row, samples) = &*guard;
        deliver(sink, y, row, *samples, stats, progress)?;
        drop(guard);
        ring.delivered();
    }
    Ok(())
}

/// Hands row `y` to the sink and counts it.
fn deliver<S: ScanlineSink + ?Sized>(
    sink: &mut S,
    y: u32,
    row: &[Rgb8],
    samples: u64,
    stats: &mut RenderStats,
    progress: &mut Progress,
) -> Result<(), RenderError<S::Error>> {
    stats.pixels += row.len() as u64;
    stats.samples += samples;
    progress.row(samples);
    sink.write_scanline(y, row)
        .map_err(|error| RenderError::Sink { row: y, error })
}

/// Row buffers shared by the workers and the delivering thread: row `i` of the render
/// (counted from the first) lives in slot `i % len` and may be computed once row
/// `i - len` has been delivered.
struct Ring {
    slots: Vec<Mutex<(Vec<Rgb8>, u64)>>,
    state: Mutex<RingState>,
    changed: Condvar,
}

struct RingState {
    /// Rows handed to the sink.
    delivered: u32,
    /// Whether each slot holds a computed row not yet delivered.
    ready: Vec<bool>,
    /// The render is over (done, or the sink failed): workers leave.
    stop: bool,
}

impl Ring {
    fn new(len: usize, width: usize) -> Self {
        Self {
            slots: (0..len)
                .map(|_| Mutex::new((vec![Rgb8::default(); width], 0)))
                .collect(),
            state: Mutex::new(RingState {
                delivered: 0,
                ready: vec![false; len],
                stop: false,
            }),
            changed: Condvar::new(),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, RingState> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// A worker: takes rows until none are left or the render stops.
    fn work<P: PixelRenderer + ?Sized>(&self, source: &P, next: &AtomicU32, rows: Range<u32>) {
        /// Stops the render if the renderer panics, so the delivering thread stops waiting.
        struct StopOnPanic<'r>(&'r Ring);
        impl Drop for StopOnPanic<'_> {
            fn drop(&mut self) {
                if std::thread::panicking() {
                    self.0.stop();
                }
            }
        }
        let _stop = StopOnPanic(self);
        let len = self.slots.len() as u32;
        loop {
            let y = next.fetch_add(1, Ordering::Relaxed);
            if y >= rows.end {
                return;
            }
            let i = y - rows.start;
            {
                let mut state = self.lock();
                while !state.stop && i >= state.delivered + len {
                    state = self
                        .changed
                        .wait(state)
                        .unwrap_or_else(PoisonError::into_inner);
                }
                if state.stop {
                    return;
                }
            }
            let slot = (i % len) as usize;
            {
                let mut guard = self.slots[slot]
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner);
                let (row, samples) = &mut *guard;
                *samples = source.render_row(y, row);
            }
            self.lock().ready[slot] = true;
            self.changed.notify_all();
        }
    }

    /// Waits until row `i` is computed: its slot, or `None` if the render stopped.
    fn wait_for(&self, i: u32) -> Option<usize> {
        let slot = i as usize % self.slots.len();
        let mut state = self.lock();
        while !state.ready[slot] {
            if state.stop {
                return None;
            }
            state = self
                .changed
                .wait(state)
                .unwrap_or_else(PoisonError::into_inner);
        }
        Some(slot)
    }

    /// The oldest row is delivered: its slot is free.
    fn delivered(&self) {
        let mut state = self.lock();
        let slot = state.delivered as usize % self.slots.len();
        state.ready[slot] = false;
        state.delivered += 1;
        drop(state);
        self.changed.notify_all();
    }

    /// Ends the render: waiting workers leave.
    fn stop(&self) {
        self.lock().stop = true;
        self.changed.notify_all();
    }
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
    fn a_band_is_the_whole_render_s_rows() {
        for threads in [Threads::Count(1), Threads::Count(2), Threads::Count(7)] {
            let mut seen = Vec::new();
            let stats = render_rows(
                &Coordinates,
                13..29,
                threads,
                &mut cardray::FnSink(|y: u32, row: &[Rgb8]| {
                    assert!(row.iter().all(|p| p.g == y as u8));
                    seen.push(y);
                    Ok::<(), ()>(())
                }),
            )
            .unwrap();
            assert_eq!(seen, (13..29).collect::<Vec<_>>());
            assert_eq!(stats.pixels, 16 * 7);
        }
    }

    /// A renderer whose row 30 panics.
    struct Panics;

    impl PixelRenderer for Panics {
        fn width(&self) -> u32 {
            2
        }
        fn height(&self) -> u32 {
            60
        }
        fn pixel_and_samples(&self, _: u32, y: u32) -> (Rgb8, u32) {
            assert_ne!(y, 30, "row 30");
            (Rgb8::default(), 1)
        }
    }

    #[test]
    fn a_panicking_renderer_panics_the_render_instead_of_hanging() {
        let result = std::panic::catch_unwind(|| {
            render(
                &Panics,
                Threads::Count(3),
                &mut cardray::FnSink(|_: u32, _: &[Rgb8]| Ok::<(), ()>(())),
            )
        });
        assert!(result.is_err());
    }

    #[test]
    fn thread_counts_display() {
        assert_eq!(Threads::Count(1).to_string(), "1 thread");
        assert_eq!(Threads::Count(4).to_string(), "4 threads");
        assert!(Threads::AllCores.to_string().contains("thread"));
    }
}
