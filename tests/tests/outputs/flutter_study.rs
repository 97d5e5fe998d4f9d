//! Flutter in a study (issue 16, "in studies and recordings"): `[output] flutter = true` and
//! the `[flutter]` table on the generated thesis wing, its columns in results.csv, the
//! `/case/flutter` channel of the MCAP recording, the replay, and the divergence cross-check.
//!
//! Study: the thesis wing (generator, mass model: aluminum 0.100 lb/in³, graphite/epoxy
//! 0.057 lb/in³), CQUAD2 skins, thesis lattice and indirect spline for the divergence root;
//! flutter by the doublet lattice (quartic kernel) on the thesis outline refined to 2 strips per
//! bay and 8 chordwise boxes with the plate spline through the upper spar-cap grids, PK at sea
//! level, M 0.
//!
//! Checked:
//! - **against NASTRAN-95** (`tests/data/flutter/thesis_n95.json`, made by
//!   `tools/reference/flutter/thesis_n95.py`: the study's own exported structure with CAERO1
//!   boxes on the same outline and SPLINE1 through the same 14 grids, APP AERO SOL 10, PK, FEER):
//!   aluminum Λ = 0 and 30, case 1 Λ = 15 at θ = 0 and 20, with the doublet lattice's parabolic
//!   kernel and IMETH S over the deck's k list, as NASTRAN-95 runs. Natural frequencies to
//!   1e-5 (measured 6e-6: the exported RHO has 5 digits); U_F to the issue's 0.5 % (measured
//!   1.3e-3 at most: NASTRAN-95's crossings are linear interpolations between rows 50 ft/s
//!   apart, wingdiv's root-found), f_F to 1 % (measured 9e-4), U_D to 0.5 % (measured 1.5e-3);
//!   the case NASTRAN-95 finds no flutter for in range (case 1, θ = 0) has none here either;
//! - **divergence cross-check** (the issue's "divergence speed within 0.5 % of the SOL 144
//!   root"): the flutter basis' zero-frequency crossing of the forward-swept (30 deg)
//!   aluminum and case-1 (θ = 0) wings against the static divergence root of the *whole*
//!   structure (no modal truncation) with the same refined lattice, plate spline and the
//!   doublet lattice's steady limit, computed here independently of the flutter code
//!   (`AeroelasticSystem` dense roots). Measured 2.4e-4 (aluminum) and 2.9e-4 (case 1);
//!   tolerance 1e-3, inside the issue's 0.5 %: the only difference is the modal truncation
//!   to 16 modes (both measured gaps lie above the whole structure's root, by 3e-4), and a
//!   wrong spline row, box point or aero sign moves q_D by percents;
//! - results.csv carries `flutter_speed`, `flutter_speed_fts`, `flutter_hz` equal to
//!   results.json's numbers, and an aft-swept composite case flutters without diverging;
//! - every `/case/flutter` message validates against its channel's schema (boon), and the
//!   replay rebuilds results.csv, results.json, report.md and the figures byte for byte,
//!   with the flutter analyses (branches, crossings, mode shape) equal;
//! - the report has the "Divergence and flutter" section and a `flutter_case1_L30` figure;
//! - a `[flutter]` table without `[output] flutter = true`, `flutter = true` without the
//!   table, and an unknown method are errors naming their line.

use super::mcap_recording::{same_files, scratch, validate};
use wingdiv_aero::divergence::AeroelasticSystem;
use wingdiv_aero::spline::{PlateSpline, SplineSet};
use wingdiv_core::error::ErrorClass;
use wingdiv_core::results::Fanout;
use wingdiv_study::sol144::{BoxPoints, build_splines};
use wingdiv_study::{RunOptions, Study, case_system, run, thesis_lattice_with};
use wingdiv_viz::mcap_sink::{self, McapObserver, mcap, schemas};
use wingdiv_viz::{OutputObserver, Sinks, read_recording};

const STUDY: &str = r#"
name = "flutter-study"
[model]
source = "thesis"
[flight]
density = 0.002377
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
sinks = ["tables", "plots", "report", "mcap"]
flutter = true
natural_modes = 2
[flutter]
velocities = { from = 100, to = 2500, step = 100 }
modes = 16
boxes = [2, 8]
k = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5]
[aero_settings]
thesis-lattice = { aligned_limit = true }
[[cases]]
combine = "zip"
layup = ["aluminum", "case1", "case1"]
skin_element = "cquad2"
sweep_deg = [30, 30, -15]
fiber_deg = [0, 0, 20]
"#;

