//! Four-node flat shell kernel in local coordinates (24 DOFs, node-major `u v w rx ry rz`).
//!
//! * Membrane and bending: bilinear `u, v, beta` with the generalized strain
//!   `e = (eps, kappa)` and the full section `C = [A B; B D]`, 2x2 Gauss. The membrane is
//!   enriched with Wilson's incompatible modes `1 - xi^2`, `1 - eta^2` for `u` and `v`, with
//!   Taylor's correction (their gradients use the centre Jacobian, scaled by
//!   `det J0 / det J`, so that their integral vanishes and the patch test is passed: QM6), and
//!   condensed statically. The modes enter `eps` (so B couples them to bending too) and, with
//!   the Hughes-Brezzi option, the drilling residual `rz - omega` of [`drill`]. The section
//!   is taken at each Gauss point (corner thicknesses).
//! * Drilling ([`super::stiffness_input::Drilling`]): by default the K6ROT springs on `rz`,
//!   uncoupled from the membrane; optionally the Hughes-Brezzi term.
//! * Transverse shear: MITC4 (Bathe & Dvorkin 1985), covariant shear strains tied at the
//!   edge midpoints and interpolated linearly across the element, 2x2 Gauss.

use super::stiffness_input::{Drilling, QuadMembrane};
use super::{GAUSS2, SectionStiffness, add_strain_columns, dof, drill, edge_shear_row};
use nalgebra::{Matrix2, SMatrix, Vector2};

/// Local stiffness size.
pub const NDOF: usize = 24;
/// A 24 x 24 local matrix.
pub type Mat24 = SMatrix<f64, NDOF, NDOF>;

const XI: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const ETA: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];

/// Bilinear shape functions and their natural derivatives `(N, N,xi, N,eta)`.
pub fn shape(xi: f64, eta: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let mut n = [0.0; 4];
    let mut dxi = [0.0; 4];
    let mut deta = [0.0; 4];
    for i in 0..4 {
        n[i] = 0.25 * (1.0 + XI[i] * xi) * (1.0 + ETA[i] * eta);
        dxi[i] = 0.25 * XI[i] * (1.0 + ETA[i] * eta);
        deta[i] = 0.25 * ETA[i] * (1.0 + XI[i] * xi);
    }
    (n, dxi, deta)
}

/// The Jacobian `[x,xi y,xi; x,eta y,eta]` at `(xi, eta)`.
pub fn jacobian(xy: &[Vector2<f64>], xi: f64, eta: f64) -> Matrix2<f64> {
    let (_, dxi, deta) = shape(xi, eta);
    let mut j = Matrix2::zeros();
    for i in 0..4 {
        j[(0, 0)] += dxi[i] * xy[i].x;
        j[(0, 1)] += dxi[i] * xy[i].y;
        j[(1, 0)] += deta[i] * xy[i].x;
        j[(1, 1)] += deta[i] * xy[i].y;
    }
    j
}

fn inverse(j: &Matrix2<f64>) -> Result<Matrix2<f64>, String> {
    let det = j.determinant();
    if det <= 0.0 {
        return Err(format!(
            "its Jacobian determinant is {det:e} (distorted or inverted quadrilateral)"
        ));
    }
    Ok(Matrix2::new(j[(1, 1)], -j[(0, 1)], -j[(1, 0)], j[(0, 0)]) / det)
}

/// The full local stiffness: condensed membrane-bending (with the Hughes-Brezzi drilling
/// term when the options ask for it), MITC4 shear, and the K6ROT drilling springs otherwise.
pub fn local_stiffness(xy: &[Vector2<f64>], s: &SectionStiffness) -> Result<Mat24, String> {
    let mut k = membrane_bending_stiffness(xy, s)?;
    if s.has_bending {
        k += mitc4_shear_stiffness(xy, s)?;
        if let Drilling::K6rot(k6rot) = s.options.drilling {
            let spring = k6rot * 1e-6 * s.membrane_shear() * mean_thickness_ratio(xy, s)? * area(xy);
            for i in 0..4 {
                k[(6 * i + dof::RZ, 6 * i + dof::RZ)] += spring;
            }
        }
    }
    Ok(k)
}

/// The area of the quadrilateral `xy` (nodes counter-clockwise).
pub fn area(xy: &[Vector2<f64>]) -> f64 {
    0.5 * (0..4).map(|i| xy[i].perp(&xy[(i + 1) % 4])).sum::<f64>()
}

/// `int (t / t_ref) dA / area` (2x2 Gauss): the mean thickness over the reference one.
fn mean_thickness_ratio(xy: &[Vector2<f64>], s: &SectionStiffness) -> Result<f64, String> {
    if s.corner_ratio.is_none() {
        return Ok(1.0);
    }
    let (mut num, mut den) = (0.0, 0.0);
    for &xi in &GAUSS2 {
        for &eta in &GAUSS2 {
            let det = jacobian(xy, xi, eta).determinant();
            let (n, _, _) = shape(xi, eta);
            num += s.ratio_at(&n) * det;
            den += det;
        }
    }
    if den <= 0.0 {
        return Err(format!("its area is {den:e}"));
    }
    Ok(num / den)
}

