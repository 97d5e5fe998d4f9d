//! The built flat shell element shared by CQUAD4 and CTRIA3, and the reading of their common
//! card fields (THETA/MCID, ZOFFS, TFLAG, T1..Tn) and of the PARAMs that choose the
//! formulation (K6ROT, WDDRILL).

use super::stiffness_input::ShellOptions;
use super::{SectionStiffness, ShellFrame, quad, transform, tria};
use crate::section::{ShellSection, ThicknessLaw, shell_section};
use nalgebra::{DMatrix, Vector3};
use wingdiv_core::error::ErrorClass;
use wingdiv_core::{
    BuildContext, Card, CoordId, Element, ElementId, Field, MassKind, ModelError, NodeId, PropertyId, Source,
};

/// Where a shell card keeps its fields (pyNastran numbering).
#[derive(Debug, Clone, Copy)]
pub struct ShellLayout {
    /// Card name.
    pub card: &'static str,
    /// Number of nodes (fields 3 ..).
    pub nodes: usize,
    /// THETA/MCID field.
    pub theta: usize,
    /// ZOFFS field.
    pub zoffs: usize,
    /// TFLAG field; T1.. follow it.
    pub tflag: usize,
}

/// A flat shell with its stiffness computed at build time (basic coordinates).
#[derive(Debug, Clone)]
pub struct FlatShell {
    id: ElementId,
    card: &'static str,
    nodes: Vec<NodeId>,
    frame: ShellFrame,
    stiffness: DMatrix<f64>,
    /// Lumped mass of each node (translations).
    nodal_mass: Vec<f64>,
    /// Consistent scalar mass `int mu N_i N_j dA` (applied to each translation).
    consistent_mass: DMatrix<f64>,
    /// Things the user should know about this element (not errors).
    warnings: Vec<String>,
    /// The section of a quadrilateral (its material derivative differentiates through the
    /// QM6 condensation); `None` for a triangle.
    quad_section: Option<SectionStiffness>,
}

impl FlatShell {
    /// The element frame (axes, projected nodes, warping heights).
    pub fn shell_frame(&self) -> &ShellFrame {
        &self.frame
    }

    /// Lumped mass of each node (before WTMASS).
    pub fn nodal_mass(&self) -> &[f64] {
        &self.nodal_mass
    }
}

impl Element for FlatShell {
    fn id(&self) -> ElementId {
        self.id
    }
    fn card(&self) -> &'static str {
        self.card
    }
    fn nodes(&self) -> &[NodeId] {
        &self.nodes
    }
    fn stiffness(&self, k: &mut DMatrix<f64>) {
        *k += &self.stiffness;
    }
    /// A quadrilateral differentiates through its condensed QM6 modes
    /// ([`quad::local_stiffness_derivative`]) with the section of derivatives
    /// `sum_j w_j S_j` of the other builds (same geometry, other material angles).
    fn material_derivative(&self, others: &[(f64, &dyn Element)], k: &mut DMatrix<f64>) -> bool {
        let Some(s) = &self.quad_section else {
            return false;
        };
        let mut parts = Vec::with_capacity(others.len());
        for (w, e) in others {
            let Some(o) = e.as_any().and_then(|a| a.downcast_ref::<FlatShell>()) else {
                return false;
            };
            let Some(os) = &o.quad_section else {
                return false;
            };
            if o.frame.xy != self.frame.xy {
                return false;
            }
            parts.push((*w, os));
        }
        let Some(ds) = s.derivative_section(&parts) else {
            return false;
        };
        match quad::local_stiffness_derivative(&self.frame.xy, s, &ds) {
            Ok(kl) => {
                transform::add_local_to_basic(&self.frame, &kl, k);
                true
            }
            Err(_) => false,
        }
    }
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
    /// Translational mass only (no rotary inertia, as Nastran's CQUAD4/CTRIA3):
    /// [`MassKind::Lumped`] puts [`FlatShell::nodal_mass`] on each node's three translations;
    /// [`MassKind::Consistent`] (Nastran's `PARAM,COUPMASS,1`) is `int mu N_i N_j dA` on each
    /// translation, `mu = rho t + NSM` at the local thickness.
    fn mass(&self, kind: MassKind, m: &mut DMatrix<f64>) -> bool {
        let n = self.nodes.len();
        match kind {
            MassKind::Lumped => {
                for (i, mi) in self.nodal_mass.iter().enumerate() {
                    for j in 0..3 {
                        m[(6 * i + j, 6 * i + j)] += mi;
                    }
                }
            }
            MassKind::Consistent => {
                for a in 0..n {
                    for b in 0..n {
                        for j in 0..3 {
                            m[(6 * a + j, 6 * b + j)] += self.consistent_mass[(a, b)];
                        }
                    }
                }
            }
        }
        self.nodal_mass.iter().any(|m| *m != 0.0)
    }
    /// A zero corner thickness (read as MSC reads it, not as NASTRAN-95 does).
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}

