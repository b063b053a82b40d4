//! The binary space partition with arbitrary planes.

use cardray::accel::{self, Accel, AccelKind, Bsp, BspNode, PlaneHint, RayBox, Structure};
use cardray::geom::Aabb;
use cardray::shapes::{Shape, Sphere, Triangle};
use cardray::{Ray, Real, Vec3, whitted};

use crate::support::{
    Rng, assert_answers, assert_edge_cases, assert_exact, assert_same_picture, boxes, build,
    plane_rays, random_objects, rays, special_rays, v,
};

#[test]
fn bsp_answers_every_ray_as_linear_search() {
    let rays = assert_exact(AccelKind::Bsp);
    assert!(rays > 2000, "{rays} rays compared");
}

#[test]
fn bsp_keeps_the_picture() {
    assert_same_picture(AccelKind::Bsp);
}

#[test]
fn bsp_edge_cases() {
    assert_edge_cases(AccelKind::Bsp);
}

/// The planes of untransformed triangles and polygons.
fn hints<R: Real>(objects: &[whitted::Object<'_, R>]) -> Vec<PlaneHint<R>> {
    let plane = |p: &[Vec3<R>]| {
        let (a, b, c) = (p[0].to_f64(), p[1].to_f64(), p[2].to_f64());
        let n = (b - a).cross(c - a);
        let len = n.length();
        (len > 0.0).then(|| {
            let n = n * (1.0 / len);
            (v::<R>(n), R::from_f64(n.dot(a)))
        })
    };
    objects
        .iter()
        .map(|o| match (&o.shape, o.transform) {
            (Shape::Triangle(t), None) => plane(&t.vertices),
            (Shape::Polygon(p), None) => plane(p.vertices),
            _ => None,
        })
        .collect()
}

/// Parallel oblique sheets (big triangles every axis plane cuts) with small spheres
/// between them: only the sheets' own planes separate anything.
fn sheets<R: Real>(seed: u64) -> Vec<whitted::Object<'static, R>> {
    let mut rng = Rng(seed);
    let n = Vec3::new(1.0, 1.0, 1.0) * (1.0 / 3f64.sqrt());
    let (e1, e2) = (
        Vec3::new(1.0, -1.0, 0.0) * (1.0 / 2f64.sqrt()),
        Vec3::new(1.0, 1.0, -2.0) * (1.0 / 6f64.sqrt()),
    );
    let mut objects = Vec::new();
    for k in -6..6 {
        let base = n * (k as f64 * 0.9);
        let tri = Triangle::flat([
            v(base + e1 * 20.0),
            v(base - e1 * 10.0 + e2 * 17.0),
            v(base - e1 * 10.0 - e2 * 17.0),
        ]);
        objects.push(whitted::Object::new(Shape::Triangle(tri), 0));
        for _ in 0..3 {
            let c = base + n * 0.45 + e1 * rng.range(-4.0, 4.0) + e2 * rng.range(-4.0, 4.0);
            objects.push(whitted::Object::new(
                Shape::Sphere(Sphere::new(v(c), R::from_f64(0.2))),
                0,
            ));
        }
    }
    objects
}

/// Two clusters of tiny spheres that every axis plane through a box centre fails to
/// separate, and a small triangle between them whose own plane does: the builder must
/// choose that plane.
fn clusters<R: Real>() -> Vec<whitted::Object<'static, R>> {
    let sphere =
        |c: Vec3<f64>| whitted::Object::new(Shape::Sphere(Sphere::new(v(c), R::from_f64(0.01))), 0);
    let mut objects: Vec<_> = (0..10).map(|_| sphere(Vec3::new(1.0, 1.0, 1.0))).collect();
    objects.extend((0..8).map(|_| sphere(Vec3::new(-1.0, -1.0, -1.0))));
    let (e1, e2) = (Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, -2.0));
    objects.push(whitted::Object::new(
        Shape::Triangle(Triangle::flat([
            v(e1 * 0.1),
            v(e2 * 0.05),
            v((e1 + e2) * -0.05),
        ])),
        0,
    ));
    objects
}

fn with_hints<R: Real>(seed: u64, oblique_world: bool) {
    let mut objects = if oblique_world {
        clusters::<R>()
    } else {
        sheets::<R>(seed)
    };
    if !oblique_world {
        objects.extend(random_objects::<R>(seed, 60, 6.0, 1, AccelKind::Bsp));
    }
    let b = boxes(&objects);
    let h = hints(&objects);
    assert!(h.iter().any(|h| h.is_some()));
    let (nodes, indices) = Bsp::<R>::capacity(b.len());
    let nodes = Box::leak(vec![BspNode::new(Vec3::ZERO, R::ZERO, 0, 0); nodes].into_boxed_slice());
    let indices = Box::leak(vec![0u32; indices].into_boxed_slice());
    let bsp = Bsp::build(&b, &h, nodes, indices).unwrap();
    let interior: Vec<&BspNode<R>> = bsp
        .nodes
        .iter()
        .filter(|n| n.count == BspNode::<R>::INTERIOR)
        .collect();
    let oblique = interior
        .iter()
        .filter(|n| {
            [n.normal.x, n.normal.y, n.normal.z]
                .iter()
                .filter(|c| **c != R::ZERO)
                .count()
                > 1
        })
        .count();
    assert!(
        oblique > 0 || !oblique_world,
        "no primitive's plane was chosen"
    );
    let mut unbounded = vec![0u32; b.len()];
    let n = accel::unbounded_into(&b, &mut unbounded).unwrap().len();
    unbounded.truncate(n);
    let built = Accel::new(Structure::Bsp(bsp), Box::leak(unbounded.into_boxed_slice()));
    let planes: Vec<(Vec3<R>, R)> = interior
        .iter()
        .take(80)
        .map(|n| (n.normal, n.offset))
        .collect();
    let mut rs = rays::<R>(seed + 1, &objects, 300, 6.0);
    rs.extend(plane_rays(seed + 2, &planes, 6.0));
    rs.extend(special_rays(seed + 3, &objects, 6.0));
    assert_answers("bsp with planes", &built, &objects, &rs);
}

