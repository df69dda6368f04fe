//! Runners for `frame2d` and `bounce_pitch` cases (issue 5: the seed's 2-DOF
//! spring–beam–mass transient, the bounce–pitch ODE model, modal analysis), plus the
//! motorcycle derivations of their inputs ([`vehicle`]).
//!
//! - [`frame2d`]: planar frame (beam, spring_damper, mass), load steps, Newmark on the full
//!   model and/or Guyan-reduced, modal analysis, `history.csv`, `summary.json`,
//!   `frame.pvd` + `frame_NNNN.vtu`, `mode_N.vtu`.
//! - [`bounce_pitch`]: the 2-DOF ODE model, same time grid and integrator.
//! - [`common`]: load values, integrator choice, history statistics.

pub mod bounce_pitch;
pub mod common;
pub mod frame2d;
pub mod vehicle;

pub use bounce_pitch::run_bounce_pitch;
pub use frame2d::run_frame2d;

#[cfg(test)]
mod tests {
    use crate::CaseContext;
    use std::path::PathBuf;

    /// Every shipped dynamics seed case parses, runs and writes its outputs.
    #[test]
    fn seed_cases_run() {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("seeds/dynamics");
        let tmp = tempfile::tempdir().unwrap();
        let keep = std::env::var_os("BRAKEFE_KEEP_DYN").map(PathBuf::from);
        let mut n = 0;
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for f in files
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        {
            let text = std::fs::read_to_string(f).unwrap();
            let stem = f.file_stem().unwrap().to_string_lossy().to_string();
            let ctx = CaseContext {
                file: f.clone(),
                out_dir: keep.as_deref().unwrap_or(tmp.path()).join(&stem),
            };
            let doc: toml::Table = text.parse().unwrap();
            let out = match doc["model"].as_str().unwrap() {
                "frame2d" => super::run_frame2d(&ctx, &text),
                "bounce_pitch" => super::run_bounce_pitch(&ctx, &text),
                m => panic!("{m}"),
            }
            .unwrap_or_else(|e| panic!("{e}"));
            assert!(ctx.out_dir.join("summary.json").exists());
            eprintln!("{stem}: {:?}", out.metrics);
            n += 1;
        }
        assert!(n >= 21, "{n} seed cases");
    }
}
