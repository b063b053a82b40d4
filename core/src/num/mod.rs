//! Number formats: the scalar both renderers are generic over, and its implementations.
//!
//! [`Real`] is everything a format must provide; `f64` and `f32` implement it with IEEE
//! arithmetic, [`Q16_16`] and [`Q32_32`] in integers for parts without an FPU, and
//! [`Fast<T>`] (feature `fast-math`) wraps any of them with approximate square roots.
//! Nothing here knows a renderer. `docs/number-formats.md` compares the formats.

#[cfg(any(
    test,
    all(
        feature = "compact",
        not(feature = "libm-sqrt"),
        not(all(target_arch = "arm", target_abi = "eabihf"))
    )
))]
mod digit_sqrt;
mod exact_tan;
#[cfg(feature = "fast-math")]
mod fast;
mod fixed;
#[cfg(all(target_arch = "arm", target_abi = "eabihf", not(feature = "libm-sqrt")))]
mod hw_sqrt;
mod real;

pub(crate) use exact_tan::tan_correctly_rounded;
#[cfg(feature = "fast-math")]
pub use fast::{Fast, FastMath};
pub use fixed::{Q16_16, Q32_32};
pub use real::{Real, powi};
