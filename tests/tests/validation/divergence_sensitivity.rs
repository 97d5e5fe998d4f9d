//! Analytic divergence sensitivities (issue 17, first rung): `dq_psi/dp` by the adjoint of the
//! divergence eigenproblem and exact element angle derivatives (`wingdiv_study::sensitivity`)
//! against central finite differences of the whole analysis (study runs at p +- h).
//!
//! Reference: the finite differences, Richardson-extrapolated from steps h = 0.01 and 0.02 deg
//! (truncation O(h^4), negligible; what remains is the round-off of four eigen solutions over
//! 0.02 deg). Tolerance: the issue's 1e-6 relative for a simple root; measured 1e-10 to 2.9e-7. Cases: the thesis wing (CQUAD2 skins,
//! thesis lattice, indirect spline), case 1 (ten plies at θ) and case 2 (seven at θ, then 90,
//! 45, -45) at 15 and 30 deg forward sweep, θ = 20: the fiber angle, ply 1 (follows θ) and
//! ply 9 (the fixed 45 deg ply of case 2); and the six member sizes on aluminum and case-1
//! wings with CQUAD2 and CQUAD4 skins (a size's derivative is 0 where the wing lacks the
//! member: the ply thickness of the aluminum wing); the angles of CQUAD4 skins (through their
//! QM6 condensation). Also: aluminum cases leave the angle columns empty,
//! the columns equal results.json, an unknown parameter is refused with its line, and the
//! repeated-root check.

use wingdiv_aero::divergence::{Root, RootKind, Roots, root_separation};
use wingdiv_core::generate::bannerman::layup;
use wingdiv_core::results::CaseResult;
use wingdiv_elements as _;
use wingdiv_plugins as _;
use wingdiv_study::{RunOptions, Study, run};

const HEAD: &str = r#"
name = "sensitivity"
[model]
source = "thesis"
[flight]
density = 0.002377
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
sinks = ["tables"]
sensitivities = ["fiber_deg", "ply1_deg", "ply9_deg"]
[aero_settings]
thesis-lattice = { aligned_limit = true }
"#;

fn results(cases: &str) -> Vec<CaseResult> {
    let s = Study::parse(&format!("{HEAD}{cases}"), "sensitivity.toml", std::path::Path::new("."))
        .unwrap_or_else(|e| panic!("{e}"));
    let sum = run(&s, &RunOptions::default(), &mut ());
    for r in &sum.results {
        assert!(r.error.is_none(), "{}: {:?}", r.case, r.error);
    }
    sum.results
}

fn plies(angles: &[f64]) -> String {
    let a: Vec<String> = angles.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", a.join(", "))
}

/// q_psi of the case with the given ply angles (layup = "plies").
fn q_with(sweep: f64, angles: &[Vec<f64>]) -> Vec<f64> {
    let lists: Vec<String> = angles.iter().map(|a| plies(a)).collect();
    let r = results(&format!(
        "[[cases]]\nlayup = \"plies\"\nplies = [{}]\nskin_element = \"cquad2\"\nsweep_deg = {sweep}\nfiber_deg = 0\n",
        lists.join(", ")
    ));
    r.iter().map(|r| r.q_psi.expect("diverges")).collect()
}

/// Richardson-extrapolated central difference of q_psi in ply angles moved by `slopes`.
fn fd(sweep: f64, base: &[f64], slopes: &[f64]) -> f64 {
    let at = |s: f64| -> Vec<f64> { base.iter().zip(slopes).map(|(a, d)| a + s * d).collect() };
    let (h1, h2) = (0.01, 0.02);
    let q = q_with(sweep, &[at(h1), at(-h1), at(h2), at(-h2)]);
    let d1 = (q[0] - q[1]) / (2.0 * h1);
    let d2 = (q[2] - q[3]) / (2.0 * h2);
    (4.0 * d1 - d2) / 3.0
}

