//! Golden tests: cardray against things nobody here wrote.
//!
//! - The original program (`minray_oracle.c`): byte-identical, tolerance zero, for the
//!   listing at 512 x 512 and for scenes of our own (odd sizes, other depths and angles of
//!   view), in both constant sets. Zero is the bound because f64 cardray performs the same
//!   IEEE operations in the same order as the C.
//! - Heckbert's own 1987 picture of the contest scene (`test1.ap`), within ±1 per channel:
//!   the 1987 picture was probably truncated rather than rounded (the oracle itself is 1 off
//!   on 1120 of its 3072 channels), so ±1 is the tightest bound the original algorithm meets.
//! - f32 against f64: at most 2 per channel on at least 99.9 % of the pixels. f32 carries
//!   about 7 significant digits where f64 carries 16, so colours differ in their last bits
//!   and a pixel whose ray grazes a silhouette or shadow edge can flip; 2 levels allows the
//!   rounding of the one and the share bounds the other.
//!
//! **Stored and live.** `tests/golden/oracle.txt` keeps the original program's outputs as
//! facts: the SHA-256 of every case's picture and the figures of `test1.ap`. Every run
//! compares cardray's pictures with them, so a clone without `../shared` still tests
//! everything. When `../shared/reference/` is there (or `CARDRAY_SHARED` names a `shared/`
//! folder elsewhere), each case also compiles the oracle with the system C compiler, compares
//! with its picture, and checks that the stored hash is still the oracle's. One line on
//! stderr (`oracle_facts_cover_every_case`) says which was done. `CARDRAY_BLESS=1 cargo test
//! -p cardray-host --test golden` rewrites `oracle.txt` from the live oracle (it needs it).

use std::collections::BTreeSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use cardray::output::Difference;
use cardray::{Real, Rgb8, minray};
use cardray_host::scene_file::{self, SceneFile};
use sha2::{Digest, Sha256};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn work_dir() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("temporary directory"))
        .path()
}

// ---------------------------------------------------------------------------------------
// The live oracle (`../shared/reference/`), when it is there
// ---------------------------------------------------------------------------------------

/// The reference folder (`../shared/reference`, or `$CARDRAY_SHARED/reference`) as a
/// message names it.
fn reference_folder() -> (PathBuf, String) {
    match std::env::var_os("CARDRAY_SHARED") {
        Some(dir) => (
            Path::new(&dir).join("reference"),
            format!("{}/reference", Path::new(&dir).display()),
        ),
        None => (
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference"),
            "../shared/reference".to_owned(),
        ),
    }
}

/// The reference folder and its name, when it holds the oracle.
fn live() -> Option<&'static (PathBuf, String)> {
    static LIVE: OnceLock<Option<(PathBuf, String)>> = OnceLock::new();
    LIVE.get_or_init(|| {
        let found = reference_folder();
        found.0.join("minray_oracle.c").is_file().then_some(found)
    })
    .as_ref()
}

