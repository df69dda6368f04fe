use super::*;

fn ctx() -> CaseContext {
    CaseContext {
        file: "sweep.study.toml".into(),
        out_dir: "out".into(),
    }
}

const BASE: &str = r#"
[base]
model = "strip2d"
[base.disc]
material = "cast_iron"
[base.pad]
effective_radius = 0.055
[base.load]
model = "vehicle"
mass = 191.0
speed_kmph = 60.0
rear_load_fraction = 0.6283
[base.mesh]
radial_elements = 8
axial_elements = 1
"#;

fn study(head: &str) -> Result<(Study, Vec<StudyCase>), CaseError> {
    let text = format!("{head}\n{BASE}");
    let doc = crate::parse::parse_toml(&ctx(), &text)?;
    from_doc(&ctx(), doc)
}

fn err(head: &str) -> String {
    study(head).map(|_| ()).unwrap_err().to_string()
}

/// The value of dotted `key` in a generated document.
fn at<'a>(doc: &'a toml::Table, key: &str) -> &'a toml::Value {
    let mut parts = key.split('.');
    let first = parts.next().unwrap();
    parts.fold(&doc[first], |v, p| &v[p])
}

/// 2 materials × 3 speeds × a zipped group of 2 rows = 12 cases, the last factor fastest,
/// every case holding exactly its axis values and named by the template.
#[test]
fn product_and_zip_counts_names_and_values() {
    let (st, cases) = study(
        r#"study = "sweep"
name = "s-{material}-{load.mass}kg-r{effective_radius}-{speed_kmph}"
[axes]
"disc.material" = ["cast_iron", "stainless_steel"]
load.speed_kmph = [40, 50.0, 60.5]
[[zip]]
"load.mass" = [191.0, 261.0]
"load.rear_load_fraction" = [0.6283, 0.7145]
"pad.effective_radius" = [0.055, 0.084]
[labels]
"disc.material" = ["ci", "ss"]
"pad.effective_radius" = ["55", "84"]
"#,
    )
    .unwrap();
    assert_eq!((st.len(), cases.len()), (12, 12));
    let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names[..3],
        [
            "s-ci-191kg-r55-40",
            "s-ci-261kg-r84-40",
            "s-ci-191kg-r55-50"
        ]
    );
    assert_eq!(names[11], "s-ss-261kg-r84-60.5");
    let mut expected = Vec::new();
    for m in ["cast_iron", "stainless_steel"] {
        for v in [40.0, 50.0, 60.5] {
            for (mass, c, r) in [(191.0, 0.6283, 0.055), (261.0, 0.7145, 0.084)] {
                expected.push((m, v, mass, c, r));
            }
        }
    }
    for (case, (m, v, mass, c, r)) in cases.iter().zip(expected) {
        let d = &case.doc;
        assert_eq!(at(d, "disc.material").as_str(), Some(m));
        let speed = at(d, "load.speed_kmph");
        assert_eq!(
            speed.as_float().or(speed.as_integer().map(|i| i as f64)),
            Some(v)
        );
        assert_eq!(at(d, "load.mass").as_float(), Some(mass));
        assert_eq!(at(d, "load.rear_load_fraction").as_float(), Some(c));
        assert_eq!(at(d, "pad.effective_radius").as_float(), Some(r));
        // untouched base values stay
        assert_eq!(at(d, "mesh.radial_elements").as_integer(), Some(8));
        assert_eq!(at(d, "name").as_str(), Some(case.name.as_str()));
        assert_eq!(case.values.len(), 5);
        let info = case.info(&st);
        assert_eq!(info.name, "sweep");
        assert_eq!(info.values["load.mass"], serde_json::json!(mass));
    }
}

/// Without a template the name is the study name and every value's label; a single case
/// is the study name alone.
#[test]
fn default_names() {
    let (_, cases) = study("study = \"one\"\n").unwrap();
    assert_eq!(cases.len(), 1);
    assert_eq!(cases[0].name, "one");
    let (_, cases) =
        study("study = \"d\"\n[axes]\ngeometry = [\"planar\", \"axisymmetric\"]\n").unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["d-planar", "d-axisymmetric"]);
}

/// An axis the model does not have is an error naming the study file, the axis and the
/// case; so is a value the schema refuses, and an axis of another load model.
#[test]
fn unknown_axes_and_bad_values_name_the_axis() {
    for (head, axis, what) in [
        (
            "[axes]\n\"disc.colour\" = [\"red\"]\n",
            "disc.colour",
            "unknown field",
        ),
        (
            "[axes]\n\"load.peak_flux\" = [1e6]\n",
            "load.peak_flux",
            "flux",
        ),
        (
            "[axes]\n\"sector.angle_deg\" = [30.0]\n",
            "sector",
            "unknown field",
        ),
        ("[axes]\n\"load.mass\" = [191.0, -5.0]\n", "load.mass", "-5"),
        (
            "[axes]\n\"disc.material\" = [\"unobtainium\"]\n",
            "disc.material",
            "unknown material",
        ),
    ] {
        let msg = err(&format!("study = \"s\"\n{head}"));
        assert!(
            msg.contains("sweep.study.toml")
                && msg.contains(&format!("axis `{axis}"))
                && msg.contains(what),
            "{head}: {msg}"
        );
        assert!(msg.contains("study case `s"), "{msg}");
    }
}

