//! The TOML tables of a lecture scene, as serde reads them (every one refuses unknown keys).

use serde::Deserialize;
use serde::de::IgnoredAny;
use toml::Spanned;

use crate::scene_file::toml_common::{Num, NumberRows, Numbers, Places, entry_at};

pub(super) type Text = Spanned<String>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Document {
    /// Checked by `toml_common::probe`.
    #[serde(rename = "format")]
    _format: Option<IgnoredAny>,
    /// Checked by `toml_common::probe`.
    #[serde(rename = "model")]
    _model: Option<IgnoredAny>,
    pub(super) ambient: Option<Numbers>,
    pub(super) background: Option<Numbers>,
    pub(super) render: Option<RenderTable>,
    pub(super) camera: Option<Spanned<CameraTable>>,
    #[serde(default)]
    pub(super) material: Vec<Spanned<MaterialTable>>,
    #[serde(default)]
    pub(super) light: Vec<Spanned<LightTable>>,
    #[serde(default)]
    pub(super) object: Vec<Spanned<ObjectTable>>,
}

/// Only where each array-of-tables entry is, to number the one an error is in.
#[derive(Deserialize)]
struct ArraySpans {
    #[serde(default)]
    material: Vec<Spanned<IgnoredAny>>,
    #[serde(default)]
    light: Vec<Spanned<IgnoredAny>>,
    #[serde(default)]
    object: Vec<Spanned<IgnoredAny>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RenderTable {
    pub(super) size: Option<Spanned<u32>>,
    pub(super) width: Option<Spanned<u32>>,
    pub(super) height: Option<Spanned<u32>>,
    pub(super) depth: Option<Spanned<u32>>,
    pub(super) sampling: Option<Text>,
    pub(super) samples: Option<Spanned<u32>>,
    pub(super) threshold: Option<Num>,
    pub(super) max_depth: Option<Spanned<u32>>,
    pub(super) seed: Option<Spanned<u64>>,
    pub(super) accel: Option<Text>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraTable {
    pub(super) kind: Option<Text>,
    pub(super) aov: Option<Num>,
    pub(super) eye: Option<Numbers>,
    pub(super) target: Option<Numbers>,
    pub(super) up: Option<Numbers>,
    pub(super) fov: Option<Num>,
    pub(super) aperture: Option<Num>,
    pub(super) focus_distance: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialTable {
    pub(super) name: Text,
    #[serde(alias = "color")]
    pub(super) colour: Option<Numbers>,
    pub(super) ambient: Option<Num>,
    pub(super) diffuse: Option<Num>,
    pub(super) specular: Option<Num>,
    pub(super) shininess: Option<Spanned<u32>>,
    pub(super) reflection: Option<Num>,
    pub(super) transmission: Option<Num>,
    pub(super) ior: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightTable {
    pub(super) kind: Text,
    #[serde(alias = "color")]
    pub(super) colour: Option<Numbers>,
    pub(super) intensity: Option<Num>,
    pub(super) position: Option<Numbers>,
    pub(super) direction: Option<Numbers>,
    #[serde(alias = "center")]
    pub(super) centre: Option<Numbers>,
    pub(super) radius: Option<Num>,
    pub(super) corner: Option<Numbers>,
    pub(super) edge_u: Option<Numbers>,
    pub(super) edge_v: Option<Numbers>,
    pub(super) samples: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectTable {
    pub(super) shape: Text,
    pub(super) material: Text,
    pub(super) transform: Option<Spanned<Vec<Spanned<StepTable>>>>,
    #[serde(alias = "center")]
    pub(super) centre: Option<Numbers>,
    pub(super) radius: Option<Num>,
    pub(super) point: Option<Numbers>,
    pub(super) normal: Option<Numbers>,
    pub(super) capped: Option<Numbers>,
    pub(super) min: Option<Numbers>,
    pub(super) max: Option<Numbers>,
    pub(super) vertices: Option<NumberRows>,
    pub(super) normals: Option<NumberRows>,
    pub(super) rule: Option<Text>,
    pub(super) file: Option<Text>,
    pub(super) smooth: Option<Spanned<bool>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StepTable {
    pub(super) scale: Option<Spanned<toml::Value>>,
    pub(super) rotate: Option<Spanned<RotateTable>>,
    pub(super) translate: Option<Numbers>,
    pub(super) matrix: Option<NumberRows>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RotateTable {
    pub(super) axis: Numbers,
    pub(super) degrees: Num,
}

/// How errors in a lecture scene are placed: in the `[[material]]`, `[[light]]` or
/// `[[object]]` they are in, with a hint for top-level keys written below a table.
pub(super) const PLACES: Places = Places {
    arrays: &["material", "light", "object"],
    entry_number,
    top_level: &["ambient", "background", "format", "model"],
    hint: " (top-level keys such as model, ambient and background must come before the \
           first [table])",
};

/// Which `[[array]]` entry (1-based) byte `offset` is in.
fn entry_number(text: &str, array: &str, offset: usize) -> Option<usize> {
    let spans: ArraySpans = toml::from_str(text).ok()?;
    let entries = match array {
        "material" => &spans.material,
        "light" => &spans.light,
        _ => &spans.object,
    };
    entry_at(entries, offset)
}
