//! `armbench plugin new`: a plugin crate that builds, loads and passes its own tests, to start from.

use std::path::{Component, Path, PathBuf};

const CARGO: &str = include_str!("templates/Cargo.toml.in");
const MODEL: &str = include_str!("templates/model.rs.in");
const EXERCISE: &str = include_str!("templates/exercise.rs.in");
const SOURCE: &str = include_str!("templates/source.rs.in");

/// The crate written, and how to build it.
pub struct Written {
    pub crate_dir: PathBuf,
    /// The checkout's root when the crate lies inside it: then it builds only as a member of its workspace.
    pub inside: Option<PathBuf>,
}

/// The checkout's `workspace/` folder, found upwards from `start`.
fn workspace_dir(start: &Path) -> Option<PathBuf> {
    let start = std::fs::canonicalize(start).ok()?;
    start
        .ancestors()
        .map(|a| a.join("workspace"))
        .find(|w| w.join("plugin-api").join("Cargo.toml").exists())
}

/// `to` relative to `from` when `from` lies under `root` (both canonical), so a crate inside the checkout keeps
/// building when the checkout moves; otherwise `to` itself.
fn dependency_path(from: &Path, root: &Path, to: &Path) -> String {
    match from.strip_prefix(root) {
        Ok(below) => {
            let up = below
                .components()
                .filter(|c| matches!(c, Component::Normal(_)))
                .count();
            let mut path = PathBuf::new();
            for _ in 0..up {
                path.push("..");
            }
            path.push(to.strip_prefix(root).unwrap_or(to));
            path.display().to_string()
        }
        Err(_) => to.display().to_string(),
    }
}

pub fn new_plugin(name: &str, kind: &str, dir: &Path) -> Result<Written, String> {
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
    // The crate needs the plugin API's sources: above the target folder, else above the working directory, so a
    // crate can also be written outside the checkout.
    let workspace = workspace_dir(dir)
        .or_else(|| std::env::current_dir().ok().and_then(|d| workspace_dir(&d)))
        .ok_or_else(|| {
            format!(
                "{}: neither it nor the working directory is inside an armbench checkout (no workspace/plugin-api \
                 above them); run armbench plugin new from inside one",
                dir.display()
            )
        })?;
    let root = workspace.parent().unwrap_or(&workspace).to_path_buf();
    let src = crate_dir.join("src");
    std::fs::create_dir_all(&src).map_err(|e| format!("{}: {e}", src.display()))?;
    let crate_dir = std::fs::canonicalize(&crate_dir).unwrap_or(crate_dir);
    let path_to = |member: &str| dependency_path(&crate_dir, &root, &workspace.join(member));
    let fill = |text: &str| {
        text.replace("{{extra}}", extra)
            .replace("{{crate}}", &format!("armbench-plugin-{name}"))
            .replace("{{name}}", name)
            .replace("{{kind}}", kind)
            .replace("{{api}}", &path_to("plugin-api"))
            .replace("{{dynamics}}", &path_to("dynamics"))
    };
    std::fs::write(crate_dir.join("Cargo.toml"), fill(CARGO))
        .map_err(|e| format!("{}: {e}", crate_dir.display()))?;
    std::fs::write(src.join("lib.rs"), fill(body))
        .map_err(|e| format!("{}: {e}", src.display()))?;
    let inside = crate_dir.starts_with(&root).then_some(root);
    Ok(Written { crate_dir, inside })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_inside_the_checkout_are_relative_and_outside_absolute() {
        let root = Path::new("/src/armbench");
        let api = root.join("workspace/plugin-api");
        assert_eq!(
            dependency_path(&root.join("plugins/band"), root, &api),
            "../../workspace/plugin-api"
        );
        assert_eq!(
            dependency_path(Path::new("/tmp/band"), root, &api),
            "/src/armbench/workspace/plugin-api"
        );
    }
}
