//! The observer hook (`cardray::observe`): events come in the documented order, and a
//! pixel observed is the pixel rendered, in every number format, for both renderers.

use std::cell::RefCell;

use cardray::observe::{RayKind, Silent, minray as m, whitted as w};
use cardray::shapes::{Plane, Shape, Sphere};
use cardray::{FnSink, Q16_16, Q32_32, Ray, Real, Rgb8, Vec3, minray, whitted};

/// Records each event's name (and a ray's kind).
#[derive(Default)]
struct Recorder(RefCell<Vec<String>>);

impl Recorder {
    fn push(&self, event: impl Into<String>) {
        self.0.borrow_mut().push(event.into());
    }

    fn events(&self) -> Vec<String> {
        self.0.borrow().clone()
    }
}

impl<R: Real> m::Observer<R> for Recorder {
    fn ray(&self, kind: RayKind, level: u32, _: Vec3<R>, _: Vec3<R>) {
        self.push(format!("ray {} {level}", kind.name()));
    }
    fn tested(&self, index: usize, test: &m::SphereTest<R>) {
        let nearest = if test.nearest { " nearest" } else { "" };
        self.push(format!("tested {index}{nearest}"));
    }
    fn nearest(&self, hit: Option<(usize, R)>) {
        self.push(format!("nearest {:?}", hit.map(|h| h.0)));
    }
    fn missed(&self, _: Vec3<R>) {
        self.push("missed");
    }
    fn glow(&self, index: usize, _: Vec3<R>) {
        self.push(format!("glow {index}"));
    }
    fn hit(&self, _: Vec3<R>, _: Vec3<R>, flipped: bool, _: R, _: R) {
        self.push(format!("hit flipped {flipped}"));
    }
    fn light(&self, index: usize, _: R) {
        self.push(format!("light {index}"));
    }
    fn shadow(&self, index: usize, seen: bool, _: Vec3<R>) {
        self.push(format!("shadow {index} {seen}"));
    }
    fn lights(&self, _: Vec3<R>) {
        self.push("lights");
    }
    fn term(&self, term: m::Term, _: R, _: Vec3<R>) {
        self.push(format!("term {}", term.name()));
    }
    fn out_of_depth(&self) {
        self.push("out of depth");
    }
    fn total_internal_reflection(&self, _: R) {
        self.push("total internal reflection");
    }
    fn ray_end(&self, _: Vec3<R>) {
        self.push("end");
    }
}

impl<R: Real> w::Observer<R> for Recorder {
    fn sample(&self, k: u32) {
        self.push(format!("sample {k}"));
    }
    fn ray(&self, kind: RayKind, depth: u32, _: &Ray<R>) {
        self.push(format!("ray {} {depth}", kind.name()));
    }
    fn tested(&self, index: usize, test: w::Test<R>) {
        let what = match test {
            w::Test::Culled => "culled",
            w::Test::Miss => "miss",
            w::Test::Hit(_) => "hit",
        };
        self.push(format!("tested {index} {what}"));
    }
    fn nearest(&self, hit: Option<(usize, R)>) {
        self.push(format!("nearest {:?}", hit.map(|h| h.0)));
    }
    fn missed(&self, _: Vec3<R>) {
        self.push("missed");
    }
    fn hit(&self, _: Vec3<R>, _: Vec3<R>, flipped: bool, material: usize) {
        self.push(format!("hit flipped {flipped} material {material}"));
    }
    fn ambient(&self, _: Vec3<R>) {
        self.push("ambient");
    }
    fn light(&self, index: usize) {
        self.push(format!("light {index}"));
    }
    fn light_sample(&self, _: Vec3<R>, _: R, facing: bool) {
        self.push(format!("light sample facing {facing}"));
    }
    fn shadow(&self, blocker: Option<usize>) {
        self.push(format!("shadow {blocker:?}"));
    }
    fn phong(&self, _: &w::Phong<R>) {
        self.push("phong");
    }
    fn light_end(&self, index: usize, _: Vec3<R>) {
        self.push(format!("light end {index}"));
    }
    fn term(&self, term: w::Term, _: R, _: Vec3<R>) {
        self.push(format!("term {}", term.name()));
    }
    fn out_of_depth(&self) {
        self.push("out of depth");
    }
    fn total_internal_reflection(&self) {
        self.push("total internal reflection");
    }
    fn ray_end(&self, _: Vec3<R>) {
        self.push("end");
    }
}

