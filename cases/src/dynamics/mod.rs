//! Runners for `frame2d` and `bounce_pitch` cases (the seed's 2-DOF spring–beam–mass
//! transient, the bounce–pitch ODE model, modal analysis), plus the motorcycle
//! derivations of their inputs ([`vehicle`]). The physics: `docs/physics.md#dynamics`.
//! The numerical machinery is the `dynamics` crate; this folder holds the case schemas,
//! the input checks with their dotted keys, and the output files.
//!
//! Each runner takes the already-parsed case document (`toml::Table`):
//!
//! - [`frame2d`]: planar frame (beam, spring_damper, mass), load steps, Newmark on the full
//!   model and/or Guyan-reduced, modal analysis, `history.csv`, `summary.json`,
//!   `frame.pvd` + `frame_NNNN.vtu`, `modes.pvd` + `mode_N.vtu`.
//! - [`bounce_pitch`]: the 2-DOF ODE model, same time grid and integrator.
//! - [`common`]: load values, integrator choice, history bookkeeping, shared checks.
//! - [`summary`]: the typed pieces of `summary.json` shared by both.
//! - [`table`]: typed reading of the parsed document with dotted keys in errors.

pub mod bounce_pitch;
pub mod common;
pub mod frame2d;
pub mod summary;
pub mod table;
pub mod vehicle;

pub use bounce_pitch::{run_bounce_pitch, run_bounce_pitch_traced};
pub use frame2d::{run_frame2d, run_frame2d_traced};

#[cfg(test)]
mod tests {
    use crate::CaseContext;
    use std::path::PathBuf;

    /// Fuzzing finding: a Guyan master without mass (ROTZ of the CG point mass with
    /// `rotary_inertia = 0` on massless beams) failed after the transients with "analysis
    /// failed: the mass matrix is not positive definite at DOF 1"; now refused before any
    /// solve, naming `transient.masters` and the DOF.
    #[test]
    fn massless_master_is_refused_with_its_key() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("seeds/dynamics/motorcycle_conventional_261kg.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("rotary_inertia = 335.0"));
        for value in ["0.0", "3.35e-298"] {
            let doc: toml::Table = text
                .replacen(
                    "rotary_inertia = 335.0",
                    &format!("rotary_inertia = {value}"),
                    1,
                )
                .parse()
                .unwrap();
            let tmp = tempfile::tempdir().unwrap();
            let ctx = CaseContext {
                file: path.clone(),
                out_dir: tmp.path().join("x"),
            };
            match super::run_frame2d(&ctx, doc) {
                Err(crate::CaseError::Input { key, reason, .. }) => {
                    assert_eq!(key, "transient.masters", "{reason}");
                    assert!(reason.contains("ROTZ of node 3"), "{reason}");
                }
                Err(e) => panic!("{value}: {e}"),
                Ok(_) => panic!("{value}: accepted"),
            }
            assert!(!ctx.out_dir.exists());
        }
    }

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
            let doc: toml::Table = std::fs::read_to_string(f).unwrap().parse().unwrap();
            let stem = f.file_stem().unwrap().to_string_lossy().to_string();
            let ctx = CaseContext {
                file: f.clone(),
                out_dir: keep.as_deref().unwrap_or(tmp.path()).join(&stem),
            };
            let model = doc["model"].as_str().unwrap().to_string();
            let out = match model.as_str() {
                "frame2d" => super::run_frame2d(&ctx, doc),
                "bounce_pitch" => super::run_bounce_pitch(&ctx, doc),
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