#[test]
fn bsp_with_primitive_planes() {
    for oblique in [false, true] {
        with_hints::<f64>(31, oblique);
        with_hints::<f32>(32, oblique);
    }
}

fn in_split_planes<R: Real>() {
    let objects = random_objects::<R>(13, 150, 6.0, 1, AccelKind::Bsp);
    let built = build(AccelKind::Bsp, &boxes(&objects));
    let Structure::Bsp(bsp) = built.structure else {
        panic!("not a BSP")
    };
    let planes: Vec<(Vec3<R>, R)> = bsp
        .nodes
        .iter()
        .filter(|n| n.count == BspNode::<R>::INTERIOR)
        .take(80)
        .map(|n| (n.normal, n.offset))
        .collect();
    assert!(planes.len() > 20, "{} planes", planes.len());
    assert_answers("bsp", &built, &objects, &plane_rays(14, &planes, 6.0));
}

#[test]
fn bsp_rays_in_split_planes() {
    in_split_planes::<f64>();
    in_split_planes::<f32>();
}

fn leaf(first: u32, count: u32) -> BspNode<f64> {
    BspNode::new(Vec3::ZERO, 0.0, first, count)
}

fn cut(back: u32) -> BspNode<f64> {
    BspNode::new(
        Vec3::new(0.0, 1.0, 0.0),
        0.25,
        back,
        BspNode::<f64>::INTERIOR,
    )
}

#[test]
fn bsp_validate_refuses_corrupt_input() {
    let bounds = Aabb::new(Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.0, 1.0));
    let check = |nodes: &'static [BspNode<f64>], indices: &'static [u32]| {
        let bsp = Bsp::new(nodes, indices, bounds);
        let ray = RayBox::new(&Ray::new(
            Vec3::new(-2.0, 0.1, 0.2),
            Vec3::new(1.0, 0.1, 0.0),
        ));
        let _ = bsp.traverse(&ray, 1e30, |_| core::ops::ControlFlow::Continue(1e30));
        bsp.validate(3)
    };
    assert_eq!(
        check(
            Box::leak(Box::new([cut(2), leaf(0, 1), leaf(1, 2)])),
            &[0, 1, 2]
        ),
        Ok(())
    );
    let nan = BspNode::new(
        Vec3::new(f64::NAN, 1.0, 0.0),
        0.0,
        2,
        BspNode::<f64>::INTERIOR,
    );
    let zero = BspNode::new(Vec3::ZERO, 1.0, 2, BspNode::<f64>::INTERIOR);
    let bad: Vec<(&'static [BspNode<f64>], &'static [u32])> = vec![
        (Box::leak(Box::new([leaf(0, 1)])), &[5]),
        (Box::leak(Box::new([leaf(1, 4)])), &[0, 1]),
        (Box::leak(Box::new([cut(0), leaf(0, 1)])), &[0]),
        (Box::leak(Box::new([cut(7), leaf(0, 1), leaf(0, 1)])), &[0]),
        (Box::leak(Box::new([nan, leaf(0, 1), leaf(0, 1)])), &[0]),
        (Box::leak(Box::new([zero, leaf(0, 1), leaf(0, 1)])), &[0]),
        (
            Box::leak(Box::new([cut(3), cut(3), leaf(0, 1), leaf(0, 1)])),
            &[0],
        ),
        (
            Box::leak(Box::new([cut(2), leaf(0, 1), leaf(0, 1), leaf(0, 1)])),
            &[0],
        ),
    ];
    for (k, (nodes, indices)) in bad.into_iter().enumerate() {
        assert!(check(nodes, indices).is_err(), "corrupt case {k} accepted");
    }
    let comb = |interiors: u32| -> &'static [BspNode<f64>] {
        let mut v = Vec::new();
        for j in 0..interiors {
            v.push(cut(2 * j + 2));
            v.push(leaf(0, 1));
        }
        v.push(leaf(0, 1));
        Box::leak(v.into_boxed_slice())
    };
    let depth = accel::MAX_STACK as u32;
    assert_eq!(check(comb(depth - 1), &[0]), Ok(()));
    assert!(check(comb(depth), &[0]).is_err());
}

#[test]
fn bsp_buffers_are_checked() {
    let objects = random_objects::<f64>(3, 20, 4.0, 1, AccelKind::None);
    let b = boxes(&objects);
    let bounded = b.iter().filter(|b| b.is_some()).count();
    let (nodes, indices) = Bsp::<f64>::capacity(bounded);
    let mut n = vec![leaf(0, 0); nodes];
    let mut i = vec![0u32; indices - 1];
    assert_eq!(
        Bsp::build(&b, &[], &mut n, &mut i).unwrap_err(),
        accel::BuildError::BufferTooSmall {
            what: "index",
            needed: indices
        }
    );
}
