//! Marker positions from the kinematics, with noise and gaps. Lab frame: x to the subject's right, y anterior,
//! z up, metres.

use armbench_plugin_api::{CaptureRequest, PluginError, Table};

use crate::motion::{Kinematics, Plan};
use crate::rng::SplitMix;
use crate::{Config, FailureKind};

/// Half the distance between the epicondyles and between the styloids, and the wrist-to-hand and hand-to-RFIN
/// distances. Typical adult values; the analysis uses only midpoints and directions, so they do not bias angles.
const EPICONDYLE_HALF_WIDTH: f64 = 0.035;
const STYLOID_HALF_WIDTH: f64 = 0.025;
const HAND_HALF_LENGTH: f64 = 0.04;

/// Markers whose gaps the simulator may punch: the arm, not the thorax.
const GAP_MARKERS: [&str; 6] = ["RSHO", "RLEL", "RMEL", "RMWR", "RLWR", "RFIN"];

/// `movement` is the request's, or `simulate_as` in its place.
pub fn place(
    config: &Config,
    request: &CaptureRequest,
    movement: &str,
    kinematics: &Kinematics,
    rng: &mut SplitMix,
) -> Result<Table, PluginError> {
    let (horizontal, normal) = match movement {
        "lateral_raise" => ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        _ => ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    };
    let s = config.shoulder_m;
    let ru = request.subject.upper_arm.length_m;
    let rf = request.subject.forearm.length_m;
    let on_link = |base: [f64; 3], length: f64, theta: f64| {
        [
            base[0] + length * theta.sin() * horizontal[0],
            base[1] + length * theta.sin() * horizontal[1],
            base[2] - length * theta.cos(),
        ]
    };
    let beside = |p: [f64; 3], k: f64| {
        [
            p[0] + k * normal[0],
            p[1] + k * normal[1],
            p[2] + k * normal[2],
        ]
    };
    let c7 = [s[0] - 0.18, s[1] - 0.07, s[2] + 0.06];
    let clav = [s[0] - 0.18, s[1] + 0.07, s[2] - 0.02];
    let frames = kinematics.theta_u[0].len();
    let mut columns: Vec<(String, Vec<f64>)> = Vec::new();
    for name in &request.markers {
        for axis in ["x", "y", "z"] {
            columns.push((format!("{name}.{axis}"), Vec::with_capacity(frames)));
        }
    }
    let sigma = config.noise_mm / 1000.0;
    for i in 0..frames {
        let (tu, tf) = (kinematics.theta_u[0][i], kinematics.theta_f[0][i]);
        let elbow = on_link(s, ru, tu);
        let wrist = on_link(elbow, rf - HAND_HALF_LENGTH, tf);
        for (k, name) in request.markers.iter().enumerate() {
            let p = match name.as_str() {
                "C7" => c7,
                "CLAV" => clav,
                "RSHO" => s,
                "RLEL" => beside(elbow, EPICONDYLE_HALF_WIDTH),
                "RMEL" => beside(elbow, -EPICONDYLE_HALF_WIDTH),
                "RMWR" => beside(wrist, STYLOID_HALF_WIDTH),
                "RLWR" => beside(wrist, -STYLOID_HALF_WIDTH),
                "RFIN" => on_link(elbow, rf + HAND_HALF_LENGTH, tf),
                other => {
                    return Err(PluginError(format!(
                        "cannot simulate marker `{other}`: it simulates C7, CLAV, RSHO, RLEL, RMEL, RMWR, RLWR, RFIN"
                    )));
                }
            };
            for axis in 0..3 {
                columns[3 * k + axis].1.push(p[axis] + sigma * rng.normal());
            }
        }
    }
    let mut table = Table::new();
    table.columns = columns.into_iter().map(|(n, v)| (n, v.into())).collect();
    Ok(table)
}

fn blank(table: &mut Table, marker: &str, from: usize, to: usize) {
    for axis in ["x", "y", "z"] {
        let name = format!("{marker}.{axis}");
        if let Some((_, values)) = table.columns.iter_mut().find(|(n, _)| *n == name) {
            let end = to.min(values.len());
            for v in &mut values[from.min(end)..end] {
                *v = f64::NAN;
            }
        }
    }
}

pub fn punch_gaps(
    config: &Config,
    plan: &Plan,
    rate_hz: f64,
    table: &mut Table,
    rng: &mut SplitMix,
) {
    let frames = table.rows().unwrap_or(0);
    let present: Vec<&str> = GAP_MARKERS
        .iter()
        .copied()
        .filter(|m| table.get(&format!("{m}.x")).is_some())
        .collect();
    if frames > 0 && !present.is_empty() {
        for _ in 0..config.gaps {
            let marker = present[(rng.next_u64() % present.len() as u64) as usize];
            let length = rng.between(config.gap_frames[0], config.gap_frames[1]) as usize;
            // Keep gaps away from the very ends, where no valid frames lie on both sides to fill from.
            let start =
                3 + (rng.next_u64() % (frames.saturating_sub(length + 6).max(1) as u64)) as usize;
            blank(table, marker, start, start + length);
        }
    }
    for rep in plan
        .reps
        .iter()
        .filter(|r| r.failure == Some(FailureKind::LongGap))
    {
        let centre = ((rep.start + rep.lift) * rate_hz).round() as usize;
        let half = (0.15 * rate_hz).round() as usize;
        blank(table, "RLEL", centre.saturating_sub(half), centre + half);
        blank(table, "RMEL", centre.saturating_sub(half), centre + half);
    }
}
