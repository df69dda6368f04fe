//! Every shipped case runs and its outputs parse (after scikit-fem's
//! `test_examples.py`).
//!
//! What it checks: every `*.toml` under `cases/seeds/` (all models: `strip2d` and the
//! `frame2d`/`bounce_pitch` dynamics cases, `sector3d` when it lands), as shipped, run by
//! `cases::run_case` into a temporary directory, in parallel on the current rayon pool.
//! For each: the run succeeds; `summary.json` parses as a JSON object whose `model` is the
//! file's `model`; `history.csv` parses with `output::read_csv`, has `time` as its first
//! column, at least two rows, times non-decreasing and no NaN, infinity or empty cell
//! (cases without a time history — the modal `frame2d` cases — may omit it; every other
//! `*.csv` they write must parse, without empty cells, numbers except a `kind` text
//! column in the duty cycles' `phases.csv`); every `.pvd` passes
//! `output::check_series_consistent` (one array set, `TimeValue` = timestep); a thermal
//! case with stress has `stress.pvd` (with `temperature`, `displacement`, `stress`,
//! `von_mises`, `principal_1`) and a `stress_history.csv` with one row per stress
//! solve of `summary.json`; thermal cases
//! (`strip2d`, `sector3d`, `mesh`) also have `result.pvd` whose every `result_NNNN.vtu` exists,
//! `nodes`/`elements` > 0, a finite `max_temperature.value` ≥ the initial temperature and
//! a balance residual < 1e-8. Per-case wall time is printed (dev profile) so slow cases
//! can be given coarse settings.
//!
//! Coarse settings: the shipped `sector3d` cases take 9–28 s each in the dev profile
//! (200 steps on the 3D sector), ~5 min for the 24 on 2 cores, so this test runs a copy of
//! each with `steps = 10` (mesh, loads and everything else as shipped); set
//! `BRAKEFE_FULL_CASES=1` to run them as shipped.

use cases::batch::{collect_all, seed_dir};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn model_of(file: &Path) -> String {
    let doc: toml::Table = std::fs::read_to_string(file).unwrap().parse().unwrap();
    doc["model"].as_str().unwrap().to_string()
}

/// A history table: every cell a number (no empty cells: ParaView and spreadsheets read
/// them as 0).
fn read_history(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    read_table(path, &[])
}

/// A table whose cells are numbers except in the named text columns, none empty.
fn read_table(path: &Path, text: &[&str]) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let (header, rows) = output::read_csv_table(path).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        let mut v = Vec::with_capacity(r.len());
        for (c, cell) in r.iter().enumerate() {
            if text.contains(&header[c].as_str()) {
                if cell.is_empty() {
                    return Err(format!("row {i} column {:?} is empty", header[c]));
                }
                continue;
            }
            v.push(cell.parse::<f64>().map_err(|_| {
                format!("row {i} column {:?}: {cell:?} is not a number", header[c])
            })?);
        }
        out.push(v);
    }
    Ok((header, out))
}

