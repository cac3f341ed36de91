//! The band on one subject's arm: its length and the generalized force it takes to hold it, from the chain's
//! positions and Jacobians.
//!
//! A band from the anchor A to the hand H pulls H towards A with its tension T(L), L = |H − A|. By virtual work its
//! generalized force on (θ_u, θ_f) is J_Hᵀ T (A − H)/L; the muscles must supply the opposite,
//! Q = J_Hᵀ T (H − A)/L = T ∂L/∂θ, which is the sign the chain's springs have (∂V/∂θ), so it joins the `spring`
//! part of the torques.

use armbench_dynamics::{Chain, Frame, Motion, Point};
use nalgebra::Vector2;

use crate::config::Band;

pub struct Rig<'a> {
    pub band: &'a Band,
    /// The bare arm: only its geometry (positions, Jacobians) is read here.
    pub arm: &'a Chain,
    hand: Point,
    anchor: Point,
    /// Multiplies the band's force law: 1, or what matches the dumbbell.
    pub scale: f64,
}

impl<'a> Rig<'a> {
    /// `hand_length`: elbow to the hand point, where the band is held.
    pub fn new(band: &'a Band, arm: &'a Chain, hand_length: f64) -> Self {
        Rig {
            band,
            arm,
            hand: Point::on(Frame::Fore, hand_length, 0.0),
            anchor: Point::on(Frame::Ground, band.anchor[0], band.anchor[1]),
            scale: 1.0,
        }
    }

    /// The same band with its force law scaled by `scale` instead.
    pub fn scaled(&self, scale: f64) -> Rig<'a> {
        Rig { scale, ..*self }
    }

    /// H − A, m.
    fn span(&self, q: &Vector2<f64>) -> Vector2<f64> {
        self.arm.position(&self.hand, q) - self.arm.position(&self.anchor, q)
    }

    /// The band's length, m.
    pub fn length(&self, q: &Vector2<f64>) -> f64 {
        self.span(q).norm()
    }

    /// The band's tension, N.
    pub fn tension(&self, q: &Vector2<f64>) -> f64 {
        self.scale
            * self
                .band
                .law
                .tension(self.length(q) - self.band.rest_length)
    }

    /// Q = J_Hᵀ T (H − A)/L: what the muscles add to hold the band, N·m per coordinate.
    pub fn force(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let span = self.span(q);
        let length = span.norm();
        let tension = self.tension(q);
        // A slack band pulls nothing; its direction is then irrelevant, and undefined with the hand at A.
        if tension == 0.0 || length == 0.0 {
            return Vector2::zeros();
        }
        self.arm.jacobian(&self.hand, q).transpose() * (span * (tension / length))
    }

    /// The driven joint's moment that holds the band still at driving angle θ, N·m.
    pub fn static_torque(&self, motion: Motion, theta: f64) -> f64 {
        motion
            .direction()
            .dot(&self.force(&motion.coordinates(theta)))
    }
}
