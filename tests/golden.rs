//! Golden tests: cardray against things nobody here wrote.
//!
//! - Heckbert's own 1987 picture of the contest scene (`test1.ap`), within ±1 per channel:
//!   the 1987 picture was probably truncated rather than rounded (NOTES.md measured the
//!   oracle itself 1 off on 1120 of its 3072 channels), so ±1 is the tightest bound the
//!   original algorithm meets.
//! - The original program, compiled from `../shared/reference/minray_oracle.c` with the
//!   system C compiler at test time: byte-identical, tolerance zero, for the listing at
//!   512 x 512 and for scenes of our own (odd sizes, other depths and angles of view), in
//!   both constant sets. Zero is the bound because f64 cardray performs the same IEEE
//!   operations in the same order as the C.
//! - f32 against f64: at most 2 per channel on at least 99.9 % of the pixels. f32 carries
//!   about 7 significant digits where f64 carries 16, so colours differ in their last bits
//!   and a pixel whose ray grazes a silhouette or shadow edge can flip; 2 levels allows the
//!   rounding of the one and the share bounds the other.
//!
//! Nothing here needs regenerating: the references are `test1.ap` and the oracle's output,
//! made fresh on every run. Set `CARDRAY_SHARED` to use a `shared/` folder elsewhere.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use cardray::{Real, Rgb8, minray};
use cardray_host::scene_file::{self, SceneFile};

fn shared() -> PathBuf {
    std::env::var_os("CARDRAY_SHARED").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared"),
        PathBuf::from,
    )
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn work_dir() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("temporary directory"))
        .path()
}

/// Compiles the oracle for `header` and runs it, returning its P6 pixel bytes.
fn oracle(header: &Path, variant: minray::Variant, size: u32) -> Vec<u8> {
    let name = format!(
        "oracle-{}-{}-{size}",
        header.file_stem().unwrap().to_string_lossy(),
        variant.name()
    );
    let exe = work_dir().join(name);
    let mut cc = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()));
    // -ffp-contract=off: no fused multiply-add, whatever the compiler's default.
    cc.args(["-O2", "-ffp-contract=off"])
        .arg(format!("-DSCENE=\"{}\"", header.display()))
        .arg(format!("-DSIZE_OVERRIDE={size}"));
    if variant == minray::Variant::Card {
        cc.arg("-DVARIANT_CARD");
    }
    let status = cc
        .arg(shared().join("reference/minray_oracle.c"))
        .args(["-lm", "-o"])
        .arg(&exe)
        .status()
        .expect("a C compiler (cc) is needed to build the oracle");
    assert!(status.success(), "compiling the oracle failed");
    let out = Command::new(&exe).output().expect("running the oracle");
    assert!(out.status.success());
    let (w, h, pixels) = cardray_host::output::read_ppm(&out.stdout).expect("oracle P6");
    assert_eq!((w, h), (size, size));
    pixels.to_vec()
}

/// Renders a scene file in number format `R` and returns the P6 pixel bytes.
fn cardray<R: Real>(
    file: &SceneFile,
    size: u32,
    variant: minray::Variant,
    hits: minray::HitStrategy,
) -> Vec<u8> {
    let spheres: Vec<minray::Sphere<R>> =
        file.spheres.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(
        &spheres,
        cardray::Vec3::from_f64(file.ambient),
        file.aov_degrees,
    );
    let settings = minray::Settings {
        width: size,
        height: size,
        depth: file.depth,
        variant,
        hit_strategy: hits,
    };
    let renderer = minray::Renderer::new(&scene, &settings).expect("valid scene");
    let mut row = vec![Rgb8::default(); size as usize];
    let mut pixels = Vec::with_capacity(size as usize * size as usize * 3);
    for y in 0..size {
        renderer.render_row(y, &mut row).unwrap();
        pixels.extend(row.iter().flat_map(|p| p.to_array()));
    }
    pixels
}

