//! minray contest headers (`.h`): `parse_minray_header` on the input, then, when it reads,
//! a tiny render in every number format.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(text) = cardray_fuzz::text(data) else {
        return;
    };
    if let Ok(file) = cardray_host::scene_file::parse_minray_header(Path::new("fuzz.h"), text) {
        cardray_fuzz::render_minray(&file);
    }
});