/// Every `.pvd` of `dir` passes `output::check_series_consistent` (one array set, a
/// `TimeValue` equal to the timestep in each file); returns the number of files.
fn check_collections(dir: &Path) -> Result<usize, String> {
    let mut files = 0;
    for entry in std::fs::read_dir(dir).map_err(|e| e.to_string())? {
        let p = entry.map_err(|e| e.to_string())?.path();
        if p.extension().is_some_and(|e| e == "pvd") {
            let report =
                output::check_series_consistent(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            files += report.entries.len();
        }
    }
    Ok(files)
}

fn check_outputs(file: &Path, model: &str, dir: &Path) -> Result<String, String> {
    let ctx = |m: String| format!("{}: {m}", file.display());
    let text = std::fs::read_to_string(dir.join("summary.json"))
        .map_err(|e| ctx(format!("summary.json: {e}")))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| ctx(format!("summary.json: {e}")))?;
    if !summary.is_object() {
        return Err(ctx("summary.json is not an object".into()));
    }
    if summary["model"].as_str() != Some(model) {
        return Err(ctx(format!("summary model {} ≠ {model}", summary["model"])));
    }
    let thermal = model == "strip2d" || model == "sector3d" || model == "mesh";
    for entry in std::fs::read_dir(dir).map_err(|e| ctx(e.to_string()))? {
        let p = entry.map_err(|e| ctx(e.to_string()))?.path();
        if p.extension().is_some_and(|e| e == "csv") {
            // phases.csv (duty cycles) names each phase's kind
            read_table(&p, &["kind"]).map_err(|e| ctx(format!("{}: {e}", p.display())))?;
        }
    }
    if !thermal && !dir.join("history.csv").exists() {
        return Ok("no history.csv (not a time history)".into());
    }
    let (header, rows) =
        read_history(&dir.join("history.csv")).map_err(|e| ctx(format!("history.csv: {e}")))?;
    if header.first().map(String::as_str) != Some("time") {
        return Err(ctx(format!(
            "history.csv header starts with {:?}",
            header.first()
        )));
    }
    if rows.len() < 2 {
        return Err(ctx(format!("history.csv has {} rows", rows.len())));
    }
    if let Some((i, _)) = rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.iter().any(|v| !v.is_finite()))
    {
        return Err(ctx(format!("history.csv row {i} has a non-finite value")));
    }
    if rows.windows(2).any(|w| w[1][0] < w[0][0]) {
        return Err(ctx("history.csv times decrease".into()));
    }
    let mut note = format!("{} history rows × {} columns", rows.len(), header.len());
    let series_files = check_collections(dir).map_err(ctx)?;
    if series_files > 0 {
        note += &format!(", {series_files} series files consistent");
    }
    if thermal && summary["stress"].is_object() {
        for f in ["stress.pvd", "stress_history.csv"] {
            if !dir.join(f).is_file() {
                return Err(ctx(format!("stress run without {f}")));
            }
        }
        let series = output::check_series_consistent(&dir.join("stress.pvd"))
            .map_err(|e| ctx(format!("stress.pvd: {e}")))?;
        let names: Vec<&str> = series
            .first
            .point_arrays
            .iter()
            .map(|a| a.name.as_str())
            .collect();
        for want in [
            "temperature",
            "displacement",
            "stress",
            "von_mises",
            "principal_1",
        ] {
            if !names.contains(&want) {
                return Err(ctx(format!("stress.pvd files have no {want}: {names:?}")));
            }
        }
        let (sh, srows) = read_history(&dir.join("stress_history.csv"))
            .map_err(|e| ctx(format!("stress_history.csv: {e}")))?;
        let solves = summary["stress"]["times"].as_array().map_or(0, Vec::len);
        if sh.first().map(String::as_str) != Some("time") || srows.len() != solves {
            return Err(ctx(format!(
                "stress_history.csv: header {sh:?}, {} rows for {solves} stress solves",
                srows.len()
            )));
        }
    }
    if thermal {
        let pvd = std::fs::read_to_string(dir.join("result.pvd"))
            .map_err(|e| ctx(format!("result.pvd: {e}")))?;
        let vtus: Vec<&str> = pvd
            .split("file=\"")
            .skip(1)
            .map(|s| s.split('"').next().unwrap())
            .collect();
        if vtus.is_empty() {
            return Err(ctx("result.pvd lists no files".into()));
        }
        for v in &vtus {
            if !dir.join(v).is_file() {
                return Err(ctx(format!("result.pvd lists missing {v}")));
            }
        }
        let num = |k: &[&str]| k.iter().fold(&summary, |v, p| &v[*p]).as_f64();
        let t0 = num(&["initial_temperature"]).unwrap_or(f64::NAN);
        let tmax = num(&["max_temperature", "value"]).unwrap_or(f64::NAN);
        let res = num(&["energy", "balance_residual"]).unwrap_or(f64::NAN);
        if !(num(&["nodes"]).unwrap_or(0.0) > 0.0 && num(&["elements"]).unwrap_or(0.0) > 0.0) {
            return Err(ctx("nodes/elements missing or zero".into()));
        }
        if !(tmax.is_finite() && tmax >= t0) {
            return Err(ctx(format!("max temperature {tmax} vs initial {t0}")));
        }
        if res.is_nan() || res >= 1e-8 {
            return Err(ctx(format!("balance residual {res}")));
        }
        note += &format!(
            ", {} vtu, max T {tmax:.2} K, residual {res:.1e}",
            vtus.len()
        );
    }
    Ok(note)
}

/// The case file to run: the shipped one, or a copy with fewer steps for slow models.
fn coarse_copy(file: &Path, model: &str, copy: &Path) -> PathBuf {
    if model != "sector3d" || std::env::var("BRAKEFE_FULL_CASES").is_ok_and(|v| v == "1") {
        return file.to_path_buf();
    }
    let text = std::fs::read_to_string(file).unwrap();
    // the duty-cycle seeds set their own (coarse) steps per phase
    if text.contains("load.cycle") {
        return file.to_path_buf();
    }
    let coarse = text.replace("steps = 200", "steps = 10");
    assert_ne!(
        coarse,
        text,
        "{}: no `steps = 200` to coarsen",
        file.display()
    );
    std::fs::write(copy, coarse).unwrap();
    copy.to_path_buf()
}

#[test]
fn every_shipped_case_runs_and_its_outputs_parse() {
    let tmp = tempfile::tempdir().unwrap();
    // the study cases as files (the study's case written out), the dynamics files as they are
    let gen = tmp.path().join("generated");
    std::fs::create_dir_all(&gen).unwrap();
    let files: Vec<PathBuf> = collect_all(&[seed_dir()])
        .unwrap()
        .iter()
        .map(|c| c.as_file(&gen).unwrap())
        .collect();
    assert!(
        !files.is_empty(),
        "no shipped cases under {}",
        seed_dir().display()
    );
    let clock = Instant::now();
    let results: Vec<(PathBuf, String, f64, Result<String, String>)> = files
        .par_iter()
        .enumerate()
        .map(|(i, f)| {
            let model = model_of(f);
            let out = tmp.path().join(format!("case{i:03}"));
            let t = Instant::now();
            let run = coarse_copy(f, &model, &tmp.path().join(format!("case{i:03}.toml")));
            let r = cases::run_case(&run, &out)
                .map_err(|e| format!("{}: run failed: {e}", f.display()))
                .and_then(|_| check_outputs(f, &model, &out));
            (f.clone(), model, t.elapsed().as_secs_f64(), r)
        })
        .collect();
    let mut failures = Vec::new();
    let mut by_model = std::collections::BTreeMap::<String, usize>::new();
    for (f, model, secs, r) in &results {
        let name = f
            .strip_prefix(seed_dir())
            .or_else(|_| f.strip_prefix(&gen))
            .unwrap_or(f)
            .display()
            .to_string();
        *by_model.entry(model.clone()).or_default() += 1;
        match r {
            Ok(note) => println!("ok   {secs:6.3} s  {name} [{model}]: {note}"),
            Err(e) => {
                println!("FAIL {secs:6.3} s  {name} [{model}]: {e}");
                failures.push(e.clone());
            }
        }
    }
    println!(
        "{} cases {:?} in {:.2} s wall",
        results.len(),
        by_model,
        clock.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} case(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
