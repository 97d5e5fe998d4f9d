//! The flutter end-to-end case (issue 16's speed target): a 100,000-DOF wing box with 2,000
//! doublet-lattice boxes, 20 modes, 8 reduced frequencies and 50 velocities, from the study
//! text to the flutter speed, through the study's own flutter path (`case_flutter`).
//!
//! ```text
//!   wing      the thesis wing refined r x r per bay (r = 40: 118,572 DOFs), aluminum CQUAD4,
//!             30 deg forward sweep, the generator's mass model (0.100 lb/in^3)
//!   lattice   the thesis outline, 10 strips per bay x 34 chordwise boxes = 2,040 boxes, on
//!             the plate spline through the upper spar-cap grids
//!   flutter   PK at sea level, M 0, the 20 lowest natural modes (lumped mass), Q_hh at
//!             8 reduced frequencies, 50 velocities 100 .. 2,550 ft/s, crossings root-found
//!   stages    input (the study text read), structure (generation, assembly, AUTOSPC,
//!             factorisation), modes (shift-invert Lanczos), spline (flutter lattice and
//!             plate spline), gaf (Q_hh at every k), pk (the sweep and crossings)
//! ```

use super::rows::{FlutterRow, StageTime};
use super::{Stages, peak_mib, reset_peak, threads, usage};
use crate::Study;
use crate::jobs::JobError;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;
use wingdiv_aero::spline::SplineMatrix;
use wingdiv_core::{SolveOptions, Structure};

/// The size of the flutter case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterSize {
    /// Refinement r of the wing box (span_subdiv = chord_subdiv = r).
    pub level: u32,
    /// Strips per thesis bay of the flutter lattice.
    pub per_bay: u32,
    /// Chordwise boxes.
    pub chord: u32,
    /// Natural modes.
    pub modes: usize,
}

impl FlutterSize {
    /// The issue's size: r = 40 (118,572 DOFs), 6 x 10 x 34 = 2,040 boxes, 20 modes.
    pub const TARGET: FlutterSize = FlutterSize {
        level: 40,
        per_bay: 10,
        chord: 34,
        modes: 20,
    };
    /// A small size for `--quick` and the tests: r = 4, 6 x 2 x 8 = 96 boxes, 8 modes.
    pub const QUICK: FlutterSize = FlutterSize {
        level: 4,
        per_bay: 2,
        chord: 8,
        modes: 8,
    };
}

/// The reduced frequencies of the Q_hh table (8, on c_ref / 2).
pub const K_VALUES: [f64; 8] = [0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2];

/// The study text of a size: one aluminum case with its `[flutter]` table.
pub fn study_text(z: &FlutterSize) -> String {
    let k: Vec<String> = K_VALUES.iter().map(|k| format!("{k:?}")).collect();
    format!(
        r#"name = "bench-flutter"
[model]
source = "thesis"
[model.thesis]
span_subdiv = {r}
chord_subdiv = {r}
[flight]
density = 0.002377
density_unit = "slug/ft3"
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
sinks = ["tables"]
flutter = true
[flutter]
velocities = {{ from = 100, to = 2550, step = 50 }}
method = "pk"
modes = {modes}
boxes = [{per_bay}, {chord}]
k = [{k}]
[[cases]]
layup = "aluminum"
skin_element = "cquad4"
sweep_deg = {sweep}
"#,
        r = z.level,
        modes = z.modes,
        per_bay = z.per_bay,
        chord = z.chord,
        k = k.join(", "),
        sweep = super::SWEEP_DEG,
    )
}

