//! Rendering a [`World`]: camera rays per pixel by the chosen [`Sampling`], averaged.

use super::camera::CameraRays;
use super::sampling::{PixelRng, Sampling, colour_difference};
use super::tracer::Tracer;
use super::world::{Settings, World};
use crate::error::{RenderError, SceneError};
use crate::output::{Rgb8, ScanlineSink};
use crate::pipeline::{MAX_DEPTH, PixelRenderer, RenderStats, render_rows};
use crate::{Real, Vec3};

/// A world ready to render: checked, camera prepared.
///
/// Every pixel's random numbers depend only on the seed and the pixel's coordinates, so
/// [`Renderer::radiance`] may be called in any order, from any number of threads, and
/// gives the same bytes.
#[derive(Clone, Copy, Debug)]
pub struct Renderer<'w, R> {
    tracer: Tracer<'w, R>,
    camera: CameraRays<R>,
    settings: Settings,
    threshold: R,
}

impl<'w, R: Real> Renderer<'w, R> {
    /// Checks the world and settings and prepares the camera.
    pub fn new(world: &World<'w, R>, settings: &Settings) -> Result<Self, SceneError> {
        world.validate()?;
        settings.sampling.validate()?;
        if settings.depth > MAX_DEPTH {
            return Err(SceneError::DepthTooLarge {
                depth: settings.depth,
                max: MAX_DEPTH,
            });
        }
        let camera = CameraRays::new(&world.camera, settings.width, settings.height)?;
        let threshold = match settings.sampling {
            Sampling::Adaptive { threshold, .. } => R::from_f64(threshold),
            _ => R::ZERO,
        };
        Ok(Self {
            tracer: Tracer::new(world),
            camera,
            settings: *settings,
            threshold,
        })
    }

    /// The camera ray through the point `(x + sx, y + sy)` of the picture (`sx, sy` in
    /// `[0, 1)`, 0.5 the pixel centre), through lens point `(lx, ly)` in `[0, 1)^2` (the
    /// lens centre is `(0.5, 0.5)`; pinholes ignore it). For teaching and tests: it is the
    /// ray the renderer itself traces.
    pub fn camera_ray(&self, x: u32, y: u32, sx: R, sy: R, lx: R, ly: R) -> crate::Ray<R> {
        self.camera.ray(x, y, sx, sy, lx, ly)
    }

    /// One camera sample at `(x + sx, y + sy)`.
    fn sample(&self, x: u32, y: u32, sx: R, sy: R, rng: &mut PixelRng) -> Vec3<R> {
        let (lx, ly) = (rng.next(), rng.next());
        let ray = self.camera.ray(x, y, sx, sy, lx, ly);
        self.tracer.trace(&ray, self.settings.depth, rng)
    }

    /// The colour of pixel `(x, y)` before quantisation, and the camera rays it took.
    pub fn radiance(&self, x: u32, y: u32) -> (Vec3<R>, u32) {
        let mut rng = PixelRng::new(self.settings.seed, x, y);
        let half = R::from_f64(0.5);
        match self.settings.sampling {
            Sampling::Centre => (self.sample(x, y, half, half, &mut rng), 1),
            Sampling::Regular { n } | Sampling::Jittered { n } => {
                let jitter = matches!(self.settings.sampling, Sampling::Jittered { .. });
                let inv = R::ONE / R::from_i32(n as i32);
                let mut sum = Vec3::ZERO;
                for j in 0..n {
                    for i in 0..n {
                        let (a, b) = if jitter {
                            (rng.next(), rng.next())
                        } else {
                            (half, half)
                        };
                        let sx = (R::from_i32(i as i32) + a) * inv;
                        let sy = (R::from_i32(j as i32) + b) * inv;
                        sum = sum + self.sample(x, y, sx, sy, &mut rng);
                    }
                }
                (sum * (inv * inv), n * n)
            }
            Sampling::Adaptive { max_depth, .. } => {
                let (zero, one) = (R::ZERO, R::ONE);
                let corners = [
                    self.sample(x, y, zero, zero, &mut rng),
                    self.sample(x, y, one, zero, &mut rng),
                    self.sample(x, y, zero, one, &mut rng),
                    self.sample(x, y, one, one, &mut rng),
                ];
                let mut count = 4;
                let c = self.adaptive(
                    x,
                    y,
                    (zero, zero),
                    one,
                    corners,
                    max_depth,
                    &mut rng,
                    &mut count,
                );
                (c, count)
            }
        }
    }

    /// The average over the square at `origin` with side `size` (in pixel units), given
    /// its corner samples `[top-left, top-right, bottom-left, bottom-right]`.
    #[allow(clippy::too_many_arguments)]
    fn adaptive(
        &self,
        x: u32,
        y: u32,
        origin: (R, R),
        size: R,
        c: [Vec3<R>; 4],
        depth_left: u32,
        rng: &mut PixelRng,
        count: &mut u32,
    ) -> Vec3<R> {
        let quarter = R::from_f64(0.25);
        let mean = (c[0] + c[1] + c[2] + c[3]) * quarter;
        let spread = c.iter().fold(R::ZERO, |m, &v| {
            let d = colour_difference(v, mean);
            if d > m { d } else { m }
        });
        if depth_left == 0 || !(spread > self.threshold) {
            return mean;
        }
        let h = size * R::from_f64(0.5);
        let (ox, oy) = origin;
        let mut at = |sx: R, sy: R| {
            *count += 1;
            self.sample(x, y, sx, sy, rng)
        };
        // The five new points: edge midpoints and the centre.
        let top = at(ox + h, oy);
        let left = at(ox, oy + h);
        let centre = at(ox + h, oy + h);
        let right = at(ox + size, oy + h);
        let bottom = at(ox + h, oy + size);
        let d = depth_left - 1;
        let quads = [
            ((ox, oy), [c[0], top, left, centre]),
            ((ox + h, oy), [top, c[1], centre, right]),
            ((ox, oy + h), [left, centre, c[2], bottom]),
            ((ox + h, oy + h), [centre, right, bottom, c[3]]),
        ];
        let mut sum = Vec3::ZERO;
        for (o, corners) in quads {
            sum = sum + self.adaptive(x, y, o, h, corners, d, rng, count);
        }
        sum * quarter
    }

    /// Renders the whole picture into `sink`, one row at a time, using `row` (at least the
    /// picture width long) as the only pixel memory. Returns how many camera rays it took.
    pub fn render<S: ScanlineSink + ?Sized>(
        &self,
        row: &mut [Rgb8],
        sink: &mut S,
    ) -> Result<RenderStats, RenderError<S::Error>> {
        render_rows(self, row, sink)
    }
}

impl<R: Real> PixelRenderer for Renderer<'_, R> {
    fn width(&self) -> u32 {
        self.settings.width
    }

    fn height(&self) -> u32 {
        self.settings.height
    }

    fn pixel_and_samples(&self, x: u32, y: u32) -> (Rgb8, u32) {
        let (c, n) = self.radiance(x, y);
        (Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise()), n)
    }
}
