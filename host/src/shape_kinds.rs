//! The one table of the lecture renderer's shape kinds: the name scene files spell, the TOML
//! keys each takes (beside `shape`, `material` and `transform`), and the `cardray-core`
//! cargo feature that compiles it in. The TOML reader, `cardray analyze` and `cardray bake`
//! all read it, so a new primitive is one row here.

/// One kind of shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShapeKind {
    /// As scene files and [`cardray::shapes::Shape::kind`] spell it.
    pub name: &'static str,
    /// The plural for reports ("boxes").
    pub plural: &'static str,
    /// The object keys this shape takes.
    pub keys: &'static [&'static str],
    /// The core feature that gates it; `None` for the always-present sphere and plane.
    pub feature: Option<&'static str>,
}

/// Every shape kind, in the order reports list them.
pub const SHAPE_KINDS: [ShapeKind; 8] = [
    ShapeKind {
        name: "sphere",
        plural: "spheres",
        keys: &["centre", "radius"],
        feature: None,
    },
    ShapeKind {
        name: "plane",
        plural: "planes",
        keys: &["point", "normal"],
        feature: None,
    },
    ShapeKind {
        name: "cylinder",
        plural: "cylinders",
        keys: &["radius", "capped"],
        feature: Some("shape-cylinder"),
    },
    ShapeKind {
        name: "cone",
        plural: "cones",
        keys: &["capped"],
        feature: Some("shape-cone"),
    },
    ShapeKind {
        name: "box",
        plural: "boxes",
        keys: &["min", "max"],
        feature: Some("shape-box"),
    },
    ShapeKind {
        name: "triangle",
        plural: "triangles",
        keys: &["vertices", "normals"],
        feature: Some("shape-triangle"),
    },
    ShapeKind {
        name: "polygon",
        plural: "polygons",
        keys: &["vertices", "rule"],
        feature: Some("shape-polygon"),
    },
    ShapeKind {
        name: "mesh",
        plural: "meshes",
        keys: &["file", "smooth"],
        feature: Some("shape-mesh"),
    },
];

/// The kind named `name`, if there is one.
pub fn shape_kind(name: &str) -> Option<&'static ShapeKind> {
    SHAPE_KINDS.iter().find(|k| k.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_match_the_core() {
        for (i, k) in SHAPE_KINDS.iter().enumerate() {
            assert_eq!(shape_kind(k.name), Some(k));
            assert!(SHAPE_KINDS[..i].iter().all(|o| o.name != k.name));
        }
        let sphere = cardray::shapes::Shape::Sphere(cardray::shapes::Sphere::new(
            cardray::Vec3::new(0.0, 0.0, 0.0),
            1.0_f64,
        ));
        assert_eq!(sphere.kind(), SHAPE_KINDS[0].name);
    }
}
