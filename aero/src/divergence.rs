//! The static aeroelastic eigenproblem and response on the aerodynamic boxes.
//!
//! With `D` the box normal displacements and `G` the box angles of attack as linear maps of
//! the structural displacements (a spline), box forces `f = q Q alpha` (Q: forces per unit
//! dynamic pressure per radian) load the structure with `D^T f` (virtual work), and the
//! structure answers with `u = C D^T f`. The box angles then satisfy
//!
//! ```text
//!   alpha = alpha_rigid + q M alpha,   M = (G C D^T) Q   (n_box x n_box)
//! ```
//!
//! Divergence is `q M x = x`: every eigenvalue `lambda` of `M` gives a root `q = 1/lambda`;
//! the real positive ones are divergence dynamic pressures. `G C D^T` is formed column by
//! column from one sparse factorisation (blocked multi-right-hand-side solves); the
//! eigenvalues come from a dense eigendecomposition of the small box matrix. This is the
//! reduced problem on the aero set; it has the same roots as Nastran's `[K - q Q_s] u = 0`
//! on the structure (`Q_s = D^T Q G`), since both say `K u = q D^T Q G u`.
//!
//! Large lattices: above [`DENSE_MAX_BOXES`] boxes ([`EigenMethod::Auto`]) the few roots of
//! smallest |q| come from the Krylov-Schur iteration of [`crate::eigen`] on `M` applied as
//! `G C D^T (Q x)` (two dense products, `M` never formed), and [`MatrixFreeSystem`] applies
//! `M` with no dense box matrix at all: `Q x` by the influence matrix' LU, `C D^T f` by one
//! sparse solve, `G u` by the spline rows.
//!
//! Residual check (issue 8): every root carries its residual and [`Root::converged`]
//! (`|M x - lambda x| <=` [`ROOT_RESIDUAL_LIMIT`] `|M| |x|`); a root that fails it is kept,
//! flagged, with a warning ([`Roots::warnings`]), and is never the divergence root.

use crate::eigen::{Eigenpair, KrylovOptions, KrylovResult, LinearOperator, largest_eigenvalues};
use crate::error::AeroError;
use crate::geometry::Lattice;
use faer::Mat;
use nalgebra::{DMatrix, DVector};
use wingdiv_core::Structure;

/// Above this many boxes [`EigenMethod::Auto`] uses the iterative solver (a dense
/// eigendecomposition of 1,000 boxes takes about a second; its cost grows as n^3).
pub const DENSE_MAX_BOXES: usize = 1000;

/// The largest residual of a root reported as converged, relative to the operator norm: a
/// root `q = 1/lambda` with eigenvector `x` is converged when
/// `|M x - lambda x| <= ROOT_RESIDUAL_LIMIT |M| |x|` ([`Root::operator_residual`]). `|M|` is
/// the Frobenius norm of `M` on the dense path and, on the Krylov path, the largest `|M v|`
/// over the unit basis vectors (a lower bound of the 2-norm, so the test is not looser than
/// with the true norm). A backward-stable dense solution sits near `n eps`; the Krylov
/// iteration stops at [`KrylovOptions::tol`] relative to `|lambda| <= |M|`. A root that fails
/// the test is kept in [`Roots`], flagged, and never taken as the divergence root.
pub const ROOT_RESIDUAL_LIMIT: f64 = crate::eigen::DEFAULT_RESIDUAL_LIMIT;

/// `|M x - lambda x| / (|M| |x|)` from the root residual `|q M x - x| / |x|` (`|q lambda| = 1`).
fn operator_residual(residual: f64, lambda_abs: f64, operator_norm: f64) -> f64 {
    if operator_norm > 0.0 && operator_norm.is_finite() {
        residual * lambda_abs / operator_norm
    } else {
        f64::INFINITY
    }
}

