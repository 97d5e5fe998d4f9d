//! The measured numbers of `wingdiv bench`, as written to `bench.json` and read back for the
//! report: typed, so the report reads fields, not strings looked up in a JSON tree.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Time and peak memory of one stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageTime {
    /// Wall time (s).
    pub s: f64,
    /// Peak resident memory during the stage (MiB; VmHWM reset before it).
    pub peak_mib: f64,
}

/// One size of a ladder, measured in its own process.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SizeRow {
    /// Refinement r (span_subdiv = chord_subdiv = r).
    pub level: u32,
    /// Span rows per strip of the lattice.
    pub row_step: u32,
    /// Chord columns per box of the lattice.
    pub col_step: u32,
    /// Grids.
    pub grids: usize,
    /// Elements.
    pub elements: usize,
    /// DOFs (6 per grid).
    pub dofs: usize,
    /// Solver DOFs.
    pub free_dofs: usize,
    /// Non-zeros of the stiffness factor.
    pub factor_nnz: usize,
    /// Aerodynamic boxes.
    pub boxes: usize,
    /// Threads available.
    pub threads: usize,
    /// Operator products of the Krylov-Schur eigen stage.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub krylov_products: Option<usize>,
    /// q_D of the dense eigendecomposition, where it ran (psi).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_dense_psi: Option<f64>,
    /// |q_Krylov - q_dense| / q_dense, where both ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub krylov_vs_dense: Option<f64>,
    /// Divergence dynamic pressure (psi), `None` where the wing does not diverge.
    pub q_psi: Option<f64>,
    /// Divergence speed at sea level (ft/s).
    pub speed_fts: Option<f64>,
    /// Everything from the generator to q_D in the child (s).
    pub total_s: f64,
    /// `total_s` without the stand-alone assembly and factorisation measurements (s): what a
    /// user waits.
    pub pipeline_s: f64,
    /// Peak memory of the child (MiB).
    pub peak_mib: f64,
    /// The stages by name.
    pub stages: BTreeMap<String, StageTime>,
    /// The child process' wall time, start to exit (s), set by the parent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub process_s: Option<f64>,
}

impl SizeRow {
    /// A stage's time and memory.
    pub fn stage(&self, name: &str) -> Option<StageTime> {
        self.stages.get(name).copied()
    }
}

/// One level of the convergence study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceLevel {
    /// Refinement r.
    pub level: u32,
    /// DOFs.
    pub dofs: usize,
    /// q_D (psi).
    pub q_psi: Option<f64>,
    /// Time of the case (s).
    pub s: f64,
}

/// q_D against refinement for one skin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceCase {
    /// `aluminum`, `case1` or `case2`.
    pub layup: String,
    /// `cquad2` or `cquad4`.
    pub skin_element: String,
    /// Fiber angle (deg).
    pub fiber_deg: f64,
    /// The levels, coarse first.
    pub levels: Vec<ConvergenceLevel>,
}

/// The machine the bench ran on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Machine {
    /// Threads available.
    pub threads: usize,
    /// Operating system.
    pub os: String,
}

/// `tools/bench/static_compare.json`: wingdiv's static solve against MYSTRAN and NASTRAN-95
/// on the same decks (written by `tools/bench/static_compare.py`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StaticCompare {
    /// One deck each.
    #[serde(default)]
    pub cases: Vec<StaticCompareCase>,
    /// A note on the measurement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// One deck of [`StaticCompare`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StaticCompareCase {
    /// The deck.
    #[serde(default)]
    pub deck: String,
    /// Its DOFs.
    #[serde(default)]
    pub dofs: u64,
    /// Its refinement.
    #[serde(default)]
    pub level: u32,
    /// Median wall time of wingdiv (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wingdiv_s: Option<f64>,
    /// Median wall time of MYSTRAN (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mystran_s: Option<f64>,
    /// Median wall time of NASTRAN-95 (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nastran95_s: Option<f64>,
    /// Largest relative difference of the displacements against MYSTRAN.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_rel_diff_mystran: Option<f64>,
    /// Why NASTRAN-95 gave no answer, if it did not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nastran95_error: Option<String>,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// `tools/bench/avl_compare.json`: the influence matrix and solve against AVL.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AvlCompare {
    /// One lattice each.
    #[serde(default)]
    pub cases: Vec<AvlCompareCase>,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// One lattice of [`AvlCompare`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AvlCompareCase {
    /// Sweep (deg).
    #[serde(default)]
    pub sweep_deg: f64,
    /// wingdiv's run.
    pub wingdiv: AvlRun,
    /// AVL's run.
    pub avl: AvlRun,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// One code's run in [`AvlCompareCase`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AvlRun {
    /// Boxes.
    #[serde(default)]
    pub n_boxes: u64,
    /// AIC assembly and solve (wingdiv, s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_total_s: Option<f64>,
    /// First run (AVL, s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_first_run_s: Option<f64>,
    /// Lift-curve slope (per rad).
    #[serde(default)]
    pub cl_alpha: f64,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// The comparisons with other codes found beside `bench.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Comparisons {
    /// Against MYSTRAN and NASTRAN-95.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_compare: Option<StaticCompare>,
    /// Against AVL.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avl_compare: Option<AvlCompare>,
}

