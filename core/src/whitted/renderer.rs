//! Rendering a [`World`]: camera rays per pixel by the chosen [`Sampling`], averaged.

use super::camera::CameraRays;
use super::id_buffer::{FirstHit, Footprint, IdBuffer, IdRow, RowEntry};
use super::object::Object;
use super::sampling::{Sampling, colour_difference};
use super::shadow_cache::Pixel;
use super::tracer::Tracer;
use super::world::{Settings, World};
use crate::error::{RenderError, SceneError};
use crate::observe::RayKind;
use crate::observe::whitted::Observer;
use crate::output::{Rgb8, ScanlineSink};
use crate::pipeline::{MAX_DEPTH, PixelRenderer, RenderStats, render_rows};
use crate::shapes::SurfaceHit;
use crate::{Ray, Real, Vec3};

/// How a camera ray's colour is found: traced as every other ray ([`CastRays`], the
/// render's own path, which firmware compiles), or shaded from a first hit found another
/// way ([`FirstBy`]: a row's candidates, or a counted search).
trait CameraRay<'w, R: Real> {
    fn colour(
        &mut self,
        tracer: &Tracer<'w, R>,
        ray: &Ray<R>,
        depth: u32,
        px: &mut Pixel,
    ) -> Vec3<R>;
}

/// Camera rays traced as every other ray.
struct CastRays;

impl<'w, R: Real> CameraRay<'w, R> for CastRays {
    #[inline(always)]
    fn colour(
        &mut self,
        tracer: &Tracer<'w, R>,
        ray: &Ray<R>,
        depth: u32,
        px: &mut Pixel,
    ) -> Vec3<R> {
        tracer.trace(ray, depth, px)
    }
}

/// Camera rays whose first hit the closure finds.
struct FirstBy<F>(F);

impl<'w, R: Real, F> CameraRay<'w, R> for FirstBy<F>
where
    F: FnMut(&Ray<R>) -> Option<(&'w Object<'w, R>, SurfaceHit<R>)>,
{
    fn colour(
        &mut self,
        tracer: &Tracer<'w, R>,
        ray: &Ray<R>,
        depth: u32,
        px: &mut Pixel,
    ) -> Vec3<R> {
        if depth == 0 {
            return Vec3::ZERO;
        }
        let found = (self.0)(ray);
        tracer.shade(ray, found, depth, px)
    }
}

/// Camera rays traced by a tracer that tells an observer, the samples numbered from 0.
struct Observed<'w, R, O> {
    tracer: Tracer<'w, R, O>,
    next: u32,
}

