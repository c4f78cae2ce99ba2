//! The report folder: a CSV per curve (`curve_files`), the PNG plots (`plots`),
//! quantities.csv and summary.md (`summary`).

mod curve_files;
mod plots;
mod summary;

use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::compare::ratio;
use crate::pipeline::Outcome;
use curve_files::write_csv;

pub use summary::summary_markdown;

/// The files a report consists of.
#[derive(Debug, Clone)]
pub struct ReportFiles {
    pub summary: PathBuf,
    pub curves: Vec<PathBuf>,
    pub plots: Vec<PathBuf>,
    pub quantities: PathBuf,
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

/// Writes the whole report into the outcome's output folder.
pub fn write_report(outcome: &Outcome) -> Result<ReportFiles> {
    let out = &outcome.config.out;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let curves = curve_files::write_curves(outcome, &out.join("curves"))?;
    let plots = plots::write_plots(outcome, &out.join("plots"))?;
    let quantities = out.join("quantities.csv");
    write_csv(&quantities, quantity_rows(outcome))?;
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

/// quantities.csv: one row per quantity and compared engine (one per quantity when there is
/// none), with the twins' differences and the family's floor.
fn quantity_rows(outcome: &Outcome) -> Vec<QuantityRow<'_>> {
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
    rows
}
