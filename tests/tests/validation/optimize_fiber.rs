//! The layup optimiser (issue 17): `wingdiv_study::optimize` (SLSQP with the analytic
//! divergence sensitivities) on `examples/optimize_fiber.toml`, against the thesis' own answer,
//! its 5-degree grid of fiber angles.
//!
//! Reference: the same cases run at θ = 0, 5, ..., 50 deg (the built-in study's grid); the
//! optimum over the same range must be at least the grid's best (a continuous optimum is never
//! below a grid point; tolerance 1e-9 relative, round-off), and lie within one grid step of the
//! best grid point or beat it. At the optimum the projected gradient of U_D is below 1e-3
//! ft/s per degree (SLSQP's ftol 1e-8 on U_D ~ 1e4 ft/s leaves less), unless the speed limit
//! caps it. Cases: 15 and 35 deg forward sweep, cases 1 and 2.

use std::path::Path;
use wingdiv_elements as _;
use wingdiv_plugins as _;
use wingdiv_study::optimize::optimize;
use wingdiv_study::{RunOptions, Study, run};

fn example() -> (String, Study) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_fiber.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let text = text.replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = [15, 35]");
    let s = Study::parse(&text, "optimize_fiber.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    (text, s)
}

#[test]
fn fiber_optimum_is_at_least_the_best_of_the_thesis_grid() {
    let (text, study) = example();
    assert_eq!(study.cases.len(), 4);
    let report = optimize(&study, false, &mut |l| eprintln!("{l}")).unwrap_or_else(|e| panic!("{e}"));
    let limit = report.speed_limit_fts;
    // The grid: the same cases at every 5 degrees.
    let grid_text = text
        .replace("fiber_deg = 0\n", "fiber_deg = { from = 0, to = 50, step = 5 }\n")
        .replace("sensitivities = [\"fiber_deg\"]", "sensitivities = []");
    let grid = Study::parse(&grid_text, "grid.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let rows = run(&grid, &RunOptions::default(), &mut ()).results;
    for (c, spec) in report.cases.iter().zip(&study.cases) {
        let best = c
            .best
            .and_then(|b| c.runs.get(b))
            .unwrap_or_else(|| panic!("{}: {:?}", c.case, c.error));
        let grid_best = rows
            .iter()
            .filter(|r| r.layup == spec.layup.kinds().1 && r.sweep_deg == spec.sweep_deg)
            .map(|r| (r.fiber_deg.unwrap_or(0.0), r.speed_fts.unwrap_or(limit).min(limit)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("grid rows");
        eprintln!(
            "{}: optimum θ = {:.4} deg, U_D {:.3} ft/s ({} evaluations, |P grad| {:.1e}); grid best θ = {} deg, {:.3} ft/s",
            c.case,
            best.x[0],
            best.capped_speed_fts,
            best.evaluations,
            best.projected_gradient_norm,
            grid_best.0,
            grid_best.1
        );
        assert!((0.0..=50.0).contains(&best.x[0]), "{}: outside the bounds", c.case);
        assert!(
            best.capped_speed_fts >= grid_best.1 * (1.0 - 1e-9),
            "{}: optimum {} below the grid's {}",
            c.case,
            best.capped_speed_fts,
            grid_best.1
        );
        if !best.divergence_eliminated {
            assert!(
                best.projected_gradient_norm < 1e-3,
                "{}: projected gradient {}",
                c.case,
                best.projected_gradient_norm
            );
        }
        assert!(
            best.evaluations >= 1 && best.error.is_none(),
            "{}: {:?}",
            c.case,
            best.error
        );
    }
    // history.csv: one row per evaluation of every run.
    let csv = wingdiv_study::optimize::history_csv(&report);
    let n: usize = report.cases.iter().flat_map(|c| &c.runs).map(|r| r.evaluations).sum();
    assert_eq!(csv.lines().count(), n + 1, "{csv}");
    assert!(csv.starts_with(
        "case,start,evaluation,fiber_deg,q_psi,speed_fts,capped_speed_fts,gradient_norm,flutter_speed_fts,flutter_hz,\
         objective_fts,mass_ratio\n"
    ));
}

#[test]
fn optimize_table_errors_name_their_line() {
    let (text, _) = example();
    let parse = |t: &str| {
        Study::parse(t, "o.toml", Path::new("."))
            .expect_err("refused")
            .to_string()
    };
    let line_of = |t: &str, key: &str| t[..t.find(key).expect("key")].matches('\n').count() + 1;
    let bad = text.replace(
        "variables = [\"fiber_deg\"]",
        "variables = [\"fiber_deg\", \"ply2_deg\"]",
    );
    let e = parse(&bad);
    assert!(
        e.contains(&format!("line {}", line_of(&bad, "variables"))) && e.contains("either it alone"),
        "{e}"
    );
    let bad = text.replace("starts = [0, 25, 50]", "starts = [0, 25, 60]");
    assert!(parse(&bad).contains("outside the bounds"), "{}", parse(&bad));
    let bad = text.replace("max_evaluations = 60", "max_evaluations = 60\nobjective = \"flutter\"");
    let e = parse(&bad);
    assert!(
        e.contains("expected \"divergence\"") && e.contains(&format!("line {}", line_of(&bad, "objective"))),
        "{e}"
    );
    // the flutter objective and constraint need the flutter analysis
    let bad = text.replace(
        "max_evaluations = 60",
        "max_evaluations = 60\nmin_flutter_speed = 900.0",
    );
    let e = parse(&bad);
    assert!(
        e.contains("needs the flutter analysis") && e.contains(&format!("line {}", line_of(&bad, "min_flutter_speed"))),
        "{e}"
    );
    let bad = text.replace("variables = [\"fiber_deg\"]", "variables = [\"spar_deg\"]");
    assert!(
        parse(&bad).contains("'spar_deg' is not a design variable"),
        "{}",
        parse(&bad)
    );
}

/// Per-region designs (`examples/optimize_regions.toml`: root, middle and tip thirds, each
/// with its own θ, neighbours at most 15 deg apart) on case 2 at Λ = 35: the limit holds at
/// the optimum (SLSQP's constraints, to 1e-6 deg), and the optimum is at least the one-angle
/// optimum (the uniform designs are among the region designs and the starts are uniform).
#[test]
fn region_optimum_respects_the_change_limit_and_beats_one_angle() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_regions.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let one_case = |t: &str| {
        t.replace("layup = [\"case1\", \"case2\"]", "layup = \"case2\"")
            .replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = 35")
    };
    let regions = Study::parse(&one_case(&text), "r.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let uniform_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_fiber.toml");
    let uniform_text =
        std::fs::read_to_string(&uniform_path).unwrap_or_else(|e| panic!("{}: {e}", uniform_path.display()));
    let uniform = Study::parse(&one_case(&uniform_text), "u.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((regions.cases.len(), uniform.cases.len()), (1, 1));
    let best = |s: &Study| {
        let r = optimize(s, false, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
        let c = &r.cases[0];
        c.runs[c.best.unwrap_or_else(|| panic!("{:?}", c.error))].clone()
    };
    let (r, u) = (best(&regions), best(&uniform));
    eprintln!(
        "regions θ = {:?}: U_D {:.3} ft/s (max change {:?} deg); one angle θ = {:?}: {:.3} ft/s",
        r.x, r.capped_speed_fts, r.region_change_deg, u.x, u.capped_speed_fts
    );
    assert_eq!(r.x.len(), 3);
    assert!(
        r.region_change_deg.is_some_and(|d| d <= 15.0 + 1e-6),
        "{:?}",
        r.region_change_deg
    );
    assert!(
        r.capped_speed_fts >= u.capped_speed_fts * (1.0 - 1e-6),
        "{} < {}",
        r.capped_speed_fts,
        u.capped_speed_fts
    );
    // regions without variables = ["fiber_deg"] are refused with their line
    let bad = text.replace("variables = [\"fiber_deg\"]", "variables = [\"ply1_deg\"]");
    let e = Study::parse(&bad, "r.toml", Path::new("."))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("per-region designs take variables"), "{e}");
    let many = Study::parse(&text.replace("regions = 3 ", "regions = 7 "), "r.toml", Path::new(".")).expect("parses");
    let e = optimize(&many, false, &mut |_| {}).expect_err("refused");
    assert!(e.contains("regions = 7") && e.contains("6 bays"), "{e}");
}

/// The flutter objective (`examples/optimize_flutter.toml`: maximise min(U_D, U_F) over θ in
/// [0, 50] with the analytic dU_F/dθ) on case 1 at 15 deg forward sweep, flutter-limited at
/// its optimum (the built-in study's "Divergence and flutter"): the optimum is at least the
/// best of the 5-degree grid of min(U_D, U_F) from the same study (tolerance 1e-9 relative,
/// round-off: the grid points are designs SLSQP could stop at), its U_F and U_D are those of a
/// plain study run at the optimum (1e-9), and at an optimum limited by one speed that
/// speed's projected gradient is below 1e-2 ft/s per degree (SLSQP's ftol 1e-8 on U ~ 1e3
/// ft/s). Then the flutter constraint: maximising U_D alone on case 2 at 25 deg (unconstrained
/// optimum θ = 19.5 deg, U_D 1649 ft/s, U_F 1143 ft/s) with min_flutter_speed = 1200 ft/s
/// (met for θ between about 22 and 36 deg, and below 10: the 2.5-degree grid) ends on the
/// constraint's edge: U_F = 1200 ft/s (to 1e-4), θ between 20 and 25 deg, U_D below the
/// unconstrained optimum. 1200 ft/s is a listed velocity: the crossing sits on a row, where
/// the rows' damping (converged to the sweep's eps) and the refinement's may disagree in sign;
/// the refinement re-solves the bracket's ends and moves it (a bracket closed on the row
/// would have no derivative).
#[test]
fn flutter_optimum_is_at_least_the_best_of_the_grid_and_the_constraint_holds() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_flutter.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let one = text
        .replace("layup = [\"case1\", \"case2\"]", "layup = \"case1\"")
        .replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = 15");
    let study = Study::parse(&one, "f.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let report = optimize(&study, false, &mut |l| eprintln!("{l}")).unwrap_or_else(|e| panic!("{e}"));
    let c = &report.cases[0];
    let best = &c.runs[c.best.unwrap_or_else(|| panic!("{:?}", c.error))];
    let limit = report.speed_limit_fts;
    let grid_text = one
        .replace("fiber_deg = 0\n", "fiber_deg = { from = 0, to = 50, step = 5 }\n")
        .replace("sensitivities = [\"fiber_deg\"]", "sensitivities = []");
    let grid = Study::parse(&grid_text, "grid.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let rows = run(&grid, &RunOptions::default(), &mut ()).results;
    let lower = |r: &wingdiv_core::results::CaseResult| {
        r.speed_fts
            .unwrap_or(limit)
            .min(r.flutter_speed_fts.unwrap_or(limit))
            .min(limit)
    };
    let grid_best = rows
        .iter()
        .map(|r| (r.fiber_deg.unwrap_or(0.0), lower(r)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("grid rows");
    eprintln!(
        "optimum θ = {:.4} deg: min(U_D, U_F) {:.3} ft/s (U_D {:?}, U_F {:?}, {} evaluations, stationarity {:.1e}); grid \
         best θ = {} deg, {:.3} ft/s",
        best.x[0],
        best.objective_fts,
        best.speed_fts,
        best.flutter_speed_fts,
        best.evaluations,
        best.projected_gradient_norm,
        grid_best.0,
        grid_best.1
    );
    assert!(
        best.objective_fts >= grid_best.1 * (1.0 - 1e-9),
        "{} < {}",
        best.objective_fts,
        grid_best.1
    );
    let mut at = study.cases[0].clone();
    at.fiber_deg = Some(best.x[0]);
    let plain = wingdiv_study::run_case(&study, &at);
    assert!((lower(&plain) - best.objective_fts).abs() <= 1e-9 * best.objective_fts);
    let (d, f) = (
        best.capped_speed_fts,
        best.flutter_speed_fts.unwrap_or(limit).min(limit),
    );
    if (d - f).abs() > 1e-3 * d && (0.0..50.0).contains(&best.x[0]) && best.x[0] > 0.0 {
        assert!(best.projected_gradient_norm < 1e-2, "{}", best.projected_gradient_norm);
    }
    // the constraint
    let two = text
        .replace("layup = [\"case1\", \"case2\"]", "layup = \"case2\"")
        .replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = 25")
        .replace(
            "objective = \"divergence_and_flutter\"",
            "objective = \"divergence\"\nmin_flutter_speed = 1200.0",
        );
    let constrained = Study::parse(&two, "c.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let free = Study::parse(&two.replace("min_flutter_speed = 1200.0", ""), "u.toml", Path::new("."))
        .unwrap_or_else(|e| panic!("{e}"));
    let pick = |s: &Study| {
        let r = optimize(s, false, &mut |l| eprintln!("{l}")).unwrap_or_else(|e| panic!("{e}"));
        let c = &r.cases[0];
        c.runs[c.best.unwrap_or_else(|| panic!("{:?}", c.error))].clone()
    };
    let (cb, fb) = (pick(&constrained), pick(&free));
    eprintln!(
        "constrained θ = {:.4}: U_D {:?}, U_F {:?}; unconstrained θ = {:.4}: U_D {:?}",
        cb.x[0], cb.speed_fts, cb.flutter_speed_fts, fb.x[0], fb.speed_fts
    );
    assert_eq!(cb.flutter_constraint_met, Some(true), "{cb:?}");
    let uf = cb.flutter_speed_fts.expect("flutter in range");
    assert!(
        (uf - 1200.0).abs() <= 1e-4 * 1200.0,
        "the constraint is active: U_F {uf}"
    );
    assert!((20.0..25.0).contains(&cb.x[0]), "{:?}", cb.x);
    assert!(
        cb.capped_speed_fts < fb.capped_speed_fts,
        "{} vs {}",
        cb.capped_speed_fts,
        fb.capped_speed_fts
    );
}

/// Member sizes with the mass constraint (`examples/optimize_sizes.toml`: fiber angle, ply
/// thickness and spar-cap area of case 2 at no more than the thesis wing's mass) at 35 deg
/// forward sweep: the optimum meets the constraint (to 1e-6, SLSQP's feasibility), its U_D is
/// at least the one-angle optimum at the thesis' sizes (that design is feasible: the angle
/// does not move the mass), and the mass gradient is exact: the lumped mass is linear in the
/// sizes, so between any two evaluations the change of the mass ratio is its gradient times
/// the change of the design (to 1e-9).
#[test]
fn size_optimum_meets_the_mass_constraint_and_beats_one_angle() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_sizes.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let one = text.replace("sweep_deg = [15, 25, 35, 45]", "sweep_deg = 35");
    let study = Study::parse(&one, "s.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let report = optimize(&study, false, &mut |l| eprintln!("{l}")).unwrap_or_else(|e| panic!("{e}"));
    let c = &report.cases[0];
    let best = &c.runs[c.best.unwrap_or_else(|| panic!("{:?}", c.error))];
    let uniform_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_fiber.toml");
    let uniform_text =
        std::fs::read_to_string(&uniform_path).unwrap_or_else(|e| panic!("{}: {e}", uniform_path.display()));
    let uniform = Study::parse(
        &uniform_text
            .replace("layup = [\"case1\", \"case2\"]", "layup = \"case2\"")
            .replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = 35"),
        "u.toml",
        Path::new("."),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let u = optimize(&uniform, false, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let ub = &u.cases[0].runs[u.cases[0].best.expect("a run")];
    eprintln!(
        "sizes: x = {:?}, U_D {:.3} ft/s, mass ratio {:?}, {} evaluations ({}); one angle: θ = {:?}, {:.3} ft/s",
        best.x, best.capped_speed_fts, best.mass_ratio, best.evaluations, best.status, ub.x, ub.capped_speed_fts
    );
    let ratio = best.mass_ratio.expect("a mass ratio");
    assert!(ratio <= 1.0 + 1e-6, "mass ratio {ratio}");
    assert!(
        best.capped_speed_fts >= ub.capped_speed_fts * (1.0 - 1e-6),
        "{} < {}",
        best.capped_speed_fts,
        ub.capped_speed_fts
    );
    let h = &best.history;
    assert!(h.len() >= 2);
    for w in h.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let predicted: f64 = a
            .mass_ratio_gradient
            .iter()
            .zip(a.x.iter().zip(&b.x))
            .map(|(g, (x0, x1))| g * (x1 - x0))
            .sum();
        let actual = b.mass_ratio.expect("ratio") - a.mass_ratio.expect("ratio");
        assert!((predicted - actual).abs() <= 1e-9, "{predicted} vs {actual}");
    }
    // member sizes need bounds per variable
    let bad = text.replace("lower = [0.0, 0.004, 0.1]", "lower = 0.0");
    let e = Study::parse(&bad, "s.toml", Path::new("."))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("one per variable"), "{e}");
}

/// Per-ply designs (`examples/optimize_plies.toml`: all ten ply angles, from case 2's thesis
/// layup at θ = 0 and 20) on case 2 at 35 deg forward sweep: the optimum is at least the
/// one-angle optimum (that design, seven plies at θ and the fixed 90/45/-45, is among the
/// per-ply designs; tolerance 1e-6), and no start ends above the bounds.
#[test]
fn ply_optimum_beats_one_angle() {
    let one_case = |t: &str| {
        t.replace("layup = [\"case1\", \"case2\"]", "layup = \"case2\"")
            .replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = 35")
    };
    let read = |name: &str| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples").join(name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Study::parse(&one_case(&text), name, Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
    };
    let best = |s: &Study| {
        let r = optimize(s, false, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
        let c = &r.cases[0];
        c.runs[c.best.unwrap_or_else(|| panic!("{:?}", c.error))].clone()
    };
    let (p, u) = (best(&read("optimize_plies.toml")), best(&read("optimize_fiber.toml")));
    eprintln!(
        "plies {:?}: U_D {:.3} ft/s ({} evaluations); one angle θ = {:?}: {:.3} ft/s",
        p.x.iter().map(|v| (v * 100.0).round() / 100.0).collect::<Vec<_>>(),
        p.capped_speed_fts,
        p.evaluations,
        u.x,
        u.capped_speed_fts
    );
    assert_eq!(p.x.len(), 10);
    assert!(p.x.iter().all(|v| (-90.0..=90.0).contains(v)), "{:?}", p.x);
    assert!(
        p.capped_speed_fts >= u.capped_speed_fts * (1.0 - 1e-6),
        "{} < {}",
        p.capped_speed_fts,
        u.capped_speed_fts
    );
}
