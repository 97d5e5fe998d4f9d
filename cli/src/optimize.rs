//! `wingdiv optimize FILE.toml [--out DIR]`: the study file's `[optimize]` table run by SLSQP
//! with the analytic divergence sensitivities (`wingdiv_study::optimize`); writes
//! `optimum.json`, `report.md`, `history.csv`, `optimize.mcap` (channels `/optimize`, one
//! message per evaluation, and `/optimize/run`), one convergence figure per case and, with the
//! study's `rerun` sink, `optimize.rrd` (each evaluation's wing and divergence mode on the
//! `iteration` timeline).

use anyhow::{Context, Result};
use std::path::PathBuf;
use wingdiv_study::Study;
use wingdiv_study::optimize::OptimizeReport;
use wingdiv_study::optimize::{history_csv, optimize, report_md};
use wingdiv_viz::convergence::{ConvergenceRun, write_convergence};
use wingdiv_viz::mcap_sink::{OptimizeEvaluationMessage, OptimizeRecord, OptimizeRunMessage, write_optimize_recording};

/// `wingdiv optimize` arguments.
#[derive(clap::Args, Debug, Clone)]
pub struct OptimizeArgs {
    /// The study file, with an `[optimize]` table.
    pub file: PathBuf,
    /// Output directory (default: the study's [output] dir).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Run the optimisation and write its outputs.
pub fn run(a: &OptimizeArgs) -> Result<()> {
    let study = Study::read(&a.file)?;
    let out = a.out.clone().unwrap_or_else(|| study.output_dir());
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create the directory", out.display()))?;
    // A rerun recording when the study's sinks ask for one: each evaluation's wing and
    // divergence mode on the `iteration` timeline.
    let rerun = study.info.sinks.iter().any(|s| s == "rerun");
    let report =
        optimize(&study, rerun, &mut |l| eprintln!("{l}")).map_err(|e| anyhow::anyhow!("{}: {e}", a.file.display()))?;
    let json = serde_json::to_string_pretty(&report)? + "\n";
    let mut written = Vec::new();
    let path = out.join("optimum.json");
    wingdiv_core::fsio::write_atomic(&path, json.as_bytes())?;
    written.push(path);
    let path = out.join("report.md");
    wingdiv_core::fsio::write_atomic(&path, report_md(&report, &study).as_bytes())?;
    written.push(path);
    let path = out.join("history.csv");
    wingdiv_core::fsio::write_atomic(&path, history_csv(&report).as_bytes())?;
    written.push(path);
    let path = out.join("optimize.mcap");
    written.push(
        write_optimize_recording(&path, &records(&report)).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?,
    );
    if rerun {
        let path = out.join("optimize.rrd");
        record_rerun(&path, &report)?;
        written.push(path);
    }
    for (i, c) in report.cases.iter().enumerate() {
        if c.runs.is_empty() {
            continue;
        }
        let runs: Vec<ConvergenceRun> = c
            .runs
            .iter()
            .map(|r| ConvergenceRun {
                label: format!("from {:?}", r.start),
                points: r
                    .history
                    .iter()
                    .map(|e| (e.evaluation as f64, e.objective_fts))
                    .collect(),
            })
            .collect();
        // The speed limit as a line only where the runs come near it (else it squashes them).
        let top = runs
            .iter()
            .flat_map(|r| r.points.iter().map(|p| p.1))
            .fold(0.0, f64::max);
        let limit = report.speed_limit_fts;
        let near = top >= limit / 3.0;
        let both = report.objective == wingdiv_study::optimize::Objective::DivergenceAndFlutter;
        written.extend(
            write_convergence(
                &out,
                &format!("convergence_{i}"),
                &format!("SLSQP convergence: {}", c.case),
                &format!(
                    "variables {}; {} capped at the speed limit, {limit:.0} ft/s{}",
                    c.variables.join(", "),
                    if both { "the lower of U_D and U_F" } else { "U_D" },
                    if near { " (line)" } else { "" }
                ),
                if both {
                    "min(U_D, U_F, U_limit) (ft/s)"
                } else {
                    "min(U_D, U_limit) (ft/s)"
                },
                &runs,
                near.then_some(limit),
            )
            .map_err(|e| anyhow::anyhow!("{}: {e}", out.display()))?,
        );
    }
    for c in &report.cases {
        match c.best.and_then(|b| c.runs.get(b)) {
            Some(r) => println!(
                "{}: {} = [{}], U_D {}{}{}{}",
                c.case,
                c.variables.join(", "),
                c.variables
                    .iter()
                    .zip(&r.x)
                    .map(|(n, v)| if n.ends_with("_deg") {
                        format!("{v:.3} deg")
                    } else {
                        format!("{v:.5}")
                    })
                    .collect::<Vec<_>>()
                    .join(", "),
                r.speed_fts.map_or("none".to_string(), |u| format!("{u:.1} ft/s")),
                if r.divergence_eliminated {
                    format!(" (divergence eliminated up to {:.0} ft/s)", report.speed_limit_fts)
                } else {
                    String::new()
                },
                r.mass_ratio
                    .map_or(String::new(), |m| format!(", mass {m:.6} x the case's")),
                match r.flutter_free {
                    None => String::new(),
                    Some(true) => format!(", no flutter up to {:.0} ft/s", report.speed_limit_fts),
                    Some(false) => format!(
                        ", U_F {}",
                        r.flutter_speed_fts.map_or("-".to_string(), |u| format!("{u:.1} ft/s"))
                    ),
                }
            ),
            None => println!("{}: {}", c.case, c.error.as_deref().unwrap_or("no run succeeded")),
        }
    }
    eprintln!("wrote {} files to {}", written.len(), out.display());
    Ok(())
}

/// The recording's messages: each run's evaluations, then its outcome.
fn records(r: &OptimizeReport) -> Vec<OptimizeRecord> {
    let mut out = Vec::new();
    for (ci, c) in r.cases.iter().enumerate() {
        for (si, run) in c.runs.iter().enumerate() {
            for e in &run.history {
                out.push(OptimizeRecord::Evaluation(OptimizeEvaluationMessage {
                    case_index: ci,
                    case: c.case.clone(),
                    start: si + 1,
                    evaluation: e.evaluation,
                    variables: c.variables.clone(),
                    x: e.x.clone(),
                    q_psi: e.q_psi,
                    speed_fts: e.speed_fts,
                    capped_speed_fts: e.capped_speed_fts,
                    gradient: e.gradient.clone(),
                    flutter_speed_fts: e.flutter_speed_fts,
                    flutter_gradient: e.flutter_gradient.clone(),
                    objective_fts: e.objective_fts,
                }));
            }
            out.push(OptimizeRecord::Run(OptimizeRunMessage {
                case_index: ci,
                case: c.case.clone(),
                start: si + 1,
                start_x: run.start.clone(),
                status: run.status.clone(),
                x: run.x.clone(),
                speed_fts: run.speed_fts,
                capped_speed_fts: run.capped_speed_fts,
                divergence_eliminated: run.divergence_eliminated,
                flutter_speed_fts: run.flutter_speed_fts,
                flutter_constraint_met: run.flutter_constraint_met,
                objective_fts: run.objective_fts,
                projected_gradient_norm: run.projected_gradient_norm,
                evaluations: run.evaluations,
                error: run.error.clone(),
                stopped: run.stopped.clone(),
                best: c.best == Some(si),
            }));
        }
    }
    out
}

/// optimize.rrd: every evaluation of every run (`wingdiv_viz::rerun_sink::log_optimize_evaluation`).
fn record_rerun(path: &std::path::Path, r: &OptimizeReport) -> Result<()> {
    use wingdiv_viz::rerun_sink::{log_optimize_evaluation, open_recording};
    let tmp = wingdiv_core::fsio::temp_path(path);
    let rec = open_recording(&wingdiv_viz::RerunTarget::Save(tmp.clone()), "wingdiv-optimize")?;
    let fail = |e: &dyn std::fmt::Display| anyhow::anyhow!("{}: {e}", path.display());
    for (ci, c) in r.cases.iter().enumerate() {
        for (si, run) in c.runs.iter().enumerate() {
            for e in &run.history {
                log_optimize_evaluation(
                    &rec,
                    ci,
                    si + 1,
                    e.evaluation,
                    e.objective_fts,
                    &c.variables,
                    &e.x,
                    e.mode.as_ref(),
                )
                .map_err(|e| fail(&e))?;
            }
        }
    }
    rec.flush_blocking().map_err(|e| fail(&e))?;
    drop(rec);
    wingdiv_core::fsio::commit_temp(&tmp, path).map_err(|e| fail(&e))?;
    Ok(())
}
