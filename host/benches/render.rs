//! Criterion benchmarks of whole-picture renders.
//!
//! - `listing_512/f64` and `listing_512/f32`: the lecture listing's scene
//!   (`examples/scenes/minray.h`) at 512x512, depth 3, [`minray::Variant::Listing`], each
//!   number format with its default [`minray::HitStrategy`] (`f64`: `Original`, `f32`: `Robust`).
//! - `card_32/f64`: the same scene with the 1987 card's constants at 32x32.
//! - `listing_512_rows/f64` and `/f32`: `listing_512` row by row through
//!   [`minray::Renderer::render_row`], the path `cardray render` takes: with the core's
//!   feature `simd`, neighbouring pixels' rays (camera, reflected, refracted and shadow rays)
//!   in SIMD packets (the same bytes; the checksums are compared).
//!
//! Every pixel is folded into a checksum that goes through [`black_box`], so the render
//! cannot be optimised away; the only pixel memory is one 512-pixel row buffer.
//!
//! Run with `cargo bench -p cardray-host --bench render` (about 45 s after the build, 2 cores).

use core::convert::Infallible;
use std::hint::black_box;
use std::time::Duration;

use cardray::{FnSink, Real, Rgb8, Vec3, minray};
use criterion::{Criterion, criterion_group, criterion_main};

/// The lecture listing's spheres: `x y z  r g b  radius  kd ks kt kl ir`.
static SPHERES: [minray::Sphere<f64>; 5] = [
    minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
    minray::Sphere::from_minray([-1., 8., -0.5, 1., 0.5, 0.2, 1., 0.7, 0.3, 0., 0.05, 1.2]),
    minray::Sphere::from_minray([1., 8., -0.5, 0.1, 0.8, 0.8, 1., 0.3, 0.7, 0., 0., 1.2]),
    minray::Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
    minray::Sphere::from_minray([-3., -3., 12., 0.8, 1., 1., 5., 0., 0., 0., 0.5, 1.5]),
];

/// The listing's ambient colour.
const AMBIENT: f64 = 0.02;
/// The listing's angle of view in degrees.
const AOV: f64 = 25.0;
/// The listing's picture side.
const SIZE: u32 = 512;
/// The listing's recursion depth.
const DEPTH: u32 = 3;

/// Renders the whole picture and returns a checksum of all its pixels.
fn render_checksum<R: Real>(scene: &minray::Scene<'_, R>, settings: &minray::Settings) -> u64 {
    let mut row = [Rgb8::default(); SIZE as usize];
    let mut checksum = 0u64;
    let mut sink = FnSink(|_y: u32, pixels: &[Rgb8]| {
        for p in pixels {
            let v = u64::from(p.r) | u64::from(p.g) << 8 | u64::from(p.b) << 16;
            checksum = checksum.rotate_left(5) ^ v;
        }
        Ok::<(), Infallible>(())
    });
    minray::render(scene, settings, &mut row, &mut sink).expect("the listing's scene renders");
    checksum
}

/// [`render_checksum`] row by row through [`minray::Renderer::render_row`].
fn rows_checksum<R: Real>(scene: &minray::Scene<'_, R>, settings: &minray::Settings) -> u64 {
    let renderer = minray::Renderer::new(scene, settings).expect("the listing's scene renders");
    let mut row = [Rgb8::default(); SIZE as usize];
    let mut checksum = 0u64;
    for y in 0..renderer.height() {
        renderer
            .render_row(y, &mut row)
            .expect("a row the picture width long");
        for p in &row[..renderer.width() as usize] {
            let v = u64::from(p.r) | u64::from(p.g) << 8 | u64::from(p.b) << 16;
            checksum = checksum.rotate_left(5) ^ v;
        }
    }
    checksum
}

/// `listing_512_rows`: `listing_512` through the row path (packets of rays of neighbouring pixels).
fn listing_512_rows(c: &mut Criterion) {
    let scene64 = minray::Scene::new(&SPHERES, Vec3::new(AMBIENT, AMBIENT, AMBIENT), AOV);
    let settings64 = minray::Settings::square::<f64>(SIZE, DEPTH, minray::Variant::Listing);
    let spheres32: [minray::Sphere<f32>; 5] =
        SPHERES.each_ref().map(minray::Sphere::<f32>::from_f64);
    let ambient32 = f32::from_f64(AMBIENT);
    let scene32 = minray::Scene::new(&spheres32, Vec3::new(ambient32, ambient32, ambient32), AOV);
    let settings32 = minray::Settings::square::<f32>(SIZE, DEPTH, minray::Variant::Listing);
    assert_eq!(
        rows_checksum(&scene64, &settings64),
        render_checksum(&scene64, &settings64)
    );
    assert_eq!(
        rows_checksum(&scene32, &settings32),
        render_checksum(&scene32, &settings32)
    );

    let mut group = c.benchmark_group("listing_512_rows");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(10));
    group.bench_function("f64", |b| {
        b.iter(|| black_box(rows_checksum(black_box(&scene64), &settings64)));
    });
    group.bench_function("f32", |b| {
        b.iter(|| black_box(rows_checksum(black_box(&scene32), &settings32)));
    });
    group.finish();
}

/// `listing_512`: the listing's picture in `f64` and in `f32`.
fn listing_512(c: &mut Criterion) {
    let scene64 = minray::Scene::new(&SPHERES, Vec3::new(AMBIENT, AMBIENT, AMBIENT), AOV);
    let settings64 = minray::Settings::square::<f64>(SIZE, DEPTH, minray::Variant::Listing);
    assert_eq!(settings64.hit_strategy, minray::HitStrategy::Original);

    let spheres32: [minray::Sphere<f32>; 5] =
        SPHERES.each_ref().map(minray::Sphere::<f32>::from_f64);
    let ambient32 = f32::from_f64(AMBIENT);
    let scene32 = minray::Scene::new(&spheres32, Vec3::new(ambient32, ambient32, ambient32), AOV);
    let settings32 = minray::Settings::square::<f32>(SIZE, DEPTH, minray::Variant::Listing);
    assert_eq!(settings32.hit_strategy, minray::HitStrategy::Robust);

    let mut group = c.benchmark_group("listing_512");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(10));
    group.bench_function("f64", |b| {
        b.iter(|| black_box(render_checksum(black_box(&scene64), &settings64)));
    });
    group.bench_function("f32", |b| {
        b.iter(|| black_box(render_checksum(black_box(&scene32), &settings32)));
    });
    group.finish();
}

/// `card_32`: the card's constants on the same scene, a 32x32 thumbnail in `f64`.
fn card_32(c: &mut Criterion) {
    let scene = minray::Scene::new(&SPHERES, Vec3::new(AMBIENT, AMBIENT, AMBIENT), AOV);
    let settings = minray::Settings::square::<f64>(32, DEPTH, minray::Variant::Card);

    let mut group = c.benchmark_group("card_32");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    group.bench_function("f64", |b| {
        b.iter(|| black_box(render_checksum(black_box(&scene), &settings)));
    });
    group.finish();
}

criterion_group!(benches, listing_512, listing_512_rows, card_32);
criterion_main!(benches);
