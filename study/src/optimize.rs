//! `wingdiv optimize`: the layup that maximises the divergence speed, by SLSQP with the
//! analytic sensitivities ([`crate::sensitivity`]), from several starting points.
//!
//! ```toml
//! [optimize]
//! variables = ["fiber_deg"]     # or ply angles ["ply1_deg", "ply2_deg", ...] (not both)
//! lower = -90.0                 # deg: one bound for every variable, or one per variable
//! upper = 90.0
//! starts = [0, 30, 60]          # one variable: values; several: a list of lists
//! speed_limit = 2500.0          # the study's speed unit: U_D above it (or no divergence at
//!                               # all) counts as "divergence eliminated up to the limit"
//! max_evaluations = 80          # per start
//! tolerance = 1e-8              # relative change of the objective that stops a run
//! regions = 3                   # with variables = ["fiber_deg"]: one fiber angle per spanwise
//!                               # region (equal runs of bays from the root), named
//!                               # fiber_deg_r1_of_3, ...
//! max_region_change = 15.0      # deg: |θ_r - θ_r+1| <= 15 between neighbouring regions
//! objective = "divergence"      # maximise U_D (default), or "divergence_and_flutter": maximise
//!                               # the lower of U_D and U_F (needs [flutter])
//! min_flutter_speed = 1000.0    # the study's speed unit: the constraint U_F >= it (needs
//!                               # [flutter]; a design without flutter below the speed limit
//!                               # meets it)
//! max_mass_ratio = 1.0          # the constraint: the wing's mass at most this times the case's
//!                               # own (with member sizes among the variables, e.g.
//!                               # variables = ["fiber_deg", "t_ply_in", "a_spar_cap_in2"],
//!                               # lower and upper then one per variable, in the study's units)
//! ```
//! Every case of the study's `[[cases]]` is optimised on its own (a composite layup of the
//! generated wing: its fiber angle, or its plies' angles with the rest of its layup fixed).
//!
//! ```text
//!   objective  maximise min(U_D, U_limit) / U_limit     (U_D = sqrt(2 q_D / rho))
//!              or min(U_D, U_F, U_limit) / U_limit: as the epigraph, maximise t subject to
//!              t <= min(U_D, U_limit) / U_limit and t <= min(U_F, U_limit) / U_limit
//!   flutter    U_F of the study's [flutter] analysis (no crossing up to the limit: U_F counts
//!              as the limit; the velocities must reach it); min_flutter_speed adds
//!              (U_min - min(U_F, U_limit)) / U_limit <= 0
//!   mass       m = the lumped mass of every element (the generator's mass model), exact
//!              derivative in a member size from four models (a cubic in the size, as the
//!              stiffness); max_mass_ratio adds m / m_case - ratio <= 0
//!   scaling    with member sizes, SLSQP works on each variable scaled to [0, 1] by its bounds
//!              (a thickness and an angle differ by four orders of magnitude)
//!   gradient   dU_D/dz = U_D / (2 q_D) dq_D/dz, dq_D/dz by the adjoint; dU_F/dz by the PK
//!              eigenvalue derivative (crate::flutter_sensitivity); 0 where capped
//!   optimiser  SLSQP (Kraft 1988; the `slsqp` crate, a pure-Rust port of NLopt's): the
//!              sequential quadratic programming method of scipy's and OpenMDAO's default
//!              drivers, with bounds and (later) constraints, and gradients supplied
//!   KKT        the projected gradient (components pushing out of an active bound dropped);
//!              for the lower of two speeds, the smallest convex combination of the two
//!              projected gradients where both are active (Clarke stationarity)
//! ```
//! A run whose root has no derivative (repeated, or CQUAD4 skins) stops with that note.

use crate::expand::{CaseSpec, Layup};
use crate::sensitivity::Param;
use crate::values::{Located, located, numbers};
use crate::{Study, run_case};
use serde::{Deserialize, Serialize};
use toml::{Spanned, Value};
use wingdiv_core::error::ErrorClass;

/// `[optimize]`, as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeTable {
    /// Design variables (sensitivity parameters).
    pub variables: Spanned<Vec<String>>,
    /// Lower bounds (deg).
    pub lower: Option<Spanned<Value>>,
    /// Upper bounds (deg).
    pub upper: Option<Spanned<Value>>,
    /// Starting points.
    pub starts: Option<Spanned<Value>>,
    /// The speed limit (study speed unit).
    pub speed_limit: Spanned<f64>,
    /// Objective evaluations per start.
    pub max_evaluations: Option<Spanned<i64>>,
    /// Relative objective change that stops a run.
    pub tolerance: Option<Spanned<f64>>,
    /// The objective: `divergence` (default) or `divergence_and_flutter`.
    pub objective: Option<Spanned<String>>,
    /// The flutter constraint U_F >= it (study speed unit).
    pub min_flutter_speed: Option<Spanned<f64>>,
    /// Spanwise regions of the skin, each with its own fiber angle (with `variables =
    /// ["fiber_deg"]`; default 1).
    pub regions: Option<Spanned<i64>>,
    /// The largest change of fiber angle between neighbouring regions (deg; default none).
    pub max_region_change: Option<Spanned<f64>>,
    /// The mass constraint: at most this times the case's own mass.
    pub max_mass_ratio: Option<Spanned<f64>>,
}

/// The optimisation request, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimize {
    /// Variable names, as in `[output] sensitivities`.
    pub variables: Vec<String>,
    /// Lower bounds (deg).
    pub lower: Vec<f64>,
    /// Upper bounds (deg).
    pub upper: Vec<f64>,
    /// Starting points (`None`: the case's own angles).
    pub starts: Option<Vec<Vec<f64>>>,
    /// The speed limit (ft/s).
    pub speed_limit_fts: f64,
    /// Evaluations per start.
    pub max_evaluations: usize,
    /// Relative objective change that stops a run.
    pub tolerance: f64,
    /// Spanwise regions (1: the whole skin; more: `fiber_deg_r<j>_of_<n>` variables).
    pub regions: usize,
    /// The largest change of angle between neighbouring regions (deg).
    pub max_region_change: Option<f64>,
    /// What is maximised.
    pub objective: Objective,
    /// The flutter constraint U_F >= it (ft/s).
    pub min_flutter_speed_fts: Option<f64>,
    /// The mass constraint m <= it times the case's own mass.
    pub max_mass_ratio: Option<f64>,
}

/// What the optimiser maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// min(U_D, U_limit).
    Divergence,
    /// min(U_D, U_F, U_limit).
    DivergenceAndFlutter,
}

impl Objective {
    /// The study-file name.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Divergence => "divergence",
            Objective::DivergenceAndFlutter => "divergence_and_flutter",
        }
    }
}

