//! Judging a point from what its engine left: stable, or unstable and how (a failed stage,
//! spheres that left the box), from its stage records and logs; the same for a fill alone.

use std::path::{Path, PathBuf};

use crate::curves::LEVELS_KPA;
use crate::packing::Packing;
use crate::records::{read_log, thermo_atoms};
use crate::study::stages::StageRecord;

/// How a point ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    Stable,
    /// A stage failed: which one and how.
    Unstable { stage: String, how: String },
    /// Not run (a smaller step of its sweep was unstable).
    Skipped { why: String },
    /// Not run (yet): no record in OUT.
    Missing,
}

impl Status {
    pub fn label(&self) -> &'static str {
        match self {
            Status::Stable => "stable",
            Status::Unstable { .. } => "unstable",
            Status::Skipped { .. } => "skipped",
            Status::Missing => "not run",
        }
    }

    pub fn detail(&self) -> String {
        match self {
            Status::Stable => String::new(),
            Status::Unstable { stage, how } => format!("{stage}: {how}"),
            Status::Skipped { why } => why.clone(),
            Status::Missing => "no record in the output folder".into(),
        }
    }
}

/// The first thermo row with fewer than `keep` spheres.
pub fn first_loss(log: &str, keep: usize) -> Option<(f64, f64)> {
    thermo_atoms(log)
        .into_iter()
        .find(|&(_, atoms)| !atoms.is_finite() || atoms < keep as f64)
}

/// The platen stress recorded at or just before `time_s` in a consolidation.txt.
fn stress_at(point: &Path, time_s: f64) -> Option<f64> {
    let records = crate::records::read_consolidation(&point.join("consolidate").join("consolidation.txt")).ok()?;
    records
        .iter()
        .take_while(|r| r.time_s <= time_s)
        .last()
        .map(|r| r.stress_pa)
}

/// The first warning of a log about the time step.
pub fn timestep_warning(log: &str) -> Option<String> {
    log.lines()
        .map(str::trim)
        .find(|l| l.starts_with("WARNING") && l.to_ascii_lowercase().contains("timestep"))
        .map(str::to_owned)
}

/// The first line of `text` that reports an error (LIGGGHTS' `ERROR: ...`, eepa-dem's messages).
pub fn first_error_line(text: &str) -> Option<String> {
    text.lines()
        .map(str::trim)
        .find(|l| {
            let lower = l.to_ascii_lowercase();
            lower.starts_with("error") || lower.contains("error:") || lower.contains("non-finite")
        })
        .map(|l| l.chars().take(300).collect())
}

/// The folder and log of a stage.
fn stage_files(point: &Path, stage: &str) -> (PathBuf, String) {
    match stage.strip_prefix("unconfined ").and_then(|s| s.strip_suffix(" kPa")) {
        Some(level) => (
            point.join(format!("unconfined_{level}")),
            format!("log.unconfined_{level}"),
        ),
        None => (point.join("consolidate"), "log.consolidate".into()),
    }
}

/// Where a failed consolidation got to: the last record's time and stress.
fn consolidation_reach(point: &Path) -> Option<String> {
    let text = read_log(&point.join("consolidate").join("consolidation.txt"));
    let last = text
        .lines()
        .rev()
        .find(|l| !l.starts_with('#') && l.split_whitespace().count() == 5)?;
    let v: Vec<f64> = last
        .split_whitespace()
        .map(|w| w.parse().unwrap_or(f64::NAN))
        .collect();
    Some(format!(
        "last record at t = {:.4} s, platen stress {:.1} kPa",
        v[0],
        v[3] / 1000.0
    ))
}

/// Spheres an unconfined compression may lose without counting as unstable: without the mould
/// a failing sample sheds spheres that can roll off the base to the box's edge; a blown-up one
/// loses most of them.
pub fn unconfined_loss_allowed(spheres: usize) -> usize {
    spheres / 10
}

