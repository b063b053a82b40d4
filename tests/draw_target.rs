//! The embedded-graphics adapter (`cardray::output::DrawTargetSink`, core feature
//! `embedded-graphics`) draws the same picture as the PPM path, pixel for pixel: into
//! embedded-graphics' own `MockDisplay`, and into a 160 x 128 frame buffer that, like a
//! display driver, implements the `fill_contiguous` fast path.

use std::path::Path;

use cardray::{Rgb8, Vec3, minray, output};
use cardray_host::output::{PictureFormat, PictureWriter, read_ppm};
use cardray_host::scene_file::{self, SceneFile};
use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{Rgb565, Rgb888};
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;

fn minray() -> SceneFile {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenes/minray.h");
    scene_file::load(&path).unwrap()
}

fn settings(width: u32, height: u32) -> minray::Settings {
    minray::Settings {
        width,
        height,
        ..minray::Settings::square::<f32>(0, 3, minray::Variant::Listing)
    }
}

/// Renders the scene in f32 through the host's PPM writer and returns the pixel bytes.
fn ppm_pixels(file: &SceneFile, settings: &minray::Settings) -> Vec<u8> {
    let spheres: Vec<minray::Sphere<f32>> =
        file.spheres.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
    let renderer = minray::Renderer::new(&scene, settings).unwrap();
    let format = PictureFormat::Ppm { ascii: false };
    let mut writer =
        PictureWriter::new(Vec::new(), format, settings.width, settings.height).unwrap();
    let mut row = vec![Rgb8::default(); settings.width as usize];
    renderer.render(&mut row, &mut writer).unwrap();
    let bytes = writer.finish().unwrap();
    let (w, h, pixels) = read_ppm(&bytes).unwrap();
    assert_eq!((w, h), (settings.width, settings.height));
    pixels.to_vec()
}

