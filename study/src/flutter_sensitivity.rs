//! Flutter sensitivities of a study case (`[output] sensitivities` with `[flutter]`):
//! `dU_F/dp` and `df_F/dp` of the lowest flutter crossing, exact for the discrete analysis
//! (the modal basis moves with the parameter).
//!
//! The flutter solution is that of the reduced system in the lowest `n` natural modes
//! `phi_i` (`K phi = omega^2 M phi`, generalized masses `m_i`): `M_hh = diag(m_i)`,
//! `K_hh = diag(m_i omega_i^2)`, `Q_hh(k) = Phi^T R(k) Phi` with `R` the aerodynamics seen
//! through the spline. Its eigenvalues depend only on the span of the basis and not on each
//! mode's scale, so the mode derivatives are taken with `phi_i^T M dphi_i = 0` (Nelson's
//! normalisation):
//! ```text
//!   dm_i          = phi_i^T dM phi_i
//!   d(omega_i^2)  = phi_i^T (dK - omega_i^2 dM) phi_i / m_i
//!   (K - omega_i^2 M) dphi_i = -(dK - omega_i^2 dM) phi_i + d(omega_i^2) M phi_i,   phi_i^T M dphi_i = 0
//!   dQ_hh(k)_il   = dphi_i^T R(k) phi_l + phi_i^T R(k) dphi_l
//! ```
//! The singular system for `dphi_i` is solved on the factor of `K - sigma M` with `sigma`
//! 1e-5 above `omega_i^2`, by iterative refinement with `phi_i` projected out each step
//! (exact to the residual checked at 1e-9); `dQ_hh` comes from the same doublet-lattice
//! solves as `Q_hh`, with the mode derivatives as extra columns of the box motion. The
//! crossing's derivative is then [`wingdiv_aero::flutter::sensitivity`]'s (the PK
//! eigenvalue derivative, `dQ/dk` of the k table included).
//!
//! Only the PK and PKNL methods on a k table are differentiated (the K methods have no
//! velocity to differentiate at a fixed `k`; `exact_k` has no table derivative in `k`).

use crate::case_flutter::FlutterBasis;
use crate::sensitivity::ModeActions;
use nalgebra::DVector;
use wingdiv_core::factor::Factor;
use wingdiv_core::{MassKind, Structure};

/// The change of the flutter basis per unit parameter.
#[derive(Debug, Clone)]
pub(crate) struct BasisDerivative {
    /// `dm_i`.
    pub(crate) mass: Vec<f64>,
    /// `d(m_i omega_i^2) = phi_i^T dK phi_i`.
    pub(crate) stiffness: Vec<f64>,
    /// `d(omega_i)`.
    pub(crate) omega: Vec<f64>,
    /// `dphi_i` (g-set).
    pub(crate) phi: Vec<DVector<f64>>,
}

/// The basis' modes on the f-set.
pub(crate) fn modes_f(structure: &Structure, basis: &FlutterBasis) -> Vec<Vec<f64>> {
    basis
        .phi
        .iter()
        .map(|p| structure.map.f_to_g.iter().map(|g| p[*g]).collect())
        .collect()
}

/// Relative shift of the factor above each `omega_i^2`.
const SHIFT: f64 = 1e-5;

