//! Analytic flutter sensitivities (issue 17): `dU_F/dp` and `df_F/dp` of the lowest flutter
//! crossing of a study case (`dflutter_speed_d_<name>`, `dflutter_hz_d_<name>`), from the PK
//! eigenvalue derivative with the modal basis' derivative (Nelson's normalisation) and the
//! doublet lattice's `dQ_hh` (`wingdiv_study`'s `flutter_sensitivity`), against central finite
//! differences of the whole analysis (natural modes, Q_hh table, PK, crossing: study runs at
//! p +- h).
//!
//! Reference: the finite differences, Richardson-extrapolated from steps h and 2h (0.02 and
//! 0.04 deg for angles, 1e-3 and 2e-3 relative for sizes: truncation O(h^4), negligible).
//! The PK iteration is converged to eps = 1e-12 in k and each crossing bisected until
//! |g| <= 1e-12, so a crossing carries about 1e-10 of round-off, 1e-8 of the derivative after
//! the division by h. Tolerance: the issue's 1e-6 relative (of the larger of the derivative
//! and U_F per unit parameter, for a parameter that hardly moves the crossing); measured
//! 2.7e-12 to 3.4e-8 (U_F 723 and 1471 ft/s). Cases: the
//! thesis' flutter setup (8 modes, 2 x 8 boxes per bay, the 13-k table, linear in k) on case 1
//! at 15 deg forward sweep and θ = 20, and the aluminum wing at 30 deg, with structural
//! damping g = 0.02 on case 1 (the modal damping moves with the frequencies): the fiber
//! angle, a region's angle, a member size that moves mass and stiffness (the ply thickness,
//! the skin thickness of the aluminum wing) and one that moves stiffness and mass of rods
//! (the spar-cap area).

use wingdiv_core::results::CaseResult;
use wingdiv_elements as _;
use wingdiv_plugins as _;
use wingdiv_study::{RunOptions, Study, run};

fn head(sensitivities: &[&str], damping: f64) -> String {
    format!(
        r#"
name = "flutter-sensitivity"
[model]
source = "thesis"
[flight]
density = 0.002377
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
sinks = ["tables"]
flutter = true
sensitivities = {sensitivities:?}
[flutter]
velocities = {{ from = 100, to = 2500, step = 50 }}
modes = 8
boxes = [2, 8]
k = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5]
eps = 1e-12
damping = {damping}
[aero_settings]
thesis-lattice = {{ aligned_limit = true }}
"#
    )
}

