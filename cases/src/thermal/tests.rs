//! Tests of the thermal schema (generated over the load models and sub-tables) and of the
//! NaN guard on a real summary.

use super::schema::{load_models, ThermalCase, ThermalKind};
use crate::{CaseContext, CaseError};

fn ctx() -> CaseContext {
    CaseContext {
        file: "case.toml".into(),
        out_dir: "out".into(),
    }
}

/// A minimal valid `[load]` body of each model.
fn load_body(model: &str) -> &'static str {
    match model {
        "vehicle" => "mass = 191.0\nspeed_kmph = 60.0\nrear_load_fraction = 0.6283\n",
        "flux" => "peak_flux = 1e5\nduration = 4.0\n",
        _ => "friction_coefficient = 0.4\npressure = 1e6\nomega0 = 50.0\nstop_time = 4.0\npad_angle_deg = 60.0\n",
    }
}

/// A small valid case of `model` with `extra` appended (tables allowed).
fn doc(model: &str, load: &str, top: &str, extra: &str) -> String {
    format!(
        "name = 't'\nmodel = '{model}'\n{top}\n[disc]\n[pad]\neffective_radius = 0.08\n[load]\n{load}\n{extra}"
    )
}

fn vehicle(model: &str, top: &str, extra: &str) -> String {
    doc(
        model,
        &format!("model = 'vehicle'\n{}", load_body("vehicle")),
        top,
        extra,
    )
}

fn parse(kind: ThermalKind, text: &str) -> Result<ThermalCase, CaseError> {
    let table = crate::parse::parse_toml(&ctx(), text)?;
    let case = ThermalCase::parse(&ctx(), kind, table)?;
    // a mesh case's disc dimensions come from its mesh file (resolved in setup_case)
    if kind != ThermalKind::Mesh {
        super::resolve::resolve(&ctx(), &case.common)?;
    }
    Ok(case)
}

fn input_error(r: Result<ThermalCase, CaseError>) -> (String, String) {
    match r {
        Err(CaseError::Input { key, reason, .. }) => (key, reason),
        Err(e) => panic!("expected an input error, got {e}"),
        Ok(_) => panic!("expected an input error, got Ok"),
    }
}

const KINDS: [(ThermalKind, &str); 2] = [
    (ThermalKind::Strip, "strip2d"),
    (ThermalKind::Sector, "sector3d"),
];

#[test]
fn every_load_model_parses() {
    for (kind, name) in KINDS {
        for (m, _) in load_models() {
            let text = doc(name, &format!("model = '{m}'\n{}", load_body(m)), "", "");
            parse(kind, &text).unwrap_or_else(|e| panic!("{name}/{m}: {e}"));
        }
    }
}