fn study(dir: &std::path::Path) -> Study {
    let mut s = Study::parse(STUDY, "flutter-study.toml", std::path::Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    s.info.output_dir = dir.display().to_string();
    s
}

#[test]
fn study_flutter_columns_recording_replay_and_divergence_cross_check() {
    let dir = scratch("flutter-study");
    let original = dir.join("run");
    let study = study(&original);
    let outputs = OutputObserver::new(&original, Sinks::all());
    let written = outputs.outcome();
    let mut sinks = Fanout::new().with(outputs).with(McapObserver::new(&original));
    let summary = run(&study, &RunOptions::default(), &mut sinks);
    drop(sinks);
    let files = match written.lock().expect("lock").take() {
        Some(Ok(f)) => f,
        other => panic!("outputs: {other:?}"),
    };
    assert_eq!(summary.results.len(), 3);
    for r in &summary.results {
        assert!(r.error.is_none(), "{}: {:?}", r.case, r.error);
        assert!(r.flutter.is_some(), "{}: no flutter analysis", r.case);
    }

    // The divergence cross-check: whole structure, same refined lattice and spline, the
    // doublet lattice's steady limit.
    let f = study.flutter.as_ref().expect("flutter");
    for r in summary.results.iter().filter(|r| r.sweep_deg == 30.0) {
        let spec = &study.cases[r.index];
        let sys = case_system(&study, spec).unwrap_or_else(|e| panic!("{e}"));
        let wingdiv_study::ModelSource::Thesis(p) = &study.source else {
            panic!("thesis source")
        };
        let (per_bay, chord) = f.boxes.expect("boxes");
        let lattice = thesis_lattice_with(p, r.sweep_deg, per_bay, chord).expect("lattice");
        // The plate spline through the upper spar-cap grids of every span row, seen at the
        // box centres (Nastran's SPLINE1).
        let grids: Vec<wingdiv_core::NodeId> = (0..p.n_rows())
            .flat_map(|i| [0, 1].map(|j| wingdiv_core::NodeId(p.grid_id(i, j, true))))
            .collect();
        assert_eq!(grids.len(), 14);
        let spline = PlateSpline {
            label: "plate".into(),
            grids,
            dz: 0.0,
        };
        let set = SplineSet::single("plate", Box::new(spline), &lattice);
        let (rows, _) = build_splines(&set, &sys.structure, &lattice, BoxPoints::Centre).expect("spline");
        let dl = wingdiv_aero::registry::build("doublet-lattice", &serde_json::Value::Null).expect("dlm");
        let q = dl
            .force_matrix(&lattice, &wingdiv_aero::Flow::mach(0.0))
            .expect("steady");
        let joined = AeroelasticSystem::new(&sys.structure, &rows.d, &rows.alpha, q).expect("system");
        let q_static = joined.dense_roots().expect("roots").q_divergence().expect("diverges");
        let modal = r
            .flutter
            .as_ref()
            .and_then(|f| f.divergence.as_ref())
            .unwrap_or_else(|| panic!("{}: no divergence crossing of the flutter basis", r.case));
        let gap = (modal.dynamic_pressure - q_static).abs() / q_static;
        eprintln!(
            "{}: basis divergence q = {:.6} psi, whole structure {:.6} psi, gap {gap:.2e}; U_F {:?} ft/s",
            r.case, modal.dynamic_pressure, q_static, r.flutter_speed_fts
        );
        assert!(gap < 1e-3, "{}: gap {gap:.3e}", r.case);
    }
    // An aft-swept tailored wing (case 1, θ = 20) does not diverge, but flutters.
    let aft = &summary.results[2];
    assert!(!aft.diverges, "{} diverges", aft.case);
    assert!(aft.flutter_speed_fts.is_some(), "{} has no flutter speed", aft.case);

    // results.csv: the flutter columns, equal to results.json's numbers.
    let csv = std::fs::read_to_string(original.join("results.csv")).expect("csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name}"))
    };
    let (cs, cf, ch) = (col("flutter_speed"), col("flutter_speed_fts"), col("flutter_hz"));
    assert_eq!(cs, col("ratio") + 1, "flutter columns beside the divergence ones");
    for (line, r) in lines.zip(&summary.results) {
        let v: Vec<&str> = line.split(',').collect();
        let num = |i: usize| v[i].parse::<f64>().ok();
        assert_eq!(num(cs), r.flutter_speed, "{}", r.case);
        assert_eq!(num(cf), r.flutter_speed_fts, "{}", r.case);
        assert_eq!(num(ch), r.flutter_hz, "{}", r.case);
    }

    // The recording: every /case/flutter message validates against its schema.
    let bytes = std::fs::read(original.join(mcap_sink::MCAP_FILE)).expect("mcap");
    let schema = schemas()
        .into_iter()
        .find(|(t, _, _)| *t == mcap_sink::TOPIC_CASE_FLUTTER)
        .expect("flutter schema")
        .2;
    let mut n = 0;
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        if m.channel.topic == mcap_sink::TOPIC_CASE_FLUTTER {
            let v: serde_json::Value = serde_json::from_slice(&m.data).expect("json");
            let bad = validate(&schema, &v);
            assert!(bad.is_empty(), "{bad:?}");
            n += 1;
        }
    }
    assert_eq!(n, 3, "one /case/flutter message per case");

    // The replay: the flutter analyses and every output, byte for byte.
    let rec = read_recording(&original.join(mcap_sink::MCAP_FILE)).unwrap_or_else(|e| panic!("{e}"));
    for (a, b) in rec.results.iter().zip(&summary.results) {
        assert_eq!(a.flutter, b.flutter, "{}", a.case);
        assert_eq!(a.flutter_speed, b.flutter_speed);
        let f = b.flutter.as_ref().expect("flutter");
        assert_eq!(
            f.flutter.is_some(),
            f.shape.is_some(),
            "{}: a flutter mode per crossing",
            b.case
        );
    }
    let replayed = dir.join("replay");
    let again = rec
        .write_outputs(&replayed, &Sinks::all())
        .unwrap_or_else(|e| panic!("{e}"));
    same_files(&files, &again, &replayed);
    let report = std::fs::read_to_string(original.join("report.md")).expect("report");
    assert!(report.contains("## Divergence and flutter"), "{report}");
    assert!(files.iter().any(|p| p.ends_with("flutter_case1_L30.png")), "{files:?}");
}

