//! The rerun sink: a study streamed to the rerun viewer, or saved as an `.rrd` recording.
//!
//! The geometry comes from [`wingdiv_core::results::DivergenceMode`] alone (see the private
//! `scene` module); this file only converts it to rerun archetypes
//! (`From<&StructureShape> for rerun::Mesh3D`, ...) and logs it with `log_*(rec, ...)`
//! functions. The entity tree and the timelines are documented in `docs/rerun.md`:
//!
//! ```text
//!   /                                     ViewCoordinates RIGHT_HAND_Z_UP (static)
//!   /study                                TextLog: the study (static)
//!   /log                                  TextLog: log lines and warnings
//!   /wing/{group}/sweep_{deg}/ghost/skin  Mesh3D, undeformed, translucent grey
//!   /wing/{group}/sweep_{deg}/ghost/lines LineStrips3D: rods, beams, web outlines
//!   /wing/{group}/sweep_{deg}/ghost/nodes Points3D labelled with grid ids (optional)
//!   /wing/{group}/sweep_{deg}/mode/skin   Mesh3D, deformed, coloured by |displacement|
//!   /wing/{group}/sweep_{deg}/mode/lines  LineStrips3D, deformed, coloured likewise
//!   /wing/{group}/sweep_{deg}/aero/boxes           LineStrips3D: box outlines
//!   /wing/{group}/sweep_{deg}/aero/bound_vortices  LineStrips3D: quarter-chord lines
//!   /wing/{group}/sweep_{deg}/aero/control_points  Points3D: three-quarter chord
//!   /wing/{group}/sweep_{deg}/aero/box_angles      Arrows3D: mode box angle along the normal
//!   /wing/{group}/sweep_{deg}/aero/box_lift        Arrows3D: box lift q_D·A·α along the normal
//!   /plots/U_D/{group}/sweep_{deg}        Scalars: U_D (study speed unit) per case
//!   /plots/ratio/{group}/sweep_{deg}      Scalars: U_D(θ)/U_D(0)
//!   /animation/skin, /animation/lines     the animated divergence mode, on phase_deg only
//!   /animation/natural_{k}/skin, .../lines natural mode k (1 = lowest), on phase_deg only;
//!   /animation/natural_{k}/info           TextDocument: its frequency (static)
//!   /animation/flutter/skin, .../lines    the flutter mode at U_F (complex: re cos φ - im sin φ),
//!   /animation/flutter/info               on phase_deg only; its case, U_F and f_F (static)
//!   /plots/U_F/{group}/sweep_{deg}        Scalars: U_F (study speed unit) per case
//!   /plots/flutter/g/mode_{k}             Scalars: damping g of branch k of the animated flutter
//!   /plots/flutter/f/mode_{k}             case, and its frequency (Hz), on the speed_milli timeline
//!
//!   timelines: case (index), sweep_mdeg, fiber_mdeg (millidegrees), phase_deg (animation),
//!              speed_milli (V-g/V-f: velocity in thousandths of the speed unit),
//!              log_line (the /log lines)
//! ```

mod scene;

pub use scene::{LatticeShape, StructureShape, extent, mode_factor, viridis};

use rerun::RecordingStream;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use wingdiv_core::results::{CaseFlutter, CaseResult, DivergenceMode, Event, Observer, StudyInfo, StudySummary};

/// The recording's application id (the viewer groups recordings by it).
pub const APP_ID: &str = "wingdiv";
/// The study file's default recording name, in the output directory.
pub const RRD_FILE: &str = "study.rrd";

/// The colour of the undeformed ghost (translucent grey).
const GHOST: [u8; 4] = [160, 160, 170, 90];

/// Where the recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RerunTarget {
    /// Save an `.rrd` file.
    Save(PathBuf),
    /// Start a viewer found on `PATH` and stream to it.
    Spawn,
    /// Stream to a running viewer, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    Connect(String),
}

impl RerunTarget {
    /// Parse the words after `--rerun`: `save FILE.rrd`, `spawn`, or `connect [URL]` (default
    /// URL `rerun+http://127.0.0.1:9876/proxy`).
    pub fn parse<S: AsRef<str>>(words: &[S]) -> Result<RerunTarget, String> {
        let w: Vec<&str> = words.iter().map(|s| s.as_ref()).collect();
        match w.as_slice() {
            ["save", file] => Ok(RerunTarget::Save(PathBuf::from(file))),
            ["spawn"] => Ok(RerunTarget::Spawn),
            ["connect"] => Ok(RerunTarget::Connect("rerun+http://127.0.0.1:9876/proxy".into())),
            ["connect", url] => Ok(RerunTarget::Connect((*url).to_string())),
            _ => Err(format!(
                "--rerun {}: expected `save FILE.rrd`, `spawn` or `connect [URL]`",
                w.join(" ")
            )),
        }
    }
}