impl Optimize {
    /// Whether the optimisation needs the flutter analysis.
    pub fn needs_flutter(&self) -> bool {
        self.objective == Objective::DivergenceAndFlutter || self.min_flutter_speed_fts.is_some()
    }

    /// Check `[optimize]` (with the study's `[flutter]`, if any); problems are pushed with
    /// their positions.
    pub fn parse(
        t: &OptimizeTable,
        fts_per_speed: f64,
        flutter: Option<&crate::flutter_file::StudyFlutter>,
        problems: &mut Vec<Located>,
    ) -> Option<Optimize> {
        let n0 = problems.len();
        let at = t.variables.span().start;
        let regions = match &t.regions {
            None => 1,
            Some(r) if (1..=50).contains(r.get_ref()) => *r.get_ref() as usize,
            Some(r) => {
                problems.push(located(
                    r.span().start,
                    ErrorClass::Range,
                    format!(
                        "[optimize] regions = {}: expected 1 to 50 (at most one per bay)",
                        r.get_ref()
                    ),
                ));
                1
            }
        };
        if regions > 1 && t.variables.get_ref() != &["fiber_deg".to_string()] {
            problems.push(located(
                t.regions.as_ref().map_or(at, |r| r.span().start),
                ErrorClass::Unsupported,
                "[optimize] regions: per-region designs take variables = [\"fiber_deg\"] (one fiber angle per region); \
                 per-region ply angles are not implemented",
            ));
        }
        let max_region_change = t.max_region_change.as_ref().map(|m| *m.get_ref());
        if let Some(m) = &t.max_region_change
            && !(m.get_ref().is_finite() && *m.get_ref() > 0.0 && regions > 1)
        {
            problems.push(located(
                m.span().start,
                ErrorClass::Range,
                format!(
                    "[optimize] max_region_change = {}: expected a positive angle, with regions = 2 or more",
                    m.get_ref()
                ),
            ));
        }
        // The design variables: the names as given, or one fiber angle per region.
        let expanded: Vec<String> = if regions > 1 {
            (1..=regions).map(|j| format!("fiber_deg_r{j}_of_{regions}")).collect()
        } else {
            t.variables.get_ref().clone()
        };
        let names = &expanded;
        if names.is_empty() {
            problems.push(located(
                at,
                ErrorClass::Missing,
                "[optimize] variables: give at least one",
            ));
        }
        let params: Vec<Option<Param>> = names.iter().map(|n| Param::parse(n)).collect();
        for (n, p) in names.iter().zip(&params) {
            if p.is_none() {
                problems.push(located(
                    at,
                    ErrorClass::Range,
                    format!("[optimize] variables: '{n}' is not a design variable; expected fiber_deg or ply<k>_deg"),
                ));
            }
        }
        let sizes = params.iter().any(|p| matches!(p, Some(Param::Dimension(_))));
        let angles_n = params
            .iter()
            .filter(|p| !matches!(p, Some(Param::Dimension(_))))
            .count();
        if params.contains(&Some(Param::FiberDeg)) && angles_n > 1 {
            problems.push(located(
                at,
                ErrorClass::Range,
                "[optimize] variables: fiber_deg moves the plies that follow it; optimise either it alone or ply angles",
            ));
        }
        if sizes && (regions > 1 || params.iter().any(|p| matches!(p, Some(Param::FiberRegion { .. })))) {
            problems.push(located(
                at,
                ErrorClass::Unsupported,
                "[optimize] variables: member sizes with per-region angles are not implemented (sizes go with fiber_deg \
                 or ply angles)",
            ));
        }
        let per_variable = |v: &Option<Spanned<Value>>| match v.as_ref().map(|v| v.get_ref()) {
            Some(Value::Array(a)) => a.len() == names.len(),
            _ => false,
        };
        if sizes && !(per_variable(&t.lower) && per_variable(&t.upper)) {
            problems.push(located(
                t.lower.as_ref().map_or(at, |v| v.span().start),
                ErrorClass::Missing,
                format!(
                    "[optimize]: with member sizes among the variables give lower and upper one per variable ({} values, \
                     in the units of each: deg for angles, the study's length units for sizes)",
                    names.len()
                ),
            ));
        }
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        if sorted.len() != names.len() {
            problems.push(located(
                at,
                ErrorClass::Range,
                "[optimize] variables: a variable is listed twice",
            ));
        }
        let n = names.len().max(1);
        let bound = |key: &str, v: &Option<Spanned<Value>>, default: f64, problems: &mut Vec<Located>| -> Vec<f64> {
            let Some(v) = v else {
                return vec![default; n];
            };
            match numbers(&format!("[optimize] {key}"), v) {
                Ok(x) if x.len() == 1 => vec![x[0]; n],
                Ok(x) if x.len() == n => x,
                Ok(x) => {
                    problems.push(located(
                        v.span().start,
                        ErrorClass::Range,
                        format!(
                            "[optimize] {key}: {} values for {n} variables; give one or one per variable",
                            x.len()
                        ),
                    ));
                    vec![default; n]
                }
                Err(e) => {
                    problems.push(e);
                    vec![default; n]
                }
            }
        };
        let lower = bound("lower", &t.lower, -90.0, problems);
        let upper = bound("upper", &t.upper, 90.0, problems);
        if lower
            .iter()
            .zip(&upper)
            .any(|(l, u)| !(l.is_finite() && u.is_finite() && l < u))
        {
            problems.push(located(
                t.lower.as_ref().map_or(at, |v| v.span().start),
                ErrorClass::Range,
                format!("[optimize] lower {lower:?} and upper {upper:?}: expected finite bounds with lower < upper"),
            ));
        }
        let starts = match &t.starts {
            None => None,
            Some(v) => {
                let lists: Result<Vec<Vec<f64>>, Located> = match v.get_ref() {
                    Value::Array(a) if a.iter().all(|x| x.is_array()) => a
                        .iter()
                        .map(|x| numbers("[optimize] starts", &Spanned::new(v.span(), x.clone())))
                        .collect(),
                    _ => numbers("[optimize] starts", v).map(|x| x.into_iter().map(|s| vec![s; regions]).collect()),
                };
                match lists {
                    Err(e) => {
                        problems.push(e);
                        None
                    }
                    Ok(l) => {
                        if l.is_empty() || l.iter().any(|s| s.len() != n) {
                            problems.push(located(
                                v.span().start,
                                ErrorClass::Range,
                                format!("[optimize] starts: each starting point needs {n} values (one per variable)"),
                            ));
                        } else if l.iter().any(|s| {
                            s.iter()
                                .zip(lower.iter().zip(&upper))
                                .any(|(x, (lo, hi))| x < lo || x > hi)
                        }) {
                            problems.push(located(
                                v.span().start,
                                ErrorClass::Range,
                                "[optimize] starts: a starting point lies outside the bounds",
                            ));
                        }
                        Some(l)
                    }
                }
            }
        };
        let limit = *t.speed_limit.get_ref();
        if !(limit.is_finite() && limit > 0.0) {
            problems.push(located(
                t.speed_limit.span().start,
                ErrorClass::Range,
                format!("[optimize] speed_limit = {limit}: expected a positive speed"),
            ));
        }
        let max_evaluations = match &t.max_evaluations {
            None => 80,
            Some(m) if (2..=10_000).contains(m.get_ref()) => *m.get_ref() as usize,
            Some(m) => {
                problems.push(located(
                    m.span().start,
                    ErrorClass::Range,
                    format!("[optimize] max_evaluations = {}: expected 2 to 10000", m.get_ref()),
                ));
                80
            }
        };
        let tolerance = match &t.tolerance {
            None => 1e-8,
            Some(x) if x.get_ref().is_finite() && *x.get_ref() > 0.0 && *x.get_ref() < 1.0 => *x.get_ref(),
            Some(x) => {
                problems.push(located(
                    x.span().start,
                    ErrorClass::Range,
                    format!("[optimize] tolerance = {}: expected 0 < tolerance < 1", x.get_ref()),
                ));
                1e-8
            }
        };
        let max_mass_ratio = t.max_mass_ratio.as_ref().map(|m| *m.get_ref());
        if let Some(m) = &t.max_mass_ratio
            && !(m.get_ref().is_finite() && *m.get_ref() > 0.0)
        {
            problems.push(located(
                m.span().start,
                ErrorClass::Range,
                format!("[optimize] max_mass_ratio = {}: expected a positive ratio", m.get_ref()),
            ));
        }
        let objective = match t.objective.as_ref().map(|o| o.get_ref().as_str()) {
            None | Some("divergence") => Objective::Divergence,
            Some("divergence_and_flutter") => Objective::DivergenceAndFlutter,
            Some(other) => {
                problems.push(located(
                    t.objective.as_ref().map_or(at, |o| o.span().start),
                    ErrorClass::Range,
                    format!(
                        "[optimize] objective = \"{other}\": expected \"divergence\" (maximise U_D) or \
                         \"divergence_and_flutter\" (maximise the lower of U_D and U_F)"
                    ),
                ));
                Objective::Divergence
            }
        };
        let min_flutter = t.min_flutter_speed.as_ref().map(|m| *m.get_ref());
        if let Some(m) = &t.min_flutter_speed
            && !(m.get_ref().is_finite() && *m.get_ref() > 0.0 && *m.get_ref() <= limit)
        {
            problems.push(located(
                m.span().start,
                ErrorClass::Range,
                format!(
                    "[optimize] min_flutter_speed = {}: expected a positive speed at most the speed limit {limit}",
                    m.get_ref()
                ),
            ));
        }
        if objective == Objective::DivergenceAndFlutter || min_flutter.is_some() {
            let where_ = t
                .min_flutter_speed
                .as_ref()
                .map(|m| m.span().start)
                .or_else(|| t.objective.as_ref().map(|o| o.span().start))
                .unwrap_or(at);
            match flutter {
                None => problems.push(located(
                    where_,
                    ErrorClass::Missing,
                    "[optimize]: the flutter objective or min_flutter_speed needs the flutter analysis: add [output] \
                     flutter = true and a [flutter] table",
                )),
                Some(f) if f.method.is_k() || f.exact_k => problems.push(located(
                    where_,
                    ErrorClass::Unsupported,
                    "[optimize]: flutter gradients need [flutter] method = \"pk\" or \"pknl\" on a k table (not the K \
                     methods, nor exact_k = true)",
                )),
                Some(f) => {
                    let top = f.velocities.iter().copied().fold(0.0, f64::max) / f.velocity_per_speed;
                    if top < limit * (1.0 - 1e-12) {
                        problems.push(located(
                            where_,
                            ErrorClass::Range,
                            format!(
                                "[optimize]: the flutter velocities end at {top} below the speed limit {limit}: a \
                                 design without flutter in the range would not be known to be free of it up to the \
                                 limit; extend [flutter] velocities to the limit"
                            ),
                        ));
                    }
                }
            }
        }
        (problems.len() == n0).then(|| Optimize {
            regions,
            max_region_change,
            variables: names.clone(),
            lower,
            upper,
            starts,
            speed_limit_fts: limit * fts_per_speed,
            max_evaluations,
            tolerance,
            objective,
            min_flutter_speed_fts: min_flutter.map(|m| m * fts_per_speed),
            max_mass_ratio,
        })
    }
}

