//! CQUAD2 with PQUAD2: NASTRAN-95's homogeneous quadrilateral plate (membrane and bending),
//! the skin element of the thesis deck.
//!
//! Cards: `CQUAD2 EID PID G1 G2 G3 G4 TH` and `PQUAD2 PID MID T NSM` (MID: MAT1 or MAT2).
//! What NASTRAN-95 does (KTRIQD type 4, read from its source) and this element reproduces:
//!
//! - **Membrane** (KQDMEM): four overlapping constant-strain triangles (1,2,4) (2,3,1) (3,4,2)
//!   (4,1,3), each at thickness `T/2`, each in its own plane. See [`quad2::membrane`].
//! - **Bending** (KQDPLT): four overlapping basic bending triangles (KTRBSC), each at half
//!   stiffness, in the mean plane of the diagonals, with `I = T^3/12` and the same material.
//!   See [`quad2::bending`].
//! - **Transverse shear**: the same MID is the shear material with `T2 = T` and no shear
//!   factor: a MAT1 gives shear flexibility `G T`; a MAT2 gives none (NASTRAN-95's MAT routine
//!   returns zero transverse moduli for a MAT2), so a MAT2 plate is shear-rigid (Kirchhoff).
//! - **TH** (degrees): material x axis from edge G1 -> G2, turning toward G4 (membrane), and
//!   from the projection of G1 -> G2 on the mean plane (bending). A MAT2's G is rotated by
//!   `U^T G U` ([`quad2::rotate_g`]) for each triangle with the angle from its own x axis.
//! - **No drilling stiffness**: the rotation about the plate normal has no stiffness, so a free
//!   flat CQUAD2 has 10 zero-energy modes (6 rigid-body + 4 nodal drilling rotations); the
//!   solver's AUTOSPC removes the drilling DOFs, as NASTRAN-95's does.
//! - **Mass** (MASSTQ, lumped): node `n` gets `(rho T + NSM) (A_n + A) / 6`, with `A_n` the
//!   area of the triangle of `n` and its two neighbours and `A = |d13 x d24| / 2`.
//!
//! Warped quadrilaterals are kept as NASTRAN-95 has them: no warping correction, and the
//! mean-plane `i` axis is `a12 - (a12.k)/2 k` normalised (KQDPLT), which is not exactly normal
//! to `k` on a warped quad. The in-plane rigid rotation then leaks into the bending rotations
//! (first order in the warp: |K r| / (|K| |r|) = 1.3e-6 for a 0.6 warp on a 10 x 8 quad).
//! The corrected projection would change a warped element's response by ~0.5 % and no longer
//! match NASTRAN-95 (checked in tests/tests/validation/cquad2_vs_nastran95.rs).

pub mod quad2;

use nalgebra::{DMatrix, Matrix2, Vector3};
use wingdiv_core::error::ErrorClass;
use wingdiv_core::{
    BuildContext, Card, Element, ElementId, Field, MassKind, Material, MaterialId, ModelError, NodeId, PropertyId,
};

/// A built CQUAD2.
#[derive(Debug, Clone)]
pub struct Cquad2 {
    id: ElementId,
    nodes: [NodeId; 4],
    k: DMatrix<f64>,
    nodal_mass: [f64; 4],
}

impl Element for Cquad2 {
    fn id(&self) -> ElementId {
        self.id
    }
    fn card(&self) -> &'static str {
        "CQUAD2"
    }
    fn nodes(&self) -> &[NodeId] {
        &self.nodes
    }
    fn stiffness(&self, k: &mut DMatrix<f64>) {
        *k += &self.k;
    }
    fn stiffness_linear_in_material(&self) -> bool {
        // membrane and bending integrate the rotated G1/G2/G3 directly (no condensation)
        true
    }
    fn mass(&self, _kind: MassKind, m: &mut DMatrix<f64>) -> bool {
        for (n, mn) in self.nodal_mass.iter().enumerate() {
            for d in 0..3 {
                m[(6 * n + d, 6 * n + d)] += mn;
            }
        }
        true
    }
}

/// The plate data of a PQUAD2: material stiffness, transverse shear, thickness, mass.
struct Pquad2 {
    g: nalgebra::Matrix3<f64>,
    shear: Option<Matrix2<f64>>,
    t: f64,
    mass_per_area: f64,
}

