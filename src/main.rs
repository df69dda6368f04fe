//! `brakefe`: the command line over the `cases` crate.
//!
//! - `brakefe run CASE.toml [--out DIR]`
//! - `brakefe batch [CASES_OR_DIRS…] [--out DIR] [--jobs N]` (no inputs: the seed cases)
//! - `brakefe mesh CASE.toml [--out DIR]`

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// `println!` that ignores a closed stdout (e.g. `brakefe run … | head`) instead of panicking.
macro_rules! say {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

#[derive(Parser)]
#[command(
    name = "brakefe",
    version,
    about = "Finite-element thermal-structural solver for brake discs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one case; outputs go to `DIR/<case name>/` (default DIR = out).
    Run {
        case: PathBuf,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Refuse a thermal case whose estimated run time exceeds this many seconds
        /// (default 86400; see README "Limits").
        #[arg(long)]
        max_seconds: Option<f64>,
    },
    /// Run many cases in parallel (default: the shipped seed cases) and write DIR/summary.csv.
    Batch {
        inputs: Vec<PathBuf>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Parallel cases (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Time the stages of cases (median of --repeat runs, release build recommended).
    Bench {
        /// Case files (default: the default strip and sector seed cases).
        cases: Vec<PathBuf>,
        #[arg(long, default_value_t = 5)]
        repeat: usize,
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
    },
    /// Write only the mesh of a case (VTU, with node sets as point data).
    Mesh {
        case: PathBuf,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    match real_main() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn real_main() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            case,
            out,
            max_seconds,
        } => {
            if let Some(s) = max_seconds {
                anyhow::ensure!(
                    s.is_finite() && s > 0.0,
                    "--max-seconds {s}: give a number of seconds > 0"
                );
                cases::thermal::estimate::set_max_estimated_seconds(s);
            }
            let name = cases::case_name(&case)?;
            cases::batch::prepare_out(&out)?;
            let o = cases::run_case(&case, &out.join(name))?;
            say!("{}: {} → {}", o.name, o.model, o.out_dir.display());
            for (k, v) in &o.metrics {
                say!("  {k:<24} {v}");
            }
            for w in &o.warnings {
                say!("warning: {w}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Mesh { case, out } => {
            let dir = out.join(format!("{}-mesh", cases::case_name(&case)?));
            cases::batch::prepare_out(&out)?;
            let path = cases::mesh_case(&case, &dir)?;
            say!("mesh written to {}", path.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench {
            cases: files,
            repeat,
            out,
        } => {
            let files = if files.is_empty() {
                let seeds = cases::batch::seed_dir();
                vec![
                    seeds.join("strip2d/strip2d-ci-191kg-r55-60kmph-planar.toml"),
                    seeds.join("sector3d/sector3d-ci-191kg-r55-60kmph.toml"),
                ]
            } else {
                files
            };
            bench(&files, repeat.max(1), &out)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Batch { inputs, out, jobs } => batch(inputs, &out, jobs),
    }
}

/// `brakefe batch`: every case of `inputs` (default: the seed cases) into `out`, one line
/// per finished case on stderr (with a progress bar on a terminal), then `summary.csv`.
fn batch(inputs: Vec<PathBuf>, out: &std::path::Path, jobs: Option<usize>) -> Result<ExitCode> {
    let inputs = if inputs.is_empty() {
        vec![cases::batch::seed_dir()]
    } else {
        inputs
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("building the thread pool")?;
    // a bar on a terminal; plain lines (one per case) on a pipe or file
    let bar = if std::io::stderr().is_terminal() {
        let (files, errors) = cases::batch::collect_lenient(&inputs);
        let bar = ProgressBar::new((files.len() + errors.len()) as u64);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} {msg}")
                .expect("valid template"),
        );
        Some(bar)
    } else {
        None
    };
    let total = std::sync::atomic::AtomicUsize::new(0);
    let clock = std::time::Instant::now();
    let rows = pool.install(|| {
        cases::batch::batch(&inputs, out, &|row| {
            let n = total.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let line = row_line(n, row);
            match &bar {
                Some(bar) => {
                    bar.println(line);
                    bar.set_message(row.name.clone());
                    bar.inc(1);
                }
                None => eprintln!("{line}"),
            }
        })
    })?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    if rows.is_empty() {
        anyhow::bail!("no *.toml case files found in {inputs:?}");
    }
    let summary = out.join("summary.csv");
    cases::batch::write_summary(&rows, &summary)?;
    let failed = rows.iter().filter(|r| r.result.is_err()).count();
    say!(
        "{} cases, {} ok, {} failed in {:.2} s; summary: {}",
        rows.len(),
        rows.len() - failed,
        failed,
        clock.elapsed().as_secs_f64(),
        summary.display()
    );
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The line printed for a finished batch row: `[n] ok NAME (s)` or `[n] FAILED NAME: error`.
fn row_line(n: usize, row: &cases::batch::BatchRow) -> String {
    match &row.result {
        Ok(o) if !o.warnings.is_empty() => format!(
            "[{n}] ok {} ({:.2} s) [{} warning{}: {}]",
            row.name,
            row.seconds,
            o.warnings.len(),
            if o.warnings.len() == 1 { "" } else { "s" },
            o.warnings.join("; ")
        ),
        Ok(_) => format!("[{n}] ok {} ({:.2} s)", row.name, row.seconds),
        Err(e) => format!("[{n}] FAILED {}: {e}", row.name),
    }
}

/// Run each case `repeat` times and print the median of every timing stage that the
/// case's summary.json reports, with the machine's thread count.
fn bench(files: &[PathBuf], repeat: usize, out: &std::path::Path) -> Result<()> {
    say!(
        "brakefe bench: {} threads, median of {repeat} runs (seconds)",
        rayon::current_num_threads()
    );
    for f in files {
        let dir = out.join(cases::case_name(f)?);
        let mut stages: Vec<(String, Vec<f64>)> = Vec::new();
        let mut wall = Vec::new();
        let mut info = String::new();
        for _ in 0..repeat {
            let clock = std::time::Instant::now();
            cases::run_case(f, &dir)?;
            wall.push(clock.elapsed().as_secs_f64());
            let text = std::fs::read_to_string(dir.join("summary.json"))
                .context("reading summary.json")?;
            let v: serde_json::Value = serde_json::from_str(&text)?;
            if let Some(t) = v.get("timing").and_then(|t| t.as_object()) {
                for (k, x) in t {
                    if let Some(x) = x.as_f64() {
                        match stages.iter_mut().find(|s| s.0 == *k) {
                            Some(s) => s.1.push(x),
                            None => stages.push((k.clone(), vec![x])),
                        }
                    }
                }
            }
            info = format!(
                "nodes {} elements {} dofs {} steps {}",
                v["nodes"], v["elements"], v["dofs"], v["steps"]
            );
        }
        say!("{}  ({info})", f.display());
        stages.push(("wall (incl. output)".into(), wall));
        for (k, mut xs) in stages {
            xs.sort_by(f64::total_cmp);
            say!("  {k:<22} {:>10.4}", xs[xs.len() / 2]);
        }
    }
    Ok(())
}
