//! A minray contest header, `ray.h`: the C that the original program `#include`s, with
//! `#define DEPTH`, `SIZE`, `AOV` and `NSPHERE`, `AMBIENT = {r, g, b};` and `SPHERE = {...};`
//! (`docs/scene-format.md`, "(a) minray header"). [`lex`] splits it into tokens and reads
//! C constants; here they are parsed, braces inside an initializer ignored.

mod lex;

use std::path::Path;

use cardray::{MAX_DEPTH, MAX_SIDE, Vec3, minray};

use super::{Format, Lines, SceneFile, SphereLines};
use crate::scene_file::SceneFileError;
use lex::{Kind, LineError, Token, c_number, lex};

/// Reads a minray contest header (`ray.h`): `#define DEPTH`, `SIZE`, `AOV` and `NSPHERE`,
/// `AMBIENT = {r, g, b};` and `SPHERE = {...};` with twelve numbers per sphere
/// (`x y z  r g b  radius  kd ks kt kl ir`). `path` is used in messages only.
///
/// The scene and the file's depth, size and angle of view are checked before it is
/// returned; every error names the line it was found on.
pub fn parse_minray_header(path: &Path, text: &str) -> Result<SceneFile, SceneFileError> {
    let fail = |line: u32, message: String| SceneFileError::new(path, Some(line), message);
    let tokens = lex(text).map_err(|(line, message)| fail(line, message))?;
    if tokens.iter().all(|t| t.kind == Kind::Newline) {
        return Err(SceneFileError::new(
            path,
            None,
            "the file is empty: a minray header needs DEPTH, SIZE, AOV, NSPHERE, AMBIENT and \
             SPHERE (docs/scene-format.md)",
        ));
    }
    let parsed = Parser {
        tokens: &tokens,
        at: 0,
        found: Found::default(),
    }
    .run()
    .map_err(|(line, message)| fail(line, message))?;
    let end_line = tokens
        .iter()
        .rev()
        .find(|t| t.kind != Kind::Newline)
        .map_or(1, |t| t.line);
    parsed
        .into_scene(path, end_line)
        .map_err(|(line, message)| fail(line, message))?
        .checked()
}

/// A number read from the file and its line.
#[derive(Clone, Copy, Debug)]
struct At<T> {
    value: T,
    line: u32,
}

/// What the header has defined so far.
#[derive(Debug, Default)]
struct Found {
    depth: Option<At<u32>>,
    size: Option<At<u32>>,
    aov: Option<At<f64>>,
    nsphere: Option<At<u32>>,
    ambient: Option<Vec<At<f64>>>,
    /// The numbers of `SPHERE` and the line of the block's closing brace.
    sphere: Option<(Vec<At<f64>>, u32)>,
}

struct Parser<'t, 'a> {
    tokens: &'t [Token<'a>],
    at: usize,
    found: Found,
}

const DEFINES: &str = "a minray header defines only DEPTH, SIZE, AOV and NSPHERE";
/// How deep braces may nest inside an initializer; real headers nest 2 or 3 deep. The
/// reader recurses once a level, so the limit keeps any file from exhausting the stack.
const MAX_BRACE_DEPTH: usize = 64;
const STATEMENTS: &str =
    "a minray header holds #define lines, `AMBIENT = {r, g, b};` and `SPHERE = {...};`";

