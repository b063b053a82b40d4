//! minray scenes: a contest header (`.h`, [`header`]) or a cardray TOML scene (`.toml`,
//! [`toml_scene`]), read into a [`SceneFile`] that remembers the line of every number it read,
//! so that a problem found later (by [`minray::Scene::validate`] or [`minray::Renderer::new`])
//! can be reported as `scene.h:9: sphere 2, radius: -1 is negative`.

mod header;
mod toml_scene;

use std::path::PathBuf;

use cardray::{SceneError, Vec3, minray};

use super::{SceneFileError, size_line};
use crate::formats::{misfit, short_number};
pub use header::parse_minray_header;
pub use toml_scene::parse_toml;

/// A scene read from a file, with the render settings the file gives and the line of every
/// number, for error messages.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFile {
    /// The file the scene was read from (as given to the parser).
    pub path: PathBuf,
    /// The spheres, in file order.
    pub spheres: Vec<minray::Sphere<f64>>,
    /// The ambient colour.
    pub ambient: Vec3<f64>,
    /// Horizontal angle of view in degrees (minray's `AOV`).
    pub aov_degrees: f64,
    /// Recursion depth (minray's `DEPTH`).
    pub depth: u32,
    /// Picture width in pixels (a header's `SIZE`).
    pub width: u32,
    /// Picture height in pixels (a header's `SIZE`).
    pub height: u32,
    /// The constant set the file asks for; headers never name one.
    pub variant: Option<minray::Variant>,
    /// Where each number came from.
    lines: Lines,
    /// Which format the file was in (decides how sphere fields are named in messages).
    format: Format,
}

/// The source line (1-based) of each number of a [`SceneFile`]; `None` where the value is a
/// default the file did not write.
#[derive(Clone, Debug, Default, PartialEq)]
struct Lines {
    /// Per sphere: the line where the sphere starts and the line of each of its 12 numbers,
    /// in [`minray::SPHERE_FIELDS`] order.
    spheres: Vec<SphereLines>,
    /// The ambient colour's components.
    ambient: [Option<u32>; 3],
    aov: Option<u32>,
    depth: Option<u32>,
    width: Option<u32>,
    height: Option<u32>,
}

/// The lines of one sphere.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SphereLines {
    start: Option<u32>,
    fields: [Option<u32>; 12],
}

impl SphereLines {
    /// The line of field `field`, or the sphere's first line when the field was defaulted.
    fn field(&self, field: usize) -> Option<u32> {
        self.fields.get(field).copied().flatten().or(self.start)
    }
}

/// The file format a [`SceneFile`] was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    MinrayHeader,
    Toml,
}

/// How the TOML format names a sphere's numbers, in [`minray::SPHERE_FIELDS`] order.
const TOML_SPHERE_FIELDS: [&str; 12] = [
    "centre x",
    "centre y",
    "centre z",
    "colour red",
    "colour green",
    "colour blue",
    "radius",
    "kd",
    "ks",
    "kt",
    "kl",
    "ir",
];

const AMBIENT_FIELDS: [&str; 3] = ["red", "green", "blue"];

