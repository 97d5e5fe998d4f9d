//! Flutter of a modal system: Nastran's PK, PKNL, K and KE methods on generalized matrices.
//!
//! The structure is reduced to `n` modes: generalized mass `M`, damping `B` and stiffness
//! `K` (real `n x n`), and the aerodynamics to `Q_hh(k)` per unit dynamic pressure
//! ([`GafTable`], or any [`Aerodynamics`]), `k = omega b / V` with `b = c_ref / 2`. Time
//! factor `exp(p t)`.
//!
//! **PK** (Nastran's, Hassig's method with `Im Q` as aerodynamic damping):
//! ```text
//!   [ M p^2 + (B - rho b V Q_I(k) / (2 k)) p + (K - rho V^2 Q_R(k) / 2) ] u = 0
//! ```
//! solved as a real `2n` state-space eigenproblem, iterated per root on `k = b Im(p) / V`
//! until `|dk| <= eps` (FLUTTER EPS). Damping `g = 2 Re(p) / Im(p)`, frequency
//! `Im(p) / (2 pi)`. A real root (`Im p = 0`) is accepted at `k = 0` without iteration, as
//! Nastran does; its damping is reported in Nastran's convention `g = 2 b Re(p) / (V ln 2)`
//! (the sign is the stability). Roots are **tracked** across velocities by the modal
//! assurance criterion of their eigenvectors (each branch starts from one natural mode at the
//! first velocity and follows the root whose shape is closest to its previous one), not by
//! sorting frequencies.
//!
//! **K** and **KE** (the V-g method): at each listed `k`, with `q = rho omega^2 b^2 / (2 k^2)`,
//! ```text
//!   K^-1 (M + rho b^2 Q(k) / (2 k^2)) u = lambda u,   lambda = (1 + i g) / omega^2
//! ```
//! so `omega = 1 / sqrt(Re lambda)`, `g = Im lambda / Re lambda`, `V = omega b / k`: the
//! structural damping `g` needed for neutral stability. Branches are tracked across `k` by
//! MAC. KE is the same equations (MSC's KE skips eigenvectors and `B`; here both methods give
//! the same roots).
//!
//! **Crossings**: a branch whose damping goes from `<= 0` to `> 0` between two listed
//! velocities is refined by root-finding on `g(V) = 0` with further solves (bisection with
//! the Illinois false-position step, PK; in `k` for the K methods), not by linear
//! interpolation. The bracket's ends are solved again to the refinement's eps first, and the
//! bracket moved one row where the rows' damping (converged to the sweep's eps) put the sign
//! change on the wrong side of a listed velocity. A refinement that closes on a jump of the
//! tracked damping (the branch passing from one root to another) is flagged
//! ([`Crossing::smooth`]). A crossing of a real (zero-frequency) root is **divergence**, located
//! directly from `det(K - q Q_R(0)) = 0` ([`divergence_pressures`]).

pub mod gaf;
pub mod sensitivity;
pub mod strip;

pub use gaf::{GafTable, Interpolation};

use crate::model::C64;
use nalgebra::{DMatrix, DVector};
use wingdiv_core::error::ErrorClass;

/// What a flutter solution cannot do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlutterError {
    /// Inconsistent or out-of-range input (class `range`).
    #[error("{0}")]
    Input(String),
    /// An eigenproblem that failed (class `singular`).
    #[error("{0}")]
    Eigen(String),
}

impl FlutterError {
    /// The error's class.
    pub fn class(&self) -> ErrorClass {
        match self {
            FlutterError::Input(_) => ErrorClass::Range,
            FlutterError::Eigen(_) => ErrorClass::Singular,
        }
    }
}

/// Generalized aerodynamic forces as a function of the reduced frequency.
pub trait Aerodynamics {
    /// `Q_hh(k)` per unit dynamic pressure.
    fn q(&self, k: f64) -> Result<DMatrix<C64>, FlutterError>;
    /// The smallest `k` at which `Q_I / k` is evaluated (the aerodynamic damping of a root
    /// at `k -> 0`): the smallest positive listed `k`.
    fn k_floor(&self) -> f64;
    /// `dQ_hh/dk` (flutter sensitivities): an error unless the aerodynamics has it.
    fn dq_dk(&self, k: f64) -> Result<DMatrix<C64>, FlutterError> {
        Err(FlutterError::Input(format!(
            "these aerodynamics have no derivative in k (at k = {k}); flutter sensitivities need a k table"
        )))
    }
}

