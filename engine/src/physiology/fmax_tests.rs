//! Tests of the Fmax estimators (closed forms and the paper's Table 3).

use super::*;

fn coelophysis() -> BodyWeight {
    BodyWeight::new(13.1).unwrap()
}

#[test]
fn eq2_closed_form() {
    // docs/algorithms.md §H [RUN]: m = 0.1 kg, ℓo = 0.05 m: α=0 → 566.0377 N; α=30° → 490.2031 N.
    let t = MuscleTissue::default();
    let f0 = fmax_from_architecture("x", 0.1, 0.05, 0.0, &t).unwrap();
    assert!((f0 - 566.0377).abs() < 1e-4, "{f0}");
    let f30 = fmax_from_architecture("x", 0.1, 0.05, 30f64.to_radians(), &t).unwrap();
    assert!((f30 - 490.2031).abs() < 1e-4, "{f30}");
    // Exact: 0.1·300000/(1060·0.05) = 30000/53.
    assert!((f0 - 30000.0 / 53.0).abs() < 1e-9);
}

#[test]
fn eq2_rejects_bad_input() {
    let t = MuscleTissue::default();
    for (m, l, a) in [
        (0.0, 0.05, 0.0),
        (0.1, 0.0, 0.0),
        (0.1, -1.0, 0.0),
        (f64::NAN, 0.05, 0.0),
        (0.1, 0.05, std::f64::consts::FRAC_PI_2),
        (0.1, 0.05, -0.1),
    ] {
        let e = fmax_from_architecture("IT1", m, l, a, &t).unwrap_err();
        assert!(e.to_string().starts_with("IT1: "), "{e}");
    }
}

#[test]
fn variant1_is_two_body_weights() {
    let bw = coelophysis();
    let e = variant1_constant("CFL", &bw, VARIANT1_FMAX_BW).unwrap();
    assert!((e.fmax_n - 2.0 * 13.1 * 9.81).abs() < 1e-9, "{}", e.fmax_n);
    assert_eq!(e.fmax_bw, 2.0);
    assert!(e.provenance.contains("variant 1"));
}

#[test]
fn variant2_flexors_are_half_the_extensors() {
    let r = Variant2Rule::default();
    let expect = [1.5, 3.0, 2.0, 1.0, 1.0, 3.0, 1.5];
    for (g, e) in FunctionalGroup::ALL.iter().zip(expect) {
        assert_eq!(r.fmax_bw(*g), e, "{g:?}");
        assert_eq!(FunctionalGroup::from_code(i64::from(g.code())).unwrap(), *g);
    }
    let custom = Variant2Rule {
        hip_extensor_bw: 4.0,
        ..Variant2Rule::default()
    };
    assert_eq!(custom.fmax_bw(FunctionalGroup::HipFlexor), 2.0);
    assert!(FunctionalGroup::from_code(0).is_err());
    assert!(FunctionalGroup::from_code(8).is_err());
    let e = r
        .estimate("GL", FunctionalGroup::AnkleExtensor, &coelophysis())
        .unwrap();
    assert!((e.fmax_n - 3.0 * 13.1 * 9.81).abs() < 1e-9);
}

#[test]
fn variant3_reproduces_table3_it1() {
    // Table 3, IT1: m = 50.329 g, ℓo = 0.113 m, Fmax = 0.98 BW.
    let bw = coelophysis();
    let e = variant3_sellers(
        "IT1",
        0.050329 / 13.1,
        0.113,
        VARIANT3_FIBRE_STRAIN,
        &bw,
        &MuscleTissue::default(),
    )
    .unwrap();
    let exact = 0.050329 * 300_000.0 / (1060.0 * 0.113) / (13.1 * 9.81);
    assert!((e.fmax_bw - exact).abs() < 1e-12);
    assert!((e.fmax_bw - 0.98).abs() < 0.005, "{}", e.fmax_bw);
    assert_eq!(e.optimal_fibre_length_m, Some(0.113));
    // ±25% strain doubles ℓo and halves Fmax.
    let e2 = variant3_sellers(
        "IT1",
        0.050329 / 13.1,
        0.113,
        0.25,
        &bw,
        &MuscleTissue::default(),
    )
    .unwrap();
    assert!((e2.fmax_n * 2.0 - e.fmax_n).abs() < 1e-9);
    assert!(variant3_sellers("X", 0.01, 0.0, 0.5, &bw, &MuscleTissue::default()).is_err());
}

#[test]
fn excursion_is_range_of_lengths() {
    let d = mtu_excursion("GL", &[0.30, 0.27, 0.33, 0.31]).unwrap();
    assert!((d - 0.06).abs() < 1e-12);
    assert!(mtu_excursion("GL", &[0.3]).is_err());
    assert!(mtu_excursion("GL", &[0.3, f64::NAN]).is_err());
    assert_eq!(lo_from_excursion(0.06, 0.5), 0.06);
}