/// Compiles the oracle for `header` and runs it, returning its P6 pixel bytes.
fn oracle(reference: &Path, header: &Path, variant: minray::Variant, size: u32) -> Vec<u8> {
    // A name of its own for every build: tests (and a bless) compile in parallel.
    static BUILDS: AtomicUsize = AtomicUsize::new(0);
    let name = format!(
        "oracle-{}-{}-{size}-{}",
        header.file_stem().unwrap().to_string_lossy(),
        variant.name(),
        BUILDS.fetch_add(1, Ordering::Relaxed)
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
        .arg(reference.join("minray_oracle.c"))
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

/// `test1.ap`'s channel values (`32 32`, then 1024 lines `r g b`), as bytes.
fn test1_ap(reference: &Path) -> Vec<u8> {
    let text = std::fs::read_to_string(reference.join("test1.ap")).unwrap();
    let numbers: Vec<u32> = text
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(&numbers[..2], &[32, 32]);
    numbers[2..]
        .iter()
        .map(|&v| u8::try_from(v).unwrap())
        .collect()
}

// ---------------------------------------------------------------------------------------
// The stored facts (`tests/golden/oracle.txt`)
// ---------------------------------------------------------------------------------------

fn facts_path() -> PathBuf {
    repo().join("tests/golden/oracle.txt")
}

fn blessing() -> bool {
    std::env::var_os("CARDRAY_BLESS").is_some_and(|v| v != "0")
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// What `oracle.txt` says.
#[derive(Debug, Default)]
struct Facts {
    /// (case, size, variant) and the SHA-256 of the oracle's RGB bytes.
    pictures: Vec<((String, u32, String), String)>,
    test1_sha256: String,
    /// How far the oracle's card picture of `minray.h` at 32 is from `test1.ap`.
    test1_max: u8,
    test1_channels_off: u64,
}

impl Facts {
    fn picture(&self, case: &Case) -> &str {
        let key = case.key();
        self.pictures
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, hash)| hash.as_str())
            .unwrap_or_else(|| panic!("{} has no line for {key:?}", facts_path().display()))
    }

    fn parse(text: &str) -> Self {
        let mut facts = Self::default();
        for line in text.lines().map(str::trim) {
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            match line.split_whitespace().collect::<Vec<_>>()[..] {
                ["test1.ap", "sha256", hash] => facts.test1_sha256 = hash.to_owned(),
                ["test1.ap", "max-difference", v] => facts.test1_max = v.parse().unwrap(),
                ["test1.ap", "channels-off", v] => facts.test1_channels_off = v.parse().unwrap(),
                [case, size, variant, hash] => facts.pictures.push((
                    (case.to_owned(), size.parse().unwrap(), variant.to_owned()),
                    hash.to_owned(),
                )),
                _ => panic!("oracle.txt: cannot read {line:?}"),
            }
        }
        facts
    }

    fn render(&self) -> String {
        let mut text = String::from(
            "# The original program's outputs, kept so that `cargo test` needs nothing outside the\n\
             # repository (tests/golden.rs reads this file). Written by\n\
             #   CARDRAY_BLESS=1 cargo test -p cardray-host --test golden\n\
             # from ../shared/reference/ (minray_oracle.c, test1.ap); do not edit by hand.\n\
             #\n\
             # case, size, variant (constant set), SHA-256 of the oracle's picture as RGB bytes\n\
             # (the body of its P6 output)\n",
        );
        for ((case, size, variant), hash) in &self.pictures {
            text.push_str(&format!("{case:<18} {size:>3} {variant:<7} {hash}\n"));
        }
        text.push_str(&format!(
            "#\n# Heckbert's test1.ap (32 x 32): SHA-256 of its 3072 channel values as bytes, and how\n\
             # far the oracle's picture of examples/scenes/minray.h (32, card) is from it\n\
             test1.ap sha256 {}\ntest1.ap max-difference {}\ntest1.ap channels-off {}\n",
            self.test1_sha256, self.test1_max, self.test1_channels_off
        ));
        text
    }
}

/// The stored facts; `None` while blessing (the file is being rewritten).
fn stored() -> Option<&'static Facts> {
    static FACTS: OnceLock<Facts> = OnceLock::new();
    if blessing() {
        return None;
    }
    Some(FACTS.get_or_init(|| {
        let path = facts_path();
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; with ../shared beside the repository, \
                 CARDRAY_BLESS=1 cargo test -p cardray-host --test golden makes it",
                path.display()
            )
        });
        Facts::parse(&text)
    }))
}

// ---------------------------------------------------------------------------------------
// The cases
// ---------------------------------------------------------------------------------------

/// One picture the original program and cardray both make.
#[derive(Debug, Clone)]
struct Case {
    header: PathBuf,
    size: u32,
    variant: minray::Variant,
}

impl Case {
    fn new(header: PathBuf, size: u32, variant: minray::Variant) -> Self {
        Self {
            header,
            size,
            variant,
        }
    }

    fn name(&self) -> String {
        self.header
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned()
    }

    fn key(&self) -> (String, u32, String) {
        (self.name(), self.size, self.variant.name().to_owned())
    }
}

fn minray_h() -> PathBuf {
    repo().join("examples/scenes/minray.h")
}

fn listing_cases() -> Vec<Case> {
    vec![Case::new(minray_h(), 512, minray::Variant::Listing)]
}

fn card_cases() -> Vec<Case> {
    [32, 128]
        .map(|size| Case::new(minray_h(), size, minray::Variant::Card))
        .to_vec()
}

/// Cases whose headers are written into the work folder: made once, as tests run in threads.
fn written(cell: &'static OnceLock<Vec<Case>>, make: fn() -> Vec<Case>) -> Vec<Case> {
    cell.get_or_init(make).clone()
}

