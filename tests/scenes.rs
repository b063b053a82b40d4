//! Golden images of the example scenes (`examples/scenes/*.toml` with `model = "phong"`).
//!
//! Each scene is rendered small (64 pixels wide, its own aspect ratio) with few camera rays
//! (2 x 2 for regular and jittered sampling, at most 2 splits for adaptive), in `f64`, and
//! compared with `tests/golden/<name>.png`.
//!
//! - **Tolerance: zero**, byte for byte. Every number the renderer computes is an IEEE-754
//!   operation in a fixed order (Rust does not contract `a * b + c` into a fused
//!   multiply-add), the only transcendental functions (`sqrt`, `sin`, `cos`, `tan`, in the
//!   core and in glam's rotations) come from the `libm` crate, which is software and gives
//!   the same bits on every target, and the random numbers are PCG32 streams seeded per
//!   pixel. So the same source gives the same bytes on any machine, and any difference is
//!   a change in what the renderer computes: look at it, then bless it if it is meant.
//! - **Regenerating**: `CARDRAY_BLESS=1 cargo test --test scenes` rewrites the goldens
//!   (see `tests/golden/README.md`). A failing test writes what it rendered to
//!   `<target>/tmp/scenes/<name>.png` for comparison.
//! - **Order and threads**: the picture is the same bytes for 1, 2 and 3 threads and for
//!   pixels computed bottom row first, right to left.
//! - **f32 against f64**: close, not equal. f32 carries about 7 digits where f64 carries 16,
//!   so channels differ by a level or two, and a pixel whose ray grazes a silhouette, a
//!   shadow edge or a refraction can flip. The bounds, with the worst measured over these
//!   scenes in brackets: the mean channel difference is at most 0.05 levels (0.002, cornell),
//!   and at least 99.5 % of the channels are within 2 levels (99.98 %, polygons, whose
//!   largest difference is 3 levels; every other scene is within 1).

use std::path::{Path, PathBuf};

use cardray::accel::AccelKind;
use cardray::output::Difference;
use cardray::{PixelRenderer, Real, Rgb8, whitted};
use cardray_host::accel::Choice;
use cardray_host::parallel::{Threads, render_pixels};
use cardray_host::scene_file::{self, AnyScene, WorldFile};

/// The example scenes with golden images.
const SCENES: [&str; 8] = [
    "cornell",
    "primitives",
    "transforms",
    "polygons",
    "dof",
    "soft-shadows",
    "whitted",
    "bunny",
];

/// Golden pictures are this wide; the height keeps the scene's aspect ratio.
const WIDTH: u32 = 64;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn load(name: &str) -> WorldFile {
    let path = repo().join(format!("examples/scenes/{name}.toml"));
    match scene_file::load_any(&path) {
        Ok(AnyScene::World(w)) => w,
        Ok(AnyScene::Minray(_)) => panic!("{name}.toml is not a lecture scene"),
        Err(e) => panic!("{e}"),
    }
}

/// The scene's settings, made small and cheap.
fn small(file: &WorldFile) -> whitted::Settings {
    let mut s = file.settings;
    let height =
        (u64::from(WIDTH) * u64::from(s.height) + u64::from(s.width) / 2) / u64::from(s.width);
    s.height = u32::try_from(height).unwrap().max(1);
    s.width = WIDTH;
    s.sampling = match s.sampling {
        whitted::Sampling::Regular { n } => whitted::Sampling::Regular { n: n.min(2) },
        whitted::Sampling::Jittered { n } => whitted::Sampling::Jittered { n: n.min(2) },
        whitted::Sampling::Adaptive {
            threshold,
            max_depth,
        } => whitted::Sampling::Adaptive {
            threshold,
            max_depth: max_depth.min(2),
        },
        whitted::Sampling::Centre => whitted::Sampling::Centre,
    };
    s
}

/// The picture as RGB bytes, rendered on `threads` threads, with the structure `auto`
/// picks (what `cardray render` does; every structure gives the same bytes).
fn render<R: Real + Sync>(
    file: &WorldFile,
    settings: &whitted::Settings,
    threads: Threads,
) -> Vec<u8> {
    render_with::<R>(file, settings, threads, Choice::Auto)
}

