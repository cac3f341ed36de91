//! The human arm of the paper as a [`Chain`]: two segments and an optional load held at the hand.

use crate::chain::{Body, Chain, Frame, Point};

/// One segment's inertial parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub length: f64,
    pub mass: f64,
    /// COM distance from the proximal joint over `length` (ζ for the upper arm, ξ for the forearm).
    pub com_ratio: f64,
    /// Centroidal moment of inertia, kg·m².
    pub inertia: f64,
}

/// A load held at the hand point H, at the forearm's full length from the elbow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandLoad {
    pub mass: f64,
    /// Centroidal inertia of the load itself (a point mass has 0).
    pub inertia: f64,
}

/// Upper arm and forearm as bodies on a chain, plus the hand load if any.
pub fn two_link_arm(upper: Segment, fore: Segment, load: Option<HandLoad>, gravity: f64) -> Chain {
    let mut chain = Chain::new(upper.length, gravity);
    chain.bodies.push(Body {
        name: "upper arm".into(),
        mass: upper.mass,
        inertia: upper.inertia,
        com: Point::on(Frame::Upper, upper.com_ratio * upper.length, 0.0),
    });
    chain.bodies.push(Body {
        name: "forearm".into(),
        mass: fore.mass,
        inertia: fore.inertia,
        com: Point::on(Frame::Fore, fore.com_ratio * fore.length, 0.0),
    });
    if let Some(load) = load {
        chain.bodies.push(Body {
            name: "hand load".into(),
            mass: load.mass,
            inertia: load.inertia,
            com: Point::on(Frame::Fore, fore.length, 0.0),
        });
    }
    chain
}
