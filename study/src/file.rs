//! The study file (TOML). Every table rejects unknown keys; every error names its line.
//!
//! ```toml
//! name = "thesis"                       # optional, default: the file's stem
//!
//! [model]                               # one model source
//! source = "thesis"                     # "thesis" (generator), "deck" or "stick"
//! [model.thesis]                        # generator dimensions (all optional, BANNERMAN.md)
//! n_bays = 6                            # span_in, box_width_in, depth_in, t_skin_al_in,
//!                                       # t_ply_in, t_spar_web_in, t_rib_web_in, a_spar_cap_in2,
//!                                       # a_rib_cap_in2, e_al_psi, nu_al, q_ply_psi = [Q11, Q12, Q22, Q66]
//! [model.deck]                          # source = "deck": the structure of a Nastran deck
//! path = "wing.bdf"                     # relative to the study file
//! spc = 1                               # SPC set (default: the deck's first subcase)
//! [model.stick]                         # source = "stick": a CBEAMX beam (see stick.rs)
//! span_in = 180.0                       # chord_in, ei_lbin2, gj_lbin2, k_lbin2, ea_fraction,
//!                                       # ac_fraction, n_elements
//!
//! [flight]
//! density = 0.002377                    # > 0, in density_unit
//! density_unit = "slug/ft3"             # or "kg/m3"
//! units = "in-lbf-s"                    # model units: in-lbf-s, ft-lbf-s, m-N-s, mm-N-s
//! speed_unit = "ft/s"                   # ft/s, m/s, in/s, kn, km/h
//!
//! [output]
//! dir = "wingdiv-out"                   # relative to the working directory
//! sinks = ["tables", "plots", "report"] # also "mcap", "rerun"
//! modes = false                         # store each divergence mode
//! natural_modes = 0                     # lowest natural modes per structure, for recordings
//! roots = 6                             # lowest roots kept per case
//! export_bdf = false                    # write every case as a deck into dir/bdf
//! sensitivities = []                    # e.g. ["fiber_deg", "ply3_deg"]: dq_psi_d_<name>
//!                                       # (psi per degree) by the adjoint (crate::sensitivity);
//!                                       # with flutter also dflutter_speed_d_<name> (speed
//!                                       # unit per degree) and dflutter_hz_d_<name> (Hz per
//!                                       # degree) of the lowest flutter crossing
//! flutter = false                       # flutter of every case: see the [flutter] table
//!                                       # (crate::flutter_file) and results.csv's
//!                                       # flutter_speed, flutter_speed_fts, flutter_hz
//!
//! [aero_settings]                       # settings per aero model (see `wingdiv plugins`)
//! thesis-lattice = { aligned_limit = true }
//!
//! [[cases]]                             # a group of cases; groups run one after another
//! combine = "factorial"                 # or "zip" (equal-length lists, scalars repeat)
//! layup = ["case1", "case2"]            # aluminum, case1, case2, plies
//! plies = ["theta", "theta", 90, 45, -45] # for layup = "plies" (or a list of ply lists)
//! sweep_deg = [0, 15, 25, 35, 45]       # number, list, or { from, to, step }
//! fiber_deg = { from = 0, to = 50, step = 5 }
//! skin_element = "cquad2"               # cquad2, cquad4
//! aero = "thesis-lattice"               # any registered model
//! spline = "indirect"                   # indirect, direct, surface
//! symmetry = "none"                     # none, sym, anti
//! mach = 0.0
//! params = { t_spar_web_in = [0.05, 0.06] }  # sweeps over any [model.*] number
//! flutter = true                        # with [output] flutter: false keeps the group's
//!                                       # cases to divergence (empty flutter columns)
//! ```

use crate::values::{Located, located, names, numbers};
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::{Spanned, Value};
use wingdiv_core::error::ErrorClass;

/// The whole file, as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Study name.
    pub name: Option<String>,
    /// One line on what the study is.
    pub description: Option<String>,
    /// The model source.
    pub model: ModelTable,
    /// Flight condition and units.
    #[serde(default)]
    pub flight: FlightTable,
    /// Outputs.
    #[serde(default)]
    pub output: OutputTable,
    /// Settings per aero model name.
    #[serde(default)]
    pub aero_settings: BTreeMap<String, Spanned<Value>>,
    /// Flutter of every case (with `[output] flutter = true`; see [`crate::flutter_file`]).
    pub flutter: Option<Spanned<crate::flutter_file::FlutterTable>>,
    /// The layup optimisation of `wingdiv optimize` (see [`crate::optimize`]).
    pub optimize: Option<Spanned<crate::optimize::OptimizeTable>>,
    /// Case groups.
    pub cases: Vec<Spanned<CaseGroup>>,
}

