//! The MCAP recording of a study (issue 7): read back through the `mcap` crate's own reader,
//! and replayed into the study outputs.
//!
//! Source: the recording contract of issue 7 and `viz/src/mcap_sink/` / `docs/mcap.md`.
//! Checked:
//! - the file has a summary section, statistics with a message count per channel, chunk
//!   indexes (with message index offsets) on every chunk, and the chunk compression asked for
//!   (zstd and lz4 from the same run);
//! - every channel is JSON with a `jsonschema` schema, and every message validates against
//!   the schema stored in the file (the schemas are derived from the message types with
//!   schemars; the validator is `boon`, an independent implementation, checked on bad
//!   messages too);
//! - every case is present exactly once, by its stable index, with log times in completion
//!   order inside the run's wall-clock window;
//! - a cancelled run leaves a valid, indexed recording of exactly its finished cases;
//! - the replay (`wingdiv_viz::replay`) rebuilds results.csv, results.json, report.md and the
//!   figures byte for byte from the recording alone, and re-sends the run's events.
//!
//! - without `modes = true` the recording still carries every mode (box forces, natural modes),
//!   marked not stored, and results.json (direct and replayed) carries none.
//!
//! Study: the built-in thesis study (3 natural modes per structure) reduced to every 23rd case
//! plus its θ = 0 references, with modes on (and off, for the lean check).
//! Reference: the outputs written directly by the same run; tolerance: exact (bytes), since
//! the recording stores every number in shortest round-trip form.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use wingdiv_core::results::{Event, Fanout, Observer, StudySummary};
use wingdiv_elements as _;
use wingdiv_plugins as _;
use wingdiv_study::{RunOptions, Study, run, thesis};
use wingdiv_viz::mcap_sink::{self, Compression, McapObserver, mcap, schemas};

/// Every violation of `value` against `schema`, by an independent JSON Schema validator
/// (`boon`, draft 2020-12), each as its instance location and message (the leaves of the
/// validator's error tree).
pub(super) fn validate(schema: &serde_json::Value, value: &serde_json::Value) -> Vec<String> {
    let mut schemas = boon::Schemas::new();
    let mut compiler = boon::Compiler::new();
    let url = "urn:wingdiv:schema";
    compiler.add_resource(url, schema.clone()).expect("schema resource");
    let id = compiler
        .compile(url, &mut schemas)
        .unwrap_or_else(|e| panic!("the schema does not compile: {e}"));
    match schemas.validate(value, id) {
        Ok(()) => Vec::new(),
        Err(e) => {
            fn leaves(e: &boon::ValidationError<'_, '_>, out: &mut Vec<String>) {
                if e.causes.is_empty() {
                    out.push(format!("{}: {}", e.instance_location, e.kind));
                }
                for c in &e.causes {
                    leaves(c, out);
                }
            }
            let mut out = Vec::new();
            leaves(&e, &mut out);
            out
        }
    }
}
use wingdiv_viz::{OutputObserver, Sinks, read_recording};

/// The replay wrote as many files as the run (`again`), and each of the run's `files` has a
/// byte-identical copy in `replayed`.
pub(super) fn same_files(files: &[PathBuf], again: &[PathBuf], replayed: &Path) {
    assert_eq!(again.len(), files.len());
    for f in files {
        let name = f.file_name().expect("name");
        let a = std::fs::read(f).expect("original");
        let b = std::fs::read(replayed.join(name)).expect("replayed");
        assert!(a == b, "{} differs after replay", name.to_string_lossy());
    }
}

pub(super) fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::create_dir_all(&dir);
    dir
}

fn small_study(dir: &Path) -> Study {
    let mut s = thesis().unwrap_or_else(|e| panic!("{e}")).reduced(23);
    s.modes = true;
    s.info.output_dir = dir.display().to_string();
    s
}

fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

