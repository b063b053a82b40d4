//! How rows reach the threads (`host/src/parallel.rs`), measured: the ring of rows the
//! host uses, the bands of rows with a barrier it used before, and square tiles; with the
//! heap allocations each makes, counted by a counting allocator.
//!
//! Every strategy renders the same picture (checked) into a sink that keeps nothing:
//! minray's listing at 512 x 512 and the Cornell box at 256 x 256 with its 4 x 4 jittered
//! rays, on 2 threads, each timed `RUNS` times, interleaved; the table gives the best run.
//!
//! Run with `cargo bench -p cardray-host --bench distribution` (about a minute, 2 cores).

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use cardray::{PixelRenderer, Rgb8, minray};
use cardray_host::formats::{Format, Maths};
use cardray_host::parallel::{self, Threads};
use cardray_host::render::{Job, MinraySettings};
use cardray_host::scene_file::{self, AnyScene};
use rayon::prelude::*;

/// Counts every allocation, so that "no per-pixel allocation" is a measurement.
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// The one `unsafe` outside the core: a global allocator is an unsafe trait. It counts the
// allocations of every thread (the crates that count, such as allocation-counter, count
// the calling thread's alone, and the render's allocations are its workers').
// SAFETY: forwards to the system allocator unchanged; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const RUNS: usize = 5;
const THREADS: usize = 2;
const TILE: u32 = 16;

/// A checksum of the picture, so no strategy can skip work.
fn fold(sum: &mut u64, y: u32, row: &[Rgb8]) {
    for (x, p) in row.iter().enumerate() {
        *sum = sum.wrapping_mul(31).wrapping_add(
            u64::from(p.r) ^ (u64::from(p.g) << 8) ^ (u64::from(p.b) << 16) ^ ((x as u64) << 24),
        ) ^ u64::from(y);
    }
}

/// The host's way: `parallel::render`.
fn ring(source: &(dyn PixelRenderer + Sync)) -> u64 {
    let mut sum = 0;
    parallel::render(
        source,
        Threads::Count(THREADS),
        &mut cardray::FnSink(|y: u32, row: &[Rgb8]| {
            fold(&mut sum, y, row);
            Ok::<(), ()>(())
        }),
    )
    .unwrap();
    sum
}

/// The host's way before: bands of `4 * threads` (at least 16) rows, each row on whichever
/// thread is free, the band's rows written when the whole band is done.
fn bands(pool: &rayon::ThreadPool, source: &(dyn PixelRenderer + Sync)) -> u64 {
    let (width, height) = (source.width(), source.height());
    let band = (THREADS as u32 * 4).max(16);
    let mut sum = 0;
    let mut start = 0;
    while start < height {
        let end = (start + band).min(height);
        let rows: Vec<Vec<Rgb8>> = pool.install(|| {
            (start..end)
                .into_par_iter()
                .map(|y| {
                    let mut row = vec![Rgb8::default(); width as usize];
                    source.render_row(y, &mut row);
                    row
                })
                .collect()
        });
        for (y, row) in (start..end).zip(&rows) {
            fold(&mut sum, y, row);
        }
        start = end;
    }
    sum
}

/// Square tiles of `TILE` pixels, on whichever thread is free, a band of tile rows at a time
/// (the pixels' own order within a tile, row by row).
fn tiles(pool: &rayon::ThreadPool, source: &(dyn PixelRenderer + Sync)) -> u64 {
    let (width, height) = (source.width(), source.height());
    let across = width.div_ceil(TILE);
    let mut band = vec![Rgb8::default(); (width * TILE) as usize];
    let mut sum = 0;
    for top in (0..height).step_by(TILE as usize) {
        let rows = TILE.min(height - top);
        let done: Vec<(u32, Vec<Rgb8>)> = pool.install(|| {
            (0..across)
                .into_par_iter()
                .map(|t| {
                    let left = t * TILE;
                    let cols = TILE.min(width - left);
                    let mut tile = Vec::with_capacity((cols * rows) as usize);
                    for y in top..top + rows {
                        for x in left..left + cols {
                            tile.push(source.pixel_and_samples(x, y).0);
                        }
                    }
                    (t, tile)
                })
                .collect()
        });
        for (t, tile) in done {
            let left = t * TILE;
            let cols = TILE.min(width - left);
            for (r, chunk) in tile.chunks_exact(cols as usize).enumerate() {
                let at = r * width as usize + left as usize;
                band[at..at + cols as usize].copy_from_slice(chunk);
            }
        }
        for r in 0..rows {
            let at = (r * width) as usize;
            fold(&mut sum, top + r, &band[at..at + width as usize]);
        }
    }
    sum
}

fn measure(name: &str, source: &(dyn PixelRenderer + Sync)) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(THREADS)
        .build()
        .unwrap();
    let pixels = u64::from(source.width()) * u64::from(source.height());
    let strategies: [(&str, &dyn Fn() -> u64); 3] = [
        ("ring of rows (host)", &|| ring(source)),
        ("bands of rows, barrier", &|| bands(&pool, source)),
        ("16 x 16 tiles", &|| tiles(&pool, source)),
    ];
    let mut best = [f64::INFINITY; 3];
    let mut allocations = [0u64; 3];
    let mut sums = [0u64; 3];
    for _ in 0..RUNS {
        for (i, (_, run)) in strategies.iter().enumerate() {
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            let started = Instant::now();
            sums[i] = black_box(run());
            best[i] = best[i].min(started.elapsed().as_secs_f64());
            allocations[i] = ALLOCATIONS.load(Ordering::Relaxed) - before;
        }
    }
    assert!(
        sums.iter().all(|&s| s == sums[0]),
        "{name}: the strategies disagree"
    );
    println!("{name} ({pixels} pixels, {THREADS} threads, best of {RUNS}):");
    for (i, (strategy, _)) in strategies.iter().enumerate() {
        println!(
            "  {strategy:<24} {:>8.3} s  {:>5.2}x the ring  {:>7} allocations ({:.4} a pixel)",
            best[i],
            best[i] / best[0],
            allocations[i],
            allocations[i] as f64 / pixels as f64
        );
    }
}

fn main() {
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes");
    let AnyScene::Minray(listing) = scene_file::load_any(&scenes.join("minray.h")).unwrap() else {
        panic!("minray.h is a minray scene");
    };
    let job = Job::Minray {
        file: &listing,
        settings: MinraySettings {
            width: 512,
            height: 512,
            depth: listing.depth,
            variant: listing.variant.unwrap_or(minray::Variant::Listing),
            hit_strategy: None,
        },
    };
    job.with_renderer(Format::F64, Maths::Exact, |r, _| {
        measure("minray listing 512 x 512, f64", r);
    })
    .unwrap();
    let AnyScene::World(cornell) = scene_file::load_any(&scenes.join("cornell.toml")).unwrap()
    else {
        panic!("cornell.toml is a lecture scene");
    };
    let mut settings = cornell.settings;
    (settings.width, settings.height) = (256, 256);
    let job = Job::World {
        file: &cornell,
        settings,
        accel: cornell.accel,
    };
    job.with_renderer(Format::F64, Maths::Exact, |r, _| {
        measure("Cornell box 256 x 256, jittered 4 x 4, f64", r);
    })
    .unwrap();
}
