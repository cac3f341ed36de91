//! Planar multibody inverse dynamics: rigid bodies and zero-free-length springs on a two-link arm.
//!
//! The generalized coordinates are the **absolute** angles θ_u (upper arm) and θ_f (forearm) from the downward
//! vertical, as in `docs/model.md`. Everything here is a pure function of its inputs: no files, no plugins.

pub mod arm;
pub mod chain;
mod geometry;
pub mod lumped;
pub mod motion;

pub use arm::{HandLoad, Segment, two_link_arm};
pub use chain::{Body, Chain, ForceParts, Frame, JointTorques, Point, Sample, Spring};
pub use lumped::{Lumped, Trig};
pub use motion::Motion;

/// Standard gravity, m/s². The paper's numbers (14.92 N·m …) are reproduced with 9.81.
pub const GRAVITY: f64 = 9.81;

#[cfg(test)]
mod tests;
