//! Free-weight model plugin: a dumbbell held at the hand, on the corrected two-link arm of `docs/model.md`, or
//! with `formulation: printed` on the paper's Eqs 7, 9 and 11 as printed.

mod printed;
#[cfg(test)]
mod tests;

use armbench_dynamics::{HandLoad, Segment, Trig, two_link_arm};
use armbench_plugin_api::model_reply;
use armbench_plugin_api::requests::SegmentParams;
use armbench_plugin_api::{Model, PluginError, Table, TorqueRequest};
use nalgebra::Vector2;
use serde::Deserialize;

use printed::{Arm, Equation};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    /// The dumbbell's own centroidal inertia, kg·m². The paper treats the load as a point mass (0).
    #[serde(default)]
    dumbbell_inertia_kg_m2: f64,
    /// `corrected` (docs/model.md) or `printed` (the paper's equations, errata and all).
    #[serde(default = "corrected")]
    formulation: String,
}

fn corrected() -> String {
    "corrected".into()
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Formulation {
    Corrected,
    Printed,
}

pub struct FreeWeight {
    dumbbell_inertia: f64,
    formulation: Formulation,
}

fn segment(p: &SegmentParams) -> Segment {
    Segment {
        length: p.length_m,
        mass: p.mass_kg,
        com_ratio: p.com_ratio,
        inertia: p.inertia(),
    }
}

fn printed_arm(upper: &Segment, fore: &Segment) -> Arm {
    Arm {
        upper_length: upper.length,
        fore_length: fore.length,
        upper_mass: upper.mass,
        fore_mass: fore.mass,
        upper_com_ratio: upper.com_ratio,
        fore_com_ratio: fore.com_ratio,
        upper_inertia: upper.inertia,
        fore_inertia: fore.inertia,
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
        let formulation = match config.formulation.as_str() {
            "corrected" => Formulation::Corrected,
            "printed" => Formulation::Printed,
            other => {
                return Err(PluginError(format!(
                    "formulation: expected `corrected` or `printed`, found `{other}`"
                )));
            }
        };
        Ok(FreeWeight {
            dumbbell_inertia: config.dumbbell_inertia_kg_m2,
            formulation,
        })
    }

    fn torques(
        &mut self,
        request: &TorqueRequest,
        kinematics: &Table,
    ) -> Result<Table, PluginError> {
        let load = HandLoad {
            mass: request.load_kg,
            inertia: self.dumbbell_inertia,
        };
        let upper = segment(&request.subject.upper_arm);
        let fore = segment(&request.subject.forearm);
        // Reduced to their constants once: a trial has thousands of samples.
        let chain = two_link_arm(upper, fore, Some(load), request.gravity).lumped();
        let bare = two_link_arm(upper, fore, None, request.gravity).lumped();
        let direction = match request.driven_joint.as_str() {
            "shoulder" => Vector2::new(1.0, 1.0),
            "elbow" => Vector2::new(0.0, 1.0),
            other => {
                return Err(PluginError(format!(
                    "driven_joint: expected `shoulder` or `elbow`, found `{other}`"
                )));
            }
        };
        let printed = match self.formulation {
            Formulation::Corrected => None,
            Formulation::Printed => Some(Equation::for_movement(&request.movement)?),
        };
        let arm = printed_arm(&upper, &fore);
        let mut table = model_reply::per_sample(kinematics, |s| {
            let (q, qd, qdd) = (
                Vector2::from(s.q),
                Vector2::from(s.qd),
                Vector2::from(s.qdd),
            );
            let at = chain.sample_with(&bare, &Trig::new(s.sin, s.cos), (&qd, &qdd), &direction);
            let (mut shoulder, mut elbow) = (at.torques.shoulder, at.torques.elbow);
            let mut inertia = at.inertia;
            let mut device = inertia - at.bare_inertia;
            // Only the driven joint has a printed equation; the other joint keeps the corrected model's columns.
            if let Some(equation) = printed {
                let (theta, ddtheta) = match equation {
                    Equation::Raise => (q[0], qdd[0]),
                    Equation::Curl => (q[1], qdd[1]),
                };
                let p = printed::torque(
                    equation,
                    &arm,
                    load.mass,
                    load.inertia,
                    request.gravity,
                    theta,
                    ddtheta,
                );
                let parts = [p.inertial, p.gravity, 0.0];
                match equation {
                    Equation::Raise => shoulder = parts,
                    Equation::Curl => elbow = parts,
                }
                inertia = p.inertia;
                device = p.load_inertia;
            }
            model_reply::Row {
                shoulder,
                elbow,
                inertia_eff: inertia,
                inertia_device: device,
            }
        })?;
        let formulation = match self.formulation {
            Formulation::Corrected => "corrected",
            Formulation::Printed => "printed",
        };
        table.meta = serde_json::json!({ "formulation": formulation });
        Ok(table)
    }
}

armbench_plugin_api::export_plugin!(model: FreeWeight);
