//! Bands: rows `I*H/N .. (I+1)*H/N` of a picture, rendered on their own (`cardray render
//! --band I/N -o part-I.band`) and put back together by `cardray merge` (see [`crate::merge`]).
//!
//! Each pixel's value depends on the scene, the settings and the pixel's coordinates in the
//! whole picture alone (the lecture renderer's random streams are seeded per pixel), so a
//! band renders exactly the rows the whole render would. A band file says which render it
//! belongs to, so that a merge can refuse parts of different renders:
//!
//! ```text
//! cardray band 1                 the format and its version
//! version 0.1.0                  cardray's version
//! scene sha256:<64 hex digits>   the scene file's bytes
//! mesh sha256:<64 hex digits>    each OBJ file the scene reads, in order (if any)
//! size 96 96                     the whole picture
//! setting real f64               every setting that affects the bytes, one a line
//! record accel auto              settings that do not change the bytes, for the record
//! band 2 4                       band I of N
//! rows 48 72                     the rows it holds, I*H/N .. (I+1)*H/N
//! (empty line)
//! <3 bytes r g b a pixel, the band's rows top to bottom>
//! sha256 <64 hex digits>\n       of every byte before this line
//! ```
//!
//! The file is written atomically, so it is complete or absent; [`read`] checks the length
//! and the checksum anyway (a copy between machines can still cut it short).

use std::fmt;
use std::ops::Range;
use std::path::Path;
use std::str::FromStr;

use std::io::Write;

use cardray::{RenderError, RenderStats, Rgb8, ScanlineSink, whitted};
use sha2::{Digest, Sha256};

use crate::formats::{Format, Maths};
use crate::output::AtomicFile;
use crate::parallel::{self, Threads};
use crate::render::{Built, Job};

/// The first line of every band file.
pub const MAGIC: &str = "cardray band 1";

/// The checksum line's length: `sha256 `, 64 hex digits, a newline.
pub const TRAILER_LEN: usize = 7 + 64 + 1;

/// The longest header a band file may have (a safety bound for readers).
pub const MAX_HEADER: usize = 64 * 1024;

/// Band `index` of `count`: which rows of the picture it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BandSpec {
    /// `I`, from 0.
    pub index: u32,
    /// `N`, at least 1.
    pub count: u32,
}

impl BandSpec {
    /// Band `index` of `count` (`index < count`).
    pub const fn new(index: u32, count: u32) -> Option<Self> {
        if count == 0 || index >= count {
            None
        } else {
            Some(Self { index, count })
        }
    }

    /// The rows of a picture `height` rows tall: `I*H/N .. (I+1)*H/N`, in integers (the one
    /// split rule: the bands of `N` cover every row once, in order).
    ///
    /// ```
    /// use cardray_host::band::BandSpec;
    /// let rows: Vec<_> = (0..3).map(|i| BandSpec::new(i, 3).unwrap().rows(10)).collect();
    /// assert_eq!(rows, [0..3, 3..6, 6..10]);
    /// ```
    pub const fn rows(self, height: u32) -> Range<u32> {
        let h = height as u64;
        let (i, n) = (self.index as u64, self.count as u64);
        // Both quotients are at most `height`, so they fit back into u32.
        (i * h / n) as u32..((i + 1) * h / n) as u32
    }

    /// Refuses more bands than rows (a band of no rows is no work for anyone).
    pub fn check(self, height: u32) -> Result<(), String> {
        if self.count > height {
            Err(format!(
                "--band {self}: {} bands but the picture has only {height} rows; use at most \
                 {height} bands",
                self.count
            ))
        } else {
            Ok(())
        }
    }
}

impl fmt::Display for BandSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for BandSpec {
    type Err = String;

    /// `I/N`, as `--band` takes it.
    fn from_str(s: &str) -> Result<Self, String> {
        let usage = || format!("`{s}` is not a band: expected I/N with 0 <= I < N, such as 0/4");
        let (i, n) = s.split_once('/').ok_or_else(usage)?;
        let (i, n) = (
            i.trim().parse().map_err(|_| usage())?,
            n.trim().parse().map_err(|_| usage())?,
        );
        Self::new(i, n).ok_or_else(usage)
    }
}

