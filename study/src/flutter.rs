//! Flutter of a Nastran deck (SOL 145): every subcase with `FMETHOD =`, its FLUTTER card's
//! method and FLFACT lists, on the natural modes of the subcase's `METHOD` and the doublet
//! lattice of its CAERO1 panels.
//!
//! ```text
//!   modes       phi (g-set), generalized mass m_i, omega_i: the lowest natural modes of METHOD
//!               (EIGRL/EIGR), PARAM LMODES (count) or LFREQ/HFREQ (range, Hz)
//!   normalwash  w_j/V = alpha_j - i (2 k / c_ref) h_cp,j       per mode, at box j's control point
//!               h_cp = h_fp - alpha (x_cp - x_fp)             (the spline's plunge and pitch)
//!   forces      F_j / q = unsteady_box_forces(A(M, k), w)     doublet lattice, the deck's images
//!   GAF         Q_hh(M, k)[i, m] = sum_j h_fp,j(phi_i) F_j(m)  at every MKAERO pair
//!   flutter     wingdiv_aero::flutter: PK / PKNL / K / KE on M = diag(m), K = diag(m omega^2)
//! ```
//! The splines are the divergence's (SPLINE1, SPLINE2, at the box centre by default:
//! [`BoxPoints`]); `h_fp` is the normal displacement at the force point (quarter chord) and
//! `alpha` the box's nose-up angle, so the virtual work of the box forces is Nastran's
//! (`SKJ` moves the quarter-chord force to the centre with its moment). `k = omega b / V`
//! with `b = REFC / 2` of AERO; densities are FLFACT ratios times AERO RHOREF; PARAM VREF
//! divides the output velocities, as Nastran prints them.
//!
//! Interpolation in `k` is the FLUTTER card's IMETH (linear, or the spline) over the MKAERO
//! list at the FLFACT Mach number (which must be in the list: no interpolation in Mach), or,
//! with [`FlutterOptions::exact_k`], the doublet lattice evaluated at the `k` of every
//! iteration (cached). CAERO4 panels run unsteady strip theory instead
//! (`wingdiv_aero::flutter::strip`: Theodorsen's exact function, PAERO4 `CLA = 0`,
//! `CIRC = 0`). Structural damping: `SDAMP =` a TABDMP1 table of `g` (G, CRIT or Q) at each
//! mode's frequency, as the modal viscous damping `B_ii = g_i omega_i m_i` of the PK methods
//! (PARAM KDAMP = 1, the default) or as complex stiffness `K (1 + i g)` of the K methods
//! (KDAMP = -1); the other two pairings are refused.

use crate::sol144::{BoxPoints, NastranError, build_splines, deck_ground, deck_symmetry};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;
use std::sync::Mutex;
use wingdiv_aero::divergence::AeroelasticSystem;
use wingdiv_aero::flutter::strip::Strip;
use wingdiv_aero::flutter::{
    Aerodynamics, Branch, Crossing, CrossingKind, FlutterError, GafTable, Interpolation, ModalSystem, PkOptions,
};
use wingdiv_aero::spline::{SplineMatrix, nastran_splines};
use wingdiv_aero::{AeroModel, C64, Flow, Lattice, unsteady_box_forces};
use wingdiv_core::aerodata::{AeroData, Flutter, FlutterMethod};
use wingdiv_core::bulk::LoadedDeck;
use wingdiv_core::element::MassKind;
use wingdiv_core::error::ErrorClass;
use wingdiv_core::{SolveOptions, Structure};

impl From<FlutterError> for NastranError {
    fn from(e: FlutterError) -> NastranError {
        NastranError::Request {
            class: e.class(),
            message: format!("flutter: {e}"),
        }
    }
}

/// Choices of a deck flutter run (`wingdiv flutter`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlutterOptions {
    /// Override the FLUTTER card's method.
    pub method: Option<FlutterMethod>,
    /// Override the number of modes (PARAM LMODES).
    pub modes: Option<usize>,
    /// Evaluate the doublet lattice at the exact `k` of each iteration instead of
    /// interpolating over the MKAERO list.
    pub exact_k: bool,
    /// Where the splines see the boxes.
    pub box_points: BoxPoints,
    /// Settings of the doublet lattice (`{"kernel": "parabolic"}` for NASTRAN-95's kernel;
    /// null: the defaults, MSC Nastran's quartic kernel).
    pub aero_settings: serde_json::Value,
}

