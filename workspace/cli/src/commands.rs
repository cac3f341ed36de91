//! The subcommands.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use armbench_core::output::Staged;
use armbench_core::plan::{Study, load_study};
use armbench_core::plugins::{Registry, search_path};
use armbench_core::protocol::RawProtocol;
use armbench_core::study::{self, StudyPlugins};
use armbench_core::tables;

use crate::design_output;
use crate::diagnostics;
use crate::report_data;

/// Exit code for input the user must fix (protocol, plugins, configuration).
const BAD_INPUT: u8 = 2;
/// Exit code for a failure while running.
const FAILED: u8 = 1;

fn load(protocol: &Path) -> Result<(Study, String), ExitCode> {
    let study = load_study(protocol).map_err(|e| {
        diagnostics::protocol(&e);
        ExitCode::from(BAD_INPUT)
    })?;
    let text = std::fs::read_to_string(protocol).unwrap_or_default();
    Ok((study, text))
}

fn registry(study: &Study, given: &[PathBuf]) -> Registry {
    let mut dirs = given.to_vec();
    dirs.extend(study.plugin_dirs.iter().cloned());
    Registry::discover(&search_path(&dirs))
}

/// Finds and configures every plugin the study names; reports every problem at its protocol field.
fn prepare<'r>(
    study: &Study,
    text: &str,
    registry: &'r Registry,
) -> Result<StudyPlugins<'r>, ExitCode> {
    let plugins = StudyPlugins::resolve(study, registry).map_err(|missing| {
        for (field, e) in &missing {
            diagnostics::at_field(&study.file, text, field, e);
        }
        ExitCode::from(BAD_INPUT)
    })?;
    let problems = plugins.check_configs(study);
    if !problems.is_empty() {
        for (field, message) in &problems {
            let field = field.split(' ').next().unwrap_or(field);
            diagnostics::at_field(&study.file, text, field, message);
        }
        return Err(ExitCode::from(BAD_INPUT));
    }
    Ok(plugins)
}

pub fn check(protocol: &Path, plugin_dirs: &[PathBuf]) -> Result<(), ExitCode> {
    let (study, text) = load(protocol)?;
    let registry = registry(&study, plugin_dirs);
    let plugins = prepare(&study, &text, &registry)?;
    let mut names: Vec<String> = Vec::new();
    for p in std::iter::once(plugins.source)
        .chain(plugins.exercises.iter().copied())
        .chain(plugins.models.iter().copied())
    {
        let name = format!("{} {} ({})", p.name, p.version, p.kind);
        if !names.contains(&name) {
            names.push(name);
        }
    }
    outln!(
        "{}: valid: {} subjects, {} exercises, {} devices, {} trials; plugins: {}",
        protocol.display(),
        study.subjects.len(),
        study.exercises.len(),
        study.devices.len(),
        study.trials.len(),
        names.join(", "),
    );
    Ok(())
}

fn default_out(study: &Study) -> PathBuf {
    study
        .out_dir
        .clone()
        .unwrap_or_else(|| Path::new("reports").join("out").join(&study.id))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Export {
    Opensim,
}

/// One `.mot` and one `.sto` per trial under `opensim/`, named by the trial id with `/` as `_`.
fn export_opensim(
    study: &Study,
    outcomes: &[armbench_core::trial::TrialOutcome],
    dir: &Path,
) -> Result<(), String> {
    use std::io::Write;
    let dir = dir.join("opensim");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for o in outcomes {
        let Some(series) = &o.series else { continue };
        let name = study.trials[o.trial].id.replace('/', "_");
        for (ext, write) in [
            (
                "mot",
                armbench_core::opensim::write_mot as fn(&mut _, &str, &_) -> _,
            ),
            ("sto", armbench_core::opensim::write_sto),
        ] {
            let path = armbench_core::output::inside(&dir, Path::new(&format!("{name}.{ext}")))
                .map_err(|e| e.to_string())?;
            let fail = |e: std::io::Error| format!("{}: {e}", path.display());
            let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(fail)?);
            write(&mut out, &name, series)
                .and_then(|()| out.flush())
                .map_err(fail)?;
        }
    }
    Ok(())
}

