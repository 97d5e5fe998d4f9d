//! One case: model, structure, lattice, spline, force matrix, roots, result.

use crate::expand::{CaseSpec, Layup};
use crate::source::{ModelSource, ThesisParams};
use crate::stick::StickSpline;
use crate::{Study, expand::fmt_num};
use nalgebra::Vector3;
use std::sync::Arc;
use wingdiv_aero::divergence::{AeroelasticSystem, EigenMethod};
use wingdiv_aero::error::AeroError;
use wingdiv_aero::flow::Flow;
use wingdiv_aero::geometry::{Lattice, Planform, Spacing};
use wingdiv_aero::spline::{SplineMatrix, SplineSet, SurfaceSpline, ThesisDirect, ThesisIndirect};
use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement};
use wingdiv_core::results::{CaseResult, DivergenceMode, ElementShape, GridShape, NaturalMode, RootSummary};
use wingdiv_core::results::{SkinKind, SplineKind, dash};
use wingdiv_core::{BuiltModel, MassKind, NodeId, SolveOptions, Structure};

/// Whether the generated structures need mass: natural modes for the recordings, flutter, or
/// the optimiser's mass constraint.
pub fn needs_mass(study: &Study) -> bool {
    study.natural_modes > 0
        || study.flutter.is_some()
        || study.optimize.as_ref().is_some_and(|o| o.max_mass_ratio.is_some())
}

/// Whether the cases compute their divergence modes: the study stores them
/// (`[output] modes = true`), or records the study (`mcap` or `rerun` sinks), whose
/// recordings draw the deformed wing.
pub fn computes_modes(study: &Study) -> bool {
    study.modes || study.info.sinks.iter().any(|s| s == "mcap" || s == "rerun")
}

/// The thesis lattice for generator dimensions `p` at forward sweep `sweep_deg`: one strip per
/// bay centred on each rib station, two boxes whose quarter chords lie on the spar lines
/// (`Planform::bannerman` for the thesis dimensions).
pub fn thesis_lattice(p: &ThesisParams, sweep_deg: f64) -> Result<Lattice, AeroError> {
    thesis_lattice_with(p, sweep_deg, 1, 2)
}

/// The thesis lattice's outline divided into `per_bay` strips per bay and `chord` boxes
/// across the chord (the thesis': 1 and 2), e.g. for the doublet lattice of flutter, whose
/// boxes must be short against the wavelength of the motion.
pub fn thesis_lattice_with(p: &ThesisParams, sweep_deg: f64, per_bay: u32, chord: u32) -> Result<Lattice, AeroError> {
    let l = sweep_deg.to_radians();
    let bay = p.span_in / p.n_bays as f64;
    let c = p.box_width_in / l.cos();
    let at = |s: f64| Vector3::new(-s * l.sin() - 0.25 * c, s * l.cos(), 0.5 * p.depth_in);
    let pf = Planform {
        name: "bannerman".into(),
        root_le: at(0.5 * bay),
        root_chord: 2.0 * c,
        tip_le: at(p.span_in + 0.5 * bay),
        tip_chord: 2.0 * c,
        span_edges: Spacing::Uniform.fractions((p.n_bays * per_bay.max(1)) as usize),
        chord_edges: Spacing::Uniform.fractions(chord.max(1) as usize),
        first_id: 1,
    };
    Ok(Lattice::new(vec![pf.surface()?]))
}

/// The generated wing of case `c` (a thesis source) with the given skin, as cards.
pub(crate) fn thesis_wing(study: &Study, c: &CaseSpec, skin: Skin) -> Result<wingdiv_core::model::Model, String> {
    let source = study.source.with_params(&c.params).map_err(|(_, e)| e)?;
    let ModelSource::Thesis(p) = &source else {
        return Err("the generated wing needs a thesis source".into());
    };
    let wing = BannermanWing {
        sweep_deg: c.sweep_deg,
        skin,
        skin_element: c.skin_element.unwrap_or(SkinElement::Cquad2),
        // The mass model of `[model.thesis]` (aluminum 0.1 lb/in³, graphite/epoxy plies
        // 0.057 lb/in³, optional skin NSM): the thesis gives no mass; stiffness, and so
        // every divergence number, does not depend on it.
        mass: needs_mass(study),
    };
    wing.model_with(p).map_err(|e| e.to_string())
}

