//! The project's one Wavefront OBJ reader: `shape = "mesh"` in lecture scenes and
//! `cardray bench-rays` both load through [`load`].
//!
//! `tobj` parses (faces triangulated as fans, one index per vertex so normals line up with
//! positions, every `o`/`g` group merged into one mesh). It reports no line numbers, so when
//! something is wrong a light scan of the text finds the offending line ([`ObjError`]).
//! Triangles of zero area are skipped and counted, not refused: real scans have a few.

use std::fmt;
use std::path::{Path, PathBuf};

use cardray::Vec3;

/// A triangle mesh read from an OBJ file, in `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshFile {
    /// The OBJ file, as it was opened.
    pub source: PathBuf,
    /// Whether the mesh is shaded smoothly (then `normals` holds one per position).
    pub smooth: bool,
    /// The vertices.
    pub positions: Vec<Vec3<f64>>,
    /// One normal per vertex when smooth, else empty.
    pub normals: Vec<Vec3<f64>>,
    /// The triangles kept (non-zero area), three indices into `positions` each.
    pub triangles: Vec<[u32; 3]>,
    /// Triangles of zero area left out.
    pub skipped: usize,
}

impl MeshFile {
    /// Triangles the file gave (kept and skipped).
    pub fn file_triangles(&self) -> usize {
        self.triangles.len() + self.skipped
    }
}

/// What is wrong with an OBJ file: `path:line: message` (the line when one is to blame).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjError {
    /// The OBJ file.
    pub path: PathBuf,
    /// The line at fault, 1-based.
    pub line: Option<u32>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ObjError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.path.display(), self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

impl std::error::Error for ObjError {}

/// Reads the OBJ file `path`. `smooth`: vertex normals from the file when it gives a
/// usable one (finite, non-zero) for every vertex, else area-weighted sums of the faces'
/// normals.
pub fn load(path: &Path, smooth: bool) -> Result<MeshFile, ObjError> {
    let fail = |line: Option<u32>, message: String| ObjError {
        path: path.to_path_buf(),
        line,
        message,
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| fail(None, format!("cannot read the OBJ file: {e}")))?;
    parse(path, &text, smooth)
}

/// [`load`] of text already read; `path` names it in messages.
pub fn parse(path: &Path, text: &str, smooth: bool) -> Result<MeshFile, ObjError> {
    let fail = |line: Option<u32>, message: String| ObjError {
        path: path.to_path_buf(),
        line,
        message,
    };
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: false,
        ignore_lines: false,
    };
    // Materials are not read: a `mtllib` line is ignored.
    let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| {
        let (line, message) = scan(text, e);
        fail(line, message)
    })?;

    let mut positions: Vec<Vec3<f64>> = Vec::new();
    let mut file_normals: Vec<Vec3<f64>> = Vec::new();
    let mut normals_complete = true;
    let mut faces: Vec<[u32; 3]> = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let base = positions.len();
        let three = |v: &[f64]| Vec3::new(v[0], v[1], v[2]);
        positions.extend(m.positions.chunks_exact(3).map(three));
        if m.normals.len() == m.positions.len() {
            file_normals.extend(m.normals.chunks_exact(3).map(three));
        } else {
            normals_complete = false;
        }
        for t in m.indices.chunks_exact(3) {
            let index = |i: u32| u32::try_from(base + i as usize);
            match (index(t[0]), index(t[1]), index(t[2])) {
                (Ok(a), Ok(b), Ok(c)) => faces.push([a, b, c]),
                _ => return Err(fail(None, "more vertices than a u32 index holds".into())),
            }
        }
    }
    if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
        let line = nth_line_starting(text, "v", bad);
        return Err(fail(
            line.map(|(l, _)| l),
            format!(
                "vertex {} is not finite{}",
                bad + 1,
                line.map_or(String::new(), |(_, t)| format!(": `{}`", t.trim()))
            ),
        ));
    }

    let total = faces.len();
    let normal_of = |[a, b, c]: [u32; 3]| {
        let p = |i: u32| positions[i as usize];
        (p(b) - p(a)).cross(p(c) - p(a))
    };
    let triangles: Vec<[u32; 3]> = faces
        .into_iter()
        .filter(|&t| normal_of(t) != Vec3::ZERO)
        .collect();
    let skipped = total - triangles.len();
    if skipped > 0
        && let Some((line, n)) = short_face(text)
    {
        return Err(fail(
            Some(line),
            format!("a face with {n} vertices; a face needs at least 3"),
        ));
    }
    if triangles.is_empty() {
        let message = if total == 0 {
            "no faces: a mesh needs at least one triangle (`f a b c`)".to_owned()
        } else {
            format!("no usable triangle: all {total} have zero area")
        };
        return Err(fail(None, message));
    }

    let normals = if !smooth {
        Vec::new()
    } else if normals_complete
        && file_normals.len() == positions.len()
        && file_normals
            .iter()
            .all(|n| n.is_finite() && *n != Vec3::ZERO)
    {
        file_normals
    } else {
        area_weighted(&positions, &triangles, normal_of)
    };
    Ok(MeshFile {
        source: path.to_path_buf(),
        smooth,
        positions,
        normals,
        triangles,
        skipped,
    })
}

