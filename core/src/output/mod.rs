//! Where finished rows go: the [`ScanlineSink`] trait with its pixel type, and (feature
//! `embedded-graphics`) an adapter that draws rows straight onto a display; and
//! [`Difference`], how far one picture is from another.

mod difference;
#[cfg(feature = "embedded-graphics")]
mod draw_target;
mod sink;

pub use difference::Difference;
#[cfg(feature = "embedded-graphics")]
pub use draw_target::{Dither, DrawTargetSink, FromRgb8};
pub use sink::{FnSink, Rgb8, ScanlineSink};
