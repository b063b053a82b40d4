//! `cardray explain`: the ray tree of one pixel ends with the rendered picture's pixel, for
//! every example scene in several number formats, through the library and the command line;
//! its text fits 80 columns, its JSON holds the same numbers, and the teaching cases
//! (a shadow's blocker, the listing's sky, total internal reflection) show.

mod support;

use std::path::Path;

use cardray::{FnSink, Rgb8};
use cardray_host::explain::{self, Explanation, tree::Ray};
use cardray_host::formats::{Format, Maths};
use cardray_host::render::{Job, MinraySettings};
use cardray_host::scene_file::{self, AnyScene};
use support::{cardray, example, stderr};

/// Every example scene.
fn scenes() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("examples/scenes")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".h") || n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 8, "{names:?}");
    names
}

/// A small picture of the scene with its own settings otherwise: what the tests render.
fn job(file: &AnyScene, side: u32) -> Job<'_> {
    match file {
        AnyScene::Minray(file) => Job::Minray {
            file,
            settings: MinraySettings {
                width: side,
                height: side,
                depth: file.depth,
                variant: file.variant.unwrap_or_default(),
                hit_strategy: None,
            },
        },
        AnyScene::World(world) => {
            let mut settings = world.settings;
            (settings.width, settings.height) = (side, side);
            Job::World {
                file: world,
                settings,
                accel: world.accel,
            }
        }
    }
}

/// The picture `cardray render` writes, in memory (rows through the renderer's own path).
fn picture(job: &Job<'_>, number: (Format, Maths)) -> Vec<Rgb8> {
    job.with_renderer(number.0, number.1, |renderer, _| {
        let width = renderer.width() as usize;
        let mut rows = Vec::new();
        let mut row = vec![Rgb8::default(); width];
        cardray::render_rows(
            renderer,
            &mut row,
            &mut FnSink(|_y: u32, r: &[Rgb8]| {
                rows.extend_from_slice(r);
                Ok::<(), std::convert::Infallible>(())
            }),
        )
        .expect("the picture renders");
        rows
    })
    .expect("the scene is accepted")
}

/// A fixed stream of pixel coordinates below `side`.
fn pixels(side: u32, count: usize, mut seed: u64) -> Vec<(u32, u32)> {
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 33) % u64::from(side)) as u32
    };
    (0..count).map(|_| (next(), next())).collect()
}

fn load(name: &str) -> AnyScene {
    scene_file::load_any(Path::new(&example(name))).expect("the example loads")
}

/// Checks one explanation against the picture: its last line, its bytes, its colour.
fn check(name: &str, e: &Explanation, expected: Rgb8) {
    let text = e.text();
    let last = text.lines().last().expect("a last line");
    assert_eq!(
        last,
        format!(
            "pixel ({}, {}) = {} {} {}",
            e.x, e.y, expected.r, expected.g, expected.b
        ),
        "{name}"
    );
    for line in text.lines() {
        assert!(
            line.chars().count() <= 80,
            "{name}: a line over 80 columns: {line}"
        );
    }
    let json: serde_json::Value = serde_json::from_str(&e.json()).expect("the JSON parses");
    assert_eq!(
        json["pixel"],
        serde_json::json!([expected.r, expected.g, expected.b])
    );
    assert_eq!(json["x"], e.x);
    for i in 0..3 {
        assert_eq!(json["colour"][i].as_f64(), Some(e.colour[i]), "{name}");
        assert_eq!(
            json["tree"]["dir"][i].as_f64(),
            Some(e.tree.dir[i]),
            "{name}"
        );
    }
    // The camera ray's colour is the pixel's (one sample) or one of the average's.
    let colour = e.tree.colour.expect("the camera ray ends with a colour");
    assert_eq!(Some(&colour), e.samples.get(e.sample as usize), "{name}");
}

