//! Fuzz target: the PLY reader. A mesh comes back with finite vertices and valid indices, or an
//! error located inside the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use paleomech_engine::geometry::parse_ply;

fuzz_target!(|data: &[u8]| {
    paleomech_fuzz::check_mesh_result(data, parse_ply(data));
});
