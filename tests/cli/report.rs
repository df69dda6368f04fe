//! `brakefe compare` and `brakefe report` on real results: a small batch of seed cases
//! (the Table 6.7 case as planar and axisymmetric strip and as vented sector, a laden
//! stress strip, the motorcycle as ODE and frame model, a shaft's modal analysis), run
//! once and shared by the tests of this module.
//!
//! The browser check (`tools/check_report.py`, headless Chromium) runs when
//! `BRAKEFE_BROWSER_CHECK=1` (set by `.ci/run`) and is skipped with a note otherwise.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use super::{brakefe, scratch, text};

const CASES: [&str; 7] = [
    "strip2d/strip2d-ci-191kg-r110-40kmph-planar.toml",
    "strip2d/strip2d-ci-191kg-r110-40kmph-axi.toml",
    "strip2d/strip2d-ci-261kg-r84-60kmph-axi.toml",
    "sector3d/sector3d-ci-191kg-r110-40kmph.toml",
    "dynamics/motorcycle_vbf_191kg_ode.toml",
    "dynamics/motorcycle_vbf_191kg.toml",
    "dynamics/shaft_critical_fixed_fixed.toml",
];

/// The results directory of the batch of [`CASES`], run on first use.
fn results() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("report-batch");
        let out = dir.join("out");
        // the thermal seeds are cases of seed studies: write each one out as a case file
        let files = dir.join("cases");
        fs::create_dir_all(&files).unwrap();
        let mut args = vec!["batch".to_string()];
        for c in CASES {
            let path = files.join(Path::new(c).file_name().unwrap());
            fs::write(&path, cases::batch::seed_text(c)).unwrap();
            args.push(path.to_str().unwrap().into());
        }
        args.extend(["--out".into(), out.to_str().unwrap().into()]);
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = brakefe(&a);
        assert!(o.status.success(), "batch failed: {}", text(&o.stderr));
        out
    })
}

fn summary(case: &str) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(results().join(case).join("summary.json")).unwrap())
        .unwrap()
}