/// Everything in a band file but its pixels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    /// What every band of one render shares.
    pub render: Render,
    /// Which band this is.
    pub band: BandSpec,
}

/// What identifies a render: bands merge only if these are equal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Render {
    /// cardray's version.
    pub version: String,
    /// The SHA-256 of the scene file's bytes.
    pub scene: [u8; 32],
    /// The SHA-256 of each mesh file the scene reads, in order.
    pub meshes: Vec<[u8; 32]>,
    /// The whole picture's width.
    pub width: u32,
    /// The whole picture's height.
    pub height: u32,
    /// Every setting that affects the bytes, `(name, value)`, in a fixed order.
    pub settings: Vec<(String, String)>,
    /// Settings that do not change the bytes (the structure, the first-hit method), kept
    /// for the record and not compared.
    pub record: Vec<(String, String)>,
}

impl Header {
    /// The rows the band holds.
    pub fn rows(&self) -> Range<u32> {
        self.band.rows(self.render.height)
    }

    /// The length of the band's pixels in bytes.
    pub fn pixel_len(&self) -> u64 {
        let rows = self.rows();
        u64::from(rows.end - rows.start) * u64::from(self.render.width) * 3
    }

    /// The header as it is written, empty line included.
    pub fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let r = &self.render;
        let mut s = format!(
            "{MAGIC}\nversion {}\nscene sha256:{}\n",
            r.version,
            hex(&r.scene)
        );
        for mesh in &r.meshes {
            let _ = writeln!(s, "mesh sha256:{}", hex(mesh));
        }
        let _ = writeln!(s, "size {} {}", r.width, r.height);
        for (name, value) in &r.settings {
            let _ = writeln!(s, "setting {name} {value}");
        }
        for (name, value) in &r.record {
            let _ = writeln!(s, "record {name} {value}");
        }
        let rows = self.rows();
        let _ = writeln!(s, "band {} {}", self.band.index, self.band.count);
        let _ = writeln!(s, "rows {} {}\n", rows.start, rows.end);
        s
    }

    /// How `other` differs from this band's render (the first difference), if it does.
    pub fn difference(&self, other: &Header) -> Option<String> {
        let (a, b) = (&self.render, &other.render);
        if a.version != b.version {
            return Some(format!("cardray {} against {}", b.version, a.version));
        }
        if a.scene != b.scene {
            return Some("another scene file (its SHA-256 differs)".to_owned());
        }
        if a.meshes != b.meshes {
            return Some("other mesh files (their SHA-256 differ)".to_owned());
        }
        if (a.width, a.height) != (b.width, b.height) {
            return Some(format!(
                "a {}x{} picture against {}x{}",
                b.width, b.height, a.width, a.height
            ));
        }
        if self.band.count != other.band.count {
            return Some(format!(
                "{} bands against {}",
                other.band.count, self.band.count
            ));
        }
        for ((name, va), (_, vb)) in a.settings.iter().zip(&b.settings) {
            if va != vb {
                return Some(format!("setting {name} {vb} against {va}"));
            }
        }
        if a.settings != b.settings {
            let names = |s: &[(String, String)]| {
                s.iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            return Some(format!(
                "settings {} against {}",
                names(&b.settings),
                names(&a.settings)
            ));
        }
        None
    }
}

/// A band file, read: its header and its pixels (3 bytes a pixel, rows top to bottom).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Band<'a> {
    /// The header.
    pub header: Header,
    /// The pixels.
    pub pixels: &'a [u8],
}

/// What is wrong with a band file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BandError {
    /// The first line is not [`MAGIC`].
    NotABand,
    /// A header line cannot be read.
    Header {
        /// The line, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Cut short inside its header.
    TruncatedHeader,
    /// Shorter than its header says.
    Truncated {
        /// Bytes there are.
        len: u64,
        /// Bytes the header asks for.
        expected: u64,
    },
    /// Longer than its header says.
    TooLong {
        /// Bytes there are.
        len: u64,
        /// Bytes the header asks for.
        expected: u64,
    },
    /// The checksum line does not match the bytes before it.
    Checksum,
}

