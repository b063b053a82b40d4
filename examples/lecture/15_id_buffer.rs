//! # 15 The ID buffer: "to accelerate the first raycast, don't raycast"
//!
//! Camera rays all start at the eye, so which object each one meets first is a
//! visibility question that rasterisation answers: draw every object into a z-buffer that
//! keeps, per pixel, the index of the nearest primitive, and each camera ray only has to
//! test that one. The core's version is exact and small:
//!
//! - **one row at a time** (a whole frame of indices would not fit a microcontroller): a
//!   caller-provided row of candidates and a per-object list of the pixels each object
//!   covers on that row;
//! - **conservative**: triangles and polygons are rasterised by their projected outline,
//!   every other shape (and anything transformed) by the screen rectangle of its padded
//!   world box, all widened by the rounding margins; planes cover everything;
//! - **exact**: the pixel's candidate (the covering object with the nearest *far* depth
//!   bound) is tested first, giving `t*`; then only the row's other objects covering the
//!   pixel whose padded box the ray enters by `t*` are tested, keeping linear search's tie
//!   rule. The picture is the same bytes as ray casting.
//!
//! The example renders each lecture scene both ways, checks the bytes are equal, and
//! prints how many object tests the camera rays made with and without the buffer (shadow
//! and secondary rays are not counted; a thin-lens camera falls back to ray casting). The
//! picture shows each scene beside its candidate map (a colour per object index, black
//! where no object can be seen). Read `core/src/whitted/id_buffer.rs` beside this.
//!
//! Run: `cargo run --release --example 15-id-buffer [SCENE...]` (default: every lecture
//! scene of `examples/scenes/`, at 160 pixels wide).

#[path = "common/mod.rs"]
mod common;

use cardray::accel::AccelKind;
use cardray::{Rgb8, whitted};
use cardray_host::accel::Choice;
use cardray_host::scene_file::{self, AnyScene};
use common::{Canvas, Res, grid, repo_root};

const WIDTH: u32 = 160;

const SCENES: [&str; 7] = [
    "cornell",
    "primitives",
    "transforms",
    "polygons",
    "dof",
    "soft-shadows",
    "whitted",
];

/// A colour per object index (golden-ratio hues), black for none.
fn id_colour(id: Option<usize>) -> Rgb8 {
    let Some(i) = id else {
        return Rgb8::new(0, 0, 0);
    };
    let h = (i as f64 * 0.618_033_988_75).fract() * 6.0;
    let x = 1.0 - (h % 2.0 - 1.0).abs();
    let (r, g, b) = match h as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        3 => (0.0, x, 1.0),
        4 => (x, 0.0, 1.0),
        _ => (1.0, 0.0, x),
    };
    common::rgbf(0.2 + 0.8 * r, 0.2 + 0.8 * g, 0.2 + 0.8 * b)
}

fn main() -> Res {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names: Vec<&str> = if args.is_empty() {
        SCENES.to_vec()
    } else {
        args.iter().map(String::as_str).collect()
    };
    let mut panels = Vec::new();
    let (mut all_cast, mut all_id) = (0_u64, 0_u64);
    for name in &names {
        let path = repo_root().join(format!("examples/scenes/{name}.toml"));
        let AnyScene::World(file) = scene_file::load_any(&path)? else {
            return Err(format!("{name}.toml is not a lecture scene").into());
        };
        let mut settings = file.settings;
        settings.height = (WIDTH * settings.height / settings.width).max(1);
        settings.width = WIDTH;
        let (w, h) = (settings.width, settings.height);
        let result =
            file.data::<f64>()
                .with_world(Choice::Kind(AccelKind::None), |world, _| -> Res<_> {
                    let renderer = whitted::Renderer::new(world, &settings)?;
                    let n = world.objects.len();
                    let mut footprints = vec![whitted::Footprint::EMPTY; n];
                    let mut entries = vec![whitted::RowEntry::EMPTY; n];
                    let mut best = vec![0; w as usize];
                    // The two renders, row by row.
                    let mut cast = Vec::new();
                    let mut row = vec![Rgb8::default(); w as usize];
                    renderer.render(
                        &mut row,
                        &mut cardray::FnSink(|_, r: &[Rgb8]| {
                            cast.extend_from_slice(r);
                            Ok::<(), std::convert::Infallible>(())
                        }),
                    )?;
                    let mut ids = Vec::new();
                    renderer.render_id_buffer(
                        &mut row,
                        &mut footprints,
                        &mut entries,
                        &mut best,
                        &mut cardray::FnSink(|_, r: &[Rgb8]| {
                            ids.extend_from_slice(r);
                            Ok::<(), std::convert::Infallible>(())
                        }),
                    )?;
                    let mut tests = |how| {
                        renderer.camera_ray_tests(how, &mut footprints, &mut entries, &mut best)
                    };
                    let t_cast = tests(whitted::FirstHit::RayCast)?;
                    let t_id = tests(whitted::FirstHit::IdBuffer)?;
                    // The candidate map.
                    let frame = renderer.id_buffer(&mut footprints)?;
                    let mut map = Canvas::new(w, h, Rgb8::new(0, 0, 0));
                    for y in 0..h {
                        let r = frame.row(y, &mut entries, &mut best)?;
                        for x in 0..w {
                            map.set(x, y, id_colour(r.candidate(x)));
                        }
                    }
                    let active = frame.is_active();
                    Ok((cast, ids, t_cast, t_id, map, n, active))
                })?;
        let (cast, ids, t_cast, t_id, map, n, active) = result;
        assert!(cast == ids, "{name}: the ID buffer changed the picture");
        let saved = 100.0 * (1.0 - t_id as f64 / t_cast.max(1) as f64);
        println!(
            "{name:>12}: {n:>2} objects, {w}x{h}, camera-ray object tests {t_cast:>8} ray-cast, \
             {t_id:>8} id-buffer ({saved:4.1} % saved{}), same bytes",
            if active { "" } else { "; thin lens: ray-cast" }
        );
        all_cast += t_cast;
        all_id += t_id;
        let picture = Canvas::from_fn(w, h, |x, y| cast[(y * w + x) as usize]);
        panels.push((picture, name.to_string()));
        panels.push((map, format!("{name} ids")));
    }
    // Panels of one size only (the scenes' aspect ratios differ): crop to the smallest.
    let ph = panels.iter().map(|(c, _)| c.height).min().unwrap_or(1);
    let cropped: Vec<(Canvas, String)> = panels
        .iter()
        .map(|(c, l)| (Canvas::from_fn(WIDTH, ph, |x, y| c.get(x, y)), l.clone()))
        .collect();
    let refs: Vec<(&Canvas, &str)> = cropped.iter().map(|(c, l)| (c, l.as_str())).collect();
    let path = grid(&refs, 4).save("15-id-buffer")?;
    println!(
        "{}: {all_cast} camera-ray object tests ray-cast, {all_id} with the ID buffer ({:.1} % saved)",
        path.display(),
        100.0 * (1.0 - all_id as f64 / all_cast.max(1) as f64)
    );
    Ok(())
}
