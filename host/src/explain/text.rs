//! The text form of an [`Explanation`]: the ray tree indented two columns a level, every
//! line at most [`WIDTH`] columns (long lines wrap, deep trees stop indenting at
//! [`MAX_INDENT`]), numbers to six significant digits; the last line is
//! `pixel (X, Y) = R G B`. `docs/explain.md` says what each line means.

use std::fmt::Write as _;

use super::Explanation;
use super::tree::{LightShare, Ray, Test, V3};

/// The widest line.
pub(super) const WIDTH: usize = 80;

/// Rays nested deeper than this many columns are indented no further.
const MAX_INDENT: usize = 36;

/// How many sample colours are listed before "... more".
const LISTED_SAMPLES: usize = 16;

pub(super) fn render(e: &Explanation) -> String {
    let mut out = Out::default();
    out.line(0, &format!("{}, pixel ({}, {})", e.scene, e.x, e.y));
    out.line(0, &format!("{}: {}", e.model, e.settings));
    out.line(0, &format!("path: {}", e.path));
    if e.samples.len() > 1 {
        out.line(
            0,
            &format!(
                "camera sample {} of {} (0 to {}):",
                e.sample,
                e.samples.len(),
                e.samples.len() - 1
            ),
        );
    }
    let names = Names(e);
    out.ray(&names, &e.tree, 0);
    if e.samples.len() > 1 {
        out.line(0, &format!("the pixel's {} samples:", e.samples.len()));
        for (k, c) in e.samples.iter().enumerate().take(LISTED_SAMPLES) {
            out.line(2, &format!("sample {k}: {}", vec3(*c)));
        }
        if e.samples.len() > LISTED_SAMPLES {
            out.line(
                2,
                &format!("... {} more (see --json)", e.samples.len() - LISTED_SAMPLES),
            );
        }
        out.line(0, &format!("average {}", vec3(e.colour)));
    }
    let [r, g, b] = e.pixel;
    out.line(
        0,
        &format!("x 255, rounded to even, clamped to 0..255: {r} {g} {b}"),
    );
    out.line(0, &format!("pixel ({}, {}) = {r} {g} {b}", e.x, e.y));
    out.text
}

/// Object and light names of one explanation.
struct Names<'e>(&'e Explanation);

impl Names<'_> {
    fn object(&self, i: usize) -> String {
        self.0
            .objects
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("object {}", i + 1))
    }

    /// The object's name without its note in parentheses (`sphere 3`).
    fn short(&self, i: usize) -> String {
        let name = self.object(i);
        match name.split_once(" (") {
            Some((short, _)) => short.to_owned(),
            None => name,
        }
    }

    fn light(&self, share: &LightShare) -> String {
        match self.0.model {
            "minray" => format!("light {}", self.short(share.light)),
            _ => self
                .0
                .lights
                .get(share.light)
                .cloned()
                .unwrap_or_else(|| format!("light {}", share.light + 1)),
        }
    }
}

#[derive(Default)]
struct Out {
    text: String,
}

impl Out {
    /// Writes `text` indented by `indent` columns (at most [`MAX_INDENT`]), wrapped at
    /// spaces to [`WIDTH`] columns, continuation lines four columns further in.
    fn line(&mut self, indent: usize, text: &str) {
        let indent = indent.min(MAX_INDENT);
        let mut current = " ".repeat(indent);
        let mut empty = true;
        for word in text.split(' ') {
            if !empty && current.len() + 1 + word.len() > WIDTH {
                self.text.push_str(current.trim_end());
                self.text.push('\n');
                current = " ".repeat(indent + 4);
                empty = true;
            }
            if !empty {
                current.push(' ');
            }
            current.push_str(word);
            empty = false;
        }
        self.text.push_str(current.trim_end());
        self.text.push('\n');
    }

