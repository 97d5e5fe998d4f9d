//! The messages of the recording, one type per channel, and their conversions from the
//! result types of [`wingdiv_core::results`]. Their JSON Schemas are derived from these types
//! ([`super::schemas`]).

use super::FORMAT_VERSION;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use wingdiv_core::results::{
    CaseFlutter, CaseResult, ClaimResult, DivergenceMode, ElementShape, FlutterBranch, FlutterCrossing, FlutterShape,
    GridShape, LayupKind, RootKind, SkinElement, SkinKind, SplineKind, StudyInfo, Symmetry, Verdict,
};

/// `/study`: what the study is (the fields of [`StudyInfo`]), and which program wrote it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct StudyMessage {
    /// [`FORMAT_VERSION`] of the writer.
    pub format_version: u32,
    /// `wingdiv <version>`.
    pub writer: String,
    /// The study's name.
    pub name: String,
    /// Unit system, e.g. `in-lbf-s`.
    pub units: String,
    /// Pressure unit of `q`.
    pub pressure_unit: String,
    /// Speed unit of `speed`.
    pub speed_unit: String,
    /// Air density, slug/ft³.
    pub density_slug_ft3: f64,
    /// Output directory as the study gave it.
    pub output_dir: String,
    /// Number of cases in the study (the recording holds fewer when cancelled).
    pub n_cases: usize,
    /// Sinks the study asked for.
    pub sinks: Vec<String>,
    /// The study file's description.
    pub description: String,
    /// Non-default aero-model settings.
    pub aero_settings: Vec<String>,
}

/// `/case/definition`: the parameters of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct CaseDefinitionMessage {
    /// Stable case index (0-based).
    pub index: usize,
    /// Case label.
    pub case: String,
    /// Skin material.
    pub skin: SkinKind,
    /// Skin element (`-` where the source has none).
    #[serde(with = "wingdiv_core::results::dash_name")]
    #[schemars(with = "String")]
    pub skin_element: Option<SkinElement>,
    /// Layup (`-` where the case has none).
    #[serde(with = "wingdiv_core::results::dash_name")]
    #[schemars(with = "String")]
    pub layup: Option<LayupKind>,
    /// Forward sweep (deg).
    pub sweep_deg: f64,
    /// Fiber angle (deg), null without fibers.
    pub fiber_deg: Option<f64>,
    /// Aero model.
    pub aero: String,
    /// Spline.
    pub spline: SplineKind,
    /// Symmetry.
    pub symmetry: Symmetry,
    /// Mach number.
    pub mach: f64,
    /// Further parameters, as text.
    pub params: BTreeMap<String, String>,
}

/// One root of the divergence eigenproblem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RootMessage {
    /// Real part of q (model pressure unit).
    pub q: f64,
    /// `divergence`, `negative` or `complex`.
    pub kind: RootKind,
    /// Imaginary part of q.
    pub imag: f64,
    /// Whether the root passed its residual check (absent in old recordings: true).
    #[serde(default = "root_converged_default")]
    pub converged: bool,
}

fn root_converged_default() -> bool {
    true
}

/// The mode shape arrays of a case, on the nodes and boxes of a [`ModelMessage`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ModeMessage {
    /// The [`ModelMessage::model`] id the arrays refer to.
    pub model: u32,
    /// Box angles of attack (rad), largest +1, box order.
    pub box_angles: Vec<f64>,
    /// Translations of the model's nodes (basic axes), node order.
    pub translations: Vec<[f64; 3]>,
    /// Lift of each box at q_D for this mode (`q_D · A · α`, model force unit), box order.
    #[serde(default)]
    pub box_forces: Vec<f64>,
    /// Whether the study stores the mode in results.json (`[output] modes = true`); false when
    /// it was computed for the recordings only. Recordings without the key stored it.
    #[serde(default = "stored_default")]
    pub stored: bool,
    /// The structure's lowest natural modes (`[output] natural_modes = N`), lowest first.
    #[serde(default)]
    pub natural_modes: Vec<NaturalModeMessage>,
}

