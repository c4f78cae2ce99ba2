//! The study's plots: each error against the cost (log-log, one panel per error), and sigma_c
//! against the step.

use std::path::Path;

use anyhow::Result;
use plotters::style::RGBColor;

use crate::curves::LEVELS_KPA;
use crate::engines::Engine;
use crate::plot::{self, Chart, Mark, PlotSeries};
use crate::study::conclusions::noise_floor;
use crate::study::errors::Errors;
use crate::study::points::PointResult;
use crate::study::run::StudyOutcome;
use crate::study::variants::{Knob, PAPER, TWIN};

/// One colour per engine, in the order of the study's engines.
const COLORS: [RGBColor; 3] = [plot::REFERENCE_COLOR, plot::OTHER_COLORS[0], plot::OTHER_COLORS[1]];
/// Markers: the paper sweep's, then one per knob.
const MARKS: [Mark; 3] = [Mark::Circles, Mark::Triangles, Mark::Squares];

/// One of a point's errors.
type Getter = fn(&Errors) -> Option<f64>;

/// The errors plotted, each with its panel's name.
const FAMILIES: [(&str, Getter); 4] = [
    ("sigma_c (max over levels)", |e| e.sigma_c_max),
    ("bulk density (RMS)", |e| e.bulk_density),
    ("confined curve", |e| e.confined_curve),
    ("unconfined curves (RMS)", |e| e.unconfined_curves),
];

fn log10_points(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.log10(), y.log10()))
        .collect()
}

/// error_vs_cost.png: a panel per error family.
pub fn error_vs_cost(o: &StudyOutcome, path: &Path) -> Result<()> {
    let charts: Vec<Chart> = FAMILIES
        .iter()
        .map(|&(title, get)| Chart {
            title: format!("error of {title}"),
            x_label: "log10 CPU time of a point, s".into(),
            y_label: "log10 relative error".into(),
            series: o
                .engines
                .iter()
                .enumerate()
                .flat_map(|(k, engine)| engine_error_series(o, engine, COLORS[k % COLORS.len()], get))
                .collect(),
            from_zero: false,
            min_span: 1.0,
        })
        .collect();
    plot::write_panels(path, (1600, 1200), 2, &charts)
}

/// (CPU time, error) of an engine's stable non-twin points that `keep`, ordered as given.
fn cost_error(o: &StudyOutcome, engine: &Engine, get: Getter, keep: impl Fn(&PointResult) -> bool) -> Vec<(f64, f64)> {
    o.points
        .iter()
        .filter(|p| p.engine == engine.kind && p.stable() && p.variant != TWIN && keep(p))
        .filter_map(|p| Some((p.cpu_s(), get(p.errors.as_ref()?)?)))
        .collect()
}

/// One engine's series in an error panel: the paper sweep as a line with circles, each knob's
/// points as markers, the noise floor as a dashed line across the sweep's costs.
fn engine_error_series(o: &StudyOutcome, engine: &Engine, color: RGBColor, get: Getter) -> Vec<PlotSeries> {
    let mut series = Vec::new();
    let mut sweep = cost_error(o, engine, get, |p| p.variant == PAPER);
    sweep.sort_by(|a, b| a.0.total_cmp(&b.0));
    series.push(PlotSeries::line(format!("{} paper set-up, dt sweep", engine.kind.name()), color, 2, log10_points(&sweep)));
    series.push(PlotSeries { label: String::new(), color, mark: Mark::Circles, points: log10_points(&sweep), errors: Vec::new() });
    for (m, knob) in [Knob::Skin, Knob::WallStiffness, Knob::Rolling].iter().enumerate() {
        let pts = cost_error(o, engine, get, |p| p.variant != PAPER && p.knob == Some(*knob));
        if !pts.is_empty() {
            series.push(PlotSeries {
                label: format!("{} {}", engine.kind.name(), knob.name()),
                color,
                mark: MARKS[(m + 1) % MARKS.len()],
                points: log10_points(&pts),
                errors: Vec::new(),
            });
        }
    }
    series.extend(noise_floor_series(o, engine, color, get, &sweep));
    series
}

/// The engine's noise floor of one error, across the costs of its paper sweep.
fn noise_floor_series(o: &StudyOutcome, engine: &Engine, color: RGBColor, get: Getter, sweep: &[(f64, f64)]) -> Option<PlotSeries> {
    let (_, floor) = noise_floor(&o.points, engine.kind)?;
    let y = get(&floor).filter(|y| *y > 0.0)?;
    let xs: Vec<f64> = sweep.iter().map(|p| p.0).filter(|x| *x > 0.0).collect();
    let lo = xs.iter().copied().reduce(f64::min)?;
    let hi = xs.iter().copied().reduce(f64::max)?;
    Some(PlotSeries {
        label: format!("{} noise floor", engine.kind.name()),
        color,
        mark: Mark::Dashed { width: 1 },
        points: vec![(lo.log10(), y.log10()), (hi.log10(), y.log10())],
        errors: Vec::new(),
    })
}

/// sigma_c_vs_dt.png: the paper variant's sigma_c at each level against the step.
pub fn sigma_c_vs_dt(o: &StudyOutcome, path: &Path) -> Result<()> {
    let mut series = Vec::new();
    for (k, engine) in o.engines.iter().enumerate() {
        for (j, &level) in LEVELS_KPA.iter().enumerate() {
            let mut pts: Vec<(f64, f64)> = o
                .points
                .iter()
                .filter(|p| p.engine == engine.kind && p.variant == PAPER && p.stable())
                .filter_map(|p| Some((p.dt_s * 1e6, p.sigma_c_pa(level)? / 1000.0)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let color = COLORS[k % COLORS.len()];
            series.push(PlotSeries {
                label: if j == 0 { format!("{} (20, 40, 60, 80 kPa)", engine.kind.name()) } else { String::new() },
                color,
                mark: if k == 0 { Mark::Line { width: 2 } } else { Mark::Dashed { width: 2 } },
                points: pts.clone(),
                errors: Vec::new(),
            });
            series.push(PlotSeries { label: String::new(), color, mark: MARKS[k % MARKS.len()], points: pts, errors: Vec::new() });
        }
    }
    plot::write_chart(
        path,
        (1000, 700),
        &Chart {
            title: "sigma_c against the time step (paper set-up)".into(),
            x_label: "dt, us".into(),
            y_label: "sigma_c, kPa".into(),
            series,
            from_zero: true,
            min_span: 0.0,
        },
    )
}
