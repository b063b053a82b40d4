//! `cardray merge`'s band files: `band::read` on the input and, when it reads, the header
//! written again must read back the same, announcing exactly the pixels that were read.
#![no_main]

use cardray_host::band;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let header = band::read_header(data);
    if let Ok(read) = band::read(data) {
        assert_eq!(header.as_ref().map(|(h, _)| h), Ok(&read.header));
        assert_eq!(read.pixels.len() as u64, read.header.pixel_len());
        let text = read.header.to_text();
        let again = band::read_header(text.as_bytes()).map(|(h, _)| h);
        assert_eq!(again.as_ref(), Ok(&read.header), "{text}");
    }
});
