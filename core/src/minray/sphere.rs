//! minray's only primitive: a sphere with its five material coefficients.

use super::hit_strategy::HitStrategy;
use super::variant::RootRules;
use crate::{Real, Vec3};

/// The names of a minray sphere's twelve numbers, in the listing's order; a
/// [`crate::SceneError`] names a field by its index here.
pub const SPHERE_FIELDS: [&str; 12] = [
    "x", "y", "z", "red", "green", "blue", "radius", "kd", "ks", "kt", "kl", "ir",
];

/// The classic model's material: minray's five numbers.
///
/// A sphere with `emission != 0` is a light (minray has no other kind).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Material<R> {
    /// `kd`: weight of the diffusely lit surface colour.
    #[doc(alias = "kd")]
    pub diffuse: R,
    /// `ks`: weight of the mirror reflection.
    #[doc(alias = "ks")]
    pub specular: R,
    /// `kt`: weight of the refracted (transmitted) ray.
    #[doc(alias = "kt")]
    pub transmission: R,
    /// `kl`: light emitted; also the sphere's strength as a light source.
    #[doc(alias = "kl")]
    pub emission: R,
    /// `ir`: index of refraction.
    #[doc(alias = "ir")]
    pub refractive_index: R,
}

impl<R> Material<R> {
    /// A material from minray's `kd ks kt kl ir`, in that order.
    pub const fn new(diffuse: R, specular: R, transmission: R, emission: R, ior: R) -> Self {
        Self {
            diffuse,
            specular,
            transmission,
            emission,
            refractive_index: ior,
        }
    }
}

/// A sphere of minray's scene.
///
/// ```
/// use cardray::{minray, Vec3};
/// // The listing's glass sphere, as a `static`.
/// static GLASS: minray::Sphere<f64> = minray::Sphere::new(
///     Vec3::new(0.0, 6.0, 0.5),
///     Vec3::new(1.0, 1.0, 1.0),
///     0.9,
///     minray::Material::new(0.05, 0.2, 0.85, 0.0, 1.7),
/// );
/// // The same from minray's row of twelve numbers.
/// static SAME: minray::Sphere<f64> =
///     minray::Sphere::from_minray([0., 6., 0.5, 1., 1., 1., 0.9, 0.05, 0.2, 0.85, 0., 1.7]);
/// assert_eq!(GLASS, SAME);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sphere<R> {
    /// Centre.
    pub centre: Vec3<R>,
    /// Surface colour, also the light's colour when it emits.
    pub colour: Vec3<R>,
    /// Radius (non-negative).
    pub radius: R,
    /// The classic model's coefficients.
    pub material: Material<R>,
}

impl<R: Copy> Sphere<R> {
    /// A sphere from its parts.
    pub const fn new(centre: Vec3<R>, colour: Vec3<R>, radius: R, material: Material<R>) -> Self {
        Self {
            centre,
            colour,
            radius,
            material,
        }
    }

    /// A sphere from minray's twelve numbers in the listing's order:
    /// `x y z  r g b  radius  kd ks kt kl ir`.
    pub const fn from_minray(n: [R; 12]) -> Self {
        Self::new(
            Vec3::new(n[0], n[1], n[2]),
            Vec3::new(n[3], n[4], n[5]),
            n[6],
            Material::new(n[7], n[8], n[9], n[10], n[11]),
        )
    }
}

impl<R: Copy> Sphere<R> {
    /// The sphere's twelve numbers in minray's order (the inverse of
    /// [`Sphere::from_minray`]; [`SPHERE_FIELDS`] names them).
    pub const fn to_minray(&self) -> [R; 12] {
        let m = &self.material;
        [
            self.centre.x,
            self.centre.y,
            self.centre.z,
            self.colour.x,
            self.colour.y,
            self.colour.z,
            self.radius,
            m.diffuse,
            m.specular,
            m.transmission,
            m.emission,
            m.refractive_index,
        ]
    }
}

impl<R: Real> Sphere<R> {
    /// Converts a sphere from `f64` with [`Real::from_f64`].
    pub fn from_f64(s: &Sphere<f64>) -> Self {
        let m = &s.material;
        Self::new(
            Vec3::from_f64(s.centre),
            Vec3::from_f64(s.colour),
            R::from_f64(s.radius),
            Material::new(
                R::from_f64(m.diffuse),
                R::from_f64(m.specular),
                R::from_f64(m.transmission),
                R::from_f64(m.emission),
                R::from_f64(m.refractive_index),
            ),
        )
    }