/// Everything checked on one recording file; returns the message counts per topic.
fn check_file(path: &Path, compression: &str, summary: &StudySummary, window: (u64, u64)) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let s = mcap::Summary::read(&bytes)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .unwrap_or_else(|| panic!("{}: no summary section", path.display()));
    let stats = s.stats.as_ref().expect("statistics record");
    assert!(!s.chunk_indexes.is_empty(), "chunk indexes");
    for c in &s.chunk_indexes {
        assert_eq!(c.compression, compression, "chunk compression");
        assert!(!c.message_index_offsets.is_empty(), "message indexes of a chunk");
        assert!(c.message_index_length > 0);
    }
    assert_eq!(stats.chunk_count as usize, s.chunk_indexes.len());
    let topics: Vec<&str> = schemas().iter().map(|(t, _, _)| *t).collect();
    assert_eq!(s.channels.len(), topics.len());
    let mut by_topic = std::collections::BTreeMap::new();
    for (id, ch) in &s.channels {
        assert_eq!(ch.message_encoding, "json", "{}", ch.topic);
        let schema = ch.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let count = stats.channel_message_counts.get(id).copied().unwrap_or(0);
        by_topic.insert(ch.topic.clone(), count);
    }
    let n = summary.results.len() as u64;
    assert_eq!(by_topic[mcap_sink::TOPIC_STUDY], 1);
    assert_eq!(by_topic[mcap_sink::TOPIC_CASE_DEFINITION], n);
    assert_eq!(by_topic[mcap_sink::TOPIC_CASE_RESULT], n);
    assert_eq!(by_topic[mcap_sink::TOPIC_SUMMARY], 1);
    let n_modes = summary.results.iter().filter(|r| r.mode.is_some()).count();
    assert!(n_modes > 0, "the study asks for modes");
    assert!(by_topic[mcap_sink::TOPIC_MODEL] >= 1 && by_topic[mcap_sink::TOPIC_MODEL] <= n_modes as u64);
    eprintln!("{}: {} bytes, {compression}, {by_topic:?}", path.display(), bytes.len());

    // Every message against the schema stored in the file.
    let mut seen = vec![0usize; summary.info.n_cases];
    let mut last_t = 0;
    let mut total = 0u64;
    for m in mcap::MessageStream::new(&bytes).unwrap_or_else(|e| panic!("{e}")) {
        let m = m.unwrap_or_else(|e| panic!("{e}"));
        total += 1;
        let schema = m.channel.schema.as_ref().expect("schema");
        let schema: serde_json::Value = serde_json::from_slice(&schema.data).expect("schema is JSON");
        let value: serde_json::Value = serde_json::from_slice(&m.data).expect("message is JSON");
        let errors = validate(&schema, &value);
        assert!(
            errors.is_empty(),
            "{} message {}: {errors:?}",
            m.channel.topic,
            m.sequence
        );
        assert!(m.log_time >= window.0 && m.log_time <= window.1, "log time in the run");
        assert!(m.log_time >= last_t, "log times in write (completion) order");
        last_t = m.log_time;
        if m.channel.topic == mcap_sink::TOPIC_CASE_RESULT {
            let i = value["index"].as_u64().expect("index") as usize;
            assert_eq!(m.sequence as usize, i, "sequence = case index");
            seen[i] += 1;
        }
    }
    assert_eq!(total, stats.message_count);
    for r in &summary.results {
        assert_eq!(seen[r.index], 1, "case {} recorded once", r.index);
    }
}

