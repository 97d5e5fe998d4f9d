//! The MCAP recording of a study run: `study.mcap`, a complete, replayable record.
//!
//! ```text
//!   runner ──StudyStarted──> /study            (StudyMessage, once)
//!          ──CaseFinished──> /model            (ModelMessage, when a case's mode brings a new geometry)
//!                            /case/definition  (CaseDefinitionMessage, once per case)
//!                            /case/result      (CaseResultMessage, once per case)
//!          ──Log/Warning───> /log              (foxglove.Log)
//!          ──StudyFinished─> /study/summary    (SummaryMessage: ratios, claims, cancelled)
//! ```
//!
//! Every channel is JSON-encoded (`message_encoding = "json"`) with a JSON Schema (`schema
//! encoding = "jsonschema"`, see [`schemas`]); the file is chunked, compressed (zstd by default,
//! or lz4, or none), with message indexes, chunk indexes, statistics and a summary. Log time and
//! publish time are the wall-clock time (ns since the Unix epoch) at which the event reached the
//! recorder, so a case's messages carry its completion time; the `index` field (and the
//! message sequence number on the `/case/*` channels) carries the stable case order.
//!
//! The file is written to a hidden temporary name beside `study.mcap` and renamed into place
//! when the study finishes (also after Ctrl-C, then with the finished cases only), so
//! `study.mcap` is either absent or a whole, indexed recording. The topics and schemas are
//! documented in `docs/mcap.md`; [`crate::replay`] reads a recording back.

use crate::{VizError, commit_temp, temp_path};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use wingdiv_core::results::{CaseResult, ClaimResult, DivergenceMode, Event, Observer, StudyInfo, Verdict};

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
/// (`wingdiv_aero::study::Study::fingerprint`).
pub const METADATA_FINGERPRINT: &str = "fingerprint";
/// How often a recording closes its chunk and flushes it to the file (see
/// [`McapObserver::flush_every`]).
pub const FLUSH_INTERVAL: std::time::Duration = std::time::Duration::from_millis(200);

/// `/study`: what the study is (the fields of [`StudyInfo`]), and which program wrote it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyMessage {
    /// [`FORMAT_VERSION`] of the writer.
    pub format_version: u32,
    /// `wingdiv <version>`.
    pub writer: String,
    /// The study's name.
    pub name: String,
    /// Unit system, e.g. `in-lbf-s`.
    pub units: String,
    /// Pressure unit of `q`.
    pub pressure_unit: String,
    /// Speed unit of `speed`.
    pub speed_unit: String,
    /// Air density, slug/ft³.
    pub density_slug_ft3: f64,
    /// Output directory as the study gave it.
    pub output_dir: String,
    /// Number of cases in the study (the recording holds fewer when cancelled).
    pub n_cases: usize,
    /// Sinks the study asked for.
    pub sinks: Vec<String>,
    /// The study file's description.
    pub description: String,
    /// Non-default aero-model settings.
    pub aero_settings: Vec<String>,
}

/// `/case/definition`: the parameters of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseDefinitionMessage {
    /// Stable case index (0-based).
    pub index: usize,
    /// Case label.
    pub case: String,
    /// Skin material.
    pub skin: String,
    /// Skin element.
    pub skin_element: String,
    /// Layup.
    pub layup: String,
    /// Forward sweep (deg).
    pub sweep_deg: f64,
    /// Fiber angle (deg), null without fibers.
    pub fiber_deg: Option<f64>,
    /// Aero model.
    pub aero: String,
    /// Spline.
    pub spline: String,
    /// Symmetry.
    pub symmetry: String,
    /// Mach number.
    pub mach: f64,
    /// Further parameters, as text.
    pub params: BTreeMap<String, String>,
}

/// One root of the divergence eigenproblem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootMessage {
    /// Real part of q (model pressure unit).
    pub q: f64,
    /// `divergence`, `negative` or `complex`.
    pub kind: String,
    /// Imaginary part of q.
    pub imag: f64,
    /// Whether the root passed its residual check (absent in old recordings: true).
    #[serde(default = "root_converged_default")]
    pub converged: bool,
}

fn root_converged_default() -> bool {
    true
}

