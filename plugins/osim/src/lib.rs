//! OpenSim interoperability for Paleomech: import `.osim` (OpenSim 4.x) into the engine's
//! [`Model`](paleomech_engine::model::Model), export models back as OpenSim 4.6 documents, and read
//! and write `.mot`/`.sto` motions.
//!
//! Imported models use [`WrapMode::OpenSim`](paleomech_engine::paths::WrapMode) so that
//! path lengths and moment arms reproduce OpenSim's.

pub mod error;
pub mod export;
pub mod import;
pub mod motion;
pub mod report;
pub mod scene_io;
mod xml;

use std::collections::BTreeMap;
use std::fmt::Write as _;

pub use error::{ImportWarning, OsimError, WarningKind};
pub use export::export_osim;
pub use import::{ImportReport, import_osim, import_osim_str, import_osim_with_search_paths};
pub use motion::{
    Motion, MotionError, StorageTable, format_sto, read_motion, read_motion_str, read_storage_str,
    storage_text, write_sto,
};
pub use report::describe_import_verbose;
pub use scene_io::OsimSceneIo;

/// A human-readable summary of an import for `paleomech inspect`: counts of bodies, joints,
/// coordinates, muscles, wrap surfaces, couplers and actuators, then the skipped elements grouped
/// by kind and tag (count, first line and path) and the missing meshes.
pub fn describe_import(report: &ImportReport) -> String {
    let m = &report.model;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "model '{}': {} bodies, {} joints, {} coordinates, {} muscles, {} wrap surfaces, {} couplers, {} coordinate actuators",
        m.name,
        m.bodies.len(),
        m.joints.len(),
        m.coordinates.len(),
        m.muscles.len(),
        m.wrap_surfaces.len(),
        m.couplers.len(),
        m.actuators.len()
    );
    if report.warnings.is_empty() {
        s.push_str("unsupported elements: none\n");
        return s;
    }
    let mut groups: BTreeMap<(WarningKind, &str), Vec<&ImportWarning>> = BTreeMap::new();
    for w in &report.warnings {
        groups.entry((w.kind, w.tag.as_str())).or_default().push(w);
    }
    for (kind, title) in [
        (WarningKind::Unsupported, "unsupported elements (ignored)"),
        (WarningKind::NotImported, "known elements not imported"),
        (WarningKind::MissingMesh, "missing meshes"),
        (WarningKind::Note, "notes"),
    ] {
        let items: Vec<_> = groups.iter().filter(|((k, _), _)| *k == kind).collect();
        if items.is_empty() {
            if kind == WarningKind::Unsupported {
                let _ = writeln!(s, "{title}: none");
            }
            continue;
        }
        let _ = writeln!(s, "{title}:");
        for ((_, t), ws) in items {
            let first = ws[0];
            if kind == WarningKind::MissingMesh || kind == WarningKind::Note || ws.len() == 1 {
                for w in ws {
                    let _ = writeln!(s, "  line {}: {}: {}", w.line, w.element, w.message);
                }
            } else {
                let _ = writeln!(
                    s,
                    "  <{t}> x{} (first at line {}: {})",
                    ws.len(),
                    first.line,
                    first.element
                );
            }
        }
    }
    s
}