#[test]
fn divergence_sensitivities_match_central_differences() {
    let theta = 20.0;
    let r = results(
        "[[cases]]\nlayup = [\"case1\", \"case2\"]\nskin_element = \"cquad2\"\nsweep_deg = [15, 30]\nfiber_deg = 20\n",
    );
    assert_eq!(r.len(), 4);
    let mut worst: f64 = 0.0;
    for c in &r {
        let case = if c.case.starts_with("case1") { 1 } else { 2 };
        let base = layup(case, theta);
        let get = |n: &str| {
            c.sensitivities
                .get(n)
                .copied()
                .flatten()
                .unwrap_or_else(|| panic!("{}: no {n} ({:?})", c.case, c.sensitivity_note))
        };
        let fiber: Vec<f64> = base
            .iter()
            .enumerate()
            .map(|(i, _)| f64::from(i < 7 || case == 1))
            .collect();
        let unit = |k: usize| -> Vec<f64> { (0..base.len()).map(|i| f64::from(i == k)).collect() };
        for (name, slopes) in [
            ("dq_psi_d_fiber_deg", fiber),
            ("dq_psi_d_ply1_deg", unit(0)),
            ("dq_psi_d_ply9_deg", unit(8)),
        ] {
            let analytic = get(name);
            let reference = fd(c.sweep_deg, &base, &slopes);
            let rel = (analytic - reference).abs() / reference.abs();
            eprintln!(
                "{} {name}: adjoint {analytic:.12e}, central differences {reference:.12e}, rel {rel:.1e}",
                c.case
            );
            worst = worst.max(rel);
            assert!(rel < 1e-6, "{} {name}: {analytic} vs {reference} ({rel:.2e})", c.case);
        }
    }
    eprintln!("worst relative difference {worst:.1e}");
}

/// The member sizes: skin, ply, spar-web and rib-web thickness, spar- and rib-cap area, on
/// the aluminum wing and case 1 (θ = 20) at 30 deg forward sweep, CQUAD2 and CQUAD4 skins
/// (a size enters CQUAD4's condensed QM6 stiffness as a cubic too: it passes the check point).
/// Reference: Richardson central differences in the size (relative steps 1e-3 and 2e-3).
#[test]
fn member_size_sensitivities_match_central_differences() {
    let sizes = [
        "t_skin_al_in",
        "t_ply_in",
        "t_spar_web_in",
        "t_rib_web_in",
        "a_spar_cap_in2",
        "a_rib_cap_in2",
    ];
    let head = HEAD.replace(
        "sensitivities = [\"fiber_deg\", \"ply1_deg\", \"ply9_deg\"]",
        &format!("sensitivities = {sizes:?}"),
    );
    let dims = serde_json::to_value(wingdiv_core::generate::bannerman::WingDimensions::default()).expect("json");
    let run_text = |cases: &str| -> Vec<CaseResult> {
        let s = Study::parse(&format!("{head}{cases}"), "s.toml", std::path::Path::new("."))
            .unwrap_or_else(|e| panic!("{e}"));
        run(&s, &RunOptions::default(), &mut ()).results
    };
    let mut worst: f64 = 0.0;
    for (layup, skin) in [("aluminum", "cquad2"), ("case1", "cquad2"), ("case1", "cquad4")] {
        let case =
            format!("[[cases]]\nlayup = \"{layup}\"\nskin_element = \"{skin}\"\nsweep_deg = 30\nfiber_deg = 20\n");
        let base = run_text(&case);
        let r = &base[0];
        assert!(r.sensitivity_note.is_none(), "{}: {:?}", r.case, r.sensitivity_note);
        for name in sizes {
            let analytic = r.sensitivities[&format!("dq_psi_d_{name}")].expect("a derivative");
            let v = dims[name].as_f64().expect("a number");
            let (h1, h2) = (1e-3 * v, 2e-3 * v);
            let at = [v + h1, v - h1, v + h2, v - h2];
            let list: Vec<String> = at.iter().map(|x| format!("{x:?}")).collect();
            let q: Vec<f64> = run_text(&format!("{case}params = {{ {name} = [{}] }}\n", list.join(", ")))
                .iter()
                .map(|r| r.q_psi.expect("diverges"))
                .collect();
            let reference = (4.0 * (q[0] - q[1]) / (2.0 * h1) - (q[2] - q[3]) / (2.0 * h2)) / 3.0;
            let unused = reference.abs() < 1e-9 * r.q_psi.unwrap_or(1.0) / v;
            let rel = if unused {
                (analytic - reference).abs() / (r.q_psi.unwrap_or(1.0) / v)
            } else {
                (analytic - reference).abs() / reference.abs()
            };
            eprintln!(
                "{} {name}: adjoint {analytic:.10e}, central differences {reference:.10e}, rel {rel:.1e}",
                r.case
            );
            worst = worst.max(rel);
            assert!(rel < 1e-6, "{} {name}: {analytic} vs {reference} ({rel:.2e})", r.case);
        }
    }
    eprintln!("worst relative difference {worst:.1e}");
}