#[test]
fn recording_reads_back_with_every_case_and_valid_schemas() {
    let dir = scratch("mcap-readback");
    let study = small_study(&dir);
    let zstd = dir.join("zstd.mcap");
    let lz4 = dir.join("lz4.mcap");
    let a = McapObserver::to_file(&zstd, Some(Compression::Zstd));
    let b = McapObserver::to_file(&lz4, Some(Compression::Lz4));
    let (oa, ob) = (a.outcome(), b.outcome());
    let mut sinks = Fanout::new().with(a).with(b);
    let t0 = now_ns();
    let summary = run(&study, &RunOptions::default(), &mut sinks);
    let t1 = now_ns();
    for o in [oa, ob] {
        match o.lock().expect("lock").take() {
            Some(Ok(_)) => {}
            other => panic!("recording: {other:?}"),
        }
    }
    assert!(!summary.cancelled && summary.results.len() == study.cases.len());
    check_file(&zstd, "zstd", &summary, (t0, t1));
    check_file(&lz4, "lz4", &summary, (t0, t1));
    // No temporary file is left beside the recordings.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

#[test]
fn validator_rejects_bad_messages() {
    let all = schemas();
    let (_, _, result) = all
        .iter()
        .find(|(t, _, _)| *t == mcap_sink::TOPIC_CASE_RESULT)
        .expect("result schema");
    let good = serde_json::json!({
        "index": 3, "case": "c", "diverges": true, "q": 1.5, "q_psi": 1.5, "speed_fts": 10.0,
        "speed": 10.0, "roots": [{"q": 1.5, "kind": "divergence", "imag": 0.0}],
        "mode": {"model": 0, "box_angles": [1.0], "translations": [[0.0, 0.0, 1.0]], "box_forces": [2.5],
                 "stored": false, "natural_modes": [{"frequency_hz": 3.0, "eigenvalue": 355.3,
                 "translations": [[0.0, 0.0, 1.0]]}]},
        "error": null
    });
    assert_eq!(validate(result, &good), Vec::<String>::new());
    // Each violation is found at its place (a place inside an optional or enumerated value is
    // also reported against the branches it fails, so the check is by place, not by count).
    let at = |errors: &[String], place: &str, says: &str| {
        assert!(
            errors
                .iter()
                .any(|e| e.starts_with(&format!("{place}: ")) && e.contains(says)),
            "no violation at '{place}' saying '{says}' in {errors:#?}"
        )
    };
    let mut bad = good.clone();
    bad["index"] = serde_json::json!(-1);
    bad["roots"][0]["kind"] = serde_json::json!("sideways");
    bad["mode"]["translations"][0] = serde_json::json!([0.0, 1.0]);
    bad["extra"] = serde_json::json!(1);
    bad.as_object_mut().expect("object").remove("case");
    let e = validate(result, &bad);
    at(&e, "", "case");
    at(&e, "/index", "-1");
    at(&e, "/roots/0/kind", "divergence");
    at(&e, "/mode/translations/0", "3");
    at(&e, "", "extra");
    let mut bad = good.clone();
    bad["mode"]["natural_modes"][0]["frequency_hz"] = serde_json::json!("fast");
    at(&validate(result, &bad), "/mode/natural_modes/0/frequency_hz", "number");
    let mut bad = good.clone();
    bad["mode"].as_object_mut().expect("object").remove("box_forces");
    let e = validate(result, &bad);
    // box_forces has a default (old recordings lack it), so it is not required.
    assert!(e.is_empty(), "{e:#?}");
}

/// Sets the cancellation flag once `after` cases finished.
struct CancelAfter(Arc<AtomicBool>, Arc<AtomicUsize>, usize);
impl Observer for CancelAfter {
    fn event(&mut self, e: &Event<'_>) {
        if let Event::CaseFinished(_) = e
            && self.1.fetch_add(1, Ordering::SeqCst) + 1 >= self.2
        {
            self.0.store(true, Ordering::SeqCst);
        }
    }
}

#[test]
fn cancelled_run_leaves_a_valid_indexed_recording() {
    let dir = scratch("mcap-cancel");
    let study = small_study(&dir);
    let cancel = Arc::new(AtomicBool::new(false));
    let rec = McapObserver::new(&dir);
    let outcome = rec.outcome();
    let mut sinks = Fanout::new()
        .with(CancelAfter(cancel.clone(), Arc::new(AtomicUsize::new(0)), 4))
        .with(rec);
    let options = RunOptions {
        cancel: Some(cancel),
        threads: Some(1),
        ..Default::default()
    };
    let t0 = now_ns();
    let summary = run(&study, &options, &mut sinks);
    let t1 = now_ns();
    assert!(summary.cancelled, "the run was cancelled");
    assert!(
        summary.results.len() < study.cases.len(),
        "{} cases",
        summary.results.len()
    );
    let path = match outcome.lock().expect("lock").take() {
        Some(Ok(p)) => p,
        other => panic!("recording: {other:?}"),
    };
    check_file(&path, "zstd", &summary, (t0, t1));
    let r = read_recording(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.cancelled, Some(true));
    same_results(&r.results, &summary.results);
}

/// The first difference between two JSON values, as a pointer and the two values.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> Option<String> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for k in x.keys().chain(y.keys()) {
                let (u, v) = (x.get(k).unwrap_or(&Value::Null), y.get(k).unwrap_or(&Value::Null));
                if let Some(d) = first_difference(u, v, &format!("{at}/{k}")) {
                    return Some(d);
                }
            }
            None
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (u, v))| first_difference(u, v, &format!("{at}/{i}"))),
        _ if a == b => None,
        _ => Some(format!("{at}: {a} != {b}")),
    }
}

