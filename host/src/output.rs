//! Files the host writes: pictures (binary or ASCII PPM, or PNG, each streamed row by row),
//! and anything else (charts, tables, baked sources), all through one discipline:
//!
//! - an output that is one of the command's inputs is refused before any work
//!   ([`refuse_output_over_input`]);
//! - a file is written to a temporary file beside its destination and renamed into place
//!   only when complete ([`AtomicFile`]), so a failed run (bad input found late, a full disk,
//!   an interrupted run) never leaves a partial file under the requested name;
//! - an output that is a symbolic link is followed: the file is written beside the link's
//!   target and renamed onto it, and the link stays a link;
//! - an existing file keeps its permissions; a new one is readable by all (0644 less the
//!   umask);
//! - every temporary file is removed on every failure and, once
//!   [`remove_unfinished_files_on_signals`] is called, on SIGINT, SIGTERM and SIGHUP;
//! - errors name the user's path, never the temporary one.
//!
//! [`write_all_atomically`] writes several files so that a run changes all or none.

use std::fmt;
use std::fs::{File, Permissions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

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

    /// The most bytes a `width x height` picture takes in this format: exact for binary PPM,
    /// every pixel `255 255 255` for ASCII PPM, and for PNG the rows uncompressed (a filter
    /// byte and three bytes a pixel) with the deflate and chunk framing (what the cost guard
    /// quotes; a rendered PNG is usually much smaller).
    ///
    /// ```
    /// use cardray_host::output::PictureFormat;
    /// assert_eq!(PictureFormat::Ppm { ascii: false }.max_bytes(2, 1), 11 + 6);
    /// assert!(PictureFormat::Png.max_bytes(65535, 65535) > 12_000_000_000);
    /// ```
    pub const fn max_bytes(self, width: u32, height: u32) -> u64 {
        let (w, h) = (width as u64, height as u64);
        // `P6\n65535 65535\n255\n` at most.
        let header = 3 + 12 + 4;
        match self {
            Self::Ppm { ascii: false } => {
                header - (5 - digits(width)) - (5 - digits(height)) + 3 * w * h
            }
            Self::Ppm { ascii: true } => header + 12 * w * h,
            Self::Png => {
                let raw = h * (1 + 3 * w);
                // Signature, IHDR and IEND; stored deflate blocks of at most 65535 bytes (5
                // bytes each) in IDAT chunks of 256 KiB (12 bytes each); zlib's 6.
                8 + 25 + 12 + raw + 5 * (raw / 65535 + 1) + 12 * (raw / STREAM_CHUNK + 1) + 6
            }
        }
    }
}

/// Decimal digits of `n` (at most 5 for a picture side).
const fn digits(n: u32) -> u64 {
    let mut d = 1;
    let mut n = n / 10;
    while n > 0 {
        d += 1;
        n /= 10;
    }
    if d > 5 { 5 } else { d }
}

/// A file that could not be written, named as the user named it.
#[derive(Debug)]
pub struct OutputError {
    /// The destination, as given.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl OutputError {
    pub(crate) fn new(path: &Path, message: String) -> Self {
        Self {
            path: path.to_owned(),
            message,
        }
    }

