//! Read a study recording (`study.mcap`, [`crate::mcap_sink`]) back into the core result
//! types, and rebuild the outputs from it alone.
//!
//! ```text
//!   study.mcap ──read_recording──> Recording { info, results (ratios filled), claims, log }
//!                                     ├── write_outputs(dir, sinks)  results.csv/json, figures, report
//!                                     ├── write_csv_file(path)
//!                                     └── replay(&mut observer)      the run's events again, in
//!                                                                    recorded order (hook for
//!                                                                    other sinks, e.g. rerun)
//! ```

use crate::mcap_sink::{
    CaseDefinitionMessage, CaseResultMessage, FlutterMessage, LEVEL_WARNING, LogMessage, ModelMessage, StudyMessage,
    SummaryMessage, TOPIC_CASE_DEFINITION, TOPIC_CASE_FLUTTER, TOPIC_CASE_RESULT, TOPIC_LOG, TOPIC_MODEL, TOPIC_STUDY,
    TOPIC_SUMMARY,
};
use crate::{Sinks, VizError, write_atomic};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wingdiv_core::results::{
    CaseFlutter, CaseResult, ClaimResult, DivergenceMode, Event, FlutterShape, NaturalMode, Observer, RootSummary,
    StudyInfo, StudySummary, Verdict,
};

/// A recording that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a readable MCAP.
    #[error("{}: not a readable MCAP file: {message}", path.display())]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The mcap crate's error.
        message: String,
    },
    /// A message does not have the form its topic documents (docs/mcap.md).
    #[error("{}: message {sequence} on {topic}: {message} (was the file written by wingdiv?)", path.display())]
    Message {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The message's sequence number.
        sequence: u32,
        /// What is wrong.
        message: String,
    },
    /// Something the replay needs is not in the recording.
    #[error("{}: {what} (is this a wingdiv study recording, and did it finish writing?)", path.display())]
    Missing {
        /// The file.
        path: PathBuf,
        /// What is missing.
        what: String,
    },
}

/// One recorded log line.
#[derive(Debug, Clone, PartialEq)]
pub struct LogLine {
    /// Log time (ns since the Unix epoch).
    pub log_time_ns: u64,
    /// Whether it was a warning.
    pub warning: bool,
    /// The text.
    pub text: String,
}

/// A study rebuilt from its recording.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The study.
    pub info: StudyInfo,
    /// The recorded cases in case order, ratios filled from the summary.
    pub results: Vec<CaseResult>,
    /// Completion time (log time, ns since the Unix epoch) of each entry of `results`.
    pub completed_ns: Vec<u64>,
    /// The thesis claims.
    pub claims: Vec<ClaimResult>,
    /// Whether the run was cancelled; `None` when the recording has no summary message (the
    /// run ended without `StudyFinished`).
    pub cancelled: Option<bool>,
    /// Wall-clock time of the cases (s), 0 without a summary.
    pub elapsed_s: f64,
    /// The run's log and warnings, in recorded order.
    pub log: Vec<LogLine>,
    /// Number of distinct model geometries recorded.
    pub n_models: usize,
}

fn parse<T: serde::de::DeserializeOwned>(path: &Path, m: &mcap::Message<'_>) -> Result<T, ReplayError> {
    let err = |message: String| ReplayError::Message {
        path: path.to_path_buf(),
        topic: m.channel.topic.clone(),
        sequence: m.sequence,
        message,
    };
    let value = exact_json::parse(&m.data).map_err(err)?;
    serde_json::from_value(value).map_err(|e| err(e.to_string()))
}

/// A JSON reader whose numbers are converted by the standard library (correctly rounded), so
/// every f64 written in shortest round-trip form reads back bit for bit. serde_json's own
/// float parsing without its `float_roundtrip` feature is off by one ulp now and then, which
/// would make replayed tables differ from the originals in the last digit.
mod exact_json {
    use serde_json::{Map, Number, Value};

    /// Parse one JSON document.
    pub fn parse(bytes: &[u8]) -> Result<Value, String> {
        let mut p = Parser { b: bytes, i: 0 };
        let v = p.value(0)?;
        p.ws();
        if p.i != p.b.len() {
            return Err(p.error("trailing characters"));
        }
        Ok(v)
    }

