//! Comparison on the hand-made fixtures: unit conversions of absolute temperatures and of
//! rises, tolerance logic, interpolation of histories, curves, dynamics and the 2D-vs-3D
//! differences. Every expected number is worked out by hand from the fixture values.

use crate::common::{fixture_dir, reported, SURFACE};
use results::{compare, read_reported};

fn run(rows: &[&str]) -> results::Comparison {
    let dir = fixture_dir();
    let file = reported(dir.path(), "rep.csv", rows);
    let table = read_reported(&file).unwrap();
    compare(dir.path(), &table).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

/// An absolute temperature in °C is T_K − 273.15; a difference in °C equals one in K.
#[test]
fn celsius_absolute_and_rise() {
    let c = run(&[
        // peak 350 K = 76.85 °C exactly
        "fix-strip,peak_temperature,76.85,°C,,,0.01 K,",
        // 77.85 °C = 351 K: difference −1 (°C = K), outside 0.5 K, inside 1.5 °C
        "fix-strip,peak_temperature,77.85,degC,,,0.5 K,",
        "fix-strip,peak_temperature,77.85,C,,,1.5 °C,",
        // rise at the peak time 2 s: 350 − 300 = 50 K; reported 50 °C is a rise of 50 K
        "fix-strip,temperature_rise,50,°C,peak,surface,0.01 K,",
        // average rise 22 K against 20 °C (a rise): difference +2, not +2 − 273.15
        "fix-strip,avg_surface_rise,20,°C,,,,",
        // formula value 20 K in K
        "fix-strip,seed_avg_rise,20,K,,,1e-9 K,",
    ]);
    let o = &c.outcomes;
    assert!(
        close(o[0].brakefe, 350.0 - 273.15)
            && o[0].difference.abs() < 1e-9
            && o[0].within == Some(true)
    );
    assert!(close(o[1].difference, -1.0) && o[1].within == Some(false));
    assert!(o[2].within == Some(true));
    assert!(close(o[3].brakefe, 50.0) && o[3].difference.abs() < 1e-9 && o[3].within == Some(true));
    assert!(close(o[4].brakefe, 22.0) && close(o[4].difference, 2.0) && o[4].within.is_none());
    assert!(o[5].within == Some(true));
    assert!(!c.all_within());
}

/// |d| ≤ a (absolute) or |d| ≤ f·|r| (relative, r in SI: K for temperatures).
#[test]
fn tolerance_logic() {
    let c = run(&[
        // |22 − 21| = 1 ≤ 5 % of 21 = 1.05; not ≤ 4 % = 0.84
        "fix-strip,avg_surface_rise,21,K,,,5 %,",
        "fix-strip,avg_surface_rise,21,K,,,4%,",
        // bare number: in the row's unit (MPa): |150 − 148| = 2 MPa
        "fix-strip,peak_von_mises,148,MPa,,,2,",
        "fix-strip,peak_von_mises,148,MPa,,,1.9,",
        "fix-strip,peak_von_mises,148e6,Pa,,,2 MPa,",
        // relative on an absolute temperature is relative to kelvin: 1 K of 349 K = 0.287 %
        "fix-strip,peak_temperature,349,K,,,0.3 %,",
        "fix-strip,peak_temperature,349,K,,,0.28 %,",
        // exactly on the limit is within
        "fix-strip,peak_temperature_time,2.5,s,,,0.5 s,",
        "fix-strip,peak_temperature_time,2500,ms,,,500 ms,",
    ]);
    let w: Vec<Option<bool>> = c.outcomes.iter().map(|o| o.within).collect();
    assert_eq!(
        w,
        [true, false, true, false, true, true, false, true, true]
            .map(Some)
            .to_vec()
    );
    assert!(close(c.outcomes[2].difference, 2.0));
    assert!(close(c.outcomes[4].difference, 2e6));
    assert!(close(c.outcomes[8].difference, -500.0));
}

/// Linear interpolation of the probe history at a time, at "stop" and "peak"; a point
/// equal to a probe's location uses the probe.
#[test]
fn history_interpolation() {
    let c = run(&[
        "fix-strip,temperature,0,K,1.5,surface,,",
        "fix-strip,temperature,0,K,0.25,surface,,",
        "fix-strip,temperature,0,K,stop,surface,,",
        "fix-strip,temperature,0,K,peak,surface,,",
        "fix-strip,temperature,0,K,max,surface,,",
        "fix-strip,temperature,0,K,3.5 s,r=50mm x=0mm,,",
        "fix-strip,temperature,0,°C,3500 ms,r=0.05 x=0,,",
    ]);
    // by hand: between (1, 320) and (2, 350) at 1.5 → 335; (0,300)-(1,320) at 0.25 → 305;
    // stop 4 s → 340; peak 2 s → 350; max 350; (3,345)-(4,340) at 3.5 → 342.5
    let want = [335.0, 305.0, 340.0, 350.0, 350.0, 342.5, 342.5 - 273.15];
    for (o, w) in c.outcomes.iter().zip(want) {
        assert!(
            close(o.brakefe, w),
            "{} at {}: {} vs {w}",
            o.row.quantity.name(),
            o.row.time_text,
            o.brakefe
        );
    }
    assert!(
        c.outcomes.iter().all(|o| o.note.is_empty()),
        "probes need no field"
    );
}

/// A reported curve (°C, any column names) against the probe history: max |d|, the exact
/// time-weighted RMS and the difference at the reported peak.
#[test]
fn curve_against_history() {
    let dir = fixture_dir();
    // reported (K): 311, 333, 348.5, 342.5 at 0.5, 1.5, 2.5, 3.5; written in °C
    let curve = "t_s,Probe T [°C]\n0.5,37.85\n1.5,59.85\n2.5,75.35\n3.5,69.35\n";
    std::fs::write(dir.path().join("c.csv"), curve).unwrap();
    let file = reported(
        dir.path(),
        "rep.csv",
        &[
            "fix-strip,history,\"c.csv[t_s, Probe T [°C]]\",°C,,surface,9.25 °C,",
            "fix-strip,history,c.csv,°C,,surface,9.2 K,",
        ],
    );
    let c = compare(dir.path(), &read_reported(&file).unwrap()).unwrap();
    let rep = [(0.5, 311.0), (1.5, 333.0), (2.5, 348.5), (3.5, 342.5)];
    let lin = |pts: &[(f64, f64)], t: f64| {
        let k = pts
            .windows(2)
            .position(|w| t >= w[0].0 && t <= w[1].0)
            .unwrap();
        let (a, b) = (pts[k], pts[k + 1]);
        a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
    };
    // independent: midpoint rule with 1e6 samples of d(t) = b(t) − r(t) over [0.5, 3.5]
    let n = 1_000_000;
    let h = 3.0 / n as f64;
    let (mut int, mut max) = (0.0f64, 0.0f64);
    for k in 0..n {
        let t = 0.5 + (k as f64 + 0.5) * h;
        let d = lin(&SURFACE, t) - lin(&rep, t);
        int += d * d * h;
        max = max.max(d.abs());
    }
    let rms = (int / 3.0).sqrt();
    let o = &c.outcomes[0];
    // max |d| at the computed peak t = 2: 350 − (333 + 348.5)/2 = 9.25 K
    assert!(
        close(o.max_abs_difference.unwrap(), 9.25),
        "{:?}",
        o.max_abs_difference
    );
    assert!((max - 9.25).abs() < 1e-3, "sampled max {max}"); // samples miss t = 2 by h/2
    assert!(
        (o.rms_difference.unwrap() - rms).abs() < 1e-6,
        "{:?} vs {rms}",
        o.rms_difference
    );
    // reported peak 348.5 K at 2.5 s; brakefe there 347.5 K: −1 K, shown in °C
    assert!(
        close(o.reported, 348.5 - 273.15)
            && close(o.brakefe, 347.5 - 273.15)
            && close(o.difference, -1.0)
    );
    assert_eq!(o.within, Some(true));
    assert_eq!(
        c.outcomes[1].within,
        Some(false),
        "default columns: same curve, 9.2 K < 9.25 K"
    );
}

/// Dynamics outputs at a time, their peaks and their times, modal frequencies, and the
/// 2D-vs-3D differences of a sector.
#[test]
fn dynamics_and_2d_3d() {
    let c = run(&[
        "fix-dyn,output,800,N,0.5,front_force,,",
        "fix-dyn,output,900,N,max,front_force,0 N,",
        "fix-dyn,output_time_of_max,1,s,,front_force,0 s,",
        "fix-dyn,output,-110,mm,1.5,y,1e-9 mm,",
        "fix-dyn,output,1.0,deg,1,theta,,",
        "fix-dyn,output,-0.12,m,peak,y,,",
        "fix-dyn,frequency,4.0,Hz,,mode 2,0 Hz,",
        "fix-sector,diff_2d_3d_peak_temperature,0.5,%,,axisymmetric,0 %,",
        "fix-sector,diff_2d_3d_peak_temperature,0.5,%,,planar,0.2 %,",
    ]);
    let o = &c.outcomes;
    assert!(close(o[0].brakefe, 800.0)); // (0,700)-(1,900) at 0.5
    assert_eq!(o[1].within, Some(true));
    assert_eq!(o[2].within, Some(true));
    assert!(close(o[3].brakefe, -115.0)); // (1,−0.12)-(2,−0.11) at 1.5 → −0.115 m
    assert!(close(o[4].brakefe, 0.02_f64.to_degrees()));
    assert!(close(o[5].brakefe, -0.12)); // largest magnitude
    assert_eq!(o[6].within, Some(true));
    assert_eq!(o[7].within, Some(true));
    // planar: 0.25 − 0.5 = −0.25 percentage points, outside 0.2
    assert!(close(o[8].difference, -0.25) && o[8].within == Some(false));
}

/// comparison.csv: the header, one row per reported row, rewritten atomically.
#[test]
fn comparison_csv() {
    let dir = fixture_dir();
    let file = reported(
        dir.path(),
        "rep.csv",
        &["fix-strip,peak_temperature,350,K,,,0.1 K,me"],
    );
    let c = compare(dir.path(), &read_reported(&file).unwrap()).unwrap();
    let out = dir.path().join("comparison.csv");
    c.write_csv(&out).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], results::compare::CSV_HEADER.join(","));
    assert_eq!(
        lines[1],
        "fix-strip,peak_temperature,,,K,350,350,0,0.1 K,yes,,,me,"
    );
    assert!(c.terminal_table().contains("yes (0.1 K)"));
}
