//! Derivatives of a PK flutter crossing with respect to parameters of the modal system.
//!
//! At a crossing the PK equation (module documentation of [`super`])
//! ```text
//!   F(s, k, V, p) u = [ M s^2 + (B - rho b V Q_I(k) / (2 k)) s + K - rho V^2 Q_R(k) / 2 ] u = 0
//! ```
//! holds with `s = i omega` (`g = 0`) and `k = b omega / V`. With `w` its left null vector
//! (`w^T F = 0`), the first-order change along the crossing (`Re s` stays 0) is
//! ```text
//!   w^T [ F_s i d(omega) + F_k dk + F_V dV + F_p dp ] u = 0,   dk = (b / V) d(omega) - (k / V) dV
//! ```
//! one complex equation in the two real unknowns `d(omega)/dp` and `dV/dp`, solved exactly.
//! `F_k` carries the aerodynamics' dependence on the reduced frequency (`dQ/dk` of the
//! table's interpolation, [`super::Aerodynamics::dq_dk`]), `F_p` the parameter's change of
//! `M`, `B`, `K` and `Q_hh` ([`ModalDerivative`]).
//!
//! A crossing where two roots coalesce (`w^T F_s u = 0`, a defective eigenvalue) or where the
//! damping only touches zero (the 2 x 2 system singular) has no derivative: an error says so.

use super::{Aerodynamics, Crossing, CrossingKind, FlutterError, ModalSystem};
use crate::model::C64;
use nalgebra::{DMatrix, DVector};

/// The change of a modal system per unit parameter.
#[derive(Debug, Clone)]
pub struct ModalDerivative {
    /// `dM/dp`.
    pub mass: DMatrix<f64>,
    /// `dB/dp`.
    pub damping: DMatrix<f64>,
    /// `dK/dp`.
    pub stiffness: DMatrix<f64>,
    /// `dQ_hh/dp` at the crossing's reduced frequency (per unit dynamic pressure).
    pub gaf: DMatrix<C64>,
}

/// The derivatives of one crossing per unit parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossingDerivative {
    /// `dV/dp` (velocity units per unit parameter).
    pub velocity: f64,
    /// `d(omega)/dp` (rad/s per unit parameter).
    pub omega: f64,
}

/// Relative size of `|w^T F_s u|` (against `|F_s|`) below which the crossing's root is
/// coalescing with another.
pub const COALESCING: f64 = 1e-8;

