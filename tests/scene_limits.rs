//! Scene files at the edges: very large ones (loading is linear in their size), deeply
//! nested ones (refused with a line, never a stack overflow), empty ones, and numbers a
//! format cannot hold. Each case goes through the public parse entry points, as a fuzzer
//! or the command line would call them.
//!
//! `cargo test -p cardray-host --release --test scene_limits -- --ignored --nocapture`
//! prints the load times of 10,000 and 20,000 objects (measured, never asserted).

use std::path::Path;
use std::time::Instant;

use cardray_host::accel::Choice;
use cardray_host::formats::{Format, Maths};
use cardray_host::render::MinraySettings;
use cardray_host::scene_file::{parse_minray_header, parse_toml, parse_world_toml};

/// A lecture scene of `n` spheres in a row, each its own `[[object]]` table.
fn lecture_scene(n: usize) -> String {
    let mut text = String::from(
        "model = \"phong\"\n[render]\nsize = 16\n[camera]\nkind = \"look-at\"\n\
         eye = [0, -40, 5]\ntarget = [0, 0, 0]\n[[light]]\nkind = \"point\"\n\
         position = [0, -10, 10]\n[[material]]\nname = \"m\"\ncolour = [0.8, 0.8, 0.8]\n",
    );
    for i in 0..n {
        let x = (i % 100) as f64 * 0.5 - 25.0;
        let y = (i / 100) as f64 * 0.5;
        text.push_str(&format!(
            "\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ncentre = [{x}, {y}, 0.0]\n\
             radius = 0.2\n"
        ));
    }
    text
}

/// A minray TOML scene of `n` spheres.
fn minray_toml_scene(n: usize) -> String {
    let mut text = String::from("[render]\nsize = 16\n");
    for i in 0..n {
        let x = (i % 100) as f64 * 0.5 - 25.0;
        text.push_str(&format!(
            "\n[[sphere]]\ncentre = [{x}, 60.0, 0.0]\ncolour = [1, 1, 1]\nradius = 0.2\n\
             kd = 0.5\n"
        ));
    }
    text
}

/// A minray header of `n` spheres, one a line.
fn minray_header_scene(n: usize) -> String {
    let mut text = format!(
        "#define DEPTH 3\n#define SIZE 16\n#define AOV 25\n#define NSPHERE {n}\n\
         AMBIENT = {{.02, .02, .02}};\nSPHERE = {{\n"
    );
    for i in 0..n {
        let x = (i % 100) as f64 * 0.5 - 25.0;
        text.push_str(&format!(
            "{x:?}, 60., 0., 1., 1., 1., .2, .5, 0., 0., 0., 1.,\n"
        ));
    }
    text.push_str("};\n");
    text
}

#[test]
fn a_scene_of_20000_objects_loads_and_its_last_line_is_right() {
    let n = 20_000;
    let text = lecture_scene(n);
    let w = parse_world_toml(Path::new("big.toml"), &text).unwrap();
    assert_eq!(w.objects.len(), n);
    let last_line = text.lines().count() as u32;
    // The last object's table starts 5 lines before the end (its blank line is not counted).
    assert_eq!(w.object_line(n - 1), Some(last_line - 4));
    // An error in the last object names its own line, counted from the table.
    let bad = format!("{text}radiuss = 1\n");
    let e = parse_world_toml(Path::new("big.toml"), &bad).unwrap_err();
    assert_eq!(e.line, Some(last_line + 1), "{e}");
    assert!(
        e.message
            .starts_with("object 20000: unknown field `radiuss`"),
        "{e}"
    );

    let text = minray_toml_scene(n);
    let s = parse_toml(Path::new("big.toml"), &text).unwrap();
    assert_eq!(s.spheres.len(), n);
    let bad = format!("{text}kt = 0.5\nir = 0\n");
    let e = parse_toml(Path::new("big.toml"), &bad).unwrap_err();
    assert_eq!(e.line, Some(text.lines().count() as u32 + 2), "{e}");
    assert!(
        e.message
            .starts_with("sphere 20000, ir: 0 must be positive"),
        "{e}"
    );

    let text = minray_header_scene(n);
    let s = parse_minray_header(Path::new("big.h"), &text).unwrap();
    assert_eq!(s.spheres.len(), n);
}