    fn ray(&mut self, names: &Names<'_>, ray: &Ray, indent: usize) {
        let what = if ray.kind == "shadow" {
            "shadow ray".to_owned()
        } else {
            format!("{} ray, depth {}", ray.kind, ray.depth)
        };
        self.line(
            indent,
            &format!("{what}: from {} along {}", vec3(ray.origin), vec3(ray.dir)),
        );
        let inner = indent + 2;
        for test in &ray.tests {
            self.line(inner, &test_line(names, test));
        }
        match ray.nearest {
            Some(n) => self.line(
                inner,
                &format!("nearest: {} at t = {}", names.object(n.object), num(n.t)),
            ),
            // The lecture's shadow rays stop at the first blocker: no nearest to show.
            None if ray.kind != "shadow" => {
                self.line(inner, "nearest: nothing");
            }
            None => {}
        }
        if let Some(c) = ray.missed {
            let what = if names.0.model == "minray" {
                "ambient"
            } else {
                "background"
            };
            self.line(inner, &format!("missed: the {what} colour {}", vec3(c)));
        }
        if let Some(g) = ray.glow {
            self.line(
                inner,
                &format!(
                    "a light (kd = ks = kt = 0): its glow kl * colour = {}",
                    vec3(g)
                ),
            );
        }
        if let Some(hit) = &ray.hit {
            let turned = if hit.flipped {
                ", flipped to face the ray"
            } else {
                ""
            };
            let mut text = format!(
                "hit {}, normal {}{turned}",
                vec3(hit.point),
                vec3(hit.normal)
            );
            if let (Some(cos), Some(eta)) = (hit.cos, hit.eta) {
                let _ = write!(text, "; cos = {}, eta = {}", num(cos), num(eta));
            }
            self.line(inner, &text);
        }
        if let Some(a) = ray.ambient {
            self.line(
                inner,
                &format!("ambient k_A * ambient * colour = {}", vec3(a)),
            );
        }
        for share in &ray.lights {
            self.light(names, share, inner);
        }
        if let Some(sum) = ray.light_sum {
            self.line(inner, &format!("light = ambient + lights = {}", vec3(sum)));
        }
        for term in &ray.terms {
            let weight = match (names.0.model, term.name) {
                ("minray", "glow") => "kl",
                ("minray", "diffuse") => "kd",
                ("minray", "reflected") => "ks",
                ("minray", "refracted") => "kt",
                (_, "reflected") => "reflection",
                (_, "refracted") => "transmission",
                _ => "k",
            };
            if term.name == "glow" && term.weight == 0.0 {
                continue; // not a light: kl = 0 adds nothing
            }
            let what = match term.name {
                "diffuse" => "light x colour ",
                "glow" => "colour ",
                _ => "",
            };
            let value = [0, 1, 2].map(|i| term.weight * term.value[i]);
            let tir = term.name == "refracted" && ray.total_internal_reflection;
            let note = match (tir, names.0.model) {
                (true, "minray") => ": total internal reflection, no refracted ray",
                (true, _) => ": total internal reflection, so along the reflection",
                _ => "",
            };
            self.line(
                inner,
                &format!(
                    "{} {weight} {} x {what}{} = {}{note}",
                    term.name,
                    num(term.weight),
                    vec3(term.value),
                    vec3(value)
                ),
            );
            if let Some(child) = &term.ray {
                self.ray(names, child, inner + 2);
            }
        }
        if ray.out_of_depth {
            self.line(inner, "no level left: no reflected or refracted ray");
        }
        if let Some(c) = ray.colour {
            self.line(inner, &format!("colour {}", vec3(c)));
        }
    }

