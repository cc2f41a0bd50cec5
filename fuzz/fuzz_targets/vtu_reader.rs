//! Any bytes as a .vtu for `wgsph inspect`: particles or an error naming the file, never a
//! panic or an allocation that aborts.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = wgsph::export::vtk::read_vtu_bytes(std::path::Path::new("fuzz.vtu"), data);
});
