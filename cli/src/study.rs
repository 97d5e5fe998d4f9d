//! `wingdiv study [FILE]`: run a parametric divergence study (the built-in thesis study
//! without FILE) into its output directory.
//!
//! The run reports to observers (`wingdiv_core::results::Observer`); the sinks attach here:
//! a progress bar (on a terminal), and at the end `results.csv`, `results.json`, the figures
//! (SVG and PNG) and `report.md` (wingdiv_viz), each written atomically. Ctrl-C (SIGINT),
//! SIGTERM and SIGHUP set the cancellation flag: running cases finish, the finished cases are
//! written and recorded (exit code 130), nothing is half-written. `--resume` continues from
//! the recording. The output directory is locked while the study runs (`.wingdiv.lock`).
//!
//! ```text
//!   signal ─> cancel flag ─> runner stops before the next case ─> StudyFinished(cancelled)
//!                                                               ─> sinks rename their files into place
//!   --resume: study.mcap + .study.tmp-PID.mcap (dead PID) ─salvage─> finished cases (fingerprint checked)
//!             ─> runner reports them, runs the rest ─> outputs as an uninterrupted run
//! ```

use crate::output;
use anyhow::{Context, Result, anyhow};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use wingdiv_aero::study::{RunOptions, Study, export, resume, thesis};
use wingdiv_core::results::{CaseResult, Event, Fanout, Observer};
use wingdiv_viz::mcap_sink::{METADATA_FINGERPRINT, METADATA_STUDY, salvage};
use wingdiv_viz::{MCAP_FILE, McapObserver, OutputObserver, ProgressObserver, Sinks, read_recording};
use wingdiv_viz::{RerunObserver, RerunOptions, RerunTarget};

/// Arguments of `wingdiv study`.
#[derive(clap::Args, Debug, Default)]
pub struct StudyArgs {
    /// The study file (TOML); without it, the built-in thesis study (examples/thesis.toml).
    pub file: Option<PathBuf>,
    /// Output directory (default: the study file's [output] dir, `wingdiv-out`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write every case as a Nastran deck into this directory.
    #[arg(long)]
    pub export_bdf: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// rerun sink: `save FILE.rrd`, `spawn` or `connect [URL]` (default, when the study's sinks
    /// include "rerun": save `study.rrd` in the output directory).
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "TARGET"])]
    pub rerun: Option<Vec<String>>,
    /// Continue an interrupted run of the same study in its output directory from its
    /// recording (study.mcap, and the temporary recordings of runs killed outright): the
    /// finished cases are reused, only the others run; the outputs are those of an
    /// uninterrupted run.
    #[arg(long)]
    pub resume: bool,
}

/// Prints the start line, log lines and a one-line summary to stderr (warnings and failed
/// cases are printed by the progress observer).
struct Console;

impl Observer for Console {
    fn event(&mut self, e: &Event<'_>) {
        match e {
            Event::StudyStarted(i) => eprintln!("study {}: {} cases -> {}", i.name, i.n_cases, i.output_dir),
            Event::Warning(_) => {} // printed by the progress observer (above its bar)
            Event::Log(l) => eprintln!("{l}"),
            Event::StudyFinished(s) => eprintln!(
                "{} of {} cases in {:.3} s ({} diverge){}",
                s.results.len(),
                s.info.n_cases,
                s.elapsed_s,
                s.results.iter().filter(|r| r.diverges).count(),
                if s.cancelled { ", cancelled" } else { "" }
            ),
            Event::CaseFinished(_) => {}
        }
    }
}

