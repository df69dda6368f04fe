//! Run-time, memory and output-size estimates of a meshed thermal case, made before
//! anything is assembled or factorised, and refused above the limits (README "Limits").
//!
//! From the mesh: n dofs, the element count E, Gauss points g per cell and p nodes per
//! cell; from faer's symbolic analysis of the conduction pattern: nnz(A), the factor
//! values |L| and the factorisation work W = Σⱼ cⱼ² ([`solver::linsolve::FactorSize`]). Then
//!
//! ```text
//!   t  ≈ c_a E g p²                              assembly of C and K
//!      + k c_f W                                 k factorisations (BDF2: 2, θ: 1)
//!      + N c_s (|L| + nnz(A))                    N steps of two triangular solves + products
//!      + stress: s (c_a E g p² d + c_f d³ W) + m c_s d² |L|   (d dofs per node, m stress
//!        times; s = 1, or 1 + m with an E(T) table, which refactorises at every time)
//!   mem ≈ max(1.3 (8 |L| + 14 (nnz(A) + n) + 8 n (F + 4)) + 20 MB,   thermal pass
//!             1.3 (8 n (F + 4) + 8 d² |L| + 6 d² nnz(A)) + 20 MB)     stress pass
//!   out ≈ F n (3 + a) · 16 B                     F field files, a arrays per node
//! ```
//!
//! nnz(A) counts both triangles; C, K, A and their pattern store the upper one (28 B per
//! stored entry, 14 (nnz(A) + n) in all), the Newton tangent's both (28 nnz(A)).
//! The elastic factor is estimated from the conduction one: the same pattern with d × d
//! blocks has d² times the values and d³ times the work. The thermal solver is released
//! before the stress pass, so the peak is the larger pass. With multigrid CG for the
//! stress (`stress.linear`, or "auto" when the elastic factor does not fit the factor
//! limit or its pass `solver.memory_limit_gb`) the stress pass holds K, the coarse
//! factor and 90 d n-vectors instead of the factor. With Jacobi-PCG a step costs
//! c_p nnz(A) √n instead; with multigrid CG c_s / 16 per byte it reads
//! (`analysis::multigrid_bytes_per_step`; a Cholesky step reads ~16 B per unit of c_s).
//! The constants were measured on the 2-core
//! build machine (see [`COSTS`]); the estimate is meant to be right within a few times,
//! enough to refuse a typo that would run for days.

use super::analysis::AutoMethod;
use super::model::ThermalSetup;
use super::resolve::LinearChoice;
use super::schema::{StressLinear, StressTime, MAX_OUTPUT_BYTES};
use crate::{CaseContext, CaseError};
use serde::Serialize;
use solver::linsolve::{Cholesky, FactorSize};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Seconds per unit of work, measured on the 2-core build machine with the dev build
/// (the dependencies, faer included, at opt-level 3, the workspace at 1) on the strip
/// and sector seed cases (461 and 36 916 nodes, with and without stress) while other
/// builds ran; the release build on the idle machine is 2–5× faster (README
/// "Benchmarks"), so the estimate errs on the long side.
#[derive(Clone, Copy, Debug)]
pub struct Costs {
    /// per cell × Gauss point × (nodes per cell)², assembly
    pub assemble: f64,
    /// per multiply–add of the factorisation (Σ c²)
    pub factor: f64,
    /// per stored value (|L| + nnz A) per step
    pub step: f64,
    /// per nnz(A) × √n per PCG step
    pub pcg: f64,
}

/// The measured [`Costs`].
pub const COSTS: Costs = Costs {
    assemble: 1.5e-8,
    factor: 3.0e-10,
    step: 5.0e-9,
    pcg: 2.0e-9,
};

/// Memory of the process before the analysis (binary, mesh, allocator), bytes.
const BASE_MEMORY: f64 = 2e7;

