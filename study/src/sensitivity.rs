//! Analytic sensitivities of the divergence root (issue 17): `dq_D/dp` for the generated
//! wing's ply angles and member sizes, by the adjoint of the divergence eigenproblem
//! ([`wingdiv_aero::divergence::RootAdjoint`]: left and right eigenvectors, two solves on
//! the stiffness factor) and the element stiffness derivatives, contracted element by element
//! (the flutter sensitivities, `crate::flutter_sensitivity`, use the same element
//! derivatives, with the mass's).
//!
//! ```text
//!   parameters   fiber_deg     the case's fiber angle theta (every ply that follows it, with
//!                              its slope d angle / d theta of the layup: +1, -1 or 0)
//!                ply<k>_deg    the angle of ply k alone (1-based, thesis ply order)
//!                fiber_deg_r<j>_of_<n>  the fiber angle of spanwise region j of n (equal runs
//!                              of bays from the root)
//!                t_ply_in, t_skin_al_in, t_spar_web_in, t_rib_web_in, a_spar_cap_in2,
//!                a_rib_cap_in2 the generator's member sizes (per inch, per in^2): each element
//!                              whose property moves is a cubic in the size (membrane, shear
//!                              ~ t, bending ~ t^3, rods ~ A): four builds at p (1 + j/4) give
//!                              its derivative exactly (Lagrange), a fifth at 1.1 p checks it
//!   dK_e/dp      for each skin element whose material angle is a ply angle: one probe wing,
//!                every (bay, ply) angle moved by its own multiple of 1e-3 deg, tells each skin
//!                element's bay, ply and sign (the generator's angle is affine in the ply
//!                angle), and a parameter's slope per (bay, ply) gives its slope per element;
//!                each element's dK_e/dphi is built once and shared by every angle parameter
//!                (100 per-bay angles of a 98,892-DOF wing in 0.5 of one analysis:
//!                `wingdiv bench --only gradient`). CLT's rotated lamina stiffness is exactly
//!                Qbar(phi) = U0 + U1 cos 2phi + V1 sin 2phi + U2 cos 4phi + V2 sin 4phi, and the
//!                element stiffness is linear in it, so K_e(phi) is that trigonometric
//!                polynomial with matrix coefficients: five element builds at phi_j = phi +
//!                j pi/5 give the coefficients exactly (a 5-point DFT) and
//!                dK_e/dphi = sum_j W_j K_e(phi_j),  W_j = (2/5) (2 sin(2 pi j/5) + 4 sin(4 pi j/5))
//!                (exact to round-off: no step, no truncation; CQUAD2). A CQUAD4 condenses its
//!                QM6 modes, so its stiffness is not linear in the material: the same weights
//!                give the section's exact derivative dS (A, B, D, shear, drilling), and the
//!                element differentiates its construction along it (`Element::
//!                material_derivative`: dK = dK_qq - dK_qa X - X^T dK_aq + X^T dK_aa X,
//!                X = K_aa^-1 K_aq, and the Kirchhoff shear penalty's v^T dD v)
//!   dq/dp        q^2 sum_e slope_e (pi/180) a_e^T dK_e/dphi b_e / (y^T x)
//! ```
//! A root within 1e-6 (relative, in 1/q) of another is repeated or coalescing: no derivative
//! is given and the case says so.

use crate::Study;
use crate::expand::CaseSpec;
use nalgebra::{DMatrix, DVector};
use wingdiv_aero::divergence::{AeroelasticSystem, Roots, root_separation};
use wingdiv_aero::spline::SplineMatrix;
use wingdiv_core::MassKind;
use wingdiv_core::Structure;
use wingdiv_core::assembly::{
    MatrixKind, element_form, element_matrix_in_frames, element_to_nodal_frames, gather_element, scatter_element,
};
use wingdiv_core::card::Field;
use wingdiv_core::model::Model;

/// Relative separation (in 1/q) below which a root counts as repeated.
pub const REPEATED_ROOT: f64 = 1e-6;