    /// The root minray's `intersect` compares with `tmin`, for the ray `origin + t * dir`
    /// (`dir` unit length).
    ///
    /// With `U = centre - origin` and `b = D.U`, the roots are `b ± sqrt(b*b - U.U + r*r)`.
    /// When there is no real root, `sqrt(...)` is replaced by `rules.no_root`. The near root
    /// is taken if it exceeds `rules.near_root_above`, else the far one. The caller accepts
    /// the result with [`RootRules::accepts`] and `u < tmin`; nothing here rejects it, which
    /// is what lets the listing's sky quirk through (see [`super::Variant`]).
    #[inline]
    pub fn minray_root(
        &self,
        origin: Vec3<R>,
        dir: Vec3<R>,
        rules: &RootRules<R>,
        strategy: HitStrategy,
    ) -> R {
        let to_centre = self.centre - origin;
        let b = dir.dot(to_centre);
        let r2 = self.radius * self.radius;
        let (near, far) = match strategy {
            HitStrategy::Original => {
                let disc = b * b - to_centre.dot(to_centre) + r2;
                let u = if disc > R::ZERO {
                    disc.sqrt()
                } else {
                    rules.no_root
                };
                (b - u, b + u)
            }
            HitStrategy::Robust => {
                // The distance from the centre to the ray's line, squared, without b*b - U.U.
                let off_line = to_centre - dir * b;
                let disc = r2 - off_line.dot(off_line);
                if disc > R::ZERO {
                    // Roots of t^2 - 2bt + c = 0: q = b + sign(b) sqrt(disc) and c / q.
                    let root = disc.sqrt();
                    let c = to_centre.dot(to_centre) - r2;
                    if b >= R::ZERO {
                        let q = b + root;
                        (c / q, q)
                    } else {
                        let q = b - root;
                        (q, c / q)
                    }
                } else {
                    (b - rules.no_root, b + rules.no_root)
                }
            }
        };
        if near > rules.near_root_above {
            near
        } else {
            far
        }
    }

    /// Both roots [`Self::minray_root`] chooses between, and whether they are real: what
    /// `explain` shows of the constant set's decision. The same operations as
    /// `minray_root`, which keeps its own copy: written as this function and
    /// [`Roots::chosen`], it compiles to other instructions on a microcontroller, and
    /// firmware's instruction counts are measured figures (`docs/footprint.md`). A test
    /// checks that the two agree bit for bit.
    #[inline]
    pub fn minray_roots(
        &self,
        origin: Vec3<R>,
        dir: Vec3<R>,
        rules: &RootRules<R>,
        strategy: HitStrategy,
    ) -> Roots<R> {
        let to_centre = self.centre - origin;
        let b = dir.dot(to_centre);
        let r2 = self.radius * self.radius;
        match strategy {
            HitStrategy::Original => {
                let disc = b * b - to_centre.dot(to_centre) + r2;
                let real = disc > R::ZERO;
                let u = if real { disc.sqrt() } else { rules.no_root };
                Roots {
                    near: b - u,
                    far: b + u,
                    real,
                }
            }
            HitStrategy::Robust => {
                // The distance from the centre to the ray's line, squared, without b*b - U.U.
                let off_line = to_centre - dir * b;
                let disc = r2 - off_line.dot(off_line);
                if disc > R::ZERO {
                    // Roots of t^2 - 2bt + c = 0: q = b + sign(b) sqrt(disc) and c / q.
                    let root = disc.sqrt();
                    let c = to_centre.dot(to_centre) - r2;
                    let (near, far) = if b >= R::ZERO {
                        let q = b + root;
                        (c / q, q)
                    } else {
                        let q = b - root;
                        (q, c / q)
                    };
                    Roots {
                        near,
                        far,
                        real: true,
                    }
                } else {
                    Roots {
                        near: b - rules.no_root,
                        far: b + rules.no_root,
                        real: false,
                    }
                }
            }
        }
    }
}

/// The two roots of a ray against a sphere as minray computes them ([`Sphere::minray_roots`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roots<R> {
    /// `b - u`: the near root.
    pub near: R,
    /// `b + u`: the far root.
    pub far: R,
    /// Whether the quadratic has real roots; if not, `u` is the constant set's "no root"
    /// value (the listing's sky comes from this case).
    pub real: bool,
}

impl<R: Real> Roots<R> {
    /// Whether the near root is taken: it exceeds the constant set's `near_root_above`.
    #[inline]
    pub fn near_taken(&self, rules: &RootRules<R>) -> bool {
        self.near > rules.near_root_above
    }

