//! Bad dynamics inputs give clear errors (file + key + reason/range), never a panic:
//! unknown node ids, zero/negative mass or stiffness, an unconstrained (singular) model,
//! master DOFs that don't exist or are constrained, load steps not increasing in time,
//! unknown keys, bad DOF names, derived loads without their table, bad bounce–pitch bodies.

use cases::dynamics::{run_bounce_pitch, run_frame2d};
use validation::dynamics_ref::ctx;

const GOOD: &str = r#"
name = "f"
model = "frame2d"
nodes = [{ id = 1, x = 0.0, y = 0.0 }, { id = 2, x = 0.0, y = 1.0 }]
elements = [
  { id = 1, type = "spring_damper", nodes = [1, 2], action = "UY", stiffness = 100.0, damping = 1.0 },
  { id = 2, type = "mass", node = 2, mass = 1.0 },
]
constraints = [{ node = 1, dofs = ["ALL"] }, { node = 2, dofs = ["UX", "ROTZ"] }]
[[load_steps]]
end_time = 1.0
time_step = 0.01
loads = [{ node = 2, dof = "UY", value = 1.0 }]
[[load_steps]]
end_time = 2.0
time_step = 0.01
[transient]
method = "both"
masters = [{ node = 2, dof = "UY" }]
frame_every = 0
"#;

const BP: &str = r#"
name = "b"
model = "bounce_pitch"
[body]
mass = 100.0
inertia = 50.0
[[supports]]
name = "front"
x = -1.0
stiffness = 1000.0
[[supports]]
name = "rear"
x = 1.0
stiffness = 1000.0
[[load_steps]]
end_time = 1.0
time_step = 0.01
pitch_moment = 10.0
"#;

