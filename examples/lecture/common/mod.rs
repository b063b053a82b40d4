//! What every lecture example shares: a picture in memory, panels with captions, saving it
//! as `target/lecture/NAME.png`, rendering a `whitted::World` into it, and a pinhole camera for the
//! examples that look at geometry directly (the core's own camera rays are private).
//!
//! Nothing here is ray tracing; the mathematics is in each example and in `core/`.
#![allow(dead_code)]

use std::error::Error;
use std::path::PathBuf;
use std::time::{Duration, Instant};

pub(crate) mod cost;

use cardray::{FnSink, Ray, Real, RenderStats, Rgb8, ScanlineSink, Vec3, whitted};
use cardray_host::output::{AtomicPicture, PictureFormat};

/// What the examples' `main` returns.
pub(crate) type Res<T = ()> = Result<T, Box<dyn Error>>;

/// A colour `0..1` per channel as a pixel, rounded the way the core rounds.
pub(crate) fn rgb(c: Vec3<f64>) -> Rgb8 {
    Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise())
}

/// A colour from three `0..1` numbers.
pub(crate) fn rgbf(r: f64, g: f64, b: f64) -> Rgb8 {
    rgb(Vec3::new(r, g, b))
}

/// The usual picture of a unit normal: `(N + 1) / 2` as red, green, blue.
pub(crate) fn normal_rgb(n: Vec3<f64>) -> Rgb8 {
    rgb((n + Vec3::new(1.0, 1.0, 1.0)) * 0.5)
}

/// Linear interpolation between two colours.
pub(crate) fn mix(a: Vec3<f64>, b: Vec3<f64>, s: f64) -> Vec3<f64> {
    a * (1.0 - s) + b * s
}

/// The panel background: a quiet dark blue-grey, so black and white both read.
pub(crate) const BACKDROP: Vec3<f64> = Vec3::new(0.09, 0.1, 0.13);

/// An RGB picture held in memory.
#[derive(Clone, Debug)]
pub(crate) struct Canvas {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pixels: Vec<Rgb8>,
}

impl Canvas {
    /// A `width x height` picture filled with `fill`.
    pub(crate) fn new(width: u32, height: u32, fill: Rgb8) -> Self {
        Self {
            width,
            height,
            pixels: vec![fill; width as usize * height as usize],
        }
    }

    /// A picture whose every pixel is `f(x, y)`.
    pub(crate) fn from_fn(width: u32, height: u32, mut f: impl FnMut(u32, u32) -> Rgb8) -> Self {
        let mut c = Self::new(width, height, Rgb8::default());
        for y in 0..height {
            for x in 0..width {
                c.set(x, y, f(x, y));
            }
        }
        c
    }