/// The mode shape arrays of a case, on the nodes and boxes of a [`ModelMessage`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeMessage {
    /// The [`ModelMessage::model`] id the arrays refer to.
    pub model: u32,
    /// Box angles of attack (rad), largest +1, box order.
    pub box_angles: Vec<f64>,
    /// Translations of the model's nodes (basic axes), node order.
    pub translations: Vec<[f64; 3]>,
    /// Lift of each box at q_D for this mode (`q_D · A · α`, model force unit), box order.
    #[serde(default)]
    pub box_forces: Vec<f64>,
    /// Whether the study stores the mode in results.json (`[output] modes = true`); false when
    /// it was computed for the recordings only. Recordings without the key stored it.
    #[serde(default = "stored_default")]
    pub stored: bool,
    /// The structure's lowest natural modes (`[output] natural_modes = N`), lowest first.
    #[serde(default)]
    pub natural_modes: Vec<NaturalModeMessage>,
}

fn stored_default() -> bool {
    true
}

/// One natural mode of a case's structure, on the nodes of a [`ModelMessage`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NaturalModeMessage {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Eigenvalue ω² ((rad/s)²).
    pub eigenvalue: f64,
    /// Translations of the model's nodes (basic axes, largest 1), node order.
    pub translations: Vec<[f64; 3]>,
}

/// `/case/result`: the divergence answer of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResultMessage {
    /// Stable case index (0-based), as in `/case/definition`.
    pub index: usize,
    /// Case label.
    pub case: String,
    /// Whether the case diverges.
    pub diverges: bool,
    /// Divergence dynamic pressure (model pressure unit).
    pub q: Option<f64>,
    /// The same in psi.
    pub q_psi: Option<f64>,
    /// Divergence speed U_D in ft/s.
    pub speed_fts: Option<f64>,
    /// U_D in the study's speed unit.
    pub speed: Option<f64>,
    /// The lowest roots, divergence roots first.
    pub roots: Vec<RootMessage>,
    /// The divergence mode, when the study asks for modes and the case diverges.
    pub mode: Option<ModeMessage>,
    /// Why the case failed, if it did.
    pub error: Option<String>,
}

/// One element's connectivity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ElementMessage {
    /// Element id.
    pub id: u32,
    /// Card name.
    pub card: String,
    /// Node ids in element order.
    pub grids: Vec<u32>,
}

/// `/model`: one structural and aerodynamic geometry (nodes, elements, boxes), written the
/// first time a case's mode uses it; later modes refer to it by `model`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelMessage {
    /// Id of this geometry within the recording (0, 1, ...).
    pub model: u32,
    /// The index of the first case that uses it.
    pub first_case: usize,
    /// Node ids.
    pub node_ids: Vec<u32>,
    /// Undeformed node positions (basic axes, model length unit), node order.
    pub node_positions: Vec<[f64; 3]>,
    /// Elements.
    pub elements: Vec<ElementMessage>,
    /// Box force points (basic), box order.
    pub box_points: Vec<[f64; 3]>,
    /// Box corners (inboard LE, outboard LE, outboard TE, inboard TE; basic), box order.
    pub box_corners: Vec<[[f64; 3]; 4]>,
}

/// A case's U_D ratio, known only when the study has finished.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RatioMessage {
    /// Case index.
    pub index: usize,
    /// U_D(θ) / U_D(θ = 0), null where undefined.
    pub ratio: Option<f64>,
}

/// One thesis claim and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimMessage {
    /// Identifier.
    pub id: String,
    /// The claim.
    pub claim: String,
    /// `holds`, `does_not_hold` or `not_evaluated`.
    pub verdict: String,
    /// Deciding facts.
    pub evidence: Vec<String>,
}

/// `/study/summary`: the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryMessage {
    /// Whether the run was cancelled.
    pub cancelled: bool,
    /// Wall-clock time of the cases (s).
    pub elapsed_s: f64,
    /// Number of finished cases.
    pub n_results: usize,
    /// Ratios of every finished case, in case order.
    pub ratios: Vec<RatioMessage>,
    /// Thesis claims.
    pub claims: Vec<ClaimMessage>,
}

/// A time in Foxglove's form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Timestamp {
    /// Seconds since the Unix epoch.
    pub sec: u32,
    /// Nanoseconds.
    pub nsec: u32,
}

/// `/log`: a log line or warning, in Foxglove's `foxglove.Log` form (level 2 = info,
/// 3 = warning), so Foxglove's Log panel shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogMessage {
    /// When it was logged.
    pub timestamp: Timestamp,
    /// 2 info, 3 warning.
    pub level: u8,
    /// The text.
    pub message: String,
    /// `wingdiv`.
    pub name: String,
    /// Unused (empty).
    pub file: String,
    /// Unused (0).
    pub line: u32,
}

