//! What a shell kernel integrates: the section's A, B, D and G moved to the grid plane
//! (ZOFFS), possibly varying over the element with the corner thicknesses T1..Tn, with a
//! transverse-shear penalty for thin (Kirchhoff) sections, and the drilling treatment chosen
//! by [`ShellOptions`].

use crate::section::ShellSection;
use nalgebra::{Matrix2, Matrix3, Matrix6};
use std::collections::BTreeMap;
use wingdiv_core::Field;

/// Default modulus factor of the Hughes-Brezzi option ([`Drilling::HughesBrezzi`]):
/// `gamma = DRILL_FACTOR * A33` in the term `int gamma (rz - omega)^2 dA` (Hughes and Brezzi
/// suggest `gamma` of the order of the shear modulus). The term vanishes for rigid motions and
/// constant-strain states (patch-test neutral), and in the quad it includes the incompatible
/// modes, so with `rz` free it does not stiffen in-plane bending: the flat MacNeal-Harder
/// cantilever results change by less than 0.01 % between 1e-4 and 1 (the skewed meshes'
/// in-plane shear by up to 4 %). On faceted surfaces it is structural: the twisted beam needs
/// it (ratios 3.85 at 1e-4, 1.028 at 1e-2, 0.999 at 0.1, 0.997 at 1).
pub const DRILL_FACTOR: f64 = 0.1;

/// Default of `PARAM,K6ROT`: 100.0, MSC Nastran's value for SOL 101-200 (MSC and Autodesk
/// Nastran quick reference guides, PARAM K6ROT).
pub const K6ROT_DEFAULT: f64 = 100.0;

/// Transverse shear penalty of a section rigid in shear (PSHELL without MID3):
/// `G = KIRCHHOFF_SHEAR_FACTOR * lambda_max(D) / area * I`, i.e. the element's shear
/// stiffness is about this factor times its bending stiffness, so the shear deflection is
/// negligible and MITC3/MITC4 behave as Kirchhoff plates (MITC4 does not lock in that limit).
pub const KIRCHHOFF_SHEAR_FACTOR: f64 = 1e4;

/// The stiffness given to the drilling rotation `rz` (the rotation about the element normal,
/// which a flat shell's membrane and bending do not resist).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drilling {
    /// Nastran's semantics (the default): a small artificial stiffness on `rz` alone,
    /// uncoupled from the membrane, scaled like MSC Nastran's `PARAM,K6ROT`. At each node of
    /// the element a rotational spring about the element normal,
    ///
    /// ```text
    ///   k = K6ROT * 1e-6 * A33 * area        (CQUAD4; A33 = G t for a homogeneous plate)
    ///   k = K6ROT * 1e-6 * A33 * 2 area      (CTRIA3)
    /// ```
    ///
    /// Source: MSC Nastran's penalty scale `K6ROT * 1e-6` times the in-plane shear stiffness
    /// (MSC/Autodesk Nastran QRG, PARAM K6ROT; restated in pyfe3d's `quad4.pyx` docs), in the
    /// per-node form MYSTRAN 18 uses, calibrated there against MSC's drilling stiffness
    /// (MYSTRAN `Source/EMG/EMG2/ELMOFF.f90` at 77d970d5: `Ksita = 1e-6 * A(3,3) * area *
    /// K6ROT`, the triangle with twice its area; MYSTRAN pull request 175). The membrane is
    /// untouched, so constraining `rz` (GRID PS=6, AUTOSPC, SPC 6) changes no in-plane
    /// answer. `K6ROT = 0` leaves `rz` without stiffness (a singularity AUTOSPC removes). On a
    /// flat plate `rz` carries no load; on a folded or faceted surface the spring holds each
    /// node's rotation about each element's normal (a small elastic constraint, not zero on
    /// a rigid rotation of a folded model), and the facets' in-plane rotations are not
    /// coupled to their neighbours' bending: use [`Drilling::HughesBrezzi`] there.
    K6rot(f64),
    /// The Hughes-Brezzi drilling term (wingdiv's former default): a penalty on
    /// `rz - (v,x - u,y)/2` with modulus `factor * A33`, coupled to the membrane
    /// ([`super::drill`]). It makes `rz` a true rotation, which a folded plate or a beam made
    /// of shells needs, but it ties the membrane's rotation to `rz`: constraining `rz`
    /// (PS=6) then locks in-plane bending.
    HughesBrezzi(f64),
}