/// A case's structural model (built: elements made once; a deck source's is shared, not
/// copied), its SPC set and its lattice.
pub fn case_model(study: &Study, c: &CaseSpec) -> Result<(BuiltModel, Option<u32>, Lattice), String> {
    let source = study.source.with_params(&c.params).map_err(|(_, e)| e)?;
    match &source {
        ModelSource::Thesis(p) => {
            let model = thesis_wing(study, c, c.skin(p.n_bays as usize))?;
            Ok((
                model.build().map_err(|e| e.to_string())?,
                Some(1),
                thesis_lattice(p, c.sweep_deg).map_err(|e| e.to_string())?,
            ))
        }
        ModelSource::Deck {
            model, spc, lattice, ..
        } => Ok((
            model.clone(),
            *spc,
            thesis_lattice(lattice, c.sweep_deg).map_err(|e| e.to_string())?,
        )),
        ModelSource::Stick(s) => Ok((
            s.model(c.sweep_deg)
                .and_then(|m| m.build())
                .map_err(|e| e.to_string())?,
            Some(1),
            s.lattice(c.sweep_deg).map_err(|e| e.to_string())?,
        )),
    }
}

/// Everything a case solves: the structure, the lattice, the spline rows and the joined system.
pub struct CaseSystem {
    /// The structure (constrained, factored).
    pub structure: Structure,
    /// The lattice (basic axes).
    pub lattice: Lattice,
    /// The spline rows.
    pub spline: SplineMatrix,
    /// The aeroelastic system.
    pub system: AeroelasticSystem,
}

/// Build a case's system (as the runner does, for one case alone).
pub fn case_system(study: &Study, c: &CaseSpec) -> Result<CaseSystem, String> {
    let (model, spc, lattice) = case_model(study, c)?;
    let structure = Structure::new(
        &model,
        &SolveOptions {
            spc_set: spc,
            ..SolveOptions::from_params(&model)
        },
    )
    .map_err(|e| e.to_string())?;
    let (spline, angles_per_force) = spline_rows(&structure, &lattice, c.spline, node_tolerance(study))?;
    let q_matrix = case_force_matrix(study, c, &lattice)?;
    Ok(CaseSystem {
        structure,
        lattice,
        spline,
        system: AeroelasticSystem {
            angles_per_force,
            q_matrix,
        },
    })
}

fn blank_result(study: &Study, c: &CaseSpec) -> CaseResult {
    let (skin, layup) = match &study.source {
        ModelSource::Thesis(_) => c.layup.kinds(),
        ModelSource::Deck { .. } => (SkinKind::Deck, None),
        ModelSource::Stick(_) => (SkinKind::Stick, None),
    };
    let mut params: std::collections::BTreeMap<String, String> =
        c.params.iter().map(|(k, v)| (k.clone(), fmt_num(*v))).collect();
    if let Layup::Plies(p) = &c.layup {
        params.insert("plies".into(), p.iter().map(|p| p.text()).collect::<Vec<_>>().join(" "));
    }
    CaseResult {
        index: c.index,
        case: c.label.clone(),
        skin,
        skin_element: c.skin_element,
        layup,
        sweep_deg: c.sweep_deg,
        fiber_deg: c.fiber_deg,
        aero: c.aero.clone(),
        spline: c.spline,
        symmetry: c.symmetry,
        mach: c.mach,
        params,
        diverges: false,
        q: None,
        q_psi: None,
        speed_fts: None,
        speed: None,
        ratio: None,
        roots: Vec::new(),
        mode: None,
        flutter_speed: None,
        flutter_speed_fts: None,
        flutter_hz: None,
        flutter: None,
        sensitivities: study
            .sensitivities
            .iter()
            .flat_map(|n| {
                let flutter = study.flutter.is_some().then(|| {
                    [
                        crate::sensitivity::Param::flutter_speed_column(n),
                        crate::sensitivity::Param::flutter_hz_column(n),
                    ]
                });
                std::iter::once(crate::sensitivity::Param::column(n)).chain(flutter.into_iter().flatten())
            })
            .map(|k| (k, None))
            .collect(),
        sensitivity_note: None,
        error: None,
    }
}

