//! `write_pvd`, `write_csv`/`read_csv`, `write_csv_table`/`read_csv_table`, `write_json`.

use std::collections::BTreeMap;

use output::{
    read_csv, read_csv_table, write_csv, write_csv_table, write_json, write_pvd, OutputError,
};

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

#[test]
fn pvd_lists_relative_files_with_exact_timesteps() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.pvd");
    let t1 = 0.1 + 0.2; // 0.30000000000000004: must survive the round trip
    let entries = vec![
        (0.0, "fields/step_0000.vtu".to_string()),
        (t1, "fields/step_0001.vtu".to_string()),
        (1e-7, "a&b \"c\".vtu".to_string()),
    ];
    write_pvd(&path, &entries).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("<VTKFile type=\"Collection\" version=\"0.1\">"));
    assert!(text.contains("<Collection>") && text.contains("</Collection>"));
    assert!(text
        .contains("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"fields/step_0000.vtu\"/>"));
    assert!(text.contains("file=\"a&amp;b &quot;c&quot;.vtu\""));
    let stamps: Vec<f64> = text
        .split("timestep=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    assert_eq!(stamps, vec![0.0, t1, 1e-7]);
    assert_eq!(stamps[1].to_bits(), t1.to_bits());
}

#[test]
fn pvd_rejects_nan_and_absolute_paths() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.pvd");
    let nan = vec![(0.0, "a.vtu".to_string()), (f64::NAN, "b.vtu".to_string())];
    assert!(matches!(
        write_pvd(&path, &nan),
        Err(OutputError::NonFinite { index: 1, .. })
    ));
    let abs = vec![(0.0, "/tmp/a.vtu".to_string())];
    assert!(matches!(
        write_pvd(&path, &abs),
        Err(OutputError::Invalid { .. })
    ));
    assert!(!path.exists());
}

#[test]
fn csv_round_trip_is_bit_exact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("history.csv");
    let header = strings(&["t", "T_max", "sigma_vm, max"]);
    let rows = vec![
        vec![0.0, 293.15, 0.0],
        vec![0.1 + 0.2, 1.0 / 3.0, 1.5e8],
        vec![1e-300, -0.0, f64::MAX],
        vec![5e-324, f64::MIN_POSITIVE, -123456.789],
    ];
    write_csv(&path, &header, &rows).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("t,T_max,\"sigma_vm, max\"\n0,293.15,0\n0.30000000000000004,"));
    let (h, back) = read_csv(&path).unwrap();
    assert_eq!(h, header);
    assert_eq!(back.len(), rows.len());
    for (a, b) in back.iter().flatten().zip(rows.iter().flatten()) {
        assert_eq!(a.to_bits(), b.to_bits(), "{a} vs {b}");
    }
}

#[test]
fn csv_rejects_non_finite_naming_the_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("history.csv");
    let header = strings(&["t", "T_max"]);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let rows = vec![vec![0.0, 1.0], vec![1.0, bad]];
        let err = write_csv(&path, &header, &rows).unwrap_err();
        match &err {
            OutputError::NonFinite { what, index, .. } => {
                assert_eq!((what.as_str(), *index), ("column \"T_max\"", 1));
            }
            other => panic!("expected NonFinite, got {other:?}"),
        }
        assert!(err.to_string().contains("T_max"), "{err}");
        assert_eq!(err.path(), path.as_path());
    }
    assert!(!path.exists());
    let ragged = vec![vec![0.0]];
    assert!(matches!(
        write_csv(&path, &header, &ragged),
        Err(OutputError::Invalid { .. })
    ));
}

#[test]
fn csv_table_quotes_per_rfc4180_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.csv");
    let header = strings(&["case", "status", "T_max [K]"]);
    let rows = vec![
        strings(&["disc_a", "ok", "612.5"]),
        strings(&["disc \"b\", vented", "failed:\nsolver diverged", ""]),
        strings(&["", "", ""]),
    ];
    write_csv_table(&path, &header, &rows).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text,
        "case,status,T_max [K]\n\
         disc_a,ok,612.5\n\
         \"disc \"\"b\"\", vented\",\"failed:\nsolver diverged\",\n\
         ,,\n"
    );
    let (h, back) = read_csv_table(&path).unwrap();
    assert_eq!((h, back), (header, rows));

    // A one-column table with an empty cell must not turn into a blank line.
    let one = strings(&["name"]);
    let rows = vec![strings(&[""]), strings(&["x"])];
    write_csv_table(&path, &one, &rows).unwrap();
    assert_eq!(read_csv_table(&path).unwrap(), (one, rows));
}

#[test]
fn read_csv_reports_line_of_bad_cell() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, "a,b\r\n1,2\r\n3,x\r\n").unwrap();
    match read_csv(&path) {
        Err(OutputError::Parse { line, reason, .. }) => {
            assert_eq!(line, 3);
            assert!(reason.contains("\"b\""), "{reason}");
        }
        other => panic!("expected Parse error, got {other:?}"),
    }
    std::fs::write(&path, "a,b\n1\n").unwrap();
    assert!(matches!(
        read_csv(&path),
        Err(OutputError::Parse { line: 2, .. })
    ));
}

#[derive(serde::Serialize)]
struct Summary {
    case: String,
    steps: Vec<Step>,
    extra: BTreeMap<String, f64>,
}

#[derive(serde::Serialize)]
struct Step {
    t: f64,
    t_max: Option<f64>,
}

#[test]
fn json_is_pretty_and_rejects_non_finite_with_location() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.json");
    let mut value = Summary {
        case: "disc_a".into(),
        steps: vec![
            Step {
                t: 0.0,
                t_max: Some(300.0),
            },
            Step {
                t: 0.5,
                t_max: None,
            },
        ],
        extra: BTreeMap::from([("mass".to_string(), 4.25)]),
    };
    write_json(&path, &value).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("\n  \"case\": \"disc_a\""),
        "pretty-printed:\n{text}"
    );
    let parsed: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(parsed["steps"][1]["t_max"], serde_json::Value::Null);
    assert_eq!(parsed["extra"]["mass"], 4.25);

    value.steps[1].t_max = Some(f64::NAN);
    match write_json(&path, &value) {
        Err(OutputError::NonFinite { what, .. }) => {
            assert!(what.contains("steps[1].t_max"), "{what}")
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    value.steps[1].t_max = None;
    value.extra.insert("peak".into(), f64::INFINITY);
    match write_json(&path, &value) {
        Err(OutputError::NonFinite { what, .. }) => assert!(what.contains("extra.peak"), "{what}"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    // The earlier good file is untouched by the failed writes.
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
}