    /// The root minray uses: the near one if it is taken, else the far one.
    #[inline]
    pub fn chosen(&self, rules: &RootRules<R>) -> R {
        if self.near_taken(rules) {
            self.near
        } else {
            self.far
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::variant::Variant;
    use super::*;

    const UNIT_AT_5: Sphere<f64> = Sphere::new(
        Vec3::new(0.0, 5.0, 0.0),
        Vec3::new(1.0, 1.0, 1.0),
        1.0,
        Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
    );

    fn root(s: &Sphere<f64>, o: Vec3<f64>, d: Vec3<f64>, v: Variant, h: HitStrategy) -> f64 {
        s.minray_root(o, d, &v.root_rules(), h)
    }

    /// `minray_roots(..).chosen(..)` is `minray_root`, bit for bit, in every format.
    fn roots_agree<R: Real>() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
        };
        for _ in 0..4000 {
            let sphere = Sphere::<R>::from_f64(&Sphere::new(
                Vec3::new(next(), next(), next()),
                Vec3::new(1.0, 1.0, 1.0),
                next().abs() * 0.3,
                Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
            ));
            let origin = Vec3::<R>::from_f64(Vec3::new(next(), next(), next()));
            let dir = Vec3::<R>::from_f64(Vec3::new(next(), next(), next())).unit();
            for v in [Variant::Card, Variant::Listing] {
                for h in [HitStrategy::Original, HitStrategy::Robust] {
                    let rules = v.root_rules::<R>();
                    let one = sphere.minray_root(origin, dir, &rules, h);
                    let both = sphere.minray_roots(origin, dir, &rules, h).chosen(&rules);
                    assert_eq!(
                        one.to_f64().to_bits(),
                        both.to_f64().to_bits(),
                        "{}",
                        R::NAME
                    );
                }
            }
        }
    }

    #[test]
    fn both_roots_choose_what_minray_root_returns() {
        roots_agree::<f64>();
        roots_agree::<f32>();
        roots_agree::<crate::Q32_32>();
        roots_agree::<crate::Q16_16>();
    }

    #[test]
    fn front_sphere_gives_the_near_root_in_both_strategies() {
        let (o, d) = (Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0));
        for h in [HitStrategy::Original, HitStrategy::Robust] {
            assert_eq!(root(&UNIT_AT_5, o, d, Variant::Card, h), 4.0);
        }
    }

    #[test]
    fn origin_inside_gives_the_far_root() {
        let (o, d) = (Vec3::new(0.0, 5.0, 0.0), Vec3::new(0.0, 0.0, 1.0));
        for h in [HitStrategy::Original, HitStrategy::Robust] {
            assert_eq!(root(&UNIT_AT_5, o, d, Variant::Card, h), 1.0);
        }
    }

    #[test]
    fn off_axis_roots_match_the_analytic_chord() {
        // Ray along y at height z = 0.6: enters at y = 5 - 0.8.
        let (o, d) = (Vec3::new(0.0, 0.0, 0.6), Vec3::new(0.0, 1.0, 0.0));
        for h in [HitStrategy::Original, HitStrategy::Robust] {
            let u = root(&UNIT_AT_5, o, d, Variant::Listing, h);
            assert!((u - 4.2).abs() < 1e-14, "{h:?}: {u}");
        }
    }

    #[test]
    fn a_miss_yields_the_sentinel_arithmetic() {
        // Missing a sphere ahead: b - u with u = no_root is negative, so b + no_root results;
        // the caller rejects it against the initial tmin (card) ...
        let (o, d) = (Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0));
        let card = root(&UNIT_AT_5, o, d, Variant::Card, HitStrategy::Original);
        assert_eq!(card, 1e31);
        assert!(card >= Variant::Card.root_rules::<f64>().initial_tmin);
        // ... and behind the ray, the listing's far "root" b + 10000 is below tmin: the sky.
        let away = Vec3::new(0.0, -1.0, 0.0);
        for h in [HitStrategy::Original, HitStrategy::Robust] {
            let u = root(
                &UNIT_AT_5,
                Vec3::new(0.0, 0.0, 3.0),
                away,
                Variant::Listing,
                h,
            );
            assert_eq!(u, 10000.0 - 5.0);
        }
    }

    #[test]
    fn tangent_ray_counts_as_no_root() {
        let (o, d) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 0.0));
        let u = root(&UNIT_AT_5, o, d, Variant::Card, HitStrategy::Original);
        assert_eq!(u, 5.0 + 1e31);
    }

    #[test]
    fn robust_form_survives_a_small_far_sphere_in_f32() {
        // Haines et al.'s case: a unit sphere 1e4 away. Aim at points across the disc and
        // count hit/miss errors against the exact answer (hit iff the aim lies within r).
        let s = Sphere::<f32>::new(
            Vec3::new(0.0, 1.0e4, 0.0),
            Vec3::new(1.0, 1.0, 1.0),
            1.0,
            Material::new(1.0, 0.0, 0.0, 0.0, 1.0),
        );
        let rules = Variant::Card.root_rules::<f32>();
        let (mut naive_wrong, mut robust_wrong) = (0, 0);
        for i in 0..200 {
            let z = -1.5 + 3.0 * (i as f32 + 0.5) / 200.0;
            let dir = Vec3::new(0.0, 1.0e4, z).unit();
            let truth = z.abs() < 1.0;
            let hit = |h| s.minray_root(Vec3::ZERO, dir, &rules, h) < rules.initial_tmin;
            naive_wrong += usize::from(hit(HitStrategy::Original) != truth);
            robust_wrong += usize::from(hit(HitStrategy::Robust) != truth);
        }
        assert_eq!(robust_wrong, 0);
        assert!(naive_wrong > 50, "naive form wrong on {naive_wrong} of 200");
    }
}
