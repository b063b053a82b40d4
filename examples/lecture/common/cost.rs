//! What the acceleration examples (14 to 20) share: counting the primitive tests each
//! camera ray makes, as a picture (a heat map) and as figures.

use std::time::{Duration, Instant};

use cardray::accel::{self, Accel, AccelKind};
use cardray::{Rgb8, Vec3, whitted};
use cardray_host::accel::Built;

use super::{Canvas, Pinhole, Res, mix};

/// What the camera rays through a picture cost.
#[derive(Debug)]
pub(crate) struct Cost {
    /// Tests per pixel as a heat map: black none, through red and yellow, white `scale`.
    pub(crate) canvas: Canvas,
    /// Primitive tests per ray, on average.
    pub(crate) tests_per_ray: f64,
    /// The most tests one ray made.
    pub(crate) most: u64,
    /// Rays that hit something, and the sum of their nearest object's index: the same for
    /// every structure, or the structure is wrong.
    pub(crate) answer: (u64, u64),
    /// How long the rays took.
    pub(crate) time: Duration,
}

/// Casts one camera ray a pixel at `objects` through `accel`, counting the objects each
/// tests; `scale` tests make a white pixel.
pub(crate) fn cost_map(
    objects: &[whitted::Object<'_, f64>],
    accel: &Accel<'_, f64>,
    camera: &Pinhole,
    (width, height): (u32, u32),
    scale: f64,
) -> Cost {
    let started = Instant::now();
    let mut canvas = Canvas::new(width, height, Rgb8::default());
    let (mut total, mut most, mut hits, mut sum) = (0u64, 0u64, 0u64, 0u64);
    for y in 0..height {
        for x in 0..width {
            let ray = camera.ray(x, y);
            let mut tests = 0u64;
            let nearest = accel::nearest(accel, objects.len(), &ray, f64::INFINITY, |i, t_max| {
                tests += 1;
                let hit = objects[i].intersect(&ray, 0.0, t_max)?;
                Some((hit.t, ()))
            });
            if let Some((i, _, ())) = nearest {
                hits += 1;
                sum += i as u64;
            }
            total += tests;
            most = most.max(tests);
            canvas.set(x, y, heat(tests as f64 / scale));
        }
    }
    Cost {
        canvas,
        tests_per_ray: total as f64 / f64::from(width * height),
        most,
        answer: (hits, sum),
        time: started.elapsed(),
    }
}

/// Black, red, yellow, white for 0, 1/3, 2/3, 1 (and above).
fn heat(v: f64) -> Rgb8 {
    let v = v.clamp(0.0, 1.0) * 3.0;
    let c = if v < 1.0 {
        mix(Vec3::ZERO, Vec3::new(0.8, 0.0, 0.0), v)
    } else if v < 2.0 {
        mix(Vec3::new(0.8, 0.0, 0.0), Vec3::new(1.0, 0.9, 0.0), v - 1.0)
    } else {
        mix(Vec3::new(1.0, 0.9, 0.0), Vec3::new(1.0, 1.0, 1.0), v - 2.0)
    };
    super::rgb(c)
}

/// Builds `kind` over the objects' boxes.
pub(crate) fn build(kind: AccelKind, objects: &[whitted::Object<'_, f64>]) -> Res<Built<f64>> {
    let boxes: Vec<_> = objects.iter().map(whitted::Object::bounds).collect();
    Ok(Built::build(kind, &boxes)?)
}

/// The acceleration examples' scene: a floor (a plane: unbounded, tested by every ray),
/// 1,200 small spheres in a cloud and 600 triangles in a ring, all `static`-free data.
pub(crate) fn crowd() -> Vec<whitted::Object<'static, f64>> {
    use cardray::shapes::{Plane, Shape, Sphere, Triangle};
    let mut objects = vec![whitted::Object::new(
        Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0))),
        0,
    )];
    // A deterministic scatter (the golden-angle spiral, jittered by a hash).
    let hash =
        |k: u64| ((k.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 11) as f64) / (1u64 << 53) as f64;
    for k in 0..1200u64 {
        let a = k as f64 * 2.399_963;
        let r = 3.0 * (k as f64 / 1200.0).sqrt();
        let c = Vec3::new(r * a.cos(), r * a.sin(), 0.3 + 2.5 * hash(k));
        objects.push(whitted::Object::new(
            Shape::Sphere(Sphere::new(c, 0.06 + 0.08 * hash(k + 7))),
            0,
        ));
    }
    for k in 0..600u64 {
        let a = k as f64 * std::f64::consts::TAU / 600.0;
        let p = Vec3::new(4.0 * a.cos(), 4.0 * a.sin(), 0.2 + hash(k + 99));
        let q = p + Vec3::new(-0.2 * a.sin(), 0.2 * a.cos(), 0.0);
        objects.push(whitted::Object::new(
            Shape::Triangle(Triangle::flat([p, q, p + Vec3::new(0.0, 0.0, 0.4)])),
            0,
        ));
    }
    objects
}

