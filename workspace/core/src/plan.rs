//! The resolved study: every default filled in, every reference checked, one entry per trial.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::fingerprint::{Sha256, sha256_bytes};
use crate::id_index::IdIndex;
use armbench_plugin_api::{SegmentParams, SubjectParams};
use serde_json::Value;

use crate::anthropometry::{self, SegmentRatios};
use crate::protocol::{Cutoff, Problem, ProtocolError, RawProtocol, RawSegment, Sex, locate};
use crate::trial_table;

pub const PROTOCOL_VERSION: u32 = 1;

#[derive(Clone, Debug)]
pub struct Subject {
    pub params: SubjectParams,
    /// Which values came from de Leva (1996) rather than the protocol, e.g. `forearm.mass_kg`.
    pub defaulted: Vec<String>,
}

#[derive(Clone, Debug)]
pub struct Exercise {
    pub id: String,
    pub name: String,
    pub plugin: String,
    pub movement: String,
    pub range_deg: [f64; 2],
    pub lift_s: f64,
    pub lower_s: f64,
    /// The plugin's configuration, `movement` included.
    pub config: Value,
    /// The study's validity rules with this exercise's own over them.
    pub validity: Validity,
}

#[derive(Clone, Debug)]
pub struct Device {
    pub id: String,
    pub name: String,
    pub model: String,
    pub config: Value,
    /// The SHA-256 of `config` as JSON, which every trial's key names: a cohort's per-subject settings make the
    /// configuration grow with the study, so it is hashed once, not once per trial.
    pub config_sha256: String,
    /// The device file the configuration came from, with its SHA-256.
    pub file: Option<(PathBuf, String)>,
    pub loads_kg: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Validity {
    pub min_range_fraction: f64,
    pub lift_s: [f64; 2],
    pub lower_s: [f64; 2],
    pub max_gap_s: f64,
}

#[derive(Clone, Debug)]
pub struct Processing {
    pub filter_order: u32,
    pub cutoff: Cutoff,
    pub normalise_points: usize,
    pub gravity: f64,
}

#[derive(Clone, Debug)]
pub struct Trial {
    /// `subject/exercise/device/load`, e.g. `male/lateral-raise/dumbbell/1kg`.
    pub id: String,
    pub subject: usize,
    pub exercise: usize,
    pub device: usize,
    pub load_kg: f64,
    pub source_config: Value,
    pub seed: u64,
    /// The capture file, for sources that read files.
    pub file: Option<PathBuf>,
    /// The session or repeat, when a condition was captured more than once; part of the trial's key.
    pub session: Option<String>,
}

#[derive(Clone, Debug)]
pub struct Study {
    pub file: PathBuf,
    pub protocol_sha256: String,
    pub id: String,
    pub title: String,
    pub description: Option<String>,
    pub reference: Option<String>,
    pub report_title: String,
    pub authors: Vec<String>,
    pub out_dir: Option<PathBuf>,
    /// Index into `devices` of the device the others are compared with.
    pub reference_device: usize,
    /// Dumbbell masses for the inertia comparison, kg.
    pub inertia_loads_kg: Vec<f64>,
    /// Whether a run writes the PDF report (`report.pdf`).
    pub report_pdf: bool,
    /// Whether a run writes the `samples` table (`report.samples_table`).
    pub samples_table: bool,
    /// SPM and the Monte Carlo uncertainty (`statistics`).
    pub statistics: crate::analysis::Statistics,
    /// Each subject's overload rules (`overload`); `None` when the protocol sets no limits.
    pub overload: Option<crate::analysis::Overload>,
    pub subjects: Vec<Subject>,
    pub exercises: Vec<Exercise>,
    pub devices: Vec<Device>,
    pub performed: u32,
    pub analysed: u32,
    pub validity: Validity,
    pub processing: Processing,
    pub rate_hz: f64,
    pub markers: Vec<String>,
    /// The file label standing for a marker, where it differs.
    pub marker_map: std::collections::BTreeMap<String, String>,
    pub source_plugin: String,
    pub trials: Vec<Trial>,
    pub plugin_dirs: Vec<PathBuf>,
}

impl Study {
    pub fn trial_subject(&self, t: &Trial) -> &Subject {
        &self.subjects[t.subject]
    }
    pub fn trial_exercise(&self, t: &Trial) -> &Exercise {
        &self.exercises[t.exercise]
    }
    pub fn trial_device(&self, t: &Trial) -> &Device {
        &self.devices[t.device]
    }
    /// The sessions the trials name, in first-seen order; one empty name when none does.
    /// Every comparison with the reference device a subject can have, in order: exercise, device (each but the
    /// reference), load (those both devices run at), session.
    pub fn comparisons(&self) -> Vec<Compared<'_>> {
        let reference = &self.devices[self.reference_device];
        let sessions = self.sessions();
        let mut out = Vec::new();
        for exercise in &self.exercises {
            for (di, device) in self.devices.iter().enumerate() {
                if di == self.reference_device {
                    continue;
                }
                for &load_kg in device
                    .loads_kg
                    .iter()
                    .filter(|l| reference.loads_kg.contains(l))
                {
                    for session in &sessions {
                        out.push(Compared {
                            exercise,
                            device,
                            reference,
                            load_kg,
                            session: session.clone(),
                        });
                    }
                }
            }
        }
        out
    }

