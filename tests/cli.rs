//! The command line as a user (or a script) meets it: `batch` with stderr not a terminal,
//! inputs that do not exist, bad and duplicate names, stale staging directories of killed
//! runs, and an output directory that cannot be written.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "cli/report.rs"]
mod report;

/// The seed case strip2d-ci-191kg-r55-60kmph-planar (a case of the strip seed study),
/// written once as a case file.
fn strip() -> &'static str {
    static FILE: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    FILE.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-seed");
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("strip2d-ci-191kg-r55-60kmph-planar.toml");
        let text = cases::batch::seed_text("strip2d-ci-191kg-r55-60kmph-planar");
        output::atomic_write(&path, text.as_bytes()).unwrap();
        path.display().to_string()
    })
}

/// A fresh scratch directory under the target directory's tmp.
fn scratch(tag: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{tag}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn brakefe(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_brakefe"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A seed case copied with another `name`.
fn renamed(dir: &Path, file: &str, name: &str) -> PathBuf {
    let src = fs::read_to_string(strip()).unwrap();
    let mut lines: Vec<String> = src.lines().map(str::to_string).collect();
    let at = lines.iter().position(|l| l.starts_with("name =")).unwrap();
    lines[at] = format!("name = \"{name}\"");
    let path = dir.join(file);
    fs::write(&path, lines.join("\n")).unwrap();
    path
}

/// Piped stderr: one line per finished case, failures with their message; a missing
/// input, a bad name and a duplicate name are failed rows of summary.csv and the rest
/// runs; stale staging directories of dead processes are removed first.
#[test]
fn batch_reports_every_case_and_keeps_going() {
    let dir = scratch("batch");
    let cases = dir.join("cases");
    fs::create_dir_all(&cases).unwrap();
    let a = renamed(&cases, "a.toml", "one");
    let b = renamed(&cases, "b.toml", "one");
    let c = renamed(&cases, "c.toml", "summary.csv");
    let d = renamed(&cases, "d.toml", "../escape");
    let out = dir.join("out");
    fs::create_dir_all(out.join(".one.staging-4999999-0/sub")).unwrap();
    fs::create_dir_all(out.join(".keep.staging-x")).unwrap();
    let missing = dir.join("missing.toml");
    let o = brakefe(&[
        "batch",
        cases.to_str().unwrap(),
        missing.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 5, "{err}");
    assert_eq!(
        lines.iter().filter(|l| l.contains("] ok one")).count(),
        1,
        "{err}"
    );
    for (what, needle) in [
        ("duplicate", "already the name of"),
        ("reserved", "summary.csv"),
        ("slash", "contains '/'"),
        ("missing", "missing.toml: no such file"),
    ] {
        assert!(
            lines
                .iter()
                .any(|l| l.contains("FAILED") && l.contains(needle)),
            "{what}: {err}"
        );
    }
    let summary = fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 6, "{summary}");
    for f in [&a, &b, &c, &d, &missing] {
        assert!(summary.contains(&f.display().to_string()), "{summary}");
    }
    assert!(out.join("one/summary.json").exists());
    assert!(!out.join(".one.staging-4999999-0").exists());
    assert!(out.join(".keep.staging-x").exists());
}

/// An output directory that cannot be written is refused before any case runs, naming
/// the directory.
#[test]
fn batch_into_unwritable_output_fails_first() {
    let dir = scratch("unwritable");
    let file = dir.join("plain-file");
    fs::write(&file, b"x").unwrap();
    let out = file.join("out");
    let o = brakefe(&["batch", strip(), "--out", out.to_str().unwrap()]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&out.display().to_string()), "{err}");
    assert!(!err.contains("] ok") && !err.contains("FAILED"), "{err}");
    let o = brakefe(&["run", strip(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains(&out.display().to_string()));
}

/// `run` refuses an invalid name before computing, naming the key and the rule.
#[test]
fn run_refuses_a_bad_name() {
    let dir = scratch("name");
    let f = renamed(&dir, "dot.toml", "..");
    let out = dir.join("out");
    let o = brakefe(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("`name`") && err.contains("1-100"), "{err}");
}

/// `export --format calculix` writes one deck for the seed strip (re-export replaces it);
/// a dynamics case, a missing format and an unknown format are refused with exit 2.
#[test]
fn export_writes_a_calculix_deck_and_refuses_bad_input() {
    let dir = scratch("export");
    let out = dir.join("out");
    let args = |f: &str| {
        [
            "export",
            f,
            "--format",
            "calculix",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from)
    };
    for _ in 0..2 {
        let a = args(strip());
        let o = brakefe(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{}", text(&o.stderr));
        assert!(
            text(&o.stdout).contains("CPS8 elements"),
            "{}",
            text(&o.stdout)
        );
    }
    let deck = out
        .join("strip2d-ci-191kg-r55-60kmph-planar-calculix/strip2d-ci-191kg-r55-60kmph-planar.inp");
    let d = fs::read_to_string(&deck).unwrap();
    for k in [
        "*ELEMENT, TYPE=CPS8",
        "*HEAT TRANSFER, DIRECT",
        "*DFLUX, AMPLITUDE=BRAKING",
        "*FILM",
        "*NODE FILE",
    ] {
        assert!(d.contains(k), "no {k} in {}", deck.display());
    }
    let dynamics = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/seeds/dynamics/torsion_single_rotor.toml");
    let a = args(dynamics.to_str().unwrap());
    let o = brakefe(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("`model`"), "{}", text(&o.stderr));
    for (bad, says) in [
        (&["export", strip()][..], "--format"),
        (&["export", strip(), "--format", "abaqus"][..], "calculix"),
    ] {
        let o = brakefe(bad);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
        assert!(text(&o.stderr).contains(says), "{}", text(&o.stderr));
    }
}

/// Two processes publishing the same result name over and over both always succeed
/// (commits into one directory take turns) and leave one complete result.
#[test]
fn racing_runs_of_one_case_all_succeed() {
    let dir = scratch("race");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                for _ in 0..8 {
                    let o = brakefe(&["run", strip(), "--out", out]);
                    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
                }
            });
        }
    });
    let names: Vec<String> = fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, vec!["strip2d-ci-191kg-r55-60kmph-planar"]);
}