/// Each vertex's normal: the sum of its triangles' `(B - A) x (C - A)` (twice their area,
/// so larger faces weigh more). A vertex no triangle uses, or whose faces cancel, takes
/// its first triangle's normal, or +z.
fn area_weighted(
    positions: &[Vec3<f64>],
    triangles: &[[u32; 3]],
    normal_of: impl Fn([u32; 3]) -> Vec3<f64>,
) -> Vec<Vec3<f64>> {
    let mut sum = vec![Vec3::ZERO; positions.len()];
    let mut first: Vec<Option<Vec3<f64>>> = vec![None; positions.len()];
    for &t in triangles {
        let n = normal_of(t);
        for i in t {
            sum[i as usize] = sum[i as usize] + n;
            first[i as usize].get_or_insert(n);
        }
    }
    sum.into_iter()
        .zip(first)
        .map(|(n, f)| {
            if n.is_finite() && n.try_unit().is_some() {
                n
            } else {
                f.unwrap_or(Vec3::new(0.0, 0.0, 1.0))
            }
        })
        .collect()
}

/// The lines of `text` with their 1-based numbers and first word.
fn statements(text: &str) -> impl Iterator<Item = (u32, &str, &str)> {
    text.lines().enumerate().filter_map(|(i, line)| {
        let t = line.trim_start();
        let word = t.split_whitespace().next()?;
        Some((u32::try_from(i + 1).unwrap_or(u32::MAX), word, line))
    })
}

/// The `n`th (0-based) line whose first word is `word`.
fn nth_line_starting<'t>(text: &'t str, word: &str, n: usize) -> Option<(u32, &'t str)> {
    statements(text)
        .filter(|(_, w, _)| *w == word)
        .nth(n)
        .map(|(l, _, line)| (l, line))
}

/// The first face with fewer than three vertices, and how many it has.
fn short_face(text: &str) -> Option<(u32, usize)> {
    statements(text)
        .filter(|(_, w, _)| *w == "f")
        .map(|(l, _, line)| (l, line.split_whitespace().count() - 1))
        .find(|(_, n)| *n < 3)
}

/// Where tobj's error is: the line and what is wrong with it.
fn scan(text: &str, error: tobj::LoadError) -> (Option<u32>, String) {
    use tobj::LoadError as E;
    let numbers = |word: &str, n: usize, what: &str| {
        statements(text)
            .filter(|(_, w, _)| *w == word)
            .find(|(_, _, line)| {
                let fields: Vec<&str> = line.split_whitespace().skip(1).take(n).collect();
                fields.len() < n || fields.iter().any(|f| f.parse::<f64>().is_err())
            })
            .map(|(l, _, line)| (Some(l), format!("cannot read `{}` as {what}", line.trim())))
    };
    let found = match error {
        E::PositionParseError => numbers("v", 3, "a vertex (v x y z)"),
        E::NormalParseError => numbers("vn", 3, "a normal (vn x y z)"),
        E::TexcoordParseError => numbers("vt", 2, "a texture coordinate (vt u v)"),
        E::FaceParseError => bad_face_syntax(text),
        E::FaceVertexOutOfBounds => out_of_range(text, 0, "v", "vertex", "vertices"),
        E::FaceTexCoordOutOfBounds => {
            out_of_range(text, 1, "vt", "texture coordinate", "texture coordinates")
        }
        E::FaceNormalOutOfBounds => out_of_range(text, 2, "vn", "normal", "normals"),
        _ => None,
    };
    found.unwrap_or_else(|| (None, format!("not a readable OBJ file ({error})")))
}

