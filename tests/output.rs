//! The output discipline, as a user meets it through the `cardray` command: no output over
//! an input, symbolic links followed, permissions kept, errors that name the user's path, and
//! no temporary file left behind by a failure or a signal.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod support;
use support::{cardray, example, s, stderr};

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A lecture scene reading a mesh file beside it: `scene.toml` and `tetra.obj`.
fn scene_with_mesh(dir: &Path) -> (PathBuf, PathBuf) {
    let obj = dir.join("tetra.obj");
    std::fs::write(
        &obj,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n",
    )
    .unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        "model = \"phong\"\n[render]\nsize = 8\n[camera]\nkind = \"look-at\"\n\
         eye = [0, -5, 1]\ntarget = [0, 0, 0]\nfov = 40\n[[material]]\nname = \"m\"\n\
         colour = [1, 1, 1]\n[[light]]\nkind = \"point\"\nposition = [0, -4, 4]\n\
         colour = [1, 1, 1]\n[[object]]\nshape = \"mesh\"\nfile = \"tetra.obj\"\n\
         material = \"m\"\n",
    )
    .unwrap();
    (scene, obj)
}

#[test]
fn no_command_writes_over_a_mesh_it_reads_or_one_output_over_another() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, obj) = scene_with_mesh(dir.path());
    let before = std::fs::read(&obj).unwrap();
    let png = dir.path().join("c.png");
    let cases: [&[&str]; 3] = [
        &["bake", s(&scene), "-o", s(&obj)],
        &[
            "chart",
            s(&scene),
            "-o",
            s(&png),
            "--csv",
            s(&obj),
            "--size",
            "4",
            "--repeats",
            "1",
            "-q",
        ],
        &["accel-chart", "-o", s(&png), "--csv", s(&png), "--quick"],
    ];
    for args in cases {
        let out = cardray(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        let message = stderr(&out);
        assert!(
            message.contains("would replace it") || message.contains("is also the output"),
            "{args:?}: {message}"
        );
        assert_eq!(std::fs::read(&obj).unwrap(), before);
        assert!(!png.exists());
    }
    assert_eq!(names(dir.path()), ["scene.toml", "tetra.obj"]);
    // The scene itself renders, so the refusals were about the outputs.
    let ok = dir.path().join("ok.ppm");
    let out = cardray(&["render", s(&scene), "-o", s(&ok), "-q"]);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[cfg(unix)]
#[test]
fn an_output_symlink_is_followed_and_its_target_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let pictures = dir.path().join("pictures");
    std::fs::create_dir(&pictures).unwrap();
    let target = pictures.join("minray.png");
    std::fs::write(&target, b"an old picture").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o600)).unwrap();
    let link = dir.path().join("latest.png");
    std::os::unix::fs::symlink("pictures/minray.png", &link).unwrap();
    let out = cardray(&[
        "render",
        &example("minray.h"),
        "-o",
        s(&link),
        "--size",
        "8",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let img = image::open(&target).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (8, 8));
    let mode = std::fs::metadata(&target).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o600);
    // Nothing was left beside the link or the target.
    assert_eq!(names(dir.path()), ["latest.png", "pictures"]);
    assert_eq!(names(&pictures), ["minray.png"]);
}

#[test]
fn write_errors_name_the_users_path_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-folder").join("out.png");
    let folder = dir.path().join("folder.ppm");
    std::fs::create_dir(&folder).unwrap();
    for (output, why) in [
        (&missing, "No such file or directory"),
        (&folder, "is a directory"),
    ] {
        let out = cardray(&[
            "render",
            &example("minray.h"),
            "-o",
            s(output),
            "--size",
            "8",
        ]);
        assert_eq!(out.status.code(), Some(1));
        let message = stderr(&out);
        assert!(
            message.starts_with(&format!("cardray: {}: ", output.display())),
            "{message}"
        );
        assert!(message.contains(why), "{message}");
        assert!(!message.contains(".partial"), "{message}");
    }
    let baked = dir.path().join("no-such-folder").join("scene.rs");
    let out = cardray(&["bake", &example("minray.h"), "-o", s(&baked)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).starts_with(&format!("cardray: {}: ", baked.display())),
        "{}",
        stderr(&out)
    );
    assert!(!stderr(&out).contains(".partial"));
    assert_eq!(names(dir.path()), ["folder.ppm"]);
    assert!(names(&folder).is_empty());
}

/// Starts a render long enough to interrupt (over the cost limits, so `--yes` is needed),
/// waits until its temporary file appears, sends `signal`, and checks that the old picture
/// is untouched and nothing is left.
#[cfg(unix)]
fn interrupt(signal: &str, status: i32, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let picture = dir.path().join("cornell.png");
    std::fs::write(&picture, b"the picture from before").unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_cardray"))
        .args([
            "render",
            &example("cornell.toml"),
            "-o",
            s(&picture),
            "--size",
            "1024",
            "--samples",
            "64",
            "--threads",
            "1",
            "--yes",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !names(dir.path()).iter().any(|n| n.ends_with(".partial")) {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no temporary file appeared"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(status), "{message}");
    assert!(
        message.contains(&format!(
            "cardray: interrupted ({name}): removed the unfinished picture; {} is unchanged",
            picture.display()
        )),
        "{message}"
    );
    // `--yes` let it start: the guard said why it needed it.
    assert!(message.contains("a big render (--yes)"), "{message}");
    assert_eq!(std::fs::read(&picture).unwrap(), b"the picture from before");
    assert_eq!(names(dir.path()), ["cornell.png"]);
}

#[cfg(unix)]
#[test]
fn sigterm_during_a_render_removes_the_unfinished_picture() {
    interrupt("TERM", 143, "SIGTERM");
}

#[cfg(unix)]
#[test]
fn ctrl_c_during_a_render_removes_the_unfinished_picture() {
    interrupt("INT", 130, "SIGINT");
}