/// `[model]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelTable {
    /// `thesis`, `deck` or `stick`.
    pub source: Spanned<String>,
    /// Generator dimensions (source = thesis; also the lattice of a deck source).
    pub thesis: Option<Spanned<toml::Table>>,
    /// Deck source.
    pub deck: Option<Spanned<DeckTable>>,
    /// Stick-wing source.
    pub stick: Option<Spanned<toml::Table>>,
}

/// `[model.deck]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeckTable {
    /// Path of the deck, relative to the study file.
    pub path: String,
    /// SPC set (default: the deck's first subcase's).
    pub spc: Option<u32>,
}

/// `[flight]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightTable {
    /// Air density, in `density_unit`.
    pub density: Spanned<f64>,
    /// `slug/ft3` or `kg/m3`.
    pub density_unit: Spanned<String>,
    /// The model's units.
    pub units: Spanned<String>,
    /// Speed unit of the reported speed.
    pub speed_unit: Spanned<String>,
}

impl Default for FlightTable {
    fn default() -> Self {
        FlightTable {
            density: Spanned::new(0..0, 0.002377),
            density_unit: Spanned::new(0..0, "slug/ft3".into()),
            units: Spanned::new(0..0, "in-lbf-s".into()),
            speed_unit: Spanned::new(0..0, "ft/s".into()),
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputTable {
    /// Output directory.
    pub dir: String,
    /// Sinks by name.
    pub sinks: Spanned<Vec<String>>,
    /// Store each divergence mode.
    pub modes: bool,
    /// Lowest natural (vibration) modes per distinct structure, for the recordings (0: none).
    pub natural_modes: Spanned<i64>,
    /// Lowest roots kept per case.
    pub roots: Spanned<i64>,
    /// Write every case as a deck.
    pub export_bdf: bool,
    /// Solve the flutter of every case (the `[flutter]` table).
    pub flutter: Spanned<bool>,
    /// Parameters whose divergence sensitivities `dq_psi_d_<name>` are reported.
    pub sensitivities: Spanned<Vec<String>>,
}

impl Default for OutputTable {
    fn default() -> Self {
        OutputTable {
            dir: "wingdiv-out".into(),
            sinks: Spanned::new(0..0, vec!["tables".into(), "plots".into(), "report".into()]),
            modes: false,
            natural_modes: Spanned::new(0..0, 0),
            roots: Spanned::new(0..0, 6),
            export_bdf: false,
            flutter: Spanned::new(0..0, false),
            sensitivities: Spanned::new(0..0, Vec::new()),
        }
    }
}

/// One `[[cases]]` group, as written (values checked in [`crate::expand`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseGroup {
    /// `factorial` (default) or `zip`.
    pub combine: Option<Spanned<String>>,
    /// Layups.
    pub layup: Option<Spanned<Value>>,
    /// Ply lists (layup = plies).
    pub plies: Option<Spanned<Value>>,
    /// Forward sweeps (deg).
    pub sweep_deg: Option<Spanned<Value>>,
    /// Fiber angles (deg).
    pub fiber_deg: Option<Spanned<Value>>,
    /// Skin elements.
    pub skin_element: Option<Spanned<Value>>,
    /// Aero model names.
    pub aero: Option<Spanned<Value>>,
    /// Splines.
    pub spline: Option<Spanned<Value>>,
    /// Symmetries.
    pub symmetry: Option<Spanned<Value>>,
    /// Mach numbers.
    pub mach: Option<Spanned<Value>>,
    /// Whether the group's cases solve flutter when the study asks for it (`[output] flutter =
    /// true`; default true): `flutter = false` keeps a group to divergence.
    pub flutter: Option<Spanned<bool>>,
    /// Sweeps over model parameters by name.
    #[serde(default)]
    pub params: BTreeMap<String, Spanned<Value>>,
}

/// Sinks a study file may name.
pub const SINKS: &[&str] = &["tables", "plots", "report", "mcap", "rerun"];

/// A unit system: its name, metres per length unit, pascals per pressure unit.
pub fn unit_system(name: &str) -> Option<(&'static str, f64, f64)> {
    match name {
        "in-lbf-s" => Some(("psi", 0.0254, 6894.757293168361)),
        "ft-lbf-s" => Some(("lbf/ft2", 0.3048, 47.88025898033584)),
        "m-N-s" => Some(("Pa", 1.0, 1.0)),
        "mm-N-s" => Some(("MPa", 0.001, 1e6)),
        _ => None,
    }
}

/// Feet per second per speed unit.
pub fn speed_unit_fts(name: &str) -> Option<f64> {
    match name {
        "ft/s" => Some(1.0),
        "m/s" => Some(1.0 / 0.3048),
        "in/s" => Some(1.0 / 12.0),
        "kn" => Some(1852.0 / 3600.0 / 0.3048),
        "km/h" => Some(1000.0 / 3600.0 / 0.3048),
        _ => None,
    }
}

/// kg/m³ in one slug/ft³.
pub const KG_M3_PER_SLUG_FT3: f64 = 515.378818;

/// Slug/ft³ per density unit.
pub fn density_unit_slugft3(name: &str) -> Option<f64> {
    match name {
        "slug/ft3" => Some(1.0),
        "kg/m3" => Some(1.0 / KG_M3_PER_SLUG_FT3),
        _ => None,
    }
}

impl FlightTable {
    /// Every impossible value.
    pub fn problems(&self) -> Vec<Located> {
        let mut v = Vec::new();
        let d = *self.density.get_ref();
        if !(d.is_finite() && d > 0.0) {
            v.push(located(
                self.density.span().start,
                crate::values::value_class(d),
                format!("density = {d}: expected a positive number (sea level: 0.002377 slug/ft3, 1.225 kg/m3)"),
            ));
        }
        if density_unit_slugft3(self.density_unit.get_ref()).is_none() {
            v.push(located(
                self.density_unit.span().start,
                ErrorClass::Range,
                format!(
                    "density_unit = \"{}\": expected slug/ft3 or kg/m3",
                    self.density_unit.get_ref()
                ),
            ));
        }
        if unit_system(self.units.get_ref()).is_none() {
            v.push(located(
                self.units.span().start,
                ErrorClass::Range,
                format!(
                    "units = \"{}\": expected in-lbf-s, ft-lbf-s, m-N-s or mm-N-s",
                    self.units.get_ref()
                ),
            ));
        }
        if speed_unit_fts(self.speed_unit.get_ref()).is_none() {
            v.push(located(
                self.speed_unit.span().start,
                ErrorClass::Range,
                format!(
                    "speed_unit = \"{}\": expected ft/s, m/s, in/s, kn or km/h",
                    self.speed_unit.get_ref()
                ),
            ));
        }
        v
    }
}

impl OutputTable {
    /// Every impossible value.
    pub fn problems(&self) -> Vec<Located> {
        let mut v = Vec::new();
        for s in self.sinks.get_ref() {
            if !SINKS.contains(&s.as_str()) {
                v.push(located(
                    self.sinks.span().start,
                    ErrorClass::Range,
                    format!("sinks: '{s}' is not known; expected some of {}", SINKS.join(", ")),
                ));
            }
        }
        if *self.roots.get_ref() < 1 {
            v.push(located(
                self.roots.span().start,
                ErrorClass::Range,
                format!("roots = {}: expected at least 1", self.roots.get_ref()),
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for n in self.sensitivities.get_ref() {
            if crate::sensitivity::Param::parse(n).is_none() {
                v.push(located(
                    self.sensitivities.span().start,
                    ErrorClass::Range,
                    format!(
                        "sensitivities: '{n}' is not a parameter wingdiv differentiates; expected fiber_deg, ply<k>_deg \
                         (k = 1, 2, ...: one ply's angle), fiber_deg_r<j>_of_<n> (region j of n) or a member size: {}",
                        crate::sensitivity::DIMENSIONS.join(", ")
                    ),
                ));
            } else if !seen.insert(n.as_str()) {
                v.push(located(
                    self.sensitivities.span().start,
                    ErrorClass::Range,
                    format!("sensitivities: '{n}' is listed twice"),
                ));
            }
        }
        if !(0..=100).contains(self.natural_modes.get_ref()) {
            v.push(located(
                self.natural_modes.span().start,
                ErrorClass::Range,
                format!(
                    "natural_modes = {}: expected 0 (none) to 100",
                    self.natural_modes.get_ref()
                ),
            ));
        }
        v
    }
}

/// Helpers to read swept keys of a group.
pub(crate) fn opt_numbers(key: &str, v: &Option<Spanned<Value>>, default: f64) -> Result<Vec<f64>, Located> {
    v.as_ref().map_or(Ok(vec![default]), |v| numbers(key, v))
}

pub(crate) fn opt_names(
    key: &str,
    v: &Option<Spanned<Value>>,
    allowed: &[&str],
    default: &str,
) -> Result<Vec<String>, Located> {
    // An aero model is a registered name (a reference); every other key takes a keyword.
    let unknown = if key == "aero" {
        ErrorClass::Reference
    } else {
        ErrorClass::Range
    };
    v.as_ref()
        .map_or(Ok(vec![default.to_string()]), |v| names(key, v, allowed, unknown))
}