/// How the rerun sink draws a study.
#[derive(Debug, Clone, PartialEq)]
pub struct RerunOptions {
    /// The largest displacement of the drawn mode, as a fraction of the structure's largest
    /// extent (the mode's own scale is arbitrary).
    pub mode_fraction: f64,
    /// Label every grid with its id (many labels: off by default).
    pub node_labels: bool,
    /// The case animated over the phase timeline (default: the lowest case index with a mode).
    pub animate_case: Option<usize>,
    /// Frames of the animation over one period.
    pub phase_steps: u32,
    /// The recording id: fixed, so that two runs give the same recording.
    pub recording_id: String,
}

impl Default for RerunOptions {
    fn default() -> RerunOptions {
        RerunOptions {
            mode_fraction: 0.1,
            node_labels: false,
            animate_case: None,
            phase_steps: 24,
            recording_id: "wingdiv-study".into(),
        }
    }
}

/// A recording that could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum RerunError {
    /// `--rerun save FILE`: the file could not be created.
    #[error("{}: could not create the rerun recording: {message} (check that the directory exists and is writable)", path.display())]
    Save {
        /// The file.
        path: PathBuf,
        /// rerun's error, as text.
        message: String,
    },
    /// `--rerun spawn`: no viewer on `PATH`, or it did not start.
    #[error("--rerun spawn: {0}")]
    Spawn(String),
    /// `--rerun connect URL`: the URL is not a viewer's proxy endpoint.
    #[error("--rerun connect {url}: {message} (a viewer URL looks like rerun+http://127.0.0.1:9876/proxy)")]
    Connect {
        /// The URL given.
        url: String,
        /// rerun's error, as text.
        message: String,
    },
}

/// Open a recording stream to `target`, with a fixed recording id and no `log_time` or
/// `log_tick` timelines (so two runs give the same data).
pub fn open_recording(target: &RerunTarget, recording_id: &str) -> Result<RecordingStream, RerunError> {
    let builder = rerun::RecordingStreamBuilder::new(APP_ID).recording_id(recording_id);
    let rec = match target {
        RerunTarget::Save(path) => builder.save(path).map_err(|e| RerunError::Save {
            path: path.clone(),
            message: e.to_string(),
        })?,
        RerunTarget::Spawn => {
            if find_on_path("rerun").is_none() {
                return Err(RerunError::Spawn(
                    "no `rerun` viewer on PATH: install it (`pip install rerun-sdk==0.36.3`, or \
                     `cargo install rerun-cli --version 0.36.3 --locked`), or use `--rerun save FILE.rrd`"
                        .into(),
                ));
            }
            builder.spawn().map_err(|e| RerunError::Spawn(e.to_string()))?
        }
        RerunTarget::Connect(url) => builder
            .connect_grpc_opts(url.clone())
            .map_err(|e| RerunError::Connect {
                url: url.clone(),
                message: e.to_string(),
            })?,
    };
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    Ok(rec)
}

fn find_on_path(exe: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join(exe)).find(|p| p.is_file())
}

/// An angle in integer millidegrees, for a sequence timeline.
pub fn millidegrees(deg: f64) -> i64 {
    (deg * 1000.0).round() as i64
}