/// Every key of every load model, placed under every other load model, is refused with
/// a message naming the key and the model(s) it belongs to.
#[test]
fn keys_of_other_load_models_are_refused_by_name() {
    let models = load_models();
    let mut checked = 0;
    for (own, own_keys) in models {
        for (other, other_keys) in models {
            for key in other_keys.iter().filter(|k| !own_keys.contains(k)) {
                let load = format!("model = '{own}'\n{}{key} = 1.0\n", load_body(own));
                let (k, reason) =
                    input_error(parse(ThermalKind::Strip, &doc("strip2d", &load, "", "")));
                assert_eq!(k, format!("load.{key}"), "{own} + {other}.{key}: {reason}");
                assert!(
                    reason.contains(&format!("`load.{key}` belongs to load model"))
                        && reason.contains(&format!("`{other}`"))
                        && reason.contains(&format!("not `{own}`")),
                    "{own} + {other}.{key}: {reason}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 30, "{checked} foreign keys checked");
}

#[test]
fn unknown_top_level_key() {
    for (kind, name) in KINDS {
        let (k, reason) = input_error(parse(kind, &vehicle(name, "nmae = 'x'", "")));
        assert_eq!(k, "nmae", "{reason}");
        assert!(
            reason.contains("unknown field") && reason.contains("name"),
            "{reason}"
        );
    }
    // a table of the other thermal model
    let (k, _) = input_error(parse(
        ThermalKind::Strip,
        &vehicle("strip2d", "", "[compare]\n"),
    ));
    assert_eq!(k, "compare");
    let (k, _) = input_error(parse(
        ThermalKind::Sector,
        &vehicle("sector3d", "geometry = 'planar'", ""),
    ));
    assert_eq!(k, "geometry");
}

/// An unknown key in each sub-table is refused with its dotted key.
#[test]
fn unknown_key_in_each_sub_table() {
    let common = [
        "disc",
        "pad",
        "convection",
        "time",
        "mesh",
        "seed_check",
        "solver",
        "stress",
    ];
    for (kind, name) in KINDS {
        let own: &[&str] = match kind {
            ThermalKind::Strip => &[],
            ThermalKind::Sector => &["sector", "compare"],
            ThermalKind::Mesh => unreachable!("KINDS lists strip and sector"),
        };
        for table in common.iter().chain(own) {
            let text = vehicle(name, "", "")
                .replace(&format!("[{table}]\n"), &format!("[{table}]\nbogus = 1\n"));
            let text = if text.contains("bogus") {
                text
            } else {
                format!("{text}\n[{table}]\nbogus = 1\n")
            };
            let (k, reason) = input_error(parse(kind, &text));
            assert_eq!(k, format!("{table}.bogus"), "{name}: {reason}");
            assert!(reason.contains("unknown field `bogus`"), "{reason}");
        }
        let text = vehicle(
            name,
            "",
            "[[probe]]\nname = 'p'\nr = 0.08\nx = 0.0\nbogus = 1\n",
        );
        assert_eq!(input_error(parse(kind, &text)).0, "probe[0].bogus");
        let text = vehicle(name, "", "").replace("[load]\n", "[load]\nbogus = 1\n");
        assert_eq!(input_error(parse(kind, &text)).0, "load.bogus");
        let text = vehicle(
            name,
            "",
            "[[stress.constraints]]\nset = 'a'\ncomponent = 'x'\nbogus = 1\n",
        );
        assert_eq!(
            input_error(parse(kind, &text)).0,
            "stress.constraints[0].bogus"
        );
    }
}

/// A keyword typo lists the allowed values.
#[test]
fn enum_typos_list_the_allowed_values() {
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "geometry = 'planer'",
            "",
            "geometry",
            &["planar", "axisymmetric"],
        ),
        (
            "",
            "[time]\nscheme = 'bdf3'",
            "time.scheme",
            &["bdf2", "theta"],
        ),
        (
            "",
            "[time]\nend = 'stopp'",
            "time.end",
            &["\"stop\"", "seconds"],
        ),
        (
            "",
            "[solver]\nlinear = 'lu'",
            "solver.linear",
            &["auto", "cholesky", "pcg"],
        ),
        (
            "",
            "[stress]\nidealisation = 'shell'",
            "stress.idealisation",
            &["plane_stress", "plane_strain", "axisymmetric", "solid"],
        ),
        (
            "",
            "[stress]\ntimes = ['peak', 'end']",
            "stress.times[1]",
            &["\"peak\"", "\"stop\"", "\"all\""],
        ),
        (
            "",
            "[[stress.constraints]]\nset = 'a'\ncomponent = 'w'",
            "stress.constraints[0].component",
            &["radial", "axial", "z"],
        ),
    ];
    for (top, extra, key, allowed) in cases {
        let (k, reason) = input_error(parse(ThermalKind::Strip, &vehicle("strip2d", top, extra)));
        assert_eq!(&k, key, "{reason}");
        for a in *allowed {
            assert!(reason.contains(a), "{key}: `{a}` not in {reason}");
        }
    }
    let load: &[(&str, &str, &str)] = &[
        (
            "deceleration = 'rear'",
            "load.deceleration",
            "\"rear_wheel\"",
        ),
        ("k1 = 'wheels'", "load.k1", "\"wheel\""),
        ("partition = 'automatic'", "load.partition", "\"auto\""),
    ];
    for (line, key, allowed) in load {
        let text = vehicle("strip2d", "", "").replace("[load]\n", &format!("[load]\n{line}\n"));
        let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
        assert_eq!(&k, key, "{reason}");
        assert!(reason.contains(allowed), "{reason}");
    }
    let text = doc("strip2d", "model = 'vehicel'", "", "");
    let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
    assert!(
        k == "load.model" && reason.contains("\"vehicle\"") && reason.contains("\"pressure\""),
        "{reason}"
    );
}

#[test]
fn missing_and_mistyped_values_keep_their_key() {
    let text = vehicle("strip2d", "", "").replace("mass = 191.0\n", "");
    let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
    assert!(
        k == "load.mass" && reason.contains("missing"),
        "{k}: {reason}"
    );
    let text = vehicle("strip2d", "", "").replace(
        "[disc]\n",
        "[disc]\nmaterial = { base = 'cast_iron', densty = 7000.0 }\n",
    );
    let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
    assert!(
        k == "disc.material.densty" && reason.contains("unknown field `densty`"),
        "{k}: {reason}"
    );
    let text = vehicle("strip2d", "", "").replace(
        "[disc]\n",
        "[disc]\nmaterial = { base = 'cast_iron', density = 'heavy' }\n",
    );
    let (k, _) = input_error(parse(ThermalKind::Strip, &text));
    assert_eq!(k, "disc.material.density");
    let text = vehicle("strip2d", "", "").replace("[disc]\n", "[disc]\ninner_radius = 0.0\n");
    assert_eq!(
        input_error(parse(ThermalKind::Strip, &text)).0,
        "disc.inner_radius"
    );
}

/// Every shipped thermal seed case parses and resolves.
#[test]
fn seed_cases_parse() {
    let files = crate::batch::collect_all(&[crate::batch::seed_dir()]).unwrap();
    let mut n = 0;
    for f in files {
        let text = f.text().unwrap();
        let table = crate::parse::parse_toml(&ctx(), &text).unwrap();
        if let crate::ModelKind::Thermal(kind) = crate::ModelKind::of(&ctx(), &table).unwrap() {
            parse(kind, &text).unwrap_or_else(|e| panic!("{}: {e}", f.label()));
            n += 1;
        }
    }
    assert!(n >= 48, "{n} thermal seeds");
}

/// A NaN or ∞ in a real summary makes the writer refuse, naming the field, and leaves no
/// result directory behind.
#[test]
fn non_finite_summary_is_refused_and_nothing_is_committed() {
    let text = vehicle(
        "strip2d",
        "",
        "[mesh]\nradial_elements = 8\naxial_elements = 1\n[time]\nsteps = 4\noutput_every = 2\n",
    );
    let tmp = tempfile::tempdir().unwrap();
    type Poison = fn(&mut super::ThermalSummary);
    let poisons: [(&str, Poison); 3] = [
        ("energy.stored", |s| s.energy.stored = f64::NAN),
        ("probes[1].max", |s| s.probes[1].max = f64::INFINITY),
        ("max_temperature.value", |s| {
            s.max_temperature.value = f64::NAN
        }),
    ];
    for (field, poison) in poisons {
        let ctx = CaseContext {
            file: "case.toml".into(),
            out_dir: tmp.path().join("t"),
        };
        let setup = super::setup(&ctx, &text).unwrap();
        let result = super::run_thermal(&ctx, &setup).unwrap();
        let mut summary = super::ThermalSummary::new(&setup, &result, None, None, Vec::new());
        poison(&mut summary);
        let e = super::write::write_thermal(
            &ctx,
            &setup,
            &result,
            None,
            &summary,
            &crate::trace::Trace::of(&toml::Table::new()),
        )
        .unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, CaseError::Output { .. }), "{msg}");
        assert!(
            msg.contains(field) && msg.contains("summary.json"),
            "{field}: {msg}"
        );
        assert!(!ctx.out_dir.exists(), "{field}: output directory committed");
        let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
        assert!(left.is_empty(), "{field}: staging left behind: {left:?}");
    }
}