fn explained_equals_rendered(number: (Format, Maths), side: u32, per_scene: usize) {
    for (s, name) in scenes().iter().enumerate() {
        let file = load(name);
        let job = job(&file, side);
        let picture = picture(&job, number);
        for (x, y) in pixels(side, per_scene, 7 + s as u64) {
            let e = explain::job(&job, number, (x, y), 0)
                .unwrap_or_else(|err| panic!("{name} ({x}, {y}): {err}"));
            check(name, &e, picture[(y * side + x) as usize]);
        }
    }
}

#[test]
fn every_example_explains_its_rendered_pixels_in_f64() {
    explained_equals_rendered((Format::F64, Maths::Exact), 20, 6);
}

#[test]
fn every_example_explains_its_rendered_pixels_in_f32() {
    explained_equals_rendered((Format::F32, Maths::Exact), 20, 6);
}

#[test]
fn fixed_point_and_fast_maths_explain_their_rendered_pixels() {
    for number in [
        (Format::Q16_16, Maths::Exact),
        (Format::Q32_32, Maths::Exact),
        (Format::F32, Maths::Fast),
        (Format::Q16_16, Maths::Fast),
    ] {
        for name in ["minray.h", "whitted.toml"] {
            let file = load(name);
            let job = job(&file, 16);
            let picture = picture(&job, number);
            for (x, y) in pixels(16, 4, 3) {
                let e = explain::job(&job, number, (x, y), 0).expect("explained");
                check(name, &e, picture[(y * 16 + x) as usize]);
            }
        }
    }
}

