//! `optimize.mcap`: the recording of a `wingdiv optimize` run.
//!
//! ```text
//!   /optimize       wingdiv.OptimizeEvaluation   one per objective evaluation, in order
//!   /optimize/run   wingdiv.OptimizeRun          one per start, after its evaluations
//! ```
//! Log times are the evaluations' order (1 ns apart from 0), not the wall clock, so the same
//! optimisation gives the same messages at the same times. Each channel carries the JSON Schema of its messages.

use super::PROFILE;
use super::observer::{io_error, register_channels};
use crate::{VizError, commit_temp, temp_path};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Topic of the evaluations.
pub const TOPIC_OPTIMIZE: &str = "/optimize";
/// Topic of the runs.
pub const TOPIC_OPTIMIZE_RUN: &str = "/optimize/run";

/// `/optimize`: one objective evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct OptimizeEvaluationMessage {
    /// The case's index in the study (0-based) and label.
    pub case_index: usize,
    /// Case label.
    pub case: String,
    /// Start number (1-based) within the case.
    pub start: usize,
    /// Evaluation number (1-based) within the run.
    pub evaluation: usize,
    /// The design variables' names.
    pub variables: Vec<String>,
    /// The design (deg).
    pub x: Vec<f64>,
    /// q_D (psi); null where the wing does not diverge.
    pub q_psi: Option<f64>,
    /// U_D (ft/s); null where the wing does not diverge.
    pub speed_fts: Option<f64>,
    /// min(U_D, U_limit) (ft/s): the objective of `objective = "divergence"`.
    pub capped_speed_fts: f64,
    /// Its gradient (ft/s per deg).
    pub gradient: Vec<f64>,
    /// U_F (ft/s) where flutter is analysed and a crossing lies in the range; else null.
    #[serde(default)]
    pub flutter_speed_fts: Option<f64>,
    /// dU_F/dx (ft/s per deg), where flutter is analysed (0 where capped); else empty.
    #[serde(default)]
    pub flutter_gradient: Vec<f64>,
    /// The objective (ft/s): min(U_D, U_limit), or min(U_D, U_F, U_limit).
    #[serde(default)]
    pub objective_fts: f64,
}

/// `/optimize/run`: one start's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct OptimizeRunMessage {
    /// The case's index in the study (0-based).
    pub case_index: usize,
    /// Case label.
    pub case: String,
    /// Start number (1-based).
    pub start: usize,
    /// The starting point (deg).
    pub start_x: Vec<f64>,
    /// How SLSQP ended.
    pub status: String,
    /// The design reached (deg).
    pub x: Vec<f64>,
    /// U_D there (ft/s); null: no divergence.
    pub speed_fts: Option<f64>,
    /// min(U_D, U_limit) there (ft/s).
    pub capped_speed_fts: f64,
    /// Whether U_D there reaches the speed limit (or the wing does not diverge).
    pub divergence_eliminated: bool,
    /// U_F there (ft/s); null: no crossing in range, or no flutter analysis.
    #[serde(default)]
    pub flutter_speed_fts: Option<f64>,
    /// Whether U_F >= min_flutter_speed there (null: no constraint).
    #[serde(default)]
    pub flutter_constraint_met: Option<bool>,
    /// The objective there (ft/s).
    #[serde(default)]
    pub objective_fts: f64,
    /// The projected gradient's norm there (ft/s per deg).
    pub projected_gradient_norm: f64,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Why the run has no result, if so.
    pub error: Option<String>,
    /// Why the run stopped before SLSQP ended it (its design is the best it evaluated).
    #[serde(default)]
    pub stopped: Option<String>,
    /// Whether this is the case's best run.
    pub best: bool,
}

/// The schemas of the two channels: (topic, schema name, schema).
pub fn optimize_schemas() -> Vec<(&'static str, &'static str, serde_json::Value)> {
    let named = |title: &str, mut v: serde_json::Value| {
        if let Some(o) = v.as_object_mut() {
            o.insert("title".into(), serde_json::Value::String(title.into()));
        }
        v
    };
    vec![
        (
            TOPIC_OPTIMIZE,
            "wingdiv.OptimizeEvaluation",
            named(
                "wingdiv.OptimizeEvaluation",
                schemars::schema_for!(OptimizeEvaluationMessage).to_value(),
            ),
        ),
        (
            TOPIC_OPTIMIZE_RUN,
            "wingdiv.OptimizeRun",
            named(
                "wingdiv.OptimizeRun",
                schemars::schema_for!(OptimizeRunMessage).to_value(),
            ),
        ),
    ]
}

/// One message of either channel, in recording order.
#[derive(Debug, Clone, PartialEq)]
pub enum OptimizeRecord {
    /// An evaluation.
    Evaluation(OptimizeEvaluationMessage),
    /// A run's outcome.
    Run(OptimizeRunMessage),
}

/// Write `records` to `path` (a temporary name renamed into place: the file is whole or absent).
pub fn write_optimize_recording(path: &Path, records: &[OptimizeRecord]) -> Result<PathBuf, VizError> {
    let tmp = temp_path(path);
    let result = (|| -> Result<(), VizError> {
        let file = std::fs::File::create(&tmp).map_err(|source| VizError::Io {
            path: tmp.clone(),
            source,
        })?;
        let mut w = mcap::WriteOptions::new()
            .profile(PROFILE)
            .library(format!("wingdiv {} (mcap 0.25)", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| io_error(&tmp, e))?;
        let channels = register_channels(&mut w, optimize_schemas(), &tmp)?;
        let mut sequences: BTreeMap<&str, u32> = BTreeMap::new();
        for (t, r) in records.iter().enumerate() {
            let (topic, data) = match r {
                OptimizeRecord::Evaluation(m) => (TOPIC_OPTIMIZE, serde_json::to_vec(m)),
                OptimizeRecord::Run(m) => (TOPIC_OPTIMIZE_RUN, serde_json::to_vec(m)),
            };
            let data = data.map_err(|source| VizError::Json {
                path: tmp.clone(),
                source,
            })?;
            let seq = sequences.entry(topic).or_insert(0);
            w.write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: channels[topic],
                    sequence: *seq,
                    log_time: t as u64,
                    publish_time: t as u64,
                },
                &data,
            )
            .map_err(|e| io_error(&tmp, e))?;
            *seq += 1;
        }
        w.finish().map_err(|e| io_error(&tmp, e))?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit_temp(&tmp, path)?;
    Ok(path.to_path_buf())
}
