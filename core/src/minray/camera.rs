//! minray's camera: the eye at the origin looking along +y, with z up.

use crate::error::SceneError;
use crate::num::tan_correctly_rounded;
use crate::pipeline::check_size;
use crate::{Real, Vec3};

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
/// use cardray::{minray, Vec3};
/// let camera = minray::Camera::<f64>::new(32, 32, 90.0)?;
/// // The centre pixel of an even-sized picture looks straight ahead.
/// assert_eq!(camera.ray_direction(16, 16), Vec3::new(0.0, 1.0, 0.0));
/// # Ok::<(), cardray::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera<R> {
    half_width: i32,
    half_height: i32,
    focal: R,
}

impl<R: Real> Camera<R> {
    /// The camera for a `width x height` picture with horizontal angle of view `aov_degrees`
    /// (strictly between 0 and 180).
    ///
    /// The focal length is computed once in `f64` with a correctly rounded `tan` and then
    /// converted to `R`, so every number format sees the same camera up to its own rounding.
    pub fn new(width: u32, height: u32, aov_degrees: f64) -> Result<Self, SceneError> {
        check_size(width, height)?;
        if !(aov_degrees > 0.0 && aov_degrees < 180.0) {
            return Err(SceneError::AngleOfView(aov_degrees));
        }
        let tan = tan_correctly_rounded(aov_degrees / 114.591_559_026_1)
            .ok_or(SceneError::AngleOfView(aov_degrees))?;
        // Both sides fit in i32 (checked above).
        let half_width = (width / 2) as i32;
        let half_height = (height / 2) as i32;
        let focal = R::from_f64(f64::from(half_width) / tan);
        if !focal.is_finite() {
            // A narrow angle on a wide picture, in a bounded format (fixed point).
            return Err(SceneError::Camera(
                "the focal length in pixels does not fit the number format",
            ));
        }
        Ok(Self {
            half_width,
            half_height,
            focal,
        })
    }

    /// The camera for a `width x height` picture whose focal length (the distance from the
    /// eye to the picture plane, in pixels) is known beforehand: [`Camera::new`]'s value
    /// for the same picture, computed elsewhere (`cardray bake` writes it as `FOCAL_LENGTH`).
    /// Firmware that starts from it carries no `f64` arithmetic and no `tan`, several KB of
    /// flash on parts without a double-precision FPU, and renders the same bytes.
    ///
    /// ```
    /// use cardray::minray;
    /// let computed = minray::Camera::<f32>::new(128, 96, 25.0)?;
    /// let given = minray::Camera::with_focal_length(128, 96, computed.focal_length())?;
    /// assert_eq!(given, computed);
    /// # Ok::<(), cardray::SceneError>(())
    /// ```
    pub fn with_focal_length(width: u32, height: u32, focal: R) -> Result<Self, SceneError> {
        check_size(width, height)?;
        if !(focal.is_finite() && focal > R::ZERO) {
            return Err(SceneError::Camera(
                "the focal length must be a positive, finite number of pixels",
            ));
        }
        // Both sides fit in i32 (checked above).
        Ok(Self {
            half_width: (width / 2) as i32,
            half_height: (height / 2) as i32,
            focal,
        })
    }

    /// The distance from the eye to the picture plane, in pixels.
    pub fn focal_length(&self) -> R {
        self.focal
    }

    /// The unit direction of the ray through the point `(x + sx, y + sy)` of the picture,
    /// `sx, sy` in `[0, 1)`. At the pixel centre (`sx = sy = 0.5`) this is exactly
    /// [`Camera::ray_direction`]: the offsets `sx - 0.5` are then exactly zero.
    #[inline]
    pub fn ray_direction_at(&self, x: u32, y: u32, sx: R, sy: R) -> Vec3<R> {
        let half = R::from_f64(0.5);
        Vec3::new(
            R::from_i32((x as i32).wrapping_sub(self.half_width)) + (sx - half),
            self.focal,
            R::from_i32(self.half_height.wrapping_sub(y as i32)) - (sy - half),
        )
        .unit()
    }

    /// Half the width and height (integer halves) and the focal length in pixels: the
    /// projection the lecture renderer's ID buffer inverts.
    pub(crate) fn projection(&self) -> (i32, i32, R) {
        (self.half_width, self.half_height, self.focal)
    }

    /// The unit direction of the ray through pixel `(x, y)`.
    #[inline]
    pub fn ray_direction(&self, x: u32, y: u32) -> Vec3<R> {
        // x, y < MAX_SIDE, so the casts and differences are exact; the differences wrap
        // rather than panic for coordinates outside any picture.
        Vec3::new(
            R::from_i32((x as i32).wrapping_sub(self.half_width)),
            self.focal,
            R::from_i32(self.half_height.wrapping_sub(y as i32)),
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
        let camera = Camera::<f64>::new(512, 512, 25.0).unwrap();
        let expected = 256.0 / libm::tan(25.0 / 114.591_559_026_1);
        assert!((camera.focal_length() - expected).abs() <= 1e-12 * expected);
    }

    #[test]
    fn corners_and_odd_sizes() {
        let camera = Camera::<f64>::new(5, 3, 90.0).unwrap();
        // 5/2 = 2 and 3/2 = 1: the top-left pixel looks at (-2, f, 1), the bottom-right at
        // (2, f, -1). f = 2 / tan(45 degrees) but for the listing's 114.5915590261, which is
        // 360/pi to 10 decimals only.
        let f = camera.focal_length();
        assert!((f - 2.0).abs() < 1e-10, "{f}");
        assert_eq!(camera.ray_direction(0, 0), Vec3::new(-2.0, f, 1.0).unit());
        assert_eq!(camera.ray_direction(4, 2), Vec3::new(2.0, f, -1.0).unit());
        let d = camera.ray_direction(0, 0);
        assert!((d.dot(d) - 1.0).abs() < 1e-15);
        assert_eq!(
            camera.ray_direction_at(3, 1, 0.5, 0.5),
            camera.ray_direction(3, 1)
        );
        let corner = camera.ray_direction_at(0, 0, 0.0, 0.0);
        assert_eq!(corner, Vec3::new(-2.5, f, 1.5).unit());
    }

    #[test]
    fn a_given_focal_length_is_checked_and_kept() {
        let computed = Camera::<f64>::new(512, 512, 25.0).unwrap();
        let f = computed.focal_length();
        assert_eq!(Camera::with_focal_length(512, 512, f), Ok(computed));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Camera::with_focal_length(512, 512, bad),
                Err(SceneError::Camera(_))
            ));
        }
        assert!(matches!(
            Camera::with_focal_length(0, 512, f),
            Err(SceneError::EmptyPicture { .. })
        ));
    }

    #[test]
    fn coordinates_outside_the_picture_do_not_panic() {
        // Differences that overflow i32 wrap (overflow checks are on in test builds).
        let camera = Camera::<f32>::new(8, 8, 25.0).unwrap();
        for (x, y) in [(u32::MAX, u32::MAX), (1 << 31, 0), (0, 1 << 31)] {
            let _ = camera.ray_direction(x, y);
        }
    }

    #[test]
    fn bad_pictures_are_errors() {
        assert_eq!(
            Camera::<f32>::new(0, 4, 25.0),
            Err(SceneError::EmptyPicture {
                width: 0,
                height: 4
            })
        );
        assert!(matches!(
            Camera::<f32>::new(4, 70_000, 25.0),
            Err(SceneError::PictureTooLarge { .. })
        ));
        for aov in [0.0, 180.0, -5.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Camera::<f64>::new(4, 4, aov),
                Err(SceneError::AngleOfView(_))
            ));
        }
    }
}