    fn io(path: &Path, what: &str, error: &io::Error) -> Self {
        Self::new(path, format!("{what}: {}", plain(error)))
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for OutputError {}

impl From<OutputError> for io::Error {
    /// The message without the path, for callers that put the path in front themselves.
    fn from(e: OutputError) -> Self {
        io::Error::other(e.message)
    }
}

/// An I/O error's own words, without any path a library put in (tempfile names its
/// temporary file; the user never chose that name).
fn plain(error: &io::Error) -> String {
    if let Some(code) = error.raw_os_error() {
        return io::Error::from_raw_os_error(code).to_string();
    }
    match error.get_ref() {
        None => error.to_string(),
        Some(inner) => match inner.source().and_then(|s| s.downcast_ref::<io::Error>()) {
            Some(cause) => plain(cause),
            // tempfile's errors end "{error} at path \"{temporary file}\"".
            None => {
                let text = inner.to_string();
                match text.find(" at path \"") {
                    Some(end) => text[..end].to_owned(),
                    None => text,
                }
            }
        },
    }
}

/// A temporary file not yet renamed into place: what a signal removes.
#[derive(Debug)]
struct Unfinished {
    id: u64,
    temp: PathBuf,
    shown: PathBuf,
    existed: bool,
    what: &'static str,
}

/// Every temporary file of this process not yet renamed or removed. Renames and removals
/// happen under its lock, so a signal's clean-up and a commit never interleave.
static UNFINISHED: Mutex<Vec<Unfinished>> = Mutex::new(Vec::new());
static NEXT_ID: AtomicU64 = AtomicU64::new(0);

fn unfinished() -> MutexGuard<'static, Vec<Unfinished>> {
    UNFINISHED
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// From now on, SIGINT (Ctrl-C), SIGTERM and SIGHUP remove every temporary file this
/// process is writing, say so on standard error (`cardray: interrupted (SIGINT): removed the
/// unfinished picture; out.png is unchanged`) and end the process with status 128 + the
/// signal's number (130, 143, 129). The `cardray` command calls this first thing.
pub fn remove_unfinished_files_on_signals() -> io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("cardray-signals".to_owned())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let name = match signal {
                    SIGINT => "SIGINT",
                    SIGTERM => "SIGTERM",
                    _ => "SIGHUP",
                };
                // Held until the process ends: no commit renames a file after this.
                let files = unfinished();
                if files.is_empty() {
                    eprintln!("cardray: interrupted ({name})");
                }
                for file in files.iter() {
                    let removed = std::fs::remove_file(&file.temp);
                    let state = if file.existed {
                        "is unchanged"
                    } else {
                        "was not written"
                    };
                    match removed {
                        Ok(()) => eprintln!(
                            "cardray: interrupted ({name}): removed the unfinished {}; {} {state}",
                            file.what,
                            file.shown.display()
                        ),
                        Err(e) => eprintln!(
                            "cardray: interrupted ({name}): could not remove {} ({}) for {}",
                            file.temp.display(),
                            plain(&e),
                            file.shown.display()
                        ),
                    }
                }
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

/// Where a file named `shown` really goes: symbolic links followed to the file they name
/// (which need not exist yet), at most 40 deep as the kernel does.
fn resolve(shown: &Path) -> io::Result<PathBuf> {
    let mut path = shown.to_owned();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&path)?;
                path = match path.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            Ok(m) if m.is_dir() => {
                return Err(io::Error::other("is a directory"));
            }
            Ok(m) if !m.is_file() => {
                return Err(io::Error::other(
                    "is not a regular file (cardray writes files whole, through a rename)",
                ));
            }
            Ok(_) => return Ok(path),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(path),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// The folder a file is in (`.` for a bare name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// IDAT chunk size of streamed PNGs.
const STREAM_CHUNK: u64 = 256 * 1024;

/// A file being written through a temporary file beside its destination: `commit` renames
/// it into place; dropped uncommitted (an error, a panic that unwinds) it is removed, and a
/// signal removes it too (see [`remove_unfinished_files_on_signals`]).
///
/// ```
/// use std::io::Write;
/// use cardray_host::output::AtomicFile;
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("table.csv");
/// let mut file = AtomicFile::create(&path)?;
/// file.writer().write_all(b"a,b\n")?;
/// assert!(!path.exists());
/// file.commit()?;
/// assert_eq!(std::fs::read(&path)?, b"a,b\n");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct AtomicFile {
    out: BufWriter<File>,
    /// `None` once renamed.
    temp: Option<tempfile::TempPath>,
    id: u64,
    /// The name the user gave.
    shown: PathBuf,
    /// The file it names, symbolic links followed.
    target: PathBuf,
}

impl AtomicFile {
    /// Creates the temporary file beside `path`'s target, with the target's permissions if
    /// it exists.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        Self::create_for(path, "file")
    }

