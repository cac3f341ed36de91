//! `armbench plugin new` writes a plugin crate of the asked kind, and refuses bad names, kinds and overwrites.

use armbench_e2e::{armbench, root, stderr};

#[test]
fn writes_each_kind_and_refuses_bad_requests() {
    // Inside the checkout, so the crate can point at workspace/plugin-api; removed at the end.
    let dir = root().join(format!(".scaffold-test-{}", std::process::id()));
    let d = dir.to_str().expect("utf-8");
    for (kind, trait_name) in [
        ("model", "Model"),
        ("exercise", "Exercise"),
        ("source", "Source"),
    ] {
        let name = format!("my-{kind}");
        let o = armbench(&["plugin", "new", &name, "--kind", kind, "--dir", d]);
        assert!(o.status.success(), "{kind}: {}", stderr(&o));
        let manifest =
            std::fs::read_to_string(dir.join(&name).join("Cargo.toml")).expect("Cargo.toml");
        assert!(
            manifest.contains("crate-type = [\"cdylib\", \"rlib\"]"),
            "{manifest}"
        );
        assert!(manifest.contains("workspace/plugin-api"), "{manifest}");
        let lib = std::fs::read_to_string(dir.join(&name).join("src/lib.rs")).expect("lib.rs");
        assert!(
            lib.contains(&format!("impl {trait_name} for Plugin")),
            "{kind}"
        );
        assert!(
            lib.contains(&format!("export_plugin!({kind}: Plugin)")),
            "{kind}"
        );
        assert!(
            lib.contains(&format!("const NAME: &'static str = \"{name}\";")),
            "{kind}"
        );
        assert!(!lib.contains("{{"), "{kind}: unfilled placeholder");
    }
    for (args, expected) in [
        (
            vec!["plugin", "new", "my-model", "--kind", "model", "--dir", d],
            "already exists",
        ),
        (
            vec!["plugin", "new", "My_Model", "--kind", "model", "--dir", d],
            "expected lower-case letters",
        ),
        (
            vec!["plugin", "new", "x", "--kind", "widget", "--dir", d],
            "expected `source`, `exercise` or `model`",
        ),
    ] {
        let o = armbench(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
}