fn stored_default() -> bool {
    true
}

/// One natural mode of a case's structure, on the nodes of a [`ModelMessage`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct NaturalModeMessage {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Eigenvalue ω² ((rad/s)²).
    pub eigenvalue: f64,
    /// Translations of the model's nodes (basic axes, largest 1), node order.
    pub translations: Vec<[f64; 3]>,
}

/// `/case/result`: the divergence answer of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct CaseResultMessage {
    /// Stable case index (0-based), as in `/case/definition`.
    pub index: usize,
    /// Case label.
    pub case: String,
    /// Whether the case diverges.
    pub diverges: bool,
    /// Divergence dynamic pressure (model pressure unit).
    pub q: Option<f64>,
    /// The same in psi.
    pub q_psi: Option<f64>,
    /// Divergence speed U_D in ft/s.
    pub speed_fts: Option<f64>,
    /// U_D in the study's speed unit.
    pub speed: Option<f64>,
    /// The lowest roots, divergence roots first.
    pub roots: Vec<RootMessage>,
    /// The divergence mode, when the study asks for modes and the case diverges.
    pub mode: Option<ModeMessage>,
    /// The divergence sensitivities by results.csv column (`dq_psi_d_<name>`, psi per unit;
    /// null where the case has none), with `[output] sensitivities`.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub sensitivities: std::collections::BTreeMap<String, Option<f64>>,
    /// Why the sensitivities are missing (a repeated root), if they are.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity_note: Option<String>,
    /// Why the case failed, if it did.
    pub error: Option<String>,
}

/// `/case/flutter`: the flutter analysis of one case (`[output] flutter = true`), the fields of
/// [`CaseFlutter`] with its flutter mode on the nodes of a [`ModelMessage`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FlutterMessage {
    /// Stable case index (0-based), as in `/case/definition`.
    pub index: usize,
    /// Case label.
    pub case: String,
    /// `PK`, `PKNL`, `K` or `KE`.
    pub method: String,
    /// The unsteady aero model.
    pub aero: String,
    /// Mach number.
    pub mach: f64,
    /// Density (model mass / length³).
    pub density: f64,
    /// Reference chord of k (model length).
    pub ref_chord: f64,
    /// Natural frequencies of the modal basis (Hz).
    pub natural_hz: Vec<f64>,
    /// The lowest flutter crossing (null: none in the velocity range).
    pub flutter: Option<FlutterCrossing>,
    /// The modal basis' lowest divergence crossing.
    pub divergence: Option<FlutterCrossing>,
    /// Every crossing, lowest velocity first.
    pub crossings: Vec<FlutterCrossing>,
    /// The V-g-f branches.
    pub branches: Vec<FlutterBranch>,
    /// What the analysis noticed.
    pub notes: Vec<String>,
    /// Whether results.json stores the branches (`[output] modes = true`).
    pub stored: bool,
    /// The flutter mode at the lowest flutter crossing, if drawn.
    pub shape: Option<FlutterShapeMessage>,
}

/// A flutter mode on a model's nodes: translation `real + i imag` (largest |u| = 1), drawn at
/// phase φ as `real cos φ - imag sin φ`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FlutterShapeMessage {
    /// The [`ModelMessage::model`] id.
    pub model: u32,
    /// Real part per node (basic axes), node order.
    pub real: Vec<[f64; 3]>,
    /// Imaginary part per node, node order.
    pub imag: Vec<[f64; 3]>,
}

impl FlutterMessage {
    /// The message of a case's analysis, its shape on model `model` (if drawn).
    pub fn from_flutter(index: usize, case: &str, f: &CaseFlutter, model: Option<u32>) -> FlutterMessage {
        FlutterMessage {
            index,
            case: case.to_string(),
            method: f.method.clone(),
            aero: f.aero.clone(),
            mach: f.mach,
            density: f.density,
            ref_chord: f.ref_chord,
            natural_hz: f.natural_hz.clone(),
            flutter: f.flutter.clone(),
            divergence: f.divergence.clone(),
            crossings: f.crossings.clone(),
            branches: f.branches.clone(),
            notes: f.notes.clone(),
            stored: f.stored,
            shape: match (&f.shape, model) {
                (Some(s), Some(model)) => Some(FlutterShapeMessage {
                    model,
                    real: s.grids.iter().map(|g| g.t).collect(),
                    imag: s.imag.clone(),
                }),
                _ => None,
            },
        }
    }
}

