//! minray's renderer: settings checked once, then one camera ray a pixel.

use super::camera::Camera;
use super::hit_strategy::HitStrategy;
use super::scene::Scene;
use super::tracer::Tracer;
use super::variant::Variant;
use crate::error::{RenderError, SceneError};
use crate::observe::RayKind;
use crate::observe::minray::Observer;
use crate::output::{Rgb8, ScanlineSink};
use crate::pipeline::{MAX_DEPTH, PixelRenderer, render_rows};
use crate::{Real, Vec3};

/// How to render a scene: picture size, recursion depth and the model's arithmetic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// minray's `DEPTH`: 0 renders black, 1 primary rays only, each more one more bounce.
    pub depth: u32,
    /// Which constant set the classic model uses.
    pub variant: Variant,
    /// How hit tests and secondary-ray origins are computed.
    pub hit_strategy: HitStrategy,
}

impl Settings {
    /// A square picture with the given depth and constant set, and the hit strategy that
    /// suits the number format `R` ([`HitStrategy::default_for`]).
    pub const fn square<R: Real>(size: u32, depth: u32, variant: Variant) -> Self {
        Self {
            width: size,
            height: size,
            depth,
            variant,
            hit_strategy: HitStrategy::default_for::<R>(),
        }
    }
}

/// A scene ready to render: settings checked, camera and constants computed once.
///
/// ```
/// use cardray::minray::{Renderer, Scene, Settings, Sphere, Variant};
/// use cardray::{FnSink, Rgb8, Vec3};
///
/// static SPHERES: [Sphere<f32>; 2] = [
///     Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
///     Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
/// ];
/// static SCENE: Scene<'static, f32> = Scene::new(&SPHERES, Vec3::new(0.02, 0.02, 0.02), 25.0);
///
/// let settings = Settings::square::<f32>(16, 3, Variant::Card);
/// let renderer = Renderer::new(&SCENE, &settings)?;
/// let mut row = [Rgb8::default(); 16]; // one row of RAM is all the renderer needs
/// let mut checksum = 0u32;
/// renderer.render(&mut row, &mut FnSink(|_y: u32, pixels: &[Rgb8]| {
///     checksum += pixels.iter().map(|p| u32::from(p.r)).sum::<u32>();
///     Ok::<(), core::convert::Infallible>(())
/// }))?;
/// assert!(checksum > 0);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Renderer<'s, R> {
    pub(super) tracer: Tracer<'s, R>,
    pub(super) camera: Camera<R>,
    width: u32,
    height: u32,
    pub(super) depth: u32,
}

impl<'s, R: Real> Renderer<'s, R> {
    /// Checks the scene and settings and prepares the camera.
    pub fn new(scene: &Scene<'s, R>, settings: &Settings) -> Result<Self, SceneError> {
        Self::checked(scene, settings, || {
            Camera::new(settings.width, settings.height, scene.aov_degrees)
        })
    }

    /// [`Renderer::new`] with the camera's focal length given rather than computed from the
    /// scene's angle of view (see [`Camera::with_focal_length`]): what firmware uses
    /// with the `FOCAL_LENGTH` that `cardray bake` writes, to leave the `f64` `tan` out.
    pub fn with_focal_length(
        scene: &Scene<'s, R>,
        settings: &Settings,
        focal: R,
    ) -> Result<Self, SceneError> {
        Self::checked(scene, settings, || {
            Camera::with_focal_length(settings.width, settings.height, focal)
        })
    }

    fn checked(
        scene: &Scene<'s, R>,
        settings: &Settings,
        camera: impl FnOnce() -> Result<Camera<R>, SceneError>,
    ) -> Result<Self, SceneError> {
        scene.validate()?;
        if settings.depth > MAX_DEPTH {
            return Err(SceneError::DepthTooLarge {
                depth: settings.depth,
                max: MAX_DEPTH,
            });
        }
        let camera = camera()?;
        Ok(Self {
            tracer: Tracer::new(scene, settings.variant.root_rules(), settings.hit_strategy),
            camera,
            width: settings.width,
            height: settings.height,
            depth: settings.depth,
        })
    }

    /// Picture width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Picture height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colour of pixel `(x, y)` before quantisation (1.0 is full intensity).
    pub fn radiance(&self, x: u32, y: u32) -> Vec3<R> {
        let dir = self.camera.ray_direction(x, y);
        self.tracer.trace(self.depth, Vec3::ZERO, dir)
    }

