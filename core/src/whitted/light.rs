//! Lights: points, directions, and area lights that give soft shadows.

use crate::{Real, Vec3};

/// A light of the lecture's renderer. Lights are not visible themselves; they illuminate.
///
/// Area lights are sampled: each shading point sends `samples x samples` shadow rays to
/// jittered points on the light, and the visible fraction scales its contribution, which
/// blurs shadow edges ("blurred edges" in the lecture's list of subtleties).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light<R> {
    /// All light from one point; hard shadows.
    Point {
        /// Where the light is.
        position: Vec3<R>,
        /// Its colour and strength (RGB).
        colour: Vec3<R>,
    },
    /// Parallel light from infinitely far away (the sun); hard shadows.
    Directional {
        /// The direction the light travels (it need not be unit length).
        direction: Vec3<R>,
        /// Its colour and strength.
        colour: Vec3<R>,
    },
    /// A glowing sphere, sampled over the disc it shows the shading point.
    Sphere {
        /// Centre.
        centre: Vec3<R>,
        /// Radius.
        radius: R,
        /// Its colour and strength.
        colour: Vec3<R>,
        /// Shadow rays per axis (`samples^2` in all).
        samples: u32,
    },
    /// A glowing parallelogram `corner + u edge_u + v edge_v`, `0 <= u, v <= 1`.
    Rectangle {
        /// One corner.
        corner: Vec3<R>,
        /// One edge from the corner.
        edge_u: Vec3<R>,
        /// The other edge from the corner.
        edge_v: Vec3<R>,
        /// Its colour and strength.
        colour: Vec3<R>,
        /// Shadow rays per axis (`samples^2` in all).
        samples: u32,
    },
}

/// The most shadow rays per axis an area light may ask for.
pub const MAX_LIGHT_SAMPLES: u32 = 64;

impl<R: Real> Light<R> {
    /// The light's colour and strength.
    pub fn colour(&self) -> Vec3<R> {
        match *self {
            Self::Point { colour, .. }
            | Self::Directional { colour, .. }
            | Self::Sphere { colour, .. }
            | Self::Rectangle { colour, .. } => colour,
        }
    }

    /// Shadow rays per axis: 1 for points and directions.
    pub fn samples_per_axis(&self) -> u32 {
        match *self {
            Self::Point { .. } | Self::Directional { .. } => 1,
            Self::Sphere { samples, .. } | Self::Rectangle { samples, .. } => samples,
        }
    }

    /// Checks the numbers; the reason names what is wrong.
    pub fn validate(&self) -> Result<(), &'static str> {
        if !self.colour().is_finite() {
            return Err("the light's colour is NaN or infinite");
        }
        match *self {
            Self::Point { position, .. } if !position.is_finite() => {
                Err("the light's position is NaN or infinite")
            }
            Self::Directional { direction, .. } if direction.try_unit().is_none() => {
                Err("the light's direction must be a finite, non-zero vector")
            }
            Self::Sphere { centre, radius, .. }
                if !centre.is_finite() || !radius.is_finite() || radius <= R::ZERO =>
            {
                Err("a sphere light needs a finite centre and a positive radius")
            }
            Self::Rectangle {
                corner,
                edge_u,
                edge_v,
                ..
            } if !corner.is_finite() || edge_u.cross(edge_v).try_unit().is_none() => {
                Err("a rectangle light needs a finite corner and two non-parallel edges")
            }
            _ if self.samples_per_axis() == 0 || self.samples_per_axis() > MAX_LIGHT_SAMPLES => {
                Err("an area light takes 1 to 64 samples per axis")
            }
            _ => Ok(()),
        }
    }
}
