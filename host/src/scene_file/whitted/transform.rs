//! An object's `transform`: its steps, each checked, composed into one [`geom::Transform`].

use cardray::geom::TransformError;
use cardray::{Vec3, geom};
use toml::Spanned;

use super::schema::StepTable;
use crate::formats::short_number;
use crate::scene_file::SceneFileError;
use crate::scene_file::toml_common::Reader;

impl Reader<'_> {
    /// The steps composed in order (the first applies to the shape first); `None` for an
    /// empty list.
    pub(super) fn transform(
        &self,
        steps: &Spanned<Vec<Spanned<StepTable>>>,
        place: &str,
    ) -> Result<Option<geom::Transform<f64>>, SceneFileError> {
        use glam::{DAffine3, DMat3, DVec3};
        if steps.get_ref().is_empty() {
            return Ok(None);
        }
        let dvec = |v: Vec3<f64>| DVec3::new(v.x, v.y, v.z);
        let mut total = DAffine3::IDENTITY;
        for (i, step) in steps.get_ref().iter().enumerate() {
            let s = step.get_ref();
            let line = self.line(step);
            let given: Vec<&str> = [
                ("scale", s.scale.is_some()),
                ("rotate", s.rotate.is_some()),
                ("translate", s.translate.is_some()),
                ("matrix", s.matrix.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(k, _)| *k)
            .collect();
            let step_place = |name: &str| format!("{place}, transform {} ({name})", i + 1);
            let name = match given.as_slice() {
                [one] => *one,
                _ => {
                    return Err(self.fail(
                        line,
                        format!(
                            "{place}, transform {}: each step is one of {{ scale = .. }}, \
                             {{ rotate = .. }}, {{ translate = .. }}, {{ matrix = .. }}; this \
                             one has {}",
                            i + 1,
                            if given.is_empty() {
                                "none".to_owned()
                            } else {
                                given.join(" and ")
                            }
                        ),
                    ));
                }
            };
            let here = step_place(name);
            let affine = if let Some(scale) = &s.scale {
                let line = self.line(scale);
                let bad = || {
                    self.fail(
                        line,
                        format!("{here}: takes a number (uniform) or 3 numbers (x, y, z)"),
                    )
                };
                let as_number = |v: &toml::Value| match v {
                    toml::Value::Integer(i) => Some(*i as f64),
                    toml::Value::Float(f) => Some(*f),
                    _ => None,
                };
                let factors = match scale.get_ref() {
                    toml::Value::Array(a) if a.len() == 3 => {
                        let f: Option<Vec<f64>> = a.iter().map(as_number).collect();
                        let f = f.ok_or_else(bad)?;
                        DVec3::new(f[0], f[1], f[2])
                    }
                    v => DVec3::splat(as_number(v).ok_or_else(bad)?),
                };
                if !factors.is_finite() {
                    return Err(self.fail(line, format!("{here}: the factors must be finite")));
                }
                DAffine3::from_scale(factors)
            } else if let Some(rotate) = &s.rotate {
                let r = rotate.get_ref();
                let axis = self.point(&r.axis, &format!("{here}, axis"))?;
                let degrees = self.number(&r.degrees, &format!("{here}, degrees"))?;
                let Some(axis) = dvec(axis).try_normalize() else {
                    return Err(self.fail(
                        self.line(&r.axis),
                        format!("{here}, axis: must not be zero"),
                    ));
                };
                DAffine3::from_axis_angle(axis, degrees.to_radians())
            } else if let Some(translate) = &s.translate {
                DAffine3::from_translation(dvec(self.point(translate, &here)?))
            } else if let Some(matrix) = &s.matrix {
                let rows = matrix.get_ref();
                if rows.len() != 3 {
                    return Err(self.fail(
                        self.line(matrix),
                        format!(
                            "{here}: {} rows given; it takes 3 rows of 4 numbers ([m00, m01, \
                             m02, tx], ...; the fourth row of the 4x4 matrix is 0 0 0 1)",
                            rows.len()
                        ),
                    ));
                }
                let mut m = [[0.0; 4]; 3];
                for (r, (row, out)) in rows.iter().zip(&mut m).enumerate() {
                    *out = self.numbers(
                        row,
                        &format!("{here}, row {}", r + 1),
                        ["m0", "m1", "m2", "translation"],
                    )?;
                }
                DAffine3::from_mat3_translation(
                    DMat3::from_cols(
                        DVec3::new(m[0][0], m[1][0], m[2][0]),
                        DVec3::new(m[0][1], m[1][1], m[2][1]),
                        DVec3::new(m[0][2], m[1][2], m[2][2]),
                    ),
                    DVec3::new(m[0][3], m[1][3], m[2][3]),
                )
            } else {
                unreachable!("one step kind was checked to be given")
            };
            if let Err(e) = geom::Transform::try_from_glam(affine) {
                return Err(self.fail(line, format!("{here}: {}", why_refused(affine, e))));
            }
            total = affine * total;
        }
        geom::Transform::try_from_glam(total)
            .map(Some)
            .map_err(|e| {
                self.fail(
                    self.line(steps),
                    format!("{place}, transform: {}", why_refused(total, e)),
                )
            })
    }
}

/// Why [`geom::Transform::try_from_glam`] refused `a`, in the scene author's terms: its
/// steps' numbers are finite, so a non-finite entry is an overflow of their composition;
/// and a "singular" matrix is one of a zero (or parallel) axis, a scale too small to carry
/// rays into, or scales too far apart for f64 to invert.
fn why_refused(a: glam::DAffine3, e: TransformError) -> String {
    if e == TransformError::NonFinite {
        return format!(
            "the steps compose to numbers beyond f64's range (±{}): the transform overflows",
            short_number(f64::MAX)
        );
    }
    let m = a.matrix3;
    // The length of each axis' image: the scale along it (without overflowing).
    let scales = [m.x_axis, m.y_axis, m.z_axis].map(|c| c.x.hypot(c.y).hypot(c.z));
    let largest = scales.iter().copied().fold(0.0, f64::max);
    let smallest = scales.iter().copied().fold(f64::INFINITY, f64::min);
    // Local-space rays square coordinates times the inverse's entries (about 1/scale): the
    // core refuses inverse entries above 2^495.
    let least_scale = f64::powi(2.0, -495);
    if smallest == 0.0 || !(smallest < largest * 1e-150 || smallest < least_scale) {
        e.reason().to_owned()
    } else if smallest < least_scale {
        format!(
            "the transform shrinks space too far for f64 (a scale of {}; below about {} the \
             rays carried into the object overflow)",
            short_number(smallest),
            short_number(least_scale)
        )
    } else {
        format!(
            "the transform's scales are too far apart for f64 to invert ({} against {}): \
             its inverse overflows",
            short_number(largest),
            short_number(smallest)
        )
    }
}