/// The entity-path name of a case's series: everything that tells alike cases apart except
/// sweep and fiber angle (skin, layup, skin element, aero, spline, symmetry, Mach, params),
/// with characters other than `A-Za-z0-9_-` replaced by `_`.
pub fn group_name(r: &CaseResult) -> String {
    let mut s = format!(
        "{}-{}-{}-{}-{}-{}",
        r.skin,
        wingdiv_core::results::dash(&r.layup),
        wingdiv_core::results::dash(&r.skin_element),
        r.aero,
        r.spline,
        r.symmetry
    );
    if r.mach != 0.0 {
        s.push_str(&format!("-M{}", r.mach));
    }
    for (k, v) in &r.params {
        s.push_str(&format!("-{k}{v}"));
    }
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The entity-path name of a sweep angle: `sweep_15`, `sweep_37_5`, `sweep_-10`.
pub fn sweep_name(sweep_deg: f64) -> String {
    format!("sweep_{}", format!("{sweep_deg}").replace('.', "_"))
}

impl From<&StructureShape> for rerun::Mesh3D {
    fn from(s: &StructureShape) -> rerun::Mesh3D {
        rerun::Mesh3D::new(s.skin_positions.iter().copied())
            .with_triangle_indices(s.triangles.iter().copied())
            .with_vertex_colors(s.skin_magnitude.iter().map(|m| {
                let [r, g, b] = viridis(*m);
                rerun::Color::from_rgb(r, g, b)
            }))
    }
}

impl From<&StructureShape> for rerun::LineStrips3D {
    fn from(s: &StructureShape) -> rerun::LineStrips3D {
        rerun::LineStrips3D::new(s.lines.iter().cloned())
            .with_colors(s.line_magnitude.iter().map(|m| {
                let [r, g, b] = viridis(*m);
                rerun::Color::from_rgb(r, g, b)
            }))
            .with_radii([rerun::Radius::new_ui_points(1.5)])
    }
}

fn ghost_color() -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(GHOST[0], GHOST[1], GHOST[2], GHOST[3])
}

type LogResult = Result<(), rerun::RecordingStreamError>;

/// Log the study's static parts: the up axis, the study description and the plot styles of
/// every series (one per group and sweep).
pub fn log_study(rec: &RecordingStream, info: &StudyInfo) -> LogResult {
    rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let text = format!(
        "study {}: {} cases, units {}, q in {}, U_D in {}\n{}",
        info.name, info.n_cases, info.units, info.pressure_unit, info.speed_unit, info.description
    );
    rec.log_static(
        "study",
        &rerun::TextLog::new(text).with_level(rerun::TextLogLevel::INFO),
    )
}

/// Log one series' style (static): its name and a colour picked by the sweep.
pub fn log_series_style(rec: &RecordingStream, group: &str, sweep_deg: f64, speed_unit: &str) -> LogResult {
    let [r, g, b] = viridis((sweep_deg / 45.0).clamp(0.0, 1.0) as f32 * 0.9);
    let color = rerun::Color::from_rgb(r, g, b);
    let sweep = sweep_name(sweep_deg);
    rec.log_static(
        format!("plots/U_D/{group}/{sweep}"),
        &rerun::SeriesLines::new()
            .with_colors([color])
            .with_names([format!("U_D {group} Λ={sweep_deg}° ({speed_unit})")])
            .with_widths([2.0]),
    )?;
    rec.log_static(
        format!("plots/U_F/{group}/{sweep}"),
        &rerun::SeriesLines::new()
            .with_colors([color])
            .with_names([format!("U_F {group} Λ={sweep_deg}° ({speed_unit})")])
            .with_widths([2.0]),
    )?;
    rec.log_static(
        format!("plots/ratio/{group}/{sweep}"),
        &rerun::SeriesLines::new()
            .with_colors([color])
            .with_names([format!("U_D/U_D(θ=0) {group} Λ={sweep_deg}°")])
            .with_widths([2.0]),
    )
}

/// Set the study timelines of a case: `case`, `sweep_mdeg` and (where it has one) `fiber_mdeg`.
pub fn set_case_time(rec: &RecordingStream, r: &CaseResult) {
    rec.reset_time();
    rec.set_time_sequence("case", r.index as i64);
    rec.set_time_sequence("sweep_mdeg", millidegrees(r.sweep_deg));
    if let Some(f) = r.fiber_deg {
        rec.set_time_sequence("fiber_mdeg", millidegrees(f));
    }
}

/// Log a case's divergence mode under `base` (e.g. `wing/{group}/sweep_15`): the undeformed
/// ghost, the deformed structure at `factor`, and the aerodynamic lattice with the box angles.
pub fn log_mode(rec: &RecordingStream, base: &str, mode: &DivergenceMode, factor: f64, node_labels: bool) -> LogResult {
    let ghost = StructureShape::new(mode, 0.0);
    let deformed = StructureShape::new(mode, factor);
    rec.log(
        format!("{base}/ghost/skin"),
        &rerun::Mesh3D::from(&ghost).with_vertex_colors(std::iter::repeat_n(ghost_color(), ghost.skin_positions.len())),
    )?;
    rec.log(
        format!("{base}/ghost/lines"),
        &rerun::LineStrips3D::from(&ghost).with_colors([ghost_color()]),
    )?;
    if node_labels {
        rec.log(
            format!("{base}/ghost/nodes"),
            &rerun::Points3D::new(ghost.grids.iter().map(|g| g.1))
                .with_labels(ghost.grids.iter().map(|g| format!("G{}", g.0)))
                .with_radii([rerun::Radius::new_ui_points(2.0)]),
        )?;
    }
    rec.log(format!("{base}/mode/skin"), &rerun::Mesh3D::from(&deformed))?;
    rec.log(format!("{base}/mode/lines"), &rerun::LineStrips3D::from(&deformed))?;
    log_lattice(rec, base, &LatticeShape::new(mode, 0.05 * extent(mode)))
}