    /// Pixel `(x, y)` as the picture stores it. Pixels are independent of each other, so
    /// any order (or several threads) gives the same bytes.
    pub fn pixel(&self, x: u32, y: u32) -> Rgb8 {
        let c = self.radiance(x, y);
        Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise())
    }

    /// [`Self::radiance`], telling `observer` every step of the pixel's rays (`cardray
    /// explain`). The camera ray is traced on its own, not in a SIMD packet, and each
    /// light's shadow ray searches every sphere (to show its nearest): the same value.
    pub fn observe<O: Observer<R>>(&self, x: u32, y: u32, observer: O) -> Vec3<R> {
        let dir = self.camera.ray_direction(x, y);
        let tracer = self.tracer.observed(observer);
        tracer.follow(RayKind::Camera, self.depth, Vec3::ZERO, dir)
    }

    /// Fills `row` (at least the picture width long) with row `y`: the bytes of
    /// [`Self::pixel`] for each pixel, computed in packets of neighbouring camera rays where
    /// the format and the target have SIMD lanes (feature `simd`).
    pub fn render_row(&self, y: u32, row: &mut [Rgb8]) -> Result<(), SceneError> {
        let row = self.row_slice(row)?;
        #[cfg(all(
            feature = "simd",
            any(
                target_feature = "sse2",
                target_feature = "neon",
                target_feature = "simd128"
            )
        ))]
        if super::packet::render_row(&self.tracer, &self.camera, self.depth, y, row) {
            return Ok(());
        }
        for (x, pixel) in (0..self.width).zip(row.iter_mut()) {
            *pixel = self.pixel(x, y);
        }
        Ok(())
    }

    /// Renders the whole picture, top row first, handing each finished row to `sink`.
    /// `row` is the only pixel memory used; it must be at least the picture width long.
    pub fn render<S: ScanlineSink + ?Sized>(
        &self,
        row: &mut [Rgb8],
        sink: &mut S,
    ) -> Result<(), RenderError<S::Error>> {
        render_rows(self, row, sink).map(|_| ())
    }

    fn row_slice<'r>(&self, row: &'r mut [Rgb8]) -> Result<&'r mut [Rgb8], SceneError> {
        let len = row.len();
        row.get_mut(..self.width as usize)
            .ok_or(SceneError::RowBufferTooShort {
                width: self.width,
                len,
            })
    }
}

impl<R: Real> PixelRenderer for Renderer<'_, R> {
    fn width(&self) -> u32 {
        self.width
    }

    fn height(&self) -> u32 {
        self.height
    }

    fn pixel_and_samples(&self, x: u32, y: u32) -> (Rgb8, u32) {
        (self.pixel(x, y), 1)
    }

    fn render_row(&self, y: u32, row: &mut [Rgb8]) -> u64 {
        let width = u64::from(self.width);
        if Renderer::render_row(self, y, row).is_err() {
            // A row shorter than the picture: what fits, pixel by pixel.
            for (x, pixel) in (0..self.width).zip(row.iter_mut()) {
                *pixel = self.pixel(x, y);
            }
            return width.min(row.len() as u64);
        }
        width
    }
}

/// Renders `scene` with `settings` into `sink`, using `row` as the scanline buffer.
///
/// Shorthand for [`Renderer::new`] followed by [`Renderer::render`].
pub fn render<R: Real, S: ScanlineSink + ?Sized>(
    scene: &Scene<'_, R>,
    settings: &Settings,
    row: &mut [Rgb8],
    sink: &mut S,
) -> Result<(), RenderError<S::Error>> {
    Renderer::new(scene, settings)?.render(row, sink)
}

#[cfg(test)]
mod tests {
    use super::super::sphere::Sphere;
    use super::*;
    use crate::FnSink;

    static SPHERES: [Sphere<f64>; 2] = [
        Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]),
        Sphere::from_minray([3., -6., 15., 1., 0.8, 1., 7., 0., 0., 0., 0.6, 1.5]),
    ];
    static SCENE: Scene<'static, f64> = Scene::new(&SPHERES, Vec3::new(0.02, 0.02, 0.02), 25.0);

    #[test]
    fn sink_error_stops_the_render_at_that_row() {
        let settings = Settings::square::<f64>(8, 2, Variant::Card);
        let mut row = [Rgb8::default(); 8];
        let mut rows_seen = 0;
        let result = render(
            &SCENE,
            &settings,
            &mut row,
            &mut FnSink(|y: u32, _: &[Rgb8]| {
                rows_seen += 1;
                if y == 3 { Err("disk full") } else { Ok(()) }
            }),
        );
        assert_eq!(
            result,
            Err(RenderError::Sink {
                row: 3,
                error: "disk full"
            })
        );
        assert_eq!(rows_seen, 4);
    }

    #[test]
    fn short_row_buffer_and_deep_recursion_are_errors() {
        let settings = Settings::square::<f64>(8, 2, Variant::Card);
        let mut row = [Rgb8::default(); 7];
        let mut sink = FnSink(|_: u32, _: &[Rgb8]| Ok::<(), ()>(()));
        assert_eq!(
            render(&SCENE, &settings, &mut row, &mut sink),
            Err(RenderError::Scene(SceneError::RowBufferTooShort {
                width: 8,
                len: 7
            }))
        );
        let deep = Settings {
            depth: MAX_DEPTH + 1,
            ..settings
        };
        assert!(matches!(
            Renderer::new(&SCENE, &deep),
            Err(SceneError::DepthTooLarge { .. })
        ));
    }

    #[test]
    fn rows_arrive_in_order_with_the_picture_width() {
        let settings = Settings {
            width: 5,
            height: 3,
            ..Settings::square::<f64>(0, 3, Variant::Listing)
        };
        let mut row = [Rgb8::default(); 9];
        let mut seen = [0u32; 3];
        let mut next = 0;
        render(
            &SCENE,
            &settings,
            &mut row,
            &mut FnSink(|y: u32, pixels: &[Rgb8]| {
                assert_eq!(pixels.len(), 5);
                seen[next] = y;
                next += 1;
                Ok::<(), ()>(())
            }),
        )
        .unwrap();
        assert_eq!(seen, [0, 1, 2]);
    }

    #[test]
    fn pixel_order_does_not_matter() {
        let settings = Settings::square::<f64>(6, 3, Variant::Card);
        let renderer = Renderer::new(&SCENE, &settings).unwrap();
        let mut row = [Rgb8::default(); 6];
        renderer.render_row(4, &mut row).unwrap();
        for x in (0..6).rev() {
            assert_eq!(renderer.pixel(x, 4), row[x as usize]);
        }
    }
}
