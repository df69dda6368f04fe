//! Property tests of the case parsers: arbitrary TOML text, and arbitrary values (or a
//! deleted key) at every key of a valid seed table, never panic; they parse or give an
//! error naming a key (or, for TOML syntax, the line and column). The stages run are the
//! ones before any analysis: parsing, resolving and (for the cheap strip) meshing and the
//! estimate; for dynamics parsing and building the model.

use crate::dynamics::{bounce_pitch, frame2d};
use crate::{thermal, CaseContext, CaseError, ModelKind};
use proptest::prelude::*;

fn ctx() -> CaseContext {
    CaseContext {
        file: "case.toml".into(),
        out_dir: "out".into(),
    }
}

/// One step of a path into a TOML document.
#[derive(Clone, Debug)]
enum Seg {
    Key(String),
    Index(usize),
}

/// Every path to a value inside `v` (not `v` itself).
fn paths(v: &toml::Value, prefix: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                prefix.push(Seg::Key(k.clone()));
                out.push(prefix.clone());
                paths(x, prefix, out);
                prefix.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                prefix.push(Seg::Index(i));
                out.push(prefix.clone());
                paths(x, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

/// Replace (`Some`) or delete (`None`) the value at `path`.
fn edit(doc: &mut toml::Value, path: &[Seg], new: Option<toml::Value>) {
    let (last, parents) = path.split_last().expect("non-empty path");
    let mut v = doc;
    for s in parents {
        v = match (s, v) {
            (Seg::Key(k), toml::Value::Table(t)) => t.get_mut(k).expect("path exists"),
            (Seg::Index(i), toml::Value::Array(a)) => &mut a[*i],
            _ => unreachable!("paths() follows the document"),
        };
    }
    match (last, v, new) {
        (Seg::Key(k), toml::Value::Table(t), Some(x)) => {
            t.insert(k.clone(), x);
        }
        (Seg::Key(k), toml::Value::Table(t), None) => {
            t.remove(k);
        }
        (Seg::Index(i), toml::Value::Array(a), Some(x)) => a[*i] = x,
        (Seg::Index(i), toml::Value::Array(a), None) => {
            a.remove(*i);
        }
        _ => unreachable!("paths() follows the document"),
    }
}

/// Scalars of every TOML type, extremes included (NaN and ±∞ among the floats).
fn scalar() -> impl Strategy<Value = toml::Value> {
    prop_oneof![
        any::<bool>().prop_map(toml::Value::Boolean),
        any::<i64>().prop_map(toml::Value::Integer),
        (-3i64..1_000_001).prop_map(toml::Value::Integer),
        any::<f64>().prop_map(toml::Value::Float),
        prop::sample::select(vec![
            0.0,
            -0.0,
            -1.0,
            1e-308,
            5e-324,
            1e308,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-9,
            1e9
        ])
        .prop_map(toml::Value::Float),
        "\\PC{0,12}".prop_map(toml::Value::String),
        prop::sample::select(vec![
            "auto", "stop", "peak", "all", "wheel", "ALL", "pad", ""
        ])
        .prop_map(|s| toml::Value::String(s.into())),
    ]
}

/// Any TOML value a few levels deep.
fn value() -> impl Strategy<Value = toml::Value> {
    scalar().prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(toml::Value::Array),
            prop::collection::btree_map("[a-z_]{1,8}", inner, 0..3)
                .prop_map(|m| toml::Value::Table(m.into_iter().collect())),
        ]
    })
}

/// The checks of a document before any analysis.
fn check(doc: toml::Table) -> Result<(), CaseError> {
    let ctx = ctx();
    match ModelKind::of(&ctx, &doc)? {
        ModelKind::Thermal(kind) => {
            let case = thermal::ThermalCase::parse(&ctx, kind, doc)?;
            match &case.model {
                thermal::schema::ModelSpec::Strip { .. } => {
                    let setup = thermal::setup_case(&ctx, &case)?;
                    thermal::estimate::estimate(&ctx, &setup)?;
                }
                _ => {
                    thermal::resolve::resolve(&ctx, &case.common)?;
                }
            }
        }
        ModelKind::Frame2d => {
            let case = frame2d::parse_frame2d(&ctx, doc)?;
            frame2d::build_frame_model(&ctx, &case)?;
        }
        ModelKind::BouncePitch => {
            let case = bounce_pitch::parse_bounce_pitch(&ctx, doc)?;
            bounce_pitch::build_bp_model(&ctx, &case)?;
        }
    }
    Ok(())
}

/// An error must name a key (non-empty, in backticks in the message) or the position
/// of a syntax error.
fn names_a_key(e: &CaseError) -> Result<(), String> {
    let msg = e.to_string();
    match e {
        CaseError::Input { key, .. } if !key.is_empty() && msg.contains(&format!("`{key}`")) => {
            Ok(())
        }
        CaseError::Syntax { line, column, .. } if *line >= 1 && *column >= 1 => Ok(()),
        _ => Err(msg),
    }
}

const SEEDS: [&str; 4] = [
    "strip2d/strip2d-ci-261kg-r84-60kmph-axi.toml",
    "sector3d/sector3d-ci-261kg-r84-60kmph.toml",
    "dynamics/motorcycle_vbf_191kg_curb.toml",
    "dynamics/motorcycle_vbf_191kg_curb_ode.toml",
];

fn seed_doc(i: usize) -> toml::Value {
    // a seed case file, or a case of a seed study
    let text = crate::batch::seed_text(SEEDS[i]);
    toml::Value::Table(text.parse().expect("seed case is TOML"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Arbitrary text, and text cut from a seed with arbitrary bytes spliced in.
    #[test]
    fn arbitrary_text_never_panics(
        text in "\\PC{0,200}",
        cut in 0usize..4000,
        junk in "[\\[\\]={}\"'.,=a-z0-9 \\n#-]{0,40}",
        seed in 0usize..4,
    ) {
        for t in [text, {
            let s = crate::batch::seed_text(SEEDS[seed]);
            let mut at = cut.min(s.len());
            while !s.is_char_boundary(at) { at -= 1; }
            format!("{}{junk}{}", &s[..at], &s[at..])
        }] {
            match crate::parse::parse_toml(&ctx(), &t) {
                Ok(doc) => if let Err(e) = check(doc) { names_a_key(&e).map_err(TestCaseError::fail)? },
                Err(e) => names_a_key(&e).map_err(TestCaseError::fail)?,
            }
        }
    }

    /// A seed with an arbitrary value at (or without) one of its keys.
    #[test]
    fn any_value_at_any_key_parses_or_names_a_key(
        seed in 0usize..4,
        pick in any::<prop::sample::Index>(),
        new in prop::option::weighted(0.85, value()),
    ) {
        let mut doc = seed_doc(seed);
        let mut all = Vec::new();
        paths(&doc, &mut Vec::new(), &mut all);
        let path = pick.get(&all).clone();
        edit(&mut doc, &path, new);
        let toml::Value::Table(t) = doc else { unreachable!() };
        if let Err(e) = check(t) {
            names_a_key(&e).map_err(TestCaseError::fail)?;
        }
    }
}

/// The unmodified seeds pass the checks (so the properties above test the edits).
#[test]
fn seeds_pass_the_checks() {
    for (i, name) in SEEDS.iter().enumerate() {
        let toml::Value::Table(t) = seed_doc(i) else {
            unreachable!()
        };
        check(t).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
