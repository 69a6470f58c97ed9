//! Prints what an `.rrd` file holds, independent of how the data was chunked: one line per
//! (entity, static or timepoint, component) with the instance count and a hash of the values of
//! each row logged there, sorted; then (on stderr) the chunk and row counts. Two recordings of
//! the same content print the same lines (see `tests/digest`).
//!
//! `cargo run -p paleomech-rerun --example rrd_digest -- out/<scene>/recording.rrd`

use std::path::PathBuf;

#[path = "../tests/digest/mod.rs"]
mod digest;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = PathBuf::from(
        std::env::args()
            .nth(1)
            .ok_or("usage: rrd_digest FILE.rrd")?,
    );
    let (lines, chunks) = digest::digest(&path)?;
    let mut rows = 0;
    for ((entity, time, component), values) in &lines {
        rows += values.len();
        let shown: Vec<String> = values
            .iter()
            .map(|(n, h)| format!("{n}:{h:016x}"))
            .collect();
        println!("{entity} [{time}] {component} {}", shown.join(" "));
    }
    eprintln!("{}: {chunks} chunks, {rows} rows", path.display());
    Ok(())
}
