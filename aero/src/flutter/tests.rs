//! The typical section (Hodges & Pierce, Introduction to Structural Dynamics and
//! Aeroelasticity, 2nd ed., sect. 5: a = -1/5, e = -1/10, mu = 20, r^2 = 6/25,
//! sigma = 2/5, no damping) with Theodorsen's exact aerodynamics. Reference: an independent
//! Python solution (numpy/scipy Hankel functions; tools/reference/flutter/typical_section.py)
//! of the same equations, bisected to 1e-12: U_F / (b omega_theta) = 2.1839149592,
//! omega_F / omega_theta = 0.6489835368 by PK and by K; divergence in closed form
//! U_D / (b omega_theta) = sqrt(mu r^2 / (1 + 2a)) = 2.8284271247. NASTRAN-95 (CAERO4 strip
//! theory, rows every 0.02) gives 2.18388 / 0.64905.

use super::*;
use std::f64::consts::PI;

pub(super) const A: f64 = -0.2;
pub(super) const X_TH: f64 = 0.1;
pub(super) const MU: f64 = 20.0;
pub(super) const R2: f64 = 6.0 / 25.0;
pub(super) const SIGMA: f64 = 0.4;
pub(super) const B: f64 = 1.0;
pub(super) const RHO: f64 = 1.0;
pub(super) const W_TH: f64 = 100.0;

/// Theodorsen's lift (up) and moment (nose up, about the elastic axis) per unit span per unit
/// dynamic pressure, of `w` (up) and `theta` (nose up): the Python script's `section_q`.
struct Section;

impl Aerodynamics for Section {
    fn q(&self, k: f64) -> Result<DMatrix<C64>, FlutterError> {
        Ok(strip::section(k, B, A))
    }
    fn k_floor(&self) -> f64 {
        1e-9
    }
}

pub(super) fn system() -> ModalSystem {
    let m = MU * RHO * PI * B * B;
    let s = m * X_TH * B;
    let ip = R2 * m * B * B;
    ModalSystem {
        mass: DMatrix::from_row_slice(2, 2, &[m, -s, -s, ip]),
        damping: DMatrix::zeros(2, 2),
        stiffness: DMatrix::from_row_slice(2, 2, &[m * (SIGMA * W_TH).powi(2), 0.0, 0.0, ip * W_TH * W_TH]),
        stiffness_damping: Vec::new(),
    }
}

/// PK over U / (b omega_theta) = 0.5 .. 2.6: the torsion branch crosses g = 0 at the
/// reference speed and frequency (tolerance 1e-7: both solutions converge the same equation
/// to 1e-9 in k and bisect to 1e-10; the Bessel functions agree to 1e-12); the tracked
/// branches keep their mode numbers; divergence from the determinant is the closed form to
/// 1e-9. PKNL over the same pairs gives the same rows.
#[test]
fn typical_section_pk() {
    let sys = system();
    let v: Vec<f64> = (5..=26).map(|i| f64::from(i) * 0.1 * B * W_TH).collect();
    let o = PkOptions {
        eps: 1e-9,
        max_iterations: 200,
    };
    let branches = pk(&sys, &Section, RHO, &v, B, &o).expect("pk");
    assert_eq!(branches.len(), 2);
    let x = pk_crossings(&sys, &Section, &branches, B, &o).expect("crossings");
    let f = x
        .iter()
        .find(|c| c.kind == CrossingKind::Flutter)
        .expect("a flutter crossing");
    let ub = f.velocity / (B * W_TH);
    let wf = 2.0 * PI * f.frequency_hz / W_TH;
    eprintln!(
        "PK: U_F/(b w) = {ub:.10}, w_F/w = {wf:.10}, k = {:.10}, mode {}",
        f.k, f.mode
    );
    assert!((ub - 2.1839149592).abs() < 1e-7 * 2.18, "{ub}");
    assert!((wf - 0.6489835368).abs() < 1e-7, "{wf}");
    assert!((f.k - 0.2971652051).abs() < 1e-7, "{}", f.k);
    assert_eq!(f.mode, 2, "the torsion branch");
    // the branch starts at the natural frequencies
    let w0 = sys.natural_omegas().expect("omegas");
    let r0 = &branches[0].rows[0];
    assert!(r0.frequency_hz < w0[1] / (2.0 * PI) && branches[1].rows[0].frequency_hz > r0.frequency_hz);
    let qd = divergence_pressures(&sys, &Section).expect("divergence");
    let ud = (2.0 * qd[0] / RHO).sqrt() / (B * W_TH);
    let closed = (MU * R2 / (1.0 + 2.0 * A)).sqrt();
    assert!((ud - closed).abs() < 1e-9 * closed, "{ud} vs {closed}");
    let pairs: Vec<(f64, f64)> = v.iter().map(|&v| (RHO, v)).collect();
    let nl = pk_pairs(&sys, &Section, &pairs, B, &o).expect("pknl");
    for (a, b) in branches.iter().zip(&nl) {
        for (r, s) in a.rows.iter().zip(&b.rows) {
            assert!((r.damping - s.damping).abs() < 1e-12 && (r.frequency_hz - s.frequency_hz).abs() < 1e-9);
        }
    }
}

