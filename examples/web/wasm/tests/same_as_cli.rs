//! The playground's module against the command: the same bytes as `cardray render` (its
//! own path, `render::Job::to_file`) for every example minray scene, number format and
//! constant set, and the same message for a bad scene. `examples/web/test.sh` checks the
//! page itself in a browser against the `cardray` binary.

use std::path::{Path, PathBuf};

use cardray::minray;
use cardray_host::formats::{Format, Maths};
use cardray_host::output::PictureFormat;
use cardray_host::parallel::Threads;
use cardray_host::render::{Job, MinraySettings};
use cardray_host::scene_file;
use cardray_web::{Choice, Scene, VariantChoice};

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// The example scene `name`'s text at `size` x `size` pixels (a quick test).
fn small(name: &str, size: u32) -> String {
    let text = std::fs::read_to_string(scenes().join(name)).unwrap();
    let small = text
        .replace("#define SIZE 512", &format!("#define SIZE {size}"))
        .replace("size = 512", &format!("size = {size}"));
    assert_ne!(small, text, "{name} names its size as expected");
    small
}

/// `cardray render FILE --real F [--minray-variant V] -o x.ppm`'s pixels, as RGB.
fn cli_render(
    path: &Path,
    format: Format,
    variant: Option<minray::Variant>,
) -> Result<Vec<u8>, String> {
    let file = scene_file::load(path).map_err(|e| format!("cardray: {e}"))?;
    let settings = MinraySettings {
        width: file.width,
        height: file.height,
        depth: file.depth,
        variant: variant.unwrap_or(file.variant.unwrap_or_default()),
        hit_strategy: None,
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.ppm");
    let job = Job::Minray {
        file: &file,
        settings,
    };
    job.to_file(
        (format, Maths::Exact),
        &out,
        PictureFormat::Ppm { ascii: false },
        Threads::Count(1),
    )
    .map_err(|e| format!("cardray: {e}"))?;
    let ppm = std::fs::read(out).unwrap();
    let header = format!("P6\n{} {}\n255\n", file.width, file.height);
    assert!(ppm.starts_with(header.as_bytes()));
    Ok(ppm[header.len()..].to_vec())
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

#[test]
fn every_example_scene_format_and_constant_set_gives_the_commands_bytes() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["minray.h", "minray.toml"] {
        let text = small(name, 40);
        let path = dir.path().join(name);
        std::fs::write(&path, &text).unwrap();
        let scene = Scene::parse(name, &text).unwrap();
        for format in Format::LISTED {
            for variant in [
                None,
                Some(minray::Variant::Card),
                Some(minray::Variant::Listing),
            ] {
                let choice = Choice {
                    format,
                    variant: variant.map_or(VariantChoice::Scene, VariantChoice::Named),
                };
                // Row by row, as the page asks for them, and in one go.
                let mut rows = Vec::new();
                for y in 0..scene.height() {
                    scene.render_rows(choice, y..y + 1, &mut rows).unwrap();
                }
                let mut whole = Vec::new();
                scene.render_rows(choice, 0..u32::MAX, &mut whole).unwrap();
                assert_eq!(rows, whole);
                let expected = cli_render(&path, format, variant).unwrap();
                assert!(rgb(&rows) == expected, "{name} in {format}, {variant:?}");
            }
        }
    }
}

#[test]
fn the_difference_view_counts_what_the_pictures_differ_by() {
    let dir = tempfile::tempdir().unwrap();
    let text = small("minray.h", 48);
    let path = dir.path().join("minray.h");
    std::fs::write(&path, &text).unwrap();
    let scene = Scene::parse("minray.h", &text).unwrap();
    let exact = cli_render(&path, Format::F64, None).unwrap();
    for format in Format::LISTED {
        let choice = Choice {
            format,
            variant: VariantChoice::Scene,
        };
        let mut view = Vec::new();
        let mut off = 0;
        let mut max = 0;
        for y in 0..scene.height() {
            let d = scene.difference_rows(choice, y..y + 1, &mut view).unwrap();
            off += d.pixels_off;
            max = max.max(d.max);
        }
        let picture = cli_render(&path, format, None).unwrap();
        let pixels = |b: &[u8]| b.chunks_exact(3).map(<[u8]>::to_vec).collect::<Vec<_>>();
        let differ: Vec<bool> = pixels(&picture)
            .iter()
            .zip(pixels(&exact))
            .map(|(p, q)| *p != q)
            .collect();
        let largest = picture
            .iter()
            .zip(&exact)
            .map(|(p, q)| p.abs_diff(*q))
            .max()
            .unwrap();
        assert_eq!(
            off,
            differ.iter().filter(|d| **d).count() as u64,
            "{format}"
        );
        assert_eq!(max, largest, "{format}");
        // Red exactly where the pixels differ.
        for (v, d) in view.chunks_exact(4).zip(&differ) {
            let red = v[0] >= 95 && v[1] == 0 && v[2] == 0;
            assert_eq!(*d, red, "{format}");
        }
        if format == Format::F64 {
            assert_eq!((off, max), (0, 0));
        }
    }
}

#[test]
fn a_bad_scene_gets_the_commands_message() {
    let dir = tempfile::tempdir().unwrap();
    let text = small("minray.h", 32);
    let cases = [
        text.replace("1., 1., 1.,   .9,", "1., 1., 1.,   -1,"),
        text.replace("#define DEPTH 3", "#define DEPTH x"),
        text.replace("SPHERE = {", "SPHERE = {\n  0., 6.,"),
        text.replace("AMBIENT = {.02, .02, .02};", "AMBIENT = {.02, .02};"),
        text.replace(
            "  .9,  .05, .2, .85, 0.,  1.7,",
            "  .9,  .05, .2, .85, 0.,  -1.7,",
        ),
        "#define SIZE 4\n".to_owned(),
    ];
    for bad in cases {
        let path = dir.path().join("minray.h");
        std::fs::write(&path, &bad).unwrap();
        let name = path.to_str().unwrap();
        let page = Scene::parse(name, &bad).unwrap_err();
        let cli = format!("cardray: {}", scene_file::load_any(&path).unwrap_err());
        assert_eq!(page, cli);
    }
    // TOML, and a lecture scene, which the page does not render.
    for (file, bad) in [
        (
            "minray.toml",
            small("minray.toml", 32).replace("radius = 0.9", "radius = -0.9"),
        ),
        (
            "cornell.toml",
            std::fs::read_to_string(scenes().join("cornell.toml")).unwrap(),
        ),
        ("scene.txt", "".to_owned()),
    ] {
        let path = dir.path().join(file);
        std::fs::write(&path, &bad).unwrap();
        let page = Scene::parse(path.to_str().unwrap(), &bad).unwrap_err();
        assert_eq!(
            page,
            format!("cardray: {}", scene_file::load(&path).unwrap_err())
        );
    }
}

#[test]
fn a_scene_a_format_cannot_hold_gets_the_commands_message() {
    let dir = tempfile::tempdir().unwrap();
    // 300 units away: f32 holds it, Q16.16 (distances up to 181) does not.
    let text = small("minray.h", 16).replace("  1., 8., -.5,", "  1., 300., -.5,");
    let path = dir.path().join("minray.h");
    std::fs::write(&path, &text).unwrap();
    let scene = Scene::parse(path.to_str().unwrap(), &text).unwrap();
    let choice = Choice {
        format: Format::Q16_16,
        variant: VariantChoice::Scene,
    };
    let mut rgba = vec![7];
    let page = scene.render_rows(choice, 0..1, &mut rgba).unwrap_err();
    assert_eq!(rgba, [7], "nothing written on a refusal");
    let cli = cli_render(&path, Format::Q16_16, None).unwrap_err();
    assert_eq!(page, cli);
    assert!(
        page.ends_with(
            "minray.h:12: sphere 1: distances up to 181 fit Q16.16 (their squares must \
             fit); this scene spans 295"
        ),
        "{page}"
    );
    assert!(scene.render_rows(Choice::F64, 0..1, &mut rgba).is_ok());
}

#[test]
fn a_pixels_tree_ends_with_the_rendered_pixel() {
    let text = small("minray.h", 64);
    let scene = Scene::parse("minray.h", &text).unwrap();
    for format in Format::LISTED {
        let choice = Choice {
            format,
            variant: VariantChoice::Named(minray::Variant::Card),
        };
        let mut rgba = Vec::new();
        scene.render_rows(choice, 0..64, &mut rgba).unwrap();
        for (x, y) in [(0, 0), (32, 25), (20, 40), (63, 63), (40, 30)] {
            let tree = scene.explain(choice, (x, y)).unwrap();
            let i = ((y * 64 + x) * 4) as usize;
            let last = format!(
                "pixel ({x}, {y}) = {} {} {}",
                rgba[i],
                rgba[i + 1],
                rgba[i + 2]
            );
            assert_eq!(
                tree.trim_end().lines().last(),
                Some(last.as_str()),
                "{format}"
            );
        }
    }
    assert!(
        scene
            .explain(Choice::F64, (64, 0))
            .unwrap_err()
            .starts_with("cardray: pixel (64, 0) is outside")
    );
}
