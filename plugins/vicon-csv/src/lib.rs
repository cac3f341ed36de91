//! Vicon Nexus CSV source plugin, and the streaming reader behind it.
//!
//! The reader ([`read`], [`read_from`], [`ReadOptions`]) knows nothing of the plugin: another crate can use it
//! to get a file's sections as columns. The plugin ([`ViconCsv`]) turns those into the reply that
//! `armbench_plugin_api::requests::source_meta` describes. [`write_trajectories`] writes the Trajectories
//! section the reader reads, for simulated trials saved as files.

use armbench_plugin_api::{CaptureRequest, PluginError, Source, Table};
use serde::Deserialize;

mod capture;
mod error;
mod grammar;
mod header;
mod reader;
mod reply;
pub mod units;
mod wide;
mod writer;

pub use capture::{Capture, Component, Label, Section, SectionKind};
pub use error::{Problem, ReadError};
pub use grammar::Delimiter;
pub use reader::{ReadOptions, read, read_from};
pub use writer::{TrajectoryExport, WriteError, write_trajectories};

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Keep only this subject's labels (the `Subject` of `Subject:Label`) when a file holds several; their
    /// columns then go without the prefix. Default: every subject, prefixed when there are several.
    #[serde(default)]
    pub subject: Option<String>,
    /// `,` or `;`. Default: detected from the file.
    #[serde(default)]
    pub delimiter: Option<String>,
}

pub struct ViconCsv {
    subject: Option<String>,
    options: ReadOptions,
}

impl Source for ViconCsv {
    const NAME: &'static str = "vicon-csv";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");

    fn new(config: &serde_json::Value) -> Result<Self, PluginError> {
        let config: Config = if config.is_null() {
            Config::default()
        } else {
            serde_json::from_value(config.clone())?
        };
        let delimiter = match config.delimiter.as_deref() {
            None => None,
            Some(text) => Some(Delimiter::from_text(text).ok_or_else(|| {
                PluginError(format!(
                    "delimiter: expected \",\" or \";\", found {text:?}"
                ))
            })?),
        };
        if config
            .subject
            .as_deref()
            .is_some_and(|s| s.trim().is_empty())
        {
            return Err(PluginError(
                "subject: expected a subject name, found an empty text".into(),
            ));
        }
        Ok(ViconCsv {
            subject: config.subject,
            options: ReadOptions { delimiter },
        })
    }

    fn capture(&mut self, request: &CaptureRequest) -> Result<Table, PluginError> {
        let file = request.file.as_deref().ok_or_else(|| {
            PluginError(format!(
                "vicon-csv needs a capture file for trial {}",
                request.trial_id
            ))
        })?;
        let capture = self.options.read(file)?;
        reply::build(capture, self.subject.as_deref(), request.inspect)
    }
}

armbench_plugin_api::export_plugin!(source: ViconCsv);

#[cfg(test)]
mod tests;