impl SceneFile {
    /// The scene, borrowing the spheres.
    pub fn scene(&self) -> minray::Scene<'_, f64> {
        minray::Scene::new(&self.spheres, self.ambient, self.aov_degrees)
    }

    /// Turns a core [`SceneError`] (from validating [`Self::scene`], or from
    /// [`cardray::minray::Renderer::new`] with any settings) into a [`SceneFileError`] for this file,
    /// pointing at the line of the offending number when it came from the file.
    ///
    /// Picture-size, depth and angle-of-view errors get a line only when the value in the
    /// error is the file's own (a value from the command line has no line).
    pub fn locate(&self, error: &SceneError) -> SceneFileError {
        let (line, message) = match *error {
            SceneError::EmptyPicture { .. } | SceneError::PictureTooLarge { .. } => {
                let own = (self.width, self.height);
                let lines = (self.lines.width, self.lines.height);
                (size_line(error, own, lines), error.to_string())
            }
            SceneError::AngleOfView(aov) => {
                let same = aov.to_bits() == self.aov_degrees.to_bits();
                (self.lines.aov.filter(|_| same), error.to_string())
            }
            SceneError::DepthTooLarge { depth, .. } => (
                self.lines.depth.filter(|_| depth == self.depth),
                error.to_string(),
            ),
            SceneError::NonFiniteAmbient => {
                let a = [self.ambient.x, self.ambient.y, self.ambient.z];
                // Infinite in the file, or (finite there) beyond the render's format.
                let bad = a
                    .iter()
                    .position(|v| !v.is_finite())
                    .or_else(|| a.iter().position(|&v| misfit(v).is_some()));
                match bad {
                    Some(i) => (
                        self.lines.ambient[i],
                        format!("ambient, {}: {}", AMBIENT_FIELDS[i], not_finite(a[i])),
                    ),
                    None => (None, error.to_string()),
                }
            }
            SceneError::NonFinite { sphere, field } => {
                let value = self.spheres.get(sphere).map(|s| sphere_numbers(s)[field]);
                let message = match value {
                    Some(v) => format!(
                        "sphere {}, {}: {}",
                        sphere + 1,
                        self.field_name(field),
                        not_finite(v)
                    ),
                    None => error.to_string(),
                };
                (self.sphere_line(sphere, field), message)
            }
            SceneError::FormatRange {
                format,
                sphere,
                limit,
                value,
                too_small,
            } => {
                let place = format!("sphere {}", sphere + 1);
                if too_small {
                    (
                        self.sphere_line(sphere, 6),
                        format!(
                            "{place}, radius: {} is below {}, the least {format} renders \
                             without self-intersection",
                            short_number(value),
                            short_number(limit)
                        ),
                    )
                } else {
                    let spans = if value.is_finite() {
                        format!("this scene spans {}", short_number(value))
                    } else {
                        "this scene's coordinates exceed the format".to_owned()
                    };
                    (
                        self.lines.spheres.get(sphere).and_then(|s| s.start),
                        format!(
                            "{place}: distances up to {} fit {format} (their squares must \
                             fit); {spans}",
                            short_number(limit)
                        ),
                    )
                }
            }
            SceneError::RadiusTooLarge {
                format,
                sphere,
                radius,
            } => (
                self.sphere_line(sphere, 6),
                format!(
                    "sphere {}, radius: {} is too large: the square of its radius overflows \
                     {format}, so every ray would miss the sphere",
                    sphere + 1,
                    short_number(radius)
                ),
            ),
            SceneError::NegativeRadius { sphere, radius } => (
                self.sphere_line(sphere, 6),
                format!("sphere {}, radius: {radius} is negative", sphere + 1),
            ),
            SceneError::RefractiveIndex { sphere, ior } => (
                self.sphere_line(sphere, 11),
                format!(
                    "sphere {}, ir: {ior} must be positive for a transparent sphere (kt != 0)",
                    sphere + 1
                ),
            ),
            _ => (None, error.to_string()),
        };
        SceneFileError {
            path: self.path.clone(),
            line,
            message,
        }
    }

    fn sphere_line(&self, sphere: usize, field: usize) -> Option<u32> {
        self.lines.spheres.get(sphere).and_then(|s| s.field(field))
    }

    fn field_name(&self, field: usize) -> &'static str {
        let names = match self.format {
            Format::MinrayHeader => &minray::SPHERE_FIELDS,
            Format::Toml => &TOML_SPHERE_FIELDS,
        };
        names.get(field).copied().unwrap_or("?")
    }

    /// Checks the scene and the file's own depth, size and angle of view, as
    /// [`cardray::minray::Renderer::new`] will; every parser ends with this.
    fn checked(self) -> Result<Self, SceneFileError> {
        let settings = minray::Settings {
            width: self.width,
            height: self.height,
            depth: self.depth,
            variant: minray::Variant::Listing,
            hit_strategy: minray::HitStrategy::Original,
        };
        if let Err(e) = minray::Renderer::<f64>::new(&self.scene(), &settings) {
            return Err(self.locate(&e));
        }
        // The hit test squares the centre's distance from the eye (the origin; the core
        // checks the radius): an overflow makes every ray miss, so the sphere would vanish.
        for (i, s) in self.spheres.iter().enumerate() {
            if s.centre.dot(s.centre).is_finite() {
                continue;
            }
            // The distance without overflowing on the way.
            let value = short_number(s.centre.x.hypot(s.centre.y).hypot(s.centre.z));
            return Err(SceneFileError {
                path: self.path.clone(),
                line: self.sphere_line(i, 0),
                message: format!(
                    "sphere {}, centre: {value} is too large: the square of its distance from \
                     the eye overflows f64, so every ray would miss the sphere",
                    i + 1,
                ),
            });
        }
        Ok(self)
    }
}