/// One (Mach, density) point of a subcase (for PKNL: the whole paired list).
#[derive(Debug, Clone)]
pub struct FlutterPoint {
    /// Mach number.
    pub mach: f64,
    /// Density ratio (to AERO RHOREF).
    pub density_ratio: f64,
    /// Density.
    pub density: f64,
    /// The tracked branches (one per mode).
    pub branches: Vec<Branch>,
    /// Their crossings, lowest velocity first.
    pub crossings: Vec<Crossing>,
    /// The cross-check of divergence: the lowest static divergence dynamic pressure of the
    /// whole structure (no modal truncation) with the steady aerodynamics of the same boxes
    /// and splines at this Mach number (SOL 144's DIVERG root), if there is one.
    pub static_divergence_q: Option<f64>,
}

impl FlutterPoint {
    /// The lowest-velocity crossing of `kind`.
    pub fn first(&self, kind: CrossingKind) -> Option<&Crossing> {
        self.crossings.iter().find(|c| c.kind == kind)
    }
}

/// The flutter of one subcase.
#[derive(Debug, Clone)]
pub struct SubcaseFlutter {
    /// Subcase id.
    pub id: u32,
    /// FLUTTER card id.
    pub flutter_id: u32,
    /// The method used.
    pub method: FlutterMethod,
    /// Natural frequencies of the subcase's modal basis (Hz).
    pub natural_hz: Vec<f64>,
    /// The points.
    pub points: Vec<FlutterPoint>,
}

/// The outcome of a deck flutter run.
#[derive(Debug, Clone)]
pub struct DeckFlutter {
    /// Natural frequencies of the first subcase's basis (Hz; every subcase has its own in
    /// [`SubcaseFlutter::natural_hz`]).
    pub natural_hz: Vec<f64>,
    /// PARAM VREF (output velocities are divided by it).
    pub vref: f64,
    /// Per subcase.
    pub subcases: Vec<SubcaseFlutter>,
    /// What the run chose or noticed.
    pub notes: Vec<String>,
}

/// `Q_hh(k)` of the doublet lattice at one Mach number, evaluated at any `k` (cached).
pub(crate) struct ExactGaf<'a> {
    pub(crate) builder: &'a GafBuilder<'a>,
    pub(crate) mach: f64,
    pub(crate) cache: Mutex<BTreeMap<u64, DMatrix<C64>>>,
}

impl Aerodynamics for ExactGaf<'_> {
    fn q(&self, k: f64) -> Result<DMatrix<C64>, FlutterError> {
        let key = k.to_bits();
        if let Some(q) = self.cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
            return Ok(q);
        }
        let q = self
            .builder
            .q(self.mach, k)
            .map_err(|e| FlutterError::Input(format!("doublet lattice at M {}, k {k}: {e}", self.mach)))?;
        if let Ok(mut c) = self.cache.lock() {
            c.insert(key, q.clone());
        }
        Ok(q)
    }
    fn k_floor(&self) -> f64 {
        1e-4
    }
}

/// The aerodynamic theory of the generalized forces.
pub(crate) enum Theory<'a> {
    /// The doublet lattice of CAERO1 panels (through the `AeroModel` trait).
    Lattice(&'a dyn AeroModel),
    /// Theodorsen strips of CAERO4 panels.
    Strips(Vec<Strip>),
}

/// What the generalized forces need: the lattice, the theory, the modal plunge and pitch.
pub(crate) struct GafBuilder<'a> {
    pub(crate) lattice: &'a Lattice,
    pub(crate) theory: Theory<'a>,
    pub(crate) flow: Flow,
    pub(crate) c_ref: f64,
    /// Per box and mode: plunge at the force point.
    pub(crate) h_fp: DMatrix<f64>,
    /// Per box and mode: plunge at the control point.
    pub(crate) h_cp: DMatrix<f64>,
    /// Per box and mode: nose-up angle.
    pub(crate) alpha: DMatrix<f64>,
}

