//! The study's figures, each as SVG and PNG (plotters, built-in font, no system fonts).
//!
//! | file stem | what |
//! |---|---|
//! | `fig4_aluminum_methods` | thesis Fig 4: U_D against Λ, aluminum wing, one curve per aero model and spline |
//! | `fig11_case1`, `fig12_case2` | thesis Figs 11, 12: U_D(θ)/U_D(0) against θ, one curve per Λ |
//! | `fig11_case1_<variant>` ... | the same for every other configuration run (e.g. `cquad4`, `sym`) |
//! | `ratio_<layup>` | the same for other layups (explicit ply lists) |
//! | `fig13_speed_vs_sweep` | thesis Fig 13: U_D against Λ at θ = 0, one curve per skin and layup |
//! | `aero_theories` | two panels: U_D against Λ per aero theory, and each theory over the reference one |
//! | `flutter_<layup>_L<Λ>` | with flutter: U_D and U_F against θ at one sweep (cases 1, 2 and ply lists) |
//!
//! Figures show the study's baseline configuration (the thesis' settings where the study has
//! them: CQUAD2 skins, no image, indirect spline; see `select`), and name it in the subtitle.
//! Failed cases are left out (the report lists them). A figure whose cases the study did not
//! run is not written.

use crate::draw::{self, Chart, Panel, Pt, Series};
use crate::select::{self, FIELDS, Field};
use crate::{VizError, commit_temp, temp_path, write_atomic};
use std::path::{Path, PathBuf};
use wingdiv_core::results::{CaseResult, StudyInfo};
use wingdiv_core::results::{LayupKind, SkinKind, dash};

const SWEEP_LABEL: &str = "forward sweep Λ (deg)";
const FIBER_LABEL: &str = "fiber angle θ from the spar axis (deg)";
const SPEED_LABEL: &str = "divergence speed U_D (ft/s)";
const RATIO_LABEL: &str = "U_D(θ) / U_D(0)";

/// Fields a figure's subtitle names when they are fixed.
const SETTING: [Field; 6] = [
    Field::SkinElement,
    Field::Aero,
    Field::Spline,
    Field::Symmetry,
    Field::Mach,
    Field::Params,
];

/// Draw every figure the results support into `dir`, as `<stem>.svg` and `<stem>.png`;
/// returns the files written (SVG then PNG per figure). `results` should be in case order.
pub fn write_plots(dir: &Path, info: &StudyInfo, results: &[&CaseResult]) -> Result<Vec<PathBuf>, VizError> {
    let _ = info;
    draw::ensure_font().map_err(|message| VizError::Plot {
        path: dir.to_path_buf(),
        message,
    })?;
    let mut written = Vec::new();
    let mut errors = Vec::new();
    for chart in charts(results) {
        let svg_path = dir.join(format!("{}.svg", chart.name));
        match draw::svg(&chart) {
            Ok(text) => match write_atomic(&svg_path, text.as_bytes()) {
                Ok(()) => written.push(svg_path),
                Err(e) => errors.push(e),
            },
            Err(message) => errors.push(VizError::Plot {
                path: svg_path,
                message,
            }),
        }
        let png_path = dir.join(format!("{}.png", chart.name));
        let tmp = temp_path(&png_path);
        match draw::png(&chart, &tmp) {
            Ok(()) => match commit_temp(&tmp, &png_path) {
                Ok(()) => written.push(png_path),
                Err(e) => errors.push(e),
            },
            Err(message) => {
                let _ = std::fs::remove_file(&tmp);
                errors.push(VizError::Plot {
                    path: png_path,
                    message,
                });
            }
        }
    }
    match errors.len() {
        0 => Ok(written),
        1 => Err(errors.remove(0)),
        _ => Err(VizError::Several(errors)),
    }
}

/// The stems of the figures [`write_plots`] would draw for `results`.
pub fn figure_names(results: &[&CaseResult]) -> Vec<String> {
    charts(results).into_iter().map(|c| c.name).collect()
}

fn charts(results: &[&CaseResult]) -> Vec<Chart> {
    let ok: Vec<&CaseResult> = results.iter().copied().filter(|r| r.error.is_none()).collect();
    let mut out = Vec::new();
    out.extend(fig4(&ok));
    out.extend(ratio_figures(&ok));
    out.extend(fig13(&ok));
    out.extend(aero_theories(&ok));
    out.extend(flutter_figures(&ok));
    out
}