/// Whether a relative operator residual passes [`ROOT_RESIDUAL_LIMIT`].
pub fn passes_residual_check(operator_residual: f64) -> bool {
    operator_residual.is_finite() && operator_residual <= ROOT_RESIDUAL_LIMIT
}

/// How the roots of the reduced problem are found.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum EigenMethod {
    /// Dense up to [`DENSE_MAX_BOXES`] boxes, Krylov above.
    #[default]
    Auto,
    /// Dense eigendecomposition: every root.
    Dense,
    /// Krylov-Schur: the roots of smallest |q| (see [`KrylovOptions`]), at least one
    /// divergence root when one lies among the `max_nev` of smallest |q|.
    Krylov(KrylovOptions),
}

impl EigenMethod {
    /// The method a name selects: `auto`, `dense` or `krylov` (the CLI's `WINGDIV_EIGEN`);
    /// `None` for another name.
    pub fn from_name(name: &str) -> Option<EigenMethod> {
        match name {
            "auto" => Some(EigenMethod::Auto),
            "dense" => Some(EigenMethod::Dense),
            "krylov" => Some(EigenMethod::Krylov(KrylovOptions::default())),
            _ => None,
        }
    }

    /// The method used for `n` boxes (`Auto` resolved).
    pub fn resolve(&self, n: usize) -> EigenMethod {
        match self {
            EigenMethod::Auto if n > DENSE_MAX_BOXES => EigenMethod::Krylov(KrylovOptions::default()),
            EigenMethod::Auto => EigenMethod::Dense,
            m => m.clone(),
        }
    }
}

/// Roots from eigenpairs of `M` (`q = 1 / lambda`), sorted as [`Roots`]; `operator_norm` is
/// the `|M|` of the residual check ([`ROOT_RESIDUAL_LIMIT`]), e.g. [`KrylovResult::operator_norm`].
/// A pair that fails the check (or that [`Eigenpair::converged`] flags) is kept, flagged.
pub fn roots_from_pairs(pairs: &[Eigenpair], operator_norm: f64) -> Roots {
    let mut roots: Vec<Root> = pairs
        .iter()
        .filter(|p| p.re.hypot(p.im) > 0.0)
        .map(|p| {
            let d = p.re * p.re + p.im * p.im;
            let real = p.im.abs() <= 1e-9 * d.sqrt();
            let (q, qi) = (p.re / d, -p.im / d);
            let n = p.vector_re.len();
            let (mut imax, mut vmax) = (0, 0.0);
            for i in 0..n {
                let a = p.vector_re[i].hypot(p.vector_im[i]);
                if a > vmax {
                    vmax = a;
                    imax = i;
                }
            }
            let (pr, pi) = (p.vector_re[imax], p.vector_im[imax]);
            let mode = (0..n)
                .map(|i| (p.vector_re[i] * pr + p.vector_im[i] * pi) / (pr * pr + pi * pi))
                .collect();
            Root {
                q,
                imag: if real { 0.0 } else { qi },
                kind: if !real {
                    RootKind::Complex
                } else if q > 0.0 {
                    RootKind::Divergence
                } else {
                    RootKind::Negative
                },
                mode,
                // |q M x - x| / |x| = |q| |M x - lambda x| / |x| and |q| |lambda| = 1.
                residual: p.residual,
                operator_residual: operator_residual(p.residual, p.re.hypot(p.im), operator_norm),
                converged: p.converged
                    && passes_residual_check(operator_residual(p.residual, p.re.hypot(p.im), operator_norm)),
            }
        })
        .collect();
    sort_roots(&mut roots);
    Roots { roots }
}

fn sort_roots(roots: &mut [Root]) {
    roots.sort_by(|a, b| {
        let rank = |r: &Root| match r.kind {
            RootKind::Divergence => 0,
            RootKind::Negative => 1,
            RootKind::Complex => 2,
        };
        rank(a)
            .cmp(&rank(b))
            .then((a.q * a.q + a.imag * a.imag).total_cmp(&(b.q * b.q + b.imag * b.imag)))
    });
}