/// One evaluation of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// Evaluation number in its run (1-based).
    pub evaluation: usize,
    /// The design (deg).
    pub x: Vec<f64>,
    /// q_D (psi), `None` where the wing does not diverge.
    pub q_psi: Option<f64>,
    /// U_D (ft/s), `None` where the wing does not diverge.
    pub speed_fts: Option<f64>,
    /// min(U_D, U_limit) (ft/s).
    pub capped_speed_fts: f64,
    /// d capped U_D / dx (ft/s per deg).
    pub gradient: Vec<f64>,
    /// U_F (ft/s): `None` where no flutter crossing lies in the velocity range, or flutter is
    /// not analysed.
    pub flutter_speed_fts: Option<f64>,
    /// f_F (Hz).
    pub flutter_hz: Option<f64>,
    /// min(U_F, U_limit) (ft/s; the limit where no crossing is in range), with flutter.
    pub capped_flutter_fts: Option<f64>,
    /// d capped U_F / dx (ft/s per deg), with flutter.
    pub flutter_gradient: Vec<f64>,
    /// The objective (ft/s): min(U_D, U_limit), or with flutter in it min(U_D, U_F, U_limit).
    pub objective_fts: f64,
    /// The wing's mass over the case's own, with the mass constraint.
    pub mass_ratio: Option<f64>,
    /// Its gradient (per unit variable), with the mass constraint.
    pub mass_ratio_gradient: Vec<f64>,
    /// The divergence mode of the design, where the optimisation keeps modes (for the
    /// recordings) and the wing diverges.
    #[serde(skip)]
    pub mode: Option<wingdiv_core::results::DivergenceMode>,
}

