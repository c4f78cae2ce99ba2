//! The report folder: a CSV per curve, the PNG plots, quantities.csv and summary.md.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;

use crate::analysis::Analysis;
use crate::compare::{ratio, Family};
use crate::curves::{self, LEVELS_KPA};
use crate::pipeline::{NoiseMethod, Outcome, Role, PERTURBATION_M};
use crate::plot::{self, Chart, Mark, PlotSeries};

/// The files a report consists of.
#[derive(Debug, Clone)]
pub struct ReportFiles {
    pub summary: PathBuf,
    pub curves: Vec<PathBuf>,
    pub plots: Vec<PathBuf>,
    pub quantities: PathBuf,
}

fn write_csv<T: Serialize>(path: &Path, rows: impl IntoIterator<Item = T>) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

#[derive(Serialize)]
struct ConfinedRow {
    time_s: f64,
    platen_z_m: f64,
    strain: f64,
    stress_pa: f64,
    bulk_density_kgm3: f64,
}

#[derive(Serialize)]
struct UnconfinedRow {
    time_s: f64,
    platen_z_m: f64,
    strain: f64,
    stress_pa: f64,
}

#[derive(Serialize)]
struct SmoothedRow {
    strain: f64,
    stress_pa: f64,
}

#[derive(Serialize)]
struct FlowRow<'a> {
    source: &'a str,
    sigma1_kpa: f64,
    sigma_c_kpa: Option<f64>,
    sigma_c_cov: Option<f64>,
}

#[derive(Serialize)]
struct DensityRow<'a> {
    source: &'a str,
    state: String,
    stress_kpa: f64,
    bulk_density_kgm3: Option<f64>,
    cov: Option<f64>,
}

#[derive(Serialize)]
struct QuantityRow<'a> {
    family: String,
    quantity: &'a str,
    twin_relative_differences: String,
    family_floor: Option<f64>,
    other: &'a str,
    cross_relative_difference: Option<f64>,
    floor_units: Option<f64>,
    notes: String,
}