/// One element's connectivity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ElementMessage {
    /// Element id.
    pub id: u32,
    /// Card name.
    pub card: String,
    /// Node ids in element order.
    pub grids: Vec<u32>,
}

/// `/model`: one structural and aerodynamic geometry (nodes, elements, boxes), written the
/// first time a case's mode uses it; later modes refer to it by `model`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ModelMessage {
    /// Id of this geometry within the recording (0, 1, ...).
    pub model: u32,
    /// The index of the first case that uses it.
    pub first_case: usize,
    /// Node ids.
    pub node_ids: Vec<u32>,
    /// Undeformed node positions (basic axes, model length unit), node order.
    pub node_positions: Vec<[f64; 3]>,
    /// Elements.
    pub elements: Vec<ElementMessage>,
    /// Box force points (basic), box order.
    pub box_points: Vec<[f64; 3]>,
    /// Box corners (inboard LE, outboard LE, outboard TE, inboard TE; basic), box order.
    pub box_corners: Vec<[[f64; 3]; 4]>,
}

/// A case's U_D ratio, known only when the study has finished.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RatioMessage {
    /// Case index.
    pub index: usize,
    /// U_D(θ) / U_D(θ = 0), null where undefined.
    pub ratio: Option<f64>,
}

/// One thesis claim and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ClaimMessage {
    /// Identifier.
    pub id: String,
    /// The claim.
    pub claim: String,
    /// `holds`, `does_not_hold` or `not_evaluated`.
    #[schemars(regex(pattern = r"^(holds|does_not_hold|not_evaluated)$"))]
    pub verdict: String,
    /// Deciding facts.
    pub evidence: Vec<String>,
}

/// `/study/summary`: the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct SummaryMessage {
    /// Whether the run was cancelled.
    pub cancelled: bool,
    /// Wall-clock time of the cases (s).
    pub elapsed_s: f64,
    /// Number of finished cases.
    pub n_results: usize,
    /// Ratios of every finished case, in case order.
    pub ratios: Vec<RatioMessage>,
    /// Thesis claims.
    pub claims: Vec<ClaimMessage>,
}

/// A time in Foxglove's form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Timestamp {
    /// Seconds since the Unix epoch.
    pub sec: u32,
    /// Nanoseconds.
    pub nsec: u32,
}

/// `/log`: a log line or warning, in Foxglove's `foxglove.Log` form (level 2 = info,
/// 3 = warning), so Foxglove's Log panel shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct LogMessage {
    /// When it was logged.
    pub timestamp: Timestamp,
    /// 2 info, 3 warning (Foxglove's levels 0..5).
    #[schemars(range(max = 5))]
    pub level: u8,
    /// The text.
    pub message: String,
    /// `wingdiv`.
    pub name: String,
    /// Unused (empty).
    pub file: String,
    /// Unused (0).
    pub line: u32,
}

/// Log level of informational lines.
pub const LEVEL_INFO: u8 = 2;
/// Log level of warnings.
pub const LEVEL_WARNING: u8 = 3;

impl StudyMessage {
    /// From the core type.
    pub fn from_info(i: &StudyInfo) -> StudyMessage {
        StudyMessage {
            format_version: FORMAT_VERSION,
            writer: format!("wingdiv {}", env!("CARGO_PKG_VERSION")),
            name: i.name.clone(),
            units: i.units.clone(),
            pressure_unit: i.pressure_unit.clone(),
            speed_unit: i.speed_unit.clone(),
            density_slug_ft3: i.density_slug_ft3,
            output_dir: i.output_dir.clone(),
            n_cases: i.n_cases,
            sinks: i.sinks.clone(),
            description: i.description.clone(),
            aero_settings: i.aero_settings.clone(),
        }
    }

