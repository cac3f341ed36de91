//! The band's configuration: the device file merged with the protocol's `config`, read into a [`Band`] with every
//! value checked. Nothing downstream reads the raw form.

use armbench_plugin_api::PluginError;
use serde::Deserialize;
use serde_json::Value;

use crate::force::ForceLaw;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    /// `[out, up]` from the shoulder in the plane of the movement, m: `out` along the direction the hand moves
    /// as the arm rises from hanging (forwards in a front raise or a curl, sideways in a lateral raise).
    anchor_m: [f64; 2],
    rest_length_m: f64,
    #[serde(default)]
    stiffness_n_per_m: Option<f64>,
    #[serde(default)]
    force_table: Option<Vec<Row>>,
    /// A mass in kg, or `load` for the condition's load. Kept as JSON so that a wrong value is reported as
    /// written.
    #[serde(default)]
    match_dumbbell_kg: Option<Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Row {
    stretch_m: f64,
    force_n: f64,
}

/// Which dumbbell the band's force is scaled to match.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MatchLoad {
    Kg(f64),
    /// The condition's nominal load, `request.load_kg`.
    Load,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// `[out, up]` from the shoulder, m.
    pub anchor: [f64; 2],
    /// m; the band is slack below it.
    pub rest_length: f64,
    /// As given; with `matching`, scaled per condition (a linear band then starts from 1 N/m).
    pub law: ForceLaw,
    pub matching: Option<MatchLoad>,
}

fn check(ok: bool, message: impl FnOnce() -> String) -> Result<(), PluginError> {
    if ok {
        Ok(())
    } else {
        Err(PluginError(message()))
    }
}

fn match_load(value: &Value) -> Result<MatchLoad, PluginError> {
    match value {
        Value::String(s) if s == "load" => Ok(MatchLoad::Load),
        Value::Number(n) => match n.as_f64() {
            Some(kg) if kg.is_finite() && kg >= 0.0 => Ok(MatchLoad::Kg(kg)),
            _ => Err(PluginError(format!(
                "match_dumbbell_kg: expected a mass of zero or more kg, found {n}"
            ))),
        },
        other => Err(PluginError(format!(
            "match_dumbbell_kg: expected a mass in kg or `load` (the condition's load), found {other}"
        ))),
    }
}

fn table(rows: &[Row]) -> Result<Vec<[f64; 2]>, PluginError> {
    check(!rows.is_empty(), || {
        "force_table: expected at least one row `{stretch_m, force_n}`".into()
    })?;
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let at = |field: &str| format!("force_table[{i}].{field}");
        check(row.stretch_m.is_finite() && row.stretch_m >= 0.0, || {
            format!(
                "{}: expected a stretch of zero or more m, found {}",
                at("stretch_m"),
                row.stretch_m
            )
        })?;
        check(row.force_n.is_finite() && row.force_n >= 0.0, || {
            format!(
                "{}: expected a force of zero or more N, found {}",
                at("force_n"),
                row.force_n
            )
        })?;
        if let Some(before) = out.last() {
            check(row.stretch_m > before[0], || {
                format!(
                    "{}: expected more than the row before ({} m), found {}",
                    at("stretch_m"),
                    before[0],
                    row.stretch_m
                )
            })?;
            // Tension that fell with stretch would make the band's length unstable; no band measures so.
            check(row.force_n >= before[1], || {
                format!(
                    "{}: expected at least the row before ({} N): a band's force grows with its stretch, found {}",
                    at("force_n"),
                    before[1],
                    row.force_n
                )
            })?;
        } else {
            check(row.stretch_m > 0.0 || row.force_n == 0.0, || {
                format!(
                    "{}: a band pulls nothing at its rest length, found {} N at stretch 0",
                    at("force_n"),
                    row.force_n
                )
            })?;
        }
        out.push([row.stretch_m, row.force_n]);
    }
    check(out.iter().any(|r| r[1] > 0.0), || {
        "force_table: every force is 0, so the band never pulls".into()
    })?;
    Ok(out)
}

impl Band {
    pub fn read(config: &Value) -> Result<Band, PluginError> {
        let raw: Raw = serde_json::from_value(config.clone())?;
        check(raw.anchor_m.iter().all(|v| v.is_finite()), || {
            format!(
                "anchor_m: expected two finite lengths [out, up] in m, found {:?}",
                raw.anchor_m
            )
        })?;
        check(
            raw.rest_length_m.is_finite() && raw.rest_length_m > 0.0,
            || {
                format!(
                    "rest_length_m: expected a positive length in m, found {}",
                    raw.rest_length_m
                )
            },
        )?;
        let matching = raw.match_dumbbell_kg.as_ref().map(match_load).transpose()?;
        let law = match (raw.stiffness_n_per_m, &raw.force_table, matching) {
            (Some(_), Some(_), _) => {
                return Err(PluginError(
                    "stiffness_n_per_m and force_table: give one force law, not both".into(),
                ));
            }
            (Some(_), None, Some(_)) => {
                return Err(PluginError(
                    "stiffness_n_per_m and match_dumbbell_kg: give one; with match_dumbbell_kg the stiffness is \
                     computed"
                        .into(),
                ));
            }
            (Some(k), None, None) => {
                check(k.is_finite() && k >= 0.0, || {
                    format!(
                        "stiffness_n_per_m: expected a stiffness of zero or more N/m, found {k}"
                    )
                })?;
                ForceLaw::Linear(k)
            }
            (None, Some(rows), _) => ForceLaw::Table(table(rows)?),
            // Linear, and the matching scales this unit stiffness.
            (None, None, Some(_)) => ForceLaw::Linear(1.0),
            (None, None, None) => {
                return Err(PluginError(
                    "expected a force law: stiffness_n_per_m, force_table, or match_dumbbell_kg for a linear band \
                     whose stiffness is computed"
                        .into(),
                ));
            }
        };
        Ok(Band {
            anchor: raw.anchor_m,
            rest_length: raw.rest_length_m,
            law,
            matching,
        })
    }
}