/// `K = int [B G]^T C [B G] dA` (2x2 Gauss) with `B` the 7 x 24 bilinear operator of
/// `(eps, kappa, rz - omega)`, `G` the 7 x 4 incompatible-mode operator and
/// `C = diag([A B; B D], gamma)`, condensed: `K_qq - K_qa K_aa^-1 K_aq`. `C` is taken at each
/// Gauss point (the local thickness of tapered elements). `gamma` is the Hughes-Brezzi
/// drilling modulus of [`drill`] with [`Drilling::HughesBrezzi`] and zero otherwise (the
/// membrane is then QM6 alone, uncoupled from `rz`). The incompatible modes enter `omega`
/// too, so that the drilling term does not stiffen in-plane bending (for a rectangle in pure
/// bending the enriched membrane rotation is exact and matches a bilinear `rz`). With
/// [`QuadMembrane::Bilinear`] the incompatible modes are left out.
pub fn membrane_bending_stiffness(xy: &[Vector2<f64>], s: &SectionStiffness) -> Result<Mat24, String> {
    let (kqq, kqa, kaa, modes) = membrane_bending_blocks(xy, s)?;
    if !modes {
        return Ok(kqq);
    }
    match kaa.cholesky() {
        Some(ch) => Ok(kqq - kqa * ch.solve(&kqa.transpose())),
        None => Err("its membrane stiffness A is not positive definite".into()),
    }
}

/// The derivative of [`membrane_bending_stiffness`] along a change `ds` of the section (a
/// section of derivatives, [`SectionStiffness::derivative_section`]): the blocks are linear in the
/// section, so with `X = K_aa^-1 K_aq`,
/// `dK = dK_qq - dK_qa X - X^T dK_aq + X^T dK_aa X` exactly.
pub fn membrane_bending_derivative(
    xy: &[Vector2<f64>],
    s: &SectionStiffness,
    ds: &SectionStiffness,
) -> Result<Mat24, String> {
    let (_, kqa, kaa, modes) = membrane_bending_blocks(xy, s)?;
    let (dqq, dqa, daa, _) = membrane_bending_blocks(xy, ds)?;
    if !modes {
        return Ok(dqq);
    }
    let ch = kaa
        .cholesky()
        .ok_or_else(|| "its membrane stiffness A is not positive definite".to_string())?;
    let x = ch.solve(&kqa.transpose());
    let cross = dqa * x;
    Ok(dqq - cross - cross.transpose() + x.transpose() * daa * x)
}

/// The derivative of [`local_stiffness`] along a change `ds` of the section: the condensed
/// membrane-bending part by [`membrane_bending_derivative`], the shear and the K6ROT springs
/// (linear in the section) with `ds` itself.
pub fn local_stiffness_derivative(
    xy: &[Vector2<f64>],
    s: &SectionStiffness,
    ds: &SectionStiffness,
) -> Result<Mat24, String> {
    let mut k = membrane_bending_derivative(xy, s, ds)?;
    if s.has_bending {
        k += mitc4_shear_stiffness(xy, ds)?;
        if let Drilling::K6rot(k6rot) = s.options.drilling {
            let spring = k6rot * 1e-6 * s.membrane_shear_derivative(ds) * mean_thickness_ratio(xy, s)? * area(xy);
            for i in 0..4 {
                k[(6 * i + dof::RZ, 6 * i + dof::RZ)] += spring;
            }
        }
    }
    Ok(k)
}