/// Run one case (errors become the result's `error`).
pub fn run_case(study: &Study, c: &CaseSpec) -> CaseResult {
    let mut out = Vec::new();
    run_group(study, &[c], &EigenMethod::Auto, &|| false, &mut |r| out.push(r));
    out.pop().unwrap_or_else(|| blank_result(study, c))
}

/// The key of the structure a case needs: cases with equal keys share one structure.
pub(crate) fn structure_key(c: &CaseSpec) -> String {
    format!(
        "{:?}|{}|{:?}|{:?}|{}|{:?}",
        c.layup,
        c.sweep_deg.to_bits(),
        c.fiber_deg.map(f64::to_bits),
        c.region_fiber_deg.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        dash(&c.skin_element),
        c.params
            .iter()
            .map(|(k, v)| (k.clone(), v.to_bits()))
            .collect::<Vec<_>>()
    )
}

/// Run cases that share one structure (equal [`structure_key`]): the structure is built and
/// factored once, the spline rows and `G C D^T` once per spline; each case then needs only
/// its force matrix and the small eigenproblem. A case's numbers are the same as when it
/// runs alone. `stop` is checked before each case; each finished result goes to `done`.
pub(crate) fn run_group(
    study: &Study,
    cases: &[&CaseSpec],
    eigen: &EigenMethod,
    stop: &dyn Fn() -> bool,
    done: &mut dyn FnMut(CaseResult),
) {
    let Some(first) = cases.first() else {
        return;
    };
    let built = case_model(study, first).and_then(|(model, spc, lattice)| {
        Structure::new(
            &model,
            &SolveOptions {
                spc_set: spc,
                ..SolveOptions::from_params(&model)
            },
        )
        .map(|s| (s, lattice, Arc::clone(&model.model)))
        .map_err(|e| e.to_string())
    });
    let (structure, lattice, cards) = match built {
        Ok(x) => x,
        Err(e) => {
            for c in cases {
                if stop() {
                    return;
                }
                let mut r = blank_result(study, c);
                r.error = Some(e.clone());
                done(r);
            }
            return;
        }
    };
    // One set of spline rows and one `G C D^T` per spline kind, shared by the group's cases.
    type SplineRows = Result<(SplineMatrix, Arc<nalgebra::DMatrix<f64>>), String>;
    let mut splines: std::collections::BTreeMap<SplineKind, SplineRows> = Default::default();
    // The structure's natural modes, once for the group (only drawn with a divergence mode).
    let natural = if study.natural_modes > 0 && computes_modes(study) {
        natural_modes(&structure, study.natural_modes)
    } else {
        Vec::new()
    };
    // The flutter basis, once for the group; each flutter analysis once per (symmetry, Mach,
    // spline): it does not depend on the case's steady aero model, nor on its spline where
    // the flutter lattice is refined (its own spline).
    let flutter_basis = study
        .flutter
        .as_ref()
        .filter(|_| cases.iter().any(|c| c.flutter))
        .map(|f| crate::case_flutter::basis(&structure, f.modes));
    type FlutterKey = (String, u64, Option<SplineKind>);
    type Solved = Result<
        (
            wingdiv_core::results::CaseFlutter,
            crate::case_flutter::FlutterSensitivities,
        ),
        String,
    >;
    let mut flutters: std::collections::BTreeMap<FlutterKey, Solved> = Default::default();
    // The element derivatives of the sensitivities, once for the group.
    let derivatives = crate::sensitivity::all_derivatives(study, first, &cards, &structure);
    for c in cases {
        if stop() {
            return;
        }
        let entry = splines
            .entry(c.spline)
            .or_insert_with(|| spline_rows(&structure, &lattice, c.spline, node_tolerance(study)));
        let mut r = blank_result(study, c);
        match entry {
            Err(e) => r.error = Some(e.clone()),
            Ok((rows, apf)) => {
                if let Err(e) = derivatives.as_ref().map_err(Clone::clone).and_then(|d| {
                    solve_case(
                        study, c, eigen, &structure, &cards, d, &lattice, rows, apf, &natural, &mut r,
                    )
                }) {
                    r.error = Some(e);
                } else if let (Some(f), Some(basis), true) = (&study.flutter, &flutter_basis, c.flutter) {
                    let key = (
                        c.symmetry.name().to_string(),
                        f.mach.unwrap_or(c.mach).to_bits(),
                        f.boxes.is_none().then_some(c.spline),
                    );
                    let solved = flutters
                        .entry(key)
                        .or_insert_with(|| {
                            let derivs = derivatives.as_ref().map_err(Clone::clone)?;
                            let sens = (!derivs.params.is_empty()).then_some((derivs, cards.as_ref()));
                            basis.as_ref().map_err(Clone::clone).and_then(|b| {
                                crate::case_flutter::solve(
                                    study,
                                    c,
                                    f,
                                    &structure,
                                    &lattice,
                                    rows,
                                    b,
                                    computes_modes(study),
                                    sens,
                                    &mut |_| {},
                                )
                            })
                        })
                        .clone();
                    match solved {
                        Ok((fl, (values, note))) => {
                            for (name, v) in values {
                                r.sensitivities
                                    .insert(crate::sensitivity::Param::flutter_speed_column(&name), v.map(|x| x.0));
                                r.sensitivities
                                    .insert(crate::sensitivity::Param::flutter_hz_column(&name), v.map(|x| x.1));
                            }
                            if let Some(n) = note {
                                r.sensitivity_note = Some(match r.sensitivity_note.take() {
                                    Some(d) => format!("{d}; {n}"),
                                    None => n,
                                });
                            }
                            r.flutter_speed = fl.flutter.as_ref().map(|x| x.speed);
                            r.flutter_speed_fts = fl.flutter.as_ref().map(|x| x.speed_fts);
                            r.flutter_hz = fl.flutter.as_ref().map(|x| x.frequency_hz);
                            r.flutter = Some(fl);
                        }
                        Err(e) => r.error = Some(e),
                    }
                }
            }
        }
        done(r);
    }
}