#[test]
fn flutter_table_errors_name_their_line() {
    let parse = |text: &str| Study::parse(text, "f.toml", std::path::Path::new(".")).expect_err("refused");
    let no_flag = STUDY.replace("flutter = true\n", "");
    let e = parse(&no_flag);
    assert_eq!(e.class(), ErrorClass::Missing, "{e}");
    assert!(e.to_string().contains("without [output] flutter = true"), "{e}");
    let no_table = STUDY.split("[flutter]").next().expect("head").to_string() + "[[cases]]\nlayup = \"aluminum\"\n";
    let e = parse(&no_table);
    assert!(e.to_string().contains("needs a [flutter] table"), "{e}");
    let bad = STUDY.replace("modes = 16", "modes = 16\nmethod = \"pks\"");
    let e = parse(&bad);
    assert_eq!(e.class(), ErrorClass::Range, "{e}");
    assert!(
        e.to_string().contains("line 16") && e.to_string().contains("expected pk, pknl, k or ke"),
        "{e}"
    );
    // The flutter lattice's spline: a known name, and only with boxes.
    let e = parse(&STUDY.replace("boxes = [2, 8]", "boxes = [2, 8]\nbox_spline = \"ips\""));
    assert!(e.to_string().contains("expected plate or surface"), "{e}");
    let e = parse(&STUDY.replace("boxes = [2, 8]", "box_spline = \"surface\""));
    assert_eq!(e.class(), ErrorClass::Missing, "{e}");
    assert!(e.to_string().contains("give boxes"), "{e}");
    // A group asking for flutter in a study that solves none.
    let no_study_flutter = no_table.replace("flutter = true\n", "") + "flutter = true\n";
    let e = parse(&no_study_flutter);
    assert_eq!(e.class(), ErrorClass::Missing, "{e}");
    assert!(
        e.to_string().contains("line 14") && e.to_string().contains("the study solves no flutter"),
        "{e}"
    );
}

