//! What every structure's exactness test shares: random worlds of every primitive under
//! transforms, rays that run along planes and through edges, builders that leak their
//! buffers (a test's structures live as long as it does), and the comparison with linear
//! search.

use cardray::accel::{self, Accel, AccelKind, BoundingKind, BoundingVolume, Structure};
use cardray::geom::{Aabb, Transform};
use cardray::shapes::{
    AaBox, Cone, Cylinder, Extent, FillRule, Mesh, Plane, Polygon, Shape, Sphere, Triangle,
};
use cardray::{Ray, Real, Rgb8, Vec3, whitted};

/// A deterministic generator (SplitMix64).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub(crate) fn point(&mut self, half: f64) -> Vec3<f64> {
        Vec3::new(
            self.range(-half, half),
            self.range(-half, half),
            self.range(-half, half),
        )
    }
}

pub(crate) fn v<R: Real>(p: Vec3<f64>) -> Vec3<R> {
    Vec3::from_f64(p)
}

fn leak<T>(v: Vec<T>) -> &'static [T] {
    Box::leak(v.into_boxed_slice())
}

/// Builds `kind` over `boxes` into leaked buffers. Each structure adds its arm here.
pub(crate) fn build<R: Real>(kind: AccelKind, boxes: &[Option<Aabb<R>>]) -> Accel<'static, R> {
    let mut unbounded = vec![0u32; boxes.len()];
    let n = accel::unbounded_into(boxes, &mut unbounded).unwrap().len();
    unbounded.truncate(n);
    let unbounded = leak(unbounded);
    let structure = match kind {
        AccelKind::None => return Accel::NONE,
        AccelKind::Bvh => {
            let (nodes, indices) = accel::Bvh::<R>::capacity(boxes.len());
            let nodes = Box::leak(
                vec![accel::BvhNode::new(Aabb::point(Vec3::ZERO), 0, 0); nodes].into_boxed_slice(),
            );
            let indices = Box::leak(vec![0u32; indices].into_boxed_slice());
            Structure::Bvh(accel::Bvh::build(boxes, nodes, indices).unwrap())
        }
        AccelKind::Bsp => {
            let (nodes, indices) = accel::Bsp::<R>::capacity(boxes.len());
            let nodes = Box::leak(
                vec![accel::BspNode::new(Vec3::ZERO, R::ZERO, 0, 0); nodes].into_boxed_slice(),
            );
            let indices = Box::leak(vec![0u32; indices].into_boxed_slice());
            Structure::Bsp(accel::Bsp::build(boxes, &[], nodes, indices).unwrap())
        }
        AccelKind::Bih => {
            let (nodes, indices) = accel::Bih::<R>::capacity(boxes.len());
            let nodes =
                Box::leak(vec![accel::BihNode::new([R::ZERO; 2], 0, 0); nodes].into_boxed_slice());
            let indices = Box::leak(vec![0u32; indices].into_boxed_slice());
            Structure::Bih(accel::Bih::build(boxes, nodes, indices).unwrap())
        }
        AccelKind::Grid => {
            let plan = accel::Grid::<R>::plan(boxes).unwrap();
            let cells = Box::leak(vec![0u32; plan.cells_len].into_boxed_slice());
            let indices = Box::leak(vec![0u32; plan.indices_len].into_boxed_slice());
            Structure::Grid(accel::Grid::build(boxes, &plan, cells, indices).unwrap())
        }
        AccelKind::Kd => {
            let bounded = boxes.iter().flatten().count();
            let mut scratch = vec![0u32; accel::KdTree::<R>::scratch_len(bounded)];
            let cap = accel::KdTree::<R>::plan(boxes, &mut scratch).unwrap();
            let nodes = Box::leak(vec![accel::KdNode::leaf(0, 0); cap.nodes].into_boxed_slice());
            let indices = Box::leak(vec![0u32; cap.indices].into_boxed_slice());
            Structure::Kd(accel::KdTree::build(boxes, nodes, indices, &mut scratch).unwrap())
        }
    };
    Accel::new(structure, unbounded)
}