impl Default for Drilling {
    fn default() -> Self {
        Drilling::K6rot(K6ROT_DEFAULT)
    }
}

/// The CQUAD4 membrane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QuadMembrane {
    /// Bilinear with Wilson's incompatible modes, Taylor-corrected and condensed (QM6): passes
    /// the patch test and does not lock in in-plane bending of rectangles.
    #[default]
    Qm6,
    /// The bilinear (Q4) membrane of NASTRAN-95 and MYSTRAN: direct strains at 2x2 Gauss
    /// points, the in-plane shear strain averaged over the element (MYSTRAN's `QMEM1` reduced
    /// shear integration). For comparisons with those codes: it is exact in pure bending of
    /// rectangles only, and locks on skewed or tapered shapes.
    Bilinear,
}

/// Formulation options of CQUAD4 and CTRIA3.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShellOptions {
    /// The drilling treatment (default: Nastran's K6ROT spring).
    pub drilling: Drilling,
    /// The quadrilateral membrane (default QM6; CTRIA3 is always CST).
    pub membrane: QuadMembrane,
}

/// The wingdiv PARAM that selects the drilling treatment: `PARAM,WDDRILL,NASTRAN` (the
/// default, [`Drilling::K6rot`] with `PARAM,K6ROT`) or `PARAM,WDDRILL,HB`
/// ([`Drilling::HughesBrezzi`] with [`DRILL_FACTOR`]). The `WD` prefix keeps it apart from
/// MSC Nastran's own parameter names.
pub const DRILL_PARAM: &str = "WDDRILL";

impl ShellOptions {
    /// The options a model's PARAMs select: `WDDRILL` (NASTRAN or HB) and `K6ROT` (a real
    /// >= 0). An error message naming the PARAM and the accepted values otherwise.
    pub fn from_params(params: &BTreeMap<String, Field>) -> Result<ShellOptions, String> {
        let k6rot = match params.get("K6ROT") {
            None | Some(Field::Blank) => K6ROT_DEFAULT,
            Some(Field::Real(v)) if v.is_finite() && *v >= 0.0 => *v,
            Some(Field::Int(v)) if *v >= 0 => *v as f64,
            Some(f) => {
                return Err(format!(
                    "PARAM K6ROT is {f}; expected a real >= 0.0 (MSC's default 100.0; 0.0 adds no drilling stiffness)"
                ));
            }
        };
        let drilling = match params.get(DRILL_PARAM) {
            None | Some(Field::Blank) => Drilling::K6rot(k6rot),
            Some(Field::Str(s)) if s == "NASTRAN" => Drilling::K6rot(k6rot),
            Some(Field::Str(s)) if s == "HB" => Drilling::HughesBrezzi(DRILL_FACTOR),
            Some(f) => {
                return Err(format!(
                    "PARAM {DRILL_PARAM} is {f}; expected NASTRAN (the K6ROT drilling spring, the default) or HB \
                     (the Hughes-Brezzi drilling term coupled to the membrane)"
                ));
            }
        };
        Ok(ShellOptions {
            drilling,
            membrane: QuadMembrane::Qm6,
        })
    }
}

/// The resultant stiffness at one point of the element, about the grid plane, element axes.
#[derive(Debug, Clone, PartialEq)]
pub struct PointStiffness {
    /// `[A B; B D]` relating `(N, M)` to `(eps, kappa)` about the grid plane.
    pub abd: Matrix6<f64>,
    /// Transverse shear stiffness `Q = G gamma`.
    pub g: Matrix2<f64>,
}

/// Section stiffness for the kernels, in element axes, about the grid plane: the section at
/// the element's reference thickness, how it varies with the corner thicknesses, and the
/// drilling treatment.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionStiffness {
    /// `[A B; B D]` at the reference thickness (uniform elements: everywhere).
    pub abd: Matrix6<f64>,
    /// Transverse shear stiffness `Q = G gamma` at the reference thickness.
    pub g: Matrix2<f64>,
    /// Hughes-Brezzi drilling modulus `gamma` (force/length) at the reference thickness;
    /// used only with [`Drilling::HughesBrezzi`].
    pub drill: f64,
    /// Whether the bending and shear parts are present.
    pub has_bending: bool,
    /// The drilling treatment and the quad membrane.
    pub options: ShellOptions,
    /// Corner thicknesses over the reference thickness, one per node (`None`: uniform). The
    /// local thickness is interpolated by the element's shape functions.
    pub corner_ratio: Option<Vec<f64>>,
    /// The section as read (for the thickness law) and the ZOFFS offset.
    section: ShellSection,
    zoffs: f64,
    /// The Kirchhoff shear penalty (PSHELL without MID3), fixed over the element.
    kirchhoff_g: Option<Matrix2<f64>>,
}

