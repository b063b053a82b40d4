//! The chart's picture: error against cost on log axes, a panel per cost measure.

use std::fmt;

use super::{Cost, Row};
use crate::formats::{Format, Maths};

/// Registers the embedded font under plotters' default family, once.
pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        use plotters::style::FontStyle;
        // DejaVu Sans is a valid font; a failure would only leave the text out.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Panel size in pixels.
const PANEL: (u32, u32) = (820, 680);
/// Width of the one panel of a chart without emulated measures.
const SINGLE_PANEL_WIDTH: u32 = 1500;
/// Height of the title band.
const TITLE: u32 = 108;

fn format_colour(format: Format) -> plotters::style::RGBColor {
    use plotters::style::RGBColor;
    match format {
        Format::F64 => RGBColor(31, 88, 180),
        Format::F32 => RGBColor(30, 150, 60),
        Format::Q32_32 => RGBColor(230, 130, 0),
        Format::Q16_16 => RGBColor(200, 30, 40),
    }
}

/// Draws the chart, one panel per cost measure, error against cost on log axes, and
/// returns it as a PNG file's bytes (the caller writes it with the CSV, both or neither).
pub fn draw_chart(
    title: &str,
    minray: bool,
    rows: &[Row],
    qemu_note: Option<&str>,
) -> Result<Vec<u8>, String> {
    use plotters::prelude::*;
    register_font();
    // A panel per cost measure that has figures; the others are named in the title band.
    let measured: Vec<(usize, Cost)> = Cost::ALL
        .into_iter()
        .enumerate()
        .filter(|&(c, cost)| cost == Cost::HostNs || rows.iter().any(|r| r.cost[c].is_some()))
        .collect();
    let panel_width = if measured.len() == 1 {
        SINGLE_PANEL_WIDTH
    } else {
        PANEL.0
    };
    let (w, h) = (panel_width * measured.len() as u32, PANEL.1 + TITLE);
    let mut buffer = vec![255_u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(txt)?;
        let (top, body) = root.split_vertically(TITLE);
        top.draw(&Text::new(
            title.to_owned(),
            (20, 8),
            ("sans-serif", 26).into_font().style(FontStyle::Bold),
        ))
        .map_err(txt)?;
        for (line, text) in [
            "colour: number format (f64 blue, f32 green, Q32.32 orange, Q16.16 red); \
             circle: exact maths, triangle: fast maths",
            "black line and rings: the Pareto front (nothing is both cheaper and more \
             accurate); points on the grey bottom line equal the reference",
        ]
        .into_iter()
        .enumerate()
        {
            top.draw(&Text::new(
                text.to_owned(),
                (20, 40 + 20 * line as i32),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(txt)?;
        }
        let missing: Vec<&str> = Cost::ALL
            .iter()
            .filter(|cost| !measured.iter().any(|(_, m)| m == *cost))
            .map(|cost| cost.name())
            .collect();
        if !missing.is_empty() {
            top.draw(&Text::new(
                format!(
                    "{} instructions per pixel not measured: {}",
                    missing.join(", "),
                    qemu_note.unwrap_or("the firmware is not built for these formats")
                ),
                (20, 80),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(txt)?;
        }
        let panels = body.split_evenly((1, measured.len()));
        for (panel, &(c, cost)) in panels.iter().zip(&measured) {
            draw_panel(panel, c, cost, minray, rows, qemu_note)?;
        }
        root.present().map_err(txt)?;
    }
    let image = image::RgbImage::from_raw(w, h, buffer).ok_or("chart buffer size")?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(png)
}

/// An axis number without needless digits: `0.001`, `2.5`, `300`, `12k`, `3.4M`.
pub(crate) fn compact(v: f64) -> String {
    let a = v.abs();
    if a >= 1e6 {
        format!("{}M", trim(v / 1e6))
    } else if a >= 1e4 {
        format!("{}k", trim(v / 1e3))
    } else {
        trim(v)
    }
}

/// `v` with at most three significant digits, trailing zeros removed.
fn trim(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// A box in pixels: top-left and bottom-right corners.
type LabelBox = ((i32, i32), (i32, i32));

/// Font size of point labels.
const LABEL_SIZE: u32 = 13;

/// The offset from its point (at pixel `centre`) of a label that overlaps nothing in
/// `placed`, trying positions around the point nearest first, and records its box. When
/// every position overlaps, the one overlapping least wins.
fn place_label(
    placed: &mut Vec<LabelBox>,
    centre: (i32, i32),
    label: &str,
    area: LabelBox,
) -> (i32, i32) {
    // DejaVu Sans at 13 px: about 7 px a character, 13 px high.
    let (w, h) = (7 * label.chars().count() as i32, 14);
    let mut candidates = Vec::new();
    for ring in 0..4 {
        let d = 4 + 9 * ring;
        for (dx, dy) in [
            (8 + d, -h / 2 - d),
            (8 + d, -h / 2 + d),
            (-w - 8 - d, -h / 2 - d),
            (-w - 8 - d, -h / 2 + d),
            (-w / 2, -h - 6 - d),
            (-w / 2, 6 + d),
        ] {
            candidates.push((dx, dy));
        }
    }
    let overlap = |a: LabelBox, b: LabelBox| {
        let x = (a.1.0.min(b.1.0) - a.0.0.max(b.0.0)).max(0);
        let y = (a.1.1.min(b.1.1) - a.0.1.max(b.0.1)).max(0);
        x * y
    };
    let rect = |(dx, dy): (i32, i32)| {
        let x = centre.0 + dx;
        let y = centre.1 + dy;
        ((x, y), (x + w, y + h))
    };
    let cost = |offset: (i32, i32)| {
        let r = rect(offset);
        let outside = (area.0.0 - r.0.0).max(0)
            + (r.1.0 - area.1.0).max(0)
            + (area.0.1 - r.0.1).max(0)
            + (r.1.1 - area.1.1).max(0);
        placed.iter().map(|&p| overlap(r, p)).sum::<i32>() + 50 * outside
    };
    let best = candidates
        .iter()
        .copied()
        .find(|&c| cost(c) == 0)
        .unwrap_or_else(|| {
            candidates
                .iter()
                .copied()
                .min_by_key(|&c| cost(c))
                .unwrap_or((8, -h / 2))
        });
    placed.push(rect(best));
    best
}

/// A plotting error as text.
fn txt<E: fmt::Display>(e: E) -> String {
    e.to_string()
}

type Area<'a> =
    plotters::drawing::DrawingArea<plotters::prelude::BitMapBackend<'a>, plotters::coord::Shift>;

fn draw_panel(
    panel: &Area<'_>,
    c: usize,
    cost: Cost,
    minray: bool,
    rows: &[Row],
    qemu_note: Option<&str>,
) -> Result<(), String> {
    use plotters::prelude::*;
    let points: Vec<(&Row, f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((r, r.cost[c]?, r.plotted_error()?)))
        .collect();
    if points.is_empty() {
        let why = match cost {
            Cost::HostNs => "nothing rendered".to_owned(),
            _ => format!(
                "not measured: {}",
                qemu_note.unwrap_or("the firmware supports none of these formats")
            ),
        };
        panel
            .draw(&Text::new(
                cost.axis().to_owned(),
                (30, 30),
                ("sans-serif", 20).into_font(),
            ))
            .map_err(txt)?;
        panel
            .draw(&Text::new(why, (30, 70), ("sans-serif", 16).into_font()))
            .map_err(txt)?;
        return Ok(());
    }
    // Identical pictures (error 0) sit on a floor line below the least non-zero error.
    let least = points
        .iter()
        .map(|p| p.2)
        .filter(|&e| e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if least.is_finite() { least / 4.0 } else { 1e-3 };
    let most = points.iter().map(|p| p.2).fold(floor, f64::max);
    let (lo, hi) = points.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), p| {
        (lo.min(p.1), hi.max(p.1))
    });
    let x_range = (lo / 1.6)..(hi * 2.6);
    let y_range = (floor / 2.0)..(most * 3.0);
    let mut chart = ChartBuilder::on(panel)
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .caption(cost.axis(), ("sans-serif", 20))
        .build_cartesian_2d(x_range.log_scale(), y_range.log_scale())
        .map_err(txt)?;
    chart
        .configure_mesh()
        .x_desc(cost.axis())
        .y_desc("mean abs channel error vs reference (levels of 255)")
        .x_labels(6)
        .y_labels(8)
        .x_label_formatter(&|v| compact(*v))
        .y_label_formatter(&|v| compact(*v))
        .light_line_style(RGBColor(238, 238, 238))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(txt)?;
    let y = |e: f64| if e > 0.0 { e } else { floor };
    chart
        .draw_series(LineSeries::new(
            [(lo / 1.6, floor), (hi * 2.6, floor)],
            RGBColor(170, 170, 170).stroke_width(1),
        ))
        .map_err(txt)?;
    let mut front: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0.pareto[c])
        .map(|p| (p.1, y(p.2)))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    // A staircase: what the cheapest configuration up to each cost achieves.
    let mut steps = Vec::new();
    for (i, &(x, e)) in front.iter().enumerate() {
        if i > 0 {
            steps.push((x, front[i - 1].1));
        }
        steps.push((x, e));
    }
    chart
        .draw_series(LineSeries::new(steps, BLACK.stroke_width(2)))
        .map_err(txt)?;
    for &(x, e) in &front {
        chart
            .draw_series(std::iter::once(Circle::new(
                (x, e),
                10,
                BLACK.stroke_width(2),
            )))
            .map_err(txt)?;
    }
    // Labels are placed one by one where they cover no point and no earlier label.
    let area = chart.plotting_area().get_pixel_range();
    let area = ((area.0.start, area.1.start), (area.0.end, area.1.end));
    let mut placed: Vec<LabelBox> = points
        .iter()
        .map(|&(_, x, e)| {
            let (px, py) = chart.backend_coord(&(x, y(e)));
            ((px - 7, py - 7), (px + 7, py + 7))
        })
        .collect();
    for &(row, x, e) in &points {
        let colour = format_colour(row.config.format);
        let at = (x, y(e));
        match row.config.maths {
            Maths::Exact => {
                chart
                    .draw_series(std::iter::once(Circle::new(at, 6, colour.filled())))
                    .map_err(txt)?;
            }
            Maths::Fast => {
                chart
                    .draw_series(std::iter::once(TriangleMarker::new(at, 8, colour.filled())))
                    .map_err(txt)?;
            }
        }
        let label = row.config.label(minray);
        let centre = chart.backend_coord(&at);
        let offset = place_label(&mut placed, centre, &label, area);
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(at)
                    + Text::new(
                        label,
                        offset,
                        ("sans-serif", LABEL_SIZE).into_font().color(&colour),
                    ),
            ))
            .map_err(txt)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{Config, ImageError};
    use cardray::whitted;

    #[test]
    fn axis_numbers_are_compact() {
        assert_eq!(compact(0.001), "0.001");
        assert_eq!(compact(0.000_123_4), "0.000123");
        assert_eq!(compact(2.5), "2.5");
        assert_eq!(compact(300.0), "300");
        assert_eq!(compact(4000.0), "4000");
        assert_eq!(compact(12_000.0), "12k");
        assert_eq!(compact(3_400_000.0), "3.4M");
    }

    #[test]
    fn chart_png_has_a_panel_per_measured_cost_and_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("chart.png");
        let rows: Vec<Row> = [(Format::F64, 100.0, 0.0), (Format::Q16_16, 50.0, 1.5)]
            .iter()
            .map(|&(format, ns, err)| Row {
                config: Config {
                    format,
                    maths: Maths::Exact,
                    depth: 3,
                    sampling: whitted::Sampling::Centre,
                    reference: format == Format::F64,
                },
                width: 4,
                height: 4,
                rays_per_pixel: 1.0,
                error: Some(ImageError {
                    psnr_db: if err == 0.0 { f64::INFINITY } else { 30.0 },
                    mean_abs: err,
                    max_abs: 3,
                    share_off_by_more_than_2: 0.1,
                }),
                cost: [Some(ns), Some(ns * 10.0), None, None],
                pareto: [true, true, false, false],
                note: String::new(),
            })
            .collect();
        let png = draw_chart("test", true, &rows, Some("not measured")).unwrap();
        crate::output::write_atomically(&path, &png).unwrap();
        let image = image::open(&path).unwrap().to_rgb8();
        // Host and M0 have figures, the M4F and M7 none: two panels, those two named in the title.
        assert_eq!(image.dimensions(), (PANEL.0 * 2, PANEL.1 + TITLE));
        // Text was drawn: the title band is not blank.
        let dark = (0..600)
            .flat_map(|x| (0..TITLE).map(move |y| (x, y)))
            .filter(|&(x, y)| image.get_pixel(x, y).0[0] < 100)
            .count();
        assert!(dark > 100, "{dark}");
    }
}