/// The baseline composite cases with a flutter analysis, by layup and sweep: `(layup slug,
/// layup text, sweep, cases in θ order)`. Shared with the report's best-angle table.
pub(crate) fn flutter_groups<'a>(ok: &[&'a CaseResult]) -> Vec<(String, String, f64, Vec<&'a CaseResult>)> {
    let comp: Vec<&CaseResult> = ok
        .iter()
        .copied()
        .filter(|r| r.skin == SkinKind::Composite && r.fiber_deg.is_some() && r.flutter.is_some())
        .collect();
    let mut out = Vec::new();
    for (_, layup_cases) in select::groups(&comp, &[Field::Layup]) {
        let base = select::baseline(&layup_cases, &[]);
        let Some(first) = base.first() else {
            continue;
        };
        let (slug, text) = match first.layup {
            Some(LayupKind::Case1) => ("case1".to_string(), "case 1".to_string()),
            Some(LayupKind::Case2) => ("case2".to_string(), "case 2".to_string()),
            _ => (
                select::slug(first, &[Field::Layup, Field::Params]),
                format!("layup {}", select::label(first, &[Field::Layup, Field::Params])),
            ),
        };
        for (sweep, mut at) in sweep_groups(&base) {
            at.sort_by(|a, b| a.fiber_deg.unwrap_or(0.0).total_cmp(&b.fiber_deg.unwrap_or(0.0)));
            out.push((slug.clone(), text.clone(), sweep, at));
        }
    }
    out
}

/// Divergence and flutter against fiber angle, one figure per layup and sweep.
fn flutter_figures(ok: &[&CaseResult]) -> Vec<Chart> {
    flutter_groups(ok)
        .into_iter()
        .map(|(slug, text, sweep, at)| {
            // The speed axis ends near the flutter analysis' top velocity: a divergence speed
            // above it (often ten times the flutter speed) is drawn at the top edge, so that
            // the flutter curve keeps its scale; report.md's table gives every number.
            let top = velocity_top_fts(&at);
            let divergence = Series {
                label: "divergence U_D".into(),
                points: at
                    .iter()
                    .filter_map(|r| match (speed_point(r.fiber_deg?, r)?, top) {
                        (Pt::Value(x, u), Some(t)) if u > t => Some(Pt::NoDivergence(x)),
                        (p, _) => Some(p),
                    })
                    .collect(),
            };
            let flutter = Series {
                label: "flutter U_F".into(),
                points: at
                    .iter()
                    .filter_map(|r| Some(Pt::Value(r.fiber_deg?, r.flutter_speed_fts?)))
                    .collect(),
            };
            let f = at[0].flutter.as_ref();
            let method = f.map_or(String::new(), |f| {
                format!(
                    "{} {} at M {}, {} modes; no flutter point: no crossing in the velocity range",
                    f.method,
                    f.aero,
                    f.mach,
                    f.natural_hz.len()
                )
            });
            Chart {
                name: format!("flutter_{slug}_L{}", sweep),
                title: format!("divergence and flutter against fiber angle, {text}, Λ = {sweep}°"),
                subtitle: format!("{}; flutter: {method}", subtitle(at[0], &SETTING)),
                panels: vec![Panel {
                    title: String::new(),
                    x_label: FIBER_LABEL.into(),
                    y_label: "speed (ft/s)".into(),
                    series: vec![divergence, flutter],
                    y_from_zero: true,
                    reference: None,
                }],
                top_label: Some(match top {
                    Some(t) => format!("no divergence up to {t:.0} ft/s"),
                    None => "no divergence".into(),
                }),
            }
        })
        .collect()
}

/// The top velocity of the cases' flutter analyses in ft/s (their branches' speeds are in
/// the study's speed unit; a case with a speed in both units gives the factor).
pub(crate) fn velocity_top_fts(at: &[&CaseResult]) -> Option<f64> {
    let per_unit = at
        .iter()
        .find_map(|r| match (r.flutter_speed_fts, r.flutter_speed, r.speed_fts, r.speed) {
            (Some(a), Some(b), _, _) | (_, _, Some(a), Some(b)) if b > 0.0 => Some(a / b),
            _ => None,
        })?;
    let top = at
        .iter()
        .filter_map(|r| r.flutter.as_ref())
        .flat_map(|f| f.branches.iter().flat_map(|b| b.speed.iter().copied()))
        .fold(f64::NAN, f64::max);
    top.is_finite().then_some(top * per_unit)
}

/// A speed point (sweep on x), or a no-divergence marker.
fn speed_point(x: f64, r: &CaseResult) -> Option<Pt> {
    match (r.diverges, r.speed_fts) {
        (false, _) => Some(Pt::NoDivergence(x)),
        (true, Some(u)) => Some(Pt::Value(x, u)),
        (true, None) => None,
    }
}

fn by_sweep(cases: &[&CaseResult]) -> Vec<Pt> {
    cases.iter().filter_map(|r| speed_point(r.sweep_deg, r)).collect()
}

fn subtitle(r: &CaseResult, fields: &[Field]) -> String {
    let fields: Vec<Field> = fields
        .iter()
        .copied()
        .filter(|f| match f {
            Field::Params => !r.params.is_empty(),
            Field::SkinElement => r.skin_element.is_some(),
            _ => true,
        })
        .collect();
    select::label(r, &fields)
}

