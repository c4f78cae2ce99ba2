//! The report's curves as CSV: each pipeline's confined and unconfined curves (recorded and
//! smoothed), the flow function and the bulk density at the levels, with the paper's points.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;

use crate::curves::{self, LEVELS_KPA};
use crate::pipeline::Outcome;

/// Writes `rows` as a CSV file with a header row.
pub fn write_csv<T: Serialize>(path: &Path, rows: impl IntoIterator<Item = T>) -> Result<()> {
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

/// Writes the curves of every pipeline, one CSV per curve.
pub fn write_curves(outcome: &Outcome, dir: &Path) -> Result<Vec<PathBuf>> {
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
