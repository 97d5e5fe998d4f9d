//! The recorder: an observer that writes `study.mcap` as the run goes (see the module docs).

use super::*;
use crate::{VizError, commit_temp, temp_path};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use wingdiv_core::results::{DivergenceMode, Event, Observer};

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

/// Add each `(topic, schema name, JSON Schema)` as a schema and a JSON channel; the channel
/// ids by topic. `tmp` names the file in errors.
pub(super) fn register_channels<W: std::io::Write + std::io::Seek>(
    writer: &mut mcap::Writer<W>,
    list: Vec<(&'static str, &'static str, serde_json::Value)>,
    tmp: &Path,
) -> Result<BTreeMap<&'static str, u16>, VizError> {
    let mut channels = BTreeMap::new();
    for (topic, name, schema) in list {
        let data = serde_json::to_vec(&schema).map_err(|source| VizError::Json {
            path: tmp.to_path_buf(),
            source,
        })?;
        let sid = writer
            .add_schema(name, "jsonschema", &data)
            .map_err(|e| io_error(tmp, e))?;
        let cid = writer
            .add_channel(sid, topic, "json", &BTreeMap::new())
            .map_err(|e| io_error(tmp, e))?;
        channels.insert(topic, cid);
    }
    Ok(channels)
}

pub(super) fn io_error(path: &Path, what: impl std::fmt::Display) -> VizError {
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
        let channels = register_channels(&mut writer, schemas(), &tmp)?;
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
                            kind: x.kind,
                            imag: x.imag,
                            converged: x.converged,
                        })
                        .collect(),
                    mode,
                    sensitivities: r.sensitivities.clone(),
                    sensitivity_note: r.sensitivity_note.clone(),
                    error: r.error.clone(),
                };
                o.write(TOPIC_CASE_RESULT, seq, t, &msg)?;
                if let Some(f) = &r.flutter {
                    let model = match &f.shape {
                        Some(s) => {
                            Some(o.model_id(ModelMessage::from_flutter_shape(o.models.len() as u32, r.index, s), t)?)
                        }
                        None => None,
                    };
                    o.write(
                        TOPIC_CASE_FLUTTER,
                        seq,
                        t,
                        &FlutterMessage::from_flutter(r.index, &r.case, f, model),
                    )?;
                }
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

    /// The id of geometry `candidate`, writing it to `/model` if it is new.
    fn model_id(&mut self, candidate: ModelMessage, t: u64) -> Result<u32, VizError> {
        Ok(match self.models.iter().find(|k| k.same_geometry(&candidate)) {
            Some(k) => k.model,
            None => {
                self.write(TOPIC_MODEL, None, t, &candidate)?;
                let id = candidate.model;
                self.models.push(candidate);
                id
            }
        })
    }

    /// The mode arrays of case `index`, writing its geometry to `/model` if it is new.
    fn mode_message(&mut self, index: usize, m: &DivergenceMode, t: u64) -> Result<ModeMessage, VizError> {
        let id = self.model_id(ModelMessage::from_mode(self.models.len() as u32, index, m), t)?;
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