/// A scene of our own: a minray header's parameters and spheres (12 numbers each).
struct OwnScene {
    name: &'static str,
    depth: u32,
    size: u32,
    aov: &'static str,
    ambient: [f64; 3],
    spheres: &'static [[f64; 12]],
}

impl OwnScene {
    /// Writes the header into the work folder.
    fn header(&self) -> PathBuf {
        let [r, g, b] = self.ambient;
        let mut text = format!(
            "/* generated by tests/golden.rs */\n#define DEPTH {}\n#define SIZE {}\n#define AOV {}\n#define NSPHERE {}\nAMBIENT = {{{r:?}, {g:?}, {b:?}}};\nSPHERE = {{\n",
            self.depth,
            self.size,
            self.aov,
            self.spheres.len(),
        );
        for s in self.spheres {
            let row: Vec<String> = s.iter().map(|v| format!("{v:?}")).collect();
            text.push_str(&row.join(", "));
            text.push_str(",\n");
        }
        text.push_str("};\n");
        let path = work_dir().join(format!("{}.h", self.name));
        std::fs::write(&path, text).unwrap();
        path
    }
}

const GLASS: [f64; 12] = [0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7];
const LAMP: [f64; 12] = [3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5];

/// Scenes of our own: what they exercise is in each comment.
const OWN_SCENES: [OwnScene; 4] = [
    // Odd size (integer SIZE/2 matters), deep recursion through nested glass.
    OwnScene {
        name: "nested-glass-odd",
        depth: 6,
        size: 37,
        aov: "30",
        ambient: [0.05, 0.03, 0.02],
        spheres: &[
            GLASS,
            [0., 6., 0.5, 0.9, 1., 0.9, 0.5, 0.1, 0.1, 0.8, 0., 1.3],
            [1.5, 9., 1.5, 1., 0.2, 0.2, 1.2, 0.6, 0.4, 0., 0., 1.],
            LAMP,
            [-4., 2., 8., 0.6, 0.7, 1., 2., 0., 0., 0., 0.7, 1.],
        ],
    },
    // Wide angle, primary rays only, a light seen directly, spheres touching.
    OwnScene {
        name: "wide-depth1",
        depth: 1,
        size: 41,
        aov: "78",
        ambient: [0.1, 0.1, 0.1],
        spheres: &[
            [0., 5., 0., 1., 1., 0.2, 1., 0.8, 0.2, 0., 0., 1.],
            [2., 5., 0., 0.2, 1., 1., 1., 0.8, 0.2, 0., 0., 1.],
            [0., 9., 3., 1., 1., 1., 0.5, 0., 0., 0., 1., 1.],
        ],
    },
    // Narrow angle, a mirror pair (multiple bounces), light in front, even size.
    OwnScene {
        name: "mirrors-narrow",
        depth: 5,
        size: 48,
        aov: "15",
        ambient: [0.02, 0.02, 0.04],
        spheres: &[
            [-1.1, 10., 0., 0.9, 0.9, 0.9, 1., 0.05, 0.95, 0., 0., 1.],
            [1.1, 10., 0., 0.9, 0.9, 0.9, 1., 0.05, 0.95, 0., 0., 1.],
            [0., 4., 4., 1., 0.9, 0.7, 0.5, 0., 0., 0., 0.9, 1.],
            [0., 10., -60., 0.4, 0.6, 0.3, 58.5, 0.9, 0.1, 0., 0., 1.],
        ],
    },
    // Total internal reflection in a dense sphere, angle 122 (where tan's last bit differs
    // between maths libraries), camera inside nothing, 1-pixel-odd size.
    OwnScene {
        name: "dense-glass-122",
        depth: 4,
        size: 33,
        aov: "122",
        ambient: [0.03, 0.03, 0.03],
        spheres: &[
            [0., 4., 0., 1., 1., 1., 1.5, 0.05, 0.1, 0.9, 0., 2.4],
            [0., 8., 2., 1., 0.3, 0.3, 1., 0.9, 0.1, 0., 0.2, 1.],
            LAMP,
        ],
    },
];

fn own_cases() -> Vec<Case> {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    written(&CASES, || {
        OWN_SCENES
            .iter()
            .flat_map(|scene| {
                let header = scene.header();
                [minray::Variant::Card, minray::Variant::Listing]
                    .map(|variant| Case::new(header.clone(), scene.size, variant))
            })
            .collect()
    })
}

