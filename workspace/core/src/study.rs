//! Running every trial of a study, in parallel, against the plugins it names.

use armbench_plugin_api::PluginKind;
use armbench_plugin_api::host::LoadedPlugin;
use rayon::prelude::*;

use crate::instance_pool::InstancePool;
use crate::plan::Study;
use crate::plugins::Registry;
use crate::trial::{self, RunOptions, TrialError, TrialOutcome, TrialPlugins};

/// Everything the plugins named by a study resolve to.
pub struct StudyPlugins<'r> {
    pub source: &'r LoadedPlugin,
    /// Per exercise, in protocol order.
    pub exercises: Vec<&'r LoadedPlugin>,
    /// Per device, in protocol order.
    pub models: Vec<&'r LoadedPlugin>,
}

impl<'r> StudyPlugins<'r> {
    /// Looks up every plugin; returns every one that is missing, each with its protocol field.
    pub fn resolve(study: &Study, registry: &'r Registry) -> Result<Self, Vec<(String, String)>> {
        let mut missing = Vec::new();
        let source = registry
            .get(PluginKind::Source, &study.source_plugin)
            .map_err(|e| ("source.plugin".to_string(), e.to_string()));
        let exercises: Vec<_> = study
            .exercises
            .iter()
            .enumerate()
            .map(|(i, e)| {
                registry
                    .get(PluginKind::Exercise, &e.plugin)
                    .map_err(|err| (format!("exercises[{i}].plugin"), err.to_string()))
            })
            .collect();
        let models: Vec<_> = study
            .devices
            .iter()
            .enumerate()
            .map(|(i, d)| {
                registry
                    .get(PluginKind::Model, &d.model)
                    .map_err(|err| (format!("devices[{i}].model"), err.to_string()))
            })
            .collect();
        let source = source.map_err(|e| missing.push(e)).ok();
        let exercises: Vec<_> = exercises
            .into_iter()
            .filter_map(|r| r.map_err(|e| missing.push(e)).ok())
            .collect();
        let models: Vec<_> = models
            .into_iter()
            .filter_map(|r| r.map_err(|e| missing.push(e)).ok())
            .collect();
        match source {
            Some(source) if missing.is_empty() => Ok(StudyPlugins {
                source,
                exercises,
                models,
            }),
            _ => Err(missing),
        }
    }

    /// Creates every configured plugin once, so that a bad configuration is found before any trial runs.
    pub fn check_configs(&self, study: &Study) -> Vec<(String, String)> {
        let mut problems = Vec::new();
        for (i, (e, p)) in study.exercises.iter().zip(&self.exercises).enumerate() {
            if let Err(err) = p.instantiate(&e.config) {
                problems.push((format!("exercises[{i}].config"), err.to_string()));
            }
        }
        for (i, (d, p)) in study.devices.iter().zip(&self.models).enumerate() {
            if let Err(err) = p.instantiate(&d.config) {
                problems.push((format!("devices[{i}].config"), err.to_string()));
            }
        }
        let mut seen = Vec::new();
        for t in &study.trials {
            if seen.contains(&&t.source_config) {
                continue;
            }
            seen.push(&t.source_config);
            if let Err(err) = self.source.instantiate(&t.source_config) {
                problems.push((format!("source.config (trial {})", t.id), err.to_string()));
            }
        }
        problems
    }
}

/// Runs every trial; the results come back in plan order, one per trial. A failing trial does not stop the
/// others: the caller decides what a failure means for the study.
pub fn run(
    study: &Study,
    plugins: &StudyPlugins,
    options: RunOptions,
    on_done: &(dyn Fn(&str) + Sync),
) -> Vec<Result<TrialOutcome, TrialError>> {
    let instances = InstancePool::default();
    study
        .trials
        .par_iter()
        .enumerate()
        .map_init(
            || instances.lend(),
            |instances, (index, t)| {
                let p = TrialPlugins {
                    source: plugins.source,
                    exercise: plugins.exercises[t.exercise],
                    model: plugins.models[t.device],
                };
                let outcome = trial::run(study, index, &p, options, instances);
                on_done(&t.id);
                outcome
            },
        )
        .collect()
}
