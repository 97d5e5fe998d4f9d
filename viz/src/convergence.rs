//! The convergence figure of an optimisation (`wingdiv optimize`): the objective against the
//! evaluation number, one line per run (starting point), with the limit as a reference line.

use crate::draw::{self, Chart, Panel, Pt, Series};
use std::path::{Path, PathBuf};

/// One run: its legend label and `(evaluation, value)` points.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceRun {
    /// Legend label (e.g. the starting point).
    pub label: String,
    /// `(evaluation, value)`, in evaluation order.
    pub points: Vec<(f64, f64)>,
}

/// Write `<stem>.svg` and `<stem>.png` into `dir`: `runs` against evaluation, `y_label` on
/// the value axis, a horizontal line at `limit` (e.g. the speed limit) when given.
pub fn write_convergence(
    dir: &Path,
    stem: &str,
    title: &str,
    subtitle: &str,
    y_label: &str,
    runs: &[ConvergenceRun],
    limit: Option<f64>,
) -> Result<Vec<PathBuf>, String> {
    let chart = Chart {
        name: stem.to_string(),
        title: title.to_string(),
        subtitle: subtitle.to_string(),
        panels: vec![Panel {
            title: String::new(),
            x_label: "evaluation".into(),
            y_label: y_label.to_string(),
            series: runs
                .iter()
                .map(|r| Series {
                    label: r.label.clone(),
                    points: r.points.iter().map(|&(x, y)| Pt::Value(x, y)).collect(),
                })
                .collect(),
            y_from_zero: false,
            reference: limit,
        }],
        top_label: None,
    };
    draw::write_svg_png(dir, stem, chart.size(), |r| figure(r, &chart), |r| figure(r, &chart))
}

fn figure<DB: plotters::prelude::DrawingBackend>(
    root: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<(), String> {
    draw::draw(root, chart)?;
    root.present().map_err(|e| e.to_string())
}
