//! Reading a lecture scene's tables into a [`WorldFile`], checking every key on the way: the
//! lecture's own methods of the shared TOML [`Reader`].

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use cardray::shapes::{Extent, FillRule};
use cardray::{Vec3, whitted};
use toml::Spanned;

use super::locate::{Item, WorldLines};
use super::schema::{
    CameraTable, Document, LightTable, MaterialTable, ObjectTable, PLACES, RenderTable,
};
use super::{
    DEFAULT_AOV, DEFAULT_DEPTH, DEFAULT_FOV, DEFAULT_LIGHT_SAMPLES, DEFAULT_MAX_DEPTH,
    DEFAULT_SAMPLES, DEFAULT_SHININESS, DEFAULT_SIZE, DEFAULT_THRESHOLD, MeshFile, NamedMaterial,
    ObjectSpec, ShapeSpec, WorldFile,
};
use crate::accel::Choice;
use crate::scene_file::SceneFileError;
use crate::scene_file::toml_common::{
    Model, Num, NumberRows, Numbers, Reader, last_byte, probe, toml_error,
};
use crate::shape_kinds::{SHAPE_KINDS, shape_kind};

/// Reads a lecture scene (`model = "phong"`; see `docs/scene-format.md`). `path` is used in
/// messages only.
///
/// The world and the file's settings are checked (as [`whitted::Renderer::new`] checks them, in
/// `f64`) before it is returned; every error the file causes names its line.
pub fn parse_world_toml(path: &Path, text: &str) -> Result<WorldFile, SceneFileError> {
    if probe(path, text)? == Model::Classic {
        return Err(SceneFileError::new(
            path,
            None,
            "not a lecture scene: a lecture scene starts with model = \"phong\"",
        ));
    }
    let doc: Document = toml::from_str(text).map_err(|e| toml_error(path, text, e, &PLACES))?;
    let r = Reader::new(path, text);
    let mut lines = WorldLines::default();

    let ambient = match &doc.ambient {
        Some(a) => {
            lines.ambient = Some(r.line(a));
            r.colour(a, "ambient")?
        }
        None => Vec3::new(0.0, 0.0, 0.0),
    };
    let background = match &doc.background {
        Some(b) => {
            lines.background = Some(r.line(b));
            r.colour(b, "background")?
        }
        None => Vec3::new(0.0, 0.0, 0.0),
    };
    let mut accel = Choice::Auto;
    let settings = r.render(doc.render.as_ref(), &mut lines, &mut accel)?;
    let camera = r.camera(doc.camera.as_ref(), &mut lines)?;

    let mut materials: Vec<NamedMaterial> = Vec::with_capacity(doc.material.len());
    // Each material's index by name: objects name theirs, and 10^4 of each must not take
    // 10^8 comparisons.
    let mut names: HashMap<String, usize> = HashMap::with_capacity(doc.material.len());
    for (i, table) in doc.material.iter().enumerate() {
        let (m, item) = r.material(i, table)?;
        if let Some(&first) = names.get(&m.name) {
            return Err(r.fail(
                item.field("name"),
                format!(
                    "material {}, name: `{}` is already the name of material {} (line {})",
                    i + 1,
                    m.name,
                    first + 1,
                    lines.materials[first].line
                ),
            ));
        }
        names.insert(m.name.clone(), i);
        materials.push(m);
        lines.materials.push(item);
    }

    let mut lights = Vec::with_capacity(doc.light.len());
    for (i, table) in doc.light.iter().enumerate() {
        let (light, item) = r.light(i, table)?;
        lights.push(light);
        lines.lights.push(item);
    }

    let mut objects = Vec::with_capacity(doc.object.len());
    let mut vertex_arrays = Vec::new();
    let mut meshes = Meshes::default();
    for (i, table) in doc.object.iter().enumerate() {
        let known = Materials {
            all: &materials,
            names: &names,
        };
        let (object, item) = r.object(i, table, known, &mut vertex_arrays, &mut meshes)?;
        objects.push(object);
        lines.objects.push(item);
    }

    let file = WorldFile {
        path: path.to_path_buf(),
        settings,
        accel,
        camera,
        ambient,
        background,
        materials,
        lights,
        objects,
        vertex_arrays,
        meshes: meshes.files,
        lines,
    }
    .checked()?;
    if file.objects.is_empty() {
        return Err(r.fail(
            r.line_at(last_byte(text)..text.len()),
            "the scene has no [[object]]: it would render as the background alone (is the \
             file cut short?)"
                .to_owned(),
        ));
    }
    Ok(file)
}

