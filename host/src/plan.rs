//! `cardray plan`: what a big render would take, from a short sample of its own pixels.
//!
//! The figures are [`crate::guard`]'s: camera rays counted exactly (at most, for adaptive
//! sampling), all rays bounded, the time at a rate measured on one core. To them the plan
//! adds core-hours and how many bands to split the picture into for a number of cores:
//! band `I` of `N` is rows `I*H/N .. (I+1)*H/N` ([`BandSpec::rows`], the split
//! `cardray render --band I/N` uses). docs/scale.md works Parker's Cornell box through.

use crate::band::BandSpec;
use crate::guard::{self, Cost, Rate};
use std::fmt::Write as _;

/// Longest a band should take on one core: a band that fails costs at most this to redo,
/// and a scheduler can fill idle cores with short tasks.
pub const BAND_CORE_SECONDS: f64 = 3600.0;

/// How many bands to split a picture of `height` rows and `core_seconds` of work into for
/// `cores` cores: a multiple of the cores (every core busy until the end) with each band at
/// most [`BAND_CORE_SECONDS`] of one core, and no more bands than rows.
pub fn band_count(cores: u32, core_seconds: f64, height: u32) -> u32 {
    let cores = cores.max(1);
    let least = (core_seconds / BAND_CORE_SECONDS).ceil().max(1.0);
    let rounds = (least / f64::from(cores)).ceil().max(1.0);
    let bands = (rounds * f64::from(cores)).min(f64::from(height.max(1)));
    bands as u32
}

/// A render's plan: its cost, the measured rate, and the bands for a number of cores.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// What the render costs.
    pub cost: Cost,
    /// The rate measured on a sample of its pixels.
    pub rate: Rate,
    /// Cores to plan for.
    pub cores: u32,
    /// Bands to split the picture into ([`band_count`]).
    pub bands: u32,
}

impl Plan {
    /// The plan of a render of `cost` at `rate` on `cores` cores.
    pub fn new(cost: Cost, rate: Rate, cores: u32) -> Self {
        let cores = cores.max(1);
        let bands = band_count(cores, rate.core_seconds(&cost), cost.height);
        Self {
            cost,
            rate,
            cores,
            bands,
        }
    }

    /// Core-hours of the whole render: rendering on one core plus writing the picture.
    pub fn core_hours(&self) -> f64 {
        self.rate.core_seconds(&self.cost) / 3600.0
    }

    /// Wall-clock seconds on [`Self::cores`] cores, the bands spread evenly over them.
    pub fn wall_seconds(&self) -> f64 {
        let rounds = f64::from(self.bands.div_ceil(self.cores));
        let band =
            self.rate.seconds_per_camera_ray * self.cost.camera_rays() / f64::from(self.bands);
        rounds * band + self.rate.writing_seconds(&self.cost)
    }

    /// The report `cardray plan` prints, one figure a line, after a line naming the render.
    pub fn report(&self) -> String {
        let c = &self.cost;
        let r = &self.rate;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "camera rays: {} x {} pixels x {} = {}",
            c.width,
            c.height,
            number(c.camera_rays_per_pixel),
            guard::count(c.camera_rays())
        );
        let _ = writeln!(
            s,
            "rays at most: {} ({} a camera ray, from the depth, the materials that reflect \
             or transmit, and the shadow rays of every light and area-light sample)",
            guard::count(c.rays()),
            number(c.rays_per_camera_ray)
        );
        let _ = writeln!(s, "output at most: {}", guard::bytes(c.output_bytes));
        let _ = writeln!(s, "measured: {r}");
        let _ = writeln!(
            s,
            "core-hours: {} ({} of one core; {} of it writing the picture)",
            hours(self.core_hours()),
            guard::duration(self.core_hours() * 3600.0),
            guard::duration(r.writing_seconds(c))
        );
        let band = |i| BandSpec::new(i, self.bands).map_or(0..0, |b| b.rows(c.height));
        let rows = band(0);
        let last = band(self.bands - 1);
        let _ = writeln!(
            s,
            "bands: {} for {} cores (band I is rows I*{h}/{n} .. (I+1)*{h}/{n}: {} to {} rows, \
             about {} of one core each)",
            self.bands,
            self.cores,
            rows.len().min(last.len()),
            rows.len().max(last.len()),
            guard::duration(r.seconds_per_camera_ray * c.camera_rays() / f64::from(self.bands)),
            h = c.height,
            n = self.bands,
        );
        let _ = writeln!(
            s,
            "wall-clock on {} cores: {}",
            self.cores,
            guard::duration(self.wall_seconds())
        );
        if c.is_over_limits() {
            let _ = writeln!(
                s,
                "over the limits of 1e10 rays or 4 GB of output: `cardray render` needs --yes \
                 (a band of it may not)"
            );
        }
        s
    }
}

/// `7218`, `12.34`, `0.000123`.
fn hours(h: f64) -> String {
    if h >= 100.0 {
        format!("{h:.0}")
    } else if h >= 1.0 {
        format!("{h:.2}")
    } else {
        format!("{h:.6}")
    }
}

/// `100489`, `2.5`.
fn number(v: f64) -> String {
    if v.fract() == 0.0 && v < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_cover_every_row_once() {
        for (bands, height) in [(1, 7), (3, 10), (7, 2048), (2048, 2048), (5, 3)] {
            let mut next = 0;
            for band in 0..bands {
                let rows = BandSpec::new(band, bands).unwrap().rows(height);
                assert_eq!(rows.start, next);
                next = rows.end;
            }
            assert_eq!(next, height);
        }
    }

    #[test]
    fn band_counts_are_multiples_of_the_cores_of_at_most_an_hour() {
        // Two core-years on 64 cores: 17532 core-hours, 17536 bands of under an hour.
        let two_years = 2.0 * 365.25 * 86400.0;
        assert_eq!(band_count(64, two_years, 1 << 20), 17536);
        // No more bands than rows.
        assert_eq!(band_count(64, two_years, 2048), 2048);
        // A short render: one band a core.
        assert_eq!(band_count(8, 10.0, 512), 8);
        assert_eq!(band_count(8, 10.0, 3), 3);
    }
}