    /// Pixel `(x, y)`.
    pub(crate) fn get(&self, x: u32, y: u32) -> Rgb8 {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Sets pixel `(x, y)`; points outside are ignored.
    pub(crate) fn set(&mut self, x: u32, y: u32, p: Rgb8) {
        if x < self.width && y < self.height {
            self.pixels[(y * self.width + x) as usize] = p;
        }
    }

    /// Blends `colour` over pixel `(x, y)` with opacity `alpha`.
    pub(crate) fn blend(&mut self, x: u32, y: u32, colour: Rgb8, alpha: f64) {
        if x < self.width && y < self.height {
            let p = self.get(x, y);
            let m =
                |a: u8, b: u8| (f64::from(a) * (1.0 - alpha) + f64::from(b) * alpha).round() as u8;
            self.set(
                x,
                y,
                Rgb8::new(m(p.r, colour.r), m(p.g, colour.g), m(p.b, colour.b)),
            );
        }
    }

    /// A filled rectangle.
    pub(crate) fn fill_rect(&mut self, x: u32, y: u32, w: u32, h: u32, p: Rgb8) {
        for j in y..y + h {
            for i in x..x + w {
                self.set(i, j, p);
            }
        }
    }

    /// Copies `other` with its top-left corner at `(x, y)`.
    pub(crate) fn blit(&mut self, other: &Canvas, x: u32, y: u32) {
        for j in 0..other.height {
            for i in 0..other.width {
                self.set(x + i, y + j, other.get(i, j));
            }
        }
    }

    /// The picture enlarged `k` times, each pixel a `k x k` block (to show pixels).
    pub(crate) fn enlarged(&self, k: u32) -> Canvas {
        Canvas::from_fn(self.width * k, self.height * k, |x, y| {
            self.get(x / k, y / k)
        })
    }

    /// A line from `(x0, y0)` to `(x1, y1)` (in pixel units, fractional allowed), drawn
    /// with a little anti-aliasing.
    pub(crate) fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), p: Rgb8) {
        let steps = ((x1 - x0).abs().max((y1 - y0).abs()) * 2.0).ceil().max(1.0) as u32;
        for s in 0..=steps {
            let t = f64::from(s) / f64::from(steps);
            let (x, y) = (x0 + (x1 - x0) * t, y0 + (y1 - y0) * t);
            if x >= 0.0 && y >= 0.0 {
                self.set(x as u32, y as u32, p);
            }
        }
    }

    /// A small filled disc (a vertex marker).
    pub(crate) fn dot(&mut self, (cx, cy): (f64, f64), r: f64, p: Rgb8) {
        let (x0, x1) = ((cx - r).floor().max(0.0) as u32, (cx + r).ceil() as u32);
        let (y0, y1) = ((cy - r).floor().max(0.0) as u32, (cy + r).ceil() as u32);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (f64::from(x) + 0.5 - cx, f64::from(y) + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    self.set(x, y, p);
                }
            }
        }
    }

    /// Text in the built-in 5 x 9 font at `(x, y)`, each font pixel `scale x scale`.
    pub(crate) fn text(&mut self, x: u32, y: u32, s: &str, p: Rgb8, scale: u32) {
        for (i, ch) in s.chars().enumerate() {
            let rows = glyph(ch);
            let gx = x + i as u32 * 6 * scale;
            for (r, bits) in rows.iter().enumerate() {
                for c in 0..5 {
                    if bits & (0x10 >> c) != 0 {
                        let (px, py) = (gx + c * scale, y + r as u32 * scale);
                        self.fill_rect(px, py, scale, scale, p);
                    }
                }
            }
        }
    }

    /// A caption: white text on a translucent dark strip along the top of the region
    /// starting at `(x, y)`.
    pub(crate) fn caption(&mut self, x: u32, y: u32, s: &str) {
        let w = s.chars().count() as u32 * 6 + 7;
        for j in y..y + 13 {
            for i in x..x + w {
                self.blend(i, j, Rgb8::new(0, 0, 0), 0.6);
            }
        }
        self.text(x + 4, y + 3, s, Rgb8::new(240, 240, 240), 1);
    }

    /// Writes the picture to `target/lecture/NAME.png` (atomically) and returns the path.
    pub(crate) fn save(&self, name: &str) -> Res<PathBuf> {
        let dir = repo_root().join("target").join("lecture");
        std::fs::create_dir_all(&dir)?;
        let path = dir.join(format!("{name}.png"));
        let mut picture =
            AtomicPicture::create(&path, PictureFormat::Png, self.width, self.height)?;
        for y in 0..self.height {
            let start = (y * self.width) as usize;
            picture
                .sink()
                .write_scanline(y, &self.pixels[start..start + self.width as usize])?;
        }
        picture.commit()?;
        Ok(path)
    }
}

