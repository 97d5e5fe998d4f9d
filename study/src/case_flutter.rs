//! Flutter of one study case (`[output] flutter = true`, [`crate::flutter_file`]): the same
//! pipeline as a deck's SOL 145 ([`crate::flutter`]) on the case's structure, lattice and
//! spline.
//!
//! ```text
//!   basis    the lowest `modes` natural modes of the structure (lumped mass; once per structure)
//!   GAF      Q_hh(M, k) of the [flutter] aero model through the case's spline rows, with the
//!            case's symmetry image, at every k of the table (or at each iteration's k)
//!   solve    PK / PKNL over the velocities at the density, or K / KE over the positive k
//!   result   the lowest flutter crossing (U_F, f_F), the basis' divergence crossing, the V-g-f
//!            branches, the flutter mode on the grids
//! ```

use crate::Study;
use crate::case::{box_corners, box_points, element_shapes, grid_shape};
use crate::expand::CaseSpec;
use crate::flutter::{ExactGaf, GafBuilder, Theory};
use crate::flutter_file::{BoxSpline, StudyFlutter};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;
use std::sync::Mutex;
use wingdiv_aero::flutter::sensitivity::ModalDerivative;
use wingdiv_aero::flutter::{
    Aerodynamics, Branch, Crossing, CrossingKind, GafTable, Interpolation, ModalSystem, PkOptions,
};
use wingdiv_aero::spline::SplineMatrix;
use wingdiv_aero::{C64, Flow, Lattice};
use wingdiv_core::results::{CaseFlutter, FlutterBranch, FlutterCrossing, FlutterShape};
use wingdiv_core::{MassKind, NodeId, Structure};

/// The modal basis of a structure for flutter.
#[derive(Debug, Clone)]
pub(crate) struct FlutterBasis {
    /// Mode shapes (global DOF vectors).
    pub(crate) phi: Vec<DVector<f64>>,
    /// Generalized masses.
    pub(crate) mass: Vec<f64>,
    /// Circular frequencies.
    pub(crate) omega: Vec<f64>,
    /// Frequencies (Hz).
    pub(crate) hz: Vec<f64>,
    /// The shapes as displacements (for the flutter mode on the grids).
    pub(crate) shapes: Vec<wingdiv_core::Displacements>,
    /// A mode that failed its residual check, noted.
    pub(crate) notes: Vec<String>,
}

/// The lowest `n` natural modes of `structure` (lumped mass); an error where the structure
/// has no mass or a rigid-body mode (a free structure is not supported in studies).
pub(crate) fn basis(structure: &Structure, n: usize) -> Result<FlutterBasis, String> {
    let m = structure
        .modes(n, MassKind::Lumped)
        .map_err(|e| format!("flutter: natural modes: {e}"))?;
    if m.eigenvalues.is_empty() {
        return Err("flutter: the structure has no natural mode (no mass?)".into());
    }
    let omega: Vec<f64> = m.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect();
    if omega.iter().any(|w| *w <= 0.0) {
        return Err(
            "flutter: a rigid-body mode (0 Hz) is in the basis; free-free flutter is not supported: constrain the \
             structure"
                .into(),
        );
    }
    let notes = m
        .converged
        .iter()
        .enumerate()
        .filter(|(_, c)| !**c)
        .map(|(i, _)| {
            format!(
                "mode {} did not pass its residual check ({:.1e})",
                i + 1,
                m.residuals[i]
            )
        })
        .collect();
    Ok(FlutterBasis {
        phi: m.shapes.iter().map(|u| DVector::from_column_slice(&u.values)).collect(),
        mass: m.generalized_mass.clone(),
        omega,
        hz: m.frequencies_hz.clone(),
        shapes: m.shapes,
        notes,
    })
}

/// The reference chord: the study's, or the lattice's area over its span (y extent).
fn ref_chord(f: &StudyFlutter, lattice: &Lattice) -> Result<f64, String> {
    if let Some(c) = f.ref_chord {
        return Ok(c);
    }
    let (lo, hi) = lattice
        .boxes
        .iter()
        .flat_map(|b| b.corners.iter().map(|p| p.y))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, y| (a.0.min(y), a.1.max(y)));
    let span = hi - lo;
    let c = lattice.area() / span;
    if c.is_finite() && c > 0.0 {
        Ok(c)
    } else {
        Err("flutter: the lattice has no span for a reference chord; give [flutter] ref_chord".into())
    }
}

