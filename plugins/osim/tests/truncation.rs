//! Truncated OpenSim files: an `.osim` cut before its closing tag, and a `.mot`/`.sto`/CSV motion
//! cut inside a row (mid-number, mid-line) or after a whole row, are errors that name the file and
//! the line where the text ended.

use std::path::{Path, PathBuf};

use paleomech_osim::{OsimError, import_osim, import_osim_str, read_motion_str, read_storage_str};

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

fn last_line(prefix: &str) -> usize {
    1 + prefix.matches('\n').count()
}

#[test]
fn osim_cut_before_the_closing_tag_is_a_positioned_xml_error() {
    let path = repo("plugins/osim/tests/data/schema_dump_condensed.osim");
    let text = std::fs::read_to_string(&path).unwrap();
    import_osim_str(&text, &path, &[]).unwrap();
    let close = text.rfind("</OpenSimDocument>").unwrap();
    let ends: Vec<usize> = (0..close + "</OpenSimDocument".len())
        .step_by(37)
        .chain([close, close + 5])
        .filter(|&c| text.is_char_boundary(c))
        .collect();
    for cut in ends {
        let prefix = &text[..cut];
        match import_osim_str(prefix, Path::new("cut.osim"), &[]) {
            Err(OsimError::Xml { file, line, .. }) => {
                assert_eq!(file, "cut.osim");
                assert!(
                    line >= 1 && line as usize <= last_line(prefix),
                    "cut {cut}: {line}"
                );
            }
            other => panic!("cut {cut}: {other:?}"),
        }
    }
}

fn ostrich() -> paleomech_engine::model::Model {
    import_osim(&repo("scenes/ostrich/model/Rankin2016_Ostrich.osim"))
        .unwrap()
        .model
}

/// Cuts a motion at every byte of its last 3 rows: a cut inside a row is an error at that
/// row's line; with `nRows` in the header a cut after a whole row is an error too. The one cut
/// that cannot be seen is inside the last number of a storage with `nRows` (OpenSim's own files
/// may end without a line break, so that row is complete by count): it must read.
fn every_tail_cut_is_refused(text: &str, name: &str, read: &dyn Fn(&str) -> Result<usize, String>) {
    assert!(read(text).is_ok(), "{name}: the whole file reads");
    let start = text.trim_end().rmatch_indices('\n').nth(2).unwrap().0;
    let has_rows_count = text.contains("nRows=");
    let end = text.trim_end().len();
    let last_number = text[..end].rfind(['\t', ',', ' ']).unwrap() + 1;
    for cut in start..end {
        let prefix = &text[..cut];
        let mid_line = !prefix.ends_with('\n');
        match read(prefix) {
            Err(e) => {
                let line = if mid_line {
                    last_line(prefix)
                } else {
                    last_line(prefix) - 1
                };
                assert!(
                    e.contains(&format!("{name}:{line}:")),
                    "{name} cut {cut}: expected line {line}: {e}"
                );
            }
            Ok(rows) => assert!(
                (!mid_line && !has_rows_count) || (has_rows_count && cut > last_number),
                "{name} cut {cut} read {rows} rows"
            ),
        }
    }
}

#[test]
fn motions_cut_inside_a_row_name_the_line() {
    let m = ostrich();
    for rel in [
        "scenes/ostrich/model/motions/Ostrich_Walk.mot",
        "scenes/ostrich/model/motions/Ostrich_Run.mot",
        "scenes/human/data/grf_run.mot",
    ] {
        let text = std::fs::read_to_string(repo(rel)).unwrap();
        every_tail_cut_is_refused(&text, "m.mot", &|t| {
            read_storage_str(t, "m.mot")
                .map(|s| s.rows.len())
                .map_err(|e| e.to_string())
        });
        if rel.contains("ostrich") {
            every_tail_cut_is_refused(&text, "m.mot", &|t| {
                read_motion_str(t, "m.mot", &m)
                    .map(|s| s.values.len())
                    .map_err(|e| e.to_string())
            });
        }
    }
    let csv = "R_knee_angle,pelvis_tx\n-1.2,0.1\n-1.1,0.2\n-1.0,0.25\n-0.9,0.375\n";
    every_tail_cut_is_refused(csv, "m.csv", &|t| {
        read_motion_str(t, "m.csv", &m)
            .map(|s| s.values.len())
            .map_err(|e| e.to_string())
    });
}

#[test]
fn a_wrong_row_count_says_what_to_do() {
    let s = "x\nversion=1\nnRows=3\ninDegrees=no\nendheader\ntime\tq\n0\t1\n0.1\t2\n";
    let e = read_storage_str(s, "short.sto").unwrap_err().to_string();
    assert!(
        e.starts_with("short.sto:8:") && e.contains("nRows=3"),
        "{e}"
    );
    assert!(
        e.contains("truncated") && e.contains("correct nRows"),
        "{e}"
    );
    let e = read_storage_str(&s.replace("nRows=3", "nRows=x"), "bad.sto")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.sto:3:"), "{e}");
    let e = read_storage_str(&s.replace("0.1\t2", "0.1\tinf"), "inf.sto")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("inf.sto:8:") && e.contains("finite"), "{e}");
}