/// One start's run.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// The starting point (deg).
    pub start: Vec<f64>,
    /// How SLSQP ended (`Success`, `FtolReached`, `MaxEvalReached`, ... or a failure).
    pub status: String,
    /// The design reached (deg).
    pub x: Vec<f64>,
    /// U_D there (ft/s; `None`: no divergence at all).
    pub speed_fts: Option<f64>,
    /// q_D there (psi).
    pub q_psi: Option<f64>,
    /// min(U_D, U_limit) there (ft/s).
    pub capped_speed_fts: f64,
    /// Whether U_D there is at or above the speed limit (or the wing does not diverge).
    pub divergence_eliminated: bool,
    /// U_F there (ft/s; `None`: no crossing in range, or no flutter analysis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flutter_speed_fts: Option<f64>,
    /// f_F there (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flutter_hz: Option<f64>,
    /// Whether no flutter lies below the speed limit there (with flutter analysed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flutter_free: Option<bool>,
    /// Whether U_F >= min_flutter_speed there (with the constraint).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flutter_constraint_met: Option<bool>,
    /// The objective there (ft/s).
    pub objective_fts: f64,
    /// The wing's mass over the case's own there (with the mass constraint).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// The projected gradient's norm there (ft/s per deg): 0 at a KKT point of the bounds
    /// (with `max_region_change` an active limit leaves it non-zero).
    pub projected_gradient_norm: f64,
    /// The largest change of angle between neighbouring regions there (deg; region designs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub region_change_deg: Option<f64>,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Why the run has no result, if so (its first evaluation failed, or had no derivative).
    pub error: Option<String>,
    /// Why the run stopped before SLSQP ended it, if it did (a later evaluation without a
    /// derivative, e.g. a flutter crossing where the damping jumps between roots): its design
    /// is then the best it evaluated, and `status` is `Stopped`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// Every evaluation.
    #[serde(skip)]
    pub history: Vec<Evaluation>,
}

/// One case's optimisation.
#[derive(Debug, Clone, Serialize)]
pub struct CaseOptimum {
    /// The case (as in the study).
    pub case: String,
    /// The variables.
    pub variables: Vec<String>,
    /// The best run (highest capped U_D), if any ran.
    pub best: Option<usize>,
    /// Every start's run.
    pub runs: Vec<Run>,
    /// Why the case could not be optimised, if so.
    pub error: Option<String>,
}

/// The whole optimisation (optimum.json).
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    /// The study's name.
    pub study: String,
    /// The optimiser.
    pub optimizer: String,
    /// The speed limit (ft/s).
    pub speed_limit_fts: f64,
    /// What is maximised (`divergence` or `divergence_and_flutter`).
    pub objective: Objective,
    /// The flutter constraint (ft/s), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_flutter_speed_fts: Option<f64>,
    /// The mass constraint (ratio to the case's own mass), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_mass_ratio: Option<f64>,
    /// Lower bounds (deg).
    pub lower: Vec<f64>,
    /// Upper bounds (deg).
    pub upper: Vec<f64>,
    /// Per case.
    pub cases: Vec<CaseOptimum>,
}

/// The case at design `x`.
fn design(c: &CaseSpec, vars: &[Param], x: &[f64]) -> Result<CaseSpec, String> {
    let mut d = c.clone();
    // member sizes: the model source's parameters
    let mut angle_vars = Vec::new();
    let mut angle_x = Vec::new();
    for (p, v) in vars.iter().zip(x) {
        match p {
            Param::Dimension(name) => {
                d.params.insert(name.to_string(), *v);
            }
            _ => {
                angle_vars.push(*p);
                angle_x.push(*v);
            }
        }
    }
    let (vars, x) = (angle_vars.as_slice(), angle_x.as_slice());
    if vars.is_empty() {
        return Ok(d);
    }
    if vars == [Param::FiberDeg] {
        d.fiber_deg = Some(x[0]);
        return Ok(d);
    }
    if vars.iter().all(|p| matches!(p, Param::FiberRegion { .. })) {
        d.region_fiber_deg = x.to_vec();
        return Ok(d);
    }
    let mut angles = c
        .layup
        .angles(c.fiber_deg.unwrap_or(0.0))
        .ok_or("the case has no plies to optimise (aluminum skins)")?;
    for (p, v) in vars.iter().zip(x) {
        match p {
            Param::PlyDeg(k) if *k < angles.len() => angles[*k] = *v,
            Param::PlyDeg(k) => return Err(format!("ply{}_deg: the layup has {} plies", k + 1, angles.len())),
            Param::FiberDeg | Param::Dimension(_) | Param::FiberRegion { .. } => {
                return Err(format!("{p:?} with ply angles"));
            }
        }
    }
    d.layup = Layup::Plies(angles.into_iter().map(crate::values::Ply::Fixed).collect());
    Ok(d)
}

/// The wing's mass at case `c` (model mass units, WTMASS applied): the mass moving with a
/// rigid translation, from the grid point weight generator on the built model's lumped mass
/// ([`wingdiv_core::structure::rigid_body_mass`]; no constraints or factor needed).
fn wing_mass(study: &Study, c: &CaseSpec) -> Result<f64, String> {
    let (built, _, _) = crate::case_model(study, c)?;
    let wtmass = built.model.param_real("WTMASS", 1.0);
    let m = wingdiv_core::structure::rigid_body_mass(
        &built.built_elements,
        &built.geometry,
        wingdiv_core::MassKind::Lumped,
    );
    Ok(m[(0, 0)] * wtmass)
}

/// The wing's mass at design `x` and its gradient: 0 in an angle, in a member size exact from
/// four models (the mass is a cubic in the size at most: Lagrange, as the stiffness's).
fn mass_and_gradient(study: &Study, c: &CaseSpec, vars: &[Param], x: &[f64]) -> Result<(f64, Vec<f64>), String> {
    let d = design(c, vars, x)?;
    let m = wing_mass(study, &d)?;
    let (nodes, dl) = crate::sensitivity::cubic_derivative_weights();
    let mut g = vec![0.0; vars.len()];
    for (k, p) in vars.iter().enumerate() {
        if let Param::Dimension(_) = p {
            let mut sum = 0.0;
            for (s, w) in nodes.iter().zip(dl) {
                let mut xs = x.to_vec();
                xs[k] = x[k] * s;
                sum += w * if *s == 1.0 {
                    m
                } else {
                    wing_mass(study, &design(c, vars, &xs)?)?
                };
            }
            g[k] = sum / x[k];
        }
    }
    Ok((m, g))
}

/// A gradient from the case's sensitivity columns (`column` of each variable), times
/// `scale`; an error naming why one is missing.
fn gradient_of(
    r: &wingdiv_core::results::CaseResult,
    o: &Optimize,
    column: fn(&str) -> String,
    scale: f64,
    label: &str,
) -> Result<Vec<f64>, String> {
    o.variables
        .iter()
        .map(|name| {
            r.sensitivities
                .get(&column(name))
                .copied()
                .flatten()
                .map(|d| d * scale)
                .ok_or_else(|| {
                    r.sensitivity_note
                        .clone()
                        .unwrap_or_else(|| format!("no sensitivity {} for {label}", column(name)))
                })
        })
        .collect()
}

