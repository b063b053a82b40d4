//! The ray tree of one pixel, as plain data: what [`super::Explanation`] holds, what the
//! text form prints and the JSON form serialises. Numbers are the tracer's, converted to
//! `f64` (exactly, for `f64`, `f32` and Q16.16).

use serde::Serialize;

/// A point, a direction or a colour.
pub type V3 = [f64; 3];

/// One ray and everything the tracer did with it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Ray {
    /// `camera`, `shadow`, `reflected` or `refracted`.
    pub kind: &'static str,
    /// The bounce it belongs to: 0 for the camera ray and its shadow rays, 1 for the rays
    /// its hit makes, and so on.
    pub depth: u32,
    /// Where it starts.
    pub origin: V3,
    /// Its unit direction.
    pub dir: V3,
    /// The objects it was tested against, in the order they were tested.
    pub tests: Vec<Test>,
    /// The nearest hit: object number (0-based) and distance `t`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nearest: Option<Nearest>,
    /// It hit nothing: the colour it sees instead (minray's ambient, the background).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub missed: Option<V3>,
    /// (minray) It hit a light (`kd = ks = kt = 0`): the light's glow is its colour.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub glow: Option<V3>,
    /// The hit point and the normal that shading used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hit: Option<Hit>,
    /// (lecture) `k_A * ambient * colour`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient: Option<V3>,
    /// What each light gave the hit point, in the order they were added.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<LightShare>,
    /// (minray) The light at the point: the ambient colour plus the lights' shares.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub light_sum: Option<V3>,
    /// The terms of the colour, in the order they were added.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub terms: Vec<Term>,
    /// No level was left for the material's reflected or refracted ray.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub out_of_depth: bool,
    /// The refracted ray could not leave: total internal reflection.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub total_internal_reflection: bool,
    /// The colour this ray returns (shadow rays return none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub colour: Option<V3>,
}

/// One object tested against a ray.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Test {
    /// The object's number (0-based; the text form counts from 1, as error messages do).
    pub object: usize,
    /// `nearest` (the new nearest so far), `sky` (minray's listing: no real root, counted as
    /// hit about 10000 away), `farther`, `behind` (the root is rejected by the constant
    /// set's epsilon), `miss` or `culled` (its bounding box is missed).
    pub result: &'static str,
    /// The distance: minray's chosen root, or the lecture renderer's hit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
    /// (minray) Both roots and the constant set's decisions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roots: Option<Roots>,
}

/// minray's roots of a ray against a sphere.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Roots {
    /// `b - u`.
    pub near: f64,
    /// `b + u`.
    pub far: f64,
    /// Whether the quadratic has real roots (if not, `u` is the "no root" constant).
    pub real: bool,
    /// Whether the near root was taken (it exceeds the set's threshold), else the far.
    pub near_taken: bool,
    /// Whether the taken root passes the set's epsilon test.
    pub accepted: bool,
}

/// A ray's nearest hit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Nearest {
    /// The object's number (0-based).
    pub object: usize,
    /// The distance along the ray.
    pub t: f64,
}

/// Where a ray hit and how the surface faced it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Hit {
    /// The hit point.
    pub point: V3,
    /// The unit normal facing the ray.
    pub normal: V3,
    /// Whether the surface's normal was turned round to face the ray.
    pub flipped: bool,
    /// (minray) `cos = -D.N`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cos: Option<f64>,
    /// (minray) The ratio of refractive indices for the refracted ray.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eta: Option<f64>,
    /// (lecture) The material's number (0-based, in file order).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<usize>,
}

/// What one light gave a hit point.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LightShare {
    /// The light's number (0-based): minray's light sphere, or the lecture scene's light.
    pub light: usize,
    /// (minray) `e = kl * N.L`; a shadow ray is made only if `e > 0`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e: Option<f64>,
    /// Its samples (one for a point light or a minray light sphere).
    pub samples: Vec<LightSample>,
    /// What it added to the colour (minray: to the light at the point).
    pub received: V3,
}

/// One sample of a light: its shadow ray and, when lit, its terms.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LightSample {
    /// The unit direction toward the light sample.
    pub dir: V3,
    /// (lecture) The distance to it (infinite for a directional light).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dist: Option<f64>,
    /// Whether the surface faces it (no shadow ray otherwise).
    pub facing: bool,
    /// The shadow ray.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shadow: Option<Ray>,
    /// The object in the way, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blocker: Option<usize>,
    /// Whether the sample lights the point.
    pub lit: bool,
    /// (lecture) The Phong terms of a lit sample.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phong: Option<Phong>,
}

/// The lecture renderer's Phong terms of one lit light sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Phong {
    /// `N.L`.
    pub n_dot_l: f64,
    /// `R.E`.
    pub r_dot_e: f64,
    /// `k_D (N.L) colour`.
    pub diffuse: V3,
    /// `k_S max(0, R.E)^n`.
    pub highlight: f64,
}

/// A term of a hit's colour: `weight * value`, and the ray that made `value`, if one did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Term {
    /// `glow`, `diffuse`, `reflected` or `refracted`.
    pub name: &'static str,
    /// `kl`, `kd`, `ks`, `kt`; the lecture's `reflection`, `transmission`.
    pub weight: f64,
    /// The colour weighed.
    pub value: V3,
    /// The secondary ray that saw `value`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ray: Option<Box<Ray>>,
}
