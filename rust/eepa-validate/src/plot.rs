//! PNG plots with plotters' bitmap backend. Text is drawn with a font compiled into the binary
//! (DejaVu Sans, `assets/`), through plotters' `ab_glyph` feature: no system font library or
//! font file is needed at run time.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        if plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_err() {
            panic!("the compiled-in DejaVu Sans is not a valid font");
        }
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    Line { width: u32 },
    Dashed { width: u32 },
    Circles,
    Triangles,
    Squares,
}

/// One series of a chart: a line, or markers with optional vertical error bars.
#[derive(Debug, Clone)]
pub struct PlotSeries {
    pub label: String,
    pub color: RGBColor,
    pub mark: Mark,
    pub points: Vec<(f64, f64)>,
    /// Half-height of an error bar at each point (markers only; empty: none).
    pub errors: Vec<f64>,
}

impl PlotSeries {
    pub fn line(
        label: impl Into<String>,
        color: RGBColor,
        width: u32,
        points: Vec<(f64, f64)>,
    ) -> PlotSeries {
        PlotSeries {
            label: label.into(),
            color,
            mark: Mark::Line { width },
            points,
            errors: Vec::new(),
        }
    }
}

/// A chart's texts and series.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<PlotSeries>,
    /// Force the ranges' lower ends to 0.
    pub from_zero: bool,
    /// Smallest span of each axis in data units (1 on a log10 chart is a decade), so that
    /// points which nearly coincide do not stretch to the frame's corners; 0 for none.
    pub min_span: f64,
}

/// The colours of the pipelines: reference, other engines, then twins.
pub const REFERENCE_COLOR: RGBColor = RGBColor(31, 119, 180);
pub const OTHER_COLORS: [RGBColor; 3] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
pub const TWIN_COLORS: [RGBColor; 3] = [
    RGBColor(120, 120, 120),
    RGBColor(170, 170, 170),
    RGBColor(90, 90, 90),
];
pub const PAPER_DEM_COLOR: RGBColor = RGBColor(0, 0, 0);
pub const PAPER_TEST_COLOR: RGBColor = RGBColor(255, 127, 14);

fn range(values: impl Iterator<Item = f64> + Clone, from_zero: bool, min_span: f64) -> (f64, f64) {
    let finite = values.filter(|v| v.is_finite());
    let mut lo = finite.clone().fold(f64::INFINITY, f64::min);
    let mut hi = finite.fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < min_span {
        let mid = 0.5 * (lo + hi);
        (lo, hi) = (mid - 0.5 * min_span, mid + 0.5 * min_span);
    }
    let lo = if from_zero { lo.min(0.0) } else { lo };
    let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
    (
        if from_zero && lo >= 0.0 {
            lo
        } else {
            lo - 0.05 * span
        },
        hi + 0.05 * span,
    )
}

fn draw_chart<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &Chart) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("plotting {}: {e}", chart.title);
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = chart.series.iter().flat_map(|s| {
        s.points.iter().enumerate().flat_map(move |(i, p)| {
            let e = s.errors.get(i).copied().unwrap_or(0.0);
            [p.1 - e, p.1 + e]
        })
    });
    let (x0, x1) = range(xs, chart.from_zero, chart.min_span);
    let (y0, y1) = range(ys.collect::<Vec<_>>().into_iter(), chart.from_zero, chart.min_span);
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for s in &chart.series {
        let color = s.color;
        let legend_style = color.stroke_width(3);
        let drawn = match s.mark {
            Mark::Line { width } => ctx
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(width),
                ))
                .map_err(err)?,
            Mark::Dashed { width } => ctx
                .draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    6,
                    4,
                    color.stroke_width(width),
                ))
                .map_err(err)?,
            Mark::Circles | Mark::Triangles | Mark::Squares => {
                if !s.errors.is_empty() {
                    ctx.draw_series(s.points.iter().zip(&s.errors).map(|(&(x, y), &e)| {
                        ErrorBar::new_vertical(x, y - e, y, y + e, color.stroke_width(2), 10)
                    }))
                    .map_err(err)?;
                }
                let at = s.points.iter().map(|&(x, y)| EmptyElement::at((x, y)));
                match s.mark {
                    Mark::Circles => {
                        ctx.draw_series(at.map(|e| e + Circle::new((0, 0), 6, color.filled())))
                    }
                    Mark::Triangles => ctx.draw_series(
                        at.map(|e| e + TriangleMarker::new((0, 0), 8, color.filled())),
                    ),
                    _ => ctx.draw_series(
                        at.map(|e| e + Rectangle::new([(-6, -6), (6, 6)], color.filled())),
                    ),
                }
                .map_err(err)?
            }
        };
        if s.label.is_empty() {
            continue;
        }
        let drawn = drawn.label(&s.label);
        match s.mark {
            Mark::Line { .. } | Mark::Dashed { .. } => {
                drawn.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], legend_style)
                });
            }
            Mark::Circles => {
                drawn.legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
            }
            Mark::Triangles => {
                drawn.legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, color.filled()));
            }
            Mark::Squares => {
                drawn.legend(move |(x, y)| {
                    Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], color.filled())
                });
            }
        }
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Draws one chart into a PNG of `size` pixels.
pub fn write_chart(path: &Path, size: (u32, u32), chart: &Chart) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    draw_chart(&root, chart)?;
    root.present()
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))?;
    Ok(())
}

/// Draws charts in a grid of `columns` into one PNG.
pub fn write_panels(path: &Path, size: (u32, u32), columns: usize, charts: &[Chart]) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let rows = charts.len().div_ceil(columns.max(1));
    let panels = root.split_evenly((rows, columns.max(1)));
    for (chart, area) in charts.iter().zip(panels.iter()) {
        draw_chart(area, chart)?;
    }
    root.present()
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::range;

    #[test]
    fn nearly_equal_points_get_the_minimum_span_around_them() {
        let (lo, hi) = range([-0.76, -0.725].into_iter(), false, 1.0);
        assert!(hi - lo >= 1.0, "span {}", hi - lo);
        assert!(lo < -0.76 && hi > -0.725);
        assert!(((lo + hi) / 2.0 - (-0.7425)).abs() < 1e-12, "centred on the points");
    }

    #[test]
    fn a_wide_range_is_only_padded() {
        let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
        let wide = range([0.0, 10.0].into_iter(), false, 1.0);
        assert!(close(wide, (-0.5, 10.5)), "{wide:?}");
        let narrow_without_minimum = range([0.0, 0.1].into_iter(), false, 0.0);
        assert!(close(narrow_without_minimum, (-0.005, 0.105)), "{narrow_without_minimum:?}");
    }
}