/// A case run end to end commits its directory, and `timing.total` (the whole case) is at
/// least the meshing plus the transient.
#[test]
fn run_case_commits_and_total_covers_the_stages() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("t.toml");
    let text = vehicle(
        "strip2d",
        "",
        "[mesh]\nradial_elements = 8\naxial_elements = 1\n[time]\nsteps = 4\noutput_every = 2\n",
    );
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("out");
    let o = crate::run_case(&file, &out).unwrap();
    assert_eq!(o.model, "strip2d");
    let names: Vec<&str> = o.metrics.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(names[..2], ["max_temperature", "max_temperature_time"]);
    assert!(names.contains(&"seed_delta_t_avg") && names.contains(&"balance_residual"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let t = &summary["timing"];
    let f = |k: &str| t[k].as_f64().unwrap();
    assert!(f("total") >= f("mesh") + f("solve"), "{t}");
}

/// Budgets checked at parse time, before anything is allocated or solved: strip element
/// count, output files, output bytes; each error names the key that drives it.
#[test]
fn budgets_are_refused_with_their_key() {
    let s = ThermalKind::Strip;
    for (extra, key, part) in [
        (
            "[mesh]\nradial_elements = 100000\naxial_elements = 100000\n",
            "mesh.radial_elements",
            "1000000",
        ),
        ("[mesh]\nradial_size = 1e-8\n", "mesh.radial_size", "1000000"),
        ("[mesh]\naxial_size = 1e-9\n", "mesh.axial_size", "1000000"),
        ("[time]\nsteps = 1000000\n", "time.output_every", "10000"),
        (
            "[time]\nsteps = 10000\noutput_every = 2\n[mesh]\nradial_elements = 2000\naxial_elements = 100\n",
            "time.output_every",
            "GB",
        ),
    ] {
        let (k, reason) = input_error(parse(s, &vehicle("strip2d", "", extra)));
        assert_eq!(k, key, "{extra}: {reason}");
        assert!(reason.contains(part), "{extra}: {reason}");
    }
    let (k, _) = input_error(parse(
        ThermalKind::Sector,
        &vehicle("sector3d", "", "[time]\nsteps = 1000000\n"),
    ));
    assert_eq!(k, "time.output_every");
    // at the limits: accepted
    parse(
        s,
        &vehicle(
            "strip2d",
            "",
            "[mesh]\nradial_elements = 1000\naxial_elements = 1000\n",
        ),
    )
    .unwrap();
    parse(s, &vehicle("strip2d", "", "[time]\nsteps = 99960\n")).unwrap();
}

/// Values that used to be accepted: NaN and ∞ anywhere, arrays where a table belongs
/// (empty or positional), zero or negative seed-check values, a 1e-6° sector.
#[test]
fn accepted_nonsense_is_refused() {
    let s = ThermalKind::Strip;
    let probe = "[[probe]]\nname = 'p'\nr = nan\nx = 0.0\n";
    let (k, reason) = input_error(parse(s, &vehicle("strip2d", "", probe)));
    assert_eq!(k, "probe[0].r", "{reason}");
    assert!(reason.contains("finite"), "{reason}");
    let (k, _) = input_error(parse(
        s,
        &vehicle("strip2d", "initial_temperature = inf", ""),
    ));
    assert_eq!(k, "initial_temperature");
    for (top, key) in [
        ("disc = []", "disc"),
        ("disc = [0.04, 0.125, 0.004]", "disc"),
        ("probe = [['p', 0.05, 0.0]]", "probe[0]"),
        ("time = [100]", "time"),
        (
            "stress = { enabled = true, constraints = [['mid_plane', 'axial']] }",
            "stress.constraints[0]",
        ),
    ] {
        let mut text = vehicle("strip2d", top, "");
        if key == "disc" {
            text = text.replacen("[disc]\n", "", 1);
        }
        let r =
            crate::parse::parse_toml(&ctx(), &text).and_then(|t| ThermalCase::parse(&ctx(), s, t));
        let (k, reason) = input_error(r);
        assert_eq!(k, key, "{top}: {reason}");
        assert!(reason.contains("table"), "{top}: {reason}");
    }
    for (extra, key) in [
        ("[seed_check]\nk1 = 0.0\n", "seed_check.k1"),
        ("[seed_check]\nthickness = -0.006\n", "seed_check.thickness"),
        ("[seed_check]\nthickness = 0.0\n", "seed_check.thickness"),
    ] {
        let (k, _) = input_error(parse(s, &vehicle("strip2d", "", extra)));
        assert_eq!(k, key, "{extra}");
    }
    let (k, reason) = input_error(parse(
        ThermalKind::Sector,
        &vehicle("sector3d", "", "[sector]\nangle_deg = 1e-6\n"),
    ));
    assert_eq!(k, "sector.angle_deg");
    assert!(reason.contains("[1, 360]"), "{reason}");
}

/// Case names are checked at parse time, naming `name` and the rule.
#[test]
fn bad_names_are_refused() {
    let long = "x".repeat(300);
    for name in [".", "..", "a/b", "summary.csv", "x y", long.as_str()] {
        let text = vehicle("strip2d", "", "").replace("name = 't'", &format!("name = '{name}'"));
        let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
        assert_eq!(k, "name", "{name}");
        assert!(reason.contains("1-100"), "{reason}");
    }
}

/// `solver.linear = "auto"` takes Cholesky when its factor fits the limit and reports the
/// factor from the symbolic analysis; an explicit `auto_cholesky_limit` below the dofs
/// sends the run to multigrid CG, reported with its coarse level; it and Jacobi-PCG give
/// the Cholesky temperatures to the CG tolerance.
#[test]
fn auto_choice_is_reported_with_the_factor_size() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |extra: &str, name: &str| -> serde_json::Value {
        let file = tmp.path().join(format!("{name}.toml"));
        let text = vehicle(
            "strip2d",
            "",
            &format!(
                "[mesh]\nradial_elements = 12\naxial_elements = 2\n[time]\nsteps = 6\n\
                 output_every = 6\n{extra}"
            ),
        )
        .replace("name = 't'", &format!("name = '{name}'"));
        std::fs::write(&file, text).unwrap();
        let out = tmp.path().join(name);
        crate::run_case(&file, &out).unwrap();
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    };
    let auto = run("", "auto");
    let c = &auto["linear_choice"];
    assert_eq!(c["requested"], "auto", "{c}");
    assert_eq!(c["method"], "cholesky", "{c}");
    assert_eq!(auto["linear_solver"], "cholesky");
    assert!(c["reason"].as_str().unwrap().contains("fits"), "{c}");
    let dofs = auto["dofs"].as_u64().unwrap();
    assert_eq!(c["dofs"].as_u64(), Some(dofs));
    // L holds at least the lower triangle of A: (nnz + n) / 2 values
    let (values, nnz) = (
        c["factor_values"].as_u64().unwrap(),
        c["matrix_nnz"].as_u64().unwrap(),
    );
    assert!(2 * values >= nnz + dofs, "{c}");
    assert!(c["factor_bytes"].as_u64().unwrap() >= 8 * values, "{c}");
    assert!(
        c["cholesky_bytes_per_step"].as_u64().unwrap() >= 16 * values,
        "{c}"
    );

    let capped = run("[solver]\nauto_cholesky_limit = 10\n", "capped");
    let c = &capped["linear_choice"];
    assert_eq!(c["method"], "pcg-two-level", "{c}");
    assert!(
        c["reason"]
            .as_str()
            .unwrap()
            .contains("auto_cholesky_limit"),
        "{c}"
    );
    assert!(c["factor_values"].is_null(), "{c}");
    // the coarse level is the Quad8 cells' corner field: fewer dofs, a factor of its own
    let coarse = c["coarse_dofs"].as_u64().unwrap();
    assert!(coarse > 0 && 2 * coarse < dofs, "{c}");
    assert!(c["coarse_factor_values"].as_u64().unwrap() > 0, "{c}");
    assert!(c["multigrid_peak_bytes"].as_u64().unwrap() > 0, "{c}");
    assert!(c["iterations_per_solve"].as_f64().unwrap() >= 1.0, "{c}");
    let jacobi = run("[solver]\nlinear = \"pcg\"\n", "jacobi");
    assert_eq!(jacobi["linear_choice"]["method"], "pcg-jacobi");
    assert!(jacobi["linear_choice"]["coarse_dofs"].is_null());
    let a = auto["max_temperature"]["value"].as_f64().unwrap();
    for other in [&capped, &jacobi] {
        let p = other["max_temperature"]["value"].as_f64().unwrap();
        assert!(((a - p) / a).abs() < 1e-9, "{a} vs {p}");
    }
}

