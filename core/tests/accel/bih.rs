//! The bounding interval hierarchy, eager and lazy.

use std::sync::atomic::AtomicU32;

use cardray::accel::{
    self, Accel, AccelKind, Bih, BihNode, LazyBih, LazyBihNode, RayBox, Structure,
};
use cardray::geom::Aabb;
use cardray::{Ray, Real, Vec3};

use crate::support::{
    answer, assert_answers, assert_edge_cases, assert_exact, assert_same_picture, boxes, build,
    plane_rays, random_objects, rays,
};

#[test]
fn bih_answers_every_ray_as_linear_search() {
    let rays = assert_exact(AccelKind::Bih);
    assert!(rays > 2000, "{rays} rays compared");
}

#[test]
fn bih_keeps_the_picture() {
    assert_same_picture(AccelKind::Bih);
}

#[test]
fn bih_edge_cases() {
    assert_edge_cases(AccelKind::Bih);
}

fn along_clip_planes<R: Real>() {
    let objects = random_objects::<R>(11, 150, 6.0, 1, AccelKind::Bih);
    let built = build(AccelKind::Bih, &boxes(&objects));
    let Structure::Bih(bih) = built.structure else {
        panic!("not a BIH")
    };
    let unit = |a: usize| {
        let mut n = [R::ZERO; 3];
        n[a] = R::ONE;
        Vec3::new(n[0], n[1], n[2])
    };
    let planes: Vec<(Vec3<R>, R)> = bih
        .nodes
        .iter()
        .filter(|n| !n.is_leaf())
        .take(60)
        .flat_map(|n| n.clip.map(|c| (unit(n.info as usize), c)))
        .collect();
    assert!(planes.len() > 20, "{} clip planes", planes.len());
    assert_answers("bih", &built, &objects, &plane_rays(12, &planes, 6.0));
}

#[test]
fn bih_rays_along_clip_planes() {
    along_clip_planes::<f64>();
    along_clip_planes::<f32>();
}

/// Leaks a lazy hierarchy over `boxes` with pools of `nodes` and `indices` entries.
fn lazy<R: Real>(
    boxes: &[Option<Aabb<R>>],
    nodes: usize,
    indices: usize,
) -> &'static LazyBih<'static, R> {
    let padded = Box::leak(vec![Aabb::point(Vec3::ZERO); boxes.len()].into_boxed_slice());
    let nodes = Box::leak((0..nodes).map(|_| LazyBihNode::new()).collect::<Box<[_]>>());
    let indices = Box::leak(
        (0..indices)
            .map(|_| AtomicU32::new(0))
            .collect::<Box<[_]>>(),
    );
    Box::leak(Box::new(
        LazyBih::new(boxes, padded, nodes, indices).unwrap(),
    ))
}

fn lazy_accel<R: Real>(
    lazy: &'static LazyBih<'static, R>,
    boxes: &[Option<Aabb<R>>],
) -> Accel<'static, R> {
    let mut unbounded = vec![0u32; boxes.len()];
    let n = accel::unbounded_into(boxes, &mut unbounded).unwrap().len();
    unbounded.truncate(n);
    Accel::new(
        Structure::LazyBih(lazy),
        Box::leak(unbounded.into_boxed_slice()),
    )
}

fn lazy_exact<R: Real>(seed: u64, pool: fn(usize) -> (usize, usize)) -> accel::LazyBihStats {
    let objects = random_objects::<R>(seed, 200, 6.0, 2, AccelKind::Bih);
    let b = boxes(&objects);
    let (nodes, indices) = pool(b.len());
    let lazy = lazy(&b, nodes, indices);
    let built = lazy_accel(lazy, &b);
    assert_eq!(lazy.stats().nodes, 1, "nothing is built before a ray");
    let mut rs = rays::<R>(seed ^ 0x55, &objects, 400, 6.0);
    rs.extend(crate::support::special_rays(seed, &objects, 6.0));
    assert_answers("lazy bih", &built, &objects, &rs);
    lazy.validate(objects.len()).unwrap();
    lazy.stats()
}

#[test]
fn lazy_bih_answers_every_ray_as_linear_search() {
    let full = |n| {
        let (nodes, indices, _) = LazyBih::<f64>::capacity(n, n);
        (nodes, indices)
    };
    let s = lazy_exact::<f64>(3, full);
    assert!(s.splits > 10 && s.refused == 0, "{s:?}");
    let s = lazy_exact::<f32>(4, full);
    assert!(s.splits > 10 && s.refused == 0, "{s:?}");
    // The eager build over the same boxes makes at least as many nodes as rays reached.
    let objects = random_objects::<f64>(3, 200, 6.0, 2, AccelKind::Bih);
    let eager = build(AccelKind::Bih, &boxes(&objects));
    let Structure::Bih(e) = eager.structure else {
        panic!()
    };
    let lazy = lazy_exact::<f64>(3, full);
    assert!(lazy.nodes <= e.nodes.len(), "{lazy:?} vs {}", e.nodes.len());
}

