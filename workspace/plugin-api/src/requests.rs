//! What the host asks of each kind of plugin. These travel as JSON, so adding an optional field is compatible;
//! renaming or removing one is an ABI change.

use serde::{Deserialize, Serialize};

/// One body segment, every value resolved (de Leva defaults already applied by the host).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentParams {
    /// Proximal joint to distal joint (for the forearm: elbow to the hand point), m.
    pub length_m: f64,
    pub mass_kg: f64,
    /// Centre of mass from the proximal joint, as a fraction of `length_m`.
    pub com_ratio: f64,
    /// Centroidal radius of gyration, as a fraction of `length_m`.
    pub gyration_ratio: f64,
}

impl SegmentParams {
    /// Centroidal moment of inertia, kg·m².
    pub fn inertia(&self) -> f64 {
        let k = self.gyration_ratio * self.length_m;
        self.mass_kg * k * k
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubjectParams {
    pub id: String,
    pub sex: String,
    pub body_mass_kg: f64,
    pub upper_arm: SegmentParams,
    pub forearm: SegmentParams,
}

/// Asks a source plugin for one trial's markers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaptureRequest {
    /// `subject/exercise/device/load`, for messages.
    pub trial_id: String,
    pub subject: SubjectParams,
    pub exercise_id: String,
    /// The exercise's movement name, e.g. `lateral_raise`.
    pub movement: String,
    pub device_id: String,
    pub load_kg: f64,
    /// Target range of the driving coordinate, degrees.
    pub range_deg: [f64; 2],
    pub lift_s: f64,
    pub lower_s: f64,
    pub repetitions: u32,
    pub rate_hz: f64,
    /// Marker labels the protocol expects, without subject prefix.
    pub markers: Vec<String>,
    /// Reproducible per-trial seed derived by the host from the protocol's seed and the trial id.
    pub seed: u64,
}

/// Asks an exercise plugin for the generalized coordinates. The input table holds `LABEL.x|y|z` in metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnglesRequest {
    pub trial_id: String,
    pub movement: String,
    pub rate_hz: f64,
}

/// Asks a model plugin for joint torques. The input table holds `theta_u`, `dtheta_u`, `ddtheta_u`, `theta_f`,
/// `dtheta_f`, `ddtheta_f` (rad, rad/s, rad/s²).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueRequest {
    pub trial_id: String,
    pub subject: SubjectParams,
    pub movement: String,
    pub load_kg: f64,
    /// `shoulder` or `elbow`: the joint whose effective inertia is reported.
    pub driven_joint: String,
    pub gravity: f64,
}

/// Column names of a model plugin's reply, in N·m and kg·m².
pub mod torque_columns {
    pub const SHOULDER: &str = "tau_shoulder";
    pub const SHOULDER_INERTIAL: &str = "tau_shoulder_inertial";
    pub const SHOULDER_GRAVITY: &str = "tau_shoulder_gravity";
    pub const SHOULDER_SPRING: &str = "tau_shoulder_spring";
    pub const ELBOW: &str = "tau_elbow";
    pub const ELBOW_INERTIAL: &str = "tau_elbow_inertial";
    pub const ELBOW_GRAVITY: &str = "tau_elbow_gravity";
    pub const ELBOW_SPRING: &str = "tau_elbow_spring";
    pub const INERTIA: &str = "inertia_eff";
    pub const ALL: [&str; 9] = [
        SHOULDER,
        SHOULDER_INERTIAL,
        SHOULDER_GRAVITY,
        SHOULDER_SPRING,
        ELBOW,
        ELBOW_INERTIAL,
        ELBOW_GRAVITY,
        ELBOW_SPRING,
        INERTIA,
    ];
}

/// Column names of the kinematics that exercise plugins return and model plugins receive.
pub mod kinematic_columns {
    pub const THETA_U: &str = "theta_u";
    pub const THETA_F: &str = "theta_f";
    pub const ALL: [&str; 6] = [
        "theta_u",
        "dtheta_u",
        "ddtheta_u",
        "theta_f",
        "dtheta_f",
        "ddtheta_f",
    ];
}