/// Judges a point from its stage records and logs. `spheres`: the packing's sphere count.
pub fn assess(point: &Path, stages: &[StageRecord], spheres: usize, dt_s: f64) -> Status {
    if stages.is_empty() {
        return Status::Missing;
    }
    for s in stages {
        let (dir, log_name) = stage_files(point, &s.stage);
        let log = read_log(&dir.join(&log_name));
        let where_ = if s.stage == "consolidate" {
            consolidation_reach(point)
                .map(|r| format!(" ({r})"))
                .unwrap_or_default()
        } else {
            String::new()
        };
        let allowed = if s.stage == "consolidate" { 0 } else { unconfined_loss_allowed(spheres) };
        if let Some((step, atoms)) = first_loss(&log, spheres - allowed) {
            let t = step * dt_s;
            let at = match stress_at(point, t).filter(|_| s.stage == "consolidate") {
                Some(p) => format!(" (platen stress {:.1} kPa)", p / 1000.0),
                None => String::new(),
            };
            let fewest = thermo_atoms(&log).into_iter().map(|r| r.1).fold(atoms, f64::min);
            return Status::Unstable {
                stage: s.stage.clone(),
                how: format!(
                    "spheres left the box from step {step:.0} (t = {t:.4} s){at}, {} of {spheres} lost by the end",
                    spheres.saturating_sub(fewest.max(0.0) as usize)
                ),
            };
        }
        if !s.ok() {
            let stderr = read_log(&dir.join("stderr.txt"));
            let message = first_error_line(&log)
                .or_else(|| first_error_line(&stderr))
                .or_else(|| stderr.lines().rev().find(|l| !l.trim().is_empty()).map(str::to_owned))
                .unwrap_or_default();
            return Status::Unstable {
                stage: s.stage.clone(),
                how: format!("exit {}{where_}{}", s.exit, if message.is_empty() { String::new() } else { format!(": {message}") }),
            };
        }
    }
    let expected = 1 + LEVELS_KPA.len();
    if stages.len() < expected {
        return Status::Unstable {
            stage: "consolidate".into(),
            how: format!(
                "{} of the {} stages ran (a consolidation level was not saved)",
                stages.len(),
                expected
            ),
        };
    }
    Status::Stable
}

/// The first thermo row of a fill whose sphere count is below the largest before it (spheres
/// only enter during the rain; any that leave the box were thrown out).
pub fn fill_loss(log: &str) -> Option<(f64, f64, f64)> {
    let mut most: f64 = 0.0;
    for (step, atoms) in thermo_atoms(log) {
        if !atoms.is_finite() || atoms < most {
            return Some((step, atoms, most));
        }
        most = most.max(atoms);
    }
    None
}

/// Judges a fill-only point from its record and log.
pub fn assess_fill(dir: &Path, record: &StageRecord, dt_s: f64, spheres: usize) -> Status {
    let log = read_log(&dir.join("log.fill"));
    if let Some((step, atoms, most)) = fill_loss(&log) {
        return Status::Unstable {
            stage: "fill".into(),
            how: format!("spheres left the box from step {step:.0} (t = {:.4} s): {atoms} after {most}", step * dt_s),
        };
    }
    if !record.ok() {
        let message = first_error_line(&log)
            .or_else(|| first_error_line(&read_log(&dir.join("stderr.txt"))))
            .unwrap_or_default();
        return Status::Unstable { stage: "fill".into(), how: format!("exit {}: {message}", record.exit) };
    }
    match Packing::read(&dir.join("packing.data")) {
        Ok(p) if p.spheres.len() == spheres => Status::Stable,
        Ok(p) => Status::Unstable { stage: "fill".into(), how: format!("{} of {spheres} spheres in the packing", p.spheres.len()) },
        Err(e) => Status::Unstable { stage: "fill".into(), how: format!("no packing: {e:#}") },
    }
}
