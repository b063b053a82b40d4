//! Where the picture goes: one scanline at a time.

/// One output pixel: 8-bit red, green, blue.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Rgb8 {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
}

impl Rgb8 {
    /// A pixel from its channels.
    pub const fn new(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b }
    }

    /// The channels as `[r, g, b]`, the byte order of a binary PPM.
    pub const fn to_array(self) -> [u8; 3] {
        [self.r, self.g, self.b]
    }
}

/// A receiver of finished scanlines, shaped like embedded-graphics' `DrawTarget`: one
/// required method. The renderer calls it once per row, top row first, with a row of
/// exactly the picture's width; an error stops rendering and is returned to the caller.
///
/// The pixels live in a buffer the caller lends the renderer, so a sink never needs more
/// memory than it chooses: a serial link can send each row and forget it.
///
/// ```
/// use cardray::{Rgb8, ScanlineSink};
///
/// /// Counts the bright pixels of each row.
/// struct Brightness(u32);
///
/// impl ScanlineSink for Brightness {
///     type Error = core::convert::Infallible;
///     fn write_scanline(&mut self, _y: u32, row: &[Rgb8]) -> Result<(), Self::Error> {
///         self.0 += row.iter().filter(|p| p.g > 128).count() as u32;
///         Ok(())
///     }
/// }
/// ```
pub trait ScanlineSink {
    /// What can go wrong in the sink (I/O, a full buffer, a display bus error).
    type Error;

    /// Receives row `y` (0 at the top) of the picture.
    fn write_scanline(&mut self, y: u32, row: &[Rgb8]) -> Result<(), Self::Error>;
}

impl<S: ScanlineSink + ?Sized> ScanlineSink for &mut S {
    type Error = S::Error;
    fn write_scanline(&mut self, y: u32, row: &[Rgb8]) -> Result<(), Self::Error> {
        (**self).write_scanline(y, row)
    }
}

/// A sink made from a closure `FnMut(y, row) -> Result<(), E>`.
///
/// ```
/// use cardray::{FnSink, Rgb8, ScanlineSink};
/// let mut rows = 0;
/// let mut sink = FnSink(|_y: u32, _row: &[Rgb8]| -> Result<(), ()> {
///     rows += 1;
///     Ok(())
/// });
/// sink.write_scanline(0, &[Rgb8::new(1, 2, 3)])?;
/// drop(sink);
/// assert_eq!(rows, 1);
/// # Ok::<(), ()>(())
/// ```
#[derive(Debug)]
pub struct FnSink<F>(pub F);

impl<F, E> ScanlineSink for FnSink<F>
where
    F: FnMut(u32, &[Rgb8]) -> Result<(), E>,
{
    type Error = E;
    fn write_scanline(&mut self, y: u32, row: &[Rgb8]) -> Result<(), E> {
        (self.0)(y, row)
    }
}
