//! The three movements of the paper and what each implies for the plane and the driving coordinate.

use armbench_plugin_api::PluginError;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Movement {
    /// Shoulder abd-add in the frontal plane, arm straight.
    LateralRaise,
    /// Shoulder flx-ext in the sagittal plane, arm straight.
    FrontRaise,
    /// Elbow flx-ext in the sagittal plane, upper arm vertical.
    Curl,
}

/// The plane an exercise moves in, named by its horizontal axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    /// Horizontal axis: lateral (to the subject's right).
    Frontal,
    /// Horizontal axis: anterior.
    Sagittal,
}

impl Movement {
    pub fn parse(name: &str) -> Result<Self, PluginError> {
        match name {
            "lateral_raise" => Ok(Self::LateralRaise),
            "front_raise" => Ok(Self::FrontRaise),
            "curl" => Ok(Self::Curl),
            other => Err(PluginError(format!(
                "movement: expected one of `lateral_raise`, `front_raise`, `curl`, found `{other}`"
            ))),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::LateralRaise => "lateral_raise",
            Self::FrontRaise => "front_raise",
            Self::Curl => "curl",
        }
    }

    pub fn plane(self) -> Plane {
        match self {
            Self::LateralRaise => Plane::Frontal,
            Self::FrontRaise | Self::Curl => Plane::Sagittal,
        }
    }

    pub fn driving(self) -> &'static str {
        match self {
            Self::LateralRaise | Self::FrontRaise => "theta_u",
            Self::Curl => "theta_f",
        }
    }

    pub fn driven_joint(self) -> &'static str {
        match self {
            Self::LateralRaise | Self::FrontRaise => "shoulder",
            Self::Curl => "elbow",
        }
    }
}