/// The picture as RGB bytes, with the acceleration structure `accel`.
fn render_with<R: Real + Sync>(
    file: &WorldFile,
    settings: &whitted::Settings,
    threads: Threads,
    accel: Choice,
) -> Vec<u8> {
    file.data::<R>().with_world(accel, |world, _| {
        let renderer = whitted::Renderer::new(world, settings).expect("the scene renders");
        let (pixels, stats) = render_pixels(&renderer, threads);
        assert_eq!(stats.pixels, u64::from(settings.width * settings.height));
        bytes(&pixels)
    })
}

fn bytes(pixels: &[Rgb8]) -> Vec<u8> {
    pixels.iter().flat_map(|p| p.to_array()).collect()
}

fn golden_path(name: &str) -> PathBuf {
    repo().join(format!("tests/golden/{name}.png"))
}

fn save_png(path: &Path, settings: &whitted::Settings, rgb: &[u8]) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    image::save_buffer(
        path,
        rgb,
        settings.width,
        settings.height,
        image::ExtendedColorType::Rgb8,
    )
    .unwrap();
}

fn check_golden(name: &str) {
    let file = load(name);
    let settings = small(&file);
    let rgb = render::<f64>(&file, &settings, Threads::AllCores);
    let golden = golden_path(name);
    if std::env::var_os("CARDRAY_BLESS").is_some_and(|v| v != "0") {
        save_png(&golden, &settings, &rgb);
        eprintln!("blessed {}", golden.display());
        return;
    }
    let expected = image::open(&golden)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e}; to make it, run CARDRAY_BLESS=1 cargo test --test scenes",
                golden.display()
            )
        })
        .to_rgb8();
    let actual_path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("scenes/{name}.png"));
    if expected.dimensions() != (settings.width, settings.height) {
        save_png(&actual_path, &settings, &rgb);
        panic!(
            "{name}: the golden is {:?}, the render {}x{}",
            expected.dimensions(),
            settings.width,
            settings.height
        );
    }
    if expected.as_raw() != &rgb {
        save_png(&actual_path, &settings, &rgb);
        let d = Difference::of_bytes(expected.as_raw(), &rgb).expect("sizes checked above");
        let (max, mean, pixels) = (d.max(), d.mean(), d.pixels_off_by_more_than(0));
        panic!(
            "{name}: {pixels} of {} pixels differ from {} (largest channel difference {max}, \
             mean {mean:.3}); the render is at {}. If the change is meant, run \
             CARDRAY_BLESS=1 cargo test --test scenes",
            settings.width * settings.height,
            golden.display(),
            actual_path.display()
        );
    }
}

#[test]
fn cornell() {
    check_golden("cornell");
}

#[test]
fn primitives() {
    check_golden("primitives");
}

#[test]
fn transforms() {
    check_golden("transforms");
}

#[test]
fn polygons() {
    check_golden("polygons");
}

#[test]
fn dof() {
    check_golden("dof");
}

#[test]
fn soft_shadows() {
    check_golden("soft-shadows");
}

#[test]
fn whitted() {
    check_golden("whitted");
}

#[test]
fn bunny() {
    check_golden("bunny");
}