/// Fig 4: the aluminum wing by method.
fn fig4(ok: &[&CaseResult]) -> Option<Chart> {
    let al: Vec<&CaseResult> = ok.iter().copied().filter(|r| r.skin == SkinKind::Aluminum).collect();
    let free = [Field::Aero, Field::Spline];
    let base = select::baseline(&al, &free);
    let first = *base.first()?;
    let series = select::groups(&base, &free)
        .into_iter()
        .map(|(_, cases)| Series {
            label: select::label(cases[0], &free),
            points: by_sweep(&cases),
        })
        .collect();
    Some(Chart {
        name: "fig4_aluminum_methods".into(),
        title: "Fig 4: aluminum wing, divergence speed against sweep by method".into(),
        subtitle: subtitle(
            first,
            &[Field::SkinElement, Field::Symmetry, Field::Mach, Field::Params],
        ),
        panels: vec![Panel {
            title: String::new(),
            x_label: SWEEP_LABEL.into(),
            y_label: SPEED_LABEL.into(),
            series,
            y_from_zero: true,
            reference: None,
        }],
        top_label: None,
    })
}

/// Figs 11 and 12 (and their variants): the ratio against θ, one curve per sweep.
fn ratio_figures(ok: &[&CaseResult]) -> Vec<Chart> {
    let comp: Vec<&CaseResult> = ok
        .iter()
        .copied()
        .filter(|r| r.skin == SkinKind::Composite && r.layup.is_some() && r.fiber_deg.is_some())
        .collect();
    let mut out = Vec::new();
    for (_, layup_cases) in select::groups(&comp, &[Field::Layup]) {
        let Some(base) = select::baseline(&layup_cases, &[]).first().copied() else {
            continue;
        };
        let (stem, fig) = match base.layup {
            Some(LayupKind::Case1) => ("fig11_case1".to_string(), "Fig 11: "),
            Some(LayupKind::Case2) => ("fig12_case2".to_string(), "Fig 12: "),
            _ => (format!("ratio_{}", select::slug(base, &[Field::Layup])), ""),
        };
        let layup_text = match base.layup {
            Some(LayupKind::Case1) => "case 1 (10 plies at θ)".to_string(),
            Some(LayupKind::Case2) => "case 2 (7 plies at θ, one each at 90°, +45°, −45°)".to_string(),
            other => format!("layup {}", dash(&other)),
        };
        let mut configs = select::groups(&layup_cases, &FIELDS);
        // The baseline configuration first, then the others in case order.
        configs.sort_by_key(|(k, _)| *k != select::key(base, &FIELDS));
        for (_, cases) in configs {
            let first = cases[0];
            let diff = select::differing(first, base, &[]);
            let name = if diff.is_empty() {
                stem.clone()
            } else {
                format!("{stem}_{}", select::slug(first, &diff))
            };
            let series = sweep_groups(&cases)
                .into_iter()
                .map(|(sweep, at)| Series {
                    label: format!("Λ = {sweep}°"),
                    points: at
                        .iter()
                        .filter_map(|r| {
                            let th = r.fiber_deg?;
                            match (r.diverges, r.ratio) {
                                (false, _) => Some(Pt::NoDivergence(th)),
                                (true, Some(q)) => Some(Pt::Value(th, q)),
                                (true, None) => None,
                            }
                        })
                        .collect(),
                })
                .collect();
            out.push(Chart {
                name,
                title: format!("{fig}divergence speed ratio against fiber angle, {layup_text}"),
                subtitle: subtitle(first, &SETTING),
                panels: vec![Panel {
                    title: String::new(),
                    x_label: FIBER_LABEL.into(),
                    y_label: RATIO_LABEL.into(),
                    series,
                    y_from_zero: false,
                    reference: Some(1.0),
                }],
                top_label: None,
            });
        }
    }
    out
}

