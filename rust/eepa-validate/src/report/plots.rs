//! The report's plots: confined stress-strain, bulk density against stress, the four
//! unconfined compressions, the flow function; every pipeline in its role's colour (twins
//! dashed), with the paper's points.

use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::curves::{self, LEVELS_KPA};
use crate::pipeline::{Outcome, Role};
use crate::plot::{self, Chart, Mark, PlotSeries};

fn color_of(outcome: &Outcome, index: usize) -> (plotters::style::RGBColor, bool) {
    let p = &outcome.pipelines[index];
    match p.role {
        Role::Reference => (plot::REFERENCE_COLOR, false),
        Role::Other => {
            let k = outcome.pipelines[..index]
                .iter()
                .filter(|q| q.role == Role::Other)
                .count();
            (plot::OTHER_COLORS[k % plot::OTHER_COLORS.len()], false)
        }
        Role::Twin { .. } => {
            let k = outcome.pipelines[..index]
                .iter()
                .filter(|q| matches!(q.role, Role::Twin { .. }))
                .count();
            (plot::TWIN_COLORS[k % plot::TWIN_COLORS.len()], true)
        }
    }
}

fn series_for(
    outcome: &Outcome,
    index: usize,
    label: String,
    points: Vec<(f64, f64)>,
) -> PlotSeries {
    let (color, twin) = color_of(outcome, index);
    PlotSeries {
        label,
        color,
        mark: if twin {
            Mark::Dashed { width: 2 }
        } else {
            Mark::Line { width: 2 }
        },
        points,
        errors: Vec::new(),
    }
}

fn pipeline_title(outcome: &Outcome, index: usize) -> String {
    let p = &outcome.pipelines[index];
    match p.role {
        Role::Twin { .. } => format!("{} (noise floor)", p.label),
        _ => p.label.clone(),
    }
}

/// Writes the four plots into `dir`.
pub fn write_plots(outcome: &Outcome, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let title_tail = format!(
        "{} scale, model {}",
        outcome.config.scale,
        outcome.config.model.name()
    );
    let files = [
        dir.join("confined_stress_strain.png"),
        dir.join("bulk_density_stress.png"),
        dir.join("unconfined_stress_strain.png"),
        dir.join("flow_function.png"),
    ];
    confined_plot(outcome, &files[0], &title_tail)?;
    density_plot(outcome, &files[1], &title_tail)?;
    unconfined_plot(outcome, &files[2])?;
    flow_function_plot(outcome, &files[3], &title_tail)?;
    Ok(files.into())
}

/// The paper's DEM values and its experiment's means (± CoV) at the four levels.
fn paper_series(dem_label: &str, dem: [f64; 4], test: [f64; 4], test_cov: [f64; 4]) -> [PlotSeries; 2] {
    let levels: Vec<f64> = LEVELS_KPA.iter().map(|&l| l as f64).collect();
    [
        PlotSeries {
            label: dem_label.into(),
            color: plot::PAPER_DEM_COLOR,
            mark: Mark::Squares,
            points: levels.iter().zip(dem).map(|(&x, y)| (x, y)).collect(),
            errors: Vec::new(),
        },
        PlotSeries {
            label: "paper experiment (mean ± CoV)".into(),
            color: plot::PAPER_TEST_COLOR,
            mark: Mark::Triangles,
            points: levels.iter().zip(test).map(|(&x, y)| (x, y)).collect(),
            errors: test.iter().zip(test_cov).map(|(m, c)| m * c).collect(),
        },
    ]
}

/// Confined stress-strain, smoothed.
fn confined_plot(outcome: &Outcome, path: &Path, title_tail: &str) -> Result<()> {
    let window = outcome.config.window;
    let series = outcome
        .analyses
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let s = a.confined.smoothed(window);
            series_for(
                outcome,
                i,
                pipeline_title(outcome, i),
                s.x.iter()
                    .zip(&s.y)
                    .map(|(&x, &y)| (x, y / 1000.0))
                    .collect(),
            )
        })
        .collect();
    plot::write_chart(
        path,
        (1000, 700),
        &Chart {
            title: format!("Confined consolidation ({title_tail})"),
            x_label: "axial strain (H0 - h)/H0, H0 at 0.5 kPa".into(),
            y_label: "vertical stress, kPa".into(),
            series,
            from_zero: true,
            min_span: 0.0,
        },
    )
}

