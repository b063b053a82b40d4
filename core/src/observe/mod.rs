//! Observers: what a tracer did for one pixel, told as it happens, for teaching.
//!
//! Both tracers are generic over an observer ([`minray::Observer`], [`whitted::Observer`])
//! and call it at each step: a ray starts, an object is tested, the nearest hit is found,
//! each term of the shading equation is added. The renderers use [`Silent`], whose methods
//! are empty and whose [`minray::Observer::ACTIVE`] is `false`: it is a zero-sized type, every
//! call inlines to nothing, and the work done only to tell an observer is skipped, so a
//! render's instructions and bytes are those of a tracer without the hook.
//!
//! Methods take `&self`: an observer that records keeps its record behind interior
//! mutability (the host's `explain` uses a `RefCell`), so the tracer's closures can hold it.
//! `cardray explain` (`docs/explain.md`) is built on these.

pub mod minray;
pub mod whitted;

/// Why a ray was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RayKind {
    /// From the eye through the pixel.
    Camera,
    /// From a hit point toward a light, asking whether anything is in the way.
    Shadow,
    /// The mirror reflection at a hit.
    Reflected,
    /// The ray bent through a transparent surface (Snell's law).
    Refracted,
}

impl RayKind {
    /// The kind's name, as `explain` prints it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Camera => "camera",
            Self::Shadow => "shadow",
            Self::Reflected => "reflected",
            Self::Refracted => "refracted",
        }
    }
}

/// The observer that observes nothing: what renders use. Zero-sized, and every method is
/// empty, so a tracer with it compiles to the tracer without the hook.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Silent;
