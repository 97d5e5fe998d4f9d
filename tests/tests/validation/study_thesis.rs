//! The built-in thesis study (issue 6, `shared/BANNERMAN.md`): pinned numbers and physical
//! checks.
//!
//! Source: wingdiv's own reconstruction of Bannerman (1978); the thesis' figures are lost, so
//! the regression reference is this code's output, committed as
//! `tests/data/study/thesis_pinned.json` (regenerate with `WINGDIV_REGENERATE=1 cargo test
//! -p wingdiv_tests --test study_thesis`).
//! Checked:
//! - every case's q_D (psi) and U_D (ft/s) against the pinned file, relative 1e-9: the run is
//!   deterministic and thread-independent (next check, bit-identical), so only a code change
//!   moves the numbers; 1e-9 leaves room for a different compiler's floating-point
//!   contraction but catches any modelling change;
//! - 1 and 2 threads give bit-identical results (rayon pools);
//! - the symmetric image lowers U_D below no image and below the antisymmetric image for
//!   the forward-swept (Λ > 0) aluminum wing and every layup at θ = 0, as the thesis states;
//!   at θ > 0 the few exceptions (high-U_D, wash-out side of the optimum) are printed, not
//!   hidden;
//! - at θ = 0 (and for the aluminum wing) U_D at 15 deg lies below the unswept U_D for every
//!   family, and the aluminum U_D falls monotonically from 0 to 35 deg. Beyond that the
//!   reconstruction's U_D rises again (printed: the box keeps its spar length, so the span
//!   shrinks as cos Λ; case 1 at θ = 0 is higher at 45 deg than unswept). The issue's "U_D
//!   falls as forward sweep grows" therefore holds only up to about 25-35 deg here;
//! - a composite skin whose 10 plies all carry aluminum's plane-stress stiffness (Q11 = Q22 =
//!   E/(1-ν²), Q12 = ν Q11, Q66 = E/2(1+ν)), 10 × 0.00525 in = 0.0525 in, gives the aluminum
//!   wing's U_D: membrane identical; the plies' bending stiffness is 10 t_p³ instead of t³
//!   (each ply a separate element on the mid-plane, as in the thesis' deck), so the tolerance
//!   is 1e-3 relative (measured difference printed).

use std::collections::BTreeMap;
use std::path::Path;
use wingdiv_core::results::{CaseResult, SkinKind, StudySummary, Symmetry, dash};
use wingdiv_elements as _;
use wingdiv_plugins as _;
use wingdiv_study::{RunOptions, Study, run, thesis};

fn summary(threads: usize) -> StudySummary {
    let mut s = thesis().unwrap_or_else(|e| panic!("{e}"));
    // The pinned numbers need no modes: without the recording sinks the runner computes none
    // (tests/tests/validation/natural_modes_study.rs checks that modes change no number), which keeps
    // this test fast.
    s.info.sinks.retain(|k| k != "mcap" && k != "rerun");
    s.natural_modes = 0;
    // Nor flutter (outputs/flutter_study.rs runs the built-in study's flutter): the mass it
    // needs changes no stiffness, no divergence number.
    s.flutter = None;
    run(
        &s,
        &RunOptions {
            threads: Some(threads),
            ..Default::default()
        },
        &mut (),
    )
}

fn by_label(results: &[CaseResult]) -> BTreeMap<String, &CaseResult> {
    results.iter().map(|r| (r.case.clone(), r)).collect()
}