/// The upper spar-cap grids of every span row (root included), front spar first: the hard
/// points of the plate spline of the flutter lattice.
pub(crate) fn spar_cap_grids(p: &crate::ThesisParams) -> Vec<NodeId> {
    let step = if p.is_thesis_layout() { 1 } else { p.chord_subdiv };
    let spars = p.n_spars.max(2);
    (0..p.n_rows())
        .flat_map(|i| (0..spars).map(move |s| NodeId(p.grid_id(i, s * step, true))))
        .collect()
}

/// Flutter sensitivities by parameter name: `(dU_F/dp, df_F/dp)` in the study's speed unit
/// and Hz per unit parameter (`None`: no flutter crossing, no such parameter, or no
/// derivative), and why they are missing where they are.
pub(crate) type FlutterSensitivities = (Vec<(String, Option<(f64, f64)>)>, Option<String>);

/// Solve the flutter of case `c`: see the module documentation. `shape` draws the flutter
/// mode on the grids (for the recordings). `sens` asks for the flutter sensitivities of
/// those parameters ([`crate::flutter_sensitivity`]). `lap` is told when each stage ends (`spline`:
/// the flutter lattice and its spline; `gaf`: the Q_hh table; `pk`: the branches and
/// crossings), for the benchmark's stage times.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    study: &Study,
    c: &CaseSpec,
    f: &StudyFlutter,
    structure: &Structure,
    lattice: &Lattice,
    rows: &SplineMatrix,
    basis: &FlutterBasis,
    shape: bool,
    sens: Option<(&crate::sensitivity::Derivatives, &wingdiv_core::model::Model)>,
    lap: &mut dyn FnMut(&'static str),
) -> Result<(CaseFlutter, FlutterSensitivities), String> {
    let settings = study
        .aero_settings
        .get(&f.aero)
        .cloned()
        .unwrap_or(serde_json::Value::Null);
    let model = wingdiv_aero::registry::build(&f.aero, &settings).map_err(|e| e.to_string())?;
    let mach = f.mach.unwrap_or(c.mach);
    // The flutter lattice: the case's, or the thesis outline refined, on its box_spline.
    let refined = match f.boxes {
        None => None,
        Some((per_bay, chord)) => {
            let source = study.source.with_params(&c.params).map_err(|(_, e)| e)?;
            let p = match &source {
                crate::ModelSource::Thesis(p) => p.clone(),
                crate::ModelSource::Deck { lattice, .. } => lattice.clone(),
                crate::ModelSource::Stick(_) => {
                    return Err(
                        "flutter: [flutter] boxes refines the thesis lattice; a stick source has its own strips (remove \
                         boxes)"
                            .into(),
                    );
                }
            };
            let l = crate::case::thesis_lattice_with(&p, c.sweep_deg, per_bay, chord).map_err(|e| e.to_string())?;
            let generated = matches!(source, crate::ModelSource::Thesis(_));
            let kind = match f.box_spline {
                Some(BoxSpline::Plate) if !generated => {
                    return Err(
                        "flutter: [flutter] box_spline = \"plate\" splines to the generated wing's spar-cap grids; a deck's \
                         structure has its own grid numbering: use box_spline = \"surface\""
                            .into(),
                    );
                }
                Some(k) => k,
                None if generated => BoxSpline::Plate,
                None => BoxSpline::Surface,
            };
            let set = match kind {
                BoxSpline::Plate => {
                    let spline = wingdiv_aero::spline::PlateSpline {
                        label: "[flutter] box_spline = \"plate\" (upper spar-cap grids)".into(),
                        grids: spar_cap_grids(&p),
                        dz: 0.0,
                    };
                    wingdiv_aero::spline::SplineSet::single("plate", Box::new(spline), &l)
                }
                BoxSpline::Surface => {
                    let spline = wingdiv_aero::spline::SurfaceSpline {
                        // the outline reaches 0.25 c ahead of the front spar and 0.75 c behind
                        // the rear one (c the box width): a reach of half the chord's boxes
                        // covers it
                        reach_chords: 0.5 * chord as f64 + 1.0,
                        ..Default::default()
                    };
                    wingdiv_aero::spline::SplineSet::single("surface", Box::new(spline), &l)
                }
            };
            // The plate spline is SPLINE1's, seen at the box centre as Nastran does (plunge and
            // pitch there, the force point's plunge from them); the surface spline at the
            // force and control points themselves.
            let points = match kind {
                BoxSpline::Plate => crate::sol144::BoxPoints::Centre,
                BoxSpline::Surface => crate::sol144::BoxPoints::Exact,
            };
            let (r, _) = crate::sol144::build_splines(&set, structure, &l, points)
                .map_err(|e| format!("flutter: spline of the flutter lattice: {e}"))?;
            Some((l, r))
        }
    };
    let (lattice, rows) = match &refined {
        Some((l, r)) => (l, r),
        None => (lattice, rows),
    };
    let c_ref = ref_chord(f, lattice)?;
    let b = 0.5 * c_ref;
    // The mode derivatives of the parameters that have one (PK / PKNL on a k table only),
    // as extra columns of the box motion.
    let mut sens_note: Option<String> = None;
    let names: Vec<String> = sens.map_or_else(Vec::new, |(d, _)| d.params.iter().map(|(n, _)| n.clone()).collect());
    let differentiable = !f.method.is_k() && !f.exact_k;
    if !names.is_empty() && !differentiable {
        sens_note = Some(
            "flutter sensitivities: only the PK and PKNL methods on a k table are differentiated (not the K methods, \
             nor exact_k = true): the dflutter columns are empty"
                .into(),
        );
    }
    // the parameters with a derivative (indices into `names`) and their basis derivatives
    let mut with: Vec<usize> = Vec::new();
    let mut moved = Vec::new();
    if let (Some((d, model)), true) = (sens, differentiable) {
        let phi_f = crate::flutter_sensitivity::modes_f(structure, basis);
        let solved = d.mode_actions(model, structure, &phi_f).and_then(|actions| {
            with = (0..actions.len()).filter(|i| actions[*i].is_some()).collect();
            let used: Vec<&crate::sensitivity::ModeActions> = actions.iter().flatten().collect();
            crate::flutter_sensitivity::basis_derivatives(structure, basis, &phi_f, &used)
        });
        match solved {
            Ok(v) => moved = v,
            Err(e) => {
                sens_note = Some(e);
                with.clear();
            }
        }
    }
    let n_modes = basis.phi.len();
    let mut phi = basis.phi.clone();
    for d in &moved {
        phi.extend(d.phi.iter().cloned());
    }
    let (h_fp, h_cp, alpha) = GafBuilder::modal_motion(rows, lattice, &phi);
    lap("spline");
    let builder = GafBuilder {
        lattice,
        theory: Theory::Lattice(model.as_ref()),
        flow: Flow {
            mach,
            symmetry: c.symmetry,
            ground_z: None,
        },
        c_ref,
        h_fp,
        h_cp,
        alpha,
    };
    let mut notes = basis.notes.clone();
    let interpolation = if f.spline {
        Interpolation::Spline
    } else {
        Interpolation::Linear
    };
    let mut dq_tables: Vec<GafTable> = Vec::new();
    let aero: Box<dyn Aerodynamics + '_> = if f.exact_k {
        Box::new(ExactGaf {
            builder: &builder,
            mach,
            cache: Mutex::new(BTreeMap::new()),
        })
    } else {
        let full =
            f.k.iter()
                .map(|&k| builder.q(mach, k).map(|q| (k, q)))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| format!("flutter: {} at M {mach}: {e}", f.aero))?;
        // Q_hh, and each parameter's dQ_hh = dPhi^T R Phi + Phi^T R dPhi from the blocks
        let n = n_modes;
        let pairs: Vec<(f64, DMatrix<C64>)> = full
            .iter()
            .map(|(k, q)| (*k, q.view((0, 0), (n, n)).into_owned()))
            .collect();
        for j in 0..moved.len() {
            let o = n * (1 + j);
            let dq = full
                .iter()
                .map(|(k, q)| (*k, q.view((o, 0), (n, n)) + q.view((0, o), (n, n))))
                .collect();
            dq_tables.push(GafTable::new(mach, dq, interpolation).map_err(|e| format!("flutter: {e}"))?);
        }
        Box::new(GafTable::new(mach, pairs, interpolation).map_err(|e| format!("flutter: {e}"))?)
    };
    lap("gaf");
    let mut sys = ModalSystem::diagonal(&basis.mass, &basis.omega);
    if f.damping > 0.0 {
        if f.method.is_k() {
            sys.stiffness_damping = vec![f.damping; basis.omega.len()];
        } else {
            for i in 0..basis.omega.len() {
                sys.damping[(i, i)] = f.damping * basis.omega[i] * basis.mass[i];
            }
        }
    }
    let rho = f.density;
    let err = |e: wingdiv_aero::flutter::FlutterError| format!("flutter: {e}");
    let (branches, mut crossings): (Vec<Branch>, Vec<Crossing>) = if f.method.is_k() {
        let mut ks: Vec<f64> = f.k.iter().copied().filter(|k| *k > 0.0).collect();
        ks.reverse();
        let br = wingdiv_aero::flutter::k_method(&sys, aero.as_ref(), rho, &ks, b).map_err(err)?;
        let x = wingdiv_aero::flutter::k_crossings(&sys, aero.as_ref(), &br, b).map_err(err)?;
        (br, x)
    } else {
        let pk = PkOptions {
            eps: f.eps,
            ..Default::default()
        };
        let pairs: Vec<(f64, f64)> = f.velocities.iter().map(|&v| (rho, v)).collect();
        let br = wingdiv_aero::flutter::pk_pairs(&sys, aero.as_ref(), &pairs, b, &pk).map_err(err)?;
        let x = wingdiv_aero::flutter::pk_crossings(&sys, aero.as_ref(), &br, b, &pk).map_err(err)?;
        (br, x)
    };
    lap("pk");
    if f.method.is_k() {
        // K / KE: report only the crossings inside the study's velocity range
        let (lo, hi) = (
            f.velocities.first().copied().unwrap_or(0.0),
            f.velocities.last().copied().unwrap_or(f64::INFINITY),
        );
        crossings.retain(|x| x.velocity >= lo * (1.0 - 1e-12) && x.velocity <= hi * (1.0 + 1e-12));
    }
    let unconverged = branches
        .iter()
        .flat_map(|b| b.rows.iter())
        .filter(|r| !r.converged)
        .count();
    if unconverged > 0 {
        notes.push(format!("{unconverged} PK roots did not converge to eps {}", f.eps));
    }
    if !f.exact_k {
        let (lo, hi) = (f.k.first().copied().unwrap_or(0.0), f.k.last().copied().unwrap_or(0.0));
        let outside = branches
            .iter()
            .flat_map(|b| b.rows.iter())
            .filter(|r| !r.real && (r.k < lo * (1.0 - 1e-9) || r.k > hi * (1.0 + 1e-9)))
            .count();
        if outside > 0 {
            notes.push(format!(
                "{outside} rows lie outside the k table [{lo}, {hi}]: Q_hh extrapolated linearly (as Nastran); widen \
                 [flutter] k or set exact_k = true"
            ));
        }
    }
    let per_speed = f.velocity_per_speed;
    let crossing = |x: &Crossing| {
        let speed = x.velocity / per_speed;
        FlutterCrossing {
            kind: x.kind.name().into(),
            mode: x.mode,
            speed,
            speed_fts: speed * study.fts_per_speed,
            frequency_hz: x.frequency_hz,
            k: x.k,
            dynamic_pressure: x.dynamic_pressure,
        }
    };
    let first = |kind: CrossingKind| crossings.iter().find(|x| x.kind == kind);
    let mut values: Vec<(String, Option<(f64, f64)>)> = names.iter().map(|n| (n.clone(), None)).collect();
    if let (Some(x), false) = (first(CrossingKind::Flutter), moved.is_empty()) {
        let diag = |v: &[f64]| DMatrix::from_fn(v.len(), v.len(), |i, j| if i == j { v[i] } else { 0.0 });
        let params: Vec<ModalDerivative> = moved
            .iter()
            .zip(&dq_tables)
            .map(|(d, t)| {
                // the PK's viscous modal damping g omega_i m_i moves with omega_i and m_i
                let damping: Vec<f64> = if f.damping > 0.0 {
                    (0..n_modes)
                        .map(|i| f.damping * (d.omega[i] * basis.mass[i] + basis.omega[i] * d.mass[i]))
                        .collect()
                } else {
                    vec![0.0; n_modes]
                };
                ModalDerivative {
                    mass: diag(&d.mass),
                    damping: diag(&damping),
                    stiffness: diag(&d.stiffness),
                    gaf: t.at(x.k),
                }
            })
            .collect();
        match wingdiv_aero::flutter::sensitivity::crossing_derivatives(&sys, aero.as_ref(), x, rho, b, &params) {
            Ok(d) => {
                for (i, d) in with.iter().zip(d) {
                    values[*i].1 = Some((d.velocity / per_speed, d.omega / (2.0 * std::f64::consts::PI)));
                }
            }
            Err(e) => {
                sens_note = Some(format!(
                    "flutter sensitivities at U_F = {:.2} {}: {e}",
                    x.velocity / per_speed,
                    study.info.speed_unit
                ))
            }
        }
    }
    let drawn = if shape {
        first(CrossingKind::Flutter).map(|x| flutter_shape(structure, lattice, basis, &x.shape))
    } else {
        None
    };
    Ok((
        CaseFlutter {
            method: f.method.name().into(),
            aero: f.aero.clone(),
            mach,
            density: rho,
            ref_chord: c_ref,
            natural_hz: basis.hz.clone(),
            flutter: first(CrossingKind::Flutter).map(crossing),
            divergence: first(CrossingKind::Divergence).map(crossing),
            crossings: crossings.iter().map(crossing).collect(),
            branches: branches
                .iter()
                .map(|b| FlutterBranch {
                    mode: b.mode,
                    speed: b.rows.iter().map(|r| r.velocity / per_speed).collect(),
                    damping: b.rows.iter().map(|r| r.damping).collect(),
                    frequency_hz: b.rows.iter().map(|r| r.frequency_hz).collect(),
                })
                .collect(),
            notes,
            shape: drawn,
            stored: study.modes,
        },
        (values, sens_note),
    ))
}