/// The basis derivatives of each parameter from its `dK phi_i` and `dM phi_i` (`phi` the
/// basis on the f-set; module documentation).
/// An error where two natural frequencies of the basis are within 1e-6 (their modes have no
/// derivative) or a refinement does not converge.
pub(crate) fn basis_derivatives(
    structure: &Structure,
    basis: &FlutterBasis,
    phi: &[Vec<f64>],
    params: &[&ModeActions],
) -> Result<Vec<BasisDerivative>, String> {
    let map = &structure.map;
    let nf = map.n_f();
    let k = &structure.k;
    let m = structure.mass_matrix(MassKind::Lumped);
    let n = basis.phi.len();
    let mul = |a: &wingdiv_core::assembly::SparseSym, x: &[f64]| {
        let mut y = vec![0.0; nf];
        a.mul_vec(x, &mut y);
        y
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let m_phi: Vec<Vec<f64>> = phi.iter().map(|p| mul(&m, p)).collect();
    for i in 0..n {
        let mi = dot(&phi[i], &m_phi[i]);
        if (mi - basis.mass[i]).abs() > 1e-8 * mi.abs() {
            return Err(format!(
                "flutter sensitivities: mode {}'s generalized mass {} is not phi^T M phi = {mi}",
                i + 1,
                basis.mass[i]
            ));
        }
        for j in (0..n).filter(|j| *j != i) {
            let (a, b) = (basis.omega[i].powi(2), basis.omega[j].powi(2));
            if (a - b).abs() <= 1e-6 * a {
                return Err(format!(
                    "flutter sensitivities: modes {} and {} have the same frequency ({:.6} Hz): repeated modes have no \
                     derivative",
                    i.min(j) + 1,
                    i.max(j) + 1,
                    basis.hz[i]
                ));
            }
        }
    }
    let mut out: Vec<BasisDerivative> = params
        .iter()
        .map(|_| BasisDerivative {
            mass: vec![0.0; n],
            stiffness: vec![0.0; n],
            omega: vec![0.0; n],
            phi: Vec::with_capacity(n),
        })
        .collect();
    for i in 0..n {
        let w2 = basis.omega[i].powi(2);
        let mi = basis.mass[i];
        // right-hand sides, one per parameter
        let rhs: Vec<Vec<f64>> = params
            .iter()
            .zip(out.iter_mut())
            .map(|(d, o)| {
                let (dk, dm) = (&d.0[i], &d.1[i]);
                let dki = dot(&phi[i], dk);
                let dmi = dot(&phi[i], dm);
                let dw2 = (dki - w2 * dmi) / mi;
                o.mass[i] = dmi;
                o.stiffness[i] = dki;
                o.omega[i] = dw2 / (2.0 * basis.omega[i]);
                let mut r: Vec<f64> = (0..nf).map(|f| -(dk[f] - w2 * dm[f]) + dw2 * m_phi[i][f]).collect();
                let c = dot(&phi[i], &r) / mi;
                r.iter_mut().zip(&m_phi[i]).for_each(|(x, y)| *x -= c * y);
                r
            })
            .collect();
        let solved = solve_deflated(k, &m, w2, &phi[i], &m_phi[i], mi, &rhs)
            .map_err(|e| format!("flutter sensitivities: mode {}: {e}", i + 1))?;
        for (o, z) in out.iter_mut().zip(solved) {
            o.phi.push(DVector::from_vec(map.expand(&z, false)));
        }
    }
    Ok(out)
}

/// `(K - w2 M) z = r` with `phi^T M z = 0` for each `r` (each orthogonal to `phi`): iterative
/// refinement on the factor of `K - w2 (1 + SHIFT) M`, `phi` projected out of every step.
fn solve_deflated(
    k: &wingdiv_core::assembly::SparseSym,
    m: &wingdiv_core::assembly::SparseSym,
    w2: f64,
    phi: &[f64],
    m_phi: &[f64],
    mi: f64,
    rhs: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, String> {
    if rhs.is_empty() {
        return Ok(Vec::new());
    }
    let nf = phi.len();
    let factor = Factor::new(&k.shifted(w2 * (1.0 + SHIFT), m), 1e14, false)
        .map_err(|p| format!("the factor of K - sigma M next to the mode failed ({p:?})"))?;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let residual = |z: &[f64], r: &[f64]| -> (Vec<f64>, f64) {
        let (mut kz, mut mz) = (vec![0.0; nf], vec![0.0; nf]);
        k.mul_vec(z, &mut kz);
        m.mul_vec(z, &mut mz);
        let res: Vec<f64> = (0..nf).map(|f| r[f] - (kz[f] - w2 * mz[f])).collect();
        let scale = dot(&kz, &kz).sqrt().max(dot(r, r).sqrt());
        (res, scale)
    };
    rhs.iter()
        .map(|r| {
            let mut z = vec![0.0; nf];
            let mut res = r.clone();
            for _ in 0..60 {
                let mut dz = factor.solve(&res);
                let c = dot(m_phi, &dz) / mi;
                dz.iter_mut().zip(phi).for_each(|(x, p)| *x -= c * p);
                z.iter_mut().zip(&dz).for_each(|(a, b)| *a += b);
                let (next, _) = residual(&z, r);
                res = next;
                if dot(&dz, &dz).sqrt() <= 1e-14 * dot(&z, &z).sqrt() {
                    break;
                }
            }
            let (res, scale) = residual(&z, r);
            let e = dot(&res, &res).sqrt() / scale.max(f64::MIN_POSITIVE);
            if e.is_nan() || e > 1e-9 {
                return Err(format!(
                    "the mode derivative did not converge (residual {e:.1e}): a natural frequency next to it?"
                ));
            }
            Ok(z)
        })
        .collect()
}
