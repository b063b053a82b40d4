//! `shape = "mesh"`: OBJ files beside a scene, read once, errors placed in both files.

use std::path::{Path, PathBuf};

use cardray::accel::AccelKind;
use cardray::whitted;

use super::{ShapeSpec, WorldFile, parse_world_toml};
use crate::accel::Choice;
use crate::parallel::{Threads, render_pixels};
use crate::scene_file::SceneFileError;

/// A unit square at z = 0 as two triangles, facing +z.
const SQUARE: &str = "# two triangles\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";

/// A scene in `dir` whose object lines (after the head) are `objects`.
fn scene(dir: &Path, objects: &str) -> (PathBuf, String) {
    let text = format!(
        "model = \"phong\"\n\
         [render]\nsize = 8\n\
         [camera]\neye = [0, -3, 3]\ntarget = [0, 0, 0]\n\
         [[material]]\nname = \"m\"\n\
         [[light]]\nkind = \"point\"\nposition = [0, -2, 4]\n\
         {objects}"
    );
    let path = dir.join("scene.toml");
    std::fs::write(&path, &text).unwrap();
    (path, text)
}

fn read(dir: &Path, objects: &str) -> Result<WorldFile, SceneFileError> {
    let (path, text) = scene(dir, objects);
    parse_world_toml(&path, &text)
}

fn obj(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

/// The line of `scene.toml` holding `needle`.
fn line_of(dir: &Path, needle: &str) -> u32 {
    let text = std::fs::read_to_string(dir.join("scene.toml")).unwrap();
    let i = text.lines().position(|l| l.contains(needle)).unwrap();
    u32::try_from(i + 1).unwrap()
}

const MESH: &str = "[[object]]\nshape = \"mesh\"\nfile = \"m.obj\"\nmaterial = \"m\"\n";

fn render(file: &WorldFile, accel: Choice) -> Vec<cardray::Rgb8> {
    file.data::<f64>().with_world(accel, |world, report| {
        assert_eq!(report.meshes.len(), file.meshes.len());
        let renderer = whitted::Renderer::new(world, &file.settings).unwrap();
        render_pixels(&renderer, Threads::Count(1)).0
    })
}

#[test]
fn a_mesh_loads_and_renders_the_same_under_every_structure() {
    let dir = tempfile::tempdir().unwrap();
    obj(dir.path(), "m.obj", SQUARE);
    let file = read(dir.path(), MESH).unwrap();
    assert_eq!(file.meshes.len(), 1);
    assert_eq!(file.objects[0].shape, ShapeSpec::Mesh { mesh: 0 });
    assert_eq!(file.meshes[0].triangles.len(), 2);
    assert!(file.meshes[0].normals.is_empty());
    let linear = render(&file, Choice::Kind(AccelKind::None));
    let background = cardray::Rgb8::new(0, 0, 0);
    assert!(linear.iter().filter(|p| **p != background).count() > 16);
    assert_eq!(render(&file, Choice::Kind(AccelKind::Bvh)), linear);
    file.data::<f64>()
        .with_world(Choice::Kind(AccelKind::Bvh), |_, report| {
            assert_eq!(report.meshes[0].kind, AccelKind::Bvh);
            assert_eq!(report.meshes[0].primitives, 2);
        });
    // f32 too.
    file.data::<f32>().with_world(Choice::Auto, |world, _| {
        whitted::Renderer::new(world, &file.settings).unwrap();
    });
}

#[test]
fn one_obj_file_two_objects_is_read_once() {
    let dir = tempfile::tempdir().unwrap();
    obj(dir.path(), "m.obj", SQUARE);
    let two = format!(
        "{MESH}{MESH}transform = [{{ translate = [0, 0, 1] }}]\n\
         [[object]]\nshape = \"mesh\"\nfile = \"./m.obj\"\nmaterial = \"m\"\n\
         [[object]]\nshape = \"mesh\"\nfile = \"m.obj\"\nsmooth = true\nmaterial = \"m\"\n"
    );
    let file = read(dir.path(), &two).unwrap();
    // Three objects share the flat mesh; the smooth one is its own.
    assert_eq!(file.meshes.len(), 2);
    let meshes: Vec<_> = file
        .objects
        .iter()
        .map(|o| match o.shape {
            ShapeSpec::Mesh { mesh } => mesh,
            _ => panic!("not a mesh"),
        })
        .collect();
    assert_eq!(meshes, [0, 0, 0, 1]);
    assert!(file.meshes[1].smooth && file.meshes[1].normals.len() == 4);
    file.data::<f64>()
        .with_world(Choice::Auto, |_, report| assert_eq!(report.meshes.len(), 2));
}

#[test]
fn smooth_normals_come_from_the_file_or_the_faces() {
    let dir = tempfile::tempdir().unwrap();
    // A bent strip: the shared edge's vertices average the two faces' normals.
    obj(
        dir.path(),
        "m.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 1\nv 2 1 1\nf 1 2 3 4\nf 2 5 6 3\n",
    );
    let smooth = format!("{MESH}smooth = true\n");
    let file = read(dir.path(), &smooth).unwrap();
    let m = &file.meshes[0];
    assert_eq!(m.normals.len(), m.positions.len());
    let edge = m
        .positions
        .iter()
        .position(|p| *p == cardray::Vec3::new(1.0, 0.0, 0.0))
        .unwrap();
    let n = m.normals[edge];
    assert!(n.x < 0.0 && n.z > 0.0 && n.y == 0.0, "{n:?}");
    // Normals the file gives for every vertex are used as they are.
    obj(
        dir.path(),
        "n.obj",
        "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 2\nvn 0 1 1\nvn 1 0 1\nf 1//1 2//2 3//3\n",
    );
    let given = format!("{}smooth = true\n", MESH.replace("m.obj", "n.obj"));
    let file = read(dir.path(), &given).unwrap();
    assert!(
        file.meshes[0]
            .normals
            .contains(&cardray::Vec3::new(0.0, 1.0, 1.0))
    );
    render(&file, Choice::Auto);
}

#[test]
fn degenerate_triangles_are_skipped_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    obj(
        dir.path(),
        "m.obj",
        &format!("{SQUARE}v 3 3 0\nf 1 3 5\nf 2 2 4\n"),
    );
    let file = read(dir.path(), MESH).unwrap();
    assert_eq!(
        (file.meshes[0].triangles.len(), file.meshes[0].skipped),
        (2, 2)
    );
    let warnings = file
        .meshes
        .iter()
        .filter(|m| m.skipped > 0)
        .map(|m| format!("{}: {}", m.source.display(), m.skipped))
        .collect::<Vec<_>>();
    assert!(warnings[0].contains("m.obj: 2"), "{warnings:?}");
    render(&file, Choice::Auto);
}