/// Panels laid out in a grid with a gap between them, each with a caption.
pub(crate) fn grid(panels: &[(&Canvas, &str)], columns: u32) -> Canvas {
    const GAP: u32 = 4;
    let (w, h) = (panels[0].0.width, panels[0].0.height);
    let rows = (panels.len() as u32).div_ceil(columns);
    let mut out = Canvas::new(
        columns * w + (columns + 1) * GAP,
        rows * h + (rows + 1) * GAP,
        Rgb8::new(12, 12, 14),
    );
    for (i, (panel, label)) in panels.iter().enumerate() {
        let (c, r) = (i as u32 % columns, i as u32 / columns);
        let (x, y) = (GAP + c * (w + GAP), GAP + r * (h + GAP));
        out.blit(panel, x, y);
        if !label.is_empty() {
            out.caption(x, y, label);
        }
    }
    out
}

/// The repository's root (where `target/lecture/` goes), whatever the working directory.
pub(crate) fn repo_root() -> PathBuf {
    let host = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    host.parent().map_or(host.clone(), PathBuf::from)
}

/// The dark squares of an `n x n` checkerboard of tiles of side `size`, centred on the
/// origin, each counter-clockwise seen from above. Laid on a floor plane `z = 0` they make
/// a checkerboard at half the objects a full tiling needs (the core tests every object
/// for every ray); they sit `1e-5` above the floor so that the nearer surface is always
/// the tile.
pub(crate) fn dark_squares(n: i32, size: f64) -> Vec<[Vec3<f64>; 4]> {
    let mut tiles = Vec::new();
    for j in -n / 2..n - n / 2 {
        for i in -n / 2..n - n / 2 {
            if (i + j).rem_euclid(2) == 1 {
                let (x, y, z) = (f64::from(i) * size, f64::from(j) * size, 1e-5);
                tiles.push([
                    Vec3::new(x, y, z),
                    Vec3::new(x + size, y, z),
                    Vec3::new(x + size, y + size, z),
                    Vec3::new(x, y + size, z),
                ]);
            }
        }
    }
    tiles
}

/// A duration in whole milliseconds, for the examples' reports.
pub(crate) fn ms(d: Duration) -> String {
    format!("{} ms", d.as_millis())
}

/// A world rendered into memory, with what it cost.
#[derive(Debug)]
pub(crate) struct Rendered {
    pub(crate) canvas: Canvas,
    pub(crate) stats: RenderStats,
    pub(crate) time: Duration,
}

/// Renders `world` with `settings` through the core's [`whitted::Renderer::render`], one row
/// at a time, into a [`Canvas`].
pub(crate) fn render_world(
    world: &whitted::World<'_, f64>,
    settings: &whitted::Settings,
) -> Res<Rendered> {
    let start = Instant::now();
    let renderer = whitted::Renderer::new(world, settings)?;
    let mut canvas = Canvas::new(settings.width, settings.height, Rgb8::default());
    let mut row = vec![Rgb8::default(); settings.width as usize];
    let stats = renderer.render(
        &mut row,
        &mut FnSink(|y: u32, pixels: &[Rgb8]| {
            for (x, p) in pixels.iter().enumerate() {
                canvas.set(x as u32, y, *p);
            }
            Ok::<(), std::convert::Infallible>(())
        }),
    )?;
    Ok(Rendered {
        canvas,
        stats,
        time: start.elapsed(),
    })
}

/// A pinhole camera with the same conventions as the core's `LookAt` (vertical field of
/// view, `up` for roll), for examples that fire rays themselves.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pinhole {
    /// Where the rays start.
    pub(crate) eye: Vec3<f64>,
    forward: Vec3<f64>,
    right: Vec3<f64>,
    up: Vec3<f64>,
    pixel: f64,
    half_width: f64,
    half_height: f64,
}

