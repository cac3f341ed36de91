//! Free-weight model plugin: a dumbbell held at the hand, on the corrected two-link arm of `docs/model.md`.

use armbench_dynamics::{HandLoad, JointTorques, Segment, two_link_arm};
use armbench_plugin_api::requests::{SegmentParams, kinematic_columns, torque_columns as col};
use armbench_plugin_api::{Model, PluginError, Table, TorqueRequest};
use nalgebra::Vector2;
use serde::Deserialize;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    /// The dumbbell's own centroidal inertia, kg·m². The paper treats the load as a point mass (0).
    #[serde(default)]
    dumbbell_inertia_kg_m2: f64,
}

pub struct FreeWeight {
    config: Config,
}

fn segment(p: &SegmentParams) -> Segment {
    Segment {
        length: p.length_m,
        mass: p.mass_kg,
        com_ratio: p.com_ratio,
        inertia: p.inertia(),
    }
}

impl Model for FreeWeight {
    const NAME: &'static str = "free-weight";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");

    fn new(config: &serde_json::Value) -> Result<Self, PluginError> {
        let config: Config = serde_json::from_value(config.clone())?;
        if !(config.dumbbell_inertia_kg_m2.is_finite() && config.dumbbell_inertia_kg_m2 >= 0.0) {
            return Err(PluginError(format!(
                "dumbbell_inertia_kg_m2: expected a non-negative number, found {}",
                config.dumbbell_inertia_kg_m2
            )));
        }
        Ok(FreeWeight { config })
    }

    fn torques(
        &mut self,
        request: &TorqueRequest,
        kinematics: &Table,
    ) -> Result<Table, PluginError> {
        let load = HandLoad {
            mass: request.load_kg,
            inertia: self.config.dumbbell_inertia_kg_m2,
        };
        let chain = two_link_arm(
            segment(&request.subject.upper_arm),
            segment(&request.subject.forearm),
            Some(load),
            request.gravity,
        );
        let direction = match request.driven_joint.as_str() {
            "shoulder" => Vector2::new(1.0, 1.0),
            "elbow" => Vector2::new(0.0, 1.0),
            other => {
                return Err(PluginError(format!(
                    "driven_joint: expected `shoulder` or `elbow`, found `{other}`"
                )));
            }
        };
        let mut inputs = Vec::with_capacity(6);
        for name in kinematic_columns::ALL {
            inputs.push(kinematics.require(name)?);
        }
        let rows = kinematics.rows()?;
        let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(rows); col::ALL.len()];
        // One row across six columns: an index reads plainer than six zipped iterators.
        #[allow(clippy::needless_range_loop)]
        for i in 0..rows {
            let q = Vector2::new(inputs[0][i], inputs[3][i]);
            let qd = Vector2::new(inputs[1][i], inputs[4][i]);
            let qdd = Vector2::new(inputs[2][i], inputs[5][i]);
            let tau = JointTorques::from_parts(&chain.inverse_dynamics(&q, &qd, &qdd));
            let row = [
                tau.shoulder_total(),
                tau.shoulder[0],
                tau.shoulder[1],
                tau.shoulder[2],
                tau.elbow_total(),
                tau.elbow[0],
                tau.elbow[1],
                tau.elbow[2],
                chain.inertia_along(&q, &direction),
            ];
            for (column, value) in out.iter_mut().zip(row) {
                column.push(value);
            }
        }
        let mut table = Table::new();
        for (name, values) in col::ALL.iter().zip(out) {
            table.push(*name, values);
        }
        Ok(table)
    }
}

armbench_plugin_api::export_plugin!(model: FreeWeight);

#[cfg(test)]
mod tests {
    use super::*;
    use armbench_plugin_api::SubjectParams;

    fn request(load: f64, joint: &str) -> TorqueRequest {
        let seg = |l, m, c, k| SegmentParams {
            length_m: l,
            mass_kg: m,
            com_ratio: c,
            gyration_ratio: k,
        };
        TorqueRequest {
            trial_id: "t".into(),
            subject: SubjectParams {
                id: "male".into(),
                sex: "male".into(),
                body_mass_kg: 77.0,
                upper_arm: seg(0.280, 2.09, 0.5772, 0.285),
                forearm: seg(0.352, 1.25, 0.4574, 0.276),
            },
            movement: "lateral_raise".into(),
            load_kg: load,
            driven_joint: joint.into(),
            gravity: 9.81,
        }
    }

    fn still_at(theta_u: f64, theta_f: f64) -> Table {
        let mut t = Table::new();
        for (name, v) in kinematic_columns::ALL
            .iter()
            .zip([theta_u, 0.0, 0.0, theta_f, 0.0, 0.0])
        {
            t.push(*name, vec![v]);
        }
        t
    }

    #[test]
    fn static_arm_at_90_degrees_needs_the_papers_14_92_nm() {
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut plugin = FreeWeight::new(&serde_json::json!({})).expect("config");
        let out = plugin
            .torques(&request(1.0, "shoulder"), &still_at(half_pi, half_pi))
            .expect("torques");
        let tau = out.get(col::SHOULDER).expect("column")[0];
        assert!((tau - 14.92).abs() < 0.005, "{tau}");
        assert_eq!(out.get(col::SHOULDER_INERTIAL).expect("column")[0], 0.0);
        assert_eq!(out.get(col::SHOULDER_SPRING).expect("column")[0], 0.0);
    }

    #[test]
    fn effective_inertia_of_the_dumbbell_alone_is_fh_d_squared() {
        // Fig. 7 (model.md): 1 kg at d = 632 mm about the shoulder is 399,424 kg·mm²; 3 kg at 352 mm about the elbow 371,712.
        let mut plugin = FreeWeight::new(&serde_json::json!({})).expect("config");
        let arm_only = plugin
            .torques(&request(0.0, "shoulder"), &still_at(0.3, 0.3))
            .expect("torques");
        let with_1kg = plugin
            .torques(&request(1.0, "shoulder"), &still_at(0.3, 0.3))
            .expect("torques");
        let dumbbell = with_1kg.get(col::INERTIA).expect("column")[0]
            - arm_only.get(col::INERTIA).expect("column")[0];
        assert!(
            (dumbbell * 1e6 - 399_424.0).abs() < 0.5,
            "{}",
            dumbbell * 1e6
        );
        let arm_only = plugin
            .torques(&request(0.0, "elbow"), &still_at(0.0, 0.3))
            .expect("torques");
        let with_3kg = plugin
            .torques(&request(3.0, "elbow"), &still_at(0.0, 0.3))
            .expect("torques");
        let dumbbell = with_3kg.get(col::INERTIA).expect("column")[0]
            - arm_only.get(col::INERTIA).expect("column")[0];
        assert!(
            (dumbbell * 1e6 - 371_712.0).abs() < 0.5,
            "{}",
            dumbbell * 1e6
        );
    }

    #[test]
    fn unknown_configuration_is_refused() {
        assert!(FreeWeight::new(&serde_json::json!({"mass": 3})).is_err());
        assert!(FreeWeight::new(&serde_json::json!({"dumbbell_inertia_kg_m2": -1.0})).is_err());
    }
}
