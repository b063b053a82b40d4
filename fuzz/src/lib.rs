//! What the fuzz targets share: turning the input into text, and going one step past the
//! reader, so that a scene that reads is also converted to every number format, checked
//! by the core and rendered as a tiny picture (a panic anywhere on the way is a finding).
//!
//! Every step caps what a valid scene may ask for (picture size, recursion depth, rays a
//! pixel, shadow rays a light), so one input costs microseconds to a few milliseconds:
//! the targets look for panics, not for slow scenes.

use std::path::Path;

use cardray::{Rgb8, Vec3, whitted};
use cardray_host::accel::Choice;
use cardray_host::formats::{Format, HostReal, InFormat, Maths, with_format};
use cardray_host::obj::MeshFile;
use cardray_host::render::{AnyRenderer, Job, MinraySettings};
use cardray_host::scene_file::{
    MeshArrays, ObjectSpec, SceneFile, ShapeSpec, WorldData, WorldFile,
};

/// The side of the pictures rendered, in pixels.
pub const SIDE: u32 = 4;
/// The deepest recursion rendered (a file may ask for up to `cardray::MAX_DEPTH`).
pub const DEPTH: u32 = 3;
/// The most rays per pixel axis, and shadow rays per light axis, rendered.
pub const SAMPLES: u32 = 2;

/// The input as text: the readers take UTF-8, as `std::fs::read_to_string` hands it over.
pub fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Calls `f` with every number format and maths the command line offers.
fn every_format(mut f: impl FnMut(Format, Maths)) {
    for format in Format::LISTED {
        for maths in Maths::ALL {
            f(format, maths);
        }
    }
}

/// Renders every pixel of `renderer` (the bytes are not looked at).
fn render_all(renderer: AnyRenderer<'_>) {
    let mut row = vec![Rgb8::default(); renderer.width() as usize];
    for y in 0..renderer.height() {
        renderer.render_row(y, &mut row);
    }
}

/// Renders a minray scene that read well, `SIDE` pixels square, in every format; a
/// refusal is turned into its message with the file's line, as `cardray render` does.
pub fn render_minray(file: &SceneFile) {
    let job = Job::Minray {
        file,
        settings: MinraySettings {
            width: SIDE,
            height: SIDE,
            depth: file.depth.min(DEPTH),
            variant: file.variant.unwrap_or_default(),
            hit_strategy: None,
        },
    };
    every_format(|format, maths| {
        if let Err(e) = job.with_renderer(format, maths, |r, _| render_all(r)) {
            let _ = job.describe(&e);
        }
    });
}

/// Renders a lecture scene that read well, `SIDE` pixels square, in every format, with its
/// own structure, sampling and lights, each capped ([`DEPTH`], [`SAMPLES`]).
pub fn render_world(file: &WorldFile) {
    let mut file = file.clone();
    for light in &mut file.lights {
        match light {
            whitted::Light::Sphere { samples, .. } | whitted::Light::Rectangle { samples, .. } => {
                *samples = (*samples).min(SAMPLES);
            }
            whitted::Light::Point { .. } | whitted::Light::Directional { .. } => {}
        }
    }
    let mut settings = file.settings;
    settings.width = SIDE;
    settings.height = SIDE;
    settings.depth = settings.depth.min(DEPTH);
    settings.sampling = match settings.sampling {
        whitted::Sampling::Regular { n } => whitted::Sampling::Regular { n: n.min(SAMPLES) },
        whitted::Sampling::Jittered { n } => whitted::Sampling::Jittered { n: n.min(SAMPLES) },
        whitted::Sampling::Adaptive {
            threshold,
            max_depth,
        } => whitted::Sampling::Adaptive {
            threshold,
            max_depth: max_depth.min(SAMPLES),
        },
        whitted::Sampling::Centre => whitted::Sampling::Centre,
    };
    let job = Job::World {
        file: &file,
        settings,
        accel: file.accel,
    };
    every_format(|format, maths| {
        if let Err(e) = job.with_renderer(format, maths, |r, _| render_all(r)) {
            let _ = job.describe(&e);
        }
    });
}