/// Default limit of the estimated wall time of one case: 24 h.
pub const MAX_ESTIMATED_SECONDS: f64 = 86_400.0;

/// Default limit of the estimated peak memory of one case: 16 GB (and at most 3/4 of
/// the process's address-space limit, `ulimit -v`, when one is set).
pub const MAX_ESTIMATED_MEMORY: f64 = 16e9;

static SECONDS_LIMIT: AtomicU64 = AtomicU64::new(0);

/// Lower or raise the run-time limit of this process (`brakefe run --max-seconds`).
pub fn set_max_estimated_seconds(seconds: f64) {
    SECONDS_LIMIT.store(seconds.to_bits(), Ordering::Relaxed);
}

/// The run-time limit in force: [`MAX_ESTIMATED_SECONDS`] unless set.
pub fn max_estimated_seconds() -> f64 {
    match SECONDS_LIMIT.load(Ordering::Relaxed) {
        0 => MAX_ESTIMATED_SECONDS,
        bits => f64::from_bits(bits),
    }
}

/// The memory limit in force: [`MAX_ESTIMATED_MEMORY`], or 3/4 of the address-space
/// limit of the process (Linux `/proc/self/limits`) when that is lower.
pub fn max_estimated_memory() -> f64 {
    let rlimit = std::fs::read_to_string("/proc/self/limits")
        .ok()
        .and_then(|text| {
            text.lines()
                .find(|l| l.starts_with("Max address space"))
                .and_then(|l| l.split_whitespace().nth(3))
                .and_then(|soft| soft.parse::<f64>().ok())
        });
    rlimit.map_or(MAX_ESTIMATED_MEMORY, |b| MAX_ESTIMATED_MEMORY.min(0.75 * b))
}

/// summary.json `estimate`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// estimated wall time of the analysis, s
    pub seconds: f64,
    /// estimated peak memory, bytes
    pub memory_bytes: f64,
    /// estimated size of the field files, bytes
    pub output_bytes: f64,
    /// values of the conduction Cholesky factor
    pub factor_values: usize,
    /// its factorisation work Σⱼ cⱼ² (multiply–adds)
    pub factor_work: f64,
    /// stored entries of the conduction matrix
    pub matrix_values: usize,
    /// with `[stress]`: the stress solver and the estimated peak of the stress pass
    pub stress: Option<StressEstimate>,
}

/// Limits of one case's estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// wall time, s
    pub seconds: f64,
    /// peak memory, bytes
    pub memory_bytes: f64,
}

/// The limits in force ([`max_estimated_seconds`], [`max_estimated_memory`]).
pub fn limits() -> Limits {
    Limits {
        seconds: max_estimated_seconds(),
        memory_bytes: max_estimated_memory(),
    }
}

/// [`estimate_within`] the [`limits`] in force.
pub fn estimate(ctx: &CaseContext, s: &ThermalSetup) -> Result<Estimate, CaseError> {
    estimate_within(ctx, s, limits())
}

/// The pattern of the conduction matrix and its symbolic Cholesky analysis, as the
/// estimate made them: the run builds its matrices on this pattern and its solver
/// starts from this analysis ([`super::analysis::run_thermal_analysed`]), so the
/// fill-reducing ordering is computed once per run.
pub struct Analysis {
    pub pattern: Arc<solver::sparse::SparsePattern>,
    pub cholesky: Cholesky,
}

/// [`estimate`], handing over the pattern and its analysis.
pub fn estimate_and_analysis(
    ctx: &CaseContext,
    s: &ThermalSetup,
) -> Result<(Estimate, Analysis), CaseError> {
    estimate_analysed(ctx, s, limits())
}

/// The estimate of a meshed case, and an error naming the keys that drive it when it is
/// over a limit (or when the field files would pass [`MAX_OUTPUT_BYTES`]).
pub fn estimate_within(
    ctx: &CaseContext,
    s: &ThermalSetup,
    limits: Limits,
) -> Result<Estimate, CaseError> {
    estimate_analysed(ctx, s, limits).map(|(e, _)| e)
}