/// The generator's dimensions that wingdiv differentiates (`[model.thesis]` names): member
/// sizes that enter only property cards, on which an element's stiffness is a polynomial of
/// degree 3 at most (membrane and shear ~ t, bending ~ t^3, rods ~ A).
pub const DIMENSIONS: &[&str] = &[
    "t_ply_in",
    "t_skin_al_in",
    "t_spar_web_in",
    "t_rib_web_in",
    "a_spar_cap_in2",
    "a_rib_cap_in2",
];

/// A structural parameter wingdiv differentiates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// The case's fiber angle (deg).
    FiberDeg,
    /// The angle of one ply (0-based index; deg).
    PlyDeg(usize),
    /// A member size of the generated wing (an entry of [`DIMENSIONS`]; model length units).
    Dimension(&'static str),
    /// The fiber angle of spanwise region `region` (0-based) of `of` equal runs of bays from
    /// the root (deg): `fiber_deg_r<region+1>_of_<of>`.
    FiberRegion {
        /// The region (0-based).
        region: usize,
        /// The number of regions.
        of: usize,
    },
}

impl Param {
    /// A parameter by its study-file name (`fiber_deg`, `ply3_deg`, `t_ply_in`, ...).
    pub fn parse(name: &str) -> Option<Param> {
        if name == "fiber_deg" {
            return Some(Param::FiberDeg);
        }
        if let Some(d) = DIMENSIONS.iter().find(|d| **d == name) {
            return Some(Param::Dimension(d));
        }
        if let Some(rest) = name.strip_prefix("fiber_deg_r") {
            let (j, n) = rest.split_once("_of_")?;
            let (j, n): (usize, usize) = (j.parse().ok()?, n.parse().ok()?);
            return (j >= 1 && j <= n).then_some(Param::FiberRegion { region: j - 1, of: n });
        }
        let k: usize = name.strip_prefix("ply")?.strip_suffix("_deg")?.parse().ok()?;
        (k >= 1).then_some(Param::PlyDeg(k - 1))
    }

    /// The column name of `dq_psi/dp` in results.csv.
    pub fn column(name: &str) -> String {
        format!("dq_psi_d_{name}")
    }

    /// The column name of `dU_F/dp` (the study's speed unit per unit parameter).
    pub fn flutter_speed_column(name: &str) -> String {
        format!("dflutter_speed_d_{name}")
    }

    /// The column name of `df_F/dp` (Hz per unit parameter).
    pub fn flutter_hz_column(name: &str) -> String {
        format!("dflutter_hz_d_{name}")
    }

    /// The ply angles' change per unit parameter (deg/deg) in each of `n_bays` bays, `None`
    /// where the case has no such parameter (aluminum skins, a ply beyond the layup, a fiber
    /// angle of a layup of fixed plies).
    fn slopes(self, c: &CaseSpec, n_bays: usize) -> Option<Vec<Vec<f64>>> {
        let theta = c.fiber_deg.unwrap_or(0.0);
        let base = c.layup.angles(theta)?;
        // the layup's change per degree of its fiber angle (affine: +1, -1 or 0 per ply)
        let fiber = || -> Option<Vec<f64>> {
            c.fiber_deg?;
            let up = c.layup.angles(theta + 1.0)?;
            Some(up.iter().zip(&base).map(|(a, b)| a - b).collect())
        };
        match self {
            Param::FiberDeg => {
                let f = fiber()?;
                Some(vec![f; n_bays])
            }
            Param::FiberRegion { region, of } => {
                let f = fiber()?;
                let zero = vec![0.0; f.len()];
                Some(
                    (0..n_bays)
                        .map(|k| {
                            if crate::expand::region_of(k, n_bays, of) == region {
                                f.clone()
                            } else {
                                zero.clone()
                            }
                        })
                        .collect(),
                )
            }
            Param::PlyDeg(k) => {
                (k < base.len()).then(|| vec![(0..base.len()).map(|i| f64::from(i == k)).collect(); n_bays])
            }
            Param::Dimension(_) => None,
        }
    }
}