/// The file's materials, and each one's index by name.
#[derive(Clone, Copy)]
struct Materials<'m> {
    all: &'m [NamedMaterial],
    names: &'m HashMap<String, usize>,
}

/// The meshes read so far, and which OBJ file (and smoothing) each came from, so a file
/// two objects use is read once.
#[derive(Default)]
struct Meshes {
    files: Vec<MeshFile>,
    index: HashMap<(PathBuf, bool), usize>,
}

impl Reader<'_> {
    /// The number `place` names, or `default` when the file does not give it.
    fn number_or(&self, v: &Option<Num>, place: &str, default: f64) -> Result<f64, SceneFileError> {
        v.as_ref().map_or(Ok(default), |v| self.number(v, place))
    }

    /// The point `key` of table `place` (which starts on `table_line`), which `what` needs.
    fn needed_point(
        &self,
        v: &Option<Numbers>,
        place: &str,
        key: &str,
        what: &str,
        table_line: u32,
    ) -> Result<Vec3<f64>, SceneFileError> {
        match v {
            Some(v) => self.point(v, &format!("{place}, {key}")),
            None => Err(self.fail(
                table_line,
                format!("{place}: {what} needs {key} = [x, y, z]"),
            )),
        }
    }

    /// Refuses the first key (in file order) that `kind` does not take.
    pub(super) fn only(
        &self,
        place: &str,
        what: &str,
        present: &[(&str, Option<u32>)],
        allowed: &[&str],
    ) -> Result<(), SceneFileError> {
        let stray = present
            .iter()
            .filter_map(|(k, l)| l.map(|l| (l, *k)))
            .filter(|(_, k)| !allowed.contains(k))
            .min();
        match stray {
            Some((line, key)) => {
                let takes = if allowed.is_empty() {
                    "no other keys".to_owned()
                } else {
                    allowed.join(", ")
                };
                Err(self.fail(
                    line,
                    format!("{place}, {key}: {what} has no {key} (it takes {takes})"),
                ))
            }
            None => Ok(()),
        }
    }

    fn render(
        &self,
        render: Option<&RenderTable>,
        lines: &mut WorldLines,
        accel: &mut Choice,
    ) -> Result<whitted::Settings, SceneFileError> {
        let mut settings = whitted::Settings::new(DEFAULT_SIZE, DEFAULT_SIZE);
        settings.depth = DEFAULT_DEPTH;
        let Some(t) = render else {
            return Ok(settings);
        };
        if let Some((w, h)) = self.picture_size(&t.size, &t.width, &t.height)? {
            (settings.width, settings.height) = (*w.get_ref(), *h.get_ref());
            lines.width = Some(self.line(w));
            lines.height = Some(self.line(h));
        }
        if let Some(d) = &t.depth {
            settings.depth = *d.get_ref();
            lines.depth = Some(self.line(d));
        }
        if let Some(s) = &t.seed {
            settings.seed = *s.get_ref();
        }
        if let Some(a) = &t.accel {
            let name = a.get_ref().as_str();
            *accel = Choice::from_name(name).ok_or_else(|| {
                self.fail(
                    self.line(a),
                    format!(
                        "render, accel: unknown acceleration structure `{name}`, expected one \
                         of {}",
                        Choice::NAMES.map(|n| format!("\"{n}\"")).join(", ")
                    ),
                )
            })?;
        }
        lines.sampling = t.sampling.as_ref().map(|s| self.line(s));
        lines.samples = t.samples.as_ref().map(|s| self.line(s));
        lines.threshold = t.threshold.as_ref().map(|s| self.line(s));
        lines.max_depth = t.max_depth.as_ref().map(|s| self.line(s));
        let kind = t.sampling.as_ref().map(|s| s.get_ref().as_str());
        let present = [
            ("samples", lines.samples),
            ("threshold", lines.threshold),
            ("max_depth", lines.max_depth),
        ];
        let sampling_only = |kind: &str, allowed: &[&str]| {
            self.only(
                "render",
                &format!("sampling = \"{kind}\""),
                &present,
                allowed,
            )
        };
        settings.sampling = match kind {
            None => {
                if let Some((key, Some(line))) = present.iter().find(|(_, l)| l.is_some()) {
                    return Err(self.fail(
                        *line,
                        format!(
                            "render, {key}: give a sampling (\"regular\", \"jittered\" or \
                             \"adaptive\") for {key} to apply to; without one each pixel gets \
                             one ray through its centre"
                        ),
                    ));
                }
                whitted::Sampling::Centre
            }
            Some("centre" | "center") => {
                sampling_only("centre", &[])?;
                whitted::Sampling::Centre
            }
            Some(k @ ("regular" | "jittered")) => {
                sampling_only(k, &["samples"])?;
                let n = t.samples.as_ref().map_or(DEFAULT_SAMPLES, |s| *s.get_ref());
                if k == "regular" {
                    whitted::Sampling::Regular { n }
                } else {
                    whitted::Sampling::Jittered { n }
                }
            }
            Some("adaptive") => {
                sampling_only("adaptive", &["threshold", "max_depth"])?;
                let threshold =
                    self.number_or(&t.threshold, "render, threshold", DEFAULT_THRESHOLD)?;
                let max_depth = t
                    .max_depth
                    .as_ref()
                    .map_or(DEFAULT_MAX_DEPTH, |d| *d.get_ref());
                whitted::Sampling::Adaptive {
                    threshold,
                    max_depth,
                }
            }
            Some(other) => {
                let line = lines.sampling.unwrap_or(1);
                return Err(self.fail(
                    line,
                    format!(
                        "render, sampling: unknown sampling `{other}`, expected one of \
                         \"centre\", \"regular\", \"jittered\", \"adaptive\""
                    ),
                ));
            }
        };
        Ok(settings)
    }

    fn camera(
        &self,
        table: Option<&Spanned<CameraTable>>,
        lines: &mut WorldLines,
    ) -> Result<whitted::Camera<f64>, SceneFileError> {
        let Some(table) = table else {
            return Ok(whitted::Camera::Minray {
                aov_degrees: DEFAULT_AOV,
            });
        };
        let c = table.get_ref();
        let mut item = Item {
            line: self.line(table),
            keys: Vec::new(),
        };
        let mut key = |name: &'static str, line: Option<u32>| {
            if let Some(l) = line {
                item.keys.push((name, l));
            }
            line
        };
        let present = [
            ("kind", key("kind", c.kind.as_ref().map(|v| self.line(v)))),
            ("aov", key("aov", c.aov.as_ref().map(|v| self.line(v)))),
            ("eye", key("eye", c.eye.as_ref().map(|v| self.line(v)))),
            (
                "target",
                key("target", c.target.as_ref().map(|v| self.line(v))),
            ),
            ("up", key("up", c.up.as_ref().map(|v| self.line(v)))),
            ("fov", key("fov", c.fov.as_ref().map(|v| self.line(v)))),
            (
                "aperture",
                key("aperture", c.aperture.as_ref().map(|v| self.line(v))),
            ),
            (
                "focus_distance",
                key(
                    "focus_distance",
                    c.focus_distance.as_ref().map(|v| self.line(v)),
                ),
            ),
        ];
        let kind = c.kind.as_ref().map_or("look-at", |k| k.get_ref().as_str());
        let camera = match kind {
            "minray" => {
                self.only("camera", "a minray camera", &present, &["kind", "aov"])?;
                let aov_degrees = self.number_or(&c.aov, "camera, aov", DEFAULT_AOV)?;
                whitted::Camera::Minray { aov_degrees }
            }
            "look-at" => {
                self.only(
                    "camera",
                    "a look-at camera",
                    &present,
                    &[
                        "kind",
                        "eye",
                        "target",
                        "up",
                        "fov",
                        "aperture",
                        "focus_distance",
                    ],
                )?;
                let required = |v: &Option<Numbers>, key: &str| {
                    self.needed_point(v, "camera", key, "a look-at camera", item.line)
                };
                let eye = required(&c.eye, "eye")?;
                let target = required(&c.target, "target")?;
                let up = match &c.up {
                    Some(u) => self.point(u, "camera, up")?,
                    None => Vec3::new(0.0, 0.0, 1.0),
                };
                let optional = |v: &Option<Num>, key: &str, default: f64| {
                    self.number_or(v, &format!("camera, {key}"), default)
                };
                let vfov_degrees = optional(&c.fov, "fov", DEFAULT_FOV)?;
                let aperture = optional(&c.aperture, "aperture", 0.0)?;
                let focus_distance =
                    optional(&c.focus_distance, "focus_distance", (target - eye).length())?;
                whitted::Camera::LookAt(whitted::LookAt {
                    eye,
                    target,
                    up,
                    vfov_degrees,
                    aperture,
                    focus_distance,
                })
            }
            other => {
                return Err(self.fail(
                    item.field("kind"),
                    format!(
                        "camera, kind: unknown camera `{other}`, expected \"look-at\" or \
                         \"minray\""
                    ),
                ));
            }
        };
        lines.camera = Some(item);
        Ok(camera)
    }

    fn material(
        &self,
        i: usize,
        table: &Spanned<MaterialTable>,
    ) -> Result<(NamedMaterial, Item), SceneFileError> {
        let m = table.get_ref();
        let name = m.name.get_ref().clone();
        let place = format!("material {} (`{name}`)", i + 1);
        let mut item = Item {
            line: self.line(table),
            keys: vec![("name", self.line(&m.name))],
        };
        if name.is_empty() {
            return Err(self.fail(
                item.field("name"),
                format!("material {}, name: must not be empty", i + 1),
            ));
        }
        let mut weight = |v: &Option<Num>, key: &'static str, default: f64| match v {
            Some(v) => {
                item.keys.push((key, self.line(v)));
                self.number(v, &format!("{place}, {key}"))
            }
            None => Ok(default),
        };
        let ambient = weight(&m.ambient, "ambient", 1.0)?;
        let diffuse = weight(&m.diffuse, "diffuse", 1.0)?;
        let specular = weight(&m.specular, "specular", 0.0)?;
        let reflection = weight(&m.reflection, "reflection", 0.0)?;
        let transmission = weight(&m.transmission, "transmission", 0.0)?;
        let refractive_index = weight(&m.ior, "ior", 1.0)?;
        let colour = match &m.colour {
            Some(c) => {
                item.keys.push(("colour", self.line(c)));
                self.colour(c, &format!("{place}, colour"))?
            }
            None => Vec3::new(1.0, 1.0, 1.0),
        };
        let shininess = match &m.shininess {
            Some(s) => {
                item.keys.push(("shininess", self.line(s)));
                *s.get_ref()
            }
            None => DEFAULT_SHININESS,
        };
        let material = whitted::Material {
            colour,
            ambient,
            diffuse,
            specular,
            shininess,
            reflection,
            transmission,
            refractive_index,
        };
        Ok((NamedMaterial { name, material }, item))
    }

    fn light(
        &self,
        i: usize,
        table: &Spanned<LightTable>,
    ) -> Result<(whitted::Light<f64>, Item), SceneFileError> {
        let t = table.get_ref();
        let kind = t.kind.get_ref().as_str();
        let mut item = Item {
            line: self.line(table),
            keys: vec![("kind", self.line(&t.kind))],
        };
        let known = ["point", "directional", "sphere", "rectangle"];
        if !known.contains(&kind) {
            return Err(self.fail(
                item.field("kind"),
                format!(
                    "light {}, kind: unknown light `{kind}`, expected one of \"point\", \
                     \"directional\", \"sphere\", \"rectangle\"",
                    i + 1
                ),
            ));
        }
        let place = format!("light {} ({kind})", i + 1);
        let numbers = [
            ("colour", &t.colour),
            ("position", &t.position),
            ("direction", &t.direction),
            ("centre", &t.centre),
            ("corner", &t.corner),
            ("edge_u", &t.edge_u),
            ("edge_v", &t.edge_v),
        ];
        for (key, v) in numbers {
            if let Some(v) = v {
                item.keys.push((key, self.line(v)));
            }
        }
        for (key, v) in [("intensity", &t.intensity), ("radius", &t.radius)] {
            if let Some(v) = v {
                item.keys.push((key, self.line(v)));
            }
        }
        if let Some(s) = &t.samples {
            item.keys.push(("samples", self.line(s)));
        }
        let present: Vec<(&str, Option<u32>)> = [
            "colour",
            "intensity",
            "position",
            "direction",
            "centre",
            "radius",
            "corner",
            "edge_u",
            "edge_v",
            "samples",
        ]
        .iter()
        .map(|k| (*k, item.key(k)))
        .collect();
        let allowed: &[&str] = match kind {
            "point" => &["colour", "intensity", "position"],
            "directional" => &["colour", "intensity", "direction"],
            "sphere" => &["colour", "intensity", "centre", "radius", "samples"],
            _ => &[
                "colour",
                "intensity",
                "corner",
                "edge_u",
                "edge_v",
                "samples",
            ],
        };
        let what = format!("a {kind} light");
        self.only(&place, &what, &present, allowed)?;

        let required =
            |v: &Option<Numbers>, key: &str| self.needed_point(v, &place, key, &what, item.line);
        let intensity = self.number_or(&t.intensity, &format!("{place}, intensity"), 1.0)?;
        let colour = match &t.colour {
            Some(c) => self.colour(c, &format!("{place}, colour"))?,
            None => Vec3::new(1.0, 1.0, 1.0),
        } * intensity;
        let samples = t
            .samples
            .as_ref()
            .map_or(DEFAULT_LIGHT_SAMPLES, |s| *s.get_ref());
        let light = match kind {
            "point" => whitted::Light::Point {
                position: required(&t.position, "position")?,
                colour,
            },
            "directional" => whitted::Light::Directional {
                direction: required(&t.direction, "direction")?,
                colour,
            },
            "sphere" => whitted::Light::Sphere {
                centre: required(&t.centre, "centre")?,
                radius: match &t.radius {
                    Some(r) => self.number(r, &format!("{place}, radius"))?,
                    None => {
                        return Err(
                            self.fail(item.line, format!("{place}: a sphere light needs radius"))
                        );
                    }
                },
                colour,
                samples,
            },
            _ => whitted::Light::Rectangle {
                corner: required(&t.corner, "corner")?,
                edge_u: required(&t.edge_u, "edge_u")?,
                edge_v: required(&t.edge_v, "edge_v")?,
                colour,
                samples,
            },
        };
        Ok((light, item))
    }

    fn object(
        &self,
        i: usize,
        table: &Spanned<ObjectTable>,
        materials: Materials<'_>,
        vertex_arrays: &mut Vec<Vec<Vec3<f64>>>,
        meshes: &mut Meshes,
    ) -> Result<(ObjectSpec<f64>, Item), SceneFileError> {
        let t = table.get_ref();
        let kind = t.shape.get_ref().as_str();
        let mut item = Item {
            line: self.line(table),
            keys: vec![
                ("shape", self.line(&t.shape)),
                ("material", self.line(&t.material)),
            ],
        };
        let Some(known) = shape_kind(kind) else {
            return Err(self.fail(
                item.field("shape"),
                format!(
                    "object {}, shape: unknown shape `{kind}`, expected one of {}",
                    i + 1,
                    SHAPE_KINDS.map(|k| format!("\"{}\"", k.name)).join(", ")
                ),
            ));
        };
        let place = format!("object {} ({kind})", i + 1);
        let spans: [(&'static str, Option<Range<usize>>); 12] = [
            ("centre", t.centre.as_ref().map(Spanned::span)),
            ("radius", t.radius.as_ref().map(Spanned::span)),
            ("point", t.point.as_ref().map(Spanned::span)),
            ("normal", t.normal.as_ref().map(Spanned::span)),
            ("capped", t.capped.as_ref().map(Spanned::span)),
            ("min", t.min.as_ref().map(Spanned::span)),
            ("max", t.max.as_ref().map(Spanned::span)),
            ("vertices", t.vertices.as_ref().map(Spanned::span)),
            ("normals", t.normals.as_ref().map(Spanned::span)),
            ("rule", t.rule.as_ref().map(Spanned::span)),
            ("file", t.file.as_ref().map(Spanned::span)),
            ("smooth", t.smooth.as_ref().map(Spanned::span)),
        ];
        for (key, span) in &spans {
            if let Some(span) = span {
                item.keys.push((key, self.line_at(span.clone())));
            }
        }
        if let Some(tr) = &t.transform {
            item.keys.push(("transform", self.line(tr)));
        }
        let present: Vec<(&str, Option<u32>)> =
            spans.iter().map(|(k, _)| (*k, item.key(k))).collect();
        let what = format!("a {kind}");
        self.only(&place, &what, &present, known.keys)?;

        let material = {
            let name = t.material.get_ref();
            match materials.names.get(name) {
                Some(&m) => m,
                None => {
                    let known = if materials.all.is_empty() {
                        "the file defines no [[material]]".to_owned()
                    } else {
                        // A file of thousands of materials gets a line, not a page.
                        const LISTED: usize = 12;
                        let all = materials.all;
                        let listed: Vec<String> = all
                            .iter()
                            .take(LISTED)
                            .map(|m| format!("`{}`", m.name))
                            .collect();
                        let more = match all.len().saturating_sub(LISTED) {
                            0 => String::new(),
                            n => format!(" and {n} more"),
                        };
                        format!("the file's materials are {}{more}", listed.join(", "))
                    };
                    return Err(self.fail(
                        item.field("material"),
                        format!("{place}, material: no material is named `{name}`; {known}"),
                    ));
                }
            }
        };
        let point = |v: &Option<Numbers>, key: &str, default: Option<Vec3<f64>>| match (v, default)
        {
            (None, Some(d)) => Ok(d),
            (v, _) => self.needed_point(v, &place, key, &what, item.line),
        };
        let radius = self.number_or(&t.radius, &format!("{place}, radius"), 1.0)?;
        let extent = match &t.capped {
            None => Extent::Infinite,
            Some(c) => {
                let [z_min, z_max] =
                    self.numbers(c, &format!("{place}, capped"), ["z_min", "z_max"])?;
                Extent::Capped { z_min, z_max }
            }
        };
        let origin = Vec3::new(0.0, 0.0, 0.0);
        let shape = match kind {
            "sphere" => ShapeSpec::Sphere {
                centre: point(&t.centre, "centre", Some(origin))?,
                radius,
            },
            "plane" => ShapeSpec::Plane {
                point: point(&t.point, "point", Some(origin))?,
                normal: point(&t.normal, "normal", None)?,
            },
            "cylinder" => ShapeSpec::Cylinder { radius, extent },
            "cone" => ShapeSpec::Cone { extent },
            "box" => ShapeSpec::Box {
                min: point(&t.min, "min", None)?,
                max: point(&t.max, "max", None)?,
            },
            "triangle" => {
                let three = |v: &NumberRows, key: &str| -> Result<[Vec3<f64>; 3], SceneFileError> {
                    let p = self.points(v, &format!("{place}, {key}"))?;
                    <[Vec3<f64>; 3]>::try_from(p).map_err(|p| {
                        self.fail(
                            self.line(v),
                            format!(
                                "{place}, {key}: {} points given; a triangle takes 3",
                                p.len()
                            ),
                        )
                    })
                };
                let vertices = match &t.vertices {
                    Some(v) => three(v, "vertices")?,
                    None => {
                        return Err(self.fail(
                            item.line,
                            format!("{place}: a triangle needs vertices = [[x, y, z], x 3]"),
                        ));
                    }
                };
                let normals = t
                    .normals
                    .as_ref()
                    .map(|n| three(n, "normals"))
                    .transpose()?;
                ShapeSpec::Triangle { vertices, normals }
            }
            "polygon" => {
                let vertices = match &t.vertices {
                    Some(v) => self.points(v, &format!("{place}, vertices"))?,
                    None => {
                        return Err(self.fail(
                            item.line,
                            format!("{place}: a polygon needs vertices = [[x, y, z], ...]"),
                        ));
                    }
                };
                let rule = match t.rule.as_ref().map(|r| r.get_ref().as_str()) {
                    None | Some("nonzero") => FillRule::NonZero,
                    Some("evenodd") => FillRule::EvenOdd,
                    Some("convex") => FillRule::Convex,
                    Some(other) => {
                        return Err(self.fail(
                            item.field("rule"),
                            format!(
                                "{place}, rule: unknown rule `{other}`, expected \"nonzero\" \
                                 (winding number), \"evenodd\" (crossings) or \"convex\" \
                                 (half-planes)"
                            ),
                        ));
                    }
                };
                vertex_arrays.push(vertices);
                ShapeSpec::Polygon {
                    vertices: vertex_arrays.len() - 1,
                    rule,
                }
            }
            "mesh" => {
                let Some(file) = &t.file else {
                    return Err(self.fail(
                        item.line,
                        format!("{place}: a mesh needs file = \"...\" (a Wavefront OBJ file)"),
                    ));
                };
                let smooth = t.smooth.as_ref().is_some_and(|s| *s.get_ref());
                ShapeSpec::Mesh {
                    mesh: self.mesh(file, smooth, &place, meshes)?,
                }
            }
            other => unreachable!("`{other}` is in SHAPE_KINDS but has no reader"),
        };
        let transform = match &t.transform {
            Some(steps) => self.transform(steps, &place)?,
            None => None,
        };
        Ok((
            ObjectSpec {
                shape,
                transform,
                material,
            },
            item,
        ))
    }
}

impl Reader<'_> {
    /// The index in `meshes` of the OBJ file `file` names (relative to the scene's
    /// folder), read now unless an earlier object read it with the same smoothing.
    fn mesh(
        &self,
        file: &Spanned<String>,
        smooth: bool,
        place: &str,
        meshes: &mut Meshes,
    ) -> Result<usize, SceneFileError> {
        let obj = self
            .path
            .parent()
            .unwrap_or(Path::new(""))
            .join(file.get_ref());
        let key = (
            std::fs::canonicalize(&obj).unwrap_or_else(|_| obj.clone()),
            smooth,
        );
        if let Some(&k) = meshes.index.get(&key) {
            return Ok(k);
        }
        let mesh = crate::obj::load(&obj, smooth)
            .map_err(|e| self.fail(self.line(file), format!("{place}, file: {e}")))?;
        meshes.files.push(mesh);
        meshes.index.insert(key, meshes.files.len() - 1);
        Ok(meshes.files.len() - 1)
    }
}
