//! What an `.rrd` file holds, independent of how the data was chunked: per (entity, static or
//! timepoint, component) the number and a hash of the values logged there. Two recordings of
//! the same content have equal digests whether each value was logged by its own `log` call or
//! sent in columns; row ids and chunk boundaries are ignored. Shared by the `columns` test and
//! the `rrd_digest` example.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::io::BufReader;
use std::path::Path;

use re_sdk::external::arrow::array::Array as _;
use re_sdk::log::{Chunk, LogMsg};

/// (entity, `static` or `timeline=value,…`, `archetype/component`) → (instance count, hash of
/// the values) of every row logged there, sorted.
pub type Digest = BTreeMap<(String, String, String), Vec<(usize, u64)>>;

/// The digest of `path` and its number of chunks.
pub fn digest(path: &Path) -> Result<(Digest, usize), Box<dyn std::error::Error>> {
    let file = std::fs::File::open(path)?;
    let mut lines = Digest::new();
    let mut chunks = 0;
    for msg in re_log_encoding::DecoderApp::decode_lazy(BufReader::new(file)) {
        let LogMsg::ArrowMsg(_, arrow) = msg? else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(&arrow)?;
        chunks += 1;
        let mut timelines: Vec<_> = chunk.timelines().iter().collect();
        timelines.sort_by_key(|(name, _)| name.as_str());
        for d in chunk.component_descriptors() {
            let Some(list) = chunk.components().get_array(d.component) else {
                continue;
            };
            for row in 0..list.len() {
                if list.is_null(row) {
                    continue;
                }
                let time = if chunk.is_static() {
                    "static".to_string()
                } else {
                    timelines
                        .iter()
                        .map(|(name, col)| format!("{name}={}", col.times_raw()[row]))
                        .collect::<Vec<_>>()
                        .join(",")
                };
                let values = list.value(row);
                let mut hasher = DefaultHasher::new();
                format!("{:?} {values:?}", values.data_type()).hash(&mut hasher);
                let archetype = d.archetype.map(|a| a.to_string()).unwrap_or_default();
                lines
                    .entry((
                        chunk.entity_path().to_string(),
                        time,
                        format!("{archetype}/{}", d.component),
                    ))
                    .or_default()
                    .push((values.len(), hasher.finish()));
            }
        }
    }
    for values in lines.values_mut() {
        values.sort();
    }
    Ok((lines, chunks))
}
