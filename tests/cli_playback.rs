//! `paleomech playback`: the ostrich running trial with foot–ground contact. The right foot's
//! contact force must be on during its stance and exactly zero in its swing, its contact window
//! must overlap the right-foot stance of the trial's force-plate file (Ostrich_Run_GRF.mot,
//! `ground_force_vy`, applied to R_pes per Ostrich_Run_GRF_ground.xml), and the muscle lengths
//! must be those of the kinematic `paleomech motion` (every coordinate is prescribed).

use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

const MOTION: &str = "scenes/ostrich/model/motions/Ostrich_Run.mot";

/// (header, rows) of a CSV whose empty cells read as NaN.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// (time, right-foot vertical force) of the force-plate file.
fn plate_force() -> Vec<(f64, f64)> {
    let text =
        std::fs::read_to_string(root().join("scenes/ostrich/model/motions/Ostrich_Run_GRF.mot"))
            .unwrap();
    let mut lines = text.lines().skip_while(|l| l.trim() != "endheader").skip(1);
    let header: Vec<&str> = lines.next().unwrap().split('\t').map(str::trim).collect();
    let vy = header.iter().position(|h| *h == "ground_force_vy").unwrap();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split('\t').map(|x| x.trim().parse().unwrap()).collect();
            (v[0], v[vy])
        })
        .collect()
}

/// First and last time at which `on` holds.
fn window(samples: &[(f64, f64)], on: impl Fn(f64) -> bool) -> (f64, f64) {
    let times: Vec<f64> = samples.iter().filter(|s| on(s.1)).map(|s| s.0).collect();
    (times[0], *times.last().unwrap())
}

fn run(args: &[&str], out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args(args)
        .arg("--out")
        .arg(out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    eprint!("{}", String::from_utf8_lossy(&o.stdout));
}

#[test]
fn the_running_trial_gives_stance_contact_and_kinematic_muscle_lengths() {
    let base = std::env::temp_dir().join(format!("paleomech-playback-{}", std::process::id()));
    let (pb, kin) = (base.join("playback"), base.join("motion"));
    run(&["playback", "scenes/ostrich", "--motion", MOTION], &pb);
    run(
        &[
            "motion",
            "scenes/ostrich",
            "--motion",
            MOTION,
            "--no-recording",
        ],
        &kin,
    );

    // Contact forces.
    let (header, rows) = read_csv(&pb.join("contact_forces.csv"));
    let col = header.iter().position(|h| h == "R_pes_force_N").unwrap();
    let right: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[col])).collect();
    let plate = plate_force();
    assert_eq!(right.len(), plate.len(), "one row per motion frame");
    let (on, off) = window(&right, |f| f > 1.0);
    let (plate_on, plate_off) = window(&plate, |f| f > 0.0);
    let overlap = (off.min(plate_off) - on.max(plate_on)).max(0.0);
    let union = off.max(plate_off) - on.min(plate_on);
    eprintln!(
        "right foot: playback contact {on:.3}–{off:.3} s, force plate {plate_on:.3}–{plate_off:.3} s \
         (onset {:+.3} s, offset {:+.3} s, overlap {:.0}% of the union)",
        on - plate_on,
        off - plate_off,
        100.0 * overlap / union
    );
    assert!(
        overlap / union > 0.8,
        "stance windows barely overlap: {on}–{off} vs {plate_on}–{plate_off}"
    );
    // Mid-stance (the plate's peak): in contact, with a clearly nonzero force.
    let peak = plate
        .iter()
        .fold((0.0, 0.0), |m, s| if s.1 > m.1 { *s } else { m });
    let at_peak = right
        .iter()
        .find(|s| (s.0 - peak.0).abs() < 1e-9)
        .unwrap()
        .1;
    eprintln!(
        "at the plate's peak ({:.1} N at {:.3} s) the playback contact force is {at_peak:.1} N",
        peak.1, peak.0
    );
    assert!(at_peak > 50.0, "{at_peak} N at mid-stance");
    // Swing (plate force zero, 20 ms away from its stance): exactly no contact.
    let swing: Vec<f64> = right
        .iter()
        .zip(&plate)
        .filter(|(_, p)| p.0 < plate_on - 0.02 || p.0 > plate_off + 0.02)
        .map(|(s, _)| s.1)
        .collect();
    assert!(swing.len() > 40, "{} swing frames", swing.len());
    let swing_max = swing.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    assert!(swing_max == 0.0, "swing contact force {swing_max} N");

    // Muscle lengths: the same columns and values as the kinematic playback.
    let (h_pb, l_pb) = read_csv(&pb.join("lengths.csv"));
    let (h_kin, l_kin) = read_csv(&kin.join("lengths.csv"));
    assert_eq!(h_pb, h_kin);
    assert_eq!(l_pb.len(), l_kin.len());
    let mut worst = 0.0_f64;
    for (a, b) in l_pb.iter().zip(&l_kin) {
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x - y).abs());
        }
    }
    eprintln!("muscle lengths: max |playback − motion| = {worst:.1e} m");
    // Both files print lengths with 9 decimals from the same prescribed coordinates.
    assert!(worst <= 1e-9, "{worst} m");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn unknown_feet_are_named_in_the_error() {
    let out = std::env::temp_dir().join(format!("paleomech-playback-bad-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_paleomech"))
        .args([
            "playback",
            "scenes/ostrich",
            "--motion",
            MOTION,
            "--feet",
            "R_pes,R_hoof",
            "--out",
        ])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("R_hoof"), "{err}");
}
