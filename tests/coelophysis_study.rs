//! The default study's invariants (issue: the Coelophysis case study): 33 MTUs, total mass
//! 13.1 kg ± 1%, neutral hip height 0.498 m ± 2%, every MTU with a positive length and a non-zero
//! moment arm over the joint ranges, strength variants equal to Table 3, and the study's own
//! consistency (equilibrium, LP = bisection, the posture ordering of the paper).

use std::collections::BTreeMap;
use std::path::Path;

use paleomech::engine::model::build_tree;
use paleomech::engine::optimize::{FmaxSource, run_study};
use paleomech::engine::paths::{PathModel, WrapHistory};
use paleomech::engine::scene::{Scene, load_scene};

fn scene() -> Scene {
    load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/coelophysis"))
        .unwrap_or_else(|e| panic!("{e:?}"))
}

fn table3() -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/coelophysis/data/table3_fmax.csv"),
    )
    .unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn model_invariants_hold() {
    let s = scene();
    let m = &s.model;
    let names: Vec<&str> = m.muscles.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names.len(), 33);
    for row in table3() {
        assert!(
            names.contains(&row["mtu"].as_str()),
            "missing MTU {}",
            row["mtu"]
        );
    }
    let mass: f64 = m.bodies.iter().map(|b| b.mass).sum();
    assert!((mass - 13.1).abs() <= 0.131, "total mass {mass}");
    // Neutral hip height: hip joint centre (origin of r_femur) above the GRF point on the sole.
    let tree = build_tree(m).unwrap();
    // Neutral = every joint angle zero (the straight limb; the reference pose's 15° hip
    // abduction would lower the hip by cos 15°).
    let mut q = m.default_coordinates();
    for (k, c) in m.coordinates.iter().enumerate() {
        if !c.name.starts_with("pelvis_") {
            q[k] = 0.0;
        }
    }
    let poses = tree.poses(&q);
    let femur = m.body_index("r_femur").unwrap();
    let spec = s.study.as_ref().unwrap();
    let pes = m.body_index(&spec.contact_body).unwrap();
    let h = poses[femur].translation.y - poses[pes].transform_point3(spec.contact_point).y;
    assert!((h - 0.498).abs() <= 0.02 * 0.498, "hip height {h}");
}

#[test]
fn every_mtu_has_length_and_a_moment_arm_over_the_ranges() {
    let m = scene().model;
    let pm = PathModel::new(&m).unwrap();
    let right: Vec<usize> = (0..m.coordinates.len())
        .filter(|k| m.coordinates[*k].name.starts_with("r_"))
        .collect();
    let mut max_arm = vec![0.0_f64; m.muscles.len()];
    let mut state = 7u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..60 {
        let mut q = m.default_coordinates();
        for &k in &right {
            let [lo, hi] = m.coordinates[k].range;
            q[k] = lo + rnd() * (hi - lo);
        }
        let mut h = WrapHistory::new(&pm);
        for (i, r) in pm.evaluate(&q, &mut h).iter().enumerate() {
            assert!(
                r.length.is_finite() && r.length > 0.0,
                "{} length {}",
                m.muscles[i].name,
                r.length
            );
            for &k in &right {
                assert!(r.moment_arms[k].is_finite());
                max_arm[i] = max_arm[i].max(r.moment_arms[k].abs());
            }
        }
    }
    for (i, a) in max_arm.iter().enumerate() {
        assert!(*a > 1e-3, "{}: largest moment arm {a} m", m.muscles[i].name);
    }
}

#[test]
fn strength_variants_are_table_3() {
    let s = scene();
    let spec = s.study.as_ref().unwrap();
    let names: Vec<&str> = spec.variants.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["1", "2", "3", "4", "3_this_model"]);
    assert_eq!(spec.variants[0].fmax, FmaxSource::AllBodyWeights(2.0));
    // The abductor-strength parameter (nominal 1) scales group 4 in every variant.
    for v in &spec.variants {
        assert_eq!(v.group_scale.get("4"), Some(&1.0), "{}", v.name);
    }
    for (v, col) in [(1, "v2_fmax_bw"), (2, "v3_fmax_bw"), (3, "v4_fmax_bw")] {
        let FmaxSource::BodyWeights(t) = &spec.variants[v].fmax else {
            panic!("variant {} is not per muscle", v + 1);
        };
        for row in table3() {
            let want: f64 = row[col].parse().unwrap();
            assert_eq!(t[&row["mtu"]], want, "{} {col}", row["mtu"]);
        }
    }
    // Variant 3 on this model takes Table 3's variant-3 masses (g → kg).
    let FmaxSource::SellersOnModel(masses) = &spec.variants[4].fmax else {
        panic!("variant 3_this_model is not the Sellers estimator");
    };
    for row in table3() {
        let want: f64 = row["v3_mass_g"].parse::<f64>().unwrap() / 1000.0;
        assert!((masses[&row["mtu"]] - want).abs() < 1e-12, "{}", row["mtu"]);
    }
}

