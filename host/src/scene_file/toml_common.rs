//! What the TOML readers of both renderers share: the `format` and `model` probe read before
//! anything else, toml's errors in a scene author's words and places, and byte offsets as
//! lines.

use std::ops::Range;
use std::path::Path;

use cardray::Vec3;
use serde::Deserialize;
use serde::de::IgnoredAny;
use toml::Spanned;

use super::SceneFileError;
use super::line_starts::LineStarts;
use super::toml_depth::{MAX_DEPTH, too_deep};

/// The format number this version reads.
const FORMAT: i64 = 1;

/// Only the format number, read before anything else so that a newer file is refused for
/// its format rather than for a key this version does not know.
#[derive(Deserialize)]
struct Probe {
    format: Option<Spanned<toml::Value>>,
    model: Option<Spanned<toml::Value>>,
}

/// Which renderer a TOML scene is for: its top-level `model` key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Model {
    /// No `model`, or `model = "classic"`: a minray scene (`[[sphere]]`s).
    Classic,
    /// `model = "phong"`: a lecture scene (read by `whitted::parse_world_toml`).
    Phong {
        /// The line of the `model` key.
        line: u32,
    },
}

/// A number, a list of numbers and a list of such lists, each with its place in the file.
pub(super) type Num = Spanned<f64>;
pub(super) type Numbers = Spanned<Vec<Num>>;
pub(super) type NumberRows = Spanned<Vec<Numbers>>;

/// A picture's width and height as the file gives them.
pub(super) type Sides<'a> = (&'a Spanned<u32>, &'a Spanned<u32>);

/// The TOML file being read, for lines and messages, and the numbers both renderers' tables
/// hold (a renderer's own tables are read by methods it adds).
pub(super) struct Reader<'t> {
    pub(super) path: &'t Path,
    lines: LineStarts,
}

/// What each component of a three-number key is called.
const XYZ: [&str; 3] = ["x", "y", "z"];
const RGB: [&str; 3] = ["red", "green", "blue"];

impl<'t> Reader<'t> {
    /// A reader of `text`, found at `path`; its lines are indexed once.
    pub(super) fn new(path: &'t Path, text: &str) -> Self {
        Self {
            path,
            lines: LineStarts::new(text),
        }
    }

    pub(super) fn line<T>(&self, s: &Spanned<T>) -> u32 {
        self.line_at(s.span())
    }

    pub(super) fn line_at(&self, span: Range<usize>) -> u32 {
        self.lines.line(span.start)
    }

    pub(super) fn fail(&self, line: u32, message: String) -> SceneFileError {
        SceneFileError::new(self.path, Some(line), message)
    }