fn estimate_analysed(
    ctx: &CaseContext,
    s: &ThermalSetup,
    limits: Limits,
) -> Result<(Estimate, Analysis), CaseError> {
    let n = s.mesh.num_nodes();
    let cells = solver::heat::cell_dofs(&s.mesh);
    // the pattern the run builds its matrices on: both triangles for the Newton
    // tangent (unsymmetric with k(T)), the upper triangle for the linear path
    let pattern = if s.nonlinear() {
        solver::sparse::SparsePattern::from_elements(n, &cells)
    } else {
        solver::sparse::SparsePattern::upper_from_elements(n, &cells)
    }
    .map_err(|e| super::model::solver_error(ctx, &s.model, e))?;
    let pattern = Arc::new(pattern);
    drop(cells);
    let mut cholesky = Cholesky::new();
    let f = cholesky
        .analyse(&pattern)
        .map_err(|e| super::model::solver_error(ctx, &s.model, e))?;
    let analysis = Analysis { pattern, cholesky };
    let e = work(s, &f, COSTS);
    let (mesh_key, mesh_keys) = match s.model {
        super::Model::Sector(_) => (
            "mesh.size",
            "mesh.size, mesh.hole_size_ratio or mesh.layers",
        ),
        super::Model::Strip(_) => ("mesh", "the [mesh] divisions"),
        super::Model::Mesh(_) => ("mesh.file", "the imported mesh"),
    };
    let steps = s.inputs.steps.max(1) as f64;
    let limit = limits.seconds;
    if e.seconds > limit {
        // the step count drives it when the default 200 steps would fit
        let at_default = e.seconds - e.step_seconds + e.step_seconds * 200.0 / steps;
        let key = if at_default <= limit && !s.steady {
            "time.steps"
        } else {
            mesh_key
        };
        return Err(ctx.input_error(
            key,
            format!(
                "the run is estimated at {} ({} steps on {n} dofs, {} factor values), over \
                 the limit of {}: lower time.steps or coarsen {mesh_keys}",
                hours(e.seconds),
                s.inputs.steps,
                f.values,
                hours(limit)
            ),
        ));
    }
    if let Some((peak, limit)) = e.fallback_over_limit {
        return Err(ctx.input_error(
            "solver.memory_limit_gb",
            format!(
                "no linear solver fits {:.2} GB on {n} dofs: neither Cholesky factor does, and \
                 multigrid CG, the solver with the least memory, is estimated at {:.2} GB; \
                 raise solver.memory_limit_gb to at least {:.2} or coarsen {mesh_keys}",
                limit as f64 / 1e9,
                peak as f64 / 1e9,
                peak as f64 / 1e9
            ),
        ));
    }
    if let (Some(st), Some(limit)) = (e.stress, e.memory_limit) {
        if st.memory_bytes > limit as f64 {
            let other = if st.solver == "cholesky" {
                ", use stress.linear = \"auto\" or \"multigrid\" (no factor of K)"
            } else {
                ""
            };
            return Err(ctx.input_error(
                "solver.memory_limit_gb",
                format!(
                    "the stress pass with {} is estimated at {:.2} GB on {} elastic dofs, over \
                     solver.memory_limit_gb = {:.2}: raise it to at least {:.2}{other} or \
                     coarsen {mesh_keys}",
                    st.solver,
                    st.memory_bytes / 1e9,
                    n * s.mesh.dim(),
                    limit as f64 / 1e9,
                    st.memory_bytes / 1e9,
                ),
            ));
        }
    }
    let mem_limit = limits.memory_bytes;
    if e.memory_bytes > mem_limit {
        return Err(ctx.input_error(
            mesh_key,
            format!(
                "the run is estimated to need {:.2} GB of memory ({n} dofs, {} factor \
                 values{}), over the limit of {:.2} GB: coarsen {mesh_keys}",
                e.memory_bytes / 1e9,
                f.values,
                if s.inputs.stress.enabled {
                    ", with the elastic factor"
                } else {
                    ""
                },
                mem_limit / 1e9
            ),
        ));
    }
    if e.output_bytes > MAX_OUTPUT_BYTES {
        return Err(ctx.input_error(
            "time.output_every",
            format!(
                "{} field files of {n} nodes make ~{:.1} GB; at most {:.0} GB per case: raise \
                 time.output_every or coarsen {mesh_keys}",
                e.fields,
                e.output_bytes / 1e9,
                MAX_OUTPUT_BYTES / 1e9
            ),
        ));
    }
    let estimate = Estimate {
        seconds: e.seconds,
        memory_bytes: e.memory_bytes,
        output_bytes: e.output_bytes,
        factor_values: f.values,
        factor_work: f.flops,
        matrix_values: f.matrix_values,
        stress: e.stress,
    };
    Ok((estimate, analysis))
}

