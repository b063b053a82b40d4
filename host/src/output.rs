//! Files the host writes: pictures (binary or ASCII PPM streamed row by row, or PNG), and
//! with [`write_atomically`] anything else, all atomically.
//!
//! A file is written to a temporary file beside its destination and renamed into place
//! only when complete, so a failed run (bad input found late, a full disk, an interrupted
//! run) never leaves a partial file under the requested name.

use std::fmt;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use cardray::{Rgb8, ScanlineSink};

/// The picture file formats the host writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureFormat {
    /// Netpbm PPM: binary `P6`, or plain-text `P3` when `ascii`.
    Ppm {
        /// Write `P3` (one `r g b` line per pixel) instead of `P6`.
        ascii: bool,
    },
    /// PNG, 8-bit RGB.
    Png,
}

impl PictureFormat {
    /// The format a file name asks for by its extension (`.ppm` or `.png`, any case).
    pub fn from_path(path: &Path, ascii_ppm: bool) -> Result<Self, OutputError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("ppm") => Ok(Self::Ppm { ascii: ascii_ppm }),
            Some("png") if ascii_ppm => Err(OutputError::new(
                path,
                "--ascii applies to .ppm output only".to_owned(),
            )),
            Some("png") => Ok(Self::Png),
            _ => Err(OutputError::new(
                path,
                "unknown picture format: the output name must end in .ppm or .png".to_owned(),
            )),
        }
    }
}

