//! The pixel pipeline both renderers share: pixels into rows, rows into a sink.
//!
//! A renderer is anything that colours pixel `(x, y)` ([`PixelRenderer`]); [`render_rows`]
//! walks the picture top to bottom with one caller-owned row of pixel memory and hands each
//! finished row to a [`ScanlineSink`]. The limits every render obeys live here too: the
//! recursion depth ([`MAX_DEPTH`]) and the picture size ([`MAX_SIDE`], [`check_size`]).

use crate::error::{RenderError, SceneError};
use crate::output::{Rgb8, ScanlineSink};

/// The deepest recursion the renderer accepts. Each level of [`crate::minray::Settings::depth`] (and the lecture renderer's)
/// costs one frame of `trace` on the stack, so this bounds the stack a render can take.
pub const MAX_DEPTH: u32 = 16;

/// The largest picture side the renderers accept (pixel offsets must stay exact in every
/// number format, and `f32` holds integers exactly only below 2^24).
pub const MAX_SIDE: u32 = 65_535;

/// Both sides at least 1 and at most [`MAX_SIDE`].
pub fn check_size(width: u32, height: u32) -> Result<(), SceneError> {
    if width == 0 || height == 0 {
        return Err(SceneError::EmptyPicture { width, height });
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(SceneError::PictureTooLarge {
            width,
            height,
            max: MAX_SIDE,
        });
    }
    Ok(())
}

/// Anything that renders a picture pixel by pixel: minray's [`crate::minray::Renderer`] and the lecture's
/// [`crate::whitted::Renderer`]. [`render_rows`] turns one into scanlines.
pub trait PixelRenderer {
    /// Picture width.
    fn width(&self) -> u32;
    /// Picture height.
    fn height(&self) -> u32;
    /// Pixel `(x, y)` and how many camera rays it took.
    fn pixel_and_samples(&self, x: u32, y: u32) -> (Rgb8, u32);

    /// Row `y` into `row` (the width long), returning the camera rays it took: pixel by
    /// pixel unless a renderer has a faster way to the same bytes.
    fn render_row(&self, y: u32, row: &mut [Rgb8]) -> u64 {
        let mut samples = 0;
        for (x, pixel) in (0..self.width()).zip(row.iter_mut()) {
            let (p, n) = self.pixel_and_samples(x, y);
            *pixel = p;
            samples += u64::from(n);
        }
        samples
    }
}

/// What a render cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    /// Pixels rendered.
    pub pixels: u64,
    /// Camera rays traced (equal to `pixels` with one ray per pixel).
    pub samples: u64,
}

/// Renders every row of `source` top to bottom into `sink`, using `row` (at least the
/// picture width long) as the only pixel memory.
pub fn render_rows<P: PixelRenderer + ?Sized, S: ScanlineSink + ?Sized>(
    source: &P,
    row: &mut [Rgb8],
    sink: &mut S,
) -> Result<RenderStats, RenderError<S::Error>> {
    let width = source.width();
    let len = row.len();
    let row = row
        .get_mut(..width as usize)
        .ok_or(SceneError::RowBufferTooShort { width, len })?;
    let mut stats = RenderStats::default();
    for y in 0..source.height() {
        // Pixel by pixel here (not `render_row`): the loop firmware runs, as measured.
        for (x, pixel) in (0..width).zip(row.iter_mut()) {
            let (p, n) = source.pixel_and_samples(x, y);
            *pixel = p;
            stats.samples += u64::from(n);
        }
        stats.pixels += u64::from(width);
        sink.write_scanline(y, row)
            .map_err(|error| RenderError::Sink { row: y, error })?;
    }
    Ok(stats)
}
