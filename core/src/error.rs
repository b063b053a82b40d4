//! What can be wrong with a scene, its settings or the caller's buffers.

use core::fmt;

use crate::minray::SPHERE_FIELDS;

/// A scene or render setting the renderer refuses, found before any pixel is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneError {
    /// A picture side is zero.
    EmptyPicture {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A picture side exceeds [`crate::MAX_SIDE`].
    PictureTooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The limit.
        max: u32,
    },
    /// The angle of view (degrees) is not strictly between 0 and 180.
    AngleOfView(f64),
    /// The recursion depth exceeds [`crate::MAX_DEPTH`].
    DepthTooLarge {
        /// Requested depth.
        depth: u32,
        /// The limit.
        max: u32,
    },
    /// The ambient colour has a NaN or infinite component.
    NonFiniteAmbient,
    /// A sphere's number is NaN or infinite.
    NonFinite {
        /// Index of the sphere in the scene.
        sphere: usize,
        /// Index of the number in [`SPHERE_FIELDS`].
        field: usize,
    },
    /// A sphere's radius is negative.
    NegativeRadius {
        /// Index of the sphere in the scene.
        sphere: usize,
        /// The radius given.
        radius: f64,
    },
    /// A sphere's radius squared overflows the number format, so every ray would miss it.
    RadiusTooLarge {
        /// The number format's name.
        format: &'static str,
        /// Index of the sphere in the scene.
        sphere: usize,
        /// The radius given.
        radius: f64,
    },
    /// A transparent sphere (`kt != 0`) has an index of refraction that is not positive.
    RefractiveIndex {
        /// Index of the sphere in the scene.
        sphere: usize,
        /// The index given.
        ior: f64,
    },
    /// More spheres than a fixed-capacity buffer holds.
    TooManySpheres {
        /// The buffer's capacity.
        capacity: usize,
    },
    /// The camera cannot make rays (see the message).
    Camera(&'static str),
    /// An object, material or light of a world is invalid.
    Invalid {
        /// `"object"`, `"material"` or `"light"`.
        what: &'static str,
        /// Its index in the world's array.
        index: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// An object names a material the world does not have.
    NoSuchMaterial {
        /// The object's index.
        object: usize,
        /// The material index it names.
        material: usize,
        /// How many materials there are.
        count: usize,
    },
    /// Sampling asks for an impossible number of samples (see the message).
    Sampling(&'static str),
    /// The scene does not fit a bounded number format (fixed point): two of its points lie
    /// further apart than the format can square, or a sphere is smaller than the format's
    /// resolution renders (see [`crate::Real::MAX_DISTANCE`], [`crate::Real::MIN_RADIUS`]).
    FormatRange {
        /// The format's name.
        format: &'static str,
        /// Index of the sphere concerned.
        sphere: usize,
        /// The format's limit.
        limit: f64,
        /// The scene's value.
        value: f64,
        /// Whether the sphere is too small (`limit` is the least radius) rather than too
        /// far away (`limit` is the longest distance).
        too_small: bool,
    },
    /// An object of a world lies further from a ray origin than a bounded number format
    /// (fixed point) can square, or is a sphere smaller than the format renders.
    WorldRange {
        /// The format's name.
        format: &'static str,
        /// Index of the object concerned.
        object: usize,
        /// The format's limit.
        limit: f64,
        /// The scene's value.
        value: f64,
        /// Whether the object is too small (`limit` is the least radius).
        too_small: bool,
    },
    /// The ambient colour plus every light's `kl * colour` can exceed the number format's
    /// range, so the light falling on a surface would not be a finite number.
    LightTooBright {
        /// The format's name.
        format: &'static str,
    },
    /// The caller's row buffer is shorter than the picture is wide.
    RowBufferTooShort {
        /// Pixels a row needs.
        width: u32,
        /// Pixels the buffer has.
        len: usize,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::EmptyPicture { width, height } => {
                write!(
                    f,
                    "picture size {width}x{height}: both sides must be at least 1"
                )
            }
            Self::PictureTooLarge { width, height, max } => {
                write!(
                    f,
                    "picture size {width}x{height}: sides are limited to {max}"
                )
            }
            Self::AngleOfView(aov) => write!(
                f,
                "angle of view {aov}: must be strictly between 0 and 180 degrees"
            ),
            Self::DepthTooLarge { depth, max } => {
                write!(f, "depth {depth}: the recursion depth is limited to {max}")
            }
            Self::NonFiniteAmbient => f.write_str("ambient colour: must be finite numbers"),
            Self::NonFinite { sphere, field } => write!(
                f,
                "sphere {}, {}: must be a finite number",
                sphere + 1,
                field_name(field)
            ),
            Self::NegativeRadius { sphere, radius } => {
                write!(f, "sphere {}, radius: {radius} is negative", sphere + 1)
            }
            Self::RefractiveIndex { sphere, ior } => write!(
                f,
                "sphere {}, ir: {ior} must be positive for a transparent sphere (kt != 0)",
                sphere + 1
            ),
            Self::TooManySpheres { capacity } => {
                write!(f, "too many spheres: this build holds at most {capacity}")
            }
            Self::Camera(reason) => write!(f, "camera: {reason}"),
            Self::Invalid {
                what,
                index,
                reason,
            } => write!(f, "{what} {}: {reason}", index + 1),
            Self::NoSuchMaterial {
                object,
                material,
                count,
            } => write!(
                f,
                "object {}: material {} does not exist (there are {count})",
                object + 1,
                material + 1
            ),
            Self::Sampling(reason) => write!(f, "sampling: {reason}"),
            Self::RadiusTooLarge {
                format,
                sphere,
                radius,
            } => write!(
                f,
                "sphere {}: radius {radius:e} is too large: its square overflows {format}, so \
                 every ray would miss the sphere",
                sphere + 1
            ),
            Self::LightTooBright { format } => write!(
                f,
                "lights: the ambient colour plus every sphere's kl times its colour \
                 overflows {format}"
            ),
            Self::FormatRange {
                format,
                sphere,
                limit,
                value,
                too_small: false,
            } => {
                write!(
                    f,
                    "sphere {}: distances up to {limit} fit {format} (their squares must fit); ",
                    sphere + 1
                )?;
                if value.is_finite() {
                    write!(f, "this scene spans {value:.1}")
                } else {
                    write!(f, "this scene's coordinates exceed the format")
                }
            }
            Self::FormatRange {
                format,
                sphere,
                limit,
                value,
                too_small: true,
            } => write!(
                f,
                "sphere {}: radius {value} is below {limit}, the least {format} renders without \
                 self-intersection",
                sphere + 1
            ),
            Self::WorldRange {
                format,
                object,
                limit,
                value,
                too_small: false,
            } => write!(
                f,
                "object {}: distances up to {limit} fit {format} (their squares must fit); \
                 this scene spans {value:.1}",
                object + 1
            ),
            Self::WorldRange {
                format,
                object,
                limit,
                value,
                too_small: true,
            } => write!(
                f,
                "object {}: radius {value} is below {limit}, the least {format} renders",
                object + 1
            ),
            Self::RowBufferTooShort { width, len } => write!(
                f,
                "row buffer of {len} pixels is shorter than the picture width {width}"
            ),
        }
    }
}

fn field_name(field: usize) -> &'static str {
    SPHERE_FIELDS.get(field).copied().unwrap_or("?")
}

impl core::error::Error for SceneError {}

/// Why a render stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RenderError<E> {
    /// The scene or settings were refused before rendering began.
    Scene(SceneError),
    /// The sink failed on a row; rendering stopped there.
    Sink {
        /// The row being delivered.
        row: u32,
        /// The sink's error.
        error: E,
    },
}

impl<E> From<SceneError> for RenderError<E> {
    fn from(e: SceneError) -> Self {
        Self::Scene(e)
    }
}

impl<E: fmt::Display> fmt::Display for RenderError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Scene(e) => e.fmt(f),
            Self::Sink { row, error } => write!(f, "output failed at row {row}: {error}"),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> core::error::Error for RenderError<E> {}