/// The built-in thesis study solves flutter for its first group (cases 1 and 2, CQUAD2, each
/// image) and no other; its report names the best fiber angle per layup and sweep and draws
/// `flutter_case<n>_L<sweep>` for both layups at the thesis' five sweeps. Run on the no-image
/// cases at three fiber angles (the whole study is the main job; its divergence numbers are
/// pinned in validation/study_thesis.rs without flutter, which does not change them).
#[test]
fn built_in_study_solves_flutter_for_cases_1_and_2() {
    let full = wingdiv_study::thesis().unwrap_or_else(|e| panic!("{e}"));
    let f = full.flutter.as_ref().expect("the built-in study solves flutter");
    assert_eq!(
        (f.method, f.modes, f.boxes),
        (wingdiv_core::aerodata::FlutterMethod::Pk, 8, Some((2, 8))),
        "{f:?}"
    );
    let with: Vec<_> = full.cases.iter().filter(|c| c.flutter).collect();
    assert_eq!(
        with.len(),
        330,
        "cases 1 and 2, CQUAD2, three images, 5 sweeps, 11 angles"
    );
    assert!(with.iter().all(|c| c.layup != wingdiv_study::Layup::Aluminum
        && c.skin_element == Some(wingdiv_core::results::SkinElement::Cquad2)));
    let dir = scratch("flutter-built-in");
    let mut s = full.clone();
    s.cases.retain(|c| {
        c.flutter
            && c.symmetry == wingdiv_core::results::Symmetry::None
            && matches!(c.fiber_deg, Some(t) if t % 25.0 == 0.0)
    });
    for (i, c) in s.cases.iter_mut().enumerate() {
        c.index = i;
    }
    s.info.n_cases = s.cases.len();
    s.info.output_dir = dir.display().to_string();
    s.info.sinks.retain(|k| k == "plots" || k == "report" || k == "tables");
    s.natural_modes = 0;
    assert_eq!(s.cases.len(), 30);
    let outputs = OutputObserver::new(&dir, Sinks::all());
    let written = outputs.outcome();
    let mut sinks = Fanout::new().with(outputs);
    let summary = run(&s, &RunOptions::default(), &mut sinks);
    drop(sinks);
    if let Some(Err(e)) = written.lock().expect("lock").take() {
        panic!("outputs: {e}");
    }
    for r in &summary.results {
        assert!(r.error.is_none(), "{}: {:?}", r.case, r.error);
        let fl = r
            .flutter
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no flutter analysis", r.case));
        assert_eq!(fl.natural_hz.len(), 8, "{}", r.case);
    }
    // Every untailored forward-swept case diverges or flutters inside 100..2500 ft/s.
    assert!(
        summary
            .results
            .iter()
            .filter(|r| r.fiber_deg == Some(0.0))
            .all(|r| r.speed_fts.is_some_and(|u| u < 2500.0) || r.flutter_speed_fts.is_some()),
        "an untailored wing with neither instability in range"
    );
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report");
    let section = report
        .split("## Divergence and flutter")
        .nth(1)
        .expect("the flutter section");
    let section = section.split("\n## ").next().unwrap_or(section);
    for layup in ["case 1", "case 2"] {
        for sweep in [0, 15, 25, 35, 45] {
            let row = format!("| {layup} | {sweep} | ");
            assert!(section.contains(&row), "no row {row} in\n{section}");
            let fig = dir.join(format!("flutter_{}_L{sweep}.png", layup.replace(' ', "")));
            assert!(fig.is_file(), "{}", fig.display());
        }
    }
    let csv = std::fs::read_to_string(dir.join("results.csv")).expect("csv");
    assert!(
        csv.lines()
            .next()
            .is_some_and(|h| h.contains(",flutter_speed,flutter_speed_fts,flutter_hz")),
        "{csv}"
    );
}

