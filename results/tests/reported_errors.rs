//! Bad reported input: every error names the file, the line and the column, says what is
//! allowed, and nothing is written.

use crate::common::{fixture_dir, reported};
use results::{compare, read_reported};

/// The error message of reading + comparing `rows` (line 2 is the first row).
fn error(rows: &[&str]) -> String {
    let dir = fixture_dir();
    let file = reported(dir.path(), "bad.csv", rows);
    let msg = match read_reported(&file).and_then(|t| compare(dir.path(), &t)) {
        Ok(_) => panic!("accepted: {rows:?}"),
        Err(e) => e.to_string(),
    };
    assert!(
        !dir.path().join("comparison.csv").exists(),
        "nothing is written on error"
    );
    assert!(msg.contains("bad.csv"), "no file named: {msg}");
    msg
}

fn has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "{p:?} not in: {msg}");
    }
}

#[test]
fn unknown_case_and_quantity() {
    has(
        &error(&[
            "fix-strip,peak_temperature,350,K,,,,",
            "nope,peak_temperature,1,K,,,,",
        ]),
        &["bad.csv:3:", "column `case`", "\"nope\""],
    );
    has(
        &error(&["fix-strip,peak_temp,350,K,,,,"]),
        &[
            "bad.csv:2:",
            "column `quantity`",
            "allowed: peak_temperature",
        ],
    );
    // a quantity of the other family
    has(
        &error(&["fix-strip,output,1,N,1,front_force,,"]),
        &["bad.csv:2:", "column `quantity`", "strip2d"],
    );
    has(
        &error(&["fix-dyn,peak_temperature,1,K,,,,"]),
        &["column `quantity`", "bounce_pitch"],
    );
    // stress quantities of a case without stress results
    has(
        &error(&["fix-sector,peak_von_mises,1,MPa,,,,"]),
        &["column `quantity`", "stress.max_von_mises.value"],
    );
    has(
        &error(&["fix-strip,peak_hoop_stress,1,MPa,,,,"]),
        &["column `quantity`", "no stress results"],
    );
}

#[test]
fn unit_mismatches() {
    has(
        &error(&["fix-strip,peak_temperature,350,MPa,,,,"]),
        &["bad.csv:2:", "column `unit`", "allowed: K, °C"],
    );
    has(
        &error(&["fix-strip,peak_temperature,350,furlong,,,,"]),
        &["column `unit`", "unknown unit"],
    );
    has(
        &error(&["fix-strip,peak_temperature,350,K,,,1 MPa,"]),
        &["column `tolerance`", "allowed: K, °C"],
    );
    has(
        &error(&["fix-strip,peak_temperature,350,K,,,-1 K,"]),
        &["column `tolerance`", "≥ 0"],
    );
    has(
        &error(&["fix-strip,peak_von_mises_time,2,K,,,,"]),
        &["column `unit`", "allowed: s, ms"],
    );
}

#[test]
fn malformed_rows() {
    has(
        &error(&["fix-strip,peak_temperature,350,K,,,", "x"]),
        &["bad.csv:2:", "7 cells, the header has 8"],
    );
    has(
        &error(&["fix-strip,peak_temperature,hot,K,,,,"]),
        &["bad.csv:2:", "column `value`", "not a finite number"],
    );
    has(
        &error(&["fix-strip,peak_temperature,NaN,K,,,,"]),
        &["column `value`"],
    );
    has(
        &error(&["fix-strip,temperature,350,K,,surface,,"]),
        &["column `time`", "required"],
    );
    has(
        &error(&["fix-strip,temperature,350,K,soon,surface,,"]),
        &["column `time`", "\"peak\""],
    );
    has(
        &error(&["fix-strip,temperature,350,K,9,surface,,"]),
        &["column `time`", "outside the history [0, 4] s"],
    );
    has(
        &error(&["fix-strip,temperature,350,K,1,edge,,"]),
        &["column `location`", "no probe \"edge\"", "probes: surface"],
    );
    has(
        &error(&["fix-strip,temperature,350,K,1,r=1mm,,"]),
        &["column `location`", "needs r and x"],
    );
    has(
        &error(&["fix-strip,temperature,350,K,1,,,"]),
        &["column `location`", "required"],
    );
    has(
        &error(&["fix-dyn,output,1,N,1,rear_force,,"]),
        &[
            "column `location`",
            "no history column \"rear_force\"",
            "front_force",
        ],
    );
    has(
        &error(&["fix-dyn,frequency,1,Hz,,mode 3,,"]),
        &["column `location`", "mode 3 not computed"],
    );
    has(
        &error(&["fix-sector,diff_2d_3d_peak_temperature,1,%,,cylinder,,"]),
        &["column `location`", "planar, axisymmetric"],
    );
    has(
        &error(&["fix-strip,history,missing.csv,K,,surface,,"]),
        &["column `value`", "missing.csv"],
    );
}

#[test]
fn bad_tables() {
    let dir = fixture_dir();
    let p = dir.path().join("t.csv");
    std::fs::write(&p, "case,quantity,value,unit,colour\n").unwrap();
    let e = read_reported(&p).unwrap_err().to_string();
    has(
        &e,
        &["t.csv:1:", "column `colour`", "allowed: case, quantity"],
    );
    std::fs::write(&p, "case,quantity,value\n").unwrap();
    has(
        &read_reported(&p).unwrap_err().to_string(),
        &["t.csv", "no `unit` column"],
    );
    std::fs::write(&p, "# only a comment\ncase,quantity,value,unit\n").unwrap();
    has(
        &read_reported(&p).unwrap_err().to_string(),
        &["t.csv", "no rows"],
    );
    std::fs::write(
        &p,
        "case,quantity,value,unit\nfix-strip,peak_temperature,\"350,K\n",
    )
    .unwrap();
    has(
        &read_reported(&p).unwrap_err().to_string(),
        &["t.csv:2:", "unterminated quote"],
    );
    // a curve whose times do not increase names the curve file and its line
    std::fs::write(dir.path().join("c.csv"), "t,T\n0,300\n1,310\n1,320\n").unwrap();
    let f = reported(
        dir.path(),
        "r.csv",
        &["fix-strip,history,c.csv,K,,surface,,"],
    );
    has(
        &read_reported(&f).unwrap_err().to_string(),
        &["c.csv:4:", "column `t`", "times must increase"],
    );
}
