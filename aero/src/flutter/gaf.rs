//! Generalized aerodynamic forces `Q_hh(k)` at one Mach number and their interpolation in
//! the reduced frequency.
//!
//! `Q_hh(k)` is the complex matrix of modal forces per unit dynamic pressure per unit modal
//! displacement in harmonic motion `exp(+i omega t)` at Nastran's reduced frequency
//! `k = omega b_ref / V` (`b_ref = c_ref / 2`): `F_h = q Q_hh(k) u_h`. A [`GafTable`] holds it
//! at the MKAERO list and interpolates between the listed values as the FLUTTER card's
//! IMETH asks:
//! * `L` (linear): piecewise linear in `k`, and beyond the ends extended linearly from the
//!   end segments, as Nastran does (a deck's flutter run notes every root outside the list,
//!   see [`GafTable::range`]);
//! * `S` (surface spline): NASTRAN-95's 1-D spline (`mis/fa1pki.f`) through every listed `k`,
//!   `f(k) = a0 + sum_i c_i (|k - k_i|^3 + (k + k_i)^3)` with `sum_i c_i = 0` (the bordered
//!   system `[B 1; 1^T 0]` it inverts), applied as it does to `Re Q` and to `Im Q / k` (so
//!   `Q(k) = f_R(k) + i k f_I(k)`: the aerodynamic damping `Im Q / k` of the PK method is what
//!   is splined, and `Im Q` vanishes at `k = 0`). Every listed `k` must then be > 0.

use super::FlutterError;
use crate::model::C64;
use nalgebra::{DMatrix, DVector};

/// How `Q_hh` is interpolated between the listed reduced frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// Piecewise linear (`IMETH = L`, Nastran's default).
    #[default]
    Linear,
    /// NASTRAN-95's spline in `k` (`IMETH = S`).
    Spline,
}

/// `Q_hh` tabulated at one Mach number.
#[derive(Debug, Clone)]
pub struct GafTable {
    /// The Mach number.
    pub mach: f64,
    /// The reduced frequencies, increasing.
    pub ks: Vec<f64>,
    /// `Q_hh` at each.
    pub q: Vec<DMatrix<C64>>,
    /// The interpolation.
    pub interpolation: Interpolation,
    /// Spline weights per listed `k` (rows) for the interpolation points, when `Spline`.
    spline: Option<DMatrix<f64>>,
}

fn basis(k: f64, ki: f64) -> f64 {
    (k - ki).abs().powi(3) + (k + ki).powi(3)
}