/// `tools/bench/e2e_deck.json`: the end-to-end case from a deck through `wingdiv divergence`
/// (written by `tools/bench/e2e_deck.py --measure`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DeckEndToEnd {
    /// How the deck was made.
    #[serde(default)]
    pub deck: String,
    /// DOFs.
    #[serde(default)]
    pub dofs: u64,
    /// Boxes.
    #[serde(default)]
    pub boxes: u64,
    /// SPLINE1 cards.
    #[serde(default)]
    pub splines: u64,
    /// Threads.
    #[serde(default)]
    pub threads: u64,
    /// Each run's wall time (s).
    #[serde(default)]
    pub runs_s: Vec<f64>,
    /// Their median (s).
    pub median_s: f64,
    /// Median stage times (`WINGDIV_TIMING`), as (stage, s) pairs.
    #[serde(default)]
    pub stages_median_s: Vec<(String, f64)>,
    /// q_D (psi).
    pub q_psi: f64,
    /// U_D (ft/s).
    pub speed_fts: f64,
    /// The same deck forced dense.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dense: Option<DenseRun>,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// The forced-dense run of [`DeckEndToEnd`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DenseRun {
    /// Wall time (s).
    pub wall_s: f64,
    /// |q_dense - q| / q.
    pub q_rel_diff: f64,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// One (size, kernel) of the doublet-lattice stage (`bench::dlm`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DlmRow {
    /// Boxes.
    pub boxes: usize,
    /// Strips.
    pub nspan: usize,
    /// Chordwise boxes per strip.
    pub nchord: usize,
    /// `quartic` or `parabolic`.
    pub kernel: String,
    /// Wall time of the complex influence matrix (s).
    pub influence_s: f64,
    /// CPU time of it (s), where measurable.
    pub influence_cpu_s: Option<f64>,
    /// Wall time of its LU (s).
    pub lu_s: f64,
    /// CPU time of the LU (s), where measurable.
    pub lu_cpu_s: Option<f64>,
    /// Relative residual of one solve with the LU (a check that it factors).
    pub residual: f64,
    /// Peak resident memory during the row (MiB).
    pub peak_mib: f64,
    /// Threads available.
    pub threads: usize,
}

/// One size of the yardstick measurement (`tools/reference/dlm/timing_reference.py`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DlmYardstickRow {
    /// Boxes.
    pub boxes: usize,
    /// PanelAero's D (VLM + DLM), quartic kernel (s).
    #[serde(rename = "panelaero_quartic_D_s")]
    pub panelaero_quartic_s: f64,
    /// PanelAero's D, parabolic kernel (s).
    #[serde(rename = "panelaero_parabolic_D_s")]
    pub panelaero_parabolic_s: f64,
    /// numpy's inverse of D (s).
    pub numpy_inverse_s: f64,
    /// NASTRAN-95's whole run (s).
    pub nastran95_run_s: f64,
    /// NASTRAN-95's run minus that of a 2-box deck (start-up, input) (s).
    pub nastran95_minus_startup_s: f64,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// The yardsticks of the doublet-lattice stage (`dlm_yardsticks.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DlmYardsticks {
    /// One row per size.
    pub rows: Vec<DlmYardstickRow>,
    /// Fields this report does not read (versions, load), kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// One deck of the flutter yardstick (`tools/bench/flutter_yardstick.py`): the same SOL 145
