//! The `[flutter]` table of a study file: flutter of every case on the natural modes of its
//! structure (with `[output] flutter = true`).
//!
//! ```toml
//! [output]
//! flutter = true
//! [flutter]
//! velocities = { from = 100, to = 3000, step = 50 }  # required (speed_unit of [flight])
//! aero = "doublet-lattice"     # the unsteady aerodynamics (default); its [aero_settings] apply
//! mach = 0.0                   # default: the case's Mach number
//! density = 0.002377           # default: [flight] density (density_unit)
//! method = "pk"                # pk (default), pknl, k, ke
//! modes = 8                    # lowest natural modes in the basis (default 8)
//! k = [0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0]  # reduced frequencies of the Q_hh table
//! interpolation = "linear"     # linear (default) or spline (Nastran's IMETH L / S)
//! exact_k = false              # true: the aerodynamics at every iteration's k (no table)
//! ref_chord = 50.0             # k = omega c / (2 V); default: lattice area / span
//! damping = 0.0                # structural damping g of every mode (default 0)
//! eps = 1e-3                   # PK convergence on k (FLUTTER EPS)
//! boxes = [2, 8]               # the flutter lattice: strips per bay, boxes across the chord,
//!                              # on the thesis lattice's outline (default: the case's own
//!                              # lattice and spline)
//! box_spline = "plate"         # the flutter lattice's spline (with boxes): plate (default on
//!                              # the generated wing), surface (default on a deck's structure)
//! ```
//! `box_spline`: **plate** is Nastran's SPLINE1 (the infinite plate spline) through the upper
//! spar-cap grids of every span row of the generated wing (a deck's structure has its own grid
//! numbering: there the default is the surface spline, and plate is refused), as a practitioner splines a box wing to its hard points;
//! NASTRAN-95 runs the same (tests/data/flutter/thesis_n95.json). **surface** projects each box
//! point onto the skin elements' shape functions: exact for the skins' own deformation, so on
//! a refined wing it also carries the local bending of thin skin panels into the lattice, and
//! boxes ahead of the front spar and behind the rear one extrapolate one small element's shape
//! functions (on the thesis wing refined 4 x 4 per bay it put the divergence of the 8-mode basis
//! at 214 ft/s where the whole structure's static root is 448 ft/s).
//!
//! The thesis lattice (one strip per bay, two boxes across the chord) is far too coarse for
//! unsteady flow: a box should be shorter than about 0.08 V / f (Nastran's guideline), so a
//! study of the thesis wing's flutter gives `boxes`.
//! For the K methods (`k`, `ke`) the V-g rows are the positive entries of `k` (the velocities
//! follow from each root's frequency) and `velocities` only bounds the crossings reported.

use crate::file::{KG_M3_PER_SLUG_FT3, density_unit_slugft3, speed_unit_fts, unit_system};
use crate::values::{Located, located, numbers};
use serde::Deserialize;
use toml::{Spanned, Value};
use wingdiv_core::aerodata::FlutterMethod;
use wingdiv_core::error::ErrorClass;

/// `[flutter]`, as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlutterTable {
    /// Velocities (speed unit of `[flight]`).
    pub velocities: Option<Spanned<Value>>,
    /// Unsteady aero model (registry name).
    pub aero: Option<Spanned<String>>,
    /// Mach number (default: the case's).
    pub mach: Option<Spanned<f64>>,
    /// Density (density unit of `[flight]`; default: `[flight] density`).
    pub density: Option<Spanned<f64>>,
    /// `pk`, `pknl`, `k` or `ke`.
    pub method: Option<Spanned<String>>,
    /// Modes in the basis.
    pub modes: Option<Spanned<i64>>,
    /// Reduced frequencies of the `Q_hh` table.
    pub k: Option<Spanned<Value>>,
    /// `linear` or `spline`.
    pub interpolation: Option<Spanned<String>>,
    /// Evaluate the aerodynamics at every iteration's k.
    pub exact_k: Option<bool>,
    /// Reference chord (model length unit).
    pub ref_chord: Option<Spanned<f64>>,
    /// Structural damping g of every mode.
    pub damping: Option<Spanned<f64>>,
    /// PK convergence on k.
    pub eps: Option<Spanned<f64>>,
    /// The flutter lattice: strips per bay, boxes across the chord.
    pub boxes: Option<Spanned<Vec<i64>>>,
    /// The flutter lattice's spline: `plate` or `surface`.
    pub box_spline: Option<Spanned<String>>,
}