    pub fn sessions(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for t in &self.trials {
            let s = t.session.clone().unwrap_or_default();
            if !out.contains(&s) {
                out.push(s);
            }
        }
        if out.is_empty() {
            out.push(String::new());
        }
        out
    }
}

/// A device against the reference device in one exercise, load and session (see [`Study::comparisons`]).
#[derive(Clone, Debug)]
pub struct Compared<'a> {
    pub exercise: &'a Exercise,
    pub device: &'a Device,
    pub reference: &'a Device,
    pub load_kg: f64,
    /// Empty unless the study names sessions.
    pub session: String,
}

/// Bounds that keep an absurd protocol from exhausting memory: each is far beyond any real study, and each is
/// stated in protocols/README.md.
pub mod limits {
    /// A capture rate, Hz.
    pub const RATE_HZ: f64 = 10_000.0;
    /// Repetitions per trial.
    pub const REPETITIONS: u32 = 1_000;
    /// One lift or lower, s.
    pub const PHASE_S: f64 = 60.0;
    /// Points of a normalised repetition.
    pub const NORMALISE_POINTS: u32 = 10_001;
    /// Trials in one study.
    pub const TRIALS: usize = 1_000_000;
}

/// Collects problems with their places in the file.
pub(crate) struct Checker<'a> {
    text: &'a str,
    problems: Vec<Problem>,
}

impl Checker<'_> {
    pub(crate) fn fail(&mut self, path: impl Into<String>, message: impl Into<String>) {
        let path = path.into();
        let place = locate(self.text, &path);
        self.problems.push(Problem {
            message: message.into(),
            line: place.map(|p| p.0),
            column: place.map(|p| p.1),
            offset: place.map(|p| p.2),
            path,
        });
    }

    fn unique<'i>(&mut self, section: &str, ids: impl Iterator<Item = &'i str>) {
        let mut seen = HashSet::new();
        for (i, id) in ids.enumerate() {
            if !is_identifier(id) {
                self.fail(
                    format!("{section}[{i}].id"),
                    format!("expected letters, digits, `-` or `_`, found `{id}`"),
                );
            }
            if !seen.insert(id) {
                self.fail(
                    format!("{section}[{i}].id"),
                    format!("`{id}` is used twice"),
                );
            }
        }
    }

    fn window(&mut self, path: &str, w: [f64; 2]) {
        if !(w[0].is_finite() && w[1].is_finite() && 0.0 < w[0] && w[0] < w[1]) {
            self.fail(
                path,
                format!(
                    "expected [shortest, longest] seconds with 0 < shortest < longest, found {w:?}"
                ),
            );
        }
    }

    fn object(&mut self, path: &str, value: &Option<Value>) -> Value {
        match value {
            None | Some(Value::Null) => Value::Object(Default::default()),
            Some(v @ Value::Object(_)) => v.clone(),
            Some(other) => {
                self.fail(
                    path,
                    format!("expected a mapping of settings, found {other}"),
                );
                Value::Object(Default::default())
            }
        }
    }
}

