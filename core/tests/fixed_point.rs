//! Fixed-point (and fast-maths) pictures against `f64`: the error, and the scene scales each
//! format renders. Every bound below was set from a measurement (figures in the comments,
//! measured 2026-12-12 on x86_64; the formats are integer-only, so they are the same on every
//! target); `cargo test --test fixed_point -- --ignored --nocapture` prints the tables again.

mod common;

use cardray::output::Difference;
use cardray::shapes::{Plane, Shape};
use cardray::{FnSink, PixelRenderer, Q16_16, Q32_32, Real, Rgb8, SceneError, Vec3, minray};
use common::{AMBIENT, LISTING};

/// The listing's scene with every coordinate and radius times `s` (the eye stays at the
/// origin, so the picture is the same in exact arithmetic).
fn scaled(s: f64) -> Vec<minray::Sphere<f64>> {
    LISTING
        .iter()
        .map(|sp| minray::Sphere {
            centre: sp.centre * s,
            radius: sp.radius * s,
            ..*sp
        })
        .collect()
}

fn to_format<R: Real>(spheres: &[minray::Sphere<f64>]) -> Vec<minray::Sphere<R>> {
    spheres.iter().map(minray::Sphere::from_f64).collect()
}

/// The picture, or the error `minray::Renderer::new` gives.
fn try_render<R: Real>(
    spheres: &[minray::Sphere<f64>],
    size: u32,
    variant: minray::Variant,
) -> Result<Vec<Rgb8>, SceneError> {
    let converted = to_format::<R>(spheres);
    let scene = minray::Scene::new(&converted, Vec3::from_f64(AMBIENT), 25.0);
    let settings = minray::Settings::square::<R>(size, 3, variant);
    let renderer = minray::Renderer::new(&scene, &settings)?;
    Ok(collect(&renderer))
}

fn render<R: Real>(
    spheres: &[minray::Sphere<f64>],
    size: u32,
    variant: minray::Variant,
) -> Vec<Rgb8> {
    try_render::<R>(spheres, size, variant).unwrap()
}

/// The picture through the pipeline's own row loop (`render_rows`), as a host would.
fn collect<P: PixelRenderer>(renderer: &P) -> Vec<Rgb8> {
    let mut out = Vec::new();
    let mut row = vec![Rgb8::default(); renderer.width() as usize];
    cardray::render_rows(
        renderer,
        &mut row,
        &mut FnSink(|_y: u32, p: &[Rgb8]| {
            out.extend_from_slice(p);
            Ok::<(), ()>(())
        }),
    )
    .unwrap();
    out
}

/// The chart's error measures.
#[derive(Debug, Clone, Copy)]
struct Error {
    /// Peak signal-to-noise ratio over all channels, dB (infinite when equal).
    psnr: f64,
    /// Mean absolute channel difference.
    mean: f64,
    /// Largest channel difference.
    max: u8,
    /// Share of pixels with some channel more than 2 off.
    over2: f64,
}

/// The measures of the difference between two pictures.
fn compare(a: &[Rgb8], b: &[Rgb8]) -> Error {
    let d = Difference::of(a, b).expect("pictures of one size");
    Error {
        psnr: d.psnr_db(),
        mean: d.mean(),
        max: d.max(),
        over2: 1.0 - d.share_of_pixels_within(2),
    }
}

/// `R` against `f64` (the original arithmetic) on the listing's scene at scale `s`.
fn error<R: Real>(s: f64, size: u32, variant: minray::Variant) -> Result<Error, SceneError> {
    let spheres = scaled(s);
    let picture = try_render::<R>(&spheres, size, variant)?;
    Ok(compare(&picture, &render::<f64>(&spheres, size, variant)))
}