impl Pinhole {
    /// Looking from `eye` at `target`, `vfov` degrees high, for a `width x height` picture.
    pub(crate) fn new(
        eye: Vec3<f64>,
        target: Vec3<f64>,
        up: Vec3<f64>,
        vfov: f64,
        width: u32,
        height: u32,
    ) -> Self {
        let forward = (target - eye).unit();
        let right = forward.cross(up).unit();
        Self {
            eye,
            forward,
            right,
            up: right.cross(forward),
            pixel: 2.0 * (vfov.to_radians() / 2.0).tan() / f64::from(height),
            half_width: f64::from(width) / 2.0,
            half_height: f64::from(height) / 2.0,
        }
    }

    /// The ray through the centre of pixel `(x, y)` (`D` unit length).
    pub(crate) fn ray(&self, x: u32, y: u32) -> Ray<f64> {
        let px = (f64::from(x) + 0.5 - self.half_width) * self.pixel;
        let py = (self.half_height - f64::from(y) - 0.5) * self.pixel;
        Ray::new(
            self.eye,
            self.forward
                .add_scaled(px, self.right)
                .add_scaled(py, self.up)
                .unit(),
        )
    }
}

/// The pattern of a character: 5 columns, 7 rows above the baseline and 2 below
/// (unknown characters are blank).
fn glyph(c: char) -> [u8; 9] {
    let descender = match c {
        'g' => Some([0x00, 0x00, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E]),
        'j' => Some([0x02, 0x00, 0x06, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C]),
        'p' => Some([0x00, 0x00, 0x1E, 0x11, 0x11, 0x11, 0x1E, 0x10, 0x10]),
        'q' => Some([0x00, 0x00, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x01]),
        'y' => Some([0x00, 0x00, 0x11, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E]),
        _ => None,
    };
    if let Some(rows) = descender {
        return rows;
    }
    let [a, b, c, d, e, f, g] = upper(c);
    [a, b, c, d, e, f, g, 0, 0]
}

/// The 5 x 7 pattern of a character without a descender.
fn upper(c: char) -> [u8; 7] {
    match c {
        'a' => [0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F],
        'b' => [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E],
        'c' => [0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E],
        'd' => [0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F],
        'e' => [0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E],
        'f' => [0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08],
        'h' => [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11],
        'i' => [0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E],
        'k' => [0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12],
        'l' => [0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'm' => [0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11],
        'n' => [0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11],
        'o' => [0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E],
        'r' => [0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10],
        's' => [0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E],
        't' => [0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06],
        'u' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D],
        'v' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04],
        'w' => [0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A],
        'x' => [0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11],
        'z' => [0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F],
        'A' => [0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'B' => [0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'D' => [0x1E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1E],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'G' => [0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F],
        'H' => [0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'I' => [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'J' => [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C],
        'K' => [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        'M' => [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'P' => [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10],
        'Q' => [0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'S' => [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E],
        'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'V' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04],
        'W' => [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A],
        'X' => [0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11],
        'Y' => [0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04],
        'Z' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F],
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        ',' => [0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08],
        ':' => [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00],
        ';' => [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x04, 0x08],
        '=' => [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00],
        '+' => [0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '(' => [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02],
        ')' => [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08],
        '[' => [0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E],
        ']' => [0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E],
        '/' => [0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00],
        '^' => [0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00],
        '\'' => [0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00],
        '*' => [0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00],
        '<' => [0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02],
        '>' => [0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08],
        '|' => [0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        '%' => [0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03],
        '_' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F],
        '#' => [0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A],
        '!' => [0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04],
        '?' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04],
        '×' => [0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x00],
        '·' => [0x00, 0x00, 0x00, 0x0C, 0x0C, 0x00, 0x00],
        '≥' => [0x08, 0x04, 0x02, 0x04, 0x08, 0x00, 0x1E],
        '≤' => [0x02, 0x04, 0x08, 0x04, 0x02, 0x00, 0x1E],
        '√' => [0x07, 0x04, 0x04, 0x04, 0x14, 0x0C, 0x04],
        '°' => [0x0C, 0x12, 0x12, 0x0C, 0x00, 0x00, 0x00],
        _ => [0x00; 7],
    }
}
