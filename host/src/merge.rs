//! `cardray merge`: band files (see [`crate::band`]) back into the one picture, exactly the
//! bytes the whole render would have written.
//!
//! Every part is checked before the picture is started: all from one render (the same
//! scene and mesh bytes, picture size, band count and byte-affecting settings), every band
//! present once, every file the length its header asks for. Each band's checksum is then
//! checked as its rows are written; any failure leaves no output file.

use std::io::Read;
use std::path::{Path, PathBuf};

use cardray::{Rgb8, ScanlineSink};

use crate::band::{self, BandSpec, Header, MAX_HEADER, TRAILER_LEN};
use crate::output::{AtomicPicture, PictureFormat, refuse_output_over_input};

/// What a merge wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Merged {
    /// The picture's width.
    pub width: u32,
    /// The picture's height.
    pub height: u32,
    /// How many bands it was made of.
    pub bands: u32,
}

/// Merges the band files `parts` (in any order) into the picture `out` (`.ppm` or `.png`;
/// `ascii` for P3). The error names the file and what is wrong.
pub fn merge(parts: &[PathBuf], out: &Path, ascii: bool) -> Result<Merged, String> {
    let format = PictureFormat::from_path(out, ascii).map_err(|e| e.to_string())?;
    if parts.is_empty() {
        return Err("merge: no band files given".to_owned());
    }
    let inputs: Vec<&Path> = parts.iter().map(PathBuf::as_path).collect();
    refuse_output_over_input(&[out], &inputs).map_err(|e| e.to_string())?;
    let headers = parts
        .iter()
        .map(|p| header_of(p).map(|h| (p.as_path(), h)))
        .collect::<Result<Vec<_>, _>>()?;
    let ordered = check_parts(&headers)?;
    let render = &headers[0].1.render;
    let (width, height) = (render.width, render.height);
    let mut picture =
        AtomicPicture::create(out, format, width, height).map_err(|e| e.to_string())?;
    let mut row = vec![Rgb8::default(); width as usize];
    for (path, expected) in ordered {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let band = band::read(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        if band.header != *expected {
            return Err(format!(
                "{}: changed while it was being merged; merge again",
                path.display()
            ));
        }
        for (y, pixels) in band
            .header
            .rows()
            .zip(band.pixels.chunks_exact(width as usize * 3))
        {
            for (p, rgb) in row.iter_mut().zip(pixels.chunks_exact(3)) {
                *p = Rgb8::new(rgb[0], rgb[1], rgb[2]);
            }
            picture
                .sink()
                .write_scanline(y, &row)
                .map_err(|e| format!("{}: writing failed at row {y}: {e}", out.display()))?;
        }
    }
    picture.commit().map_err(|e| e.to_string())?;
    Ok(Merged {
        width,
        height,
        bands: headers[0].1.band.count,
    })
}

/// A part's header, and its length checked against the file's (a truncated copy is found
/// before any picture is started).
fn header_of(path: &Path) -> Result<Header, String> {
    let named = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| named(&e))?;
    let len = file.metadata().map_err(|e| named(&e))?.len();
    let mut start = Vec::new();
    file.take(MAX_HEADER as u64)
        .read_to_end(&mut start)
        .map_err(|e| named(&e))?;
    let (header, header_len) = band::read_header(&start).map_err(|e| named(&e))?;
    let expected = header_len as u64 + header.pixel_len() + TRAILER_LEN as u64;
    if len < expected {
        return Err(named(&band::BandError::Truncated { len, expected }));
    }
    if len > expected {
        return Err(named(&band::BandError::TooLong { len, expected }));
    }
    Ok(header)
}

/// Refuses parts of different renders, a band given twice and missing bands; the parts in
/// band order.
fn check_parts<'p>(parts: &'p [(&'p Path, Header)]) -> Result<Vec<(&'p Path, &'p Header)>, String> {
    let (first_path, first) = &parts[0];
    for (path, header) in &parts[1..] {
        if let Some(difference) = first.difference(header) {
            return Err(format!(
                "{} is not from the render of {}: {difference}",
                path.display(),
                first_path.display()
            ));
        }
    }
    let count = first.band.count;
    let mut slots: Vec<Option<&Path>> = vec![None; count as usize];
    for (path, header) in parts {
        let slot = &mut slots[header.band.index as usize];
        if let Some(earlier) = slot {
            return Err(format!(
                "band {} is given twice: {} and {}",
                header.band,
                earlier.display(),
                path.display()
            ));
        }
        *slot = Some(path);
    }
    let missing: Vec<u32> = (0..count)
        .filter(|&i| slots[i as usize].is_none())
        .collect();
    if !missing.is_empty() {
        let height = first.render.height;
        let list = missing
            .iter()
            .take(8)
            .map(|&i| {
                let spec = BandSpec { index: i, count };
                let rows = spec.rows(height);
                format!("{spec} (rows {}..{})", rows.start, rows.end)
            })
            .collect::<Vec<_>>()
            .join(", ");
        let more = if missing.len() > 8 {
            format!(" and {} more", missing.len() - 8)
        } else {
            String::new()
        };
        return Err(format!(
            "{} of {count} bands missing: {list}{more}",
            missing.len()
        ));
    }
    let mut ordered: Vec<(&Path, &Header)> = parts.iter().map(|(p, h)| (*p, h)).collect();
    ordered.sort_by_key(|(_, h)| h.band.index);
    Ok(ordered)
}