#[test]
fn minray_scene_renders_in_q16_16() {
    // 128 x 128, depth 3, against f64 (measured 2026-12-12):
    //   card:    PSNR 52.0 dB, mean 0.018, max 68, 0.085 % of pixels off by > 2
    //   listing: PSNR 23.2 dB, mean 6.5,  max 136, 28 % of pixels off by > 2
    // The listing's figure is its "sky": a ray that misses hits a light behind the eye
    // 10000 units away, and from there the spheres' |U|^2 (about 10^8) overflows Q16.16, so
    // what the glass and the mirror reflect of that sky differs. The primary view is right
    // (the card's constants, which have no such sky, give 52 dB). f32 on the same picture:
    // 85 dB (card), 28 dB (listing).
    let card = error::<Q16_16>(1.0, 128, minray::Variant::Card).unwrap();
    assert!(
        card.psnr > 48.0 && card.mean < 0.05 && card.max <= 90,
        "{card:?}"
    );
    assert!(card.over2 < 0.003, "{card:?}");
    let listing = error::<Q16_16>(1.0, 128, minray::Variant::Listing).unwrap();
    assert!(listing.psnr > 22.0 && listing.mean < 7.5, "{listing:?}");
    assert!(listing.over2 < 0.31, "{listing:?}");
}

#[test]
fn minray_scene_renders_in_q32_32() {
    // 128 x 128, depth 3, against f64 (measured 2026-12-12):
    //   card:    PSNR 95.1 dB, mean 0.00002, max 1, no pixel off by > 2 (1 channel of 1)
    //   listing: PSNR 72.0 dB, mean 0.004, max 2, no pixel off by > 2
    let card = error::<Q32_32>(1.0, 128, minray::Variant::Card).unwrap();
    assert!(
        card.psnr > 80.0 && card.max <= 2 && card.over2 == 0.0,
        "{card:?}"
    );
    let listing = error::<Q32_32>(1.0, 128, minray::Variant::Listing).unwrap();
    assert!(listing.psnr > 60.0 && listing.max <= 30, "{listing:?}");
    assert!(listing.over2 < 0.002, "{listing:?}");
}

/// The scales 2^k the scene check accepts, and the worst error over them; checks that every
/// scale it refuses is refused with [`SceneError::FormatRange`].
fn sweep<R: Real>(ks: core::ops::RangeInclusive<i32>, variant: minray::Variant) -> (i32, i32, f64) {
    let (mut lo, mut hi, mut worst) = (i32::MAX, i32::MIN, f64::INFINITY);
    for k in ks {
        let s = f64::powi(2.0, k);
        let checked = minray::Scene::new(&scaled(s), AMBIENT, 25.0).check_range::<R>();
        match error::<R>(s, 64, variant) {
            Ok(e) => {
                assert_eq!(checked, Ok(()), "k = {k}");
                lo = lo.min(k);
                hi = hi.max(k);
                worst = worst.min(e.psnr);
            }
            Err(e) => {
                assert!(matches!(e, SceneError::FormatRange { .. }), "k = {k}: {e}");
                assert!(checked.is_err(), "k = {k}");
            }
        }
    }
    (lo, hi, worst)
}

#[test]
fn scene_scales_within_the_check_render_and_the_others_are_refused() {
    // The listing's scene times 2^k, 64 x 64, against f64. Beyond the accepted range the
    // pictures were garbage when rendered without the check (measured 2026-12-12, 128 x 128,
    // card): Q16.16 k = 4 18.7 dB, k = -6 25 dB, k = -7 21 dB; Q32.32 k = 12 18.7 dB.
    //
    // Q16.16 accepts k = -5 ..= 3: the largest distance squared (an eye or a surface to a
    // light's centre: 22.3 * 2^3 = 178) must stay below 181^2 = 2^15, and the smallest
    // sphere that starts rays (radius 0.9 * 2^-5 = 0.028) above 1/64. Worst over the range
    // (64 x 64): card 36.7 dB (k = -5), listing 22.7 dB.
    let (lo, hi, worst) = sweep::<Q16_16>(-10..=10, minray::Variant::Card);
    assert_eq!((lo, hi), (-5, 3));
    assert!(worst > 32.0, "{worst}");
    let (_, _, worst) = sweep::<Q16_16>(-5..=3, minray::Variant::Listing);
    assert!(worst > 20.0, "{worst}");
    // Q32.32 accepts k = -12 ..= 11 (distances up to 46340 = 2^15.5, radii from 1/8192).
    // Worst (64 x 64): card 46.1 dB (k = -12), listing 30.5 dB (k = -2, the sky quirk's
    // knife edge: f32 gives 25.5 dB there).
    let (lo, hi, worst) = sweep::<Q32_32>(-14..=14, minray::Variant::Card);
    assert_eq!((lo, hi), (-12, 11));
    assert!(worst > 38.0, "{worst}");
    let (_, _, worst) = sweep::<Q32_32>(-12..=11, minray::Variant::Listing);
    assert!(worst > 27.0, "{worst}");
}

