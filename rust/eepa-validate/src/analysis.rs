//! One pipeline's outputs (consolidation, then the four unconfined compressions) turned into the
//! test's quantities.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::curves::{
    ConfinedCurve, FailureState, UnconfinedCurve, INITIAL_DENSITY_STRESS_PA, LEVELS_KPA,
};
use crate::records::{self, LevelReached, UnconfinedPeak};

/// Where one pipeline's files are.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineDirs {
    /// Holds consolidation.txt and log.consolidate.
    pub consolidate: PathBuf,
    /// Holds unconfined_L.txt and log.unconfined_L, per level.
    pub unconfined: BTreeMap<u32, PathBuf>,
}

impl PipelineDirs {
    /// Everything in one folder (how the decks lay it out with a single `-var out DIR`).
    pub fn flat(dir: &Path) -> PipelineDirs {
        PipelineDirs {
            consolidate: dir.to_path_buf(),
            unconfined: LEVELS_KPA.iter().map(|&l| (l, dir.to_path_buf())).collect(),
        }
    }

    /// The harness's layout: ROOT/consolidate and ROOT/unconfined_L.
    pub fn nested(root: &Path) -> PipelineDirs {
        PipelineDirs {
            consolidate: root.join("consolidate"),
            unconfined: LEVELS_KPA
                .iter()
                .map(|&l| (l, root.join(format!("unconfined_{l}"))))
                .collect(),
        }
    }
}

/// What one consolidation level gave.
#[derive(Debug, Clone)]
pub struct LevelResult {
    pub level_kpa: u32,
    /// Bulk density at the first crossing of the level in consolidation.txt, kg/m^3; or, when
    /// the records end before that crossing (the deck checks the level between two records and
    /// stops after the last level), the density the deck printed when it saved the level.
    pub bulk_density_kgm3: Option<f64>,
    /// Whether `bulk_density_kgm3` is the deck's printed value rather than the interpolation.
    pub density_from_log: bool,
    /// Confined strain at that crossing.
    pub strain: Option<f64>,
    /// The unconfined compression from this level, or why there is none.
    pub unconfined: Result<UnconfinedCurve, String>,
    /// The deck's own printed chunk-mean peak (for cross-checking, not used in comparisons).
    pub deck_peak: Option<UnconfinedPeak>,
}

impl LevelResult {
    /// sigma_c, Pa: the largest (smoothed) stress of the recorded compression, as the paper
    /// defines the unconfined yield strength (the maximum force recorded). A ductile sample that
    /// is still at its maximum when the deck's strain cap stops it counts with that maximum
    /// (the paper's DEM samples were ductile too); one the platen never loaded does not.
    pub fn sigma_c_pa(&self) -> Option<f64> {
        match &self.unconfined {
            Ok(c) if matches!(c.failure, FailureState::Failed | FailureState::StoppedAtPeak) => Some(c.sigma_c_pa),
            _ => None,
        }
    }

    /// What is special about sigma_c at this level, if anything: why it is missing, or that the
    /// sample was still at its maximum when the run stopped.
    pub fn sigma_c_problem(&self) -> Option<String> {
        match &self.unconfined {
            Err(e) => Some(e.clone()),
            Ok(c) if c.failure == FailureState::StoppedAtPeak => Some(format!(
                "ductile at {} kPa: the run stopped at strain {:.4} still at its smoothed maximum ({:.0} Pa at strain {:.4}), taken as sigma_c",
                self.level_kpa,
                c.strain.last().copied().unwrap_or(0.0),
                c.sigma_c_pa,
                c.strain_at_peak
            )),
            Ok(c) if c.failure == FailureState::NeverLoaded => Some(format!(
                "the compression from {} kPa stopped at strain {:.4} before the platen loaded the sample (smoothed maximum {:.0} Pa, below 1 % of the consolidation stress): the deck's stopping criterion fired on a noise peak",
                self.level_kpa,
                c.strain.last().copied().unwrap_or(0.0),
                c.sigma_c_pa
            )),
            Ok(_) => None,
        }
    }
}

/// One pipeline, analysed.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub label: String,
    pub confined: ConfinedCurve,
    /// Bulk density at the first crossing of 3 kPa, kg/m^3.
    pub initial_density_kgm3: Option<f64>,
    pub levels: Vec<LevelResult>,
    /// The deck's `consolidation: L kPa reached ...` lines.
    pub levels_reached: Vec<LevelReached>,
    /// Engine banners found in the logs.
    pub banners: Vec<String>,
    /// Smoothing window, recorded points.
    pub window: usize,
}

/// Reads and analyses one pipeline's outputs. A missing or unusable unconfined run is kept as
/// an error in its level; a missing consolidation is an error of the whole pipeline.
pub fn analyse(label: &str, dirs: &PipelineDirs, window: usize) -> Result<Analysis> {
    let consolidation_path = dirs.consolidate.join("consolidation.txt");
    let records = records::read_consolidation(&consolidation_path)?;
    let confined = ConfinedCurve::new(&records)
        .with_context(|| format!("{}", consolidation_path.display()))?;
    let consolidate_log = records::read_log(&dirs.consolidate.join("log.consolidate"));
    let mut banners = records::engine_banners(&consolidate_log);
    let levels_reached = records::parse_levels_reached(&consolidate_log);
    let levels = LEVELS_KPA
        .iter()
        .map(|&level| {
            let stress = level as f64 * 1000.0;
            let unconfined_dir = dirs
                .unconfined
                .get(&level)
                .cloned()
                .unwrap_or_else(|| dirs.consolidate.clone());
            let curve_path = unconfined_dir.join(format!("unconfined_{level}.txt"));
            let log = records::read_log(&unconfined_dir.join(format!("log.unconfined_{level}")));
            for b in records::engine_banners(&log) {
                if !banners.contains(&b) {
                    banners.push(b);
                }
            }
            let unconfined = records::read_unconfined(&curve_path)
                .map_err(|e| e.to_string())
                .and_then(|r| {
                    UnconfinedCurve::new(level, &r, window)
                        .map_err(|e| format!("{}: {e}", curve_path.display()))
                });
            let interpolated = confined.density_at_stress(stress);
            let printed = levels_reached
                .iter()
                .find(|r| r.level_kpa == level)
                .map(|r| r.bulk_density_kgm3);
            LevelResult {
                level_kpa: level,
                bulk_density_kgm3: interpolated.or(printed),
                density_from_log: interpolated.is_none() && printed.is_some(),
                strain: confined.strain_at_stress(stress),
                unconfined,
                deck_peak: records::parse_unconfined_peak(&log),
            }
        })
        .collect();
    Ok(Analysis {
        label: label.to_owned(),
        initial_density_kgm3: confined.density_at_stress(INITIAL_DENSITY_STRESS_PA),
        confined,
        levels,
        levels_reached,
        banners,
        window,
    })
}

impl Analysis {
    pub fn level(&self, level_kpa: u32) -> Option<&LevelResult> {
        self.levels.iter().find(|l| l.level_kpa == level_kpa)
    }
}
