//! The written `.pvd`/`.vtu` of a strip run read back by an independent reader.
//!
//! Reader: meshio (Python) through `validation/py/read_vtk.py`, which prints a JSON summary.
//! Always runs: a missing python3 or meshio fails the test with the install command
//! (`python3 -m pip install meshio numpy`), as in `output/tests/python_check.rs`.
//!
//! Case: the shipped cast-iron 191 kg r_e 55 mm 60 km/h planar strip with 20 steps and
//! output at every step (so the fields hold every temperature the summary saw).
//! Asserted, for every collection entry: time steps equal the history times of the
//! output steps and the `TimeValue` field data of each file; one cell block, meshio `quad8` = VTK 23, `elements` cells; `nodes`
//! points; point arrays `temperature` and `temperature_rise` (1 component);
//! min temperature ≥ initial − 1e-9; first entry uniform at the initial temperature;
//! max over entries equal to summary `max_temperature.value` to 1e-9 K; temperature_rise
//! = temperature − initial (min and max to 1e-9). The bounds are the strip's
//! [r_i, r_o] × [0, h].

use std::path::Path;
use std::process::Command;

const INSTALL: &str = "python3 -m pip install meshio numpy";

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("expected a number, got {v}"))
}

#[test]
fn meshio_reads_the_strip_result_collection() {
    let text = cases::batch::seed_text("strip2d-ci-191kg-r55-60kmph-planar")
        .replace("steps = 200", "steps = 20")
        .replace("output_every = 10", "output_every = 1");
    assert!(text.contains("steps = 20\n") && text.contains("output_every = 1\n"));
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = tmp.path().join("out");
    cases::run_case(&case, &out).unwrap();

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let (header, history) = output::read_csv(&out.join("history.csv")).unwrap();
    assert_eq!(header[0], "time");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("py/read_vtk.py");
    let run = Command::new("python3")
        .arg(&script)
        .arg(out.join("result.pvd"))
        .output()
        .unwrap_or_else(|e| panic!("cannot run python3 ({e}); install python3, then: {INSTALL}"));
    assert_ne!(
        run.status.code(),
        Some(3),
        "meshio/numpy missing: run `{INSTALL}`\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        run.status.success(),
        "read_vtk.py failed ({:?}): {}",
        run.status.code(),
        String::from_utf8_lossy(&run.stderr)
    );
    let info: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let entries = info["entries"].as_array().unwrap();
    let nodes = summary["nodes"].as_u64().unwrap();
    let elements = summary["elements"].as_u64().unwrap();
    let t0 = f(&summary["initial_temperature"]);
    let tmax = f(&summary["max_temperature"]["value"]);
    assert_eq!(
        entries.len(),
        history.len(),
        "one entry per step (output_every = 1)"
    );
    let mut seen_max = f64::NEG_INFINITY;
    for (k, e) in entries.iter().enumerate() {
        assert!((f(&e["timestep"]) - history[k][0]).abs() < 1e-12 * (1.0 + history[k][0]));
        let v = &e["vtu"];
        assert_eq!(
            f(&v["field_data"]["TimeValue"][0]),
            f(&e["timestep"]),
            "entry {k}: TimeValue field data is the .pvd time"
        );
        assert_eq!(v["points"].as_u64(), Some(nodes));
        assert_eq!(v["cells"].as_object().unwrap().len(), 1, "{}", v["cells"]);
        assert_eq!(v["cells"]["quad8"].as_u64(), Some(elements));
        assert_eq!(v["cell_vtk_ids"]["quad8"].as_u64(), Some(23));
        let t = &v["point_data"]["temperature"];
        let rise = &v["point_data"]["temperature_rise"];
        assert_eq!(t["components"].as_u64(), Some(1));
        assert_eq!(rise["components"].as_u64(), Some(1));
        let (lo, hi) = (f(&t["min"]), f(&t["max"]));
        assert!(
            lo >= t0 - 1e-9,
            "entry {k}: min temperature {lo} below {t0}"
        );
        assert!((f(&rise["min"]) - (lo - t0)).abs() < 1e-9);
        assert!((f(&rise["max"]) - (hi - t0)).abs() < 1e-9);
        if k == 0 {
            assert_eq!((lo, hi), (t0, t0), "initial field uniform");
        }
        seen_max = seen_max.max(hi);
        let (bmin, bmax) = (&v["bounds"]["min"], &v["bounds"]["max"]);
        assert!((f(&bmin[0]) - 0.040).abs() < 1e-15 && (f(&bmax[0]) - 0.125).abs() < 1e-15);
        assert!(f(&bmin[1]).abs() < 1e-15 && (f(&bmax[1]) - 0.003).abs() < 1e-15);
    }
    println!(
        "meshio: {} entries, {nodes} points, {elements} quad8 (VTK 23) cells; max temperature {seen_max:.9} K vs summary {tmax:.9} K",
        entries.len()
    );
    assert!((seen_max - tmax).abs() < 1e-9);
}
