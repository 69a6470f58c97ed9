//! Inputs the fuzz campaign (`fuzz/run.sh`, docs/reliability.md) found to break a reader's
//! invariant (a mesh reader, the scene loader), kept as regression tests: each file of
//! `tests/data/fuzz/<mesh format>/` must read as a valid mesh or give an error located inside the
//! file, and the named cases must give the error that the fix introduced.

use std::path::Path;

use paleomech_engine::geometry::TriMesh;
use paleomech_engine::geometry::{FormatError, Location};
use paleomech_engine::geometry::{parse_obj, parse_ply, parse_stl, parse_vtp};

type Reader = fn(&[u8]) -> Result<TriMesh, FormatError>;

const READERS: [(&str, Reader); 4] = [
    ("obj", parse_obj),
    ("stl", parse_stl),
    ("ply", parse_ply),
    ("vtp", parse_vtp),
];

fn input(format: &str, name: &str) -> Vec<u8> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    std::fs::read(dir.join(format).join(name)).unwrap()
}

#[test]
fn every_stored_input_reads_validly_or_fails_inside_the_file() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    let mut n = 0;
    for (format, read) in READERS {
        let Ok(entries) = std::fs::read_dir(dir.join(format)) else {
            continue;
        };
        for e in entries {
            let path = e.unwrap().path();
            let data = std::fs::read(&path).unwrap();
            match read(&data) {
                Ok(mesh) => mesh.validate().unwrap(),
                Err(e) => assert!(
                    e.location.lies_within(&data) && !e.message.is_empty(),
                    "{}: {e}",
                    path.display()
                ),
            }
            n += 1;
        }
    }
    assert!(n > 0, "no stored fuzz inputs");
}

/// "end_header" at the end of a comment line is not the end of the header (the reader used to
/// take it as such and then numbered the body's lines one too far).
#[test]
fn ply_end_header_inside_a_comment_does_not_end_the_header() {
    let data = input("ply", "end_header_inside_a_comment.ply");
    let e = parse_ply(&data).unwrap_err();
    assert_eq!(e.location, Location::Line(1), "{e}");
    assert!(e.message.contains("no 'end_header' line"), "{e}");
    let fixed =
        String::from_utf8_lossy(&data).replacen("tetrlaend_header", "tetrla\nend_header", 1);
    let e = parse_ply(fixed.as_bytes()).unwrap_err();
    assert!(e.location.lies_within(fixed.as_bytes()), "{e}");
}

/// An appended array whose `offset` lies past the appended data is an error at the line of its
/// declaration (it used to be placed at a byte offset past the end of the file).
#[test]
fn vtp_appended_offset_past_the_end_names_the_declaration() {
    let data = input("vtp", "appended_offset_past_the_end.vtp");
    let e = parse_vtp(&data).unwrap_err();
    assert_eq!(e.location, Location::Line(9), "{e}");
    assert!(
        e.message.contains("offset 200") && e.message.contains("'offset'"),
        "{e}"
    );
}

/// Lone carriage returns in an ASCII array: XML reads each as a line break, but the file's lines
/// are counted by '\n'; a bad number used to be placed on a line past the end of the file.
#[test]
fn vtp_bad_number_after_carriage_returns_names_a_line_of_the_file() {
    let data = input("vtp", "carriage_returns_in_ascii_data.vtp");
    let e = parse_vtp(&data).unwrap_err();
    let line = 1 + data[..data.iter().position(|&b| b == b'%').unwrap()]
        .iter()
        .filter(|&&b| b == b'\n')
        .count();
    assert_eq!(e.location, Location::Line(line), "{e}");
    assert!(e.message.contains("found '%'"), "{e}");
}