/// The replayed results equal the run's, field by field (reports the first difference).
fn same_results(replayed: &[wingdiv_core::results::CaseResult], run: &[wingdiv_core::results::CaseResult]) {
    assert_eq!(replayed.len(), run.len(), "number of cases");
    let a = serde_json::to_value(replayed).expect("json");
    let b = serde_json::to_value(run).expect("json");
    if let Some(d) = first_difference(&a, &b, "") {
        panic!("replayed results differ from the run's at {d}");
    }
}

/// Counts the replayed events.
#[derive(Default)]
struct Tally(Arc<AtomicUsize>, Arc<AtomicUsize>);
impl Observer for Tally {
    fn event(&mut self, e: &Event<'_>) {
        match e {
            Event::CaseFinished(_) => self.0.fetch_add(1, Ordering::SeqCst),
            Event::StudyFinished(_) => self.1.fetch_add(1, Ordering::SeqCst),
            _ => 0,
        };
    }
}

#[test]
fn replay_rebuilds_the_outputs_byte_for_byte() {
    replay_check("mcap-replay", true);
}

/// Without `modes = true` the recording still carries the modes (the `mcap` sink computes
/// them), results.json does not (`"mode": null`), and the replay gives the same lean file.
#[test]
fn replay_without_stored_modes_keeps_results_json_lean() {
    replay_check("mcap-replay-lean", false);
}

fn replay_check(name: &str, modes: bool) {
    let dir = scratch(name);
    let original = dir.join("run");
    let mut study = small_study(&original);
    study.modes = modes;
    let outputs = OutputObserver::new(&original, Sinks::all());
    let written = outputs.outcome();
    let mut sinks = Fanout::new().with(outputs).with(McapObserver::new(&original));
    let summary = run(&study, &RunOptions::default(), &mut sinks);
    drop(sinks);
    let files = match written.lock().expect("lock").take() {
        Some(Ok(f)) => f,
        other => panic!("outputs: {other:?}"),
    };
    let rec = read_recording(&original.join(mcap_sink::MCAP_FILE)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(rec.info, summary.info);
    let with_mode: Vec<_> = rec.results.iter().filter_map(|r| r.mode.as_ref()).collect();
    assert_eq!(with_mode.len(), summary.results.iter().filter(|r| r.diverges).count());
    for m in &with_mode {
        assert_eq!(m.stored, modes);
        assert_eq!(m.box_forces.len(), m.box_angles.len());
        assert_eq!(m.natural_modes.len(), study.natural_modes, "natural modes recorded");
    }
    let json = std::fs::read_to_string(original.join("results.json")).expect("results.json");
    assert_eq!(
        json.contains("\"box_forces\""),
        modes,
        "results.json carries modes only when stored"
    );
    same_results(&rec.results, &summary.results);
    assert_eq!(rec.claims, summary.claims);
    let replayed = dir.join("replay");
    let again = rec
        .write_outputs(&replayed, &Sinks::all())
        .unwrap_or_else(|e| panic!("{e}"));
    same_files(&files, &again, &replayed);
    let csv = dir.join("table.csv");
    rec.write_csv_file(&csv).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        std::fs::read(&csv).expect("csv"),
        std::fs::read(original.join("results.csv")).expect("csv")
    );
    let tally = Tally::default();
    let (cases, ends) = (tally.0.clone(), tally.1.clone());
    let mut t = tally;
    rec.replay(&mut t);
    assert_eq!(cases.load(Ordering::SeqCst), summary.results.len());
    assert_eq!(ends.load(Ordering::SeqCst), 1);
}