/// The "auto" rule on the factor of the 1.08 M-dof vented sector (sizes from its
/// symbolic analysis): without a memory limit the f64 factor (fewer bytes per step);
/// with a limit between the two estimated peaks the f32 factor; below both, multigrid CG. The
/// peaks are the sums of docs/physics.md#linear-solver-choice, checked here by hand.
#[test]
fn auto_rule_weighs_memory_and_time() {
    use super::analysis::{auto_method, AutoMethod};
    let size = solver::linsolve::FactorSize {
        dofs: 1_082_603,
        matrix_values: 50_500_000,
        values: 351_600_000,
        row_indices: 10_000_000,
        workspace_bytes: 830_000_000,
        flops: 0.0,
    };
    // the upper triangle and diagonal stored: (50.5 M + n) / 2 entries, 28 B each
    // (pattern 4, C, K, A 8 each), 24 n-vectors, and the rest of the run: 20 MB and
    // 40 n-vectors
    let upper = ((50_500_000 + 1_082_603) / 2) as f64;
    let common = 28.0 * upper + 192.0 * 1_082_603.0 + 20e6 + 320.0 * 1_082_603.0;
    let peak64 = common + 8.0 * 351.6e6 + 830e6;
    let peak32 = common + 4.0 * upper + 4.0 * 351.6e6 + 415e6;
    assert!((size.peak_bytes(false) as f64 - peak64).abs() < 1e3);
    assert!((size.peak_bytes(true) as f64 - peak32).abs() < 1e3);
    let scheme = solver::transient::Scheme::Bdf2;
    let (m, reason) = auto_method(&size, scheme, None, 0);
    assert_eq!(m, AutoMethod::Cholesky, "{reason}");
    let between = ((peak64 + peak32) / 2.0) as u64;
    let (m, reason) = auto_method(&size, scheme, Some(between), 0);
    assert_eq!(m, AutoMethod::CholeskyF32, "{reason}");
    assert!(reason.contains("where the f64 factor does not"), "{reason}");
    let (m, reason) = auto_method(&size, scheme, Some((peak32 * 0.9) as u64), 0);
    assert_eq!(m, AutoMethod::Multigrid, "{reason}");
    assert!(reason.contains("neither factor fits"), "{reason}");
}

