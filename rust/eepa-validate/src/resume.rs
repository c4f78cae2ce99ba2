//! `--resume`: which stages of a harness run are already done in OUT/runs, so that only the
//! missing ones run (after an interruption, or to add a pipeline to runs made earlier).
//!
//! A stage is done when its folder holds the completion record (`run.json`, the stage's
//! RunRecord, written by `runner` when the engine exited 0) or, for runs made before the
//! record existed, when its log and outputs are complete:
//! - fill: `packing.data` reads as a packing with at least one sphere;
//! - consolidation: `consolidation.txt`, a `level_L.platen` and the deck's `consolidation: L kPa
//!   reached` line for every level;
//! - unconfined compression at L: `unconfined_L.txt` and the deck's `unconfined L kPa: peak
//!   stress` line in its log.
//!
//! What is done is reused only while what it started from is unchanged: a consolidation whose
//! `packing.data` is not the one the harness would write now (the fill was redone, another
//! perturbation) is redone, and a compression is reused only with its consolidation.

use std::path::{Path, PathBuf};

use crate::curves::LEVELS_KPA;
use crate::records;
use crate::runner::{read_record, RunRecord};


/// Whether the fill in `dir` finished (made before the record existed: its packing reads).
pub fn fill_complete(dir: &Path) -> bool {
    read_record(dir).is_some()
        || crate::packing::Packing::read(&dir.join("packing.data"))
            .is_ok_and(|p| !p.spheres.is_empty())
}

/// Whether the consolidation in `dir` finished: its record, or its outputs and every level's
/// line in its log.
pub fn consolidation_complete(dir: &Path) -> bool {
    if read_record(dir).is_some() {
        return true;
    }
    let reached = records::parse_levels_reached(&records::read_log(&dir.join("log.consolidate")));
    dir.join("consolidation.txt").is_file()
        && LEVELS_KPA.iter().all(|&level| {
            reached.iter().any(|r| r.level_kpa == level)
                && dir.join(format!("level_{level}.platen")).is_file()
        })
}

/// The logs an unconfined run at `level` may have: the harness's, and the plain name of runs
/// made outside it (validation/paper-unconfined.sh).
fn unconfined_logs(dir: &Path, level: u32) -> [PathBuf; 2] {
    [
        dir.join(format!("log.unconfined_{level}")),
        dir.join("log.unconfined"),
    ]
}

/// Whether the unconfined compression at `level` in `dir` finished.
pub fn unconfined_complete(dir: &Path, level: u32) -> bool {
    if read_record(dir).is_some() {
        return true;
    }
    dir.join(format!("unconfined_{level}.txt")).is_file()
        && unconfined_logs(dir, level).iter().any(|log| {
            records::parse_unconfined_peak(&records::read_log(log)).is_some_and(|p| p.level_kpa == level)
        })
}

/// What is on disk for one pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PipelineState {
    /// The consolidation finished, from the packing it should start from.
    pub consolidation: bool,
    /// Per level of LEVELS_KPA: the compression finished.
    pub unconfined: [bool; 4],
    /// Per level: the consolidation's saved state (`level_L.restart`) is still there.
    pub restarts: [bool; 4],
}

/// What to run for one pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PipelineWork {
    pub consolidation: bool,
    pub unconfined: [bool; 4],
}

impl PipelineWork {
    pub const ALL: PipelineWork = PipelineWork {
        consolidation: true,
        unconfined: [true; 4],
    };
}

/// The stages to run: none that are done, except that a compression needs its saved state;
/// when a missing compression's state is gone, the consolidation is redone, and with it every
/// compression, so that all four come from the one consolidation the report shows.
pub fn work(state: PipelineState) -> PipelineWork {
    if !state.consolidation {
        return PipelineWork::ALL;
    }
    let missing = state.unconfined.map(|done| !done);
    let states_gone = missing
        .iter()
        .zip(state.restarts)
        .any(|(&missing, restart)| missing && !restart);
    if states_gone {
        return PipelineWork::ALL;
    }
    PipelineWork {
        consolidation: false,
        unconfined: missing,
    }
}

