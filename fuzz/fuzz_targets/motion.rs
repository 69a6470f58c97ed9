//! Fuzz target: `.mot`/`.sto`/CSV motions, read as a storage table and as a motion of the
//! Rankin 2016 ostrich model. An accepted motion is rectangular and finite, and so are the poses
//! made from it; a refused one names a line of the file.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use paleomech_engine::model::Model;
use paleomech_osim::{MotionError, import_osim, read_motion_str, read_storage_str};

fn ostrich() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../scenes/ostrich/model/Rankin2016_Ostrich.osim"
        );
        import_osim(std::path::Path::new(path)).unwrap().model
    })
}

fn check_error(text: &str, e: &MotionError) {
    let MotionError::Format {
        file,
        line,
        message,
    } = e
    else {
        panic!("reading text gave an I/O error: {e}");
    };
    assert_eq!(file, "fuzz.mot");
    assert!(!message.is_empty());
    let lines = paleomech_fuzz::line_count(text.as_bytes());
    assert!((1..=lines).contains(line), "line {line} of {lines}: {e}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match read_storage_str(text, "fuzz.mot") {
        Ok(t) => {
            assert_eq!(t.time.len(), t.rows.len());
            assert!(t.rows.iter().all(|r| r.len() == t.columns.len()));
            assert!(
                t.time
                    .iter()
                    .chain(t.rows.iter().flatten())
                    .all(|v| v.is_finite())
            );
        }
        Err(e) => check_error(text, &e),
    }
    let model = ostrich();
    match read_motion_str(text, "fuzz.mot", model) {
        Ok(m) => {
            assert_eq!(m.time.len(), m.values.len());
            assert!(m.values.iter().all(|r| r.len() == m.coordinates.len()));
            assert!(
                m.time
                    .iter()
                    .chain(m.values.iter().flatten())
                    .all(|v| v.is_finite())
            );
            for pose in m.poses(model) {
                assert_eq!(pose.len(), model.coordinates.len());
                assert!(pose.iter().all(|v| v.is_finite()));
            }
        }
        Err(e) => check_error(text, &e),
    }
});
