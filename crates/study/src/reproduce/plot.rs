//! Figures as plain data, drawn with plotters to SVG and PNG. A figure is a grid of
//! panels (x–y charts, bar charts, confusion matrices); the study's figures only fill
//! them with numbers.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use crate::error::StudyError;

/// How a series is drawn.
#[derive(Debug, Clone, Serialize)]
pub enum Mark {
    /// A solid line through the points.
    Line,
    /// A dashed line through the points.
    Dashed,
    /// A marker at each point.
    Points,
    /// A marker at each point with a vertical bar `[low, high]`, one per point.
    ErrorBars(Vec<(f64, f64)>),
}

/// One series of an x–y panel.
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// The points `(x, y)`; non-finite ones are left out.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub mark: Mark,
}

/// A panel of a figure.
#[derive(Debug, Clone, Serialize)]
pub enum Panel {
    /// An x–y chart.
    Xy {
        /// Caption.
        title: String,
        /// Axis descriptions.
        x_label: String,
        /// Axis descriptions.
        y_label: String,
        /// The series, each in its own colour.
        series: Vec<Series>,
    },
    /// Horizontal bars with a value and a spread each, largest first.
    Bars {
        /// Caption.
        title: String,
        /// Axis description of the values.
        x_label: String,
        /// `(name, value, spread)` per bar.
        bars: Vec<(String, f64, f64)>,
    },
    /// A 2×2 confusion matrix.
    Confusion {
        /// Caption.
        title: String,
        /// `[[tn, fp], [fn, tp]]`.
        counts: [[usize; 2]; 2],
    },
}

/// A grid of panels.
#[derive(Debug, Clone, Serialize)]
pub struct Figure {
    /// File stem, e.g. `fig20`.
    pub name: String,
    /// Rows and columns of the grid.
    pub grid: (usize, usize),
    /// Pixel size of one panel.
    pub panel_size: (u32, u32),
    /// The panels, row by row.
    pub panels: Vec<Panel>,
}

const FONT: &str = "sans-serif";

/// The first TrueType font found: `PANHEAD_FONT`, then common system paths.
fn font_bytes() -> Option<Vec<u8>> {
    let mut paths: Vec<PathBuf> = std::env::var_os("PANHEAD_FONT")
        .map(PathBuf::from)
        .into_iter()
        .collect();
    paths.extend(
        [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
            "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
            "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
            "/Library/Fonts/Arial.ttf",
            "/System/Library/Fonts/Supplemental/Arial.ttf",
            "C:\\Windows\\Fonts\\arial.ttf",
        ]
        .map(PathBuf::from),
    );
    paths.iter().find_map(|p| std::fs::read(p).ok())
}

/// Registers the figures' font once; an error says how to provide one.
pub fn register_font() -> Result<(), StudyError> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| match font_bytes() {
        Some(bytes) => {
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_ok()
        }
        None => false,
    });
    if ok {
        Ok(())
    } else {
        Err(StudyError::Usage(
            "figures need a TrueType font for their text and none was found: install one \
             (Debian: fonts-dejavu-core) or set PANHEAD_FONT to a .ttf file"
                .into(),
        ))
    }
}

/// Writes `figure` as `dir/NAME.svg` and `dir/NAME.png` (each through a temporary name);
/// returns the two paths.
pub fn write(figure: &Figure, dir: &Path) -> Result<[PathBuf; 2], StudyError> {
    register_font()?;
    let (w, h) = (
        figure.panel_size.0 * figure.grid.1 as u32,
        figure.panel_size.1 * figure.grid.0 as u32,
    );
    let fail = |path: &Path, e: String| StudyError::Input {
        path: path.to_path_buf(),
        line: 0,
        message: format!("figure could not be drawn: {e}"),
    };
    let svg = dir.join(format!("{}.svg", figure.name));
    let png = dir.join(format!("{}.png", figure.name));
    let tmp_svg = dir.join(format!(".{}.tmp.svg", figure.name));
    let tmp_png = dir.join(format!(".{}.tmp.png", figure.name));
    draw(
        figure,
        SVGBackend::new(&tmp_svg, (w, h)).into_drawing_area(),
    )
    .map_err(|e| fail(&svg, e))?;
    draw(
        figure,
        BitMapBackend::new(&tmp_png, (w, h)).into_drawing_area(),
    )
    .map_err(|e| fail(&png, e))?;
    for (tmp, path) in [(&tmp_svg, &svg), (&tmp_png, &png)] {
        std::fs::rename(tmp, path).map_err(|source| StudyError::Io {
            path: path.clone(),
            source,
        })?;
    }
    Ok([svg, png])
}

fn colour(k: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
    ];
    C[k % C.len()]
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn draw<DB: DrawingBackend>(figure: &Figure, root: DrawingArea<DB, Shift>) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let areas = root.split_evenly(figure.grid);
    for (panel, area) in figure.panels.iter().zip(&areas) {
        match panel {
            Panel::Xy {
                title,
                x_label,
                y_label,
                series,
            } => xy(area, title, x_label, y_label, series)?,
            Panel::Bars {
                title,
                x_label,
                bars,
            } => bar_panel(area, title, x_label, bars)?,
            Panel::Confusion { title, counts } => confusion(area, title, counts)?,
        }
    }
    root.present().map_err(err)
}