/// Run the command.
pub fn run_study(a: &StudyArgs) -> Result<()> {
    // SIGINT, SIGTERM and SIGHUP (ctrlc's "termination" feature) set the cancellation flag:
    // running cases finish, the finished ones are written and recorded; a second signal
    // aborts at once (every file is still whole or absent: outputs go to temporary names).
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        // A second handler cannot be installed (tests run several studies in one process):
        // then Ctrl-C keeps its default behaviour.
        let _ = ctrlc::set_handler(move || {
            if c.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!(
                "\ninterrupted: finishing running cases, writing the finished ones (Ctrl-C again to abort; \
                 `wingdiv study --resume` continues)"
            );
        });
    }
    let mut study = match &a.file {
        Some(f) => Study::read(f)?,
        None => thesis()?,
    };
    if let Some(out) = &a.out {
        study.info.output_dir = out.display().to_string();
    }
    // --rerun asks for the rerun sink even when the study file does not (so modes are computed).
    if a.rerun.is_some() && !study.info.sinks.iter().any(|s| s == "rerun") {
        study.info.sinks.push("rerun".to_string());
    }
    let dir = study.output_dir();
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut lock = output::DirLock::acquire(&dir)?;
    let has_mcap = study.info.sinks.iter().any(|s| s == "mcap");
    let done = if a.resume {
        if !has_mcap {
            return Err(anyhow!(
                "--resume continues from the study's recording ({}), but the study's [output] sinks do not \
                 include \"mcap\": add it (then a run records its cases), or run without --resume",
                dir.join(MCAP_FILE).display()
            ));
        }
        previous_results(&study, &dir)?
    } else {
        // A fresh run: temporary files of runs killed outright are of no more use.
        for p in output::stale_temps(&dir) {
            let _ = std::fs::remove_file(p);
        }
        Vec::new()
    };
    let bdf_dir = a
        .export_bdf
        .clone()
        .or_else(|| study.export_bdf.then(|| dir.join("bdf")));
    if let Some(d) = &bdf_dir {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
        let mut n = 0;
        for c in &study.cases {
            if cancel.load(Ordering::SeqCst) {
                break;
            }
            let p = d.join(format!("{:04}-{}.bdf", c.index, c.label));
            output::write_atomic_with(&p, |w| {
                export::write_case_deck(&study, c, w).map_err(|e| anyhow!("{e}"))
            })?;
            n += 1;
        }
        eprintln!("wrote {n} decks to {}", d.display());
    }
    let outputs = OutputObserver::new(&dir, Sinks::from_names(&study.info.sinks));
    let outcome = outputs.outcome();
    let mut sinks = Fanout::new().with(ProgressObserver::new()).with(Console).with(outputs);
    // MCAP recording (issue 7): study.mcap in the output directory when the sinks name "mcap",
    // with the study's fingerprint as metadata (checked by --resume).
    let mcap_outcome = has_mcap.then(|| {
        let entries = BTreeMap::from([
            (METADATA_FINGERPRINT.to_string(), study.fingerprint()),
            ("n_cases".to_string(), study.cases.len().to_string()),
        ]);
        let o = McapObserver::new(&dir).with_metadata(METADATA_STUDY, entries);
        let outcome = o.outcome();
        sinks.push(o);
        outcome
    });
    // rerun sink (issue 7): --rerun, or study.rrd when the study's sinks name "rerun".
    let rerun = rerun_sink(a, &study, &dir)?;
    let rerun_outcome = rerun.as_ref().map(RerunObserver::outcome);
    rerun.into_iter().for_each(|o| sinks.push(o));
    let options = RunOptions {
        cancel: Some(cancel.clone()),
        threads: a.threads,
    };
    let summary = resume(&study, &options, &done, &mut sinks);
    drop(sinks); // every sink has finished its files
    match outcome.lock().ok().and_then(|mut o| o.take()) {
        Some(Ok(files)) => eprintln!("wrote {} files to {}", files.len(), dir.display()),
        Some(Err(e)) => return Err(anyhow!("{e}")),
        None => return Err(anyhow!("the study finished without writing its outputs")),
    }
    if let Some(errors) = rerun_outcome.and_then(|o| o.lock().ok().map(|e| e.clone()))
        && !errors.is_empty()
    {
        return Err(anyhow!(
            "rerun: {} log calls failed, first: {}",
            errors.len(),
            errors[0]
        ));
    }
    crate::replay::report_mcap(mcap_outcome)?; // MCAP recording (issue 7)
    if a.resume {
        // The new recording holds every case the old ones held: they are of no more use.
        for p in output::stale_temps(&dir) {
            let _ = std::fs::remove_file(p);
        }
    }
    lock.release();
    if summary.cancelled {
        std::process::exit(130);
    }
    Ok(())
}