    struct Parser<'a> {
        b: &'a [u8],
        i: usize,
    }

    impl Parser<'_> {
        fn error(&self, what: &str) -> String {
            format!("invalid JSON at byte {}: {what}", self.i)
        }

        fn ws(&mut self) {
            while self.i < self.b.len() && matches!(self.b[self.i], b' ' | b'\t' | b'\n' | b'\r') {
                self.i += 1;
            }
        }

        fn eat(&mut self, c: u8) -> bool {
            self.ws();
            if self.b.get(self.i) == Some(&c) {
                self.i += 1;
                true
            } else {
                false
            }
        }

        fn literal(&mut self, word: &str, v: Value) -> Result<Value, String> {
            if self.b[self.i..].starts_with(word.as_bytes()) {
                self.i += word.len();
                Ok(v)
            } else {
                Err(self.error("unknown literal"))
            }
        }

        fn value(&mut self, depth: usize) -> Result<Value, String> {
            if depth > 256 {
                return Err(self.error("nested too deeply"));
            }
            self.ws();
            match self.b.get(self.i) {
                None => Err(self.error("unexpected end")),
                Some(b'{') => {
                    self.i += 1;
                    let mut m = Map::new();
                    if self.eat(b'}') {
                        return Ok(Value::Object(m));
                    }
                    loop {
                        self.ws();
                        if self.b.get(self.i) != Some(&b'"') {
                            return Err(self.error("expected a key"));
                        }
                        let k = self.string()?;
                        if !self.eat(b':') {
                            return Err(self.error("expected ':'"));
                        }
                        let v = self.value(depth + 1)?;
                        m.insert(k, v);
                        if self.eat(b'}') {
                            return Ok(Value::Object(m));
                        }
                        if !self.eat(b',') {
                            return Err(self.error("expected ',' or '}'"));
                        }
                    }
                }
                Some(b'[') => {
                    self.i += 1;
                    let mut a = Vec::new();
                    if self.eat(b']') {
                        return Ok(Value::Array(a));
                    }
                    loop {
                        a.push(self.value(depth + 1)?);
                        if self.eat(b']') {
                            return Ok(Value::Array(a));
                        }
                        if !self.eat(b',') {
                            return Err(self.error("expected ',' or ']'"));
                        }
                    }
                }
                Some(b'"') => self.string().map(Value::String),
                Some(b't') => self.literal("true", Value::Bool(true)),
                Some(b'f') => self.literal("false", Value::Bool(false)),
                Some(b'n') => self.literal("null", Value::Null),
                Some(_) => self.number(),
            }
        }

        fn number(&mut self) -> Result<Value, String> {
            let start = self.i;
            while self.i < self.b.len() && matches!(self.b[self.i], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9') {
                self.i += 1;
            }
            let text = std::str::from_utf8(&self.b[start..self.i]).map_err(|_| self.error("bad number"))?;
            if text.is_empty() {
                return Err(self.error("unexpected character"));
            }
            if !text.contains(['.', 'e', 'E']) {
                if let Ok(u) = text.parse::<u64>() {
                    return Ok(Value::Number(u.into()));
                }
                if let Ok(i) = text.parse::<i64>() {
                    return Ok(Value::Number(i.into()));
                }
            }
            let x: f64 = text.parse().map_err(|_| self.error("bad number"))?;
            Number::from_f64(x)
                .map(Value::Number)
                .ok_or_else(|| self.error("number out of range"))
        }

        fn hex4(&mut self) -> Result<u32, String> {
            let h = self
                .b
                .get(self.i..self.i + 4)
                .ok_or_else(|| self.error("short \\u escape"))?;
            let h = std::str::from_utf8(h).map_err(|_| self.error("bad \\u escape"))?;
            let v = u32::from_str_radix(h, 16).map_err(|_| self.error("bad \\u escape"))?;
            self.i += 4;
            Ok(v)
        }

        fn string(&mut self) -> Result<String, String> {
            self.i += 1; // opening quote
            let mut out: Vec<u8> = Vec::new();
            loop {
                let Some(&c) = self.b.get(self.i) else {
                    return Err(self.error("unterminated string"));
                };
                self.i += 1;
                match c {
                    b'"' => break,
                    b'\\' => {
                        let Some(&e) = self.b.get(self.i) else {
                            return Err(self.error("unterminated escape"));
                        };
                        self.i += 1;
                        let ch = match e {
                            b'"' => '"',
                            b'\\' => '\\',
                            b'/' => '/',
                            b'b' => '\u{8}',
                            b'f' => '\u{c}',
                            b'n' => '\n',
                            b'r' => '\r',
                            b't' => '\t',
                            b'u' => {
                                let hi = self.hex4()?;
                                let code = if (0xD800..0xDC00).contains(&hi) {
                                    if self.b.get(self.i..self.i + 2) != Some(b"\\u") {
                                        return Err(self.error("lone surrogate"));
                                    }
                                    self.i += 2;
                                    let lo = self.hex4()?;
                                    0x10000 + ((hi - 0xD800) << 10) + (lo.wrapping_sub(0xDC00) & 0x3FF)
                                } else {
                                    hi
                                };
                                char::from_u32(code).ok_or_else(|| self.error("bad \\u escape"))?
                            }
                            _ => return Err(self.error("unknown escape")),
                        };
                        let mut buf = [0u8; 4];
                        out.extend_from_slice(ch.encode_utf8(&mut buf).as_bytes());
                    }
                    _ => out.push(c),
                }
            }
            String::from_utf8(out).map_err(|_| self.error("string is not UTF-8"))
        }
    }

    #[cfg(test)]
    mod tests {
        #[test]
        fn floats_round_trip_exactly() {
            for x in [1.3780382595651381_f64, 0.1, -2.5e-300, 1e300, 554.9681068000424] {
                let text = serde_json::to_string(&x).unwrap_or_default();
                let v = super::parse(text.as_bytes()).unwrap_or_default();
                assert_eq!(v.as_f64().map(f64::to_bits), Some(x.to_bits()), "{text}");
            }
            let v = super::parse(br#"{"a": [1, -2, "x\"\u00e9\ud83d\ude00", null, true]}"#).unwrap_or_default();
            assert_eq!(v["a"][2], "x\"\u{e9}\u{1f600}");
            assert!(super::parse(b"[1,").is_err() && super::parse(b"{} x").is_err());
        }
    }
}

