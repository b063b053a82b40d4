//! Anti-aliasing: where in a pixel the camera rays go, and the random numbers behind it.
//!
//! Every random number of a pixel comes from a generator seeded by the picture's seed and
//! the pixel's coordinates alone (PCG32, one stream per pixel), so a pixel's value does
//! not depend on the order pixels are rendered in or on how many threads render them.

use rand_core::Rng;
use rand_pcg::Pcg32;

use crate::error::SceneError;
use crate::{Real, Vec3};

/// The most samples per axis a regular or jittered pattern may take (the seed's Cornell box
/// used 317).
pub const MAX_SAMPLES_PER_AXIS: u32 = 1024;
/// The deepest subdivision adaptive sampling may go to.
pub const MAX_ADAPTIVE_DEPTH: u32 = 6;

/// How many camera rays a pixel gets, and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// One ray through the pixel centre (minray's, and the lecture's first algorithm).
    Centre,
    /// `n x n` rays on a regular grid: aliasing moves to higher frequencies.
    Regular {
        /// Rays per axis.
        n: u32,
    },
    /// `n x n` rays, each at a random place in its own cell of the grid: aliasing becomes
    /// noise (the seed's Cornell box used 317 x 317).
    Jittered {
        /// Rays per axis.
        n: u32,
    },
    /// Whitted's adaptive supersampling: sample the pixel's corners, and where they differ
    /// by more than `threshold` (in any channel, 0..1), split the square into four and
    /// repeat, at most `max_depth` times (Genetti and Gordon, 1993).
    Adaptive {
        /// Largest channel difference between corners left undivided (1/255 is one level).
        threshold: f64,
        /// How many times a square may be split.
        max_depth: u32,
    },
}

impl Sampling {
    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), SceneError> {
        match *self {
            Self::Centre => Ok(()),
            Self::Regular { n } | Self::Jittered { n } if n == 0 || n > MAX_SAMPLES_PER_AXIS => {
                Err(SceneError::Sampling("samples per axis must be 1 to 1024"))
            }
            Self::Adaptive {
                threshold,
                max_depth,
            } if !(threshold >= 0.0 && threshold.is_finite()) || max_depth > MAX_ADAPTIVE_DEPTH => {
                Err(SceneError::Sampling(
                    "adaptive sampling needs a threshold of 0 or more and a depth of at most 6",
                ))
            }
            _ => Ok(()),
        }
    }
}

/// The random numbers of one pixel.
#[derive(Clone, Debug)]
pub(crate) struct PixelRng(Pcg32);

impl PixelRng {
    /// The generator of pixel `(x, y)` of a picture with random `seed`.
    pub(crate) fn new(seed: u64, x: u32, y: u32) -> Self {
        // Distinct pixels get distinct PCG streams; the seed picks the starting state.
        let stream = (u64::from(y) << 32) | u64::from(x);
        Self(Pcg32::new(seed ^ 0x853c_49e6_748f_ea9b, stream))
    }

    /// A uniform number in `[0, 1)`.
    #[inline]
    pub(crate) fn next<R: Real>(&mut self) -> R {
        R::from_random_bits(self.0.next_u32())
    }
}

/// The largest difference between two colours in any channel.
pub(crate) fn colour_difference<R: Real>(a: Vec3<R>, b: Vec3<R>) -> R {
    let d = [(a.x - b.x).abs(), (a.y - b.y).abs(), (a.z - b.z).abs()];
    let mut m = d[0];
    for v in d {
        if v > m {
            m = v;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixel_streams_are_reproducible_and_distinct() {
        let a: [f64; 4] = {
            let mut r = PixelRng::new(7, 3, 4);
            [r.next(), r.next(), r.next(), r.next()]
        };
        let mut again = PixelRng::new(7, 3, 4);
        assert_eq!(a[0], again.next::<f64>());
        let mut other = PixelRng::new(7, 4, 3);
        assert_ne!(a[0], other.next::<f64>());
        let mut reseeded = PixelRng::new(8, 3, 4);
        assert_ne!(a[0], reseeded.next::<f64>());
        assert!(a.iter().all(|v| (0.0..1.0).contains(v)));
    }

    #[test]
    fn validation() {
        assert!(Sampling::Jittered { n: 317 }.validate().is_ok());
        assert!(Sampling::Regular { n: 0 }.validate().is_err());
        assert!(
            Sampling::Adaptive {
                threshold: -1.0,
                max_depth: 2
            }
            .validate()
            .is_err()
        );
        assert!(
            Sampling::Adaptive {
                threshold: 0.1,
                max_depth: 7
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn difference_is_the_largest_channel() {
        let d = colour_difference(Vec3::new(0.1, 0.5, 0.2), Vec3::new(0.2, 0.1, 0.2));
        assert!((d - 0.4_f64).abs() < 1e-15);
    }
}
