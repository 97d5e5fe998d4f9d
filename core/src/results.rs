//! Results of a parametric divergence study and the events a study run emits.
//!
//! The runner (`wingdiv_study`) fills these types; sinks (tables, plots, reports,
//! progress bars, in crate `viz`) receive them through an [`Observer`]. Computation never
//! knows which sinks are attached. Every type serialises with serde; the field names are the
//! JSON keys (units in names: `_deg`, `_psi`, `_fts`).
//!
//! ```text
//!   runner ── StudyStarted(&StudyInfo) ──> observer
//!          ── CaseFinished(&CaseResult) ─> observer   (once per case, in completion order)
//!          ── Log / Warning ─────────────> observer
//!          ── StudyFinished(&StudySummary) ─> observer (all results in case order, claims)
//! ```

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use crate::aerodata::Symmetry;
pub use crate::generate::bannerman::SkinElement;

/// Declares a case-parameter enum with its output names (the CSV/JSON/MCAP text, kept by
/// serde's renames): `name()`, `parse()` and `Display`.
macro_rules! named_enum {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $v:ident = $text:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, schemars::JsonSchema)]
        pub enum $name {
            $($(#[$vm])* #[serde(rename = $text)] $v),+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$v),+];

            /// The name in outputs and study files.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$v => $text),+
                }
            }

            /// The value of a name ([`Self::name`]), `None` for any other text.
            pub fn parse(text: &str) -> Option<$name> {
                match text {
                    $($text => Some($name::$v),)+
                    _ => None,
                }
            }

            /// Every name, in declaration order.
            pub fn names() -> Vec<&'static str> {
                Self::ALL.iter().map(|v| v.name()).collect()
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

named_enum! {
    /// What a case's skins are: aluminum or composite plies of the generated thesis wing, or
    /// the structure of a deck or stick-wing source.
    SkinKind {
        /// Aluminum skins of the generated wing.
        Aluminum = "aluminum",
        /// Composite plies of the generated wing.
        Composite = "composite",
        /// A Nastran deck's structure.
        Deck = "deck",
        /// The stick wing.
        Stick = "stick",
    }
}

named_enum! {
    /// The layup of a composite case: the thesis' case 1 (10 plies at θ) or case 2 (7 at θ,
    /// 90, +45, -45), or an explicit ply list.
    LayupKind {
        /// Thesis case 1.
        Case1 = "case1",
        /// Thesis case 2.
        Case2 = "case2",
        /// An explicit ply list.
        Plies = "plies",
    }
}

named_enum! {
    /// How box angles follow the structure: the thesis' indirect and direct methods, the
    /// surface spline onto the skins, or the stick wing's rigid chords.
    SplineKind {
        /// Thesis indirect: chordwise-rigid strips, (w_front - w_rear) / chord.
        Indirect = "indirect",
        /// Thesis direct: the rotation of the node at the box's vortex point.
        Direct = "direct",
        /// Box points projected onto the skin elements.
        Surface = "surface",
        /// The stick wing's rigid chord arms.
        RigidChord = "rigid-chord",
    }
}

named_enum! {
    /// What kind of root of the divergence eigenproblem.
    RootKind {
        /// Real and positive: a divergence dynamic pressure.
        Divergence = "divergence",
        /// Real and negative: no physical divergence (the wing would diverge in reversed flow).
        Negative = "negative",
        /// Complex (a pair): not a static divergence.
        Complex = "complex",
    }
}

/// An optional case parameter written as its name, or `-` where the case's source does not
/// have it (results, CSV, recordings): `#[serde(with = "wingdiv_core::results::dash_name")]`.
pub mod dash_name {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Write `Some(v)` as `v`, `None` as `-`.
    pub fn serialize<S: Serializer, T: Serialize>(v: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => v.serialize(s),
            None => s.serialize_str("-"),
        }
    }

    /// Read `-` as `None`, any other value as `Some`.
    pub fn deserialize<'de, D: Deserializer<'de>, T: serde::de::DeserializeOwned>(d: D) -> Result<Option<T>, D::Error> {
        let v = serde_json_like::Value::deserialize(d)?;
        match v {
            serde_json_like::Value::Dash => Ok(None),
            serde_json_like::Value::Other(text) => {
                T::deserialize(serde::de::value::StrDeserializer::<D::Error>::new(&text)).map(Some)
            }
        }
    }

    /// A string that is `-` or something else.
    mod serde_json_like {
        /// What a dash-or-name field holds.
        pub enum Value {
            Dash,
            Other(String),
        }

        impl<'de> serde::Deserialize<'de> for Value {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Value, D::Error> {
                let s = String::deserialize(d)?;
                Ok(if s == "-" { Value::Dash } else { Value::Other(s) })
            }
        }
    }
}