/// "auto" under a memory limit between multigrid CG's estimated peak and the f32
/// factor's takes multigrid CG; under one below multigrid CG's peak the estimate
/// refuses the run before anything is assembled, naming `solver.memory_limit_gb` and
/// the smallest estimate.
#[test]
fn memory_limit_below_every_solver_is_refused() {
    use super::analysis::{auto_method, multigrid_peak_bytes, AutoMethod};
    use super::resolve::LinearChoice;
    let text = vehicle("sector3d", "", "[sector]\nholes = []\n");
    let mut setup = super::setup(&ctx(), &text).unwrap();
    let (_, mut analysis) = super::estimate::estimate_and_analysis(&ctx(), &setup).unwrap();
    let size = analysis.cholesky.analyse(&analysis.pattern).unwrap();
    let map = solver::pmg::CoarseMap::from_mesh(&setup.mesh).unwrap();
    let coarse = solver::pmg::TwoLevel::new(map).analyse().unwrap();
    // the projection basis of the default 16 solutions
    let basis = 16 * 8 * size.dofs as u64;
    let mg = multigrid_peak_bytes(size.dofs, size.matrix_values, &coarse, basis);
    let f32 = size.f32_peak_bytes(basis);
    assert!(mg < f32 && f32 < size.peak_bytes(false), "{mg} {f32}");
    let scheme = setup.inputs.scheme;
    let mut limit = |bytes: u64| {
        setup.linear = LinearChoice::Auto {
            cg: super::resolve::CgSettings {
                tolerance: 1e-12,
                projection: 16,
            },
            dof_cap: None,
            memory_limit: Some(bytes),
        };
        super::estimate::estimate(&ctx(), &setup)
    };
    let between = (mg + f32) / 2;
    limit(between).unwrap();
    let (m, reason) = auto_method(&size, scheme, Some(between), basis);
    assert_eq!(m, AutoMethod::Multigrid, "{reason}");
    match limit(mg / 2) {
        Err(CaseError::Input { key, reason, .. }) => {
            assert_eq!(key, "solver.memory_limit_gb", "{reason}");
            assert!(reason.contains("multigrid CG"), "{reason}");
        }
        other => panic!("expected the memory limit refused, got {other:?}"),
    }
}

