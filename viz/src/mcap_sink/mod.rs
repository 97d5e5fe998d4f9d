//! The MCAP recording of a study run: `study.mcap`, a complete, replayable record.
//!
//! ```text
//!   runner ──StudyStarted──> /study            (StudyMessage, once)
//!          ──CaseFinished──> /model            (ModelMessage, when a case's mode brings a new geometry)
//!                            /case/definition  (CaseDefinitionMessage, once per case)
//!                            /case/result      (CaseResultMessage, once per case)
//!                            /case/flutter     (FlutterMessage, per case with a flutter analysis)
//!          ──Log/Warning───> /log              (foxglove.Log)
//!          ──StudyFinished─> /study/summary    (SummaryMessage: ratios, claims, cancelled)
//! ```
//!
//! Every channel is JSON-encoded (`message_encoding = "json"`) with a JSON Schema (`schema
//! encoding = "jsonschema"`, see [`schemas()`], derived from the message types); the file is chunked, compressed (zstd by default,
//! or lz4, or none), with message indexes, chunk indexes, statistics and a summary. Log time and
//! publish time are the wall-clock time (ns since the Unix epoch) at which the event reached the
//! recorder, so a case's messages carry its completion time; the `index` field (and the
//! message sequence number on the `/case/*` channels) carries the stable case order.
//!
//! The file is written to a hidden temporary name beside `study.mcap` and renamed into place
//! when the study finishes (also after Ctrl-C, then with the finished cases only), so
//! `study.mcap` is either absent or a whole, indexed recording. The topics and schemas are
//! documented in `docs/mcap.md`; [`crate::replay`] reads a recording back.

mod messages;
mod observer;
mod optimize;
mod salvage;
mod schemas;

pub use messages::*;
pub use observer::{McapObserver, McapOutcome};
pub use optimize::*;
pub use salvage::{Salvaged, salvage};
pub use schemas::schemas;

pub use mcap;
pub use mcap::Compression;

/// The recording's file name in the output directory.
pub const MCAP_FILE: &str = "study.mcap";
/// Topic of the study metadata ([`StudyMessage`]).
pub const TOPIC_STUDY: &str = "/study";
/// Topic of the model geometry ([`ModelMessage`]).
pub const TOPIC_MODEL: &str = "/model";
/// Topic of the case definitions ([`CaseDefinitionMessage`]).
pub const TOPIC_CASE_DEFINITION: &str = "/case/definition";
/// Topic of the case results ([`CaseResultMessage`]).
pub const TOPIC_CASE_RESULT: &str = "/case/result";
/// Topic of the case flutter analyses ([`FlutterMessage`]).
pub const TOPIC_CASE_FLUTTER: &str = "/case/flutter";
/// Topic of the end-of-run summary ([`SummaryMessage`]).
pub const TOPIC_SUMMARY: &str = "/study/summary";
/// Topic of the run's log and warnings ([`LogMessage`], Foxglove's `foxglove.Log`).
pub const TOPIC_LOG: &str = "/log";
/// The recording format version, in [`StudyMessage::format_version`].
pub const FORMAT_VERSION: u32 = 1;
/// The MCAP profile string in the header.
pub const PROFILE: &str = "wingdiv";
/// Name of the metadata record that identifies the study ([`METADATA_FINGERPRINT`]).
pub const METADATA_STUDY: &str = "wingdiv.study";
/// Key of the study fingerprint in the [`METADATA_STUDY`] record
/// (`wingdiv_study::Study::fingerprint`).
pub const METADATA_FINGERPRINT: &str = "fingerprint";
/// How often a recording closes its chunk and flushes it to the file (see
/// [`McapObserver::flush_every`]).
pub const FLUSH_INTERVAL: std::time::Duration = std::time::Duration::from_millis(200);