/// A file holding only "end_header": the missing 'format' line used to be reported at line 2 of
/// a one-line file; now it is "not a PLY file" at line 1, and a header without 'format' is an
/// error at its end_header line.
#[test]
fn ply_header_without_ply_or_format_names_a_line_of_the_file() {
    let e = parse_ply(&input("ply", "only_end_header.ply")).unwrap_err();
    assert_eq!(e.location, Location::Line(1), "{e}");
    assert!(e.message.contains("first line must be 'ply'"), "{e}");
    let e = parse_ply(b"ply\nend_header\n").unwrap_err();
    assert_eq!(e.location, Location::Line(2), "{e}");
    assert!(e.message.contains("no 'format' line"), "{e}");
}

/// Scene scripts with carriage returns and no line feed (the `scene` target's crashes 8 and 9):
/// Rhai counted each lone `\r` as a line break and placed problems on lines 3 and 4 of files of
/// one and two lines. Such a script is now refused at the line and column of its first lone
/// `\r`, a line of the file.
#[test]
fn scenes_with_lone_carriage_returns_are_refused_on_a_line_of_the_file() {
    let mut n = 0;
    for (path, text) in stored_scene_inputs() {
        if !path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("lone_carriage_returns"))
        {
            continue;
        }
        let e = refused_scene(&text);
        let p = &e.problems()[0];
        assert!(p.message.contains("carriage return"), "{}", p.message);
        let at = p.at.expect("the problem is placed");
        let k = text.find('\r').unwrap();
        let before = &text[..k];
        assert_eq!(
            at.line,
            1 + before.matches('\n').count(),
            "{}: {e}",
            path.display()
        );
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        assert_eq!(at.column, 1 + before[line_start..].chars().count(), "{e}");
        n += 1;
    }
    assert_eq!(n, 2, "the two stored lone-CR inputs");
}

/// Every stored scene input (`tests/data/fuzz/scene/`): its path and text.
fn stored_scene_inputs() -> Vec<(std::path::PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/scene");
    std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path();
            let text = String::from_utf8(std::fs::read(&path).unwrap()).unwrap();
            (path, text)
        })
        .collect()
}

/// Loads `text` as a scene in a folder that does not exist (as the `scene` target does) and
/// returns its refusal.
fn refused_scene(text: &str) -> paleomech_engine::scene::SceneError {
    let scene_dir = Path::new("/nonexistent-paleomech-fuzz");
    paleomech_engine::scene::load_scene_source(&scene_dir.join("scene.rhai"), scene_dir, text)
        .expect_err("every stored scene input is refused")
}

/// `throw` with no value (the `scene` target's crash 10, input `throw`): the problem had an
/// empty message. It now says what happened and how to give the error a message.
#[test]
fn a_scene_that_throws_nothing_is_refused_with_a_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/scene");
    let text = std::fs::read_to_string(dir.join("empty_throw.rhai")).unwrap();
    assert_eq!(text, "throw");
    for text in [text.as_str(), "throw ();", "throw \"\";", "throw \"  \""] {
        let e = refused_scene(text);
        let p = &e.problems()[0];
        assert!(p.message.contains("without a message"), "{text}: {e}");
        assert_eq!(p.at.map(|a| a.line), Some(1), "{text}: {e}");
    }
    // A thrown message is reported as written.
    let e = refused_scene("throw \"no femur\";");
    assert_eq!(e.problems()[0].message, "no femur");
}

/// The `scene` target's invariant on every stored scene input: refused, each problem with a
/// message, placed (when placed) on a line the file has.
#[test]
fn every_stored_scene_input_keeps_the_fuzz_invariant() {
    let mut n = 0;
    for (path, text) in stored_scene_inputs() {
        let e = refused_scene(&text);
        assert!(!e.problems().is_empty(), "{}", path.display());
        let lines = 1 + text.matches('\n').count();
        for p in e.problems() {
            assert!(!p.message.trim().is_empty(), "{}: {e}", path.display());
            if let Some(at) = p.at {
                assert!(at.line <= lines, "{}: {e}", path.display());
            }
        }
        n += 1;
    }
    assert_eq!(n, 3, "the three stored scene inputs");
}
