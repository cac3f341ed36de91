//! Study management end to end: the cache and what reruns recompute, crash safety under SIGKILL, the lock,
//! shards and merge, `--jobs`, `plan` with missing captures, `verify` and `init`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use armbench_e2e::{armbench, build_dir, bundled, root, stderr, variant};

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn run(protocol: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["run", s(protocol), "--out", s(out)];
    args.extend_from_slice(extra);
    armbench(&args)
}

/// The `N of M trials recomputed` of a run's summary line.
fn recomputed(o: &Output) -> (usize, usize) {
    let text = stdout(o);
    let words: Vec<&str> = text.split_whitespace().collect();
    let at = words
        .windows(4)
        .position(|w| w[1] == "of" && w[3] == "trials")
        .unwrap_or_else(|| panic!("no `N of M trials` in {text:?} ({})", stderr(o)));
    let n = |w: &str| w.parse::<usize>().expect("a count");
    (n(words[at]), n(words[at + 2]))
}

/// Every file under `tables/`, by name, with its bytes.
fn tables(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(out.join("tables"))
        .expect("tables folder")
        .map(|e| {
            let path = e.expect("entry").path();
            (
                path.file_name()
                    .expect("name")
                    .to_string_lossy()
                    .into_owned(),
                std::fs::read(&path).expect("read"),
            )
        })
        .collect();
    files.sort();
    files
}