#[test]
fn pinned_and_thread_independent() {
    let one = summary(1);
    let two = summary(2);
    assert_eq!(one.results, two.results, "1 and 2 threads differ");
    assert_eq!(one.results.len(), 505);
    assert!(one.results.iter().all(|r| r.error.is_none()));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/study/thesis_pinned.json");
    let pinned: Vec<serde_json::Value> = one
        .results
        .iter()
        .map(|r| serde_json::json!({"case": r.case, "q_psi": r.q_psi, "speed_fts": r.speed_fts}))
        .collect();
    if std::env::var_os("WINGDIV_REGENERATE").is_some() {
        let text = serde_json::to_string_pretty(&serde_json::json!({ "cases": pinned })).expect("json");
        std::fs::write(&path, text).expect("write pinned");
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let v: serde_json::Value = serde_json::from_str(&text).expect("pinned json");
    let cases = v["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), one.results.len());
    for (p, r) in cases.iter().zip(&one.results) {
        assert_eq!(p["case"].as_str(), Some(r.case.as_str()));
        for (key, ours) in [("q_psi", r.q_psi), ("speed_fts", r.speed_fts)] {
            match (p[key].as_f64(), ours) {
                (None, None) => {}
                (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-9 * a.abs(), "{} {key}: {b} vs pinned {a}", r.case),
                (a, b) => panic!("{} {key}: {b:?} vs pinned {a:?}", r.case),
            }
        }
    }
}

#[test]
fn physical_checks() {
    let s = summary(2);
    let m = by_label(&s.results);
    // Symmetric image lowest, for every diverging forward-swept base case.
    let mut n = 0;
    let mut exceptions = Vec::new();
    for r in s
        .results
        .iter()
        .filter(|r| r.symmetry == Symmetry::None && r.sweep_deg > 0.0)
    {
        let sym = m.get(&r.case.replace("-none", "-sym"));
        let anti = m.get(&r.case.replace("-none", "-anti"));
        if let (Some(sym), Some(anti), Some(u)) = (sym, anti, r.speed_fts) {
            // No divergence with the antisymmetric image counts as an infinite U_D.
            let us = sym.speed_fts.expect("sym diverges where no image does");
            let ua = anti.speed_fts.unwrap_or(f64::INFINITY);
            n += 1;
            if !(us < u && u < ua) {
                exceptions.push(format!("{}: sym {us:.1} none {u:.1} anti {ua:.1}", r.case));
                // Asserted where the thesis makes the statement: the aluminum wing and θ = 0.
                assert!(
                    r.fiber_deg.is_some_and(|t| t > 0.0),
                    "{}: sym {us} none {u} anti {ua}",
                    r.case
                );
            }
        }
    }
    eprintln!(
        "symmetric image lowest in {} of {n} forward-swept cases; exceptions (θ > 0, wash-out side):",
        n - exceptions.len()
    );
    for e in &exceptions {
        eprintln!("  {e}");
    }
    assert!(n >= 100, "{n} comparisons");
    // At θ = 0 and for aluminum: every forward sweep below the unswept wing.
    let families: Vec<&CaseResult> = s
        .results
        .iter()
        .filter(|r| r.sweep_deg == 0.0 && r.fiber_deg.is_none_or(|t| t == 0.0) && r.diverges)
        .collect();
    for f in &families {
        let u0 = f.speed_fts.expect("diverges");
        let mut line = format!("{}: Λ=0 {u0:.1}", f.case);
        for sweep in [15, 25, 35, 45] {
            let label = f.case.replacen("-L0", &format!("-L{sweep}"), 1);
            let u = m.get(&label).and_then(|r| r.speed_fts).expect(&label);
            line.push_str(&format!(", {sweep} {u:.1}"));
            // Asserted: the first forward sweep step lowers U_D for every family. Beyond it the
            // reconstruction does not fall monotonically (case 1 at θ = 0: 45 deg lies above 0
            // deg); printed, reported, not tuned.
            if sweep == 15 {
                assert!(u < u0, "{label}: {u} not below unswept {u0}");
            }
        }
        eprintln!("{line}");
    }
    let al: Vec<f64> = [0, 15, 25, 35]
        .iter()
        .map(|l| {
            m[&format!("aluminum-L{l}-cquad2-thesis-lattice-indirect-none")]
                .speed_fts
                .expect("al")
        })
        .collect();
    assert!(al.windows(2).all(|w| w[1] < w[0]), "{al:?}");
}

#[test]
fn isotropic_plies_give_the_aluminum_wing() {
    let (e, nu) = (10.5e6f64, 0.3f64);
    let q11 = e / (1.0 - nu * nu);
    let text = format!(
        "[model]\nsource = \"thesis\"\n[model.thesis]\nq_ply_psi = [{q11:e}, {:e}, {q11:e}, {:e}]\n\
         [aero_settings]\nthesis-lattice = {{ aligned_limit = true }}\n\
         [[cases]]\nlayup = [\"aluminum\", \"case1\", \"case2\"]\nskin_element = [\"cquad2\", \"cquad4\"]\n\
         sweep_deg = [0, 25, 45]\nfiber_deg = [0, 30]\n",
        nu * q11,
        e / (2.0 * (1.0 + nu))
    );
    let s = Study::parse(&text, "isotropic.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let sum = run(&s, &RunOptions::default(), &mut ());
    let m = by_label(&sum.results);
    let mut worst: f64 = 0.0;
    for r in sum.results.iter().filter(|r| r.skin == SkinKind::Composite) {
        let label = format!(
            "aluminum-L{}-{}-thesis-lattice-indirect-none",
            r.sweep_deg,
            dash(&r.skin_element)
        );
        let al = m[&label].speed_fts.expect("aluminum diverges");
        let u = r.speed_fts.expect("diverges");
        let d = (u - al).abs() / al;
        worst = worst.max(d);
        assert!(d < 1e-3, "{}: {u} vs aluminum {al} ({d:e})", r.case);
    }
    eprintln!("isotropic plies vs aluminum: largest relative difference {worst:.3e}");
}
