//! Property tests of transformed objects: for random transforms and rays, every hit lies on
//! the transformed surface, normals are unit and face out, and no NaN reaches a pixel.

use cardray::shapes::{AaBox, Cone, Cylinder, Extent, Shape, Sphere};
use cardray::{Ray, Vec3, geom, whitted};
use proptest::prelude::*;

/// Scale factors from 0.2 to 5, any rotation, translations within 10.
fn transform() -> impl Strategy<Value = geom::Transform<f64>> {
    (
        prop::array::uniform3(0.2_f64..5.0),
        prop::array::uniform3(-1.0_f64..1.0),
        -3.2_f64..3.2,
        prop::array::uniform3(-10.0_f64..10.0),
    )
        .prop_filter_map("axis must be non-zero", |(s, axis, angle, t)| {
            let axis = glam::DVec3::from(axis);
            (axis.length() > 1e-3).then(|| {
                let a = glam::DAffine3::from_scale_rotation_translation(
                    glam::DVec3::from(s),
                    glam::DQuat::from_axis_angle(axis.normalize(), angle),
                    glam::DVec3::from(t),
                );
                geom::Transform::try_from_glam(a).expect("scales >= 0.2 are invertible")
            })
        })
}

fn shapes() -> [Shape<'static, f64>; 4] {
    [
        Shape::Sphere(Sphere::new(Vec3::new(0.1, -0.2, 0.3), 1.0)),
        Shape::Cylinder(Cylinder::new(
            0.7,
            Extent::Capped {
                z_min: -1.0,
                z_max: 1.5,
            },
        )),
        Shape::Cone(Cone::new(Extent::Capped {
            z_min: 0.2,
            z_max: 1.0,
        })),
        Shape::AaBox(AaBox::new(
            Vec3::new(-1.0, -0.5, -0.3),
            Vec3::new(0.5, 1.0, 0.8),
        )),
    ]
}

/// How far a local point is from the shape's surface (0 on it), for the shapes above.
fn surface_distance(shape: &Shape<'_, f64>, p: Vec3<f64>) -> f64 {
    match shape {
        Shape::Sphere(s) => ((p - s.centre).length() - s.radius).abs(),
        Shape::Cylinder(c) => {
            let side = ((p.x * p.x + p.y * p.y).sqrt() - c.radius).abs();
            let cap = (p.z + 1.0).abs().min((p.z - 1.5).abs());
            side.min(cap)
        }
        Shape::Cone(_) => {
            let side = ((p.x * p.x + p.y * p.y).sqrt() - p.z.abs()).abs() / 2.0_f64.sqrt();
            let cap = (p.z - 0.2).abs().min((p.z - 1.0).abs());
            side.min(cap)
        }
        Shape::AaBox(b) => {
            let d = |v: f64, lo: f64, hi: f64| (v - lo).abs().min((v - hi).abs());
            d(p.x, b.min.x, b.max.x)
                .min(d(p.y, b.min.y, b.max.y))
                .min(d(p.z, b.min.z, b.max.z))
        }
        _ => unreachable!(),
    }
}

/// Whether a local point is inside the solid.
fn inside(shape: &Shape<'_, f64>, p: Vec3<f64>) -> bool {
    let r_xy = (p.x * p.x + p.y * p.y).sqrt();
    match shape {
        Shape::Sphere(s) => (p - s.centre).length() < s.radius,
        Shape::Cylinder(c) => r_xy < c.radius && p.z > -1.0 && p.z < 1.5,
        Shape::Cone(_) => r_xy < p.z && p.z > 0.2 && p.z < 1.0,
        Shape::AaBox(b) => {
            (b.min.x..b.max.x).contains(&p.x)
                && (b.min.y..b.max.y).contains(&p.y)
                && (b.min.z..b.max.z).contains(&p.z)
        }
        _ => unreachable!(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn hits_lie_on_the_transformed_surface(
        t in transform(),
        which in 0usize..4,
        origin in prop::array::uniform3(-30.0_f64..30.0),
        aim in prop::array::uniform3(-1.0_f64..1.0),
    ) {
        let shape = shapes()[which];
        let object = whitted::Object::transformed(shape, t, 0);
        // Aim near the object's origin so that many rays hit.
        let target = t.to_world().apply_point(Vec3::new(aim[0], aim[1], aim[2]));
        let origin = Vec3::new(origin[0], origin[1], origin[2]);
        let Some(dir) = (target - origin).try_unit() else { return Ok(()) };
        let ray = Ray::new(origin, dir);
        let hit = object.intersect(&ray, 0.0, f64::INFINITY);
        // A ray through a point inside the solid must hit it (so the property is not vacuous).
        let aim_local = Vec3::new(aim[0], aim[1], aim[2]);
        prop_assert!(hit.is_some() || !inside(&shape, aim_local),
            "{}: missed although aimed at an inside point", shape.kind());
        if let Some(hit) = hit {
            let world = ray.at(hit.t);
            let local = t.to_local().apply_point(world);
            // Tolerance: 1e-9 of the scene scale (~30) in local units, far above f64
            // rounding through two matrix products and below any real error.
            prop_assert!(surface_distance(&shape, local) < 1e-9 * 30.0 * 25.0,
                "{:?}: distance {}", shape.kind(), surface_distance(&shape, local));
            prop_assert!((hit.normal.length() - 1.0).abs() < 1e-12);
            prop_assert!(hit.t > 0.0 && hit.t.is_finite());
            // A ray from outside meets the outward normal head-on.
            if !inside(&shape, t.to_local().apply_point(origin)) {
                prop_assert!(hit.geometric_normal.dot(dir) <= 1e-12,
                    "{}: normal {:?} dir {:?}", shape.kind(), hit.geometric_normal, dir);
            }
        }
    }

    #[test]
    fn no_nan_reaches_a_pixel(
        t in transform(),
        which in 0usize..4,
        eye in prop::array::uniform3(-20.0_f64..20.0),
    ) {
        let materials = [
            whitted::Material { specular: 0.5, shininess: 20, reflection: 0.3, ..whitted::Material::matte(Vec3::new(0.7, 0.5, 0.3)) },
            whitted::Material::glass(1.5),
        ];
        let objects = [
            whitted::Object::transformed(shapes()[which], t, which % 2),
            whitted::Object::new(shapes()[(which + 1) % 4], 1),
        ];
        let lights = [whitted::Light::Point { position: Vec3::new(5.0, 5.0, 9.0), colour: Vec3::new(1.0, 1.0, 1.0) }];
        let eye = Vec3::new(eye[0], eye[1], eye[2]);
        let target = t.to_world().apply_point(Vec3::ZERO);
        prop_assume!((target - eye).length() > 1.0);
        let up = Vec3::new(0.3, 0.1, 1.0);
        prop_assume!((target - eye).unit().cross(up).length() > 1e-3);
        let world = whitted::World::new(&objects, &materials, &lights,
            whitted::Camera::LookAt(whitted::LookAt::pinhole(eye, target, up, 50.0)),
            Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.2, 0.3, 0.4));
        let r = whitted::Renderer::new(&world, &whitted::Settings::new(6, 6)).unwrap();
        for y in 0..6 {
            for x in 0..6 {
                let (c, _) = r.radiance(x, y);
                prop_assert!(c.is_finite(), "pixel ({x}, {y}) = {c:?}");
            }
        }
    }
}
