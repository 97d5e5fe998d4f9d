//! Parametric divergence studies: a study file (TOML, [`file`](mod@file)) names a model source, case
//! groups swept over any parameter, the flight condition and the outputs; the runner solves
//! every case in parallel and reports to an [`Observer`](wingdiv_core::results::Observer).
//!
//! ```text
//!   study.toml ─> Study::parse ─> cases (factorial / zip) ─> run (rayon, cancel flag)
//!                                   │                         │ per case: model ─> Structure
//!                                   │                         │ ─> lattice, spline, Q ─> roots
//!                                   └─ built-in: thesis()     └─> CaseResult ─> observer
//!   after all cases: ratios U_D(θ)/U_D(0), thesis claims ─> StudyFinished(summary)
//! ```
//! The built-in study ([`thesis`]) is the study of `shared/BANNERMAN.md`; it is also
//! `examples/thesis.toml`.

pub mod bench;
mod case;
mod case_flutter;
pub mod claims;
pub mod expand;
pub mod export;
pub mod file;
pub mod flutter;
pub mod flutter_file;
mod flutter_sensitivity;
pub mod jobs;
pub mod optimize;
pub mod resume;
mod runner;
pub mod sensitivity;
pub mod session;
pub mod sol144;
pub mod source;
pub mod stick;
pub mod surface;
pub mod values;

pub use case::{case_model, case_system, computes_modes, needs_mass, run_case, thesis_lattice_with};
pub use expand::{CaseSpec, Layup};
pub use runner::{RunOptions, fill_ratios, resume, run};
pub use source::{ModelSource, ThesisParams};
pub use stick::StickWing;

use file::StudyFile;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use values::Located;
use wingdiv_core::error::ErrorClass;
use wingdiv_core::results::StudyInfo;

/// The built-in thesis study, as a study file.
pub const THESIS_TOML: &str = include_str!("thesis.toml");

/// A study file that cannot be used: every problem, each with its line and class.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .problems.iter().map(|p| format!("{}: {}", .file, p.message)).collect::<Vec<_>>().join("\n"))]
pub struct StudyError {
    /// The file.
    pub file: String,
    /// Each problem.
    pub problems: Vec<StudyProblem>,
}

/// One problem of a study file.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyProblem {
    /// The kind of problem.
    pub class: ErrorClass,
    /// `line N: what is wrong; what is expected` (or what is wrong with the whole file).
    pub message: String,
}

impl StudyError {
    /// An error of one problem.
    pub fn one(file: impl Into<String>, class: ErrorClass, message: impl Into<String>) -> StudyError {
        StudyError {
            file: file.into(),
            problems: vec![StudyProblem {
                class,
                message: message.into(),
            }],
        }
    }

    /// The class of the first problem (see [`ErrorClass`]).
    pub fn class(&self) -> ErrorClass {
        self.problems.first().map_or(ErrorClass::Other, |p| p.class)
    }

    /// The classes of every problem, in order.
    pub fn classes(&self) -> Vec<ErrorClass> {
        self.problems.iter().map(|p| p.class).collect()
    }
}

/// The largest study file [`Study::read`] reads (16 MiB: study files are a few kB).
pub const MAX_STUDY_BYTES: u64 = 16 << 20;

/// A parsed, checked study.
#[derive(Debug, Clone)]
pub struct Study {
    /// What the study is (output directory and sinks as the file gives them).
    pub info: StudyInfo,
    /// Where the structure comes from.
    pub source: ModelSource,
    /// The cases, in output order.
    pub cases: Vec<CaseSpec>,
    /// Aero model settings by model name (JSON objects).
    pub aero_settings: BTreeMap<String, serde_json::Value>,
    /// Lowest roots kept per case.
    pub roots: usize,
    /// Store each divergence mode.
    pub modes: bool,
    /// Lowest natural modes computed per distinct structure for the recordings (0: none).
    pub natural_modes: usize,
    /// Write every case as a deck into `<dir>/bdf`.
    pub export_bdf: bool,
    /// Flutter of every case (`[output] flutter = true` and `[flutter]`).
    pub flutter: Option<flutter_file::StudyFlutter>,
    /// Parameters of the divergence sensitivities (`[output] sensitivities`).
    pub sensitivities: Vec<String>,
    /// The layup optimisation of `wingdiv optimize` (`[optimize]`).
    pub optimize: Option<optimize::Optimize>,
    /// Pascals per model pressure unit.
    pub pa_per_pressure: f64,
    /// Density in slug/ft³.
    pub density_slug_ft3: f64,
    /// ft/s per speed unit.
    pub fts_per_speed: f64,
}

fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

/// The built-in thesis study.
pub fn thesis() -> Result<Study, StudyError> {
    Study::parse(THESIS_TOML, "<built-in thesis study>", Path::new("."))
}

impl Study {
    /// Read a study file.
    ///
    /// Only a regular file of at most [`MAX_STUDY_BYTES`] is read (a device such as
    /// `/dev/zero` or a FIFO is refused, not read forever); text that is not UTF-8 is an error
    /// naming the line and column of the first bad byte.
    pub fn read(path: &Path) -> Result<Study, StudyError> {
        let fail = |class: ErrorClass, m: String| StudyError::one(path.display().to_string(), class, m);
        let io = |e: std::io::Error| fail(ErrorClass::Io, format!("cannot read it: {e}"));
        let meta = std::fs::metadata(path).map_err(io)?;
        if !meta.is_file() {
            return Err(fail(
                ErrorClass::Io,
                "cannot read it: it is not a regular file (a directory, device or pipe); give a study \
                 TOML file"
                    .into(),
            ));
        }
        if meta.len() > MAX_STUDY_BYTES {
            return Err(fail(
                ErrorClass::Resource,
                format!(
                    "cannot read it: the file has {} bytes; a study file is at most {MAX_STUDY_BYTES} bytes",
                    meta.len()
                ),
            ));
        }
        let mut bytes = Vec::new();
        {
            use std::io::Read;
            let f = std::fs::File::open(path).map_err(io)?;
            // The size may change after the check: never read more than the limit (plus one
            // byte to tell).
            f.take(MAX_STUDY_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
        }
        if bytes.len() as u64 > MAX_STUDY_BYTES {
            return Err(fail(
                ErrorClass::Resource,
                format!("cannot read it: the file grew past {MAX_STUDY_BYTES} bytes while being read"),
            ));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let good = e.utf8_error().valid_up_to();
            let head = &e.as_bytes()[..good];
            let line = head.iter().filter(|&&b| b == b'\n').count() + 1;
            let start = head.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            // Column in characters of the valid text before the bad byte, 1-based.
            let column = std::str::from_utf8(&head[start..]).map_or(1, |t| t.chars().count() + 1);
            fail(
                ErrorClass::Encoding,
                format!(
                    "line {line}, column {column}: byte 0x{:02x} (offset {good}) is not UTF-8; save the \
                 study file as UTF-8 text",
                    e.as_bytes().get(good).copied().unwrap_or(0)
                ),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut s = Study::parse(&text, &path.display().to_string(), dir)?;
        if s.info.name.is_empty() {
            s.info.name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
        }
        Ok(s)
    }

    /// Parse study text; `file` names it in errors, `dir` resolves relative deck paths.
    pub fn parse(text: &str, file: &str, dir: &Path) -> Result<Study, StudyError> {
        let fail = |problems: Vec<StudyProblem>| StudyError {
            file: file.to_string(),
            problems,
        };
        let f: StudyFile = toml::from_str(text).map_err(|e| {
            // Text that is not TOML at all is a syntax error; the rest are data errors.
            let parsed = text.parse::<toml::Table>().is_ok();
            fail(vec![StudyProblem {
                class: values::toml_error_class(&e, parsed),
                message: crate::surface::locate(text, &e),
            }])
        })?;
        let mut problems: Vec<Located> = Vec::new();
        problems.extend(f.flight.problems());
        problems.extend(f.output.problems());
        let flutter = if *f.output.flutter.get_ref() {
            flutter_file::StudyFlutter::parse(
                f.flutter.as_ref().map(|t| t.get_ref()),
                &f.flight,
                f.output.flutter.span().start,
                &mut problems,
            )
        } else {
            if let Some(t) = &f.flutter {
                problems.push(values::located(
                    t.span().start,
                    ErrorClass::Missing,
                    "a [flutter] table without [output] flutter = true: add flutter = true to [output] (or remove the \
                     table)",
                ));
            }
            None
        };
        let optimize = f.optimize.as_ref().and_then(|t| {
            optimize::Optimize::parse(
                t.get_ref(),
                file::speed_unit_fts(f.flight.speed_unit.get_ref()).unwrap_or(1.0),
                flutter.as_ref(),
                &mut problems,
            )
        });
        let src_at = f.model.source.span().start;
        let source = match f.model.source.get_ref().as_str() {
            "thesis" => parse_table(&f.model.thesis, "thesis", src_at, &mut problems)
                .ok()
                .map(ModelSource::Thesis),
            "stick" => parse_table(&f.model.stick, "stick", src_at, &mut problems)
                .ok()
                .map(ModelSource::Stick),
            "deck" => match &f.model.deck {
                None => {
                    problems.push(values::located(
                        src_at,
                        ErrorClass::Missing,
                        "source = \"deck\" needs a [model.deck] table with path = \"...\"",
                    ));
                    None
                }
                Some(d) => {
                    let lattice: Option<ThesisParams> =
                        parse_table(&f.model.thesis, "thesis", src_at, &mut problems).ok();
                    let path = dir.join(&d.get_ref().path);
                    match read_deck(&path) {
                        Ok((model, first_spc)) => lattice.map(|lattice| ModelSource::Deck {
                            path: path.clone(),
                            model,
                            spc: d.get_ref().spc.or(first_spc),
                            lattice,
                        }),
                        Err((class, e)) => {
                            problems.push(values::located(
                                d.span().start,
                                class,
                                format!("[model.deck] path: {e}"),
                            ));
                            None
                        }
                    }
                }
            },
            o => {
                problems.push(values::located(
                    src_at,
                    ErrorClass::Range,
                    format!("source = \"{o}\": expected \"thesis\", \"deck\" or \"stick\""),
                ));
                None
            }
        };
        if let Some(s) = &source {
            for p in s.problems() {
                let at = match s {
                    ModelSource::Stick(_) => table_at(&f.model.stick, src_at),
                    _ => table_at(&f.model.thesis, src_at),
                };
                problems.push(values::located(
                    at,
                    ErrorClass::Range,
                    format!("[model.{}] {p}", s.kind()),
                ));
            }
        }
        let mut aero_settings = BTreeMap::new();
        let known = wingdiv_aero::registry::names();
        for (k, v) in &f.aero_settings {
            if !known.contains(&k.as_str()) {
                problems.push(values::located(
                    v.span().start,
                    ErrorClass::Reference,
                    format!(
                        "aero_settings.{k}: no such aero model; expected one of {}",
                        known.join(", ")
                    ),
                ));
                continue;
            }
            let json = serde_json::to_value(v.get_ref()).unwrap_or(serde_json::Value::Null);
            if let Err(e) = wingdiv_aero::registry::build(k, &json) {
                problems.push(values::located(
                    v.span().start,
                    e.class(),
                    format!("aero_settings.{k}: {e}"),
                ));
            }
            aero_settings.insert(k.clone(), json);
        }
        let kind = source.as_ref().map_or("thesis", |s| s.kind());
        if let (Some(fl), Some(t)) = (&flutter, &f.flutter)
            && fl.box_spline == Some(flutter_file::BoxSpline::Plate)
            && kind != "thesis"
        {
            let at = t
                .get_ref()
                .box_spline
                .as_ref()
                .map_or(t.span().start, |b| b.span().start);
            problems.push(values::located(
                at,
                ErrorClass::Range,
                format!(
                    "[flutter] box_spline = \"plate\" splines to the generated wing's spar-cap grids; a {kind} source has \
                     its own grid numbering: use box_spline = \"surface\" (the default there)"
                ),
            ));
        }
        let mut cases = Vec::new();
        if f.cases.is_empty() {
            problems.push(values::located(
                0,
                ErrorClass::Missing,
                "no [[cases]] group; add at least one",
            ));
        }
        for g in &f.cases {
            if let Some(fl) = &g.get_ref().flutter
                && *fl.get_ref()
                && flutter.is_none()
            {
                problems.push(values::located(
                    fl.span().start,
                    ErrorClass::Missing,
                    "flutter = true in a [[cases]] group, but the study solves no flutter: add flutter = true to \
                     [output] and a [flutter] table",
                ));
            }
            match expand::expand_group(g, kind, &known) {
                Ok(c) => cases.extend(c),
                Err(e) => problems.extend(e),
            }
        }
        if !problems.is_empty() {
            problems.sort_by_key(|p| p.at);
            return Err(fail(
                problems
                    .into_iter()
                    .map(|p| StudyProblem {
                        class: p.class,
                        message: format!("line {}: {}", line_of(text, p.at), p.message),
                    })
                    .collect(),
            ));
        }
        let Some(source) = source else {
            return Err(StudyError::one(file, ErrorClass::Missing, "no model source"));
        };
        // Every case's parameter overrides must apply.
        let mut bad: Vec<StudyProblem> = Vec::new();
        let mut add = |class: ErrorClass, message: String| {
            if !bad.iter().any(|p| p.message == message) {
                bad.push(StudyProblem { class, message });
            }
        };
        for c in &cases {
            match source.with_params(&c.params) {
                Err((class, e)) => add(class, e),
                Ok(s) => {
                    for p in s.problems() {
                        add(ErrorClass::Range, format!("case {}: {p}", c.label));
                    }
                }
            }
        }
        if !bad.is_empty() {
            return Err(fail(bad));
        }
        let cases = expand::finish(cases, kind);
        let units = f.flight.units.get_ref().clone();
        let (pressure_unit, _, pa) = file::unit_system(&units).unwrap_or(("psi", 0.0254, 6894.757293168361));
        Ok(Study {
            info: StudyInfo {
                name: f.name.clone().unwrap_or_default(),
                units,
                pressure_unit: pressure_unit.into(),
                speed_unit: f.flight.speed_unit.get_ref().clone(),
                density_slug_ft3: f.flight.density.get_ref()
                    * file::density_unit_slugft3(f.flight.density_unit.get_ref()).unwrap_or(1.0),
                output_dir: f.output.dir.clone(),
                n_cases: cases.len(),
                sinks: f.output.sinks.get_ref().clone(),
                description: f.description.clone().unwrap_or_default(),
                aero_settings: aero_settings.iter().map(|(k, v)| format!("{k}: {v}")).collect(),
            },
            source,
            aero_settings,
            roots: *f.output.roots.get_ref() as usize,
            modes: f.output.modes,
            natural_modes: (*f.output.natural_modes.get_ref()).max(0) as usize,
            export_bdf: f.output.export_bdf,
            flutter,
            sensitivities: f.output.sensitivities.get_ref().clone(),
            optimize,
            pa_per_pressure: pa,
            density_slug_ft3: f.flight.density.get_ref()
                * file::density_unit_slugft3(f.flight.density_unit.get_ref()).unwrap_or(1.0),
            fts_per_speed: file::speed_unit_fts(f.flight.speed_unit.get_ref()).unwrap_or(1.0),
            cases,
        })
    }

    /// The output directory.
    pub fn output_dir(&self) -> PathBuf {
        PathBuf::from(&self.info.output_dir)
    }

    /// A fingerprint of everything that decides the study's results (the model source, every
    /// case definition, the aero settings, roots, modes and units), as 16 hex digits: two
    /// studies with the same fingerprint give the same results. The output directory, the
    /// sinks, the name and the description do not enter it. `wingdiv study --resume` checks
    /// it against the recording's before reusing its cases.
    pub fn fingerprint(&self) -> String {
        let source = match &self.source {
            ModelSource::Deck {
                model, spc, lattice, ..
            } => {
                // The deck as written back (no file paths or line numbers, so the study may be
                // resumed from another working directory).
                let mut text = Vec::new();
                if wingdiv_core::bulk::write_bulk(model, wingdiv_core::bulk::FieldFormat::Free, &mut text).is_err() {
                    text = format!("{model:?}").into_bytes();
                }
                format!(
                    "deck {} spc {spc:?} lattice {lattice:?}",
                    String::from_utf8_lossy(&text)
                )
            }
            other => format!("{other:?}"),
        };
        let mut h = Fnv64::default();
        h.write(b"wingdiv-study-fingerprint-v1\n");
        h.write(source.as_bytes());
        for c in &self.cases {
            h.write(format!("\n{}", c.fingerprint_text()).as_bytes());
        }
        if !self.sensitivities.is_empty() {
            h.write(format!("\nsensitivities {:?}", self.sensitivities).as_bytes());
        }

        if let Some(f) = &self.flutter {
            h.write(format!("\nflutter {}", f.fingerprint_text()).as_bytes());
        }
        h.write(
            format!(
                "\n{:?} roots {} modes {} natural {} units {} {} {} pa {:e} rho {:e} fts {:e}",
                self.aero_settings,
                self.roots,
                self.modes,
                self.natural_modes,
                self.info.units,
                self.info.pressure_unit,
                self.info.speed_unit,
                self.pa_per_pressure,
                self.density_slug_ft3,
                self.fts_per_speed
            )
            .as_bytes(),
        );
        format!("{:016x}", h.0)
    }

    /// Keep only every `n`-th case (and the θ = 0 cases they are compared with): a reduced
    /// run for quick checks. Indices are renumbered.
    pub fn reduced(&self, n: usize) -> Study {
        let mut s = self.clone();
        let n = n.max(1);
        s.cases = self
            .cases
            .iter()
            .filter(|c| c.index % n == 0 || c.fiber_deg == Some(0.0))
            .cloned()
            .enumerate()
            .map(|(i, mut c)| {
                c.index = i;
                c
            })
            .collect();
        s.info.n_cases = s.cases.len();
        s
    }
}

/// 64-bit FNV-1a: a hash that is the same on every platform and Rust release (std's
/// `DefaultHasher` is not guaranteed to be), for [`Study::fingerprint`].
struct Fnv64(u64);

impl Default for Fnv64 {
    fn default() -> Fnv64 {
        Fnv64(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv64 {
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

fn table_at(t: &Option<toml::Spanned<toml::Table>>, default: usize) -> usize {
    t.as_ref().map_or(default, |t| t.span().start)
}

fn parse_table<T: serde::de::DeserializeOwned>(
    t: &Option<toml::Spanned<toml::Table>>,
    what: &str,
    default_at: usize,
    problems: &mut Vec<Located>,
) -> Result<T, ()> {
    t.as_ref()
        .map(|t| t.get_ref().clone())
        .unwrap_or_default()
        .try_into()
        .map_err(|e: toml::de::Error| {
            problems.push(values::located(
                table_at(t, default_at),
                values::toml_error_class(&e, true),
                format!("[model.{what}]: {}", e.message().trim()),
            ))
        })
}

/// A deck source's model (built once, shared by every case) and its first subcase's SPC set.
fn read_deck(path: &Path) -> Result<(wingdiv_core::BuiltModel, Option<u32>), (ErrorClass, String)> {
    use wingdiv_core::bulk::{Deck, ReadOptions};
    let deck = Deck::read(path).map_err(|e| (e.class(), e.to_string()))?;
    let l = deck
        .into_model(ReadOptions::default())
        .map_err(|e| (e.class(), e.to_string()))?;
    let spc = l.deck.case.effective_subcases().first().and_then(|s| s.1.spc);
    Ok((l.model, spc))
}