impl Aerodynamics for GafTable {
    fn q(&self, k: f64) -> Result<DMatrix<C64>, FlutterError> {
        Ok(self.at(k))
    }
    fn k_floor(&self) -> f64 {
        self.ks.iter().copied().find(|k| *k > 0.0).unwrap_or(1e-4)
    }
    fn dq_dk(&self, k: f64) -> Result<DMatrix<C64>, FlutterError> {
        Ok(self.dk(k))
    }
}

/// The structure in `n` modes.
#[derive(Debug, Clone)]
pub struct ModalSystem {
    /// Generalized mass.
    pub mass: DMatrix<f64>,
    /// Generalized (viscous) damping.
    pub damping: DMatrix<f64>,
    /// Generalized stiffness.
    pub stiffness: DMatrix<f64>,
    /// Structural damping `g_i` per mode as complex stiffness `K (1 + i g)` (the K methods;
    /// empty: none).
    pub stiffness_damping: Vec<f64>,
}

impl ModalSystem {
    /// Diagonal matrices of natural modes: masses `m_i`, circular frequencies `omega_i`,
    /// no damping.
    pub fn diagonal(masses: &[f64], omegas: &[f64]) -> ModalSystem {
        let n = masses.len();
        ModalSystem {
            mass: DMatrix::from_fn(n, n, |i, j| if i == j { masses[i] } else { 0.0 }),
            damping: DMatrix::zeros(n, n),
            stiffness: DMatrix::from_fn(
                n,
                n,
                |i, j| if i == j { masses[i] * omegas[i] * omegas[i] } else { 0.0 },
            ),
            stiffness_damping: Vec::new(),
        }
    }

    /// Number of modes.
    pub fn n(&self) -> usize {
        self.mass.nrows()
    }

    fn check(&self) -> Result<(), FlutterError> {
        let n = self.n();
        if n == 0 {
            return Err(FlutterError::Input("no modes in the flutter basis".into()));
        }
        if self.mass.shape() != (n, n) || self.damping.shape() != (n, n) || self.stiffness.shape() != (n, n) {
            return Err(FlutterError::Input("generalized matrices of different sizes".into()));
        }
        if self
            .mass
            .iter()
            .chain(self.damping.iter())
            .chain(self.stiffness.iter())
            .any(|v| !v.is_finite())
        {
            return Err(FlutterError::Input(
                "a generalized matrix has a non-finite entry".into(),
            ));
        }
        Ok(())
    }

    /// `M^-1`, the natural circular frequencies and the largest of them (the frequency scale
    /// of "real root").
    fn prepared(&self) -> Result<(DMatrix<f64>, Vec<f64>, f64), FlutterError> {
        let m_inv = self
            .mass
            .clone()
            .try_inverse()
            .ok_or_else(|| FlutterError::Eigen("the generalized mass is singular".into()))?;
        let omegas = self.natural_omegas()?;
        let scale = omegas.iter().copied().fold(0.0, f64::max).max(1e-12);
        Ok((m_inv, omegas, scale))
    }

    /// Natural circular frequencies of `K u = omega^2 M u` (ascending; 0 for a rigid mode).
    pub fn natural_omegas(&self) -> Result<Vec<f64>, FlutterError> {
        let minv = self
            .mass
            .clone()
            .try_inverse()
            .ok_or_else(|| FlutterError::Eigen("the generalized mass is singular".into()))?;
        let a = minv * &self.stiffness;
        let mut w: Vec<f64> = a.complex_eigenvalues().iter().map(|l| l.re.max(0.0).sqrt()).collect();
        w.sort_by(f64::total_cmp);
        Ok(w)
    }
}

/// Options of the PK iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PkOptions {
    /// Convergence on `k` (FLUTTER EPS; Nastran's default 1e-3).
    pub eps: f64,
    /// Iterations per root before it is reported as not converged.
    pub max_iterations: usize,
}

impl Default for PkOptions {
    fn default() -> Self {
        PkOptions {
            eps: 1e-3,
            max_iterations: 60,
        }
    }
}