fn is_identifier(id: &str) -> bool {
    !id.is_empty()
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

fn segment(
    c: &mut Checker,
    path: &str,
    raw: &RawSegment,
    ratios: SegmentRatios,
    body_mass: f64,
    name: &str,
    defaulted: &mut Vec<String>,
) -> SegmentParams {
    let length = raw.length_m.get();
    if length >= 1.0 {
        c.fail(
            format!("{path}.length_m"),
            format!("expected a segment length below 1 m, found {length} m"),
        );
    }
    let mass = raw.mass_kg.map(|m| m.get()).unwrap_or_else(|| {
        defaulted.push(format!("{name}.mass_kg"));
        ratios.mass_fraction * body_mass
    });
    if mass >= 0.2 * body_mass {
        c.fail(
            format!("{path}.mass_kg"),
            format!(
                "expected less than a fifth of the body mass ({body_mass} kg), found {mass} kg"
            ),
        );
    }
    let com_ratio = raw.com_ratio.map(|v| v.get()).unwrap_or_else(|| {
        defaulted.push(format!("{name}.com_ratio"));
        ratios.com_ratio
    });
    let gyration_ratio = raw.gyration_ratio.map(|v| v.get()).unwrap_or_else(|| {
        defaulted.push(format!("{name}.gyration_ratio"));
        ratios.gyration_ratio
    });
    SegmentParams {
        length_m: length,
        mass_kg: mass,
        com_ratio,
        gyration_ratio,
    }
}

fn seed_for(base: u64, trial_id: &str) -> u64 {
    let digest = Sha256::new()
        .chain(&base.to_le_bytes())
        .chain(trial_id.as_bytes())
        .finish();
    let mut bytes = [0u8; 8];
    bytes.copy_from_slice(&digest[..8]);
    u64::from_le_bytes(bytes)
}

pub fn format_load(kg: f64) -> String {
    format!("{kg}kg")
}

/// Reads a device file: a YAML mapping that becomes the model plugin's configuration. Returns it with the
/// file's SHA-256, for provenance.
fn device_file_config(path: &Path) -> Result<(Value, String), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read the device file {}: {e}", path.display()))?;
    let value: Value = serde_yaml::from_str(&text).map_err(|e| {
        let place = e
            .location()
            .map(|l| format!(":{}:{}", l.line(), l.column()))
            .unwrap_or_default();
        format!("device file {}{place}: {e}", path.display())
    })?;
    if !value.is_object() {
        return Err(format!(
            "device file {}: expected a mapping of settings at the top level",
            path.display()
        ));
    }
    Ok((value, sha256_bytes(text.as_bytes())))
}

fn merge(into: &mut Value, extra: &Value) {
    if let (Value::Object(a), Value::Object(b)) = (into, extra) {
        for (k, v) in b {
            a.insert(k.clone(), v.clone());
        }
    }
}

/// Checks a parsed protocol and builds the plan. All problems are reported together.
pub fn resolve(file: &Path, text: &str, raw: RawProtocol) -> Result<Study, ProtocolError> {
    resolve_with(file, text, raw, Inputs::MustExist)
}

/// Whether a capture file the protocol names must exist: for a run it must; a plan of a study still being
/// captured lists the missing ones instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inputs {
    MustExist,
    MayBeMissing,
}