/// `stress.linear = "auto"` weighs `solver.memory_limit_gb` too: the estimate takes the
/// elastic Cholesky without a limit, multigrid CG under a limit between the two stress
/// passes' estimated peaks, and refuses a limit below even multigrid's, naming the key;
/// an explicit `stress.linear = "cholesky"` over the limit is refused with the hint.
#[test]
fn memory_limit_decides_the_stress_solver() {
    use super::resolve::LinearChoice;
    let estimate = |stress: &str, limit: Option<f64>| {
        let text = vehicle(
            "sector3d",
            "",
            &format!(
                "[sector]\nholes = []\n[stress]\nenabled = true\ntimes = [\"stop\"]\n{stress}"
            ),
        );
        let mut setup = super::setup(&ctx(), &text).unwrap();
        setup.linear = LinearChoice::Auto {
            cg: super::resolve::CgSettings {
                tolerance: 1e-12,
                projection: 16,
            },
            dof_cap: None,
            memory_limit: limit.map(|b| b as u64),
        };
        super::estimate::estimate(&ctx(), &setup)
    };
    let peak = |stress: &str| {
        let st = estimate(stress, None).unwrap().stress.unwrap();
        (st.solver, st.memory_bytes)
    };
    let (auto, _) = peak("");
    let (chol_name, chol) = peak("linear = \"cholesky\"");
    let (mg_name, mg) = peak("linear = \"multigrid\"");
    assert_eq!(
        (auto, chol_name, mg_name),
        ("cholesky", "cholesky", "multigrid")
    );
    assert!(mg < 0.7 * chol, "{mg} {chol}");
    // the thermal solvers fit far below the stress pass on the 3-dof elastic system
    let between = (mg + chol) / 2.0;
    let st = estimate("", Some(between)).unwrap().stress.unwrap();
    assert_eq!(st.solver, "multigrid");
    assert_eq!(st.memory_bytes, mg);
    for (stress, limit, hint) in [
        ("", 0.9 * mg, false),
        ("linear = \"cholesky\"", between, true),
    ] {
        match estimate(stress, Some(limit)) {
            Err(CaseError::Input { key, reason, .. }) => {
                assert_eq!(key, "solver.memory_limit_gb", "{reason}");
                assert!(reason.contains("stress pass"), "{reason}");
                assert_eq!(reason.contains("stress.linear"), hint, "{reason}");
            }
            other => panic!("expected the memory limit refused, got {other:?}"),
        }
    }
}