/// One root of one branch at one flight condition.
#[derive(Debug, Clone)]
pub struct Row {
    /// Velocity (the PK input, or `omega b / k` of the K methods).
    pub velocity: f64,
    /// Density of the condition.
    pub density: f64,
    /// Damping `g` (see the module documentation; Nastran's convention for real roots).
    pub damping: f64,
    /// Frequency (Hz); 0 for a real root.
    pub frequency_hz: f64,
    /// Reduced frequency `k = omega b / V`.
    pub k: f64,
    /// The eigenvalue `p` (1/s) of the PK method; `i omega (1 + i g / 2)`-like for K methods
    /// (`p = omega (g/2 + i)`, the K method's equivalent).
    pub eigenvalue: C64,
    /// Whether the PK iteration met EPS (always for K methods and real roots).
    pub converged: bool,
    /// A real (zero-frequency) root.
    pub real: bool,
    /// The modal eigenvector (largest component 1).
    pub shape: DVector<C64>,
    /// Whether the input asked for the eigenvector (a negative FLFACT velocity, as Nastran).
    pub eigenvector_requested: bool,
}

/// A root followed across the flight conditions, started from one natural mode.
#[derive(Debug, Clone)]
pub struct Branch {
    /// 1-based: the natural mode it starts from (frequency order).
    pub mode: usize,
    /// Its rows, in the order of the conditions.
    pub rows: Vec<Row>,
}

/// A change of stability along a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// `flutter` or `divergence`.
    pub kind: CrossingKind,
    /// The branch's mode.
    pub mode: usize,
    /// Velocity of `g = 0`.
    pub velocity: f64,
    /// Frequency there (Hz; 0 for divergence).
    pub frequency_hz: f64,
    /// Reduced frequency there.
    pub k: f64,
    /// Dynamic pressure there.
    pub dynamic_pressure: f64,
    /// The modal eigenvector there (largest component 1): the flutter mode, or for
    /// divergence the real null vector of `K - q Re Q(0)`.
    pub shape: DVector<C64>,
    /// Whether the refinement met `g = 0` (`false`: the bracket closed on a jump of the
    /// tracked damping, where the branch passes from one root to another: the crossing is
    /// that velocity, and it has no derivative).
    pub smooth: bool,
}

impl Crossing {
    /// The flutter crossing of branch `mode` at the root `r` (density `rho`).
    fn flutter(mode: usize, r: &Row, rho: f64) -> Crossing {
        Crossing {
            kind: CrossingKind::Flutter,
            mode,
            velocity: r.velocity,
            frequency_hz: r.frequency_hz,
            k: r.k,
            dynamic_pressure: 0.5 * rho * r.velocity * r.velocity,
            shape: r.shape.clone(),
            smooth: true,
        }
    }
}

/// The real null vector of `K - q Re Q(0)` (the divergence mode in modal coordinates), from
/// the SVD's smallest singular value; largest component 1.
fn divergence_shape(sys: &ModalSystem, aero: &dyn Aerodynamics, q: f64) -> Result<DVector<C64>, FlutterError> {
    let q0 = aero.q(0.0)?.map(|z| z.re);
    let a = &sys.stiffness - q0 * q;
    let svd = a.svd(false, true);
    let v_t = svd
        .v_t
        .ok_or_else(|| FlutterError::Eigen("divergence mode: the SVD gave no vectors".into()))?;
    let (imin, _) = svd
        .singular_values
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |b, (i, s)| if *s < b.1 { (i, *s) } else { b });
    Ok(normalise(v_t.row(imin).transpose().map(C64::from)))
}

/// The kind of a crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossingKind {
    /// An oscillatory root goes unstable.
    Flutter,
    /// A real root goes unstable (static divergence).
    Divergence,
}

impl CrossingKind {
    /// `flutter` or `divergence`.
    pub fn name(self) -> &'static str {
        match self {
            CrossingKind::Flutter => "flutter",
            CrossingKind::Divergence => "divergence",
        }
    }
}

/// `|x^H y|^2 / (|x|^2 |y|^2)`.
pub fn mac(x: &DVector<C64>, y: &DVector<C64>) -> f64 {
    let xy = x.dotc(y).norm_sqr();
    let d = x.norm_squared() * y.norm_squared();
    if d > 0.0 { xy / d } else { 0.0 }
}