/// `M x = (G C D^T) (Q x)` as two dense products.
struct Product<'a>(&'a AeroelasticSystem);

impl LinearOperator for Product<'_> {
    fn n(&self) -> usize {
        self.0.q_matrix.nrows()
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) -> Result<(), AeroError> {
        let f = &self.0.q_matrix * DVector::from_column_slice(x);
        let a = &*self.0.angles_per_force * f;
        y.copy_from_slice(a.as_slice());
        Ok(())
    }
}

/// What kind of root (`wingdiv_core::results::RootKind`, shared with the study results).
pub use wingdiv_core::results::RootKind;

/// One root of the divergence eigenproblem.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    /// Dynamic pressure (real part for complex roots), in the model's pressure unit.
    pub q: f64,
    /// Imaginary part of q (0 for real roots).
    pub imag: f64,
    /// Kind.
    pub kind: RootKind,
    /// The box angles of the mode (real part), normalised to a largest entry of +1.
    pub mode: Vec<f64>,
    /// Eigen residual `|q M x - x| / |x|` (equal to `|M x - lambda x| / (|lambda| |x|)`).
    pub residual: f64,
    /// The residual relative to the operator norm, `|M x - lambda x| / (|M| |x|)`.
    pub operator_residual: f64,
    /// Whether the root passes its residual check (`operator_residual <=`
    /// [`ROOT_RESIDUAL_LIMIT`]): a root that fails it is kept, flagged here, and is never the
    /// divergence root ([`Roots::q_divergence`]).
    pub converged: bool,
}

/// All roots, sorted: divergence roots by increasing q, then negative roots by increasing
/// |q|, then complex roots by increasing |q|.
#[derive(Debug, Clone, PartialEq)]
pub struct Roots {
    /// The roots.
    pub roots: Vec<Root>,
}

impl Roots {
    /// The lowest converged divergence dynamic pressure, or `None`: the wing does not diverge
    /// (or no divergence root passed its residual check: see [`Roots::flagged`]).
    pub fn q_divergence(&self) -> Option<f64> {
        self.divergence().next().map(|r| r.q)
    }

    /// The converged divergence roots only, lowest first.
    pub fn divergence(&self) -> impl Iterator<Item = &Root> {
        self.roots
            .iter()
            .filter(|r| r.kind == RootKind::Divergence && r.converged)
    }

    /// The roots that failed their residual check (kept, never reported as converged).
    pub fn flagged(&self) -> impl Iterator<Item = &Root> {
        self.roots.iter().filter(|r| !r.converged)
    }

    /// One warning per flagged root (empty when every root converged).
    pub fn warnings(&self) -> Vec<String> {
        self.flagged()
            .map(|r| {
                format!(
                    "the {} root q = {:.7e}{} did not converge: residual |M x - lambda x| / (|M| |x|) = {:.1e} \
                     exceeds {ROOT_RESIDUAL_LIMIT:.0e}; it is reported flagged, not as a divergence root",
                    match r.kind {
                        RootKind::Divergence => "divergence",
                        RootKind::Negative => "negative",
                        RootKind::Complex => "complex",
                    },
                    r.q,
                    if r.imag != 0.0 {
                        format!(" {:+.3e} i", r.imag)
                    } else {
                        String::new()
                    },
                    r.operator_residual
                )
            })
            .collect()
    }
}

/// The thesis' power iteration on `M`, with its convergence trace.
#[derive(Debug, Clone, PartialEq)]
pub struct PowerIteration {
    /// The normalising factor at each iteration (it tends to the dominant eigenvalue of M,
    /// i.e. 1/q of the root of smallest |q|).
    pub trace: Vec<f64>,
    /// Whether successive factors agreed to the tolerance.
    pub converged: bool,
    /// `1 / factor` at the last iteration.
    pub q: f64,
    /// The last iterate (normalised by its last entry, as the thesis does).
    pub mode: Vec<f64>,
}