/// A doubtful run says so: a 500 km/h stop warns on `brakefe run` (after the metrics),
/// in the batch line and in `summary.csv` `warnings`; a negative temperature (a disc
/// 1e-9 m thin) fails the case and commits nothing.
#[test]
fn doubtful_runs_warn_or_fail() {
    let dir = scratch("doubtful");
    let cases = dir.join("cases");
    fs::create_dir_all(&cases).unwrap();
    let with = |file: &str, name: &str, prefix: &str, line: &str| {
        let p = renamed(&cases, file, name);
        let src = fs::read_to_string(&p).unwrap();
        let out: Vec<String> = src
            .lines()
            .map(|l| match l.starts_with(prefix) {
                true => line.to_string(),
                false => l.to_string(),
            })
            .collect();
        fs::write(&p, out.join("\n")).unwrap();
        p
    };
    let fast = with("fast.toml", "fast", "speed_kmph =", "speed_kmph = 500.0");
    let thin = with(
        "thin.toml",
        "thin",
        "half_thickness =",
        "half_thickness = 1e-9",
    );
    let out = dir.join("out");
    let o = brakefe(&[
        "run",
        fast.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let said = text(&o.stdout);
    assert!(said.contains("warning: max_service_temperature"), "{said}");
    let o = brakefe(&[
        "run",
        thin.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert_ne!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("below 0 K"), "{err}");
    assert!(!out.join("thin").exists());
    let bout = dir.join("batch");
    let o = brakefe(&[
        "batch",
        cases.to_str().unwrap(),
        "--out",
        bout.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert!(
        err.contains("ok fast") && err.contains("[1 warning: max_service_temperature"),
        "{err}"
    );
    assert!(err.contains("FAILED thin"), "{err}");
    let summary = fs::read_to_string(bout.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "warnings").unwrap();
    let fast_row = summary.lines().find(|l| l.starts_with("fast,")).unwrap();
    assert_eq!(fast_row.split(',').nth(col), Some("1"), "{summary}");
}

/// A small study in `dir`: the seed strip case as an inline base, 2 masses (zipped with
/// their rear load fraction) × 2 materials.
fn small_study(dir: &Path, extra_axis: &str) -> PathBuf {
    let base: toml::Table = fs::read_to_string(strip()).unwrap().parse().unwrap();
    let mut doc = toml::Table::new();
    doc.insert("study".into(), "small".into());
    doc.insert("name".into(), "small-{material}-{mass}kg".into());
    doc.insert("base".into(), toml::Value::Table(base));
    let text = format!(
        "{}\n[axes]\n\"disc.material\" = [\"cast_iron\", \"stainless_steel\"]\n{extra_axis}\n\
         [[zip]]\n\"load.mass\" = [191.0, 261.0]\n\"load.rear_load_fraction\" = [0.6283, 0.7145]\n",
        toml::to_string(&doc).unwrap()
    );
    // `[axes]` after the base's tables starts a new top-level table
    let path = dir.join("small.study.toml");
    fs::write(&path, text).unwrap();
    path
}

/// `study --list` prints the generated cases with their values; `check` validates a
/// study and a case file (exit 0), and names the study file and the axis of an unknown
/// key (exit 1); `batch STUDY` runs every case, records `case.toml` and the `study` and
/// `brakefe` blocks, and writes the study column of summary.csv.
#[test]
fn study_list_check_and_batch() {
    let dir = scratch("study");
    let study = small_study(&dir, "");
    let o = brakefe(&["study", study.to_str().unwrap(), "--list"]);
    let said = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(said.contains("4 cases"), "{said}");
    assert!(
        said.contains("small-stainless_steel-261kg  disc.material = \"stainless_steel\", load.mass = 261.0, load.rear_load_fraction = 0.7145"),
        "{said}"
    );
    let o = brakefe(&["check", study.to_str().unwrap(), strip()]);
    let said = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{said}");
    assert_eq!(
        said.lines().filter(|l| l.starts_with("ok ")).count(),
        5,
        "{said}"
    );
    let bad = small_study(&dir, "\"disc.colour\" = [\"red\"]\n");
    let o = brakefe(&["check", bad.to_str().unwrap()]);
    let said = text(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{said}");
    assert!(
        said.contains("FAILED")
            && said.contains("small.study.toml")
            && said.contains("axis `disc.colour`"),
        "{said}"
    );
    let study = small_study(&dir, "");
    let out = dir.join("out");
    let o = brakefe(&[
        "batch",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let case: toml::Table = fs::read_to_string(out.join("small-cast_iron-261kg/case.toml"))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(case["load"]["mass"].as_float(), Some(261.0));
    assert_eq!(case["name"].as_str(), Some("small-cast_iron-261kg"));
    let s: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(out.join("small-cast_iron-261kg/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["study"]["name"], "small");
    assert_eq!(s["study"]["values"]["load.rear_load_fraction"], 0.7145);
    assert_eq!(s["brakefe"]["version"], env!("CARGO_PKG_VERSION"));
    assert!(s["brakefe"]["git_revision"].is_string());
    let csv = fs::read_to_string(out.join("summary.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for col in ["study", "disc_material", "mass [kg]", "max_temperature [K]"] {
        assert!(header.contains(&col), "{col}: {header:?}");
    }
    assert_eq!(
        csv.lines()
            .filter(|l| l.contains(",small,strip2d,ok,"))
            .count(),
        4,
        "{csv}"
    );
}

/// `run --set` overrides a value (recorded in case.toml) and prints the rounded summary
/// with units; a refused override names the `--set` argument; `run STUDY --case NAME`
/// runs one case of a study.
#[test]
fn run_with_set_and_study_case() {
    let dir = scratch("set");
    let out = dir.join("out");
    let o = brakefe(&[
        "run",
        strip(),
        "--set",
        "load.mass=261",
        "--set",
        "disc.material=stainless_steel",
        "--out",
        out.to_str().unwrap(),
    ]);
    let said = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        said.contains("peak temperature") && said.contains(" K (") && said.contains("°C) at "),
        "{said}"
    );
    let case: toml::Table =
        fs::read_to_string(out.join("strip2d-ci-191kg-r55-60kmph-planar/case.toml"))
            .unwrap()
            .parse()
            .unwrap();
    assert_eq!(case["load"]["mass"].as_integer(), Some(261));
    assert_eq!(case["disc"]["material"].as_str(), Some("stainless_steel"));
    for (arg, needle) in [
        ("load.mass=-3", "`--set load.mass=-3`"),
        ("disc.colour=red", "`--set disc.colour=red`"),
        ("load.mass", "`--set load.mass`: expected KEY=VALUE"),
    ] {
        let o = brakefe(&["run", strip(), "--set", arg, "--out", out.to_str().unwrap()]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{arg}: {err}");
    }
    let study = small_study(&dir, "");
    let o = brakefe(&[
        "run",
        study.to_str().unwrap(),
        "--case",
        "small-stainless_steel-191kg",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(out
        .join("small-stainless_steel-191kg/summary.json")
        .exists());
    let o = brakefe(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        text(&o.stderr).contains("--case NAME"),
        "{}",
        text(&o.stderr)
    );
}

/// A cheap batch of 11 cases (a prime count: no shard count divides it): a study of the
/// seed strip case on a coarse mesh, 2 materials × 5 step counts (10–50 steps, so the
/// costs differ), and the dynamics seed `torsion_single_rotor`. Returns the inputs.
fn cheap_batch(dir: &Path) -> Vec<String> {
    let mut base: toml::Table = fs::read_to_string(strip()).unwrap().parse().unwrap();
    base.remove("stress");
    base["mesh"]["radial_elements"] = toml::Value::Integer(12);
    let mut doc = toml::Table::new();
    doc.insert("study".into(), "cheap".into());
    doc.insert("name".into(), "cheap-{material}-{steps}".into());
    doc.insert("base".into(), toml::Value::Table(base));
    let text = format!(
        "{}\n[axes]\n\"disc.material\" = [\"cast_iron\", \"stainless_steel\"]\n\
         \"time.steps\" = [10, 20, 30, 40, 50]\n",
        toml::to_string(&doc).unwrap()
    );
    let study = dir.join("cheap.study.toml");
    fs::write(&study, text).unwrap();
    let dynamics = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/seeds/dynamics/torsion_single_rotor.toml");
    vec![study.display().to_string(), dynamics.display().to_string()]
}

/// A summary table with the timing column (`seconds`) blanked.
fn without_timing(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let (header, mut rows) = output::read_csv_table(path).unwrap();
    let k = header.iter().position(|h| h == "seconds").unwrap();
    for r in &mut rows {
        r[k].clear();
    }
    (header, rows)
}

/// `batch --out DIR INPUTS… EXTRA…`; returns the case names of the `[n] <status> NAME`
/// lines per status word (`ok`, `skipped`, `FAILED`).
fn batch_lines(out: &Path, inputs: &[String], extra: &[&str]) -> Vec<(String, String)> {
    let mut args = vec!["batch", "--out", out.to_str().unwrap()];
    args.extend(inputs.iter().map(String::as_str));
    args.extend(extra);
    let o = brakefe(&args);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
    err.lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace().skip(1);
            Some((w.next()?.to_string(), w.next()?.to_string()))
        })
        .collect()
}

/// `--shard i/N` for N = 1, 2, 3, 7 runs every case of the batch exactly once over the
/// shards, whatever the order of the inputs, and `merge` joins the shard tables into
/// the unsharded batch's `summary.csv` (equal apart from `seconds`), from one shared
/// output directory or from one directory per shard; bad `--shard` values and a missing
/// shard are refused by name.
#[test]
fn shards_run_each_case_once_and_merge_to_the_unsharded_summary() {
    let dir = scratch("shard");
    let inputs = cheap_batch(&dir);
    let full = dir.join("full");
    let all = batch_lines(&full, &inputs, &[]);
    assert_eq!(all.len(), 11, "{all:?}");
    assert!(all.iter().all(|(s, _)| s == "ok"), "{all:?}");
    let mut names: Vec<String> = all.into_iter().map(|(_, n)| n).collect();
    names.sort();
    let expected = without_timing(&full.join("summary.csv"));
    for n in [1usize, 2, 3, 7] {
        let shared = dir.join(format!("shared-{n}"));
        let mut ran = Vec::new();
        let mut own_dirs = Vec::new();
        for i in 0..n {
            let shard = format!("{i}/{n}");
            let mut lines = batch_lines(&shared, &inputs, &["--shard", &shard]);
            lines.sort();
            // the same shard of the inputs in the other order: the same cases
            let mut reversed = inputs.clone();
            reversed.reverse();
            let own = dir.join(format!("own-{n}-{i}"));
            let mut again = batch_lines(&own, &reversed, &["--shard", &shard]);
            again.sort();
            assert_eq!(lines, again, "shard {shard}");
            own_dirs.push(own.display().to_string());
            ran.extend(lines.into_iter().map(|(s, name)| {
                assert_eq!(s, "ok", "{name}");
                name
            }));
        }
        ran.sort();
        assert_eq!(ran, names, "N = {n}: every case exactly once");
        let o = brakefe(&["merge", shared.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        assert_eq!(
            without_timing(&shared.join("summary.csv")),
            expected,
            "N = {n}"
        );
        let merged = dir.join(format!("merged-{n}"));
        let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
        args.extend(own_dirs.iter().map(String::as_str));
        fs::create_dir_all(&merged).unwrap();
        let o = brakefe(&args);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        assert_eq!(without_timing(&merged.join("summary.csv")), expected);
    }
    for bad in ["3/3", "0/0", "1", "0/10001", "x/2"] {
        let o = brakefe(&["batch", &inputs[1], "--shard", bad]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {err}");
        assert!(
            err.contains("--shard") && err.contains("1 <= N <= 10000"),
            "{bad}: {err}"
        );
    }
    fs::remove_file(dir.join("shared-7/summary.shard-4-of-7.csv")).unwrap();
    let o = brakefe(&["merge", dir.join("shared-7").to_str().unwrap()]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("shards 4 of 7 are missing"), "{err}");
}

/// A batch run again skips the cases whose complete result from the same case text is
/// there (listed as `skipped`, their rows read back), runs the one whose result
/// directory is gone (a killed shard) and the ones whose case text changed; `--force`
/// runs every case. The resumed summary equals the full one apart from `seconds`.
#[test]
fn resume_runs_only_missing_or_changed_cases() {
    let dir = scratch("resume");
    let inputs = cheap_batch(&dir);
    let out = dir.join("out");
    let shard = ["--shard", "1/2"];
    let first = batch_lines(&out, &inputs, &shard);
    let table = out.join("summary.shard-1-of-2.csv");
    let expected = without_timing(&table);
    let s: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(out.join(format!("{}/summary.json", first[0].1))).unwrap(),
    )
    .unwrap();
    assert_eq!(s["case_sha256"].as_str().map(str::len), Some(64), "{s}");
    let lost = &first[1].1;
    fs::remove_dir_all(out.join(lost)).unwrap();
    let again = batch_lines(&out, &inputs, &shard);
    let ran: Vec<&String> = again.iter().filter(|l| l.0 == "ok").map(|l| &l.1).collect();
    assert_eq!(ran, vec![lost], "{again:?}");
    assert_eq!(
        again.iter().filter(|l| l.0 == "skipped").count(),
        first.len() - 1,
        "{again:?}"
    );
    assert_eq!(without_timing(&table), expected);
    // a changed case text (film coefficient of every study case) runs again
    let study = fs::read_to_string(&inputs[0]).unwrap();
    let changed = study.replace("film_coefficient = 12.0", "film_coefficient = 13.0");
    assert_ne!(changed, study);
    fs::write(&inputs[0], changed).unwrap();
    let edited = batch_lines(&out, &inputs, &shard);
    for (status, name) in &edited {
        let expect = if name.starts_with("cheap-") {
            "ok"
        } else {
            "skipped"
        };
        assert_eq!(status, expect, "{name}: {edited:?}");
    }
    let forced = batch_lines(&out, &inputs, &["--shard", "1/2", "--force"]);
    assert!(forced.iter().all(|l| l.0 == "ok"), "{forced:?}");
    assert_eq!(forced.len(), first.len());
}

/// With `BRAKEFE_SLURM_CHECK=1` (set by `.ci/run` after `tools/slurm/single-node.sh`):
/// `tools/slurm/submit.sh` runs the cheap batch as a SLURM job array of 3 shards and a
/// dependent merge job (`sbatch --wait`); the merged summary equals the unsharded
/// batch's apart from `seconds`. Skipped (passing) without the variable.
#[test]
fn slurm_array_and_merge_equal_the_unsharded_batch() {
    if std::env::var("BRAKEFE_SLURM_CHECK").as_deref() != Ok("1") {
        eprintln!(
            "skipped: set BRAKEFE_SLURM_CHECK=1 with a running SLURM (tools/slurm/single-node.sh)"
        );
        return;
    }
    let dir = scratch("slurm");
    let inputs = cheap_batch(&dir);
    let full = dir.join("full");
    batch_lines(&full, &inputs, &[]);
    let out = dir.join("array");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/slurm/submit.sh");
    // a broken cluster must fail the test, not hang it
    let o = Command::new("timeout")
        .arg("120")
        .arg("bash")
        .arg(&script)
        .arg("3")
        .arg(&out)
        .args(&inputs)
        .env("BRAKEFE", env!("CARGO_BIN_EXE_brakefe"))
        .env("BRAKEFE_SLURM_WAIT", "1")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    for i in 0..3 {
        assert!(out.join(format!("summary.shard-{i}-of-3.csv")).is_file());
    }
    assert_eq!(
        without_timing(&out.join("summary.csv")),
        without_timing(&full.join("summary.csv"))
    );
}

/// A batch killed in the middle (SIGKILL after its first finished case) resumes: the run
/// again skips every case that had committed its result, runs the rest (each case runs
/// once over the two runs), removes the killed case's staging directory, and its summary
/// equals an uninterrupted batch's apart from `seconds`.
#[test]
fn killed_batch_resumes_with_the_missing_cases() {
    use std::io::{BufRead, BufReader};
    let dir = scratch("kill");
    // 6 strip cases of ~0.5 s each, run one at a time
    let mut base: toml::Table = fs::read_to_string(strip()).unwrap().parse().unwrap();
    base.remove("stress");
    base["time"]["output_every"] = toml::Value::Integer(20_000);
    let mut doc = toml::Table::new();
    doc.insert("study".into(), "slow".into());
    doc.insert("name".into(), "slow-{material}-{steps}".into());
    doc.insert("base".into(), toml::Value::Table(base));
    let text = format!(
        "{}\n[axes]\n\"disc.material\" = [\"cast_iron\", \"stainless_steel\"]\n\
         \"time.steps\" = [20000, 20001, 20002]\n",
        toml::to_string(&doc).unwrap()
    );
    let study = dir.join("slow.study.toml");
    fs::write(&study, text).unwrap();
    let inputs = vec![study.display().to_string()];
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_brakefe"))
        .args(["batch", "--jobs", "1", "--out", out.to_str().unwrap()])
        .arg(&study)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first_done = Vec::new();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    if let Some(Ok(l)) = lines.next() {
        first_done.push(l.split_whitespace().nth(2).unwrap().to_string());
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(first_done.len(), 1, "the first case did not finish");
    let resumed = batch_lines(&out, &inputs, &["--jobs", "1"]);
    let skipped: Vec<&String> = resumed
        .iter()
        .filter(|l| l.0 == "skipped")
        .map(|l| &l.1)
        .collect();
    let ran: Vec<&String> = resumed
        .iter()
        .filter(|l| l.0 == "ok")
        .map(|l| &l.1)
        .collect();
    assert_eq!(skipped.len() + ran.len(), 6, "{resumed:?}");
    assert!(skipped.contains(&&first_done[0]), "{resumed:?}");
    assert!(
        !ran.is_empty(),
        "the kill came after the whole batch: {resumed:?}"
    );
    let hidden: Vec<_> = fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    let full = dir.join("full");
    batch_lines(&full, &inputs, &[]);
    assert_eq!(
        without_timing(&out.join("summary.csv")),
        without_timing(&full.join("summary.csv"))
    );
}

/// `mesh STUDY --case NAME` meshes one case of a study (with `--set` overrides as for
/// `run`): twice the radial elements give twice the cells; a study without `--case`
/// and an unknown case name are errors listing the study's cases.
#[test]
fn mesh_a_study_case() {
    let dir = scratch("mesh-study");
    let study = small_study(&dir, "");
    let out = dir.join("out");
    let cells = |radial: &str| {
        let o = brakefe(&[
            "mesh",
            study.to_str().unwrap(),
            "--case",
            "small-stainless_steel-261kg",
            "--set",
            &format!("mesh.radial_elements={radial}"),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        let bytes = fs::read(
            out.join("small-stainless_steel-261kg-mesh/small-stainless_steel-261kg_mesh.vtu"),
        )
        .unwrap();
        let vtu = String::from_utf8_lossy(&bytes);
        let at = vtu.find("NumberOfCells=\"").expect("a VTU piece") + "NumberOfCells=\"".len();
        vtu[at..at + vtu[at..].find('"').unwrap()]
            .parse::<usize>()
            .unwrap()
    };
    assert_eq!(cells("8"), 2 * cells("4"));
    let o = brakefe(&[
        "mesh",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        text(&o.stderr).contains("--case NAME"),
        "{}",
        text(&o.stderr)
    );
    let o = brakefe(&[
        "mesh",
        study.to_str().unwrap(),
        "--case",
        "nope",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert!(
        err.contains("no case `nope`") && err.contains("small-cast_iron-191kg"),
        "{err}"
    );
}

/// summary.csv's dynamics input columns: the mass and rotary inertia of the body (the
/// bounce_pitch `[body]`, the frame2d lumped mass), the braking system, and the pitch
/// moment M_z ≈ 774 N m the seed files state for the 191 kg conventional brake.
#[test]
fn summary_dynamics_input_columns() {
    let dir = scratch("dyn-inputs");
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/seeds/dynamics");
    let out = dir.join("out");
    let o = brakefe(&[
        "batch",
        seeds
            .join("motorcycle_conventional_191kg.toml")
            .to_str()
            .unwrap(),
        seeds
            .join("motorcycle_conventional_191kg_ode.toml")
            .to_str()
            .unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r.len(), header.len());
        assert_eq!(r[col("mass [kg]")], "191");
        assert_eq!(r[col("rotary_inertia [kg m^2]")], "335");
        assert_eq!(r[col("braking_system")], "conventional", "{r:?}");
        let mz: f64 = r[col("pitch_moment [N m]")].parse().unwrap();
        assert!((mz - 774.0).abs() < 0.5, "{mz}");
        assert!(r[col("brake_force [N]")].parse::<f64>().unwrap() > 0.0);
    }
}

/// A point that is not a probe, on a real run: 2 nm off each probe (beyond the 1 nm at
/// which a point is taken for the probe), at a stored field time, the FE field read from
/// the files equals the probe the solver interpolated at that step to 1e-8 relative (the
/// 2 nm move itself changes T by ~1e-7 K). It checks the coordinates, the depth axis and
/// the cells read back end to end; off-node accuracy is checked in the results crate.
#[test]
fn compare_point_matches_the_probe_at_a_stored_time() {
    let dir = scratch("point-vs-probe");
    let out = dir.join("out");
    let o = brakefe(&["run", strip(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let case = "strip2d-ci-191kg-r55-60kmph-planar";
    let pvd = fs::read_to_string(out.join(case).join("result.pvd")).unwrap();
    let t: Vec<&str> = pvd
        .split("timestep=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect();
    let t = t[t.len() / 2];
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join(case).join("summary.json")).unwrap())
            .unwrap();
    let mut rows = String::from("case,quantity,value,unit,time,location,tolerance,source\n");
    for p in s["probes"].as_array().unwrap() {
        let (r, x) = (
            p["location"]["r"].as_f64().unwrap(),
            p["location"]["x"].as_f64().unwrap(),
        );
        let name = p["name"].as_str().unwrap();
        rows.push_str(&format!("{case},temperature,300,K,{t},{name},,\n"));
        rows.push_str(&format!(
            "{case},temperature,300,K,{t},r={} x={x},,\n",
            r + 2e-9
        ));
    }
    let table = dir.join("rep.csv");
    fs::write(&table, rows).unwrap();
    let cmp = dir.join("cmp.csv");
    let o = brakefe(&[
        "compare",
        out.to_str().unwrap(),
        "--reported",
        table.to_str().unwrap(),
        "--out",
        cmp.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = fs::read_to_string(&cmp).unwrap();
    let values: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap().parse().unwrap())
        .collect();
    assert!(values.len() >= 4, "{csv}");
    for pair in values.chunks(2) {
        assert!((pair[0] - pair[1]).abs() <= 1e-8 * pair[0], "{csv}");
    }
    // the probes differ from each other: the check is not trivially equal values
    assert!((values[0] - values[2]).abs() > 0.1, "{csv}");
}
