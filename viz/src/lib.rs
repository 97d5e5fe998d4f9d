//! wingdiv sinks: the outputs of a parametric study, fed only by the result types of
//! [`wingdiv_core::results`] (never by the aero solvers).
//!
//! ```text
//!   study runner ──Event──> OutputObserver ──StudyFinished──> write_outputs(dir, ..)
//!                      └──> ProgressObserver (indicatif bar on a terminal, hidden otherwise)
//!
//!   write_outputs: results.csv, results.json      (tables)
//!                  fig*.svg + fig*.png            (plots)
//!                  report.md                      (report: summary table and thesis claims)
//! ```
//!
//! Every file is written to a temporary name beside its target and renamed into place, so a
//! file is either whole or absent, also when a run is interrupted.

pub mod bench_plot;
pub mod convergence;
pub mod flutter_plot;
pub mod mcap_sink;
pub mod plots;
pub mod progress;
pub mod replay;
pub mod report;
#[cfg(feature = "rerun")]
pub mod rerun_sink;
pub mod tables;

mod draw;
mod select;

pub use mcap_sink::{MCAP_FILE, McapObserver};
pub use plots::write_plots;
pub use progress::ProgressObserver;
pub use replay::{Recording, read_recording};
pub use report::{report_markdown, write_report};
#[cfg(feature = "rerun")]
pub use rerun_sink::{RerunObserver, RerunOptions, RerunTarget};
pub use tables::{csv_string, json_string, write_csv, write_json};

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use wingdiv_core::results::{CaseResult, ClaimResult, Event, Observer, StudyInfo, StudySummary};

/// An output that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// A file or directory could not be created, written or renamed.
    #[error("{}: {source} (check that the output directory exists or can be created, and is writable)", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The results could not be serialised (a bug: every result type serialises).
    #[error("{}: could not serialise the results: {source}", path.display())]
    Json {
        /// The file being written.
        path: PathBuf,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
    /// A figure could not be drawn.
    #[error("{}: could not draw the figure: {message}", path.display())]
    Plot {
        /// The figure file.
        path: PathBuf,
        /// plotters' error, as text.
        message: String,
    },
    /// A file could not be written whole ([`wingdiv_core::fsio::write_atomic`]).
    #[error(transparent)]
    Write(#[from] wingdiv_core::fsio::WriteError),
    /// Several outputs failed; every other output was still written.
    #[error("{} outputs failed:\n{}", .0.len(), .0.iter().map(|e| format!("  {e}")).collect::<Vec<_>>().join("\n"))]
    Several(Vec<VizError>),
}

/// Which of this crate's outputs to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sinks {
    /// `results.csv` and `results.json`.
    pub tables: bool,
    /// The figures, as SVG and PNG.
    pub plots: bool,
    /// `report.md`.
    pub report: bool,
}

impl Sinks {
    /// Every output of this crate.
    pub fn all() -> Sinks {
        Sinks {
            tables: true,
            plots: true,
            report: true,
        }
    }

    /// The outputs named in a study's sink list (`tables`, `plots`, `report`). Names that other
    /// sinks handle (`mcap`, `rerun`, `progress`) are ignored here; the study file parser
    /// rejects unknown names.
    pub fn from_names<S: AsRef<str>>(names: &[S]) -> Sinks {
        let has = |n: &str| names.iter().any(|s| s.as_ref() == n);
        Sinks {
            tables: has("tables"),
            plots: has("plots"),
            report: has("report"),
        }
    }

    /// Whether no output of this crate is on.
    pub fn is_empty(&self) -> bool {
        !(self.tables || self.plots || self.report)
    }
}

