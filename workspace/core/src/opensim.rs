//! OpenSim's text formats: joint angles as `.mot` and joint torques as `.sto`, one pair per trial, so results
//! open in OpenSim beside its own inverse-dynamics output.

use std::io::{self, Write};

use armbench_plugin_api::requests::torque_columns;

use crate::trial::TrialSeries;

/// OpenSim's header: the name, then `version`, `nRows`, `nColumns` (time included), `inDegrees`, `endheader`.
fn table(
    out: &mut impl Write,
    name: &str,
    in_degrees: bool,
    columns: &[(&str, Vec<f64>)],
    time: &[f64],
) -> io::Result<()> {
    writeln!(out, "{name}")?;
    writeln!(out, "version=1")?;
    writeln!(out, "nRows={}", time.len())?;
    writeln!(out, "nColumns={}", columns.len() + 1)?;
    writeln!(out, "inDegrees={}", if in_degrees { "yes" } else { "no" })?;
    writeln!(out, "endheader")?;
    write!(out, "time")?;
    for (c, _) in columns {
        write!(out, "\t{c}")?;
    }
    writeln!(out)?;
    for (i, t) in time.iter().enumerate() {
        write!(out, "{t:.6}")?;
        for (_, v) in columns {
            // OpenSim reads NaN for a missing value.
            match v[i] {
                x if x.is_finite() => write!(out, "\t{x:.8}")?,
                _ => write!(out, "\tNaN")?,
            }
        }
        writeln!(out)?;
    }
    Ok(())
}

/// The coordinates in degrees: both absolute angles and the elbow's relative one.
pub fn write_mot(out: &mut impl Write, name: &str, s: &TrialSeries) -> io::Result<()> {
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<f64>>();
    let elbow: Vec<f64> = s.kinematics[3]
        .iter()
        .zip(&s.kinematics[0])
        .map(|(f, u)| (f - u).to_degrees())
        .collect();
    table(
        out,
        name,
        true,
        &[
            ("upper_arm_angle", deg(&s.kinematics[0])),
            ("forearm_angle", deg(&s.kinematics[3])),
            ("elbow_flexion", elbow),
        ],
        &s.time_s,
    )
}

/// Net joint moments in N·m, named as OpenSim names inverse-dynamics output (`<coordinate>_moment`), with their
/// inertial, gravity and spring parts.
pub fn write_sto(out: &mut impl Write, name: &str, s: &TrialSeries) -> io::Result<()> {
    let names = [
        "shoulder_moment",
        "shoulder_moment_inertial",
        "shoulder_moment_gravity",
        "shoulder_moment_spring",
        "elbow_flexion_moment",
        "elbow_flexion_moment_inertial",
        "elbow_flexion_moment_gravity",
        "elbow_flexion_moment_spring",
    ];
    let columns: Vec<(&str, Vec<f64>)> = names
        .iter()
        .zip(&s.torques[..8])
        .map(|(n, v)| (*n, v.clone()))
        .collect();
    debug_assert_eq!(torque_columns::ALL[4], torque_columns::ELBOW);
    table(out, name, false, &columns, &s.time_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mot_header_counts_rows_and_columns_and_angles_are_degrees() {
        let s = TrialSeries {
            time_s: vec![0.0, 0.01],
            kinematics: [
                vec![0.0, std::f64::consts::FRAC_PI_2],
                vec![0.0; 2],
                vec![0.0; 2],
                vec![0.0, std::f64::consts::PI],
                vec![0.0; 2],
                vec![0.0; 2],
            ],
            torques: Default::default(),
        };
        let mut out = Vec::new();
        write_mot(&mut out, "t", &s).expect("write");
        let text = String::from_utf8(out).expect("utf-8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[2], "nRows=2");
        assert_eq!(lines[3], "nColumns=4");
        assert_eq!(lines[4], "inDegrees=yes");
        assert_eq!(lines[5], "endheader");
        assert_eq!(
            lines[6],
            "time\tupper_arm_angle\tforearm_angle\telbow_flexion"
        );
        assert_eq!(lines[8], "0.010000\t90.00000000\t180.00000000\t90.00000000");
    }
}