/// Log level of informational lines.
pub const LEVEL_INFO: u8 = 2;
/// Log level of warnings.
pub const LEVEL_WARNING: u8 = 3;

impl StudyMessage {
    /// From the core type.
    pub fn from_info(i: &StudyInfo) -> StudyMessage {
        StudyMessage {
            format_version: FORMAT_VERSION,
            writer: format!("wingdiv {}", env!("CARGO_PKG_VERSION")),
            name: i.name.clone(),
            units: i.units.clone(),
            pressure_unit: i.pressure_unit.clone(),
            speed_unit: i.speed_unit.clone(),
            density_slug_ft3: i.density_slug_ft3,
            output_dir: i.output_dir.clone(),
            n_cases: i.n_cases,
            sinks: i.sinks.clone(),
            description: i.description.clone(),
            aero_settings: i.aero_settings.clone(),
        }
    }

    /// Back to the core type.
    pub fn to_info(&self) -> StudyInfo {
        StudyInfo {
            name: self.name.clone(),
            units: self.units.clone(),
            pressure_unit: self.pressure_unit.clone(),
            speed_unit: self.speed_unit.clone(),
            density_slug_ft3: self.density_slug_ft3,
            output_dir: self.output_dir.clone(),
            n_cases: self.n_cases,
            sinks: self.sinks.clone(),
            description: self.description.clone(),
            aero_settings: self.aero_settings.clone(),
        }
    }
}

impl CaseDefinitionMessage {
    /// The definition part of a result.
    pub fn from_result(r: &CaseResult) -> CaseDefinitionMessage {
        CaseDefinitionMessage {
            index: r.index,
            case: r.case.clone(),
            skin: r.skin.clone(),
            skin_element: r.skin_element.clone(),
            layup: r.layup.clone(),
            sweep_deg: r.sweep_deg,
            fiber_deg: r.fiber_deg,
            aero: r.aero.clone(),
            spline: r.spline.clone(),
            symmetry: r.symmetry.clone(),
            mach: r.mach,
            params: r.params.clone(),
        }
    }
}

impl ModelMessage {
    /// The geometry of a mode, as model `model` first used by case `first_case`.
    pub fn from_mode(model: u32, first_case: usize, m: &DivergenceMode) -> ModelMessage {
        ModelMessage {
            model,
            first_case,
            node_ids: m.grids.iter().map(|g| g.grid).collect(),
            node_positions: m.grids.iter().map(|g| g.x).collect(),
            elements: m
                .elements
                .iter()
                .map(|e| ElementMessage {
                    id: e.id,
                    card: e.card.clone(),
                    grids: e.grids.clone(),
                })
                .collect(),
            box_points: m.box_points.clone(),
            box_corners: m.box_corners.clone(),
        }
    }

    /// Whether `m` has this geometry (ignoring the ids).
    fn same_geometry(&self, other: &ModelMessage) -> bool {
        self.node_ids == other.node_ids
            && self.node_positions == other.node_positions
            && self.elements == other.elements
            && self.box_points == other.box_points
            && self.box_corners == other.box_corners
    }
}

/// The name of a verdict in the recording.
pub fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::DoesNotHold => "does_not_hold",
        Verdict::NotEvaluated => "not_evaluated",
    }
}

impl ClaimMessage {
    /// From the core type.
    pub fn from_claim(c: &ClaimResult) -> ClaimMessage {
        ClaimMessage {
            id: c.id.clone(),
            claim: c.claim.clone(),
            verdict: verdict_name(c.verdict).into(),
            evidence: c.evidence.clone(),
        }
    }
}

