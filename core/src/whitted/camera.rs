//! Cameras of the lecture's renderer: minray's, a general look-at pinhole, and a thin lens.

use crate::error::SceneError;
use crate::minray;
use crate::{Ray, Real, Vec3};

/// A camera as a scene describes it. Angles are in degrees, computed once in `f64`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Camera<R> {
    /// minray's camera: eye at the origin looking along +y, z up, horizontal angle of view.
    /// With centre sampling it reproduces minray's rays exactly.
    Minray {
        /// Horizontal angle of view in degrees.
        aov_degrees: f64,
    },
    /// A pinhole (or, with `aperture > 0`, a thin lens) looking from `eye` at `target`.
    LookAt(LookAt<R>),
}

/// A look-at camera: position, aim, roll (by `up`), vertical field of view, and optional
/// depth of field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookAt<R> {
    /// Where the eye (the lens centre) is.
    pub eye: Vec3<R>,
    /// A point the camera looks at (the picture's centre).
    pub target: Vec3<R>,
    /// Which way is up (need not be perpendicular to the view direction).
    pub up: Vec3<R>,
    /// Vertical field of view in degrees.
    pub vfov_degrees: f64,
    /// Lens radius; 0 is a pinhole (everything sharp).
    pub aperture: R,
    /// Distance from the eye to the plane in perfect focus (ignored for a pinhole).
    pub focus_distance: R,
}

impl<R: Real> LookAt<R> {
    /// A pinhole camera.
    pub const fn pinhole(eye: Vec3<R>, target: Vec3<R>, up: Vec3<R>, vfov_degrees: f64) -> Self {
        Self {
            eye,
            target,
            up,
            vfov_degrees,
            aperture: R::ZERO,
            focus_distance: R::ONE,
        }
    }
}

/// A camera ready to make rays for one picture size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum CameraRays<R> {
    Minray(minray::Camera<R>),
    LookAt {
        eye: Vec3<R>,
        forward: Vec3<R>,
        right: Vec3<R>,
        up: Vec3<R>,
        /// Pixel size on the image plane at distance 1.
        pixel: R,
        half_width: R,
        half_height: R,
        aperture: R,
        focus_distance: R,
    },
}

impl<R: Real> CameraRays<R> {
    pub(crate) fn new(camera: &Camera<R>, width: u32, height: u32) -> Result<Self, SceneError> {
        match camera {
            Camera::Minray { aov_degrees } => Ok(Self::Minray(minray::Camera::new(
                width,
                height,
                *aov_degrees,
            )?)),
            Camera::LookAt(c) => {
                // Validate the picture size the same way as minray's camera does.
                minray::Camera::<R>::new(width, height, 90.0)?;
                if !(c.vfov_degrees > 0.0 && c.vfov_degrees < 180.0) {
                    return Err(SceneError::AngleOfView(c.vfov_degrees));
                }
                let bad = SceneError::Camera(
                    "eye, target and up must be finite, with the target away from the eye and up not along the view",
                );
                let forward = (c.target - c.eye).try_unit().ok_or(bad)?;
                let right = forward.cross(c.up).try_unit().ok_or(bad)?;
                let up = right.cross(forward);
                let aperture_ok = c.aperture >= R::ZERO && c.aperture.is_finite();
                let focus_ok = c.focus_distance > R::ZERO && c.focus_distance.is_finite();
                if !(aperture_ok && focus_ok) {
                    return Err(SceneError::Camera(
                        "aperture must be 0 or more and focus distance positive",
                    ));
                }
                let tan = libm::tan(c.vfov_degrees.to_radians() / 2.0);
                Ok(Self::LookAt {
                    eye: c.eye,
                    forward,
                    right,
                    up,
                    pixel: R::from_f64(2.0 * tan / f64::from(height)),
                    half_width: R::from_f64(f64::from(width) / 2.0),
                    half_height: R::from_f64(f64::from(height) / 2.0),
                    aperture: c.aperture,
                    focus_distance: c.focus_distance,
                })
            }
        }
    }