/// The shell options a model's PARAMs select (K6ROT, WDDRILL), as a model error located at
/// the PARAM (the same message for every element, so a deck reports it once).
pub fn shell_options(ctx: &BuildContext<'_>) -> Result<ShellOptions, ModelError> {
    ShellOptions::from_params(&ctx.model.params)
        .map_err(|m| ModelError::card(ErrorClass::Range, &Source::generated("PARAM"), "PARAM", None, m))
}

/// Build a CQUAD4 or CTRIA3 from its card, with the options of the model's PARAMs.
pub fn build_flat_shell(card: &Card, ctx: &BuildContext<'_>, lay: ShellLayout) -> Result<FlatShell, ModelError> {
    build_flat_shell_with(card, ctx, lay, shell_options(ctx)?)
}

/// Build a CQUAD4 or CTRIA3 from its card with the given formulation options (the Rust API
/// behind the PARAMs).
pub fn build_flat_shell_with(
    card: &Card,
    ctx: &BuildContext<'_>,
    lay: ShellLayout,
    options: ShellOptions,
) -> Result<FlatShell, ModelError> {
    let id = ElementId(card.id_field(1, "EID")?);
    let pid = PropertyId(card.id_field(2, "PID")?);
    let mut nodes = Vec::with_capacity(lay.nodes);
    let mut x = Vec::with_capacity(lay.nodes);
    for i in 0..lay.nodes {
        let n = NodeId(card.id_field(3 + i, &format!("G{}", i + 1))?);
        x.push(ctx.position(card, n)?);
        nodes.push(n);
    }
    let frame = match lay.nodes {
        4 => ShellFrame::quad(&[x[0], x[1], x[2], x[3]]),
        _ => ShellFrame::tria(&[x[0], x[1], x[2]]),
    }
    .map_err(|m| {
        card.error(
            ErrorClass::Geometry,
            format!("{m}; check the positions and order of its grids"),
        )
    })?;
    let theta_rad = match card.field(lay.theta) {
        Field::Blank => 0.0,
        // THETA is measured from the G1 -> G2 edge (projected on the element plane), as in
        // MSC/NX Nastran, NASTRAN-95 and MYSTRAN; the element x axis (the diagonal
        // bisector) differs from that edge on a non-rectangular quad.
        Field::Real(deg) if deg.is_finite() => {
            let edge = x[1] - x[0];
            frame.angle_to(&edge).unwrap_or(0.0) + deg.to_radians()
        }
        Field::Int(mcid) if *mcid >= 0 => {
            let cid = CoordId(
                u32::try_from(*mcid).map_err(|_| card.error(ErrorClass::Other, format!("MCID {mcid} is too large")))?,
            );
            let axis: Vector3<f64> = ctx.frame(card, cid)?.basic_from_local.column(0).into();
            frame.angle_to(&axis).ok_or_else(|| {
                card.error(ErrorClass::Other, format!(
                    "field {} (MCID): the x axis of {cid} is normal to the element; choose a system whose x axis lies across the element plane",
                    lay.theta
                ))
            })?
        }
        f => {
            return Err(card.error(
                ErrorClass::Type,
                format!(
                    "field {} (THETA/MCID) is {f}, expected a real angle in degrees or a non-negative integer MCID",
                    lay.theta
                ),
            ));
        }
    };
    let zoffs = card.real_or(lay.zoffs, "ZOFFS", 0.0)?;
    let section = shell_section(card, ctx, pid, theta_rad)?;
    let corners = corner_thicknesses(card, &lay, &section)?;
    let area = frame.area();
    let s = SectionStiffness::with_options(&section, zoffs, area, options, corners.ratio.clone());
    let mut k = DMatrix::zeros(6 * lay.nodes, 6 * lay.nodes);
    let kernel = match lay.nodes {
        4 => quad::local_stiffness(&frame.xy, &s).map(|kl| transform::add_local_to_basic(&frame, &kl, &mut k)),
        _ => tria::local_stiffness(&frame.xy, &s).map(|kl| transform::add_local_to_basic(&frame, &kl, &mut k)),
    };
    kernel.map_err(|m| {
        card.error(
            ErrorClass::Geometry,
            format!("{m}; check its grids and property {}", pid.0),
        )
    })?;
    let (nodal_mass, consistent_mass) = shell_mass(&frame, &section, corners.ratio.as_deref());
    Ok(FlatShell {
        id,
        card: lay.card,
        nodes,
        frame,
        stiffness: k,
        nodal_mass,
        consistent_mass,
        warnings: corners.warnings,
        quad_section: (lay.nodes == 4).then_some(s),
    })
}