    /// Back to the core type.
    pub fn to_info(&self) -> StudyInfo {
        StudyInfo {
            name: self.name.clone(),
            units: self.units.clone(),
            pressure_unit: self.pressure_unit.clone(),
            speed_unit: self.speed_unit.clone(),
            density_slug_ft3: self.density_slug_ft3,
            output_dir: self.output_dir.clone(),
            n_cases: self.n_cases,
            sinks: self.sinks.clone(),
            description: self.description.clone(),
            aero_settings: self.aero_settings.clone(),
        }
    }
}

impl CaseDefinitionMessage {
    /// The definition part of a result.
    pub fn from_result(r: &CaseResult) -> CaseDefinitionMessage {
        CaseDefinitionMessage {
            index: r.index,
            case: r.case.clone(),
            skin: r.skin,
            skin_element: r.skin_element,
            layup: r.layup,
            sweep_deg: r.sweep_deg,
            fiber_deg: r.fiber_deg,
            aero: r.aero.clone(),
            spline: r.spline,
            symmetry: r.symmetry,
            mach: r.mach,
            params: r.params.clone(),
        }
    }
}

impl ModelMessage {
    /// The geometry of a mode, as model `model` first used by case `first_case`.
    pub fn from_mode(model: u32, first_case: usize, m: &DivergenceMode) -> ModelMessage {
        ModelMessage::from_parts(model, first_case, &m.grids, &m.elements, &m.box_points, &m.box_corners)
    }

    /// The geometry of a flutter mode, as model `model` first used by case `first_case`.
    pub fn from_flutter_shape(model: u32, first_case: usize, s: &FlutterShape) -> ModelMessage {
        ModelMessage::from_parts(model, first_case, &s.grids, &s.elements, &s.box_points, &s.box_corners)
    }

    fn from_parts(
        model: u32,
        first_case: usize,
        grids: &[GridShape],
        elements: &[ElementShape],
        box_points: &[[f64; 3]],
        box_corners: &[[[f64; 3]; 4]],
    ) -> ModelMessage {
        ModelMessage {
            model,
            first_case,
            node_ids: grids.iter().map(|g| g.grid).collect(),
            node_positions: grids.iter().map(|g| g.x).collect(),
            elements: elements
                .iter()
                .map(|e| ElementMessage {
                    id: e.id,
                    card: e.card.clone(),
                    grids: e.grids.clone(),
                })
                .collect(),
            box_points: box_points.to_vec(),
            box_corners: box_corners.to_vec(),
        }
    }

    /// The nodes with translations `t` (node order), back as grids.
    pub fn grids(&self, t: &[[f64; 3]]) -> Vec<GridShape> {
        self.node_ids
            .iter()
            .zip(&self.node_positions)
            .zip(t)
            .map(|((g, x), t)| GridShape { grid: *g, x: *x, t: *t })
            .collect()
    }

    /// The elements, back as the core type.
    pub fn element_shapes(&self) -> Vec<ElementShape> {
        self.elements
            .iter()
            .map(|e| ElementShape {
                id: e.id,
                card: e.card.clone(),
                grids: e.grids.clone(),
            })
            .collect()
    }

    /// Whether `m` has this geometry (ignoring the ids).
    pub(super) fn same_geometry(&self, other: &ModelMessage) -> bool {
        self.node_ids == other.node_ids
            && self.node_positions == other.node_positions
            && self.elements == other.elements
            && self.box_points == other.box_points
            && self.box_corners == other.box_corners
    }
}

/// The name of a verdict in the recording.
pub fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::DoesNotHold => "does_not_hold",
        Verdict::NotEvaluated => "not_evaluated",
    }
}

impl ClaimMessage {
    /// From the core type.
    pub fn from_claim(c: &ClaimResult) -> ClaimMessage {
        ClaimMessage {
            id: c.id.clone(),
            claim: c.claim.clone(),
            verdict: verdict_name(c.verdict).into(),
            evidence: c.evidence.clone(),
        }
    }
}
