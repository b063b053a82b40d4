//! The playground's WebAssembly module: a minray scene's text read by the command's own
//! readers (so a bad scene gets the command's `file:line` message, word for word) and
//! rendered by the core, a few rows at a time, in any number format and constant set.
//!
//! This crate is the safe Rust side, tested natively against the `cardray` command's bytes
//! and messages; [`exports`] is the page's side, plain `extern "C"` functions over one
//! module-wide state (`examples/web/README.md` says why there is no `wasm-bindgen`).
//!
//! ```
//! use cardray_web::{Choice, Scene};
//! let text = std::fs::read_to_string("../../scenes/minray.h").unwrap();
//! let scene = Scene::parse("minray.h", &text).unwrap();
//! let mut rgba = Vec::new();
//! scene.render_rows(Choice::default(), 0..2, &mut rgba).unwrap();
//! assert_eq!(rgba.len(), 2 * 512 * 4);
//! let bad = text.replace("  0., 6., .5,    1., 1., 1.,   .9,", "  0., 6., .5,    1., 1., 1.,   -1,");
//! assert_eq!(
//!     Scene::parse("minray.h", &bad).unwrap_err(),
//!     "cardray: minray.h:12: sphere 1, radius: -1 is negative"
//! );
//! ```

pub mod exports;

use std::fmt::Display;
use std::ops::Range;
use std::path::Path;

use cardray::output::Difference;
use cardray::{Rgb8, Vec3, minray};
use cardray_host::formats::{Format, HostReal, InFormat, Maths, with_format};
use cardray_host::minray_settings::MinraySettings;
use cardray_host::scene_file::{self, SceneFile};

/// The message the command prints for `error` (`cardray: ` and the error, as its `main`
/// reports every failure).
fn cli_message(error: impl Display) -> String {
    format!("cardray: {error}")
}

/// The constant set: the scene file's own choice (as the command takes it without
/// `--minray-variant`) or one named.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VariantChoice {
    /// The file's constant set, else the listing's: the command's default.
    #[default]
    Scene,
    /// `--minray-variant card` or `listing`.
    Named(minray::Variant),
}

/// How the page renders: the number format (`--real`) and the constant set
/// (`--minray-variant`). Exact maths and the format's default hit strategy, as `cardray
/// render` without `--math` and `--hit-strategy`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Choice {
    /// The number format.
    pub format: Format,
    /// The constant set.
    pub variant: VariantChoice,
}

impl Choice {
    /// The command's choice of `--real f64`, with the file's constant set.
    pub const F64: Self = Self {
        format: Format::F64,
        variant: VariantChoice::Scene,
    };
}

/// How a rendered part of a picture differs from the same part in f64: the pixels that
/// differ in any channel and the largest channel difference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RowsDifference {
    /// Pixels with some channel different from f64's.
    pub pixels_off: u64,
    /// The largest channel difference (0: the same bytes).
    pub max: u8,
}

/// A minray scene read from the page's text, with the line of every number.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    file: SceneFile,
}

impl Scene {
    /// Reads `text` as the file `name`, as `cardray render name` reads it: `.h` a contest
    /// header, `.toml` minray's TOML. `Err` is the command's message for the scene, word for
    /// word (`cardray: minray.h:12: sphere 1, radius: -1 is negative`).
    pub fn parse(name: &str, text: &str) -> Result<Self, String> {
        let path = Path::new(name);
        let extension = path.extension().and_then(|e| e.to_str());
        let file = match extension {
            Some(e) if e.eq_ignore_ascii_case("h") => scene_file::parse_minray_header(path, text),
            Some(e) if e.eq_ignore_ascii_case("toml") => scene_file::parse_toml(path, text),
            // The command's refusal of the name, which comes before reading any file.
            _ => scene_file::load(path),
        };
        file.map(|file| Self { file }).map_err(cli_message)
    }

    /// The picture's width (the file's size).
    pub fn width(&self) -> u32 {
        self.file.width
    }

    /// The picture's height.
    pub fn height(&self) -> u32 {
        self.file.height
    }

    /// The scene as read.
    pub fn file(&self) -> &SceneFile {
        &self.file
    }

    /// The constant set `choice` stands for in this scene.
    pub fn variant(&self, choice: VariantChoice) -> minray::Variant {
        match choice {
            VariantChoice::Scene => self.file.variant.unwrap_or_default(),
            VariantChoice::Named(variant) => variant,
        }
    }

