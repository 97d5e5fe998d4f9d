//! Natural (vibration) modes of a study's structures (issue 7, "natural modes as an animation
//! on a phase timeline"): `[output] natural_modes = N` and `DivergenceMode::natural_modes`.
//!
//! Source: wingdiv's thesis wing (generator, `shared/BANNERMAN.md`), aluminum skins (CQUAD2)
//! at Λ = 15 deg, with the density the study gives it for natural modes
//! (the generator's mass model: aluminum 0.1 lb/in³ / g) and lumped mass.
//!
//! Checked:
//! - the study's 4 natural modes (core's shift-invert Lanczos) against a dense generalised
//!   eigen solve of the same K and M with nalgebra (`K = L Lᵀ`, the symmetric eigenvalues μ of
//!   `L⁻¹ M L⁻ᵀ`, λ = 1/μ; massless DOFs give μ = 0 and drop out). Tolerance 1e-8 relative on
//!   λ: Lanczos stops at a relative residual of 1e-9, and for a symmetric pencil the eigenvalue
//!   error is of the order of the residual squared times the gap ratio, so 1e-8 is loose for
//!   the solver yet far below a wrong mass (a factor of 2 in ρ moves λ by 2) or a missed mode;
//! - f = √λ / 2π, frequencies ascending, every shape normalised to a largest translation of 1
//!   and not all zero;
//! - cases sharing a structure carry the same natural modes; the divergence numbers do not
//!   depend on the added mass (same q_D as without natural modes, bit for bit);
//! - `natural_modes` outside 0..=100 is refused with its line.

use std::path::Path;
use wingdiv_core::MassKind;
use wingdiv_elements as _;
use wingdiv_plugins as _;
use wingdiv_study::{Study, case_system, run_case};

fn study(natural: usize) -> Study {
    let text = format!(
        r#"
name = "natural-modes"
[model]
source = "thesis"
[flight]
density = 0.002377
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
modes = true
natural_modes = {natural}
[aero_settings]
thesis-lattice = {{ aligned_limit = true }}
[[cases]]
layup = "aluminum"
skin_element = "cquad2"
aero = ["thesis-lattice", "strip-theory"]
sweep_deg = 15
"#
    );
    Study::parse(&text, "natural-modes.toml", Path::new(".")).expect("study parses")
}

#[test]
fn lanczos_natural_modes_match_a_dense_generalised_eigensolve() {
    let s = study(4);
    assert_eq!(s.natural_modes, 4);
    let r = run_case(&s, &s.cases[0]);
    assert!(r.error.is_none(), "{:?}", r.error);
    let mode = r.mode.as_ref().expect("mode");
    let nm = &mode.natural_modes;
    assert_eq!(nm.len(), 4);

    let st = case_system(&s, &s.cases[0]).unwrap_or_else(|e| panic!("{e}")).structure;
    let m = st.mass_matrix(MassKind::Lumped);
    let n = st.k.n;
    let k = nalgebra::DMatrix::from_fn(n, n, |i, j| st.k.get(i, j));
    let mm = nalgebra::DMatrix::from_fn(n, n, |i, j| m.get(i, j));
    let l = nalgebra::Cholesky::new(k)
        .expect("K is positive definite (the wing is clamped)")
        .l();
    let l_inv = l.clone().try_inverse().expect("L invertible");
    let b = &l_inv * mm * l_inv.transpose();
    let b = (&b + b.transpose()) * 0.5;
    let mut mu: Vec<f64> = nalgebra::SymmetricEigen::new(b).eigenvalues.iter().copied().collect();
    mu.sort_by(|a, b| b.total_cmp(a));
    for (i, x) in nm.iter().enumerate() {
        let dense = 1.0 / mu[i];
        let rel = (x.eigenvalue - dense).abs() / dense;
        eprintln!(
            "mode {}: {:.6} Hz, lambda {:.9e}, dense {dense:.9e}, rel {rel:.2e} ({n} DOFs)",
            i + 1,
            x.frequency_hz,
            x.eigenvalue
        );
        assert!(rel <= 1e-8, "mode {}: {} vs dense {dense}", i + 1, x.eigenvalue);
        let f = x.eigenvalue.sqrt() / (2.0 * std::f64::consts::PI);
        assert!((x.frequency_hz - f).abs() <= 1e-12 * f);
        let largest = x
            .translations
            .iter()
            .map(|t| (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt())
            .fold(0.0, f64::max);
        assert!((largest - 1.0).abs() < 1e-12, "normalised to 1: {largest}");
        assert_eq!(x.translations.len(), mode.grids.len());
    }
    assert!(nm.windows(2).all(|w| w[0].frequency_hz <= w[1].frequency_hz));

    // The strip-theory case shares the structure: the same natural modes. The mass changes
    // no divergence number.
    let r2 = run_case(&s, &s.cases[1]);
    assert_eq!(r2.mode.as_ref().expect("mode").natural_modes, *nm);
    let plain = study(0);
    for (c, with) in plain.cases.iter().zip([&r, &r2]) {
        let without = run_case(&plain, c);
        assert_eq!(without.q.map(f64::to_bits), with.q.map(f64::to_bits), "{}", c.label);
        assert!(without.mode.as_ref().expect("mode").natural_modes.is_empty());
    }
}

#[test]
fn natural_modes_out_of_range_is_refused_with_its_line() {
    let text = "[model]\nsource = \"thesis\"\n[output]\nnatural_modes = 101\n[[cases]]\n";
    let e = Study::parse(text, "bad.toml", Path::new("."))
        .expect_err("101 natural modes")
        .to_string();
    assert!(
        e.contains("line 4") && e.contains("natural_modes = 101") && e.contains("0 (none) to 100"),
        "{e}"
    );
}