/// Corner thicknesses read from a card: ratios to the section thickness (`None`: uniform)
/// and notes for the user.
struct Corners {
    ratio: Option<Vec<f64>>,
    warnings: Vec<String>,
}

/// TFLAG and T1..Tn, as MSC Nastran reads them:
///
/// * TFLAG 0 or blank: `Ti` is the thickness at grid `Gi`; TFLAG 1: `Ti` is a fraction of
///   the PSHELL T. A blank `Ti` is the PSHELL T (or 1.0 x T).
/// * `Ti` must be >= 0.0 and not all zero (MSC QRG, CQUAD4/CTRIA3: "Real >= 0.0 or blank,
///   not all zero"). A zero is a zero thickness at that corner (a bevelled edge), as MSC and
///   MYSTRAN read it; NASTRAN-95 reads 0.0 as blank (the PSHELL T), so such an element gets
///   a note.
/// * The thickness varies over the element with its shape functions; a PSHELL's membrane,
///   bending (`t^3`), coupling (`t^2`), transverse shear and mass follow it.
/// * With a PCOMP the plies fix the thickness: corner thicknesses are accepted only when they
///   equal the laminate's (or are all 1.0 with TFLAG 1).
fn corner_thicknesses(card: &Card, lay: &ShellLayout, s: &ShellSection) -> Result<Corners, ModelError> {
    let tflag = card.int_or(lay.tflag, "TFLAG", 0)?;
    if !matches!(tflag, 0 | 1) {
        return Err(card.error(
            ErrorClass::Range,
            format!("field {} (TFLAG) is {tflag}, expected 0, 1 or blank", lay.tflag),
        ));
    }
    let t_ref = s.thickness;
    let given = match s.law {
        ThicknessLaw::Homogeneous { thickness_given, .. } => thickness_given,
        ThicknessLaw::Laminate => true,
    };
    let mut ratio = Vec::with_capacity(lay.nodes);
    let mut zeros = Vec::new();
    for i in 0..lay.nodes {
        let fi = lay.tflag + 1 + i;
        let name = format!("T{}", i + 1);
        let r = match card.opt_real(fi, &name)? {
            None if !given => {
                return Err(card.error(
                    ErrorClass::Material,
                    format!(
                        "field {fi} ({name}) is blank and its PSHELL gives no T; give T on the PSHELL or every corner \
                         thickness T1..T{} (TFLAG 0)",
                        lay.nodes
                    ),
                ));
            }
            None => 1.0,
            Some(ti) if ti < 0.0 => {
                return Err(card.error(
                    ErrorClass::Material,
                    format!("field {fi} ({name}) is {ti}, expected a thickness >= 0.0 or blank"),
                ));
            }
            Some(ti) if tflag == 1 && !given => {
                return Err(card.error(
                    ErrorClass::Material,
                    format!(
                        "field {fi} ({name}) is {ti} with TFLAG 1 (relative to the PSHELL T), but its PSHELL gives no T"
                    ),
                ));
            }
            Some(ti) => {
                if ti == 0.0 {
                    zeros.push(name.clone());
                }
                if tflag == 1 { ti } else { ti / t_ref }
            }
        };
        ratio.push(r);
    }
    if ratio.iter().all(|r| *r == 0.0) {
        return Err(card.error(
            ErrorClass::Material,
            format!(
                "every corner thickness T1..T{} is zero; give at least one positive thickness",
                lay.nodes
            ),
        ));
    }
    let uniform = ratio.iter().all(|r| (r - 1.0).abs() <= 1e-12);
    if let ThicknessLaw::Laminate = s.law
        && ratio.iter().any(|r| (r - 1.0).abs() > 1e-6)
    {
        let (i, r) = ratio
            .iter()
            .enumerate()
            .find(|(_, r)| (*r - 1.0).abs() > 1e-6)
            .map_or((0, 1.0), |(i, r)| (i, *r));
        return Err(card.error(
            ErrorClass::Material,
            format!(
                "field {} (T{}) gives a thickness of {} but its PCOMP laminate is {t_ref} thick: a laminate's plies \
                 fix its thickness; leave T1..T{} blank or give them equal to the laminate",
                lay.tflag + 2 + i,
                i + 1,
                r * t_ref,
                lay.nodes
            ),
        ));
    }
    let warnings = if zeros.is_empty() {
        Vec::new()
    } else {
        vec![format!(
            "{}: {} {}: corner thickness {} = 0.0 is a zero thickness at that grid (MSC Nastran, MYSTRAN); \
             NASTRAN-95 reads 0.0 as blank (the PSHELL T)",
            card.source,
            lay.card,
            card.id_hint().unwrap_or(0),
            zeros.join(", ")
        )]
    };
    Ok(Corners {
        ratio: (!uniform).then_some(ratio),
        warnings,
    })
}