#[test]
fn variant4_on_synthetic_extant_data_with_known_answer() {
    // Points: a 5×5 grid filling the square [0.01, 0.05] × [0.18, 0.22] plus three interior
    // points clustered near (0.015, 0.185). With α = ∞ the alpha shape is the square, whose
    // largest inscribed circle is centred at (0.03, 0.20) with radius 0.02.
    let mut pts = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            pts.push(NormalisedArchitecture {
                m_star: 0.01 + 0.01 * i as f64,
                l_star: 0.18 + 0.01 * j as f64,
            });
        }
    }
    let cluster = [(0.014, 0.184), (0.016, 0.186), (0.015, 0.183)];
    for (m, l) in cluster {
        pts.push(NormalisedArchitecture {
            m_star: m,
            l_star: l,
        });
    }
    let n = pts.len() as f64;
    let mean_m = (25.0 * 0.03 + 0.014 + 0.016 + 0.015) / n;
    let mean_l = (25.0 * 0.20 + 0.184 + 0.186 + 0.183) / n;
    let avg = data_driven_average("TEST", &pts, AlphaChoice::Radius(f64::INFINITY), 1e-9).unwrap();
    assert!((avg.mean.m_star - mean_m).abs() < 1e-12);
    assert!((avg.mean.l_star - mean_l).abs() < 1e-12);
    assert!((avg.inscribed_radius - 0.02).abs() < 1e-8, "{avg:?}");
    assert!((avg.inscribed_centre.m_star - 0.03).abs() < 1e-4, "{avg:?}");
    assert!((avg.inscribed_centre.l_star - 0.20).abs() < 1e-4, "{avg:?}");
    let want_m = 0.5 * (mean_m + 0.03);
    let want_l = 0.5 * (mean_l + 0.20);
    assert!((avg.average.m_star - want_m).abs() < 5e-5);
    assert!((avg.average.l_star - want_l).abs() < 5e-5);
    // Back-calculation: Coelophysis 13.1 kg, rest MTU length 0.25 m.
    let bw = coelophysis();
    let e = variant4_data_driven(
        "TEST",
        &avg.average,
        "synthetic grid",
        0.25,
        &bw,
        &MuscleTissue::default(),
    )
    .unwrap();
    let m = avg.average.m_star * 13.1;
    let lo = avg.average.l_star * 0.25;
    assert!((e.fmax_n - m * 300_000.0 / (1060.0 * lo)).abs() < 1e-9);
    let f_known = want_m * 13.1 * 300_000.0 / (1060.0 * want_l * 0.25);
    assert!((e.fmax_n - f_known).abs() / f_known < 5e-3, "{}", e.fmax_n);
    assert!(e.provenance.contains("synthetic grid"));
    // The same grid with the default α (all points): the grid fills the square.
    let grid: Vec<_> = pts[..25].to_vec();
    let avg_grid = data_driven_average("GRID", &grid, AlphaChoice::AllPoints, 1e-9).unwrap();
    assert!(
        (avg_grid.average.m_star - 0.03).abs() < 1e-4,
        "{avg_grid:?}"
    );
    assert!(
        (avg_grid.average.l_star - 0.20).abs() < 1e-4,
        "{avg_grid:?}"
    );
}

#[test]
fn variant4_reproduces_table3_cfb_from_its_own_architecture() {
    // Table 3, CFB variant 4: m·cos α = 89.709 g, ℓo = 0.042 m, Fmax = 4.703 BW. Choose a rest
    // length L = 0.2 m, so ℓ* = 0.21, m* = 0.089709/13.1.
    let arch = NormalisedArchitecture {
        m_star: 0.089709 / 13.1,
        l_star: 0.042 / 0.2,
    };
    let e = variant4_data_driven(
        "CFB",
        &arch,
        "Table 3",
        0.2,
        &coelophysis(),
        &MuscleTissue::default(),
    )
    .unwrap();
    assert!((e.fmax_bw - 4.703).abs() < 0.003, "{}", e.fmax_bw);
}

#[test]
fn data_driven_average_needs_three_points() {
    let p = NormalisedArchitecture {
        m_star: 0.01,
        l_star: 0.2,
    };
    let e = data_driven_average("FTE", &[p, p], AlphaChoice::AllPoints, 1e-6).unwrap_err();
    assert!(matches!(e, FmaxError::NotEnoughData { n: 2, .. }));
    assert!(e.to_string().contains("FTE"));
}

#[test]
fn normalisations() {
    assert!((normalised_mass(0.2, 60f64.to_radians(), 10.0) - 0.01).abs() < 1e-12);
    assert!((normalised_fibre_length(0.05, 0.25) - 0.2).abs() < 1e-12);
}
