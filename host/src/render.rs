//! One render of a loaded scene of either renderer, in a number format chosen at run time.
//!
//! A [`Job`] is a scene file and the settings to render it with. [`Job::with_renderer`]
//! converts the scene to the format, checks it as the core's renderers do and hands the
//! renderer to a closure: `cardray render` writes its rows to a picture file
//! ([`Job::to_file`]), `cardray analyze` keeps them in memory and `cardray chart` times them.

use std::marker::PhantomData;
use std::path::Path;

use cardray::{PixelRenderer, RenderError, RenderStats, SceneError, Vec3, minray, whitted};

use crate::accel::Choice;
use crate::band::BandSpec;
use crate::formats::{Format, HostReal, InFormat, Maths, with_format};
use crate::guard::{self, Cost, Rate};
pub use crate::minray_settings::MinraySettings;
use crate::output::{AtomicPicture, PictureFormat};
use crate::parallel::{self, Threads};
use crate::scene_file::{AnyScene, BuildReport, SceneFile, WorldFile};

/// Every file a loaded scene was read from: the scene and the meshes it names (what no
/// output may replace, [`crate::output::refuse_output_over_input`]).
pub fn inputs<'a>(scene: &'a Path, file: &'a AnyScene) -> Vec<&'a Path> {
    let mut inputs = vec![scene];
    if let AnyScene::World(world) = file {
        inputs.extend(world.meshes.iter().map(|m| m.source.as_path()));
    }
    inputs
}

/// A renderer of either kind, in some number format.
pub type AnyRenderer<'r> = &'r (dyn PixelRenderer + Sync);

/// A scene and its settings, independent of the number format.
#[derive(Clone, Copy, Debug)]
pub enum Job<'a> {
    /// A minray scene.
    Minray {
        /// The scene.
        file: &'a SceneFile,
        /// Picture size, depth and constant set; the hit strategy is filled in per format.
        settings: MinraySettings,
    },
    /// A lecture scene.
    World {
        /// The scene.
        file: &'a WorldFile,
        /// Picture size, depth, sampling and seed.
        settings: whitted::Settings,
        /// The acceleration structure (`--accel`, else `[render] accel`).
        accel: Choice,
    },
}

/// What a renderer was built with, beside the pixels: for the summary line and reports.
#[derive(Clone, Debug, PartialEq)]
pub enum Built {
    /// A minray scene and the hit strategy it uses.
    Minray(minray::HitStrategy),
    /// A lecture scene and the structures built over it.
    World(BuildReport),
}

/// What a render writes: a whole picture, or one band of it for `cardray merge`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// The whole picture, in this format.
    Picture(PictureFormat),
    /// Rows `I*H/N .. (I+1)*H/N` into a band file.
    Band(BandSpec),
}

/// A band file holds its rows as raw RGB, as a binary PPM does.
const BAND_PIXELS: PictureFormat = PictureFormat::Ppm { ascii: false };

impl Job<'_> {
    /// Builds the renderer in `format` and `maths` and calls `then` with it and what it
    /// was built with (minray's hit strategy, the lecture scene's structures). `Err` is the core's refusal of the scene or
    /// settings (a format that cannot hold the scene's range, say).
    pub fn with_renderer<T>(
        &self,
        format: Format,
        maths: Maths,
        then: impl FnOnce(AnyRenderer<'_>, &Built) -> T,
    ) -> Result<T, SceneError> {
        with_format(
            format,
            maths,
            Build {
                job: self,
                then,
                out: PhantomData,
            },
        )
    }

    /// Renders into the picture file `path` on `threads`, atomically: the file appears
    /// only when complete. The error names the file and line, or the setting, or the write.
    pub fn to_file(
        &self,
        (format, maths): (Format, Maths),
        path: &Path,
        picture: PictureFormat,
        threads: Threads,
    ) -> Result<(RenderStats, Built), String> {
        let (width, height) = self.size();
        self.with_renderer(format, maths, |renderer, built| {
            let mut file =
                AtomicPicture::create(path, picture, width, height).map_err(|e| e.to_string())?;
            let stats = parallel::render(renderer, threads, file.sink()).map_err(|e| match e {
                RenderError::Scene(e) => self.describe(&e),
                RenderError::Sink { row, error } => {
                    format!("{}: writing failed at row {row}: {error}", path.display())
                }
            })?;
            file.commit().map_err(|e| e.to_string())?;
            Ok((stats, built.clone()))
        })
        .map_err(|e| self.describe(&e))?
    }

    /// Refuses a render over the cost limits ([`guard::MAX_RAYS`] rays or
    /// [`guard::MAX_OUTPUT_BYTES`] of output) unless `yes`, before any pixel, with the figures
    /// and the time at a rate measured on a sample of the picture (taken only then).
    /// `Ok(Some(note))`: over the limits and going ahead.
    pub fn guard(
        &self,
        number: (Format, Maths),
        output: Output,
        threads: Threads,
        yes: bool,
    ) -> Result<Option<String>, String> {
        let (cost, picture) = match output {
            Output::Picture(picture) => (Cost::of(self, picture), picture),
            Output::Band(band) => (Cost::of_band(self, band), BAND_PIXELS),
        };
        guard::check(&cost, threads.count(), yes, || {
            Rate::measure(self, number, picture)
        })
    }

    /// The picture size.
    pub fn size(&self) -> (u32, u32) {
        match self {
            Self::Minray { settings, .. } => (settings.width, settings.height),
            Self::World { settings, .. } => (settings.width, settings.height),
        }
    }

    /// Names the file and line for scene errors. The file was checked with its own
    /// settings when it was read, so size, depth and sampling errors are the command line's.
    pub fn describe(&self, error: &SceneError) -> String {
        match error {
            SceneError::EmptyPicture { .. }
            | SceneError::PictureTooLarge { .. }
            | SceneError::DepthTooLarge { .. }
            | SceneError::Sampling(_)
            | SceneError::RowBufferTooShort { .. } => format!("settings: {error}"),
            _ => match self {
                Self::Minray { file, .. } => file.locate(error).to_string(),
                Self::World { file, .. } => file.locate(error).to_string(),
            },
        }
    }

    /// Why the scene was refused, without the file's name (a row of a chart or report).
    pub fn reason(&self, error: &SceneError) -> String {
        match self {
            Self::Minray { .. } => error.to_string(),
            Self::World { file, .. } => file.locate(error).message,
        }
    }
}

