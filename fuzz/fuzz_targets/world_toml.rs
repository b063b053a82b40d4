//! Lecture scenes (`model = "phong"`): `parse_world_toml` on the input, read as if it were
//! `fuzz/assets/scene.toml` (so `file = "tiny.obj"` is a mesh), then, when it reads, a tiny
//! render in every number format with the scene's own structure.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = cardray_fuzz::text(data) else {
        return;
    };
    if cardray_fuzz::may_leave_folder(text) {
        return;
    }
    let path = cardray_fuzz::scene_folder().join("scene.toml");
    if let Ok(file) = cardray_host::scene_file::parse_world_toml(&path, text) {
        cardray_fuzz::render_world(&file);
    }
});
