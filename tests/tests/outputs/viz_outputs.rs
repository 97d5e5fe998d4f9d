//! The study outputs of crate viz: results.csv, results.json, the figures and report.md.
//!
//! Source: issue 6 ("Outputs"): one row per case with every parameter, q_D (psi), U_D (ft/s),
//! U_D(θ)/U_D(0), the lowest roots and whether the case diverges; q and speed empty in the CSV
//! (null in the JSON) where the wing does not diverge; figures as SVG and PNG; a report with
//! each thesis claim marked holding or not; every file written atomically.
//!
//! What is checked: a synthetic study (aluminum wing by three methods, cases 1 and 2 over
//! sweep and fiber angle, a CQUAD4 variant, two cases that do not diverge, one failed case) is
//! written to a scratch directory, handed over in shuffled order; the CSV and JSON are read
//! back and compared field by field with the input; the figures exist with a PNG signature and
//! size, and SVG text that closes and carries the titles; the report carries the summary
//! table, the verdicts and the evidence; no temporary file is left behind; the observer path
//! (OutputObserver on StudyFinished) writes the same files; the hidden progress bar counts.
//!
//! Reference: the input values themselves. Tolerance: exact for the CSV (numbers are written
//! in Rust's shortest round-trip form and `str::parse` rounds correctly) and for the JSON text
//! (checked as text); JSON values read back through serde_json's default float parser, which
//! is not correctly rounded, are compared to 1e-15 relative.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wingdiv_core::results::{
    CaseResult, ClaimResult, Event, LayupKind, Observer, RootKind, RootSummary, SkinElement, SkinKind, SplineKind,
    StudyInfo, StudySummary, Symmetry, Verdict, dash,
};
use wingdiv_viz::{OutputObserver, ProgressObserver, Sinks, write_outputs};

fn info(n: usize) -> StudyInfo {
    StudyInfo {
        name: "synthetic".into(),
        units: "in-lbf-s".into(),
        pressure_unit: "psi".into(),
        speed_unit: "ft/s".into(),
        density_slug_ft3: 0.002377,
        output_dir: "out".into(),
        n_cases: n,
        sinks: vec!["tables".into(), "plots".into(), "report".into()],
        description: "synthetic".into(),
        aero_settings: Vec::new(),
    }
}

fn speed(q_psi: f64) -> f64 {
    (2.0 * 144.0 * q_psi / 0.002377).sqrt()
}

#[allow(clippy::too_many_arguments)]
fn case(
    index: usize,
    skin: &str,
    element: &str,
    layup: &str,
    sweep: f64,
    fiber: Option<f64>,
    aero: &str,
    spline: &str,
    q_psi: Option<f64>,
) -> CaseResult {
    let label = format!(
        "{layup}-L{sweep}-th{}-{element}-{aero}-{spline}",
        fiber.map_or("-".to_string(), |f| f.to_string())
    );
    let roots = match q_psi {
        Some(q) => vec![
            RootSummary {
                q,
                kind: RootKind::Divergence,
                imag: 0.0,
                converged: true,
            },
            RootSummary {
                q: -3.0 * q,
                kind: RootKind::Negative,
                imag: 0.0,
                converged: true,
            },
        ],
        None => vec![RootSummary {
            q: -1.25,
            kind: RootKind::Negative,
            imag: 0.0,
            converged: true,
        }],
    };
    CaseResult {
        index,
        case: label,
        skin: SkinKind::parse(skin).expect("skin"),
        skin_element: SkinElement::parse(element),
        layup: LayupKind::parse(layup),
        sweep_deg: sweep,
        fiber_deg: fiber,
        aero: aero.into(),
        spline: SplineKind::parse(spline).expect("spline"),
        symmetry: Symmetry::None,
        mach: 0.0,
        params: BTreeMap::new(),
        diverges: q_psi.is_some(),
        q: q_psi,
        q_psi,
        speed_fts: q_psi.map(speed),
        speed: q_psi.map(speed),
        ratio: None,
        roots,
        mode: None,
        flutter_speed: None,
        flutter_speed_fts: None,
        flutter_hz: None,
        flutter: None,
        sensitivities: Default::default(),
        sensitivity_note: None,
        error: None,
    }
}

