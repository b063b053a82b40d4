//! `cardray explain`: the ray tree of one pixel, in the tracer's own numbers.
//!
//! The core's tracers tell an observer every step they take (`cardray::observe`); the
//! [`collect`] observer builds a [`tree`] of it, which [`text`] prints as an indented tree
//! (80 columns) and [`json`] serialises. The pixel is computed by the renderer itself
//! (`minray::Renderer::observe`, `whitted::Renderer::observe`), so the tree's last line is
//! the rendered picture's pixel. Nothing here touches files, threads or a terminal: the
//! web playground calls [`minray_source`] with the text of its editor.

mod collect;
mod json;
mod text;
pub mod tree;

use std::fmt;
use std::path::Path;

use cardray::{Vec3, minray};
use serde::Serialize;

use crate::formats::{Format, HostReal, InFormat, Maths, with_format};
use crate::minray_settings::MinraySettings;
use crate::scene_file::{SceneFile, parse_minray_header, parse_toml};
// Lecture scenes and `job` are the command's (feature `cli`); minray's pixels are also the
// playground's module's, built without it.
#[cfg(feature = "cli")]
use crate::{
    accel::Choice,
    render::Job,
    scene_file::{WorldFile, light_kind},
};
#[cfg(feature = "cli")]
use cardray::whitted;
use collect::Collector;
use tree::{Ray, V3};

/// The ray tree of one pixel (of one of its camera samples), with what it was computed
/// with and the pixel's bytes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Explanation {
    /// The scene file, as given.
    pub scene: String,
    /// `minray` or `phong` (the lecture's renderer).
    pub model: &'static str,
    /// Size, number format, constants or sampling, depth: `64x64, f64, listing constants,
    /// original hits, depth 5`.
    pub settings: String,
    /// Which of the renderer's paths the tree follows, and why the bytes are the render's.
    pub path: String,
    /// The pixel's column.
    pub x: u32,
    /// The pixel's row (0 at the top).
    pub y: u32,
    /// Each object's name, by number: `sphere 3 (light)`, `object 2 (plane, mirror)`.
    pub objects: Vec<String>,
    /// Each light's name, by number (the lecture's renderer; minray's lights are spheres).
    pub lights: Vec<String>,
    /// The camera sample the tree is of (0 when the pixel takes one).
    pub sample: u32,
    /// Every camera sample's colour, in the order they were traced.
    pub samples: Vec<V3>,
    /// The tree: the camera ray of sample [`Self::sample`].
    pub tree: Ray,
    /// The pixel's colour: the samples' average, as the renderer computed it.
    pub colour: V3,
    /// The pixel's bytes, as the picture stores them.
    pub pixel: [u8; 3],
}

impl Explanation {
    /// The indented tree, each line at most 80 columns; the last is
    /// `pixel (X, Y) = R G B`.
    pub fn text(&self) -> String {
        text::render(self)
    }

    /// The same as JSON (every number in full).
    pub fn json(&self) -> String {
        json::render(self)
    }
}

