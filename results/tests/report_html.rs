//! The report of the fixture directory: the HTML is well-formed (read by an XML parser),
//! every expected plot is there with the right number of series, and each plot is also a
//! file.

use std::collections::BTreeMap;

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::common::{fixture_dir, reported};
use results::{compare, load_dir, read_reported, report::write_report};

/// `figure id → data-series` of every `<figure class="plot">`, and the number of `<svg>`
/// elements, from a full XML parse (which fails on any ill-formed markup).
pub fn figures(html: &str) -> (BTreeMap<String, usize>, usize) {
    let mut r = Reader::from_str(html);
    let mut figs = BTreeMap::new();
    let mut svgs = 0;
    let mut depth = 0i64;
    loop {
        match r.read_event() {
            Ok(Event::Start(e)) => {
                depth += 1;
                let attr = |k: &str| {
                    e.attributes()
                        .filter_map(Result::ok)
                        .find(|a| a.key.as_ref() == k.as_bytes())
                        .map(|a| String::from_utf8_lossy(&a.value).into_owned())
                };
                match e.name().as_ref() {
                    b"figure" if attr("class").as_deref() == Some("plot") => {
                        let n = attr("data-series")
                            .and_then(|v| v.parse().ok())
                            .expect("data-series");
                        figs.insert(attr("id").expect("figure id"), n);
                    }
                    b"svg" => {
                        svgs += 1;
                    }
                    _ => {}
                }
            }
            Ok(Event::End(_)) => depth -= 1,
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("report is not well-formed at {}: {e}", r.buffer_position()),
        }
    }
    assert_eq!(depth, 0, "unclosed elements");
    (figs, svgs)
}

