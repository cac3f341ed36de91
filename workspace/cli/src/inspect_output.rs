//! `armbench inspect` as text: one block per section, one line per label.

use serde_json::Value;

fn number(v: &Value) -> String {
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 => format!("{x:.0}"),
        Some(x) => format!("{x}"),
        None => "–".into(),
    }
}

pub fn text(meta: &Value) -> String {
    let mut out = format!(
        "{} (read by {})\n",
        meta["file"].as_str().unwrap_or_default(),
        meta["plugin"].as_str().unwrap_or_default()
    );
    for section in meta["sections"].as_array().into_iter().flatten() {
        let labels = section["labels"].as_array().cloned().unwrap_or_default();
        out.push_str(&format!(
            "\n{}: {} Hz, {} frames from frame {}, {} labels, {} empty cells\n",
            section["name"].as_str().unwrap_or("?"),
            number(&section["rate_hz"]),
            number(&section["frames"]),
            number(&section["first_frame"]),
            labels.len(),
            number(&section["empty_cells"]),
        ));
        let width = labels
            .iter()
            .filter_map(|l| l["label"].as_str())
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(5);
        for l in &labels {
            let units = match &l["units"] {
                Value::Array(u) => {
                    let mut u: Vec<&str> = u.iter().filter_map(|x| x.as_str()).collect();
                    u.dedup();
                    u.join(",")
                }
                Value::String(s) => s.clone(),
                _ => String::new(),
            };
            out.push_str(&format!(
                "  {:<width$}  {:<12}  {:<8}  {} gaps\n",
                l["label"].as_str().unwrap_or("?"),
                l["kind"].as_str().unwrap_or(""),
                units,
                number(&l["gaps"]),
            ));
        }
    }
    for w in meta["warnings"].as_array().into_iter().flatten() {
        out.push_str(&format!("warning: {}\n", w.as_str().unwrap_or_default()));
    }
    out
}
