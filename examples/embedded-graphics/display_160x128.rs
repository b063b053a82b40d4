//! What a 160 x 128 RGB565 display (an ST7735-class TFT) shows: the scene rendered row by
//! row through `cardray::output::DrawTargetSink` into an embedded-graphics `DrawTarget`, with
//! ordered dithering, then saved as a PNG to look at.
//!
//! ```sh
//! cargo run -p cardray-host --example display-160x128 -- [SCENE] [OUT.png]
//! ```
//!
//! On a microcontroller the frame buffer below is the display driver itself (any
//! `DrawTarget<Color = Rgb565>`); the renderer's only pixel memory is the one row.

use std::convert::Infallible;
use std::path::PathBuf;

use cardray::{Rgb8, Vec3, minray, output};
use embedded_graphics::pixelcolor::{Rgb565, Rgb888};
use embedded_graphics::prelude::*;

const WIDTH: u32 = 160;
const HEIGHT: u32 = 128;

/// A stand-in for the display: 160 x 128 RGB565 pixels in memory.
struct Display {
    pixels: Vec<Rgb565>,
}

impl OriginDimensions for Display {
    fn size(&self) -> Size {
        Size::new(WIDTH, HEIGHT)
    }
}

impl DrawTarget for Display {
    type Color = Rgb565;
    type Error = Infallible;

    fn draw_iter<I: IntoIterator<Item = Pixel<Rgb565>>>(
        &mut self,
        pixels: I,
    ) -> Result<(), Infallible> {
        for Pixel(p, colour) in pixels {
            if self.bounding_box().contains(p) {
                self.pixels[(p.y as u32 * WIDTH + p.x as u32) as usize] = colour;
            }
        }
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scene_path = args
        .next()
        .map_or_else(|| root.join("examples/scenes/minray.h"), PathBuf::from);
    let out = args
        .next()
        .map_or_else(|| PathBuf::from("display-160x128.png"), PathBuf::from);

    let file = cardray_host::scene_file::load(&scene_path)?;
    let spheres: Vec<minray::Sphere<f32>> =
        file.spheres.iter().map(minray::Sphere::from_f64).collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
    let settings = minray::Settings {
        width: WIDTH,
        height: HEIGHT,
        ..minray::Settings::square::<f32>(
            0,
            file.depth,
            file.variant.unwrap_or(minray::Variant::Listing),
        )
    };

    let mut display = Display {
        pixels: vec![Rgb565::BLACK; (WIDTH * HEIGHT) as usize],
    };
    let mut row = [Rgb8::default(); WIDTH as usize];
    let mut sink = output::DrawTargetSink::new(&mut display).dithered();
    minray::Renderer::new(&scene, &settings)?.render(&mut row, &mut sink)?;

    // Back to 8 bits per channel, to save what the display shows.
    let bytes: Vec<u8> = display
        .pixels
        .iter()
        .flat_map(|&c| {
            let c = Rgb888::from(c);
            [c.r(), c.g(), c.b()]
        })
        .collect();
    image::save_buffer(&out, &bytes, WIDTH, HEIGHT, image::ExtendedColorType::Rgb8)?;
    eprintln!(
        "{} -> {} ({WIDTH}x{HEIGHT}, RGB565, Bayer-dithered)",
        scene_path.display(),
        out.display()
    );
    Ok(())
}