fn verdict(path: &Path, s: &str) -> Result<Verdict, ReplayError> {
    match s {
        "holds" => Ok(Verdict::Holds),
        "does_not_hold" => Ok(Verdict::DoesNotHold),
        "not_evaluated" => Ok(Verdict::NotEvaluated),
        o => Err(ReplayError::Message {
            path: path.to_path_buf(),
            topic: TOPIC_SUMMARY.into(),
            sequence: 0,
            message: format!("verdict '{o}': expected holds, does_not_hold or not_evaluated"),
        }),
    }
}

/// A case's flutter analysis from its `/case/flutter` message (the shape on its model).
fn flutter_of(
    path: &Path,
    models: &BTreeMap<u32, ModelMessage>,
    f: &FlutterMessage,
) -> Result<CaseFlutter, ReplayError> {
    let shape = match &f.shape {
        None => None,
        Some(s) => {
            let k = models.get(&s.model).ok_or_else(|| ReplayError::Missing {
                path: path.to_path_buf(),
                what: format!(
                    "case {} flutter refers to model {} with no {TOPIC_MODEL} message",
                    f.index, s.model
                ),
            })?;
            if s.real.len() != k.node_ids.len() || s.imag.len() != k.node_ids.len() {
                return Err(ReplayError::Message {
                    path: path.to_path_buf(),
                    topic: TOPIC_CASE_FLUTTER.into(),
                    sequence: f.index as u32,
                    message: format!(
                        "{} / {} translations for the {} nodes of model {}",
                        s.real.len(),
                        s.imag.len(),
                        k.node_ids.len(),
                        s.model
                    ),
                });
            }
            Some(FlutterShape {
                grids: k.grids(&s.real),
                imag: s.imag.clone(),
                elements: k.element_shapes(),
                box_points: k.box_points.clone(),
                box_corners: k.box_corners.clone(),
            })
        }
    };
    Ok(CaseFlutter {
        method: f.method.clone(),
        aero: f.aero.clone(),
        mach: f.mach,
        density: f.density,
        ref_chord: f.ref_chord,
        natural_hz: f.natural_hz.clone(),
        flutter: f.flutter.clone(),
        divergence: f.divergence.clone(),
        crossings: f.crossings.clone(),
        branches: f.branches.clone(),
        notes: f.notes.clone(),
        shape,
        stored: f.stored,
    })
}