/// The element derivative matrices of a member size `name` of case `c`: the elements whose
/// property card moves with it, each stiffness (and mass) a cubic in the size, differentiated
/// exactly from builds at `p (1 + j/4)`, j = 0..4 (Lagrange), and checked at a fifth point
/// `1.1 p` (a matrix that is not that cubic is refused with a note, not differentiated
/// wrongly).
fn dimension_derivatives(
    study: &Study,
    c: &CaseSpec,
    name: &str,
    model: &Model,
    structure: &Structure,
    note: &mut Option<String>,
) -> Result<Option<Vec<ElementDerivative>>, String> {
    let source = study.source.with_params(&c.params).map_err(|(_, e)| e)?;
    let p0 = source
        .table()
        .get(name)
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        .ok_or_else(|| format!("sensitivity: {name} is not a number of the model source"))?;
    if !(p0.is_finite() && p0 > 0.0) {
        return Err(format!("sensitivity: {name} = {p0}: a positive size is needed"));
    }
    let skin = match &study.source {
        crate::ModelSource::Thesis(t) => c.skin(t.n_bays as usize),
        _ => wingdiv_core::generate::bannerman::Skin::Aluminum,
    };
    // nodes s_j of the cubic, and the check point
    let (nodes, dl) = cubic_derivative_weights();
    const CHECK: f64 = 1.1;
    let models: Vec<Model> = nodes
        .iter()
        .chain(std::iter::once(&CHECK))
        .map(|s| {
            let mut cj = c.clone();
            cj.params.insert(name.to_string(), p0 * s);
            crate::case::thesis_wing(study, &cj, skin.clone())
        })
        .collect::<Result<_, _>>()?;
    let at_check: Vec<f64> = (0..4)
        .map(|j| {
            (0..4)
                .filter(|m| *m != j)
                .map(|m| (CHECK - nodes[m]) / (nodes[j] - nodes[m]))
                .product()
        })
        .collect();
    let pid_of = |card: &wingdiv_core::card::Card| match card.fields.get(1) {
        Some(Field::Int(p)) => u32::try_from(*p).ok(),
        _ => None,
    };
    let wtmass = structure.wtmass();
    let mut out = Vec::new();
    for (id, card) in &model.elements {
        let moved = models.iter().any(|m| {
            m.elements.get(id) != Some(card)
                || pid_of(card).is_some_and(|p| {
                    m.properties.get(&wingdiv_core::PropertyId(p)) != model.properties.get(&wingdiv_core::PropertyId(p))
                })
        });
        if !moved {
            continue;
        }
        let mut nodes = Vec::new();
        let mut ks: Vec<DMatrix<f64>> = Vec::with_capacity(5);
        let mut ms: Vec<DMatrix<f64>> = Vec::with_capacity(5);
        for m in &models {
            let card_j = m
                .elements
                .get(id)
                .ok_or_else(|| format!("sensitivity: element {id} is missing at another {name}"))?;
            let e = m
                .build_card(card_j, &structure.geometry)
                .map_err(|e| format!("sensitivity: {e}"))?;
            nodes = e.nodes().to_vec();
            let n = 6 * nodes.len();
            ks.push(
                element_matrix_in_frames(&structure.geometry, e.as_ref(), MatrixKind::Stiffness)
                    .unwrap_or_else(|| DMatrix::zeros(n, n)),
            );
            ms.push(
                element_matrix_in_frames(&structure.geometry, e.as_ref(), MatrixKind::Mass(MassKind::Lumped))
                    .map(|m| m * wtmass)
                    .unwrap_or_else(|| DMatrix::zeros(n, n)),
            );
        }
        let mut derivative = |mats: &[DMatrix<f64>], what: &str| -> Option<DMatrix<f64>> {
            let predicted = at_check
                .iter()
                .zip(mats)
                .fold(DMatrix::zeros(mats[0].nrows(), mats[0].ncols()), |a, (w, m)| a + m * *w);
            let scale = mats.iter().fold(0.0f64, |x, m| x.max(m.amax()));
            let off = (predicted - &mats[4]).amax();
            if off > 1e-9 * scale.max(f64::MIN_POSITIVE) {
                *note = Some(format!(
                    "sensitivities: the {what} of {} {id} is not a cubic in {name} (the check point is off by {:.1e}): no \
                     derivative",
                    card.name,
                    off / scale
                ));
                return None;
            }
            Some(
                dl.iter()
                    .zip(mats)
                    .fold(DMatrix::zeros(mats[0].nrows(), mats[0].ncols()), |a, (w, m)| {
                        a + m * (*w / p0)
                    }),
            )
        };
        let Some(dk) = derivative(&ks, "stiffness") else {
            return Ok(None);
        };
        let Some(dm) = derivative(&ms, "mass") else {
            return Ok(None);
        };
        out.push(ElementDerivative {
            nodes,
            dk,
            dm: (dm.amax() > 0.0).then_some(dm),
        });
    }
    Ok(Some(out))
}

