//! `cardray render --band I/N` and `cardray merge`: the merged bands are the whole render's
//! bytes, for both renderers, in PPM and PNG, and every kind of wrong part is refused with
//! its message and no output file.

use std::path::{Path, PathBuf};

mod support;
use support::{cardray, example, s, stderr};

/// Runs cardray and insists it succeeds.
fn ok(args: &[&str]) {
    let out = cardray(args);
    assert!(out.status.success(), "cardray {args:?}: {}", stderr(&out));
}

/// Runs cardray and insists it fails with `message` in its error and writes no `output`.
fn refused(args: &[&str], output: &Path, message: &str) {
    let out = cardray(args);
    assert!(!out.status.success(), "cardray {args:?} succeeded");
    let err = stderr(&out);
    assert!(err.contains(message), "cardray {args:?}: {err}");
    assert!(!output.exists(), "{} was written", output.display());
}

/// Renders the N bands of `scene` with `flags` into `dir`, returning their paths.
fn bands(dir: &Path, scene: &str, flags: &[&str], n: u32) -> Vec<PathBuf> {
    (0..n)
        .map(|i| {
            let part = dir.join(format!("n{n}-part-{i}.band"));
            let band = format!("{i}/{n}");
            let mut args = vec!["render", scene, "-o", s(&part), "--band", &band, "-q"];
            args.extend_from_slice(flags);
            ok(&args);
            part
        })
        .collect()
}

/// The whole render and the merge of 1, 3, 7 and one band per row, in PPM and PNG.
fn merges_are_the_whole_render(scene: &str, flags: &[&str], height: u32) {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["ppm", "png"] {
        let whole = dir.path().join(format!("whole.{ext}"));
        let mut args = vec!["render", scene, "-o", s(&whole), "-q"];
        args.extend_from_slice(flags);
        ok(&args);
        let expected = std::fs::read(&whole).unwrap();
        for n in [1, 3, 7, height] {
            let parts = bands(dir.path(), scene, flags, n);
            let merged = dir.path().join(format!("merged-{n}.{ext}"));
            let mut args = vec!["merge", "-o", s(&merged), "-q"];
            // In reverse: the order on the command line does not matter.
            args.extend(parts.iter().rev().map(|p| s(p)));
            ok(&args);
            assert!(
                std::fs::read(&merged).unwrap() == expected,
                "{scene} {flags:?}: {n} bands merged into .{ext} differ from the whole render"
            );
        }
    }
}

#[test]
fn minray_bands_merge_into_the_whole_render() {
    // Not square, so rows and columns cannot be confused; two threads a band.
    merges_are_the_whole_render(
        &example("minray.h"),
        &["--width", "23", "--height", "17", "--threads", "2"],
        17,
    );
}

#[test]
fn minray_bands_in_f32_and_the_card_s_constants() {
    let flags = [
        "--size",
        "16",
        "--real",
        "f32",
        "--minray-variant",
        "card",
        "--hit-strategy",
        "original",
    ];
    merges_are_the_whole_render(&example("minray.h"), &flags, 16);
}

#[test]
fn sampled_lecture_bands_merge_into_the_whole_render() {
    // The Cornell box's own jittered 4 x 4 and area light: per-pixel random streams.
    merges_are_the_whole_render(
        &example("cornell.toml"),
        &["--width", "19", "--height", "14", "--threads", "3"],
        14,
    );
}