/// Node coincidence tolerance of the thesis splines: decks carry coordinates rounded to
/// 8-character fields, so a deck source accepts 1e-3 model length units.
fn node_tolerance(study: &Study) -> Option<f64> {
    match study.source {
        ModelSource::Deck { .. } => Some(1e-3),
        _ => None,
    }
}

fn spline_rows(
    structure: &Structure,
    lattice: &Lattice,
    kind: SplineKind,
    tolerance: Option<f64>,
) -> Result<(SplineMatrix, Arc<nalgebra::DMatrix<f64>>), String> {
    let spline: Box<dyn wingdiv_aero::spline::Spline> = match kind {
        SplineKind::Direct => Box::new(ThesisDirect { tolerance }),
        SplineKind::Indirect => Box::new(ThesisIndirect { tolerance }),
        SplineKind::Surface => Box::new(SurfaceSpline::default()),
        SplineKind::RigidChord => Box::new(StickSpline),
    };
    let set = SplineSet::single(kind.name(), spline, lattice);
    let rows = set.build(structure, lattice).map_err(|e| e.to_string())?;
    let n = lattice.len();
    let sys = AeroelasticSystem::new(structure, &rows.d, &rows.alpha, nalgebra::DMatrix::zeros(n, n))
        .map_err(|e| e.to_string())?;
    Ok((rows, sys.angles_per_force))
}