#[test]
fn lazy_bih_with_a_full_pool_stays_exact() {
    // Nodes for two splits, indices to spare: the node pool runs out.
    let s = lazy_exact::<f64>(5, |n| (5, 3 * n));
    assert!(s.refused > 0 && s.splits == 2 && s.nodes == 5, "{s:?}");
    // Nodes to spare, indices for the root and one split: the index pool runs out.
    let s = lazy_exact::<f32>(6, |n| (2 * n, 2 * n));
    assert!(s.refused > 0 && s.splits >= 1, "{s:?}");
    // The root alone.
    let s = lazy_exact::<f64>(7, |n| (1, n));
    assert!(s.refused > 0 && s.nodes == 1, "{s:?}");
}

#[test]
fn lazy_bih_from_two_threads() {
    let objects = random_objects::<f64>(8, 200, 6.0, 2, AccelKind::Bih);
    let b = boxes(&objects);
    let rs = rays::<f64>(9, &objects, 400, 6.0);
    let linear: Vec<_> = rs
        .iter()
        .map(|r| answer(&Accel::NONE, &objects, r))
        .collect();
    for (round, pool) in [(0, None), (1, Some((9, 3 * b.len()))), (2, None)] {
        let (nodes, indices) =
            pool.unwrap_or((LazyBih::<f64>::capacity(b.len(), b.len()).0, 40 * b.len()));
        let lazy = lazy(&b, nodes, indices);
        let built = lazy_accel(lazy, &b);
        std::thread::scope(|s| {
            for t in 0..2 {
                let (built, objects, rs, linear) = (&built, &objects, &rs, &linear);
                s.spawn(move || {
                    for k in 0..rs.len() {
                        let k = if t == 0 { k } else { rs.len() - 1 - k };
                        let k = (k + round * 37) % rs.len();
                        assert_eq!(
                            answer(built, objects, &rs[k]),
                            linear[k],
                            "thread {t} ray {k}"
                        );
                    }
                });
            }
        });
        lazy.validate(objects.len()).unwrap();
        assert!(lazy.stats().splits > 0);
    }
}

fn leaf(first: u32, count: u32) -> BihNode<f64> {
    BihNode::new([0.0; 2], first, BihNode::<f64>::leaf_info(count))
}

fn interior(axis: u32, right: u32) -> BihNode<f64> {
    BihNode::new([0.5, 0.5], right, axis)
}

#[test]
fn bih_validate_refuses_corrupt_input() {
    let bounds = Aabb::new(Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.0, 1.0));
    let check = |nodes: &'static [BihNode<f64>], indices: &'static [u32]| {
        let bih = Bih::new(nodes, indices, bounds);
        // A corrupt structure never panics or hangs a traversal either.
        let ray = RayBox::new(&Ray::new(
            Vec3::new(-2.0, 0.1, 0.2),
            Vec3::new(1.0, 0.1, 0.0),
        ));
        let _ = bih.traverse(&ray, 1e30, |_| core::ops::ControlFlow::Continue(1e30));
        bih.validate(3)
    };
    let ok = check(
        Box::leak(Box::new([interior(0, 2), leaf(0, 1), leaf(1, 2)])),
        &[0, 1, 2],
    );
    assert_eq!(ok, Ok(()));
    let bad: Vec<(&'static [BihNode<f64>], &'static [u32])> = vec![
        (Box::leak(Box::new([leaf(0, 1)])), &[5]),
        (Box::leak(Box::new([leaf(0, 4)])), &[0, 1]),
        (Box::leak(Box::new([interior(0, 0), leaf(0, 1)])), &[0]),
        (
            Box::leak(Box::new([interior(4, 2), leaf(0, 1), leaf(0, 1)])),
            &[0],
        ),
        (
            Box::leak(Box::new([interior(1, 9), leaf(0, 1), leaf(0, 1)])),
            &[0],
        ),
        // Two parents share children: not a tree.
        (
            Box::leak(Box::new([
                interior(0, 3),
                interior(1, 3),
                leaf(0, 1),
                leaf(0, 1),
            ])),
            &[0],
        ),
        // A node no parent reaches.
        (
            Box::leak(Box::new([
                interior(0, 2),
                leaf(0, 1),
                leaf(0, 1),
                leaf(0, 1),
            ])),
            &[0],
        ),
    ];
    for (k, (nodes, indices)) in bad.into_iter().enumerate() {
        assert!(check(nodes, indices).is_err(), "corrupt case {k} accepted");
    }
    // A comb of interior nodes: MAX_STACK deep is fine, one more is refused.
    let comb = |interiors: u32| -> &'static [BihNode<f64>] {
        let mut v = Vec::new();
        for j in 0..interiors {
            v.push(interior(j % 3, 2 * j + 2));
            v.push(leaf(0, 1));
        }
        v.push(leaf(0, 1));
        Box::leak(v.into_boxed_slice())
    };
    let depth = accel::MAX_STACK as u32;
    assert_eq!(check(comb(depth - 1), &[0]), Ok(()));
    assert!(check(comb(depth), &[0]).is_err());
}