/// The nodes `s_j` (relative to the size) of a cubic in a member size and the weights of its
/// exact derivative at `s = 1` from its values there (Lagrange): `f'(p) = sum_j w_j f(p s_j) / p`.
pub(crate) fn cubic_derivative_weights() -> ([f64; 4], [f64; 4]) {
    const NODES: [f64; 4] = [1.0, 1.25, 1.5, 1.75];
    let mut dl = [0.0; 4];
    for (j, d) in dl.iter_mut().enumerate() {
        for m in (0..4).filter(|m| *m != j) {
            let mut prod = 1.0 / (NODES[j] - NODES[m]);
            for l in (0..4).filter(|l| *l != j && *l != m) {
                prod *= (1.0 - NODES[l]) / (NODES[j] - NODES[l]);
            }
            *d += prod;
        }
    }
    (NODES, dl)
}

/// The weights of the exact derivative in a material angle from five builds
/// ([`wingdiv_core::element::angle_derivative_weights`]).
pub use wingdiv_core::element::angle_derivative_weights as trig_derivative_weights;

/// The change of one element's matrices per unit parameter, in its nodes' frames (the
/// order of [`element_matrix_in_frames`]).
#[derive(Debug, Clone)]
pub(crate) struct ElementDerivative {
    /// The element's nodes.
    pub(crate) nodes: Vec<wingdiv_core::NodeId>,
    /// `dK_e/dp`.
    pub(crate) dk: DMatrix<f64>,
    /// `dM_e/dp` (lumped mass, WTMASS applied); `None`: the mass does not change.
    pub(crate) dm: Option<DMatrix<f64>>,
}

/// One skin element whose material angle is a ply angle of the layup.
#[derive(Debug, Clone)]
struct AngleElement {
    /// Its card.
    card: wingdiv_core::card::Card,
    /// The material angle's field.
    field: usize,
    /// The angle there (deg).
    phi0: f64,
    /// The bay whose ply angle it is.
    bay: usize,
    /// The ply (0-based).
    ply: usize,
    /// d(element angle)/d(ply angle): +1 or -1.
    sign: f64,
}

/// The ply angle offset per code of the probe wing (deg): bay `k`, ply `p` moves by
/// `(k n_plies + p + 1) PROBE` degrees, at most 1 deg for 100 bays of 10 plies.
const PROBE: f64 = 1e-3;