/// A small study shaped like the built-in one, with ratios filled as the engine does.
fn synthetic() -> Vec<CaseResult> {
    let mut out = Vec::new();
    let sweeps = [0.0, 25.0, 45.0];
    for (aero, spline, f) in [
        ("thesis-lattice", "indirect", 1.0),
        ("thesis-lattice", "direct", 0.95),
        ("strip-theory", "indirect", 1.1),
    ] {
        for s in sweeps {
            let q = f * (1.4 - 0.02 * s);
            out.push(case(
                out.len(),
                "aluminum",
                "cquad2",
                "-",
                s,
                None,
                aero,
                spline,
                Some(q),
            ));
        }
    }
    for (layup, element, gain) in [
        ("case1", "cquad2", 1.0),
        ("case2", "cquad2", 0.5),
        ("case1", "cquad4", 0.9),
    ] {
        for s in sweeps {
            for th in [0.0, 10.0, 20.0, 30.0, 40.0, 50.0] {
                let bump = gain * (1.0 + s / 45.0) * (th / 20.0) * (-(th - 20.0f64).powi(2) / 400.0).exp();
                let no_divergence = layup == "case1" && element == "cquad2" && s == 0.0 && (th == 20.0 || th == 30.0);
                let q = (!no_divergence).then_some((1.0 - 0.015 * s) * (1.0 + bump));
                out.push(case(
                    out.len(),
                    "composite",
                    element,
                    layup,
                    s,
                    Some(th),
                    "thesis-lattice",
                    "indirect",
                    q,
                ));
            }
        }
    }
    // ratio = U_D(θ)/U_D(0) among cases alike in everything but θ
    let zero: Vec<(String, f64)> = out
        .iter()
        .filter(|r| r.fiber_deg == Some(0.0))
        .filter_map(|r| {
            Some((
                format!("{}{}{}", dash(&r.layup), dash(&r.skin_element), r.sweep_deg),
                r.speed_fts?,
            ))
        })
        .collect();
    for r in &mut out {
        let k = format!("{}{}{}", dash(&r.layup), dash(&r.skin_element), r.sweep_deg);
        if r.fiber_deg.is_some()
            && let (Some(u), Some((_, u0))) = (r.speed_fts, zero.iter().find(|(z, _)| *z == k))
        {
            r.ratio = Some(u / u0);
        }
    }
    let mut failed = case(
        out.len(),
        "composite",
        "cquad2",
        "case2",
        45.0,
        Some(55.0),
        "thesis-lattice",
        "indirect",
        None,
    );
    failed.diverges = false;
    failed.roots.clear();
    failed.error = Some("flexibility: singular stiffness, check SPC on grid 1, dof 4".into());
    out.push(failed);
    out
}

fn claims() -> Vec<ClaimResult> {
    vec![
        ClaimResult {
            id: "rises_to_maximum".into(),
            claim: "The divergence speed rises with θ to a maximum.".into(),
            verdict: Verdict::Holds,
            evidence: vec!["case 1, Λ = 45: U_D(20)/U_D(0) = 2.000".into()],
        },
        ClaimResult {
            id: "two_maxima_unswept".into(),
            claim: "The unswept wing shows two maxima, near 10° and 40°.".into(),
            verdict: Verdict::DoesNotHold,
            evidence: vec!["case 1, Λ = 0: one maximum, at θ = 20 | no second".into()],
        },
    ]
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A CSV reader for RFC 4180 quoting (enough for our own files).
fn read_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let mut row = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => row.push(std::mem::take(&mut field)),
            (false, '\n') => {
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
            }
            (false, c) => field.push(c),
        }
    }
    rows
}

fn opt_num(s: &str) -> Option<f64> {
    if s.is_empty() {
        None
    } else {
        Some(s.parse().unwrap_or_else(|e| panic!("{s:?}: {e}")))
    }
}