pub fn resolve_with(
    file: &Path,
    text: &str,
    raw: RawProtocol,
    inputs: Inputs,
) -> Result<Study, ProtocolError> {
    let mut c = Checker {
        text,
        problems: Vec::new(),
    };
    if raw.armbench != PROTOCOL_VERSION {
        c.fail(
            "armbench",
            format!(
                "expected protocol version {PROTOCOL_VERSION}, found {}",
                raw.armbench
            ),
        );
    }
    if !is_identifier(&raw.study.id) {
        c.fail(
            "study.id",
            format!(
                "expected letters, digits, `-` or `_`, found `{}`",
                raw.study.id
            ),
        );
    }
    for (section, empty) in [
        ("subjects", raw.subjects.is_empty()),
        ("exercises", raw.exercises.is_empty()),
        ("devices", raw.devices.is_empty()),
        ("loads_kg", raw.loads_kg.is_empty()),
        ("capture.markers", raw.capture.markers.is_empty()),
    ] {
        if empty {
            c.fail(section, "expected at least one entry, found none");
        }
    }
    c.unique("subjects", raw.subjects.iter().map(|s| s.id.as_str()));
    c.unique("exercises", raw.exercises.iter().map(|s| s.id.as_str()));
    c.unique("devices", raw.devices.iter().map(|s| s.id.as_str()));

    let subjects: Vec<Subject> = raw
        .subjects
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let body = s.body_mass_kg.get();
            let mut defaulted = Vec::new();
            let path = format!("subjects[{i}].segments");
            let (upper_ratios, fore_ratios) = (
                anthropometry::upper_arm(s.sex),
                anthropometry::forearm(s.sex),
            );
            let upper_arm = segment(
                &mut c,
                &format!("{path}.upper_arm"),
                &s.segments.upper_arm,
                upper_ratios,
                body,
                "upper_arm",
                &mut defaulted,
            );
            let forearm = segment(
                &mut c,
                &format!("{path}.forearm"),
                &s.segments.forearm,
                fore_ratios,
                body,
                "forearm",
                &mut defaulted,
            );
            let sex = match s.sex {
                Sex::Male => "male",
                Sex::Female => "female",
            };
            Subject {
                params: SubjectParams {
                    id: s.id.clone(),
                    sex: sex.into(),
                    body_mass_kg: body,
                    upper_arm,
                    forearm,
                },
                defaulted,
            }
        })
        .collect();

    let statistics = crate::analysis::settings::statistics(&mut c, &raw.statistics);
    let strengths: Vec<_> = raw.subjects.iter().map(|s| s.strength_nm.clone()).collect();
    let overload = raw
        .overload
        .as_ref()
        .map(|o| crate::analysis::settings::overload(&mut c, o, &subjects, &strengths));

    let exercises: Vec<Exercise> = raw
        .exercises
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let [from, to] = e.range_deg;
            if !(from.is_finite() && to.is_finite() && (0.0..180.0).contains(&from) && from < to && to <= 180.0) {
                c.fail(
                    format!("exercises[{i}].range_deg"),
                    format!("expected [start, top] degrees with 0 <= start < top <= 180, found [{from}, {to}]"),
                );
            }
            let mut config = c.object(&format!("exercises[{i}].config"), &e.config);
            merge(&mut config, &serde_json::json!({ "movement": e.movement }));
            let own = e.validity.clone().unwrap_or_default();
            for (field, window) in [("lift_s", own.lift_s), ("lower_s", own.lower_s)] {
                if let Some(w) = window {
                    c.window(&format!("exercises[{i}].validity.{field}"), w);
                }
            }
            let validity = Validity {
                min_range_fraction: own.min_range_fraction.unwrap_or(raw.validity.min_range_fraction).get(),
                lift_s: own.lift_s.unwrap_or(raw.validity.lift_s),
                lower_s: own.lower_s.unwrap_or(raw.validity.lower_s),
                max_gap_s: own.max_gap_s.unwrap_or(raw.validity.max_gap_s).get(),
            };
            Exercise {
                id: e.id.clone(),
                name: e.name.clone(),
                plugin: e.plugin.clone(),
                movement: e.movement.clone(),
                range_deg: e.range_deg,
                lift_s: e.lift_s.get(),
                lower_s: e.lower_s.get(),
                config,
                validity,
            }
        })
        .collect();

    let study_loads: Vec<f64> = raw.loads_kg.iter().map(|l| l.get()).collect();
    let protocol_dir = file.parent().unwrap_or(Path::new("."));
    let devices: Vec<Device> = raw
        .devices
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let loads = d
                .loads_kg
                .as_ref()
                .map(|l| l.iter().map(|v| v.get()).collect())
                .unwrap_or(study_loads.clone());
            if loads.is_empty() {
                c.fail(
                    format!("devices[{i}].loads_kg"),
                    "expected at least one load, found none",
                );
            }
            let mut config = Value::Object(Default::default());
            let mut device_file = None;
            if let Some(name) = &d.file {
                let path = protocol_dir.join(name);
                match device_file_config(&path) {
                    Ok((value, sha)) => {
                        config = value;
                        device_file = Some((path, sha));
                    }
                    Err(message) => c.fail(format!("devices[{i}].file"), message),
                }
            }
            merge(
                &mut config,
                &c.object(&format!("devices[{i}].config"), &d.config),
            );
            Device {
                id: d.id.clone(),
                name: d.name.clone(),
                model: d.model.clone(),
                config_sha256: crate::fingerprint::sha256_bytes(config.to_string().as_bytes()),
                config,
                file: device_file,
                loads_kg: loads,
            }
        })
        .collect();

    let reps = &raw.repetitions;
    if reps.performed == 0 {
        c.fail(
            "repetitions.performed",
            "expected at least 1 repetition, found 0",
        );
    }
    if reps.analysed == 0 {
        c.fail(
            "repetitions.analysed",
            "expected at least 1 repetition, found 0",
        );
    }
    if reps.analysed > reps.performed {
        c.fail(
            "repetitions.analysed",
            format!(
                "expected at most the {} reps performed, found {}",
                reps.performed, reps.analysed
            ),
        );
    }
    c.window("validity.lift_s", raw.validity.lift_s);
    c.window("validity.lower_s", raw.validity.lower_s);

    let rate = raw.capture.rate_hz.get();
    if rate > limits::RATE_HZ {
        c.fail(
            "capture.rate_hz",
            format!(
                "expected at most {} Hz (motion capture runs at 50-2,000 Hz), found {rate} Hz",
                limits::RATE_HZ
            ),
        );
    }
    if reps.performed > limits::REPETITIONS {
        c.fail(
            "repetitions.performed",
            format!(
                "expected at most {} repetitions per trial, found {}",
                limits::REPETITIONS,
                reps.performed
            ),
        );
    }
    for (i, e) in raw.exercises.iter().enumerate() {
        for (field, v) in [("lift_s", e.lift_s.get()), ("lower_s", e.lower_s.get())] {
            if v > limits::PHASE_S {
                c.fail(
                    format!("exercises[{i}].{field}"),
                    format!("expected at most {} s, found {v} s", limits::PHASE_S),
                );
            }
        }
    }
    let filter = &raw.processing.filter;
    if ![2, 4, 6, 8].contains(&filter.order) {
        c.fail(
            "processing.filter.order",
            format!("expected 2, 4, 6 or 8, found {}", filter.order),
        );
    }
    if let Cutoff::Hz(fc) = filter.cutoff_hz {
        let passes = f64::from(filter.order.max(2) / 2);
        let design = fc / (2f64.sqrt() - 1.0).powf(1.0 / (2.0 * passes));
        if design >= rate / 2.0 {
            c.fail(
                "processing.filter.cutoff_hz",
                format!(
                    "expected a cutoff below the Nyquist frequency: {fc} Hz is designed at {design:.2} Hz after the \
                     double-pass correction, and the capture rate {rate} Hz allows below {} Hz",
                    rate / 2.0
                ),
            );
        }
    }
    if raw.processing.normalise_points > limits::NORMALISE_POINTS {
        c.fail(
            "processing.normalise_points",
            format!(
                "expected at most {}, found {}",
                limits::NORMALISE_POINTS,
                raw.processing.normalise_points
            ),
        );
    }
    if raw.processing.normalise_points < 2 {
        c.fail(
            "processing.normalise_points",
            format!(
                "expected at least 2, found {}",
                raw.processing.normalise_points
            ),
        );
    }
    let mut seen = HashSet::new();
    for (i, m) in raw.capture.markers.iter().enumerate() {
        if m.trim().is_empty() || !seen.insert(m.as_str()) {
            c.fail(
                format!("capture.markers[{i}]"),
                format!("expected a unique marker label, found `{m}`"),
            );
        }
    }

    let base_config = c.object("source.config", &raw.source.config);
    for (i, t) in raw.source.trials.iter().enumerate() {
        let check = |c: &mut Checker, field: &str, value: &Option<String>, ids: Vec<&str>| {
            if let Some(v) = value
                && !ids.contains(&v.as_str())
            {
                c.fail(
                    format!("source.trials[{i}].{field}"),
                    format!(
                        "expected one of the {field} ids ({}), found `{v}`",
                        ids.join(", ")
                    ),
                );
            }
        };
        check(
            &mut c,
            "subject",
            &t.subject,
            subjects.iter().map(|s| s.params.id.as_str()).collect(),
        );
        check(
            &mut c,
            "exercise",
            &t.exercise,
            exercises.iter().map(|s| s.id.as_str()).collect(),
        );
        check(
            &mut c,
            "device",
            &t.device,
            devices.iter().map(|s| s.id.as_str()).collect(),
        );
        if let Some(load) = t.load_kg
            && !devices.iter().any(|d| d.loads_kg.contains(&load.get()))
        {
            c.fail(
                format!("source.trials[{i}].load_kg"),
                format!("no device is run at {} kg", load.get()),
            );
        }
        if !t.config.is_object() {
            c.fail(
                format!("source.trials[{i}].config"),
                format!("expected a mapping of settings, found {}", t.config),
            );
        }
    }

    if raw.source.files.is_some() && raw.source.trials_table.is_some() {
        c.fail(
            "source.trials_table",
            "expected either `files` (a pattern) or `trials_table`, found both",
        );
    }
    let config_for = |s: &Subject, e: &Exercise, d: &Device, load: f64| {
        let mut config = base_config.clone();
        for t in &raw.source.trials {
            let hit = t.subject.as_ref().is_none_or(|v| *v == s.params.id)
                && t.exercise.as_ref().is_none_or(|v| *v == e.id)
                && t.device.as_ref().is_none_or(|v| *v == d.id)
                && t.load_kg.is_none_or(|v| v.get() == load);
            if hit {
                merge(&mut config, &t.config);
            }
        }
        config
    };
    let mut trials: Vec<Trial> = Vec::new();
    // Counted before anything is built, so a protocol that expands absurdly costs nothing.
    let planned = subjects
        .len()
        .saturating_mul(exercises.len())
        .saturating_mul(
            devices
                .iter()
                .map(|d| d.loads_kg.len())
                .fold(0usize, usize::saturating_add),
        );
    if let Some(table) = &raw.source.trials_table {
        let table_path = protocol_dir.join(table);
        match trial_table::read(&table_path) {
            Err(message) => c.fail("source.trials_table", message),
            Ok(rows) => {
                let subject_ids = IdIndex::new(subjects.iter().map(|s| s.params.id.as_str()));
                let exercise_ids = IdIndex::new(exercises.iter().map(|e| e.id.as_str()));
                let device_ids = IdIndex::new(devices.iter().map(|d| d.id.as_str()));
                let mut listed: HashSet<String> = HashSet::with_capacity(rows.len());
                for row in rows {
                    let place = format!("{}:{}", table_path.display(), row.line);
                    let find = |what: &str, value: &str, ids: &IdIndex| {
                        ids.position(value).ok_or_else(|| {
                            format!(
                                "{place}: {what} `{value}` is not in the protocol; expected one of {}",
                                ids.names()
                            )
                        })
                    };
                    let found = (
                        find("subject", &row.subject, &subject_ids),
                        find("exercise", &row.exercise, &exercise_ids),
                        find("device", &row.device, &device_ids),
                    );
                    let (si, ei, di) = match found {
                        (Ok(si), Ok(ei), Ok(di)) => (si, ei, di),
                        (a, b, d) => {
                            for e in [a.err(), b.err(), d.err()].into_iter().flatten() {
                                c.fail("source.trials_table", e);
                            }
                            continue;
                        }
                    };
                    let (s, e, d) = (&subjects[si], &exercises[ei], &devices[di]);
                    if !d.loads_kg.contains(&row.load_kg) {
                        c.fail(
                            "source.trials_table",
                            format!(
                                "{place}: device `{}` is not run at {} kg; its loads are {:?} (add the load to `loads_kg`)",
                                d.id, row.load_kg, d.loads_kg
                            ),
                        );
                        continue;
                    }
                    if inputs == Inputs::MustExist && !row.file.is_file() {
                        c.fail(
                            "source.trials_table",
                            format!(
                                "{place}: the capture file {} does not exist",
                                row.file.display()
                            ),
                        );
                    }
                    let mut id = format!(
                        "{}/{}/{}/{}",
                        s.params.id,
                        e.id,
                        d.id,
                        format_load(row.load_kg)
                    );
                    if let Some(session) = &row.session {
                        id = format!("{id}/{session}");
                    }
                    if !listed.insert(id.clone()) {
                        c.fail(
                            "source.trials_table",
                            format!(
                                "{place}: trial `{id}` is listed twice; give each repeat its own `session`"
                            ),
                        );
                        continue;
                    }
                    trials.push(Trial {
                        seed: seed_for(raw.source.seed, &id),
                        id,
                        subject: si,
                        exercise: ei,
                        device: di,
                        load_kg: row.load_kg,
                        source_config: config_for(s, e, d, row.load_kg),
                        file: Some(row.file),
                        session: row.session,
                    });
                }
            }
        }
    } else if planned > limits::TRIALS {
        c.fail(
            "subjects",
            format!(
                "the protocol expands to {planned} trials; armbench runs at most {} in one study (split it)",
                limits::TRIALS
            ),
        );
    } else {
        let mut missing = Vec::new();
        for (si, s) in subjects.iter().enumerate() {
            for (ei, e) in exercises.iter().enumerate() {
                for (di, d) in devices.iter().enumerate() {
                    for &load in &d.loads_kg {
                        let id = format!("{}/{}/{}/{}", s.params.id, e.id, d.id, format_load(load));
                        let file = match &raw.source.files {
                            None => None,
                            Some(pattern) => {
                                match trial_table::fill(
                                    pattern,
                                    &s.params.id,
                                    &e.id,
                                    &d.id,
                                    &load.to_string(),
                                ) {
                                    Ok(name) => {
                                        let path = protocol_dir.join(name);
                                        if !path.is_file() {
                                            missing.push(path.display().to_string());
                                        }
                                        Some(path)
                                    }
                                    Err(message) => {
                                        c.fail("source.files", message);
                                        None
                                    }
                                }
                            }
                        };
                        trials.push(Trial {
                            seed: seed_for(raw.source.seed, &id),
                            id,
                            subject: si,
                            exercise: ei,
                            device: di,
                            load_kg: load,
                            source_config: config_for(s, e, d, load),
                            file,
                            session: None,
                        });
                    }
                }
            }
        }
        if inputs == Inputs::MustExist && !missing.is_empty() {
            let shown: Vec<&str> = missing.iter().take(5).map(String::as_str).collect();
            c.fail(
                "source.files",
                format!(
                    "{} of {} capture files do not exist: {}{}",
                    missing.len(),
                    trials.len(),
                    shown.join(", "),
                    if missing.len() > shown.len() {
                        ", …"
                    } else {
                        ""
                    }
                ),
            );
        }
    }
    for canonical in raw.capture.marker_map.keys() {
        if !raw.capture.markers.contains(canonical) {
            c.fail(
                format!("capture.marker_map.{canonical}"),
                format!(
                    "expected one of the markers ({}), found `{canonical}`",
                    raw.capture.markers.join(", ")
                ),
            );
        }
    }

    let reference_device = match &raw.report.reference_device {
        None => 0,
        Some(id) => devices.iter().position(|d| &d.id == id).unwrap_or_else(|| {
            let known: Vec<&str> = devices.iter().map(|d| d.id.as_str()).collect();
            c.fail(
                "report.reference_device",
                format!(
                    "expected one of the devices ({}), found `{id}`",
                    known.join(", ")
                ),
            );
            0
        }),
    };
    if raw.report.inertia_loads_kg.is_empty() {
        c.fail(
            "report.inertia_loads_kg",
            "expected at least one dumbbell mass, found none",
        );
    }

    if !c.problems.is_empty() {
        return Err(ProtocolError {
            file: file.to_path_buf(),
            text: text.to_string(),
            problems: c.problems,
        });
    }
    let dir = file.parent().unwrap_or(Path::new("."));
    Ok(Study {
        file: file.to_path_buf(),
        protocol_sha256: sha256_bytes(text.as_bytes()),
        id: raw.study.id.clone(),
        report_title: raw
            .report
            .title
            .clone()
            .unwrap_or_else(|| raw.study.title.clone()),
        title: raw.study.title,
        description: raw.study.description,
        reference: raw.study.reference,
        authors: raw.report.authors,
        out_dir: raw.report.out_dir.map(|d| dir.join(d)),
        reference_device,
        inertia_loads_kg: raw
            .report
            .inertia_loads_kg
            .iter()
            .map(|l| l.get())
            .collect(),
        report_pdf: raw.report.pdf,
        samples_table: raw.report.samples_table,
        statistics,
        overload,
        subjects,
        exercises,
        devices,
        performed: reps.performed,
        analysed: reps.analysed,
        validity: Validity {
            min_range_fraction: raw.validity.min_range_fraction.get(),
            lift_s: raw.validity.lift_s,
            lower_s: raw.validity.lower_s,
            max_gap_s: raw.validity.max_gap_s.get(),
        },
        processing: Processing {
            filter_order: filter.order,
            cutoff: filter.cutoff_hz,
            normalise_points: raw.processing.normalise_points as usize,
            gravity: raw.processing.gravity.get(),
        },
        rate_hz: rate,
        marker_map: raw.capture.marker_map,
        markers: raw.capture.markers,
        source_plugin: raw.source.plugin,
        trials,
        plugin_dirs: raw.plugin_dirs.iter().map(|d| dir.join(d)).collect(),
    })
}

/// Loads, parses and resolves a protocol file.
pub fn load_study(file: &Path) -> Result<Study, ProtocolError> {
    load_study_with(file, Inputs::MustExist)
}

pub fn load_study_with(file: &Path, inputs: Inputs) -> Result<Study, ProtocolError> {
    let (raw, text) = crate::protocol::load(file)?;
    resolve_with(file, &text, raw, inputs)
}