    fn light(&mut self, names: &Names<'_>, share: &LightShare, indent: usize) {
        let name = names.light(share);
        if let Some(e) = share.e {
            // minray: one shadow ray, made only when e > 0.
            if share.samples.is_empty() {
                self.line(
                    indent,
                    &format!("{name}: kl N.L = {}: faces away, no shadow ray", num(e)),
                );
                return;
            }
            self.line(indent, &format!("{name}: kl N.L = {}", num(e)));
        } else {
            let n = share.samples.len();
            let of = if n == 1 {
                String::new()
            } else {
                format!(", {n} samples")
            };
            self.line(indent, &format!("{name}{of}:"));
        }
        let many = share.samples.len() > 1;
        for (k, sample) in share.samples.iter().enumerate() {
            let inner = indent + 2;
            if many || share.e.is_none() {
                let dist = sample
                    .dist
                    .map_or(String::new(), |d| format!(" at {}", num(d)));
                let facing = if sample.facing {
                    ""
                } else {
                    ": faces away, no shadow ray"
                };
                let label = if many {
                    format!("sample {k}: ")
                } else {
                    String::new()
                };
                self.line(
                    inner,
                    &format!("{label}toward {}{dist}{facing}", vec3(sample.dir)),
                );
            }
            if let Some(shadow) = &sample.shadow {
                self.ray(
                    names,
                    shadow,
                    inner + 2 * usize::from(many || share.e.is_none()),
                );
            }
            if !sample.facing {
                continue;
            }
            let verdict = match (sample.lit, sample.blocker) {
                (true, _) => "lit".to_owned(),
                (false, Some(b)) => format!("shadowed by {}", names.object(b)),
                (false, None) => {
                    "not lit: the light is not the shadow ray's nearest hit".to_owned()
                }
            };
            match &sample.phong {
                Some(p) => self.line(
                    inner,
                    &format!(
                        "{verdict}: k_D (N.L) colour = {} (N.L = {}), k_S (R.E)^n = {} \
                         (R.E = {})",
                        vec3(p.diffuse),
                        num(p.n_dot_l),
                        num(p.highlight),
                        num(p.r_dot_e)
                    ),
                ),
                None => self.line(inner, &verdict),
            }
        }
        let what = match (share.e, share.samples.len()) {
            (Some(_), _) => "e x light colour",
            (None, 1) => "light colour x that",
            (None, _) => "light colour x the samples' average",
        };
        self.line(
            indent + 2,
            &format!("adds {what} = {}", vec3(share.received)),
        );
    }
}

fn test_line(names: &Names<'_>, test: &Test) -> String {
    let name = names.short(test.object);
    let Some(r) = test.roots else {
        return match (test.result, test.t) {
            ("nearest", Some(t)) => format!("{name}: hit at t = {}, the nearest so far", num(t)),
            ("culled", _) => format!("{name}: culled (its bounding box is missed)"),
            _ => format!("{name}: miss"),
        };
    };
    let verdict = match test.result {
        "nearest" => "nearest so far",
        "sky" => "counted as a hit (the listing's sky), nearest so far",
        "farther" => "not nearer",
        "behind" => "fails the epsilon test",
        _ => "miss",
    };
    if !r.real {
        // The "no root" constant stands in for the square root: b - c and b + c.
        return format!("{name}: no real root, far {}: {verdict}", num(r.far));
    }
    let taken = if r.near_taken { "near" } else { "far" };
    format!(
        "{name}: roots {}, {}: {taken} taken, {verdict}",
        num(r.near),
        num(r.far)
    )
}

/// `(x, y, z)` to six significant digits.
fn vec3(v: V3) -> String {
    format!("({}, {}, {})", num(v[0]), num(v[1]), num(v[2]))
}

/// A number to six significant digits: `0.35355`, `9995.1`, `1e+31`, `-2.5e-7`.
pub(super) fn num(value: f64) -> String {
    if value == 0.0 {
        return "0".to_owned();
    }
    if !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs();
    if (1e-4..1e6).contains(&magnitude) {
        let digits = magnitude.log10().floor() as i32 + 1;
        let decimals = (6 - digits).max(0) as usize;
        let text = format!("{value:.decimals$}");
        if text.contains('.') {
            return text.trim_end_matches('0').trim_end_matches('.').to_owned();
        }
        return text;
    }
    let text = format!("{value:.5e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exponent}")
        }
        None => text,
    }
}