/// An optional name as text: the name, or `-`.
pub fn dash<T: std::fmt::Display>(v: &Option<T>) -> String {
    v.as_ref().map_or_else(|| "-".to_string(), |v| v.to_string())
}

/// What a study is, announced before its first case runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyInfo {
    /// The study's name (the study file's `name`, or `thesis` for the built-in study).
    pub name: String,
    /// The model's unit system, e.g. `in-lbf-s` (lengths in inches, forces in lbf).
    pub units: String,
    /// The model's pressure unit, the unit of [`CaseResult::q`] (e.g. `psi`).
    pub pressure_unit: String,
    /// The speed unit of [`CaseResult::speed_fts`] as the study file named it (`ft/s`).
    pub speed_unit: String,
    /// Air density used for speeds, in slug/ft³ (sea level: 0.002377).
    pub density_slug_ft3: f64,
    /// The output directory (as given; relative paths are relative to the working directory).
    pub output_dir: String,
    /// Number of cases.
    pub n_cases: usize,
    /// Which sinks the study file asked for, by name (`tables`, `plots`, `report`, `mcap`,
    /// `rerun`): the CLI attaches the matching observers.
    pub sinks: Vec<String>,
    /// The study file's description.
    #[serde(default)]
    pub description: String,
    /// Aero-model settings that differ from the defaults, as `model: {json}` lines (e.g. the
    /// thesis lattice's finite limit at aligned points), so every output says what was used.
    #[serde(default)]
    pub aero_settings: Vec<String>,
}

/// One root of the divergence eigenproblem `q M x = x`, as reported per case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootSummary {
    /// Dynamic pressure of the root (real part for a complex pair), model pressure unit.
    pub q: f64,
    /// `divergence` (real, positive), `negative` (real, negative) or `complex`.
    pub kind: RootKind,
    /// Imaginary part of q (0 for real roots), model pressure unit.
    pub imag: f64,
    /// Whether the root passed its eigen residual check (see
    /// `wingdiv_aero::divergence::ROOT_RESIDUAL_LIMIT`); a flagged root (`false`) is never the
    /// case's divergence root. Missing in old recordings: `true`.
    #[serde(default = "converged_default")]
    pub converged: bool,
}

fn converged_default() -> bool {
    true
}

/// One structural grid of a divergence mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridShape {
    /// Grid id.
    pub grid: u32,
    /// Undeformed position in basic axes (model length unit).
    pub x: [f64; 3],
    /// Translation in basic axes, scaled with the mode (largest box angle = 1 rad).
    pub t: [f64; 3],
}

/// The divergence mode of a case (when the study asks for modes).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DivergenceMode {
    /// Box angles of attack (rad), normalised to a largest entry of +1, in box order.
    pub box_angles: Vec<f64>,
    /// Box force points (basic axes, model length unit), in box order.
    pub box_points: Vec<[f64; 3]>,
    /// Structural translations per grid produced by the mode's box forces, grid order.
    pub grids: Vec<GridShape>,
    /// The structure's elements (id, card, grids), for drawing the model.
    #[serde(default)]
    pub elements: Vec<ElementShape>,
    /// Box corners (inboard LE, outboard LE, outboard TE, inboard TE; basic), box order.
    #[serde(default)]
    pub box_corners: Vec<[[f64; 3]; 4]>,
    /// Lift of each box (model force unit, e.g. lbf) at the divergence dynamic pressure for
    /// this normalised mode: `q_D · A · α` with `A` the aero model's force matrix per unit
    /// dynamic pressure and `α` = [`Self::box_angles`], box order. Positive along the box
    /// normal's upward (+z) side. Empty where unknown (older recordings).
    #[serde(default)]
    pub box_forces: Vec<f64>,
    /// The lowest natural (vibration) modes of the case's structure, lowest first, when the
    /// study asks for them (`[output] natural_modes = N`); cases sharing a structure carry
    /// the same modes.
    #[serde(default)]
    pub natural_modes: Vec<NaturalMode>,
    /// Whether the study asked to store the mode with its results (`[output] modes = true`).
    /// Serialising a [`CaseResult`] (results.json) writes the mode only then; a mode computed
    /// only for the recording sinks (`mcap`, `rerun`) serialises as `null`, so the tables stay
    /// lean. Not serialised itself.
    #[serde(skip)]
    pub stored: bool,
}