/// The static aeroelastic response at one dynamic pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Box angles (rigid plus elastic).
    pub alpha: Vec<f64>,
    /// Box forces.
    pub forces: Vec<f64>,
    /// Flexible over rigid total lift.
    pub effectiveness: f64,
}

/// Structure, spline and aerodynamics joined on the box set.
#[derive(Debug, Clone)]
pub struct AeroelasticSystem {
    /// `G C D^T`: box angles per unit box normal force. Shared: every case of a structure
    /// and spline uses the same matrix with its own force matrix.
    pub angles_per_force: std::sync::Arc<DMatrix<f64>>,
    /// `Q`: box forces per unit dynamic pressure per radian.
    pub q_matrix: DMatrix<f64>,
}

/// Sparse rows over g-set DOFs.
pub type Rows = [Vec<(usize, f64)>];

/// The adjoint of one real divergence root, for its sensitivities: with `M = A Q`,
/// `A = S_alpha K^-1 S_d^T` (`G C D^T`), the root `q` (eigenvalue `lambda = 1/q` of `M`), its
/// right eigenvector `x` and left eigenvector `y` (`M^T y = lambda y`),
///
/// ```text
///   d lambda = y^T dM x / (y^T x),   dM = -S_alpha K^-1 dK K^-1 S_d^T Q
///   dq/dp    = -q^2 d lambda/dp = q^2 (a^T dK/dp b) / (y^T x)
///   a = K^-1 S_alpha^T y,   b = K^-1 S_d^T Q x                     (two solves on the factor)
/// ```
/// so the derivative of the root with respect to any structural parameter is one bilinear
/// form of `dK/dp` (element by element, nothing assembled) per parameter.
#[derive(Debug, Clone)]
pub struct RootAdjoint {
    /// The root (model pressure).
    pub q: f64,
    /// `K^-1 S_alpha^T y` (f-set).
    pub a: Vec<f64>,
    /// `K^-1 S_d^T Q x` (f-set).
    pub b: Vec<f64>,
    /// `y^T x`.
    pub yx: f64,
    /// `|M^T y - lambda y| / (|M| |y|)`: the left eigenvector's residual.
    pub left_residual: f64,
}

impl RootAdjoint {
    /// `dq/dp` from the bilinear form `a^T (dK/dp) b`.
    pub fn dq(&self, form: f64) -> f64 {
        self.q * self.q * form / self.yx
    }
}

/// The root's multiplicity check: the nearest other root (real or complex, in `lambda = 1/q`)
/// relative to `|lambda|`; below `tol` the root is repeated or coalescing and has no
/// derivative.
pub fn root_separation(roots: &Roots, q: f64) -> f64 {
    let lam = 1.0 / q;
    roots
        .roots
        .iter()
        .filter(|r| r.q != q || r.imag != 0.0)
        .map(|r| {
            // lambda of the complex root q + i qi: 1 / (q + i qi)
            let d = r.q * r.q + r.imag * r.imag;
            let (lr, li) = (r.q / d, -r.imag / d);
            ((lr - lam).powi(2) + li * li).sqrt() / lam.abs()
        })
        .fold(f64::INFINITY, f64::min)
}