    /// [`AtomicFile::create`], with what the file is for the signal's message.
    fn create_for(path: &Path, what: &'static str) -> Result<Self, OutputError> {
        let target = resolve(path).map_err(|e| OutputError::new(path, plain(&e)))?;
        let existing = std::fs::metadata(&target).ok().map(|m| m.permissions());
        let mut builder = tempfile::Builder::new();
        builder.prefix(".cardray-").suffix(".partial");
        // Temporary files are private (0600) by default; what is written here is not.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(Permissions::from_mode(0o644));
        }
        let mut files = unfinished();
        let temp = builder
            .tempfile_in(folder(&target))
            .map_err(|e| OutputError::io(path, "cannot create a file there", &e))?;
        let (file, temp) = temp.into_parts();
        let id = NEXT_ID.fetch_add(1, Ordering::Relaxed);
        files.push(Unfinished {
            id,
            temp: temp.to_path_buf(),
            shown: path.to_owned(),
            existed: existing.is_some(),
            what,
        });
        drop(files);
        let this = Self {
            out: BufWriter::with_capacity(1 << 16, file),
            temp: Some(temp),
            id,
            shown: path.to_owned(),
            target,
        };
        if let Some(permissions) = existing {
            this.out
                .get_ref()
                .set_permissions(permissions)
                .map_err(|e| OutputError::io(path, "cannot keep the file's permissions", &e))?;
        }
        Ok(this)
    }

    /// Where to write the contents.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.out
    }

    /// The path as the user gave it.
    pub fn path(&self) -> &Path {
        &self.shown
    }

    /// Writes out what is buffered and makes it durable, before the rename.
    fn prepare(&mut self) -> Result<(), OutputError> {
        self.out
            .flush()
            .and_then(|()| self.out.get_ref().sync_all())
            .map_err(|e| OutputError::io(&self.shown, "writing failed", &e))
    }

    /// Renames the prepared file into place; the caller holds the registry's lock.
    fn rename(&mut self, files: &mut Vec<Unfinished>) -> Result<(), OutputError> {
        files.retain(|f| f.id != self.id);
        let Some(temp) = self.temp.take() else {
            return Ok(());
        };
        temp.persist(&self.target)
            .map_err(|e| OutputError::io(&self.shown, "cannot put the file in place", &e.error))?;
        Ok(())
    }

    /// Writes out the contents and renames the file into place.
    pub fn commit(mut self) -> Result<(), OutputError> {
        self.prepare()?;
        self.rename(&mut unfinished())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let mut files = unfinished();
            // Removed under the lock, so a signal never reports a file already gone.
            drop(temp);
            files.retain(|f| f.id != self.id);
        }
    }
}

/// Writes the picture's header and rows to any writer, streaming: PPM as it comes, PNG
/// filtered and compressed row by row (the `png` crate's stream writer), so memory is a few
/// rows whatever the picture's size. The writer is owned (`'static`): the PNG encoder keeps
/// it until the picture is finished.
pub struct PictureWriter<W: Write + 'static> {
    encoder: Encoder<W>,
    width: u32,
    height: u32,
    rows_written: u32,
    /// A PNG row's bytes, reused.
    row_bytes: Vec<u8>,
}

enum Encoder<W: Write + 'static> {
    Ppm {
        out: W,
        ascii: bool,
    },
    Png {
        stream: Box<png::StreamWriter<'static, Shared<W>>>,
        out: Shared<W>,
    },
}

impl<W: Write + 'static> fmt::Debug for PictureWriter<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let format = match &self.encoder {
            Encoder::Ppm { ascii: false, .. } => "PPM (P6)",
            Encoder::Ppm { ascii: true, .. } => "PPM (P3)",
            Encoder::Png { .. } => "PNG",
        };
        f.debug_struct("PictureWriter")
            .field("format", &format)
            .field("width", &self.width)
            .field("height", &self.height)
            .field("rows_written", &self.rows_written)
            .finish_non_exhaustive()
    }
}

/// The writer the PNG stream writes into, shared so that [`PictureWriter::finish`] gets it
/// back from the encoder, which owns what it writes to. The first write error sticks: the
/// encoder ignores errors of what it writes when dropped (the end chunk), the picture does
/// not.
struct Shared<W>(Arc<Mutex<SharedState<W>>>);

struct SharedState<W> {
    out: W,
    failed: Option<io::Error>,
}