pub fn run(
    protocol: &Path,
    out: Option<PathBuf>,
    plugin_dirs: &[PathBuf],
    jobs: Option<usize>,
    export: &[Export],
    stop_on_error: bool,
) -> Result<(), ExitCode> {
    let started = Instant::now();
    let (study, text) = load(protocol)?;
    let registry = registry(&study, plugin_dirs);
    let plugins = prepare(&study, &text, &registry)?;
    let out = out.unwrap_or_else(|| default_out(&study));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| {
            diagnostics::plain(format!("cannot start the worker threads: {e}"));
            ExitCode::from(FAILED)
        })?;
    let results = pool.install(|| {
        let options = armbench_core::trial::RunOptions {
            keep_series: export.contains(&Export::Opensim),
        };
        study::run(&study, &plugins, options, &|_| {})
    });
    let mut outcomes = Vec::new();
    let mut trial_errors = Vec::new();
    for r in results {
        match r {
            Ok(o) => outcomes.push(o),
            Err(e) => trial_errors.push(e),
        }
    }
    // A study with some failed trials still reports the rest, unless the user asked to stop; with none left
    // there is nothing to report.
    if !trial_errors.is_empty() && (stop_on_error || outcomes.is_empty()) {
        for e in &trial_errors {
            diagnostics::plain(e);
        }
        diagnostics::plain(format!(
            "{} of {} trials failed; nothing was written",
            trial_errors.len(),
            study.trials.len()
        ));
        return Err(ExitCode::from(FAILED));
    }
    let mut failures: Vec<armbench_report::FailureEntry> = trial_errors
        .iter()
        .map(|e| armbench_report::FailureEntry {
            what: e.trial_id().to_string(),
            error: e.to_string(),
        })
        .collect();
    let computed = started.elapsed();
    let failed = |what: &str, e: &dyn std::fmt::Display| {
        diagnostics::plain(format!("{what}: {e}"));
        ExitCode::from(FAILED)
    };
    let mut tables =
        tables::build(&study, &outcomes).map_err(|e| failed("building the tables", &e))?;
    let staged = Staged::new(&out).map_err(|e| failed("preparing the output folder", &e))?;
    let table_dir = staged.dir().join("tables");
    std::fs::create_dir_all(&table_dir)
        .map_err(|e| failed(&table_dir.display().to_string(), &e))?;
    tables
        .write(&table_dir)
        .map_err(|e| failed("writing the tables", &e))?;
    if export.contains(&Export::Opensim) {
        export_opensim(&study, &outcomes, staged.dir())
            .map_err(|e| failed("exporting for OpenSim", &e))?;
    }
    let design = match armbench_core::design::analyse(&study, &plugins) {
        Ok(design) => design,
        Err(e) if !failures.is_empty() && !stop_on_error => {
            // The plugin that failed the trials usually fails here too; the report says so instead of vanishing.
            failures.push(armbench_report::FailureEntry {
                what: "design analysis".into(),
                error: e.clone(),
            });
            armbench_core::design::Design::empty(&study.devices[study.reference_device].id)
        }
        Err(e) => return Err(failed("the design analysis", &e)),
    };
    let failed_count = failures.len();
    let (data, figures) =
        report_data::build(&study, &plugins, &outcomes, &tables, &design, failures)
            .map_err(|e| failed("preparing the report", &e))?;
    armbench_report::render(staged.dir(), &data, &figures)
        .map_err(|e| failed("rendering the report", &e))?;
    let written = staged
        .commit()
        .map_err(|e| failed("finishing the output folder", &e))?;
    for o in &outcomes {
        for w in &o.warnings {
            eprintln!("warning: trial {}: {w}", study.trials[o.trial].id);
        }
    }
    if failed_count > 0 {
        for e in &trial_errors {
            diagnostics::plain(e);
        }
        diagnostics::plain(format!(
            "{} of {} trials failed; the report at {} covers the other {} and lists the failures",
            trial_errors.len(),
            study.trials.len(),
            written.join("report.pdf").display(),
            outcomes.len()
        ));
        return Err(ExitCode::from(FAILED));
    }
    outln!(
        "{} trials in {:.2} s (report {:.2} s): {}",
        outcomes.len(),
        computed.as_secs_f64(),
        (started.elapsed() - computed).as_secs_f64(),
        written.join("report.pdf").display()
    );
    Ok(())
}

pub fn design(
    protocol: &Path,
    plugin_dirs: &[PathBuf],
    format: design_output::Format,
    table: Option<design_output::Which>,
) -> Result<(), ExitCode> {
    let (study, text) = load(protocol)?;
    let registry = registry(&study, plugin_dirs);
    let plugins = prepare(&study, &text, &registry)?;
    let design = armbench_core::design::analyse(&study, &plugins).map_err(|e| {
        diagnostics::plain(format!("design analysis: {e}"));
        ExitCode::from(FAILED)
    })?;
    match format {
        design_output::Format::Text => out!("{}", design_output::text(&design, table)),
        design_output::Format::Csv => out!(
            "{}",
            design_output::csv(&design, table.unwrap_or(design_output::Which::Settings))
        ),
        design_output::Format::Json => match serde_json::to_string_pretty(&design) {
            Ok(json) => outln!("{json}"),
            Err(e) => {
                diagnostics::plain(format!("cannot encode the design as JSON: {e}"));
                return Err(ExitCode::from(FAILED));
            }
        },
    }
    let infeasible = design_output::infeasible_lines(&design);
    if !infeasible.is_empty() {
        diagnostics::plain(format!(
            "{} of {} settings cannot be reached:\n  {}",
            infeasible.len(),
            design.settings.len(),
            infeasible.join("\n  ")
        ));
        return Err(ExitCode::from(FAILED));
    }
    Ok(())
}