/// The record of a reused stage: its completion record, else the row of the same stage in the
/// previous runs.csv, else a record without a wall time (NaN) and with the command that would
/// have run it.
pub fn reused_record(
    dir: &Path,
    pipeline: &str,
    stage: &str,
    previous: &[RunRecord],
    fallback: impl FnOnce() -> RunRecord,
) -> RunRecord {
    let record = read_record(dir)
        .or_else(|| {
            previous
                .iter()
                .find(|r| r.pipeline == pipeline && r.stage == stage && r.ok())
                .cloned()
        })
        .unwrap_or_else(fallback);
    RunRecord {
        reused: true,
        ..record
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runner::{clear_record, write_record};

    fn state(consolidation: bool, unconfined: [bool; 4], restarts: [bool; 4]) -> PipelineState {
        PipelineState {
            consolidation,
            unconfined,
            restarts,
        }
    }

    #[test]
    fn only_missing_compressions_run_while_their_states_are_there() {
        let w = work(state(
            true,
            [true, false, true, false],
            [false, true, false, true],
        ));
        assert_eq!(
            w,
            PipelineWork {
                consolidation: false,
                unconfined: [false, true, false, true]
            }
        );
        // nothing to do
        let w = work(state(true, [true; 4], [false; 4]));
        assert_eq!(
            w,
            PipelineWork {
                consolidation: false,
                unconfined: [false; 4]
            }
        );
    }

    #[test]
    fn a_missing_compression_without_its_state_redoes_the_whole_pipeline() {
        assert_eq!(
            work(state(
                true,
                [true, true, false, true],
                [true, true, false, true]
            )),
            PipelineWork::ALL
        );
        assert_eq!(work(state(false, [true; 4], [true; 4])), PipelineWork::ALL);
    }

    fn record(pipeline: &str, stage: &str, wall_s: f64, exit: &str) -> RunRecord {
        RunRecord {
            pipeline: pipeline.into(),
            stage: stage.into(),
            engine: "e".into(),
            np: 1,
            wall_s,
            exit: exit.into(),
            command: format!("run {pipeline} {stage}"),
            reused: false,
        }
    }

    const LEVEL_LINES: &str = "print \"consolidation: ${level} kPa reached at t = ${tsim} s\"\n\
        consolidation: 20 kPa reached at t = 1.0 s, height 0.01 m, bulk density 2300 kg/m3\n\
        consolidation: 40 kPa reached at t = 1.1 s, height 0.01 m, bulk density 2400 kg/m3\n\
        consolidation: 60 kPa reached at t = 1.2 s, height 0.01 m, bulk density 2500 kg/m3\n";

    fn write(dir: &Path, name: &str, text: &str) {
        std::fs::write(dir.join(name), text).unwrap();
    }

    #[test]
    fn a_consolidation_counts_as_done_with_every_level_in_its_log_or_with_its_record() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        write(dir, "consolidation.txt", "0 0.01 0 0 1600\n");
        for level in LEVELS_KPA {
            write(
                dir,
                &format!("level_{level}.platen"),
                "variable zplaten index 0.01\n",
            );
        }
        // interrupted between 60 and 80 kPa
        write(dir, "log.consolidate", LEVEL_LINES);
        assert!(!consolidation_complete(dir));
        write(
            dir,
            "log.consolidate",
            &format!("{LEVEL_LINES}consolidation: 80 kPa reached at t = 1.3 s, height 0.01 m, bulk density 2600 kg/m3\n"),
        );
        assert!(consolidation_complete(dir));
        std::fs::remove_file(dir.join("level_80.platen")).unwrap();
        assert!(!consolidation_complete(dir));
        // a record of a successful run is enough; one of a failed run is not
        let empty = tempfile::tempdir().unwrap();
        write_record(empty.path(), &record("dem", "consolidate", 5.0, "137")).unwrap();
        assert!(!consolidation_complete(empty.path()));
        write_record(empty.path(), &record("dem", "consolidate", 5.0, "0")).unwrap();
        assert!(consolidation_complete(empty.path()));
        clear_record(empty.path()).unwrap();
        assert!(!consolidation_complete(empty.path()));
        clear_record(empty.path()).unwrap();
    }

    #[test]
    fn a_compression_counts_as_done_with_its_peak_line_under_either_log_name() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        let peak = "unconfined 40 kPa: peak stress 9000 Pa (chunk mean) at strain 0.1, stopped at strain 0.15\n";
        write(dir, "log.unconfined_40", peak);
        assert!(!unconfined_complete(dir, 40), "no curve");
        write(dir, "unconfined_40.txt", "0 0 0\n");
        assert!(unconfined_complete(dir, 40));
        assert!(!unconfined_complete(dir, 20), "another level's line");
        std::fs::remove_file(dir.join("log.unconfined_40")).unwrap();
        assert!(!unconfined_complete(dir, 40), "killed before the peak line");
        write(dir, "log.unconfined", peak);
        assert!(unconfined_complete(dir, 40));
    }

    #[test]
    fn a_fill_counts_as_done_when_its_packing_reads() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        assert!(!fill_complete(dir));
        write(
            dir,
            "packing.data",
            "LIGGGHTS data file\n\n1 atoms\n\nAtoms # granular\n\n",
        );
        assert!(!fill_complete(dir), "no sphere");
        write(
            dir,
            "packing.data",
            "LIGGGHTS data file\n\n1 atoms\n\nAtoms # granular\n\n1 1 0.001 2500 0 0 0.0005 0 0 0\n",
        );
        assert!(fill_complete(dir));
    }

    #[test]
    fn a_reused_stage_keeps_its_record_else_the_previous_runs_row() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        let previous = [
            record("dem", "consolidate", 7.0, "1"),
            record("dem", "consolidate", 9.0, "0"),
        ];
        let fallback = || record("dem", "consolidate", f64::NAN, "0");
        let r = reused_record(dir, "dem", "consolidate", &previous, fallback);
        assert_eq!((r.wall_s, r.reused), (9.0, true));
        write_record(dir, &record("dem", "consolidate", 3.0, "0")).unwrap();
        let r = reused_record(dir, "dem", "consolidate", &previous, fallback);
        assert_eq!((r.wall_s, r.reused), (3.0, true));
        let r = reused_record(
            tmp.path().join("x").as_path(),
            "dem",
            "unconfined 20 kPa",
            &previous,
            fallback,
        );
        assert!(r.wall_s.is_nan() && r.reused);
    }
}
