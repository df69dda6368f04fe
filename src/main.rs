//! `brakefe`: the command line over the `cases` crate.
//!
//! - `brakefe run CASE.toml [--set KEY=VALUE…] [--case NAME] [--out DIR]`
//! - `brakefe batch [CASES_STUDIES_OR_DIRS…] [--out DIR] [--jobs N] [--shard i/N] [--force]`
//!   (no inputs: the seeds)
//! - `brakefe merge OUT…` (shard tables → summary.csv)
//! - `brakefe study STUDY.toml --list`
//! - `brakefe check CASES_STUDIES_OR_DIRS…`
//! - `brakefe mesh CASE.toml [--out DIR]`
//! - `brakefe export CASE.toml --format calculix [--out DIR]`
//! - `brakefe compare RESULTS_DIR --reported FILE.csv [--out FILE]`
//! - `brakefe report RESULTS_DIR [--reported FILE.csv] [--out report.html]`

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

mod yardstick;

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

/// The formats of `brakefe export`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum ExportFormat {
    /// A CalculiX (ccx) `.inp` deck.
    Calculix,
}

#[derive(Subcommand)]
enum Command {
    /// Run one case; outputs go to `DIR/<case name>/` (default DIR = out).
    Run {
        /// A case file, or a study file with `--case NAME`.
        case: PathBuf,
        /// Override a value: dotted key = TOML value (`load.mass=261`,
        /// `disc.material=stainless_steel`); repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// The case of a study file to run (see `brakefe study FILE --list`).
        #[arg(long = "case", value_name = "NAME")]
        case_name: Option<String>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Refuse a thermal case whose estimated run time exceeds this many seconds
        /// (default 86400; see README "Limits").
        #[arg(long)]
        max_seconds: Option<f64>,
    },
    /// Print the cases a study file generates (name and axis values), without running.
    Study {
        study: PathBuf,
        /// List the cases (the default).
        #[arg(long)]
        list: bool,
        /// Also write each case as `DIR/<name>.toml` (to inspect or run them one by one).
        #[arg(long, value_name = "DIR")]
        write: Option<PathBuf>,
    },
    /// Validate cases, studies and directories without running them; one line per case;
    /// exit status 1 if any fails.
    Check {
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
    },
    /// Run many cases in parallel (default: the shipped seed cases) and write DIR/summary.csv.
    Batch {
        inputs: Vec<PathBuf>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Parallel cases (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only shard i of N (0-based, 1 <= N <= 10000) and write
        /// DIR/summary.shard-i-of-N.csv; `brakefe merge` joins the shards.
        #[arg(long, value_name = "i/N")]
        shard: Option<String>,
        /// Run every case, also those whose complete result from the same case text is
        /// already in DIR (by default they are skipped).
        #[arg(long)]
        force: bool,
    },
    /// Join the summary.shard-i-of-N.csv tables of a sharded batch (directories or files)
    /// into one summary.csv, as the unsharded batch writes it.
    Merge {
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Where summary.csv goes (default: the first input directory).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Time the stages of cases (median of --repeat runs, release build recommended).
    Bench {
        /// Case files (default: the strip and sector seed cases
        /// strip2d-ci-191kg-r55-60kmph-planar and sector3d-ci-191kg-r55-60kmph).
        cases: Vec<PathBuf>,
        #[arg(long, default_value_t = 5)]
        repeat: usize,
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
    },
    /// Write only the mesh of a case (VTU, with node sets as point data).
    Mesh {
        /// A case file, or a study file with --case.
        case: PathBuf,
        /// The case of a study file to mesh.
        #[arg(long = "case", value_name = "NAME")]
        case_name: Option<String>,
        /// Overrides KEY=VALUE, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Write the thermal model of a case as another solver's input deck:
    /// `DIR/<case name>-calculix/<case name>.inp` (see README "Export to CalculiX").
    Export {
        case: PathBuf,
        #[arg(long, value_enum)]
        format: ExportFormat,
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Compare results with reported values; exit 0 all within tolerance, 1 otherwise.
    Compare {
        /// A `brakefe batch --out` directory.
        results: PathBuf,
        /// Table `case,quantity,value,unit,time,location,tolerance,source`.
        #[arg(long)]
        reported: PathBuf,
        /// Where to write the comparison (default RESULTS/comparison.csv).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write a self-contained HTML report (inline SVG plots) and the plots as SVG files.
    Report {
        results: PathBuf,
        /// Reported values to tabulate and overlay.
        #[arg(long)]
        reported: Option<PathBuf>,
        /// The HTML file (default RESULTS/report.html; plots in STEM_plots/ beside it).
        #[arg(long)]
        out: Option<PathBuf>,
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
            set,
            case_name,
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
            run(&case, &set, case_name.as_deref(), &out)
        }
        Command::Study {
            study,
            list: _,
            write,
        } => {
            let (st, generated) = cases::study::load(&study)?;
            say!(
                "study {} ({}): {} cases",
                st.name,
                study.display(),
                generated.len()
            );
            for c in &generated {
                say!("{}  {}", c.name, c.values_text());
            }
            if let Some(dir) = write {
                std::fs::create_dir_all(&dir)
                    .with_context(|| format!("creating {}", dir.display()))?;
                for c in &generated {
                    let path = dir.join(format!("{}.toml", c.name));
                    output::atomic_write(&path, cases::trace::toml_text(&c.doc).as_bytes())?;
                }
                say!(
                    "{} case files written to {}",
                    generated.len(),
                    dir.display()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Check { inputs } => check(&inputs),
        Command::Mesh {
            case,
            case_name,
            set,
            out,
        } => {
            let (doc, name) = case_doc(&case, case_name.as_deref(), &set)?;
            let dir = out.join(format!("{name}-mesh"));
            cases::batch::prepare_out(&out)?;
            let ctx = cases::CaseContext {
                file: case.clone(),
                out_dir: dir,
            };
            let path = cases::mesh_doc(&ctx, doc)?;
            say!("mesh written to {}", path.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Export { case, format, out } => {
            let (format, suffix) = match format {
                ExportFormat::Calculix => (cases::export::Format::Calculix, "calculix"),
            };
            let dir = out.join(format!("{}-{suffix}", cases::case_name(&case)?));
            cases::batch::prepare_out(&out)?;
            let done = cases::export::export_case(&case, &dir, format)?;
            say!(
                "{suffix} deck written to {} ({} elements; heat input {:.6e} J)",
                done.path.display(),
                done.deck.element_type,
                done.deck.heat_in
            );
            for n in &done.deck.notes {
                say!("note: {n}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench {
            cases: files,
            repeat,
            out,
        } => {
            let files = if files.is_empty() {
                [
                    "strip2d-ci-191kg-r55-60kmph-planar",
                    "sector3d-ci-191kg-r55-60kmph",
                ]
                .iter()
                .map(|n| cases::batch::seed_case(n).with_context(|| format!("no seed {n}")))
                .collect::<Result<Vec<_>>>()?
            } else {
                cases::batch::collect_all(&files)?
            };
            bench(&files, repeat.max(1), &out)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Batch {
            inputs,
            out,
            jobs,
            shard,
            force,
        } => {
            let shard = shard
                .map(|s| cases::shard::Shard::parse(&s))
                .transpose()
                .map_err(anyhow::Error::msg)?;
            let opts = cases::batch::BatchOptions { shard, force };
            batch(inputs, &out, jobs, opts)
        }
        Command::Merge { inputs, out } => merge(&inputs, out),
        Command::Compare {
            results,
            reported,
            out,
        } => {
            let table = results::read_reported(&reported)?;
            let cmp = results::compare(&results, &table)?;
            let path = out.unwrap_or_else(|| results.join("comparison.csv"));
            cmp.write_csv(&path)?;
            say!("{}", cmp.terminal_table());
            say!("comparison written to {}", path.display());
            Ok(if cmp.all_within() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        Command::Report {
            results,
            reported,
            out,
        } => {
            let cmp = match &reported {
                Some(f) => Some(results::compare(&results, &results::read_reported(f)?)?),
                None => None,
            };
            let cases = results::load_dir(&results)?;
            let html = out.unwrap_or_else(|| results.join("report.html"));
            let r = results::report::write_report(&results, &cases, cmp.as_ref(), &html)?;
            say!(
                "report of {} thermal and {} dynamics cases, {} plots: {} (SVG files in {})",
                r.cases.0,
                r.cases.1,
                r.plots,
                r.html.display(),
                r.plots_dir.display()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// A progress bar on stderr for the stages of one run (time steps, stress solves): one bar
/// per stage, removed when the stage ends.
fn install_progress_bar() {
    let bar: std::sync::Mutex<Option<ProgressBar>> = std::sync::Mutex::new(None);
    cases::progress::set_sink(move |p| {
        use cases::progress::Progress;
        let Ok(mut bar) = bar.lock() else { return };
        match p {
            Progress::Start { stage, total } => {
                if let Some(old) = bar.take() {
                    old.finish_and_clear();
                }
                let b = ProgressBar::new(total as u64);
                b.set_style(
                    ProgressStyle::with_template(
                        "{msg:14} {bar:40} {pos}/{len} {elapsed} (eta {eta})",
                    )
                    .expect("valid template"),
                );
                b.set_message(stage.to_string());
                *bar = Some(b);
            }
            Progress::Done(n) => {
                if let Some(b) = bar.as_ref() {
                    b.set_position(n as u64);
                }
            }
            Progress::Finish => {
                if let Some(b) = bar.take() {
                    b.finish_and_clear();
                }
            }
        }
    });
}

/// `brakefe batch`: every case of `inputs` (default: the seed cases) into `out`, one line
/// per finished case on stderr (with a progress bar on a terminal), then `summary.csv`.
fn batch(
    inputs: Vec<PathBuf>,
    out: &std::path::Path,
    jobs: Option<usize>,
    opts: cases::batch::BatchOptions,
) -> Result<ExitCode> {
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
        let bar = ProgressBar::new(cases::batch::row_count(&inputs, opts.shard) as u64);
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
        cases::batch::batch_with(&inputs, out, opts, &|row| {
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
    if rows.is_empty() && opts.shard.is_none() {
        anyhow::bail!("no *.toml case files found in {inputs:?}");
    }
    let summary = out.join(match opts.shard {
        Some(s) => s.summary_name(),
        None => "summary.csv".into(),
    });
    cases::batch::write_summary(&rows, &summary)?;
    let failed = rows.iter().filter(|r| r.result.is_err()).count();
    let skipped = rows.iter().filter(|r| r.skipped).count();
    say!(
        "{}{} cases, {} ok ({skipped} skipped: already done), {} failed in {:.2} s; summary: {}",
        opts.shard
            .map(|s| format!("shard {s}: "))
            .unwrap_or_default(),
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

/// `brakefe merge`: the shard tables of `inputs` into `out/summary.csv` (default: the
/// first input directory, or the directory of the first input file).
fn merge(inputs: &[PathBuf], out: Option<PathBuf>) -> Result<ExitCode> {
    let (header, rows) = cases::merge::merge(inputs)?;
    let dir = match out {
        Some(d) => d,
        None => {
            let first = &inputs[0];
            match first.is_dir() {
                true => first.clone(),
                false => first.parent().map(PathBuf::from).unwrap_or_default(),
            }
        }
    };
    let path = dir.join("summary.csv");
    output::write_csv_table(&path, &header, &rows)?;
    say!("{} rows merged into {}", rows.len(), path.display());
    Ok(ExitCode::SUCCESS)
}

/// `brakefe run`: one case file (or one case of a study), with `--set` overrides checked
/// before anything runs; prints the rounded summary with units.
/// The case of `file` to run or mesh: a case file, or the case `case_name` of a study
/// file (or its only case), with `--set` overrides applied and checked; and its name.
fn pick_case(
    file: &std::path::Path,
    case_name: Option<&str>,
    sets: &[String],
) -> Result<(cases::batch::CaseInput, toml::Table, String)> {
    let input = if cases::batch::is_study_file(file) {
        let all = cases::batch::study_inputs(file)?;
        let names: Vec<String> = all.iter().filter_map(|c| c.name().ok()).collect();
        match case_name {
            Some(n) => all
                .into_iter()
                .find(|c| c.name().is_ok_and(|m| m == n))
                .with_context(|| {
                    format!(
                        "{}: no case `{n}`; the study has {}",
                        file.display(),
                        names.join(", ")
                    )
                })?,
            None if all.len() == 1 => all.into_iter().next().context("one case")?,
            None => anyhow::bail!(
                "{} is a study of {} cases: pick one with --case NAME ({}), or run them all \
                 with `brakefe batch`",
                file.display(),
                names.len(),
                names.join(", ")
            ),
        }
    } else {
        if let Some(n) = case_name {
            anyhow::bail!("--case {n}: {} is a case file, not a study", file.display());
        }
        cases::batch::CaseInput {
            file: file.to_path_buf(),
            generated: None,
        }
    };
    let ctx = cases::CaseContext {
        file: file.to_path_buf(),
        out_dir: std::path::PathBuf::new(),
    };
    let doc = cases::apply_overrides(&ctx, input.doc()?, sets)?;
    let name = match doc.get("name") {
        Some(toml::Value::String(n)) => {
            cases::parse::check_name(&ctx, n)?;
            n.clone()
        }
        _ => cases::case_name(file)?,
    };
    Ok((input, doc, name))
}

/// [`pick_case`] without the input.
fn case_doc(
    file: &std::path::Path,
    case_name: Option<&str>,
    sets: &[String],
) -> Result<(toml::Table, String)> {
    pick_case(file, case_name, sets).map(|(_, d, n)| (d, n))
}

fn run(
    file: &std::path::Path,
    sets: &[String],
    case_name: Option<&str>,
    out: &std::path::Path,
) -> Result<ExitCode> {
    let (input, doc, name) = pick_case(file, case_name, sets)?;
    cases::batch::prepare_out(out)?;
    let ctx = cases::CaseContext {
        file: file.to_path_buf(),
        out_dir: out.join(&name),
    };
    let trace = cases::trace::Trace {
        case_toml: cases::trace::toml_text(&doc),
        study: input.generated.as_ref().map(|g| g.info.clone()),
    };
    if std::io::stderr().is_terminal() {
        install_progress_bar();
    }
    let o = cases::run_doc(&ctx, doc, &trace, std::time::Instant::now());
    // a stage cut short by an error leaves its bar: clear it before the message
    cases::progress::report(cases::progress::Progress::Finish);
    let o = o?;
    say!("{}: {} → {}", o.name, o.model, o.out_dir.display());
    for line in cases::readout::terminal_lines(&o) {
        say!("  {line}");
    }
    for w in &o.warnings {
        say!("warning: {w}");
    }
    Ok(ExitCode::SUCCESS)
}

/// `brakefe check`: validate every case (studies expanded) without running; one line per
/// case, exit status 1 if any fails.
fn check(inputs: &[PathBuf]) -> Result<ExitCode> {
    let (found, errors) = cases::batch::collect_cases(inputs);
    let mut failed = errors.len();
    for (p, e) in &errors {
        say!("FAILED {}: {e}", p.display());
    }
    for c in &found {
        let ctx = cases::CaseContext {
            file: c.file.clone(),
            out_dir: PathBuf::new(),
        };
        let verdict = c
            .doc()
            .and_then(|d| cases::validate(&ctx, d))
            .and_then(|m| c.name().map(|n| (n, m)));
        match verdict {
            Ok((name, model)) => say!("ok     {name} ({}) {}", model.name(), c.file.display()),
            Err(e) => {
                failed += 1;
                say!("FAILED {}: {e}", c.label());
            }
        }
    }
    say!(
        "{} cases checked, {failed} failed",
        found.len() + errors.len()
    );
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The line printed for a finished batch row: `[n] ok NAME (s) <result>` (the peak
/// temperature or first frequency, rounded, with units) and its warnings, or
/// `[n] FAILED NAME: error`.
fn row_line(n: usize, row: &cases::batch::BatchRow) -> String {
    match &row.result {
        Ok(_) if row.skipped => format!(
            "[{n}] skipped {} (complete result of the same case already there)",
            row.name
        ),
        Ok(o) => {
            let mut line = format!("[{n}] ok {} ({:.2} s)", row.name, row.seconds);
            let result = cases::readout::short_line(o);
            if !result.is_empty() {
                line.push(' ');
                line.push_str(&result);
            }
            if !o.warnings.is_empty() {
                line.push_str(&format!(
                    " [{} warning{}: {}]",
                    o.warnings.len(),
                    if o.warnings.len() == 1 { "" } else { "s" },
                    o.warnings.join("; ")
                ));
            }
            line
        }
        Err(e) => format!("[{n}] FAILED {}: {e}", row.name),
    }
}

/// Run each case `repeat` times and print the median of every timing stage that the
/// case's summary.json reports, with the machine's thread count.
///
/// Then the yardstick (src/yardstick.rs): per case the dofs, the peak RSS of this process
/// after the case (cumulative: run one case per invocation for its own peak), the median
/// time per step, the bytes a step reads, the bound bytes / read bandwidth and the ratio.
fn bench(files: &[cases::batch::CaseInput], repeat: usize, out: &std::path::Path) -> Result<()> {
    say!(
        "brakefe bench: {} threads, median of {repeat} runs (seconds)",
        rayon::current_num_threads()
    );
    let mut rows = Vec::new();
    for f in files {
        let dir = out.join(f.name()?);
        let mut stages: Vec<(String, Vec<f64>)> = Vec::new();
        let mut wall = Vec::new();
        let mut info = String::new();
        let mut per_step = Vec::new();
        let mut summary = serde_json::Value::Null;
        for _ in 0..repeat {
            let clock = std::time::Instant::now();
            f.run(&dir)?;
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
            if let (Some(t), Some(n)) = (v["timing"]["steps"].as_f64(), v["steps"].as_f64()) {
                per_step.push(t / n);
            }
            summary = v;
        }
        per_step.sort_by(f64::total_cmp);
        let choice = &summary["linear_choice"];
        rows.push(yardstick::Row {
            case: f.name()?,
            dofs: summary["dofs"].as_u64().unwrap_or(0),
            method: choice["method"].as_str().unwrap_or("?").to_string(),
            peak_rss: yardstick::peak_rss(),
            step_seconds: per_step
                .get(per_step.len() / 2)
                .copied()
                .unwrap_or(f64::NAN),
            bytes_per_step: choice["cholesky_bytes_per_step"]
                .as_u64()
                .filter(|_| choice["method"] == "cholesky"),
        });
        say!("{}  ({info})", f.label());
        stages.push(("wall (incl. output)".into(), wall));
        for (k, mut xs) in stages {
            xs.sort_by(f64::total_cmp);
            say!("  {k:<22} {:>10.4}", xs[xs.len() / 2]);
        }
    }
    say!("{}", yardstick::table(&rows, yardstick::read_bandwidth(7)));
    Ok(())
}
