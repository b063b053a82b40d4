//! The `cardray` command as a user meets it: outputs, overrides and bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use cardray_host::output::read_ppm;

fn cardray(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cardray"))
        .args(args)
        .output()
        .expect("running cardray")
}

fn minray_h() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/scenes/minray.h")
        .display()
        .to_string()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

#[test]
fn renders_ppm_png_and_ascii_with_overrides() {
    let dir = tempfile::tempdir().unwrap();
    let ppm = dir.path().join("m.ppm");
    let out = cardray(&["render", &minray_h(), "-o", path_str(&ppm), "--size", "24"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let bytes = std::fs::read(&ppm).unwrap();
    let (w, h, _) = read_ppm(&bytes).expect("a binary PPM");
    assert_eq!((w, h), (24, 24));

    let png = dir.path().join("m.png");
    let out = cardray(&[
        "render",
        &minray_h(),
        "-o",
        path_str(&png),
        "--width",
        "20",
        "--height",
        "10",
        "--real",
        "f32",
        "--minray-variant",
        "card",
        "--depth",
        "2",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let img = image::open(&png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (20, 10));
    // The card's background is ambient grey (5, 5, 5); the listing's would be a light's colour.
    assert_eq!(img.get_pixel(0, 0).0, [5, 5, 5]);

    let ascii = dir.path().join("a.ppm");
    let out = cardray(&[
        "render",
        &minray_h(),
        "-o",
        path_str(&ascii),
        "--size",
        "3",
        "--ascii",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stderr.is_empty());
    let text = std::fs::read_to_string(&ascii).unwrap();
    assert!(text.starts_with("P3\n3 3\n255\n"));
    assert_eq!(text.lines().count(), 3 + 9);
}

#[test]
fn f64_and_png_agree_with_ppm() {
    let dir = tempfile::tempdir().unwrap();
    let (ppm, png) = (dir.path().join("x.ppm"), dir.path().join("x.png"));
    for p in [&ppm, &png] {
        let out = cardray(&["render", &minray_h(), "-o", path_str(p), "--size", "16"]);
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let bytes = std::fs::read(&ppm).unwrap();
    let (_, _, pixels) = read_ppm(&bytes).unwrap();
    assert_eq!(
        image::open(&png).unwrap().to_rgb8().as_raw().as_slice(),
        pixels
    );
}

/// Writes a scene file and returns its path.
fn scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_scene_names_file_and_line_and_leaves_the_old_picture_alone() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(minray_h()).unwrap();
    // Make the second sphere's radius (line 14 of minray.h) negative.
    let bad = good.replace(
        "-1., 8., -.5,  1., .5, .2,   1.,",
        "-1., 8., -.5,  1., .5, .2,   -1.,",
    );
    assert_ne!(bad, good);
    let line = bad.lines().position(|l| l.contains("-1.,  .7")).unwrap() + 1;
    let path = scene(dir.path(), "bad.h", &bad);
    let picture = dir.path().join("out.ppm");
    std::fs::write(&picture, b"previous picture").unwrap();

    let out = cardray(&["render", path_str(&path), "-o", path_str(&picture)]);
    assert_eq!(out.status.code(), Some(1));
    let message = stderr(&out);
    assert!(message.contains(&format!("bad.h:{line}:")), "{message}");
    assert!(message.contains("radius"), "{message}");
    assert_eq!(std::fs::read(&picture).unwrap(), b"previous picture");
    // No temporary file is left behind either.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn bad_toml_scene_is_reported_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene(
        dir.path(),
        "s.toml",
        "[camera]\naov = 25\n\n[[sphere]]\ncentre = [0.0, 6.0, 0.5]\ncolour = [1.0, 1.0, 1.0]\nradius = 0.9\nshine = 3\n",
    );
    let picture = dir.path().join("out.png");
    let out = cardray(&["render", path_str(&path), "-o", path_str(&picture)]);
    assert!(!out.status.success());
    let message = stderr(&out);
    assert!(message.contains("s.toml:8"), "{message}");
    assert!(message.contains("shine"), "{message}");
    assert!(!picture.exists());
}

#[test]
fn bad_arguments_and_outputs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let jpg = dir.path().join("x.jpg");
    let out = cardray(&["render", &minray_h(), "-o", path_str(&jpg)]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains(".ppm or .png"), "{}", stderr(&out));

    let missing_dir = dir.path().join("no/such/dir/x.ppm");
    let out = cardray(&["render", &minray_h(), "-o", path_str(&missing_dir)]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("no/such/dir"), "{}", stderr(&out));

    let scene_arg = minray_h();
    for args in [
        ["--size", "0"],
        ["--depth", "99"],
        ["--real", "f16"],
        ["--minray-variant", "x"],
    ] {
        let ppm = dir.path().join("y.ppm");
        let mut all = vec!["render", scene_arg.as_str(), "-o", path_str(&ppm)];
        all.extend(args);
        let out = cardray(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(!ppm.exists());
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn sink_failure_mid_render_is_an_error_not_a_panic() {
    // A writer that fails part-way through the first row, as a full disk would: the
    // error must come back from the render, naming the row, with no panic.
    let mut writer = cardray_host::output::PictureWriter::new(
        FailAfter(16),
        cardray_host::output::PictureFormat::Ppm { ascii: false },
        8,
        8,
    )
    .unwrap();
    let scene_text = std::fs::read_to_string(minray_h()).unwrap();
    let file =
        cardray_host::scene_file::parse_minray_header(Path::new("minray.h"), &scene_text).unwrap();
    let scene = file.scene();
    let settings =
        cardray::minray::Settings::square::<f64>(8, 3, cardray::minray::Variant::Listing);
    let mut row = [cardray::Rgb8::default(); 8];
    let err = cardray::minray::render(&scene, &settings, &mut row, &mut writer).unwrap_err();
    assert!(
        matches!(err, cardray::RenderError::Sink { row: 0, .. }),
        "{err}"
    );
}

/// A writer that accepts `n` bytes and then fails.
struct FailAfter(usize);

impl std::io::Write for FailAfter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.0 == 0 {
            return Err(std::io::Error::other("device full"));
        }
        let n = buf.len().min(self.0);
        self.0 -= n;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/scenes")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn lecture_scenes_render_with_sampling_overrides_and_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("c.png");
    let out = cardray(&[
        "render",
        &example("cornell.toml"),
        "-o",
        path_str(&png),
        "--width",
        "12",
        "--height",
        "8",
        "--samples",
        "2",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(image::open(&png).unwrap().to_rgb8().dimensions(), (12, 8));
    let summary = stderr(&out);
    assert!(
        summary.contains("12x8, f64, phong, jittered 2x2"),
        "{summary}"
    );
    assert!(
        summary.contains(": 384 camera rays, 4.00 per pixel"),
        "{summary}"
    );

    // The same bytes on 1 and 3 threads; f32 and other samplings render too.
    let mut pictures = Vec::new();
    for threads in ["1", "3"] {
        let ppm = dir.path().join(format!("t{threads}.ppm"));
        let out = cardray(&[
            "render",
            &example("soft-shadows.toml"),
            "-o",
            path_str(&ppm),
            "--size",
            "10",
            "--samples",
            "1",
            "--threads",
            threads,
            "-q",
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        pictures.push(std::fs::read(&ppm).unwrap());
    }
    assert_eq!(pictures[0], pictures[1]);
    for extra in [
        &["--real", "f32", "--sampling", "centre"][..],
        &[
            "--sampling",
            "adaptive",
            "--threshold",
            "0.1",
            "--seed",
            "7",
        ],
        &["--sampling", "regular", "--depth", "2"],
    ] {
        let ppm = dir.path().join("x.ppm");
        let mut args = vec!["render", "", "-o", path_str(&ppm), "--size", "6"];
        let scene = example("whitted.toml");
        args[1] = &scene;
        args.extend_from_slice(extra);
        let out = cardray(&args);
        assert!(out.status.success(), "{extra:?}: {}", stderr(&out));
    }
}

#[test]
fn lecture_scene_errors_name_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let head = "model = \"phong\"\n[[material]]\nname = \"white\"\n\n";
    let cases = [
        (
            "shape.toml",
            format!("{head}[[object]]\nshape = \"torus\"\nmaterial = \"white\"\n"),
            "shape.toml:6: object 1, shape: unknown shape `torus`",
        ),
        (
            "singular.toml",
            format!(
                "{head}[[object]]\nshape = \"cylinder\"\nmaterial = \"white\"\ntransform = [\n  \
                 {{ scale = [5, 2, 5] }},\n  {{ scale = [1, 0, 1] }},\n]\n"
            ),
            "singular.toml:10: object 1 (cylinder), transform 2 (scale): the transform is \
             singular",
        ),
        (
            "material.toml",
            format!("{head}[[object]]\nshape = \"sphere\"\nmaterial = \"chalk\"\n"),
            "material.toml:7: object 1 (sphere), material: no material is named `chalk`",
        ),
    ];
    for (name, text, expected) in cases {
        let path = scene(dir.path(), name, &text);
        let picture = dir.path().join("out.png");
        let out = cardray(&["render", path_str(&path), "-o", path_str(&picture)]);
        assert_eq!(out.status.code(), Some(1), "{name}");
        let message = stderr(&out);
        assert!(message.contains(expected), "{name}: {message}");
        assert!(!picture.exists());
    }
}

#[test]
fn options_of_the_other_renderer_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ppm = dir.path().join("x.ppm");
    for option in [["--minray-variant", "card"], ["--hit-strategy", "robust"]] {
        let scene = example("cornell.toml");
        let mut args = vec!["render", scene.as_str(), "-o", path_str(&ppm)];
        args.extend(option);
        let out = cardray(&args);
        assert_eq!(out.status.code(), Some(1));
        let message = stderr(&out);
        assert!(
            message.contains(&format!("{} applies to minray scenes only", option[0])),
            "{message}"
        );
        assert!(
            message.contains("lecture (model = \"phong\") scene"),
            "{message}"
        );
    }
    for option in [
        ["--samples", "4"],
        ["--sampling", "jittered"],
        ["--seed", "3"],
    ] {
        let scene = minray_h();
        let mut args = vec!["render", scene.as_str(), "-o", path_str(&ppm)];
        args.extend(option);
        let out = cardray(&args);
        assert_eq!(out.status.code(), Some(1));
        assert!(
            stderr(&out).contains("applies to lecture (model = \"phong\") scenes only"),
            "{}",
            stderr(&out)
        );
    }
    // --samples with centre sampling says what to do.
    let out = cardray(&[
        "render",
        &example("cornell.toml"),
        "-o",
        path_str(&ppm),
        "--sampling",
        "centre",
        "--samples",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("--samples applies to regular and jittered sampling"),
        "{}",
        stderr(&out)
    );
    assert!(!ppm.exists());
}

#[test]
fn every_example_scene_bakes_to_a_generated_rust_file() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes");
    let mut baked = 0;
    let mut names: Vec<PathBuf> = std::fs::read_dir(&scenes)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("toml" | "h")))
        .collect();
    names.sort();
    for scene in &names {
        let out_rs = dir.path().join("scene.rs");
        let out = cardray(&[
            "bake",
            path_str(scene),
            "-o",
            path_str(&out_rs),
            "--size",
            "16",
        ]);
        assert!(
            out.status.success(),
            "{}: {}",
            scene.display(),
            stderr(&out)
        );
        let source = std::fs::read_to_string(&out_rs).unwrap();
        assert!(
            source.starts_with(cardray_host::bake::HEADER_LINE),
            "{}",
            scene.display()
        );
        assert!(source.contains("pub const WIDTH: u32 = 16;"), "{source}");
        assert!(source.contains("pub fn renderer() -> Result<BakedRenderer"));
        let lecture = source.contains("cardray::whitted::Renderer::new(&WORLD, &SETTINGS)");
        if std::fs::read_to_string(scene)
            .unwrap()
            .contains("shape = \"mesh\"")
        {
            // A mesh bakes with its triangles and its structure as statics.
            assert!(source.contains("_TRIANGLES"), "{}", scene.display());
        }
        let minray = source.contains("cardray::minray::Renderer::with_focal_length(&SCENE");
        assert!(lecture != minray, "{}: one renderer", scene.display());
        baked += 1;
    }
    assert!(baked >= 9, "{baked} scenes");
}

#[test]
fn bake_takes_every_format_and_refuses_what_does_not_apply() {
    let dir = tempfile::tempdir().unwrap();
    let out_rs = dir.path().join("scene.rs");
    let rs = path_str(&out_rs).to_owned();
    let primitives = example("primitives.toml");
    for (scene, args, ty) in [
        (minray_h(), vec!["--real", "q16.16"], "cardray::Q16_16"),
        (
            minray_h(),
            vec!["--real", "q32.32", "--math", "fast"],
            "cardray::Fast<cardray::Q32_32>",
        ),
        (
            primitives.clone(),
            vec!["--real", "f32", "--samples", "2"],
            "f32",
        ),
        (
            primitives.clone(),
            vec!["--real", "q16.16", "--sampling", "centre"],
            "cardray::Q16_16",
        ),
    ] {
        let mut all = vec!["bake", scene.as_str(), "-o", rs.as_str(), "--size", "8"];
        all.extend(args.iter().copied());
        let out = cardray(&all);
        assert!(out.status.success(), "{all:?}: {}", stderr(&out));
        let source = std::fs::read_to_string(&out_rs).unwrap();
        assert!(
            source.contains(&format!("pub type BakedReal = {ty};")),
            "{all:?}"
        );
    }
    let source = std::fs::read_to_string(&out_rs).unwrap();
    assert!(
        source.contains("cardray::whitted::Sampling::Centre"),
        "{source}"
    );
    assert!(source.contains("cardray::Q16_16::from_bits("));

    std::fs::remove_file(&out_rs).unwrap();
    for (scene, args, says) in [
        (minray_h(), vec!["--samples", "2"], "lecture"),
        (
            primitives.clone(),
            vec!["--minray-variant", "card"],
            "minray scenes only",
        ),
        (
            primitives.clone(),
            vec!["--sampling", "centre", "--samples", "2"],
            "centre sampling",
        ),
    ] {
        let mut all = vec!["bake", scene.as_str(), "-o", rs.as_str()];
        all.extend(args.iter().copied());
        let out = cardray(&all);
        assert_eq!(out.status.code(), Some(1), "{all:?}");
        assert!(stderr(&out).contains(says), "{all:?}: {}", stderr(&out));
        assert!(!out_rs.exists());
    }
}

/// What `examples/firmware/qemu.sh` builds the firmware with: only the scene's primitives.
#[test]
fn analyze_prints_the_shape_features_a_scene_needs() {
    let features = |scene: String| {
        let out = cardray(&["analyze", "--features-only", &scene]);
        assert!(out.status.success(), "{scene}: {}", stderr(&out));
        String::from_utf8(out.stdout).unwrap()
    };
    assert_eq!(
        features(example("cornell.toml")),
        "shape-box,shape-polygon\n"
    );
    assert_eq!(features(example("whitted.toml")), "\n");
    assert_eq!(features(minray_h()), "\n");
}

/// f64's default arithmetic is the original's; far from the eye it acnes, and render says so.
#[test]
fn render_recommends_the_robust_strategy_for_far_scenes() {
    let dir = tempfile::tempdir().unwrap();
    let far = scene(
        dir.path(),
        "far.h",
        "#define DEPTH 2\n#define SIZE 8\n#define AOV 25\n#define NSPHERE 2\n\
         AMBIENT = {.1, .1, .1};\nSPHERE = { 0., 2000., 0., 1., 1., 1., 9., .5, .2, 0., 0., 1.,\n\
         0., -6., 15., 1., 1., 1., 1000., 0., 0., 0., .6, 1. };\n",
    );
    let ppm = dir.path().join("far.ppm");
    let run = |extra: &[&str]| {
        let mut args = vec!["render", path_str(&far), "-o", path_str(&ppm)];
        args.extend_from_slice(extra);
        let out = cardray(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        stderr(&out)
    };
    assert!(run(&[]).contains("--hit-strategy robust"));
    assert!(!run(&["--hit-strategy", "robust"]).contains("note:"));
    assert!(!run(&["--real", "f32"]).contains("note:"));
}

#[test]
fn braces_nested_too_deep_are_refused_with_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "#define DEPTH 3\n#define SIZE 8\n#define AOV 25\n#define NSPHERE 0\nAMBIENT = {}\n",
        "{".repeat(30_000)
    );
    let path = scene(dir.path(), "deep.h", &text);
    let picture = dir.path().join("out.ppm");
    let out = cardray(&["render", path_str(&path), "-o", path_str(&picture)]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(
        message.contains("deep.h:5: AMBIENT: braces nested more than 64 deep"),
        "{message}"
    );
    assert!(!picture.exists());
}

#[cfg(unix)]
#[test]
fn an_output_over_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read(minray_h()).unwrap();
    let h = dir.path().join("scene.h");
    std::fs::write(&h, &text).unwrap();
    let toml_text = std::fs::read(example("minray.toml")).unwrap();
    let toml = dir.path().join("scene.toml");
    std::fs::write(&toml, &toml_text).unwrap();
    let dotted = dir.path().join(".").join("scene.h");
    let link = dir.path().join("link.toml");
    std::os::unix::fs::symlink(&toml, &link).unwrap();
    let png = dir.path().join("chart.png");
    let (h_, dotted_, toml_, link_, png_) = (
        path_str(&h),
        path_str(&dotted),
        path_str(&toml),
        path_str(&link),
        path_str(&png),
    );
    let cases: [(&[&str], &str); 6] = [
        (&["render", h_, "-o", dotted_], dotted_),
        (&["render", toml_, "-o", toml_], toml_),
        (&["bake", toml_, "-o", toml_], toml_),
        (&["bake", toml_, "-o", link_], link_),
        (
            &["chart", h_, "-o", h_, "--size", "4", "--repeats", "1", "-q"],
            h_,
        ),
        (
            &[
                "chart",
                h_,
                "-o",
                png_,
                "--csv",
                dotted_,
                "--size",
                "4",
                "--repeats",
                "1",
                "-q",
            ],
            dotted_,
        ),
    ];
    for (args, output) in cases {
        let out = cardray(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        let message = stderr(&out);
        assert!(
            message.contains(&format!(
                "cardray: {output}: this output is the input {} and would replace it; \
                 choose another name",
                args[1]
            )),
            "{args:?}: {message}"
        );
        assert_eq!(std::fs::read(&h).unwrap(), text, "{args:?}");
        assert_eq!(std::fs::read(&toml).unwrap(), toml_text, "{args:?}");
        assert!(!png.exists(), "{args:?}");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
}

#[test]
fn bench_rays_prints_one_line_of_figures() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("tetra.obj");
    // A tetrahedron and one zero-area triangle (skipped, and counted).
    std::fs::write(
        &obj,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 2 0 0\n\
         f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 1 2 5\n",
    )
    .unwrap();
    let out = cardray(&["bench-rays", path_str(&obj), "--size", "8", "--subdiv", "1"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let line = String::from_utf8(out.stdout).unwrap();
    assert_eq!(line.lines().count(), 1, "{line}");
    let field = |key: &str| -> String {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(&format!("{key}=")))
            .unwrap_or_else(|| panic!("no {key}= in {line}"))
            .to_owned()
    };
    assert!(line.starts_with("cardray triangles="), "{line}");
    assert_eq!(field("triangles"), "16");
    assert_eq!(field("skipped"), "4");
    assert_eq!(field("size"), "8");
    let hits: u64 = field("hits").parse().unwrap();
    let lit: u64 = field("lit").parse().unwrap();
    assert!(hits > 0 && hits <= 64 && lit <= hits, "{line}");
    assert!(field("reps").parse::<u32>().unwrap() >= 1);
    assert!(field("sum_t").parse::<f64>().unwrap() > 0.0);
    assert!(field("Mrays_per_s").parse::<f64>().unwrap() > 0.0);
    field("build_ms").parse::<f64>().unwrap();
    assert!(
        line.trim_end()
            .ends_with("(primary+shadow, 1 thread, accel bvh)"),
        "{line}"
    );
    // Linear search on two threads sees the same hits.
    let out = cardray(&[
        "bench-rays",
        path_str(&obj),
        "--size",
        "8",
        "--subdiv",
        "1",
        "--accel",
        "none",
        "--threads",
        "2",
    ]);
    let other = String::from_utf8(out.stdout).unwrap();
    assert!(
        other.contains(&format!(" hits={hits} lit={lit} ")),
        "{other}"
    );
    assert!(other.contains("2 threads, accel none)"), "{other}");
    // A bad OBJ is an error with its line, not a panic.
    std::fs::write(&obj, "v 0 0 0\nf 1 2 3\n").unwrap();
    let out = cardray(&["bench-rays", path_str(&obj), "--size", "8"]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("tetra.obj:2: face names vertex 2"),
        "{}",
        stderr(&out)
    );
}

/// `CARDRAY_SIMD` picks the lanes of the packets of rays: every lane set this CPU runs gives
/// the scalar path's bytes, in both renderers and both float formats; a name it does not know
/// or a lane set the CPU lacks is refused before anything is written.
#[test]
fn every_simd_lane_set_gives_the_scalar_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let render = |simd: &str, scene: &str, extra: &[&str], name: &str| {
        let out_path = dir.path().join(name);
        let mut args = vec!["render", scene, "-o", path_str(&out_path), "--quiet"];
        args.extend_from_slice(extra);
        let out = Command::new(env!("CARGO_BIN_EXE_cardray"))
            .args(&args)
            .env("CARDRAY_SIMD", simd)
            .output()
            .expect("running cardray");
        (out, std::fs::read(&out_path).ok())
    };
    let jobs: [(String, &[&str]); 3] = [
        (minray_h(), &["--size", "61", "--real", "f64"]),
        (minray_h(), &["--size", "61", "--real", "f32"]),
        (example("cornell.toml"), &["--size", "40"]),
    ];
    for (i, (scene, extra)) in jobs.iter().enumerate() {
        let name = format!("{i}.ppm");
        let (out, scalar) = render("scalar", scene, extra, &name);
        assert!(out.status.success(), "{}", stderr(&out));
        for simd in cardray::Simd::ALL.into_iter().filter(|s| s.supported()) {
            let (out, bytes) = render(simd.name(), scene, extra, &format!("{i}-{simd}.ppm"));
            assert!(out.status.success(), "{simd}: {}", stderr(&out));
            assert!(
                bytes == scalar,
                "{simd} differs from scalar on {scene} {extra:?}"
            );
        }
    }
    let (out, bytes) = render("sse9", &minray_h(), &[], "bad.ppm");
    assert!(!out.status.success() && bytes.is_none());
    assert!(
        stderr(&out).contains("CARDRAY_SIMD: unknown lanes \"sse9\""),
        "{}",
        stderr(&out)
    );
    if let Some(missing) = cardray::Simd::ALL.into_iter().find(|s| !s.supported()) {
        let (out, bytes) = render(missing.name(), &minray_h(), &[], "bad.ppm");
        assert!(!out.status.success() && bytes.is_none());
        assert!(stderr(&out).contains("cannot run"), "{}", stderr(&out));
    }
}

#[test]
fn chart_instructions_from_another_size_is_refused_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("earlier.csv");
    std::fs::write(
        &csv,
        "scene,label,width,height,m0_instructions_per_pixel,m4f_instructions_per_pixel,\
         m7_instructions_per_pixel\nminray.h,f64 exact d3 (ref),64,64,249963.0,94716.0,2075.0\n",
    )
    .unwrap();
    let png = dir.path().join("chart.png");
    let out = cardray(&[
        "chart",
        &minray_h(),
        "-o",
        path_str(&png),
        "--size",
        "4",
        "--repeats",
        "1",
        "-q",
        "--instructions-from",
        path_str(&csv),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(
        message.contains(&format!(
            "{}: line 2: 64 x 64 pixels, not 4 x 4",
            csv.display()
        )),
        "{message}"
    );
    assert!(!png.exists());
}