fn json_num(v: &serde_json::Value) -> Option<f64> {
    if v.is_null() {
        None
    } else {
        Some(v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")))
    }
}

const FIGURES: [&str; 6] = [
    "fig4_aluminum_methods",
    "fig11_case1",
    "fig11_case1_cquad4",
    "fig12_case2",
    "fig13_speed_vs_sweep",
    "aero_theories",
];

#[test]
fn tables_figures_and_report_read_back() {
    let results = synthetic();
    let n = results.len();
    let dir = scratch("viz_outputs");
    // handed over out of order: outputs come sorted by index
    let mut shuffled = results.clone();
    shuffled.reverse();
    shuffled.swap(3, 17);
    let written = write_outputs(&dir, &info(n), &shuffled, &claims(), &Sinks::all()).unwrap_or_else(|e| panic!("{e}"));
    for f in ["results.csv", "results.json", "report.md"] {
        assert!(
            written.contains(&dir.join(f)),
            "{f} not reported as written: {written:?}"
        );
    }
    for stem in FIGURES {
        for ext in ["svg", "png"] {
            assert!(
                written.contains(&dir.join(format!("{stem}.{ext}"))),
                "{stem}.{ext} missing: {written:?}"
            );
        }
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{e}"))
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");

    // ---- CSV
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap_or_else(|e| panic!("{e}"));
    let rows = read_csv(&text);
    let header = &rows[0];
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}: {header:?}"))
    };
    for name in [
        "case",
        "skin",
        "skin_element",
        "layup",
        "sweep_deg",
        "fiber_deg",
        "aero",
        "spline",
        "symmetry",
        "diverges",
        "q_psi",
        "speed_fts",
        "ratio",
        "root1_q",
        "root1_kind",
        "root2_q",
        "error",
    ] {
        col(name);
    }
    assert_eq!(col("case"), 0);
    assert_eq!(rows.len(), n + 1, "one row per case");
    for (row, r) in rows[1..].iter().zip(&results) {
        assert_eq!(row.len(), header.len(), "row {row:?}");
        assert_eq!(row[col("case")], r.case);
        assert_eq!(row[col("skin")], r.skin.to_string());
        assert_eq!(row[col("skin_element")], dash(&r.skin_element));
        assert_eq!(row[col("layup")], dash(&r.layup));
        assert_eq!(opt_num(&row[col("sweep_deg")]), Some(r.sweep_deg));
        assert_eq!(opt_num(&row[col("fiber_deg")]), r.fiber_deg);
        assert_eq!(row[col("aero")], r.aero);
        assert_eq!(row[col("spline")], r.spline.to_string());
        assert_eq!(row[col("symmetry")], r.symmetry.to_string());
        assert_eq!(row[col("diverges")], r.diverges.to_string());
        assert_eq!(opt_num(&row[col("q_psi")]), r.q_psi, "{}", r.case);
        assert_eq!(opt_num(&row[col("speed_fts")]), r.speed_fts, "{}", r.case);
        assert_eq!(opt_num(&row[col("ratio")]), r.ratio, "{}", r.case);
        assert_eq!(opt_num(&row[col("root1_q")]), r.roots.first().map(|x| x.q));
        assert_eq!(row[col("error")], r.error.clone().unwrap_or_default());
        if !r.diverges {
            for c in ["q_psi", "speed_fts", "ratio"] {
                assert_eq!(row[col(c)], "", "{c} of non-diverging {} must be empty", r.case);
            }
        }
    }
    let nd = rows
        .iter()
        .filter(|r| r[col("diverges")] == "false" && r[col("error")].is_empty())
        .count();
    assert_eq!(nd, 2, "the two non-diverging cases");
    assert!(
        rows.iter()
            .any(|r| r[col("layup")] == "-" && r[col("fiber_deg")].is_empty()),
        "aluminum rows"
    );
    assert!(
        text.contains("\"flexibility: singular stiffness, check SPC on grid 1, dof 4\""),
        "error text quoted"
    );

    // ---- JSON
    let json_text = std::fs::read_to_string(dir.join("results.json")).unwrap_or_else(|e| panic!("{e}"));
    let json: serde_json::Value = serde_json::from_str(&json_text).unwrap_or_else(|e| panic!("{e}"));
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-15 * b.abs(),
        (a, b) => a == b,
    };
    assert_eq!(json["study"]["name"], "synthetic");
    assert_eq!(json["claims"].as_array().map(Vec::len), Some(2));
    let rs = json["results"].as_array().unwrap_or_else(|| panic!("no results array"));
    assert_eq!(rs.len(), n);
    for (j, r) in rs.iter().zip(&results) {
        assert_eq!(j["index"].as_u64(), Some(r.index as u64));
        assert_eq!(j["case"], r.case.as_str());
        assert_eq!(j["diverges"].as_bool(), Some(r.diverges));
        assert!(close(json_num(&j["q_psi"]), r.q_psi), "{}", r.case);
        assert!(close(json_num(&j["speed_fts"]), r.speed_fts), "{}", r.case);
        assert!(close(json_num(&j["ratio"]), r.ratio), "{}", r.case);
        if let (Some(u), Some(q)) = (r.speed_fts, r.ratio) {
            let text = |x: f64| serde_json::to_string(&x).unwrap_or_default();
            assert!(
                json_text.contains(&format!("\"speed_fts\": {},", text(u))),
                "U_D {u} as shortest text"
            );
            assert!(
                json_text.contains(&format!("\"ratio\": {},", text(q))),
                "ratio {q} as shortest text"
            );
        }
        assert_eq!(json_num(&j["fiber_deg"]), r.fiber_deg);
        assert_eq!(j["roots"].as_array().map(Vec::len), Some(r.roots.len()));
        if !r.diverges {
            assert!(j["q_psi"].is_null() && j["speed_fts"].is_null(), "{}", r.case);
        }
    }

    // ---- figures
    for stem in FIGURES {
        let png = std::fs::read(dir.join(format!("{stem}.png"))).unwrap_or_else(|e| panic!("{stem}: {e}"));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png signature");
        assert_eq!(&png[12..16], b"IHDR");
        let w = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
        let h = u32::from_be_bytes([png[20], png[21], png[22], png[23]]);
        assert!(w >= 1000 && h == 600, "{stem}.png is {w}x{h}");
        assert!(png.len() > 20_000, "{stem}.png is only {} bytes: blank?", png.len());
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            svg.trim_start().starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
        assert_eq!(
            svg.matches("<text").count(),
            svg.matches("</text>").count(),
            "{stem}.svg text tags"
        );
        assert!(
            svg.contains("divergence speed") || svg.contains("U_D"),
            "{stem}.svg axis labels"
        );
    }
    let fig11 = std::fs::read_to_string(dir.join("fig11_case1.svg")).unwrap_or_else(|e| panic!("{e}"));
    for s in [
        "Fig 11",
        "fiber angle θ",
        "U_D(θ) / U_D(0)",
        "Λ = 0°",
        "Λ = 45°",
        "no divergence",
        "CQUAD2",
    ] {
        assert!(fig11.contains(s), "fig11_case1.svg lacks {s:?}");
    }
    let fig12 = std::fs::read_to_string(dir.join("fig12_case2.svg")).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        fig12.contains("Fig 12") && !fig12.contains("no divergence"),
        "case 2 diverges everywhere"
    );
    let fig4 = std::fs::read_to_string(dir.join("fig4_aluminum_methods.svg")).unwrap_or_else(|e| panic!("{e}"));
    for s in [
        "Fig 4",
        "thesis lattice, indirect",
        "thesis lattice, direct",
        "strip theory, indirect",
        "(ft/s)",
    ] {
        assert!(fig4.contains(s), "fig4 lacks {s:?}");
    }

    // ---- report
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap_or_else(|e| panic!("{e}"));
    for s in [
        "# wingdiv study: synthetic",
        "| skin | layup | element |",
        "**holds**",
        "**does not hold**",
        "The unswept wing shows two maxima",
        "- case 1, Λ = 0: one maximum, at θ = 20 | no second",
        "U_D(20)/U_D(0) = 2.000",
        "20, 30",
        "## Failed cases",
        "![fig11_case1](fig11_case1.png)",
        "Claims holding: 1 of 2; not holding: 1; not evaluated: 0.",
    ] {
        assert!(md.contains(s), "report.md lacks {s:?}:\n{md}");
    }
}

