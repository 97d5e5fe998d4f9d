//! Study files (issue 6): the TOML parser's errors and the example studies.
//!
//! Source: the study-file contract of issue 6 and `aero/src/study/file.rs`.
//! Checked:
//! - unknown keys, wrong types and impossible values are errors naming the line (exact line
//!   numbers of hand-written files) and the expected form; all problems are reported together;
//! - every study file in `examples/` parses and runs (the thesis study reduced to every 7th
//!   case plus its θ = 0 references, to keep the suite fast) with no failed case;
//! - `examples/thesis.toml` is the built-in study: the same cases in the same order.
//!
//! Reference: the files themselves; tolerance: exact (text and case lists).

use std::path::{Path, PathBuf};
use wingdiv_aero::study::{RunOptions, Study, run, thesis};
use wingdiv_elements as _;
use wingdiv_plugins as _;

fn parse_err(text: &str) -> String {
    match Study::parse(text, "bad.toml", Path::new(".")) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const HEAD: &str = "[model]\nsource = \"thesis\"\n";

#[test]
fn unknown_key_names_its_line() {
    let e = parse_err(&format!("{HEAD}[flight]\ndensity = 0.002377\nspeed = 3\n[[cases]]\n"));
    assert!(
        e.contains("bad.toml") && e.contains("line 5") && e.contains("speed"),
        "{e}"
    );
    let e = parse_err(&format!("{HEAD}[[cases]]\nsweep_deg = 0\nfibre_deg = 5\n"));
    assert!(e.contains("line 5") && e.contains("fibre_deg"), "{e}");
}

#[test]
fn wrong_type_names_its_line() {
    let e = parse_err(&format!("{HEAD}[flight]\ndensity = \"high\"\n[[cases]]\n"));
    assert!(e.contains("line 4") && e.contains("expected f64"), "{e}");
    let e = parse_err(&format!(
        "{HEAD}[[cases]]\nsweep_deg = 0\nfiber_deg = [0, 5, \"ten\"]\n"
    ));
    assert!(
        e.contains("line 5") && e.contains("fiber_deg") && e.contains("entry 3"),
        "{e}"
    );
}

#[test]
fn impossible_values_all_reported_with_lines() {
    let text = format!(
        "{HEAD}[flight]\ndensity = -1.0\nunits = \"furlong\"\n[output]\nroots = 0\n[[cases]]\nsweep_deg = {{ from = 10, to = 0, step = 5 }}\naero = \"panel-method\"\nsymmetry = \"left\"\nmach = 1.5\n"
    );
    let e = parse_err(&text);
    for (line, what) in [
        (4, "density = -1"),
        (5, "units"),
        (7, "roots = 0"),
        (9, "sweep_deg"),
        (10, "panel-method"),
        (11, "left"),
        (12, "mach = 1.5"),
    ] {
        assert!(
            e.contains(&format!("line {line}: ")) && e.contains(what),
            "{what} at {line}:\n{e}"
        );
    }
}

#[test]
fn model_table_errors() {
    let e = parse_err("[model]\nsource = \"thesis\"\n[model.thesis]\nn_bays = 0\nt_ply_in = -1.0\n[[cases]]\n");
    assert!(
        e.contains("line 3") && e.contains("n_bays") && e.contains("t_ply_in"),
        "{e}"
    );
    let e = parse_err("[model]\nsource = \"thesis\"\n[model.thesis]\nspan = 3.0\n[[cases]]\n");
    assert!(e.contains("line 3") && e.contains("span"), "{e}");
    let e = parse_err("[model]\nsource = \"stick\"\n[model.stick]\nk_lbin2 = 1e12\n[[cases]]\n");
    assert!(e.contains("k_lbin2") && e.contains("positive definite"), "{e}");
    let e = parse_err(&format!("{HEAD}[[cases]]\nparams = {{ wing_colour = [1, 2] }}\n"));
    assert!(e.contains("wing_colour") && e.contains("t_ply_in"), "{e}");
    let e = parse_err(&format!(
        "{HEAD}[[cases]]\nlayup = \"plies\"\nplies = [0, \"theta\", \"x\"]\n"
    ));
    assert!(e.contains("line 5") && e.contains("ply 3"), "{e}");
    let e = parse_err(&format!(
        "{HEAD}[[cases]]\ncombine = \"zip\"\nsweep_deg = [0, 15]\nfiber_deg = [0, 5, 10]\n"
    ));
    assert!(e.contains("line 3") && e.contains("same length"), "{e}");
}

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_example_runs() {
    let files = examples();
    assert!(files.len() >= 4, "{files:?}");
    for f in files {
        let s = Study::read(&f).unwrap_or_else(|e| panic!("{e}"));
        let s = if s.cases.len() > 100 { s.reduced(7) } else { s };
        let sum = run(&s, &RunOptions::default(), &mut ());
        assert_eq!(sum.results.len(), s.cases.len());
        for r in &sum.results {
            assert!(r.error.is_none(), "{}: {}: {:?}", f.display(), r.case, r.error);
        }
        assert!(sum.results.iter().any(|r| r.diverges), "{}", f.display());
        eprintln!("{}: {} cases ok", f.display(), s.cases.len());
    }
}

#[test]
fn thesis_example_is_the_built_in_study() {
    let file = Study::read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/thesis.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let built = thesis().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file.cases, built.cases);
    assert_eq!(built.cases.len(), 505);
}
