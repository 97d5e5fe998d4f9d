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
    draw::ensure_font()?;
    let svg_path = dir.join(format!("{stem}.svg"));
    let text = draw::svg(&chart)?;
    wingdiv_core::fsio::write_atomic(&svg_path, text.as_bytes()).map_err(|e| e.to_string())?;
    let png_path = dir.join(format!("{stem}.png"));
    let tmp = wingdiv_core::fsio::temp_path(&png_path);
    if let Err(e) = draw::png(&chart, &tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    wingdiv_core::fsio::commit_temp(&tmp, &png_path).map_err(|e| e.to_string())?;
    Ok(vec![svg_path, png_path])
}