/// The bundled study read from Nexus CSV files that `armbench simulate` wrote, so inputs can change.
fn from_files(dir: &Path) -> PathBuf {
    let sim = dir.join("sim");
    let o = armbench(&["simulate", s(&bundled()), "--out", s(&sim)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(bundled()).expect("bundled");
    let start = text.find("\nsource:\n").expect("source section") + 1;
    let end = text.find("\nreport:\n").expect("report section") + 1;
    let protocol = variant(dir, "from-files.yaml", &[]);
    std::fs::write(
        &protocol,
        format!(
            "{}source:\n  plugin: vicon-csv\n  trials_table: sim/trials.csv\n\n{}",
            &text[..start],
            &text[end..]
        ),
    )
    .expect("protocol");
    protocol
}

#[test]
fn reruns_recompute_exactly_what_changed() {
    let dir = tempfile::tempdir().expect("tempdir");
    let protocol = from_files(dir.path());
    let out = dir.path().join("out");

    let first = run(&protocol, &out, &[]);
    assert!(first.status.success(), "{}", stderr(&first));
    assert_eq!(recomputed(&first), (24, 24));

    // Nothing changed: nothing is recomputed and nothing rewritten.
    let pdf = std::fs::read(out.join("report.pdf")).expect("pdf");
    let second = run(&protocol, &out, &[]);
    assert!(second.status.success(), "{}", stderr(&second));
    assert_eq!(recomputed(&second), (0, 24));
    assert!(
        stdout(&second).starts_with("up to date"),
        "{}",
        stdout(&second)
    );
    assert_eq!(std::fs::read(out.join("report.pdf")).expect("pdf"), pdf);

    // One capture file's content changes: that trial alone.
    let file = dir.path().join("sim/female/curl-exoskeleton-3kg.csv");
    let text = std::fs::read_to_string(&file).expect("capture");
    let last_row = text.trim_end().rfind('\n').expect("rows") + 1;
    let mut edited = text.clone();
    // The last frame's first marker coordinate moves by 0.1 mm: still a valid file, no longer the same bytes.
    let field = edited[last_row..]
        .split(',')
        .take(2)
        .map(str::len)
        .sum::<usize>()
        + 2;
    let at = last_row + field;
    let end = at + edited[at..].find(',').expect("a coordinate");
    let value: f64 = edited[at..end].parse().expect("a number");
    edited.replace_range(at..end, &format!("{:.4}", value + 0.1));
    std::fs::write(&file, edited).expect("edit capture");
    let status = armbench(&["plan", s(&protocol), "--out", s(&out), "--format", "json"]);
    let plan: serde_json::Value = serde_json::from_slice(&status.stdout).expect("plan json");
    let stale: Vec<&str> = plan["trials"]
        .as_array()
        .expect("trials")
        .iter()
        .filter(|t| t["state"] == "stale")
        .map(|t| t["id"].as_str().expect("id"))
        .collect();
    assert_eq!(stale, ["female/curl/exoskeleton/3kg"]);
    let trial = plan["trials"]
        .as_array()
        .expect("trials")
        .iter()
        .find(|t| t["id"] == "female/curl/exoskeleton/3kg")
        .expect("the trial");
    assert_eq!(trial["changed"], serde_json::json!(["input"]), "{trial}");
    let third = run(&protocol, &out, &[]);
    assert!(third.status.success(), "{}", stderr(&third));
    assert_eq!(recomputed(&third), (1, 24));

    // A validity rule of one exercise: that exercise's 8 trials.
    let text = std::fs::read_to_string(&protocol).expect("protocol");
    let curl = "    movement: curl\n";
    assert!(text.contains(curl));
    std::fs::write(
        &protocol,
        text.replacen(
            curl,
            &format!("{curl}    validity: {{ lift_s: [0.5, 1.5] }}\n"),
            1,
        ),
    )
    .expect("edit protocol");
    let fourth = run(&protocol, &out, &[]);
    assert!(fourth.status.success(), "{}", stderr(&fourth));
    assert_eq!(recomputed(&fourth), (8, 24));

    // The report section only: rendered again, no trial recomputed.
    let text = std::fs::read_to_string(&protocol).expect("protocol");
    std::fs::write(
        &protocol,
        text.replacen(
            "\nreport:\n",
            "\nreport:\n  title: Only the title changed\n",
            1,
        ),
    )
    .expect("edit protocol");
    let fifth = run(&protocol, &out, &[]);
    assert!(fifth.status.success(), "{}", stderr(&fifth));
    assert_eq!(recomputed(&fifth), (0, 24));
    assert!(
        stdout(&fifth).contains("24 from the cache"),
        "{}",
        stdout(&fifth)
    );
    assert_ne!(std::fs::read(out.join("report.pdf")).expect("pdf"), pdf);

    // A study-wide rule: every trial.
    let text = std::fs::read_to_string(&protocol).expect("protocol");
    std::fs::write(
        &protocol,
        text.replacen(
            "  min_range_fraction: 0.8\n",
            "  min_range_fraction: 0.75\n",
            1,
        ),
    )
    .expect("edit protocol");
    let sixth = run(&protocol, &out, &[]);
    assert_eq!(recomputed(&sixth), (24, 24));

    let forced = run(&protocol, &out, &["--force"]);
    assert!(forced.status.success(), "{}", stderr(&forced));
    assert_eq!(recomputed(&forced), (24, 24));
}

/// The bundled study with the dumbbell at 36 more loads (240 trials), so that a run lasts long enough to be
/// caught partway.
fn long_study(dir: &Path) -> PathBuf {
    let loads: Vec<String> = (1..=38).map(|l| format!("{}", l as f64 / 10.0)).collect();
    variant(
        dir,
        "long.yaml",
        &[(
            "    model: free-weight\n",
            &format!(
                "    model: free-weight\n    loads_kg: [{}]\n",
                loads.join(", ")
            ),
        )],
    )
}

fn spawn_run(protocol: &Path, out: &Path) -> std::process::Child {
    Command::new(build_dir().join("armbench"))
        .args(["run", s(protocol), "--out", s(out), "--jobs", "1"])
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn")
}

fn wait_for(what: &str, mut ready: impl FnMut() -> bool) {
    let started = Instant::now();
    while !ready() {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "gave up waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn results(state: &Path) -> usize {
    std::fs::read_dir(state.join("results")).map_or(0, |d| d.count())
}

#[test]
fn a_killed_run_leaves_the_previous_outputs_and_the_next_run_resumes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let state = dir.path().join(".out.armbench");
    let first = run(&bundled(), &out, &[]);
    assert!(first.status.success(), "{}", stderr(&first));
    let before: Vec<(String, Vec<u8>)> = ["report.pdf", "manifest.json", "tables/summary.csv"]
        .iter()
        .map(|f| (f.to_string(), std::fs::read(out.join(f)).expect("output")))
        .collect();
    let kept = results(&state);
    assert_eq!(kept, 24);

    let long = long_study(dir.path());
    let mut child = spawn_run(&long, &out);
    // Partway: some of the long study's trials are in the cache, far from all 240.
    wait_for("trials to reach the cache", || results(&state) >= kept + 10);
    child.kill().expect("SIGKILL");
    child.wait().expect("reaped");
    let cached = results(&state);
    assert!(
        cached < kept + 240,
        "the run had finished before it was killed"
    );

    for (name, bytes) in &before {
        assert_eq!(
            &std::fs::read(out.join(name)).expect("still there"),
            bytes,
            "{name}"
        );
    }
    let summary = armbench_e2e::tables::read(&out, "summary");
    assert_eq!(
        summary.height(),
        24,
        "the previous tables are whole and readable"
    );

    // The kill left the lock signed by a process that is gone; the next run says so, and finishes from the cache.
    let next = run(&long, &out, &[]);
    assert!(next.status.success(), "{}", stderr(&next));
    assert!(
        stderr(&next).contains("cleared a stale lock left by a run that is no longer running (pid"),
        "{}",
        stderr(&next)
    );
    let (recomputed, total) = recomputed(&next);
    assert_eq!(total, 240);
    assert!(
        recomputed <= 240 - (cached - kept),
        "{recomputed} recomputed, though {} were cached",
        cached - kept
    );
    assert_eq!(armbench_e2e::tables::read(&out, "summary").height(), 240);
    let leftovers: Vec<_> = std::fs::read_dir(&state)
        .expect("state")
        .map(|e| e.expect("entry").file_name())
        .filter(|n| n.to_string_lossy().starts_with("staging-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_second_run_on_a_locked_output_names_the_holder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let lock = dir.path().join(".out.armbench/lock");
    let long = long_study(dir.path());
    let mut child = spawn_run(&long, &out);
    wait_for("the lock to be signed", || {
        std::fs::read_to_string(&lock).is_ok_and(|t| !t.is_empty())
    });
    let second = run(&bundled(), &out, &[]);
    let pid = child.id();
    child.kill().expect("kill");
    child.wait().expect("reaped");
    assert_eq!(second.status.code(), Some(1), "{}", stderr(&second));
    let e = stderr(&second);
    assert!(e.contains("is locked by another armbench run"), "{e}");
    assert!(e.contains(&format!("pid {pid} on ")), "{e}");
    assert!(e.contains("armbench run"), "{e}");
    assert!(!out.exists(), "the second run wrote nothing");
}

#[test]
fn shards_then_merge_give_the_tables_of_a_single_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (single, sharded) = (dir.path().join("single"), dir.path().join("sharded"));
    let o = run(&bundled(), &single, &[]);
    assert!(o.status.success(), "{}", stderr(&o));

    let shard = |which: &str| run(&bundled(), &sharded, &["--shard", which]);
    let one = shard("1/2");
    assert!(one.status.success(), "{}", stderr(&one));
    assert!(
        stdout(&one).contains("shard 1/2: 12 trials, 12 computed"),
        "{}",
        stdout(&one)
    );
    assert!(!sharded.exists(), "a shard writes no outputs");

    // A merge before every shard ran writes nothing and names what is missing.
    let early = armbench(&["merge", s(&bundled()), "--out", s(&sharded)]);
    assert_eq!(early.status.code(), Some(1));
    let e = stderr(&early);
    assert!(e.contains("12 of 24 trials have no result"), "{e}");
    assert!(e.contains("male/lateral-raise/dumbbell/3kg"), "{e}");
    assert!(!sharded.exists());

    let two = shard("2/2");
    assert!(two.status.success(), "{}", stderr(&two));
    let merged = armbench(&["merge", s(&bundled()), "--out", s(&sharded)]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    assert_eq!(recomputed(&merged), (0, 24));
    assert_eq!(tables(&single), tables(&sharded));

    for bad in ["0/2", "3/2", "2", "a/b"] {
        let o = run(&bundled(), &sharded, &["--shard", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            stderr(&o).contains("expected I/N with 1 <= I <= N"),
            "{}",
            stderr(&o)
        );
    }
}

#[test]
fn results_do_not_depend_on_the_number_of_jobs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    for (out, jobs) in [(&one, "1"), (&two, "2")] {
        let o = run(&bundled(), out, &["--jobs", jobs, "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            o.stdout.is_empty(),
            "--quiet prints nothing: {}",
            stdout(&o)
        );
    }
    let (a, b) = (tables(&one), tables(&two));
    assert_eq!(
        a.len(),
        22,
        "eleven tables (five of the torques, six of the statistics, uncertainty and overload), each as CSV and Parquet"
    );
    assert_eq!(a, b);
}

#[test]
fn plan_lists_exactly_the_trials_still_to_capture() {
    let dir = tempfile::tempdir().expect("tempdir");
    let protocol = from_files(dir.path());
    let gone = [
        (
            "male/front-raise/exoskeleton/3kg",
            "sim/male/front-raise-exoskeleton-3kg.csv",
        ),
        (
            "female/lateral-raise/dumbbell/1kg",
            "sim/female/lateral-raise-dumbbell-1kg.csv",
        ),
    ];
    for (_, file) in gone {
        std::fs::remove_file(dir.path().join(file)).expect("remove capture");
    }
    let out = dir.path().join("out");
    let o = armbench(&["plan", s(&protocol), "--out", s(&out), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plan: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let mut to_capture: Vec<&str> = plan["to_capture"]
        .as_array()
        .expect("list")
        .iter()
        .map(|v| v.as_str().expect("id"))
        .collect();
    to_capture.sort_unstable();
    let mut expected: Vec<&str> = gone.iter().map(|(id, _)| *id).collect();
    expected.sort_unstable();
    assert_eq!(to_capture, expected);
    assert_eq!(plan["counts"]["missing"], 2);
    assert_eq!(plan["counts"]["present"], 22);
    assert_eq!(plan["per_subject"]["male"]["missing"], 1);
    assert_eq!(
        plan["per_condition"]["front-raise/exoskeleton/3kg"]["missing"],
        1
    );

    let text = stdout(&armbench(&["status", s(&protocol), "--out", s(&out)]));
    assert!(text.contains("still to capture (2):"), "{text}");
    assert!(
        text.contains("0 processed · 0 stale · 0 failed · 22 present · 2 missing"),
        "{text}"
    );

    // A run needs every file.
    let o = run(&protocol, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
}

#[test]
fn verify_rehashes_the_inputs_and_the_outputs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let protocol = from_files(dir.path());
    let out = dir.path().join("out");
    let o = run(&protocol, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));

    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
            .expect("json");
    assert_eq!(manifest["inputs"].as_array().expect("inputs").len(), 24);
    assert_eq!(manifest["trials"]["total"], 24);
    assert!(manifest["plugins"].as_array().expect("plugins").len() >= 4);
    assert_eq!(manifest["command"][1], "run");
    let capture = dir.path().join("sim/male/curl-dumbbell-1kg.csv");
    let bytes = std::fs::read(&capture).expect("capture");
    let entry = manifest["inputs"]
        .as_array()
        .expect("inputs")
        .iter()
        .find(|i| i["trial"] == "male/curl/dumbbell/1kg")
        .expect("the trial's input");
    assert_eq!(entry["size"], bytes.len());
    assert_eq!(
        entry["sha256"],
        sha256_hex(&bytes),
        "the manifest's hash is the file's SHA-256"
    );

    let ok = armbench(&["verify", s(&out)]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    assert!(stdout(&ok).contains("none changed"), "{}", stdout(&ok));

    std::fs::write(&capture, [bytes.as_slice(), b"\n"].concat()).expect("edit");
    std::fs::remove_file(out.join("tables/reps.csv")).expect("remove");
    let bad = armbench(&["verify", s(&out)]);
    assert_eq!(bad.status.code(), Some(1));
    let text = stdout(&bad);
    assert!(
        text.contains("changed") && text.contains("curl-dumbbell-1kg.csv"),
        "{text}"
    );
    assert!(
        text.contains("missing") && text.contains("tables/reps.csv"),
        "{text}"
    );
    assert!(stderr(&bad).contains("2 of "), "{}", stderr(&bad));

    let none = armbench(&["verify", s(dir.path())]);
    assert_eq!(none.status.code(), Some(1));
    assert!(stderr(&none).contains("manifest.json"), "{}", stderr(&none));
}

/// SHA-256 as lowercase hex, computed here independently of armbench.
fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    format!("{:x}", sha2::Sha256::digest(bytes))
}

#[test]
fn init_starts_a_study_that_runs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let study = dir.path().join("pilot-2027");
    let o = armbench(&["init", s(&study)]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "protocol.yaml",
        "schema.json",
        "devices/wu-chen-prototype.yaml",
        ".gitignore",
        "README.md",
        "data/male/.gitkeep",
    ] {
        assert!(study.join(f).is_file(), "{f}");
    }
    let again = armbench(&["init", s(&study)]);
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("not empty"), "{}", stderr(&again));

    let protocol = study.join("protocol.yaml");
    let o = armbench(&["run", s(&protocol), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(study.join("out/report.pdf").is_file());
    let plan = stdout(&armbench(&["plan", s(&protocol)]));
    assert!(plan.starts_with("pilot-2027: 24 trials"), "{plan}");
    assert!(plan.contains("24 processed"), "{plan}");
    let ignored = std::fs::read_to_string(study.join(".gitignore")).expect("gitignore");
    assert!(ignored.contains("/out/") && ignored.contains("/.out.armbench/"));
}
