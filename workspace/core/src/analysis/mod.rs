//! The study's questions beyond the torques: SPM{t} of the curves (`spm`), the anthropometric uncertainty
//! (`uncertainty`) and the overload check (`overload`), with their protocol settings (`settings`).

pub mod overload;
pub mod settings;
pub mod spm;
pub mod uncertainty;

pub use settings::{Overload, Statistics, Uncertainty};
