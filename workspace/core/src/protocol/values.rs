//! Value types that check their range while the YAML is read, so a bad value is reported with its line.

use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};

macro_rules! checked_number {
    ($name:ident, $doc:literal, $ok:expr, $expected:literal) => {
        #[doc = $doc]
        #[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize, JsonSchema)]
        #[serde(transparent)]
        #[schemars(transparent)]
        pub struct $name(pub f64);

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = f64::deserialize(d)?;
                let ok: fn(f64) -> bool = $ok;
                if ok(v) {
                    Ok($name(v))
                } else {
                    Err(serde::de::Error::custom(format!(
                        concat!("expected ", $expected, ", found {}"),
                        v
                    )))
                }
            }
        }

        impl $name {
            pub fn get(self) -> f64 {
                self.0
            }
        }
    };
}

checked_number!(
    Positive,
    "A finite number greater than zero.",
    |v| v.is_finite() && v > 0.0,
    "a positive number"
);
checked_number!(
    NonNegative,
    "A finite number of zero or more.",
    |v| v.is_finite() && v >= 0.0,
    "a number of zero or more"
);
checked_number!(
    Fraction,
    "A number from 0 to 1.",
    |v| v.is_finite() && (0.0..=1.0).contains(&v),
    "a fraction from 0 to 1"
);

/// Low-pass cutoff: a frequency in Hz, or `auto` for Winter's residual analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cutoff {
    Hz(f64),
    Auto,
}

impl Default for Cutoff {
    fn default() -> Self {
        Cutoff::Hz(4.0)
    }
}

impl Serialize for Cutoff {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Cutoff::Hz(v) => s.serialize_f64(*v),
            Cutoff::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for Cutoff {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl serde::de::Visitor<'_> for Visit {
            type Value = Cutoff;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a cutoff frequency in Hz or `auto`")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Cutoff, E> {
                if v.is_finite() && v > 0.0 {
                    Ok(Cutoff::Hz(v))
                } else {
                    Err(E::custom(format!(
                        "expected a positive cutoff in Hz or `auto`, found {v}"
                    )))
                }
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Cutoff, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Cutoff, E> {
                self.visit_f64(v as f64)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Cutoff, E> {
                if v == "auto" {
                    Ok(Cutoff::Auto)
                } else {
                    Err(E::custom(format!(
                        "expected a positive cutoff in Hz or `auto`, found `{v}`"
                    )))
                }
            }
        }
        d.deserialize_any(Visit)
    }
}

impl JsonSchema for Cutoff {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Cutoff".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "Low-pass cutoff in Hz, or `auto` for Winter's residual analysis.",
            "oneOf": [ { "type": "number", "exclusiveMinimum": 0 }, { "const": "auto" } ]
        })
    }
}