#[test]
fn observers_write_on_finish_and_count_cases() {
    let results = synthetic();
    let dir = scratch("viz_observer");
    let summary = StudySummary {
        info: info(results.len() + 5),
        results: results.clone(),
        claims: Vec::new(),
        cancelled: true,
        elapsed_s: 0.1,
    };
    let out = OutputObserver::new(
        &dir,
        Sinks {
            tables: true,
            plots: false,
            report: true,
        },
    );
    let outcome = out.outcome();
    let mut progress = ProgressObserver::with_visibility(false);
    let mut fan = wingdiv_core::results::Fanout::new().with(out);
    for o in [&mut fan as &mut dyn Observer, &mut progress] {
        o.event(&Event::StudyStarted(&summary.info));
        for r in &results {
            o.event(&Event::CaseFinished(r));
        }
        o.event(&Event::StudyFinished(&summary));
    }
    assert_eq!(progress.position(), results.len() as u64);
    let written = outcome
        .lock()
        .ok()
        .and_then(|mut g| g.take())
        .unwrap_or_else(|| panic!("nothing written"));
    let written = written.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        written,
        vec![dir.join("results.csv"), dir.join("results.json"), dir.join("report.md")]
    );
    assert!(!dir.join("fig11_case1.png").exists(), "plots were off");
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap_or_else(|e| panic!("{e}"));
    assert!(md.contains("stopped early"), "a cancelled run says so");
    assert!(md.contains("evaluates none of the thesis' claims"));
}