fn study(text: &str) -> Study {
    Study::parse(text, "flutter-sensitivity.toml", std::path::Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

fn results(s: &Study) -> Vec<CaseResult> {
    let sum = run(s, &RunOptions::default(), &mut ());
    for r in &sum.results {
        assert!(r.error.is_none(), "{}: {:?}", r.case, r.error);
    }
    sum.results
}

/// (U_F ft/s, f_F Hz) of a case.
fn crossing(r: &CaseResult) -> (f64, f64) {
    (
        r.flutter_speed.unwrap_or_else(|| panic!("{}: no flutter", r.case)),
        r.flutter_hz.expect("a frequency"),
    )
}

/// Richardson central differences of (U_F, f_F) from a function of the step.
fn fd(at: &dyn Fn(f64) -> (f64, f64), h: f64) -> (f64, f64) {
    let d = |h: f64| {
        let (p, m) = (at(h), at(-h));
        ((p.0 - m.0) / (2.0 * h), (p.1 - m.1) / (2.0 * h))
    };
    let (a, b) = (d(h), d(2.0 * h));
    ((4.0 * a.0 - b.0) / 3.0, (4.0 * a.1 - b.1) / 3.0)
}

fn check(r: &CaseResult, name: &str, reference: (f64, f64), scale: f64, worst: &mut f64) {
    let (u, f) = crossing(r);
    let get = |col: String| {
        r.sensitivities
            .get(&col)
            .copied()
            .flatten()
            .unwrap_or_else(|| panic!("{}: no {col} ({:?})", r.case, r.sensitivity_note))
    };
    let du = get(format!("dflutter_speed_d_{name}"));
    let df = get(format!("dflutter_hz_d_{name}"));
    let eu = (du - reference.0).abs() / reference.0.abs().max(u / scale);
    let ef = (df - reference.1).abs() / reference.1.abs().max(f / scale);
    eprintln!(
        "{} {name}: dU_F {du:.10e} (FD {:.10e}, {eu:.1e}), df_F {df:.10e} (FD {:.10e}, {ef:.1e})",
        r.case, reference.0, reference.1
    );
    *worst = worst.max(eu).max(ef);
    assert!(eu < 1e-6 && ef < 1e-6, "{} {name}: {eu:.2e} {ef:.2e}", r.case);
}

#[test]
fn flutter_sensitivities_match_central_differences() {
    let mut worst: f64 = 0.0;
    let dims = serde_json::to_value(wingdiv_core::generate::bannerman::WingDimensions::default()).expect("json");
    for (layup, sweep, damping, names) in [
        (
            "case1",
            15.0,
            0.02,
            vec!["fiber_deg", "fiber_deg_r1_of_2", "t_ply_in", "a_spar_cap_in2"],
        ),
        ("aluminum", 30.0, 0.0, vec!["t_skin_al_in", "a_spar_cap_in2"]),
    ] {
        let h = head(&names, damping);
        let case =
            format!("[[cases]]\nlayup = \"{layup}\"\nskin_element = \"cquad2\"\nsweep_deg = {sweep}\nfiber_deg = 20\n");
        let s = study(&format!("{h}{case}"));
        let base = results(&s);
        let r = &base[0];
        let spec = s.cases[0].clone();
        let (u, _) = crossing(r);
        eprintln!("{}: U_F {u} ft/s, note {:?}", r.case, r.sensitivity_note);
        for name in &names {
            let reference = if name.starts_with("fiber_deg_r") {
                fd(
                    &|dx| {
                        let mut c = spec.clone();
                        c.region_fiber_deg = vec![20.0 + dx, 20.0];
                        crossing(&wingdiv_study::run_case(&s, &c))
                    },
                    0.02,
                )
            } else if *name == "fiber_deg" {
                fd(
                    &|dx| {
                        let mut c = spec.clone();
                        c.fiber_deg = Some(20.0 + dx);
                        crossing(&wingdiv_study::run_case(&s, &c))
                    },
                    0.02,
                )
            } else {
                let v = dims[name].as_f64().expect("a number");
                let at = |dx: f64| {
                    let mut c = spec.clone();
                    c.params.insert(name.to_string(), v + dx);
                    crossing(&wingdiv_study::run_case(&s, &c))
                };
                fd(&at, 1e-3 * v)
            };
            let scale = if name.starts_with("fiber") {
                1.0
            } else {
                dims[name].as_f64().unwrap_or(1.0)
            };
            check(r, name, reference, scale, &mut worst);
        }
    }
    eprintln!("worst relative difference {worst:.1e}");
}

/// The columns in results.csv (after `dq_psi_d_<name>`'s, by name), and the K method, which
/// has no velocity to differentiate at a fixed k: its columns are empty, with a note.
#[test]
fn flutter_sensitivity_columns_and_the_k_method() {
    let case = "[[cases]]\nlayup = \"case1\"\nskin_element = \"cquad2\"\nsweep_deg = 15\nfiber_deg = 20\n";
    let s = study(&format!("{}{case}", head(&["fiber_deg"], 0.0)));
    let r = results(&s);
    let csv = wingdiv_viz::tables::csv_string(&r.iter().collect::<Vec<_>>());
    let header = csv.lines().next().expect("header");
    assert!(
        header.contains("flutter_speed,flutter_speed_fts,flutter_hz,dflutter_hz_d_fiber_deg,dflutter_speed_d_fiber_deg,dq_psi_d_fiber_deg"),
        "{header}"
    );
    let k = head(&["fiber_deg"], 0.0).replace("eps = 1e-12", "eps = 1e-12\nmethod = \"k\"");
    let r = results(&study(&format!("{k}{case}")));
    assert!(r[0].sensitivities["dflutter_speed_d_fiber_deg"].is_none());
    assert!(
        r[0].sensitivities["dq_psi_d_fiber_deg"].is_some(),
        "the divergence sensitivity stays"
    );
    let note = r[0].sensitivity_note.as_deref().unwrap_or("");
    assert!(note.contains("only the PK and PKNL methods"), "{note}");
}

/// A refined wing (the thesis' 6 bays, each 2 elements along the span, 12 modes; case 1
/// CQUAD2 skins at θ = 20, 30 deg forward sweep: U_D 9113, U_F 869 ft/s; finer chordwise
/// meshes put skin-panel modes among the lowest, which the spar-cap spline does not see, and
/// no flutter below 2500 ft/s): the divergence and flutter sensitivities in the fiber angle, one
/// region's angle (the third of four) and the ply thickness against Richardson central
/// differences of the whole analysis, as on the thesis wing (same steps; tolerance 1e-6
/// relative, of the larger of the derivative and the quantity per unit parameter; measured
/// 2e-11 to 4.9e-9).
#[test]
fn sensitivities_on_a_refined_wing_match_central_differences() {
    let names = ["fiber_deg", "fiber_deg_r3_of_4", "t_ply_in"];
    let h = head(&names, 0.0)
        .replace(
            "[flight]",
            "[model.thesis]\nspan_subdiv = 2\nchord_subdiv = 1\n[flight]",
        )
        .replace("modes = 8", "modes = 12");
    let case = "[[cases]]\nlayup = \"case1\"\nskin_element = \"cquad2\"\nsweep_deg = 30\nfiber_deg = 20\n";
    let s = study(&format!("{h}{case}"));
    let r = &results(&s)[0];
    let spec = s.cases[0].clone();
    let v0 = wingdiv_core::generate::bannerman::WingDimensions::default().t_ply_in;
    let at = |name: &str, dx: f64| {
        let mut c = spec.clone();
        match name {
            "fiber_deg" => c.fiber_deg = Some(20.0 + dx),
            "fiber_deg_r3_of_4" => c.region_fiber_deg = (0..4).map(|j| 20.0 + if j == 2 { dx } else { 0.0 }).collect(),
            _ => {
                c.params.insert(name.to_string(), v0 + dx);
            }
        }
        wingdiv_study::run_case(&s, &c)
    };
    let (u, _) = crossing(r);
    let q = r.q_psi.expect("diverges");
    eprintln!("refined: q_D {q} psi, U_F {u} ft/s, note {:?}", r.sensitivity_note);
    let mut worst: f64 = 0.0;
    for name in names {
        let step = if name == "t_ply_in" { 1e-3 * v0 } else { 0.02 };
        let scale = if name == "t_ply_in" { v0 } else { 1.0 };
        let both = |dx: f64| {
            let c = at(name, dx);
            let (uf, ff) = crossing(&c);
            (uf, ff, c.q_psi.expect("diverges"))
        };
        let d = |h: f64| {
            let (p, m) = (both(h), both(-h));
            [
                (p.0 - m.0) / (2.0 * h),
                (p.1 - m.1) / (2.0 * h),
                (p.2 - m.2) / (2.0 * h),
            ]
        };
        let (a, b) = (d(step), d(2.0 * step));
        let fd: Vec<f64> = (0..3).map(|i| (4.0 * a[i] - b[i]) / 3.0).collect();
        check(r, name, (fd[0], fd[1]), scale, &mut worst);
        let dq = r.sensitivities[&format!("dq_psi_d_{name}")].expect("a divergence derivative");
        let e = (dq - fd[2]).abs() / fd[2].abs().max(q / scale);
        eprintln!("refined dq_psi/d{name}: {dq:.10e} (FD {:.10e}, {e:.1e})", fd[2]);
        worst = worst.max(e);
        assert!(e < 1e-6, "{name}: {e:.2e}");
    }
    eprintln!("worst relative difference {worst:.1e}");
}