/// The text with its line breaks and indents as single spaces (long lines wrap).
fn flat(e: &Explanation) -> String {
    e.text().split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Every ray of a tree, depth first.
fn rays(ray: &Ray) -> Vec<&Ray> {
    let mut all = vec![ray];
    for light in &ray.lights {
        for sample in &light.samples {
            all.extend(sample.shadow.iter().flat_map(rays));
        }
    }
    for term in &ray.terms {
        all.extend(term.ray.iter().flat_map(|r| rays(r)));
    }
    all
}

/// The first pixel of a `side` picture whose f64 tree satisfies `want`.
fn find(job: &Job<'_>, side: u32, want: impl Fn(&Explanation) -> bool) -> Option<Explanation> {
    (0..side * side)
        .map(|i| explain::job(job, (Format::F64, Maths::Exact), (i % side, i / side), 0))
        .map(|e| e.expect("explained"))
        .find(|e| want(e))
}

#[test]
fn a_shadowed_pixel_names_its_blocker() {
    for name in ["minray.h", "whitted.toml"] {
        let file = load(name);
        let job = job(&file, 24);
        let shadowed = find(&job, 24, |e| {
            e.tree
                .lights
                .iter()
                .flat_map(|l| &l.samples)
                .any(|s| s.blocker.is_some())
        })
        .unwrap_or_else(|| panic!("{name}: no pixel in shadow"));
        let blocker = shadowed
            .tree
            .lights
            .iter()
            .flat_map(|l| &l.samples)
            .find_map(|s| s.blocker)
            .expect("a blocker");
        let text = flat(&shadowed);
        let named = format!("shadowed by {}", shadowed.objects[blocker]);
        assert!(text.contains(&named), "{name}: {named} not in\n{text}");
    }
}

#[test]
fn a_listing_background_pixel_shows_the_sky() {
    let file = load("minray.h");
    let job = job(&file, 24);
    // The top-left corner misses every sphere: the listing's constants make a light behind
    // the camera its nearest hit.
    let e = explain::job(&job, (Format::F64, Maths::Exact), (0, 0), 0).expect("explained");
    let sky = e
        .tree
        .tests
        .iter()
        .find(|t| t.result == "sky")
        .expect("a sky test");
    assert_eq!(e.tree.nearest.map(|n| n.object), Some(sky.object));
    let t = e.tree.nearest.expect("a nearest hit").t;
    assert!((9000.0..10000.0).contains(&t), "{t}");
    assert!(flat(&e).contains("the listing's sky"), "{}", e.text());
    // With the card's constants the same pixel misses and sees the ambient colour.
    let AnyScene::Minray(scene) = &file else {
        panic!("minray.h is a minray scene")
    };
    let card = Job::Minray {
        file: scene,
        settings: MinraySettings {
            variant: cardray::minray::Variant::Card,
            ..match job {
                Job::Minray { settings, .. } => settings,
                Job::World { .. } => unreachable!(),
            }
        },
    };
    let e = explain::job(&card, (Format::F64, Maths::Exact), (0, 0), 0).expect("explained");
    assert!(
        e.tree.nearest.is_none() && e.tree.missed.is_some(),
        "{}",
        e.text()
    );
}

/// The eye inside a dense glass ball, off its centre: camera rays meet its surface from
/// inside at angles beyond the critical one (from outside, a sphere shows none: a ray
/// refracted in leaves at the angle it entered).
const DENSE_GLASS: &str = "format = 1\nambient = [0.1, 0.1, 0.1]\n[render]\nsize = 16\n\
    depth = 5\n[camera]\naov = 25\n[[sphere]]\ncentre = [2.5, 1, 0]\ncolour = [1, 1, 1]\n\
    radius = 3\nkd = 0.1\nks = 0.1\nkt = 0.8\nir = 2.4\n[[sphere]]\n\
    centre = [0, -5, 5]\ncolour = [1, 1, 1]\nradius = 1\nkl = 1\n";

#[test]
fn total_internal_reflection_is_shown() {
    let has_tir = |e: &Explanation| rays(&e.tree).iter().any(|r| r.total_internal_reflection);
    let file = scene_file::parse_toml(Path::new("dense-glass.toml"), DENSE_GLASS)
        .expect("the test scene reads");
    let file = AnyScene::Minray(file);
    let e = find(&job(&file, 16), 16, has_tir).expect("minray: no total internal reflection");
    assert!(flat(&e).contains("total internal reflection, no refracted ray"));
}

#[test]
fn supersampled_pixels_explain_the_chosen_sample_and_the_average() {
    let file = load("soft-shadows.toml");
    let AnyScene::World(world) = &file else {
        panic!("a lecture scene")
    };
    let mut settings = world.settings;
    (settings.width, settings.height) = (12, 12);
    settings.sampling = cardray::whitted::Sampling::Jittered { n: 2 };
    let job = Job::World {
        file: world,
        settings,
        accel: world.accel,
    };
    let number = (Format::F64, Maths::Exact);
    let picture = picture(&job, number);
    let first = explain::job(&job, number, (5, 6), 0).expect("sample 0");
    let last = explain::job(&job, number, (5, 6), 3).expect("sample 3");
    assert_eq!(first.samples.len(), 4);
    assert_eq!(first.samples, last.samples);
    assert_eq!(last.tree.colour, Some(last.samples[3]));
    check("soft-shadows.toml", &last, picture[6 * 12 + 5]);
    let error = explain::job(&job, number, (5, 6), 4).expect_err("no sample 4");
    assert_eq!(
        error.to_string(),
        "--sample 4: this pixel takes 4 camera samples (0 to 3)"
    );
}

/// Reads a binary PPM's pixels.
fn ppm(bytes: &[u8]) -> (u32, Vec<u8>) {
    let text = String::from_utf8_lossy(&bytes[..20.min(bytes.len())]).into_owned();
    let mut fields = text.split_ascii_whitespace();
    assert_eq!(fields.next(), Some("P6"));
    let width: u32 = fields.next().and_then(|w| w.parse().ok()).expect("width");
    let height: usize = fields.next().and_then(|h| h.parse().ok()).expect("height");
    let body = bytes.len() - width as usize * height * 3;
    (width, bytes[body..].to_vec())
}

#[test]
fn the_command_line_explains_the_pixel_render_writes() {
    let dir = tempfile::tempdir().expect("temporary directory");
    for (name, flags) in [
        ("minray.h", &["--real", "f32", "--size", "20"][..]),
        (
            "minray.toml",
            &["--minray-variant", "card", "--size", "20"][..],
        ),
        (
            "whitted.toml",
            &["--real", "q16.16", "--size", "16", "--depth", "3"][..],
        ),
        (
            "cornell.toml",
            &[
                "--width",
                "18",
                "--height",
                "14",
                "--sampling",
                "regular",
                "--samples",
                "2",
            ][..],
        ),
    ] {
        let scene = example(name);
        let out = dir.path().join(format!("{name}.ppm"));
        let out = out.to_str().expect("utf-8");
        let mut render = vec!["render", scene.as_str(), "-o", out, "--quiet"];
        render.extend_from_slice(flags);
        let done = cardray(&render);
        assert!(done.status.success(), "{}", stderr(&done));
        let (width, rgb) = ppm(&std::fs::read(out).expect("the picture"));
        for (x, y) in [(3, 5), (10, 2), (7, 9)] {
            let (xs, ys) = (x.to_string(), y.to_string());
            let mut args = vec!["explain", scene.as_str(), xs.as_str(), ys.as_str()];
            args.extend_from_slice(flags);
            let done = cardray(&args);
            assert!(done.status.success(), "{name}: {}", stderr(&done));
            let text = String::from_utf8(done.stdout).expect("utf-8");
            let i = ((y * width + x) * 3) as usize;
            let want = format!(
                "pixel ({x}, {y}) = {} {} {}",
                rgb[i],
                rgb[i + 1],
                rgb[i + 2]
            );
            assert_eq!(text.lines().last(), Some(want.as_str()), "{name} {flags:?}");
            args.push("--json");
            let done = cardray(&args);
            let json: serde_json::Value =
                serde_json::from_slice(&done.stdout).expect("the JSON parses");
            assert_eq!(
                json["pixel"],
                serde_json::json!([rgb[i], rgb[i + 1], rgb[i + 2]])
            );
        }
    }
}

#[test]
fn the_command_line_refuses_a_pixel_outside_the_picture() {
    let scene = example("minray.h");
    let done = cardray(&["explain", &scene, "20", "3", "--size", "20"]);
    assert!(!done.status.success());
    assert!(done.stdout.is_empty());
    assert_eq!(
        stderr(&done).trim_end(),
        "cardray: pixel (20, 3) is outside the 20x20 picture (x is 0 to 19, y is 0 to 19)"
    );
    let done = cardray(&["explain", &scene, "2", "3", "--sample", "1"]);
    assert!(!done.status.success());
    assert!(stderr(&done).contains("--sample 1: this pixel takes 1 camera sample"));
    let done = cardray(&["explain", &scene, "2", "3", "--sampling", "jittered"]);
    assert!(!done.status.success());
    assert!(stderr(&done).contains("--sampling applies to lecture"));
}

#[test]
fn the_playground_api_gives_the_command_lines_errors() {
    let settings = MinraySettings {
        width: 8,
        height: 8,
        depth: 3,
        variant: cardray::minray::Variant::Listing,
        hit_strategy: None,
    };
    let number = (Format::F64, Maths::Exact);
    let text = std::fs::read_to_string(example("minray.h")).expect("minray.h");
    let e = explain::minray_source("ray.h", &text, &settings, number, (4, 4)).expect("explained");
    assert!(e.text().ends_with(&format!(
        "pixel (4, 4) = {} {} {}\n",
        e.pixel[0], e.pixel[1], e.pixel[2]
    )));
    let bad =
        "[camera]\naov = 25\n\n[[sphere]]\ncentre = [0, 6, 0.5]\ncolour = [1, 1, 1]\nradius = -1\n";
    let error = explain::minray_source("scene.toml", bad, &settings, number, (0, 0))
        .expect_err("a negative radius");
    assert_eq!(
        error.to_string(),
        "scene.toml:7: sphere 1, radius: -1 is negative"
    );
}