/// Log the lattice under `{base}/aero`.
pub fn log_lattice(rec: &RecordingStream, base: &str, l: &LatticeShape) -> LogResult {
    let thin = [rerun::Radius::new_ui_points(0.75)];
    rec.log(
        format!("{base}/aero/boxes"),
        &rerun::LineStrips3D::new(l.outlines.iter().cloned())
            .with_colors([rerun::Color::from_rgb(120, 160, 220)])
            .with_radii(thin),
    )?;
    rec.log(
        format!("{base}/aero/bound_vortices"),
        &rerun::LineStrips3D::new(l.bound_vortices.iter().cloned())
            .with_colors([rerun::Color::from_rgb(230, 90, 60)])
            .with_radii(thin),
    )?;
    rec.log(
        format!("{base}/aero/control_points"),
        &rerun::Points3D::new(l.control_points.iter().copied())
            .with_colors([rerun::Color::from_rgb(240, 200, 60)])
            .with_radii([rerun::Radius::new_ui_points(2.5)]),
    )?;
    rec.log(
        format!("{base}/aero/box_angles"),
        &rerun::Arrows3D::from_vectors(l.angle_arrows.iter().copied())
            .with_origins(l.force_points.iter().copied())
            .with_colors([rerun::Color::from_rgb(60, 200, 120)]),
    )?;
    if l.lift_arrows.is_empty() {
        return Ok(());
    }
    rec.log(
        format!("{base}/aero/box_lift"),
        &rerun::Arrows3D::from_vectors(l.lift_arrows.iter().copied())
            .with_origins(l.force_points.iter().copied())
            .with_colors([rerun::Color::from_rgb(230, 60, 160)]),
    )
}

/// Log the U_D and ratio points of a case (nothing for a case that does not diverge).
pub fn log_scalars(rec: &RecordingStream, r: &CaseResult) -> LogResult {
    let (group, sweep) = (group_name(r), sweep_name(r.sweep_deg));
    if let Some(u) = r.speed {
        rec.log(format!("plots/U_D/{group}/{sweep}"), &rerun::Scalars::single(u))?;
    }
    if let Some(x) = r.ratio {
        rec.log(format!("plots/ratio/{group}/{sweep}"), &rerun::Scalars::single(x))?;
    }
    if let Some(u) = r.flutter_speed {
        rec.log(format!("plots/U_F/{group}/{sweep}"), &rerun::Scalars::single(u))?;
    }
    Ok(())
}

/// Log `mode` animated over one period on the `phase_deg` timeline (and no other): the
/// structure at `factor · sin(phase)`. The results hold no natural modes, so this animates
/// the divergence mode.
pub fn log_animation(rec: &RecordingStream, mode: &DivergenceMode, factor: f64, steps: u32) -> LogResult {
    let steps = steps.max(1);
    for i in 0..steps {
        let phase_deg = 360.0 * f64::from(i) / f64::from(steps);
        rec.reset_time();
        rec.set_time_sequence("phase_deg", phase_deg.round() as i64);
        let s = StructureShape::new(mode, factor * phase_deg.to_radians().sin());
        rec.log("animation/skin", &rerun::Mesh3D::from(&s))?;
        rec.log("animation/lines", &rerun::LineStrips3D::from(&s))?;
    }
    rec.reset_time();
    Ok(())
}