/// The JSON Schemas of the channels (draft 2020-12), by topic, with the schema names used in
/// the recording. Every message of a channel validates against its schema
/// ([`validate`]); objects are closed (`additionalProperties: false`).
pub fn schemas() -> Vec<(&'static str, &'static str, Value)> {
    let num = json!({"type": "number"});
    let opt_num = json!({"type": ["number", "null"]});
    let int = json!({"type": "integer", "minimum": 0});
    let string = json!({"type": "string"});
    let strings = json!({"type": "array", "items": {"type": "string"}});
    let vec3 = json!({"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3});
    let vec3s = json!({"type": "array", "items": vec3});
    let obj = |title: &str, props: Value| -> Value {
        let required: Vec<String> = props
            .as_object()
            .map(|o| o.keys().cloned().collect())
            .unwrap_or_default();
        json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": title,
            "type": "object",
            "properties": props,
            "required": required,
            "additionalProperties": false
        })
    };
    let sub = |props: Value| -> Value {
        let required: Vec<String> = props
            .as_object()
            .map(|o| o.keys().cloned().collect())
            .unwrap_or_default();
        json!({"type": "object", "properties": props, "required": required, "additionalProperties": false})
    };
    let study = obj(
        "wingdiv.Study",
        json!({
            "format_version": int, "writer": string, "name": string, "units": string,
            "pressure_unit": string, "speed_unit": string, "density_slug_ft3": num,
            "output_dir": string, "n_cases": int, "sinks": strings, "description": string,
            "aero_settings": strings
        }),
    );
    let definition = obj(
        "wingdiv.CaseDefinition",
        json!({
            "index": int, "case": string, "skin": string, "skin_element": string, "layup": string,
            "sweep_deg": num, "fiber_deg": opt_num, "aero": string, "spline": string,
            "symmetry": string, "mach": num,
            "params": {"type": "object", "additionalProperties": {"type": "string"}}
        }),
    );
    let mut root = sub(json!({
        "q": num, "kind": {"type": "string", "enum": ["divergence", "negative", "complex"]}, "imag": num,
        "converged": {"type": "boolean"}
    }));
    // `converged` is optional: recordings before it validate (it reads back as true).
    root["required"] = json!(["q", "kind", "imag"]);
    let natural = sub(json!({"frequency_hz": num, "eigenvalue": num, "translations": vec3s}));
    let mode = sub(json!({
        "model": int, "box_angles": {"type": "array", "items": num}, "translations": vec3s,
        "box_forces": {"type": "array", "items": num}, "stored": {"type": "boolean"},
        "natural_modes": {"type": "array", "items": natural}
    }));
    let result = obj(
        "wingdiv.CaseResult",
        json!({
            "index": int, "case": string, "diverges": {"type": "boolean"}, "q": opt_num,
            "q_psi": opt_num, "speed_fts": opt_num, "speed": opt_num,
            "roots": {"type": "array", "items": root},
            "mode": {"oneOf": [{"type": "null"}, mode]},
            "error": {"type": ["string", "null"]}
        }),
    );
    let corners = json!({"type": "array", "items": vec3, "minItems": 4, "maxItems": 4});
    let model = obj(
        "wingdiv.Model",
        json!({
            "model": int, "first_case": int,
            "node_ids": {"type": "array", "items": int},
            "node_positions": vec3s,
            "elements": {"type": "array", "items": sub(json!({
                "id": int, "card": string, "grids": {"type": "array", "items": int}
            }))},
            "box_points": vec3s,
            "box_corners": {"type": "array", "items": corners}
        }),
    );
    let summary = obj(
        "wingdiv.Summary",
        json!({
            "cancelled": {"type": "boolean"}, "elapsed_s": num, "n_results": int,
            "ratios": {"type": "array", "items": sub(json!({"index": int, "ratio": opt_num}))},
            "claims": {"type": "array", "items": sub(json!({
                "id": string, "claim": string,
                "verdict": {"type": "string", "enum": ["holds", "does_not_hold", "not_evaluated"]},
                "evidence": strings
            }))}
        }),
    );
    let log = obj(
        "foxglove.Log",
        json!({
            "timestamp": sub(json!({"sec": int, "nsec": int})),
            "level": {"type": "integer", "enum": [0, 1, 2, 3, 4, 5]},
            "message": string, "name": string, "file": string, "line": int
        }),
    );
    vec![
        (TOPIC_STUDY, "wingdiv.Study", study),
        (TOPIC_MODEL, "wingdiv.Model", model),
        (TOPIC_CASE_DEFINITION, "wingdiv.CaseDefinition", definition),
        (TOPIC_CASE_RESULT, "wingdiv.CaseResult", result),
        (TOPIC_SUMMARY, "wingdiv.Summary", summary),
        (TOPIC_LOG, "foxglove.Log", log),
    ]
}

/// Check `value` against `schema`, for the subset of JSON Schema that [`schemas`] uses:
/// `type` (a name or a list), `enum`, `properties`, `required`, `additionalProperties`
/// (`false` or a schema), `items`, `minItems`, `maxItems`, `minimum`, `oneOf`. Returns every
/// violation, each with its JSON pointer.
pub fn validate(schema: &Value, value: &Value) -> Vec<String> {
    let mut errors = Vec::new();
    validate_at(schema, value, "", &mut errors);
    errors
}