/// The shipped Table 6.7 rows: the formula value against 20.65 K within 0.005 K (the
/// formula recomputed here from its inputs), the FE surface averages reported without a
/// tolerance; exit code 0.
#[test]
fn shipped_source_study_rows() {
    let out = scratch("report-source").join("comparison.csv");
    let o = brakefe(&[
        "compare",
        results().to_str().unwrap(),
        "--reported",
        "reported/source_study.csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = text(&o.stdout);
    println!("{stdout}");
    assert_eq!(o.status.code(), Some(0), "{stdout}{}", text(&o.stderr));
    let csv = fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 4);
    // ΔT_avg = K1 m V² / (4 ρ A_p L c): K1 1.1, 191 kg, 40 km/h, cast iron ρ 7228 c 419,
    // A_p = 2π · 0.110 · 0.025 m², L = 0.006 m
    let v: f64 = 40.0 / 3.6;
    let formula = 1.1 * 191.0 * v * v
        / (4.0 * 7228.0 * (2.0 * std::f64::consts::PI * 0.110 * 0.025) * 0.006 * 419.0);
    assert!(
        (formula - 20.65).abs() < 0.005,
        "independent formula {formula}"
    );
    let num = |s: &str| s.parse::<f64>().unwrap();
    let seed = &rows[0];
    assert_eq!((seed[1], seed[4]), ("seed_avg_rise", "K"));
    assert!(
        (num(seed[6]) - formula).abs() < 1e-9 * formula,
        "brakefe {} vs {formula}",
        seed[6]
    );
    assert!((num(seed[7]) - (formula - 20.65)).abs() < 1e-9);
    assert_eq!(seed[9], "yes");
    for (row, case) in rows[1..].iter().zip([
        "strip2d-ci-191kg-r110-40kmph-planar",
        "strip2d-ci-191kg-r110-40kmph-axi",
        "sector3d-ci-191kg-r110-40kmph",
    ]) {
        let fe = summary(case)["seed_check"]["fe_surface_avg_rise"]
            .as_f64()
            .unwrap();
        assert_eq!((row[0], row[1], row[9]), (case, "avg_surface_rise", "-"));
        assert!((num(row[6]) - fe).abs() < 1e-12 * fe && (num(row[7]) - (fe - 20.65)).abs() < 1e-9);
    }
}

/// Exit codes: 1 when a row is outside its tolerance (comparison.csv still written), 2 on
/// bad input with the file and line named and nothing written.
#[test]
fn compare_exit_codes() {
    let dir = scratch("report-exit");
    let case = "strip2d-ci-191kg-r110-40kmph-planar";
    let peak = summary(case)["max_temperature"]["value"].as_f64().unwrap();
    let good = dir.join("good.csv");
    let head = "case,quantity,value,unit,time,location,tolerance,source\n";
    // the peak in °C: T − 273.15, so the difference is 0 within 1e-6 K
    fs::write(
        &good,
        format!(
            "{head}{case},peak_temperature,{},°C,,,1e-6 K,\n",
            peak - 273.15
        ),
    )
    .unwrap();
    let out = dir.join("cmp.csv");
    let run = |file: &Path| {
        brakefe(&[
            "compare",
            results().to_str().unwrap(),
            "--reported",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    assert_eq!(run(&good).status.code(), Some(0));
    let bad = dir.join("off.csv");
    fs::write(
        &bad,
        format!("{head}{case},peak_temperature,{},K,,,0.5 K,\n", peak + 0.6),
    )
    .unwrap();
    let o = run(&bad);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stdout).contains("NO (0.5 K)"));
    assert!(fs::read_to_string(&out).unwrap().contains(",no,"));
    fs::remove_file(&out).unwrap();
    let broken = dir.join("broken.csv");
    fs::write(
        &broken,
        format!("{head}{case},peak_temperature,1,K,,,,\n{case},peak_temprature,1,K,,,,\n"),
    )
    .unwrap();
    let o = run(&broken);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("broken.csv:3:") && err.contains("column `quantity`"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written on bad input");
}

/// The report of real results: every expected plot with its number of series, fields read
/// from the VTU files, the Table 6.10 block, and (with BRAKEFE_BROWSER_CHECK=1) the
/// headless-Chromium check of the page.
#[test]
fn report_of_real_results() {
    let dir = scratch("report-html");
    let html_path = dir.join("report.html");
    let o = brakefe(&[
        "report",
        results().to_str().unwrap(),
        "--reported",
        "reported/source_study.csv",
        "--out",
        html_path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = fs::read_to_string(&html_path).unwrap();
    let series = |id: &str| -> usize {
        let at = html
            .find(&format!(
                "<figure class=\"plot\" id=\"{id}\" data-series=\""
            ))
            .unwrap_or_else(|| panic!("no plot {id}"));
        let rest = &html[at..];
        let v = rest.split("data-series=\"").nth(1).unwrap();
        v[..v.find('"').unwrap()].parse().unwrap()
    };
    for case in [
        "strip2d-ci-191kg-r110-40kmph-planar",
        "strip2d-ci-191kg-r110-40kmph-axi",
        "strip2d-ci-261kg-r84-60kmph-axi",
        "sector3d-ci-191kg-r110-40kmph",
    ] {
        assert_eq!(
            series(&format!("{case}--probes")),
            3,
            "{case}: surface, mid-depth, mid-plane"
        );
        assert_eq!(series(&format!("{case}--radial")), 1);
        assert!(
            series(&format!("{case}--thickness")) >= 4,
            "{case}: several times"
        );
    }
    // von Mises and hoop stress at three probes
    assert_eq!(series("strip2d-ci-261kg-r84-60kmph-axi--stress"), 6);
    // with and without suspension, front and rear
    assert_eq!(series("motorcycle_vbf_191kg_ode--reactions"), 4);
    assert_eq!(series("motorcycle_vbf_191kg--reactions"), 4);
    assert_eq!(series("motorcycle_vbf_191kg_ode--cg-displacement"), 1);
    assert_eq!(series("motorcycle_vbf_191kg--pitch"), 1);
    // per group: planar + axisymmetric FE and one formula series
    assert_eq!(
        series("strip2d___cast_iron___191_kg___r_e_110_mm--avg-rise"),
        3
    );
    assert!(html.contains("2D against 3D (the layout of the source's Table 6.10)"));
    assert!(html.contains("Comparison with reported values"));
    assert!(html.contains("frequency (Hz)"), "modal table of the shaft");
    // the through-thickness profile runs from the friction face (0) to the mid-plane (3 mm)
    let svg = fs::read_to_string(
        dir.join("report_plots/strip2d-ci-191kg-r110-40kmph-planar--thickness.svg"),
    )
    .unwrap();
    assert!(svg.contains("depth below the friction face (mm)"));
    let figures = html.matches("<figure class=\"plot\"").count();
    assert_eq!(
        fs::read_dir(dir.join("report_plots")).unwrap().count(),
        figures
    );

    if std::env::var("BRAKEFE_BROWSER_CHECK").as_deref() != Ok("1") {
        println!("browser check skipped: set BRAKEFE_BROWSER_CHECK=1 (needs `apt-get install -y chromium`; .ci/run does both)");
        return;
    }
    let check = |page: &Path, min: usize| {
        Command::new("python3")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args([
                "tools/check_report.py",
                page.to_str().unwrap(),
                "--min-figures",
                &min.to_string(),
            ])
            .output()
            .unwrap()
    };
    let o = check(&html_path, figures);
    println!("{}", text(&o.stdout));
    assert!(
        o.status.success(),
        "browser check failed: {}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    assert!(text(&o.stdout).contains(&format!("{figures} figures")));
    // the check fails a page with a plot missing and a blank page
    let broken = dir.join("broken.html");
    let at = html.find("<svg").unwrap();
    let end = at + html[at..].find("</svg>").unwrap() + "</svg>".len();
    fs::write(&broken, format!("{}{}", &html[..at], &html[end..])).unwrap();
    let o = check(&broken, 1);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("0 <svg> elements"));
    let blank = dir.join("blank.html");
    fs::write(&blank, "<!DOCTYPE html><html><head><meta name=\"brakefe-figures\" content=\"0\"/></head><body></body></html>").unwrap();
    let o = check(&blank, 0);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("uniform colour"),
        "{}",
        text(&o.stdout)
    );
}
