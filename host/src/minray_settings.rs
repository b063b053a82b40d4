//! [`MinraySettings`]: what a minray render is asked for beside the scene (size, depth,
//! constant set, hit strategy), in no number format yet. `cardray render`, `explain`, the
//! chart and the playground's module all turn it into the core's settings here, so one
//! rule picks the hit strategy of a format. Re-exported as `render::MinraySettings`.

use cardray::minray;

/// [`minray::Settings`] with the hit strategy left to the number format when `None`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MinraySettings {
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Recursion depth.
    pub depth: u32,
    /// minray's constant set.
    pub variant: minray::Variant,
    /// Hit-test arithmetic; `None`: [`minray::HitStrategy::default_for`] the format.
    pub hit_strategy: Option<minray::HitStrategy>,
}

impl MinraySettings {
    /// The core's settings for number type `R`.
    pub fn for_real<R: cardray::Real>(&self) -> minray::Settings {
        minray::Settings {
            width: self.width,
            height: self.height,
            depth: self.depth,
            variant: self.variant,
            hit_strategy: self
                .hit_strategy
                .unwrap_or(minray::HitStrategy::default_for::<R>()),
        }
    }
}