/// `solver.memory_limit_gb` outside [0.01, 1e4] GB is refused naming the key, and so
/// are it and `solver.auto_cholesky_limit` beside a solver named outright (they steer
/// "auto" only), and `solver.pcg_tolerance` and `solver.projection` with "cholesky"
/// (no CG); before, they were ignored. `solver.projection` above 64 is refused too.
#[test]
fn memory_limit_out_of_range_is_refused() {
    let text = vehicle("strip2d", "", "[solver]\nmemory_limit_gb = 0.001\n");
    let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
    assert_eq!(k, "solver.memory_limit_gb", "{reason}");
    for (linear, extra, key) in [
        (
            "cholesky",
            "memory_limit_gb = 2.0",
            "solver.memory_limit_gb",
        ),
        (
            "multigrid",
            "auto_cholesky_limit = 10",
            "solver.auto_cholesky_limit",
        ),
        ("cholesky", "pcg_tolerance = 1e-10", "solver.pcg_tolerance"),
        ("cholesky", "projection = 8", "solver.projection"),
    ] {
        let text = vehicle(
            "strip2d",
            "",
            &format!("[solver]\nlinear = \"{linear}\"\n{extra}\n"),
        );
        let (k, reason) = input_error(parse(ThermalKind::Strip, &text));
        assert_eq!(k, key, "{reason}");
        assert!(reason.contains("only"), "{reason}");
    }
    for linear in ["auto", "cholesky_f32", "multigrid", "pcg"] {
        let text = vehicle(
            "strip2d",
            "",
            &format!("[solver]\nlinear = \"{linear}\"\npcg_tolerance = 1e-10\nprojection = 0\n"),
        );
        parse(ThermalKind::Strip, &text).unwrap();
    }
    // the projection basis: 0 to 64 solutions; a negative count is a type error
    for (value, ok) in [("64", true), ("65", false), ("-1", false), ("2.5", false)] {
        let text = vehicle(
            "strip2d",
            "",
            &format!("[solver]\nlinear = \"multigrid\"\nprojection = {value}\n"),
        );
        match parse(ThermalKind::Strip, &text) {
            Ok(_) => assert!(ok, "projection = {value} accepted"),
            Err(e) => {
                assert!(!ok, "projection = {value}: {e}");
                assert!(e.to_string().contains("projection"), "{e}");
            }
        }
    }
    let text = vehicle(
        "strip2d",
        "",
        "[solver]\nlinear = \"auto\"\nmemory_limit_gb = 2.0\nauto_cholesky_limit = 10\n",
    );
    parse(ThermalKind::Strip, &text).unwrap();
}