fn normalise(mut x: DVector<C64>) -> DVector<C64> {
    let big = x
        .iter()
        .copied()
        .fold(C64::new(0.0, 0.0), |a, b| if b.norm() > a.norm() { b } else { a });
    if big.norm() > 0.0 {
        x /= big;
    }
    x
}

/// Eigenvalues and modal eigenvectors of a real `2n` state matrix `[0 I; -M^-1 Ke  -M^-1 Be]`.
fn state_eigen(
    m_inv: &DMatrix<f64>,
    ke: &DMatrix<f64>,
    be: &DMatrix<f64>,
) -> Result<Vec<(C64, DVector<C64>)>, FlutterError> {
    let n = ke.nrows();
    let a21 = -(m_inv * ke);
    let a22 = -(m_inv * be);
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => a21[(i - n, j)],
        (false, false) => a22[(i - n, j - n)],
    });
    let e = a
        .eigen()
        .map_err(|e| FlutterError::Eigen(format!("the PK state matrix has no eigendecomposition: {e:?}")))?;
    let (s, u) = (e.S(), e.U());
    let values = s.column_vector();
    Ok((0..2 * n)
        .map(|c| {
            let p = values[c];
            let x = DVector::from_fn(n, |i, _| u[(i, c)]);
            (C64::new(p.re, p.im), normalise(x))
        })
        .filter(|(p, _)| p.re.is_finite() && p.im.is_finite())
        .collect())
}

/// Whether `p` is a real root (relative to the system's frequency scale `scale`).
fn is_real(p: C64, scale: f64) -> bool {
    p.im.abs() <= 1e-9 * scale.max(p.norm())
}

/// A flight condition of the PK method.
#[derive(Debug, Clone, Copy)]
struct Condition {
    rho: f64,
    v: f64,
    b: f64,
}

/// The PK root of one branch at `c`, started from `(k0, reference shape)`.
fn pk_root(
    sys: &ModalSystem,
    m_inv: &DMatrix<f64>,
    aero: &dyn Aerodynamics,
    c: Condition,
    k0: f64,
    reference: &DVector<C64>,
    scale: f64,
    o: &PkOptions,
) -> Result<Row, FlutterError> {
    let qd = 0.5 * c.rho * c.v * c.v;
    let mut k = k0.max(0.0);
    let mut x_ref = reference.clone();
    let floor = aero.k_floor();
    for it in 0..o.max_iterations.max(1) {
        let q = aero.q(k)?;
        let keff = &sys.stiffness - q.map(|v| v.re) * qd;
        let kd = k.max(floor);
        let beff = &sys.damping - q.map(|v| v.im) * (c.rho * c.b * c.v / (2.0 * kd));
        let roots = state_eigen(m_inv, &keff, &beff)?;
        let best = roots
            .into_iter()
            .filter(|(p, _)| p.im >= -1e-9 * scale.max(p.norm()))
            .map(|(p, x)| (mac(&x, &x_ref), p, x))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .ok_or_else(|| FlutterError::Eigen(format!("no root at V = {}", c.v)))?;
        let (_, p, x) = best;
        let real = is_real(p, scale);
        let k_new = if real { 0.0 } else { c.b * p.im / c.v };
        let done = real || (k_new - k).abs() <= o.eps;
        if done || it + 1 == o.max_iterations.max(1) {
            let damping = if real {
                2.0 * c.b * p.re / (c.v * std::f64::consts::LN_2)
            } else {
                2.0 * p.re / p.im
            };
            return Ok(Row {
                velocity: c.v,
                density: c.rho,
                damping,
                frequency_hz: if real { 0.0 } else { p.im / (2.0 * std::f64::consts::PI) },
                k: k_new,
                eigenvalue: if real { C64::new(p.re, 0.0) } else { p },
                converged: done,
                real,
                shape: x,
                eigenvector_requested: false,
            });
        }
        k = k_new;
        x_ref = x;
    }
    Err(FlutterError::Eigen("PK iteration ended without a root".into()))
}

/// The PK method at one density over `velocities` (their magnitudes; a negative velocity
/// asks for the eigenvector, as Nastran: [`Row::eigenvector_requested`]): one branch per
/// mode, tracked by MAC.
pub fn pk(
    sys: &ModalSystem,
    aero: &dyn Aerodynamics,
    rho: f64,
    velocities: &[f64],
    b: f64,
    o: &PkOptions,
) -> Result<Vec<Branch>, FlutterError> {
    let pairs: Vec<(f64, f64)> = velocities.iter().map(|&v| (rho, v)).collect();
    pk_pairs(sys, aero, &pairs, b, o)
}