pub fn inspect(
    file: &Path,
    plugin: Option<&str>,
    plugin_dirs: &[PathBuf],
    format: design_output::Format,
) -> Result<(), ExitCode> {
    use armbench_core::inspect;
    let Some(name) = plugin.or_else(|| inspect::plugin_for(file)) else {
        diagnostics::plain(format!(
            "{}: no reader for this extension; name one with --plugin (e.g. vicon-csv, c3d)",
            file.display()
        ));
        return Err(ExitCode::from(BAD_INPUT));
    };
    if !file.is_file() {
        diagnostics::plain(format!("{}: no such file", file.display()));
        return Err(ExitCode::from(BAD_INPUT));
    }
    let registry = Registry::discover(&search_path(plugin_dirs));
    let source = registry
        .get(armbench_plugin_api::PluginKind::Source, name)
        .map_err(|e| {
            diagnostics::plain(e);
            ExitCode::from(BAD_INPUT)
        })?;
    let meta = inspect::inspect(source, file).map_err(|e| {
        diagnostics::plain(e);
        ExitCode::from(BAD_INPUT)
    })?;
    match format {
        design_output::Format::Json => match serde_json::to_string_pretty(&meta) {
            Ok(json) => outln!("{json}"),
            Err(e) => {
                diagnostics::plain(format!("cannot encode the description as JSON: {e}"));
                return Err(ExitCode::from(FAILED));
            }
        },
        _ => out!("{}", crate::inspect_output::text(&meta)),
    }
    Ok(())
}

pub fn simulate(protocol: &Path, out: &Path, plugin_dirs: &[PathBuf]) -> Result<(), ExitCode> {
    let (study, text) = load(protocol)?;
    let registry = registry(&study, plugin_dirs);
    let plugins = prepare(&study, &text, &registry)?;
    let failed = |what: &str, e: &dyn std::fmt::Display| {
        diagnostics::plain(format!("{what}: {e}"));
        ExitCode::from(FAILED)
    };
    let staged = Staged::new(out).map_err(|e| failed("preparing the output folder", &e))?;
    let n = armbench_core::simulate::write(&study, &plugins, staged.dir())
        .map_err(|e| failed("simulating the capture", &e))?;
    let written = staged
        .commit()
        .map_err(|e| failed("finishing the output folder", &e))?;
    outln!(
        "{n} trials written as Nexus CSV with {}: run them with `source: {{ plugin: vicon-csv, trials_table: {} }}`",
        written.join("trials.csv").display(),
        written.join("trials.csv").display()
    );
    Ok(())
}

pub fn schema() -> Result<(), ExitCode> {
    let schema = schemars::schema_for!(RawProtocol);
    match serde_json::to_string_pretty(&schema) {
        Ok(text) => {
            outln!("{text}");
            Ok(())
        }
        Err(e) => {
            diagnostics::plain(format!("cannot encode the schema: {e}"));
            Err(ExitCode::from(FAILED))
        }
    }
}

/// The SHA-256 of a file, for provenance and `plugins --verbose`.
fn file_sha256(path: &Path) -> String {
    use sha2::Digest;
    match std::fs::read(path) {
        Ok(bytes) => format!("{:x}", sha2::Sha256::digest(&bytes)),
        Err(e) => format!("(unreadable: {e})"),
    }
}

pub fn plugins(plugin_dirs: &[PathBuf], verbose: bool) -> Result<(), ExitCode> {
    let registry = Registry::discover(&search_path(plugin_dirs));
    outln!(
        "{:<9} {:<24} {:<9} {:<4} file",
        "kind",
        "name",
        "version",
        "abi"
    );
    for p in &registry.plugins {
        outln!(
            "{:<9} {:<24} {:<9} {:<4} {}",
            p.kind.as_str(),
            p.name,
            p.version,
            p.abi_version,
            p.path.display()
        );
        if verbose {
            outln!("{:<49} sha256 {}", "", file_sha256(&p.path));
        }
    }
    for p in &registry.shadowed {
        outln!(
            "{:<9} {:<24} {:<9} {:<4} {} (shadowed by the one above)",
            p.kind.as_str(),
            p.name,
            p.version,
            p.abi_version,
            p.path.display()
        );
    }
    for e in &registry.broken {
        eprintln!("refused: {e}");
    }
    if registry.plugins.is_empty() {
        eprintln!(
            "no plugins found; searched {}",
            registry
                .searched
                .iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

pub fn new_plugin(name: &str, kind: &str, dir: &Path) -> Result<(), ExitCode> {
    match crate::scaffold::new_plugin(name, kind, dir) {
        Ok(written) => {
            let path = written.crate_dir.display();
            match written.inside {
                // Cargo refuses to build a crate below a workspace that does not list it.
                Some(root) => outln!(
                    "wrote {path}: add `{}` to the `members` of {}, then `cargo build` puts the plugin beside \
                     armbench, where it is found",
                    written
                        .crate_dir
                        .strip_prefix(&root)
                        .unwrap_or(&written.crate_dir)
                        .display(),
                    root.join("Cargo.toml").display()
                ),
                None => outln!(
                    "wrote {path}: `cargo build` there, then `armbench plugins --plugin-dir {path}/target/debug` \
                     lists it"
                ),
            }
            Ok(())
        }
        Err(message) => {
            diagnostics::plain(message);
            Err(ExitCode::from(BAD_INPUT))
        }
    }
}