impl GafTable {
    /// A table of `(k, Q_hh)` pairs (any order; equal `k` once). Errors: no pair, a
    /// non-finite or negative `k`, matrices of different sizes, or a singular spline system.
    pub fn new(
        mach: f64,
        mut pairs: Vec<(f64, DMatrix<C64>)>,
        interpolation: Interpolation,
    ) -> Result<GafTable, FlutterError> {
        if pairs.is_empty() {
            return Err(FlutterError::Input(format!(
                "Mach {mach}: no reduced frequency in the aerodynamic matrix list (MKAERO1/MKAERO2)"
            )));
        }
        if let Some((k, _)) = pairs.iter().find(|(k, _)| !(k.is_finite() && *k >= 0.0)) {
            return Err(FlutterError::Input(format!(
                "Mach {mach}: reduced frequency {k} must be finite and >= 0"
            )));
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        pairs.dedup_by(|a, b| a.0 == b.0);
        let shape = pairs[0].1.shape();
        if pairs.iter().any(|(_, q)| q.shape() != shape) {
            return Err(FlutterError::Input(format!(
                "Mach {mach}: the generalized aerodynamic matrices differ in size"
            )));
        }
        let (ks, q): (Vec<f64>, Vec<DMatrix<C64>>) = pairs.into_iter().unzip();
        let mut t = GafTable {
            mach,
            ks,
            q,
            interpolation,
            spline: None,
        };
        if interpolation == Interpolation::Spline && t.ks.first().is_some_and(|k| *k <= 0.0) {
            return Err(FlutterError::Input(format!(
                "Mach {mach}: the spline in k (IMETH = S) interpolates Im Q / k, as NASTRAN-95 does, so every listed \
                 reduced frequency must be > 0 (got {}); write a small k such as 0.0001",
                t.ks[0]
            )));
        }
        if interpolation == Interpolation::Spline && t.ks.len() > 1 {
            // [B 1; 1^T 0] [c; a0] = [I; 0]: the coefficients for unit data at each k_j,
            // inverted once so that Q(k) = sum_j w_j(k) Q_j.
            let n = t.ks.len();
            let mut a = DMatrix::<f64>::zeros(n + 1, n + 1);
            for i in 0..n {
                for j in 0..n {
                    a[(i, j)] = basis(t.ks[i], t.ks[j]);
                }
                a[(i, n)] = 1.0;
                a[(n, i)] = 1.0;
            }
            let inv = a.try_inverse().ok_or_else(|| {
                FlutterError::Input(format!("Mach {mach}: the spline in k through {:?} is singular", t.ks))
            })?;
            t.spline = Some(inv.rows(0, n + 1).columns(0, n).into_owned());
        }
        Ok(t)
    }

    /// The listed range `[k_min, k_max]`.
    pub fn range(&self) -> (f64, f64) {
        (self.ks[0], self.ks[self.ks.len() - 1])
    }

    /// Number of modes (the matrices' size).
    pub fn n(&self) -> usize {
        self.q[0].nrows()
    }

    /// `Q_hh(k)` by the table's interpolation (linear: extended linearly outside the range).
    pub fn at(&self, k: f64) -> DMatrix<C64> {
        let n = self.ks.len();
        if n == 1 {
            return self.q[0].clone();
        }
        match (&self.spline, self.interpolation) {
            (Some(inv), Interpolation::Spline) => {
                // weights w_j(k) = sum_i b_i(k) inv[i, j] + inv[n, j]
                let b = DVector::from_fn(n + 1, |i, _| if i < n { basis(k, self.ks[i]) } else { 1.0 });
                let w = inv.transpose() * b;
                // Re Q and Im Q / k_j splined, then Q = Re + i k (Im / k)
                let mut out = DMatrix::<C64>::zeros(self.n(), self.n());
                for (j, q) in self.q.iter().enumerate() {
                    let kj = self.ks[j];
                    out.zip_apply(q, |o, v| *o += C64::new(v.re * w[j], v.im / kj * w[j] * k));
                }
                out
            }
            _ => {
                let i = self.ks.partition_point(|&x| x <= k).clamp(1, n - 1);
                let (k0, k1) = (self.ks[i - 1], self.ks[i]);
                let t = (k - k0) / (k1 - k0);
                let mut out = self.q[i - 1].map(|v| v * (1.0 - t));
                out.zip_apply(&self.q[i], |o, v| *o += v * t);
                out
            }
        }
    }
}

impl GafTable {
    /// `dQ_hh/dk` of the table's interpolation (linear: the slope of the segment `at` uses,
    /// the one to the right at a listed `k`; spline: the derivative of the spline of `Re Q`
    /// and of `Im Q / k`).
    pub fn dk(&self, k: f64) -> DMatrix<C64> {
        let n = self.ks.len();
        if n == 1 {
            return DMatrix::zeros(self.n(), self.n());
        }
        match (&self.spline, self.interpolation) {
            (Some(inv), Interpolation::Spline) => {
                let b = DVector::from_fn(n + 1, |i, _| if i < n { basis(k, self.ks[i]) } else { 1.0 });
                let db = DVector::from_fn(n + 1, |i, _| {
                    if i < n {
                        let ki = self.ks[i];
                        3.0 * (k - ki) * (k - ki).abs() + 3.0 * (k + ki).powi(2)
                    } else {
                        0.0
                    }
                });
                let w = inv.transpose() * b;
                let dw = inv.transpose() * db;
                let mut out = DMatrix::<C64>::zeros(self.n(), self.n());
                for (j, q) in self.q.iter().enumerate() {
                    let kj = self.ks[j];
                    out.zip_apply(q, |o, v| *o += C64::new(v.re * dw[j], v.im / kj * (w[j] + k * dw[j])));
                }
                out
            }
            _ => {
                let i = self.ks.partition_point(|&x| x <= k).clamp(1, n - 1);
                let (k0, k1) = (self.ks[i - 1], self.ks[i]);
                (&self.q[i] - &self.q[i - 1]).map(|v| v / (k1 - k0))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(v: f64) -> DMatrix<C64> {
        DMatrix::from_element(1, 1, C64::new(v, -v))
    }

    /// Linear interpolation is exact on a linear function (and extended linearly outside); the
    /// spline passes through its points to round-off and follows a smooth cubic between them
    /// within 2%; since it splines `Im Q / k` (NASTRAN-95's `fa1pki`), an `Im Q` proportional
    /// to k is reproduced exactly everywhere, even at k = 0 (a constant is in the spline's
    /// span), while a listed k = 0 is refused.
    #[test]
    fn interpolations() {
        let t = GafTable::new(
            0.5,
            vec![(0.0, m(1.0)), (1.0, m(3.0)), (0.5, m(2.0))],
            Interpolation::Linear,
        )
        .expect("table");
        assert_eq!(t.ks, [0.0, 0.5, 1.0]);
        assert!((t.at(0.25)[(0, 0)] - C64::new(1.5, -1.5)).norm() < 1e-15);
        assert!(
            (t.at(2.0)[(0, 0)] - C64::new(5.0, -5.0)).norm() < 1e-14,
            "extrapolated from the last segment"
        );
        let f = |k: f64| 1.0 + 0.5 * k + 2.0 * k * k - k * k * k;
        let ks = [0.0001, 0.1, 0.3, 0.6, 1.0, 1.5];
        let s = GafTable::new(0.5, ks.iter().map(|&k| (k, m(f(k)))).collect(), Interpolation::Spline).expect("spline");
        for &k in &ks {
            let q = s.at(k)[(0, 0)];
            // Im Q / k reaches 1e4 at k = 1e-4: its round-off, times k, is ~1e-9 at k = 1
            assert!((q.re - f(k)).abs() < 1e-12 && (q.im + f(k)).abs() < 1e-7, "{k}: {q}");
        }
        let damping = |k: f64| DMatrix::from_element(1, 1, C64::new(1.0, 0.7 * k));
        let d = GafTable::new(
            0.5,
            ks.iter().map(|&k| (k, damping(k))).collect(),
            Interpolation::Spline,
        )
        .expect("spline");
        for k in [0.0, 0.05, 0.45, 2.0] {
            let e = (d.at(k)[(0, 0)] - damping(k)[(0, 0)]).norm();
            // round-off of the weights grows with the cubic basis beyond the list (3.5e-12 at k = 2)
            assert!(e < 1e-10, "{k}: {e:e}");
        }
        assert!(GafTable::new(0.5, vec![(0.0, m(1.0)), (0.5, m(1.0))], Interpolation::Spline).is_err());
        let mid = s.at(0.8)[(0, 0)].re;
        assert!((mid - f(0.8)).abs() < 2e-2 * f(0.8).abs(), "{mid} vs {}", f(0.8));
        assert!(GafTable::new(0.5, vec![], Interpolation::Linear).is_err());
        assert!(GafTable::new(0.5, vec![(-1.0, m(1.0))], Interpolation::Linear).is_err());
    }
}
