//! The fitted slide-screw settings against hand calculations. In every movement here the links' moment, the
//! spring's and the dumbbell's all go as sin θ, so the least-squares setting is exact and solves
//! g (m d − Σ m_i d_i) = (spring torque per metre of setting): l = g (m d − Σ m_i d_i) / lever.

use armbench_plugin_api::requests::SettingReport;
use serde_json::json;

use super::*;
use crate::config::Device;
use crate::fit::Match;
use crate::geometry::Rig;

fn report(out: &Table) -> SettingReport {
    let settings = out.meta["settings"].as_array().expect("settings");
    assert_eq!(settings.len(), 1, "{}", out.meta);
    serde_json::from_value(settings[0].clone()).expect("a SettingReport")
}

fn fitted(config: Value, subject: SubjectParams, movement: &str, load: f64) -> SettingReport {
    let out = run(
        config,
        &request(subject, movement, load),
        &motion_rows(movement, &[[0.4, 0.0, 0.0]]),
    );
    report(&out)
}

fn error(config: Value, subject: SubjectParams, movement: &str, load: f64) -> String {
    match try_run(
        config,
        &request(subject, movement, load),
        &motion_rows(movement, &[[0.4, 0.0, 0.0]]),
    ) {
        Ok(out) => panic!("accepted: {}", out.meta),
        Err(e) => e.0,
    }
}

#[test]
fn curl_male_1_kg_is_the_hand_calculation() {
    // l_SA3 = g (1 kg · r_f − ½ m_4 l_4) / (K3 l_EB3) = 9.81 (0.352 − 0.5 · 0.867 · 0.352) / (690 · 0.150) m = 18.90 mm.
    let r = fitted(json!({}), male(), "curl", 1.0);
    let fitted = r.fitted.expect("a fit");
    assert!((fitted - 18.90).abs() < 0.005, "{fitted}");
    assert!(r.fitted_rms_nm.expect("rms") < 1e-9, "{r:?}");
    assert_eq!(r.source, "fitted");
    assert_eq!(r.used, fitted);
    assert!(r.feasible);
    assert_eq!(
        (r.element.as_str(), r.parameter.as_str(), r.unit.as_str()),
        ("K3", "l_SA3", "mm")
    );
    assert_eq!(r.limits, [1.0, 160.0]);
}

#[test]
fn k2_setting_grows_by_g_over_k2_per_kg() {
    // With B2 at the hand end of link 4 (l_4 = r_f for the male), K2 l_SA2 acts as a weight at the hand: each kg
    // more needs Δl_SA2 = g / K2 = 9.81 / 490 m = 20.0 mm, Table 3's slope.
    let one = fitted(json!({}), male(), "front_raise", 1.0);
    let three = fitted(json!({}), male(), "front_raise", 3.0);
    let slope = (three.fitted.expect("fit") - one.fitted.expect("fit")) / 2.0;
    assert!((slope - 9.81 / 490.0 * 1e3).abs() < 1e-9, "{slope}");
    assert!((slope - 20.0).abs() < 0.05, "{slope}");
}