impl<'a> Parser<'_, 'a> {
    fn peek(&self) -> Option<Token<'a>> {
        self.tokens.get(self.at).copied()
    }

    fn next(&mut self) -> Option<Token<'a>> {
        let t = self.peek();
        self.at += 1;
        t
    }

    /// The next token that is not an end of line.
    fn next_skipping_newlines(&mut self) -> Option<Token<'a>> {
        while let Some(t) = self.next() {
            if t.kind != Kind::Newline {
                return Some(t);
            }
        }
        None
    }

    fn run(mut self) -> Result<Found, LineError> {
        while let Some(t) = self.next_skipping_newlines() {
            match t.kind {
                Kind::Hash => self.directive(t.line)?,
                Kind::Ident(name @ ("AMBIENT" | "SPHERE")) => self.assignment(name, t.line)?,
                Kind::Ident(name) => {
                    return Err((t.line, format!("unknown statement `{name}`: {STATEMENTS}")));
                }
                other => {
                    return Err((
                        t.line,
                        format!("unexpected {}: {STATEMENTS}", describe(other)),
                    ));
                }
            }
        }
        Ok(self.found)
    }

    /// `# define NAME value` up to the end of the line.
    fn directive(&mut self, line: u32) -> Result<(), LineError> {
        let name = match self.next() {
            None
            | Some(Token {
                kind: Kind::Newline,
                ..
            }) => return Ok(()), // the null directive `#`
            Some(Token {
                kind: Kind::Ident("define"),
                ..
            }) => match self.next() {
                Some(Token {
                    kind: Kind::Ident(name),
                    ..
                }) => name,
                _ => return Err((line, "#define needs a name".to_owned())),
            },
            Some(Token {
                kind: Kind::Ident(other),
                ..
            }) => {
                return Err((
                    line,
                    format!("unsupported directive #{other}: {STATEMENTS}"),
                ));
            }
            Some(t) => return Err((line, format!("unexpected {} after #", describe(t.kind)))),
        };
        if !matches!(name, "DEPTH" | "SIZE" | "AOV" | "NSPHERE") {
            return Err((line, format!("unknown #define {name}: {DEFINES}")));
        }
        let mut value = Vec::new();
        while let Some(t) = self.peek() {
            if t.kind == Kind::Newline {
                break;
            }
            value.push(t);
            self.at += 1;
        }
        let mut rest = value.as_slice();
        let negative = match rest.first().map(|t| t.kind) {
            Some(Kind::Punct(sign @ ('-' | '+'))) => {
                rest = &rest[1..];
                sign == '-'
            }
            _ => false,
        };
        let n = match rest {
            [n] => n,
            [] => return Err((line, format!("#define {name} needs a number"))),
            [_, extra, ..] => {
                return Err((
                    extra.line,
                    format!(
                        "#define {name}: expected a single number, found {} after it",
                        describe(extra.kind)
                    ),
                ));
            }
        };
        let number = signed_number(n, negative, name)?;
        let first = if name == "AOV" {
            let first = self.found.aov.map(|a| a.line);
            if first.is_none() {
                self.found.aov = Some(At {
                    value: number.0,
                    line: n.line,
                });
            }
            first
        } else {
            let whole = whole_number(name, number, n.line)?;
            let slot = match name {
                "DEPTH" => &mut self.found.depth,
                "SIZE" => &mut self.found.size,
                _ => &mut self.found.nsphere,
            };
            let first = slot.map(|a| a.line);
            if first.is_none() {
                *slot = Some(At {
                    value: whole,
                    line: n.line,
                });
            }
            first
        };
        match first {
            Some(first) => Err((
                line,
                format!("{name} is defined twice (first on line {first})"),
            )),
            None => Ok(()),
        }
    }

    /// `NAME = { numbers };`
    fn assignment(&mut self, name: &str, line: u32) -> Result<(), LineError> {
        if let Some(first) = match name {
            "AMBIENT" => self
                .found
                .ambient
                .as_ref()
                .and_then(|a| a.first())
                .map(|a| a.line),
            _ => self.found.sphere.as_ref().map(|s| s.1),
        } {
            return Err((
                line,
                format!("{name} is given twice (first ending on line {first})"),
            ));
        }
        match self.next_skipping_newlines() {
            Some(Token {
                kind: Kind::Punct('='),
                ..
            }) => {}
            t => {
                return Err((
                    t.map_or(line, |t| t.line),
                    format!("expected `=` after {name}, found {}", describe_opt(t)),
                ));
            }
        }
        let open = match self.next_skipping_newlines() {
            Some(
                t @ Token {
                    kind: Kind::Punct('{'),
                    ..
                },
            ) => t,
            t => {
                return Err((
                    t.map_or(line, |t| t.line),
                    format!("expected `{{` after `{name} =`, found {}", describe_opt(t)),
                ));
            }
        };
        let mut numbers = Vec::new();
        let close_line = self.braced(name, open.line, 1, &mut numbers)?;
        match self.next_skipping_newlines() {
            Some(Token {
                kind: Kind::Punct(';'),
                ..
            }) => {}
            t => {
                return Err((
                    t.map_or(close_line, |t| t.line),
                    format!(
                        "expected `;` after the `}}` of {name}, found {}",
                        describe_opt(t)
                    ),
                ));
            }
        }
        if name == "AMBIENT" {
            if numbers.len() != 3 {
                let where_ = numbers.get(3).map_or(close_line, |n| n.line);
                return Err((
                    where_,
                    format!(
                        "AMBIENT has {} number{}; it takes 3 (red, green, blue)",
                        numbers.len(),
                        if numbers.len() == 1 { "" } else { "s" }
                    ),
                ));
            }
            self.found.ambient = Some(numbers);
        } else {
            let (full, left) = (numbers.len() / 12, numbers.len() % 12);
            if left != 0 {
                let where_ = numbers[full * 12].line;
                return Err((
                    where_,
                    format!(
                        "SPHERE has {} numbers; spheres take 12 each ({full} full sphere{} and \
                         {left} left over, from this line)",
                        numbers.len(),
                        if full == 1 { "" } else { "s" }
                    ),
                ));
            }
            self.found.sphere = Some((numbers, close_line));
        }
        Ok(())
    }

    /// The rest of a `{ ... }` whose `{` was just read, `depth` braces deep (the outermost
    /// is 1); returns the line of its `}`.
    fn braced(
        &mut self,
        name: &str,
        open_line: u32,
        depth: usize,
        numbers: &mut Vec<At<f64>>,
    ) -> Result<u32, LineError> {
        let unclosed = || {
            (
                open_line,
                format!("the `{{` of {name} on this line is never closed with `}}`"),
            )
        };
        loop {
            // An item, or the closing brace (also right after a trailing comma).
            let t = self.next_skipping_newlines().ok_or_else(unclosed)?;
            match t.kind {
                Kind::Punct('}') => return Ok(t.line),
                Kind::Punct('{') if depth == MAX_BRACE_DEPTH => {
                    return Err((
                        t.line,
                        format!(
                            "{name}: braces nested more than {MAX_BRACE_DEPTH} deep (a minray \
                             header needs 2 or 3)"
                        ),
                    ));
                }
                Kind::Punct('{') => {
                    self.braced(name, t.line, depth + 1, numbers)?;
                }
                Kind::Punct(sign @ ('-' | '+')) => {
                    let n = self.next_skipping_newlines().ok_or_else(unclosed)?;
                    let value = signed_number(&n, sign == '-', name)?.0;
                    numbers.push(At {
                        value,
                        line: n.line,
                    });
                }
                _ => {
                    let value = signed_number(&t, false, name)?.0;
                    numbers.push(At {
                        value,
                        line: t.line,
                    });
                }
            }
            let t = self.next_skipping_newlines().ok_or_else(unclosed)?;
            match t.kind {
                Kind::Punct(',') => {}
                Kind::Punct('}') => return Ok(t.line),
                other => {
                    return Err((
                        t.line,
                        format!("{name}: expected `,` or `}}`, found {}", describe(other)),
                    ));
                }
            }
        }
    }
}