impl<W> Shared<W> {
    fn state(&self) -> MutexGuard<'_, SharedState<W>> {
        self.0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl<W: Write> Write for Shared<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut s = self.state();
        if let Some(e) = &s.failed {
            return Err(io::Error::new(e.kind(), plain(e)));
        }
        s.out.write(buf).inspect_err(|e| {
            let copy = io::Error::new(e.kind(), plain(e));
            s.failed = Some(copy);
        })
    }

    fn flush(&mut self) -> io::Result<()> {
        let mut s = self.state();
        if let Some(e) = &s.failed {
            return Err(io::Error::new(e.kind(), plain(e)));
        }
        s.out.flush()
    }
}

fn png_error(e: png::EncodingError) -> io::Error {
    match e {
        png::EncodingError::IoError(e) => e,
        other => io::Error::other(other),
    }
}

impl<W: Write + 'static> PictureWriter<W> {
    /// Starts a picture of `width x height` pixels in `format` (writes the PPM header, or
    /// PNG's signature and header chunk).
    pub fn new(mut out: W, format: PictureFormat, width: u32, height: u32) -> io::Result<Self> {
        let encoder = match format {
            PictureFormat::Ppm { ascii } => {
                let magic = if ascii { "P3" } else { "P6" };
                write!(out, "{magic}\n{width} {height}\n255\n")?;
                Encoder::Ppm { out, ascii }
            }
            PictureFormat::Png => {
                let out = Shared(Arc::new(Mutex::new(SharedState { out, failed: None })));
                let mut png = png::Encoder::new(Shared(Arc::clone(&out.0)), width, height);
                png.set_color(png::ColorType::Rgb);
                png.set_depth(png::BitDepth::Eight);
                // The `image` crate's defaults, which wrote cardray's PNGs before they were
                // streamed: fast (fdeflate) compression, adaptive filtering.
                png.set_compression(png::Compression::Fast);
                png.set_filter(png::Filter::Adaptive);
                let stream = png
                    .write_header()
                    .and_then(|w| w.into_stream_writer_with_size(STREAM_CHUNK as usize))
                    .map_err(png_error)?;
                Encoder::Png {
                    stream: Box::new(stream),
                    out,
                }
            }
        };
        Ok(Self {
            encoder,
            width,
            height,
            rows_written: 0,
            row_bytes: Vec::new(),
        })
    }

    /// Completes the picture (the PNG's last chunks) and returns the writer, flushed.
    pub fn finish(self) -> io::Result<W> {
        if self.rows_written != self.height {
            return Err(io::Error::other(format!(
                "picture incomplete: {} of {} rows",
                self.rows_written, self.height
            )));
        }
        let mut out = match self.encoder {
            Encoder::Ppm { out, .. } => out,
            Encoder::Png { stream, out } => {
                // Writes the last data chunk; the end chunk follows as the encoder drops.
                (*stream).finish().map_err(png_error)?;
                let state = Arc::try_unwrap(out.0)
                    .map_err(|_| io::Error::other("internal error: the PNG encoder lives on"))?
                    .into_inner()
                    .unwrap_or_else(|poisoned| poisoned.into_inner());
                if let Some(e) = state.failed {
                    return Err(e);
                }
                state.out
            }
        };
        out.flush()?;
        Ok(out)
    }
}

impl<W: Write + 'static> ScanlineSink for PictureWriter<W> {
    type Error = io::Error;

    fn write_scanline(&mut self, _y: u32, row: &[Rgb8]) -> io::Result<()> {
        if self.rows_written == self.height {
            return Err(io::Error::other(format!(
                "more rows than the picture's {}",
                self.height
            )));
        }
        match &mut self.encoder {
            Encoder::Ppm { out, ascii: false } => {
                for p in row {
                    out.write_all(&p.to_array())?;
                }
            }
            Encoder::Ppm { out, ascii: true } => {
                for p in row {
                    writeln!(out, "{} {} {}", p.r, p.g, p.b)?;
                }
            }
            Encoder::Png { stream, .. } => {
                if row.len() != self.width as usize {
                    return Err(io::Error::other(format!(
                        "a row of {} pixels in a picture {} wide",
                        row.len(),
                        self.width
                    )));
                }
                self.row_bytes.clear();
                self.row_bytes.extend(row.iter().flat_map(|p| p.to_array()));
                stream.write_all(&self.row_bytes)?;
            }
        }
        self.rows_written += 1;
        Ok(())
    }
}