/// The boxes of `objects` (world coordinates).
pub(crate) fn boxes<R: Real>(objects: &[whitted::Object<'_, R>]) -> Vec<Option<Aabb<R>>> {
    objects.iter().map(|o| o.bounds()).collect()
}

/// A closed mesh: an octahedron-like sphere of `2 + 4 * rings ...` subdivided as a UV
/// sphere, every edge shared by two triangles.
pub(crate) fn uv_sphere<R: Real>(
    centre: Vec3<f64>,
    radius: f64,
    kind: AccelKind,
) -> &'static Mesh<'static, R> {
    let (rings, segments) = (6usize, 8usize);
    let mut positions = vec![v::<R>(centre + Vec3::new(0.0, 0.0, radius))];
    for i in 1..rings {
        let theta = core::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segments {
            let phi = 2.0 * core::f64::consts::PI * j as f64 / segments as f64;
            let p = Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            positions.push(v(centre + p * radius));
        }
    }
    positions.push(v(centre - Vec3::new(0.0, 0.0, radius)));
    let last = (positions.len() - 1) as u32;
    let ring = |i: usize, j: usize| (1 + (i - 1) * segments + j % segments) as u32;
    let mut triangles = Vec::new();
    for j in 0..segments {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        triangles.push([last, ring(rings - 1, j + 1), ring(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            triangles.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            triangles.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    let positions = leak(positions);
    let triangles = leak(triangles);
    let mesh = Mesh::new(positions, &[], triangles);
    let mut tri_boxes = vec![None; triangles.len()];
    mesh.triangle_boxes(&mut tri_boxes);
    let mesh = mesh.with_accel(build(kind, &tri_boxes));
    mesh.validate().unwrap();
    Box::leak(Box::new(mesh))
}

/// A random object of any primitive, a third of them under a random transform.
fn object<R: Real>(rng: &mut Rng, half: f64, mesh_kind: AccelKind) -> whitted::Object<'static, R> {
    let c = rng.point(half);
    let s = rng.range(0.2, 1.5);
    let shape: Shape<'static, R> = match rng.below(8) {
        0 => Shape::Sphere(Sphere::new(v(c), R::from_f64(s))),
        1 => Shape::Cylinder(Cylinder::new(
            R::from_f64(s * 0.5),
            Extent::Capped {
                z_min: R::from_f64(c.z - s),
                z_max: R::from_f64(c.z + s),
            },
        )),
        2 => Shape::Cone(Cone::new(Extent::Capped {
            z_min: R::from_f64(0.2),
            z_max: R::from_f64(s + 0.2),
        })),
        3 => Shape::AaBox(AaBox::new(
            v(c - Vec3::new(s, s * 0.5, s * 0.7)),
            v(c + Vec3::new(s * 0.6, s, s * 0.3)),
        )),
        4 => Shape::Triangle(Triangle::flat([
            v(c),
            v(c + rng.point(s)),
            v(c + rng.point(s)),
        ])),
        5 => {
            let n = 3 + rng.below(4);
            let pts: Vec<Vec3<R>> = (0..n)
                .map(|k| {
                    let a = 2.0 * core::f64::consts::PI * k as f64 / n as f64;
                    v(c + Vec3::new(a.cos() * s, a.sin() * s * rng.range(0.5, 1.0), 0.0))
                })
                .collect();
            Shape::Polygon(Polygon::new(leak(pts), FillRule::EvenOdd))
        }
        6 => Shape::Mesh(uv_sphere(c, s, mesh_kind)),
        _ => Shape::Sphere(Sphere::new(v(c), R::from_f64(s * 0.3))),
    };
    let material = 0;
    if rng.below(3) == 0 {
        let (a, b) = (rng.range(-1.0, 1.0), rng.range(0.6, 1.4));
        let rows = [
            [b * a.cos(), -a.sin(), 0.1, rng.range(-1.0, 1.0)],
            [a.sin(), b * a.cos(), 0.0, rng.range(-1.0, 1.0)],
            [0.0, 0.2, 1.1, rng.range(-1.0, 1.0)],
        ];
        let t = Transform::<f64>::try_from_rows(rows).unwrap();
        whitted::Object::transformed(shape, Transform::from_f64(&t), material)
    } else {
        whitted::Object::new(shape, material)
    }
}

/// `count` random objects in a cube of side `2 half`, plus `planes` planes, some objects
/// repeated exactly (equal `t` for every ray that meets them: the tie rule decides).
pub(crate) fn random_objects<R: Real>(
    seed: u64,
    count: usize,
    half: f64,
    planes: usize,
    mesh_kind: AccelKind,
) -> Vec<whitted::Object<'static, R>> {
    let mut rng = Rng(seed);
    let mut objects: Vec<whitted::Object<'static, R>> = (0..count)
        .map(|_| object(&mut rng, half, mesh_kind))
        .collect();
    for k in 0..count / 10 {
        let o = objects[k * 7 % count];
        objects.push(o);
    }
    for _ in 0..planes {
        let n = rng.point(1.0);
        objects.insert(
            rng.below(objects.len()),
            whitted::Object::new(
                Shape::Plane(Plane::new(
                    v(Vec3::new(0.0, 0.0, -half - 1.0)),
                    v(Vec3::new(n.x * 0.1, n.y * 0.1, 1.0)),
                )),
                0,
            ),
        );
    }
    objects
}

/// Rays from random points to random points, rays along the coordinate axes through
/// object corners and box faces (exactly in split and cell planes), and rays through
/// triangle vertices and edge midpoints.
pub(crate) fn rays<R: Real>(
    seed: u64,
    objects: &[whitted::Object<'_, R>],
    count: usize,
    half: f64,
) -> Vec<Ray<R>> {
    let mut rng = Rng(seed);
    let mut rays = Vec::new();
    for _ in 0..count {
        let o = rng.point(half * 2.5);
        let target = rng.point(half);
        rays.push(Ray::new(v(o), v(target - o)));
    }
    for o in objects.iter().take(count / 4) {
        let Some(b) = o.bounds() else { continue };
        let b = b.to_f64();
        for (p, d) in [
            (b.min, Vec3::new(1.0, 0.0, 0.0)),
            (b.max, Vec3::new(0.0, -1.0, 0.0)),
            (
                Vec3::new(b.min.x, (b.min.y + b.max.y) * 0.5, b.max.z),
                Vec3::new(0.0, 0.0, -1.0),
            ),
            ((b.min + b.max) * 0.5, Vec3::new(0.0, 0.0, 1.0)),
        ] {
            rays.push(Ray::new(v(p - d * (half * 3.0)), v(d)));
        }
        let vertices: Vec<Vec3<f64>> = match o.shape {
            Shape::Triangle(t) => t.vertices.iter().map(|p| p.to_f64()).collect(),
            Shape::Mesh(m) => m.positions.iter().take(12).map(|p| p.to_f64()).collect(),
            _ => Vec::new(),
        };
        if o.transform.is_none() {
            for w in vertices.windows(2) {
                for p in [w[0], (w[0] + w[1]) * 0.5] {
                    let from = rng.point(half * 2.5);
                    rays.push(Ray::new(v(from), v(p - from)));
                }
            }
        }
    }
    rays
}

/// What linear search and the structure answer for one ray: the object, the bits of `t`,
/// and the normals.
pub(crate) type Answer = Option<(usize, u64, [u64; 6])>;

pub(crate) fn answer<R: Real>(
    accel: &Accel<'_, R>,
    objects: &[whitted::Object<'_, R>],
    ray: &Ray<R>,
) -> Answer {
    accel::nearest(
        accel,
        objects.len(),
        ray,
        R::from_f64(f64::INFINITY),
        |i, t_max| {
            let hit = objects[i].intersect(ray, R::ZERO, t_max)?;
            Some((hit.t, hit))
        },
    )
    .map(|(i, t, hit)| {
        let n = hit.normal.to_f64();
        let g = hit.geometric_normal.to_f64();
        (
            i,
            t.to_f64().to_bits(),
            [n.x, n.y, n.z, g.x, g.y, g.z].map(f64::to_bits),
        )
    })
}

/// Asserts `kind` answers every ray as linear search does (same object, same `t` to the
/// bit, same normals; and the same shadow answer to every `t_max`), for random worlds of
/// every primitive in `f64` and `f32`. Returns how many rays were compared.
pub(crate) fn assert_exact(kind: AccelKind) -> usize {
    let mut compared = 0;
    for (seed, count) in [(1, 8), (2, 60), (3, 200)] {
        compared += exact_in::<f64>(kind, seed, count);
        compared += exact_in::<f32>(kind, seed + 100, count);
    }
    compared
}

fn exact_in<R: Real>(kind: AccelKind, seed: u64, count: usize) -> usize {
    let half = 6.0;
    let objects = random_objects::<R>(seed, count, half, 2, kind);
    let built = build(kind, &boxes(&objects));
    built.validate(objects.len()).unwrap();
    let rays = rays::<R>(seed ^ 0x55, &objects, 400, half);
    compare(kind, &built, &objects, &rays)
}

/// Asserts `built` answers every ray as linear search does (nearest hit and shadows).
fn compare<R: Real>(
    kind: AccelKind,
    built: &Accel<'_, R>,
    objects: &[whitted::Object<'_, R>],
    rays: &[Ray<R>],
) -> usize {
    for (k, ray) in rays.iter().enumerate() {
        let linear = answer(&Accel::NONE, objects, ray);
        let fast = answer(built, objects, ray);
        assert_eq!(
            fast,
            linear,
            "{} ({}) differs from linear search on ray {k} {ray:?}",
            kind.name(),
            R::NAME
        );
        for t_max in [0.5, 3.0, 1e30] {
            let t_max = R::from_f64(t_max);
            let any = |a: &Accel<'_, R>| {
                accel::any(a, objects.len(), ray, t_max, |i| {
                    objects[i].hits(ray, R::ZERO, t_max)
                })
            };
            assert_eq!(
                any(built),
                any(&Accel::NONE),
                "{} shadow answer differs on ray {k}",
                kind.name()
            );
        }
    }
    rays.len()
}

/// Asserts `kind` answers as linear search does in the awkward worlds: one huge sphere
/// around many small ones (rays from outside and inside), every object in one point
/// (identical tiny spheres and triangles collapsed to that point), no bounded object (only
/// planes), and one bounded object among planes; in `f64` and `f32`. Returns how many rays
/// were compared.
pub(crate) fn assert_exact_special(kind: AccelKind) -> usize {
    special_in::<f64>(kind) + special_in::<f32>(kind)
}

fn special_in<R: Real>(kind: AccelKind) -> usize {
    let sphere = |c: Vec3<f64>, r: f64| {
        whitted::Object::new(Shape::Sphere(Sphere::new(v(c), R::from_f64(r))), 0)
    };
    let plane = |z: f64| {
        whitted::Object::new(
            Shape::Plane(Plane::new(
                v(Vec3::new(0.0, 0.0, z)),
                v(Vec3::new(0.1, 0.0, 1.0)),
            )),
            0,
        )
    };
    let mut rng = Rng(77);
    let mut huge = vec![sphere(Vec3::ZERO, 30.0)];
    for _ in 0..150 {
        huge.push(sphere(rng.point(6.0), rng.range(0.1, 0.4)));
    }
    huge.push(huge[40]);
    let p = Vec3::new(1.0, 1.0, 1.0);
    let mut point = vec![sphere(p, 0.01); 12];
    for _ in 0..5 {
        point.push(whitted::Object::new(
            Shape::Triangle(Triangle::flat([v(p); 3])),
            0,
        ));
    }
    point.push(sphere(p, 0.02));
    let worlds = [
        huge,
        point,
        vec![plane(-8.0), plane(-9.0)],
        vec![plane(-8.0), sphere(p, 1.0), plane(-9.0)],
    ];
    let mut compared = 0;
    for objects in &worlds {
        let built = build(kind, &boxes(objects));
        built.validate(objects.len()).unwrap();
        let mut rays = rays::<R>(91, objects, 200, 6.0);
        for _ in 0..200 {
            // At the point, and from inside the huge sphere outwards.
            let from = rng.point(12.0);
            let to = p + rng.point(0.01);
            rays.push(Ray::new(v(from), v(to - from)));
            let from = rng.point(5.0);
            rays.push(Ray::new(v(from), v(rng.point(1.0))));
        }
        compared += compare(kind, &built, objects, &rays);
    }
    compared
}

/// Renders a random world with lights at 40 x 40 with and without `kind` (objects and
/// meshes alike) and asserts the pictures are the same bytes.
pub(crate) fn assert_same_picture(kind: AccelKind) {
    same_picture(kind, None);
}

/// [`assert_same_picture`], with bounding volumes of `volumes` around every object too.
pub(crate) fn same_picture(kind: AccelKind, volumes: Option<BoundingKind>) {
    let objects = random_objects::<f32>(7, 80, 5.0, 1, kind);
    let plain_objects = random_objects::<f32>(7, 80, 5.0, 1, AccelKind::None);
    let materials = [whitted::Material::matte(Vec3::new(0.7, 0.6, 0.5))];
    let lights = [whitted::Light::Point {
        position: Vec3::new(4.0, -9.0, 12.0),
        colour: Vec3::new(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        Vec3::new(0.0, -18.0, 6.0),
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
        50.0,
    ));
    let ambient = Vec3::new(0.1, 0.1, 0.1);
    let render = |world: whitted::World<'_, f32>| -> Vec<Rgb8> {
        let settings = whitted::Settings::new(40, 40);
        let r = whitted::Renderer::new(&world, &settings).unwrap();
        let mut out = Vec::new();
        let mut row = [Rgb8::default(); 40];
        r.render(
            &mut row,
            &mut cardray::FnSink(|_y: u32, px: &[Rgb8]| {
                out.extend_from_slice(px);
                Ok::<(), core::convert::Infallible>(())
            }),
        )
        .unwrap();
        out
    };
    let plain = render(whitted::World::new(
        &plain_objects,
        &materials,
        &lights,
        camera,
        ambient,
        Vec3::ZERO,
    ));
    let accel = build(kind, &boxes(&objects));
    let around = volumes.map(|v| bounding(&objects, v)).unwrap_or_default();
    let fast = render(
        whitted::World::new(&objects, &materials, &lights, camera, ambient, Vec3::ZERO)
            .with_accel(accel)
            .with_bounding(&around),
    );
    assert!(
        plain.iter().any(|p| *p != plain[0]),
        "the test picture shows something"
    );
    assert_eq!(plain, fast, "{} changed the picture", kind.name());
}

/// A bounding volume of `kind` around each bounded object (`None` for the others).
pub(crate) fn bounding<R: Real>(
    objects: &[whitted::Object<'_, R>],
    kind: BoundingKind,
) -> Vec<Option<BoundingVolume<R>>> {
    let boxes = boxes(objects);
    let scene = accel::scene_bounds(&boxes).unwrap();
    boxes
        .iter()
        .map(|b| b.map(|b| BoundingVolume::around_box(kind, &b, &scene)))
        .collect()
}

/// Asserts that testing each object's bounding volume of `kind` first changes no answer
/// (nearest hit and shadow test), in `f64` and `f32`; returns the tests it saved of those
/// made.
pub(crate) fn assert_bounding_exact(kind: BoundingKind) -> (usize, usize) {
    let (mut saved, mut made) = (0, 0);
    for seed in [11, 12, 13] {
        let (s, m) = bounding_in::<f64>(kind, seed);
        let (s32, m32) = bounding_in::<f32>(kind, seed + 50);
        saved += s + s32;
        made += m + m32;
    }
    (saved, made)
}

fn bounding_in<R: Real>(kind: BoundingKind, seed: u64) -> (usize, usize) {
    let half = 6.0;
    let objects = random_objects::<R>(seed, 60, half, 1, AccelKind::None);
    let volumes = bounding(&objects, kind);
    let rays = rays::<R>(seed ^ 0x77, &objects, 150, half);
    let (mut saved, mut made) = (0, 0);
    for (k, ray) in rays.iter().enumerate() {
        let linear = answer(&Accel::NONE, &objects, ray);
        let culled = accel::nearest(
            &Accel::NONE,
            objects.len(),
            ray,
            R::from_f64(f64::INFINITY),
            |i, t_max| {
                made += 1;
                if let Some(b) = &volumes[i]
                    && !b.may_hit(ray, R::ZERO, t_max)
                {
                    saved += 1;
                    return None;
                }
                let hit = objects[i].intersect(ray, R::ZERO, t_max)?;
                Some((hit.t, hit))
            },
        )
        .map(|(i, t, hit)| {
            let n = hit.normal.to_f64();
            let g = hit.geometric_normal.to_f64();
            (
                i,
                t.to_f64().to_bits(),
                [n.x, n.y, n.z, g.x, g.y, g.z].map(f64::to_bits),
            )
        });
        assert_eq!(
            culled,
            linear,
            "{} bounding volumes change ray {k} ({})",
            kind.name(),
            R::NAME
        );
        for (i, o) in objects.iter().enumerate().filter(|_| k % 5 == 0) {
            if let Some(b) = &volumes[i]
                && o.hits(ray, R::ZERO, R::from_f64(1e30))
            {
                assert!(
                    b.may_hit(ray, R::ZERO, R::from_f64(1e30)),
                    "{} volume of object {i} rejects a ray that hits it",
                    kind.name()
                );
            }
        }
    }
    (saved, made)
}

/// Asserts `accel` answers every ray of `rays` as linear search does over `objects`: the
/// nearest hit (object, `t` to the bit, normals) and the shadow answer to three `t_max`.
pub(crate) fn assert_answers<R: Real>(
    name: &str,
    accel: &Accel<'_, R>,
    objects: &[whitted::Object<'_, R>],
    rays: &[Ray<R>],
) {
    accel.validate(objects.len()).unwrap();
    for (k, ray) in rays.iter().enumerate() {
        let linear = answer(&Accel::NONE, objects, ray);
        assert_eq!(
            answer(accel, objects, ray),
            linear,
            "{name} ({}) differs from linear search on ray {k} {ray:?}",
            R::NAME
        );
        for t_max in [0.5, 3.0, 1e30] {
            let t_max = R::from_f64(t_max);
            let any = |a: &Accel<'_, R>| {
                accel::any(a, objects.len(), ray, t_max, |i| {
                    objects[i].hits(ray, R::ZERO, t_max)
                })
            };
            assert_eq!(
                any(accel),
                any(&Accel::NONE),
                "{name} shadow answer differs on ray {k}"
            );
        }
    }
}

/// `p` with its `axis` component replaced by `value`.
pub(crate) fn with_axis<R: Real>(p: Vec3<R>, axis: usize, value: R) -> Vec3<R> {
    match axis {
        0 => Vec3::new(value, p.y, p.z),
        1 => Vec3::new(p.x, value, p.z),
        _ => Vec3::new(p.x, p.y, value),
    }
}

/// Rays exactly in the planes `n . x = d` (for an axis normal: origin on the plane to the
/// bit, direction without that component; otherwise as near as rounding allows), rays
/// starting on them and crossing, and rays along the other axes inside them.
pub(crate) fn plane_rays<R: Real>(seed: u64, planes: &[(Vec3<R>, R)], half: f64) -> Vec<Ray<R>> {
    let mut rng = Rng(seed);
    let mut rays = Vec::new();
    for &(n, d) in planes {
        let nf = n.to_f64();
        let axis = (0..3)
            .find(|&a| (0..3).all(|b| b == a || n.axis(b) == R::ZERO) && n.axis(a) != R::ZERO);
        match axis {
            Some(a) => {
                let c = R::from_f64(d.to_f64() / nf.axis(a));
                for _ in 0..2 {
                    let o = with_axis(v::<R>(rng.point(half * 1.5)), a, c);
                    let dir = with_axis(v::<R>(rng.point(1.0)), a, R::ZERO);
                    rays.push(Ray::new(o, dir));
                    rays.push(Ray::new(o, dir.negated()));
                    rays.push(Ray::new(o, v(rng.point(1.0))));
                    for b in (0..3).filter(|&b| b != a) {
                        for s in [1, -1] {
                            let dir = with_axis(Vec3::ZERO, b, R::from_i32(s));
                            rays.push(Ray::new(o, dir));
                        }
                    }
                }
            }
            None => {
                let len2 = nf.dot(nf);
                for _ in 0..3 {
                    let q = rng.point(half);
                    let p = q - nf * ((nf.dot(q) - d.to_f64()) / len2);
                    let dir = nf.cross(rng.point(1.0));
                    rays.push(Ray::new(v(p), v(dir)));
                    rays.push(Ray::new(v(p), v(rng.point(1.0))));
                }
            }
        }
    }
    rays
}

/// Axis-parallel rays (both senses) from random points, and rays starting inside objects'
/// boxes.
pub(crate) fn special_rays<R: Real>(
    seed: u64,
    objects: &[whitted::Object<'_, R>],
    half: f64,
) -> Vec<Ray<R>> {
    let mut rng = Rng(seed);
    let mut rays = Vec::new();
    for _ in 0..40 {
        let o = v::<R>(rng.point(half * 1.5));
        for a in 0..3 {
            for s in [1, -1] {
                rays.push(Ray::new(o, with_axis(Vec3::ZERO, a, R::from_i32(s))));
            }
        }
    }
    for o in objects.iter().take(60) {
        if let Some(b) = o.bounds() {
            let b = b.to_f64();
            let c = (b.min + b.max) * 0.5;
            rays.push(Ray::new(v(c), v(rng.point(1.0))));
            rays.push(Ray::new(v(c), Vec3::new(R::ZERO, R::ZERO, R::ONE)));
        }
    }
    rays
}

/// Degenerate worlds for `kind`: nothing, only unbounded primitives, one bounded
/// primitive, every object at one point (and many equal ones), in `f64` and `f32`, plus
/// axis-parallel rays and rays from inside in a random world.
pub(crate) fn assert_edge_cases(kind: AccelKind) {
    edge_cases_in::<f64>(kind);
    edge_cases_in::<f32>(kind);
}

fn edge_cases_in<R: Real>(kind: AccelKind) {
    let name = kind.name();
    let plane = whitted::Object::new(
        Shape::Plane(Plane::new(
            v(Vec3::new(0.0, 0.0, -3.0)),
            v(Vec3::new(0.1, 0.0, 1.0)),
        )),
        0,
    );
    let sphere = |c: Vec3<f64>, r: f64| {
        whitted::Object::new(Shape::Sphere(Sphere::new(v(c), R::from_f64(r))), 0)
    };
    let rays_for = |objects: &[whitted::Object<'_, R>], seed| {
        let mut r = rays::<R>(seed, objects, 150, 3.0);
        r.extend(special_rays::<R>(seed + 1, objects, 3.0));
        r
    };
    let worlds: Vec<Vec<whitted::Object<'static, R>>> = vec![
        vec![],
        vec![plane],
        vec![plane, sphere(Vec3::new(0.5, -0.5, 1.0), 1.0)],
        vec![sphere(Vec3::new(0.5, -0.5, 1.0), 1.0)],
        // Every object at one point: equal spheres (ties everywhere) and points.
        (0..30)
            .map(|k| {
                sphere(
                    Vec3::new(1.0, 1.0, 1.0),
                    if k % 3 == 0 { 0.5 } else { 1e-3 },
                )
            })
            .chain([plane])
            .collect(),
    ];
    for (w, objects) in worlds.iter().enumerate() {
        let built = build(kind, &boxes(objects));
        let mut rs = rays_for(objects, 40 + w as u64);
        rs.push(Ray::new(
            v(Vec3::new(1.0, 1.0, -5.0)),
            v(Vec3::new(0.0, 0.0, 1.0)),
        ));
        rs.push(Ray::new(
            v(Vec3::new(1.0, 1.0, 1.0)),
            v(Vec3::new(0.3, 0.2, 1.0)),
        ));
        assert_answers(name, &built, objects, &rs);
    }
    let objects = random_objects::<R>(21, 100, 5.0, 1, kind);
    let built = build(kind, &boxes(&objects));
    assert_answers(name, &built, &objects, &special_rays(22, &objects, 5.0));
}

/// Scenes of bare boxes for [`assert_contract`]: random small boxes, unit boxes on an
/// integer lattice (faces in common planes), flat boxes in one plane, every box in one
/// point, one huge box among small ones, and none or one bounded box among unbounded.
pub(crate) fn box_scenes(seed: u64) -> Vec<(&'static str, Vec<Option<Aabb<f64>>>)> {
    let mut rng = Rng(seed);
    let mut random = Vec::new();
    for _ in 0..300 {
        let c = rng.point(6.0);
        let s = rng.range(0.02, 0.8);
        random.push(Some(Aabb::new(c, c + Vec3::new(s, s * 0.5, s * 1.5))));
    }
    let mut lattice = Vec::new();
    for k in 0..120 {
        let p = Vec3::new((k % 5) as f64, (k / 5 % 5) as f64, (k / 25) as f64);
        lattice.push(Some(Aabb::new(p, p + Vec3::new(1.0, 1.0, 1.0))));
    }
    let mut flat = Vec::new();
    for _ in 0..150 {
        let c = rng.point(5.0);
        let c = Vec3::new(c.x, c.y, 0.0);
        flat.push(Some(Aabb::new(c, c + Vec3::new(0.3, 0.2, 0.0))));
    }
    let point = vec![Some(Aabb::point(Vec3::new(1.0, -2.0, 0.5))); 40];
    let mut huge = vec![Some(Aabb::new(
        Vec3::new(-40.0, -40.0, -40.0),
        Vec3::new(40.0, 40.0, 40.0),
    ))];
    for _ in 0..200 {
        let c = rng.point(3.0);
        huge.push(Some(Aabb::new(c, c + Vec3::new(0.1, 0.1, 0.1))));
    }
    // Thin walls close together: entries closer than a cell, so some lie just past a cell
    // or split plane and a traversal stopping a little early misses them.
    let walls = (0..160)
        .map(|k| {
            let x = k as f64 * 0.037 - 3.0;
            Some(Aabb::new(
                Vec3::new(x, -3.0, -3.0),
                Vec3::new(x + 0.02, 3.0, 3.0 - 0.01 * k as f64),
            ))
        })
        .collect();
    let one = vec![
        None,
        Some(Aabb::new(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0))),
        None,
    ];
    vec![
        ("random", random),
        ("lattice", lattice),
        ("flat", flat),
        ("point", point),
        ("huge", huge),
        ("walls", walls),
        ("one", one),
        ("none", vec![None, None]),
        ("empty", Vec::new()),
    ]
}

/// Rays for a box scene: random ones (some from inside), and rays along the axes exactly
/// in the planes `planes` gives (cell or split planes) and in the boxes' face planes,
/// including along plane intersections (edges of cells).
fn contract_rays(
    rng: &mut Rng,
    boxes: &[Option<Aabb<f64>>],
    planes: &[(usize, f64)],
) -> Vec<Ray<f64>> {
    let bounds = boxes
        .iter()
        .flatten()
        .fold(None, |a: Option<Aabb<f64>>, b| {
            Some(a.map_or(*b, |a| a.union(b)))
        })
        .unwrap_or(Aabb::new(
            Vec3::new(-1.0, -1.0, -1.0),
            Vec3::new(1.0, 1.0, 1.0),
        ));
    let centre = (bounds.min + bounds.max) * 0.5;
    let half = {
        let d = bounds.max - bounds.min;
        d.x.max(d.y).max(d.z) * 0.5 + 0.5
    };
    let inside = |rng: &mut Rng| {
        let d = bounds.max - bounds.min;
        bounds.min + Vec3::new(d.x * rng.unit(), d.y * rng.unit(), d.z * rng.unit())
    };
    let axis = |a: usize, s: f64| match a {
        0 => Vec3::new(s, 0.0, 0.0),
        1 => Vec3::new(0.0, s, 0.0),
        _ => Vec3::new(0.0, 0.0, s),
    };
    let set = |p: Vec3<f64>, a: usize, x: f64| match a {
        0 => Vec3::new(x, p.y, p.z),
        1 => Vec3::new(p.x, x, p.z),
        _ => Vec3::new(p.x, p.y, x),
    };
    let mut rays = Vec::new();
    for _ in 0..60 {
        let o = centre + rng.point(half * 2.5);
        let target = inside(rng);
        rays.push(Ray::new(o, target - o));
        let o = inside(rng);
        rays.push(Ray::new(o, rng.point(1.0)));
    }
    // In a plane (one axis fixed at its coordinate), along another axis or diagonally
    // in the plane; also along the line where two planes of different axes meet.
    let pick = |rng: &mut Rng, list: &[(usize, f64)]| list[rng.below(list.len())];
    let mut face_planes = Vec::new();
    for b in boxes.iter().flatten().take(60) {
        for a in 0..3 {
            face_planes.push((a, b.min.axis(a)));
            face_planes.push((a, b.max.axis(a)));
        }
    }
    for list in [planes, &face_planes[..]] {
        if list.is_empty() {
            continue;
        }
        for _ in 0..50 {
            let (a, x) = pick(rng, list);
            let (b, y) = pick(rng, list);
            let along = (a + 1 + rng.below(2)) % 3;
            let s = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let mut o = set(inside(rng), a, x);
            let from_outside = rng.below(2) == 0;
            if from_outside {
                o = set(o, along, centre.axis(along) - s * half * 3.0);
            }
            rays.push(Ray::new(o, axis(along, s)));
            // Diagonal within the plane `a = x`.
            let other = 3 - a - along;
            rays.push(Ray::new(
                o,
                axis(along, s) + axis(other, rng.range(-1.0, 1.0)),
            ));
            if b != a {
                // Along the line a = x, b = y.
                let c = 3 - a - b;
                let o = set(set(o, a, x), b, y);
                let o = if from_outside {
                    set(o, c, centre.axis(c) - s * half * 3.0)
                } else {
                    o
                };
                rays.push(Ray::new(o, axis(c, s)));
            }
        }
    }
    rays
}

/// The planes a structure cuts space with: a grid's cell planes, a kd-tree's splits.
fn structure_planes<R: Real>(structure: &Structure<'_, R>) -> Vec<(usize, f64)> {
    match structure {
        Structure::Grid(g) => {
            let mut planes = Vec::new();
            for a in 0..3 {
                let n = g.resolution[a];
                let (lo, hi) = (g.bounds.min.axis(a), g.bounds.max.axis(a));
                let step = (hi - lo) / R::from_i32(n.max(1) as i32);
                for k in 0..=n {
                    let p = if k == n {
                        hi
                    } else {
                        lo + step * R::from_i32(k as i32)
                    };
                    planes.push((a, p.to_f64()));
                }
            }
            planes
        }
        Structure::Kd(t) => t
            .nodes
            .iter()
            .filter(|n| !n.is_leaf())
            .map(|n| (n.axis as usize, n.split.to_f64()))
            .collect(),
        _ => Vec::new(),
    }
}

/// Asserts the traversal contract of `kind` directly, on bare boxes: every primitive whose
/// padded box the ray's widened interval meets before the final cull distance is visited,
/// whether `visit` never culls, culls to each box's entry (ties at equal `t`), to a point
/// inside it, or to the entry of the next box the ray meets after it (so the traversal
/// must still reach that box, however close behind a plane it lies); and `Break` stops at
/// once. Returns how many rays were checked.
pub(crate) fn assert_contract(kind: AccelKind) -> usize {
    let mut checked = 0;
    for (name, boxes) in box_scenes(11) {
        checked += contract_in::<f64>(kind, name, &boxes, 21);
        checked += contract_in::<f32>(kind, name, &boxes, 22);
    }
    checked
}

fn contract_in<R: Real>(
    kind: AccelKind,
    name: &str,
    boxes64: &[Option<Aabb<f64>>],
    seed: u64,
) -> usize {
    let boxes: Vec<Option<Aabb<R>>> = boxes64
        .iter()
        .map(|b| b.map(|b| Aabb::new(v(b.min), v(b.max))))
        .collect();
    let built = build(kind, &boxes);
    built.validate(boxes.len()).unwrap();
    let scene = accel::scene_bounds(&boxes);
    let padded: Vec<Option<Aabb<R>>> = boxes
        .iter()
        .map(|b| b.zip(scene).map(|(b, s)| accel::padded(b, &s)))
        .collect();
    let mut rng = Rng(seed);
    let planes = structure_planes(&built.structure);
    let rays = contract_rays(&mut rng, boxes64, &planes);
    let far = R::from_f64(1e6);
    for (k, ray64) in rays.iter().enumerate() {
        let ray = Ray::new(v::<R>(ray64.origin), v::<R>(ray64.dir));
        let rb = accel::RayBox::new(&ray);
        let meets = |j: usize, cull: R| padded[j].and_then(|b| rb.interval(&b, R::ZERO, cull));
        // Every box the ray meets, by widened entry, for the adversarial mode.
        let met: Vec<usize> = (0..boxes.len())
            .filter(|&j| meets(j, far).is_some())
            .collect();
        let mut entries: Vec<R> = met.iter().map(|&j| meets(j, far).unwrap().0).collect();
        entries.sort_by(|a, b| a.partial_cmp(b).unwrap());
        for mode in 0..4 {
            let mut seen = vec![false; boxes.len()];
            let mut cull = far;
            let _ = built.structure.traverse(&rb, far, |i| {
                let i = i as usize;
                seen[i] = true;
                if let Some((enter, exit)) = meets(i, cull) {
                    let t = match mode {
                        0 => cull,
                        1 => enter,
                        // The next larger entry: the traversal must still reach that box.
                        3 => entries
                            .iter()
                            .copied()
                            .find(|&e| e > enter)
                            .unwrap_or(enter),
                        _ => enter + (exit - enter) * R::from_f64(0.5),
                    };
                    if t < cull {
                        cull = t;
                    }
                }
                core::ops::ControlFlow::Continue(cull)
            });
            // A box the ray misses before `far` is missed before any nearer cull.
            for &j in &met {
                assert!(
                    seen[j] || meets(j, cull).is_none(),
                    "{} ({}, scene {name}, mode {mode}): ray {k} {ray:?} meets box {j} \
                     {:?} at {:?} (cull {cull:?}) but did not visit it",
                    kind.name(),
                    R::NAME,
                    padded[j],
                    meets(j, cull),
                );
            }
        }
        // Break ends the traversal at once.
        let mut calls = 0;
        let flow = built.structure.traverse(&rb, far, |_| {
            calls += 1;
            core::ops::ControlFlow::Break(())
        });
        assert!(calls <= 1 && (calls == 0 || flow.is_break()));
    }
    rays.len()
}

/// The average number of primitives `kind` offers a ray among 300 small random boxes,
/// without culling and culling at each box's entry: a structure that offers everything is
/// exact too, so each structure's test bounds these.
pub(crate) fn offers_per_ray(kind: AccelKind) -> (f64, f64) {
    let (_, boxes64) = box_scenes(11).swap_remove(0);
    let boxes: Vec<Option<Aabb<f64>>> = boxes64;
    let built = build(kind, &boxes);
    eprintln!(
        "{}: {} bytes over {} boxes",
        kind.name(),
        built.structure.memory(),
        boxes.len()
    );
    let scene = accel::scene_bounds(&boxes).unwrap();
    let mut rng = Rng(5);
    let (mut all, mut culled) = (0usize, 0usize);
    let rays = 300;
    for _ in 0..rays {
        let o = rng.point(15.0);
        let target = rng.point(6.0);
        let ray = accel::RayBox::new(&Ray::new(o, target - o));
        let _ = built.structure.traverse(&ray, 1e9, |_| {
            all += 1;
            core::ops::ControlFlow::Continue(1e9)
        });
        let mut cull = 1e9;
        let _ = built.structure.traverse(&ray, 1e9, |i| {
            culled += 1;
            let b = accel::padded(boxes[i as usize].unwrap(), &scene);
            if let Some((enter, _)) = ray.interval(&b, 0.0, cull) {
                cull = enter;
            }
            core::ops::ControlFlow::Continue(cull)
        });
    }
    (all as f64 / rays as f64, culled as f64 / rays as f64)
}