/// Writes the curves of every pipeline, one CSV per curve.
fn write_curves(outcome: &Outcome, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for a in &outcome.analyses {
        let d = dir.join(&a.label);
        std::fs::create_dir_all(&d)?;
        let path = d.join("confined.csv");
        write_csv(
            &path,
            a.confined
                .records
                .iter()
                .zip(&a.confined.strain)
                .map(|(r, &strain)| ConfinedRow {
                    time_s: r.time_s,
                    platen_z_m: r.platen_z_m,
                    strain,
                    stress_pa: r.stress_pa,
                    bulk_density_kgm3: r.bulk_density_kgm3,
                }),
        )?;
        files.push(path);
        let smoothed = a.confined.smoothed(a.window);
        let path = d.join("confined_smoothed.csv");
        write_csv(
            &path,
            smoothed
                .x
                .iter()
                .zip(&smoothed.y)
                .map(|(&strain, &stress_pa)| SmoothedRow { strain, stress_pa }),
        )?;
        files.push(path);
        for l in &a.levels {
            let Ok(c) = &l.unconfined else { continue };
            let path = d.join(format!("unconfined_{}.csv", l.level_kpa));
            write_csv(
                &path,
                c.records[c.start..]
                    .iter()
                    .zip(&c.strain)
                    .map(|(r, &strain)| UnconfinedRow {
                        time_s: r.time_s,
                        platen_z_m: r.platen_z_m,
                        strain,
                        stress_pa: r.stress_pa,
                    }),
            )?;
            files.push(path);
            let path = d.join(format!("unconfined_{}_smoothed.csv", l.level_kpa));
            write_csv(
                &path,
                c.smoothed
                    .x
                    .iter()
                    .zip(&c.smoothed.y)
                    .map(|(&strain, &stress_pa)| SmoothedRow { strain, stress_pa }),
            )?;
            files.push(path);
        }
    }
    let mut flow = Vec::new();
    let mut density = Vec::new();
    for a in &outcome.analyses {
        density.push(DensityRow {
            source: &a.label,
            state: "initial".into(),
            stress_kpa: curves::INITIAL_DENSITY_STRESS_PA / 1000.0,
            bulk_density_kgm3: a.initial_density_kgm3,
            cov: None,
        });
        for l in &a.levels {
            flow.push(FlowRow {
                source: &a.label,
                sigma1_kpa: l.level_kpa as f64,
                sigma_c_kpa: l.sigma_c_pa().map(|s| s / 1000.0),
                sigma_c_cov: None,
            });
            density.push(DensityRow {
                source: &a.label,
                state: format!("{} kPa", l.level_kpa),
                stress_kpa: l.level_kpa as f64,
                bulk_density_kgm3: l.bulk_density_kgm3,
                cov: None,
            });
        }
    }
    if let Some(p) = &outcome.paper {
        for (i, &level) in LEVELS_KPA.iter().enumerate() {
            let sigma1 = level as f64;
            flow.push(FlowRow {
                source: "paper DEM",
                sigma1_kpa: sigma1,
                sigma_c_kpa: Some(p.dem_sigma_c_kpa[i]),
                sigma_c_cov: None,
            });
            flow.push(FlowRow {
                source: "paper experiment",
                sigma1_kpa: sigma1,
                sigma_c_kpa: Some(p.test_sigma_c_kpa[i]),
                sigma_c_cov: Some(p.test_sigma_c_cov[i]),
            });
            density.push(DensityRow {
                source: "paper DEM",
                state: format!("{level} kPa"),
                stress_kpa: sigma1,
                bulk_density_kgm3: Some(p.dem_density_kgm3[i]),
                cov: None,
            });
            density.push(DensityRow {
                source: "paper experiment",
                state: format!("{level} kPa"),
                stress_kpa: sigma1,
                bulk_density_kgm3: Some(p.test_density_kgm3[i]),
                cov: Some(p.test_density_cov[i]),
            });
        }
    }
    let path = dir.join("flow_function.csv");
    write_csv(&path, flow)?;
    files.push(path);
    let path = dir.join("bulk_density_levels.csv");
    write_csv(&path, density)?;
    files.push(path);
    Ok(files)
}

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