/// Move `[A B; B D]` from the section's reference plane to the grid plane, `zoffs` below it:
/// with `eps_ref = eps_grid + zoffs kappa`,
///
/// ```text
///   A' = A,   B' = B + zoffs A,   D' = D + 2 zoffs B + zoffs^2 A
/// ```
fn offset_abd(a: &Matrix3<f64>, b: &Matrix3<f64>, d: &Matrix3<f64>, zoffs: f64) -> Matrix6<f64> {
    let b2 = b + a * zoffs;
    let d2 = d + (b + b.transpose()) * zoffs + a * (zoffs * zoffs);
    let mut abd = Matrix6::zeros();
    abd.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    abd.fixed_view_mut::<3, 3>(0, 3).copy_from(&b2);
    abd.fixed_view_mut::<3, 3>(3, 0).copy_from(&b2.transpose());
    abd.fixed_view_mut::<3, 3>(3, 3).copy_from(&d2);
    abd
}

impl SectionStiffness {
    /// A uniform section with the default options: from a section, the reference-plane offset
    /// `zoffs` (the section's reference plane lies `zoffs` above the grid plane along the
    /// element normal) and the element area.
    pub fn new(s: &ShellSection, zoffs: f64, area: f64) -> Self {
        Self::with_options(s, zoffs, area, ShellOptions::default(), None)
    }

    /// As [`SectionStiffness::new`] with `options` and, for a PSHELL section, corner
    /// thicknesses as ratios to the section's thickness (one per node; `None` for a uniform
    /// element). A laminate (PCOMP) does not scale: its ratios must be `None`.
    pub fn with_options(
        s: &ShellSection,
        zoffs: f64,
        area: f64,
        options: ShellOptions,
        corner_ratio: Option<Vec<f64>>,
    ) -> Self {
        let mut section = s.clone();
        if !section.has_bending {
            section.b.fill(0.0);
            section.d.fill(0.0);
        }
        let abd = offset_abd(&section.a, &section.b, &section.d, zoffs);
        // The shear-rigid penalty follows the stiffest bending on the element (its thickest
        // corner), so it stays far above the bending stiffness everywhere.
        let rmax = corner_ratio
            .as_ref()
            .map_or(1.0, |r| r.iter().fold(0.0f64, |m, v| m.max(*v)));
        let kirchhoff_g = (section.has_bending && !section.has_shear).then(|| {
            let dmax = section.d.symmetric_eigen().eigenvalues.max().max(0.0) * rmax.powi(3);
            Matrix2::identity() * (KIRCHHOFF_SHEAR_FACTOR * dmax / area)
        });
        let g = match (&kirchhoff_g, section.has_bending) {
            (_, false) => Matrix2::zeros(),
            (Some(k), true) => *k,
            (None, true) => section.g,
        };
        let a = section.a;
        let shear = if a[(2, 2)] > 0.0 { a[(2, 2)] } else { a.trace() / 3.0 };
        let factor = match options.drilling {
            Drilling::HughesBrezzi(f) => f,
            Drilling::K6rot(_) => DRILL_FACTOR,
        };
        SectionStiffness {
            abd,
            g,
            drill: factor * shear,
            has_bending: section.has_bending,
            options,
            corner_ratio,
            section,
            zoffs,
            kirchhoff_g,
        }
    }