    /// The ray through `(x + sx, y + sy)` (`sx, sy` in `[0, 1)`, 0.5 the pixel centre) with
    /// lens sample `(lx, ly)` in `[0, 1)^2` (unused by pinholes).
    #[inline]
    pub(crate) fn ray(&self, x: u32, y: u32, sx: R, sy: R, lx: R, ly: R) -> Ray<R> {
        match self {
            Self::Minray(c) => Ray::new(Vec3::ZERO, c.ray_direction_at(x, y, sx, sy)),
            Self::LookAt {
                eye,
                forward,
                right,
                up,
                pixel,
                half_width,
                half_height,
                aperture,
                focus_distance,
            } => {
                let px = (R::from_i32(x as i32) + sx - *half_width) * *pixel;
                let py = (*half_height - R::from_i32(y as i32) - sy) * *pixel;
                let dir = forward.add_scaled(px, *right).add_scaled(py, *up);
                if *aperture == R::ZERO {
                    return Ray::new(*eye, dir.unit());
                }
                // Thin lens: every ray through the lens meets the pinhole ray at the focal
                // plane (distance focus_distance along `forward`).
                let focus = eye.add_scaled(*focus_distance, dir);
                let (dx, dy) = concentric_disc(lx, ly);
                let origin = eye
                    .add_scaled(*aperture * dx, *right)
                    .add_scaled(*aperture * dy, *up);
                Ray::new(origin, (focus - origin).unit())
            }
        }
    }
}

/// Shirley and Chiu's concentric map from the unit square to the unit disc: stratified
/// samples stay stratified, unlike polar coordinates.
pub(crate) fn concentric_disc<R: Real>(u: R, v: R) -> (R, R) {
    let two = R::from_i32(2);
    let (a, b) = (two * u - R::ONE, two * v - R::ONE);
    if a == R::ZERO && b == R::ZERO {
        return (R::ZERO, R::ZERO);
    }
    let quarter_pi = R::from_f64(core::f64::consts::FRAC_PI_4);
    let (r, theta) = if a.abs() > b.abs() {
        (a, quarter_pi * (b / a))
    } else {
        (
            b,
            R::from_f64(core::f64::consts::FRAC_PI_2) - quarter_pi * (a / b),
        )
    };
    let (s, c) = theta.sin_cos();
    (r * c, r * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn look_at(aperture: f64) -> CameraRays<f64> {
        let c = Camera::LookAt(LookAt {
            eye: Vec3::new(0.0, 0.0, 0.0),
            target: Vec3::new(0.0, 0.0, -1.0),
            up: Vec3::new(0.0, 1.0, 0.0),
            vfov_degrees: 90.0,
            aperture,
            focus_distance: 2.0,
        });
        CameraRays::new(&c, 4, 2).unwrap()
    }

    #[test]
    fn pinhole_centre_and_corner() {
        let cam = look_at(0.0);
        // The picture centre (x = 2, y = 1 at offset 0) looks at the target.
        let r = cam.ray(2, 1, 0.0, 0.0, 0.5, 0.5);
        assert!((r.dir - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
        // The top-left corner: vfov 90 so y spans [-1, 1]; aspect 2 so x spans [-2, 2].
        let r = cam.ray(0, 0, 0.0, 0.0, 0.5, 0.5);
        assert!((r.dir - Vec3::new(-2.0, 1.0, -1.0).unit()).length() < 1e-12);
    }

    #[test]
    fn thin_lens_rays_meet_at_the_focal_plane() {
        let cam = look_at(0.5);
        let pin = look_at(0.0).ray(1, 0, 0.5, 0.5, 0.5, 0.5);
        let focus_t = 2.0 / pin.dir.dot(Vec3::new(0.0, 0.0, -1.0));
        let focus = pin.at(focus_t);
        for (lx, ly) in [(0.1, 0.9), (0.7, 0.2), (0.99, 0.5)] {
            let r = cam.ray(1, 0, 0.5, 0.5, lx, ly);
            assert!(r.origin != Vec3::ZERO);
            // The ray passes through the in-focus point.
            let t = (focus - r.origin).dot(r.dir);
            assert!((r.at(t) - focus).length() < 1e-12);
        }
    }

    #[test]
    fn concentric_map_stays_in_the_disc() {
        for i in 0..=10 {
            for j in 0..=10 {
                let (x, y) = concentric_disc(f64::from(i) / 10.0, f64::from(j) / 10.0);
                assert!(x * x + y * y <= 1.0 + 1e-12);
            }
        }
        assert_eq!(concentric_disc(0.5, 0.5), (0.0, 0.0));
    }

    #[test]
    fn degenerate_cameras_are_errors() {
        let mut c = LookAt::pinhole(Vec3::ZERO, Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0), 40.0);
        assert!(CameraRays::new(&Camera::LookAt(c), 4, 4).is_err());
        c.target = Vec3::new(0.0, 1.0, 0.0); // looking along up
        assert!(CameraRays::new(&Camera::LookAt(c), 4, 4).is_err());
        c.target = Vec3::new(0.0, 0.0, 1.0);
        c.vfov_degrees = 180.0;
        assert!(CameraRays::new(&Camera::LookAt(c), 4, 4).is_err());
    }
}
