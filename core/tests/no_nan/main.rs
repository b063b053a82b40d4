//! No NaN, no infinity: random rays through both renderers never give a pixel colour (the
//! radiance before quantisation) that is NaN or infinite, in every number format (`f64`,
//! `f32`, `Q16.16`, `Q32.32`, whose overflow is a sticky infinity), for every primitive.
//!
//! Each case is a small random scene and a camera aimed at it, rendered as a 3 x 3 (lecture
//! renderer) or 5 x 5 (minray) picture whose centre pixel's ray is exactly the aimed one.
//! The aims: anywhere (eye near or far, inside or outside, wide or narrow view), grazing
//! (the ray touches the surface, or passes a tiny distance inside or outside it, seen
//! through a very narrow view so every pixel grazes), parallel (along a plane, a face, an
//! edge or a cylinder's side, in it or just off it), and through a vertex or edge. Objects
//! are placed by transforms with degenerate scales (1e-6 to 1e6 per axis, mixed). A scene
//! the format cannot hold is refused by the core before rendering (counted, not traced).
//!
//! The default run traces about 10^4 camera rays per primitive and format (seconds); the
//! `#[ignore]`d `*_million` tests trace 10^6:
//! `cargo test --release -p cardray-core --test no_nan -- --ignored --nocapture`.

mod minray;
mod support;
mod whitted;
