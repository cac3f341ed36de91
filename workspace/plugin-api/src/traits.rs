//! The traits plugin authors implement. Plain Rust: no pointers, no `unsafe`.

use crate::requests::{AnglesRequest, CaptureRequest, TorqueRequest};
use crate::table::Table;

/// A plugin's failure, shown to the user with the plugin's name and the trial.
#[derive(Clone, Debug, PartialEq)]
pub struct PluginError(pub String);

impl<T: std::fmt::Display> From<T> for PluginError {
    fn from(value: T) -> Self {
        PluginError(value.to_string())
    }
}

/// Produces a trial's markers: columns `LABEL.x`, `LABEL.y`, `LABEL.z` in metres (NaN for gaps) and `meta`
/// with `rate_hz`. A simulator may add `truth.*` columns with the kinematics it generated.
///
/// For all three traits: `new` receives the plugin's settings and may be called many times, on several threads
/// at once; an instance is used by one thread at a time but may move between threads, hence `Send` (see the
/// [guide](crate::guide), "Threads").
pub trait Source: Sized + Send {
    const NAME: &'static str;
    const VERSION: &'static str;
    fn new(config: &serde_json::Value) -> Result<Self, PluginError>;
    fn capture(&mut self, request: &CaptureRequest) -> Result<Table, PluginError>;
}

/// Turns filtered markers into `theta_u`, `theta_f` (rad, absolute from the downward vertical), one per frame.
/// `meta.driving` names the coordinate whose cycles are the repetitions; `meta.driven_joint` the joint.
pub trait Exercise: Sized + Send {
    const NAME: &'static str;
    const VERSION: &'static str;
    fn new(config: &serde_json::Value) -> Result<Self, PluginError>;
    fn angles(&mut self, request: &AnglesRequest, markers: &Table) -> Result<Table, PluginError>;
}

/// Turns kinematics into the columns of [`crate::requests::torque_columns`], one per input row.
pub trait Model: Sized + Send {
    const NAME: &'static str;
    const VERSION: &'static str;
    fn new(config: &serde_json::Value) -> Result<Self, PluginError>;
    fn torques(
        &mut self,
        request: &TorqueRequest,
        kinematics: &Table,
    ) -> Result<Table, PluginError>;
}