/// Log the natural modes of `mode` ([`DivergenceMode::natural_modes`]) animated over one
/// period on the `phase_deg` timeline: mode k (1 = lowest) under `animation/natural_{k}`,
/// displaced by `factor · sin(phase)` times its translations (largest 1), each set beside
/// the previous one by a static translation along x (chordwise) so they do not overlap, with
/// its frequency as a static TextDocument at `animation/natural_{k}/info`.
pub fn log_natural_animation(rec: &RecordingStream, mode: &DivergenceMode, factor: f64, steps: u32) -> LogResult {
    let steps = steps.max(1);
    let (x_lo, x_hi) = mode
        .grids
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), g| {
            (lo.min(g.x[0]), hi.max(g.x[0]))
        });
    let pitch = if x_hi > x_lo {
        1.2 * (x_hi - x_lo) + 0.2 * extent(mode)
    } else {
        extent(mode)
    };
    for (k, n) in mode.natural_modes.iter().enumerate() {
        let base = format!("animation/natural_{}", k + 1);
        rec.log_static(
            base.as_str(),
            &rerun::Transform3D::from_translation([(pitch * (k + 1) as f64) as f32, 0.0, 0.0]),
        )?;
        rec.log_static(
            format!("{base}/info"),
            &rerun::TextDocument::new(format!(
                "natural mode {}: {:.4} Hz (ω² = {:.6e} (rad/s)²)",
                k + 1,
                n.frequency_hz,
                n.eigenvalue
            )),
        )?;
        for i in 0..steps {
            let phase_deg = 360.0 * f64::from(i) / f64::from(steps);
            rec.reset_time();
            rec.set_time_sequence("phase_deg", phase_deg.round() as i64);
            let s = StructureShape::with_translations(mode, &n.translations, factor * phase_deg.to_radians().sin());
            rec.log(format!("{base}/skin"), &rerun::Mesh3D::from(&s))?;
            rec.log(format!("{base}/lines"), &rerun::LineStrips3D::from(&s))?;
        }
    }
    rec.reset_time();
    Ok(())
}

/// The geometry of a flutter shape as a [`DivergenceMode`] (its translations the real part),
/// for drawing.
fn flutter_geometry(f: &wingdiv_core::results::FlutterShape) -> DivergenceMode {
    DivergenceMode {
        box_angles: vec![0.0; f.box_points.len()],
        box_points: f.box_points.clone(),
        grids: f.grids.clone(),
        elements: f.elements.clone(),
        box_corners: f.box_corners.clone(),
        box_forces: Vec::new(),
        natural_modes: Vec::new(),
        stored: false,
    }
}

/// Log the flutter mode of case `r` animated over one period on `phase_deg` (the complex
/// translation `u` drawn as `Re(u e^{iφ})`, largest |u| at `fraction` of the extent), its
/// caption, and the V-g and V-f branches of its analysis on the `speed_milli` timeline.
pub fn log_flutter(rec: &RecordingStream, r: &CaseResult, f: &CaseFlutter, fraction: f64, steps: u32) -> LogResult {
    let steps = steps.max(1);
    if let (Some(shape), Some(x)) = (&f.shape, &f.flutter) {
        let geometry = flutter_geometry(shape);
        let factor = fraction * extent(&geometry);
        rec.log_static(
            "animation/flutter/info",
            &rerun::TextDocument::new(format!(
                "flutter mode of {}: U_F = {:.6} (speed unit), f_F = {:.4} Hz, k = {:.4}, branch {} ({} {}, M {})",
                r.case, x.speed, x.frequency_hz, x.k, x.mode, f.method, f.aero, f.mach
            )),
        )?;
        for i in 0..steps {
            let phase_deg = 360.0 * f64::from(i) / f64::from(steps);
            let (c, s) = (phase_deg.to_radians().cos(), phase_deg.to_radians().sin());
            let t: Vec<[f64; 3]> = shape
                .grids
                .iter()
                .zip(&shape.imag)
                .map(|(g, im)| [0, 1, 2].map(|k| g.t[k] * c - im[k] * s))
                .collect();
            rec.reset_time();
            rec.set_time_sequence("phase_deg", phase_deg.round() as i64);
            let drawn = StructureShape::with_translations(&geometry, &t, factor);
            rec.log("animation/flutter/skin", &rerun::Mesh3D::from(&drawn))?;
            rec.log("animation/flutter/lines", &rerun::LineStrips3D::from(&drawn))?;
        }
    }
    for b in &f.branches {
        rec.reset_time();
        rec.log_static(
            format!("plots/flutter/g/mode_{}", b.mode),
            &rerun::SeriesLines::new().with_names([format!("g, branch {}", b.mode)]),
        )?;
        rec.log_static(
            format!("plots/flutter/f/mode_{}", b.mode),
            &rerun::SeriesLines::new().with_names([format!("f (Hz), branch {}", b.mode)]),
        )?;
        for ((v, g), hz) in b.speed.iter().zip(&b.damping).zip(&b.frequency_hz) {
            rec.reset_time();
            rec.set_time_sequence("speed_milli", (v * 1000.0).round() as i64);
            rec.log(format!("plots/flutter/g/mode_{}", b.mode), &rerun::Scalars::single(*g))?;
            rec.log(format!("plots/flutter/f/mode_{}", b.mode), &rerun::Scalars::single(*hz))?;
        }
    }
    rec.reset_time();
    Ok(())
}