impl AeroelasticSystem {
    /// Join a structure (constraints applied, stiffness factored), the spline rows (`d`:
    /// normal displacement of each box's force point, `alpha`: its angle of attack, both over
    /// g-set DOFs) and the force matrix `q_matrix`.
    pub fn new(structure: &Structure, d: &Rows, alpha: &Rows, q_matrix: DMatrix<f64>) -> Result<Self, AeroError> {
        let n = q_matrix.nrows();
        if d.len() != n || alpha.len() != n || q_matrix.ncols() != n {
            return Err(AeroError::Unsupported(format!(
                "{} displacement rows, {} angle rows and a {}x{} force matrix do not match",
                d.len(),
                alpha.len(),
                q_matrix.nrows(),
                q_matrix.ncols()
            )));
        }
        let map = &structure.map;
        let nf = map.n_f();
        let mut a = DMatrix::zeros(n, n);
        const BLOCK: usize = 64;
        for start in (0..n).step_by(BLOCK) {
            let cols = (n - start).min(BLOCK);
            let mut b = Mat::<f64>::zeros(nf, cols);
            for c in 0..cols {
                for &(g, coef) in &d[start + c] {
                    for &(f, t) in map.terms(g) {
                        b[(f as usize, c)] += t * coef;
                    }
                }
            }
            structure.factor().solve_in_place(b.as_mut());
            for (i, row) in alpha.iter().enumerate() {
                for c in 0..cols {
                    let mut s = 0.0;
                    for &(g, coef) in row {
                        for &(f, t) in map.terms(g) {
                            s += coef * t * b[(f as usize, c)];
                        }
                    }
                    a[(i, start + c)] = s;
                }
            }
        }
        Ok(AeroelasticSystem {
            angles_per_force: std::sync::Arc::new(a),
            q_matrix,
        })
    }

