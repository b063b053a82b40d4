//! The Pareto front: the configurations nothing is both cheaper and more accurate than.

use super::{Cost, Row};

/// For points `(cost, error)`, whether each is on the Pareto front: no other point is at
/// most as costly and at most as wrong, and better in one of the two. Points with a NaN
/// coordinate are never on it (and dominate nothing).
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<bool> {
    let valid = |p: &(f64, f64)| !p.0.is_nan() && !p.1.is_nan();
    points
        .iter()
        .map(|p| {
            valid(p)
                && !points
                    .iter()
                    .any(|q| valid(q) && q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
        })
        .collect()
}

/// Marks each row's Pareto membership for every cost measure.
pub fn mark_pareto(rows: &mut [Row]) {
    for (c, _) in Cost::ALL.iter().enumerate() {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| match (r.cost[c], r.plotted_error()) {
                (Some(cost), Some(e)) => (cost, e),
                _ => (f64::NAN, f64::NAN),
            })
            .collect();
        for (row, on) in rows.iter_mut().zip(pareto_front(&points)) {
            row.pareto[c] = on;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{Config, ImageError};
    use crate::formats::{Format, Maths};
    use cardray::whitted;

    #[test]
    fn pareto_front_keeps_only_undominated_points() {
        let points = [
            (1.0, 10.0),     // cheapest: on
            (2.0, 5.0),      // on
            (3.0, 5.0),      // same error, dearer: off
            (2.0, 8.0),      // dominated by (2, 5): off
            (10.0, 0.0),     // most accurate: on
            (10.0, 0.0),     // an equal twin is not dominated: on
            (f64::NAN, 0.0), // not measured: off, and dominates nothing
            (0.5, f64::NAN),
        ];
        assert_eq!(
            pareto_front(&points),
            [true, true, false, false, true, true, false, false]
        );
        assert!(pareto_front(&[]).is_empty());
    }

    #[test]
    fn mark_pareto_is_per_cost_measure() {
        let row = |host: f64, m0: Option<f64>, err: f64| Row {
            config: Config {
                format: Format::F32,
                maths: Maths::Exact,
                depth: 3,
                sampling: whitted::Sampling::Centre,
                reference: false,
            },
            width: 1,
            height: 1,
            rays_per_pixel: 1.0,
            error: Some(ImageError {
                psnr_db: 40.0,
                mean_abs: err,
                max_abs: 1,
                share_off_by_more_than_2: 0.0,
            }),
            cost: [Some(host), m0, None, None],
            pareto: [false; 4],
            note: String::new(),
        };
        // Cheap on the host but dear on the M0, and the other way round.
        let mut rows = vec![
            row(1.0, Some(100.0), 1.0),
            row(2.0, Some(10.0), 0.5),
            row(3.0, None, 2.0),
        ];
        mark_pareto(&mut rows);
        assert_eq!(
            rows.iter().map(|r| r.pareto).collect::<Vec<_>>(),
            [
                [true, false, false, false],
                [true, true, false, false],
                [false, false, false, false],
            ]
        );
    }
}