/// The skin elements of case `c` whose material angle is a ply angle, each with its bay and
/// ply: found from one probe wing whose every (bay, ply) angle moves by its own amount
/// (`None`: no plies, or not the generated wing).
fn angle_elements(study: &Study, c: &CaseSpec, model: &Model) -> Result<Option<Vec<AngleElement>>, String> {
    let n_bays = match &study.source {
        crate::ModelSource::Thesis(t) => t.n_bays as usize,
        _ => return Ok(None),
    };
    let base = c.skin(n_bays);
    if base.bay_angles(0).is_none() {
        return Ok(None);
    }
    let n_plies = (0..n_bays)
        .map(|k| base.bay_angles(k).map_or(0, <[f64]>::len))
        .max()
        .unwrap_or(0);
    let probe: Vec<Vec<f64>> = (0..n_bays)
        .map(|k| {
            base.bay_angles(k)
                .unwrap_or(&[])
                .iter()
                .enumerate()
                .map(|(p, a)| a + PROBE * (k * n_plies + p + 1) as f64)
                .collect()
        })
        .collect();
    let other = crate::case::thesis_wing(study, c, wingdiv_core::generate::bannerman::Skin::Bays(probe))?;
    let mut out = Vec::new();
    for (id, card) in &model.elements {
        let Some(moved_card) = other.elements.get(id) else {
            return Err(format!("sensitivity: element {id} is missing from the probe wing"));
        };
        let Some((field, d)) = angle_change(card, moved_card)? else {
            continue;
        };
        let code = (d.abs() / PROBE).round();
        if !(code >= 1.0 && code <= (n_bays * n_plies) as f64 && (d.abs() - code * PROBE).abs() <= 1e-6 * PROBE) {
            return Err(format!(
                "sensitivity: {} {id}'s material angle moves by {d} deg on the probe wing: not one ply's angle",
                card.name
            ));
        }
        let code = code as usize - 1;
        let phi0 = match card.fields.get(field) {
            Some(Field::Real(v)) => *v,
            Some(Field::Int(v)) => *v as f64,
            _ => 0.0,
        };
        out.push(AngleElement {
            card: card.clone(),
            field,
            phi0,
            bay: code / n_plies,
            ply: code % n_plies,
            sign: d.signum(),
        });
    }
    Ok(Some(out))
}

/// An element's nodes and a matrix on their DOFs.
type AngleMatrix = (Vec<wingdiv_core::NodeId>, DMatrix<f64>);

/// `dK_e/dphi` of an angle element per degree of its material angle, exact (module
/// documentation), with its nodes ([`wingdiv_core::Element::material_derivative`] on the
/// five builds); `Ok(None)` where the element has none. With `check_mass`, also checks that its mass does not move with the angle.
fn angle_matrix(
    model: &Model,
    structure: &Structure,
    a: &AngleElement,
    check_mass: bool,
) -> Result<Option<AngleMatrix>, String> {
    let weights = trig_derivative_weights();
    let builds: Vec<Box<dyn wingdiv_core::Element>> = (0..weights.len())
        .map(|j| {
            let mut at = a.card.clone();
            at.fields[a.field] = Field::Real(a.phi0 + 36.0 * j as f64);
            model
                .build_card(&at, &structure.geometry)
                .map_err(|e| format!("sensitivity: {e}"))
        })
        .collect::<Result<_, _>>()?;
    let base = &builds[0];
    if check_mass {
        let m0 = element_matrix_in_frames(&structure.geometry, base.as_ref(), MatrixKind::Mass(MassKind::Lumped));
        let m1 = element_matrix_in_frames(
            &structure.geometry,
            builds[1].as_ref(),
            MatrixKind::Mass(MassKind::Lumped),
        );
        if let (Some(m0), Some(m1)) = (&m0, &m1)
            && (m0 - m1).amax() > 1e-12 * m0.amax()
        {
            return Err(format!(
                "sensitivity: the mass of {} {} changes with its material angle: an angle derivative of the mass is \
                 not implemented",
                a.card.name,
                base.id()
            ));
        }
    }
    if !base.has_stiffness() {
        return Ok(None);
    }
    // `w` is per radian of the element's angle; the parameter is in degrees.
    let per_degree = std::f64::consts::PI / 180.0;
    let others: Vec<(f64, &dyn wingdiv_core::Element)> = weights
        .iter()
        .zip(&builds)
        .map(|(w, e)| (w * per_degree, e.as_ref()))
        .collect();
    let n = 6 * base.nodes().len();
    let mut dk = DMatrix::zeros(n, n);
    if !base.material_derivative(&others, &mut dk) {
        return Ok(None);
    }
    element_to_nodal_frames(&structure.geometry, base.as_ref(), &mut dk);
    Ok(Some((base.nodes().to_vec(), dk)))
}