/// `dV/dp` and `d(omega)/dp` of the flutter crossing `x` at density `rho` (reference
/// semichord `b`) for each parameter's [`ModalDerivative`] (module documentation).
pub fn crossing_derivatives(
    sys: &ModalSystem,
    aero: &dyn Aerodynamics,
    x: &Crossing,
    rho: f64,
    b: f64,
    params: &[ModalDerivative],
) -> Result<Vec<CrossingDerivative>, FlutterError> {
    if x.kind != CrossingKind::Flutter {
        return Err(FlutterError::Input(
            "a divergence crossing is differentiated by the static adjoint".into(),
        ));
    }
    if !x.smooth {
        return Err(FlutterError::Eigen(
            "the tracked damping jumps from one root to another there (the crossing is where the branch changes \
             roots, not a zero of g): no derivative"
                .into(),
        ));
    }
    let n = sys.n();
    let (v, k) = (x.velocity, x.k);
    let omega = 2.0 * std::f64::consts::PI * x.frequency_hz;
    if !(k > 0.0 && omega > 0.0 && v > 0.0) {
        return Err(FlutterError::Input(format!(
            "the crossing has k = {k}, omega = {omega}: not an oscillatory root"
        )));
    }
    let s = C64::new(0.0, omega);
    let c = |m: &DMatrix<f64>| m.map(C64::from);
    let q = aero.q(k)?;
    let qk = aero.dq_dk(k)?;
    let floor = aero.k_floor();
    let kd = k.max(floor);
    let (qr, qi) = (q.map(|z| C64::from(z.re)), q.map(|z| C64::from(z.im)));
    let (qkr, qki) = (qk.map(|z| C64::from(z.re)), qk.map(|z| C64::from(z.im)));
    let half_rv2 = C64::from(0.5 * rho * v * v);
    let damp = C64::from(rho * b * v / (2.0 * kd));
    let f = c(&sys.mass) * (s * s) + (c(&sys.damping) - &qi * damp) * s + c(&sys.stiffness) - &qr * half_rv2;
    let f_s = c(&sys.mass) * (s * C64::from(2.0)) + c(&sys.damping) - &qi * damp;
    // d(Q_I / kd)/dk: kd is the floor (constant) below it
    let dqi_over_k = if k > floor {
        &qki * C64::from(1.0 / k) - &qi * C64::from(1.0 / (k * k))
    } else {
        &qki * C64::from(1.0 / kd)
    };
    let f_k = -(&qkr * half_rv2) - dqi_over_k * (s * C64::from(0.5 * rho * b * v));
    let f_v = -(&qr * C64::from(rho * v)) - &qi * (s * C64::from(rho * b / (2.0 * kd)));
    // null vectors from the SVD: F = U S V^H, u = V e_min, w = conj(U e_min)
    let svd = f.clone().svd(true, true);
    let (Some(uu), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(FlutterError::Eigen(
            "flutter sensitivities: the SVD of F gave no vectors".into(),
        ));
    };
    let sv = &svd.singular_values;
    let (imin, smin) = sv
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |a, (i, x)| if *x < a.1 { (i, *x) } else { a });
    let smax = sv.iter().copied().fold(0.0, f64::max);
    if smin.is_nan() || smin > 1e-6 * smax {
        return Err(FlutterError::Eigen(format!(
            "the damping does not pass zero smoothly there (the PK matrix is not singular at g = 0: smallest singular \
             value {:.1e} of the largest; a jump between roots?): no derivative",
            smin / smax.max(f64::MIN_POSITIVE)
        )));
    }
    // The SVD's vectors of the smallest singular value, refined by two steps of inverse
    // iteration on the full-pivot LU of F and of F^T (the SVD alone leaves them to ~1e-6 in
    // some directions of a nearly singular F)
    let refine = |m: &DMatrix<C64>, mut x: DVector<C64>| -> DVector<C64> {
        let lu = m.clone().full_piv_lu();
        for _ in 0..2 {
            match lu.solve(&x) {
                Some(y) if y.iter().all(|z| z.re.is_finite() && z.im.is_finite()) && y.norm() > 0.0 => {
                    x = &y / C64::from(y.norm());
                }
                _ => break,
            }
        }
        x
    };
    let u = refine(&f, vt.row(imin).transpose().map(|z| z.conj()));
    let w = refine(&f.transpose(), uu.column(imin).map(|z| z.conj()));
    let form = |m: &DMatrix<C64>| -> C64 { (w.transpose() * m * &u)[(0, 0)] };
    let alpha = form(&f_s);
    if alpha.norm() <= COALESCING * f_s.norm() * u.norm() * w.norm() {
        return Err(FlutterError::Eigen(format!(
            "the root coalesces with another (w^T F_s u = {:.1e}): no derivative",
            alpha.norm()
        )));
    }
    let beta = form(&f_k);
    let gamma = form(&f_v);
    // (i alpha + beta b / V) d(omega) + (gamma - beta k / V) dV = -delta
    let a_w = C64::new(0.0, 1.0) * alpha + beta * (b / v);
    let a_v = gamma - beta * (k / v);
    let det = a_w.re * a_v.im - a_v.re * a_w.im;
    let scale = a_w.norm() * a_v.norm();
    if det.is_nan() || det.abs() <= 1e-10 * scale {
        return Err(FlutterError::Eigen(
            "the damping touches zero without crossing it: no derivative".into(),
        ));
    }
    params
        .iter()
        .map(|d| {
            if d.mass.shape() != (n, n)
                || d.damping.shape() != (n, n)
                || d.stiffness.shape() != (n, n)
                || d.gaf.shape() != (n, n)
            {
                return Err(FlutterError::Input(
                    "a derivative of another size than the modal system".into(),
                ));
            }
            let dqr = d.gaf.map(|z| C64::from(z.re));
            let dqi = d.gaf.map(|z| C64::from(z.im));
            let f_p = c(&d.mass) * (s * s) + (c(&d.damping) - &dqi * damp) * s + c(&d.stiffness) - &dqr * half_rv2;
            let delta = form(&f_p);
            // Cramer's rule on [Re a_w Re a_v; Im a_w Im a_v] [dw; dV] = [-Re delta; -Im delta]
            let dw = (-delta.re * a_v.im + delta.im * a_v.re) / det;
            let dv = (-a_w.re * delta.im + a_w.im * delta.re) / det;
            Ok(CrossingDerivative {
                velocity: dv,
                omega: dw,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    //! The typical section of [`super::super`]'s tests (Hodges & Pierce) on a splined k
    //! table: the crossing's derivatives against a closed form and against central
    //! differences of the whole PK analysis.
    use super::*;
    use crate::flutter::tests::{A, B, RHO, SIGMA, W_TH};
    use crate::flutter::{GafTable, Interpolation, PkOptions, pk, pk_crossings, strip};
    use std::f64::consts::PI;

    /// The typical section with modal damping (2 % in plunge, 1 % in pitch), so that `dB`
    /// and the damping's part of the closed form are exercised.
    fn system() -> ModalSystem {
        let mut sys = crate::flutter::tests::system();
        let (m, ip) = (sys.mass[(0, 0)], sys.mass[(1, 1)]);
        sys.damping = DMatrix::from_row_slice(2, 2, &[0.02 * m * SIGMA * W_TH, 0.0, 0.0, 0.01 * ip * W_TH]);
        sys
    }

    fn table(scale: f64, interpolation: Interpolation) -> GafTable {
        let ks = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.7];
        let pairs = ks
            .iter()
            .map(|&k| (k, strip::section(k, B, A) * C64::from(scale)))
            .collect();
        GafTable::new(0.0, pairs, interpolation).expect("table")
    }

    const O: PkOptions = PkOptions {
        eps: 1e-11,
        max_iterations: 400,
    };

    /// The lowest flutter crossing of `sys` on `aero`.
    fn crossing(sys: &ModalSystem, aero: &GafTable) -> Crossing {
        let v: Vec<f64> = (5..=26).map(|i| f64::from(i) * 0.1 * B * W_TH).collect();
        let br = pk(sys, aero, RHO, &v, B, &O).expect("pk");
        pk_crossings(sys, aero, &br, B, &O)
            .expect("crossings")
            .into_iter()
            .find(|x| x.kind == CrossingKind::Flutter)
            .expect("flutter")
    }

    /// Scaling `K` by `1 + p` and `B` by `sqrt(1 + p)` scales every frequency and the flutter
    /// speed by `sqrt(1 + p)` at the same `k` (closed form: with `dK = K`, `dB = B / 2`,
    /// `dV/dp = V / 2`, `d(omega)/dp = omega / 2`, to 1e-8); `dK`, `dM`, `dB`, one stiffness
    /// term and `dQ` against Richardson central differences of the whole PK analysis (steps
    /// 1e-2 and 2e-2 of the parameter; the crossings are bisected to 1e-10 in V, so the
    /// differences carry ~1e-8: tolerance 1e-6), with both interpolations in k (linear: the
    /// crossing's k stays inside one segment for these steps).
    #[test]
    fn typical_section_crossing_derivatives() {
        for interpolation in [Interpolation::Spline, Interpolation::Linear] {
            let sys = system();
            let aero = table(1.0, interpolation);
            let x = crossing(&sys, &aero);
            // the derivative is a smooth function of the crossing: moving it by 1e-13 changes
            // it by round-off (the null vectors are refined by inverse iteration; the SVD's
            // alone moved it by 2e-6 here)
            {
                let dk = ModalDerivative {
                    mass: DMatrix::zeros(2, 2),
                    damping: DMatrix::zeros(2, 2),
                    stiffness: sys.stiffness.clone(),
                    gaf: DMatrix::zeros(2, 2),
                };
                let at = |dv: f64| {
                    let mut y = x.clone();
                    y.velocity *= 1.0 + dv;
                    crossing_derivatives(&sys, &aero, &y, RHO, B, std::slice::from_ref(&dk)).expect("derivative")[0]
                        .velocity
                };
                let d0 = at(0.0);
                for dv in [-1e-12, -1e-13, 1e-13, 1e-12] {
                    assert!((at(dv) - d0).abs() <= 1e-9 * d0.abs(), "{dv:e}: {} vs {d0}", at(dv));
                }
            }
            let zero = DMatrix::<f64>::zeros(2, 2);
            let zq = DMatrix::<C64>::zeros(2, 2);
            let mut k22 = zero.clone();
            k22[(1, 1)] = sys.stiffness[(1, 1)];
            let cases: Vec<(&str, ModalDerivative)> = vec![
                (
                    "K",
                    ModalDerivative {
                        mass: zero.clone(),
                        damping: zero.clone(),
                        stiffness: sys.stiffness.clone(),
                        gaf: zq.clone(),
                    },
                ),
                (
                    "K22",
                    ModalDerivative {
                        mass: zero.clone(),
                        damping: zero.clone(),
                        stiffness: k22.clone(),
                        gaf: zq.clone(),
                    },
                ),
                (
                    "M",
                    ModalDerivative {
                        mass: sys.mass.clone(),
                        damping: zero.clone(),
                        stiffness: zero.clone(),
                        gaf: zq.clone(),
                    },
                ),
                (
                    "B",
                    ModalDerivative {
                        mass: zero.clone(),
                        damping: sys.damping.clone(),
                        stiffness: zero.clone(),
                        gaf: zq.clone(),
                    },
                ),
                (
                    "Q",
                    ModalDerivative {
                        mass: zero.clone(),
                        damping: zero.clone(),
                        stiffness: zero.clone(),
                        gaf: aero.at(x.k),
                    },
                ),
            ];
            let params: Vec<ModalDerivative> = cases.iter().map(|(_, d)| d.clone()).collect();
            let d = crossing_derivatives(&sys, &aero, &x, RHO, B, &params).expect("derivatives");
            let omega = 2.0 * PI * x.frequency_hz;
            for (i, (name, dm)) in cases.iter().enumerate() {
                let at = |p: f64| {
                    let mut s = sys.clone();
                    s.mass += &dm.mass * p;
                    s.damping += &dm.damping * p;
                    s.stiffness += &dm.stiffness * p;
                    let a = if *name == "Q" {
                        table(1.0 + p, interpolation)
                    } else {
                        aero.clone()
                    };
                    let c = crossing(&s, &a);
                    (c.velocity, 2.0 * PI * c.frequency_hz)
                };
                let cd = |h: f64| {
                    let (p, m) = (at(h), at(-h));
                    ((p.0 - m.0) / (2.0 * h), (p.1 - m.1) / (2.0 * h))
                };
                let (h1, h2) = (cd(1e-2), cd(2e-2));
                let fd = ((4.0 * h1.0 - h2.0) / 3.0, (4.0 * h1.1 - h2.1) / 3.0);
                let ev = (d[i].velocity - fd.0).abs() / x.velocity;
                let ew = (d[i].omega - fd.1).abs() / omega;
                eprintln!(
                    "{interpolation:?} d/d{name}: dV {:.10e} (FD {:.10e}, {ev:.1e}), dw {:.10e} (FD {:.10e}, {ew:.1e})",
                    d[i].velocity, fd.0, d[i].omega, fd.1
                );
                assert!(ev < 1e-6 && ew < 1e-6, "{name}: {ev:e} {ew:e}");
            }
            // closed form: K (1 + p) and B (1 + p)^(1/2) keep the damping ratios
            let both = ModalDerivative {
                mass: zero.clone(),
                damping: &sys.damping * 0.5,
                stiffness: sys.stiffness.clone(),
                gaf: zq.clone(),
            };
            let d = crossing_derivatives(&sys, &aero, &x, RHO, B, &[both]).expect("derivative");
            let (ev, ew) = (
                (d[0].velocity - 0.5 * x.velocity).abs() / x.velocity,
                (d[0].omega - 0.5 * omega).abs() / omega,
            );
            eprintln!("{interpolation:?} closed form: {ev:.1e} {ew:.1e}");
            assert!(ev < 1e-8 && ew < 1e-8, "closed form: {ev:e} {ew:e}");
        }
    }
}
