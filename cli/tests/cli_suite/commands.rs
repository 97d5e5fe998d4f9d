//! The `wingdiv` binary on good and bad decks: every bad deck is answered with the file, the
//! line and what to fix, a non-zero exit code, no panic, and no output file.

use crate::{scratch, wingdiv};
use std::path::Path;
use std::process::Command;

const GOOD_BULK: &str = "\
GRID    1               0.      0.      0.
GRID    2               10.     0.      0.
MAT1    1       1.+7            .3
PROD    5       1       .25     .01
CROD    10      5       1       2
SPC1    1       123456  1
SPC1    1       2356    2
FORCE   7       2       0       1.      1.      0.      0.
";

fn deck(bulk: &str) -> String {
    format!("SOL 101\nCEND\nSPC = 1\nLOAD = 7\nBEGIN BULK\n{bulk}ENDDATA\n")
}

/// Run `static` on a bad deck: assert the message and that no JSON file appears.
fn assert_bad(name: &str, text: &str, expect: &[&str]) {
    let d = scratch(name);
    let p = d.join(format!("{name}.bdf"));
    std::fs::write(&p, text).expect("write deck");
    let json = d.join("out.json");
    let (code, _, err) = wingdiv(&[
        "static",
        p.to_str().expect("utf8"),
        "--json",
        json.to_str().expect("utf8"),
    ]);
    assert_ne!(code, 0, "{name}: expected failure, stderr: {err}");
    assert!(!err.contains("panicked"), "{name}: panic: {err}");
    for e in expect {
        assert!(err.contains(e), "{name}: stderr lacks '{e}':\n{err}");
    }
    assert!(!json.exists(), "{name}: an output file was written");
    let leftovers: Vec<_> = std::fs::read_dir(&d).expect("dir").filter_map(|e| e.ok()).collect();
    assert_eq!(leftovers.len(), 1, "{name}: stray files {leftovers:?}");
}

