//! A structure file on arbitrary bytes, parsed and built (validated and assembled): `Ok` or an
//! error naming the field, never a panic, and never dense matrices past the memory budget.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(file) = ron::from_str::<rild_structures::StructureFile>(&text) {
        let _ = rild_structures::Structure::from_file(&file);
    }
});
