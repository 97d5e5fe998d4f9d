//! `wingdiv bench`: the cost of the whole pipeline on a standard ladder of sizes.
//!
//! ```text
//!   structure ladder: the thesis wing refined r x r per bay (r = 4 .. 120: 1.5k .. 1M DOFs),
//!                     aluminum CQUAD4, 30 deg forward sweep, a fixed 120-box lattice
//!                     (24 strips x 5 boxes): generation, assembly, factorisation, spline,
//!                     flexibility (blocked multi-RHS solves), influence matrix, eigen
//!   lattice ladder:   a box on every upper node of the wing at r = 4 .. 40 (120 .. 9,840
//!                     boxes), matrix-free Krylov-Schur (no dense box matrix but the AIC)
//!   end to end:       r = 40 (118k DOFs), 2,160 boxes: input to divergence speed
//!   doublet lattice:  the complex influence matrix and its LU at M 0.8, k 0.5 for 250 .. 1988
//!                     boxes, both kernels, beside PanelAero and NASTRAN-95 ([`dlm`])
//! ```
//! Each size runs in a child process (`EXE bench --child --level L --row-step R --col-step C
//! [--formed]`, which runs [`run_size`] and prints its [`SizeRow`] as one JSON line), so its
//! peak memory (VmHWM of /proc/self/status, reset before each stage through
//! /proc/self/clear_refs) is its own. [`write_outputs`] writes `bench.json`,
//! `bench_cost.svg`/`.png` (log-log cost and memory against size, with least-squares
//! exponents) and regenerates `BENCHMARKS.md` ([`report::markdown`]).

pub mod dlm;
pub mod flutter;
pub mod gradient;
pub mod report;
pub mod rows;

use crate::jobs::JobError;
use crate::source::refined_lattice;
use rows::{BenchReport, Comparisons, ConvergenceCase, ConvergenceLevel, DeckEndToEnd, Machine, SizeRow, StageTime};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wingdiv_aero::divergence::{AeroelasticSystem, MatrixFreeSystem};
use wingdiv_aero::eigen::KrylovOptions;
use wingdiv_aero::spline::{SplineSet, ThesisIndirect};
use wingdiv_aero::{Flow, Symmetry};
use wingdiv_core::bulk::CaseControl;
use wingdiv_core::factor::{DEFAULT_MAX_RATIO, Factor};
use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement, WingDimensions};
use wingdiv_core::{SolveOptions, Structure};

/// Sea-level density (slug/ft^3) for the divergence speed.
const RHO_SLUG_FT3: f64 = 0.002377;
/// The forward sweep of every benchmark wing (deg).
pub const SWEEP_DEG: f64 = 30.0;

pub(crate) fn usage(m: String) -> JobError {
    JobError::Usage(m)
}

/// The refined thesis wing's dimensions at refinement `level` with `n_spars` spars.
pub fn dims(level: u32, n_spars: u32) -> WingDimensions {
    WingDimensions {
        n_spars,
        span_subdiv: level,
        chord_subdiv: level,
        ..Default::default()
    }
}

/// The DOFs (6 per grid) of the two-spar wing at `level`.
pub fn est_dofs(level: u32) -> usize {
    6 * dims(level, 2).n_grids() as usize
}

/// Peak resident memory (VmHWM, MiB) of this process.
pub(crate) fn peak_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse::<f64>().ok()))
        })
        .map_or(0.0, |kib| kib / 1024.0)
}

/// Reset the peak to the current resident size (Linux >= 4.0; ignored elsewhere).
pub(crate) fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Stage measurements of one size.
#[derive(Default)]
pub(crate) struct Stages(pub(crate) Vec<(String, StageTime)>);

impl Stages {
    pub(crate) fn time<T>(&mut self, name: &str, f: impl FnOnce() -> Result<T, JobError>) -> Result<T, JobError> {
        reset_peak();
        let t = Instant::now();
        let v = f()?;
        self.0.push((
            name.to_string(),
            StageTime {
                s: t.elapsed().as_secs_f64(),
                peak_mib: peak_mib(),
            },
        ));
        Ok(v)
    }

    fn last_s(&self) -> f64 {
        self.0.last().map_or(0.0, |x| x.1.s)
    }
}