/// One natural (vibration) mode of a structure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NaturalMode {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Eigenvalue ω² ((rad/s)²).
    pub eigenvalue: f64,
    /// Translations per grid in basic axes, in the order of [`DivergenceMode::grids`],
    /// normalised to a largest translation of 1 (model length unit; the sign is arbitrary).
    pub translations: Vec<[f64; 3]>,
}

/// Serialise a case's mode only where the study stores modes ([`DivergenceMode::stored`]).
fn serialize_stored_mode<S: serde::Serializer>(m: &Option<DivergenceMode>, s: S) -> Result<S::Ok, S::Error> {
    match m {
        Some(m) if m.stored => s.serialize_some(m),
        _ => s.serialize_none(),
    }
}

/// One element's connectivity, for drawing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElementShape {
    /// Element id.
    pub id: u32,
    /// Card name (`CQUAD4`, `CROD`, ...).
    pub card: String,
    /// Its grids in element order.
    pub grids: Vec<u32>,
}

/// The result of one case of a study: every parameter, the divergence answer, and the error
/// text if the case failed (then `diverges` is false and every number is `None`; where only
/// the flutter analysis failed, the divergence numbers stand and the flutter ones are `None`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    /// Position of the case in the study (0-based); outputs are sorted by it.
    pub index: usize,
    /// A short label, unique within the study, e.g. `case1-L25-th15-cquad2-vlm-indirect-none`.
    pub case: String,
    /// `aluminum` or `composite` (deck and stick-wing sources: `deck`, `stick`).
    pub skin: SkinKind,
    /// `cquad2` or `cquad4` (`-`, `None`, where the source has no generated skin).
    #[serde(with = "dash_name")]
    pub skin_element: Option<SkinElement>,
    /// `case1`, `case2`, `plies` (an explicit ply list) or `-` (`None`: no layup).
    #[serde(with = "dash_name")]
    pub layup: Option<LayupKind>,
    /// Forward sweep of the structural axis (deg; > 0 forward).
    pub sweep_deg: f64,
    /// Fiber angle θ from the spar axis (deg; positive toward the leading edge); `None` for
    /// sources without fibers.
    pub fiber_deg: Option<f64>,
    /// Aerodynamic model by registry name (`vortex-lattice`, `thesis-lattice`, `strip-theory`).
    pub aero: String,
    /// Spline: `indirect`, `direct` (the thesis' methods), `surface` or `rigid-chord`.
    pub spline: SplineKind,
    /// Symmetry about the root plane: `none`, `sym` or `anti`.
    pub symmetry: Symmetry,
    /// Free-stream Mach number.
    pub mach: f64,
    /// Further parameters of the case (study-file sweeps over other keys), as text.
    pub params: BTreeMap<String, String>,
    /// Whether the case has a positive real root (a divergence dynamic pressure).
    pub diverges: bool,
    /// Divergence dynamic pressure in the model pressure unit ([`StudyInfo::pressure_unit`]).
    pub q: Option<f64>,
    /// Divergence dynamic pressure in psi, where the unit system gives it.
    pub q_psi: Option<f64>,
    /// Divergence speed U_D = sqrt(2 q / ρ) in ft/s, where the unit system gives it.
    pub speed_fts: Option<f64>,
    /// The same speed in the study's speed unit ([`StudyInfo::speed_unit`]).
    pub speed: Option<f64>,
    /// U_D(θ) / U_D(θ = 0) among cases alike in everything but θ (sweep, layup, skin
    /// element, aero, spline, symmetry, Mach and `params`); `None` where either does not
    /// diverge or there is no θ = 0 case.
    pub ratio: Option<f64>,
    /// The lowest roots (at most the study's `roots` count), divergence roots first.
    pub roots: Vec<RootSummary>,
    /// The divergence mode, when the case diverges and the study asks for modes or records
    /// the study (`mcap`, `rerun` sinks); serialised only where [`DivergenceMode::stored`].
    #[serde(serialize_with = "serialize_stored_mode")]
    pub mode: Option<DivergenceMode>,
    /// Flutter speed U_F in the study's speed unit: the lowest-velocity flutter crossing of
    /// the case's flutter analysis (`[output] flutter = true`); `None` when none lies in the
    /// velocity range or flutter was not asked for.
    pub flutter_speed: Option<f64>,
    /// U_F in ft/s.
    pub flutter_speed_fts: Option<f64>,
    /// Flutter frequency (Hz).
    pub flutter_hz: Option<f64>,
    /// The case's flutter analysis, when the study asks for flutter.
    pub flutter: Option<CaseFlutter>,
    /// The divergence sensitivities of `[output] sensitivities` by results.csv column
    /// (`dq_psi_d_<name>`: psi per unit of the parameter, per degree for angles); `None` where
    /// the case has no such parameter, does not diverge or its root has no derivative.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub sensitivities: BTreeMap<String, Option<f64>>,
    /// Why the sensitivities are missing, if they are (a repeated root).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity_note: Option<String>,
    /// Why the case failed, if it did.
    pub error: Option<String>,
}

