//! MJCF models in the CLI and in scenes (issue 19): `paleomech inspect` and `moment-arms` take an
//! `.xml` like an `.osim` (MuJoCo wrap mode by default), a scene's `import_mjcf("…")` brings the
//! model in, and bad input is a user error that names the file and line. The numbers themselves
//! are checked against MuJoCo in `plugins/mujoco/tests/import_live.rs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "paleomech-cli-import-mjcf-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const ARM: &str = r#"<mujoco model="arm">
  <compiler angle="degree"/>
  <worldbody>
    <body name="upper" pos="0 0 1">
      <inertial pos="0 0 -0.15" mass="2" diaginertia="0.02 0.02 0.002"/>
      <site name="origin" pos="0.03 0 -0.05"/>
      <body name="fore" pos="0 0 -0.3">
        <joint name="elbow" axis="0 1 0" range="0 150"/>
        <inertial pos="0 0 -0.12" mass="1" diaginertia="0.01 0.01 0.001"/>
        <geom name="condyle" type="cylinder" size="0.02 0.03" quat="0.7071068 0.7071068 0 0"/>
        <site name="condyle_side" pos="0.05 0 0"/>
        <site name="insertion" pos="0.02 0 -0.05"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="biceps_path">
      <site site="origin"/>
      <geom geom="condyle" sidesite="condyle_side"/>
      <site site="insertion"/>
    </spatial>
  </tendon>
  <actuator>
    <muscle name="biceps" tendon="biceps_path" force="300" lengthrange="0.2 0.3"/>
  </actuator>
</mujoco>
"#;

#[test]
fn inspect_lists_an_mjcf_model_and_what_was_not_imported() {
    let out = run(&["inspect", "tests/data/mujoco/myolegs.xml"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("model: myolegs_attach"), "{stdout}");
    assert!(stdout.contains("knee_angle_r"), "{stdout}");
    assert!(stdout.contains("not imported or changed (4):"), "{stdout}");
}

#[test]
fn moment_arms_of_an_mjcf_model_use_mujoco_wrapping() {
    let dir = temp("moment-arms");
    std::fs::write(dir.join("arm.xml"), ARM).unwrap();
    std::fs::write(
        dir.join("flex.mot"),
        "flex\nversion=1\nnRows=3\nnColumns=2\ninDegrees=yes\nendheader\ntime\telbow\n0\t0\n0.5\t45\n1\t90\n",
    )
    .unwrap();
    let csv = dir.join("arms.csv");
    let out = run(&[
        "moment-arms",
        dir.join("arm.xml").to_str().unwrap(),
        "--motion",
        dir.join("flex.mot").to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| l.contains(",biceps,elbow,"))
        .collect();
    assert_eq!(rows.len(), 3, "{text}");
    for r in rows {
        let f: Vec<&str> = r.split(',').collect();
        let length: f64 = f[4].parse().unwrap();
        let arm: f64 = f[5].parse().unwrap();
        assert!(length > 0.2 && length < 0.4 && arm.is_finite(), "{r}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenes_import_mjcf_models() {
    let dir = temp("scene");
    std::fs::write(dir.join("arm.xml"), ARM).unwrap();
    std::fs::write(
        dir.join("scene.rhai"),
        "import_mjcf(\"arm.xml\");\nlock(\"elbow\");\n",
    )
    .unwrap();
    let out = run(&["inspect", dir.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("biceps"), "{stdout}");
    assert!(stdout.contains("fore"), "{stdout}");
    // A missing site: the error names the scene call and the MJCF file, line and column.
    std::fs::write(
        dir.join("arm.xml"),
        ARM.replace("site=\"insertion\"", "site=\"insrtion\""),
    )
    .unwrap();
    let out = run(&["inspect", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("import_mjcf(\"arm.xml\")"), "{stderr}");
    assert!(stderr.contains("arm.xml:20:7"), "{stderr}");
    assert!(
        stderr.contains("references site 'insrtion', which does not exist"),
        "{stderr}"
    );
    // A file outside the scene folder is refused.
    std::fs::write(dir.join("scene.rhai"), "import_mjcf(\"../arm.xml\");\n").unwrap();
    let out = run(&["inspect", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("inside the scene folder"));
    let _ = std::fs::remove_dir_all(&dir);
}