/// Evaluate the capped U_D (and with flutter the capped U_F, with the mass constraint the
/// mass ratio to `mass_ref`) and their gradients at `x`.
fn evaluate(
    study: &Study,
    c: &CaseSpec,
    vars: &[Param],
    o: &Optimize,
    mass_ref: Option<f64>,
    x: &[f64],
) -> Result<Evaluation, String> {
    let d = design(c, vars, x)?;
    let r = run_case(study, &d);
    if let Some(e) = &r.error {
        return Err(e.clone());
    }
    let limit = o.speed_limit_fts;
    let (capped, gradient) = match (r.q_psi, r.speed_fts) {
        (Some(q), Some(u)) if u < limit => {
            // U = sqrt(2 q / rho): dU/dx = U / (2 q) dq/dx
            (u, gradient_of(&r, o, Param::column, u / (2.0 * q), &c.label)?)
        }
        _ => (limit, vec![0.0; vars.len()]),
    };
    let (capped_flutter, flutter_gradient) = if o.needs_flutter() {
        match r.flutter_speed_fts {
            Some(u) if u < limit => (
                Some(u),
                gradient_of(&r, o, Param::flutter_speed_column, study.fts_per_speed, &c.label)?,
            ),
            _ => (Some(limit), vec![0.0; vars.len()]),
        }
    } else {
        (None, Vec::new())
    };
    let (mass_ratio, mass_ratio_gradient) = match mass_ref {
        Some(m0) => {
            let (m, g) = mass_and_gradient(study, c, vars, x)?;
            (Some(m / m0), g.iter().map(|v| v / m0).collect())
        }
        None => (None, Vec::new()),
    };
    let objective_fts = match (o.objective, capped_flutter) {
        (Objective::DivergenceAndFlutter, Some(f)) => capped.min(f),
        _ => capped,
    };
    Ok(Evaluation {
        evaluation: 0,
        x: x.to_vec(),
        q_psi: r.q_psi,
        speed_fts: r.speed_fts,
        capped_speed_fts: capped,
        gradient,
        flutter_speed_fts: r.flutter_speed_fts.filter(|_| o.needs_flutter()),
        flutter_hz: r.flutter_hz.filter(|_| o.needs_flutter()),
        capped_flutter_fts: capped_flutter,
        flutter_gradient,
        objective_fts,
        mass_ratio,
        mass_ratio_gradient,
        mode: r.mode,
    })
}

/// The stationarity measure of an evaluation (module documentation): the projected gradient
/// of the objective, for the lower of two active speeds the smallest convex combination of
/// their projected gradients.
fn stationarity(e: &Evaluation, o: &Optimize) -> f64 {
    let project = |g: &[f64]| -> Vec<f64> {
        e.x.iter()
            .zip(g)
            .zip(o.lower.iter().zip(&o.upper))
            .map(|((x, g), (l, h))| {
                let tol = 1e-7 * (h - l);
                if (*g > 0.0 && *x >= h - tol) || (*g < 0.0 && *x <= l + tol) {
                    0.0
                } else {
                    *g
                }
            })
            .collect()
    };
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let a = project(&e.gradient);
    match (o.objective, e.capped_flutter_fts) {
        (Objective::DivergenceAndFlutter, Some(f)) => {
            let b = project(&e.flutter_gradient);
            let d = e.capped_speed_fts;
            let both = (d - f).abs() <= 1e-6 * d.max(f);
            if both {
                // min over l in [0, 1] of |l a + (1 - l) b|
                let ab: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
                let den: f64 = ab.iter().map(|v| v * v).sum();
                let l = if den > 0.0 {
                    (-(ab.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>()) / den).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                norm(&a.iter().zip(&b).map(|(x, y)| l * x + (1.0 - l) * y).collect::<Vec<_>>())
            } else if f < d {
                norm(&b)
            } else {
                norm(&a)
            }
        }
        _ => norm(&a),
    }
}

/// The relative slack of the speed constraints (module documentation: an active constraint
/// is met to round-off).
const SLACK: f64 = 1e-10;

/// A constraint or objective of the SLSQP run, on the shared run data.
type RunFunc<'f, 'a> = Box<dyn Fn(&[f64], Option<&mut [f64]>, &mut &std::cell::RefCell<&mut RunData<'a>>) -> f64 + 'f>;

/// What one run shares between SLSQP's calls: every evaluation, and the first error.
struct RunData<'a> {
    study: &'a Study,
    c: &'a CaseSpec,
    vars: &'a [Param],
    o: &'a Optimize,
    mass_ref: Option<f64>,
    /// Each variable's (lower, upper - lower): SLSQP sees (x - lower) / range with member
    /// sizes, x itself without (range 1, lower 0).
    scale: Vec<(f64, f64)>,
    history: Vec<Evaluation>,
    error: Option<String>,
}

impl RunData<'_> {
    /// The evaluation at SLSQP's point `x` (scaled: [`RunData::scale`]; the last one again
    /// when SLSQP asks for the same point
    /// from the objective and the constraints), by its index in the history; `None` after an
    /// error.
    fn at(&mut self, x: &[f64]) -> Option<usize> {
        if self.error.is_some() {
            return None;
        }
        let x: Vec<f64> = x.iter().zip(&self.scale).map(|(z, (l, r))| l + r * z).collect();
        if let Some(i) = self.history.iter().rposition(|e| e.x == x) {
            return Some(i);
        }
        match evaluate(self.study, self.c, self.vars, self.o, self.mass_ref, &x) {
            Ok(mut e) => {
                e.evaluation = self.history.len() + 1;
                self.history.push(e);
                Some(self.history.len() - 1)
            }
            Err(msg) => {
                self.error = Some(msg);
                None
            }
        }
    }
}

