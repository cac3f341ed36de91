//! Outputs stay inside the output folder even when someone has planted symbolic links in it or in its state
//! folder: nothing is ever written through a link that was there before the run.

#![cfg(unix)]

use std::os::unix::fs::symlink;
use std::path::Path;

use armbench_e2e::{armbench, bundled, stderr};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Every file under `dir` with its bytes, sorted, following nothing.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).expect("list") {
        let path = entry.expect("entry").path();
        let meta = std::fs::symlink_metadata(&path).expect("meta");
        if meta.is_dir() {
            out.extend(snapshot(&path));
        } else {
            out.push((
                path.display().to_string(),
                std::fs::read(&path).unwrap_or_default(),
            ));
        }
    }
    out.sort();
    out
}

#[test]
fn planted_links_are_replaced_never_followed() {
    let dir = tempfile::tempdir().expect("tempdir");
    let victim = dir.path().join("victim");
    std::fs::create_dir(&victim).expect("mkdir");
    std::fs::write(victim.join("thesis.tex"), "precious").expect("write");
    std::fs::write(victim.join("report.pdf"), "someone else's").expect("write");
    let before = snapshot(&victim);

    let out = dir.path().join("out");
    let first = armbench(&["run", s(&bundled()), "--out", s(&out), "--quiet"]);
    assert!(first.status.success(), "{}", stderr(&first));

    // In the output folder: its tables folder and its report replaced by links into the victim.
    std::fs::remove_dir_all(out.join("tables")).expect("rm tables");
    symlink(&victim, out.join("tables")).expect("link tables");
    std::fs::remove_file(out.join("report.pdf")).expect("rm report");
    symlink(victim.join("report.pdf"), out.join("report.pdf")).expect("link report");
    // In the state folder: a "leftover staging folder" and a cache entry that are links into the victim.
    let state = dir.path().join(".out.armbench");
    symlink(&victim, state.join("staging-1")).expect("link staging");
    let entry = std::fs::read_dir(state.join("results"))
        .expect("results")
        .next()
        .expect("a result")
        .expect("entry")
        .path();
    std::fs::remove_file(&entry).expect("rm entry");
    symlink(victim.join("thesis.tex"), &entry).expect("link entry");

    let second = armbench(&["run", s(&bundled()), "--out", s(&out), "--quiet"]);
    assert!(second.status.success(), "{}", stderr(&second));

    assert_eq!(
        snapshot(&victim),
        before,
        "nothing was written through a link"
    );
    for path in [out.join("tables"), out.join("report.pdf"), entry.clone()] {
        let meta = std::fs::symlink_metadata(&path).expect("exists");
        assert!(
            !meta.file_type().is_symlink(),
            "{} is still a link",
            path.display()
        );
    }
    assert!(out.join("tables/summary.parquet").is_file());
    assert!(
        std::fs::read(out.join("report.pdf"))
            .expect("pdf")
            .starts_with(b"%PDF")
    );
    assert!(
        !state.join("staging-1").exists(),
        "the planted leftover was removed, as a link"
    );
}