/// The case's aero force matrix (per q per rad) on `lattice`: its model with the study's
/// settings for that model, at the case's Mach number and symmetry.
fn case_force_matrix(study: &Study, c: &CaseSpec, lattice: &Lattice) -> Result<nalgebra::DMatrix<f64>, String> {
    let settings = study
        .aero_settings
        .get(&c.aero)
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    let aero = wingdiv_aero::registry::build(&c.aero, &settings).map_err(|e| e.to_string())?;
    let flow = Flow {
        mach: c.mach,
        symmetry: c.symmetry,
        ground_z: None,
    };
    aero.force_matrix(lattice, &flow).map_err(|e| e.to_string())
}

fn solve_case(
    study: &Study,
    c: &CaseSpec,
    eigen: &EigenMethod,
    structure: &Structure,
    cards: &wingdiv_core::model::Model,
    derivatives: &crate::sensitivity::Derivatives,
    lattice: &Lattice,
    rows: &SplineMatrix,
    angles_per_force: &Arc<nalgebra::DMatrix<f64>>,
    natural: &[StructureMode],
    r: &mut CaseResult,
) -> Result<(), String> {
    let q_matrix = case_force_matrix(study, c, lattice)?;
    let system = AeroelasticSystem {
        angles_per_force: Arc::clone(angles_per_force),
        q_matrix,
    };
    let roots = system.roots_with(eigen).map_err(|e| e.to_string())?;
    r.roots = roots
        .roots
        .iter()
        .take(study.roots)
        .map(|x| RootSummary {
            q: x.q,
            kind: x.kind,
            imag: x.imag,
            converged: x.converged,
        })
        .collect();
    // A root that failed its residual check is listed, flagged, never the divergence root.
    let Some(root) = roots.divergence().next() else {
        return Ok(());
    };
    r.diverges = true;
    r.q = Some(root.q);
    let q_pa = root.q * study.pa_per_pressure;
    r.q_psi = Some(q_pa / 6894.757293168361);
    // U = sqrt(2 q / rho) in ft/s: q in lbf/ft², rho in slug/ft³.
    let q_psf = q_pa / 47.88025898033584;
    let u_fts = (2.0 * q_psf / study.density_slug_ft3).sqrt();
    r.speed_fts = Some(u_fts);
    r.speed = Some(u_fts / study.fts_per_speed);
    if !study.sensitivities.is_empty() {
        let (values, note) = crate::sensitivity::divergence(
            study,
            derivatives,
            cards,
            structure,
            rows,
            &system,
            &roots,
            root.q,
            &root.mode,
        )?;
        let psi_per_model = study.pa_per_pressure / 6894.757293168361;
        r.sensitivities = values
            .into_iter()
            .map(|(n, v)| (crate::sensitivity::Param::column(&n), v.map(|d| d * psi_per_model)))
            .collect();
        r.sensitivity_note = note;
    }
    if computes_modes(study) {
        let mut mode = mode_of(structure, lattice, rows, &system, root.q, &root.mode);
        mode.stored = study.modes;
        mode.natural_modes = natural
            .iter()
            .map(|n| NaturalMode {
                frequency_hz: n.frequency_hz,
                eigenvalue: n.eigenvalue,
                translations: on_grids(&mode.grids, &n.translations),
            })
            .collect();
        r.mode = Some(mode);
    }
    Ok(())
}

/// One natural mode of a structure, before it is put on a divergence mode's grids.
#[derive(Debug, Clone)]
pub struct StructureMode {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Eigenvalue ω² ((rad/s)²).
    pub eigenvalue: f64,
    /// Translation per grid, normalised to a largest of 1.
    pub translations: Vec<(NodeId, [f64; 3])>,
}