/// Seconds to read `text` with `parse`, the best of `runs`.
fn seconds<T, E: std::fmt::Debug>(
    text: &str,
    runs: usize,
    parse: impl Fn(&str) -> Result<T, E>,
) -> f64 {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            parse(text).unwrap();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
#[ignore = "a measurement: prints load times, asserts nothing"]
fn load_times() {
    for n in [10_000, 20_000] {
        let lecture = seconds(&lecture_scene(n), 3, |t| {
            parse_world_toml(Path::new("big.toml"), t)
        });
        let minray = seconds(&minray_toml_scene(n), 3, |t| {
            parse_toml(Path::new("big.toml"), t)
        });
        let header = seconds(&minray_header_scene(n), 3, |t| {
            parse_minray_header(Path::new("big.h"), t)
        });
        println!(
            "{n} objects: lecture TOML {lecture:.3} s, minray TOML {minray:.3} s, minray header \
             {header:.3} s"
        );
    }
}

fn world_error(text: &str) -> String {
    parse_world_toml(Path::new("w.toml"), text)
        .unwrap_err()
        .to_string()
}

const HEAD: &str = "model = \"phong\"\n[[material]]\nname = \"m\"\n[[object]]\nshape = \"sphere\"\n\
                    material = \"m\"\n";

#[test]
fn nesting_of_any_kind_is_refused_with_a_line_not_a_stack_overflow() {
    let inner = format!("k{}", ".k".repeat(78));
    let cases = [
        format!("a = {}", "[".repeat(100_000)),
        format!("a = {}", "{b = ".repeat(100_000)),
        format!("a{} = 1\n", ".a".repeat(100_000)),
        // Each kind within toml's limit of 80, together 6,241 tables deep.
        format!(
            "a = {}1{}\n",
            format!("{{{inner} = ").repeat(79),
            "}".repeat(79)
        ),
        format!("x = 1\n[{}]\n", vec!["t"; 70].join(".")),
    ];
    // A small stack, as a fuzzer's or a server's thread may have: nothing recurses.
    std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            for (i, text) in cases.iter().enumerate() {
                for model in ["", "model = \"phong\"\n"] {
                    let text = format!("{model}{text}");
                    let e = match model {
                        "" => parse_toml(Path::new("deep.toml"), &text).unwrap_err(),
                        _ => parse_world_toml(Path::new("deep.toml"), &text).unwrap_err(),
                    };
                    let line = if i == 4 { 2 } else { 1 } + u32::from(!model.is_empty());
                    assert_eq!(e.line, Some(line), "case {i}: {e}");
                    assert!(
                        e.message.starts_with("nested more than 64 levels deep"),
                        "case {i}: {e}"
                    );
                }
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn scenes_that_would_render_nothing_are_refused() {
    let e = parse_toml(Path::new("empty.toml"), "").unwrap_err();
    assert_eq!(e.line, None);
    assert!(
        e.to_string().starts_with("empty.toml: the file is empty"),
        "{e}"
    );
    let e = parse_toml(Path::new("cut.toml"), "[render]\nsize = 64\n").unwrap_err();
    assert_eq!(e.line, Some(2));
    assert!(e.message.starts_with("the scene has no [[sphere]]"), "{e}");
    let e = world_error("model = \"phong\"\n[[material]]\nname = \"m\"\n");
    assert!(
        e.starts_with("w.toml:3: the scene has no [[object]]"),
        "{e}"
    );
    // A sphere whose radius squared overflows would vanish: refused at its radius.
    let e = world_error(&format!("{HEAD}radius = 1e308\n"));
    assert_eq!(
        e,
        "w.toml:7: object 1 (sphere), radius: sphere radius is too large for this number \
         format: its square overflows, so every ray would miss the sphere"
    );
    let e = parse_toml(
        Path::new("m.toml"),
        "[[sphere]]\ncentre = [0, 6, 0]\ncolour = [1, 1, 1]\nradius = 1e200\n",
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "m.toml:4: sphere 1, radius: 1e200 is too large: the square of its radius overflows \
         f64, so every ray would miss the sphere"
    );
}

#[test]
fn a_key_given_twice_is_named() {
    let e = world_error(&format!("{HEAD}radius = 1\nradius = 2\n"));
    assert_eq!(
        e,
        "w.toml:8: duplicate key `radius`: it is given twice in one table"
    );
    let e = parse_toml(
        Path::new("m.toml"),
        "[[sphere]]\ncentre = [0, 6, 0]\ncolour = [1, 1, 1]\nradius = 1\nradius = 2\n",
    )
    .unwrap_err();
    assert!(e.to_string().contains("duplicate key `radius`"), "{e}");
}

#[test]
fn transforms_say_why_they_cannot_be_inverted() {
    let step = |t: &str| world_error(&format!("{HEAD}transform = [{t}]\n"));
    assert_eq!(
        step("{ scale = 1e200 }, { scale = 1e200 }"),
        "w.toml:7: object 1 (sphere), transform: the steps compose to numbers beyond f64's \
         range (±1.8e308): the transform overflows"
    );
    assert_eq!(
        step("{ scale = [1e300, 1, 1] }"),
        "w.toml:7: object 1 (sphere), transform 1 (scale): the transform's scales are too far \
         apart for f64 to invert (1e300 against 1): its inverse overflows"
    );
    assert!(
        step("{ scale = 1e-200 }").ends_with(
            "transform 1 (scale): the transform shrinks space too far for f64 (a scale of \
             1e-200; below about 9.8e-150 the rays carried into the object overflow)"
        ),
        "{}",
        step("{ scale = 1e-200 }")
    );
    assert!(
        step("{ scale = [1, 0, 1] }")
            .ends_with("the transform is singular (it flattens space: a zero scale?)")
    );
}

/// The message a render of `file` in `format` is refused with.
fn refusal(job: &cardray_host::render::Job<'_>, format: Format) -> String {
    match job.with_renderer(format, Maths::Exact, |_, _| ()) {
        Ok(()) => panic!("rendered in {format}"),
        Err(e) => job.describe(&e),
    }
}

/// A 4 x 4 render of a minray scene at depth 3 with the listing's constants.
fn minray_job(file: &cardray_host::scene_file::SceneFile) -> cardray_host::render::Job<'_> {
    cardray_host::render::Job::Minray {
        file,
        settings: MinraySettings {
            width: 4,
            height: 4,
            depth: 3,
            variant: cardray::minray::Variant::Listing,
            hit_strategy: None,
        },
    }
}

fn world_job(file: &cardray_host::scene_file::WorldFile) -> cardray_host::render::Job<'_> {
    cardray_host::render::Job::World {
        file,
        settings: file.settings,
        accel: Choice::Auto,
    }
}

#[test]
fn a_finite_number_a_format_cannot_hold_is_named_with_the_range() {
    let file = parse_toml(
        Path::new("m.toml"),
        "[[sphere]]\ncentre = [0, 6, 0.5]\ncolour = [1, 1, 1]\nradius = 1e39\nkd = 1\n",
    )
    .unwrap();
    let job = minray_job(&file);
    assert_eq!(
        refusal(&job, Format::F32),
        "m.toml:4: sphere 1, radius: 1e39 does not fit f32 (±3.4e38), Q32.32 (±2.1e9) or \
         Q16.16 (±32768)"
    );
    // A radius f32 holds whose square it does not: the sphere would vanish in f32 alone.
    let file = parse_toml(
        Path::new("m.toml"),
        "[[sphere]]\ncentre = [0, 6, 0.5]\ncolour = [1, 1, 1]\nradius = 1e20\nkd = 1\n",
    )
    .unwrap();
    let job = minray_job(&file);
    assert!(
        job.with_renderer(Format::F64, Maths::Exact, |_, _| ())
            .is_ok()
    );
    assert_eq!(
        refusal(&job, Format::F32),
        "m.toml:4: sphere 1, radius: 1e20 is too large: the square of its radius overflows \
         f32, so every ray would miss the sphere"
    );
    let file = parse_world_toml(Path::new("w.toml"), &format!("{HEAD}radius = 1e39\n")).unwrap();
    assert_eq!(
        refusal(&world_job(&file), Format::F32),
        "w.toml:7: object 1 (sphere), radius: 1e39 does not fit f32 (±3.4e38), Q32.32 \
         (±2.1e9) or Q16.16 (±32768)"
    );
    let file = parse_world_toml(
        Path::new("w.toml"),
        &format!("{HEAD}centre = [0, 40000, 0]\n"),
    )
    .unwrap();
    assert!(
        refusal(&world_job(&file), Format::Q16_16)
            .ends_with("centre: 40000 does not fit Q16.16 (±32768)"),
        "{}",
        refusal(&world_job(&file), Format::Q16_16)
    );
}

#[test]
fn the_fixed_point_range_check_blames_the_object_out_of_range() {
    let text = "model = \"phong\"\n[camera]\nkind = \"look-at\"\neye = [0, -10, 0]\n\
                target = [0, 0, 0]\n[[material]]\nname = \"m\"\n\
                [[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n\
                [[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ncentre = [0, 0, 1]\n\
                [[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ncentre = [0, 150, 0]\n\
                [[object]]\nshape = \"sphere\"\nmaterial = \"m\"\ncentre = [0, -150, 0]\n";
    let file = parse_world_toml(Path::new("w.toml"), text).unwrap();
    // Each sphere is within 181 of the eye; the last two are 302 apart, and the third is
    // the further from the eye (161 against 141).
    assert_eq!(
        refusal(&world_job(&file), Format::Q16_16),
        "w.toml:15: object 3 (sphere): distances up to 181 fit Q16.16 (their squares must \
         fit); this object reaches 302 from the eye, an object or a light"
    );
    let far = text.replace("[0, -150, 0]", "[0, -5000, 0]");
    let file = parse_world_toml(Path::new("w.toml"), &far).unwrap();
    assert!(refusal(&world_job(&file), Format::Q16_16).starts_with("w.toml:19: object 4 (sphere)"));
}

/// The picture of a lecture scene, rendered in f64.
fn pixels(file: &cardray_host::scene_file::WorldFile) -> Vec<cardray::Rgb8> {
    world_job(file)
        .with_renderer(Format::F64, Maths::Exact, |r, _| {
            let width = r.width() as usize;
            let mut picture = vec![cardray::Rgb8::default(); width * r.height() as usize];
            for (y, row) in picture.chunks_mut(width).enumerate() {
                r.render_row(y as u32, row);
            }
            picture
        })
        .unwrap()
}

#[test]
fn the_bowtie_renders_as_one_nudged_by_1e9_does() {
    // The bow-tie, facing the camera, lit from the front: its lobes' signed areas
    // cancel, so Newell's sum is zero; moving a vertex by 1e-9 (in its plane) breaks the tie.
    let scene = |last: &str| {
        format!(
            "model = \"phong\"\nbackground = [0.1, 0.2, 0.3]\n[render]\nsize = 48\n\
             [camera]\nkind = \"look-at\"\neye = [0.13, -5, 0.07]\ntarget = [0, 0, 0]\n\
             fov = 40\n[[material]]\nname = \"m\"\ncolour = [0.9, 0.6, 0.3]\n\
             [[light]]\nkind = \"point\"\nposition = [1, -5, 2]\n\
             [[object]]\nshape = \"polygon\"\nmaterial = \"m\"\n\
             vertices = [[-1, 0, -1], [1, 0, 1], [1, 0, -1], {last}]\n"
        )
    };
    let exact = parse_world_toml(Path::new("bowtie.toml"), &scene("[-1, 0, 1]")).unwrap();
    let nudged = parse_world_toml(Path::new("n.toml"), &scene("[-1, 0, 1.000000001]")).unwrap();
    let (a, b) = (pixels(&exact), pixels(&nudged));
    assert_eq!(a, b);
    // And the lobes are there: the centre column's pixels left and right of the crossing
    // are lit, those above and below it are the background.
    let background = a[0]; // a corner
    assert!(a.iter().filter(|&&p| p != background).count() > 48 * 48 / 10);
    let at = |x: usize, y: usize| a[y * 48 + x];
    assert_ne!(at(12, 24), background);
    assert_ne!(at(36, 24), background);
    assert_eq!(at(24, 8), background);
    assert_eq!(at(24, 40), background);
    // A polygon that truly encloses nothing is still refused.
    // Here the outline goes A -> B -> C -> B -> A: every edge twice, once each way.
    let e = parse_world_toml(Path::new("z.toml"), &scene("[1, 0, 1]")).unwrap_err();
    assert!(e.message.contains("encloses no area"), "{e}");
}