/// The finished cases of earlier runs of `study` in `dir`, for `--resume`: from `study.mcap`
/// (a finished or interrupted run) and from the temporary recordings of runs killed outright
/// (`.study.tmp-PID.mcap` of a dead PID: every complete chunk is recovered, see
/// `wingdiv_viz::mcap_sink::salvage`). A recording of another study is an error; an empty
/// or unreadable temporary one is skipped with a note.
fn previous_results(study: &Study, dir: &Path) -> Result<Vec<CaseResult>> {
    let fingerprint = study.fingerprint();
    let mut sources: Vec<PathBuf> = Vec::new();
    let main = dir.join(MCAP_FILE);
    if main.exists() {
        sources.push(main.clone());
    }
    sources.extend(output::stale_temps(dir).into_iter().filter(|p| {
        p.file_name().is_some_and(|n| {
            n.to_string_lossy().starts_with(".study.tmp") && p.extension().is_some_and(|e| e == "mcap")
        })
    }));
    let mut done: BTreeMap<usize, CaseResult> = BTreeMap::new();
    let scratch = dir.join(format!(".resume.tmp-{}.mcap", std::process::id()));
    for src in &sources {
        let complete_file = src == &main;
        let salvaged = match salvage(src, &scratch) {
            Ok(s) => s,
            Err(e) if !complete_file => {
                eprintln!("resume: {}: skipped, nothing recoverable: {e}", src.display());
                continue;
            }
            Err(e) => {
                return Err(anyhow!(
                    "{e}\n{}: cannot resume from this recording; remove it (or run without --resume) to start over",
                    src.display()
                ));
            }
        };
        let recorded = salvaged
            .metadata
            .get(METADATA_STUDY)
            .and_then(|m| m.get(METADATA_FINGERPRINT));
        match recorded {
            None if salvaged.messages == 0 => {
                let _ = std::fs::remove_file(&scratch);
                eprintln!("resume: {}: skipped, it holds no message", src.display());
                continue;
            }
            None => {
                let _ = std::fs::remove_file(&scratch);
                return Err(anyhow!(
                    "{}: the recording carries no study fingerprint (written by an older wingdiv?), so it cannot be \
                     checked to be of this study; run without --resume to start over",
                    src.display()
                ));
            }
            Some(f) if *f != fingerprint => {
                let _ = std::fs::remove_file(&scratch);
                return Err(anyhow!(
                    "{}: the recording is of a different study (fingerprint {f}; this study's is {fingerprint}: its \
                     model, cases or settings differ); run without --resume to start over, or write into another \
                     directory with --out DIR",
                    src.display()
                ));
            }
            Some(_) => {}
        }
        let rec = read_recording(&scratch);
        let _ = std::fs::remove_file(&scratch);
        let rec = match rec {
            Ok(r) => r,
            Err(e) if !complete_file => {
                eprintln!("resume: {}: skipped: {e}", src.display());
                continue;
            }
            Err(e) => return Err(anyhow!("{e}\n{}: cannot resume from this recording", src.display())),
        };
        for r in &rec.results {
            let ok = study.cases.get(r.index).is_some_and(|c| c.label == r.case);
            if !ok {
                return Err(anyhow!(
                    "{}: recorded case {} ({}) is not case {} of this study; run without --resume to start over",
                    src.display(),
                    r.index,
                    r.case,
                    r.index
                ));
            }
        }
        let n = rec.results.len();
        for r in rec.results {
            done.entry(r.index).or_insert(r);
        }
        eprintln!(
            "resume: {}: {n} finished cases{}",
            src.display(),
            if salvaged.complete {
                String::new()
            } else {
                format!(
                    " (recovered from a recording cut off by a killed run: {} messages{})",
                    salvaged.messages,
                    salvaged.stopped.map(|s| format!(", then {s}")).unwrap_or_default()
                )
            }
        );
    }
    if sources.is_empty() {
        eprintln!("resume: no recording in {}: running every case", dir.display());
    }
    Ok(done.into_values().collect())
}

/// The rerun observer that `--rerun` or the study's "rerun" sink asks for (issue 7).
fn rerun_sink(a: &StudyArgs, study: &Study, dir: &std::path::Path) -> Result<Option<RerunObserver>> {
    let target = match &a.rerun {
        Some(words) => RerunTarget::parse(words).map_err(|e| anyhow!(e))?,
        None if study.info.sinks.iter().any(|s| s == "rerun") => RerunTarget::Save(RerunObserver::default_path(dir)),
        None => return Ok(None),
    };
    if !wingdiv_aero::study::computes_modes(study) {
        eprintln!("rerun: the study computes no modes: only the plots are logged");
    }
    Ok(Some(RerunObserver::new(&target, RerunOptions::default())?))
}