#[test]
fn every_lecture_example_has_a_golden_test() {
    let mut found: Vec<String> = std::fs::read_dir(repo().join("examples/scenes"))
        .unwrap()
        .filter_map(|e| {
            let path = e.unwrap().path();
            let text = std::fs::read_to_string(&path).ok()?;
            let phong = path.extension()? == "toml"
                && text
                    .lines()
                    .any(|l| l.trim_start().starts_with("model = \"phong\""));
            phong.then(|| path.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    found.sort();
    let mut listed: Vec<String> = SCENES.iter().map(|s| (*s).to_owned()).collect();
    listed.sort();
    assert_eq!(found, listed);
}

/// Every acceleration structure gives linear search's bytes on every example scene, in
/// `f64` and `f32` (`cardray::accel`: same object, same `t`, same tie rule).
#[test]
fn same_bytes_for_every_acceleration_structure() {
    for name in SCENES {
        let file = load(name);
        let mut settings = small(&file);
        // The bunny's 3,674 triangles searched linearly are slow: a smaller picture.
        let side = if name == "bunny" { 20 } else { 48 };
        settings.width = side;
        settings.height = settings.height.min(side);
        let threads = Threads::Count(2);
        let linear = Choice::Kind(AccelKind::None);
        let plain64 = render_with::<f64>(&file, &settings, threads, linear);
        let plain32 = render_with::<f32>(&file, &settings, threads, linear);
        for kind in AccelKind::ALL {
            let accel = Choice::Kind(kind);
            assert!(
                render_with::<f64>(&file, &settings, threads, accel) == plain64,
                "{name}: --accel {} changes the f64 picture",
                kind.name()
            );
            assert!(
                render_with::<f32>(&file, &settings, threads, accel) == plain32,
                "{name}: --accel {} changes the f32 picture",
                kind.name()
            );
        }
    }
}

/// Threads 1, 2, 3 and the reverse pixel order give the same bytes, for every scene.
#[test]
fn same_bytes_for_any_thread_count_and_order() {
    for name in SCENES {
        let file = load(name);
        let mut settings = small(&file);
        // Smaller still: this renders every scene four times.
        settings.width = 32;
        settings.height = settings.height.div_ceil(2);
        let one = render::<f64>(&file, &settings, Threads::Count(1));
        for n in [2, 3] {
            assert!(
                render::<f64>(&file, &settings, Threads::Count(n)) == one,
                "{name}: {n} threads differ from 1"
            );
        }
        let reversed = file.data::<f64>().with_world(Choice::Auto, |world, _| {
            let renderer = whitted::Renderer::new(world, &settings).unwrap();
            let (w, h) = (renderer.width(), renderer.height());
            let mut pixels = vec![Rgb8::default(); (w * h) as usize];
            for y in (0..h).rev() {
                for x in (0..w).rev() {
                    pixels[(y * w + x) as usize] = renderer.pixel_and_samples(x, y).0;
                }
            }
            bytes(&pixels)
        });
        assert!(reversed == one, "{name}: the reverse order differs");
    }
}

/// f32 pictures are close to f64 ones (the bounds and measured figures are in the module
/// comment).
#[test]
fn f32_is_close_to_f64() {
    let mut report = Vec::new();
    for name in SCENES {
        let file = load(name);
        let settings = small(&file);
        let a = render::<f64>(&file, &settings, Threads::AllCores);
        let b = render::<f32>(&file, &settings, Threads::AllCores);
        let d = Difference::of_bytes(&a, &b).expect("pictures of one size");
        let (max, mean, within) = (d.max(), d.mean(), d.share_of_channels_within(2));
        report.push(format!(
            "{name}: largest {max}, mean {mean:.3}, within 2 levels {:.2} %",
            within * 100.0
        ));
        assert!(
            mean <= 0.05 && within >= 0.995,
            "{name}: f32 is too far from f64: mean channel difference {mean:.3} (bound 0.05), \
             {:.2} % within 2 levels (bound 99.5 %)",
            within * 100.0
        );
    }
    eprintln!("{}", report.join("\n"));
}

/// Fast maths (micromath plus Newton steps, `cardray::Fast`) renders every lecture scene as
/// exact maths does, in both float formats. `Fast<f64>` once started its Newton steps from
/// micromath's 3.4 % and stopped at 3e-11, a thousand times f64's surface offset: measured
/// 20.8 dB on primitives.toml and 13.1 dB on whitted.toml (shadow acne). Now the pictures
/// are identical or within a level (transforms.toml, 80 dB at 96²), except for a few
/// polygon edge pixels (polygons.toml f64: 99.89 % within 2 levels); the bound allows them.
#[test]
fn fast_maths_is_close_to_exact() {
    for name in SCENES {
        let file = load(name);
        let settings = small(&file);
        for (format, exact, fast) in [
            (
                "f64",
                render::<f64>(&file, &settings, Threads::AllCores),
                render::<cardray::Fast<f64>>(&file, &settings, Threads::AllCores),
            ),
            (
                "f32",
                render::<f32>(&file, &settings, Threads::AllCores),
                render::<cardray::Fast<f32>>(&file, &settings, Threads::AllCores),
            ),
        ] {
            let d = Difference::of_bytes(&exact, &fast).expect("pictures of one size");
            let (max, mean, within) = (d.max(), d.mean(), d.share_of_channels_within(2));
            eprintln!(
                "{name}, {format}: largest {max}, mean {mean:.4}, within 2 levels {:.3} %",
                within * 100.0
            );
            assert!(
                mean <= 0.01 && within >= 0.998,
                "{name}, {format}: fast maths is too far from exact: mean channel difference \
                 {mean:.3} (bound 0.01), {:.2} % within 2 levels (bound 99.8 %)",
                within * 100.0
            );
        }
    }
}

/// The picture as RGB bytes, camera rays starting from the core's per-row ID buffer
/// (`--first-hit id-buffer`), with the object tests its camera rays made and would have
/// made ray casting.
fn render_id_buffer<R: Real>(
    file: &WorldFile,
    settings: &whitted::Settings,
) -> (Vec<u8>, u64, u64) {
    file.data::<R>().with_world(Choice::Auto, |world, _| {
        let settings = settings.with_first_hit(whitted::FirstHit::IdBuffer);
        let renderer = whitted::Renderer::new(world, &settings).expect("the scene renders");
        let n = world.objects.len();
        let mut footprints = vec![whitted::Footprint::EMPTY; n];
        let mut entries = vec![whitted::RowEntry::EMPTY; n];
        let mut best = vec![0; settings.width as usize];
        let mut row = vec![Rgb8::default(); settings.width as usize];
        let mut pixels = Vec::new();
        let mut sink = cardray::FnSink(|_y: u32, r: &[Rgb8]| {
            pixels.extend_from_slice(r);
            Ok::<(), std::convert::Infallible>(())
        });
        renderer
            .render_id_buffer(
                &mut row,
                &mut footprints,
                &mut entries,
                &mut best,
                &mut sink,
            )
            .expect("the buffers fit");
        let mut tests = |how| {
            renderer
                .camera_ray_tests(how, &mut footprints, &mut entries, &mut best)
                .expect("the buffers fit")
        };
        let (cast, id) = (
            tests(whitted::FirstHit::RayCast),
            tests(whitted::FirstHit::IdBuffer),
        );
        (bytes(&pixels), id, cast)
    })
}

/// The ID buffer gives ray casting's bytes on every example scene, in `f64` and `f32`
/// (`cardray::whitted::id_buffer`: the same object, `t` and tie rule as linear search), at
/// the golden size and sampling; its camera rays make fewer object tests (except where the
/// camera has a lens, which falls back to ray casting).
#[test]
fn same_bytes_with_the_id_buffer() {
    for name in SCENES {
        let file = load(name);
        let settings = small(&file);
        for real in ["f64", "f32"] {
            let (plain, (ids, id_tests, cast_tests)) = if real == "f64" {
                (
                    render::<f64>(&file, &settings, Threads::Count(2)),
                    render_id_buffer::<f64>(&file, &settings),
                )
            } else {
                (
                    render::<f32>(&file, &settings, Threads::Count(2)),
                    render_id_buffer::<f32>(&file, &settings),
                )
            };
            assert!(
                ids == plain,
                "{name}: the ID buffer changes the {real} picture"
            );
            let lens = matches!(file.camera, whitted::Camera::LookAt(c) if c.aperture > 0.0);
            assert!(
                id_tests < cast_tests || (lens && id_tests == cast_tests),
                "{name} ({real}): {id_tests} camera-ray tests with the ID buffer, {cast_tests} without"
            );
        }
    }
}

/// `cardray render --first-hit id-buffer` goes through the host's row-parallel path: the
/// same bytes as ray casting.
#[test]
fn same_bytes_with_the_id_buffer_on_threads() {
    use cardray_host::render::Job;
    for name in SCENES {
        let file = load(name);
        let settings = small(&file);
        let pixels = |settings| {
            let job = Job::World {
                file: &file,
                settings,
                accel: Choice::Auto,
            };
            job.with_renderer(
                cardray_host::formats::Format::F32,
                Default::default(),
                |r, _| render_pixels(r, Threads::Count(3)).0,
            )
            .expect("the scene renders")
        };
        assert!(
            pixels(settings) == pixels(settings.with_first_hit(whitted::FirstHit::IdBuffer)),
            "{name}: --first-hit id-buffer changes the picture"
        );
    }
}