/// NOTES.md: libm's tan and glibc's differ by one ULP at 64, 76, 78 and 122 degrees. glibc
/// itself is 0.5 ULP off at 22.8, 49, 70.1, 104.6 and 113.1 (see the last test); the
/// pictures still agree, because the focal length's rounding absorbs the last bit.
const AOVS: [&str; 10] = [
    "64", "76", "78", "122", "25.5", "22.8", "49", "70.1", "104.6", "113.1",
];

fn aov_cases() -> Vec<Case> {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    written(&CASES, || {
        let text = std::fs::read_to_string(minray_h()).unwrap();
        AOVS.iter()
            .map(|aov| {
                let changed = text.replace("#define AOV 25", &format!("#define AOV {aov}"));
                let h = work_dir().join(format!("minray-aov-{aov}.h"));
                std::fs::write(&h, changed).unwrap();
                Case::new(h, 64, minray::Variant::Listing)
            })
            .collect()
    })
}

fn all_cases() -> Vec<Case> {
    [listing_cases(), card_cases(), own_cases(), aov_cases()].concat()
}

// ---------------------------------------------------------------------------------------
// cardray's pictures and the comparison
// ---------------------------------------------------------------------------------------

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

/// The byte-identical f64 picture of a case.
fn ours(case: &Case) -> Vec<u8> {
    let file = load(&case.header);
    cardray::<f64>(
        &file,
        case.size,
        case.variant,
        minray::HitStrategy::Original,
    )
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

/// cardray's picture against the stored hash and, when it is there, the live oracle.
fn assert_identical_to_oracle(case: &Case) {
    let ours = ours(case);
    let what = format!("{} at {} ({})", case.name(), case.size, case.variant.name());
    if let Some(facts) = stored() {
        assert_eq!(
            sha256(&ours),
            facts.picture(case),
            "{what}: cardray's picture is not the one oracle.txt records"
        );
    }
    if let Some((reference, _)) = live() {
        let theirs = oracle(reference, &case.header, case.variant, case.size);
        let d = Difference::of_bytes(&ours, &theirs).expect("same size");
        assert!(
            d.channels_off() == 0,
            "{what}: {} channels differ, max {}; first: {}",
            d.channels_off(),
            d.max(),
            first_difference(&ours, &theirs, case.size)
        );
        if let Some(facts) = stored() {
            assert_eq!(
                sha256(&theirs),
                facts.picture(case),
                "{what}: oracle.txt no longer records the oracle's picture; rerun with CARDRAY_BLESS=1"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// The tests
// ---------------------------------------------------------------------------------------

/// Says which references this run used, checks that `oracle.txt` has a line for every case
/// and nothing else, and (with `CARDRAY_BLESS=1`) rewrites it from the live oracle.
#[test]
fn oracle_facts_cover_every_case() {
    let cases = all_cases();
    let line = if blessing() {
        let (reference, shown) = live().unwrap_or_else(|| {
            panic!(
                "CARDRAY_BLESS needs the live oracle: {} not found",
                reference_folder().1
            )
        });
        let pictures = cases
            .iter()
            .map(|c| {
                let theirs = oracle(reference, &c.header, c.variant, c.size);
                (c.key(), sha256(&theirs))
            })
            .collect();
        let test1 = test1_ap(reference);
        let card32 = oracle(reference, &minray_h(), minray::Variant::Card, 32);
        let d = Difference::of_bytes(&card32, &test1).expect("32 x 32");
        let facts = Facts {
            pictures,
            test1_sha256: sha256(&test1),
            test1_max: d.max(),
            test1_channels_off: d.channels_off(),
        };
        std::fs::write(facts_path(), facts.render()).unwrap();
        format!(
            "golden: live oracle from {shown} compiled; tests/golden/oracle.txt rewritten (CARDRAY_BLESS)"
        )
    } else {
        let facts = stored().unwrap();
        let listed: BTreeSet<_> = facts.pictures.iter().map(|(k, _)| k.clone()).collect();
        let expected: BTreeSet<_> = cases.iter().map(Case::key).collect();
        assert_eq!(listed.len(), facts.pictures.len(), "a case listed twice");
        assert_eq!(listed, expected, "oracle.txt and the cases differ");
        match live() {
            Some((_, shown)) => format!(
                "golden: stored oracle hashes checked; live oracle from {shown} also compiled and compared"
            ),
            None => format!(
                "golden: stored oracle hashes checked; {} not found, live oracle skipped",
                reference_folder().1
            ),
        }
    };
    // Straight to stderr, past the test harness's capture, so a plain `cargo test` shows it.
    let _ = writeln!(std::io::stderr(), "{line}");
}

#[test]
fn heckbert_1987_picture_within_one() {
    let case = &card_cases()[0];
    let ours = ours(case);
    // Always: the picture is the oracle's (its hash is stored), whose distance from test1.ap
    // oracle.txt records. The oracle's own figure (NOTES.md): 1120 of 3072 channels are 1
    // off. Matching it exactly says we reproduce the original program, not merely come close
    // to the picture.
    if let Some(facts) = stored() {
        assert_eq!(sha256(&ours), facts.picture(case));
        assert_eq!((facts.test1_max, facts.test1_channels_off), (1, 1120));
    }
    // With ../shared: the same figures measured against test1.ap itself.
    if let Some((reference, _)) = live() {
        let test1 = test1_ap(reference);
        let d = Difference::of_bytes(&ours, &test1).expect("32 x 32");
        assert!(d.max() <= 1, "max difference {}", d.max());
        assert_eq!(d.channels_off(), 1120);
        if let Some(facts) = stored() {
            assert_eq!(sha256(&test1), facts.test1_sha256, "test1.ap changed");
        }
    }
}

#[test]
fn listing_512_is_byte_identical_to_the_original() {
    listing_cases().iter().for_each(assert_identical_to_oracle);
}

#[test]
fn card_constants_match_the_oracle() {
    card_cases().iter().for_each(assert_identical_to_oracle);
}

#[test]
fn own_scenes_are_byte_identical_to_the_original() {
    own_cases().iter().for_each(assert_identical_to_oracle);
}

#[test]
fn angles_of_view_where_maths_libraries_disagree() {
    aov_cases().iter().for_each(assert_identical_to_oracle);
}

/// Pixels of a 512 x 512 picture.
const PIXELS: usize = 512 * 512;

/// The f32 figures for test1's scene at 512 x 512, printed: (largest difference, pixels
/// with any channel off by more than 2).
fn f32_against_f64(variant: minray::Variant, hits: minray::HitStrategy) -> (u8, usize) {
    let file = load(&minray_h());
    let wide = cardray::<f64>(&file, 512, variant, minray::HitStrategy::Original);
    let narrow = cardray::<f32>(&file, 512, variant, hits);
    let d = Difference::of_bytes(&wide, &narrow).expect("same size");
    let (max, off) = (d.max(), d.pixels_off_by_more_than(2) as usize);
    eprintln!(
        "f32 {hits:?}, {}: max {max}, {off} of {PIXELS} pixels off by more than 2",
        variant.name()
    );
    (max, off)
}

#[test]
fn f32_with_robust_hits_stays_within_two_of_f64() {
    // test1's scene (the card's constants): the bound is 99.9 % of pixels within 2.
    // Measured 2026-12-12: 10 of 262144 pixels off by more than 2 (largest 29), all on
    // silhouette and shadow edges.
    let (_, off) = f32_against_f64(minray::Variant::Card, minray::HitStrategy::Robust);
    assert!(
        off * 1000 <= PIXELS,
        "card: {off} pixels off by more than 2"
    );
}

#[test]
fn f32_in_the_listing_constants_is_bounded_by_its_sky() {
    // The listing's sky quirk starts rays ~10000 units away, where whether a sphere behind
    // counts as hit depends on the last bits of numbers near 10000 (ARCHITECTURE.md). That
    // decision differs between f32 and f64 on a few percent of the pixels, in regions seen
    // through two bounces. Measured 2026-12-12: 10129 pixels (3.9 %) off by more than 2 at
    // depth 3; 2581 at depth 2. The bound guards against anything worse creeping in.
    let (_, off) = f32_against_f64(minray::Variant::Listing, minray::HitStrategy::Robust);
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
        assert!(
            off > 50_000 && max > 150,
            "expected acne, got {off} pixels, max {max}"
        );
    }
}

#[test]
fn correctly_rounded_tan_agrees_with_the_c_library() {
    // The camera's tan is correctly rounded (core/src/num/exact_tan.rs); the oracle uses the C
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
