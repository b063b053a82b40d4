//! A configuration's picture and cost on the host, and its error against the reference.

use std::time::Instant;

use cardray::output::Difference;
use cardray::{PixelRenderer, Rgb8};

use super::{ChartScene, Config};

/// A rendered picture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row by row.
    pub pixels: Vec<Rgb8>,
    /// Camera rays traced.
    pub camera_rays: u64,
}

/// A picture and what it cost on the host.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The picture (the same for every repeat: rendering is deterministic).
    pub picture: Picture,
    /// Median nanoseconds per pixel over the repeats, one thread.
    pub ns_per_pixel: f64,
}

/// The picture size for `width` pixels across, keeping the scene's aspect ratio.
pub fn picture_size(scene: ChartScene<'_>, width: u32) -> (u32, u32) {
    let (w, h) = match scene {
        ChartScene::Minray(file, _) => (file.width, file.height),
        ChartScene::World(file) => (file.settings.width, file.settings.height),
    };
    let height = (f64::from(width) * f64::from(h) / f64::from(w.max(1))).round();
    (width, (height as u32).max(1))
}

/// Renders `config` of `scene` at `width x height`, `repeats` times on one thread.
/// `Err` is the core's refusal (a format that cannot hold the scene's range, say).
pub fn render_config(
    scene: ChartScene<'_>,
    config: &Config,
    size: (u32, u32),
    repeats: u32,
) -> Result<Measured, String> {
    let job = scene.job(config, size);
    job.with_renderer(config.format, config.maths, |renderer, _| {
        time_renders(renderer, repeats)
    })
    .map_err(|e| job.reason(&e))
}

/// Renders the whole picture `repeats` times, pixel by pixel on this thread, and keeps the
/// first picture and the median time.
fn time_renders<P: PixelRenderer + ?Sized>(renderer: &P, repeats: u32) -> Measured {
    let (width, height) = (renderer.width(), renderer.height());
    let mut times = Vec::new();
    let mut picture = None;
    for _ in 0..repeats.max(1) {
        let mut pixels = Vec::with_capacity(width as usize * height as usize);
        let mut rays = 0_u64;
        let started = Instant::now();
        for y in 0..height {
            for x in 0..width {
                let (p, n) = renderer.pixel_and_samples(x, y);
                pixels.push(p);
                rays += u64::from(n);
            }
        }
        let elapsed = started.elapsed().as_nanos() as f64;
        std::hint::black_box(&pixels);
        times.push(elapsed / (f64::from(width) * f64::from(height)).max(1.0));
        picture.get_or_insert(Picture {
            width,
            height,
            pixels,
            camera_rays: rays,
        });
    }
    Measured {
        picture: picture.expect("at least one repeat"),
        ns_per_pixel: median(&mut times),
    }
}

/// The median (the mean of the middle two for an even count); NaN for none.
pub fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// How far a picture is from the reference: the figures of a [`Difference`] the chart and
/// `cardray analyze` report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    /// Peak signal-to-noise ratio in dB (`f64::INFINITY` for identical pictures).
    pub psnr_db: f64,
    /// Mean absolute channel difference, in levels of 255.
    pub mean_abs: f64,
    /// Largest absolute channel difference.
    pub max_abs: u8,
    /// Share (0 to 1) of pixels with some channel more than 2 levels off.
    pub share_off_by_more_than_2: f64,
}

impl ImageError {
    /// Compares two pictures of the same size, channel by channel.
    ///
    /// # Panics
    /// If they differ in length.
    pub fn of(picture: &[Rgb8], reference: &[Rgb8]) -> Self {
        Self::from_difference(
            &Difference::of(picture, reference).expect("pictures of the same size"),
        )
    }

    /// The figures of `d`.
    pub fn from_difference(d: &Difference) -> Self {
        Self {
            psnr_db: d.psnr_db(),
            mean_abs: d.mean(),
            max_abs: d.max(),
            share_off_by_more_than_2: share_off_by_more_than(d, 2),
        }
    }
}

/// Share (0 to 1) of pixels with some channel more than `levels` off.
pub fn share_off_by_more_than(d: &Difference, levels: u8) -> f64 {
    d.pixels_off_by_more_than(levels) as f64 / d.pixels().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn px(r: u8, g: u8, b: u8) -> Rgb8 {
        Rgb8::new(r, g, b)
    }

    #[test]
    fn identical_pictures_have_infinite_psnr_and_no_error() {
        let a = vec![px(1, 2, 3), px(200, 100, 0)];
        let e = ImageError::of(&a, &a);
        assert!(e.psnr_db.is_infinite() && e.psnr_db > 0.0);
        assert_eq!(
            (e.mean_abs, e.max_abs, e.share_off_by_more_than_2),
            (0.0, 0, 0.0)
        );
    }

    #[test]
    fn psnr_mean_max_and_share_of_a_known_difference() {
        let a = vec![px(0, 0, 0); 4];
        let mut b = a.clone();
        b[0] = px(3, 0, 0); // off by 3: counts
        b[1] = px(0, 2, 0); // off by 2: does not
        let e = ImageError::of(&b, &a);
        // MSE = (9 + 4) / 12 channels.
        let want = 10.0 * (255.0_f64 * 255.0 / (13.0 / 12.0)).log10();
        assert!((e.psnr_db - want).abs() < 1e-9, "{}", e.psnr_db);
        assert!((e.mean_abs - 5.0 / 12.0).abs() < 1e-12);
        assert_eq!(e.max_abs, 3);
        assert_eq!(e.share_off_by_more_than_2, 0.25);
    }
}