/// Send the default layout: the 3D view of `wing_base` in a tab beside a 3D view of the
/// animations (`/animation/**`, on `phase_deg`), above the U_D and ratio plots and the log; the
/// time panel on `timeline` (e.g. `fiber_mdeg`), the blueprint and selection panels collapsed.
pub fn send_blueprint(rec: &RecordingStream, wing_base: Option<&str>, timeline: &str) -> LogResult {
    use rerun::blueprint::components::PanelState;
    use rerun::blueprint::{
        Blueprint, BlueprintActivation, BlueprintPanel, Horizontal, SelectionPanel, Spatial3DView, Tabs, TextLogView,
        TimePanel, TimeSeriesView, Vertical,
    };
    let contents = match wing_base {
        Some(b) => vec![format!("+ /{b}/**")],
        None => vec!["+ /wing/**".to_string()],
    };
    let view3d = Spatial3DView::new("wing").with_origin("/").with_contents(contents);
    let modes = Spatial3DView::new("modes (phase_deg): divergence, natural 1, 2, ...")
        .with_origin("/")
        .with_contents(["+ /animation/**", "- /animation/flutter/**"]);
    let flutter = Spatial3DView::new("flutter mode (phase_deg)")
        .with_origin("/")
        .with_contents(["+ /animation/flutter/**"]);
    let views = Tabs::new([view3d.into(), modes.into(), flutter.into()]);
    let plots = Horizontal::new([
        Tabs::new([
            TimeSeriesView::new("U_D").with_origin("/plots/U_D").into(),
            TimeSeriesView::new("U_F").with_origin("/plots/U_F").into(),
        ])
        .into(),
        Tabs::new([
            TimeSeriesView::new("U_D / U_D(θ=0)").with_origin("/plots/ratio").into(),
            TimeSeriesView::new("V-g (speed_milli)")
                .with_origin("/plots/flutter/g")
                .into(),
            TimeSeriesView::new("V-f (speed_milli)")
                .with_origin("/plots/flutter/f")
                .into(),
        ])
        .into(),
        TextLogView::new("log").into(),
    ]);
    let root = Vertical::new([views.into(), plots.into()]).with_row_shares([0.62, 0.38]);
    Blueprint::new(root)
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_timeline(timeline)
                .with_state(PanelState::Collapsed),
        )
        .send(rec, BlueprintActivation::default())
}

/// What a [`RerunObserver`] did, read after the run: the log calls that failed (as text).
pub type RerunOutcome = Arc<Mutex<Vec<String>>>;

/// An observer that logs a study to rerun: each case's mode as it finishes, the plots and the
/// layout when the study finishes, then flushes.
pub struct RerunObserver {
    rec: RecordingStream,
    options: RerunOptions,
    info: Option<StudyInfo>,
    animated: bool,
    first_mode: Option<String>,
    log_line: i64,
    errors: RerunOutcome,
    /// A saved recording's temporary file and its final name: written to the first, renamed
    /// to the second when the study finishes (also after Ctrl-C), so the `.rrd` is whole or absent.
    commit: Option<(PathBuf, PathBuf)>,
}

impl std::fmt::Debug for RerunObserver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RerunObserver").field("options", &self.options).finish()
    }
}

impl RerunObserver {
    /// Open `target` and log into it.
    pub fn new(target: &RerunTarget, options: RerunOptions) -> Result<RerunObserver, RerunError> {
        let (opened, commit) = match target {
            RerunTarget::Save(path) => {
                let tmp = crate::temp_path(path);
                (RerunTarget::Save(tmp.clone()), Some((tmp, path.clone())))
            }
            other => (other.clone(), None),
        };
        let rec = open_recording(&opened, &options.recording_id)?;
        let mut o = RerunObserver::with_recording(rec, options);
        o.commit = commit;
        Ok(o)
    }