/// A picture file that could not be written.
#[derive(Debug)]
pub struct OutputError {
    /// The destination.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl OutputError {
    fn new(path: &Path, message: String) -> Self {
        Self {
            path: path.to_owned(),
            message,
        }
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for OutputError {}

/// Writes the picture's header and rows to any writer; PPM streams, PNG collects the frame.
#[derive(Debug)]
pub struct PictureWriter<W: Write> {
    out: W,
    format: PictureFormat,
    width: u32,
    height: u32,
    /// PNG only: the whole frame, encoded when the last row arrives.
    frame: Vec<u8>,
    rows_written: u32,
}

impl<W: Write> PictureWriter<W> {
    /// Starts a picture of `width x height` pixels in `format` (writes the PPM header).
    pub fn new(mut out: W, format: PictureFormat, width: u32, height: u32) -> io::Result<Self> {
        let mut frame = Vec::new();
        match format {
            PictureFormat::Ppm { ascii: false } => write!(out, "P6\n{width} {height}\n255\n")?,
            PictureFormat::Ppm { ascii: true } => write!(out, "P3\n{width} {height}\n255\n")?,
            PictureFormat::Png => frame.reserve(width as usize * height as usize * 3),
        }
        Ok(Self {
            out,
            format,
            width,
            height,
            frame,
            rows_written: 0,
        })
    }

    /// Completes the picture (encodes a PNG) and returns the writer, flushed.
    pub fn finish(mut self) -> io::Result<W> {
        if self.rows_written != self.height {
            return Err(io::Error::other(format!(
                "picture incomplete: {} of {} rows",
                self.rows_written, self.height
            )));
        }
        if self.format == PictureFormat::Png {
            use image::ImageEncoder;
            image::codecs::png::PngEncoder::new(&mut self.out)
                .write_image(
                    &self.frame,
                    self.width,
                    self.height,
                    image::ExtendedColorType::Rgb8,
                )
                .map_err(io::Error::other)?;
        }
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> ScanlineSink for PictureWriter<W> {
    type Error = io::Error;

    fn write_scanline(&mut self, _y: u32, row: &[Rgb8]) -> io::Result<()> {
        match self.format {
            PictureFormat::Ppm { ascii: false } => {
                for p in row {
                    self.out.write_all(&p.to_array())?;
                }
            }
            PictureFormat::Ppm { ascii: true } => {
                for p in row {
                    writeln!(self.out, "{} {} {}", p.r, p.g, p.b)?;
                }
            }
            PictureFormat::Png => self.frame.extend(row.iter().flat_map(|p| p.to_array())),
        }
        self.rows_written += 1;
        Ok(())
    }
}

/// A picture being written to a temporary file that becomes `path` on [`AtomicPicture::commit`]
/// and disappears if dropped uncommitted.
#[derive(Debug)]
pub struct AtomicPicture {
    path: PathBuf,
    writer: PictureWriter<BufWriter<tempfile::NamedTempFile>>,
}

impl AtomicPicture {
    /// Creates the temporary file in the destination's directory and writes the header.
    pub fn create(
        path: &Path,
        format: PictureFormat,
        width: u32,
        height: u32,
    ) -> Result<Self, OutputError> {
        let temp = temp_beside(path)
            .map_err(|e| OutputError::new(path, format!("cannot create a file there: {e}")))?;
        let writer = PictureWriter::new(BufWriter::new(temp), format, width, height)
            .map_err(|e| OutputError::new(path, e.to_string()))?;
        Ok(Self {
            path: path.to_owned(),
            writer,
        })
    }

    /// The sink the renderer writes rows into.
    pub fn sink(&mut self) -> &mut PictureWriter<BufWriter<tempfile::NamedTempFile>> {
        &mut self.writer
    }

    /// Finishes the picture and renames it into place.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = self.path;
        let temp = self
            .writer
            .finish()
            .map_err(|e| OutputError::new(&path, e.to_string()))?
            .into_inner()
            .map_err(|e| OutputError::new(&path, e.error().to_string()))?;
        temp.persist(&path)
            .map_err(|e| OutputError::new(&path, e.error.to_string()))?;
        Ok(())
    }
}

/// Refuses an output that is one of the command's inputs, before any work, so a run never
/// writes over the file it reads (`cardray bake scene.toml -o scene.toml`). Paths are
/// compared canonicalised: `./scene.h`, `scene.h` and a symlink to it are the same file. An
/// output that does not exist yet is no input.
pub fn refuse_output_over_input(outputs: &[&Path], inputs: &[&Path]) -> Result<(), OutputError> {
    for output in outputs {
        let Ok(written) = output.canonicalize() else {
            continue;
        };
        for input in inputs {
            if input.canonicalize().is_ok_and(|read| read == written) {
                return Err(OutputError::new(
                    output,
                    format!(
                        "this output is the input {} and would replace it; choose another name",
                        input.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A temporary file in `path`'s directory, readable as an ordinary file (0644): what
/// becomes `path` when it is complete.
fn temp_beside(path: &Path) -> io::Result<tempfile::NamedTempFile> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".cardray-").suffix(".partial");
    // Temporary files are private (0600) by default; what is written here is not.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    builder.tempfile_in(dir)
}

/// Writes `bytes` to a temporary file beside `path` and renames it into place, so a failed
/// run never leaves half a file (charts, tables, baked sources).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = temp_beside(path)?;
    file.write_all(bytes)?;
    file.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Writes several files so that a failed run changes none of them: every file is first
/// written whole to a temporary file beside it, and only when all are written are they
/// renamed into place, one after another (a rename within a directory does not run out of
/// space; should one still fail, the files renamed before it stay new).
pub fn write_all_atomically(files: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    let mut written = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        let mut file = temp_beside(path)
            .map_err(|e| OutputError::new(path, format!("cannot create a file there: {e}")))?;
        file.write_all(bytes)
            .and_then(|()| file.flush())
            .map_err(|e| OutputError::new(path, e.to_string()))?;
        written.push((path, file));
    }
    for (path, file) in written {
        file.persist(path)
            .map_err(|e| OutputError::new(path, e.error.to_string()))?;
    }
    Ok(())
}

/// Reads a binary PPM (`P6`, maxval 255) into (width, height, pixel bytes); for tests and
/// tools that compare pictures.
pub fn read_ppm(bytes: &[u8]) -> Option<(u32, u32, &[u8])> {
    let mut fields = Vec::with_capacity(4);
    let mut pos = 0;
    while fields.len() < 4 {
        while bytes.get(pos)?.is_ascii_whitespace() {
            pos += 1;
        }
        if bytes[pos] == b'#' {
            while *bytes.get(pos)? != b'\n' {
                pos += 1;
            }
            continue;
        }
        let start = pos;
        while !bytes.get(pos)?.is_ascii_whitespace() {
            pos += 1;
        }
        fields.push(std::str::from_utf8(&bytes[start..pos]).ok()?);
    }
    let pixels = bytes.get(pos + 1..)?;
    let (w, h): (u32, u32) = (fields[1].parse().ok()?, fields[2].parse().ok()?);
    (fields[0] == "P6" && fields[3] == "255" && pixels.len() == w as usize * h as usize * 3)
        .then_some((w, h, pixels))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROW: [Rgb8; 2] = [Rgb8::new(1, 2, 3), Rgb8::new(250, 0, 7)];

    #[test]
    fn an_output_that_is_an_input_is_refused_under_any_name() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("scene.h");
        std::fs::write(&scene, b"scene").unwrap();
        let other = dir.path().join("other.h");
        let dotted = dir.path().join(".").join("scene.h");
        let e = refuse_output_over_input(&[&other, &dotted], &[&scene]).unwrap_err();
        assert_eq!(e.path, dotted);
        assert_eq!(
            e.message,
            format!(
                "this output is the input {} and would replace it; choose another name",
                scene.display()
            )
        );
        #[cfg(unix)]
        {
            let link = dir.path().join("link.h");
            std::os::unix::fs::symlink(&scene, &link).unwrap();
            assert!(refuse_output_over_input(&[&link], &[&scene]).is_err());
            assert!(refuse_output_over_input(&[&scene], &[&link]).is_err());
        }
        // Neither a file that does not exist yet nor another existing file is an input.
        assert!(refuse_output_over_input(&[&other], &[&scene]).is_ok());
        std::fs::write(&other, b"other").unwrap();
        assert!(refuse_output_over_input(&[&other], &[&scene]).is_ok());
        assert_eq!(std::fs::read(&scene).unwrap(), b"scene");
    }

    #[test]
    fn binary_and_ascii_ppm() {
        let mut w =
            PictureWriter::new(Vec::new(), PictureFormat::Ppm { ascii: false }, 2, 1).unwrap();
        w.write_scanline(0, &ROW).unwrap();
        let bytes = w.finish().unwrap();
        assert_eq!(bytes, b"P6\n2 1\n255\n\x01\x02\x03\xfa\x00\x07");
        assert_eq!(read_ppm(&bytes), Some((2, 1, &bytes[11..])));
        let mut w =
            PictureWriter::new(Vec::new(), PictureFormat::Ppm { ascii: true }, 2, 1).unwrap();
        w.write_scanline(0, &ROW).unwrap();
        assert_eq!(w.finish().unwrap(), b"P3\n2 1\n255\n1 2 3\n250 0 7\n");
    }

    #[test]
    fn png_round_trips_through_the_image_crate() {
        let mut w = PictureWriter::new(Vec::new(), PictureFormat::Png, 2, 2).unwrap();
        w.write_scanline(0, &ROW).unwrap();
        w.write_scanline(1, &ROW).unwrap();
        let png = w.finish().unwrap();
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (2, 2));
        assert_eq!(img.get_pixel(1, 1).0, [250, 0, 7]);
    }

    #[test]
    fn incomplete_picture_is_an_error() {
        let w = PictureWriter::new(Vec::new(), PictureFormat::Png, 2, 2).unwrap();
        assert!(w.finish().is_err());
    }

    #[test]
    fn formats_by_extension() {
        let f = |p: &str, a| PictureFormat::from_path(Path::new(p), a);
        assert_eq!(
            f("a.PPM", false).unwrap(),
            PictureFormat::Ppm { ascii: false }
        );
        assert_eq!(
            f("a.ppm", true).unwrap(),
            PictureFormat::Ppm { ascii: true }
        );
        assert_eq!(f("a.png", false).unwrap(), PictureFormat::Png);
        assert!(f("a.png", true).is_err());
        assert!(
            f("a.jpg", false)
                .unwrap_err()
                .message
                .contains(".ppm or .png")
        );
    }

    #[test]
    fn uncommitted_picture_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.ppm");
        let mut pic =
            AtomicPicture::create(&path, PictureFormat::Ppm { ascii: false }, 2, 1).unwrap();
        pic.sink().write_scanline(0, &ROW).unwrap();
        drop(pic);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let mut pic =
            AtomicPicture::create(&path, PictureFormat::Ppm { ascii: false }, 2, 1).unwrap();
        pic.sink().write_scanline(0, &ROW).unwrap();
        pic.commit().unwrap();
        assert_eq!(std::fs::read(&path).unwrap().len(), 11 + 6);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode();
            assert_eq!(mode & 0o777, 0o644);
        }
    }
}

// ---------------------------------------------------------------------------------------
// AtomicFile: a minimal version for band files (host/src/band.rs), appended by the bands
// work; the integrator replaces this block with output.rs's real `AtomicFile` (same shape:
// `create`, `writer`, `commit`).
// ---------------------------------------------------------------------------------------

/// Any file written to a temporary file beside `path`, renamed into place on
/// [`AtomicFile::commit`] and removed if dropped uncommitted.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    writer: BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// Creates the temporary file in `path`'s directory.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let temp = temp_beside(path)
            .map_err(|e| OutputError::new(path, format!("cannot create a file there: {e}")))?;
        Ok(Self {
            path: path.to_owned(),
            writer: BufWriter::new(temp),
        })
    }

    /// Where the bytes go.
    pub fn writer(&mut self) -> &mut impl Write {
        &mut self.writer
    }

    /// Flushes the file and renames it into place.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = self.path;
        let temp = self
            .writer
            .into_inner()
            .map_err(|e| OutputError::new(&path, e.error().to_string()))?;
        temp.persist(&path)
            .map_err(|e| OutputError::new(&path, e.error.to_string()))?;
        Ok(())
    }
}
