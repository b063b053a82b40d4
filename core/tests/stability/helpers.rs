//! What the failure modes share: small vector helpers, a deterministic generator, the
//! surface offset, minray's hit test, and a one-object world.

use cardray::{Real, Vec3, minray, whitted};

pub(crate) fn v<R: Real>(x: f64, y: f64, z: f64) -> Vec3<R> {
    Vec3::from_f64(Vec3::new(x, y, z))
}

pub(crate) fn to64<R: Real>(a: Vec3<R>) -> Vec3<f64> {
    Vec3::new(a.x.to_f64(), a.y.to_f64(), a.z.to_f64())
}

pub(crate) fn norm(a: Vec3<f64>) -> f64 {
    a.dot(a).sqrt()
}

/// A unit vector perpendicular to unit `w`, and a second one completing the frame.
pub(crate) fn frame(w: Vec3<f64>) -> (Vec3<f64>, Vec3<f64>) {
    let helper = if w.z.abs() < 0.9 {
        Vec3::new(0.0, 0.0, 1.0)
    } else {
        Vec3::new(1.0, 0.0, 0.0)
    };
    let u = w.cross(helper).unit();
    (u, w.cross(u))
}

/// A deterministic generator (SplitMix64): the same figures on every run.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// The project's surface offset, coordinate by coordinate (what `whitted::offset_point`
/// and the classic tracer's robust strategy do): [`Real::offset_from_surface`].
pub(crate) fn offset<R: Real>(p: Vec3<R>, n: Vec3<R>) -> Vec3<R> {
    Vec3::new(
        p.x.offset_from_surface(n.x),
        p.y.offset_from_surface(n.y),
        p.z.offset_from_surface(n.z),
    )
}

/// A minray sphere with a plain diffuse material.
pub(crate) fn minray_sphere<R: Real>(centre: Vec3<f64>, radius: f64) -> minray::Sphere<R> {
    minray::Sphere::from_f64(&minray::Sphere::new(
        centre,
        Vec3::new(1.0, 1.0, 1.0),
        radius,
        minray::Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
    ))
}

/// Whether minray's `intersect` counts sphere `s` as hit (before comparing with others).
pub(crate) fn minray_hits<R: Real>(
    s: &minray::Sphere<R>,
    o: Vec3<R>,
    d: Vec3<R>,
    variant: minray::Variant,
    h: minray::HitStrategy,
) -> Option<R> {
    let rules = variant.root_rules::<R>();
    let u = s.minray_root(o, d, &rules, h);
    (rules.accepts(u) && u < rules.initial_tmin).then_some(u)
}

pub(crate) fn share(part: usize, whole: usize) -> f64 {
    part as f64 / whole.max(1) as f64
}

/// The half-decade distances 1e2 ..= 1e6.
pub(crate) fn half_decades(from: i32, to: i32) -> impl Iterator<Item = f64> {
    (2 * from..=2 * to).map(|k| 10f64.powf(f64::from(k) / 2.0))
}

/// `10^k`, exactly as the literal `1ek` reads (`powi` underflows to 0 below 1e-308).
pub(crate) fn pow10(k: i32) -> f64 {
    format!("1e{k}").parse().unwrap()
}

/// One grey matte object (material 0) under a white point light at `light`, seen through
/// `camera`, with ambient 0.1 and a blue background: `f` gets the world.
pub(crate) fn grey_object_world<R: Real, T>(
    object: whitted::Object<'_, R>,
    light: Vec3<R>,
    camera: whitted::Camera<R>,
    f: impl FnOnce(&whitted::World<'_, R>) -> T,
) -> T {
    let objects = [object];
    let materials = [whitted::Material::matte(v::<R>(0.8, 0.8, 0.8))];
    let lights = [whitted::Light::Point {
        position: light,
        colour: v(1.0, 1.0, 1.0),
    }];
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        v(0.1, 0.1, 0.1),
        v(0.0, 0.0, 1.0),
    );
    f(&world)
}
