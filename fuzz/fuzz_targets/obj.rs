//! Wavefront OBJ meshes: `obj::parse` on the input, flat and smooth, then, when it reads,
//! the mesh as a lecture scene's one object, rendered tiny in every number format.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = cardray_fuzz::text(data) else {
        return;
    };
    for smooth in [false, true] {
        if let Ok(mesh) = cardray_host::obj::parse(Path::new("fuzz.obj"), text, smooth) {
            cardray_fuzz::render_mesh(&mesh, data.len());
        }
    }
});
