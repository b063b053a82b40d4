//! Scene files of both renderers: minray scenes (a contest header, or TOML without `model`)
//! as a [`SceneFile`], lecture scenes (TOML with `model = "phong"`) as a [`WorldFile`], each
//! with the line of every number for its errors. [`load_any`] reads either, [`load`] minray
//! scenes; `docs/scene-format.md` describes the formats.
//!
//! ```
//! use std::path::Path;
//! use cardray_host::scene_file::parse_toml;
//! let text = "[camera]\naov = 25\n\n[[sphere]]\ncentre = [0, 6, 0.5]\ncolour = [1, 1, 1]\nradius = -1\n";
//! let error = parse_toml(Path::new("scene.toml"), text).unwrap_err();
//! assert_eq!(error.to_string(), "scene.toml:7: sphere 1, radius: -1 is negative");
//! ```

mod line_starts;
mod minray;
mod toml_common;
mod toml_depth;
mod whitted;

use std::fmt;
use std::path::{Path, PathBuf};

use cardray::SceneError;

pub use minray::{SceneFile, parse_minray_header, parse_toml};
pub use whitted::{
    BuildReport, DEFAULT_AOV, DEFAULT_DEPTH, DEFAULT_FOV, DEFAULT_LIGHT_SAMPLES, DEFAULT_MAX_DEPTH,
    DEFAULT_SAMPLES, DEFAULT_SHININESS, DEFAULT_SIZE, DEFAULT_THRESHOLD, MeshArrays, MeshFile,
    NamedMaterial, ObjectSpec, ShapeSpec, StructureReport, WorldData, WorldFile, light_kind,
    parse_world_toml,
};

/// Why a scene file could not be read: the file, the line (1-based) when one is known, and
/// what is wrong. Displays as `path:line: message`, or `path: message` without a line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneFileError {
    /// The file.
    pub path: PathBuf,
    /// The line the problem is on, when it is on one.
    pub line: Option<u32>,
    /// What is wrong, without the location.
    pub message: String,
}

impl SceneFileError {
    fn new(path: &Path, line: Option<u32>, message: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.path.display(), self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

impl std::error::Error for SceneFileError {}

/// The line of the picture side a size error is about, when the error's value is the file's
/// own: `own` are the file's width and height, `lines` their lines.
fn size_line(
    error: &SceneError,
    own: (u32, u32),
    lines: (Option<u32>, Option<u32>),
) -> Option<u32> {
    let (width, height, bad_width) = match *error {
        SceneError::EmptyPicture { width, height } => (width, height, width == 0),
        SceneError::PictureTooLarge { width, height, .. } => {
            (width, height, width > cardray::MAX_SIDE)
        }
        _ => return None,
    };
    if bad_width && width == own.0 {
        lines.0
    } else if !bad_width && height == own.1 {
        lines.1
    } else {
        None
    }
}

/// Reads a minray scene file, choosing the format by extension: `.h` is a minray header,
/// `.toml` a cardray TOML scene. The scene and the file's settings are checked before it is
/// returned. A lecture scene (`model = "phong"`) is refused; [`load_any`] reads both.
pub fn load(path: &Path) -> Result<SceneFile, SceneFileError> {
    let (kind, text) = read(path)?;
    match kind {
        Kind::Header => parse_minray_header(path, &text),
        Kind::Toml => parse_toml(path, &text),
    }
}

/// A scene of either renderer.
// One value per file read, matched at once: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum AnyScene {
    /// A minray scene: a `.h` header, or a TOML file without `model` (or with
    /// `model = "classic"`).
    Minray(SceneFile),
    /// A lecture scene: a TOML file with `model = "phong"`.
    World(WorldFile),
}

/// Reads a scene file of either renderer: `.h` headers and TOML files without a `model` are
/// minray scenes, TOML files with `model = "phong"` lecture scenes. Checked as [`load`]
/// checks.
pub fn load_any(path: &Path) -> Result<AnyScene, SceneFileError> {
    let (kind, text) = read(path)?;
    match kind {
        Kind::Header => parse_minray_header(path, &text).map(AnyScene::Minray),
        Kind::Toml => match toml_common::probe(path, &text)? {
            toml_common::Model::Classic => parse_toml(path, &text).map(AnyScene::Minray),
            toml_common::Model::Phong { .. } => parse_world_toml(path, &text).map(AnyScene::World),
        },
    }
}

/// The two kinds of scene file, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Header,
    Toml,
}

/// The file's kind (by extension) and text.
fn read(path: &Path) -> Result<(Kind, String), SceneFileError> {
    let extension = path.extension().and_then(|e| e.to_str());
    let kind = match extension {
        Some(e) if e.eq_ignore_ascii_case("h") => Kind::Header,
        Some(e) if e.eq_ignore_ascii_case("toml") => Kind::Toml,
        _ => {
            let what = match path.extension() {
                Some(e) => format!("unknown scene file extension `.{}`", e.to_string_lossy()),
                None => "a scene file needs an extension".to_owned(),
            };
            return Err(SceneFileError::new(
                path,
                None,
                format!("{what}: known are `.h` (minray header) and `.toml` (cardray TOML scene)"),
            ));
        }
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneFileError::new(path, None, format!("cannot read the file: {e}")))?;
    Ok((kind, text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_dispatches_by_extension_and_reads_the_examples() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes");
        let h = load(&dir.join("minray.h")).unwrap();
        let t = load(&dir.join("minray.toml")).unwrap();
        assert_eq!(h.spheres, t.spheres);
        assert_eq!(h.path, dir.join("minray.h"));
    }

    #[test]
    fn load_any_reads_both_models_and_load_refuses_lecture_scenes() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes");
        assert!(matches!(
            load_any(&dir.join("minray.h")),
            Ok(AnyScene::Minray(_))
        ));
        assert!(matches!(
            load_any(&dir.join("minray.toml")),
            Ok(AnyScene::Minray(_))
        ));
        let cornell = dir.join("cornell.toml");
        let Ok(AnyScene::World(w)) = load_any(&cornell) else {
            panic!("cornell.toml is a lecture scene");
        };
        assert_eq!(w.path, cornell);
        let e = load(&cornell).unwrap_err();
        assert!(
            e.message
                .starts_with("model: this is a lecture (model = \"phong\") scene"),
            "{e}"
        );
        assert!(e.line.is_some());
    }

    #[test]
    fn load_refuses_unknown_extensions_naming_the_known_ones() {
        let e = load(Path::new("scene.txt")).unwrap_err();
        assert_eq!(e.line, None);
        assert_eq!(
            e.to_string(),
            "scene.txt: unknown scene file extension `.txt`: known are `.h` (minray header) \
             and `.toml` (cardray TOML scene)"
        );
        let e = load(Path::new("scene")).unwrap_err();
        assert!(
            e.message.starts_with("a scene file needs an extension"),
            "{e}"
        );
    }

    #[test]
    fn load_reports_io_errors_without_a_line() {
        let e = load(Path::new("/nonexistent/cardray/scene.toml")).unwrap_err();
        assert_eq!(e.line, None);
        assert!(e.message.starts_with("cannot read the file: "), "{e}");
        assert!(
            e.to_string()
                .starts_with("/nonexistent/cardray/scene.toml: cannot read")
        );
    }

    #[test]
    fn error_display_with_and_without_line() {
        let e = SceneFileError::new(Path::new("a/b.h"), Some(3), "bad");
        assert_eq!(e.to_string(), "a/b.h:3: bad");
        let e = SceneFileError::new(Path::new("a/b.h"), None, "bad");
        assert_eq!(e.to_string(), "a/b.h: bad");
    }
}
