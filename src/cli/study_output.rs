//! Outputs of a maximal-load study: `results.json`, CSV tables and a summary table on stdout (the
//! figures are in `figures/`).

use std::fmt::Write as _;

use paleomech_engine::optimize::StudyResults;

/// `max_load.csv`: one row per combination.
pub fn combinations_csv(r: &StudyResults) -> String {
    let mut s = String::from(
        "posture,variant,max_vertical_grf_bw,speed_m_s,dimensionless_speed,weak_link,weak_link_coordinate,hip_extensor_activation,knee_extensor_activation,ankle_extensor_activation,mtp_reserve_share,equilibrium_residual_nm,below_one_bw,grf_com_offset_m,error\n",
    );
    let f = |x: Option<f64>| x.map(|v| format!("{v:.6}")).unwrap_or_default();
    for c in &r.combinations {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6e},{}",
            c.posture,
            c.variant,
            f(c.max_vertical_grf_bw),
            f(c.speed_m_s),
            f(c.dimensionless_speed),
            c.weak_link.clone().unwrap_or_default(),
            c.weak_link_coordinate.clone().unwrap_or_default(),
            f(c.mean_extensor_activation.hip),
            f(c.mean_extensor_activation.knee),
            f(c.mean_extensor_activation.ankle),
            f(c.mtp_reserve_share),
            c.equilibrium_residual_nm
                .map(|v| format!("{v:.3e}"))
                .unwrap_or_default(),
            c.below_one_bw,
            c.grf_com_offset_m,
            c.error.clone().unwrap_or_default().replace(',', ";"),
        );
    }
    s
}

/// `activations.csv`: muscles as rows, combinations as columns (the paper's Table S5 analogue).
pub fn activations_csv(r: &StudyResults) -> String {
    let mut s = String::from("muscle");
    for c in &r.combinations {
        let _ = write!(s, ",{}/{}", c.posture, c.variant);
    }
    s.push('\n');
    let muscles: Vec<&String> = r
        .combinations
        .iter()
        .find(|c| !c.activations.is_empty())
        .map(|c| c.activations.keys().collect())
        .unwrap_or_default();
    for m in muscles {
        s.push_str(m);
        for c in &r.combinations {
            match c.activations.get(m) {
                Some(a) => {
                    let _ = write!(s, ",{a:.6}");
                }
                None => s.push(','),
            }
        }
        s.push('\n');
    }
    s
}

/// The human-readable summary printed by `paleomech run`.
pub fn summary_table(r: &StudyResults) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "model {}: {:.2} kg, hip height {:.3} m, {} muscles",
        r.model.name, r.model.mass_kg, r.model.hip_height_m, r.model.muscle_count
    );
    let _ = writeln!(
        s,
        "{:<16} {:<8} {:>9} {:>8} {:>6} {:<14} {:>5} {:>5} {:>5} {:>6}",
        "posture",
        "variant",
        "GRF (BW)",
        "v (m/s)",
        "Û",
        "weak link",
        "hip",
        "knee",
        "ankle",
        "MTP"
    );
    let f = |x: Option<f64>, p: usize| x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "-".into());
    for c in &r.combinations {
        let flag = if c.below_one_bw {
            "  < 1 BW: cannot stand on one leg"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "{:<16} {:<8} {:>9} {:>8} {:>6} {:<14} {:>5} {:>5} {:>5} {:>6}{flag}",
            c.posture,
            c.variant,
            f(c.max_vertical_grf_bw, 3),
            f(c.speed_m_s, 2),
            f(c.dimensionless_speed, 2),
            c.weak_link.clone().unwrap_or_else(|| "-".into()),
            f(c.mean_extensor_activation.hip, 2),
            f(c.mean_extensor_activation.knee, 2),
            f(c.mean_extensor_activation.ankle, 2),
            f(c.mtp_reserve_share, 2),
        );
        if let Some(e) = &c.error {
            let _ = writeln!(s, "    error: {e}");
        }
    }
    if r.combinations
        .iter()
        .any(|c| c.speed_m_s.is_some() && !c.speed_verified)
    {
        let _ = writeln!(
            s,
            "v, Û: provisional — the BIRDS coefficients are a secondary transcription, not yet \
             checked against Bishop et al. (2018) (speed_verified: false)"
        );
    }
    s
}

/// `excursions.csv`: per MTU, its excursion over the ROM beside the published value.
pub fn excursions_csv(r: &StudyResults) -> Option<String> {
    let e = r.excursions.as_ref()?;
    let mut s =
        String::from("mtu,excursion_m,min_length_m,max_length_m,published_m,ratio,crossed\n");
    for x in e {
        let _ = writeln!(
            s,
            "{},{:.6},{:.6},{:.6},{},{},{}",
            x.mtu,
            x.excursion_m,
            x.min_length_m,
            x.max_length_m,
            x.reference_m.map(|v| format!("{v}")).unwrap_or_default(),
            x.reference_m
                .map(|v| format!("{:.3}", x.excursion_m / v))
                .unwrap_or_default(),
            x.crossed.join(" ")
        );
    }
    Some(s)
}

/// One line comparing the excursions with the published values (median and range of the ratio).
pub fn excursion_summary(r: &StudyResults) -> Option<String> {
    let e = r.excursions.as_ref()?;
    let mut ratios: Vec<f64> = e
        .iter()
        .filter_map(|x| x.reference_m.map(|v| x.excursion_m / v))
        .collect();
    if ratios.is_empty() {
        return Some(format!("MTU excursions over the ROM: {} muscles", e.len()));
    }
    ratios.sort_by(f64::total_cmp);
    Some(format!(
        "MTU excursion / published value: median {:.2} (range {:.2}–{:.2}) over {} MTUs",
        ratios[ratios.len() / 2],
        ratios[0],
        ratios[ratios.len() - 1],
        ratios.len()
    ))
}