impl fmt::Display for BandError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotABand => write!(f, "not a band file (it does not start with `{MAGIC}`)"),
            Self::Header { line, message } => write!(f, "line {line}: {message}"),
            Self::TruncatedHeader => {
                f.write_str("truncated inside its header; render the band again")
            }
            Self::Truncated { len, expected } => write!(
                f,
                "truncated: {len} bytes, but its header asks for {expected}; render the band again"
            ),
            Self::TooLong { len, expected } => write!(
                f,
                "{len} bytes, but its header asks for {expected}: not one band file"
            ),
            Self::Checksum => f.write_str(
                "damaged: its bytes do not match its SHA-256 line; render the band again",
            ),
        }
    }
}

impl std::error::Error for BandError {}

/// Reads a band file's header from its first bytes (the whole file or at least its first
/// [`MAX_HEADER`] bytes), returning it and the header's length in bytes.
pub fn read_header(bytes: &[u8]) -> Result<(Header, usize), BandError> {
    let scan = &bytes[..bytes.len().min(MAX_HEADER)];
    let Some(end) = scan.windows(2).position(|w| w == b"\n\n") else {
        let magic = MAGIC.as_bytes();
        let looks_like_one = scan.starts_with(magic) || magic.starts_with(scan);
        return Err(if !looks_like_one {
            BandError::NotABand
        } else if bytes.len() >= MAX_HEADER {
            BandError::Header {
                line: 1,
                message: format!("no end of header in the first {MAX_HEADER} bytes"),
            }
        } else {
            BandError::TruncatedHeader
        });
    };
    let text = std::str::from_utf8(&scan[..end]).map_err(|_| BandError::NotABand)?;
    let mut lines = text.split('\n').enumerate().map(|(i, l)| (i + 1, l));
    if lines.next().map(|(_, l)| l) != Some(MAGIC) {
        return Err(BandError::NotABand);
    }
    let mut parser = Parser::default();
    for (line, content) in lines {
        parser
            .line(content)
            .map_err(|message| BandError::Header { line, message })?;
    }
    let last = text.split('\n').count();
    let header = parser.finish().map_err(|message| BandError::Header {
        line: last,
        message,
    })?;
    Ok((header, end + 2))
}

/// Reads a whole band file: the header, then exactly the pixels it announces and the
/// checksum line, which must match.
pub fn read(bytes: &[u8]) -> Result<Band<'_>, BandError> {
    let (header, start) = read_header(bytes)?;
    let expected = start as u64 + header.pixel_len() + TRAILER_LEN as u64;
    let len = bytes.len() as u64;
    if len < expected {
        return Err(BandError::Truncated { len, expected });
    }
    if len > expected {
        return Err(BandError::TooLong { len, expected });
    }
    let body = bytes.len() - TRAILER_LEN;
    let trailer = &bytes[body..];
    let digest = Sha256::digest(&bytes[..body]);
    if trailer != trailer_line(&digest.into()).as_bytes() {
        return Err(BandError::Checksum);
    }
    Ok(Band {
        header,
        pixels: &bytes[start..body],
    })
}

/// The checksum line for `digest`.
pub fn trailer_line(digest: &[u8; 32]) -> String {
    format!("sha256 {}\n", hex(digest))
}

/// The SHA-256 of a file's bytes, the error naming the file.
pub fn sha256_file(path: &Path) -> Result<[u8; 32], String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Sha256::digest(&bytes).into())
}

/// Lower-case hexadecimal.
fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// The header's fields as they are read, each at most once where that matters.
#[derive(Default)]
struct Parser {
    version: Option<String>,
    scene: Option<[u8; 32]>,
    meshes: Vec<[u8; 32]>,
    size: Option<(u32, u32)>,
    settings: Vec<(String, String)>,
    record: Vec<(String, String)>,
    band: Option<(u32, u32)>,
    rows: Option<(u32, u32)>,
}

