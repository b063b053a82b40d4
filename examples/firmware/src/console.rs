//! Semihosting output without `core::fmt`: the PPM stream on stdout, `key: value` lines on
//! stderr. Formatting numbers by hand keeps `core::fmt` (a few KB of flash, and panicking
//! paths) out of the firmware.

use semihosting::io;

/// Writes all of `bytes` to `out` (a short write is retried with the rest).
fn write_all<W: io::Write>(out: &mut W, mut bytes: &[u8]) -> Result<(), ()> {
    while !bytes.is_empty() {
        match out.write(bytes) {
            Ok(n) if n > 0 => bytes = bytes.get(n..).ok_or(())?,
            _ => return Err(()),
        }
    }
    Ok(())
}

/// The semihosting stdout, QEMU's standard output: where the picture goes.
pub(crate) struct Stdout(io::Stdout);

impl Stdout {
    pub(crate) fn open() -> Option<Self> {
        io::stdout().ok().map(Self)
    }

    pub(crate) fn write(&mut self, bytes: &[u8]) -> Result<(), ()> {
        write_all(&mut self.0, bytes)
    }
}

/// Writes `bytes` to the semihosting stderr, ignoring failure (there is nowhere to report it).
pub(crate) fn raw_error(bytes: &[u8]) {
    if let Ok(mut err) = io::stderr() {
        let _ = write_all(&mut err, bytes);
    }
}

/// `prefix message\n` on stderr.
pub(crate) fn error(prefix: &[u8], message: &[u8]) {
    let mut line = Line::new();
    line.text(prefix);
    line.text(message);
    line.text(b"\n");
    raw_error(line.as_bytes());
}

/// 10^19 down to 1: the place values of a `u64` in decimal.
const POWERS_OF_TEN: [u64; 20] = {
    let mut powers = [1u64; 20];
    let mut i = 19;
    while i > 0 {
        i -= 1;
        powers[i] = powers[i + 1] * 10;
    }
    powers
};

/// A line of text in a fixed buffer; what does not fit is cut off.
pub(crate) struct Line {
    bytes: [u8; 120],
    len: usize,
}

impl Line {
    pub(crate) const fn new() -> Self {
        Self {
            bytes: [0; 120],
            len: 0,
        }
    }

    pub(crate) fn text(&mut self, text: &[u8]) {
        for &b in text {
            if let Some(slot) = self.bytes.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
        }
    }

    /// `n` in decimal, by subtracting powers of ten (no 64-bit division routine needed).
    #[inline(never)]
    pub(crate) fn number(&mut self, mut n: u64) {
        let mut started = false;
        for &power in &POWERS_OF_TEN {
            let mut digit = b'0';
            while n >= power {
                n -= power;
                digit += 1;
            }
            if digit != b'0' || started || power == 1 {
                started = true;
                self.text(&[digit]);
            }
        }
    }

    pub(crate) fn as_bytes(&self) -> &[u8] {
        self.bytes.get(..self.len).unwrap_or(&[])
    }
}

/// `key: value` lines on stderr.
pub(crate) struct Report;

impl Report {
    pub(crate) fn open() -> Self {
        Self
    }

    fn start(key: &str) -> Line {
        let mut line = Line::new();
        line.text(key.as_bytes());
        line.text(b": ");
        line
    }

    fn finish(mut line: Line) {
        line.text(b"\n");
        raw_error(line.as_bytes());
    }

    #[inline(never)]
    pub(crate) fn text(&mut self, key: &str, value: &[u8]) {
        let mut line = Self::start(key);
        line.text(value);
        Self::finish(line);
    }

    #[inline(never)]
    pub(crate) fn number(&mut self, key: &str, value: u64) {
        let mut line = Self::start(key);
        line.number(value);
        Self::finish(line);
    }
}