/// Renders a mesh that read well as the one object of a lecture scene, `SIDE` pixels
/// square, seen from outside its bounding box, in every format, through the acceleration
/// structure `pick` chooses among `--accel`'s names.
pub fn render_mesh(mesh: &MeshFile, pick: usize) {
    let name = Choice::NAMES[pick % Choice::NAMES.len()];
    let Some(accel) = Choice::from_name(name) else {
        return;
    };
    every_format(|format, maths| with_format(format, maths, MeshWorld { mesh, accel }));
}

/// [`render_mesh`] in one number format.
struct MeshWorld<'m> {
    mesh: &'m MeshFile,
    accel: Choice,
}

impl InFormat for MeshWorld<'_> {
    type Output = ();

    fn call<R: HostReal>(self) {
        let Some((lo, hi)) = bounds(&self.mesh.positions) else {
            return;
        };
        let centre = (lo + hi) * 0.5;
        let reach = (hi - lo).length().max(1.0);
        let eye = centre + Vec3::new(0.3, -2.0, 0.7) * reach;
        if !eye.is_finite() {
            return;
        }
        let v = Vec3::<R>::from_f64;
        let data = WorldData::<R> {
            camera: whitted::Camera::LookAt(whitted::LookAt::pinhole(
                v(eye),
                v(centre),
                v(Vec3::new(0.0, 0.0, 1.0)),
                40.0,
            )),
            ambient: v(Vec3::new(0.1, 0.1, 0.1)),
            background: v(Vec3::new(0.0, 0.0, 0.2)),
            materials: vec![whitted::Material::matte(v(Vec3::new(0.8, 0.8, 0.8)))],
            lights: vec![whitted::Light::Point {
                position: v(eye),
                colour: v(Vec3::new(1.0, 1.0, 1.0)),
            }],
            vertex_arrays: Vec::new(),
            meshes: vec![MeshArrays::from_file(self.mesh)],
            objects: vec![ObjectSpec {
                shape: ShapeSpec::Mesh { mesh: 0 },
                transform: None,
                material: 0,
            }],
        };
        data.with_world(self.accel, |world, _| {
            if let Ok(renderer) = whitted::Renderer::new(world, &whitted::Settings::new(SIDE, SIDE))
            {
                render_all(&renderer);
            }
        });
    }
}

/// The smallest box around `points`, if there are any.
fn bounds(points: &[Vec3<f64>]) -> Option<(Vec3<f64>, Vec3<f64>)> {
    let first = *points.first()?;
    Some(points.iter().fold((first, first), |(lo, hi), p| {
        (
            Vec3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z)),
            Vec3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z)),
        )
    }))
}

/// The folder lecture scenes are read from: `fuzz/assets/`, whose only OBJ file is
/// `tiny.obj`, so `file = "tiny.obj"` reads a mesh and nothing else on the machine can be.
pub fn scene_folder() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets"))
}

/// Whether a lecture scene may name files outside [`scene_folder`]: `mesh`'s `file` is
/// read relative to the scene, so a string holding a path separator (after TOML's
/// escapes) could reach any file (`/dev/zero`). Without `/` and `\` in the text no string
/// can hold one; otherwise every string of the document is looked at.
pub fn may_leave_folder(text: &str) -> bool {
    if !text.contains(['/', '\\']) {
        return false;
    }
    match text.parse::<toml::Table>() {
        Ok(table) => table.values().any(holds_separator),
        // The reader refuses it before looking at any file.
        Err(_) => false,
    }
}

fn holds_separator(value: &toml::Value) -> bool {
    match value {
        toml::Value::String(s) => s.contains(['/', '\\']),
        toml::Value::Array(a) => a.iter().any(holds_separator),
        toml::Value::Table(t) => t.values().any(holds_separator),
        _ => false,
    }
}
