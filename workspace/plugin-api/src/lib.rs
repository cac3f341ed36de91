//! The armbench plugin ABI: C-shaped descriptors, the safe traits plugin authors implement, and the host's loader.
//!
//! A plugin is a `cdylib` that exports one symbol, [`ENTRY_SYMBOL`], returning a pointer to a
//! [`abi::PluginDescriptor`]. Only strings (pointer + length, UTF-8) and named `f64` columns cross the boundary;
//! configuration and requests travel as JSON text. Authors never touch the raw types: they implement
//! [`Source`], [`Exercise`] or [`Model`] and write one `export_plugin!` line.

pub mod abi;
#[cfg(feature = "host")]
mod elf;
mod export;
#[cfg(feature = "host")]
pub mod host;
pub mod requests;
pub mod table;
mod traits;

pub use abi::{ABI_VERSION, ENTRY_SYMBOL, PluginKind};
pub use requests::{AnglesRequest, CaptureRequest, SegmentParams, SubjectParams, TorqueRequest};
pub use table::Table;
pub use traits::{Exercise, Model, PluginError, Source};

#[doc(hidden)]
pub mod __private {
    pub use crate::export::{
        AsExercise, AsModel, AsSource, Dispatch, create, destroy, release, run,
    };
    pub use serde_json;
}