/// "3.2 s", "4.1 h".
fn hours(s: f64) -> String {
    if s < 3600.0 {
        format!("{s:.3} s")
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// The parts of an estimate.
struct Work {
    seconds: f64,
    step_seconds: f64,
    memory_bytes: f64,
    output_bytes: f64,
    fields: usize,
    /// "auto" falling back to multigrid CG under `solver.memory_limit_gb`: its estimated
    /// peak and the limit, bytes
    fallback_over_limit: Option<(u64, u64)>,
    /// With `[stress]`: its solver and the estimated peak of its pass.
    stress: Option<StressEstimate>,
    /// `solver.memory_limit_gb` in bytes, with `solver.linear = "auto"`.
    memory_limit: Option<u64>,
}

/// summary.json `estimate.stress`: the stress pass as the estimate sees it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StressEstimate {
    /// the solver of K u = f, "cholesky" or "multigrid" (`stress.linear`, "auto" decided
    /// here: the run takes this choice)
    pub solver: &'static str,
    /// estimated peak memory of the stress pass (after the thermal solver is released),
    /// bytes
    pub memory_bytes: f64,
}

/// The cost model of the module documentation.
/// The linear solver a run will use.
enum Method {
    Cholesky,
    CholeskyF32,
    /// with the size of the coarse factor (None: the coarse map could not be built, and
    /// the run will say why)
    Multigrid(Option<FactorSize>),
    Pcg,
}

/// The coarse factor of multigrid CG on the setup's mesh (its symbolic analysis).
fn coarse_size(s: &ThermalSetup) -> Option<FactorSize> {
    let map = solver::pmg::CoarseMap::from_mesh(&s.mesh).ok()?;
    solver::pmg::TwoLevel::new(map).analyse().ok()
}

fn work(s: &ThermalSetup, f: &FactorSize, c: Costs) -> Work {
    let i = &s.inputs;
    let (n, nnz, lv) = (f.dofs as f64, f.matrix_values as f64, f.values as f64);
    // C, K, the step matrix (8 B per stored entry each) and their pattern (4 B): both
    // triangles stored for the Newton tangent, the upper triangle otherwise
    let matrices = if s.nonlinear() {
        28.0 * nnz
    } else {
        28.0 * f.upper_values() as f64
    };
    let dim = s.mesh.dim() as i32;
    let p = s.mesh.kind.nodes() as f64;
    // Gauss points per cell: the tensor rule of a quad/brick, the simplex rule of a
    // triangle/tetrahedron (as the assembly uses them)
    let g = mesh::quadrature::Rule::gauss(mesh::shape::cell_shape(s.mesh.kind), s.cell_points).len()
        as f64;
    let assemble = c.assemble * s.mesh.num_cells() as f64 * g * p * p;
    // a steady run (mesh cases) is one factorisation of K and one solve, whatever
    // `time.steps` says
    let steps = if s.steady { 1.0 } else { i.steps as f64 };
    let factorisations = match i.scheme {
        _ if s.steady => 1.0,
        solver::transient::Scheme::Bdf2 => 2.0,
        _ => 1.0,
    };
    // the CG projection basis (analysis.rs choose_solver)
    let basis = s.linear.cg().map_or(0, |cg| cg.projection_bytes(f.dofs));
    // the method `solver.linear` gives, as the run chooses it (analysis.rs choose_solver)
    let method = match s.linear {
        LinearChoice::Auto {
            dof_cap: Some(cap), ..
        } if f.dofs > cap => Method::Multigrid(coarse_size(s)),
        LinearChoice::Auto { memory_limit, .. } => {
            match super::analysis::auto_method(f, i.scheme, memory_limit, basis).0 {
                AutoMethod::Cholesky => Method::Cholesky,
                AutoMethod::CholeskyF32 => Method::CholeskyF32,
                AutoMethod::Multigrid => Method::Multigrid(coarse_size(s)),
            }
        }
        LinearChoice::Multigrid { .. } => Method::Multigrid(coarse_size(s)),
        LinearChoice::Pcg { .. } => Method::Pcg,
        LinearChoice::Cholesky => Method::Cholesky,
        LinearChoice::CholeskyF32 { .. } => Method::CholeskyF32,
    };
    // the solver's own bytes: the factor and its workspace, or the preconditioner
    let (mut factor, mut step, solver_mem) = match &method {
        Method::Cholesky => (
            c.factor * f.flops * factorisations,
            c.step * (lv + nnz),
            8.0 * lv + f.workspace_bytes as f64,
        ),
        // half the bytes per value, two CG iterations per step; measured 2.0–2.4× the f64
        // step (README "Large models")
        Method::CholeskyF32 => (
            c.factor * f.flops * factorisations,
            3.0 * c.step * (lv + nnz),
            4.0 * lv + (f.workspace_bytes as f64).max(basis as f64),
        ),
        // a Cholesky step reads ~16 B per unit of `c.step`; the coarse factorisations
        // and the preconditioner's bytes beside the matrices (analysis.rs)
        Method::Multigrid(Some(coarse)) => (
            c.factor * coarse.flops * factorisations,
            c.step / 16.0
                * super::analysis::multigrid_bytes_per_step(
                    f.dofs,
                    f.matrix_values,
                    coarse,
                    i.scheme,
                ) as f64,
            (super::analysis::multigrid_peak_bytes(f.dofs, f.matrix_values, coarse, basis)
                - solver::linsolve::run_bytes(f.dofs)) as f64
                - 28.0 * f.upper_values() as f64,
        ),
        Method::Multigrid(None) | Method::Pcg => {
            (0.0, c.pcg * nnz * n.sqrt(), 40.0 * n + basis as f64)
        }
    };
    // "auto" under a memory limit that not even the fallback fits
    let fallback_over_limit = match (&method, s.linear) {
        (
            Method::Multigrid(Some(coarse)),
            LinearChoice::Auto {
                memory_limit: Some(limit),
                ..
            },
        ) => {
            let peak =
                super::analysis::multigrid_peak_bytes(f.dofs, f.matrix_values, coarse, basis);
            (peak > limit).then_some((peak, limit))
        }
        _ => None,
    };
    // the earlier factorisations a duty cycle keeps (analysis.rs kept_factor_budget)
    let kept = match (&method, s.steady) {
        (Method::Cholesky, false) => {
            let memory_limit = match s.linear {
                LinearChoice::Auto { memory_limit, .. } => memory_limit,
                _ => None,
            };
            super::analysis::kept_factor_budget(f, i.segments().len(), memory_limit) as f64
        }
        _ => 0.0,
    };
    if s.nonlinear() {
        // modified Newton, about two iterations per step (a solve and a residual each);
        // with temperature tables each iteration also assembles the cells, and the
        // tangent is refactorised more often (taken as every tenth step), without them
        // the volume matrices are assembled once and the tangent rarely changes (two
        // factorisations measured over 100 steps of the vented-sector mesh seed)
        step *= 2.0;
        if s.thermal_tables() {
            step += 2.0 * assemble;
            factor += c.factor * f.flops * (steps / 10.0).ceil();
        } else {
            factor += c.factor * f.flops * 2.0;
        }
    }
    let fields = if s.steady {
        1
    } else {
        i.steps.div_ceil(i.output_every.max(1)) + 1
    };
    let stress_times = stress_times(s, fields);
    let d = f64::from(dim);
    // an E(T) table (of any material of the cells) reassembles and refactorises K at
    // every stress time
    let young_table = |m: &materials::Material| m.tables.young_modulus.is_some();
    let tabled = young_table(&i.disc)
        || s.cell_materials
            .as_ref()
            .is_some_and(|c| c.materials.iter().any(young_table));
    let setups = if tabled {
        1.0 + stress_times as f64
    } else {
        1.0
    };
    let memory_limit = match s.linear {
        LinearChoice::Auto { memory_limit, .. } => memory_limit,
        _ => None,
    };
    // the stress pass runs after the thermal solver is dropped: it holds the kept
    // fields, the vectors and its own solver
    let stress_peak = |solver: f64| 1.3 * (8.0 * n * (fields as f64 + 4.0) + solver) + BASE_MEMORY;
    // the elastic Cholesky: d² × the conduction factor's values and workspace, K on
    // d² × the conduction matrix's stored entries
    let chol_mem = 8.0 * d * d * lv + 6.0 * d * d * nnz;
    // the choice of `stress.linear = "auto"` (the run takes it from here,
    // StressPlan::decide_linear): Cholesky unless its factor would pass the factor
    // limit or its stress pass `solver.memory_limit_gb`
    let stress_multigrid = match i.stress.linear {
        StressLinear::Multigrid => true,
        StressLinear::Cholesky => false,
        StressLinear::Auto => {
            super::elastic::elastic_factor_exceeds(
                dim as usize,
                f.values,
                solver::linsolve::FACTOR_MEMORY_LIMIT,
            ) || memory_limit.is_some_and(|l| stress_peak(chol_mem) > l as f64)
        }
    };
    let (stress_s, stress_mem) = if i.stress.enabled && stress_multigrid {
        // K (12 B per stored entry with its pattern), the coarse factor d² × the
        // conduction coarse factor's values, and 90 d n-vectors for CG, the cycle, the
        // Galerkin setup and the recovery (measured on the laden 60 km/h sector seed:
        // peak RSS 311 MB at 36 916 nodes and 2.14 GB at 245 718, to which this gives
        // +2 % and +6 %; with 40 it was 17 % and 12 % low)
        let upper = d * d * f.upper_values() as f64;
        // the thermal multigrid's coarse analysis when it has one (the same corner map)
        let coarse = match &method {
            Method::Multigrid(Some(c)) => Some(*c),
            _ => coarse_size(s),
        };
        let coarse_values = coarse.map_or(0.0, |c| d * d * c.values as f64);
        // per solve ELASTIC_MULTIGRID_ITERATIONS CG iterations of 7 mat-vecs of 12 B per
        // entry and a coarse solve, at c_s / 16 per byte as the thermal multigrid
        let per_solve = ELASTIC_MULTIGRID_ITERATIONS
            * (7.0 * 12.0 * upper + 16.0 * coarse_values + 30.0 * 8.0 * d * n);
        let coarse_work = coarse.map_or(0.0, |c| c.flops * d.powi(3));
        (
            setups * (assemble * d + c.factor * coarse_work)
                + stress_times as f64 * c.step / 16.0 * per_solve,
            12.0 * upper + 8.0 * coarse_values + 90.0 * 8.0 * d * n,
        )
    } else if i.stress.enabled {
        (
            setups * (assemble * d + c.factor * d.powi(3) * f.flops)
                + stress_times as f64 * c.step * d * d * lv,
            chol_mem,
        )
    } else {
        (0.0, 0.0)
    };
    let stress = i.stress.enabled.then(|| StressEstimate {
        solver: if stress_multigrid {
            "multigrid"
        } else {
            "cholesky"
        },
        memory_bytes: stress_peak(stress_mem),
    });
    let arrays = if i.stress.enabled { 15.0 } else { 2.0 };
    Work {
        seconds: assemble + factor + steps * step + stress_s,
        step_seconds: steps * step,
        // the thermal solver is released before the stress pass: the larger of the two
        memory_bytes: (1.3 * (solver_mem + kept + matrices + 8.0 * n * (fields as f64 + 4.0))
            + BASE_MEMORY)
            .max(stress.map_or(0.0, |st| st.memory_bytes)),
        output_bytes: (fields + stress_times) as f64 * n * (3.0 + arrays) * 16.0,
        fields,
        fallback_over_limit,
        stress,
        memory_limit,
    }
}

/// CG iterations per stress solve with `stress.linear = "multigrid"`, as the estimate
/// takes them: 45 were measured at tolerance 1e-12 on the 102 k-dof vented sector (test
/// `sector_multigrid_stress_matches_cholesky`); taken high, for the finer meshes.
pub const ELASTIC_MULTIGRID_ITERATIONS: f64 = 80.0;

/// The number of stress solves: "all" counts every output field.
fn stress_times(s: &ThermalSetup, fields: usize) -> usize {
    if !s.inputs.stress.enabled {
        return 0;
    }
    match &s.inputs.stress.times {
        None => fields,
        Some(t) => t
            .iter()
            .map(|x| match x {
                StressTime::All => fields,
                _ => 1,
            })
            .sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> CaseContext {
        CaseContext {
            file: "c.toml".into(),
            out_dir: "o".into(),
        }
    }

    fn seed(path: &str, edit: &[(&str, &str)]) -> ThermalSetup {
        let mut text = crate::batch::seed_text(path);
        for (from, to) in edit {
            assert!(text.contains(from), "{from}");
            text = text.replacen(from, to, 1);
        }
        super::super::setup(&ctx(), &text).unwrap()
    }

    const STRIP: &str = "strip2d/strip2d-ci-191kg-r55-60kmph-planar.toml";
    const WIDE: Limits = Limits {
        seconds: 1e9,
        memory_bytes: 1e15,
    };

    fn refused(s: &ThermalSetup, limits: Limits) -> (String, String) {
        match estimate_within(&ctx(), s, limits).unwrap_err() {
            CaseError::Input { key, reason, .. } => (key, reason),
            e => panic!("{e}"),
        }
    }

    /// Many steps on a small mesh name `time.steps`; a large mesh names the mesh; memory
    /// over its limit names the mesh with the estimate; the estimate grows linearly with
    /// the step count when the steps dominate.
    #[test]
    fn refusals_name_the_driving_key() {
        let base = seed(STRIP, &[]);
        let e200 = estimate_within(&ctx(), &base, WIDE).unwrap();
        assert!(e200.seconds > 0.0 && e200.memory_bytes > 0.0 && e200.output_bytes > 0.0);
        // a 461-node strip factors with little fill: |L| between n and 20 n
        assert!((461..20 * 461).contains(&e200.factor_values), "{e200:?}");
        let long = seed(
            STRIP,
            &[
                ("steps = 200", "steps = 2000000"),
                ("output_every = 10", "output_every = 1000"),
            ],
        );
        let e = estimate_within(&ctx(), &long, WIDE).unwrap();
        let ratio = e.seconds / e200.seconds;
        assert!(ratio > 1000.0 && ratio < 10_000.0, "{ratio}");
        let tight = Limits {
            seconds: e.seconds / 2.0,
            ..WIDE
        };
        let (key, reason) = refused(&long, tight);
        assert_eq!(key, "time.steps", "{reason}");
        assert!(
            reason.contains("2000000 steps") && reason.contains("over the limit"),
            "{reason}"
        );
        let fine = seed(
            STRIP,
            &[
                ("radial_elements = 57", "radial_elements = 3000"),
                ("axial_elements = 2", "axial_elements = 60"),
            ],
        );
        let ef = estimate_within(&ctx(), &fine, WIDE).unwrap();
        let (key, reason) = refused(
            &fine,
            Limits {
                seconds: ef.seconds / 2.0,
                ..WIDE
            },
        );
        assert_eq!(key, "mesh", "{reason}");
        let (key, reason) = refused(
            &fine,
            Limits {
                memory_bytes: ef.memory_bytes / 2.0,
                ..WIDE
            },
        );
        assert_eq!(key, "mesh", "{reason}");
        assert!(reason.contains("GB of memory"), "{reason}");
    }

    /// The sector's field files are estimated after meshing: 9 001 files of the default
    /// 37k-node sector are over 10 GB and refused naming `time.output_every`.
    #[test]
    fn sector_output_bytes_are_refused() {
        let s = seed(
            "sector3d/sector3d-ci-191kg-r55-60kmph.toml",
            &[
                ("steps = 200", "steps = 9000"),
                ("output_every = 20", "output_every = 1"),
            ],
        );
        let (key, reason) = refused(&s, WIDE);
        assert_eq!(key, "time.output_every", "{reason}");
        assert!(
            reason.contains("at most 10 GB") && reason.contains("mesh.size"),
            "{reason}"
        );
    }

    /// A steady mesh case is one factorisation and one solve: its estimate does not grow
    /// with `time.steps` (and stays below a single-step transient's, which factorises
    /// twice with BDF2).
    #[test]
    fn steady_estimate_ignores_time_steps() {
        let dir = tempfile::tempdir().unwrap();
        let strip = seed(STRIP, &[]);
        let msh = dir.path().join("strip.msh");
        std::fs::write(
            &msh,
            mesh::import::write::to_msh(&strip.mesh, &Default::default(), false),
        )
        .unwrap();
        let case = |analysis: &str, steps: usize| {
            let text = format!(
                "name = \"s\"\nmodel = \"mesh\"\nanalysis = \"{analysis}\"\n\
                 [mesh]\nfile = \"{}\"\ngeometry = \"planar\"\nfriction_set = \"friction_face\"\n\
                 [pad]\neffective_radius = 0.08\nwidth = 0.025\n\
                 [load]\nmodel = \"flux\"\npeak_flux = 1e5\nduration = 5.0\n\
                 [time]\nend = 5.0\nsteps = {steps}\noutput_every = {steps}\n",
                msh.display()
            );
            let s = super::super::setup(&ctx(), &text).unwrap_or_else(|e| panic!("{e}"));
            estimate_within(&ctx(), &s, WIDE).unwrap().seconds
        };
        let (one, many) = (case("steady", 1), case("steady", 2_000_000));
        assert_eq!(one, many);
        assert!(case("transient", 2_000_000) > 1000.0 * one);
        assert!(one < case("transient", 1));
    }

    #[test]
    fn estimate_warning_only_far_past_the_estimate() {
        let e = Estimate {
            seconds: 1.0,
            memory_bytes: 1.0,
            output_bytes: 1.0,
            factor_values: 1,
            factor_work: 1.0,
            matrix_values: 1,
            stress: None,
        };
        assert!(super::super::sanity::check_estimate(&e, 21.9).is_none());
        let w = super::super::sanity::check_estimate(&e, 22.1).unwrap();
        assert_eq!(w.kind, "estimate");
    }
}
