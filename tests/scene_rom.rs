//! The scene verb `rom`: the same map as `paleomech rom` (same viable count and suggested
//! ranges), `write_ranges` sets the coordinate ranges, the build report lists the map, and a map
//! with no viable pose is a positioned error that says what to set.

use std::path::Path;
use std::process::Command;
use std::rc::Rc;

use paleomech_engine::scene::SceneIo;
use paleomech_engine::scene::load_scene_source_with;
use serde_json::Value;

fn ostrich_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/ostrich")
}

fn load(text: &str) -> Result<paleomech_engine::scene::Scene, paleomech_engine::scene::SceneError> {
    let io: Rc<dyn SceneIo> = Rc::new(paleomech_osim::OsimSceneIo);
    let dir = ostrich_dir();
    load_scene_source_with(&dir.join("rom_test.rhai"), &dir, text, Some(io))
}

#[test]
fn the_verb_and_the_command_make_the_same_map_and_write_its_ranges() {
    let scene = load(
        "import_osim(\"model/Rankin2016_Ostrich.osim\");\n\
         rom(\"R_hip\", #{ step_deg: 20, ignore_within: 0.03, write_ranges: true });\n",
    )
    .unwrap();
    let r = &scene.build.roms[0];
    assert!(r.viable > 0 && r.viable < r.poses, "{r:?}");
    let out = std::env::temp_dir().join(format!("paleomech-scene-rom-{}.csv", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "rom",
            "scenes/ostrich",
            "--joint",
            "R_hip",
            "--step",
            "20",
            "--ignore-within",
            "0.03",
            "--out",
        ])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cli: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(cli["viable"].as_u64().unwrap() as usize, r.viable);
    assert_eq!(cli["poses"].as_u64().unwrap() as usize, r.poses);
    // The suggested (connected-region) ranges are written to the coordinates.
    for s in cli["suggested_coordinate_ranges"].as_array().unwrap() {
        let (Some(name), Some(range)) = (s["coordinate"].as_str(), s["range_rad"].as_array())
        else {
            continue;
        };
        let c = scene
            .model
            .coordinates
            .iter()
            .find(|c| c.name == name)
            .unwrap();
        assert_eq!(c.range[0], range[0].as_f64().unwrap(), "{name}");
        assert_eq!(c.range[1], range[1].as_f64().unwrap(), "{name}");
        let deg = r.ranges_deg.iter().find(|(n, _)| n == name).unwrap().1;
        assert!((deg[0] - c.range[0].to_degrees()).abs() < 1e-9);
    }
    let report = scene.build.report(None);
    assert_eq!(report["roms"][0]["joint"], "R_hip");
    assert_eq!(report["roms"][0]["ranges_written"], true);
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(out.with_file_name("rom_R_hip.json"));
}

#[test]
fn a_map_with_no_viable_pose_says_what_to_set() {
    let Err(e) = load(
        "import_osim(\"model/Rankin2016_Ostrich.osim\");\n\
         rom(\"R_hip\", #{ step_deg: 30, ignore_within: 0.0 });\n",
    ) else {
        panic!("the Rankin hip touches at neutral: no pose is viable with every triangle kept");
    };
    let p = &e.problems()[0];
    assert_eq!(p.at.map(|a| a.line), Some(2));
    assert!(
        p.message.contains("none of the") && p.message.contains("ignore_within"),
        "{}",
        p.message
    );
}

/// Without options the verb and the command apply the same default (the hip touches at neutral:
/// the contact zone left out of the collision test, Demuth et al.'s articulation rule) and make
/// the same map; the build report names the default.
#[test]
fn the_verb_and_the_command_apply_the_same_default() {
    let scene = load(
        "import_osim(\"model/Rankin2016_Ostrich.osim\");\n\
         rom(\"R_hip\", #{ step_deg: 30 });\n",
    )
    .unwrap();
    let r = &scene.build.roms[0];
    assert!(r.viable > 0, "{r:?}");
    assert_eq!(r.default_applied.as_deref(), Some("contact_zone_articular"));
    assert!(r.settings.contains("contact zone"), "{}", r.settings);
    let out = std::env::temp_dir().join(format!(
        "paleomech-scene-rom-default-{}.csv",
        std::process::id()
    ));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "rom",
            "scenes/ostrich",
            "--joint",
            "R_hip",
            "--step",
            "30",
            "--out",
        ])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cli: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(cli["viable"].as_u64().unwrap() as usize, r.viable);
    assert_eq!(cli["poses"].as_u64().unwrap() as usize, r.poses);
    assert_eq!(cli["default_applied"]["name"], "contact_zone_articular");
    for s in cli["suggested_coordinate_ranges"].as_array().unwrap() {
        let (Some(name), Some(range)) = (s["coordinate"].as_str(), s["range_deg"].as_array())
        else {
            continue;
        };
        let deg = r.ranges_deg.iter().find(|(n, _)| n == name).unwrap().1;
        assert!((deg[0] - range[0].as_f64().unwrap()).abs() < 1e-9, "{name}");
        assert!((deg[1] - range[1].as_f64().unwrap()).abs() < 1e-9, "{name}");
    }
    let report = scene.build.report(None);
    assert_eq!(
        report["roms"][0]["default_applied"],
        "contact_zone_articular"
    );
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(out.with_file_name("rom_R_hip.json"));
}