/// The PK method over `(density, velocity)` pairs in order (PKNL: density and velocity
/// paired, no looping; PK is [`pk`]).
pub fn pk_pairs(
    sys: &ModalSystem,
    aero: &dyn Aerodynamics,
    conditions: &[(f64, f64)],
    b: f64,
    o: &PkOptions,
) -> Result<Vec<Branch>, FlutterError> {
    sys.check()?;
    check_conditions(conditions, b)?;
    let n = sys.n();
    let (m_inv, omegas, scale) = sys.prepared()?;
    // Start shapes: the natural modes in the modal coordinates (e_i for a diagonal system).
    let starts = natural_shapes(sys, &m_inv)?;
    let mut branches: Vec<Branch> = (0..n)
        .map(|i| Branch {
            mode: i + 1,
            rows: Vec::new(),
        })
        .collect();
    for (ci, &(rho, v)) in conditions.iter().enumerate() {
        let requested = v < 0.0;
        let v = v.abs();
        let c = Condition { rho, v, b };
        for (bi, br) in branches.iter_mut().enumerate() {
            let (k0, x0) = match br.rows.last() {
                Some(r) if ci > 0 => {
                    let k = if r.real { 0.0 } else { r.k * r.velocity / v };
                    (k, r.shape.clone())
                }
                _ => (omegas[bi] * b / v, starts[bi].clone()),
            };
            let mut row = pk_root(sys, &m_inv, aero, c, k0, &x0, scale, o)?;
            row.eigenvector_requested = requested;
            br.rows.push(row);
        }
    }
    Ok(branches)
}

fn check_conditions(conditions: &[(f64, f64)], b: f64) -> Result<(), FlutterError> {
    if !(b.is_finite() && b > 0.0) {
        return Err(FlutterError::Input(format!(
            "reference semichord b = {b} must be > 0 (AERO REFC / 2)"
        )));
    }
    for &(rho, v) in conditions {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(FlutterError::Input(format!("density {rho} must be > 0")));
        }
        if !(v.is_finite() && v != 0.0) {
            return Err(FlutterError::Input(format!("velocity {v} must be finite and not 0")));
        }
    }
    Ok(())
}

/// Natural mode shapes in the modal coordinates, ascending frequency.
fn natural_shapes(sys: &ModalSystem, m_inv: &DMatrix<f64>) -> Result<Vec<DVector<C64>>, FlutterError> {
    let n = sys.n();
    let a = m_inv * &sys.stiffness;
    let fa = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let e = fa
        .eigen()
        .map_err(|e| FlutterError::Eigen(format!("natural modes of the generalized matrices: {e:?}")))?;
    let (s, u) = (e.S(), e.U());
    let vals = s.column_vector();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| vals[i].re.total_cmp(&vals[j].re));
    Ok(order
        .into_iter()
        .map(|c| normalise(DVector::from_fn(n, |i, _| C64::new(u[(i, c)].re, u[(i, c)].im))))
        .collect())
}

