//! The paper's three movements, as the host names them, and the one-degree-of-freedom motion each is.

use armbench_dynamics::Motion;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Movement {
    /// Shoulder abd-add, straight arm: the only movement in which link 2 turns (about z_1*).
    LateralRaise,
    /// Shoulder flx-ext, straight arm.
    FrontRaise,
    /// Elbow flx-ext with the upper arm hanging still.
    Curl,
}

impl Movement {
    pub const ALL: [Movement; 3] = [Movement::LateralRaise, Movement::FrontRaise, Movement::Curl];

    /// For messages: the accepted names, quoted.
    pub const NAMES: &'static str = "`lateral_raise`, `front_raise` or `curl`";

    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            Movement::LateralRaise => "lateral_raise",
            Movement::FrontRaise => "front_raise",
            Movement::Curl => "curl",
        }
    }

    pub fn motion(self) -> Motion {
        match self {
            Movement::LateralRaise | Movement::FrontRaise => Motion::StraightArm,
            Movement::Curl => Motion::Curl,
        }
    }
}