/// Malformed studies: each error names the key and what is allowed.
#[test]
fn malformed_studies_are_refused() {
    for (head, needle) in [
        ("", "`study`"),
        ("study = 3\n", "`study`"),
        ("study = \"a b\"\n", "`study`"),
        ("study = \"s\"\n[axes]\n\"load.mass\" = 191.0\n", "`axes.load.mass`: float is not a list"),
        ("study = \"s\"\n[axes]\n\"load.mass\" = []\n", "needs values"),
        ("study = \"s\"\n[[zip]]\n\"load.mass\" = [1.0, 2.0]\n\"pad.effective_radius\" = [0.05]\n", "`zip[0].pad.effective_radius`: 1 values"),
        ("study = \"s\"\n[axes]\n\"load.mass\" = [1.0]\n[[zip]]\n\"load.mass\" = [2.0]\n", "given twice"),
        ("study = \"s\"\n[axes]\nname = [\"a\"]\n", "cannot be an axis"),
        ("study = \"s\"\n[axes]\n\"load.mass\" = [191.0]\n[labels]\n\"load.mass\" = [\"a\", \"b\"]\n", "2 labels for 1 values"),
        ("study = \"s\"\n[labels]\ngeometry = [\"p\"]\n", "`labels.geometry`: `geometry` is not an axis"),
        ("study = \"s\"\nname = \"s-{nope}\"\n[axes]\ngeometry = [\"planar\"]\n", "`{nope}` names no axis"),
        ("study = \"s\"\nname = \"s-{geometry\"\n[axes]\ngeometry = [\"planar\"]\n", "without"),
        ("study = \"s\"\nname = \"s\"\n[axes]\ngeometry = [\"planar\", \"axisymmetric\"]\n", "gives `s` to two cases"),
        ("study = \"s\"\nname = \"s/{geometry}\"\n[axes]\ngeometry = [\"planar\"]\n", "1-100 characters"),
        ("study = \"s\"\nextra = 1\n", "unknown study key"),
        ("study = \"s\"\n[axes]\n\"disc.material.x\" = [1]\n", "`disc.material` is a string, not a table"),
        ("study = \"s\"\n[axes]\nstress = [{}, { enabled = true }]\n", "give them labels"),
    ] {
        let msg = err(head);
        assert!(msg.contains(needle), "{head}: {msg}");
    }
    let both = "study = \"s\"\n[axes]\n\"load.mass\" = [1.0]\n[axes.load]\nspeed_kmph = [2.0]\n";
    // nested tables and quoted dotted keys are the same axes
    let (st, _) = study(both).unwrap();
    assert_eq!(st.keys(), ["load.mass", "load.speed_kmph"]);
}

/// A `base` path is relative to the study file; a missing one names it.
#[test]
fn base_from_a_file() {
    let tmp = tempfile::tempdir().unwrap();
    let base = BASE.replace("[base.", "[").replace("[base]\n", "");
    std::fs::write(tmp.path().join("b.toml"), format!("name = \"b\"\n{base}")).unwrap();
    let file = tmp.path().join("s.study.toml");
    std::fs::write(
        &file,
        "study = \"s\"\nbase = \"b.toml\"\n[axes]\n\"load.mass\" = [191.0, 261.0]\n",
    )
    .unwrap();
    let (_, cases) = load(&file).unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[1].name, "s-261");
    std::fs::write(&file, "study = \"s\"\nbase = \"missing.toml\"\n").unwrap();
    let msg = load(&file).unwrap_err().to_string();
    assert!(
        msg.contains("`base`") && msg.contains("missing.toml"),
        "{msg}"
    );
}

/// `--set` values: TOML values, bare words as strings, anything else refused.
#[test]
fn set_arguments() {
    use toml::Value;
    assert_eq!(
        parse_set("load.mass=261").unwrap(),
        ("load.mass".into(), Value::Integer(261))
    );
    assert_eq!(
        parse_set("load.mass = 2.5e2").unwrap().1,
        Value::Float(250.0)
    );
    assert_eq!(
        parse_set("disc.material=\"stainless_steel\"").unwrap().1,
        Value::String("stainless_steel".into())
    );
    assert_eq!(
        parse_set("disc.material=stainless_steel").unwrap().1,
        Value::String("stainless_steel".into())
    );
    assert_eq!(
        parse_set("stress.enabled=true").unwrap().1,
        Value::Boolean(true)
    );
    assert!(parse_set("stress.times=[\"peak\", 1.5]")
        .unwrap()
        .1
        .is_array());
    for bad in ["load.mass", "=3", "a..b=1", "x=[1,", "x=1 2", "x=-bare"] {
        let msg = parse_set(bad).unwrap_err();
        assert!(msg.contains(&format!("`--set {bad}`")), "{bad}: {msg}");
    }
}

/// The shipped seed studies give the 72 thermal seed cases: 48 strip, 24 sector, every
/// name once, in the seed naming scheme.
#[test]
fn seed_studies_give_the_72_seed_cases() {
    let dir = crate::batch::seed_dir();
    let mut names = Vec::new();
    for (sub, n) in [("strip2d", 48), ("sector3d", 24)] {
        let cases = crate::batch::collect_all(&[dir.join(sub)]).unwrap();
        assert_eq!(cases.len(), n, "{sub}");
        names.extend(cases.iter().map(|c| c.name().unwrap()));
    }
    let mut unique = names.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), 72);
    let mut expected = Vec::new();
    for m in ["ci", "ss"] {
        for (mass, r) in [(191, 55), (191, 110), (261, 84), (261, 110)] {
            for v in [40, 50, 60] {
                for g in ["planar", "axi"] {
                    expected.push(format!("strip2d-{m}-{mass}kg-r{r}-{v}kmph-{g}"));
                }
                expected.push(format!("sector3d-{m}-{mass}kg-r{r}-{v}kmph"));
            }
        }
    }
    expected.sort();
    assert_eq!(unique, expected);
}