/// A crossing of a flutter branch (`g` from negative to positive).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FlutterCrossing {
    /// `flutter` (an oscillatory root) or `divergence` (a real root).
    pub kind: String,
    /// The branch: 1-based natural mode it starts from.
    pub mode: usize,
    /// Velocity in the study's speed unit.
    pub speed: f64,
    /// Velocity in ft/s.
    pub speed_fts: f64,
    /// Frequency (Hz; 0 for divergence).
    pub frequency_hz: f64,
    /// Reduced frequency `omega c_ref / (2 V)`.
    pub k: f64,
    /// Dynamic pressure (model pressure unit).
    pub dynamic_pressure: f64,
}

/// One branch of the V-g-f diagram.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FlutterBranch {
    /// 1-based natural mode it starts from.
    pub mode: usize,
    /// Velocity of each row (study speed unit).
    pub speed: Vec<f64>,
    /// Damping `g` of each row.
    pub damping: Vec<f64>,
    /// Frequency of each row (Hz).
    pub frequency_hz: Vec<f64>,
}

/// The flutter mode at the crossing on the structure's grids: the complex translation
/// `u = re + i im` (largest |u| = 1), drawn at phase `phi` as `re cos phi - im sin phi`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterShape {
    /// Grids: id, undeformed position, `t` = the real part of the translation.
    pub grids: Vec<GridShape>,
    /// Imaginary part of each grid's translation, grid order.
    pub imag: Vec<[f64; 3]>,
    /// The structure's elements, for drawing.
    pub elements: Vec<ElementShape>,
    /// Box force points (basic), box order.
    pub box_points: Vec<[f64; 3]>,
    /// Box corners (basic), box order.
    pub box_corners: Vec<[[f64; 3]; 4]>,
}

/// The flutter analysis of one case (`[output] flutter = true`, the study's `[flutter]`).
/// Serialises (results.json) every field but [`Self::shape`] and [`Self::stored`], and the
/// branches only where stored.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFlutter {
    /// `PK`, `PKNL`, `K` or `KE`.
    pub method: String,
    /// The unsteady aero model.
    pub aero: String,
    /// Mach number.
    pub mach: f64,
    /// Density (model mass / length³).
    pub density: f64,
    /// Reference chord of `k` (model length).
    pub ref_chord: f64,
    /// Natural frequencies of the modal basis (Hz).
    pub natural_hz: Vec<f64>,
    /// The lowest flutter crossing, if any.
    pub flutter: Option<FlutterCrossing>,
    /// The lowest divergence crossing of the modal basis (the unsteady model at k = 0), if
    /// any: compare with the case's own divergence root (`q`), which uses the case's steady
    /// model on the whole structure.
    pub divergence: Option<FlutterCrossing>,
    /// Every crossing, lowest velocity first.
    pub crossings: Vec<FlutterCrossing>,
    /// The V-g-f branches; serialised into results.json only with `[output] modes = true`
    /// (the recordings always carry them).
    pub branches: Vec<FlutterBranch>,
    /// What the analysis noticed (extrapolation in k, unconverged roots).
    pub notes: Vec<String>,
    /// The flutter mode at the lowest flutter crossing (recordings only; not serialised).
    pub shape: Option<FlutterShape>,
    /// Whether results.json stores the branches (`[output] modes = true`).
    pub stored: bool,
}

