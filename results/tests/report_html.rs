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
    // the comparison table and units: K with °C alongside
    assert!(html.contains("Comparison with reported values"));
    assert!(html.contains("350.00 K (76.85 °C)"));
    assert!(
        html.contains("reported surface (ansys)"),
        "overlay in the legend"
    );
}