/// The blocks `K_qq`, `K_qa`, `K_aa` of [`membrane_bending_stiffness`] before condensation,
/// and whether the incompatible modes are in (each block linear in the section).
#[allow(clippy::type_complexity)]
fn membrane_bending_blocks(
    xy: &[Vector2<f64>],
    s: &SectionStiffness,
) -> Result<(Mat24, SMatrix<f64, NDOF, 4>, SMatrix<f64, 4, 4>, bool), String> {
    let j0 = jacobian(xy, 0.0, 0.0);
    let (j0inv, det0) = (inverse(&j0)?, j0.determinant());
    let hughes_brezzi = matches!(s.options.drilling, Drilling::HughesBrezzi(_));
    let modes = s.options.membrane == QuadMembrane::Qm6;
    let mut kqq = Mat24::zeros();
    let mut kqa = SMatrix::<f64, NDOF, 4>::zeros();
    let mut kaa = SMatrix::<f64, 4, 4>::zeros();
    let shear_mean = if modes { None } else { Some(mean_shear_row(xy)?) };
    for &xi in &GAUSS2 {
        for &eta in &GAUSS2 {
            let j = jacobian(xy, xi, eta);
            let (jinv, det) = (inverse(&j)?, j.determinant());
            let (n, dxi, deta) = shape(xi, eta);
            let mut c = SMatrix::<f64, 7, 7>::zeros();
            c.fixed_view_mut::<6, 6>(0, 0).copy_from(&s.at(&n).abd);
            if hughes_brezzi {
                c[(6, 6)] = s.drill_at(&n);
            }
            let mut b6 = SMatrix::<f64, 6, NDOF>::zeros();
            let mut b = SMatrix::<f64, 7, NDOF>::zeros();
            for i in 0..4 {
                let g = jinv * Vector2::new(dxi[i], deta[i]);
                add_strain_columns(&mut b6, i, g.x, g.y);
                drill::add_drill_columns(&mut b, i, n[i], g.x, g.y);
            }
            if let Some(row) = &shear_mean {
                b6.set_row(2, row);
            }
            b.fixed_rows_mut::<6>(0).copy_from(&b6);
            let cb = c * b * det;
            kqq += b.transpose() * cb;
            if !modes {
                continue;
            }
            // Incompatible modes P1 = 1 - xi^2, P2 = 1 - eta^2 (Taylor-corrected gradients).
            let p1 = j0inv * Vector2::new(-2.0 * xi, 0.0) * (det0 / det);
            let p2 = j0inv * Vector2::new(0.0, -2.0 * eta) * (det0 / det);
            let mut g = SMatrix::<f64, 7, 4>::zeros();
            g[(0, 0)] = p1.x;
            g[(0, 1)] = p2.x;
            g[(1, 2)] = p1.y;
            g[(1, 3)] = p2.y;
            g[(2, 0)] = p1.y;
            g[(2, 1)] = p2.y;
            g[(2, 2)] = p1.x;
            g[(2, 3)] = p2.x;
            // Drilling residual rz - omega: the modes' own rotation (v,x - u,y) / 2.
            g[(6, 0)] = 0.5 * p1.y;
            g[(6, 1)] = 0.5 * p2.y;
            g[(6, 2)] = -0.5 * p1.x;
            g[(6, 3)] = -0.5 * p2.x;
            let cg = c * g * det;
            kqa += b.transpose() * cg;
            kaa += g.transpose() * cg;
        }
    }
    Ok((kqq, kqa, kaa, modes))
}

/// The in-plane shear row `gxy = N,y u + N,x v` averaged over the element (2x2 Gauss, weighted
/// by `|J|`): the reduced shear integration of the NASTRAN-95/MYSTRAN bilinear membrane.
fn mean_shear_row(xy: &[Vector2<f64>]) -> Result<SMatrix<f64, 1, NDOF>, String> {
    let mut row = SMatrix::<f64, 1, NDOF>::zeros();
    let mut total = 0.0;
    for &xi in &GAUSS2 {
        for &eta in &GAUSS2 {
            let j = jacobian(xy, xi, eta);
            let (jinv, det) = (inverse(&j)?, j.determinant());
            let (_, dxi, deta) = shape(xi, eta);
            for i in 0..4 {
                let g = jinv * Vector2::new(dxi[i], deta[i]);
                row[6 * i + dof::U] += g.y * det;
                row[6 * i + dof::V] += g.x * det;
            }
            total += det;
        }
    }
    Ok(row / total)
}

/// MITC4 transverse shear `K = int Bs^T G Bs dA` (2x2 Gauss), where
///
/// ```text
///   g_xi  = (1 - eta)/2 g_xi(0,-1) + (1 + eta)/2 g_xi(0,1)
///   g_eta = (1 - xi)/2 g_eta(-1,0) + (1 + xi)/2 g_eta(1,0)
///   (gxz, gyz) = J^-1 (g_xi, g_eta)
/// ```
///
/// and each tying value is half the edge shear of [`edge_shear_row`] (the edge spans 2 in
/// the natural coordinate); `G` is taken at each Gauss point.
pub fn mitc4_shear_stiffness(xy: &[Vector2<f64>], s: &SectionStiffness) -> Result<Mat24, String> {
    let xi_bottom = edge_shear_row::<NDOF>(xy, 0, 1) * 0.5;
    let xi_top = edge_shear_row::<NDOF>(xy, 3, 2) * 0.5;
    let eta_left = edge_shear_row::<NDOF>(xy, 0, 3) * 0.5;
    let eta_right = edge_shear_row::<NDOF>(xy, 1, 2) * 0.5;
    let mut k = Mat24::zeros();
    for &xi in &GAUSS2 {
        for &eta in &GAUSS2 {
            let j = jacobian(xy, xi, eta);
            let (jinv, det) = (inverse(&j)?, j.determinant());
            let mut nat = SMatrix::<f64, 2, NDOF>::zeros();
            nat.set_row(0, &(xi_bottom * (0.5 * (1.0 - eta)) + xi_top * (0.5 * (1.0 + eta))));
            nat.set_row(1, &(eta_left * (0.5 * (1.0 - xi)) + eta_right * (0.5 * (1.0 + xi))));
            let bs = jinv * nat;
            let (n, _, _) = shape(xi, eta);
            k += bs.transpose() * s.at(&n).g * bs * det;
        }
    }
    Ok(k)
}