/// The first face with a vertex that is not `v`, `v/vt`, `v//vn` or `v/vt/vn` integers.
fn bad_face_syntax(text: &str) -> Option<(Option<u32>, String)> {
    statements(text)
        .filter(|(_, w, _)| *w == "f")
        .find_map(|(l, _, line)| {
            line.split_whitespace().skip(1).find_map(|v| {
                let parts: Vec<&str> = v.split('/').collect();
                let ok = parts.len() <= 3
                    && parts
                        .iter()
                        .all(|p| p.is_empty() || p.parse::<isize>().is_ok());
                (!ok).then(|| {
                    (
                        Some(l),
                        format!(
                            "face: cannot read `{v}` as a vertex index (v, v/vt, v//vn or v/vt/vn)"
                        ),
                    )
                })
            })
        })
}

/// The first face whose `slot`th index (0 vertex, 1 texture coordinate, 2 normal) names
/// no `word` line of the file.
fn out_of_range(
    text: &str,
    slot: usize,
    word: &str,
    one: &str,
    many: &str,
) -> Option<(Option<u32>, String)> {
    let total = statements(text).filter(|(_, w, _)| *w == word).count();
    let mut so_far = 0_usize;
    for (l, w, line) in statements(text) {
        if w == word {
            so_far += 1;
            continue;
        }
        if w != "f" {
            continue;
        }
        for v in line.split_whitespace().skip(1) {
            let Some(Ok(i)) = v
                .split('/')
                .nth(slot)
                .filter(|p| !p.is_empty())
                .map(str::parse::<isize>)
            else {
                continue;
            };
            let resolved = if i < 0 {
                so_far.checked_sub(i.unsigned_abs())
            } else {
                i.unsigned_abs().checked_sub(1)
            };
            if resolved.is_none_or(|r| r >= total) {
                return Some((
                    Some(l),
                    format!(
                        "face names {one} {i}, but the file has {total} {many} (indices count \
                         from 1; negative ones back from the last given)"
                    ),
                ));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, smooth: bool) -> Result<MeshFile, ObjError> {
        parse(Path::new("m.obj"), text, smooth)
    }

    const QUAD: &str = "# a unit square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

    #[test]
    fn reads_and_triangulates() {
        let m = read(QUAD, false).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles.len(), 2);
        assert!(m.normals.is_empty());
        assert_eq!(m.skipped, 0);
    }

    #[test]
    fn errors_name_the_line() {
        let e = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", false).unwrap_err();
        assert_eq!(e.line, Some(4), "{e}");
        assert!(
            e.to_string().starts_with("m.obj:4: face names vertex 9"),
            "{e}"
        );
        let e = read("v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", false).unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
        let e = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 a 3\n", false).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        let e = read("v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", false).unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("not finite"), "{e}");
        let e = read("v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", false).unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
        let e = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n", false).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        let e = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 -4 3\n", false).unwrap_err();
        assert_eq!(e.line, Some(4), "{e}");
        let e = read("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", false).unwrap_err();
        assert!(e.message.contains("no usable triangle"), "{e}");
        let e = read("v 0 0 0\n", false).unwrap_err();
        assert!(e.message.contains("no faces"), "{e}");
    }

    #[test]
    fn degenerate_triangles_are_skipped_and_counted() {
        let m = read(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\n",
            false,
        )
        .unwrap();
        assert_eq!((m.triangles.len(), m.skipped), (1, 2));
        assert_eq!(m.file_triangles(), 3);
    }

    #[test]
    fn smooth_normals_from_the_file_or_the_faces() {
        let m = read(QUAD, true).unwrap();
        assert_eq!(m.normals.len(), 4);
        assert!(
            m.normals
                .iter()
                .all(|n| n.x == 0.0 && n.y == 0.0 && n.z > 0.0)
        );
        let given = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 1\nvn 1 0 1\nf 1//1 2//2 3//3\n";
        let m = read(given, true).unwrap();
        assert_eq!(m.normals[1], Vec3::new(0.0, 1.0, 1.0));
        assert!(read(given, false).unwrap().normals.is_empty());
    }
}
