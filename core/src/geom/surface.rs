//! What happens at a surface: a new ray's origin moved off it, and the mirror and Snell
//! directions of the ray that arrived.

use crate::{Real, Vec3};

/// `point` moved off the surface to the side `normal` faces, by the number format's own
/// spacing ([`Real::offset_from_surface`]), so the new ray cannot hit the surface it leaves.
#[inline]
pub fn offset_point<R: Real>(point: Vec3<R>, normal: Vec3<R>) -> Vec3<R> {
    Vec3::new(
        point.x.offset_from_surface(normal.x),
        point.y.offset_from_surface(normal.y),
        point.z.offset_from_surface(normal.z),
    )
}

/// `d` mirrored about the surface with normal `n`: `d - 2 (d.n) n`.
#[inline]
pub fn reflect<R: Real>(d: Vec3<R>, n: Vec3<R>) -> Vec3<R> {
    let k = d.dot(n);
    d.add_scaled(-(k + k), n)
}

/// The direction of `d` refracted through a surface with unit normal `n` (facing `d`'s
/// side) and index ratio `eta` (from side over to side), by Snell's law:
/// `eta d + (eta cos_i - sqrt(k)) n` with `k = 1 - eta^2 (1 - cos_i^2)`; `None` where
/// `k < 0`, total internal reflection. For a unit `d` it is a unit vector up to rounding;
/// the caller normalises it ([`Vec3::unit`]) where it needs one exactly.
#[inline]
pub fn refract<R: Real>(d: Vec3<R>, n: Vec3<R>, eta: R) -> Option<Vec3<R>> {
    let cos_i = -d.dot(n);
    let k = R::ONE - eta * eta * (R::ONE - cos_i * cos_i);
    if k < R::ZERO {
        return None;
    }
    Some((d * eta).add_scaled(eta * cos_i - k.sqrt(), n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_and_snell() {
        let r = reflect(Vec3::new(1.0_f64, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(r, Vec3::new(1.0, 1.0, 0.0));
        let up = Vec3::new(0.0_f64, 1.0, 0.0);
        // Straight in: no bending, whatever the ratio.
        let straight = refract(Vec3::new(0.0, -1.0, 0.0), up, 1.0 / 1.5).map(Vec3::unit);
        assert_eq!(straight, Some(-up));
        // 45 degrees from glass into air (eta = 1.5): past the critical angle of 41.8.
        let h = core::f64::consts::FRAC_1_SQRT_2;
        assert_eq!(refract(Vec3::new(h, -h, 0.0), up, 1.5), None);
        // Into glass: sin(t) = sin(45) / 1.5.
        let t = refract(Vec3::new(h, -h, 0.0), up, 1.0 / 1.5)
            .unwrap()
            .unit();
        assert!((t.x - h / 1.5).abs() < 1e-15 && t.y < 0.0);
    }

    #[test]
    fn offsets_leave_the_surface_on_the_normal_side() {
        let p = Vec3::new(1.0_f32, 0.0, -2.0);
        let q = offset_point(p, Vec3::new(0.0, 0.0, 1.0));
        assert!(q.z > p.z && q.x == p.x && q.y == p.y);
    }
}