/// How one parameter moves the structure.
#[derive(Debug, Clone)]
pub(crate) enum ParamDerivative {
    /// Element derivative matrices (a member size).
    Elements(Vec<ElementDerivative>),
    /// Material angles: (index of the angle element, deg per unit parameter).
    Angles(Vec<(usize, f64)>),
}

/// Each `[output] sensitivities` parameter's derivative (`None`: the case has no such
/// parameter, or it has no derivative), the angle elements they move, and why derivatives
/// are missing where they are.
#[derive(Debug, Clone, Default)]
pub(crate) struct Derivatives {
    /// By parameter name, in the study's order.
    pub(crate) params: Vec<(String, Option<ParamDerivative>)>,
    angles: Vec<AngleElement>,
    /// Why some are missing.
    pub(crate) note: Option<String>,
}

/// `dK phi_i` and `dM phi_i` (f-set) per mode, of one parameter.
pub(crate) type ModeActions = (Vec<Vec<f64>>, Vec<Vec<f64>>);

impl Derivatives {
    /// For each angle element, the parameters that move it: (parameter index, deg per unit).
    fn by_angle_element(&self) -> Vec<Vec<(usize, f64)>> {
        let mut out = vec![Vec::new(); self.angles.len()];
        for (p, (_, d)) in self.params.iter().enumerate() {
            if let Some(ParamDerivative::Angles(list)) = d {
                for (e, s) in list {
                    out[*e].push((p, *s));
                }
            }
        }
        out
    }

    /// `a^T (dK/dp) b` per parameter (`None` where it has no derivative): each angle
    /// element's derivative built once (in parallel) and shared by every angle parameter.
    pub(crate) fn stiffness_forms(
        &self,
        model: &Model,
        structure: &Structure,
        a: &[f64],
        b: &[f64],
    ) -> Result<Vec<Option<f64>>, String> {
        use rayon::prelude::*;
        let users = self.by_angle_element();
        let forms: Vec<Option<f64>> = self
            .angles
            .par_iter()
            .zip(&users)
            .map(|(e, u)| {
                if u.is_empty() {
                    return Ok(None);
                }
                Ok(angle_matrix(model, structure, e, false)?
                    .map(|(nodes, dk)| element_form(&structure.map, &nodes, &dk, a, b)))
            })
            .collect::<Result<_, String>>()?;
        let mut out: Vec<Option<f64>> = self
            .params
            .iter()
            .map(|(_, d)| match d {
                None => None,
                Some(ParamDerivative::Angles(_)) => Some(0.0),
                Some(ParamDerivative::Elements(list)) => Some(stiffness_form(structure, list, a, b)),
            })
            .collect();
        for (f, u) in forms.iter().zip(&users) {
            if let Some(f) = f {
                for (p, s) in u {
                    if let Some(o) = out[*p].as_mut() {
                        *o += s * f;
                    }
                }
            }
        }
        Ok(out)
    }