#[test]
fn good_deck_solves_and_writes_json() {
    let d = scratch("good");
    let p = d.join("good.bdf");
    std::fs::write(&p, deck(GOOD_BULK)).expect("write");
    let json = d.join("out.json");
    let (code, _, err) = wingdiv(&[
        "static",
        p.to_str().expect("utf8"),
        "--json",
        json.to_str().expect("utf8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("valid JSON");
    let u = v["subcases"][0]["displacements"][1]["t"][0].as_f64().expect("number");
    // Closed form: F L / (E A) = 1 * 10 / (1e7 * 0.25).
    assert!((u - 4.0e-6).abs() < 1e-15, "u = {u}");
    assert_eq!(v["subcases"][0]["id"], 1);
}

#[test]
fn truncated_card() {
    let bulk = GOOD_BULK.replace("CROD    10      5       1       2", "CROD    10      5       1");
    assert_bad("truncated", &deck(&bulk), &["truncated.bdf:10", "CROD 10", "G2"]);
}

#[test]
fn wrong_field_type() {
    let bulk = GOOD_BULK.replace("GRID    2               10.", "GRID    2               ten");
    assert_bad("wrongtype", &deck(&bulk), &["wrongtype.bdf:7", "GRID 2", "X1", "real"]);
}

#[test]
fn number_out_of_range() {
    let bulk = GOOD_BULK.replace("PROD    5       1       .25", "PROD    5       1       1.+999");
    assert_bad("range", &deck(&bulk), &["range.bdf:9", "PROD", "overflows"]);
    let bulk = GOOD_BULK.replace("PROD    5       1       .25", "PROD    5       1       -.25");
    assert_bad("negative", &deck(&bulk), &["negative.bdf:9", "PROD 5", "area"]);
}

#[test]
fn undefined_id() {
    let bulk = GOOD_BULK.replace("CROD    10      5", "CROD    10      6");
    assert_bad(
        "undefined",
        &deck(&bulk),
        &["undefined.bdf:10", "CROD 10", "property 6"],
    );
    let bulk = GOOD_BULK.replace("FORCE   7       2", "FORCE   7       3");
    assert_bad(
        "undefined_grid",
        &deck(&bulk),
        &["undefined_grid.bdf:13", "FORCE 7", "grid 3"],
    );
}

#[test]
fn duplicate_id() {
    let bulk = format!("{GOOD_BULK}GRID    2               20.     0.      0.\n");
    assert_bad(
        "duplicate",
        &deck(&bulk),
        &["duplicate.bdf:14", "duplicate GRID id 2", "duplicate.bdf:7"],
    );
}

#[test]
fn missing_begin_bulk_and_enddata() {
    assert_bad(
        "nobulk",
        &format!("SOL 101\nCEND\n{GOOD_BULK}ENDDATA\n"),
        &["nobulk.bdf", "BEGIN BULK"],
    );
    assert_bad(
        "noend",
        &format!("SOL 101\nCEND\nBEGIN BULK\n{GOOD_BULK}"),
        &["noend.bdf:", "ENDDATA"],
    );
}

#[test]
fn include_cycle_and_missing_include() {
    let d = scratch("include");
    std::fs::write(d.join("a.inc"), "INCLUDE 'b.inc'\n").expect("write");
    std::fs::write(d.join("b.inc"), "INCLUDE 'a.inc'\n").expect("write");
    let p = d.join("main.bdf");
    std::fs::write(&p, deck(&format!("{GOOD_BULK}INCLUDE 'a.inc'\n"))).expect("write");
    let (code, _, err) = wingdiv(&["check", p.to_str().expect("utf8")]);
    assert_ne!(code, 0);
    assert!(err.contains("b.inc:1") && err.contains("include cycle"), "{err}");
    std::fs::write(&p, deck(&format!("{GOOD_BULK}INCLUDE 'nothere.inc'\n"))).expect("write");
    let (code, _, err) = wingdiv(&["check", p.to_str().expect("utf8")]);
    assert_ne!(code, 0);
    assert!(err.contains("main.bdf:14") && err.contains("nothere.inc"), "{err}");
}

#[test]
fn all_problems_are_reported_together() {
    let bulk = GOOD_BULK
        .replace("CROD    10      5", "CROD    10      6")
        .replace("FORCE   7       2", "FORCE   7       3");
    assert_bad("many", &deck(&bulk), &["many.bdf:10", "many.bdf:13", "2 problems"]);
}

#[test]
fn case_control_references_checked() {
    let text = deck(GOOD_BULK).replace("LOAD = 7", "LOAD = 8");
    assert_bad("caseref", &text, &["caseref.bdf:4", "LOAD = 8"]);
}

#[test]
fn reference_decks_check_cleanly() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/nastran_guide");
    for name in ["ha145c_diverg.bdf", "ha144b_diverg_symmetric.bdf"] {
        let p = shared.join(name);
        let (code, out, err) = wingdiv(&["check", "--strict", p.to_str().expect("utf8")]);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(!err.contains("warning"), "{name}: {err}");
        assert!(out.contains("GENEL"), "{name}: {out}");
    }
}

#[test]
fn plugins_lists_elements() {
    let (code, out, _) = wingdiv(&["plugins"]);
    assert_eq!(code, 0);
    for card in [
        "CBAR", "CBEAMX", "CELAS2", "CMASS2", "CONM1", "CONM2", "CQUAD2", "CQUAD4", "CROD", "CSHEAR", "CTRIA3", "GENEL",
    ] {
        assert!(out.contains(card), "plugins lacks {card}:\n{out}");
    }
}

const SURFACE: &str = "[surface]\nroot_le = [0.0, 0.0, 0.0]\nroot_chord = 1.0\ntip_le = [0.0, 2.5, 0.0]\ntip_chord = 1.0\nnspan = 12\nnchord = 2\n";

#[test]
fn aero_json_contract() {
    let d = scratch("aero");
    let p = d.join("wing.toml");
    std::fs::write(&p, SURFACE).expect("write");
    let json = d.join("aero.json");
    let (code, _, err) = wingdiv(&[
        "aero",
        p.to_str().expect("utf8"),
        "--symmetry",
        "sym",
        "--json",
        json.to_str().expect("utf8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    for key in [
        "model", "symmetry", "mach", "s_ref", "cl_alpha", "x_cp", "y_cp", "strips",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["model"], "vortex-lattice");
    assert_eq!(v["symmetry"], "sym");
    // Planform area 2.5 doubled with the image.
    assert!((v["s_ref"].as_f64().expect("s_ref") - 5.0).abs() < 1e-12);
    let cla = v["cl_alpha"].as_f64().expect("cl_alpha");
    // A rectangular AR 5 wing: the lattice converges monotonically down to about 3.97 per rad
    // (tests/tests/validation/aero_lattice_properties.rs); a 12 x 2 lattice lies a little above it.
    assert!(cla > 3.8 && cla < 4.3, "CL_alpha {cla}");
    assert_eq!(v["strips"].as_array().map(|a| a.len()), Some(12));
    assert!(v["strips"][0]["clc"].as_f64().is_some() && v["strips"][0]["y"].as_f64().is_some());
}

#[test]
fn aero_errors_are_clear() {
    let d = scratch("aero_bad");
    let p = d.join("bad.toml");
    std::fs::write(&p, SURFACE.replace("nchord = 2", "nchord = 2\nwingspan = 3")).expect("write");
    let (code, _, err) = wingdiv(&["aero", p.to_str().expect("utf8")]);
    assert_ne!(code, 0);
    assert!(
        err.contains("bad.toml") && err.contains("line 8") && err.contains("wingspan"),
        "{err}"
    );
    std::fs::write(&p, SURFACE).expect("write");
    let (code, _, err) = wingdiv(&["aero", p.to_str().expect("utf8"), "--model", "panel-method"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("panel-method") && err.contains("vortex-lattice") && err.contains("strip-theory"),
        "{err}"
    );
    let (code, _, err) = wingdiv(&[
        "aero",
        p.to_str().expect("utf8"),
        "--model",
        "strip-theory",
        "--symmetry",
        "sym",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("images"), "{err}");
}

#[test]
fn aero_on_reference_decks() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/nastran_guide");
    let (code, out, err) = wingdiv(&[
        "aero",
        shared.join("ha144b_diverg_symmetric.bdf").to_str().expect("utf8"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("58 boxes") && out.contains("symmetry sym"), "{out}");
    let (code, out, err) = wingdiv(&[
        "aero",
        shared.join("ha145c_diverg.bdf").to_str().expect("utf8"),
        "--model",
        "strip-theory",
        "--symmetry",
        "none",
    ]);
    assert_eq!(code, 0, "{err}");
    // Strip theory with a0 = 2 pi on the deck's REFS (the whole planform): CL_alpha = 2 pi.
    assert!(out.contains("CL_alpha 6.283185"), "{out}");
}

/// Issue 8: an aero-model error about boxes names where each box is, as elsewhere: the surface
/// file's line and surface, or the deck's panel card, file and line.
#[test]
fn aero_box_errors_are_located() {
    let d = scratch("aero_locate");
    // Surface 1's control points (x = 0.75) have the x of surface 2's vortex points
    // (0.5 + 1/4): the thesis lattice's Eq 17 is singular there.
    let p = d.join("aligned.toml");
    let second = "[[surface]]\nroot_le = [0.5, 3.0, 0.0]\nroot_chord = 1.0\ntip_le = [0.5, 4.0, 0.0]\ntip_chord = 1.0\nnspan = 1\nnchord = 1\n";
    let first = "[[surface]]\nroot_le = [0.0, 0.0, 0.0]\nroot_chord = 1.0\ntip_le = [0.0, 2.0, 0.0]\ntip_chord = 1.0\nnspan = 2\nnchord = 1\n\n";
    std::fs::write(&p, format!("{first}{second}")).expect("write");
    let (code, _, err) = wingdiv(&["aero", p.to_str().expect("utf8"), "--model", "thesis-lattice"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("singular") && err.contains("box 1 is in") && err.contains("aligned.toml:9: surface 2"),
        "{err}"
    );
    // The same on a deck: the thesis lattice on HA144B's CAERO1 panel.
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/nastran_guide/ha144b_diverg_symmetric.bdf");
    let (code, _, err) = wingdiv(&["aero", deck.to_str().expect("utf8"), "--model", "thesis-lattice"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("singular")
            && err.contains("is on CAERO1 1001 at")
            && err.contains("ha144b_diverg_symmetric.bdf:40"),
        "{err}"
    );
}

/// Issue 8: `wingdiv divergence --json` carries every root's residual check; on HA144B every
/// root converges and q_divergence is a converged divergence root.
#[test]
fn divergence_json_flags_roots() {
    let d = scratch("diverg_flags");
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/nastran_guide/ha144b_diverg_symmetric.bdf");
    let json = d.join("div.json");
    let (code, _, err) = wingdiv(&[
        "divergence",
        deck.to_str().expect("utf8"),
        "--json",
        json.to_str().expect("utf8"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("did not converge"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    let req = &v["requests"][0];
    assert_eq!(req["warnings"].as_array().map(Vec::len), Some(0), "{req}");
    assert!(req["residual_limit"].as_f64().is_some_and(|l| l > 0.0 && l < 1e-6));
    let roots = req["roots"].as_array().expect("roots");
    assert!(!roots.is_empty());
    for r in roots {
        assert_eq!(r["converged"], serde_json::json!(true), "{r}");
        assert!(r["operator_residual"].as_f64().is_some_and(|x| x < 1e-10), "{r}");
    }
    let qd = req["q_divergence"].as_f64().expect("q_divergence");
    assert!(
        roots
            .iter()
            .any(|r| r["kind"] == "divergence" && r["q"].as_f64() == Some(qd))
    );
}

/// The binary takes the memory limit from `WINGDIV_MEMORY_LIMIT` (the libraries never read
/// the environment): a 64 KiB limit stops the factorisation with the estimate and the limit
/// named, and no output file; a value that is not a size is a warning, not a silent default.
#[test]
fn the_memory_limit_comes_from_the_environment() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/nastran/bannerman_al_quad4.bdf");
    let d = scratch("memlimit");
    let json = d.join("out.json");
    let out = Command::new(env!("CARGO_BIN_EXE_wingdiv"))
        .args([
            "static",
            deck.to_str().expect("utf8"),
            "--json",
            json.to_str().expect("utf8"),
        ])
        .env("WINGDIV_MEMORY_LIMIT", "64KiB")
        .output()
        .expect("run wingdiv");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_ne!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("the LDL factor of the") && err.contains("64.0 KiB available (WINGDIV_MEMORY_LIMIT)"),
        "{err}"
    );
    assert!(!json.exists());
    let out = Command::new(env!("CARGO_BIN_EXE_wingdiv"))
        .args([
            "static",
            deck.to_str().expect("utf8"),
            "--json",
            json.to_str().expect("utf8"),
        ])
        .env("WINGDIV_MEMORY_LIMIT", "lots")
        .output()
        .expect("run wingdiv");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("warning: WINGDIV_MEMORY_LIMIT=lots"), "{err}");
    assert!(json.exists());
}

/// `WINGDIV_EIGEN` picks the divergence eigensolver in the binary; an unknown name is an
/// error naming the variable.
#[test]
fn the_eigen_method_comes_from_the_environment() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/nastran_guide/ha145c_diverg.bdf");
    for (method, ok) in [("dense", true), ("krylov", true), ("sideways", false)] {
        let out = Command::new(env!("CARGO_BIN_EXE_wingdiv"))
            .args(["divergence", deck.to_str().expect("utf8")])
            .env("WINGDIV_EIGEN", method)
            .output()
            .expect("run wingdiv");
        let (o, e) = (
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
        );
        assert_eq!(out.status.success(), ok, "{method}: {o}{e}");
        if ok {
            assert!(o.contains("diverges at q = 16.64156"), "{method}: {o}");
        } else {
            assert!(
                e.contains("WINGDIV_EIGEN=sideways: expected dense, krylov or auto"),
                "{e}"
            );
        }
    }
}

/// `wingdiv ... | head`: standard output closed by the reader ends the process quietly
/// (status 141 as SIGPIPE, or 0 when it finished writing first), never with a panic report.
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_wingdiv"))
        .args(["plugins"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn wingdiv");
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut err)
        .expect("read stderr");
    let status = child.wait().expect("wait");
    assert!(matches!(status.code(), Some(0 | 141)), "{status:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// `wingdiv optimize`: optimum.json, history.csv and a convergence figure per case; the best
/// design's U_D in optimum.json equals a study run at that design (the optimiser reports what
/// the analysis gives); a study file without `[optimize]` is refused with its name.
#[test]
fn optimize_writes_its_outputs() {
    let dir = crate::scratch("optimize");
    let example = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/optimize_fiber.toml");
    let text = std::fs::read_to_string(&example).expect("example");
    let text = text
        .replace("layup = [\"case1\", \"case2\"]", "layup = \"case2\"")
        .replace("sweep_deg = [0, 15, 25, 35, 45]", "sweep_deg = 35");
    let file = dir.join("o.toml");
    std::fs::write(&file, &text).expect("write");
    let out = dir.join("out");
    let (code, stdout, stderr) = crate::wingdiv(&[
        "optimize",
        file.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("case2-L35") && stdout.contains("fiber_deg"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimum.json")).expect("optimum.json")).expect("json");
    let case = &v["cases"][0];
    let best = &case["runs"][case["best"].as_u64().expect("best") as usize];
    let theta = best["x"][0].as_f64().expect("x");
    let u = best["speed_fts"].as_f64().expect("U_D");
    assert_eq!(case["runs"].as_array().map(Vec::len), Some(3));
    let history = std::fs::read_to_string(out.join("history.csv")).expect("history.csv");
    assert!(history.lines().count() > 3, "{history}");
    assert!(out.join("convergence_0.png").is_file() && out.join("convergence_0.svg").is_file());
    // optimize.mcap: one /optimize message per evaluation (as history.csv's rows), one
    // /optimize/run per start, each valid JSON of its channel's schema name.
    let bytes = std::fs::read(out.join("optimize.mcap")).expect("optimize.mcap");
    let (mut evaluations, mut runs) = (0, 0);
    for m in wingdiv_viz::mcap_sink::mcap::MessageStream::new(&bytes).expect("mcap") {
        let m = m.expect("message");
        let v: serde_json::Value = serde_json::from_slice(&m.data).expect("json");
        match m.channel.topic.as_str() {
            "/optimize" => {
                evaluations += 1;
                assert!(v["x"].is_array() && v["capped_speed_fts"].is_number(), "{v}");
            }
            "/optimize/run" => runs += 1,
            t => panic!("topic {t}"),
        }
        assert!(
            m.channel
                .schema
                .as_ref()
                .is_some_and(|s| s.name.starts_with("wingdiv.Optimize"))
        );
    }
    assert_eq!((evaluations, runs), (history.lines().count() - 1, 3));
    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(report.contains("| case2-L35") && report.contains("holds"), "{report}");
    // optimize.rrd (the example's rerun sink): the objective and each iterate's wing and mode.
    let rrd = wingdiv_viz::rerun_sink::summarize_rrd(&out.join("optimize.rrd")).unwrap_or_else(|e| panic!("{e}"));
    for entity in [
        "/optimize/case_0/U_D/start_1",
        "/optimize/case_0/x/fiber_deg/start_3",
        "/optimize/case_0/start_2/wing/mode/skin",
    ] {
        assert!(
            rrd.entities.contains_key(entity),
            "no {entity}: {:?}",
            rrd.entities.keys().collect::<Vec<_>>()
        );
    }
    // The same design as a study case.
    let check = text
        .replace("fiber_deg = 0\n", &format!("fiber_deg = {theta:?}\n"))
        .replace(
            "dir = \"wingdiv-out-optimize\"",
            &format!("dir = {:?}", dir.join("check").display().to_string()),
        );
    let cfile = dir.join("c.toml");
    std::fs::write(&cfile, check).expect("write");
    let (code, _, stderr) = crate::wingdiv(&["study", cfile.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(dir.join("check/results.csv")).expect("results.csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1).expect("row").split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap_or_else(|| panic!("no {n}"));
    let u_study: f64 = row[col("speed_fts")].parse().expect("speed");
    assert!((u_study / u - 1.0).abs() < 1e-12, "optimum {u}, study {u_study}");
    // At the maximum the sensitivity vanishes (SLSQP's ftol 1e-8).
    let dq: f64 = row[col("dq_psi_d_fiber_deg")].parse().expect("dq");
    let q: f64 = row[col("q_psi")].parse().expect("q");
    assert!(dq.abs() < 1e-4 * q, "dq/dθ = {dq} psi/deg at q = {q}");
    // Without [optimize]
    let plain = dir.join("p.toml");
    std::fs::write(
        &plain,
        text.split("[optimize]").next().expect("head").to_string() + "[[cases]]\nlayup = \"case1\"\n",
    )
    .expect("write");
    let (code, _, stderr) = crate::wingdiv(&["optimize", plain.to_str().expect("utf-8")]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("p.toml") && stderr.contains("no [optimize] table"),
        "{stderr}"
    );
}
