//! LIGGGHTS' own tutorial decks (LIGGGHTS-PUBLIC 3.8's `examples/LIGGGHTS/Tutorials_public`,
//! shipped by Debian's `liggghts-doc`), unedited, in eepa-dem: those it supports run to their
//! end (every `run` finishes, the last thermo row is the deck's last step); those it does not
//! support yet stop at their first unsupported line, naming file, line and what is missing.
//! validation/liggghts-decks.md compares the runs with LIGGGHTS'. Fails with the install
//! command when the tutorials are missing.

use std::path::Path;

const TUTORIALS: &str = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public";

/// A copy of tutorial `folder` (its deck, meshes and an empty `post/`) in a temporary directory.
fn tutorial(folder: &str) -> tempfile::TempDir {
    let source = Path::new(TUTORIALS).join(folder);
    assert!(
        source.is_dir(),
        "LIGGGHTS' tutorials are not at {TUTORIALS}: install them with scripts/install-deps (Debian's liggghts-doc)"
    );
    fn copy(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for entry in std::fs::read_dir(from).unwrap() {
            let entry = entry.unwrap();
            let target = to.join(entry.file_name());
            if entry.file_type().unwrap().is_dir() {
                copy(&entry.path(), &target);
            } else {
                std::fs::copy(entry.path(), target).unwrap();
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    copy(&source, dir.path());
    std::fs::create_dir_all(dir.path().join("post")).unwrap();
    dir
}

fn eepa_dem(dir: &Path, deck: &str) -> std::process::Output {
    assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .current_dir(dir)
        .args(["-in", deck, "-log", "log.dem", "-screen", "none"])
        .output()
        .unwrap()
}

/// Runs `folder/deck` and checks it ended: every `run` line gave a loop time, and the last
/// thermo row is at `last_step`. Returns the run's directory and output.
fn runs_to_its_end(folder: &str, deck: &str, last_step: u64) -> (tempfile::TempDir, std::process::Output) {
    let dir = tutorial(folder);
    let out = eepa_dem(dir.path(), deck);
    let log = std::fs::read_to_string(dir.path().join("log.dem")).unwrap_or_default();
    assert!(out.status.success(), "{folder}/{deck} failed: {}\n{}", String::from_utf8_lossy(&out.stderr), &log[log.len().saturating_sub(2000)..]);
    let text = std::fs::read_to_string(dir.path().join(deck)).unwrap();
    let runs = text.lines().filter(|l| l.split_whitespace().next() == Some("run")).count();
    assert_eq!(log.matches("Loop time of").count(), runs, "{folder}/{deck}: not every run finished");
    let last = log
        .lines()
        .filter_map(|l| l.split_whitespace().next().and_then(|w| w.parse::<u64>().ok()).filter(|_| l.split_whitespace().count() >= 4))
        .last();
    assert_eq!(last, Some(last_step), "{folder}/{deck}: the last thermo row");
    let dumps = std::fs::read_dir(dir.path().join("post")).unwrap().count();
    assert!(dumps > 10, "{folder}/{deck}: {dumps} dump files in post/");
    (dir, out)
}

#[test]
fn cohesion_runs_to_its_end() {
    runs_to_its_end("cohesion", "in.cohesion", 50000);
}

#[test]
fn no_cohesion_runs_to_its_end() {
    runs_to_its_end("cohesion", "in.noCohesion", 50000);
}

#[test]
fn hysteresis_runs_to_its_end() {
    runs_to_its_end("hysteresis", "in.hysteresis", 50000);
}

#[test]
fn no_hysteresis_runs_to_its_end() {
    runs_to_its_end("hysteresis", "in.noHysteresis", 50000);
}

#[test]
fn new_models_runs_to_its_end() {
    runs_to_its_end("contactModels", "in.newModels", 50000);
}

#[test]
fn mesh_gran_runs_to_its_end() {
    runs_to_its_end("meshGran", "in.meshGran", 40000);
}

#[test]
fn moving_mesh_gran_runs_to_its_end() {
    runs_to_its_end("movingMeshGran", "in.movingMeshGran", 70000);
}

#[test]
fn chute_wear_runs_to_its_end() {
    runs_to_its_end("chute_wear", "in.chute_wear", 100000);
}

#[test]
fn conveyor_runs_to_its_end() {
    runs_to_its_end("conveyor", "in.conveyor", 140000);
}

#[test]
fn insert_stream_runs_to_its_end() {
    runs_to_its_end("insert_stream", "in.insert_stream", 100001);
}

/// in.insert_stream_reset_timestep reads the restart in.insert_stream writes (eepa-dem's own
/// format here), renumbers the steps and pours on. LIGGGHTS' insert/stream reads the
/// velocity of its frozen spheres uninitialised at that `reset_timestep` (before the new
/// fix's first set-up), so they stop where they are until released; at step 70000 the next
/// batch, frozen and moving at 2 m/s, is pushed through them (LIGGGHTS carries on through
/// overlaps larger than a radius: its kinetic energy of rotation jumps 90-fold by step
/// 73000). eepa-dem follows LIGGGHTS there, thermo for thermo to step 69000, and then stops
/// with its unstable-run error naming the pair; with `-unstable warn` (the documented
/// override) it warns and carries on as LIGGGHTS does, to the deck's end, where its last
/// thermo row (1800 spheres after the insertion at step 100000) is LIGGGHTS' but for the
/// last digit of the box volume.
#[test]
fn insert_stream_reset_timestep_follows_liggghts_until_its_frozen_spheres_pass_through_each_other() {
    let dir = tutorial("insert_stream");
    let out = eepa_dem(dir.path(), "in.insert_stream");
    assert!(out.status.success(), "in.insert_stream: {}", String::from_utf8_lossy(&out.stderr));
    let out = eepa_dem(dir.path(), "in.insert_stream_reset_timestep");
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err.lines().find(|l| l.starts_with("ERROR:")).unwrap_or_else(|| panic!("no error line in {err}"));
    assert!(
        line.contains("in.insert_stream_reset_timestep:65: run: unstable run at step 70000") && line.contains("overlaps by"),
        "{line}"
    );
    let log = std::fs::read_to_string(dir.path().join("log.dem")).unwrap();
    // LIGGGHTS' own thermo rows at the restart and at 69000 (step atoms ke c_1 vol).
    let has_row = |log: &str, row: &str| {
        let words: Vec<&str> = row.split_whitespace().collect();
        log.lines().any(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            w.len() >= words.len() && words.iter().zip(&w).all(|(a, b)| b.starts_with(a))
        })
    };
    for row in ["50000 1200 2182.3925 0.0032838553", "50001 1200 2148.7748 0.0032839639", "69000 1200 3344.54"] {
        assert!(has_row(&log, row), "no thermo row {row} in the log");
    }
    let out = assert_cmd::Command::cargo_bin("eepa-dem")
        .unwrap()
        .current_dir(dir.path())
        .args(["-in", "in.insert_stream_reset_timestep", "-log", "log.warn", "-screen", "none", "-unstable", "warn"])
        .output()
        .unwrap();
    let log = std::fs::read_to_string(dir.path().join("log.warn")).unwrap();
    assert!(out.status.success(), "{}\n{}", String::from_utf8_lossy(&out.stderr), &log[log.len().saturating_sub(2000)..]);
    assert!(log.contains("WARNING: unstable run at step 70000") && log.contains("the run carries on (-unstable warn)"), "no warning in the log");
    // LIGGGHTS' rows at the insertion of step 100000 and at the end (step atoms ke c_1, vol to 7 digits).
    for row in ["100000 1800 6217.3927 0.30196506 653.6743", "100001 1800 6217.4984 0.30196506 653.6743"] {
        assert!(has_row(&log, row), "no thermo row {row} in the log");
    }
}

/// `packing` grows its spheres with fix adapt and an atom-style variable through a 50000-step
/// run whose neighbour cutoff stays the one of the spheres before growth. From step 24244 on,
/// pairs of grown spheres lie in bins LIGGGHTS' search does not reach: neither engine gives
/// them a contact force (eepa-dem warns), and the thermo rows stay LIGGGHTS' text to step
/// 40000. Finding those pairs would leave 400 times less kinetic energy at the end of growth
/// (validation/liggghts-decks.md).
#[test]
fn packing_runs_to_its_end_and_misses_the_pairs_liggghts_misses() {
    let (dir, out) = runs_to_its_end("packing", "in.packing", 70001);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("WARNING: step 24244: spheres have grown past this run's neighbour cutoff of 0.018000 m"),
        "{err}"
    );
    let log = std::fs::read_to_string(dir.path().join("log.dem")).unwrap();
    // LIGGGHTS' own rows (step atoms ke c_1 vol), as Debian's LIGGGHTS 3.8 prints them.
    for row in ["24000 338 0.0011685027 0.00054966322 0.0015", "40000 338 0.012596172 0.003889782 0.0015"] {
        assert!(log.lines().any(|l| l.split_whitespace().collect::<Vec<_>>().join(" ") == row), "no thermo row '{row}' in the log");
    }
}

/// A deck that eepa-dem stops, with the line it stops at and what it says.
#[test]
fn decks_not_supported_yet_stop_at_their_first_unsupported_line() {
    for (folder, deck, at, what) in [
        // Without in.insert_stream's restart file first.
        ("insert_stream", "in.insert_stream_reset_timestep", "in.insert_stream_reset_timestep:13: read_restart:", "Cannot open restart file post/liggghts.restart"),
    ] {
        let dir = tutorial(folder);
        let out = eepa_dem(dir.path(), deck);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{folder}/{deck}: {err}");
        let line = err.lines().find(|l| l.starts_with("ERROR:")).unwrap_or_else(|| panic!("{folder}/{deck}: no error line in {err}"));
        assert!(line.contains(at) && line.contains(what), "{folder}/{deck}: '{line}' lacks '{at}' ... '{what}'");
    }
}