impl GafBuilder<'_> {
    /// The plunge and pitch of every box in every mode `phi` through the spline rows: at
    /// the force point, at the control point (`h_fp - alpha (x_cp - x_fp)` along the flow),
    /// and the nose-up angle.
    pub(crate) fn modal_motion(
        spline: &SplineMatrix,
        basic: &Lattice,
        phi: &[DVector<f64>],
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let h_fp = rows_times(&spline.d, phi);
        let alpha = rows_times(&spline.alpha, phi);
        let h_cp = DMatrix::from_fn(h_fp.nrows(), h_fp.ncols(), |j, m| {
            let bx = &basic.boxes[j];
            h_fp[(j, m)] - alpha[(j, m)] * (bx.control - bx.force_point()).dot(&bx.flow_dir())
        });
        (h_fp, h_cp, alpha)
    }

    /// `Q_hh(M, k)`: generalized forces per dynamic pressure of every mode's motion.
    pub(crate) fn q(&self, mach: f64, k: f64) -> Result<DMatrix<C64>, wingdiv_aero::AeroError> {
        let model = match &self.theory {
            Theory::Lattice(m) => *m,
            Theory::Strips(strips) => {
                return wingdiv_aero::flutter::strip::strip_gaf(strips, k, 0.5 * self.c_ref)
                    .map_err(|e| wingdiv_aero::AeroError::Unsupported(e.to_string()));
            }
        };
        let kl = 2.0 * k / self.c_ref;
        let a = model.unsteady_aic(self.lattice, &Flow { mach, ..self.flow }, kl)?;
        let (nb, nm) = self.alpha.shape();
        let w = DMatrix::from_fn(nb, nm, |j, m| C64::new(self.alpha[(j, m)], -kl * self.h_cp[(j, m)]));
        let f = unsteady_box_forces(self.lattice, &a, &w)?;
        let h = self.h_fp.map(C64::from);
        Ok(h.transpose() * f)
    }
}

fn rows_times(rows: &[Vec<(usize, f64)>], phi: &[DVector<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), phi.len(), |j, m| {
        rows[j].iter().map(|(g, c)| c * phi[m][*g]).sum()
    })
}

fn usage(m: impl Into<String>) -> NastranError {
    NastranError::Request {
        class: ErrorClass::Usage,
        message: m.into(),
    }
}

fn unsupported(m: impl Into<String>) -> NastranError {
    NastranError::Request {
        class: ErrorClass::Unsupported,
        message: m.into(),
    }
}

/// The PAERO4 cards wingdiv's unsteady strip theory honours: `CLA = 0` (slope 2 pi),
/// `CIRC = 0` (Theodorsen's exact function) and no control surfaces; anything else is an
/// error naming the card, not an approximation.
fn check_strip_properties(aero: &AeroData) -> Result<(), NastranError> {
    for p in aero.paero4s.values() {
        let what = if p.cla != 0 {
            Some(format!("CLA = {} (lift slopes from LCLA)", p.cla))
        } else if p.circ != 0 {
            Some(format!("CIRC = {} (the exponential approximation of C(k))", p.circ))
        } else if p.strips.iter().any(|s| s.doc != 0.0 || s.caoc != 0.0 || s.gapoc != 0.0) {
            Some("control surfaces (DOC, CAOC, GAPOC not 0)".to_string())
        } else {
            None
        };
        if let Some(w) = what {
            return Err(unsupported(format!(
                "{}: PAERO4 {}: {w} is not supported by wingdiv's unsteady strip theory (CLA = 0, CIRC = 0, no \
                 control surfaces)",
                p.source, p.id
            )));
        }
    }
    Ok(())
}

