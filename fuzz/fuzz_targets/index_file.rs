//! Fuzz target: vertex-index (selection) files. The first two bytes give the mesh's vertex count
//! (little-endian u16), the rest is the file. An accepted selection is non-empty, in range and
//! without repeats; a refused one names a line of the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use paleomech_engine::geometry::{SelectionError, parse_index_file};

fuzz_target!(|data: &[u8]| {
    let Some((head, rest)) = data.split_at_checked(2) else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let n = u16::from_le_bytes([head[0], head[1]]) as usize;
    match parse_index_file(text, n) {
        Ok(indices) => {
            assert!(!indices.is_empty());
            assert!(indices.iter().all(|&i| (i as usize) < n));
            let mut sorted = indices.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), indices.len(), "repeated index accepted");
        }
        Err(e) => {
            let lines = paleomech_fuzz::line_count(rest);
            let line = match e {
                SelectionError::BadIndex { line, .. }
                | SelectionError::OutOfRange { line, .. }
                | SelectionError::Duplicate { line, .. }
                | SelectionError::Truncated { line } => line,
                _ => 1,
            };
            assert!((1..=lines).contains(&line), "line {line} of {lines}: {e}");
        }
    }
});