impl Parser {
    fn line(&mut self, line: &str) -> Result<(), String> {
        let (key, value) = line
            .split_once(' ')
            .ok_or_else(|| format!("`{line}` is not `name value`"))?;
        let once = |seen: bool| {
            if seen {
                Err(format!("`{key}` given twice"))
            } else {
                Ok(())
            }
        };
        match key {
            "version" => {
                once(self.version.is_some())?;
                self.version = Some(value.to_owned());
            }
            "scene" => {
                once(self.scene.is_some())?;
                self.scene = Some(digest(value)?);
            }
            "mesh" => self.meshes.push(digest(value)?),
            "size" => {
                once(self.size.is_some())?;
                self.size = Some(two(value)?);
            }
            "setting" | "record" => {
                let (name, v) = value
                    .split_once(' ')
                    .ok_or_else(|| format!("`{key} {value}` has no value"))?;
                let list = if key == "setting" {
                    &mut self.settings
                } else {
                    &mut self.record
                };
                if list.iter().any(|(n, _)| n == name) {
                    return Err(format!("`{key} {name}` given twice"));
                }
                list.push((name.to_owned(), v.to_owned()));
            }
            "band" => {
                once(self.band.is_some())?;
                self.band = Some(two(value)?);
            }
            "rows" => {
                once(self.rows.is_some())?;
                self.rows = Some(two(value)?);
            }
            _ => return Err(format!("unknown field `{key}`")),
        }
        Ok(())
    }

    fn finish(self) -> Result<Header, String> {
        let missing = |name: &str| format!("the header has no `{name}` line");
        let (width, height) = self.size.ok_or_else(|| missing("size"))?;
        if width == 0 || height == 0 {
            return Err(format!("an empty picture ({width}x{height})"));
        }
        let (index, count) = self.band.ok_or_else(|| missing("band"))?;
        let band = BandSpec::new(index, count)
            .ok_or_else(|| format!("band {index} of {count} does not exist"))?;
        band.check(height)?;
        let header = Header {
            render: Render {
                version: self.version.ok_or_else(|| missing("version"))?,
                scene: self.scene.ok_or_else(|| missing("scene"))?,
                meshes: self.meshes,
                width,
                height,
                settings: self.settings,
                record: self.record,
            },
            band,
        };
        let (start, end) = self.rows.ok_or_else(|| missing("rows"))?;
        if (start..end) != header.rows() {
            return Err(format!(
                "rows {start} {end}, but band {band} of {height} rows is rows {} {}",
                header.rows().start,
                header.rows().end
            ));
        }
        Ok(header)
    }
}

/// `sha256:<64 hex digits>`.
fn digest(value: &str) -> Result<[u8; 32], String> {
    let bad = || format!("`{value}` is not sha256: and 64 hexadecimal digits");
    let hex = value.strip_prefix("sha256:").ok_or_else(bad)?;
    if hex.len() != 64 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(bad());
    }
    let mut out = [0; 32];
    for (i, byte) in out.iter_mut().enumerate() {
        *byte = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|_| bad())?;
    }
    Ok(out)
}