/// The spline of the refined flutter lattice (`[flutter] box_spline`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxSpline {
    /// The infinite plate spline (SPLINE1) through the upper spar-cap grids of every span row.
    Plate,
    /// The surface spline: each box point on the skin elements' shape functions.
    Surface,
}

/// The reduced frequencies of the `Q_hh` table when the study gives none: k = 0 (the steady
/// limit, where divergence is decided) and a spread to 1.2 that covers wings from the thesis'
/// (k of a few tenths at flutter) to stiff tails.
pub const DEFAULT_K: &[f64] = &[0.0, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.2];

/// The flutter request of a study, checked, in model units.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFlutter {
    /// Unsteady aero model by registry name.
    pub aero: String,
    /// Mach number (`None`: the case's).
    pub mach: Option<f64>,
    /// Density, model units (mass / length^3).
    pub density: f64,
    /// Velocities, model units (length / s), ascending.
    pub velocities: Vec<f64>,
    /// Method.
    pub method: FlutterMethod,
    /// Modes in the basis.
    pub modes: usize,
    /// Reduced frequencies of the table (ascending).
    pub k: Vec<f64>,
    /// Nastran's surface spline in k (IMETH S) instead of linear.
    pub spline: bool,
    /// Aerodynamics at every iteration's k.
    pub exact_k: bool,
    /// Reference chord (`None`: lattice area / span).
    pub ref_chord: Option<f64>,
    /// Structural damping g of every mode.
    pub damping: f64,
    /// PK convergence on k.
    pub eps: f64,
    /// Model velocity units per study speed unit.
    pub velocity_per_speed: f64,
    /// The flutter lattice (strips per bay, chordwise boxes) on the thesis outline; `None`:
    /// the case's lattice and spline.
    pub boxes: Option<(u32, u32)>,
    /// The flutter lattice's spline (with `boxes`); `None`: the plate spline on the generated
    /// wing, the surface spline on a deck's structure (whose grids are not the generator's).
    pub box_spline: Option<BoxSpline>,
}

