//! One-degree-of-freedom motions of the two-link arm, each driven by a single angle θ: the straight-arm raise
//! (θ_u = θ_f = θ, about the shoulder) and the curl (θ_u ≡ 0, θ_f = θ, about the elbow).

use nalgebra::Vector2;

use crate::chain::{Chain, ForceParts};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Upper arm and forearm turn together about the shoulder: the lateral and the front raise.
    StraightArm,
    /// The upper arm hangs still and the forearm turns about the elbow.
    Curl,
}

impl Motion {
    /// s with (θ_u, θ_f) = s θ. By virtual work the moment of the driven joint is sᵀQ, and sᵀ M s is the inertia
    /// felt there.
    pub fn direction(self) -> Vector2<f64> {
        match self {
            Motion::StraightArm => Vector2::new(1.0, 1.0),
            Motion::Curl => Vector2::new(0.0, 1.0),
        }
    }

    /// (θ_u, θ_f) at driving angle θ; also maps rates and accelerations, since the map is linear.
    pub fn coordinates(self, theta: f64) -> Vector2<f64> {
        self.direction() * theta
    }

    /// The driven joint's moment as (inertial, gravity, spring).
    pub fn driven_parts(self, parts: &ForceParts) -> [f64; 3] {
        let s = self.direction();
        [
            s.dot(&parts.inertial),
            s.dot(&parts.gravity),
            s.dot(&parts.spring),
        ]
    }

    /// The driven joint's moment needed to hold the chain still at driving angle θ: gravity plus springs.
    pub fn static_torque(self, chain: &Chain, theta: f64) -> f64 {
        let q = self.coordinates(theta);
        self.direction()
            .dot(&(chain.gravity_forces(&q) + chain.spring_forces(&q)))
    }

    /// The inertia about the driven joint at driving angle θ.
    pub fn inertia(self, chain: &Chain, theta: f64) -> f64 {
        chain.inertia_along(&self.coordinates(theta), &self.direction())
    }
}
