//! Rendering a backend-neutral [`Chart`] with plotters, to SVG text or to a PNG file.
//!
//! ```text
//!  ┌──────────────────────── title ─────────────────────────┬─────────┐
//!  │                        subtitle                        │         │
//!  ├─────────── panel 1 ───────────┬──────── panel 2 ───────┤ legend  │
//!  │  - - - - - no divergence - - -│ (markers at top edge)  │         │
//!  │   series: line + markers      │                        │         │
//!  └───────────────────────────────┴────────────────────────┴─────────┘
//! ```
//!
//! A case that does not diverge is an outlined triangle on a dashed line at the top edge of
//! its panel, labelled "no divergence"; it is never a number on the axis.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::OnceLock;

/// The font family every text uses (registered once from `epaint_default_fonts`).
pub(crate) const FONT: &str = "sans-serif";

/// One point of a series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Pt {
    /// A value at (x, y).
    Value(f64, f64),
    /// A case at x that does not diverge.
    NoDivergence(f64),
}

impl Pt {
    fn x(&self) -> f64 {
        match *self {
            Pt::Value(x, _) | Pt::NoDivergence(x) => x,
        }
    }
}

/// A curve with its legend label; its colour and marker follow its position in the chart.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub label: String,
    pub points: Vec<Pt>,
}

/// One set of axes.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Start the y axis at zero.
    pub y_from_zero: bool,
    /// A horizontal reference line (e.g. ratio 1).
    pub reference: Option<f64>,
}

/// A figure: a title, a subtitle, panels side by side and one legend.
#[derive(Debug, Clone)]
pub(crate) struct Chart {
    /// File stem.
    pub name: String,
    pub title: String,
    pub subtitle: String,
    pub panels: Vec<Panel>,
    /// What the markers at the top edge stand for (default "no divergence").
    pub top_label: Option<String>,
}

impl Chart {
    /// The top-edge markers' label.
    fn top_label(&self) -> &str {
        self.top_label.as_deref().unwrap_or("no divergence")
    }

    /// Pixel size: 760 px per panel plus the legend.
    pub(crate) fn size(&self) -> (u32, u32) {
        (760 * self.panels.len().max(1) as u32 + LEGEND_W, 600)
    }
}

const LEGEND_W: u32 = 280;
const TITLE_H: u32 = 72;

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
const GREY: RGBColor = RGBColor(110, 110, 110);

pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Write one figure as `<stem>.svg` and `<stem>.png` of `size` pixels into `dir`, each to a
/// temporary name renamed into place (a failed PNG leaves nothing); `svg` and `png` draw the
/// figure on each backend. Returns the paths.
pub(crate) fn write_svg_png(
    dir: &std::path::Path,
    stem: &str,
    size: (u32, u32),
    svg: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<(), String>,
    png: impl FnOnce(&DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<Vec<std::path::PathBuf>, String> {
    ensure_font()?;
    let svg_path = dir.join(format!("{stem}.svg"));
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        svg(&root)?;
    }
    wingdiv_core::fsio::write_atomic(&svg_path, text.as_bytes()).map_err(|e| e.to_string())?;
    let png_path = dir.join(format!("{stem}.png"));
    let tmp = wingdiv_core::fsio::temp_path(&png_path);
    {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        if let Err(e) = png(&root) {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    }
    wingdiv_core::fsio::commit_temp(&tmp, &png_path).map_err(|e| format!("{}: {e}", png_path.display()))?;
    Ok(vec![svg_path, png_path])
}

/// Register the font once; every later call returns the first outcome.
pub(crate) fn ensure_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .map_err(|_| "the built-in font (Ubuntu Light) could not be loaded".to_string())
    })
    .clone()
}

