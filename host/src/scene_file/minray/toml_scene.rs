//! minray scenes in cardray's TOML, format 1 (`docs/scene-format.md`, "(b) TOML scene"):
//! top-level `format` and `ambient`, `[render]` (`size` or `width`/`height`, `depth`,
//! `variant`), `[camera] aov` and `[[sphere]]` tables. Every table refuses keys it does not
//! know, so a typo is an error, not a silent default.

use std::path::Path;

use cardray::{Vec3, minray};
use serde::Deserialize;
use serde::de::IgnoredAny;
use toml::Spanned;

use super::{Format, Lines, SceneFile, SphereLines};
use crate::scene_file::SceneFileError;
use crate::scene_file::toml_common::{
    Model, Num, Numbers, Places, Reader, entry_at, is_blank, last_byte, probe, toml_error,
};

/// `[render] size` when neither it nor `width`/`height` is given (the listing's `SIZE`).
const DEFAULT_SIZE: u32 = 512;
/// `[render] depth` when not given (the listing's `DEPTH`).
const DEFAULT_DEPTH: u32 = 3;
/// `[camera] aov` when not given (the listing's `AOV`).
const DEFAULT_AOV: f64 = 25.0;

/// Only where each `[[sphere]]` is, to number the sphere an error is in.
#[derive(Deserialize)]
struct SphereSpans {
    #[serde(default)]
    sphere: Vec<Spanned<IgnoredAny>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Document {
    /// Checked by `toml_common::probe`.
    #[serde(rename = "format")]
    _format: Option<IgnoredAny>,
    /// Checked by `toml_common::probe`.
    #[serde(rename = "model")]
    _model: Option<IgnoredAny>,
    ambient: Option<Numbers>,
    render: Option<Render>,
    camera: Option<Camera>,
    #[serde(default)]
    sphere: Vec<Spanned<SphereTable>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Render {
    size: Option<Spanned<u32>>,
    width: Option<Spanned<u32>>,
    height: Option<Spanned<u32>>,
    depth: Option<Spanned<u32>>,
    variant: Option<VariantName>,
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum VariantName {
    Card,
    Listing,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Camera {
    aov: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereTable {
    #[serde(alias = "center")]
    centre: Numbers,
    #[serde(alias = "color")]
    colour: Numbers,
    radius: Num,
    kd: Option<Num>,
    ks: Option<Num>,
    kt: Option<Num>,
    kl: Option<Num>,
    ir: Option<Num>,
}

/// Reads a cardray TOML scene (format 1; see `docs/scene-format.md`). `path` is used in
/// messages only.
///
/// The scene and the file's depth, size and angle of view are checked before it is
/// returned; every error the file causes names its line.
pub fn parse_toml(path: &Path, text: &str) -> Result<SceneFile, SceneFileError> {
    let r = Reader::new(path, text);
    if let Model::Phong { line } = probe(path, text)? {
        return Err(r.fail(
            line,
            "model: this is a lecture (model = \"phong\") scene; only minray scenes (no model, \
             or model = \"classic\") are read here"
                .to_owned(),
        ));
    }
    if is_blank(text) {
        return Err(SceneFileError::new(
            path,
            None,
            "the file is empty: a minray TOML scene needs at least one [[sphere]] \
             (docs/scene-format.md)",
        ));
    }
    let doc: Document = toml::from_str(text).map_err(|e| toml_error(path, text, e, &PLACES))?;

    let number = |n: &Num| (*n.get_ref(), Some(r.line(n)));
    let three = |t: &Numbers, place: &str, names| {
        r.counted(t, place, names)
            .map(|[x, y, z]| [number(x), number(y), number(z)])
    };
    let mut lines = Lines::default();

    let ambient = match &doc.ambient {
        Some(a) => {
            let [red, green, blue] = three(a, "ambient", ["red", "green", "blue"])?;
            lines.ambient = [red.1, green.1, blue.1];
            Vec3::new(red.0, green.0, blue.0)
        }
        None => Vec3::new(0.0, 0.0, 0.0),
    };

    let render = doc.render.as_ref();
    let picture = match render {
        Some(t) => r.picture_size(&t.size, &t.width, &t.height)?,
        None => None,
    };
    let (width, height) = (picture.map(|p| p.0), picture.map(|p| p.1));
    lines.width = width.map(|w| r.line(w));
    lines.height = height.map(|h| r.line(h));
    let depth = render.and_then(|t| t.depth.as_ref());
    lines.depth = depth.map(|d| r.line(d));
    let aov = doc.camera.as_ref().and_then(|c| c.aov.as_ref());
    lines.aov = aov.map(|a| r.line(a));
    let variant = render.and_then(|t| t.variant).map(|v| match v {
        VariantName::Card => minray::Variant::Card,
        VariantName::Listing => minray::Variant::Listing,
    });

    let mut spheres = Vec::with_capacity(doc.sphere.len());
    for (i, table) in doc.sphere.iter().enumerate() {
        let s = table.get_ref();
        let optional = |v: &Option<Num>, default| v.as_ref().map_or((default, None), number);
        let centre = three(
            &s.centre,
            &format!("sphere {}, centre", i + 1),
            ["x", "y", "z"],
        )?;
        let colour = three(
            &s.colour,
            &format!("sphere {}, colour", i + 1),
            ["red", "green", "blue"],
        )?;
        let numbers: [(f64, Option<u32>); 12] = [
            centre[0],
            centre[1],
            centre[2],
            colour[0],
            colour[1],
            colour[2],
            number(&s.radius),
            optional(&s.kd, 0.0),
            optional(&s.ks, 0.0),
            optional(&s.kt, 0.0),
            optional(&s.kl, 0.0),
            optional(&s.ir, 1.0),
        ];
        spheres.push(minray::Sphere::from_minray(numbers.map(|n| n.0)));
        lines.spheres.push(SphereLines {
            start: Some(r.line(table)),
            fields: numbers.map(|n| n.1),
        });
    }

    let file = SceneFile {
        path: path.to_path_buf(),
        spheres,
        ambient,
        aov_degrees: aov.map_or(DEFAULT_AOV, |a| *a.get_ref()),
        depth: depth.map_or(DEFAULT_DEPTH, |d| *d.get_ref()),
        width: width.map_or(DEFAULT_SIZE, |w| *w.get_ref()),
        height: height.map_or(DEFAULT_SIZE, |h| *h.get_ref()),
        variant,
        lines,
        format: Format::Toml,
    }
    .checked()?;
    if file.spheres.is_empty() {
        return Err(r.fail(
            r.line_at(last_byte(text)..text.len()),
            "the scene has no [[sphere]]: it would render as the ambient colour alone (is the \
             file cut short?)"
                .to_owned(),
        ));
    }
    Ok(file)
}

/// How errors in this format are placed: in the `[[sphere]]` they are in, with a hint for
/// top-level keys written below a table.
const PLACES: Places = Places {
    arrays: &["sphere"],
    entry_number: sphere_number,
    top_level: &["ambient", "format"],
    hint: " (top-level keys such as ambient and format must come before the first [table])",
};

/// Which `[[sphere]]` (1-based) byte `offset` is in.
fn sphere_number(text: &str, _array: &str, offset: usize) -> Option<usize> {
    let spans: SphereSpans = toml::from_str(text).ok()?;
    entry_at(&spans.sphere, offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> (Option<u32>, String) {
        let e = parse_toml(Path::new("t.toml"), text).unwrap_err();
        (e.line, e.message)
    }

    const SPHERE: &str = "[[sphere]]\ncentre = [0, 6, 0.5]\ncolour = [1, 1, 1]\nradius = 0.9\n";

    #[test]
    fn a_sphere_alone_gets_the_defaults() {
        let s = parse_toml(Path::new("t.toml"), SPHERE).unwrap();
        assert_eq!(
            s.spheres,
            [minray::Sphere::from_minray([
                0., 6., 0.5, 1., 1., 1., 0.9, 0., 0., 0., 0., 1.
            ])]
        );
        assert_eq!(s.ambient, Vec3::new(0.0, 0.0, 0.0));
        assert_eq!((s.width, s.height, s.depth), (512, 512, 3));
        assert_eq!(s.aov_degrees.to_bits(), 25f64.to_bits());
        assert_eq!(s.variant, None);
    }

    #[test]
    fn empty_files_and_scenes_without_spheres_are_refused() {
        for empty in ["", "\n  \n", "# a comment\n\n   # another\n"] {
            let e = parse_toml(Path::new("t.toml"), empty).unwrap_err();
            assert_eq!(
                e.to_string(),
                "t.toml: the file is empty: a minray TOML scene needs at least one [[sphere]] \
                 (docs/scene-format.md)"
            );
        }
        // Cut short before its spheres: refused at its last line.
        assert_eq!(
            error("[render]\nsize = 64\ndepth = 3\n\n"),
            (
                Some(3),
                "the scene has no [[sphere]]: it would render as the ambient colour alone (is \
                 the file cut short?)"
                    .to_owned()
            )
        );
        assert_eq!(error("model = \"classic\"").0, Some(1));
    }

    #[test]
    fn every_key_is_read() {
        let text = "format = 1\nambient = [0.1, 0.2, 0.3]\n[render]\nwidth = 40\nheight = 30\n\
                    depth = 5\nvariant = \"card\"\n[camera]\naov = 40.5\n\
                    [[sphere]]\ncenter = [1, 2, 3]\ncolor = [0.5, 0.6, 0.7]\nradius = 2\n\
                    kd = 0.1\nks = 0.2\nkt = 0.3\nkl = 0.4\nir = 1.5\n";
        let s = parse_toml(Path::new("t.toml"), text).unwrap();
        assert_eq!(
            s.spheres,
            [minray::Sphere::from_minray([
                1., 2., 3., 0.5, 0.6, 0.7, 2., 0.1, 0.2, 0.3, 0.4, 1.5
            ])]
        );
        assert_eq!(s.ambient, Vec3::new(0.1, 0.2, 0.3));
        assert_eq!((s.width, s.height, s.depth), (40, 30, 5));
        assert_eq!(s.aov_degrees.to_bits(), 40.5f64.to_bits());
        assert_eq!(s.variant, Some(minray::Variant::Card));
        let text = format!("[render]\nvariant = \"listing\"\n{SPHERE}");
        let s = parse_toml(Path::new("t.toml"), &text).unwrap();
        assert_eq!(s.variant, Some(minray::Variant::Listing));
    }

    #[test]
    fn unknown_keys_are_errors_naming_line_and_key() {
        let text = format!("{SPHERE}kq = 0.5\n");
        assert_eq!(
            error(&text),
            (
                Some(5),
                "sphere 1: unknown field `kq`, expected one of `center`, `centre`, `color`, \
                 `colour`, `radius`, `kd`, `ks`, `kt`, `kl`, `ir`"
                    .to_owned()
            )
        );
        let (line, message) = error("[render]\nsize = 4\nsamples = 8\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("render: unknown field `samples`"),
            "{message}"
        );
        let (line, message) = error("format = 1\n\n[lights]\n");
        assert_eq!(line, Some(3));
        assert!(message.starts_with("unknown field `lights`"), "{message}");
    }

    #[test]
    fn ambient_after_a_table_gets_a_hint() {
        let (line, message) = error("[camera]\naov = 25\nambient = [0.1, 0.1, 0.1]\n");
        assert_eq!(line, Some(3));
        assert!(
            message.contains("must come before the first [table]"),
            "{message}"
        );
    }

    #[test]
    fn missing_radius_names_the_sphere_and_its_line() {
        let text = format!("{SPHERE}\n[[sphere]]\ncentre = [1, 2, 3]\ncolour = [1, 1, 1]\n");
        assert_eq!(
            error(&text),
            (Some(6), "sphere 2: missing field `radius`".to_owned())
        );
    }

    #[test]
    fn wrong_array_length_names_line_and_field() {
        let text = "[[sphere]]\ncolour = [1, 1, 1]\nradius = 1\ncentre = [1, 2]\n";
        assert_eq!(
            error(text),
            (
                Some(4),
                "sphere 1, centre: 2 numbers given; it takes 3 (x, y, z)".to_owned()
            )
        );
        assert_eq!(
            error("ambient = [0.1, 0.1, 0.1, 0.1]\n"),
            (
                Some(1),
                "ambient: 4 numbers given; it takes 3 (red, green, blue)".to_owned()
            )
        );
    }

    #[test]
    fn wrong_types_name_the_key() {
        assert_eq!(
            error("[render]\ndepth = -1\n"),
            (
                Some(2),
                "render.depth: invalid value: integer `-1`, expected a whole number from 0 to \
                 4294967295"
                    .to_owned()
            )
        );
        assert_eq!(
            error("\n[camera]\naov = \"wide\"\n"),
            (
                Some(3),
                "camera.aov: invalid type: string \"wide\", expected a number".to_owned()
            )
        );
        assert_eq!(
            error("[render]\nvariant = \"heckbert\"\n"),
            (
                Some(2),
                "render.variant: unknown variant `heckbert`, expected `card` or `listing`"
                    .to_owned()
            )
        );
    }

    #[test]
    fn syntax_errors_have_a_line() {
        let (line, message) = error("format = 1\n\nx = = 3\n");
        assert_eq!(line, Some(3));
        assert!(message.contains('='), "{message}");
    }

    #[test]
    fn other_formats_are_refused_before_their_keys() {
        assert_eq!(
            error("# a newer file\nformat = 2\n[[light]]\n"),
            (
                Some(2),
                "format 2 is not supported: this cardray reads format 1".to_owned()
            )
        );
        assert_eq!(error("format = \"1\"\n").0, Some(1));
    }

    #[test]
    fn both_spellings_of_a_key_are_an_error() {
        let text = format!("{SPHERE}center = [1, 1, 1]\n");
        let (line, message) = error(&text);
        assert_eq!(line, Some(1));
        assert!(message.contains("duplicate field `centre`"), "{message}");
    }

    #[test]
    fn size_conflicts_are_errors_on_their_line() {
        assert_eq!(
            error("[render]\nsize = 8\nwidth = 8\n"),
            (
                Some(3),
                "render: give either size (a square picture) or width and height, not both"
                    .to_owned()
            )
        );
        let (line, message) = error("[render]\n\nheight = 8\n");
        assert_eq!(line, Some(3));
        assert!(
            message.starts_with("render: height is given without width"),
            "{message}"
        );
    }

    #[test]
    fn validation_errors_point_at_the_number() {
        let text =
            format!("{SPHERE}\n[[sphere]]\ncentre = [1, 2, 3]\ncolour = [1, 1, 1]\nradius = -1\n");
        assert_eq!(
            error(&text),
            (Some(9), "sphere 2, radius: -1 is negative".to_owned())
        );
        let text =
            "[[sphere]]\ncentre = [\n  1,\n  nan,\n  3,\n]\ncolour = [1, 1, 1]\nradius = 1\n";
        assert_eq!(
            error(text),
            (
                Some(4),
                "sphere 1, centre y: NaN is not a finite number".to_owned()
            )
        );
        let text = format!("{SPHERE}kt = 0.5\nir = 0\n");
        assert_eq!(
            error(&text),
            (
                Some(6),
                "sphere 1, ir: 0 must be positive for a transparent sphere (kt != 0)".to_owned()
            )
        );
        assert_eq!(
            error("ambient = [0.1, inf, 0.1]\n"),
            (
                Some(1),
                "ambient, green: inf is not a finite number".to_owned()
            )
        );
    }

    #[test]
    fn setting_errors_point_at_the_setting() {
        assert_eq!(
            error("[render]\nsize = 0\n"),
            (
                Some(2),
                "picture size 0x0: both sides must be at least 1".to_owned()
            )
        );
        assert_eq!(error("[render]\nwidth = 8\nheight = 70000\n").0, Some(3));
        assert_eq!(
            error("[render]\ndepth = 17\n"),
            (
                Some(2),
                "depth 17: the recursion depth is limited to 16".to_owned()
            )
        );
        assert_eq!(
            error("[camera]\naov = 180\n"),
            (
                Some(2),
                "angle of view 180: must be strictly between 0 and 180 degrees".to_owned()
            )
        );
    }
}