pub(crate) fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// One size: the whole pipeline, stage by stage (the child's work). `formed` also forms
/// `G C D^T` and the force matrix (flexibility stage) and, up to 2,500 boxes, checks against
/// the dense eigendecomposition.
pub fn run_size(level: u32, row_step: u32, col_step: u32, formed: bool) -> Result<SizeRow, JobError> {
    let start = Instant::now();
    let mut st = Stages::default();
    let d = dims(level, 2);
    let wing = BannermanWing {
        sweep_deg: SWEEP_DEG,
        ..Default::default()
    };
    let model = st.time("generation", || Ok(wing.model_with(&d)?))?;
    let (n_grids, n_elements) = (model.nodes.len(), model.elements.len());
    let options = SolveOptions {
        spc_set: Some(1),
        ..Default::default()
    };
    // The model built (geometry, every element's matrices in parallel: the "assembly" stage),
    // then Structure::new on it (DOF map, pattern and values, AUTOSPC, factorisation), then the
    // factorisation on its own: the stages are measured directly, and `pipeline_s` excludes
    // the stand-alone factorisation.
    let mut extra_s = 0.0;
    let built = st.time("assembly", || Ok(model.build()?))?;
    let s = st.time("structure", || Ok(Structure::new(&built, &options)?))?;
    let nnz = st.time("factorisation", || {
        let f = Factor::new(&s.k, DEFAULT_MAX_RATIO, true).map_err(|e| usage(format!("factor: {e:?}")))?;
        Ok(f.nnz())
    })?;
    extra_s += st.last_s();
    let params = d.clone();
    let lattice = refined_lattice(&params, SWEEP_DEG, row_step, col_step).map_err(usage)?;
    let n = lattice.len();
    let rows = st.time("spline", || {
        let set = SplineSet::single("indirect", Box::new(ThesisIndirect::default()), &lattice);
        Ok(set.build(&s, &lattice)?)
    })?;
    let aero = wingdiv_aero::registry::build("vortex-lattice", &serde_json::Value::Null)?;
    let flow = Flow {
        mach: 0.0,
        symmetry: Symmetry::None,
        ground_z: None,
    };
    let krylov = KrylovOptions::default();
    let mut row = SizeRow {
        level,
        row_step,
        col_step,
        grids: n_grids,
        elements: n_elements,
        dofs: 6 * n_grids,
        free_dofs: s.n_f(),
        factor_nnz: nnz,
        boxes: n,
        threads: threads(),
        krylov_products: None,
        q_dense_psi: None,
        krylov_vs_dense: None,
        q_psi: None,
        speed_fts: None,
        total_s: 0.0,
        pipeline_s: 0.0,
        peak_mib: 0.0,
        stages: BTreeMap::new(),
        process_s: None,
    };
    if formed {
        let apf = st.time("flexibility", || {
            Ok(AeroelasticSystem::new(&s, &rows.d, &rows.alpha, nalgebra::DMatrix::zeros(n, n))?.angles_per_force)
        })?;
        let qm = st.time("influence", || {
            let aic = aero.aic(&lattice, &flow)?;
            Ok(wingdiv_aero::forces_from_aic(&lattice, &aic)?)
        })?;
        let sys = AeroelasticSystem {
            angles_per_force: apf,
            q_matrix: qm,
        };
        let (roots, stats) = st.time("eigen", || Ok(sys.krylov_roots(&krylov)?))?;
        row.q_psi = roots.q_divergence();
        row.krylov_products = Some(stats.products);
        if n <= 2500 {
            let dense = st.time("eigen_dense", || Ok(sys.dense_roots()?))?;
            row.q_dense_psi = dense.q_divergence();
            if let (Some(a), Some(b)) = (row.q_psi, row.q_dense_psi) {
                row.krylov_vs_dense = Some((a - b).abs() / b);
            }
        }
    } else {
        let sys = st.time("influence", || {
            let aic = aero.aic(&lattice, &flow)?;
            Ok(MatrixFreeSystem::new(&s, &rows.d, &rows.alpha, &lattice, aic)?)
        })?;
        let (roots, stats) = st.time("eigen", || Ok(sys.roots(&krylov)?))?;
        row.q_psi = roots.q_divergence();
        row.krylov_products = Some(stats.products);
    }
    row.speed_fts = row.q_psi.map(|q| (2.0 * 144.0 * q / RHO_SLUG_FT3).sqrt());
    row.total_s = start.elapsed().as_secs_f64();
    // The pipeline as a user runs it: without the stand-alone factorisation.
    row.pipeline_s = row.total_s - extra_s;
    row.peak_mib = st.0.iter().map(|x| x.1.peak_mib).fold(0.0, f64::max);
    row.stages = st.0.into_iter().collect();
    Ok(row)
}