    /// The adjoint of the real root `q` with right eigenvector `x` (see [`RootAdjoint`]); `d`
    /// and `alpha` the spline rows this system was built from (over `structure`'s g-set).
    pub fn root_adjoint(
        &self,
        structure: &Structure,
        d: &Rows,
        alpha: &Rows,
        q: f64,
        x: &[f64],
    ) -> Result<RootAdjoint, AeroError> {
        let m = self.matrix();
        let n = m.nrows();
        if x.len() != n || !(q.is_finite() && q != 0.0) {
            return Err(AeroError::Unsupported(format!(
                "root adjoint: a root q = {q} with a mode of {} entries for {n} boxes",
                x.len()
            )));
        }
        let lam = 1.0 / q;
        // The left eigenvector by inverse iteration on M^T - sigma I, sigma next to lambda.
        let sigma = lam * (1.0 + 1e-10);
        let shifted = m.transpose() - DMatrix::identity(n, n) * sigma;
        let lu = shifted.lu();
        let mut y = DVector::from_element(n, 1.0 / (n as f64).sqrt());
        for _ in 0..4 {
            let next = lu
                .solve(&y)
                .ok_or_else(|| AeroError::Unsupported("root adjoint: M^T - lambda I is singular".into()))?;
            let norm = next.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(AeroError::Unsupported(
                    "root adjoint: the left eigenvector did not converge".into(),
                ));
            }
            y = next / norm;
        }
        let left_residual = (m.transpose() * &y - &y * lam).norm() / (m.norm() * y.norm()).max(f64::MIN_POSITIVE);
        let xv = DVector::from_column_slice(x);
        let yx = y.dot(&xv);
        if yx.abs() <= 1e-12 * xv.norm() {
            return Err(AeroError::Unsupported(
                "root adjoint: y^T x = 0 (a defective root has no derivative)".into(),
            ));
        }
        let map = &structure.map;
        let nf = map.n_f();
        let to_f = |rows: &Rows, w: &[f64]| -> Vec<f64> {
            let mut v = vec![0.0; nf];
            for (row, wi) in rows.iter().zip(w) {
                for &(g, c) in row {
                    for &(f, t) in map.terms(g) {
                        v[f as usize] += t * c * wi;
                    }
                }
            }
            v
        };
        let qx = &self.q_matrix * &xv;
        let b = structure.factor().solve(&to_f(d, qx.as_slice()));
        let a = structure.factor().solve(&to_f(alpha, y.as_slice()));
        Ok(RootAdjoint {
            q,
            a,
            b,
            yx,
            left_residual,
        })
    }

    /// `M = (G C D^T) Q`.
    pub fn matrix(&self) -> DMatrix<f64> {
        &*self.angles_per_force * &self.q_matrix
    }

    /// The roots of `q M x = x`, sorted (see [`Roots`]): every root up to
    /// [`DENSE_MAX_BOXES`] boxes, the few of smallest |q| above ([`EigenMethod::Auto`]).
    pub fn roots(&self) -> Result<Roots, AeroError> {
        self.roots_with(&EigenMethod::Auto)
    }

    /// The roots by the chosen method.
    pub fn roots_with(&self, method: &EigenMethod) -> Result<Roots, AeroError> {
        match method.resolve(self.q_matrix.nrows()) {
            EigenMethod::Krylov(o) => {
                let r = largest_eigenvalues(&Product(self), &o)?;
                Ok(roots_from_pairs(&r.pairs, r.operator_norm))
            }
            _ => self.dense_roots(),
        }
    }

    /// The Krylov-Schur roots with the iteration's statistics.
    pub fn krylov_roots(&self, options: &KrylovOptions) -> Result<(Roots, KrylovResult), AeroError> {
        let r = largest_eigenvalues(&Product(self), options)?;
        Ok((roots_from_pairs(&r.pairs, r.operator_norm), r))
    }

    /// Every root by a dense eigendecomposition of `M`.
    pub fn dense_roots(&self) -> Result<Roots, AeroError> {
        let m = self.matrix();
        let n = m.nrows();
        if n == 0 {
            return Ok(Roots { roots: Vec::new() });
        }
        if m.iter().any(|v| !v.is_finite()) {
            return Err(AeroError::Unsupported(
                "the aeroelastic matrix has non-finite entries".into(),
            ));
        }
        // Memory (issue 8): the copy, complex eigenvectors and workspace, about six n x n f64.
        let bytes = wingdiv_core::memory::dense_f64(n, n).saturating_mul(6);
        wingdiv_core::memory::check(|| format!("the dense divergence eigenproblem of {n} boxes"), bytes)?;
        let fm = Mat::<f64>::from_fn(n, n, |i, j| m[(i, j)]);
        let eig = faer::linalg::solvers::Eigen::new_from_real(fm.as_ref())
            .map_err(|e| AeroError::Unsupported(format!("the eigen solution failed: {e:?}")))?;
        let (s, u) = (eig.S(), eig.U());
        let scale = (0..n).map(|k| s[k].norm()).fold(0.0, f64::max);
        let m_norm = m.norm();
        let mut roots = Vec::new();
        for k in 0..n {
            let lam = s[k];
            if lam.norm() <= 1e-12 * scale || lam.norm() == 0.0 {
                continue; // q = infinity: no root
            }
            if lam.im < 0.0 && lam.im.abs() > 1e-9 * lam.norm() {
                continue; // report each complex pair once, by its member with Im > 0
            }
            let real = lam.im.abs() <= 1e-9 * lam.norm();
            let q = lam.re / (lam.re * lam.re + lam.im * lam.im);
            let qi = -lam.im / (lam.re * lam.re + lam.im * lam.im);
            // Mode: rotate the complex eigenvector so its largest entry is real, +1.
            let (mut imax, mut vmax) = (0, 0.0);
            for i in 0..n {
                if u[(i, k)].norm() > vmax {
                    vmax = u[(i, k)].norm();
                    imax = i;
                }
            }
            let p = u[(imax, k)];
            let mode: Vec<f64> = (0..n)
                .map(|i| {
                    let z = u[(i, k)];
                    // z / p, real part
                    (z.re * p.re + z.im * p.im) / (p.re * p.re + p.im * p.im)
                })
                .collect();
            let kind = if !real {
                RootKind::Complex
            } else if q > 0.0 {
                RootKind::Divergence
            } else {
                RootKind::Negative
            };
            // |q M x - x| / |x| with the complex q and eigenvector for complex roots.
            let residual = {
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..n {
                    let (mut re, mut im) = (0.0, 0.0);
                    for j in 0..n {
                        re += m[(i, j)] * u[(j, k)].re;
                        im += m[(i, j)] * u[(j, k)].im;
                    }
                    // (q + i qi)(re + i im) - x_i
                    let rr = q * re - qi * im - u[(i, k)].re;
                    let ri = q * im + qi * re - u[(i, k)].im;
                    num += rr * rr + ri * ri;
                    den += u[(i, k)].norm().powi(2);
                }
                (num / den).sqrt()
            };
            let operator_residual = operator_residual(residual, lam.norm(), m_norm);
            roots.push(Root {
                q,
                imag: if real { 0.0 } else { qi },
                kind,
                mode,
                residual,
                operator_residual,
                converged: passes_residual_check(operator_residual),
            });
        }
        sort_roots(&mut roots);
        Ok(Roots { roots })
    }

    /// The thesis' power iteration: iterate `theta <- M theta`, normalised by its last entry,
    /// until the factor changes by less than `tol` (relative) or `max_iter` is reached.
    pub fn power_iteration(&self, max_iter: usize, tol: f64) -> PowerIteration {
        let m = self.matrix();
        let n = m.nrows();
        // The thesis starts from theta_l = 1 / (P + 1 - l).
        let mut x = DVector::from_fn(n, |l, _| 1.0 / (n - l) as f64);
        let mut trace = Vec::new();
        let mut converged = false;
        // The thesis normalises by the last entry; when that box carries nothing (an
        // unsplined box) the entry of largest modulus of the start is used instead.
        let pivot = if (0..n).any(|i| m[(n - 1, i)] != 0.0) {
            n - 1
        } else {
            m.row_iter()
                .enumerate()
                .map(|(i, r)| (i, r.amax()))
                .fold((n - 1, 0.0), |a, b| if b.1 > a.1 { b } else { a })
                .0
        };
        for _ in 0..max_iter {
            let y = &m * &x;
            let f = y[pivot];
            if f == 0.0 || !f.is_finite() {
                break;
            }
            trace.push(f);
            x = y / f;
            if let [.., a, b] = trace[..]
                && (b - a).abs() <= tol * b.abs()
            {
                converged = true;
                break;
            }
        }
        let last = trace.last().copied().unwrap_or(0.0);
        PowerIteration {
            q: if last != 0.0 { 1.0 / last } else { f64::INFINITY },
            trace,
            converged,
            mode: x.iter().copied().collect(),
        }
    }

    /// The response at dynamic pressure `q` to rigid box angles `alpha_rigid`:
    /// `(I - q M) alpha = alpha_rigid`; an error at (or numerically at) a divergence root.
    pub fn response(&self, q: f64, alpha_rigid: &[f64]) -> Result<Response, AeroError> {
        let m = self.matrix();
        let n = m.nrows();
        let a = DMatrix::identity(n, n) - &m * q;
        let rhs = DVector::from_column_slice(alpha_rigid);
        let alpha = a.lu().solve(&rhs).ok_or_else(|| {
            AeroError::Unsupported(format!("q = {q} is a divergence root: I - q M is singular there"))
        })?;
        let f = &self.q_matrix * &alpha * q;
        let fr = &self.q_matrix * &rhs * q;
        let (lf, lr): (f64, f64) = (f.iter().sum(), fr.iter().sum());
        Ok(Response {
            alpha: alpha.iter().copied().collect(),
            forces: f.iter().copied().collect(),
            effectiveness: lf / lr,
        })
    }
}