    /// A finite number.
    pub(super) fn number(&self, n: &Num, place: &str) -> Result<f64, SceneFileError> {
        let v = *n.get_ref();
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.fail(self.line(n), format!("{place}: {v} is not a finite number")))
        }
    }

    /// Exactly `N` numbers (or lists), as many as `names` names.
    pub(super) fn counted<'a, T, const N: usize>(
        &self,
        t: &'a Spanned<Vec<T>>,
        place: &str,
        names: [&str; N],
    ) -> Result<&'a [T; N], SceneFileError> {
        let given = t.get_ref();
        <&[T; N]>::try_from(given.as_slice()).map_err(|_| {
            let n = given.len();
            let s = if n == 1 { "" } else { "s" };
            self.fail(
                self.line(t),
                format!(
                    "{place}: {n} number{s} given; it takes {N} ({})",
                    names.join(", ")
                ),
            )
        })
    }

    /// Exactly `N` finite numbers.
    pub(super) fn numbers<const N: usize>(
        &self,
        t: &Numbers,
        place: &str,
        names: [&str; N],
    ) -> Result<[f64; N], SceneFileError> {
        let given = self.counted(t, place, names)?;
        let mut out = [0.0; N];
        for ((o, n), name) in out.iter_mut().zip(given).zip(names) {
            *o = self.number(n, &format!("{place} {name}"))?;
        }
        Ok(out)
    }

    pub(super) fn point(&self, t: &Numbers, place: &str) -> Result<Vec3<f64>, SceneFileError> {
        let [x, y, z] = self.numbers(t, place, XYZ)?;
        Ok(Vec3::new(x, y, z))
    }

    pub(super) fn colour(&self, t: &Numbers, place: &str) -> Result<Vec3<f64>, SceneFileError> {
        let [x, y, z] = self.numbers(t, place, RGB)?;
        Ok(Vec3::new(x, y, z))
    }

    /// A list of points (`[[x, y, z], ...]`).
    pub(super) fn points(
        &self,
        t: &NumberRows,
        place: &str,
    ) -> Result<Vec<Vec3<f64>>, SceneFileError> {
        t.get_ref()
            .iter()
            .enumerate()
            .map(|(i, p)| self.point(p, &format!("{place} {}", i + 1)))
            .collect()
    }

    /// `[render]`'s picture size as the spans of the width and height: `size` (a square
    /// picture) or `width` and `height`, or `None` when the file gives none of them.
    pub(super) fn picture_size<'a>(
        &self,
        size: &'a Option<Spanned<u32>>,
        width: &'a Option<Spanned<u32>>,
        height: &'a Option<Spanned<u32>>,
    ) -> Result<Option<Sides<'a>>, SceneFileError> {
        match (size, width, height) {
            (None, None, None) => Ok(None),
            (Some(size), None, None) => Ok(Some((size, size))),
            (None, Some(width), Some(height)) => Ok(Some((width, height))),
            (Some(_), Some(other), _) | (Some(_), None, Some(other)) => Err(self.fail(
                self.line(other),
                "render: give either size (a square picture) or width and height, not both"
                    .to_owned(),
            )),
            (None, Some(one), None) | (None, None, Some(one)) => {
                let (given, missing) = if width.is_some() {
                    ("width", "height")
                } else {
                    ("height", "width")
                };
                Err(self.fail(
                    self.line(one),
                    format!(
                        "render: {given} is given without {missing} (give both, or size for a \
                         square picture)"
                    ),
                ))
            }
        }
    }
}

/// Reads a TOML scene's `format` and `model` before anything else, so that a newer file is
/// refused for its format, and a file is read by the reader of its model, rather than
/// refused for a key the other reader does not know.
pub(super) fn probe(path: &Path, text: &str) -> Result<Model, SceneFileError> {
    let r = Reader::new(path, text);
    // Before toml reads it: a file nested deep enough recurses through the stack.
    if let Some(offset) = too_deep(text) {
        return Err(r.fail(
            r.line_at(offset..offset),
            format!(
                "nested more than {MAX_DEPTH} levels deep (table headers, dotted keys, arrays \
                 and inline tables together; a scene needs about 5)"
            ),
        ));
    }
    // Every value is read as it comes, so only a syntax error, which names no key, stops it.
    let probe: Probe = toml::from_str(text).map_err(|e| toml_error(path, text, e, &NO_PLACES))?;
    if let Some(format) = probe.format
        && format.get_ref().as_integer() != Some(FORMAT)
    {
        return Err(r.fail(
            r.line(&format),
            format!(
                "format {} is not supported: this cardray reads format {FORMAT}",
                format.get_ref()
            ),
        ));
    }
    match probe.model {
        None => Ok(Model::Classic),
        Some(model) => match model.get_ref().as_str() {
            Some("classic") => Ok(Model::Classic),
            Some("phong") => Ok(Model::Phong {
                line: r.line(&model),
            }),
            _ => Err(r.fail(
                r.line(&model),
                format!(
                    "model: {} is not a model: expected \"classic\" (minray) or \"phong\" (the \
                     lecture's renderer)",
                    model.get_ref()
                ),
            )),
        },
    }
}

/// Whether `text` holds no TOML at all: only blank lines and comments.
pub(super) fn is_blank(text: &str) -> bool {
    text.lines().all(|l| {
        let l = l.trim_start();
        l.is_empty() || l.starts_with('#')
    })
}

/// The offset of the last byte that is not white space (0 for an empty text): where a file
/// cut short ends.
pub(super) fn last_byte(text: &str) -> usize {
    text.trim_end().len().saturating_sub(1)
}