/// `[lo, hi]` of `values` widened by 5 % (and to a unit width when flat).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

fn xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let xs = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = range(series.iter().flat_map(|s| {
        let bars: Vec<f64> = match &s.mark {
            Mark::ErrorBars(b) => b.iter().flat_map(|&(l, h)| [l, h]).collect(),
            _ => Vec::new(),
        };
        s.points.iter().map(|p| p.1).chain(bars)
    }));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 17))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(62)
        .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for (k, s) in series.iter().enumerate() {
        let c = colour(k);
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(finite).collect();
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 18, y)], c);
        match &s.mark {
            Mark::Line => chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(err)?
                .label(&s.label)
                .legend(legend),
            Mark::Dashed => chart
                .draw_series(DashedLineSeries::new(pts, 6, 4, c.stroke_width(2)))
                .map_err(err)?
                .label(&s.label)
                .legend(legend),
            Mark::Points => chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(err)?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 3, c.filled())),
            Mark::ErrorBars(bars) => {
                let with: Vec<((f64, f64), (f64, f64))> = s
                    .points
                    .iter()
                    .zip(bars)
                    .filter(|(p, b)| finite(p) && finite(b))
                    .map(|(p, b)| (*p, *b))
                    .collect();
                chart
                    .draw_series(with.iter().map(|&((x, y), (lo, hi))| {
                        ErrorBar::new_vertical(x, lo, y, hi, c.stroke_width(2), 10)
                    }))
                    .map_err(err)?;
                chart
                    .draw_series(with.iter().map(|&(p, _)| Circle::new(p, 4, c.filled())))
                    .map_err(err)?
                    .label(&s.label)
                    .legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()))
            }
        };
    }
    if series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT, 12))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

fn bar_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    bars: &[(String, f64, f64)],
) -> Result<(), String> {
    let n = bars.len().max(1) as f64;
    let hi = bars
        .iter()
        .map(|b| b.1 + b.2)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let lo = bars
        .iter()
        .map(|b| b.1 - b.2)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min);
    let span = if hi > lo { hi - lo } else { 1.0 };
    // Room on the right for the names written after each bar.
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 17))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(10)
        .build_cartesian_2d(lo - 0.02 * span..hi + 0.9 * span, -0.6..n - 0.4)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_labels(0)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    let c = colour(0);
    for (i, (name, v, s)) in bars.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        let y = n - 1.0 - i as f64;
        chart
            .draw_series([Rectangle::new(
                [(0.0, y - 0.35), (*v, y + 0.35)],
                c.filled(),
            )])
            .map_err(err)?;
        if s.is_finite() && *s > 0.0 {
            chart
                .draw_series([PathElement::new(vec![(v - s, y), (v + s, y)], BLACK)])
                .map_err(err)?;
        }
        chart
            .draw_series([Text::new(
                name.clone(),
                (v.max(0.0) + s.max(0.0) + 0.02 * span, y + 0.25),
                (FONT, 12),
            )])
            .map_err(err)?;
    }
    Ok(())
}

fn confusion<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    counts: &[[usize; 2]; 2],
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 17))
        .margin(12)
        .build_cartesian_2d(-0.9..2.0, 0.0..2.5)
        .map_err(err)?;
    let row_total = |r: usize| (counts[r][0] + counts[r][1]).max(1) as f64;
    let text = |s: String, at: (f64, f64)| Text::new(s, at, (FONT, 13));
    for (r, truth) in ["healthy", "faulty"].iter().enumerate() {
        // Row 0 (true healthy) on top, as the paper draws Fig. 22.
        let y = 1.0 - r as f64;
        chart
            .draw_series([text(format!("true {truth}"), (-0.85, y + 0.55))])
            .map_err(err)?;
        for p in 0..2 {
            let share = counts[r][p] as f64 / row_total(r);
            let correct = r == p;
            let base = if correct { colour(0) } else { colour(3) };
            chart
                .draw_series([
                    Rectangle::new(
                        [(p as f64, y), (p as f64 + 1.0, y + 1.0)],
                        base.mix(0.15 + 0.75 * share).filled(),
                    ),
                    Rectangle::new([(p as f64, y), (p as f64 + 1.0, y + 1.0)], BLACK),
                ])
                .map_err(err)?;
            chart
                .draw_series([text(
                    format!("{} ({:.1} %)", counts[r][p], 100.0 * share),
                    (p as f64 + 0.12, y + 0.58),
                )])
                .map_err(err)?;
        }
    }
    for (p, name) in ["pred. healthy", "pred. faulty"].iter().enumerate() {
        chart
            .draw_series([text(name.to_string(), (p as f64 + 0.15, 2.35))])
            .map_err(err)?;
    }
    Ok(())
}
