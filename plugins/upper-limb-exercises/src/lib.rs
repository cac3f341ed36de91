//! Exercise plugin for the paper's three movements: θ_u and θ_f from the eight markers.
//!
//! Joint centres follow the field's conventions: shoulder at RSHO (plus an optional offset), elbow at the midpoint
//! of the epicondyles (RLEL, RMEL), wrist at the midpoint of the styloids (RMWR, RLWR), and the hand point between the
//! wrist centre and RFIN. The plane of the exercise is built from the thorax markers every frame: anterior is the
//! horizontal part of C7→CLAV, up is the lab's +z, and lateral (to the right) is anterior × up.

use armbench_plugin_api::{AnglesRequest, Exercise, PluginError, Table};
use serde::Deserialize;

mod frames;
mod movement;

use frames::{Vec3, marker};
pub use movement::Movement;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    movement: String,
    /// Where the hand point lies from the wrist centre (0) to RFIN (1).
    #[serde(default = "half")]
    hand_fraction: f64,
    /// Added to RSHO to reach the shoulder's centre of rotation, m, in the lab frame.
    #[serde(default)]
    shoulder_offset_m: [f64; 3],
}

fn half() -> f64 {
    0.5
}

pub struct UpperLimbExercises {
    movement: Movement,
    config: Config,
}

pub const MARKERS: [&str; 8] = ["C7", "CLAV", "RSHO", "RLEL", "RMEL", "RMWR", "RLWR", "RFIN"];

impl Exercise for UpperLimbExercises {
    const NAME: &'static str = "upper-limb-exercises";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");

    fn new(config: &serde_json::Value) -> Result<Self, PluginError> {
        let config: Config = serde_json::from_value(config.clone())?;
        let movement = Movement::parse(&config.movement)?;
        if !(0.0..=1.0).contains(&config.hand_fraction) {
            return Err(PluginError(format!(
                "hand_fraction: expected 0 to 1, found {}",
                config.hand_fraction
            )));
        }
        if config.shoulder_offset_m.iter().any(|v| !v.is_finite()) {
            return Err(PluginError(
                "shoulder_offset_m: expected three finite numbers".into(),
            ));
        }
        Ok(UpperLimbExercises { movement, config })
    }

    fn angles(&mut self, request: &AnglesRequest, markers: &Table) -> Result<Table, PluginError> {
        if Movement::parse(&request.movement)? != self.movement {
            return Err(PluginError(format!(
                "configured for `{}` but asked for `{}`",
                self.movement.name(),
                request.movement
            )));
        }
        if let Some(driving) = &request.nominal_deg {
            return Ok(self.nominal(driving));
        }
        let mut m = [[&[][..]; 3]; MARKERS.len()];
        for (columns, name) in m.iter_mut().zip(MARKERS) {
            *columns = marker(markers, name)?;
        }
        let rows = markers.rows()?;
        // Cut to `rows` (every column's length, as `rows` checked), so the loop below needs no bounds checks.
        let m = m.map(|axes| axes.map(|c| &c[..rows.min(c.len())]));
        let at = |k: usize, i: usize| Vec3::new(m[k][0][i], m[k][1][i], m[k][2][i]);
        let offset = Vec3::new(
            self.config.shoulder_offset_m[0],
            self.config.shoulder_offset_m[1],
            self.config.shoulder_offset_m[2],
        );
        let (plane, hand_fraction) = (self.movement.plane(), self.config.hand_fraction);
        // The sides of each angle first, then their arc tangents a column at a time (armbench-trig).
        let mut sides = [(); 4].map(|()| vec![0.0; rows]);
        let [upper_y, upper_x, fore_y, fore_x] = sides.each_mut().map(|s| &mut s[..rows]);
        for i in 0..rows {
            let (c7, clav, rsho) = (at(0, i), at(1, i), at(2, i));
            let elbow = at(3, i).midpoint(&at(4, i));
            let wrist = at(5, i).midpoint(&at(6, i));
            let hand = wrist.lerp(&at(7, i), hand_fraction);
            let shoulder = rsho.add(&offset);
            let plane = frames::exercise_plane(c7, clav, plane);
            (upper_y[i], upper_x[i]) = plane.angle_sides(&shoulder, &elbow);
            (fore_y[i], fore_x[i]) = plane.angle_sides(&elbow, &hand);
        }
        let theta_u = armbench_trig::atan2(&sides[0], &sides[1]);
        let theta_f = armbench_trig::atan2(&sides[2], &sides[3]);
        Ok(self.reply(theta_u, theta_f))
    }
}

impl UpperLimbExercises {
    fn reply(&self, theta_u: Vec<f64>, theta_f: Vec<f64>) -> Table {
        let mut out = Table::new().with_meta(serde_json::json!({
            "driving": self.movement.driving(),
            "driven_joint": self.movement.driven_joint(),
        }));
        out.push("theta_u", theta_u);
        out.push("theta_f", theta_f);
        out
    }

    /// The ideal posture: the raises keep the arm straight, the curl keeps the upper arm vertical.
    fn nominal(&self, driving_deg: &[f64]) -> Table {
        let driving: Vec<f64> = driving_deg.iter().map(|d| d.to_radians()).collect();
        match self.movement {
            Movement::LateralRaise | Movement::FrontRaise => self.reply(driving.clone(), driving),
            Movement::Curl => self.reply(vec![0.0; driving.len()], driving),
        }
    }
}

armbench_plugin_api::export_plugin!(exercise: UpperLimbExercises);

#[cfg(test)]
mod tests;