/// Fuzzing findings: each was accepted and failed late without a key.
/// - `disc.half_thickness = 3e-303` (strip and sector): "analysis failed: element 0 is
///   inverted or degenerate" from the assembly; now refused after meshing by the element
///   aspect ratio, naming `disc.half_thickness`.
/// - `[stress] times = []`: solved the whole transient, then failed writing an empty
///   `stress.pvd`; now refused before the solve, naming `stress.times`.
#[test]
fn fuzz_findings_are_refused_with_their_key() {
    let setup_err = |text: &str| match super::setup(&ctx(), text) {
        Err(CaseError::Input { key, reason, .. }) => (key, reason),
        Err(e) => panic!("expected an input error, got {e}"),
        Ok(_) => panic!("expected an input error, got Ok"),
    };
    // (and 3e-12: aspect 1e9, "system matrix is singular" from the Cholesky factorisation)
    for (model, extra, h) in [
        ("strip2d", "", "3e-303"),
        ("sector3d", "[sector]\nholes = []\n", "3e-303"),
        ("strip2d", "", "3e-12"),
    ] {
        let text = vehicle(model, "", extra).replacen(
            "[disc]\n",
            &format!("[disc]\nhalf_thickness = {h}\n"),
            1,
        );
        let (k, reason) = setup_err(&text);
        assert_eq!(k, "disc.half_thickness", "{model} {h}: {reason}");
        assert!(reason.contains("aspect ratio"), "{reason}");
    }
    // a thin but resolvable disc still meshes (the sanity checks judge its result)
    let thin =
        vehicle("strip2d", "", "").replacen("[disc]\n", "[disc]\nhalf_thickness = 1e-9\n", 1);
    super::setup(&ctx(), &thin).unwrap();

    // - `load.rear_load_fraction = 7.145e-301`: a stop of ~1e300 s, solved, then refused
    //   when writing (heat_in_exact = -inf in summary.json); now refused by the derived
    //   deceleration's range.
    let tiny_c = vehicle("strip2d", "", "").replacen("0.6283", "7.145e-301", 1);
    let (k, reason) = input_error(parse(ThermalKind::Strip, &tiny_c));
    assert_eq!(k, "load.rear_load_fraction", "{reason}");
    assert!(reason.contains("[0.001, 100]"), "{reason}");

    let text = vehicle("strip2d", "", "[stress]\nenabled = true\ntimes = []\n");
    let setup = super::setup(&ctx(), &text).unwrap();
    match super::stress::prepare(&ctx(), &setup) {
        Err(CaseError::Input { key, reason, .. }) => {
            assert_eq!(key, "stress.times", "{reason}");
            assert!(reason.contains("at least one"), "{reason}");
        }
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("empty stress.times accepted"),
    }
}
