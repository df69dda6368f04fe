//! `brakefe`: the command line over the `cases` crate.
//!
//! - `brakefe run CASE.toml [--out DIR]`
//! - `brakefe batch [CASES_OR_DIRS…] [--out DIR] [--jobs N]` (no inputs: the seed cases)
//! - `brakefe mesh CASE.toml [--out DIR]`

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "brakefe", version, about = "Finite-element thermal-structural solver for brake discs")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one case; outputs go to DIR/<case name>/ (default DIR = out).
    Run {
        case: PathBuf,
        #[arg(long, default_value = "out")]
        out: PathBuf,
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
        Command::Run { case, out } => {
            let dir = out.join(cases::case_name(&case));
            let o = cases::run_case(&case, &dir)?;
            println!("{}: {} → {}", o.name, o.model, o.out_dir.display());
            for (k, v) in &o.metrics {
                println!("  {k:<24} {v}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Mesh { case, out } => {
            let dir = out.join(format!("{}-mesh", cases::case_name(&case)));
            let path = cases::mesh_case(&case, &dir)?;
            println!("mesh written to {}", path.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Batch { inputs, out, jobs } => {
            let inputs = if inputs.is_empty() { vec![cases::batch::seed_dir()] } else { inputs };
            let files = cases::batch::collect(&inputs)?;
            if files.is_empty() {
                anyhow::bail!("no *.toml case files found in {inputs:?}");
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(jobs.unwrap_or(0))
                .build()
                .context("building the thread pool")?;
            let bar = ProgressBar::new(files.len() as u64);
            bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} {msg}").expect("valid template"));
            let clock = std::time::Instant::now();
            let rows = pool.install(|| {
                cases::batch::run_batch(&files, &out, &|row| {
                    if let Err(e) = &row.result {
                        bar.println(format!("FAILED {}: {e}", row.name));
                    }
                    bar.set_message(row.name.clone());
                    bar.inc(1);
                })
            });
            bar.finish_and_clear();
            let summary = out.join("summary.csv");
            cases::batch::write_summary(&rows, &summary)?;
            let failed = rows.iter().filter(|r| r.result.is_err()).count();
            println!(
                "{} cases, {} ok, {} failed in {:.2} s; summary: {}",
                rows.len(),
                rows.len() - failed,
                failed,
                clock.elapsed().as_secs_f64(),
                summary.display()
            );
            Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
        }
    }
}