/// The K method over k = 0.8 .. 0.1 finds the same flutter point (the same equation at
/// g = 0) within 1e-7, refined by bisection in k.
#[test]
fn typical_section_k_method() {
    let sys = system();
    let ks: Vec<f64> = (0..=70).map(|i| 0.8 - 0.01 * f64::from(i)).collect();
    let branches = k_method(&sys, &Section, RHO, &ks, B).expect("k method");
    let x = k_crossings(&sys, &Section, &branches, B).expect("crossings");
    let f = x.first().expect("a crossing");
    let ub = f.velocity / (B * W_TH);
    let wf = 2.0 * PI * f.frequency_hz / W_TH;
    eprintln!("K: U_F/(b w) = {ub:.10}, w_F/w = {wf:.10}, k = {:.10}", f.k);
    assert!((ub - 2.1839149592).abs() < 1e-7 * 2.18, "{ub}");
    assert!((wf - 0.6489835368).abs() < 1e-7, "{wf}");
}

/// Bad input is an error, not a NaN: no modes, a zero density, a zero semichord.
#[test]
fn bad_input() {
    let sys = system();
    assert!(pk(&sys, &Section, 0.0, &[100.0], B, &PkOptions::default()).is_err());
    assert!(pk(&sys, &Section, RHO, &[100.0], 0.0, &PkOptions::default()).is_err());
    assert!(k_method(&sys, &Section, RHO, &[0.0], B).is_err());
    let empty = ModalSystem::diagonal(&[], &[]);
    assert!(pk(&empty, &Section, RHO, &[100.0], B, &PkOptions::default()).is_err());
}

/// No aerodynamics.
struct Still;

impl Aerodynamics for Still {
    fn q(&self, _k: f64) -> Result<DMatrix<C64>, FlutterError> {
        Ok(DMatrix::zeros(1, 1))
    }
    fn k_floor(&self) -> f64 {
        1e-4
    }
}

/// Structural damping, closed forms. PK with the viscous modal damping `B = g omega m` of
/// one mode in still air: `p = omega (-g/2 +- i sqrt(1 - g^2/4))`, so Nastran's printed
/// damping is `2 Re p / Im p = -g / sqrt(1 - g^2 / 4)` and the frequency
/// `omega sqrt(1 - g^2/4)` (to 1e-12). K method with complex stiffness `K (1 + i g_s)` on
/// every mode: each root's required damping becomes `(g - g_s) / (1 + g g_s)` exactly (the
/// eigenvalue `(1 + i g) / omega^2` is divided by `1 + i g_s`), checked on every row of the
/// typical section (to 1e-9).
#[test]
fn structural_damping_closed_forms() {
    let (m, w, g) = (2.0, 30.0, 0.04);
    let mut sys = ModalSystem::diagonal(&[m], &[w]);
    sys.damping[(0, 0)] = g * w * m;
    let br = pk(&sys, &Still, 1.0, &[10.0, 20.0], 1.0, &PkOptions::default()).expect("pk");
    let want_g = -g / (1.0 - g * g / 4.0).sqrt();
    let want_f = w * (1.0 - g * g / 4.0).sqrt() / (2.0 * PI);
    for r in &br[0].rows {
        assert!(
            (r.damping - want_g).abs() < 1e-12 && (r.frequency_hz - want_f).abs() < 1e-9 * want_f,
            "{r:?}"
        );
    }
    let ks: Vec<f64> = (0..=20).map(|i| 0.8 - 0.03 * f64::from(i)).collect();
    let plain = k_method(&system(), &Section, RHO, &ks, B).expect("k");
    let gs = 0.03;
    let mut damped = system();
    damped.stiffness_damping = vec![gs, gs];
    let with = k_method(&damped, &Section, RHO, &ks, B).expect("k damped");
    for (a, b) in plain.iter().zip(&with) {
        for (r, s) in a.rows.iter().zip(&b.rows) {
            let expect = (r.damping - gs) / (1.0 + r.damping * gs);
            assert!(
                (s.damping - expect).abs() < 1e-9,
                "k {}: {} vs {expect}",
                r.k,
                s.damping
            );
        }
    }
}