/// Hand calculations (l = g (m d − Σ m_i d_i) / lever, lengths in m, result in mm), with
///   links, lateral raise: 3.47·0.2556 + 0.716·r_u/2 + 0.867 (r_u + l_4/2); lever K1 l_PB1 = 1421 · 0.155
///   links, front raise:   0.716·r_u/2 + 0.867 (r_u + l_4/2);              lever K2 (r_u + l_4) = 490 (r_u + l_4)
///   links, curl:          0.867 l_4/2;                                    lever K3 l_EB3 = 690 · 0.150
/// male r_u, r_f, l_4 = 0.280, 0.352, 0.352; female 0.263, 0.335, 0.309:
///   male links 1.382524 / 0.495592 / 0.152592 kg·m, female 1.343058 / 0.456126 / 0.133952 kg·m.
#[test]
fn fitted_settings_for_both_subjects_three_movements_1_and_3_kg() {
    let cases = [
        (male(), "lateral_raise", 1.0, -33.428, false),
        (male(), "lateral_raise", 3.0, 22.870, true),
        (male(), "front_raise", 1.0, 4.321, true),
        (male(), "front_raise", 3.0, 44.362, true),
        (male(), "curl", 1.0, 18.900, true),
        (male(), "curl", 3.0, 85.627, true),
        (female(), "lateral_raise", 1.0, -33.184, false),
        (female(), "lateral_raise", 3.0, 20.085, true),
        (female(), "front_raise", 1.0, 4.966, true),
        (female(), "front_raise", 3.0, 46.827, true),
        (female(), "curl", 1.0, 19.056, true),
        (female(), "curl", 3.0, 82.560, true),
    ];
    for (subject, movement, load, expected, feasible) in cases {
        // Table 3's settings listed, so that the infeasible fits still run.
        let config = json!({
            "forearm_link_mm": { "female": 309 },
            "settings": [
                { "subject": "male", "load_kg": 1, "l_CA1_mm": 5, "l_SA2_mm": 9, "l_SA3_mm": 15 },
                { "subject": "female", "load_kg": 1, "l_CA1_mm": 4, "l_SA2_mm": 10, "l_SA3_mm": 14 },
            ],
        });
        let label = format!("{} {movement} {load} kg", subject.id);
        let r = fitted(config, subject, movement, load);
        let got = r.fitted.expect("a fit");
        assert!(
            (got - expected).abs() < 0.001,
            "{label}: {got} vs {expected}"
        );
        assert_eq!(r.feasible, feasible, "{label}");
        assert!(r.fitted_rms_nm.expect("rms") < 1e-9, "{label}");
        assert_eq!(
            r.source,
            if load == 1.0 { "protocol" } else { "fitted" },
            "{label}"
        );
    }
}

#[test]
fn male_lateral_raise_at_1_kg_is_infeasible() {
    // The links' static moment: 3.47·0.2556 + ½·0.716·0.280 + 0.867·(0.280 + 0.176) = 1.3825 kg·m, a dumbbell's
    // 1 kg · 0.632 m = 0.632: l_CA1 = (0.632 − 1.3825) · 9.81 / (1421 · 0.155) m = −33.4 mm, and the links alone are
    // worth 1.3825 / 0.632 = 2.19 kg at the hand.
    let listed = json!({ "settings": [{ "subject": "male", "load_kg": 1, "l_CA1_mm": 5 }] });
    let r = fitted(listed, male(), "lateral_raise", 1.0);
    assert!(!r.feasible);
    assert!((r.fitted.expect("fit") + 33.43).abs() < 0.01, "{r:?}");
    assert_eq!((r.source.as_str(), r.used), ("protocol", 5.0));
    // At 5 mm the exo resists like 2.19 kg + 5 mm · 220.255 N / (9.81 · 0.632 m) = 2.37 kg, 1.37 kg too much:
    // RMS over 0-90° of 1.37 · 9.81 · 0.632 · sin θ is that amplitude / √2 (91 points: within 1 %).
    let amplitude = (1.3825 + 0.005 * 1421.0 * 0.155 / 9.81 - 0.632) * 9.81;
    assert!(
        (r.used_rms_nm / (amplitude / 2f64.sqrt()) - 1.0).abs() < 0.01,
        "{}",
        r.used_rms_nm
    );
    let note = r.note.expect("a note");
    assert!(note.contains("2.19 kg dumbbell"), "{note}");

    let message = error(json!({}), male(), "lateral_raise", 1.0);
    for needle in [
        "K1 setting l_CA1 for subject `male`, lateral_raise, 1 kg",
        "-33.4 mm",
        "1-160 mm",
        "the exoskeleton's own links already weigh as much as a 2.19 kg dumbbell at the hand in this movement, \
         so no l_CA1 ≥ 1 mm can emulate 1 kg",
        "under `settings`",
    ] {
        assert!(message.contains(needle), "{needle:?} not in {message}");
    }
}