fn type_ok(name: &str, v: &Value) -> bool {
    match name {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        _ => false,
    }
}

fn validate_at(schema: &Value, v: &Value, at: &str, errors: &mut Vec<String>) {
    let Some(s) = schema.as_object() else {
        return;
    };
    for key in s.keys() {
        let known = [
            "$schema",
            "title",
            "type",
            "enum",
            "properties",
            "required",
            "additionalProperties",
            "items",
            "minItems",
            "maxItems",
            "minimum",
            "oneOf",
        ];
        if !known.contains(&key.as_str()) {
            errors.push(format!(
                "{at}: schema keyword '{key}' is not supported by this validator"
            ));
        }
    }
    if let Some(t) = s.get("type") {
        let ok = match t {
            Value::String(n) => type_ok(n, v),
            Value::Array(ns) => ns.iter().filter_map(Value::as_str).any(|n| type_ok(n, v)),
            _ => false,
        };
        if !ok {
            errors.push(format!("{at}: {v} is not of type {t}"));
            return;
        }
    }
    if let Some(Value::Array(options)) = s.get("enum")
        && !options.contains(v)
    {
        errors.push(format!("{at}: {v} is not one of {}", Value::Array(options.clone())));
    }
    if let Some(min) = s.get("minimum").and_then(Value::as_f64)
        && v.as_f64().is_some_and(|x| x < min)
    {
        errors.push(format!("{at}: {v} is below the minimum {min}"));
    }
    if let Some(Value::Array(options)) = s.get("oneOf") {
        let n = options.iter().filter(|o| validate(o, v).is_empty()).count();
        if n != 1 {
            errors.push(format!("{at}: {v} matches {n} of the oneOf schemas, not exactly 1"));
        }
    }
    if let Value::Object(o) = v {
        let props = s.get("properties").and_then(Value::as_object);
        if let Some(Value::Array(req)) = s.get("required") {
            for r in req.iter().filter_map(Value::as_str) {
                if !o.contains_key(r) {
                    errors.push(format!("{at}: required property '{r}' is missing"));
                }
            }
        }
        for (k, x) in o {
            let path = format!("{at}/{k}");
            match props.and_then(|p| p.get(k)) {
                Some(ps) => validate_at(ps, x, &path, errors),
                None => match s.get("additionalProperties") {
                    Some(Value::Bool(false)) => errors.push(format!("{at}: property '{k}' is not allowed")),
                    Some(extra @ Value::Object(_)) => validate_at(extra, x, &path, errors),
                    _ => {}
                },
            }
        }
    }
    if let Value::Array(items) = v {
        if let Some(min) = s.get("minItems").and_then(Value::as_u64)
            && (items.len() as u64) < min
        {
            errors.push(format!("{at}: {} items, fewer than {min}", items.len()));
        }
        if let Some(max) = s.get("maxItems").and_then(Value::as_u64)
            && (items.len() as u64) > max
        {
            errors.push(format!("{at}: {} items, more than {max}", items.len()));
        }
        if let Some(item) = s.get("items") {
            for (i, x) in items.iter().enumerate() {
                validate_at(item, x, &format!("{at}/{i}"), errors);
            }
        }
    }
}

/// What a [`McapObserver`] did, read by the CLI after the run: `None` until the study
/// finished, then the recording's path or the error.
pub type McapOutcome = Arc<Mutex<Option<Result<PathBuf, VizError>>>>;

struct Open {
    writer: mcap::Writer<BufWriter<File>>,
    tmp: PathBuf,
    channels: BTreeMap<&'static str, u16>,
    sequences: BTreeMap<&'static str, u32>,
    models: Vec<ModelMessage>,
    last_ns: u64,
    /// When the last chunk was closed and flushed to the file.
    last_flush: std::time::Instant,
}

enum State {
    /// Before StudyStarted.
    Waiting,
    /// Recording.
    Open(Box<Open>),
    /// Finished, failed or never started.
    Done,
}

/// An observer that records the run to `study.mcap` (see the module docs).
pub struct McapObserver {
    path: PathBuf,
    compression: Option<Compression>,
    metadata: Vec<(String, BTreeMap<String, String>)>,
    flush_every: Option<std::time::Duration>,
    state: State,
    outcome: McapOutcome,
}

impl std::fmt::Debug for McapObserver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "McapObserver({})", self.path.display())
    }
}

