//! The shadow cache: the object that last blocked a light is tested first next time.
//!
//! A shadow ray asks one question: does any object lie on it? The answer does not depend on
//! the order the objects are tested in, so testing the last blocker of the same light first
//! (neighbouring samples and pixels tend to be shadowed by the same object) changes the
//! cost of a shadowed ray, never its answer: the cache cannot change a byte, whatever it
//! holds. Each pixel's rays carry their own ([`Pixel`]), so nothing is shared between threads.

use super::sampling::PixelRng;

/// How many lights keep a blocker; further lights share the slots (index modulo this).
const SLOTS: usize = 4;

/// The last blocker of each light (by index into the world's objects).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShadowCache {
    last: [u32; SLOTS],
}

impl ShadowCache {
    /// A cache that knows no blocker.
    pub(crate) const fn new() -> Self {
        Self {
            last: [u32::MAX; SLOTS],
        }
    }

    /// The object that last blocked light `light`, if any.
    #[inline]
    pub(crate) fn get(&self, light: usize) -> Option<usize> {
        let last = *self.last.get(light % SLOTS)?;
        (last != u32::MAX).then_some(last as usize)
    }

    /// Object `object` blocked light `light`.
    #[inline]
    pub(crate) fn set(&mut self, light: usize, object: usize) {
        if let Some(slot) = self.last.get_mut(light % SLOTS) {
            *slot = u32::try_from(object).unwrap_or(u32::MAX);
        }
    }
}

/// What one pixel's rays carry: its random stream and its shadow cache.
#[derive(Clone, Debug)]
pub(crate) struct Pixel {
    /// The pixel's random numbers ([`PixelRng`]).
    pub(crate) rng: PixelRng,
    /// Last blockers, per light.
    pub(crate) shadows: ShadowCache,
}

impl Pixel {
    /// The state of pixel `(x, y)` of a picture with random `seed`.
    pub(crate) fn new(seed: u64, x: u32, y: u32) -> Self {
        Self {
            rng: PixelRng::new(seed, x, y),
            shadows: ShadowCache::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remembers_per_light_and_forgets_nothing_else() {
        let mut cache = ShadowCache::new();
        assert_eq!(cache.get(0), None);
        cache.set(1, 7);
        assert_eq!(cache.get(1), Some(7));
        assert_eq!(cache.get(0), None);
        cache.set(1 + SLOTS, 3);
        assert_eq!(cache.get(1), Some(3));
    }
}
