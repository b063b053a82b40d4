//! Cost guards and `cardray plan`, through the `cardray` command: a huge render is refused
//! before any work with its figures, `--yes` lets it start, and the plan's figures agree
//! with the counts and the rate they come from.

use std::path::Path;

use cardray_host::band::BandSpec;
use cardray_host::plan::{BAND_CORE_SECONDS, band_count};

mod support;
use support::{cardray, example, stderr};

#[test]
fn a_huge_picture_or_sampling_is_refused_with_its_figures_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("big.png");
    let ppm = dir.path().join("big.ppm");
    let (png_, ppm_) = (png.to_str().unwrap(), ppm.to_str().unwrap());
    let minray = example("minray.h");
    let cornell = example("cornell.toml");
    let cases: [(&[&str], &[&str]); 3] = [
        // 65535 x 65535 PNG: 12.9 GB of rows (it used to abort allocating them).
        (
            &["render", &minray, "-o", png_, "--size", "65535"],
            &[
                "65535 x 65535 pixels x 1",
                "output up to 12.9 GB (limit 4 GB)",
            ],
        ),
        (
            &["render", &minray, "-o", ppm_, "--size", "65535"],
            &["output up to 12.9 GB (limit 4 GB)"],
        ),
        // 1024 x 1024 rays a pixel.
        (
            &["render", &cornell, "-o", png_, "--samples", "1024"],
            &["512 x 512 pixels x 1048576", "(limit 1e10)"],
        ),
    ];
    for (args, figures) in cases {
        let out = cardray(args);
        let message = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {message}");
        assert!(
            message.starts_with("cardray: this render is over the limits"),
            "{message}"
        );
        for figure in figures {
            assert!(message.contains(figure), "{args:?}: {figure}: {message}");
        }
        assert!(message.contains("us a camera ray on one core"), "{message}");
        assert!(message.contains("about "), "{message}");
        assert!(message.contains("Add --yes"), "{message}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
    // Under the limits: no guard, no note.
    let small = dir.path().join("small.ppm");
    let out = cardray(&["render", &minray, "-o", small.to_str().unwrap(), "-q"]);
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "{}",
        stderr(&out)
    );
}

/// `name: value` lines of a plan.
fn field<'a>(plan: &'a str, name: &str) -> &'a str {
    plan.lines()
        .find_map(|l| l.strip_prefix(&format!("{name}: ")))
        .unwrap_or_else(|| panic!("no {name} in {plan}"))
}

/// The first number in `text` (`1.234`, `4.215e11`).
fn number(text: &str) -> f64 {
    let start = text.find(|c: char| c.is_ascii_digit()).unwrap();
    let end = text[start..]
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e'))
        .map_or(text.len(), |e| start + e);
    text[start..end].parse().unwrap()
}

#[test]
fn plans_parkers_cornell_box_consistently_with_its_counts_and_rate() {
    let out = cardray(&[
        "plan",
        &example("cornell.toml"),
        "--size",
        "2048",
        "--samples",
        "317",
        "--cores",
        "64",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let plan = String::from_utf8(out.stdout).unwrap();
    assert!(plan.starts_with("render: "), "{plan}");
    assert!(plan.contains("jittered 317x317"), "{plan}");
    let camera_rays = 2048.0 * 2048.0 * 317.0 * 317.0;
    let rays = field(&plan, "camera rays");
    assert!(rays.starts_with("2048 x 2048 pixels x 100489 = "), "{rays}");
    let quoted = number(rays.rsplit("= ").next().unwrap());
    assert!((quoted / camera_rays - 1.0).abs() < 1e-3, "{quoted}");
    // Core-hours are the measured rate times the camera rays, plus writing the picture.
    let us = number(field(&plan, "measured"));
    let core_hours = number(field(&plan, "core-hours"));
    let rendering = us * 1e-6 * camera_rays / 3600.0;
    assert!(
        core_hours >= rendering * 0.999 && core_hours < rendering * 1.01 + 0.01,
        "{core_hours} vs {rendering}: {plan}"
    );
    // The band count follows the rule for 64 cores, and the rows split by it.
    let bands_line = field(&plan, "bands");
    let bands = number(bands_line) as u32;
    assert_eq!(bands, band_count(64, core_hours * 3600.0, 2048), "{plan}");
    assert_eq!(bands % 64, 0, "{plan}");
    assert!(bands <= 2048);
    if bands < 2048 {
        assert!(core_hours * 3600.0 / f64::from(bands) <= BAND_CORE_SECONDS * 1.001);
    }
    let rows = BandSpec::new(0, bands).unwrap().rows(2048);
    assert!(
        bands_line.contains(&format!("I*2048/{bands}")),
        "{bands_line}"
    );
    assert!(
        bands_line.contains(&format!("{} to", rows.len()))
            || bands_line.contains(&format!("to {} rows", rows.len()))
    );
    // Parker's render is over the limits for `cardray render` as one job.
    assert!(plan.contains("needs --yes"), "{plan}");
}

#[test]
fn a_minray_plan_counts_one_camera_ray_a_pixel() {
    let out = cardray(&[
        "plan",
        &example("minray.h"),
        "--size",
        "300",
        "--cores",
        "2",
        "-o",
        "x.ppm",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let plan = String::from_utf8(out.stdout).unwrap();
    assert_eq!(field(&plan, "camera rays"), "300 x 300 pixels x 1 = 90000");
    assert_eq!(field(&plan, "output at most"), "270 kB");
    assert!(field(&plan, "bands").starts_with("2 for 2 cores"), "{plan}");
    assert!(!Path::new("x.ppm").exists());
    // Options of the other renderer are refused as `render` refuses them.
    let out = cardray(&["plan", &example("minray.h"), "--samples", "4"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("--samples applies to lecture"),
        "{}",
        stderr(&out)
    );
}