/// Per-region fiber angles (`fiber_deg_r<j>_of_3`: the root, middle and tip thirds of the
/// span) of case 1 and case 2 (θ = 20, Λ = 30): against Richardson central differences of a
/// region's angle alone (the design as `wingdiv optimize` builds it), to 1e-6 of the larger of
/// the region's and the whole skin's derivative (measured 2e-8 at most), and their sum against
/// `fiber_deg` (the three regions together are the whole skin: equal to round-off, 1e-12).
#[test]
fn region_sensitivities_match_central_differences_and_sum_to_the_fiber_angle() {
    let names: Vec<String> = (1..=3).map(|j| format!("fiber_deg_r{j}_of_3")).collect();
    let head = HEAD.replace(
        "sensitivities = [\"fiber_deg\", \"ply1_deg\", \"ply9_deg\"]",
        &format!(
            "sensitivities = [\"fiber_deg\", {}]",
            names.iter().map(|n| format!("{n:?}")).collect::<Vec<_>>().join(", ")
        ),
    );
    let s = Study::parse(
        &format!("{head}[[cases]]\nlayup = [\"case1\", \"case2\"]\nskin_element = \"cquad2\"\nsweep_deg = 30\nfiber_deg = 20\n"),
        "r.toml",
        std::path::Path::new("."),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let results = run(&s, &RunOptions::default(), &mut ()).results;
    for (r, spec) in results.iter().zip(&s.cases) {
        let d = |n: &str| r.sensitivities[&format!("dq_psi_d_{n}")].expect("a derivative");
        let sum: f64 = names.iter().map(|n| d(n)).sum();
        assert!(
            (sum - d("fiber_deg")).abs() <= 1e-12 * d("fiber_deg").abs(),
            "{}: {sum} vs {}",
            r.case,
            d("fiber_deg")
        );
        for (j, n) in names.iter().enumerate() {
            let q = |dx: f64| {
                let mut c = spec.clone();
                c.region_fiber_deg = (0..3).map(|k| 20.0 + if k == j { dx } else { 0.0 }).collect();
                let out = wingdiv_study::run_case(&s, &c);
                out.q_psi.unwrap_or_else(|| panic!("{}: {:?}", r.case, out.error))
            };
            let (h1, h2) = (0.01, 0.02);
            let reference = (4.0 * (q(h1) - q(-h1)) / (2.0 * h1) - (q(h2) - q(-h2)) / (2.0 * h2)) / 3.0;
            // relative to the larger of the region's and the whole skin's derivative: a
            // region's may be small, and the differences' round-off is absolute
            let rel = (d(n) - reference).abs() / reference.abs().max(d("fiber_deg").abs());
            eprintln!(
                "{} {n}: adjoint {:.10e}, central differences {reference:.10e}, rel {rel:.1e}",
                r.case,
                d(n)
            );
            assert!(rel < 1e-6, "{} {n}: {} vs {reference} ({rel:.2e})", r.case, d(n));
        }
    }
}

/// CQUAD4 skins (QM6 membrane condensed, MITC4 shear, K6ROT drilling): the angle derivative
/// goes through the condensation (`dK = dK_qq - dK_qa X - X^T dK_aq + X^T dK_aa X` with the
/// section's exact DFT derivative), against Richardson central differences of the whole
/// analysis (case 1 and case 2, Λ = 30, θ = 20; tolerance 1e-6 as for CQUAD2).
#[test]
fn cquad4_angle_sensitivities_match_central_differences() {
    let text = format!(
        "{HEAD}[[cases]]\nlayup = [\"case1\", \"case2\"]\nskin_element = \"cquad4\"\nsweep_deg = 30\nfiber_deg = 20\n"
    );
    let s = Study::parse(&text, "q4.toml", std::path::Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let r = run(&s, &RunOptions::default(), &mut ()).results;
    for (c, spec) in r.iter().zip(&s.cases) {
        assert!(c.sensitivity_note.is_none(), "{}: {:?}", c.case, c.sensitivity_note);
        let analytic = c.sensitivities["dq_psi_d_fiber_deg"].expect("a CQUAD4 angle derivative");
        let q = |dx: f64| {
            let mut d = spec.clone();
            d.fiber_deg = Some(20.0 + dx);
            wingdiv_study::run_case(&s, &d).q_psi.expect("diverges")
        };
        let (h1, h2) = (0.01, 0.02);
        let reference = (4.0 * (q(h1) - q(-h1)) / (2.0 * h1) - (q(h2) - q(-h2)) / (2.0 * h2)) / 3.0;
        let rel = (analytic - reference).abs() / reference.abs();
        eprintln!(
            "{} fiber_deg (CQUAD4): adjoint {analytic:.12e}, central differences {reference:.12e}, rel {rel:.1e}",
            c.case
        );
        assert!(rel < 1e-6, "{}: {analytic} vs {reference} ({rel:.2e})", c.case);
    }
}

#[test]
fn sensitivities_are_empty_where_they_do_not_apply_and_named_in_the_table() {
    let r = results(
        "[[cases]]\nlayup = \"aluminum\"\nsweep_deg = 30\n[[cases]]\nlayup = \"case1\"\nskin_element = \"cquad4\"\nsweep_deg = 30\nfiber_deg = 20\n",
    );
    assert_eq!(r.len(), 2);
    for c in &r {
        assert_eq!(c.sensitivities.len(), 3, "{}", c.case);
    }
    assert!(
        r[0].sensitivities.values().all(Option::is_none),
        "aluminum: {:?}",
        r[0].sensitivities
    );
    assert!(r[0].sensitivity_note.is_none());
    assert!(
        r[1].sensitivities.values().all(Option::is_some),
        "CQUAD4: {:?} ({:?})",
        r[1].sensitivities,
        r[1].sensitivity_note
    );
    // The columns, by name, after the divergence columns.
    let refs: Vec<&CaseResult> = r.iter().collect();
    let csv = wingdiv_viz::tables::csv_string(&refs);
    let header = csv.lines().next().expect("header");
    assert!(
        header.contains(",ratio,dq_psi_d_fiber_deg,dq_psi_d_ply1_deg,dq_psi_d_ply9_deg,"),
        "{header}"
    );
    // An unknown parameter is refused with its line.
    let bad = HEAD.replace("\"ply9_deg\"]", "\"ply9_deg\", \"spar_deg\"]") + "[[cases]]\nlayup = \"case1\"\n";
    let e = Study::parse(&bad, "s.toml", std::path::Path::new(".")).expect_err("refused");
    assert!(
        e.to_string().contains("line 11") && e.to_string().contains("'spar_deg' is not a parameter"),
        "{e}"
    );
}

#[test]
fn a_repeated_root_is_detected() {
    let root = |q: f64, imag: f64| Root {
        q,
        imag,
        kind: if imag == 0.0 {
            RootKind::Divergence
        } else {
            RootKind::Complex
        },
        mode: Vec::new(),
        residual: 0.0,
        operator_residual: 0.0,
        converged: true,
    };
    let roots = Roots {
        roots: vec![root(2.0, 0.0), root(2.0 * (1.0 + 1e-9), 0.0), root(5.0, 1.0)],
    };
    assert!(root_separation(&roots, 2.0) < wingdiv_study::sensitivity::REPEATED_ROOT);
    let apart = Roots {
        roots: vec![root(2.0, 0.0), root(2.5, 0.0), root(2.0, 0.3)],
    };
    let s = root_separation(&apart, 2.0);
    // 1/2.5 vs 1/2: 0.2 relative; the complex pair 1/(2 + 0.3 i) is 0.148 away
    assert!((s - 0.3f64 / (4.0f64 + 0.09).sqrt()).abs() < 1e-12, "{s}");
}