/// What is wrong with a number a format refused as not finite: infinite or NaN in the
/// file, or finite there and beyond the format's range.
fn not_finite(v: f64) -> String {
    misfit(v).unwrap_or_else(|| format!("{v} is not a finite number"))
}

/// A sphere's twelve numbers in [`minray::SPHERE_FIELDS`] order.
fn sphere_numbers(s: &minray::Sphere<f64>) -> [f64; 12] {
    s.to_minray()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    const HEADER: &str = include_str!("../../../../examples/scenes/minray.h");
    const TOML: &str = include_str!("../../../../examples/scenes/minray.toml");

    #[test]
    fn minray_h_and_minray_toml_describe_the_same_scene() {
        let h = parse_minray_header(Path::new("minray.h"), HEADER).unwrap();
        let t = parse_toml(Path::new("minray.toml"), TOML).unwrap();
        assert_eq!(h.spheres, t.spheres);
        assert_eq!(h.ambient, t.ambient);
        assert_eq!(h.aov_degrees.to_bits(), t.aov_degrees.to_bits());
        assert_eq!((h.depth, h.width, h.height), (t.depth, t.width, t.height));
        assert_eq!((h.depth, h.width, h.height), (3, 512, 512));
        assert_eq!(h.spheres.len(), 5);
        assert_eq!(h.variant, None);
    }

    #[test]
    fn locate_gives_lines_only_for_the_files_own_settings() {
        let h = parse_minray_header(Path::new("minray.h"), HEADER).unwrap();
        let settings = |width, height, depth| minray::Settings {
            width,
            height,
            depth,
            variant: minray::Variant::Card,
            hit_strategy: minray::HitStrategy::Original,
        };
        let scene = h.scene();
        // A command-line size of 0 is not the file's fault.
        let e = minray::Renderer::new(&scene, &settings(0, 0, 3)).unwrap_err();
        let located = h.locate(&e);
        assert_eq!(located.line, None);
        assert_eq!(
            located.to_string(),
            "minray.h: picture size 0x0: both sides must be at least 1"
        );
        let e = minray::Renderer::new(&scene, &settings(512, 512, 99)).unwrap_err();
        assert_eq!(h.locate(&e).line, None);
        // Errors carrying the file's own values point at the file.
        let e = SceneError::DepthTooLarge { depth: 3, max: 16 };
        assert_eq!(h.locate(&e).line, Some(6));
        let e = SceneError::AngleOfView(25.0);
        assert_eq!(h.locate(&e).line, Some(8));
        let e = SceneError::PictureTooLarge {
            width: 512,
            height: 70000,
            max: cardray::MAX_SIDE,
        };
        assert_eq!(h.locate(&e).line, None);
        let e = SceneError::RowBufferTooShort { width: 512, len: 3 };
        assert_eq!(h.locate(&e).line, None);
    }

    #[test]
    fn locate_names_the_sphere_field_in_the_files_own_terms() {
        let mut h = parse_minray_header(Path::new("minray.h"), HEADER).unwrap();
        h.spheres[2].centre.y = f64::NAN;
        let e = h.scene().validate().unwrap_err();
        let located = h.locate(&e);
        assert_eq!(
            located.to_string(),
            "minray.h:14: sphere 3, y: NaN is not a finite number"
        );
        let mut t = parse_toml(Path::new("minray.toml"), TOML).unwrap();
        t.spheres[2].centre.y = f64::NAN;
        let e = t.scene().validate().unwrap_err();
        assert!(
            t.locate(&e)
                .message
                .starts_with("sphere 3, centre y: NaN is not a finite number"),
            "{}",
            t.locate(&e)
        );
    }
}