/// A picture being written to a temporary file that becomes `path` on [`AtomicPicture::commit`]
/// and disappears if dropped uncommitted or the process is interrupted.
#[derive(Debug)]
pub struct AtomicPicture {
    writer: PictureWriter<AtomicFile>,
}

impl AtomicPicture {
    /// Creates the temporary file beside the destination and writes the header.
    pub fn create(
        path: &Path,
        format: PictureFormat,
        width: u32,
        height: u32,
    ) -> Result<Self, OutputError> {
        let file = AtomicFile::create_for(path, "picture")?;
        let writer = PictureWriter::new(file, format, width, height)
            .map_err(|e| OutputError::io(path, "writing failed", &e))?;
        Ok(Self { writer })
    }

    /// The sink the renderer writes rows into.
    pub fn sink(&mut self) -> &mut PictureWriter<AtomicFile> {
        &mut self.writer
    }

    /// Finishes the picture and renames it into place.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = match &self.writer.encoder {
            Encoder::Ppm { out, .. } => out.shown.clone(),
            Encoder::Png { out, .. } => out.state().out.shown.clone(),
        };
        self.writer
            .finish()
            .map_err(|e| OutputError::io(&path, "writing failed", &e))?
            .commit()
    }
}

/// The file a path names for comparing: symbolic links followed, the folder canonical.
fn identity(path: &Path) -> Option<PathBuf> {
    let target = resolve(path).ok()?;
    if let Ok(canonical) = target.canonicalize() {
        return Some(canonical);
    }
    let dir = folder(&target).canonicalize().ok()?;
    Some(dir.join(target.file_name()?))
}

/// Refuses an output that is one of the command's inputs, before any work, so a run never
/// writes over the file it reads (`cardray bake scene.toml -o scene.toml`), and two outputs
/// that are one file (`-o a.png --csv a.png`). Paths are compared with symbolic links
/// followed and folders canonicalised: `./scene.h`, `scene.h` and a symlink to it are the
/// same file. An output that does not exist yet is no input.
pub fn refuse_output_over_input(outputs: &[&Path], inputs: &[&Path]) -> Result<(), OutputError> {
    let mut seen: Vec<(PathBuf, &Path)> = Vec::with_capacity(outputs.len());
    for output in outputs {
        let Some(written) = identity(output) else {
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
        if let Some((_, first)) = seen.iter().find(|(id, _)| *id == written) {
            return Err(OutputError::new(
                output,
                format!(
                    "this output is also the output {}; choose another name",
                    first.display()
                ),
            ));
        }
        seen.push((written, output));
    }
    Ok(())
}

/// Writes `bytes` to a temporary file beside `path` and renames it into place, so a failed
/// run never leaves half a file (charts, tables, baked sources). The error does not repeat
/// the path (callers name it) and never names the temporary file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.writer()
        .write_all(bytes)
        .map_err(|e| io::Error::new(e.kind(), format!("writing failed: {}", plain(&e))))?;
    file.commit()?;
    Ok(())
}