    /// Renders `rows` of the picture as RGBA bytes (alpha 255, as a canvas takes them) onto
    /// the end of `rgba`: the bytes of `cardray render --real F` for those rows. `Err`: the
    /// command's message for a scene the format cannot hold (`rgba` is then unchanged).
    pub fn render_rows(
        &self,
        choice: Choice,
        rows: Range<u32>,
        rgba: &mut Vec<u8>,
    ) -> Result<(), String> {
        let pixels = self.rows_in(choice, rows)?;
        rgba.extend(pixels.iter().flat_map(|p| [p.r, p.g, p.b, 255]));
        Ok(())
    }

    /// The difference view of `rows`: where the picture in `choice` differs from the same
    /// rows in f64, as RGBA onto the end of `rgba`. A pixel equal to f64's shows f64's
    /// pixel at a quarter of its brightness, in grey; a different one is red, brighter the
    /// larger its largest channel difference (95 + 32 per level, full at 5).
    pub fn difference_rows(
        &self,
        choice: Choice,
        rows: Range<u32>,
        rgba: &mut Vec<u8>,
    ) -> Result<RowsDifference, String> {
        let picture = self.rows_in(choice, rows.clone())?;
        let exact = self.rows_in(
            Choice {
                format: Format::F64,
                ..choice
            },
            rows,
        )?;
        let difference = Difference::of(&picture, &exact)
            .ok_or_else(|| cli_message("internal error: rows of two lengths"))?;
        for (p, q) in picture.iter().zip(&exact) {
            let d =
                p.r.abs_diff(q.r)
                    .max(p.g.abs_diff(q.g))
                    .max(p.b.abs_diff(q.b));
            let view = if d == 0 {
                let grey = ((u16::from(q.r) + u16::from(q.g) + u16::from(q.b)) / 12) as u8;
                [grey, grey, grey, 255]
            } else {
                [95u8.saturating_add(d.saturating_mul(32)), 0, 0, 255]
            };
            rgba.extend(view);
        }
        Ok(RowsDifference {
            pixels_off: difference.pixels_off_by_more_than(0),
            max: difference.max(),
        })
    }

    /// Pixel `(x, y)`'s ray tree in `choice`, as `cardray explain NAME X Y --real F
    /// [--minray-variant V]` prints it (its last line `pixel (X, Y) = R G B`). `Err`: the
    /// command's message (a pixel outside the picture, a format that cannot hold the scene).
    pub fn explain(&self, choice: Choice, (x, y): (u32, u32)) -> Result<String, String> {
        let settings = MinraySettings {
            width: self.file.width,
            height: self.file.height,
            depth: self.file.depth,
            variant: self.variant(choice.variant),
            hit_strategy: None,
        };
        cardray_host::explain::minray(&self.file, &settings, (choice.format, Maths::Exact), (x, y))
            .map(|explanation| explanation.text())
            .map_err(cli_message)
    }

    /// Rows `rows` in `choice`, as pixels.
    fn rows_in(&self, choice: Choice, rows: Range<u32>) -> Result<Vec<Rgb8>, String> {
        with_format(
            choice.format,
            Maths::Exact,
            Rows {
                file: &self.file,
                variant: self.variant(choice.variant),
                rows,
            },
        )
    }
}

/// [`Scene::rows_in`] in a number format.
struct Rows<'f> {
    file: &'f SceneFile,
    variant: minray::Variant,
    rows: Range<u32>,
}

impl InFormat for Rows<'_> {
    type Output = Result<Vec<Rgb8>, String>;

    fn call<R: HostReal>(self) -> Self::Output {
        let file = self.file;
        let spheres: Vec<minray::Sphere<R>> =
            file.spheres.iter().map(minray::Sphere::from_f64).collect();
        let scene = minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
        // `cardray render`'s settings without overrides.
        let settings = MinraySettings {
            width: file.width,
            height: file.height,
            depth: file.depth,
            variant: self.variant,
            hit_strategy: None,
        }
        .for_real::<R>();
        // The file's own size and depth were checked when it was read: what is left is the
        // format's refusal of a number, which the file's line names.
        let located = |e: &cardray::SceneError| cli_message(file.locate(e));
        let renderer = minray::Renderer::new(&scene, &settings).map_err(|e| located(&e))?;
        let width = file.width as usize;
        let end = self.rows.end.min(file.height);
        let start = self.rows.start.min(end);
        let mut pixels = vec![Rgb8::new(0, 0, 0); width * (end - start) as usize];
        for (y, row) in (start..end).zip(pixels.chunks_exact_mut(width.max(1))) {
            renderer.render_row(y, row).map_err(|e| located(&e))?;
        }
        Ok(pixels)
    }
}