/// The reduced problem with no dense box matrix: `M x = G K^-1 D^T (Q x)` applied as one LU
/// solve with the influence matrix, one sparse solve with the stiffness factor and the spline
/// rows. Memory: the influence matrix' LU (n_box^2) and the factor, nothing else of size
/// n_box^2 or n_box x n_dof.
pub struct MatrixFreeSystem<'a> {
    structure: &'a Structure,
    /// D rows in f-set terms.
    d_f: Vec<Vec<(usize, f64)>>,
    /// G rows in f-set terms.
    alpha_f: Vec<Vec<(usize, f64)>>,
    lu: faer::linalg::solvers::PartialPivLu<f64>,
    /// `-2 w_j`: `Q = 2 diag(w) (-A^-1)`.
    scale: Vec<f64>,
}

impl std::fmt::Debug for MatrixFreeSystem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "MatrixFreeSystem {{ boxes: {}, f: {} }}",
            self.scale.len(),
            self.structure.n_f()
        )
    }
}

impl<'a> MatrixFreeSystem<'a> {
    /// Join a factored structure, the spline rows (g-set, as [`AeroelasticSystem::new`]) and
    /// the normal-wash influence matrix `aic` of `lattice` (as [`crate::forces_from_aic`],
    /// which it replaces: the LU is kept, no inverse is formed).
    pub fn new(
        structure: &'a Structure,
        d: &Rows,
        alpha: &Rows,
        lattice: &Lattice,
        aic: DMatrix<f64>,
    ) -> Result<Self, AeroError> {
        let n = lattice.len();
        if d.len() != n || alpha.len() != n || aic.nrows() != n || aic.ncols() != n {
            return Err(AeroError::Unsupported(format!(
                "{} displacement rows, {} angle rows and a {}x{} influence matrix do not match {n} boxes",
                d.len(),
                alpha.len(),
                aic.nrows(),
                aic.ncols()
            )));
        }
        let map = &structure.map;
        let to_f = |rows: &Rows| -> Vec<Vec<(usize, f64)>> {
            rows.iter()
                .map(|row| {
                    row.iter()
                        .flat_map(|&(g, c)| map.terms(g).iter().map(move |&(f, t)| (f as usize, c * t)))
                        .collect()
                })
                .collect()
        };
        let fa = Mat::<f64>::from_fn(n, n, |i, j| aic[(i, j)]);
        drop(aic);
        let lu = fa.partial_piv_lu();
        Ok(MatrixFreeSystem {
            structure,
            d_f: to_f(d),
            alpha_f: to_f(alpha),
            lu,
            scale: lattice.boxes.iter().map(|b| -2.0 * b.lift_width()).collect(),
        })
    }

