//! Fuzz target: the STL reader. A mesh comes back with finite vertices and valid indices, or an
//! error located inside the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use paleomech_engine::geometry::parse_stl;

fuzz_target!(|data: &[u8]| {
    paleomech_fuzz::check_mesh_result(data, parse_stl(data));
});