/// Cases grouped by sweep, in increasing sweep.
fn sweep_groups<'a>(cases: &[&'a CaseResult]) -> Vec<(f64, Vec<&'a CaseResult>)> {
    let mut out: Vec<(f64, Vec<&CaseResult>)> = Vec::new();
    for r in cases {
        match out.iter_mut().find(|(s, _)| *s == r.sweep_deg) {
            Some((_, v)) => v.push(r),
            None => out.push((r.sweep_deg, vec![r])),
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Fig 13: U_D against sweep at θ = 0, one curve per skin and layup.
fn fig13(ok: &[&CaseResult]) -> Option<Chart> {
    let zero: Vec<&CaseResult> = ok
        .iter()
        .copied()
        .filter(|r| select::at_zero_fiber(r) && matches!(r.skin, SkinKind::Composite | SkinKind::Aluminum))
        .collect();
    let free = [Field::Skin, Field::Layup];
    let chosen: Vec<Vec<&CaseResult>> = select::groups(&zero, &free)
        .into_iter()
        .map(|(_, g)| select::baseline(&g, &free))
        .filter(|g| !g.is_empty())
        .collect();
    let firsts: Vec<&CaseResult> = chosen.iter().map(|g| g[0]).collect();
    let first = *firsts.first()?;
    let differ = select::varying(&firsts, &SETTING);
    let fixed: Vec<Field> = SETTING.iter().copied().filter(|f| !differ.contains(f)).collect();
    let series = chosen
        .iter()
        .map(|g| {
            let who = match g[0].layup {
                None => g[0].skin.to_string(),
                Some(l) => format!("{}, {}", g[0].skin, Field::Layup.pretty(l.name())),
            };
            let label = if differ.is_empty() {
                who
            } else {
                format!("{who} ({})", select::label(g[0], &differ))
            };
            let mut pts = by_sweep(g);
            pts.sort_by(|a, b| x_of(a).total_cmp(&x_of(b)));
            Series { label, points: pts }
        })
        .collect();
    Some(Chart {
        name: "fig13_speed_vs_sweep".into(),
        title: "Fig 13: divergence speed against sweep at θ = 0".into(),
        subtitle: subtitle(first, &fixed),
        panels: vec![Panel {
            title: String::new(),
            x_label: SWEEP_LABEL.into(),
            y_label: SPEED_LABEL.into(),
            series,
            y_from_zero: true,
            reference: None,
        }],
        top_label: None,
    })
}

fn x_of(p: &Pt) -> f64 {
    match *p {
        Pt::Value(x, _) | Pt::NoDivergence(x) => x,
    }
}

/// The aero theories side by side: U_D, and U_D over the reference theory's.
fn aero_theories(ok: &[&CaseResult]) -> Option<Chart> {
    let theory = [Field::Aero, Field::Spline];
    let config: Vec<Field> = FIELDS.iter().copied().filter(|f| !theory.contains(f)).collect();
    let zero: Vec<&CaseResult> = ok.iter().copied().filter(|r| select::at_zero_fiber(r)).collect();
    let (_, cases) = select::groups(&zero, &config)
        .into_iter()
        .enumerate()
        .max_by_key(|(i, (_, g))| (select::groups(g, &theory).len(), std::cmp::Reverse(*i)))
        .map(|(_, g)| g)?;
    let theories = select::groups(&cases, &theory);
    if theories.len() < 2 {
        return None;
    }
    let reference = *select::baseline(&cases, &[]).first()?;
    let ref_key = select::key(reference, &theory);
    let ref_cases = &theories.iter().find(|(k, _)| *k == ref_key)?.1;
    let ref_speed = |sweep: f64| {
        ref_cases
            .iter()
            .find(|r| r.sweep_deg == sweep)
            .and_then(|r| if r.diverges { r.speed_fts } else { None })
    };
    let mut left = Vec::new();
    let mut right = Vec::new();
    for (_, g) in &theories {
        let label = select::label(g[0], &theory);
        let mut pts = by_sweep(g);
        pts.sort_by(|a, b| x_of(a).total_cmp(&x_of(b)));
        left.push(Series {
            label: label.clone(),
            points: pts,
        });
        let mut rel: Vec<Pt> = g
            .iter()
            .filter_map(|r| {
                let u0 = ref_speed(r.sweep_deg)?;
                match (r.diverges, r.speed_fts) {
                    (false, _) => Some(Pt::NoDivergence(r.sweep_deg)),
                    (true, Some(u)) => Some(Pt::Value(r.sweep_deg, u / u0)),
                    (true, None) => None,
                }
            })
            .collect();
        rel.sort_by(|a, b| x_of(a).total_cmp(&x_of(b)));
        right.push(Series { label, points: rel });
    }
    let who = match reference.layup {
        None => format!("{} wing", reference.skin),
        Some(l) => format!("{} wing, {} at θ = 0", reference.skin, Field::Layup.pretty(l.name())),
    };
    Some(Chart {
        name: "aero_theories".into(),
        title: format!("Aerodynamic theories side by side: {who}"),
        subtitle: subtitle(
            reference,
            &[Field::SkinElement, Field::Symmetry, Field::Mach, Field::Params],
        ),
        panels: vec![
            Panel {
                title: "divergence speed".into(),
                x_label: SWEEP_LABEL.into(),
                y_label: SPEED_LABEL.into(),
                series: left,
                y_from_zero: true,
                reference: None,
            },
            Panel {
                title: format!("relative to {}", select::label(reference, &theory)),
                x_label: SWEEP_LABEL.into(),
                y_label: "U_D / U_D(reference)".into(),
                series: right,
                y_from_zero: false,
                reference: Some(1.0),
            },
        ],
        top_label: None,
    })
}