/// [`Job::with_renderer`] in a number format.
struct Build<'j, 'a, F, T> {
    job: &'j Job<'a>,
    then: F,
    out: PhantomData<fn() -> T>,
}

impl<F, T> InFormat for Build<'_, '_, F, T>
where
    F: FnOnce(AnyRenderer<'_>, &Built) -> T,
{
    type Output = Result<T, SceneError>;

    fn call<R: HostReal>(self) -> Self::Output {
        match *self.job {
            Job::Minray { file, settings } => {
                let spheres: Vec<minray::Sphere<R>> =
                    file.spheres.iter().map(minray::Sphere::from_f64).collect();
                let scene =
                    minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
                let settings = settings.for_real::<R>();
                let renderer = minray::Renderer::new(&scene, &settings)?;
                Ok((self.then)(
                    &renderer,
                    &Built::Minray(settings.hit_strategy),
                ))
            }
            Job::World {
                file,
                settings,
                accel,
            } => file.data::<R>().with_world(accel, |world, report| {
                let renderer = whitted::Renderer::new(world, &settings)?;
                if settings.first_hit == whitted::FirstHit::IdBuffer {
                    let mut footprints = vec![whitted::Footprint::EMPTY; world.objects.len()];
                    let source = IdBuffered {
                        renderer: &renderer,
                        frame: renderer.id_buffer(&mut footprints)?,
                        objects: world.objects.len(),
                    };
                    return Ok((self.then)(&source, &Built::World(report.clone())));
                }
                Ok((self.then)(&renderer, &Built::World(report.clone())))
            }),
        }
    }
}

/// A lecture renderer whose camera rays start from a per-row ID buffer (`--first-hit
/// id-buffer`): each row builds its candidates in memory of its own, so rows may still be
/// rendered on any thread. The same bytes as the renderer alone.
struct IdBuffered<'r, 'f, 'w, R> {
    renderer: &'r whitted::Renderer<'w, R>,
    frame: whitted::IdBuffer<'f, 'w, R>,
    objects: usize,
}

impl<R: cardray::Real> PixelRenderer for IdBuffered<'_, '_, '_, R> {
    fn width(&self) -> u32 {
        self.renderer.width()
    }

    fn height(&self) -> u32 {
        self.renderer.height()
    }

    fn pixel_and_samples(&self, x: u32, y: u32) -> (cardray::Rgb8, u32) {
        self.renderer.pixel_and_samples(x, y)
    }

    fn render_row(&self, y: u32, row: &mut [cardray::Rgb8]) -> u64 {
        let mut entries = vec![whitted::RowEntry::EMPTY; self.objects];
        let mut best = vec![0; self.width() as usize];
        match self.frame.row(y, &mut entries, &mut best) {
            Ok(ids) => self.renderer.render_row_in(&ids, row),
            // Unreachable: the buffers are sized for the frame.
            Err(_) => PixelRenderer::render_row(self.renderer, y, row),
        }
    }
}