    /// The section of derivatives along a material change of this section, given as weights
    /// `w_j` on sections of the same element that differ only in their material (the weights
    /// of an exact DFT in a material angle): `sum_j w_j S_j` for every part linear in the
    /// material, and for the Kirchhoff shear penalty (a PSHELL without MID3,
    /// `KIRCHHOFF_SHEAR_FACTOR lambda_max(D) / area`) the eigenvalue's derivative
    /// `v^T dD v`. `None` where there is none: corner thicknesses, different options or
    /// geometry, or a repeated largest eigenvalue of D under the penalty.
    pub fn derivative_section(&self, parts: &[(f64, &SectionStiffness)]) -> Option<SectionStiffness> {
        if parts.iter().any(|(_, s)| {
            s.corner_ratio.is_some()
                || self.corner_ratio.is_some()
                || s.kirchhoff_g.is_some() != self.kirchhoff_g.is_some()
                || s.options != self.options
                || s.has_bending != self.has_bending
                || s.zoffs != self.zoffs
        }) {
            return None;
        }
        let mut out = self.clone();
        out.abd.fill(0.0);
        out.g.fill(0.0);
        out.drill = 0.0;
        out.section.a.fill(0.0);
        out.section.b.fill(0.0);
        out.section.d.fill(0.0);
        out.section.g.fill(0.0);
        for (w, s) in parts {
            out.abd += s.abd * *w;
            out.g += s.g * *w;
            out.drill += s.drill * *w;
            out.section.a += s.section.a * *w;
            out.section.b += s.section.b * *w;
            out.section.d += s.section.d * *w;
            out.section.g += s.section.g * *w;
        }
        if let Some(k) = &self.kirchhoff_g {
            // G = c lambda_max(D) I: dG = c (v^T dD v) I, v the eigenvector of lambda_max
            let e = self.section.d.symmetric_eigen();
            let (imax, lmax) = e
                .eigenvalues
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |a, (i, l)| if *l > a.1 { (i, *l) } else { a });
            if lmax <= 0.0 {
                return None;
            }
            let gap = e
                .eigenvalues
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != imax)
                .map(|(_, l)| lmax - l)
                .fold(f64::INFINITY, f64::min);
            if gap <= 1e-8 * lmax {
                return None;
            }
            let v = e.eigenvectors.column(imax);
            let dl = (v.transpose() * out.section.d * v)[(0, 0)];
            // k = c lambda_max r^3 / area I, so dk = k dl / lambda_max
            let dg = k * (dl / lmax);
            out.g = dg;
            out.kirchhoff_g = Some(dg);
        }
        Some(out)
    }

    /// The thickness ratio (local over reference) where the element's shape functions take
    /// the values `n`.
    pub fn ratio_at(&self, n: &[f64]) -> f64 {
        match &self.corner_ratio {
            None => 1.0,
            Some(r) => r.iter().zip(n).map(|(r, n)| r * n).sum(),
        }
    }

    /// The resultant stiffness where the shape functions take the values `n`: the section at
    /// the local thickness `t = sum N_i t_i` (a PSHELL's A and G scale with `t`, its MID4
    /// coupling with `t^2`, its bending with `t^3`), moved to the grid plane.
    pub fn at(&self, n: &[f64]) -> PointStiffness {
        if self.corner_ratio.is_none() {
            return PointStiffness {
                abd: self.abd,
                g: self.g,
            };
        }
        let r = self.ratio_at(n);
        let s = &self.section;
        let abd = offset_abd(&(s.a * r), &(s.b * (r * r)), &(s.d * (r * r * r)), self.zoffs);
        let g = match (&self.kirchhoff_g, s.has_bending) {
            (_, false) => Matrix2::zeros(),
            (Some(k), true) => *k,
            (None, true) => s.g * r,
        };
        PointStiffness { abd, g }
    }

    /// The Hughes-Brezzi modulus where the shape functions take the values `n`.
    pub fn drill_at(&self, n: &[f64]) -> f64 {
        self.drill * self.ratio_at(n)
    }

    /// The change of [`SectionStiffness::membrane_shear`] along the section of derivatives
    /// `ds` ([`SectionStiffness::derivative_section`]): the same branch as this section's.
    pub fn membrane_shear_derivative(&self, ds: &SectionStiffness) -> f64 {
        let (a, da) = (self.section.a, ds.section.a);
        if a[(2, 2)] > 0.0 { da[(2, 2)] } else { da.trace() / 3.0 }
    }

    /// The in-plane shear stiffness `A33` at the reference thickness.
    pub fn membrane_shear(&self) -> f64 {
        let a = self.section.a;
        if a[(2, 2)] > 0.0 { a[(2, 2)] } else { a.trace() / 3.0 }
    }
}