/// How a format names where in it toml found an error.
pub(super) struct Places {
    /// The arrays of tables whose entries an error is numbered in (`sphere 2, centre: ...`).
    pub(super) arrays: &'static [&'static str],
    /// Which entry (1-based) of the array named byte `offset` of `text` is in.
    pub(super) entry_number: fn(text: &str, array: &str, offset: usize) -> Option<usize>,
    /// The top-level keys that, refused as unknown, were written below a table...
    pub(super) top_level: &'static [&'static str],
    /// ... and what the message then adds.
    pub(super) hint: &'static str,
}

/// For errors that cannot be in any table.
const NO_PLACES: Places = Places {
    arrays: &[],
    entry_number: |_, _, _| None,
    top_level: &[],
    hint: "",
};

/// A toml error as a [`SceneFileError`]: its line, and its message in plainer words,
/// prefixed with where in the scene it is (`sphere 2, centre: ...`, `render.depth: ...`).
pub(super) fn toml_error(
    path: &Path,
    text: &str,
    error: toml::de::Error,
    places: &Places,
) -> SceneFileError {
    let span = error.span();
    let line = span.as_ref().map(|s| LineStarts::new(text).line(s.start));
    let mut message = plain_words(error.message().trim_end());
    // toml names neither the key given twice nor the table; its span holds the key.
    if message == "duplicate key"
        && let Some(key) = span.as_ref().and_then(|s| text.get(s.clone()))
    {
        message = format!(
            "duplicate key `{}`: it is given twice in one table",
            key.trim()
        );
    }
    if let Some(keys) = key_path(error) {
        let mut parts = keys.splitn(2, '.');
        let first = parts.next().unwrap_or_default();
        let rest = parts.next();
        let place = match span {
            Some(span) if places.arrays.contains(&first) => {
                match ((places.entry_number)(text, first, span.start), rest) {
                    (Some(n), Some(rest)) => format!("{first} {n}, {rest}"),
                    (Some(n), None) => format!("{first} {n}"),
                    (None, _) => keys.clone(),
                }
            }
            _ => keys.clone(),
        };
        message = format!("{place}: {message}");
    }
    if places
        .top_level
        .iter()
        .any(|k| message.contains(&format!("unknown field `{k}`")))
    {
        message.push_str(places.hint);
    }
    SceneFileError::new(path, line, message)
}

/// Which of `entries` (1-based) byte `offset` is in: the last that starts at or before it.
pub(super) fn entry_at(entries: &[Spanned<IgnoredAny>], offset: usize) -> Option<usize> {
    let count = entries
        .iter()
        .take_while(|s| s.span().start <= offset)
        .count();
    (count > 0).then_some(count)
}

/// The dotted key path toml records for an error (`render.depth`), if any. toml prints it
/// as `in `...`` when the error has no input attached.
fn key_path(mut error: toml::de::Error) -> Option<String> {
    error.set_input(None);
    let shown = error.to_string();
    let last = shown.trim_end().lines().last()?;
    let keys = last.strip_prefix("in `")?.strip_suffix('`')?;
    (!keys.is_empty()).then(|| keys.to_owned())
}

/// serde's wording, with Rust type names replaced by what a scene's author writes.
fn plain_words(message: &str) -> String {
    message
        .replace(
            "expected u32",
            "expected a whole number from 0 to 4294967295",
        )
        .replace("expected f64", "expected a number")
        .replace(
            "cannot recurse further; max recursion depth met",
            "nested too deep (toml reads at most 80 levels)",
        )
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::scene_file::parse_toml;

    #[test]
    fn model_classic_is_a_minray_scene_and_other_models_are_refused() {
        let text = "model = \"classic\"\n[[sphere]]\ncentre = [0, 6, 0]\ncolour = [1, 1, 1]\n\
                    radius = 1\n";
        let t = parse_toml(Path::new("t.toml"), text).unwrap();
        assert_eq!(t.spheres.len(), 1);
        let e = parse_toml(Path::new("t.toml"), "\nmodel = \"pbr\"\n").unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(
            e.message.starts_with("model: \"pbr\" is not a model"),
            "{e}"
        );
    }
}