/// Read a recording.
pub fn read_recording(path: &Path) -> Result<Recording, ReplayError> {
    let bytes = std::fs::read(path).map_err(|source| ReplayError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| ReplayError::Mcap {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut study: Option<StudyMessage> = None;
    let mut models: BTreeMap<u32, ModelMessage> = BTreeMap::new();
    let mut definitions: BTreeMap<usize, CaseDefinitionMessage> = BTreeMap::new();
    let mut results: BTreeMap<usize, (u64, CaseResultMessage)> = BTreeMap::new();
    let mut flutters: BTreeMap<usize, FlutterMessage> = BTreeMap::new();
    let mut summary: Option<SummaryMessage> = None;
    let mut log = Vec::new();
    for m in stream {
        let m = m.map_err(|e| ReplayError::Mcap {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        match m.channel.topic.as_str() {
            TOPIC_STUDY => study = Some(parse(path, &m)?),
            TOPIC_MODEL => {
                let k: ModelMessage = parse(path, &m)?;
                models.insert(k.model, k);
            }
            TOPIC_CASE_DEFINITION => {
                let d: CaseDefinitionMessage = parse(path, &m)?;
                definitions.insert(d.index, d);
            }
            TOPIC_CASE_RESULT => {
                let r: CaseResultMessage = parse(path, &m)?;
                results.insert(r.index, (m.log_time, r));
            }
            TOPIC_CASE_FLUTTER => {
                let f: FlutterMessage = parse(path, &m)?;
                flutters.insert(f.index, f);
            }
            TOPIC_SUMMARY => summary = Some(parse(path, &m)?),
            TOPIC_LOG => {
                let l: LogMessage = parse(path, &m)?;
                log.push(LogLine {
                    log_time_ns: m.log_time,
                    warning: l.level >= LEVEL_WARNING,
                    text: l.message,
                });
            }
            _ => {} // other topics (a later writer's additions) are not needed here
        }
    }
    let study = study.ok_or_else(|| ReplayError::Missing {
        path: path.to_path_buf(),
        what: format!("no {TOPIC_STUDY} message"),
    })?;
    let ratios: BTreeMap<usize, Option<f64>> = summary
        .as_ref()
        .map(|s| s.ratios.iter().map(|r| (r.index, r.ratio)).collect())
        .unwrap_or_default();
    let mut out = Vec::with_capacity(results.len());
    let mut completed_ns = Vec::with_capacity(results.len());
    for (index, (t, r)) in results {
        let d = definitions.get(&index).ok_or_else(|| ReplayError::Missing {
            path: path.to_path_buf(),
            what: format!("case {index} ({}) has a result but no {TOPIC_CASE_DEFINITION}", r.case),
        })?;
        let mode = match &r.mode {
            None => None,
            Some(m) => {
                let k = models.get(&m.model).ok_or_else(|| ReplayError::Missing {
                    path: path.to_path_buf(),
                    what: format!("case {index} refers to model {} with no {TOPIC_MODEL} message", m.model),
                })?;
                if m.translations.len() != k.node_ids.len() {
                    return Err(ReplayError::Message {
                        path: path.to_path_buf(),
                        topic: TOPIC_CASE_RESULT.into(),
                        sequence: index as u32,
                        message: format!(
                            "{} translations for the {} nodes of model {}",
                            m.translations.len(),
                            k.node_ids.len(),
                            m.model
                        ),
                    });
                }
                Some(DivergenceMode {
                    box_angles: m.box_angles.clone(),
                    box_points: k.box_points.clone(),
                    grids: k.grids(&m.translations),
                    elements: k.element_shapes(),
                    box_corners: k.box_corners.clone(),
                    box_forces: m.box_forces.clone(),
                    natural_modes: m
                        .natural_modes
                        .iter()
                        .map(|n| NaturalMode {
                            frequency_hz: n.frequency_hz,
                            eigenvalue: n.eigenvalue,
                            translations: n.translations.clone(),
                        })
                        .collect(),
                    stored: m.stored,
                })
            }
        };
        let flutter = match flutters.get(&index) {
            None => None,
            Some(f) => Some(flutter_of(path, &models, f)?),
        };
        out.push(CaseResult {
            index,
            case: d.case.clone(),
            skin: d.skin,
            skin_element: d.skin_element,
            layup: d.layup,
            sweep_deg: d.sweep_deg,
            fiber_deg: d.fiber_deg,
            aero: d.aero.clone(),
            spline: d.spline,
            symmetry: d.symmetry,
            mach: d.mach,
            params: d.params.clone(),
            diverges: r.diverges,
            q: r.q,
            q_psi: r.q_psi,
            speed_fts: r.speed_fts,
            speed: r.speed,
            ratio: ratios.get(&index).copied().flatten(),
            roots: r
                .roots
                .iter()
                .map(|x| RootSummary {
                    q: x.q,
                    kind: x.kind,
                    imag: x.imag,
                    converged: x.converged,
                })
                .collect(),
            mode,
            flutter_speed: flutter.as_ref().and_then(|f| f.flutter.as_ref()).map(|x| x.speed),
            flutter_speed_fts: flutter.as_ref().and_then(|f| f.flutter.as_ref()).map(|x| x.speed_fts),
            flutter_hz: flutter
                .as_ref()
                .and_then(|f| f.flutter.as_ref())
                .map(|x| x.frequency_hz),
            flutter,
            sensitivities: r.sensitivities.clone(),
            sensitivity_note: r.sensitivity_note.clone(),
            error: r.error.clone(),
        });
        completed_ns.push(t);
    }
    let mut claims = Vec::new();
    if let Some(s) = &summary {
        for c in &s.claims {
            claims.push(ClaimResult {
                id: c.id.clone(),
                claim: c.claim.clone(),
                verdict: verdict(path, &c.verdict)?,
                evidence: c.evidence.clone(),
            });
        }
    }
    Ok(Recording {
        info: study.to_info(),
        results: out,
        completed_ns,
        claims,
        cancelled: summary.as_ref().map(|s| s.cancelled),
        elapsed_s: summary.as_ref().map_or(0.0, |s| s.elapsed_s),
        log,
        n_models: models.len(),
    })
}

impl Recording {
    /// The run's summary, as `StudyFinished` carried it.
    pub fn summary(&self) -> StudySummary {
        StudySummary {
            info: self.info.clone(),
            results: self.results.clone(),
            claims: self.claims.clone(),
            cancelled: self.cancelled.unwrap_or(true),
            elapsed_s: self.elapsed_s,
        }
    }

    /// Send the run's events again to `observer`: `StudyStarted`, then every case and log
    /// line in recorded (completion) order, then `StudyFinished`. This is the hook for
    /// re-streaming a recording to any other sink (e.g. a rerun observer).
    pub fn replay(&self, observer: &mut dyn Observer) {
        observer.event(&Event::StudyStarted(&self.info));
        let mut order: Vec<(u64, usize, bool)> = Vec::new(); // (time, position, is_log)
        order.extend(self.completed_ns.iter().enumerate().map(|(i, t)| (*t, i, false)));
        order.extend(self.log.iter().enumerate().map(|(i, l)| (l.log_time_ns, i, true)));
        order.sort_by_key(|&(t, i, is_log)| (t, is_log, i));
        for (_, i, is_log) in order {
            if is_log {
                let l = &self.log[i];
                if l.warning {
                    observer.event(&Event::Warning(&l.text));
                } else {
                    observer.event(&Event::Log(&l.text));
                }
            } else {
                observer.event(&Event::CaseFinished(&self.results[i]));
            }
        }
        observer.event(&Event::StudyFinished(&self.summary()));
    }

    /// Rebuild the outputs selected by `sinks` in `dir` (the same writers as the study).
    pub fn write_outputs(&self, dir: &Path, sinks: &Sinks) -> Result<Vec<PathBuf>, VizError> {
        crate::write_outputs(dir, &self.info, &self.results, &self.claims, sinks)
    }

    /// Write the CSV table (as `results.csv`) to `path`, atomically.
    pub fn write_csv_file(&self, path: &Path) -> Result<(), VizError> {
        let rows: Vec<&CaseResult> = self.results.iter().collect();
        write_atomic(path, crate::tables::csv_string(&rows).as_bytes())
    }
}
