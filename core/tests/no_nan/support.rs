//! The runner both renderers' tests share: proptest cases until enough camera rays were
//! traced, a tally of what the core refused, and the pixel check.

use std::cell::Cell;
use std::time::Instant;

use cardray::{Real, Vec3};
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// Camera rays per primitive and number format in the default run.
pub(crate) const QUICK: u64 = 10_000;
/// Camera rays per primitive and number format in the `#[ignore]`d run.
pub(crate) const MILLION: u64 = 1_000_000;

/// What one case did.
pub(crate) enum Outcome {
    /// The core refused the scene or camera (a format that cannot hold it, say).
    Refused,
    /// The picture was rendered: this many camera rays, every pixel finite.
    Traced(u64),
}

/// Fails unless every channel of `colour` (pixel `(x, y)`) is a finite number.
pub(crate) fn finite<R: Real>(colour: Vec3<R>, (x, y): (u32, u32)) -> Result<(), TestCaseError> {
    if colour.x.is_finite() && colour.y.is_finite() && colour.z.is_finite() {
        return Ok(());
    }
    let c = (colour.x.to_f64(), colour.y.to_f64(), colour.z.to_f64());
    Err(TestCaseError::fail(format!(
        "pixel ({x}, {y}) in {} has colour {c:?}",
        R::NAME
    )))
}

/// Runs `check` on cases drawn from `strategy` (the same cases on every run: a fixed seed)
/// until `rays` camera rays were traced. A case whose pixel is NaN or infinite fails the
/// test with the shrunk case. Prints the tally; fails too if the core refused so many cases
/// that fewer than half the rays were traced (the test would be testing little).
pub(crate) fn run<S: Strategy>(
    name: &str,
    rays: u64,
    rays_per_case: u64,
    strategy: S,
    check: impl Fn(S::Value) -> Result<Outcome, TestCaseError>,
) {
    let started = Instant::now();
    let cases = Cell::new(0u64);
    let refused = Cell::new(0u64);
    let traced = Cell::new(0u64);
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 0,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    // Rounds of cases until enough rays: a first tenth at `rays_per_case`, then the rays
    // still missing at the rays per case seen so far (refused cases trace none; samplers
    // that take several rays a pixel trace more).
    for round in 0..20 {
        let missing = rays.saturating_sub(traced.get());
        if missing == 0 {
            break;
        }
        let per_case = if cases.get() == 0 {
            rays_per_case as f64
        } else {
            (traced.get() as f64 / cases.get() as f64).max(0.05 * rays_per_case as f64)
        };
        let wanted = missing as f64 / per_case;
        let round = if round == 0 { wanted / 10.0 } else { wanted }
            .ceil()
            .max(1.0);
        runner = TestRunner::new_with_rng(
            Config {
                cases: round as u32,
                failure_persistence: None,
                ..Config::default()
            },
            runner.new_rng(),
        );
        let result = runner.run(&strategy, |case| {
            let outcome = check(case)?;
            cases.set(cases.get() + 1);
            match outcome {
                Outcome::Refused => refused.set(refused.get() + 1),
                Outcome::Traced(n) => traced.set(traced.get() + n),
            }
            Ok(())
        });
        if let Err(e) = result {
            panic!("{name}: {e}");
        }
    }
    println!(
        "{name}: {} cases, {} refused by the core, {} camera rays traced, every pixel finite ({:.1} s)",
        cases.get(),
        refused.get(),
        traced.get(),
        started.elapsed().as_secs_f64()
    );
    assert!(
        traced.get() * 2 >= rays,
        "{name}: only {} of {rays} rays traced ({} of {} cases refused)",
        traced.get(),
        refused.get(),
        cases.get()
    );
}

/// `10^(k / 2)`: half decades.
pub(crate) fn half_decade(k: i32) -> f64 {
    10f64.powf(f64::from(k) / 2.0)
}

/// A unit vector from two numbers in `[0, 1)`.
pub(crate) fn direction(u: f64, v: f64) -> Vec3<f64> {
    let z = 2.0 * v - 1.0;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let a = std::f64::consts::TAU * u;
    Vec3::new(r * a.cos(), r * a.sin(), z)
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
