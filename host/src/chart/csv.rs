//! The chart's table: one CSV line per configuration.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use cardray::minray;

use super::{Row, sampling_name};

/// The CSV's columns, in order.
pub const CSV_COLUMNS: [&str; 24] = [
    "scene",
    "label",
    "reference",
    "real",
    "maths",
    "sampling",
    "rays_per_pixel",
    "depth",
    "variant",
    "width",
    "height",
    "psnr_db",
    "mean_abs_error",
    "max_abs_error",
    "share_off_by_more_than_2",
    "host_ns_per_pixel",
    "m0_instructions_per_pixel",
    "m4f_instructions_per_pixel",
    "m7_instructions_per_pixel",
    "pareto_host",
    "pareto_m0",
    "pareto_m4f",
    "pareto_m7",
    "note",
];

/// The CSV: a header line of [`CSV_COLUMNS`] and one line per row. Missing figures are
/// empty fields; an infinite PSNR (identical pictures) is `inf`.
pub fn csv(scene: &str, variant: Option<minray::Variant>, repeats: u32, rows: &[Row]) -> String {
    let mut out = CSV_COLUMNS.join(",");
    out.push('\n');
    let opt =
        |v: Option<f64>, digits: usize| v.map_or_else(String::new, |v| format!("{v:.digits$}"));
    for r in rows {
        let c = &r.config;
        let e = r.error;
        let psnr = e.map_or_else(String::new, |e| {
            if e.psnr_db.is_infinite() {
                "inf".to_owned()
            } else {
                format!("{:.2}", e.psnr_db)
            }
        });
        let mut note = r.note.clone();
        if r.cost[0].is_some() {
            if !note.is_empty() {
                note.push_str("; ");
            }
            let _ = write!(note, "host cost: median of {repeats}");
        }
        let fields = [
            quote(scene),
            quote(&c.label(variant.is_some())),
            c.reference.to_string(),
            c.format.name().to_owned(),
            c.maths.name().to_owned(),
            sampling_name(c.sampling),
            if r.rays_per_pixel > 0.0 {
                format!("{:.2}", r.rays_per_pixel)
            } else {
                String::new()
            },
            c.depth.to_string(),
            variant.map_or_else(String::new, |v| v.name().to_owned()),
            r.width.to_string(),
            r.height.to_string(),
            psnr,
            e.map_or_else(String::new, |e| format!("{:.5}", e.mean_abs)),
            e.map_or_else(String::new, |e| e.max_abs.to_string()),
            e.map_or_else(String::new, |e| {
                format!("{:.6}", e.share_off_by_more_than_2)
            }),
            opt(r.cost[0], 1),
            opt(r.cost[1], 1),
            opt(r.cost[2], 1),
            opt(r.cost[3], 1),
            r.pareto[0].to_string(),
            r.pareto[1].to_string(),
            r.pareto[2].to_string(),
            r.pareto[3].to_string(),
            quote(&note),
        ];
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

/// The columns of instructions a pixel, in the order of the board costs (`Cost::ALL[1..]`).
pub const INSTRUCTION_COLUMNS: [&str; 3] = [
    "m0_instructions_per_pixel",
    "m4f_instructions_per_pixel",
    "m7_instructions_per_pixel",
];

/// Instructions a pixel by configuration label, from the CSV of an earlier `cardray chart
/// --qemu` run of `scene` at `size` (`--instructions-from`). QEMU's counts are exact and do
/// not depend on the machine, so a chart can be drawn again with new host timings without
/// an hour of emulation, as long as the firmware is the same. An error names the file and
/// the line.
pub fn read_instructions(
    path: &Path,
    scene: &str,
    size: (u32, u32),
) -> Result<HashMap<String, [Option<f64>; 3]>, String> {
    let shown = path.display();
    let mut reader = ::csv::Reader::from_path(path).map_err(|e| format!("{shown}: {e}"))?;
    let headers = reader
        .headers()
        .map_err(|e| format!("{shown}: line 1: {e}"))?
        .clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{shown}: line 1: no column `{name}` (not a chart's CSV?)"))
    };
    let (scene_at, label_at, width_at, height_at) = (
        column("scene")?,
        column("label")?,
        column("width")?,
        column("height")?,
    );
    let counts_at = INSTRUCTION_COLUMNS.map(column);
    let mut found = HashMap::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            format!("{shown}: line {line}: {e}")
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let field = |at: usize| record.get(at).unwrap_or("");
        if field(scene_at) != scene {
            return Err(format!(
                "{shown}: line {line}: a chart of `{}`, not `{scene}`",
                field(scene_at)
            ));
        }
        let (width, height) = (field(width_at), field(height_at));
        if width != size.0.to_string() || height != size.1.to_string() {
            return Err(format!(
                "{shown}: line {line}: {width} x {height} pixels, not {} x {} (give the same --size)",
                size.0, size.1
            ));
        }
        let mut counts = [None; 3];
        for (slot, (at, name)) in counts
            .iter_mut()
            .zip(counts_at.iter().zip(INSTRUCTION_COLUMNS))
        {
            let text = field(*at.as_ref().map_err(Clone::clone)?);
            if text.is_empty() {
                continue;
            }
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => *slot = Some(v),
                _ => {
                    return Err(format!(
                        "{shown}: line {line}: {name} `{text}` is not a positive number"
                    ));
                }
            }
        }
        found.insert(field(label_at).to_owned(), counts);
    }
    if found.is_empty() {
        return Err(format!("{shown}: no rows"));
    }
    Ok(found)
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{Config, ImageError};
    use crate::formats::{Format, Maths};
    use cardray::{Rgb8, whitted};

    fn written(text: &str) -> tempfile::NamedTempFile {
        use std::io::Write as _;
        let mut file = tempfile::NamedTempFile::new().expect("a temporary file");
        file.write_all(text.as_bytes()).expect("written");
        file
    }

    const HEADER: &str = "scene,label,width,height,m0_instructions_per_pixel,\
m4f_instructions_per_pixel,m7_instructions_per_pixel,note\n";

    #[test]
    fn instructions_are_read_back_by_label() {
        let file = written(&format!(
            "{HEADER}a.toml,f64 exact 1,64,40,400504.4,164725.6,7436.4,x\n\
             a.toml,Q16 fast 1,64,40,109749.0,54203.6,,\"host cost: median of 5\"\n"
        ));
        let found = read_instructions(file.path(), "a.toml", (64, 40)).expect("read");
        assert_eq!(
            found["f64 exact 1"],
            [Some(400_504.4), Some(164_725.6), Some(7436.4)]
        );
        assert_eq!(found["Q16 fast 1"], [Some(109_749.0), Some(54_203.6), None]);
    }

    #[test]
    fn another_scene_size_or_a_bad_count_names_the_line() {
        let file = written(&format!(
            "{HEADER}a.toml,f64 exact 1,64,40,1.0,2.0,3.0,\nb.toml,f64 exact 2x2,64,40,1,2,3,\n"
        ));
        let why = read_instructions(file.path(), "a.toml", (64, 40)).expect_err("refused");
        assert!(why.contains("line 3") && why.contains("`b.toml`"), "{why}");
        let why = read_instructions(file.path(), "a.toml", (32, 20)).expect_err("refused");
        assert!(why.contains("line 2") && why.contains("64 x 40"), "{why}");
        let bad = written(&format!("{HEADER}a.toml,f64 exact 1,64,40,many,2.0,3.0,\n"));
        let why = read_instructions(bad.path(), "a.toml", (64, 40)).expect_err("refused");
        assert!(why.contains("line 2") && why.contains("`many`"), "{why}");
        let other = written("scene,label\na.toml,x\n");
        let why = read_instructions(other.path(), "a.toml", (64, 40)).expect_err("refused");
        assert!(why.contains("line 1") && why.contains("width"), "{why}");
    }

    #[test]
    fn identical_pictures_are_inf_db_in_the_csv() {
        let a = vec![Rgb8::new(1, 2, 3), Rgb8::new(200, 100, 0)];
        let e = ImageError::of(&a, &a);
        // And the CSV says `inf`, not `NaN` or a huge number.
        let row = Row {
            config: Config {
                format: Format::F64,
                maths: Maths::Exact,
                depth: 3,
                sampling: whitted::Sampling::Centre,
                reference: true,
            },
            width: 2,
            height: 1,
            rays_per_pixel: 1.0,
            error: Some(e),
            cost: [Some(10.0), None, None, None],
            pareto: [true, false, false, false],
            note: String::new(),
        };
        let text = csv("s.h", Some(minray::Variant::Listing), 3, &[row]);
        let line = text.lines().nth(1).unwrap();
        assert!(line.contains(",inf,"), "{line}");
    }

    #[test]
    fn csv_has_the_documented_columns_in_every_line() {
        let text = csv(
            "minray.h",
            Some(minray::Variant::Card),
            5,
            &[Row {
                config: Config {
                    format: Format::Q16_16,
                    maths: Maths::Fast,
                    depth: 2,
                    sampling: whitted::Sampling::Centre,
                    reference: false,
                },
                width: 8,
                height: 8,
                rays_per_pixel: 0.0,
                error: None,
                cost: [None; 4],
                pareto: [false; 4],
                note: "skipped: sphere 4: distances up to 181 fit Q16.16, \"too far\"".to_owned(),
            }],
        );
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), CSV_COLUMNS.join(","));
        let line = lines.next().unwrap();
        assert!(
            line.starts_with("minray.h,Q16 fast d2,false,Q16.16,fast,1,,2,card,8,8,,,,,,,,"),
            "{line}"
        );
        // The note is quoted (it holds a comma and quotes): split respecting quotes.
        let fields = split_csv(line);
        assert_eq!(fields.len(), CSV_COLUMNS.len(), "{fields:?}");
        assert_eq!(
            fields[CSV_COLUMNS.len() - 1],
            "skipped: sphere 4: distances up to 181 fit Q16.16, \"too far\""
        );
        assert!(lines.next().is_none());
    }

    fn split_csv(line: &str) -> Vec<String> {
        let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
        let mut chars = line.chars().peekable();
        while let Some(ch) = chars.next() {
            match ch {
                '"' if quoted && chars.peek() == Some(&'"') => {
                    field.push('"');
                    chars.next();
                }
                '"' => quoted = !quoted,
                ',' if !quoted => fields.push(std::mem::take(&mut field)),
                _ => field.push(ch),
            }
        }
        fields.push(field);
        fields
    }
}