#[test]
fn out_of_range_scenes_get_a_clear_error() {
    let big = scaled(16.0);
    let scene = minray::Scene::new(&big, AMBIENT, 25.0);
    assert_eq!(scene.check_range::<f32>(), Ok(()));
    let error = scene.check_range::<Q16_16>().unwrap_err();
    assert_eq!(
        error.to_string(),
        "sphere 4: distances up to 181 fit Q16.16 (their squares must fit); this scene spans 356.3"
    );
    // The converted scene is refused too (by `validate`, so by `minray::Renderer::new`).
    let converted = to_format::<Q16_16>(&big);
    let settings = minray::Settings::square::<Q16_16>(8, 3, minray::Variant::Card);
    assert!(matches!(
        minray::Renderer::new(&minray::Scene::new(&converted, Vec3::ZERO, 25.0), &settings),
        Err(SceneError::FormatRange {
            sphere: 3,
            too_small: false,
            ..
        })
    ));
    // Coordinates beyond the format saturate; the check says so rather than "not finite".
    let huge = scaled(4096.0);
    let converted = to_format::<Q16_16>(&huge);
    let e = minray::Scene::new(&converted, Vec3::ZERO, 25.0)
        .validate()
        .unwrap_err();
    assert!(
        e.to_string()
            .ends_with("this scene's coordinates exceed the format"),
        "{e}"
    );
    let small = scaled(1.0 / 64.0);
    let e = minray::Scene::new(&small, AMBIENT, 25.0)
        .check_range::<Q16_16>()
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "sphere 1: radius 0.0140625 is below 0.015625, the least Q16.16 renders without self-intersection"
    );
    // A narrow angle on a wide picture: the focal length in pixels does not fit Q16.16.
    let spheres = to_format::<Q16_16>(&LISTING);
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(AMBIENT), 0.5);
    let wide = minray::Settings::square::<Q16_16>(4096, 3, minray::Variant::Card);
    assert!(matches!(
        minray::Renderer::new(&scene, &wide),
        Err(SceneError::Camera(_))
    ));
}

/// The lecture renderer's simplest scene in format `R` (`common::ball_on_floor`, the ball
/// diffuse 0.7) on the plane `z = 0`.
fn world_picture<R: Real>(size: u32) -> Vec<Rgb8> {
    let floor = Shape::Plane(Plane::new(
        Vec3::<R>::ZERO,
        Vec3::from_f64(Vec3::new(0.0, 0.0, 1.0)),
    ));
    common::ball_on_floor(floor, 0.7, size)
}

#[test]
fn lecture_scene_renders_in_fixed_point() {
    // 96 x 96, depth 3, against f64 (measured 2026-12-12):
    //   Q16.16: PSNR 53.0 dB, mean 0.15, max 5, 0.78 % of pixels off by > 2
    //   Q32.32: PSNR 58.6 dB, mean 0.09, max 1
    let reference = world_picture::<f64>(96);
    let q16 = compare(&world_picture::<Q16_16>(96), &reference);
    assert!(q16.psnr > 50.0 && q16.mean < 0.2 && q16.max <= 8, "{q16:?}");
    assert!(q16.over2 < 0.012, "{q16:?}");
    let q32 = compare(&world_picture::<Q32_32>(96), &reference);
    assert!(q32.psnr > 55.0 && q32.max <= 1, "{q32:?}");
}

