//! minray's two constant sets: the 1987 business card's and the lecture listing's.

use crate::Real;

/// Which of minray's two constant sets the classic model uses.
///
/// | | `Card` (1987, `test1.ap`) | `Listing` (lecture notes) |
/// |---|---|---|
/// | initial `tmin` | `1e30` | `10000` |
/// | root when the quadratic has none | `1e31` | `10000` |
/// | near root taken when `b - u >` | `1e-7` | `1e-6` |
/// | root accepted when `u` | `>= 1e-7` | `> 1e-5` |
///
/// **The listing's "sky".** In the listing the "no root" value equals the initial `tmin`.
/// For a sphere the ray misses, `u = 10000`, and the far root is `b + 10000`. When the
/// sphere is *behind* the ray, `b < 0`, so `b + 10000 < 10000 = tmin` and the sphere counts
/// as hit about 10000 units away. The listing's two big lights sit behind the camera, so
/// every pixel that misses the scene "hits" a light and shows its colour instead of the
/// ambient grey: the background of the listing's picture is this quirk. The card's values
/// (`1e31 > 1e30`) cannot produce it. A faithful port reproduces it; [`Variant::Card`]
/// is the one to use for pictures that should have a background.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Variant {
    /// The 1987 business card's constants (Heckbert's `test1.ap` was made with them).
    Card,
    /// The lecture notes' listing, including its sky quirk.
    #[default]
    Listing,
}

impl Variant {
    /// The variant's name as the command line spells it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Card => "card",
            Self::Listing => "listing",
        }
    }

    /// The constants in the renderer's number format.
    pub fn root_rules<R: Real>(self) -> RootRules<R> {
        match self {
            Self::Card => RootRules {
                initial_tmin: R::from_f64(1e30),
                no_root: R::from_f64(1e31),
                near_root_above: R::from_f64(1e-7),
                accept_from: R::from_f64(1e-7),
                accept_equal: true,
            },
            Self::Listing => RootRules {
                initial_tmin: R::from_f64(10000.0),
                no_root: R::from_f64(10000.0),
                near_root_above: R::from_f64(0.000001),
                accept_from: R::from_f64(0.00001),
                accept_equal: false,
            },
        }
    }
}

/// A constant set, converted to a number format: how `intersect` picks and accepts a root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootRules<R> {
    /// `tmin` before any sphere is tested; a hit must be nearer.
    pub initial_tmin: R,
    /// The value `sqrt(disc)` is replaced by when `disc <= 0`.
    pub no_root: R,
    /// The near root `b - u` is used when it exceeds this, else the far root `b + u`.
    pub near_root_above: R,
    /// The least root that counts as a hit.
    pub accept_from: R,
    /// Whether a root equal to `accept_from` counts (`>=`, the card) or not (`>`, the listing).
    pub accept_equal: bool,
}

impl<R: Real> RootRules<R> {
    /// Whether root `u` is far enough along the ray to count.
    #[inline]
    pub fn accepts(&self, u: R) -> bool {
        if self.accept_equal {
            u >= self.accept_from
        } else {
            u > self.accept_from
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Q16_16 as Q, Q32_32};

    fn q(v: f64) -> Q {
        Q::from_f64(v)
    }

    #[test]
    fn sentinels_keep_their_order() {
        // The card: tmin = 1e30 and "no root" = 1e31 both saturate to +inf, and a miss
        // (b + inf) is still not below tmin, for a sphere ahead or behind.
        let card = Variant::Card.root_rules::<Q>();
        assert_eq!(
            (card.initial_tmin, card.no_root),
            (Q::INFINITY, Q::INFINITY)
        );
        for b in [-150.0, -1.0, 0.0, 1.0, 150.0] {
            let far = q(b) + card.no_root;
            let near = q(b) - card.no_root;
            assert!(far >= card.initial_tmin, "b = {b}");
            assert!(near <= card.near_root_above);
        }
        // The listing's 10000 is finite, so its sky quirk (b + 10000 < 10000 behind the
        // ray) is reproduced exactly, and a sphere ahead still misses.
        let listing = Variant::Listing.root_rules::<Q>();
        assert_eq!(listing.no_root.to_f64(), 10000.0);
        assert!(q(-5.0) + listing.no_root < listing.initial_tmin);
        assert!(q(5.0) + listing.no_root >= listing.initial_tmin);
        // The epsilons become whole LSBs.
        assert_eq!(listing.accept_from.to_bits(), 1); // 1e-5 = 0.66 LSB
        assert_eq!(card.accept_from.to_bits(), 0);
        assert_eq!(
            Variant::Card.root_rules::<Q32_32>().accept_from.to_bits(),
            429
        );
    }
}