/// The strips of a CAERO4 lattice (one box per strip) with each mode's plunge at the quarter
/// chord and pitch; a swept strip is refused (the strips are unswept 2-D sections).
pub(crate) fn strip_sections(
    basic: &Lattice,
    h_fp: &DMatrix<f64>,
    alpha: &DMatrix<f64>,
) -> Result<Vec<Strip>, NastranError> {
    basic
        .boxes
        .iter()
        .enumerate()
        .map(|(j, b)| {
            let span = b.bound[1] - b.bound[0];
            let along = span.dot(&b.flow_dir()).abs();
            if along > 1e-9 * span.norm() {
                return Err(unsupported(format!(
                    "CAERO4 {} strip {}: swept strips are not supported by the unsteady strip theory (its quarter-chord \
                     line is not normal to the stream)",
                    b.panel, b.id
                )));
            }
            Ok(Strip {
                semichord: 0.5 * b.chord,
                width: b.lift_width().abs(),
                plunge: h_fp.row(j).iter().copied().collect(),
                pitch: alpha.row(j).iter().copied().collect(),
            })
        })
        .collect()
}

/// A PARAM as a number.
fn param(deck: &LoadedDeck, name: &str) -> Option<f64> {
    use wingdiv_core::card::Field;
    match deck.model.params.get(name)? {
        Field::Int(v) => Some(*v as f64),
        Field::Real(v) => Some(*v),
        _ => None,
    }
}

/// PKNL's conditions at one Mach number: (Mach, (density, velocity) pairs, first density ratio).
type MachPairs = (f64, Vec<(f64, f64)>, f64);