    /// Log into an open recording (e.g. a memory sink in tests).
    pub fn with_recording(rec: RecordingStream, options: RerunOptions) -> RerunObserver {
        RerunObserver {
            rec,
            options,
            info: None,
            animated: false,
            first_mode: None,
            log_line: 0,
            errors: Arc::new(Mutex::new(Vec::new())),
            commit: None,
        }
    }

    /// The default recording of a study: `study.rrd` in `dir`.
    pub fn default_path(dir: &Path) -> PathBuf {
        dir.join(RRD_FILE)
    }

    /// A handle to the errors of the run (empty when every log call succeeded).
    pub fn outcome(&self) -> RerunOutcome {
        self.errors.clone()
    }

    fn keep(&self, r: LogResult) {
        if let Err(e) = r
            && let Ok(mut v) = self.errors.lock()
        {
            v.push(e.to_string());
        }
    }

    /// Log lines go on their own `log_line` timeline (numbered in arrival order).
    fn log_time(&mut self) {
        self.rec.reset_time();
        self.rec.set_time_sequence("log_line", self.log_line);
        self.log_line += 1;
    }

    fn case(&mut self, r: &CaseResult) {
        let Some(mode) = &r.mode else { return };
        let base = format!("wing/{}/{}", group_name(r), sweep_name(r.sweep_deg));
        let factor = mode_factor(mode, self.options.mode_fraction);
        set_case_time(&self.rec, r);
        let res = log_mode(&self.rec, &base, mode, factor, self.options.node_labels);
        self.keep(res);
    }

    /// The animations of one case (the lowest index with a mode, or `animate_case`), logged at
    /// the end so that the choice does not depend on the order in which parallel cases finish.
    fn animate(&mut self, s: &StudySummary) {
        let wanted = |r: &&CaseResult| self.options.animate_case.is_none_or(|i| i == r.index);
        let Some(mode) = s.results.iter().filter(wanted).find_map(|r| r.mode.as_ref()) else {
            return;
        };
        self.animated = true;
        let factor = mode_factor(mode, self.options.mode_fraction);
        let res = log_animation(&self.rec, mode, factor, self.options.phase_steps);
        self.keep(res);
        // Natural modes: their translations are normalised to 1, drawn at the same fraction of
        // the structure's extent as the divergence mode.
        let natural_factor = self.options.mode_fraction * extent(mode);
        let res = log_natural_animation(&self.rec, mode, natural_factor, self.options.phase_steps);
        self.keep(res);
    }

    /// The flutter animation and V-g/V-f plots of one case (`animate_case`, or the lowest
    /// index with a flutter crossing).
    fn animate_flutter(&mut self, s: &StudySummary) {
        let wanted = |r: &&CaseResult| self.options.animate_case.is_none_or(|i| i == r.index);
        let Some((r, f)) = s
            .results
            .iter()
            .filter(wanted)
            .find_map(|r| r.flutter.as_ref().filter(|f| f.shape.is_some()).map(|f| (r, f)))
        else {
            return;
        };
        let res = log_flutter(&self.rec, r, f, self.options.mode_fraction, self.options.phase_steps);
        self.keep(res);
    }

    fn finish(&mut self, s: &StudySummary) {
        if !self.animated {
            self.animate(s);
        }
        self.animate_flutter(s);
        self.first_mode = s
            .results
            .iter()
            .find(|r| r.mode.is_some())
            .map(|r| format!("wing/{}/{}", group_name(r), sweep_name(r.sweep_deg)));
        let mut styled = std::collections::BTreeSet::new();
        for r in &s.results {
            let key = (group_name(r), sweep_name(r.sweep_deg));
            if r.diverges && styled.insert(key) {
                let res = log_series_style(&self.rec, &group_name(r), r.sweep_deg, &s.info.speed_unit);
                self.keep(res);
            }
        }
        for r in &s.results {
            set_case_time(&self.rec, r);
            let res = log_scalars(&self.rec, r);
            self.keep(res);
        }
        self.rec.reset_time();
        // Scrub fiber angle where the cases have one, else the case index.
        let timeline = if s.results.iter().any(|r| r.diverges && r.fiber_deg.is_some()) {
            "fiber_mdeg"
        } else {
            "case"
        };
        let res = send_blueprint(&self.rec, self.first_mode.as_deref(), timeline);
        self.keep(res);
        if let Err(e) = self.rec.flush_blocking()
            && let Ok(mut v) = self.errors.lock()
        {
            v.push(format!("flush: {e}"));
        }
        if let Some((tmp, path)) = self.commit.take() {
            // Closing the file sink writes the footer; then the file moves into place.
            self.rec.disconnect();
            if let Err(e) = crate::commit_temp(&tmp, &path)
                && let Ok(mut v) = self.errors.lock()
            {
                v.push(e.to_string());
            }
        }
    }
}