/// One run of SLSQP from `start`.
fn run_from(study: &Study, c: &CaseSpec, vars: &[Param], o: &Optimize, mass_ref: Option<f64>, start: &[f64]) -> Run {
    let n = start.len();
    let limit = o.speed_limit_fts;
    let epigraph = o.objective == Objective::DivergenceAndFlutter;
    let scaled = vars.iter().any(|p| matches!(p, Param::Dimension(_)));
    let scale: Vec<(f64, f64)> = o
        .lower
        .iter()
        .zip(&o.upper)
        .map(|(l, h)| if scaled { (*l, h - l) } else { (0.0, 1.0) })
        .collect();
    let mut data = RunData {
        study,
        c,
        vars,
        o,
        mass_ref,
        scale: scale.clone(),
        history: Vec::new(),
        error: None,
    };
    let mut bounds: Vec<(f64, f64)> = if scaled {
        vec![(0.0, 1.0); n]
    } else {
        o.lower.iter().copied().zip(o.upper.iter().copied()).collect()
    };
    let mut z0: Vec<f64> = start.iter().zip(&scale).map(|(x, (l, r))| (x - l) / r).collect();
    if epigraph {
        // t starts at the start's objective
        let t0 = data
            .at(&z0.clone())
            .map_or(0.0, |i| data.history[i].objective_fts / limit);
        bounds.push((0.0, 1.0));
        z0.push(t0.clamp(0.0, 1.0));
    }
    let zero = |g: &mut [f64]| g.iter_mut().for_each(|v| *v = 0.0);
    // f(z) (minimised): -capped U_D / U_limit, or -t of the epigraph
    let objective: RunFunc<'_, '_> = Box::new(move |z, g, d| {
        if epigraph {
            if let Some(g) = g {
                zero(g);
                g[n] = -1.0;
            }
            return -z[n];
        }
        let mut d = d.borrow_mut();
        match d.at(&z[..n]) {
            Some(i) => {
                let e = &d.history[i];
                if let Some(g) = g {
                    for ((gi, ei), (_, r)) in g.iter_mut().zip(&e.gradient).zip(&d.scale) {
                        *gi = -ei * r / limit;
                    }
                }
                -e.capped_speed_fts / limit
            }
            None => {
                if let Some(g) = g {
                    zero(g);
                }
                0.0
            }
        }
    });
    // A constraint `a t + (b - speed(e)) / U_limit <= 0` on an evaluation's capped speed.
    let on_speed = |t_coef: f64, offset: f64, flutter: bool| -> RunFunc<'_, '_> {
        Box::new(
            move |z: &[f64], g: Option<&mut [f64]>, d: &mut &std::cell::RefCell<&mut RunData<'_>>| {
                let mut d = d.borrow_mut();
                let t = if epigraph { z[n] } else { 0.0 };
                match d.at(&z[..n]) {
                    Some(i) => {
                        let e = &d.history[i];
                        let (speed, grad) = if flutter {
                            (e.capped_flutter_fts.unwrap_or(limit), &e.flutter_gradient)
                        } else {
                            (e.capped_speed_fts, &e.gradient)
                        };
                        if let Some(g) = g {
                            zero(g);
                            for ((gi, ei), (_, r)) in g.iter_mut().zip(grad).zip(&d.scale) {
                                *gi = -ei * r / limit;
                            }
                            if epigraph {
                                g[n] = t_coef;
                            }
                        }
                        // less a round-off slack: NLopt's SLSQP returns its best feasible point, and
                        // an active constraint met to 1e-16 would count as violated
                        t_coef * t + (offset - speed) / limit - SLACK
                    }
                    None => {
                        if let Some(g) = g {
                            zero(g);
                        }
                        0.0
                    }
                }
            },
        )
    };
    let mut cons: Vec<RunFunc<'_, '_>> = Vec::new();
    if epigraph {
        // t <= capped U_D / U_limit and t <= capped U_F / U_limit
        cons.push(on_speed(1.0, 0.0, false));
        cons.push(on_speed(1.0, 0.0, true));
    }
    if let Some(m) = o.min_flutter_speed_fts {
        cons.push(on_speed(0.0, m, true));
    }
    if let Some(ratio) = o.max_mass_ratio {
        // m / m_case - ratio <= 0 (less the round-off slack)
        cons.push(Box::new(
            move |z: &[f64], g: Option<&mut [f64]>, d: &mut &std::cell::RefCell<&mut RunData<'_>>| {
                let mut d = d.borrow_mut();
                match d.at(&z[..n]) {
                    Some(i) => {
                        let e = &d.history[i];
                        if let Some(g) = g {
                            zero(g);
                            for ((gi, ei), (_, r)) in g.iter_mut().zip(&e.mass_ratio_gradient).zip(&d.scale) {
                                *gi = ei * r;
                            }
                        }
                        e.mass_ratio.unwrap_or(0.0) - ratio - SLACK
                    }
                    None => {
                        if let Some(g) = g {
                            zero(g);
                        }
                        0.0
                    }
                }
            },
        ));
    }
    // The region-change limit as linear inequalities, negative when met:
    // s (x_r - x_{r+1}) - max_change <= 0 for s = +1, -1.
    if let Some(m) = o.max_region_change {
        for r in 0..n.saturating_sub(1) {
            for sign in [1.0, -1.0] {
                cons.push(Box::new(
                    move |x: &[f64], g: Option<&mut [f64]>, _: &mut &std::cell::RefCell<&mut RunData<'_>>| {
                        if let Some(g) = g {
                            zero(g);
                            g[r] = sign;
                            g[r + 1] = -sign;
                        }
                        sign * (x[r] - x[r + 1]) - m
                    },
                ));
            }
        }
    }
    let tols = slsqp::StopTols {
        ftol_rel: o.tolerance,
        ..Default::default()
    };
    // The crate clones the user data into each function it calls: hand it a shared reference
    // to a RefCell, so that every call records into the one history.
    let cell = std::cell::RefCell::new(&mut data);
    let refs: Vec<&dyn slsqp::Func<&std::cell::RefCell<&mut RunData<'_>>>> = cons
        .iter()
        .map(|c| c as &dyn slsqp::Func<&std::cell::RefCell<&mut RunData<'_>>>)
        .collect();
    let outcome = slsqp::minimize(&objective, &z0, &bounds, &refs, &cell, o.max_evaluations, Some(tols));
    drop(refs);
    drop(cons);
    let _ = cell.into_inner();
    let (mut status, mut x) = match outcome {
        Ok((s, x, _)) => (format!("{s:?}"), x),
        Err((s, x, _)) => (format!("{s:?}"), x),
    };
    x.truncate(n);
    let mut x: Vec<f64> = x.iter().zip(&scale).map(|(z, (l, r))| l + r * z).collect();
    // A run whose analysis failed after some evaluations (a flutter crossing without a
    // derivative, say) is stopped there: its result is the best design it evaluated (meeting
    // the flutter constraint first), with the reason.
    let met = |e: &Evaluation| {
        let flutter = match (o.min_flutter_speed_fts, e.capped_flutter_fts) {
            (Some(m), Some(f)) => f >= m * (1.0 - 1e-6),
            _ => true,
        };
        let mass = match (o.max_mass_ratio, e.mass_ratio) {
            (Some(max), Some(r)) => r <= max * (1.0 + 1e-6),
            _ => true,
        };
        flutter && mass
    };
    let stopped = match (&data.error, data.history.is_empty()) {
        (Some(reason), false) => {
            if let Some(best) = data
                .history
                .iter()
                .max_by(|a, b| met(a).cmp(&met(b)).then(a.objective_fts.total_cmp(&b.objective_fts)))
            {
                x = best.x.clone();
            }
            status = "Stopped".into();
            Some(reason.clone())
        }
        _ => None,
    };
    if stopped.is_some() {
        data.error = None;
    }
    // The design reached: SLSQP returns one it evaluated, whose numbers and gradient are in
    // the history; evaluated once more only if it is not there.
    let last = match data.history.iter().rev().find(|e| e.x == x) {
        Some(e) => Ok(e.clone()),
        None => evaluate(study, c, vars, o, mass_ref, &x),
    };
    let error = data.error.clone().or_else(|| last.as_ref().err().cloned());
    let e = last.ok();
    let capped = e.as_ref().map_or(0.0, |e| e.capped_speed_fts);
    let region_change_deg = (o.regions > 1).then(|| x.windows(2).map(|w| (w[0] - w[1]).abs()).fold(0.0, f64::max));
    let flutter = o.needs_flutter();
    Run {
        start: start.to_vec(),
        status,
        divergence_eliminated: error.is_none() && capped >= limit,
        flutter_speed_fts: e.as_ref().and_then(|e| e.flutter_speed_fts),
        flutter_hz: e.as_ref().and_then(|e| e.flutter_hz),
        flutter_free: (flutter && error.is_none()).then(|| {
            e.as_ref()
                .and_then(|e| e.capped_flutter_fts)
                .is_some_and(|f| f >= limit)
        }),
        flutter_constraint_met: o.min_flutter_speed_fts.filter(|_| error.is_none()).map(|m| {
            e.as_ref()
                .and_then(|e| e.capped_flutter_fts)
                .is_some_and(|f| f >= m * (1.0 - 1e-6))
        }),
        objective_fts: e.as_ref().map_or(0.0, |e| e.objective_fts),
        mass_ratio: e.as_ref().and_then(|e| e.mass_ratio),
        speed_fts: e.as_ref().and_then(|e| e.speed_fts),
        q_psi: e.as_ref().and_then(|e| e.q_psi),
        capped_speed_fts: capped,
        projected_gradient_norm: e.as_ref().map_or(f64::NAN, |e| stationarity(e, o)),
        x,
        region_change_deg,
        evaluations: data.history.len(),
        error,
        stopped,
        history: data.history,
    }
}