#[test]
fn log_and_warnings_are_recorded() {
    let dir = scratch("mcap-log");
    let info = thesis().unwrap_or_else(|e| panic!("{e}")).info;
    let mut rec = McapObserver::new(&dir);
    let outcome = rec.outcome();
    rec.event(&Event::StudyStarted(&info));
    rec.event(&Event::Log("hello"));
    rec.event(&Event::Warning("look, a comma, and a \"quote\""));
    let summary = StudySummary {
        info: info.clone(),
        results: Vec::new(),
        claims: Vec::new(),
        cancelled: true,
        elapsed_s: 0.0,
    };
    rec.event(&Event::StudyFinished(&summary));
    let path = match outcome.lock().expect("lock").take() {
        Some(Ok(p)) => p,
        other => panic!("recording: {other:?}"),
    };
    let r = read_recording(&path).unwrap_or_else(|e| panic!("{e}"));
    let lines: Vec<(bool, &str)> = r.log.iter().map(|l| (l.warning, l.text.as_str())).collect();
    assert_eq!(lines, [(false, "hello"), (true, "look, a comma, and a \"quote\"")]);
    assert_eq!(r.info, info);
    assert!(r.results.is_empty() && r.cancelled == Some(true));
}

/// `optimize.mcap` (`wingdiv optimize`): both channels carry schemas that their messages
/// validate against (boon), in the order written, with log times in that order; an optimisation
/// recorded twice gives the same messages with the same log times.
#[test]
fn optimize_recording_validates_and_is_reproducible() {
    use wingdiv_viz::mcap_sink::{
        OptimizeEvaluationMessage, OptimizeRecord, OptimizeRunMessage, optimize_schemas, write_optimize_recording,
    };
    let dir = scratch("optimize-recording");
    let eval = |k: usize, x: f64| {
        OptimizeRecord::Evaluation(OptimizeEvaluationMessage {
            case_index: 0,
            case: "case2-L35".into(),
            start: 1,
            evaluation: k,
            variables: vec!["fiber_deg".into()],
            x: vec![x],
            q_psi: Some(6.9),
            speed_fts: if k == 1 { None } else { Some(756.3) },
            capped_speed_fts: 756.3,
            gradient: vec![1e-6],
            flutter_speed_fts: Some(1020.5),
            flutter_gradient: vec![-3.2],
            objective_fts: 756.3,
        })
    };
    let records = vec![
        eval(1, 0.0),
        eval(2, 16.02),
        OptimizeRecord::Run(OptimizeRunMessage {
            case_index: 0,
            case: "case2-L35".into(),
            start: 1,
            start_x: vec![0.0],
            status: "FtolReached".into(),
            x: vec![16.02],
            speed_fts: Some(756.3),
            capped_speed_fts: 756.3,
            divergence_eliminated: false,
            flutter_speed_fts: Some(1020.5),
            flutter_constraint_met: Some(true),
            objective_fts: 756.3,
            projected_gradient_norm: 5e-11,
            evaluations: 2,
            error: None,
            stopped: None,
            best: true,
        }),
    ];
    let a = write_optimize_recording(&dir.join("a.mcap"), &records).unwrap_or_else(|e| panic!("{e}"));
    let b = write_optimize_recording(&dir.join("b.mcap"), &records).unwrap_or_else(|e| panic!("{e}"));
    let bytes = std::fs::read(&a).expect("read");
    let messages = |bytes: &[u8]| -> Vec<(String, u64, Vec<u8>)> {
        mcap::MessageStream::new(bytes)
            .expect("mcap")
            .map(|m| {
                let m = m.expect("message");
                (m.channel.topic.clone(), m.log_time, m.data.to_vec())
            })
            .collect()
    };
    assert_eq!(
        messages(&bytes),
        messages(&std::fs::read(&b).expect("read")),
        "not reproducible"
    );
    let schemas: std::collections::BTreeMap<&str, serde_json::Value> =
        optimize_schemas().into_iter().map(|(t, _, s)| (t, s)).collect();
    let mut topics = Vec::new();
    let mut last = 0;
    for m in mcap::MessageStream::new(&bytes).expect("mcap") {
        let m = m.expect("message");
        let v: serde_json::Value = serde_json::from_slice(&m.data).expect("json");
        let errors = validate(&schemas[m.channel.topic.as_str()], &v);
        assert!(errors.is_empty(), "{}: {errors:?}", m.channel.topic);
        assert!(m.log_time >= last);
        last = m.log_time;
        topics.push(m.channel.topic.clone());
    }
    assert_eq!(topics, ["/optimize", "/optimize", "/optimize/run"]);
}