/// The value of a number token, negated if `negative`; and the integer it is, if it is one.
fn signed_number(
    t: &Token<'_>,
    negative: bool,
    name: &str,
) -> Result<(f64, Option<i128>), LineError> {
    match t.kind {
        Kind::Number(text) => {
            let n = c_number(text).map_err(|m| (t.line, format!("{name}: {m}")))?;
            let sign = if negative { -1.0 } else { 1.0 };
            let integer = n.integer.map(|i| {
                if negative {
                    -i128::from(i)
                } else {
                    i128::from(i)
                }
            });
            Ok((sign * n.value, integer))
        }
        Kind::Ident(word) => Err((
            t.line,
            format!("{name}: not a number: `{word}` (C has no literal for NaN or infinity)"),
        )),
        other => Err((
            t.line,
            format!("{name}: expected a number, found {}", describe(other)),
        )),
    }
}

/// A define that must be a whole number from 0 to `u32::MAX`.
fn whole_number(
    name: &str,
    (value, integer): (f64, Option<i128>),
    line: u32,
) -> Result<u32, LineError> {
    let Some(n) = integer else {
        return Err((line, format!("{name} must be a whole number, not {value}")));
    };
    let limit = match name {
        "DEPTH" => format!(" (the limit is {MAX_DEPTH})"),
        "SIZE" => format!(" (the limit is {MAX_SIDE})"),
        _ => String::new(),
    };
    if n < 0 {
        return Err((line, format!("{name} is {n}; it must be 0 or more")));
    }
    u32::try_from(n).map_err(|_| (line, format!("{name} is {n}, which is too large{limit}")))
}