/// The K (and KE) method at one density over the reduced frequencies `ks` (in order):
/// one branch per root, tracked across `k` by MAC.
pub fn k_method(
    sys: &ModalSystem,
    aero: &dyn Aerodynamics,
    rho: f64,
    ks: &[f64],
    b: f64,
) -> Result<Vec<Branch>, FlutterError> {
    sys.check()?;
    check_conditions(&[(rho, 1.0)], b)?;
    if let Some(k) = ks.iter().find(|k| !(k.is_finite() && **k > 0.0)) {
        return Err(FlutterError::Input(format!(
            "the K method needs reduced frequencies > 0 (FLFACT), got {k}"
        )));
    }
    let n = sys.n();
    let mut branches: Vec<Branch> = (0..n)
        .map(|i| Branch {
            mode: i + 1,
            rows: Vec::new(),
        })
        .collect();
    for &k in ks {
        let mut roots = k_roots(sys, aero, rho, k, b)?;
        if branches[0].rows.is_empty() {
            roots.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
            for (br, r) in branches.iter_mut().zip(roots) {
                br.rows.push(r);
            }
            continue;
        }
        // greedy assignment by MAC with each branch's previous shape
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (bi, br) in branches.iter().enumerate() {
            if let Some(last) = br.rows.last() {
                for (ri, r) in roots.iter().enumerate() {
                    pairs.push((mac(&last.shape, &r.shape), bi, ri));
                }
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut used_b = vec![false; n];
        let mut used_r = vec![false; roots.len()];
        let mut pick: Vec<Option<usize>> = vec![None; n];
        for (_, bi, ri) in pairs {
            if !used_b[bi] && !used_r[ri] {
                used_b[bi] = true;
                used_r[ri] = true;
                pick[bi] = Some(ri);
            }
        }
        for (bi, ri) in pick.into_iter().enumerate() {
            if let Some(ri) = ri {
                branches[bi].rows.push(roots[ri].clone());
            }
        }
    }
    Ok(branches)
}

/// The roots of the K-method eigenproblem at `k` (those with `Re lambda > 0`).
fn k_roots(sys: &ModalSystem, aero: &dyn Aerodynamics, rho: f64, k: f64, b: f64) -> Result<Vec<Row>, FlutterError> {
    let n = sys.n();
    let mut kc = sys.stiffness.map(C64::from);
    if !sys.stiffness_damping.is_empty() {
        if sys.stiffness_damping.len() != n {
            return Err(FlutterError::Input("one structural damping value per mode".into()));
        }
        for (i, g) in sys.stiffness_damping.iter().enumerate() {
            kc.row_mut(i).iter_mut().for_each(|v| *v *= C64::new(1.0, *g));
        }
    }
    let kinv = kc.try_inverse().ok_or_else(|| {
        FlutterError::Eigen("the K method needs a nonsingular generalized stiffness (no rigid modes)".into())
    })?;
    let q = aero.q(k)?;
    let factor = rho * b * b / (2.0 * k * k);
    let mk = sys.mass.map(C64::from) + q * C64::new(factor, 0.0);
    let a = kinv * mk;
    let fa = faer::Mat::<faer::c64>::from_fn(n, n, |i, j| faer::c64::new(a[(i, j)].re, a[(i, j)].im));
    let e = fa.eigen().map_err(|e| {
        FlutterError::Eigen(format!(
            "the K-method matrix at k = {k} has no eigendecomposition: {e:?}"
        ))
    })?;
    let (s, u) = (e.S(), e.U());
    let vals = s.column_vector();
    Ok((0..n)
        .filter_map(|c| {
            let l = vals[c];
            if !(l.re > 0.0 && l.re.is_finite() && l.im.is_finite()) {
                return None;
            }
            let omega = 1.0 / l.re.sqrt();
            let g = l.im / l.re;
            let v = omega * b / k;
            Some(Row {
                velocity: v,
                density: rho,
                damping: g,
                frequency_hz: omega / (2.0 * std::f64::consts::PI),
                k,
                eigenvalue: C64::new(0.5 * g * omega, omega),
                converged: true,
                real: false,
                shape: normalise(DVector::from_fn(n, |i, _| C64::new(u[(i, c)].re, u[(i, c)].im))),
                eigenvector_requested: false,
            })
        })
        .collect())
}

/// Dynamic pressures of static divergence, `det(K - q Re Q(0)) = 0`, real and positive,
/// ascending.
pub fn divergence_pressures(sys: &ModalSystem, aero: &dyn Aerodynamics) -> Result<Vec<f64>, FlutterError> {
    let q0 = aero.q(0.0)?.map(|v| v.re);
    let kinv = sys
        .stiffness
        .clone()
        .try_inverse()
        .ok_or_else(|| FlutterError::Eigen("divergence needs a nonsingular generalized stiffness".into()))?;
    // K x = q Q x  =>  K^-1 Q x = (1/q) x
    let a = kinv * q0;
    let mut qs: Vec<f64> = a
        .complex_eigenvalues()
        .iter()
        .filter(|m| m.re > 0.0 && m.im.abs() <= 1e-9 * m.norm())
        .map(|m| 1.0 / m.re)
        .collect();
    qs.sort_by(f64::total_cmp);
    Ok(qs)
}

/// Damping at or below which a row is neutral, not unstable: a mode with no aerodynamic
/// coupling (an in-plane mode of a wing box, whose motion has no normal component on the
/// boxes) keeps `g` at round-off, about 1e-14, changing sign from row to row; those sign
/// changes are not crossings. A physical instability passes 1e-8 at once.
pub const G_NEUTRAL: f64 = 1e-8;

/// The crossings of the PK branches (see the module documentation), lowest velocity first.
pub fn pk_crossings(
    sys: &ModalSystem,
    aero: &dyn Aerodynamics,
    branches: &[Branch],
    b: f64,
    o: &PkOptions,
) -> Result<Vec<Crossing>, FlutterError> {
    let (m_inv, _, scale) = sys.prepared()?;
    let divergence = divergence_pressures(sys, aero)?;
    let mut out = Vec::new();
    for br in branches {
        let rows = &br.rows;
        for i in 0..rows.len().saturating_sub(1) {
            let (a, z) = (&rows[i], &rows[i + 1]);
            if !(a.converged && z.converged && a.damping <= 0.0 && z.damping > G_NEUTRAL) || a.density != z.density {
                continue;
            }
            let rho = a.density;
            if z.real {
                // a real root goes unstable: static divergence, found below from the
                // determinant for every branch at once (the tracked real root may be the
                // stable one of a pair that split)
                continue;
            }
            if a.real {
                continue;
            }
            // A PK solve at v to the refinement's eps, started from row `from`.
            let solve_from = |from: &Row, v: f64| -> Result<Row, FlutterError> {
                pk_root(
                    sys,
                    &m_inv,
                    aero,
                    Condition { rho, v, b },
                    from.k * from.velocity / v,
                    &from.shape,
                    scale,
                    &PkOptions {
                        eps: o.eps.min(1e-9),
                        ..*o
                    },
                )
            };
            // The rows' damping carries the sweep's eps in k: a zero within that noise of a
            // listed velocity may lie on the other side of the row. The bracket's ends are
            // solved again to the refinement's eps, and the bracket moved one row where the
            // signs say the zero is beyond it.
            let usable = |r: &Row| r.converged && !r.real && r.density == rho;
            let ta = solve_from(a, a.velocity)?;
            let (from, (va0, ga0), (vb0, gb0)) = if ta.real {
                (a, (a.velocity, a.damping), (z.velocity, z.damping))
            } else if ta.damping > 0.0 {
                match i.checked_sub(1).map(|j| &rows[j]).filter(|p| usable(p)) {
                    Some(p) => {
                        let tp = solve_from(p, p.velocity)?;
                        if !tp.real && tp.damping <= 0.0 {
                            (p, (p.velocity, tp.damping), (a.velocity, ta.damping))
                        } else {
                            (a, (a.velocity, a.damping), (z.velocity, z.damping))
                        }
                    }
                    None => (a, (a.velocity, a.damping), (z.velocity, z.damping)),
                }
            } else {
                let tz = solve_from(a, z.velocity)?;
                if !tz.real && tz.damping > 0.0 {
                    (a, (a.velocity, ta.damping), (z.velocity, tz.damping))
                } else {
                    match rows.get(i + 2).filter(|n| usable(n)) {
                        Some(n) if !tz.real => {
                            let tn = solve_from(z, n.velocity)?;
                            if !tn.real && tn.damping > 0.0 {
                                (z, (z.velocity, tz.damping), (n.velocity, tn.damping))
                            } else {
                                (a, (a.velocity, a.damping), (z.velocity, z.damping))
                            }
                        }
                        _ => (a, (a.velocity, a.damping), (z.velocity, z.damping)),
                    }
                }
            };
            // Illinois false position on g(V) in the bracket, each g a PK solve started from
            // its lower row.
            let solve = |v: f64| solve_from(from, v);
            let (mut va, mut ga) = (va0, ga0);
            let (mut vb, mut gb) = (vb0, gb0);
            let mut best: Option<Row> = None;
            let mut side = 0;
            let mut met = false;
            for _ in 0..80 {
                let mut v = vb - gb * (vb - va) / (gb - ga);
                if !(v > va.min(vb) && v < va.max(vb)) {
                    v = 0.5 * (va + vb);
                }
                let r = solve(v)?;
                if r.real {
                    break;
                }
                let g = r.damping;
                // a smooth zero leaves g at the PK iteration's noise (eps 1e-9 in k: ~1e-9);
                // a jump between roots leaves the jump's size as the bracket closes
                met = g.abs() <= 1e-6;
                let done = g.abs() <= 1e-12 || (vb - va).abs() <= 1e-10 * v;
                best = Some(r);
                if done {
                    break;
                }
                if (g > 0.0) == (gb > 0.0) {
                    vb = v;
                    gb = g;
                    if side == 1 {
                        ga *= 0.5;
                    }
                    side = 1;
                } else {
                    va = v;
                    ga = g;
                    if side == -1 {
                        gb *= 0.5;
                    }
                    side = -1;
                }
            }
            if let Some(r) = best {
                let mut x = Crossing::flutter(br.mode, &r, rho);
                x.smooth = met;
                out.push(x);
            }
        }
    }
    // Divergence: every root of det(K - q Re Q(0)) = 0 whose velocity lies in the listed range
    // of a density, credited to the branch that is a real root just beyond it (else the first
    // branch real anywhere, else branch 1).
    let mut densities: Vec<f64> = Vec::new();
    for r in branches.iter().flat_map(|b| b.rows.iter()) {
        if !densities.contains(&r.density) {
            densities.push(r.density);
        }
    }
    for rho in densities {
        let vs: Vec<f64> = branches
            .iter()
            .flat_map(|b| b.rows.iter())
            .filter(|r| r.density == rho)
            .map(|r| r.velocity)
            .collect();
        let (lo, hi) = vs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| (a.0.min(*v), a.1.max(*v)));
        for &q in &divergence {
            let v = (2.0 * q / rho).sqrt();
            if !(v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9)) {
                continue;
            }
            let beyond = |b: &Branch| {
                b.rows
                    .iter()
                    .filter(|r| r.density == rho && r.velocity >= v)
                    .min_by(|x, y| x.velocity.total_cmp(&y.velocity))
                    .is_some_and(|r| r.real)
            };
            let mode = branches
                .iter()
                .find(|b| beyond(b))
                .or_else(|| branches.iter().find(|b| b.rows.iter().any(|r| r.real)))
                .map_or(1, |b| b.mode);
            out.push(Crossing {
                kind: CrossingKind::Divergence,
                mode,
                velocity: v,
                frequency_hz: 0.0,
                k: 0.0,
                dynamic_pressure: q,
                shape: divergence_shape(sys, aero, q)?,
                smooth: true,
            });
        }
    }
    out.sort_by(|a, b| a.velocity.total_cmp(&b.velocity));
    Ok(out)
}