/// Optimise every case of `study` (its `[optimize]` table); `log` gets a line per run. With
/// `modes`, each evaluation keeps its divergence mode (for the rerun recording).
pub fn optimize(study: &Study, modes: bool, log: &mut dyn FnMut(&str)) -> Result<OptimizeReport, String> {
    let o = study
        .optimize
        .as_ref()
        .ok_or("the study file has no [optimize] table")?;
    let vars: Vec<Param> = o.variables.iter().filter_map(|n| Param::parse(n)).collect();
    if let crate::ModelSource::Thesis(t) = &study.source
        && o.regions > t.n_bays as usize
    {
        return Err(format!(
            "[optimize] regions = {}: the wing has {} bays; at most one region per bay",
            o.regions, t.n_bays
        ));
    }
    // The study as evaluated: the sensitivities of the variables, nothing else.
    let mut s = study.clone();
    s.sensitivities = o.variables.clone();
    if !o.needs_flutter() {
        s.flutter = None;
    }
    s.natural_modes = 0;
    s.modes = modes;
    s.info.sinks.clear();
    let mut cases = Vec::new();
    for c in &study.cases {
        let mut out = CaseOptimum {
            case: c.label.clone(),
            variables: o.variables.clone(),
            best: None,
            runs: Vec::new(),
            error: None,
        };
        // the case's own design: its angles, and its member sizes as the source gives them
        let size_of = |name: &str| -> Option<f64> {
            let source = study.source.with_params(&c.params).ok()?;
            let table = source.table();
            let v = table.get(name)?;
            v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
        };
        let angle_vars: Vec<Param> = vars
            .iter()
            .copied()
            .filter(|p| !matches!(p, Param::Dimension(_)))
            .collect();
        let angles_own: Option<Vec<f64>> = match (angle_vars.as_slice(), c.layup.angles(c.fiber_deg.unwrap_or(0.0))) {
            ([], _) => Some(Vec::new()),
            (_, None) => None,
            ([Param::FiberDeg], Some(_)) => c.fiber_deg.map(|t| vec![t]),
            (v, Some(_)) if v.iter().all(|p| matches!(p, Param::FiberRegion { .. })) => {
                c.fiber_deg.map(|t| vec![t; v.len()])
            }
            (v, Some(a)) => v
                .iter()
                .map(|p| match p {
                    Param::PlyDeg(k) => a.get(*k).copied(),
                    Param::FiberDeg | Param::Dimension(_) | Param::FiberRegion { .. } => None,
                })
                .collect(),
        };
        let own: Option<Vec<f64>> = angles_own.and_then(|a| {
            let mut a = a.into_iter();
            vars.iter()
                .map(|p| match p {
                    Param::Dimension(name) => size_of(name),
                    _ => a.next(),
                })
                .collect()
        });
        let Some(own) = own.filter(|_| matches!(study.source, crate::ModelSource::Thesis(_))) else {
            out.error = Some(
                "no ply angles to optimise (aluminum skins, or not the generated wing), or a member size the model \
                 source does not give"
                    .into(),
            );
            log(&format!("{}: {}", c.label, out.error.as_deref().unwrap_or("")));
            cases.push(out);
            continue;
        };
        let starts = o.starts.clone().unwrap_or_else(|| {
            vec![
                own.iter()
                    .zip(o.lower.iter().zip(&o.upper))
                    .map(|(x, (l, h))| x.clamp(*l, *h))
                    .collect(),
            ]
        });
        let mass_ref = match o.max_mass_ratio {
            None => None,
            Some(_) => match wing_mass(&s, c) {
                Ok(m) if m > 0.0 => Some(m),
                Ok(_) => {
                    out.error = Some("the wing has no mass: the mass constraint needs the mass model".into());
                    cases.push(out);
                    continue;
                }
                Err(e) => {
                    out.error = Some(e);
                    cases.push(out);
                    continue;
                }
            },
        };
        for st in &starts {
            let r = run_from(&s, c, &vars, o, mass_ref, st);
            log(&format!(
                "{} from {:?}: {} after {} evaluations, x = {:?}, U_D = {}{}{}",
                c.label,
                st,
                r.status,
                r.evaluations,
                r.x.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>(),
                r.speed_fts.map_or("none".into(), |u| format!("{u:.2} ft/s")),
                if o.needs_flutter() {
                    format!(
                        ", U_F = {}",
                        r.flutter_speed_fts
                            .map_or("none in range".into(), |u| format!("{u:.2} ft/s"))
                    )
                } else {
                    String::new()
                },
                r.error
                    .as_ref()
                    .or(r.stopped.as_ref())
                    .map_or(String::new(), |e| format!(" ({e})")),
            ));
            out.runs.push(r);
        }
        out.best = out
            .runs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.error.is_none())
            .max_by(|a, b| {
                // a design that meets the flutter constraint before one that does not
                let met = |r: &Run| r.flutter_constraint_met != Some(false);
                met(a.1)
                    .cmp(&met(b.1))
                    .then(a.1.objective_fts.total_cmp(&b.1.objective_fts))
                    .then(b.0.cmp(&a.0))
            })
            .map(|(i, _)| i);
        cases.push(out);
    }
    Ok(OptimizeReport {
        study: study.info.name.clone(),
        optimizer: "SLSQP (slsqp crate 1.0, Kraft 1988 via NLopt), analytic adjoint gradients".into(),
        speed_limit_fts: o.speed_limit_fts,
        objective: o.objective,
        min_flutter_speed_fts: o.min_flutter_speed_fts,
        max_mass_ratio: o.max_mass_ratio,
        lower: o.lower.clone(),
        upper: o.upper.clone(),
        cases,
    })
}