#[cfg(feature = "fast-math")]
#[test]
fn fast_maths_renders_the_minray_scene() {
    use cardray::Fast;
    // 128 x 128, depth 3, against the exact maths in the same format (measured 2026-12-12):
    //
    // | format | Newton steps | card | listing |
    // |---|---|---|---|
    // | f32 | 0 (micromath as is) | 18.9 dB, 61 % of pixels off by > 2 | 13.7 dB |
    // | f32 | 1 | 20.0 dB | 11.1 dB |
    // | f32 | 2 | 89.0 dB, max 1 | 29.4 dB, 3.1 % off |
    // | f32 | 3 (default) | identical | 50.9 dB, 0.3 % off |
    // | Q16.16 | 2 | 83.3 dB, max 1 | 43.1 dB |
    // | Q16.16 | 3 (default) | 84.6 dB, max 1 | 47.5 dB, 0.2 % off |
    // | Q32.32 | 2 | 22.5 dB | 22.6 dB |
    // | Q32.32 | 3 (default) | identical | 51.7 dB |
    // | f64 | 2 | 20.1 dB | 17.4 dB |
    // | f64 | 3 (default) | identical | 85.0 dB |
    //
    // The renderer needs unit vectors good to better than its surface offset: a hit point
    // off the surface by more than that starts its secondary rays inside the sphere. The
    // raw approximations (3.4 % for 1/sqrt) darken every lit surface.
    let spheres = scaled(1.0);
    for variant in [minray::Variant::Card, minray::Variant::Listing] {
        let exact = render::<f32>(&spheres, 128, variant);
        let fast = compare(&render::<Fast<f32>>(&spheres, 128, variant), &exact);
        let raw = compare(&render::<Fast<f32, 0>>(&spheres, 128, variant), &exact);
        assert!(
            fast.psnr > 45.0 && fast.over2 < 0.006,
            "{variant:?}: {fast:?}"
        );
        assert!(raw.psnr < 22.0 && raw.over2 > 0.5, "{variant:?}: {raw:?}");
        let exact = render::<Q16_16>(&spheres, 128, variant);
        let fast = compare(&render::<Fast<Q16_16>>(&spheres, 128, variant), &exact);
        assert!(
            fast.psnr > 44.0 && fast.over2 < 0.004,
            "{variant:?}: {fast:?}"
        );
    }
}

#[test]
#[ignore]
fn print_tables() {
    for variant in [minray::Variant::Card, minray::Variant::Listing] {
        for k in -14..=14 {
            let s = f64::powi(2.0, k);
            let show = |e: Result<Error, SceneError>| match e {
                Ok(e) => format!(
                    "{:6.1} dB {:6.3} {:3} {:5.3}",
                    e.psnr, e.mean, e.max, e.over2
                ),
                Err(_) => "     refused            ".to_string(),
            };
            println!(
                "{variant:?} k={k:3}  f32 {}  q16 {}  q32 {}",
                show(error::<f32>(s, 64, variant)),
                show(error::<Q16_16>(s, 64, variant)),
                show(error::<Q32_32>(s, 64, variant)),
            );
        }
    }
    let reference = world_picture::<f64>(96);
    let q16 = compare(&world_picture::<Q16_16>(96), &reference);
    let q32 = compare(&world_picture::<Q32_32>(96), &reference);
    println!("world q16 {q16:?}\nworld q32 {q32:?}");
    for variant in [minray::Variant::Card, minray::Variant::Listing] {
        println!("{variant:?} q16 {:?}", error::<Q16_16>(1.0, 128, variant));
        println!("{variant:?} q32 {:?}", error::<Q32_32>(1.0, 128, variant));
        println!("{variant:?} f32 {:?}", error::<f32>(1.0, 128, variant));
    }
    #[cfg(feature = "fast-math")]
    {
        use cardray::Fast;
        fn against<F: Real, E: Real>(variant: minray::Variant) -> String {
            let spheres = scaled(1.0);
            let e = compare(
                &render::<F>(&spheres, 128, variant),
                &render::<E>(&spheres, 128, variant),
            );
            format!(
                "{:6.1} dB mean {:6.3} max {:3} over2 {:5.3}",
                e.psnr, e.mean, e.max, e.over2
            )
        }
        type Row = fn(minray::Variant) -> String;
        let rows: [(&str, Row); 10] = [
            ("f32/0", against::<Fast<f32, 0>, f32>),
            ("f32/1", against::<Fast<f32, 1>, f32>),
            ("f32/2", against::<Fast<f32, 2>, f32>),
            ("f32/3", against::<Fast<f32, 3>, f32>),
            ("q16/2", against::<Fast<Q16_16, 2>, Q16_16>),
            ("q16/3", against::<Fast<Q16_16, 3>, Q16_16>),
            ("q32/2", against::<Fast<Q32_32, 2>, Q32_32>),
            ("q32/3", against::<Fast<Q32_32, 3>, Q32_32>),
            ("f64/2", against::<Fast<f64, 2>, f64>),
            ("f64/3", against::<Fast<f64, 3>, f64>),
        ];
        for variant in [minray::Variant::Card, minray::Variant::Listing] {
            for (label, row) in rows {
                println!("{variant:?} fast {label} {}", row(variant));
            }
        }
    }
}

