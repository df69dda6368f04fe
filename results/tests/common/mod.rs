//! Hand-made result directories: a strip case, a sector case with the 2D-vs-3D block and
//! a bounce_pitch case, with round numbers so that every expected value is worked out by
//! hand in the tests.

use std::fs;
use std::path::{Path, PathBuf};

/// Surface probe history of the strip fixture: (t s, T K).
pub const SURFACE: [(f64, f64); 5] = [
    (0.0, 300.0),
    (1.0, 320.0),
    (2.0, 350.0),
    (3.0, 345.0),
    (4.0, 340.0),
];

/// A results directory with the three fixture cases.
pub fn fixture_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let strip = serde_json::json!({
        "case": "fix-strip", "model": "strip2d", "geometry": "planar",
        "initial_temperature": 300.0, "end_time": 4.0,
        "materials": {"disc": {"name": "cast_iron"}},
        "pad_band": {"inner_radius": 0.0375, "outer_radius": 0.0625, "effective_radius": 0.05, "width": 0.025},
        "load": {"model": "vehicle", "mass": 100.0, "speed": 10.0, "stop_time": 4.0, "q0": 1e5},
        "max_temperature": {"value": 350.0, "time": 2.0, "location": {"r": 0.05, "x": 0.0}},
        "seed_check": {"delta_t_avg_seed": 20.0, "fe_surface_avg_rise": 22.0, "k1": 1.1, "thickness": 0.006},
        "probes": [{"name": "surface", "location": {"r": 0.05, "x": 0.0}, "final": 340.0, "max": 350.0}],
        "stress": {"max_von_mises": {"value": 1.5e8, "time": 2.0}},
        "warnings": []
    });
    let mut hist = String::from("time,surface\n");
    for (t, v) in SURFACE {
        hist.push_str(&format!("{t},{v}\n"));
    }
    write_case(dir.path(), "fix-strip", &strip, &hist);

    let sector = serde_json::json!({
        "case": "fix-sector", "model": "sector3d", "geometry": "solid",
        "initial_temperature": 300.0,
        "materials": {"disc": {"name": "cast_iron"}},
        "pad_band": {"effective_radius": 0.05},
        "load": {"mass": 100.0, "speed": 10.0, "stop_time": 4.0},
        "max_temperature": {"value": 351.0, "time": 2.0},
        "seed_check": {"delta_t_avg_seed": 20.0, "fe_surface_avg_rise": 22.5},
        "probes": [],
        "comparison_2d_3d": {
            "sector3d": {"peak_temperature": 351.0},
            "strip2d_planar": {"sector_minus_strip": {"peak_temperature_pct": 0.25, "surface_temperature_at_stop_pct": 0.1, "avg_surface_rise_pct": 0.2}},
            "strip2d_axisymmetric": {"sector_minus_strip": {"peak_temperature_pct": 0.5, "surface_temperature_at_stop_pct": 0.1, "avg_surface_rise_pct": 0.2}}
        }
    });
    write_case(
        dir.path(),
        "fix-sector",
        &sector,
        "time,surface\n0,300\n4,340\n",
    );

    let dynamics = serde_json::json!({
        "case": "fix-dyn", "model": "bounce_pitch",
        "modal": {"frequencies_hz": [1.5, 4.0]},
        "warnings": [{"kind": "tyre_lift_off", "message": "`front_force` is negative from 1.500 s (lowest -5.0 N)", "time": 1.5}]
    });
    write_case(
        dir.path(),
        "fix-dyn",
        &dynamics,
        "time,y,theta,front_force,front_force_rigid\n0,-0.1,0,700,700\n1,-0.12,0.02,900,800\n2,-0.11,0.01,850,800\n",
    );
    dir
}

fn write_case(root: &Path, name: &str, summary: &serde_json::Value, history: &str) {
    let d = root.join(name);
    fs::create_dir_all(&d).unwrap();
    fs::write(
        d.join("summary.json"),
        serde_json::to_string_pretty(summary).unwrap(),
    )
    .unwrap();
    fs::write(d.join("history.csv"), history).unwrap();
}

/// Write a reported table (header + `rows`) into `dir` and return its path.
pub fn reported(dir: &Path, file: &str, rows: &[&str]) -> PathBuf {
    let p = dir.join(file);
    let mut t = String::from("case,quantity,value,unit,time,location,tolerance,source\n");
    for r in rows {
        t.push_str(r);
        t.push('\n');
    }
    fs::write(&p, t).unwrap();
    p
}