#[test]
fn parts_of_other_renders_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cornell = example("cornell.toml");
    let flags = ["--size", "12", "--samples", "2"];
    let parts = bands(d, &cornell, &flags, 3);
    let out = d.join("out.png");
    let part = |name: &str, band: &str, extra: &[&str], scene: &str| {
        let path = d.join(name);
        let mut args = vec!["render", scene, "-o", s(&path), "--band", band, "-q"];
        args.extend_from_slice(extra);
        ok(&args);
        path
    };
    let merge = |parts: &[&Path], message: &str| {
        let mut args = vec!["merge", "-o", s(&out)];
        args.extend(parts.iter().map(|p| s(p)));
        refused(&args, &out, message);
    };

    // Another seed, other samples, another size, another band count, another format.
    let seed = part(
        "seed.band",
        "1/3",
        &["--size", "12", "--samples", "2", "--seed", "9"],
        &cornell,
    );
    merge(
        &[&parts[0], &seed, &parts[2]],
        &format!(
            "seed.band is not from the render of {}: setting seed 9 against 1",
            parts[0].display()
        ),
    );
    let samples = part(
        "samples.band",
        "1/3",
        &["--size", "12", "--samples", "3"],
        &cornell,
    );
    merge(
        &[&parts[0], &samples, &parts[2]],
        "setting sampling jittered 3 against jittered 2",
    );
    let size = part(
        "size.band",
        "1/3",
        &["--size", "13", "--samples", "2"],
        &cornell,
    );
    merge(
        &[&parts[0], &size, &parts[2]],
        "a 13x13 picture against 12x12",
    );
    let four = part("four.band", "1/4", &flags, &cornell);
    merge(&[&parts[0], &four, &parts[2]], "4 bands against 3");
    let f32 = part(
        "f32.band",
        "1/3",
        &["--size", "12", "--samples", "2", "--real", "f32"],
        &cornell,
    );
    merge(
        &[&parts[0], &f32, &parts[2]],
        "setting real f32 against f64",
    );

    // The same scene with one byte changed is another scene.
    let copy = d.join("cornell-copy.toml");
    let mut text = std::fs::read_to_string(&cornell).unwrap();
    text.push_str("\n# one more line\n");
    std::fs::write(&copy, text).unwrap();
    let other = part("other.band", "1/3", &flags, s(&copy));
    merge(
        &[&parts[0], &other, &parts[2]],
        "another scene file (its SHA-256 differs)",
    );

    // The acceleration structure changes no byte: it is recorded, not compared.
    let bvh = part(
        "bvh.band",
        "1/3",
        &["--size", "12", "--samples", "2", "--accel", "bvh"],
        &cornell,
    );
    ok(&[
        "merge",
        "-o",
        s(&out),
        "-q",
        s(&parts[0]),
        s(&bvh),
        s(&parts[2]),
    ]);
    std::fs::remove_file(&out).unwrap();

    // Missing and duplicate bands.
    merge(
        &[&parts[0], &parts[2]],
        "1 of 3 bands missing: 1/3 (rows 4..8)",
    );
    merge(
        &[&parts[0], &parts[1], &parts[1], &parts[2]],
        "band 1/3 is given twice",
    );
    let again = d.join("again.band");
    std::fs::copy(&parts[1], &again).unwrap();
    merge(
        &[&parts[0], &parts[1], &again, &parts[2]],
        "band 1/3 is given twice",
    );
}

#[test]
fn damaged_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let minray = example("minray.h");
    let parts = bands(d, &minray, &["--size", "10"], 2);
    let out = d.join("out.ppm");
    let merge = |second: &Path, message: &str| {
        refused(
            &["merge", "-o", s(&out), s(&parts[0]), s(second)],
            &out,
            message,
        );
    };
    let bytes = std::fs::read(&parts[1]).unwrap();

    let short = d.join("short.band");
    std::fs::write(&short, &bytes[..bytes.len() - 10]).unwrap();
    merge(&short, "short.band: truncated:");
    std::fs::write(&short, &bytes[..30]).unwrap();
    merge(&short, "short.band: truncated inside its header");

    let long = d.join("long.band");
    let mut more = bytes.clone();
    more.extend_from_slice(b"x");
    std::fs::write(&long, more).unwrap();
    merge(
        &long,
        &format!(
            "long.band: {} bytes, but its header asks for {}: not one band file",
            bytes.len() + 1,
            bytes.len()
        ),
    );

    let flipped = d.join("flipped.band");
    let mut damaged = bytes.clone();
    let last_pixel = bytes.len() - 73;
    damaged[last_pixel] ^= 0x10;
    std::fs::write(&flipped, damaged).unwrap();
    merge(
        &flipped,
        "flipped.band: damaged: its bytes do not match its SHA-256 line",
    );

    let picture = d.join("picture.ppm");
    ok(&["render", &minray, "-o", s(&picture), "--size", "10", "-q"]);
    merge(&picture, "picture.ppm: not a band file");

    let missing = d.join("missing.band");
    merge(&missing, "missing.band: No such file");
}

#[test]
fn band_arguments_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let minray = example("minray.h");
    let band = d.join("part.band");
    let ppm = d.join("part.ppm");
    refused(
        &["render", &minray, "-o", s(&band), "--size", "8"],
        &band,
        "a .band file is one band of a render; give --band I/N",
    );
    refused(
        &[
            "render",
            &minray,
            "-o",
            s(&ppm),
            "--size",
            "8",
            "--band",
            "0/2",
        ],
        &ppm,
        "--band 0/2 writes a band file; name it with .band",
    );
    refused(
        &[
            "render",
            &minray,
            "-o",
            s(&band),
            "--size",
            "8",
            "--band",
            "0/9",
        ],
        &band,
        "9 bands but the picture has only 8 rows",
    );
    refused(
        &[
            "render",
            &minray,
            "-o",
            s(&band),
            "--size",
            "8",
            "--band",
            "2/2",
        ],
        &band,
        "expected I/N with 0 <= I < N",
    );
    let out = d.join("out.ppm");
    refused(
        &["merge", "-o", s(&out), s(&band)],
        &out,
        "part.band: No such file",
    );
    ok(&[
        "render",
        &minray,
        "-o",
        s(&band),
        "--size",
        "8",
        "--band",
        "0/1",
        "-q",
    ]);
    refused(
        &["merge", "-o", s(&band), s(&band)],
        &d.join("nothing"),
        "unknown picture format",
    );
}
