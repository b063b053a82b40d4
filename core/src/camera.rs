//! minray's camera: the eye at the origin looking along +y, with z up.

use crate::error::SceneError;
use crate::exact_tan::tan_correctly_rounded;
use crate::{Real, Vec3};

/// The largest picture side the renderer accepts (pixel offsets must stay exact in every
/// number format, and `f32` holds integers exactly only below 2^24).
pub const MAX_SIDE: u32 = 65_535;

/// minray's pinhole camera.
///
/// Pixel `(x, y)`, counted from the top left, looks along
/// `(x - W/2, (W/2) / tan(AOV/2), H/2 - y)`, normalised, where `W/2` and `H/2` are integer
/// divisions (they matter for odd sizes). The listing writes `tan(AOV/114.5915590261)`, with
/// `114.59...` being `2 * 180 / π`, and that constant is used here so the bytes agree. For a
/// square picture this is exactly minray's camera; for other shapes the angle of view spans
/// the width.
///
/// ```
/// use cardray::{MinrayCamera, Vec3};
/// let camera = MinrayCamera::<f64>::new(32, 32, 90.0)?;
/// // The centre pixel of an even-sized picture looks straight ahead.
/// assert_eq!(camera.ray_direction(16, 16), Vec3::new(0.0, 1.0, 0.0));
/// # Ok::<(), cardray::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinrayCamera<R> {
    half_width: i32,
    half_height: i32,
    focal: R,
}

impl<R: Real> MinrayCamera<R> {
    /// The camera for a `width x height` picture with horizontal angle of view `aov_degrees`
    /// (strictly between 0 and 180).
    ///
    /// The focal length is computed once in `f64` with a correctly rounded `tan` and then
    /// converted to `R`, so every number format sees the same camera up to its own rounding.
    pub fn new(width: u32, height: u32, aov_degrees: f64) -> Result<Self, SceneError> {
        if width == 0 || height == 0 {
            return Err(SceneError::EmptyPicture { width, height });
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(SceneError::PictureTooLarge {
                width,
                height,
                max: MAX_SIDE,
            });
        }
        if !(aov_degrees > 0.0 && aov_degrees < 180.0) {
            return Err(SceneError::AngleOfView(aov_degrees));
        }
        let tan = tan_correctly_rounded(aov_degrees / 114.591_559_026_1)
            .ok_or(SceneError::AngleOfView(aov_degrees))?;
        // Both sides fit in i32 (checked above).
        let half_width = (width / 2) as i32;
        let half_height = (height / 2) as i32;
        Ok(Self {
            half_width,
            half_height,
            focal: R::from_f64(f64::from(half_width) / tan),
        })
    }

    /// The distance from the eye to the picture plane, in pixels.
    pub fn focal_length(&self) -> R {
        self.focal
    }

    /// The unit direction of the ray through pixel `(x, y)`.
    #[inline]
    pub fn ray_direction(&self, x: u32, y: u32) -> Vec3<R> {
        // x, y < MAX_SIDE, so the casts and differences are exact.
        Vec3::new(
            R::from_i32(x as i32 - self.half_width),
            self.focal,
            R::from_i32(self.half_height - y as i32),
        )
        .unit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listing_camera_matches_the_c_expression() {
        // d/2/tan(25/114.5915590261) for d = 512, with the correctly rounded tan.
        let camera = MinrayCamera::<f64>::new(512, 512, 25.0).unwrap();
        let expected = 256.0 / libm::tan(25.0 / 114.591_559_026_1);
        assert!((camera.focal_length() - expected).abs() <= 1e-12 * expected);
    }

    #[test]
    fn corners_and_odd_sizes() {
        let camera = MinrayCamera::<f64>::new(5, 3, 90.0).unwrap();
        // 5/2 = 2 and 3/2 = 1: the top-left pixel looks at (-2, f, 1), the bottom-right at
        // (2, f, -1). f = 2 / tan(45 degrees) but for the listing's 114.5915590261, which is
        // 360/pi to 10 decimals only.
        let f = camera.focal_length();
        assert!((f - 2.0).abs() < 1e-10, "{f}");
        assert_eq!(camera.ray_direction(0, 0), Vec3::new(-2.0, f, 1.0).unit());
        assert_eq!(camera.ray_direction(4, 2), Vec3::new(2.0, f, -1.0).unit());
        let d = camera.ray_direction(0, 0);
        assert!((d.dot(d) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_pictures_are_errors() {
        assert_eq!(
            MinrayCamera::<f32>::new(0, 4, 25.0),
            Err(SceneError::EmptyPicture {
                width: 0,
                height: 4
            })
        );
        assert!(matches!(
            MinrayCamera::<f32>::new(4, 70_000, 25.0),
            Err(SceneError::PictureTooLarge { .. })
        ));
        for aov in [0.0, 180.0, -5.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                MinrayCamera::<f64>::new(4, 4, aov),
                Err(SceneError::AngleOfView(_))
            ));
        }
    }
}