/// Run the case of size `z` in this process, stage by stage.
pub fn run(z: &FlutterSize) -> Result<FlutterRow, JobError> {
    let start = Instant::now();
    let mut st = Stages::default();
    let text = study_text(z);
    let study = st.time("input", || Ok(Study::parse(&text, "<bench flutter>", Path::new("."))?))?;
    let (c, f) = match (study.cases.first(), study.flutter.as_ref()) {
        (Some(c), Some(f)) => (c, f),
        _ => return Err(usage("bench flutter: the study has no flutter case".into())),
    };
    let (structure, lattice) = st.time("structure", || {
        let (model, spc, lattice) = crate::case_model(&study, c).map_err(usage)?;
        let s = Structure::new(
            &model,
            &SolveOptions {
                spc_set: spc,
                ..SolveOptions::from_params(&model)
            },
        )?;
        Ok((s, lattice))
    })?;
    let basis = st.time("modes", || {
        crate::case_flutter::basis(&structure, f.modes).map_err(usage)
    })?;
    // The flutter lattice is refined (its own plate spline): the case's thesis spline rows
    // are not used.
    let unused = SplineMatrix::default();
    reset_peak();
    let mut laps: Vec<(&'static str, StageTime)> = Vec::new();
    let mut last = Instant::now();
    let result = crate::case_flutter::solve(
        &study,
        c,
        f,
        &structure,
        &lattice,
        &unused,
        &basis,
        false,
        None,
        &mut |name| {
            laps.push((
                name,
                StageTime {
                    s: last.elapsed().as_secs_f64(),
                    peak_mib: peak_mib(),
                },
            ));
            reset_peak();
            last = Instant::now();
        },
    )
    .map_err(usage)?
    .0;
    let total_s = start.elapsed().as_secs_f64();
    let mut stages: BTreeMap<String, StageTime> = st.0.into_iter().collect();
    stages.extend(laps.into_iter().map(|(n, t)| (n.to_string(), t)));
    let peak = stages.values().map(|t| t.peak_mib).fold(0.0, f64::max);
    Ok(FlutterRow {
        level: z.level,
        dofs: 6 * structure.map.nodes.len(),
        free_dofs: structure.n_f(),
        boxes: (n_bays(&study) * z.per_bay * z.chord) as usize,
        modes: result.natural_hz.len(),
        k_values: f.k.len(),
        velocities: f.velocities.len(),
        threads: threads(),
        stages,
        total_s,
        flutter_speed_fts: result.flutter.as_ref().map(|x| x.speed_fts),
        flutter_hz: result.flutter.as_ref().map(|x| x.frequency_hz),
        divergence_speed_fts: result.divergence.as_ref().map(|x| x.speed_fts),
        natural_hz: result.natural_hz.clone(),
        peak_mib: peak,
    })
}

/// The thesis bays of the study's wing.
fn n_bays(study: &Study) -> u32 {
    match &study.source {
        crate::ModelSource::Thesis(p) => p.n_bays,
        _ => 0,
    }
}

/// A one-line summary of the row.
pub fn line(v: &FlutterRow) -> String {
    let stage = |n: &str| v.stages.get(n).map_or(0.0, |t| t.s);
    format!(
        "flutter r={} dofs={} boxes={} modes={} k={} V={}: total {:.2} s (structure {:.2}, modes {:.2}, spline {:.2}, \
         gaf {:.2}, pk {:.2}); U_F {} ft/s, peak {:.0} MiB",
        v.level,
        v.dofs,
        v.boxes,
        v.modes,
        v.k_values,
        v.velocities,
        v.total_s,
        stage("structure"),
        stage("modes"),
        stage("spline"),
        stage("gaf"),
        stage("pk"),
        v.flutter_speed_fts.map_or("none".into(), |u| format!("{u:.1}")),
        v.peak_mib
    )
}

/// The flutter yardsticks beside bench.json (`flutter_yardstick.json`), if any.
pub fn read_yardsticks(dir: &Path) -> Option<super::rows::FlutterYardsticks> {
    std::fs::read_to_string(dir.join("flutter_yardstick.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
}

#[cfg(test)]
mod tests {
    use super::*;
    // the element types and aero models register themselves when linked
    use wingdiv_elements as _;
    use wingdiv_plugins as _;

    /// The quick size runs the whole path: every stage timed, the sizes as stated, a basis of
    /// 8 positive frequencies, and a row that bench.json reads back.
    #[test]
    fn quick_size_runs_every_stage() {
        let row = run(&FlutterSize::QUICK).unwrap_or_else(|e| panic!("{e}"));
        for s in ["input", "structure", "modes", "spline", "gaf", "pk"] {
            assert!(row.stages.contains_key(s), "no stage {s}: {:?}", row.stages.keys());
        }
        assert_eq!(
            (row.dofs, row.boxes, row.modes, row.k_values, row.velocities),
            (1500, 96, 8, 8, 50)
        );
        assert!(row.natural_hz.iter().all(|f| *f > 0.0), "{:?}", row.natural_hz);
        let back: FlutterRow = serde_json::from_str(&serde_json::to_string(&row).expect("json")).expect("read back");
        assert_eq!((back.dofs, back.boxes, back.stages.len()), (row.dofs, row.boxes, 6));
        assert!(line(&row).starts_with("flutter r=4 "), "{}", line(&row));
    }
}
