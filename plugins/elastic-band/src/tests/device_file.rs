//! The bundled device file is a configuration this plugin accepts, and says what the protocols rely on.

use super::*;

use crate::config::{Band, MatchLoad};
use crate::force::ForceLaw;

#[test]
fn the_bundled_band_is_a_linear_band_on_the_floor_matched_to_the_load() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../protocols/devices/elastic-band.yaml"
    );
    let text = std::fs::read_to_string(path).expect("device file");
    let yaml: serde_yaml::Value = serde_yaml::from_str(&text).expect("YAML");
    let json = serde_json::to_value(yaml).expect("JSON");
    let band = Band::read(&json).expect("accepted");
    assert_eq!(band.anchor, [0.0, -1.4]);
    assert_eq!(band.rest_length, 0.7);
    assert_eq!(band.law, ForceLaw::Linear(1.0));
    assert_eq!(band.matching, Some(MatchLoad::Load));
    // And it runs: 1 kg over the raise's range, peak 9.81 · 0.632 = 6.19992 N·m.
    let out = ElasticBand::new(&json)
        .expect("config")
        .torques(&raise(1.0), &straight_at(&[90.0]))
        .expect("torques");
    near(
        out.meta["band"]["peak_static_nm"].as_f64().expect("peak"),
        6.19992,
        1e-5,
        "peak",
    );
}