/// deck through NASTRAN-95 and `wingdiv flutter`, both timed on this machine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlutterYardstickRow {
    /// The deck (file stem).
    pub deck: String,
    /// DOFs of the deck (6 per grid).
    pub dofs: usize,
    /// Doublet-lattice boxes.
    pub boxes: usize,
    /// Modes of the flutter basis.
    pub modes: usize,
    /// NASTRAN-95's whole run, median (s).
    pub nastran95_s: f64,
    /// `wingdiv flutter DECK --json`, median (s).
    pub wingdiv_s: f64,
    /// Their flutter speeds (deck units), where both found one.
    #[serde(default)]
    pub nastran95_flutter: Option<f64>,
    /// wingdiv's.
    #[serde(default)]
    pub wingdiv_flutter: Option<f64>,
    /// Fields this report does not read, kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// The flutter yardsticks (`flutter_yardstick.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlutterYardsticks {
    /// One row per deck.
    pub rows: Vec<FlutterYardstickRow>,
    /// Fields this report does not read (versions, load), kept.
    #[serde(flatten)]
    pub other: BTreeMap<String, serde_json::Value>,
}

/// Everything `bench.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// The machine.
    pub machine: Machine,
    /// Whether the short ladder ran.
    pub quick: bool,
    /// The structure ladder.
    pub structure: Vec<SizeRow>,
    /// The lattice ladder.
    pub lattice: Vec<SizeRow>,
    /// The end-to-end case (matrix-free, then formed).
    pub end_to_end: Vec<SizeRow>,
    /// Fitted exponents by `ladder/stage vs size`.
    pub fits: BTreeMap<String, f64>,
    /// q_D against refinement.
    pub convergence: Vec<ConvergenceCase>,
    /// The comparisons with other codes.
    #[serde(default)]
    pub comparisons: Comparisons,
    /// The doublet-lattice stage (empty in reports from before it).
    #[serde(default)]
    pub dlm: Vec<DlmRow>,
    /// Its yardsticks (PanelAero, NASTRAN-95), read beside `bench.json`.
    #[serde(default)]
    pub dlm_yardsticks: Option<DlmYardsticks>,
    /// The flutter end-to-end case (`bench::flutter`; absent in reports from before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flutter: Option<FlutterRow>,
    /// The gradient case (`bench::gradient`; absent in reports from before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gradient: Option<GradientRow>,
    /// Wall time of the whole bench (s).
    pub elapsed_s: f64,
}

/// The gradient case (`bench::gradient`): `dq_D/dp` in 100 parameters against one analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradientRow {
    /// Bays of the wing (one parameter each).
    pub n_bays: u32,
    /// Elements per bay along the span.
    pub span_subdiv: u32,
    /// Elements across the chord.
    pub chord_subdiv: u32,
    /// Grid DOFs.
    pub dofs: usize,
    /// Parameters differentiated.
    pub params: usize,
    /// Threads.
    pub threads: usize,
    /// One divergence analysis, input to q_D (s).
    pub analysis_s: f64,
    /// The analysis with the gradient (s).
    pub with_gradient_s: f64,
    /// The gradient alone: the difference (s).
    pub gradient_s: f64,
    /// gradient / analysis.
    pub ratio: f64,
    /// q_D (psi).
    pub q_psi: Option<f64>,
    /// The sum of the per-bay derivatives: dq_psi/d(fiber_deg) of the whole skin (psi/deg).
    pub sum_dq_psi_d_fiber_deg: f64,
}

/// The flutter end-to-end case (`bench::flutter`): input to flutter speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlutterRow {
    /// Refinement r of the wing box.
    pub level: u32,
    /// DOFs (6 per grid).
    pub dofs: usize,
    /// Solver DOFs.
    pub free_dofs: usize,
    /// Doublet-lattice boxes.
    pub boxes: usize,
    /// Natural modes in the basis.
    pub modes: usize,
    /// Reduced frequencies of the Q_hh table.
    pub k_values: usize,
    /// Velocities of the PK sweep.
    pub velocities: usize,
    /// Threads available.
    pub threads: usize,
    /// Stage times: input, structure (generation, assembly, factorisation), modes, spline,
    /// gaf (Q_hh at every k), pk (the sweep, crossings root-found).
    pub stages: BTreeMap<String, StageTime>,
    /// Everything from the study text to the flutter speed (s).
    pub total_s: f64,
    /// Lowest flutter crossing (ft/s), `None` if none in range.
    pub flutter_speed_fts: Option<f64>,
    /// Its frequency (Hz).
    pub flutter_hz: Option<f64>,
    /// The basis' divergence crossing (ft/s), if any.
    pub divergence_speed_fts: Option<f64>,
    /// The natural frequencies of the basis (Hz).
    pub natural_hz: Vec<f64>,
    /// Peak resident memory over the stages (MiB).
    pub peak_mib: f64,
}