fn describe(kind: Kind<'_>) -> String {
    match kind {
        Kind::Newline => "the end of the line".to_owned(),
        Kind::Hash => "`#`".to_owned(),
        Kind::Ident(s) | Kind::Number(s) => format!("`{s}`"),
        Kind::Punct(c) => format!("`{c}`"),
    }
}

fn describe_opt(t: Option<Token<'_>>) -> String {
    t.map_or_else(|| "the end of the file".to_owned(), |t| describe(t.kind))
}

impl Found {
    /// The scene, or what is missing (reported on `end_line`, the file's last), or an
    /// NSPHERE mismatch (reported on its line).
    fn into_scene(self, path: &Path, end_line: u32) -> Result<SceneFile, LineError> {
        let missing: Vec<&str> = [
            (self.depth.is_none(), "`#define DEPTH`"),
            (self.size.is_none(), "`#define SIZE`"),
            (self.aov.is_none(), "`#define AOV`"),
            (self.nsphere.is_none(), "`#define NSPHERE`"),
            (self.ambient.is_none(), "`AMBIENT = {r, g, b};`"),
            (self.sphere.is_none(), "`SPHERE = {...};`"),
        ]
        .into_iter()
        .filter_map(|(missing, what)| missing.then_some(what))
        .collect();
        let (Some(depth), Some(size), Some(aov), Some(nsphere), Some(ambient), Some(sphere)) = (
            self.depth,
            self.size,
            self.aov,
            self.nsphere,
            self.ambient,
            self.sphere,
        ) else {
            return Err((
                end_line,
                format!(
                    "the header ends without {}; a minray header needs DEPTH, SIZE, AOV, \
                     NSPHERE, AMBIENT and SPHERE",
                    join_and(&missing)
                ),
            ));
        };
        let (numbers, _) = sphere;
        let count = numbers.len() / 12;
        if usize::try_from(nsphere.value).ok() != Some(count) {
            return Err((
                nsphere.line,
                format!(
                    "NSPHERE is {} but SPHERE holds {count} sphere{}",
                    nsphere.value,
                    if count == 1 { "" } else { "s" }
                ),
            ));
        }
        if count == 0 {
            return Err((
                nsphere.line,
                "NSPHERE is 0: the scene would render as the ambient colour alone (a minray \
                 scene needs at least one sphere)"
                    .to_owned(),
            ));
        }
        let mut spheres = Vec::with_capacity(count);
        let mut sphere_lines = Vec::with_capacity(count);
        for chunk in numbers.chunks_exact(12) {
            let values: [f64; 12] = std::array::from_fn(|i| chunk[i].value);
            spheres.push(minray::Sphere::from_minray(values));
            sphere_lines.push(SphereLines {
                start: Some(chunk[0].line),
                fields: std::array::from_fn(|i| Some(chunk[i].line)),
            });
        }
        Ok(SceneFile {
            path: path.to_path_buf(),
            spheres,
            ambient: Vec3::new(ambient[0].value, ambient[1].value, ambient[2].value),
            aov_degrees: aov.value,
            depth: depth.value,
            width: size.value,
            height: size.value,
            variant: None,
            lines: Lines {
                spheres: sphere_lines,
                ambient: [0, 1, 2].map(|i| Some(ambient[i].line)),
                aov: Some(aov.line),
                depth: Some(depth.line),
                width: Some(size.line),
                height: Some(size.line),
            },
            format: Format::MinrayHeader,
        })
    }
}