fn write_plots(outcome: &Outcome, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut files = Vec::new();
    let window = outcome.config.window;
    let title_tail = format!(
        "{} scale, model {}",
        outcome.config.scale,
        outcome.config.model.name()
    );

    // Confined stress-strain.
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
    let path = dir.join("confined_stress_strain.png");
    plot::write_chart(
        &path,
        (1000, 700),
        &Chart {
            title: format!("Confined consolidation ({title_tail})"),
            x_label: "axial strain (H0 - h)/H0, H0 at 0.5 kPa".into(),
            y_label: "vertical stress, kPa".into(),
            series,
            from_zero: true,
            min_span: 0.0,
        },
    )?;
    files.push(path);

    // Bulk density against stress, with the paper's points.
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
        let levels: Vec<f64> = LEVELS_KPA.iter().map(|&l| l as f64).collect();
        series.push(PlotSeries {
            label: "paper DEM".into(),
            color: plot::PAPER_DEM_COLOR,
            mark: Mark::Squares,
            points: levels
                .iter()
                .zip(p.dem_density_kgm3)
                .map(|(&x, y)| (x, y))
                .collect(),
            errors: Vec::new(),
        });
        series.push(PlotSeries {
            label: "paper experiment (mean ± CoV)".into(),
            color: plot::PAPER_TEST_COLOR,
            mark: Mark::Triangles,
            points: levels
                .iter()
                .zip(p.test_density_kgm3)
                .map(|(&x, y)| (x, y))
                .collect(),
            errors: p
                .test_density_kgm3
                .iter()
                .zip(p.test_density_cov)
                .map(|(m, c)| m * c)
                .collect(),
        });
    }
    let path = dir.join("bulk_density_stress.png");
    plot::write_chart(
        &path,
        (1000, 700),
        &Chart {
            title: format!("Bulk density in confined consolidation ({title_tail})"),
            x_label: "vertical stress, kPa".into(),
            y_label: "bulk density, kg/m³".into(),
            series,
            from_zero: false,
            min_span: 0.0,
        },
    )?;
    files.push(path);

    // The four unconfined compressions.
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
    let path = dir.join("unconfined_stress_strain.png");
    plot::write_panels(&path, (1400, 1000), 2, &charts)?;
    files.push(path);

    // Flow function.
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
        let levels: Vec<f64> = LEVELS_KPA.iter().map(|&l| l as f64).collect();
        series.push(PlotSeries {
            label: "paper DEM (Table 2)".into(),
            color: plot::PAPER_DEM_COLOR,
            mark: Mark::Squares,
            points: levels
                .iter()
                .zip(p.dem_sigma_c_kpa)
                .map(|(&x, y)| (x, y))
                .collect(),
            errors: Vec::new(),
        });
        series.push(PlotSeries {
            label: "paper experiment (mean ± CoV)".into(),
            color: plot::PAPER_TEST_COLOR,
            mark: Mark::Triangles,
            points: levels
                .iter()
                .zip(p.test_sigma_c_kpa)
                .map(|(&x, y)| (x, y))
                .collect(),
            errors: p
                .test_sigma_c_kpa
                .iter()
                .zip(p.test_sigma_c_cov)
                .map(|(m, c)| m * c)
                .collect(),
        });
    }
    let path = dir.join("flow_function.png");
    plot::write_chart(
        &path,
        (1000, 700),
        &Chart {
            title: format!("Flow function ({title_tail})"),
            x_label: "major consolidation stress σ1, kPa".into(),
            y_label: "unconfined yield strength σc, kPa".into(),
            series,
            from_zero: true,
            min_span: 0.0,
        },
    )?;
    files.push(path);
    Ok(files)
}

fn percent(x: Option<f64>) -> String {
    x.map(|v| format!("{:+.1} %", 100.0 * v))
        .unwrap_or_else(|| "–".into())
}

fn fixed(x: Option<f64>, digits: usize) -> String {
    x.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "–".into())
}

fn units(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_infinite() => "∞".into(),
        Some(v) => format!("{v:.2}"),
        None => "–".into(),
    }
}

fn rel(value: Option<f64>, reference: f64) -> Option<f64> {
    value.map(|v| (v - reference) / reference)
}

fn goal_mark(d: Option<f64>, tolerance: f64) -> &'static str {
    match d {
        Some(d) if d.abs() <= tolerance => " ✓",
        Some(_) => " ✗",
        None => "",
    }
}

/// Engines and non-twin pipelines in report order.
fn engines_shown(outcome: &Outcome) -> Vec<&Analysis> {
    outcome
        .pipelines
        .iter()
        .zip(&outcome.analyses)
        .filter(|(p, _)| !matches!(p.role, Role::Twin { .. }))
        .map(|(_, a)| a)
        .collect()
}