/// Draw `chart` on `root`.
pub(crate) fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, chart: &Chart) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (w, _) = root.dim_in_pixel();
    let (head, body) = root.split_vertically(TITLE_H);
    let centre = TextStyle::from((FONT, 26).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
    head.draw(&Text::new(chart.title.clone(), (w as i32 / 2, 10), centre.clone()))
        .map_err(e)?;
    let sub = TextStyle::from((FONT, 17).into_font())
        .color(&GREY)
        .pos(Pos::new(HPos::Center, VPos::Top));
    head.draw(&Text::new(chart.subtitle.clone(), (w as i32 / 2, 44), sub))
        .map_err(e)?;
    let (plots, legend) = body.split_horizontally(w - LEGEND_W);
    let areas = plots.split_evenly((1, chart.panels.len().max(1)));
    for (panel, area) in chart.panels.iter().zip(&areas) {
        draw_panel(area, panel, chart.top_label())?;
    }
    draw_legend(&legend, chart).map_err(e)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel, top: &str) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
    let xs: Vec<f64> = pts.clone().map(Pt::x).collect();
    let mut ys: Vec<f64> = pts
        .clone()
        .filter_map(|p| match *p {
            Pt::Value(_, y) if y.is_finite() => Some(y),
            _ => None,
        })
        .collect();
    ys.extend(panel.reference);
    let has_nd = pts.clone().any(|p| matches!(p, Pt::NoDivergence(_)));
    let (mut x0, mut x1) = min_max(&xs).unwrap_or((0.0, 1.0));
    let pad = ((x1 - x0) * 0.05).max(1.0);
    x0 -= pad;
    x1 += pad;
    let (lo, hi) = min_max(&ys).unwrap_or((0.0, 1.0));
    let lo = if panel.y_from_zero { 0.0_f64.min(lo) } else { lo };
    let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) * 0.2 };
    let y0 = if panel.y_from_zero { lo } else { lo - 0.08 * span };
    let y1 = hi + 0.08 * span + if has_nd { 0.14 * span } else { 0.0 };
    let nd_y = y1 - 0.05 * span;

    let mut builder = ChartBuilder::on(area);
    builder
        .margin(12)
        .margin_right(24)
        .x_label_area_size(52)
        .y_label_area_size(78);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, (FONT, 19));
    }
    let mut cc = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
    let y_digits = (1.0 - (y1 - y0).log10().floor()).clamp(0.0, 4.0) as usize;
    let x_fmt = |x: &f64| format!("{x:.0}");
    let y_fmt = move |y: &f64| format!("{y:.y_digits$}");
    cc.configure_mesh()
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 18))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(e)?;
    if let Some(r) = panel.reference {
        cc.draw_series(LineSeries::new([(x0, r), (x1, r)], GREY.stroke_width(1)))
            .map_err(e)?;
    }
    if has_nd {
        cc.draw_series(DashedLineSeries::new(
            [(x0, nd_y), (x1, nd_y)],
            6,
            5,
            GREY.stroke_width(1),
        ))
        .map_err(e)?;
        let style = TextStyle::from((FONT, 15).into_font())
            .color(&GREY)
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        cc.draw_series(std::iter::once(Text::new(
            top.to_string(),
            (x0 + 0.1 * pad, nd_y + 0.015 * span),
            style,
        )))
        .map_err(e)?;
    }
    let plot = cc.plotting_area();
    for (i, s) in panel.series.iter().enumerate() {
        let c = color(i);
        let mut sorted = s.points.clone();
        sorted.sort_by(|a, b| a.x().total_cmp(&b.x()));
        for seg in sorted.split(|p| matches!(p, Pt::NoDivergence(_))) {
            let line: Vec<(f64, f64)> = seg
                .iter()
                .filter_map(|p| match *p {
                    Pt::Value(x, y) => Some((x, y)),
                    Pt::NoDivergence(_) => None,
                })
                .collect();
            if line.len() > 1 {
                plot.draw(&PathElement::new(line, c.stroke_width(2))).map_err(e)?;
            }
        }
        for p in &sorted {
            match *p {
                Pt::Value(x, y) => marker(plot, (x, y), i, c.filled())?,
                Pt::NoDivergence(x) => no_divergence_marker(plot, (x, nd_y), c)?,
            }
        }
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let labels: Vec<&str> = chart
        .panels
        .first()
        .map(|p| p.series.iter().map(|s| s.label.as_str()).collect())
        .unwrap_or_default();
    let has_nd = chart
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.points)
        .any(|p| matches!(p, Pt::NoDivergence(_)));
    let text = TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = 70;
    for (i, label) in labels.iter().enumerate() {
        let c = color(i);
        area.draw(&PathElement::new(vec![(8, y), (48, y)], c.stroke_width(2)))?;
        marker(area, (28, y), i, c.filled()).map_err(|_| DrawingAreaErrorKind::LayoutError)?;
        area.draw(&Text::new(label.to_string(), (58, y), text.clone()))?;
        y += 28;
    }
    if has_nd {
        y += 10;
        no_divergence_marker(area, (28, y), GREY).map_err(|_| DrawingAreaErrorKind::LayoutError)?;
        area.draw(&Text::new(chart.top_label().to_string(), (58, y), text.clone()))?;
        let small = TextStyle::from((FONT, 13).into_font())
            .color(&GREY)
            .pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new("(drawn at the top edge)", (58, y + 18), small))?;
    }
    Ok(())
}

/// Series `i`'s marker at `at`: circle, triangle, square, diamond, cross, in turn.
fn marker<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    i: usize,
    style: ShapeStyle,
) -> Result<(), String> {
    let e = EmptyElement::at(at);
    let r = match i % 5 {
        0 => area.draw(&(e + Circle::new((0, 0), 5, style))),
        1 => area.draw(&(e + TriangleMarker::new((0, 0), 6, style))),
        2 => area.draw(&(e + Rectangle::new([(-4, -4), (4, 4)], style))),
        3 => area.draw(&(e + Polygon::new(vec![(0, -6), (6, 0), (0, 6), (-6, 0)], style))),
        _ => area.draw(&(e + Cross::new((0, 0), 5, style.stroke_width(2)))),
    };
    r.map_err(|e| e.to_string())
}

/// The "no divergence" marker: an upward triangle outlined in the series colour.
fn no_divergence_marker<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    c: RGBColor,
) -> Result<(), String> {
    let shape = vec![(0, -9), (8, 5), (-8, 5), (0, -9)];
    area.draw(&(EmptyElement::at(at) + PathElement::new(shape, c.stroke_width(2))))
        .map_err(|e| e.to_string())
}

fn min_max(v: &[f64]) -> Option<(f64, f64)> {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// The chart as SVG text.
pub(crate) fn svg(chart: &Chart) -> Result<String, String> {
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, chart.size()).into_drawing_area();
        draw(&root, chart)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(s)
}

/// Render the chart as a PNG file at `path` (the caller renames it into place).
pub(crate) fn png(chart: &Chart, path: &std::path::Path) -> Result<(), String> {
    let root = BitMapBackend::new(path, chart.size()).into_drawing_area();
    draw(&root, chart)?;
    root.present().map_err(|e| e.to_string())
}