/// The corrected study (issue 16, point 2), pinned: digit III on the body midline (stance hip
/// abduction solved), the GRF point under the COM, the speed from each posture's own hip height,
/// the extensor means over Table 3's anatomical groups, the MTP reserve set up as OpenSim's
/// (τ/64.04)², and variant 3 recomputed from this model's own excursions.
#[test]
fn corrected_study_numbers_are_pinned() {
    let s = scene();
    let r = run_study(&s.model, s.study.as_ref().unwrap()).unwrap();
    assert_eq!(r.combinations.len(), 15);
    // (posture, variant, λ* BW, LP weak link, most activated extensor group)
    let want = [
        ("upright", "1", 0.5791, "r_hip", "ankle"),
        ("upright", "2", 0.2895, "r_hip", "ankle"),
        ("upright", "3", 1.9325, "r_ankle", "ankle"),
        ("upright", "4", 0.6465, "r_hip", "ankle"),
        ("upright", "3_this_model", 1.1602, "r_ankle", "ankle"),
        ("semi_crouched", "1", 0.3216, "r_hip", "knee"),
        ("semi_crouched", "2", 0.1608, "r_hip", "knee"),
        ("semi_crouched", "3", 1.6883, "r_ankle", "ankle"),
        ("semi_crouched", "4", 0.3535, "r_hip", "knee"),
        ("semi_crouched", "3_this_model", 0.8578, "r_hip", "knee"),
        ("crouched", "1", 0.2344, "r_hip", "knee"),
        ("crouched", "2", 0.1415, "r_hip", "ankle"),
        ("crouched", "3", 1.1979, "r_hip", "knee"),
        ("crouched", "4", 0.1681, "r_hip", "knee"),
        ("crouched", "3_this_model", 0.4119, "r_hip", "knee"),
    ];
    for (p, v, lam, weak, by_activation) in want {
        let c = r
            .combinations
            .iter()
            .find(|c| c.posture == p && c.variant == v)
            .unwrap();
        let got = c.max_vertical_grf_bw.unwrap();
        assert!((got - lam).abs() < 5e-4, "{p}/{v}: λ* {got} vs {lam}");
        assert_eq!(c.weak_link.as_deref(), Some(weak), "{p}/{v}");
        assert_eq!(
            c.weak_link_by_activation.as_deref(),
            Some(by_activation),
            "{p}/{v}"
        );
        assert!(c.midline_offset_m.unwrap().abs() < 1e-9, "{p}/{v}");
        for j in ["hip", "knee", "ankle"] {
            assert_eq!(c.extensor_definition[j], "anatomical groups");
        }
    }
    // Stance hip abduction that puts digit III on the midline, and the posture's hip height.
    for (p, abduction, flexion, hip_height) in [
        ("upright", -5.438, 14.751, 0.4726),
        ("semi_crouched", -6.101, 26.545, 0.4357),
        ("crouched", -7.428, 36.957, 0.3765),
    ] {
        let c = r.combinations.iter().find(|c| c.posture == p).unwrap();
        assert!((c.midline_value.unwrap() - abduction).abs() < 1e-3, "{p}");
        assert!((c.balance_value.unwrap() - flexion).abs() < 1e-3, "{p}");
        assert!((c.hip_height_m - hip_height).abs() < 1e-4, "{p}");
    }
    // The MTP reserve is recruited at most 17 % in the paper; here at most 10.5 %.
    let share = r
        .combinations
        .iter()
        .map(|c| c.mtp_reserve_share.unwrap())
        .fold(0.0, f64::max);
    assert!((share - 0.105).abs() < 1e-3, "{share}");
    // Variant 3 on this model: Fmax = m σ/(ρ ΔL) with this model's excursion ΔL.
    let est = &r.strength_estimates[0];
    assert_eq!(est.variant, "3_this_model");
    let excursion = |m: &str| {
        r.excursions
            .as_ref()
            .unwrap()
            .iter()
            .find(|x| x.mtu == m)
            .unwrap()
            .excursion_m
    };
    for e in &est.estimates {
        let m = e.muscle_mass_kg.unwrap();
        let closed = m * 300_000.0 / (1060.0 * excursion(&e.muscle));
        assert!((e.fmax_n - closed).abs() < 1e-9 * closed, "{}", e.muscle);
    }
}

#[test]
fn study_is_consistent_and_upright_is_strongest() {
    let s = scene();
    let r = run_study(&s.model, s.study.as_ref().unwrap()).unwrap();
    assert_eq!(r.combinations.len(), 15);
    let grf = |p: &str, v: &str| {
        r.combinations
            .iter()
            .find(|c| c.posture == p && c.variant == v)
            .and_then(|c| c.max_vertical_grf_bw)
            .unwrap()
    };
    for c in &r.combinations {
        let lam = c.max_vertical_grf_bw.unwrap();
        assert!((lam - c.bisection_grf_bw.unwrap()).abs() < 1e-3, "{c:?}");
        assert!(c.equilibrium_residual_nm.unwrap() < 1e-8);
        assert!(c.grf_com_offset_m.abs() < 1e-9);
        assert!(c.mtp_reserve_share.unwrap() <= 1.0 + 1e-9);
    }
    // Excursions of every MTU, with Table 3's variant-3 ℓo beside them.
    let e = r.excursions.as_ref().expect("excursions");
    assert_eq!(e.len(), 33);
    for x in e {
        assert!(x.excursion_m > 0.0 && x.excursion_m < 0.5, "{x:?}");
        assert!(x.reference_m.is_some(), "{}", x.mtu);
        assert!(!x.crossed.is_empty(), "{}", x.mtu);
    }
    let table: BTreeMap<String, f64> = table3()
        .into_iter()
        .map(|row| (row["mtu"].clone(), row["v3_lo_m"].parse().unwrap()))
        .collect();
    for x in e {
        assert_eq!(x.reference_m, Some(table[&x.mtu]), "{}", x.mtu);
    }
    // The paper: upright > semi-crouched > crouched in every variant.
    for v in ["1", "2", "3", "4", "3_this_model"] {
        assert!(grf("upright", v) > grf("semi_crouched", v), "variant {v}");
        assert!(grf("semi_crouched", v) > grf("crouched", v), "variant {v}");
    }
}
