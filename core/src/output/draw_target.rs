//! Scanlines into an [embedded-graphics] display: [`DrawTargetSink`] (feature
//! `embedded-graphics`).
//!
//! Display drivers implement `DrawTarget::fill_contiguous` as their fast path: one address
//! window, then a stream of colours. The renderer produces exactly that, a row at a time, so
//! the adapter hands each finished row to `fill_contiguous` as a `width x 1` rectangle. The
//! display needs no frame buffer and the firmware keeps its one row of RAM.
//!
//! Colours: [`Rgb888`] takes the picture's bytes as they are. [`Rgb565`] keeps 5, 6 and 5
//! bits, rounded to nearest, or with [`Dither::Bayer4`] an ordered 4 x 4 Bayer dither that
//! trades banding in smooth gradients for a fixed fine pattern. The dither depends only on
//! the pixel's position in the picture, so the same picture always gives the same display
//! contents. Other colour types can take part by implementing [`FromRgb8`].
//!
//! [embedded-graphics]: https://docs.rs/embedded-graphics

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::pixelcolor::{Rgb565, Rgb888};
use embedded_graphics_core::primitives::Rectangle;

use super::sink::{Rgb8, ScanlineSink};

/// How a pixel's 8-bit channels are reduced to a display with fewer bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Dither {
    /// Each channel rounded to the nearest level.
    #[default]
    None,
    /// Ordered dithering with the 4 x 4 Bayer matrix, by the pixel's picture position.
    Bayer4,
}

/// The 4 x 4 Bayer matrix: thresholds 0..16, indexed by `[y % 4][x % 4]`.
const BAYER4: [[u8; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];

impl Dither {
    /// The threshold, in sixteenths, for the pixel at `(x, y)` of the picture.
    fn threshold(self, x: u32, y: u32) -> Option<u8> {
        match self {
            Self::None => None,
            Self::Bayer4 => BAYER4
                .get((y % 4) as usize)
                .and_then(|row| row.get((x % 4) as usize))
                .copied(),
        }
    }

    /// `value` (0..=255) reduced to `0..=max`: rounded to nearest, or, with a threshold
    /// `t`, `floor(value * max / 255 + (2t + 1) / 32)`.
    fn reduce(self, value: u8, max: u8, x: u32, y: u32) -> u8 {
        let (value, max) = (u32::from(value), u32::from(max));
        let level = match self.threshold(x, y) {
            None => (value * max * 2 + 255) / 510,
            Some(t) => (value * max * 32 + 255 * (2 * u32::from(t) + 1)) / (255 * 32),
        };
        // Both forms stay within 0..=max; `min` documents it and keeps the cast exact.
        level.min(max) as u8
    }
}

/// A display colour that a rendered pixel converts to.
pub trait FromRgb8: Sized {
    /// The colour of picture pixel `(x, y)` whose rendered value is `pixel`. Formats with
    /// fewer than 8 bits per channel apply `dither`; exact ones ignore it.
    fn from_rgb8(pixel: Rgb8, x: u32, y: u32, dither: Dither) -> Self;
}

impl FromRgb8 for Rgb888 {
    #[inline]
    fn from_rgb8(pixel: Rgb8, _x: u32, _y: u32, _dither: Dither) -> Self {
        Rgb888::new(pixel.r, pixel.g, pixel.b)
    }
}

impl FromRgb8 for Rgb565 {
    #[inline]
    fn from_rgb8(pixel: Rgb8, x: u32, y: u32, dither: Dither) -> Self {
        Rgb565::new(
            dither.reduce(pixel.r, 31, x, y),
            dither.reduce(pixel.g, 63, x, y),
            dither.reduce(pixel.b, 31, x, y),
        )
    }
}

/// A [`ScanlineSink`] that draws each row into an embedded-graphics [`DrawTarget`] with one
/// `fill_contiguous` call, at `origin + (0, y)`.
///
/// ```
/// use cardray::{minray, output, Rgb8, Vec3};
/// use embedded_graphics_core::pixelcolor::Rgb565;
/// use embedded_graphics_core::prelude::*;
/// # use core::convert::Infallible;
/// # use embedded_graphics_core::primitives::Rectangle;
/// # struct Display([Rgb565; 160 * 128]);
/// # impl OriginDimensions for Display { fn size(&self) -> Size { Size::new(160, 128) } }
/// # impl DrawTarget for Display {
/// #     type Color = Rgb565;
/// #     type Error = Infallible;
/// #     fn draw_iter<I: IntoIterator<Item = Pixel<Rgb565>>>(&mut self, pixels: I) -> Result<(), Infallible> {
/// #         for Pixel(p, c) in pixels { self.0[p.y as usize * 160 + p.x as usize] = c; }
/// #         Ok(())
/// #     }
/// # }
/// # let mut display = Display([Rgb565::BLACK; 160 * 128]);
///
/// static SPHERES: [minray::Sphere<f32>; 2] = [
///     minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
///     minray::Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
/// ];
/// static SCENE: minray::Scene<'static, f32> = minray::Scene::new(&SPHERES, Vec3::new(0.02, 0.02, 0.02), 25.0);
///
/// // A 160 x 128 display (`display` is any DrawTarget<Color = Rgb565>, e.g. an ST7735 driver).
/// let settings = minray::Settings { width: 160, height: 128, ..minray::Settings::square::<f32>(0, 3, minray::Variant::Card) };
/// let mut row = [Rgb8::default(); 160];
/// let mut sink = output::DrawTargetSink::new(&mut display).dithered();
/// minray::Renderer::new(&SCENE, &settings)?.render(&mut row, &mut sink)?;
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct DrawTargetSink<'d, D> {
    target: &'d mut D,
    origin: Point,
    dither: Dither,
}