impl<'w, R: Real, O: Observer<R>> CameraRay<'w, R> for Observed<'w, R, O> {
    fn colour(&mut self, _: &Tracer<'w, R>, ray: &Ray<R>, depth: u32, px: &mut Pixel) -> Vec3<R> {
        self.tracer.observer().sample(self.next);
        self.next += 1;
        self.tracer.follow(RayKind::Camera, ray, depth, px)
    }
}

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

    /// One camera sample at `(x + sx, y + sy)`, its first hit found by `first`.
    fn sample(
        &self,
        x: u32,
        y: u32,
        (sx, sy): (R, R),
        px: &mut Pixel,
        first: &mut impl CameraRay<'w, R>,
    ) -> Vec3<R> {
        let (lx, ly) = (px.rng.next(), px.rng.next());
        let ray = self.camera.ray(x, y, sx, sy, lx, ly);
        first.colour(&self.tracer, &ray, self.settings.depth, px)
    }

    /// The colour of pixel `(x, y)` before quantisation, and the camera rays it took.
    pub fn radiance(&self, x: u32, y: u32) -> (Vec3<R>, u32) {
        self.radiance_by(x, y, &mut CastRays)
    }

    /// [`Self::radiance`], telling `observer` every step of every camera sample's rays
    /// (`cardray explain`). Camera rays are cast (no ID buffer) and an area light's shadow
    /// rays are traced one by one rather than in SIMD packets: the same value.
    pub fn observe<O: Observer<R>>(&self, x: u32, y: u32, observer: O) -> (Vec3<R>, u32) {
        let mut observed = Observed {
            tracer: self.tracer.observed(observer),
            next: 0,
        };
        self.radiance_by(x, y, &mut observed)
    }

    /// Prepares the ID buffer of a frame ([`super::id_buffer`]): `footprints` needs one
    /// entry per object ([`Footprint::EMPTY`] will do). Computed once; rows are then built
    /// from it, on any number of threads.
    pub fn id_buffer<'f>(
        &self,
        footprints: &'f mut [Footprint<R>],
    ) -> Result<IdBuffer<'f, 'w, R>, SceneError> {
        IdBuffer::new(
            self.tracer.objects(),
            &self.camera,
            self.settings.width,
            footprints,
        )
    }

    /// [`Self::radiance`] of pixel `x` of `row` (built for this renderer's frame), camera
    /// rays starting from the row's candidates: the same value.
    pub fn radiance_in(&self, row: &IdRow<'_, R>, x: u32) -> (Vec3<R>, u32) {
        self.radiance_by(
            x,
            row.y(),
            &mut FirstBy(|ray: &Ray<R>| self.tracer.nearest_in_row(row, x, ray, &mut ())),
        )
    }

    /// Renders row `row.y()` into `out` (at least the width long) from its candidates;
    /// returns the camera rays it took.
    pub fn render_row_in(&self, row: &IdRow<'_, R>, out: &mut [Rgb8]) -> u64 {
        let mut samples = 0;
        for (x, pixel) in (0..self.settings.width).zip(out.iter_mut()) {
            let (c, n) = self.radiance_in(row, x);
            *pixel = Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise());
            samples += u64::from(n);
        }
        samples
    }

    /// Renders the whole picture as [`Self::render`] does (the same bytes), camera rays
    /// starting from a per-row ID buffer: `footprints` and `entries` need one entry per
    /// object, `best` one per pixel of a row.
    pub fn render_id_buffer<S: ScanlineSink + ?Sized>(
        &self,
        row: &mut [Rgb8],
        footprints: &mut [Footprint<R>],
        entries: &mut [RowEntry],
        best: &mut [u32],
        sink: &mut S,
    ) -> Result<RenderStats, RenderError<S::Error>> {
        let width = self.settings.width;
        let len = row.len();
        let row = row
            .get_mut(..width as usize)
            .ok_or(SceneError::RowBufferTooShort { width, len })?;
        let frame = self.id_buffer(footprints)?;
        let mut stats = RenderStats::default();
        for y in 0..self.settings.height {
            let ids = frame.row(y, entries, best)?;
            stats.samples += self.render_row_in(&ids, row);
            stats.pixels += u64::from(width);
            sink.write_scanline(y, row)
                .map_err(|error| RenderError::Sink { row: y, error })?;
        }
        Ok(stats)
    }

    /// How many object tests the picture's camera rays make (shadow and secondary rays not
    /// counted) when their first hit is found by `first_hit`; the buffers are as for
    /// [`Self::render_id_buffer`] (unused for ray casting). For teaching: the counting is
    /// kept out of the render's own path.
    pub fn camera_ray_tests(
        &self,
        first_hit: FirstHit,
        footprints: &mut [Footprint<R>],
        entries: &mut [RowEntry],
        best: &mut [u32],
    ) -> Result<u64, SceneError> {
        let mut tests = 0_u64;
        match first_hit {
            FirstHit::RayCast => {
                for y in 0..self.settings.height {
                    for x in 0..self.settings.width {
                        self.radiance_by(
                            x,
                            y,
                            &mut FirstBy(|ray: &Ray<R>| {
                                self.tracer.nearest_counted(ray, &mut tests)
                            }),
                        );
                    }
                }
            }
            FirstHit::IdBuffer => {
                let frame = self.id_buffer(footprints)?;
                for y in 0..self.settings.height {
                    let row = frame.row(y, entries, best)?;
                    for x in 0..self.settings.width {
                        self.radiance_by(
                            x,
                            y,
                            &mut FirstBy(|ray: &Ray<R>| {
                                self.tracer.nearest_in_row(&row, x, ray, &mut tests)
                            }),
                        );
                    }
                }
            }
        }
        Ok(tests)
    }

    /// The colour of pixel `(x, y)` and its camera rays, first hits found by `first`.
    fn radiance_by(&self, x: u32, y: u32, first: &mut impl CameraRay<'w, R>) -> (Vec3<R>, u32) {
        let mut px = Pixel::new(self.settings.seed, x, y);
        let half = R::from_f64(0.5);
        match self.settings.sampling {
            Sampling::Centre => (self.sample(x, y, (half, half), &mut px, first), 1),
            Sampling::Regular { n } | Sampling::Jittered { n } => {
                let jitter = matches!(self.settings.sampling, Sampling::Jittered { .. });
                let inv = R::ONE / R::from_i32(n as i32);
                let mut sum = Vec3::ZERO;
                for j in 0..n {
                    for i in 0..n {
                        let (a, b) = if jitter {
                            (px.rng.next(), px.rng.next())
                        } else {
                            (half, half)
                        };
                        let sx = (R::from_i32(i as i32) + a) * inv;
                        let sy = (R::from_i32(j as i32) + b) * inv;
                        sum = sum + self.sample(x, y, (sx, sy), &mut px, first);
                    }
                }
                (sum * (inv * inv), n * n)
            }
            Sampling::Adaptive { max_depth, .. } => {
                let (zero, one) = (R::ZERO, R::ONE);
                let corners = [
                    self.sample(x, y, (zero, zero), &mut px, first),
                    self.sample(x, y, (one, zero), &mut px, first),
                    self.sample(x, y, (zero, one), &mut px, first),
                    self.sample(x, y, (one, one), &mut px, first),
                ];
                let mut count = 4;
                let c = self.adaptive(
                    x,
                    y,
                    (zero, zero),
                    one,
                    corners,
                    max_depth,
                    &mut px,
                    &mut count,
                    first,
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
        px: &mut Pixel,
        count: &mut u32,
        first: &mut impl CameraRay<'w, R>,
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
            self.sample(x, y, (sx, sy), px, first)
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
            sum = sum + self.adaptive(x, y, o, h, corners, d, px, count, first);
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
