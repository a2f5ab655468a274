//! The knet record reader on arbitrary bytes: `Ok` or an error, never a panic, a hang or an
//! allocation sized by a header count.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = rild_structures::GroundMotion::parse_knet(&text, std::path::Path::new("fuzz.knet"));
});