#[test]
fn every_mesh_error_names_the_scene_line_and_the_obj_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file_line = || line_of(d, "file = ");
    let expect = |obj_text: Option<&str>, objects: &str, line: u32, words: &[&str]| {
        if let Some(t) = obj_text {
            obj(d, "m.obj", t);
        }
        let e = read(d, objects).unwrap_err();
        let text = e.to_string();
        assert_eq!(e.line, Some(line), "{text}");
        assert!(text.contains("scene.toml:"), "{text}");
        for w in words {
            assert!(text.contains(w), "`{w}` not in: {text}");
        }
    };
    // A missing file: the scene's line and the OBJ's path.
    std::fs::remove_file(d.join("m.obj")).ok();
    let missing = MESH.replace("m.obj", "gone.obj");
    scene(d, &missing);
    expect(
        None,
        &missing,
        file_line(),
        &[
            "object 1 (mesh), file: ",
            "gone.obj: cannot read the OBJ file",
        ],
    );
    scene(d, MESH);
    let l = file_line();
    expect(
        Some("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"),
        MESH,
        l,
        &["m.obj:4: face names vertex 7, but the file has 3 vertices"],
    );
    expect(
        Some("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"),
        MESH,
        l,
        &["m.obj:4: face: cannot read `x`"],
    );
    expect(
        Some("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3\n"),
        MESH,
        l,
        &["m.obj:5: a face with 2 vertices"],
    );
    expect(
        Some("v 0 0 0\nv 1 NaN 0\nv 0 1 0\nf 1 2 3\n"),
        MESH,
        l,
        &["m.obj:2: vertex 2 is not finite"],
    );
    expect(
        Some("v 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n"),
        MESH,
        l,
        &["m.obj:3: vertex 3 is not finite"],
    );
    expect(
        Some("v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n"),
        MESH,
        l,
        &["m.obj:3: cannot read `v 0 one 0`"],
    );
    expect(
        Some("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n"),
        MESH,
        l,
        &["m.obj: no usable triangle: all 1 have zero area"],
    );
    expect(Some("v 0 0 0\n"), MESH, l, &["m.obj: no faces"]);
    // Scene-side mistakes.
    let no_file = "[[object]]\nshape = \"mesh\"\nmaterial = \"m\"\n";
    scene(d, no_file);
    expect(
        None,
        no_file,
        line_of(d, "shape = \"mesh\"") - 1,
        &["object 1 (mesh): a mesh needs file"],
    );
    let stray = format!("{MESH}radius = 2\n");
    scene(d, &stray);
    expect(
        None,
        &stray,
        line_of(d, "radius"),
        &["a mesh has no radius (it takes file, smooth)"],
    );
}