impl Observer for RerunObserver {
    fn event(&mut self, e: &Event<'_>) {
        match e {
            Event::StudyStarted(info) => {
                self.info = Some((*info).clone());
                let res = log_study(&self.rec, info);
                self.keep(res);
            }
            Event::CaseFinished(r) => self.case(r),
            Event::StudyFinished(s) => self.finish(s),
            Event::Log(l) => {
                self.log_time();
                let res = self
                    .rec
                    .log("log", &rerun::TextLog::new(*l).with_level(rerun::TextLogLevel::INFO));
                self.keep(res);
            }
            Event::Warning(w) => {
                self.log_time();
                let res = self
                    .rec
                    .log("log", &rerun::TextLog::new(*w).with_level(rerun::TextLogLevel::WARN));
                self.keep(res);
            }
        }
    }
}

/// One entity of a recording, as [`summarize_rrd`] reads it back.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct EntitySummary {
    /// Rows logged (static and temporal).
    pub rows: usize,
    /// Rows logged as static.
    pub static_rows: usize,
    /// Instances per component, e.g. `Mesh3D:vertex_positions` → vertex count over all rows.
    pub components: BTreeMap<String, usize>,
    /// The timelines its rows are on.
    pub timelines: BTreeSet<String>,
}

/// What an `.rrd` file holds, read back with rerun's own decoder.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RrdSummary {
    /// The recording's entities by path (`/wing/.../mode/skin`).
    pub entities: BTreeMap<String, EntitySummary>,
    /// Chunks of blueprint stores (the default layout).
    pub blueprint_chunks: usize,
}

/// Read an `.rrd` file back: every recording chunk's entity path, rows, component instance
/// counts and timelines.
pub fn summarize_rrd(path: &Path) -> Result<RrdSummary, String> {
    use rerun::external::re_log_encoding::DecoderApp;
    use rerun::log::{Chunk, LogMsg};
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut s = RrdSummary::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| format!("{}: not a readable rerun recording: {e}", path.display()))?;
        let LogMsg::ArrowMsg(store, arrow) = &msg else { continue };
        if store.is_blueprint() {
            s.blueprint_chunks += 1;
            continue;
        }
        let chunk = Chunk::from_arrow_msg(arrow).map_err(|e| format!("{}: bad chunk: {e}", path.display()))?;
        let e = s.entities.entry(chunk.entity_path().to_string()).or_default();
        e.rows += chunk.num_rows();
        if chunk.is_static() {
            e.static_rows += chunk.num_rows();
        }
        for t in chunk.timelines().keys() {
            e.timelines.insert(t.to_string());
        }
        for d in chunk.components().component_descriptors() {
            let n = chunk.raw_component_array(d.component).map_or(0, |a| a.len());
            *e.components.entry(d.component.to_string()).or_default() += n;
        }
    }
    Ok(s)
}

/// One evaluation of an optimisation (`wingdiv optimize`, optimize.rrd) under
/// `optimize/case_<case>`, on the `iteration` timeline (the evaluation number within its run):
/// the objective min(U_D, U_limit) (or min(U_D, U_F, U_limit)) as `U_D/start_<n>`, each variable as `x/<name>/start_<n>`,
/// and the design's wing and divergence mode as `start_<n>/wing` (when it diverges).
#[allow(clippy::too_many_arguments)]
pub fn log_optimize_evaluation(
    rec: &RecordingStream,
    case: usize,
    start: usize,
    evaluation: usize,
    objective: f64,
    variables: &[String],
    x: &[f64],
    mode: Option<&DivergenceMode>,
) -> LogResult {
    let base = format!("optimize/case_{case}");
    rec.reset_time();
    rec.set_time_sequence("iteration", evaluation as i64);
    rec.log(format!("{base}/U_D/start_{start}"), &rerun::Scalars::single(objective))?;
    for (name, v) in variables.iter().zip(x) {
        rec.log(format!("{base}/x/{name}/start_{start}"), &rerun::Scalars::single(*v))?;
    }
    if let Some(m) = mode {
        log_mode(
            rec,
            &format!("{base}/start_{start}/wing"),
            m,
            mode_factor(m, 0.1),
            false,
        )?;
    }
    Ok(())
}