/// Bulk density against stress, with the paper's points.
fn density_plot(outcome: &Outcome, path: &Path, title_tail: &str) -> Result<()> {
    let window = outcome.config.window;
    let mut series: Vec<PlotSeries> = outcome
        .analyses
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let s = a.confined.stress_pa();
            let d = a.confined.bulk_density_kgm3();
            let smoothed_s = curves::moving_average(&s, window);
            let smoothed_d = curves::moving_average(&d, window);
            series_for(
                outcome,
                i,
                pipeline_title(outcome, i),
                smoothed_s
                    .iter()
                    .zip(&smoothed_d)
                    .filter(|(&s, _)| s >= 0.0)
                    .map(|(&s, &d)| (s / 1000.0, d))
                    .collect(),
            )
        })
        .collect();
    if let Some(p) = &outcome.paper {
        series.extend(paper_series("paper DEM", p.dem_density_kgm3, p.test_density_kgm3, p.test_density_cov));
    }
    plot::write_chart(
        path,
        (1000, 700),
        &Chart {
            title: format!("Bulk density in confined consolidation ({title_tail})"),
            x_label: "vertical stress, kPa".into(),
            y_label: "bulk density, kg/m³".into(),
            series,
            from_zero: false,
            min_span: 0.0,
        },
    )
}

/// The four unconfined compressions, a panel each.
fn unconfined_plot(outcome: &Outcome, path: &Path) -> Result<()> {
    let charts: Vec<Chart> = LEVELS_KPA
        .iter()
        .map(|&level| {
            let series = outcome
                .analyses
                .iter()
                .enumerate()
                .filter_map(|(i, a)| {
                    let c = a.level(level)?.unconfined.as_ref().ok()?;
                    let points = c
                        .smoothed
                        .x
                        .iter()
                        .zip(&c.smoothed.y)
                        .map(|(&x, &y)| (x, y / 1000.0))
                        .collect();
                    Some(series_for(
                        outcome,
                        i,
                        format!(
                            "{}: σc {:.2} kPa",
                            pipeline_title(outcome, i),
                            c.sigma_c_pa / 1000.0
                        ),
                        points,
                    ))
                })
                .collect();
            Chart {
                title: format!("Unconfined compression after {level} kPa"),
                x_label: "axial strain from the start of compression".into(),
                y_label: "axial stress, kPa".into(),
                series,
                from_zero: true,
                min_span: 0.0,
            }
        })
        .collect();
    plot::write_panels(path, (1400, 1000), 2, &charts)
}

/// The flow function (sigma_c against the consolidation stress), with the paper's points.
fn flow_function_plot(outcome: &Outcome, path: &Path, title_tail: &str) -> Result<()> {
    let mut series: Vec<PlotSeries> = Vec::new();
    for (i, a) in outcome.analyses.iter().enumerate() {
        let points: Vec<(f64, f64)> = a
            .levels
            .iter()
            .filter_map(|l| Some((l.level_kpa as f64, l.sigma_c_pa()? / 1000.0)))
            .collect();
        let mut s = series_for(outcome, i, pipeline_title(outcome, i), points.clone());
        series.push(s.clone());
        s.label = String::new();
        s.mark = Mark::Circles;
        series.push(s);
    }
    if let Some(p) = &outcome.paper {
        series.extend(paper_series("paper DEM (Table 2)", p.dem_sigma_c_kpa, p.test_sigma_c_kpa, p.test_sigma_c_cov));
    }
    plot::write_chart(
        path,
        (1000, 700),
        &Chart {
            title: format!("Flow function ({title_tail})"),
            x_label: "major consolidation stress σ1, kPa".into(),
            y_label: "unconfined yield strength σc, kPa".into(),
            series,
            from_zero: true,
            min_span: 0.0,
        },
    )
}
