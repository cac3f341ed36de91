//! `armbench plugin new`: a plugin crate that builds, to start from.

use std::path::{Path, PathBuf};

const CARGO: &str = include_str!("templates/Cargo.toml.in");
const MODEL: &str = include_str!("templates/model.rs.in");
const EXERCISE: &str = include_str!("templates/exercise.rs.in");
const SOURCE: &str = include_str!("templates/source.rs.in");

/// The repository's `workspace/` folder, found upwards from `start`.
fn workspace_dir(start: &Path) -> Option<PathBuf> {
    let start = std::fs::canonicalize(start).ok()?;
    start
        .ancestors()
        .map(|a| a.join("workspace"))
        .find(|w| w.join("plugin-api").join("Cargo.toml").exists())
}

pub fn new_plugin(name: &str, kind: &str, dir: &Path) -> Result<PathBuf, String> {
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    {
        return Err(format!(
            "plugin name: expected lower-case letters, digits and `-`, found `{name}`"
        ));
    }
    let (body, extra) = match kind {
        "model" => (
            MODEL,
            "armbench-dynamics = { path = \"{{dynamics}}\" }\nnalgebra = \"0.35\"\n",
        ),
        "exercise" => (EXERCISE, ""),
        "source" => (SOURCE, ""),
        other => {
            return Err(format!(
                "--kind: expected `source`, `exercise` or `model`, found `{other}`"
            ));
        }
    };
    let crate_dir = dir.join(name);
    if crate_dir.exists() {
        return Err(format!(
            "{}: already exists; choose another name or --dir",
            crate_dir.display()
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let workspace = workspace_dir(dir).ok_or_else(|| {
        format!(
            "{}: not inside an armbench checkout (no workspace/plugin-api above it); use --dir",
            dir.display()
        )
    })?;
    let fill = |text: &str| {
        text.replace("{{extra}}", extra)
            .replace("{{crate}}", &format!("armbench-plugin-{name}"))
            .replace("{{name}}", name)
            .replace("{{kind}}", kind)
            .replace(
                "{{api}}",
                &workspace.join("plugin-api").display().to_string(),
            )
            .replace(
                "{{dynamics}}",
                &workspace.join("dynamics").display().to_string(),
            )
    };
    let src = crate_dir.join("src");
    std::fs::create_dir_all(&src).map_err(|e| format!("{}: {e}", src.display()))?;
    std::fs::write(crate_dir.join("Cargo.toml"), fill(CARGO))
        .map_err(|e| format!("{}: {e}", crate_dir.display()))?;
    std::fs::write(src.join("lib.rs"), fill(body))
        .map_err(|e| format!("{}: {e}", src.display()))?;
    Ok(crate_dir)
}