#[test]
fn fixture_report_has_every_plot() {
    let dir = fixture_dir();
    std::fs::write(dir.path().join("c.csv"), "t,T\n0.5,311\n3.5,342.5\n").unwrap();
    let file = reported(
        dir.path(),
        "rep.csv",
        &[
            "fix-strip,history,c.csv,K,,surface,2 K,ansys",
            "fix-strip,peak_temperature,350,K,,,0.1 K,ansys",
        ],
    );
    let cmp = compare(dir.path(), &read_reported(&file).unwrap()).unwrap();
    let cases = load_dir(dir.path()).unwrap();
    assert_eq!(cases.len(), 3);
    let html_path = dir.path().join("out/report.html");
    let s = write_report(dir.path(), &cases, Some(&cmp), &html_path).unwrap();
    let html = std::fs::read_to_string(&html_path).unwrap();
    let (figs, svgs) = figures(&html);
    let want: BTreeMap<String, usize> = [
        // probe temperatures (+ the reported curve overlaid)
        ("fix-strip--probes", 2),
        ("fix-sector--probes", 1),
        // per group: FE + formula; peak temperature
        ("strip2d___cast_iron___100_kg___r_e_50_mm--avg-rise", 2),
        ("strip2d___cast_iron___100_kg___r_e_50_mm--peak", 1),
        ("sector3d___cast_iron___100_kg___r_e_50_mm--avg-rise", 2),
        ("sector3d___cast_iron___100_kg___r_e_50_mm--peak", 1),
        // Fig. 6.16 per model/geometry/material: FE + formula per load
        ("strip2d_planar___cast_iron--fig-6-16", 2),
        ("sector3d_solid___cast_iron--fig-6-16", 2),
        // dynamics: y, theta, front_force with/without suspension
        ("fix-dyn--cg-displacement", 1),
        ("fix-dyn--pitch", 1),
        ("fix-dyn--reactions", 2),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    assert_eq!(figs, want);
    assert_eq!(svgs, want.len());
    assert_eq!(s.plots, want.len());
    assert!(html.contains(&format!(
        "<meta name=\"brakefe-figures\" content=\"{}\"/>",
        want.len()
    )));
    for id in want.keys() {
        let svg = std::fs::read_to_string(s.plots_dir.join(format!("{id}.svg"))).unwrap();
        assert!(
            svg.starts_with(&format!("<svg data-series=\"{}\"", want[id])),
            "{id}"
        );
    }
    // warnings are listed with their message, flagged
    assert!(html.contains("tyre_lift_off") && html.contains("is negative from 1.500 s"));
    // the comparison table and units: K with °C alongside
    assert!(html.contains("Comparison with reported values"));
    assert!(html.contains("350.00 K (76.85 °C)"));
    assert!(
        html.contains("reported surface (ansys)"),
        "overlay in the legend"
    );
}

/// A study of six strip cases: material × speed, the mass zipped with the material. The
/// report overlays the surface histories of each material's three speeds on one plot
/// (the mass, determined by the material, is not a plot axis of its own), and labels the
/// series with the study's axis values.
#[test]
fn study_overlays_one_plot_per_material_one_series_per_speed() {
    let dir = tempfile::tempdir().unwrap();
    for (material, mass) in [("cast_iron", 191.0), ("stainless_steel", 261.0)] {
        for speed in [40.0, 50.0, 60.0] {
            let name = format!("s-{material}-{speed}");
            let summary = serde_json::json!({
                "case": name, "model": "strip2d", "geometry": "planar",
                "initial_temperature": 300.0, "end_time": 4.0,
                "materials": {"disc": {"name": material}},
                "pad_band": {"effective_radius": 0.11},
                "load": {"mass": mass, "speed": speed / 3.6, "stop_time": 4.0},
                "max_temperature": {"value": 300.0 + speed, "time": 2.0},
                "seed_check": {"delta_t_avg_seed": speed * mass / 400.0, "fe_surface_avg_rise": speed / 1.9},
                "probes": [{"name": "surface", "location": {"r": 0.11, "x": 0.0}}],
                "warnings": [],
                "study": {"name": "s1", "file": "s1.study.toml", "values": {
                    "disc.material": material, "load.mass": mass, "load.speed_kmph": speed}}
            });
            let d = dir.path().join(&name);
            std::fs::create_dir_all(&d).unwrap();
            std::fs::write(d.join("summary.json"), summary.to_string()).unwrap();
            std::fs::write(
                d.join("history.csv"),
                format!(
                    "time,surface,mid_plane\n0,300,300\n2,{},310\n4,320,315\n",
                    300.0 + speed
                ),
            )
            .unwrap();
        }
    }
    let cases = load_dir(dir.path()).unwrap();
    let html_path = dir.path().join("out/report.html");
    write_report(dir.path(), &cases, None, &html_path).unwrap();
    let html = std::fs::read_to_string(&html_path).unwrap();
    let (figs, _) = figures(&html);
    let overlays: BTreeMap<&String, &usize> = figs
        .iter()
        .filter(|(k, _)| k.ends_with("--overlay"))
        .collect();
    assert_eq!(overlays.len(), 2, "{figs:?}");
    assert!(overlays.values().all(|&&n| n == 3), "{overlays:?}");
    assert!(
        overlays.keys().any(|k| k.contains("cast_iron")),
        "{overlays:?}"
    );
    assert!(
        overlays.keys().all(|k| !k.contains("mass")),
        "zipped axis dropped: {overlays:?}"
    );
    for speed in [40, 50, 60] {
        assert!(
            html.contains(&format!("speed_kmph = {speed}")),
            "series label {speed}"
        );
    }
    // The group plots are labelled by the axes that vary (speed is their x axis).
    assert!(html.contains("FE material = stainless_steel"));
    let avg = figs
        .iter()
        .find(|(k, _)| k.ends_with("--avg-rise"))
        .unwrap();
    assert_eq!(*avg.1, 4, "FE and formula per material");
}

/// A study of 2 materials × 4 effective radii × 2 speeds: 8 FE series against speed are
/// more than one plot holds (6), so the plots are split by the leading axis (material):
/// two average-rise plots of 4 FE and 4 formula series each, and 8 overlays of 2 speeds.
#[test]
fn large_study_plots_split_by_the_leading_axis() {
    let dir = tempfile::tempdir().unwrap();
    for material in ["cast_iron", "stainless_steel"] {
        for re in [0.055, 0.084, 0.1, 0.11] {
            for speed in [40.0, 60.0] {
                let name = format!("l-{material}-{re}-{speed}");
                let summary = serde_json::json!({
                    "case": name, "model": "strip2d", "geometry": "planar",
                    "initial_temperature": 300.0, "end_time": 4.0,
                    "materials": {"disc": {"name": material}},
                    "pad_band": {"effective_radius": re},
                    "load": {"mass": 191.0, "speed": speed / 3.6, "stop_time": 4.0},
                    "max_temperature": {"value": 300.0 + speed * re * 10.0, "time": 2.0},
                    "seed_check": {"delta_t_avg_seed": speed * re, "fe_surface_avg_rise": speed * re * 1.1},
                    "probes": [{"name": "surface", "location": {"r": re, "x": 0.0}}],
                    "warnings": [],
                    "study": {"name": "big", "file": "big.study.toml", "values": {
                        "disc.material": material, "pad.effective_radius": re, "load.speed_kmph": speed}}
                });
                let d = dir.path().join(&name);
                std::fs::create_dir_all(&d).unwrap();
                std::fs::write(d.join("summary.json"), summary.to_string()).unwrap();
                std::fs::write(d.join("history.csv"), "time,surface\n0,300\n4,320\n").unwrap();
            }
        }
    }
    let cases = load_dir(dir.path()).unwrap();
    let html_path = dir.path().join("out/report.html");
    write_report(dir.path(), &cases, None, &html_path).unwrap();
    let (figs, _) = figures(&std::fs::read_to_string(&html_path).unwrap());
    let count = |suffix: &str| -> Vec<usize> {
        figs.iter()
            .filter(|(k, _)| k.starts_with("study_big") && k.ends_with(suffix))
            .map(|(_, n)| *n)
            .collect()
    };
    assert_eq!(count("--avg-rise"), vec![8, 8], "{figs:?}");
    assert_eq!(count("--peak"), vec![4, 4], "{figs:?}");
    assert_eq!(count("--overlay"), vec![2; 8], "{figs:?}");
}