/// Why a pixel cannot be explained.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// The scene or the settings were refused, as `cardray render` refuses them
    /// (`file:line: ...`, `settings: ...`).
    Scene(String),
    /// The pixel is not in the picture.
    Pixel {
        /// Column asked for.
        x: u32,
        /// Row asked for.
        y: u32,
        /// Picture width.
        width: u32,
        /// Picture height.
        height: u32,
    },
    /// The pixel has no such camera sample.
    Sample {
        /// Sample asked for.
        sample: u32,
        /// How many the pixel takes.
        count: u32,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Scene(message) => f.write_str(message),
            Self::Pixel {
                x,
                y,
                width,
                height,
            } => write!(
                f,
                "pixel ({x}, {y}) is outside the {width}x{height} picture (x is 0 to {}, y is 0 \
                 to {})",
                width.saturating_sub(1),
                height.saturating_sub(1)
            ),
            Self::Sample { sample, count } => write!(
                f,
                "--sample {sample}: this pixel takes {count} camera sample{} (0 to {})",
                if *count == 1 { "" } else { "s" },
                count.saturating_sub(1)
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Explains pixel `(x, y)` of the scene whose source `text` came from the file `name`
/// (`.h`: a minray header; otherwise minray TOML): what the playground calls. Errors are
/// `cardray render`'s, naming `name` and the line.
pub fn minray_source(
    name: &str,
    text: &str,
    settings: &MinraySettings,
    number: (Format, Maths),
    (x, y): (u32, u32),
) -> Result<Explanation, Error> {
    let path = Path::new(name);
    let header = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("h"));
    let file = if header {
        parse_minray_header(path, text)
    } else {
        parse_toml(path, text)
    }
    .map_err(|e| Error::Scene(e.to_string()))?;
    self::minray(&file, settings, number, (x, y))
}

#[cfg(feature = "cli")]
/// Explains pixel `(x, y)` of a loaded scene of either renderer, rendered as `job` says,
/// the tree being of camera sample `sample` (lecture scenes; minray takes one).
pub fn job(
    job: &Job<'_>,
    number: (Format, Maths),
    (x, y): (u32, u32),
    sample: u32,
) -> Result<Explanation, Error> {
    match *job {
        Job::Minray { file, settings } => {
            if sample != 0 {
                return Err(Error::Sample { sample, count: 1 });
            }
            self::minray(file, &settings, number, (x, y))
        }
        Job::World {
            file,
            settings,
            accel,
        } => world(file, &settings, accel, number, (x, y), sample),
    }
}

/// Explains pixel `(x, y)` of a minray scene.
pub fn minray(
    file: &SceneFile,
    settings: &MinraySettings,
    number: (Format, Maths),
    (x, y): (u32, u32),
) -> Result<Explanation, Error> {
    in_picture((x, y), (settings.width, settings.height))?;
    let (format, maths) = number;
    with_format(
        format,
        maths,
        MinrayJob {
            file,
            settings,
            number,
            at: (x, y),
        },
    )
}

#[cfg(feature = "cli")]
/// Explains pixel `(x, y)`, camera sample `sample`, of a lecture scene.
pub fn world(
    file: &WorldFile,
    settings: &whitted::Settings,
    accel: Choice,
    number: (Format, Maths),
    (x, y): (u32, u32),
    sample: u32,
) -> Result<Explanation, Error> {
    in_picture((x, y), (settings.width, settings.height))?;
    let (format, maths) = number;
    with_format(
        format,
        maths,
        WorldJob {
            file,
            settings,
            accel,
            number,
            at: (x, y),
            sample,
        },
    )
}

fn in_picture((x, y): (u32, u32), (width, height): (u32, u32)) -> Result<(), Error> {
    if x < width && y < height {
        Ok(())
    } else {
        Err(Error::Pixel {
            x,
            y,
            width,
            height,
        })
    }
}

fn quantised<R: HostReal>(c: Vec3<R>) -> [u8; 3] {
    [c.x.quantise(), c.y.quantise(), c.z.quantise()]
}

fn f64s<R: HostReal>(c: Vec3<R>) -> V3 {
    [c.x.to_f64(), c.y.to_f64(), c.z.to_f64()]
}

struct MinrayJob<'a> {
    file: &'a SceneFile,
    settings: &'a MinraySettings,
    number: (Format, Maths),
    at: (u32, u32),
}