/// Run every FMETHOD subcase of `deck` (see the module documentation).
pub fn run_deck(deck: &LoadedDeck, o: &FlutterOptions) -> Result<DeckFlutter, NastranError> {
    let model = &deck.model;
    let aero: &AeroData = &deck.aero;
    let geometry = &model.geometry;
    let mut notes = Vec::new();
    let subcases = crate::sol144::requesting(deck, "FMETHOD", |r| r.fmethod)?;
    let a = aero
        .aero
        .as_ref()
        .ok_or_else(|| NastranError::missing("flutter needs an AERO card (REFC, RHOREF, SYMXZ); add one"))?;
    let (c_ref, rhoref) = (a.refc, a.rhoref);
    let b = 0.5 * c_ref;
    let strips = !aero.caero4s.is_empty();
    if strips && !aero.caero1s.is_empty() {
        return Err(unsupported(
            "CAERO1 and CAERO4 panels in one flutter deck: wingdiv runs either the doublet lattice (CAERO1) or strip \
             theory (CAERO4), not both together",
        ));
    }
    if strips {
        check_strip_properties(aero)?;
        notes.push(
            "strip theory (CAERO4): Theodorsen's exact C(k), lift slope 2 pi, no compressibility (PAERO4 CLA = 0), \
             no images"
                .into(),
        );
    }
    let lattice = wingdiv_aero::deck::lattice_from_aerodata(aero, geometry)?;
    if lattice.is_empty() {
        return Err(NastranError::missing(
            "flutter needs aerodynamic boxes: the deck has no CAERO1 or CAERO4 panel",
        ));
    }
    let frame = wingdiv_aero::deck::aero_frame(aero, geometry)?;
    let basic = lattice.to_frame(&frame);
    let set = nastran_splines(aero, &basic)?;
    let symmetry = deck_symmetry(aero);
    let ground_z = deck_ground(aero)?;
    let dl = wingdiv_aero::registry::build("doublet-lattice", &o.aero_settings)?;
    let mkaero = aero.mkaero_points();
    if mkaero.is_empty() && !o.exact_k {
        return Err(NastranError::missing(
            "flutter needs MKAERO1/MKAERO2 cards (the Mach numbers and reduced frequencies of the aerodynamic matrices), \
             or --exact-k",
        ));
    }
    let vref = param(deck, "VREF").unwrap_or(1.0);
    if !(vref.is_finite() && vref > 0.0) {
        return Err(usage(format!("PARAM VREF is {vref}, expected a value > 0")));
    }
    let mut out = Vec::new();
    let mut natural_hz = Vec::new();
    for (sub, r) in &subcases {
        let fid = r.fmethod.unwrap_or(0);
        let card: &Flutter = aero.flutters.get(&fid).ok_or_else(|| {
            NastranError::missing(format!(
                "{}: subcase {sub}: FMETHOD = {fid} selects no FLUTTER card; add `FLUTTER {fid} PK ...`",
                r.source_of("FMETHOD")
            ))
        })?;
        let list = |id: u32, what: &str| -> Result<Vec<f64>, NastranError> {
            aero.flfacts.get(&id).map(|f| f.values.clone()).ok_or_else(|| {
                NastranError::missing(format!(
                    "{}: FLUTTER {fid}: its {what} list FLFACT {id} is not defined",
                    card.source
                ))
            })
        };
        let densities = list(card.density, "density")?;
        let machs = list(card.mach, "Mach")?;
        let third = list(
            card.third,
            if card.method.is_k() {
                "reduced-frequency"
            } else {
                "velocity"
            },
        )?;
        let method = o.method.unwrap_or(card.method);
        if method.is_k() != card.method.is_k() {
            return Err(usage(format!(
                "--method {} needs a list of {} but FLUTTER {fid} ({}) gives {}",
                method.name(),
                if method.is_k() {
                    "reduced frequencies"
                } else {
                    "velocities"
                },
                card.method.name(),
                if card.method.is_k() {
                    "reduced frequencies"
                } else {
                    "velocities"
                }
            )));
        }
        // the structure and its modes
        let reference_dofs = aero.suport_dofs();
        let s = Structure::new(
            model,
            &SolveOptions {
                spc_set: r.spc,
                mpc_set: r.mpc,
                reference_dofs,
                ..SolveOptions::from_params(model)
            },
        )
        .map_err(|error| NastranError::Solve { subcase: *sub, error })?;
        let count = o
            .modes
            .or(param(deck, "LMODES").filter(|v| *v > 0.0).map(|v| v as usize));
        let range = (param(deck, "LFREQ"), param(deck, "HFREQ").filter(|v| *v > 0.0));
        let modes =
            wingdiv_core::solve::modes_on(deck, &s, r.method, count, range, MassKind::from_params(&model.params))
                .map_err(|error| NastranError::Solve { subcase: *sub, error })?;
        if modes.eigenvalues.is_empty() {
            return Err(usage(format!("subcase {sub}: no natural mode in the requested range")));
        }
        if let Some(bad) = modes.converged.iter().position(|c| !c) {
            notes.push(format!(
                "subcase {sub}: mode {} did not pass its residual check ({:.1e})",
                bad + 1,
                modes.residuals[bad]
            ));
        }
        let omegas: Vec<f64> = modes.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect();
        if omegas.iter().any(|w| *w <= 0.0) {
            return Err(unsupported(format!(
                "subcase {sub}: a rigid-body mode (0 Hz) is in the flutter basis; free-free flutter is not supported \
                 yet: constrain the structure or raise LFREQ"
            )));
        }
        if natural_hz.is_empty() {
            natural_hz = modes.frequencies_hz.clone();
        }
        let mut sys = ModalSystem::diagonal(&modes.generalized_mass, &omegas);
        if let Some(tid) = r.sdamp {
            let t = aero.tabdmp1s.get(&tid).ok_or_else(|| {
                NastranError::missing(format!(
                    "{}: subcase {sub}: SDAMP = {tid} selects no TABDMP1 card; add `TABDMP1 {tid}` with (f, g) pairs",
                    r.source_of("SDAMP")
                ))
            })?;
            let g: Vec<f64> = modes.frequencies_hz.iter().map(|f| t.g_at(*f)).collect();
            let kdamp = param(deck, "KDAMP").unwrap_or(1.0);
            match (method.is_k(), kdamp >= 0.0) {
                (false, true) => {
                    for (i, gi) in g.iter().enumerate() {
                        sys.damping[(i, i)] = gi * omegas[i] * modes.generalized_mass[i];
                    }
                }
                (true, false) => sys.stiffness_damping = g.clone(),
                (false, false) => {
                    return Err(unsupported(format!(
                        "subcase {sub}: PARAM KDAMP = -1 (complex stiffness) with the {} method is not supported; use \
                         KDAMP = 1 (the modal viscous damping B = g omega m of the PK methods)",
                        method.name()
                    )));
                }
                (true, true) => {
                    return Err(unsupported(format!(
                        "subcase {sub}: SDAMP with the {} method needs PARAM KDAMP -1 (damping as complex stiffness \
                         K (1 + i g)); the viscous form (KDAMP = 1) is the PK methods'",
                        method.name()
                    )));
                }
            }
            notes.push(format!(
                "subcase {sub}: structural damping TABDMP1 {tid} (g = {} at the modes' frequencies) as {}",
                g.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>().join(", "),
                if method.is_k() {
                    "complex stiffness K (1 + i g)"
                } else {
                    "modal viscous damping B = g omega m"
                }
            ));
        } else if param(deck, "KDAMP").is_some() {
            notes.push(format!("subcase {sub}: PARAM KDAMP has no effect without SDAMP"));
        }
        let (spline, unsplined): (SplineMatrix, Vec<u32>) = build_splines(&set, &s, &basic, o.box_points)?;
        if !unsplined.is_empty() {
            notes.push(format!(
                "boxes {} are in no spline: they do not move and their forces do no work (as in Nastran)",
                unsplined.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
            ));
        }
        let phi: Vec<DVector<f64>> = modes
            .shapes
            .iter()
            .map(|u| DVector::from_column_slice(&u.values))
            .collect();
        let (h_fp, h_cp, alpha) = GafBuilder::modal_motion(&spline, &basic, &phi);
        let theory = if strips {
            Theory::Strips(strip_sections(&basic, &h_fp, &alpha)?)
        } else {
            Theory::Lattice(dl.as_ref())
        };
        let builder = GafBuilder {
            lattice: &lattice,
            theory,
            flow: Flow {
                mach: 0.0,
                symmetry,
                ground_z,
            },
            c_ref,
            h_fp,
            h_cp,
            alpha,
        };
        let interpolation = if card.spline {
            Interpolation::Spline
        } else {
            Interpolation::Linear
        };
        let mut tables: BTreeMap<u64, Box<dyn Aerodynamics + '_>> = BTreeMap::new();
        let mut aero_at = |mach: f64| -> Result<(), NastranError> {
            if tables.contains_key(&mach.to_bits()) {
                return Ok(());
            }
            let t: Box<dyn Aerodynamics> = if o.exact_k {
                Box::new(ExactGaf {
                    builder: &builder,
                    mach,
                    cache: Mutex::new(BTreeMap::new()),
                })
            } else {
                let ks: Vec<f64> = mkaero
                    .iter()
                    .filter(|(m, _)| (m - mach).abs() <= 1e-6 * mach.max(1.0))
                    .map(|(_, k)| *k)
                    .collect();
                if ks.is_empty() {
                    return Err(NastranError::missing(format!(
                        "{}: FLUTTER {fid}: Mach {mach} (FLFACT {}) is not in the MKAERO1/MKAERO2 list (Mach {}); \
                         wingdiv does not interpolate in Mach: add it to MKAERO1",
                        card.source,
                        card.mach,
                        mkaero
                            .iter()
                            .map(|p| p.0.to_string())
                            .collect::<std::collections::BTreeSet<_>>()
                            .into_iter()
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
                let pairs = ks
                    .iter()
                    .map(|&k| builder.q(mach, k).map(|q| (k, q)))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| wingdiv_aero::deck::locate(aero, e))?;
                Box::new(GafTable::new(mach, pairs, interpolation)?)
            };
            tables.insert(mach.to_bits(), t);
            Ok(())
        };
        for &m in &machs {
            aero_at(m)?;
        }
        let pk = PkOptions {
            eps: card.eps,
            ..Default::default()
        };
        // SOL 144's divergence root of the same structure, boxes and splines at each Mach
        // number: the cross-check of the flutter basis' zero-frequency crossings.
        let mut static_q: BTreeMap<u64, Option<f64>> = BTreeMap::new();
        for &m in &machs {
            if static_q.contains_key(&m.to_bits()) {
                continue;
            }
            let q = if strips {
                wingdiv_aero::registry::build("strip-theory", &serde_json::Value::Null)?
                    .force_matrix(&lattice, &Flow::mach(m))
            } else {
                dl.force_matrix(
                    &lattice,
                    &Flow {
                        mach: m,
                        symmetry,
                        ground_z,
                    },
                )
            }
            .map_err(|e| wingdiv_aero::deck::locate(aero, e))?;
            let joined = AeroelasticSystem::new(&s, &spline.d, &spline.alpha, q)?;
            let roots = if lattice.len() <= wingdiv_aero::divergence::DENSE_MAX_BOXES {
                joined.dense_roots()?
            } else {
                joined.krylov_roots(&wingdiv_aero::eigen::KrylovOptions::default())?.0
            };
            static_q.insert(m.to_bits(), roots.q_divergence());
        }
        let mut points = Vec::new();
        let solve_point = |mach: f64, ratio: f64, pairs: &[(f64, f64)]| -> Result<FlutterPoint, NastranError> {
            let t = tables[&mach.to_bits()].as_ref();
            let (branches, crossings) = if method.is_k() {
                let rho = ratio * rhoref;
                let br = wingdiv_aero::flutter::k_method(&sys, t, rho, &third, b)?;
                let x = wingdiv_aero::flutter::k_crossings(&sys, t, &br, b)?;
                (br, x)
            } else {
                let br = wingdiv_aero::flutter::pk_pairs(&sys, t, pairs, b, &pk)?;
                let x = wingdiv_aero::flutter::pk_crossings(&sys, t, &br, b, &pk)?;
                (br, x)
            };
            Ok(FlutterPoint {
                mach,
                density_ratio: ratio,
                density: ratio * rhoref,
                branches,
                crossings,
                static_divergence_q: static_q.get(&mach.to_bits()).copied().flatten(),
            })
        };
        match method {
            FlutterMethod::Pknl => {
                let n = densities.len().min(machs.len()).min(third.len());
                if densities.len() != third.len() || machs.len() != third.len() {
                    notes.push(format!(
                        "FLUTTER {fid} PKNL: the density, Mach and velocity lists have {}, {} and {} values; the first {n} \
                         of each are paired",
                        densities.len(),
                        machs.len(),
                        third.len()
                    ));
                }
                // one point per Mach number of the paired list, rows in list order
                let mut by_mach: Vec<MachPairs> = Vec::new();
                for i in 0..n {
                    let (m, rho, v) = (machs[i], densities[i] * rhoref, third[i]);
                    match by_mach.iter_mut().find(|e| e.0 == m) {
                        Some(e) => e.1.push((rho, v)),
                        None => by_mach.push((m, vec![(rho, v)], densities[i])),
                    }
                }
                for (m, pairs, ratio) in by_mach {
                    points.push(solve_point(m, ratio, &pairs)?);
                }
            }
            _ => {
                for &ratio in &densities {
                    for &m in &machs {
                        let pairs: Vec<(f64, f64)> = third.iter().map(|&v| (ratio * rhoref, v)).collect();
                        points.push(solve_point(m, ratio, &pairs)?);
                    }
                }
            }
        }
        if !o.exact_k {
            for p in &points {
                let ks: Vec<f64> = mkaero
                    .iter()
                    .filter(|(m, _)| (m - p.mach).abs() <= 1e-6 * p.mach.max(1.0))
                    .map(|(_, k)| *k)
                    .collect();
                let (lo, hi) = ks
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, k| (a.0.min(*k), a.1.max(*k)));
                let outside: Vec<f64> = p
                    .branches
                    .iter()
                    .flat_map(|b| b.rows.iter())
                    .filter(|r| !r.real && (r.k < lo * (1.0 - 1e-9) || r.k > hi * (1.0 + 1e-9)))
                    .map(|r| r.k)
                    .collect();
                if !outside.is_empty() {
                    let (a, z) = outside
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |x, k| (x.0.min(*k), x.1.max(*k)));
                    notes.push(format!(
                        "subcase {sub}, Mach {}: {} rows at k from {a:.4} to {z:.4} lie outside the MKAERO list \
                         [{lo}, {hi}]: Q_hh extrapolated linearly from the end segments (as Nastran); add reduced \
                         frequencies to MKAERO1 or use --exact-k",
                        p.mach,
                        outside.len()
                    ));
                }
            }
        }
        for p in &points {
            if let (Some(c), Some(qs)) = (p.first(CrossingKind::Divergence), p.static_divergence_q) {
                notes.push(format!(
                    "subcase {sub}, Mach {}: divergence of the {}-mode flutter basis at q = {:.6e} (V = {:.6e}); the \
                     static divergence of the whole structure (SOL 144's root, same boxes and splines) at q = {:.6e} \
                     (V = {:.6e}), {:+.3}% (modal truncation)",
                    p.mach,
                    omegas.len(),
                    c.dynamic_pressure,
                    c.velocity / vref,
                    qs,
                    (2.0 * qs / p.density).sqrt() / vref,
                    100.0 * (c.dynamic_pressure - qs) / qs
                ));
            }
        }
        out.push(SubcaseFlutter {
            id: *sub,
            flutter_id: fid,
            method,
            natural_hz: modes.frequencies_hz.clone(),
            points,
        });
    }
    Ok(DeckFlutter {
        natural_hz,
        vref,
        subcases: out,
        notes,
    })
}

/// The JSON document of the contract (see `wingdiv flutter`): `{"subcases": [{"id",
/// "flutter_id", "method", "points": [{"mach", "density_ratio", "density", "modes": [{"mode",
/// "rows": [{"velocity", "damping", "frequency_hz", "k", "eigenvalue", "converged", "root",
/// "eigenvector" (modal, `[re, im]` each, for a negative FLFACT velocity)}],
/// "crossings": [{"kind", "velocity", "frequency_hz"}]}], "flutter", "divergence",
/// "static_divergence": {"dynamic_pressure", "velocity"} (SOL 144's root, or null)}],
/// "natural_frequencies_hz"}], "natural_frequencies_hz" (the first subcase's), "vref", "notes"}`;
/// velocities divided by PARAM VREF.
pub fn document(r: &DeckFlutter) -> serde_json::Value {
    use serde_json::json;
    let num = crate::jobs::num;
    let vr = r.vref;
    let crossing = |c: &Crossing| {
        json!({"kind": c.kind.name(), "velocity": num(c.velocity / vr), "frequency_hz": num(c.frequency_hz),
               "k": num(c.k), "dynamic_pressure": num(c.dynamic_pressure), "mode": c.mode})
    };
    json!({
        "natural_frequencies_hz": r.natural_hz,
        "vref": vr,
        "notes": r.notes,
        "subcases": r.subcases.iter().map(|s| json!({
            "id": s.id,
            "flutter_id": s.flutter_id,
            "method": s.method.name(),
            "natural_frequencies_hz": s.natural_hz,
            "points": s.points.iter().map(|p| json!({
                "mach": p.mach,
                "density_ratio": p.density_ratio,
                "density": p.density,
                "modes": p.branches.iter().map(|b| json!({
                    "mode": b.mode,
                    "rows": b.rows.iter().map(|row| {
                        let mut v = json!({
                            "velocity": num(row.velocity / vr),
                            "damping": num(row.damping),
                            "frequency_hz": num(row.frequency_hz),
                            "k": num(row.k),
                            "eigenvalue": [num(row.eigenvalue.re), num(row.eigenvalue.im)],
                            "density": row.density,
                            "converged": row.converged,
                            "root": if row.real { "real" } else { "oscillatory" },
                        });
                        if let (true, Some(m)) = (row.eigenvector_requested, v.as_object_mut()) {
                            m.insert(
                                "eigenvector".into(),
                                row.shape.iter().map(|z| json!([num(z.re), num(z.im)])).collect::<Vec<_>>().into(),
                            );
                        }
                        v
                    }).collect::<Vec<_>>(),
                    "crossings": p.crossings.iter().filter(|c| c.mode == b.mode).map(crossing).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
                "flutter": p.first(CrossingKind::Flutter).map(crossing),
                "divergence": p.first(CrossingKind::Divergence).map(crossing),
                "static_divergence": p.static_divergence_q.map(|q| json!({
                    "dynamic_pressure": num(q),
                    "velocity": num((2.0 * q / p.density).sqrt() / vr),
                })),
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}
