//! `--resume` on a recorded harness run (`validation/fixtures/ci-edinburgh-harness`) with an
//! engine that fails whatever it is asked (`/bin/false`): nothing done is run again, and only
//! what is missing is started. No simulation runs.

use std::path::Path;

use eepa_validate::curves::LEVELS_KPA;
use eepa_validate::packing;
use eepa_validate::pipeline::{execute, Config, PERTURBATION_M};
use eepa_validate::runner::RunRecord;

mod common;
use common::{copy_dir, fixture, fixture_config};

const PIPELINES: [(&str, Option<u64>); 4] = [
    ("liggghts", None),
    ("liggghts@7", Some(7)),
    ("liggghts-twin1", Some(1001)),
    ("liggghts-twin2", Some(1002)),
];

/// The fixture as the harness leaves it with its restart files kept: the fixture leaves out
/// the consolidations' packings and saved states, which are put back here (the states as
/// empty files: nothing reads them).
fn finished_run(out: &Path) {
    copy_dir(&fixture(), out);
    let runs = out.join("runs");
    let shared = std::fs::read_to_string(runs.join("fill/packing.data")).unwrap();
    for (label, seed) in PIPELINES {
        let dir = runs.join(label).join("consolidate");
        let data = match seed {
            None => shared.clone(),
            Some(seed) => packing::perturb(&shared, PERTURBATION_M, seed).unwrap(),
        };
        std::fs::write(dir.join("packing.data"), data).unwrap();
        for level in LEVELS_KPA {
            std::fs::write(
                dir.join(format!("level_{level}.platen")),
                "variable zplaten index 0.004\n",
            )
            .unwrap();
            std::fs::write(dir.join(format!("level_{level}.restart")), "").unwrap();
        }
    }
}

fn config(out: &Path) -> Config {
    Config {
        vars: Vec::new(),
        analyse_only: false,
        resume: true,
        keep_restarts: true,
        invocation: "eepa-validate consolidation --resume".into(),
        ..fixture_config(out)
    }
}

fn runs_csv(out: &Path) -> Vec<RunRecord> {
    csv::Reader::from_path(out.join("runs.csv"))
        .unwrap()
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap()
}

fn ran(runs: &[RunRecord]) -> Vec<(String, String)> {
    runs.iter()
        .filter(|r| !r.reused)
        .map(|r| (r.pipeline.clone(), r.stage.clone()))
        .collect()
}

// One test: the engine override is process-wide.
#[test]
fn resume_reruns_only_the_missing_stages() {
    std::env::set_var("EEPA_LIGGGHTS", "/bin/false");

    // Everything done: nothing runs, every stage is listed with the wall time the fixture's
    // runs.csv (from before the reused column existed) recorded.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path();
    finished_run(out);
    let before = runs_csv(out);
    let outcome = execute(config(out)).unwrap();
    assert_eq!(outcome.runs.len(), 1 + 4 * 5);
    assert!(outcome.runs.iter().all(|r| r.reused && r.ok()));
    let walls = |runs: &[RunRecord]| -> Vec<(String, String, f64)> {
        let mut w: Vec<_> = runs
            .iter()
            .map(|r| (r.pipeline.clone(), r.stage.clone(), r.wall_s))
            .collect();
        w.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
        w
    };
    assert_eq!(walls(&outcome.runs), walls(&before));
    assert_eq!(runs_csv(out), outcome.runs);

    // A compression missing while its saved state is there: only it runs (and fails here).
    std::fs::remove_dir_all(out.join("runs/liggghts-twin1/unconfined_60")).unwrap();
    let outcome = execute(config(out));
    let runs = runs_csv(out);
    assert_eq!(
        ran(&runs),
        [(
            "liggghts-twin1".to_string(),
            "unconfined 60 kPa".to_string()
        )]
    );
    assert!(runs
        .iter()
        .all(|r| r.ok() != (r.stage == "unconfined 60 kPa" && !r.reused)));
    assert_eq!(runs.len(), 21);
    // its folder now holds the failed run, without a completion record
    assert!(!out
        .join("runs/liggghts-twin1/unconfined_60/run.json")
        .exists());
    drop(outcome);

    // ... and without its saved state, the pipeline is redone from its consolidation.
    std::fs::remove_file(out.join("runs/liggghts-twin1/consolidate/level_60.restart")).unwrap();
    let _ = execute(config(out));
    let runs = runs_csv(out);
    assert_eq!(
        ran(&runs),
        [("liggghts-twin1".to_string(), "consolidate".to_string())],
        "the failed consolidation leaves no saved state, so no compression starts"
    );
    assert_eq!(
        runs.iter()
            .filter(|r| r.pipeline != "liggghts-twin1")
            .count(),
        1 + 3 * 5,
        "the other pipelines are all reused"
    );

    // A consolidation that started from another packing is redone (the fill was redone).
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path();
    finished_run(out);
    let other = out.join("runs/liggghts@7/consolidate/packing.data");
    let moved = packing::perturb(&std::fs::read_to_string(&other).unwrap(), 1e-9, 1).unwrap();
    std::fs::write(&other, moved).unwrap();
    let _ = execute(config(out));
    assert_eq!(
        ran(&runs_csv(out)),
        [("liggghts@7".to_string(), "consolidate".to_string())]
    );
}
