//! Budgets of dynamics cases, checked before anything is allocated: a time step or end
//! time that would make more than 2e6 steps, and a `frame_every` that would write more
//! than 10 000 files, are errors naming the key, the estimate and the limit (they used to
//! abort with `memory allocation of 6442450944 bytes failed`, or write a million files).

use cases::dynamics::{run_bounce_pitch, run_frame2d};
use validation::dynamics_ref::ctx;

const FRAME: &str = r#"
name = "f"
model = "frame2d"
nodes = [{ id = 1, x = 0.0, y = 0.0 }, { id = 2, x = 0.0, y = 1.0 }]
elements = [
  { id = 1, type = "spring_damper", nodes = [1, 2], action = "UY", stiffness = 100.0, damping = 1.0 },
  { id = 2, type = "mass", node = 2, mass = 1.0 },
]
constraints = [{ node = 1, dofs = ["ALL"] }, { node = 2, dofs = ["UX", "ROTZ"] }]
[[load_steps]]
end_time = END
time_step = DT
loads = [{ node = 2, dof = "UY", value = 1.0 }]
[transient]
frame_every = EVERY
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
end_time = END
time_step = DT
pitch_moment = 10.0
"#;

fn fill(t: &str, end: &str, dt: &str, every: &str) -> String {
    t.replace("END", end)
        .replace("DT", dt)
        .replace("EVERY", every)
}

fn frame(text: &str) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    run_frame2d(&ctx(dir.path(), "bad"), text.parse().unwrap())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn bp(text: &str) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    run_bounce_pitch(&ctx(dir.path(), "bad"), text.parse().unwrap())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn expect(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "`{p}` missing in: {msg}");
    }
}

#[test]
fn too_many_steps_are_refused_before_allocation() {
    for (end, dt) in [("1.0", "1e-9"), ("1e9", "0.01"), ("1e300", "1e-300")] {
        let msg = frame(&fill(FRAME, end, dt, "0")).unwrap_err();
        expect(
            &msg,
            &["bad.toml", "`load_steps[0].time_step`", "2000000", "e"],
        );
        let msg = bp(&fill(BP, end, dt, "")).unwrap_err();
        expect(&msg, &["bad.toml", "`load_steps[0].time_step`", "2000000"]);
    }
    // the limit itself is allowed (not run here: 2e6 steps take a while)
    assert!(
        cases::dynamics::common::count_steps(&[dynamics::LoadStep {
            end_time: 2.0,
            time_step: 1e-6,
            application: dynamics::Application::Stepped,
            values: vec![],
        }])
        .0 <= cases::dynamics::common::MAX_STEPS as f64
    );
}

#[test]
fn too_many_frame_files_are_refused() {
    let msg = frame(&fill(FRAME, "1.0", "1e-5", "1")).unwrap_err();
    expect(
        &msg,
        &["bad.toml", "`transient.frame_every`", "100001", "10000"],
    );
    // 1000 steps every step: 1001 frames, fine
    frame(&fill(FRAME, "1.0", "1e-3", "1")).unwrap();
}

/// Unphysical ranges found by fuzzing: a beam density of 1e308 kg/m³ (mode 1 at 9e-152 Hz)
/// and a road height of 1e6 m were accepted; now each is refused naming its key.
#[test]
fn beam_material_and_road_height_out_of_range_are_refused() {
    let beam = |density: &str, e: &str| {
        format!(
            r#"
name = "f"
model = "frame2d"
nodes = [{{ id = 1, x = 0.0, y = 0.0 }}, {{ id = 2, x = 1.0, y = 0.0 }}]
elements = [
  {{ id = 1, type = "beam", nodes = [1, 2], youngs_modulus = {e}, diameter = 0.01, density = {density} }},
]
constraints = [{{ node = 1, dofs = ["ALL"] }}]
[[load_steps]]
end_time = 0.01
time_step = 0.001
loads = [{{ node = 2, dof = "UY", value = 1.0 }}]
[transient]
frame_every = 0
"#
        )
    };
    expect(
        &frame(&beam("1e308", "2e11")).unwrap_err(),
        &["`elements[0].density`", "[0, 100000]"],
    );
    expect(
        &frame(&beam("7850.0", "1e300")).unwrap_err(),
        &["`elements[0].youngs_modulus`", "10000000000000"],
    );
    frame(&beam("7850.0", "2e11")).unwrap();

    let road = fill(BP, "0.1", "0.01", "").replace(
        "time_step = 0.01\n",
        "time_step = 0.01\nroad_height = 1e6\n",
    );
    assert!(road.contains("road_height = 1e6"), "{road}");
    expect(
        &bp(&road).unwrap_err(),
        &["`load_steps[0].road_height`", "[-1, 1]"],
    );
    bp(&road.replace("road_height = 1e6", "road_height = 0.05")).unwrap();
}