/// Run one size in a fresh process: `exe bench --child ...` (the protocol of the module
/// documentation).
pub fn spawn_size(exe: &Path, level: u32, row_step: u32, col_step: u32, formed: bool) -> Result<SizeRow, JobError> {
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["bench", "--child", "--level", &level.to_string()]);
    cmd.args(["--row-step", &row_step.to_string(), "--col-step", &col_step.to_string()]);
    if formed {
        cmd.arg("--formed");
    }
    let t = Instant::now();
    let o = cmd
        .output()
        .map_err(|e| usage(format!("running a benchmark size ({}): {e}", exe.display())))?;
    if !o.status.success() {
        return Err(usage(format!(
            "size r = {level}: the child failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().last().unwrap_or("");
    let mut row: SizeRow =
        serde_json::from_str(line).map_err(|e| usage(format!("size r = {level}: bad output {line:?}: {e}")))?;
    row.process_s = Some(t.elapsed().as_secs_f64());
    Ok(row)
}

/// q_D of the thesis wing at 30 deg forward sweep against refinement r (span_subdiv =
/// chord_subdiv = r), thesis lattice, indirect spline, vortex-lattice, through study files.
pub fn convergence(levels: &[u32], log: &mut dyn FnMut(&str)) -> Result<Vec<ConvergenceCase>, JobError> {
    let mut out = Vec::new();
    for (layup, element, fiber) in [
        ("aluminum", "cquad4", 0.0),
        ("aluminum", "cquad2", 0.0),
        ("case1", "cquad4", 20.0),
        ("case2", "cquad4", 20.0),
    ] {
        let mut q = Vec::new();
        for &r in levels {
            let text = format!(
                "[model]\nsource = \"thesis\"\n[model.thesis]\nspan_subdiv = {r}\nchord_subdiv = {r}\n\
                 [flight]\ndensity = 0.002377\ndensity_unit = \"slug/ft3\"\nunits = \"in-lbf-s\"\nspeed_unit = \"ft/s\"\n\
                 [output]\nsinks = []\n[[cases]]\nlayup = \"{layup}\"\nskin_element = \"{element}\"\n\
                 aero = \"vortex-lattice\"\nspline = \"indirect\"\nsymmetry = \"none\"\nsweep_deg = {SWEEP_DEG}\nfiber_deg = {fiber}\n"
            );
            let study = crate::Study::parse(&text, "<bench convergence>", Path::new("."))?;
            let t = Instant::now();
            let res = crate::run(&study, &crate::RunOptions::default(), &mut ());
            let qd = res.results.first().and_then(|r| r.q);
            log(&format!(
                "convergence: {layup} {element} r = {r}: q_D = {qd:?} psi ({:.2} s)",
                t.elapsed().as_secs_f64()
            ));
            q.push(ConvergenceLevel {
                level: r,
                dofs: est_dofs(r),
                q_psi: qd,
                s: t.elapsed().as_secs_f64(),
            });
        }
        out.push(ConvergenceCase {
            layup: layup.into(),
            skin_element: element.into(),
            fiber_deg: fiber,
            levels: q,
        });
    }
    Ok(out)
}

/// Least-squares slope and intercept of log(y) on log(x).
pub fn loglog_fit(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let p: Vec<(f64, f64)> = pts
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let (sx, sy) = p.iter().fold((0.0, 0.0), |a, q| (a.0 + q.0, a.1 + q.1));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let b = sxy / sxx;
    Some((b, my - b * mx))
}

/// The size a ladder is measured against.
#[derive(Debug, Clone, Copy)]
enum Size {
    Dofs,
    Boxes,
}

impl Size {
    fn of(self, r: &SizeRow) -> f64 {
        match self {
            Size::Dofs => r.dofs as f64,
            Size::Boxes => r.boxes as f64,
        }
    }
}

/// A stage's (size, time) points, where it takes at least 5 ms (below that the timer and the
/// process dominate).
fn fit_points(rows: &[SizeRow], stage: &str, size: Size) -> Vec<(f64, f64)> {
    rows.iter()
        .filter_map(|r| r.stage(stage).map(|t| (size.of(r), t.s)))
        .filter(|(_, t)| *t >= 5e-3)
        .collect()
}

/// The fitted exponents of both ladders.
pub fn fits(structure: &[SizeRow], lattice: &[SizeRow]) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for st in [
        "generation",
        "assembly",
        "structure",
        "factorisation",
        "flexibility",
        "spline",
    ] {
        if let Some((b, _)) = loglog_fit(&fit_points(structure, st, Size::Dofs)) {
            out.insert(format!("structure/{st} vs DOFs"), b);
        }
    }
    let mem: Vec<(f64, f64)> = structure.iter().map(|r| (r.dofs as f64, r.peak_mib)).collect();
    if let Some((b, _)) = loglog_fit(&mem) {
        out.insert("structure/peak memory vs DOFs".into(), b);
    }
    for st in ["influence", "eigen", "eigen_dense"] {
        if let Some((b, _)) = loglog_fit(&fit_points(lattice, st, Size::Boxes)) {
            out.insert(format!("lattice/{st} vs boxes"), b);
        }
    }
    let mem: Vec<(f64, f64)> = lattice.iter().map(|r| (r.boxes as f64, r.peak_mib)).collect();
    if let Some((b, _)) = loglog_fit(&mem) {
        out.insert("lattice/peak memory vs boxes".into(), b);
    }
    out
}

/// The series of the cost figure: stage times and peak memory of both ladders.
pub fn plot_series(v: &BenchReport) -> Vec<wingdiv_viz::bench_plot::Series> {
    use wingdiv_viz::bench_plot::Series;
    let mut out = Vec::new();
    for (rows, size, panel, names) in [
        (
            &v.structure,
            Size::Dofs,
            0usize,
            &["generation", "assembly", "factorisation", "flexibility"][..],
        ),
        (&v.lattice, Size::Boxes, 1, &["influence", "eigen", "eigen_dense"][..]),
    ] {
        for st in names {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|r| r.stage(st).map(|t| (size.of(r), t.s)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let slope = loglog_fit(&fit_points(rows, st, size)).map(|f| f.0);
            out.push(Series {
                panel,
                label: match slope {
                    Some(b) => format!("{st} (n^{b:.2})"),
                    None => st.to_string(),
                },
                points: pts,
            });
        }
        if panel == 1 {
            for kernel in ["quartic", "parabolic"] {
                let pts: Vec<(f64, f64)> = v
                    .dlm
                    .iter()
                    .filter(|r| r.kernel == kernel)
                    .map(|r| (r.boxes as f64, r.influence_s))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let slope = v.fits.get(&format!("doublet lattice/influence {kernel} vs boxes"));
                out.push(Series {
                    panel,
                    label: match slope {
                        Some(b) => format!("DLM influence, {kernel} (n^{b:.2})"),
                        None => format!("DLM influence, {kernel}"),
                    },
                    points: pts,
                });
            }
        }
        let mem: Vec<(f64, f64)> = rows.iter().map(|r| (size.of(r), r.peak_mib)).collect();
        let slope = loglog_fit(&mem).map(|f| f.0);
        out.push(Series {
            panel: 2 + panel,
            label: match slope {
                Some(b) => format!("peak MiB (n^{b:.2})"),
                None => "peak MiB".into(),
            },
            points: mem,
        });
    }
    out
}

/// The comparisons with other codes beside `bench.json` (`static_compare.json`,
/// `avl_compare.json` in `dir`); a missing or unreadable one is left out.
pub fn read_comparisons(dir: &Path) -> Comparisons {
    fn read<T: serde::de::DeserializeOwned>(p: PathBuf) -> Option<T> {
        std::fs::read_to_string(p)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
    }
    Comparisons {
        static_compare: read(dir.join("static_compare.json")),
        avl_compare: read(dir.join("avl_compare.json")),
    }
}

/// The deck end-to-end measurement beside `bench.json` (`e2e_deck.json`), if any.
pub fn read_deck_e2e(dir: &Path) -> Option<DeckEndToEnd> {
    std::fs::read_to_string(dir.join("e2e_deck.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
}

/// The ladder to run.
#[derive(Debug, Clone, Copy)]
pub struct LadderOptions {
    /// The short ladder (seconds).
    pub quick: bool,
    /// Largest structure (DOFs).
    pub max_dofs: usize,
    /// Largest lattice (boxes).
    pub max_boxes: usize,
}

/// Run the ladders, each size in a child of `exe` ([`spawn_size`]), and the convergence
/// study; `log` receives a line per size.
pub fn run_ladder(
    exe: &Path,
    o: &LadderOptions,
    comparisons: Comparisons,
    log: &mut dyn FnMut(&str),
) -> Result<BenchReport, JobError> {
    let started = Instant::now();
    let structure_levels: &[u32] = if o.quick {
        &[4, 8, 16]
    } else {
        &[4, 8, 16, 32, 64, 96, 120]
    };
    let lattice_levels: &[u32] = if o.quick {
        &[4, 8, 12]
    } else {
        &[4, 8, 12, 16, 24, 32, 40]
    };
    let mut structure = Vec::new();
    for &r in structure_levels.iter().filter(|r| est_dofs(**r) <= o.max_dofs) {
        // 24 strips x 5 boxes at every size: the flexibility is 120 right-hand sides.
        let v = spawn_size(exe, r, r / 4, r / 4, true)?;
        log(&row_line("structure", &v));
        structure.push(v);
    }
    let mut lattice = Vec::new();
    for &r in lattice_levels {
        let boxes = (6 * r * (r + 1)) as usize;
        if boxes > o.max_boxes || est_dofs(r) > o.max_dofs {
            continue;
        }
        let v = spawn_size(exe, r, 1, 1, boxes <= 1000)?;
        log(&row_line("lattice", &v));
        lattice.push(v);
    }
    let mut end_to_end = Vec::new();
    if !o.quick && est_dofs(40) <= o.max_dofs && 2160 <= o.max_boxes {
        for formed in [false, true] {
            let v = spawn_size(exe, 40, 1, 5, formed)?;
            log(&row_line(if formed { "e2e formed" } else { "e2e matrix-free" }, &v));
            end_to_end.push(v);
        }
    }
    let convergence = convergence(if o.quick { &[1, 2, 4] } else { &[1, 2, 4, 8, 16, 24] }, log)?;
    let dlm_rows = dlm::run(dlm::sizes(o.quick), if o.quick { 1 } else { 3 }, log)?;
    let flutter_row = if o.quick || est_dofs(flutter::FlutterSize::TARGET.level) > o.max_dofs {
        flutter::run(&flutter::FlutterSize::QUICK)?
    } else {
        flutter::run(&flutter::FlutterSize::TARGET)?
    };
    log(&flutter::line(&flutter_row));
    let gradient_row = gradient::run(
        if o.quick || gradient_dofs(&gradient::GradientSize::TARGET) > o.max_dofs {
            &gradient::GradientSize::QUICK
        } else {
            &gradient::GradientSize::TARGET
        },
    )?;
    log(&gradient::line(&gradient_row));
    let mut fits = fits(&structure, &lattice);
    fits.extend(dlm_fits(&dlm_rows));
    Ok(BenchReport {
        machine: Machine {
            threads: threads(),
            os: std::env::consts::OS.into(),
        },
        quick: o.quick,
        structure,
        lattice,
        end_to_end,
        fits,
        convergence,
        comparisons,
        dlm: dlm_rows,
        dlm_yardsticks: None,
        flutter: Some(flutter_row),
        gradient: Some(gradient_row),
        elapsed_s: started.elapsed().as_secs_f64(),
    })
}

/// The fitted exponents of the doublet-lattice stage: influence matrix (per kernel) and LU
/// against boxes.
pub fn dlm_fits(rows: &[rows::DlmRow]) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for kernel in ["quartic", "parabolic"] {
        let of = |f: fn(&rows::DlmRow) -> f64| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.kernel == kernel)
                .map(|r| (r.boxes as f64, f(r)))
                .filter(|(_, t)| *t >= 5e-3)
                .collect()
        };
        if let Some((b, _)) = loglog_fit(&of(|r| r.influence_s)) {
            out.insert(format!("doublet lattice/influence {kernel} vs boxes"), b);
        }
        if kernel == "quartic"
            && let Some((b, _)) = loglog_fit(&of(|r| r.lu_s))
        {
            out.insert("doublet lattice/LU vs boxes".into(), b);
        }
    }
    out
}

/// The doublet-lattice stage alone (`wingdiv bench --only dlm`): run it and put its rows and
/// exponents into the report of `dir` (`bench.json`; a report with only this stage when
/// there is none), keeping the other ladders as they were measured.
pub fn run_dlm_only(dir: &Path, quick: bool, log: &mut dyn FnMut(&str)) -> Result<BenchReport, JobError> {
    let started = Instant::now();
    let mut v = existing_or_empty(dir, quick)?;
    v.dlm = dlm::run(dlm::sizes(quick), if quick { 1 } else { 3 }, log)?;
    v.fits.retain(|k, _| !k.starts_with("doublet lattice/"));
    v.fits.extend(dlm_fits(&v.dlm));
    v.dlm_yardsticks = dlm::read_yardsticks(dir);
    log(&format!(
        "doublet-lattice stage: {:.1} s",
        started.elapsed().as_secs_f64()
    ));
    Ok(v)
}

/// Run the flutter end-to-end case alone (`wingdiv bench --only flutter`) and merge it into
/// `dir`/bench.json's report (or a new one): the issue's size, or [`flutter::FlutterSize::QUICK`].
pub fn run_flutter_only(dir: &Path, quick: bool, log: &mut dyn FnMut(&str)) -> Result<BenchReport, JobError> {
    let mut v = existing_or_empty(dir, quick)?;
    let row = flutter::run(if quick {
        &flutter::FlutterSize::QUICK
    } else {
        &flutter::FlutterSize::TARGET
    })?;
    log(&flutter::line(&row));
    v.flutter = Some(row);
    Ok(v)
}

/// Run the gradient case alone (`wingdiv bench --only gradient`) and merge it into
/// `dir`/bench.json's report (or a new one): the issue's size, or
/// [`gradient::GradientSize::QUICK`].
pub fn run_gradient_only(dir: &Path, quick: bool, log: &mut dyn FnMut(&str)) -> Result<BenchReport, JobError> {
    let mut v = existing_or_empty(dir, quick)?;
    let row = gradient::run(if quick {
        &gradient::GradientSize::QUICK
    } else {
        &gradient::GradientSize::TARGET
    })?;
    log(&gradient::line(&row));
    v.gradient = Some(row);
    Ok(v)
}

/// Grid DOFs of a gradient size (the generator's node count).
fn gradient_dofs(z: &gradient::GradientSize) -> usize {
    let rows = (z.n_bays * z.span_subdiv + 1) as usize;
    let cols = (z.chord_subdiv + 1) as usize;
    6 * 2 * rows * cols
}

/// The report in `dir`/bench.json, or an empty one.
fn existing_or_empty(dir: &Path, quick: bool) -> Result<BenchReport, JobError> {
    if dir.join("bench.json").exists() {
        return read_report(dir);
    }
    Ok(BenchReport {
        machine: Machine {
            threads: threads(),
            os: std::env::consts::OS.into(),
        },
        quick,
        structure: Vec::new(),
        lattice: Vec::new(),
        end_to_end: Vec::new(),
        fits: BTreeMap::new(),
        convergence: Vec::new(),
        comparisons: read_comparisons(dir),
        dlm: Vec::new(),
        dlm_yardsticks: None,
        flutter: None,
        gradient: None,
        elapsed_s: 0.0,
    })
}

/// One line on a measured size.
pub fn row_line(what: &str, v: &SizeRow) -> String {
    let cells: Vec<String> = report::STAGES
        .iter()
        .filter_map(|n| {
            v.stage(n).map(|t| {
                let tp = report::throughput(v, n).map_or(String::new(), |(x, u)| format!(", {x:.2e} {u}"));
                format!("{n} {:.3} s ({:.0} MiB{tp})", t.s, t.peak_mib)
            })
        })
        .collect();
    format!(
        "{what}: r = {}, {} DOFs, {} boxes, total {:.2} s, q_D = {:.4} psi: {}",
        v.level,
        v.dofs,
        v.boxes,
        v.total_s,
        v.q_psi.unwrap_or(f64::NAN),
        cells.join(", ")
    )
}

/// Read `bench.json` of `dir` (for `--report-only`), with the comparisons found there now.
pub fn read_report(dir: &Path) -> Result<BenchReport, JobError> {
    let p = dir.join("bench.json");
    let text = std::fs::read_to_string(&p).map_err(|e| usage(format!("reading {}: {e}", p.display())))?;
    let mut v: BenchReport =
        serde_json::from_str(&text).map_err(|e| usage(format!("{}: not a bench report: {e}", p.display())))?;
    v.comparisons = read_comparisons(dir);
    v.dlm_yardsticks = dlm::read_yardsticks(dir);
    Ok(v)
}

/// Write `bench.json` and the figure into `out`, and the Markdown report to `markdown`
/// (`None`: no report). Returns the files written.
pub fn write_outputs(v: &BenchReport, out: &Path, markdown: Option<&Path>) -> Result<Vec<PathBuf>, JobError> {
    std::fs::create_dir_all(out).map_err(|e| usage(format!("creating {}: {e}", out.display())))?;
    let json_path = out.join("bench.json");
    let text = serde_json::to_string_pretty(v).map_err(|e| usage(format!("bench.json: {e}")))?;
    wingdiv_core::fsio::write_atomic(&json_path, text.as_bytes())?;
    let mut files = vec![json_path];
    files.extend(wingdiv_viz::bench_plot::write_bench_plot(out, "bench_cost", &plot_series(v)).map_err(usage)?);
    if let Some(md_path) = markdown {
        let md = report::markdown(v, out, read_deck_e2e(out).as_ref());
        wingdiv_core::fsio::write_atomic(md_path, md.as_bytes())?;
        files.push(md_path.to_path_buf());
    }
    Ok(files)
}

/// A refined thesis wing written as a static deck for the solvers compared with.
#[derive(Debug, Clone)]
pub struct ExportOptions {
    /// Refinement r.
    pub level: u32,
    /// Spars.
    pub n_spars: u32,
    /// Skin element.
    pub skin_element: SkinElement,
    /// `aluminum` or `case1-thetaDEG` (10 plies at theta).
    pub skin: String,
    /// Forward sweep (deg).
    pub sweep_deg: f64,
}

fn skin_of(name: &str) -> Result<Skin, JobError> {
    if name == "aluminum" {
        return Ok(Skin::Aluminum);
    }
    if let Some(t) = name.strip_prefix("case1-theta") {
        let th: f64 = t
            .parse()
            .map_err(|_| usage(format!("--skin {name}: expected case1-thetaDEG")))?;
        return Ok(Skin::Plies(wingdiv_core::generate::bannerman::layup(1, th)));
    }
    Err(usage(format!(
        "--skin {name}: expected aluminum or case1-thetaDEG (e.g. case1-theta20)"
    )))
}

/// Write the wing of `o` to `path` as a static deck (one unit-load subcase per load point;
/// R3 constrained explicitly, as NASTRAN-95 needs); returns its grid and element counts.
pub fn export_deck(o: &ExportOptions, path: &Path) -> Result<(usize, usize), JobError> {
    let d = dims(o.level, o.n_spars);
    let problems = d.problems();
    if !problems.is_empty() {
        return Err(usage(format!(
            "--level {} --n-spars {}: {}",
            o.level,
            o.n_spars,
            problems.join("; ")
        )));
    }
    let wing = BannermanWing {
        sweep_deg: o.sweep_deg,
        skin: skin_of(&o.skin)?,
        skin_element: o.skin_element,
        mass: false,
    };
    let mut model = wing.model_with(&d)?;
    // Skins lie in planes of constant z and no element has drilling stiffness: constrain R3
    // explicitly, as NASTRAN-95 needs (wingdiv's and MYSTRAN's AUTOSPC find the same DOFs).
    let last = model.nodes.keys().next_back().map_or(1, |n| n.0);
    use wingdiv_core::Field as F;
    let spc = vec![
        F::Int(1),
        F::Int(6),
        F::Int(1),
        F::Str("THRU".into()),
        F::Int(last as i64),
    ];
    model.add_card(wingdiv_core::Card::new(
        "SPC1",
        spc,
        wingdiv_core::Source::generated("<bench>"),
    ))?;
    let mut case = CaseControl::default();
    case.global.spc = Some(1);
    case.global.outputs.push("DISP = ALL".into());
    case.global.title = Some(format!(
        "BANNERMAN WING REFINED {0}X{0}, {1} SPARS, SWEEP {2} DEG",
        o.level, o.n_spars, o.sweep_deg
    ));
    crate::jobs::thesis::write_unit_load_deck(path, case, &d.load_nodes(), &model)?;
    Ok((model.nodes.len(), model.elements.len()))
}