    /// `dK phi_i` and `dM phi_i` (f-set) per parameter and per mode of `phi` (f-set), `None`
    /// for a parameter without a derivative: each angle element's derivative built once.
    pub(crate) fn mode_actions(
        &self,
        model: &Model,
        structure: &Structure,
        phi: &[Vec<f64>],
    ) -> Result<Vec<Option<ModeActions>>, String> {
        let map = &structure.map;
        let nf = map.n_f();
        let zero = || vec![vec![0.0; nf]; phi.len()];
        let mut out: Vec<Option<ModeActions>> = self
            .params
            .iter()
            .map(|(_, d)| d.as_ref().map(|_| (zero(), zero())))
            .collect();
        let apply = |nodes: &[wingdiv_core::NodeId], mat: &DMatrix<f64>, scale: f64, into: &mut [Vec<f64>]| {
            for (v, o) in phi.iter().zip(into.iter_mut()) {
                let y = mat * DVector::from_vec(gather_element(map, nodes, v)) * scale;
                scatter_element(map, nodes, y.as_slice(), o);
            }
        };
        for (p, (_, d)) in self.params.iter().enumerate() {
            if let (Some(ParamDerivative::Elements(list)), Some((dk, dm))) = (d, out[p].as_mut()) {
                for e in list {
                    apply(&e.nodes, &e.dk, 1.0, dk);
                    if let Some(m) = &e.dm {
                        apply(&e.nodes, m, 1.0, dm);
                    }
                }
            }
        }
        for (e, u) in self.angles.iter().zip(self.by_angle_element()) {
            if u.is_empty() {
                continue;
            }
            let Some((nodes, dk)) = angle_matrix(model, structure, e, false)? else {
                continue;
            };
            for (p, s) in u {
                if let Some((k, _)) = out[p].as_mut() {
                    apply(&nodes, &dk, s, k);
                }
            }
        }
        Ok(out)
    }
}

/// The derivatives of every `[output] sensitivities` parameter of case `c` (of a generated
/// wing; a deck source has none): member sizes by [`dimension_derivatives`]; angles through
/// the angle elements ([`angle_elements`]: one probe wing), each differentiated exactly in its
/// angle when used (module documentation; the mass does not depend on an angle, and is
/// checked not to).
pub(crate) fn all_derivatives(
    study: &Study,
    c: &CaseSpec,
    model: &Model,
    structure: &Structure,
) -> Result<Derivatives, String> {
    let mut d = Derivatives {
        params: study.sensitivities.iter().map(|n| (n.clone(), None)).collect(),
        ..Default::default()
    };
    let n_bays = match &study.source {
        crate::ModelSource::Thesis(t) if !study.sensitivities.is_empty() => t.n_bays as usize,
        _ => return Ok(d),
    };
    let params: Vec<Param> = study
        .sensitivities
        .iter()
        .map(|n| Param::parse(n).ok_or_else(|| format!("sensitivity: unknown parameter {n}")))
        .collect::<Result<_, _>>()?;
    let angles_wanted = params.iter().any(|p| !matches!(p, Param::Dimension(_)));
    let mut angles = if angles_wanted {
        angle_elements(study, c, model)?
    } else {
        None
    };
    // the skin elements must have a material derivative (CQUAD2: linear in the material;
    // CQUAD4: through its QM6 condensation and shear penalty), their mass
    // independent of the angle: checked on the first
    if let Some(first) = angles.as_ref().and_then(|a| a.first())
        && angle_matrix(model, structure, first, true)?.is_none()
    {
        d.note = Some(format!(
            "sensitivities: {} skins have no material derivative (a section with corner thicknesses or a Kirchhoff \
             shear penalty, or a triangle): the angle sensitivities are left empty",
            first.card.name
        ));
        angles = None;
    }
    for (k, p) in params.iter().enumerate() {
        d.params[k].1 = match p {
            Param::Dimension(name) => {
                dimension_derivatives(study, c, name, model, structure, &mut d.note)?.map(ParamDerivative::Elements)
            }
            _ => match (&angles, p.slopes(c, n_bays)) {
                (Some(list), Some(slopes)) => Some(ParamDerivative::Angles(
                    list.iter()
                        .enumerate()
                        .filter_map(|(i, e)| {
                            let s = e.sign * slopes.get(e.bay).and_then(|b| b.get(e.ply)).copied().unwrap_or(0.0);
                            (s != 0.0).then_some((i, s))
                        })
                        .collect(),
                )),
                _ => None,
            },
        };
    }
    if let Some(a) = angles {
        d.angles = a;
    }
    Ok(d)
}