impl<'d, D> DrawTargetSink<'d, D>
where
    D: DrawTarget,
    D::Color: FromRgb8,
{
    /// Draws the picture with its top-left corner at the display's `(0, 0)`, undithered.
    pub fn new(target: &'d mut D) -> Self {
        Self {
            target,
            origin: Point::zero(),
            dither: Dither::None,
        }
    }

    /// Draws the picture with its top-left corner at `origin`.
    #[must_use]
    pub fn at(self, origin: Point) -> Self {
        Self { origin, ..self }
    }

    /// Uses ordered (Bayer 4 x 4) dithering for colour formats with fewer than 8 bits per
    /// channel.
    #[must_use]
    pub fn dithered(self) -> Self {
        self.with_dither(Dither::Bayer4)
    }

    /// Uses `dither` for colour formats with fewer than 8 bits per channel.
    #[must_use]
    pub fn with_dither(self, dither: Dither) -> Self {
        Self { dither, ..self }
    }

    /// The display, back.
    pub fn into_inner(self) -> &'d mut D {
        self.target
    }
}

impl<D> ScanlineSink for DrawTargetSink<'_, D>
where
    D: DrawTarget,
    D::Color: FromRgb8,
{
    type Error = D::Error;

    fn write_scanline(&mut self, y: u32, row: &[Rgb8]) -> Result<(), D::Error> {
        // Rows are at most `MAX_SIDE` (65,535) pixels wide and high, so the conversions to
        // the display's i32 / u32 coordinates are exact.
        let top_left = self.origin + Point::new(0, y as i32);
        let area = Rectangle::new(top_left, Size::new(row.len() as u32, 1));
        let dither = self.dither;
        let colors = (0u32..)
            .zip(row)
            .map(|(x, &pixel)| D::Color::from_rgb8(pixel, x, y, dither));
        self.target.fill_contiguous(&area, colors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embedded_graphics_core::pixelcolor::RgbColor;

    #[test]
    fn rgb888_is_exact_and_rgb565_rounds_to_nearest() {
        let p = Rgb8::new(1, 128, 255);
        assert_eq!(
            Rgb888::from_rgb8(p, 3, 7, Dither::Bayer4),
            Rgb888::new(1, 128, 255)
        );
        let c = Rgb565::from_rgb8(p, 0, 0, Dither::None);
        // 1 * 31 / 255 = 0.12 -> 0; 128 * 63 / 255 = 31.6 -> 32; 255 -> 31.
        assert_eq!((c.r(), c.g(), c.b()), (0, 32, 31));
        for v in 0..=255u8 {
            let level = Dither::None.reduce(v, 31, 0, 0);
            let exact = f64::from(v) * 31.0 / 255.0;
            assert!((f64::from(level) - exact).abs() <= 0.5, "{v}: {level}");
        }
    }

    #[test]
    fn bayer_dither_averages_to_the_value_and_keeps_the_extremes() {
        for max in [31u8, 63] {
            for v in 0..=255u8 {
                let sum: u32 = (0..4)
                    .flat_map(|y| (0..4).map(move |x| (x, y)))
                    .map(|(x, y)| u32::from(Dither::Bayer4.reduce(v, max, x, y)))
                    .sum();
                // The mean over the 16 cells is the value to within 1/32 of a level.
                let mean = f64::from(sum) / 16.0;
                let exact = f64::from(v) * f64::from(max) / 255.0;
                assert!(
                    (mean - exact).abs() <= 1.0 / 32.0 + 1e-12,
                    "{v}/{max}: {mean}"
                );
            }
            assert!((0..16).all(|i| Dither::Bayer4.reduce(0, max, i % 4, i / 4) == 0));
            assert!((0..16).all(|i| Dither::Bayer4.reduce(255, max, i % 4, i / 4) == max));
        }
        // The pattern repeats every 4 pixels in both directions.
        for (x, y) in [(0, 0), (1, 2), (3, 3)] {
            assert_eq!(
                Dither::Bayer4.reduce(100, 31, x, y),
                Dither::Bayer4.reduce(100, 31, x + 4, y + 8)
            );
        }
    }
}