/// The study's flutter against NASTRAN-95 on the same wing (see the module documentation).
#[test]
fn study_flutter_matches_nastran95_on_the_thesis_wing() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/flutter/thesis_n95.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let reference: serde_json::Value = serde_json::from_str(&text).expect("json");
    let k: Vec<String> = reference["k_list"]["deck"]
        .as_array()
        .expect("k list")
        .iter()
        .map(|v| format!("{:?}", v.as_f64().expect("k")))
        .collect();
    let study_text = format!(
        r#"
name = "thesis-n95"
[model]
source = "thesis"
[flight]
density = 0.002377
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
sinks = ["tables"]
flutter = true
[flutter]
velocities = {{ from = 100, to = 2500, step = 50 }}
modes = 8
boxes = [2, 8]
interpolation = "spline"
k = [{}]
[aero_settings]
thesis-lattice = {{ aligned_limit = true }}
doublet-lattice = {{ kernel = "parabolic" }}
[[cases]]
combine = "zip"
layup = ["aluminum", "aluminum", "case1", "case1"]
skin_element = "cquad2"
sweep_deg = [0, 30, 15, 15]
fiber_deg = [0, 0, 0, 20]
"#,
        k.join(", ")
    );
    let study =
        Study::parse(&study_text, "thesis-n95.toml", std::path::Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let summary = run(&study, &RunOptions::default(), &mut ());
    let cases = reference["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 4);
    let num = |v: &serde_json::Value| v.as_f64();
    for c in cases {
        let label = c["study_case"].as_str().expect("label");
        let r = summary
            .results
            .iter()
            .find(|r| r.case == label)
            .unwrap_or_else(|| panic!("no case {label}"));
        assert!(r.error.is_none(), "{label}: {:?}", r.error);
        let f = r.flutter.as_ref().expect("flutter");
        let n95 = &c["n95"];
        for (ours, theirs) in f.natural_hz.iter().zip(n95["natural_hz"].as_array().expect("hz")) {
            let t = num(theirs).expect("hz");
            assert!(
                (ours / t - 1.0).abs() < 1e-5,
                "{label}: natural frequency {ours} Hz vs {t}"
            );
        }
        match (f.flutter.as_ref(), n95["flutter"].is_null()) {
            (None, true) => eprintln!("{label}: no flutter in range, as NASTRAN-95"),
            (Some(x), false) => {
                let u = num(&n95["flutter"]["speed_fts"]).expect("U_F");
                let hz = num(&n95["flutter"]["frequency_hz"]).expect("f_F");
                let (du, df) = (x.speed_fts / u - 1.0, x.frequency_hz / hz - 1.0);
                eprintln!(
                    "{label}: U_F {:.2} vs {u:.2} ft/s ({du:+.2e}), f_F {:.3} vs {hz:.3} Hz ({df:+.2e})",
                    x.speed_fts, x.frequency_hz
                );
                assert!(
                    du.abs() < 5e-3 && df.abs() < 1e-2,
                    "{label}: U_F {du:.2e}, f_F {df:.2e}"
                );
            }
            (ours, _) => panic!("{label}: flutter {ours:?}, NASTRAN-95 {}", n95["flutter"]),
        }
        match (f.divergence.as_ref(), n95["divergence"].is_null()) {
            (None, true) => {}
            (Some(x), false) => {
                let u = num(&n95["divergence"]["speed_fts"]).expect("U_D");
                let du = x.speed_fts / u - 1.0;
                eprintln!("{label}: U_D {:.2} vs {u:.2} ft/s ({du:+.2e})", x.speed_fts);
                assert!(du.abs() < 5e-3, "{label}: U_D {du:.2e}");
            }
            (ours, _) => panic!("{label}: divergence {ours:?}, NASTRAN-95 {}", n95["divergence"]),
        }
    }
}

/// On a deck's structure the flutter lattice's default spline is the surface spline (the
/// deck's grids are not the generator's), and the plate spline through the generator's
/// spar-cap grids is refused, not applied to whatever grids carry those numbers.
#[test]
fn plate_box_spline_is_refused_on_a_deck_structure() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let text = std::fs::read_to_string(dir.join("deck_case1.toml")).expect("example");
    let head = text
        .split("[[cases]]")
        .next()
        .expect("head")
        .replace("sinks = [\"tables\"]", "sinks = [\"tables\"]\nflutter = true");
    let flutter = "[flutter]\nvelocities = { from = 100, to = 2500, step = 100 }\nmodes = 4\nboxes = [1, 4]\n";
    let cases = "[[cases]]\nsweep_deg = 30\n";
    let plate = format!("{head}{flutter}box_spline = \"plate\"\n{cases}");
    let e = Study::parse(&plate, "deck-flutter.toml", &dir)
        .expect_err("refused")
        .to_string();
    let line = plate[..plate.find("box_spline").expect("key")].matches('\n').count() + 1;
    assert!(
        e.contains(&format!("line {line}")) && e.contains("splines to the generated wing's spar-cap grids"),
        "{e}"
    );
    let s =
        Study::parse(&format!("{head}{flutter}{cases}"), "deck-flutter.toml", &dir).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        s.flutter.as_ref().map(|f| f.box_spline),
        Some(None),
        "the default is chosen by the source"
    );
}
