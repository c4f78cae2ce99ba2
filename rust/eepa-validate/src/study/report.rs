//! The study's report files: study.csv (one row per point), study.md and the plots.

use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::study::markdown::markdown;
use crate::study::plots;
use crate::study::points::PointResult;
use crate::study::run::StudyOutcome;

/// One row of study.csv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRow {
    pub engine: String,
    pub variant: String,
    pub knob: String,
    pub setting: String,
    pub dt_us: f64,
    pub status: String,
    pub failure: String,
    pub cpu_s: f64,
    pub wall_s: f64,
    pub sigma_c_20_pa: Option<f64>,
    pub sigma_c_40_pa: Option<f64>,
    pub sigma_c_60_pa: Option<f64>,
    pub sigma_c_80_pa: Option<f64>,
    pub density_80_kgm3: Option<f64>,
    pub err_sigma_c_20: Option<f64>,
    pub err_sigma_c_40: Option<f64>,
    pub err_sigma_c_60: Option<f64>,
    pub err_sigma_c_80: Option<f64>,
    pub err_sigma_c_max: Option<f64>,
    pub err_bulk_density_rms: Option<f64>,
    pub err_confined_curve: Option<f64>,
    pub err_unconfined_curves_rms: Option<f64>,
    pub missing: String,
}

pub fn rows(points: &[PointResult]) -> Vec<StudyRow> {
    points
        .iter()
        .map(|p| {
            let e = p.errors.clone().unwrap_or_default();
            let sc = |k: usize| e.sigma_c.get(k).copied().flatten();
            StudyRow {
                engine: p.engine.name().into(),
                variant: p.variant.clone(),
                knob: p.knob.map(|k| k.name().to_string()).unwrap_or_default(),
                setting: p.setting.clone(),
                dt_us: p.dt_s * 1e6,
                status: p.status.label().into(),
                failure: p.status.detail(),
                cpu_s: p.cpu_s(),
                wall_s: p.wall_s(),
                sigma_c_20_pa: p.sigma_c_pa(20),
                sigma_c_40_pa: p.sigma_c_pa(40),
                sigma_c_60_pa: p.sigma_c_pa(60),
                sigma_c_80_pa: p.sigma_c_pa(80),
                density_80_kgm3: p.density_kgm3(80),
                err_sigma_c_20: sc(0),
                err_sigma_c_40: sc(1),
                err_sigma_c_60: sc(2),
                err_sigma_c_80: sc(3),
                err_sigma_c_max: e.sigma_c_max,
                err_bulk_density_rms: e.bulk_density,
                err_confined_curve: e.confined_curve,
                err_unconfined_curves_rms: e.unconfined_curves,
                missing: e.missing.join("; "),
            }
        })
        .collect()
}

/// Writes study.csv, study.md and the plots.
pub fn write_report(o: &StudyOutcome) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(o.config.out.join("plots"))?;
    let csv_path = o.config.out.join("study.csv");
    let mut w = csv::Writer::from_path(&csv_path).with_context(|| format!("writing {}", csv_path.display()))?;
    for r in rows(&o.points) {
        w.serialize(r)?;
    }
    w.flush()?;
    let md = o.config.out.join("study.md");
    std::fs::write(&md, markdown(o))?;
    let plot_a = o.config.out.join("plots").join("error_vs_cost.png");
    plots::error_vs_cost(o, &plot_a)?;
    let plot_b = o.config.out.join("plots").join("sigma_c_vs_dt.png");
    plots::sigma_c_vs_dt(o, &plot_b)?;
    Ok(vec![csv_path, md, plot_a, plot_b])
}