#[test]
fn other_reasons_for_an_infeasible_fit_are_named() {
    // 10 kg curl: needs 18.90 + 9 · 9.81 · 0.352 / 103.5 · 1e3 = 319 mm; at 160 mm the exo is worth
    // (0.152592 · 9.81 + 103.5 · 0.160) / (9.81 · 0.352) = 5.23 kg.
    let message = error(json!({}), male(), "curl", 10.0);
    assert!(
        message.contains(
            "even at l_SA3 = 160 mm the exoskeleton resists only as much as a 5.23 kg dumbbell"
        ),
        "{message}"
    );
    // 0.8 kg front raise: l_SA2 = 9.81 (0.8 · 0.632 − 0.495592) / (490 · 0.632) = 0.32 mm, short of the 1 mm stop.
    let message = error(json!({}), male(), "front_raise", 0.8);
    assert!(
        message.contains("needs l_SA2 = 0.3 mm, closer to the zero position than the slide screw's lowest setting of 1 mm"),
        "{message}"
    );
    // K3 as printed resists at the zero position already: (0.152592 · 9.81 + 690 · 0.150 · 0.280) / (9.81 · 0.352)
    // = 8.83 kg, so no 1 or 3 kg curl.
    let message = error(
        json!({ "K3": { "geometry": "printed" } }),
        male(),
        "curl",
        3.0,
    );
    assert!(
        message.contains(
            "links and the spring at its zero position already resist as much as a 8.83 kg dumbbell"
        ),
        "{message}"
    );
}

#[test]
fn spring_torque_is_affine_in_the_setting() {
    // Two evaluations define the fit's line; a third setting, evaluated on the chain afresh, must lie on it.
    for movement in ["lateral_raise", "front_raise", "curl"] {
        for geometry in ["upper_arm", "printed"] {
            let config = json!({
                "forearm_link_mm": { "female": 309 },
                "K1": { "l_CP_mm": 30 },
                "K3": { "geometry": geometry },
            });
            let device = Device::read(&config).expect("config");
            let req = request(female(), movement, 2.0);
            let rig = Rig::new(&device, &req);
            let spec = rig.engaged().expect("a spring");
            let motion = rig.movement.expect("known").motion();
            let m = Match::new(&rig, spec, motion, 2.0, req.range_deg);
            for setting in [0.0137, 0.0871, 0.1555] {
                let chain = rig.device_chain(Some((spec, setting)));
                let fresh: Vec<f64> = crate::fit::angles(req.range_deg)
                    .into_iter()
                    .map(|th| motion.static_torque(&chain, th))
                    .collect();
                for (a, b) in fresh.iter().zip(m.device_torque(setting)) {
                    assert!(
                        close(*a, b, 1e-12),
                        "{movement} {geometry} {setting}: {a} vs {b}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_listed_setting_wins_over_the_fit() {
    let config = json!({ "settings": [{ "subject": "male", "load_kg": 3, "l_SA3_mm": 82 }] });
    let r = fitted(config, male(), "curl", 3.0);
    assert_eq!((r.source.as_str(), r.used), ("protocol", 82.0));
    assert!((r.fitted.expect("fit") - 85.627).abs() < 0.001);
    // Table 3's 82 mm is 3.627 mm short of the fit: the exo falls short by 690 · 0.150 · 0.003627 N·m · sin θ_f, so
    // the RMS is that amplitude times the RMS of sin θ over the fit's samples of 0-130°.
    let shortfall = 690.0 * 0.150 * (85.627 - 82.0) * 1e-3;
    let thetas = crate::fit::angles([0.0, 130.0]);
    let rms_sin =
        (thetas.iter().map(|t| t.sin().powi(2)).sum::<f64>() / thetas.len() as f64).sqrt();
    assert!(
        (r.used_rms_nm - shortfall * rms_sin).abs() < 1e-3,
        "{}",
        r.used_rms_nm
    );
    // A different load for the same subject is not that entry.
    let other = fitted(
        json!({ "settings": [{ "subject": "male", "load_kg": 3, "l_SA3_mm": 82 }] }),
        male(),
        "curl",
        1.0,
    );
    assert_eq!(other.source, "fitted");
}