fn io_error(path: &Path, what: impl std::fmt::Display) -> VizError {
    VizError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(format!("MCAP recording: {what}")),
    }
}

fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
}

impl McapObserver {
    /// Record into `dir/study.mcap`, zstd-compressed.
    pub fn new(dir: impl AsRef<Path>) -> McapObserver {
        McapObserver::to_file(dir.as_ref().join(MCAP_FILE), Some(Compression::Zstd))
    }

    /// Record into `path` with the chunk compression `compression` (`None`: uncompressed
    /// chunks).
    pub fn to_file(path: impl Into<PathBuf>, compression: Option<Compression>) -> McapObserver {
        McapObserver {
            path: path.into(),
            compression,
            metadata: Vec::new(),
            flush_every: Some(FLUSH_INTERVAL),
            state: State::Waiting,
            outcome: Arc::new(Mutex::new(None)),
        }
    }

    /// Also write an MCAP metadata record `name` (outside the channels and their schemas),
    /// right after the channels: e.g. [`METADATA_STUDY`] with the study's fingerprint, which
    /// `wingdiv study --resume` checks.
    pub fn with_metadata(mut self, name: impl Into<String>, entries: BTreeMap<String, String>) -> McapObserver {
        self.metadata.push((name.into(), entries));
        self
    }

    /// Close the current chunk and flush it to the file after a case when `every` has passed
    /// since the last flush (default [`FLUSH_INTERVAL`]; `None`: only at the end), so a run
    /// killed outright (SIGKILL, power loss of the process) leaves a temporary recording whose
    /// complete chunks [`salvage`] recovers.
    pub fn flush_every(mut self, every: Option<std::time::Duration>) -> McapObserver {
        self.flush_every = every;
        self
    }

    /// A handle to the outcome.
    pub fn outcome(&self) -> McapOutcome {
        self.outcome.clone()
    }

    /// The recording's final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn set_outcome(&self, r: Result<PathBuf, VizError>) {
        if let Ok(mut slot) = self.outcome.lock() {
            *slot = Some(r);
        }
    }

    fn open(&mut self) -> Result<Box<Open>, VizError> {
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| VizError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        let tmp = temp_path(&self.path);
        let file = File::create(&tmp).map_err(|source| VizError::Io {
            path: tmp.clone(),
            source,
        })?;
        let mut writer = mcap::WriteOptions::new()
            .compression(self.compression)
            .profile(PROFILE)
            .library(format!("wingdiv {} (mcap 0.25)", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| io_error(&tmp, e))?;
        let mut channels = BTreeMap::new();
        for (topic, name, schema) in schemas() {
            let data = serde_json::to_vec(&schema).map_err(|source| VizError::Json {
                path: tmp.clone(),
                source,
            })?;
            let sid = writer
                .add_schema(name, "jsonschema", &data)
                .map_err(|e| io_error(&tmp, e))?;
            let cid = writer
                .add_channel(sid, topic, "json", &BTreeMap::new())
                .map_err(|e| io_error(&tmp, e))?;
            channels.insert(topic, cid);
        }
        for (name, entries) in &self.metadata {
            writer
                .write_metadata(&mcap::records::Metadata {
                    name: name.clone(),
                    metadata: entries.clone(),
                })
                .map_err(|e| io_error(&tmp, e))?;
        }
        Ok(Box::new(Open {
            writer,
            tmp,
            channels,
            sequences: BTreeMap::new(),
            models: Vec::new(),
            last_ns: 0,
            last_flush: std::time::Instant::now(),
        }))
    }

    fn record(&mut self, e: &Event<'_>) -> Result<(), VizError> {
        if let (State::Waiting, Event::StudyStarted(_)) = (&self.state, e) {
            self.state = State::Open(self.open()?);
        }
        let State::Open(o) = &mut self.state else {
            return Ok(());
        };
        // Log times never go backwards, so time order is completion order.
        let t = now_ns().max(o.last_ns);
        o.last_ns = t;
        match e {
            Event::StudyStarted(info) => {
                o.write(TOPIC_STUDY, None, t, &StudyMessage::from_info(info))?;
                // The study message reaches the file at once: even a run killed outright leaves
                // a recording that says which study it is.
                o.writer.flush().map_err(|e| io_error(&o.tmp, e))?;
                o.last_flush = std::time::Instant::now();
            }
            Event::CaseFinished(r) => {
                let seq = u32::try_from(r.index).ok();
                let mode = match &r.mode {
                    Some(m) => Some(o.mode_message(r.index, m, t)?),
                    None => None,
                };
                o.write(TOPIC_CASE_DEFINITION, seq, t, &CaseDefinitionMessage::from_result(r))?;
                let msg = CaseResultMessage {
                    index: r.index,
                    case: r.case.clone(),
                    diverges: r.diverges,
                    q: r.q,
                    q_psi: r.q_psi,
                    speed_fts: r.speed_fts,
                    speed: r.speed,
                    roots: r
                        .roots
                        .iter()
                        .map(|x| RootMessage {
                            q: x.q,
                            kind: x.kind.clone(),
                            imag: x.imag,
                            converged: x.converged,
                        })
                        .collect(),
                    mode,
                    error: r.error.clone(),
                };
                o.write(TOPIC_CASE_RESULT, seq, t, &msg)?;
                if self.flush_every.is_some_and(|d| o.last_flush.elapsed() >= d) {
                    o.writer.flush().map_err(|e| io_error(&o.tmp, e))?;
                    o.last_flush = std::time::Instant::now();
                }
            }
            Event::Log(text) | Event::Warning(text) => {
                let level = if matches!(e, Event::Warning(_)) {
                    LEVEL_WARNING
                } else {
                    LEVEL_INFO
                };
                let msg = LogMessage {
                    timestamp: Timestamp {
                        sec: u32::try_from(t / 1_000_000_000).unwrap_or(u32::MAX),
                        nsec: (t % 1_000_000_000) as u32,
                    },
                    level,
                    message: text.to_string(),
                    name: "wingdiv".into(),
                    file: String::new(),
                    line: 0,
                };
                o.write(TOPIC_LOG, None, t, &msg)?;
            }
            Event::StudyFinished(s) => {
                let mut ratios: Vec<RatioMessage> = s
                    .results
                    .iter()
                    .map(|r| RatioMessage {
                        index: r.index,
                        ratio: r.ratio,
                    })
                    .collect();
                ratios.sort_by_key(|r| r.index);
                let msg = SummaryMessage {
                    cancelled: s.cancelled,
                    elapsed_s: s.elapsed_s,
                    n_results: s.results.len(),
                    ratios,
                    claims: s.claims.iter().map(ClaimMessage::from_claim).collect(),
                };
                o.write(TOPIC_SUMMARY, None, t, &msg)?;
                let path = self.path.clone();
                let State::Open(o) = std::mem::replace(&mut self.state, State::Done) else {
                    return Ok(());
                };
                o.finish(&path)?;
                self.set_outcome(Ok(path));
            }
        }
        Ok(())
    }
}

