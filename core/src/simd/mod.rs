//! Which SIMD lanes the packets of rays run in ([`Simd`]), chosen at run time.
//!
//! The packets (feature `simd`: [`crate::minray`]'s rows, [`crate::whitted`]'s shadow rays)
//! give the same bytes in every lane set; only speed differs. `Portable` is [`wide`]'s vectors
//! as the build compiles them (SSE2 on any x86-64, NEON on AArch64, simd128 on WebAssembly);
//! `Avx2` is 256-bit AVX registers on an x86-64 found at run time to have AVX2 (`avx.rs`),
//! so the one portable binary runs 4 `f64` or 8 `f32` rays an instruction where it can. The
//! process picks the best its CPU has; [`Simd::choose`] (the command's `CARDRAY_SIMD`)
//! forces another, to measure or to test each path against the scalar one.

#[cfg(all(feature = "simd", target_arch = "x86_64"))]
pub(crate) mod avx;

use core::fmt;

/// Whether the target has SIMD registers for [`wide`]'s vectors (SSE2, NEON, WASM simd128),
/// the one place that is decided at compile time. Elsewhere `wide` would fall back to plain
/// arrays, slower than one ray at a time, and [`Simd::Portable`] is not offered.
#[cfg(feature = "simd")]
pub(crate) const SIMD_LANES: bool = cfg!(any(
    target_feature = "sse2",
    target_feature = "neon",
    target_feature = "simd128"
));

/// The lanes packets of rays run in: a closed set, every one giving the same bytes.
///
/// ```
/// use cardray::Simd;
///
/// assert!(Simd::Scalar.supported()); // every build, every CPU
/// assert!(Simd::best().supported());
/// // What the command does with `CARDRAY_SIMD=scalar`: every render after this one ray
/// // at a time, with the same pictures.
/// Simd::from_name("scalar").unwrap().choose()?;
/// assert_eq!(Simd::chosen(), Simd::Scalar);
/// # Ok::<(), cardray::UnsupportedSimd>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Simd {
    /// One ray at a time (firmware, and any build without the feature `simd`).
    Scalar,
    /// [`wide`]'s `f64x4` and `f32x8` as compiled: two SSE2 registers each on x86-64 without
    /// `-C target-cpu`, NEON on AArch64, simd128 on WebAssembly.
    Portable,
    /// One 256-bit AVX register per `f64x4` or `f32x8`, in code compiled for AVX2 (never
    /// FMA: each lane rounds as the scalar code does); x86-64 CPUs with AVX2, found at run
    /// time.
    Avx2,
}

impl Simd {
    /// Every lane set, fastest last.
    pub const ALL: [Self; 3] = [Self::Scalar, Self::Portable, Self::Avx2];

    /// Its name, as `CARDRAY_SIMD` spells it: `scalar`, `portable`, `avx2`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Scalar => "scalar",
            Self::Portable => "portable",
            Self::Avx2 => "avx2",
        }
    }

    /// The lane set named `name` ([`Self::name`]), if there is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Whether this build on this CPU can run it.
    pub fn supported(self) -> bool {
        match self {
            Self::Scalar => true,
            #[cfg(feature = "simd")]
            Self::Portable => SIMD_LANES,
            #[cfg(all(feature = "simd", target_arch = "x86_64"))]
            Self::Avx2 => avx::Avx2::detect().is_some(),
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }

    /// The fastest lane set this build on this CPU can run.
    pub fn best() -> Self {
        Self::ALL
            .into_iter()
            .rev()
            .find(|s| s.supported())
            .unwrap_or(Self::Scalar)
    }

    /// The lane set the packets run in: [`Self::best`] unless [`Self::choose`] said otherwise.
    pub fn chosen() -> Self {
        #[cfg(feature = "simd")]
        {
            match choice::get() {
                Some(simd) => simd,
                None => {
                    let best = Self::best();
                    choice::set(best);
                    best
                }
            }
        }
        #[cfg(not(feature = "simd"))]
        Self::Scalar
    }

    /// Makes `self` the lane set of every render that follows in this process; refused
    /// (nothing changes) when this build or CPU cannot run it.
    pub fn choose(self) -> Result<(), UnsupportedSimd> {
        if !self.supported() {
            return Err(UnsupportedSimd(self));
        }
        #[cfg(feature = "simd")]
        choice::set(self);
        Ok(())
    }
}

/// A lane set as it runs here: [`Simd`] with an unsupported choice taken down to the next one
/// (AVX2 to `Portable`, `Portable` to `Scalar`), and AVX2 with its proof. Every dispatch
/// matches on this, so the rule is written once.
#[cfg(feature = "simd")]
#[derive(Clone, Copy, Debug)]
pub(crate) enum Runnable {
    Scalar,
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2(avx::Avx2),
}

#[cfg(feature = "simd")]
impl Simd {
    /// What `self` runs as on this build and CPU.
    #[inline]
    pub(crate) fn runnable(self) -> Runnable {
        #[cfg(target_arch = "x86_64")]
        if self == Self::Avx2
            && let Some(avx) = avx::Avx2::detect()
        {
            return Runnable::Avx2(avx);
        }
        if self == Self::Scalar || !SIMD_LANES {
            Runnable::Scalar
        } else {
            Runnable::Portable
        }
    }
}

impl fmt::Display for Simd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// [`Simd::choose`] refused a lane set this build or CPU cannot run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnsupportedSimd(pub Simd);

impl fmt::Display for UnsupportedSimd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "this build or CPU cannot run the SIMD lanes `{}`",
            self.0
        )
    }
}

impl core::error::Error for UnsupportedSimd {}

/// The process's choice, one byte: 0 none yet, else 1 + the index in [`Simd::ALL`].
#[cfg(feature = "simd")]
mod choice {
    use core::sync::atomic::{AtomicU8, Ordering::Relaxed};

    use super::Simd;

    static CHOICE: AtomicU8 = AtomicU8::new(0);

    pub(super) fn get() -> Option<Simd> {
        let i = usize::from(CHOICE.load(Relaxed));
        Simd::ALL.get(i.checked_sub(1)?).copied()
    }

    pub(super) fn set(simd: Simd) {
        let i = Simd::ALL.iter().position(|&s| s == simd).unwrap_or(0);
        CHOICE.store(u8::try_from(i + 1).unwrap_or(0), Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_scalar_is_always_there() {
        for simd in Simd::ALL {
            assert_eq!(Simd::from_name(simd.name()), Some(simd));
        }
        assert_eq!(Simd::from_name("sse2"), None);
        assert!(Simd::Scalar.supported());
        assert!(Simd::best().supported());
    }
}