impl Serialize for CaseFlutter {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct View<'a> {
            method: &'a str,
            aero: &'a str,
            mach: f64,
            density: f64,
            ref_chord: f64,
            natural_hz: &'a [f64],
            flutter: &'a Option<FlutterCrossing>,
            divergence: &'a Option<FlutterCrossing>,
            crossings: &'a [FlutterCrossing],
            #[serde(skip_serializing_if = "Option::is_none")]
            branches: Option<&'a [FlutterBranch]>,
            notes: &'a [String],
        }
        View {
            method: &self.method,
            aero: &self.aero,
            mach: self.mach,
            density: self.density,
            ref_chord: self.ref_chord,
            natural_hz: &self.natural_hz,
            flutter: &self.flutter,
            divergence: &self.divergence,
            crossings: &self.crossings,
            branches: self.stored.then_some(&self.branches[..]),
            notes: &self.notes,
        }
        .serialize(s)
    }
}

/// Whether a claim of the thesis holds in this run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The run's numbers bear the claim out.
    Holds,
    /// The run's numbers contradict the claim.
    DoesNotHold,
    /// The run lacks the cases that would decide it.
    NotEvaluated,
}

/// One thesis claim (`shared/BANNERMAN.md`) checked against a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimResult {
    /// A short identifier, e.g. `rises_to_maximum`.
    pub id: String,
    /// The claim as the thesis states it.
    pub claim: String,
    /// Holds, does not hold, or not evaluated.
    pub verdict: Verdict,
    /// The numbers that decide it, as readable text (one line per deciding fact).
    pub evidence: Vec<String>,
}

/// The end of a study run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudySummary {
    /// The study.
    pub info: StudyInfo,
    /// The results of the finished cases, in case order (fewer than `info.n_cases` when
    /// cancelled).
    pub results: Vec<CaseResult>,
    /// The thesis claims evaluated on the results (empty when the study is not the thesis'
    /// kind of study).
    pub claims: Vec<ClaimResult>,
    /// Whether the run was cancelled (Ctrl-C) before every case ran.
    pub cancelled: bool,
    /// Wall-clock time of the cases (s); not part of any pinned output.
    pub elapsed_s: f64,
}

/// What a study run reports to its observers.
#[derive(Debug, Clone, Copy)]
pub enum Event<'a> {
    /// Before the first case.
    StudyStarted(&'a StudyInfo),
    /// A case finished (successfully or with `error` set). Cases finish in any order when
    /// they run in parallel; `index` places them. `ratio` is not yet filled here.
    CaseFinished(&'a CaseResult),
    /// After the last case (or after cancellation): every finished case, in order, with
    /// ratios filled and claims evaluated.
    StudyFinished(&'a StudySummary),
    /// Informational text.
    Log(&'a str),
    /// Something the user should look at (the run continues).
    Warning(&'a str),
}

/// A sink for study events. Every method has a default, so an observer implements only what
/// it needs; `()` observes nothing.
pub trait Observer: Send {
    /// Receive one event.
    fn event(&mut self, e: &Event<'_>) {
        let _ = e;
    }
}

impl Observer for () {}

impl<O: Observer + ?Sized> Observer for Box<O> {
    fn event(&mut self, e: &Event<'_>) {
        (**self).event(e)
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn event(&mut self, e: &Event<'_>) {
        (**self).event(e)
    }
}

/// Several observers, each receiving every event in the order they were added.
#[derive(Default)]
pub struct Fanout {
    observers: Vec<Box<dyn Observer>>,
}

impl Fanout {
    /// No observers.
    pub fn new() -> Fanout {
        Fanout::default()
    }

    /// Add an observer.
    pub fn push(&mut self, o: impl Observer + 'static) {
        self.observers.push(Box::new(o));
    }

    /// Add an observer (builder form).
    pub fn with(mut self, o: impl Observer + 'static) -> Fanout {
        self.push(o);
        self
    }

    /// Number of observers.
    pub fn len(&self) -> usize {
        self.observers.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.observers.is_empty()
    }
}

impl Observer for Fanout {
    fn event(&mut self, e: &Event<'_>) {
        for o in &mut self.observers {
            o.event(e);
        }
    }
}

impl std::fmt::Debug for Fanout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Fanout({} observers)", self.observers.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Count(std::sync::Arc<std::sync::atomic::AtomicUsize>);
    impl Observer for Count {
        fn event(&mut self, _e: &Event<'_>) {
            self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    }

    #[test]
    fn fanout_reaches_every_observer() {
        let n = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
        let mut f = Fanout::new().with(Count(n.clone())).with(Count(n.clone())).with(());
        f.event(&Event::Log("hello"));
        assert_eq!(n.load(std::sync::atomic::Ordering::Relaxed), 2);
        assert_eq!(f.len(), 3);
    }
}