fn load(path: &Path) -> SceneFile {
    scene_file::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// Per-channel differences: (largest, channels that differ at all).
fn compare(a: &[u8], b: &[u8]) -> (u8, usize) {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold((0, 0), |(max, n), (x, y)| {
        let d = x.abs_diff(*y);
        (max.max(d), n + usize::from(d > 0))
    })
}

fn first_difference(a: &[u8], b: &[u8], size: u32) -> String {
    match a.iter().zip(b).position(|(x, y)| x != y) {
        None => "none".into(),
        Some(i) => {
            let p = i / 3;
            format!(
                "pixel ({}, {}) channel {}: {} vs {}",
                p % size as usize,
                p / size as usize,
                i % 3,
                a[i],
                b[i]
            )
        }
    }
}

fn assert_identical_to_oracle(header: &Path, size: u32, variant: minray::Variant) {
    let file = load(header);
    let ours = cardray::<f64>(&file, size, variant, minray::HitStrategy::Original);
    let theirs = oracle(header, variant, size);
    let (max, n) = compare(&ours, &theirs);
    assert!(
        n == 0,
        "{} at {size} ({}): {n} channels differ, max {max}; first: {}",
        header.display(),
        variant.name(),
        first_difference(&ours, &theirs, size)
    );
}

#[test]
fn heckbert_1987_picture_within_one() {
    let text = std::fs::read_to_string(shared().join("reference/test1.ap")).unwrap();
    let numbers: Vec<u32> = text
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(&numbers[..2], &[32, 32]);
    let reference: Vec<u8> = numbers[2..].iter().map(|&v| v as u8).collect();
    let file = load(&repo().join("examples/scenes/minray.h"));
    let ours = cardray::<f64>(
        &file,
        32,
        minray::Variant::Card,
        minray::HitStrategy::Original,
    );
    let (max, n) = compare(&ours, &reference);
    assert!(max <= 1, "max difference {max}");
    // The oracle's own figure (NOTES.md): 1120 of 3072 channels are 1 off. Matching it
    // exactly says we reproduce the original program, not merely come close to the picture.
    assert_eq!(n, 1120);
}

#[test]
fn listing_512_is_byte_identical_to_the_original() {
    assert_identical_to_oracle(
        &repo().join("examples/scenes/minray.h"),
        512,
        minray::Variant::Listing,
    );
}

#[test]
fn card_constants_match_the_oracle() {
    assert_identical_to_oracle(
        &repo().join("examples/scenes/minray.h"),
        32,
        minray::Variant::Card,
    );
    assert_identical_to_oracle(
        &repo().join("examples/scenes/minray.h"),
        128,
        minray::Variant::Card,
    );
}

/// A minray header with the given parameters and spheres (12 numbers each).
fn header(
    name: &str,
    depth: u32,
    size: u32,
    aov: &str,
    ambient: [f64; 3],
    spheres: &[[f64; 12]],
) -> PathBuf {
    let mut text = format!(
        "/* generated by tests/golden.rs */\n#define DEPTH {depth}\n#define SIZE {size}\n#define AOV {aov}\n#define NSPHERE {}\nAMBIENT = {{{:?}, {:?}, {:?}}};\nSPHERE = {{\n",
        spheres.len(),
        ambient[0],
        ambient[1],
        ambient[2]
    );
    for s in spheres {
        let row: Vec<String> = s.iter().map(|v| format!("{v:?}")).collect();
        text.push_str(&row.join(", "));
        text.push_str(",\n");
    }
    text.push_str("};\n");
    let path = work_dir().join(format!("{name}.h"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Scenes of our own: what they exercise is in each name.
fn own_scenes() -> Vec<(PathBuf, u32)> {
    let glass = [0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7];
    let lamp = [3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5];
    vec![
        // Odd size (integer SIZE/2 matters), deep recursion through nested glass.
        (
            header(
                "nested-glass-odd",
                6,
                37,
                "30",
                [0.05, 0.03, 0.02],
                &[
                    glass,
                    [0., 6., 0.5, 0.9, 1., 0.9, 0.5, 0.1, 0.1, 0.8, 0., 1.3],
                    [1.5, 9., 1.5, 1., 0.2, 0.2, 1.2, 0.6, 0.4, 0., 0., 1.],
                    lamp,
                    [-4., 2., 8., 0.6, 0.7, 1., 2., 0., 0., 0., 0.7, 1.],
                ],
            ),
            37,
        ),
        // Wide angle, primary rays only, a light seen directly, spheres touching.
        (
            header(
                "wide-depth1",
                1,
                41,
                "78",
                [0.1, 0.1, 0.1],
                &[
                    [0., 5., 0., 1., 1., 0.2, 1., 0.8, 0.2, 0., 0., 1.],
                    [2., 5., 0., 0.2, 1., 1., 1., 0.8, 0.2, 0., 0., 1.],
                    [0., 9., 3., 1., 1., 1., 0.5, 0., 0., 0., 1., 1.],
                ],
            ),
            41,
        ),
        // Narrow angle, a mirror pair (multiple bounces), light in front, even size.
        (
            header(
                "mirrors-narrow",
                5,
                48,
                "15",
                [0.02, 0.02, 0.04],
                &[
                    [-1.1, 10., 0., 0.9, 0.9, 0.9, 1., 0.05, 0.95, 0., 0., 1.],
                    [1.1, 10., 0., 0.9, 0.9, 0.9, 1., 0.05, 0.95, 0., 0., 1.],
                    [0., 4., 4., 1., 0.9, 0.7, 0.5, 0., 0., 0., 0.9, 1.],
                    [0., 10., -60., 0.4, 0.6, 0.3, 58.5, 0.9, 0.1, 0., 0., 1.],
                ],
            ),
            48,
        ),
        // Total internal reflection in a dense sphere, angle 122 (where tan's last bit differs
        // between maths libraries), camera inside nothing, 1-pixel-odd size.
        (
            header(
                "dense-glass-122",
                4,
                33,
                "122",
                [0.03, 0.03, 0.03],
                &[
                    [0., 4., 0., 1., 1., 1., 1.5, 0.05, 0.1, 0.9, 0., 2.4],
                    [0., 8., 2., 1., 0.3, 0.3, 1., 0.9, 0.1, 0., 0.2, 1.],
                    lamp,
                ],
            ),
            33,
        ),
    ]
}

#[test]
fn own_scenes_are_byte_identical_to_the_original() {
    for (path, size) in own_scenes() {
        for variant in [minray::Variant::Card, minray::Variant::Listing] {
            assert_identical_to_oracle(&path, size, variant);
        }
    }
}

#[test]
fn angles_of_view_where_maths_libraries_disagree() {
    // NOTES.md: libm's tan and glibc's differ by one ULP at 64, 76, 78 and 122 degrees.
    let path = repo().join("examples/scenes/minray.h");
    let text = std::fs::read_to_string(&path).unwrap();
    // glibc itself is 0.5 ULP off at 22.8, 49, 70.1, 104.6 and 113.1 (see below); the
    // pictures still agree, because the focal length's rounding absorbs the last bit.
    for aov in [
        "64", "76", "78", "122", "25.5", "22.8", "49", "70.1", "104.6", "113.1",
    ] {
        let changed = text.replace("#define AOV 25", &format!("#define AOV {aov}"));
        let h = work_dir().join(format!("minray-aov-{aov}.h"));
        std::fs::write(&h, changed).unwrap();
        assert_identical_to_oracle(&h, 64, minray::Variant::Listing);
    }
}

/// The f32 figures for test1's scene at 512 x 512: (largest difference, pixels with any
/// channel off by more than 2).
fn f32_against_f64(variant: minray::Variant, hits: minray::HitStrategy) -> (u8, usize) {
    let file = load(&repo().join("examples/scenes/minray.h"));
    let wide = cardray::<f64>(&file, 512, variant, minray::HitStrategy::Original);
    let narrow = cardray::<f32>(&file, 512, variant, hits);
    let off = wide
        .chunks(3)
        .zip(narrow.chunks(3))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 2))
        .count();
    (compare(&wide, &narrow).0, off)
}

#[test]
fn f32_with_robust_hits_stays_within_two_of_f64() {
    const PIXELS: usize = 512 * 512;
    // test1's scene (the card's constants): the bound, 99.9 % of pixels within 2.
    // Measured 2026-12-12: 10 of 262144 pixels off by more than 2 (largest 29), all on
    // silhouette and shadow edges.
    let (max, off) = f32_against_f64(minray::Variant::Card, minray::HitStrategy::Robust);
    eprintln!("f32 robust, card: max {max}, {off} of {PIXELS} pixels off by more than 2");
    assert!(
        off * 1000 <= PIXELS,
        "card: {off} pixels off by more than 2"
    );
}

#[test]
fn f32_in_the_listing_constants_is_bounded_by_its_sky() {
    const PIXELS: usize = 512 * 512;
    // The listing's sky quirk starts rays ~10000 units away, where whether a sphere behind
    // counts as hit depends on the last bits of numbers near 10000 (ARCHITECTURE.md). That
    // decision differs between f32 and f64 on a few percent of the pixels, in regions seen
    // through two bounces. Measured 2026-12-12: 10129 pixels (3.9 %) off by more than 2 at
    // depth 3; 2581 at depth 2. The bound guards against anything worse creeping in.
    let (max, off) = f32_against_f64(minray::Variant::Listing, minray::HitStrategy::Robust);
    eprintln!("f32 robust, listing: max {max}, {off} of {PIXELS} pixels off by more than 2");
    assert!(
        off * 100 <= PIXELS * 5,
        "listing: {off} pixels off by more than 2"
    );
}

#[test]
fn f32_with_the_original_arithmetic_gets_shadow_acne() {
    // The tests above can fail: the listing's own arithmetic in f32 does. Measured
    // 2026-12-12: card 109914 pixels (42 %) off by more than 2, largest 191; listing 73968
    // (28 %), largest 191.
    for variant in [minray::Variant::Card, minray::Variant::Listing] {
        let (max, off) = f32_against_f64(variant, minray::HitStrategy::Original);
        eprintln!(
            "f32 original, {}: max {max}, {off} pixels off by more than 2",
            variant.name()
        );
        assert!(
            off > 50_000 && max > 150,
            "expected acne, got {off} pixels, max {max}"
        );
    }
}

#[test]
fn correctly_rounded_tan_agrees_with_the_c_library() {
    // The camera's tan is correctly rounded (core/src/exact_tan.rs); the oracle uses the C
    // library's (`f64::tan` here is the platform's, glibc on Linux). glibc's tan is not
    // correctly rounded everywhere: of the 1799 angles 0.1, 0.2, ... 179.9 degrees it
    // returns the other neighbour of the true value at these five, where the true value
    // lies 0.5008 to 0.5102 ULP from glibc's answer (checked with mpmath at 300 bits).
    // Any other disagreement would be a fault of ours.
    const GLIBC_MISROUNDS: [f64; 5] = [22.8, 49.0, 70.1, 104.6, 113.1];
    let mut disagree = Vec::new();
    for tenth in 1..1800 {
        let aov = f64::from(tenth) / 10.0;
        let camera = cardray::minray::Camera::<f64>::new(2, 2, aov).unwrap();
        let c_library = 1.0 / (aov / 114.591_559_026_1).tan();
        if camera.focal_length() != c_library {
            disagree.push(aov);
        }
    }
    let ours: Vec<f64> = disagree
        .iter()
        .copied()
        .filter(|a| !GLIBC_MISROUNDS.contains(a))
        .collect();
    assert!(ours.is_empty(), "disagree at {disagree:?}");
}
