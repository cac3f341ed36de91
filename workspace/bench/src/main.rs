//! `armbench-scale`: the end-to-end scale benchmark. It writes a simulated cohort as Nexus CSV files with
//! `armbench simulate`, then times `armbench run` from those files to the statistics tables, and prints
//! trials/s, MB/s of input and peak RSS for each size and worker count, as a Markdown table. Beside each row
//! is the time of a fixed piece of work on as many cores ([`probe`]), after each run: how fast the machine
//! was while they ran.
//!
//! cargo build --release --workspace
//! target/release/armbench-scale --subjects 2 --subjects 200 --subjects 2000

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

use armbench_bench::{cohort, measure, probe};
use clap::Parser;

#[derive(Parser)]
#[command(about = "Time armbench on a simulated cohort read back from Nexus CSV files")]
struct Args {
    /// Cohort sizes to run, in subjects (12 trials each); repeatable.
    #[arg(long, default_value = "200")]
    subjects: Vec<usize>,
    /// Worker counts to time each size with; repeatable.
    #[arg(long, default_value = "2")]
    jobs: Vec<usize>,
    /// Timed runs per size and worker count; the table shows the fastest and the slowest.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Working folder (default: a new folder under the system's temporary folder, removed at the end).
    #[arg(long)]
    dir: Option<PathBuf>,
    /// The armbench executable (default: the one beside this program).
    #[arg(long)]
    armbench: Option<PathBuf>,
    /// The repository, for the exoskeleton's device file (default: where this program was built from).
    #[arg(long)]
    root: Option<PathBuf>,
    /// Keep the working folder.
    #[arg(long)]
    keep: bool,
    /// Use the capture files a kept working folder already holds instead of simulating them again.
    #[arg(long)]
    reuse: bool,
}

fn beside_me(name: &str) -> PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(|d| d.join(name)))
        .unwrap_or_else(|| PathBuf::from(name))
}

fn size_of_tree(dir: &Path) -> u64 {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .flatten()
        .map(|e| match e.file_type() {
            Ok(t) if t.is_dir() => size_of_tree(&e.path()),
            Ok(_) => e.metadata().map_or(0, |m| m.len()),
            Err(_) => 0,
        })
        .sum()
}

fn fail(message: String) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(1)
}

fn main() -> ExitCode {
    let args = Args::parse();
    let armbench = args
        .armbench
        .clone()
        .unwrap_or_else(|| beside_me(&format!("armbench{}", std::env::consts::EXE_SUFFIX)));
    if !armbench.exists() {
        return fail(format!(
            "{} is missing: build it first (cargo build --release --workspace)",
            armbench.display()
        ));
    }
    let root = args.root.clone().unwrap_or_else(|| {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .canonicalize()
            .unwrap_or_default()
    });
    let (dir, temporary) = match &args.dir {
        Some(d) => (d.clone(), false),
        None => (
            std::env::temp_dir().join(format!("armbench-scale-{}", std::process::id())),
            !args.keep,
        ),
    };
    let result = sizes(&args, &armbench, &root, &dir);
    if temporary {
        let _ = std::fs::remove_dir_all(&dir);
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

fn sizes(args: &Args, armbench: &Path, root: &Path, dir: &Path) -> Result<(), String> {
    println!(
        "| trials | input MB | jobs | wall s (best–worst of {}) | CPU s | trials/s | input MB/s | peak RSS MB | probe ms (fastest–slowest) |",
        args.runs
    );
    println!("|---:|---:|---:|---|---:|---:|---:|---:|---|");
    for &n in &args.subjects {
        let here = dir.join(format!("{n}-subjects"));
        let protocols =
            cohort::write(&here, root, n, 7).map_err(|e| format!("{}: {e}", here.display()))?;
        if !(args.reuse && protocols.data.join("trials.csv").exists()) {
            let made = measure::run(
                Command::new(armbench)
                    .arg("simulate")
                    .arg(&protocols.simulated)
                    .arg("--out")
                    .arg(&protocols.data)
                    .stdout(Stdio::null()),
            )
            .map_err(|e| format!("armbench simulate: {e}"))?;
            if !made.status.success() {
                return Err(format!("armbench simulate failed ({})", made.status));
            }
            eprintln!(
                "{n} subjects: {} trials simulated as Nexus CSV in {:.1} s",
                protocols.trials,
                made.wall.as_secs_f64()
            );
        }
        let input = size_of_tree(&protocols.data);
        let mb = input as f64 / 1e6;
        let out = here.join("out");
        for &jobs in &args.jobs {
            // One untimed run first, so the files are in the page cache and the cache folder exists.
            let mut timed = Vec::new();
            let mut probed = Vec::new();
            for run in 0..=args.runs {
                let m = measure::run(
                    Command::new(armbench)
                        .arg("run")
                        .arg(&protocols.from_files)
                        .arg("--out")
                        .arg(&out)
                        .args(["--force", "--quiet", "--jobs", &jobs.to_string()]),
                )
                .map_err(|e| format!("armbench run: {e}"))?;
                if !m.status.success() {
                    return Err(format!("armbench run failed ({})", m.status));
                }
                if run > 0 {
                    timed.push(m);
                }
                probed.push(probe::probe(jobs));
            }
            probed.sort();
            timed.sort_by_key(|m| m.wall);
            let (best, worst) = (timed[0], timed[timed.len() - 1]);
            let peak = timed.iter().map(|m| m.peak_rss).max().unwrap_or(0);
            let secs = best.wall.as_secs_f64();
            println!(
                "| {} | {mb:.0} | {jobs} | {:.2}–{:.2} | {:.2} | {:.0} | {:.0} | {:.0} | {:.0}–{:.0} |",
                protocols.trials,
                secs,
                worst.wall.as_secs_f64(),
                best.cpu.as_secs_f64(),
                protocols.trials as f64 / secs,
                mb / secs,
                peak as f64 / 1e6,
                probed[0].as_secs_f64() * 1e3,
                probed[probed.len() - 1].as_secs_f64() * 1e3,
            );
        }
        if !args.keep && !args.reuse {
            let _ = std::fs::remove_dir_all(&here);
        }
    }
    Ok(())
}
