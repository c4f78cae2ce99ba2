//! The points of a study as recorded in its output folder: where each one lives, read and
//! judged, each with its errors against its engine's reference; and the fills alone.

use std::path::{Path, PathBuf};

use crate::analysis::{analyse, Analysis, PipelineDirs};
use crate::engines::EngineKind;
use crate::packing::Packing;
use crate::records::read_log;
use crate::study::assess::{assess, assess_fill, timestep_warning, Status};
use crate::study::errors::Errors;
use crate::study::stages::{read_stages, StageRecord};
use crate::study::variants::{dt_us, sort_dedup, Knob, Variant, PAPER};

/// The fill-only points' folder name.
pub const FILL_ONLY: &str = "fill-alone";

/// One point of the study, analysed.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub engine: EngineKind,
    pub variant: String,
    pub knob: Option<Knob>,
    pub setting: String,
    pub dt_s: f64,
    pub status: Status,
    pub stages: Vec<StageRecord>,
    pub analysis: Option<Analysis>,
    /// Against the engine's reference (None for the reference's own failures).
    pub errors: Option<Errors>,
    /// The engine's own warning on the step, if it gave one (eepa-dem names the contact whose
    /// estimate the step exceeds).
    pub timestep_warning: Option<String>,
}

impl PointResult {
    /// CPU time of the stages, s.
    pub fn cpu_s(&self) -> f64 {
        self.stages.iter().map(|s| s.cpu_s).sum()
    }

    pub fn wall_s(&self) -> f64 {
        self.stages.iter().map(|s| s.wall_s).sum()
    }

    pub fn stable(&self) -> bool {
        self.status == Status::Stable
    }

    pub fn sigma_c_pa(&self, level: u32) -> Option<f64> {
        self.analysis.as_ref()?.level(level)?.sigma_c_pa()
    }

    pub fn density_kgm3(&self, level: u32) -> Option<f64> {
        self.analysis.as_ref()?.level(level)?.bulk_density_kgm3
    }
}

/// The folder of a point.
pub fn point_dir(runs: &Path, engine: EngineKind, variant: &str, dt_s: f64) -> PathBuf {
    runs.join(engine.name())
        .join(variant)
        .join(format!("dt_{}us", dt_us(dt_s)))
}

/// The steps of the `dt_<D>us` folders in `dir`, s.
pub fn recorded_dts(dir: &Path) -> Vec<f64> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    entries
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            let us: f64 = name.strip_prefix("dt_")?.strip_suffix("us")?.parse().ok()?;
            (us.is_finite() && us > 0.0).then_some(us * 1e-6)
        })
        .collect()
}

/// Reads and judges every planned or recorded point of `variants` in `engines`, then computes
/// each one's errors against its engine's reference.
pub fn collect(
    runs: &Path,
    engines: &[EngineKind],
    variants: &[Variant],
    spheres: usize,
    window: usize,
) -> Vec<PointResult> {
    let mut points = Vec::new();
    for &engine in engines {
        for v in variants {
            // The planned steps and any recorded by an earlier study into the same folder.
            let mut dts = v.dts.clone();
            dts.extend(recorded_dts(&runs.join(engine.name()).join(&v.name)));
            sort_dedup(&mut dts);
            for &dt in &dts {
                let dir = point_dir(runs, engine, &v.name, dt);
                let stages = read_stages(&dir.join("stages.csv")).unwrap_or_default();
                let status = if stages.is_empty() {
                    match std::fs::read_to_string(dir.join("skipped.txt")) {
                        Ok(why) => Status::Skipped { why: why.trim().to_owned() },
                        Err(_) => Status::Missing,
                    }
                } else {
                    assess(&dir, &stages, spheres, dt)
                };
                let label = format!("{}/{}/dt {} us", engine.name(), v.name, dt_us(dt));
                let analysis = if stages.is_empty() {
                    None
                } else {
                    analyse(&label, &PipelineDirs::nested(&dir), window).ok()
                };
                points.push(PointResult {
                    engine,
                    variant: v.name.clone(),
                    knob: v.knob,
                    setting: v.setting.clone(),
                    dt_s: dt,
                    status,
                    stages,
                    analysis,
                    errors: None,
                    timestep_warning: timestep_warning(&read_log(&dir.join("consolidate").join("log.consolidate"))),
                });
            }
        }
    }
    attach_errors(&mut points);
    points
}

/// The reference of each engine: its paper variant at the smallest stable step.
pub fn reference_index(points: &[PointResult], engine: EngineKind) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.engine == engine && p.variant == PAPER && p.stable() && p.analysis.is_some())
        .min_by(|a, b| a.1.dt_s.total_cmp(&b.1.dt_s))
        .map(|(i, _)| i)
}

/// Fills in every point's errors against its engine's reference.
pub fn attach_errors(points: &mut [PointResult]) {
    let engines: Vec<EngineKind> = {
        let mut e: Vec<EngineKind> = points.iter().map(|p| p.engine).collect();
        e.sort();
        e.dedup();
        e
    };
    for engine in engines {
        let Some(r) = reference_index(points, engine) else { continue };
        let reference = points[r].analysis.clone().expect("the reference has an analysis");
        // An unstable run's numbers are not results: no errors for it.
        for p in points.iter_mut().filter(|p| p.engine == engine && p.stable()) {
            p.errors = p.analysis.as_ref().map(|a| Errors::between(&reference, a));
        }
    }
}

/// The folder of a fill-only point.
pub fn fill_point_dir(runs: &Path, engine: EngineKind, dt_s: f64) -> PathBuf {
    runs.join(engine.name()).join(FILL_ONLY).join(format!("dt_{}us", dt_us(dt_s)))
}

/// One fill-only point: in.fill at `dt_s`.
#[derive(Debug, Clone)]
pub struct FillPoint {
    pub engine: EngineKind,
    pub dt_s: f64,
    pub status: Status,
    pub cpu_s: f64,
    /// As-filled bulk density of its packing, kg/m^3.
    pub density_kgm3: Option<f64>,
}

/// Reads the fill-only points of `engines`.
pub fn collect_fills(runs: &Path, engines: &[EngineKind], spheres: usize, mould_area_m2: f64) -> Vec<FillPoint> {
    let mut out = Vec::new();
    for &engine in engines {
        let mut dts = recorded_dts(&runs.join(engine.name()).join(FILL_ONLY));
        sort_dedup(&mut dts);
        for dt in dts {
            let dir = fill_point_dir(runs, engine, dt);
            let record = read_stages(&dir.join("stages.csv")).ok().and_then(|r| r.into_iter().next());
            let (status, cpu_s) = match &record {
                Some(r) => (assess_fill(&dir, r, dt, spheres), r.cpu_s),
                None => match std::fs::read_to_string(dir.join("skipped.txt")) {
                    Ok(why) => (Status::Skipped { why: why.trim().to_owned() }, 0.0),
                    Err(_) => (Status::Missing, 0.0),
                },
            };
            let density_kgm3 = Packing::read(&dir.join("packing.data")).ok().map(|p| p.bulk_density_kgm3(mould_area_m2));
            out.push(FillPoint { engine, dt_s: dt, status, cpu_s, density_kgm3 });
        }
    }
    out
}