/// The `count` lowest natural modes of `structure` (lumped mass). Empty where the structure
/// has no mass or the eigensolution fails: natural modes are drawn, not used in any number.
pub fn natural_modes(structure: &Structure, count: usize) -> Vec<StructureMode> {
    let Ok(m) = structure.modes(count, MassKind::Lumped) else {
        return Vec::new();
    };
    m.shapes
        .iter()
        .zip(m.frequencies_hz.iter().zip(&m.eigenvalues))
        .map(|(u, (f, ev))| {
            let t: Vec<(NodeId, [f64; 3])> = u.nodes().iter().map(|n| (*n, u.translation(*n))).collect();
            let largest = t
                .iter()
                .map(|(_, v)| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                .fold(0.0, f64::max);
            let s = if largest > 0.0 { 1.0 / largest } else { 0.0 };
            StructureMode {
                frequency_hz: *f,
                eigenvalue: *ev,
                translations: t.into_iter().map(|(n, v)| (n, v.map(|x| x * s))).collect(),
            }
        })
        .collect()
}

/// Translations in the order of `grids` (zero for a grid the mode does not have).
fn on_grids(grids: &[GridShape], t: &[(NodeId, [f64; 3])]) -> Vec<[f64; 3]> {
    let by_id: std::collections::BTreeMap<u32, [f64; 3]> = t.iter().map(|(n, v)| (n.0, *v)).collect();
    grids
        .iter()
        .map(|g| by_id.get(&g.grid).copied().unwrap_or([0.0; 3]))
        .collect()
}

/// The structural shape of a divergence mode: the deflection under the mode's box forces at q.
fn mode_of(
    structure: &Structure,
    lattice: &Lattice,
    rows: &SplineMatrix,
    system: &AeroelasticSystem,
    q: f64,
    angles: &[f64],
) -> DivergenceMode {
    let x = nalgebra::DVector::from_column_slice(angles);
    // The box lift at q for this mode: q · A · α (A per unit q and unit angle).
    let f = &system.q_matrix * x * q;
    let p = rows.transfer_forces(f.as_slice());
    let u = structure.solve_loads(&[p]);
    let grids = match u.first() {
        Some(u) => u
            .nodes()
            .iter()
            .map(|n| grid_shape(structure, *n, u.translation(*n)))
            .collect(),
        None => Vec::new(),
    };
    DivergenceMode {
        box_angles: angles.to_vec(),
        box_points: box_points(lattice),
        grids,
        elements: element_shapes(structure),
        box_corners: box_corners(lattice),
        box_forces: f.as_slice().to_vec(),
        natural_modes: Vec::new(),
        stored: true,
    }
}

/// A grid of `structure` with translation `t`, for drawing.
pub(crate) fn grid_shape(structure: &Structure, n: NodeId, t: [f64; 3]) -> GridShape {
    GridShape {
        grid: n.0,
        x: structure.geometry.position(n).map_or([0.0; 3], |p| [p.x, p.y, p.z]),
        t,
    }
}

/// Every element of `structure` (id, card, grids), for drawing.
pub(crate) fn element_shapes(structure: &Structure) -> Vec<ElementShape> {
    structure
        .elements
        .iter()
        .map(|e| ElementShape {
            id: e.id().0,
            card: e.card().to_string(),
            grids: e.nodes().iter().map(|n| n.0).collect(),
        })
        .collect()
}

/// The force point of every box (basic), box order.
pub(crate) fn box_points(lattice: &Lattice) -> Vec<[f64; 3]> {
    lattice
        .boxes
        .iter()
        .map(|b| {
            let p = b.force_point();
            [p.x, p.y, p.z]
        })
        .collect()
}

/// The corners of every box (basic), box order.
pub(crate) fn box_corners(lattice: &Lattice) -> Vec<[[f64; 3]; 4]> {
    lattice
        .boxes
        .iter()
        .map(|b| b.corners.map(|c| [c.x, c.y, c.z]))
        .collect()
}