/// Integration points of the element's area as (shape function values, weight x |J|):
/// 3x3 Gauss on the quad, Dunavant's 6 points on the triangle (both exact for the
/// consistent mass of a linearly varying thickness).
fn area_points(frame: &ShellFrame) -> Vec<(Vec<f64>, f64)> {
    if frame.xy.len() == 4 {
        const P: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
        const W: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
        let mut out = Vec::with_capacity(9);
        for (a, &xi) in P.iter().enumerate() {
            for (b, &eta) in P.iter().enumerate() {
                let det = quad::jacobian(&frame.xy, xi, eta).determinant();
                let (n, _, _) = quad::shape(xi, eta);
                out.push((n.to_vec(), W[a] * W[b] * det));
            }
        }
        out
    } else {
        let area = frame.area();
        tria::DUNAVANT6.iter().map(|(l, w)| (l.to_vec(), w * area)).collect()
    }
}

/// The element's lumped nodal masses and consistent scalar mass matrix, `mu = rho t + NSM`.
///
/// * Uniform thickness: `mu area / n` per node (Nastran's lumping).
/// * Corner thicknesses: `mu_i area / n`, `mu_i = int N_i mu dA / int N_i dA` the mass per
///   area around node `i`, scaled to the total `int mu dA`; on a parallelogram (and every
///   triangle) this is the row sum of the consistent matrix, `int N_i mu dA`.
fn shell_mass(frame: &ShellFrame, section: &ShellSection, ratio: Option<&[f64]>) -> (Vec<f64>, DMatrix<f64>) {
    let n = frame.xy.len();
    let area = frame.area();
    let pts = area_points(frame);
    let mu_at = |nv: &[f64]| {
        let r = ratio.map_or(1.0, |r| r.iter().zip(nv).map(|(a, b)| a * b).sum());
        section.mass_per_area_at(r)
    };
    let mut consistent = DMatrix::zeros(n, n);
    let (mut weighted, mut plain) = (vec![0.0; n], vec![0.0; n]);
    let mut total = 0.0;
    for (nv, w) in &pts {
        let mu = mu_at(nv);
        total += mu * w;
        for a in 0..n {
            weighted[a] += nv[a] * mu * w;
            plain[a] += nv[a] * w;
            for b in 0..n {
                consistent[(a, b)] += nv[a] * nv[b] * mu * w;
            }
        }
    }
    let lumped = match ratio {
        None => vec![section.mass_per_area * area / n as f64; n],
        Some(_) => {
            let raw: Vec<f64> = (0..n)
                .map(|a| {
                    if plain[a] > 0.0 {
                        weighted[a] / plain[a] * area / n as f64
                    } else {
                        0.0
                    }
                })
                .collect();
            let sum: f64 = raw.iter().sum();
            let scale = if sum > 0.0 { total / sum } else { 0.0 };
            raw.iter().map(|m| m * scale).collect()
        }
    };
    (lumped, consistent)
}