fn pquad2(card: &Card, ctx: &BuildContext<'_>, pid: PropertyId) -> Result<Pquad2, ModelError> {
    let p = ctx.property(card, pid, &["PQUAD2"])?;
    let mid = MaterialId(p.id_field(2, "MID")?);
    let t = p.real(3, "T")?;
    if t <= 0.0 {
        return Err(p.error(
            ErrorClass::Material,
            format!("field 3 (T) is {t}, expected a positive thickness"),
        ));
    }
    let nsm = p.real_or(4, "NSM", 0.0)?;
    let m = ctx.material(p, mid)?;
    if let Material::Mat1 { e, g, nu, .. } = *m
        && !m.nu_in_range()
    {
        return Err(card.error(
            ErrorClass::Material,
            format!(
                "its PQUAD2 {} uses MAT1 {}, whose NU = {nu:.6} (implied by E = {e:e} and G = {g:e}, NU blank) is \
                 outside (-1, 0.5): a plate needs a physical Poisson's ratio; give NU on the MAT1, or E and G with \
                 E / (2 G) - 1 in range",
                pid.0, mid.0
            ),
        ));
    }
    let shear = match m {
        Material::Mat1 { g, .. } => (*g > 0.0).then(|| Matrix2::new(g * t, 0.0, 0.0, g * t)),
        Material::Mat2 { .. } => None,
        Material::Mat8 { .. } => {
            return Err(p.error(
                ErrorClass::Material,
                format!("{mid} is a MAT8; NASTRAN-95's PQUAD2 takes a MAT1 or MAT2"),
            ));
        }
    };
    let g = m.plane_stress();
    if g.symmetric_eigen().eigenvalues.min() <= 0.0 {
        return Err(p.error(
            ErrorClass::Singular,
            format!("{mid}: the plane-stress matrix is not positive definite (MAT1 needs E > 0 and G > 0)"),
        ));
    }
    Ok(Pquad2 {
        g,
        shear,
        t,
        mass_per_area: m.rho() * t + nsm,
    })
}

fn build_cquad2(card: &Card, ctx: &BuildContext<'_>) -> Result<Box<dyn Element>, ModelError> {
    let id = ElementId(card.id_field(1, "EID")?);
    let pid = PropertyId(card.id_field(2, "PID")?);
    let mut nodes = [NodeId(0); 4];
    for (n, name) in ["G1", "G2", "G3", "G4"].iter().enumerate() {
        nodes[n] = NodeId(card.id_field(3 + n, name)?);
    }
    let theta_deg = match card.field(7) {
        Field::Blank => 0.0,
        Field::Real(_) => card.real(7, "TH")?,
        f => {
            return Err(card.error(
                ErrorClass::Range,
                format!("field 7 (TH) is {f}, expected the material angle in degrees (a real) or blank"),
            ));
        }
    };
    let x: [Vector3<f64>; 4] = [
        ctx.position(card, nodes[0])?,
        ctx.position(card, nodes[1])?,
        ctx.position(card, nodes[2])?,
        ctx.position(card, nodes[3])?,
    ];
    let prop = pquad2(card, ctx, pid)?;
    let k = cquad2_stiffness(&x, &prop, theta_deg.to_radians()).map_err(|m| card.error(ErrorClass::Geometry, m))?;
    let a = ((x[2] - x[0]).cross(&(x[3] - x[1]))).norm() / 2.0;
    let mut nodal_mass = [0.0; 4];
    for n in 0..4 {
        let (prev, next) = (x[(n + 3) % 4], x[(n + 1) % 4]);
        let an = (prev - x[n]).cross(&(next - x[n])).norm() / 2.0;
        nodal_mass[n] = prop.mass_per_area * (an + a) / 6.0;
    }
    Ok(Box::new(Cquad2 {
        id,
        nodes,
        k,
        nodal_mass,
    }))
}

/// Membrane plus bending stiffness (24x24, basic), or a message on the geometry.
fn cquad2_stiffness(x: &[Vector3<f64>; 4], p: &Pquad2, theta_rad: f64) -> Result<DMatrix<f64>, String> {
    let plane = quad2::bending::mean_plane(x).map_err(|m| format!("is not a valid quadrilateral: {m}"))?;
    let km = quad2::membrane::quad_membrane(x, &p.g, theta_rad, p.t)
        .ok_or("has a degenerate membrane triangle (coincident or collinear corners)")?;
    let eye = p.t.powi(3) / 12.0;
    let kb = quad2::bending::quad_bending(&plane, &p.g, eye, theta_rad, p.shear.as_ref())
        .ok_or("has a degenerate bending triangle (coincident or collinear corners)")?;
    let mut k = DMatrix::from_column_slice(24, 24, kb.as_slice());
    for a in 0..4 {
        for b in 0..4 {
            let blk = km.fixed_view::<3, 3>(3 * a, 3 * b);
            let mut dst = k.view_mut((6 * a, 6 * b), (3, 3));
            dst += blk;
        }
    }
    Ok(k)
}

wingdiv_core::register_element! {
    wingdiv_core::ElementType {
        card: "CQUAD2",
        properties: &["PQUAD2"],
        summary: "NASTRAN-95 quadrilateral plate: 4 overlapping CST membranes at T/2 + 4 overlapping basic bending triangles, no drilling stiffness",
        build: build_cquad2,
    }
}

#[cfg(test)]
mod tests;