/// The camera the acceleration examples look through.
pub(crate) fn crowd_camera(width: u32, height: u32) -> Pinhole {
    Pinhole::new(
        Vec3::new(0.0, -9.0, 4.5),
        Vec3::new(0.0, 0.0, 1.2),
        Vec3::new(0.0, 0.0, 1.0),
        45.0,
        width,
        height,
    )
}

/// Runs one acceleration example: the crowd's cost map with `kind` beside linear
/// search's, saved as `name`, and the report line. Returns the structure's cost.
pub(crate) fn compare(name: &str, kind: AccelKind) -> Res<Cost> {
    let (w, h) = (200, 150);
    let objects = crowd();
    let camera = crowd_camera(w, h);
    let linear = cost_map(
        &objects,
        &Accel::NONE,
        &camera,
        (w, h),
        objects.len() as f64,
    );
    let built = build(kind, &objects)?;
    let cost = cost_map(&objects, &built.accel(), &camera, (w, h), 16.0);
    let scaled = cost_map(
        &objects,
        &built.accel(),
        &camera,
        (w, h),
        objects.len() as f64,
    );
    let caption_linear = format!("none: {:.0} tests a ray", linear.tests_per_ray);
    let caption_same = format!("{}, same scale", kind.name());
    let caption = format!(
        "{}: {:.1} tests a ray (white: 16)",
        kind.name(),
        cost.tests_per_ray
    );
    let picture = super::grid(
        &[
            (&linear.canvas, caption_linear.as_str()),
            (&scaled.canvas, caption_same.as_str()),
            (&cost.canvas, caption.as_str()),
        ],
        3,
    );
    let path = picture.save(name)?;
    println!(
        "{}: {}",
        path.display(),
        report(kind, &built, &cost, &linear, objects.len())
    );
    if cost.answer != linear.answer {
        return Err(format!("{} answered differently from linear search", kind.name()).into());
    }
    Ok(cost)
}

/// One line comparing a structure's cost with linear search's.
pub(crate) fn report(
    kind: AccelKind,
    built: &Built<f64>,
    cost: &Cost,
    linear: &Cost,
    primitives: usize,
) -> String {
    format!(
        "{}: {:.1} tests a ray (linear search {:.1}: {:.0}x fewer), at most {}; built in {:.1} ms, \
         {:.1} bytes a primitive; rays {:.0} ms (linear {:.0} ms); same answers: {}",
        kind.name(),
        cost.tests_per_ray,
        linear.tests_per_ray,
        linear.tests_per_ray / cost.tests_per_ray.max(1e-9),
        cost.most,
        built.build_time.as_secs_f64() * 1e3,
        built.memory() as f64 / primitives.max(1) as f64,
        cost.time.as_secs_f64() * 1e3,
        linear.time.as_secs_f64() * 1e3,
        if cost.answer == linear.answer {
            "yes"
        } else {
            "NO"
        }
    )
}