impl StudyFlutter {
    /// Check `[flutter]` against the flight table's units; `None` table: `[output] flutter`
    /// without a table is an error at `flag_at`.
    pub fn parse(
        t: Option<&FlutterTable>,
        flight: &crate::file::FlightTable,
        flag_at: usize,
        problems: &mut Vec<Located>,
    ) -> Option<StudyFlutter> {
        let Some(t) = t else {
            problems.push(located(
                flag_at,
                ErrorClass::Missing,
                "flutter = true needs a [flutter] table with at least velocities = { from = .., to = .., step = .. }",
            ));
            return None;
        };
        let n0 = problems.len();
        let (_, m_per_len, pa) = unit_system(flight.units.get_ref()).unwrap_or(("psi", 0.0254, 6894.757293168361));
        let fts = speed_unit_fts(flight.speed_unit.get_ref()).unwrap_or(1.0);
        // model velocity per speed unit: speed -> ft/s -> m/s -> model lengths/s
        let velocity_per_speed = fts * 0.3048 / m_per_len;
        // model density per kg/m^3: the model's density unit is pressure / velocity^2
        let kgm3_per_model = pa / (m_per_len * m_per_len);
        let slug = density_unit_slugft3(flight.density_unit.get_ref()).unwrap_or(1.0);
        let density_in_unit = t.density.as_ref().map_or(*flight.density.get_ref(), |d| *d.get_ref());
        if let Some(d) = &t.density
            && !(d.get_ref().is_finite() && *d.get_ref() > 0.0)
        {
            problems.push(located(
                d.span().start,
                crate::values::value_class(*d.get_ref()),
                format!("[flutter] density = {}: expected a positive number", d.get_ref()),
            ));
        }
        let density = density_in_unit * slug * KG_M3_PER_SLUG_FT3 / kgm3_per_model;
        let velocities = match &t.velocities {
            None => {
                problems.push(located(
                    flag_at,
                    ErrorClass::Missing,
                    "[flutter] needs velocities (in the [flight] speed_unit), e.g. velocities = { from = 100, to = \
                     3000, step = 50 }",
                ));
                Vec::new()
            }
            Some(v) => match numbers("[flutter] velocities", v) {
                Err(e) => {
                    problems.push(e);
                    Vec::new()
                }
                Ok(mut list) => {
                    if list.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                        problems.push(located(
                            v.span().start,
                            ErrorClass::Range,
                            "[flutter] velocities: every velocity must be > 0",
                        ));
                    }
                    list.sort_by(f64::total_cmp);
                    list.dedup();
                    list.iter().map(|x| x * velocity_per_speed).collect()
                }
            },
        };
        let aero = t
            .aero
            .as_ref()
            .map_or("doublet-lattice".to_string(), |a| a.get_ref().clone());
        if let Some(a) = &t.aero
            && !wingdiv_aero::registry::names().contains(&a.get_ref().as_str())
        {
            problems.push(located(
                a.span().start,
                ErrorClass::Reference,
                format!(
                    "[flutter] aero = \"{}\": no such aero model; expected one of {}",
                    a.get_ref(),
                    wingdiv_aero::registry::names().join(", ")
                ),
            ));
        }
        let method = match &t.method {
            None => FlutterMethod::Pk,
            Some(m) => match m.get_ref().to_ascii_lowercase().as_str() {
                "pk" => FlutterMethod::Pk,
                "pknl" => FlutterMethod::Pknl,
                "k" => FlutterMethod::K,
                "ke" => FlutterMethod::Ke,
                o => {
                    problems.push(located(
                        m.span().start,
                        ErrorClass::Range,
                        format!("[flutter] method = \"{o}\": expected pk, pknl, k or ke"),
                    ));
                    FlutterMethod::Pk
                }
            },
        };
        let modes = match &t.modes {
            None => 8,
            Some(m) if (1..=200).contains(m.get_ref()) => *m.get_ref() as usize,
            Some(m) => {
                problems.push(located(
                    m.span().start,
                    ErrorClass::Range,
                    format!("[flutter] modes = {}: expected 1 to 200", m.get_ref()),
                ));
                8
            }
        };
        let mut k = match &t.k {
            None => DEFAULT_K.to_vec(),
            Some(v) => match numbers("[flutter] k", v) {
                Err(e) => {
                    problems.push(e);
                    Vec::new()
                }
                Ok(list) => {
                    if list.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                        problems.push(located(
                            v.span().start,
                            ErrorClass::Range,
                            "[flutter] k: reduced frequencies must be >= 0",
                        ));
                    }
                    list
                }
            },
        };
        k.sort_by(f64::total_cmp);
        k.dedup();
        let spline = match &t.interpolation {
            None => false,
            Some(s) => match s.get_ref().as_str() {
                "linear" => false,
                "spline" => true,
                o => {
                    problems.push(located(
                        s.span().start,
                        ErrorClass::Range,
                        format!("[flutter] interpolation = \"{o}\": expected linear or spline"),
                    ));
                    false
                }
            },
        };
        let exact_k = t.exact_k.unwrap_or(false);
        let positive_k = k.iter().filter(|x| **x > 0.0).count();
        if !exact_k && problems.len() == n0 && (k.len() < 2 || positive_k == 0) {
            let at = t.k.as_ref().map_or(flag_at, |v| v.span().start);
            problems.push(located(
                at,
                ErrorClass::Range,
                format!(
                    "[flutter] k: {} reduced frequencies ({} > 0); the Q_hh table needs at least two, one of them \
                     > 0{}",
                    k.len(),
                    positive_k,
                    if spline { " (the spline uses only k > 0)" } else { "" }
                ),
            ));
        }
        if method.is_k() && positive_k == 0 && problems.len() == n0 {
            problems.push(located(
                t.k.as_ref().map_or(flag_at, |v| v.span().start),
                ErrorClass::Range,
                "[flutter] method k/ke sweeps the positive entries of k: give some",
            ));
        }
        let positive = |name: &str, v: &Option<Spanned<f64>>, problems: &mut Vec<Located>| -> Option<f64> {
            let v = v.as_ref()?;
            let x = *v.get_ref();
            if !(x.is_finite() && x > 0.0) {
                problems.push(located(
                    v.span().start,
                    crate::values::value_class(x),
                    format!("[flutter] {name} = {x}: expected a positive number"),
                ));
            }
            Some(x)
        };
        let ref_chord = positive("ref_chord", &t.ref_chord, problems);
        let eps = positive("eps", &t.eps, problems).unwrap_or(1e-3);
        let damping = t.damping.as_ref().map_or(0.0, |d| *d.get_ref());
        if let Some(d) = &t.damping
            && !(d.get_ref().is_finite() && (0.0..1.0).contains(d.get_ref()))
        {
            problems.push(located(
                d.span().start,
                ErrorClass::Range,
                format!("[flutter] damping = {}: expected 0 <= g < 1", d.get_ref()),
            ));
        }
        let mach = t.mach.as_ref().map(|m| *m.get_ref());
        if let Some(m) = &t.mach
            && !(m.get_ref().is_finite() && (0.0..1.0).contains(m.get_ref()))
        {
            problems.push(located(
                m.span().start,
                ErrorClass::Range,
                format!(
                    "[flutter] mach = {}: expected 0 <= M < 1 (subsonic doublet lattice)",
                    m.get_ref()
                ),
            ));
        }
        let boxes = match &t.boxes {
            None => None,
            Some(b) => match b.get_ref()[..] {
                [ns, nc] if (1..=50).contains(&ns) && (1..=50).contains(&nc) => Some((ns as u32, nc as u32)),
                _ => {
                    problems.push(located(
                        b.span().start,
                        ErrorClass::Range,
                        format!(
                            "[flutter] boxes = {:?}: expected [strips per bay, boxes across the chord], each 1 to 50",
                            b.get_ref()
                        ),
                    ));
                    None
                }
            },
        };
        let box_spline = match &t.box_spline {
            None => None,
            Some(b) => {
                let kind = match b.get_ref().as_str() {
                    "plate" => BoxSpline::Plate,
                    "surface" => BoxSpline::Surface,
                    o => {
                        problems.push(located(
                            b.span().start,
                            ErrorClass::Range,
                            format!("[flutter] box_spline = \"{o}\": expected plate or surface"),
                        ));
                        BoxSpline::Plate
                    }
                };
                if t.boxes.is_none() {
                    problems.push(located(
                        b.span().start,
                        ErrorClass::Missing,
                        "[flutter] box_spline is the spline of the refined flutter lattice: give boxes = [strips per \
                         bay, boxes across the chord] (without boxes the case's own lattice and spline apply)",
                    ));
                }
                Some(kind)
            }
        };
        (problems.len() == n0).then_some(StudyFlutter {
            boxes,
            box_spline,
            aero,
            mach,
            density,
            velocities,
            method,
            modes,
            k,
            spline,
            exact_k,
            ref_chord,
            damping,
            eps,
            velocity_per_speed,
        })
    }

    /// Text for the study fingerprint.
    pub fn fingerprint_text(&self) -> String {
        format!("{self:?}")
    }
}