#[test]
fn minray_events_come_in_order() {
    // A diffuse mirror straight ahead, a light above and behind the eye: the centre pixel's
    // camera ray hits the mirror, whose shadow ray sees the light and whose reflected ray
    // comes straight back, under the light, and misses everything (card constants).
    let spheres = [
        minray::Sphere::from_minray([0., 5., 0., 1., 1., 1., 1., 0.5, 0.5, 0., 0., 1.]),
        minray::Sphere::from_minray([0., -5., 3., 1., 1., 1., 0.5, 0., 0., 0., 1., 1.]),
    ];
    let scene = minray::Scene::new(&spheres, Vec3::ZERO, 25.0);
    let settings = minray::Settings::square::<f64>(9, 2, minray::Variant::Card);
    let renderer = minray::Renderer::new(&scene, &settings).unwrap();
    let recorder = Recorder::default();
    let pixel = renderer.observe(4, 4, &recorder);
    let c = renderer.pixel(4, 4);
    assert_eq!(
        Rgb8::new(pixel.x.quantise(), pixel.y.quantise(), pixel.z.quantise()),
        c
    );
    let expected = [
        "ray camera 2",
        "tested 1",
        "tested 0 nearest",
        "nearest Some(0)",
        "hit flipped true",
        "term glow",
        "light 1",
        "ray shadow 0",
        "tested 1 nearest",
        "tested 0",
        "nearest Some(1)",
        "shadow 1 true",
        "lights",
        "term diffuse",
        "ray reflected 1",
        "tested 1",
        "tested 0",
        "nearest None",
        "missed",
        "end",
        "term reflected",
        "term refracted",
        "end",
    ];
    let events = recorder.events();
    // The sphere is not transparent: no refracted term.
    let expected: Vec<&str> = expected
        .into_iter()
        .filter(|e| *e != "term refracted")
        .collect();
    assert_eq!(events, expected);
}

#[test]
fn whitted_events_come_in_order() {
    // A red sphere over a mirror plane, one point light; the centre pixel sees the sphere.
    let objects = [
        whitted::Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 0.0), 1.0)), 0),
        whitted::Object::new(
            Shape::Plane(Plane::new(
                Vec3::new(0.0, 0.0, -1.0),
                Vec3::new(0.0, 0.0, 1.0),
            )),
            1,
        ),
    ];
    let materials = [
        whitted::Material::matte(Vec3::new(1.0, 0.0, 0.0)),
        whitted::Material {
            reflection: 0.5,
            ..whitted::Material::matte(Vec3::new(1.0, 1.0, 1.0))
        },
    ];
    let lights = [whitted::Light::Point {
        position: Vec3::new(0.0, -5.0, 5.0),
        colour: Vec3::new(1.0, 1.0, 1.0),
    }];
    let camera = whitted::Camera::LookAt(whitted::LookAt::pinhole(
        Vec3::new(0.0, -5.0, 0.0),
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, 1.0),
        30.0,
    ));
    let world = whitted::World::new(
        &objects,
        &materials,
        &lights,
        camera,
        Vec3::ZERO,
        Vec3::ZERO,
    );
    let mut settings = whitted::Settings::new(9, 9);
    settings.depth = 2;
    let renderer = whitted::Renderer::new(&world, &settings).unwrap();
    let recorder = Recorder::default();
    let (c, samples) = renderer.observe(4, 4, &recorder);
    assert_eq!((c, samples), renderer.radiance(4, 4));
    let events = recorder.events();
    let head = [
        "sample 0",
        "ray camera 2",
        "tested 0 hit",
        "tested 1 miss",
        "nearest Some(0)",
        "hit flipped false material 0",
        "ambient",
        "light 0",
        "light sample facing true",
        "ray shadow 0",
        "shadow None",
        "phong",
        "light end 0",
        "end",
    ];
    assert_eq!(events, head);
}

/// Every pixel of the listing's scene, observed, is the pixel rendered (through rows, the
/// SIMD path where there is one), and telling an observer leaves the bytes alone.
fn minray_observed_is_rendered<R: Real>(variant: minray::Variant) {
    let spheres: Vec<minray::Sphere<R>> = minray::listing::SPHERES
        .iter()
        .map(minray::Sphere::from_f64)
        .collect();
    let scene = minray::Scene::new(&spheres, Vec3::from_f64(minray::listing::AMBIENT), 25.0);
    let settings = minray::Settings::square::<R>(24, 3, variant);
    let renderer = minray::Renderer::new(&scene, &settings).unwrap();
    let mut rows = Vec::new();
    let mut row = [Rgb8::default(); 24];
    renderer
        .render(
            &mut row,
            &mut FnSink(|_: u32, r: &[Rgb8]| {
                rows.extend_from_slice(r);
                Ok::<(), core::convert::Infallible>(())
            }),
        )
        .unwrap();
    for y in 0..24 {
        for x in 0..24 {
            let c = renderer.observe(x, y, &Recorder::default());
            let observed = Rgb8::new(c.x.quantise(), c.y.quantise(), c.z.quantise());
            assert_eq!(
                observed,
                rows[(y * 24 + x) as usize],
                "{} ({x}, {y})",
                R::NAME
            );
            let s = renderer.observe(x, y, Silent);
            assert_eq!(s, c);
        }
    }
}

#[test]
fn minray_observed_pixels_are_rendered_pixels_in_every_format() {
    for variant in [minray::Variant::Card, minray::Variant::Listing] {
        minray_observed_is_rendered::<f64>(variant);
        minray_observed_is_rendered::<f32>(variant);
        minray_observed_is_rendered::<Q32_32>(variant);
        minray_observed_is_rendered::<Q16_16>(variant);
    }
}
