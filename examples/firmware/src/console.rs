//! Semihosting output without `core::fmt`: the PPM stream on stdout, `key: value` lines on
//! stderr. Formatting numbers by hand keeps `core::fmt` (a few KB of flash, and panicking
//! paths) out of the firmware; writing each part of a line as it is (no line buffer) keeps
//! out `memcpy` and `memset` (about 1 KB on the Cortex-M0).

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

/// Writes all of `bytes` to the semihosting stdout, QEMU's standard output, where the picture
/// goes. Each call opens the stdout it writes to (and closes it), as each report line opens
/// its stderr ([`Report`]): a handle kept by the caller and written through a `&mut` would
/// leave semihosting's check that its descriptor is not -1 unproved, and a reachable panic
/// in the image. Out of line: one copy of the semihosting calls for the header and the rows.
#[cfg(not(feature = "oled"))]
#[inline(never)]
pub(crate) fn write_stdout(bytes: &[u8]) -> Result<(), ()> {
    let mut out = io::stdout().map_err(|_| ())?;
    write_all(&mut out, bytes)
}

/// Writes `parts` one after another to the semihosting stderr, ignoring failure (there is
/// nowhere to report it). The parts are written as they are: no line buffer to fill, copy
/// or clear, which keeps `memcpy` and `memset` out of a small firmware.
#[inline(never)]
pub(crate) fn error_parts(parts: &[&[u8]]) {
    if let Ok(mut err) = io::stderr() {
        for part in parts {
            let _ = write_all(&mut err, part);
        }
    }
}

/// Writes `bytes` to the semihosting stderr, ignoring failure.
pub(crate) fn raw_error(bytes: &[u8]) {
    error_parts(&[bytes]);
}

/// `prefix message\n` on stderr.
pub(crate) fn error(prefix: &[u8], message: &[u8]) {
    error_parts(&[prefix, message, b"\n"]);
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

/// The most decimal digits of a `u64`.
pub(crate) const DIGITS: usize = 20;

/// `n` in decimal, written into `digits`; the digits used. By subtracting powers of ten: no
/// 64-bit division routine needed.
#[inline(never)]
pub(crate) fn decimal(mut n: u64, digits: &mut [u8; DIGITS]) -> &[u8] {
    let mut len = 0;
    for &power in &POWERS_OF_TEN {
        let mut digit = b'0';
        while n >= power {
            n -= power;
            digit += 1;
        }
        if digit != b'0' || len > 0 || power == 1 {
            if let Some(slot) = digits.get_mut(len) {
                *slot = digit;
            }
            len += 1;
        }
    }
    digits.get(..len).unwrap_or(&[])
}

/// `key: value` lines on stderr.
///
/// Each line opens the stderr it writes to: a handle kept in the `Report` and written through
/// a `&mut` would leave semihosting's check that its descriptor is not -1 unproved, and a
/// reachable panic in the image.
pub(crate) struct Report;

impl Report {
    pub(crate) fn open() -> Self {
        Self
    }

    #[inline(never)]
    pub(crate) fn text(&mut self, key: &str, value: &[u8]) {
        error_parts(&[key.as_bytes(), b": ", value, b"\n"]);
    }

    #[inline(never)]
    pub(crate) fn number(&mut self, key: &str, value: u64) {
        let mut digits = [0; DIGITS];
        self.text(key, decimal(value, &mut digits));
    }
}