fn frame_err(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    match run_frame2d(&ctx(dir.path(), "bad"), text.parse().unwrap()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn bp_err(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    match run_bounce_pitch(&ctx(dir.path(), "bad"), text.parse().unwrap()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn expect(msg: &str, parts: &[&str]) {
    eprintln!("{msg}");
    assert!(msg.contains("bad.toml"), "no file in: {msg}");
    for p in parts {
        assert!(msg.contains(p), "`{p}` missing in: {msg}");
    }
}

#[test]
fn good_cases_run() {
    let dir = tempfile::tempdir().unwrap();
    run_frame2d(&ctx(dir.path(), "f"), GOOD.parse().unwrap()).unwrap();
    run_bounce_pitch(&ctx(dir.path(), "b"), BP.parse().unwrap()).unwrap();
}

#[test]
fn frame_errors() {
    expect(
        &frame_err(&GOOD.replace("nodes = [1, 2], action", "nodes = [1, 9], action")),
        &["elements[0].nodes", "node 9", "does not exist"],
    );
    expect(
        &frame_err(&GOOD.replace("mass = 1.0", "mass = 0.0")),
        &["elements[1].mass", "element 2", "> 0"],
    );
    expect(
        &frame_err(&GOOD.replace("stiffness = 100.0", "stiffness = -5.0")),
        &["elements[0].stiffness", "element 1", "> 0"],
    );
    expect(
        &frame_err(&GOOD.replace(", { node = 2, dofs = [\"UX\", \"ROTZ\"] }", "")),
        &["constraints", "singular", "UX of node 2"],
    );
    expect(
        &frame_err(&GOOD.replace(
            "masters = [{ node = 2, dof = \"UY\" }]",
            "masters = [{ node = 7, dof = \"UY\" }]",
        )),
        &["transient.masters[0]", "node 7"],
    );
    expect(
        &frame_err(&GOOD.replace(
            "masters = [{ node = 2, dof = \"UY\" }]",
            "masters = [{ node = 2, dof = \"UX\" }]",
        )),
        &["transient.masters[0]", "UX of node 2", "constrained"],
    );
    expect(
        &frame_err(&GOOD.replace("masters = [{ node = 2, dof = \"UY\" }]", "masters = []")),
        &["transient.masters", "needs master DOFs"],
    );
    expect(
        &frame_err(&GOOD.replace("end_time = 2.0", "end_time = 0.5")),
        &["load_steps[1]", "greater than the previous end time"],
    );
    expect(
        &frame_err(&GOOD.replace("time_step = 0.01\nloads", "time_step = 0.0\nloads")),
        &["load_steps[0]", "time step", "> 0"],
    );
    expect(
        &frame_err(&GOOD.replace("frame_every = 0", "frame_every = 0\nspeed = 3")),
        &["transient", "speed"],
    );
    expect(
        &frame_err(&GOOD.replace("dofs = [\"UX\", \"ROTZ\"]", "dofs = [\"UX\", \"RZ\"]")),
        &["constraints[1].dofs[1]", "RZ", "UX"],
    );
    expect(
        &frame_err(&GOOD.replace("value = 1.0", "value = \"pitch_moment\"")),
        &["load_steps[0].loads[0].value", "pitch_moment", "[braking]"],
    );
    expect(
        &frame_err(&GOOD.replace("dof = \"UY\", value", "dof = \"UX\", value")),
        &["load_steps[0].loads[0]", "constrained"],
    );
    expect(
        &frame_err(&GOOD.replace(
            "model = \"frame2d\"",
            "model = \"frame2d\"\ngravity = -9.81",
        )),
        &["gravity", "[0, 100]"],
    );
    expect(
        &frame_err(&GOOD.replace("integrator", "x").replace(
            "frame_every = 0",
            "frame_every = 0\nintegrator = \"custom\"\ngamma = 0.4\nbeta = 0.25",
        )),
        &["transient.gamma", "[0.5, 1]"],
    );
    expect(&frame_err(&format!("{GOOD}\n[[outputs]]\nname = \"q\"\nkind = \"element\"\nelement = 1\ncomponent = \"moment\"\n")), &["outputs[0].component", "force"]);
    expect(
        &frame_err(&format!(
            "{GOOD}\n[[outputs]]\nname = \"r\"\nkind = \"reaction\"\nnode = 2\ndof = \"UY\"\n"
        )),
        &["outputs[0].dof", "not constrained"],
    );
    expect(
        &frame_err(&GOOD.replace(
            "{ id = 2, x = 0.0, y = 1.0 }",
            "{ id = 1, x = 0.0, y = 1.0 }",
        )),
        &["nodes", "node 1", "twice"],
    );
    expect(
        &frame_err(&GOOD.replace(
            "type = \"spring_damper\", nodes = [1, 2], action = \"UY\"",
            "type = \"spring_damper\", nodes = [1, 2], action = \"UZ\"",
        )),
        &["elements[0].action", "UZ"],
    );
    expect(
        &frame_err(
            &GOOD
                .replace("[[load_steps]]", "[[load_steps]]\nend_tme = 1.0\n")
                .replacen("end_time = 1.0\n", "", 1),
        ),
        &["load_steps[0]", "end_tme"],
    );
}

#[test]
fn bounce_pitch_errors() {
    expect(
        &bp_err(&BP.replace("mass = 100.0", "mass = 0.0")),
        &["body.mass", "[0.001, 1000000]"],
    );
    // fuzz findings: a body of 1e-308 kg reached the ODE solver's Cholesky ("mass matrix
    // not positive definite", no key); a moment of 1.8e308 N m overflowed the states to
    // -inf, refused only when history.csv was written
    expect(
        &bp_err(&BP.replace("mass = 100.0", "mass = 1e-308")),
        &["body.mass", "1e-308 kg", "[0.001, 1000000]"],
    );
    expect(
        &bp_err(&BP.replace(
            "pitch_moment = 10.0",
            "pitch_moment = 1.7976931348623157e308",
        )),
        &[
            "load_steps[0].pitch_moment",
            "[-1000000000000, 1000000000000]",
        ],
    );
    expect(
        &bp_err(&BP.replace(
            "stiffness = 1000.0\n[[supports]]",
            "stiffness = -1.0\n[[supports]]",
        )),
        &["supports[0].stiffness", "range"],
    );
    expect(
        &bp_err(&BP.replace("x = 1.0", "x = -1.0")),
        &["supports", "pitch"],
    );
    expect(
        &bp_err(&BP.replace("end_time = 1.0", "end_time = 0.0")),
        &["load_steps[0]", "greater"],
    );
    expect(
        &bp_err(&BP.replace("pitch_moment = 10.0", "pitch_moment = \"pitch_moment\"")),
        &["load_steps[0].pitch_moment", "[braking]"],
    );
    expect(
        &bp_err(&BP.replace("name = \"rear\"", "name = \"front\"")),
        &["supports[1].name", "twice"],
    );
    expect(
        &bp_err(&BP.replace("model = \"bounce_pitch\"", "model = \"frame2d\"")),
        &["model", "bounce_pitch"],
    );
    expect(
        &bp_err(&format!(
            "{BP}\n[braking]\nsystem = \"vbf\"\nmass = 100.0\ncg_height = 0.6\n"
        )),
        &["braking.wheelbase", "required"],
    );
}

/// Type errors inside a tagged entry (`[[elements]]` by `type`, `[[outputs]]` by `kind`)
/// name the entry's own key, not just the entry.
#[test]
fn tagged_entries_keep_the_key() {
    expect(
        &frame_err(&GOOD.replace("mass = 1.0", "mass = \"heavy\"")),
        &["`elements[1].mass`", "invalid type"],
    );
    expect(
        &frame_err(&GOOD.replace("type = \"mass\"", "type = \"rod\"")),
        &["`elements[1].type`", "rod", "\"spring_damper\""],
    );
    expect(
        &frame_err(&GOOD.replace("type = \"mass\", ", "")),
        &["`elements[1]`", "missing field `type`"],
    );
    expect(
        &frame_err(&GOOD.replace("damping = 1.0", "damping = 1.0, dashpot = 2.0")),
        &["`elements[0].dashpot`", "unknown field"],
    );
    expect(
        &frame_err(&format!(
            "{GOOD}\n[[outputs]]\nname = \"u\"\nkind = \"dof\"\nnode = 2\ndof = \"UY\"\nscale = \"big\"\n"
        )),
        &["`outputs[0].scale`", "invalid type"],
    );
    expect(
        &frame_err(&format!(
            "{GOOD}\n[[outputs]]\nname = \"u\"\nkind = \"stress\"\n"
        )),
        &["`outputs[0].kind`", "stress", "\"reaction\""],
    );
}