    /// The box forces per unit dynamic pressure of box angles `x`: `Q x = 2 diag(w) (-A^-1 x)`.
    pub fn forces(&self, x: &[f64]) -> Vec<f64> {
        use faer::linalg::solvers::SolveCore;
        let n = self.scale.len();
        let mut b = Mat::<f64>::from_fn(n, 1, |i, _| x.get(i).copied().unwrap_or(0.0));
        self.lu.solve_in_place_with_conj(faer::Conj::No, b.as_mut());
        (0..n).map(|j| self.scale[j] * b[(j, 0)]).collect()
    }

    /// The roots of smallest |q| by Krylov-Schur, with the iteration's statistics.
    pub fn roots(&self, options: &KrylovOptions) -> Result<(Roots, KrylovResult), AeroError> {
        let r = largest_eigenvalues(self, options)?;
        Ok((roots_from_pairs(&r.pairs, r.operator_norm), r))
    }
}

impl LinearOperator for MatrixFreeSystem<'_> {
    fn n(&self) -> usize {
        self.scale.len()
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) -> Result<(), AeroError> {
        use faer::linalg::solvers::SolveCore;
        let n = self.scale.len();
        let mut b = Mat::<f64>::from_fn(n, 1, |i, _| x[i]);
        self.lu.solve_in_place_with_conj(faer::Conj::No, b.as_mut());
        let mut p = vec![0.0; self.structure.n_f()];
        for (j, row) in self.d_f.iter().enumerate() {
            let f = self.scale[j] * b[(j, 0)];
            for &(k, c) in row {
                p[k] += c * f;
            }
        }
        let u = self.structure.factor().solve(&p);
        for (yi, row) in y.iter_mut().zip(&self.alpha_f) {
            *yi = row.iter().map(|&(k, c)| c * u[k]).sum();
        }
        Ok(())
    }
}