impl Open {
    fn write<T: Serialize>(&mut self, topic: &'static str, seq: Option<u32>, t: u64, msg: &T) -> Result<(), VizError> {
        let data = serde_json::to_vec(msg).map_err(|source| VizError::Json {
            path: self.tmp.clone(),
            source,
        })?;
        let counter = self.sequences.entry(topic).or_insert(0);
        let sequence = seq.unwrap_or(*counter);
        *counter += 1;
        let channel_id = self.channels.get(topic).copied().unwrap_or(0);
        self.writer
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id,
                    sequence,
                    log_time: t,
                    publish_time: t,
                },
                &data,
            )
            .map_err(|e| io_error(&self.tmp, e))
    }

    /// The mode arrays of case `index`, writing its geometry to `/model` if it is new.
    fn mode_message(&mut self, index: usize, m: &DivergenceMode, t: u64) -> Result<ModeMessage, VizError> {
        let candidate = ModelMessage::from_mode(self.models.len() as u32, index, m);
        let id = match self.models.iter().find(|k| k.same_geometry(&candidate)) {
            Some(k) => k.model,
            None => {
                self.write(TOPIC_MODEL, None, t, &candidate)?;
                let id = candidate.model;
                self.models.push(candidate);
                id
            }
        };
        Ok(ModeMessage {
            model: id,
            box_angles: m.box_angles.clone(),
            translations: m.grids.iter().map(|g| g.t).collect(),
            box_forces: m.box_forces.clone(),
            stored: m.stored,
            natural_modes: m
                .natural_modes
                .iter()
                .map(|n| NaturalModeMessage {
                    frequency_hz: n.frequency_hz,
                    eigenvalue: n.eigenvalue,
                    translations: n.translations.clone(),
                })
                .collect(),
        })
    }

    /// Write the summary section and move the file into place.
    fn finish(mut self, path: &Path) -> Result<(), VizError> {
        let tmp = self.tmp.clone();
        let done = self.writer.finish().map_err(|e| io_error(&tmp, e));
        let flushed = done.and_then(|_| {
            let mut w = self.writer.into_inner();
            std::io::Write::flush(&mut w)
                .and_then(|()| w.get_ref().sync_all())
                .map_err(|source| VizError::Io {
                    path: tmp.clone(),
                    source,
                })
        });
        if let Err(e) = flushed {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        commit_temp(&tmp, path)
    }
}

