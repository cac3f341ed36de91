//! Signal processing of the field: short-gap filling, zero-lag Butterworth low-pass, derivatives, Winter's
//! residual analysis and time normalisation. Pure functions on slices; NaN marks a missing sample.

pub mod butterworth;
pub mod derivative;
pub mod gaps;
pub mod normalise;
pub mod residual;
