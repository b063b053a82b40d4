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

/// One line comparing a structure's cost with linear search's.
pub(crate) fn report(kind: AccelKind, built: &Built<f64>, cost: &Cost, linear: &Cost) -> String {
    format!(
        "{}: {:.1} tests a ray (linear search {:.1}: {:.0}x fewer), at most {}; built in {:.1} ms, \
         {:.1} bytes a primitive; rays {:.0} ms (linear {:.0} ms); same answers: {}",
        kind.name(),
        cost.tests_per_ray,
        linear.tests_per_ray,
        linear.tests_per_ray / cost.tests_per_ray.max(1e-9),
        cost.most,
        built.build_time.as_secs_f64() * 1e3,
        built.memory() as f64 / linear.tests_per_ray.max(1.0),
        cost.time.as_secs_f64() * 1e3,
        linear.time.as_secs_f64() * 1e3,
        if cost.answer == linear.answer { "yes" } else { "NO" }
    )
}