impl Observer for McapObserver {
    fn event(&mut self, e: &Event<'_>) {
        if let Err(err) = self.record(e) {
            // Stop recording; the temporary file is removed, the error reported.
            if let State::Open(o) = std::mem::replace(&mut self.state, State::Done) {
                let tmp = o.tmp.clone();
                drop(o);
                let _ = std::fs::remove_file(tmp);
            }
            self.set_outcome(Err(err));
        }
    }
}

impl Drop for McapObserver {
    /// A run that ends without `StudyFinished` (a panic, an early return) still leaves a
    /// valid, indexed recording of the cases that finished.
    fn drop(&mut self) {
        if let State::Open(o) = std::mem::replace(&mut self.state, State::Done) {
            let r = o.finish(&self.path).map(|()| self.path.clone());
            self.set_outcome(r);
        }
    }
}

/// What [`salvage`] recovered from a recording.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Salvaged {
    /// Messages recovered (and copied).
    pub messages: usize,
    /// Whether the source was a whole recording (a summary section and a footer).
    pub complete: bool,
    /// Why reading stopped before the end, when it did (the truncated or damaged record).
    pub stopped: Option<String>,
    /// The metadata records, by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
}

/// Recover what a recording holds into a whole, indexed recording at `dst` (written to a
/// temporary name and renamed): every message of every complete chunk, in order, with the
/// metadata records. A whole recording comes out with the same messages; a recording cut
/// off by a killed run (`kill -9`: its temporary `.study.tmp-PID.mcap` is left with no
/// summary, the last chunk possibly half-written) comes out with every chunk that reached
/// the file before the kill ([`McapObserver`] closes and flushes one after a case once
/// [`FLUSH_INTERVAL`] has passed); the rest is lost. Fails only when `src` cannot be read or does not
/// start as an MCAP file.
pub fn salvage(src: &Path, dst: &Path) -> Result<Salvaged, VizError> {
    let bytes = std::fs::read(src).map_err(|source| VizError::Io {
        path: src.to_path_buf(),
        source,
    })?;
    let lenient = mcap::read::Options::IgnoreEndMagic;
    let mut out = Salvaged {
        complete: matches!(mcap::read::Summary::read(&bytes), Ok(Some(_))),
        ..Salvaged::default()
    };
    let records = mcap::read::LinearReader::new_with_options(&bytes, lenient.into()).map_err(|e| io_error(src, e))?;
    for r in records {
        match r {
            Ok(mcap::records::Record::Metadata(m)) => {
                out.metadata.insert(m.name, m.metadata);
            }
            Ok(_) => {}
            Err(_) => break,
        }
    }
    let tmp = temp_path(dst);
    let result = (|| -> Result<(), VizError> {
        let file = File::create(&tmp).map_err(|source| VizError::Io {
            path: tmp.clone(),
            source,
        })?;
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .profile(PROFILE)
            .library(format!("wingdiv {} (mcap 0.25, salvaged)", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| io_error(&tmp, e))?;
        for (name, entries) in &out.metadata {
            writer
                .write_metadata(&mcap::records::Metadata {
                    name: name.clone(),
                    metadata: entries.clone(),
                })
                .map_err(|e| io_error(&tmp, e))?;
        }
        let stream = mcap::MessageStream::new_with_options(&bytes, lenient.into()).map_err(|e| io_error(src, e))?;
        for m in stream {
            match m {
                Ok(m) => {
                    writer.write(&m).map_err(|e| io_error(&tmp, e))?;
                    out.messages += 1;
                }
                Err(e) => {
                    out.stopped = Some(e.to_string());
                    break;
                }
            }
        }
        writer.finish().map_err(|e| io_error(&tmp, e))?;
        let mut w = writer.into_inner();
        std::io::Write::flush(&mut w)
            .and_then(|()| w.get_ref().sync_all())
            .map_err(|source| VizError::Io {
                path: tmp.clone(),
                source,
            })
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit_temp(&tmp, dst)?;
    Ok(out)
}