/// `a`, `a and b`, `a, b and c`.
fn join_and(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GLASS: [f64; 12] = [0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7];

    fn parse(text: &str) -> Result<SceneFile, SceneFileError> {
        parse_minray_header(Path::new("scene.h"), text)
    }

    fn error(text: &str) -> (Option<u32>, String) {
        let e = parse(text).unwrap_err();
        (e.line, e.message)
    }

    /// A header with one sphere whose numbers are `sphere`.
    fn one_sphere(sphere: &str) -> String {
        format!(
            "#define DEPTH 3\n#define SIZE 32\n#define AOV 25\n#define NSPHERE 1\n\
             AMBIENT = {{.02, .02, .02}};\nSPHERE = {{\n{sphere}\n}};\n"
        )
    }

    #[test]
    fn a_header_with_one_sphere() {
        let s = parse(&one_sphere(
            "0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7",
        ))
        .unwrap();
        assert_eq!(s.spheres, [minray::Sphere::from_minray(GLASS)]);
        assert_eq!(s.ambient, Vec3::new(0.02, 0.02, 0.02));
        assert_eq!((s.depth, s.width, s.height), (3, 32, 32));
        assert_eq!(s.aov_degrees.to_bits(), 25f64.to_bits());
        assert_eq!(s.variant, None);
        assert_eq!(s.path, Path::new("scene.h"));
    }

    #[test]
    fn nested_braces_and_a_trailing_comma_are_ignored() {
        let s = parse(&one_sphere("{{0.,6.,.5},{1.,1.,1.},.9,.05,.2,.85,0.,1.7},")).unwrap();
        assert_eq!(s.spheres, [minray::Sphere::from_minray(GLASS)]);
    }

    #[test]
    fn braces_nest_up_to_the_limit_and_no_deeper() {
        let nested = |depth: usize| {
            format!(
                "{}0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7{}",
                "{".repeat(depth - 1),
                "}".repeat(depth - 1)
            )
        };
        // SPHERE's own brace is the first level.
        let s = parse(&one_sphere(&nested(MAX_BRACE_DEPTH))).unwrap();
        assert_eq!(s.spheres, [minray::Sphere::from_minray(GLASS)]);
        assert_eq!(
            error(&one_sphere(&nested(MAX_BRACE_DEPTH + 1))),
            (
                Some(7),
                "SPHERE: braces nested more than 64 deep (a minray header needs 2 or 3)".to_owned()
            )
        );
        // Far deeper than any stack holds when read recursively: an error, not a crash.
        let text = format!("#define DEPTH 3\nAMBIENT =\n{}", "{".repeat(100_000));
        assert_eq!(
            error(&text),
            (
                Some(3),
                "AMBIENT: braces nested more than 64 deep (a minray header needs 2 or 3)"
                    .to_owned()
            )
        );
    }

    #[test]
    fn comments_may_appear_anywhere() {
        let text = "/* a\n   header */ #define DEPTH /* three */ 3 // bounces\n\
                    #define SIZE 32\n#define AOV 25\n#define NSPHERE 1\n\
                    AMBIENT /* = */ = {.02, // red\n .02, .02};\n\
                    SPHERE = { 0., 6., .5, 1., 1., 1., /* radius */ .9, .05, .2, .85, 0., 1.7 };\n\
                    // the end";
        let s = parse(text).unwrap();
        assert_eq!(s.spheres, [minray::Sphere::from_minray(GLASS)]);
        assert_eq!(s.depth, 3);
        assert_eq!(s.lines.ambient, [Some(6), Some(7), Some(7)]);
    }

    #[test]
    fn c_number_spellings() {
        let s = parse(&one_sphere(
            "+0, 6.f, 5e-1, 1.F, 1L, 1l, .9, 5E-2, 0.2e0, 85e-2f, 0x0, 17e-1L",
        ))
        .unwrap();
        assert_eq!(s.spheres, [minray::Sphere::from_minray(GLASS)]);
    }

    #[test]
    fn negative_numbers_and_the_sign_on_its_own_line() {
        let s = parse(&one_sphere(
            "-3., -6., 15., 1., .8, 1., 7., 0., 0., 0., .6, -\n1.5",
        ))
        .unwrap();
        assert_eq!(s.spheres[0].centre, Vec3::new(-3.0, -6.0, 15.0));
        assert_eq!(s.spheres[0].material.refractive_index, -1.5);
        assert_eq!(s.lines.spheres[0].fields[11], Some(8));
    }

    #[test]
    fn nan_and_inf_are_not_c_numbers() {
        let (line, message) = error(&one_sphere(
            "0., 6., .5, 1., 1., 1., .9,\nnan, .2, .85, 0., 1.7",
        ));
        assert_eq!(line, Some(8));
        assert!(
            message.starts_with("SPHERE: not a number: `nan`"),
            "{message}"
        );
        let (line, message) = error("#define DEPTH 3\n#define AOV inf\n");
        assert_eq!(line, Some(2));
        assert!(message.starts_with("AOV: not a number: `inf`"), "{message}");
    }

    #[test]
    fn overflow_to_infinity_is_an_error_on_its_line() {
        let (line, message) = error(&one_sphere(
            "0., 6., .5,\n1e999, 1., 1., .9, .05, .2, .85, 0., 1.7",
        ));
        assert_eq!(line, Some(8));
        assert_eq!(message, "SPHERE: `1e999` is too large for a double");
    }

    #[test]
    fn leftover_numbers_are_counted() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7,\n1, 2, 3");
        assert_eq!(
            error(&text),
            (
                Some(8),
                "SPHERE has 15 numbers; spheres take 12 each (1 full sphere and 3 left over, \
                 from this line)"
                    .to_owned()
            )
        );
    }

    #[test]
    fn nsphere_must_match_the_count() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7")
            .replace("NSPHERE 1", "NSPHERE 5");
        assert_eq!(
            error(&text),
            (Some(4), "NSPHERE is 5 but SPHERE holds 1 sphere".to_owned())
        );
    }

    #[test]
    fn missing_parts_are_listed_at_the_end() {
        let text = "#define DEPTH 3\n#define AOV 25\nSPHERE = {\n};\n";
        assert_eq!(
            error(text),
            (
                Some(4),
                "the header ends without `#define SIZE`, `#define NSPHERE` and \
                 `AMBIENT = {r, g, b};`; a minray header needs DEPTH, SIZE, AOV, NSPHERE, \
                 AMBIENT and SPHERE"
                    .to_owned()
            )
        );
        assert_eq!(error("#define DEPTH 3\n").0, Some(1));
        assert!(
            error("\n#define AOV 25\n")
                .1
                .starts_with("the header ends without `#define DEPTH`, `#define SIZE`")
        );
    }

    #[test]
    fn zero_spheres_and_empty_files_are_refused() {
        let text = "#define DEPTH 3\n#define SIZE 8\n#define AOV 25\n#define NSPHERE 0\n\
                    AMBIENT = {.1, .1, .1};\nSPHERE = {};\n";
        assert_eq!(
            error(text),
            (
                Some(4),
                "NSPHERE is 0: the scene would render as the ambient colour alone (a minray \
                 scene needs at least one sphere)"
                    .to_owned()
            )
        );
        for empty in ["", "\n\n", "/* nothing */\n// at all\n"] {
            let e = parse(empty).unwrap_err();
            assert_eq!(e.line, None);
            assert!(
                e.to_string()
                    .starts_with("scene.h: the file is empty: a minray header"),
                "{e}"
            );
        }
    }

    #[test]
    fn unknown_defines_and_statements_are_errors_naming_the_line() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7");
        let (line, message) = error(&format!("{text}#define WIDTH 3\n"));
        assert_eq!(line, Some(9));
        assert!(message.starts_with("unknown #define WIDTH: a minray header defines only"));
        let (line, message) = error(&format!("\n#include <math.h>\n{text}"));
        assert_eq!(line, Some(2));
        assert!(
            message.starts_with("unsupported directive #include"),
            "{message}"
        );
        let (line, message) = error(&format!("{text}\nLIGHT = {{1, 2, 3}};\n"));
        assert_eq!(line, Some(10));
        assert!(
            message.starts_with("unknown statement `LIGHT`"),
            "{message}"
        );
    }

    #[test]
    fn defines_must_be_proper_whole_numbers() {
        assert_eq!(
            error("#define DEPTH -1\n"),
            (Some(1), "DEPTH is -1; it must be 0 or more".to_owned())
        );
        assert_eq!(
            error("\n#define SIZE 2.5\n"),
            (Some(2), "SIZE must be a whole number, not 2.5".to_owned())
        );
        assert_eq!(
            error("#define SIZE 5000000000\n"),
            (
                Some(1),
                "SIZE is 5000000000, which is too large (the limit is 65535)".to_owned()
            )
        );
        assert_eq!(
            error("#define SIZE 5 6\n"),
            (
                Some(1),
                "#define SIZE: expected a single number, found `6` after it".to_owned()
            )
        );
        assert_eq!(
            error("#define SIZE\n#define DEPTH 3\n"),
            (Some(1), "#define SIZE needs a number".to_owned())
        );
        assert_eq!(
            error("#define SIZE 5\n#define SIZE 6\n"),
            (
                Some(2),
                "SIZE is defined twice (first on line 1)".to_owned()
            )
        );
    }

    #[test]
    fn a_float_aov_is_accepted() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7");
        let s = parse(&text.replace("AOV 25", "AOV 25.5")).unwrap();
        assert_eq!(s.aov_degrees.to_bits(), 25.5f64.to_bits());
        let s = parse(&text.replace("AOV 25", "AOV 25.")).unwrap();
        assert_eq!(s.aov_degrees.to_bits(), 25f64.to_bits());
    }

    #[test]
    fn setting_errors_point_at_the_define() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7");
        assert_eq!(
            error(&text.replace("SIZE 32", "SIZE 0")),
            (
                Some(2),
                "picture size 0x0: both sides must be at least 1".to_owned()
            )
        );
        assert_eq!(
            error(&text.replace("DEPTH 3", "DEPTH 17")),
            (
                Some(1),
                "depth 17: the recursion depth is limited to 16".to_owned()
            )
        );
        assert_eq!(
            error(&text.replace("AOV 25", "AOV 180")),
            (
                Some(3),
                "angle of view 180: must be strictly between 0 and 180 degrees".to_owned()
            )
        );
        assert_eq!(error(&text.replace("SIZE 32", "SIZE 65536")).0, Some(2));
    }

    #[test]
    fn validation_errors_point_at_the_number() {
        let text = "#define DEPTH 3\n#define SIZE 32\n#define AOV 25\n#define NSPHERE 2\n\
                    AMBIENT = {.02, .02, .02};\nSPHERE = {\n\
                    0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7,\n\
                    0., 6., .5,\n  1., 1., 1.,\n  -1,\n .05, .2, .85, 0., 1.7,\n};\n";
        assert_eq!(
            error(text),
            (Some(10), "sphere 2, radius: -1 is negative".to_owned())
        );
        let text = text
            .replace("-1", "1")
            .replace(".85, 0., 1.7,\n}", ".85, 0., 0,\n}");
        assert_eq!(
            error(&text),
            (
                Some(11),
                "sphere 2, ir: 0 must be positive for a transparent sphere (kt != 0)".to_owned()
            )
        );
    }

    #[test]
    fn syntax_errors_name_the_line() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7");
        assert_eq!(
            error(&text.replace("\n};\n", "\n}\n")),
            (
                Some(8),
                "expected `;` after the `}` of SPHERE, found the end of the file".to_owned()
            )
        );
        assert_eq!(
            error(&text.replace(".9, .05", ".9 .05")),
            (
                Some(7),
                "SPHERE: expected `,` or `}`, found `.05`".to_owned()
            )
        );
        assert_eq!(
            error(&text.replace(".9, .05", ".9,, .05")),
            (Some(7), "SPHERE: expected a number, found `,`".to_owned())
        );
        let (line, message) = error("#define DEPTH 3\nSPHERE = {\n 1, 2,\n");
        assert_eq!(line, Some(2));
        assert_eq!(
            message,
            "the `{` of SPHERE on this line is never closed with `}`"
        );
        let (line, message) = error("#define DEPTH 3\n/* no end\n\n");
        assert_eq!(line, Some(2));
        assert_eq!(message, "this /* comment is never closed with */");
        let (line, message) = error("#define DEPTH 3\nAMBIENT = {1, 2};\n");
        assert_eq!(line, Some(2));
        assert_eq!(
            message,
            "AMBIENT has 2 numbers; it takes 3 (red, green, blue)"
        );
        let (line, message) = error("AMBIENT = {1, 2, 3}; AMBIENT = {1, 2, 3};");
        assert_eq!(line, Some(1));
        assert!(message.starts_with("AMBIENT is given twice"), "{message}");
        let (line, message) = error("\n\u{e9}");
        assert_eq!(line, Some(2));
        assert!(
            message.starts_with("unexpected character `\u{e9}`"),
            "{message}"
        );
    }

    #[test]
    fn line_continuations_and_crlf() {
        let text = one_sphere("0., 6., .5, 1., 1., 1., .9, .05, .2, .85, 0., 1.7")
            .replace("#define AOV 25", "#define AOV \\\n 25")
            .replace('\n', "\r\n");
        let s = parse(&text).unwrap();
        assert_eq!(s.lines.aov, Some(4));
        assert_eq!(s.lines.spheres[0].fields[0], Some(8));
    }
}
