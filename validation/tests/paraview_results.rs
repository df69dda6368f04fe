//! The result folders read by real ParaView: `paraview/check_results.py` under `pvpython`.
//!
//! Cases (through `cases::run_case`, into a temporary directory): the laden 60 km/h
//! axisymmetric strip with stress at every output time, the peak and the stop (20 steps,
//! output every 5th); the laden 60 km/h sector with stress at the peak and the stop on a
//! coarse mesh (8 mm cells, 0.8 mm on the hole walls as in the seed, one layer, `steps = 10`, `[compare] strip = false`); and the
//! conventional 191 kg motorcycle `frame2d` seed (frame series and two modes).
//!
//! Asserted: `xvfb-run -a pvpython paraview/check_results.py <dirs>` exits 0, i.e. every
//! `.pvd` has one array set, `TimeValue` = `.pvd` time in each file, the stress tensor has
//! named components, every array a unit, the probe temperatures interpolated by VTK equal
//! `history.csv` to 1e-6 K (ParaView's Probe Location / Plot Data Over Time to 2e-3 K), no
//! empty CSV cells and the mode files carry `frequency_hz`.
//!
//! Without `pvpython` the test prints a note and passes, unless `BRAKEFE_PARAVIEW_CHECK=1`,
//! when a missing ParaView is a failure (install:
//! `apt-get install -y --no-install-recommends python3-paraview paraview xvfb xauth`).

use std::path::{Path, PathBuf};
use std::process::Command;

const INSTALL: &str =
    "apt-get install -y --no-install-recommends python3-paraview paraview xvfb xauth";

fn required() -> bool {
    std::env::var("BRAKEFE_PARAVIEW_CHECK").is_ok_and(|v| v == "1")
}

fn have(program: &str) -> bool {
    Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {program} >/dev/null 2>&1"))
        .status()
        .is_ok_and(|s| s.success())
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A seed case with `edits` (from, to) applied and `append` added, run into `out`.
fn run_edited(seed: &str, edits: &[(&str, &str)], append: &str, tmp: &Path, out: &str) -> PathBuf {
    let mut text = cases::batch::seed_text(seed);
    for (from, to) in edits {
        assert!(text.contains(from), "{seed}: no {from:?} to edit");
        text = text.replace(from, to);
    }
    text.push_str(append);
    let case = tmp.join(format!("{out}.toml"));
    std::fs::write(&case, text).unwrap();
    let dir = tmp.join(out);
    cases::run_case(&case, &dir).unwrap_or_else(|e| panic!("{seed}: {e}"));
    dir
}

#[test]
fn paraview_reads_strip_sector_and_frame_results_right() {
    let (pvpython, xvfb) = (have("pvpython"), have("xvfb-run"));
    if !(pvpython && xvfb) {
        assert!(
            !required(),
            "BRAKEFE_PARAVIEW_CHECK=1 but pvpython/xvfb-run not found; install with: {INSTALL}"
        );
        println!(
            "note: ParaView check skipped (no pvpython/xvfb-run); install with `{INSTALL}` \
             and set BRAKEFE_PARAVIEW_CHECK=1 to require it"
        );
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let strip = run_edited(
        "strip2d/strip2d-ci-261kg-r84-60kmph-axi.toml",
        &[
            ("steps = 200", "steps = 20"),
            ("output_every = 10", "output_every = 5"),
        ],
        "",
        tmp.path(),
        "strip",
    );
    let sector = run_edited(
        "sector3d/sector3d-ci-261kg-r84-60kmph.toml",
        &[
            ("steps = 200", "steps = 10"),
            ("output_every = 20", "output_every = 5"),
            ("size = 0.004", "size = 0.008"),
            // the hole walls keep the seed's 0.8 mm cells (clearance to the band edge)
            ("hole_size_ratio = 0.2", "hole_size_ratio = 0.1"),
            ("layers = 2", "layers = 1"),
        ],
        "\n[compare]\nstrip = false\n",
        tmp.path(),
        "sector",
    );
    let frame = run_edited(
        "dynamics/motorcycle_conventional_191kg.toml",
        &[],
        "",
        tmp.path(),
        "frame",
    );
    for (dir, files) in [
        (
            &strip,
            &[
                "result.pvd",
                "stress.pvd",
                "history.csv",
                "stress_history.csv",
            ][..],
        ),
        (
            &sector,
            &[
                "result.pvd",
                "stress.pvd",
                "history.csv",
                "stress_history.csv",
            ][..],
        ),
        (&frame, &["frame.pvd", "modes.pvd", "history.csv"][..]),
    ] {
        for f in files {
            assert!(dir.join(f).is_file(), "{}: no {f}", dir.display());
        }
    }
    let script = repo().join("paraview/check_results.py");
    let run = Command::new("xvfb-run")
        .args(["-a", "pvpython"])
        .arg(&script)
        .args([&strip, &sector, &frame])
        .output()
        .expect("run xvfb-run -a pvpython");
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}");
    assert!(
        run.status.success(),
        "check_results.py failed ({:?}):\n{stdout}\n{}",
        run.status.code(),
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("OK: 0 failing checks"), "{stdout}");
}
