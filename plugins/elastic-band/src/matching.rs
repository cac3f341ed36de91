//! Setting a band up to resist like a dumbbell: the scale of its force law that makes its peak static
//! driven-joint torque over the exercise's range equal that of a point mass held at the hand.
//!
//! The band's torque is proportional to the scale, so one sweep of the unit band gives it. The match is at the
//! peak, as a trainer picks a band: by how hard the hardest point feels. Where over the range the two peaks lie,
//! and how the curves differ in between, is what the comparison then shows.

use armbench_dynamics::{Body, Chain, Frame, Motion, Point};
use armbench_plugin_api::{PluginError, TorqueRequest};

use crate::config::MatchLoad;
use crate::rig::Rig;

/// Finer than any range needs: a sine-shaped peak read on this grid is within 1e-7 of the true one (1 − cos 0.025°).
const STEP_DEG: f64 = 0.05;

/// The one-degree-of-freedom motion whose static postures the match sweeps, for the movements it knows.
pub fn motion_for(movement: &str) -> Option<Motion> {
    match movement {
        "lateral_raise" | "front_raise" => Some(Motion::StraightArm),
        "curl" => Some(Motion::Curl),
        _ => None,
    }
}

/// The movements [`motion_for`] knows, for messages.
pub const MOVEMENTS: &str =
    "`lateral_raise`, `front_raise` (straight arm) or `curl` (upper arm hanging)";

/// The driving angles of the sweep, degrees, ends included.
pub fn angles(range_deg: [f64; 2]) -> Vec<f64> {
    let [a, b] = range_deg;
    let steps = ((b - a).abs() / STEP_DEG).ceil().max(1.0) as usize;
    (0..=steps)
        .map(|i| a + (b - a) * i as f64 / steps as f64)
        .collect()
}

/// The largest static torque over the sweep, and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    pub torque_nm: f64,
    pub at_deg: f64,
}

fn peak(angles: &[f64], torque: impl Fn(f64) -> f64) -> Peak {
    angles.iter().fold(
        Peak {
            torque_nm: f64::NEG_INFINITY,
            at_deg: f64::NAN,
        },
        |best, &deg| {
            let t = torque(deg.to_radians());
            if t > best.torque_nm {
                Peak {
                    torque_nm: t,
                    at_deg: deg,
                }
            } else {
                best
            }
        },
    )
}

/// The band's peak with its force law scaled as the rig has it.
pub fn band_peak(rig: &Rig, motion: Motion, angles: &[f64]) -> Peak {
    peak(angles, |theta| rig.static_torque(motion, theta))
}

/// A point mass of `kg` at the hand: the dumbbell as the `free-weight` plugin models it.
pub fn dumbbell_peak(request: &TorqueRequest, motion: Motion, angles: &[f64], kg: f64) -> Peak {
    let mut chain = Chain::new(request.subject.upper_arm.length_m, request.gravity);
    chain.bodies.push(Body {
        name: "dumbbell".into(),
        mass: kg,
        inertia: 0.0,
        com: Point::on(Frame::Fore, request.subject.forearm.length_m, 0.0),
    });
    peak(angles, |theta| motion.static_torque(&chain, theta))
}

/// What the match found for one condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Matched {
    pub kg: f64,
    /// The factor on the band's force law.
    pub scale: f64,
    /// The scaled band's peak, equal to the dumbbell's.
    pub band: Peak,
    pub dumbbell: Peak,
}

/// The scale that matches the dumbbell `load` asks for, over `request.range_deg` in `motion`'s postures.
pub fn find(
    rig: &Rig,
    motion: Motion,
    load: MatchLoad,
    request: &TorqueRequest,
) -> Result<Matched, PluginError> {
    if !request.range_deg.iter().all(|a| a.is_finite()) {
        return Err(PluginError(format!(
            "range_deg: expected two finite angles, found {:?}",
            request.range_deg
        )));
    }
    let kg = match load {
        MatchLoad::Kg(kg) => kg,
        MatchLoad::Load => request.load_kg,
    };
    let angles = angles(request.range_deg);
    let dumbbell = dumbbell_peak(request, motion, &angles, kg);
    let unit = rig.scaled(1.0);
    let one = band_peak(&unit, motion, &angles);
    let [from, to] = request.range_deg;
    if one.torque_nm.is_nan() || one.torque_nm <= 0.0 {
        let longest = angles
            .iter()
            .map(|d| unit.length(&motion.coordinates(d.to_radians())))
            .fold(0.0, f64::max);
        let why = if longest <= rig.band.rest_length {
            format!(
                "it is slack over the whole range: at most {longest:.3} m long, its rest length {} m",
                rig.band.rest_length
            )
        } else {
            "from its anchor it never resists the movement".to_string()
        };
        return Err(PluginError(format!(
            "match_dumbbell_kg: no band of this geometry can match a {kg} kg dumbbell over {from}–{to}°, since {why}"
        )));
    }
    // A dumbbell that never resists (0 kg) is matched by no band at all.
    let scale = dumbbell.torque_nm.max(0.0) / one.torque_nm;
    Ok(Matched {
        kg,
        scale,
        band: Peak {
            torque_nm: scale * one.torque_nm,
            at_deg: one.at_deg,
        },
        dumbbell,
    })
}