/// Host nanoseconds per pixel (fastest of 9 renders of the card's 128 x 128 picture); run with
/// `--release`.
fn nanos_per_pixel<R: Real>() -> f64 {
    let spheres = to_format::<R>(&scaled(1.0));
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(AMBIENT), 25.0);
    let settings = minray::Settings::square::<R>(128, 3, minray::Variant::Card);
    let renderer = minray::Renderer::new(&scene, &settings).unwrap();
    let mut times: Vec<f64> = (0..9)
        .map(|_| {
            let start = std::time::Instant::now();
            std::hint::black_box(collect(&renderer));
            start.elapsed().as_nanos() as f64 / (128.0 * 128.0)
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[0]
}

#[test]
#[ignore]
fn print_costs() {
    println!("f64    {:8.0} ns/pixel", nanos_per_pixel::<f64>());
    println!("f32    {:8.0} ns/pixel", nanos_per_pixel::<f32>());
    println!("Q16.16 {:8.0} ns/pixel", nanos_per_pixel::<Q16_16>());
    println!("Q32.32 {:8.0} ns/pixel", nanos_per_pixel::<Q32_32>());
    #[cfg(feature = "fast-math")]
    {
        use cardray::Fast;
        println!(
            "fast f32    {:8.0} ns/pixel",
            nanos_per_pixel::<Fast<f32>>()
        );
        println!(
            "fast f64    {:8.0} ns/pixel",
            nanos_per_pixel::<Fast<f64>>()
        );
        println!(
            "fast Q16.16 {:8.0} ns/pixel",
            nanos_per_pixel::<Fast<Q16_16>>()
        );
        println!(
            "fast Q32.32 {:8.0} ns/pixel",
            nanos_per_pixel::<Fast<Q32_32>>()
        );
    }
}

/// One 64 x 64 render of the card's picture in the format named by `CARDRAY_COST_FORMAT`
/// (for counting instructions under valgrind: `docs/number-formats.md`).
#[test]
#[ignore]
fn render_once_for_instruction_counts() {
    fn once<R: Real>() {
        std::hint::black_box(render::<R>(&scaled(1.0), 64, minray::Variant::Card));
    }
    match std::env::var("CARDRAY_COST_FORMAT").as_deref() {
        Ok("f64") => once::<f64>(),
        Ok("f32") => once::<f32>(),
        Ok("q16") => once::<Q16_16>(),
        Ok("q32") => once::<Q32_32>(),
        #[cfg(feature = "fast-math")]
        Ok("fast-f32") => once::<cardray::Fast<f32>>(),
        #[cfg(feature = "fast-math")]
        Ok("fast-q16") => once::<cardray::Fast<Q16_16>>(),
        #[cfg(feature = "fast-math")]
        Ok("fast-q32") => once::<cardray::Fast<Q32_32>>(),
        _ => {}
    }
}