/// Renders the same scene through `output::DrawTargetSink` into `display`.
fn draw<D>(file: &SceneFile, settings: &minray::Settings, sink: output::DrawTargetSink<'_, D>)
where
    D: DrawTarget,
    D::Color: cardray::output::FromRgb8,
    D::Error: std::fmt::Debug,
{
    let spheres: Vec<minray::Sphere<f32>> =
        file.spheres.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
    let renderer = minray::Renderer::new(&scene, settings).unwrap();
    let mut row = vec![Rgb8::default(); settings.width as usize];
    let mut sink = sink;
    renderer.render(&mut row, &mut sink).unwrap();
}

/// A frame buffer with the fast path a display driver has: `fill_contiguous` writes a
/// window in one go. It counts the calls, and refuses pixels outside itself.
struct Framebuffer<C> {
    size: Size,
    pixels: Vec<C>,
    fills: usize,
    single_pixels: usize,
}

impl<C: PixelColor + Default> Framebuffer<C> {
    fn new(width: u32, height: u32) -> Self {
        Self {
            size: Size::new(width, height),
            pixels: vec![C::default(); (width * height) as usize],
            fills: 0,
            single_pixels: 0,
        }
    }

    fn at(&self, x: u32, y: u32) -> C {
        self.pixels[(y * self.size.width + x) as usize]
    }
}

impl<C: PixelColor> OriginDimensions for Framebuffer<C> {
    fn size(&self) -> Size {
        self.size
    }
}

impl<C: PixelColor> DrawTarget for Framebuffer<C> {
    type Color = C;
    type Error = String;

    fn draw_iter<I: IntoIterator<Item = Pixel<C>>>(&mut self, pixels: I) -> Result<(), String> {
        for Pixel(p, c) in pixels {
            self.single_pixels += 1;
            let (x, y) = (p.x as u32, p.y as u32);
            if p.x < 0 || p.y < 0 || x >= self.size.width || y >= self.size.height {
                return Err(format!("pixel {p:?} outside the display"));
            }
            self.pixels[(y * self.size.width + x) as usize] = c;
        }
        Ok(())
    }

    fn fill_contiguous<I: IntoIterator<Item = C>>(
        &mut self,
        area: &Rectangle,
        colors: I,
    ) -> Result<(), String> {
        self.fills += 1;
        if !self.bounding_box().contains(area.top_left)
            || !self
                .bounding_box()
                .contains(area.bottom_right().unwrap_or(area.top_left))
        {
            return Err(format!("{area:?} outside the display"));
        }
        let mut colors = colors.into_iter();
        for p in area.points() {
            let c = colors.next().ok_or("too few colours")?;
            self.pixels[(p.y as u32 * self.size.width + p.x as u32) as usize] = c;
        }
        match colors.next() {
            None => Ok(()),
            Some(_) => Err("too many colours".to_owned()),
        }
    }
}

#[test]
fn mock_display_rgb888_equals_the_ppm_pixel_for_pixel() {
    let file = minray();
    // MockDisplay is 64 x 64; the picture is not square, to catch swapped axes.
    let settings = settings(64, 48);
    let ppm = ppm_pixels(&file, &settings);
    let mut display = MockDisplay::<Rgb888>::new();
    draw(&file, &settings, output::DrawTargetSink::new(&mut display));
    for y in 0..48 {
        for x in 0..64 {
            let i = (y * 64 + x) as usize * 3;
            let want = Rgb888::new(ppm[i], ppm[i + 1], ppm[i + 2]);
            assert_eq!(
                display.get_pixel(Point::new(x, y)),
                Some(want),
                "({x}, {y})"
            );
        }
    }
    // Nothing below the picture was touched.
    assert_eq!(display.get_pixel(Point::new(0, 48)), None);
}

#[test]
fn a_160x128_display_gets_one_fill_per_row_in_rgb888_and_rgb565() {
    let file = minray();
    let settings = settings(160, 128);
    let ppm = ppm_pixels(&file, &settings);
    let pixel = |x: u32, y: u32| {
        let i = (y * 160 + x) as usize * 3;
        (ppm[i], ppm[i + 1], ppm[i + 2])
    };

    let mut fb = Framebuffer::<Rgb888>::new(160, 128);
    draw(&file, &settings, output::DrawTargetSink::new(&mut fb));
    assert_eq!((fb.fills, fb.single_pixels), (128, 0));
    for y in 0..128 {
        for x in 0..160 {
            let (r, g, b) = pixel(x, y);
            assert_eq!(fb.at(x, y), Rgb888::new(r, g, b), "({x}, {y})");
        }
    }

    // Rgb565 without dithering: each channel rounded to nearest, as embedded-graphics'
    // own Rgb888 -> Rgb565 conversion does.
    let mut fb = Framebuffer::<Rgb565>::new(160, 128);
    draw(&file, &settings, output::DrawTargetSink::new(&mut fb));
    assert_eq!(fb.fills, 128);
    for y in 0..128 {
        for x in 0..160 {
            let (r, g, b) = pixel(x, y);
            assert_eq!(
                fb.at(x, y),
                Rgb565::from(Rgb888::new(r, g, b)),
                "({x}, {y})"
            );
        }
    }
}

#[test]
fn dithered_rgb565_is_deterministic_and_close_to_the_picture() {
    let file = minray();
    let settings = settings(160, 128);
    let ppm = ppm_pixels(&file, &settings);
    let mut first = Framebuffer::<Rgb565>::new(160, 128);
    draw(
        &file,
        &settings,
        output::DrawTargetSink::new(&mut first).dithered(),
    );
    let mut again = Framebuffer::<Rgb565>::new(160, 128);
    draw(
        &file,
        &settings,
        output::DrawTargetSink::new(&mut again).dithered(),
    );
    assert_eq!(first.pixels, again.pixels);
    let plain = {
        let mut fb = Framebuffer::<Rgb565>::new(160, 128);
        draw(&file, &settings, output::DrawTargetSink::new(&mut fb));
        fb.pixels
    };
    assert_ne!(first.pixels, plain, "dithering changed nothing");
    // Every dithered channel is within one level of the exact value.
    for y in 0..128u32 {
        for x in 0..160u32 {
            let i = (y * 160 + x) as usize * 3;
            let c = first.at(x, y);
            for (got, v, max) in [
                (c.r(), ppm[i], 31.0),
                (c.g(), ppm[i + 1], 63.0),
                (c.b(), ppm[i + 2], 31.0),
            ] {
                let exact = f64::from(v) * max / 255.0;
                assert!(
                    (f64::from(got) - exact).abs() < 1.0,
                    "({x}, {y}): {got} vs {exact}"
                );
            }
        }
    }
}

#[test]
fn an_offset_picture_lands_at_its_origin_and_a_too_small_display_is_an_error() {
    let file = minray();
    let settings = settings(16, 8);
    let ppm = ppm_pixels(&file, &settings);
    let mut fb = Framebuffer::<Rgb888>::new(160, 128);
    draw(
        &file,
        &settings,
        output::DrawTargetSink::new(&mut fb).at(Point::new(100, 50)),
    );
    let (r, g, b) = (ppm[0], ppm[1], ppm[2]);
    assert_eq!(fb.at(100, 50), Rgb888::new(r, g, b));
    assert_eq!(fb.at(99, 50), Rgb888::default());

    // The display's error stops the render at the first row that does not fit.
    let spheres: Vec<minray::Sphere<f32>> =
        file.spheres.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
    let renderer = minray::Renderer::new(&scene, &settings).unwrap();
    let mut small = Framebuffer::<Rgb888>::new(16, 4);
    let mut row = vec![Rgb8::default(); 16];
    let result = renderer.render(&mut row, &mut output::DrawTargetSink::new(&mut small));
    assert!(
        matches!(result, Err(cardray::RenderError::Sink { row: 4, .. })),
        "{result:?}"
    );
}