/// history.csv: every evaluation of every run.
pub fn history_csv(r: &OptimizeReport) -> String {
    let n = r.cases.iter().map(|c| c.variables.len()).max().unwrap_or(0);
    let names: Vec<String> = r.cases.first().map(|c| c.variables.clone()).unwrap_or_default();
    let mut out = String::from("case,start,evaluation");
    for k in 0..n {
        out.push(',');
        out.push_str(names.get(k).map_or("x", String::as_str));
    }
    out.push_str(
        ",q_psi,speed_fts,capped_speed_fts,gradient_norm,flutter_speed_fts,flutter_hz,objective_fts,mass_ratio\n",
    );
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for c in &r.cases {
        for (s, run) in c.runs.iter().enumerate() {
            for e in &run.history {
                out.push_str(&format!("{},{},{}", c.case, s + 1, e.evaluation));
                for x in &e.x {
                    out.push_str(&format!(",{x}"));
                }
                let g = e.gradient.iter().map(|g| g * g).sum::<f64>().sqrt();
                out.push_str(&format!(
                    ",{},{},{},{g},{},{},{},{}\n",
                    opt(e.q_psi),
                    opt(e.speed_fts),
                    e.capped_speed_fts,
                    opt(e.flutter_speed_fts),
                    opt(e.flutter_hz),
                    e.objective_fts,
                    opt(e.mass_ratio)
                ));
            }
        }
    }
    out
}

/// report.md of an optimisation: per case the optimum against the thesis' claim "for Λ ≥ 25°
/// the maximum lies at θ ≈ 15-20°" (BANNERMAN.md), and every start's outcome.
pub fn report_md(r: &OptimizeReport, study: &Study) -> String {
    use std::fmt::Write as _;
    let mut md = String::new();
    let _ = writeln!(md, "# Optimisation: {}\n", r.study);
    let what = match r.objective {
        Objective::Divergence => "the divergence speed U_D",
        Objective::DivergenceAndFlutter => "the lower of the divergence speed U_D and the flutter speed U_F",
    };
    let flutter_limit = r
        .min_flutter_speed_fts
        .map_or(String::new(), |m| format!("; constraint U_F >= {m:.0} ft/s"));
    let mass_limit = r
        .max_mass_ratio
        .map_or(String::new(), |m| format!("; constraint mass <= {m} x the case's own"));
    let _ = writeln!(
        md,
        "{}. Objective: maximise {what}, capped at the speed limit {:.0} ft/s (a design at or above it, or one \
         that does not diverge, is \"divergence eliminated up to the speed limit\"){flutter_limit}{mass_limit}. \
         Bounds {:?} to {:?} (deg for angles, model length units for sizes). optimum.json has every start; \
         history.csv every evaluation.\n",
        r.optimizer, r.speed_limit_fts, r.lower, r.upper
    );
    let flutter = r.objective == Objective::DivergenceAndFlutter || r.min_flutter_speed_fts.is_some();
    let _ = writeln!(
        md,
        "| case | Λ (deg) | variables | optimum (deg) | U_D (ft/s) |{} SLSQP | starts agreeing | |projected gradient| (ft/s/deg) | thesis: θ ≈ 15-20° for Λ ≥ 25° |",
        if flutter { " U_F (ft/s) |" } else { "" }
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|{}---|---|---|---|",
        if flutter { "---|" } else { "" }
    );
    for (c, spec) in r.cases.iter().zip(&study.cases) {
        let Some(best) = c.best.and_then(|b| c.runs.get(b)) else {
            let _ = writeln!(
                md,
                "| {} | {} | {} | - | - |{} - | - | - | {} |",
                c.case,
                spec.sweep_deg,
                c.variables.join(", "),
                if flutter { " - |" } else { "" },
                c.error.as_deref().unwrap_or("no run succeeded")
            );
            continue;
        };
        let agree = c
            .runs
            .iter()
            .filter(|x| x.error.is_none() && (x.objective_fts / best.objective_fts - 1.0).abs() < 1e-6)
            .count();
        let fiber = c.variables == ["fiber_deg"];
        let limited_by_flutter = r.objective == Objective::DivergenceAndFlutter
            && best
                .flutter_speed_fts
                .is_some_and(|f| best.speed_fts.is_none_or(|d| f < d));
        let verdict = match (fiber, spec.sweep_deg >= 25.0, best.divergence_eliminated) {
            (false, _, _) => "(per-region or ply angles: see the design)".to_string(),
            (true, _, _) if limited_by_flutter => {
                "(flutter-limited: the thesis' claim is about divergence)".to_string()
            }
            (true, false, _) => "(Λ < 25°: no claim)".to_string(),
            (true, true, true) => "divergence eliminated: no maximum to place".to_string(),
            (true, true, false) if (15.0..=20.0).contains(&best.x[0]) => "holds".to_string(),
            (true, true, false) => format!("does not hold (θ = {:.1}°)", best.x[0]),
        };
        let x: Vec<String> = best.x.iter().map(|v| format!("{v:.2}")).collect();
        let uf = if flutter {
            format!(
                " {} |",
                match (best.flutter_speed_fts, best.flutter_constraint_met) {
                    (Some(u), Some(false)) => format!("{u:.1} (below the constraint)"),
                    (Some(u), _) if u < r.speed_limit_fts =>
                        format!("{u:.1} at {:.2} Hz", best.flutter_hz.unwrap_or(0.0)),
                    _ => format!("> {:.0} (none)", r.speed_limit_fts),
                }
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |{uf} {} | {agree} of {} | {:.1e} | {verdict} |",
            c.case,
            spec.sweep_deg,
            c.variables.join(", "),
            x.join(", "),
            if best.divergence_eliminated {
                format!("> {:.0} (eliminated)", r.speed_limit_fts)
            } else {
                best.speed_fts.map_or("-".into(), |u| format!("{u:.1}"))
            },
            best.status,
            c.runs.len(),
            best.projected_gradient_norm,
        );
    }
    md.push('\n');
    md
}