/// Write the study outputs selected by `sinks` into `dir` (created if missing), and return
/// the files written, in a fixed order.
///
/// `results` may come in any order: outputs are sorted by [`CaseResult::index`]. `claims` are
/// the thesis claims evaluated on the results (empty for other studies); they go into the
/// report. An output that fails does not stop the others; all failures are returned together.
pub fn write_outputs(
    dir: &Path,
    info: &StudyInfo,
    results: &[CaseResult],
    claims: &[ClaimResult],
    sinks: &Sinks,
) -> Result<Vec<PathBuf>, VizError> {
    std::fs::create_dir_all(dir).map_err(|source| VizError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut sorted: Vec<&CaseResult> = results.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut written = Vec::new();
    let mut errors = Vec::new();
    let mut keep = |r: Result<Vec<PathBuf>, VizError>, written: &mut Vec<PathBuf>| match r {
        Ok(p) => written.extend(p),
        Err(VizError::Several(e)) => errors.extend(e),
        Err(e) => errors.push(e),
    };
    if sinks.tables {
        keep(write_csv(dir, &sorted).map(|p| vec![p]), &mut written);
        keep(write_json(dir, info, &sorted, claims).map(|p| vec![p]), &mut written);
    }
    let mut figures = Vec::new();
    if sinks.plots {
        let r = write_plots(dir, info, &sorted);
        if let Ok(p) = &r {
            figures = p.clone();
        }
        keep(r, &mut written);
    }
    if sinks.report {
        keep(
            write_report(dir, info, &sorted, claims, &figures).map(|p| vec![p]),
            &mut written,
        );
    }
    match errors.len() {
        0 => Ok(written),
        1 => Err(errors.remove(0)),
        _ => Err(VizError::Several(errors)),
    }
}

/// [`write_outputs`] for a finished (or cancelled) run.
pub fn write_summary(dir: &Path, summary: &StudySummary, sinks: &Sinks) -> Result<Vec<PathBuf>, VizError> {
    write_outputs(dir, &summary.info, &summary.results, &summary.claims, sinks)
}

/// What an [`OutputObserver`] did, read by the CLI after the run.
pub type OutputOutcome = Arc<Mutex<Option<Result<Vec<PathBuf>, VizError>>>>;

/// An observer that writes the outputs when the study finishes (also after a cancelled run,
/// with the cases that finished).
#[derive(Debug)]
pub struct OutputObserver {
    dir: PathBuf,
    sinks: Sinks,
    outcome: OutputOutcome,
}

impl OutputObserver {
    /// Write the `sinks` outputs into `dir` at the end of the run.
    pub fn new(dir: impl Into<PathBuf>, sinks: Sinks) -> OutputObserver {
        OutputObserver {
            dir: dir.into(),
            sinks,
            outcome: Arc::new(Mutex::new(None)),
        }
    }

    /// A handle to the outcome: `None` until the study finished, then the files written or
    /// the error.
    pub fn outcome(&self) -> OutputOutcome {
        self.outcome.clone()
    }
}

impl Observer for OutputObserver {
    fn event(&mut self, e: &Event<'_>) {
        if let Event::StudyFinished(summary) = e {
            let r = write_summary(&self.dir, summary, &self.sinks);
            if let Ok(mut slot) = self.outcome.lock() {
                *slot = Some(r);
            }
        }
    }
}

pub(crate) use wingdiv_core::fsio::temp_path;

/// Move a finished temporary file into place ([`wingdiv_core::fsio::commit_temp`]: fsync, then
/// rename; the temporary file is removed if that fails).
pub(crate) fn commit_temp(tmp: &Path, path: &Path) -> Result<(), VizError> {
    wingdiv_core::fsio::commit_temp(tmp, path).map_err(|source| VizError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Write `bytes` to `path` whole or not at all ([`wingdiv_core::fsio::write_atomic`]).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), VizError> {
    wingdiv_core::fsio::write_atomic(path, bytes).map_err(VizError::Write)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinks_from_names_ignores_other_sinks() {
        let s = Sinks::from_names(&["tables", "rerun", "report"]);
        assert_eq!(
            s,
            Sinks {
                tables: true,
                plots: false,
                report: true
            }
        );
        assert!(Sinks::from_names::<&str>(&[]).is_empty());
    }
}
