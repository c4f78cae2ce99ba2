//! A point's stage records: one row per stage run (`stages.csv`), what the runner measured.

use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::runner::Finished;

/// One stage of one point, as recorded in its stages.csv.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageRecord {
    /// `consolidate`, `unconfined 20 kPa`, ...
    pub stage: String,
    pub wall_s: f64,
    /// User + system CPU time of the process, s.
    pub cpu_s: f64,
    /// As `runner::Finished::exit`.
    pub exit: String,
    pub command: String,
}

impl StageRecord {
    pub fn ok(&self) -> bool {
        self.exit == "0"
    }

    /// The record of `stage` as the runner ended it.
    pub fn new(stage: &str, finished: Finished) -> StageRecord {
        StageRecord {
            stage: stage.to_owned(),
            wall_s: finished.wall_s,
            cpu_s: finished.cpu_s,
            exit: finished.exit,
            command: finished.command,
        }
    }
}

pub fn read_stages(path: &Path) -> Result<Vec<StageRecord>> {
    let mut r = csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(r.deserialize().collect::<Result<Vec<StageRecord>, _>>()?)
}

pub fn write_stages(path: &Path, stages: &[StageRecord]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    for s in stages {
        w.serialize(s)?;
    }
    w.flush()?;
    Ok(())
}