/// The structural flutter mode `u = sum_i phi_i z_i` on the grids, largest |u| 1.
fn flutter_shape(structure: &Structure, lattice: &Lattice, basis: &FlutterBasis, z: &DVector<C64>) -> FlutterShape {
    let nodes: Vec<NodeId> = basis.shapes.first().map(|u| u.nodes().to_vec()).unwrap_or_default();
    let mut re = vec![[0.0; 3]; nodes.len()];
    let mut im = vec![[0.0; 3]; nodes.len()];
    for (u, zi) in basis.shapes.iter().zip(z.iter()) {
        for (k, n) in nodes.iter().enumerate() {
            let t = u.translation(*n);
            for d in 0..3 {
                re[k][d] += zi.re * t[d];
                im[k][d] += zi.im * t[d];
            }
        }
    }
    let big = re
        .iter()
        .zip(&im)
        .map(|(a, b)| (0..3).map(|d| a[d] * a[d] + b[d] * b[d]).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let s = if big > 0.0 { 1.0 / big } else { 0.0 };
    FlutterShape {
        grids: nodes
            .iter()
            .zip(&re)
            .map(|(n, t)| grid_shape(structure, *n, t.map(|v| v * s)))
            .collect(),
        imag: im.iter().map(|t| t.map(|v| v * s)).collect(),
        elements: element_shapes(structure),
        box_points: box_points(lattice),
        box_corners: box_corners(lattice),
    }
}