/// The markdown summary.
pub fn summary_markdown(outcome: &Outcome) -> String {
    let c = &outcome.config;
    let shown = engines_shown(outcome);
    let others = outcome.others();
    let twins = outcome.twins();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Uniaxial consolidation test: {} scale, model `{}`\n",
        c.scale,
        c.model.name()
    );
    let verdict = if others.is_empty() {
        "no second engine: nothing to compare (noise floor only)".to_string()
    } else if outcome.pass {
        format!("**PASS**: every quantity family's cross-engine difference is within K = {} noise floors", c.k)
    } else {
        let failed: Vec<String> = outcome
            .verdicts
            .iter()
            .filter(|v| !v.pass)
            .map(|v| v.family.to_string())
            .collect();
        format!("**FAIL** (K = {}): {}", c.k, failed.join(", "))
    };
    let _ = writeln!(md, "Verdict: {verdict}.\n");
    let noise = match c.noise {
        NoiseMethod::Perturb => format!(
            "{} twin{} started from the shared packing with every sphere moved by {:.0e} m",
            twins.len(),
            if twins.len() == 1 { "" } else { "s" },
            PERTURBATION_M
        ),
        NoiseMethod::Np2 => {
            "the same engine under another MPI domain decomposition (-np 1 against -np 2)".into()
        }
    };
    let _ = writeln!(
        md,
        "Reference engine `{}`; compared: {}; noise floor: {}.\n",
        outcome.reference().label,
        if others.is_empty() {
            "none".into()
        } else {
            others
                .iter()
                .map(|a| format!("`{}`", a.label))
                .collect::<Vec<_>>()
                .join(", ")
        },
        noise
    );

    let _ = writeln!(
        md,
        "Decks: `{}` (scale-{}.in).\n",
        c.decks().display(),
        c.scale
    );

    // sigma_c table.
    let _ = writeln!(md, "## Unconfined yield strength σc (kPa)\n");
    let mut header = String::from("| consolidation | ");
    for a in &shown {
        let _ = write!(header, "{} | ", a.label);
    }
    header.push_str("paper DEM | paper experiment (± CoV) |");
    for a in &shown {
        let _ = write!(header, " {} vs paper DEM |", a.label);
    }
    let _ = writeln!(md, "{header}");
    let _ = writeln!(md, "|{}", "---|".repeat(3 + 2 * shown.len()));
    for (i, &level) in LEVELS_KPA.iter().enumerate() {
        let mut row = format!("| {level} kPa | ");
        let values: Vec<Option<f64>> = shown
            .iter()
            .map(|a| {
                a.level(level)
                    .and_then(|l| l.sigma_c_pa())
                    .map(|s| s / 1000.0)
            })
            .collect();
        for v in &values {
            let _ = write!(row, "{} | ", fixed(*v, 2));
        }
        match &outcome.paper {
            Some(p) => {
                let _ = write!(
                    row,
                    "{:.2} | {:.2} ± {:.2} |",
                    p.dem_sigma_c_kpa[i],
                    p.test_sigma_c_kpa[i],
                    p.test_sigma_c_kpa[i] * p.test_sigma_c_cov[i]
                );
                for v in &values {
                    let d = rel(*v, p.dem_sigma_c_kpa[i]);
                    let _ = write!(row, " {}{} |", percent(d), goal_mark(d, 0.10));
                }
            }
            None => {
                row.push_str("– | – |");
                row.push_str(&" – |".repeat(shown.len()));
            }
        }
        let _ = writeln!(md, "{row}");
    }
    let _ = writeln!(
        md,
        "\n✓/✗: within the issue's goal of 10 % of the paper's DEM.\n"
    );

    // Density table.
    let _ = writeln!(md, "## Bulk density (kg/m³)\n");
    let _ = writeln!(md, "{}", header.replace("| consolidation |", "| state |"));
    let _ = writeln!(md, "|{}", "---|".repeat(3 + 2 * shown.len()));
    // (state, each engine's value, the paper's DEM value and experimental mean and CoV)
    type DensityLine = (String, Vec<Option<f64>>, Option<(f64, Option<(f64, f64)>)>);
    let mut rows: Vec<DensityLine> = Vec::new();
    rows.push((
        "initial (at 3 kPa)".into(),
        shown.iter().map(|a| a.initial_density_kgm3).collect(),
        outcome
            .paper
            .as_ref()
            .and_then(|p| p.dem_initial_density_kgm3)
            .map(|d| (d, None)),
    ));
    for (i, &level) in LEVELS_KPA.iter().enumerate() {
        rows.push((
            format!("{level} kPa"),
            shown
                .iter()
                .map(|a| a.level(level).and_then(|l| l.bulk_density_kgm3))
                .collect(),
            outcome.paper.as_ref().map(|p| {
                (
                    p.dem_density_kgm3[i],
                    Some((p.test_density_kgm3[i], p.test_density_cov[i])),
                )
            }),
        ));
    }
    for (state, values, paper) in rows {
        let mut row = format!("| {state} | ");
        for v in &values {
            let _ = write!(row, "{} | ", fixed(*v, 0));
        }
        match paper {
            Some((dem, test)) => {
                let test = test
                    .map(|(m, cov)| format!("{m:.0} ± {:.0}", m * cov))
                    .unwrap_or_else(|| "–".into());
                let _ = write!(row, "{dem:.0} | {test} |");
                for v in &values {
                    let d = rel(*v, dem);
                    let _ = write!(row, " {}{} |", percent(d), goal_mark(d, 0.02));
                }
            }
            None => {
                row.push_str("– | – |");
                row.push_str(&" – |".repeat(values.len()));
            }
        }
        let _ = writeln!(md, "{row}");
    }
    if let Some(d) = outcome.fill.packing_density_kgm3 {
        let _ = writeln!(
            md,
            "\nAs filled, from the packing itself (shared by every engine): {d:.0} kg/m³ \
             ({} spheres, total mass / (π R² · top of the highest sphere = {:.3} mm)).",
            outcome.fill.spheres,
            outcome.fill.top_m.unwrap_or(f64::NAN) * 1000.0
        );
    }
    if let Some(end) = &outcome.fill.end {
        let _ = writeln!(
            md,
            "The fill's settling ended {} at t = {} s with kinetic energy {:.3e} J.",
            if end.by_time_cap {
                "by the time cap"
            } else {
                "below the kinetic-energy limit"
            },
            end.time_s,
            end.kinetic_energy_j
        );
    }
    let _ = writeln!(
        md,
        "\n✓/✗: within the issue's goal of 2 % of the paper's DEM.\n"
    );

    // Noise floor.
    let _ = writeln!(md, "## Noise floor and cross-engine difference\n");
    let _ = writeln!(
        md,
        "Relative differences to the reference: scalars (x − x_ref)/x_ref; curves RMS(curve − curve_ref)/max(curve_ref). \
         The floor of a family is the RMS of the twins' differences over the family's quantities; \
         a family passes when the RMS of the cross-engine differences over it is at most K = {} floors.\n",
        c.k
    );
    let mut head = String::from("| quantity | twin − base |");
    for o in &others {
        let _ = write!(
            head,
            " {} − {} | in floor units |",
            o.label,
            outcome.reference().label
        );
    }
    let _ = writeln!(md, "{head}");
    let _ = writeln!(md, "|---|---|{}", "---|---|".repeat(others.len()));
    for d in &outcome.diffs {
        let floor = outcome
            .verdicts
            .iter()
            .find(|v| v.family == d.family)
            .and_then(|v| v.floor);
        // Curve differences are RMS values: no sign.
        let show = |x: Option<f64>| match d.family {
            Family::ConfinedCurve | Family::UnconfinedCurves => {
                percent(x).trim_start_matches('+').to_string()
            }
            _ => percent(x),
        };
        let twins: Vec<String> = d.twins.iter().map(|t| show(Some(*t))).collect();
        let mut row = format!(
            "| {} | {} |",
            d.name,
            if twins.is_empty() {
                "–".into()
            } else {
                twins.join(", ")
            }
        );
        for x in &d.cross {
            let _ = write!(
                row,
                " {} | {} |",
                show(*x),
                units(x.and_then(|x| Some(ratio(x, floor?))))
            );
        }
        let _ = writeln!(md, "{row}");
    }
    let _ = writeln!(md);
    let mut head = String::from("| family | noise floor (samples) |");
    for o in &others {
        let _ = write!(head, " {} RMS difference | ratio |", o.label);
    }
    head.push_str(" pass |");
    let _ = writeln!(md, "{head}");
    let _ = writeln!(md, "|---|---|{}---|", "---|---|".repeat(others.len()));
    for v in &outcome.verdicts {
        let mut row = format!(
            "| {} | {} ({}) |",
            v.family,
            percent(v.floor).trim_start_matches('+'),
            v.samples
        );
        for (x, r) in v.cross_rms.iter().zip(&v.ratio) {
            let _ = write!(
                row,
                " {} | {} |",
                percent(*x).trim_start_matches('+'),
                units(*r)
            );
        }
        let _ = write!(
            row,
            " {} |",
            if others.is_empty() {
                "–"
            } else if v.pass {
                "yes"
            } else {
                "**no**"
            }
        );
        let _ = writeln!(md, "{row}");
    }
    let mut notes: Vec<&String> = outcome.diffs.iter().flat_map(|d| &d.notes).collect();
    notes.sort();
    notes.dedup();
    if !notes.is_empty() {
        let _ = writeln!(md, "\nValues left out:\n");
        for n in notes {
            let _ = writeln!(md, "- {n}");
        }
    }

    // Deck cross-check.
    let _ = writeln!(md, "\n## The decks' own numbers (cross-check)\n");
    let _ = writeln!(md, "| pipeline | level | deck: level reached, density kg/m³ | deck: chunk-mean peak kPa | harness σc kPa |");
    let _ = writeln!(md, "|---|---|---|---|---|");
    for a in &outcome.analyses {
        for l in &a.levels {
            let reached = a
                .levels_reached
                .iter()
                .find(|r| r.level_kpa == l.level_kpa)
                .map(|r| r.bulk_density_kgm3);
            let _ = writeln!(
                md,
                "| {} | {} kPa | {} | {} | {} |",
                a.label,
                l.level_kpa,
                fixed(reached, 0),
                fixed(l.deck_peak.map(|p| p.peak_stress_pa / 1000.0), 2),
                fixed(l.sigma_c_pa().map(|s| s / 1000.0), 2)
            );
        }
    }

    let _ = writeln!(md, "\n## Definitions\n");
    let _ = writeln!(
        md,
        "- Confined strain ε = (H0 − h)/H0, H0 the platen height where the stress first exceeds {} kPa (interpolated); h the platen height (the sample height: the base is z = 0). The confined curve ends where the platen first moves up.\n\
         - Bulk density at a level: the recorded density (mass / (π R² h)) interpolated at the first crossing of that stress; initial density at the first crossing of {} kPa.\n\
         - Unconfined strain ε = (h_start − h)/h_start, h_start the platen height where it turns from lifting (unloading) to pressing.\n\
         - σc: the maximum of the compression stress smoothed by a centred moving average of {} recorded points; the deck stops a compression once the sample has failed (its chunk-mean stress 20 % below its maximum, 2 % strain past it); a run that stopped within {} smoothed points of its maximum recorded no failure, and one whose maximum is below {} % of the consolidation stress never loaded the sample: their σc is left out.\n\
         - Curves are compared after the same smoothing, interpolated on {} strain points from 0 to the smaller of the two curves' last strains.",
        curves::ONSET_STRESS_PA / 1000.0,
        curves::INITIAL_DENSITY_STRESS_PA / 1000.0,
        c.window,
        c.window,
        curves::MIN_STRENGTH_FRACTION * 100.0,
        curves::GRID_POINTS
    );

    // Runs.
    let _ = writeln!(md, "\n## Runs and wall times\n");
    let _ = writeln!(md, "| pipeline | stage | np | wall time, s | exit | |");
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for r in &outcome.runs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            r.pipeline,
            r.stage,
            r.np,
            if r.wall_s.is_finite() {
                format!("{:.1}", r.wall_s)
            } else {
                "–".into()
            },
            r.exit,
            if r.reused { "reused" } else { "" }
        );
    }
    // Runs reused without a record of their wall time count as nothing.
    let total: f64 = outcome
        .runs
        .iter()
        .map(|r| r.wall_s)
        .filter(|w| w.is_finite())
        .fold(0.0, |sum, w| sum + w);
    let _ = writeln!(
        md,
        "\nSum of the runs' wall times: {total:.0} s (up to {} run at once).",
        c.cores
    );
    let _ = writeln!(md, "\n## Commands\n\n```sh\n{}\n", c.invocation);
    for r in &outcome.runs {
        let _ = writeln!(md, "{}", r.command);
    }
    let _ = writeln!(md, "```\n");

    // Engines.
    let _ = writeln!(md, "## Engines\n");
    for p in &outcome.pipelines {
        let a = outcome.analyses.iter().find(|a| a.label == p.label);
        let banners = a.map(|a| a.banners.join("; ")).unwrap_or_default();
        let _ = writeln!(
            md,
            "- `{}`: {} — `{}`; np {}; {}",
            p.label,
            p.engine.description,
            p.engine.program_line(),
            p.np,
            if banners.is_empty() {
                "no version banner in its logs".into()
            } else {
                banners
            }
        );
    }
    if !outcome.fill.banners.is_empty() {
        let _ = writeln!(md, "- fill: {}", outcome.fill.banners.join("; "));
    }
    match (&outcome.paper, &outcome.paper_error) {
        (Some(p), _) => {
            let _ = writeln!(
                md,
                "\nThe paper's numbers: {}.",
                p.sources
                    .iter()
                    .map(|s| format!("`{}`", s.display()))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        (None, Some(e)) => {
            let _ = writeln!(md, "\nThe paper's numbers could not be read: {e}");
        }
        _ => {}
    }
    if !outcome.problems.is_empty() {
        let _ = writeln!(md, "\n## Problems\n");
        for p in &outcome.problems {
            let _ = writeln!(md, "- {p}");
        }
    }
    let _ = writeln!(
        md,
        "\n## Files\n\n- `curves/<pipeline>/confined.csv`, `confined_smoothed.csv`, `unconfined_L.csv`, `unconfined_L_smoothed.csv`; `curves/flow_function.csv`, `curves/bulk_density_levels.csv`\n\
         - `plots/confined_stress_strain.png`, `bulk_density_stress.png`, `unconfined_stress_strain.png`, `flow_function.png`\n\
         - `quantities.csv` (every difference), `runs.csv` (every run), `runs/` (the engines' own outputs and logs)"
    );
    md
}

/// Writes the whole report into the outcome's output folder.
pub fn write_report(outcome: &Outcome) -> Result<ReportFiles> {
    let out = &outcome.config.out;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let curves = write_curves(outcome, &out.join("curves"))?;
    let plots = write_plots(outcome, &out.join("plots"))?;
    let quantities = out.join("quantities.csv");
    let others = outcome.others();
    let mut rows = Vec::new();
    for d in &outcome.diffs {
        let floor = outcome
            .verdicts
            .iter()
            .find(|v| v.family == d.family)
            .and_then(|v| v.floor);
        let twins = d
            .twins
            .iter()
            .map(|t| format!("{t:.6e}"))
            .collect::<Vec<_>>()
            .join(";");
        let notes = d.notes.join("; ");
        if others.is_empty() {
            rows.push(QuantityRow {
                family: d.family.to_string(),
                quantity: &d.name,
                twin_relative_differences: twins.clone(),
                family_floor: floor,
                other: "",
                cross_relative_difference: None,
                floor_units: None,
                notes: notes.clone(),
            });
        }
        for (o, x) in others.iter().zip(&d.cross) {
            rows.push(QuantityRow {
                family: d.family.to_string(),
                quantity: &d.name,
                twin_relative_differences: twins.clone(),
                family_floor: floor,
                other: &o.label,
                cross_relative_difference: *x,
                floor_units: x.and_then(|x| Some(ratio(x, floor?))),
                notes: notes.clone(),
            });
        }
    }
    write_csv(&quantities, rows)?;
    let summary = out.join("summary.md");
    std::fs::write(&summary, summary_markdown(outcome))
        .with_context(|| format!("writing {}", summary.display()))?;
    Ok(ReportFiles {
        summary,
        curves,
        plots,
        quantities,
    })
}