/// `a^T (dK/dp) b` from element derivative matrices.
fn stiffness_form(structure: &Structure, derivatives: &[ElementDerivative], a: &[f64], b: &[f64]) -> f64 {
    derivatives
        .iter()
        .map(|d| element_form(&structure.map, &d.nodes, &d.dk, a, b))
        .sum()
}

/// The one field in which two cards of the same element differ, with its change (deg per
/// unit parameter, wrapped to (-180, 180]); `None` if they are equal. Any other difference
/// (another field, a non-number) is an error: the parameter moves something that is not a
/// material angle.
fn angle_change(
    base: &wingdiv_core::card::Card,
    moved: &wingdiv_core::card::Card,
) -> Result<Option<(usize, f64)>, String> {
    let num = |f: Option<&Field>| match f {
        Some(Field::Real(v)) => Some(*v),
        Some(Field::Int(v)) => Some(*v as f64),
        Some(Field::Blank) | None => Some(0.0),
        Some(Field::Str(_)) => None,
    };
    let n = base.fields.len().max(moved.fields.len());
    let mut found = None;
    for i in 0..n {
        if base.fields.get(i) == moved.fields.get(i) {
            continue;
        }
        let (Some(x), Some(y)) = (num(base.fields.get(i)), num(moved.fields.get(i))) else {
            return Err(format!("sensitivity: {} field {} is not a number", base.name, i + 1));
        };
        if found.is_some() || i >= base.fields.len() {
            return Err(format!(
                "sensitivity: the parameter moves more than the material angle of {} (field {})",
                base.name,
                i + 1
            ));
        }
        let d = (y - x + 180.0).rem_euclid(360.0) - 180.0;
        found = Some((i, d));
    }
    Ok(found)
}

/// `dq/dp` by parameter name (`None`: the case has no such parameter, or no derivative), and
/// why they are missing where they are.
pub(crate) type Sensitivities = (Vec<(String, Option<f64>)>, Option<String>);

/// The sensitivities of a divergence root `q` (model pressure) with right eigenvector `x`,
/// from the parameters' element derivatives `derivs` ([`all_element_derivatives`]):
/// `dq/dp` in model pressure per unit parameter for each requested name (`None` where the
/// case has no such parameter), or a note where the root is repeated.
#[allow(clippy::too_many_arguments)]
pub(crate) fn divergence(
    study: &Study,
    derivs: &Derivatives,
    model: &Model,
    structure: &Structure,
    rows: &SplineMatrix,
    system: &AeroelasticSystem,
    roots: &Roots,
    q: f64,
    x: &[f64],
) -> Result<Sensitivities, String> {
    let names = &study.sensitivities;
    if names.is_empty() {
        return Ok((Vec::new(), None));
    }
    let sep = root_separation(roots, q);
    if sep < REPEATED_ROOT {
        return Ok((
            names.iter().map(|n| (n.clone(), None)).collect(),
            Some(format!(
                "sensitivities: the divergence root q = {q:.6e} is repeated or coalescing (the nearest root is {sep:.1e} \
                 away, relative): it has no derivative"
            )),
        ));
    }
    if !matches!(study.source, crate::ModelSource::Thesis(_)) {
        return Ok((names.iter().map(|n| (n.clone(), None)).collect(), None));
    }
    let adj = system
        .root_adjoint(structure, &rows.d, &rows.alpha, q, x)
        .map_err(|e| format!("sensitivity: {e}"))?;
    if adj.left_residual.is_nan() || adj.left_residual > 1e-8 {
        return Err(format!(
            "sensitivity: the left eigenvector of q = {q:.6e} has residual {:.1e} (> 1e-8)",
            adj.left_residual
        ));
    }
    let forms = derivs.stiffness_forms(model, structure, &adj.a, &adj.b)?;
    let out = derivs
        .params
        .iter()
        .zip(forms)
        .map(|((name, _), f)| (name.clone(), f.map(|f| adj.dq(f))))
        .collect();
    Ok((out, derivs.note.clone()))
}
