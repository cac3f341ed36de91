//! Unit vectors of a link at absolute angle θ from the downward vertical.

use nalgebra::Vector2;

/// Along the link, pointing from its proximal joint to its distal end: u(θ) = (sin θ, −cos θ).
pub fn along(theta: f64) -> Vector2<f64> {
    Vector2::new(theta.sin(), -theta.cos())
}

/// Across the link, in the direction of increasing θ: n(θ) = du/dθ = (cos θ, sin θ).
pub fn across(theta: f64) -> Vector2<f64> {
    Vector2::new(theta.cos(), theta.sin())
}