/// The crossings of K-method branches: `g(k) = 0` refined by bisection in `k` between the
/// two listed values (the root followed by MAC), lowest velocity first.
pub fn k_crossings(
    sys: &ModalSystem,
    aero: &dyn Aerodynamics,
    branches: &[Branch],
    b: f64,
) -> Result<Vec<Crossing>, FlutterError> {
    let mut out = Vec::new();
    for br in branches {
        for w in br.rows.windows(2) {
            let (a, z) = (&w[0], &w[1]);
            // stable -> unstable as the velocity rises
            let (lo, hi) = if a.velocity <= z.velocity { (a, z) } else { (z, a) };
            if !(lo.damping <= 0.0 && hi.damping > G_NEUTRAL) {
                continue;
            }
            let rho = lo.density;
            let (mut ka, mut kb) = (lo.k, hi.k);
            let mut shape = lo.shape.clone();
            let mut last = lo.clone();
            for _ in 0..60 {
                let km = 0.5 * (ka + kb);
                let roots = k_roots(sys, aero, rho, km, b)?;
                let Some(r) = roots
                    .into_iter()
                    .max_by(|x, y| mac(&x.shape, &shape).total_cmp(&mac(&y.shape, &shape)))
                else {
                    break;
                };
                if r.damping > 0.0 {
                    kb = km;
                } else {
                    ka = km;
                }
                shape = r.shape.clone();
                last = r;
                if (kb - ka).abs() <= 1e-12 * km {
                    break;
                }
            }
            out.push(Crossing::flutter(br.mode, &last, rho));
        }
    }
    out.sort_by(|a, b| a.velocity.total_cmp(&b.velocity));
    Ok(out)
}

#[cfg(test)]
mod tests;