/// Two decimal numbers separated by a space.
fn two(value: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{value}` is not two whole numbers");
    let (a, b) = value.split_once(' ').ok_or_else(bad)?;
    Ok((a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?))
}

/// Renders band `band` of `job` into the band file `path`, atomically: the file appears
/// only when complete. `scene` is the scene file (hashed into the header). Returns the
/// render's cost, what the renderer was built with, and the header written.
pub fn render_to_file(
    job: &Job<'_>,
    (format, maths): (Format, Maths),
    scene: &Path,
    band: BandSpec,
    path: &Path,
    threads: Threads,
) -> Result<(RenderStats, Built, Header), String> {
    let (width, height) = job.size();
    band.check(height)?;
    let scene_sha = sha256_file(scene)?;
    let meshes = match job {
        Job::Minray { .. } => Vec::new(),
        Job::World { file, .. } => file
            .meshes
            .iter()
            .map(|m| sha256_file(&m.source))
            .collect::<Result<_, _>>()?,
    };
    job.with_renderer(format, maths, |renderer, built| {
        let header = Header {
            render: Render {
                version: env!("CARGO_PKG_VERSION").to_owned(),
                scene: scene_sha,
                meshes,
                width,
                height,
                settings: settings_of(job, (format, maths), built),
                record: record_of(job),
            },
            band,
        };
        let mut file = AtomicFile::create(path).map_err(|e| e.to_string())?;
        let written = |e: std::io::Error| format!("{}: {e}", path.display());
        let mut sink = Hashing {
            out: file.writer(),
            hasher: Sha256::new(),
            row: Vec::with_capacity(width as usize * 3),
        };
        sink.write_all(header.to_text().as_bytes())
            .map_err(written)?;
        let stats = parallel::render_rows(renderer, header.rows(), threads, &mut sink).map_err(
            |e| match e {
                RenderError::Scene(e) => job.describe(&e),
                RenderError::Sink { row, error } => {
                    format!("{}: writing failed at row {row}: {error}", path.display())
                }
            },
        )?;
        let digest: [u8; 32] = sink.hasher.finalize().into();
        sink.out
            .write_all(trailer_line(&digest).as_bytes())
            .map_err(written)?;
        file.commit().map_err(|e| e.to_string())?;
        Ok((stats, built.clone(), header))
    })
    .map_err(|e| job.describe(&e))?
}

/// Every setting of `job` that affects the bytes, by name, in a fixed order.
fn settings_of(
    job: &Job<'_>,
    (format, maths): (Format, Maths),
    built: &Built,
) -> Vec<(String, String)> {
    let mut s = vec![
        ("real".to_owned(), format.name().to_owned()),
        ("math".to_owned(), maths.name().to_owned()),
    ];
    let mut add = |name: &str, value: String| s.push((name.to_owned(), value));
    match job {
        Job::Minray { settings, .. } => {
            add("renderer", "minray".to_owned());
            add("variant", settings.variant.name().to_owned());
            add("depth", settings.depth.to_string());
            // A minray job is always built as minray, with its strategy resolved.
            let strategy = match built {
                Built::Minray(strategy) => strategy.name(),
                Built::World(_) => "unresolved",
            };
            add("hit-strategy", strategy.to_owned());
        }
        Job::World { settings, .. } => {
            add("renderer", "phong".to_owned());
            add("depth", settings.depth.to_string());
            add(
                "sampling",
                match settings.sampling {
                    whitted::Sampling::Centre => "centre".to_owned(),
                    whitted::Sampling::Regular { n } => format!("regular {n}"),
                    whitted::Sampling::Jittered { n } => format!("jittered {n}"),
                    // `{:?}` writes the shortest string that reads back as the same f64.
                    whitted::Sampling::Adaptive {
                        threshold,
                        max_depth,
                    } => format!("adaptive threshold {threshold:?} max-depth {max_depth}"),
                },
            );
            add("seed", settings.seed.to_string());
        }
    }
    s
}

/// The settings that give the same bytes whatever their value, for the record.
fn record_of(job: &Job<'_>) -> Vec<(String, String)> {
    match job {
        Job::Minray { .. } => Vec::new(),
        Job::World {
            settings, accel, ..
        } => vec![
            ("accel".to_owned(), accel.name().to_owned()),
            ("first-hit".to_owned(), settings.first_hit.name().to_owned()),
        ],
    }
}

/// The band's bytes on their way to the file, hashed as they go; rows as a sink.
struct Hashing<W> {
    out: W,
    hasher: Sha256,
    /// One row's bytes, reused.
    row: Vec<u8>,
}

impl<W: Write> Hashing<W> {
    fn write_all(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.hasher.update(bytes);
        self.out.write_all(bytes)
    }
}

impl<W: Write> ScanlineSink for Hashing<W> {
    type Error = std::io::Error;

    fn write_scanline(&mut self, _y: u32, row: &[Rgb8]) -> std::io::Result<()> {
        let mut bytes = std::mem::take(&mut self.row);
        bytes.clear();
        bytes.extend(row.iter().flat_map(|p| p.to_array()));
        let written = self.write_all(&bytes);
        self.row = bytes;
        written
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(index: u32, count: u32) -> Header {
        Header {
            render: Render {
                version: "0.1.0".to_owned(),
                scene: [7; 32],
                meshes: vec![[9; 32]],
                width: 3,
                height: 5,
                settings: vec![
                    ("real".to_owned(), "f64".to_owned()),
                    ("sampling".to_owned(), "jittered 4".to_owned()),
                ],
                record: vec![("accel".to_owned(), "auto".to_owned())],
            },
            band: BandSpec::new(index, count).unwrap(),
        }
    }

    fn file(header: &Header) -> Vec<u8> {
        let mut bytes = header.to_text().into_bytes();
        bytes.extend((0..header.pixel_len()).map(|i| i as u8));
        let digest: [u8; 32] = Sha256::digest(&bytes).into();
        bytes.extend(trailer_line(&digest).as_bytes());
        bytes
    }

    #[test]
    fn the_split_rule_covers_every_row_once() {
        for height in 1..40 {
            for count in 1..=height {
                let mut next = 0;
                for index in 0..count {
                    let rows = BandSpec::new(index, count).unwrap().rows(height);
                    assert_eq!(rows.start, next);
                    assert!(rows.end > rows.start);
                    next = rows.end;
                }
                assert_eq!(next, height);
            }
        }
        let huge = BandSpec::new(u32::MAX - 1, u32::MAX).unwrap();
        assert_eq!(huge.rows(u32::MAX), u32::MAX - 1..u32::MAX);
    }

    #[test]
    fn band_arguments() {
        assert_eq!("2/7".parse::<BandSpec>(), Ok(BandSpec::new(2, 7).unwrap()));
        for bad in ["7/7", "1/0", "a/3", "3", "-1/3", ""] {
            let e = bad.parse::<BandSpec>().unwrap_err();
            assert!(e.contains("expected I/N"), "{e}");
        }
        assert!(BandSpec::new(0, 6).unwrap().check(5).is_err());
        assert!(BandSpec::new(0, 5).unwrap().check(5).is_ok());
    }

    #[test]
    fn a_band_file_round_trips() {
        let h = header(1, 2);
        let bytes = file(&h);
        let band = read(&bytes).unwrap();
        assert_eq!(band.header, h);
        assert_eq!(band.pixels.len(), 3 * 3 * 3);
        assert_eq!(band.pixels[0], 0);
        assert!(h.to_text().contains("rows 2 5\n\n"));
    }

    #[test]
    fn damaged_files_are_refused() {
        let bytes = file(&header(0, 2));
        for cut in [0, 5, 40, bytes.len() - 30, bytes.len() - 1] {
            let e = read(&bytes[..cut]).unwrap_err();
            assert!(
                matches!(
                    e,
                    BandError::Truncated { .. } | BandError::TruncatedHeader | BandError::NotABand
                ),
                "{cut}: {e}"
            );
        }
        let mut longer = bytes.clone();
        longer.push(b'\n');
        assert!(matches!(read(&longer), Err(BandError::TooLong { .. })));
        let mut flipped = bytes.clone();
        let (_, start) = read_header(&bytes).unwrap();
        flipped[start] ^= 1;
        assert_eq!(read(&flipped), Err(BandError::Checksum));
        assert_eq!(read(b"P6\n3 5\n255\n\n"), Err(BandError::NotABand));
        let text = String::from_utf8_lossy(&bytes).replace("size 3 5", "size 3 x");
        assert!(
            matches!(
                read(text.as_bytes()),
                Err(BandError::Header { line: 5, .. })
            ),
            "{:?}",
            read(text.as_bytes())
        );
    }

    #[test]
    fn differences_are_named() {
        let a = header(0, 2);
        assert_eq!(a.difference(&header(1, 2)), None);
        let mut b = header(1, 2);
        b.render.settings[1].1 = "jittered 5".to_owned();
        assert_eq!(
            a.difference(&b).unwrap(),
            "setting sampling jittered 5 against jittered 4"
        );
        let mut c = header(1, 2);
        c.render.record[0].1 = "bvh".to_owned();
        assert_eq!(a.difference(&c), None);
        assert!(a.difference(&header(1, 3)).unwrap().contains("3 bands"));
        let mut d = header(1, 2);
        d.render.scene[0] = 0;
        assert!(a.difference(&d).unwrap().contains("scene"));
    }

    #[test]
    fn arbitrary_bytes_never_panic() {
        // A small deterministic sweep of mutations; the fuzz target is `read` itself.
        let bytes = file(&header(0, 1));
        for i in 0..bytes.len() {
            for v in [0u8, b' ', b'\n', b'9', 0xff] {
                let mut m = bytes.clone();
                m[i] = v;
                let _ = read(&m);
                let _ = read(&m[..i]);
            }
        }
    }
}