impl InFormat for MinrayJob<'_> {
    type Output = Result<Explanation, Error>;

    fn call<R: HostReal>(self) -> Self::Output {
        let Self {
            file,
            settings,
            number,
            at: (x, y),
        } = self;
        // The command's message for a refused scene: `Job::describe`, which without the
        // command is the file's line (the playground renders with the file's own size and
        // depth, so only the number format can refuse it).
        #[cfg(feature = "cli")]
        let describe = |e: &cardray::SceneError| {
            Job::Minray {
                file,
                settings: *settings,
            }
            .describe(e)
        };
        #[cfg(not(feature = "cli"))]
        let describe = |e: &cardray::SceneError| file.locate(e).to_string();
        let spheres: Vec<minray::Sphere<R>> =
            file.spheres.iter().map(minray::Sphere::from_f64).collect();
        let scene = minray::Scene::new(&spheres, Vec3::from_f64(file.ambient), file.aov_degrees);
        let core = settings.for_real::<R>();
        let renderer =
            minray::Renderer::new(&scene, &core).map_err(|e| Error::Scene(describe(&e)))?;
        let collector = Collector::new(core.depth, 0);
        let colour = renderer.observe(x, y, &collector);
        let collected = collector.finish();
        let objects = file
            .spheres
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let m = &s.material;
                let what = if m.diffuse == 0.0 && m.specular == 0.0 && m.transmission == 0.0 {
                    " (light)"
                } else if m.emission != 0.0 {
                    " (lights others)"
                } else {
                    ""
                };
                format!("sphere {}{what}", i + 1)
            })
            .collect();
        let (format, maths) = number;
        let settings_line = format!(
            "{}x{}, {}, {} constants, {} hits, depth {}",
            core.width,
            core.height,
            crate::formats::describe(format, maths),
            core.variant.name(),
            core.hit_strategy.name(),
            core.depth
        );
        Ok(Explanation {
            scene: file.path.display().to_string(),
            model: "minray",
            settings: settings_line,
            path: "the camera ray traced on its own (renders trace camera and shadow rays in \
                   SIMD packets where the format has lanes: the same bytes); each shadow ray \
                   searches every sphere, to name its blocker"
                .to_owned(),
            x,
            y,
            objects,
            lights: Vec::new(),
            sample: 0,
            samples: collected.samples,
            tree: collected.tree.unwrap_or_default(),
            colour: f64s(colour),
            pixel: quantised(colour),
        })
    }
}

#[cfg(feature = "cli")]
struct WorldJob<'a> {
    file: &'a WorldFile,
    settings: &'a whitted::Settings,
    accel: Choice,
    number: (Format, Maths),
    at: (u32, u32),
    sample: u32,
}

#[cfg(feature = "cli")]
impl InFormat for WorldJob<'_> {
    type Output = Result<Explanation, Error>;

    fn call<R: HostReal>(self) -> Self::Output {
        let Self {
            file,
            settings,
            accel,
            number,
            at: (x, y),
            sample,
        } = self;
        let job = Job::World {
            file,
            settings: *settings,
            accel,
        };
        let describe = |e: cardray::SceneError| Error::Scene(job.describe(&e));
        let collector = Collector::new(settings.depth, sample);
        let (colour, count, search) =
            file.data::<R>()
                .with_world(accel, |world, report| -> Result<_, Error> {
                    let renderer = whitted::Renderer::new(world, settings).map_err(describe)?;
                    let (colour, count) = renderer.observe(x, y, &collector);
                    let search = match report.objects.kind {
                        cardray::accel::AccelKind::None => "searched linearly".to_owned(),
                        kind => format!("searched by the {}", kind.name()),
                    };
                    Ok((colour, count, search))
                })?;
        let collected = collector.finish();
        let tree = collected.tree.ok_or(Error::Sample { sample, count })?;
        let objects = file
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let material = file
                    .materials
                    .get(o.material)
                    .map_or("", |m| m.name.as_str());
                format!("object {} ({}, {material})", i + 1, o.shape.kind())
            })
            .collect();
        let lights = file
            .lights
            .iter()
            .enumerate()
            .map(|(i, l)| format!("light {} ({})", i + 1, light_kind(l)))
            .collect();
        let (format, maths) = number;
        let settings_line = format!(
            "{}x{}, {}, {} sampling, depth {}, seed {}",
            settings.width,
            settings.height,
            crate::formats::describe(format, maths),
            crate::bake::SamplingChoice::of(settings.sampling).name(),
            settings.depth,
            settings.seed
        );
        Ok(Explanation {
            scene: file.path.display().to_string(),
            model: "phong",
            settings: settings_line,
            path: format!(
                "camera rays cast, objects {search} (renders may find first \
                 hits by the ID buffer and test area lights' shadow rays in SIMD packets: the \
                 same bytes); area lights' shadow rays traced one by one"
            ),
            x,
            y,
            objects,
            lights,
            sample,
            samples: collected.samples,
            tree,
            colour: f64s(colour),
            pixel: quantised(colour),
        })
    }
}