/// Writes several files so that a failed run changes none of them: every file is first
/// written whole to a temporary file beside it, and only when all are written are they
/// renamed into place, one after another and without a signal between (a rename within a
/// directory does not run out of space; should one still fail, the files renamed before it
/// stay new).
pub fn write_all_atomically(files: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    let mut written = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        let mut file = AtomicFile::create(path)?;
        file.writer()
            .write_all(bytes)
            .map_err(|e| OutputError::io(path, "writing failed", &e))?;
        file.prepare()?;
        written.push(file);
    }
    let mut registry = unfinished();
    for file in &mut written {
        file.rename(&mut registry)?;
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

    #[test]
    fn two_outputs_that_are_one_file_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.png");
        let again = dir.path().join(".").join("a.png");
        let e = refuse_output_over_input(&[&a, &again], &[]).unwrap_err();
        assert_eq!(e.path, again);
        assert!(e.message.contains("is also the output"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_followed_and_permissions_are_kept() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("sub").join("real.csv");
        std::fs::create_dir(real.parent().unwrap()).unwrap();
        std::fs::write(&real, b"old").unwrap();
        std::fs::set_permissions(&real, Permissions::from_mode(0o600)).unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("sub/real.csv", &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        let mode = std::fs::metadata(&real).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o600);
        // A dangling link is followed to the file it names.
        let dangling = dir.path().join("dangling.csv");
        std::os::unix::fs::symlink("sub/new.csv", &dangling).unwrap();
        write_atomically(&dangling, b"made").unwrap();
        assert_eq!(
            std::fs::read(real.with_file_name("new.csv")).unwrap(),
            b"made"
        );
        assert_eq!(
            std::fs::read_dir(real.parent().unwrap()).unwrap().count(),
            2
        );
    }

    #[test]
    fn errors_name_the_users_path_and_leave_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no-such-folder").join("x.csv");
        let e = AtomicFile::create(&missing).unwrap_err();
        assert_eq!(e.path, missing);
        assert!(!e.message.contains(".partial"), "{e}");
        assert!(e.message.contains("No such file"), "{e}");
        let e = write_atomically(dir.path(), b"x").unwrap_err();
        assert_eq!(e.to_string(), "is a directory");
        // Two files, the second impossible: neither is written.
        let first = dir.path().join("first.csv");
        let e = write_all_atomically(&[(&first, b"1"), (&missing, b"2")]).unwrap_err();
        assert_eq!(e.path, missing);
        assert!(!first.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        // Other tests in this process may be writing their own files right now: only this
        // test's are looked for in the registry.
        assert!(
            !unfinished().iter().any(|f| f.temp.starts_with(dir.path())),
            "a temporary file of this test is still registered"
        );
    }

    #[test]
    fn a_streamed_png_has_the_pixels_and_rejects_a_bad_row() {
        let (w, h) = (37, 23);
        let pixel = |x: u32, y: u32| Rgb8::new((x * 7) as u8, (y * 11) as u8, (x ^ y) as u8);
        let mut writer = PictureWriter::new(Vec::new(), PictureFormat::Png, w, h).unwrap();
        for y in 0..h {
            let row: Vec<Rgb8> = (0..w).map(|x| pixel(x, y)).collect();
            writer.write_scanline(y, &row).unwrap();
        }
        assert!(writer.write_scanline(h, &[Rgb8::default(); 37]).is_err());
        let png = writer.finish().unwrap();
        assert!(png.len() as u64 <= PictureFormat::Png.max_bytes(w, h));
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        for (x, y, p) in img.enumerate_pixels() {
            assert_eq!(p.0, pixel(x, y).to_array());
        }
        let mut short = PictureWriter::new(Vec::new(), PictureFormat::Png, 2, 1).unwrap();
        assert!(short.write_scanline(0, &ROW[..1]).is_err());
    }

    #[test]
    fn a_failing_writer_fails_the_png() {
        struct Full(usize);
        impl Write for Full {
            fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
                if self.0 < buf.len() {
                    return Err(io::Error::other("device full"));
                }
                self.0 -= buf.len();
                Ok(buf.len())
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let mut writer = PictureWriter::new(Full(60), PictureFormat::Png, 64, 64).unwrap();
        let row = [Rgb8::new(9, 200, 31); 64];
        let mut failed = false;
        for y in 0..64 {
            failed |= writer.write_scanline(y, &row).is_err();
        }
        let finished = writer.finish();
        assert!(failed || finished.is_err());
        if let Err(e) = finished {
            assert!(e.to_string().contains("device full") || e.to_string().contains("incomplete"));
        }
    }

    #[test]
    fn max_bytes_bounds_the_formats() {
        assert_eq!(
            PictureFormat::Ppm { ascii: false }.max_bytes(48, 7),
            2 + 1 + 4 + 1 + 4 + 3 * 48 * 7
        );
        assert_eq!(
            PictureFormat::Ppm { ascii: false }.max_bytes(65535, 65535),
            15 + 4 + 3 * 65535 * 65535
        );
        assert!(PictureFormat::Ppm { ascii: true }.max_bytes(3, 3) >= 11 + 9 * 12);
    }
}
